/* turbine_yaml.c: the turbine YAML loader (docs/files.md). A turbine
 * is assembled from the OpenFAST/ROSCO files the YAML points to (openfast.c)
 * and from inline keys, which override file values; the result is checked
 * with ys_turbine_check(). libyaml's document API gives every node its line,
 * so each rejected value is named by file, line and key. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <yaml.h>

#include "yawsweep/angle.h"
#include "yawsweep/turbine.h"
#include "ys__openfast.h"
#include "ys__sources.h"
#include "ys__turbine_yaml.h"
#include "ys__yaml.h"

/* The names double as ys_turbine_check()'s field names, which is how a
 * failed check is traced back to the line that gave the value. */
static const char *const key_name[K_COUNT] = {"name",
                                              "aerodyn",
                                              "elastodyn",
                                              "discon",
                                              "servodyn",
                                              "blades",
                                              "tip_radius",
                                              "hub_radius",
                                              "hub_height",
                                              "air_density",
                                              "gearbox_ratio",
                                              "gain",
                                              "gain_generator",
                                              "pitch_deg",
                                              "precone_deg",
                                              "tilt_deg",
                                              "airfoils",
                                              "blade",
                                              "rated_power",
                                              "rated_rotor_speed_rpm",
                                              "min_rotor_speed_rpm",
                                              "tsr_opt",
                                              "generator_efficiency",
                                              "rated_torque",
                                              "pitch_rotor_speed_rpm",
                                              "max_pitch_deg",
                                              "constant_power",
                                              "cut_out_wind_speed",
                                              "peak_shaving",
                                              "fst",
                                              "windio"};

#define RAD_S_PER_RPM (M_PI / 30.0)

static void loader_free(loader *L)
{
  free(L->ed_path);
  free(L->ad_path);
  free(L->dc_path);
  free(L->sd_path);
  free(L->fst_path);
  free(L->wi_path);
  ys__aerodyn_free(&L->ad);
  ys__windio_free(&L->wi);
}

/* ----------------------------------------------------------------- keys */

static int collect_keys(loader *L, yaml_node_t *root)
{
  for (int i = 0; i < K_COUNT; i++)
    L->key[i].name = key_name[i];
  /* A .fst or windIO file given directly has no turbine YAML keys. */
  return root && !L->direct_windio ? ys__yaml_keys(&L->r, root, "", "<turbine>", L->key, K_COUNT)
                                   : YS_OK;
}

/* ---------------------------------------------------------------- files */

/* The path under key `id`, resolved against the YAML's folder. */
static int key_path(const loader *L, int id, char **out)
{
  const char *s = NULL;
  int rc = ys__yaml_text(&L->r, L->key[id].value, key_name[id], &s);
  if (rc != YS_OK)
    return rc;
  if (*s == '\0')
    return ys__yaml_error(&L->r, YS_ERR_PARSE, L->key[id].value, key_name[id],
                          "expected a file path");
  *out = ys__path_resolve(L->path, s);
  return *out ? YS_OK : YS_ERR_NOMEM;
}

/* A reader's "not a DISCON/ServoDyn file" (line 0 of the file) says who
 * named the file, since that is the line to fix. */
static int named_by(int rc, const ys__ref *ref, ys_diag *d)
{
  if (rc == YS_ERR_PARSE && d != NULL && d->line == 0 && d->field[0] == '\0') {
    const size_t used = strlen(d->msg);
    snprintf(d->msg + used, sizeof(d->msg) - used, " (named at %s:%ld: %s)", ref->file, ref->line,
             ref->key);
  }
  return rc;
}

/* `rel` as written in `ref`'s file, resolved against that file's folder as
 * OpenFAST does; the file is recorded as F_* for the trace. */
static int deck_path(loader *L, int f, const ys__ref *ref, const char *rel, char **out)
{
  if ((*out = ys__path_resolve(ref->file, rel)) == NULL)
    return YS_ERR_NOMEM;
  L->named[f] = (origin){ref->file, ref->line, ref->key};
  return YS_OK;
}

/* The deck's .fst, when the YAML names one (fst:) or is one (direct). */
static int read_fst(loader *L)
{
  int rc;
  ys__ref ref = {L->path, L->key[K_FST].line, "fst"};
  if (L->key[K_FST].value) {
    if ((rc = key_path(L, K_FST, &L->fst_path)) != YS_OK)
      return rc;
    L->named[F_FST] = (origin){L->path, L->key[K_FST].line, "fst"};
  } else if (L->direct) {
    if ((L->fst_path = strdup(L->path)) == NULL)
      return YS_ERR_NOMEM;
    L->named[F_FST] = (origin){NULL, 0, "the command line or job"};
  } else {
    return YS_OK;
  }
  return ys__fst_read(L->fst_path, L->direct ? NULL : &ref, &L->fst, L->d);
}

/* A .fst switch that is absent counts as on (the module is used). */
static int fst_uses(const ys__value *sw, double on)
{
  return sw->line == 0 || sw->v == on;
}

/* The windIO file, when the YAML names one (windio:) or is one (direct).
 * It describes the whole rotor, so it does not mix with an OpenFAST deck's
 * rotor files; a controller file (discon:, servodyn:) may go with it. */
static int read_windio(loader *L)
{
  int rc;
  if (L->direct_windio) {
    if ((L->wi_path = strdup(L->path)) == NULL)
      return YS_ERR_NOMEM;
    L->named[F_WI] = (origin){NULL, 0, "the command line or job"};
    return ys__windio_read(L->path, L->doc, NULL, &L->wi, L->d);
  }
  if (!L->key[K_WINDIO].value)
    return YS_OK;
  static const int rotor_keys[] = {K_FST, K_AERODYN, K_ELASTODYN};
  for (size_t i = 0; i < sizeof(rotor_keys) / sizeof(rotor_keys[0]); i++)
    if (L->key[rotor_keys[i]].value)
      return ys__yaml_error(&L->r, YS_ERR_PARSE, L->key[rotor_keys[i]].value,
                            key_name[rotor_keys[i]],
                            "give windio: or %s:, not both (windio: is on line %ld)",
                            key_name[rotor_keys[i]], L->key[K_WINDIO].line);
  if ((rc = key_path(L, K_WINDIO, &L->wi_path)) != YS_OK)
    return rc;
  L->named[F_WI] = (origin){L->path, L->key[K_WINDIO].line, "windio"};
  const ys__ref ref = {L->path, L->key[K_WINDIO].line, "windio"};
  return ys__windio_read(L->wi_path, NULL, &ref, &L->wi, L->d);
}

static int read_files(loader *L)
{
  int rc;
  if ((rc = read_windio(L)) != YS_OK)
    return rc;
  if (L->key[K_DISCON].value && L->key[K_SERVODYN].value)
    return ys__yaml_error(&L->r, YS_ERR_PARSE, L->key[K_SERVODYN].value, "servodyn",
                          "give discon: or servodyn:, not both (discon: is on line %ld)",
                          L->key[K_DISCON].line);
  if ((rc = read_fst(L)) != YS_OK)
    return rc;
  const ys__fst *fst = &L->fst;
  /* The YAML's file keys replace the .fst's files one by one; discon: or
   * servodyn: replaces the .fst's ServoDyn and its controller both. */
  ys__ref ref = {L->path, L->key[K_ELASTODYN].line, "elastodyn"};
  if (L->key[K_ELASTODYN].value) {
    if ((rc = key_path(L, K_ELASTODYN, &L->ed_path)) != YS_OK)
      return rc;
    L->named[F_ED] = (origin){L->path, L->key[K_ELASTODYN].line, "elastodyn"};
  } else if (L->fst_path && fst->ed.line) {
    ref = (ys__ref){L->fst_path, fst->ed.line, "EDFile"};
    if ((rc = deck_path(L, F_ED, &ref, fst->ed.rel, &L->ed_path)) != YS_OK)
      return rc;
  }
  if (L->ed_path && (rc = ys__elastodyn_read(L->ed_path, &ref, &L->ed, L->d)) != YS_OK)
    return rc;

  ref = (ys__ref){L->path, L->key[K_AERODYN].line, "aerodyn"};
  if (L->key[K_AERODYN].value) {
    if ((rc = key_path(L, K_AERODYN, &L->ad_path)) != YS_OK)
      return rc;
    L->named[F_AD] = (origin){L->path, L->key[K_AERODYN].line, "aerodyn"};
  } else if (L->fst_path && fst->ad.line && fst_uses(&fst->comp_aero, 2.0)) {
    ref = (ys__ref){L->fst_path, fst->ad.line, "AeroFile"};
    if ((rc = deck_path(L, F_AD, &ref, fst->ad.rel, &L->ad_path)) != YS_OK)
      return rc;
  }
  if (L->ad_path) {
    /* Inline airfoils replace AFNames (then BlAFID indexes them), an inline
     * blade replaces the blade file: neither is read when replaced. */
    size_t n_af_inline = 0;
    if (L->key[K_AIRFOILS].value) {
      if ((rc = ys__yaml_list(&L->r, L->key[K_AIRFOILS].value, "airfoils", "of airfoils")) != YS_OK)
        return rc;
      if ((n_af_inline = ys__yaml_len(L->key[K_AIRFOILS].value)) == 0)
        return ys__yaml_error(&L->r, YS_ERR_RANGE, L->key[K_AIRFOILS].value, "airfoils",
                              "the list is empty");
    }
    if ((rc = ys__aerodyn_read(L->ad_path, &ref, n_af_inline, L->key[K_BLADE].value == NULL, &L->ad,
                               L->d)) != YS_OK)
      return rc;
  }

  if (L->key[K_DISCON].value) {
    if ((rc = key_path(L, K_DISCON, &L->dc_path)) != YS_OK)
      return rc;
    L->named[F_DC] = (origin){L->path, L->key[K_DISCON].line, "discon"};
    ref = (ys__ref){L->path, L->key[K_DISCON].line, "discon"};
    return named_by(ys__discon_read(L->dc_path, &ref, &L->dc, L->d), &ref, L->d);
  }
  ref = (ys__ref){L->path, L->key[K_SERVODYN].line, "servodyn"};
  if (L->key[K_SERVODYN].value) {
    if ((rc = key_path(L, K_SERVODYN, &L->sd_path)) != YS_OK)
      return rc;
    L->named[F_SD] = (origin){L->path, L->key[K_SERVODYN].line, "servodyn"};
  } else if (L->fst_path && fst->sd.line && fst_uses(&fst->comp_servo, 1.0)) {
    ref = (ys__ref){L->fst_path, fst->sd.line, "ServoFile"};
    if ((rc = deck_path(L, F_SD, &ref, fst->sd.rel, &L->sd_path)) != YS_OK)
      return rc;
  }
  if (L->sd_path == NULL)
    return YS_OK;
  if ((rc = named_by(ys__servodyn_read(L->sd_path, &ref, &L->sd, L->d), &ref, L->d)) != YS_OK)
    return rc;
  /* A deck's ServoDyn with the Bladed-style DLL (VSContrl 5) hands the
   * torque to the controller, whose input ROSCO reads from DLL_InFile. Only
   * followed from a .fst: a servodyn: key asks for ServoDyn's own law. */
  if (L->key[K_SERVODYN].value || L->sd.vscontrl.v != 5.0 || L->sd.dll_in_line == 0)
    return YS_OK;
  ref = (ys__ref){L->sd_path, L->sd.dll_in_line, "DLL_InFile"};
  if ((rc = deck_path(L, F_DC, &ref, L->sd.dll_in_file, &L->dc_path)) != YS_OK)
    return rc;
  return named_by(ys__discon_read(L->dc_path, &ref, &L->dc, L->d), &ref, L->d);
}

/* -------------------------------------------------------------- scalars */

/* An inline number (times `scale`, for degrees), recorded as from the YAML. */
static int take_inline(loader *L, int id, double scale, double *out, int *set)
{
  if (!L->key[id].value)
    return YS_OK;
  double v;
  int rc = ys__yaml_number(&L->r, L->key[id].value, key_name[id], &v);
  if (rc != YS_OK)
    return rc;
  *out = v * scale;
  *set = 1;
  L->from[id] = (origin){L->path, L->key[id].line, key_name[id]};
  return YS_OK;
}

/* "file:line: key" into buf. */
static void origin_text(const origin *o, char *buf, size_t n)
{
  if (o->line > 0)
    snprintf(buf, n, "%s:%ld: %s", o->file, o->line, o->key);
  else
    snprintf(buf, n, "%s: %s", o->file, o->key);
}

/* K_0 from the design point (ys_turbine_resolve): the tip-speed ratio must
 * be known by now or come from the YAML later (tsr_opt:). */
static int gain_from_tsr(loader *L, ys_turbine *t, const origin *why)
{
  t->k0_from_tsr = 1;
  t->k0 = 0.0;
  L->from[K_GAIN] = *why;
  origin_text(why, t->k0_source, sizeof(t->k0_source));
  return YS_OK;
}

/* The Region-2 gain K_0 on the low-speed shaft. A generator-side gain (the
 * DISCON/ServoDyn convention) becomes K_gen N^3: the shaft torque is N times
 * the generator torque and the generator turns N times faster. "gain:
 * from_tsr", or a ROSCO controller whose VS_ControlMode is not the
 * K omega^2 law, leave K_0 to ys_turbine_resolve(). */
static int take_gain(loader *L, ys_turbine *t, int gb_set)
{
  int rc, set = 0;
  if (L->key[K_GAIN].value && L->key[K_GAIN_GENERATOR].value)
    return ys__yaml_error(&L->r, YS_ERR_PARSE, L->key[K_GAIN_GENERATOR].value, "gain_generator",
                          "give gain: or gain_generator:, not both (gain: is on line %ld)",
                          L->key[K_GAIN].line);
  if (L->key[K_GAIN].value) {
    const yaml_node_t *g = L->key[K_GAIN].value;
    if (g->type == YAML_SCALAR_NODE && strcmp((const char *)g->data.scalar.value, "from_tsr") == 0)
      return gain_from_tsr(L, t, &(origin){L->path, L->key[K_GAIN].line, "gain"});
    if ((rc = take_inline(L, K_GAIN, 1.0, &t->k0, &set)) != YS_OK)
      return rc;
    origin_text(&L->from[K_GAIN], t->k0_source, sizeof(t->k0_source));
    return YS_OK;
  }

  double k_gen;
  origin src;
  if (L->key[K_GAIN_GENERATOR].value) {
    if ((rc = ys__yaml_number(&L->r, L->key[K_GAIN_GENERATOR].value, "gain_generator", &k_gen)) !=
        YS_OK)
      return rc;
    src = (origin){L->path, L->key[K_GAIN_GENERATOR].line, "gain_generator"};
  } else if (L->dc_path) {
    const ys__value *mode = &L->dc.mode;
    if (mode->line && !ys__discon_mode_is_k_omega2(mode->v)) {
      /* ROSCO 2 tracks the optimal tip-speed ratio on its wind estimate, 0
       * has no torque control: neither is T = K omega^2. */
      snprintf(t->notice, sizeof(t->notice),
               "%s:%ld: VS_ControlMode: %g (%s) is not the K Omega^2 law the model needs; K_0 "
               "is set from the rotor's optimal tip-speed ratio and the model's C_p there, K_0 "
               "= 1/2 rho pi R^5 C_p(TSR*)/TSR*^3 (give gain: in the turbine YAML to set it "
               "instead)",
               L->dc_path, mode->line, mode->v,
               mode->v == 2.0   ? "TSR tracking"
               : mode->v == 0.0 ? "no torque control"
                                : "unknown");
      return gain_from_tsr(L, t, &(origin){L->dc_path, mode->line, "VS_ControlMode"});
    }
    if (!L->dc.vs_rgn2k.line)
      return ys_diag_set(L->d, YS_ERR_PARSE, L->dc_path, mode->line, "VS_Rgn2K",
                         "no line with the key 'VS_Rgn2K', which VS_ControlMode %g needs",
                         mode->line ? mode->v : 1.0);
    k_gen = L->dc.vs_rgn2k.v;
    src = (origin){L->dc_path, L->dc.vs_rgn2k.line, "VS_Rgn2K"};
  } else if (L->sd_path) {
    if ((rc = ys__servodyn_gain_hss(&L->sd, L->sd_path, &k_gen, L->d)) != YS_OK)
      return rc;
    src = (origin){L->sd_path, L->sd.vs_rgn2k.line, "VS_Rgn2K"};
  } else if (L->wi_path && L->wi.val[W_GAIN].line) {
    /* windIO v2's region2_k is generator torque per (rotor rpm)^2:
     * K_0 = k (30/pi)^2 N on the low-speed shaft. */
    const double n = gb_set ? t->gearbox_ratio : 1.0;
    t->k0 = L->wi.val[W_GAIN].v * (30.0 / M_PI) * (30.0 / M_PI) * n;
    L->from[K_GAIN] = (origin){L->wi_path, L->wi.val[W_GAIN].line, "control.region2_k"};
    origin_text(&L->from[K_GAIN], t->k0_source, sizeof(t->k0_source));
    return YS_OK;
  } else if (L->wi_path) {
    /* windIO v1 has no torque gain: the rotor's optimum sets K_0. */
    return gain_from_tsr(
        L, t,
        &(origin){L->wi_path, L->wi.val[W_TSR].line,
                  "no torque gain in windIO: K_0 from the rotor's optimal tip-speed ratio"});
  } else {
    return ys__ty_need(
        L, K_GAIN, 0,
        "gain: (low-speed shaft, N m/(rad/s)^2, or from_tsr), gain_generator:, discon: "
        "or servodyn:");
  }
  if (!gb_set)
    return ys_diag_set(L->d, YS_ERR_PARSE, L->path, 0, "gearbox_ratio",
                       "missing: the generator-side gain (%s in %s) needs the gearbox ratio; "
                       "give gearbox_ratio: or elastodyn:",
                       src.key, src.file);
  const double n = t->gearbox_ratio;
  t->k0 = k_gen * n * n * n;
  L->from[K_GAIN] = src;
  origin_text(&src, t->k0_source, sizeof(t->k0_source));
  return YS_OK;
}

/* ElastoDyn's GBRatio and DISCON's WE_GearboxRatio describe the same
 * gearbox; K_0 and the generator speeds go with it, so a disagreement is
 * not left to chance. */
static int check_gearboxes(loader *L)
{
  const ys__value *ed_gb = &L->ed.gb_ratio, *dc_gb = &L->dc.gb_ratio;
  if (!L->key[K_GEARBOX_RATIO].value && ed_gb->line && dc_gb->line &&
      fabs(ed_gb->v - dc_gb->v) > 1e-9 * ed_gb->v)
    return ys_diag_set(L->d, YS_ERR_MISMATCH, L->dc_path, dc_gb->line, "WE_GearboxRatio",
                       "%g differs from ElastoDyn's GBRatio %g (%s:%ld); give gearbox_ratio: "
                       "in the YAML to choose",
                       dc_gb->v, ed_gb->v, L->ed_path, ed_gb->line);
  return YS_OK;
}

/* Where a file gives a turbine number: `fv` tells whether it is present
 * (line > 0) and where, `v` is the value in the turbine's units. */
typedef struct file_value {
  const ys__value *fv;
  double v;
  const char *file, *key;
} file_value;

/* A windIO value as a rule's source: absent without a windIO file. */
static const ys__value wi_none = {0.0, 0};
#define WI_SRC(L, id)                                                                              \
  {                                                                                                \
    (L)->wi_path ? &(L)->wi.val[id] : &wi_none, (L)->wi.val[id].v, (L)->wi_path, (L)->wi.key[id]   \
  }

/* One turbine number: the inline key if given, else the first file value
 * present, else an error saying `how` to give it (NULL: optional, 0). */
typedef struct scalar_rule {
  int id;
  double *out;
  double scale; /* inline units to turbine units */
  file_value src[3];
  const char *how;
} scalar_rule;

static int take_scalar(loader *L, const scalar_rule *r, int *set)
{
  *set = 0;
  int rc = take_inline(L, r->id, r->scale, r->out, set);
  for (size_t i = 0; rc == YS_OK && !*set && i < 3; i++) {
    const file_value *s = &r->src[i];
    if (s->fv && s->fv->line > 0) {
      *r->out = s->v;
      *set = 1;
      L->from[r->id] = (origin){s->file, s->fv->line, s->key};
    }
  }
  if (rc == YS_OK && !*set && r->how)
    rc = ys__ty_need(L, r->id, 0, r->how);
  return rc;
}

/* A list of at most YS_PS_MAX numbers. */
static int number_list(loader *L, const yaml_node_t *n, const char *field, double *out, size_t *len)
{
  int rc = ys__yaml_list(&L->r, n, field, "of numbers");
  if (rc != YS_OK)
    return rc;
  const size_t k = ys__yaml_len(n);
  if (k > YS_PS_MAX)
    return ys__yaml_error(&L->r, YS_ERR_RANGE, n, field, "%zu values, at most %d", k, YS_PS_MAX);
  for (size_t i = 0; i < k; i++)
    if ((rc = ys__yaml_number(&L->r, ys__yaml_node(&L->r, n->data.sequence.items.start[i]), field,
                              &out[i])) != YS_OK)
      return rc;
  *len = k;
  return YS_OK;
}

/* The minimum-pitch schedule: inline (peak_shaving: with wind_speeds: and
 * min_pitch_deg: lists of one length), else DISCON's PS_WindSpeeds and
 * PS_BldPitchMin when its PS_Mode is on. */
static int take_peak_shaving(loader *L, ys_turbine *t)
{
  const yaml_node_t *ps = L->key[K_PEAK_SHAVING].value;
  if (ps == NULL) {
    if (L->dc_path && L->dc.ps_n > 0) {
      t->ps_n = L->dc.ps_n;
      memcpy(t->ps_wind, L->dc.ps_wind, t->ps_n * sizeof(double));
      memcpy(t->ps_pitch, L->dc.ps_pitch, t->ps_n * sizeof(double));
      L->from[K_PEAK_SHAVING] = (origin){L->dc_path, L->dc.ps_line, "PS_WindSpeeds"};
    }
    return YS_OK;
  }
  ys__yaml_key sub[2] = {{"wind_speeds", NULL, 0}, {"min_pitch_deg", NULL, 0}};
  int rc = ys__yaml_keys(&L->r, (yaml_node_t *)ps, "peak_shaving", "peak_shaving", sub, 2);
  if (rc != YS_OK)
    return rc;
  if (sub[0].value == NULL || sub[1].value == NULL)
    return ys__yaml_error(&L->r, YS_ERR_PARSE, ps, "peak_shaving",
                          "needs wind_speeds: and min_pitch_deg:, lists of one length");
  size_t nw = 0, np = 0;
  if ((rc = number_list(L, sub[0].value, "peak_shaving.wind_speeds", t->ps_wind, &nw)) != YS_OK ||
      (rc = number_list(L, sub[1].value, "peak_shaving.min_pitch_deg", t->ps_pitch, &np)) != YS_OK)
    return rc;
  const yaml_node_t *p = sub[1].value;
  if (nw != np || nw == 0)
    return ys__yaml_error(&L->r, YS_ERR_RANGE, p, "peak_shaving.min_pitch_deg",
                          "%zu values for %zu wind speeds", np, nw);
  for (size_t i = 0; i < np; i++)
    t->ps_pitch[i] *= YS_RAD_PER_DEG;
  t->ps_n = nw;
  L->from[K_PEAK_SHAVING] = (origin){L->path, L->key[K_PEAK_SHAVING].line, "peak_shaving"};
  return YS_OK;
}

/* The controller beyond region 2: inline keys, else DISCON (VS_GenEff,
 * VS_RtTq x N, PC_RefSpd / N, PC_FinePit, PC_MaxPit, VS_ConstPower, the
 * PS_* schedule), else ServoDyn with VSContrl = 1 (GenEff, VS_RtTq x N). */
static int take_controller(loader *L, ys_turbine *t, int gb_set)
{
  int rc, set;
  const double n = t->gearbox_ratio;
  const ys__discon *dc = &L->dc;
  const ys__servodyn *sd = &L->sd;
  const int sd_simple = L->sd_path && sd->vscontrl.v == 1.0;
  static const ys__value none = {0.0, 0};
  const ys__value *dc_eff = L->dc_path ? &dc->gen_eff : &none;
  const ys__value *sd_eff = sd_simple && sd->gen_eff.v > 0.0 ? &sd->gen_eff : &none;
  const ys__value *dc_tq = L->dc_path && gb_set ? &dc->rt_tq : &none;
  const ys__value *sd_tq = sd_simple && gb_set && sd->rt_tq.v > 0.0 ? &sd->rt_tq : &none;
  const ys__value *dc_pc = L->dc_path && gb_set ? &dc->pc_ref_spd : &none;
  double const_power = 0.0;
  const scalar_rule rules[] = {
      {K_GEN_EFF,
       &t->gen_efficiency,
       1.0,
       {{dc_eff, dc->gen_eff.v / 100.0, L->dc_path, "VS_GenEff"},
        {sd_eff, sd->gen_eff.v / 100.0, L->sd_path, "GenEff"}},
       NULL},
      {K_RATED_TORQUE,
       &t->rated_torque,
       1.0,
       {{dc_tq, dc->rt_tq.v * n, L->dc_path, "VS_RtTq"},
        {sd_tq, sd->rt_tq.v * n, L->sd_path, "VS_RtTq"}},
       NULL},
      {K_PITCH_RPM,
       &t->pitch_speed,
       RAD_S_PER_RPM,
       {{dc_pc, dc->pc_ref_spd.v / n, L->dc_path, "PC_RefSpd"}},
       NULL},
      {K_PITCH_DEG,
       &t->pitch,
       YS_RAD_PER_DEG,
       {{L->dc_path ? &dc->pc_fine_pit : &none, dc->pc_fine_pit.v, L->dc_path, "PC_FinePit"},
        WI_SRC(L, W_FINE_PITCH)},
       NULL},
      {K_MAX_PITCH_DEG,
       &t->max_pitch,
       YS_RAD_PER_DEG,
       {{L->dc_path ? &dc->pc_max_pit : &none, dc->pc_max_pit.v, L->dc_path, "PC_MaxPit"},
        WI_SRC(L, W_MAX_PITCH)},
       NULL},
      {K_CONST_POWER,
       &const_power,
       1.0,
       {{L->dc_path ? &dc->const_power : &none, dc->const_power.v, L->dc_path, "VS_ConstPower"},
        WI_SRC(L, W_CONST_POWER)},
       NULL},
      {K_CUT_OUT, &t->cut_out, 1.0, {WI_SRC(L, W_CUT_OUT)}, NULL},
  };
  for (size_t i = 0; i < sizeof(rules) / sizeof(rules[0]); i++)
    if ((rc = take_scalar(L, &rules[i], &set)) != YS_OK)
      return rc;
  if (const_power != 0.0 && const_power != 1.0)
    return ys__yaml_error(&L->r, YS_ERR_RANGE, L->key[K_CONST_POWER].value, "constant_power",
                          "%g is not 0 (constant torque) or 1 (constant power)", const_power);
  t->const_power = (int)const_power;
  return take_peak_shaving(L, t);
}

/* The operating envelope: inline keys, else the controller's file. DISCON:
 * rotor power at rated VS_RtPwr / VS_GenEff (VS_RtPwr is electrical),
 * rated rotor speed VS_RefSpd / N, region 2 from VS_MinOMSpd / N, design
 * tip-speed ratio VS_TSRopt. ServoDyn with VSContrl = 1: VS_RtTq VS_RtGnSp,
 * VS_RtGnSp / N, VS_Rgn2Sp / N (generator speeds in rpm). Generator speeds
 * need the gearbox ratio (gb_set). */
static int take_envelope(loader *L, ys_turbine *t, int gb_set)
{
  int rc, set;
  const double n = t->gearbox_ratio;
  const ys__discon *dc = &L->dc;
  const ys__servodyn *sd = &L->sd;
  double eff = 1.0;
  if (L->dc_path && dc->gen_eff.line && dc->gen_eff.v > 0.0)
    eff = dc->gen_eff.v / 100.0;
  const int sd_simple = L->sd_path && sd->vscontrl.v == 1.0;
  /* Values the files do not hold are presence-free (line 0) sources. */
  static const ys__value none = {0.0, 0};
  const ys__value *dc_pwr = L->dc_path ? &dc->rt_pwr : &none;
  const ys__value *dc_ref = L->dc_path && gb_set ? &dc->ref_spd : &none;
  const ys__value *dc_min = L->dc_path && gb_set && dc->min_spd.v > 0.0 ? &dc->min_spd : &none;
  const ys__value *dc_tsr = L->dc_path ? &dc->tsr_opt : &none;
  const ys__value *sd_pwr = sd_simple && sd->rt_tq.line && sd->rt_gn_sp.line ? &sd->rt_tq : &none;
  const ys__value *sd_ref = sd_simple && gb_set && sd->rt_gn_sp.v > 0.0 ? &sd->rt_gn_sp : &none;
  const ys__value *sd_min = sd_simple && gb_set && sd->rgn2_sp.v > 0.0 ? &sd->rgn2_sp : &none;
  const scalar_rule rules[] = {
      {K_RATED_POWER,
       &t->rated_power,
       1.0,
       {{dc_pwr, dc->rt_pwr.v / eff, L->dc_path, "VS_RtPwr / VS_GenEff"},
        {sd_pwr, sd->rt_tq.v * sd->rt_gn_sp.v * RAD_S_PER_RPM, L->sd_path, "VS_RtTq VS_RtGnSp"},
        WI_SRC(L, W_RATED_POWER)},
       NULL},
      {K_RATED_RPM,
       &t->rated_speed,
       RAD_S_PER_RPM,
       {{dc_ref, dc->ref_spd.v / n, L->dc_path, "VS_RefSpd"},
        {sd_ref, sd->rt_gn_sp.v * RAD_S_PER_RPM / n, L->sd_path, "VS_RtGnSp"},
        WI_SRC(L, W_RATED_SPEED)},
       NULL},
      {K_MIN_RPM,
       &t->min_speed,
       RAD_S_PER_RPM,
       {{dc_min, dc->min_spd.v / n, L->dc_path, "VS_MinOMSpd"},
        {sd_min, sd->rgn2_sp.v * RAD_S_PER_RPM / n, L->sd_path, "VS_Rgn2Sp"},
        WI_SRC(L, W_MIN_SPEED)},
       NULL},
      {K_TSR_OPT,
       &t->tsr_opt,
       1.0,
       {{dc_tsr, dc->tsr_opt.v, L->dc_path, "VS_TSRopt"}, WI_SRC(L, W_TSR)},
       NULL},
  };
  for (size_t i = 0; i < sizeof(rules) / sizeof(rules[0]); i++)
    if ((rc = take_scalar(L, &rules[i], &set)) != YS_OK)
      return rc;
  return take_controller(L, t, gb_set);
}

/* No density: say which file has to give it, and how. AeroDyn's "default"
 * is the .fst's AirDens, so the error names both files and the fixes. */
static int need_density(loader *L)
{
  const long dl = L->ad.air_dens_default;
  if (dl && L->fst_path) {
    char yaml[600];
    snprintf(yaml, sizeof(yaml), L->direct ? "a turbine YAML beside fst: %s" : "%s",
             L->direct ? L->fst_path : L->path);
    return ys_diag_set(L->d, YS_ERR_PARSE, L->ad_path, dl, "AirDens",
                       "\"default\" means the .fst's AirDens (its ENVIRONMENTAL CONDITIONS, "
                       "OpenFAST 3 and later), but %s has no line with the key 'AirDens'; add "
                       "\"1.225   AirDens\" there, give AirDens a number here, or give "
                       "air_density: in %s",
                       L->fst_path, yaml);
  }
  if (dl)
    return ys_diag_set(L->d, YS_ERR_PARSE, L->ad_path, dl, "AirDens",
                       "\"default\" means the air density of the deck's .fst (AirDens), and %s "
                       "names no .fst; give fst: (the deck's .fst) or air_density: in %s, or "
                       "give AirDens a number here",
                       L->path, L->path);
  return ys__ty_need(L, K_AIR_DENSITY, 0,
                     "air_density:, aerodyn: (with a numeric AirDens) or fst:");
}

static int take_scalars(loader *L, ys_turbine *t)
{
  int rc, set;
  const ys__elastodyn *ed = &L->ed;
  const char *edp = L->ed_path;
  double blades = 0.0;
  /* The .fst's AirDens is the density where AeroDyn says "default" (or
   * the deck has no AeroDyn): OpenFAST 3 and later pass it to AeroDyn. */
  static const ys__value none = {0.0, 0};
  const ys__value *fst_rho = L->fst_path && L->ad.air_dens.line == 0 ? &L->fst.air_dens : &none;
  const scalar_rule rules[] = {
      {K_BLADES,
       &blades,
       1.0,
       {{&ed->num_bl, ed->num_bl.v, edp, "NumBl"}, WI_SRC(L, W_BLADES)},
       "blades:, elastodyn: or windio:"},
      {K_TIP_RADIUS,
       &t->r_tip,
       1.0,
       {{&ed->tip_rad, ed->tip_rad.v, edp, "TipRad"}, WI_SRC(L, W_TIP_RADIUS)},
       "tip_radius:, elastodyn: or windio:"},
      {K_HUB_RADIUS,
       &t->r_hub,
       1.0,
       {{&ed->hub_rad, ed->hub_rad.v, edp, "HubRad"}, WI_SRC(L, W_HUB_RADIUS)},
       "hub_radius:, elastodyn: or windio: (components.hub.diameter)"},
      {K_HUB_HEIGHT,
       &t->z_hub,
       1.0,
       {{&ed->tower_ht, ed->z_hub, edp, "TowerHt + Twr2Shft + OverHang sin(ShftTilt)"},
        WI_SRC(L, W_HUB_HEIGHT)},
       "hub_height:, elastodyn: or windio: (assembly.hub_height)"},
      {K_AIR_DENSITY,
       &t->rho,
       1.0,
       {{&L->ad.air_dens, L->ad.air_dens.v, L->ad_path, "AirDens"},
        {fst_rho, L->fst.air_dens.v, L->fst_path, "AirDens"},
        WI_SRC(L, W_RHO)},
       NULL},
      {K_PRECONE_DEG,
       &t->precone,
       YS_RAD_PER_DEG,
       {{&ed->precone, ed->precone.v, edp, "PreCone(1)"}, WI_SRC(L, W_PRECONE)},
       NULL},
      {K_TILT_DEG,
       &t->tilt,
       YS_RAD_PER_DEG,
       {{&ed->shft_tilt, ed->shft_tilt.v, edp, "ShftTilt"}, WI_SRC(L, W_TILT)},
       NULL},
  };
  for (size_t i = 0; i < sizeof(rules) / sizeof(rules[0]); i++)
    if ((rc = take_scalar(L, &rules[i], &set)) != YS_OK)
      return rc;
  if (!L->from[K_AIR_DENSITY].file && L->wi_path) {
    /* windIO v2 keeps the site out of the turbine file: sea-level air,
     * said where the value is shown (docs/files.md). */
    t->rho = YS__WINDIO_RHO;
    L->from[K_AIR_DENSITY] = (origin){L->wi_path, 0,
                                      "default 1.225 (the file has no environment.air_density; "
                                      "give air_density: to set it)"};
  }
  if (!L->from[K_AIR_DENSITY].file && (rc = need_density(L)) != YS_OK)
    return rc;
  if (blades != floor(blades) || blades < 1.0 || blades > 20.0)
    return ys__yaml_error(&L->r, YS_ERR_RANGE, L->key[K_BLADES].value, "blades",
                          "%g is not a blade count in [1, 20]", blades);
  t->n_blades = (int)blades;

  /* The gearbox ratio before the gain, which may need its cube. */
  const scalar_rule gb = {K_GEARBOX_RATIO,
                          &t->gearbox_ratio,
                          1.0,
                          {{&ed->gb_ratio, ed->gb_ratio.v, edp, "GBRatio"},
                           {&L->dc.gb_ratio, L->dc.gb_ratio.v, L->dc_path, "WE_GearboxRatio"},
                           WI_SRC(L, W_GEARBOX)},
                          NULL};
  if ((rc = take_scalar(L, &gb, &set)) != YS_OK || (rc = check_gearboxes(L)) != YS_OK ||
      (rc = take_gain(L, t, set)) != YS_OK)
    return rc;
  /* Only a low-speed-shaft gain gets here without a ratio; N is then
   * informational and 1 (direct drive) is the honest default. */
  const int gb_set = set;
  if (!set)
    t->gearbox_ratio = 1.0;
  return take_envelope(L, t, gb_set);
}

/* ---------------------------------------------------------------- check */

/* ys_turbine_check() names the YAML key of a bad value but knows no lines:
 * point at the key's line when the value is inline, or say which file and
 * line it came from. */
static void annotate(const loader *L, ys_diag *d)
{
  if (d == NULL)
    return;
  int id = -1;
  if (strncmp(d->field, "blade", 5) == 0 && (d->field[5] == '\0' || d->field[5] == '.'))
    id = K_BLADE;
  else
    for (int k = 0; k < K_COUNT && id < 0; k++)
      if (strcmp(d->field, key_name[k]) == 0)
        id = k;
  if (id < 0 || L->from[id].file == NULL)
    return;
  const origin *o = &L->from[id];
  if (o->file == L->path) {
    d->line = o->line;
    return;
  }
  char tail[sizeof(d->msg)];
  if (o->line > 0)
    snprintf(tail, sizeof(tail), " (from %s, line %ld, %s)", o->file, o->line, o->key);
  else
    snprintf(tail, sizeof(tail), " (from %s)", o->file);
  const size_t used = strlen(d->msg);
  snprintf(d->msg + used, sizeof(d->msg) - used, "%s", tail);
}

/* ---------------------------------------------------------------- trace */

static void trace_row(ys_turbine_origins *o, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void trace_row(ys_turbine_origins *o, const char *key, const char *fmt, ...)
{
  if (o->n >= YS_TURBINE_ORIGINS_MAX)
    return;
  struct ys_turbine_origin *r = &o->row[o->n++];
  snprintf(r->key, sizeof(r->key), "%s", key);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->from, sizeof(r->from), fmt, ap);
  va_end(ap);
}

/* Whether the YAML's blade rows give prebend and sweep (rows of six). */
static int rows_of_six(const loader *L)
{
  const yaml_node_t *list = L->key[K_BLADE].value;
  if (list == NULL || list->type != YAML_SEQUENCE_NODE || ys__yaml_len(list) == 0)
    return 0;
  return ys__yaml_len(ys__yaml_node(&L->r, list->data.sequence.items.start[0])) == 6;
}

/* The files read and who named them, then each key's origin. */
static void trace(const loader *L, ys_turbine_origins *o)
{
  static const char *const file_key[6] = {"fst",      "elastodyn", "aerodyn",
                                          "servodyn", "discon",    "windio"};
  const char *const path[6] = {L->fst_path, L->ed_path, L->ad_path,
                               L->sd_path,  L->dc_path, L->wi_path};
  o->n = 0;
  for (int f = 0; f < 6; f++) {
    const origin *by = &L->named[f];
    if (path[f] == NULL)
      continue;
    if (by->file && by->line > 0)
      trace_row(o, file_key[f], "%s (named at %s:%ld: %s)", path[f], by->file, by->line, by->key);
    else
      trace_row(o, file_key[f], "%s", path[f]);
  }
  for (int k = 0; k < K_COUNT; k++) {
    char buf[sizeof(o->row[0].from)];
    if (L->from[k].file == NULL || k == K_FST || k == K_WINDIO)
      continue;
    origin_text(&L->from[k], buf, sizeof(buf));
    trace_row(o, key_name[k], "%s", buf);
  }
  /* The blade's curvature, from the file that gave the blade: a windIO
   * reference axis, the AeroDyn blade file's columns, or the YAML rows. */
  static const struct {
    int id;
    const char *row, *ad_col;
  } axis[] = {{W_PREBEND, "prebend", "BlCrvAC"},
              {W_SWEEP, "sweep", "BlSwpAC"},
              {W_PITCH_AXIS, "pitch_axis", NULL}};
  const int blade_rows = L->key[K_BLADE].value != NULL;
  const int blade_windio = !blade_rows && L->wi.n && !L->ad.blade.n;
  for (size_t i = 0; i < sizeof(axis) / sizeof(axis[0]); i++) {
    const ys__value *v = &L->wi.val[axis[i].id];
    if (blade_rows && axis[i].ad_col && rows_of_six(L)) {
      char buf[sizeof(o->row[0].from)];
      origin_text(&L->from[K_BLADE], buf, sizeof(buf));
      trace_row(o, axis[i].row, "%s (%s_m column)", buf, axis[i].row);
    } else if (!blade_windio && L->ad.blade.n && axis[i].ad_col) {
      trace_row(o, axis[i].row, "%s: %s", L->ad.blade_path, axis[i].ad_col);
    } else if (L->wi_path && v->line) {
      trace_row(o, axis[i].row, "%s:%ld: %s", L->wi_path, v->line, L->wi.key[axis[i].id]);
    }
  }
}

/* ----------------------------------------------------------------- load */

static int load(loader *L, ys_turbine *out)
{
  int rc;
  /* ys__yaml_load() gives only documents with a root; a .fst has none. */
  yaml_node_t *root = L->doc ? yaml_document_get_root_node(L->doc) : NULL;
  if ((rc = collect_keys(L, root)) != YS_OK || (rc = read_files(L)) != YS_OK)
    return rc;

  ys_turbine t;
  memset(&t, 0, sizeof(t));
  if (L->key[K_NAME].value) {
    const char *s = NULL;
    if ((rc = ys__yaml_text(&L->r, L->key[K_NAME].value, "name", &s)) != YS_OK)
      return rc;
    if (*s == '\0' || strlen(s) >= sizeof(t.name))
      return ys__yaml_error(&L->r, YS_ERR_RANGE, L->key[K_NAME].value, "name",
                            "needs 1 to %zu characters", sizeof(t.name) - 1);
    snprintf(t.name, sizeof(t.name), "%s", s);
  } else {
    ys__path_stem(L->path, t.name, sizeof(t.name));
  }
  snprintf(t.source, sizeof(t.source), "%s", L->path);
  if ((rc = take_scalars(L, &t)) != YS_OK)
    return rc;

  ys_polar *pol;
  size_t n_pol;
  if ((rc = ys__ty_take_airfoils(L, &pol, &n_pol)) != YS_OK)
    return rc;
  rc = ys__ty_take_blade(L, &t, pol, n_pol);
  ys__ty_polars_free(pol, n_pol);
  if (rc != YS_OK)
    goto fail_turbine;
  if ((rc = ys_turbine_check(&t, L->path, L->d)) != YS_OK) {
    annotate(L, L->d);
    goto fail_turbine;
  }
  *out = t;
  return YS_OK;

fail_turbine:
  ys_turbine_free(&t);
  return rc;
}

int ys__turbine_load_yaml_traced(const char *path, int direct_fst, ys_turbine *out,
                                 ys_turbine_origins *from, ys_diag *d)
{
  if (from != NULL)
    from->n = 0;
  if (path == NULL || out == NULL)
    return ys_diag_set(d, YS_ERR_INVAL, "", 0, "", "no path or no output turbine");
  memset(out, 0, sizeof(*out));
  if (strlen(path) >= sizeof(out->source))
    return ys_diag_set(d, YS_ERR_RANGE, path, 0, "", "the path is longer than %zu bytes",
                       sizeof(out->source) - 1);
  yaml_document_t doc;
  int rc;
  /* Every file read from here on is one of the turbine's sources. */
  ys__sources src;
  ys__sources_begin(&src);
  if (!direct_fst && (rc = ys__yaml_load(path, "turbine", &doc, d)) != YS_OK) {
    ys__sources_end(&src);
    ys__sources_free(&src);
    return rc;
  }
  loader L;
  memset(&L, 0, sizeof(L));
  L.path = path;
  L.direct = direct_fst;
  L.doc = direct_fst ? NULL : &doc;
  L.d = d;
  L.r = (ys__yaml_reader){path, L.doc, d};
  L.direct_windio = !direct_fst && ys__windio_is_direct(&doc, key_name, K_COUNT);
  rc = load(&L, out);
  ys__sources_end(&src);
  if (rc == YS_OK) {
    out->sources = src.v;
    out->n_sources = src.n;
    src.v = NULL;
  }
  ys__sources_free(&src);
  if (rc == YS_OK && from != NULL)
    trace(&L, from);
  loader_free(&L);
  if (!direct_fst)
    yaml_document_delete(&doc);
  return rc;
}

int ys_turbine_load_yaml(const char *path, ys_turbine *out, ys_diag *d)
{
  return ys__turbine_load_yaml_traced(path, 0, out, NULL, d);
}

int ys_turbine_load_fst(const char *path, ys_turbine *out, ys_diag *d)
{
  return ys__turbine_load_yaml_traced(path, 1, out, NULL, d);
}
