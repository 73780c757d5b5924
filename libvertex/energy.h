/* Work function W, its analytic gradient and sparse Hessian, and the
 * virial stress (docs/physics.md sections 2-3). Private to the library. */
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
/* W, and in *positive whether every cell area is positive (one pass for
 * the line searches, which reject steps that invert a cell). */
double vx__energy_checked(const vx_network *net, int *positive);
/* The energy of one cell (area and perimeter terms; its signed area in
 * *area if not NULL) and of one bond (line tension and active stress). */
double vx__cell_energy(const vx_network *net, size_t c, double *area);
double vx__bond_energy(const vx_network *net, size_t b, double pc, double ps);

/* W and its gradient g (2 nv). Returns W. */
double vx__energy_gradient(const vx_network *net, double *g);

/* dW/dR of vertex v alone (bitwise its entries of vx__energy_gradient, at
 * the cost of a scan of the cell edge lists instead of the whole gradient):
 * the forces of a tentative split. */
void vx__vertex_gradient(const vx_network *net, int v, double g[2]);

/* max_m |g_m| over vertices. */
double vx__max_force(size_t nv, const double *g);

void vx__hessian_pattern_free(vx_hessian_pattern *p);
vx_status vx__hessian_pattern_build(const vx_network *net, vx_hessian_pattern *p);

/* Fill values (nnz) with the Hessian (gauss_newton = 0) or its positive
 * semi-definite Gauss-Newton part (gauss_newton = 1), g with the gradient
 * and return W. The pattern must match the network's topology. */
double vx__hessian_assemble(const vx_network *net, vx_hessian_pattern *p, double *values,
                            double *g, int gauss_newton);

/* The terms of one cell (paper Eq. 1, area and perimeter): returns its
 * energy, fills the dense Hessian block blk (N x N row-major, N = 2 n for
 * an n-sided cell, local dof 2k + x/y of its k-th vertex in edge order),
 * the gradient grad (N), and uses dA (2 N scratch). gauss_newton drops the
 * indefinite K (A - A0) d2A part. */
double vx__cell_block(const vx_network *net, size_t c, int gauss_newton, double *blk,
                      double *grad, double *dA);
/* The terms of one bond (paper Eq. 1 line tension, Eq. 7 active stress):
 * returns its energy, f = dW/dl (the force on its end n is -f), Hb the
 * 2 x 2 block d2W/dl2 (row-major). (pc, ps) from vx__active_nematic. */
double vx__bond_block(const vx_network *net, size_t b, double pc, double ps, int gauss_newton,
                      double f[2], double Hb[4]);
void vx__active_nematic(const vx_network *net, double *pc, double *ps);

/* Virial stress (docs/physics.md section 3). */
void vx__stress(const vx_network *net, double s[4]);

#endif
