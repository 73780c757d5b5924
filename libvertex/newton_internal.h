/* Newton's pieces shared by vx__relax_newton (newton.c) and the
 * protocol's predictor and patch relaxations (solver_patches.c). */
#ifndef VX_NEWTON_INTERNAL_H
#define VX_NEWTON_INTERNAL_H

#include "solver_internal.h"

/* Floor shift sigma_min relative to mean(H_ii): lifts the two translation
 * zero modes without changing converged steps (solver.md). */
#define VX_NEWTON_SIGMA_MIN 1e-10
#define VX_NEWTON_STEP_CAP 0.5 /* max vertex displacement / mean bond length */
/* Local relaxation (local.h): rings of cells around the seeds, iterations */
#define VX_NEWTON_LOCAL_RINGS 1
#define VX_NEWTON_LOCAL_ITER 10

/* Start CHOLMOD (once per solver). */
vx_status vx__newton_start(vx_solver *s);
/* The Hessian pattern and CHOLMOD matrix of the current topology (rebuilt
 * only when it changed). */
vx_status vx__newton_prepare(vx_solver *s, const vx_network *net, vx_relax_stats *st);
/* Factorize H + tau I (analysing the current pattern first if needed): 1
 * positive definite (and the preconditioner's new base), 0 not, -1 error. */
int vx__newton_factor(vx_solver *s, const vx_network *net, double tau, vx_relax_stats *st,
                      vx_status *err);
/* Conjugate gradients on (H + sigma I) x = b preconditioned by the lagged
 * factor, to a relative residual eta in at most maxit iterations: 1
 * converged, 0 not, 2 non-positive curvature, -1 error (*err set). */
int vx__newton_pcg(vx_solver *s, size_t nv, const double *b, double *x, double sigma,
                   double eta, int maxit, vx_relax_stats *st, vx_status *err);
/* mean |H_ii| of the assembled Hessian (1 if 0): the scale of the shifts */
double vx__newton_mean_diag(const vx_solver *s);
/* Mean bond length of the network. */
double vx__mean_bond(const vx_network *net);
/* Largest a <= 1 with every vertex moving at most frac lmean along a p
 * and, when lstop <= 0, no bond shrinking below half its length. */
double vx__step_cap(const vx_network *net, const double *p, double frac, double lmean,
                    double lstop);

#endif
