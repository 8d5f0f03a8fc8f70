name: seed_c
turbine: turbine.yaml
model: {induction: "constant:0.25", rotor_speed: "ratio:0.9"}
grid: {shear: [0.1], veer_deg: [-5], yaw_deg: [0], gain_abs: [4.0e5]}
