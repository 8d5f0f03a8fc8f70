elastodyn: ed.dat
discon: discon.in
gearbox_ratio: 45
airfoils: [{file: af.dat}]
blade: [[2, 1, 0, 1], [40, 1, 0, af]]
air_density: 1.2
