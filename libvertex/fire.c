/* FIRE (Bitzek et al., PRL 97, 170201 (2006)) and FIRE 2.0 (Guenole et al.,
 * Comput. Mater. Sci. 175, 109584 (2020)) with the parameters of docs/solver.md. */
#include "solver_internal.h"

#include <math.h>
#include <string.h>

/* FIRE (docs/solver.md): N_min, f_inc, f_dec, alpha_start, f_alpha */
#define VX_FIRE_NMIN 5
#define VX_FIRE_FINC 1.1
#define VX_FIRE_FDEC 0.5
#define VX_FIRE_ALPHA0 0.1
#define VX_FIRE_FALPHA 0.99
/* FIRE 2.0 as LAMMPS sets it: delay, dtgrow, dtshrink, alpha0, alphashrink,
 * tmin (dt_min = tmin dt0) */
#define VX_FIRE2_DELAY 20
#define VX_FIRE2_GROW 1.1
#define VX_FIRE2_SHRINK 0.5
#define VX_FIRE2_ALPHA0 0.25
#define VX_FIRE2_ALPHASHRINK 0.99
#define VX_FIRE2_TMIN 0.02
/* Largest displacement of one vertex in one step [sqrt(A0)], so that no
 * step can invert a cell (cells have sides ~0.6). */
#define VX_FIRE_MAX_STEP 0.05
#define VX_FIRE_DEFAULT_ITER 1000000

vx_status vx__relax_fire(vx_solver *s, vx_network *net, vx_relax_stats *st, int fire2,
                         int max_iter, double ftol)
{
  size_t n = 2 * net->nv, i, nv = net->nv;
  double *x = net->pos, *F = s->gtmp, *vel = s->v, *xold = s->x0;
  double dt = s->opt.fire_dt, dtmax = s->opt.fire_dt_max, dtmin = VX_FIRE2_TMIN * s->opt.fire_dt;
  double alpha = fire2 ? VX_FIRE2_ALPHA0 : VX_FIRE_ALPHA0;
  double fbest = INFINITY;
  int it, npos = 0;
  if (max_iter <= 0) max_iter = VX_FIRE_DEFAULT_ITER;
  memset(vel, 0, n * sizeof(double));
  memcpy(s->xbest, x, n * sizeof(double));
  for (it = 0; it < max_iter; it++) {
    double P = 0, fn = 0, vn = 0, fmax, vmax = 0;
    vx__energy_gradient(net, F);
    for (i = 0; i < n; i++) F[i] = -F[i];
    fmax = vx__max_force(nv, F);
    if (!isfinite(fmax)) {
      /* a bond reached zero length: undo the step and restart slower */
      if (it == 0 || dt < 1e-12) {
        memcpy(x, s->xbest, n * sizeof(double));
        st->iterations += it;
        return vx__fail(VX_ERR_NUMERIC, "FIRE: non-finite force at step %d", it);
      }
      memcpy(x, xold, n * sizeof(double));
      memset(vel, 0, n * sizeof(double));
      dt *= 0.5;
      npos = 0;
      alpha = fire2 ? VX_FIRE2_ALPHA0 : VX_FIRE_ALPHA0;
      continue;
    }
    if (fmax < fbest) {
      fbest = fmax;
      memcpy(s->xbest, x, n * sizeof(double));
    }
    if (fmax < ftol) {
      st->iterations += it;
      return VX_OK;
    }
    for (i = 0; i < n; i++) {
      P += F[i] * vel[i];
      fn += F[i] * F[i];
      vn += vel[i] * vel[i];
    }
    fn = sqrt(fn);
    vn = sqrt(vn);
    if (P > 0) {
      npos++;
      if (npos > (fire2 ? VX_FIRE2_DELAY : VX_FIRE_NMIN)) {
        dt = fmin(dt * (fire2 ? VX_FIRE2_GROW : VX_FIRE_FINC), dtmax);
        alpha *= fire2 ? VX_FIRE2_ALPHASHRINK : VX_FIRE_FALPHA;
      }
    } else {
      npos = 0;
      if (fire2) {
        if (dt * VX_FIRE2_SHRINK >= dtmin) dt *= VX_FIRE2_SHRINK;
        alpha = VX_FIRE2_ALPHA0;
        /* FIRE 2.0: half step back on uphill motion */
        for (i = 0; i < n; i++) x[i] -= 0.5 * dt * vel[i];
      } else {
        dt *= VX_FIRE_FDEC;
        alpha = VX_FIRE_ALPHA0;
      }
      memset(vel, 0, n * sizeof(double));
      vn = 0;
    }
    /* semi-implicit Euler with the FIRE velocity mixing */
    if (!fire2 && P > 0 && fn > 0)
      for (i = 0; i < n; i++) vel[i] = (1 - alpha) * vel[i] + alpha * vn * F[i] / fn;
    for (i = 0; i < n; i++) vel[i] += dt * F[i];
    if (fire2 && P > 0) {
      double vn2 = 0;
      for (i = 0; i < n; i++) vn2 += vel[i] * vel[i];
      vn2 = sqrt(vn2);
      if (fn > 0)
        for (i = 0; i < n; i++) vel[i] = (1 - alpha) * vel[i] + alpha * vn2 * F[i] / fn;
    }
    for (i = 0; i < nv; i++) {
      double d = dt * hypot(vel[2 * i], vel[2 * i + 1]);
      if (d > vmax) vmax = d;
    }
    {
      double scale = vmax > VX_FIRE_MAX_STEP ? VX_FIRE_MAX_STEP / vmax : 1.0;
      memcpy(xold, x, n * sizeof(double));
      for (i = 0; i < n; i++) x[i] += scale * dt * vel[i];
    }
    if (s->opt.stop_bond_length > 0 && (st->short_bond = vx__solver_short_bond(s, net)) >= 0) {
      st->iterations += it + 1;
      return vx__fail(VX_ERR_NOT_CONVERGED, "FIRE: bond %ld became shorter than %g at step %d",
                      st->short_bond, s->opt.stop_bond_length, it + 1);
    }
    if (!(vx__min_cell_area(net, NULL) > 0)) {
      /* a step that inverts a cell is undone and the dynamics restarted */
      memcpy(x, xold, n * sizeof(double));
      memset(vel, 0, n * sizeof(double));
      dt *= 0.5;
      npos = 0;
      alpha = fire2 ? VX_FIRE2_ALPHA0 : VX_FIRE_ALPHA0;
    }
  }
  st->iterations += it;
  memcpy(x, s->xbest, n * sizeof(double));
  return vx__fail(VX_ERR_NOT_CONVERGED,
                  "%s: max force %.3g above tolerance %.3g after %d steps (best state kept)",
                  fire2 ? "FIRE 2.0" : "FIRE", fbest, ftol, it);
}
