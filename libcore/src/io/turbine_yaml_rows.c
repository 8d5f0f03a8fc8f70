/* turbine_yaml_rows.c: the turbine YAML's inline tables: airfoils
 * (alpha, c_l, c_d rows) and blade rows (r, chord, twist, airfoil), each row
 * checked and named by its line. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include "yawsweep/angle.h"
#include "ys__turbine_yaml.h"

int ys__ty_need(const loader *L, int id, int set, const char *how)
{
  if (set)
    return YS_OK;
  return ys_diag_set(L->d, YS_ERR_PARSE, L->path, 0, L->key[id].name, "missing: give %s", how);
}

/* ------------------------------------------------------------- airfoils */

static const char *const table_field[3] = {"airfoils.table.alpha", "airfoils.table.cl",
                                           "airfoils.table.cd"};

static int inline_table(const loader *L, const yaml_node_t *tab, ys_polar *p)
{
  int rc;
  if ((rc = ys__yaml_list(&L->r, tab, "airfoils.table", "of [alpha_deg, cl, cd] rows")) != YS_OK)
    return rc;
  const size_t n = ys__yaml_len(tab);
  if (n < 2)
    return ys__yaml_error(&L->r, YS_ERR_RANGE, tab, "airfoils.table",
                          "needs at least 2 rows, has %zu", n);
  if ((rc = ys_polar_alloc(p, n)) != YS_OK)
    return rc;
  long first_line = 0, last_line = 0;
  for (size_t k = 0; k < n; k++) {
    const yaml_node_t *row = ys__yaml_node(&L->r, tab->data.sequence.items.start[k]);
    last_line = ys__yaml_line(row);
    if (k == 0)
      first_line = last_line;
    if (row->type != YAML_SEQUENCE_NODE || ys__yaml_len(row) != 3)
      return ys__yaml_error(&L->r, YS_ERR_PARSE, row, "airfoils.table",
                            "row %zu is %s of %zu values; expected [alpha_deg, cl, cd]", k + 1,
                            row->type == YAML_SEQUENCE_NODE ? "a list" : ys__yaml_kind(row),
                            row->type == YAML_SEQUENCE_NODE ? ys__yaml_len(row) : (size_t)1);
    double v[3];
    for (int c = 0; c < 3; c++)
      if ((rc = ys__yaml_number(&L->r, ys__yaml_node(&L->r, row->data.sequence.items.start[c]),
                                table_field[c], &v[c])) != YS_OK)
        return rc;
    if (k > 0 && !(v[0] * YS_RAD_PER_DEG > p->alpha[k - 1]))
      return ys__yaml_error(&L->r, YS_ERR_RANGE, row, table_field[0],
                            "angles must be strictly increasing: %g deg follows %g deg", v[0],
                            ys_angle_deg(p->alpha[k - 1]));
    if (v[2] < 0.0)
      return ys__yaml_error(&L->r, YS_ERR_RANGE, row, table_field[2],
                            "drag must not be negative, got %g", v[2]);
    p->alpha[k] = v[0] * YS_RAD_PER_DEG;
    p->cl[k] = v[1];
    p->cd[k] = v[2];
  }
  if ((rc = ys__polar_check_span(p, L->path, first_line, last_line, table_field[0], L->d)) != YS_OK)
    return rc;
  return ys_polar_check(p, L->path, L->d);
}

/* One `airfoils:` entry: {name, file} or {name, table}. */
static int inline_airfoil(const loader *L, const yaml_node_t *item, size_t k, ys_polar *p)
{
  int rc;
  if (item->type != YAML_MAPPING_NODE)
    return ys__yaml_error(&L->r, YS_ERR_PARSE, item, "airfoils",
                          "entry %zu is %s; expected a mapping with name: and file: or table:",
                          k + 1, ys__yaml_kind(item));
  enum { E_NAME, E_FILE, E_TABLE, E_COUNT };
  static const char *const entry_key[E_COUNT] = {"name", "file", "table"};
  static const char *const entry_field[E_COUNT] = {"airfoils.name", "airfoils.file",
                                                   "airfoils.table"};
  const yaml_node_t *val[E_COUNT] = {NULL, NULL, NULL};
  for (const yaml_node_pair_t *q = item->data.mapping.pairs.start; q < item->data.mapping.pairs.top;
       q++) {
    const yaml_node_t *kn = ys__yaml_node(&L->r, q->key);
    const char *ks = NULL;
    if ((rc = ys__yaml_text(&L->r, kn, "airfoils", &ks)) != YS_OK)
      return rc;
    int e = 0;
    while (e < E_COUNT && strcmp(ks, entry_key[e]) != 0)
      e++;
    if (e == E_COUNT) {
      char field[128];
      snprintf(field, sizeof(field), "airfoils.%s", ks);
      return ys__yaml_error(&L->r, YS_ERR_PARSE, kn, field,
                            "unknown key in airfoils entry %zu (known: name, file, table)", k + 1);
    }
    if (val[e])
      return ys__yaml_error(&L->r, YS_ERR_PARSE, kn, entry_field[e],
                            "given twice in airfoils entry %zu", k + 1);
    val[e] = ys__yaml_node(&L->r, q->value);
  }
  const yaml_node_t *name = val[E_NAME], *file = val[E_FILE], *table = val[E_TABLE];
  if ((file != NULL) == (table != NULL))
    return ys__yaml_error(
        &L->r, YS_ERR_PARSE, item, "airfoils",
        "entry %zu needs exactly one of file: (an AirfoilInfo file) or table:", k + 1);
  /* The name first, so that a table's diagnostics can use it. */
  char pname[sizeof(p->name)];
  snprintf(pname, sizeof(pname), "airfoil%zu", k + 1);
  if (name) {
    const char *s = NULL;
    if ((rc = ys__yaml_text(&L->r, name, "airfoils.name", &s)) != YS_OK)
      return rc;
    if (*s == '\0' || strlen(s) >= sizeof(p->name))
      return ys__yaml_error(&L->r, YS_ERR_RANGE, name, "airfoils.name", "needs 1 to %zu characters",
                            sizeof(p->name) - 1);
    snprintf(pname, sizeof(pname), "%s", s);
  }
  if (file) {
    const char *rel = NULL;
    if ((rc = ys__yaml_text(&L->r, file, "airfoils.file", &rel)) != YS_OK)
      return rc;
    char *path = ys__path_resolve(L->path, rel);
    if (!path)
      return YS_ERR_NOMEM;
    const ys__ref ref = {L->path, ys__yaml_line(file), "airfoils.file"};
    rc = ys__airfoilinfo_read(path, &ref, p, L->d);
    free(path);
    /* A file's airfoil keeps its file stem unless named. */
    if (rc == YS_OK && name)
      memcpy(p->name, pname, sizeof(p->name));
    return rc;
  }
  memcpy(p->name, pname, sizeof(p->name));
  return inline_table(L, table, p);
}

void ys__ty_polars_free(ys_polar *pol, size_t n)
{
  if (pol)
    for (size_t i = 0; i < n; i++)
      ys_polar_free(&pol[i]);
  free(pol);
}

/* The polars, from `airfoils:` or else from AeroDyn's AFNames; the caller
 * owns the array. */
int ys__ty_take_airfoils(loader *L, ys_polar **out, size_t *n_out)
{
  int rc;
  *out = NULL;
  *n_out = 0;
  const yaml_node_t *list = L->key[K_AIRFOILS].value;
  if (!list && L->wi.af) {
    /* The windIO blade's polars (and blends), moved. */
    *out = L->wi.af;
    *n_out = L->wi.n_af;
    L->wi.af = NULL;
    L->wi.n_af = 0;
    L->from[K_AIRFOILS] = (origin){L->wi_path, 0, "airfoils"};
    return YS_OK;
  }
  if (list && L->wi.n && !L->key[K_BLADE].value)
    return ys__yaml_error(&L->r, YS_ERR_PARSE, list, "airfoils",
                          "the windIO blade names its own airfoils; inline airfoils: need an "
                          "inline blade: too");
  if (!list) {
    if (!L->ad.af)
      return ys__ty_need(L, K_AIRFOILS, 0, "airfoils:, aerodyn: or windio:");
    /* Move AeroDyn's polars instead of copying them. */
    *out = L->ad.af;
    *n_out = L->ad.n_af;
    L->ad.af = NULL;
    L->ad.n_af = 0;
    L->from[K_AIRFOILS] = (origin){L->ad_path, 0, "AFNames"};
    return YS_OK;
  }
  if ((rc = ys__yaml_list(&L->r, list, "airfoils", "of airfoils")) != YS_OK)
    return rc;
  const size_t n = ys__yaml_len(list);
  if (n == 0)
    return ys__yaml_error(&L->r, YS_ERR_RANGE, list, "airfoils", "the list is empty");
  ys_polar *pol = calloc(n, sizeof(*pol));
  if (!pol)
    return YS_ERR_NOMEM;
  for (size_t k = 0; k < n; k++) {
    const yaml_node_t *item = ys__yaml_node(&L->r, list->data.sequence.items.start[k]);
    if ((rc = inline_airfoil(L, item, k, &pol[k])) != YS_OK)
      goto fail_airfoil;
    /* Blade rows may name their airfoil, so names must be unique. */
    for (size_t j = 0; j < k; j++)
      if (strcmp(pol[j].name, pol[k].name) == 0) {
        rc = ys__yaml_error(&L->r, YS_ERR_PARSE, item, "airfoils.name",
                            "airfoil name '%s' is used twice (entries %zu and %zu)", pol[k].name,
                            j + 1, k + 1);
        goto fail_airfoil;
      }
  }
  L->from[K_AIRFOILS] = (origin){L->path, L->key[K_AIRFOILS].line, "airfoils"};
  *out = pol;
  *n_out = n;
  return YS_OK;

fail_airfoil:
  ys__ty_polars_free(pol, n);
  return rc;
}

/* ---------------------------------------------------------------- blade */

/* A blade row's airfoil: a 1-based index, or a name (always a name when
 * quoted, so that an airfoil may be called "1"). */
static int row_airfoil(const loader *L, const ys_turbine *t, const yaml_node_t *n, size_t *out)
{
  const char *s = NULL;
  int rc = ys__yaml_text(&L->r, n, "blade.airfoil", &s);
  if (rc != YS_OK)
    return rc;
  double x;
  if (n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && ys__parse_number(s, strlen(s), &x) == 0) {
    if (x != floor(x) || x < 1.0 || x > (double)t->n_polars)
      return ys__yaml_error(&L->r, YS_ERR_RANGE, n, "blade.airfoil",
                            "airfoil %g is not one of the %zu airfoils (1 to %zu)", x, t->n_polars,
                            t->n_polars);
    *out = (size_t)x - 1;
    return YS_OK;
  }
  for (size_t i = 0; i < t->n_polars; i++)
    if (strcmp(t->polars[i].name, s) == 0) {
      *out = i;
      return YS_OK;
    }
  return ys__yaml_error(&L->r, YS_ERR_NOT_FOUND, n, "blade.airfoil", "no airfoil named '%.60s'", s);
}

static const char *const blade_field[3] = {"blade.r", "blade.chord", "blade.twist"};

static int inline_blade(const loader *L, ys_turbine *t)
{
  int rc;
  const yaml_node_t *list = L->key[K_BLADE].value;
  for (size_t k = 0; k < t->n_nodes; k++) {
    const yaml_node_t *row = ys__yaml_node(&L->r, list->data.sequence.items.start[k]);
    const size_t nv = row->type == YAML_SEQUENCE_NODE ? ys__yaml_len(row) : 0;
    if (nv != 4 && nv != 6)
      return ys__yaml_error(&L->r, YS_ERR_PARSE, row, "blade",
                            "row %zu is %s of %zu values; expected [r_m, chord_m, twist_deg, "
                            "airfoil] or [r_m, chord_m, twist_deg, airfoil, prebend_m, sweep_m]",
                            k + 1, row->type == YAML_SEQUENCE_NODE ? "a list" : ys__yaml_kind(row),
                            row->type == YAML_SEQUENCE_NODE ? nv : (size_t)1);
    if (k > 0 && nv != ys__yaml_len(ys__yaml_node(&L->r, list->data.sequence.items.start[0])))
      return ys__yaml_error(&L->r, YS_ERR_PARSE, row, "blade",
                            "row %zu has %zu values, the first row %zu: every row gives the same",
                            k + 1, nv,
                            ys__yaml_len(ys__yaml_node(&L->r, list->data.sequence.items.start[0])));
    if (nv == 6) {
      static const char *const cf[2] = {"blade.prebend", "blade.sweep"};
      for (int c = 0; c < 2; c++) {
        double x;
        if ((rc =
                 ys__yaml_number(&L->r, ys__yaml_node(&L->r, row->data.sequence.items.start[4 + c]),
                                 cf[c], &x)) != YS_OK)
          return rc;
        (c == 0 ? t->node_prebend : t->node_sweep)[k] = x;
      }
    }
    double v[3];
    for (int c = 0; c < 3; c++)
      if ((rc = ys__yaml_number(&L->r, ys__yaml_node(&L->r, row->data.sequence.items.start[c]),
                                blade_field[c], &v[c])) != YS_OK)
        return rc;
    if (k > 0 && !(v[0] > t->node_r[k - 1]))
      return ys__yaml_error(&L->r, YS_ERR_RANGE, row, "blade.r",
                            "radii must be strictly increasing: %g m follows %g m", v[0],
                            t->node_r[k - 1]);
    if (!(v[1] > 0.0))
      return ys__yaml_error(&L->r, YS_ERR_RANGE, row, "blade.chord",
                            "chord must be positive, got %g m", v[1]);
    if (fabs(v[2]) > 180.0)
      return ys__yaml_error(&L->r, YS_ERR_RANGE, row, "blade.twist",
                            "twist %g deg is outside [-180, 180]", v[2]);
    if ((rc = row_airfoil(L, t, ys__yaml_node(&L->r, row->data.sequence.items.start[3]),
                          &t->node_polar[k])) != YS_OK)
      return rc;
    t->node_r[k] = v[0];
    t->node_chord[k] = v[1];
    t->node_twist[k] = v[2] * YS_RAD_PER_DEG;
  }
  return YS_OK;
}

/* Allocates the turbine's arrays, moves the polars in (the caller's array
 * keeps only emptied entries) and fills the nodes from `blade:` or from the
 * AeroDyn blade file, where r = R_hub + BlSpn with the turbine's R_hub. */
int ys__ty_take_blade(loader *L, ys_turbine *t, ys_polar *pol, size_t n_pol)
{
  int rc;
  const yaml_node_t *list = L->key[K_BLADE].value;
  size_t n;
  if (list) {
    if ((rc = ys__yaml_list(&L->r, list, "blade", "of [r_m, chord_m, twist_deg, airfoil] rows")) !=
        YS_OK)
      return rc;
    if ((n = ys__yaml_len(list)) < 2)
      return ys__yaml_error(&L->r, YS_ERR_RANGE, list, "blade", "needs at least 2 nodes, has %zu",
                            n);
  } else if (L->ad.blade.n) {
    n = L->ad.blade.n;
  } else if (L->wi.n) {
    n = L->wi.n;
  } else {
    return ys__ty_need(L, K_BLADE, 0, "blade:, aerodyn: or windio:");
  }
  if ((rc = ys_turbine_alloc(t, n, n_pol)) != YS_OK)
    return rc;
  for (size_t i = 0; i < n_pol; i++) {
    t->polars[i] = pol[i];
    memset(&pol[i], 0, sizeof(pol[i]));
  }
  if (list) {
    L->from[K_BLADE] = (origin){L->path, L->key[K_BLADE].line, "blade"};
    return inline_blade(L, t);
  }
  if (L->wi.n && !L->ad.blade.n) {
    /* windIO spans run along z from the blade root: r = R_hub + z. */
    for (size_t k = 0; k < n; k++) {
      t->node_r[k] = t->r_hub + L->wi.span[k];
      t->node_chord[k] = L->wi.chord[k];
      t->node_twist[k] = L->wi.twist[k];
      t->node_polar[k] = L->wi.polar[k];
      t->node_prebend[k] = L->wi.prebend[k];
      t->node_sweep[k] = L->wi.sweep[k];
    }
    L->from[K_BLADE] = (origin){L->wi_path, L->wi.blade_line,
                                L->wi.version == 2 ? "components.blade.outer_shape"
                                                   : "components.blade.outer_shape_bem"};
    return YS_OK;
  }
  const ys__blade *b = &L->ad.blade;
  for (size_t k = 0; k < n; k++) {
    t->node_r[k] = t->r_hub + b->span[k];
    t->node_chord[k] = b->chord[k];
    t->node_twist[k] = b->twist[k];
    t->node_polar[k] = b->afid[k];
    t->node_prebend[k] = b->crv[k];
    t->node_sweep[k] = b->swp[k];
  }
  /* AeroDyn's rule: the file's curvature angle leans each node. */
  if ((t->node_crvang = malloc(n * sizeof(double))) == NULL)
    return YS_ERR_NOMEM;
  memcpy(t->node_crvang, b->crvang, n * sizeof(double));
  L->from[K_BLADE] = (origin){L->ad.blade_path, 0, "blade"};
  return YS_OK;
}
