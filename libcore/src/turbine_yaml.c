/* turbine_yaml.c: being written. */
