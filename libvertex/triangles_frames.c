/* The triangulation analyser fed with recorded frames
 * (vx_analyser_feed_frame; docs/triangles.md sections 6.4, 7b): the
 * interval between two frames is split into TissueMiner's intermediate
 * states, and every class of topology change is booked as minus the jump
 * of Q it causes. */
#include "triangles_internal.h"
#include "vertex/topology.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------
 * Recorded frames (docs/triangles.md sections 6.4, 7b; conventions in docs/triangles.md)
 *
 * Interval from the previous frame (the analyser's state: plan + geom) to
 * the new network, split in the order of TissueMiner's intermediates:
 *   t  -> I1: extruded cells collapse at the old positions (E);
 *   I1 -> I2: the old triangulation moves to the new positions
 *             (continuous, frame_substeps sub-intervals);
 *   I2 -> I3: the new triangulation, with the daughters of each mother
 *             merged at their area-weighted centroid (T);
 *   I3 -> t+1: the daughters separate (C).
 * Points of the old triangulation: cells [0, nc), vertices [nc, nc + nv)
 * (subcellular), fan centres [nc, nc + nfan) (dual). */

typedef struct {
  long id;
  long val;
} vx__pair;

static int vx__pair_cmp(const void *x, const void *y)
{
  const vx__pair *a = x, *b = y;
  return (a->id > b->id) - (a->id < b->id);
}

static long vx__pair_find(const vx__pair *v, size_t n, long id)
{
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (v[mid].id < id) lo = mid + 1;
    else hi = mid;
  }
  return lo < n && v[lo].id == id ? v[lo].val : -1;
}

/* Periodic image of d nearest to ref in the box h: d - h round(h^-1 (d - ref)). */
static void vx__img_near(const double *h, const double *hi, double d[2], const double ref[2])
{
  double ux = hi[0] * (d[0] - ref[0]) + hi[1] * (d[1] - ref[1]);
  double uy = hi[2] * (d[0] - ref[0]) + hi[3] * (d[1] - ref[1]);
  double mx = floor(ux + 0.5), my = floor(uy + 0.5);
  d[0] -= h[0] * mx + h[1] * my;
  d[1] -= h[2] * mx + h[3] * my;
}

/* c_b - c_a for two cells of plan p / geometry g: exact through a shared
 * vertex when they are neighbours, otherwise the minimum image. */
static void vx__cell_rel(const vx__plan *p, const vx__geom *g, const double *h, const double *hi,
                         int ca, int cb, double out[2])
{
  size_t s = p->cell_start[ca], n = p->cell_start[ca + 1] - s, k;
  static const double zero[2] = {0, 0};
  for (k = 0; k < n; k++) {
    int ga = (int)(s + k), gb;
    if (p->edge_cell[p->corner_edge[ga] ^ 1] != cb) continue;
    gb = vx__tri_corner_across(p, ga);
    out[0] = g->w[2 * gb] - g->w[2 * ga];
    out[1] = g->w[2 * gb + 1] - g->w[2 * ga + 1];
    return;
  }
  out[0] = g->cpos[2 * cb] - g->cpos[2 * ca];
  out[1] = g->cpos[2 * cb + 1] - g->cpos[2 * ca + 1];
  vx__img_near(h, hi, out, zero);
}

/* Corner points of triangle t of plan p (see above). */
static void vx__tri_points(const vx__plan *p, size_t t, size_t pts[3])
{
  if (p->kind == VX_TRIANGULATION_SUBCELLULAR) {
    int c = p->corner_cell[t];
    size_t s = p->cell_start[c], n = p->cell_start[c + 1] - s, g1 = s + (t - s + 1) % n;
    pts[0] = (size_t)c;
    pts[1] = p->nc + (size_t)p->corner_vertex[t];
    pts[2] = p->nc + (size_t)p->corner_vertex[g1];
  } else {
    int i;
    for (i = 0; i < 3; i++) {
      int r = p->tri_ref[3 * t + i];
      pts[i] = r >= 0 ? (size_t)p->corner_cell[r] : p->nc + (size_t)(-1 - r);
    }
  }
}

typedef struct {
  vx__pair *newcell, *oldcell, *newvert, *lin;
  size_t nlin, nold;
  long *anc;       /* new cell -> old cell index it descends from */
  size_t *ndesc;   /* old cell -> number of descendants */
  int *desc0;      /* old cell -> first descendant (new index) */
  double *dsum;    /* old cell -> area of its descendants */
  double *p1, *d0; /* old points: position at t+1, offset at I1 */
  unsigned char *have;
  double *d3;      /* new cells: offset at I3 */
  double *e1, *e2, *e3;
} vx__frame_work;

static void vx__frame_free(vx__frame_work *f)
{
  vx__free(f->newcell);
  vx__free(f->oldcell);
  vx__free(f->newvert);
  vx__free(f->lin);
  vx__free(f->anc);
  vx__free(f->ndesc);
  vx__free(f->desc0);
  vx__free(f->dsum);
  vx__free(f->p1);
  vx__free(f->d0);
  vx__free(f->have);
  vx__free(f->d3);
  vx__free(f->e1);
  vx__free(f->e2);
  vx__free(f->e3);
}

/* Lineage pairs (daughter id, mother id), sorted by daughter. */
static vx_status vx__frame_lineage(vx__frame_work *f, const vx_network *net, const long *lineage,
                                   size_t n_lineage)
{
  size_t i, n = 0;
  if (lineage) {
    f->lin = vx__malloc_array(n_lineage + 1, sizeof *f->lin);
    if (!f->lin) return vx__tri_nomem("the lineage", n_lineage);
    for (i = 0; i < n_lineage; i++) {
      f->lin[i].id = lineage[2 * i];
      f->lin[i].val = lineage[2 * i + 1];
    }
    n = n_lineage;
  } else {
    f->lin = vx__malloc_array(2 * net->log.n_events + 1, sizeof *f->lin);
    if (!f->lin) return vx__tri_nomem("the lineage", net->log.n_events);
    for (i = 0; i < net->log.n_events; i++) {
      const vx_event *ev = &net->log.events[i];
      int k;
      if (ev->type != VX_EVENT_DIVISION) continue;
      for (k = 0; k < 2; k++) {
        f->lin[n].id = ev->cells_after[k];
        f->lin[n].val = ev->cells_before[0];
        n++;
      }
    }
  }
  qsort(f->lin, n, sizeof *f->lin, vx__pair_cmp);
  f->nlin = n;
  return VX_OK;
}

/* Sorted (id, index) table. */
static vx__pair *vx__id_table(const long *ids, size_t n)
{
  vx__pair *t = vx__malloc_array(n + 1, sizeof *t);
  size_t i;
  if (!t) return NULL;
  for (i = 0; i < n; i++) {
    t[i].id = ids[i];
    t[i].val = (long)i;
  }
  qsort(t, n, sizeof *t, vx__pair_cmp);
  return t;
}

/* Ancestry: every new cell descends from one old cell (itself, by id, or
 * through the lineage chain); old cells without descendants are extruded. */
static vx_status vx__frame_ancestry(vx__frame_work *f, const vx__plan *po, const vx__plan *pn,
                                    const vx__geom *gn)
{
  size_t b;
  for (b = 0; b < pn->nc; b++) {
    long id = pn->cell_id[b], oi = vx__pair_find(f->oldcell, po->nc, id);
    size_t hops = 0;
    while (oi < 0) {
      long m = vx__pair_find(f->lin, f->nlin, id);
      if (m < 0 || hops++ > f->nlin)
        return vx__fail(VX_ERR_INVALID_ARG,
                        "vx_analyser_feed_frame: cell id %ld is new in this frame and has no "
                        "mother in the previous frame (give the lineage)",
                        pn->cell_id[b]);
      id = m;
      oi = vx__pair_find(f->oldcell, po->nc, id);
    }
    f->anc[b] = oi;
    if (f->ndesc[oi]++ == 0) f->desc0[oi] = (int)b;
    f->dsum[oi] += gn->carea[b];
  }
  return VX_OK;
}

/* Offset of new cell b's centroid to its ancestor's merged point
 * (area-weighted mean of all descendants, docs/triangles.md section 6.2 [L]). */
static void vx__merge_offset(const vx__frame_work *f, const vx__plan *pn, const vx__geom *gn,
                             const double *h, const double *hi, size_t b, double out[2])
{
  long o = f->anc[b];
  size_t c;
  int b0 = f->desc0[o];
  double m[2] = {0, 0}, r[2];
  out[0] = out[1] = 0;
  if (f->ndesc[o] < 2) return;
  for (c = 0; c < pn->nc; c++) {
    if (f->anc[c] != o) continue;
    if ((int)c == b0) continue;
    vx__cell_rel(pn, gn, h, hi, b0, (int)c, r);
    m[0] += gn->carea[c] / f->dsum[o] * r[0];
    m[1] += gn->carea[c] / f->dsum[o] * r[1];
  }
  if ((int)b == b0) {
    out[0] = m[0];
    out[1] = m[1];
  } else {
    vx__cell_rel(pn, gn, h, hi, b0, (int)b, r);
    out[0] = m[0] - r[0];
    out[1] = m[1] - r[1];
  }
}

/* The ghost of extruded old cell a: at the mean of its neighbours'
 * centroids, at both times (TissueMiner CreateIntermediates.R [M]). */
static vx_status vx__frame_ghost(vx__frame_work *f, const vx__plan *po, const vx__geom *go,
                                 const double *h, const double *hi, size_t a)
{
  size_t s = po->cell_start[a], n = po->cell_start[a + 1] - s, cnt = 0, cnt1 = 0, k;
  double sum0[2] = {0, 0}, sum1[2] = {0, 0}, r0first[2] = {0, 0};
  int first = -1;
  for (k = 0; k < n; k++) {
    int g = (int)(s + k), nb = po->edge_cell[po->corner_edge[g] ^ 1], gb;
    double r0[2];
    size_t j;
    int dup = 0;
    for (j = 0; j < k; j++)
      if (po->edge_cell[po->corner_edge[s + j] ^ 1] == nb) dup = 1;
    if (dup) continue;
    gb = vx__tri_corner_across(po, g);
    r0[0] = go->w[2 * gb] - go->w[2 * g]; /* c_nb - c_a, exact */
    r0[1] = go->w[2 * gb + 1] - go->w[2 * g + 1];
    sum0[0] += r0[0];
    sum0[1] += r0[1];
    cnt++;
    if (f->ndesc[nb] == 0) continue;
    if (first < 0) {
      first = nb;
      r0first[0] = r0[0];
      r0first[1] = r0[1];
      sum1[0] += f->p1[2 * nb];
      sum1[1] += f->p1[2 * nb + 1];
    } else {
      double d[2] = {f->p1[2 * nb] - f->p1[2 * first], f->p1[2 * nb + 1] - f->p1[2 * first + 1]};
      double ref[2] = {r0[0] - r0first[0], r0[1] - r0first[1]};
      vx__img_near(h, hi, d, ref);
      sum1[0] += f->p1[2 * first] + d[0];
      sum1[1] += f->p1[2 * first + 1] + d[1];
    }
    cnt1++;
  }
  if (cnt1 == 0)
    return vx__fail(VX_ERR_TOPOLOGY,
                    "vx_analyser_feed_frame: extruded cell id %ld has no surviving neighbour "
                    "to place it",
                    po->cell_id[a]);
  f->d0[2 * a] = sum0[0] / cnt;
  f->d0[2 * a + 1] = sum0[1] / cnt;
  f->p1[2 * a] = sum1[0] / cnt1;
  f->p1[2 * a + 1] = sum1[1] / cnt1;
  f->have[a] = 1;
  return VX_OK;
}

/* Subcellular: the position at t+1 (and offset at I1) of old vertex v. */
static void vx__frame_vertex(vx__frame_work *f, const vx__plan *po, const vx__geom *go,
                             const vx__plan *pn, const vx_network *net, const double *h,
                             const double *hi, size_t v)
{
  size_t pt = po->nc + v;
  long vi = vx__pair_find(f->newvert, pn->nv, po->vertex_id[v]);
  int g0 = po->vertex_corner[v], g = g0, gx = -1;
  size_t deg = 0, cnt = 0;
  double sum[2] = {0, 0}, c0[2] = {0, 0};
  f->have[pt] = 1;
  if (vi >= 0) {
    f->p1[2 * pt] = net->pos[2 * vi];
    f->p1[2 * pt + 1] = net->pos[2 * vi + 1];
    return;
  }
  if (g0 < 0) { /* in no cell: no triangle uses it */
    f->p1[2 * pt] = f->p1[2 * pt + 1] = 0;
    return;
  }
  /* a vanished vertex of an extruded cell collapses with it */
  do {
    if (f->ndesc[po->corner_cell[g]] == 0 && gx < 0) gx = g;
    g = vx__tri_next_corner_ccw(po, g);
  } while (g != g0 && ++deg <= po->ncorner);
  if (gx >= 0) {
    int x = po->corner_cell[gx];
    f->d0[2 * pt] = go->w[2 * gx] + f->d0[2 * x];
    f->d0[2 * pt + 1] = go->w[2 * gx + 1] + f->d0[2 * x + 1];
    f->p1[2 * pt] = f->p1[2 * x];
    f->p1[2 * pt + 1] = f->p1[2 * x + 1];
    return;
  }
  /* a vertex that vanished in a T1 moves with its cells: the mean of
   * (cell position at t+1) - (cell centroid - vertex at t) */
  deg = 0;
  g = g0;
  do {
    int c = po->corner_cell[g];
    double cand[2] = {f->p1[2 * c] - go->w[2 * g], f->p1[2 * c + 1] - go->w[2 * g + 1]};
    if (cnt == 0) {
      c0[0] = cand[0];
      c0[1] = cand[1];
    } else {
      double d[2] = {cand[0] - c0[0], cand[1] - c0[1]};
      static const double zero[2] = {0, 0};
      vx__img_near(h, hi, d, zero);
      cand[0] = c0[0] + d[0];
      cand[1] = c0[1] + d[1];
    }
    sum[0] += cand[0];
    sum[1] += cand[1];
    cnt++;
    g = vx__tri_next_corner_ccw(po, g);
  } while (g != g0 && ++deg <= po->ncorner);
  f->p1[2 * pt] = sum[0] / cnt;
  f->p1[2 * pt + 1] = sum[1] / cnt;
}

/* Dual: the position at t+1 (and offset at I1) of old fan centre fi. */
static void vx__frame_fan(vx__frame_work *f, const vx__plan *po, const vx__geom *go,
                          const double *h, const double *hi, size_t fi)
{
  size_t pt = po->nc + fi;
  int i0 = po->fan_start[fi], i1 = po->fan_start[fi + 1], i;
  int ca = po->corner_cell[po->fan_corner[i0]];
  double sum[2] = {0, 0}, dsum[2] = {0, 0};
  for (i = i0; i < i1; i++) {
    int g = po->fan_corner[i], c = po->corner_cell[g];
    double d[2] = {f->p1[2 * c] - f->p1[2 * ca], f->p1[2 * c + 1] - f->p1[2 * ca + 1]};
    double ref[2] = {go->w[2 * g] - go->w[2 * po->fan_corner[i0]],
                     go->w[2 * g + 1] - go->w[2 * po->fan_corner[i0] + 1]};
    vx__img_near(h, hi, d, ref);
    sum[0] += d[0];
    sum[1] += d[1];
    dsum[0] += f->d0[2 * c];
    dsum[1] += f->d0[2 * c + 1];
  }
  f->p1[2 * pt] = f->p1[2 * ca] + sum[0] / (i1 - i0);
  f->p1[2 * pt + 1] = f->p1[2 * ca + 1] + sum[1] / (i1 - i0);
  f->d0[2 * pt] = dsum[0] / (i1 - i0);
  f->d0[2 * pt + 1] = dsum[1] / (i1 - i0);
  f->have[pt] = 1;
}

/* Positions at t+1 and offsets at I1 of the old points. */
static vx_status vx__frame_points(vx__frame_work *f, const vx__plan *po, const vx__geom *go,
                                  const vx__plan *pn, const vx__geom *gn, const vx_network *net,
                                  const double *h, const double *hi, size_t *n_extruded)
{
  size_t a, npts = po->nc + (po->kind == VX_TRIANGULATION_SUBCELLULAR ? po->nv : po->nfan);
  size_t next = 0;
  vx_status st;
  memset(f->d0, 0, 2 * npts * sizeof *f->d0);
  memset(f->have, 0, npts);
  /* cells with descendants: the merged point of the descendants */
  for (a = 0; a < po->nc; a++) {
    double off[2];
    int b0 = f->desc0[a];
    if (f->ndesc[a] == 0) continue;
    vx__merge_offset(f, pn, gn, h, hi, (size_t)b0, off);
    f->p1[2 * a] = gn->cpos[2 * b0] + off[0];
    f->p1[2 * a + 1] = gn->cpos[2 * b0 + 1] + off[1];
    f->have[a] = 1;
  }
  /* extruded cells: ghosts */
  for (a = 0; a < po->nc; a++) {
    if (f->ndesc[a] != 0) continue;
    next++;
    if ((st = vx__frame_ghost(f, po, go, h, hi, a)) != VX_OK) return st;
  }
  *n_extruded = next;
  if (po->kind == VX_TRIANGULATION_SUBCELLULAR) {
    for (a = 0; a < po->nv; a++) vx__frame_vertex(f, po, go, pn, net, h, hi, a);
  } else {
    for (a = 0; a < po->nfan; a++) vx__frame_fan(f, po, go, h, hi, a);
  }
  for (a = 0; a < npts; a++)
    if (!f->have[a])
      return vx__fail(VX_ERR_TOPOLOGY,
                      "vx_analyser_feed_frame: point %zu of the previous triangulation could not "
                      "be placed in the new frame",
                      a);
  return VX_OK;
}

/* I3: the new triangulation with each mother's descendants merged;
 * triangles between two descendants of one mother (dual: two corners;
 * subcellular: on an edge between them) are degenerate and dropped. */
static void vx__frame_i3(vx__frame_work *f, const vx__plan *pn, const vx__geom *gn,
                         const double *h, const double *hi, size_t *n_mothers)
{
  size_t b, t, nm = 0, a;
  for (b = 0; b < pn->nc; b++) vx__merge_offset(f, pn, gn, h, hi, b, f->d3 + 2 * b);
  for (t = 0; t < pn->ntri; t++) {
    double off[3][2];
    int i, drop = 0;
    long anc[3];
    if (pn->kind == VX_TRIANGULATION_SUBCELLULAR) {
      int c = pn->corner_cell[t], across = pn->edge_cell[pn->corner_edge[t] ^ 1];
      off[0][0] = f->d3[2 * c];
      off[0][1] = f->d3[2 * c + 1];
      off[1][0] = off[1][1] = off[2][0] = off[2][1] = 0;
      drop = f->anc[across] == f->anc[c] && f->ndesc[f->anc[c]] >= 2;
    } else {
      for (i = 0; i < 3; i++) {
        int r = pn->tri_ref[3 * t + i];
        anc[i] = -1;
        if (r >= 0) {
          int c = pn->corner_cell[r];
          off[i][0] = f->d3[2 * c];
          off[i][1] = f->d3[2 * c + 1];
          anc[i] = f->ndesc[f->anc[c]] >= 2 ? f->anc[c] : -1;
        } else {
          int fi = -1 - r, j0 = pn->fan_start[fi], j1 = pn->fan_start[fi + 1], j;
          off[i][0] = off[i][1] = 0;
          for (j = j0; j < j1; j++) {
            int c = pn->corner_cell[pn->fan_corner[j]];
            off[i][0] += f->d3[2 * c] / (j1 - j0);
            off[i][1] += f->d3[2 * c + 1] / (j1 - j0);
          }
        }
      }
      drop = (anc[0] >= 0 && (anc[0] == anc[1] || anc[0] == anc[2])) ||
             (anc[1] >= 0 && anc[1] == anc[2]);
    }
    for (i = 0; i < 4; i++) f->e3[4 * t + i] = 0;
    if (drop) continue;
    f->e3[4 * t] = gn->e[4 * t] + off[1][0] - off[0][0];
    f->e3[4 * t + 1] = gn->e[4 * t + 1] + off[1][1] - off[0][1];
    f->e3[4 * t + 2] = gn->e[4 * t + 2] + off[2][0] - off[0][0];
    f->e3[4 * t + 3] = gn->e[4 * t + 3] + off[2][1] - off[0][1];
  }
  for (a = 0; a < f->nold; a++)
    if (f->ndesc[a] >= 2) nm++;
  *n_mothers = nm;
}

vx_status vx_analyser_feed_frame(vx_analyser *a, const vx_network *net, double time,
                                 const long *lineage, size_t n_lineage)
{
  vx__frame_work f;
  vx__plan *po, *pn;
  vx__geom *go, *gn;
  vx_status st;
  double h[4], hi[4], det, qi1[2], qi2[2], qi3[2], qn[2], w, wn;
  size_t t, npts, nold_tri, n_ext = 0, n_moth = 0, ninv;
  vx__incr inc;
  if (!a || !net) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_feed_frame: NULL argument");
  if (!isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_feed_frame: time %g", time);
  if (a->fed == VX_FED_CONTINUOUS)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_analyser_feed_frame: this analyser is fed continuously (protocol or "
                    "vx_analyser_advance)");
  if (!lineage && n_lineage)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_feed_frame: NULL lineage with %zu pairs",
                    n_lineage);
  if ((st = vx_network_check(net)) != VX_OK) return st;
  if ((st = vx__tri_build_tmp(a, net)) != VX_OK) return st;
  po = &a->plan;
  go = &a->geom;
  pn = &a->plan_tmp;
  gn = &a->geom_tmp;
  memcpy(h, net->h, sizeof h);
  det = h[0] * h[3] - h[1] * h[2];
  hi[0] = h[3] / det;
  hi[1] = -h[1] / det;
  hi[2] = -h[2] / det;
  hi[3] = h[0] / det;
  memset(&f, 0, sizeof f);
  f.nold = po->nc;
  npts = po->nc + (po->kind == VX_TRIANGULATION_SUBCELLULAR ? po->nv : po->nfan);
  nold_tri = po->ntri;
  f.newcell = vx__id_table(pn->cell_id, pn->nc);
  f.oldcell = vx__id_table(po->cell_id, po->nc);
  f.newvert = vx__id_table(pn->vertex_id, pn->nv);
  f.anc = vx__malloc_array(pn->nc + 1, sizeof *f.anc);
  f.ndesc = vx__calloc(po->nc + 1, sizeof *f.ndesc);
  f.desc0 = vx__malloc_array(po->nc + 1, sizeof *f.desc0);
  f.dsum = vx__calloc(po->nc + 1, sizeof *f.dsum);
  f.p1 = vx__malloc_array(2 * npts + 2, sizeof *f.p1);
  f.d0 = vx__malloc_array(2 * npts + 2, sizeof *f.d0);
  f.have = vx__malloc(npts + 1);
  f.d3 = vx__malloc_array(2 * pn->nc + 2, sizeof *f.d3);
  f.e1 = vx__malloc_array(4 * nold_tri + 4, sizeof *f.e1);
  f.e2 = vx__malloc_array(4 * nold_tri + 4, sizeof *f.e2);
  f.e3 = vx__malloc_array(4 * pn->ntri + 4, sizeof *f.e3);
  if (!f.newcell || !f.oldcell || !f.newvert || !f.anc || !f.ndesc || !f.desc0 || !f.dsum ||
      !f.p1 || !f.d0 || !f.have || !f.d3 || !f.e1 || !f.e2 || !f.e3) {
    st = vx__tri_nomem("frame matching", npts);
    goto done;
  }
  if ((st = vx__frame_lineage(&f, net, lineage, n_lineage)) != VX_OK) goto done;
  if ((st = vx__frame_ancestry(&f, po, pn, gn)) != VX_OK) goto done;
  if ((st = vx__frame_points(&f, po, go, pn, gn, net, h, hi, &n_ext)) != VX_OK) goto done;
  /* I1 (old positions, extruded cells collapsed) and I2 (new positions)
   * of every old triangle; I2's edges are the images nearest to I1's */
  for (t = 0; t < nold_tri; t++) {
    size_t pt[3];
    int i;
    vx__tri_points(po, t, pt);
    for (i = 0; i < 2; i++) {
      double *e1 = f.e1 + 4 * t + 2 * i, *e2 = f.e2 + 4 * t + 2 * i;
      size_t q = pt[i + 1];
      e1[0] = go->e[4 * t + 2 * i] + f.d0[2 * q] - f.d0[2 * pt[0]];
      e1[1] = go->e[4 * t + 2 * i + 1] + f.d0[2 * q + 1] - f.d0[2 * pt[0] + 1];
      e2[0] = f.p1[2 * q] - f.p1[2 * pt[0]];
      e2[1] = f.p1[2 * q + 1] - f.p1[2 * pt[0] + 1];
      vx__img_near(h, hi, e2, e1);
    }
  }
  vx__frame_i3(&f, pn, gn, h, hi, &n_moth);
  for (t = 0; t < 4 * nold_tri; t++)
    if (!isfinite(f.e1[t]) || !isfinite(f.e2[t])) {
      st = vx__fail(VX_ERR_NUMERIC, "vx_analyser_feed_frame: non-finite intermediate geometry");
      goto done;
    }
  vx__tri_mean_q(nold_tri, f.e1, &w, qi1, NULL);
  vx__tri_mean_q(nold_tri, f.e2, &w, qi2, NULL);
  if ((st = vx__tri_integrate(&a->work, &a->opt, a->opt.frame_substeps, nold_tri, f.e1, f.e2, qi1,
                          qi2, &inc)) != VX_OK)
    goto done;
  vx__tri_mean_q(pn->ntri, f.e3, &w, qi3, NULL);
  vx__tri_mean_q(pn->ntri, gn->e, &wn, qn, &ninv);
  /* every topological term is minus the jump of Q it causes (6.2, 6.3) */
  {
    int i;
    for (i = 0; i < 2; i++) {
      a->s.ext[i] -= qi1[i] - a->s.q[i];
      a->s.t1[i] -= qi3[i] - qi2[i];
      a->s.div[i] -= qn[i] - qi3[i];
    }
  }
  vx__tri_add_incr(&a->s, &inc);
  a->st.extrusion_updates += n_ext;
  a->st.division_updates += n_moth;
  if (qi3[0] != qi2[0] || qi3[1] != qi2[1]) a->st.t1_updates++;
  a->st.continuous_updates++;
  vx__tri_commit(a, net, 1, qn, wn, ninv);
  a->s.time = time;
  a->fed = VX_FED_FRAMES;
  st = VX_OK;
done:
  vx__frame_free(&f);
  return st;
}
