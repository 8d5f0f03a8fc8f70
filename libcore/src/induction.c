/* induction.c: being written. */
