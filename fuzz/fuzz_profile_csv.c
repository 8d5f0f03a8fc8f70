/* fuzz_profile_csv.c: libFuzzer target for the measured-profile CSV reader
 * (ys_profile_load_csv), through a file, as the public API takes. */
#include <math.h>

#include "fuzz_common.h"
#include "yawsweep/inflow.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  const char *path = yf_write_input("profile-in.csv", data, size);
  ys_profile p;
  ys_diag d;
  ys_diag_clear(&d);
  const int rc = ys_profile_load_csv(path, &p, &d);
  yf_check_diag(rc, &d);
  if (rc == YS_OK) {
    ys_diag cd;
    yf_require(ys_profile_check(&p, NULL, &cd) == YS_OK, "a loaded profile fails its check");
    /* The evaluators the sweep calls on a loaded profile. */
    const double z_hub = p.z[p.n / 2], radius = 0.5 * (p.z[p.n - 1] - p.z[0]) + 1.0;
    double s, a;
    ys_profile_eval(&p, z_hub, radius, z_hub, &s, &a);
    yf_require(isfinite(s) && isfinite(a), "the profile evaluates to a non-finite value");
    double shear;
    (void)ys_profile_fit_shear(&p, z_hub, radius, &shear);
  } else {
    yf_require(p.z == NULL && p.speed == NULL && p.dir == NULL && p.n == 0,
               "a failed load owns memory");
  }
  ys_profile_free(&p);
  return 0;
}
