# yawsweep test fixture: a windIO v1 file whose chord has 3 values on a
# grid of 4; `yawsweep turbine` must name the file, the line and the path.
name: bad-windio
assembly:
    number_of_blades: 3
    hub_height: 60.0
components:
    blade:
        outer_shape_bem:
            chord:
                grid: [0.0, 0.3, 0.7, 1.0]
                values: [2.0, 1.5, 1.0]
