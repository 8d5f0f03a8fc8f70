/* solve.c: operating points of the yawed and aligned turbine. The rotor speed
 * comes from the generator torque balance T_aero(Omega) = K Omega^2 (the
 * paper's Sec. "Wind turbine generator torque control"), solved as the paper
 * did by derivative-free minimisation of the squared residual, here with
 * NLopt's BOBYQA inside a bracket of the stable root, or is prescribed. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nlopt.h>

#include "yawsweep/solve.h"

/* Tip-speed ratios searched for a torque balance. */
#define TSR_MIN 0.2
#define TSR_MAX 40.0
/* Geometric step of the bracket search, and the aligned starting guess. */
#define BRACKET_STEP 1.15
#define TSR_GUESS    7.0
/* A solve counts as converged when |T_aero - K Omega^2| <= RESID_TOL K Omega^2. */
#define RESID_TOL 1e-7
/* The fast path iterates further, to FAST_TOL, so that it agrees with the
 * reference path (xtol_rel 1e-10) to about 1e-9 in P_r. */
#define FAST_TOL      1e-11
#define FAST_MAX_ITER 40
/* Accept the inverse quadratic step when it moves the speed by at most this
 * (relative); FAST_IQI_ERR is the node spacing squared, the factor that turns
 * the step into an error estimate. */
#define FAST_IQI_STEP 1e-5
#define FAST_IQI_ERR  ((FAST_RATIO - 1.0) * (FAST_RATIO - 1.0))
/* Fast path speed grid: Omega_i = Omega_0 FAST_RATIO^i, i in [FAST_IMIN, FAST_IMAX]
 * (tip-speed ratios from about 0.4 to 3.5 times the aligned one). */
#define FAST_RATIO 1.03
#define FAST_IMIN  (-30)
#define FAST_IMAX  42
#define FAST_NODES (FAST_IMAX - FAST_IMIN + 1)

void ys_model_default(ys_model *m)
{
  memset(m, 0, sizeof(*m));
  m->induction = YS_INDUCTION_CONSTANT;
  m->induction_a = 1.0 / 3.0;
  m->bem_tangential = 1;
  m->n_radial = YS_DEFAULT_N_RADIAL;
  m->n_azimuth = YS_DEFAULT_N_AZIMUTH;
  m->speed_mode = YS_SPEED_TORQUE;
  m->speed_value = 1.0;
  m->u_hub = 8.0;
  m->pitch = NAN;
  m->xtol_rel = 1e-10;
  m->maxeval = 200;
  m->solver = YS_SOLVER_FAST;
}

int ys_model_check(const ys_model *m, const char *where, ys_diag *d)
{
  if (m->n_radial < 4 || m->n_radial > YS_MAX_N_RADIAL)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "n_radial", "%zu is outside [4, %d]", m->n_radial,
                       YS_MAX_N_RADIAL);
  if (m->n_azimuth < 4 || m->n_azimuth > YS_MAX_N_AZIMUTH)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "n_azimuth", "%zu is outside [4, %d]",
                       m->n_azimuth, YS_MAX_N_AZIMUTH);
  if (m->induction != YS_INDUCTION_CONSTANT && m->induction != YS_INDUCTION_BEM)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "induction", "unknown induction model %d",
                       (int)m->induction);
  if (m->induction == YS_INDUCTION_CONSTANT) {
    if (!isfinite(m->induction_a))
      return ys_diag_set(d, YS_ERR_NONFINITE, where, 0, "induction", "a is not finite");
    if (!(m->induction_a >= 0.0 && m->induction_a < 1.0))
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "induction", "a = %g is outside [0, 1)",
                         m->induction_a);
  }
  if (!isfinite(m->u_hub))
    return ys_diag_set(d, YS_ERR_NONFINITE, where, 0, "wind_speed", "not finite");
  if (!(m->u_hub > 0.0 && m->u_hub <= 100.0))
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "wind_speed", "%g m/s is outside (0, 100]",
                       m->u_hub);
  if (isinf(m->pitch) || (isfinite(m->pitch) && fabs(m->pitch) > M_PI / 2))
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "pitch", "pitch must be within +-90 deg");
  switch (m->speed_mode) {
  case YS_SPEED_TORQUE:
  case YS_SPEED_COS: break;
  case YS_SPEED_RATIO:
    if (!isfinite(m->speed_value))
      return ys_diag_set(d, YS_ERR_NONFINITE, where, 0, "rotor_speed", "ratio is not finite");
    if (!(m->speed_value > 0.0 && m->speed_value <= 2.0))
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "rotor_speed", "ratio %g is outside (0, 2]",
                         m->speed_value);
    break;
  case YS_SPEED_MEASURED:
    if (!isfinite(m->speed_value))
      return ys_diag_set(d, YS_ERR_NONFINITE, where, 0, "rotor_speed",
                         "measured speed is not finite");
    if (!(m->speed_value > 0.0 && m->speed_value < 100.0))
      return ys_diag_set(d, YS_ERR_RANGE, where, 0, "rotor_speed",
                         "measured speed %g rad/s is outside (0, 100)", m->speed_value);
    break;
  default:
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "rotor_speed", "unknown mode %d",
                       (int)m->speed_mode);
  }
  if (!(m->xtol_rel > 0.0 && m->xtol_rel <= 1e-2))
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "xtol_rel", "%g is outside (0, 0.01]",
                       m->xtol_rel);
  if (m->solver != YS_SOLVER_FAST && m->solver != YS_SOLVER_REFERENCE &&
      m->solver != YS_SOLVER_NELDERMEAD)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "solver", "unknown solver method %d",
                       (int)m->solver);
  if (m->maxeval < 10 || m->maxeval > 1000000)
    return ys_diag_set(d, YS_ERR_RANGE, where, 0, "maxeval", "%d is outside [10, 1e6]", m->maxeval);
  return YS_OK;
}

/* A number after "name:", whole string, finite. */
static int suffix_number(const char *s, double *v, char *why, size_t n)
{
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE) {
    snprintf(why, n, "'%s' after the colon is not a number", s);
    return YS_ERR_PARSE;
  }
  if (!isfinite(*v)) {
    snprintf(why, n, "'%s' is not a finite number", s);
    return YS_ERR_NONFINITE;
  }
  return YS_OK;
}

int ys_model_set_induction(ys_model *m, const char *s, char *why, size_t n)
{
  if (strcmp(s, "none") == 0) {
    m->induction = YS_INDUCTION_CONSTANT;
    m->induction_a = 0.0;
  } else if (strcmp(s, "constant") == 0 || strcmp(s, "constant:1/3") == 0) {
    m->induction = YS_INDUCTION_CONSTANT;
    m->induction_a = 1.0 / 3.0;
  } else if (strncmp(s, "constant:", 9) == 0) {
    m->induction = YS_INDUCTION_CONSTANT;
    return suffix_number(s + 9, &m->induction_a, why, n);
  } else if (strcmp(s, "bem") == 0) {
    m->induction = YS_INDUCTION_BEM;
    m->bem_tangential = 1;
  } else if (strcmp(s, "bem:axial") == 0) {
    m->induction = YS_INDUCTION_BEM;
    m->bem_tangential = 0;
  } else {
    snprintf(why, n, "'%s' is not one of constant:A, constant, none, bem, bem:axial", s);
    return YS_ERR_PARSE;
  }
  return YS_OK;
}

int ys_model_set_rotor_speed(ys_model *m, const char *s, char *why, size_t n)
{
  if (strcmp(s, "torque") == 0) {
    m->speed_mode = YS_SPEED_TORQUE;
  } else if (strcmp(s, "cos") == 0) {
    m->speed_mode = YS_SPEED_COS;
  } else if (strncmp(s, "ratio:", 6) == 0) {
    m->speed_mode = YS_SPEED_RATIO;
    return suffix_number(s + 6, &m->speed_value, why, n);
  } else if (strncmp(s, "measured:", 9) == 0) {
    m->speed_mode = YS_SPEED_MEASURED;
    return suffix_number(s + 9, &m->speed_value, why, n);
  } else {
    snprintf(why, n, "'%s' is not one of torque, cos, ratio:X, measured:RAD_S", s);
    return YS_ERR_PARSE;
  }
  return YS_OK;
}

int ys_model_set_solver(ys_model *m, const char *s, char *why, size_t n)
{
  if (strcmp(s, "fast") == 0)
    m->solver = YS_SOLVER_FAST;
  else if (strcmp(s, "reference") == 0)
    m->solver = YS_SOLVER_REFERENCE;
  else if (strcmp(s, "neldermead") == 0)
    m->solver = YS_SOLVER_NELDERMEAD;
  else {
    snprintf(why, n, "'%s' is not one of fast, reference, neldermead", s);
    return YS_ERR_PARSE;
  }
  return YS_OK;
}

const char *ys_induction_describe(const ys_model *m, char *buf, size_t n)
{
  if (m->induction == YS_INDUCTION_BEM)
    snprintf(buf, n, "bem%s", m->bem_tangential ? "" : ":axial");
  else if (m->induction_a == 0.0)
    snprintf(buf, n, "none");
  else if (m->induction_a == 1.0 / 3.0)
    snprintf(buf, n, "constant:1/3");
  else
    snprintf(buf, n, "constant:%.17g", m->induction_a);
  return buf;
}

const char *ys_speed_describe(const ys_model *m, char *buf, size_t n)
{
  switch (m->speed_mode) {
  case YS_SPEED_TORQUE: snprintf(buf, n, "torque"); break;
  case YS_SPEED_COS: snprintf(buf, n, "cos"); break;
  case YS_SPEED_RATIO: snprintf(buf, n, "ratio:%.17g", m->speed_value); break;
  case YS_SPEED_MEASURED: snprintf(buf, n, "measured:%.17g", m->speed_value); break;
  default: snprintf(buf, n, "unknown"); break;
  }
  return buf;
}

struct ys_case {
  const ys_rotor *rt;
  ys_model m;
  ys_profile p;
  double k0, pitch, radius;
  double *field; /* inflow of the yaw in field_yaw */
  double field_yaw;
  int field_valid;
  double *a, *ap; /* induction per station */
  double bem_tsr; /* tsr the BEM arrays hold, NAN if none */
  ys_state aligned;
  ys_solve_info aligned_info;
  int n_eval;
  /* Fast path: q_i = T(Omega_i) / Omega_i^2 on the fixed speed grid for the
   * yaw in field_yaw; node_ok[i] says whether q_i has been computed. The
   * values depend only on (case, yaw, i), so a point's result never depends
   * on which other points were solved before it. */
  double node_q[FAST_NODES];
  double node_f[FAST_NODES]; /* thrust / Omega_i^2 */
  unsigned char node_ok[FAST_NODES];
};

static int set_yaw(ys_case *c, double yaw)
{
  if (c->field_valid && c->field_yaw == yaw)
    return YS_OK;
  c->field_valid = 0;
  memset(c->node_ok, 0, sizeof(c->node_ok));
  int rc = ys_rotor_field(c->rt, &c->p, yaw, c->field);
  if (rc != YS_OK)
    return rc;
  c->field_yaw = yaw;
  c->field_valid = 1;
  return YS_OK;
}

/* Loads at omega for the current field; BEM induction follows the tip-speed
 * ratio, so it is re-solved whenever omega changes. */
static int loads_at(ys_case *c, double omega, ys_loads *l)
{
  c->n_eval++;
  if (c->m.induction == YS_INDUCTION_BEM) {
    const double tsr = omega * c->radius / c->m.u_hub;
    if (!(tsr == c->bem_tsr)) {
      int rc = ys_rotor_bem(c->rt, tsr, c->pitch, c->a, c->ap);
      if (rc != YS_OK) {
        c->bem_tsr = NAN;
        return rc;
      }
      c->bem_tsr = tsr;
    }
    return ys_rotor_loads(c->rt, c->field, c->m.u_hub, omega, c->pitch, c->a,
                          c->m.bem_tangential ? c->ap : NULL, l);
  }
  return ys_rotor_loads(c->rt, c->field, c->m.u_hub, omega, c->pitch, c->a, NULL, l);
}

static void fill_state(const ys_case *c, double omega, const ys_loads *l, double gain, ys_state *s)
{
  const double q = 0.5 * ys_rotor_density(c->rt) * ys_rotor_area(c->rt);
  const double u = c->m.u_hub;
  s->omega = omega;
  s->tsr = omega * c->radius / u;
  s->torque = l->torque;
  s->thrust = l->thrust;
  s->power = l->power;
  s->cp = l->power / (q * u * u * u);
  s->ct = l->thrust / (q * u * u);
  s->gain = gain;
}

/* The torque balance at the current field with gain K. */
typedef struct tb_ctx {
  ys_case *c;
  double gain, scale; /* scale = K Omega_guess^2 makes the residual O(1) */
  int failed;         /* a loads evaluation failed: status */
  double best_x, best_r;
} tb_ctx;

static int residual(tb_ctx *t, double omega, double *r)
{
  ys_loads l;
  int rc = loads_at(t->c, omega, &l);
  if (rc != YS_OK)
    return rc;
  *r = (l.torque - t->gain * omega * omega) / t->scale;
  return isfinite(*r) ? YS_OK : YS_ERR_NONFINITE;
}

static double tb_objective(unsigned n, const double *x, double *grad, void *data)
{
  (void)n;
  (void)grad;
  tb_ctx *t = data;
  double r;
  int rc = residual(t, x[0], &r);
  if (rc != YS_OK) {
    /* Never hand NLopt a non-finite value: stop it and report why. */
    t->failed = rc;
    return HUGE_VAL;
  }
  if (fabs(r) < fabs(t->best_r)) {
    t->best_r = r;
    t->best_x = x[0];
  }
  return r * r;
}

static const char *nlopt_why(nlopt_result r)
{
  switch (r) {
  case NLOPT_SUCCESS: return "success";
  case NLOPT_STOPVAL_REACHED: return "stopval reached";
  case NLOPT_FTOL_REACHED: return "ftol reached";
  case NLOPT_XTOL_REACHED: return "xtol_rel reached";
  case NLOPT_MAXEVAL_REACHED: return "maxeval reached";
  case NLOPT_MAXTIME_REACHED: return "maxtime reached";
  case NLOPT_FAILURE: return "generic failure";
  case NLOPT_INVALID_ARGS: return "invalid arguments";
  case NLOPT_OUT_OF_MEMORY: return "out of memory";
  case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited";
  case NLOPT_FORCED_STOP: return "forced stop";
  default: return "unknown result";
  }
}

static int torque_balance(ys_case *c, double gain, double guess, double *omega_out,
                          ys_solve_info *info)
{
  const double u_over_r = c->m.u_hub / c->radius;
  const double lo_lim = TSR_MIN * u_over_r, hi_lim = TSR_MAX * u_over_r;
  tb_ctx t = {.c = c, .gain = gain, .scale = gain * guess * guess, .best_r = HUGE_VAL};
  const int eval0 = c->n_eval;
  memset(info, 0, sizeof(*info));
  info->residual = NAN;
  int rc;

  /* Bracket the stable root, where the residual falls through zero with
   * rising speed: step geometrically away from the guess until the sign
   * changes. */
  double xa = guess, ra;
  if ((rc = residual(&t, xa, &ra)) != YS_OK)
    goto fail_eval;
  double xb = xa, rb = ra;
  if (ra > 0.0) {
    while (rb > 0.0) {
      xa = xb;
      ra = rb;
      xb *= BRACKET_STEP;
      if (xb > hi_lim) {
        rc = YS_ERR_NO_ROOT;
        snprintf(info->reason, sizeof(info->reason),
                 "no root: aerodynamic torque exceeds K Omega^2 up to tip-speed ratio %g", TSR_MAX);
        goto out;
      }
      if ((rc = residual(&t, xb, &rb)) != YS_OK)
        goto fail_eval;
    }
  } else {
    while (ra <= 0.0) {
      xb = xa;
      rb = ra;
      xa /= BRACKET_STEP;
      if (xa < lo_lim) {
        rc = YS_ERR_NO_ROOT;
        snprintf(info->reason, sizeof(info->reason),
                 "no root: aerodynamic torque below K Omega^2 down to tip-speed ratio %g", TSR_MIN);
        goto out;
      }
      if ((rc = residual(&t, xa, &ra)) != YS_OK)
        goto fail_eval;
    }
  }

  /* Minimise the squared residual inside [xa, xb], starting from the secant
   * estimate of the root. */
  nlopt_opt opt =
      nlopt_create(c->m.solver == YS_SOLVER_NELDERMEAD ? NLOPT_LN_NELDERMEAD : NLOPT_LN_BOBYQA, 1);
  if (opt == NULL) {
    rc = YS_ERR_NOMEM;
    goto out;
  }
  double x = xa + ra * (xb - xa) / (ra - rb);
  if (!(x > xa && x < xb))
    x = 0.5 * (xa + xb);
  const double step = 0.25 * (xb - xa);
  double fval = 0.0;
  nlopt_set_lower_bounds1(opt, xa);
  nlopt_set_upper_bounds1(opt, xb);
  nlopt_set_min_objective(opt, tb_objective, &t);
  nlopt_set_xtol_rel(opt, c->m.xtol_rel);
  nlopt_set_maxeval(opt, c->m.maxeval);
  nlopt_set_initial_step(opt, &step);
  const nlopt_result nr = nlopt_optimize(opt, &x, &fval);
  info->nlopt_result = (int)nr;
  char errmsg[64] = "";
  if (nlopt_get_errmsg(opt))
    snprintf(errmsg, sizeof(errmsg), ": %s", nlopt_get_errmsg(opt));
  nlopt_destroy(opt);

  if (t.failed) {
    rc = t.failed;
    snprintf(info->reason, sizeof(info->reason), "%s during the solve",
             rc == YS_ERR_NONFINITE ? "non-finite torque" : ys_strerror(rc));
    goto out;
  }
  if (!isfinite(t.best_r)) {
    rc = YS_ERR_SOLVER;
    snprintf(info->reason, sizeof(info->reason), "NLopt %d (%s%s) without a usable point", (int)nr,
             nlopt_why(nr), errmsg);
    goto out;
  }
  /* NLopt's answer and the best point seen are the same point unless NLopt
   * stopped oddly; the best residual is what is reported. */
  info->residual = t.best_r * t.scale / (gain * t.best_x * t.best_x);
  *omega_out = t.best_x;
  if (fabs(info->residual) <= RESID_TOL) {
    rc = YS_OK;
    snprintf(info->reason, sizeof(info->reason), "converged: %s (NLopt %d), residual %.1e",
             nlopt_why(nr), (int)nr, info->residual);
  } else if (nr == NLOPT_MAXEVAL_REACHED) {
    rc = YS_ERR_MAXEVAL;
    snprintf(info->reason, sizeof(info->reason), "evaluation limit %d reached at residual %.1e",
             c->m.maxeval, info->residual);
  } else {
    rc = YS_ERR_SOLVER;
    snprintf(info->reason, sizeof(info->reason), "NLopt %d (%s%s) stopped at residual %.1e",
             (int)nr, nlopt_why(nr), errmsg, info->residual);
  }
  goto out;

fail_eval:
  snprintf(info->reason, sizeof(info->reason), "%s while bracketing",
           rc == YS_ERR_NONFINITE ? "non-finite torque" : ys_strerror(rc));
out:
  info->status = rc;
  info->n_eval = c->n_eval - eval0;
  return rc;
}

/* Fast path. The aerodynamic torque curve of one (profile, yaw) does not
 * depend on the gain, so it is sampled once on a fixed geometric speed grid
 * and shared by every gain: the stable root of q(Omega) = T/Omega^2 = K lies
 * between grid nodes i and i+1 with q_i > K >= q_{i+1}. Inverse cubic
 * interpolation through four nodes gives a first estimate good to ~1e-6, and
 * a secant iteration on exact evaluations, kept inside the bracket (a
 * bisection step whenever the secant would leave it), converges in one or
 * two more evaluations. A root finder from a library would first evaluate
 * both bracket ends again; here they are already known. */
static int node_q(ys_case *c, int i, double *q)
{
  const int k = i - FAST_IMIN;
  if (!c->node_ok[k]) {
    const double om = c->aligned.omega * pow(FAST_RATIO, (double)i);
    ys_loads l;
    int rc = loads_at(c, om, &l);
    if (rc != YS_OK)
      return rc;
    c->node_q[k] = l.torque / (om * om);
    c->node_f[k] = l.thrust / (om * om);
    if (!isfinite(c->node_q[k]) || !isfinite(c->node_f[k]))
      return YS_ERR_NONFINITE;
    c->node_ok[k] = 1;
  }
  *q = c->node_q[k];
  return YS_OK;
}

static double node_omega(const ys_case *c, int i)
{
  return c->aligned.omega * pow(FAST_RATIO, (double)i);
}

static int torque_balance_fast(ys_case *c, double gain, double guess, double *omega_out,
                               ys_loads *loads_out, ys_solve_info *info)
{
  const int eval0 = c->n_eval;
  memset(info, 0, sizeof(*info));
  info->residual = NAN;
  int rc;
  /* Start at the grid node nearest the guess and walk to the bracket. */
  int i = (int)lround(log(guess / c->aligned.omega) / log(FAST_RATIO));
  if (i < FAST_IMIN)
    i = FAST_IMIN;
  if (i > FAST_IMAX - 1)
    i = FAST_IMAX - 1;
  double qa, qb;
  if ((rc = node_q(c, i, &qa)) != YS_OK)
    goto fail_eval;
  if (qa > gain) {
    for (;;) {
      if (i + 1 > FAST_IMAX)
        goto no_root;
      if ((rc = node_q(c, i + 1, &qb)) != YS_OK)
        goto fail_eval;
      if (qb <= gain)
        break;
      i++;
      qa = qb;
    }
  } else {
    qb = qa;
    for (;;) {
      if (i - 1 < FAST_IMIN)
        goto no_root;
      if ((rc = node_q(c, i - 1, &qa)) != YS_OK)
        goto fail_eval;
      i--;
      if (qa > gain)
        break;
      qb = qa;
    }
  }
  /* Bracket [i, i+1]. Inverse cubic interpolation of ln(Omega) against q
   * through nodes i-1 .. i+2 where they exist and q is strictly decreasing;
   * otherwise inverse linear interpolation on the bracket. */
  double x = 0.0;
  int cubic = i - 1 >= FAST_IMIN && i + 2 <= FAST_IMAX;
  double qn[4], xn[4];
  if (cubic) {
    for (int j = 0; j < 4; j++) {
      if ((rc = node_q(c, i - 1 + j, &qn[j])) != YS_OK)
        goto fail_eval;
      xn[j] = log(node_omega(c, i - 1 + j));
    }
    cubic = qn[0] > qn[1] && qn[1] > qn[2] && qn[2] > qn[3];
  }
  if (cubic) {
    for (int j = 0; j < 4; j++) {
      double w = 1.0;
      for (int m = 0; m < 4; m++)
        if (m != j)
          w *= (gain - qn[m]) / (qn[j] - qn[m]);
      x += w * xn[j];
    }
  }
  double lo = node_omega(c, i), hi = node_omega(c, i + 1);
  double r_lo = (qa - gain) * lo * lo, r_hi = (qb - gain) * hi * hi;
  /* A root on a node itself (e.g. gamma = 0 at the nominal gain, where node
   * 0 is the aligned speed) is taken there. */
  for (int e = 0; e < 2; e++) {
    const double oe = e ? hi : lo, re = e ? r_hi : r_lo;
    if (fabs(re / (gain * oe * oe)) <= FAST_TOL) {
      ys_loads le;
      if ((rc = loads_at(c, oe, &le)) != YS_OK)
        goto fail_eval;
      *omega_out = oe;
      *loads_out = le;
      info->residual = (le.torque - gain * oe * oe) / (gain * oe * oe);
      info->status = YS_OK;
      info->n_eval = c->n_eval - eval0;
      snprintf(info->reason, sizeof(info->reason),
               "converged: on a node of the cached torque curve, residual %.1e", info->residual);
      return YS_OK;
    }
  }
  double om = cubic ? exp(x) : lo + r_lo * (hi - lo) / (r_lo - r_hi);
  if (!(om > lo && om < hi))
    om = 0.5 * (lo + hi);

  /* Secant on exact residuals, safeguarded by the bracket. */
  double om_prev = NAN, r_prev = NAN;
  ys_loads l;
  for (int it = 0; it < FAST_MAX_ITER; it++) {
    if ((rc = loads_at(c, om, &l)) != YS_OK)
      goto fail_eval;
    const double r = l.torque - gain * om * om;
    if (!isfinite(r)) {
      rc = YS_ERR_NONFINITE;
      goto fail_eval;
    }
    info->residual = r / (gain * om * om);
    if (it == 0 && fabs(info->residual) > FAST_TOL) {
      /* One inverse quadratic interpolation step through this evaluation and
       * the two bracket nodes, all exact. Its error is about d h^2 (d the
       * step, h the node spacing, both relative), so a step below
       * FAST_IQI_STEP leaves an error near 1e-9: the balance is then taken
       * there without verifying it, T = K Omega^2 and P = K Omega^3 hold by
       * construction, thrust by the same interpolation. */
      const double w[3] = {lo, hi, om}, rr[3] = {r_lo, r_hi, r};
      const double fl[3] = {c->node_f[i - FAST_IMIN] * lo * lo,
                            c->node_f[i + 1 - FAST_IMIN] * hi * hi, l.thrust};
      double star = 0.0, thrust = 0.0;
      for (int a = 0; a < 3; a++) {
        double la = 1.0;
        for (int b = 0; b < 3; b++)
          if (b != a)
            la *= (0.0 - rr[b]) / (rr[a] - rr[b]);
        star += la * w[a];
      }
      for (int a = 0; a < 3; a++) {
        double la = 1.0;
        for (int b = 0; b < 3; b++)
          if (b != a)
            la *= (star - w[b]) / (w[a] - w[b]);
        thrust += la * fl[a];
      }
      const double step = fabs(star - om) / om;
      if (isfinite(star) && isfinite(thrust) && star > w[0] && star < w[1] &&
          step <= FAST_IQI_STEP) {
        *omega_out = star;
        loads_out->torque = gain * star * star;
        loads_out->thrust = thrust;
        loads_out->power = loads_out->torque * star;
        info->residual = step * FAST_IQI_ERR;
        info->status = YS_OK;
        info->n_eval = c->n_eval - eval0;
        snprintf(info->reason, sizeof(info->reason),
                 "converged: inverse quadratic step on the cached torque curve, step %.1e", step);
        return YS_OK;
      }
    }
    if (fabs(info->residual) <= FAST_TOL) {
      *omega_out = om;
      *loads_out = l;
      info->status = YS_OK;
      info->n_eval = c->n_eval - eval0;
      snprintf(info->reason, sizeof(info->reason),
               "converged: secant on the cached torque curve, residual %.1e", info->residual);
      return YS_OK;
    }
    if (r > 0.0) {
      lo = om;
      r_lo = r;
    } else {
      hi = om;
      r_hi = r;
    }
    /* Secant through the last two evaluations; where that leaves the
     * bracket, regula falsi on the bracket ends; bisection as the last
     * resort. */
    double next = isfinite(om_prev) && r != r_prev ? om - r * (om - om_prev) / (r - r_prev) : NAN;
    if (!(next > lo && next < hi))
      next = lo + r_lo * (hi - lo) / (r_lo - r_hi);
    if (!(next > lo && next < hi))
      next = 0.5 * (lo + hi);
    om_prev = om;
    r_prev = r;
    om = next;
  }
  rc = YS_ERR_MAXEVAL;
  snprintf(info->reason, sizeof(info->reason),
           "secant did not reach residual %.0e in %d steps (residual %.1e)", FAST_TOL,
           FAST_MAX_ITER, info->residual);
  goto out;

no_root:
  rc = YS_ERR_NO_ROOT;
  snprintf(info->reason, sizeof(info->reason),
           "no root: no torque balance for rotor speeds %.2f to %.2f times the aligned one",
           pow(FAST_RATIO, FAST_IMIN), pow(FAST_RATIO, FAST_IMAX));
  goto out;
fail_eval:
  snprintf(info->reason, sizeof(info->reason), "%s during the solve",
           rc == YS_ERR_NONFINITE ? "non-finite torque" : ys_strerror(rc));
out:
  info->status = rc;
  info->n_eval = c->n_eval - eval0;
  return rc;
}

int ys_case_create(const ys_rotor *rotor, double k0, const ys_model *m, const ys_profile *p,
                   ys_case **out, ys_solve_info *ref_info)
{
  *out = NULL;
  if (rotor == NULL || m == NULL || p == NULL || !(k0 > 0.0) || !isfinite(k0))
    return YS_ERR_INVAL;
  int rc = ys_model_check(m, NULL, NULL);
  if (rc != YS_OK)
    return rc;
  if (ys_rotor_n_radial(rotor) != m->n_radial || ys_rotor_n_azimuth(rotor) != m->n_azimuth)
    return YS_ERR_MISMATCH;
  ys_case *c = calloc(1, sizeof(*c));
  if (c == NULL)
    return YS_ERR_NOMEM;
  c->rt = rotor;
  c->m = *m;
  c->k0 = k0;
  c->radius = ys_rotor_tip_radius(rotor);
  c->bem_tsr = NAN;
  const size_t nr = ys_rotor_n_radial(rotor);
  c->field = malloc(ys_rotor_field_len(rotor) * sizeof(double));
  c->a = calloc(nr, sizeof(double));
  c->ap = calloc(nr, sizeof(double));
  if (!c->field || !c->a || !c->ap) {
    rc = YS_ERR_NOMEM;
    goto fail;
  }
  if ((rc = ys_profile_copy(&c->p, p)) != YS_OK)
    goto fail;
  if (m->induction == YS_INDUCTION_CONSTANT)
    for (size_t j = 0; j < nr; j++)
      c->a[j] = m->induction_a;

  /* The pitch is the model's override or, by default, the turbine's. */
  c->pitch = isnan(m->pitch) ? ys_rotor_pitch(rotor) : m->pitch;

  /* Aligned reference: gamma = 0 with the nominal gain. */
  ys_solve_info info;
  double omega = 0.0;
  ys_loads l;
  if ((rc = set_yaw(c, 0.0)) != YS_OK) {
    memset(&info, 0, sizeof(info));
    info.status = rc;
    snprintf(info.reason, sizeof(info.reason), "inflow profile gave non-finite values");
    goto fail_info;
  }
  rc = torque_balance(c, k0, TSR_GUESS * m->u_hub / c->radius, &omega, &info);
  if (rc == YS_OK)
    rc = loads_at(c, omega, &l);
  if (rc != YS_OK)
    goto fail_info;
  fill_state(c, omega, &l, k0, &c->aligned);
  c->aligned_info = info;
  if (ref_info)
    *ref_info = info;
  *out = c;
  return YS_OK;

fail_info:
  if (ref_info)
    *ref_info = info;
fail:
  ys_case_destroy(c);
  return rc;
}

void ys_case_destroy(ys_case *c)
{
  if (c == NULL)
    return;
  ys_profile_free(&c->p);
  free(c->field);
  free(c->a);
  free(c->ap);
  free(c);
}

const ys_state *ys_case_aligned(const ys_case *c)
{
  return &c->aligned;
}

int ys_case_eval(ys_case *c, double yaw, double omega, ys_state *state)
{
  int rc = set_yaw(c, yaw);
  if (rc != YS_OK)
    return rc;
  ys_loads l;
  if ((rc = loads_at(c, omega, &l)) != YS_OK)
    return rc;
  fill_state(c, omega, &l, 0.0, state);
  return YS_OK;
}

int ys_case_point(ys_case *c, double yaw, double gain, ys_point *out)
{
  memset(out, 0, sizeof(*out));
  out->yaw = yaw;
  out->aligned = c->aligned;
  out->power_ratio = out->rotor_speed_ratio = out->torque_ratio = out->thrust_ratio = NAN;
  ys_solve_info *info = &out->info;
  int rc;
  if (!isfinite(yaw) || !(fabs(yaw) < M_PI / 2)) {
    rc = isfinite(yaw) ? YS_ERR_RANGE : YS_ERR_NONFINITE;
    snprintf(info->reason, sizeof(info->reason), "yaw must be inside (-90, 90) deg");
    goto out;
  }
  if (c->m.speed_mode == YS_SPEED_TORQUE && (!isfinite(gain) || !(gain > 0.0))) {
    rc = isfinite(gain) ? YS_ERR_RANGE : YS_ERR_NONFINITE;
    snprintf(info->reason, sizeof(info->reason), "torque gain must be positive and finite");
    goto out;
  }
  if ((rc = set_yaw(c, yaw)) != YS_OK) {
    snprintf(info->reason, sizeof(info->reason), "inflow profile gave non-finite values");
    goto out;
  }
  const double omega0 = c->aligned.omega;
  double omega = omega0;
  switch (c->m.speed_mode) {
  case YS_SPEED_TORQUE: {
    /* The starting guess depends only on this point's inputs, so a table
     * cell never depends on which cells were computed before it. */
    const double guess = omega0 * cos(yaw) * sqrt(c->k0 / gain);
    if (c->m.solver == YS_SOLVER_FAST) {
      ys_loads lf;
      if ((rc = torque_balance_fast(c, gain, guess, &omega, &lf, info)) != YS_OK)
        goto out;
      fill_state(c, omega, &lf, gain, &out->yawed);
      goto ratios;
    }
    if ((rc = torque_balance(c, gain, guess, &omega, info)) != YS_OK)
      goto out;
    break;
  }
  case YS_SPEED_COS: omega = omega0 * cos(yaw); break;
  case YS_SPEED_RATIO: omega = omega0 * c->m.speed_value; break;
  case YS_SPEED_MEASURED: omega = c->m.speed_value; break;
  }
  ys_loads l;
  const int eval0 = c->n_eval;
  if ((rc = loads_at(c, omega, &l)) != YS_OK) {
    snprintf(info->reason, sizeof(info->reason), "non-finite loads at the operating speed");
    goto out;
  }
  if (c->m.speed_mode != YS_SPEED_TORQUE) {
    info->n_eval = c->n_eval - eval0;
    snprintf(info->reason, sizeof(info->reason), "prescribed rotor speed");
    gain = l.torque / (omega * omega);
  }
  fill_state(c, omega, &l, gain, &out->yawed);
ratios:
  out->power_ratio = out->yawed.power / c->aligned.power;
  out->rotor_speed_ratio = omega / omega0;
  out->torque_ratio = out->yawed.torque / c->aligned.torque;
  out->thrust_ratio = out->yawed.thrust / c->aligned.thrust;
  rc = YS_OK;
out:
  info->status = rc;
  if (rc != YS_OK) {
    /* A failed point carries no number that could pass for a result. */
    out->yawed.omega = out->yawed.tsr = out->yawed.torque = out->yawed.thrust = NAN;
    out->yawed.power = out->yawed.cp = out->yawed.ct = NAN;
    out->yawed.gain = gain;
  }
  return rc;
}
