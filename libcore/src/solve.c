/* solve.c: being written. */
