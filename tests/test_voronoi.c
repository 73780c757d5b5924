/* Disordered starts from periodic Voronoi tessellations
 * (vx_network_create_voronoi, issue 20, acceptance 2): for N = 100, 900
 * and 10^4 cells the network builds, passes vx_network_check, relaxes with
 * Newton to 1e-10; the same seed gives bitwise the same network; the mean
 * shape index after relaxation is printed (docs/polygons-vtk.md records
 * it). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "testutil.h"
#include "vertex/topology.h"

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Bitwise equality of two networks: positions, bonds, tensions, cells. */
static int identical(const vx_network *a, const vx_network *b)
{
  size_t nv = vx_network_vertex_count(a), nb = vx_network_bond_count(a), i;
  double *xa, *xb;
  int same;
  if (nv != vx_network_vertex_count(b) || nb != vx_network_bond_count(b) ||
      vx_network_cell_count(a) != vx_network_cell_count(b))
    return 0;
  xa = malloc(2 * nv * sizeof(double));
  xb = malloc(2 * nv * sizeof(double));
  vx_network_get_positions(a, xa);
  vx_network_get_positions(b, xb);
  same = memcmp(xa, xb, 2 * nv * sizeof(double)) == 0;
  for (i = 0; i < nb && same; i++) {
    size_t m1, n1, m2, n2;
    int s1[2], s2[2];
    double l1 = vx_network_bond(a, i, &m1, &n1, s1), l2 = vx_network_bond(b, i, &m2, &n2, s2);
    same = m1 == m2 && n1 == n2 && s1[0] == s2[0] && s1[1] == s2[1] &&
           memcmp(&l1, &l2, sizeof l1) == 0;
  }
  for (i = 0; i < vx_network_cell_count(a) && same; i++) {
    size_t va[64], vb[64], n = vx_network_cell_polygon(a, i, 64, va, NULL);
    same = n == vx_network_cell_polygon(b, i, 64, vb, NULL) &&
           memcmp(va, vb, (n < 64 ? n : 64) * sizeof(size_t)) == 0;
  }
  free(xa);
  free(xb);
  return same;
}

/* Newton force balance; where a bond collapses (no minimum at fixed
 * topology), a topology pass (T1 merges and splits, no extrusion, no
 * noise) and again, as the protocol does within a step. */
static vx_status relax_t1(vx_network *net, vx_relax_stats *stats, int *rounds)
{
  vx_solver *s = NULL;
  vx_topology_options t;
  vx_status st;
  vx_topology_options_init(&t);
  t.delta_lambda = 0;
  t.a_min = 0;
  vx_solver_create(&s, NULL);
  *rounds = 0;
  for (;;) {
    int changed = 0;
    st = vx_solver_relax(s, net, stats);
    if (st != VX_ERR_NOT_CONVERGED || *rounds >= 200) break;
    if (vx_topology_apply(net, &t, NULL, NULL, 0, NULL, &changed) != VX_OK || !changed) break;
    (*rounds)++;
  }
  vx_solver_destroy(s);
  return st;
}

/* Voronoi cells are convex: every corner turns left. */
static int convex(const vx_network *net)
{
  size_t c, k;
  double xy[128];
  for (c = 0; c < vx_network_cell_count(net); c++) {
    size_t n = vx_network_cell_polygon(net, c, 64, NULL, xy);
    for (k = 0; k < n; k++) {
      const double *a = xy + 2 * k, *b = xy + 2 * ((k + 1) % n), *d = xy + 2 * ((k + 2) % n);
      if ((b[0] - a[0]) * (d[1] - b[1]) - (b[1] - a[1]) * (d[0] - b[0]) <= 0) return 0;
    }
  }
  return 1;
}

static void test_sizes(void)
{
  static const size_t sizes[3] = {100, 900, 10000};
  /* Lloyd steps that make the fixed-topology relaxation converge at every
   * size here (a raw Poisson-Voronoi start has bonds that collapse) */
  const int lloyd = 30;
  int i;
  for (i = 0; i < 3; i++) {
    vx_network *net = NULL, *again = NULL;
    vx_solver *s = NULL;
    vx_relax_stats stats = {.struct_size = sizeof(vx_relax_stats)};
    double t0 = now(), t1, t2, si, q0;
    size_t v;
    int deg3 = 1;
    vx_status st = vx_network_create_voronoi(&net, sizes[i], 1.0, 42, lloyd, NULL);
    t1 = now();
    VXT_STATUS(st, VX_OK, "Voronoi network");
    if (st != VX_OK) continue;
    VXT_CHECK(vx_network_cell_count(net) == sizes[i] && vx_network_vertex_count(net) == 2 * sizes[i],
              "N = %zu: %zu cells, %zu vertices (3-fold: 2N)", sizes[i], vx_network_cell_count(net),
              vx_network_vertex_count(net));
    for (v = 0; v < vx_network_vertex_count(net); v++) deg3 &= vx_network_vertex_degree(net, v) == 3;
    VXT_CHECK(deg3, "every vertex is 3-fold");
    VXT_STATUS(vx_network_check(net), VX_OK, "passes vx_network_check");
    VXT_CHECK(convex(net), "every Voronoi cell is convex");
    vx_network_mean_shape(net, NULL, NULL, &q0, NULL);
    vx_solver_create(&s, NULL);
    st = vx_solver_relax(s, net, &stats);
    t2 = now();
    VXT_STATUS(st, VX_OK, "Newton relaxation, default options (1e-10)");
    VXT_CHECK(stats.max_force < 1e-10, "max force %.2e < 1e-10 after %d iterations",
              stats.max_force, stats.iterations);
    vx_network_mean_shape(net, NULL, NULL, &si, NULL);
    printf("voronoi N=%zu lloyd=%d: build %.3f s, relax %.3f s (%d Newton iterations), mean "
           "shape index %.4f before, %.4f after relaxation\n",
           sizes[i], lloyd, t1 - t0, t2 - t1, stats.iterations, q0, si);
    vx_solver_destroy(s);
    /* the same seed: bitwise the same network (compared unrelaxed) */
    VXT_STATUS(vx_network_create_voronoi(&again, sizes[i], 1.0, 42, lloyd, NULL), VX_OK,
               "the same seed again");
    vx_network_destroy(net);
    net = NULL;
    vx_network_create_voronoi(&net, sizes[i], 1.0, 42, lloyd, NULL);
    VXT_CHECK(identical(net, again), "N = %zu: the same seed gives bitwise the same network",
              sizes[i]);
    vx_network_destroy(again);
    vx_network_destroy(net);
  }
}

/* Raw Poisson-Voronoi starts (no Lloyd step): bonds collapse at fixed
 * topology, so force balance needs T1s; then Newton reaches 1e-10. (At
 * N = 10^4 this takes ~5 min: measured once, docs/polygons-vtk.md.) */
static void test_raw(void)
{
  static const size_t sizes[2] = {100, 900};
  int i;
  for (i = 0; i < 2; i++) {
    vx_network *net = NULL;
    vx_relax_stats stats = {.struct_size = sizeof(vx_relax_stats)};
    int rounds;
    double t0 = now(), si, q0;
    vx_status st;
    VXT_STATUS(vx_network_create_voronoi(&net, sizes[i], 1.0, 42, 0, NULL), VX_OK,
               "raw Voronoi network (no Lloyd step)");
    if (!net) continue;
    VXT_STATUS(vx_network_check(net), VX_OK, "passes vx_network_check");
    vx_network_mean_shape(net, NULL, NULL, &q0, NULL);
    st = relax_t1(net, &stats, &rounds);
    VXT_STATUS(st, VX_OK, "Newton relaxation with T1s");
    VXT_CHECK(stats.max_force < 1e-10, "max force %.2e < 1e-10 after %d topology rounds",
              stats.max_force, rounds);
    VXT_STATUS(vx_network_check(net), VX_OK, "still valid after the T1s");
    vx_network_mean_shape(net, NULL, NULL, &si, NULL);
    printf("voronoi N=%zu lloyd=0: relaxed with %d topology rounds in %.3f s, mean shape index "
           "%.4f before, %.4f after relaxation\n",
           sizes[i], rounds, now() - t0, q0, si);
    vx_network_destroy(net);
  }
}

static void test_box_and_seeds(void)
{
  vx_network *a = NULL, *b = NULL;
  vx_mechanics m;
  double lx, ly, skew;
  vx_mechanics_init(&m);
  m.A0 = 1.3;
  VXT_STATUS(vx_network_create_voronoi(&a, 50, 2.0, 9, 3, &m), VX_OK, "aspect 2, A0 = 1.3");
  vx_network_box(a, &lx, &ly, &skew);
  VXT_NEAR(lx / ly, 2.0, 1e-14, "Lx / Ly = aspect");
  VXT_NEAR(lx * ly, 50 * 1.3, 1e-12, "box area N A0");
  VXT_NEAR(skew, 0, 0, "no skew");
  VXT_STATUS(vx_network_create_voronoi(&b, 50, 2.0, 10, 3, &m), VX_OK, "another seed");
  VXT_CHECK(!identical(a, b), "another seed gives another network");
  vx_network_destroy(b);
  b = NULL;
  VXT_STATUS(vx_network_create_voronoi(&b, 50, 2.0, 9, 4, &m), VX_OK, "one more Lloyd step");
  VXT_CHECK(!identical(a, b), "Lloyd steps change the network");
  vx_network_destroy(b);
  b = NULL;
  /* 4 cells: seed 1 touches its own image in its first draw (measured),
   * the second draw does not */
  VXT_STATUS(vx_network_create_voronoi(&b, 4, 1.0, 1, 0, NULL), VX_OK,
             "the smallest network: 4 cells (seeds drawn again)");
  VXT_STATUS(vx_network_check(b), VX_OK, "4-cell Voronoi network is valid");
  vx_network_destroy(b);
  b = (vx_network *)&b;
  VXT_STATUS(vx_network_create_voronoi(&b, 100, 0.01, 1, 0, NULL), VX_ERR_NUMERIC,
             "a box 1 cell wide");
  VXT_CHECK(b == NULL && strstr(vx_last_error(), "too narrow"), "... is refused as too narrow");
  vx_network_destroy(a);
}

/* No global state: Voronoi networks (Qhull runs) on two threads at once
 * are bitwise the ones made alone. */
typedef struct {
  unsigned long seed;
  vx_network *net;
  vx_status st;
} job;

static void *worker(void *arg)
{
  job *j = arg;
  j->st = vx_network_create_voronoi(&j->net, 400, 1.0, j->seed, 5, NULL);
  return NULL;
}

static void test_threads(void)
{
  job jobs[2] = {{5, NULL, VX_OK}, {6, NULL, VX_OK}};
  pthread_t th[2];
  int i;
  for (i = 0; i < 2; i++) pthread_create(&th[i], NULL, worker, &jobs[i]);
  for (i = 0; i < 2; i++) pthread_join(th[i], NULL);
  for (i = 0; i < 2; i++) {
    vx_network *alone = NULL;
    VXT_STATUS(jobs[i].st, VX_OK, "Voronoi network on a thread");
    vx_network_create_voronoi(&alone, 400, 1.0, jobs[i].seed, 5, NULL);
    VXT_CHECK(jobs[i].net && identical(jobs[i].net, alone),
              "seed %lu: two threads at once give the networks made alone", jobs[i].seed);
    vx_network_destroy(alone);
    vx_network_destroy(jobs[i].net);
  }
}

static void test_bad(void)
{
  vx_network *n = (vx_network *)&n;
  vx_mechanics m;
  VXT_STATUS(vx_network_create_voronoi(NULL, 100, 1, 1, 0, NULL), VX_ERR_INVALID_ARG, "NULL out");
  VXT_STATUS(vx_network_create_voronoi(&n, 3, 1, 1, 0, NULL), VX_ERR_INVALID_ARG, "3 cells");
  VXT_CHECK(n == NULL, "out is NULL on failure");
  VXT_STATUS(vx_network_create_voronoi(&n, 100, 0, 1, 0, NULL), VX_ERR_INVALID_ARG, "aspect 0");
  VXT_STATUS(vx_network_create_voronoi(&n, 100, NAN, 1, 0, NULL), VX_ERR_INVALID_ARG, "aspect NaN");
  VXT_STATUS(vx_network_create_voronoi(&n, 100, 1000, 1, 0, NULL), VX_ERR_INVALID_ARG,
             "aspect 1000");
  VXT_STATUS(vx_network_create_voronoi(&n, 100, 1, 1, -1, NULL), VX_ERR_INVALID_ARG,
             "negative Lloyd steps");
  vx_mechanics_init(&m);
  m.K = NAN;
  VXT_STATUS(vx_network_create_voronoi(&n, 100, 1, 1, 0, &m), VX_ERR_INVALID_ARG, "NaN K");
  VXT_CHECK(n == NULL, "nothing created");
}

static const vxt_case cases[] = {
    VXT_CASE(test_bad),
    VXT_CASE(test_box_and_seeds),
    VXT_CASE(test_threads),
    VXT_CASE(test_sizes),
    VXT_CASE(test_raw),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "voronoi", cases, VXT_NCASES(cases));
}
