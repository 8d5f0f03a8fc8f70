# Service tests: a job the coordinator must refuse before any work is sent.
name: bad
turbine: builtin
model:
  resolution: {radial: 16, azimuth: 16}
grid:
  shear: [0.0]
  veer_deg: [0]
  yaw_deg: "30:-30:5"
  gain: [1.0]
