/* Cell shape observables: area, perimeter, shape index P / sqrt(A),
 * area-weighted centroid and the cell elongation of the triangle method
 * (docs/triangles.md sections 2.1 and 2.3; docs/polygons-vtk.md). */
#include "geometry.h"
#include "shape.h"
#include "vertex/protocol.h"

#include <math.h>

/* The cell is walked edge by edge relative to its first vertex (as
 * vx_network_cell_polygon() unwraps it), so no scratch polygon is needed:
 * one pass for area, perimeter and centroid, one for the subcellular
 * triangles (centroid, r_k, r_k+1). */
int vx__cell_shape_of(const vx_network *net, size_t c, vx__cell_shape *out)
{
  size_t s = net->cell_start[c], n = net->cell_start[c + 1] - s, k;
  double rx = 0, ry = 0, a2 = 0, cx = 0, cy = 0, l[2];
  double wq[2] = {0, 0}, first[2];
  int v0 = vx__edge_from(net, net->cell_edge[s]);
  for (k = 0; k < n; k++) {
    double cross;
    vx__edge_vector(net, net->cell_edge[s + k], l);
    /* r_k x r_k+1 with r_k+1 = r_k + l (docs/triangles.md section 2.1) */
    cross = rx * (ry + l[1]) - (rx + l[0]) * ry;
    a2 += cross;
    cx += (2 * rx + l[0]) * cross;
    cy += (2 * ry + l[1]) * cross;
    rx += l[0];
    ry += l[1];
  }
  first[0] = net->pos[2 * v0];
  first[1] = net->pos[2 * v0 + 1];
  /* area and perimeter of the geometry unit (the energy's); the sums above
   * weight the centroid */
  vx__cell_area_perimeter(net, c, &out->area, &out->perimeter);
  if (!(out->area > 0)) {
    out->centroid[0] = out->centroid[1] = out->q[0] = out->q[1] = NAN;
    return 0;
  }
  cx /= 3 * a2; /* (1 / 6A) sum (r_k + r_k+1) (r_k x r_k+1) */
  cy /= 3 * a2;
  rx = ry = 0;
  for (k = 0; k < n; k++) {
    double e[4], at, q[2];
    vx__edge_vector(net, net->cell_edge[s + k], l);
    e[0] = rx - cx;
    e[1] = ry - cy;
    e[2] = rx + l[0] - cx;
    e[3] = ry + l[1] - cy;
    vx__triangle_elongation(e, &at, q);
    wq[0] += at * q[0];
    wq[1] += at * q[1];
    rx += l[0];
    ry += l[1];
  }
  /* the subcellular triangles' areas sum to the cell area, 0.5 a2 */
  out->q[0] = wq[0] / (0.5 * a2);
  out->q[1] = wq[1] / (0.5 * a2);
  out->centroid[0] = first[0] + cx;
  out->centroid[1] = first[1] + cy;
  return 1;
}

int vx__mean_shape(const vx_network *net, double *area, double *perimeter,
                   double *shape_index, double q[2])
{
  double sa = 0, sp = 0, ss = 0, sq[2] = {0, 0};
  size_t c;
  int ok = 1;
  for (c = 0; c < net->nc; c++) {
    vx__cell_shape sh;
    if (!vx__cell_shape_of(net, c, &sh)) ok = 0;
    sa += sh.area;
    sp += sh.perimeter;
    ss += sh.perimeter / sqrt(sh.area);
    sq[0] += sh.area * sh.q[0];
    sq[1] += sh.area * sh.q[1];
  }
  if (!ok || net->nc == 0) {
    *area = *perimeter = *shape_index = q[0] = q[1] = NAN;
    return 0;
  }
  *area = sa / (double)net->nc;
  *perimeter = sp / (double)net->nc;
  *shape_index = ss / (double)net->nc;
  q[0] = sq[0] / sa;
  q[1] = sq[1] / sa;
  return 1;
}

double vx_network_cell_shape_index(const vx_network *net, size_t c)
{
  vx__cell_shape sh;
  if (!net || c >= net->nc) return NAN;
  if (!vx__cell_shape_of(net, c, &sh)) return NAN;
  return sh.perimeter / sqrt(sh.area);
}

/* Shape of cell c for the accessors, with their argument checks. */
static vx_status vx__shape_checked(const vx_network *net, size_t c, const void *outp,
                                   const char *fn, vx__cell_shape *sh)
{
  if (!net || !outp) return vx__fail(VX_ERR_INVALID_ARG, "%s: NULL argument", fn);
  if (c >= net->nc)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: cell index %zu out of range (%zu cells)", fn, c,
                    net->nc);
  if (!vx__cell_shape_of(net, c, sh))
    return vx__fail(VX_ERR_NUMERIC, "%s: cell %zu (id %ld) has area %g: no shape", fn, c,
                    net->cid[c], sh->area);
  return VX_OK;
}

vx_status vx_network_cell_centroid(const vx_network *net, size_t c, double xy[2])
{
  vx__cell_shape sh;
  vx_status st = vx__shape_checked(net, c, xy, "vx_network_cell_centroid", &sh);
  if (st != VX_OK) return st;
  xy[0] = sh.centroid[0];
  xy[1] = sh.centroid[1];
  return VX_OK;
}

vx_status vx_network_cell_elongation(const vx_network *net, size_t c, vx_nematic *q)
{
  vx__cell_shape sh;
  vx_status st = vx__shape_checked(net, c, q, "vx_network_cell_elongation", &sh);
  if (st != VX_OK) return st;
  q->xx = sh.q[0];
  q->xy = sh.q[1];
  return VX_OK;
}

vx_status vx_network_mean_shape(const vx_network *net, double *mean_area, double *mean_perimeter,
                                double *mean_shape_index, vx_nematic *mean_elongation)
{
  double a, p, s, q[2];
  int ok;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_mean_shape: net is NULL");
  ok = vx__mean_shape(net, &a, &p, &s, q);
  if (mean_area) *mean_area = a;
  if (mean_perimeter) *mean_perimeter = p;
  if (mean_shape_index) *mean_shape_index = s;
  if (mean_elongation) {
    mean_elongation->xx = q[0];
    mean_elongation->xy = q[1];
  }
  if (!ok)
    return vx__fail(VX_ERR_NUMERIC, "vx_network_mean_shape: a cell has a non-positive area "
                                    "(or the network has no cell)");
  return VX_OK;
}

void vx__shape_observables(const vx_network *net, vx_observables *o)
{
  double q[2];
  vx__mean_shape(net, &o->mean_area, &o->mean_perimeter, &o->mean_shape_index, q);
  o->mean_cell_elongation.xx = q[0];
  o->mean_cell_elongation.xy = q[1];
}
