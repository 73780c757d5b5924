/* Work function W, its analytic gradient and sparse Hessian, and the
 * virial stress (physics.md sections 2-3). Private to the library. */
#ifndef VX_ENERGY_H
#define VX_ENERGY_H

#include "network_internal.h"

/* Upper-triangular CSC sparsity pattern of the Hessian for one topology,
 * with the map from every (cell, local i, local j) and (bond, local i,
 * local j) contribution to its slot in the value array. */
typedef struct vx_hessian_pattern {
  unsigned long topology_version;
  const vx_network *owner; /* for staleness checks only; never dereferenced */
  size_t ndof, nnz, nv, nc, nb;
  int *colptr;  /* ndof + 1 */
  int *rowind;  /* nnz */
  size_t *cell_slot_start; /* nc + 1: offsets into cell_slot */
  int *cell_slot;          /* per cell (2n)^2 slots, row-major local, -1 = lower */
  int *bond_slot;          /* per bond 16 slots (dofs m.x, m.y, n.x, n.y) */
  int *diag_slot;          /* ndof: slot of each diagonal entry */
  size_t max_sides;
  double *scratch;         /* dense block workspace for the largest cell */
} vx_hessian_pattern;

/* W (paper Eqs. 1 and 7). */
double vx__energy(const vx_network *net);

/* W and its gradient g (2 nv). Returns W. */
double vx__energy_gradient(const vx_network *net, double *g);

/* max_m |g_m| over vertices. */
double vx__max_force(size_t nv, const double *g);

void vx__hessian_pattern_free(vx_hessian_pattern *p);
vx_status vx__hessian_pattern_build(const vx_network *net, vx_hessian_pattern *p);

/* Fill values (nnz) with the Hessian (gauss_newton = 0) or its positive
 * semi-definite Gauss-Newton part (gauss_newton = 1), g with the gradient
 * and return W. The pattern must match the network's topology. */
double vx__hessian_assemble(const vx_network *net, vx_hessian_pattern *p, double *values,
                            double *g, int gauss_newton);

/* Virial stress (physics.md section 3). */
void vx__stress(const vx_network *net, double s[4]);

#endif
