/* fuzz_polar.c: libFuzzer target for the OpenFAST AirfoilInfo reader
 * (ys_polar_load_airfoilinfo), through a file, as the public API takes. */
#include "fuzz_common.h"
#include "yawsweep/polar.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  const char *path = yf_write_input("polar-in.dat", data, size);
  ys_polar p;
  ys_diag d;
  ys_diag_clear(&d);
  const int rc = ys_polar_load_airfoilinfo(path, &p, &d);
  yf_check_diag(rc, &d);
  if (rc == YS_OK) {
    ys_diag cd;
    yf_require(ys_polar_check(&p, "fuzz", &cd) == YS_OK, "a loaded polar fails its check");
    double cl, cd_;
    ys_polar_eval(&p, 0.0, &cl, &cd_);
    ys_polar_eval(&p, 4.0, &cl, &cd_);
  } else {
    yf_require(p.alpha == NULL && p.cl == NULL && p.cd == NULL, "a failed load owns memory");
  }
  ys_polar_free(&p);
  return 0;
}
