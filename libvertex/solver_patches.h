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

/* One linear step of the whole network with the solver's lagged factor:
 * R <- R - M^-1 g (M the preconditioner, g the gradient), capped and
 * halved until no cell inverts; nothing when there is no factor. For the
 * steps between global force balances: the far field follows the tension
 * changes to first order. *moved = 1 if the positions changed. */
vx_status vx__solver_predict(vx_solver *s, vx_network *net, int *moved);

#endif
