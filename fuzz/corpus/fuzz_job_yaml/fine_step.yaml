name: fine
turbine: builtin
grid:
  shear: "1e-1:1.0000000000000004e-1:1e-17"
  veer_deg: "0:2e1:1e1"
  yaw_deg: [0]
  gain: "1e16:1.000000000000001e16:1"
