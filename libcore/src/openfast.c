/* openfast.c: being written. */
