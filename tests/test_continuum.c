/* Tests of the continuum models (vertex/continuum.h), issue 6.
 *
 * Acceptance points of the issue are marked "ACCEPTANCE n". The test runs
 * with GSL's default error handler installed (which aborts): reaching the
 * end proves that no bad input below made GSL's handler fire. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "testutil.h"
#include "vertex/continuum.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Integration tolerance used for "numerical integration to steady state":
 * local error 1e-13 per step over ~1e3-1e4 steps keeps the global error
 * ~1e-10, far below the 1e-8 agreement required by the issue. */
#define INT_TOL 1e-13
/* Decay factor: integrating for T = DECAY_TIMES / |Re lambda_max| leaves a
 * transient e^{-DECAY_TIMES} ~ 4e-18 of the initial distance (O(1)). */
#define DECAY_TIMES 40.0
/* Issue 6, acceptance 1: closed forms vs integration. */
#define ACC1_TOL 1e-8
/* Refined roots satisfy dq/dt = 0 to round-off; two independent closed
 * forms of the same root agree to ~1e-14 relative (1e-12 leaves room for
 * the conditioning of the cubic). */
#define ROOT_TOL 1e-12
/* Expected order of the first-order small-rate expansions: errors O(v0^2).
 * Halving v0 multiplies the error by 4 (1 + O(v0 / |k1|)); at the rates used
 * (v0 / |k1| <= 0.02) the estimated order is 2 within ~0.1. */
#define EXP_ORDER_MIN 1.85

static vx_nematic nem(double xx, double xy)
{
  vx_nematic q;
  q.xx = xx;
  q.xy = xy;
  return q;
}

static vx_continuum_model model_of(vx_continuum_kind kind)
{
  vx_continuum_model m;
  vx_continuum_model_init(&m, kind);
  return m;
}

static vx_continuum_model nonlinear(double k1, double k3)
{
  vx_continuum_model m = model_of(VX_MODEL_NONLINEAR);
  m.k1 = k1;
  m.k3 = k3;
  return m;
}

/* Integrate at constant rate from q0 for time T; returns q(T). */
static vx_status integrate_const(vx_nematic *q, const vx_continuum_model *m, vx_box_mode mode,
                                 double v0, vx_nematic q0, double T)
{
  vx_continuum_schedule s;
  vx_continuum_integrate_options o;
  vx_status st = vx_continuum_schedule_init(&s, mode, v0, -HUGE_VAL, HUGE_VAL);
  if (st != VX_OK) return st;
  vx_continuum_integrate_options_init(&o);
  o.abs_tolerance = INT_TOL;
  o.rel_tolerance = INT_TOL;
  return vx_continuum_integrate(q, m, &s, q0, 0.0, &T, 1, &o);
}

/* |q_a - q_b| */
static double dist(vx_nematic a, vx_nematic b) { return hypot(a.xx - b.xx, a.xy - b.xy); }

static double order_of(double e_big, double e_small) { return log(e_big / e_small) / log(2.0); }

/* ---- API basics ----------------------------------------------------- */

static void test_api(void)
{
  vx_continuum_model m, before;
  vx_nematic q = nem(0.1, -0.2), out = nem(7.0, 7.0);
  vx_continuum_reduced red;
  vx_continuum_roots ss;
  vx_status st;

  VXT_STATUS(vx_continuum_model_init(NULL, VX_MODEL_LINEAR), VX_ERR_INVALID_ARG, "init NULL");
  memset(&m, 0x5a, sizeof m);
  before = m;
  VXT_STATUS(vx_continuum_model_init(&m, (vx_continuum_kind)9), VX_ERR_INVALID_ARG, "init bad kind");
  VXT_CHECK(memcmp(&m, &before, sizeof m) == 0, "a rejected init leaves the model unchanged");

  /* defaults: the paper's values (Figs. 4, 6, Table III) */
  m = model_of(VX_MODEL_LINEAR);
  VXT_CHECK(m.struct_size == sizeof m && m.mu_s == 0.47 && m.k1 == 0.40, "LINEAR defaults Fig. 4");
  m = model_of(VX_MODEL_NONLINEAR);
  VXT_CHECK(m.mu_s == 0.47 && m.k1 == 0.32 && m.k3 == 4.72, "NONLINEAR defaults Fig. 6");
  m = model_of(VX_MODEL_ANISOTROPIC_NONLINEAR);
  VXT_STATUS(vx_continuum_reduce(&red, &m), VX_OK, "reduce defaults");
  /* Eq. D29 of the defaults is exactly Table III (sums of decimals: 1e-15) */
  VXT_NEAR(red.beta1, -0.20, 1e-15, "default beta1 = Table III");
  VXT_NEAR(red.beta2, 2.82, 1e-15, "default beta2 = Table III");
  VXT_NEAR(red.beta3, 0.26, 1e-15, "default beta3 = Table III");
  VXT_NEAR(red.beta4, 1.60, 1e-15, "default beta4 = Table III");
  VXT_NEAR(red.lambda0, -0.08, 0.0, "default lambda0 = Table III");
  vx_continuum_reduced_init(&red);
  VXT_CHECK(red.beta1 == -0.20 && red.beta2 == 2.82 && red.beta3 == 0.26 && red.beta4 == 1.60 &&
                red.lambda0 == -0.08,
            "vx_continuum_reduced_init = Table III");
  VXT_CHECK(strcmp(vx_continuum_param_name(VX_PARAM_BETA2), "beta2") == 0 &&
                strcmp(vx_continuum_param_name((vx_continuum_param)99), "unknown") == 0,
            "parameter names");

  /* bad input: clear status, output untouched */
  m = model_of(VX_MODEL_NONLINEAR);
  m.struct_size = 8;
  st = vx_continuum_steady_state(&out, &m, VX_BOX_PURE_SHEAR, 0.1);
  VXT_STATUS(st, VX_ERR_INVALID_ARG, "struct_size too small");
  VXT_CHECK(strstr(vx_last_error(), "vx_continuum_model_init") != NULL, "message says what to do: %s",
            vx_last_error());
  m = model_of(VX_MODEL_NONLINEAR);
  m.k3 = NAN;
  VXT_STATUS(vx_continuum_steady_state(&out, &m, VX_BOX_PURE_SHEAR, 0.1), VX_ERR_INVALID_ARG, "NaN k3");
  VXT_CHECK(strstr(vx_last_error(), "k3") != NULL, "message names k3: %s", vx_last_error());
  m = model_of(VX_MODEL_NONLINEAR);
  VXT_STATUS(vx_continuum_steady_state(&out, &m, VX_BOX_FIXED, 0.1), VX_ERR_INVALID_ARG, "FIXED mode");
  VXT_STATUS(vx_continuum_steady_state(&out, &m, VX_BOX_PURE_SHEAR, INFINITY), VX_ERR_INVALID_ARG,
             "infinite rate");
  VXT_STATUS(vx_continuum_steady_state(NULL, &m, VX_BOX_PURE_SHEAR, 0.1), VX_ERR_INVALID_ARG, "NULL q");
  VXT_STATUS(vx_continuum_steady_states(NULL, &m, VX_BOX_PURE_SHEAR, 0.1), VX_ERR_INVALID_ARG,
             "NULL states");
  VXT_STATUS(vx_continuum_rate(&out, &m, VX_BOX_FIXED, 0.5, q), VX_ERR_INVALID_ARG, "FIXED with rate");
  VXT_STATUS(vx_continuum_rearrangement(&out, &m, nem(NAN, 0.0)), VX_ERR_INVALID_ARG, "NaN q");
  VXT_STATUS(vx_continuum_stress_magnitude(&out.xx, &m, -1.0, 0.0), VX_ERR_INVALID_ARG, "negative |q|");
  VXT_CHECK(out.xx == 7.0 && out.xy == 7.0, "rejected calls left the output unchanged");
  VXT_STATUS(vx_continuum_reduce(&red, &m), VX_ERR_INVALID_ARG, "reduce of an isotropic model");
  VXT_STATUS(vx_continuum_yield_stress(&out, &(vx_continuum_model){0}, VX_BOX_PURE_SHEAR),
             VX_ERR_INVALID_ARG, "zeroed model struct");
  m = model_of(VX_MODEL_ANISOTROPIC_LINEAR);
  VXT_STATUS(vx_continuum_yield_stress(&out, &m, VX_BOX_PURE_SHEAR), VX_ERR_INVALID_ARG,
             "yield stress of an anisotropic model");
  {
    vx_continuum_model mn = model_of(VX_MODEL_NONLINEAR);
    VXT_STATUS(vx_continuum_linear_solution(&out, &mn, VX_BOX_PURE_SHEAR, 0.1, q, 1.0),
               VX_ERR_INVALID_ARG, "linear solution of the nonlinear model");
  }
  VXT_STATUS(vx_continuum_linear_solution(&out, &m, VX_BOX_PURE_SHEAR, 0.1, q, -1.0),
             VX_ERR_INVALID_ARG, "negative time");
  red.struct_size = 0;
  VXT_STATUS(vx_continuum_reduced_steady_state(&out.xx, &out.xy, &red, 0.0, 0.1), VX_ERR_INVALID_ARG,
             "reduced struct_size 0");
  memset(&ss, 0, sizeof ss);
  m = model_of(VX_MODEL_LINEAR);
  VXT_STATUS(vx_continuum_steady_states(&ss, &m, (vx_box_mode)7, 0.1), VX_ERR_INVALID_ARG, "bad mode");
  VXT_CHECK(ss.struct_size == 0, "rejected steady_states left the output unchanged");
}

/* ---- formulas ------------------------------------------------------- */

/* Eq. 13 in the p frame (docs/continuum.md): r' = (lambda0 + beta1 a +
 * beta2 a^2/2 + beta5 b^2, b (beta3 + beta4 a)). */
static vx_nematic eq13_pframe(const vx_continuum_model *m, vx_nematic q)
{
  double pc = cos(2 * m->psi), ps = sin(2 * m->psi);
  double a = q.xx * pc + q.xy * ps, b = -q.xx * ps + q.xy * pc;
  double b1 = m->k1 + m->gamma0 + m->lambda1;
  double b2 = 2 * (m->k2 + m->gamma1 + m->delta0 + m->lambda2 + m->lambda3 + m->lambda5);
  double b3 = m->k1 - m->gamma0, b4 = m->k2 - m->gamma1 - 2 * m->delta0;
  double b5 = m->lambda2 - m->lambda3 - m->delta0;
  double ra = m->lambda0 + b1 * a + 0.5 * b2 * a * a + b5 * b * b, rb = b * (b3 + b4 * a);
  return nem(ra * pc - rb * ps, ra * ps + rb * pc);
}

static vx_continuum_model random_aniso(vxt_rng *rng)
{
  vx_continuum_model m = model_of(VX_MODEL_ANISOTROPIC_NONLINEAR);
  double *f[] = {&m.k1, &m.k2, &m.gamma0, &m.gamma1, &m.delta0, &m.lambda0, &m.lambda1,
                 &m.lambda2, &m.lambda3, &m.lambda5, &m.xi0, &m.xi1, &m.chi0, &m.mu_s};
  size_t i;
  for (i = 0; i < sizeof f / sizeof f[0]; i++) *f[i] = 2 * vxt_uniform(rng) - 1;
  m.psi = M_PI * vxt_uniform(rng);
  return m;
}

static void test_formulas(void)
{
  vxt_rng rng = {12345};
  int i;
  double worst13 = 0, worst_mag = 0, worst_jac = 0;
  vx_continuum_kind kinds[4] = {VX_MODEL_LINEAR, VX_MODEL_NONLINEAR, VX_MODEL_ANISOTROPIC_LINEAR,
                                VX_MODEL_ANISOTROPIC_NONLINEAR};
  vx_nematic r, s;
  vx_continuum_model m;

  /* isotropic and linear laws, literally */
  m = nonlinear(0.3, 2.0);
  vx_continuum_rearrangement(&r, &m, nem(0.1, 0.2));
  /* r = (k1 + k3 Tr[q.q]) q, Tr[q.q] = 2 |q|^2 = 0.1 (Eq. D10a) */
  VXT_NEAR(r.xx, (0.3 + 2.0 * 0.1) * 0.1, 1e-16, "Eq. D10a r_xx");
  VXT_NEAR(r.xy, (0.3 + 2.0 * 0.1) * 0.2, 1e-16, "Eq. D10a r_xy");
  m = model_of(VX_MODEL_ANISOTROPIC_LINEAR);
  m.psi = 0.4;
  vx_continuum_rearrangement(&r, &m, nem(0.1, 0.2));
  vx_continuum_stress(&s, &m, nem(0.1, 0.2));
  VXT_NEAR(r.xy, m.k1 * 0.2 + m.lambda0 * sin(0.8), 1e-16, "Eq. D23a r_xy");
  VXT_NEAR(s.xx, m.mu_s * 0.1 + m.zeta * cos(0.8), 1e-16, "Eq. D23b sigma_xx");

  for (i = 0; i < 200; i++) {
    vx_nematic q = nem(vxt_uniform(&rng) - 0.5, vxt_uniform(&rng) - 0.5), ref;
    double qn = hypot(q.xx, q.xy), mag;
    int k;
    m = random_aniso(&rng);
    /* Eq. 13 as a tensor expression equals its p-frame form: the identity
     * behind Eq. D29 (exact algebra; round-off ~1e-16 of O(1) terms) */
    vx_continuum_rearrangement(&r, &m, q);
    ref = eq13_pframe(&m, q);
    worst13 = fmax(worst13, dist(r, ref));
    /* Eq. D35 is the norm of the stress law Eq. D34 (with xi1/2) */
    vx_continuum_stress(&s, &m, q);
    vx_continuum_stress_magnitude(&mag, &m, qn, 0.5 * atan2(q.xy, q.xx) - m.psi);
    worst_mag = fmax(worst_mag, fabs(mag - hypot(s.xx, s.xy)));
    /* stability matrix = central differences of dq/dt, every kind and mode:
     * h = 1e-5 gives truncation h^2 |F'''| ~ 1e-10 and round-off eps/h ~ 1e-11 */
    for (k = 0; k < 4; k++) {
      vx_box_mode mode = (i & 1) ? VX_BOX_SIMPLE_SHEAR : VX_BOX_PURE_SHEAR;
      vx_continuum_model mk = m;
      vx_tensor S;
      double er[2], ei[2], h = 1e-5, v0 = vxt_uniform(&rng) - 0.5;
      vx_nematic fp, fm;
      mk.kind = kinds[k];
      mk.k3 = 3 * vxt_uniform(&rng);
      vx_continuum_stability(&S, er, ei, &mk, mode, v0, q);
      vx_continuum_rate(&fp, &mk, mode, v0, nem(q.xx + h, q.xy));
      vx_continuum_rate(&fm, &mk, mode, v0, nem(q.xx - h, q.xy));
      worst_jac = fmax(worst_jac, fabs(S.xx - (fp.xx - fm.xx) / (2 * h)));
      worst_jac = fmax(worst_jac, fabs(S.yx - (fp.xy - fm.xy) / (2 * h)));
      vx_continuum_rate(&fp, &mk, mode, v0, nem(q.xx, q.xy + h));
      vx_continuum_rate(&fm, &mk, mode, v0, nem(q.xx, q.xy - h));
      worst_jac = fmax(worst_jac, fabs(S.xy - (fp.xx - fm.xx) / (2 * h)));
      worst_jac = fmax(worst_jac, fabs(S.yy - (fp.xy - fm.xy) / (2 * h)));
      /* eigenvalues: trace and determinant reproduced */
      worst_jac = fmax(worst_jac, fabs(er[0] + er[1] - (S.xx + S.yy)));
      worst_jac = fmax(worst_jac,
                       fabs(er[0] * er[1] - ei[0] * ei[1] - (S.xx * S.yy - S.xy * S.yx)));
    }
  }
  VXT_NEAR(worst13, 0.0, 1e-14, "Eq. 13 tensor form = p-frame form (max over 200 random models)");
  VXT_NEAR(worst_mag, 0.0, 1e-14, "Eq. D35 = |Eq. D34| (max over 200 random models)");
  VXT_NEAR(worst_jac, 0.0, 1e-8, "stability matrix = finite differences of dq/dt, all kinds and modes");
}

/* ---- ACCEPTANCE 1: closed forms vs numerical integration ------------ */

typedef struct case1 {
  const char *name;
  vx_continuum_model m;
  vx_box_mode mode;
  double v0;
} case1;

static void check_closed_vs_integration(const case1 *c)
{
  vx_continuum_roots ss;
  vx_nematic qss, qint;
  double T, lam;
  vx_status st = vx_continuum_steady_states(&ss, &c->m, c->mode, c->v0);
  VXT_STATUS(st, VX_OK, c->name);
  if (st != VX_OK || ss.n_stable == 0) {
    VXT_CHECK(0, "%s: has a stable root", c->name);
    return;
  }
  qss = ss.root[ss.selected].q;
  lam = ss.root[ss.selected].eig_re[0];
  T = DECAY_TIMES / fabs(lam);
  st = integrate_const(&qint, &c->m, c->mode, c->v0, nem(0.0, 0.0), T);
  VXT_STATUS(st, VX_OK, c->name);
  printf("     %s: q_ss = (%.12f, %.12f), lambda_max = %.4g, T = %.4g\n", c->name, qss.xx, qss.xy,
         lam, T);
  VXT_NEAR(dist(qint, qss), 0.0, ACC1_TOL, c->name);
}

/* paper Eq. D12: the real root of the pure-shear cubic for k1 > 0 */
static double paper_d12(double k1, double k3, double v0)
{
  double A = 9 * sqrt(k3) * v0 + sqrt(81 * k3 * v0 * v0 + 6 * k1 * k1 * k1);
  return (pow(A, 2.0 / 3.0) - cbrt(6.0) * k1) / (pow(6.0, 2.0 / 3.0) * sqrt(k3) * cbrt(A));
}

/* paper Eq. D19 (with its D0..D3), in complex arithmetic with principal
 * roots, as printed */
static void paper_d19(double k1, double k3, double v0, double *qxx, double *qxy)
{
  double complex D1 =
      27.0 * (v0 * v0 * pow(k3, 6) *
              (4 * pow(4 * v0 * v0 + k1 * k1, 2) + 2 * k1 * k3 * (36 * v0 * v0 + k1 * k1) +
               27 * v0 * v0 * k3 * k3));
  double complex sD1 = csqrt(D1);
  double complex D2 = pow(k3, 3) * (pow(k1, 3) + 9 * v0 * v0 * (4 * k1 + 3 * k3));
  double complex D0 = sD1 + D2;
  double complex c = cpow(D0, 1.0 / 3.0);
  double complex D3 = c - k1 * k3;
  *qxx = creal((-12 * k3 * k3 * v0 * v0 + D3 * D3) / (3 * k3 * k3 * c));
  *qxy = creal((48 * pow(v0, 4) * pow(k3, 4) + sD1 * D3 / 3.0 +
                v0 * v0 * k3 * k3 *
                    ((16 * k1 * k3 + 9 * k3 * k3) * c - 20 * k1 * k1 * k3 * k3 - 9 * k1 * pow(k3, 3) -
                     8 * c * c)) /
               (6 * v0 * pow(k3, 3) * c * c));
}

/* The cases of acceptance 1: a model of the kind with its defaults, or
 * the nonlinear model with k1, k3 (k1 not NAN); psi, and beta5 = lambda2 =
 * -lambda5, where not NAN. */
typedef struct {
  const char *name;
  vx_continuum_kind kind;
  double k1, k3, psi, beta5;
  vx_box_mode mode;
  double v0;
} closed_case;

static const closed_case closed_cases[] = {
    {"linear, pure shear (Eq. D7)", VX_MODEL_LINEAR, NAN, NAN, NAN, NAN, VX_BOX_PURE_SHEAR, 0.05},
    {"linear, simple shear (Eq. D9)", VX_MODEL_LINEAR, NAN, NAN, NAN, NAN, VX_BOX_SIMPLE_SHEAR, 0.2},
    {"nonlinear k1 > 0, pure shear (Eq. D11/D12)", VX_MODEL_NONLINEAR, NAN, NAN, NAN, NAN,
     VX_BOX_PURE_SHEAR, 0.2},
    {"nonlinear k1 < 0, pure shear (Eq. D11, stable root D13b)", VX_MODEL_NONLINEAR, -0.06, 0.72,
     NAN, NAN, VX_BOX_PURE_SHEAR, 0.005},
    {"nonlinear k1 > 0, simple shear (Table II 0.50, Eq. D19)", VX_MODEL_NONLINEAR, 0.61, 14.06,
     NAN, NAN, VX_BOX_SIMPLE_SHEAR, 0.05},
    {"nonlinear k1 < 0, simple shear (Table II 0.20, Eq. D19)", VX_MODEL_NONLINEAR, -0.06, 0.72,
     NAN, NAN, VX_BOX_SIMPLE_SHEAR, 0.05},
    {"anisotropic linear, pure shear (Eq. D25)", VX_MODEL_ANISOTROPIC_LINEAR, NAN, NAN, 0.3, NAN,
     VX_BOX_PURE_SHEAR, 0.05},
    {"anisotropic linear, simple shear (Eq. D26 re-derived)", VX_MODEL_ANISOTROPIC_LINEAR, NAN,
     NAN, 0.3, NAN, VX_BOX_SIMPLE_SHEAR, 0.05},
    {"anisotropic nonlinear (Eq. 13, Table III set), pure shear (quartic)",
     VX_MODEL_ANISOTROPIC_NONLINEAR, NAN, NAN, 0.3, NAN, VX_BOX_PURE_SHEAR, 0.05},
    {"anisotropic nonlinear (Eq. 13, Table III set), simple shear (quartic)",
     VX_MODEL_ANISOTROPIC_NONLINEAR, NAN, NAN, 0.3, NAN, VX_BOX_SIMPLE_SHEAR, 0.05},
    {"anisotropic nonlinear, beta5 != 0, simple shear (quartic)", VX_MODEL_ANISOTROPIC_NONLINEAR,
     NAN, NAN, 0.3, 0.3, VX_BOX_SIMPLE_SHEAR, 0.1},
};

static void test_acceptance1_closed_forms(void)
{
  case1 cases[sizeof closed_cases / sizeof closed_cases[0]];
  size_t n = 0, i;
  vx_continuum_model m;
  vx_nematic q;

  printf("# ACCEPTANCE 1: closed-form steady states vs integration (tol %g)\n", ACC1_TOL);
  for (n = 0; n < sizeof closed_cases / sizeof closed_cases[0]; n++) {
    const closed_case *t = &closed_cases[n];
    cases[n].name = t->name;
    cases[n].m = isnan(t->k1) ? model_of(t->kind) : nonlinear(t->k1, t->k3);
    if (!isnan(t->psi)) cases[n].m.psi = t->psi;
    if (!isnan(t->beta5)) {
      cases[n].m.lambda2 = t->beta5; /* lambda5 compensates so beta2 is unchanged */
      cases[n].m.lambda5 = -t->beta5;
    }
    cases[n].mode = t->mode;
    cases[n].v0 = t->v0;
  }
  for (i = 0; i < n; i++) check_closed_vs_integration(&cases[i]);

  /* The paper's explicit closed forms reproduce the library's roots. */
  {
    double k1 = 0.32, k3 = 4.72, v0s[3] = {1e-3, 0.05, 0.5};
    int j;
    m = nonlinear(k1, k3);
    for (j = 0; j < 3; j++) {
      vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, v0s[j]);
      printf("     paper Eq. D12 at v0 = %g: relative deviation %.3g\n", v0s[j],
             fabs(q.xx - paper_d12(k1, k3, v0s[j])) / q.xx);
      /* D12 cancels in its numerator at small v0, by a factor
       * ~ k1^{3/2} / (v0 sqrt(k3)) < 100 here: 100 eps, rounded up */
      VXT_NEAR(q.xx, paper_d12(k1, k3, v0s[j]), 1e-12 * fabs(q.xx), "paper Eq. D12 root");
    }
  }
  {
    /* Table II rows where Eq. D19 applies (k1 >= 0, or k3 >= -2 k1) */
    const double tab[6][2] = {{-0.06, 0.72}, {-0.04, 1.25}, {0.0, 2.10},
                              {0.05, 3.90},  {0.16, 6.75},  {0.61, 14.06}};
    const double v0s[4] = {0.005, 0.02, 0.05, 0.2};
    double worst = 0;
    int r, j;
    for (r = 0; r < 6; r++)
      for (j = 0; j < 4; j++) {
        double pxx, pxy;
        m = nonlinear(tab[r][0], tab[r][1]);
        vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, v0s[j]);
        paper_d19(tab[r][0], tab[r][1], v0s[j], &pxx, &pxy);
        worst = fmax(worst, fmax(fabs(q.xx - pxx), fabs(q.xy - pxy)));
      }
    printf("     paper Eq. D19 vs library root: max deviation %.3g\n", worst);
    /* D19 is Cardano's form with cancelling terms of size k3^6 ~ 1e7 times
     * the result: 1e-16 observed, 1e-12 leaves a factor 1e4 of margin */
    VXT_NEAR(worst, 0.0, 1e-12, "paper Eq. D19 = library stable root (Table II x 4 rates)");
  }
  {
    /* linear closed forms, written out as in the paper (D7, D9, D25) */
    double k1 = 0.4, v0 = 0.13, lam = -0.08, psi = 0.3;
    m = model_of(VX_MODEL_LINEAR);
    vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, v0);
    VXT_NEAR(q.xx, 2 * v0 * v0 / (k1 * k1 + 4 * v0 * v0), 1e-16, "Eq. D9 q_xx");
    VXT_NEAR(q.xy, k1 * v0 / (k1 * k1 + 4 * v0 * v0), 1e-16, "Eq. D9 q_xy");
    m = model_of(VX_MODEL_ANISOTROPIC_LINEAR);
    m.psi = psi;
    vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, v0);
    VXT_NEAR(q.xx, (v0 - lam * cos(2 * psi)) / k1, 1e-15, "Eq. D25 q_xx");
    VXT_NEAR(q.xy, -lam * sin(2 * psi) / k1, 1e-15, "Eq. D25 q_xy");
    /* Eq. D26 as printed (2 lambda0 sin 2psi) does not solve dq/dt = 0; the
     * re-derived form (lambda0 sin 2psi) does (residual at round-off) */
    vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, v0);
    {
      double den = k1 * k1 + 4 * v0 * v0;
      double printed = (2 * v0 * (v0 - 2 * lam * sin(2 * psi)) - k1 * lam * cos(2 * psi)) / den;
      double derived = (2 * v0 * (v0 - lam * sin(2 * psi)) - k1 * lam * cos(2 * psi)) / den;
      vx_nematic f;
      VXT_NEAR(q.xx, derived, 1e-15, "Eq. D26 q_xx (re-derived)");
      VXT_NEAR(q.xy, (k1 * (v0 - lam * sin(2 * psi)) + 2 * v0 * lam * cos(2 * psi)) / den, 1e-15,
               "Eq. D26 q_xy (as printed)");
      vx_continuum_rate(&f, &m, VX_BOX_SIMPLE_SHEAR, v0, nem(printed, q.xy));
      VXT_CHECK(hypot(f.xx, f.xy) > 1e-3, "Eq. D26 q_xx as printed is not a steady state (|dq/dt| = %.3g)",
                hypot(f.xx, f.xy));
    }
  }

  /* Closed-form time dependence (Eqs. D6, D8, D24) vs integration, with a
   * switch-off at t = 6: the closed form restarted from q(6). */
  {
    vx_continuum_kind kinds[2] = {VX_MODEL_LINEAR, VX_MODEL_ANISOTROPIC_LINEAR};
    vx_box_mode modes[2] = {VX_BOX_PURE_SHEAR, VX_BOX_SIMPLE_SHEAR};
    double times[5] = {0.5, 3.0, 6.0, 9.0, 20.0}, worst = 0;
    int k, md, j;
    for (k = 0; k < 2; k++)
      for (md = 0; md < 2; md++) {
        vx_continuum_schedule s;
        vx_continuum_integrate_options o;
        vx_nematic qo[5], q6, q0 = nem(0.02, -0.03);
        m = model_of(kinds[k]);
        m.psi = 0.7;
        vx_continuum_schedule_init(&s, modes[md], 0.2, 0.0, 6.0);
        vx_continuum_integrate_options_init(&o);
        o.abs_tolerance = o.rel_tolerance = INT_TOL;
        VXT_STATUS(vx_continuum_integrate(qo, &m, &s, q0, 0.0, times, 5, &o), VX_OK, "integrate on/off");
        vx_continuum_linear_solution(&q6, &m, modes[md], 0.2, q0, 6.0);
        for (j = 0; j < 5; j++) {
          if (times[j] <= 6.0)
            vx_continuum_linear_solution(&q, &m, modes[md], 0.2, q0, times[j]);
          else
            vx_continuum_linear_solution(&q, &m, VX_BOX_FIXED, 0.0, q6, times[j] - 6.0);
          worst = fmax(worst, dist(q, qo[j]));
        }
      }
    VXT_NEAR(worst, 0.0, 1e-10, "linear closed-form q(t) (D6, D8 re-derived, D24) = integration, on/off");
    /* D8a as printed (v0 cos instead of 2 v0 cos) misses q(0) = 0 */
    {
      double k1 = 0.4, v0 = 0.2, t = 0.0;
      double printed = (2 * v0 * v0 - v0 * exp(-k1 * t) * (v0 * cos(2 * v0 * t) + k1 * sin(2 * v0 * t))) /
                       (k1 * k1 + 4 * v0 * v0);
      VXT_CHECK(fabs(printed) > 1e-2, "Eq. D8a as printed gives q_xx(0) = %.4g != 0", printed);
    }
  }
}

/* ---- ACCEPTANCE 1 (second part): small-rate expansions --------------- */

static void test_acceptance1_expansions(void)
{
  const double hs[3] = {1e-3, 5e-4, 2.5e-4};
  double e[8][3];
  int j, k;
  printf("# ACCEPTANCE 1: small-rate expansions of App. D, error order as v0 -> 0 (expect >= 2)\n");
  for (j = 0; j < 3; j++) {
    double v0 = hs[j];
    vx_continuum_roots ss;
    vx_continuum_model m;
    size_t i;
    double k1 = -0.06, k3 = 0.72, c = sqrt(-k1 / (2 * k3));
    /* D13: the three pure-shear roots for k1 < 0 */
    m = nonlinear(k1, k3);
    vx_continuum_steady_states(&ss, &m, VX_BOX_PURE_SHEAR, v0);
    e[0][j] = e[1][j] = e[2][j] = HUGE_VAL;
    for (i = 0; i < ss.count; i++) {
      double a = ss.root[i].q.xx;
      e[0][j] = fmin(e[0][j], fabs(a - v0 / k1));
      e[1][j] = fmin(e[1][j], fabs(a - (v0 / (-2 * k1) + c)));
      e[2][j] = fmin(e[2][j], fabs(a - (v0 / (-2 * k1) - c)));
    }
    /* D21: the stable simple-shear root for k1 < 0, and its eigenvalues D22 */
    {
      vx_nematic q;
      vx_tensor S;
      double er[2], ei[2], s2 = sqrt(-k1 * (4 * k1 + 2 * k3));
      vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, v0);
      e[3][j] = fabs(q.xx - (-k1 / k3 + v0 * sqrt(2 * (2 * k1 + k3)) / (k3 * sqrt(-k1))));
      e[4][j] = fabs(q.xy - (sqrt(-k1 * (2 * k1 + k3)) / (sqrt(2.0) * k3) -
                             (2 / k3 + 1 / (2 * k1)) * v0));
      vx_continuum_stability(&S, er, ei, &m, VX_BOX_SIMPLE_SHEAR, v0, q);
      e[5][j] = fmax(fabs(er[1] - (2 * k1 + v0 * 3 * s2 / k1)), fabs(er[0] - v0 * s2 / k1));
    }
    /* D20: k1 > 0 simple shear, q_xx = O(v0^2), q_xy = v0/k1, Re eig = -k1 */
    {
      vx_nematic q;
      vx_tensor S;
      double er[2], ei[2], kp = 0.61, k3p = 14.06, w = v0 * 0.61 / 0.06; /* same v0/|k1| */
      m = nonlinear(kp, k3p);
      vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, w);
      e[6][j] = fmax(fabs(q.xx), fabs(q.xy - w / kp));
      vx_continuum_stability(&S, er, ei, &m, VX_BOX_SIMPLE_SHEAR, w, q);
      e[7][j] = fmax(fabs(er[0] + kp), fabs(er[1] + kp));
    }
  }
  {
    const char *names[8] = {"D13a root v0/k1", "D13b stable root v0/(-2k1) + sqrt(-k1/2k3)",
                            "D13b root v0/(-2k1) - sqrt(-k1/2k3)", "D21a q_xx (k1 < 0)",
                            "D21b q_xy (k1 < 0)", "D22 eigenvalues (k1 < 0)",
                            "D20 q (k1 > 0)", "D20 Re eigenvalues = -k1 (k1 > 0)"};
    for (k = 0; k < 8; k++) {
      double o1 = order_of(e[k][0], e[k][1]), o2 = order_of(e[k][1], e[k][2]);
      printf("     %-45s errors %.3e %.3e %.3e  orders %.3f %.3f\n", names[k], e[k][0], e[k][1],
             e[k][2], o1, o2);
      VXT_CHECK(o1 >= EXP_ORDER_MIN && o2 >= EXP_ORDER_MIN,
                "expansion %s: error order %.3f, %.3f >= %.2f", names[k], o1, o2, EXP_ORDER_MIN);
    }
  }

  /* The reduced anisotropic model (Eq. D30, first order in delta phi) vs the
   * exact steady state of Eq. 13 with the same beta (and beta5 != 0, which
   * the reduction drops): errors O(v0^2). */
  {
    vx_continuum_model m = model_of(VX_MODEL_ANISOTROPIC_NONLINEAR);
    vx_continuum_reduced red;
    const double v0s[3] = {0.02, 0.01, 0.005};
    double eq[3], ep[3];
    m.psi = M_PI / 8;
    m.lambda2 = 0.3;
    m.lambda5 = -0.3;
    vx_continuum_reduce(&red, &m);
    for (j = 0; j < 3; j++) {
      vx_nematic q;
      double qr, dr;
      vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, v0s[j]);
      vx_continuum_reduced_steady_state(&qr, &dr, &red, m.psi, v0s[j]);
      eq[j] = fabs(hypot(q.xx, q.xy) - qr);
      ep[j] = fabs((0.5 * atan2(q.xy, q.xx) - m.psi) - dr);
    }
    printf("     reduced Eq. D30 vs exact Eq. 13: |q| errors %.3e %.3e %.3e, dphi errors %.3e %.3e %.3e\n",
           eq[0], eq[1], eq[2], ep[0], ep[1], ep[2]);
    VXT_CHECK(order_of(eq[0], eq[1]) >= EXP_ORDER_MIN && order_of(eq[1], eq[2]) >= EXP_ORDER_MIN,
              "Eq. D30a |q| error order %.3f %.3f >= %.2f", order_of(eq[0], eq[1]),
              order_of(eq[1], eq[2]), EXP_ORDER_MIN);
    VXT_CHECK(order_of(ep[0], ep[1]) >= EXP_ORDER_MIN && order_of(ep[1], ep[2]) >= EXP_ORDER_MIN,
              "Eq. D30b delta phi error order %.3f %.3f >= %.2f (and the sign is right)",
              order_of(ep[0], ep[1]), order_of(ep[1], ep[2]), EXP_ORDER_MIN);
    /* the paper's printed sign of D30b would be off by 2 |dphi|, first order */
    {
      vx_nematic q;
      double qr, dr, exact;
      vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, 0.02);
      vx_continuum_reduced_steady_state(&qr, &dr, &red, m.psi, 0.02);
      exact = 0.5 * atan2(q.xy, q.xx) - m.psi;
      VXT_CHECK(exact < 0 && dr < 0 && fabs(-dr - exact) > 0.5 * fabs(exact),
                "exact delta phi = %.5f < 0 at psi = pi/8, v0 > 0: the paper's +sign (%.5f) is wrong",
                exact, -dr);
    }
  }
}

/* ---- all real roots: residuals and completeness ----------------------- */

/* Newton's method on dq/dt = 0 from q (test-side, independent of the
 * library's root finder); returns 1 if it converged. */
static int newton_root(const vx_continuum_model *m, vx_box_mode mode, double v0, vx_nematic *q)
{
  int it;
  for (it = 0; it < 60; it++) {
    vx_nematic f;
    vx_tensor S;
    double er[2], ei[2], det, dxx, dxy;
    if (vx_continuum_rate(&f, m, mode, v0, *q) != VX_OK) return 0;
    if (hypot(f.xx, f.xy) < 1e-14) return 1;
    vx_continuum_stability(&S, er, ei, m, mode, v0, *q);
    det = S.xx * S.yy - S.xy * S.yx;
    if (det == 0 || !isfinite(det)) return 0;
    dxx = (S.yy * f.xx - S.xy * f.xy) / det;
    dxy = (-S.yx * f.xx + S.xx * f.xy) / det;
    q->xx -= dxx;
    q->xy -= dxy;
    if (!(hypot(q->xx, q->xy) < 10)) return 0;
  }
  return 0;
}

static void test_roots_complete(void)
{
  vxt_rng rng = {4242};
  int trial, missed = 0, found = 0, bad_residual = 0, bad_stability = 0;
  printf("# all real steady states: every root reported is one, and none is missed\n");
  for (trial = 0; trial < 300; trial++) {
    vx_continuum_model m;
    vx_box_mode mode = (trial & 1) ? VX_BOX_SIMPLE_SHEAR : VX_BOX_PURE_SHEAR;
    double v0 = 0.3 * (vxt_uniform(&rng) - 0.5);
    vx_continuum_roots ss;
    size_t i;
    int k;
    if (trial % 3 == 0) {
      m = nonlinear(vxt_uniform(&rng) - 0.5, 5 * vxt_uniform(&rng) - 1);
    } else {
      m = random_aniso(&rng);
      if (trial % 3 == 2) { /* the degenerate branch beta3 = beta4 = 0 */
        m.gamma0 = m.k1;
        m.k2 = m.gamma1 + 2 * m.delta0;
      }
    }
    if (vx_continuum_steady_states(&ss, &m, mode, v0) != VX_OK) continue;
    for (i = 0; i < ss.count; i++) {
      vx_nematic f;
      vx_tensor S;
      double er[2], ei[2];
      vx_continuum_rate(&f, &m, mode, v0, ss.root[i].q);
      /* round-off of terms up to beta2 |q|^2: relative 1e-12 */
      if (hypot(f.xx, f.xy) > 1e-12 * (1 + dist(ss.root[i].q, nem(0, 0)) * dist(ss.root[i].q, nem(0, 0)))) {
        bad_residual++;
        printf("     residual %.3g at (%.12f, %.12f), kind %d mode %d v0 %g\n", hypot(f.xx, f.xy),
               ss.root[i].q.xx, ss.root[i].q.xy, (int)m.kind, (int)mode, v0);
      }
      vx_continuum_stability(&S, er, ei, &m, mode, v0, ss.root[i].q);
      if (ss.root[i].stable != (er[0] < 0)) bad_stability++;
    }
    /* multi-start Newton: any root it finds must be in the list */
    for (k = 0; k < 20; k++) {
      vx_nematic q = nem(2 * vxt_uniform(&rng) - 1, 2 * vxt_uniform(&rng) - 1);
      int in = 0;
      if (!newton_root(&m, mode, v0, &q)) continue;
      found++;
      for (i = 0; i < ss.count; i++)
        if (dist(q, ss.root[i].q) < 1e-7) in = 1;
      if (!in) {
        missed++;
        printf("     missed root (%.10f, %.10f) of kind %d mode %d v0 %g (%zu reported)\n", q.xx, q.xy,
               (int)m.kind, (int)mode, v0, ss.count);
      }
    }
  }
  VXT_CHECK(bad_residual == 0, "every reported root has |dq/dt| <= 1e-12 (1 + |q|^2) (%d bad)", bad_residual);
  VXT_CHECK(bad_stability == 0, "stable flag = sign of the largest eigenvalue (%d bad)", bad_stability);
  VXT_CHECK(found > 1000 && missed == 0, "multi-start Newton found %d roots, %d not in the list", found,
            missed);
}

/* ---- ACCEPTANCE 2: stability ---------------------------------------- */

static int stable_count(const vx_continuum_roots *s) { return (int)s->n_stable; }

/* Size of the O(v0^2) term of the stable pure-shear root for k1 < 0:
 * with q = c + e, (6 k3 c^2 + k1) e + 6 k3 c e^2 = v0 and 6 k3 c^2 = -3 k1,
 * so e = e1 - 6 k3 c e1^2 / (-2 k1) + O(v0^3), e1 = v0 / (-2 k1). */
static double pure_second_order(double k1, double k3, double v0)
{
  double c = sqrt(-k1 / (2 * k3)), e1 = v0 / (-2 * k1);
  return fabs(6 * k3 * c * e1 * e1 / (-2 * k1));
}

static void test_acceptance2_stability(void)
{
  vx_continuum_roots ss;
  vx_continuum_model m;
  vx_nematic q, sy;
  size_t i;
  double k1 = -0.06, k3 = 0.72, vc;
  printf("# ACCEPTANCE 2: stability\n");

  /* The paper's pure-shear stability matrix diag(-k1 - 6 k3 q^2, -k1 - 2 k3 q^2)
   * (Eq. D15) at each of the three roots, and which one is stable (D13b). */
  m = nonlinear(k1, k3);
  vx_continuum_steady_states(&ss, &m, VX_BOX_PURE_SHEAR, 0.002);
  VXT_CHECK(ss.count == 3 && ss.n_stable == 1, "k1 < 0, small v0: 3 roots (%zu), 1 stable (%zu)",
            ss.count, ss.n_stable);
  for (i = 0; i < ss.count; i++) {
    double a = ss.root[i].q.xx, l1 = -k1 - 6 * k3 * a * a, l2 = -k1 - 2 * k3 * a * a;
    vx_tensor S;
    double er[2], ei[2];
    vx_continuum_stability(&S, er, ei, &m, VX_BOX_PURE_SHEAR, 0.002, ss.root[i].q);
    VXT_NEAR(S.xx, l1, 1e-15, "Eq. D15 S_xx");
    VXT_NEAR(S.yy, l2, 1e-15, "Eq. D15 S_yy");
    VXT_CHECK(S.xy == 0 && S.yx == 0 && ss.root[i].eig_im[0] == 0, "Eq. D15 is diagonal");
    VXT_NEAR(ss.root[i].eig_re[0], fmax(l1, l2), 1e-15, "largest eigenvalue");
    VXT_CHECK(ss.root[i].stable == (l1 < 0 && l2 < 0), "stable flag = both eigenvalues negative");
  }
  VXT_NEAR(ss.root[ss.selected].q.xx, 0.002 / (-2 * k1) + sqrt(-k1 / (2 * k3)),
           2 * pure_second_order(k1, k3, 0.002), "selected root is D13b q^(2) (to twice its O(v0^2) term)");
  /* three real roots for v0 < -k1 sqrt(-2 k1 / 3 k3) / 3 (App. D), one above */
  vc = -k1 * sqrt(-2 * k1 / (3 * k3)) / 3;
  vx_continuum_steady_states(&ss, &m, VX_BOX_PURE_SHEAR, vc * (1 - 1e-6));
  VXT_CHECK(ss.count == 3, "v0 just below the fold %.6g: 3 roots (%zu)", vc, ss.count);
  vx_continuum_steady_states(&ss, &m, VX_BOX_PURE_SHEAR, vc * (1 + 1e-6));
  VXT_CHECK(ss.count == 1 && ss.n_stable == 1, "v0 just above the fold: 1 root, stable (%zu)", ss.count);

  /* Bifurcation at k1 = 0 (v0 = 0): k1 > 0 -> q = 0 stable; k1 < 0 -> q = 0
   * unstable and the spontaneous elongation sqrt(-k1/2k3) (marginal only in
   * the rotation direction) */
  m = nonlinear(0.01, 2.1);
  vx_continuum_steady_states(&ss, &m, VX_BOX_PURE_SHEAR, 0.0);
  VXT_CHECK(ss.count == 1 && ss.n_stable == 1 && ss.root[0].q.xx == 0,
            "k1 = +0.01, v0 = 0: only q = 0, stable");
  VXT_NEAR(ss.root[0].eig_re[0], -0.01, 1e-17, "k1 = +0.01: eigenvalues -k1");
  m = nonlinear(-0.01, 2.1);
  vx_continuum_steady_states(&ss, &m, VX_BOX_PURE_SHEAR, 0.0);
  VXT_CHECK(ss.count == 3 && stable_count(&ss) == 2, "k1 = -0.01, v0 = 0: 0 and +-sqrt(-k1/2k3), 2 stable");
  for (i = 0; i < ss.count; i++)
    if (ss.root[i].q.xx == 0)
      VXT_CHECK(!ss.root[i].stable && ss.root[i].eig_re[0] > 0, "k1 < 0: q = 0 is unstable");
  VXT_STATUS(vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, 0.0), VX_OK, "k1 < 0 steady state");
  VXT_NEAR(q.xx, sqrt(0.01 / (2 * 2.1)), 1e-15, "spontaneous elongation sqrt(-k1/2k3)");
  VXT_NEAR(ss.root[ss.selected].eig_re[1], 2 * (-0.01), 1e-15, "radial eigenvalue 2 k1");
  VXT_NEAR(ss.root[ss.selected].eig_re[0], 0.0, 1e-15, "rotational eigenvalue 0");
  /* and under a small rate on both sides of k1 = 0 */
  m = nonlinear(0.01, 2.1);
  vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, 1e-6);
  VXT_NEAR(q.xx, 1e-6 / 0.01, 1e-8, "k1 > 0, v0 -> 0: q = v0/k1 (error O(v0^3 k3/k1^4))");
  m = nonlinear(-0.01, 2.1);
  vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, 1e-6);
  VXT_NEAR(q.xx, sqrt(0.01 / 4.2) + 1e-6 / 0.02, 2 * pure_second_order(-0.01, 2.1, 1e-6),
           "k1 < 0, v0 -> 0: q = sqrt(-k1/2k3) + v0/(-2k1) (to twice the O(v0^2) term)");

  /* Simple-shear existence condition: k1 < 0 needs k3 >= -2 k1 (App. D),
   * tested at small v0 on both sides of k3 = -2 k1 = 0.12 */
  m = nonlinear(-0.06, 0.121);
  VXT_STATUS(vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, 1e-3), VX_OK,
             "k1 = -0.06, k3 = 0.121 > -2 k1: stable state");
  m = nonlinear(-0.06, 0.119);
  VXT_STATUS(vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, 1e-3), VX_ERR_NO_STABLE_STATE,
             "k1 = -0.06, k3 = 0.119 < -2 k1: no stable state");
  VXT_CHECK(strstr(vx_last_error(), "stable") != NULL, "message: %s", vx_last_error());
  vx_continuum_steady_states(&ss, &m, VX_BOX_SIMPLE_SHEAR, 1e-3);
  VXT_CHECK(ss.count >= 1 && ss.n_stable == 0 && ss.selected == ss.count,
            "the unstable roots are still reported (%zu, none stable)", ss.count);
  /* ... and no made-up number: integration from rest does not settle (a
   * limit cycle): q_xy keeps oscillating with an O(0.1) amplitude */
  {
    /* after a transient of 1e5 tau, two windows of 2e4 tau (six periods
     * pi / v0 each): the amplitude neither decays nor grows (a limit cycle;
     * the integration error is ~1e-8) */
    enum { NT = 4000 };
    static double t[NT];
    static vx_nematic qt[NT];
    vx_continuum_schedule s;
    vx_continuum_integrate_options o;
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    int j;
    for (j = 0; j < NT; j++) t[j] = 1e5 + 10.0 * j;
    vx_continuum_schedule_init(&s, VX_BOX_SIMPLE_SHEAR, 1e-3, -HUGE_VAL, HUGE_VAL);
    vx_continuum_integrate_options_init(&o);
    o.abs_tolerance = o.rel_tolerance = 1e-10;
    VXT_STATUS(vx_continuum_integrate(qt, &m, &s, nem(0, 0), 0.0, t, NT, &o), VX_OK, "integrate (no stable state)");
    for (j = 0; j < NT; j++) {
      lo[j / (NT / 2)] = fmin(lo[j / (NT / 2)], qt[j].xy);
      hi[j / (NT / 2)] = fmax(hi[j / (NT / 2)], qt[j].xy);
    }
    printf("     no stable state: q_xy in [%.5f, %.5f] (t 1e5-1.2e5), [%.5f, %.5f] (t 1.2e5-1.4e5)\n",
           lo[0], hi[0], lo[1], hi[1]);
    VXT_CHECK(hi[0] - lo[0] > 0.1 && fabs((hi[1] - lo[1]) / (hi[0] - lo[0]) - 1) < 0.01,
              "no stable state: q_xy keeps oscillating with a steady amplitude (limit cycle)");
  }
  /* the existence condition is a small-rate statement: at larger rates a
   * stable state exists again, elongated along x with q_xy < 0 */
  m = nonlinear(-0.06, 0.1);
  VXT_STATUS(vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, 0.05), VX_OK,
             "k3 < -2 k1 but v0 = 0.05: stable again");
  VXT_CHECK(q.xy < 0 && q.xx > 0.45, "... with q = (%.4f, %.4f): q_xy < 0, against the shear", q.xx, q.xy);
  for (i = 0; i < 3; i++) {
    const double k1s[3] = {0.0, 0.05, 0.61};
    m = nonlinear(k1s[i], 0.01);
    VXT_STATUS(vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, 1e-3), VX_OK,
               "k1 >= 0: a stable simple-shear state exists whatever k3 > 0");
  }

  /* linear models: eigenvalues -k1 (pure), -k1 +- 2 i v0 (simple) */
  m = model_of(VX_MODEL_LINEAR);
  vx_continuum_steady_states(&ss, &m, VX_BOX_SIMPLE_SHEAR, 0.1);
  VXT_NEAR(ss.root[0].eig_re[0], -0.4, 1e-16, "linear simple shear Re eig = -k1");
  VXT_NEAR(ss.root[0].eig_im[0], 0.2, 1e-16, "linear simple shear Im eig = 2 v0");
  m.k1 = -0.1;
  VXT_STATUS(vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, 0.1), VX_ERR_NO_STABLE_STATE,
             "linear k1 < 0: no stable state");
  m.k1 = 0.0;
  VXT_STATUS(vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, 0.1), VX_ERR_NO_STABLE_STATE,
             "linear k1 = 0, pure shear: no steady state");
  VXT_STATUS(vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, 0.1), VX_ERR_NO_STABLE_STATE,
             "linear k1 = 0, simple shear: a centre, not stable");

  /* Yield stress for k1 < 0: the v0 -> 0+ limit of mu_s q^ss (O(v0) away) */
  m = nonlinear(-0.06, 0.72);
  VXT_STATUS(vx_continuum_yield_stress(&sy, &m, VX_BOX_PURE_SHEAR), VX_OK, "yield stress, pure");
  VXT_NEAR(sy.xx, m.mu_s * sqrt(0.06 / 1.44), 1e-16, "Eq. D17 sigma^y_xx = mu_s sqrt(-k1/2k3)");
  vx_continuum_steady_state(&q, &m, VX_BOX_PURE_SHEAR, 1e-7);
  VXT_NEAR(m.mu_s * q.xx, sy.xx, m.mu_s * 1e-7 / 0.12 * 1.01, "pure-shear stress at v0 = 1e-7 -> sigma^y (slope 1/(-2k1))");
  VXT_STATUS(vx_continuum_yield_stress(&sy, &m, VX_BOX_SIMPLE_SHEAR), VX_OK, "yield stress, simple");
  VXT_NEAR(sy.xy, m.mu_s * sqrt(0.06 * 0.60) / (sqrt(2.0) * 0.72), 1e-16, "sigma^y_xy after Eq. 9");
  vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, 1e-7);
  VXT_NEAR(dist(nem(m.mu_s * q.xx, m.mu_s * q.xy), sy), 0.0, 1e-5,
           "simple-shear stress at v0 = 1e-7 -> yield tensor (D21 slope ~ 6: 1e-5 bounds it)");
  m = nonlinear(-0.06, 0.1);
  VXT_STATUS(vx_continuum_yield_stress(&sy, &m, VX_BOX_SIMPLE_SHEAR), VX_ERR_NO_STABLE_STATE,
             "yield stress, simple shear, k3 < -2 k1");
  m = nonlinear(0.2, 1.0);
  VXT_STATUS(vx_continuum_yield_stress(&sy, &m, VX_BOX_PURE_SHEAR), VX_OK, "yield stress k1 > 0");
  VXT_CHECK(sy.xx == 0 && sy.xy == 0, "no yield stress for k1 > 0");
}

/* ---- ACCEPTANCE 3: fits ---------------------------------------------- */

/* Recovery within 3 standard errors, and a reduced chi^2 within 4 sigma of
 * 1 (the chi^2 distribution with dof degrees has relative sd sqrt(2/dof)). */
static void check_fit(const char *what, vx_status st, const vx_continuum_fit_result *r, const double *truth,
                      int absolute)
{
  size_t j;
  VXT_STATUS(st, VX_OK, what);
  if (st != VX_OK) return;
  for (j = 0; j < r->n_params; j++) {
    double z = (r->value[j] - truth[j]) / r->std_error[j];
    printf("     %s: %s = %.5f +- %.5f (true %.5f, z = %+.2f)\n", what,
           vx_continuum_param_name(r->param[j]), r->value[j], r->std_error[j], truth[j], z);
    VXT_CHECK(fabs(z) <= 3.0 && r->std_error[j] > 0, "%s: %s within 3 standard errors", what,
              vx_continuum_param_name(r->param[j]));
  }
  printf("     %s: reduced chi2 = %.4f (dof %zu, %zu iterations, %zu evaluations)\n", what,
         r->reduced_chi2, r->dof, r->iterations, r->evaluations);
  if (absolute)
    VXT_NEAR(r->reduced_chi2, 1.0, 4.0 * sqrt(2.0 / (double)r->dof), "reduced chi2 ~ 1");
  VXT_CHECK(r->errors_scaled == !absolute, "errors_scaled flag");
}

static void test_fit_series(void)
{
  vxt_rng rng = {2024};
  enum { N = 120 };
  double t[N], qx[N], qy[N], sx[N], sig_q[N], sig_s[N], t2[N], qx2[N], qy2[N], sx2[N];
  vx_nematic qm[N];
  vx_continuum_series s1, s2;
  const vx_continuum_series *list[2];
  vx_continuum_model truth, fit, before;
  vx_continuum_fit_result res;
  vx_continuum_fit_options o;
  int i;
  const double sq = 0.002, ss = 0.001;

  printf("# ACCEPTANCE 3: fit recovery (synthetic data + Gaussian noise)\n");
  for (i = 0; i < N; i++) {
    t[i] = 0.1 + 0.15 * i; /* 0.1 .. 17.95 tau: shear on for 6 tau, then relaxation */
    sig_q[i] = sq;
    sig_s[i] = ss;
  }
  /* Fig. 4: linear model, V~xx = 0.05, mu_s = 0.47, k1 = 0.40 */
  truth = model_of(VX_MODEL_LINEAR);
  vx_continuum_series_init(&s1);
  vx_continuum_schedule_init(&s1.schedule, VX_BOX_PURE_SHEAR, 0.05, 0.0, 6.0);
  s1.count = N;
  s1.t = t;
  vx_continuum_integrate(qm, &truth, &s1.schedule, nem(0, 0), 0.0, t, N, NULL);
  for (i = 0; i < N; i++) {
    double sa = truth.mu_s * qm[i].xx;
    qx[i] = qm[i].xx + sq * vxt_normal(&rng);
    qy[i] = qm[i].xy + sq * vxt_normal(&rng);
    sx[i] = sa + ss * vxt_normal(&rng);
  }
  s1.q_xx = qx;
  s1.q_xy = qy;
  s1.q_xx_sigma = sig_q;
  s1.q_xy_sigma = sig_q;
  s1.stress_xx = sx;
  s1.stress_xx_sigma = sig_s;
  list[0] = &s1;
  fit = truth;
  fit.k1 = 0.2;
  fit.mu_s = 0.3;
  {
    double tv[2] = {0.47, 0.40}; /* ascending enum order: mu_s, k1 */
    vx_status st = vx_continuum_fit_series(&res, &fit, list, 1, NULL);
    check_fit("fig4 linear series (mu_s, k1)", st, &res, tv, 1);
    VXT_CHECK(fit.k1 == res.value[1] && fit.mu_s == res.value[0], "fitted values written to the model");
  }

  /* Fig. 6: nonlinear model, both rates with one (k1, k3), mu_s from stress */
  truth = model_of(VX_MODEL_NONLINEAR);
  vx_continuum_series_init(&s2);
  vx_continuum_schedule_init(&s1.schedule, VX_BOX_PURE_SHEAR, 0.05, 0.0, 6.0);
  vx_continuum_schedule_init(&s2.schedule, VX_BOX_PURE_SHEAR, 0.20, 0.0, 6.0);
  vx_continuum_integrate(qm, &truth, &s1.schedule, nem(0, 0), 0.0, t, N, NULL);
  for (i = 0; i < N; i++) {
    qx[i] = qm[i].xx + sq * vxt_normal(&rng);
    qy[i] = qm[i].xy + sq * vxt_normal(&rng);
    sx[i] = truth.mu_s * qm[i].xx + ss * vxt_normal(&rng);
    t2[i] = t[i];
  }
  vx_continuum_integrate(qm, &truth, &s2.schedule, nem(0, 0), 0.0, t2, N, NULL);
  for (i = 0; i < N; i++) {
    qx2[i] = qm[i].xx + sq * vxt_normal(&rng);
    qy2[i] = qm[i].xy + sq * vxt_normal(&rng);
    sx2[i] = truth.mu_s * qm[i].xx + ss * vxt_normal(&rng);
  }
  s2.count = N;
  s2.t = t2;
  s2.q_xx = qx2;
  s2.q_xy = qy2;
  s2.q_xx_sigma = sig_q;
  s2.q_xy_sigma = sig_q;
  s2.stress_xx = sx2;
  s2.stress_xx_sigma = sig_s;
  list[1] = &s2;
  fit = truth;
  fit.k1 = 0.5;
  fit.k3 = 2.0;
  fit.mu_s = 0.3;
  {
    double tv[3] = {0.47, 0.32, 4.72};
    vx_status st = vx_continuum_fit_series(&res, &fit, list, 2, NULL);
    check_fit("fig6 nonlinear series, 2 rates (mu_s, k1, k3)", st, &res, tv, 1);
  }

  /* unit weights: errors scaled by sqrt(reduced chi2) ~ noise */
  s1.q_xx_sigma = s1.q_xy_sigma = s1.stress_xx_sigma = NULL;
  s2.q_xx_sigma = s2.q_xy_sigma = s2.stress_xx_sigma = NULL;
  fit = truth;
  fit.k1 = 0.5;
  fit.k3 = 2.0;
  {
    double tv[3] = {0.47, 0.32, 4.72};
    vx_status st = vx_continuum_fit_series(&res, &fit, list, 2, NULL);
    check_fit("fig6 series, unit weights", st, &res, tv, 0);
    /* reduced chi2 estimates the variance of the residuals: 4 of 6 per
     * sample have sd 0.002 and 2 have 0.001 (stress): mean 3e-6. Its
     * relative sd is sqrt(2/717) = 5% (ignoring the unequal variances),
     * so 20% is 4 sd */
    VXT_NEAR(res.reduced_chi2, (4 * sq * sq + 2 * ss * ss) / 6, 0.2 * (4 * sq * sq + 2 * ss * ss) / 6,
             "unit weights: reduced chi2 = mean noise variance");
  }

  /* NOT_CONVERGED with a message; the model is left as it was */
  fit = truth;
  fit.k1 = 1.5;
  fit.k3 = 0.5;
  before = fit;
  vx_continuum_fit_options_init(&o);
  o.max_iterations = 1;
  VXT_STATUS(vx_continuum_fit_series(&res, &fit, list, 2, &o), VX_ERR_NOT_CONVERGED,
             "one iteration from far away");
  VXT_CHECK(strlen(vx_last_error()) > 10 && strstr(vx_last_error(), "max_iterations") != NULL,
            "message: %s", vx_last_error());
  VXT_CHECK(memcmp(&fit, &before, sizeof fit) == 0 && res.iterations == 1 &&
                res.struct_size == sizeof res,
            "model unchanged, result holds the last iterate (%zu iteration)", res.iterations);

  /* bad requests */
  fit = truth;
  o.max_iterations = 100;
  o.free_params = VX_PARAM_BIT(VX_PARAM_ZETA);
  VXT_STATUS(vx_continuum_fit_series(&res, &fit, list, 2, &o), VX_ERR_INVALID_ARG,
             "zeta is not a parameter of the nonlinear model");
  s1.stress_xx = NULL;
  s2.stress_xx = NULL;
  o.free_params = VX_PARAM_BIT(VX_PARAM_MU_S) | VX_PARAM_BIT(VX_PARAM_K1);
  VXT_STATUS(vx_continuum_fit_series(&res, &fit, list, 2, &o), VX_ERR_INVALID_ARG,
             "mu_s free without stress data");
  VXT_CHECK(strstr(vx_last_error(), "mu_s") != NULL, "message names mu_s: %s", vx_last_error());
  VXT_CHECK(memcmp(&fit, &truth, sizeof fit) == 0, "rejected fit left the model unchanged");
}

static void test_fit_steady(void)
{
  vxt_rng rng = {77};
  enum { N = 12 };
  const double v0[N] = {0.002, 0.004, 0.007, 0.01, 0.015, 0.02, 0.03, 0.045, 0.06, 0.08, 0.11, 0.15};
  const double rows[2][2] = {{-0.06, 0.72}, {0.61, 14.06}};
  double qx[N], qy[N], sg[N];
  vx_continuum_steady_data d;
  vx_continuum_fit_result res;
  int r, i;
  for (r = 0; r < 2; r++) {
    vx_continuum_model truth = nonlinear(rows[r][0], rows[r][1]), fit;
    double tv[2];
    vx_status st;
    for (i = 0; i < N; i++) {
      vx_nematic q;
      vx_continuum_steady_state(&q, &truth, VX_BOX_SIMPLE_SHEAR, v0[i]);
      sg[i] = 0.003;
      qx[i] = q.xx + sg[i] * vxt_normal(&rng);
      qy[i] = q.xy + sg[i] * vxt_normal(&rng);
    }
    vx_continuum_steady_data_init(&d);
    d.count = N;
    d.v0 = v0;
    d.q_xx = qx;
    d.q_xy = qy;
    d.q_xx_sigma = sg;
    d.q_xy_sigma = sg;
    fit = truth;
    fit.k1 = r == 0 ? -0.03 : 0.4; /* a start with a stable state at every rate */
    fit.k3 = r == 0 ? 1.0 : 8.0;
    tv[0] = rows[r][0];
    tv[1] = rows[r][1];
    st = vx_continuum_fit_steady(&res, &fit, &d, NULL);
    check_fit(r == 0 ? "fig5 steady simple shear, Table II 0.20 (k1, k3)"
                     : "fig5 steady simple shear, Table II 0.50 (k1, k3)",
              st, &res, tv, 1);
  }
  /* a start without a stable state is refused with that status */
  {
    vx_continuum_model fit = nonlinear(-0.06, 0.05);
    VXT_STATUS(vx_continuum_fit_steady(&res, &fit, &d, NULL), VX_ERR_NO_STABLE_STATE,
               "initial guess without a stable state");
  }
  /* a linear model through the same interface (k1 only) */
  {
    vx_continuum_model truth = model_of(VX_MODEL_LINEAR), fit;
    double tv[1] = {0.4};
    for (i = 0; i < N; i++) {
      vx_nematic q;
      vx_continuum_steady_state(&q, &truth, VX_BOX_SIMPLE_SHEAR, v0[i]);
      qx[i] = q.xx + sg[i] * vxt_normal(&rng);
      qy[i] = q.xy + sg[i] * vxt_normal(&rng);
    }
    fit = truth;
    fit.k1 = 0.9;
    check_fit("steady simple shear, linear (k1)", vx_continuum_fit_steady(&res, &fit, &d, NULL), &res,
              tv, 1);
  }
}

/* Reduced anisotropic data on the Fig. 7 grid */
enum { NPSI = 9, NV = 3, NRED = NPSI * NV };
static const double red_v0[NV] = {0.0125, 0.025, 0.05};

static void reduced_data(vxt_rng *rng, const vx_continuum_reduced *truth, double *v0, double *psi,
                         double *q, double *dphi, double *sq, double *sp, double nq, double np)
{
  int i, j;
  for (j = 0; j < NV; j++)
    for (i = 0; i < NPSI; i++) {
      int k = j * NPSI + i;
      double qq, dd;
      v0[k] = red_v0[j];
      psi[k] = M_PI * i / NPSI;
      vx_continuum_reduced_steady_state(&qq, &dd, truth, psi[k], v0[k]);
      q[k] = qq + nq * vxt_normal(rng);
      dphi[k] = dd + np * vxt_normal(rng);
      sq[k] = nq;
      sp[k] = np;
    }
}

static void test_fit_reduced_and_stress(void)
{
  vxt_rng rng = {99};
  double v0[NRED], psi[NRED], q[NRED], dphi[NRED], sq[NRED], sp[NRED], st_[NRED], ss[NRED];
  vx_continuum_reduced truth, fit;
  vx_continuum_reduced_data d;
  vx_continuum_fit_result res;
  double tv[5];
  int k, rep;
  double z2 = 0;
  int nz = 0;

  vx_continuum_reduced_init(&truth);
  reduced_data(&rng, &truth, v0, psi, q, dphi, sq, sp, 0.003, 0.01);
  vx_continuum_reduced_data_init(&d);
  d.count = NRED;
  d.v0 = v0;
  d.psi = psi;
  d.q = q;
  d.dphi = dphi;
  d.q_sigma = sq;
  d.dphi_sigma = sp;
  fit = truth;
  fit.beta1 = -0.1;
  fit.beta2 = 2.0;
  fit.beta3 = 0.4;
  fit.beta4 = 1.0;
  fit.lambda0 = -0.05;
  /* ascending enum order: lambda0 (4), beta1..beta4 (17..20) */
  tv[0] = truth.lambda0;
  tv[1] = truth.beta1;
  tv[2] = truth.beta2;
  tv[3] = truth.beta3;
  tv[4] = truth.beta4;
  check_fit("fig7 reduced (lambda0, beta1..4), Table III", vx_continuum_fit_reduced(&res, &fit, &d, NULL),
            &res, tv, 1);

  /* calibration of the standard errors: over 40 noise realisations the
   * z-scores have mean z^2 = 1; its sampling sd with 200 (correlated in
   * groups of 5) values is <= sqrt(2/40) = 0.22, so 1 +- 0.45 */
  for (rep = 0; rep < 40; rep++) {
    vx_status st;
    reduced_data(&rng, &truth, v0, psi, q, dphi, sq, sp, 0.003, 0.01);
    fit = truth;
    st = vx_continuum_fit_reduced(&res, &fit, &d, NULL);
    if (st != VX_OK) continue;
    for (k = 0; k < 5; k++) {
      double z = (res.value[k] - tv[k]) / res.std_error[k];
      z2 += z * z;
      nz++;
    }
  }
  VXT_CHECK(nz == 200, "40 calibration fits converged (%d z-scores)", nz);
  VXT_NEAR(z2 / nz, 1.0, 0.45, "standard errors calibrated: mean z^2 over 40 realisations");

  /* Fig. 9: stress magnitudes at the fitted (q, dphi), xi0, xi1, chi0 free
   * at mu_s = 0.44 (Table III) */
  {
    vx_continuum_model mt = model_of(VX_MODEL_ANISOTROPIC_NONLINEAR), mf;
    vx_continuum_stress_data sd;
    double tvs[3] = {-0.07, -1.19, 1.17};
    reduced_data(&rng, &truth, v0, psi, q, dphi, sq, sp, 0.0, 0.0);
    for (k = 0; k < NRED; k++) {
      double s;
      vx_continuum_stress_magnitude(&s, &mt, q[k], dphi[k]);
      ss[k] = 0.002;
      st_[k] = s + ss[k] * vxt_normal(&rng);
    }
    vx_continuum_stress_data_init(&sd);
    sd.count = NRED;
    sd.q = q;
    sd.dphi = dphi;
    sd.stress = st_;
    sd.stress_sigma = ss;
    mf = mt;
    mf.xi0 = -0.03;
    mf.xi1 = -0.8;
    mf.chi0 = 0.8;
    check_fit("fig9 stress magnitude (xi0, xi1, chi0)", vx_continuum_fit_stress(&res, &mf, &sd, NULL),
              &res, tvs, 1);
    /* Fig. 5B: slope of |Sigma~| against |Q| through the origin */
    {
      vx_continuum_model iso = model_of(VX_MODEL_LINEAR);
      double tvm[1] = {0.44};
      for (k = 0; k < NRED; k++) {
        q[k] = 0.01 + 0.3 * k / NRED;
        st_[k] = 0.44 * q[k] + ss[k] * vxt_normal(&rng);
      }
      sd.dphi = NULL;
      iso.mu_s = 1.0;
      check_fit("fig5B shear modulus (mu_s)", vx_continuum_fit_stress(&res, &iso, &sd, NULL), &res, tvm, 1);
    }
  }

  /* a rank-deficient request: Eq. 13 depends on k1, gamma0, lambda1 only
   * through beta1 and beta3, so the three cannot all be determined */
  {
    vx_continuum_model mt = model_of(VX_MODEL_ANISOTROPIC_NONLINEAR), mf;
    vx_continuum_steady_data sdat;
    vx_continuum_fit_options o;
    double pv[NPSI], pp[NPSI], px[NPSI], py[NPSI];
    int i;
    for (i = 0; i < NPSI; i++) {
      vx_nematic qq;
      mt.psi = M_PI * i / NPSI;
      pv[i] = 0.05;
      pp[i] = mt.psi;
      vx_continuum_steady_state(&qq, &mt, VX_BOX_PURE_SHEAR, pv[i]);
      px[i] = qq.xx + 0.003 * vxt_normal(&rng);
      py[i] = qq.xy + 0.003 * vxt_normal(&rng);
    }
    vx_continuum_steady_data_init(&sdat);
    sdat.mode = VX_BOX_PURE_SHEAR;
    sdat.count = NPSI;
    sdat.v0 = pv;
    sdat.psi = pp;
    sdat.q_xx = px;
    sdat.q_xy = py;
    vx_continuum_fit_options_init(&o);
    o.free_params = VX_PARAM_BIT(VX_PARAM_K1) | VX_PARAM_BIT(VX_PARAM_GAMMA0) |
                    VX_PARAM_BIT(VX_PARAM_LAMBDA1);
    mf = model_of(VX_MODEL_ANISOTROPIC_NONLINEAR);
    VXT_STATUS(vx_continuum_fit_steady(&res, &mf, &sdat, &o), VX_ERR_NUMERIC,
               "rank-deficient fit (k1, gamma0, lambda1 enter through beta1, beta3)");
    VXT_CHECK(strstr(vx_last_error(), "not determined") != NULL, "message: %s", vx_last_error());
    /* the identifiable pair alone is fine */
    o.free_params = VX_PARAM_BIT(VX_PARAM_K1) | VX_PARAM_BIT(VX_PARAM_GAMMA0);
    mf.k1 = 0.1;
    mf.gamma0 = -0.1;
    {
      double tvk[2] = {0.03, -0.23};
      check_fit("Eq. 13 steady pure shear (k1, gamma0)", vx_continuum_fit_steady(&res, &mf, &sdat, &o),
                &res, tvk, 0);
    }
  }
}

/* ---- ACCEPTANCE 4: shapes of Figs. 5A and 7 --------------------------- */

static void test_acceptance4_figures(void)
{
  /* Table II: DeltaLambda/Lambda0, k1, k3 */
  const double tab[6][3] = {{0.20, -0.06, 0.72}, {0.25, -0.04, 1.25}, {0.30, 0.00, 2.10},
                            {0.35, 0.05, 3.90},  {0.40, 0.16, 6.75},  {0.50, 0.61, 14.06}};
  const double grid[9] = {1e-4, 3e-4, 1e-3, 3e-3, 0.006, 0.01, 0.02, 0.035, 0.05};
  double qxy[6][9];
  int r, j;
  printf("# ACCEPTANCE 4: Fig. 5A shapes from Table II (Q_xy^ss vs V~xy, simple shear)\n");
  for (r = 0; r < 6; r++) {
    vx_continuum_model m = nonlinear(tab[r][1], tab[r][2]);
    vx_nematic q;
    vx_status st = VX_OK;
    for (j = 0; j < 9; j++) {
      vx_status sj = vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, grid[j]);
      if (sj != VX_OK) st = sj;
      qxy[r][j] = q.xy;
    }
    VXT_STATUS(st, VX_OK, "Table II steady states on the rate grid");
    printf("     %.2f:", tab[r][0]);
    for (j = 0; j < 9; j++) printf(" %.4f", qxy[r][j]);
    printf("\n");
    for (j = 1; j < 9; j++) {
      VXT_CHECK(qxy[r][j] > qxy[r][j - 1], "%.2f: Q_xy increasing in the rate", tab[r][0]);
      /* shear thinning: Q_xy / v0 (viscosity / mu_s) decreases */
      VXT_CHECK(qxy[r][j] / grid[j] < qxy[r][j - 1] / grid[j - 1], "%.2f: shear thinning", tab[r][0]);
    }
    if (tab[r][1] < 0) {
      /* apparent yield stress: finite intercept sqrt(-k1(2k1+k3))/(sqrt2 k3),
       * reached linearly with the D21b slope -(2/k3 + 1/(2k1)) (twice it
       * bounds the O(v0^2) rest at v0 = 1e-6) */
      double b0 = sqrt(-tab[r][1] * (2 * tab[r][1] + tab[r][2])) / (sqrt(2.0) * tab[r][2]);
      double slope = fabs(2 / tab[r][2] + 1 / (2 * tab[r][1]));
      vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, 1e-6);
      VXT_NEAR(q.xy, b0, 2 * slope * 1e-6, "DeltaLambda/Lambda0 < 0.3: apparent yield, Q_xy(0+) = b0");
      VXT_CHECK(b0 > 0.1, "%.2f: yield intercept %.4f is finite", tab[r][0], b0);
    } else if (tab[r][1] == 0) {
      /* the critical row: no yield, Q_xy ~ v0^(1/3) */
      vx_nematic q2;
      double slope;
      vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, 1e-7);
      vx_continuum_steady_state(&q2, &m, VX_BOX_SIMPLE_SHEAR, 1e-6);
      slope = log(q2.xy / q.xy) / log(10.0);
      VXT_NEAR(slope, 1.0 / 3.0, 0.01, "0.30 (k1 = 0): Q_xy ~ v0^(1/3), no yield");
    } else {
      /* Newtonian at small rate: Q_xy / v0 -> 1/k1 (relative O(v0^2 k3/k1^3)) */
      vx_continuum_steady_state(&q, &m, VX_BOX_SIMPLE_SHEAR, 1e-6);
      VXT_NEAR(q.xy / 1e-6 * tab[r][1], 1.0, 1e-3, "DeltaLambda/Lambda0 > 0.3: Q_xy / v0 -> 1/k1");
    }
  }
  for (r = 1; r < 6; r++)
    for (j = 0; j < 9; j++)
      VXT_CHECK(qxy[r][j] < qxy[r - 1][j], "curves ordered: more noise, less elongation (%.2f, v0 %g)",
                tab[r][0], grid[j]);

  printf("# ACCEPTANCE 4: Fig. 7 shapes from Table III (reduced model, pure shear)\n");
  {
    vx_continuum_reduced red;
    double q0, d0, q, d, qp, dp, chi0, chi90;
    int i;
    vx_continuum_reduced_init(&red);
    vx_continuum_reduced_steady_state(&q0, &d0, &red, 0.0, 0.0);
    vx_continuum_reduced_steady_state(&q, &d, &red, 0.0, 0.05);
    vx_continuum_reduced_steady_state(&qp, &dp, &red, M_PI / 2, 0.05);
    printf("     |q0| = %.4f; V~xx = 0.05: |q|-|q0| = %+.4f (psi 0), %+.4f (psi pi/2)\n", q0, q - q0,
           qp - q0);
    /* "increases by about 0.06 at Psi = 0 ... decreases by about -0.08 at
     * Psi = pi/2" (Sec. IV C): read off a figure, +-0.01 */
    VXT_NEAR(q - q0, 0.06, 0.01, "Fig. 7A: |q|-|q0| at psi = 0, V~xx = 0.05");
    VXT_NEAR(qp - q0, -0.08, 0.01, "Fig. 7A: |q|-|q0| at psi = pi/2, V~xx = 0.05");
    VXT_CHECK(fabs(qp - q0) > fabs(q - q0), "Fig. 7A: not simply a cosine (|drop| > |rise|)");
    vx_continuum_reduced_steady_state(&q, &d, &red, M_PI / 4, 0.05);
    VXT_NEAR(q - q0, 0.0, 1e-15, "Fig. 7A: no change at psi = pi/4");
    for (i = 1; i <= 16; i++) {
      double qa, da, qb, db;
      vx_continuum_reduced_steady_state(&qa, &da, &red, M_PI / 2 * (i - 1) / 16, 0.05);
      vx_continuum_reduced_steady_state(&qb, &db, &red, M_PI / 2 * i / 16, 0.05);
      VXT_CHECK(qb < qa, "Fig. 7A: |q| decreases from psi = 0 to pi/2 (cosine-like)");
    }
    /* Fig. 7B: delta phi ~ sin 2psi: zero at 0, pi/2, extremal near pi/4,
     * 3pi/4, odd about pi/2 */
    vx_continuum_reduced_steady_state(&q, &d, &red, 0.0, 0.05);
    vx_continuum_reduced_steady_state(&qp, &dp, &red, M_PI / 2, 0.05);
    VXT_CHECK(d == 0 && fabs(dp) < 1e-16, "Fig. 7B: delta phi = 0 at psi = 0, pi/2");
    {
      double best = 0, at = 0;
      for (i = 0; i <= 64; i++) {
        double ps = M_PI / 2 * i / 64, qa, da, qb, db;
        vx_continuum_reduced_steady_state(&qa, &da, &red, ps, 0.05);
        vx_continuum_reduced_steady_state(&qb, &db, &red, M_PI - ps, 0.05);
        VXT_CHECK(fabs(da + db) < 1e-15, "Fig. 7B: delta phi(pi - psi) = -delta phi(psi)");
        if (fabs(da) > best) {
          best = fabs(da);
          at = ps;
        }
      }
      printf("     Fig. 7B: max |delta phi| = %.4f rad at psi = %.3f (pi/4 = %.3f)\n", best, at, M_PI / 4);
      /* "near": in the middle half between the zeros at 0 and pi/2 (|q^ss|
       * falls with psi, which moves the extremum of v0 sin 2psi / q past pi/4) */
      VXT_NEAR(at, M_PI / 4, M_PI / 8, "Fig. 7B: largest angle change near psi = pi/4");
      vx_continuum_reduced_steady_state(&q, &d, &red, M_PI / 4, 0.05);
      VXT_CHECK(d < 0, "delta phi(pi/4) = %.4f < 0: q turns towards the stretch axis x", d);
    }
    /* Fig. 7C: susceptibility at V~xx = 0.025 larger in magnitude for
     * psi = pi/2 than psi = 0 */
    vx_continuum_reduced_susceptibility(&chi0, &red, 0.0, 0.025);
    vx_continuum_reduced_susceptibility(&chi90, &red, M_PI / 2, 0.025);
    printf("     Fig. 7C: d|q|/dV at 0.025: %.4f (psi 0), %.4f (psi pi/2)\n", chi0, chi90);
    VXT_CHECK(chi0 > 0 && chi90 < 0 && fabs(chi90) > fabs(chi0),
              "Fig. 7C: more sensitive for psi = pi/2 than psi = 0");
    /* D31 is the derivative of D30a: central difference, h = 1e-5
     * (truncation ~h^2 q''' ~ 1e-9) */
    vx_continuum_reduced_steady_state(&q, &d, &red, 0.3, 0.025 + 1e-5);
    vx_continuum_reduced_steady_state(&qp, &dp, &red, 0.3, 0.025 - 1e-5);
    vx_continuum_reduced_susceptibility(&chi0, &red, 0.3, 0.025);
    VXT_NEAR(chi0, (q - qp) / 2e-5, 1e-8, "Eq. D31 = d(Eq. D30a)/dv0");
  }
}

/* ---- ACCEPTANCE 5: GSL failures provoked through bad input ------------ */

static double nan_rate(double t, void *user)
{
  (void)user;
  return t > 1.0 ? NAN : 0.1;
}

static double smooth_rate(double t, void *user)
{
  (void)user;
  return 0.1 * sin(t);
}

static void test_acceptance5_no_abort(void)
{
  vx_continuum_model m = model_of(VX_MODEL_NONLINEAR);
  vx_continuum_schedule s;
  vx_continuum_integrate_options o;
  vx_nematic q[3];
  double t3[3] = {1.0, 2.0, 3.0}, bad_t[3] = {1.0, 0.5, 2.0};
  vx_continuum_fit_result res;
  vx_continuum_series ser;
  const vx_continuum_series *list[1];
  double ts[2] = {1.0, 2.0}, qs[2] = {0.1, 0.2};
  vx_continuum_reduced red;
  vx_continuum_reduced_data rd;
  vx_continuum_stress_data sd;
  vx_continuum_fit_options fo;

  printf("# ACCEPTANCE 5: bad input that would make GSL call its (aborting) handler\n");
  vx_continuum_schedule_init(&s, VX_BOX_PURE_SHEAR, 0.1, 0.0, HUGE_VAL);
  vx_continuum_integrate_options_init(&o);
  /* gsl_odeiv2_control_init: negative tolerance -> GSL_ERROR */
  o.abs_tolerance = -1e-9;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, &o), VX_ERR_INVALID_ARG,
             "negative tolerance");
  vx_continuum_integrate_options_init(&o);
  o.abs_tolerance = o.rel_tolerance = 0.0;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, &o), VX_ERR_INVALID_ARG,
             "both tolerances 0");
  vx_continuum_integrate_options_init(&o);
  o.initial_step = 0.0; /* odeiv2 driver/evolve: zero or wrong-direction step -> GSL_ERROR */
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, &o), VX_ERR_INVALID_ARG,
             "zero initial step");
  o.initial_step = NAN;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, &o), VX_ERR_INVALID_ARG,
             "NaN initial step");
  vx_continuum_integrate_options_init(&o);
  o.struct_size = 3;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, &o), VX_ERR_INVALID_ARG,
             "options struct_size");
  /* evolve_apply with t1 < t: "integration limits and/or step direction not consistent" */
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, bad_t, 3, NULL), VX_ERR_INVALID_ARG,
             "decreasing output times");
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 5.0, t3, 3, NULL), VX_ERR_INVALID_ARG,
             "output time before t0");
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 0, NULL), VX_ERR_INVALID_ARG,
             "no output times");
  s.t_off = -1.0;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, NULL), VX_ERR_INVALID_ARG,
             "t_off < t_on");
  VXT_STATUS(vx_continuum_schedule_init(&s, VX_BOX_FIXED, 0.1, 0.0, 1.0), VX_ERR_INVALID_ARG,
             "fixed box with a rate");
  /* failures during integration: divergence (k3 < 0 blows up in finite
   * time), a NaN from the user's rate, a step budget, stiffness */
  vx_continuum_schedule_init(&s, VX_BOX_PURE_SHEAR, 0.1, 0.0, HUGE_VAL);
  m.k3 = -1.0;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(1.0, 0), 0.0, t3, 3, NULL), VX_ERR_NUMERIC,
             "finite-time blow-up (k3 < 0)");
  VXT_CHECK(strstr(vx_last_error(), "diverged") != NULL, "message: %s", vx_last_error());
  m = model_of(VX_MODEL_NONLINEAR);
  s.rate_fn = nan_rate;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, NULL), VX_ERR_NUMERIC,
             "rate_fn returns NaN");
  s.rate_fn = smooth_rate;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, NULL), VX_OK, "smooth rate_fn");
  s.rate_fn = NULL;
  vx_continuum_integrate_options_init(&o);
  o.max_steps = 3;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, &o), VX_ERR_NOT_CONVERGED,
             "step budget");
  m.k1 = 1e9;
  o.max_steps = 2000;
  VXT_STATUS(vx_continuum_integrate(q, &m, &s, nem(0, 0), 0.0, t3, 3, &o), VX_ERR_NOT_CONVERGED,
             "stiff model (k1 = 1e9) with an explicit stepper");
  m = model_of(VX_MODEL_NONLINEAR);
  m.k1 = 1e200;
  m.k3 = 1e200;
  VXT_STATUS(vx_continuum_steady_state(&q[0], &m, VX_BOX_SIMPLE_SHEAR, 1e-3), VX_ERR_NUMERIC,
             "overflowing parameters (k1 = k3 = 1e200)");
  m = nonlinear(0.0, 0.0);
  VXT_STATUS(vx_continuum_steady_state(&q[0], &m, VX_BOX_PURE_SHEAR, 0.0), VX_ERR_NO_STABLE_STATE,
             "degenerate: every q is steady (k1 = k3 = 0, v0 = 0)");

  /* multifit_nlinear_alloc with n < p, and n == p (no dof) -> refused first */
  m = model_of(VX_MODEL_NONLINEAR);
  vx_continuum_series_init(&ser);
  vx_continuum_schedule_init(&ser.schedule, VX_BOX_PURE_SHEAR, 0.1, 0.0, HUGE_VAL);
  ser.count = 1;
  ser.t = ts;
  ser.q_xx = qs;
  list[0] = &ser;
  VXT_STATUS(vx_continuum_fit_series(&res, &m, list, 1, NULL), VX_ERR_INVALID_ARG, "1 residual, 2 parameters");
  ser.count = 2;
  VXT_STATUS(vx_continuum_fit_series(&res, &m, list, 1, NULL), VX_ERR_INVALID_ARG, "2 residuals, 2 parameters");
  ser.count = 0;
  VXT_STATUS(vx_continuum_fit_series(&res, &m, list, 1, NULL), VX_ERR_INVALID_ARG, "empty series (vector length 0)");
  list[0] = NULL;
  VXT_STATUS(vx_continuum_fit_series(&res, &m, list, 1, NULL), VX_ERR_INVALID_ARG, "NULL series");
  VXT_STATUS(vx_continuum_fit_series(&res, &m, list, 0, NULL), VX_ERR_INVALID_ARG, "no series");
  vx_continuum_reduced_init(&red);
  vx_continuum_reduced_data_init(&rd);
  rd.count = 2;
  rd.v0 = ts;
  rd.psi = ts;
  rd.q = qs;
  VXT_STATUS(vx_continuum_fit_reduced(&res, &red, &rd, NULL), VX_ERR_INVALID_ARG, "2 residuals, 5 parameters");
  {
    double bad_sig[2] = {0.1, 0.0};
    rd.q_sigma = bad_sig;
    VXT_STATUS(vx_continuum_fit_reduced(&res, &red, &rd, NULL), VX_ERR_INVALID_ARG, "zero uncertainty");
  }
  vx_continuum_stress_data_init(&sd);
  sd.count = 2;
  sd.q = qs;
  {
    double nan_s[2] = {0.1, NAN};
    sd.stress = nan_s;
    VXT_STATUS(vx_continuum_fit_stress(&res, &m, &sd, NULL), VX_ERR_INVALID_ARG, "NaN data");
  }
  vx_continuum_fit_options_init(&fo);
  fo.xtol = 0.0;
  sd.stress = qs;
  VXT_STATUS(vx_continuum_fit_stress(&res, &m, &sd, &fo), VX_ERR_INVALID_ARG, "xtol = 0");
  vx_continuum_fit_options_init(&fo);
  fo.free_params = 1UL << 30;
  VXT_STATUS(vx_continuum_fit_stress(&res, &m, &sd, &fo), VX_ERR_INVALID_ARG, "unknown parameter bit");
  fo.free_params = VX_PARAM_BIT(VX_PARAM_K1);
  VXT_STATUS(vx_continuum_fit_stress(&res, &m, &sd, &fo), VX_ERR_INVALID_ARG,
             "k1 does not enter the stress law");
  /* a singular Jacobian reaching the covariance (gsl_multifit_nlinear_covar):
   * stress data all at q = 0 cannot determine mu_s */
  {
    double zq[3] = {0, 0, 0}, zs[3] = {0.01, -0.01, 0.0};
    sd.count = 3;
    sd.q = zq;
    sd.stress = zs;
    VXT_STATUS(vx_continuum_fit_stress(&res, &m, &sd, NULL), VX_ERR_NUMERIC,
               "mu_s undetermined by data at q = 0 (singular J)");
  }
  /* the library never replaced GSL's handler (gsl_set_error_handler(NULL)
   * restores the default and returns the previous one) */
  VXT_CHECK(gsl_set_error_handler(NULL) == NULL, "GSL's default error handler is still installed");
}

static const vxt_case cases[] = {
    VXT_CASE(test_api),
    VXT_CASE(test_formulas),
    VXT_CASE(test_acceptance1_closed_forms),
    VXT_CASE(test_acceptance1_expansions),
    VXT_CASE(test_roots_complete),
    VXT_CASE(test_acceptance2_stability),
    VXT_CASE(test_fit_series),
    VXT_CASE(test_fit_steady),
    VXT_CASE(test_fit_reduced_and_stress),
    VXT_CASE(test_acceptance4_figures),
    VXT_CASE(test_acceptance5_no_abort),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "continuum", cases, VXT_NCASES(cases));
}
