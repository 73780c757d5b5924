/* active.h: the active-stress realization shared by fig7 and fig9 (paper
 * Sec. IV C-D, Figs. 7 and 9, Table III, App. A (iii), App. D).
 *
 * One realization (polarity angle psi, pure-shear rate v0): an nx x ny
 * network of regular hexagons with active stress Sigma_a = 0.04 at angle
 * psi (vx_mechanics.Sigma_a, .psi) is prepared for `prepare` tau in a
 * fixed box at DeltaLambda/Lambda0 = 0.5, then sheared at V~xx = v0 (v0 =
 * 0: the box stays fixed, which gives |Q0^ss|) until Q plateaus and
 * averaged for t_avg tau (steady.h). The task result is the steady.h
 * field vector.
 *
 * Tasks: point pt = (psi index) * n_rate + (rate index), realization r:
 * task index pt * R + r, seed (args.seed + index). fig7 and fig9 run the
 * same sweep (same tag), so whichever runs second reads the results back.
 * The prepared state is the task's checkpoint (skipped on resume), and
 * during the shear steady.h writes mid-shear checkpoints there.
 */
#ifndef ACTIVE_H
#define ACTIVE_H

#include "figcommon.h"
#include "steady.h"

#define ACTIVE_MAX_PSI 24
#define ACTIVE_MAX_RATE 8

typedef struct {
  int nx, ny;           /* cells per row, rows (ny even) */
  double sigma_a;       /* active stress magnitude [K A0] (Table I: 0.04) */
  double noise;         /* DeltaLambda/Lambda0 (0.5) */
  double dt;            /* time step [tau] */
  double prepare;       /* fixed-box preparation with active stress [tau] (paper 50) */
  int n_psi, n_rate;
  double psi[ACTIVE_MAX_PSI];   /* polarity angles [rad], in [0, pi) */
  double rate[ACTIVE_MAX_RATE]; /* V~xx [1/tau], ascending, rate[0] = 0 */
  int R;                /* realizations per point */
  steady_options so;
} active_params;

/** Scale defaults (documented in the TSV headers and docs/figures.md). */
void active_defaults(active_params *p, fig_scale scale, int realizations);

/** Run (or read back) the sweep: results = n_psi * n_rate * R *
 *  steady_result_size(&p->so) doubles. Returns 0 on success. */
int active_run(const fig_args *a, const active_params *p, double *results);

/** The sweep of the program's scale: *p from active_defaults(), and its
 *  results (active_run()) in a new array the caller frees; NULL on failure
 *  (message printed). */
double *active_sweep(const fig_args *a, active_params *p);

/** Ensemble mean and SE of steady.h field f at point (ip, ir): SE over
 *  realizations, or with R = 1 the run's batch SE field fse (-1: NAN). */
void active_point(const active_params *p, const double *results, int ip, int ir, int f, int fse,
                  double *mean, double *se);

/** Phi^ss - psi of point (ip, ir), wrapped into (-pi/2, pi/2], with SE. */
void active_dphi(const active_params *p, const double *results, int ip, int ir, double *mean,
                 double *se);

/** Write the parameters as `# key: value` header lines. */
void active_describe(fig_tsv *t, const active_params *p);

/** fig_tsv_open of OUT/FILE (description: its header) followed by
 *  active_describe; NULL (with a message) when it cannot be opened. */
fig_tsv *active_tsv_open(const fig_args *a, const active_params *p, const char *file,
                         const char *description);

/** The header line `reduced_chi2` of a fit result (NULL: no fit). */
void active_chi2_param(fig_tsv *t, const vx_continuum_fit_result *fit);

/** Fit the reduced model (beta1..4, lambda0) to |Q^ss| and Phi^ss - psi of
 *  every point (vx_continuum_fit_reduced). Uncertainties: one pooled value
 *  per quantity (RMS of the point SEs), SEs then scaled by
 *  max(1, sqrt(reduced chi2)). Best of two starts (Table III, and one built
 *  from the data). Returns VX_OK or the fit's error (message on stderr). */
vx_status active_fit_reduced(const active_params *p, const double *results,
                             vx_continuum_reduced *out, vx_continuum_fit_result *fit,
                             double se[5]);

#endif
