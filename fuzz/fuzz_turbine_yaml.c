/* fuzz_turbine_yaml.c: libFuzzer target for the turbine YAML loader
 * (ys_turbine_load_yaml). The input is written as turbine-in.yaml in the
 * scratch folder, beside small AeroDyn (ad.dat), blade (blade.dat),
 * AirfoilInfo (af.dat, af2.dat), ElastoDyn (ed.dat), DISCON (discon.in) and
 * ServoDyn (sd.dat) fixtures, so that the loader's merging of file and
 * inline values is exercised, not only its YAML syntax checks. */
#include <string.h>

#include "fuzz_common.h"
#include "yawsweep/turbine.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  const char *path = yf_write_input("turbine-in.yaml", data, size);
  ys_turbine t;
  ys_diag d;
  ys_diag_clear(&d);
  const int rc = ys_turbine_load_yaml(path, &t, &d);
  yf_check_diag(rc, &d);
  if (rc == YS_OK) {
    ys_diag cd;
    yf_require(ys_turbine_check(&t, "fuzz", &cd) == YS_OK, "a loaded turbine fails its check");
    (void)ys_turbine_hash(&t);
  } else {
    yf_require(t.node_r == NULL && t.polars == NULL, "a failed load owns memory");
  }
  ys_turbine_free(&t);
  return 0;
}
