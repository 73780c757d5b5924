/* The geometry of the network record (docs/physics.md sections 1-2): cell
 * area and perimeter, bond length, and the scans over them (short bonds,
 * the smallest cell). One formula for each, used by the energy, the
 * invariant check, the accessors, the topology thresholds and the
 * guards of the dynamics, so that the area the energy sees is the area
 * the extrusion threshold and the inversion tests see, to the last bit.
 * Private; network level (below the energy, the topology and the
 * solvers). The per-cell and per-edge walks are inline: they are the
 * inner loops of the energy and its derivatives. */
#ifndef VX_GEOMETRY_H
#define VX_GEOMETRY_H

#include <math.h>

#include "network_internal.h"

/* Length |l| of bond b, l = R_n - R_m + h k (docs/physics.md section 1). */
static inline double vx__bond_length(const vx_network *net, size_t b)
{
  double l[2];
  vx__bond_vector(net, (int)b, l);
  return sqrt(l[0] * l[0] + l[1] * l[1]);
}

/* Signed area A (shoelace, CCW positive) and perimeter L of cell c
 * (docs/physics.md section 2; the A and L of paper Eq. 1), from its edge
 * vectors relative to its first vertex: no scratch polygon, and no
 * cancellation for a small cell far from the origin. */
static inline void vx__cell_area_perimeter(const vx_network *net, size_t c, double *A, double *L)
{
  size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s, k;
  double rx = 0, ry = 0, a = 0, p = 0, l[2];
  for (k = 0; k < n; k++) {
    vx__edge_vector(net, net->cell_edge[s + k], l);
    a += rx * l[1] - l[0] * ry; /* r_k x r_k+1 with r_k+1 = r_k + l */
    p += sqrt(l[0] * l[0] + l[1] * l[1]);
    rx += l[0];
    ry += l[1];
  }
  *A = 0.5 * a;
  *L = p;
}

/* The area alone: the same sum as vx__cell_area_perimeter, so bitwise the
 * same A. */
static inline double vx__cell_area(const vx_network *net, size_t c)
{
  size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s, k;
  double rx = 0, ry = 0, a = 0, l[2];
  for (k = 0; k < n; k++) {
    vx__edge_vector(net, net->cell_edge[s + k], l);
    a += rx * l[1] - l[0] * ry;
    rx += l[0];
    ry += l[1];
  }
  return 0.5 * a;
}

/* The smallest cell area (NaN if any area is NaN) and, if which is not
 * NULL, its cell; +inf for a network without cells (which untouched). */
double vx__min_area(const vx_network *net, size_t *which);

/* The shortest bond length and, if which is not NULL, its bond; +inf for a
 * network without bonds (which untouched). */
double vx__min_bond_length(const vx_network *net, size_t *which);

/* 1 if some cell has an area below amin (amin > 0), or some bond a length
 * below lmin (lmin > 0); the thresholds of the topology module. */
int vx__any_area_below(const vx_network *net, double amin);
int vx__any_bond_below(const vx_network *net, double lmin);

#endif
