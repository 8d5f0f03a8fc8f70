# Service tests, two coordinators at once: a third job, absolute gains.
name: farm-c
turbine: builtin
model:
  induction: constant:0.25
  rotor_speed: cos
  wind_speed: 9.0
  resolution: {radial: 16, azimuth: 16}
grid:
  shear: [0.0, 0.15, 0.3]
  veer_deg: [0, 30]
  yaw_deg: [-10, 10]
  gain: [1.0]
