/* GSL minimisers (vector_bfgs2, conjugate_pr) on the work function, with the
 * max-force test of libvertex (docs/solver.md: tol 0.1, step size a length,
 * GSL_ENOPROG = round-off floor). */
#include "solver_internal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <string.h>

#define VX_GSL_LINE_TOL 0.1   /* line-minimisation tolerance (docs/solver.md) */
#define VX_GSL_STEP 0.01      /* first trial step length [sqrt(A0)] */
#define VX_GSL_DEFAULT_ITER 1000000
#define VX_GSL_MAX_RESTARTS 100 /* restarts after GSL_ENOPROG, while they gain */

typedef struct {
  vx_network *net;
  size_t n;
} vx_gsl_ctx;

static void vx__gsl_load(vx_gsl_ctx *c, const gsl_vector *x)
{
  size_t i;
  for (i = 0; i < c->n; i++) c->net->pos[i] = gsl_vector_get(x, i);
}

static double vx__gsl_f(const gsl_vector *x, void *p)
{
  vx_gsl_ctx *c = p;
  vx__gsl_load(c, x);
  return vx__energy(c->net);
}

static void vx__gsl_fdf(const gsl_vector *x, void *p, double *f, gsl_vector *df)
{
  vx_gsl_ctx *c = p;
  vx__gsl_load(c, x);
  /* the gradient is written straight into GSL's vector (stride 1) */
  *f = vx__energy_gradient(c->net, df->data);
}

static void vx__gsl_df(const gsl_vector *x, void *p, gsl_vector *df)
{
  double f;
  vx__gsl_fdf(x, p, &f, df);
}

vx_status vx__relax_gsl(vx_solver *s, vx_network *net, vx_relax_stats *st, int cg)
{
  const gsl_multimin_fdfminimizer_type *T =
      cg ? gsl_multimin_fdfminimizer_conjugate_pr : gsl_multimin_fdfminimizer_vector_bfgs2;
  size_t n = 2 * net->nv, i;
  int it, max_iter = s->opt.max_iterations > 0 ? s->opt.max_iterations : VX_GSL_DEFAULT_ITER;
  int restarts = 0, gs;
  double frestart = INFINITY;
  double fbest = INFINITY, ftol = s->opt.force_tolerance;
  gsl_multimin_fdfminimizer *m = NULL;
  gsl_vector *x = NULL;
  gsl_multimin_function_fdf fn;
  vx_gsl_ctx ctx;
  vx_status res = VX_OK;
  const char *why = "iteration limit";

  if (n == 0) return VX_OK;
  ctx.net = net;
  ctx.n = n;
  fn.n = n;
  fn.f = vx__gsl_f;
  fn.df = vx__gsl_df;
  fn.fdf = vx__gsl_fdf;
  fn.params = &ctx;
  memcpy(s->xbest, net->pos, n * sizeof(double));
  x = gsl_vector_alloc(n);
  m = gsl_multimin_fdfminimizer_alloc(T, n);
  if (!x || !m) {
    res = vx__fail(VX_ERR_NOMEM, "GSL could not allocate a minimiser of dimension %zu", n);
    goto done;
  }
  for (i = 0; i < n; i++) gsl_vector_set(x, i, net->pos[i]);
  gs = gsl_multimin_fdfminimizer_set(m, &fn, x, VX_GSL_STEP, VX_GSL_LINE_TOL);
  if (gs != GSL_SUCCESS) {
    res = vx__fail(VX_ERR_NUMERIC, "GSL minimiser set failed: %s", gsl_strerror(gs));
    goto done;
  }
  for (it = 0; it < max_iter; it++) {
    double fmax = vx__max_force(net->nv, m->gradient->data);
    if (fmax < fbest) {
      fbest = fmax;
      memcpy(s->xbest, m->x->data, n * sizeof(double));
    }
    if (fmax < ftol) break;
    gs = gsl_multimin_fdfminimizer_iterate(m);
    if (gs == GSL_ENOPROG) {
      /* The line search cannot progress. Restart from the best point with a
       * first step matched to the remaining force (the quasi-Newton memory
       * is lost); stop when restarts no longer gain (round-off floor). */
      if (restarts < VX_GSL_MAX_RESTARTS && fbest < frestart) {
        gsl_vector_view bv = gsl_vector_view_array(s->xbest, n);
        restarts++;
        frestart = fbest;
        gs = gsl_multimin_fdfminimizer_set(m, &fn, &bv.vector, fmin(VX_GSL_STEP, fbest),
                                           VX_GSL_LINE_TOL);
        if (gs == GSL_SUCCESS) continue;
      }
      why = "no progress (round-off floor of the line search)";
      break;
    }
    if (gs != GSL_SUCCESS) {
      why = gsl_strerror(gs);
      break;
    }
  }
  st->iterations += it;
  memcpy(net->pos, s->xbest, n * sizeof(double));
  if (!(fbest < ftol))
    res = vx__fail(VX_ERR_NOT_CONVERGED,
                   "GSL %s: max force %.3g above tolerance %.3g after %d iterations: %s",
                   cg ? "conjugate_pr" : "vector_bfgs2", fbest, ftol, it, why);
done:
  if (m) gsl_multimin_fdfminimizer_free(m);
  if (x) gsl_vector_free(x);
  return res;
}
