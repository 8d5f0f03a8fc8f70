/* openfast.c: readers for the OpenFAST input files a turbine YAML may point to
 * (AirfoilInfo polars, AeroDyn v15 main and blade files, ElastoDyn, ServoDyn)
 * and for ROSCO's DISCON.IN, on the text layer of openfast_text.c. They read
 * only the values the model needs, find scalars by key rather than by line
 * number (so that OpenFAST's version-to-version reshuffling of lines does not
 * break them), and name file, line and key in the diagnostic of every value
 * they reject. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "yawsweep/angle.h"
#include "ys__openfast.h"
#include "ys__openfast_text.h"

/* Table lengths (NumAlf, NumBlNds, NumAFfiles) above this are typos. */
#define MAX_ROWS 100000L

/* ServoDyn's VS_Rgn2K is per rpm^2: n_rpm = (30/pi) omega. */
#define RPM_PER_RAD_S (30.0 / M_PI)

/* ys__NAME_read(): the file's lines (ys__lines_read), then ys__NAME_parse()
 * on them; *out is zeroed first, whether or not the file can be read. */
#define YS__READ_THEN_PARSE(name, type)                                                            \
  int ys__##name##_read(const char *path, const ys__ref *ref, type *out, ys_diag *d)               \
  {                                                                                                \
    ys__lines l;                                                                                   \
    memset(out, 0, sizeof(*out));                                                                  \
    int rc = ys__lines_read(path, ref, &l, d);                                                     \
    if (rc != YS_OK)                                                                               \
      return rc;                                                                                   \
    rc = ys__##name##_parse(&l, path, out, d);                                                     \
    ys__lines_free(&l);                                                                            \
    return rc;                                                                                     \
  }

/* 1 when the file has a line with at least one of the n keys. */
static int has_any_key(const ys__lines *l, ys__key_finder find, const ys__key_spec *ks, size_t n)
{
  for (size_t k = 0; k < n; k++) {
    ys__tok t;
    size_t nval;
    if (find(l, ks[k].key, &t, &nval) >= 0)
      return 1;
  }
  return 0;
}

/* ----------------------------------------------------------- AirfoilInfo */

int ys__polar_check_span(const ys_polar *p, const char *file, long line_first, long line_last,
                         const char *field, ys_diag *d)
{
  /* Table angles are written with two decimals; allow far less than that. */
  const double tol = 1e-6 * YS_RAD_PER_DEG;
  if (p->alpha[0] > -M_PI + tol)
    return ys_diag_set(d, YS_ERR_RANGE, file, line_first, field,
                       "polar '%s' starts at %g deg; it must cover [-180, 180] deg (a yawed "
                       "rotor sees any angle of attack)",
                       p->name, ys_angle_deg(p->alpha[0]));
  if (p->alpha[p->n - 1] < M_PI - tol)
    return ys_diag_set(d, YS_ERR_RANGE, file, line_last, field,
                       "polar '%s' ends at %g deg; it must cover [-180, 180] deg (a yawed "
                       "rotor sees any angle of attack)",
                       p->name, ys_angle_deg(p->alpha[p->n - 1]));
  return YS_OK;
}

static const char *const polar_cols[] = {"alpha", "Cl", "Cd"};

int ys__airfoilinfo_parse(const ys__lines *l, const char *path, ys_polar *out, ys_diag *d)
{
  int rc;
  memset(out, 0, sizeof(*out));
  ys__tok v;
  long count_line, n_alf;
  /* The first NumAlf in the file belongs to the first table. */
  if ((rc = ys__need_key(l, path, "NumAlf", &v, &count_line, d)) != YS_OK ||
      (rc = ys__tok_count(&v, path, count_line, "NumAlf", 2, MAX_ROWS, &n_alf, d)) != YS_OK)
    return rc;
  if ((rc = ys_polar_alloc(out, (size_t)n_alf)) != YS_OK)
    return rc;
  ys__path_stem(path, out->name, sizeof(out->name));

  size_t i = (size_t)count_line; /* index of the line after NumAlf */
  long first_line = 0, last_line = 0;
  for (size_t k = 0; k < out->n; k++, i++) {
    double row[3];
    if ((rc = ys__next_row(l, path, &i, k, out->n, "NumAlf", count_line, d)) != YS_OK ||
        (rc = ys__row_numbers(l, path, i, 3, polar_cols, k, out->n, "NumAlf", row, d)) != YS_OK)
      goto fail_table;
    last_line = (long)i + 1;
    if (k == 0)
      first_line = last_line;
    if (k > 0 && !(ys_angle_rad(row[0]) > out->alpha[k - 1])) {
      rc = ys_diag_set(d, YS_ERR_RANGE, path, last_line, "alpha",
                       "angles must be strictly increasing: %g deg follows %g deg", row[0],
                       ys_angle_deg(out->alpha[k - 1]));
      goto fail_table;
    }
    if (row[2] < 0.0) {
      rc = ys_diag_set(d, YS_ERR_RANGE, path, last_line, "Cd", "drag must not be negative, got %g",
                       row[2]);
      goto fail_table;
    }
    out->alpha[k] = ys_angle_rad(row[0]);
    out->cl[k] = row[1];
    out->cd[k] = row[2];
  }
  if ((rc = ys__check_no_extra_row(l, path, i, 3, out->n, "NumAlf", count_line, d)) != YS_OK ||
      (rc = ys__polar_check_span(out, path, first_line, last_line, "alpha", d)) != YS_OK ||
      (rc = ys_polar_check(out, path, d)) != YS_OK)
    goto fail_table;
  return YS_OK;

fail_table:
  ys_polar_free(out);
  return rc;
}

YS__READ_THEN_PARSE(airfoilinfo, ys_polar)

int ys_polar_load_airfoilinfo(const char *path, ys_polar *out, ys_diag *d)
{
  if (path == NULL || out == NULL)
    return ys_diag_set(d, YS_ERR_INVAL, "", 0, "", "no path or no output polar");
  return ys__airfoilinfo_read(path, NULL, out, d);
}

/* ------------------------------------------------------- AeroDyn blade */

enum { B_SPN, B_CRVAC, B_SWPAC, B_CRVANG, B_TWIST, B_CHORD, B_AFID, B_NCOL };
static const char *const blade_cols[B_NCOL] = {"BlSpn",   "BlCrvAC", "BlSwpAC", "BlCrvAng",
                                               "BlTwist", "BlChord", "BlAFID"};

void ys__blade_free(ys__blade *b)
{
  if (b == NULL)
    return;
  free(b->span);
  free(b->chord);
  free(b->twist);
  free(b->afid);
  free(b->crv);
  free(b->swp);
  free(b->crvang);
  memset(b, 0, sizeof(*b));
}

int ys__blade_parse(const ys__lines *l, const char *path, size_t n_af, ys__blade *out, ys_diag *d)
{
  int rc;
  memset(out, 0, sizeof(*out));
  ys__tok v;
  long count_line, n;
  if ((rc = ys__need_key(l, path, "NumBlNds", &v, &count_line, d)) != YS_OK ||
      (rc = ys__tok_count(&v, path, count_line, "NumBlNds", 2, MAX_ROWS, &n, d)) != YS_OK)
    return rc;
  out->span = calloc((size_t)n, sizeof(double));
  out->chord = calloc((size_t)n, sizeof(double));
  out->twist = calloc((size_t)n, sizeof(double));
  out->afid = calloc((size_t)n, sizeof(size_t));
  out->crv = calloc((size_t)n, sizeof(double));
  out->swp = calloc((size_t)n, sizeof(double));
  out->crvang = calloc((size_t)n, sizeof(double));
  if (!out->span || !out->chord || !out->twist || !out->afid || !out->crv || !out->swp ||
      !out->crvang) {
    rc = YS_ERR_NOMEM;
    goto fail_table;
  }
  out->n = (size_t)n;

  /* Two header lines (names, units) sit between NumBlNds and the rows; the
   * names line is checked so that a NumBlNds found in the wrong place, or a
   * reordered table, is not read as data. */
  size_t i = (size_t)count_line;
  for (int h = 0; h < 2; h++, i++) {
    while (i < l->n && (ys__line_comment(l->line[i]) || ys__line_blank(l->line[i])))
      i++;
    if (i >= l->n) {
      rc = ys_diag_set(d, YS_ERR_PARSE, path, count_line, "NumBlNds",
                       "the file ends before the table's two header lines");
      goto fail_table;
    }
    if (h > 0)
      continue;
    ys__tok t[B_NCOL];
    const size_t nt = ys__tok_split(l->line[i], t, B_NCOL);
    for (size_t c = 0; c < B_NCOL; c++)
      if (c >= nt || !ys__tok_is(&t[c], blade_cols[c])) {
        rc = ys_diag_set(d, YS_ERR_PARSE, path, (long)i + 1, blade_cols[c],
                         "expected the column names 'BlSpn BlCrvAC BlSwpAC BlCrvAng BlTwist "
                         "BlChord BlAFID' after NumBlNds; column %zu is not %s",
                         c + 1, blade_cols[c]);
        goto fail_table;
      }
  }

  /* Exactly NumBlNds rows: what follows is not ours (the NREL 5 MW file has a
   * comment and a 20th row after its 19). */
  for (size_t k = 0; k < out->n; k++, i++) {
    double row[B_NCOL];
    if ((rc = ys__next_row(l, path, &i, k, out->n, "NumBlNds", count_line, d)) != YS_OK ||
        (rc = ys__row_numbers(l, path, i, B_NCOL, blade_cols, k, out->n, "NumBlNds", row, d)) !=
            YS_OK)
      goto fail_table;
    const long line = (long)i + 1;
    if (row[B_SPN] < 0.0 || (k > 0 && !(row[B_SPN] > out->span[k - 1]))) {
      rc = ys_diag_set(d, YS_ERR_RANGE, path, line, "BlSpn",
                       k > 0 ? "span stations must be strictly increasing from 0: %g m "
                               "follows %g m"
                             : "span stations must be strictly increasing from 0: %g m",
                       row[B_SPN], k > 0 ? out->span[k - 1] : 0.0);
      goto fail_table;
    }
    if (!(row[B_CHORD] > 0.0)) {
      rc = ys_diag_set(d, YS_ERR_RANGE, path, line, "BlChord", "chord must be positive, got %g m",
                       row[B_CHORD]);
      goto fail_table;
    }
    if (fabs(row[B_TWIST]) > 180.0) {
      rc = ys_diag_set(d, YS_ERR_RANGE, path, line, "BlTwist",
                       "twist %g deg is outside [-180, 180]", row[B_TWIST]);
      goto fail_table;
    }
    const double id = row[B_AFID];
    if (id != floor(id) || id < 1.0 || id > (double)n_af) {
      rc = ys_diag_set(d, YS_ERR_RANGE, path, line, "BlAFID",
                       "airfoil %g is not one of the %zu airfoils (1 to %zu)", id, n_af, n_af);
      goto fail_table;
    }
    out->span[k] = row[B_SPN];
    out->chord[k] = row[B_CHORD];
    out->twist[k] = ys_angle_rad(row[B_TWIST]);
    out->afid[k] = (size_t)id - 1;
    /* The curvature as AeroDyn takes it: the offsets place the node,
     * BlCrvAng leans it (docs/model.md, "Rotor geometry"). */
    out->crv[k] = row[B_CRVAC];
    out->swp[k] = row[B_SWPAC];
    out->crvang[k] = ys_angle_rad(row[B_CRVANG]);
  }
  return YS_OK;

fail_table:
  ys__blade_free(out);
  return rc;
}

/* ------------------------------------------------------- AeroDyn main */

void ys__aerodyn_free(ys__aerodyn *a)
{
  if (a == NULL)
    return;
  if (a->af)
    for (size_t i = 0; i < a->n_af; i++)
      ys_polar_free(&a->af[i]);
  free(a->af);
  ys__blade_free(&a->blade);
  free(a->blade_path);
  memset(a, 0, sizeof(*a));
}

/* AirDens may be "default" in OpenFAST 3 and later (the .fst's
 * environmental conditions supply it); that leaves the density to the
 * .fst or the YAML, and *default_line says where AeroDyn said so. */
static int read_air_dens(const ys__lines *l, const char *path, ys__value *out, long *default_line,
                         ys_diag *d)
{
  ys__tok v;
  long line;
  int rc = ys__need_key(l, path, "AirDens", &v, &line, d);
  if (rc != YS_OK)
    return rc;
  out->line = 0;
  if (ys__tok_is(&v, "default") || ys__tok_is(&v, "\"default\""))
    return *default_line = line, YS_OK;
  if ((rc = ys__tok_number(&v, path, line, "AirDens", &out->v, d)) != YS_OK)
    return rc;
  if (!(out->v > 0.0 && out->v <= 10.0))
    return ys_diag_set(d, YS_ERR_RANGE, path, line, "AirDens", "%g kg/m^3 is outside (0, 10]",
                       out->v);
  out->line = line;
  return YS_OK;
}

/* The polar reader takes alpha, Cl, Cd from columns 1, 2, 3; an AeroDyn file
 * that moves them elsewhere would be read wrongly, so it is refused. */
static int check_incols(const ys__lines *l, const char *path, ys_diag *d)
{
  static const char *const key[3] = {"InCol_Alfa", "InCol_Cl", "InCol_Cd"};
  for (int c = 0; c < 3; c++) {
    ys__tok v;
    size_t nval;
    const long i = ys__find_openfast_key(l, key[c], &v, &nval);
    double x;
    if (i < 0)
      continue;
    int rc = ys__tok_number(&v, path, i + 1, key[c], &x, d);
    if (rc != YS_OK)
      return rc;
    if (x != c + 1)
      return ys_diag_set(d, YS_ERR_UNSUPPORTED, path, i + 1, key[c],
                         "is %g; only the column order alpha, Cl, Cd (1, 2, 3) is supported", x);
  }
  return YS_OK;
}

/* NumAFfiles quoted names, the first on the AFNames line, one per line after
 * it; each is an AirfoilInfo file relative to the AeroDyn file. */
static int read_afnames(const ys__lines *l, const char *path, ys__aerodyn *out, ys_diag *d)
{
  int rc;
  ys__tok v, name;
  long count_line, n, names_line;
  if ((rc = ys__need_key(l, path, "NumAFfiles", &v, &count_line, d)) != YS_OK ||
      (rc = ys__tok_count(&v, path, count_line, "NumAFfiles", 1, MAX_ROWS, &n, d)) != YS_OK ||
      (rc = ys__need_key(l, path, "AFNames", &name, &names_line, d)) != YS_OK)
    return rc;
  out->af = calloc((size_t)n, sizeof(ys_polar));
  if (!out->af)
    return YS_ERR_NOMEM;
  out->n_af = (size_t)n;
  size_t i = (size_t)names_line - 1;
  for (size_t k = 0; k < out->n_af; k++) {
    if (k > 0) {
      for (i++; i < l->n && (ys__line_comment(l->line[i]) || ys__line_blank(l->line[i])); i++)
        ;
      if (i >= l->n)
        return ys_diag_set(d, YS_ERR_PARSE, path, count_line, "NumAFfiles",
                           "%zu airfoil names follow AFNames, not %zu: the file ends", k,
                           out->n_af);
      if (ys__tok_split(l->line[i], &name, 1) != 1)
        name.n = 0;
    }
    if (!ys__tok_quoted(&name)) {
      if (k == 0)
        return ys_diag_set(d, YS_ERR_PARSE, path, names_line, "AFNames",
                           "expected a quoted file name, found '%.*s'", YS__TOKF(&name));
      return ys_diag_set(d, YS_ERR_PARSE, path, count_line, "NumAFfiles",
                         "%zu airfoil names follow AFNames, not %zu: line %zu is not a quoted "
                         "file name",
                         k, out->n_af, i + 1);
    }
    char *rel = ys__tok_unquote(&name);
    char *af_path = rel ? ys__path_resolve(path, rel) : NULL;
    free(rel);
    if (!af_path)
      return YS_ERR_NOMEM;
    const ys__ref ref = {path, (long)i + 1, "AFNames"};
    rc = ys__airfoilinfo_read(af_path, &ref, &out->af[k], d);
    free(af_path);
    if (rc != YS_OK)
      return rc;
  }
  return YS_OK;
}

static int read_blade(const ys__lines *l, const char *path, size_t n_af, ys__aerodyn *out,
                      ys_diag *d)
{
  ys__tok v;
  long line;
  int rc = ys__need_key(l, path, "ADBlFile(1)", &v, &line, d);
  if (rc != YS_OK)
    return rc;
  if (!ys__tok_quoted(&v))
    return ys_diag_set(d, YS_ERR_PARSE, path, line, "ADBlFile(1)",
                       "expected a quoted file name, found '%.*s'", YS__TOKF(&v));
  char *rel = ys__tok_unquote(&v);
  out->blade_path = rel ? ys__path_resolve(path, rel) : NULL;
  free(rel);
  if (!out->blade_path)
    return YS_ERR_NOMEM;
  const ys__ref ref = {path, line, "ADBlFile(1)"};
  ys__lines bl;
  if ((rc = ys__lines_read(out->blade_path, &ref, &bl, d)) != YS_OK)
    return rc;
  rc = ys__blade_parse(&bl, out->blade_path, n_af, &out->blade, d);
  ys__lines_free(&bl);
  return rc;
}

int ys__aerodyn_read(const char *path, const ys__ref *ref, size_t n_af_inline, int want_blade,
                     ys__aerodyn *out, ys_diag *d)
{
  int rc;
  ys__lines l;
  memset(out, 0, sizeof(*out));
  if ((rc = ys__lines_read(path, ref, &l, d)) != YS_OK)
    return rc;
  if ((rc = read_air_dens(&l, path, &out->air_dens, &out->air_dens_default, d)) != YS_OK)
    goto fail_parse;
  if (n_af_inline == 0 &&
      ((rc = check_incols(&l, path, d)) != YS_OK || (rc = read_afnames(&l, path, out, d)) != YS_OK))
    goto fail_parse;
  if (want_blade &&
      (rc = read_blade(&l, path, n_af_inline ? n_af_inline : out->n_af, out, d)) != YS_OK)
    goto fail_parse;
  ys__lines_free(&l);
  return YS_OK;

fail_parse:
  ys__lines_free(&l);
  ys__aerodyn_free(out);
  return rc;
}

/* ------------------------------------------------------------ ElastoDyn */

#define ED(field) offsetof(ys__elastodyn, field)
static const ys__key_spec elastodyn_keys[] = {
    {"NumBl", ED(num_bl), 1, 20, YS__KS_INT},
    {"TipRad", ED(tip_rad), 0, 1000, YS__KS_LO_OPEN},
    {"HubRad", ED(hub_rad), 0, 1000, 0},
    {"PreCone(1)", ED(precone), -90, 90, YS__KS_DEGREES},
    {"ShftTilt", ED(shft_tilt), -90, 90, YS__KS_DEGREES},
    {"TowerHt", ED(tower_ht), 0, 2000, 0},
    {"Twr2Shft", ED(twr2shft), -100, 100, 0},
    {"OverHang", ED(overhang), -100, 100, 0},
    {"GBRatio", ED(gb_ratio), 0, 1e4, YS__KS_LO_OPEN},
};
#undef ED

int ys__elastodyn_parse(const ys__lines *l, const char *path, ys__elastodyn *out, ys_diag *d)
{
  memset(out, 0, sizeof(*out));
  int rc = ys__read_keys(l, path, ys__find_openfast_key, elastodyn_keys,
                         sizeof(elastodyn_keys) / sizeof(elastodyn_keys[0]), out, d);
  if (rc != YS_OK)
    return rc;
  if (!(out->hub_rad.v < out->tip_rad.v))
    return ys_diag_set(d, YS_ERR_RANGE, path, out->hub_rad.line, "HubRad",
                       "%g m must be below TipRad (%g m, line %ld)", out->hub_rad.v, out->tip_rad.v,
                       out->tip_rad.line);
  /* ElastoDyn's own hub height: the shaft meets the yaw axis Twr2Shft above
   * the tower top and the apex sits OverHang along the tilted shaft. */
  out->z_hub = out->tower_ht.v + out->twr2shft.v + out->overhang.v * sin(out->shft_tilt.v);
  return YS_OK;
}

YS__READ_THEN_PARSE(elastodyn, ys__elastodyn)

/* --------------------------------------------------------------- DISCON */

#define DC(field) offsetof(ys__discon, field)
static const ys__key_spec discon_keys[] = {
    {"VS_ControlMode", DC(mode), 0, 10, YS__KS_INT | YS__KS_OPTIONAL},
    {"VS_Rgn2K", DC(vs_rgn2k), 0, 1e12, YS__KS_LO_OPEN | YS__KS_OPTIONAL},
    {"WE_GearboxRatio", DC(gb_ratio), 0, 1e4, YS__KS_LO_OPEN | YS__KS_OPTIONAL},
    {"VS_GenEff", DC(gen_eff), 0, 100, YS__KS_LO_OPEN | YS__KS_OPTIONAL},
    {"VS_RtPwr", DC(rt_pwr), 0, 1e10, YS__KS_LO_OPEN | YS__KS_OPTIONAL},
    {"VS_RefSpd", DC(ref_spd), 0, 1e5, YS__KS_LO_OPEN | YS__KS_OPTIONAL},
    {"VS_MinOMSpd", DC(min_spd), 0, 1e5, YS__KS_OPTIONAL},
    {"VS_TSRopt", DC(tsr_opt), 0, 100, YS__KS_LO_OPEN | YS__KS_OPTIONAL},
    {"VS_RtTq", DC(rt_tq), 0, 1e12, YS__KS_LO_OPEN | YS__KS_OPTIONAL},
    {"VS_ConstPower", DC(const_power), 0, 1, YS__KS_INT | YS__KS_OPTIONAL},
    {"PC_RefSpd", DC(pc_ref_spd), 0, 1e5, YS__KS_LO_OPEN | YS__KS_OPTIONAL},
    {"PC_FinePit", DC(pc_fine_pit), -M_PI / 2, M_PI / 2, YS__KS_OPTIONAL},
    {"PC_MaxPit", DC(pc_max_pit), -M_PI / 2, M_PI / 2, YS__KS_OPTIONAL},
    {"PS_Mode", DC(ps_mode), 0, 10, YS__KS_INT | YS__KS_OPTIONAL},
};
#undef DC

/* PS_WindSpeeds and PS_BldPitchMin, PS_BldPitchMin_N values each, when the
 * minimum-pitch schedule is on (PS_Mode > 0). */
static int discon_ps(const ys__lines *l, const char *path, ys__discon *out, ys_diag *d)
{
  if (out->ps_mode.line == 0 || out->ps_mode.v == 0.0)
    return YS_OK;
  ys__tok v;
  size_t nval;
  long ln = ys__find_discon_key(l, "PS_BldPitchMin_N", &v, &nval);
  if (ln < 0)
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, "PS_BldPitchMin_N",
                       "no line with the key 'PS_BldPitchMin_N', which PS_Mode %g needs",
                       out->ps_mode.v);
  long n;
  int rc = ys__tok_count(&v, path, ln + 1, "PS_BldPitchMin_N", 1, 128, &n, d);
  if (rc != YS_OK)
    return rc;
  static const char *const keys[2] = {"PS_WindSpeeds", "PS_BldPitchMin"};
  double *dst[2] = {out->ps_wind, out->ps_pitch};
  for (int k = 0; k < 2; k++) {
    ys__tok t[129];
    ln = ys__find_discon_key(l, keys[k], &v, &nval);
    if (ln < 0)
      return ys_diag_set(d, YS_ERR_PARSE, path, 0, keys[k],
                         "no line with the key '%s', which PS_Mode %g needs", keys[k],
                         out->ps_mode.v);
    const size_t got = ys__tok_split(l->line[ln], t, 129);
    if ((long)got != n)
      return ys_diag_set(d, YS_ERR_PARSE, path, ln + 1, keys[k],
                         "%s%zu values, PS_BldPitchMin_N says %ld", got > 128 ? "more than " : "",
                         got > 128 ? (size_t)128 : got, n);
    for (long i = 0; i < n; i++)
      if ((rc = ys__tok_number(&t[i], path, ln + 1, keys[k], &dst[k][i], d)) != YS_OK)
        return rc;
    if (k == 0)
      out->ps_line = ln + 1;
  }
  for (long i = 0; i < n; i++) {
    if (i > 0 && !(out->ps_wind[i] > out->ps_wind[i - 1]))
      return ys_diag_set(d, YS_ERR_RANGE, path, out->ps_line, "PS_WindSpeeds",
                         "value %ld (%g m/s) is not above the one before it", i + 1,
                         out->ps_wind[i]);
    if (!(fabs(out->ps_pitch[i]) <= M_PI / 2))
      return ys_diag_set(d, YS_ERR_RANGE, path, out->ps_line, "PS_BldPitchMin",
                         "value %ld (%g rad) is outside [-pi/2, pi/2]", i + 1, out->ps_pitch[i]);
  }
  out->ps_n = (size_t)n;
  return YS_OK;
}

int ys__discon_mode_is_k_omega2(double mode)
{
  return mode == 1.0 || mode == 3.0 || mode == 4.0;
}

int ys__discon_parse(const ys__lines *l, const char *path, ys__discon *out, ys_diag *d)
{
  memset(out, 0, sizeof(*out));
  if (!has_any_key(l, ys__find_discon_key, discon_keys,
                   sizeof(discon_keys) / sizeof(discon_keys[0])))
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, "",
                       "holds none of the DISCON keys the model reads (VS_ControlMode, VS_Rgn2K, "
                       "VS_RtPwr, VS_RefSpd, ... as \"value ! Key\" lines): it is not a ROSCO "
                       "DISCON.IN file");
  int rc = ys__read_keys(l, path, ys__find_discon_key, discon_keys,
                         sizeof(discon_keys) / sizeof(discon_keys[0]), out, d);
  return rc != YS_OK ? rc : discon_ps(l, path, out, d);
}

YS__READ_THEN_PARSE(discon, ys__discon)

/* ------------------------------------------------------------- ServoDyn */

/* VS_Rgn2K's range is open here: the block is often filled with 9999.9 when
 * unused, and whether it is used is decided in ys__servodyn_gain_hss(). */
#define SD(field) offsetof(ys__servodyn, field)
static const ys__key_spec servodyn_keys[] = {
    {"VSContrl", SD(vscontrl), 0, 10, YS__KS_INT},
    {"VS_Rgn2K", SD(vs_rgn2k), -DBL_MAX, DBL_MAX, 0},
    {"GenEff", SD(gen_eff), 0, 100, YS__KS_OPTIONAL},
    {"VS_RtGnSp", SD(rt_gn_sp), -DBL_MAX, DBL_MAX, YS__KS_OPTIONAL},
    {"VS_RtTq", SD(rt_tq), -DBL_MAX, DBL_MAX, YS__KS_OPTIONAL},
    {"VS_Rgn2Sp", SD(rgn2_sp), -DBL_MAX, DBL_MAX, YS__KS_OPTIONAL},
};
#undef SD

/* A quoted file name under `key` (an OpenFAST-layout line) into buf as
 * written; absent or "unused" leave buf "" and *line 0 (or the key's line
 * for "unused"). @retval YS_OK, YS_ERR_PARSE (not quoted), YS_ERR_RANGE (too
 * long) */
static int quoted_path(const ys__lines *l, const char *path, const char *key, char *buf, size_t n,
                       long *line, ys_diag *d)
{
  buf[0] = '\0';
  *line = 0;
  ys__tok v;
  size_t nval;
  const long i = ys__find_openfast_key(l, key, &v, &nval);
  if (i < 0)
    return YS_OK;
  if (!ys__tok_quoted(&v))
    return ys_diag_set(d, YS_ERR_PARSE, path, i + 1, key,
                       "expected a quoted file name, found '%.*s'", YS__TOKF(&v));
  if (v.n - 2 >= n)
    return ys_diag_set(d, YS_ERR_RANGE, path, i + 1, key, "the file name is longer than %zu bytes",
                       n - 1);
  memcpy(buf, v.p + 1, v.n - 2);
  buf[v.n - 2] = '\0';
  if (strcasecmp(buf, "unused") == 0 || buf[0] == '\0')
    buf[0] = '\0';
  else
    *line = i + 1;
  return YS_OK;
}

int ys__servodyn_parse(const ys__lines *l, const char *path, ys__servodyn *out, ys_diag *d)
{
  memset(out, 0, sizeof(*out));
  const size_t n = sizeof(servodyn_keys) / sizeof(servodyn_keys[0]);
  if (!has_any_key(l, ys__find_openfast_key, servodyn_keys, n))
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, "",
                       "holds none of the ServoDyn keys the model reads (VSContrl, VS_Rgn2K, "
                       "GenEff, VS_RtGnSp, VS_RtTq, VS_Rgn2Sp as \"value Key\" lines): it is "
                       "not an OpenFAST ServoDyn file");
  int rc = ys__read_keys(l, path, ys__find_openfast_key, servodyn_keys, n, out, d);
  if (rc != YS_OK)
    return rc;
  return quoted_path(l, path, "DLL_InFile", out->dll_in_file, sizeof(out->dll_in_file),
                     &out->dll_in_line, d);
}

YS__READ_THEN_PARSE(servodyn, ys__servodyn)

/* ------------------------------------------------------------------ .fst */

#define FS(field) offsetof(ys__fst, field)
static const ys__key_spec fst_keys[] = {
    {"CompElast", FS(comp_elast), 0, 10, YS__KS_INT | YS__KS_OPTIONAL},
    {"CompAero", FS(comp_aero), 0, 10, YS__KS_INT | YS__KS_OPTIONAL},
    {"CompServo", FS(comp_servo), 0, 10, YS__KS_INT | YS__KS_OPTIONAL},
    {"AirDens", FS(air_dens), 0, 10, YS__KS_LO_OPEN | YS__KS_OPTIONAL},
};
#undef FS

int ys__fst_parse(const ys__lines *l, const char *path, ys__fst *out, ys_diag *d)
{
  memset(out, 0, sizeof(*out));
  static const struct {
    const char *key;
    size_t off;
  } files[3] = {{"EDFile", offsetof(ys__fst, ed)},
                {"AeroFile", offsetof(ys__fst, ad)},
                {"ServoFile", offsetof(ys__fst, sd)}};
  int found = 0;
  for (int k = 0; k < 3; k++) {
    ys__tok v;
    size_t nval;
    found |= ys__find_openfast_key(l, files[k].key, &v, &nval) >= 0;
  }
  if (!found)
    return ys_diag_set(d, YS_ERR_PARSE, path, 0, "",
                       "holds none of the keys EDFile, AeroFile and ServoFile: it is not an "
                       "OpenFAST primary input file (.fst)");
  int rc = ys__read_keys(l, path, ys__find_openfast_key, fst_keys,
                         sizeof(fst_keys) / sizeof(fst_keys[0]), out, d);
  for (int k = 0; rc == YS_OK && k < 3; k++) {
    struct ys__fst_file *f = (struct ys__fst_file *)((char *)out + files[k].off);
    rc = quoted_path(l, path, files[k].key, f->rel, sizeof(f->rel), &f->line, d);
  }
  return rc;
}

YS__READ_THEN_PARSE(fst, ys__fst)

int ys__servodyn_gain_hss(const ys__servodyn *s, const char *path, double *k_hss, ys_diag *d)
{
  if (s->vscontrl.v != 1.0)
    return ys_diag_set(d, YS_ERR_UNSUPPORTED, path, s->vs_rgn2k.line, "VS_Rgn2K",
                       "VSContrl is %g (line %ld), not 1 (simple VS), so VS_Rgn2K = %g is not "
                       "the controller's gain; use discon: (the controller's DISCON.IN) or "
                       "gain: / gain_generator: in the turbine YAML",
                       s->vscontrl.v, s->vscontrl.line, s->vs_rgn2k.v);
  if (!(s->vs_rgn2k.v > 0.0))
    return ys_diag_set(d, YS_ERR_RANGE, path, s->vs_rgn2k.line, "VS_Rgn2K",
                       "the Region-2 gain must be positive, got %g N m/rpm^2", s->vs_rgn2k.v);
  /* T = K n^2 with n = (30/pi) omega in rpm, so K per (rad/s)^2 is K (30/pi)^2. */
  *k_hss = s->vs_rgn2k.v * RPM_PER_RAD_S * RPM_PER_RAD_S;
  return YS_OK;
}
