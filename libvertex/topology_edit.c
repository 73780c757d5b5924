/* The mesh edits of the topology module (docs/topology.md): the incidence
 * index and vertex rings, geometry on the periodic box, the elementary
 * edits of the network's arrays, events, and the working copies through
 * which every operation goes (an operation edits a copy, the invariant
 * check validates it, and only then it replaces the caller's network). */
#include "random.h"
#include "topology_edit.h"

#include <math.h>
#include <string.h>

/* ---------------------------------------------------------------------- */
/* Random numbers from the caller's stream                                 */

/* Tension of a new bond, N(lambda0, delta_lambda^2) (paper App. A), from
 * the library's one Gaussian sampler; no random number is used when
 * delta_lambda = 0. */
vx_status vx__new_tension(const vx_random *r, const vx_topology_options *o, double *t)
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


void vx__tindex_free(vx__tindex *ix)
{
  vx__free(ix->edge_cell);
  vx__free(ix->edge_pos);
  vx__free(ix->vert_out);
  vx__free(ix->deg);
  memset(ix, 0, sizeof *ix);
}

vx_status vx__tindex_build(const vx_network *w, vx__tindex *ix)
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

size_t vx__sides(const vx_network *w, int c)
{
  return w->cell_start[c + 1] - w->cell_start[c];
}


vx_status vx__vertex_ring(const vx_network *w, const vx__tindex *ix, int v, vx__ring *r)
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
int vx__ring_rotate(vx__ring *r, int e)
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
int vx__distinct(const int *a, size_t n)
{
  size_t i, j;
  for (i = 0; i < n; i++)
    for (j = i + 1; j < n; j++)
      if (a[i] == a[j]) return 0;
  return 1;
}

/* ---------------------------------------------------------------------- */
/* Geometry on the periodic box                                             */

void vx__hinv(const vx_network *w, double inv[4])
{
  double det = vx__box_area(w);
  inv[0] = w->h[3] / det;
  inv[1] = -w->h[1] / det;
  inv[2] = -w->h[2] / det;
  inv[3] = w->h[0] / det;
}

/* The integer image d with r = R_v + h d, for an unwrapped copy r of v. */
void vx__image_of(const vx_network *w, const double r[2], int v, int d[2])
{
  double inv[4], dx = r[0] - w->pos[2 * v], dy = r[1] - w->pos[2 * v + 1];
  vx__hinv(w, inv);
  d[0] = (int)lround(inv[0] * dx + inv[1] * dy);
  d[1] = (int)lround(inv[2] * dx + inv[3] * dy);
}

/* Wrap vertex v into the box, keeping every unwrapped bond vector: moving
 * R_v by -h f changes the shift of a bond leaving v by -f and of a bond
 * arriving at v by +f (docs/physics.md section 1). */
vx_status vx__vertex_wrap(vx_network *w, int v)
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
void vx__vertex_reframe(vx_network *w, int v, const int d[2], int skip_bond)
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

void vx__unit(const double l[2], double e[2])
{
  double n = hypot(l[0], l[1]);
  e[0] = n > 0 ? l[0] / n : 0;
  e[1] = n > 0 ? l[1] / n : 0;
}

/* Area-weighted centroid and area of an unwrapped polygon (docs/triangles.md
 * section 2.1), relative to its first vertex so that the shoelace sum of a
 * tiny cell far from the origin does not cancel to zero. A cell without
 * positive area gets the mean of its vertices as centroid. */
double vx__centroid(size_t n, const double *xy, double c[2])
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
void vx__wrap_point(const vx_network *w, const double p[2], double out[2])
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
vx_status vx__cell_set_edges(vx_network *w, size_t c, const int *edges, size_t n)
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
vx_status vx__cell_replace_edge(vx_network *w, size_t c, int e, const int *rep, size_t nr)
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
vx_status vx__cell_insert_before(vx_network *w, size_t c, int e_before, int e_new)
{
  int rep[2];
  rep[0] = e_new;
  rep[1] = e_before;
  return vx__cell_replace_edge(w, c, e_before, rep, 2);
}

void vx__cell_remove(vx_network *w, size_t c)
{
  size_t s = w->cell_start[c], n = w->cell_start[c + 1] - s, tot = w->cell_start[w->nc], k;
  memmove(&w->cell_edge[s], &w->cell_edge[s + n], (tot - s - n) * sizeof(int));
  for (k = c; k < w->nc; k++) {
    w->cell_start[k] = w->cell_start[k + 1] - n;
    if (k + 1 < w->nc) vx__fields_copy_item(w, VX__PER_CELL, k, k + 1);
  }
  w->nc--;
}

vx_status vx__cell_append(vx_network *w, const int *edges, size_t n, size_t like, long id)
{
  size_t tot = w->cell_start[w->nc];
  vx_status st = vx__ensure(w, w->nv, w->nb, w->nc + 1, tot + n);
  if (st != VX_OK) return st;
  memcpy(&w->cell_edge[tot], edges, n * sizeof(int));
  vx__fields_copy_item(w, VX__PER_CELL, w->nc, like); /* K, A0, Gamma of cell like */
  w->cid[w->nc] = id;
  w->nc++;
  w->cell_start[w->nc] = tot + n;
  return VX_OK;
}

vx_status vx__vertex_append(vx_network *w, double x, double y, int *out)
{
  vx_status st = vx__ensure(w, w->nv + 1, w->nb, w->nc, w->cell_start[w->nc]);
  if (st != VX_OK) return st;
  vx__fields_clear_item(w, VX__PER_VERTEX, w->nv);
  w->pos[2 * w->nv] = x;
  w->pos[2 * w->nv + 1] = y;
  w->vid[w->nv] = w->next_vertex_id++;
  *out = (int)w->nv++;
  return VX_OK;
}

/* Remove vertex v, which no bond may reference: the last vertex takes its
 * index. */
void vx__vertex_remove(vx_network *w, int v)
{
  int last = (int)w->nv - 1;
  size_t b;
  if (v != last) {
    vx__fields_copy_item(w, VX__PER_VERTEX, (size_t)v, (size_t)last);
    for (b = 0; b < 2 * w->nb; b++)
      if (w->bond_v[b] == last) w->bond_v[b] = v;
  }
  w->nv--;
}

vx_status vx__bond_append(vx_network *w, int m, int n, int kx, int ky, double tension,
                          int *out)
{
  vx_status st = vx__ensure(w, w->nv, w->nb + 1, w->nc, w->cell_start[w->nc]);
  size_t b = w->nb;
  if (st != VX_OK) return st;
  vx__fields_clear_item(w, VX__PER_BOND, b);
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
void vx__bond_remove(vx_network *w, int b)
{
  int last = (int)w->nb - 1;
  size_t p;
  if (b != last) {
    vx__fields_copy_item(w, VX__PER_BOND, (size_t)b, (size_t)last);
    for (p = 0; p < w->cell_start[w->nc]; p++)
      if (VX_EDGE_BOND(w->cell_edge[p]) == last)
        w->cell_edge[p] = VX_EDGE(b, VX_EDGE_REV(w->cell_edge[p]));
  }
  w->nb--;
}

/* ---------------------------------------------------------------------- */
/* Events                                                                  */

void vx__event_init(vx_event *e, vx_event_type type, double time)
{
  memset(e, 0, sizeof *e);
  e->type = type;
  e->time = time;
  e->cells_before[0] = e->cells_before[1] = -1;
  e->cells_after[0] = e->cells_after[1] = -1;
  e->vertices_before[0] = e->vertices_before[1] = -1;
  e->vertices_after[0] = e->vertices_after[1] = -1;
}


vx_status vx__evbuf_push(vx__evbuf *b, const vx_event *e)
{
  if (!VX_RESERVE(b->ev, b->cap, b->n + 1))
    return vx__fail(VX_ERR_NOMEM, "out of memory logging a topology event");
  b->ev[b->n++] = *e;
  return VX_OK;
}

/* ---------------------------------------------------------------------- */
/* Working copies and commit                                               */

/* Copy of net without its events (they are appended to on commit, never
 * copied per operation); the pending merges are copied. */
vx_status vx__work_clone(vx_network *net, vx_network **out)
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
vx_status vx__commit(vx_network *net, vx_network *work, const vx_event *ev, size_t nev)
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
vx_status vx__edit_check(const vx_network *w)
{
  vx_status st = vx__network_check(w);
  if (st == VX_OK || st == VX_ERR_NOMEM) return st;
  return VX_ERR_TOPOLOGY;
}
