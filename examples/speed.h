/* speed.h: what the parts of the speed program share (speed.c: helpers,
 * main and the summary; speed_relax.c: part 1, force balance;
 * speed_protocol.c: part 2, the whole protocol; speed_scaling.c: parts 3
 * and 4, scaling and optional features). See speed.c for what it measures. */
#ifndef SPEED_H
#define SPEED_H

#include "bench.h"
#include "figcommon.h"

#define NMETH 5
extern const vx_method speed_methods[NMETH];
#define NTOL 5
extern const double speed_tols[NTOL];

/* --in FILE: the start network of parts 1, 3 and 4 (NULL: hexagons). */
extern const char *speed_in;

/* The start network: speed_in, or nx x ny hexagons. */
vx_status speed_start(vx_network **net, int nx, int ny);
/* Print "speed: error: WHAT: vx_last_error()" to stderr; returns -1. */
int speed_fail(const char *what);
/* The start network with i.i.d. tensions N(0.12, noise^2) (NULL on failure). */
vx_network *speed_noisy(int nx, int ny, double noise, unsigned long long seed);
/* Max vertex distance between two networks of the same topology after
 * removing the mean translation (minimum image of each difference). */
double speed_distance(const vx_network *a, const vx_network *b);
/* A protocol (options o) on an NxN network in the stationary state of the
 * tension noise (speed.c); *net is the network it borrows. */
vx_protocol *speed_stationary(int n, unsigned long seed, const vx_protocol_options *o,
                              vx_network **net);

/* ---- 1. force balance (speed_relax.c) ---- */

typedef struct {
  int sizes[3], nsizes;
  unsigned tol_mask_large; /* tolerances run at the largest size (bit k: speed_tols[k]) */
  int gsl_cap_large;       /* iteration cap of BFGS/CG at the largest size (0: none) */
  int repeat;              /* runs per measurement on sizes <= 30 (the minimum is kept) */
  int fire_cap_disordered; /* iteration cap of FIRE/FIRE2 on the disordered start at the
                              largest size (0: none); a capped run gives a lower bound */
} relax_scale;

/* The two starts of part 1. */
typedef enum { START_HEXAGONS = 0, START_DISORDERED = 1 } start_kind;

/* Per size: time[method][tol] (NAN when not run), converged flag. */
typedef struct {
  double time[NMETH][NTOL], cpu[NMETH][NTOL];
  int ok[NMETH][NTOL];
} relax_result;

int speed_run_relax(const fig_args *a, const relax_scale *rs, relax_result *res, start_kind sk);

/* ---- 2. whole protocol (speed_protocol.c) ---- */

typedef struct {
  int nx, ny;
  double prepare, shear, rate, sample;
} proto_scale;

typedef struct {
  const char *label;
  vx_dynamics dyn;
  double dt, tol, friction, h_over_xi;
} variant;

typedef struct {
  double best_newton, best_od; /* cheapest wall time reaching rel. error 1e-3 in Q_xx */
  double od_best_err, od_best_err_time;
  double best_newton_cpu, best_od_cpu, od_best_err_cpu; /* the same in CPU time */
  double el_newton_cpu, el_od_cpu; /* cheapest CPU time with the elastic-part error <= 1e-3 */
} proto_result;

int speed_run_protocol(const fig_args *a, const proto_scale *ps, const variant *vars, int nv,
                       proto_result *pr);

/* ---- 3. scaling and 4. features (speed_scaling.c) ---- */

typedef struct {
  int sizes[8], nsizes, warm, meas;
} scaling_scale;

int speed_run_scaling(const fig_args *a, const scaling_scale *sc, double *exponent);
int speed_run_features(const fig_args *a, int n, int warm, int meas);

#endif
