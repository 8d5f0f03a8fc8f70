/* ys__kernel.h: the blade-element kernels, compiled once per instruction set
 * (kernel_generic.c, kernel_avx2.c, kernel_avx512.c from kernel_impl.h) and
 * picked at run time (kernel.c). Every path performs the same IEEE
 * operations in the same order on every lane, so a table's bits do not
 * depend on the CPU that computed it (docs/performance.md, "Kernels").
 * Not part of the public API. */
#ifndef YS__KERNEL_H
#define YS__KERNEL_H

#include <pthread.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include "ys__kmom.h"

/* A station's polar: the blend of the two airfoils around it, piecewise
 * linear on the union of their angles (so the blend is exact), row i
 * holding the line through rows i and i + 1 as intercept and slope,
 * C = c0[i] + aoa c1[i] (one multiply-add, no row angle to fetch). A
 * uniform bin grid fine enough that no bin holds more than YS__KP_SCAN row
 * starts finds the row with one multiply and one compare. */
#define YS__KP_SCAN 1
typedef struct ys__kpolar {
  int32_t n;      /* rows */
  int32_t n_bins; /* bins over [alpha[0], alpha[n - 1]] */
  int32_t scan;   /* the most rows starting inside one bin, <= YS__KP_SCAN */
  double a0, a1, inv_h;
  /* While building only (NULL after): */
  double *alpha;     /* n: the rows' angles */
  double *cl0, *cl1; /* n: C_L = cl0 + aoa cl1 on [alpha[i], alpha[i + 1]] */
  double *cd0, *cd1; /* n: C_D likewise */
  int64_t *start;    /* n_bins + 1: the last row starting below each bin */
  /* The lookup's form of the same rows, by bin: split[b] is the angle where
   * the row after start[b] begins inside bin b (+inf if none does), and
   * coef[8 b + 4 h + {0, 1, 2, 3}] the rows' cl0, cl1, cd0, cd1 below
   * (h = 0) and at or above (h = 1) the split, so that a lookup reads the
   * split, then the four coefficients of one cache line. */
  double *split; /* n_bins + 1 */
  double *coef;  /* 8 (n_bins + 1) */
} ys__kpolar;

struct ys__kcache; /* ys__kcache.h */

/* The element constants the momentum residual needs. */
typedef struct ys__kstation {
  const ys__kpolar *pol;
  double psi;          /* twist + pitch, rad */
  double sigma;        /* local solidity B c / (2 pi r) */
  double f_tip, f_hub; /* Prandtl exponents without their 1/|sin phi| (0: off) */
} ys__kstation;

/* What the residual needs besides the station: 0/1 switches, the momentum
 * closure (ys_momentum_kind) and, for a table of a skewed closure, the skew
 * sin^2(gamma_z) of its node (0 otherwise). */
typedef struct ys__kcfg {
  int drag, tangential, tip_loss, hub_loss;
  int momentum;
  double s2;
} ys__kcfg;

/* A station's solution table for the sector BEM: the root phi*(u) of Ning's
 * residual as a function of the inflow angle u = atan2(V_x, V_y) alone (it
 * depends on V_x / V_y only), in the momentum region (0, pi/2) for u in
 * (0, pi/2) and in the reversed-flow region (pi/2, pi) for u in (pi/2, pi),
 * at the nodes u_m = m (pi/2) / n, m = 0 .. 2n, with d phi* / du for cubic
 * Hermite interpolation. A node without a unique root in its region
 * (non-monotone residual family, no sign change) is NaN, and elements near
 * it are solved by bracketing instead. */
typedef struct ys__ktable_lazy ys__ktable_lazy;
typedef struct ys__ktable {
  int32_t n;     /* intervals */
  double inv_du; /* n / (pi/2) */
  double *phi;   /* 2n + 1 */
  double *dphi;  /* 2n + 1: the slope d phi / du times (pi/2) / n */
  double
      *dphis;  /* 2n + 1 or NULL: a family's node tables only, d phi / d s2 times 1 / YS__KSKEW_N */
  double *dsu; /* 2n + 1 or NULL: likewise d^2 phi / (du ds2) times both spacings */
  uint8_t *ok; /* 2n + 1; where 0, phi and dphi are NaN (no root) or 0 (not built) */
  /* The nodes are solved in chunks of YS__KCHUNK on first use
   * (ys__ktable_ensure, which ring_solve calls for the nodes its elements
   * read); a node's values do not depend on when, by which thread or in
   * which order its chunk was built. */
  ys__ktable_lazy *lazy;
  uint64_t id; /* unique among the process's tables, never 0 (ys__kbounds) */
} ys__ktable;
#define YS__KCHUNK 64

/* Makes nodes m_lo .. m_hi (clamped to the table) readable: builds the
 * chunks that hold them, once, thread-safe (the build allocates nothing).
 * @retval YS_OK */
int ys__ktable_ensure(const ys__ktable *t, int64_t m_lo, int64_t m_hi);

/* What a ring's table has built for it: nodes b_lo .. b_hi (whole chunks)
 * and, for a family, the skew intervals j_lo .. j_hi over them, with what
 * the check admits: an element whose cotangent c = V_y/V_x lies in
 * [ck_lo_y/ck_lo_x, ck_hi_y/ck_hi_x] (and whose skew lies in [ck_s2_lo,
 * ck_s2_hi]) reads only those nodes. A case keeps up to 8 per ring (one per
 * table), so that ring_solve checks its elements against them with a few
 * multiplies and builds nothing most of the time. */
typedef struct ys__kbounds {
  uint64_t tab_id; /* the table's ys__ktable.id (or the family's); 0: nothing known */
  int64_t b_lo, b_hi;
  int32_t j_lo, j_hi; /* -1: a table's (no skews) */
  double ck_lo_x, ck_lo_y, ck_hi_x, ck_hi_y, ck_s2_lo, ck_s2_hi;
} ys__kbounds;

/* A station's root tables for a skewed closure: the root depends on V_x/V_y
 * and on the element's skew s2 = sin^2(gamma_z), so the station holds one
 * table (as above) at each of the skew nodes s2_j = j / YS__KSKEW_N, with the
 * root's derivative in s2 and the cross derivative beside its slope in u,
 * their nodes side by side (phi[j * nn + m]) so that a lane reads any of them
 * by index. An element's guess is the bicubic Hermite interpolation in u and
 * s2 between the two skew nodes around its skew: one interval in s2, so that a kink of the polar
 * between them is met as rarely as the interval is narrow. A skew node's table is made when an
 * element first needs it, its nodes in chunks as before; nothing depends on when or by which
 * thread. */
#define YS__KSKEW_N 128
typedef struct ys__kfamily {
  int32_t n;              /* intervals in u per quarter, as ys__ktable.n */
  int32_t nn;             /* 2 n + 1 */
  double inv_du;          /* n / (pi/2) */
  double *phi;            /* (YS__KSKEW_N + 1) nn */
  double *dphi;           /* (YS__KSKEW_N + 1) nn */
  double *dphis;          /* (YS__KSKEW_N + 1) nn */
  double *dsu;            /* (YS__KSKEW_N + 1) nn */
  uint8_t *ok;            /* (YS__KSKEW_N + 1) nn */
  struct ys__ktable *tab; /* YS__KSKEW_N + 1: each skew node's table over these arrays */
  _Atomic uint8_t ready[YS__KSKEW_N + 1];
  pthread_mutex_t lock;
  int lock_ok;
  ys__kstation st;
  ys__kcfg cfg;                   /* s2 unused: each node's table has its own */
  const struct ys__kernel_ops *k; /* the kernel that builds the nodes */
  unsigned char *lazy_mem;        /* the nodes' build states, ys__ktable_bytes() each */
  /* every node table's chunk marks, side by side (skew node j's at
   * j * chunks): what ys__kfamily_ensure reads first, a few cache lines
   * for a ring's skew nodes instead of a page of each node's build state */
  _Atomic uint8_t *marks;
  uint64_t id;              /* unique, never 0 (ys__kbounds) */
  struct ys__kcache *cache; /* the host's store (ys__kcache.h) or NULL */
  size_t cache_table;       /* skew node 0's table there */
} ys__kfamily;

/* An element solve carried over to the second phase of ring_solve. */
typedef struct ys__kring_state {
  size_t e;
  double phi, prev, rprev, lo, hi, drho, rho, sg;
} ys__kring_state;

/* One ring of the sector BEM: station constants, the guesses (the
 * station's table, or given ones), and the element velocities of every
 * azimuth. Outputs per element: the root, the inductions, and a status (0
 * solved here; 1 to solve by bracketing). */
typedef struct ys__kring {
  const ys__kstation *st;
  const ys__ktable *tab;    /* guesses from the table, unless guess or fam is set */
  const ys__kfamily *fam;   /* a skewed closure's: guesses from the family, unless guess is set */
  const ys__kmom *km;       /* nt: the elements' closure constants (skewed closures only) */
  const double *s2;         /* nt: the elements' skews (with fam) */
  const ys__umm_table *umm; /* the unified model's table (YS_MOMENTUM_UNIFIED) */
  ys__kbounds *bounds;      /* NULL, or what the table has built for this ring */
  const double *guess;      /* nt or NULL: the guessed roots */
  const double *guess_drho; /* nt: d phi / d (V_x/V_y) at the guesses */
  double *drho_out;         /* nt or NULL, out: the slope phase one started each element from */
  const ys__kcfg *cfg;
  double tol;      /* accept a root when the next step is below this, rad */
  int secant_only; /* 1: accept only on a secant step (two evaluations), never on the
                      guess's slope alone */
  size_t nt;
  const double *vx, *vy;  /* nt */
  double *phi, *a, *ap;   /* nt, out */
  int32_t *todo;          /* nt, out */
  int32_t *iters;         /* nt, out: residual evaluations */
  ys__kring_state *state; /* nt, scratch */
  /* NULL, or per element the parts c1, c2 of the residual at the four ends
   * of the brake test's brackets (eps, pi/2, -pi/4, -eps: YS__KENDS each),
   * kept where ends_ok is set: they depend on the station's constants and
   * the element's closure constants only, never on V_x/V_y, so the caller
   * keeps them while those stay the same (sector.c) */
  double *ends;
  uint8_t *ends_ok;
} ys__kring;

/* The doubles of one element in ys__kring.ends: c1 at the four angles, then
 * c2 at them; the angles are eps, pi/2, -pi/4 and -eps (eps = YS__KPHI_EPS,
 * how close the kernels' brackets come to 0). */
#define YS__KENDS    8
#define YS__KPHI_EPS 1e-6

/* The element tolerance of the sector BEM: 1e-11 rad in the inflow angle
 * moves a rotor's torque by about 1e-10 of itself. */
#define YS__KTOL 1e-11
/* With a skewed closure, an element in the windmill region whose Newton or
 * secant step s is small against tan phi, |s| / (sin phi cos phi) below
 * this, takes the step without a residual at its end (kernel_block.h): the
 * root is then off by the step times the relative error of the slope used
 * (the table's on a first step, the secant's after), 1 - a by that over
 * sin phi cos phi (docs/model.md, section 5). */
#define YS__KTAKE    3e-9
#define YS__KTAKE_AP 20.0

/* The loads of one sector-BEM ring once the inductions are known: with
 * Pitt-Peters (skew != 0 and pitt_peters) a is redistributed first and
 * written back; then per azimuth k the load coefficients t, x of
 * ys__kloads_el() with U_ax = vx (1 - a), U_t = vy (1 + a'). */
typedef struct ys__kloads {
  const ys__kstation *st;
  size_t nt;
  int pitt_peters;
  double skew, r_over_R;
  const double *sin_th;       /* nt */
  const double *vx, *vy, *ap; /* nt */
  double *a;                  /* nt, in and out */
  double *t, *x;              /* nt, out */
} ys__kloads;

/* The loads of one ring of a model whose induction is given per station
 * (the paper's constant a, the axisymmetric BEM held in yaw): U_ax = u ax_k,
 * U_t = vrot - u tg_k. */
typedef struct ys__kfrozen {
  const ys__kstation *st;
  size_t nt;
  double u, vrot;
  const double *ax, *tg; /* nt */
  double *t, *x;         /* nt, out */
} ys__kfrozen;

/* The residual's parts c1(phi), c2(phi) of one station at n angles (the
 * tables' scan). */
typedef struct ys__kparts {
  const ys__kstation *st;
  const ys__kcfg *cfg;
  const ys__kmom *km;       /* the closure constants of cfg->s2 (skewed closures) */
  const ys__umm_table *umm; /* YS_MOMENTUM_UNIFIED */
  size_t n;
  const double *phi; /* n */
  double *c1, *c2;   /* n, out */
} ys__kparts;

typedef struct ys__kernel_ops {
  const char *name;
  void (*ring_solve)(const ys__kring *r);
  void (*ring_loads)(const ys__kloads *l);
  void (*ring_frozen)(const ys__kfrozen *f);
  void (*parts)(const ys__kparts *p);
} ys__kernel_ops;

/* The kernels (kernel_*.c); avx2/avx512 only where the compiler has them
 * (YS_HAVE_AVX2, YS_HAVE_AVX512). */
extern const ys__kernel_ops ys__kernel_generic;
extern const ys__kernel_ops ys__kernel_avx2;
extern const ys__kernel_ops ys__kernel_avx512;

/* The kernel of that name built into the library, or NULL. */
const ys__kernel_ops *ys__kernel_by_name(const char *name);

/* The kernel this process uses: $YAWSWEEP_KERNEL (generic, avx2, avx512)
 * when set and supported by the CPU, else the widest the CPU has. */
const ys__kernel_ops *ys__kernel(void);

/* Polars and tables (kernel.c). */
int ys__kpolar_blend(ys__kpolar *out, const double *alpha_a, const double *cl_a, const double *cd_a,
                     size_t n_a, const double *alpha_b, const double *cl_b, const double *cd_b,
                     size_t n_b, double w);
void ys__kpolar_free(ys__kpolar *p);

/* Nodes of a root table per quarter of u: 4096 leave the guess within the
 * tolerance for 93 % of elements (1.07 residual evaluations each; 2048: 77 %,
 * 1.23), for 7.8 MB of address space per rotor of the built-in turbine (of
 * which the pages of built nodes are mapped) and about 80 ms to build all. */
#define YS__KTABLE_N 4096
/* Bytes of one table's storage (its nodes and the state of their lazy
 * build), a multiple of 64. */
size_t ys__ktable_bytes(void);
/* Builds t in mem: ys__ktable_bytes() zeroed bytes aligned for any object
 * (a piece of a rotor's block from ys__kpages_alloc), which
 * the table uses until ys__ktable_free and does not free. The kernel k
 * solves its nodes, now and when a reader asks for more (every kernel
 * gives the same bits; handed in, so that the tables need no dispatch).
 * With a cache (ys__kcache.h, else NULL), the chunks are read from and
 * written to table `cache_table` of the slot's file. */
int ys__ktable_build(ys__ktable *t, const struct ys__kernel_ops *k, const ys__kstation *st,
                     const ys__kcfg *cfg, void *mem, struct ys__kcache *cache, size_t cache_table);
void ys__ktable_free(ys__ktable *t);

/* Whether node m is built (its chunk is; ys__ktable_ensure): for the debug
 * check that kernels read only built nodes. */
int ys__ktable_built(const ys__ktable *t, int64_t m);

/* A station's family for a skewed closure (cfg->momentum != normal), its
 * storage from ys__kpages_alloc; nothing is built yet. Skew node s's
 * table is table cache_table + s of the cache (NULL: none).
 * @retval YS_OK, YS_ERR_NOMEM */
int ys__kfamily_init(ys__kfamily *f, const struct ys__kernel_ops *k, const ys__kstation *st,
                     const ys__kcfg *cfg, struct ys__kcache *cache, size_t cache_table);
void ys__kfamily_free(ys__kfamily *f);
/* Makes skew nodes j_lo .. j_hi (clamped) exist and their nodes m_lo .. m_hi
 * readable (thread-safe). @retval YS_OK, or the failure of a node's table */
int ys__kfamily_ensure(const ys__kfamily *f, int32_t j_lo, int32_t j_hi, int64_t m_lo,
                       int64_t m_hi);
/* Whether node m of skew node j is built (the debug check). */
int ys__kfamily_built(const ys__kfamily *f, int32_t j, int64_t m);

/* n zeroed bytes, aligned for any object, for a rotor's tables: on Linux anonymous
 * pages, mapped only where first written (a rotor's tables are megabytes of
 * which a job writes a fifth, and a virtual machine can take 10 us for each
 * 4 KiB page it maps), else calloc. NULL: out of memory, or n = 0.
 * ys__kpages_free(p, n) with the same n. */
void *ys__kpages_alloc(size_t n);
void ys__kpages_free(void *p, size_t n);
/* Maps the pages of [p, p + n) of such a block at once (no effect where the
 * system cannot). */
void ys__kpages_populate(void *p, size_t n);

#endif
