# Service tests, two jobs at once: turbine type A of a farm.
name: farm-a
turbine: builtin
model:
  induction: constant:0.3333333333333333
  rotor_speed: torque
  wind_speed: 8.0
  resolution: {radial: 16, azimuth: 16}
grid:
  shear: [0.0, 0.2]
  veer_deg: [0, 10, 20]
  yaw_deg: "-20:20:10"
  gain: [1.0]
