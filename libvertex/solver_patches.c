/* The protocol's steps between global force balances (solver_patches.h,
 * docs/protocol.md): the predictor, one inexact Newton step of the whole
 * network, and the relaxation of the patches around short bonds and small
 * cells. */
#include "newton_internal.h"
#include "solver_patches.h"

#include <math.h>
#include <string.h>

/* Patches between global force balances are relaxed to this max force (or
 * the solver's tolerance if larger) [K A0^{3/2}]: they only have to place
 * short bonds well against l_T1 (a force f moves a vertex by ~f / k, here
 * ~1e-5 against l_T1 = 1e-2); the next global balance converges fully. */
#define VX_PATCH_TOL 1e-5
/* a predictor step that inverts a cell is halved at most this often */
#define VX_NEWTON_PREDICT_HALVINGS 6
/* The predictor's conjugate gradients: at most this many iterations, to
 * this relative residual (a Newton step as inexact as the global
 * iterations' first, eta = 0.1; measured: 2 iterations as accurate in the
 * T1 count but with 7% more reverted merges, docs/performance.md
 * section 7) */
#define VX_NEWTON_PREDICT_PCG 10
#define VX_NEWTON_PREDICT_ETA 0.1

vx_status vx__solver_predict(vx_solver *s, vx_network *net, vx_relax_stats *rs)
{
  size_t n = 2 * net->nv, nv = net->nv, i;
  double *g, *p, *x = net->pos, *x0, alpha, sigma;
  int k, rebuild = 0, positive = 0, pd;
  vx_status st;
  if (n == 0 || !s->opt.lagged_factor) return VX_OK;
  if ((st = vx__solver_work(s, nv)) != VX_OK) return st;
  g = s->g; /* (the work vectors exist from here) */
  p = s->p;
  x0 = s->x0;
  /* One inexact Newton step on the current Hessian, preconditioned by the
   * lagged factor with its rows brought up to date as in a global
   * iteration. (One application of the lagged factor alone, the Hessian
   * of the last factorization, left ~1/4 of a step's displacement behind
   * and raised the T1 rate by 8% at K = 20: docs/performance.md.) */
  if ((st = vx__newton_start(s)) != VX_OK) return st;
  if ((st = vx__newton_prepare(s, net, rs)) != VX_OK) return st;
  {
    double t0 = vx__now();
    vx__hessian_assemble(net, &s->pat, s->A->x, g, 0);
    rs->seconds_assembly += vx__now() - t0;
  }
  sigma = VX_NEWTON_SIGMA_MIN * vx__newton_mean_diag(s); /* the floor shift */
  if (s->pc.valid) {
    double t0 = vx__now();
    st = vx__pc_sync(&s->pc, &s->cm, net, &s->pat, s->A->x, s->pat_hash, &rebuild);
    rs->seconds_analysis += vx__now() - t0;
    if (st != VX_OK) return st;
  }
  if (!s->pc.valid || rebuild) {
    /* the lagged factor cannot represent this network any more (too many
     * new vertices or captured rows): factor it now, as the next global
     * iteration would (it becomes the lagged factor). Skipping the
     * predictor instead left a third of the steps at K = 50 without one. */
    pd = vx__newton_factor(s, net, sigma, rs, &st);
    if (pd < 0) return st;
    if (pd == 0) return VX_OK; /* not positive definite: the patches and the next global balance */
  }
  for (i = 0; i < n; i++) s->gtmp[i] = -g[i];
  vx__remove_mean(nv, s->gtmp);
  /* (an iteration limit or negative curvature leaves the conjugate
   * gradients' last iterate, still a descent direction) */
  pd = vx__newton_pcg(s, nv, s->gtmp, p, sigma, VX_NEWTON_PREDICT_ETA, VX_NEWTON_PREDICT_PCG,
                      rs, &st);
  if (pd < 0) return st;
  vx__remove_mean(nv, p);
  /* the global iterations' step cap */
  alpha = vx__step_cap(net, p, VX_NEWTON_STEP_CAP, vx__mean_bond(net), s->opt.stop_bond_length);
  memcpy(x0, x, n * sizeof(double));
  for (k = 0; k < VX_NEWTON_PREDICT_HALVINGS; k++, alpha *= 0.5) {
    for (i = 0; i < n; i++) x[i] = x0[i] + alpha * p[i];
    vx__energy_checked(net, &positive);
    if (positive) break;
  }
  if (!positive) memcpy(x, x0, n * sizeof(double)); /* every halving inverts a cell: no step */
  return VX_OK;
}

vx_status vx__solver_relax_patches(vx_solver *s, vx_network *net, const int *seeds,
                                   const size_t *start, size_t ngroups, long *short_bond,
                                   long *iterations)
{
  unsigned long long h = vx__topology_hash(net);
  size_t k;
  long it0 = 0;
  *short_bond = -1;
  for (k = 0; k < ngroups; k++) {
    int moved;
    vx_status st;
    it0 = s->local.hash == h ? s->local.iterations : 0;
    st = vx__local_relax(&s->local, net, h, seeds + start[k], start[k + 1] - start[k],
                         VX_NEWTON_LOCAL_RINGS, fmax(s->opt.force_tolerance, VX_PATCH_TOL),
                         VX_NEWTON_LOCAL_ITER, s->opt.stop_bond_length, short_bond, &moved);
    if (iterations) *iterations += s->local.iterations - it0;
    if (st != VX_OK) return st;
    if (*short_bond >= 0) return VX_OK;
  }
  return VX_OK;
}
