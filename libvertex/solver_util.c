/* Helpers shared by the minimisation methods (newton.c, fire.c, gslmin.c)
 * and the dispatcher (solver.c): work vectors, the topology fingerprint,
 * short-bond and cell-area checks, mean removal. Below every method, so
 * that the methods and the dispatcher form no circle. */
#include "solver_internal.h"

#include <math.h>
#include <string.h>

vx_status vx__solver_work(vx_solver *s, size_t nv)
{
  size_t n = 2 * nv;
  double **arr[9];
  int i;
  if (n <= s->work_n) return VX_OK;
  arr[0] = &s->g;
  arr[1] = &s->p;
  arr[2] = &s->x0;
  arr[3] = &s->xbest;
  arr[4] = &s->gtmp;
  arr[5] = &s->v;
  arr[6] = &s->r;
  arr[7] = &s->z;
  arr[8] = &s->q;
  for (i = 0; i < 9; i++) {
    double *q = vx__realloc_array(*arr[i], n, sizeof(double));
    if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory for solver work vectors (%zu)", n);
    *arr[i] = q;
  }
  s->work_n = n;
  return VX_OK;
}

unsigned long long vx__topology_hash(const vx_network *net)
{
  /* FNV-1a over counts, bond endpoints and cell edge lists */
  unsigned long long h = 1469598103934665603ULL;
  size_t i, ne = net->cell_start[net->nc];
#define VX_MIX(x)                                   \
  do {                                              \
    h ^= (unsigned long long)(x);                   \
    h *= 1099511628211ULL;                          \
  } while (0)
  VX_MIX(net->nv);
  VX_MIX(net->nb);
  VX_MIX(net->nc);
  for (i = 0; i < 2 * net->nb; i++) VX_MIX((unsigned)net->bond_v[i]);
  for (i = 0; i <= net->nc; i++) VX_MIX(net->cell_start[i]);
  for (i = 0; i < ne; i++) VX_MIX((unsigned)net->cell_edge[i]);
#undef VX_MIX
  return h;
}

long vx__short_bond(const vx_network *net, double lmin)
{
  size_t b;
  double l[2];
  if (!(lmin > 0)) return -1;
  for (b = 0; b < net->nb; b++) {
    vx__bond_vector(net, (int)b, l);
    if (l[0] * l[0] + l[1] * l[1] < lmin * lmin) return (long)b;
  }
  return -1;
}

long vx__solver_short_bond(const vx_solver *s, const vx_network *net)
{
  double lmin = s->opt.stop_bond_length, l[2];
  size_t b;
  if (!(lmin > 0)) return -1;
  for (b = 0; b < net->nb; b++) {
    if (s->short_skip_on && b < s->short_skip_cap && s->short_skip[b]) continue;
    vx__bond_vector(net, (int)b, l);
    if (l[0] * l[0] + l[1] * l[1] < lmin * lmin) return (long)b;
  }
  return -1;
}

double vx__min_cell_area(const vx_network *net, size_t *which)
{
  double m = INFINITY;
  size_t c;
  for (c = 0; c < net->nc; c++) {
    double a = vx_network_cell_area(net, c);
    if (!(a >= m)) {
      m = a;
      if (which) *which = c;
    }
  }
  return m;
}

void vx__remove_mean(size_t nv, double *x)
{
  double mx = 0, my = 0;
  size_t v;
  if (!nv) return;
  for (v = 0; v < nv; v++) {
    mx += x[2 * v];
    my += x[2 * v + 1];
  }
  mx /= (double)nv;
  my /= (double)nv;
  for (v = 0; v < nv; v++) {
    x[2 * v] -= mx;
    x[2 * v + 1] -= my;
  }
}

