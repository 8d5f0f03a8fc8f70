/* ys__openfast.h: private interface between the OpenFAST/ROSCO file readers
 * (openfast.c, on the text layer of openfast_text.c) and the turbine YAML
 * loader (turbine_yaml.c). Each reader takes
 * only the values the model needs and reports a bad one with file, line and
 * key. The readers work on a file already split into lines (ys__lines), so
 * that a fuzz target can feed them a buffer instead of a file. */
#ifndef YS__OPENFAST_H
#define YS__OPENFAST_H

#include <stddef.h>

#include "yawsweep/polar.h"
#include "yawsweep/status.h"

/* Who named a file, so that "cannot open" points at the line that holds the
 * bad path rather than at the path alone. */
typedef struct ys__ref {
  const char *file; /* the referring file (a YAML or an AeroDyn file) */
  long line;        /* 1-based line of the reference in `file` */
  const char *key;  /* the key that holds the path, e.g. "aerodyn", "AFNames" */
} ys__ref;

/* Records "cannot <what> 'path': strerror(err)" as YS_ERR_IO, at the
 * reference when `ref` is not NULL, else at `path`; returns YS_ERR_IO. */
int ys__io_error(const char *path, const ys__ref *ref, int err, const char *what, ys_diag *d);

/* A text file split into lines in place. */
typedef struct ys__lines {
  char *buf;   /* the file's bytes, each line NUL-terminated, "\r\n" cut */
  char **line; /* line[i] is line i + 1 of the file */
  size_t n;
} ys__lines;

/* Reads `path` and splits it into lines. A missing or unreadable file gives
 * YS_ERR_IO; the diagnostic names `ref` when it is not NULL, else `path`.
 * @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE (NUL byte, too large), YS_ERR_NOMEM */
int ys__lines_read(const char *path, const ys__ref *ref, ys__lines *out, ys_diag *d);

/* The same from memory (n bytes, need not be NUL-terminated); `path` only
 * names the input in diagnostics. @retval YS_OK, YS_ERR_PARSE, YS_ERR_NOMEM */
int ys__lines_parse(const char *data, size_t n, const char *path, ys__lines *out, ys_diag *d);

/* Frees the lines; NULL and an already freed struct are allowed. */
void ys__lines_free(ys__lines *l);

/* Parses a number the way the readers do: the whole text must be a number
 * (a Fortran "1.0D+00" exponent is accepted). Returns 0 and sets *v, or
 * YS__NUM_SYNTAX, or YS__NUM_NONFINITE (NaN, infinity, overflow). */
enum { YS__NUM_SYNTAX = 1, YS__NUM_NONFINITE = 2 };
int ys__parse_number(const char *s, size_t n, double *v);

/* `rel` resolved against the folder of `base_file` (absolute `rel` and a
 * `base_file` without a folder leave it as is); backslashes become slashes,
 * as OpenFAST decks written on Windows use them. Returns a malloc'd string or
 * NULL when out of memory. */
char *ys__path_resolve(const char *base_file, const char *rel);

/* The file name of `path` without folder and last extension, truncated to
 * fit n bytes ("Airfoils/NACA64_A17.dat" -> "NACA64_A17"). */
void ys__path_stem(const char *path, char *out, size_t n);

/* A number read from a file and the 1-based line it came from (0: absent). */
typedef struct ys__value {
  double v;
  long line;
} ys__value;

/* AirfoilInfo v1.x from lines: the first table (NumAlf rows), alpha in rad,
 * name = stem of `path`. Checks row count, numbers, finite values, strictly
 * increasing alpha, Cd >= 0 and that the table spans [-180, 180] deg.
 * @retval YS_OK, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE, YS_ERR_NOMEM */
int ys__airfoilinfo_parse(const ys__lines *l, const char *path, ys_polar *out, ys_diag *d);

/* ys_polar_load_airfoilinfo() with the reference that named the file. */
int ys__airfoilinfo_read(const char *path, const ys__ref *ref, ys_polar *out, ys_diag *d);

/* Checks that a polar (alpha in rad) spans [-180, 180] deg, as polar.h asks
 * of a loader that was not told to accept less; the diagnostic names `file`,
 * `field` and the line of the first or last row, whichever falls short.
 * @retval YS_OK, YS_ERR_RANGE */
int ys__polar_check_span(const ys_polar *p, const char *file, long line_first, long line_last,
                         const char *field, ys_diag *d);

/* An AeroDyn v15 blade file: BlSpn (m from the blade root), BlChord (m),
 * BlTwist (rad) and BlAFID (0-based here) at n nodes. */
typedef struct ys__blade {
  size_t n;
  double *span;   /* m, >= 0, strictly increasing */
  double *chord;  /* m, > 0 */
  double *twist;  /* rad */
  size_t *afid;   /* 0-based index into the airfoil list */
  double *crv;    /* m, BlCrvAC: out of plane, positive downwind */
  double *swp;    /* m, BlSwpAC: in plane, positive opposite the rotation */
  double *crvang; /* rad, BlCrvAng */
} ys__blade;

/* Reads exactly NumBlNds rows after the two header lines; `n_af` is the
 * number of airfoils BlAFID may name (1..n_af). Trailing columns are
 * ignored. @retval YS_OK, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE,
 * YS_ERR_NOMEM */
int ys__blade_parse(const ys__lines *l, const char *path, size_t n_af, ys__blade *out, ys_diag *d);
void ys__blade_free(ys__blade *b);

/* What the turbine loader takes from an AeroDyn v15 main file. */
typedef struct ys__aerodyn {
  ys__value air_dens;    /* kg/m^3; line 0 when AirDens is "default" */
  long air_dens_default; /* the line of AirDens when it is "default", else 0 */
  size_t n_af;           /* NumAFfiles; 0 when the caller brings its own airfoils */
  ys_polar *af;          /* n_af polars in AFNames order, NULL when not loaded */
  ys__blade blade;       /* ADBlFile(1); empty when not wanted */
  char *blade_path;      /* ADBlFile(1) resolved against the AeroDyn file, or NULL */
} ys__aerodyn;

/* Reads AirDens, then the AFNames polars (skipped when n_af_inline > 0: the
 * caller's own list of that many airfoils replaces them, and BlAFID indexes
 * it instead), then the blade file when want_blade. Paths are relative to
 * the AeroDyn file. @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE, YS_ERR_RANGE,
 * YS_ERR_NONFINITE, YS_ERR_UNSUPPORTED (InCol_* not 1, 2, 3), YS_ERR_NOMEM */
int ys__aerodyn_read(const char *path, const ys__ref *ref, size_t n_af_inline, int want_blade,
                     ys__aerodyn *out, ys_diag *d);
void ys__aerodyn_free(ys__aerodyn *a);

/* What the turbine loader takes from an ElastoDyn file (angles in rad). */
typedef struct ys__elastodyn {
  ys__value num_bl, tip_rad, hub_rad, precone, shft_tilt, tower_ht, twr2shft, overhang, gb_ratio;
  double z_hub; /* m, TowerHt + Twr2Shft + OverHang sin(ShftTilt), as ElastoDyn */
} ys__elastodyn;

/* @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE,
 *         YS_ERR_NOMEM */
int ys__elastodyn_parse(const ys__lines *l, const char *path, ys__elastodyn *out, ys_diag *d);
int ys__elastodyn_read(const char *path, const ys__ref *ref, ys__elastodyn *out, ys_diag *d);

/* What the turbine loader takes from a ROSCO DISCON.IN ("value ! Key - ..."). */
typedef struct ys__discon {
  ys__value mode;     /* VS_ControlMode, line 0 when absent (then taken as 1) */
  ys__value vs_rgn2k; /* VS_Rgn2K, generator (HSS) side, N m/(rad/s)^2, > 0; line 0 when
                         absent (needed only when the mode uses it) */
  ys__value gb_ratio; /* WE_GearboxRatio, -, line 0 when absent */
  ys__value gen_eff;  /* VS_GenEff, %, line 0 when absent */
  ys__value rt_pwr;   /* VS_RtPwr, W electrical, line 0 when absent */
  ys__value ref_spd;  /* VS_RefSpd, rated generator speed, rad/s, line 0 when absent */
  ys__value min_spd;  /* VS_MinOMSpd, minimum generator speed, rad/s, line 0 when absent */
  ys__value tsr_opt;  /* VS_TSRopt, -, line 0 when absent */
  /* the controller beyond region 2, each line 0 when absent */
  ys__value rt_tq;       /* VS_RtTq, rated generator torque, N m (HSS) */
  ys__value const_power; /* VS_ConstPower, 0 or 1 */
  ys__value pc_ref_spd;  /* PC_RefSpd, the pitch loop's generator speed, rad/s */
  ys__value pc_fine_pit; /* PC_FinePit, below-rated pitch, rad */
  ys__value pc_max_pit;  /* PC_MaxPit, rad */
  ys__value ps_mode;     /* PS_Mode: 0 no minimum-pitch schedule */
  /* PS_WindSpeeds and PS_BldPitchMin (PS_BldPitchMin_N values each), when
   * PS_Mode > 0; ps_line: the line of PS_WindSpeeds */
  size_t ps_n;
  long ps_line;
  double ps_wind[128], ps_pitch[128];
} ys__discon;

/* ROSCO's VS_ControlMode: 1 (k omega^2 with PI transitions), 3 and 4 (power-
 * and torque-based TSR tracking built on VS_Rgn2K) use the Region-2 law
 * T = VS_Rgn2K omega^2; 0 (no torque control) and 2 (TSR tracking on the
 * estimated wind) do not. */
int ys__discon_mode_is_k_omega2(double mode);

/* A DISCON or ServoDyn file without a single one of the reader's keys is
 * refused as not being such a file (YS_ERR_PARSE, at line 0 of `path`): most
 * of their keys are optional, and a wrong file would otherwise load as a
 * controller that sets nothing. */
int ys__discon_parse(const ys__lines *l, const char *path, ys__discon *out, ys_diag *d);
int ys__discon_read(const char *path, const ys__ref *ref, ys__discon *out, ys_diag *d);

/* What the turbine loader takes from a ServoDyn file. */
typedef struct ys__servodyn {
  ys__value vscontrl; /* VSContrl switch */
  ys__value vs_rgn2k; /* VS_Rgn2K as written: generator side, N m/rpm^2 */
  ys__value gen_eff;  /* GenEff, %, informational, line 0 when absent */
  ys__value rt_gn_sp; /* VS_RtGnSp, rated generator speed, rpm, line 0 when absent */
  ys__value rt_tq;    /* VS_RtTq, rated generator torque, N m, line 0 when absent */
  ys__value rgn2_sp;  /* VS_Rgn2Sp, generator speed where region 2 starts, rpm */
  /* DLL_InFile as written (the controller's own input, ROSCO's DISCON.IN,
   * relative to the ServoDyn file); "" and line 0 when absent. */
  char dll_in_file[512];
  long dll_in_line;
} ys__servodyn;

int ys__servodyn_parse(const ys__lines *l, const char *path, ys__servodyn *out, ys_diag *d);
int ys__servodyn_read(const char *path, const ys__ref *ref, ys__servodyn *out, ys_diag *d);

/* The ServoDyn Region-2 gain on the generator side in N m/(rad/s)^2
 * (VS_Rgn2K (30/pi)^2). Only meaningful with VSContrl = 1 (simple VS): any
 * other mode leaves the simple-VS block unused, so it is refused.
 * @retval YS_OK, YS_ERR_UNSUPPORTED (VSContrl != 1), YS_ERR_RANGE */
/* What the turbine loader takes from an OpenFAST primary input file (the
 * .fst, OpenFAST 3.x and 4.x): the module switches, the module files as
 * written (relative to the .fst), and the environmental conditions block's
 * AirDens (OpenFAST 3 and later), which AeroDyn's AirDens "default" means. */
typedef struct ys__fst {
  ys__value comp_elast, comp_aero, comp_servo; /* line 0 when absent (then taken as given) */
  ys__value air_dens;                          /* kg/m^3, line 0 when absent */
  struct ys__fst_file {
    char rel[512]; /* as written, "" when absent or "unused" */
    long line;     /* 1-based line of the key, 0 when absent */
  } ed, ad, sd;
} ys__fst;

/* Reads the switches, EDFile, AeroFile, ServoFile and AirDens. A file with
 * none of EDFile, AeroFile and ServoFile is not a .fst (YS_ERR_PARSE).
 * @retval YS_OK, YS_ERR_IO, YS_ERR_PARSE, YS_ERR_RANGE, YS_ERR_NONFINITE */
int ys__fst_parse(const ys__lines *l, const char *path, ys__fst *out, ys_diag *d);
int ys__fst_read(const char *path, const ys__ref *ref, ys__fst *out, ys_diag *d);

int ys__servodyn_gain_hss(const ys__servodyn *s, const char *path, double *k_hss, ys_diag *d);

#endif
