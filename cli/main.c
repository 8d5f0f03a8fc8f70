/* main.c: the yawsweep command line (being written). */
#include <stdio.h>

#include "yawsweep/status.h"

int main(void)
{
  printf("yawsweep %s\n", ys_version());
  return 0;
}
