/* fuzz_common.c: the scratch folder, its fixtures and the contract checks
 * shared by the fuzz targets (fuzz_common.h). The fixtures are small made-up
 * files, not copies of the reference deck: a turbine with two airfoils and
 * three blade nodes, read through every file kind a turbine YAML can name. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz_common.h"

static const struct {
  const char *name, *text;
} fixtures[] = {
    {"af.dat", "! AirfoilInfo v1.01 fuzz fixture: a round section\n"
               "          1   NumTabs   ! tables\n"
               "          3   NumAlf    ! rows\n"
               "   -180.0   0.0   0.5\n"
               "      0.0   0.0   0.5\n"
               "    180.0   0.0   0.5\n"},
    {"af2.dat", "! AirfoilInfo v1.01 fuzz fixture: a flat plate\n"
                "@\"coords.txt\"  NumCoords ! skipped\n"
                "          5   NumAlf    ! rows\n"
                "!  alpha  Cl  Cd  Cm\n"
                "   -180   0.0  0.02  0\n"
                "    -10  -0.8  0.015 0\n"
                "     10   1.2  0.02  0\n"
                "     90   0.0  1.8   0\n"
                "    180   0.0  0.02  0\n"},
    {"blade.dat", "------- AERODYN BLADE fuzz fixture\n"
                  "          3   NumBlNds  - nodes\n"
                  "BlSpn BlCrvAC BlSwpAC BlCrvAng BlTwist BlChord BlAFID\n"
                  "(m) (m) (m) (deg) (deg) (m) (-)\n"
                  "0.0  0 0 0 12.0 2.5 1\n"
                  "18.0 0 0 0  5.0 2.0 2\n"
                  "38.0 0 0 0  0.0 1.0 2\n"},
    {"ad.dat", "------- AERODYN v15 fuzz fixture\n"
               "      1.19    AirDens     - kg/m^3\n"
               "          1   InCol_Alfa  - column\n"
               "          2   InCol_Cl    - column\n"
               "          3   InCol_Cd    - column\n"
               "          2   NumAFfiles  - count\n"
               "\"af.dat\"    AFNames     - names\n"
               "\"af2.dat\"\n"
               "\"blade.dat\"    ADBlFile(1) - blade\n"},
    {"ed.dat", "------- ELASTODYN fuzz fixture\n"
               "          3   NumBl       - blades\n"
               "         40   TipRad      - m\n"
               "          2   HubRad      - m\n"
               "         -3   PreCone(1)  - deg\n"
               "         -4   OverHang    - m\n"
               "         -6   ShftTilt    - deg\n"
               "          2   Twr2Shft    - m\n"
               "         70   TowerHt     - m\n"
               "         50   GBRatio     - -\n"},
    {"discon.in", "! ROSCO DISCON.IN fuzz fixture\n"
                  "2.5               ! VS_Rgn2K        - N m/(rad/s)^2\n"
                  "50.0              ! WE_GearboxRatio - -\n"
                  "94.4              ! VS_GenEff       - %\n"},
    {"sd.dat", "------- SERVODYN fuzz fixture\n"
               "          1   VSContrl  - switch\n"
               "       95.0   GenEff    - %\n"
               "       0.05   VS_Rgn2K  - N m/rpm^2\n"},
    {"turbine.yaml", "name: fuzz\n"
                     "blades: 3\n"
                     "tip_radius: 40\n"
                     "hub_radius: 2\n"
                     "hub_height: 60\n"
                     "air_density: 1.2\n"
                     "gain: 5.0e5\n"
                     "airfoils:\n"
                     "  - {name: round, table: [[-180, 0, 0.5], [0, 0, 0.5], [180, 0, 0.5]]}\n"
                     "blade:\n"
                     "  - [2, 2.5, 10, round]\n"
                     "  - [40, 1.0, 0, 1]\n"},
};

static char dir[512];
static char input[768]; /* the last input written, "" before the first */

/* Leaves no scratch folder behind after a normal exit (a crash keeps it,
 * and scripts/fuzz.sh removes its whole TMPDIR). */
static void remove_dir(void)
{
  char path[768];
  for (size_t i = 0; i < sizeof(fixtures) / sizeof(fixtures[0]); i++) {
    snprintf(path, sizeof(path), "%s/%s", dir, fixtures[i].name);
    unlink(path);
  }
  if (input[0])
    unlink(input);
  rmdir(dir);
}

static void write_file(const char *path, const void *data, size_t n)
{
  FILE *f = fopen(path, "wb");
  if (!f || (n && fwrite(data, 1, n, f) != n) || fclose(f) != 0) {
    perror(path);
    abort();
  }
}

const char *yf_dir(void)
{
  if (dir[0])
    return dir;
  const char *tmp = getenv("TMPDIR");
  snprintf(dir, sizeof(dir), "%s/ys-fuzz-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(dir)) {
    perror(dir);
    abort();
  }
  for (size_t i = 0; i < sizeof(fixtures) / sizeof(fixtures[0]); i++) {
    char path[768];
    snprintf(path, sizeof(path), "%s/%s", dir, fixtures[i].name);
    write_file(path, fixtures[i].text, strlen(fixtures[i].text));
  }
  atexit(remove_dir);
  return dir;
}

const char *yf_write_input(const char *name, const uint8_t *data, size_t n)
{
  snprintf(input, sizeof(input), "%s/%s", yf_dir(), name);
  write_file(input, data, n);
  return input;
}

void yf_require(int ok, const char *what)
{
  if (!ok) {
    fprintf(stderr, "yawsweep fuzz: contract broken: %s\n", what);
    abort();
  }
}

void yf_check_diag(int rc, const ys_diag *d)
{
  char buf[1400];
  ys_diag_format(d, buf, sizeof(buf));
  /* YS_FUZZ_VERBOSE=1 says what the parser made of each input, for seeds
   * and for reading a reproducer. */
  static int verbose = -1;
  if (verbose < 0)
    verbose = getenv("YS_FUZZ_VERBOSE") != NULL;
  if (verbose)
    fprintf(stderr, "yawsweep fuzz: %s%s%s\n", ys_strerror(rc), rc ? ": " : "", rc ? buf : "");
  yf_require(memchr(buf, '\0', sizeof(buf)) != NULL, "ys_diag_format did not terminate");
  if (rc != YS_OK && rc != YS_ERR_NOMEM)
    yf_require(d->msg[0] != '\0', "an error without a message");
  yf_require(rc <= 0, "a positive status");
}
