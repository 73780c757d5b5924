/* The index layout after merges that split back the way they came
 * (docs/topology.md "Indices after a pass"). A merge frees a vertex and a
 * bond slot (the last ones move in) and its split appends new ones, so a
 * T1 class whose merges all reverted leaves the topology it found under
 * other vertex and bond indices. Solvers key their sparsity pattern,
 * ordering and factor on the indexed topology (vx__topology_hash), so
 * such a class would cost them a new pattern for nothing; this module
 * renumbers the network back onto the layout it had before the class. */
#include "topology_edit.h"

#include <string.h>

/* More vertices than this with changed ids: not a class of a few merges,
 * do not look for the renumbering (the search is quadratic in them). */
#define VX_LAYOUT_MAX_CHANGED 64

typedef struct vx__layout {
  int *r2w, *w2r; /* vertex of ref -> vertex of w and back, -1 unknown */
  int *b2r;       /* bond of w -> bond of ref, -1 unknown */
  int *r2b;       /* bond of ref -> bond of w */
  char *flip;     /* bond of w runs against its bond of ref */
} vx__layout;

/* Vertex v of ref at position p of cell c's cycle (the start of its p-th
 * edge); likewise for w. */
static int vx__cycle_vertex(const vx_network *net, size_t c, size_t p)
{
  return vx__edge_from(net, net->cell_edge[net->cell_start[c] + p]);
}

/* Offset k with w's cycle of cell c at position (p + k) mod L matching
 * ref's at p, from the first mapped vertex of ref's cycle; -1 if the cell
 * has no mapped vertex yet, -2 if the mapped vertex is not in w's cycle. */
static long vx__cycle_offset(const vx_network *w, const vx_network *ref, const vx__layout *m,
                             size_t c)
{
  size_t L = ref->cell_start[c + 1] - ref->cell_start[c], j, k;
  for (j = 0; j < L; j++) {
    int x = m->r2w[vx__cycle_vertex(ref, c, j)];
    if (x < 0) continue;
    for (k = 0; k < L; k++)
      if (vx__cycle_vertex(w, c, k) == x) return (long)((k + L - j) % L);
    return -2;
  }
  return -1;
}

/* Map the vertices: equal ids first, then the cycles of the cells.
 * Returns 1 if every vertex was mapped consistently. */
static int vx__layout_vertices(const vx_network *w, const vx_network *ref, vx__layout *m)
{
  int cw[VX_LAYOUT_MAX_CHANGED], cr[VX_LAYOUT_MAX_CHANGED];
  size_t i, j, nw = 0, nr = 0, open, c;
  for (i = 0; i < ref->nv; i++) {
    if (w->vid[i] == ref->vid[i]) {
      m->r2w[i] = m->w2r[i] = (int)i;
      continue;
    }
    m->r2w[i] = m->w2r[i] = -1;
    if (nw == VX_LAYOUT_MAX_CHANGED) return 0;
    cw[nw++] = (int)i;
    cr[nr++] = (int)i;
  }
  /* vertices that only changed slots keep their ids */
  for (i = 0; i < nw; i++)
    for (j = 0; j < nr; j++)
      if (m->r2w[cr[j]] < 0 && w->vid[cw[i]] == ref->vid[cr[j]]) {
        m->r2w[cr[j]] = cw[i];
        m->w2r[cw[i]] = cr[j];
        break;
      }
  /* the new vertices of the splits: by their place in the cells */
  for (open = 0, j = 0; j < nr; j++) open += m->r2w[cr[j]] < 0;
  while (open > 0) {
    size_t before = open;
    for (c = 0; c < ref->nc && open > 0; c++) {
      size_t L = ref->cell_start[c + 1] - ref->cell_start[c], p;
      long k = vx__cycle_offset(w, ref, m, c);
      if (k == -2) return 0;
      if (k < 0) continue;
      for (p = 0; p < L; p++) {
        int r = vx__cycle_vertex(ref, c, p), x = vx__cycle_vertex(w, c, (p + (size_t)k) % L);
        if (m->r2w[r] == x) continue;
        if (m->r2w[r] >= 0 || m->w2r[x] >= 0) return 0;
        m->r2w[r] = x;
        m->w2r[x] = r;
        open--;
      }
    }
    if (open == before) return 0;
  }
  return 1;
}

/* Map the bonds through the aligned cell cycles and check that every bond
 * of w joins the mapped ends of its bond of ref. */
static int vx__layout_bonds(const vx_network *w, const vx_network *ref, vx__layout *m)
{
  size_t c, b, nmap = 0;
  for (b = 0; b < ref->nb; b++) m->b2r[b] = m->r2b[b] = -1;
  for (c = 0; c < ref->nc; c++) {
    size_t s = ref->cell_start[c], L = ref->cell_start[c + 1] - s, p;
    long k = vx__cycle_offset(w, ref, m, c);
    if (k < 0) return 0;
    for (p = 0; p < L; p++) {
      int er = ref->cell_edge[s + p], ew = w->cell_edge[s + (p + (size_t)k) % L];
      int br = VX_EDGE_BOND(er), bw = VX_EDGE_BOND(ew);
      char f = VX_EDGE_REV(er) != VX_EDGE_REV(ew);
      if (m->b2r[bw] < 0 && m->r2b[br] < 0) {
        m->b2r[bw] = br;
        m->r2b[br] = bw;
        m->flip[bw] = f;
        nmap++;
      } else if (m->b2r[bw] != br || m->flip[bw] != f) {
        return 0;
      }
    }
  }
  if (nmap != ref->nb) return 0;
  for (b = 0; b < w->nb; b++) {
    int br = m->b2r[b], f = m->flip[b];
    if (m->w2r[w->bond_v[2 * b + f]] != ref->bond_v[2 * br] ||
        m->w2r[w->bond_v[2 * b + 1 - f]] != ref->bond_v[2 * br + 1])
      return 0;
  }
  return 1;
}

/* Renumber w by the map: every per-vertex and per-bond array permuted,
 * the flipped bonds' shifts negated (the unwrapped vector of a bond run
 * the other way is -l), and the structure arrays ref's. */
static void vx__layout_apply(vx_network *w, const vx_network *ref, const vx__layout *m,
                             char *tmp)
{
  size_t i, b;
  for (i = 0; i < vx__network_field_count; i++) {
    const vx__field *f = &vx__network_fields[i];
    size_t n = f->size * f->per, items, j;
    char *a = vx__field_data(w, f);
    if (f->kind == VX__PER_VERTEX) items = w->nv;
    else if (f->kind == VX__PER_BOND) items = w->nb;
    else continue;
    memcpy(tmp, a, items * n);
    for (j = 0; j < items; j++) {
      size_t from = f->kind == VX__PER_VERTEX ? (size_t)m->r2w[j] : (size_t)m->r2b[j];
      memcpy(a + j * n, tmp + from * n, n);
    }
  }
  memcpy(w->bond_v, ref->bond_v, 2 * w->nb * sizeof *w->bond_v);
  for (b = 0; b < w->nb; b++)
    if (m->flip[m->r2b[b]]) {
      w->bond_k[2 * b] = -w->bond_k[2 * b];
      w->bond_k[2 * b + 1] = -w->bond_k[2 * b + 1];
    }
  memcpy(w->cell_edge, ref->cell_edge, w->cell_start[w->nc] * sizeof *w->cell_edge);
}

vx_status vx__layout_restore(vx_network *w, const vx_network *ref, int *restored)
{
  vx__layout m;
  size_t i, nmax, width = 0;
  int *buf = NULL;
  char *tmp = NULL;
  *restored = 0;
  if (w->nv != ref->nv || w->nb != ref->nb || w->nc != ref->nc ||
      memcmp(w->cell_start, ref->cell_start, (w->nc + 1) * sizeof *w->cell_start) ||
      memcmp(w->cid, ref->cid, w->nc * sizeof *w->cid))
    return VX_OK;
  for (i = 0; i < vx__network_field_count; i++) {
    const vx__field *f = &vx__network_fields[i];
    /* an edge attribute other than the structure would need the cells'
     * rotation applied to it */
    if (f->kind == VX__PER_EDGE && f->offset != offsetof(struct vx_network, cell_edge))
      return VX_OK;
    if ((f->kind == VX__PER_VERTEX || f->kind == VX__PER_BOND) && f->size * f->per > width)
      width = f->size * f->per;
  }
  nmax = w->nv > w->nb ? w->nv : w->nb;
  buf = vx__malloc_array(2 * w->nv + 2 * w->nb + 1, sizeof(int));
  m.flip = vx__calloc(w->nb + 1, 1);
  tmp = vx__malloc_array(nmax + 1, width);
  if (!buf || !m.flip || !tmp) {
    vx__free(buf);
    vx__free(m.flip);
    vx__free(tmp);
    return vx__fail(VX_ERR_NOMEM, "out of memory restoring the index layout after a topology pass");
  }
  m.r2w = buf;
  m.w2r = buf + w->nv;
  m.b2r = buf + 2 * w->nv;
  m.r2b = buf + 2 * w->nv + w->nb;
  if (vx__layout_vertices(w, ref, &m) && vx__layout_bonds(w, ref, &m)) {
    vx__layout_apply(w, ref, &m, tmp);
    *restored = 1;
  }
  vx__free(buf);
  vx__free(m.flip);
  vx__free(tmp);
  return VX_OK;
}
