/* fig9: paper Fig. 9 (App. D) and Table III (xi0, xi1, chi0): magnitude of
 * the steady shear stress of a network with active stress under pure
 * shear, against the polarity angle and against the rate.
 *
 * Uses the fig7 sweep (active.h, same tag: runs it if fig7 has not).
 * Writes
 *   fig9_stress.tsv  |Sigma~^ss| per (psi, v0) with |Q^ss|, Phi^ss - psi and
 *                    the stress law (Eq. D35) at the measured elongation,
 *                    fitted and Table III;
 *   fig9_model.tsv   the chained model: reduced-model elongation (Eq. D30,
 *                    fitted as in fig7 / Table III) into the stress law
 *                    (fitted / Table III), on a fine psi grid per rate and
 *                    a fine rate grid per angle;
 *   fig9_fit.tsv     xi0, xi1, chi0 (mu_s fixed) next to Table III;
 * and fig9.png (examples/plots/fig9.gp).
 *
 * mu_s is not fitted (the paper takes it from the isotropic fit, Fig. 5B):
 * --mu-s sets it (default 0.44, the paper's; pass fig5's fitted value to
 * use this library's own).
 *
 * Usage: fig9 [--scale smoke|quick|paper] [--mu-s 0.44] [common options] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "active.h"
#include "figcommon.h"

#define PI 3.14159265358979323846

/* Stress magnitude of the chained model at (psi, v0), NAN without a
 * stable state. */
static double chained(const vx_continuum_reduced *r, const vx_continuum_model *m, double psi,
                      double v0)
{
  double q, dphi, s;
  if (vx_continuum_reduced_steady_state(&q, &dphi, r, psi, v0) != VX_OK) return NAN;
  return vx_continuum_stress_magnitude(&s, m, q, dphi) == VX_OK ? s : NAN;
}

int main(int argc, char **argv)
{
  fig_args a;
  double mu_s = 0.44;
  fig_option opts[] = {
    {"mu-s", "shear modulus mu_s held fixed in the fit [K A0] (default 0.44, paper Table III)",
     &mu_s}};
  const int nreal[3] = {1, 1, 1};
  active_params p;
  vx_continuum_reduced rfit, rpaper;
  vx_continuum_fit_result fr, rfr;
  vx_continuum_model fit, paper;
  double *res = NULL, *buf = NULL, rse[5], fse[3] = {NAN, NAN, NAN}, scale = NAN;
  double *q, *dphi, *s, *ssig;
  int ip, ir, i, rc, n, have_fit = 0, have_rfit, st;
  fig_tsv *t;

  rc = fig_parse(&a, argc, argv, "fig9",
                 "paper Fig. 9 / Table III: steady shear-stress magnitude with active stress; "
                 "fits xi0, xi1, chi0",
                 nreal, opts, 1);
  if (rc != 0) return fig_finish(&a, rc > 0 ? 0 : 1);
  memset(&fr, 0, sizeof fr);
  memset(&rfr, 0, sizeof rfr);
  memset(&fit, 0, sizeof fit);
  memset(&rfit, 0, sizeof rfit);
  if (!(mu_s > 0) || !isfinite(mu_s)) {
    fprintf(stderr, "fig9: error: --mu-s must be positive\n");
    return fig_finish(&a, 1);
  }
  if (!(res = active_sweep(&a, &p))) goto fail;
  n = p.n_psi * p.n_rate;
  if (!(buf = malloc((size_t)n * 7 * sizeof *buf))) {
    fprintf(stderr, "fig9: error: out of memory\n");
    goto fail;
  }
  if (!fig_is_root(&a)) {
    free(res);
    free(buf);
    return fig_finish(&a, 0);
  }
  q = buf;
  dphi = q + n;
  s = dphi + n;
  ssig = s + n;

  /* --- the stress fit --- */
  {
    vx_continuum_stress_data sd;
    double sq = 0, x;
    int m = 0, k;
    for (ip = 0; ip < p.n_psi; ip++)
      for (ir = 0; ir < p.n_rate; ir++) {
        i = ip * p.n_rate + ir;
        active_point(&p, res, ip, ir, SS_QNORM, -1, &q[i], &x);
        active_dphi(&p, res, ip, ir, &dphi[i], &x);
        active_point(&p, res, ip, ir, SS_SNORM, SS_SNORM_SE, &s[i], &x);
        if (isfinite(x) && x > 0) {
          sq += x * x;
          m++;
        }
      }
    /* the fit leaves out failed runs (NAN); q, dphi, s stay per point */
    {
      int nn = 0;
      double *fq = ssig + n, *fd = fq + n, *fs = fd + n;
      for (i = 0; i < n; i++) {
        ssig[i] = m ? sqrt(sq / m) : NAN;
        if (isfinite(q[i]) && isfinite(dphi[i]) && isfinite(s[i])) {
          fq[nn] = q[i];
          fd[nn] = dphi[i];
          fs[nn] = s[i];
          nn++;
        }
      }
      vx_continuum_stress_data_init(&sd);
      sd.count = (size_t)nn;
      sd.q = fq;
      sd.dphi = fd;
      sd.stress = fs;
      sd.stress_sigma = m ? ssig : NULL;
    }
    for (k = 0; k < 2; k++) {
      vx_continuum_model mm;
      vx_continuum_fit_result r;
      vx_continuum_model_init(&mm, VX_MODEL_ANISOTROPIC_NONLINEAR); /* start 0: Table III */
      mm.mu_s = mu_s;
      if (k == 1) {
        mm.xi0 = -0.05;
        mm.xi1 = 0;
        mm.chi0 = 0;
      }
      st = vx_continuum_fit_stress(&r, &mm, &sd, NULL);
      if (st == VX_OK && (!have_fit || r.chi2 < fr.chi2)) {
        fit = mm;
        fr = r;
        have_fit = 1;
      } else if (st != VX_OK)
        fprintf(stderr, "fig9: note: stress fit from start %d failed: %s\n", k, vx_last_error());
    }
    if (have_fit) {
      scale = fr.errors_scaled || fr.reduced_chi2 < 1 ? 1 : sqrt(fr.reduced_chi2);
      for (k = 0; k < (int)fr.n_params; k++) {
        int j = fr.param[k] == VX_PARAM_XI0 ? 0 : fr.param[k] == VX_PARAM_XI1 ? 1 : 2;
        fse[j] = fr.std_error[k] * scale;
      }
    }
  }
  vx_continuum_model_init(&paper, VX_MODEL_ANISOTROPIC_NONLINEAR);
  paper.mu_s = 0.44;
  vx_continuum_reduced_init(&rpaper);
  have_rfit = active_fit_reduced(&p, res, &rfit, &rfr, rse) == VX_OK;

  /* --- fig9_stress.tsv --- */
  t = active_tsv_open(&a, &p, "fig9_stress.tsv",
                      "steady shear-stress magnitude with active stress under pure shear (paper "
                      "Fig. 9)");
  if (!t) goto fail;
  fig_tsv_param(t, "columns",
                "S = |Sigma~^ss| (norm of the averaged tensor); Q, dphi: |Q^ss|, Phi^ss - psi; "
                "fit_S / paper_S: Eq. D35 at the measured Q, dphi with the fitted (mu_s = %g "
                "fixed) / Table III (mu_s = 0.44) stress law",
                mu_s);
  fig_tsv_columns(t, "psi[rad]", "v0[1/tau]", "S[K A0]", "S_se[K A0]", "Sxx[K A0]", "Sxy[K A0]",
                  "Q[1]", "dphi[rad]", "fit_S[K A0]", "paper_S[K A0]", NULL);
  for (ip = 0; ip < p.n_psi; ip++)
    for (ir = 0; ir < p.n_rate; ir++) {
      double m, se, sxx, sxy, fs = NAN, ps = NAN;
      i = ip * p.n_rate + ir;
      active_point(&p, res, ip, ir, SS_SNORM, SS_SNORM_SE, &m, &se);
      active_point(&p, res, ip, ir, SS_SXX, -1, &sxx, &se);
      active_point(&p, res, ip, ir, SS_SXY, -1, &sxy, &se);
      active_point(&p, res, ip, ir, SS_SNORM, SS_SNORM_SE, &m, &se);
      if (have_fit && vx_continuum_stress_magnitude(&fs, &fit, q[i], dphi[i]) != VX_OK) fs = NAN;
      if (vx_continuum_stress_magnitude(&ps, &paper, q[i], dphi[i]) != VX_OK) ps = NAN;
      {
        FILE *fo = fig_tsv_file(t);
        fprintf(fo, "%.6f\t%g", p.psi[ip], p.rate[ir]);
        steady_put(fo, m, 0);
        steady_put(fo, se, 1);
        steady_put(fo, sxx, 0);
        steady_put(fo, sxy, 0);
        steady_put(fo, q[i], 0);
        steady_put(fo, dphi[i], 0);
        steady_put(fo, fs, 0);
        steady_put(fo, ps, 0);
        fputc('\n', fo);
      }
    }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig9_model.tsv --- */
  t = active_tsv_open(&a, &p, "fig9_model.tsv",
                      "chained model |Sigma~^ss|(psi, v0): reduced-model elongation into the "
                      "stress law; block 1: psi grid per rate, block 2: rate grid per angle");
  if (!t) goto fail;
  fig_tsv_columns(t, "psi[rad]", "v0[1/tau]", "fit_S[K A0]", "paper_S[K A0]", NULL);
  for (ir = 0; ir < p.n_rate; ir++) {
    for (i = 0; i <= 90; i++) {
      double psi = PI * i / 90;
      fprintf(fig_tsv_file(t), "%.6f\t%g", psi, p.rate[ir]);
      steady_put(fig_tsv_file(t),
                 have_fit && have_rfit ? chained(&rfit, &fit, psi, p.rate[ir]) : NAN, 0);
      steady_put(fig_tsv_file(t), chained(&rpaper, &paper, psi, p.rate[ir]), 0);
      fputc('\n', fig_tsv_file(t));
    }
    fprintf(fig_tsv_file(t), "\n");
  }
  fprintf(fig_tsv_file(t), "\n");
  for (ip = 0; ip < p.n_psi; ip++) {
    for (i = 0; i <= 40; i++) {
      double v = p.rate[p.n_rate - 1] * i / 40;
      fprintf(fig_tsv_file(t), "%.6f\t%.6g", p.psi[ip], v);
      steady_put(fig_tsv_file(t), have_fit && have_rfit ? chained(&rfit, &fit, p.psi[ip], v) : NAN,
                 0);
      steady_put(fig_tsv_file(t), chained(&rpaper, &paper, p.psi[ip], v), 0);
      fputc('\n', fig_tsv_file(t));
    }
    fprintf(fig_tsv_file(t), "\n");
  }
  if (fig_tsv_close(t) != 0) goto fail;

  /* --- fig9_fit.tsv --- */
  t = active_tsv_open(&a, &p, "fig9_fit.tsv",
                      "anisotropic stress law (Eq. D34/D35) fitted to |Sigma~^ss| (Table III)");
  if (!t) goto fail;
  fig_tsv_param(t, "fit",
                "vx_continuum_fit_stress, mu_s = %g fixed, xi0, xi1, chi0 free (xi1 multiplies "
                "(1/2) Tr[p.q], docs/continuum.md); one pooled uncertainty (RMS of the point "
                "SEs), SE scaled by max(1, sqrt(reduced chi2)) = %.3g; best of 2 starts",
                mu_s, scale);
  active_chi2_param(t, have_fit ? &fr : NULL);
  fig_tsv_columns(t, "parameter", "value", "se", "paper", "paper_se", NULL);
  printf("fig9: %d x %d, %d angles x %d rates x %d realization(s), %s scale\n", p.nx, p.ny,
         p.n_psi, p.n_rate, p.R, fig_scale_name(a.scale));
  fig_fit_row(t, "mu_s(fixed)", mu_s, NAN, 0.44, NAN);
  fig_fit_row(t, "xi0", have_fit ? fit.xi0 : NAN, fse[0], paper.xi0, NAN);
  fig_fit_row(t, "xi1", have_fit ? fit.xi1 : NAN, fse[1], paper.xi1, NAN);
  fig_fit_row(t, "chi0", have_fit ? fit.chi0 : NAN, fse[2], paper.chi0, NAN);
  if (fig_tsv_close(t) != 0) goto fail;
  if (have_fit) printf("  reduced chi2 %.3g (dof %zu)\n", fr.reduced_chi2, fr.dof);
  free(res);
  free(buf);
  res = buf = NULL;
  if (fig_plot(&a, "fig9") != 0) return fig_finish(&a, 1);
  return fig_finish(&a, 0);
fail:
  free(res);
  free(buf);
  return fig_finish(&a, 1);
}
