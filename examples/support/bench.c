/* bench.c: the benchmark programs' shared helpers (bench.h). */
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <time.h>

static double bench_clock(clockid_t id)
{
  struct timespec ts;
  if (clock_gettime(id, &ts) != 0) return NAN;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double bench_wall(void) { return bench_clock(CLOCK_MONOTONIC); }

double bench_cpu(void) { return bench_clock(CLOCK_PROCESS_CPUTIME_ID); }

double bench_uniform01(bench_rng *r)
{
  unsigned long long z = (r->s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double bench_normal01(bench_rng *r)
{
  double u = bench_uniform01(r), v = bench_uniform01(r);
  return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

vx_status bench_start(vx_network **net, const char *in, int nx, int ny)
{
  return in ? vx_network_read(net, in) : vx_network_create_hexagonal(net, nx, ny, NULL);
}

vx_status bench_noisy_tensions(vx_network *net, double noise, bench_rng *r)
{
  size_t b;
  vx_status st = VX_OK;
  for (b = 0; b < vx_network_bond_count(net) && st == VX_OK; b++)
    st = vx_network_set_tension(net, b, VX_TABLE1_LAMBDA0 + noise * bench_normal01(r));
  return st;
}

vx_network *bench_displaced(const vx_network *balanced, bench_rng *r)
{
  vx_network *net = NULL;
  size_t nv, b, v, m, k;
  double *xy, *lmin;
  if (vx_network_clone(&net, balanced) != VX_OK) return NULL;
  nv = vx_network_vertex_count(net);
  xy = malloc(2 * nv * sizeof *xy);
  lmin = malloc(nv * sizeof *lmin);
  if (!xy || !lmin) {
    free(xy);
    free(lmin);
    vx_network_destroy(net);
    return NULL;
  }
  for (v = 0; v < nv; v++) lmin[v] = 0.1;
  for (b = 0; b < vx_network_bond_count(net); b++) {
    double l = 0.1 * vx_network_bond(net, b, &m, &k, NULL);
    if (l < lmin[m]) lmin[m] = l;
    if (l < lmin[k]) lmin[k] = l;
  }
  vx_network_get_positions(net, xy);
  for (v = 0; v < nv; v++) {
    xy[2 * v] += lmin[v] * bench_normal01(r);
    xy[2 * v + 1] += lmin[v] * bench_normal01(r);
  }
  if (vx_network_set_positions(net, xy) != VX_OK) {
    vx_network_destroy(net);
    net = NULL;
  }
  free(xy);
  free(lmin);
  return net;
}
