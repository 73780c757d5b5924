/* Local relaxations of patches of a network by a solver (newton.c,
 * local.h), for the protocol's steps between global force balances
 * (vx_protocol_options::global_interval). Private to the library; no
 * CHOLMOD types, so the protocol needs no solver internals. */
#ifndef VX_SOLVER_PATCHES_H
#define VX_SOLVER_PATCHES_H

#include "network_internal.h"
#include "vertex/solver.h"

/* Relax the patch around each group of seed vertices (group k:
 * seeds[start[k] .. start[k+1]), grown by one ring of cells), one after
 * the other, each to the solver's force tolerance within the patch at
 * fixed other vertices. Stops at the first bond that becomes shorter than
 * the solver's stop_bond_length (*short_bond, else -1; a T1 merges it).
 * Adds the local Newton iterations to *iterations (may be NULL). */
vx_status vx__solver_relax_patches(vx_solver *s, vx_network *net, const int *seeds,
                                   const size_t *start, size_t ngroups, long *short_bond,
                                   long *iterations);

/* One inexact Newton step of the whole network (conjugate gradients on
 * the current Hessian, preconditioned by the lagged factor, factoring it
 * anew when it cannot represent the network), capped and halved until no
 * cell inverts; nothing when lagged factors are off or the Hessian is not
 * positive definite. For the steps between global force balances: the far
 * field follows the tension, box and topology changes. The work (factorizations, analyses, CG iterations,
 * seconds) is added to *stats. */
vx_status vx__solver_predict(vx_solver *s, vx_network *net, vx_relax_stats *stats);

#endif
