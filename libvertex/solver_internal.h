/* Private state of vx_solver, shared by solver.c (dispatch), newton.c,
 * fire.c and gslmin.c. */
#ifndef VX_SOLVER_INTERNAL_H
#define VX_SOLVER_INTERNAL_H

#include <suitesparse/cholmod.h>

#include "vertex/solver.h"

#include "energy.h"
#include "precond.h"
#include "local.h"
#include "solver_patches.h"

struct vx_solver {
  vx_solver_options opt;

  /* Newton / CHOLMOD state: one common per solver (not shareable across
   * threads), the pattern of the last topology and its analysis. */
  cholmod_common cm;
  int cm_started;
  vx_hessian_pattern pat;
  unsigned long long pat_hash; /* fingerprint of the topology the pattern is for */
  cholmod_sparse *A;            /* the current Hessian (pattern of pat) */
  cholmod_factor *L;            /* analysis / factor, of the topology L_hash */
  unsigned long long L_hash;
  cholmod_dense *B, *X, *Y, *E; /* cholmod_solve2 workspaces */
  int *perm;                    /* last fill-reducing permutation (reuse_ordering) */
  int factor_ok;                /* L holds a positive definite factor of A as it is now */
  size_t perm_n;
  /* the lagged factor as a preconditioner, kept across topology changes:
   * it owns the matrix L was computed from (for checkpoints) */
  vx_precond pc;
  /* incidence and work space of local relaxations (local.h) */
  vx_local local;

  /* bonds already shorter than stop_bond_length when the relaxation
   * started (they do not stop it; nb flags, valid while short_skip_on) */
  unsigned char *short_skip;
  size_t short_skip_cap;
  int short_skip_on;

  /* work vectors, 2 nv each, grown on demand */
  size_t work_n;
  double *g, *p, *x0, *xbest, *gtmp, *v, *r, *z, *q;
};

/* Grow the work vectors to 2 nv doubles. */
vx_status vx__solver_work(vx_solver *s, size_t nv);

/* Topology fingerprint: endpoints of bonds and the cell edge lists (not
 * the image shifts, which change when vertices are wrapped). */
unsigned long long vx__topology_hash(const vx_network *net);

/* Index of a bond shorter than lmin (-1 if none or lmin <= 0). */
long vx__short_bond(const vx_network *net, double lmin);

/* The early stop of a relaxation: a bond shorter than stop_bond_length
 * that was not already that short when the relaxation started (-1 if
 * none or the stop is off). */
long vx__solver_short_bond(const vx_solver *s, const vx_network *net);

/* Minimum cell area, to reject steps that invert a cell. */
double vx__min_cell_area(const vx_network *net, size_t *which);

/* Remove the mean of a 2 nv vector (the two translation modes). */
void vx__remove_mean(size_t nv, double *x);

/* The methods. Each relaxes net in place and fills stats (iterations,
 * factorizations, analyses, fallbacks, timing); the dispatcher fills the
 * final max force, energy and wall time. max_iter <= 0 means the method's
 * default. */
vx_status vx__relax_newton(vx_solver *s, vx_network *net, vx_relax_stats *st);
vx_status vx__relax_fire(vx_solver *s, vx_network *net, vx_relax_stats *st, int fire2,
                         int max_iter, double ftol);
vx_status vx__relax_gsl(vx_solver *s, vx_network *net, vx_relax_stats *st, int cg);
void vx__newton_free(vx_solver *s);

/* The lagged factor makes a relaxation depend on the solver's history. For
 * bitwise restarts a checkpoint stores the preconditioner (its base matrix,
 * slots and captured rows); importing it refactors exactly that matrix and
 * replays the captures. */
vx_status vx__solver_state_print(FILE *f, const vx_solver *s);
vx_status vx__solver_state_import(vx_solver *s, const vx_network *net, const vx__pc_saved *sv);
/* Checkpoint formats 1-2: the matrix of a factor of the network's own pattern. */
vx_status vx__solver_factor_values_import(vx_solver *s, const vx_network *net, size_t nnz,
                                          const double *values, double tau);

#endif
