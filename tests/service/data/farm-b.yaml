# Service tests, two jobs at once: turbine type B (other wind speed, BEM).
name: farm-b
turbine: builtin
model:
  induction: bem
  rotor_speed: torque
  wind_speed: 7.0
  resolution: {radial: 16, azimuth: 16}
grid:
  shear: [0.1, 0.25]
  veer_deg: [5, 25]
  yaw_deg: "-25:25:25"
  gain: [0.8, 1.0, 1.2]
