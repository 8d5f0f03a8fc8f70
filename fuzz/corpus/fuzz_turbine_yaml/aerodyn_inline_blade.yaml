aerodyn: ad.dat
blades: 2
tip_radius: 40
hub_radius: 2
hub_height: 60
gain: 1.0e6
airfoils:
  - {name: a, file: af.dat}
blade: [[2, 2, 5, a], [40, 1, 0, 1]]
