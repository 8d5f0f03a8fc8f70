aerodyn: ad.dat
elastodyn: ed.dat
discon: discon.in
