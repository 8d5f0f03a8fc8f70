/* builtin.c: being written. */
