/* rotor.c: being written. */
