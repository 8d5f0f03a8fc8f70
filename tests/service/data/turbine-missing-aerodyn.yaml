# Pre-flight test: names an AeroDyn file that does not exist.
name: missing parts
aerodyn: no-such-aerodyn.dat
