# yawsweep test fixture: the same turbine as turbine_v1.yaml (and ../fst) in
# the windIO v2 layout: the reference axis beside the outer shape, airfoils
# as a list of stations, polars in re_sets, angles in degrees, rotor speeds
# in rpm, the drivetrain as its own component, no environment (the density
# comes from the turbine YAML beside it, or the default), and the deck's
# torque gain as control.region2_k (generator N m per rotor rpm^2).
windIO_version: '2.0'
name: Turbine-windIO-v2
assembly:
    number_of_blades: 3
    hub_height: 61.848622970990633
    rotor_diameter: 80.0
    rated_power: 1.5e+6
    cut_out_wind_speed: 25.0
components:
    blade:
        reference_axis:
            x:
                grid: [0.0, 1.0]
                values: [0.0, 0.0]
            y:
                grid: [0.0, 1.0]
                values: [0.0, 0.0]
            z:
                grid: [0.0, 0.10526315789473684, 0.2631578947368421, 0.5263157894736842, 0.7894736842105263, 1.0]
                values: [0.0, 4.0, 10.0, 20.0, 30.0, 38.0]
        outer_shape:
            chord:
                grid: [0.0, 0.10526315789473684, 0.2631578947368421, 0.5263157894736842, 0.7894736842105263, 1.0]
                values: [2.5, 3.0, 2.8, 2.0, 1.4, 1.0]
            twist:
                grid: [0.0, 0.10526315789473684, 0.2631578947368421, 0.5263157894736842, 0.7894736842105263, 1.0]
                values: [12.0, 11.0, 8.0, 4.0, 1.5, 0.2]
            section_offset_y:
                grid: [0.0, 1.0]
                values: [1.25, 0.25]
            airfoils:
               -  name: Cylinder
                  spanwise_position: 0.0
                  configuration: [default]
                  weight: [1.0]
               -  name: Cylinder
                  spanwise_position: 0.10526315789473684
                  configuration: [default]
                  weight: [1.0]
               -  name: Thick
                  spanwise_position: 0.2631578947368421
                  configuration: [default]
                  weight: [1.0]
               -  name: Thick
                  spanwise_position: 0.5263157894736842
                  configuration: [default]
                  weight: [1.0]
               -  name: Thin
                  spanwise_position: 0.7894736842105263
                  configuration: [default]
                  weight: [1.0]
               -  name: Thin
                  spanwise_position: 1.0
                  configuration: [default]
                  weight: [1.0]
    hub:
        diameter: 4.0
        cone_angle: 2.5
    drivetrain:
        outer_shape:
            uptilt: 5.0
        gearbox:
            gear_ratio: 50.0
airfoils:
   -  name: Cylinder
      polars:
         -  configuration: default
            re_sets:
               -  re: 1.0e+6
                  cl:
                      grid: [-180.0, 0.0, 180.0]
                      values: [0.0, 0.0, 0.0]
                  cd:
                      grid: [-180.0, 0.0, 180.0]
                      values: [0.5, 0.5, 0.5]
   -  name: Thick
      polars:
         -  configuration: default
            re_sets:
               -  re: 6.0e+6
                  cl:
                      grid: [-180.0, -90.0, -10.0, 0.0, 10.0, 16.0, 30.0, 90.0, 180.0]
                      values: [0.0, 0.0, -0.6, 0.3, 1.2, 1.3, 1.0, 0.0, 0.0]
                  cd:
                      grid: [-180.0, -90.0, -10.0, 0.0, 10.0, 16.0, 30.0, 90.0, 180.0]
                      values: [0.04, 1.5, 0.03, 0.015, 0.03, 0.1, 0.5, 1.5, 0.04]
   -  name: Thin
      polars:
         -  configuration: default
            re_sets:
               -  re: 1.0e+6
                  cl:
                      grid: [-180.0, -175.0, -170.0, -90.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 30.0, 90.0, 180.0]
                      values: [0.0, 0.185, 0.375, 0.0, -0.35, -0.075, 0.2, 0.475, 0.7, 0.725, 0.525, 0.0, 0.0]
                  cd:
                      grid: [-180.0, -175.0, -170.0, -90.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 30.0, 90.0, 180.0]
                      values: [0.02, 0.034, 0.095, 1.6, 0.015, 0.008, 0.0065, 0.008, 0.015, 0.08, 0.45, 1.6, 0.02]
               -  re: 6.0e+6
                  cl:
                      grid: [-180.0, -175.0, -170.0, -90.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 30.0, 90.0, 180.0]
                      values: [0.0, 0.37, 0.75, 0.0, -0.7, -0.15, 0.4, 0.95, 1.4, 1.45, 1.05, 0.0, 0.0]
                  cd:
                      grid: [-180.0, -175.0, -170.0, -90.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 30.0, 90.0, 180.0]
                      values: [0.02, 0.034, 0.095, 1.6, 0.015, 0.008, 0.0065, 0.008, 0.015, 0.08, 0.45, 1.6, 0.02]
control:
    min_rotor_speed: 5.729577951308232
    rated_rotor_speed: 19.671550966158264
    rated_power: 1.5e+6
    fine_pitch: 0.0
    optimal_tsr: 7.5
    max_pitch_limit: 89.95437383553924
    region2_k: 46.058153871750335
    constant_power: 1
