/* steady.h: run a prepared protocol at a constant shear rate until the
 * mean elongation Q plateaus, then average over a window (shared by fig5
 * and the fig7/fig9 realization, active.c). Part of the examples'
 * support library (examples/support/meson.build), like figcommon.
 *
 * Plateau test (docs/figures.md, "Steady states"): Q is sampled every
 * `sample_dt` tau from the shear onset t = 0 (dual triangulation, the
 * paper's Q). At every sample time t >= window, the samples in
 * (t - window, t] are cut into STEADY_BLOCKS equal blocks; the least-squares
 * slope b of the block means against the block centre times gives the drift
 * b * window of each component Q_xx, Q_xy over the window. The plateau is
 * reached at the first t at which |drift| <= tol for both components (a
 * drift that small is within the tolerance whether it is transient or
 * noise). If that does not happen by t_max, the run is flagged
 * (reached = 0) and averaged from t_max on anyway. After the plateau time
 * t_p the run continues for `t_avg` tau; the steady state is the mean over
 * the samples in (t_p, t_p + t_avg], its standard error from STEADY_BATCHES
 * batch means (an underestimate when a batch is shorter than the
 * correlation time of Q, ~1/k1).
 *
 * A run whose protocol fails (vx_protocol_step returns an error even after
 * sub-stepping, e.g. a cell that self-intersects) is not an error of the
 * sweep: it is recorded with SS_FAILED = 1 and NAN values (steady_failed),
 * so one bad realization neither stops the sweep nor is silently replaced;
 * the programs report how many failed and leave them out of the fits.
 */
#ifndef STEADY_H
#define STEADY_H

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figcommon.h"

#define STEADY_BLOCKS 8
#define STEADY_BATCHES 5
#define STEADY_PI 3.14159265358979323846

typedef struct {
  double sample_dt; /* spacing of the samples [tau] */
  double window;    /* plateau-test window [tau] (>= 2 STEADY_BLOCKS samples) */
  double tol;       /* drift tolerance over the window [1] */
  double t_max;     /* end of the plateau search [tau after the onset] */
  double t_avg;     /* averaging window after the plateau [tau] */
  int n_series;     /* bins of the stored Q(t) series over [0, t_max + t_avg] */
  double ckpt_every; /* mid-shear checkpoint every this many tau (0: none) */
} steady_options;

/* Result fields of steady_measure, followed by 2 n_series values: the bin
 * means of Q_xx (n_series values), then of Q_xy (NAN for bins after the
 * end of the run). Q is the dual triangulation's, Q_sub the subcellular's;
 * norms and angles are those of the time-averaged tensors. */
enum {
  SS_T_PLATEAU = 0, /* t_p [tau after onset] */
  SS_REACHED,       /* 1 if the plateau test passed before t_max */
  SS_DRIFT_XX,      /* drift of Q_xx over the window ending at t_p */
  SS_DRIFT_XY,
  SS_QXX, SS_QXX_SE, SS_QXY, SS_QXY_SE,
  SS_QNORM, SS_QNORM_SE, SS_QPHI, SS_QPHI_SE, /* |Q|, angle of Q [rad] in (-pi/2, pi/2] */
  SS_QSUB_XX, SS_QSUB_XY,
  SS_SXX, SS_SXX_SE, SS_SXY, SS_SXY_SE, SS_SNORM, SS_SNORM_SE, /* Sigma~ [K A0] */
  SS_RATE_MEASURED, /* imposed rate from the box: gamma/(2 t) simple, rho/t pure shear */
  SS_T1_RATE,       /* full T1s per cell per tau over the averaging window */
  SS_FAILED,        /* 1 if the protocol failed (step not converged even with sub-steps);
                       then every other field is NAN but SS_T_PLATEAU = the time it failed
                       after the onset (negative: minus the time in the preparation) */
  SS_NFIELD
};

int steady_result_size(const steady_options *o);

/* Wrap an angle difference of nematics into (-pi/2, pi/2]. */
double steady_wrap(double d);

/* Write "\t" and v as %.8g (%.3g when `se`), or "\tNA" when v is not
 * finite (a failed run, no fit, no stable model state): data rows hold
 * finite numbers only; gnuplot skips NA (`set datafile missing "NA"`). */
void steady_put(FILE *f, double v, int se);

/* Resume a task from its checkpoint `ckpt` (may be NULL or absent):
 * returns steady_checkpoint_state() of the loaded protocol (1 prepared,
 * 2 mid-shear) with *pr, *net set, or 0 with both NULL when there is
 * nothing usable (an unreadable or inconsistent checkpoint is noted on
 * stderr and ignored; `who` names the run). */
int steady_resume(const char *ckpt, const char *who, double t_prepare, double dt,
                  const steady_options *so, vx_protocol **pr, vx_network **net);

/* Run the fixed-box preparation of `pr` up to t_prepare in chunks of
 * 1 tau (progress to `task` out of t_total), then save the prepared state
 * to the task's checkpoint. Returns 0 when prepared, 1 when the protocol
 * failed (recorded with steady_failed in task->result, note on stderr). */
int steady_prepare(vx_protocol *pr, fig_task *task, const char *who,
                   double t_prepare, double dt, double t_total,
                   const steady_options *so);

/* Shear the prepared protocol `pr` (network `net`) at `rate` in `mode`
 * from now on, until the plateau and t_avg after it, and write
 * steady_result_size(o) values to `out`. `ckpt` (may be NULL) is the
 * task's checkpoint path: mid-shear checkpoints go there, and a protocol
 * loaded from a mid-shear checkpoint resumes from its samples. `task` gets progress as
 * t_before + (time since onset) of `t_total`. Returns 0 (also for a
 * failed protocol step: then steady_failed, with a note on stderr), or 1
 * with a message on stderr for other errors (`who` names the run). */
int steady_measure(vx_protocol *pr, vx_network *net, vx_box_mode mode, double rate,
                   const steady_options *o, fig_task *task, const char *ckpt,
                   double t_before, double t_total, const char *who, double *out);

/* Mark `out` (n values) as a failed run at time t. */
void steady_failed(double *out, int n, double t);

/* A fresh run on net (the caller's hexagons): a protocol with time step
 * dt, tension noise delta_lambda and the task's seed in a fixed box
 * (*pr, which borrows net), prepared with steady_prepare. Returns 0 when
 * ready to measure, 1 when the preparation failed and the failure is
 * recorded in the task's result (a result, not an error), -1 on an error
 * (message printed, naming who). */
int steady_start(vx_protocol **pr, vx_network *net, fig_task *task, const char *who, double dt,
                 double delta_lambda, double t_prepare, double total, const steady_options *o);

/* The stored Q(t) bins of one run (row: the steady_measure result): one
 * line "PREFIX\tt\tQxx\tQxy\tt_plateau" per bin with data, t the bin's
 * centre, then an empty line. */
void steady_put_series(FILE *f, const char *prefix, const double *row, const steady_options *o);

#endif
