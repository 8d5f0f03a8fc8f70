name: seed inline curved
blades: 3
tip_radius: 30
hub_radius: 1.5
hub_height: 50
air_density: 1.225
gearbox_ratio: 40
gain_generator: 3.0
pitch_deg: 1
precone_deg: -2
tilt_deg: -5
airfoils:
  - name: disc
    table: [[-180, 0, 0.4], [0, 0.1, 0.4], [180, 0, 0.4]]
  - name: plate
    file: af2.dat
blade:
  - [1.5, 2.0, 8.0, disc, 0.0, 0.0]
  - [15, 1.5, 4.0, 2, -0.3, 0.1]
  - [30, 0.8, 0.0, "plate", -1.1, 0.2]
