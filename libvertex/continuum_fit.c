/* Least-squares fits of the continuum models with GSL multifit_nlinear
 * (trust region, Levenberg-Marquardt): time series (paper Figs. 4, 6),
 * steady states against rate (Fig. 5, Table II), the reduced anisotropic
 * steady state (Fig. 7, Table III) and stress magnitudes (Fig. 9).
 * One engine for all (continuum_fit_engine.c). */
#include "continuum_internal.h"

#include <math.h>
#include <string.h>

/* Default integrator tolerance inside series fits: well below any data
 * noise, and smooth enough in the parameters for the finite differences. */
#define VX__FIT_ODE_TOL 1e-11

void vx_continuum_fit_options_init(vx_continuum_fit_options *opts)
{
  if (!opts) return;
  opts->struct_size = sizeof *opts;
  opts->free_params = 0;
  opts->max_iterations = 200;
  opts->xtol = 1e-10;
  opts->gtol = 1e-10;
  opts->step_tol = 1e-3;
  opts->integrate = NULL;
}

void vx_continuum_series_init(vx_continuum_series *series)
{
  if (!vx__struct_init(series, sizeof *series)) return;
  series->schedule.mode = VX_BOX_PURE_SHEAR;
  series->schedule.rate = 0.0;
  series->schedule.t_on = -HUGE_VAL;
  series->schedule.t_off = HUGE_VAL;
}

void vx_continuum_steady_data_init(vx_continuum_steady_data *data)
{
  if (!vx__struct_init(data, sizeof *data)) return;
  data->mode = VX_BOX_SIMPLE_SHEAR;
}

void vx_continuum_reduced_data_init(vx_continuum_reduced_data *data)
{
  if (!vx__struct_init(data, sizeof *data)) return;
}

void vx_continuum_stress_data_init(vx_continuum_stress_data *data)
{
  if (!vx__struct_init(data, sizeof *data)) return;
}

/* ---- validation ------------------------------------------------------ */

static vx_status vx__check_fit_options(const vx_continuum_fit_options *opts, vx_continuum_fit_options *o,
                                       const char *fn)
{
  vx_status st;
  if (!opts) {
    vx_continuum_fit_options_init(o);
    return VX_OK;
  }
  if ((st = vx__struct_size_check(fn, "vx_continuum_fit_options", opts->struct_size,
                                   sizeof(vx_continuum_fit_options), 0)) != VX_OK)
    return st;
  *o = *opts;
  if (o->max_iterations < 1) return vx__fail(VX_ERR_INVALID_ARG, "%s: max_iterations must be >= 1", fn);
  if (!isfinite(o->xtol) || !(o->xtol > 0.0) || !isfinite(o->gtol) || o->gtol < 0.0 ||
      !isfinite(o->step_tol) || o->step_tol < 0.0)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: xtol = %g must be > 0, gtol = %g and step_tol = %g >= 0 (all finite)", fn,
                    o->xtol, o->gtol, o->step_tol);
  if (o->free_params >> VX_PARAM_COUNT)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: free_params 0x%lx has bits beyond VX_PARAM_COUNT", fn,
                    o->free_params);
  return VX_OK;
}

/* Expand a free-parameter mask into a list, checking each against the
 * allowed mask; the message names the first offender. */
static vx_status vx__param_list(unsigned long mask, unsigned long allowed, const char *why,
                                vx_continuum_param *list, size_t *np, const char *fn)
{
  int i;
  *np = 0;
  if (!mask) return vx__fail(VX_ERR_INVALID_ARG, "%s: no free parameters (%s)", fn, why);
  for (i = 0; i < VX_PARAM_COUNT; i++) {
    if (!(mask & VX_PARAM_BIT(i))) continue;
    if (!(allowed & VX_PARAM_BIT(i)))
      return vx__fail(VX_ERR_INVALID_ARG, "%s: parameter %s cannot be fitted here (%s)", fn,
                      vx__continuum_params[i].name, why);
    if (*np == VX_FIT_MAX_PARAMS)
      return vx__fail(VX_ERR_INVALID_ARG, "%s: more than VX_FIT_MAX_PARAMS = %d free parameters", fn,
                      VX_FIT_MAX_PARAMS);
    list[(*np)++] = (vx_continuum_param)i;
  }
  return VX_OK;
}

/* Parameters of r (rate_params) and of sigma (stress_params) of a kind. */
static unsigned long vx__kind_params(vx_continuum_kind kind, int stress)
{
  unsigned long m = 0;
  int i;
  for (i = 0; i < VX_PARAM_COUNT; i++) {
    const vx__param_info *pi = &vx__continuum_params[i];
    if (pi->in_reduced || !(pi->kinds & VX__KIND_BIT(kind))) continue;
    if (pi->stress_param == stress) m |= VX_PARAM_BIT(i);
  }
  return m;
}

static vx_status vx__check_array(const double *a, size_t n, int positive, const char *name,
                                 const char *fn)
{
  size_t i;
  for (i = 0; i < n; i++) {
    if (!isfinite(a[i]) || (positive && !(a[i] > 0.0)))
      return vx__fail(VX_ERR_INVALID_ARG, "%s: %s[%zu] = %g must be finite%s", fn, name, i, a[i],
                      positive ? " and > 0" : "");
  }
  return VX_OK;
}

/* What the checks of a fit's arguments gather for the fit: the options
 * (with their defaults), the residuals counted, whether all of them come
 * with an uncertainty, and the free parameters. */
typedef struct vx__fit_plan {
  vx_continuum_fit_options o;
  size_t n;      /* residuals */
  int all_sigma; /* every residual has its sigma */
  vx_continuum_param params[VX_FIT_MAX_PARAMS];
  size_t p; /* free parameters */
} vx__fit_plan;

/* An empty plan with the options checked (NULL: the defaults). */
static vx_status vx__plan_init(vx__fit_plan *P, const vx_continuum_fit_options *opts,
                               const char *fn)
{
  P->n = 0;
  P->all_sigma = 1;
  P->p = 0;
  return vx__check_fit_options(opts, &P->o, fn);
}

/* Data array with optional uncertainties: both checked, its residuals
 * counted in the plan. */
static vx_status vx__check_pair(const double *y, const double *sig, size_t n, const char *name,
                                const char *signame, vx__fit_plan *P, const char *fn)
{
  vx_status st;
  if (!y) {
    if (sig)
      return vx__fail(VX_ERR_INVALID_ARG, "%s: %s given without %s", fn, signame, name);
    return VX_OK;
  }
  st = vx__check_array(y, n, 0, name, fn);
  if (st == VX_OK && sig) st = vx__check_array(sig, n, 1, signame, fn);
  if (st != VX_OK) return st;
  if (!sig) P->all_sigma = 0;
  P->n += n;
  return VX_OK;
}

static void vx__set_model_params(vx_continuum_model *m, const vx_continuum_param *params,
                                 size_t p, const double *x)
{
  size_t j;
  for (j = 0; j < p; j++)
    memcpy((char *)m + vx__continuum_params[params[j]].offset, &x[j], sizeof(double));
}

static void vx__get_model_params(const vx_continuum_model *m, const vx_continuum_param *params,
                                 size_t p, double *x)
{
  size_t j;
  for (j = 0; j < p; j++)
    memcpy(&x[j], (const char *)m + vx__continuum_params[params[j]].offset, sizeof(double));
}

/* Fit the plan's free parameters of `model` with the residual function
 * `resid` on its residuals: set up the problem, run the trust region from
 * the model's current values, write the result back on success. Shared by
 * the model-based fit entry points. */
static vx_status vx__fit_model(vx_continuum_fit_result *result, vx_continuum_model *model,
                               const vx__fit_plan *P, vx__resid_fn resid, void *ctx,
                               const char *fn)
{
  double x[VX_FIT_MAX_PARAMS];
  vx__fit F;
  vx_status st = vx__fit_alloc(&F, P->n, P->p, fn);
  if (st == VX_OK) {
    F.fn = resid;
    F.ctx = ctx;
    vx__get_model_params(model, P->params, P->p, x);
    st = vx__fit_run(result, &F, x, P->params, &P->o, P->all_sigma, fn);
    if (st == VX_OK) vx__set_model_params(model, P->params, P->p, x);
  }
  vx__fit_release(&F);
  return st;
}

/* The plan's free parameters: the list of mask, checked against allowed as
 * vx__param_list does, and fewer than its residuals. */
static vx_status vx__free_params(vx__fit_plan *P, unsigned long mask, unsigned long allowed,
                                 const char *why, const char *fn)
{
  vx_status st = vx__param_list(mask, allowed, why, P->params, &P->p, fn);
  if (st != VX_OK) return st;
  if (P->n <= P->p)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: %zu residuals for %zu free parameters: need more residuals than "
                    "parameters",
                    fn, P->n, P->p);
  return VX_OK;
}

/* The checks a fit of one data struct starts with: result and data given,
 * the fit options (into the plan P, started here) and the data's
 * struct_size (data_size, read by the caller where data is not NULL)
 * against the size this library knows (init: the data's _init function,
 * named in the message). */
static vx_status vx__check_fit_data(const vx_continuum_fit_result *result, const void *data,
                                    size_t data_size, size_t expected, const char *init,
                                    const vx_continuum_fit_options *opts, vx__fit_plan *P,
                                    const char *fn)
{
  vx_status st;
  if (!result || !data)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: result and data must not be NULL", fn);
  if ((st = vx__plan_init(P, opts, fn)) != VX_OK) return st;
  if (data_size < expected)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: data.struct_size is %zu, expected %zu: call %s()", fn,
                    data_size, expected, init);
  return VX_OK;
}

/* vx__check_fit_data on data of the given struct type (its _init function
 * named in the message). */
#define VX__CHECK_FIT_DATA(result, data, type, opts, P, fn)                                    \
  vx__check_fit_data(result, data, (data) ? (data)->struct_size : 0, sizeof(type), #type "_init", \
                     opts, P, fn)

/* The start of the fits of a model to one data struct: vx__check_fit_data
 * (the macro above), then the model. */
#define VX__CHECK_MODEL_FIT(result, model, data, type, opts, P, fn)                              \
  vx__check_model_fit(VX__CHECK_FIT_DATA(result, data, type, opts, P, fn), model, fn)
static vx_status vx__check_model_fit(vx_status st, const vx_continuum_model *model, const char *fn)
{
  return st == VX_OK ? vx__continuum_check_model(model, fn) : st;
}

/* The default free set of the rate fits (series, steady states) of a model
 * kind; the anisotropic nonlinear model has none. */
static vx_status vx__default_rate_params(vx_continuum_kind kind, unsigned long *mask,
                                         const char *fn)
{
  switch (kind) {
  case VX_MODEL_LINEAR: *mask = VX_PARAM_BIT(VX_PARAM_K1); return VX_OK;
  case VX_MODEL_NONLINEAR: *mask = VX_PARAM_BIT(VX_PARAM_K1) | VX_PARAM_BIT(VX_PARAM_K3); return VX_OK;
  case VX_MODEL_ANISOTROPIC_LINEAR:
    *mask = VX_PARAM_BIT(VX_PARAM_K1) | VX_PARAM_BIT(VX_PARAM_LAMBDA0);
    return VX_OK;
  default:
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: the anisotropic nonlinear model has no default free set: set "
                    "free_params",
                    fn);
  }
}

/* The default free set of the stress fits of a model kind. */
static unsigned long vx__default_stress_params(vx_continuum_kind kind)
{
  switch (kind) {
  case VX_MODEL_ANISOTROPIC_NONLINEAR:
    return VX_PARAM_BIT(VX_PARAM_XI0) | VX_PARAM_BIT(VX_PARAM_XI1) | VX_PARAM_BIT(VX_PARAM_CHI0);
  case VX_MODEL_ANISOTROPIC_LINEAR: return VX_PARAM_BIT(VX_PARAM_MU_S) | VX_PARAM_BIT(VX_PARAM_ZETA);
  default: return VX_PARAM_BIT(VX_PARAM_MU_S);
  }
}

static double vx__resid(double y, const double *sig, size_t i, double model)
{
  return (y - model) / (sig ? sig[i] : 1.0);
}

/* What the residual functions of the model fits see: the model with its
 * fixed parameters, the free ones, and the data (of the fit's type). */
typedef struct vx__model_ctx {
  vx_continuum_model model;
  const vx_continuum_param *params;
  size_t p;
  const void *d;
} vx__model_ctx;

static void vx__ctx_init(vx__model_ctx *ctx, const vx_continuum_model *model,
                         const vx__fit_plan *P, const void *d)
{
  ctx->model = *model;
  ctx->params = P->params;
  ctx->p = P->p;
  ctx->d = d;
}

/* vx__fit_model with the residuals of a vx__model_ctx on the data d. */
static vx_status vx__fit_model_to(vx_continuum_fit_result *result, vx_continuum_model *model,
                                  const vx__fit_plan *P, vx__resid_fn resid, const void *d,
                                  const char *fn)
{
  vx__model_ctx ctx;
  vx__ctx_init(&ctx, model, P, d);
  return vx__fit_model(result, model, P, resid, &ctx, fn);
}

/* The model at the free parameters x (in *m) and prepared (in *c); returns
 * the fit's data. */
static const void *vx__ctx_model(const vx__model_ctx *ctx, const double *x,
                                 vx_continuum_model *m, vx__cmodel *c)
{
  *m = ctx->model;
  vx__set_model_params(m, ctx->params, ctx->p, x);
  vx__continuum_prepare(c, m);
  return ctx->d;
}

/* ---- time series (Figs. 4, 6) --------------------------------------- */

typedef struct vx__series_ctx {
  vx__model_ctx base; /* d unused */
  const vx_continuum_series *const *series;
  size_t n_series;
  vx_continuum_integrate_options iopt;
  vx_nematic *q;
} vx__series_ctx;

static vx_status vx__series_resid(void *vctx, const double *x, double *f)
{
  vx__series_ctx *ctx = (vx__series_ctx *)vctx;
  vx_continuum_model m;
  vx__cmodel c;
  size_t s, i, k = 0;
  vx__ctx_model(&ctx->base, x, &m, &c);
  for (s = 0; s < ctx->n_series; s++) {
    const vx_continuum_series *ser = ctx->series[s];
    vx_status st = vx__continuum_integrate(ctx->q, &c, &ser->schedule, ser->q0, ser->t0, ser->t,
                                           ser->count, &ctx->iopt);
    if (st != VX_OK) return st;
    for (i = 0; i < ser->count; i++) {
      double sa = 0.0, sb = 0.0;
      if (ser->q_xx) f[k++] = vx__resid(ser->q_xx[i], ser->q_xx_sigma, i, ctx->q[i].xx);
      if (ser->q_xy) f[k++] = vx__resid(ser->q_xy[i], ser->q_xy_sigma, i, ctx->q[i].xy);
      if (ser->stress_xx || ser->stress_xy) vx__continuum_sigma(&c, ctx->q[i].xx, ctx->q[i].xy, &sa, &sb);
      if (ser->stress_xx) f[k++] = vx__resid(ser->stress_xx[i], ser->stress_xx_sigma, i, sa);
      if (ser->stress_xy) f[k++] = vx__resid(ser->stress_xy[i], ser->stress_xy_sigma, i, sb);
    }
  }
  return VX_OK;
}

static vx_status vx__check_series(const vx_continuum_series *s, size_t idx, vx__fit_plan *P,
                                  int *has_stress, size_t *max_count, const char *fn)
{
  vx_status st;
  size_t i, before = P->n;
  if (!s) return vx__fail(VX_ERR_INVALID_ARG, "%s: series[%zu] is NULL", fn, idx);
  if (s->struct_size < sizeof(vx_continuum_series))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: series[%zu].struct_size is %zu, expected %zu: call vx_continuum_series_init()",
                    fn, idx, s->struct_size, sizeof(vx_continuum_series));
  st = vx__continuum_check_schedule(&s->schedule, fn);
  if (st != VX_OK) return st;
  if (!isfinite(s->q0.xx) || !isfinite(s->q0.xy) || !isfinite(s->t0))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: series[%zu] q0 and t0 must be finite", fn, idx);
  if (s->count < 1 || !s->t)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: series[%zu] has no samples (count %zu, t %s)", fn, idx,
                    s->count, s->t ? "set" : "NULL");
  for (i = 0; i < s->count; i++) {
    double prev = i ? s->t[i - 1] : s->t0;
    if (!isfinite(s->t[i]) || s->t[i] < prev)
      return vx__fail(VX_ERR_INVALID_ARG,
                      "%s: series[%zu].t[%zu] = %g must be finite and >= %g (non-decreasing, >= t0)",
                      fn, idx, i, s->t[i], prev);
  }
  st = vx__check_pair(s->q_xx, s->q_xx_sigma, s->count, "q_xx", "q_xx_sigma", P, fn);
  if (st == VX_OK)
    st = vx__check_pair(s->q_xy, s->q_xy_sigma, s->count, "q_xy", "q_xy_sigma", P, fn);
  if (st == VX_OK)
    st = vx__check_pair(s->stress_xx, s->stress_xx_sigma, s->count, "stress_xx", "stress_xx_sigma",
                        P, fn);
  if (st == VX_OK)
    st = vx__check_pair(s->stress_xy, s->stress_xy_sigma, s->count, "stress_xy", "stress_xy_sigma",
                        P, fn);
  if (st != VX_OK) return st;
  if (P->n == before)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: series[%zu] has no measured component", fn, idx);
  if (s->stress_xx || s->stress_xy) *has_stress = 1;
  if (s->count > *max_count) *max_count = s->count;
  return VX_OK;
}

vx_status vx_continuum_fit_series(vx_continuum_fit_result *result, vx_continuum_model *model,
                                  const vx_continuum_series *const *series, size_t n_series,
                                  const vx_continuum_fit_options *opts)
{
  static const char fn[] = "vx_continuum_fit_series";
  vx__fit_plan P;
  vx__series_ctx ctx;
  size_t max_count = 0, s;
  int has_stress = 0;
  unsigned long allowed, mask;
  vx_status st;

  if (!result || !series) return vx__fail(VX_ERR_INVALID_ARG, "%s: result and series must not be NULL", fn);
  if (n_series < 1) return vx__fail(VX_ERR_INVALID_ARG, "%s: n_series must be >= 1", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__plan_init(&P, opts, fn);
  if (st != VX_OK) return st;
  for (s = 0; s < n_series; s++) {
    st = vx__check_series(series[s], s, &P, &has_stress, &max_count, fn);
    if (st != VX_OK) return st;
  }
  memset(&ctx, 0, sizeof ctx);
  if (P.o.integrate) {
    st = vx__continuum_check_integrate_options(P.o.integrate, fn);
    if (st != VX_OK) return st;
    ctx.iopt = *P.o.integrate;
  } else {
    vx_continuum_integrate_options_init(&ctx.iopt);
    ctx.iopt.abs_tolerance = VX__FIT_ODE_TOL;
    ctx.iopt.rel_tolerance = VX__FIT_ODE_TOL;
  }
  allowed = vx__kind_params(model->kind, 0) | (has_stress ? vx__kind_params(model->kind, 1) : 0);
  mask = P.o.free_params;
  if (!mask) {
    if ((st = vx__default_rate_params(model->kind, &mask, fn)) != VX_OK) return st;
    if (has_stress && model->kind == VX_MODEL_ANISOTROPIC_LINEAR) mask |= VX_PARAM_BIT(VX_PARAM_ZETA);
    if (has_stress) mask |= VX_PARAM_BIT(VX_PARAM_MU_S);
  }
  st = vx__free_params(&P, mask, allowed,
                       has_stress ? "a rate or stress parameter of the model kind"
                                  : "a rate parameter of the model kind; stress parameters need "
                                    "stress data",
                       fn);
  if (st != VX_OK) return st;

  vx__ctx_init(&ctx.base, model, &P, NULL);
  ctx.series = series;
  ctx.n_series = n_series;
  ctx.q = (vx_nematic *)vx__malloc_array(max_count, sizeof(vx_nematic));
  if (!ctx.q) st = vx__fail(VX_ERR_NOMEM, "%s: cannot allocate %zu samples", fn, max_count);
  else st = vx__fit_model(result, model, &P, vx__series_resid, &ctx, fn);
  vx__free(ctx.q);
  return st;
}

/* ---- steady states against rate (Fig. 5, Table II) ------------------ */

static vx_status vx__steady_resid(void *vctx, const double *x, double *f)
{
  vx_continuum_model m;
  vx__cmodel c;
  const vx_continuum_steady_data *d = vx__ctx_model(vctx, x, &m, &c);
  size_t i, k = 0;
  for (i = 0; i < d->count; i++) {
    double a, b;
    vx_status st;
    if (d->psi) {
      m.psi = d->psi[i];
      vx__continuum_prepare(&c, &m);
    }
    st = vx__continuum_steady_state(&c, d->mode, d->v0[i], &a, &b);
    if (st != VX_OK) return st;
    if (d->q_xx) f[k++] = vx__resid(d->q_xx[i], d->q_xx_sigma, i, a);
    if (d->q_xy) f[k++] = vx__resid(d->q_xy[i], d->q_xy_sigma, i, b);
  }
  return VX_OK;
}

vx_status vx_continuum_fit_steady(vx_continuum_fit_result *result, vx_continuum_model *model,
                                  const vx_continuum_steady_data *data, const vx_continuum_fit_options *opts)
{
  static const char fn[] = "vx_continuum_fit_steady";
  vx__fit_plan P;
  unsigned long mask;
  vx_status st;

  st = VX__CHECK_MODEL_FIT(result, model, data, vx_continuum_steady_data, opts, &P, fn);
  if (st != VX_OK) return st;
  if ((st = vx__box_mode_check(data->mode, 0, fn, "data.mode")) != VX_OK) return st;
  if (data->count < 1 || !data->v0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: no data points (count %zu)", fn, data->count);
  st = vx__check_array(data->v0, data->count, 0, "v0", fn);
  if (st == VX_OK && data->psi) st = vx__check_array(data->psi, data->count, 0, "psi", fn);
  if (st == VX_OK)
    st = vx__check_pair(data->q_xx, data->q_xx_sigma, data->count, "q_xx", "q_xx_sigma", &P,
                        fn);
  if (st == VX_OK)
    st = vx__check_pair(data->q_xy, data->q_xy_sigma, data->count, "q_xy", "q_xy_sigma", &P,
                        fn);
  if (st != VX_OK) return st;
  if (P.n == 0) return vx__fail(VX_ERR_INVALID_ARG, "%s: neither q_xx nor q_xy is given", fn);
  mask = P.o.free_params;
  if (!mask && (st = vx__default_rate_params(model->kind, &mask, fn)) != VX_OK) return st;
  if (data->psi && (mask & VX_PARAM_BIT(VX_PARAM_PSI)))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: psi is free but data.psi fixes it per point", fn);
  st = vx__free_params(&P, mask, vx__kind_params(model->kind, 0),
                       "a rate parameter of the model kind; steady states do not depend on the "
                       "stress law",
                       fn);
  if (st != VX_OK) return st;

  return vx__fit_model_to(result, model, &P, vx__steady_resid, data, fn);
}

/* ---- reduced anisotropic steady state (Fig. 7, Table III) ----------- */

typedef struct vx__reduced_ctx {
  vx_continuum_reduced reduced;
  const vx_continuum_param *params;
  size_t p;
  const vx_continuum_reduced_data *d;
} vx__reduced_ctx;

/* The reduced-struct field of an allowed parameter (vx__param_list checked it). */
static double *vx__reduced_field(vx_continuum_reduced *r, vx_continuum_param p)
{
  switch (p) {
  case VX_PARAM_BETA1: return &r->beta1;
  case VX_PARAM_BETA2: return &r->beta2;
  case VX_PARAM_BETA3: return &r->beta3;
  case VX_PARAM_BETA4: return &r->beta4;
  default: return &r->lambda0;
  }
}

static vx_status vx__reduced_resid(void *vctx, const double *x, double *f)
{
  vx__reduced_ctx *ctx = (vx__reduced_ctx *)vctx;
  const vx_continuum_reduced_data *d = ctx->d;
  vx_continuum_reduced r = ctx->reduced;
  size_t i, k = 0;
  for (i = 0; i < ctx->p; i++) *vx__reduced_field(&r, ctx->params[i]) = x[i];
  for (i = 0; i < d->count; i++) {
    double q, dphi;
    vx_status st = vx__continuum_reduced_ss(&r, d->psi[i], d->v0[i], &q, &dphi, NULL);
    if (st != VX_OK) return st;
    if (d->q) f[k++] = vx__resid(d->q[i], d->q_sigma, i, q);
    if (d->dphi) f[k++] = vx__resid(d->dphi[i], d->dphi_sigma, i, dphi);
  }
  return VX_OK;
}

vx_status vx_continuum_fit_reduced(vx_continuum_fit_result *result, vx_continuum_reduced *reduced,
                                   const vx_continuum_reduced_data *data,
                                   const vx_continuum_fit_options *opts)
{
  static const char fn[] = "vx_continuum_fit_reduced";
  const unsigned long allowed = VX_PARAM_BIT(VX_PARAM_BETA1) | VX_PARAM_BIT(VX_PARAM_BETA2) |
                                VX_PARAM_BIT(VX_PARAM_BETA3) | VX_PARAM_BIT(VX_PARAM_BETA4) |
                                VX_PARAM_BIT(VX_PARAM_LAMBDA0);
  vx__fit_plan P;
  double x[VX_FIT_MAX_PARAMS];
  vx__reduced_ctx ctx;
  vx__fit F;
  size_t j;
  vx_status st;

  st = VX__CHECK_FIT_DATA(result, data, vx_continuum_reduced_data, opts, &P, fn);
  if (st == VX_OK) st = vx__continuum_check_reduced(reduced, fn);
  if (st != VX_OK) return st;
  if (data->count < 1 || !data->v0 || !data->psi)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: need count >= 1 points with v0 and psi", fn);
  st = vx__check_array(data->v0, data->count, 0, "v0", fn);
  if (st == VX_OK) st = vx__check_array(data->psi, data->count, 0, "psi", fn);
  if (st == VX_OK)
    st = vx__check_pair(data->q, data->q_sigma, data->count, "q", "q_sigma", &P, fn);
  if (st == VX_OK)
    st = vx__check_pair(data->dphi, data->dphi_sigma, data->count, "dphi", "dphi_sigma", &P,
                        fn);
  if (st != VX_OK) return st;
  if (P.n == 0) return vx__fail(VX_ERR_INVALID_ARG, "%s: neither q nor dphi is given", fn);
  st = vx__free_params(&P, P.o.free_params ? P.o.free_params : allowed, allowed,
                       "only beta1..beta4 and lambda0", fn);
  if (st != VX_OK) return st;

  ctx.reduced = *reduced;
  ctx.params = P.params;
  ctx.p = P.p;
  ctx.d = data;
  st = vx__fit_alloc(&F, P.n, P.p, fn);
  if (st == VX_OK) {
    F.fn = vx__reduced_resid;
    F.ctx = &ctx;
    for (j = 0; j < P.p; j++) x[j] = *vx__reduced_field(&ctx.reduced, P.params[j]);
    st = vx__fit_run(result, &F, x, P.params, &P.o, P.all_sigma, fn);
    if (st == VX_OK)
      for (j = 0; j < P.p; j++) *vx__reduced_field(reduced, P.params[j]) = x[j];
  }
  vx__fit_release(&F);
  return st;
}

/* ---- stress magnitudes (Fig. 9; Fig. 5B) ----------------------------- */

static vx_status vx__stress_resid(void *vctx, const double *x, double *f)
{
  vx_continuum_model m;
  vx__cmodel c;
  const vx_continuum_stress_data *d = vx__ctx_model(vctx, x, &m, &c);
  size_t i;
  for (i = 0; i < d->count; i++) {
    double s = vx__continuum_sigma_magnitude(&c, d->q[i], d->dphi ? d->dphi[i] : 0.0);
    f[i] = vx__resid(d->stress[i], d->stress_sigma, i, s);
  }
  return VX_OK;
}

vx_status vx_continuum_fit_stress(vx_continuum_fit_result *result, vx_continuum_model *model,
                                  const vx_continuum_stress_data *data, const vx_continuum_fit_options *opts)
{
  static const char fn[] = "vx_continuum_fit_stress";
  vx__fit_plan P;
  size_t i;
  vx_status st;

  st = VX__CHECK_MODEL_FIT(result, model, data, vx_continuum_stress_data, opts, &P, fn);
  if (st != VX_OK) return st;
  if (data->count < 1 || !data->q || !data->stress)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: need count >= 1 points with q and stress", fn);
  st = vx__check_array(data->q, data->count, 0, "q", fn);
  for (i = 0; st == VX_OK && i < data->count; i++)
    if (data->q[i] < 0.0)
      st = vx__fail(VX_ERR_INVALID_ARG, "%s: q[%zu] = %g is a norm, must be >= 0", fn, i, data->q[i]);
  if (st == VX_OK && data->dphi) st = vx__check_array(data->dphi, data->count, 0, "dphi", fn);
  if (st == VX_OK)
    st = vx__check_pair(data->stress, data->stress_sigma, data->count, "stress", "stress_sigma", &P,
                        fn);
  if (st != VX_OK) return st;
  st = vx__free_params(&P,
                       P.o.free_params ? P.o.free_params : vx__default_stress_params(model->kind),
                       vx__kind_params(model->kind, 1),
                       "a stress parameter of the model kind", fn);
  if (st != VX_OK) return st;

  return vx__fit_model_to(result, model, &P, vx__stress_resid, data, fn);
}
