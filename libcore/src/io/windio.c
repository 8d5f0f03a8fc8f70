/* windio.c: the windIO turbine ontology (v1.x and v2) as a turbine source:
 * the blade's outer shape, the airfoils' polars, the hub, the drivetrain,
 * the assembly, the controller's set points and the environment, each
 * value named by its windIO path and line (docs/files.md, "windIO"). It
 * walks the libyaml document of yaml.c with its getters, so numbers follow
 * the project's one rule (ys__yaml.h); keys the model does not need are
 * ignored, as the ontology holds far more than a rotor's aerodynamics. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "yawsweep/angle.h"
#include "ys__windio.h"
#include "ys__yaml.h"

/* windIO files write pi as 3.14 or 3.141: a polar that stops this close to
 * +-180 deg is closed there with its end values (a yawed rotor sees any
 * angle of attack, and the end values are the flat plate's at +-180 deg). */
#define CLOSE_DEG 1.0
/* Air's dynamic viscosity when the file gives none, Pa s (15 C, ISA). */
#define MU_AIR 1.81e-5
/* Two grid positions closer than this are one node. */
#define GRID_EPS 1e-9

typedef struct wr {
  ys__yaml_reader r;
  ys__windio *w;
  double deg; /* rad per unit of the file's angles: 1 (v1) or pi/180 (v2) */
} wr;

/* The value under `name` in mapping n, or NULL (also when n is no mapping). */
static yaml_node_t *child(const wr *R, const yaml_node_t *n, const char *name)
{
  if (n == NULL || n->type != YAML_MAPPING_NODE)
    return NULL;
  for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
    const yaml_node_t *k = ys__yaml_node(&R->r, p->key);
    if (k && k->type == YAML_SCALAR_NODE && strcmp((const char *)k->data.scalar.value, name) == 0)
      return ys__yaml_node(&R->r, p->value);
  }
  return NULL;
}

/* The node at a dotted path below n ("components.hub.diameter"). */
static yaml_node_t *at(const wr *R, const yaml_node_t *n, const char *path)
{
  char part[64];
  const char *s = path;
  yaml_node_t *cur = (yaml_node_t *)n;
  while (cur && *s) {
    const char *dot = strchr(s, '.');
    const size_t len = dot ? (size_t)(dot - s) : strlen(s);
    if (len >= sizeof(part))
      return NULL;
    memcpy(part, s, len);
    part[len] = '\0';
    cur = child(R, cur, part);
    s = dot ? dot + 1 : s + len;
  }
  return cur;
}

/* An optional scalar at `path` (times scale) into val[id]; a present but
 * bad value is an error naming the path. */
static int take(wr *R, const yaml_node_t *root, int id, const char *path, double scale)
{
  const yaml_node_t *n = at(R, root, path);
  if (n == NULL || ys__yaml_is_null(n))
    return YS_OK;
  double v;
  int rc = ys__yaml_number(&R->r, n, path, &v);
  if (rc != YS_OK)
    return rc;
  R->w->val[id] = (ys__value){v * scale, ys__yaml_line(n)};
  R->w->key[id] = path;
  return YS_OK;
}

/* ---- distributed data: {grid, values} ---------------------------------- */

typedef struct gv {
  size_t n;
  double *grid, *values;
  long line, values_line; /* the mapping's, its values' */
} gv;

static void gv_free(gv *g)
{
  free(g->grid);
  free(g->values);
  memset(g, 0, sizeof(*g));
}

static int number_list(const wr *R, const yaml_node_t *n, const char *field, double **out,
                       size_t *len)
{
  int rc = ys__yaml_list(&R->r, n, field, "of numbers");
  if (rc != YS_OK)
    return rc;
  const size_t k = ys__yaml_len(n);
  if ((*out = calloc(k ? k : 1, sizeof(double))) == NULL)
    return YS_ERR_NOMEM;
  for (size_t i = 0; i < k; i++)
    if ((rc = ys__yaml_number(&R->r, ys__yaml_node(&R->r, n->data.sequence.items.start[i]), field,
                              &(*out)[i])) != YS_OK)
      return rc;
  *len = k;
  return YS_OK;
}

/* {grid, values} at `path`: lists of one length >= 2, grid strictly
 * increasing; `unit` grids (blade spans) lie in [0, 1] and, when `whole`,
 * run from 0 to 1. Values are scaled by `scale`. */
static int take_gv(const wr *R, const yaml_node_t *base, const char *path, const char *field_base,
                   int unit, int whole, double scale, gv *out)
{
  char field[200];
  memset(out, 0, sizeof(*out));
  const yaml_node_t *n = at(R, base, path);
  snprintf(field, sizeof(field), "%s%s", field_base, path);
  if (n == NULL)
    return ys__yaml_error(&R->r, YS_ERR_PARSE, base, field, "missing");
  if (n->type != YAML_MAPPING_NODE)
    return ys__yaml_error(&R->r, YS_ERR_PARSE, n, field,
                          "expected a mapping with grid: and values:, got %s", ys__yaml_kind(n));
  out->line = ys__yaml_line(n);
  const yaml_node_t *g = child(R, n, "grid"), *v = child(R, n, "values");
  out->values_line = ys__yaml_line(v);
  char fg[220], fv[220];
  snprintf(fg, sizeof(fg), "%s.grid", field);
  snprintf(fv, sizeof(fv), "%s.values", field);
  if (g == NULL || v == NULL)
    return ys__yaml_error(&R->r, YS_ERR_PARSE, n, field, "needs grid: and values:");
  size_t ng = 0, nv = 0;
  int rc;
  if ((rc = number_list(R, g, fg, &out->grid, &ng)) != YS_OK ||
      (rc = number_list(R, v, fv, &out->values, &nv)) != YS_OK)
    return rc;
  if (nv != ng)
    return ys__yaml_error(&R->r, YS_ERR_RANGE, v, fv, "%zu values, grid has %zu", nv, ng);
  if (ng < 2)
    return ys__yaml_error(&R->r, YS_ERR_RANGE, g, fg, "needs at least 2 points, has %zu", ng);
  for (size_t i = 1; i < ng; i++)
    if (!(out->grid[i] > out->grid[i - 1]))
      return ys__yaml_error(&R->r, YS_ERR_RANGE, g, fg,
                            "must be strictly increasing: %g follows %g (point %zu)", out->grid[i],
                            out->grid[i - 1], i + 1);
  if (unit && (out->grid[0] < 0.0 || out->grid[ng - 1] > 1.0))
    return ys__yaml_error(&R->r, YS_ERR_RANGE, g, fg,
                          "runs from %g to %g; a blade grid lies in [0, 1] (root to tip)",
                          out->grid[0], out->grid[ng - 1]);
  if (whole && (fabs(out->grid[0]) > GRID_EPS || fabs(out->grid[ng - 1] - 1.0) > GRID_EPS))
    return ys__yaml_error(&R->r, YS_ERR_RANGE, g, fg,
                          "runs from %g to %g; it must run from 0 (root) to 1 (tip)", out->grid[0],
                          out->grid[ng - 1]);
  for (size_t i = 0; i < ng; i++)
    out->values[i] *= scale;
  out->n = ng;
  return YS_OK;
}

/* Linear in the grid, end values held outside it. */
static double interp(const gv *g, double s)
{
  if (s <= g->grid[0])
    return g->values[0];
  for (size_t i = 1; i < g->n; i++)
    if (s == g->grid[i])
      return g->values[i];
    else if (s < g->grid[i]) {
      const double t = (s - g->grid[i - 1]) / (g->grid[i] - g->grid[i - 1]);
      return g->values[i - 1] + t * (g->values[i] - g->values[i - 1]);
    }
  return g->values[g->n - 1];
}

/* ---- airfoils ------------------------------------------------------------ */

/* The blade's airfoil stations: span positions and names. */
typedef struct stations {
  size_t n;
  double *pos;
  const char **name;          /* into the document */
  const char **config;        /* v2: the station's polar configuration, or NULL */
  const yaml_node_t **at;     /* the node that names it, for errors */
  const yaml_node_t **pos_at; /* the node that places it */
} stations;

static void stations_free(stations *s)
{
  free(s->pos);
  free(s->name);
  free(s->config);
  free(s->at);
  free(s->pos_at);
  memset(s, 0, sizeof(*s));
}

static int stations_alloc(stations *s, size_t n)
{
  s->pos = calloc(n, sizeof(double));
  s->name = calloc(n, sizeof(char *));
  s->config = calloc(n, sizeof(char *));
  s->at = calloc(n, sizeof(yaml_node_t *));
  s->pos_at = calloc(n, sizeof(yaml_node_t *));
  s->n = n;
  return s->pos && s->name && s->config && s->at && s->pos_at ? YS_OK : YS_ERR_NOMEM;
}

/* v1: outer_shape_bem.airfoil_position {grid, labels}. */
static int stations_v1(const wr *R, const yaml_node_t *shape, const char *fb, stations *s)
{
  char field[200];
  snprintf(field, sizeof(field), "%sairfoil_position", fb);
  const yaml_node_t *n = child(R, shape, "airfoil_position");
  if (n == NULL)
    return ys__yaml_error(&R->r, YS_ERR_PARSE, shape, field, "missing");
  const yaml_node_t *g = child(R, n, "grid"), *l = child(R, n, "labels");
  char fg[220], fl[220];
  snprintf(fg, sizeof(fg), "%s.grid", field);
  snprintf(fl, sizeof(fl), "%s.labels", field);
  if (g == NULL || l == NULL)
    return ys__yaml_error(&R->r, YS_ERR_PARSE, n, field, "needs grid: and labels:");
  double *grid = NULL;
  size_t ng = 0;
  int rc = number_list(R, g, fg, &grid, &ng);
  if (rc == YS_OK)
    rc = ys__yaml_list(&R->r, l, fl, "of airfoil names");
  if (rc == YS_OK && ys__yaml_len(l) != ng)
    rc =
        ys__yaml_error(&R->r, YS_ERR_RANGE, l, fl, "%zu labels, grid has %zu", ys__yaml_len(l), ng);
  if (rc == YS_OK && ng < 2)
    rc = ys__yaml_error(&R->r, YS_ERR_RANGE, g, fg, "needs at least 2 points, has %zu", ng);
  if (rc == YS_OK)
    rc = stations_alloc(s, ng);
  for (size_t i = 0; rc == YS_OK && i < ng; i++) {
    const yaml_node_t *ln = ys__yaml_node(&R->r, l->data.sequence.items.start[i]);
    s->pos[i] = grid[i];
    s->at[i] = ln;
    s->pos_at[i] = g;
    rc = ys__yaml_text(&R->r, ln, fl, &s->name[i]);
  }
  free(grid);
  return rc;
}

/* v2: outer_shape.airfoils [{name, spanwise_position, configuration,
 * weight}]; the configuration is the one of the largest weight. */
static int stations_v2(const wr *R, const yaml_node_t *shape, const char *fb, stations *s)
{
  char field[200];
  snprintf(field, sizeof(field), "%sairfoils", fb);
  const yaml_node_t *n = child(R, shape, "airfoils");
  int rc = ys__yaml_list(&R->r, n ? n : shape, field, "of {name, spanwise_position}");
  if (rc != YS_OK)
    return rc;
  const size_t k = ys__yaml_len(n);
  if (k < 2)
    return ys__yaml_error(&R->r, YS_ERR_RANGE, n, field, "needs at least 2 airfoils, has %zu", k);
  if ((rc = stations_alloc(s, k)) != YS_OK)
    return rc;
  char f_name[220], f_pos[220], f_cfg[220], f_w[220];
  snprintf(f_name, sizeof(f_name), "%s.name", field);
  snprintf(f_pos, sizeof(f_pos), "%s.spanwise_position", field);
  snprintf(f_cfg, sizeof(f_cfg), "%s.configuration", field);
  snprintf(f_w, sizeof(f_w), "%s.weight", field);
  for (size_t i = 0; i < k; i++) {
    const yaml_node_t *e = ys__yaml_node(&R->r, n->data.sequence.items.start[i]);
    if (e->type != YAML_MAPPING_NODE)
      return ys__yaml_error(&R->r, YS_ERR_PARSE, e, field,
                            "entry %zu is %s; expected a mapping with name: and "
                            "spanwise_position:",
                            i + 1, ys__yaml_kind(e));
    const yaml_node_t *nm = child(R, e, "name"), *ps = child(R, e, "spanwise_position");
    if (nm == NULL || ps == NULL)
      return ys__yaml_error(&R->r, YS_ERR_PARSE, e, field,
                            "entry %zu needs name: and spanwise_position:", i + 1);
    s->at[i] = nm;
    s->pos_at[i] = ps;
    if ((rc = ys__yaml_text(&R->r, nm, f_name, &s->name[i])) != YS_OK ||
        (rc = ys__yaml_number(&R->r, ps, f_pos, &s->pos[i])) != YS_OK)
      return rc;
    const yaml_node_t *cf = child(R, e, "configuration"), *wt = child(R, e, "weight");
    if (cf == NULL)
      continue;
    if ((rc = ys__yaml_list(&R->r, cf, f_cfg, "of polar configurations")) != YS_OK)
      return rc;
    const size_t nc = ys__yaml_len(cf);
    double *w = NULL;
    size_t nw = 0;
    if (wt && (rc = number_list(R, wt, f_w, &w, &nw)) != YS_OK) {
      free(w);
      return rc;
    }
    if (wt && nw != nc) {
      free(w);
      return ys__yaml_error(&R->r, YS_ERR_RANGE, wt, f_w, "%zu weights for %zu configurations", nw,
                            nc);
    }
    size_t best = 0;
    for (size_t c = 1; w && c < nc; c++)
      if (w[c] > w[best])
        best = c;
    free(w);
    if (nc > 0 &&
        (rc = ys__yaml_text(&R->r, ys__yaml_node(&R->r, cf->data.sequence.items.start[best]), f_cfg,
                            &s->config[i])) != YS_OK)
      return rc;
  }
  for (size_t i = 1; i < k; i++)
    if (!(s->pos[i] > s->pos[i - 1]))
      return ys__yaml_error(&R->r, YS_ERR_RANGE, s->pos_at[i], f_pos,
                            "spanwise positions must be strictly increasing: %g follows %g",
                            s->pos[i], s->pos[i - 1]);
  return YS_OK;
}

/* One polar's c_l and c_d (v1 c_l/c_d, v2 cl/cd) into p, angles in rad,
 * c_d taken on c_l's grid; closed at +-180 deg when it stops within
 * CLOSE_DEG of it. */
static int polar_table(const wr *R, const yaml_node_t *pol, const char *fb, const char *name,
                       ys_polar *p)
{
  const int v2 = R->w->version == 2;
  gv cl, cd;
  int rc = take_gv(R, pol, v2 ? "cl" : "c_l", fb, 0, 0, 1.0, &cl);
  if (rc == YS_OK)
    rc = take_gv(R, pol, v2 ? "cd" : "c_d", fb, 0, 0, 1.0, &cd);
  else
    memset(&cd, 0, sizeof(cd));
  if (rc != YS_OK)
    goto done;
  for (size_t i = 0; i < cl.n; i++)
    cl.grid[i] *= R->deg;
  for (size_t i = 0; i < cd.n; i++)
    cd.grid[i] *= R->deg;
  const double close = CLOSE_DEG * YS_RAD_PER_DEG;
  const int lo = cl.grid[0] > -M_PI + 1e-9 && cl.grid[0] <= -M_PI + close;
  const int hi = cl.grid[cl.n - 1] < M_PI - 1e-9 && cl.grid[cl.n - 1] >= M_PI - close;
  const size_t n = cl.n + (size_t)lo + (size_t)hi;
  if ((rc = ys_polar_alloc(p, n)) != YS_OK)
    goto done;
  snprintf(p->name, sizeof(p->name), "%s", name);
  for (size_t i = 0; i < cl.n; i++) {
    const size_t j = i + (size_t)lo;
    p->alpha[j] = cl.grid[i];
    p->cl[j] = cl.values[i];
    p->cd[j] = interp(&cd, cl.grid[i]);
  }
  if (lo) {
    p->alpha[0] = -M_PI;
    p->cl[0] = p->cl[1];
    p->cd[0] = p->cd[1];
  }
  if (hi) {
    p->alpha[n - 1] = M_PI;
    p->cl[n - 1] = p->cl[n - 2];
    p->cd[n - 1] = p->cd[n - 2];
  }
  char field[220];
  snprintf(field, sizeof(field), "%s%s.grid", fb, v2 ? "cl" : "c_l");
  for (size_t i = 0; i < n; i++)
    if (p->cd[i] < 0.0) {
      rc = ys__yaml_error(&R->r, YS_ERR_RANGE, pol, field,
                          "polar '%s': drag %g at %g deg is negative", name, p->cd[i],
                          ys_angle_deg(p->alpha[i]));
      goto done;
    }
  if ((rc = ys__polar_check_span(p, R->r.path, cl.line, cl.line, field, R->r.d)) != YS_OK)
    goto done;
  rc = ys_polar_check(p, R->r.path, R->r.d);
done:
  if (rc != YS_OK)
    ys_polar_free(p);
  gv_free(&cl);
  gv_free(&cd);
  return rc;
}

/* The airfoils: entry named `name`, or NULL. */
static const yaml_node_t *find_airfoil(const wr *R, const yaml_node_t *list, const char *name)
{
  for (size_t i = 0; list && i < ys__yaml_len(list); i++) {
    const yaml_node_t *e = ys__yaml_node(&R->r, list->data.sequence.items.start[i]);
    const yaml_node_t *nm = child(R, e, "name");
    if (nm && nm->type == YAML_SCALAR_NODE &&
        strcmp((const char *)nm->data.scalar.value, name) == 0)
      return e;
  }
  return NULL;
}

/* The Reynolds number of a polar entry (0: not given). */
static int polar_re(const wr *R, const yaml_node_t *e, const char *field, double *re)
{
  const yaml_node_t *n = child(R, e, "re");
  *re = 0.0;
  if (n == NULL || ys__yaml_is_null(n))
    return YS_OK;
  int rc = ys__yaml_number(&R->r, n, field, re);
  if (rc == YS_OK && !(*re > 0.0))
    return ys__yaml_error(&R->r, YS_ERR_RANGE, n, field, "%g is not a Reynolds number", *re);
  return rc;
}

/* The polar of airfoil `name` for a station of design Reynolds number
 * re_station (0: unknown): among the polars of the station's configuration
 * (v2; v1 has none to choose), the one whose Re is nearest in log(Re), or
 * the first when re_station or any Re is unknown (docs/files.md). */
static int airfoil_polar(wr *R, const yaml_node_t *list, const stations *st, size_t k,
                         double re_station, ys_polar *p)
{
  const int v2 = R->w->version == 2;
  const char *name = st->name[k];
  const yaml_node_t *e = find_airfoil(R, list, name);
  if (e == NULL)
    return ys__yaml_error(&R->r, YS_ERR_NOT_FOUND, st->at[k],
                          v2 ? "components.blade.outer_shape.airfoils.name"
                             : "components.blade.outer_shape_bem.airfoil_position.labels",
                          "no airfoil named '%.60s' in airfoils:", name);
  const yaml_node_t *pols = child(R, e, "polars");
  int rc = ys__yaml_list(&R->r, pols ? pols : e, "airfoils.polars", "of polars");
  if (rc != YS_OK)
    return rc;
  if (ys__yaml_len(pols) == 0)
    return ys__yaml_error(&R->r, YS_ERR_RANGE, pols, "airfoils.polars", "airfoil '%s' has no polar",
                          name);
  /* v2: the polar set of the station's configuration, its re_sets. */
  const yaml_node_t *set = pols;
  const char *fb = "airfoils.polars.";
  if (v2) {
    const yaml_node_t *chosen = NULL;
    for (size_t i = 0; i < ys__yaml_len(pols) && !chosen; i++) {
      const yaml_node_t *c = ys__yaml_node(&R->r, pols->data.sequence.items.start[i]);
      const yaml_node_t *cn = child(R, c, "configuration");
      if (st->config[k] == NULL ||
          (cn && cn->type == YAML_SCALAR_NODE &&
           strcmp((const char *)cn->data.scalar.value, st->config[k]) == 0))
        chosen = c;
    }
    if (chosen == NULL)
      return ys__yaml_error(&R->r, YS_ERR_NOT_FOUND, st->at[k],
                            "components.blade.outer_shape.airfoils.configuration",
                            "airfoil '%s' has no polar set '%s' (its polars are on line %ld)", name,
                            st->config[k], ys__yaml_line(pols));
    set = child(R, chosen, "re_sets");
    if ((rc = ys__yaml_list(&R->r, set ? set : chosen, "airfoils.polars.re_sets",
                            "of polars by Reynolds number")) != YS_OK)
      return rc;
    if (ys__yaml_len(set) == 0)
      return ys__yaml_error(&R->r, YS_ERR_RANGE, set, "airfoils.polars.re_sets",
                            "airfoil '%s' has no polar", name);
    fb = "airfoils.polars.re_sets.";
  }
  char f_re[64];
  snprintf(f_re, sizeof(f_re), "%sre", fb);
  size_t best = 0;
  const size_t np = ys__yaml_len(set);
  if (np > 1 && re_station > 0.0) {
    double best_d = INFINITY;
    for (size_t i = 0; i < np; i++) {
      double re;
      if ((rc = polar_re(R, ys__yaml_node(&R->r, set->data.sequence.items.start[i]), f_re, &re)) !=
          YS_OK)
        return rc;
      if (re == 0.0) {
        best = 0;
        break;
      }
      const double dist = fabs(log(re / re_station));
      if (dist < best_d) {
        best_d = dist;
        best = i;
      }
    }
  }
  return polar_table(R, ys__yaml_node(&R->r, set->data.sequence.items.start[best]), fb, name, p);
}

/* A polar blended between a and b with weight w on b, on the union of
 * their angles: the same C_L, C_D at every angle as the model's blend of
 * two nodes' polars (linear in r at the same angle of attack). */
static int blend(const ys_polar *a, const ys_polar *b, double w, ys_polar *out)
{
  size_t i = 0, j = 0, n = 0;
  double *al = malloc((a->n + b->n) * sizeof(double));
  if (al == NULL)
    return YS_ERR_NOMEM;
  while (i < a->n || j < b->n) {
    double x;
    if (j >= b->n || (i < a->n && a->alpha[i] < b->alpha[j]))
      x = a->alpha[i++];
    else if (i >= a->n || b->alpha[j] < a->alpha[i])
      x = b->alpha[j++];
    else {
      x = a->alpha[i++];
      j++;
    }
    al[n++] = x;
  }
  int rc = ys_polar_alloc(out, n);
  if (rc == YS_OK) {
    for (size_t k = 0; k < n; k++) {
      double cla, cda, clb, cdb;
      ys_polar_eval(a, al[k], &cla, &cda);
      ys_polar_eval(b, al[k], &clb, &cdb);
      out->alpha[k] = al[k];
      out->cl[k] = (1.0 - w) * cla + w * clb;
      out->cd[k] = (1.0 - w) * cda + w * cdb;
    }
    char name[sizeof(out->name)];
    snprintf(name, sizeof(name), "%.28s|%.28s %.3f", a->name, b->name, w);
    memcpy(out->name, name, sizeof(name));
  }
  free(al);
  return rc;
}

/* ---- the blade ------------------------------------------------------------ */

static int add_grid(double *u, size_t *n, const gv *g)
{
  for (size_t i = 0; i < g->n; i++)
    u[(*n)++] = g->grid[i];
  return YS_OK;
}

static int cmp_double(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static int read_blade(wr *R, const yaml_node_t *root)
{
  ys__windio *w = R->w;
  const int v2 = w->version == 2;
  const yaml_node_t *blade = at(R, root, "components.blade");
  const char *fb = v2 ? "components.blade.outer_shape." : "components.blade.outer_shape_bem.";
  const yaml_node_t *shape = child(R, blade, v2 ? "outer_shape" : "outer_shape_bem");
  if (shape == NULL)
    return ys__yaml_error(&R->r, YS_ERR_PARSE, blade ? blade : ys__yaml_node(&R->r, 1),
                          v2 ? "components.blade.outer_shape" : "components.blade.outer_shape_bem",
                          "missing: the blade's outer shape is what the model needs");
  w->blade_line = ys__yaml_line(shape);
  const yaml_node_t *axis_base = v2 ? blade : shape;
  const char *axis_fb = v2 ? "components.blade." : fb;
  gv chord, twist, x, y, z, pa;
  memset(&chord, 0, sizeof(gv));
  memset(&twist, 0, sizeof(gv));
  memset(&x, 0, sizeof(gv));
  memset(&y, 0, sizeof(gv));
  memset(&z, 0, sizeof(gv));
  memset(&pa, 0, sizeof(gv));
  stations st;
  memset(&st, 0, sizeof(st));
  double *u = NULL;
  int rc;
  if ((rc = take_gv(R, shape, "chord", fb, 1, 1, 1.0, &chord)) != YS_OK ||
      (rc = take_gv(R, shape, "twist", fb, 1, 1, R->deg, &twist)) != YS_OK ||
      (rc = take_gv(R, axis_base, "reference_axis.z", axis_fb, 1, 1, 1.0, &z)) != YS_OK)
    goto done;
  /* Prebend, sweep and the pitch axis: read (and checked) when given. */
  if (at(R, axis_base, "reference_axis.x") &&
      (rc = take_gv(R, axis_base, "reference_axis.x", axis_fb, 1, 0, 1.0, &x)) != YS_OK)
    goto done;
  if (at(R, axis_base, "reference_axis.y") &&
      (rc = take_gv(R, axis_base, "reference_axis.y", axis_fb, 1, 0, 1.0, &y)) != YS_OK)
    goto done;
  const char *pa_key = v2 ? "section_offset_y" : "pitch_axis";
  if (child(R, shape, pa_key) && (rc = take_gv(R, shape, pa_key, fb, 1, 0, 1.0, &pa)) != YS_OK)
    goto done;
  if (x.n) {
    w->val[W_PREBEND] = (ys__value){interp(&x, 1.0), x.line};
    w->key[W_PREBEND] = v2 ? "components.blade.reference_axis.x"
                           : "components.blade.outer_shape_bem.reference_axis.x";
  }
  if (y.n) {
    w->val[W_SWEEP] = (ys__value){interp(&y, 1.0), y.line};
    w->key[W_SWEEP] = v2 ? "components.blade.reference_axis.y"
                         : "components.blade.outer_shape_bem.reference_axis.y";
  }
  if (pa.n) {
    w->val[W_PITCH_AXIS] = (ys__value){interp(&pa, 0.0), pa.line};
    w->key[W_PITCH_AXIS] = v2 ? "components.blade.outer_shape.section_offset_y"
                              : "components.blade.outer_shape_bem.pitch_axis";
  }
  if ((rc = v2 ? stations_v2(R, shape, fb, &st) : stations_v1(R, shape, fb, &st)) != YS_OK)
    goto done;
  const char *f_st = v2 ? "components.blade.outer_shape.airfoils.spanwise_position"
                        : "components.blade.outer_shape_bem.airfoil_position.grid";
  if (fabs(st.pos[0]) > GRID_EPS || fabs(st.pos[st.n - 1] - 1.0) > GRID_EPS) {
    rc = ys__yaml_error(&R->r, YS_ERR_RANGE, st.pos_at[st.pos[0] > GRID_EPS ? 0 : st.n - 1], f_st,
                        "the airfoils run from %g to %g; they must run from 0 (root) to 1 (tip)",
                        st.pos[0], st.pos[st.n - 1]);
    goto done;
  }
  for (size_t i = 1; i < st.n; i++)
    if (!(st.pos[i] > st.pos[i - 1])) {
      rc = ys__yaml_error(&R->r, YS_ERR_RANGE, st.pos_at[i], f_st,
                          "must be strictly increasing: %g follows %g", st.pos[i], st.pos[i - 1]);
      goto done;
    }

  /* The nodes: the union of the grids. */
  if ((u = malloc((chord.n + twist.n + x.n + y.n + st.n) * sizeof(double))) == NULL) {
    rc = YS_ERR_NOMEM;
    goto done;
  }
  size_t nu = 0;
  add_grid(u, &nu, &chord);
  add_grid(u, &nu, &twist);
  /* the reference axis' x and y grids only where they bend the blade: a
   * straight one keeps its nodes (and its hash) */
  for (size_t i = 0; i < x.n; i++)
    if (x.values[i] != 0.0) {
      add_grid(u, &nu, &x);
      break;
    }
  for (size_t i = 0; i < y.n; i++)
    if (y.values[i] != 0.0) {
      add_grid(u, &nu, &y);
      break;
    }
  for (size_t i = 0; i < st.n; i++)
    u[nu++] = st.pos[i];
  qsort(u, nu, sizeof(double), cmp_double);
  size_t n = 0;
  for (size_t i = 0; i < nu; i++)
    if (n == 0 || u[i] - u[n - 1] > GRID_EPS)
      u[n++] = u[i];
  w->span = calloc(n, sizeof(double));
  w->chord = calloc(n, sizeof(double));
  w->twist = calloc(n, sizeof(double));
  w->polar = calloc(n, sizeof(size_t));
  w->prebend = calloc(n, sizeof(double));
  w->sweep = calloc(n, sizeof(double));
  /* At most one polar a station and one blend a node. */
  w->af = calloc(st.n + n, sizeof(ys_polar));
  if (!w->span || !w->chord || !w->twist || !w->polar || !w->prebend || !w->sweep || !w->af) {
    rc = YS_ERR_NOMEM;
    goto done;
  }
  w->n = n;
  for (size_t i = 0; i < n; i++) {
    w->span[i] = interp(&z, u[i]);
    w->chord[i] = interp(&chord, u[i]);
    w->twist[i] = interp(&twist, u[i]);
    w->prebend[i] = x.n ? interp(&x, u[i]) : 0.0;
    w->sweep[i] = y.n ? interp(&y, u[i]) : 0.0;
    if (i > 0 && !(w->span[i] > w->span[i - 1])) {
      rc = ys_diag_set(R->r.d, YS_ERR_RANGE, R->r.path, z.values_line,
                       v2 ? "components.blade.reference_axis.z.values"
                          : "components.blade.outer_shape_bem.reference_axis.z.values",
                       "the blade's z must increase from root to tip: %g m at %g follows %g m",
                       w->span[i], u[i], w->span[i - 1]);
      goto done;
    }
    if (!(w->chord[i] > 0.0)) {
      char f[220];
      snprintf(f, sizeof(f), "%schord.values", fb);
      rc = ys_diag_set(R->r.d, YS_ERR_RANGE, R->r.path, chord.values_line, f,
                       "chord %g m at %g is not positive", w->chord[i], u[i]);
      goto done;
    }
  }
  if (!(w->span[0] >= 0.0)) {
    rc = ys_diag_set(R->r.d, YS_ERR_RANGE, R->r.path, z.values_line,
                     v2 ? "components.blade.reference_axis.z.values"
                        : "components.blade.outer_shape_bem.reference_axis.z.values",
                     "the blade root is at z = %g m; it must be 0 or more", w->span[0]);
    goto done;
  }

  /* One polar a distinct airfoil name, chosen at its first station. */
  const yaml_node_t *afl = at(R, root, "airfoils");
  if ((rc = ys__yaml_list(&R->r, afl ? afl : root, "airfoils", "of airfoils")) != YS_OK)
    goto done;
  const double mu = MU_AIR;
  const double rho = w->val[W_RHO].line ? w->val[W_RHO].v : 1.225;
  const double omega = w->val[W_RATED_SPEED].line ? w->val[W_RATED_SPEED].v : 0.0;
  const double r_hub = w->val[W_HUB_RADIUS].line ? w->val[W_HUB_RADIUS].v : 0.0;
  size_t *st_polar = calloc(st.n, sizeof(size_t));
  if (st_polar == NULL) {
    rc = YS_ERR_NOMEM;
    goto done;
  }
  for (size_t k = 0; k < st.n && rc == YS_OK; k++) {
    size_t j = 0;
    while (j < k && strcmp(st.name[j], st.name[k]) != 0)
      j++;
    if (j < k) {
      st_polar[k] = st_polar[j];
      continue;
    }
    const double c = interp(&chord, st.pos[k]), r = r_hub + interp(&z, st.pos[k]);
    /* The design Reynolds number at rated speed: the blade speed Omega r
     * dominates the relative wind on a modern rotor. */
    const double re_station = omega > 0.0 ? rho * omega * r * c / mu : 0.0;
    if ((rc = airfoil_polar(R, afl, &st, k, re_station, &w->af[w->n_af])) == YS_OK)
      st_polar[k] = w->n_af++;
  }
  /* Each node: the airfoil at its station, or between two stations of
   * different airfoils a blend weighted linearly in span. */
  for (size_t i = 0; i < n && rc == YS_OK; i++) {
    size_t k = 0;
    while (k + 1 < st.n && st.pos[k + 1] <= u[i] + GRID_EPS)
      k++;
    if (fabs(u[i] - st.pos[k]) <= GRID_EPS || k + 1 >= st.n || st_polar[k] == st_polar[k + 1]) {
      w->polar[i] = st_polar[k];
      continue;
    }
    const double za = interp(&z, st.pos[k]), zb = interp(&z, st.pos[k + 1]);
    const double wt = (w->span[i] - za) / (zb - za);
    if ((rc = blend(&w->af[st_polar[k]], &w->af[st_polar[k + 1]], wt, &w->af[w->n_af])) == YS_OK)
      w->polar[i] = w->n_af++;
  }
  free(st_polar);
  if (rc != YS_OK)
    goto done;
  w->val[W_TIP_RADIUS] = (ys__value){r_hub + w->span[n - 1], z.line};
  w->key[W_TIP_RADIUS] = v2 ? "components.hub.diameter / 2 + components.blade.reference_axis.z"
                            : "components.hub.diameter / 2 + "
                              "components.blade.outer_shape_bem.reference_axis.z";
done:
  free(u);
  stations_free(&st);
  gv_free(&chord);
  gv_free(&twist);
  gv_free(&x);
  gv_free(&y);
  gv_free(&z);
  gv_free(&pa);
  return rc;
}

/* ---- the whole file ------------------------------------------------------- */

int ys__windio_detect(const yaml_document_t *doc)
{
  const yaml_node_t *root = yaml_document_get_root_node((yaml_document_t *)doc);
  if (root == NULL || root->type != YAML_MAPPING_NODE)
    return 0;
  for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top;
       p++) {
    const yaml_node_t *k = yaml_document_get_node((yaml_document_t *)doc, p->key);
    if (k && k->type == YAML_SCALAR_NODE) {
      const char *s = (const char *)k->data.scalar.value;
      if (!strcmp(s, "components") || !strcmp(s, "assembly"))
        return 1;
    }
  }
  return 0;
}

int ys__windio_is_direct(const yaml_document_t *doc, const char *const *keys, size_t n)
{
  if (!ys__windio_detect(doc))
    return 0;
  const yaml_node_t *root = yaml_document_get_root_node((yaml_document_t *)doc);
  for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top;
       p++) {
    const yaml_node_t *k = yaml_document_get_node((yaml_document_t *)doc, p->key);
    if (k == NULL || k->type != YAML_SCALAR_NODE)
      continue;
    const char *s = (const char *)k->data.scalar.value;
    for (size_t i = 0; i < n; i++)
      if (strcmp(s, keys[i]) == 0 && strcmp(s, "name") != 0 && strcmp(s, "airfoils") != 0)
        return 0;
  }
  return 1;
}

void ys__windio_free(ys__windio *w)
{
  if (w == NULL)
    return;
  free(w->span);
  free(w->chord);
  free(w->twist);
  free(w->prebend);
  free(w->sweep);
  free(w->polar);
  for (size_t i = 0; w->af && i < w->n_af; i++)
    ys_polar_free(&w->af[i]);
  free(w->af);
  memset(w, 0, sizeof(*w));
}

/* windIO's cone_angle and uptilt are positive for an upwind rotor coned
 * and tilted away from the tower; ElastoDyn's PreCone and ShftTilt, and so
 * the turbine's precone and tilt, are negative for the same rotor. */
static int read_scalars(wr *R, const yaml_node_t *root)
{
  const int v2 = R->w->version == 2;
  const double deg = R->deg, rpm = M_PI / 30.0;
  int rc;
  const yaml_node_t *nb = at(R, root, "assembly.number_of_blades");
  if (nb && !ys__yaml_is_null(nb)) {
    long b;
    if ((rc = ys__yaml_int(&R->r, nb, "assembly.number_of_blades", 1, 20, &b)) != YS_OK)
      return rc;
    R->w->val[W_BLADES] = (ys__value){(double)b, ys__yaml_line(nb)};
    R->w->key[W_BLADES] = "assembly.number_of_blades";
  }
  if ((rc = take(R, root, W_HUB_RADIUS, "components.hub.diameter", 0.5)) != YS_OK ||
      (rc = take(R, root, W_HUB_HEIGHT, "assembly.hub_height", 1.0)) != YS_OK ||
      (rc = take(R, root, W_PRECONE, "components.hub.cone_angle", -deg)) != YS_OK)
    return rc;
  if (v2) {
    if ((rc = take(R, root, W_TILT, "components.drivetrain.outer_shape.uptilt", -deg)) != YS_OK ||
        (rc = take(R, root, W_GEARBOX, "components.drivetrain.gearbox.gear_ratio", 1.0)) != YS_OK ||
        (rc = take(R, root, W_RATED_POWER, "assembly.rated_power", 1.0)) != YS_OK ||
        (rc = take(R, root, W_MIN_SPEED, "control.min_rotor_speed", rpm)) != YS_OK ||
        (rc = take(R, root, W_RATED_SPEED, "control.rated_rotor_speed", rpm)) != YS_OK ||
        (rc = take(R, root, W_TSR, "control.optimal_tsr", 1.0)) != YS_OK ||
        (rc = take(R, root, W_FINE_PITCH, "control.fine_pitch", deg)) != YS_OK ||
        (rc = take(R, root, W_MAX_PITCH, "control.max_pitch_limit", deg)) != YS_OK ||
        (rc = take(R, root, W_CUT_OUT, "assembly.cut_out_wind_speed", 1.0)) != YS_OK ||
        (rc = take(R, root, W_CONST_POWER, "control.constant_power", 1.0)) != YS_OK ||
        (rc = take(R, root, W_GAIN, "control.region2_k", 1.0)) != YS_OK)
      return rc;
    if (!R->w->val[W_RATED_POWER].line &&
        (rc = take(R, root, W_RATED_POWER, "control.rated_power", 1.0)) != YS_OK)
      return rc;
  } else {
    if ((rc = take(R, root, W_TILT, "components.nacelle.drivetrain.uptilt", -1.0)) != YS_OK ||
        (rc = take(R, root, W_GEARBOX, "components.nacelle.drivetrain.gear_ratio", 1.0)) != YS_OK ||
        (rc = take(R, root, W_RHO, "environment.air_density", 1.0)) != YS_OK ||
        (rc = take(R, root, W_RATED_POWER, "assembly.rated_power", 1.0)) != YS_OK ||
        (rc = take(R, root, W_MIN_SPEED, "control.torque.VS_minspd", 1.0)) != YS_OK ||
        (rc = take(R, root, W_RATED_SPEED, "control.torque.VS_maxspd", 1.0)) != YS_OK ||
        (rc = take(R, root, W_TSR, "control.torque.tsr", 1.0)) != YS_OK ||
        (rc = take(R, root, W_FINE_PITCH, "control.pitch.min_pitch", 1.0)) != YS_OK ||
        (rc = take(R, root, W_MAX_PITCH, "control.pitch.max_pitch", 1.0)) != YS_OK ||
        (rc = take(R, root, W_CUT_OUT, "control.supervisory.Vout", 1.0)) != YS_OK)
      return rc;
  }
  /* v2 keeps the environment out of the turbine file; a v1 file may too. */
  if (!R->w->val[W_RHO].line)
    take(R, root, W_RHO, "environment.air_density", 1.0);
  return YS_OK;
}

int ys__windio_read(const char *path, yaml_document_t *doc, const ys__ref *ref, ys__windio *out,
                    ys_diag *d)
{
  memset(out, 0, sizeof(*out));
  yaml_document_t own;
  int rc;
  if (doc == NULL) {
    if ((rc = ys__yaml_load(path, "windIO", &own, d)) != YS_OK) {
      if (rc == YS_ERR_IO && ref != NULL && d != NULL)
        ys_diag_set(d, rc, ref->file, ref->line, ref->key, "cannot open '%s'", path);
      return rc;
    }
    doc = &own;
  }
  wr R = {{path, doc, d}, out, 1.0};
  const yaml_node_t *root = yaml_document_get_root_node(doc);
  if (!ys__windio_detect(doc)) {
    rc = ys__yaml_error(&R.r, YS_ERR_PARSE, root, "",
                        "not a windIO turbine: no components: or assembly:");
    goto done;
  }
  /* v2 names its version and moved the outer shape; either tells it. */
  const yaml_node_t *ver = child(&R, root, "windIO_version");
  const char *vs = ver && ver->type == YAML_SCALAR_NODE ? (const char *)ver->data.scalar.value : "";
  out->version = (vs[0] == '2' || at(&R, root, "components.blade.outer_shape")) &&
                         !at(&R, root, "components.blade.outer_shape_bem")
                     ? 2
                     : 1;
  R.deg = out->version == 2 ? YS_RAD_PER_DEG : 1.0;
  if ((rc = read_scalars(&R, root)) != YS_OK || (rc = read_blade(&R, root)) != YS_OK)
    goto done;
done:
  if (rc != YS_OK)
    ys__windio_free(out);
  if (doc == &own)
    yaml_document_delete(&own);
  return rc;
}
