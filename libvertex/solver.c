/* Solver objects: options, dispatch to the methods, shared helpers. */
#include "solver_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define VX_DEFAULT_FORCE_TOL 1e-10 /* K A0^{3/2}, solver.md */
#define VX_DEFAULT_NEWTON_ITER 200
#define VX_DEFAULT_FIRE_DT 0.05

void vx_solver_options_init(vx_solver_options *o)
{
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->struct_size = sizeof *o;
  o->method = VX_METHOD_NEWTON;
  o->force_tolerance = VX_DEFAULT_FORCE_TOL;
  o->max_iterations = 0;
  o->ordering = VX_ORDERING_AMD;
  o->reuse_ordering = 0;
  o->saddle_check = 1;
  o->fire_dt = VX_DEFAULT_FIRE_DT;
  o->fire_dt_max = 10 * VX_DEFAULT_FIRE_DT;
  o->lagged_factor = 1;
  o->max_pcg_iterations = 12;
}

const char *vx_method_name(vx_method m)
{
  switch (m) {
  case VX_METHOD_NEWTON: return "newton";
  case VX_METHOD_FIRE: return "fire";
  case VX_METHOD_FIRE2: return "fire2";
  case VX_METHOD_BFGS: return "bfgs";
  case VX_METHOD_CG: return "cg";
  }
  return "unknown";
}

static vx_status vx__validate_options(const vx_solver_options *o)
{
  if (o->struct_size < sizeof(vx_solver_options))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_solver_options.struct_size is %zu, expected %zu: call "
                    "vx_solver_options_init()",
                    o->struct_size, sizeof(vx_solver_options));
  if (o->method != VX_METHOD_NEWTON && o->method != VX_METHOD_FIRE &&
      o->method != VX_METHOD_FIRE2 && o->method != VX_METHOD_BFGS && o->method != VX_METHOD_CG)
    return vx__fail(VX_ERR_INVALID_ARG, "unknown solver method %d", (int)o->method);
  if (!(o->force_tolerance > 0) || !isfinite(o->force_tolerance))
    return vx__fail(VX_ERR_INVALID_ARG, "force_tolerance = %g must be finite and > 0",
                    o->force_tolerance);
  if (o->max_iterations < 0)
    return vx__fail(VX_ERR_INVALID_ARG, "max_iterations = %d must be >= 0 (0 = default)",
                    o->max_iterations);
  if (o->ordering < VX_ORDERING_AUTO || o->ordering > VX_ORDERING_NATURAL)
    return vx__fail(VX_ERR_INVALID_ARG, "unknown ordering %d", (int)o->ordering);
  if (!(o->fire_dt > 0) || !isfinite(o->fire_dt) || !(o->fire_dt_max >= o->fire_dt) ||
      !isfinite(o->fire_dt_max))
    return vx__fail(VX_ERR_INVALID_ARG, "need 0 < fire_dt = %g <= fire_dt_max = %g", o->fire_dt,
                    o->fire_dt_max);
  if (!(o->stop_bond_length >= 0) || !isfinite(o->stop_bond_length))
    return vx__fail(VX_ERR_INVALID_ARG, "stop_bond_length = %g must be finite and >= 0",
                    o->stop_bond_length);
  if (o->max_pcg_iterations < 0)
    return vx__fail(VX_ERR_INVALID_ARG, "max_pcg_iterations = %d must be >= 0",
                    o->max_pcg_iterations);
  return VX_OK;
}

vx_status vx_solver_create(vx_solver **out, const vx_solver_options *opts)
{
  vx_solver *s;
  vx_solver_options o;
  vx_status st;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_solver_create: out is NULL");
  *out = NULL;
  if (opts) {
    if (opts->struct_size < sizeof(vx_solver_options))
      return vx__validate_options(opts);
    o = *opts;
  } else {
    vx_solver_options_init(&o);
  }
  if ((st = vx__validate_options(&o)) != VX_OK) return st;
  s = vx__calloc(1, sizeof *s);
  if (!s) return vx__fail(VX_ERR_NOMEM, "out of memory allocating a solver");
  s->opt = o;
  *out = s;
  return VX_OK;
}

void vx_solver_destroy(vx_solver *s)
{
  if (!s) return;
  vx__newton_free(s);
  vx__free(s->short_skip);
  vx__free(s->g);
  vx__free(s->p);
  vx__free(s->x0);
  vx__free(s->xbest);
  vx__free(s->gtmp);
  vx__free(s->v);
  vx__free(s->r);
  vx__free(s->z);
  vx__free(s->q);
  vx__free(s);
}

void vx_solver_get_options(const vx_solver *s, vx_solver_options *o)
{
  /* only the layout of the caller's struct_size (docs/api-stability.md);
   * an unknown size is left alone */
  static const size_t layouts[] = {sizeof(vx_solver_options)};
  if (s && o && vx__layout_size(o->struct_size, layouts, 1) != 0)
    (void)vx__result_out(NULL, "vx_solver_options", o, &s->opt, layouts, 1);
}

vx_status vx_solver_set_tolerance(vx_solver *s, double tol)
{
  if (!s) return vx__fail(VX_ERR_INVALID_ARG, "vx_solver_set_tolerance: solver is NULL");
  if (!(tol > 0) || !isfinite(tol))
    return vx__fail(VX_ERR_INVALID_ARG, "force tolerance %g must be finite and > 0", tol);
  s->opt.force_tolerance = tol;
  return VX_OK;
}

/* Bonds shorter than this fraction of the mean bond length are reported as
 * collapsing when a relaxation fails. */
#define VX_COLLAPSE_FRACTION 1e-3

/* Append to the failure message the most likely reason a minimum does not
 * exist: a bond shrinking to zero length, which only a T1 resolves. */
static void vx__collapse_note(const vx_network *net)
{
  double mean = 0, lmin = INFINITY, l[2];
  size_t b, bmin = 0;
  for (b = 0; b < net->nb; b++) {
    double d;
    vx__bond_vector(net, (int)b, l);
    d = hypot(l[0], l[1]);
    mean += d;
    if (d < lmin) {
      lmin = d;
      bmin = b;
    }
  }
  if (!net->nb) return;
  mean /= (double)net->nb;
  if (!(lmin < VX_COLLAPSE_FRACTION * mean)) return;
  vx__fail(VX_ERR_NOT_CONVERGED,
           "%s; bond %zu (tension %.4g) is collapsing to length %.3g (mean bond %.3g): no "
           "minimum exists at finite bond length, a T1 transition is needed",
           vx_last_error(), bmin, net->tension[bmin], lmin, mean);
}

static vx_status vx__relax_dispatch(vx_solver *s, vx_network *net, vx_relax_stats *st)
{
  switch (s->opt.method) {
  case VX_METHOD_NEWTON: return vx__relax_newton(s, net, st);
  case VX_METHOD_FIRE:
  case VX_METHOD_FIRE2:
    return vx__relax_fire(s, net, st, s->opt.method == VX_METHOD_FIRE2, s->opt.max_iterations,
                          s->opt.force_tolerance);
  case VX_METHOD_BFGS:
  case VX_METHOD_CG: return vx__relax_gsl(s, net, st, s->opt.method == VX_METHOD_CG);
  }
  return vx__fail(VX_ERR_INVALID_ARG, "unknown method %d", (int)s->opt.method);
}

/* The layouts of vx_relax_stats of this SOVERSION (vx__layout_size):
 * append the size of the current one before a field is added. */
static const size_t vx__relax_stats_layouts[] = {sizeof(vx_relax_stats)};
#define VX_RELAX_STATS_LAYOUTS \
  (sizeof vx__relax_stats_layouts / sizeof vx__relax_stats_layouts[0])

vx_status vx_solver_relax(vx_solver *s, vx_network *net, vx_relax_stats *stats)
{
  vx_relax_stats st;
  vx_status r;
  double t0 = vx__now();
  size_t c = 0, v;
  if (!s || !net) return vx__fail(VX_ERR_INVALID_ARG, "vx_solver_relax: NULL argument");
  if (stats && vx__layout_size(stats->struct_size, vx__relax_stats_layouts,
                               VX_RELAX_STATS_LAYOUTS) == 0)
    return vx__result_out("vx_solver_relax", "vx_relax_stats", stats, stats,
                          vx__relax_stats_layouts, VX_RELAX_STATS_LAYOUTS);
  memset(&st, 0, sizeof st);
  st.struct_size = sizeof st;
  st.short_bond = -1;
  for (v = 0; v < net->nv; v++)
    if (!isfinite(net->pos[2 * v]) || !isfinite(net->pos[2 * v + 1]))
      return vx__fail(VX_ERR_NUMERIC, "vertex %zu (id %ld) has a non-finite position", v,
                      net->vid[v]);
  for (v = 0; v < net->nb; v++)
    if (!isfinite(net->tension[v]))
      return vx__fail(VX_ERR_NUMERIC, "bond %zu has a non-finite tension", v);
  {
    double a = vx__min_cell_area(net, &c);
    if (!(a > 0))
      return vx__fail(a == a ? VX_ERR_TOPOLOGY : VX_ERR_NUMERIC,
                      "cell %zu (id %ld) has non-positive area %g on entry to the solver", c,
                      net->cid[c], a);
  }
  if ((r = vx__solver_work(s, net->nv)) != VX_OK) return r;
  {
    /* the early stop on short bonds applies to bonds that become short in
     * this relaxation; one already short on entry (that the topology step
     * could not merge) must not stop every relaxation, but it must not
     * disable the stop for the others either: a second bond collapsing in
     * the same relaxation has no minimum at finite length */
    double lmin = s->opt.stop_bond_length;
    s->short_skip_on = 0;
    if (lmin > 0 && vx__short_bond(net, lmin) >= 0) {
      size_t b;
      if (net->nb > s->short_skip_cap) {
        unsigned char *f = vx__realloc_array(s->short_skip, net->nb, 1);
        if (!f) return vx__fail(VX_ERR_NOMEM, "out of memory for the short-bond flags");
        s->short_skip = f;
        s->short_skip_cap = net->nb;
      }
      for (b = 0; b < net->nb; b++) {
        double l[2];
        vx__bond_vector(net, (int)b, l);
        s->short_skip[b] = l[0] * l[0] + l[1] * l[1] < lmin * lmin;
      }
      s->short_skip_on = 1;
    }
    r = vx__relax_dispatch(s, net, &st);
    s->short_skip_on = 0;
  }
  if (r == VX_ERR_NOT_CONVERGED && st.short_bond < 0) vx__collapse_note(net);
  /* keep vertices wrapped (bond vectors unchanged) */
  if (r == VX_OK || r == VX_ERR_NOT_CONVERGED) {
    vx_status w = vx__wrap_all(net);
    if (w != VX_OK) r = w;
  }
  st.energy = vx__energy_gradient(net, s->g);
  st.max_force = vx__max_force(net->nv, s->g);
  st.seconds = vx__now() - t0;
  if (stats) {
    vx_status w = vx__result_out("vx_solver_relax", "vx_relax_stats", stats, &st,
                                 vx__relax_stats_layouts, VX_RELAX_STATS_LAYOUTS);
    if (w != VX_OK) return w; /* not reached: the size was checked on entry */
  }
  return r;
}
