# Pre-flight test: 101 x 41 x 121 x 2 = 1,002,122 points, about 150 MB in the
# coordinator: more than the test's --max-memory 64M allows.
name: big
turbine: builtin
model:
  resolution: {radial: 16, azimuth: 16}
grid:
  shear: "0:1:0.01"
  veer_deg: "0:40:1"
  yaw_deg: "-30:30:0.5"
  gain: [1.0, 1.1]
