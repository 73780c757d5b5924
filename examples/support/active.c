/* active.c: the active-stress realization of fig7 and fig9 (see active.h). */
#include "active.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LAMBDA0 VX_TABLE1_LAMBDA0 /* the network's vx_mechanics default */
#define PI 3.14159265358979323846

/* The sizes of each scale: network, preparation, the psi and rate grids
 * and the plateau test (steady.h). */
static const struct {
  int nx, ny, n_psi, n_rate;
  double prepare, rate[ACTIVE_MAX_RATE];
  steady_options so; /* sample_dt, window, tol, t_max, t_avg, n_series, ckpt_every */
} active_scales[3] = {
    {4, 16, 3, 3, 2, {0, 0.025, 0.05}, {0.1, 2, 0.02, 3, 2, 25, 1}},
    {5, 20, 6, 3, 20, {0, 0.025, 0.05}, {0.2, 10, 0.01, 30, 10, 100, 10}},
    {10, 40, 12, 5, 50, {0, 0.0125, 0.025, 0.0375, 0.05}, {0.2, 10, 0.01, 30, 10, 100, 10}},
};

void active_defaults(active_params *p, fig_scale scale, int realizations)
{
  int k = scale == FIG_SMOKE ? 0 : scale == FIG_QUICK ? 1 : 2, i;
  memset(p, 0, sizeof *p);
  p->sigma_a = 0.04;
  p->noise = 0.5;
  p->dt = 0.01;
  p->R = realizations > 0 ? realizations : 1;
  p->nx = active_scales[k].nx;
  p->ny = active_scales[k].ny;
  p->prepare = active_scales[k].prepare;
  p->n_psi = active_scales[k].n_psi;
  p->n_rate = active_scales[k].n_rate;
  p->so = active_scales[k].so;
  for (i = 0; i < p->n_psi; i++) p->psi[i] = PI * i / p->n_psi;
  for (i = 0; i < p->n_rate; i++) p->rate[i] = active_scales[k].rate[i];
}

static int make_tag(const active_params *p, fig_scale scale, char *buf, size_t size)
{
  int n, i;
  n = snprintf(buf, size, "active-%s-n%dx%d-sa%g-nz%g-dt%g-p%g-g%g-w%g-tol%g-m%g-a%g-b%d-psi%d-v",
               fig_scale_name(scale), p->nx, p->ny, p->sigma_a, p->noise, p->dt, p->prepare,
               p->so.sample_dt, p->so.window, p->so.tol, p->so.t_max, p->so.t_avg,
               p->so.n_series, p->n_psi);
  for (i = 0; i < p->n_rate && n > 0 && (size_t)n < size; i++)
    n += snprintf(buf + n, size - (size_t)n, "%s%g", i ? "_" : "", p->rate[i]);
  if (n > 0 && (size_t)n < size) n += snprintf(buf + n, size - (size_t)n, "-R%d", p->R);
  return (n < 0 || (size_t)n >= size) ? -1 : 0;
}

static int realization(fig_task *task, const fig_args *a, void *vctx)
{
  const active_params *p = vctx;
  int pt = task->index / p->R, ip = pt / p->n_rate, ir = pt % p->n_rate, loaded = 0, rc = 1;
  double total = p->prepare + p->so.t_max + p->so.t_avg;
  vx_network *net = NULL;
  vx_protocol *pr = NULL;
  vx_mechanics mech;
  int started;
  char who[160];
  (void)a;
  snprintf(who, sizeof who, "active realization %d (psi = %.4f, V~xx = %g, seed %lu)",
           task->index, p->psi[ip], p->rate[ir], task->seed);
  loaded = steady_resume(task->checkpoint, who, p->prepare, p->dt, &p->so, &pr, &net);
  if (!loaded) {
    vx_mechanics_init(&mech);
    mech.Sigma_a = p->sigma_a;
    mech.psi = p->psi[ip];
    if (vx_network_create_hexagonal(&net, p->nx, p->ny, &mech) != VX_OK) {
      fprintf(stderr, "%s: vx_network_create_hexagonal: %s\n", who, vx_last_error());
      goto done;
    }
    if ((started = steady_start(&pr, net, task, who, p->dt, p->noise * LAMBDA0, p->prepare,
                                total, &p->so)) != 0) {
      rc = started < 0; /* 1: a failed run, recorded */
      goto done;
    }
  }
  rc = steady_measure(pr, net, p->rate[ir] != 0 ? VX_BOX_PURE_SHEAR : VX_BOX_FIXED, p->rate[ir],
                      &p->so, task, task->checkpoint, p->prepare, total, who, task->result);
done:
  vx_protocol_destroy(pr);
  vx_network_destroy(net);
  return rc;
}

int active_run(const fig_args *a, const active_params *p, double *results)
{
  char tag[256];
  if (make_tag(p, a->scale, tag, sizeof tag) != 0) {
    fprintf(stderr, "%s: error: sweep tag too long\n", a->name);
    return -1;
  }
  return fig_run_ensemble(a, tag, p->n_psi * p->n_rate * p->R, steady_result_size(&p->so),
                          realization, (void *)p, results)
             ? -1
             : 0;
}

void active_point(const active_params *p, const double *results, int ip, int ir, int f, int fse,
                  double *mean, double *se)
{
  int size = steady_result_size(&p->so);
  const double *row = results + (size_t)(ip * p->n_rate + ir) * p->R * size;
  fig_mean_se(row + f, p->R, size, mean, se);
  if (p->R < 2) *se = fse >= 0 ? row[fse] : NAN;
}

void active_dphi(const active_params *p, const double *results, int ip, int ir, double *mean,
                 double *se)
{
  int size = steady_result_size(&p->so), r;
  const double *row = results + (size_t)(ip * p->n_rate + ir) * p->R * size;
  double d[64];
  int n = p->R < 64 ? p->R : 64;
  for (r = 0; r < n; r++) d[r] = steady_wrap(row[(size_t)r * size + SS_QPHI] - p->psi[ip]);
  fig_mean_se(d, n, 1, mean, se);
  if (p->R < 2) *se = row[SS_QPHI_SE];
}

void active_describe(fig_tsv *t, const active_params *p)
{
  char v[128] = "";
  int i;
  for (i = 0; i < p->n_rate; i++)
    snprintf(v + strlen(v), sizeof v - strlen(v), "%s%g", i ? ", " : "", p->rate[i]);
  fig_tsv_param(t, "network",
                "%d x %d hexagonal cells (nx along x, ny rows), Sigma_a = %g K A0 at polarity "
                "angle psi, DeltaLambda/Lambda0 = %g, dt = %g, paper Table I otherwise",
                p->nx, p->ny, p->sigma_a, p->noise, p->dt);
  fig_tsv_param(t, "protocol",
                "prepare %g tau fixed box with the active stress; then pure shear V~xx = v0 "
                "(v0 = 0: fixed box) from t = 0",
                p->prepare);
  fig_tsv_param(t, "angles", "psi = k pi / %d, k = 0..%d", p->n_psi, p->n_psi - 1);
  fig_tsv_param(t, "rates", "V~xx in {%s} 1/tau; largest strain rho = %g (box aspect changes "
                            "by e^%g)",
                v, p->rate[p->n_rate - 1] * (p->so.t_max + p->so.t_avg),
                2 * p->rate[p->n_rate - 1] * (p->so.t_max + p->so.t_avg));
  fig_tsv_param(t, "plateau",
                "samples of Q (dual triangulation) every %g tau; plateau at the first t >= %g "
                "with |drift| <= %g for Q_xx and Q_xy (slope of %d block means over the last %g "
                "tau, times %g tau); search stops at t = %g (reached = 0)",
                p->so.sample_dt, p->so.window, p->so.tol, STEADY_BLOCKS, p->so.window,
                p->so.window, p->so.t_max);
  fig_tsv_param(t, "average",
                "steady state = mean over (t_p, t_p + %g]; %d realization(s) per point (SE over "
                "them; with one: %d batch means); |Q^ss|, Phi^ss: norm and angle of the "
                "averaged tensor",
                p->so.t_avg, p->R, STEADY_BATCHES);
}

/* Pooled uncertainty: RMS of the finite positive SEs, NAN if none. */
static double pooled(const double *se, int n)
{
  double s = 0;
  int i, m = 0;
  for (i = 0; i < n; i++)
    if (isfinite(se[i]) && se[i] > 0) {
      s += se[i] * se[i];
      m++;
    }
  return m ? sqrt(s / m) : NAN;
}

vx_status active_fit_reduced(const active_params *p, const double *results,
                             vx_continuum_reduced *out, vx_continuum_fit_result *fit,
                             double se[5])
{
  int n = p->n_psi * p->n_rate, ip, ir, i, s, got = 0, n0 = 0, m;
  double *buf = malloc((size_t)n * 8 * sizeof *buf), sq, sp, q0 = 0;
  double *v0, *psi, *q, *dphi, *qse, *dse, *qs, *ds;
  vx_continuum_reduced_data data;
  vx_status st = VX_ERR_NOT_CONVERGED;
  char msg[512] = "";
  if (!buf) {
    fprintf(stderr, "%s: out of memory\n", __func__);
    return VX_ERR_NOMEM;
  }
  v0 = buf;
  psi = v0 + n;
  q = psi + n;
  dphi = q + n;
  qse = dphi + n;
  dse = qse + n;
  qs = dse + n;
  ds = qs + n;
  for (ip = 0; ip < p->n_psi; ip++)
    for (ir = 0; ir < p->n_rate; ir++) {
      i = ip * p->n_rate + ir;
      v0[i] = p->rate[ir];
      psi[i] = p->psi[ip];
      active_point(p, results, ip, ir, SS_QNORM, SS_QNORM_SE, &q[i], &qse[i]);
      active_dphi(p, results, ip, ir, &dphi[i], &dse[i]);
      if (ir == 0 && isfinite(q[i])) {
        q0 += q[i];
        n0++;
      }
    }
  q0 = n0 ? q0 / n0 : 0.1;
  /* leave out failed runs (NAN) */
  for (i = m = 0; i < n; i++)
    if (isfinite(q[i]) && isfinite(dphi[i])) {
      v0[m] = v0[i];
      psi[m] = psi[i];
      q[m] = q[i];
      dphi[m] = dphi[i];
      qse[m] = qse[i];
      dse[m] = dse[i];
      m++;
    }
  n = m;
  sq = pooled(qse, n);
  sp = pooled(dse, n);
  for (i = 0; i < n; i++) {
    qs[i] = sq;
    ds[i] = sp;
  }
  vx_continuum_reduced_data_init(&data);
  data.count = (size_t)n;
  data.v0 = v0;
  data.psi = psi;
  data.q = q;
  data.dphi = dphi;
  data.q_sigma = isfinite(sq) ? qs : NULL;
  data.dphi_sigma = isfinite(sp) && isfinite(sq) ? ds : NULL;
  if (!data.dphi_sigma) data.q_sigma = NULL;
  /* The five parameters are strongly correlated (g(|Q0|) = 0 ties beta1,
   * beta2 and lambda0; docs/figures.md): the trust region walks a long
   * valley, and the default 200 iterations ended short of the minimum on
   * the quick-scale data of 0.2.1 (chi2 87 from both starts). */
  vx_continuum_fit_options opts;
  vx_continuum_fit_options_init(&opts);
  opts.max_iterations = 5000;
  for (s = 0; s < 2; s++) {
    vx_continuum_reduced r;
    vx_continuum_fit_result fr;
    vx_continuum_reduced_init(&r); /* start 0: Table III */
    if (s == 1) {                  /* start 1: from the data, g(|Q0|) = 0 */
      r.beta1 = -0.1;
      r.beta2 = 2.0;
      r.beta3 = 0.3;
      r.beta4 = 1.0;
      r.lambda0 = -(0.5 * r.beta2 * q0 * q0 + r.beta1 * q0);
    }
    st = vx_continuum_fit_reduced(&fr, &r, &data, &opts);
    if (st == VX_OK && (!got || fr.chi2 < fit->chi2)) {
      *out = r;
      *fit = fr;
      got = 1;
    } else if (st != VX_OK)
      snprintf(msg, sizeof msg, "%s", vx_last_error());
  }
  free(buf);
  if (!got) {
    fprintf(stderr, "%s: note: the reduced-model fit failed from both starts: %s\n", "active",
            msg);
    return st;
  }
  for (i = 0; i < 5; i++) se[i] = NAN;
  for (i = 0; i < (int)fit->n_params; i++) {
    double scale = fit->errors_scaled || fit->reduced_chi2 < 1 ? 1 : sqrt(fit->reduced_chi2);
    int k = fit->param[i] == VX_PARAM_LAMBDA0 ? 4 : (int)fit->param[i] - VX_PARAM_BETA1;
    if (k >= 0 && k < 5) se[k] = fit->std_error[i] * scale;
  }
  return VX_OK;
}

double *active_sweep(const fig_args *a, active_params *p)
{
  double *res;
  active_defaults(p, a->scale, a->realizations);
  res = malloc((size_t)p->n_psi * p->n_rate * p->R * steady_result_size(&p->so) * sizeof *res);
  if (!res) {
    fprintf(stderr, "%s: error: out of memory\n", a->name);
    return NULL;
  }
  if (active_run(a, p, res) != 0) {
    free(res);
    return NULL;
  }
  return res;
}

fig_tsv *active_tsv_open(const fig_args *a, const active_params *p, const char *file,
                         const char *description)
{
  fig_tsv *t = fig_tsv_open(a, file, description);
  if (t) active_describe(t, p);
  return t;
}

void active_chi2_param(fig_tsv *t, const vx_continuum_fit_result *fit)
{
  fig_tsv_param(t, "reduced_chi2", "%.4g (dof %zu)", fit ? fit->reduced_chi2 : NAN,
                fit ? fit->dof : (size_t)0);
}
