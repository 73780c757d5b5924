/* pureshear.h: the pure-shear realization shared by fig3, fig4 and fig6
 * (paper Sec. III, Figs. 3, 4, 6; App. A (i)).
 *
 * One realization: an nx x ny network of regular hexagons (nx cells per
 * row along x, ny rows along y; the paper's 10x40 is nx = 10, ny = 40:
 * 400 cells, 800 vertices, 1200 bonds, a box about 3.5 times taller than
 * wide) is prepared for `prepare` tau in a fixed box at
 * DeltaLambda/Lambda0 = `noise`; then two triangulation analysers (dual
 * and subcellular) are attached, the box is sheared at V~xx = `rate` for
 * `shear_time` tau and held fixed for `relax_time` tau more. Every
 * `sample_dt` tau (and at the shear onset t = 0) the cumulative shear
 * decomposition of both analysers, the mean elongation Q of both, the
 * shear stress Sigma~ and the cumulative T1 count are recorded. Times in
 * the output are measured from the shear onset.
 *
 * Seeds: realization i of a sweep gets task seed S = seed + i from the
 * ensemble runner; its protocol generator is seeded with
 * S + 1000003 * round(1e4 * rate), so the ensembles at different rates are
 * independent (they would otherwise share their prepared states and, until
 * the first differing topology change, their tension noise).
 *
 * Resuming: the prepared state is saved to the task's checkpoint file
 * (vx_protocol_save); a task that finds it skips the preparation. The
 * analysers exist only after the preparation, so nothing else needs saving.
 */
#ifndef PURESHEAR_H
#define PURESHEAR_H

#include "figcommon.h"

/** Parameters of one pure-shear sweep (all of them enter the sweep tag). */
typedef struct {
  int nx, ny;          /**< cells per row, rows (ny even) */
  double noise;        /**< DeltaLambda / Lambda0 (paper: 0.5) */
  double dt;           /**< time step [tau] (paper Table I: 0.01) */
  double prepare;      /**< fixed-box preparation [tau] (paper: 50) */
  double shear_time;   /**< duration of the pure shear [tau] (paper: 6) */
  double relax_time;   /**< fixed-box relaxation after the shear [tau] */
  double rate;         /**< V~xx during the shear [1/tau] */
  double sample_dt;    /**< spacing of the recorded time grid [tau] */
} pureshear_params;

/** Fields recorded per sample, in this order. For each triangulation
 *  (dual first, then subcellular) 16 values: the cumulative total,
 *  elongation (DQ/Dt), T1, correlation, extrusion, division and closure
 *  residual terms, then the mean elongation Q, each as (xx, xy). */
enum {
  PS_T = 0,            /**< time since the shear onset [tau] */
  PS_DUAL = 1,         /**< first of the 16 dual-triangulation fields */
  PS_SUB = 17,         /**< first of the 16 subcellular fields */
  PS_STRESS_XX = 33,   /**< shear stress Sigma~_xx [K A0] */
  PS_STRESS_XY = 34,   /**< shear stress Sigma~_xy [K A0] */
  PS_T1_COUNT = 35,    /**< cumulative full T1 transitions since the onset */
  PS_NFIELD = 36
};

/** Offsets inside a triangulation's 16 fields (add to PS_DUAL or PS_SUB). */
enum {
  PS_TOTAL = 0, PS_ELONG = 2, PS_T1 = 4, PS_CORR = 6, PS_EXTR = 8, PS_DIV = 10,
  PS_RESID = 12, PS_Q = 14 /* +0 xx, +1 xy */
};

/** Parameters of a scale: 10x40 / 50 tau preparation at paper scale,
 *  smaller and shorter at quick and smoke scale (documented in
 *  docs/figures.md and written to every TSV header), at `rate`. */
void pureshear_defaults(pureshear_params *p, fig_scale scale, double rate);

/** Number of samples of the time grid (t = 0, sample_dt, ...). */
int pureshear_samples(const pureshear_params *p);

/** Result-vector length of one realization: samples * PS_NFIELD. */
int pureshear_result_size(const pureshear_params *p);

/** The sweep tag: "pureshear-SCALE-nNXxNY-nzNOISE-dtDT-pPREP-sSHEAR-rRELAX-
 *  gSAMPLE-vRATE" (file-name safe). Returns 0, or -1 if it does not fit. */
int pureshear_tag(const pureshear_params *p, fig_scale scale, char *buf, size_t size);

/** Run (or read back) the sweep of `n` realizations; `results` receives
 *  n * pureshear_result_size() doubles. Returns 0 on success. */
int pureshear_run(const fig_args *a, const pureshear_params *p, int n, double *results);

/** Write the parameters as `# key: value` lines of a TSV header. */
void pureshear_describe(fig_tsv *t, const char *prefix, const pureshear_params *p);

/** Ensemble mean and standard error of field `f` at sample `k` over `n`
 *  realizations of `results` (layout as pureshear_run). */
void pureshear_mean_se(const pureshear_params *p, const double *results, int n, int k, int f,
                       double *mean, double *se);


/* ------------------------------------------------- continuum fits --- */

/** One pure-shear sweep with its results, as data of a continuum fit.
 *  The last three fields choose a variant of the fit (pureshear_fit); all
 *  zero, as pureshear_run_rates() sets them, is the default fit. */
typedef struct {
  const pureshear_params *p;
  const double *results;  /**< n * pureshear_result_size(p) */
  int n;                  /**< realizations */
  int unit_weights;       /**< 1: unit weights instead of the ensemble SE */
  int q_only;             /**< 1: fit Q_xx alone (no stress, so mu_s is not fitted) */
  double t_end;           /**< > 0: fit only the samples at t <= t_end [tau] */
} pureshear_set;

/** Run (or load) the sweeps at rates[0..n_rates-1] with the defaults of
 *  the scale: fills p[g], allocates res[g] (free() them; NULL-initialise
 *  the array) and sets set[g]. Returns 0, or 1 with a message on stderr. */
int pureshear_run_rates(const fig_args *a, const double *rates, int n_rates,
                        pureshear_params *p, double **res, pureshear_set *set);

/** Free res[0..n_rates-1] of pureshear_run_rates. */
void pureshear_release(double **res, int n_rates);

/** The field of Q that is fitted: the dual triangulation's mean
 *  elongation (the paper's Q, the TissueMiner convention). */
#define PS_FIT_Q (PS_DUAL + PS_Q)

/** Fit `model` (in: start, out: fit) to the ensemble means of Q_xx and
 *  Sigma~_xx of the sets (samples after t = 0; t = 0 gives q0), weighted
 *  by their standard errors over realizations (unit weights with fewer
 *  than 3 realizations, whose SE estimate is too unreliable to weight by:
 *  with 2 its relative error is ~70%), or the variant the sets' fields
 *  unit_weights, q_only and t_end choose. Realization `skip` of set `skip_set` is left out
 *  of the means (-1: none; the weights always use every realization).
 *  `free` = OR of VX_PARAM_BIT (0: the library's default set). Returns
 *  the vx_status of vx_continuum_fit_series (VX_ERR_NOMEM on allocation
 *  failure). */
vx_status pureshear_fit(vx_continuum_model *model, vx_continuum_fit_result *fit,
                        unsigned long free, const pureshear_set *sets, int n_sets, int skip_set,
                        int skip);

/** Delete-one jackknife standard errors of the fitted parameters over
 *  realizations (stratified by set: SE^2 = sum_sets (n-1)/n sum_i
 *  (theta_i - mean)^2), each refit started from `best`. Writes NAN when a
 *  set has fewer than 3 realizations or a refit fails (then returns -1). */
int pureshear_jackknife(const vx_continuum_model *best, const vx_continuum_fit_result *fit,
                        unsigned long free, const pureshear_set *sets, int n_sets,
                        double se[VX_FIT_MAX_PARAMS]);

/** The end of fig4 and fig6: close the fit TSV `t` (NULL: nothing to
 *  close), write NAME_v0.05.tsv and NAME_v0.2.tsv (the two ensembles of
 *  set[0..1] with `model`, described by desc[0], desc[1]), print the run
 *  time since t_start and draw NAME.png. Returns 0, or -1 (message
 *  printed). */
int pureshear_finish(const fig_args *a, fig_tsv *t, const pureshear_set *set,
                     const vx_continuum_model *model, const char *const desc[2], double t_start);

/** Write OUT/FILE: the data (mean, SE of Q_xx dual, Sigma~_xx, T + D dual)
 *  next to `model` integrated over the same protocol: q_xx, mu_s q_xx and
 *  the cumulative rearrangement shear int r dt = V~ - (q - q0). */
int pureshear_write_model(const fig_args *a, const char *file, const char *description,
                          const pureshear_set *set, const vx_continuum_model *model);

/** Model q_xx at the samples of `set` (pureshear_samples values), from
 *  q0 = the ensemble mean of Q at t = 0. */
vx_status pureshear_model_q(const pureshear_set *set, const vx_continuum_model *model,
                            double *q_xx);

/** Field of a vx_continuum_model by parameter (mu_s, k1, k3 only). */
double pureshear_param_value(const vx_continuum_model *m, vx_continuum_param prm);

/** A row of a fit-style TSV (fig_fit_row: parameter, value, se, paper,
 *  paper_se) preceded by `# NAME: NOTE` (note may be NULL); a non-finite
 *  value is written as a `#` line instead, so data rows are always finite. */
void pureshear_row(fig_tsv *t, const char *name, double value, double se, double paper,
                   const char *note);

/** The start of fig4 and fig6: the ensembles at rates[0], rates[1]
 *  (pureshear_run_rates) and, on the root, the line that says what was
 *  run (simulation time since t_start). Returns 1 on the root (fit and
 *  write), 0 on the other ranks (nothing left to do), -1 on error. */
int pureshear_start(const fig_args *a, const double rates[2], pureshear_params p[2],
                    double *res[2], pureshear_set set[2], double t_start);

/** A paper value of a fitted parameter (pureshear_fit_rows). */
typedef struct {
  vx_continuum_param param;
  double value;
} pureshear_paper;

/** The fitted parameters of `fit` (values from `model`) as rows NAME with
 *  the jackknife SE se[j] and the paper value of paper[0..n_paper-1]
 *  (NAN where it has none), each followed by NAME_lsq_se, the
 *  least-squares SE. */
void pureshear_fit_rows(fig_tsv *t, const vx_continuum_model *model,
                        const vx_continuum_fit_result *fit, const double *se,
                        const pureshear_paper *paper, size_t n_paper);

/** The fitted parameters of `fit` (values from `model`) as rows
 *  NAME_SUFFIX with their least-squares SE. */
void pureshear_lsq_rows(fig_tsv *t, const vx_continuum_model *model,
                        const vx_continuum_fit_result *fit, const char *suffix);

#endif
