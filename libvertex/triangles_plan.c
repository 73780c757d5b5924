/* Triangulations of the periodic network (docs/triangles.md section 2):
 * the plan (which corners make which triangle: dual, one per vertex and
 * fans about high-order vertices; subcellular, one per cell corner) and
 * the geometry of one state (cell centroids, triangle edge vectors),
 * unwrapped exactly through the bonds' image shifts. */
#include "triangles_internal.h"

#include <math.h>
#include <string.h>

void vx__tri_plan_free(vx__plan *p)
{
  vx__free(p->edge_cell);
  vx__free(p->edge_pos);
  vx__free(p->corner_vertex);
  vx__free(p->corner_cell);
  vx__free(p->vertex_corner);
  vx__free(p->cell_start);
  vx__free(p->corner_edge);
  vx__free(p->cell_id);
  vx__free(p->vertex_id);
  vx__free(p->tri_ref);
  vx__free(p->tri_site);
  vx__free(p->tri_owner);
  vx__free(p->tri_id);
  vx__free(p->fan_start);
  vx__free(p->fan_corner);
  memset(p, 0, sizeof *p);
}

void vx__tri_geom_free(vx__geom *g)
{
  vx__free(g->e);
  vx__free(g->x0);
  vx__free(g->w);
  vx__free(g->cpos);
  vx__free(g->carea);
  vx__free(g->fanc);
  memset(g, 0, sizeof *g);
}

vx_status vx__tri_nomem(const char *what, size_t n)
{
  return vx__fail(VX_ERR_NOMEM, "out of memory allocating %s for %zu entries in the triangulation",
                  what, n);
}

/* Next corner counter-clockwise around the vertex of corner g: the cell
 * across the edge that enters g (a cell lies left of its CCW edges, so the
 * cell beyond the incoming edge follows counter-clockwise). */
int vx__tri_next_corner_ccw(const vx__plan *p, int g)
{
  int c = p->corner_cell[g];
  size_t s = p->cell_start[c], n = p->cell_start[c + 1] - s;
  size_t k = (size_t)g - s;
  int ein = p->corner_edge[s + (k + n - 1) % n];
  int tw = ein ^ 1;
  return (int)p->cell_start[p->edge_cell[tw]] + p->edge_pos[tw];
}

/* The corner of the cell across the edge of corner g, at the same vertex
 * (the twin edge ends at g's vertex). */
int vx__tri_corner_across(const vx__plan *p, int g)
{
  int tw = p->corner_edge[g] ^ 1, c = p->edge_cell[tw];
  size_t s = p->cell_start[c], n = p->cell_start[c + 1] - s;
  return (int)(s + ((size_t)p->edge_pos[tw] + 1) % n);
}

/* The corner and edge maps of a plan for @p net, shared by both kinds:
 * every directed edge's cell and position, every corner's vertex and cell,
 * one corner per vertex, and copies of the cell CSR and the stable ids. */
static vx_status vx__plan_index(vx__plan *p, vx_triangulation kind, const vx_network *net)
{
  size_t nc = net->nc, nv = net->nv, nb = net->nb, ncorner = net->cell_start[nc];
  size_t c, k, v;
  if (!VX_RESERVE(p->edge_cell, p->cap_edge_cell, 2 * nb) ||
      !VX_RESERVE(p->edge_pos, p->cap_edge_pos, 2 * nb))
    return vx__tri_nomem("edge maps", 2 * nb);
  if (!VX_RESERVE(p->corner_vertex, p->cap_corner_vertex, ncorner) ||
      !VX_RESERVE(p->corner_cell, p->cap_corner_cell, ncorner))
    return vx__tri_nomem("corners", ncorner);
  if (!VX_RESERVE(p->vertex_corner, p->cap_vertex, nv) ||
      !VX_RESERVE(p->vertex_id, p->cap_vertex_id, nv))
    return vx__tri_nomem("vertices", nv);
  if (!VX_RESERVE(p->cell_start, p->cap_cell_start, nc + 1) ||
      !VX_RESERVE(p->cell_id, p->cap_cell_id, nc) ||
      !VX_RESERVE(p->corner_edge, p->cap_corner_edge, ncorner))
    return vx__tri_nomem("cells", nc);
  memcpy(p->cell_start, net->cell_start, (nc + 1) * sizeof *p->cell_start);
  memcpy(p->cell_id, net->cid, nc * sizeof *p->cell_id);
  memcpy(p->vertex_id, net->vid, nv * sizeof *p->vertex_id);
  memcpy(p->corner_edge, net->cell_edge, ncorner * sizeof *p->corner_edge);
  for (v = 0; v < nv; v++) p->vertex_corner[v] = -1;
  for (k = 0; k < 2 * nb; k++) p->edge_cell[k] = -1;
  for (c = 0; c < nc; c++) {
    size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s;
    for (k = 0; k < n; k++) {
      int e = net->cell_edge[s + k];
      int u = vx__edge_from(net, e);
      p->edge_cell[e] = (int)c;
      p->edge_pos[e] = (int)k;
      p->corner_vertex[s + k] = u;
      p->corner_cell[s + k] = (int)c;
      p->vertex_corner[u] = (int)(s + k);
    }
  }
  for (k = 0; k < 2 * nb; k++)
    if (p->edge_cell[k] < 0)
      return vx__fail(VX_ERR_TOPOLOGY, "triangulation: directed edge %zu (bond %zu) is in no cell",
                      k, k / 2);
  p->kind = kind;
  p->nc = nc;
  p->nv = nv;
  p->nb = nb;
  p->ncorner = ncorner;
  p->version = net->topology_version;
  return VX_OK;
}

/* Subcellular: triangle g = (centroid, vertex of corner g, next vertex)
 * (docs/triangles.md section 2.3). */
static vx_status vx__plan_subcellular(vx__plan *p, const vx_network *net)
{
  size_t ntri = p->ncorner, c, k;
  if (!VX_RESERVE(p->tri_site, p->cap_tri_site, ntri) ||
      !VX_RESERVE(p->tri_owner, p->cap_tri_owner, ntri) ||
      !VX_RESERVE(p->tri_id, p->cap_tri_id, 3 * ntri))
    return vx__tri_nomem("triangles", ntri);
  for (c = 0; c < p->nc; c++) {
    size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s;
    for (k = 0; k < n; k++) {
      size_t g = s + k, g1 = s + (k + 1) % n;
      p->tri_site[g] = (int)c;
      p->tri_owner[g] = net->cid[c];
      p->tri_id[3 * g] = -1;
      p->tri_id[3 * g + 1] = net->vid[p->corner_vertex[g]];
      p->tri_id[3 * g + 2] = net->vid[p->corner_vertex[g1]];
    }
  }
  p->ntri = ntri;
  p->nfan = 0;
  return VX_OK;
}

/* Dual, first pass: the number of triangles, fans and fan corners (and
 * that the cells around every vertex close). */
static vx_status vx__plan_dual_count(const vx__plan *p, size_t *ntri, size_t *nfan, size_t *nfc)
{
  size_t v, t = 0, nf = 0, nc = 0;
  for (v = 0; v < p->nv; v++) {
    int g0 = p->vertex_corner[v], g = g0;
    size_t deg = 0;
    if (g0 < 0) continue;
    do {
      g = vx__tri_next_corner_ccw(p, g);
      deg++;
    } while (g != g0 && deg <= p->ncorner);
    if (g != g0)
      return vx__fail(VX_ERR_TOPOLOGY, "triangulation: the cells around vertex %zu do not close",
                      v);
    if (deg == 3) t += 1;
    else if (deg > 3) {
      t += deg;
      nf++;
      nc += deg;
    }
  }
  *ntri = t;
  *nfan = nf;
  *nfc = nc;
  return VX_OK;
}

/* Dual: one triangle per 3-fold vertex (corners ordered CCW,
 * docs/triangles.md section 2.2), an n-fold vertex fanned into n triangles
 * about the mean of its cell centroids (triangles-segga
 * createTriangleList); vertices with fewer than 3 cells give no triangle. */
static vx_status vx__plan_dual(vx__plan *p, const vx_network *net)
{
  size_t v, t = 0, nfan = 0, nfc = 0;
  vx_status st = vx__plan_dual_count(p, &t, &nfan, &nfc);
  if (st != VX_OK) return st;
  if (!VX_RESERVE(p->tri_site, p->cap_tri_site, t) ||
      !VX_RESERVE(p->tri_ref, p->cap_tri_ref, 3 * t) ||
      !VX_RESERVE(p->tri_owner, p->cap_tri_owner, t) ||
      !VX_RESERVE(p->tri_id, p->cap_tri_id, 3 * t))
    return vx__tri_nomem("triangles", t);
  if (!VX_RESERVE(p->fan_start, p->cap_fan, nfan + 1)) return vx__tri_nomem("fans", nfan + 1);
  if (!VX_RESERVE(p->fan_corner, p->cap_fan_corner, nfc + 1)) return vx__tri_nomem("fans", nfc + 1);
  t = 0;
  nfan = 0;
  nfc = 0;
  p->fan_start[0] = 0;
  for (v = 0; v < p->nv; v++) {
    int g0 = p->vertex_corner[v], g = g0, gs[3];
    size_t deg = 0, i;
    if (g0 < 0) continue;
    do {
      if (deg < 3) gs[deg] = g;
      g = vx__tri_next_corner_ccw(p, g);
      deg++;
    } while (g != g0);
    if (deg == 3) {
      for (i = 0; i < 3; i++) {
        p->tri_ref[3 * t + i] = gs[i];
        p->tri_id[3 * t + i] = net->cid[p->corner_cell[gs[i]]];
      }
      p->tri_site[t] = (int)v;
      p->tri_owner[t] = net->vid[v];
      t++;
    } else if (deg > 3) {
      size_t f0 = (size_t)p->fan_start[nfan];
      g = g0;
      for (i = 0; i < deg; i++) {
        p->fan_corner[f0 + i] = g;
        g = vx__tri_next_corner_ccw(p, g);
      }
      for (i = 0; i < deg; i++) {
        int ga = p->fan_corner[f0 + i], gb = p->fan_corner[f0 + (i + 1) % deg];
        p->tri_ref[3 * t] = -1 - (int)nfan;
        p->tri_ref[3 * t + 1] = ga;
        p->tri_ref[3 * t + 2] = gb;
        p->tri_id[3 * t] = -1;
        p->tri_id[3 * t + 1] = net->cid[p->corner_cell[ga]];
        p->tri_id[3 * t + 2] = net->cid[p->corner_cell[gb]];
        p->tri_site[t] = (int)v;
        p->tri_owner[t] = net->vid[v];
        t++;
      }
      nfc += deg;
      nfan++;
      p->fan_start[nfan] = (int)(f0 + deg);
    }
  }
  p->ntri = t;
  p->nfan = nfan;
  return VX_OK;
}

/* Build the plan of @p net: dual or subcellular (above). */
vx_status vx__tri_plan_build(vx__plan *p, vx_triangulation kind, const vx_network *net)
{
  vx_status st = vx__plan_index(p, kind, net);
  if (st != VX_OK) return st;
  if (kind == VX_TRIANGULATION_SUBCELLULAR) return vx__plan_subcellular(p, net);
  return vx__plan_dual(p, net);
}

/* Does @p net still have the topology the plan was built for? Equal counts
 * make every index of the plan valid; the version tells a change. */
int vx__tri_plan_matches(const vx__plan *p, const vx_network *net)
{
  return p->nc == net->nc && p->nv == net->nv && p->nb == net->nb &&
         p->ncorner == net->cell_start[net->nc] && p->version == net->topology_version;
}

/* Geometry of @p net on plan @p p. Cell polygons are unwrapped exactly by
 * walking their edges with the bonds' image shifts, relative to the cell's
 * first vertex; the centroid is the area-weighted one (docs/triangles.md section 2.1);
 * every corner stores the vector from its vertex to its cell's centroid,
 * so each dual triangle is built from vectors relative to one common
 * vertex and each subcellular triangle from its cell's polygon: no
 * minimum image anywhere. */
vx_status vx__tri_geom_build(vx__geom *g, const vx__plan *p, const vx_network *net)
{
  size_t c, k, t;
  if (!VX_RESERVE(g->e, g->cap_e, 4 * p->ntri) || !VX_RESERVE(g->x0, g->cap_x0, 2 * p->ntri))
    return vx__tri_nomem("triangle edges", p->ntri);
  if (!VX_RESERVE(g->w, g->cap_w, 2 * p->ncorner)) return vx__tri_nomem("corners", p->ncorner);
  if (!VX_RESERVE(g->cpos, g->cap_cpos, 2 * p->nc) || !VX_RESERVE(g->carea, g->cap_carea, p->nc))
    return vx__tri_nomem("cells", p->nc);
  if (!VX_RESERVE(g->fanc, g->cap_fan, 2 * p->nfan + 2)) return vx__tri_nomem("fans", p->nfan);
  for (c = 0; c < p->nc; c++) {
    size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s;
    double px = 0, py = 0, a2 = 0, cx = 0, cy = 0, l[2];
    int v0 = vx__edge_from(net, net->cell_edge[s]);
    for (k = 0; k < n; k++) {
      double qx, qy, cr;
      g->w[2 * (s + k)] = px;
      g->w[2 * (s + k) + 1] = py;
      vx__edge_vector(net, net->cell_edge[s + k], l);
      qx = px + l[0];
      qy = py + l[1];
      cr = px * qy - qx * py; /* a_k = r_k x r_k+1 */
      a2 += cr;
      cx += (px + qx) * cr;
      cy += (py + qy) * cr;
      px = qx;
      py = qy;
    }
    if (!(a2 > 0) || !isfinite(cx) || !isfinite(cy))
      return vx__fail(isfinite(a2) ? VX_ERR_TOPOLOGY : VX_ERR_NUMERIC,
                      "triangulation: cell %zu (id %ld) has area %g: no centroid", c, net->cid[c],
                      0.5 * a2);
    /* c = (1 / (6 A)) sum (r_k + r_k+1) a_k with 2 A = a2 (docs/triangles.md section 2.1) */
    cx /= 3.0 * a2;
    cy /= 3.0 * a2;
    g->carea[c] = 0.5 * a2;
    g->cpos[2 * c] = net->pos[2 * v0] + cx;
    g->cpos[2 * c + 1] = net->pos[2 * v0 + 1] + cy;
    for (k = 0; k < n; k++) {
      g->w[2 * (s + k)] = cx - g->w[2 * (s + k)];
      g->w[2 * (s + k) + 1] = cy - g->w[2 * (s + k) + 1];
    }
  }
  if (p->kind == VX_TRIANGULATION_SUBCELLULAR) {
    for (c = 0; c < p->nc; c++) {
      size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s;
      for (k = 0; k < n; k++) {
        size_t t0 = s + k, t1 = s + (k + 1) % n;
        double *e = g->e + 4 * t0;
        e[0] = -g->w[2 * t0];
        e[1] = -g->w[2 * t0 + 1];
        e[2] = -g->w[2 * t1];
        e[3] = -g->w[2 * t1 + 1];
        g->x0[2 * t0] = g->cpos[2 * c];
        g->x0[2 * t0 + 1] = g->cpos[2 * c + 1];
      }
    }
  } else {
    size_t f;
    for (f = 0; f < p->nfan; f++) {
      int i0 = p->fan_start[f], i1 = p->fan_start[f + 1], i;
      double sx = 0, sy = 0;
      for (i = i0; i < i1; i++) {
        sx += g->w[2 * p->fan_corner[i]];
        sy += g->w[2 * p->fan_corner[i] + 1];
      }
      g->fanc[2 * f] = sx / (i1 - i0);
      g->fanc[2 * f + 1] = sy / (i1 - i0);
    }
    for (t = 0; t < p->ntri; t++) {
      const int *r = p->tri_ref + 3 * t;
      const double *w0 = r[0] >= 0 ? g->w + 2 * r[0] : g->fanc + 2 * (-1 - r[0]);
      const double *w1 = g->w + 2 * r[1], *w2 = g->w + 2 * r[2];
      double *e = g->e + 4 * t;
      int v = p->tri_site[t];
      e[0] = w1[0] - w0[0];
      e[1] = w1[1] - w0[1];
      e[2] = w2[0] - w0[0];
      e[3] = w2[1] - w0[1];
      g->x0[2 * t] = net->pos[2 * v] + w0[0];
      g->x0[2 * t + 1] = net->pos[2 * v + 1] + w0[1];
    }
  }
  g->ntri = p->ntri;
  return VX_OK;
}

/* Check the geometry of a built state for non-finite values. */
vx_status vx__tri_geom_check(const vx__geom *g)
{
  size_t i;
  for (i = 0; i < 4 * g->ntri; i++)
    if (!isfinite(g->e[i]))
      return vx__fail(VX_ERR_NUMERIC, "triangulation: triangle %zu has a non-finite edge vector",
                      i / 4);
  return VX_OK;
}
