/* The mesh-editing layer of the topology module (topology_edit.c) and the
 * operations built on it (topology_ops.c), shared with the pass and the
 * scripted operations (topology.c). Private. */
#ifndef VX_TOPOLOGY_EDIT_H
#define VX_TOPOLOGY_EDIT_H

#include "energy.h"
#include "random.h"
#include "topology_internal.h"

/* Norm of a sum of unit vectors below which a split direction counts as
 * undefined: at most VX_EVENT_RING_MAX terms, so round-off is ~1e-14. */
#define VX_DIRECTION_EPS 1e-9

/* Incidence index: the cell of every directed edge, one edge leaving every
 * vertex, vertex degrees */
typedef struct vx__tindex {
  int *edge_cell;   /* 2 nb: cell traversing directed edge e, -1 if none */
  size_t *edge_pos; /* 2 nb: position of e in cell_edge */
  int *vert_out;    /* nv: a directed edge leaving the vertex, -1 if none */
  int *deg;         /* nv: number of bond ends at the vertex */
} vx__tindex;

/* The bonds and cells around vertex v, counter-clockwise: out[k] is the
 * directed edge leaving v along its k-th bond, cell[k] the cell between
 * out[k] and out[k+1] (the cell that traverses out[k]). For a CCW cell
 * entering v by e_in and leaving by e_out, the next bond CCW is e_in's, so
 * out[k+1] is the reverse of the edge by which cell[k] enters v. */
typedef struct vx__ring {
  size_t d;
  int out[VX_EVENT_RING_MAX];
  int cell[VX_EVENT_RING_MAX];
} vx__ring;

/* Events of a pass not yet committed to the network. */
typedef struct vx__evbuf {
  vx_event *ev;
  size_t n, cap;
} vx__evbuf;

/* ---------------------------------------------------------------------- */
/* Incidence (topology_edit.c)                                             */

void vx__tindex_free(vx__tindex *ix);
/* Build the index of w (frees what ix held). */
vx_status vx__tindex_build(const vx_network *w, vx__tindex *ix);
/* Number of sides of cell c. */
size_t vx__sides(const vx_network *w, int c);
/* The ring of vertex v; VX_ERR_INVALID_ARG for a pinched vertex or one of
 * more than VX_EVENT_RING_MAX bonds. */
vx_status vx__vertex_ring(const vx_network *w, const vx__tindex *ix, int v, vx__ring *r);

/* Rotate the ring so that out[0] = e; returns 0 if e is not in it. */
int vx__ring_rotate(vx__ring *r, int e);

/* 1 if the n ints are pairwise distinct. */
int vx__distinct(const int *a, size_t n);

/* If w has ref's topology under other vertex and bond indices (the state
 * after merges that all split back the way they came), renumber and
 * reorient w's vertices and bonds onto ref's layout and set *restored = 1;
 * otherwise leave w as it is (*restored = 0). Positions, ids, tensions and
 * every unwrapped bond vector are kept (topology_layout.c). */
vx_status vx__layout_restore(vx_network *w, const vx_network *ref, int *restored);

/* ---------------------------------------------------------------------- */
/* Geometry on the periodic box                                            */

/* The inverse box matrix h^-1 (row-major). */
void vx__hinv(const vx_network *w, double inv[4]);

/* The integer image d with r = R_v + h d, for an unwrapped copy r of v. */
void vx__image_of(const vx_network *w, const double r[2], int v, int d[2]);

/* Wrap vertex v into the box, keeping every unwrapped bond vector: moving
 * R_v by -h f changes the shift of a bond leaving v by -f and of a bond
 * arriving at v by +f (docs/physics.md section 1). */
vx_status vx__vertex_wrap(vx_network *w, int v);

/* Move vertex v into another image frame: its stored position becomes
 * R_v + h d (the same point of the torus), and every bond at v changes its
 * shift so that no unwrapped bond vector changes. */
void vx__vertex_reframe(vx_network *w, int v, const int d[2], int skip_bond);

/* l / |l| (0 for l = 0). */
void vx__unit(const double l[2], double e[2]);

/* Area-weighted centroid and area of an unwrapped polygon (docs/triangles.md
 * section 2.1), relative to its first vertex so that the shoelace sum of a
 * tiny cell far from the origin does not cancel to zero. A cell without
 * positive area gets the mean of its vertices as centroid. */
double vx__centroid(size_t n, const double *xy, double c[2]);

/* A point of the box, wrapped (for event positions only). */
void vx__wrap_point(const vx_network *w, const double p[2], double out[2]);

/* ---------------------------------------------------------------------- */
/* Elementary edits of the arrays (no validation; the caller checks)       */

/* Replace the edge list of cell c by n edges (edges must not point into
 * w->cell_edge). */
vx_status vx__cell_set_edges(vx_network *w, size_t c, const int *edges, size_t n);

/* Cell c's edges with edge e replaced by the nr edges rep (nr = 0 removes
 * e). */
vx_status vx__cell_replace_edge(vx_network *w, size_t c, int e, const int *rep, size_t nr);

/* Insert edge e_new into cell c just before its edge e_before. */
vx_status vx__cell_insert_before(vx_network *w, size_t c, int e_before, int e_new);

/* Remove cell c (its edges and per-cell fields); later cells move down. */
void vx__cell_remove(vx_network *w, size_t c);
/* Append a cell of n edges with the per-cell fields of cell like and the
 * given id. */
vx_status vx__cell_append(vx_network *w, const int *edges, size_t n, size_t like, long id);
/* Append a vertex at (x, y) with a fresh id; its index in *out. */
vx_status vx__vertex_append(vx_network *w, double x, double y, int *out);

/* Remove vertex v, which no bond may reference: the last vertex takes its
 * index. */
void vx__vertex_remove(vx_network *w, int v);

/* Append the bond m -> n with image shift (kx, ky) and the given tension;
 * its index in *out. */
vx_status vx__bond_append(vx_network *w, int m, int n, int kx, int ky, double tension, int *out);

/* Remove bond b, which no cell may reference: the last bond takes its
 * index. */
void vx__bond_remove(vx_network *w, int b);

/* ---------------------------------------------------------------------- */
/* Events, random numbers and working copies                               */

/* An event of the given type and time with no cell or vertex (-1). */
void vx__event_init(vx_event *e, vx_event_type type, double time);
vx_status vx__evbuf_push(vx__evbuf *b, const vx_event *e);

/* Copy of net without its events (they are appended to on commit, never
 * copied per operation); the pending merges are copied. */
vx_status vx__work_clone(vx_network *net, vx_network **out);

/* Make work the state of net (keeping net's events, to which the nev
 * events are appended; the pending merges are work's) and free the old
 * state. Fails only before any change. */
vx_status vx__commit(vx_network *net, vx_network *work, const vx_event *ev, size_t nev);

/* Run the invariant check on an edited copy; any failure means the edit is
 * not possible (VX_ERR_TOPOLOGY) unless memory ran out. */
vx_status vx__edit_check(const vx_network *w);

/* Tension of a new bond, N(lambda0, delta_lambda^2) (paper App. A), from
 * the library's one Gaussian sampler; no random number is used when
 * delta_lambda = 0. */
vx_status vx__new_tension(const vx_random *r, const vx_topology_options *o, double *t);

/* ---------------------------------------------------------------------- */
/* Operations (topology_ops.c). Each edits w in place and ends with the   */
/* invariant check; VX_ERR_INVALID_ARG or VX_ERR_TOPOLOGY means the       */
/* operation is not possible there (w is then to be discarded).           */

/* Merge bond b: remove it from its two cells and join its ends into one
 * vertex (fresh id) at the bond's midpoint (first step of a T1). */
vx_status vx__op_merge(vx_network *w, int b, double time, vx_event *ev);

/* Test every split of vertex v of *work and apply the qualifying one with
 * the largest separating force (second step of a T1; one tension draw from
 * rng). *done = 1 if a split was applied; its event goes to log, its class
 * to cnt. */
vx_status vx__try_split(vx_network **work, int v, const vx_topology_options *o,
                        const vx_random *rng, double time, vx__evbuf *log, vx_event_counts *cnt,
                        int *done);

/* Remove cell c and merge its vertices into one vertex (fresh id) at its
 * centroid (index in *vnew if not NULL). */
vx_status vx__op_extrude(vx_network *w, size_t c, double time, vx_event *ev, int *vnew);

/* Cut cell c along the line through its centroid at the given angle; the
 * new bond gets the given tension. */
vx_status vx__op_divide(vx_network *w, size_t c, double angle, double tension, double time,
                        vx_event *ev);

/* Exchange the neighbours of bond b in place (turn = +1 or -1), leaving it
 * at the given length. */
vx_status vx__op_t1(vx_network *w, int b, int turn, double length, double time, vx_event *ev);

#endif
