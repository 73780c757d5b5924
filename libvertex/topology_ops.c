/* The topology operations (docs/topology.md; paper App. A): the merge of a
 * short bond and the force test of every split of a high-order vertex (a
 * T1 transition in two steps), extrusion, division, and the forced T1 in
 * place. Each one edits the network it is given (a working copy) through
 * the mesh edits of topology_edit.c and ends with the invariant check. */
#include "topology_edit.h"

#include <math.h>
#include <string.h>

/* A division's cut point stays at least this fraction of its edge's length
 * away from both ends, so the cut never makes a bond much shorter than the
 * edges around it (which would be merged at once). */
#define VX_DIVISION_END_FRACTION 0.1
/* Relative tolerance on the edge parameter of a division's cut point. */
#define VX_CUT_EPS 1e-9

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
vx_status vx__op_merge(vx_network *w, int b, double time, vx_event *ev)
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
 * a -> b (index bn) of a tentative split, F = -dW/dR (docs/physics.md section 5.4). */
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
vx_status vx__try_split(vx_network **work, int v, const vx_topology_options *o,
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
vx_status vx__op_extrude(vx_network *w, size_t c, double time, vx_event *ev, int *vnew)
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
vx_status vx__op_divide(vx_network *w, size_t c, double angle, double tension,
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
vx_status vx__op_t1(vx_network *w, int b, int turn, double length, double time,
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
