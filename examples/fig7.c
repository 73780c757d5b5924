/* fig7: paper Fig. 7 and Table III (beta1..beta4, lambda0): steady
 * elongation of a network with active stress under pure shear, against
 * the polarity angle psi.
 *
 * Runs (or reads back) the active-stress sweep of active.h: every (psi,
 * V~xx) point prepared in a fixed box with Sigma_a = 0.04 at angle psi,
 * then sheared until Q plateaus and averaged (steady.h). Writes
 *   fig7_steady.tsv  |Q^ss|, |Q^ss| - |Q0^ss|, Phi^ss - psi per point, with
 *                    the fitted and the Table III reduced model;
 *   fig7_susc.tsv    d|Q^ss|/dV~xx at V~xx = 0.025 (finite difference of
 *                    the two rates around it) against psi, and the models
 *                    (Eq. D31);
 *   fig7_model.tsv   the models on a fine psi grid;
 *   fig7_series.tsv  Q(t) of every run;
 *   fig7_fit.tsv     beta1..beta4, lambda0 (Eq. D30 fit, Table III) and the
 *                    measured |Q^ss| - |Q0^ss| at V~xx = 0.05, psi = 0 and
 *                    pi/2 (paper: about +0.06 and -0.08);
 * and fig7.png (examples/plots/fig7.gp).
 *
 * Sign of Phi - psi: libvertex's Eq. D30b has the sign that solves the
 * model (docs/continuum.md); the paper prints the opposite sign.
 *
 * Usage: fig7 [--scale smoke|quick|paper] [common options] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "active.h"
#include "figcommon.h"

#define PI 3.14159265358979323846

/* Reduced-model |q| and dphi, NAN where there is no stable state. */
static void reduced(const vx_continuum_reduced *r, double psi, double v0, double *q, double *dphi)
{
  if (vx_continuum_reduced_steady_state(q, dphi, r, psi, v0) != VX_OK) *q = *dphi = NAN;
}

static double suscept(const vx_continuum_reduced *r, double psi, double v0)
{
  double s;
  return vx_continuum_reduced_susceptibility(&s, r, psi, v0) == VX_OK ? s : NAN;
}

int main(int argc, char **argv)
{
  fig_args a;
  const int nreal[3] = {1, 1, 1};
  active_params p;
  vx_continuum_reduced fit, paper;
  vx_continuum_fit_result fr;
  double *res = NULL, se[5] = {NAN, NAN, NAN, NAN, NAN}, t_start, wall, q0[ACTIVE_MAX_PSI],
         q0se[ACTIVE_MAX_PSI];
  int ip, ir, rc, have_fit, size, ia = -1, ib = -1, i;
  fig_tsv *t;

  rc = fig_parse(&a, argc, argv, "fig7",
                 "paper Fig. 7 / Table III: steady elongation with active stress under pure "
                 "shear vs polarity angle; fits beta1..beta4, lambda0",
                 nreal, NULL, 0);
  if (rc != 0) return fig_finish(&a, rc > 0 ? 0 : 1);
  memset(&fr, 0, sizeof fr);
  memset(&fit, 0, sizeof fit);
  t_start = fig_now();
  if (!(res = active_sweep(&a, &p))) return fig_finish(&a, 1);
  size = steady_result_size(&p.so);
  wall = fig_now() - t_start;
  if (!fig_is_root(&a)) {
    free(res);
    return fig_finish(&a, 0);
  }
  vx_continuum_reduced_init(&paper);
  have_fit = active_fit_reduced(&p, res, &fit, &fr, se) == VX_OK;
  for (ip = 0; ip < p.n_psi; ip++)
    active_point(&p, res, ip, 0, SS_QNORM, SS_QNORM_SE, &q0[ip], &q0se[ip]);
  /* the two rates around 0.025 for the susceptibility */
  for (ir = 0; ir < p.n_rate; ir++) {
    if (p.rate[ir] < 0.025 - 1e-12) ia = ir;
    if (ib < 0 && p.rate[ir] > 0.025 + 1e-12) ib = ir;
  }

  /* --- fig7_steady.tsv --- */
  t = active_tsv_open(&a, &p, "fig7_steady.tsv",
                      "steady elongation with active stress under pure shear (paper Fig. 7A, B)");
  if (!t) goto fail;
  fig_tsv_param(t, "columns",
                "Q = mean elongation (dual triangulation); dQ = |Q^ss| - |Q0^ss| with Q0 the "
                "v0 = 0 point at the same psi; dphi = Phi^ss - psi; fit_* / paper_*: reduced "
                "model (Eq. D30) with the fitted / Table III parameters");
  fig_tsv_columns(t, "psi[rad]", "v0[1/tau]", "Qnorm[1]", "Qnorm_se[1]", "dQ[1]", "dQ_se[1]",
                  "dphi[rad]", "dphi_se[rad]", "Qxx[1]", "Qxy[1]", "Snorm[K A0]",
                  "t_plateau[tau]", "reached[1]", "drift_xx[1]", "drift_xy[1]",
                  "rate_measured[1/tau]", "t1_rate[1/(cell tau)]", "failed[1]", "fit_Q[1]",
                  "fit_dQ[1]",
                  "fit_dphi[rad]", "paper_Q[1]", "paper_dQ[1]", "paper_dphi[rad]", NULL);
  for (ip = 0; ip < p.n_psi; ip++)
    for (ir = 0; ir < p.n_rate; ir++) {
      static const int f[] = {SS_QXX, SS_QXY, SS_SNORM, SS_T_PLATEAU, SS_REACHED, SS_DRIFT_XX,
                              SS_DRIFT_XY, SS_RATE_MEASURED, SS_T1_RATE, SS_FAILED};
      double q, qse, dp, dpse, m, s, fq = NAN, fdp = NAN, fq0 = NAN, pq, pdp, pq0, x;
      FILE *fo = fig_tsv_file(t);
      size_t j;
      active_point(&p, res, ip, ir, SS_QNORM, SS_QNORM_SE, &q, &qse);
      active_dphi(&p, res, ip, ir, &dp, &dpse);
      fprintf(fo, "%.6f\t%g", p.psi[ip], p.rate[ir]);
      steady_put(fo, q, 0);
      steady_put(fo, qse, 1);
      steady_put(fo, q - q0[ip], 0);
      steady_put(fo, ir ? hypot(qse, q0se[ip]) : 0.0, 1);
      steady_put(fo, dp, 0);
      steady_put(fo, dpse, 1);
      for (j = 0; j < sizeof f / sizeof f[0]; j++) {
        active_point(&p, res, ip, ir, f[j], -1, &m, &s);
        steady_put(fo, m, 0);
      }
      if (have_fit) {
        reduced(&fit, p.psi[ip], p.rate[ir], &fq, &fdp);
        reduced(&fit, p.psi[ip], 0, &fq0, &x);
      }
      reduced(&paper, p.psi[ip], p.rate[ir], &pq, &pdp);
      reduced(&paper, p.psi[ip], 0, &pq0, &x);
      steady_put(fo, fq, 0);
      steady_put(fo, fq - fq0, 0);
      steady_put(fo, fdp, 0);
      steady_put(fo, pq, 0);
      steady_put(fo, pq - pq0, 0);
      steady_put(fo, pdp, 0);
      fputc('\n', fo);
    }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig7_susc.tsv --- */
  t = active_tsv_open(&a, &p, "fig7_susc.tsv",
                      "susceptibility d|Q^ss|/dV~xx at V~xx = 0.025 (paper Fig. 7C)");
  if (!t) goto fail;
  if (ia >= 0 && ib >= 0)
    fig_tsv_param(t, "difference",
                  "(|Q^ss|(%g) - |Q^ss|(%g)) / %g, a central difference at %g; models: Eq. D31 "
                  "at 0.025",
                  p.rate[ib], p.rate[ia], p.rate[ib] - p.rate[ia],
                  0.5 * (p.rate[ia] + p.rate[ib]));
  fig_tsv_columns(t, "psi[rad]", "dQdV[tau]", "dQdV_se[tau]", "fit[tau]", "paper[tau]", NULL);
  for (ip = 0; ip < p.n_psi; ip++) {
    double qa = NAN, qb = NAN, sa = NAN, sb = NAN, d = NAN, dse = NAN;
    if (ia >= 0 && ib >= 0) {
      active_point(&p, res, ip, ia, SS_QNORM, SS_QNORM_SE, &qa, &sa);
      active_point(&p, res, ip, ib, SS_QNORM, SS_QNORM_SE, &qb, &sb);
      d = (qb - qa) / (p.rate[ib] - p.rate[ia]);
      dse = hypot(sa, sb) / (p.rate[ib] - p.rate[ia]);
    }
    fprintf(fig_tsv_file(t), "%.6f", p.psi[ip]);
    steady_put(fig_tsv_file(t), d, 0);
    steady_put(fig_tsv_file(t), dse, 1);
    steady_put(fig_tsv_file(t), have_fit ? suscept(&fit, p.psi[ip], 0.025) : NAN, 0);
    steady_put(fig_tsv_file(t), suscept(&paper, p.psi[ip], 0.025), 0);
    fputc('\n', fig_tsv_file(t));
  }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig7_model.tsv --- */
  t = active_tsv_open(&a, &p, "fig7_model.tsv",
                      "reduced model (Eq. D30, D31) on a fine psi grid");
  if (!t) goto fail;
  fig_tsv_columns(t, "v0[1/tau]", "psi[rad]", "fit_dQ[1]", "fit_dphi[rad]", "paper_dQ[1]",
                  "paper_dphi[rad]", "fit_susc[tau]", "paper_susc[tau]", NULL);
  for (ir = 1; ir < p.n_rate; ir++) {
    for (i = 0; i <= 90; i++) {
      double psi = PI * i / 90, fq = NAN, fdp = NAN, fq0 = NAN, pq, pdp, pq0, x;
      if (have_fit) {
        reduced(&fit, psi, p.rate[ir], &fq, &fdp);
        reduced(&fit, psi, 0, &fq0, &x);
      }
      reduced(&paper, psi, p.rate[ir], &pq, &pdp);
      reduced(&paper, psi, 0, &pq0, &x);
      FILE *fo = fig_tsv_file(t);
      fprintf(fo, "%g\t%.6f", p.rate[ir], psi);
      steady_put(fo, fq - fq0, 0);
      steady_put(fo, fdp, 0);
      steady_put(fo, pq - pq0, 0);
      steady_put(fo, pdp, 0);
      steady_put(fo, have_fit ? suscept(&fit, psi, 0.025) : NAN, 0);
      steady_put(fo, suscept(&paper, psi, 0.025), 0);
      fputc('\n', fo);
    }
    fprintf(fig_tsv_file(t), "\n");
  }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig7_series.tsv --- */
  t = active_tsv_open(&a, &p, "fig7_series.tsv",
                      "Q(t) of every run, bin means (plateau detection)");
  if (!t) goto fail;
  fig_tsv_columns(t, "psi[rad]", "v0[1/tau]", "realization[1]", "t[tau]", "Qxx[1]", "Qxy[1]",
                  "t_plateau[tau]", NULL);
  for (i = 0; i < p.n_psi * p.n_rate * p.R; i++) {
    char prefix[96];
    int pt = i / p.R;
    snprintf(prefix, sizeof prefix, "%.6f\t%g\t%d", p.psi[pt / p.n_rate], p.rate[pt % p.n_rate],
             i % p.R);
    steady_put_series(fig_tsv_file(t), prefix, res + (size_t)i * size, &p.so);
  }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig7_fit.tsv --- */
  t = active_tsv_open(&a, &p, "fig7_fit.tsv",
                      "reduced anisotropic model (Eq. D30) fitted to |Q^ss| and Phi^ss - psi "
                      "(Table III), and the paper's quoted changes at V~xx = 0.05");
  if (!t) goto fail;
  fig_tsv_param(t, "fit",
                "vx_continuum_fit_reduced on every (psi, v0) point; one pooled uncertainty per "
                "quantity (RMS of the point SEs); SE scaled by max(1, sqrt(reduced chi2)) = "
                "%.3g; best of 2 starts (Table III, data-based)",
                have_fit ? (fr.reduced_chi2 > 1 ? sqrt(fr.reduced_chi2) : 1.0) : NAN);
  active_chi2_param(t, have_fit ? &fr : NULL);
  fig_tsv_columns(t, "parameter", "value", "se", "paper", "paper_se", NULL);
  printf("fig7: %d x %d, %d angles x %d rates x %d realization(s), %s scale, %.1f s wall for "
         "the sweep\n",
         p.nx, p.ny, p.n_psi, p.n_rate, p.R, fig_scale_name(a.scale), wall);
  fig_fit_row(t, "beta1", have_fit ? fit.beta1 : NAN, se[0], paper.beta1, NAN);
  fig_fit_row(t, "beta2", have_fit ? fit.beta2 : NAN, se[1], paper.beta2, NAN);
  fig_fit_row(t, "beta3", have_fit ? fit.beta3 : NAN, se[2], paper.beta3, NAN);
  fig_fit_row(t, "beta4", have_fit ? fit.beta4 : NAN, se[3], paper.beta4, NAN);
  fig_fit_row(t, "lambda0", have_fit ? fit.lambda0 : NAN, se[4], paper.lambda0, NAN);
  for (ir = 0; ir < p.n_rate; ir++)
    if (fabs(p.rate[ir] - 0.05) < 1e-12) {
      int targets[2] = {0, p.n_psi % 2 == 0 ? p.n_psi / 2 : -1}, j;
      for (j = 0; j < 2; j++) {
        double q, qse;
        if (targets[j] < 0) continue;
        ip = targets[j];
        active_point(&p, res, ip, ir, SS_QNORM, SS_QNORM_SE, &q, &qse);
        fig_fit_row(t, j == 0 ? "dQ_v0.05_psi0" : "dQ_v0.05_psi_halfpi", q - q0[ip],
                    hypot(qse, q0se[ip]), j == 0 ? 0.06 : -0.08, NAN);
      }
    }
  if (fig_tsv_close(t) != 0) goto fail;
  if (have_fit)
    printf("  reduced chi2 %.3g (dof %zu)\n", fr.reduced_chi2, fr.dof);
  {
    int nr = 0, nt = 0;
    for (ip = 0; ip < p.n_psi; ip++)
      for (ir = 0; ir < p.n_rate; ir++) {
        double m, s;
        active_point(&p, res, ip, ir, SS_REACHED, -1, &m, &s);
        nt++;
        if (m >= 0.999) nr++;
      }
    printf("  plateau reached before t_max at %d of %d points\n", nr, nt);
    nr = 0;
    for (i = 0; i < p.n_psi * p.n_rate * p.R; i++) nr += res[(size_t)i * size + SS_FAILED] > 0.5;
    printf("  failed runs (protocol error, left out): %d of %d\n", nr, p.n_psi * p.n_rate * p.R);
  }
  free(res);
  res = NULL;
  if (fig_plot(&a, "fig7") != 0) return fig_finish(&a, 1);
  return fig_finish(&a, 0);
fail:
  free(res);
  return fig_finish(&a, 1);
}
