/* Continuum models of tissue shear flow: constitutive laws, shear
 * decomposition, steady states with linear stability, yield stress,
 * closed-form linear solutions, the reduced anisotropic model, and time
 * integration with GSL odeiv2 (paper Sec. III C, IV and App. D; equation
 * numbers as counted in the paper's LaTeX source, docs/continuum.md).
 *
 * Components: a nematic q = [[a, b], [b, -a]] is handled as (a, b) =
 * (q_xx, q_xy). The polarity nematic p has (pc, ps) = (cos 2psi, sin 2psi).
 * The "p frame" is the frame rotated by psi, where p = diag(1, -1); a
 * nematic (x, y) has p-frame components (x pc + y ps, -x ps + y pc). */
#include "continuum_internal.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

/* ---- tolerances (all relative, dimensionless) ---------------------- */

/* A refined root must satisfy |dq/dt| <= this times the size of the
 * terms of dq/dt; polynomial roots are accurate to round-off, so this only
 * rejects spurious roots of a near-degenerate polynomial. */
#define VX__ROOT_RESIDUAL_TOL 1e-9
/* Two refined roots closer than this (relative to 1 + |q|) are one root. */
#define VX__ROOT_DEDUP_TOL 1e-9
/* An eigenvalue with |Re| <= this times ||S||_F is marginal, not stable:
 * round-off in S at a refined root is ~1e-16 ||S||, so marginal modes are
 * detected well above it, and genuine decay rates are far larger. */
#define VX__MARGINAL_TOL 1e-9
/* Newton iterations to refine a root of dq/dt = 0 (quadratic convergence
 * from a root accurate to 1e-12 needs 2-3). */
#define VX__NEWTON_MAX_ITER 50
/* Safeguarded Newton-bisection iterations on one monotone bracket
 * (bisection alone halves the bracket: 2100 halvings span the doubles). */
#define VX__POLY_MAX_ITER 2200
/* Polynomial evaluation error bound factor (Horner: ~2 n eps sum |c_i x^i|). */
#define VX__POLY_EVAL_ERR (16.0 * DBL_EPSILON)
/* A bracket narrower than this relative to its end points holds the root
 * to the last bits. */
#define VX__POLY_BRACKET_EPS (4.0 * DBL_EPSILON)
/* |kappa t| below which (1 - e^{-kappa t}) / kappa uses its Taylor series
 * (five terms: relative error < (1e-4)^5 / 720). */
#define VX__SERIES_SWITCH 1e-4

/* ---- parameter table ---------------------------------------------- */

#define VX__L VX__KIND_BIT(VX_MODEL_LINEAR)
#define VX__N VX__KIND_BIT(VX_MODEL_NONLINEAR)
#define VX__AL VX__KIND_BIT(VX_MODEL_ANISOTROPIC_LINEAR)
#define VX__AN VX__KIND_BIT(VX_MODEL_ANISOTROPIC_NONLINEAR)
#define VX__MODEL_FIELD(f) offsetof(vx_continuum_model, f), 0
#define VX__REDUCED_FIELD(f) offsetof(vx_continuum_reduced, f), 1

const vx__param_info vx__continuum_params[VX_PARAM_COUNT] = {
  {"mu_s", VX__MODEL_FIELD(mu_s), VX__KINDS_ALL, 1},
  {"k1", VX__MODEL_FIELD(k1), VX__KINDS_ALL, 0},
  {"k3", VX__MODEL_FIELD(k3), VX__N, 0},
  {"psi", VX__MODEL_FIELD(psi), VX__AL | VX__AN, 0},
  {"lambda0", VX__MODEL_FIELD(lambda0), VX__AL | VX__AN, 0},
  {"zeta", VX__MODEL_FIELD(zeta), VX__AL, 1},
  {"k2", VX__MODEL_FIELD(k2), VX__AN, 0},
  {"gamma0", VX__MODEL_FIELD(gamma0), VX__AN, 0},
  {"gamma1", VX__MODEL_FIELD(gamma1), VX__AN, 0},
  {"delta0", VX__MODEL_FIELD(delta0), VX__AN, 0},
  {"lambda1", VX__MODEL_FIELD(lambda1), VX__AN, 0},
  {"lambda2", VX__MODEL_FIELD(lambda2), VX__AN, 0},
  {"lambda3", VX__MODEL_FIELD(lambda3), VX__AN, 0},
  {"lambda5", VX__MODEL_FIELD(lambda5), VX__AN, 0},
  {"xi0", VX__MODEL_FIELD(xi0), VX__AN, 1},
  {"xi1", VX__MODEL_FIELD(xi1), VX__AN, 1},
  {"chi0", VX__MODEL_FIELD(chi0), VX__AN, 1},
  {"beta1", VX__REDUCED_FIELD(beta1), 0, 0},
  {"beta2", VX__REDUCED_FIELD(beta2), 0, 0},
  {"beta3", VX__REDUCED_FIELD(beta3), 0, 0},
  {"beta4", VX__REDUCED_FIELD(beta4), 0, 0},
};

const char *vx_continuum_param_name(vx_continuum_param param)
{
  if ((int)param < 0 || (int)param >= VX_PARAM_COUNT) return "unknown";
  return vx__continuum_params[param].name;
}

static const char *vx__kind_name(vx_continuum_kind k)
{
  switch (k) {
  case VX_MODEL_LINEAR: return "linear";
  case VX_MODEL_NONLINEAR: return "nonlinear";
  case VX_MODEL_ANISOTROPIC_LINEAR: return "anisotropic linear";
  case VX_MODEL_ANISOTROPIC_NONLINEAR: return "anisotropic nonlinear";
  }
  return "unknown";
}

/* ---- models ------------------------------------------------------- */

vx_status vx_continuum_model_init(vx_continuum_model *model, vx_continuum_kind kind)
{
  vx_continuum_model m;
  if (!model) return vx__fail(VX_ERR_INVALID_ARG, "vx_continuum_model_init: model is NULL");
  memset(&m, 0, sizeof m);
  m.struct_size = sizeof m;
  m.kind = kind;
  switch (kind) {
  case VX_MODEL_LINEAR: /* paper Fig. 4 fit */
    m.mu_s = 0.47;
    m.k1 = 0.40;
    break;
  case VX_MODEL_NONLINEAR: /* paper Fig. 6 fit */
    m.mu_s = 0.47;
    m.k1 = 0.32;
    m.k3 = 4.72;
    break;
  case VX_MODEL_ANISOTROPIC_LINEAR: /* illustrative: the paper fits no linear anisotropic model */
    m.mu_s = 0.44;
    m.k1 = 0.40;
    m.lambda0 = -0.08;
    m.zeta = -0.07;
    break;
  case VX_MODEL_ANISOTROPIC_NONLINEAR:
    /* Eq. D29 inverted with lambda1 = delta0 = lambda2 = lambda3 = lambda5 = 0
     * onto Table III: k1 = (beta1 + beta3)/2, gamma0 = (beta1 - beta3)/2,
     * k2 = (beta2/2 + beta4)/2, gamma1 = (beta2/2 - beta4)/2. */
    m.mu_s = 0.44;
    m.k1 = 0.03;
    m.gamma0 = -0.23;
    m.k2 = 1.505;
    m.gamma1 = -0.095;
    m.lambda0 = -0.08;
    m.xi0 = -0.07;
    m.xi1 = -1.19;
    m.chi0 = 1.17;
    break;
  default:
    return vx__fail(VX_ERR_INVALID_ARG, "vx_continuum_model_init: unknown model kind %d", (int)kind);
  }
  *model = m;
  return VX_OK;
}

vx_status vx__continuum_check_model(const vx_continuum_model *m, const char *fn)
{
  int i;
  if (!m) return vx__fail(VX_ERR_INVALID_ARG, "%s: model is NULL", fn);
  if (m->struct_size < sizeof(vx_continuum_model))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: vx_continuum_model.struct_size is %zu, expected %zu: call "
                    "vx_continuum_model_init()",
                    fn, m->struct_size, sizeof(vx_continuum_model));
  if ((int)m->kind < VX_MODEL_LINEAR || (int)m->kind > VX_MODEL_ANISOTROPIC_NONLINEAR)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: unknown model kind %d", fn, (int)m->kind);
  for (i = 0; i < VX_PARAM_COUNT; i++) {
    const vx__param_info *pi = &vx__continuum_params[i];
    double v;
    if (pi->in_reduced) continue;
    memcpy(&v, (const char *)m + pi->offset, sizeof v);
    if (!isfinite(v))
      return vx__fail(VX_ERR_INVALID_ARG, "%s: model.%s = %g is not finite", fn, pi->name, v);
  }
  return VX_OK;
}

void vx__continuum_prepare(vx__cmodel *c, const vx_continuum_model *m)
{
  memset(c, 0, sizeof *c);
  c->m = *m;
  if (m->kind == VX_MODEL_ANISOTROPIC_LINEAR || m->kind == VX_MODEL_ANISOTROPIC_NONLINEAR) {
    c->pc = cos(2.0 * m->psi);
    c->ps = sin(2.0 * m->psi);
  }
  if (m->kind == VX_MODEL_ANISOTROPIC_NONLINEAR) {
    /* paper Eq. D29, and the one combination of Eq. 13 it drops (the
     * coefficient of q_xy'^2 in r_xx', second order in delta phi) */
    c->beta1 = m->k1 + m->gamma0 + m->lambda1;
    c->beta2 = 2.0 * (m->k2 + m->gamma1 + m->delta0 + m->lambda2 + m->lambda3 + m->lambda5);
    c->beta3 = m->k1 - m->gamma0;
    c->beta4 = m->k2 - m->gamma1 - 2.0 * m->delta0;
    c->beta5 = m->lambda2 - m->lambda3 - m->delta0;
  } else if (m->kind == VX_MODEL_ANISOTROPIC_LINEAR) {
    c->beta1 = m->k1;
    c->beta3 = m->k1;
  }
}

/* 2x2 matrices, row-major [xx xy; yx yy], for the tensor products of Eq. 13. */
typedef struct vx__mat2 {
  double xx, xy, yx, yy;
} vx__mat2;

static vx__mat2 vx__mat_mul(vx__mat2 A, vx__mat2 B)
{
  vx__mat2 C;
  C.xx = A.xx * B.xx + A.xy * B.yx;
  C.xy = A.xx * B.xy + A.xy * B.yy;
  C.yx = A.yx * B.xx + A.yy * B.yx;
  C.yy = A.yx * B.xy + A.yy * B.yy;
  return C;
}

static vx__mat2 vx__nem_mat(double a, double b)
{
  vx__mat2 M;
  M.xx = a;
  M.xy = b;
  M.yx = b;
  M.yy = -a;
  return M;
}

static double vx__mat_trace(vx__mat2 A) { return A.xx + A.yy; }

/* Rate of rearrangements r(q): paper Eq. 7 / D5 (linear), D10a (nonlinear,
 * App. D form), D23a (anisotropic linear), Eq. 13 = D27 (anisotropic
 * nonlinear, evaluated literally as a tensor expression). */
void vx__continuum_r(const vx__cmodel *c, double a, double b, double *ra, double *rb)
{
  const vx_continuum_model *m = &c->m;
  switch (m->kind) {
  case VX_MODEL_LINEAR:
    *ra = m->k1 * a;
    *rb = m->k1 * b;
    return;
  case VX_MODEL_NONLINEAR: {
    double g = m->k1 + 2.0 * m->k3 * (a * a + b * b); /* k1 + k3 Tr[q.q] */
    *ra = g * a;
    *rb = g * b;
    return;
  }
  case VX_MODEL_ANISOTROPIC_LINEAR:
    *ra = m->k1 * a + m->lambda0 * c->pc;
    *rb = m->k1 * b + m->lambda0 * c->ps;
    return;
  case VX_MODEL_ANISOTROPIC_NONLINEAR: {
    vx__mat2 P = vx__nem_mat(c->pc, c->ps), Q = vx__nem_mat(a, b);
    vx__mat2 PQP = vx__mat_mul(vx__mat_mul(P, Q), P);
    vx__mat2 PQPQP = vx__mat_mul(vx__mat_mul(PQP, Q), P);
    double tPQ = vx__mat_trace(vx__mat_mul(P, Q));
    double tQQ = vx__mat_trace(vx__mat_mul(Q, Q));
    double tPQPQ = vx__mat_trace(vx__mat_mul(PQP, Q));
    double cq = m->k1 + 0.5 * m->k2 * tPQ;
    double cpqp = m->gamma0 + 0.5 * m->gamma1 * tPQ;
    double cp = m->lambda0 + 0.5 * m->lambda1 * tPQ + 0.5 * m->lambda2 * tQQ +
                0.5 * m->lambda3 * tPQPQ + 0.25 * m->lambda5 * tPQ * tPQ;
    /* symmetric traceless by construction; read it off symmetrised */
    *ra = cq * a + cpqp * 0.5 * (PQP.xx - PQP.yy) + m->delta0 * 0.5 * (PQPQP.xx - PQPQP.yy) +
          cp * c->pc;
    *rb = cq * b + cpqp * 0.5 * (PQP.xy + PQP.yx) + m->delta0 * 0.5 * (PQPQP.xy + PQPQP.yx) +
          cp * c->ps;
    return;
  }
  }
  *ra = 0.0;
  *rb = 0.0;
}

/* d r / d q in the lab frame, row-major (d r_a/da, d r_a/db, d r_b/da, d r_b/db). */
static void vx__continuum_dr(const vx__cmodel *c, double a, double b, double J[4])
{
  const vx_continuum_model *m = &c->m;
  switch (m->kind) {
  case VX_MODEL_LINEAR:
  case VX_MODEL_ANISOTROPIC_LINEAR:
    J[0] = m->k1;
    J[1] = 0.0;
    J[2] = 0.0;
    J[3] = m->k1;
    return;
  case VX_MODEL_NONLINEAR: {
    double g = m->k1 + 2.0 * m->k3 * (a * a + b * b);
    J[0] = g + 4.0 * m->k3 * a * a;
    J[1] = 4.0 * m->k3 * a * b;
    J[2] = J[1];
    J[3] = g + 4.0 * m->k3 * b * b;
    return;
  }
  case VX_MODEL_ANISOTROPIC_NONLINEAR: {
    /* In the p frame Eq. 13 is r' = (lambda0 + beta1 a' + beta2 a'^2/2 +
     * beta5 b'^2, b' (beta3 + beta4 a')) (docs/continuum.md); rotate its
     * Jacobian back: J = R J' R^T with R = [[pc, -ps], [ps, pc]]. */
    double pc = c->pc, ps = c->ps;
    double ap = a * pc + b * ps, bp = -a * ps + b * pc;
    double j00 = c->beta1 + c->beta2 * ap, j01 = 2.0 * c->beta5 * bp;
    double j10 = c->beta4 * bp, j11 = c->beta3 + c->beta4 * ap;
    /* T = R J' */
    double t00 = pc * j00 - ps * j10, t01 = pc * j01 - ps * j11;
    double t10 = ps * j00 + pc * j10, t11 = ps * j01 + pc * j11;
    J[0] = t00 * pc - t01 * ps;
    J[1] = t00 * ps + t01 * pc;
    J[2] = t10 * pc - t11 * ps;
    J[3] = t10 * ps + t11 * pc;
    return;
  }
  }
  J[0] = J[1] = J[2] = J[3] = 0.0;
}

/* Shear stress: paper Eq. 6 / D10b (isotropic), D23b, and D34 with the
 * xi1/2 convention that makes it consistent with its magnitude Eq. D35. */
void vx__continuum_sigma(const vx__cmodel *c, double a, double b, double *sa, double *sb)
{
  const vx_continuum_model *m = &c->m;
  *sa = m->mu_s * a;
  *sb = m->mu_s * b;
  if (m->kind == VX_MODEL_ANISOTROPIC_LINEAR) {
    *sa += m->zeta * c->pc;
    *sb += m->zeta * c->ps;
  } else if (m->kind == VX_MODEL_ANISOTROPIC_NONLINEAR) {
    vx__mat2 P = vx__nem_mat(c->pc, c->ps), Q = vx__nem_mat(a, b);
    vx__mat2 PQP = vx__mat_mul(vx__mat_mul(P, Q), P);
    double tPQ = vx__mat_trace(vx__mat_mul(P, Q));
    double cp = m->xi0 + 0.5 * m->xi1 * tPQ;
    *sa += cp * c->pc + m->chi0 * 0.5 * (PQP.xx - PQP.yy);
    *sb += cp * c->ps + m->chi0 * 0.5 * (PQP.xy + PQP.yx);
  }
}

/* |sigma~| of an elongation of norm q at angle psi + dphi: paper Eq. D35
 * (D33 for the linear anisotropic law, xi0 = zeta, xi1 = chi0 = 0). */
double vx__continuum_sigma_magnitude(const vx__cmodel *c, double q, double dphi)
{
  const vx_continuum_model *m = &c->m;
  double mu = m->mu_s, xi0 = 0.0, xi1 = 0.0, chi0 = 0.0, s2;
  if (m->kind == VX_MODEL_LINEAR || m->kind == VX_MODEL_NONLINEAR) return fabs(mu) * q;
  if (m->kind == VX_MODEL_ANISOTROPIC_LINEAR) {
    xi0 = m->zeta;
  } else {
    xi0 = m->xi0;
    xi1 = m->xi1;
    chi0 = m->chi0;
  }
  s2 = xi0 * xi0 + (mu * mu + mu * xi1 + 0.5 * xi1 * xi1 + xi1 * chi0 + chi0 * chi0) * q * q +
       2.0 * xi0 * (mu + xi1 + chi0) * q * cos(2.0 * dphi) +
       0.5 * q * q * (2.0 * mu + xi1) * (xi1 + 2.0 * chi0) * cos(4.0 * dphi);
  /* a sum of squares (Eq. D34 squared); clamp round-off below zero */
  return sqrt(s2 > 0.0 ? s2 : 0.0);
}

/* Imposed shear rate tensor and vorticity: paper Eq. D2 (pure shear:
 * v~ = diag(v0, -v0), omega = 0) and D3 (simple shear: v~_xy = v0,
 * omega = -v0). w is -omega. */
static void vx__imposed(vx_box_mode mode, double v0, double *va, double *vb, double *w)
{
  *va = *vb = *w = 0.0;
  if (mode == VX_BOX_PURE_SHEAR) {
    *va = v0;
  } else if (mode == VX_BOX_SIMPLE_SHEAR) {
    *vb = v0;
    *w = v0;
  }
}

/* dq/dt = v~ - r - (omega_ik q_kj + omega_jl q_il): paper Eqs. D1, D4. With
 * omega_ij = -omega eps_ij the corotational term is (2 omega b, -2 omega a). */
static void vx__rhs(const vx__cmodel *c, vx_box_mode mode, double v0, double a, double b,
                    double *fa, double *fb)
{
  double va, vb, w, ra, rb;
  vx__imposed(mode, v0, &va, &vb, &w);
  vx__continuum_r(c, a, b, &ra, &rb);
  *fa = va - ra + 2.0 * w * b;
  *fb = vb - rb - 2.0 * w * a;
}

/* Size of the terms of dq/dt, the scale of its round-off. */
static double vx__rhs_scale(const vx__cmodel *c, vx_box_mode mode, double v0, double a, double b)
{
  double va, vb, w, ra, rb;
  vx__imposed(mode, v0, &va, &vb, &w);
  vx__continuum_r(c, a, b, &ra, &rb);
  return fabs(va) + fabs(vb) + fabs(ra) + fabs(rb) + 2.0 * fabs(w) * (fabs(a) + fabs(b));
}

/* Stability matrix S = d(dq/dt)/dq (paper Eq. D15 and its analogues). */
static void vx__stability_matrix(const vx__cmodel *c, vx_box_mode mode, double v0, double a,
                                 double b, double S[4])
{
  double va, vb, w, J[4];
  vx__imposed(mode, v0, &va, &vb, &w);
  vx__continuum_dr(c, a, b, J);
  S[0] = -J[0];
  S[1] = -J[1] + 2.0 * w;
  S[2] = -J[2] - 2.0 * w;
  S[3] = -J[3];
}

/* Eigenvalues of a real 2x2 matrix, larger real part first; a complex
 * pair has im[0] > 0. */
static void vx__eig2(const double S[4], double re[2], double im[2])
{
  double half_tr = 0.5 * (S[0] + S[3]);
  double hd = 0.5 * (S[0] - S[3]);
  double disc = hd * hd + S[1] * S[2]; /* (tr/2)^2 - det without cancellation in the diagonal */
  if (disc >= 0.0) {
    double r = sqrt(disc);
    re[0] = half_tr + r;
    re[1] = half_tr - r;
    im[0] = im[1] = 0.0;
  } else {
    double r = sqrt(-disc);
    re[0] = re[1] = half_tr;
    im[0] = r;
    im[1] = -r;
  }
}

/* ---- validation of the common arguments --------------------------- */

static vx_status vx__check_q(vx_nematic q, const char *fn, const char *what)
{
  if (!isfinite(q.xx) || !isfinite(q.xy))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: %s = (%g, %g) is not finite", fn, what, q.xx, q.xy);
  return VX_OK;
}

static vx_status vx__check_mode_rate(vx_box_mode mode, double v0, int allow_fixed, const char *fn)
{
  vx_status st = vx__box_mode_check(mode, allow_fixed, fn, "box mode");
  if (st != VX_OK) return st;
  if (!isfinite(v0)) return vx__fail(VX_ERR_INVALID_ARG, "%s: rate v0 = %g is not finite", fn, v0);
  if (mode == VX_BOX_FIXED && v0 != 0.0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: rate v0 = %g with VX_BOX_FIXED (must be 0)", fn, v0);
  return VX_OK;
}

static vx_status vx__check_common(const vx_continuum_model *m, vx_box_mode mode, double v0,
                                  vx_nematic q, int allow_fixed, const char *fn)
{
  vx_status st = vx__continuum_check_model(m, fn);
  if (st != VX_OK) return st;
  st = vx__check_mode_rate(mode, v0, allow_fixed, fn);
  if (st != VX_OK) return st;
  return vx__check_q(q, fn, "q");
}

/* ---- public model functions --------------------------------------- */

vx_status vx_continuum_rearrangement(vx_nematic *r, const vx_continuum_model *model, vx_nematic q)
{
  static const char fn[] = "vx_continuum_rearrangement";
  vx__cmodel c;
  vx_status st;
  if (!r) return vx__fail(VX_ERR_INVALID_ARG, "%s: r is NULL", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__check_q(q, fn, "q");
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  vx__continuum_r(&c, q.xx, q.xy, &r->xx, &r->xy);
  return VX_OK;
}

vx_status vx_continuum_stress(vx_nematic *sigma, const vx_continuum_model *model, vx_nematic q)
{
  static const char fn[] = "vx_continuum_stress";
  vx__cmodel c;
  vx_status st;
  if (!sigma) return vx__fail(VX_ERR_INVALID_ARG, "%s: sigma is NULL", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__check_q(q, fn, "q");
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  vx__continuum_sigma(&c, q.xx, q.xy, &sigma->xx, &sigma->xy);
  return VX_OK;
}

vx_status vx_continuum_stress_magnitude(double *magnitude, const vx_continuum_model *model,
                                        double q, double dphi)
{
  static const char fn[] = "vx_continuum_stress_magnitude";
  vx__cmodel c;
  vx_status st;
  if (!magnitude) return vx__fail(VX_ERR_INVALID_ARG, "%s: magnitude is NULL", fn);
  st = vx__continuum_check_model(model, fn);
  if (st != VX_OK) return st;
  if (!isfinite(q) || q < 0.0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: q = %g must be finite and >= 0", fn, q);
  if (!isfinite(dphi)) return vx__fail(VX_ERR_INVALID_ARG, "%s: dphi = %g is not finite", fn, dphi);
  vx__continuum_prepare(&c, model);
  *magnitude = vx__continuum_sigma_magnitude(&c, q, dphi);
  return VX_OK;
}

vx_status vx_continuum_rate(vx_nematic *dqdt, const vx_continuum_model *model, vx_box_mode mode,
                            double v0, vx_nematic q)
{
  static const char fn[] = "vx_continuum_rate";
  vx__cmodel c;
  vx_status st;
  if (!dqdt) return vx__fail(VX_ERR_INVALID_ARG, "%s: dqdt is NULL", fn);
  st = vx__check_common(model, mode, v0, q, 1, fn);
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  vx__rhs(&c, mode, v0, q.xx, q.xy, &dqdt->xx, &dqdt->xy);
  return VX_OK;
}

vx_status vx_continuum_stability(vx_tensor *S, double eig_re[2], double eig_im[2],
                                 const vx_continuum_model *model, vx_box_mode mode, double v0,
                                 vx_nematic q)
{
  static const char fn[] = "vx_continuum_stability";
  vx__cmodel c;
  double M[4];
  vx_status st;
  if (!S || !eig_re || !eig_im)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: S, eig_re and eig_im must not be NULL", fn);
  st = vx__check_common(model, mode, v0, q, 1, fn);
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  vx__stability_matrix(&c, mode, v0, q.xx, q.xy, M);
  vx__eig2(M, eig_re, eig_im);
  S->xx = M[0];
  S->xy = M[1];
  S->yx = M[2];
  S->yy = M[3];
  return VX_OK;
}

/* ---- real roots of polynomials up to degree 4 --------------------- */

static double vx__poly_eval(const double *c, int n, double x, double *dp, double *err)
{
  double p = c[n], d = 0.0, e = fabs(c[n]);
  int i;
  for (i = n - 1; i >= 0; i--) {
    d = d * x + p;
    p = p * x + c[i];
    e = e * fabs(x) + fabs(c[i]);
  }
  if (dp) *dp = d;
  if (err) *err = VX__POLY_EVAL_ERR * (double)(n + 1) * e;
  return p;
}

/* The root in (lo, hi) of a polynomial monotone there with
 * sign(p(lo)) != sign(p(hi)): Newton steps kept inside the bracket,
 * bisection otherwise. */
static double vx__poly_bracketed(const double *c, int n, double lo, double hi, double plo)
{
  double x = 0.5 * (lo + hi);
  int it;
  for (it = 0; it < VX__POLY_MAX_ITER; it++) {
    double d, p = vx__poly_eval(c, n, x, &d, NULL), xn;
    if (p == 0.0) return x;
    if ((p < 0.0) == (plo < 0.0))
      lo = x;
    else
      hi = x;
    /* Newton from x; bisection when it leaves the bracket (or d = 0) */
    xn = (d != 0.0) ? x - p / d : 0.5 * (lo + hi);
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
    if (xn == x || hi - lo <= VX__POLY_BRACKET_EPS * fmax(fabs(lo), fabs(hi))) return xn;
    x = xn;
  }
  return x;
}

/* Real roots of sum_{i<=n} c[i] x^i, n <= 4, ascending, each multiple root
 * once. Returns the count, or -1 if the polynomial is identically zero.
 * Recursive: the roots lie one per monotone interval between the critical
 * points (the roots of p'), inside the Cauchy bound; a critical point where
 * |p| is within its evaluation error is a (double) root. */
static int vx__poly_roots(const double *c_in, int n, double *roots)
{
  double c[5], d[4] = {0.0, 0.0, 0.0, 0.0}, crit[3], x[5], B = 0.0;
  int i, nc, nx = 0, count = 0;
  for (i = 0; i <= n; i++) c[i] = c_in[i];
  for (;;) {
    while (n > 0 && c[n] == 0.0) n--;
    if (n == 0) return c[0] == 0.0 ? -1 : 0;
    /* a leading coefficient below every other by more than the double
     * range carries only roots beyond it: drop it */
    for (i = 0, B = 0.0; i < n; i++) B = fmax(B, fabs(c[i] / c[n]));
    if (isfinite(B)) break;
    c[n] = 0.0;
  }
  if (n == 1) {
    roots[0] = -c[0] / c[1];
    return 1;
  }
  for (i = 0; i < n; i++) d[i] = (double)(i + 1) * c[i + 1];
  nc = vx__poly_roots(d, n - 1, crit);
  if (nc < 0) nc = 0; /* cannot happen: the leading coefficient of p' is n c[n] != 0 */
  B += 1.0; /* Cauchy bound: every root has |x| < B; so do the critical points (Gauss-Lucas) */
  x[nx++] = -B;
  for (i = 0; i < nc; i++) x[nx++] = crit[i];
  x[nx++] = B;
  {
    double p[5], e[5];
    int zero[5];
    for (i = 0; i < nx; i++) {
      p[i] = vx__poly_eval(c, n, x[i], NULL, &e[i]);
      zero[i] = (i > 0 && i < nx - 1) && fabs(p[i]) <= e[i];
    }
    for (i = 0; i < nx; i++) {
      if (zero[i]) {
        if (count == 0 || roots[count - 1] != x[i]) roots[count++] = x[i];
      }
      if (i + 1 < nx && !zero[i] && !zero[i + 1] && x[i + 1] > x[i] &&
          ((p[i] < 0.0) != (p[i + 1] < 0.0)))
        roots[count++] = vx__poly_bracketed(c, n, x[i], x[i + 1], p[i]);
    }
  }
  return count;
}

/* c = a * b for polynomials of degree na, nb (coefficients ascending). */
static void vx__poly_mul(const double *a, int na, const double *b, int nb, double *c)
{
  int i, j;
  for (i = 0; i <= na + nb; i++) c[i] = 0.0;
  for (i = 0; i <= na; i++)
    for (j = 0; j <= nb; j++) c[i + j] += a[i] * b[j];
}

/* ---- steady states -------------------------------------------------- */

/* Candidate roots before refinement (two quartics and one extra point). */
typedef struct vx__roots {
  size_t n;
  double a[12], b[12];
} vx__roots;

static void vx__roots_add(vx__roots *r, double a, double b)
{
  if (r->n < sizeof r->a / sizeof r->a[0]) {
    r->a[r->n] = a;
    r->b[r->n] = b;
    r->n++;
  }
}

/* Newton's method on dq/dt = 0 from (a, b), keeping only steps that reduce
 * |dq/dt|; returns |dq/dt| at the end. */
static double vx__refine(const vx__cmodel *c, vx_box_mode mode, double v0, double *a, double *b)
{
  double fa, fb, norm;
  int it;
  vx__rhs(c, mode, v0, *a, *b, &fa, &fb);
  norm = hypot(fa, fb);
  for (it = 0; it < VX__NEWTON_MAX_ITER && norm > 0.0; it++) {
    double S[4], det, da, db, na, nb, ga, gb, nn;
    vx__stability_matrix(c, mode, v0, *a, *b, S);
    det = S[0] * S[3] - S[1] * S[2];
    if (det == 0.0 || !isfinite(det)) break;
    da = (S[3] * fa - S[1] * fb) / det;
    db = (-S[2] * fa + S[0] * fb) / det;
    na = *a - da;
    nb = *b - db;
    vx__rhs(c, mode, v0, na, nb, &ga, &gb);
    nn = hypot(ga, gb);
    if (!(nn < norm)) break;
    *a = na;
    *b = nb;
    fa = ga;
    fb = gb;
    norm = nn;
  }
  return norm;
}

/* Isotropic nonlinear model at v0 = 0: the rotation of q is an exact zero
 * mode (r is isotropic); S = -g 1 - 4 k3 q q^T has the rotational
 * eigenvalue -g and the radial one -g - 4 k3 |q|^2. */
static int vx__neutral_rotation_stable(const vx__cmodel *c, double v0, double a, double b,
                                       double tol)
{
  double n2 = a * a + b * b, g, radial;
  if (c->m.kind != VX_MODEL_NONLINEAR || v0 != 0.0 || n2 == 0.0) return 0;
  g = c->m.k1 + 2.0 * c->m.k3 * n2;
  radial = -g - 4.0 * c->m.k3 * n2;
  return fabs(g) <= tol && radial < -tol;
}

/* Linear kinds: the unique steady state solves (k1 + 2 i w) z = F with
 * z = q_xx + i q_xy, F = v~ - lambda0 p (complex notation). Components:
 * paper Eqs. D7 (pure shear), D9 (simple shear), D25 (anisotropic, pure
 * shear), D26 (anisotropic, simple shear: q_xx = (2 v0 (v0 - lambda0 sin 2psi)
 * - k1 lambda0 cos 2psi) / (k1^2 + 4 v0^2); the paper prints 2 lambda0 in
 * the first bracket, which does not solve dq/dt = 0). */
static vx_status vx__linear_steady(const vx__cmodel *c, vx_box_mode mode, double v0, vx__roots *r)
{
  double va, vb, w, fa, fb, k1 = c->m.k1, den;
  double lam = (c->m.kind == VX_MODEL_ANISOTROPIC_LINEAR) ? c->m.lambda0 : 0.0;
  vx__imposed(mode, v0, &va, &vb, &w);
  fa = va - lam * c->pc;
  fb = vb - lam * c->ps;
  den = k1 * k1 + 4.0 * w * w;
  if (den == 0.0) {
    if (fa == 0.0 && fb == 0.0)
      return vx__fail(VX_ERR_NO_STABLE_STATE,
                      "linear model with k1 = 0 at v0 = 0: every q is a steady state (none is "
                      "isolated or stable)");
    return VX_OK; /* k1 = 0 under pure shear: q grows without bound, no steady state */
  }
  vx__roots_add(r, (k1 * fa + 2.0 * w * fb) / den, (k1 * fb - 2.0 * w * fa) / den);
  return VX_OK;
}

/* Nonlinear isotropic model. Pure shear (and v0 = 0): q_xy = 0 and q_xx is a
 * real root of the cubic f = 2 k3 q^3 + k1 q - v0 (paper Eq. D11; Eq. D12 is
 * its Cardano form for k1 > 0). Simple shear: with z = q_xx + i q_xy the
 * steady state solves (g + 2 i v0) z = i v0, g = k1 + 2 k3 |z|^2, so
 * s = |z|^2 is a real root of s (k1 + 2 k3 s)^2 + 4 v0^2 s - v0^2 = 0 and
 * q_xx = 2 s, q_xy = g s / v0 (every branch of Eq. D19). */
static vx_status vx__nonlinear_steady(const vx__cmodel *c, vx_box_mode mode, double v0,
                                      vx__roots *r)
{
  double k1 = c->m.k1, k3 = c->m.k3, x[4];
  int n, i;
  if (!isfinite(4.0 * k3 * k3) || !isfinite(k1 * k1 + 4.0 * v0 * v0) || !isfinite(4.0 * k1 * k3))
    return vx__fail(VX_ERR_NUMERIC, "nonlinear model (k1 = %g, k3 = %g): the steady-state cubic overflows",
                    k1, k3);
  if (mode == VX_BOX_PURE_SHEAR || v0 == 0.0) {
    double f[4];
    f[0] = -v0;
    f[1] = k1;
    f[2] = 0.0;
    f[3] = 2.0 * k3;
    n = vx__poly_roots(f, 3, x);
    if (n < 0)
      return vx__fail(VX_ERR_NO_STABLE_STATE,
                      "nonlinear model with k1 = k3 = 0 at v0 = 0: every q is a steady state");
    for (i = 0; i < n; i++) vx__roots_add(r, x[i], 0.0);
    return VX_OK;
  } else {
    double p[4];
    p[0] = -v0 * v0;
    p[1] = k1 * k1 + 4.0 * v0 * v0;
    p[2] = 4.0 * k1 * k3;
    p[3] = 4.0 * k3 * k3;
    n = vx__poly_roots(p, 3, x);
    for (i = 0; i < n; i++) {
      double s = x[i];
      if (s <= 0.0) continue; /* p(s) <= -v0^2 < 0 for s <= 0: round-off only */
      vx__roots_add(r, 2.0 * s, (k1 + 2.0 * k3 * s) * s / v0);
    }
    return VX_OK;
  }
}

/* Nonlinear anisotropic model (Eq. 13). In the p frame r' = (lambda0 +
 * beta1 a + beta2 a^2 / 2 + beta5 b^2, b (beta3 + beta4 a)) exactly. With
 * the imposed rate (Va, Vb) in the p frame and w = -omega, dq/dt = 0 reads
 *   E1: b (beta3 + beta4 a) + 2 w a - Vb = 0          (bilinear)
 *   E2: Va + 2 w b - lambda0 - beta1 a - beta2 a^2/2 - beta5 b^2 = 0.
 * E1 gives b = (Vb - 2 w a) / d(a), d = beta3 + beta4 a, or
 * a = (Vb - beta3 b) / e(b), e = beta4 b + 2 w; either substituted into
 * E2 (times d^2 or e^2) leaves a quartic. A root is missed by an
 * elimination only where its divisor vanishes, so the roots of both are
 * collected (plus the one point where both divisors vanish) and the
 * refinement keeps the true ones. */
static vx_status vx__aniso_steady(const vx__cmodel *c, vx_box_mode mode, double v0, vx__roots *r)
{
  double va_l, vb_l, w, va, vb, pc = c->pc, ps = c->ps, x[4];
  double A[3], D[2], N[2], D2[3], AD2[5], ND[3], N2[3], qa[5];
  double B[3], E[2], M[2], E2[3], BE2[5], ME[3], M2[3], qb[5];
  int na, nb, i;
  vx__imposed(mode, v0, &va_l, &vb_l, &w);
  va = va_l * pc + vb_l * ps;
  vb = -va_l * ps + vb_l * pc;
  /* quartic in a: (Va - lambda0 - beta1 a - beta2 a^2/2) d^2 + 2 w (Vb - 2 w a) d
   *               - beta5 (Vb - 2 w a)^2 */
  A[0] = va - c->m.lambda0;
  A[1] = -c->beta1;
  A[2] = -0.5 * c->beta2;
  D[0] = c->beta3;
  D[1] = c->beta4;
  N[0] = vb;
  N[1] = -2.0 * w;
  vx__poly_mul(D, 1, D, 1, D2);
  vx__poly_mul(A, 2, D2, 2, AD2);
  vx__poly_mul(N, 1, D, 1, ND);
  vx__poly_mul(N, 1, N, 1, N2);
  for (i = 0; i <= 4; i++) qa[i] = AD2[i];
  for (i = 0; i <= 2; i++) qa[i] += 2.0 * w * ND[i] - c->beta5 * N2[i];
  /* quartic in b: (Va - lambda0 + 2 w b - beta5 b^2) e^2 - beta1 (Vb - beta3 b) e
   *               - (beta2/2) (Vb - beta3 b)^2 */
  B[0] = va - c->m.lambda0;
  B[1] = 2.0 * w;
  B[2] = -c->beta5;
  E[0] = 2.0 * w;
  E[1] = c->beta4;
  M[0] = vb;
  M[1] = -c->beta3;
  vx__poly_mul(E, 1, E, 1, E2);
  vx__poly_mul(B, 2, E2, 2, BE2);
  vx__poly_mul(M, 1, E, 1, ME);
  vx__poly_mul(M, 1, M, 1, M2);
  for (i = 0; i <= 4; i++) qb[i] = BE2[i];
  for (i = 0; i <= 2; i++) qb[i] += -c->beta1 * ME[i] - 0.5 * c->beta2 * M2[i];
  for (i = 0; i <= 4; i++)
    if (!isfinite(qa[i]) || !isfinite(qb[i]))
      return vx__fail(VX_ERR_NUMERIC,
                      "anisotropic nonlinear model at v0 = %g: the steady-state quartic overflows", v0);
  na = vx__poly_roots(qa, 4, x);
  if (na < 0)
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "anisotropic nonlinear model: the steady states form a continuum (beta3 = "
                    "beta4 = 0 and no imposed rotation of q)");
  for (i = 0; i < na; i++) {
    double a = x[i], d = c->beta3 + c->beta4 * a, b;
    if (d == 0.0) continue;
    b = (vb - 2.0 * w * a) / d;
    vx__roots_add(r, a * pc - b * ps, a * ps + b * pc);
  }
  nb = vx__poly_roots(qb, 4, x);
  if (nb < 0)
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "anisotropic nonlinear model: the steady states form a continuum");
  for (i = 0; i < nb; i++) {
    double b = x[i], e = c->beta4 * b + 2.0 * w, a;
    if (e == 0.0) continue;
    a = (vb - c->beta3 * b) / e;
    vx__roots_add(r, a * pc - b * ps, a * ps + b * pc);
  }
  if (c->beta4 != 0.0) {
    double a = -c->beta3 / c->beta4, b = -2.0 * w / c->beta4;
    vx__roots_add(r, a * pc - b * ps, a * ps + b * pc);
  }
  return VX_OK;
}

static vx_status vx__steady_states(const vx__cmodel *c, vx_box_mode mode, double v0,
                                   vx_continuum_roots *out)
{
  vx__roots cand;
  vx_continuum_roots s;
  vx_status st;
  size_t i, j;
  cand.n = 0;
  switch (c->m.kind) {
  case VX_MODEL_LINEAR:
  case VX_MODEL_ANISOTROPIC_LINEAR: st = vx__linear_steady(c, mode, v0, &cand); break;
  case VX_MODEL_NONLINEAR: st = vx__nonlinear_steady(c, mode, v0, &cand); break;
  default: st = vx__aniso_steady(c, mode, v0, &cand); break;
  }
  if (st != VX_OK) return st;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  for (i = 0; i < cand.n; i++) {
    double a = cand.a[i], b = cand.b[i], res, scale, S[4], snorm, tol;
    vx_continuum_root *root;
    int dup = 0;
    if (!isfinite(a) || !isfinite(b)) continue; /* a candidate from a vanishing divisor */
    res = vx__refine(c, mode, v0, &a, &b);
    scale = vx__rhs_scale(c, mode, v0, a, b);
    if (!(res <= VX__ROOT_RESIDUAL_TOL * scale)) continue; /* spurious candidate */
    for (j = 0; j < s.count; j++)
      if (hypot(a - s.root[j].q.xx, b - s.root[j].q.xy) <= VX__ROOT_DEDUP_TOL * (1.0 + hypot(a, b)))
        dup = 1;
    if (dup || s.count == VX_CONTINUUM_MAX_ROOTS) continue;
    root = &s.root[s.count++];
    root->q.xx = a;
    root->q.xy = b;
    vx__stability_matrix(c, mode, v0, a, b, S);
    vx__eig2(S, root->eig_re, root->eig_im);
    snorm = sqrt(S[0] * S[0] + S[1] * S[1] + S[2] * S[2] + S[3] * S[3]);
    tol = VX__MARGINAL_TOL * snorm;
    root->stable = root->eig_re[0] < -tol || vx__neutral_rotation_stable(c, v0, a, b, tol);
  }
  s.selected = s.count;
  for (i = 0; i < s.count; i++) {
    const vx_continuum_root *ri = &s.root[i];
    if (!ri->stable) continue;
    s.n_stable++;
    if (s.selected == s.count) {
      s.selected = i;
    } else {
      const vx_continuum_root *rs = &s.root[s.selected];
      double ni = hypot(ri->q.xx, ri->q.xy), ns = hypot(rs->q.xx, rs->q.xy);
      double tie = VX__ROOT_DEDUP_TOL * (1.0 + ns);
      if (ni < ns - tie || (fabs(ni - ns) <= tie && (ri->q.xx > rs->q.xx ||
                                                     (ri->q.xx == rs->q.xx && ri->q.xy > rs->q.xy))))
        s.selected = i;
    }
  }
  *out = s;
  return VX_OK;
}

vx_status vx__continuum_steady_state(const vx__cmodel *c, vx_box_mode mode, double v0, double *a,
                                     double *b)
{
  vx_continuum_roots s;
  vx_status st = vx__steady_states(c, mode, v0, &s);
  if (st != VX_OK) return st;
  if (s.n_stable == 0) {
    if (s.count == 0)
      return vx__fail(VX_ERR_NO_STABLE_STATE,
                      "%s model (k1 = %g) at %s rate v0 = %g has no steady state",
                      vx__kind_name(c->m.kind), c->m.k1,
                      mode == VX_BOX_PURE_SHEAR ? "pure shear" : "simple shear", v0);
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "%s model (k1 = %g, k3 = %g) at %s rate v0 = %g: none of its %zu steady "
                    "states is linearly stable (largest Re eigenvalue of the first: %g)",
                    vx__kind_name(c->m.kind), c->m.k1, c->m.k3,
                    mode == VX_BOX_PURE_SHEAR ? "pure shear" : "simple shear", v0, s.count,
                    s.root[0].eig_re[0]);
  }
  *a = s.root[s.selected].q.xx;
  *b = s.root[s.selected].q.xy;
  return VX_OK;
}

vx_status vx_continuum_steady_states(vx_continuum_roots *states, const vx_continuum_model *model,
                                     vx_box_mode mode, double v0)
{
  static const char fn[] = "vx_continuum_steady_states";
  vx__cmodel c;
  vx_status st;
  if (!states) return vx__fail(VX_ERR_INVALID_ARG, "%s: states is NULL", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__check_mode_rate(mode, v0, 0, fn);
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  return vx__steady_states(&c, mode, v0, states);
}

vx_status vx_continuum_steady_state(vx_nematic *q, const vx_continuum_model *model,
                                    vx_box_mode mode, double v0)
{
  static const char fn[] = "vx_continuum_steady_state";
  vx__cmodel c;
  double a, b;
  vx_status st;
  if (!q) return vx__fail(VX_ERR_INVALID_ARG, "%s: q is NULL", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__check_mode_rate(mode, v0, 0, fn);
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  st = vx__continuum_steady_state(&c, mode, v0, &a, &b);
  if (st != VX_OK) return st;
  q->xx = a;
  q->xy = b;
  return VX_OK;
}

vx_status vx_continuum_yield_stress(vx_nematic *sigma_y, const vx_continuum_model *model,
                                    vx_box_mode mode)
{
  static const char fn[] = "vx_continuum_yield_stress";
  double k1, k3, mu;
  vx_status st;
  if (!sigma_y) return vx__fail(VX_ERR_INVALID_ARG, "%s: sigma_y is NULL", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__check_mode_rate(mode, 0.0, 0, fn);
  if (st != VX_OK) return st;
  if (model->kind != VX_MODEL_LINEAR && model->kind != VX_MODEL_NONLINEAR)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: defined for the isotropic models, not the %s model",
                    fn, vx__kind_name(model->kind));
  k1 = model->k1;
  k3 = model->kind == VX_MODEL_NONLINEAR ? model->k3 : 0.0;
  mu = model->mu_s;
  if (k1 > 0.0 || (k1 == 0.0 && k3 > 0.0)) { /* the stable branch starts at q = 0 */
    sigma_y->xx = 0.0;
    sigma_y->xy = 0.0;
    return VX_OK;
  }
  if (k3 <= 0.0)
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "%s: k1 = %g, k3 = %g: no stable steady state as v0 -> 0", fn, k1, k3);
  if (mode == VX_BOX_PURE_SHEAR) {
    sigma_y->xx = mu * sqrt(-k1 / (2.0 * k3)); /* paper Eq. D17 */
    sigma_y->xy = 0.0;
    return VX_OK;
  }
  if (k3 < -2.0 * k1)
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "%s: simple shear with k1 = %g < 0 and k3 = %g < -2 k1: no stable steady "
                    "state as v0 -> 0 (paper App. D)",
                    fn, k1, k3);
  /* paper Eq. D21 at v0 = 0; the xy part is sigma^y_xy after Eq. 9 */
  sigma_y->xx = mu * (-k1 / k3);
  sigma_y->xy = mu * sqrt(-k1 * (2.0 * k1 + k3)) / (sqrt(2.0) * k3);
  return VX_OK;
}

/* (1 - e^{-kappa t}) / kappa for complex kappa = (kr, ki). */
static void vx__phi1(double kr, double ki, double t, double er, double ei, double *gr, double *gi)
{
  double mod2 = kr * kr + ki * ki;
  if (sqrt(mod2) * t > VX__SERIES_SWITCH) {
    double nr = 1.0 - er, ni = -ei; /* (1 - E) conj(kappa) / |kappa|^2 */
    *gr = (nr * kr + ni * ki) / mod2;
    *gi = (ni * kr - nr * ki) / mod2;
  } else {
    /* t sum_{n>=0} (-kappa t)^n / (n+1)! */
    double xr = -kr * t, xi = -ki * t, tr = 1.0, ti = 0.0, sr = 1.0, si = 0.0;
    int k;
    for (k = 1; k <= 5; k++) {
      double nr = (tr * xr - ti * xi) / (double)(k + 1), ni = (tr * xi + ti * xr) / (double)(k + 1);
      tr = nr;
      ti = ni;
      sr += tr;
      si += ti;
    }
    *gr = t * sr;
    *gi = t * si;
  }
}

vx_status vx_continuum_linear_solution(vx_nematic *q, const vx_continuum_model *model,
                                       vx_box_mode mode, double v0, vx_nematic q0, double t)
{
  static const char fn[] = "vx_continuum_linear_solution";
  vx__cmodel c;
  double va, vb, w, lam, fa, fb, k1, er, ei, gr, gi, decay, za, zb;
  vx_status st;
  if (!q) return vx__fail(VX_ERR_INVALID_ARG, "%s: q is NULL", fn);
  st = vx__check_common(model, mode, v0, q0, 1, fn);
  if (st != VX_OK) return st;
  if (model->kind != VX_MODEL_LINEAR && model->kind != VX_MODEL_ANISOTROPIC_LINEAR)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: the %s model has no closed-form solution", fn,
                    vx__kind_name(model->kind));
  if (!isfinite(t) || t < 0.0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: t = %g must be finite and >= 0", fn, t);
  vx__continuum_prepare(&c, model);
  /* dz/dt = F - kappa z with z = q_xx + i q_xy, F = v~ - lambda0 p and
   * kappa = k1 + 2 i w, so z(t) = z0 e^{-kappa t} + F (1 - e^{-kappa t}) / kappa:
   * paper Eqs. D6, D8 (D8a re-derived: its cosine term is 2 v0 cos(2 v0 t),
   * the paper prints v0 cos), D24. */
  vx__imposed(mode, v0, &va, &vb, &w);
  lam = model->kind == VX_MODEL_ANISOTROPIC_LINEAR ? model->lambda0 : 0.0;
  fa = va - lam * c.pc;
  fb = vb - lam * c.ps;
  k1 = model->k1;
  decay = exp(-k1 * t);
  er = decay * cos(2.0 * w * t);
  ei = -decay * sin(2.0 * w * t);
  vx__phi1(k1, 2.0 * w, t, er, ei, &gr, &gi);
  za = q0.xx * er - q0.xy * ei + fa * gr - fb * gi;
  zb = q0.xx * ei + q0.xy * er + fa * gi + fb * gr;
  if (!isfinite(za) || !isfinite(zb))
    return vx__fail(VX_ERR_NUMERIC, "%s: q(t = %g) overflows (k1 = %g)", fn, t, k1);
  q->xx = za;
  q->xy = zb;
  return VX_OK;
}

/* ---- reduced anisotropic model (Eqs. D28-D31) ---------------------- */

void vx_continuum_reduced_init(vx_continuum_reduced *reduced)
{
  if (!reduced) return;
  reduced->struct_size = sizeof *reduced;
  reduced->beta1 = -0.20; /* paper Table III */
  reduced->beta2 = 2.82;
  reduced->beta3 = 0.26;
  reduced->beta4 = 1.60;
  reduced->lambda0 = -0.08;
}

vx_status vx__continuum_check_reduced(const vx_continuum_reduced *r, const char *fn)
{
  if (!r) return vx__fail(VX_ERR_INVALID_ARG, "%s: reduced is NULL", fn);
  if (r->struct_size < sizeof(vx_continuum_reduced))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: vx_continuum_reduced.struct_size is %zu, expected %zu: call "
                    "vx_continuum_reduced_init()",
                    fn, r->struct_size, sizeof(vx_continuum_reduced));
  if (!isfinite(r->beta1) || !isfinite(r->beta2) || !isfinite(r->beta3) || !isfinite(r->beta4) ||
      !isfinite(r->lambda0))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: reduced parameters (beta1 %g, beta2 %g, beta3 %g, beta4 %g, lambda0 %g) "
                    "must be finite",
                    fn, r->beta1, r->beta2, r->beta3, r->beta4, r->lambda0);
  return VX_OK;
}

vx_status vx_continuum_reduce(vx_continuum_reduced *reduced, const vx_continuum_model *model)
{
  static const char fn[] = "vx_continuum_reduce";
  vx__cmodel c;
  vx_status st;
  if (!reduced) return vx__fail(VX_ERR_INVALID_ARG, "%s: reduced is NULL", fn);
  st = vx__continuum_check_model(model, fn);
  if (st != VX_OK) return st;
  if (model->kind != VX_MODEL_ANISOTROPIC_LINEAR && model->kind != VX_MODEL_ANISOTROPIC_NONLINEAR)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: the %s model has no polarity", fn,
                    vx__kind_name(model->kind));
  vx__continuum_prepare(&c, model);
  reduced->struct_size = sizeof *reduced;
  reduced->beta1 = c.beta1;
  reduced->beta2 = c.beta2;
  reduced->beta3 = c.beta3;
  reduced->beta4 = c.beta4;
  reduced->lambda0 = model->lambda0;
  return VX_OK;
}

/* Paper Eq. D30. To first order in delta phi, dq/dt = v~ - r^(1) with
 * r^(1) = g p + 2 delta phi h eps p (Eq. D28) and v~ = v0 (cos 2psi p -
 * sin 2psi eps p) gives g(q) = v0 cos 2psi (D30a: the root with
 * g'(q) = sqrt(disc) > 0, the stable one) and 2 delta phi h(q) =
 * -v0 sin 2psi, h = q (beta3 + beta4 q): D30b with the sign that solves it
 * (the paper prints +). The angle mode decays at rate beta3 + beta4 q. */
vx_status vx__continuum_reduced_ss(const vx_continuum_reduced *r, double psi, double v0, double *q,
                                   double *dphi, double *sqrt_disc)
{
  double c2 = cos(2.0 * psi), s2 = sin(2.0 * psi);
  double x = v0 * c2 - r->lambda0;
  double disc = r->beta1 * r->beta1 + 2.0 * r->beta2 * x, sd, qs, h;
  if (!(disc > 0.0))
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "reduced anisotropic model at v0 = %g, psi = %g: beta1^2 + 2 beta2 (v0 cos 2psi "
                    "- lambda0) = %g <= 0, no stable root",
                    v0, psi, disc);
  sd = sqrt(disc);
  if (r->beta1 > 0.0)
    qs = 2.0 * x / (r->beta1 + sd); /* same root, no cancellation */
  else if (r->beta2 != 0.0)
    qs = (-r->beta1 + sd) / r->beta2;
  else
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "reduced anisotropic model: beta2 = 0 and beta1 = %g <= 0, no stable root",
                    r->beta1);
  if (!(qs > 0.0) || !isfinite(qs))
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "reduced anisotropic model at v0 = %g, psi = %g: q^ss = %g is not > 0 (the "
                    "elongation is not along the polarity axis; the delta phi expansion does not "
                    "apply)",
                    v0, psi, qs);
  h = r->beta3 + r->beta4 * qs;
  if (!(h > 0.0))
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "reduced anisotropic model at v0 = %g, psi = %g: beta3 + beta4 q^ss = %g <= 0, "
                    "the angle of q is unstable",
                    v0, psi, h);
  *q = qs;
  *dphi = -v0 * s2 / (2.0 * qs * h);
  if (sqrt_disc) *sqrt_disc = sd;
  return VX_OK;
}

static vx_status vx__check_reduced_args(const vx_continuum_reduced *r, double psi, double v0,
                                        const char *fn)
{
  vx_status st = vx__continuum_check_reduced(r, fn);
  if (st != VX_OK) return st;
  if (!isfinite(psi) || !isfinite(v0))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: psi = %g and v0 = %g must be finite", fn, psi, v0);
  return VX_OK;
}

vx_status vx_continuum_reduced_steady_state(double *q, double *dphi,
                                            const vx_continuum_reduced *reduced, double psi,
                                            double v0)
{
  static const char fn[] = "vx_continuum_reduced_steady_state";
  double qs, ds;
  vx_status st;
  if (!q || !dphi) return vx__fail(VX_ERR_INVALID_ARG, "%s: q and dphi must not be NULL", fn);
  st = vx__check_reduced_args(reduced, psi, v0, fn);
  if (st != VX_OK) return st;
  st = vx__continuum_reduced_ss(reduced, psi, v0, &qs, &ds, NULL);
  if (st != VX_OK) return st;
  *q = qs;
  *dphi = ds;
  return VX_OK;
}

vx_status vx_continuum_reduced_susceptibility(double *dq_dv, const vx_continuum_reduced *reduced,
                                              double psi, double v0)
{
  static const char fn[] = "vx_continuum_reduced_susceptibility";
  double qs, ds, sd;
  vx_status st;
  if (!dq_dv) return vx__fail(VX_ERR_INVALID_ARG, "%s: dq_dv is NULL", fn);
  st = vx__check_reduced_args(reduced, psi, v0, fn);
  if (st != VX_OK) return st;
  st = vx__continuum_reduced_ss(reduced, psi, v0, &qs, &ds, &sd);
  if (st != VX_OK) return st;
  *dq_dv = cos(2.0 * psi) / sd; /* paper Eq. D31 */
  return VX_OK;
}

/* ---- time integration (GSL odeiv2) --------------------------------- */

vx_status vx_continuum_schedule_init(vx_continuum_schedule *schedule, vx_box_mode mode, double rate,
                                double t_on, double t_off)
{
  vx_continuum_schedule s;
  vx_status st;
  if (!schedule) return vx__fail(VX_ERR_INVALID_ARG, "vx_continuum_schedule_init: schedule is NULL");
  s.mode = mode;
  s.rate = rate;
  s.t_on = t_on;
  s.t_off = t_off;
  s.rate_fn = NULL;
  s.user = NULL;
  st = vx__continuum_check_schedule(&s, "vx_continuum_schedule_init");
  if (st != VX_OK) return st;
  *schedule = s;
  return VX_OK;
}

vx_status vx__continuum_check_schedule(const vx_continuum_schedule *s, const char *fn)
{
  vx_status st;
  if (!s) return vx__fail(VX_ERR_INVALID_ARG, "%s: schedule is NULL", fn);
  if ((st = vx__box_mode_check(s->mode, 1, fn, "schedule mode")) != VX_OK) return st;
  if (s->mode == VX_BOX_FIXED && s->rate_fn)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: a rate_fn with VX_BOX_FIXED (no rate to impose)", fn);
  if (s->rate_fn) return VX_OK;
  if (!isfinite(s->rate))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: schedule rate %g is not finite", fn, s->rate);
  if (s->mode == VX_BOX_FIXED && s->rate != 0.0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: schedule rate %g with VX_BOX_FIXED (must be 0)", fn,
                    s->rate);
  if (isnan(s->t_on) || isnan(s->t_off) || s->t_off < s->t_on)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: schedule times t_on = %g, t_off = %g (need t_on <= t_off)",
                    fn, s->t_on, s->t_off);
  return VX_OK;
}

void vx_continuum_integrate_options_init(vx_continuum_integrate_options *opts)
{
  if (!opts) return;
  opts->struct_size = sizeof *opts;
  opts->abs_tolerance = 1e-12;
  opts->rel_tolerance = 1e-12;
  opts->initial_step = 1e-3;
  opts->max_steps = 10000000;
  opts->max_norm = 1e6;
}

vx_status vx__continuum_check_integrate_options(const vx_continuum_integrate_options *o, const char *fn)
{
  if (o->struct_size < sizeof(vx_continuum_integrate_options))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: vx_continuum_integrate_options.struct_size is %zu, expected %zu: call "
                    "vx_continuum_integrate_options_init()",
                    fn, o->struct_size, sizeof(vx_continuum_integrate_options));
  /* GSL's control and driver constructors call the error handler on
   * negative tolerances and a zero initial step: reject them here. */
  if (!isfinite(o->abs_tolerance) || !isfinite(o->rel_tolerance) || o->abs_tolerance < 0.0 ||
      o->rel_tolerance < 0.0 || !(o->abs_tolerance + o->rel_tolerance > 0.0))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: tolerances abs = %g, rel = %g must be finite, >= 0 and not both 0", fn,
                    o->abs_tolerance, o->rel_tolerance);
  if (!isfinite(o->initial_step) || !(o->initial_step > 0.0))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: initial_step = %g must be finite and > 0", fn,
                    o->initial_step);
  if (o->max_steps < 1) return vx__fail(VX_ERR_INVALID_ARG, "%s: max_steps must be >= 1", fn);
  if (!isfinite(o->max_norm) || !(o->max_norm > 0.0))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: max_norm = %g must be finite and > 0", fn, o->max_norm);
  return VX_OK;
}

typedef struct vx__ode_ctx {
  const vx__cmodel *c;
  vx_box_mode mode;
  double rate; /* rate of the current segment of an on/off schedule */
  vx_continuum_rate_fn fn;
  void *user;
  double max_norm;
  int failure; /* 1: rate_fn not finite, 2: q not finite or too large */
  double fail_t, fail_value;
} vx__ode_ctx;

/* Right-hand side for odeiv2. A non-finite user rate cannot be cured by a
 * smaller step: GSL_EBADFUNC makes odeiv2 return at once. A stage state out
 * of range (|q| > max_norm, or overflow) may be an over-long trial step of
 * a stiff or fast problem: GSL_EDOM makes odeiv2 retry with half the step,
 * and return GSL_EDOM only once the step reaches machine precision (a
 * genuine divergence). */
static int vx__ode_rhs(double t, const double y[], double dydt[], void *params)
{
  vx__ode_ctx *ctx = (vx__ode_ctx *)params;
  double v = ctx->fn ? ctx->fn(t, ctx->user) : ctx->rate, n;
  if (!isfinite(v)) {
    ctx->failure = 1;
    ctx->fail_t = t;
    ctx->fail_value = v;
    return GSL_EBADFUNC;
  }
  n = hypot(y[0], y[1]);
  if (!(n <= ctx->max_norm)) {
    ctx->failure = 2;
    ctx->fail_t = t;
    ctx->fail_value = n;
    return GSL_EDOM;
  }
  vx__rhs(ctx->c, ctx->mode, ctx->mode == VX_BOX_FIXED ? 0.0 : v, y[0], y[1], &dydt[0], &dydt[1]);
  if (!isfinite(dydt[0]) || !isfinite(dydt[1])) {
    ctx->failure = 2;
    ctx->fail_t = t;
    ctx->fail_value = n;
    return GSL_EDOM;
  }
  return GSL_SUCCESS;
}

/* Rate of the on/off schedule on the segment starting at t. */
static double vx__segment_rate(const vx_continuum_schedule *s, double t)
{
  return (t >= s->t_on && t < s->t_off) ? s->rate : 0.0;
}

/* First breakpoint of the on/off schedule strictly after t (or HUGE_VAL). */
static double vx__next_breakpoint(const vx_continuum_schedule *s, double t)
{
  if (s->rate_fn) return HUGE_VAL;
  if (isfinite(s->t_on) && s->t_on > t) return s->t_on;
  if (isfinite(s->t_off) && s->t_off > t) return s->t_off;
  return HUGE_VAL;
}

vx_status vx__continuum_integrate(vx_nematic *q_out, const vx__cmodel *c,
                                  const vx_continuum_schedule *s, vx_nematic q0, double t0,
                                  const double *times, size_t count,
                                  const vx_continuum_integrate_options *o)
{
  gsl_odeiv2_system sys;
  gsl_odeiv2_step *step = NULL;
  gsl_odeiv2_control *ctl = NULL;
  gsl_odeiv2_evolve *ev = NULL;
  vx__ode_ctx ctx;
  double y[2], t = t0, h = o->initial_step;
  size_t i, steps = 0;
  vx_status st = VX_OK;

  ctx.c = c;
  ctx.mode = s->mode;
  ctx.rate = 0.0;
  ctx.fn = s->rate_fn;
  ctx.user = s->user;
  ctx.max_norm = o->max_norm;
  ctx.failure = 0;
  ctx.fail_t = ctx.fail_value = 0.0;
  sys.function = vx__ode_rhs;
  sys.jacobian = NULL; /* explicit stepper */
  sys.dimension = 2;
  sys.params = &ctx;

  step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 2);
  ctl = gsl_odeiv2_control_y_new(o->abs_tolerance, o->rel_tolerance);
  ev = gsl_odeiv2_evolve_alloc(2);
  if (!step || !ctl || !ev) {
    st = vx__fail(VX_ERR_NOMEM, "vx_continuum_integrate: GSL odeiv2 allocation failed");
    goto done;
  }
  y[0] = q0.xx;
  y[1] = q0.xy;
  for (i = 0; i < count; i++) {
    double target = times[i];
    while (t < target) {
      double bp = vx__next_breakpoint(s, t);
      double seg_end = bp < target ? bp : target;
      ctx.rate = vx__segment_rate(s, t);
      while (t < seg_end) {
        int gs;
        if (steps >= o->max_steps) {
          st = vx__fail(VX_ERR_NOT_CONVERGED,
                        "vx_continuum_integrate: max_steps = %zu exhausted at t = %.9g of %.9g "
                        "(step %.3g; stiff model?)",
                        o->max_steps, t, times[count - 1], h);
          goto done;
        }
        /* t < seg_end and h > 0: the directions agree, as odeiv2 requires */
        ctx.failure = 0;
        gs = gsl_odeiv2_evolve_apply(ev, ctl, step, &sys, &t, seg_end, &h, y);
        steps++;
        if (gs == GSL_SUCCESS && !(hypot(y[0], y[1]) <= o->max_norm)) {
          ctx.failure = 2;
          ctx.fail_t = t;
          ctx.fail_value = hypot(y[0], y[1]);
          gs = GSL_EDOM;
        }
        if (gs != GSL_SUCCESS) {
          if (ctx.failure == 1)
            st = vx__fail(VX_ERR_NUMERIC,
                          "vx_continuum_integrate: rate_fn returned %g at t = %.9g", ctx.fail_value,
                          ctx.fail_t);
          else if (ctx.failure == 2)
            st = vx__fail(VX_ERR_NUMERIC,
                          "vx_continuum_integrate: q diverged (|q| = %g, max_norm %g) at t = %.9g",
                          ctx.fail_value, o->max_norm, ctx.fail_t);
          else
            st = vx__fail(VX_ERR_NUMERIC, "vx_continuum_integrate: GSL odeiv2 failed at t = %.9g: %s",
                          t, gsl_strerror(gs));
          goto done;
        }
      }
      if (seg_end == bp) {
        /* the rate jumps: restart the stepper so no derivative from the
         * previous segment is reused */
        gsl_odeiv2_evolve_reset(ev);
        gsl_odeiv2_step_reset(step);
      }
    }
    q_out[i].xx = y[0];
    q_out[i].xy = y[1];
  }
done:
  if (ev) gsl_odeiv2_evolve_free(ev);
  if (ctl) gsl_odeiv2_control_free(ctl);
  if (step) gsl_odeiv2_step_free(step);
  return st;
}

vx_status vx_continuum_integrate(vx_nematic *q_out, const vx_continuum_model *model,
                                 const vx_continuum_schedule *schedule, vx_nematic q0, double t0,
                                 const double *times, size_t count,
                                 const vx_continuum_integrate_options *opts)
{
  static const char fn[] = "vx_continuum_integrate";
  vx_continuum_integrate_options o;
  vx__cmodel c;
  vx_status st;
  size_t i;
  if (!q_out || !times) return vx__fail(VX_ERR_INVALID_ARG, "%s: q_out and times must not be NULL", fn);
  if (count < 1) return vx__fail(VX_ERR_INVALID_ARG, "%s: count must be >= 1", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__continuum_check_schedule(schedule, fn);
  if (st == VX_OK) st = vx__check_q(q0, fn, "q0");
  if (st != VX_OK) return st;
  if (!isfinite(t0)) return vx__fail(VX_ERR_INVALID_ARG, "%s: t0 = %g is not finite", fn, t0);
  for (i = 0; i < count; i++) {
    double prev = i ? times[i - 1] : t0;
    if (!isfinite(times[i]) || times[i] < prev)
      return vx__fail(VX_ERR_INVALID_ARG,
                      "%s: times[%zu] = %g must be finite and >= %g (non-decreasing, >= t0)", fn, i,
                      times[i], prev);
  }
  if (opts) {
    if (opts->struct_size < sizeof(vx_continuum_integrate_options))
      return vx__continuum_check_integrate_options(opts, fn);
    o = *opts;
  } else {
    vx_continuum_integrate_options_init(&o);
  }
  st = vx__continuum_check_integrate_options(&o, fn);
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  return vx__continuum_integrate(q_out, &c, schedule, q0, t0, times, count, &o);
}
