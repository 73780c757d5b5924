/* Private interface of the triangle method (docs/triangles.md; paper
 * Sec. III A-B and App. B; Merkel et al., PRE 95, 032401 (2017)), shared by
 * its files along the seams of the method:
 *   triangles_shape.c      single triangle: shape, c(q), patch average Q
 *   triangles_plan.c       triangulation of a network: plan and geometry
 *   triangles_integrate.c  the continuous terms of one interval
 *   triangles.c            the analyser: state, updates, protocol observer
 *   triangles_frames.c     recorded frames
 * Not installed. */
#ifndef VX_TRIANGLES_INTERNAL_H
#define VX_TRIANGLES_INTERNAL_H

#include "network_internal.h"
#include "vertex/triangulation.h"

#include <stdint.h>

/* ------------------------------------------------------------------------
 * Constants */

/* Default options (docs/triangles.md gives the measured closure). */
#define VX_TRI_DEFAULT_GAUSS_POINTS 1
#define VX_TRI_DEFAULT_SUBSTEPS 1
#define VX_TRI_DEFAULT_FRAME_SUBSTEPS 100 /* docs/triangles.md section 7b: N >= 100 */
#define VX_TRI_MAX_GAUSS_POINTS 4
/* Per-triangle refinement of the Gauss scheme: strain per sub-interval and
 * the cap (closure measured in docs/triangles.md) */
#define VX_TRI_DEFAULT_FINE_STRAIN 0.05
#define VX_TRI_DEFAULT_MAX_FINE 256

/* Below this |q| (or anisotropy ratio x = |B|/|A|) the functions c(q),
 * (1 - c(q))/q^2, atanh(x)/x and its derivative are evaluated by their
 * Taylor series: the first omitted term is below 1e-15 there, and the
 * closed forms lose no more than 1e-12 relative to cancellation above it. */
#define VX_TRI_SERIES_Q 1e-2

/* The mirror convention (docs/triangles.md, [L]): an inverted triangle (area < 0)
 * has no decomposition S = e^s exp(q~) R(theta); the analyser gives it
 * q~ = M q~(M S) M with M = diag(1, -1), the elongation of its mirror image
 * mirrored back, and weights it by its signed area. With that, the
 * per-triangle identity v~ = dq~/dt + j holds for it as well (conjugate
 * the identity of the mirror triangle by M), A q~ -> 0 from both sides as
 * A -> 0 (Q stays continuous when a triangle inverts), and the
 * decomposition closes; the shear such triangles carry is reported
 * (inverted_shear). */

/* |B|/|A| below this gives q~ = (conformal rotation of (c, d)) / |A|^2:
 * atanh(x)/x = 1 + x^2/3 + ... differs from 1 by less than 1e-16 there. */
#define VX_TRI_SMALL_ANISOTROPY 1e-8

/* ------------------------------------------------------------------------
 * Single triangle (docs/triangles.md section 3; triangles_shape.c)
 *
 * Edge vectors E = [E1, E2] (columns) from corner 0, stored as
 * e[0] = E1x, e[1] = E1y, e[2] = E2x, e[3] = E2y. */

typedef struct {
  double area;  /* signed area, = det S (unit-area reference) */
  double q[2];  /* elongation q~ (xx, xy); mirror convention for area < 0, 0 for 0 */
  double qn;    /* |q~| */
  double theta; /* orientation angle */
} vx__shape_t;

/* The mirror image y -> -y of a matrix in its conformal split (a, b, c, d)
 * (docs/triangles.md section 1): the conformal and anti-conformal parts
 * swap, (a, b, c, d) -> (c, -d, a, -b). The mirror convention (above)
 * takes the elongation of an inverted triangle's mirror image. */
static inline void vx__tri_mirror(double *a, double *b, double *c, double *d)
{
  double t0 = *a, t1 = *b;
  *a = *c;
  *b = -*d;
  *c = t0;
  *d = -t1;
}

/* Shape of the triangle with edge vectors e: signed area, elongation q~
 * (mirror convention for area < 0, 0 for area 0) and, if want_theta, its
 * orientation angle. */
void vx__tri_shape(const double *e, int want_theta, vx__shape_t *out);
/* c(q) = tanh(2q)/(2q) (docs/triangles.md section 4). */
double vx__tri_c(double q);
/* (1 - c(q)) / q^2, regular at q = 0. */
double vx__tri_one_minus_c_over_q2(double q);
/* wrap(x) = arg(e^{ix}) in (-pi, pi] (docs/triangles.md section 1). */
double vx__tri_wrap(double x);
/* Area-weighted mean elongation Q of ntri triangles (edge vectors e), their
 * total signed area *W and (if ninv) the number without positive area. */
void vx__tri_mean_q(size_t ntri, const double *e, double *W, double Q[2], size_t *ninv);

/* ------------------------------------------------------------------------
 * Triangulation of a network: the plan (topology only) and the geometry
 * (one state); triangles_plan.c */


typedef struct {
  vx_triangulation kind;
  size_t nc, nv, nb, ncorner, ntri, nfan;
  unsigned long version;
  /* directed edge e -> its cell and its position in the cell (2 nb) */
  int *edge_cell, *edge_pos;
  size_t cap_edge_cell, cap_edge_pos;
  /* global corner g = cell_start[c] + k: its vertex and cell (ncorner) */
  int *corner_vertex, *corner_cell;
  size_t cap_corner_vertex, cap_corner_cell;
  /* copies of the network's cell CSR (nc + 1, ncorner) and stable ids
   * (nc, nv), so that a plan outlives its network (frames) */
  size_t *cell_start;
  int *corner_edge;
  long *cell_id, *vertex_id;
  size_t cap_cell_start, cap_corner_edge, cap_cell_id, cap_vertex_id;
  /* one corner per vertex (nv): where the walk around a vertex starts */
  int *vertex_corner;
  size_t cap_vertex;
  /* dual: corner refs of each triangle (3 ntri): g >= 0 is the centroid
   * seen from the corner's vertex, -1 - f the centre of fan f; both
   * kinds: the vertex (dual) or cell (subcellular) index of triangle t */
  int *tri_ref, *tri_site;
  long *tri_owner, *tri_id; /* ids for vx_analyser_triangle(): 1 and 3 per triangle */
  size_t cap_tri_ref, cap_tri_site, cap_tri_owner, cap_tri_id;
  /* fans of high-order vertices (dual): CSR of corners */
  int *fan_start, *fan_corner;
  size_t cap_fan, cap_fan_corner;
} vx__plan;

typedef struct {
  size_t ntri;
  double *e;    /* 4 ntri: edge vectors */
  double *x0;   /* 2 ntri: corner 0, absolute */
  size_t cap_e, cap_x0;
  double *w;    /* 2 ncorner: from the corner's vertex to its cell's centroid */
  size_t cap_w;
  double *cpos; /* 2 nc: cell centroids, absolute */
  double *carea;
  size_t cap_cpos, cap_carea;
  double *fanc; /* 2 nfan: fan centre from its vertex */
  size_t cap_fan;
} vx__geom;


/* VX_ERR_NOMEM with "out of memory allocating WHAT for N entries in the
 * triangulation". */
vx_status vx__tri_nomem(const char *what, size_t n);
void vx__tri_plan_free(vx__plan *p);
void vx__tri_geom_free(vx__geom *g);
/* Next corner counter-clockwise around the vertex of corner g, and the
 * corner of the cell across the edge of corner g at the same vertex. */
int vx__tri_next_corner_ccw(const vx__plan *p, int g);
int vx__tri_corner_across(const vx__plan *p, int g);
/* Build the plan of net (dual or subcellular) and its geometry on a plan. */
vx_status vx__tri_plan_build(vx__plan *p, vx_triangulation kind, const vx_network *net);
vx_status vx__tri_geom_build(vx__geom *g, const vx__plan *p, const vx_network *net);
/* 1 if net still has the topology the plan was built for. */
int vx__tri_plan_matches(const vx__plan *p, const vx_network *net);
/* VX_ERR_NUMERIC if a built geometry has a non-finite edge vector. */
vx_status vx__tri_geom_check(const vx__geom *g);

/* ------------------------------------------------------------------------
 * Integration of one continuous interval (triangles_integrate.c) */

/* Increments of one continuous interval. */
typedef struct {
  double total[2]; /* V~ dt */
  double rot;      /* Omega dt */
  double cor[2];   /* J dt (corotational term of DQ/Dt) */
  double crc[2];   /* (<j> - J) dt */
  double cagc[2];  /* -(<u q~> - <u> Q) dt */
  double inv[2];   /* V~ dt of triangles without elongation (area <= 0) */
} vx__incr;

/* Scratch of the integration (kept by the analyser, regrown only when the
 * triangle count grows). */
typedef struct {
  int *nfine;  /* per triangle: own sub-intervals (0: the coarse nodes) */
  double *qs;  /* (s, Qxx, Qxy) at the ends and coarse nodes */
  size_t cap_nfine, cap_qs;
} vx__work;

/* Integrate the linear path from e0 to e1 (ntri triangles) over [0, 1]
 * with the analyser's scheme and nsub (coarse) sub-intervals; q0, q1: Q at
 * both ends. Fills acc (zeroed first). */
vx_status vx__tri_integrate(vx__work *wk, const vx_analyser_options *o, int nsub, size_t ntri,
                            const double *e0, const double *e1, const double q0[2],
                            const double q1[2], vx__incr *acc);

/* ------------------------------------------------------------------------
 * The analyser (triangles.c) */

enum { VX_FED_NONE = 0, VX_FED_CONTINUOUS = 1, VX_FED_FRAMES = 2 };

/* Cumulative sums (the part of the state a protocol retry rolls back). */
typedef struct {
  double time;
  double total[2], rot, cor[2], crc[2], cagc[2];
  double t1[2], ext[2], div[2], inv[2];
  double q_init[2]; /* Q at creation (shifted by re-bases) */
  double q[2], w;   /* Q and total area of the current state */
  size_t ntri, ninv;
  unsigned long version;
  size_t log_seen;
} vx__sums;

struct vx_analyser {
  vx_triangulation kind;
  vx_analyser_options opt;
  int fed;
  vx__plan plan, plan_tmp;
  vx__geom geom, geom_tmp;
  vx__work work;
  vx__sums s;
  vx_analyser_stats st;
  /* protocol step checkpoint (rollback of a retried step) */
  vx__sums cp;
  double *cp_e, *cp_x0;
  size_t cp_cap, cp_x0_cap;
  long cp_step;
  int cp_valid, dirty;
  uintptr_t net_tag; /* identity of the network fed by the protocol (never dereferenced) */
};

/* Add the increments of one interval to the cumulative sums. */
void vx__tri_add_incr(vx__sums *s, const vx__incr *inc);
/* Build plan_tmp and geom_tmp for net (the state is not touched). */
vx_status vx__tri_build_tmp(vx_analyser *a, const vx_network *net);
/* Make geom_tmp (on plan_tmp if new_plan) the current state, with mean
 * elongation q, total area w and ninv triangles without positive area. */
void vx__tri_commit(vx_analyser *a, const vx_network *net, int new_plan, const double q[2],
                    double w, size_t ninv);

#endif
