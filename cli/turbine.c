/* turbine.c: `yawsweep turbine FILE`: what a turbine file gave and from
 * where. It loads the turbine as every verb does (ys_turbine_load_traced:
 * "builtin", a .fst or a turbine YAML), completes it for the default model
 * (ys_turbine_resolve: K_0 from the design point where the controller tracks
 * a tip-speed ratio), and prints each value the model uses with the file,
 * line and key it came from; the loader's and the resolver's notes go to
 * stderr. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "yawsweep/angle.h"
#include "yawsweep/model.h"
#include "yawsweep/turbine.h"
#include "ys__cli.h"
#include "ys__opt.h"
#include "ys__point_out.h"

enum { EXIT_INPUT = 1, EXIT_USAGE = 2 };
enum { FMT_TEXT, FMT_JSON };

#define RPM_PER_RAD_S (30.0 / M_PI)

typedef struct turbine_opts {
  int format;
} turbine_opts;

static const int FORMATS[] = {FMT_TEXT, FMT_JSON};

static const ys__opt TURBINE_ROWS[] = {
    {.name = "format",
     .kind = YS__OPT_CHOICE,
     .off = offsetof(turbine_opts, format),
     .choices = "text|json",
     .values = FORMATS,
     .arg = "text|json",
     .help = "output format",
     .dflt = "text"},
};

static const ys__verb_spec TURBINE_SPEC = {
    .verb = "turbine",
    .usage = "usage: yawsweep turbine FILE [--format text|json]\n"
             "\n"
             "What the turbine FILE (a turbine YAML, an OpenFAST deck's .fst, or builtin)\n"
             "gives the model and where each value came from (file:line: key): rotor\n"
             "geometry, air density, gearbox, K_0, the design point (TSR*, C_p* of the\n"
             "default model) and the controller's envelope. The loader's notes go to\n"
             "stderr.\n"
             "\n",
    .after = "\nExit: 0 loaded, 1 the file does not load, 2 usage.\n",
    .opts = YS__OPT_ROWS(TURBINE_ROWS),
    .bad_exit = EXIT_USAGE,
};

/* One printed value: the turbine YAML key its origin is recorded under
 * (NULL: none), a label, the value in display units (NAN: not read) and a
 * fixed origin text when the loader has none. */
typedef struct row {
  const char *key, *label, *unit;
  double v;
  const char *from;
} row;

/* The files read (fst, elastodyn, ...), in the trace's order. */
static const char *const FILE_KEYS[] = {"fst",      "elastodyn", "aerodyn",
                                        "servodyn", "discon",    "windio"};
#define N_FILE_KEYS (sizeof(FILE_KEYS) / sizeof(FILE_KEYS[0]))

/* Where a row's value came from, in words. */
static const char *row_from(const row *r, const ys_turbine_origins *o, int builtin)
{
  const char *f = r->key ? ys_turbine_origin(o, r->key) : NULL;
  if (f)
    return f;
  if (r->from)
    return r->from;
  if (builtin)
    return "built-in turbine (docs/builtin-turbine.md)";
  return isnan(r->v) || r->v == 0.0 ? "not given" : "default";
}

static void print_value(FILE *f, double v, int json)
{
  if (json)
    ys__pt_json_num(f, v);
  else if (isnan(v))
    fprintf(f, "%12s", "not read");
  else
    fprintf(f, "%12.6g", v);
}

int ys_cli_turbine(int argc, char **argv)
{
  turbine_opts o = {.format = FMT_TEXT};
  int first, prc = ys__opts_parse(&TURBINE_SPEC, argc, argv, &o, NULL, &first);
  if (prc != 0)
    return prc < 0 ? 0 : prc;
  if (argc - first != 1) {
    fprintf(stderr, "yawsweep turbine: give one FILE (a turbine YAML, a .fst or builtin)\n");
    return EXIT_USAGE;
  }
  const char *spec = argv[first];
  ys_turbine t = {0};
  ys_turbine_origins from;
  ys_diag d;
  ys_diag_clear(&d);
  char buf[1400];
  int rc = ys_turbine_load_traced(spec, &t, &from, &d);
  if (rc != YS_OK) {
    fprintf(stderr, "yawsweep turbine: %s (%s)\n", ys_diag_format(&d, buf, sizeof(buf)),
            ys_strerror(rc));
    return EXIT_INPUT;
  }
  if (t.notice[0])
    fprintf(stderr, "yawsweep turbine: note: %s\n", t.notice);
  const int builtin = strcmp(t.source, "builtin") == 0 || from.n == 0;
  const int k0_from_tsr = t.k0_from_tsr, tsr_given = t.tsr_opt > 0.0;
  /* the file's design tip-speed ratio, before the design point replaces it */
  const double tsr_file = t.tsr_opt;
  ys_model m;
  ys_model_default(&m);
  ys_diag note;
  ys_diag_clear(&note);
  if ((rc = ys_turbine_resolve(&t, &m, &d, &note)) != YS_OK) {
    fprintf(stderr, "yawsweep turbine: %s (%s)\n", ys_diag_format(&d, buf, sizeof(buf)),
            ys_strerror(rc));
    ys_turbine_free(&t);
    return EXIT_INPUT;
  }
  if (note.msg[0])
    fprintf(stderr, "yawsweep turbine: note: %s\n", note.msg);
  double tsr_star = NAN, cp_star = NAN;
  if (ys_turbine_optimum(&t, &m, &tsr_star, &cp_star) != YS_OK)
    fprintf(stderr, "yawsweep turbine: note: no optimum tip-speed ratio found for the default "
                    "model\n");

  char k0_from[sizeof(t.k0_source) + 96];
  snprintf(k0_from, sizeof(k0_from), k0_from_tsr ? "TSR* and the model's C_p there (%s)" : "%s",
           t.k0_source);
  char opt_from[160];
  snprintf(opt_from, sizeof(opt_from), "the %s model's optimum (momentum theory)",
           ys_model_name(&m));
  /* The blade's curvature at the tip, where the file gave it: modelled
   * with the full geometry (docs/model.md, "Rotor geometry"). */
  char pre_buf[sizeof(from.row[0].from) + 64], sweep_buf[sizeof(pre_buf)];
  const char *pre_from = NULL, *sweep_from = NULL;
  if (ys_turbine_origin(&from, "prebend")) {
    snprintf(pre_buf, sizeof(pre_buf), "%s (at the tip; --geometry full models it)",
             ys_turbine_origin(&from, "prebend"));
    pre_from = pre_buf;
  }
  if (ys_turbine_origin(&from, "sweep")) {
    snprintf(sweep_buf, sizeof(sweep_buf), "%s (at the tip; --geometry full models it)",
             ys_turbine_origin(&from, "sweep"));
    sweep_from = sweep_buf;
  }
  const double pre_tip = t.node_prebend ? t.node_prebend[t.n_nodes - 1] : 0.0;
  const double sweep_tip = t.node_sweep ? t.node_sweep[t.n_nodes - 1] : 0.0;
  const row rows[] = {
      {"blades", "blades B", "-", (double)t.n_blades, NULL},
      {"tip_radius", "tip radius R", "m", t.r_tip, NULL},
      {"hub_radius", "hub radius", "m", t.r_hub, NULL},
      {"hub_height", "hub height", "m", t.z_hub, NULL},
      {"air_density", "air density", "kg/m^3", t.rho, NULL},
      {"tilt_deg", "shaft tilt", "deg", ys_angle_deg(t.tilt), NULL},
      {"precone_deg", "precone", "deg", ys_angle_deg(t.precone), NULL},
      {NULL, "prebend (tip)", "m", pre_tip, pre_from ? pre_from : "not given: a straight blade"},
      {NULL, "sweep (tip)", "m", sweep_tip,
       sweep_from ? sweep_from : "not given: a straight blade"},
      {"gearbox_ratio", "gearbox ratio N", "-", t.gearbox_ratio, NULL},
      {NULL, "K_0 (low-speed shaft)", "N m/(rad/s)^2", t.k0, k0_from},
      {"tsr_opt", "TSR* (design)", "-", tsr_given ? tsr_file : t.tsr_opt,
       tsr_given ? NULL : opt_from},
      {NULL, "TSR* of the model", "-", tsr_star, opt_from},
      {NULL, "C_p* of the model", "-", cp_star, opt_from},
      {"blade", "blade nodes", "-", (double)t.n_nodes, NULL},
      {"airfoils", "airfoils", "-", (double)t.n_polars, NULL},
      {"min_rotor_speed_rpm", "minimum rotor speed", "rpm", t.min_speed * RPM_PER_RAD_S, NULL},
      {"rated_rotor_speed_rpm", "rated rotor speed", "rpm", t.rated_speed * RPM_PER_RAD_S, NULL},
      {"rated_torque", "rated torque (rotor)", "N m", t.rated_torque, NULL},
      {"rated_power", "rated power (rotor)", "W", t.rated_power, NULL},
      {"pitch_rotor_speed_rpm", "pitch loop speed", "rpm", t.pitch_speed * RPM_PER_RAD_S, NULL},
      {"pitch_deg", "fine pitch", "deg", ys_angle_deg(t.pitch), NULL},
      {"max_pitch_deg", "max pitch", "deg", ys_angle_deg(t.max_pitch), NULL},
      {"generator_efficiency", "generator efficiency", "-",
       t.gen_efficiency > 0.0 ? t.gen_efficiency : 1.0,
       t.gen_efficiency > 0.0 ? NULL : "not given: the controller takes 1"},
      {"constant_power", "constant power", "0/1", (double)t.const_power, NULL},
      {"cut_out_wind_speed", "cut-out wind speed", "m/s", t.cut_out, NULL},
      {"peak_shaving", "peak-shaving points", "-", (double)t.ps_n, NULL},
  };
  const size_t n_rows = sizeof(rows) / sizeof(rows[0]);

  if (o.format == FMT_JSON) {
    printf("{\"turbine\": ");
    ys__pt_json_str(stdout, t.name);
    printf(", \"source\": ");
    ys__pt_json_str(stdout, t.source);
    printf(", \"files\": {");
    int nf = 0;
    for (size_t i = 0; i < N_FILE_KEYS; i++) {
      const char *f = ys_turbine_origin(&from, FILE_KEYS[i]);
      if (f == NULL)
        continue;
      printf("%s\"%s\": ", nf++ ? ", " : "", FILE_KEYS[i]);
      ys__pt_json_str(stdout, f);
    }
    printf("}, \"sources\": [");
    for (size_t i = 0; i < t.n_sources; i++) {
      printf("%s{\"path\": ", i ? ", " : "");
      ys__pt_json_str(stdout, t.sources[i].path);
      printf(", \"sha256\": \"%s\"}", t.sources[i].sha256);
    }
    printf("], \"values\": [");
    for (size_t i = 0; i < n_rows; i++) {
      printf("%s\n  {\"key\": ", i ? "," : "");
      ys__pt_json_str(stdout, rows[i].key ? rows[i].key : "");
      printf(", \"label\": ");
      ys__pt_json_str(stdout, rows[i].label);
      printf(", \"value\": ");
      print_value(stdout, rows[i].v, 1);
      printf(", \"unit\": ");
      ys__pt_json_str(stdout, rows[i].unit);
      printf(", \"from\": ");
      ys__pt_json_str(stdout, row_from(&rows[i], &from, builtin));
      printf("}");
    }
    printf("],\n \"notices\": [");
    if (t.notice[0])
      ys__pt_json_str(stdout, t.notice);
    if (note.msg[0]) {
      printf("%s", t.notice[0] ? ", " : "");
      ys__pt_json_str(stdout, note.msg);
    }
    printf("]}\n");
  } else {
    printf("turbine %s (%s)\n", t.name, t.source);
    for (size_t i = 0; i < N_FILE_KEYS; i++) {
      const char *f = ys_turbine_origin(&from, FILE_KEYS[i]);
      if (f != NULL)
        printf("  %-10s %s\n", FILE_KEYS[i], f);
    }
    if (t.n_sources > 0) {
      printf("files read, with their SHA-256 (sha256sum -c checks them):\n");
      for (size_t i = 0; i < t.n_sources; i++)
        printf("  %s  %s\n", t.sources[i].sha256, t.sources[i].path);
    }
    printf("%-22s %12s %-14s %s\n", "quantity", "value", "unit", "from");
    for (size_t i = 0; i < n_rows; i++) {
      printf("%-22s ", rows[i].label);
      print_value(stdout, rows[i].v, 0);
      printf(" %-14s %s\n", rows[i].unit, row_from(&rows[i], &from, builtin));
    }
  }
  ys_turbine_free(&t);
  return 0;
}
