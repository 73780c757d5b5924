/* Scans of the network geometry (geometry.h). */
#include "geometry.h"

double vx__min_area(const vx_network *net, size_t *which)
{
  double m = INFINITY;
  size_t c;
  for (c = 0; c < net->nc; c++) {
    double a = vx__cell_area(net, c);
    if (!(a >= m)) { /* also takes a NaN, which then stays */
      m = a;
      if (which) *which = c;
    }
  }
  return m;
}

double vx__min_bond_length(const vx_network *net, size_t *which)
{
  double m = INFINITY;
  size_t b;
  for (b = 0; b < net->nb; b++) {
    double d = vx__bond_length(net, b);
    if (d < m) {
      m = d;
      if (which) *which = b;
    }
  }
  return m;
}

int vx__any_area_below(const vx_network *net, double amin)
{
  size_t c;
  if (!(amin > 0)) return 0;
  for (c = 0; c < net->nc; c++)
    if (vx__cell_area(net, c) < amin) return 1;
  return 0;
}

int vx__any_bond_below(const vx_network *net, double lmin)
{
  size_t b;
  if (!(lmin > 0)) return 0;
  for (b = 0; b < net->nb; b++)
    if (vx__bond_length(net, b) < lmin) return 1;
  return 0;
}
