/* ys__windio.h: the windIO turbine ontology reader (windio.c), v1.x
 * (components.blade.outer_shape_bem, angles in rad) and v2
 * (components.blade.outer_shape and reference_axis, angles in deg), for
 * the turbine YAML loader (turbine_yaml.c). It takes only what the model
 * needs, each value with the line it came from and its windIO path, and
 * reports a bad one by file, line and windIO path. Not part of the public
 * API; docs/files.md has the mapping table. */
#ifndef YS__WINDIO_H
#define YS__WINDIO_H

#include <stddef.h>

#include <yaml.h>

#include "yawsweep/polar.h"
#include "yawsweep/status.h"
#include "ys__openfast.h"

/* The scalars, in the turbine's units (SI, rad, rad/s); line 0: absent. */
enum {
  W_BLADES,      /* assembly.number_of_blades */
  W_HUB_RADIUS,  /* components.hub.diameter / 2 */
  W_TIP_RADIUS,  /* hub radius + the reference axis' z at the tip */
  W_HUB_HEIGHT,  /* assembly.hub_height */
  W_RHO,         /* environment.air_density (v1) */
  W_PRECONE,     /* components.hub.cone_angle */
  W_TILT,        /* drivetrain uptilt */
  W_GEARBOX,     /* drivetrain gear_ratio */
  W_RATED_POWER, /* assembly.rated_power, or control.rated_power (v2) */
  W_MIN_SPEED,   /* control.torque.VS_minspd (v1), control.min_rotor_speed (v2) */
  W_RATED_SPEED, /* control.torque.VS_maxspd (v1), control.rated_rotor_speed (v2) */
  W_TSR,         /* control.torque.tsr (v1), control.optimal_tsr (v2) */
  W_FINE_PITCH,  /* control.pitch.min_pitch (v1), control.fine_pitch (v2) */
  W_MAX_PITCH,   /* control.pitch.max_pitch (v1), control.max_pitch_limit (v2) */
  W_CUT_OUT,     /* control.supervisory.Vout (v1), assembly.cut_out_wind_speed (v2) */
  W_CONST_POWER, /* control.constant_power (v2) */
  W_GAIN,        /* control.region2_k (v2), N m/rpm^2 on the generator, as given */
  W_PREBEND,     /* reference_axis.x at the tip, m (read, not modelled) */
  W_SWEEP,       /* reference_axis.y at the tip, m (read, not modelled) */
  W_PITCH_AXIS,  /* pitch_axis (v1) or section_offset_y (v2) at the root (read, not modelled) */
  W_COUNT
};

typedef struct ys__windio {
  int version; /* 1 or 2 */
  ys__value val[W_COUNT];
  const char *key[W_COUNT]; /* the windIO path of each value */
  /* The blade at n nodes (the union of the chord, twist, airfoil and
   * reference-axis x and y grids): span along z from the blade root, m; chord, m; twist, rad;
   * polar, an index into af. */
  size_t n;
  double *span, *chord, *twist;
  double *prebend, *sweep; /* m, reference_axis.x and .y (0 when not given) */
  size_t *polar;
  long blade_line; /* the line of the blade's outer shape */
  /* The polars the blade uses: one per airfoil named (the polar chosen by
   * the Reynolds-number rule of docs/files.md), and one blend for each node
   * between two different airfoils. */
  size_t n_af;
  ys_polar *af;
  char notes[512]; /* what was chosen or defaulted, for the user ("" = none) */
} ys__windio;

/* Whether the root of a YAML document looks like a windIO turbine: a
 * mapping with components: or assembly: (airfoils: alone is also a turbine
 * YAML key). */
int ys__windio_detect(const yaml_document_t *doc);

/* Reads the windIO file `path`: from `doc` when given (already loaded),
 * else it is loaded here; `ref` names who named it (NULL: given directly).
 * @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE,
 *         YS_ERR_NOT_FOUND (an airfoil named by the blade is not in
 *         airfoils:), YS_ERR_NOMEM; `d` names file, line and windIO path. */
int ys__windio_read(const char *path, yaml_document_t *doc /* NULL: load it */,
                    const ys__ref *ref /* NULL if given directly */, ys__windio *out, ys_diag *d);

void ys__windio_free(ys__windio *w);

/* Sea-level air of the standard atmosphere, kg/m^3: the density when a
 * windIO file gives none (v2 files never do). */
#define YS__WINDIO_RHO 1.225

/* A file given as the turbine is a windIO file when its root looks like one
 * (ys__windio_detect) and holds none of the turbine YAML's own keys (the n
 * names in `keys`) but name: and airfoils:; otherwise it is a turbine YAML, whose unknown
 * keys are reported as such. */
int ys__windio_is_direct(const yaml_document_t *doc, const char *const *keys, size_t n);

#endif
