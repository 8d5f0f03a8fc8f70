/* ys__turbine_yaml.h: what the turbine YAML loader (turbine_yaml.c: keys,
 * files, scalars, the check) shares with its inline tables
 * (turbine_yaml_rows.c: airfoils and blade rows). Not part of the public API. */
#ifndef YS__TURBINE_YAML_H
#define YS__TURBINE_YAML_H

#include <stddef.h>

#include "yawsweep/turbine.h"
#include "ys__openfast.h"
#include "ys__windio.h"
#include "ys__yaml.h"

enum key_id {
  K_NAME,
  K_AERODYN,
  K_ELASTODYN,
  K_DISCON,
  K_SERVODYN,
  K_BLADES,
  K_TIP_RADIUS,
  K_HUB_RADIUS,
  K_HUB_HEIGHT,
  K_AIR_DENSITY,
  K_GEARBOX_RATIO,
  K_GAIN,
  K_GAIN_GENERATOR,
  K_PITCH_DEG,
  K_PRECONE_DEG,
  K_TILT_DEG,
  K_AIRFOILS,
  K_BLADE,
  K_RATED_POWER,
  K_RATED_RPM,
  K_MIN_RPM,
  K_TSR_OPT,
  K_GEN_EFF,
  K_RATED_TORQUE,
  K_PITCH_RPM,
  K_MAX_PITCH_DEG,
  K_CONST_POWER,
  K_CUT_OUT,
  K_PEAK_SHAVING,
  K_FST,
  K_WINDIO,
  K_COUNT
};

/* Where a turbine value came from: the YAML or one of the files it names. */
typedef struct origin {
  const char *file; /* NULL: a default */
  long line;
  const char *key;
} origin;

typedef struct loader {
  const char *path; /* the YAML file */
  yaml_document_t *doc;
  ys_diag *d;
  ys__yaml_reader r;         /* path, doc and d, for the getters */
  ys__yaml_key key[K_COUNT]; /* the value node of each key given, and the line of its key */
  origin from[K_COUNT];
  /* The files named by the YAML, resolved against its folder, and what
   * was read from them. */
  char *ed_path, *ad_path, *dc_path, *sd_path;
  /* The deck's .fst: fst: in the YAML, or the file itself (direct). */
  int direct;
  char *fst_path;
  ys__fst fst;
  /* The windIO file: windio: in the YAML, or the file itself (direct). */
  int direct_windio;
  char *wi_path;
  ys__windio wi;
  /* Who named each file (F_*), for the trace. */
  origin named[6];
  ys__elastodyn ed;
  ys__aerodyn ad;
  ys__discon dc;
  ys__servodyn sd;
} loader;

enum { F_FST, F_ED, F_AD, F_SD, F_DC, F_WI };

/* An error for key id missing when nothing else gave its value (set 0). */
int ys__ty_need(const loader *L, int id, int set, const char *how);
/* The airfoils: inline (airfoils:) or the AeroDyn deck's; *out malloc'd. */
int ys__ty_take_airfoils(loader *L, ys_polar **out, size_t *n_out);
void ys__ty_polars_free(ys_polar *pol, size_t n);
/* The blade: inline rows (blade:) or the AeroDyn blade file. */
int ys__ty_take_blade(loader *L, ys_turbine *t, ys_polar *pol, size_t n_pol);

/* The turbine YAML loader, or (direct_fst) the .fst loader, that also
 * fills `from` (NULL if not needed); turbine_load.c dispatches to it. */
int ys__turbine_load_yaml_traced(const char *path, int direct_fst, ys_turbine *out,
                                 ys_turbine_origins *from, ys_diag *d);

#endif
