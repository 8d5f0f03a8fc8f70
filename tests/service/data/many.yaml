# Service tests: 4 x 5 = 20 items, enough for every one of 16 workers.
name: many
turbine: builtin
model:
  induction: constant:0.3333333333333333
  rotor_speed: torque
  wind_speed: 8.0
  resolution: {radial: 16, azimuth: 16}
grid:
  shear: "0:0.3:0.1"
  veer_deg: "0:40:10"
  yaw_deg: [-20, 0, 20]
  gain: [1.0]
