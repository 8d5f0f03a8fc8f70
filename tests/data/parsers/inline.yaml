# yawsweep test fixture: a made-up turbine given entirely inline.
name: Inline Test
blades: 3
tip_radius: 40.0
hub_radius: 2.0
hub_height: 60.0
air_density: 1.2
gearbox_ratio: 50
gain_generator: 4.0   # generator side: K_0 = 4 * 50^3 = 5e5 N m/(rad/s)^2
pitch_deg: 1.5
precone_deg: -2.0
tilt_deg: -4
airfoils:
  - name: round
    table: [[-180, 0, 0.5], [0, 0, 0.5], [180, 0, 0.5]]
  - name: flat
    file: flat.dat
blade:
  - [2.0, 2.5, 10.0, round]
  - [20.0, 2.0, 5.0, 2]
  - [40.0, 1.0, 0.0, "flat"]
