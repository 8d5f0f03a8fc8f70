/* inflow.c: being written. */
