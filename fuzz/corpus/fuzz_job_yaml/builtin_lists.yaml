name: seed-a
turbine: builtin
grid:
  shear: [0.0, 0.2]
  veer_deg: [0, 15]
  yaw_deg: [-10, 0, 10]
  gain: [1.0]
