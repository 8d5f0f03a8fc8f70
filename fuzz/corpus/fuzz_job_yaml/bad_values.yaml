name: e
turbine: builtin
grid: {shear: [.nan], veer_deg: [1e400], yaw_deg: "1:0:1", gain: [~]}
