/* The continuous terms of the shear decomposition over one interval
 * (docs/triangles.md sections 4, 6.1, 7b, 7c): per-triangle rates along
 * the linear path between two states of one triangulation, and their
 * patch averages by the Gauss scheme (default) or TissueMiner's first-order
 * finite steps. */
#include "triangles_internal.h"

#include <math.h>
#include <string.h>

/* Per-triangle rates at a point s of the linear path E(s) = E0 + s dE
 * (rates per unit s), docs/triangles.md section 4: L = dE E^-1, u = tr L,
 * omega = rotang L, v~ = symtl L, all carried times the area since
 * A L = dE adj(E) / 2 stays finite for slivers; for A > 0 also q~, its
 * rate dq~/ds and j = v~ - dq~/ds, which is the j of identity (iii),
 * j = 2 [c omega + (1 - c) phi'] (q~xy, -q~xx) (TissueMiner
 * ShearByCellEvents3.R, Paijmans), without its transcendental factors:
 * with the conformal split S = [[a, -b], [b, a]] + [[c, d], [d, -c]]
 * (linear in s), alpha = |A|, beta = |B|, x = beta / alpha,
 * q~ = G(x) / alpha^2 (a c - b d, a d + b c) with G = atanh(x) / x, and
 * dq~/ds follows by the chain rule (1 - x^2 = area / alpha^2). */
typedef struct {
  double area, av[2], ao, au; /* A, A v~, A omega, A u */
  int good;                   /* area != 0: q~ defined (mirror convention if < 0) */
  int inverted;               /* area < 0 */
  double q[2], aj[2], ap[2];  /* q~, A j, A u q~ */
} vx__teval;

static void vx__tri_eval(const double *e0, const double *de, double s, vx__teval *o)
{
  const double k = 0.37991784282579627, k3 = 0.6580370064762462; /* as vx__shape */
  double e[4], lxx, lxy, lyx, lyy;
  double sxx, sxy, syx, syy, dxx, dxy, dyx, dyy, a, b, c, d, a1, b1, c1, d1, ar, my = 1;
  double al2, be2, al, be, ial, ial2, iarea, x, inv1mx2, qn, G, H, F, F1, pa, pb, xx1;
  double n1, n2, n1d, n2d, dq0, dq1;
  int i;
  for (i = 0; i < 4; i++) e[i] = e0[i] + s * de[i];
  lxx = 0.5 * (de[0] * e[3] - de[2] * e[1]);
  lxy = 0.5 * (de[2] * e[0] - de[0] * e[2]);
  lyx = 0.5 * (de[1] * e[3] - de[3] * e[1]);
  lyy = 0.5 * (de[3] * e[0] - de[1] * e[2]);
  o->au = lxx + lyy;
  o->ao = 0.5 * (lyx - lxy);
  o->av[0] = 0.5 * (lxx - lyy);
  o->av[1] = 0.5 * (lxy + lyx);
  o->area = 0.5 * (e[0] * e[3] - e[1] * e[2]);
  o->good = o->area != 0 && isfinite(o->area);
  o->inverted = o->area < 0;
  o->q[0] = o->q[1] = o->aj[0] = o->aj[1] = o->ap[0] = o->ap[1] = 0;
  if (!o->good) return;
  /* S = E C^-1 and dS/ds = dE C^-1 (vx__shape), conformal split */
  sxx = -k * (e[0] + e[2]);
  sxy = k3 * (e[0] - e[2]);
  syx = -k * (e[1] + e[3]);
  syy = k3 * (e[1] - e[3]);
  dxx = -k * (de[0] + de[2]);
  dxy = k3 * (de[0] - de[2]);
  dyx = -k * (de[1] + de[3]);
  dyy = k3 * (de[1] - de[3]);
  a = 0.5 * (sxx + syy);
  b = 0.5 * (syx - sxy);
  c = 0.5 * (sxx - syy);
  d = 0.5 * (sxy + syx);
  a1 = 0.5 * (dxx + dyy);
  b1 = 0.5 * (dyx - dxy);
  c1 = 0.5 * (dxx - dyy);
  d1 = 0.5 * (dxy + dyx);
  ar = o->area;
  if (o->inverted) {
    /* the mirror image (mirror convention) of S and of dS/ds; the result
     * is mirrored back */
    vx__tri_mirror(&a, &b, &c, &d);
    vx__tri_mirror(&a1, &b1, &c1, &d1);
    ar = -ar;
    my = -1;
  }
  al2 = a * a + b * b;
  be2 = c * c + d * d;
  al = sqrt(al2);
  be = sqrt(be2);
  ial = 1.0 / al;
  ial2 = ial * ial;
  iarea = 1.0 / ar;
  x = be * ial;
  inv1mx2 = al2 * iarea; /* 1 / (1 - x^2), since alpha^2 - beta^2 = area */
  n1 = a * c - b * d;
  n2 = a * d + b * c;
  n1d = a1 * c + a * c1 - b1 * d - b * d1;
  n2d = a1 * d + a * d1 + b1 * c + b * c1;
  if (x < VX_TRI_SERIES_Q) {
    /* G(x) = atanh(x)/x and H(x) = G'(x)/x = (1/(1 - x^2) - G)/x^2 by
     * their series (first omitted terms ~1e-16) */
    double x2 = x * x;
    G = 1.0 + x2 * (1.0 / 3.0 + x2 * (1.0 / 5.0 + x2 * (1.0 / 7.0)));
    H = 2.0 / 3.0 + x2 * (4.0 / 5.0 + x2 * (6.0 / 7.0 + x2 * (8.0 / 9.0)));
  } else {
    /* |q~| = atanh(x) = 1/2 ln[(alpha + beta)^2 / area] (vx__shape) */
    double ix = al / be;
    qn = 0.5 * log((al + be) * (al + be) * iarea);
    G = qn * ix;
    H = (inv1mx2 - G) * ix * ix;
  }
  pa = a * a1 + b * b1;                      /* alpha alpha' */
  pb = c * c1 + d * d1;                      /* beta beta' */
  xx1 = (pb * al2 - be2 * pa) * ial2 * ial2; /* x x' */
  F = G * ial2;
  F1 = (H * xx1 - 2.0 * G * pa * ial2) * ial2;
  o->q[0] = F * n1;
  o->q[1] = my * F * n2;
  dq0 = F1 * n1 + F * n1d;
  dq1 = my * (F1 * n2 + F * n2d);
  /* A j = A v~ - A dq~/ds (identity (iii): v~ = dq~/dt + j) */
  o->aj[0] = o->av[0] - o->area * dq0;
  o->aj[1] = o->av[1] - o->area * dq1;
  o->ap[0] = o->au * o->q[0];
  o->ap[1] = o->au * o->q[1];
}

/* Integrals of the per-triangle terms, each divided by the patch area
 * W(s): j, u (q~ - Q), and (diagnostic) V~ of the inverted triangles. */
typedef struct {
  double j[2], p[2], vi[2];
} vx__local;

static void vx__local_add(vx__local *l, const vx__teval *t, double f)
{
  if (!t->good || t->inverted) {
    l->vi[0] += f * t->av[0];
    l->vi[1] += f * t->av[1];
  }
  l->j[0] += f * t->aj[0];
  l->j[1] += f * t->aj[1];
}

/* Gauss-Legendre nodes and weights on [0, 1]. */
static void vx__gauss(int n, double *x, double *w)
{
  switch (n) {
  case 1:
    x[0] = 0.5;
    w[0] = 1.0;
    break;
  case 2:
    x[0] = 0.5 - 0.28867513459481287; /* 1/(2 sqrt 3) */
    x[1] = 0.5 + 0.28867513459481287;
    w[0] = w[1] = 0.5;
    break;
  case 3:
    x[0] = 0.5 - 0.38729833462074170; /* sqrt(3/5)/2 */
    x[1] = 0.5;
    x[2] = 0.5 + 0.38729833462074170;
    w[0] = w[2] = 5.0 / 18.0;
    w[1] = 4.0 / 9.0;
    break;
  default:
    x[0] = 0.5 - 0.43056815579702629;
    x[1] = 0.5 - 0.16999052179242813;
    x[2] = 0.5 + 0.16999052179242813;
    x[3] = 0.5 + 0.43056815579702629;
    w[0] = w[3] = 0.17392742256872693;
    w[1] = w[2] = 0.32607257743127307;
    break;
  }
}

/* Gauss scheme over [0, 1] (docs/triangles.md sections 4, 6.1: the exact rates along the
 * linear path of 7b/7c):
 *   V~ = <v~>, Omega = <omega>, Q = <q~>, U = <u>,
 *   dQ/ds = <v~ - j> + <u (q~ - Q)>, 2 Phi' = (Qxx dQxy - Qxy dQxx) / |Q|^2,
 *   J = 2 [C Omega + (1 - C) Phi'] (Qxy, -Qxx), C = c(|Q|),
 *   crc = <j> - J, cagc = -<u (q~ - Q)>, DQ/Dt = (Q(1) - Q(0)) + int J,
 * with <x> = sum_n A_n x_n / W and W(s) = sum_n A_n(s), a quadratic in s
 * known exactly. V~ and Omega have numerators constant in s and are
 * integrated exactly (below). The mean-field term J is integrated on the
 * coarse nodes (npts Gauss points on each of nsub sub-intervals). The
 * per-triangle terms (j, u (q~ - Q)) are integrated on each triangle's own
 * sub-intervals, as many as its strain over the interval needs
 * (fine_strain per sub-interval, at most max_fine), with Q(s) interpolated
 * linearly between the coarse nodes and the end points. The closure
 * residual V~ - dQ - J - crc - cagc = sum_n int A_n [v~_n - j_n + u_n (q~_n
 * - Q)] / W ds - dQ (J cancels) has the integrand dQ/ds exactly (identity
 * (iii) per triangle), so it is a sum of per-triangle quadrature errors,
 * each controlled by that triangle's sub-intervals: the few triangles that
 * move a lot after a T1 are refined without refining the rest.
 * q0, q1: Q at s = 0 and 1. */
/* What the Gauss scheme knows of the whole path after its first node:
 * W(s) = W0 + W1 s + W2 s^2 exactly, and the numerators of V~ and Omega,
 * which do not depend on s. */
typedef struct {
  double W0, W1, W2, Va[2], Oa;
} vx__path;

/* At the first node, triangle a -> b (de = b - a): its terms of W(s), V~
 * and Omega, and the number of its own sub-intervals: 0 when the coarse
 * nodes suffice for its strain max(|F - I|, |I - F^-1|) (Frobenius, with
 * F = E1 E0^-1: |F - I| = |dE adj(E0)| / det E0), max_fine when it is
 * inverted or degenerate at an end. */
static int vx__path_add(vx__path *pa, const double *a, const double *b, const double *de,
                        int nsub, double fine_strain, int max_fine)
{
  double d0 = a[0] * a[3] - a[1] * a[2], d1 = b[0] * b[3] - b[1] * b[2], n2a, n2b, r2;
  double lim = fine_strain * nsub, u0, u1, u2, u3;
  int m;
  pa->W0 += 0.5 * d0;
  pa->W1 += 0.5 * (de[0] * a[3] - de[1] * a[2] + a[0] * de[3] - a[1] * de[2]);
  pa->W2 += 0.5 * (de[0] * de[3] - de[1] * de[2]);
  u0 = de[0] * a[3] - de[2] * a[1];
  u1 = de[2] * a[0] - de[0] * a[2];
  u2 = de[1] * a[3] - de[3] * a[1];
  u3 = de[3] * a[0] - de[1] * a[2];
  n2a = u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3;
  /* A L(s) = dE adj(E0 + s dE) / 2 = dE adj(E0) / 2 + s det(dE) I / 2:
   * its shear and rotation parts do not depend on s */
  pa->Va[0] += 0.25 * (u0 - u3);
  pa->Va[1] += 0.25 * (u1 + u2);
  pa->Oa += 0.25 * (u2 - u1);
  u0 = de[0] * b[3] - de[2] * b[1];
  u1 = de[2] * b[0] - de[0] * b[2];
  u2 = de[1] * b[3] - de[3] * b[1];
  u3 = de[3] * b[0] - de[1] * b[2];
  n2b = u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3;
  if (!(d0 > 0) || !(d1 > 0)) {
    m = max_fine; /* inverted or degenerate at an end: finest */
  } else if (n2a <= lim * lim * d0 * d0 && n2b <= lim * lim * d1 * d1) {
    m = 0; /* the coarse nodes suffice */
  } else {
    r2 = n2a / (d0 * d0) > n2b / (d1 * d1) ? n2a / (d0 * d0) : n2b / (d1 * d1);
    m = r2 >= (fine_strain * max_fine) * (fine_strain * max_fine)
            ? max_fine
            : (int)ceil(sqrt(r2) / fine_strain);
    if (m <= nsub) m = 0;
  }
  return m;
}

/* Sums over the triangles at one coarse node (areas times the rates). */
typedef struct {
  double O, Q[2], J[2], Vg[2], Pq[2], Uq, P[2], U;
  vx__local loc; /* per-triangle terms of the triangles without own sub-intervals */
} vx__node;

/* The triangle sums at the coarse node s; at the first node (first != 0)
 * also the path's exact terms and every triangle's sub-interval count. */
static int vx__node_sums(vx__work *wk, vx__path *pa, int first, double s, int nsub,
                         double fine_strain, int max_fine, size_t ntri, const double *e0,
                         const double *e1, vx__node *nd)
{
  size_t t;
  int any_fine = 0;
  memset(nd, 0, sizeof *nd);
  for (t = 0; t < ntri; t++) {
    const double *a = e0 + 4 * t, *b = e1 + 4 * t;
    double de[4] = {b[0] - a[0], b[1] - a[1], b[2] - a[2], b[3] - a[3]};
    vx__teval te;
    if (first) {
      wk->nfine[t] = vx__path_add(pa, a, b, de, nsub, fine_strain, max_fine);
      if (wk->nfine[t]) any_fine = 1;
    }
    vx__tri_eval(a, de, s, &te);
    nd->O += te.ao;
    nd->U += te.au;
    if (te.good) {
      nd->Q[0] += te.area * te.q[0];
      nd->Q[1] += te.area * te.q[1];
      nd->P[0] += te.ap[0];
      nd->P[1] += te.ap[1];
      nd->J[0] += te.aj[0];
      nd->J[1] += te.aj[1];
      nd->Vg[0] += te.av[0];
      nd->Vg[1] += te.av[1];
    }
    if (wk->nfine[t] == 0) {
      /* u (q~ - Q) needs Q at this node: keep sum A u q~ and sum A u */
      vx__local_add(&nd->loc, &te, 1.0);
      nd->Pq[0] += te.ap[0];
      nd->Pq[1] += te.ap[1];
      nd->Uq += te.au;
    }
  }
  return any_fine;
}

/* The mean-field term J at a coarse node s of weight wgt and patch area
 * Ws != 0, added to acc; the node's per-triangle terms added to loc; Q(s)
 * stored as node jn of the interpolation table. */
static void vx__node_meanfield(vx__work *wk, const vx__node *nd, double s, double wgt, double Ws,
                               size_t jn, vx__local *loc, vx__incr *acc)
{
  double qm[2] = {nd->Q[0] / Ws, nd->Q[1] / Ws}, um = nd->U / Ws, om = nd->O / Ws, md[2], qn;
  double kbar, jbar[2], f = wgt / Ws;
  int t;
  for (t = 0; t < 2; t++) md[t] = (nd->Vg[t] - nd->J[t]) / Ws + nd->P[t] / Ws - um * qm[t];
  qn = sqrt(qm[0] * qm[0] + qm[1] * qm[1]);
  /* (1 - C) Phi' = (1 - C)/|Q|^2 (Qxx dQxy - Qxy dQxx) / 2 */
  kbar = vx__tri_c(qn) * om + vx__tri_one_minus_c_over_q2(qn) * 0.5 * (qm[0] * md[1] - qm[1] * md[0]);
  jbar[0] = 2.0 * kbar * qm[1];
  jbar[1] = -2.0 * kbar * qm[0];
  for (t = 0; t < 2; t++) {
    acc->cor[t] += wgt * jbar[t];
    acc->crc[t] -= wgt * jbar[t];
    loc->vi[t] += f * nd->loc.vi[t];
    loc->j[t] += f * nd->loc.j[t];
    loc->p[t] += f * (nd->Pq[t] - nd->Uq * qm[t]);
  }
  wk->qs[3 * jn] = s;
  wk->qs[3 * jn + 1] = qm[0];
  wk->qs[3 * jn + 2] = qm[1];
}

/* The per-triangle terms of the triangles with their own sub-intervals
 * (m = nfine[t] of them, npts nodes x, w each), with Q(s) interpolated
 * linearly in the table of the jn + 1 coarse nodes and end points. */
static void vx__fine_terms(const vx__work *wk, const vx__path *pa, const double *x,
                           const double *w, int npts, size_t jn, size_t ntri, const double *e0,
                           const double *e1, vx__local *loc)
{
  size_t t;
  int k, i;
  for (t = 0; t < ntri; t++) {
    const double *a = e0 + 4 * t, *b = e1 + 4 * t;
    double de[4] = {b[0] - a[0], b[1] - a[1], b[2] - a[2], b[3] - a[3]}, hf;
    int m = wk->nfine[t];
    size_t seg = 0;
    if (m == 0) continue;
    hf = 1.0 / m;
    for (k = 0; k < m; k++)
      for (i = 0; i < npts; i++) {
        double s = (k + x[i]) * hf, Ws = pa->W0 + s * (pa->W1 + s * pa->W2), f = w[i] * hf;
        double qi[2], u;
        vx__teval te;
        if (Ws == 0) continue;
        while (seg + 1 < jn && wk->qs[3 * (seg + 1)] < s) seg++;
        u = (s - wk->qs[3 * seg]) / (wk->qs[3 * (seg + 1)] - wk->qs[3 * seg]);
        qi[0] = wk->qs[3 * seg + 1] + u * (wk->qs[3 * seg + 4] - wk->qs[3 * seg + 1]);
        qi[1] = wk->qs[3 * seg + 2] + u * (wk->qs[3 * seg + 5] - wk->qs[3 * seg + 2]);
        vx__tri_eval(a, de, s, &te);
        f /= Ws;
        vx__local_add(loc, &te, f);
        loc->p[0] += f * (te.ap[0] - te.au * qi[0]);
        loc->p[1] += f * (te.ap[1] - te.au * qi[1]);
      }
  }
}

/* V~ = sum A v~ / W and Omega = sum A omega / W with numerators constant
 * along the path: int_0^1 ds / W(s) by Gauss-Legendre on 4 x nsub
 * sub-intervals (W varies by the interval's area change only), so V~ is
 * the exact box shear of the linear path, symtl log(h1 h0^-1) for the
 * whole box (docs/triangles.md sections 5, 7c), whatever the other terms'
 * quadrature. */
static void vx__exact_shear(const vx__path *pa, int nsub, vx__incr *acc)
{
  double xg[VX_TRI_MAX_GAUSS_POINTS], wg[VX_TRI_MAX_GAUSS_POINTS], iw = 0, hh = 1.0 / (4 * nsub);
  int k, i;
  vx__gauss(VX_TRI_MAX_GAUSS_POINTS, xg, wg);
  for (k = 0; k < 4 * nsub; k++)
    for (i = 0; i < VX_TRI_MAX_GAUSS_POINTS; i++) {
      double sg = (k + xg[i]) * hh, Wg = pa->W0 + sg * (pa->W1 + sg * pa->W2);
      if (Wg != 0) iw += wg[i] * hh / Wg;
    }
  acc->rot += pa->Oa * iw;
  acc->total[0] += pa->Va[0] * iw;
  acc->total[1] += pa->Va[1] * iw;
}

/* Gauss scheme over [0, 1] (docs/triangles.md sections 4, 6.1: the exact
 * rates along the linear path of 7b/7c):
 *   V~ = <v~>, Omega = <omega>, Q = <q~>, U = <u>,
 *   dQ/ds = <v~ - j> + <u (q~ - Q)>, 2 Phi' = (Qxx dQxy - Qxy dQxx) / |Q|^2,
 *   J = 2 [C Omega + (1 - C) Phi'] (Qxy, -Qxx), C = c(|Q|),
 *   crc = <j> - J, cagc = -<u (q~ - Q)>, DQ/Dt = (Q(1) - Q(0)) + int J,
 * with <x> = sum_n A_n x_n / W and W(s) = sum_n A_n(s), a quadratic in s
 * known exactly. V~ and Omega have numerators constant in s and are
 * integrated exactly (vx__exact_shear). The mean-field term J is
 * integrated on the coarse nodes (npts Gauss points on each of nsub
 * sub-intervals). The per-triangle terms (j, u (q~ - Q)) are integrated on
 * each triangle's own sub-intervals, as many as its strain over the
 * interval needs (fine_strain per sub-interval, at most max_fine), with
 * Q(s) interpolated linearly between the coarse nodes and the end points.
 * The closure residual V~ - dQ - J - crc - cagc = sum_n int A_n [v~_n - j_n
 * + u_n (q~_n - Q)] / W ds - dQ (J cancels) has the integrand dQ/ds exactly
 * (identity (iii) per triangle), so it is a sum of per-triangle quadrature
 * errors, each controlled by that triangle's sub-intervals: the few
 * triangles that move a lot after a T1 are refined without refining the
 * rest. q0, q1: Q at s = 0 and 1. */
static vx_status vx__integrate_gauss(vx__work *wk, int npts, int nsub, double fine_strain,
                                     int max_fine, size_t ntri, const double *e0,
                                     const double *e1, const double q0[2], const double q1[2],
                                     vx__incr *acc)
{
  double x[VX_TRI_MAX_GAUSS_POINTS], w[VX_TRI_MAX_GAUSS_POINTS], h = 1.0 / nsub;
  vx__path pa = {0, 0, 0, {0, 0}, 0};
  vx__local loc = {{0, 0}, {0, 0}, {0, 0}};
  size_t nn = (size_t)nsub * (size_t)npts, jn = 0;
  int k, i, any_fine = 0;
  vx__gauss(npts, x, w);
  if (!VX_RESERVE(wk->nfine, wk->cap_nfine, ntri) || !VX_RESERVE(wk->qs, wk->cap_qs, 3 * (nn + 2)))
    return vx__tri_nomem("integration scratch", ntri);
  /* Q(s) at the nodes, with the end points, for the interpolation */
  wk->qs[0] = 0;
  wk->qs[1] = q0[0];
  wk->qs[2] = q0[1];
  for (k = 0; k < nsub; k++) {
    for (i = 0; i < npts; i++) {
      double s = (k + x[i]) * h, wgt = w[i] * h, Ws;
      vx__node nd;
      int first = k == 0 && i == 0;
      if (vx__node_sums(wk, &pa, first, s, nsub, fine_strain, max_fine, ntri, e0, e1, &nd))
        any_fine = 1;
      Ws = pa.W0 + s * (pa.W1 + s * pa.W2);
      if (Ws == 0) continue;
      jn++;
      vx__node_meanfield(wk, &nd, s, wgt, Ws, jn, &loc, acc);
    }
  }
  jn++;
  wk->qs[3 * jn] = 1.0;
  wk->qs[3 * jn + 1] = q1[0];
  wk->qs[3 * jn + 2] = q1[1];
  if (any_fine) vx__fine_terms(wk, &pa, x, w, npts, jn, ntri, e0, e1, &loc);
  vx__exact_shear(&pa, nsub, acc);
  for (i = 0; i < 2; i++) {
    acc->crc[i] += loc.j[i];
    acc->cagc[i] -= loc.p[i];
    acc->inv[i] += loc.vi[i];
  }
  return VX_OK;
}

/* One first-order sub-step from E(sa) to E(sb) (docs/triangles.md section 7b,
 * TissueMiner ShearByCellEvents3.R::calcDeltaQtot / calcAvgDeltaQtot):
 * F = E(sb) E(sa)^-1, nu = symtl(F - I), dpsi = rotang(F - I),
 * du = ln(A_b / A_a), dphi = wrap(2phi_b - 2phi_a)/2, c = c(|q~_a|),
 * j = 2 (c dpsi + (1 - c) dphi) (q~xy, -q~xx); averages with the areas at
 * sa; J = 2 (C <dpsi> + (1 - C) dPhi) (Qxy, -Qxx), C = c(|Q_a|);
 * crc = <j> - J, cagc = -(<du q~> - <du> Q_a). */
static void vx__first_order_step(size_t ntri, const double *e0, const double *e1, double sa,
                                 double sb, vx__incr *acc)
{
  double W = 0, V[2] = {0, 0}, O = 0, U = 0, Q[2] = {0, 0}, P[2] = {0, 0}, J[2] = {0, 0};
  double Wb = 0, Qb[2] = {0, 0}, Vi[2] = {0, 0};
  size_t t;
  vx__shape_t sa_sh, sb_sh;
  for (t = 0; t < ntri; t++) {
    const double *a = e0 + 4 * t, *b = e1 + 4 * t;
    double ea[4], eb[4], de[4], lxx, lxy, lyx, lyy, ao;
    int i;
    for (i = 0; i < 4; i++) {
      ea[i] = a[i] + sa * (b[i] - a[i]);
      eb[i] = a[i] + sb * (b[i] - a[i]);
      de[i] = eb[i] - ea[i];
    }
    /* A_a (F - I) = dE adj(E_a) / 2 */
    lxx = 0.5 * (de[0] * ea[3] - de[2] * ea[1]);
    lxy = 0.5 * (de[2] * ea[0] - de[0] * ea[2]);
    lyx = 0.5 * (de[1] * ea[3] - de[3] * ea[1]);
    lyy = 0.5 * (de[3] * ea[0] - de[1] * ea[2]);
    ao = 0.5 * (lyx - lxy);
    vx__tri_shape(ea, 0, &sa_sh);
    vx__tri_shape(eb, 0, &sb_sh);
    W += sa_sh.area;
    Wb += sb_sh.area;
    V[0] += 0.5 * (lxx - lyy);
    V[1] += 0.5 * (lxy + lyx);
    O += ao;
    /* Q with the mirror convention, as the state's Q */
    Qb[0] += sb_sh.area * sb_sh.q[0];
    Qb[1] += sb_sh.area * sb_sh.q[1];
    Q[0] += sa_sh.area * sa_sh.q[0];
    Q[1] += sa_sh.area * sa_sh.q[1];
    if (!(sa_sh.area > 0 && sb_sh.area > 0)) {
      /* TissueMiner leaves triangles that are not positive at both ends
       * out of the finite-step terms: their shear stays in the residual */
      Vi[0] += 0.5 * (lxx - lyy);
      Vi[1] += 0.5 * (lxy + lyx);
    } else {
      double du = log(sb_sh.area / sa_sh.area), dpsi = ao / sa_sh.area, c, dphi, k;
      double pa = atan2(sa_sh.q[1], sa_sh.q[0]), pb = atan2(sb_sh.q[1], sb_sh.q[0]);
      dphi = 0.5 * vx__tri_wrap(pb - pa);
      c = vx__tri_c(sa_sh.qn);
      k = c * dpsi + (1.0 - c) * dphi;
      U += sa_sh.area * du;
      P[0] += sa_sh.area * du * sa_sh.q[0];
      P[1] += sa_sh.area * du * sa_sh.q[1];
      J[0] += sa_sh.area * 2.0 * k * sa_sh.q[1];
      J[1] -= sa_sh.area * 2.0 * k * sa_sh.q[0];
    }
  }
  if (W == 0 || Wb == 0) return;
  {
    double qa[2] = {Q[0] / W, Q[1] / W}, qb[2] = {Qb[0] / Wb, Qb[1] / Wb};
    double om = O / W, um = U / W, qn = sqrt(qa[0] * qa[0] + qa[1] * qa[1]), cc, dphi, kbar;
    double jbar[2];
    int i;
    cc = vx__tri_c(qn);
    dphi = 0.5 * vx__tri_wrap(atan2(qb[1], qb[0]) - atan2(qa[1], qa[0]));
    kbar = cc * om + (1.0 - cc) * dphi;
    jbar[0] = 2.0 * kbar * qa[1];
    jbar[1] = -2.0 * kbar * qa[0];
    acc->rot += om;
    for (i = 0; i < 2; i++) {
      acc->total[i] += V[i] / W;
      acc->inv[i] += Vi[i] / W;
      acc->cor[i] += jbar[i];
      acc->crc[i] += J[i] / W - jbar[i];
      acc->cagc[i] -= P[i] / W - um * qa[i];
    }
  }
}

/* Integrate the linear path from e0 to e1 over [0, 1] with the
 * analyser's scheme and nsub (coarse) sub-intervals. */
vx_status vx__tri_integrate(vx__work *wk, const vx_analyser_options *o, int nsub,
                            size_t ntri, const double *e0, const double *e1,
                            const double q0[2], const double q1[2], vx__incr *acc)
{
  int k;
  memset(acc, 0, sizeof *acc);
  if (o->integration == VX_INTEGRATION_FIRST_ORDER) {
    for (k = 0; k < nsub; k++)
      vx__first_order_step(ntri, e0, e1, (double)k / nsub, (double)(k + 1) / nsub, acc);
    return VX_OK;
  }
  return vx__integrate_gauss(wk, o->gauss_points, nsub, o->fine_strain, o->max_fine_substeps,
                             ntri, e0, e1, q0, q1, acc);
}
