/* fuzz_job_yaml.c: libFuzzer target for the job file reader
 * (ys_job_load_yaml). The input is written as job.yaml in the scratch folder,
 * next to the fixture turbine.yaml, so "turbine: turbine.yaml" and
 * "turbine: builtin" both reach a loaded turbine. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "yawsweep/job.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  const char *path = yf_write_input("job.yaml", data, size);
  ys_job job;
  ys_diag d;
  ys_diag_clear(&d);
  const int rc = ys_job_load_yaml(path, &job, &d);
  yf_check_diag(rc, &d);
  if (rc == YS_OK) {
    /* What the reader promises of a loaded job. */
    yf_require(job.output[0] != '\0', "no table path");
    yf_require(ys_job_points(&job) >= 1, "an empty grid");
    const ys_axis *axes[4] = {&job.shear, &job.veer, &job.yaw, &job.gain};
    for (size_t a = 0; a < 4; a++) {
      yf_require(axes[a]->n >= 1 && axes[a]->n <= YS_MAX_AXIS_LEN, "axis length out of range");
      for (size_t i = 0; i < axes[a]->n; i++)
        yf_require(isfinite(axes[a]->v[i]) && (i == 0 || axes[a]->v[i] > axes[a]->v[i - 1]),
                   "an axis not finite and strictly increasing");
    }
    ys_diag cd;
    yf_require(ys_turbine_check(&job.turbine, "fuzz", &cd) == YS_OK, "turbine fails its check");
    (void)ys_job_hash(&job);
  } else {
    yf_require(job.shear.v == NULL && job.veer.v == NULL && job.yaw.v == NULL &&
                   job.gain.v == NULL && job.turbine.node_r == NULL,
               "a failed job owns memory");
  }
  ys_job_free(&job);
  return 0;
}
