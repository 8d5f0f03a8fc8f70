# yawsweep test fixture: the windIO v2 file as the rotor, with the density
# (which windIO v2 leaves to the site) given here.
windio: turbine_v2.yaml
air_density: 1.2
