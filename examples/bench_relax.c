/* bench_relax: speed of force balance on noisy hexagonal networks.
 *
 * Prints, for each size, the cost of one Newton iteration split into
 * assembly / numeric factorization / solve, the wall time of Newton, FIRE,
 * FIRE 2.0, BFGS and CG to max force < tol as ratios measured in this run,
 * and the cost of the symbolic analysis with AMD, METIS and a reused
 * ordering. Usage: bench_relax [--sizes 30,100] [--tol 1e-10] [--seed S]
 *                  [--noise 0.03] [--repeat R]
 *
 * The tensions are i.i.d. N(0.12, noise^2); noise 0.03 (DeltaLambda/Lambda0
 * = 0.25) because at 0.06 some bonds of a large network collapse to zero
 * length without T1 transitions (see docs/solver.md).
 *
 * With --protocol T the network is instead prepared by the quasistatic
 * protocol (DeltaLambda = 0.06, T1s) for T tau: a disordered, relaxed
 * network. Each method then solves the problem of one protocol step: the
 * force balance after one exact OU update of all tensions (dt = 0.01),
 * the workload of every step of a simulation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "vertex.h"

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* splitmix64 + Box-Muller: a self-contained, reproducible generator */
static unsigned long long rng_state;
static double uniform01(void)
{
  unsigned long long z = (rng_state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}
static double normal01(void)
{
  return sqrt(-2.0 * log(uniform01())) * cos(6.283185307179586 * uniform01());
}

static vx_network *make(int n, double noise, unsigned long long seed)
{
  vx_network *net;
  size_t b;
  if (vx_network_create_hexagonal(&net, n, n, NULL) != VX_OK) {
    fprintf(stderr, "create: %s\n", vx_last_error());
    exit(1);
  }
  rng_state = seed;
  for (b = 0; b < vx_network_bond_count(net); b++)
    vx_network_set_tension(net, b, 0.12 + noise * normal01());
  return net;
}

/* Disordered network: the protocol at DeltaLambda = 0.06 with T1s for
 * `tau`, then one OU step of the tensions (dt = 0.01) left unrelaxed. */
static vx_network *prepared(int n, double tau, unsigned long long seed)
{
  vx_network *net;
  vx_protocol *p;
  vx_protocol_options o;
  size_t b;
  double a = exp(-0.01), s;
  if (vx_network_create_hexagonal(&net, n, n, NULL) != VX_OK) exit(1);
  vx_protocol_options_init(&o);
  o.seed = (unsigned long)seed;
  if (vx_protocol_create(&p, net, &o) != VX_OK || vx_protocol_advance(p, tau) != VX_OK) {
    fprintf(stderr, "protocol: %s\n", vx_last_error());
    exit(1);
  }
  vx_protocol_destroy(p);
  rng_state = seed + 1;
  s = 0.06 * sqrt(1 - a * a);
  for (b = 0; b < vx_network_bond_count(net); b++)
    vx_network_set_tension(net, b, 0.12 + (vx_network_tension(net, b) - 0.12) * a + s * normal01());
  return net;
}

static int run(vx_network *proto, vx_method m, vx_ordering ord, int reuse, double tol,
               vx_relax_stats *st)
{
  vx_network *net;
  vx_solver *s;
  vx_solver_options o;
  vx_status r;
  vx_solver_options_init(&o);
  o.method = m;
  o.ordering = ord;
  o.reuse_ordering = reuse;
  o.force_tolerance = tol;
  vx_network_clone(&net, proto);
  if (vx_solver_create(&s, &o) != VX_OK) {
    fprintf(stderr, "solver: %s\n", vx_last_error());
    exit(1);
  }
  r = vx_solver_relax(s, net, st);
  vx_solver_destroy(s);
  vx_network_destroy(net);
  return r == VX_OK;
}

int main(int argc, char **argv)
{
  int sizes[8] = {30, 100}, nsizes = 2, i, k, repeat = 3;
  double tol = 1e-10, noise = 0.03, ptau = 0;
  unsigned long long seed = 42;
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--sizes") && i + 1 < argc) {
      char *p = argv[++i];
      nsizes = 0;
      while (*p && nsizes < 8) {
        sizes[nsizes++] = (int)strtol(p, &p, 10);
        if (*p == ',') p++;
      }
    } else if (!strcmp(argv[i], "--tol") && i + 1 < argc) tol = atof(argv[++i]);
    else if (!strcmp(argv[i], "--noise") && i + 1 < argc) noise = atof(argv[++i]);
    else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], NULL, 10);
    else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--protocol") && i + 1 < argc) ptau = atof(argv[++i]);
    else {
      printf("usage: %s [--sizes 30,100] [--tol 1e-10] [--noise 0.03] [--seed S] [--repeat R] "
             "[--protocol TAU]\n",
             argv[0]);
      return strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  if (ptau > 0)
    printf("# libvertex %s bench_relax: tol %g, networks prepared by the protocol for %g tau "
           "(DeltaLambda 0.06, T1s), then one OU step; seed %llu\n",
           vx_version(), tol, ptau, seed);
  else
    printf("# libvertex %s bench_relax: tol %g, tension noise %g, seed %llu\n", vx_version(), tol,
           noise, seed);
  for (k = 0; k < nsizes; k++) {
    int n = sizes[k];
    vx_network *net = ptau > 0 ? prepared(n, ptau, seed) : make(n, noise, seed);
    vx_relax_stats st, best;
    double tmeth[5];
    static const vx_method meth[5] = {VX_METHOD_NEWTON, VX_METHOD_FIRE, VX_METHOD_FIRE2,
                                      VX_METHOD_BFGS, VX_METHOD_CG};
    int ok[5], j, rep;
    printf("\n## %dx%d network: %zu cells, %zu vertices (%zu dofs)\n", n, n,
           vx_network_cell_count(net), vx_network_vertex_count(net),
           2 * vx_network_vertex_count(net));
    /* Newton: best of `repeat` runs for the per-iteration split */
    memset(&best, 0, sizeof best);
    best.seconds = INFINITY;
    for (rep = 0; rep < repeat; rep++) {
      run(net, VX_METHOD_NEWTON, VX_ORDERING_AMD, 0, tol, &st);
      if (st.seconds < best.seconds) best = st;
    }
    printf("newton: %d iterations, %d factorizations, %d analyses, f_max %.2e, %.4f s\n",
           best.iterations, best.factorizations, best.analyses, best.max_force, best.seconds);
    printf("  per iteration: assembly %.3f ms, factorization %.3f ms, solve %.3f ms; "
           "analysis (once) %.3f ms\n",
           1e3 * best.seconds_assembly / best.iterations,
           1e3 * best.seconds_factorize / best.factorizations,
           1e3 * best.seconds_solve / best.iterations, 1e3 * best.seconds_analysis);
    printf("  iteration cost / one numeric factorization = %.2f\n",
           (best.seconds - best.seconds_analysis) / best.iterations /
               (best.seconds_factorize / best.factorizations));
    for (j = 0; j < 5; j++) {
      double t0 = now();
      ok[j] = run(net, meth[j], VX_ORDERING_AMD, 0, tol, &st);
      tmeth[j] = now() - t0;
      printf("%-7s %s: %.4f s, %d iterations, final f_max %.2e\n", vx_method_name(meth[j]),
             ok[j] ? "converged " : "NOT CONVERGED", tmeth[j], st.iterations, st.max_force);
    }
    for (j = 1; j < 5; j++)
      printf("ratio %s / newton wall time = %.1f%s\n", vx_method_name(meth[j]),
             tmeth[j] / tmeth[0], ok[j] ? "" : " (did not reach tol: a lower bound)");
    /* orderings: analysis + factorization cost */
    {
      static const vx_ordering ords[3] = {VX_ORDERING_AMD, VX_ORDERING_METIS, VX_ORDERING_AUTO};
      static const char *names[3] = {"AMD", "METIS", "auto"};
      for (j = 0; j < 3; j++) {
        run(net, VX_METHOD_NEWTON, ords[j], 0, tol, &st);
        printf("ordering %-5s: analysis %.3f ms, factorization %.3f ms each\n", names[j],
               1e3 * st.seconds_analysis, 1e3 * st.seconds_factorize / st.factorizations);
      }
    }
    vx_network_destroy(net);
  }
  return 0;
}
