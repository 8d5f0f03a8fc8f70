name: d
turbine: builtin
model:
  induction: none
  rotor_speed: cos
grid:
  shear: [0]
  veer_deg: [0]
  yaw_deg: 0:4:2
  gain: [1]
---
