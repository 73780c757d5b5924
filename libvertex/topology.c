/* Topology changes (physics.md section 5 step 4): T1 transitions as a merge
 * of a short bond followed by the force test of every split of the merged
 * vertex (paper App. A "T1 transitions"), extrusion and division (App. A
 * "Constant cell-number ensemble"), and the network's event log
 * (docs/topology.md).
 *
 * Every operation is done on a copy of the network and validated with the
 * full invariant check before it is kept; a pass of vx_topology_apply()
 * works on one more copy that replaces the caller's state only when the
 * whole pass succeeded. So a rejected operation or a failure (out of
 * memory, bad random number) never leaves a half-changed network. */
#include "energy.h"
#include "random.h"
#include "topology_internal.h"

#include <math.h>
#include <string.h>

/* Defaults of vx_topology_options (docs/topology.md: the T1 rate is
 * insensitive to l_T1 in [0.005, 0.02]; examples/t1_thresholds.c). */
#define VX_TOPO_L_T1 0.01
#define VX_TOPO_L_NEW 0.02
#define VX_TOPO_A_MIN 0.02

/* A division's cut point stays at least this fraction of its edge's length
 * away from both ends, so the cut never makes a bond much shorter than the
 * edges around it (which would be merged at once). */
#define VX_DIVISION_END_FRACTION 0.1
/* Random (cell, angle) draws before a constant-cell-number division gives
 * up; a cut fails only for a cell whose centroid lies outside it. */
#define VX_DIVISION_ATTEMPTS 64
/* Norm of a sum of unit vectors below which a split direction counts as
 * undefined: at most VX_EVENT_RING_MAX terms, so round-off is ~1e-14. */
#define VX_DIRECTION_EPS 1e-9
/* Relative tolerance on the edge parameter of a division's cut point. */
#define VX_CUT_EPS 1e-9

static const double vx__pi = 3.14159265358979323846;

void vx_topology_options_init(vx_topology_options *opts)
{
  if (!opts) return;
  memset(opts, 0, sizeof *opts);
  opts->struct_size = sizeof *opts;
  opts->l_t1 = VX_TOPO_L_T1;
  opts->l_new = VX_TOPO_L_NEW;
  opts->a_min = VX_TOPO_A_MIN;
  opts->constant_cell_number = 1;
  opts->lambda0 = VX_TABLE1_LAMBDA0;
  opts->delta_lambda = VX_TABLE1_DELTA_LAMBDA;
}

vx_status vx__topology_options_validate(const vx_topology_options *o)
{
  if (o->struct_size < sizeof(vx_topology_options))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_topology_options.struct_size is %zu, expected %zu: call "
                    "vx_topology_options_init()",
                    o->struct_size, sizeof(vx_topology_options));
  if (!isfinite(o->l_t1) || !(o->l_t1 >= 0))
    return vx__fail(VX_ERR_INVALID_ARG, "topology l_t1 = %g must be finite and >= 0", o->l_t1);
  if (!isfinite(o->l_new) || !(o->l_new > o->l_t1) || !(o->l_new > 0))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "topology l_new = %g must be finite, > 0 and > l_t1 = %g (else a new bond "
                    "would be merged again at once)",
                    o->l_new, o->l_t1);
  if (!isfinite(o->a_min) || !(o->a_min >= 0))
    return vx__fail(VX_ERR_INVALID_ARG, "topology a_min = %g must be finite and >= 0", o->a_min);
  if (o->constant_cell_number != 0 && o->constant_cell_number != 1)
    return vx__fail(VX_ERR_INVALID_ARG, "topology constant_cell_number = %d must be 0 or 1",
                    o->constant_cell_number);
  if (!isfinite(o->lambda0))
    return vx__fail(VX_ERR_INVALID_ARG, "topology lambda0 = %g must be finite", o->lambda0);
  if (!isfinite(o->delta_lambda) || !(o->delta_lambda >= 0))
    return vx__fail(VX_ERR_INVALID_ARG, "topology delta_lambda = %g must be finite and >= 0",
                    o->delta_lambda);
  return VX_OK;
}

const char *vx_event_type_name(vx_event_type type)
{
  switch (type) {
  case VX_EVENT_T1: return "t1";
  case VX_EVENT_T1_REVERTED: return "t1_reverted";
  case VX_EVENT_EXTRUSION: return "extrusion";
  case VX_EVENT_DIVISION: return "division";
  case VX_EVENT_MERGE: return "merge";
  case VX_EVENT_SPLIT: return "split";
  }
  return "unknown";
}

/* ---------------------------------------------------------------------- */
/* Random numbers from the caller's stream                                 */

/* Tension of a new bond, N(lambda0, delta_lambda^2) (paper App. A), from
 * the library's one Gaussian sampler; no random number is used when
 * delta_lambda = 0. */
static vx_status vx__new_tension(const vx_random *r, const vx_topology_options *o, double *t)
{
  double z = 0; /* set by vx__random_gaussian; initialised for -O3's flow analysis */
  vx_status st;
  if (o->delta_lambda == 0) {
    *t = o->lambda0;
    return VX_OK;
  }
  if ((st = vx__random_gaussian(r, "the tension of a new bond", &z)) != VX_OK) return st;
  *t = o->lambda0 + o->delta_lambda * z;
  return VX_OK;
}

/* ---------------------------------------------------------------------- */
/* Incidence index: the cell of every directed edge, one edge leaving every */
/* vertex, vertex degrees                                                   */

typedef struct vx__tindex {
  int *edge_cell;   /* 2 nb: cell traversing directed edge e, -1 if none */
  size_t *edge_pos; /* 2 nb: position of e in cell_edge */
  int *vert_out;    /* nv: a directed edge leaving the vertex, -1 if none */
  int *deg;         /* nv: number of bond ends at the vertex */
} vx__tindex;

static void vx__tindex_free(vx__tindex *ix)
{
  vx__free(ix->edge_cell);
  vx__free(ix->edge_pos);
  vx__free(ix->vert_out);
  vx__free(ix->deg);
  memset(ix, 0, sizeof *ix);
}

static vx_status vx__tindex_build(const vx_network *w, vx__tindex *ix)
{
  size_t c, p, b, v;
  vx__tindex_free(ix);
  ix->edge_cell = vx__malloc_array(2 * w->nb + 1, sizeof(int));
  ix->edge_pos = vx__malloc_array(2 * w->nb + 1, sizeof(size_t));
  ix->vert_out = vx__malloc_array(w->nv + 1, sizeof(int));
  ix->deg = vx__calloc(w->nv + 1, sizeof(int));
  if (!ix->edge_cell || !ix->edge_pos || !ix->vert_out || !ix->deg) {
    vx__tindex_free(ix);
    return vx__fail(VX_ERR_NOMEM, "out of memory indexing a network of %zu bonds", w->nb);
  }
  for (b = 0; b < 2 * w->nb; b++) ix->edge_cell[b] = -1;
  for (v = 0; v < w->nv; v++) ix->vert_out[v] = -1;
  for (c = 0; c < w->nc; c++)
    for (p = w->cell_start[c]; p < w->cell_start[c + 1]; p++) {
      int e = w->cell_edge[p];
      ix->edge_cell[e] = (int)c;
      ix->edge_pos[e] = p;
      ix->vert_out[vx__edge_from(w, e)] = e;
    }
  for (b = 0; b < w->nb; b++) {
    ix->deg[w->bond_v[2 * b]]++;
    ix->deg[w->bond_v[2 * b + 1]]++;
  }
  return VX_OK;
}

static size_t vx__sides(const vx_network *w, int c)
{
  return w->cell_start[c + 1] - w->cell_start[c];
}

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

static vx_status vx__vertex_ring(const vx_network *w, const vx__tindex *ix, int v, vx__ring *r)
{
  int e0 = ix->vert_out[v], e = e0;
  r->d = 0;
  if (e0 < 0) return vx__fail(VX_ERR_TOPOLOGY, "vertex %d is in no cell", v);
  do {
    int c = ix->edge_cell[e];
    size_t p, s, n;
    if (c < 0) return vx__fail(VX_ERR_TOPOLOGY, "edge %d at vertex %d is in no cell", e, v);
    if (r->d >= VX_EVENT_RING_MAX)
      return vx__fail(VX_ERR_INVALID_ARG, "vertex %d (id %ld) has more than %d bonds", v,
                      w->vid[v], VX_EVENT_RING_MAX);
    p = ix->edge_pos[e];
    s = w->cell_start[c];
    n = w->cell_start[c + 1] - s;
    r->out[r->d] = e;
    r->cell[r->d] = c;
    r->d++;
    e = w->cell_edge[p == s ? s + n - 1 : p - 1] ^ 1;
  } while (e != e0);
  if ((int)r->d != ix->deg[v])
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vertex %d (id %ld): its %zu cells do not go once around its %d bonds "
                    "(pinched vertex)",
                    v, w->vid[v], r->d, ix->deg[v]);
  return VX_OK;
}

/* Rotate the ring so that out[0] = e; returns 0 if e is not in it. */
static int vx__ring_rotate(vx__ring *r, int e)
{
  vx__ring t = *r;
  size_t k, k0 = r->d;
  for (k = 0; k < r->d; k++)
    if (r->out[k] == e) k0 = k;
  if (k0 == r->d) return 0;
  for (k = 0; k < r->d; k++) {
    r->out[k] = t.out[(k0 + k) % t.d];
    r->cell[k] = t.cell[(k0 + k) % t.d];
  }
  return 1;
}

/* 1 if the n ints are pairwise distinct. */
static int vx__distinct(const int *a, size_t n)
{
  size_t i, j;
  for (i = 0; i < n; i++)
    for (j = i + 1; j < n; j++)
      if (a[i] == a[j]) return 0;
  return 1;
}

/* ---------------------------------------------------------------------- */
/* Geometry on the periodic box                                             */

static void vx__hinv(const vx_network *w, double inv[4])
{
  double det = vx__box_area(w);
  inv[0] = w->h[3] / det;
  inv[1] = -w->h[1] / det;
  inv[2] = -w->h[2] / det;
  inv[3] = w->h[0] / det;
}

/* The integer image d with r = R_v + h d, for an unwrapped copy r of v. */
static void vx__image_of(const vx_network *w, const double r[2], int v, int d[2])
{
  double inv[4], dx = r[0] - w->pos[2 * v], dy = r[1] - w->pos[2 * v + 1];
  vx__hinv(w, inv);
  d[0] = (int)lround(inv[0] * dx + inv[1] * dy);
  d[1] = (int)lround(inv[2] * dx + inv[3] * dy);
}

/* Wrap vertex v into the box, keeping every unwrapped bond vector: moving
 * R_v by -h f changes the shift of a bond leaving v by -f and of a bond
 * arriving at v by +f (physics.md section 1). */
static vx_status vx__vertex_wrap(vx_network *w, int v)
{
  double inv[4], x = w->pos[2 * v], y = w->pos[2 * v + 1], f0, f1;
  int i0, i1;
  size_t b;
  vx__hinv(w, inv);
  f0 = floor(inv[0] * x + inv[1] * y);
  f1 = floor(inv[2] * x + inv[3] * y);
  if (!isfinite(f0) || !isfinite(f1) || fabs(f0) > 1e6 || fabs(f1) > 1e6)
    return vx__fail(VX_ERR_NUMERIC, "vertex %d got a position (%g, %g) far outside the box", v,
                    x, y);
  if (f0 == 0 && f1 == 0) return VX_OK;
  i0 = (int)f0;
  i1 = (int)f1;
  w->pos[2 * v] = x - w->h[0] * f0 - w->h[1] * f1;
  w->pos[2 * v + 1] = y - w->h[2] * f0 - w->h[3] * f1;
  for (b = 0; b < w->nb; b++) {
    if (w->bond_v[2 * b] == v) {
      w->bond_k[2 * b] -= i0;
      w->bond_k[2 * b + 1] -= i1;
    }
    if (w->bond_v[2 * b + 1] == v) {
      w->bond_k[2 * b] += i0;
      w->bond_k[2 * b + 1] += i1;
    }
  }
  return VX_OK;
}

/* Move vertex v into another image frame: its stored position becomes
 * R_v + h d (the same point of the torus), and every bond at v changes its
 * shift so that no unwrapped bond vector changes. */
static void vx__vertex_reframe(vx_network *w, int v, const int d[2], int skip_bond)
{
  size_t b;
  if (!d[0] && !d[1]) return;
  w->pos[2 * v] += w->h[0] * d[0] + w->h[1] * d[1];
  w->pos[2 * v + 1] += w->h[2] * d[0] + w->h[3] * d[1];
  for (b = 0; b < w->nb; b++) {
    if ((int)b == skip_bond) continue;
    if (w->bond_v[2 * b] == v) {
      w->bond_k[2 * b] += d[0];
      w->bond_k[2 * b + 1] += d[1];
    }
    if (w->bond_v[2 * b + 1] == v) {
      w->bond_k[2 * b] -= d[0];
      w->bond_k[2 * b + 1] -= d[1];
    }
  }
}

static void vx__unit(const double l[2], double e[2])
{
  double n = hypot(l[0], l[1]);
  e[0] = n > 0 ? l[0] / n : 0;
  e[1] = n > 0 ? l[1] / n : 0;
}

/* Area-weighted centroid and area of an unwrapped polygon (triangles.md
 * section 2.1), relative to its first vertex so that the shoelace sum of a
 * tiny cell far from the origin does not cancel to zero. A cell without
 * positive area gets the mean of its vertices as centroid. */
static double vx__centroid(size_t n, const double *xy, double c[2])
{
  double a = 0, cx = 0, cy = 0, x0 = xy[0], y0 = xy[1];
  size_t k;
  for (k = 0; k < n; k++) {
    size_t j = (k + 1 == n) ? 0 : k + 1;
    double xk = xy[2 * k] - x0, yk = xy[2 * k + 1] - y0;
    double xj = xy[2 * j] - x0, yj = xy[2 * j + 1] - y0;
    double t = xk * yj - xj * yk;
    a += t;
    cx += (xk + xj) * t;
    cy += (yk + yj) * t;
  }
  a *= 0.5;
  if (a > 0) {
    c[0] = x0 + cx / (6.0 * a);
    c[1] = y0 + cy / (6.0 * a);
  } else {
    c[0] = c[1] = 0;
    for (k = 0; k < n; k++) {
      c[0] += xy[2 * k] / (double)n;
      c[1] += xy[2 * k + 1] / (double)n;
    }
  }
  return a;
}

/* A point of the box, wrapped (for event positions only). */
static void vx__wrap_point(const vx_network *w, const double p[2], double out[2])
{
  double inv[4], f0, f1;
  vx__hinv(w, inv);
  f0 = floor(inv[0] * p[0] + inv[1] * p[1]);
  f1 = floor(inv[2] * p[0] + inv[3] * p[1]);
  out[0] = p[0] - w->h[0] * f0 - w->h[1] * f1;
  out[1] = p[1] - w->h[2] * f0 - w->h[3] * f1;
}

/* ---------------------------------------------------------------------- */
/* Elementary edits of the arrays (no validation; the caller checks)        */

static size_t vx__grow_to(size_t need, size_t cap)
{
  return need <= cap ? cap : need + need / 4 + 8;
}

static vx_status vx__ensure(vx_network *w, size_t nv, size_t nb, size_t nc, size_t ne)
{
  if (nv <= w->cap_v && nb <= w->cap_b && nc <= w->cap_c && ne <= w->cap_e) return VX_OK;
  return vx__network_reserve(w, vx__grow_to(nv, w->cap_v), vx__grow_to(nb, w->cap_b),
                             vx__grow_to(nc, w->cap_c), vx__grow_to(ne, w->cap_e));
}

/* Replace the edge list of cell c by n edges (edges must not point into
 * w->cell_edge). */
static vx_status vx__cell_set_edges(vx_network *w, size_t c, const int *edges, size_t n)
{
  size_t s = w->cell_start[c], old = w->cell_start[c + 1] - s, tot = w->cell_start[w->nc], k;
  vx_status st;
  if (n > old && (st = vx__ensure(w, w->nv, w->nb, w->nc, tot + n - old)) != VX_OK) return st;
  memmove(&w->cell_edge[s + n], &w->cell_edge[s + old], (tot - s - old) * sizeof(int));
  memcpy(&w->cell_edge[s], edges, n * sizeof(int));
  for (k = c + 1; k <= w->nc; k++) w->cell_start[k] = w->cell_start[k] - old + n;
  return VX_OK;
}

/* Cell c's edges with edge e replaced by the nr edges rep (nr = 0 removes
 * e). */
static vx_status vx__cell_replace_edge(vx_network *w, size_t c, int e, const int *rep, size_t nr)
{
  size_t s = w->cell_start[c], n = w->cell_start[c + 1] - s, k, m = 0, j;
  int *buf = vx__malloc_array(n + nr, sizeof(int)), found = 0;
  vx_status st;
  if (!buf) return vx__fail(VX_ERR_NOMEM, "out of memory editing cell %zu", c);
  for (k = 0; k < n; k++) {
    int x = w->cell_edge[s + k];
    if (x == e && !found) {
      for (j = 0; j < nr; j++) buf[m++] = rep[j];
      found = 1;
    } else {
      buf[m++] = x;
    }
  }
  st = found ? vx__cell_set_edges(w, c, buf, m)
             : vx__fail(VX_ERR_TOPOLOGY, "cell %zu does not contain edge %d", c, e);
  vx__free(buf);
  return st;
}

/* Insert edge e_new into cell c just before its edge e_before. */
static vx_status vx__cell_insert_before(vx_network *w, size_t c, int e_before, int e_new)
{
  int rep[2];
  rep[0] = e_new;
  rep[1] = e_before;
  return vx__cell_replace_edge(w, c, e_before, rep, 2);
}

static void vx__cell_remove(vx_network *w, size_t c)
{
  size_t s = w->cell_start[c], n = w->cell_start[c + 1] - s, tot = w->cell_start[w->nc], k;
  memmove(&w->cell_edge[s], &w->cell_edge[s + n], (tot - s - n) * sizeof(int));
  for (k = c; k < w->nc; k++) {
    w->cell_start[k] = w->cell_start[k + 1] - n;
    if (k + 1 < w->nc) {
      w->cK[k] = w->cK[k + 1];
      w->cA0[k] = w->cA0[k + 1];
      w->cGamma[k] = w->cGamma[k + 1];
      w->cid[k] = w->cid[k + 1];
    }
  }
  w->nc--;
}

static vx_status vx__cell_append(vx_network *w, const int *edges, size_t n, size_t like, long id)
{
  size_t tot = w->cell_start[w->nc];
  vx_status st = vx__ensure(w, w->nv, w->nb, w->nc + 1, tot + n);
  if (st != VX_OK) return st;
  memcpy(&w->cell_edge[tot], edges, n * sizeof(int));
  w->cK[w->nc] = w->cK[like];
  w->cA0[w->nc] = w->cA0[like];
  w->cGamma[w->nc] = w->cGamma[like];
  w->cid[w->nc] = id;
  w->nc++;
  w->cell_start[w->nc] = tot + n;
  return VX_OK;
}

static vx_status vx__vertex_append(vx_network *w, double x, double y, int *out)
{
  vx_status st = vx__ensure(w, w->nv + 1, w->nb, w->nc, w->cell_start[w->nc]);
  if (st != VX_OK) return st;
  w->pos[2 * w->nv] = x;
  w->pos[2 * w->nv + 1] = y;
  w->vid[w->nv] = w->next_vertex_id++;
  *out = (int)w->nv++;
  return VX_OK;
}

/* Remove vertex v, which no bond may reference: the last vertex takes its
 * index. */
static void vx__vertex_remove(vx_network *w, int v)
{
  int last = (int)w->nv - 1;
  size_t b;
  if (v != last) {
    w->pos[2 * v] = w->pos[2 * last];
    w->pos[2 * v + 1] = w->pos[2 * last + 1];
    w->vid[v] = w->vid[last];
    for (b = 0; b < 2 * w->nb; b++)
      if (w->bond_v[b] == last) w->bond_v[b] = v;
  }
  w->nv--;
}

static vx_status vx__bond_append(vx_network *w, int m, int n, int kx, int ky, double tension,
                                 int *out)
{
  vx_status st = vx__ensure(w, w->nv, w->nb + 1, w->nc, w->cell_start[w->nc]);
  size_t b = w->nb;
  if (st != VX_OK) return st;
  w->bond_v[2 * b] = m;
  w->bond_v[2 * b + 1] = n;
  w->bond_k[2 * b] = kx;
  w->bond_k[2 * b + 1] = ky;
  w->tension[b] = tension;
  w->nb++;
  *out = (int)b;
  return VX_OK;
}

/* Remove bond b, which no cell may reference: the last bond takes its
 * index. */
static void vx__bond_remove(vx_network *w, int b)
{
  int last = (int)w->nb - 1;
  size_t p;
  if (b != last) {
    w->bond_v[2 * b] = w->bond_v[2 * last];
    w->bond_v[2 * b + 1] = w->bond_v[2 * last + 1];
    w->bond_k[2 * b] = w->bond_k[2 * last];
    w->bond_k[2 * b + 1] = w->bond_k[2 * last + 1];
    w->tension[b] = w->tension[last];
    for (p = 0; p < w->cell_start[w->nc]; p++)
      if (VX_EDGE_BOND(w->cell_edge[p]) == last)
        w->cell_edge[p] = VX_EDGE(b, VX_EDGE_REV(w->cell_edge[p]));
  }
  w->nb--;
}

/* ---------------------------------------------------------------------- */
/* Events                                                                  */

static void vx__event_init(vx_event *e, vx_event_type type, double time)
{
  memset(e, 0, sizeof *e);
  e->type = type;
  e->time = time;
  e->cells_before[0] = e->cells_before[1] = -1;
  e->cells_after[0] = e->cells_after[1] = -1;
  e->vertices_before[0] = e->vertices_before[1] = -1;
  e->vertices_after[0] = e->vertices_after[1] = -1;
}

typedef struct vx__evbuf {
  vx_event *ev;
  size_t n, cap;
} vx__evbuf;

static vx_status vx__evbuf_push(vx__evbuf *b, const vx_event *e)
{
  if (b->n == b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 8;
    vx_event *q = vx__realloc_array(b->ev, cap, sizeof(vx_event));
    if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory logging a topology event");
    b->ev = q;
    b->cap = cap;
  }
  b->ev[b->n++] = *e;
  return VX_OK;
}

/* ---------------------------------------------------------------------- */
/* Working copies and commit                                               */

/* Copy of net without its events (they are appended to on commit, never
 * copied per operation); the pending merges are copied. */
static vx_status vx__work_clone(vx_network *net, vx_network **out)
{
  vx__event_log log = net->log;
  vx_status st;
  net->log.events = NULL;
  net->log.n_events = net->log.cap_events = 0;
  st = vx_network_clone(out, net);
  net->log.events = log.events;
  net->log.n_events = log.n_events;
  net->log.cap_events = log.cap_events;
  return st;
}

/* Make work the state of net (keeping net's events, to which the nev
 * events are appended; the pending merges are work's) and free the old
 * state. Fails only before any change. */
static vx_status vx__commit(vx_network *net, vx_network *work, const vx_event *ev, size_t nev)
{
  vx_network old;
  vx__event_log log;
  vx_status st = vx__event_log_reserve(&net->log, nev);
  if (st != VX_OK) {
    vx_network_destroy(work);
    return st;
  }
  log = net->log;
  old = *net;
  *net = *work;
  net->log.events = log.events;
  net->log.n_events = log.n_events;
  net->log.cap_events = log.cap_events;
  if (nev) {
    memcpy(&net->log.events[net->log.n_events], ev, nev * sizeof(vx_event));
    net->log.n_events += nev;
    net->topology_version = old.topology_version + 1;
  }
  vx__free(work->log.events); /* none: work descends from vx__work_clone */
  old.log.events = NULL;      /* net's, kept above */
  old.log.n_events = old.log.cap_events = 0;
  *work = old;
  vx_network_destroy(work);
  return VX_OK;
}

/* Run the invariant check on an edited copy; any failure means the edit is
 * not possible (VX_ERR_TOPOLOGY) unless memory ran out. */
static vx_status vx__edit_check(const vx_network *w)
{
  vx_status st = vx__network_check(w);
  if (st == VX_OK || st == VX_ERR_NOMEM) return st;
  return VX_ERR_TOPOLOGY;
}

/* ---------------------------------------------------------------------- */
/* Merge of a short bond (paper App. A, first step of a T1)                 */

typedef struct vx__merge_info {
  int m, n;          /* ends of the bond m -> n */
  int A, B, C, D;    /* A left of m -> n, B right; for 3-fold ends C, D the
                        third cells at m and n (else -1) */
  vx__ring rm, rn;   /* rings of m and n rotated to start at the bond:
                        rm.out = (m->n, m->x1, ...), rm.cell = (A, ..., B);
                        rn.out = (n->m, n->y1, ...), rn.cell = (B, ..., A) */
  vx__ring merged;   /* ring of the merged vertex: m's bonds then n's,
                        cells (rm.cell[1..], rn.cell[1..]) */
} vx__merge_info;

/* Conditions for merging bond b: both cells beside it with at least 4
 * sides, the cells around the merged vertex distinct (no pinch), its
 * neighbours distinct and other than m, n (no loop or double bond), at most
 * VX_EVENT_RING_MAX bonds; with need3 (forced T1) both ends 3-fold. */
static vx_status vx__merge_check(const vx_network *w, const vx__tindex *ix, int b, int need3,
                                 vx__merge_info *mi)
{
  vx_status st;
  int nbr[VX_EVENT_RING_MAX];
  size_t k;
  mi->m = w->bond_v[2 * b];
  mi->n = w->bond_v[2 * b + 1];
  if (mi->m == mi->n)
    return vx__fail(VX_ERR_INVALID_ARG, "bond %d joins vertex %d to its own periodic image", b,
                    mi->m);
  if (need3 && (ix->deg[mi->m] != 3 || ix->deg[mi->n] != 3))
    return vx__fail(VX_ERR_INVALID_ARG, "bond %d: its ends have degrees %d and %d, need 3 and 3",
                    b, ix->deg[mi->m], ix->deg[mi->n]);
  if (ix->deg[mi->m] + ix->deg[mi->n] - 2 > VX_EVENT_RING_MAX)
    return vx__fail(VX_ERR_INVALID_ARG, "bond %d: the merged vertex would have more than %d bonds",
                    b, VX_EVENT_RING_MAX);
  if ((st = vx__vertex_ring(w, ix, mi->m, &mi->rm)) != VX_OK ||
      (st = vx__vertex_ring(w, ix, mi->n, &mi->rn)) != VX_OK)
    return st;
  if (!vx__ring_rotate(&mi->rm, VX_EDGE(b, 0)) || !vx__ring_rotate(&mi->rn, VX_EDGE(b, 1)))
    return vx__fail(VX_ERR_TOPOLOGY, "bond %d is not in the rings of its ends", b);
  mi->A = mi->rm.cell[0];
  mi->B = mi->rm.cell[mi->rm.d - 1];
  mi->C = mi->rm.d == 3 ? mi->rm.cell[1] : -1;
  mi->D = mi->rn.d == 3 ? mi->rn.cell[1] : -1;
  if (mi->rn.cell[0] != mi->B || mi->rn.cell[mi->rn.d - 1] != mi->A)
    return vx__fail(VX_ERR_TOPOLOGY, "bond %d: the cells around its ends disagree", b);
  if (vx__sides(w, mi->A) < 4 || vx__sides(w, mi->B) < 4)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "bond %d: a cell beside it has 3 sides (cells %d and %d have %zu and %zu)", b,
                    mi->A, mi->B, vx__sides(w, mi->A), vx__sides(w, mi->B));
  mi->merged.d = 0;
  for (k = 1; k < mi->rm.d; k++) {
    mi->merged.out[mi->merged.d] = mi->rm.out[k];
    mi->merged.cell[mi->merged.d++] = mi->rm.cell[k];
  }
  for (k = 1; k < mi->rn.d; k++) {
    mi->merged.out[mi->merged.d] = mi->rn.out[k];
    mi->merged.cell[mi->merged.d++] = mi->rn.cell[k];
  }
  if (!vx__distinct(mi->merged.cell, mi->merged.d))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "bond %d: a cell would meet the merged vertex twice (pinch)", b);
  for (k = 0; k < mi->merged.d; k++) {
    nbr[k] = vx__edge_to(w, mi->merged.out[k]);
    if (nbr[k] == mi->m || nbr[k] == mi->n)
      return vx__fail(VX_ERR_INVALID_ARG, "bond %d: its ends are joined twice (a loop would result)",
                      b);
  }
  if (!vx__distinct(nbr, mi->merged.d))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "bond %d: its ends share a neighbour, so a double bond would result", b);
  return VX_OK;
}

/* Merge bond b: remove it from its two cells and join its ends into one
 * vertex (fresh id) at the bond's midpoint. */
static vx_status vx__op_merge(vx_network *w, int b, double time, vx_event *ev)
{
  vx__tindex ix = {0};
  vx__merge_info mi;
  vx_status st;
  double l[2], P[2];
  int kb[2], vm, both3;
  size_t bb, k;
  long idA, idB, vidm, vidn, newid;
  if ((st = vx__tindex_build(w, &ix)) != VX_OK) return st;
  st = vx__merge_check(w, &ix, b, 0, &mi);
  vx__tindex_free(&ix);
  if (st != VX_OK) return st;
  vx__event_init(ev, VX_EVENT_MERGE, time);
  idA = w->cid[mi.A];
  idB = w->cid[mi.B];
  ev->ring_size = mi.merged.d;
  for (k = 0; k < mi.merged.d; k++) ev->ring[k] = w->cid[mi.merged.cell[k]];
  vidm = w->vid[mi.m];
  vidn = w->vid[mi.n];
  both3 = mi.rm.d == 3 && mi.rn.d == 3;
  /* a merge of a high-order end ends that vertex's T1 bookkeeping: its
   * later splits are plain splits */
  vx__merge_record_take(&w->log, vidm, NULL, NULL);
  vx__merge_record_take(&w->log, vidn, NULL, NULL);
  vx__bond_vector(w, b, l);
  P[0] = w->pos[2 * mi.m] + 0.5 * l[0];
  P[1] = w->pos[2 * mi.m + 1] + 0.5 * l[1];
  kb[0] = w->bond_k[2 * b];
  kb[1] = w->bond_k[2 * b + 1];
  if ((st = vx__cell_replace_edge(w, (size_t)mi.A, VX_EDGE(b, 0), NULL, 0)) != VX_OK ||
      (st = vx__cell_replace_edge(w, (size_t)mi.B, VX_EDGE(b, 1), NULL, 0)) != VX_OK)
    return st;
  /* n's copy next to m is R_n + h k_b: its bonds move to m with that image */
  for (bb = 0; bb < w->nb; bb++) {
    if ((int)bb == b) continue;
    if (w->bond_v[2 * bb] == mi.n) {
      w->bond_v[2 * bb] = mi.m;
      w->bond_k[2 * bb] += kb[0];
      w->bond_k[2 * bb + 1] += kb[1];
    }
    if (w->bond_v[2 * bb + 1] == mi.n) {
      w->bond_v[2 * bb + 1] = mi.m;
      w->bond_k[2 * bb] -= kb[0];
      w->bond_k[2 * bb + 1] -= kb[1];
    }
  }
  w->pos[2 * mi.m] = P[0];
  w->pos[2 * mi.m + 1] = P[1];
  if ((st = vx__vertex_wrap(w, mi.m)) != VX_OK) return st;
  vx__bond_remove(w, b);
  vm = (mi.m == (int)w->nv - 1) ? mi.n : mi.m;
  vx__vertex_remove(w, mi.n);
  newid = w->next_vertex_id++;
  w->vid[vm] = newid;
  if (both3 && (st = vx__merge_record_add(&w->log, newid, idA, idB)) != VX_OK) return st;
  ev->cells_before[0] = idA;
  ev->cells_before[1] = idB;
  ev->vertices_before[0] = vidm;
  ev->vertices_before[1] = vidn;
  ev->vertices_after[0] = newid;
  ev->position[0] = w->pos[2 * vm];
  ev->position[1] = w->pos[2 * vm + 1];
  return vx__edit_check(w);
}

/* ---------------------------------------------------------------------- */
/* Split of a high-order vertex (paper App. A, second step of a T1)         */

/* Direction of the bond from b to a when a takes the bonds out[k] for k in
 * the cyclic run [i0, i2) and b the others: the sum of the unit vectors of
 * a's bonds minus those of b's (perpendicular to the old bond when a merge
 * of a regular lattice splits the new way). */
static int vx__split_direction(const vx_network *w, const vx__ring *r, size_t i0, size_t i2,
                               double u[2])
{
  size_t k, d = r->d;
  double nu;
  u[0] = u[1] = 0;
  for (k = 0; k < d; k++) {
    double l[2], e[2];
    int inA = ((k + d - i0) % d) < ((i2 + d - i0) % d);
    vx__edge_vector(w, r->out[k], l);
    vx__unit(l, e);
    u[0] += inA ? e[0] : -e[0];
    u[1] += inA ? e[1] : -e[1];
  }
  nu = hypot(u[0], u[1]);
  if (!(nu > VX_DIRECTION_EPS)) return 0;
  u[0] /= nu;
  u[1] /= nu;
  return 1;
}

/* Split vertex v (ring r) into a = v, taking the bonds out[i0 .. i2-1],
 * and a new vertex b taking the rest, at R_v +- (lnew/2) u, joined by a new
 * bond a -> b (index *bn) of the given tension. The two cells at the ends
 * of the runs gain the new bond: X = cell[i2-1] (it enters v from b's side
 * and leaves along a's bond out[i2-1]) gets b -> a, Y = cell[i0-1] gets
 * a -> b, so Y is on the left of a -> b. */
static vx_status vx__op_split(vx_network *w, const vx__ring *r, int v, size_t i0, size_t i2,
                              double lnew, double tension, int *bn, int *vb)
{
  size_t d = r->d, k, jX = (i2 + d - 1) % d, jY = (i0 + d - 1) % d;
  double u[2], P[2];
  vx_status st;
  if (!vx__split_direction(w, r, i0, i2, u))
    return vx__fail(VX_ERR_INVALID_ARG, "vertex %d: split direction undefined", v);
  P[0] = w->pos[2 * v];
  P[1] = w->pos[2 * v + 1];
  if ((st = vx__vertex_append(w, P[0] - 0.5 * lnew * u[0], P[1] - 0.5 * lnew * u[1], vb)) !=
      VX_OK)
    return st;
  w->pos[2 * v] = P[0] + 0.5 * lnew * u[0];
  w->pos[2 * v + 1] = P[1] + 0.5 * lnew * u[1];
  if ((st = vx__bond_append(w, v, *vb, 0, 0, tension, bn)) != VX_OK) return st;
  for (k = i2; k != i0; k = (k + 1) % d) {
    int o = r->out[k];
    w->bond_v[2 * VX_EDGE_BOND(o) + VX_EDGE_REV(o)] = *vb;
  }
  if ((st = vx__cell_insert_before(w, (size_t)r->cell[jX], r->out[jX], VX_EDGE(*bn, 1))) !=
          VX_OK ||
      (st = vx__cell_insert_before(w, (size_t)r->cell[jY], r->out[jY], VX_EDGE(*bn, 0))) !=
          VX_OK)
    return st;
  if ((st = vx__vertex_wrap(w, v)) != VX_OK || (st = vx__vertex_wrap(w, *vb)) != VX_OK)
    return st;
  return VX_OK;
}

/* Separating force (F_a - F_b).(R_a - R_b)/|R_a - R_b| of the new bond
 * a -> b (index bn) of a tentative split, F = -dW/dR (physics.md 5.4). */
static vx_status vx__separating_force(const vx_network *w, int bn, double *sep)
{
  double ga[2], gb[2], l[2], len;
  int a = w->bond_v[2 * bn], b = w->bond_v[2 * bn + 1];
  /* the forces on the two new vertices only (the whole gradient cost O(N)
   * per tentative split) */
  vx__vertex_gradient(w, a, ga);
  vx__vertex_gradient(w, b, gb);
  vx__bond_vector(w, bn, l);
  len = hypot(l[0], l[1]);
  /* R_a - R_b = -l and F = -g, so (F_a - F_b).(R_a - R_b) = (g_a - g_b).l */
  *sep = ((ga[0] - gb[0]) * l[0] + (ga[1] - gb[1]) * l[1]) / len;
  if (!isfinite(*sep))
    return vx__fail(VX_ERR_NUMERIC, "non-finite force on a tentative split of vertex %d", a);
  return VX_OK;
}

/* Test every split of vertex v of *work and apply the qualifying one with
 * the largest separating force. *done = 1 if a split was applied. */
static vx_status vx__try_split(vx_network **work, int v, const vx_topology_options *o,
                               const vx_random *rng, double time, vx__evbuf *log,
                               vx_event_counts *cnt, int *done)
{
  vx_network *w = *work, *best = NULL;
  vx__tindex ix = {0};
  vx__ring r;
  vx_status st;
  double tension, best_sep = 0;
  size_t i0, i2, best_i0 = 0, best_i2 = 0;
  int best_vb = -1;
  *done = 0;
  if ((st = vx__tindex_build(w, &ix)) != VX_OK) return st;
  if (ix.deg[v] < 4) {
    vx__tindex_free(&ix);
    return VX_OK;
  }
  st = vx__vertex_ring(w, &ix, v, &r);
  vx__tindex_free(&ix);
  if (st == VX_ERR_INVALID_ARG) return VX_OK; /* pinched or too large: leave it */
  if (st != VX_OK) return st;
  /* one draw per tested vertex: the same tension is tested and kept */
  if ((st = vx__new_tension(rng, o, &tension)) != VX_OK) return st;
  for (i0 = 0; i0 < r.d; i0++)
    for (i2 = i0 + 2; i2 + 2 <= i0 + r.d && i2 < r.d; i2++) {
      vx_network *t = NULL;
      int bn = -1, vb = -1; /* set by vx__op_split on success */
      double sep = 0;
      if ((st = vx_network_clone(&t, w)) != VX_OK) goto fail;
      st = vx__op_split(t, &r, v, i0, i2, o->l_new, tension, &bn, &vb);
      if (st == VX_OK) st = vx__edit_check(t);
      if (st == VX_OK) st = vx__separating_force(t, bn, &sep);
      if (st == VX_ERR_INVALID_ARG || st == VX_ERR_TOPOLOGY) {
        vx_network_destroy(t); /* this split is not possible: it does not qualify */
        continue;
      }
      if (st != VX_OK) {
        vx_network_destroy(t);
        goto fail;
      }
      if (sep > best_sep) {
        vx_network_destroy(best);
        best = t;
        best_sep = sep;
        best_i0 = i0;
        best_i2 = i2;
        best_vb = vb;
      } else {
        vx_network_destroy(t);
      }
    }
  if (best) {
    vx_event ev;
    long ca = -1, cb = -1, ida, idb;
    int rec = vx__merge_record_take(&best->log, w->vid[v], &ca, &cb);
    size_t k;
    idb = w->cid[r.cell[(best_i0 + r.d - 1) % r.d]]; /* Y, left of a -> b */
    ida = w->cid[r.cell[(best_i2 + r.d - 1) % r.d]]; /* X */
    vx__event_init(&ev, VX_EVENT_SPLIT, time);
    if (rec && r.d == 4)
      ev.type = ((idb == ca && ida == cb) || (idb == cb && ida == ca)) ? VX_EVENT_T1_REVERTED
                                                                       : VX_EVENT_T1;
    ev.cells_after[0] = idb;
    ev.cells_after[1] = ida;
    ev.vertices_before[0] = w->vid[v];
    ev.vertices_after[0] = best->vid[v];
    ev.vertices_after[1] = best->vid[best_vb];
    ev.position[0] = w->pos[2 * v];
    ev.position[1] = w->pos[2 * v + 1];
    ev.ring_size = r.d;
    for (k = 0; k < r.d; k++) ev.ring[k] = w->cid[r.cell[k]];
    if ((st = vx__evbuf_push(log, &ev)) != VX_OK) {
      vx_network_destroy(best);
      return st;
    }
    if (ev.type == VX_EVENT_T1) cnt->t1++;
    else if (ev.type == VX_EVENT_T1_REVERTED) cnt->t1_reverted++;
    else cnt->splits++;
    vx_network_destroy(w);
    *work = best;
    *done = 1;
  }
  return VX_OK;
fail:
  vx_network_destroy(best);
  return st;
}

/* ---------------------------------------------------------------------- */
/* Extrusion                                                               */

static void vx__sort_desc(int *a, size_t n)
{
  size_t i, j;
  for (i = 1; i < n; i++)
    for (j = i; j > 0 && a[j - 1] < a[j]; j--) {
      int t = a[j];
      a[j] = a[j - 1];
      a[j - 1] = t;
    }
}

/* Remove cell c and merge its vertices into one vertex (fresh id) at its
 * centroid; the vertex's bonds are the cell's outer bonds (paper App. A:
 * "replaced by a vertex which has the same order as the neighbor number"). */
static vx_status vx__op_extrude(vx_network *w, size_t c, double time, vx_event *ev, int *vnew)
{
  vx__tindex ix = {0};
  vx_status st;
  size_t s = w->cell_start[c], n = w->cell_start[c + 1] - s, k, bb, nring = 0, nout = 0;
  int verts[VX_EVENT_RING_MAX], nbr[VX_EVENT_RING_MAX], bonds[VX_EVENT_RING_MAX];
  int ring[VX_EVENT_RING_MAX], outer[VX_EVENT_RING_MAX], img[2 * VX_EVENT_RING_MAX];
  int rest[VX_EVENT_RING_MAX], t;
  double xy[2 * VX_EVENT_RING_MAX], P[2];
  long cellid = w->cid[c], newid;
  if (n > VX_EVENT_RING_MAX)
    return vx__fail(VX_ERR_INVALID_ARG, "cell %zu has %zu sides, more than %d", c, n,
                    VX_EVENT_RING_MAX);
  if ((st = vx__tindex_build(w, &ix)) != VX_OK) return st;
  vx__cell_polygon(w, c, verts, xy);
  if (!vx__distinct(verts, n)) {
    st = vx__fail(VX_ERR_INVALID_ARG, "cell %zu visits a vertex twice", c);
    goto done;
  }
  for (k = 0; k < n; k++) {
    int e_out = w->cell_edge[s + k], e_in = w->cell_edge[s + (k + n - 1) % n], j;
    vx__ring r;
    bonds[k] = VX_EDGE_BOND(e_out);
    nbr[k] = ix.edge_cell[e_out ^ 1];
    if (nbr[k] < 0 || nbr[k] == (int)c || vx__sides(w, nbr[k]) < 4) {
      st = vx__fail(VX_ERR_INVALID_ARG,
                    "cell %zu: its neighbour across edge %zu has 3 sides and would become "
                    "2-sided",
                    c, k);
      goto done;
    }
    if ((st = vx__vertex_ring(w, &ix, verts[k], &r)) != VX_OK) goto done;
    /* around v_k, CCW from the bond to v_{k-1}: N_{k-1}, [outer cells], N_k, c */
    if (!vx__ring_rotate(&r, e_in ^ 1) || r.out[r.d - 1] != e_out || r.cell[r.d - 1] != (int)c) {
      st = vx__fail(VX_ERR_TOPOLOGY, "cell %zu: inconsistent fan at vertex %d", c, verts[k]);
      goto done;
    }
    for (j = 1; j + 1 < (int)r.d; j++) {
      if (nring >= VX_EVENT_RING_MAX || nout >= VX_EVENT_RING_MAX) {
        st = vx__fail(VX_ERR_INVALID_ARG, "extruding cell %zu would make a vertex of degree > %d",
                      c, VX_EVENT_RING_MAX);
        goto done;
      }
      ring[nring++] = r.cell[j];
      outer[nout++] = vx__edge_to(w, r.out[j]);
    }
  }
  if (!vx__distinct(nbr, n) || !vx__distinct(ring, nring)) {
    st = vx__fail(VX_ERR_INVALID_ARG,
                  "cell %zu: a neighbour borders it along two edges (it would be pinched)", c);
    goto done;
  }
  for (k = 0; k < nout; k++) {
    size_t j;
    for (j = 0; j < n; j++)
      if (outer[k] == verts[j]) break;
    if (j < n || !vx__distinct(outer, nout)) {
      st = vx__fail(VX_ERR_INVALID_ARG,
                    "cell %zu: two of its vertices share a neighbour, so the merged vertex "
                    "would have a double bond or a loop",
                    c);
      goto done;
    }
  }
  /* a collapsed cell (area at round-off) is what extrusion is for: it
   * merges at the mean of its vertices */
  vx__centroid(n, xy, P);
  vx__event_init(ev, VX_EVENT_EXTRUSION, time);
  ev->cells_before[0] = cellid;
  ev->ring_size = nring;
  for (k = 0; k < nring; k++) ev->ring[k] = w->cid[ring[k]];
  for (k = 0; k < n; k++) vx__image_of(w, &xy[2 * k], verts[k], &img[2 * k]);
  for (k = 0; k < n; k++) {
    st = vx__cell_replace_edge(w, (size_t)nbr[k], w->cell_edge[w->cell_start[c] + k] ^ 1, NULL, 0);
    if (st != VX_OK) goto done;
  }
  t = verts[0];
  for (k = 1; k < n; k++)
    if (verts[k] < t) t = verts[k];
  /* outer bonds of v_k move to t, the copy of v_k at xy_k = R_k + h img_k */
  for (bb = 0; bb < w->nb; bb++) {
    size_t j, q;
    for (j = 0; j < n; j++)
      if (bonds[j] == (int)bb) break;
    if (j < n) continue;
    for (q = 0; q < 2; q++)
      for (j = 0; j < n; j++)
        if (w->bond_v[2 * bb + q] == verts[j]) {
          int sg = q == 0 ? 1 : -1;
          w->bond_v[2 * bb + q] = t;
          w->bond_k[2 * bb] += sg * img[2 * j];
          w->bond_k[2 * bb + 1] += sg * img[2 * j + 1];
          break;
        }
  }
  w->pos[2 * t] = P[0];
  w->pos[2 * t + 1] = P[1];
  if ((st = vx__vertex_wrap(w, t)) != VX_OK) goto done;
  vx__cell_remove(w, c);
  vx__sort_desc(bonds, n);
  for (k = 0; k < n; k++) vx__bond_remove(w, bonds[k]);
  nout = 0;
  for (k = 0; k < n; k++) {
    vx__merge_record_take(&w->log, w->vid[verts[k]], NULL, NULL);
    if (verts[k] != t) rest[nout++] = verts[k];
  }
  vx__sort_desc(rest, nout);
  for (k = 0; k < nout; k++) vx__vertex_remove(w, rest[k]);
  newid = w->next_vertex_id++;
  w->vid[t] = newid;
  ev->vertices_after[0] = newid;
  ev->position[0] = w->pos[2 * t];
  ev->position[1] = w->pos[2 * t + 1];
  if (vnew) *vnew = t;
  st = vx__edit_check(w);
done:
  vx__tindex_free(&ix);
  return st;
}

/* ---------------------------------------------------------------------- */
/* Division                                                                */

/* Split the bond of directed edge e at the point a fraction s along e:
 * the bond keeps the first part (from its own start), a new bond with the
 * same tension takes the second; both cells of the bond get the new
 * vertex (index *vp, position in the frame of the bond's start, not yet
 * wrapped). */
static vx_status vx__split_edge(vx_network *w, const vx__tindex *ix, int e, double s, int *vp)
{
  int b = VX_EDGE_BOND(e), m = w->bond_v[2 * b], n = w->bond_v[2 * b + 1], bq, rep[2];
  int cf = ix->edge_cell[VX_EDGE(b, 0)], cr = ix->edge_cell[VX_EDGE(b, 1)];
  double f = VX_EDGE_REV(e) ? 1.0 - s : s, l[2];
  vx_status st;
  vx__bond_vector(w, b, l);
  if ((st = vx__vertex_append(w, w->pos[2 * m] + f * l[0], w->pos[2 * m + 1] + f * l[1], vp)) !=
      VX_OK)
    return st;
  if ((st = vx__bond_append(w, *vp, n, w->bond_k[2 * b], w->bond_k[2 * b + 1], w->tension[b],
                            &bq)) != VX_OK)
    return st;
  w->bond_v[2 * b + 1] = *vp;
  w->bond_k[2 * b] = 0;
  w->bond_k[2 * b + 1] = 0;
  rep[0] = VX_EDGE(b, 0);
  rep[1] = VX_EDGE(bq, 0);
  if ((st = vx__cell_replace_edge(w, (size_t)cf, VX_EDGE(b, 0), rep, 2)) != VX_OK) return st;
  rep[0] = VX_EDGE(bq, 1);
  rep[1] = VX_EDGE(b, 1);
  return vx__cell_replace_edge(w, (size_t)cr, VX_EDGE(b, 1), rep, 2);
}

/* Cut cell c along the line through its centroid at the given angle
 * (paper App. A: "a new bond is created running through the cell center").
 * The daughter on the left of the new bond p -> q keeps index c, the other
 * is appended; both get fresh ids and c's K, A0, Gamma. */
static vx_status vx__op_divide(vx_network *w, size_t c, double angle, double tension,
                               double time, vx_event *ev)
{
  vx__tindex ix = {0};
  vx_status st;
  size_t s0 = w->cell_start[c], n = w->cell_start[c + 1] - s0, k, cnt, ip = 0, iq = 0, m;
  int verts[VX_EVENT_RING_MAX], k1 = -1, k2 = -1, e1, e2, vp, vq, bn, kk[2], *buf = NULL;
  double xy[2 * VX_EVENT_RING_MAX], C[2], u[2], t1 = INFINITY, t2 = -INFINITY, s1 = 0, s2 = 0;
  double pu[2], qu[2], d[2], inv[4];
  long mother = w->cid[c], idL, idR;
  if (n > VX_EVENT_RING_MAX)
    return vx__fail(VX_ERR_INVALID_ARG, "cell %zu has %zu sides, more than %d", c, n,
                    VX_EVENT_RING_MAX);
  vx__cell_polygon(w, c, verts, xy);
  if (!(vx__centroid(n, xy, C) > 0))
    return vx__fail(VX_ERR_TOPOLOGY, "cell %zu has a non-positive area", c);
  u[0] = cos(angle);
  u[1] = sin(angle);
  /* first crossing of the line C + t u with the boundary on either side */
  for (k = 0; k < n; k++) {
    size_t j = (k + 1) % n;
    double dx = xy[2 * j] - xy[2 * k], dy = xy[2 * j + 1] - xy[2 * k + 1];
    double den = u[0] * dy - u[1] * dx, rx = xy[2 * k] - C[0], ry = xy[2 * k + 1] - C[1], t, s;
    if (den == 0) continue;
    t = (rx * dy - ry * dx) / den;
    s = (rx * u[1] - ry * u[0]) / den;
    /* a crossing at a corner belongs to both edges; the tolerance keeps
     * round-off from dropping it from both */
    if (!(s >= -VX_CUT_EPS && s <= 1 + VX_CUT_EPS)) continue;
    if (t > 0 && t < t1) {
      t1 = t;
      s1 = s;
      k1 = (int)k;
    } else if (t <= 0 && t > t2) {
      t2 = t;
      s2 = s;
      k2 = (int)k;
    }
  }
  if (k1 < 0 || k2 < 0 || k1 == k2 ||
      VX_EDGE_BOND(w->cell_edge[s0 + k1]) == VX_EDGE_BOND(w->cell_edge[s0 + k2]))
    return vx__fail(VX_ERR_TOPOLOGY,
                    "cell %zu (id %ld): the line through its centroid at angle %g does not cut "
                    "it into two cells",
                    c, mother, angle);
  /* keep the cut points away from the vertices */
  s1 = fmin(fmax(s1, VX_DIVISION_END_FRACTION), 1.0 - VX_DIVISION_END_FRACTION);
  s2 = fmin(fmax(s2, VX_DIVISION_END_FRACTION), 1.0 - VX_DIVISION_END_FRACTION);
  {
    size_t j1 = ((size_t)k1 + 1) % n, j2 = ((size_t)k2 + 1) % n;
    pu[0] = xy[2 * k1] + s1 * (xy[2 * j1] - xy[2 * k1]);
    pu[1] = xy[2 * k1 + 1] + s1 * (xy[2 * j1 + 1] - xy[2 * k1 + 1]);
    qu[0] = xy[2 * k2] + s2 * (xy[2 * j2] - xy[2 * k2]);
    qu[1] = xy[2 * k2 + 1] + s2 * (xy[2 * j2 + 1] - xy[2 * k2 + 1]);
  }
  if ((st = vx__tindex_build(w, &ix)) != VX_OK) return st;
  vx__event_init(ev, VX_EVENT_DIVISION, time);
  ev->cells_before[0] = mother;
  ev->ring_size = n;
  ev->ring_cut = ((size_t)k2 + n - (size_t)k1) % n;
  for (k = 0; k < n; k++)
    ev->ring[k] = w->cid[ix.edge_cell[w->cell_edge[s0 + ((size_t)k1 + k) % n] ^ 1]];
  vx__wrap_point(w, C, ev->position);
  /* both edges are read before the first split moves the CSR offsets */
  e1 = w->cell_edge[s0 + k1];
  e2 = w->cell_edge[s0 + k2];
  st = vx__split_edge(w, &ix, e1, s1, &vp);
  if (st == VX_OK) st = vx__split_edge(w, &ix, e2, s2, &vq);
  vx__tindex_free(&ix);
  if (st != VX_OK) return st;
  /* the new bond p -> q: l = R_q - R_p + h k must equal qu - pu */
  vx__hinv(w, inv);
  d[0] = (qu[0] - pu[0]) - (w->pos[2 * vq] - w->pos[2 * vp]);
  d[1] = (qu[1] - pu[1]) - (w->pos[2 * vq + 1] - w->pos[2 * vp + 1]);
  kk[0] = (int)lround(inv[0] * d[0] + inv[1] * d[1]);
  kk[1] = (int)lround(inv[2] * d[0] + inv[3] * d[1]);
  if ((st = vx__bond_append(w, vp, vq, kk[0], kk[1], tension, &bn)) != VX_OK) return st;
  /* the mother's boundary from p to q (CCW) is the right daughter */
  s0 = w->cell_start[c];
  cnt = w->cell_start[c + 1] - s0;
  for (k = 0; k < cnt; k++) {
    int from = vx__edge_from(w, w->cell_edge[s0 + k]);
    if (from == vp) ip = k;
    if (from == vq) iq = k;
  }
  buf = vx__malloc_array(cnt + 2, sizeof(int));
  if (!buf) return vx__fail(VX_ERR_NOMEM, "out of memory dividing cell %zu", c);
  m = 0;
  for (k = ip; k != iq; k = (k + 1) % cnt) buf[m++] = w->cell_edge[s0 + k];
  buf[m++] = VX_EDGE(bn, 1);
  idL = w->next_cell_id++;
  idR = w->next_cell_id++;
  st = vx__cell_append(w, buf, m, c, idR);
  if (st == VX_OK) {
    s0 = w->cell_start[c];
    m = 0;
    for (k = iq; k != ip; k = (k + 1) % cnt) buf[m++] = w->cell_edge[s0 + k];
    buf[m++] = VX_EDGE(bn, 0);
    st = vx__cell_set_edges(w, c, buf, m);
  }
  vx__free(buf);
  if (st != VX_OK) return st;
  w->cid[c] = idL;
  if ((st = vx__vertex_wrap(w, vp)) != VX_OK || (st = vx__vertex_wrap(w, vq)) != VX_OK) return st;
  ev->cells_after[0] = idL;
  ev->cells_after[1] = idR;
  ev->vertices_after[0] = w->vid[vp];
  ev->vertices_after[1] = w->vid[vq];
  return vx__edit_check(w);
}

/* ---------------------------------------------------------------------- */
/* Forced T1 in place                                                       */

/* Exchange the neighbours of bond b (m -> n, cells A | B, third cells C at
 * m and D at n) in place. Around the merged point the outer bonds are, CCW,
 * (x1, x2, y1, y2) with cells (C, B, D, A) between them (x at m, y at n);
 * the new pairing is (x2, y1 | y2, x1). turn = +1: m takes the run
 * (x2, y1), the bond turns counter-clockwise; turn = -1: m takes
 * (y2, x1), clockwise. The cells at the ends of m's run gain the bond as
 * in vx__op_split, so D and C now share it. Since the m-run of one turn
 * is the run that the opposite turn gives back to m, turn and -turn undo
 * each other exactly. */
static vx_status vx__op_t1(vx_network *w, int b, int turn, double length, double time,
                           vx_event *ev)
{
  vx__tindex ix = {0};
  vx__merge_info mi;
  vx_status st;
  double l[2], P[2], u[2], nu;
  int kb[2], out[4], cell[4], end[4], i0, i2, k, jX, jY;
  if ((st = vx__tindex_build(w, &ix)) != VX_OK) return st;
  st = vx__merge_check(w, &ix, b, 1, &mi);
  vx__tindex_free(&ix);
  if (st != VX_OK) return st;
  out[0] = mi.rm.out[1];
  out[1] = mi.rm.out[2];
  out[2] = mi.rn.out[1];
  out[3] = mi.rn.out[2];
  cell[0] = mi.C;
  cell[1] = mi.B;
  cell[2] = mi.D;
  cell[3] = mi.A;
  end[0] = end[1] = mi.m;
  end[2] = end[3] = mi.n;
  i0 = turn > 0 ? 1 : 3;
  i2 = (i0 + 2) % 4;
  jX = (i2 + 3) % 4;
  jY = (i0 + 3) % 4;
  vx__bond_vector(w, b, l);
  P[0] = w->pos[2 * mi.m] + 0.5 * l[0];
  P[1] = w->pos[2 * mi.m + 1] + 0.5 * l[1];
  /* split direction (docs/topology.md): unit vectors from the midpoint to
   * m's new neighbours minus those to n's */
  u[0] = u[1] = 0;
  for (k = 0; k < 4; k++) {
    double a[2], e[2], sg = ((k - i0 + 4) % 4) < 2 ? 1.0 : -1.0;
    vx__edge_vector(w, out[k], a);
    a[0] += end[k] == mi.m ? -0.5 * l[0] : 0.5 * l[0];
    a[1] += end[k] == mi.m ? -0.5 * l[1] : 0.5 * l[1];
    vx__unit(a, e);
    u[0] += sg * e[0];
    u[1] += sg * e[1];
  }
  nu = hypot(u[0], u[1]);
  if (!(nu > VX_DIRECTION_EPS))
    return vx__fail(VX_ERR_INVALID_ARG, "bond %d: the T1 direction is undefined", b);
  u[0] /= nu;
  u[1] /= nu;
  vx__event_init(ev, VX_EVENT_T1, time);
  ev->cells_before[0] = w->cid[mi.A];
  ev->cells_before[1] = w->cid[mi.B];
  ev->cells_after[0] = w->cid[cell[jY]]; /* gets m -> n: on its left */
  ev->cells_after[1] = w->cid[cell[jX]];
  ev->vertices_before[0] = ev->vertices_after[0] = w->vid[mi.m];
  ev->vertices_before[1] = ev->vertices_after[1] = w->vid[mi.n];
  ev->ring_size = 4;
  for (k = 0; k < 4; k++) ev->ring[k] = w->cid[cell[k]];
  vx__wrap_point(w, P, ev->position);
  /* bring n into m's image frame (R_n + h k_b); b itself then has shift 0 */
  kb[0] = w->bond_k[2 * b];
  kb[1] = w->bond_k[2 * b + 1];
  vx__vertex_reframe(w, mi.n, kb, -1);
  for (k = 0; k < 4; k++) {
    int want = ((k - i0 + 4) % 4) < 2 ? mi.m : mi.n;
    w->bond_v[2 * VX_EDGE_BOND(out[k]) + VX_EDGE_REV(out[k])] = want;
  }
  w->pos[2 * mi.m] = P[0] + 0.5 * length * u[0];
  w->pos[2 * mi.m + 1] = P[1] + 0.5 * length * u[1];
  w->pos[2 * mi.n] = P[0] - 0.5 * length * u[0];
  w->pos[2 * mi.n + 1] = P[1] - 0.5 * length * u[1];
  if ((st = vx__cell_replace_edge(w, (size_t)mi.A, VX_EDGE(b, 0), NULL, 0)) != VX_OK ||
      (st = vx__cell_replace_edge(w, (size_t)mi.B, VX_EDGE(b, 1), NULL, 0)) != VX_OK ||
      (st = vx__cell_insert_before(w, (size_t)cell[jX], out[jX], VX_EDGE(b, 1))) != VX_OK ||
      (st = vx__cell_insert_before(w, (size_t)cell[jY], out[jY], VX_EDGE(b, 0))) != VX_OK)
    return st;
  if ((st = vx__vertex_wrap(w, mi.m)) != VX_OK || (st = vx__vertex_wrap(w, mi.n)) != VX_OK)
    return st;
  return vx__edit_check(w);
}

/* ---------------------------------------------------------------------- */
/* One pass                                                                 */

static double vx__bond_length(const vx_network *w, int b)
{
  double l[2];
  vx__bond_vector(w, b, l);
  return hypot(l[0], l[1]);
}

/* Skip lists of one pass (operations found impossible), by stable id. */
typedef struct vx__skip {
  long *id;
  size_t n, cap;
} vx__skip;

static int vx__skip_has(const vx__skip *s, long a, long b)
{
  size_t i;
  for (i = 0; i < s->n; i++)
    if (s->id[2 * i] == a && s->id[2 * i + 1] == b) return 1;
  return 0;
}

static vx_status vx__skip_add(vx__skip *s, long a, long b)
{
  if (s->n == s->cap) {
    size_t cap = s->cap ? 2 * s->cap : 16;
    long *q = vx__realloc_array(s->id, 2 * cap, sizeof(long));
    if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory in a topology pass");
    s->id = q;
    s->cap = cap;
  }
  s->id[2 * s->n] = a;
  s->id[2 * s->n + 1] = b;
  s->n++;
  return VX_OK;
}

/* Replace *work by the result of an operation on a copy, if it succeeds;
 * returns VX_OK also when the operation was impossible (*ok = 0). */
typedef enum { VX__OP_MERGE, VX__OP_EXTRUDE, VX__OP_DIVIDE } vx__opkind;

static vx_status vx__attempt(vx_network **work, vx__opkind kind, size_t arg, double angle,
                             double tension, double time, vx__evbuf *log, int *ok)
{
  vx_network *t = NULL;
  vx_event ev;
  vx_status st;
  *ok = 0;
  if ((st = vx_network_clone(&t, *work)) != VX_OK) return st;
  switch (kind) {
  case VX__OP_MERGE: st = vx__op_merge(t, (int)arg, time, &ev); break;
  case VX__OP_EXTRUDE: st = vx__op_extrude(t, arg, time, &ev, NULL); break;
  default: st = vx__op_divide(t, arg, angle, tension, time, &ev); break;
  }
  if (st == VX_OK) st = vx__evbuf_push(log, &ev);
  if (st != VX_OK) {
    vx_network_destroy(t);
    return (st == VX_ERR_INVALID_ARG || st == VX_ERR_TOPOLOGY) ? VX_OK : st;
  }
  vx_network_destroy(*work);
  *work = t;
  *ok = 1;
  return VX_OK;
}

static vx_status vx__stage_extrusions(vx_network **work, const vx_topology_options *o, double time,
                                      vx__evbuf *log, vx_event_counts *cnt)
{
  vx__skip skip = {0};
  vx_status st = VX_OK;
  for (;;) {
    vx_network *w = *work;
    size_t c, best = w->nc;
    double amin = o->a_min;
    int ok;
    for (c = 0; c < w->nc; c++) {
      double a = vx_network_cell_area(w, c);
      if (a < amin && !vx__skip_has(&skip, w->cid[c], 0)) {
        amin = a;
        best = c;
      }
    }
    if (best == w->nc) break;
    {
      long id = w->cid[best];
      if ((st = vx__attempt(work, VX__OP_EXTRUDE, best, 0, 0, time, log, &ok)) != VX_OK) break;
      if (ok) cnt->extrusions++;
      else if ((st = vx__skip_add(&skip, id, 0)) != VX_OK) break;
    }
  }
  vx__free(skip.id);
  return st;
}

static vx_status vx__stage_merges(vx_network **work, const vx_topology_options *o, double time,
                                  vx__evbuf *log, vx_event_counts *cnt)
{
  vx__skip skip = {0};
  vx_status st = VX_OK;
  for (;;) {
    vx_network *w = *work;
    size_t b, best = w->nb;
    double lmin = o->l_t1;
    int ok;
    for (b = 0; b < w->nb; b++) {
      int m = w->bond_v[2 * b], n = w->bond_v[2 * b + 1];
      double len = vx__bond_length(w, (int)b);
      if (len < lmin && !vx__skip_has(&skip, w->vid[m], w->vid[n])) {
        lmin = len;
        best = b;
      }
    }
    if (best == w->nb) break;
    {
      long a = w->vid[w->bond_v[2 * best]], z = w->vid[w->bond_v[2 * best + 1]];
      if ((st = vx__attempt(work, VX__OP_MERGE, best, 0, 0, time, log, &ok)) != VX_OK) break;
      if (ok) cnt->merges++;
      else if ((st = vx__skip_add(&skip, a, z)) != VX_OK) break;
    }
  }
  vx__free(skip.id);
  return st;
}

static vx_status vx__stage_splits(vx_network **work, const vx_topology_options *o,
                                  const vx_random *rng, double time, vx__evbuf *log,
                                  vx_event_counts *cnt)
{
  size_t v = 0;
  vx_status st = VX_OK;
  int *deg = NULL;
  while (v < (*work)->nv) {
    vx_network *w = *work;
    size_t b;
    int done;
    /* degrees once per split (not per vertex): the next high-order vertex */
    vx__free(deg);
    deg = vx__calloc(w->nv + 1, sizeof(int));
    if (!deg) {
      st = vx__fail(VX_ERR_NOMEM, "out of memory in a topology pass");
      break;
    }
    for (b = 0; b < 2 * w->nb; b++) deg[w->bond_v[b]]++;
    while (v < w->nv && deg[v] < 4) v++;
    if (v == w->nv) break;
    if ((st = vx__try_split(work, (int)v, o, rng, time, log, cnt, &done)) != VX_OK) break;
    if (!done) v++; /* a split vertex may still be high-order: test it again */
  }
  vx__free(deg);
  return st;
}

static vx_status vx__stage_divisions(vx_network **work, size_t ndiv, const vx_topology_options *o,
                                     const vx_random *rng, double time, vx__evbuf *log,
                                     vx_event_counts *cnt)
{
  size_t i;
  vx_status st;
  for (i = 0; i < ndiv; i++) {
    int attempt, ok = 0;
    for (attempt = 0; attempt < VX_DIVISION_ATTEMPTS && !ok; attempt++) {
      double uc = 0, ua = 0, tension = 0; /* set by the draws below */
      size_t c;
      if ((st = vx__random_uniform(rng, "a division", &uc)) != VX_OK ||
          (st = vx__random_uniform(rng, "a division", &ua)) != VX_OK ||
          (st = vx__new_tension(rng, o, &tension)) != VX_OK)
        return st;
      c = (size_t)(uc * (double)(*work)->nc);
      if (c >= (*work)->nc) c = (*work)->nc - 1;
      /* paper App. A: angle uniform in [0, pi) */
      if ((st = vx__attempt(work, VX__OP_DIVIDE, c, ua * vx__pi, tension, time, log, &ok)) !=
          VX_OK)
        return st;
    }
    if (!ok)
      return vx__fail(VX_ERR_TOPOLOGY, "no cell could be divided in %d random attempts",
                      VX_DIVISION_ATTEMPTS);
    cnt->divisions++;
  }
  return VX_OK;
}

/* Anything for a pass to do? (cheap scan before copying the network) */
static int vx__pass_needed(const vx_network *net, const vx_topology_options *o)
{
  size_t c, b;
  int *deg;
  int need = 0;
  if (o->a_min > 0)
    for (c = 0; c < net->nc; c++)
      if (vx_network_cell_area(net, c) < o->a_min) return 1;
  if (o->l_t1 > 0)
    for (b = 0; b < net->nb; b++)
      if (vx__bond_length(net, (int)b) < o->l_t1) return 1;
  deg = vx__calloc(net->nv + 1, sizeof(int));
  if (!deg) return 1; /* let the pass report the memory failure */
  for (b = 0; b < 2 * net->nb; b++) deg[net->bond_v[b]]++;
  for (c = 0; c < net->nv && !need; c++) need = deg[c] >= 4;
  vx__free(deg);
  return need;
}

static void vx__counts_add(vx_event_counts *to, const vx_event_counts *c)
{
  to->t1 += c->t1;
  to->t1_reverted += c->t1_reverted;
  to->extrusions += c->extrusions;
  to->divisions += c->divisions;
  to->merges += c->merges;
  to->splits += c->splits;
}

vx_event_class vx_event_type_class(vx_event_type type)
{
  switch (type) {
  case VX_EVENT_EXTRUSION: return VX_EVENT_CLASS_EXTRUSION;
  case VX_EVENT_DIVISION: return VX_EVENT_CLASS_DIVISION;
  default: return VX_EVENT_CLASS_T1;
  }
}

/* State of one pass: the working copy, the events and counts not yet
 * committed to the caller's network, and the class report. */
typedef struct vx__pass {
  vx_network *net, *work;
  vx__evbuf log;
  vx_event_counts cnt;
  vx_event_counts *counts;
  vx_topology_class_fn on_class;
  void *ctx;
  size_t committed; /* events this pass committed at class ends */
} vx__pass;

/* Make the working copy (once per class after a commit). */
static vx_status vx__pass_work(vx__pass *ps)
{
  return ps->work ? VX_OK : vx__work_clone(ps->net, &ps->work);
}

/* Make the uncommitted events the caller's state: the network, its log and
 * the counts. */
static vx_status vx__pass_commit(vx__pass *ps)
{
  vx_status st;
  if (ps->log.n == 0) {
    vx_network_destroy(ps->work);
    ps->work = NULL;
    return VX_OK;
  }
  st = vx__commit(ps->net, ps->work, ps->log.ev, ps->log.n);
  ps->work = NULL; /* consumed by vx__commit, also on failure */
  if (st != VX_OK) return st;
  ps->committed += ps->log.n;
  ps->log.n = 0;
  if (ps->counts) vx__counts_add(ps->counts, &ps->cnt);
  memset(&ps->cnt, 0, sizeof ps->cnt);
  return VX_OK;
}

/* End of a class: with a class callback, commit the class and report it. */
static vx_status vx__pass_class_end(vx__pass *ps, vx_event_class cls)
{
  size_t n = ps->log.n;
  vx_status st;
  if (!ps->on_class || n == 0) return VX_OK;
  if ((st = vx__pass_commit(ps)) != VX_OK) return st;
  if ((st = ps->on_class(ps->ctx, ps->net, cls, ps->net->log.n_events - n, n)) != VX_OK)
    return vx__fail(st, "vx_topology_pass: the report of event class %d stopped the pass (%s): %s",
                    (int)cls, vx_status_string(st), vx_last_error());
  return VX_OK;
}

/* The classes of a pass in the order the triangulation analyser books them
 * (triangles.md section 9 step 4): extrusions, the T1 class (merges, then
 * splits of every high-order vertex, extrusion vertices included), and the
 * divisions that keep the cell number constant. */
static vx_status vx__pass_run(vx__pass *ps, const vx_topology_options *o, const vx_random *rng,
                              double time)
{
  size_t extruded = 0;
  vx_status st;
  if (o->a_min > 0) {
    if ((st = vx__pass_work(ps)) != VX_OK ||
        (st = vx__stage_extrusions(&ps->work, o, time, &ps->log, &ps->cnt)) != VX_OK)
      return st;
    extruded = ps->cnt.extrusions;
    if ((st = vx__pass_class_end(ps, VX_EVENT_CLASS_EXTRUSION)) != VX_OK) return st;
  }
  if ((st = vx__pass_work(ps)) != VX_OK) return st;
  if (o->l_t1 > 0 && (st = vx__stage_merges(&ps->work, o, time, &ps->log, &ps->cnt)) != VX_OK)
    return st;
  if ((st = vx__stage_splits(&ps->work, o, rng, time, &ps->log, &ps->cnt)) != VX_OK ||
      (st = vx__pass_class_end(ps, VX_EVENT_CLASS_T1)) != VX_OK)
    return st;
  if (o->constant_cell_number && extruded > 0) {
    if ((st = vx__pass_work(ps)) != VX_OK ||
        (st = vx__stage_divisions(&ps->work, extruded, o, rng, time, &ps->log, &ps->cnt)) !=
            VX_OK ||
        (st = vx__pass_class_end(ps, VX_EVENT_CLASS_DIVISION)) != VX_OK)
      return st;
  }
  return VX_OK;
}

static vx_status vx__topology_pass(vx_network *net, const vx_topology_options *opts,
                                   const vx_random *random, double time,
                                   vx_topology_class_fn on_class, void *ctx,
                                   vx_event_counts *counts, int *changed, const char *fn,
                                   int check)
{
  vx_topology_options o;
  vx__pass ps;
  vx_status st;
  int have_uniform = random && random->uniform;
  int have_normal = have_uniform || (random && random->gaussian);
  if (changed) *changed = 0;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "%s: net is NULL", fn);
  if (opts) o = *opts;
  else vx_topology_options_init(&o);
  if (opts && (st = vx__topology_options_validate(opts)) != VX_OK) return st;
  if (!isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: time %g is not finite", fn, time);
  if ((o.delta_lambda > 0 && !have_normal) ||
      (o.constant_cell_number && o.a_min > 0 && !have_uniform))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: random numbers are needed (delta_lambda = %g, constant_cell_number = "
                    "%d, a_min = %g) but the random source has %s",
                    fn, o.delta_lambda, o.constant_cell_number, o.a_min,
                    have_normal ? "no uniform callback" : "no callback");
  if (check && (st = vx__network_check(net)) != VX_OK) return st;
  if (!vx__pass_needed(net, &o)) return VX_OK;
  memset(&ps, 0, sizeof ps);
  ps.net = net;
  ps.counts = counts;
  ps.on_class = on_class;
  ps.ctx = ctx;
  st = vx__pass_run(&ps, &o, random, time);
  if (st == VX_OK) st = vx__pass_commit(&ps);
  vx_network_destroy(ps.work);
  vx__free(ps.log.ev);
  if (changed) *changed = ps.committed > 0;
  return st;
}

vx_status vx_topology_apply(vx_network *net, const vx_topology_options *opts,
                            vx_uniform_fn uniform, void *ctx, double time,
                            vx_event_counts *counts, int *changed)
{
  vx_random r;
  r.uniform = uniform;
  r.gaussian = NULL;
  r.ctx = ctx;
  return vx__topology_pass(net, opts, &r, time, NULL, NULL, counts, changed,
                           "vx_topology_apply", 1);
}

vx_status vx_topology_pass(vx_network *net, const vx_topology_options *opts,
                           const vx_random *random, double time, vx_topology_class_fn on_class,
                           void *ctx, vx_event_counts *counts, int *changed)
{
  return vx__topology_pass(net, opts, random, time, on_class, ctx, counts, changed,
                           "vx_topology_pass", 1);
}

/* ---------------------------------------------------------------------- */
/* Scripted operations                                                     */

vx_status vx_network_t1(vx_network *net, size_t bond, int turn, double length, double time)
{
  vx_network *work = NULL;
  vx_event ev;
  vx_status st;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_t1: net is NULL");
  if (bond >= net->nb)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_t1: bond %zu out of range (%zu bonds)", bond,
                    net->nb);
  if (turn != 1 && turn != -1)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_t1: turn = %d must be +1 or -1", turn);
  if (!isfinite(length) || !(length >= 0) || !isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_t1: length %g must be finite and >= 0, time "
                                        "%g finite",
                    length, time);
  if ((st = vx__work_clone(net, &work)) != VX_OK) return st;
  if ((st = vx__op_t1(work, (int)bond, turn, length, time, &ev)) != VX_OK) {
    vx_network_destroy(work);
    return st;
  }
  return vx__commit(net, work, &ev, 1);
}

vx_status vx_network_set_bond_length(vx_network *net, size_t bond, double length)
{
  vx_network *work = NULL;
  vx_status st;
  double l[2], len, e[2], P[2];
  int m, n, kb[2];
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_set_bond_length: net is NULL");
  if (bond >= net->nb)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_network_set_bond_length: bond %zu out of range (%zu bonds)", bond, net->nb);
  if (!isfinite(length) || !(length >= 0))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_network_set_bond_length: length %g must be finite and >= 0", length);
  m = net->bond_v[2 * bond];
  n = net->bond_v[2 * bond + 1];
  if (m == n)
    return vx__fail(VX_ERR_INVALID_ARG, "bond %zu joins vertex %d to its own periodic image",
                    bond, m);
  vx__bond_vector(net, (int)bond, l);
  len = hypot(l[0], l[1]);
  if (len > 0) {
    e[0] = l[0] / len;
    e[1] = l[1] / len;
  } else {
    /* zero length: the split direction, m taking its other bonds: the bond
     * m -> n points along -(sum of m's unit vectors - sum of n's) */
    size_t b;
    double u[2] = {0, 0}, nu;
    for (b = 0; b < net->nb; b++) {
      double lb[2], eb[2];
      if (b == bond) continue;
      vx__bond_vector(net, (int)b, lb);
      vx__unit(lb, eb);
      if (net->bond_v[2 * b] == m) u[0] += eb[0], u[1] += eb[1];
      if (net->bond_v[2 * b + 1] == m) u[0] -= eb[0], u[1] -= eb[1];
      if (net->bond_v[2 * b] == n) u[0] -= eb[0], u[1] -= eb[1];
      if (net->bond_v[2 * b + 1] == n) u[0] += eb[0], u[1] += eb[1];
    }
    nu = hypot(u[0], u[1]);
    if (!(nu > VX_DIRECTION_EPS))
      return vx__fail(VX_ERR_INVALID_ARG,
                      "bond %zu has zero length and no defined split direction", bond);
    e[0] = -u[0] / nu;
    e[1] = -u[1] / nu;
  }
  if ((st = vx__work_clone(net, &work)) != VX_OK) return st;
  P[0] = net->pos[2 * m] + 0.5 * l[0];
  P[1] = net->pos[2 * m + 1] + 0.5 * l[1];
  kb[0] = net->bond_k[2 * bond];
  kb[1] = net->bond_k[2 * bond + 1];
  vx__vertex_reframe(work, n, kb, -1);
  work->pos[2 * m] = P[0] - 0.5 * length * e[0];
  work->pos[2 * m + 1] = P[1] - 0.5 * length * e[1];
  work->pos[2 * n] = P[0] + 0.5 * length * e[0];
  work->pos[2 * n + 1] = P[1] + 0.5 * length * e[1];
  if ((st = vx__vertex_wrap(work, m)) != VX_OK || (st = vx__vertex_wrap(work, n)) != VX_OK ||
      (st = vx__edit_check(work)) != VX_OK) {
    if (st == VX_ERR_TOPOLOGY)
      vx__fail(VX_ERR_TOPOLOGY, "bond %zu at length %g would invert a cell: %s", bond, length,
               vx_last_error());
    vx_network_destroy(work);
    return st;
  }
  return vx__commit(net, work, NULL, 0);
}

vx_status vx_network_divide(vx_network *net, size_t cell, double angle, double tension,
                            double time)
{
  vx_network *work = NULL;
  vx_event ev;
  vx_status st;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_divide: net is NULL");
  if (cell >= net->nc)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_divide: cell %zu out of range (%zu cells)",
                    cell, net->nc);
  if (!isfinite(angle) || !isfinite(tension) || !isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_network_divide: angle %g, tension %g and time %g must be finite", angle,
                    tension, time);
  if ((st = vx__work_clone(net, &work)) != VX_OK) return st;
  if ((st = vx__op_divide(work, cell, angle, tension, time, &ev)) != VX_OK) {
    vx_network_destroy(work);
    return st;
  }
  return vx__commit(net, work, &ev, 1);
}

vx_status vx_network_extrude(vx_network *net, size_t cell, double time, size_t *vertex)
{
  vx_network *work = NULL;
  vx_event ev;
  vx_status st;
  int v = -1;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_extrude: net is NULL");
  if (cell >= net->nc)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_extrude: cell %zu out of range (%zu cells)",
                    cell, net->nc);
  if (!isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_extrude: time %g is not finite", time);
  if ((st = vx__work_clone(net, &work)) != VX_OK) return st;
  if ((st = vx__op_extrude(work, cell, time, &ev, &v)) != VX_OK) {
    vx_network_destroy(work);
    return st;
  }
  if ((st = vx__commit(net, work, &ev, 1)) != VX_OK) return st;
  if (vertex) *vertex = (size_t)v;
  return VX_OK;
}

/* ---------------------------------------------------------------------- */
/* Accessors                                                               */

size_t vx_network_vertex_degree(const vx_network *net, size_t v)
{
  size_t b, d = 0;
  if (!net || v >= net->nv) return 0;
  for (b = 0; b < 2 * net->nb; b++)
    if (net->bond_v[b] == (int)v) d++;
  return d;
}

size_t vx_network_event_count(const vx_network *net) { return net ? net->log.n_events : 0; }

vx_status vx_network_event(const vx_network *net, size_t i, vx_event *ev)
{
  if (!net || !ev) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_event: NULL argument");
  if (i >= net->log.n_events)
    return vx__fail(VX_ERR_INVALID_ARG, "event %zu out of range (%zu events)", i,
                    net->log.n_events);
  *ev = net->log.events[i];
  return VX_OK;
}

void vx_network_clear_events(vx_network *net)
{
  if (net) net->log.n_events = 0;
}

vx_status vx__topology_pass_trusted(vx_network *net, const vx_topology_options *opts,
                                    const vx_random *random, double time,
                                    vx_topology_class_fn on_class, void *ctx,
                                    vx_event_counts *counts, int *changed)
{
  return vx__topology_pass(net, opts, random, time, on_class, ctx, counts, changed,
                           "vx_topology_pass", 0);
}
