/* Private layout of vx_network, shared by the modules that need it
 * (energy, io, solver, topology, protocol, triangulation). Not installed. */
#ifndef VX_NETWORK_INTERNAL_H
#define VX_NETWORK_INTERNAL_H

#include "eventlog.h"
#include "internal.h"
#include "vertex/network.h"

/* A cell edge is encoded as 2*b + r: bond b traversed forward (r = 0,
 * from bond_v[2b] to bond_v[2b+1]) or reversed (r = 1). */
#define VX_EDGE(b, rev) (2 * (b) + ((rev) ? 1 : 0))
#define VX_EDGE_BOND(e) ((e) >> 1)
#define VX_EDGE_REV(e) ((e)&1)

struct vx_network {
  /* Box matrix h, row-major [[h0, h1], [h2, h3]]; columns are the lattice
   * vectors. Normally upper triangular, h = [[Lx, s], [0, Ly]]
   * (docs/physics.md section 1); a general affine map (vx_network_deform) may
   * make h2 nonzero, which every formula here supports. */
  double h[4];
  vx_mechanics mech;

  /* Vertices: positions wrapped into the box, stable ids. */
  size_t nv, cap_v;
  double *pos;  /* 2 nv */
  long *vid;    /* nv */

  /* Bonds m -> n with image shift k: l = R_n - R_m + h k. */
  size_t nb, cap_b;
  int *bond_v;     /* 2 nb: m, n */
  int *bond_k;     /* 2 nb: kx, ky */
  double *tension; /* nb */

  /* Cells: CSR list of edges in CCW order, per-cell parameters, stable ids. */
  size_t nc, cap_c, cap_e;
  size_t *cell_start; /* nc + 1 */
  int *cell_edge;     /* cell_start[nc] */
  double *cK, *cA0, *cGamma; /* nc */
  long *cid;                 /* nc */

  long next_cell_id, next_vertex_id;

  /* Incremented by every change of topology (vertices, bonds or cells), so
   * solvers know when their sparsity pattern and analysis are stale. */
  unsigned long topology_version;

  /* Topology event log (eventlog.h; written by topology.c) */
  vx__event_log log;
};

/* The network's arrays, declared once (network.c, vx__network_fields):
 * allocation, growth, copies, the elementary edits of the topology module
 * (append, remove) and the file format iterate this table, so an array
 * added to struct vx_network and to the table is allocated, copied, moved
 * and freed everywhere. What an element belongs to: */
typedef enum vx__field_kind {
  VX__PER_VERTEX, /* nv items: pos (2 each), vid */
  VX__PER_BOND,   /* nb items: bond_v, bond_k (2 each), tension */
  VX__PER_CELL,   /* nc items: the per-cell attributes cK, cA0, cGamma and cid */
  VX__CELL_CSR,   /* nc + 1 items: cell_start (offsets, not an attribute) */
  VX__PER_EDGE    /* cell_start[nc] items: cell_edge */
} vx__field_kind;

typedef struct vx__field {
  vx__field_kind kind;
  size_t offset;    /* offsetof(struct vx_network, the array's pointer) */
  size_t size;      /* bytes of one element */
  size_t per;       /* elements per item (2 for positions, bond ends and shifts) */
  const char *file; /* a double attribute written (%a) and read in this table's
                       order after the item's structure columns of the file
                       format (docs/file-format.md), with this name in
                       messages; NULL for the structure itself */
} vx__field;

extern const vx__field vx__network_fields[];
extern const size_t vx__network_field_count;

/* The array of field f in net (as a pointer to its first byte). */
static inline char *vx__field_data(const vx_network *net, const vx__field *f)
{
  return *(char *const *)((const char *)net + f->offset);
}

/* Copy item `from` of every field of kind k onto item `to` (within net). */
void vx__fields_copy_item(vx_network *net, vx__field_kind k, size_t to, size_t from);
/* Zero item i of every field of kind k. */
void vx__fields_clear_item(vx_network *net, vx__field_kind k, size_t i);

/* Start vertex of edge e (as traversed) and its unwrapped vector. */
static inline int vx__edge_from(const vx_network *net, int e)
{
  int b = VX_EDGE_BOND(e);
  return net->bond_v[2 * b + VX_EDGE_REV(e)];
}
static inline int vx__edge_to(const vx_network *net, int e)
{
  int b = VX_EDGE_BOND(e);
  return net->bond_v[2 * b + 1 - VX_EDGE_REV(e)];
}

/* Unwrapped bond vector l = R_n - R_m + h k (docs/physics.md section 1). */
static inline void vx__bond_vector(const vx_network *net, int b, double l[2])
{
  int m = net->bond_v[2 * b], n = net->bond_v[2 * b + 1];
  int kx = net->bond_k[2 * b], ky = net->bond_k[2 * b + 1];
  l[0] = net->pos[2 * n] - net->pos[2 * m] + net->h[0] * kx + net->h[1] * ky;
  l[1] = net->pos[2 * n + 1] - net->pos[2 * m + 1] + net->h[2] * kx + net->h[3] * ky;
}

static inline void vx__edge_vector(const vx_network *net, int e, double l[2])
{
  vx__bond_vector(net, VX_EDGE_BOND(e), l);
  if (VX_EDGE_REV(e)) {
    l[0] = -l[0];
    l[1] = -l[1];
  }
}

/* Unwrapped polygon of cell c: xy[2k], xy[2k+1] for k < n, verts[k] the
 * vertex indices (either may be NULL). Returns n. */
size_t vx__cell_polygon(const vx_network *net, size_t c, int *verts, double *xy);

/* Largest number of sides of any cell. */
size_t vx__max_sides(const vx_network *net);

/* Allocate an empty network with room for the given counts. */
vx_status vx__network_alloc(vx_network **out, size_t nv, size_t nb, size_t nc, size_t ne);

/* Grow capacities (keeping contents) so that at least nv, nb, nc cells and
 * ne cell edges fit. */
vx_status vx__network_reserve(vx_network *net, size_t nv, size_t nb, size_t nc, size_t ne);

/* Wrap every vertex into the box, updating bond image shifts so that every
 * unwrapped bond vector is unchanged. Needs nv ints of scratch (2 nv). */
vx_status vx__wrap_all(vx_network *net);

/* det h, the box area. */
static inline double vx__box_area(const vx_network *net)
{
  return net->h[0] * net->h[3] - net->h[1] * net->h[2];
}

/* Validate mechanics parameters (message names the bad field). */
vx_status vx__mechanics_validate(const vx_mechanics *mech);

/* Check invariants; on failure set message and return status. */
vx_status vx__network_check(const vx_network *net);

#endif
