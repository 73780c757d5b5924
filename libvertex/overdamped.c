/* Overdamped vertex dynamics (docs/protocol.md, "Dynamics"): the explicit,
 * friction-dominated equation of motion most vertex codes integrate instead
 * of force balance,
 *     xi dR_m/dt = F_m = -dW/dR_m,
 * by forward Euler. Its stability limit is h < 2 xi / lambda_max, lambda_max
 * the largest eigenvalue of the Hessian of W; above it the stiffest mode
 * grows by |1 - h lambda_max / xi| > 1 per step until a cell inverts or a
 * force becomes non-finite, which is detected and reported here. */
#include "overdamped.h"

#include <math.h>
#include <string.h>

#include "energy.h"
#include "geometry.h"
#include "internal.h"
#include "solver_internal.h"

/* Short bonds. A bond of length l and total line tension
 * T = Lambda + Gamma_a L_a + Gamma_b L_b has the transverse stiffness ~2T/l
 * (its two ends moving apart sideways), unbounded as l -> 0: a fixed Euler
 * step cannot follow a shrinking bond to the T1 threshold; above
 * h ~ xi l / T it oscillates about l ~ 2 h T / xi and the T1 never happens.
 * While the shortest bond is shorter than VX_OD_SHORT_BOND [sqrt(A0)] (where
 * 2T/l exceeds the bulk stiffness lambda_max ~ 2.4 K A0 of Table I
 * networks) the step is limited to h' = VX_OD_SHORT_SAFETY xi l / T_max,
 * T_max a bound on T over all bonds. This refines the time step where the
 * dynamics is stiff; it does not change the equation of motion, and it
 * never applies to the bulk, whose stability limit stays the user's
 * responsibility (and is detected below). */
#define VX_OD_SHORT_BOND 0.1
#define VX_OD_SHORT_SAFETY 0.5
/* The cap uses at least this length [sqrt(A0)] (a bond that is short on
 * entry, or no T1 threshold): the step cannot shrink forever. */
#define VX_OD_MIN_CAP_LENGTH 1e-3
/* Relative energy increase over one Euler step that signals an unstable
 * step (gradient descent with h/xi < 2/lambda_max never increases W beyond
 * round-off, ~1e-16 |W|). */
#define VX_OD_ENERGY_RISE 1e-9

/* T_max = max |Lambda| + 2 max Gamma * max perimeter, with 20% margin for
 * the perimeters growing during the call: the bound on the total line
 * tension of any bond that the short-bond step uses. */
static double vx__od_tension_bound(const vx_network *net)
{
  double lam = 0, gam = 0, per = 0;
  size_t i, c;
  for (i = 0; i < net->nb; i++)
    if (fabs(net->tension[i]) > lam) lam = fabs(net->tension[i]);
  for (c = 0; c < net->nc; c++) {
    double G = net->cGamma ? net->cGamma[c] : net->mech.Gamma, A, L;
    vx__cell_area_perimeter(net, c, &A, &L);
    if (G > gam) gam = G;
    if (L > per) per = L;
  }
  return lam + 2.0 * gam * 1.2 * per;
}

/* Euler step number k of length hk from the positions with energy *W and
 * gradient g: moves the vertices by -hk/xi g and leaves the new energy in
 * *W, its gradient in g and the smallest cell area in *amin. A cell that
 * inverts or an energy that rises (the step is above the stability limit)
 * restores the positions (xold: scratch of 2 nv) and fails. */
static vx_status vx__od_euler_step(vx_network *net, double *g, double *xold, double hk,
                                   double friction, long k, double *W, double *amin)
{
  size_t n = 2 * net->nv, i, cmin = 0;
  double c = hk / friction, Wnew;
  memcpy(xold, net->pos, n * sizeof(double));
  for (i = 0; i < n; i++) net->pos[i] -= c * g[i];
  *amin = vx__min_area(net, &cmin);
  if (!(*amin > 0)) {
    memcpy(net->pos, xold, n * sizeof(double));
    return vx__fail(VX_ERR_NUMERIC,
                    "overdamped dynamics blew up: cell %zu (id %ld) inverted at Euler step %ld "
                    "(h = %g, friction xi = %g, h/xi = %g); explicit Euler needs "
                    "h < 2 xi / lambda_max (docs/protocol.md): reduce integrator_dt",
                    cmin, net->cid[cmin], k, hk, friction, c);
  }
  Wnew = vx__energy_gradient(net, g);
  if (Wnew - *W > VX_OD_ENERGY_RISE * (1 + fabs(*W))) {
    /* at fixed parameters a stable gradient step never raises W: the
     * step is above the stability limit of the stiffest mode */
    memcpy(net->pos, xold, n * sizeof(double));
    return vx__fail(VX_ERR_NUMERIC,
                    "overdamped dynamics blew up: W rose by %.3g in Euler step %ld "
                    "(h = %g, friction xi = %g, h/xi = %g): above the stability limit "
                    "h < 2 xi / lambda_max of explicit Euler (docs/protocol.md): reduce "
                    "integrator_dt",
                    Wnew - *W, k, hk, friction, c);
  }
  *W = Wnew;
  return VX_OK;
}

vx_status vx__overdamped_integrate(vx_network *net, double friction, double h, double duration,
                                   double l_stop, double a_stop, double *advanced, int *stopped,
                                   vx_relax_stats *stats)
{
  size_t n = 2 * net->nv, cmin = 0;
  double *g = NULL, *xold = NULL, W = 0, amin, t = 0, lmin, Tmax = 0;
  double t0 = vx__now();
  long k = 0;
  vx_status st = VX_OK;
  vx_relax_stats rs;
  memset(&rs, 0, sizeof rs);
  rs.struct_size = sizeof rs;
  rs.short_bond = -1;
  *advanced = 0;
  *stopped = 0;
  if (!(friction > 0) || !(h > 0) || !(duration >= 0) || !isfinite(duration))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "overdamped dynamics: friction %g and step %g must be > 0, duration %g >= 0",
                    friction, h, duration);
  if (duration == 0) goto done_ok;
  if (!(duration / h < 1e12))
    return vx__fail(VX_ERR_INVALID_ARG, "overdamped dynamics: %g / %g Euler steps is too many",
                    duration, h);
  g = vx__malloc_array(n ? n : 1, sizeof(double));
  xold = vx__malloc_array(n ? n : 1, sizeof(double));
  if (!g || !xold) {
    st = vx__fail(VX_ERR_NOMEM, "out of memory in the overdamped integrator");
    goto out;
  }
  /* a bond or cell already below its threshold on entry (the topology step
   * could not resolve it) must not stop every integration */
  lmin = vx__min_bond_length(net, NULL);
  if (l_stop > 0 && lmin < l_stop) l_stop = 0;
  amin = vx__min_area(net, &cmin);
  if (!(amin > 0)) {
    st = vx__fail(amin == amin ? VX_ERR_TOPOLOGY : VX_ERR_NUMERIC,
                  "overdamped dynamics: cell %zu (id %ld) has non-positive area %g on entry",
                  cmin, net->cid[cmin], amin);
    goto out;
  }
  if (a_stop > 0 && amin < a_stop) a_stop = 0;
  Tmax = vx__od_tension_bound(net);
  W = vx__energy_gradient(net, g);
  while (t < duration) {
    double fm = vx__max_force(net->nv, g), hk = h, left = duration - t;
    int last = 0;
    if (!isfinite(fm) || !isfinite(W)) {
      st = vx__fail(VX_ERR_NUMERIC,
                    "overdamped dynamics blew up: non-finite force after %ld Euler steps "
                    "(h = %g, friction xi = %g, h/xi = %g); explicit Euler needs "
                    "h < 2 xi / lambda_max (docs/protocol.md): reduce integrator_dt",
                    k, h, friction, h / friction);
      goto out;
    }
    /* the short-bond step (see VX_OD_SHORT_BOND) */
    if (lmin < VX_OD_SHORT_BOND && Tmax > 0) {
      double hs = VX_OD_SHORT_SAFETY * friction *
                  fmax(lmin, l_stop > 0 ? 0.5 * l_stop : VX_OD_MIN_CAP_LENGTH) / Tmax;
      if (hs < hk) hk = hs;
    }
    if (hk >= left * (1 - 1e-12)) {
      hk = left;
      last = 1;
    }
    k++;
    st = vx__od_euler_step(net, g, xold, hk, friction, k, &W, &amin);
    if (st != VX_OK) goto out;
    t = last ? duration : t + hk;
    rs.iterations++;
    lmin = vx__min_bond_length(net, NULL);
    if ((l_stop > 0 && lmin < l_stop) || (a_stop > 0 && amin < a_stop)) {
      if (l_stop > 0 && lmin < l_stop) rs.short_bond = vx__short_bond(net, l_stop);
      if (t < duration) *stopped = 1;
      break;
    }
  }
  *advanced = t;
done_ok:
  st = vx__wrap_all(net);
out:
  /* statistics of the state the network is left in: g holds its gradient
   * after a completed integration (wrapping leaves bond vectors, hence W
   * and g, unchanged) */
  if (st == VX_OK && g) {
    rs.energy = W;
    rs.max_force = vx__max_force(net->nv, g);
  } else {
    rs.energy = vx__energy(net);
    rs.max_force = NAN;
  }
  vx__free(g);
  vx__free(xold);
  rs.seconds = vx__now() - t0;
  if (stats) *stats = rs;
  return st;
}
