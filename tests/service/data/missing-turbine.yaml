# Pre-flight test: the turbine file does not exist.
name: missing-turbine
turbine: no-such-turbine.yaml
grid:
  shear: [0.1]
  veer_deg: [0]
  yaw_deg: [0]
  gain: [1.0]
