/* fig3: paper Fig. 3, shear decomposition of a network under pure shear
 * in the dual and the subcellular triangulation.
 *
 * A 10x40 network (paper scale) is prepared for 50 tau in a fixed box at
 * DeltaLambda/Lambda0 = 0.5, sheared at V~xx = 0.2 for 6 tau and relaxed
 * in the fixed box (pureshear.h). Writes fig3_series.tsv: the cumulative
 * total, cell-shape, T1, correlation, extrusion + division and residual
 * shear (xx) of both triangulations, the rearrangement shear T + D of
 * both and their difference, Q, the shear stress and the T1 count, each
 * as the mean over realizations with its standard error; and
 * fig3_summary.tsv with the numbers of the paper's claims (inset of
 * Fig. 3B: T + D agrees between triangulations; rearrangement shear
 * dominates after tau_r ~ 2). Draws fig3.png with examples/plots/fig3.gp.
 *
 * Usage: fig3 [--scale smoke|quick|paper] [--rate 0.2] [common options] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "figcommon.h"
#include "pureshear.h"

/* Mean and SE over realizations of g(row) at sample k. */
typedef double (*row_fn)(const double *row);

static double rearr_dual(const double *r) { return r[PS_DUAL + PS_T1] + r[PS_DUAL + PS_CORR]; }
static double rearr_sub(const double *r) { return r[PS_SUB + PS_T1] + r[PS_SUB + PS_CORR]; }
static double rearr_diff(const double *r) { return rearr_sub(r) - rearr_dual(r); }
static double ec_dual(const double *r) { return r[PS_DUAL + PS_EXTR] + r[PS_DUAL + PS_DIV]; }
static double ec_sub(const double *r) { return r[PS_SUB + PS_EXTR] + r[PS_SUB + PS_DIV]; }

static void stat_fn(const pureshear_params *p, const double *res, int n, int k, row_fn g,
                    double *mean, double *se)
{
  int size = pureshear_result_size(p), i;
  double *v = malloc((size_t)(n > 0 ? n : 1) * sizeof *v);
  if (!v) {
    *mean = *se = NAN;
    return;
  }
  for (i = 0; i < n; i++) v[i] = g(res + (size_t)i * size + (size_t)k * PS_NFIELD);
  fig_mean_se(v, n, 1, mean, se);
  free(v);
}

/* Imposed cumulative shear V~xx at time t. */
static double imposed(const pureshear_params *p, double t)
{
  return p->rate * (t < p->shear_time ? t : p->shear_time);
}

int main(int argc, char **argv)
{
  fig_args a;
  double rate = 0.2;
  fig_option opts[] = {{"rate", "pure shear rate V~xx [1/tau] (default 0.2, the paper's)", &rate}};
  const int nreal[3] = {2, 12, 100};
  pureshear_params p;
  double *res = NULL, t_start;
  int ns, n, size, k, i, rc;
  fig_tsv *t;

  rc = fig_parse(&a, argc, argv, "fig3",
                 "paper Fig. 3: shear decomposition under pure shear, dual and subcellular "
                 "triangulations",
                 nreal, opts, 1);
  if (rc != 0) return fig_finish(&a, rc > 0 ? 0 : 1);
  pureshear_defaults(&p, a.scale, rate);
  ns = pureshear_samples(&p);
  size = pureshear_result_size(&p);
  n = a.realizations;
  res = malloc((size_t)n * (size_t)size * sizeof *res);
  if (!res) {
    fprintf(stderr, "fig3: error: out of memory for %d realizations\n", n);
    return fig_finish(&a, 1);
  }
  t_start = fig_now();
  if (pureshear_run(&a, &p, n, res) != 0) {
    free(res);
    return fig_finish(&a, 1);
  }
  if (!fig_is_root(&a)) {
    free(res);
    return fig_finish(&a, 0);
  }

  /* --- the time series --- */
  t = fig_tsv_open(&a, "fig3_series.tsv",
                   "cumulative shear decomposition (xx) under pure shear, mean and standard error "
                   "over realizations, dual and subcellular triangulations");
  if (!t) goto fail;
  pureshear_describe(t, "", &p);
  fig_tsv_param(t, "columns", "dual_* / sub_*: dual / subcellular triangulation; total = V~, "
                              "shape = DQ/Dt, t1 = T, corr = D, rearr = T + D, ec = E + C, "
                              "resid = closure residual, Q = mean elongation; *_se: standard "
                              "error; rearr_diff = rearr_sub - rearr_dual per realization");
  fig_tsv_columns(t, "t[tau]", "imposed_xx[1]", "dual_total_xx[1]", "dual_total_xx_se[1]",
                  "dual_shape_xx[1]", "dual_shape_xx_se[1]", "dual_t1_xx[1]", "dual_t1_xx_se[1]",
                  "dual_corr_xx[1]", "dual_corr_xx_se[1]", "dual_rearr_xx[1]",
                  "dual_rearr_xx_se[1]", "dual_ec_xx[1]", "dual_resid_xx[1]", "dual_Q_xx[1]",
                  "dual_Q_xx_se[1]", "sub_total_xx[1]", "sub_total_xx_se[1]", "sub_shape_xx[1]",
                  "sub_shape_xx_se[1]", "sub_t1_xx[1]", "sub_t1_xx_se[1]", "sub_corr_xx[1]",
                  "sub_corr_xx_se[1]", "sub_rearr_xx[1]", "sub_rearr_xx_se[1]", "sub_ec_xx[1]",
                  "sub_resid_xx[1]", "sub_Q_xx[1]", "sub_Q_xx_se[1]", "rearr_diff_xx[1]",
                  "rearr_diff_xx_se[1]", "stress_xx[K A0]", "stress_xx_se[K A0]", "t1_count[1]",
                  "t1_count_se[1]", NULL);
  for (k = 0; k < ns; k++) {
    FILE *f = fig_tsv_file(t);
    double m, s, tk;
    int j;
    pureshear_mean_se(&p, res, n, k, PS_T, &tk, &s);
    fprintf(f, "%.4f\t%.10g", tk, imposed(&p, tk));
    for (j = 0; j < 2; j++) {
      int b = j == 0 ? PS_DUAL : PS_SUB, c;
      const int terms[4] = {PS_TOTAL, PS_ELONG, PS_T1, PS_CORR};
      for (c = 0; c < 4; c++) {
        pureshear_mean_se(&p, res, n, k, b + terms[c], &m, &s);
        fprintf(f, "\t%.10g\t%.10g", m, s);
      }
      stat_fn(&p, res, n, k, j == 0 ? rearr_dual : rearr_sub, &m, &s);
      fprintf(f, "\t%.10g\t%.10g", m, s);
      stat_fn(&p, res, n, k, j == 0 ? ec_dual : ec_sub, &m, &s);
      fprintf(f, "\t%.10g", m);
      pureshear_mean_se(&p, res, n, k, b + PS_RESID, &m, &s);
      fprintf(f, "\t%.10g", m);
      pureshear_mean_se(&p, res, n, k, b + PS_Q, &m, &s);
      fprintf(f, "\t%.10g\t%.10g", m, s);
    }
    stat_fn(&p, res, n, k, rearr_diff, &m, &s);
    fprintf(f, "\t%.10g\t%.10g", m, s);
    pureshear_mean_se(&p, res, n, k, PS_STRESS_XX, &m, &s);
    fprintf(f, "\t%.10g\t%.10g", m, s);
    pureshear_mean_se(&p, res, n, k, PS_T1_COUNT, &m, &s);
    fprintf(f, "\t%.10g\t%.10g\n", m, s);
  }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- the claims --- */
  {
    double max_total = 0, max_resid = 0, max_xy = 0, dmax = 0, dmax_se = NAN, dmax_t = NAN,
           dmax_ref = NAN, tau_r[2] = {NAN, NAN}, share = NAN, end_d = NAN, end_d_se = NAN, end_r = NAN, end_r_se = NAN;
    int k_end = (int)floor(p.shear_time / p.sample_dt + 0.5);
    int w = (int)floor(0.5 / p.sample_dt + 0.5), j;
    /* Per realization: |V~ - imposed|, |residual|, |V~xy| (both triangulations). */
    for (i = 0; i < n; i++)
      for (k = 0; k < ns; k++) {
        const double *r = res + (size_t)i * size + (size_t)k * PS_NFIELD;
        int j;
        for (j = 0; j < 2; j++) {
          int b = j == 0 ? PS_DUAL : PS_SUB;
          double e = fabs(r[b + PS_TOTAL] - imposed(&p, r[PS_T]));
          if (e > max_total) max_total = e;
          if (fabs(r[b + PS_RESID]) > max_resid) max_resid = fabs(r[b + PS_RESID]);
          if (fabs(r[b + PS_TOTAL + 1]) > max_xy) max_xy = fabs(r[b + PS_TOTAL + 1]);
        }
      }
    /* Inset of Fig. 3B: largest |mean (T+D)_sub - (T+D)_dual| over time. */
    for (k = 0; k < ns; k++) {
      double m, s, ref, sref;
      stat_fn(&p, res, n, k, rearr_diff, &m, &s);
      if (fabs(m) > dmax || k == 0) {
        stat_fn(&p, res, n, k, rearr_dual, &ref, &sref);
        dmax = fabs(m);
        dmax_se = s;
        dmax_t = (double)k * p.sample_dt;
        dmax_ref = ref;
      }
    }
    if (k_end < ns) {
      stat_fn(&p, res, n, k_end, rearr_diff, &end_d, &end_d_se);
      stat_fn(&p, res, n, k_end, rearr_dual, &end_r, &end_r_se);
    }
    /* tau_r: first time at which rearrangements (T + D, dual) carry more
     * than a fraction f of the imposed shear rate over the window
     * [t - 0.5, t + 0.5]; f = 0.9 reads the paper's "accounts for most of
     * the pure shear and the mean cell elongation levels off", f = 0.5 is
     * the crossover of the two terms. */
    for (j = 0; j < 2; j++) {
      const double frac = j == 0 ? 0.5 : 0.9;
      for (k = w; k + w <= k_end && k + w < ns; k++) {
        double r0, r1, s;
        stat_fn(&p, res, n, k - w, rearr_dual, &r0, &s);
        stat_fn(&p, res, n, k + w, rearr_dual, &r1, &s);
        if ((r1 - r0) / (p.rate * 2 * w * p.sample_dt) > frac) {
          tau_r[j] = (double)k * p.sample_dt;
          break;
        }
      }
    }
    /* Share of the imposed shear carried by rearrangements on [2, 6]. */
    {
      int k2 = (int)floor(2.0 / p.sample_dt + 0.5);
      if (k_end < ns && k2 < k_end) {
        double r0, r1, s;
        stat_fn(&p, res, n, k2, rearr_dual, &r0, &s);
        stat_fn(&p, res, n, k_end, rearr_dual, &r1, &s);
        share = (r1 - r0) / (p.rate * (p.shear_time - 2.0));
      }
    }
    printf("fig3: %d realizations of %dx%d, V~xx = %g, %s scale (%.1f s)\n", n, p.nx, p.ny,
           p.rate, fig_scale_name(a.scale), fig_now() - t_start);
    t = fig_tsv_open(&a, "fig3_summary.tsv", "the paper's Fig. 3 claims, measured");
    if (!t) goto fail;
    pureshear_describe(t, "", &p);
    fig_tsv_param(t, "wall", "%.1f s for this program (realizations read back from disk cost 0)",
                  fig_now() - t_start);
    fig_tsv_columns(t, "parameter", "value", "se", "paper", "paper_se", NULL);
    pureshear_row(t, "max_abs_total_minus_imposed", max_total, NAN, NAN,
                  "max over realizations, samples and both triangulations of |V~xx - imposed|");
    pureshear_row(t, "max_abs_residual", max_resid, NAN, NAN,
                  "same for the closure residual (xx and xy)");
    pureshear_row(t, "max_abs_total_xy", max_xy, NAN, NAN, "same for V~xy (0 in pure shear)");
    {
      char note[256];
      snprintf(note, sizeof note,
               "inset of Fig. 3B: max over t of |mean (T+D)_sub - (T+D)_dual|, at t = %.2f where "
               "(T+D)_dual = %.4g",
               dmax_t, dmax_ref);
      pureshear_row(t, "max_rearr_diff", dmax, dmax_se, NAN, note);
      snprintf(note, sizeof note, "(T+D)_sub - (T+D)_dual at the end of the shear, t = %g",
               p.shear_time);
      pureshear_row(t, "rearr_diff_end_of_shear", end_d, end_d_se, NAN, note);
      pureshear_row(t, "rearr_dual_end_of_shear", end_r, end_r_se, NAN,
                    "(T+D)_dual at the end of the shear");
    }
    pureshear_row(t, "tau_r_90", tau_r[1], NAN, 2.0,
                  "first t at which d(T+D)_dual/dt over [t-0.5, t+0.5] exceeds 0.9 V0 (the "
                  "paper's 'rearrangements account for most of the shear, Q levels off')");
    pureshear_row(t, "tau_r_50", tau_r[0], NAN, NAN,
                  "same for 0.5 V0 (rearrangement and cell-shape rates equal)");
    pureshear_row(t, "rearr_share_2_to_end", share, NAN, NAN,
                  "[(T+D)_dual(end of shear) - (T+D)_dual(2)] / (V0 (shear time - 2))");
    if (fig_tsv_close(t) != 0) goto fail;
  }
  free(res);
  res = NULL;
  if (fig_plot(&a, "fig3") != 0) return fig_finish(&a, 1);
  return fig_finish(&a, 0);
fail:
  free(res);
  return fig_finish(&a, 1);
}
