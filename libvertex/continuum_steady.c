/* Steady states of the continuum models with their linear stability, the
 * yield stress, the closed-form solutions of the linear model, and the
 * reduced anisotropic model (paper Sec. IV and App. D; docs/continuum.md).
 * Components as in continuum.c: a nematic q is (a, b) = (q_xx, q_xy). */
#include "continuum_internal.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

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
/* |kappa t| below which (1 - e^{-kappa t}) / kappa uses its Taylor series
 * (five terms: relative error < (1e-4)^5 / 720). */
#define VX__SERIES_SWITCH 1e-4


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
  vx__continuum_rhs(c, mode, v0, *a, *b, &fa, &fb);
  norm = hypot(fa, fb);
  for (it = 0; it < VX__NEWTON_MAX_ITER && norm > 0.0; it++) {
    double S[4], det, da, db, na, nb, ga, gb, nn;
    vx__continuum_stability_matrix(c, mode, v0, *a, *b, S);
    det = S[0] * S[3] - S[1] * S[2];
    if (det == 0.0 || !isfinite(det)) break;
    da = (S[3] * fa - S[1] * fb) / det;
    db = (-S[2] * fa + S[0] * fb) / det;
    na = *a - da;
    nb = *b - db;
    vx__continuum_rhs(c, mode, v0, na, nb, &ga, &gb);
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
  vx__continuum_imposed(mode, v0, &va, &vb, &w);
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
  vx__continuum_imposed(mode, v0, &va_l, &vb_l, &w);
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
    scale = vx__continuum_rhs_scale(c, mode, v0, a, b);
    if (!(res <= VX__ROOT_RESIDUAL_TOL * scale)) continue; /* spurious candidate */
    for (j = 0; j < s.count; j++)
      if (hypot(a - s.root[j].q.xx, b - s.root[j].q.xy) <= VX__ROOT_DEDUP_TOL * (1.0 + hypot(a, b)))
        dup = 1;
    if (dup || s.count == VX_CONTINUUM_MAX_ROOTS) continue;
    root = &s.root[s.count++];
    root->q.xx = a;
    root->q.xy = b;
    vx__continuum_stability_matrix(c, mode, v0, a, b, S);
    vx__continuum_eig2(S, root->eig_re, root->eig_im);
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
                      vx__continuum_kind_name(c->m.kind), c->m.k1,
                      mode == VX_BOX_PURE_SHEAR ? "pure shear" : "simple shear", v0);
    return vx__fail(VX_ERR_NO_STABLE_STATE,
                    "%s model (k1 = %g, k3 = %g) at %s rate v0 = %g: none of its %zu steady "
                    "states is linearly stable (largest Re eigenvalue of the first: %g)",
                    vx__continuum_kind_name(c->m.kind), c->m.k1, c->m.k3,
                    mode == VX_BOX_PURE_SHEAR ? "pure shear" : "simple shear", v0, s.count,
                    s.root[0].eig_re[0]);
  }
  *a = s.root[s.selected].q.xx;
  *b = s.root[s.selected].q.xy;
  return VX_OK;
}

/* The start of the public steady-state functions: out given (named
 * out_name), the model valid, a sheared mode and its rate v0; the model
 * then prepared in *c unless c is NULL. */
static vx_status vx__steady_enter(const void *out, const char *out_name,
                                  const vx_continuum_model *model, vx_box_mode mode, double v0,
                                  vx__cmodel *c, const char *fn)
{
  vx_status st = vx__continuum_enter(out, out_name, model, c, fn);
  if (st == VX_OK) st = vx__continuum_check_mode_rate(mode, v0, 0, fn);
  return st;
}

vx_status vx_continuum_steady_states(vx_continuum_roots *states, const vx_continuum_model *model,
                                     vx_box_mode mode, double v0)
{
  static const char fn[] = "vx_continuum_steady_states";
  vx__cmodel c;
  vx_status st = vx__steady_enter(states, "states", model, mode, v0, &c, fn);
  if (st != VX_OK) return st;
  return vx__steady_states(&c, mode, v0, states);
}

vx_status vx_continuum_steady_state(vx_nematic *q, const vx_continuum_model *model,
                                    vx_box_mode mode, double v0)
{
  static const char fn[] = "vx_continuum_steady_state";
  vx__cmodel c;
  double a = 0, b = 0; /* (set on success) */
  vx_status st = vx__steady_enter(q, "q", model, mode, v0, &c, fn);
  if (st != VX_OK) return st;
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
  vx_status st = vx__steady_enter(sigma_y, "sigma_y", model, mode, 0.0, NULL, fn);
  if (st != VX_OK) return st;
  if (model->kind != VX_MODEL_LINEAR && model->kind != VX_MODEL_NONLINEAR)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: defined for the isotropic models, not the %s model",
                    fn, vx__continuum_kind_name(model->kind));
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
  st = vx__continuum_check_common(model, mode, v0, q0, 1, fn);
  if (st != VX_OK) return st;
  if (model->kind != VX_MODEL_LINEAR && model->kind != VX_MODEL_ANISOTROPIC_LINEAR)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: the %s model has no closed-form solution", fn,
                    vx__continuum_kind_name(model->kind));
  if (!isfinite(t) || t < 0.0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: t = %g must be finite and >= 0", fn, t);
  vx__continuum_prepare(&c, model);
  /* dz/dt = F - kappa z with z = q_xx + i q_xy, F = v~ - lambda0 p and
   * kappa = k1 + 2 i w, so z(t) = z0 e^{-kappa t} + F (1 - e^{-kappa t}) / kappa:
   * paper Eqs. D6, D8 (D8a re-derived: its cosine term is 2 v0 cos(2 v0 t),
   * the paper prints v0 cos), D24. */
  vx__continuum_imposed(mode, v0, &va, &vb, &w);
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
  vx_status st = vx__struct_size_check(fn, "vx_continuum_reduced", r->struct_size,
                                       sizeof(vx_continuum_reduced), 0);
  if (st != VX_OK) return st;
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
  st = vx__continuum_enter(reduced, "reduced", model, &c, fn);
  if (st != VX_OK) return st;
  if (model->kind != VX_MODEL_ANISOTROPIC_LINEAR && model->kind != VX_MODEL_ANISOTROPIC_NONLINEAR)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: the %s model has no polarity", fn,
                    vx__continuum_kind_name(model->kind));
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
