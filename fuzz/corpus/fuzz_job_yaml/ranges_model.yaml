name: seed.b
turbine: builtin
model:
  induction: bem:axial
  rotor_speed: torque
  wind_speed: 7.5
  pitch_deg: 0.5
  resolution: {radial: 8, azimuth: 6}
  solver: {xtol_rel: 1e-8, maxeval: 200}
grid:
  shear: "-0.2:0.2:0.1"
  veer_deg: "0:20:10"
  yaw_deg: "-30:30:7.5"
  gain: "0.8:1.2:0.2"
output:
  table: out.nc
  csv: out.csv
