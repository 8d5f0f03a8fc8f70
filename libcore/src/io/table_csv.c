/* table_csv.c: the table's CSV export, one row a point, angles in degrees;
 * written under a temporary name and renamed into place. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "yawsweep/angle.h"
#include "yawsweep/table.h"
#include "ys__axis.h"
#include "ys__cell.h"
#include "ys__file.h"

/* A name on a '#' line: control characters as '?', so that the line stays
 * one line whatever the name (a table received from the bus). */
static const char *one_line(const char *s, char *buf, size_t n)
{
  snprintf(buf, n, "%s", s);
  for (char *p = buf; *p; p++)
    if ((unsigned char)*p < 0x20 || *p == 0x7f)
      *p = '?';
  return buf;
}

int ys_table_write_csv(const ys_table *t, const char *path, ys_diag *d)
{
  if (t == NULL || path == NULL || t->cells == NULL)
    return YS_ERR_INVAL;
  char tmp[YS__PATH_LEN + YS__TMP_SUFFIX_LEN];
  if (!ys__tmp_name(path, tmp, sizeof(tmp)))
    return ys_diag_set(d, YS_ERR_IO, path, 0, "", "path too long");
  int rc = YS_OK;
  /* Each axis in file units (degrees once per value, not once per row). */
  static const struct {
    const char *csv;
    int angle;
  } AXES[YS_N_AXES] = {
#define AXIS_ROW(name, angle, key, csv, units, lo, lo_in, hi, hi_in, ln, cm) {csv, angle},
      YS_AXIS_MAP(AXIS_ROW)
#undef AXIS_ROW
  };
  double *ax[YS_N_AXES] = {NULL};
  size_t len[YS_N_AXES];
  for (int a = 0; a < YS_N_AXES; a++) {
    const double *v = ys__table_axis(t, a, &len[a]);
    if ((ax[a] = malloc(len[a] * sizeof(double))) == NULL) {
      rc = YS_ERR_NOMEM;
      goto fail_alloc;
    }
    for (size_t i = 0; i < len[a]; i++)
      ax[a][i] = AXES[a].angle ? ys_angle_deg(v[i]) : v[i];
  }
  FILE *f = fopen(tmp, "w");
  if (f == NULL) {
    rc = ys_diag_set(d, YS_ERR_IO, path, 0, "", "cannot create %s: %s", tmp, strerror(errno));
    goto fail_alloc;
  }
  /* The table's description as '#' lines before the header row (pandas:
   * read_csv(comment='#')): what made it, the turbine, and the files the
   * turbine was read from as sha256sum prints them. */
  char jn[sizeof(t->job_name)], tn[sizeof(t->turbine_name)], sp[YS_SOURCE_PATH_LEN];
  fprintf(f,
          "# yawsweep table: job %s (job_hash %016" PRIx64 "), turbine %s (turbine_hash %016" PRIx64
          "), yawsweep %s\n",
          one_line(t->job_name, jn, sizeof(jn)), t->job_hash,
          one_line(t->turbine_name, tn, sizeof(tn)), t->turbine_hash, ys_version());
  fprintf(f,
          "# turbine: rotor_diameter_m %.17g, hub_height_m %.17g, rated_power_W %.17g, "
          "gearbox_ratio %.17g, tilt_deg %.17g, cone_deg %.17g, k0_Nms2 %.17g\n",
          t->rotor_diameter, t->hub_height, t->rated_power, t->gearbox_ratio, ys_angle_deg(t->tilt),
          ys_angle_deg(t->cone), t->k0);
  for (size_t i = 0; i < t->n_sources; i++)
    fprintf(f, "# turbine_source: %s  %s\n", t->sources[i].sha256,
            one_line(t->sources[i].path, sp, sizeof(sp)));
  /* The axes' columns in YS_AXIS_MAP's order, then the cell's: YS_CELL_MAP's
   * with csv set, in its order; the status's name and the model follow
   * them. */
  for (int a = 0; a < YS_N_AXES; a++)
    fprintf(f, "%s%s", a ? "," : "", AXES[a].csv);
  for (size_t k = 0; k < YS__CELL_N_FIELDS; k++)
    if (ys__cell_fields[k].csv)
      fprintf(f, ",%s", ys__cell_fields[k].name);
  fputs(",status_name,model,induction,skew_correction,bem_options,momentum_closure,controller\n",
        f);
  /* The model on every row (as the point CSV has it), so that a row read
   * alone still says what made it. */
  char bem[sizeof(t->bem)];
  snprintf(bem, sizeof(bem), "%s", t->bem[0] ? t->bem : "-");
  for (char *ch = bem; *ch; ch++)
    if (*ch == ',')
      *ch = '|'; /* drag|tip_loss|hub_loss, as the flags */
  const size_t n = ys_table_points(t);
  for (size_t i = 0; i < n; i++) {
    /* Row i is point i: its axis indices, the last axis fastest. */
    size_t idx[YS_N_AXES], rest = i;
    for (int a = YS_N_AXES - 1; a >= 0; a--) {
      idx[a] = rest % len[a];
      rest /= len[a];
    }
    const ys_cell *c = &t->cells[i];
    const int filled = t->filled[i] != 0;
    const int st = filled ? (int)c->status : YS_CELL_NOT_COMPUTED;
    for (int a = 0; a < YS_N_AXES; a++)
      fprintf(f, "%s%.17g", a ? "," : "", ax[a][idx[a]]);
    for (size_t k = 0; k < YS__CELL_N_FIELDS; k++) {
      const ys__cell_field *fd = &ys__cell_fields[k];
      if (!fd->csv)
        continue;
      if (fd->kind == YS__CELL_DOUBLE) {
        fprintf(f, ",%.17g", filled ? ys__cell_f64(c, fd) : NAN);
      } else if (fd->kind == YS__CELL_STATUS) {
        fprintf(f, ",%d", st);
      } else {
        char fl[256];
        ys_flags_describe(filled ? c->flags : 0u, fl, sizeof(fl));
        for (char *ch = fl; *ch; ch++)
          if (*ch == ',')
            *ch = '|';
        fprintf(f, ",%s", fl);
      }
    }
    fprintf(f, ",%s,%s,%s,%s,%s,%s,%s\n", ys_status_name(st), t->model_name, t->induction, t->skew,
            bem, t->momentum, t->controller[0] ? t->controller : "region2");
  }
  /* A full disk shows up here, not in fprintf's return of each row. */
  const int werr = fflush(f) != 0 || ferror(f) || fsync(fileno(f)) != 0;
  const int e = errno;
  if (fclose(f) != 0 || werr) {
    rc = ys_diag_set(d, YS_ERR_IO, path, 0, "", "cannot write %s: %s", tmp, strerror(e));
    unlink(tmp);
    goto fail_alloc;
  }
  rc = ys__commit_tmp(tmp, path, d);

fail_alloc:
  for (int a = 0; a < YS_N_AXES; a++)
    free(ax[a]);
  return rc;
}
