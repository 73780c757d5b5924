/* The network state: construction, copies, accessors, affine maps, the
 * hexagonal ground state and the invariant check (docs/physics.md sections 1, 4). */
#include "geometry.h"
#include "network_internal.h"
#include "vertex/topology.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* Relative tolerance of the tiling check sum_a A_a = det h: the sum of
 * N shoelace areas carries a rounding error ~ N eps. */
#define VX_TILING_RTOL 1e-9

void vx_mechanics_init(vx_mechanics *mech)
{
  /* paper Table I (dimensionless units); no active stress by default */
  static const vx_mechanics defaults = {
      .struct_size = sizeof(vx_mechanics), .K = VX_TABLE1_K, .A0 = VX_TABLE1_A0,
      .Gamma = VX_TABLE1_GAMMA, .Lambda0 = VX_TABLE1_LAMBDA0};
  if (vx__struct_init(mech, sizeof *mech)) *mech = defaults;
}

vx_status vx__mechanics_validate(const vx_mechanics *m)
{
  vx_status st = vx__struct_size_check(NULL, "vx_mechanics", m->struct_size,
                                       sizeof(vx_mechanics), 0);
  if (st != VX_OK) return st;
  if (!(m->K >= 0) || !isfinite(m->K))
    return vx__fail(VX_ERR_INVALID_ARG, "mechanics K = %g must be finite and >= 0", m->K);
  if (!(m->A0 > 0) || !isfinite(m->A0))
    return vx__fail(VX_ERR_INVALID_ARG, "mechanics A0 = %g must be finite and > 0", m->A0);
  if (!(m->Gamma >= 0) || !isfinite(m->Gamma))
    return vx__fail(VX_ERR_INVALID_ARG, "mechanics Gamma = %g must be finite and >= 0", m->Gamma);
  if (!isfinite(m->Lambda0))
    return vx__fail(VX_ERR_INVALID_ARG, "mechanics Lambda0 = %g must be finite", m->Lambda0);
  if (!isfinite(m->Sigma_a))
    return vx__fail(VX_ERR_INVALID_ARG, "mechanics Sigma_a = %g must be finite", m->Sigma_a);
  if (!isfinite(m->psi))
    return vx__fail(VX_ERR_INVALID_ARG, "mechanics psi = %g must be finite", m->psi);
  return VX_OK;
}

#define VX__F(kind, field, per, file) \
  {kind, offsetof(struct vx_network, field), sizeof *((struct vx_network *)0)->field, per, file}

const vx__field vx__network_fields[] = {
    VX__F(VX__PER_VERTEX, pos, 2, NULL),
    VX__F(VX__PER_VERTEX, vid, 1, NULL),
    VX__F(VX__PER_BOND, bond_v, 2, NULL),
    VX__F(VX__PER_BOND, bond_k, 2, NULL),
    VX__F(VX__PER_BOND, tension, 1, "bond tension"),
    VX__F(VX__CELL_CSR, cell_start, 1, NULL),
    VX__F(VX__PER_EDGE, cell_edge, 1, NULL),
    VX__F(VX__PER_CELL, cK, 1, "cell K"),
    VX__F(VX__PER_CELL, cA0, 1, "cell A0"),
    VX__F(VX__PER_CELL, cGamma, 1, "cell Gamma"),
    VX__F(VX__PER_CELL, cid, 1, NULL),
};
const size_t vx__network_field_count = sizeof vx__network_fields / sizeof vx__network_fields[0];

#undef VX__F

/* Item `to` of every field of kind k: a copy of item `from`, or zeros
 * when from is (size_t)-1. */
static void vx__fields_item(vx_network *net, vx__field_kind k, size_t to, size_t from)
{
  size_t i;
  for (i = 0; i < vx__network_field_count; i++) {
    const vx__field *f = &vx__network_fields[i];
    size_t n = f->size * f->per;
    char *a = vx__field_data(net, f);
    if (f->kind != k) continue;
    if (from == (size_t)-1) memset(a + to * n, 0, n);
    else memmove(a + to * n, a + from * n, n);
  }
}

void vx__fields_copy_item(vx_network *net, vx__field_kind k, size_t to, size_t from)
{
  vx__fields_item(net, k, to, from);
}

void vx__fields_clear_item(vx_network *net, vx__field_kind k, size_t i)
{
  vx__fields_item(net, k, i, (size_t)-1);
}

/* Items of kind k in net (the CSR has one more entry than cells). */
static size_t vx__field_items(const vx_network *net, vx__field_kind k)
{
  switch (k) {
  case VX__PER_VERTEX: return net->nv;
  case VX__PER_BOND: return net->nb;
  case VX__PER_CELL: return net->nc;
  case VX__CELL_CSR: return net->nc + 1;
  default: return net->cell_start[net->nc];
  }
}

static void vx__network_free_arrays(vx_network *net)
{
  size_t i;
  for (i = 0; i < vx__network_field_count; i++) {
    void **a = (void **)((char *)net + vx__network_fields[i].offset);
    vx__free(*a);
    *a = NULL;
  }
  vx__event_log_free(&net->log);
}

void vx_network_destroy(vx_network *net)
{
  if (!net) return;
  vx__network_free_arrays(net);
  vx__free(net);
}

/* Grow every array of kind k to hold n items (n + 1 for the CSR). */
static int vx__fields_grow(vx_network *net, vx__field_kind k, size_t n)
{
  size_t i;
  for (i = 0; i < vx__network_field_count; i++) {
    const vx__field *f = &vx__network_fields[i];
    size_t m = (f->kind == VX__CELL_CSR ? n + 1 : n) * f->per;
    void **a = (void **)((char *)net + f->offset), *q;
    if (f->kind != k && !(k == VX__PER_CELL && f->kind == VX__CELL_CSR)) continue;
    q = vx__realloc_array(*a, m ? m : 1, f->size);
    if (!q) return 0;
    *a = q;
  }
  return 1;
}

vx_status vx__network_reserve(vx_network *net, size_t nv, size_t nb, size_t nc, size_t ne)
{
  static const vx__field_kind kind[4] = {VX__PER_VERTEX, VX__PER_BOND, VX__PER_CELL, VX__PER_EDGE};
  static const char *const what[4] = {"vertices", "bonds", "cells", "cell edges"};
  size_t need[4], *cap[4];
  int k;
  need[0] = nv, need[1] = nb, need[2] = nc, need[3] = ne;
  cap[0] = &net->cap_v, cap[1] = &net->cap_b, cap[2] = &net->cap_c, cap[3] = &net->cap_e;
  for (k = 0; k < 4; k++) {
    if (need[k] <= *cap[k]) continue;
    if (!vx__fields_grow(net, kind[k], need[k]))
      return vx__fail(VX_ERR_NOMEM, "out of memory growing the network to %zu %s", need[k],
                      what[k]);
    *cap[k] = need[k];
  }
  return VX_OK;
}

vx_status vx__network_alloc(vx_network **out, size_t nv, size_t nb, size_t nc, size_t ne)
{
  vx_network *net = vx__calloc(1, sizeof *net);
  vx_status st;
  *out = NULL;
  if (!net) return vx__fail(VX_ERR_NOMEM, "out of memory allocating a network");
  st = vx__network_reserve(net, nv, nb, nc, ne);
  if (st != VX_OK) {
    vx_network_destroy(net);
    return st;
  }
  net->cell_start[0] = 0;
  vx_mechanics_init(&net->mech);
  *out = net;
  return VX_OK;
}

vx_status vx_network_clone(vx_network **out, const vx_network *net)
{
  vx_network *c;
  vx_status st;
  size_t ne, k;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_clone: out is NULL");
  *out = NULL;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_clone: net is NULL");
  ne = net->cell_start[net->nc];
  st = vx__network_alloc(&c, net->nv, net->nb, net->nc, ne);
  if (st != VX_OK) return st;
  memcpy(c->h, net->h, sizeof c->h);
  c->mech = net->mech;
  c->nv = net->nv;
  c->nb = net->nb;
  c->nc = net->nc;
  for (k = 0; k < vx__network_field_count; k++) {
    const vx__field *f = &vx__network_fields[k];
    size_t n = vx__field_items(net, f->kind) * f->per * f->size;
    if (n) memcpy(vx__field_data(c, f), vx__field_data(net, f), n);
  }
  c->next_cell_id = net->next_cell_id;
  c->next_vertex_id = net->next_vertex_id;
  c->topology_version = net->topology_version;
  if ((st = vx__event_log_copy(&c->log, &net->log)) != VX_OK) {
    vx_network_destroy(c);
    return st;
  }
  *out = c;
  return VX_OK;
}

size_t vx_network_vertex_count(const vx_network *net) { return net ? net->nv : 0; }
size_t vx_network_cell_count(const vx_network *net) { return net ? net->nc : 0; }
size_t vx_network_bond_count(const vx_network *net) { return net ? net->nb : 0; }

void vx_network_box(const vx_network *net, double *lx, double *ly, double *skew)
{
  if (!net) return;
  if (lx) *lx = net->h[0];
  if (ly) *ly = net->h[3];
  if (skew) *skew = net->h[1];
}

void vx_network_box_matrix(const vx_network *net, vx_tensor *h)
{
  if (!net || !h) return;
  h->xx = net->h[0];
  h->xy = net->h[1];
  h->yx = net->h[2];
  h->yy = net->h[3];
}

void vx_network_mechanics(const vx_network *net, vx_mechanics *mech)
{
  if (net && mech) *mech = net->mech;
}

double vx_network_tension(const vx_network *net, size_t b)
{
  if (!net || b >= net->nb) return NAN;
  return net->tension[b];
}

vx_status vx_network_set_tension(vx_network *net, size_t b, double value)
{
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_set_tension: net is NULL");
  if (b >= net->nb)
    return vx__fail(VX_ERR_INVALID_ARG, "bond index %zu out of range (%zu bonds)", b, net->nb);
  if (!isfinite(value))
    return vx__fail(VX_ERR_INVALID_ARG, "tension of bond %zu must be finite, got %g", b, value);
  net->tension[b] = value;
  return VX_OK;
}

vx_status vx_network_set_cell_mechanics(vx_network *net, size_t c, double K, double A0,
                                        double Gamma)
{
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_set_cell_mechanics: net is NULL");
  if (c >= net->nc)
    return vx__fail(VX_ERR_INVALID_ARG, "cell index %zu out of range (%zu cells)", c, net->nc);
  if (!(K >= 0) || !isfinite(K) || !(A0 > 0) || !isfinite(A0) || !(Gamma >= 0) ||
      !isfinite(Gamma))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "cell %zu: need finite K >= 0, A0 > 0, Gamma >= 0; got K = %g, A0 = %g, "
                    "Gamma = %g",
                    c, K, A0, Gamma);
  net->cK[c] = K;
  net->cA0[c] = A0;
  net->cGamma[c] = Gamma;
  return VX_OK;
}

vx_status vx_network_cell_mechanics(const vx_network *net, size_t c, double *K, double *A0,
                                    double *Gamma)
{
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_cell_mechanics: net is NULL");
  if (c >= net->nc)
    return vx__fail(VX_ERR_INVALID_ARG, "cell index %zu out of range (%zu cells)", c, net->nc);
  if (K) *K = net->cK[c];
  if (A0) *A0 = net->cA0[c];
  if (Gamma) *Gamma = net->cGamma[c];
  return VX_OK;
}

void vx_network_get_positions(const vx_network *net, double *xy)
{
  if (!net || !xy) return;
  memcpy(xy, net->pos, 2 * net->nv * sizeof(double));
}

vx_status vx_network_set_positions(vx_network *net, const double *xy)
{
  size_t i;
  if (!net || !xy) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_set_positions: NULL argument");
  for (i = 0; i < 2 * net->nv; i++)
    if (!isfinite(xy[i]))
      return vx__fail(VX_ERR_INVALID_ARG, "position %c of vertex %zu is not finite (%g)",
                      (i & 1) ? 'y' : 'x', i / 2, xy[i]);
  memcpy(net->pos, xy, 2 * net->nv * sizeof(double));
  return vx__wrap_all(net);
}

vx_status vx__wrap_all(vx_network *net)
{
  /* Fractional coordinates u = h^-1 R; shift each vertex by -h floor(u)
   * and compensate in the image shifts of its bonds (docs/physics.md section 1). */
  double det = vx__box_area(net);
  double inv[4] = {net->h[3] / det, -net->h[1] / det, -net->h[2] / det, net->h[0] / det};
  size_t b, v;
  int *d = vx__malloc_array(2 * net->nv, sizeof(int));
  if (!d) return vx__fail(VX_ERR_NOMEM, "out of memory wrapping %zu vertices", net->nv);
  for (v = 0; v < net->nv; v++) {
    double x = net->pos[2 * v], y = net->pos[2 * v + 1];
    double u0 = inv[0] * x + inv[1] * y, u1 = inv[2] * x + inv[3] * y;
    double f0 = floor(u0), f1 = floor(u1);
    /* Positions far outside the box are a caller error caught by the
     * finiteness checks; clamp the integer conversion defensively. */
    if (fabs(f0) > 1e6 || fabs(f1) > 1e6) f0 = f1 = 0;
    d[2 * v] = (int)f0;
    d[2 * v + 1] = (int)f1;
    if (d[2 * v] || d[2 * v + 1]) {
      net->pos[2 * v] = x - net->h[0] * f0 - net->h[1] * f1;
      net->pos[2 * v + 1] = y - net->h[2] * f0 - net->h[3] * f1;
    }
  }
  for (b = 0; b < net->nb; b++) {
    int m = net->bond_v[2 * b], n = net->bond_v[2 * b + 1];
    net->bond_k[2 * b] += d[2 * n] - d[2 * m];
    net->bond_k[2 * b + 1] += d[2 * n + 1] - d[2 * m + 1];
  }
  vx__free(d);
  return VX_OK;
}

/* The walk around cell c from its first vertex: up to cap of its
 * vertices (as int or size_t indices, either may be NULL) and unwrapped
 * positions (may be NULL). Returns the number of sides. */
static size_t vx__cell_walk(const vx_network *net, size_t c, size_t cap, int *vi, size_t *vs,
                            double *xy)
{
  size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s, k;
  double r[2], l[2];
  int v0 = vx__edge_from(net, net->cell_edge[s]);
  r[0] = net->pos[2 * v0];
  r[1] = net->pos[2 * v0 + 1];
  for (k = 0; k < n && k < cap; k++) {
    int e = net->cell_edge[s + k], v = vx__edge_from(net, e);
    if (vi) vi[k] = v;
    if (vs) vs[k] = (size_t)v;
    if (xy) {
      xy[2 * k] = r[0];
      xy[2 * k + 1] = r[1];
    }
    vx__edge_vector(net, e, l);
    r[0] += l[0];
    r[1] += l[1];
  }
  return n;
}

size_t vx__cell_polygon(const vx_network *net, size_t c, int *verts, double *xy)
{
  return vx__cell_walk(net, c, (size_t)-1, verts, NULL, xy);
}

size_t vx__max_sides(const vx_network *net)
{
  size_t c, m = 0;
  for (c = 0; c < net->nc; c++) {
    size_t n = net->cell_start[c + 1] - net->cell_start[c];
    if (n > m) m = n;
  }
  return m;
}

double vx_network_cell_area(const vx_network *net, size_t c)
{
  if (!net || c >= net->nc) return NAN;
  return vx__cell_area(net, c);
}

double vx_network_cell_perimeter(const vx_network *net, size_t c)
{
  double a, p;
  if (!net || c >= net->nc) return NAN;
  vx__cell_area_perimeter(net, c, &a, &p);
  return p;
}

size_t vx_network_cell_sides(const vx_network *net, size_t c)
{
  if (!net || c >= net->nc) return 0;
  return net->cell_start[c + 1] - net->cell_start[c];
}

long vx_network_cell_id(const vx_network *net, size_t c)
{
  if (!net || c >= net->nc) return -1;
  return net->cid[c];
}

long vx_network_vertex_id(const vx_network *net, size_t v)
{
  if (!net || v >= net->nv) return -1;
  return net->vid[v];
}

size_t vx_network_cell_polygon(const vx_network *net, size_t c, size_t cap, size_t *verts,
                               double *xy)
{
  if (!net || c >= net->nc) return 0;
  return vx__cell_walk(net, c, cap, NULL, verts, xy);
}

double vx_network_bond(const vx_network *net, size_t b, size_t *m, size_t *n, int shift[2])
{
  if (!net || b >= net->nb) return NAN;
  if (m) *m = (size_t)net->bond_v[2 * b];
  if (n) *n = (size_t)net->bond_v[2 * b + 1];
  if (shift) {
    shift[0] = net->bond_k[2 * b];
    shift[1] = net->bond_k[2 * b + 1];
  }
  return vx__bond_length(net, b);
}

vx_status vx_network_deform(vx_network *net, const vx_tensor *F)
{
  double f[4], det, h[4], *old = NULL;
  size_t v, c;
  if (!net || !F) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_deform: NULL argument");
  f[0] = F->xx;
  f[1] = F->xy;
  f[2] = F->yx;
  f[3] = F->yy;
  if (!isfinite(f[0]) || !isfinite(f[1]) || !isfinite(f[2]) || !isfinite(f[3]))
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_deform: F has a non-finite entry");
  det = f[0] * f[3] - f[1] * f[2];
  if (!(det > 0))
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_deform: det F = %g must be > 0", det);
  old = vx__malloc_array(2 * net->nv, sizeof(double));
  if (!old) return vx__fail(VX_ERR_NOMEM, "out of memory in vx_network_deform");
  memcpy(old, net->pos, 2 * net->nv * sizeof(double));
  memcpy(h, net->h, sizeof h);
  /* h -> F h, R -> F R: every unwrapped bond vector maps to F l. */
  net->h[0] = f[0] * h[0] + f[1] * h[2];
  net->h[1] = f[0] * h[1] + f[1] * h[3];
  net->h[2] = f[2] * h[0] + f[3] * h[2];
  net->h[3] = f[2] * h[1] + f[3] * h[3];
  for (v = 0; v < net->nv; v++) {
    double x = old[2 * v], y = old[2 * v + 1];
    net->pos[2 * v] = f[0] * x + f[1] * y;
    net->pos[2 * v + 1] = f[2] * x + f[3] * y;
  }
  /* An affine map with det F > 0 cannot invert a cell; the check guards
   * against round-off on nearly degenerate cells. */
  for (c = 0; c < net->nc; c++) {
    double a = vx__cell_area(net, c);
    if (!(a > 0)) {
      memcpy(net->pos, old, 2 * net->nv * sizeof(double));
      memcpy(net->h, h, sizeof h);
      vx__free(old);
      return vx__fail(VX_ERR_TOPOLOGY, "vx_network_deform: cell %zu (id %ld) would get area %g",
                      c, net->cid[c], a);
    }
  }
  vx__free(old);
  return VX_OK;
}

/* ---------------------------------------------------------------------- */
/* Hexagonal ground state (docs/physics.md section 4, paper App. A)            */

/* W per regular hexagon of side a: K/2 (A - A0)^2 + 3 Lambda0 a
 * + Gamma/2 (6 a)^2 with A = (3 sqrt 3 / 2) a^2 (each of the 6 bonds is
 * shared by two cells; the active term vanishes on a regular hexagon). */
static double vx__hex_dW(const vx_mechanics *m, double a)
{
  double A = 1.5 * sqrt(3.0) * a * a;
  return m->K * (A - m->A0) * 3.0 * sqrt(3.0) * a + 3.0 * m->Lambda0 + 36.0 * m->Gamma * a;
}

/* The ground-state side: the largest local minimum of W(a) on (0, a1],
 * where a1 is the side at A = A0 (beyond it dW/da > 0 when Lambda0 >= 0). */
static vx_status vx__hex_ground_side(const vx_mechanics *m, double *side)
{
  const int scan = 4000;
  double a1 = sqrt(2.0 * m->A0 / (3.0 * sqrt(3.0)));
  double hi = a1, lo = 0;
  int i, found = 0;
  if (m->Lambda0 < 0) {
    /* negative tension: W can decrease beyond A0; search further out */
    hi = 4.0 * a1;
    while (vx__hex_dW(m, hi) <= 0 && hi < 1e6 * a1) hi *= 2.0;
    if (vx__hex_dW(m, hi) <= 0)
      return vx__fail(VX_ERR_INVALID_ARG, "no hexagonal ground state: W decreases without bound "
                                          "(Lambda0 = %g, Gamma = %g, K = %g)",
                      m->Lambda0, m->Gamma, m->K);
  }
  /* (with Lambda0 >= 0, dW/da >= 0 at a1; = 0 only for Lambda0 = Gamma = 0,
   * where W = K/2 (A - A0)^2 alone has its degenerate minimum at A = A0:
   * the scan and bisection below find it) */
  for (i = scan - 1; i >= 1; i--) {
    double a = hi * i / scan;
    if (vx__hex_dW(m, a) < 0) {
      lo = a;
      hi = hi * (i + 1) / scan;
      found = 1;
      break;
    }
  }
  if (!found)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "no hexagonal ground state of positive size: dW/da > 0 for all a "
                    "(Lambda0 = %g, Gamma = %g, K = %g, A0 = %g); the network would collapse",
                    m->Lambda0, m->Gamma, m->K, m->A0);
  /* bisection to round-off on the sign change of dW/da */
  for (i = 0; i < 200 && hi - lo > 4e-16 * hi; i++) {
    double mid = 0.5 * (lo + hi);
    if (vx__hex_dW(m, mid) < 0) lo = mid;
    else hi = mid;
  }
  *side = 0.5 * (lo + hi);
  return VX_OK;
}

/* The edge mm -> nn with image shift (sx, sy) of the hexagonal
 * construction, in *edge: the reverse of an existing bond nn -> mm with the
 * opposite shift, or else a new bond of the given tension. adj: the (up to
 * three) bonds at each vertex, -1 where there is none yet. */
static vx_status vx__hex_edge(vx_network *net, int *adj, int mm, int nn, int sx, int sy,
                              double tension, int *edge)
{
  int q, b, qm, qn;
  for (q = 0; q < 3 && adj[3 * mm + q] >= 0; q++) {
    b = adj[3 * mm + q];
    if (net->bond_v[2 * b] == nn && net->bond_v[2 * b + 1] == mm &&
        net->bond_k[2 * b] == -sx && net->bond_k[2 * b + 1] == -sy) {
      *edge = VX_EDGE(b, 1);
      return VX_OK;
    }
  }
  b = (int)net->nb++;
  net->bond_v[2 * b] = mm;
  net->bond_v[2 * b + 1] = nn;
  net->bond_k[2 * b] = sx;
  net->bond_k[2 * b + 1] = sy;
  net->tension[b] = tension;
  for (qm = 0; qm < 3 && adj[3 * mm + qm] >= 0; qm++) {}
  for (qn = 0; qn < 3 && adj[3 * nn + qn] >= 0; qn++) {}
  if (qm == 3 || qn == 3)
    return vx__fail(VX_ERR_TOPOLOGY, "hexagonal construction: vertex of degree > 3");
  adj[3 * mm + qm] = b;
  adj[3 * nn + qn] = b;
  *edge = VX_EDGE(b, 0);
  return VX_OK;
}

vx_status vx_network_create_hexagonal(vx_network **out, int nx, int ny, const vx_mechanics *mech)
{
  /* Integer lattice: x in units of w/2 = (sqrt 3/2) a, y in units of a/2.
   * Cell (i, j) has its centre at (2i + (j & 1) + 1, 3j + 2); its vertices
   * CCW from the top sit at the offsets below; the periods are 2 nx, 3 ny. */
  static const int off[6][2] = {{0, 2}, {-1, 1}, {-1, -1}, {0, -2}, {1, -1}, {1, 1}};
  vx_mechanics m;
  vx_network *net = NULL;
  vx_status st;
  double a = 0;
  int px, py, i, j, k;
  int *vmap = NULL, *adj = NULL;
  size_t nc, nv, nb_cap, c;

  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_create_hexagonal: out is NULL");
  *out = NULL;
  if (mech) m = *mech;
  else vx_mechanics_init(&m);
  if ((st = vx__mechanics_validate(&m)) != VX_OK) return st;
  if (nx < 2 || nx > 4096 || ny < 2 || ny > 4096 || (ny & 1))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "hexagonal network %d x %d: need 2 <= nx <= 4096 and even 2 <= ny <= 4096",
                    nx, ny);
  if ((st = vx__hex_ground_side(&m, &a)) != VX_OK) return st;

  px = 2 * nx;
  py = 3 * ny;
  nc = (size_t)nx * (size_t)ny;
  nv = 2 * nc;
  nb_cap = 3 * nc;
  st = vx__network_alloc(&net, nv, nb_cap, nc, 6 * nc);
  if (st != VX_OK) return st;
  vmap = vx__malloc_array((size_t)px * (size_t)py, sizeof(int));
  adj = vx__malloc_array(3 * nv, sizeof(int)); /* bonds at each vertex */
  if (!vmap || !adj) {
    st = vx__fail(VX_ERR_NOMEM, "out of memory building a %d x %d hexagonal network", nx, ny);
    goto fail;
  }
  for (k = 0; k < px * py; k++) vmap[k] = -1;
  for (k = 0; k < (int)(3 * nv); k++) adj[k] = -1;

  net->mech = m;
  net->h[0] = nx * sqrt(3.0) * a;
  net->h[1] = 0;
  net->h[2] = 0;
  net->h[3] = ny * 1.5 * a;

  c = 0;
  for (j = 0; j < ny; j++) {
    for (i = 0; i < nx; i++, c++) {
      int X[6], Y[6], wx[6], wy[6], v[6];
      int cx = 2 * i + (j & 1) + 1, cy = 3 * j + 2;
      for (k = 0; k < 6; k++) {
        X[k] = cx + off[k][0];
        Y[k] = cy + off[k][1];
        wx[k] = ((X[k] % px) + px) % px;
        wy[k] = ((Y[k] % py) + py) % py;
        if (vmap[wy[k] * px + wx[k]] < 0) {
          size_t nvv = net->nv++;
          vmap[wy[k] * px + wx[k]] = (int)nvv;
          net->pos[2 * nvv] = wx[k] * 0.5 * sqrt(3.0) * a;
          net->pos[2 * nvv + 1] = wy[k] * 0.5 * a;
          net->vid[nvv] = (long)nvv;
        }
        v[k] = vmap[wy[k] * px + wx[k]];
      }
      net->cell_start[c] = 6 * c;
      for (k = 0; k < 6; k++) {
        int kn = (k + 1) % 6;
        /* image shift of the edge v[k] -> v[kn] */
        int sx = ((X[kn] - wx[kn]) - (X[k] - wx[k])) / px;
        int sy = ((Y[kn] - wy[kn]) - (Y[k] - wy[k])) / py;
        st = vx__hex_edge(net, adj, v[k], v[kn], sx, sy, m.Lambda0, &net->cell_edge[6 * c + k]);
        if (st != VX_OK) goto fail;
      }
      net->cK[c] = m.K;
      net->cA0[c] = m.A0;
      net->cGamma[c] = m.Gamma;
      net->cid[c] = (long)c;
    }
  }
  net->nc = nc;
  net->cell_start[nc] = 6 * nc;
  net->next_cell_id = (long)nc;
  net->next_vertex_id = (long)net->nv;
  vx__free(vmap);
  vx__free(adj);
  if ((st = vx__network_check(net)) != VX_OK) {
    vx_network_destroy(net);
    return st;
  }
  *out = net;
  return VX_OK;
fail:
  vx__free(vmap);
  vx__free(adj);
  vx_network_destroy(net);
  return st;
}

/* ---------------------------------------------------------------------- */
/* Invariants (docs/physics.md section 1)                                       */

vx_status vx__network_check(const vx_network *net)
{
  size_t v, b, c, k;
  double total = 0, box = vx__box_area(net);
  unsigned char *use = NULL;
  vx_status st = VX_OK;

  for (k = 0; k < 4; k++)
    if (!isfinite(net->h[k])) return vx__fail(VX_ERR_NUMERIC, "box matrix entry %zu is not finite", k);
  {
    const vx_mechanics *m = &net->mech;
    if (!isfinite(m->K) || !isfinite(m->A0) || !isfinite(m->Gamma) || !isfinite(m->Lambda0) ||
        !isfinite(m->Sigma_a) || !isfinite(m->psi))
      return vx__fail(VX_ERR_NUMERIC, "a mechanical parameter of the network is not finite");
  }
  for (c = 0; c < net->nc; c++)
    if (!isfinite(net->cK[c]) || !isfinite(net->cA0[c]) || !isfinite(net->cGamma[c]))
      return vx__fail(VX_ERR_NUMERIC, "cell %zu (id %ld) has a non-finite K, A0 or Gamma", c,
                      net->cid[c]);
  if (!(box > 0)) return vx__fail(VX_ERR_TOPOLOGY, "box area det h = %g is not positive", box);
  for (v = 0; v < net->nv; v++)
    if (!isfinite(net->pos[2 * v]) || !isfinite(net->pos[2 * v + 1]))
      return vx__fail(VX_ERR_NUMERIC, "vertex %zu (id %ld) has a non-finite position", v,
                      net->vid[v]);
  for (b = 0; b < net->nb; b++) {
    int m = net->bond_v[2 * b], n = net->bond_v[2 * b + 1];
    if (m < 0 || n < 0 || (size_t)m >= net->nv || (size_t)n >= net->nv)
      return vx__fail(VX_ERR_TOPOLOGY, "bond %zu has a vertex index out of range", b);
    if (m == n && net->bond_k[2 * b] == 0 && net->bond_k[2 * b + 1] == 0)
      return vx__fail(VX_ERR_TOPOLOGY, "bond %zu is a loop at vertex %d", b, m);
    if (!isfinite(net->tension[b]))
      return vx__fail(VX_ERR_NUMERIC, "bond %zu has a non-finite tension", b);
  }
  /* Euler characteristic of the torus: V - E + F = 0 */
  if (net->nv + net->nc != net->nb)
    return vx__fail(VX_ERR_TOPOLOGY, "V - E + F = %zu - %zu + %zu != 0 on the torus", net->nv,
                    net->nb, net->nc);
  use = vx__calloc(net->nb ? net->nb : 1, 1);
  if (!use) return vx__fail(VX_ERR_NOMEM, "out of memory checking the network");
  for (c = 0; c < net->nc; c++) {
    size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s;
    int sx = 0, sy = 0;
    double a;
    if (n < 3) {
      st = vx__fail(VX_ERR_TOPOLOGY, "cell %zu (id %ld) has %zu sides", c, net->cid[c], n);
      goto done;
    }
    for (k = 0; k < n; k++) {
      int e = net->cell_edge[s + k], en = net->cell_edge[s + (k + 1) % n];
      int bb = VX_EDGE_BOND(e), sgn = VX_EDGE_REV(e) ? -1 : 1;
      unsigned char bit = VX_EDGE_REV(e) ? 2 : 1;
      if (e < 0 || (size_t)bb >= net->nb) {
        st = vx__fail(VX_ERR_TOPOLOGY, "cell %zu edge %zu: bond index out of range", c, k);
        goto done;
      }
      if (vx__edge_to(net, e) != vx__edge_from(net, en)) {
        st = vx__fail(VX_ERR_TOPOLOGY, "cell %zu (id %ld): edges %zu and %zu do not connect", c,
                      net->cid[c], k, (k + 1) % n);
        goto done;
      }
      if (use[bb] & bit) {
        st = vx__fail(VX_ERR_TOPOLOGY, "bond %d is used twice in the same direction", bb);
        goto done;
      }
      use[bb] |= bit;
      sx += sgn * net->bond_k[2 * bb];
      sy += sgn * net->bond_k[2 * bb + 1];
    }
    if (sx || sy) {
      st = vx__fail(VX_ERR_TOPOLOGY,
                    "cell %zu (id %ld) does not close: its image shifts sum to (%d, %d)", c,
                    net->cid[c], sx, sy);
      goto done;
    }
    a = vx__cell_area(net, c);
    if (!(a > 0)) {
      st = vx__fail(a == a ? VX_ERR_TOPOLOGY : VX_ERR_NUMERIC,
                    "cell %zu (id %ld) has non-positive area %g (inverted or degenerate)", c,
                    net->cid[c], a);
      goto done;
    }
    total += a;
  }
  for (b = 0; b < net->nb; b++)
    if (use[b] != 3) {
      st = vx__fail(VX_ERR_TOPOLOGY, "bond %zu is in %s", b,
                    use[b] == 0 ? "no cell" : "only one cell (needs one in each direction)");
      goto done;
    }
  if (fabs(total - box) > VX_TILING_RTOL * box) {
    st = vx__fail(VX_ERR_TOPOLOGY,
                  "cells do not tile the box: total cell area %.12g != det h = %.12g", total, box);
    goto done;
  }
done:
  vx__free(use);
  return st;
}

vx_status vx_network_check(const vx_network *net)
{
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_check: net is NULL");
  return vx__network_check(net);
}
