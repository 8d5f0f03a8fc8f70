# yawsweep test fixture: a turbine read entirely from small OpenFAST files.
aerodyn: mini_aerodyn.dat
elastodyn: mini_elastodyn.dat
servodyn: mini_servodyn.dat
