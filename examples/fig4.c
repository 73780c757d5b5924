/* fig4: paper Fig. 4, the linear continuum model against the pure-shear
 * runs.
 *
 * Runs (or reads back: the sweep tags are those of fig3 and fig6) the
 * pure-shear ensembles at V~xx = 0.05 and 0.2 (pureshear.h), fits the
 * linear model (sigma~ = mu_s q, r = k1 q; mu_s and k1 free) to the
 * ensemble means of Q_xx (dual triangulation) and Sigma~_xx at 0.05,
 * shear and relaxation together, weighted by their standard errors, and
 * predicts the 0.2 run with the same parameters. Standard errors: the
 * delete-one jackknife over realizations (the least-squares errors, which
 * treat the time-correlated residuals as independent, are printed too).
 * Paper: mu_s = 0.47, k1 = 0.40; the prediction at 0.2 overestimates Q.
 *
 * Writes fig4_fit.tsv (parameters, SE, paper values; the prediction's
 * numbers), fig4_v0.05.tsv and fig4_v0.2.tsv (data and model curves),
 * and draws fig4.png (examples/plots/fig4.gp).
 *
 * Usage: fig4 [--scale smoke|quick|paper] [common options] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "figcommon.h"
#include "pureshear.h"

/* Largest relative overestimate and end-of-shear comparison of the model
 * against the ensemble mean Q_xx. */
static int compare(const pureshear_set *set, const vx_continuum_model *m, double *q_model_end,
                   double *q_data_end, double *q_data_end_se, double *chi2_per_point)
{
  const pureshear_params *p = set->p;
  int ns = pureshear_samples(p), k, ke = (int)floor(p->shear_time / p->sample_dt + 0.5), c = 0;
  double *q = malloc((size_t)ns * sizeof *q), chi2 = 0, mean, se;
  if (!q) return -1;
  if (pureshear_model_q(set, m, q) != VX_OK) {
    free(q);
    return -1;
  }
  for (k = 1; k < ns; k++) {
    pureshear_mean_se(p, set->results, set->n, k, PS_FIT_Q, &mean, &se);
    if (se > 0) {
      chi2 += (mean - q[k]) * (mean - q[k]) / (se * se);
      c++;
    }
  }
  *chi2_per_point = c ? chi2 / c : NAN;
  if (ke >= ns) ke = ns - 1;
  pureshear_mean_se(p, set->results, set->n, ke, PS_FIT_Q, q_data_end, q_data_end_se);
  *q_model_end = q[ke];
  free(q);
  return 0;
}

/* What NAME_v0.05.tsv and NAME_v0.2.tsv hold (pureshear_finish). */
static const char *const desc[2] = {
    "V~xx = 0.05 ensemble and the linear model fitted to it",
    "V~xx = 0.2 ensemble and the linear model with the 0.05 parameters"};

int main(int argc, char **argv)
{
  fig_args a;
  const int nreal[3] = {2, 12, 100};
  const double rates[2] = {0.05, 0.2};
  static const pureshear_paper paper[] = {{VX_PARAM_MU_S, 0.47}, {VX_PARAM_K1, 0.40}};
  pureshear_params p[2];
  pureshear_set set[2];
  double *res[2] = {NULL, NULL}, t_start, se_jk[VX_FIT_MAX_PARAMS];
  vx_continuum_model lin, lin02;
  vx_continuum_fit_result fit, fit02;
  int rc, ok = 0;
  fig_tsv *t = NULL;

  rc = fig_parse(&a, argc, argv, "fig4",
                 "paper Fig. 4: linear continuum model fitted at V~xx = 0.05, predicting 0.2",
                 nreal, NULL, 0);
  if (rc != 0) return fig_finish(&a, rc > 0 ? 0 : 1);
  t_start = fig_now();
  if ((rc = pureshear_start(&a, rates, p, res, set, t_start)) <= 0) {
    ok = rc == 0;
    goto done;
  }

  /* Fit at 0.05 (mu_s and k1 free: the default set with stress data). */
  vx_continuum_model_init(&lin, VX_MODEL_LINEAR);
  if (pureshear_fit(&lin, &fit, 0, &set[0], 1, -1, -1) != VX_OK) {
    fprintf(stderr, "fig4: error: linear fit at V~xx = 0.05: %s\n", vx_last_error());
    goto done;
  }
  pureshear_jackknife(&lin, &fit, 0, &set[0], 1, se_jk);
  /* For comparison: the same model fitted to 0.2 alone. */
  lin02 = lin;
  if (pureshear_fit(&lin02, &fit02, 0, &set[1], 1, -1, -1) != VX_OK) {
    fprintf(stderr, "fig4: error: linear fit at V~xx = 0.2: %s\n", vx_last_error());
    goto done;
  }

  t = fig_tsv_open(&a, "fig4_fit.tsv",
                   "linear continuum model (sigma~ = mu_s q, r = k1 q) fitted to the V~xx = 0.05 "
                   "ensemble (Q_xx dual and Sigma~_xx, shear and relaxation)");
  if (!t) goto done;
  pureshear_describe(t, "", &p[0]);
  fig_tsv_param(t, "se", "delete-one jackknife over realizations (NaN with fewer than 3); the "
                         "least-squares SE (time-correlated residuals taken as independent) are "
                         "the *_lsq_se rows");
  fig_tsv_param(t, "fit", "V~xx = 0.05: chi2/dof = %.4g (%zu residuals, %zu iterations)",
                fit.reduced_chi2, fit.n_residuals, fit.iterations);
  fig_tsv_columns(t, "parameter", "value", "se", "paper", "paper_se", NULL);
  printf("linear fit at V~xx = 0.05 (SE: jackknife over realizations):\n");
  pureshear_fit_rows(t, &lin, &fit, se_jk, paper, sizeof paper / sizeof paper[0]);
  printf("  chi2/dof = %.3g\n", fit.reduced_chi2);
  {
    double qm, qd, qse, c05, c02, qm05, qd05, qse05;
    if (compare(&set[1], &lin, &qm, &qd, &qse, &c02) != 0 ||
        compare(&set[0], &lin, &qm05, &qd05, &qse05, &c05) != 0) {
      fprintf(stderr, "fig4: error: integrating the fitted model: %s\n", vx_last_error());
      goto done;
    }
    printf("prediction at V~xx = 0.2 with the 0.05 parameters (paper: overestimates Q):\n");
    pureshear_row(t, "Qxx_end_of_shear_v0.2_data", qd, qse, NAN, NULL);
    pureshear_row(t, "Qxx_end_of_shear_v0.2_predicted", qm, NAN, NAN, NULL);
    pureshear_row(t, "Qxx_end_of_shear_v0.2_predicted_over_data", qm / qd, fabs(qm / qd) * qse / fabs(qd),
                NAN, NULL);
    pureshear_row(t, "chi2_per_point_Q_v0.2_prediction", c02, NAN, NAN, NULL);
    pureshear_row(t, "chi2_per_point_Q_v0.05_fit", c05, NAN, NAN, NULL);
    printf("linear fit to V~xx = 0.2 alone, for comparison (least-squares SE):\n");
    pureshear_lsq_rows(t, &lin02, &fit02, "_fit_v0.2_alone");
  }
  ok = pureshear_finish(&a, t, set, &lin, desc, t_start) == 0;
  t = NULL;
done:
  if (t) fig_tsv_close(t);
  pureshear_release(res, 2);
  return fig_finish(&a, ok ? 0 : 1);
}
