/* Per-cell shape (shape.c): area, perimeter, centroid and the triangle
 * method's cell elongation, shared by the accessors, the protocol's
 * observables, the Voronoi constructor and the VTK writer. Private. */
#ifndef VX_SHAPE_H
#define VX_SHAPE_H

#include "network_internal.h"

/* Signed area and elongation q~ (xx, xy) of the triangle with edge vectors
 * e = [E1x, E1y, E2x, E2y] from its first corner: the analyser's single
 * triangle shape (triangles_shape.c), mirror convention for area < 0, q~ = 0 for
 * area 0. */
void vx__triangle_elongation(const double e[4], double *area, double q[2]);

typedef struct vx__cell_shape {
  double area;        /* signed area (shoelace, CCW positive) */
  double perimeter;
  double centroid[2]; /* area-weighted, in the unwrapped copy of the cell */
  double q[2];        /* cell elongation Q (xx, xy): area-weighted mean of
                         its subcellular triangles' q~ */
} vx__cell_shape;

/* Shape of cell c (no allocation). Returns 0 if the area is not positive
 * (then centroid and q are NaN), 1 otherwise; sets no message. */
int vx__cell_shape_of(const vx_network *net, size_t c, vx__cell_shape *out);

/* Network means (vx_network_mean_shape()): 0 if a cell area is not
 * positive (outputs NaN), 1 otherwise; sets no message. */
int vx__mean_shape(const vx_network *net, double *area, double *perimeter,
                   double *shape_index, double q[2]);

/* The shape means of vx_observables (called at the end of the protocol's
 * vx__fill_obs). */
struct vx_observables;
void vx__shape_observables(const vx_network *net, struct vx_observables *o);

#endif
