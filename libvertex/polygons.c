/* A network from polygons: vertex positions, cells as counter-clockwise
 * vertex-index lists and the periodic box (docs/polygons-vtk.md). Bonds,
 * image shifts and neighbour relations are derived; every way the input
 * can fail to tile the torus is named. Nothing is allocated for the caller
 * until every check has passed. */
#include "network_internal.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* An edge given without an image shift must span less than this fraction
 * of the box along each lattice vector: at 1/2 the minimum image is
 * ambiguous, and round-off must not decide it. */
#define VX_POLY_MAX_SPAN 0.4999
/* Vertices further than this many box lengths from the box are refused
 * (their lattice offsets must fit an int with room for the shifts). */
#define VX_POLY_MAX_OFFSET 1e6
/* Largest explicit image shift (as in the file format). */
#define VX_POLY_MAX_SHIFT 1000000
/* Tiling: sum of cell areas = det h to this relative tolerance (as
 * vx_network_check: N shoelace sums carry ~N eps). */
#define VX_POLY_TILING_RTOL 1e-9
/* Default and largest merge tolerance, relative to the mean cell diameter
 * sqrt(det h / n_cells). */
#define VX_POLY_DEFAULT_MERGE 1e-9
#define VX_POLY_MAX_MERGE 1e-2
/* Largest number of merge buckets per lattice direction. */
#define VX_POLY_MAX_BUCKETS 65536

#define VX_PI 3.14159265358979323846

void vx_polygon_options_init(vx_polygon_options *opts)
{
  if (!vx__struct_init(opts, sizeof *opts)) return;
  opts->merge_tolerance = VX_POLY_DEFAULT_MERGE;
}

/* Everything the checks compute, freed in one place. */
typedef struct {
  /* input */
  size_t nv_in, nc, ne;
  const double *xy;
  const size_t *start, *cv;
  const vx_polygon_options *o;
  double h[4], hinv[4];
  /* per input vertex */
  double *u;    /* 2 nv_in: lattice coordinates h^-1 R */
  size_t *rep;  /* nv_in: network vertex of each input vertex */
  int *j;       /* 2 nv_in: lattice offset of the input vertex from its representative */
  /* per network vertex */
  size_t nv;
  size_t *in_of; /* nv: input index of the representative (= vertex id) */
  /* per edge */
  int *k;        /* 2 ne: image shift w.r.t. the representatives' input positions */
  double *l;     /* 2 ne: edge vectors */
  size_t *cell;  /* ne: cell of each edge */
  size_t *partner; /* ne: the other edge of the bond */
  size_t nb;
} vx__poly;

static void vx__poly_free(vx__poly *p)
{
  vx__free(p->u);
  vx__free(p->rep);
  vx__free(p->j);
  vx__free(p->in_of);
  vx__free(p->k);
  vx__free(p->l);
  vx__free(p->cell);
  vx__free(p->partner);
}

/* Network vertex at the start and at the end of edge e. */
static size_t vx__poly_from(const vx__poly *p, size_t e) { return p->rep[p->cv[e]]; }
static size_t vx__poly_to(const vx__poly *p, size_t e)
{
  size_t c = p->cell[e];
  size_t next = e + 1 == p->start[c + 1] ? p->start[c] : e + 1;
  return p->rep[p->cv[next]];
}
/* Position of edge e within its cell. */
static size_t vx__poly_pos(const vx__poly *p, size_t e) { return e - p->start[p->cell[e]]; }
/* Input index of network vertex v, for messages in the caller's numbering. */
static long vx__poly_vid(const vx__poly *p, size_t v) { return (long)p->in_of[v]; }

/* ---------------------------------------------------------------------- */
/* A. arguments, box, offsets, mechanics                                   */

static vx_status vx__poly_args(vx__poly *p, const vx_tensor *box, const vx_mechanics *m)
{
  const vx_polygon_options *o = p->o;
  size_t c;
  vx_status st;
  if (!p->xy || !p->start || !p->cv || !box)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_create_polygons: %s is NULL",
                    !p->xy ? "xy" : !p->start ? "cell_start" : !p->cv ? "cell_vertices" : "box");
  if (p->nv_in == 0 || p->nv_in > INT_MAX / 2)
    return vx__fail(VX_ERR_INVALID_ARG, "n_vertices = %zu must be in [1, %d]", p->nv_in,
                    INT_MAX / 2);
  if (p->nc == 0 || p->nc > INT_MAX / 2)
    return vx__fail(VX_ERR_INVALID_ARG, "n_cells = %zu must be in [1, %d]", p->nc, INT_MAX / 2);
  if (!isfinite(box->xx) || !isfinite(box->xy) || !isfinite(box->yx) || !isfinite(box->yy))
    return vx__fail(VX_ERR_INVALID_ARG, "box h = [[%g, %g], [%g, %g]] has a non-finite entry",
                    box->xx, box->xy, box->yx, box->yy);
  if (box->yx != 0)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "box h_yx = %g must be 0 (h = [[Lx, skew], [0, Ly]]; rotate the input)",
                    box->yx);
  if (!(box->xx > 0) || !(box->yy > 0))
    return vx__fail(VX_ERR_INVALID_ARG, "box Lx = %g and Ly = %g must be > 0", box->xx,
                    box->yy);
  if (p->start[0] != 0)
    return vx__fail(VX_ERR_INVALID_ARG, "cell_start[0] = %zu must be 0", p->start[0]);
  for (c = 0; c < p->nc; c++) {
    size_t n;
    if (p->start[c + 1] < p->start[c])
      return vx__fail(VX_ERR_INVALID_ARG, "cell_start decreases at cell %zu (%zu then %zu)", c,
                      p->start[c], p->start[c + 1]);
    if (p->start[c + 1] > (size_t)INT_MAX / 2)
      return vx__fail(VX_ERR_INVALID_ARG, "cell_start[%zu] = %zu: more than %d edges", c + 1,
                      p->start[c + 1], INT_MAX / 2);
    n = p->start[c + 1] - p->start[c];
    if (n == 0) return vx__fail(VX_ERR_INVALID_ARG, "cell %zu is empty (no vertex)", c);
    if (n < 3)
      return vx__fail(VX_ERR_INVALID_ARG, "cell %zu has %zu vertices (at least 3)", c, n);
  }
  if ((st = vx__mechanics_validate(m)) != VX_OK) return st;
  if ((st = vx__struct_size_check(NULL, "vx_polygon_options", o->struct_size,
                                   sizeof(vx_polygon_options), 1)) != VX_OK)
    return st;
  if (!(o->merge_tolerance >= 0) || !(o->merge_tolerance <= VX_POLY_MAX_MERGE))
    return vx__fail(VX_ERR_INVALID_ARG, "merge_tolerance = %g must be in [0, %g]",
                    o->merge_tolerance, VX_POLY_MAX_MERGE);
  for (c = 0; c < p->nc; c++) {
    double K = o->cell_K ? o->cell_K[c] : m->K, A0 = o->cell_A0 ? o->cell_A0[c] : m->A0;
    double G = o->cell_Gamma ? o->cell_Gamma[c] : m->Gamma;
    if (!(K >= 0) || !isfinite(K) || !(A0 > 0) || !isfinite(A0) || !(G >= 0) || !isfinite(G))
      return vx__fail(VX_ERR_INVALID_ARG,
                      "cell %zu: need finite K >= 0, A0 > 0, Gamma >= 0; got K = %g, A0 = %g, "
                      "Gamma = %g",
                      c, K, A0, G);
  }
  return VX_OK;
}

/* B. coordinates; C. indices, per-edge tensions and shifts (the offsets
 * were checked before the per-edge arrays were allocated). */
static vx_status vx__poly_arrays(vx__poly *p)
{
  size_t v, c, e;
  double det = p->h[0] * p->h[3];
  p->hinv[0] = 1 / p->h[0];
  p->hinv[1] = -p->h[1] / det;
  p->hinv[2] = 0;
  p->hinv[3] = 1 / p->h[3];
  for (v = 0; v < p->nv_in; v++) {
    double x = p->xy[2 * v], y = p->xy[2 * v + 1];
    if (!isfinite(x) || !isfinite(y))
      return vx__fail(VX_ERR_INVALID_ARG, "vertex %zu has a non-finite coordinate (%g, %g)", v,
                      x, y);
    p->u[2 * v] = p->hinv[0] * x + p->hinv[1] * y;
    p->u[2 * v + 1] = p->hinv[3] * y;
    if (fabs(p->u[2 * v]) > VX_POLY_MAX_OFFSET || fabs(p->u[2 * v + 1]) > VX_POLY_MAX_OFFSET)
      return vx__fail(VX_ERR_INVALID_ARG,
                      "vertex %zu at (%g, %g) is more than %g box lengths from the box", v, x, y,
                      VX_POLY_MAX_OFFSET);
  }
  for (c = 0; c < p->nc; c++) {
    for (e = p->start[c]; e < p->start[c + 1]; e++) {
      if (p->cv[e] >= p->nv_in)
        return vx__fail(VX_ERR_INVALID_ARG,
                        "cell %zu vertex %zu: index %zu out of range (%zu vertices)", c,
                        e - p->start[c], p->cv[e], p->nv_in);
      p->cell[e] = c;
    }
  }
  for (e = 0; e < p->ne; e++) {
    if (p->o->tension && !isfinite(p->o->tension[e]))
      return vx__fail(VX_ERR_INVALID_ARG, "tension of cell %zu edge %zu is not finite (%g)",
                      p->cell[e], vx__poly_pos(p, e), p->o->tension[e]);
    if (p->o->edge_shift &&
        (p->o->edge_shift[2 * e] < -VX_POLY_MAX_SHIFT || p->o->edge_shift[2 * e] > VX_POLY_MAX_SHIFT ||
         p->o->edge_shift[2 * e + 1] < -VX_POLY_MAX_SHIFT ||
         p->o->edge_shift[2 * e + 1] > VX_POLY_MAX_SHIFT))
      return vx__fail(VX_ERR_INVALID_ARG,
                      "image shift (%d, %d) of cell %zu edge %zu is out of range [-%d, %d]",
                      p->o->edge_shift[2 * e], p->o->edge_shift[2 * e + 1], p->cell[e],
                      vx__poly_pos(p, e), VX_POLY_MAX_SHIFT, VX_POLY_MAX_SHIFT);
  }
  return VX_OK;
}

/* ---------------------------------------------------------------------- */
/* D. vertices that coincide modulo the lattice are one vertex              */

typedef struct {
  uint64_t bucket;
  size_t v;
} vx__bucket_rec;

static int vx__cmp_bucket(const void *a, const void *b)
{
  const vx__bucket_rec *x = a, *y = b;
  if (x->bucket != y->bucket) return x->bucket < y->bucket ? -1 : 1;
  return (x->v > y->v) - (x->v < y->v);
}

static size_t vx__find(size_t *parent, size_t v)
{
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];
    v = parent[v];
  }
  return v;
}

/* Union-find over the pairs closer than the tolerance (minimum image in
 * lattice coordinates), found through a grid of buckets at least one
 * tolerance wide; the representative of a group is its smallest index. */
static vx_status vx__poly_merge(vx__poly *p)
{
  double tol = p->o->merge_tolerance * sqrt(p->h[0] * p->h[3] / (double)p->nc);
  double w1, w2, g;
  size_t v, G, i, *parent = p->rep, nvn = 0;
  vx__bucket_rec *rec = NULL;
  for (v = 0; v < p->nv_in; v++) parent[v] = v;
  if (tol > 0) {
    /* real-space width of a lattice bucket 1/G along each lattice vector */
    w2 = tol / p->h[3];
    w1 = tol * (1 + fabs(p->h[1]) / p->h[3]) / p->h[0];
    g = floor(1.0 / (w1 > w2 ? w1 : w2));
    G = g > VX_POLY_MAX_BUCKETS ? VX_POLY_MAX_BUCKETS : (size_t)g;
    if (G < 3) G = 1;
    rec = vx__malloc_array(p->nv_in, sizeof *rec);
    if (!rec) return vx__fail(VX_ERR_NOMEM, "out of memory matching %zu vertices", p->nv_in);
    for (v = 0; v < p->nv_in; v++) {
      double f0 = p->u[2 * v] - floor(p->u[2 * v]), f1 = p->u[2 * v + 1] - floor(p->u[2 * v + 1]);
      size_t b0 = (size_t)(f0 * (double)G), b1 = (size_t)(f1 * (double)G);
      if (b0 >= G) b0 = G - 1;
      if (b1 >= G) b1 = G - 1;
      rec[v].bucket = (uint64_t)b0 * G + b1;
      rec[v].v = v;
    }
    qsort(rec, p->nv_in, sizeof *rec, vx__cmp_bucket);
    for (i = 0; i < p->nv_in; i++) {
      size_t a = rec[i].v, b0 = (size_t)(rec[i].bucket / G), b1 = (size_t)(rec[i].bucket % G);
      int d0, d1;
      for (d0 = -1; d0 <= 1; d0++)
        for (d1 = -1; d1 <= 1; d1++) {
          size_t n0 = (b0 + G - 1 + (size_t)(d0 + 1)) % G;
          size_t n1 = (b1 + G - 1 + (size_t)(d1 + 1)) % G;
          vx__bucket_rec key;
          size_t lo = 0, hi = p->nv_in;
          if (G == 1 && (d0 || d1)) continue;
          key.bucket = (uint64_t)n0 * G + n1;
          key.v = 0;
          while (lo < hi) { /* first record of the bucket */
            size_t mid = lo + (hi - lo) / 2;
            if (vx__cmp_bucket(&rec[mid], &key) < 0) lo = mid + 1;
            else hi = mid;
          }
          for (; lo < p->nv_in && rec[lo].bucket == key.bucket; lo++) {
            size_t b = rec[lo].v, ra, rb;
            double du0 = p->u[2 * b] - p->u[2 * a], du1 = p->u[2 * b + 1] - p->u[2 * a + 1];
            if (b <= a) continue;
            du0 -= floor(du0 + 0.5);
            du1 -= floor(du1 + 0.5);
            if (hypot(p->h[0] * du0 + p->h[1] * du1, p->h[3] * du1) > tol) continue;
            ra = vx__find(parent, a);
            rb = vx__find(parent, b);
            if (ra < rb) parent[rb] = ra;
            else if (rb < ra) parent[ra] = rb;
          }
        }
    }
    vx__free(rec);
  }
  /* every entry to its root (parent[v] = root keeps the forest valid),
   * with the lattice offset of v from its root */
  for (v = 0; v < p->nv_in; v++) {
    size_t r = vx__find(parent, v);
    double d0 = p->u[2 * v] - p->u[2 * r], d1 = p->u[2 * v + 1] - p->u[2 * r + 1];
    parent[v] = r;
    p->j[2 * v] = (int)floor(d0 + 0.5);
    p->j[2 * v + 1] = (int)floor(d1 + 0.5);
    if (r == v) p->in_of[nvn++] = v;
  }
  p->nv = nvn;
  /* network vertices are numbered in the order of their roots, so the
   * index of root r is its position in the increasing list in_of; each
   * entry reads only its own root, so the array is rewritten in place */
  for (v = 0; v < p->nv_in; v++) {
    size_t r = parent[v], lo = 0, hi = nvn;
    while (lo < hi) {
      size_t mid = lo + (hi - lo) / 2;
      if (p->in_of[mid] < r) lo = mid + 1;
      else hi = mid;
    }
    p->rep[v] = lo;
  }
  return VX_OK;
}

/* ---------------------------------------------------------------------- */
/* E. repeated vertices; F. image shifts and edge vectors; G. closure       */

static vx_status vx__poly_edges(vx__poly *p)
{
  size_t c, e, *mark = vx__malloc_array(p->nv, sizeof(size_t));
  vx_status st = VX_OK;
  if (!mark) return vx__fail(VX_ERR_NOMEM, "out of memory checking %zu cells", p->nc);
  for (e = 0; e < p->nv; e++) mark[e] = SIZE_MAX;
  for (c = 0; c < p->nc && st == VX_OK; c++)
    for (e = p->start[c]; e < p->start[c + 1]; e++) {
      size_t v = p->rep[p->cv[e]];
      if (mark[v] != SIZE_MAX && mark[v] >= p->start[c]) { /* seen in this cell */
        size_t first = mark[v];
        st = vx__fail(VX_ERR_INVALID_ARG,
                      "cell %zu lists vertex %zu twice (as its vertices %zu and %zu%s)", c,
                      p->cv[first], first - p->start[c], e - p->start[c],
                      p->cv[first] != p->cv[e] ? ": the two input vertices coincide modulo the box"
                                               : "");
        break;
      }
      mark[v] = e;
    }
  vx__free(mark);
  if (st != VX_OK) return st;

  for (e = 0; e < p->ne; e++) {
    size_t c = p->cell[e], next = e + 1 == p->start[c + 1] ? p->start[c] : e + 1;
    size_t mi = p->cv[e], ni = p->cv[next]; /* input vertices */
    size_t m = p->rep[mi], n = p->rep[ni];
    size_t rm = p->in_of[m], rn = p->in_of[n];
    int kx, ky;
    if (p->o->edge_shift) {
      kx = p->o->edge_shift[2 * e];
      ky = p->o->edge_shift[2 * e + 1];
    } else {
      /* minimum image in lattice coordinates */
      double d0 = p->u[2 * ni] - p->u[2 * mi], d1 = p->u[2 * ni + 1] - p->u[2 * mi + 1];
      double f0 = floor(d0 + 0.5), f1 = floor(d1 + 0.5);
      if (fabs(d0 - f0) > VX_POLY_MAX_SPAN || fabs(d1 - f1) > VX_POLY_MAX_SPAN)
        return vx__fail(VX_ERR_INVALID_ARG,
                        "cell %zu edge %zu (vertex %zu -> %zu) spans (%.4f, %.4f) of the box "
                        "along its lattice vectors: the minimum image is ambiguous at 1/2; give "
                        "its image shift (vx_polygon_options.edge_shift)",
                        c, e - p->start[c], mi, ni, fabs(d0 - f0), fabs(d1 - f1));
      kx = -(int)f0;
      ky = -(int)f1;
    }
    /* from the input vertices to their representatives: R_in = R_rep + h j */
    kx += p->j[2 * ni] - p->j[2 * mi];
    ky += p->j[2 * ni + 1] - p->j[2 * mi + 1];
    p->k[2 * e] = kx;
    p->k[2 * e + 1] = ky;
    p->l[2 * e] = p->xy[2 * rn] - p->xy[2 * rm] + p->h[0] * kx + p->h[1] * ky;
    p->l[2 * e + 1] = p->xy[2 * rn + 1] - p->xy[2 * rm + 1] + p->h[3] * ky;
    if (!(p->l[2 * e] != 0 || p->l[2 * e + 1] != 0))
      return vx__fail(VX_ERR_TOPOLOGY,
                      "cell %zu edge %zu (vertex %zu -> %zu) has zero length: the two vertices "
                      "coincide",
                      c, e - p->start[c], mi, ni);
  }
  for (c = 0; c < p->nc; c++) {
    long sx = 0, sy = 0;
    for (e = p->start[c]; e < p->start[c + 1]; e++) {
      sx += p->k[2 * e];
      sy += p->k[2 * e + 1];
    }
    if (sx || sy)
      return vx__fail(VX_ERR_TOPOLOGY,
                      "cell %zu does not close: its edges' image shifts sum to (%ld, %ld), so it "
                      "wraps around the torus%s",
                      c, sx, sy,
                      p->o->edge_shift ? "" : " (a cell must be smaller than half the box)");
  }
  return VX_OK;
}

/* ---------------------------------------------------------------------- */
/* H. a cell listed twice                                                  */

typedef struct {
  uint64_t hash;
  size_t c, first; /* cell, position of its smallest vertex */
} vx__cell_rec;

static int vx__cmp_cell(const void *a, const void *b)
{
  const vx__cell_rec *x = a, *y = b;
  if (x->hash != y->hash) return x->hash < y->hash ? -1 : 1;
  return (x->c > y->c) - (x->c < y->c);
}

/* The cyclic sequence (vertex, image shift of the outgoing edge) of cell
 * r->c from its smallest vertex on: equal for two listings of one cell. */
static int vx__same_cell(const vx__poly *p, const vx__cell_rec *a, const vx__cell_rec *b)
{
  size_t sa = p->start[a->c], na = p->start[a->c + 1] - sa;
  size_t sb = p->start[b->c], nb = p->start[b->c + 1] - sb, i;
  if (na != nb) return 0;
  for (i = 0; i < na; i++) {
    size_t ea = sa + (a->first + i) % na, eb = sb + (b->first + i) % nb;
    if (p->rep[p->cv[ea]] != p->rep[p->cv[eb]] || p->k[2 * ea] != p->k[2 * eb] ||
        p->k[2 * ea + 1] != p->k[2 * eb + 1])
      return 0;
  }
  return 1;
}

static vx_status vx__poly_duplicates(const vx__poly *p)
{
  vx__cell_rec *r = vx__malloc_array(p->nc, sizeof *r);
  size_t c, i, j;
  vx_status st = VX_OK;
  if (!r) return vx__fail(VX_ERR_NOMEM, "out of memory checking %zu cells", p->nc);
  for (c = 0; c < p->nc; c++) {
    size_t s = p->start[c], n = p->start[c + 1] - s, f = 0, k;
    uint64_t h = 1469598103934665603ull; /* FNV-1a over the canonical sequence */
    for (k = 1; k < n; k++)
      if (p->rep[p->cv[s + k]] < p->rep[p->cv[s + f]]) f = k;
    for (k = 0; k < n; k++) {
      size_t e = s + (f + k) % n;
      uint64_t w[3] = {(uint64_t)p->rep[p->cv[e]], (uint64_t)(int64_t)p->k[2 * e],
                       (uint64_t)(int64_t)p->k[2 * e + 1]};
      int q;
      for (q = 0; q < 3; q++) {
        h ^= w[q];
        h *= 1099511628211ull;
      }
    }
    r[c].hash = h;
    r[c].c = c;
    r[c].first = f;
  }
  qsort(r, p->nc, sizeof *r, vx__cmp_cell);
  for (i = 0; i < p->nc && st == VX_OK; i = j) {
    for (j = i + 1; j < p->nc && r[j].hash == r[i].hash; j++) {}
    {
      size_t a, b;
      for (a = i; a < j && st == VX_OK; a++)
        for (b = a + 1; b < j; b++)
          if (vx__same_cell(p, &r[a], &r[b])) {
            /* sorted by (hash, cell): r[a].c < r[b].c */
            st = vx__fail(VX_ERR_TOPOLOGY,
                          "cell %zu repeats cell %zu (the same vertices in the same order)",
                          r[b].c, r[a].c);
            break;
          }
    }
  }
  vx__free(r);
  return st;
}

/* ---------------------------------------------------------------------- */
/* I. bonds: every edge m -> n (shift k) meets exactly one n -> m (-k)      */

typedef struct {
  size_t a, b; /* a < b */
  int kx, ky;  /* shift from a to b */
  int dir;     /* 0: the edge runs a -> b; 1: b -> a */
  size_t e;
} vx__edge_rec;

static int vx__cmp_edge(const void *x, const void *y)
{
  const vx__edge_rec *p = x, *q = y;
  if (p->a != q->a) return p->a < q->a ? -1 : 1;
  if (p->b != q->b) return p->b < q->b ? -1 : 1;
  if (p->kx != q->kx) return p->kx < q->kx ? -1 : 1;
  if (p->ky != q->ky) return p->ky < q->ky ? -1 : 1;
  if (p->dir != q->dir) return p->dir < q->dir ? -1 : 1;
  return (p->e > q->e) - (p->e < q->e);
}

static vx_status vx__poly_edge_fail(const vx__poly *p, size_t e, const char *what)
{
  return vx__fail(VX_ERR_TOPOLOGY, "cell %zu edge %zu (vertex %ld -> %ld, image shift (%d, %d)) %s",
                  p->cell[e], vx__poly_pos(p, e), vx__poly_vid(p, vx__poly_from(p, e)),
                  vx__poly_vid(p, vx__poly_to(p, e)), p->k[2 * e], p->k[2 * e + 1], what);
}

static vx_status vx__poly_pair(vx__poly *p)
{
  vx__edge_rec *r = vx__malloc_array(p->ne, sizeof *r);
  size_t e, i, j, gap = SIZE_MAX, over = SIZE_MAX, over2 = 0;
  vx_status st = VX_OK;
  if (!r) return vx__fail(VX_ERR_NOMEM, "out of memory pairing %zu edges", p->ne);
  for (e = 0; e < p->ne; e++) {
    size_t m = vx__poly_from(p, e), n = vx__poly_to(p, e);
    int fwd = m < n; /* m != n: no repeated vertex in a cell */
    r[e].a = fwd ? m : n;
    r[e].b = fwd ? n : m;
    r[e].kx = fwd ? p->k[2 * e] : -p->k[2 * e];
    r[e].ky = fwd ? p->k[2 * e + 1] : -p->k[2 * e + 1];
    r[e].dir = fwd ? 0 : 1;
    r[e].e = e;
  }
  qsort(r, p->ne, sizeof *r, vx__cmp_edge);
  p->nb = 0;
  /* groups of equal (a, b, k): a bond is a group of two, one each way; an
   * overlap (two the same way, or three or more) is reported before a gap
   * (a group of one), being the more specific diagnosis */
  for (i = 0; i < p->ne; i = j) {
    for (j = i + 1; j < p->ne && r[j].a == r[i].a && r[j].b == r[i].b && r[j].kx == r[i].kx &&
                    r[j].ky == r[i].ky;
         j++) {}
    if (j - i == 2 && r[i].dir != r[i + 1].dir) {
      p->partner[r[i].e] = r[i + 1].e;
      p->partner[r[i + 1].e] = r[i].e;
      p->nb++;
    } else if (j - i == 1) {
      if (gap == SIZE_MAX || r[i].e < gap) gap = r[i].e;
    } else if (over == SIZE_MAX || r[i].e < over) {
      over = r[i].e;
      over2 = r[i + 1].e;
    }
  }
  if (over != SIZE_MAX) {
    char what[256];
    snprintf(what, sizeof what,
             "is also cell %zu edge %zu (the same vertices, in the same direction or a third "
             "time): the two cells overlap",
             p->cell[over2], vx__poly_pos(p, over2));
    st = vx__poly_edge_fail(p, over, what);
  } else if (gap != SIZE_MAX) {
    st = vx__poly_edge_fail(p, gap,
                            "has no partner: no other cell runs along it the other way (a gap or "
                            "hole in the tiling, or a vertex on a periodic boundary given twice "
                            "at positions that do not match)");
  }
  vx__free(r);
  return st;
}

/* ---------------------------------------------------------------------- */
/* J. degree; K. orientation; L. simple polygons; M. vertex angles          */

static vx_status vx__poly_degree(const vx__poly *p)
{
  size_t *deg = vx__calloc(p->nv, sizeof(size_t)), e, v;
  vx_status st = VX_OK;
  if (!deg) return vx__fail(VX_ERR_NOMEM, "out of memory counting vertex degrees");
  /* each bond once: from its edge with the smaller index */
  for (e = 0; e < p->ne; e++)
    if (e < p->partner[e]) {
      deg[vx__poly_from(p, e)]++;
      deg[vx__poly_to(p, e)]++;
    }
  for (v = 0; v < p->nv; v++)
    if (deg[v] < 2) {
      st = vx__fail(VX_ERR_TOPOLOGY, "vertex %ld has degree %zu (at least 2)%s",
                    vx__poly_vid(p, v), deg[v], deg[v] == 0 ? ": it is in no cell" : "");
      break;
    }
  vx__free(deg);
  return st;
}

/* Signed area of cell c from its edge vectors (shoelace on the unwrapped
 * copy from its first vertex). */
static double vx__poly_area(const vx__poly *p, size_t c)
{
  double rx = 0, ry = 0, a = 0;
  size_t e;
  for (e = p->start[c]; e < p->start[c + 1]; e++) {
    a += rx * (ry + p->l[2 * e + 1]) - (rx + p->l[2 * e]) * ry;
    rx += p->l[2 * e];
    ry += p->l[2 * e + 1];
  }
  return 0.5 * a;
}

static vx_status vx__poly_orientation(const vx__poly *p, double *total)
{
  size_t c, ncw = 0, first_bad = SIZE_MAX;
  double bad_area = 0, sum = 0;
  for (c = 0; c < p->nc; c++) {
    double a = vx__poly_area(p, c);
    if (!(a > 0)) {
      if (a < 0) ncw++;
      if (first_bad == SIZE_MAX) {
        first_bad = c;
        bad_area = a;
      }
    }
    sum += a;
  }
  if (ncw == p->nc)
    return vx__fail(VX_ERR_TOPOLOGY,
                    "every cell is clockwise (cell 0 has signed area %g): list the vertices "
                    "counter-clockwise",
                    bad_area);
  if (first_bad != SIZE_MAX)
    return vx__fail(VX_ERR_TOPOLOGY, "cell %zu is %s (signed area %g): cells must be "
                                     "counter-clockwise with positive area",
                    first_bad, bad_area < 0 ? "clockwise" : "degenerate", bad_area);
  *total = sum;
  return VX_OK;
}

/* Orientation of (a, b, c): > 0 counter-clockwise. */
static double vx__orient(const double *a, const double *b, const double *c)
{
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* No two non-adjacent edges of a cell cross (O(sides^2) per cell). With
 * simple, counter-clockwise cells whose edges pair up, the cell winding
 * numbers sum to the same integer everywhere, so total area = det h makes
 * it an exact tiling. */
static vx_status vx__poly_simple(const vx__poly *p)
{
  size_t c, nmax = 0;
  double *r;
  vx_status st = VX_OK;
  for (c = 0; c < p->nc; c++)
    if (p->start[c + 1] - p->start[c] > nmax) nmax = p->start[c + 1] - p->start[c];
  r = vx__malloc_array(2 * (nmax + 1), sizeof(double));
  if (!r) return vx__fail(VX_ERR_NOMEM, "out of memory checking a %zu-sided cell", nmax);
  for (c = 0; c < p->nc && st == VX_OK; c++) {
    size_t s = p->start[c], n = p->start[c + 1] - s, a, b;
    r[0] = r[1] = 0;
    for (a = 0; a + 1 < n; a++) {
      r[2 * a + 2] = r[2 * a] + p->l[2 * (s + a)];
      r[2 * a + 3] = r[2 * a + 1] + p->l[2 * (s + a) + 1];
    }
    r[2 * n] = r[2 * n + 1] = 0; /* the cycle closes exactly at the first vertex */
    for (a = 0; a < n && st == VX_OK; a++)
      for (b = a + 2; b < n; b++) {
        const double *p1 = r + 2 * a, *p2 = r + 2 * a + 2, *q1 = r + 2 * b, *q2 = r + 2 * b + 2;
        if (a == 0 && b == n - 1) continue; /* adjacent through the first vertex */
        if (vx__orient(p1, p2, q1) * vx__orient(p1, p2, q2) < 0 &&
            vx__orient(q1, q2, p1) * vx__orient(q1, q2, p2) < 0) {
          st = vx__fail(VX_ERR_TOPOLOGY, "cell %zu is self-intersecting: its edges %zu and %zu "
                                         "cross",
                        c, a, b);
          break;
        }
      }
  }
  vx__free(r);
  return st;
}

/* The corner angles at every vertex (from the outgoing edge
 * counter-clockwise to the reversed incoming one, in [0, 2 pi)) sum to
 * 2 pi times the number of times the cells cover its neighbourhood. */
static vx_status vx__poly_angles(const vx__poly *p)
{
  double *sum = vx__calloc(p->nv, sizeof(double));
  size_t e, v;
  vx_status st = VX_OK;
  if (!sum) return vx__fail(VX_ERR_NOMEM, "out of memory checking %zu vertices", p->nv);
  for (e = 0; e < p->ne; e++) {
    size_t c = p->cell[e], en = e + 1 == p->start[c + 1] ? p->start[c] : e + 1;
    double ox = p->l[2 * en], oy = p->l[2 * en + 1], ix = -p->l[2 * e], iy = -p->l[2 * e + 1];
    double a = atan2(ox * iy - oy * ix, ox * ix + oy * iy);
    if (a < 0) a += 2 * VX_PI;
    sum[vx__poly_to(p, e)] += a;
  }
  for (v = 0; v < p->nv; v++) {
    double turns = sum[v] / (2 * VX_PI);
    if (fabs(turns - 1) > 0.5) {
      /* name the cells at the vertex */
      char cells[128];
      size_t n = 0, used = 0;
      for (e = 0; e < p->ne && used + 24 < sizeof cells; e++)
        if (vx__poly_from(p, e) == v) {
          int w = snprintf(cells + used, sizeof cells - used, "%s%zu", n ? ", " : "", p->cell[e]);
          if (w < 0) break;
          used += (size_t)w;
          n++;
        }
      cells[used] = 0;
      st = vx__fail(VX_ERR_TOPOLOGY,
                    "cells overlap at vertex %ld: its corners (cells %s) cover its neighbourhood "
                    "%.0f times (angles sum to %.4f pi, not 2 pi)",
                    vx__poly_vid(p, v), cells, floor(turns + 0.5), sum[v] / VX_PI);
      break;
    }
  }
  vx__free(sum);
  return st;
}

/* ---------------------------------------------------------------------- */
/* N. Euler; O. total area; P. tensions; Q. the network                    */

static vx_status vx__poly_global(const vx__poly *p, double total)
{
  double box = p->h[0] * p->h[3];
  size_t e;
  if (p->nv + p->nc != p->nb)
    return vx__fail(VX_ERR_TOPOLOGY,
                    "V - E + F = %zu - %zu + %zu != 0: the cells do not form a torus", p->nv,
                    p->nb, p->nc);
  if (fabs(total - box) > VX_POLY_TILING_RTOL * box)
    return vx__fail(VX_ERR_TOPOLOGY,
                    "the cells cover an area %.12g, the box det h = %.12g (ratio %.6g): they do "
                    "not tile this box (cells overlap, leave a gap, or the box is wrong)",
                    total, box, total / box);
  if (p->o->tension)
    for (e = 0; e < p->ne; e++) {
      size_t f = p->partner[e];
      if (e < f && p->o->tension[e] != p->o->tension[f]) {
        char what[256];
        snprintf(what, sizeof what,
                 "has tension %.17g, but the same bond as cell %zu edge %zu has %.17g",
                 p->o->tension[e], p->cell[f], vx__poly_pos(p, f), p->o->tension[f]);
        vx__poly_edge_fail(p, e, what);
        return VX_ERR_INVALID_ARG;
      }
    }
  return VX_OK;
}

static vx_status vx__poly_build(const vx__poly *p, const vx_mechanics *m, vx_network **out)
{
  vx_network *net = NULL;
  vx_status st = vx__network_alloc(&net, p->nv, p->nb, p->nc, p->ne);
  int *bond_of = NULL;
  size_t v, c, e;
  if (st != VX_OK) return st;
  bond_of = vx__malloc_array(p->ne, sizeof(int));
  if (!bond_of) {
    vx_network_destroy(net);
    return vx__fail(VX_ERR_NOMEM, "out of memory building a network of %zu cells", p->nc);
  }
  net->mech = *m;
  net->h[0] = p->h[0];
  net->h[1] = p->h[1];
  net->h[2] = 0;
  net->h[3] = p->h[3];
  for (v = 0; v < p->nv; v++) {
    net->pos[2 * v] = p->xy[2 * p->in_of[v]];
    net->pos[2 * v + 1] = p->xy[2 * p->in_of[v] + 1];
    net->vid[v] = (long)p->in_of[v];
  }
  net->nv = p->nv;
  for (e = 0; e < p->ne; e++) bond_of[e] = -1;
  /* bonds in the order of their first edge, pointing the way it runs */
  for (e = 0; e < p->ne; e++) {
    int b;
    if (bond_of[e] >= 0) continue;
    b = (int)net->nb++;
    bond_of[e] = bond_of[p->partner[e]] = b;
    net->bond_v[2 * b] = (int)vx__poly_from(p, e);
    net->bond_v[2 * b + 1] = (int)vx__poly_to(p, e);
    net->bond_k[2 * b] = p->k[2 * e];
    net->bond_k[2 * b + 1] = p->k[2 * e + 1];
    net->tension[b] = p->o->tension ? p->o->tension[e] : m->Lambda0;
  }
  for (e = 0; e < p->ne; e++) {
    int b = bond_of[e];
    /* the two edges of a bond start at different vertices */
    net->cell_edge[e] = VX_EDGE(b, (size_t)net->bond_v[2 * b] != vx__poly_from(p, e));
  }
  vx__free(bond_of);
  for (c = 0; c <= p->nc; c++) net->cell_start[c] = p->start[c];
  for (c = 0; c < p->nc; c++) {
    net->cK[c] = p->o->cell_K ? p->o->cell_K[c] : m->K;
    net->cA0[c] = p->o->cell_A0 ? p->o->cell_A0[c] : m->A0;
    net->cGamma[c] = p->o->cell_Gamma ? p->o->cell_Gamma[c] : m->Gamma;
    net->cid[c] = (long)c;
  }
  net->nc = p->nc;
  net->next_cell_id = (long)p->nc;
  net->next_vertex_id = (long)p->nv_in;
  /* positions as given (representatives), shifts relative to them: wrap
   * into the box keeping every edge vector */
  if ((st = vx__wrap_all(net)) != VX_OK || (st = vx__network_check(net)) != VX_OK) {
    vx_network_destroy(net);
    return st;
  }
  *out = net;
  return VX_OK;
}

vx_status vx_network_create_polygons_with_options(vx_network **out, size_t n_vertices,
                                                  const double *xy, size_t n_cells,
                                                  const size_t *cell_start,
                                                  const size_t *cell_vertices,
                                                  const vx_tensor *box, const vx_mechanics *mech,
                                                  const vx_polygon_options *opts)
{
  vx__poly p;
  vx_polygon_options def;
  vx_mechanics m;
  vx_status st;
  double total = 0;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_create_polygons: out is NULL");
  *out = NULL;
  memset(&p, 0, sizeof p);
  vx_polygon_options_init(&def);
  if (mech) m = *mech;
  else vx_mechanics_init(&m);
  p.nv_in = n_vertices;
  p.nc = n_cells;
  p.xy = xy;
  p.start = cell_start;
  p.cv = cell_vertices;
  p.o = opts ? opts : &def;
  if ((st = vx__poly_args(&p, box, &m)) != VX_OK) return st;
  p.h[0] = box->xx;
  p.h[1] = box->xy;
  p.h[2] = 0;
  p.h[3] = box->yy;
  p.ne = cell_start[n_cells]; /* checked by vx__poly_args */
  p.u = vx__malloc_array(2 * n_vertices, sizeof(double));
  p.rep = vx__malloc_array(n_vertices, sizeof(size_t));
  p.j = vx__malloc_array(2 * n_vertices, sizeof(int));
  p.in_of = vx__malloc_array(n_vertices, sizeof(size_t));
  p.k = vx__malloc_array(2 * (p.ne ? p.ne : 1), sizeof(int));
  p.l = vx__malloc_array(2 * (p.ne ? p.ne : 1), sizeof(double));
  p.cell = vx__malloc_array(p.ne ? p.ne : 1, sizeof(size_t));
  p.partner = vx__malloc_array(p.ne ? p.ne : 1, sizeof(size_t));
  if (!p.u || !p.rep || !p.j || !p.in_of || !p.k || !p.l || !p.cell || !p.partner) {
    st = vx__fail(VX_ERR_NOMEM, "out of memory checking %zu vertices and %zu cells", n_vertices,
                  n_cells);
    goto done;
  }
  if ((st = vx__poly_arrays(&p)) != VX_OK || (st = vx__poly_merge(&p)) != VX_OK ||
      (st = vx__poly_edges(&p)) != VX_OK || (st = vx__poly_duplicates(&p)) != VX_OK ||
      (st = vx__poly_pair(&p)) != VX_OK || (st = vx__poly_degree(&p)) != VX_OK ||
      (st = vx__poly_orientation(&p, &total)) != VX_OK || (st = vx__poly_simple(&p)) != VX_OK ||
      (st = vx__poly_angles(&p)) != VX_OK || (st = vx__poly_global(&p, total)) != VX_OK)
    goto done;
  st = vx__poly_build(&p, &m, out);
done:
  vx__poly_free(&p);
  return st;
}

vx_status vx_network_create_polygons(vx_network **out, size_t n_vertices, const double *xy,
                                     size_t n_cells, const size_t *cell_start,
                                     const size_t *cell_vertices, const vx_tensor *box,
                                     const vx_mechanics *mech)
{
  return vx_network_create_polygons_with_options(out, n_vertices, xy, n_cells, cell_start,
                                                 cell_vertices, box, mech, NULL);
}
