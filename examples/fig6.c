/* fig6: paper Fig. 6, the nonlinear continuum model fitted to both
 * pure-shear rates at once.
 *
 * Runs (or reads back: the sweep tags are those of fig3 and fig4) the
 * pure-shear ensembles at V~xx = 0.05 and 0.2 (pureshear.h) and fits the
 * nonlinear model sigma~ = mu_s q, r = (k1 + 2 k3 |q|^2) q (App. D form,
 * docs/continuum.md; mu_s, k1, k3 free, one set for both rates) to the
 * ensemble means of Q_xx (dual) and Sigma~_xx of both runs, weighted by
 * their standard errors. Standard errors: stratified delete-one jackknife
 * over realizations (least-squares errors printed too). Paper: k1 = 0.32,
 * k3 = 4.72, mu_s = 0.47 (the paper does not state the convention of its
 * fitted k3; in the main text's Eq. 8 form it would be twice ours).
 * The linear model fitted to both rates is given for comparison.
 *
 * Writes fig6_fit.tsv, fig6_v0.05.tsv, fig6_v0.2.tsv; draws fig6.png.
 *
 * Usage: fig6 [--scale smoke|quick|paper] [common options] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "figcommon.h"
#include "pureshear.h"

/* The paper does not say how its fit was made (which observables, times
 * and weights). How far the nonlinear parameters move under other
 * reasonable choices, each refitted from `best` with its own jackknife
 * SE: rows NAME_VARIANT of the fit table. */
static void fit_variants(fig_tsv *t, const vx_continuum_model *best, const pureshear_set *set)
{
  static const struct {
    const char *name, *what;
    int unit_weights, q_only;
    double t_end;
  } var[] = {
    {"unit_weights", "unit weights instead of the ensemble SE", 1, 0, 0.0},
    {"shear_only", "only the samples of the shear phase (t <= shear_time)", 0, 0, -1.0},
    {"q_only", "Q_xx alone (no stress; mu_s not fitted)", 0, 1, 0.0},
  };
  size_t v, j;
  int g;
  printf("the nonlinear fit under other choices (SE: jackknife):\n");
  for (v = 0; v < sizeof var / sizeof var[0]; v++) {
    pureshear_set vs[2];
    vx_continuum_model m = *best;
    vx_continuum_fit_result f;
    double se[VX_FIT_MAX_PARAMS];
    char name[64];
    for (g = 0; g < 2; g++) {
      vs[g] = set[g];
      vs[g].unit_weights = var[v].unit_weights;
      vs[g].q_only = var[v].q_only;
      /* t_end < 0: the end of the shear phase of the run */
      vs[g].t_end = var[v].t_end < 0 ? set[g].p->shear_time : var[v].t_end;
    }
    if (pureshear_fit(&m, &f, 0, vs, 2, -1, -1) != VX_OK) {
      fprintf(stderr, "fig6: note: the fit variant %s failed: %s\n", var[v].name, vx_last_error());
      continue;
    }
    pureshear_jackknife(&m, &f, 0, vs, 2, se);
    for (j = 0; j < f.n_params; j++) {
      vx_continuum_param prm = f.param[j];
      snprintf(name, sizeof name, "%s_%s", vx_continuum_param_name(prm), var[v].name);
      pureshear_row(t, name, pureshear_param_value(&m, prm), se[j], NAN, var[v].what);
    }
    snprintf(name, sizeof name, "chi2_dof_%s", var[v].name);
    pureshear_row(t, name, f.reduced_chi2, NAN, NAN, NULL);
  }
}

/* What NAME_v0.05.tsv and NAME_v0.2.tsv hold (pureshear_finish). */
static const char *const desc[2] = {
    "V~xx = 0.05 ensemble and the nonlinear model fitted to both rates",
    "V~xx = 0.2 ensemble and the nonlinear model fitted to both rates"};

int main(int argc, char **argv)
{
  fig_args a;
  const int nreal[3] = {2, 12, 100};
  const double rates[2] = {0.05, 0.2};
  static const pureshear_paper paper[] = {
      {VX_PARAM_MU_S, 0.47}, {VX_PARAM_K1, 0.32}, {VX_PARAM_K3, 4.72}};
  pureshear_params p[2];
  pureshear_set set[2];
  double *res[2] = {NULL, NULL}, t_start, se_jk[VX_FIT_MAX_PARAMS];
  vx_continuum_model nl, lin;
  vx_continuum_fit_result fit, fitl;
  int rc, g, ok = 0;
  fig_tsv *t = NULL;

  rc = fig_parse(&a, argc, argv, "fig6",
                 "paper Fig. 6: nonlinear continuum model, one fit to V~xx = 0.05 and 0.2", nreal,
                 NULL, 0);
  if (rc != 0) return fig_finish(&a, rc > 0 ? 0 : 1);
  t_start = fig_now();
  if ((rc = pureshear_start(&a, rates, p, res, set, t_start)) <= 0) {
    ok = rc == 0;
    goto done;
  }

  vx_continuum_model_init(&nl, VX_MODEL_NONLINEAR); /* start: the paper's values */
  if (pureshear_fit(&nl, &fit, 0, set, 2, -1, -1) != VX_OK) {
    fprintf(stderr, "fig6: error: nonlinear fit: %s\n", vx_last_error());
    goto done;
  }
  pureshear_jackknife(&nl, &fit, 0, set, 2, se_jk);
  vx_continuum_model_init(&lin, VX_MODEL_LINEAR);
  if (pureshear_fit(&lin, &fitl, 0, set, 2, -1, -1) != VX_OK) {
    fprintf(stderr, "fig6: error: linear fit to both rates: %s\n", vx_last_error());
    goto done;
  }

  t = fig_tsv_open(&a, "fig6_fit.tsv",
                   "nonlinear continuum model (sigma~ = mu_s q, r = (k1 + 2 k3 |q|^2) q) fitted "
                   "to the V~xx = 0.05 and 0.2 ensembles at once (Q_xx dual and Sigma~_xx)");
  if (!t) goto done;
  for (g = 0; g < 2; g++) pureshear_describe(t, g == 0 ? "0.05 run: " : "0.2 run: ", &p[g]);
  fig_tsv_param(t, "se", "stratified delete-one jackknife over realizations (NaN with fewer "
                         "than 3); *_lsq_se rows: least-squares SE");
  fig_tsv_param(t, "k3", "App. D convention of libvertex; the paper does not state the "
                         "convention of its 4.72 (main-text Eq. 8 form: 2 x ours)");
  fig_tsv_param(t, "fit", "nonlinear chi2/dof = %.4g (%zu residuals); linear on both rates "
                          "chi2/dof = %.4g",
                fit.reduced_chi2, fit.n_residuals, fitl.reduced_chi2);
  fig_tsv_columns(t, "parameter", "value", "se", "paper", "paper_se", NULL);
  printf("nonlinear fit to V~xx = 0.05 and 0.2 (SE: jackknife over realizations):\n");
  pureshear_fit_rows(t, &nl, &fit, se_jk, paper, sizeof paper / sizeof paper[0]);
  pureshear_row(t, "chi2_dof_nonlinear", fit.reduced_chi2, NAN, NAN, NULL);
  printf("linear model fitted to both rates, for comparison (least-squares SE):\n");
  pureshear_lsq_rows(t, &lin, &fitl, "_linear_both_rates");
  pureshear_row(t, "chi2_dof_linear_both_rates", fitl.reduced_chi2, NAN, NAN, NULL);
  fit_variants(t, &nl, set);
  ok = pureshear_finish(&a, t, set, &nl, desc, t_start) == 0;
  t = NULL;
done:
  if (t) fig_tsv_close(t);
  pureshear_release(res, 2);
  return fig_finish(&a, ok ? 0 : 1);
}
