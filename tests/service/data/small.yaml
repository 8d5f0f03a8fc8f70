# Service tests: 3 x 3 (shear, veer) pairs = 9 items of 5 yaw x 2 gain points,
# at low resolution so that a worker does an item in a few milliseconds.
name: small
turbine: builtin
model:
  induction: constant:0.3333333333333333
  rotor_speed: torque
  wind_speed: 8.0
  resolution: {radial: 16, azimuth: 16}
grid:
  shear: [-0.1, 0.1, 0.3]
  veer_deg: [0, 15, 30]
  yaw_deg: "-30:30:15"
  gain: [0.9, 1.1]
