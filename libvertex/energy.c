/* Work function, analytic gradient and Hessian, virial stress
 * (docs/physics.md sections 2-3; paper Eqs. 1 and 7). */
#include "energy.h"
#include "geometry.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

double vx__cell_energy(const vx_network *net, size_t c, double *area)
{
  double A, L;
  vx__cell_area_perimeter(net, c, &A, &L);
  if (area) *area = A;
  /* paper Eq. 1: area elasticity and perimeter contractility */
  return 0.5 * net->cK[c] * (A - net->cA0[c]) * (A - net->cA0[c]) +
         0.5 * net->cGamma[c] * L * L;
}

double vx__bond_energy(const vx_network *net, size_t b, double pc, double ps)
{
  double l[2], W, Sa = net->mech.Sigma_a;
  vx__bond_vector(net, (int)b, l);
  /* paper Eq. 1: line tension */
  W = net->tension[b] * sqrt(l[0] * l[0] + l[1] * l[1]);
  /* paper Eq. 7: -(1/2) A Sigma_ij G_ij summed over cells equals
   * -Sigma_a sum_b l^T P l (each bond in two cells) */
  if (Sa != 0) W -= Sa * (pc * (l[0] * l[0] - l[1] * l[1]) + 2.0 * ps * l[0] * l[1]);
  return W;
}

double vx__energy_checked(const vx_network *net, int *positive)
{
  double W = 0, pc, ps, A;
  size_t c, b;
  vx__active_nematic(net, &pc, &ps);
  *positive = 1;
  for (c = 0; c < net->nc; c++) {
    W += vx__cell_energy(net, c, &A);
    if (!(A > 0)) *positive = 0;
  }
  for (b = 0; b < net->nb; b++) W += vx__bond_energy(net, b, pc, ps);
  return W;
}

double vx__energy(const vx_network *net)
{
  double W = 0, pc, ps;
  size_t c, b;
  vx__active_nematic(net, &pc, &ps);
  for (c = 0; c < net->nc; c++) W += vx__cell_energy(net, c, NULL);
  for (b = 0; b < net->nb; b++) W += vx__bond_energy(net, b, pc, ps);
  return W;
}

/* The gradient of one cell's area and perimeter terms with respect to its
 * vertices, in edge order (gc: 2 n values); returns the cell's energy. */
static double vx__cell_gradient(const vx_network *net, size_t c, double *gc)
{
  size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s, k;
  double A, L, cA, cL, lp[2], lk[2], ep[2], lpn, W;
  vx__cell_area_perimeter(net, c, &A, &L);
  W = 0.5 * net->cK[c] * (A - net->cA0[c]) * (A - net->cA0[c]) + 0.5 * net->cGamma[c] * L * L;
  cA = net->cK[c] * (A - net->cA0[c]);
  cL = net->cGamma[c] * L;
  /* dA/dr_k = (1/2) ((l_{k-1} + l_k)_y, -(l_{k-1} + l_k)_x);
   * dL/dr_k = e_{k-1} - e_k */
  vx__edge_vector(net, net->cell_edge[s + n - 1], lp);
  lpn = sqrt(lp[0] * lp[0] + lp[1] * lp[1]);
  ep[0] = lp[0] / lpn;
  ep[1] = lp[1] / lpn;
  for (k = 0; k < n; k++) {
    double ln, ek[2];
    vx__edge_vector(net, net->cell_edge[s + k], lk);
    ln = sqrt(lk[0] * lk[0] + lk[1] * lk[1]);
    ek[0] = lk[0] / ln;
    ek[1] = lk[1] / ln;
    gc[2 * k] = cA * 0.5 * (lp[1] + lk[1]) + cL * (ep[0] - ek[0]);
    gc[2 * k + 1] = -cA * 0.5 * (lp[0] + lk[0]) + cL * (ep[1] - ek[1]);
    lp[0] = lk[0];
    lp[1] = lk[1];
    ep[0] = ek[0];
    ep[1] = ek[1];
  }
  return W;
}

/* The force dW/dl of bond b (paper Eqs. 1, 7: line tension and active
 * stress); its energy returned. */
static double vx__bond_force(const vx_network *net, size_t b, double pc, double ps, double f[2])
{
  double l[2], len, W, Sa = net->mech.Sigma_a;
  vx__bond_vector(net, (int)b, l);
  len = sqrt(l[0] * l[0] + l[1] * l[1]);
  W = net->tension[b] * len;
  f[0] = net->tension[b] * l[0] / len;
  f[1] = net->tension[b] * l[1] / len;
  if (Sa != 0) {
    W -= Sa * (pc * (l[0] * l[0] - l[1] * l[1]) + 2.0 * ps * l[0] * l[1]);
    f[0] -= 2.0 * Sa * (pc * l[0] + ps * l[1]);
    f[1] -= 2.0 * Sa * (ps * l[0] - pc * l[1]);
  }
  return W;
}

double vx__energy_gradient(const vx_network *net, double *g)
{
  double W = 0, pc, ps, gc[2 * VX_EVENT_RING_MAX + 2];
  size_t c, b;
  vx__active_nematic(net, &pc, &ps);
  memset(g, 0, 2 * net->nv * sizeof(double));
  for (c = 0; c < net->nc; c++) {
    size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s, k;
    double *q = n <= VX_EVENT_RING_MAX + 1 ? gc : vx__malloc_array(2 * n, sizeof(double));
    if (!q) { /* a cell with more sides than any split makes: the slow path */
      W = NAN;
      continue;
    }
    W += vx__cell_gradient(net, c, q);
    for (k = 0; k < n; k++) {
      int v = vx__edge_from(net, net->cell_edge[s + k]);
      g[2 * v] += q[2 * k];
      g[2 * v + 1] += q[2 * k + 1];
    }
    if (q != gc) vx__free(q);
  }
  for (b = 0; b < net->nb; b++) {
    int m = net->bond_v[2 * b], n = net->bond_v[2 * b + 1];
    double f[2];
    W += vx__bond_force(net, b, pc, ps, f);
    g[2 * n] += f[0];
    g[2 * n + 1] += f[1];
    g[2 * m] -= f[0];
    g[2 * m + 1] -= f[1];
  }
  return W;
}

void vx__vertex_gradient(const vx_network *net, int v, double g[2])
{
  double pc, ps, gc[2 * VX_EVENT_RING_MAX + 2];
  size_t c, b;
  vx__active_nematic(net, &pc, &ps);
  g[0] = g[1] = 0;
  /* the same terms in the same order as vx__energy_gradient: bitwise its
   * values for this vertex */
  for (c = 0; c < net->nc; c++) {
    size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s, k;
    int has = 0;
    for (k = 0; k < n && !has; k++) has = vx__edge_from(net, net->cell_edge[s + k]) == v;
    if (!has) continue;
    if (n > VX_EVENT_RING_MAX + 1) {
      g[0] = g[1] = NAN; /* more sides than any network here has */
      return;
    }
    vx__cell_gradient(net, c, gc);
    for (k = 0; k < n; k++)
      if (vx__edge_from(net, net->cell_edge[s + k]) == v) {
        g[0] += gc[2 * k];
        g[1] += gc[2 * k + 1];
      }
  }
  for (b = 0; b < net->nb; b++) {
    double f[2];
    int m = net->bond_v[2 * b], n = net->bond_v[2 * b + 1];
    if (m != v && n != v) continue;
    vx__bond_force(net, b, pc, ps, f);
    if (n == v) {
      g[0] += f[0];
      g[1] += f[1];
    }
    if (m == v) {
      g[0] -= f[0];
      g[1] -= f[1];
    }
  }
}

double vx__max_force(size_t nv, const double *g)
{
  double f = 0;
  size_t v;
  for (v = 0; v < nv; v++) {
    double x = g[2 * v] * g[2 * v] + g[2 * v + 1] * g[2 * v + 1];
    if (x > f || x != x) f = x;
  }
  return sqrt(f);
}

/* ---------------------------------------------------------------------- */
/* Sparsity pattern                                                        */

void vx__hessian_pattern_free(vx_hessian_pattern *p)
{
  if (!p) return;
  vx__free(p->colptr);
  vx__free(p->rowind);
  vx__free(p->cell_slot_start);
  vx__free(p->cell_slot);
  vx__free(p->bond_slot);
  vx__free(p->diag_slot);
  vx__free(p->scratch);
  memset(p, 0, sizeof *p);
}


/* Where each vertex occurs: its cells with the position in each (one
 * entry per occurrence; cstart/cell/pos, the cells in index order) and its
 * bond ends (bstart/bend, 2 b + 0 for the start m of bond b, + 1 for n). */
typedef struct vx__incidence {
  size_t *cstart, *bstart; /* nv + 1 */
  int *cell, *pos;         /* cell_start[nc] */
  int *bend;               /* 2 nb */
} vx__incidence;

static void vx__incidence_free(vx__incidence *ic)
{
  vx__free(ic->cstart);
  vx__free(ic->bstart);
  vx__free(ic->cell);
  vx__free(ic->pos);
  vx__free(ic->bend);
}

static vx_status vx__incidence_build(const vx_network *net, vx__incidence *ic)
{
  size_t nv = net->nv, ne = net->cell_start[net->nc], c, k, b;
  size_t *fill = vx__malloc_array(nv + 1, sizeof(size_t));
  memset(ic, 0, sizeof *ic);
  ic->cstart = vx__calloc(nv + 1, sizeof(size_t));
  ic->bstart = vx__calloc(nv + 1, sizeof(size_t));
  ic->cell = vx__malloc_array(ne ? ne : 1, sizeof(int));
  ic->pos = vx__malloc_array(ne ? ne : 1, sizeof(int));
  ic->bend = vx__malloc_array(2 * net->nb + 1, sizeof(int));
  if (!fill || !ic->cstart || !ic->bstart || !ic->cell || !ic->pos || !ic->bend) {
    vx__free(fill);
    vx__incidence_free(ic);
    return vx__fail(VX_ERR_NOMEM, "out of memory building the Hessian pattern (%zu vertices)", nv);
  }
  for (k = 0; k < ne; k++) ic->cstart[vx__edge_from(net, net->cell_edge[k]) + 1]++;
  for (b = 0; b < 2 * net->nb; b++) ic->bstart[net->bond_v[b] + 1]++;
  for (k = 0; k < nv; k++) {
    ic->cstart[k + 1] += ic->cstart[k];
    ic->bstart[k + 1] += ic->bstart[k];
  }
  memcpy(fill, ic->cstart, (nv + 1) * sizeof(size_t));
  for (c = 0; c < net->nc; c++)
    for (k = net->cell_start[c]; k < net->cell_start[c + 1]; k++) {
      size_t at = fill[vx__edge_from(net, net->cell_edge[k])]++;
      ic->cell[at] = (int)c;
      ic->pos[at] = (int)(k - net->cell_start[c]);
    }
  memcpy(fill, ic->bstart, (nv + 1) * sizeof(size_t));
  for (b = 0; b < 2 * net->nb; b++) ic->bend[fill[net->bond_v[b]]++] = (int)b;
  vx__free(fill);
  return VX_OK;
}

/* For every vertex w the vertices u < w that share a cell with it,
 * sorted, one list after the other in list[]; cnt[w] = 1 + their number.
 * Through the incidence and a stamp per vertex (linear in the pattern's
 * size; no global sort); seen: nv ints. */
static void vx__pattern_neighbours(const vx_network *net, const vx__incidence *ic, int *list,
                                   int *cnt, int *seen)
{
  size_t nv = net->nv, k, w, np;
  for (k = 0; k < nv; k++) seen[k] = -1;
  for (w = 0, np = 0; w < nv; w++) {
    size_t first = np, a, b, e;
    for (a = ic->cstart[w]; a < ic->cstart[w + 1]; a++) {
      size_t cc = (size_t)ic->cell[a];
      for (e = net->cell_start[cc]; e < net->cell_start[cc + 1]; e++) {
        int u = vx__edge_from(net, net->cell_edge[e]);
        if ((size_t)u >= w || seen[u] == (int)w) continue;
        seen[u] = (int)w;
        list[np++] = u;
      }
    }
    for (a = first + 1; a < np; a++) { /* insertion sort: ~10 entries */
      int x = list[a];
      for (b = a; b > first && list[b - 1] > x; b--) list[b] = list[b - 1];
      list[b] = x;
    }
    cnt[w] = (int)(np - first) + 1;
  }
}

/* The slots of w's two columns in an m x m block (row-major, -1 where the
 * row dof exceeds the column's: the lower triangle is not stored) whose
 * local vertex j is w: row dof 2u + x of column 2w + y sits at
 * colptr[2w + y] + 2 rank[u] + x, rank[u] the place of u in w's sorted
 * neighbour list (w itself last). vert: the block's local vertices. */
static void vx__column_slots(const vx_hessian_pattern *p, const int *vert, size_t m, size_t j,
                             const int *rank, int *out)
{
  size_t a, y;
  int w = vert[j];
  for (y = 0; y < 2; y++) {
    int col = 2 * w + (int)y, base = p->colptr[col];
    for (a = 0; a < m; a++) {
      int u = vert[a / 2], x = (int)(a & 1);
      out[a * m + 2 * j + y] = 2 * u + x <= col ? base + 2 * rank[u] + x : -1;
    }
  }
}

/* The slots of the diagonal, of each cell's dense block (local dof
 * a = 2 i + x, row-major (2n)^2) and of each bond's 4 x 4 block in the
 * pattern p (its colptr and rowind complete, rows sorted in each column),
 * column by column: each vertex's columns once, for every cell and bond
 * at it. rank: nv ints of -1 (left so); verts: room for max_sides. */
static void vx__pattern_slots(const vx_network *net, const vx__incidence *ic, const int *list,
                              const int *cnt, vx_hessian_pattern *p, int *rank, int *verts)
{
  size_t nv = net->nv, c, k, w, off = 0, first = 0;
  /* the diagonal is the last (largest) row of its upper column */
  for (k = 0; k < 2 * nv; k++) p->diag_slot[k] = p->colptr[k + 1] - 1;
  for (c = 0; c < net->nc; c++) {
    size_t n = net->cell_start[c + 1] - net->cell_start[c];
    p->cell_slot_start[c] = off;
    off += 4 * n * n;
  }
  p->cell_slot_start[net->nc] = off;
  for (w = 0; w < nv; w++) {
    int t;
    for (t = 0; t + 1 < cnt[w]; t++) rank[list[first + (size_t)t]] = t;
    rank[w] = cnt[w] - 1;
    for (k = ic->cstart[w]; k < ic->cstart[w + 1]; k++) {
      size_t cc = (size_t)ic->cell[k], n = vx__cell_polygon(net, cc, verts, NULL);
      vx__column_slots(p, verts, 2 * n, (size_t)ic->pos[k], rank,
                       p->cell_slot + p->cell_slot_start[cc]);
    }
    for (k = ic->bstart[w]; k < ic->bstart[w + 1]; k++) {
      int e = ic->bend[k], b = e / 2;
      vx__column_slots(p, net->bond_v + 2 * b, 4, (size_t)(e & 1), rank, p->bond_slot + 16 * b);
    }
    for (t = 0; t + 1 < cnt[w]; t++) rank[list[first + (size_t)t]] = -1;
    rank[w] = -1;
    first += (size_t)(cnt[w] - 1);
  }
}

/* (Re)size the pattern array ptr to n elements (at least 1), keeping the
 * memory of the last build (large arrays would otherwise be mapped and
 * faulted in anew after every topology change): 1, or 0 if out of memory
 * (ptr then unchanged). q: a void * of the caller. */
#define VX__PATTERN_ARRAY(ptr, n, q)                                             \
  (((q) = vx__realloc_array((ptr), (n) > 0 ? (n) : 1, sizeof *(ptr))) != NULL ? ((ptr) = (q), 1) \
                                                                          : 0)

vx_status vx__hessian_pattern_build(const vx_network *net, vx_hessian_pattern *p)
{
  size_t nv = net->nv, npairs = 0, c, k, nslots = 0;
  int *pairs = NULL, *verts = NULL, *cnt = NULL, *rank = NULL;
  void *q;
  vx__incidence ic;
  vx_status st;

  p->nv = nv;
  p->nc = net->nc;
  p->nb = net->nb;
  p->ndof = 2 * nv;
  p->max_sides = vx__max_sides(net);
  for (c = 0; c < net->nc; c++) {
    size_t n = net->cell_start[c + 1] - net->cell_start[c];
    npairs += n * (n + 1) / 2;
    nslots += 4 * n * n;
  }
  if ((st = vx__incidence_build(net, &ic)) != VX_OK) {
    vx__hessian_pattern_free(p);
    return st;
  }
  pairs = vx__malloc_array(npairs + nv, sizeof(int));
  verts = vx__malloc_array(p->max_sides ? p->max_sides : 1, sizeof(int));
  cnt = vx__calloc(nv + 1, sizeof(int));
  rank = vx__malloc_array(nv + 1, sizeof(int));
  if (!pairs || !verts || !cnt || !rank || !VX__PATTERN_ARRAY(p->colptr, 2 * nv + 1, q) ||
      !VX__PATTERN_ARRAY(p->cell_slot_start, net->nc + 1, q) ||
      !VX__PATTERN_ARRAY(p->cell_slot, nslots, q) ||
      !VX__PATTERN_ARRAY(p->bond_slot, 16 * net->nb, q) ||
      !VX__PATTERN_ARRAY(p->diag_slot, 2 * nv, q) ||
      !VX__PATTERN_ARRAY(p->scratch, 4 * p->max_sides * p->max_sides + 8 * p->max_sides + 1, q)) {
    st = vx__fail(VX_ERR_NOMEM, "out of memory building the Hessian pattern (%zu vertices)", nv);
    goto done;
  }
  /* for every vertex w the vertices u < w that share a cell with it
   * (npairs + nv >= their number) */
  vx__pattern_neighbours(net, &ic, pairs, cnt, rank);
  /* column 2w has 2 (cnt - 1) + 1 rows, column 2w+1 has 2 (cnt - 1) + 2 */
  p->colptr[0] = 0;
  for (k = 0; k < nv; k++) {
    p->colptr[2 * k + 1] = p->colptr[2 * k] + 2 * (cnt[k] - 1) + 1;
    p->colptr[2 * k + 2] = p->colptr[2 * k + 1] + 2 * (cnt[k] - 1) + 2;
  }
  p->nnz = (size_t)p->colptr[2 * nv];
  if (!VX__PATTERN_ARRAY(p->rowind, p->nnz, q)) {
    st = vx__fail(VX_ERR_NOMEM, "out of memory for %zu Hessian entries", p->nnz);
    goto done;
  }
  {
    const int *list = pairs;
    size_t w, t = 0;
    for (w = 0; w < nv; w++) {
      int c0 = p->colptr[2 * w], c1 = p->colptr[2 * w + 1], j;
      for (j = 1; j < cnt[w]; j++, t++) {
        int u = list[t];
        p->rowind[c0++] = 2 * u;
        p->rowind[c0++] = 2 * u + 1;
        p->rowind[c1++] = 2 * u;
        p->rowind[c1++] = 2 * u + 1;
      }
      p->rowind[c0++] = (int)(2 * w);
      p->rowind[c1++] = (int)(2 * w);
      p->rowind[c1++] = (int)(2 * w + 1);
    }
  }
  for (k = 0; k < nv; k++) rank[k] = -1;
  vx__pattern_slots(net, &ic, pairs, cnt, p, rank, verts);
  p->topology_version = net->topology_version;
  p->owner = net;
done:
  vx__incidence_free(&ic);
  vx__free(pairs);
  vx__free(verts);
  vx__free(cnt);
  vx__free(rank);
  if (st != VX_OK) vx__hessian_pattern_free(p);
  return st;
}

/* ---------------------------------------------------------------------- */
/* Hessian assembly                                                        */

double vx__cell_block(const vx_network *net, size_t c, int gauss_newton, double *blk,
                      double *grad, double *dA)
{
  size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s, k, a, bb, N = 2 * n;
  double A, L, K = net->cK[c], Gm = net->cGamma[c], cA, cL, lp[2], lk[2], ep[2], lpn, W;
  double *dL = dA + N;
  vx__cell_area_perimeter(net, c, &A, &L);
  /* paper Eq. 1: area elasticity and perimeter contractility */
  W = 0.5 * K * (A - net->cA0[c]) * (A - net->cA0[c]) + 0.5 * Gm * L * L;
  cA = K * (A - net->cA0[c]);
  cL = Gm * L;
  memset(blk, 0, N * N * sizeof(double));
  vx__edge_vector(net, net->cell_edge[s + n - 1], lp);
  lpn = sqrt(lp[0] * lp[0] + lp[1] * lp[1]);
  ep[0] = lp[0] / lpn;
  ep[1] = lp[1] / lpn;
  for (k = 0; k < n; k++) {
    int e = net->cell_edge[s + k];
    size_t kn = (k + 1 == n) ? 0 : k + 1;
    double ln, ek[2], M[3];
    vx__edge_vector(net, e, lk);
    ln = sqrt(lk[0] * lk[0] + lk[1] * lk[1]);
    ek[0] = lk[0] / ln;
    ek[1] = lk[1] / ln;
    dA[2 * k] = 0.5 * (lp[1] + lk[1]);
    dA[2 * k + 1] = -0.5 * (lp[0] + lk[0]);
    dL[2 * k] = ep[0] - ek[0];
    dL[2 * k + 1] = ep[1] - ek[1];
    /* second derivative of the perimeter: (I - e e^T)/l on edge k */
    M[0] = (1 - ek[0] * ek[0]) / ln;
    M[1] = -ek[0] * ek[1] / ln;
    M[2] = (1 - ek[1] * ek[1]) / ln;
    {
      size_t r0 = 2 * k, r1 = 2 * kn;
      double f = cL; /* Gamma L d2L (PSD for L > 0: kept in Gauss-Newton) */
      blk[r0 * N + r0] += f * M[0];
      blk[r0 * N + r0 + 1] += f * M[1];
      blk[(r0 + 1) * N + r0] += f * M[1];
      blk[(r0 + 1) * N + r0 + 1] += f * M[2];
      blk[r1 * N + r1] += f * M[0];
      blk[r1 * N + r1 + 1] += f * M[1];
      blk[(r1 + 1) * N + r1] += f * M[1];
      blk[(r1 + 1) * N + r1 + 1] += f * M[2];
      blk[r0 * N + r1] -= f * M[0];
      blk[r0 * N + r1 + 1] -= f * M[1];
      blk[(r0 + 1) * N + r1] -= f * M[1];
      blk[(r0 + 1) * N + r1 + 1] -= f * M[2];
      blk[r1 * N + r0] -= f * M[0];
      blk[r1 * N + r0 + 1] -= f * M[1];
      blk[(r1 + 1) * N + r0] -= f * M[1];
      blk[(r1 + 1) * N + r0 + 1] -= f * M[2];
      if (!gauss_newton) {
        /* K (A - A0) d2A: d2A/dx_k dy_{k+1} = +1/2, d2A/dy_k dx_{k+1} = -1/2 */
        double h = 0.5 * cA;
        blk[r0 * N + r1 + 1] += h;
        blk[(r1 + 1) * N + r0] += h;
        blk[(r0 + 1) * N + r1] -= h;
        blk[r1 * N + r0 + 1] -= h;
      }
    }
    lp[0] = lk[0];
    lp[1] = lk[1];
    ep[0] = ek[0];
    ep[1] = ek[1];
  }
  /* the Gauss-Newton parts K dA dA^T + Gamma dL dL^T */
  for (a = 0; a < N; a++) {
    grad[a] = cA * dA[a] + cL * dL[a];
    for (bb = 0; bb < N; bb++) blk[a * N + bb] += K * dA[a] * dA[bb] + Gm * dL[a] * dL[bb];
  }
  return W;
}

double vx__bond_block(const vx_network *net, size_t b, double pc, double ps, int gauss_newton,
                      double f[2], double Hb[4])
{
  double l[2], len, lam = net->tension[b], e0, e1, W, Sa = net->mech.Sigma_a;
  vx__bond_vector(net, (int)b, l);
  len = sqrt(l[0] * l[0] + l[1] * l[1]);
  e0 = l[0] / len;
  e1 = l[1] / len;
  /* paper Eq. 1: line tension */
  W = lam * len;
  f[0] = lam * e0;
  f[1] = lam * e1;
  /* Lambda d2l = Lambda (I - e e^T)/l */
  {
    double lh = (gauss_newton && lam < 0) ? 0 : lam / len;
    Hb[0] = lh * (1 - e0 * e0);
    Hb[1] = Hb[2] = -lh * e0 * e1;
    Hb[3] = lh * (1 - e1 * e1);
  }
  if (Sa != 0) {
    /* paper Eq. 7: -Sigma_a l^T P l per bond (each bond in two cells) */
    W -= Sa * (pc * (l[0] * l[0] - l[1] * l[1]) + 2.0 * ps * l[0] * l[1]);
    f[0] -= 2.0 * Sa * (pc * l[0] + ps * l[1]);
    f[1] -= 2.0 * Sa * (ps * l[0] - pc * l[1]);
    if (!gauss_newton) {
      /* d2/dl2 of -Sa l^T P l = -2 Sa P */
      Hb[0] -= 2.0 * Sa * pc;
      Hb[1] -= 2.0 * Sa * ps;
      Hb[2] -= 2.0 * Sa * ps;
      Hb[3] += 2.0 * Sa * pc;
    }
  }
  return W;
}

/* Unit nematic of the active stress, P = [[cos 2psi, sin 2psi],
 * [sin 2psi, -cos 2psi]] (paper Eq. 7). */
void vx__active_nematic(const vx_network *net, double *pc, double *ps)
{
  *pc = cos(2.0 * net->mech.psi);
  *ps = sin(2.0 * net->mech.psi);
}

double vx__hessian_assemble(const vx_network *net, vx_hessian_pattern *p, double *values,
                            double *g, int gauss_newton)
{
  double W = 0, pc, ps;
  size_t c, b;
  double *blk = p->scratch;
  vx__active_nematic(net, &pc, &ps);
  memset(values, 0, p->nnz * sizeof(double));
  memset(g, 0, 2 * net->nv * sizeof(double));
  for (c = 0; c < net->nc; c++) {
    size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s, a, bb, N = 2 * n;
    const int *slot = p->cell_slot + p->cell_slot_start[c];
    double *grad = blk + N * N, *dA = grad + N;
    W += vx__cell_block(net, c, gauss_newton, blk, grad, dA);
    for (a = 0; a < N; a++) {
      int v = vx__edge_from(net, net->cell_edge[s + a / 2]);
      g[2 * v + (a & 1)] += grad[a];
      for (bb = 0; bb < N; bb++) {
        int sl = slot[a * N + bb];
        if (sl >= 0) values[sl] += blk[a * N + bb];
      }
    }
  }
  for (b = 0; b < net->nb; b++) {
    int m = net->bond_v[2 * b], n = net->bond_v[2 * b + 1], a, bb;
    double f[2], Hb[4], loc[4][4];
    const int *slot = p->bond_slot + 16 * b;
    W += vx__bond_block(net, b, pc, ps, gauss_newton, f, Hb);
    g[2 * n] += f[0];
    g[2 * n + 1] += f[1];
    g[2 * m] -= f[0];
    g[2 * m + 1] -= f[1];
    for (a = 0; a < 2; a++)
      for (bb = 0; bb < 2; bb++) {
        loc[a][bb] = Hb[2 * a + bb];
        loc[2 + a][2 + bb] = Hb[2 * a + bb];
        loc[a][2 + bb] = -Hb[2 * a + bb];
        loc[2 + a][bb] = -Hb[2 * a + bb];
      }
    for (a = 0; a < 4; a++)
      for (bb = 0; bb < 4; bb++)
        if (slot[4 * a + bb] >= 0) values[slot[4 * a + bb]] += loc[a][bb];
  }
  return W;
}

/* ---------------------------------------------------------------------- */
/* Stress                                                                  */

void vx__stress(const vx_network *net, double s[4])
{
  /* Sigma_ij = (1/A_box) dW/dF_ij at F = I for l -> F l (docs/physics.md section 3):
   * sum_a K_a (A_a - A0_a) A_a delta_ij + sum_b T_b l_i l_j / l
   * - 2 Sigma_a sum_b (P l)_i l_j, with T_b = Lambda_b + Gamma (L_a + L_b). */
  double pc, ps, Sa = net->mech.Sigma_a, iso = 0;
  size_t c, b, k;
  vx__active_nematic(net, &pc, &ps);
  s[0] = s[1] = s[2] = s[3] = 0;
  for (c = 0; c < net->nc; c++) {
    size_t st = net->cell_start[c], n = net->cell_start[c + 1] - st;
    double A, L;
    vx__cell_area_perimeter(net, c, &A, &L);
    iso += net->cK[c] * (A - net->cA0[c]) * A;
    /* perimeter term: Gamma_a L_a sum_{edges of a} l_i l_j / l */
    for (k = 0; k < n; k++) {
      double l[2], len, f;
      vx__edge_vector(net, net->cell_edge[st + k], l);
      len = sqrt(l[0] * l[0] + l[1] * l[1]);
      f = net->cGamma[c] * L / len;
      s[0] += f * l[0] * l[0];
      s[1] += f * l[0] * l[1];
      s[2] += f * l[1] * l[0];
      s[3] += f * l[1] * l[1];
    }
  }
  for (b = 0; b < net->nb; b++) {
    double l[2], len, f, Pl0, Pl1;
    vx__bond_vector(net, (int)b, l);
    len = sqrt(l[0] * l[0] + l[1] * l[1]);
    f = net->tension[b] / len;
    s[0] += f * l[0] * l[0];
    s[1] += f * l[0] * l[1];
    s[2] += f * l[1] * l[0];
    s[3] += f * l[1] * l[1];
    if (Sa != 0) {
      Pl0 = pc * l[0] + ps * l[1];
      Pl1 = ps * l[0] - pc * l[1];
      s[0] -= 2.0 * Sa * Pl0 * l[0];
      s[1] -= 2.0 * Sa * Pl0 * l[1];
      s[2] -= 2.0 * Sa * Pl1 * l[0];
      s[3] -= 2.0 * Sa * Pl1 * l[1];
    }
  }
  s[0] += iso;
  s[3] += iso;
  {
    double Abox = vx__box_area(net);
    for (k = 0; k < 4; k++) s[k] /= Abox;
  }
}

/* ---------------------------------------------------------------------- */
/* Public wrappers                                                         */

double vx_network_energy(const vx_network *net)
{
  if (!net) return NAN;
  return vx__energy(net);
}

vx_status vx_network_gradient(const vx_network *net, double *grad)
{
  if (!net || !grad) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_gradient: NULL argument");
  vx__energy_gradient(net, grad);
  return VX_OK;
}

double vx_network_max_force(const vx_network *net)
{
  double *g, f;
  if (!net) return NAN;
  g = vx__malloc_array(2 * net->nv, sizeof(double));
  if (!g) return NAN;
  vx__energy_gradient(net, g);
  f = vx__max_force(net->nv, g);
  vx__free(g);
  return f;
}

vx_status vx_network_stress(const vx_network *net, vx_tensor *stress)
{
  double s[4];
  if (!net || !stress) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_stress: NULL argument");
  vx__stress(net, s);
  stress->xx = s[0];
  stress->xy = s[1];
  stress->yx = s[2];
  stress->yy = s[3];
  return VX_OK;
}

vx_status vx_network_shear_stress(const vx_network *net, vx_nematic *shear)
{
  double s[4];
  if (!net || !shear)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_shear_stress: NULL argument");
  vx__stress(net, s);
  /* docs/physics.md section 3: Sigma~xx = (Sxx - Syy)/2, Sigma~xy symmetric part */
  shear->xx = 0.5 * (s[0] - s[3]);
  shear->xy = 0.5 * (s[1] + s[2]);
  return VX_OK;
}
