/* The triangle method (shared/design/triangles.md; paper Sec. III A-B and
 * App. B; Merkel et al., PRE 95, 032401 (2017)): dual and subcellular
 * triangulations of the periodic network, triangle shape, and the shear
 * decomposition V~ = DQ/Dt + T + C + E + D accumulated over a protocol run
 * or over recorded frames. Conventions chosen where triangles.md leaves a
 * choice are listed in docs/triangles.md. */
#include "network_internal.h"
#include "vertex/protocol.h"
#include "shape.h"
#include "vertex/topology.h"
#include "vertex/triangulation.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------
 * Constants */

/* Default options (docs/triangles.md gives the measured closure). */
#define VX_TRI_DEFAULT_GAUSS_POINTS 1
#define VX_TRI_DEFAULT_SUBSTEPS 1
#define VX_TRI_DEFAULT_FRAME_SUBSTEPS 100 /* triangles.md 7b: N >= 100 */
#define VX_TRI_MAX_GAUSS_POINTS 4
/* Per-triangle refinement of the Gauss scheme: strain per sub-interval and
 * the cap (closure measured in docs/triangles.md) */
#define VX_TRI_DEFAULT_FINE_STRAIN 0.05
#define VX_TRI_DEFAULT_MAX_FINE 256

/* Below this |q| (or anisotropy ratio x = |B|/|A|) the functions c(q),
 * (1 - c(q))/q^2, atanh(x)/x and its derivative are evaluated by their
 * Taylor series: the first omitted term is below 1e-15 there, and the
 * closed forms lose no more than 1e-12 relative to cancellation above it. */
#define VX_TRI_SERIES_Q 1e-2

/* The mirror convention (docs/triangles.md, [L]): an inverted triangle (area < 0)
 * has no decomposition S = e^s exp(q~) R(theta); the analyser gives it
 * q~ = M q~(M S) M with M = diag(1, -1), the elongation of its mirror image
 * mirrored back, and weights it by its signed area. With that, the
 * per-triangle identity v~ = dq~/dt + j holds for it as well (conjugate
 * the identity of the mirror triangle by M), A q~ -> 0 from both sides as
 * A -> 0 (Q stays continuous when a triangle inverts), and the
 * decomposition closes; the shear such triangles carry is reported
 * (inverted_shear). */

/* |B|/|A| below this gives q~ = (conformal rotation of (c, d)) / |A|^2:
 * atanh(x)/x = 1 + x^2/3 + ... differs from 1 by less than 1e-16 there. */
#define VX_TRI_SMALL_ANISOTROPY 1e-8

/* ------------------------------------------------------------------------
 * Single triangle (triangles.md 3)
 *
 * Edge vectors E = [E1, E2] (columns) from corner 0, stored as
 * e[0] = E1x, e[1] = E1y, e[2] = E2x, e[3] = E2y. */

typedef struct {
  double area;  /* signed area, = det S (unit-area reference) */
  double q[2];  /* elongation q~ (xx, xy); mirror convention for area < 0, 0 for 0 */
  double qn;    /* |q~| */
  double theta; /* orientation angle */
} vx__shape_t;

/* S = E C^-1 with the unit-area equilateral reference C of triangles.md 3.1
 * (side 2/3^{1/4}, corners at the origin, upper-left, lower-left), in
 * TissueMiner's component form (ShearFunctions.R::calcStateProps);
 * S = e^s exp(q~) R(theta) decomposed by the conformal split of
 * triangles.md 3.3: theta = atan2(b, a), |q~| = atanh(|B|/|A|),
 * 2 phi = theta + atan2(d, c). A clockwise (inverted) triangle has no such
 * decomposition (pitfall 10.1); it gets the elongation of its mirror image
 * mirrored back (the mirror convention above); a degenerate one (area 0)
 * gets 0. */
static void vx__shape(const double *e, int want_theta, vx__shape_t *out)
{
  const double k = 0.37991784282579627; /* 1 / (2 3^{1/4}) */
  const double k3 = 0.6580370064762462; /* sqrt(3) / (2 3^{1/4}) */
  double sxx = -k * (e[0] + e[2]), sxy = k3 * (e[0] - e[2]);
  double syx = -k * (e[1] + e[3]), syy = k3 * (e[1] - e[3]);
  double a = 0.5 * (sxx + syy), b = 0.5 * (syx - sxy);
  double c = 0.5 * (sxx - syy), d = 0.5 * (sxy + syx);
  double na2, nb, na, f, ar, my = 1;
  out->area = 0.5 * (e[0] * e[3] - e[1] * e[2]);
  out->theta = 0;
  out->q[0] = out->q[1] = out->qn = 0;
  if (!(out->area != 0) || !isfinite(out->area)) return;
  ar = out->area;
  if (ar < 0) {
    /* inverted: the elongation of the mirror image (y -> -y, which swaps
     * the conformal and anti-conformal parts), mirrored back */
    double t0 = a, t1 = b;
    a = c;
    b = -d;
    c = t0;
    d = -t1;
    ar = -ar;
    my = -1;
  }
  na2 = a * a + b * b;
  if (want_theta) out->theta = atan2(b, a);
  na = sqrt(na2);
  nb = sqrt(c * c + d * d);
  if (nb < VX_TRI_SMALL_ANISOTROPY * na) {
    f = 1.0 / na2;
    out->qn = nb / na;
  } else {
    /* |q~| = 1/2 ln[(|A|+|B|)/(|A|-|B|)] with |A|^2 - |B|^2 = det S = area
     * taken from the cross product, accurate for slivers (pitfall 10.2) */
    out->qn = 0.5 * log((na + nb) * (na + nb) / ar);
    f = out->qn / (na * nb);
  }
  /* (cos 2phi, sin 2phi) = (a c - b d, a d + b c) / (|A| |B|) */
  out->q[0] = f * (a * c - b * d);
  out->q[1] = my * f * (a * d + b * c);
}

/* c(q) = tanh(2q)/(2q) (triangles.md 4). */
static double vx__c(double q)
{
  double q2 = q * q;
  if (q < VX_TRI_SERIES_Q) return 1.0 - q2 * (4.0 / 3.0 - q2 * (32.0 / 15.0 - q2 * (1088.0 / 315.0)));
  return tanh(2.0 * q) / (2.0 * q);
}

/* (1 - c(q)) / q^2, regular at q = 0 (mean-field term (1 - C) Phi'). */
static double vx__one_minus_c_over_q2(double q)
{
  double q2 = q * q;
  if (q < VX_TRI_SERIES_Q)
    return 4.0 / 3.0 - q2 * (32.0 / 15.0 - q2 * (1088.0 / 315.0 - q2 * (15872.0 / 2835.0)));
  return (1.0 - tanh(2.0 * q) / (2.0 * q)) / q2;
}

/* wrap(x) = arg(e^{ix}) in (-pi, pi] (triangles.md 1). */
static double vx__wrap(double x) { return atan2(sin(x), cos(x)); }

/* ------------------------------------------------------------------------
 * Triangulation of a network: the plan (topology only) and the geometry
 * (one state). */

typedef struct {
  vx_triangulation kind;
  size_t nc, nv, nb, ncorner, ntri, nfan;
  unsigned long version;
  /* directed edge e -> its cell and its position in the cell (2 nb) */
  int *edge_cell, *edge_pos;
  size_t cap_edge_cell, cap_edge_pos;
  /* global corner g = cell_start[c] + k: its vertex and cell (ncorner) */
  int *corner_vertex, *corner_cell;
  size_t cap_corner_vertex, cap_corner_cell;
  /* copies of the network's cell CSR (nc + 1, ncorner) and stable ids
   * (nc, nv), so that a plan outlives its network (frames) */
  size_t *cell_start;
  int *corner_edge;
  long *cell_id, *vertex_id;
  size_t cap_cell_start, cap_corner_edge, cap_cell_id, cap_vertex_id;
  /* one corner per vertex (nv): where the walk around a vertex starts */
  int *vertex_corner;
  size_t cap_vertex;
  /* dual: corner refs of each triangle (3 ntri): g >= 0 is the centroid
   * seen from the corner's vertex, -1 - f the centre of fan f; both
   * kinds: the vertex (dual) or cell (subcellular) index of triangle t */
  int *tri_ref, *tri_site;
  long *tri_owner, *tri_id; /* ids for vx_analyser_triangle(): 1 and 3 per triangle */
  size_t cap_tri_ref, cap_tri_site, cap_tri_owner, cap_tri_id;
  /* fans of high-order vertices (dual): CSR of corners */
  int *fan_start, *fan_corner;
  size_t cap_fan, cap_fan_corner;
} vx__plan;

typedef struct {
  size_t ntri;
  double *e;    /* 4 ntri: edge vectors */
  double *x0;   /* 2 ntri: corner 0, absolute */
  size_t cap_e, cap_x0;
  double *w;    /* 2 ncorner: from the corner's vertex to its cell's centroid */
  size_t cap_w;
  double *cpos; /* 2 nc: cell centroids, absolute */
  double *carea;
  size_t cap_cpos, cap_carea;
  double *fanc; /* 2 nfan: fan centre from its vertex */
  size_t cap_fan;
} vx__geom;


static void vx__plan_free(vx__plan *p)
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

static void vx__geom_free(vx__geom *g)
{
  vx__free(g->e);
  vx__free(g->x0);
  vx__free(g->w);
  vx__free(g->cpos);
  vx__free(g->carea);
  vx__free(g->fanc);
  memset(g, 0, sizeof *g);
}

static vx_status vx__nomem(const char *what, size_t n)
{
  return vx__fail(VX_ERR_NOMEM, "out of memory allocating %s for %zu entries in the triangulation",
                  what, n);
}

/* Next corner counter-clockwise around the vertex of corner g: the cell
 * across the edge that enters g (a cell lies left of its CCW edges, so the
 * cell beyond the incoming edge follows counter-clockwise). */
static int vx__next_corner_ccw(const vx__plan *p, int g)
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
static int vx__corner_across(const vx__plan *p, int g)
{
  int tw = p->corner_edge[g] ^ 1, c = p->edge_cell[tw];
  size_t s = p->cell_start[c], n = p->cell_start[c + 1] - s;
  return (int)(s + ((size_t)p->edge_pos[tw] + 1) % n);
}

/* Build the plan of @p net. Dual: one triangle per 3-fold vertex (corners
 * ordered CCW, triangles.md 2.2), an n-fold vertex fanned into n triangles
 * about the mean of its cell centroids (triangles-segga createTriangleList);
 * vertices with fewer than 3 cells give no triangle. Subcellular: triangle
 * g = (centroid, vertex of corner g, next vertex) (triangles.md 2.3). */
static vx_status vx__plan_build(vx__plan *p, vx_triangulation kind, const vx_network *net)
{
  size_t nc = net->nc, nv = net->nv, nb = net->nb, ncorner = net->cell_start[nc];
  size_t c, k, v, t = 0, nfan = 0, nfc = 0;
  if (!VX_RESERVE(p->edge_cell, p->cap_edge_cell, 2 * nb) ||
      !VX_RESERVE(p->edge_pos, p->cap_edge_pos, 2 * nb))
    return vx__nomem("edge maps", 2 * nb);
  if (!VX_RESERVE(p->corner_vertex, p->cap_corner_vertex, ncorner) ||
      !VX_RESERVE(p->corner_cell, p->cap_corner_cell, ncorner))
    return vx__nomem("corners", ncorner);
  if (!VX_RESERVE(p->vertex_corner, p->cap_vertex, nv) ||
      !VX_RESERVE(p->vertex_id, p->cap_vertex_id, nv))
    return vx__nomem("vertices", nv);
  if (!VX_RESERVE(p->cell_start, p->cap_cell_start, nc + 1) ||
      !VX_RESERVE(p->cell_id, p->cap_cell_id, nc) ||
      !VX_RESERVE(p->corner_edge, p->cap_corner_edge, ncorner))
    return vx__nomem("cells", nc);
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
  if (kind == VX_TRIANGULATION_SUBCELLULAR) {
    size_t ntri = ncorner;
    if (!VX_RESERVE(p->tri_site, p->cap_tri_site, ntri) ||
        !VX_RESERVE(p->tri_owner, p->cap_tri_owner, ntri) ||
        !VX_RESERVE(p->tri_id, p->cap_tri_id, 3 * ntri))
      return vx__nomem("triangles", ntri);
    for (c = 0; c < nc; c++) {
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
  /* dual: count triangles and fans first */
  for (v = 0; v < nv; v++) {
    int g0 = p->vertex_corner[v], g = g0;
    size_t deg = 0;
    if (g0 < 0) continue;
    do {
      g = vx__next_corner_ccw(p, g);
      deg++;
    } while (g != g0 && deg <= ncorner);
    if (g != g0)
      return vx__fail(VX_ERR_TOPOLOGY, "triangulation: the cells around vertex %zu do not close",
                      v);
    if (deg == 3) t += 1;
    else if (deg > 3) {
      t += deg;
      nfan++;
      nfc += deg;
    }
  }
  if (!VX_RESERVE(p->tri_site, p->cap_tri_site, t) ||
      !VX_RESERVE(p->tri_ref, p->cap_tri_ref, 3 * t) ||
      !VX_RESERVE(p->tri_owner, p->cap_tri_owner, t) ||
      !VX_RESERVE(p->tri_id, p->cap_tri_id, 3 * t))
    return vx__nomem("triangles", t);
  if (!VX_RESERVE(p->fan_start, p->cap_fan, nfan + 1)) return vx__nomem("fans", nfan + 1);
  if (!VX_RESERVE(p->fan_corner, p->cap_fan_corner, nfc + 1)) return vx__nomem("fans", nfc + 1);
  t = 0;
  nfan = 0;
  nfc = 0;
  p->fan_start[0] = 0;
  for (v = 0; v < nv; v++) {
    int g0 = p->vertex_corner[v], g = g0, gs[3];
    size_t deg = 0, i;
    if (g0 < 0) continue;
    do {
      if (deg < 3) gs[deg] = g;
      g = vx__next_corner_ccw(p, g);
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
        g = vx__next_corner_ccw(p, g);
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

/* Does @p net still have the topology the plan was built for? Equal counts
 * make every index of the plan valid; the version tells a change. */
static int vx__plan_matches(const vx__plan *p, const vx_network *net)
{
  return p->nc == net->nc && p->nv == net->nv && p->nb == net->nb &&
         p->ncorner == net->cell_start[net->nc] && p->version == net->topology_version;
}

/* Geometry of @p net on plan @p p. Cell polygons are unwrapped exactly by
 * walking their edges with the bonds' image shifts, relative to the cell's
 * first vertex; the centroid is the area-weighted one (triangles.md 2.1);
 * every corner stores the vector from its vertex to its cell's centroid,
 * so each dual triangle is built from vectors relative to one common
 * vertex and each subcellular triangle from its cell's polygon: no
 * minimum image anywhere. */
static vx_status vx__geom_build(vx__geom *g, const vx__plan *p, const vx_network *net)
{
  size_t c, k, t;
  if (!VX_RESERVE(g->e, g->cap_e, 4 * p->ntri) || !VX_RESERVE(g->x0, g->cap_x0, 2 * p->ntri))
    return vx__nomem("triangle edges", p->ntri);
  if (!VX_RESERVE(g->w, g->cap_w, 2 * p->ncorner)) return vx__nomem("corners", p->ncorner);
  if (!VX_RESERVE(g->cpos, g->cap_cpos, 2 * p->nc) || !VX_RESERVE(g->carea, g->cap_carea, p->nc))
    return vx__nomem("cells", p->nc);
  if (!VX_RESERVE(g->fanc, g->cap_fan, 2 * p->nfan + 2)) return vx__nomem("fans", p->nfan);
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
    /* c = (1 / (6 A)) sum (r_k + r_k+1) a_k with 2 A = a2 (triangles.md 2.1) */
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

/* ------------------------------------------------------------------------
 * Patch averages and their rates */

/* Area-weighted mean elongation Q = sum A q~ / sum A (triangles.md 3.4),
 * signed areas (the tiling, Stokes: sum A = det h), inverted triangles with
 * the mirror convention (see the constants above). */
static void vx__mean_q(size_t ntri, const double *e, double *W, double Q[2], size_t *ninv)
{
  double w = 0, qx = 0, qy = 0;
  size_t t, inv = 0;
  vx__shape_t sh;
  for (t = 0; t < ntri; t++) {
    vx__shape(e + 4 * t, 0, &sh);
    w += sh.area;
    qx += sh.area * sh.q[0];
    qy += sh.area * sh.q[1];
    if (!(sh.area > 0)) inv++;
  }
  *W = w;
  Q[0] = w != 0 ? qx / w : 0;
  Q[1] = w != 0 ? qy / w : 0;
  if (ninv) *ninv = inv;
}

/* Increments of one continuous interval. */
typedef struct {
  double total[2]; /* V~ dt */
  double rot;      /* Omega dt */
  double cor[2];   /* J dt (corotational term of DQ/Dt) */
  double crc[2];   /* (<j> - J) dt */
  double cagc[2];  /* -(<u q~> - <u> Q) dt */
  double inv[2];   /* V~ dt of triangles without elongation (area <= 0) */
} vx__incr;

/* Scratch of the integration (kept by the analyser, regrown only when the
 * triangle count grows). */
typedef struct {
  int *nfine;  /* per triangle: own sub-intervals (0: the coarse nodes) */
  double *qs;  /* (s, Qxx, Qxy) at the ends and coarse nodes */
  size_t cap_nfine, cap_qs;
} vx__work;

/* Per-triangle rates at a point s of the linear path E(s) = E0 + s dE
 * (rates per unit s), triangles.md 4: L = dE E^-1, u = tr L,
 * omega = rotang L, v~ = symtl L, all carried times the area since
 * A L = dE adj(E) / 2 stays finite for slivers; for A > 0 also q~, its
 * rate dq~/ds and j = v~ - dq~/ds, which is the j of identity (iii),
 * j = 2 [c omega + (1 - c) phi'] (q~xy, -q~xx) (TissueMiner
 * ShearByCellEvents3.R, Paijmans), without its transcendental factors:
 * with the conformal split S = [[a, -b], [b, a]] + [[c, d], [d, -c]]
 * (linear in s), alpha = |A|, beta = |B|, x = beta / alpha,
 * q~ = G(x) / alpha^2 (a c - b d, a d + b c) with G = atanh(x) / x, and
 * dq~/ds follows by the chain rule (1 - x^2 = area / alpha^2). */
typedef struct {
  double area, av[2], ao, au; /* A, A v~, A omega, A u */
  int good;                   /* area != 0: q~ defined (mirror convention if < 0) */
  int inverted;               /* area < 0 */
  double q[2], aj[2], ap[2];  /* q~, A j, A u q~ */
} vx__teval;

static void vx__tri_eval(const double *e0, const double *de, double s, vx__teval *o)
{
  const double k = 0.37991784282579627, k3 = 0.6580370064762462; /* as vx__shape */
  double e[4], lxx, lxy, lyx, lyy;
  double sxx, sxy, syx, syy, dxx, dxy, dyx, dyy, a, b, c, d, a1, b1, c1, d1, ar, my = 1;
  double al2, be2, al, be, ial, ial2, iarea, x, inv1mx2, qn, G, H, F, F1, pa, pb, xx1;
  double n1, n2, n1d, n2d, dq0, dq1;
  int i;
  for (i = 0; i < 4; i++) e[i] = e0[i] + s * de[i];
  lxx = 0.5 * (de[0] * e[3] - de[2] * e[1]);
  lxy = 0.5 * (de[2] * e[0] - de[0] * e[2]);
  lyx = 0.5 * (de[1] * e[3] - de[3] * e[1]);
  lyy = 0.5 * (de[3] * e[0] - de[1] * e[2]);
  o->au = lxx + lyy;
  o->ao = 0.5 * (lyx - lxy);
  o->av[0] = 0.5 * (lxx - lyy);
  o->av[1] = 0.5 * (lxy + lyx);
  o->area = 0.5 * (e[0] * e[3] - e[1] * e[2]);
  o->good = o->area != 0 && isfinite(o->area);
  o->inverted = o->area < 0;
  o->q[0] = o->q[1] = o->aj[0] = o->aj[1] = o->ap[0] = o->ap[1] = 0;
  if (!o->good) return;
  /* S = E C^-1 and dS/ds = dE C^-1 (vx__shape), conformal split */
  sxx = -k * (e[0] + e[2]);
  sxy = k3 * (e[0] - e[2]);
  syx = -k * (e[1] + e[3]);
  syy = k3 * (e[1] - e[3]);
  dxx = -k * (de[0] + de[2]);
  dxy = k3 * (de[0] - de[2]);
  dyx = -k * (de[1] + de[3]);
  dyy = k3 * (de[1] - de[3]);
  a = 0.5 * (sxx + syy);
  b = 0.5 * (syx - sxy);
  c = 0.5 * (sxx - syy);
  d = 0.5 * (sxy + syx);
  a1 = 0.5 * (dxx + dyy);
  b1 = 0.5 * (dyx - dxy);
  c1 = 0.5 * (dxx - dyy);
  d1 = 0.5 * (dxy + dyx);
  ar = o->area;
  if (o->inverted) {
    /* the mirror image (mirror convention): conformal and anti-conformal parts
     * swap, (a, b, c, d) -> (c, -d, a, -b); the result is mirrored back */
    double t0 = a, t1 = b;
    a = c;
    b = -d;
    c = t0;
    d = -t1;
    t0 = a1;
    t1 = b1;
    a1 = c1;
    b1 = -d1;
    c1 = t0;
    d1 = -t1;
    ar = -ar;
    my = -1;
  }
  al2 = a * a + b * b;
  be2 = c * c + d * d;
  al = sqrt(al2);
  be = sqrt(be2);
  ial = 1.0 / al;
  ial2 = ial * ial;
  iarea = 1.0 / ar;
  x = be * ial;
  inv1mx2 = al2 * iarea; /* 1 / (1 - x^2), since alpha^2 - beta^2 = area */
  n1 = a * c - b * d;
  n2 = a * d + b * c;
  n1d = a1 * c + a * c1 - b1 * d - b * d1;
  n2d = a1 * d + a * d1 + b1 * c + b * c1;
  if (x < VX_TRI_SERIES_Q) {
    /* G(x) = atanh(x)/x and H(x) = G'(x)/x = (1/(1 - x^2) - G)/x^2 by
     * their series (first omitted terms ~1e-16) */
    double x2 = x * x;
    G = 1.0 + x2 * (1.0 / 3.0 + x2 * (1.0 / 5.0 + x2 * (1.0 / 7.0)));
    H = 2.0 / 3.0 + x2 * (4.0 / 5.0 + x2 * (6.0 / 7.0 + x2 * (8.0 / 9.0)));
  } else {
    /* |q~| = atanh(x) = 1/2 ln[(alpha + beta)^2 / area] (vx__shape) */
    double ix = al / be;
    qn = 0.5 * log((al + be) * (al + be) * iarea);
    G = qn * ix;
    H = (inv1mx2 - G) * ix * ix;
  }
  pa = a * a1 + b * b1;                      /* alpha alpha' */
  pb = c * c1 + d * d1;                      /* beta beta' */
  xx1 = (pb * al2 - be2 * pa) * ial2 * ial2; /* x x' */
  F = G * ial2;
  F1 = (H * xx1 - 2.0 * G * pa * ial2) * ial2;
  o->q[0] = F * n1;
  o->q[1] = my * F * n2;
  dq0 = F1 * n1 + F * n1d;
  dq1 = my * (F1 * n2 + F * n2d);
  /* A j = A v~ - A dq~/ds (identity (iii): v~ = dq~/dt + j) */
  o->aj[0] = o->av[0] - o->area * dq0;
  o->aj[1] = o->av[1] - o->area * dq1;
  o->ap[0] = o->au * o->q[0];
  o->ap[1] = o->au * o->q[1];
}

/* Integrals of the per-triangle terms, each divided by the patch area
 * W(s): j, u (q~ - Q), and (diagnostic) V~ of the inverted triangles. */
typedef struct {
  double j[2], p[2], vi[2];
} vx__local;

static void vx__local_add(vx__local *l, const vx__teval *t, double f)
{
  if (!t->good || t->inverted) {
    l->vi[0] += f * t->av[0];
    l->vi[1] += f * t->av[1];
  }
  l->j[0] += f * t->aj[0];
  l->j[1] += f * t->aj[1];
}

/* Gauss-Legendre nodes and weights on [0, 1]. */
static void vx__gauss(int n, double *x, double *w)
{
  switch (n) {
  case 1:
    x[0] = 0.5;
    w[0] = 1.0;
    break;
  case 2:
    x[0] = 0.5 - 0.28867513459481287; /* 1/(2 sqrt 3) */
    x[1] = 0.5 + 0.28867513459481287;
    w[0] = w[1] = 0.5;
    break;
  case 3:
    x[0] = 0.5 - 0.38729833462074170; /* sqrt(3/5)/2 */
    x[1] = 0.5;
    x[2] = 0.5 + 0.38729833462074170;
    w[0] = w[2] = 5.0 / 18.0;
    w[1] = 4.0 / 9.0;
    break;
  default:
    x[0] = 0.5 - 0.43056815579702629;
    x[1] = 0.5 - 0.16999052179242813;
    x[2] = 0.5 + 0.16999052179242813;
    x[3] = 0.5 + 0.43056815579702629;
    w[0] = w[3] = 0.17392742256872693;
    w[1] = w[2] = 0.32607257743127307;
    break;
  }
}

/* Gauss scheme over [0, 1] (triangles.md 4, 6.1: the exact rates along the
 * linear path of 7b/7c):
 *   V~ = <v~>, Omega = <omega>, Q = <q~>, U = <u>,
 *   dQ/ds = <v~ - j> + <u (q~ - Q)>, 2 Phi' = (Qxx dQxy - Qxy dQxx) / |Q|^2,
 *   J = 2 [C Omega + (1 - C) Phi'] (Qxy, -Qxx), C = c(|Q|),
 *   crc = <j> - J, cagc = -<u (q~ - Q)>, DQ/Dt = (Q(1) - Q(0)) + int J,
 * with <x> = sum_n A_n x_n / W and W(s) = sum_n A_n(s), a quadratic in s
 * known exactly. V~ and Omega have numerators constant in s and are
 * integrated exactly (below). The mean-field term J is integrated on the
 * coarse nodes (npts Gauss points on each of nsub sub-intervals). The
 * per-triangle terms (j, u (q~ - Q)) are integrated on each triangle's own
 * sub-intervals, as many as its strain over the interval needs
 * (fine_strain per sub-interval, at most max_fine), with Q(s) interpolated
 * linearly between the coarse nodes and the end points. The closure
 * residual V~ - dQ - J - crc - cagc = sum_n int A_n [v~_n - j_n + u_n (q~_n
 * - Q)] / W ds - dQ (J cancels) has the integrand dQ/ds exactly (identity
 * (iii) per triangle), so it is a sum of per-triangle quadrature errors,
 * each controlled by that triangle's sub-intervals: the few triangles that
 * move a lot after a T1 are refined without refining the rest.
 * q0, q1: Q at s = 0 and 1. */
static vx_status vx__integrate_gauss(vx__work *wk, int npts, int nsub, double fine_strain,
                                     int max_fine, size_t ntri, const double *e0,
                                     const double *e1, const double q0[2], const double q1[2],
                                     vx__incr *acc)
{
  double x[VX_TRI_MAX_GAUSS_POINTS], w[VX_TRI_MAX_GAUSS_POINTS], h = 1.0 / nsub;
  double W0 = 0, W1 = 0, W2 = 0, Va[2] = {0, 0}, Oa = 0;
  vx__local loc = {{0, 0}, {0, 0}, {0, 0}};
  size_t t, nn = (size_t)nsub * (size_t)npts, jn = 0;
  int k, i, any_fine = 0;
  vx__gauss(npts, x, w);
  if (!VX_RESERVE(wk->nfine, wk->cap_nfine, ntri) || !VX_RESERVE(wk->qs, wk->cap_qs, 3 * (nn + 2)))
    return vx__nomem("integration scratch", ntri);
  /* Q(s) at the nodes, with the end points, for the interpolation */
  wk->qs[0] = 0;
  wk->qs[1] = q0[0];
  wk->qs[2] = q0[1];
  for (k = 0; k < nsub; k++) {
    for (i = 0; i < npts; i++) {
      double s = (k + x[i]) * h, wgt = w[i] * h, Ws = W0 + s * (W1 + s * W2);
      double O = 0, Q[2] = {0, 0}, J[2] = {0, 0}, Vg[2] = {0, 0}, Pq[2] = {0, 0}, Uq = 0;
      double P[2] = {0, 0}, U = 0;
      vx__local nodeloc = {{0, 0}, {0, 0}, {0, 0}};
      for (t = 0; t < ntri; t++) {
        const double *a = e0 + 4 * t, *b = e1 + 4 * t;
        double de[4] = {b[0] - a[0], b[1] - a[1], b[2] - a[2], b[3] - a[3]};
        vx__teval te;
        if (k == 0 && i == 0) {
          /* first node: W(s) = W0 + W1 s + W2 s^2 (exact) and the strain
           * of the triangle, max(|F - I|, |I - F^-1|) (Frobenius) with
           * F = E1 E0^-1: |F - I| = |dE adj(E0)| / det E0 */
          double d0 = a[0] * a[3] - a[1] * a[2], d1 = b[0] * b[3] - b[1] * b[2], n2a, n2b, r2;
          double lim = fine_strain * nsub, u0, u1, u2, u3;
          int m;
          W0 += 0.5 * d0;
          W1 += 0.5 * (de[0] * a[3] - de[1] * a[2] + a[0] * de[3] - a[1] * de[2]);
          W2 += 0.5 * (de[0] * de[3] - de[1] * de[2]);
          u0 = de[0] * a[3] - de[2] * a[1];
          u1 = de[2] * a[0] - de[0] * a[2];
          u2 = de[1] * a[3] - de[3] * a[1];
          u3 = de[3] * a[0] - de[1] * a[2];
          n2a = u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3;
          /* A L(s) = dE adj(E0 + s dE) / 2 = dE adj(E0) / 2 + s det(dE) I / 2:
           * its shear and rotation parts do not depend on s */
          Va[0] += 0.25 * (u0 - u3);
          Va[1] += 0.25 * (u1 + u2);
          Oa += 0.25 * (u2 - u1);
          u0 = de[0] * b[3] - de[2] * b[1];
          u1 = de[2] * b[0] - de[0] * b[2];
          u2 = de[1] * b[3] - de[3] * b[1];
          u3 = de[3] * b[0] - de[1] * b[2];
          n2b = u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3;
          if (!(d0 > 0) || !(d1 > 0)) {
            m = max_fine; /* inverted or degenerate at an end: finest */
          } else if (n2a <= lim * lim * d0 * d0 && n2b <= lim * lim * d1 * d1) {
            m = 0; /* the coarse nodes suffice */
          } else {
            r2 = n2a / (d0 * d0) > n2b / (d1 * d1) ? n2a / (d0 * d0) : n2b / (d1 * d1);
            m = r2 >= (fine_strain * max_fine) * (fine_strain * max_fine)
                    ? max_fine
                    : (int)ceil(sqrt(r2) / fine_strain);
            if (m <= nsub) m = 0;
          }
          wk->nfine[t] = m;
          if (m) any_fine = 1;
        }
        vx__tri_eval(a, de, s, &te);
        O += te.ao;
        U += te.au;
        if (te.good) {
          Q[0] += te.area * te.q[0];
          Q[1] += te.area * te.q[1];
          P[0] += te.ap[0];
          P[1] += te.ap[1];
          J[0] += te.aj[0];
          J[1] += te.aj[1];
          Vg[0] += te.av[0];
          Vg[1] += te.av[1];
        }
        if (wk->nfine[t] == 0) {
          /* u (q~ - Q) needs Q at this node: keep sum A u q~ and sum A u */
          vx__local_add(&nodeloc, &te, 1.0);
          Pq[0] += te.ap[0];
          Pq[1] += te.ap[1];
          Uq += te.au;
        }
      }
      if (k == 0 && i == 0) Ws = W0 + s * (W1 + s * W2);
      if (Ws == 0) continue;
      {
        double qm[2] = {Q[0] / Ws, Q[1] / Ws}, um = U / Ws, om = O / Ws, md[2], qn, kbar;
        double jbar[2], f = wgt / Ws;
        for (t = 0; t < 2; t++) md[t] = (Vg[t] - J[t]) / Ws + P[t] / Ws - um * qm[t];
        qn = sqrt(qm[0] * qm[0] + qm[1] * qm[1]);
        /* (1 - C) Phi' = (1 - C)/|Q|^2 (Qxx dQxy - Qxy dQxx) / 2 */
        kbar = vx__c(qn) * om + vx__one_minus_c_over_q2(qn) * 0.5 * (qm[0] * md[1] - qm[1] * md[0]);
        jbar[0] = 2.0 * kbar * qm[1];
        jbar[1] = -2.0 * kbar * qm[0];
        for (t = 0; t < 2; t++) {
          acc->cor[t] += wgt * jbar[t];
          acc->crc[t] -= wgt * jbar[t];
          loc.vi[t] += f * nodeloc.vi[t];
          loc.j[t] += f * nodeloc.j[t];
          loc.p[t] += f * (Pq[t] - Uq * qm[t]);
        }
        jn++;
        wk->qs[3 * jn] = s;
        wk->qs[3 * jn + 1] = qm[0];
        wk->qs[3 * jn + 2] = qm[1];
      }
    }
  }
  jn++;
  wk->qs[3 * jn] = 1.0;
  wk->qs[3 * jn + 1] = q1[0];
  wk->qs[3 * jn + 2] = q1[1];
  /* the triangles that need their own sub-intervals */
  for (t = 0; any_fine && t < ntri; t++) {
    const double *a = e0 + 4 * t, *b = e1 + 4 * t;
    double de[4] = {b[0] - a[0], b[1] - a[1], b[2] - a[2], b[3] - a[3]}, hf;
    int m = wk->nfine[t];
    size_t seg = 0;
    if (m == 0) continue;
    hf = 1.0 / m;
    for (k = 0; k < m; k++)
      for (i = 0; i < npts; i++) {
        double s = (k + x[i]) * hf, Ws = W0 + s * (W1 + s * W2), f = w[i] * hf, qi[2], u;
        vx__teval te;
        if (Ws == 0) continue;
        while (seg + 1 < jn && wk->qs[3 * (seg + 1)] < s) seg++;
        u = (s - wk->qs[3 * seg]) / (wk->qs[3 * (seg + 1)] - wk->qs[3 * seg]);
        qi[0] = wk->qs[3 * seg + 1] + u * (wk->qs[3 * seg + 4] - wk->qs[3 * seg + 1]);
        qi[1] = wk->qs[3 * seg + 2] + u * (wk->qs[3 * seg + 5] - wk->qs[3 * seg + 2]);
        vx__tri_eval(a, de, s, &te);
        f /= Ws;
        vx__local_add(&loc, &te, f);
        loc.p[0] += f * (te.ap[0] - te.au * qi[0]);
        loc.p[1] += f * (te.ap[1] - te.au * qi[1]);
      }
  }
  /* V~ = sum A v~ / W and Omega = sum A omega / W with numerators constant
   * along the path: int_0^1 ds / W(s) by Gauss-Legendre on 4 x nsub
   * sub-intervals (W varies by the interval's area change only), so V~ is
   * the exact box shear of the linear path, symtl log(h1 h0^-1) for the
   * whole box (triangles.md 5, 7c), whatever the other terms' quadrature */
  {
    double xg[VX_TRI_MAX_GAUSS_POINTS], wg[VX_TRI_MAX_GAUSS_POINTS], iw = 0, hh = 1.0 / (4 * nsub);
    vx__gauss(VX_TRI_MAX_GAUSS_POINTS, xg, wg);
    for (k = 0; k < 4 * nsub; k++)
      for (i = 0; i < VX_TRI_MAX_GAUSS_POINTS; i++) {
        double sg = (k + xg[i]) * hh, Wg = W0 + sg * (W1 + sg * W2);
        if (Wg != 0) iw += wg[i] * hh / Wg;
      }
    acc->rot += Oa * iw;
    acc->total[0] += Va[0] * iw;
    acc->total[1] += Va[1] * iw;
  }
  for (i = 0; i < 2; i++) {
    acc->crc[i] += loc.j[i];
    acc->cagc[i] -= loc.p[i];
    acc->inv[i] += loc.vi[i];
  }
  return VX_OK;
}

/* One first-order sub-step from E(sa) to E(sb) (triangles.md 7b,
 * TissueMiner ShearByCellEvents3.R::calcDeltaQtot / calcAvgDeltaQtot):
 * F = E(sb) E(sa)^-1, nu = symtl(F - I), dpsi = rotang(F - I),
 * du = ln(A_b / A_a), dphi = wrap(2phi_b - 2phi_a)/2, c = c(|q~_a|),
 * j = 2 (c dpsi + (1 - c) dphi) (q~xy, -q~xx); averages with the areas at
 * sa; J = 2 (C <dpsi> + (1 - C) dPhi) (Qxy, -Qxx), C = c(|Q_a|);
 * crc = <j> - J, cagc = -(<du q~> - <du> Q_a). */
static void vx__first_order_step(size_t ntri, const double *e0, const double *e1, double sa,
                                 double sb, vx__incr *acc)
{
  double W = 0, V[2] = {0, 0}, O = 0, U = 0, Q[2] = {0, 0}, P[2] = {0, 0}, J[2] = {0, 0};
  double Wb = 0, Qb[2] = {0, 0}, Vi[2] = {0, 0};
  size_t t;
  vx__shape_t sa_sh, sb_sh;
  for (t = 0; t < ntri; t++) {
    const double *a = e0 + 4 * t, *b = e1 + 4 * t;
    double ea[4], eb[4], de[4], lxx, lxy, lyx, lyy, ao;
    int i;
    for (i = 0; i < 4; i++) {
      ea[i] = a[i] + sa * (b[i] - a[i]);
      eb[i] = a[i] + sb * (b[i] - a[i]);
      de[i] = eb[i] - ea[i];
    }
    /* A_a (F - I) = dE adj(E_a) / 2 */
    lxx = 0.5 * (de[0] * ea[3] - de[2] * ea[1]);
    lxy = 0.5 * (de[2] * ea[0] - de[0] * ea[2]);
    lyx = 0.5 * (de[1] * ea[3] - de[3] * ea[1]);
    lyy = 0.5 * (de[3] * ea[0] - de[1] * ea[2]);
    ao = 0.5 * (lyx - lxy);
    vx__shape(ea, 0, &sa_sh);
    vx__shape(eb, 0, &sb_sh);
    W += sa_sh.area;
    Wb += sb_sh.area;
    V[0] += 0.5 * (lxx - lyy);
    V[1] += 0.5 * (lxy + lyx);
    O += ao;
    /* Q with the mirror convention, as the state's Q */
    Qb[0] += sb_sh.area * sb_sh.q[0];
    Qb[1] += sb_sh.area * sb_sh.q[1];
    Q[0] += sa_sh.area * sa_sh.q[0];
    Q[1] += sa_sh.area * sa_sh.q[1];
    if (!(sa_sh.area > 0 && sb_sh.area > 0)) {
      /* TissueMiner leaves triangles that are not positive at both ends
       * out of the finite-step terms: their shear stays in the residual */
      Vi[0] += 0.5 * (lxx - lyy);
      Vi[1] += 0.5 * (lxy + lyx);
    } else {
      double du = log(sb_sh.area / sa_sh.area), dpsi = ao / sa_sh.area, c, dphi, k;
      double pa = atan2(sa_sh.q[1], sa_sh.q[0]), pb = atan2(sb_sh.q[1], sb_sh.q[0]);
      dphi = 0.5 * vx__wrap(pb - pa);
      c = vx__c(sa_sh.qn);
      k = c * dpsi + (1.0 - c) * dphi;
      U += sa_sh.area * du;
      P[0] += sa_sh.area * du * sa_sh.q[0];
      P[1] += sa_sh.area * du * sa_sh.q[1];
      J[0] += sa_sh.area * 2.0 * k * sa_sh.q[1];
      J[1] -= sa_sh.area * 2.0 * k * sa_sh.q[0];
    }
  }
  if (W == 0 || Wb == 0) return;
  {
    double qa[2] = {Q[0] / W, Q[1] / W}, qb[2] = {Qb[0] / Wb, Qb[1] / Wb};
    double om = O / W, um = U / W, qn = sqrt(qa[0] * qa[0] + qa[1] * qa[1]), cc, dphi, kbar;
    double jbar[2];
    int i;
    cc = vx__c(qn);
    dphi = 0.5 * vx__wrap(atan2(qb[1], qb[0]) - atan2(qa[1], qa[0]));
    kbar = cc * om + (1.0 - cc) * dphi;
    jbar[0] = 2.0 * kbar * qa[1];
    jbar[1] = -2.0 * kbar * qa[0];
    acc->rot += om;
    for (i = 0; i < 2; i++) {
      acc->total[i] += V[i] / W;
      acc->inv[i] += Vi[i] / W;
      acc->cor[i] += jbar[i];
      acc->crc[i] += J[i] / W - jbar[i];
      acc->cagc[i] -= P[i] / W - um * qa[i];
    }
  }
}

/* Integrate the linear path from e0 to e1 over [0, 1] with the
 * analyser's scheme and nsub (coarse) sub-intervals. */
static vx_status vx__integrate(vx__work *wk, const vx_analyser_options *o, int nsub,
                               size_t ntri, const double *e0, const double *e1,
                               const double q0[2], const double q1[2], vx__incr *acc)
{
  int k;
  memset(acc, 0, sizeof *acc);
  if (o->integration == VX_INTEGRATION_FIRST_ORDER) {
    for (k = 0; k < nsub; k++)
      vx__first_order_step(ntri, e0, e1, (double)k / nsub, (double)(k + 1) / nsub, acc);
    return VX_OK;
  }
  return vx__integrate_gauss(wk, o->gauss_points, nsub, o->fine_strain, o->max_fine_substeps,
                             ntri, e0, e1, q0, q1, acc);
}

/* ------------------------------------------------------------------------
 * The analyser */

enum { VX_FED_NONE = 0, VX_FED_CONTINUOUS = 1, VX_FED_FRAMES = 2 };

/* Cumulative sums (the part of the state a protocol retry rolls back). */
typedef struct {
  double time;
  double total[2], rot, cor[2], crc[2], cagc[2];
  double t1[2], ext[2], div[2], inv[2];
  double q_init[2]; /* Q at creation (shifted by re-bases) */
  double q[2], w;   /* Q and total area of the current state */
  size_t ntri, ninv;
  unsigned long version;
  size_t log_seen;
} vx__sums;

struct vx_analyser {
  vx_triangulation kind;
  vx_analyser_options opt;
  int fed;
  vx__plan plan, plan_tmp;
  vx__geom geom, geom_tmp;
  vx__work work;
  vx__sums s;
  vx_analyser_stats st;
  /* protocol step checkpoint (rollback of a retried step) */
  vx__sums cp;
  double *cp_e, *cp_x0;
  size_t cp_cap, cp_x0_cap;
  long cp_step;
  int cp_valid, dirty;
  uintptr_t net_tag; /* identity of the network fed by the protocol (never dereferenced) */
};

void vx_analyser_options_init(vx_analyser_options *o)
{
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->struct_size = sizeof *o;
  o->integration = VX_INTEGRATION_GAUSS;
  o->gauss_points = VX_TRI_DEFAULT_GAUSS_POINTS;
  o->substeps = VX_TRI_DEFAULT_SUBSTEPS;
  o->frame_substeps = VX_TRI_DEFAULT_FRAME_SUBSTEPS;
  o->fine_strain = VX_TRI_DEFAULT_FINE_STRAIN;
  o->max_fine_substeps = VX_TRI_DEFAULT_MAX_FINE;
}

static vx_status vx__options_validate(const vx_analyser_options *o)
{
  if (o->struct_size < sizeof(vx_analyser_options))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_analyser_options.struct_size is %zu, expected %zu: call "
                    "vx_analyser_options_init()",
                    o->struct_size, sizeof(vx_analyser_options));
  if (o->integration != VX_INTEGRATION_GAUSS && o->integration != VX_INTEGRATION_FIRST_ORDER)
    return vx__fail(VX_ERR_INVALID_ARG, "unknown integration scheme %d", (int)o->integration);
  if (o->gauss_points < 1 || o->gauss_points > VX_TRI_MAX_GAUSS_POINTS)
    return vx__fail(VX_ERR_INVALID_ARG, "gauss_points = %d must be in [1, %d]", o->gauss_points,
                    VX_TRI_MAX_GAUSS_POINTS);
  if (o->substeps < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "substeps = %d must be >= 1", o->substeps);
  if (o->frame_substeps < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "frame_substeps = %d must be >= 1", o->frame_substeps);
  if (!(o->fine_strain > 0) || !isfinite(o->fine_strain))
    return vx__fail(VX_ERR_INVALID_ARG, "fine_strain = %g must be finite and > 0", o->fine_strain);
  if (o->max_fine_substeps < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "max_fine_substeps = %d must be >= 1",
                    o->max_fine_substeps);
  return VX_OK;
}

static void vx__swap_plans(vx__plan *a, vx__plan *b)
{
  vx__plan t = *a;
  *a = *b;
  *b = t;
}

static void vx__swap_geoms(vx__geom *a, vx__geom *b)
{
  vx__geom t = *a;
  *a = *b;
  *b = t;
}

static size_t vx__log_count(const vx_network *net) { return net->log.n_events; }

/* Check the geometry of a built state for non-finite values. */
static vx_status vx__geom_check(const vx__geom *g)
{
  size_t i;
  for (i = 0; i < 4 * g->ntri; i++)
    if (!isfinite(g->e[i]))
      return vx__fail(VX_ERR_NUMERIC, "triangulation: triangle %zu has a non-finite edge vector",
                      i / 4);
  return VX_OK;
}

/* Build plan_tmp and geom_tmp for @p net (the state is not touched). */
static vx_status vx__build_tmp(vx_analyser *a, const vx_network *net)
{
  vx_status st;
  if ((st = vx__plan_build(&a->plan_tmp, a->kind, net)) != VX_OK) return st;
  if ((st = vx__geom_build(&a->geom_tmp, &a->plan_tmp, net)) != VX_OK) return st;
  return vx__geom_check(&a->geom_tmp);
}

/* Make geom_tmp (on plan_tmp if @p new_plan) the current state. */
static void vx__commit(vx_analyser *a, const vx_network *net, int new_plan, const double q[2],
                       double w, size_t ninv)
{
  if (new_plan) vx__swap_plans(&a->plan, &a->plan_tmp);
  vx__swap_geoms(&a->geom, &a->geom_tmp);
  a->s.q[0] = q[0];
  a->s.q[1] = q[1];
  a->s.w = w;
  a->s.ntri = a->geom.ntri;
  a->s.ninv = ninv;
  a->s.version = net->topology_version;
  a->s.log_seen = vx__log_count(net);
  a->st.triangles = a->geom.ntri;
  a->st.inverted = ninv;
  if (ninv > a->st.max_inverted) a->st.max_inverted = ninv;
}

vx_status vx_analyser_create_with_options(vx_analyser **out, vx_triangulation kind,
                                          const vx_network *net, const vx_analyser_options *opts)
{
  vx_analyser *a;
  vx_status st;
  double q[2], w;
  size_t ninv;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_create: out is NULL");
  *out = NULL;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_create: network is NULL");
  if (kind != VX_TRIANGULATION_DUAL && kind != VX_TRIANGULATION_SUBCELLULAR)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "unknown triangulation %d (VX_TRIANGULATION_DUAL or VX_TRIANGULATION_SUBCELLULAR)",
                    (int)kind);
  if (opts && (st = vx__options_validate(opts)) != VX_OK) return st;
  if ((st = vx_network_check(net)) != VX_OK) return st;
  a = vx__calloc(1, sizeof *a);
  if (!a) return vx__fail(VX_ERR_NOMEM, "out of memory allocating an analyser");
  a->kind = kind;
  if (opts) a->opt = *opts;
  else vx_analyser_options_init(&a->opt);
  a->opt.struct_size = sizeof a->opt;
  if ((st = vx__build_tmp(a, net)) != VX_OK) {
    vx_analyser_destroy(a);
    return st;
  }
  vx__mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, q, &ninv);
  vx__commit(a, net, 1, q, w, ninv);
  a->s.q_init[0] = q[0];
  a->s.q_init[1] = q[1];
  a->cp_step = -1;
  *out = a;
  return VX_OK;
}

vx_status vx_analyser_create(vx_analyser **out, vx_triangulation kind, const vx_network *net)
{
  return vx_analyser_create_with_options(out, kind, net, NULL);
}

void vx_analyser_destroy(vx_analyser *a)
{
  if (!a) return;
  vx__plan_free(&a->plan);
  vx__plan_free(&a->plan_tmp);
  vx__geom_free(&a->geom);
  vx__geom_free(&a->geom_tmp);
  vx__free(a->cp_e);
  vx__free(a->cp_x0);
  vx__free(a->work.nfine);
  vx__free(a->work.qs);
  vx__free(a);
}

vx_triangulation vx_analyser_kind(const vx_analyser *a)
{
  return a ? a->kind : (vx_triangulation)0;
}

static void vx__add_incr(vx__sums *s, const vx__incr *inc)
{
  int i;
  s->rot += inc->rot;
  for (i = 0; i < 2; i++) {
    s->total[i] += inc->total[i];
    s->cor[i] += inc->cor[i];
    s->crc[i] += inc->crc[i];
    s->cagc[i] += inc->cagc[i];
    s->inv[i] += inc->inv[i];
  }
}

/* Continuous update to @p net (same topology as the state). */
static vx_status vx__advance(vx_analyser *a, const vx_network *net, double time)
{
  vx_status st;
  vx__incr inc;
  double q[2], w;
  size_t ninv;
  if (!vx__plan_matches(&a->plan, net))
    return vx__fail(VX_ERR_TOPOLOGY,
                    "vx_analyser_advance: the network's topology differs from the analyser's "
                    "(%zu cells, %zu vertices, %zu bonds, version %lu; analyser: %zu, %zu, %zu, "
                    "%lu): report topology changes with vx_analyser_rearrange()",
                    net->nc, net->nv, net->nb, net->topology_version, a->plan.nc, a->plan.nv,
                    a->plan.nb, a->plan.version);
  if ((st = vx__geom_build(&a->geom_tmp, &a->plan, net)) != VX_OK) return st;
  if ((st = vx__geom_check(&a->geom_tmp)) != VX_OK) return st;
  vx__mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, q, &ninv);
  if ((st = vx__integrate(&a->work, &a->opt, a->opt.substeps, a->plan.ntri, a->geom.e,
                          a->geom_tmp.e, a->s.q, q, &inc)) != VX_OK)
    return st;
  vx__add_incr(&a->s, &inc);
  vx__commit(a, net, 0, q, w, ninv);
  a->s.time = time;
  a->st.continuous_updates++;
  return VX_OK;
}

vx_status vx_analyser_advance(vx_analyser *a, const vx_network *net, double time)
{
  if (!a || !net) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_advance: NULL argument");
  if (!isfinite(time)) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_advance: time %g", time);
  if (a->fed == VX_FED_FRAMES)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_analyser_advance: this analyser is fed with frames (vx_analyser_feed_frame)");
  a->fed = VX_FED_CONTINUOUS;
  return vx__advance(a, net, time);
}

/* Topology jump at fixed positions: contribution of class cls -= jump of
 * Q (triangles.md 6.2, 6.3: every topological term is minus the jump of Q
 * it causes). */
static vx_status vx__rearrange(vx_analyser *a, const vx_network *net, vx_rearrangement cls)
{
  vx_status st;
  double q[2], w, *dst;
  size_t ninv;
  if ((st = vx__build_tmp(a, net)) != VX_OK) return st;
  vx__mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, q, &ninv);
  switch (cls) {
  case VX_REARRANGEMENT_EXTRUSION:
    dst = a->s.ext;
    a->st.extrusion_updates++;
    break;
  case VX_REARRANGEMENT_DIVISION:
    dst = a->s.div;
    a->st.division_updates++;
    break;
  default:
    dst = a->s.t1;
    a->st.t1_updates++;
    break;
  }
  dst[0] -= q[0] - a->s.q[0];
  dst[1] -= q[1] - a->s.q[1];
  vx__commit(a, net, 1, q, w, ninv);
  return VX_OK;
}

vx_status vx_analyser_rearrange(vx_analyser *a, const vx_network *net, vx_rearrangement cls)
{
  if (!a || !net) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_rearrange: NULL argument");
  if (cls != VX_REARRANGEMENT_T1 && cls != VX_REARRANGEMENT_EXTRUSION &&
      cls != VX_REARRANGEMENT_DIVISION)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_rearrange: unknown class %d", (int)cls);
  if (a->fed == VX_FED_FRAMES)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_analyser_rearrange: this analyser is fed with frames (vx_analyser_feed_frame)");
  a->fed = VX_FED_CONTINUOUS;
  return vx__rearrange(a, net, cls);
}

vx_status vx_analyser_cumulative(const vx_analyser *a, vx_shear_decomposition *d)
{
  const vx__sums *s;
  int i;
  if (!a || !d) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_cumulative: NULL argument");
  s = &a->s;
  memset(d, 0, sizeof *d);
  d->time = s->time;
  d->total.xx = s->total[0];
  d->total.xy = s->total[1];
  d->corotation.xx = s->cor[0];
  d->corotation.xy = s->cor[1];
  /* DQ/Dt = dQ/dt + J, with dQ the true change including the jumps
   * (triangles.md 6.1, 6.2, 8: cumulative DQ/Dt is not Q(t) - Q(0)) */
  d->elongation.xx = s->q[0] - s->q_init[0] + s->cor[0];
  d->elongation.xy = s->q[1] - s->q_init[1] + s->cor[1];
  d->t1.xx = s->t1[0];
  d->t1.xy = s->t1[1];
  d->division.xx = s->div[0];
  d->division.xy = s->div[1];
  d->extrusion.xx = s->ext[0];
  d->extrusion.xy = s->ext[1];
  d->rotation_elongation.xx = s->crc[0];
  d->rotation_elongation.xy = s->crc[1];
  d->growth_elongation.xx = s->cagc[0];
  d->growth_elongation.xy = s->cagc[1];
  /* D = crc + cagc (TissueMiner correlationEffects; Dye 2021) */
  d->correlation.xx = s->crc[0] + s->cagc[0];
  d->correlation.xy = s->crc[1] + s->cagc[1];
  d->mean_elongation.xx = s->q[0];
  d->mean_elongation.xy = s->q[1];
  d->mean_area = s->ntri ? s->w / (double)s->ntri : 0;
  d->rotation = s->rot;
  d->inverted_shear.xx = s->inv[0];
  d->inverted_shear.xy = s->inv[1];
  for (i = 0; i < 2; i++) {
    double parts = (s->q[i] - s->q_init[i] + s->cor[i]) + s->t1[i] + s->div[i] + s->ext[i] +
                   s->crc[i] + s->cagc[i];
    if (i == 0) d->residual.xx = s->total[0] - parts;
    else d->residual.xy = s->total[1] - parts;
  }
  return VX_OK;
}

vx_status vx_analyser_mean_elongation(vx_analyser *a, const vx_network *net, vx_nematic *q)
{
  vx_status st;
  double qq[2], w;
  if (!a || !net || !q)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_mean_elongation: NULL argument");
  if ((st = vx__build_tmp(a, net)) != VX_OK) return st;
  vx__mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, qq, NULL);
  q->xx = qq[0];
  q->xy = qq[1];
  return VX_OK;
}

vx_status vx_analyser_statistics(const vx_analyser *a, vx_analyser_stats *s)
{
  if (!a || !s) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_statistics: NULL argument");
  *s = a->st;
  return VX_OK;
}

size_t vx_analyser_triangle_count(const vx_analyser *a) { return a ? a->geom.ntri : 0; }

vx_status vx_analyser_triangle(const vx_analyser *a, size_t i, vx_triangle *tri)
{
  const double *e;
  vx__shape_t sh;
  int k;
  if (!a || !tri) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_triangle: NULL argument");
  if (i >= a->geom.ntri)
    return vx__fail(VX_ERR_INVALID_ARG, "triangle index %zu out of range (%zu triangles)", i,
                    a->geom.ntri);
  e = a->geom.e + 4 * i;
  vx__shape(e, 1, &sh);
  tri->corners[0] = a->geom.x0[2 * i];
  tri->corners[1] = a->geom.x0[2 * i + 1];
  tri->corners[2] = tri->corners[0] + e[0];
  tri->corners[3] = tri->corners[1] + e[1];
  tri->corners[4] = tri->corners[0] + e[2];
  tri->corners[5] = tri->corners[1] + e[3];
  tri->area = sh.area;
  tri->q.xx = sh.q[0];
  tri->q.xy = sh.q[1];
  tri->theta = sh.theta;
  tri->owner = a->plan.tri_owner[i];
  for (k = 0; k < 3; k++) tri->corner_id[k] = a->plan.tri_id[3 * i + k];
  return VX_OK;
}

vx_status vx_triangle_shape(const double corners[6], double *area, vx_nematic *q, double *theta)
{
  double e[4];
  vx__shape_t sh;
  int i;
  if (!corners) return vx__fail(VX_ERR_INVALID_ARG, "vx_triangle_shape: corners is NULL");
  for (i = 0; i < 6; i++)
    if (!isfinite(corners[i]))
      return vx__fail(VX_ERR_INVALID_ARG, "vx_triangle_shape: corner coordinate %d is %g", i,
                      corners[i]);
  e[0] = corners[2] - corners[0];
  e[1] = corners[3] - corners[1];
  e[2] = corners[4] - corners[0];
  e[3] = corners[5] - corners[1];
  vx__shape(e, 1, &sh);
  if (!(sh.area > 0)) sh.q[0] = sh.q[1] = sh.theta = 0; /* no decomposition */
  if (area) *area = sh.area;
  if (q) {
    q->xx = sh.q[0];
    q->xy = sh.q[1];
  }
  if (theta) *theta = sh.theta;
  if (!(sh.area > 0))
    return vx__fail(VX_ERR_NUMERIC,
                    "vx_triangle_shape: area %g <= 0 (clockwise or degenerate): no elongation",
                    sh.area);
  return VX_OK;
}

/* ------------------------------------------------------------------------
 * Protocol attachment */

/* Class of the topology change reported by one VX_PHASE_TOPOLOGY call:
 * the event-log entries appended since the analyser's last update. The
 * protocol reports extrusions, T1s and divisions in separate calls; merges,
 * T1 splits, reverted T1s and splits of high-order vertices are the T1
 * class (TissueMiner also counts the removal of an extruded cell's
 * triangles after the extrusion in the T1 term, triangles.md 6.2). */
static vx_rearrangement vx__classify(const vx_analyser *a, const vx_network *net, int *mixed)
{
  size_t n = net->log.n_events, i, i0 = a->s.log_seen <= n ? a->s.log_seen : 0;
  int ext = 0, div = 0, t1 = 0;
  for (i = i0; i < n; i++) {
    switch (net->log.events[i].type) {
    case VX_EVENT_EXTRUSION: ext = 1; break;
    case VX_EVENT_DIVISION: div = 1; break;
    default: t1 = 1; break;
    }
  }
  *mixed = ext + div + t1 > 1;
  if (ext) return VX_REARRANGEMENT_EXTRUSION;
  if (div) return VX_REARRANGEMENT_DIVISION;
  return VX_REARRANGEMENT_T1;
}

/* State at the start of a protocol step; a retried step (the protocol
 * restores its network and starts over) goes back to it. Allocates only
 * when the triangle count grew (after a topology change). */
static vx_status vx__checkpoint(vx_analyser *a, long step)
{
  size_t n = a->geom.ntri;
  if (!VX_RESERVE(a->cp_e, a->cp_cap, 4 * n) || !VX_RESERVE(a->cp_x0, a->cp_x0_cap, 2 * n))
    return vx__nomem("the step checkpoint", n);
  memcpy(a->cp_e, a->geom.e, 4 * n * sizeof *a->cp_e);
  memcpy(a->cp_x0, a->geom.x0, 2 * n * sizeof *a->cp_x0);
  a->cp = a->s;
  a->cp_step = step;
  a->cp_valid = 1;
  a->dirty = 0;
  return VX_OK;
}

static vx_status vx__restore(vx_analyser *a, const vx_network *net)
{
  vx_status st;
  size_t n = a->cp.ntri;
  if (net->topology_version != a->cp.version)
    return vx__fail(VX_ERR_TOPOLOGY,
                    "analyser: the protocol retried a step but the network's topology (version "
                    "%lu) is not the one at the start of the step (version %lu)",
                    net->topology_version, a->cp.version);
  if ((st = vx__plan_build(&a->plan_tmp, a->kind, net)) != VX_OK) return st;
  if (a->plan_tmp.ntri != n)
    return vx__fail(VX_ERR_TOPOLOGY,
                    "analyser: the retried step's network has %zu triangles, the checkpoint %zu",
                    a->plan_tmp.ntri, n);
  if (!VX_RESERVE(a->geom_tmp.e, a->geom_tmp.cap_e, 4 * n) ||
      !VX_RESERVE(a->geom_tmp.x0, a->geom_tmp.cap_x0, 2 * n))
    return vx__nomem("triangle edges", n);
  memcpy(a->geom_tmp.e, a->cp_e, 4 * n * sizeof *a->cp_e);
  memcpy(a->geom_tmp.x0, a->cp_x0, 2 * n * sizeof *a->cp_x0);
  a->geom_tmp.ntri = n;
  vx__swap_plans(&a->plan, &a->plan_tmp);
  vx__swap_geoms(&a->geom, &a->geom_tmp);
  a->s = a->cp;
  a->st.rollbacks++;
  a->st.triangles = n;
  a->st.inverted = a->s.ninv;
  return VX_OK;
}

/* Protocol START: continue if the network is the one the analyser holds
 * (same topology), otherwise re-base on it without accumulating anything
 * (Q's reference is shifted so that DQ/Dt is unchanged). */
static vx_status vx__hook_start(vx_analyser *a, const vx_network *net, const vx_observables *obs)
{
  vx_status st;
  uintptr_t tag = (uintptr_t)net;
  if ((a->net_tag == 0 || a->net_tag == tag) && vx__plan_matches(&a->plan, net)) {
    if ((st = vx__advance(a, net, obs->time)) != VX_OK) return st;
  } else {
    double q[2], w;
    size_t ninv;
    if ((st = vx__build_tmp(a, net)) != VX_OK) return st;
    vx__mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, q, &ninv);
    a->s.q_init[0] += q[0] - a->s.q[0];
    a->s.q_init[1] += q[1] - a->s.q[1];
    vx__commit(a, net, 1, q, w, ninv);
    a->s.time = obs->time;
    a->st.rebases++;
  }
  a->net_tag = tag;
  return vx__checkpoint(a, obs->step);
}

static vx_status vx__hook(void *ctx, const vx_network *net, vx_phase phase,
                          const vx_observables *obs)
{
  vx_analyser *a = ctx;
  vx_status st;
  if (!a || !net || !obs) return vx__fail(VX_ERR_INVALID_ARG, "analyser observer: NULL argument");
  if (a->fed == VX_FED_FRAMES)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "analyser attached to a protocol is fed with frames (vx_analyser_feed_frame)");
  a->fed = VX_FED_CONTINUOUS;
  if (phase == VX_PHASE_START) return vx__hook_start(a, net, obs);
  if (phase == VX_PHASE_STEP_END) {
    a->s.time = obs->time;
    return VX_OK;
  }
  if (phase == VX_PHASE_RETRY) {
    /* the protocol undid the step and starts it over on its restored
     * network: back to the state saved at the step's first notification */
    if (a->cp_valid && obs->step == a->cp_step && a->dirty) {
      if ((st = vx__restore(a, net)) != VX_OK) return st;
      a->dirty = 0;
    }
    return VX_OK;
  }
  if (phase != VX_PHASE_RELAXED && phase != VX_PHASE_TOPOLOGY)
    return vx__fail(VX_ERR_INVALID_ARG, "analyser observer: unknown phase %d", (int)phase);
  /* the first notification of a step saves the state */
  if (!a->cp_valid || obs->step != a->cp_step) {
    if ((st = vx__checkpoint(a, obs->step)) != VX_OK) return st;
  }
  a->dirty = 1;
  if (phase == VX_PHASE_RELAXED) return vx__advance(a, net, obs->time);
  {
    int mixed;
    vx_rearrangement cls = vx__classify(a, net, &mixed);
    if ((st = vx__rearrange(a, net, cls)) != VX_OK) return st;
    if (mixed) a->st.mixed_updates++;
    a->s.time = obs->time;
    return VX_OK;
  }
}

/* The analyser is an ordinary observer of the protocol (public API only). */
vx_status vx_protocol_attach(vx_protocol *p, vx_analyser *a)
{
  vx_status st;
  if (!p || !a) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_attach: NULL argument");
  if (a->fed == VX_FED_FRAMES)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_protocol_attach: this analyser is fed with frames (vx_analyser_feed_frame)");
  st = vx_protocol_add_observer(p, vx__hook, a, NULL);
  if (st == VX_ERR_INVALID_ARG)
    return vx__fail(st, "vx_protocol_attach: %s", vx_last_error());
  if (st == VX_OK) a->cp_valid = 0;
  return st;
}

/* ------------------------------------------------------------------------
 * Recorded frames (triangles.md 6.4, 7b; conventions in docs/triangles.md)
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
    gb = vx__corner_across(p, ga);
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
    if (!f->lin) return vx__nomem("the lineage", n_lineage);
    for (i = 0; i < n_lineage; i++) {
      f->lin[i].id = lineage[2 * i];
      f->lin[i].val = lineage[2 * i + 1];
    }
    n = n_lineage;
  } else {
    f->lin = vx__malloc_array(2 * net->log.n_events + 1, sizeof *f->lin);
    if (!f->lin) return vx__nomem("the lineage", net->log.n_events);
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
 * (area-weighted mean of all descendants, triangles.md 6.2 [L]). */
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

/* Positions at t+1 and offsets at I1 of the old points. */
static vx_status vx__frame_points(vx__frame_work *f, const vx__plan *po, const vx__geom *go,
                                  const vx__plan *pn, const vx__geom *gn, const vx_network *net,
                                  const double *h, const double *hi, size_t *n_extruded)
{
  size_t a, k, npts = po->nc + (po->kind == VX_TRIANGULATION_SUBCELLULAR ? po->nv : po->nfan);
  size_t next = 0;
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
  /* extruded cells: a ghost at the mean of their neighbours' centroids,
   * at both times (TissueMiner CreateIntermediates.R [M]) */
  for (a = 0; a < po->nc; a++) {
    size_t s = po->cell_start[a], n = po->cell_start[a + 1] - s, cnt = 0, cnt1 = 0;
    double sum0[2] = {0, 0}, sum1[2] = {0, 0}, r0first[2] = {0, 0};
    int first = -1;
    if (f->ndesc[a] != 0) continue;
    next++;
    for (k = 0; k < n; k++) {
      int g = (int)(s + k), nb = po->edge_cell[po->corner_edge[g] ^ 1], gb;
      double r0[2];
      size_t j;
      int dup = 0;
      for (j = 0; j < k; j++)
        if (po->edge_cell[po->corner_edge[s + j] ^ 1] == nb) dup = 1;
      if (dup) continue;
      gb = vx__corner_across(po, g);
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
  }
  *n_extruded = next;
  if (po->kind == VX_TRIANGULATION_SUBCELLULAR) {
    size_t v;
    for (v = 0; v < po->nv; v++) {
      size_t pt = po->nc + v;
      long vi = vx__pair_find(f->newvert, pn->nv, po->vertex_id[v]);
      int g0 = po->vertex_corner[v], g = g0, gx = -1;
      size_t deg = 0, cnt = 0;
      double sum[2] = {0, 0}, c0[2] = {0, 0};
      if (vi >= 0) {
        f->p1[2 * pt] = net->pos[2 * vi];
        f->p1[2 * pt + 1] = net->pos[2 * vi + 1];
        f->have[pt] = 1;
        continue;
      }
      if (g0 < 0) { /* in no cell: no triangle uses it */
        f->p1[2 * pt] = f->p1[2 * pt + 1] = 0;
        f->have[pt] = 1;
        continue;
      }
      /* a vanished vertex of an extruded cell collapses with it */
      do {
        if (f->ndesc[po->corner_cell[g]] == 0 && gx < 0) gx = g;
        g = vx__next_corner_ccw(po, g);
      } while (g != g0 && ++deg <= po->ncorner);
      if (gx >= 0) {
        int x = po->corner_cell[gx];
        f->d0[2 * pt] = go->w[2 * gx] + f->d0[2 * x];
        f->d0[2 * pt + 1] = go->w[2 * gx + 1] + f->d0[2 * x + 1];
        f->p1[2 * pt] = f->p1[2 * x];
        f->p1[2 * pt + 1] = f->p1[2 * x + 1];
        f->have[pt] = 1;
        continue;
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
        g = vx__next_corner_ccw(po, g);
      } while (g != g0 && ++deg <= po->ncorner);
      f->p1[2 * pt] = sum[0] / cnt;
      f->p1[2 * pt + 1] = sum[1] / cnt;
      f->have[pt] = 1;
    }
  } else {
    size_t fi;
    for (fi = 0; fi < po->nfan; fi++) {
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
  if ((st = vx__build_tmp(a, net)) != VX_OK) return st;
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
    st = vx__nomem("frame matching", npts);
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
  vx__mean_q(nold_tri, f.e1, &w, qi1, NULL);
  vx__mean_q(nold_tri, f.e2, &w, qi2, NULL);
  if ((st = vx__integrate(&a->work, &a->opt, a->opt.frame_substeps, nold_tri, f.e1, f.e2, qi1,
                          qi2, &inc)) != VX_OK)
    goto done;
  vx__mean_q(pn->ntri, f.e3, &w, qi3, NULL);
  vx__mean_q(pn->ntri, gn->e, &wn, qn, &ninv);
  /* every topological term is minus the jump of Q it causes (6.2, 6.3) */
  {
    int i;
    for (i = 0; i < 2; i++) {
      a->s.ext[i] -= qi1[i] - a->s.q[i];
      a->s.t1[i] -= qi3[i] - qi2[i];
      a->s.div[i] -= qn[i] - qi3[i];
    }
  }
  vx__add_incr(&a->s, &inc);
  a->st.extrusion_updates += n_ext;
  a->st.division_updates += n_moth;
  if (qi3[0] != qi2[0] || qi3[1] != qi2[1]) a->st.t1_updates++;
  a->st.continuous_updates++;
  vx__commit(a, net, 1, qn, wn, ninv);
  a->s.time = time;
  a->fed = VX_FED_FRAMES;
  st = VX_OK;
done:
  vx__frame_free(&f);
  return st;
}

/* The single-triangle shape above, for the per-cell elongation (shape.c). */
void vx__triangle_elongation(const double e[4], double *area, double q[2])
{
  vx__shape_t sh;
  vx__shape(e, 0, &sh);
  *area = sh.area;
  q[0] = sh.q[0];
  q[1] = sh.q[1];
}
