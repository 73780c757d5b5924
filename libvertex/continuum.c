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

#include <math.h>
#include <stddef.h>
#include <string.h>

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

const char *vx__continuum_kind_name(vx_continuum_kind k)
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
  vx_status st;
  int i;
  if (!m) return vx__fail(VX_ERR_INVALID_ARG, "%s: model is NULL", fn);
  if ((st = vx__struct_size_check(fn, "vx_continuum_model", m->struct_size,
                                   sizeof(vx_continuum_model), 0)) != VX_OK)
    return st;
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
void vx__continuum_imposed(vx_box_mode mode, double v0, double *va, double *vb, double *w)
{
  vx__box_mode_rates(mode, v0, va, vb, w);
}

/* dq/dt = v~ - r - (omega_ik q_kj + omega_jl q_il): paper Eqs. D1, D4. With
 * omega_ij = -omega eps_ij the corotational term is (2 omega b, -2 omega a). */
void vx__continuum_rhs(const vx__cmodel *c, vx_box_mode mode, double v0, double a, double b,
                       double *fa, double *fb)
{
  double va, vb, w, ra, rb;
  vx__continuum_imposed(mode, v0, &va, &vb, &w);
  vx__continuum_r(c, a, b, &ra, &rb);
  *fa = va - ra + 2.0 * w * b;
  *fb = vb - rb - 2.0 * w * a;
}

/* Size of the terms of dq/dt, the scale of its round-off. */
double vx__continuum_rhs_scale(const vx__cmodel *c, vx_box_mode mode, double v0, double a,
                               double b)
{
  double va, vb, w, ra, rb;
  vx__continuum_imposed(mode, v0, &va, &vb, &w);
  vx__continuum_r(c, a, b, &ra, &rb);
  return fabs(va) + fabs(vb) + fabs(ra) + fabs(rb) + 2.0 * fabs(w) * (fabs(a) + fabs(b));
}

/* Stability matrix S = d(dq/dt)/dq (paper Eq. D15 and its analogues). */
void vx__continuum_stability_matrix(const vx__cmodel *c, vx_box_mode mode, double v0, double a,
                                    double b, double S[4])
{
  double va, vb, w, J[4];
  vx__continuum_imposed(mode, v0, &va, &vb, &w);
  vx__continuum_dr(c, a, b, J);
  S[0] = -J[0];
  S[1] = -J[1] + 2.0 * w;
  S[2] = -J[2] - 2.0 * w;
  S[3] = -J[3];
}

/* Eigenvalues of a real 2x2 matrix, larger real part first; a complex
 * pair has im[0] > 0. */
void vx__continuum_eig2(const double S[4], double re[2], double im[2])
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

vx_status vx__continuum_check_q(vx_nematic q, const char *fn, const char *what)
{
  if (!isfinite(q.xx) || !isfinite(q.xy))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: %s = (%g, %g) is not finite", fn, what, q.xx, q.xy);
  return VX_OK;
}

vx_status vx__continuum_check_mode_rate(vx_box_mode mode, double v0, int allow_fixed,
                                        const char *fn)
{
  vx_status st = vx__box_mode_check(mode, allow_fixed, fn, "box mode");
  if (st != VX_OK) return st;
  if (!isfinite(v0)) return vx__fail(VX_ERR_INVALID_ARG, "%s: rate v0 = %g is not finite", fn, v0);
  if (mode == VX_BOX_FIXED && v0 != 0.0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: rate v0 = %g with VX_BOX_FIXED (must be 0)", fn, v0);
  return VX_OK;
}

vx_status vx__continuum_check_common(const vx_continuum_model *m, vx_box_mode mode, double v0,
                                     vx_nematic q, int allow_fixed, const char *fn)
{
  vx_status st = vx__continuum_check_model(m, fn);
  if (st != VX_OK) return st;
  st = vx__continuum_check_mode_rate(mode, v0, allow_fixed, fn);
  if (st != VX_OK) return st;
  return vx__continuum_check_q(q, fn, "q");
}

/* ---- public model functions --------------------------------------- */

vx_status vx__continuum_enter(const void *out, const char *out_name,
                              const vx_continuum_model *model, vx__cmodel *c, const char *fn)
{
  vx_status st;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "%s: %s is NULL", fn, out_name);
  if ((st = vx__continuum_check_model(model, fn)) != VX_OK) return st;
  if (c) vx__continuum_prepare(c, model);
  return VX_OK;
}

/* A public formula of q on one model (f: vx__continuum_r or
 * vx__continuum_sigma) into *out, named out_name in the messages. */
static vx_status vx__continuum_of_q(vx_nematic *out, const char *out_name,
                                    const vx_continuum_model *model, vx_nematic q,
                                    void (*f)(const vx__cmodel *, double, double, double *, double *),
                                    const char *fn)
{
  vx__cmodel c;
  vx_status st = vx__continuum_enter(out, out_name, model, &c, fn);
  if (st == VX_OK) st = vx__continuum_check_q(q, fn, "q");
  if (st != VX_OK) return st;
  f(&c, q.xx, q.xy, &out->xx, &out->xy);
  return VX_OK;
}

vx_status vx_continuum_rearrangement(vx_nematic *r, const vx_continuum_model *model, vx_nematic q)
{
  return vx__continuum_of_q(r, "r", model, q, vx__continuum_r, "vx_continuum_rearrangement");
}

vx_status vx_continuum_stress(vx_nematic *sigma, const vx_continuum_model *model, vx_nematic q)
{
  return vx__continuum_of_q(sigma, "sigma", model, q, vx__continuum_sigma, "vx_continuum_stress");
}

vx_status vx_continuum_stress_magnitude(double *magnitude, const vx_continuum_model *model,
                                        double q, double dphi)
{
  static const char fn[] = "vx_continuum_stress_magnitude";
  vx__cmodel c;
  vx_status st;
  st = vx__continuum_enter(magnitude, "magnitude", model, &c, fn);
  if (st != VX_OK) return st;
  if (!isfinite(q) || q < 0.0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: q = %g must be finite and >= 0", fn, q);
  if (!isfinite(dphi)) return vx__fail(VX_ERR_INVALID_ARG, "%s: dphi = %g is not finite", fn, dphi);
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
  st = vx__continuum_check_common(model, mode, v0, q, 1, fn);
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  vx__continuum_rhs(&c, mode, v0, q.xx, q.xy, &dqdt->xx, &dqdt->xy);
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
  st = vx__continuum_check_common(model, mode, v0, q, 1, fn);
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  vx__continuum_stability_matrix(&c, mode, v0, q.xx, q.xy, M);
  vx__continuum_eig2(M, eig_re, eig_im);
  S->xx = M[0];
  S->xy = M[1];
  S->yx = M[2];
  S->yy = M[3];
  return VX_OK;
}
