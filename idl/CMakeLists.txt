# The DDS types (yawsweep.idl), compiled by Cyclone's idlc into the
# yawsweep_idl INTERFACE target: link it together with CycloneDDS::ddsc.
idlc_generate(TARGET yawsweep_idl FILES yawsweep.idl WARNINGS no-implicit-extensibility)
