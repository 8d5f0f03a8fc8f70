/* fuzz_aerodyn.c: libFuzzer target for the AeroDyn v15 main file reader
 * (ys__aerodyn_read, private to libcore). The input is written as
 * aerodyn-in.dat beside the AirfoilInfo and blade fixtures, so its AFNames
 * and ADBlFile(1) may name files that exist. The first byte picks the
 * caller's options (inline airfoils or not, blade wanted or not), as the
 * turbine loader varies them; the rest is the file. */
#include <math.h>

#include "fuzz_common.h"
#include "ys__openfast.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size < 1)
    return 0;
  const size_t n_af_inline = data[0] & 3; /* 0: the file's AFNames */
  const int want_blade = (data[0] & 4) == 0;
  const char *path = yf_write_input("aerodyn-in.dat", data + 1, size - 1);
  ys__aerodyn ad;
  ys_diag d;
  ys_diag_clear(&d);
  const int rc = ys__aerodyn_read(path, NULL, n_af_inline, want_blade, &ad, &d);
  yf_check_diag(rc, &d);
  if (rc == YS_OK) {
    yf_require(ad.air_dens.line == 0 || (ad.air_dens.v > 0.0 && isfinite(ad.air_dens.v)),
               "AirDens not positive");
    ys_diag cd;
    for (size_t i = 0; i < ad.n_af; i++)
      yf_require(ys_polar_check(&ad.af[i], "fuzz", &cd) == YS_OK, "an airfoil fails its check");
    const size_t n_af = n_af_inline ? n_af_inline : ad.n_af;
    for (size_t k = 0; k < ad.blade.n; k++)
      yf_require(ad.blade.afid[k] < n_af, "BlAFID out of range");
    yf_require(!want_blade || ad.blade.n >= 2, "no blade though one was asked for");
  } else {
    yf_require(ad.af == NULL && ad.blade.span == NULL && ad.blade_path == NULL,
               "a failed read owns memory");
  }
  ys__aerodyn_free(&ad);
  return 0;
}
