# The NREL 5 MW reference turbine, read from the OpenFAST/ROSCO input files in
# ../shared/reference/nrel5mw (the repository is checked out beside shared/).
# Paths are relative to this file. Inline keys (see README "Turbine files")
# would override the values read from these files.
name: NREL 5MW
aerodyn: ../../../shared/reference/nrel5mw/NRELOffshrBsline5MW_Onshore_AeroDyn15.dat
elastodyn: ../../../shared/reference/nrel5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat
# ROSCO's Region-2 gain VS_Rgn2K = 2.31055 N m/(rad/s)^2 on the generator,
# K_0 = 2.31055 * 97^3 = 2.1088e6 N m/(rad/s)^2 on the low-speed shaft.
discon: ../../../shared/reference/nrel5mw/DISCON.IN
