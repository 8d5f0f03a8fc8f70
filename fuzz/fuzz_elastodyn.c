/* fuzz_elastodyn.c: libFuzzer target for the ElastoDyn reader
 * (ys__lines_parse + ys__elastodyn_parse, private to libcore), from memory. */
#include <math.h>

#include "fuzz_common.h"
#include "ys__openfast.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  ys__lines l;
  ys_diag d;
  ys_diag_clear(&d);
  int rc = ys__lines_parse((const char *)data, size, "ed.dat", &l, &d);
  yf_check_diag(rc, &d);
  if (rc != YS_OK)
    return 0;
  ys__elastodyn ed;
  rc = ys__elastodyn_parse(&l, "ed.dat", &ed, &d);
  yf_check_diag(rc, &d);
  if (rc == YS_OK) {
    yf_require(ed.hub_rad.v < ed.tip_rad.v, "HubRad not below TipRad");
    yf_require(isfinite(ed.z_hub), "hub height not finite");
    yf_require(ed.num_bl.line > 0 && ed.gb_ratio.v > 0.0, "a required key without its line");
  }
  ys__lines_free(&l);
  return 0;
}
