# Pre-flight test: the turbine file exists, the AeroDyn file it names does not.
name: missing-aerodyn
turbine: turbine-missing-aerodyn.yaml
grid:
  shear: [0.1]
  veer_deg: [0]
  yaw_deg: [0]
  gain: [1.0]
