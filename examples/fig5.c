/* fig5: paper Fig. 5, Fig. 8 and Table II: steady states of an isotropic
 * network under simple shear for several tension-noise levels.
 *
 * One realization (DeltaLambda/Lambda0 = d, V~xy = v0): an n x n network
 * of regular hexagons is prepared for `prepare` tau in a fixed box at
 * DeltaLambda/Lambda0 = 0.5 (paper App. A), then the noise is set to d and
 * the box is sheared with the Lees-Edwards skew at V~xy = v0 until the
 * mean elongation Q plateaus (steady.h: drift of Q_xx and Q_xy over a
 * moving window below a tolerance), then averaged over t_avg tau.
 *
 * Writes
 *   fig5_steady.tsv  Q^ss (dual and subcellular), Sigma~^ss, plateau time
 *                    and drift, measured rate, T1 rate, per (d, v0), with
 *                    the fitted and the paper's (Table II) model values;
 *   fig5_series.tsv  Q_xx(t), Q_xy(t) of every run (bin means);
 *   fig5_model.tsv   the fitted and the Table II nonlinear model on a fine
 *                    rate grid;
 *   fig5_stress.tsv  the line |Sigma~| = mu_s |Q| (fit and paper);
 *   fig5_fit.tsv     mu_s (slope of |Sigma~^ss| against |Q^ss| through the
 *                    origin, paper 0.44), k1 and k3 per noise level (paper
 *                    Table II, App. D convention r = (k1 + 2 k3 |q|^2) q),
 *                    and the noise level at which k1 changes sign (paper
 *                    ~0.3);
 * and fig5.png (examples/plots/fig5.gp).
 *
 * Usage: fig5 [--scale smoke|quick|paper] [--n N] [--dl D] [--tol DRIFT]
 *             [--window TAU] [--tmax TAU] [--tavg TAU] [common options] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figcommon.h"
#include "steady.h"

#define MAX_DL 8
#define MAX_RATE 12
#define LAMBDA0 VX_TABLE1_LAMBDA0 /* the network's vx_mechanics default */

typedef struct {
  int n;                  /* n x n cells */
  int n_dl, n_rate;
  double dl[MAX_DL];      /* DeltaLambda / Lambda0 */
  double rate[MAX_RATE];  /* V~xy [1/tau] */
  double prepare;         /* fixed box at DeltaLambda/Lambda0 = 0.5 [tau] */
  double dt;
  steady_options so;
} fig5_params;

/* The sizes of each scale: n, the DeltaLambda/Lambda0 and rate lists, the
 * preparation time and the plateau test (steady.h). */
static const struct {
  int n, n_dl, n_rate;
  double dl[MAX_DL], rate[MAX_RATE], prepare;
  steady_options so; /* sample_dt, window, tol, t_max, t_avg, n_series, ckpt_every */
} fig5_scales[3] = {
    {6, 2, 2, {0.3, 0.5}, {0.02, 0.05}, 2, {0.1, 2, 0.02, 4, 2, 20, 1}},
    {10, 5, 4, {0.2, 0.25, 0.3, 0.4, 0.5}, {0.005, 0.01, 0.02, 0.05}, 20,
     {0.2, 20, 0.01, 100, 40, 100, 20}},
    {30, 6, 7, {0.2, 0.25, 0.3, 0.35, 0.4, 0.5}, {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1},
     50, {0.2, 50, 0.01, 1e4, 100, 200, 100}},
};

static void defaults(fig5_params *p, fig_scale s)
{
  int k = s == FIG_SMOKE ? 0 : s == FIG_QUICK ? 1 : 2, i;
  memset(p, 0, sizeof *p);
  p->dt = 0.01;
  p->n = fig5_scales[k].n;
  p->n_dl = fig5_scales[k].n_dl;
  p->n_rate = fig5_scales[k].n_rate;
  p->prepare = fig5_scales[k].prepare;
  p->so = fig5_scales[k].so;
  for (i = 0; i < p->n_dl; i++) p->dl[i] = fig5_scales[k].dl[i];
  for (i = 0; i < p->n_rate; i++) p->rate[i] = fig5_scales[k].rate[i];
}

/* Table II (App. D convention, like libvertex). NAN if d is not a row. */
static void table2(double d, double *k1, double *k3)
{
  static const double row[6][3] = {{0.20, -0.06, 0.72}, {0.25, -0.04, 1.25},
                                   {0.30, 0.00, 2.10},  {0.35, 0.05, 3.90},
                                   {0.40, 0.16, 6.75},  {0.50, 0.61, 14.06}};
  int i;
  *k1 = *k3 = NAN;
  for (i = 0; i < 6; i++)
    if (fabs(row[i][0] - d) < 1e-9) {
      *k1 = row[i][1];
      *k3 = row[i][2];
    }
}

static int make_tag(const fig5_params *p, const fig_args *a, char *buf, size_t size)
{
  int n, i;
  n = snprintf(buf, size, "fig5-%s-n%d-p%g-dt%g-g%g-w%g-tol%g-m%g-a%g-b%d-dl",
               fig_scale_name(a->scale), p->n, p->prepare, p->dt, p->so.sample_dt, p->so.window, p->so.tol, p->so.t_max,
               p->so.t_avg, p->so.n_series);
  for (i = 0; i < p->n_dl && n > 0 && (size_t)n < size; i++)
    n += snprintf(buf + n, size - (size_t)n, "%s%g", i ? "_" : "", p->dl[i]);
  if (n > 0 && (size_t)n < size) n += snprintf(buf + n, size - (size_t)n, "-v");
  for (i = 0; i < p->n_rate && n > 0 && (size_t)n < size; i++)
    n += snprintf(buf + n, size - (size_t)n, "%s%g", i ? "_" : "", p->rate[i]);
  return (n < 0 || (size_t)n >= size) ? -1 : 0;
}

typedef struct {
  const fig5_params *p;
  int R; /* realizations per point */
} ctx5;

static int realization(fig_task *task, const fig_args *a, void *vctx)
{
  const ctx5 *c = vctx;
  const fig5_params *p = c->p;
  int pt = task->index / c->R, d = pt / p->n_rate, k = pt % p->n_rate, loaded = 0, rc = 1;
  double total = p->prepare + p->so.t_max + p->so.t_avg;
  vx_network *net = NULL;
  vx_protocol *pr = NULL;
  int started;
  char who[128];
  (void)a;
  snprintf(who, sizeof who, "fig5 realization %d (DeltaLambda/Lambda0 = %g, V~xy = %g, seed %lu)",
           task->index, p->dl[d], p->rate[k], task->seed);
  loaded = steady_resume(task->checkpoint, who, p->prepare, p->dt, &p->so, &pr, &net);
  if (!loaded) {
    if (vx_network_create_hexagonal(&net, p->n, p->n, NULL) != VX_OK) {
      fprintf(stderr, "%s: vx_network_create_hexagonal: %s\n", who, vx_last_error());
      goto done;
    }
    if ((started = steady_start(&pr, net, task, who, p->dt, 0.5 * LAMBDA0, p->prepare, total,
                                &p->so)) != 0) {
      rc = started < 0; /* 1: a failed run, recorded */
      goto done;
    }
  }
  if (vx_protocol_set_delta_lambda(pr, p->dl[d] * LAMBDA0) != VX_OK) {
    fprintf(stderr, "%s: vx_protocol_set_delta_lambda: %s\n", who, vx_last_error());
    goto done;
  }
  rc = steady_measure(pr, net, VX_BOX_SIMPLE_SHEAR, p->rate[k], &p->so, task, task->checkpoint,
                      p->prepare, total, who, task->result);
done:
  vx_protocol_destroy(pr);
  vx_network_destroy(net);
  return rc;
}

/* Ensemble value of field f at point pt: mean over realizations; SE over
 * realizations, or (one realization) the run's own batch SE field fse. */
static void point_stat(const double *res, int size, int R, int pt, int f, int fse, double *m,
                       double *se)
{
  fig_mean_se(res + (size_t)pt * R * size + f, R, size, m, se);
  if (R < 2) *se = fse >= 0 ? res[(size_t)pt * R * size + fse] : NAN;
}

/* Fit k1, k3 of the nonlinear model to the Q^ss of noise level d, from
 * several starts (all with a stable state at every rate); keeps the lowest
 * chi2. Returns VX_OK or the status of the last failed attempt. */
static vx_status fit_row(const fig5_params *p, const double *qxx, const double *qxy,
                         vx_continuum_model *best, vx_continuum_fit_result *fr)
{
  static const double starts[][2] = {{0.2, 2.0}, {0.5, 10.0}, {-0.03, 1.0}, {0.05, 0.5}};
  vx_continuum_steady_data data;
  vx_status st = VX_ERR_NOT_CONVERGED, got = VX_ERR_NOT_CONVERGED;
  size_t s;
  char msg[512] = "";
  double v[MAX_RATE], x[MAX_RATE], y[MAX_RATE];
  int k, n = 0;
  for (k = 0; k < p->n_rate; k++)
    if (isfinite(qxx[k]) && isfinite(qxy[k])) { /* failed runs are NAN */
      v[n] = p->rate[k];
      x[n] = qxx[k];
      y[n] = qxy[k];
      n++;
    }
  vx_continuum_steady_data_init(&data);
  data.mode = VX_BOX_SIMPLE_SHEAR;
  data.count = (size_t)n;
  data.v0 = v;
  data.q_xx = x;
  data.q_xy = y;
  for (s = 0; s < sizeof starts / sizeof starts[0]; s++) {
    vx_continuum_model m;
    vx_continuum_fit_result r;
    vx_continuum_model_init(&m, VX_MODEL_NONLINEAR);
    m.k1 = starts[s][0];
    m.k3 = starts[s][1];
    st = vx_continuum_fit_steady(&r, &m, &data, NULL);
    if (st == VX_OK && (got != VX_OK || r.chi2 < fr->chi2)) {
      *best = m;
      *fr = r;
      got = VX_OK;
    } else if (st != VX_OK)
      snprintf(msg, sizeof msg, "%s", vx_last_error());
  }
  if (got != VX_OK) fprintf(stderr, "fig5: note: k1, k3 fit failed from every start: %s\n", msg);
  return got == VX_OK ? VX_OK : st;
}

static void describe(fig_tsv *t, const fig5_params *p, int R)
{
  int i;
  char dl[256] = "", v[256] = "";
  for (i = 0; i < p->n_dl; i++)
    snprintf(dl + strlen(dl), sizeof dl - strlen(dl), "%s%g", i ? ", " : "", p->dl[i]);
  for (i = 0; i < p->n_rate; i++)
    snprintf(v + strlen(v), sizeof v - strlen(v), "%s%g", i ? ", " : "", p->rate[i]);
  fig_tsv_param(t, "network", "%d x %d hexagonal cells, paper Table I parameters, dt = %g", p->n,
                p->n, p->dt);
  fig_tsv_param(t, "protocol",
                "prepare %g tau fixed box at DeltaLambda/Lambda0 = 0.5; then DeltaLambda/Lambda0 "
                "= d and simple shear (Lees-Edwards) at V~xy = v0 from t = 0",
                p->prepare);
  fig_tsv_param(t, "noise_levels", "DeltaLambda/Lambda0 in {%s}", dl);
  fig_tsv_param(t, "rates", "V~xy in {%s} 1/tau", v);
  fig_tsv_param(t, "plateau",
                "samples of Q (dual triangulation) every %g tau; plateau at the first t >= %g "
                "with |drift| <= %g for Q_xx and Q_xy (drift = slope of %d block means over the "
                "last %g tau times %g tau); search stops at t = %g (reached = 0)",
                p->so.sample_dt, p->so.window, p->so.tol, STEADY_BLOCKS, p->so.window,
                p->so.window, p->so.t_max);
  fig_tsv_param(t, "average",
                "steady state = mean over (t_p, t_p + %g]; SE over %d realization(s) per point "
                "(with one realization: %d batch means of the run)",
                p->so.t_avg, R, STEADY_BATCHES);
}

int main(int argc, char **argv)
{
  fig_args a;
  double tol = NAN, window = NAN, tmax = NAN, tavg = NAN, n_cells = NAN, dl_only = NAN;
  fig_option opts[] = {
    {"n", "network of N x N cells, N even (default: paper 30, quick 10, smoke 6)", &n_cells},
    {"dl", "run only the noise level DeltaLambda/Lambda0 = D, a row of Table II: 0.2, 0.25, "
           "0.3, 0.35, 0.4 or 0.5 (default: the scale's levels)", &dl_only},
    {"tol", "plateau drift tolerance over the window [1] (default: 0.01; smoke 0.02)", &tol},
    {"window", "plateau-test window [tau] (default: paper 50, quick 20, smoke 2)", &window},
    {"tmax", "end of the plateau search [tau] (default: paper 1e4, quick 100, smoke 4)", &tmax},
    {"tavg", "averaging window [tau] (default: paper 100 (the paper's), quick 40, smoke 2)",
     &tavg},
  };
  const int nreal[3] = {1, 1, 1};
  fig5_params p;
  ctx5 c;
  char tag[256];
  double *res = NULL, t_start, wall;
  double mu = NAN, mu_se = NAN, k1[MAX_DL], k1se[MAX_DL], k3[MAX_DL], k3se[MAX_DL], rchi[MAX_DL];
  double fqxx[MAX_DL][MAX_RATE], fqxy[MAX_DL][MAX_RATE];
  int size, R, npt, d, k, i, nfail = 0;
  fig_tsv *t;

  i = fig_parse(&a, argc, argv, "fig5",
                "paper Fig. 5 / Fig. 8 / Table II: steady states under simple shear vs noise; "
                "fits mu_s, k1, k3",
                nreal, opts, (int)(sizeof opts / sizeof opts[0]));
  if (i != 0) return fig_finish(&a, i > 0 ? 0 : 1);
  defaults(&p, a.scale);
  if (!isnan(tol)) p.so.tol = tol;
  if (!isnan(window)) p.so.window = window;
  if (!isnan(tmax)) p.so.t_max = tmax;
  if (!isnan(tavg)) p.so.t_avg = tavg;
  if (!isnan(n_cells)) {
    if (!(n_cells >= 4 && n_cells <= 1000 && n_cells == floor(n_cells) &&
          fmod(n_cells, 2.0) == 0.0)) {
      fprintf(stderr, "fig5: error: --n needs an even whole number of cells from 4 to 1000, not %g\n",
              n_cells);
      return fig_finish(&a, 1);
    }
    p.n = (int)n_cells;
  }
  if (!isnan(dl_only)) {
    double k1_paper, k3_paper;
    table2(dl_only, &k1_paper, &k3_paper);
    if (isnan(k1_paper)) {
      fprintf(stderr, "fig5: error: --dl needs a row of Table II (0.2, 0.25, 0.3, 0.35, 0.4 or "
                      "0.5), not %g\n", dl_only);
      return fig_finish(&a, 1);
    }
    p.n_dl = 1;
    p.dl[0] = dl_only;
  }
  if (!(p.so.tol > 0) || !(p.so.window > 0) || !(p.so.t_max >= p.so.window) ||
      !(p.so.t_avg >= STEADY_BATCHES * p.so.sample_dt)) {
    fprintf(stderr, "fig5: error: need tol > 0, window > 0, tmax >= window, tavg >= %g\n",
            STEADY_BATCHES * p.so.sample_dt);
    return fig_finish(&a, 1);
  }
  R = a.realizations;
  npt = p.n_dl * p.n_rate;
  size = steady_result_size(&p.so);
  if (make_tag(&p, &a, tag, sizeof tag) != 0) {
    fprintf(stderr, "fig5: error: sweep tag too long\n");
    return fig_finish(&a, 1);
  }
  res = malloc((size_t)npt * R * size * sizeof *res);
  if (!res) {
    fprintf(stderr, "fig5: error: out of memory\n");
    return fig_finish(&a, 1);
  }
  c.p = &p;
  c.R = R;
  t_start = fig_now();
  if (fig_run_ensemble(&a, tag, npt * R, size, realization, &c, res) != 0) {
    free(res);
    return fig_finish(&a, 1);
  }
  wall = fig_now() - t_start;
  if (!fig_is_root(&a)) {
    free(res);
    return fig_finish(&a, 0);
  }

  /* --- fits --- */
  {
    double *q = malloc((size_t)npt * 2 * sizeof *q), *s = q ? q + npt : NULL;
    vx_continuum_model m;
    vx_continuum_fit_result fr;
    vx_continuum_stress_data sd;
    if (!q) goto fail;
    int nq = 0;
    for (i = 0; i < npt; i++) {
      double m1, m2, se;
      point_stat(res, size, R, i, SS_QNORM, -1, &m1, &se);
      point_stat(res, size, R, i, SS_SNORM, -1, &m2, &se);
      if (!isfinite(m1) || !isfinite(m2)) continue; /* failed runs */
      q[nq] = m1;
      s[nq] = m2;
      nq++;
    }
    vx_continuum_stress_data_init(&sd);
    sd.count = (size_t)nq;
    sd.q = q;
    sd.stress = s;
    vx_continuum_model_init(&m, VX_MODEL_NONLINEAR);
    m.mu_s = 0.3;
    if (vx_continuum_fit_stress(&fr, &m, &sd, NULL) == VX_OK) {
      mu = m.mu_s;
      mu_se = fr.std_error[0];
    } else {
      fprintf(stderr, "fig5: note: mu_s fit failed: %s\n", vx_last_error());
      nfail++;
    }
    free(q);
    for (d = 0; d < p.n_dl; d++) {
      double qxx[MAX_RATE], qxy[MAX_RATE], se;
      for (k = 0; k < p.n_rate; k++) {
        point_stat(res, size, R, d * p.n_rate + k, SS_QXX, -1, &qxx[k], &se);
        point_stat(res, size, R, d * p.n_rate + k, SS_QXY, -1, &qxy[k], &se);
      }
      k1[d] = k1se[d] = k3[d] = k3se[d] = rchi[d] = NAN;
      for (k = 0; k < p.n_rate; k++) fqxx[d][k] = fqxy[d][k] = NAN;
      if (fit_row(&p, qxx, qxy, &m, &fr) == VX_OK) {
        k1[d] = m.k1;
        k3[d] = m.k3;
        k1se[d] = fr.std_error[0];
        k3se[d] = fr.std_error[1];
        rchi[d] = fr.reduced_chi2;
        for (k = 0; k < p.n_rate; k++) {
          vx_nematic qq;
          if (vx_continuum_steady_state(&qq, &m, VX_BOX_SIMPLE_SHEAR, p.rate[k]) == VX_OK) {
            fqxx[d][k] = qq.xx;
            fqxy[d][k] = qq.xy;
          }
        }
      } else
        nfail++;
    }
  }

  /* --- fig5_steady.tsv --- */
  t = fig_tsv_open(&a, "fig5_steady.tsv",
                   "steady states under simple shear per noise level and rate (paper Fig. 5, 8)");
  if (!t) goto fail;
  describe(t, &p, R);
  fig_tsv_param(t, "columns",
                "Q = mean elongation, dual triangulation (the fitted one); Qsub = subcellular; "
                "S = shear stress Sigma~; norms of the averaged tensors; fit_* = fitted model "
                "(fig5_fit.tsv), paper_* = Table II model; rate_measured = gamma/(2t) of the box");
  fig_tsv_columns(t, "dl[1]", "v0[1/tau]", "Qxx[1]", "Qxx_se[1]", "Qxy[1]", "Qxy_se[1]",
                  "Qnorm[1]", "Qnorm_se[1]", "Qsub_xx[1]", "Qsub_xy[1]", "Sxx[K A0]",
                  "Sxy[K A0]", "Snorm[K A0]", "Snorm_se[K A0]", "t_plateau[tau]", "reached[1]",
                  "drift_xx[1]", "drift_xy[1]", "rate_measured[1/tau]", "t1_rate[1/(cell tau)]",
                  "failed[1]", "fit_Qxx[1]", "fit_Qxy[1]", "paper_Qxx[1]", "paper_Qxy[1]", NULL);
  for (d = 0; d < p.n_dl; d++)
    for (k = 0; k < p.n_rate; k++) {
      int pt = d * p.n_rate + k, j;
      static const int f[][2] = {{SS_QXX, SS_QXX_SE},   {SS_QXY, SS_QXY_SE},
                                 {SS_QNORM, SS_QNORM_SE}, {SS_QSUB_XX, -1},
                                 {SS_QSUB_XY, -1},      {SS_SXX, -1},
                                 {SS_SXY, -1},          {SS_SNORM, SS_SNORM_SE},
                                 {SS_T_PLATEAU, -1},    {SS_REACHED, -1},
                                 {SS_DRIFT_XX, -1},     {SS_DRIFT_XY, -1},
                                 {SS_RATE_MEASURED, -1}, {SS_T1_RATE, -1},
                                 {SS_FAILED, -1}};
      double pk1, pk3, px = NAN, py = NAN;
      vx_continuum_model pm;
      vx_nematic qq;
      FILE *fo = fig_tsv_file(t);
      fprintf(fo, "%g\t%g", p.dl[d], p.rate[k]);
      for (j = 0; j < (int)(sizeof f / sizeof f[0]); j++) {
        double m, se;
        point_stat(res, size, R, pt, f[j][0], f[j][1], &m, &se);
        steady_put(fo, m, 0);
        if (f[j][1] >= 0) steady_put(fo, se, 1);
      }
      table2(p.dl[d], &pk1, &pk3);
      vx_continuum_model_init(&pm, VX_MODEL_NONLINEAR);
      if (!isnan(pk1)) {
        pm.k1 = pk1;
        pm.k3 = pk3;
        if (vx_continuum_steady_state(&qq, &pm, VX_BOX_SIMPLE_SHEAR, p.rate[k]) == VX_OK) {
          px = qq.xx;
          py = qq.xy;
        }
      }
      steady_put(fo, fqxx[d][k], 0);
      steady_put(fo, fqxy[d][k], 0);
      steady_put(fo, px, 0);
      steady_put(fo, py, 0);
      fputc('\n', fo);
    }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig5_series.tsv --- */
  t = fig_tsv_open(&a, "fig5_series.tsv", "Q(t) of every run, bin means (plateau detection)");
  if (!t) goto fail;
  describe(t, &p, R);
  fig_tsv_columns(t, "dl[1]", "v0[1/tau]", "realization[1]", "t[tau]", "Qxx[1]", "Qxy[1]",
                  "t_plateau[tau]", NULL);
  for (i = 0; i < npt * R; i++) {
    char prefix[96];
    int pt = i / R;
    snprintf(prefix, sizeof prefix, "%g\t%g\t%d", p.dl[pt / p.n_rate], p.rate[pt % p.n_rate],
             i % R);
    steady_put_series(fig_tsv_file(t), prefix, res + (size_t)i * size, &p.so);
  }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig5_model.tsv --- */
  t = fig_tsv_open(&a, "fig5_model.tsv",
                   "nonlinear model steady states on a fine rate grid: fitted and Table II");
  if (!t) goto fail;
  describe(t, &p, R);
  fig_tsv_columns(t, "dl[1]", "v0[1/tau]", "fit_Qxx[1]", "fit_Qxy[1]", "paper_Qxx[1]",
                  "paper_Qxy[1]", NULL);
  for (d = 0; d < p.n_dl; d++) {
    double lo = p.rate[0] / 2, hi = p.rate[p.n_rate - 1] * 2, pk1, pk3;
    table2(p.dl[d], &pk1, &pk3);
    for (k = 0; k <= 60; k++) {
      double v = lo * pow(hi / lo, k / 60.0), out[4] = {NAN, NAN, NAN, NAN};
      vx_continuum_model m;
      vx_nematic qq;
      vx_continuum_model_init(&m, VX_MODEL_NONLINEAR);
      if (!isnan(k1[d])) {
        m.k1 = k1[d];
        m.k3 = k3[d];
        if (vx_continuum_steady_state(&qq, &m, VX_BOX_SIMPLE_SHEAR, v) == VX_OK) {
          out[0] = qq.xx;
          out[1] = qq.xy;
        }
      }
      if (!isnan(pk1)) {
        m.k1 = pk1;
        m.k3 = pk3;
        if (vx_continuum_steady_state(&qq, &m, VX_BOX_SIMPLE_SHEAR, v) == VX_OK) {
          out[2] = qq.xx;
          out[3] = qq.xy;
        }
      }
      fprintf(fig_tsv_file(t), "%g\t%.6g", p.dl[d], v);
      for (i = 0; i < 4; i++) steady_put(fig_tsv_file(t), out[i], 0);
      fputc('\n', fig_tsv_file(t));
    }
    fprintf(fig_tsv_file(t), "\n");
  }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig5_stress.tsv --- */
  t = fig_tsv_open(&a, "fig5_stress.tsv", "|Sigma~| = mu_s |Q|: fitted slope and the paper's");
  if (!t) goto fail;
  fig_tsv_param(t, "mu_s", "fit %.6g +- %.3g, paper 0.44 K A0", mu, mu_se);
  fig_tsv_columns(t, "Qnorm[1]", "fit[K A0]", "paper[K A0]", NULL);
  for (k = 0; k <= 10; k++)
  {
    fprintf(fig_tsv_file(t), "%g", 0.05 * k);
    steady_put(fig_tsv_file(t), mu * 0.05 * k, 0);
    steady_put(fig_tsv_file(t), 0.44 * 0.05 * k, 0);
    fputc('\n', fig_tsv_file(t));
  }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig5_fit.tsv --- */
  {
    double dlc = NAN, dlc_se = NAN, pk1, pk3;
    char name[64];
    for (d = 0; d + 1 < p.n_dl; d++)
      if (!isnan(k1[d]) && !isnan(k1[d + 1]) && (k1[d] < 0) != (k1[d + 1] < 0)) {
        /* zero of the line through (dl_a, k1_a), (dl_b, k1_b); SE by linear
         * propagation of the two (independent) k1 SEs:
         * d dlc / d k1_a = -w k1_b / D^2, d dlc / d k1_b = w k1_a / D^2,
         * with w = dl_b - dl_a and D = k1_b - k1_a */
        double a1 = k1[d], b1 = k1[d + 1], w = p.dl[d + 1] - p.dl[d], D = b1 - a1;
        dlc = p.dl[d] + w * (0 - a1) / D;
        dlc_se = w * hypot(b1 * k1se[d], a1 * k1se[d + 1]) / (D * D);
        break;
      }
    t = fig_tsv_open(&a, "fig5_fit.tsv",
                     "fits: mu_s (Fig. 5B), k1 and k3 per noise level (Table II), noise level "
                     "of the k1 sign change");
    if (!t) goto fail;
    describe(t, &p, R);
    fig_tsv_param(t, "fits",
                  "unit weights, SE scaled by sqrt(reduced chi2); k1, k3: vx_continuum_fit_steady "
                  "(Q_xx and Q_xy, App. D convention), best of 4 starts; mu_s: "
                  "vx_continuum_fit_stress of |Sigma~^ss| against |Q^ss|, all points");
    for (d = 0; d < p.n_dl; d++)
      fig_tsv_param(t, "reduced_chi2", "DeltaLambda/Lambda0 = %g: %.4g", p.dl[d], rchi[d]);
    fig_tsv_param(t, "dl_c", "%s", isnan(dlc) ? "k1 does not change sign between the noise "
                                                "levels fitted (no dl_c row)"
                                              : "linear interpolation of k1 between the first "
                                                "pair of adjacent noise levels where its sign "
                                                "changes; SE propagated from their k1 SEs");
    fig_tsv_columns(t, "parameter", "value", "se", "paper", "paper_se", NULL);
    printf("fig5: %d x %d, %d noise level(s) x %d rates x %d realization(s), %s scale, %.1f s "
           "wall for the sweep\n",
           p.n, p.n, p.n_dl, p.n_rate, R, fig_scale_name(a.scale), wall);
    fig_fit_row(t, "mu_s", mu, mu_se, 0.44, NAN);
    for (d = 0; d < p.n_dl; d++) {
      table2(p.dl[d], &pk1, &pk3);
      snprintf(name, sizeof name, "k1_dl%.2f", p.dl[d]);
      fig_fit_row(t, name, k1[d], k1se[d], pk1, NAN);
      snprintf(name, sizeof name, "k3_dl%.2f", p.dl[d]);
      fig_fit_row(t, name, k3[d], k3se[d], pk3, NAN);
    }
    if (!isnan(dlc)) fig_fit_row(t, "dl_c", dlc, dlc_se, 0.3, NAN);
    if (fig_tsv_close(t) != 0) goto fail;
    printf("  k1 changes sign: %s", isnan(dlc) ? "no" : "yes");
    if (!isnan(dlc))
      printf(" near DeltaLambda/Lambda0 = %.3f +- %.3f (paper ~0.3)", dlc, dlc_se);
    printf("\n");
    {
      int nf = 0;
      for (i = 0; i < npt * R; i++) nf += res[(size_t)i * size + SS_FAILED] > 0.5;
      printf("  failed runs (protocol error, left out): %d of %d\n", nf, npt * R);
    }
    printf("  plateau reached:");
    for (i = 0; i < npt; i++) {
      double m, se;
      point_stat(res, size, R, i, SS_REACHED, -1, &m, &se);
      printf(" %g/%g:%s", p.dl[i / p.n_rate], p.rate[i % p.n_rate], m > 0.5 ? "yes" : "NO");
    }
    printf("\n");
  }
  free(res);
  res = NULL;
  if (fig_plot(&a, "fig5") != 0) return fig_finish(&a, 1);
  if (nfail) fprintf(stderr, "fig5: note: %d fit(s) failed (NaN in fig5_fit.tsv)\n", nfail);
  return fig_finish(&a, 0);
fail:
  free(res);
  return fig_finish(&a, 1);
}
