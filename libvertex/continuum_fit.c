/* Least-squares fits of the continuum models with GSL multifit_nlinear
 * (trust region, Levenberg-Marquardt): time series (paper Figs. 4, 6),
 * steady states against rate (Fig. 5, Table II), the reduced anisotropic
 * steady state (Fig. 7, Table III) and stress magnitudes (Fig. 9).
 *
 * One engine for all: a residual function r(x) = (data - model) / sigma of
 * the free parameters x, a central-difference Jacobian, GSL's trust-region
 * iteration with our own stopping loop (so a stall is told apart from a
 * converged fit), and the covariance (J^T J)^-1 at the solution. */
#include "continuum_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

/* Central-difference step h_j = VX__FD_REL (|x_j| + VX__FD_ABS): the
 * cube root of the double epsilon balances truncation (h^2) against
 * round-off (eps / h) of smooth residuals; the absolute part keeps h > 0
 * for parameters at 0 (rates are O(0.01 - 10) 1/tau). */
#define VX__FD_REL 6e-6
#define VX__FD_ABS 1e-2
/* Residuals of a trial point where the model has no stable state (or
 * cannot be integrated) are set to this multiple of 1 + max |f| at the
 * initial guess: the trial cost then exceeds every accepted cost, so the
 * trust region rejects the step and shrinks. */
#define VX__FIT_PENALTY 1e3
/* A free parameter counts as not determined by the data when the Cholesky
 * pivot of the column-normalised normal matrix D^-1 J^T J D^-1 (unit
 * diagonal) falls below this: its multiple correlation with the other
 * parameters exceeds 1 - 1e-9. Finite-difference noise in J (~1e-10
 * relative for closed forms, ~1e-5 for integrated series) stays far below
 * it for independent parameters. */
#define VX__RANK_TOL 1e-9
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
  if (!series) return;
  memset(series, 0, sizeof *series);
  series->struct_size = sizeof *series;
  series->schedule.mode = VX_BOX_PURE_SHEAR;
  series->schedule.rate = 0.0;
  series->schedule.t_on = -HUGE_VAL;
  series->schedule.t_off = HUGE_VAL;
}

void vx_continuum_steady_data_init(vx_continuum_steady_data *data)
{
  if (!data) return;
  memset(data, 0, sizeof *data);
  data->struct_size = sizeof *data;
  data->mode = VX_BOX_SIMPLE_SHEAR;
}

void vx_continuum_reduced_data_init(vx_continuum_reduced_data *data)
{
  if (!data) return;
  memset(data, 0, sizeof *data);
  data->struct_size = sizeof *data;
}

void vx_continuum_stress_data_init(vx_continuum_stress_data *data)
{
  if (!data) return;
  memset(data, 0, sizeof *data);
  data->struct_size = sizeof *data;
}

/* ---- the engine ----------------------------------------------------- */

typedef vx_status (*vx__resid_fn)(void *ctx, const double *x, double *f);

typedef struct vx__fit {
  vx__resid_fn fn;
  void *ctx;
  size_t n, p;
  double penalty;
  double *x;  /* p: scratch parameter vector */
  double *fp; /* n: residuals at x + h e_j */
  double *fm; /* n: residuals at x - h e_j */
  double *f0; /* n: residuals at x */
  size_t evals;
} vx__fit;

/* Residuals at x into f; VX_OK only if they are all finite. */
static vx_status vx__fit_eval(vx__fit *F, const double *x, double *f)
{
  vx_status st;
  size_t i;
  F->evals++;
  st = F->fn(F->ctx, x, f);
  if (st != VX_OK) return st;
  for (i = 0; i < F->n; i++)
    if (!isfinite(f[i])) return vx__fail(VX_ERR_NUMERIC, "residual %zu is not finite", i);
  return VX_OK;
}

static void vx__fit_from_gsl(vx__fit *F, const gsl_vector *x)
{
  size_t j;
  for (j = 0; j < F->p; j++) F->x[j] = gsl_vector_get(x, j);
}

static int vx__fit_f(const gsl_vector *x, void *params, gsl_vector *f)
{
  vx__fit *F = (vx__fit *)params;
  size_t i;
  vx__fit_from_gsl(F, x);
  if (vx__fit_eval(F, F->x, F->f0) != VX_OK) {
    for (i = 0; i < F->n; i++) gsl_vector_set(f, i, F->penalty);
    return GSL_SUCCESS;
  }
  for (i = 0; i < F->n; i++) gsl_vector_set(f, i, F->f0[i]);
  return GSL_SUCCESS;
}

static int vx__fit_df(const gsl_vector *x, void *params, gsl_matrix *J)
{
  vx__fit *F = (vx__fit *)params;
  size_t i, j;
  int have_f0 = -1; /* -1 unknown, 0 failed, 1 in F->f0 */
  int nonzero = 0;
  for (j = 0; j < F->p; j++) {
    double xj, h;
    int okp, okm;
    vx__fit_from_gsl(F, x);
    xj = F->x[j];
    h = VX__FD_REL * (fabs(xj) + VX__FD_ABS);
    F->x[j] = xj + h;
    okp = vx__fit_eval(F, F->x, F->fp) == VX_OK;
    F->x[j] = xj - h;
    okm = vx__fit_eval(F, F->x, F->fm) == VX_OK;
    if (!(okp && okm) && have_f0 < 0) {
      F->x[j] = xj;
      have_f0 = vx__fit_eval(F, F->x, F->f0) == VX_OK;
    }
    for (i = 0; i < F->n; i++) {
      double d = 0.0; /* a parameter whose neighbourhood has no valid model gives no direction */
      if (okp && okm)
        d = (F->fp[i] - F->fm[i]) / (2.0 * h);
      else if (okp && have_f0 == 1)
        d = (F->fp[i] - F->f0[i]) / h;
      else if (okm && have_f0 == 1)
        d = (F->f0[i] - F->fm[i]) / h;
      gsl_matrix_set(J, i, j, d);
      if (d != 0.0) nonzero = 1;
    }
  }
  /* GSL's QR solver calls the error handler for a Jacobian of rank 0
   * (gsl_linalg_QRPT_lssolve2): report it as a failed evaluation instead,
   * which the trust region returns to us. */
  return nonzero ? GSL_SUCCESS : GSL_EDOM;
}

/* Cholesky factor L of the column-normalised normal matrix
 * A = D^-1 J^T J D^-1 (D_j = |column j|) and b = D^-1 J^T f. Returns the
 * index + 1 of the first parameter that is not determined (zero column or
 * pivot below VX__RANK_TOL), or 0. */
typedef struct vx__normal {
  size_t p;
  double L[VX_FIT_MAX_PARAMS][VX_FIT_MAX_PARAMS];
  double D[VX_FIT_MAX_PARAMS];
  double b[VX_FIT_MAX_PARAMS];
} vx__normal;

static size_t vx__normal_factor(vx__normal *N, const gsl_matrix *J, const gsl_vector *f)
{
  size_t n = J->size1, p = J->size2, i, j, k;
  N->p = p;
  for (j = 0; j < p; j++) {
    double s = 0.0;
    for (i = 0; i < n; i++) s += gsl_matrix_get(J, i, j) * gsl_matrix_get(J, i, j);
    N->D[j] = sqrt(s);
    if (!(N->D[j] > 0.0) || !isfinite(N->D[j])) return j + 1;
  }
  for (j = 0; j < p; j++) {
    double bj = 0.0;
    for (i = 0; i < n; i++) bj += gsl_matrix_get(J, i, j) * gsl_vector_get(f, i);
    N->b[j] = bj / N->D[j];
    for (k = 0; k <= j; k++) {
      double a = 0.0;
      for (i = 0; i < n; i++) a += gsl_matrix_get(J, i, j) * gsl_matrix_get(J, i, k);
      N->L[j][k] = a / (N->D[j] * N->D[k]);
    }
  }
  for (j = 0; j < p; j++) { /* in-place Cholesky, lower triangle */
    double d = N->L[j][j];
    for (k = 0; k < j; k++) d -= N->L[j][k] * N->L[j][k];
    if (!(d > VX__RANK_TOL)) return j + 1;
    N->L[j][j] = sqrt(d);
    for (i = j + 1; i < p; i++) {
      double v = N->L[i][j];
      for (k = 0; k < j; k++) v -= N->L[i][k] * N->L[j][k];
      N->L[i][j] = v / N->L[j][j];
    }
  }
  return 0;
}

/* Gauss-Newton decrement g^T (J^T J)^-1 g = |L^-1 b|^2: the decrease of chi2
 * the full Gauss-Newton step predicts, and the squared length of that step
 * in units of the (absolute) standard errors. */
static double vx__normal_decrement(const vx__normal *N)
{
  double y[VX_FIT_MAX_PARAMS], s = 0.0;
  size_t i, k;
  for (i = 0; i < N->p; i++) {
    double v = N->b[i];
    for (k = 0; k < i; k++) v -= N->L[i][k] * y[k];
    y[i] = v / N->L[i][i];
    s += y[i] * y[i];
  }
  return s;
}

/* (J^T J)^-1 = D^-1 A^-1 D^-1 from the factor. */
static void vx__normal_inverse(const vx__normal *N, double C[VX_FIT_MAX_PARAMS][VX_FIT_MAX_PARAMS])
{
  double Li[VX_FIT_MAX_PARAMS][VX_FIT_MAX_PARAMS];
  size_t i, j, k, p = N->p;
  for (i = 0; i < p; i++) /* L^-1, lower triangular */
    for (j = 0; j <= i; j++) {
      double v = (i == j) ? 1.0 : 0.0;
      for (k = j; k < i; k++) v -= N->L[i][k] * Li[k][j];
      Li[i][j] = v / N->L[i][i];
    }
  for (i = 0; i < p; i++)
    for (j = 0; j < p; j++) {
      double v = 0.0;
      for (k = (i > j ? i : j); k < p; k++) v += Li[k][i] * Li[k][j];
      C[i][j] = v / (N->D[i] * N->D[j]);
    }
}

static void vx__result_header(vx_continuum_fit_result *res, const vx__fit *F,
                              const vx_continuum_param *params, const double *x)
{
  size_t j;
  memset(res, 0, sizeof *res);
  res->struct_size = sizeof *res;
  res->n_params = F->p;
  res->n_residuals = F->n;
  res->dof = F->n - F->p;
  for (j = 0; j < F->p; j++) {
    res->param[j] = params[j];
    res->value[j] = x[j];
  }
}

/* Converged in the sense of the step_tol option: the remaining Gauss-Newton
 * step is shorter than step_tol standard errors (scaled by the reduced chi2
 * for unit weights, like the errors themselves). */
static int vx__fit_small_step(gsl_multifit_nlinear_workspace *w, const vx_continuum_fit_options *o,
                              size_t dof, int absolute, double *dec_out)
{
  vx__normal N;
  gsl_vector *f = gsl_multifit_nlinear_residual(w);
  double chi2 = gsl_blas_dnrm2(f), dec, scale;
  chi2 *= chi2;
  *dec_out = HUGE_VAL;
  if (vx__normal_factor(&N, gsl_multifit_nlinear_jac(w), f) != 0) return 0;
  dec = vx__normal_decrement(&N);
  *dec_out = dec;
  scale = absolute ? 1.0 : chi2 / (double)dof;
  return dec <= o->step_tol * o->step_tol * scale;
}

/* Run the trust region from x (in/out) and fill *res. */
static vx_status vx__fit_run(vx_continuum_fit_result *res, vx__fit *F, double *x,
                             const vx_continuum_param *params, const vx_continuum_fit_options *o,
                             int absolute, const char *fn)
{
  gsl_multifit_nlinear_parameters fpar = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_fdf fdf;
  gsl_multifit_nlinear_workspace *w = NULL;
  gsl_matrix *J = NULL;
  gsl_vector_view xv, fv;
  vx__normal N;
  vx_status st = VX_OK;
  double fmax0 = 0.0, chi2 = 0.0, dec = HUGE_VAL, C[VX_FIT_MAX_PARAMS][VX_FIT_MAX_PARAMS];
  size_t i, j, iter = 0, bad;
  int gs, converged = 0, stalled = 0;

  st = vx__fit_eval(F, x, F->f0);
  if (st != VX_OK) {
    /* the cause is in the thread-local message, which vx__fail overwrites */
    char why[256];
    strncpy(why, vx_last_error(), sizeof why - 1);
    why[sizeof why - 1] = '\0';
    return vx__fail(st == VX_ERR_NO_STABLE_STATE ? st : VX_ERR_NUMERIC,
                    "%s: the model cannot be evaluated at the initial guess: %s", fn, why);
  }
  for (i = 0; i < F->n; i++) fmax0 = fmax(fmax0, fabs(F->f0[i]));
  F->penalty = VX__FIT_PENALTY * (1.0 + fmax0);

  /* n > p >= 1 was checked: gsl_multifit_nlinear_alloc calls the error
   * handler for n < p, and gsl_vector_view_array for length 0 */
  J = gsl_matrix_alloc(F->n, F->p);
  if (!J) return vx__fail(VX_ERR_NOMEM, "%s: cannot allocate the Jacobian", fn);
  /* every free parameter must move the residuals at the start (a zero
   * column would also make GSL's QR solver call the error handler when it is
   * the only one) */
  xv = gsl_vector_view_array(x, F->p);
  vx__fit_df(&xv.vector, F, J);
  for (j = 0; j < F->p; j++) {
    double s = 0.0;
    for (i = 0; i < F->n; i++) s += fabs(gsl_matrix_get(J, i, j));
    if (!(s > 0.0)) {
      st = vx__fail(VX_ERR_NUMERIC, "%s: parameter %s does not change the residuals at the initial guess",
                    fn, vx_continuum_param_name(params[j]));
      goto done;
    }
  }

  fdf.f = vx__fit_f;
  fdf.df = vx__fit_df;
  fdf.fvv = NULL;
  fdf.n = F->n;
  fdf.p = F->p;
  fdf.params = F;
  w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fpar, F->n, F->p);
  if (!w) {
    st = vx__fail(VX_ERR_NOMEM, "%s: GSL multifit_nlinear allocation failed", fn);
    goto done;
  }
  gs = gsl_multifit_nlinear_init(&xv.vector, &fdf, w);
  if (gs != GSL_SUCCESS) {
    st = vx__fail(VX_ERR_NUMERIC, "%s: GSL multifit_nlinear_init failed: %s", fn, gsl_strerror(gs));
    goto done;
  }
  while (!converged && iter < o->max_iterations) {
    int info = 0;
    gs = gsl_multifit_nlinear_iterate(w);
    iter++;
    if (gs == GSL_ENOPROG) {
      /* no trial step lowers the cost: the minimum at the round-off floor
       * of chi2, or a stall elsewhere */
      converged = vx__fit_small_step(w, o, F->n - F->p, absolute, &dec);
      stalled = !converged;
      break;
    }
    if (gs != GSL_SUCCESS) {
      st = vx__fail(VX_ERR_NUMERIC,
                    "%s: GSL multifit_nlinear_iterate failed (%s): the residuals do not depend "
                    "on the free parameters near the current point",
                    fn, gsl_strerror(gs));
      goto done;
    }
    converged = gsl_multifit_nlinear_test(o->xtol, o->gtol, 0.0, &info, w) == GSL_SUCCESS ||
                vx__fit_small_step(w, o, F->n - F->p, absolute, &dec);
  }
  for (j = 0; j < F->p; j++) x[j] = gsl_vector_get(gsl_multifit_nlinear_position(w), j);
  if (!converged) {
    double c = gsl_blas_dnrm2(gsl_multifit_nlinear_residual(w));
    vx__result_header(res, F, params, x);
    res->chi2 = c * c;
    res->reduced_chi2 = res->chi2 / (double)res->dof;
    res->errors_scaled = !absolute;
    res->iterations = iter;
    res->evaluations = F->evals;
    if (stalled)
      st = vx__fail(VX_ERR_NOT_CONVERGED,
                    "%s: the trust region stalled after %zu iterations away from a minimum (the "
                    "remaining Gauss-Newton step is %.3g standard errors, step_tol %g; chi2 %.6g)",
                    fn, iter, sqrt(dec), o->step_tol, res->chi2);
    else
      st = vx__fail(VX_ERR_NOT_CONVERGED,
                    "%s: not converged in max_iterations = %zu (xtol %g, gtol %g, step_tol %g; "
                    "chi2 %.6g)",
                    fn, o->max_iterations, o->xtol, o->gtol, o->step_tol, res->chi2);
    goto done;
  }
  /* Residuals and Jacobian at the solution (accepted points are valid: a
   * penalised trial always costs more than the initial guess) */
  st = vx__fit_eval(F, x, F->f0);
  if (st != VX_OK) {
    char why[256];
    strncpy(why, vx_last_error(), sizeof why - 1);
    why[sizeof why - 1] = '\0';
    st = vx__fail(VX_ERR_NUMERIC, "%s: the model cannot be evaluated at the solution: %s", fn, why);
    goto done;
  }
  for (i = 0; i < F->n; i++) chi2 += F->f0[i] * F->f0[i];
  xv = gsl_vector_view_array(x, F->p);
  vx__fit_df(&xv.vector, F, J);
  fv = gsl_vector_view_array(F->f0, F->n);
  bad = vx__normal_factor(&N, J, &fv.vector);
  if (bad) {
    st = vx__fail(VX_ERR_NUMERIC,
                  "%s: parameter %s is not determined by the data (Jacobian rank deficient at the "
                  "solution: multiple correlation with the others > 1 - %g)",
                  fn, vx_continuum_param_name(params[bad - 1]), VX__RANK_TOL);
    goto done;
  }
  vx__normal_inverse(&N, C);
  vx__result_header(res, F, params, x);
  res->chi2 = chi2;
  res->reduced_chi2 = chi2 / (double)res->dof;
  res->errors_scaled = !absolute;
  res->iterations = iter;
  res->evaluations = F->evals;
  for (i = 0; i < F->p; i++) {
    double scale = absolute ? 1.0 : res->reduced_chi2;
    for (j = 0; j < F->p; j++) res->covariance[i][j] = C[i][j] * scale;
    res->std_error[i] = sqrt(C[i][i] * scale);
  }
  st = VX_OK;
done:
  if (J) gsl_matrix_free(J);
  if (w) gsl_multifit_nlinear_free(w);
  return st;
}

/* Allocate the engine's scratch arrays. */
static vx_status vx__fit_alloc(vx__fit *F, size_t n, size_t p, const char *fn)
{
  memset(F, 0, sizeof *F);
  F->n = n;
  F->p = p;
  F->x = (double *)vx__malloc_array(p, sizeof(double));
  F->fp = (double *)vx__malloc_array(n, sizeof(double));
  F->fm = (double *)vx__malloc_array(n, sizeof(double));
  F->f0 = (double *)vx__malloc_array(n, sizeof(double));
  if (!F->x || !F->fp || !F->fm || !F->f0)
    return vx__fail(VX_ERR_NOMEM, "%s: cannot allocate %zu residuals", fn, n);
  return VX_OK;
}

static void vx__fit_release(vx__fit *F)
{
  vx__free(F->x);
  vx__free(F->fp);
  vx__free(F->fm);
  vx__free(F->f0);
}

/* ---- validation ------------------------------------------------------ */

static vx_status vx__check_fit_options(const vx_continuum_fit_options *opts, vx_continuum_fit_options *o,
                                       const char *fn)
{
  if (!opts) {
    vx_continuum_fit_options_init(o);
    return VX_OK;
  }
  if (opts->struct_size < sizeof(vx_continuum_fit_options))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: vx_continuum_fit_options.struct_size is %zu, expected %zu: call vx_continuum_fit_options_init()",
                    fn, opts->struct_size, sizeof(vx_continuum_fit_options));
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

/* Data array with optional uncertainties: both checked, count added. */
static vx_status vx__check_pair(const double *y, const double *sig, size_t n, const char *name,
                                const char *signame, size_t *n_res, int *all_sigma, const char *fn)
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
  if (!sig) *all_sigma = 0;
  *n_res += n;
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

/* Fit the parameters `params` (p of them) of `model` with the residual
 * function `resid` on n data points: set up the problem, run the trust
 * region from the model's current values, write the result back on
 * success. Shared by the model-based fit entry points. */
static vx_status vx__fit_model(vx_continuum_fit_result *result, vx_continuum_model *model,
                               const vx_continuum_param *params, size_t n, size_t p,
                               vx__resid_fn resid, void *ctx, const vx_continuum_fit_options *o,
                               int all_sigma, const char *fn)
{
  double x[VX_FIT_MAX_PARAMS];
  vx__fit F;
  vx_status st = vx__fit_alloc(&F, n, p, fn);
  if (st == VX_OK) {
    F.fn = resid;
    F.ctx = ctx;
    vx__get_model_params(model, params, p, x);
    st = vx__fit_run(result, &F, x, params, o, all_sigma, fn);
    if (st == VX_OK) vx__set_model_params(model, params, p, x);
  }
  vx__fit_release(&F);
  return st;
}

static vx_status vx__check_counts(size_t n, size_t p, const char *fn)
{
  if (n <= p)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: %zu residuals for %zu free parameters: need more residuals than "
                    "parameters",
                    fn, n, p);
  return VX_OK;
}

static double vx__resid(double y, const double *sig, size_t i, double model)
{
  return (y - model) / (sig ? sig[i] : 1.0);
}

/* ---- time series (Figs. 4, 6) --------------------------------------- */

typedef struct vx__series_ctx {
  vx_continuum_model model;
  const vx_continuum_param *params;
  size_t p;
  const vx_continuum_series *const *series;
  size_t n_series;
  vx_continuum_integrate_options iopt;
  vx_nematic *q;
} vx__series_ctx;

static vx_status vx__series_resid(void *vctx, const double *x, double *f)
{
  vx__series_ctx *ctx = (vx__series_ctx *)vctx;
  vx_continuum_model m = ctx->model;
  vx__cmodel c;
  size_t s, i, k = 0;
  vx__set_model_params(&m, ctx->params, ctx->p, x);
  vx__continuum_prepare(&c, &m);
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

static vx_status vx__check_series(const vx_continuum_series *s, size_t idx, size_t *n_res,
                                  int *all_sigma, int *has_stress, size_t *max_count,
                                  const char *fn)
{
  vx_status st;
  size_t i, before = *n_res;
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
  st = vx__check_pair(s->q_xx, s->q_xx_sigma, s->count, "q_xx", "q_xx_sigma", n_res, all_sigma, fn);
  if (st == VX_OK)
    st = vx__check_pair(s->q_xy, s->q_xy_sigma, s->count, "q_xy", "q_xy_sigma", n_res, all_sigma, fn);
  if (st == VX_OK)
    st = vx__check_pair(s->stress_xx, s->stress_xx_sigma, s->count, "stress_xx", "stress_xx_sigma",
                        n_res, all_sigma, fn);
  if (st == VX_OK)
    st = vx__check_pair(s->stress_xy, s->stress_xy_sigma, s->count, "stress_xy", "stress_xy_sigma",
                        n_res, all_sigma, fn);
  if (st != VX_OK) return st;
  if (*n_res == before)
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
  vx_continuum_fit_options o;
  vx_continuum_param params[VX_FIT_MAX_PARAMS];
  vx__series_ctx ctx;
  size_t p, n = 0, max_count = 0, s;
  int all_sigma = 1, has_stress = 0;
  unsigned long allowed, mask;
  vx_status st;

  if (!result || !series) return vx__fail(VX_ERR_INVALID_ARG, "%s: result and series must not be NULL", fn);
  if (n_series < 1) return vx__fail(VX_ERR_INVALID_ARG, "%s: n_series must be >= 1", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__check_fit_options(opts, &o, fn);
  if (st != VX_OK) return st;
  for (s = 0; s < n_series; s++) {
    st = vx__check_series(series[s], s, &n, &all_sigma, &has_stress, &max_count, fn);
    if (st != VX_OK) return st;
  }
  memset(&ctx, 0, sizeof ctx);
  if (o.integrate) {
    st = vx__continuum_check_integrate_options(o.integrate, fn);
    if (st != VX_OK) return st;
    ctx.iopt = *o.integrate;
  } else {
    vx_continuum_integrate_options_init(&ctx.iopt);
    ctx.iopt.abs_tolerance = VX__FIT_ODE_TOL;
    ctx.iopt.rel_tolerance = VX__FIT_ODE_TOL;
  }
  allowed = vx__kind_params(model->kind, 0) | (has_stress ? vx__kind_params(model->kind, 1) : 0);
  mask = o.free_params;
  if (!mask) {
    switch (model->kind) {
    case VX_MODEL_LINEAR: mask = VX_PARAM_BIT(VX_PARAM_K1); break;
    case VX_MODEL_NONLINEAR: mask = VX_PARAM_BIT(VX_PARAM_K1) | VX_PARAM_BIT(VX_PARAM_K3); break;
    case VX_MODEL_ANISOTROPIC_LINEAR:
      mask = VX_PARAM_BIT(VX_PARAM_K1) | VX_PARAM_BIT(VX_PARAM_LAMBDA0);
      if (has_stress) mask |= VX_PARAM_BIT(VX_PARAM_ZETA);
      break;
    default:
      return vx__fail(VX_ERR_INVALID_ARG,
                      "%s: the anisotropic nonlinear model has no default free set: set "
                      "free_params",
                      fn);
    }
    if (has_stress) mask |= VX_PARAM_BIT(VX_PARAM_MU_S);
  }
  st = vx__param_list(mask, allowed,
                      has_stress ? "a rate or stress parameter of the model kind"
                                 : "a rate parameter of the model kind; stress parameters need "
                                   "stress data",
                      params, &p, fn);
  if (st == VX_OK) st = vx__check_counts(n, p, fn);
  if (st != VX_OK) return st;

  ctx.model = *model;
  ctx.params = params;
  ctx.p = p;
  ctx.series = series;
  ctx.n_series = n_series;
  ctx.q = (vx_nematic *)vx__malloc_array(max_count, sizeof(vx_nematic));
  if (!ctx.q) st = vx__fail(VX_ERR_NOMEM, "%s: cannot allocate %zu samples", fn, max_count);
  else st = vx__fit_model(result, model, params, n, p, vx__series_resid, &ctx, &o, all_sigma, fn);
  vx__free(ctx.q);
  return st;
}

/* ---- steady states against rate (Fig. 5, Table II) ------------------ */

typedef struct vx__steady_ctx {
  vx_continuum_model model;
  const vx_continuum_param *params;
  size_t p;
  const vx_continuum_steady_data *d;
} vx__steady_ctx;

static vx_status vx__steady_resid(void *vctx, const double *x, double *f)
{
  vx__steady_ctx *ctx = (vx__steady_ctx *)vctx;
  const vx_continuum_steady_data *d = ctx->d;
  vx_continuum_model m = ctx->model;
  vx__cmodel c;
  size_t i, k = 0;
  vx__set_model_params(&m, ctx->params, ctx->p, x);
  vx__continuum_prepare(&c, &m);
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
  vx_continuum_fit_options o;
  vx_continuum_param params[VX_FIT_MAX_PARAMS];
  vx__steady_ctx ctx;
  size_t p, n = 0;
  int all_sigma = 1;
  unsigned long mask;
  vx_status st;

  if (!result || !data) return vx__fail(VX_ERR_INVALID_ARG, "%s: result and data must not be NULL", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__check_fit_options(opts, &o, fn);
  if (st != VX_OK) return st;
  if (data->struct_size < sizeof(vx_continuum_steady_data))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: data.struct_size is %zu, expected %zu: call vx_continuum_steady_data_init()",
                    fn, data->struct_size, sizeof(vx_continuum_steady_data));
  if ((st = vx__box_mode_check(data->mode, 0, fn, "data.mode")) != VX_OK) return st;
  if (data->count < 1 || !data->v0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: no data points (count %zu)", fn, data->count);
  st = vx__check_array(data->v0, data->count, 0, "v0", fn);
  if (st == VX_OK && data->psi) st = vx__check_array(data->psi, data->count, 0, "psi", fn);
  if (st == VX_OK)
    st = vx__check_pair(data->q_xx, data->q_xx_sigma, data->count, "q_xx", "q_xx_sigma", &n,
                        &all_sigma, fn);
  if (st == VX_OK)
    st = vx__check_pair(data->q_xy, data->q_xy_sigma, data->count, "q_xy", "q_xy_sigma", &n,
                        &all_sigma, fn);
  if (st != VX_OK) return st;
  if (n == 0) return vx__fail(VX_ERR_INVALID_ARG, "%s: neither q_xx nor q_xy is given", fn);
  mask = o.free_params;
  if (!mask) {
    switch (model->kind) {
    case VX_MODEL_LINEAR: mask = VX_PARAM_BIT(VX_PARAM_K1); break;
    case VX_MODEL_NONLINEAR: mask = VX_PARAM_BIT(VX_PARAM_K1) | VX_PARAM_BIT(VX_PARAM_K3); break;
    case VX_MODEL_ANISOTROPIC_LINEAR:
      mask = VX_PARAM_BIT(VX_PARAM_K1) | VX_PARAM_BIT(VX_PARAM_LAMBDA0);
      break;
    default:
      return vx__fail(VX_ERR_INVALID_ARG,
                      "%s: the anisotropic nonlinear model has no default free set: set "
                      "free_params",
                      fn);
    }
  }
  if (data->psi && (mask & VX_PARAM_BIT(VX_PARAM_PSI)))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: psi is free but data.psi fixes it per point", fn);
  st = vx__param_list(mask, vx__kind_params(model->kind, 0),
                      "a rate parameter of the model kind; steady states do not depend on the "
                      "stress law",
                      params, &p, fn);
  if (st == VX_OK) st = vx__check_counts(n, p, fn);
  if (st != VX_OK) return st;

  ctx.model = *model;
  ctx.params = params;
  ctx.p = p;
  ctx.d = data;
  return vx__fit_model(result, model, params, n, p, vx__steady_resid, &ctx, &o, all_sigma, fn);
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
  vx_continuum_fit_options o;
  vx_continuum_param params[VX_FIT_MAX_PARAMS];
  double x[VX_FIT_MAX_PARAMS];
  vx__reduced_ctx ctx;
  vx__fit F;
  size_t p, n = 0, j;
  int all_sigma = 1;
  vx_status st;

  if (!result || !data) return vx__fail(VX_ERR_INVALID_ARG, "%s: result and data must not be NULL", fn);
  st = vx__continuum_check_reduced(reduced, fn);
  if (st == VX_OK) st = vx__check_fit_options(opts, &o, fn);
  if (st != VX_OK) return st;
  if (data->struct_size < sizeof(vx_continuum_reduced_data))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: data.struct_size is %zu, expected %zu: call vx_continuum_reduced_data_init()",
                    fn, data->struct_size, sizeof(vx_continuum_reduced_data));
  if (data->count < 1 || !data->v0 || !data->psi)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: need count >= 1 points with v0 and psi", fn);
  st = vx__check_array(data->v0, data->count, 0, "v0", fn);
  if (st == VX_OK) st = vx__check_array(data->psi, data->count, 0, "psi", fn);
  if (st == VX_OK)
    st = vx__check_pair(data->q, data->q_sigma, data->count, "q", "q_sigma", &n, &all_sigma, fn);
  if (st == VX_OK)
    st = vx__check_pair(data->dphi, data->dphi_sigma, data->count, "dphi", "dphi_sigma", &n,
                        &all_sigma, fn);
  if (st != VX_OK) return st;
  if (n == 0) return vx__fail(VX_ERR_INVALID_ARG, "%s: neither q nor dphi is given", fn);
  st = vx__param_list(o.free_params ? o.free_params : allowed, allowed,
                      "only beta1..beta4 and lambda0", params, &p, fn);
  if (st == VX_OK) st = vx__check_counts(n, p, fn);
  if (st != VX_OK) return st;

  ctx.reduced = *reduced;
  ctx.params = params;
  ctx.p = p;
  ctx.d = data;
  st = vx__fit_alloc(&F, n, p, fn);
  if (st == VX_OK) {
    F.fn = vx__reduced_resid;
    F.ctx = &ctx;
    for (j = 0; j < p; j++) x[j] = *vx__reduced_field(&ctx.reduced, params[j]);
    st = vx__fit_run(result, &F, x, params, &o, all_sigma, fn);
    if (st == VX_OK)
      for (j = 0; j < p; j++) *vx__reduced_field(reduced, params[j]) = x[j];
  }
  vx__fit_release(&F);
  return st;
}

/* ---- stress magnitudes (Fig. 9; Fig. 5B) ----------------------------- */

typedef struct vx__stress_ctx {
  vx_continuum_model model;
  const vx_continuum_param *params;
  size_t p;
  const vx_continuum_stress_data *d;
} vx__stress_ctx;

static vx_status vx__stress_resid(void *vctx, const double *x, double *f)
{
  vx__stress_ctx *ctx = (vx__stress_ctx *)vctx;
  const vx_continuum_stress_data *d = ctx->d;
  vx_continuum_model m = ctx->model;
  vx__cmodel c;
  size_t i;
  vx__set_model_params(&m, ctx->params, ctx->p, x);
  vx__continuum_prepare(&c, &m);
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
  vx_continuum_fit_options o;
  vx_continuum_param params[VX_FIT_MAX_PARAMS];
  vx__stress_ctx ctx;
  size_t p, n = 0, i;
  int all_sigma = 1;
  unsigned long mask;
  vx_status st;

  if (!result || !data) return vx__fail(VX_ERR_INVALID_ARG, "%s: result and data must not be NULL", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__check_fit_options(opts, &o, fn);
  if (st != VX_OK) return st;
  if (data->struct_size < sizeof(vx_continuum_stress_data))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: data.struct_size is %zu, expected %zu: call vx_continuum_stress_data_init()",
                    fn, data->struct_size, sizeof(vx_continuum_stress_data));
  if (data->count < 1 || !data->q || !data->stress)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: need count >= 1 points with q and stress", fn);
  st = vx__check_array(data->q, data->count, 0, "q", fn);
  for (i = 0; st == VX_OK && i < data->count; i++)
    if (data->q[i] < 0.0)
      st = vx__fail(VX_ERR_INVALID_ARG, "%s: q[%zu] = %g is a norm, must be >= 0", fn, i, data->q[i]);
  if (st == VX_OK && data->dphi) st = vx__check_array(data->dphi, data->count, 0, "dphi", fn);
  if (st == VX_OK)
    st = vx__check_pair(data->stress, data->stress_sigma, data->count, "stress", "stress_sigma", &n,
                        &all_sigma, fn);
  if (st != VX_OK) return st;
  mask = o.free_params;
  if (!mask) {
    switch (model->kind) {
    case VX_MODEL_ANISOTROPIC_NONLINEAR:
      mask = VX_PARAM_BIT(VX_PARAM_XI0) | VX_PARAM_BIT(VX_PARAM_XI1) | VX_PARAM_BIT(VX_PARAM_CHI0);
      break;
    case VX_MODEL_ANISOTROPIC_LINEAR:
      mask = VX_PARAM_BIT(VX_PARAM_MU_S) | VX_PARAM_BIT(VX_PARAM_ZETA);
      break;
    default: mask = VX_PARAM_BIT(VX_PARAM_MU_S); break;
    }
  }
  st = vx__param_list(mask, vx__kind_params(model->kind, 1),
                      "a stress parameter of the model kind", params, &p, fn);
  if (st == VX_OK) st = vx__check_counts(n, p, fn);
  if (st != VX_OK) return st;

  ctx.model = *model;
  ctx.params = params;
  ctx.p = p;
  ctx.d = data;
  return vx__fit_model(result, model, params, n, p, vx__stress_resid, &ctx, &o, all_sigma, fn);
}
