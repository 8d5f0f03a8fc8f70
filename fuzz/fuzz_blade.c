/* fuzz_blade.c: libFuzzer target for the AeroDyn v15 blade file reader
 * (ys__lines_parse + ys__blade_parse, private to libcore), fed from memory
 * as the private header intends. BlAFID may name airfoils 1 to 3. */
#include <math.h>

#include "fuzz_common.h"
#include "ys__openfast.h"

enum { N_AF = 3 };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  ys__lines l;
  ys_diag d;
  ys_diag_clear(&d);
  int rc = ys__lines_parse((const char *)data, size, "blade.dat", &l, &d);
  yf_check_diag(rc, &d);
  if (rc != YS_OK)
    return 0;
  ys__blade b;
  rc = ys__blade_parse(&l, "blade.dat", N_AF, &b, &d);
  yf_check_diag(rc, &d);
  if (rc == YS_OK) {
    yf_require(b.n >= 2, "fewer than 2 nodes");
    for (size_t k = 0; k < b.n; k++) {
      yf_require(b.span[k] >= 0.0 && (k == 0 || b.span[k] > b.span[k - 1]),
                 "span not increasing from 0");
      yf_require(b.chord[k] > 0.0 && isfinite(b.chord[k]), "chord not positive");
      yf_require(isfinite(b.twist[k]), "twist not finite");
      yf_require(b.afid[k] < N_AF, "BlAFID out of range");
    }
  } else {
    yf_require(b.span == NULL && b.n == 0, "a failed parse owns memory");
  }
  ys__blade_free(&b);
  ys__lines_free(&l);
  return 0;
}
