name: mixed
aerodyn: ad.dat
elastodyn: ed.dat
servodyn: sd.dat
hub_height: 75
air_density: 1.1
