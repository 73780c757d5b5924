/* The least-squares engine of the continuum fits (continuum_fit.c) on GSL
 * multifit_nlinear (trust region, Levenberg-Marquardt): a residual
 * function r(x) = (data - model) / sigma of the free parameters x, a
 * central-difference Jacobian, GSL's trust-region iteration with our own
 * stopping loop (so a stall is told apart from a converged fit), and the
 * covariance (J^T J)^-1 at the solution. */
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

/* The message of the last failure on this thread, copied (vx__fail
 * overwrites it). */
static void vx__fit_why(char *why, size_t size)
{
  strncpy(why, vx_last_error(), size - 1);
  why[size - 1] = '\0';
}

/* Every free parameter must move the residuals at the start (a zero
 * column would also make GSL's QR solver call the error handler when it is
 * the only one); J gets the Jacobian at x. */
static vx_status vx__fit_check_columns(vx__fit *F, double *x, gsl_matrix *J,
                                       const vx_continuum_param *params, const char *fn)
{
  gsl_vector_view xv = gsl_vector_view_array(x, F->p);
  size_t i, j;
  vx__fit_df(&xv.vector, F, J);
  for (j = 0; j < F->p; j++) {
    double s = 0.0;
    for (i = 0; i < F->n; i++) s += fabs(gsl_matrix_get(J, i, j));
    if (!(s > 0.0))
      return vx__fail(VX_ERR_NUMERIC,
                      "%s: parameter %s does not change the residuals at the initial guess", fn,
                      vx_continuum_param_name(params[j]));
  }
  return VX_OK;
}

/* The trust-region iterations on the workspace w (initialised at x):
 * *converged when GSL's test or the step_tol test passes, *stalled when no
 * trial step lowers the cost away from a minimum; *dec is the remaining
 * Gauss-Newton decrement when the step_tol test ran. */
static vx_status vx__fit_iterate(gsl_multifit_nlinear_workspace *w, const vx__fit *F,
                                 const vx_continuum_fit_options *o, int absolute, const char *fn,
                                 size_t *iter, int *converged, int *stalled, double *dec)
{
  int gs;
  while (!*converged && *iter < o->max_iterations) {
    int info = 0;
    gs = gsl_multifit_nlinear_iterate(w);
    (*iter)++;
    if (gs == GSL_ENOPROG) {
      /* no trial step lowers the cost: the minimum at the round-off floor
       * of chi2, or a stall elsewhere */
      *converged = vx__fit_small_step(w, o, F->n - F->p, absolute, dec);
      *stalled = !*converged;
      break;
    }
    if (gs != GSL_SUCCESS)
      return vx__fail(VX_ERR_NUMERIC,
                      "%s: GSL multifit_nlinear_iterate failed (%s): the residuals do not depend "
                      "on the free parameters near the current point",
                      fn, gsl_strerror(gs));
    *converged = gsl_multifit_nlinear_test(o->xtol, o->gtol, 0.0, &info, w) == GSL_SUCCESS ||
                 vx__fit_small_step(w, o, F->n - F->p, absolute, dec);
  }
  return VX_OK;
}

/* *res for a fit that did not converge (chi2 where it stopped), and the
 * message saying why. */
static vx_status vx__fit_not_converged(vx_continuum_fit_result *res, const vx__fit *F,
                                       gsl_multifit_nlinear_workspace *w, const double *x,
                                       const vx_continuum_param *params,
                                       const vx_continuum_fit_options *o, int absolute,
                                       size_t iter, int stalled, double dec, const char *fn)
{
  double c = gsl_blas_dnrm2(gsl_multifit_nlinear_residual(w));
  vx__result_header(res, F, params, x);
  res->chi2 = c * c;
  res->reduced_chi2 = res->chi2 / (double)res->dof;
  res->errors_scaled = !absolute;
  res->iterations = iter;
  res->evaluations = F->evals;
  if (stalled)
    return vx__fail(VX_ERR_NOT_CONVERGED,
                    "%s: the trust region stalled after %zu iterations away from a minimum (the "
                    "remaining Gauss-Newton step is %.3g standard errors, step_tol %g; chi2 %.6g)",
                    fn, iter, sqrt(dec), o->step_tol, res->chi2);
  return vx__fail(VX_ERR_NOT_CONVERGED,
                  "%s: not converged in max_iterations = %zu (xtol %g, gtol %g, step_tol %g; "
                  "chi2 %.6g)",
                  fn, o->max_iterations, o->xtol, o->gtol, o->step_tol, res->chi2);
}

/* *res at the converged solution x: chi2 and the covariance (J^T J)^-1
 * (scaled by the reduced chi2 unless absolute), J the scratch Jacobian. */
static vx_status vx__fit_solution(vx_continuum_fit_result *res, vx__fit *F, double *x,
                                  gsl_matrix *J, const vx_continuum_param *params, int absolute,
                                  size_t iter, const char *fn)
{
  gsl_vector_view xv, fv;
  vx__normal N;
  double chi2 = 0.0, C[VX_FIT_MAX_PARAMS][VX_FIT_MAX_PARAMS];
  size_t i, j, bad;
  /* Residuals and Jacobian at the solution (accepted points are valid: a
   * penalised trial always costs more than the initial guess) */
  vx_status st = vx__fit_eval(F, x, F->f0);
  if (st != VX_OK) {
    char why[256];
    vx__fit_why(why, sizeof why);
    return vx__fail(VX_ERR_NUMERIC, "%s: the model cannot be evaluated at the solution: %s", fn,
                    why);
  }
  for (i = 0; i < F->n; i++) chi2 += F->f0[i] * F->f0[i];
  xv = gsl_vector_view_array(x, F->p);
  vx__fit_df(&xv.vector, F, J);
  fv = gsl_vector_view_array(F->f0, F->n);
  bad = vx__normal_factor(&N, J, &fv.vector);
  if (bad)
    return vx__fail(VX_ERR_NUMERIC,
                    "%s: parameter %s is not determined by the data (Jacobian rank deficient at "
                    "the solution: multiple correlation with the others > 1 - %g)",
                    fn, vx_continuum_param_name(params[bad - 1]), VX__RANK_TOL);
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
  return VX_OK;
}

/* Run the trust region from x (in/out) and fill *res. */
vx_status vx__fit_run(vx_continuum_fit_result *res, vx__fit *F, double *x,
                      const vx_continuum_param *params, const vx_continuum_fit_options *o,
                      int absolute, const char *fn)
{
  gsl_multifit_nlinear_parameters fpar = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_fdf fdf;
  gsl_multifit_nlinear_workspace *w = NULL;
  gsl_matrix *J = NULL;
  gsl_vector_view xv;
  vx_status st = VX_OK;
  double fmax0 = 0.0, dec = HUGE_VAL;
  size_t i, j, iter = 0;
  int gs, converged = 0, stalled = 0;

  st = vx__fit_eval(F, x, F->f0);
  if (st != VX_OK) {
    char why[256];
    vx__fit_why(why, sizeof why);
    return vx__fail(st == VX_ERR_NO_STABLE_STATE ? st : VX_ERR_NUMERIC,
                    "%s: the model cannot be evaluated at the initial guess: %s", fn, why);
  }
  for (i = 0; i < F->n; i++) fmax0 = fmax(fmax0, fabs(F->f0[i]));
  F->penalty = VX__FIT_PENALTY * (1.0 + fmax0);

  /* n > p >= 1 was checked: gsl_multifit_nlinear_alloc calls the error
   * handler for n < p, and gsl_vector_view_array for length 0 */
  J = gsl_matrix_alloc(F->n, F->p);
  if (!J) return vx__fail(VX_ERR_NOMEM, "%s: cannot allocate the Jacobian", fn);
  if ((st = vx__fit_check_columns(F, x, J, params, fn)) != VX_OK) goto done;
  xv = gsl_vector_view_array(x, F->p);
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
  st = vx__fit_iterate(w, F, o, absolute, fn, &iter, &converged, &stalled, &dec);
  if (st != VX_OK) goto done;
  for (j = 0; j < F->p; j++) x[j] = gsl_vector_get(gsl_multifit_nlinear_position(w), j);
  if (!converged)
    st = vx__fit_not_converged(res, F, w, x, params, o, absolute, iter, stalled, dec, fn);
  else
    st = vx__fit_solution(res, F, x, J, params, absolute, iter, fn);
done:
  if (J) gsl_matrix_free(J);
  if (w) gsl_multifit_nlinear_free(w);
  return st;
}

/* Allocate the engine's scratch arrays. */
vx_status vx__fit_alloc(vx__fit *F, size_t n, size_t p, const char *fn)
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

void vx__fit_release(vx__fit *F)
{
  vx__free(F->x);
  vx__free(F->fp);
  vx__free(F->fm);
  vx__free(F->f0);
}
