/* bench_relax: speed of force balance on noisy hexagonal networks.
 *
 * Prints, for each size, the cost of one Newton iteration split into
 * assembly / numeric factorization / solve, the wall time of Newton, FIRE,
 * FIRE 2.0, BFGS and CG to max force < tol as ratios measured in this run,
 * and the cost of the symbolic analysis with AMD, METIS and a reused
 * ordering after a T1. Usage: bench_relax [--sizes 30,100 | --in NETWORK_FILE] [--tol 1e-10]
 *                  [--seed S] [--noise 0.03] [--repeat R] [--protocol T [--perturb move|ou]
 *                  [--warm]]
 * --in benchmarks any network file (vx_network_read(); e.g. written by
 * examples/convert --network) instead of N x N hexagons: its tensions are
 * drawn as for the hexagons unless --protocol prepares it.
 *
 * The tensions are i.i.d. N(0.12, noise^2); noise 0.03 (DeltaLambda/Lambda0
 * = 0.25) because at 0.06 some bonds of a large network collapse to zero
 * length without T1 transitions (see docs/solver.md).
 *
 * With --protocol T the network is instead prepared by the quasistatic
 * protocol (DeltaLambda = the --noise value, T1s): 20 steps that bring the
 * tensions to their stationary statistics, then T tau more (T may be 0).
 * This is the disordered, soft network simulations live in (use --noise
 * 0.06, the paper's DeltaLambda). Each method then relaxes it from random
 * vertex displacements (--perturb move, default: the balanced state stays
 * the minimum) or after one exact OU update of the tensions (--perturb ou:
 * the problem of one protocol step, which often has no minimum at fixed
 * topology because a bond near the T1 threshold collapses). With --warm
 * every solver first balances the unperturbed network untimed (Newton
 * then reuses its analysis), as inside a protocol. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"

/* --in FILE: the network to benchmark instead of n x n hexagons. */
static const char *in_file;

static vx_network *start(int n)
{
  vx_network *net;
  if (bench_start(&net, in_file, n, n) != VX_OK) {
    fprintf(stderr, "create: %s\n", vx_last_error());
    exit(1);
  }
  return net;
}

/* The start network with i.i.d. tensions N(Lambda0, noise^2). */
static vx_network *make(int n, double noise, unsigned long long seed)
{
  vx_network *net = start(n);
  bench_rng r;
  r.s = seed;
  if (bench_noisy_tensions(net, noise, &r) != VX_OK) exit(1);
  return net;
}

/* Disordered network: tensions brought to their stationary statistics
 * (20 steps of 0.025 at tau_Lambda = 0.25: 2 tension correlation times),
 * then `tau` more tau of the default protocol (dt 0.01, tau_Lambda 1), all
 * at DeltaLambda = noise with T1s; force balanced at the end. */
static vx_network *prepared(int n, double tau, double noise, unsigned long long seed)
{
  vx_network *net;
  vx_protocol *p;
  vx_protocol_options o;
  int k;
  net = start(n);
  for (k = 0; k < 2; k++) {
    vx_protocol_options_init(&o);
    o.seed = (unsigned long)seed + (unsigned long)k;
    o.delta_lambda = noise;
    if (k == 0) {
      o.tau = 0.25;
      o.dt = 0.025;
      o.max_topology_rounds = 100; /* as examples/speed: many collapses per step */
    }
    if (vx_protocol_create(&p, net, &o) != VX_OK ||
        ((k == 0 || tau > 0) && vx_protocol_advance(p, k == 0 ? 0.5 : tau) != VX_OK)) {
      fprintf(stderr, "protocol: %s\n", vx_last_error());
      exit(1);
    }
    vx_protocol_destroy(p);
  }
  return net;
}

static double normal_cb(void *ctx) { return bench_normal01(ctx); }

/* One exact OU update of every tension (dt = 0.01 tau), left unrelaxed:
 * the perturbation every protocol step starts from. It often has no
 * minimum at fixed topology (a bond near the T1 threshold collapses; in
 * the protocol a T1 resolves it), hence --perturb move by default. */
static vx_network *ou_step(const vx_network *balanced, double noise, unsigned long long seed)
{
  vx_network *net;
  bench_rng g;
  vx_random r;
  g.s = seed + 1;
  r.uniform = NULL;
  r.gaussian = normal_cb;
  r.ctx = &g;
  if (vx_network_clone(&net, balanced) != VX_OK) exit(1);
  if (vx_network_ou_step(net, VX_TABLE1_LAMBDA0, noise, 0.01, VX_TABLE1_TAU, &r) != VX_OK) exit(1);
  return net;
}

/* Random displacement of every vertex (bench_displaced). */
static vx_network *moved(const vx_network *balanced, unsigned long long seed)
{
  bench_rng r;
  vx_network *net;
  r.s = seed + 2;
  if (!(net = bench_displaced(balanced, &r))) {
    fprintf(stderr, "displacement: %s\n", vx_last_error());
    exit(1);
  }
  return net;
}

/* Relax a clone of `proto` with a fresh solver; returns 1 on convergence
 * and the wall time in *secs (clone and solver creation included). With
 * `warm` (the balanced network `proto` was perturbed from), the solver
 * first balances a clone of `warm` untimed, then the clone takes proto's
 * tensions and only that second relaxation is timed: a solver that has
 * already worked on this topology, as in every step of a protocol. */
static int run(const vx_network *proto, const vx_network *warm, vx_method m, vx_ordering ord,
               int reuse, double tol, vx_relax_stats *st, double *secs)
{
  vx_network *net;
  vx_solver *s;
  vx_solver_options o;
  vx_status r;
  double t0 = bench_wall();
  size_t b;
  vx_solver_options_init(&o);
  o.method = m;
  o.ordering = ord;
  o.reuse_ordering = reuse;
  o.force_tolerance = tol;
  vx_network_clone(&net, warm ? warm : proto);
  if (vx_solver_create(&s, &o) != VX_OK) {
    fprintf(stderr, "solver: %s\n", vx_last_error());
    exit(1);
  }
  if (warm) {
    vx_solver_relax(s, net, st);
    for (b = 0; b < vx_network_bond_count(net); b++)
      vx_network_set_tension(net, b, vx_network_tension(proto, b));
    t0 = bench_wall();
  }
  r = vx_solver_relax(s, net, st);
  *secs = bench_wall() - t0;
  if (r != VX_OK)
    fprintf(stderr, "  %s: %s (fallbacks 0x%x)\n", vx_method_name(m), vx_last_error(),
            (unsigned)st->fallbacks);
  vx_solver_destroy(s);
  vx_network_destroy(net);
  return r == VX_OK;
}

int main(int argc, char **argv)
{
  int sizes[8] = {30, 100}, nsizes = 2, i, k, repeat = 3;
  double tol = 1e-10, noise = 0.03, ptau = -1, secs;
  int warm = 0, ou = 0;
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
    else if (!strcmp(argv[i], "--warm")) warm = 1;
    else if (!strcmp(argv[i], "--in") && i + 1 < argc) in_file = argv[++i];
    else if (!strcmp(argv[i], "--perturb") && i + 1 < argc && !strcmp(argv[i + 1], "ou"))
      ou = 1, i++;
    else if (!strcmp(argv[i], "--perturb") && i + 1 < argc && !strcmp(argv[i + 1], "move"))
      ou = 0, i++;
    else {
      printf("usage: %s [--sizes 30,100 | --in NETWORK_FILE] [--tol 1e-10] [--noise 0.03] "
             "[--seed S] [--repeat R] [--protocol TAU [--perturb move|ou] [--warm]]\n",
             argv[0]);
      return strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  if (ptau >= 0)
    printf("# libvertex %s bench_relax: tol %g, networks prepared by the protocol for %g tau "
           "after 20 stationary steps (DeltaLambda %g, T1s), then %s; %s solvers; seed %llu\n",
           vx_version(), tol, ptau, noise,
           ou ? "one OU step of the tensions" : "random vertex displacements",
           warm ? "warm" : "fresh", seed);
  else
    printf("# libvertex %s bench_relax: tol %g, tension noise %g, seed %llu\n", vx_version(), tol,
           noise, seed);
  if (in_file) nsizes = 1; /* the file's network, once */
  for (k = 0; k < nsizes; k++) {
    int n = sizes[k];
    vx_network *bal = ptau >= 0 ? prepared(n, ptau, noise, seed) : NULL;
    vx_network *net = bal ? (ou ? ou_step(bal, noise, seed) : moved(bal, seed))
                          : make(n, noise, seed);
    const vx_network *w = warm ? bal : NULL;
    vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)}, best = st;
    double tmeth[5];
    static const vx_method meth[5] = {VX_METHOD_NEWTON, VX_METHOD_FIRE, VX_METHOD_FIRE2,
                                      VX_METHOD_BFGS, VX_METHOD_CG};
    int ok[5], j, rep;
    size_t b;
    char label[64];
    if (in_file) snprintf(label, sizeof label, "%.50s", in_file);
    else snprintf(label, sizeof label, "%dx%d", n, n);
    printf("\n## %s network: %zu cells, %zu vertices (%zu dofs), start max force %.3g\n", label,
           vx_network_cell_count(net), vx_network_vertex_count(net),
           2 * vx_network_vertex_count(net), vx_network_max_force(net));
    /* Newton: best of `repeat` runs for the per-iteration split */
    memset(&best, 0, sizeof best);
    best.seconds = INFINITY;
    for (rep = 0; rep < repeat; rep++) {
      run(net, w, VX_METHOD_NEWTON, VX_ORDERING_AMD, 0, tol, &st, &secs);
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
      ok[j] = run(net, w, meth[j], VX_ORDERING_AMD, 0, tol, &st, &tmeth[j]);
      printf("%-7s %s: %.4f s, %d iterations, final f_max %.2e\n", vx_method_name(meth[j]),
             ok[j] ? "converged " : "NOT CONVERGED", tmeth[j], st.iterations, st.max_force);
    }
    for (j = 1; j < 5; j++)
      printf("ratio %s / newton wall time = %.1f%s\n", vx_method_name(meth[j]),
             tmeth[j] / tmeth[0], ok[j] ? "" : " (did not reach tol: a lower bound)");
    /* orderings: the analysis and factorization that follow a T1 (the
     * pattern changes, the size does not), with a fresh ordering or the
     * previous one reused (cholmod_analyze_p with the given permutation) */
    {
      static const vx_ordering ords[2] = {VX_ORDERING_AMD, VX_ORDERING_METIS};
      static const char *names[2] = {"AMD", "METIS"};
      for (j = 0; j < 4; j++) {
        vx_solver_options o;
        vx_solver *s;
        vx_network *c;
        vx_relax_stats s1 = {.struct_size = sizeof(vx_relax_stats)}, s2 = s1;
        vx_solver_options_init(&o);
        o.ordering = ords[j / 2];
        o.reuse_ordering = j % 2;
        o.force_tolerance = tol;
        if (vx_network_clone(&c, net) != VX_OK || vx_solver_create(&s, &o) != VX_OK) exit(1);
        vx_solver_relax(s, c, &s1);
        /* a T1 on bond 0 (any bond with 3-fold ends and 4+-sided cells) */
        for (b = 0; b < vx_network_bond_count(c); b++)
          if (vx_network_t1(c, b, 1, 0.05, 0) == VX_OK) break;
        vx_solver_relax(s, c, &s2);
        printf("ordering %-5s %s: first analysis %.3f ms, after a T1: analysis %.3f ms, "
               "factorization %.3f ms each\n",
               names[j / 2], j % 2 ? "reused" : "fresh ", 1e3 * s1.seconds_analysis,
               1e3 * s2.seconds_analysis,
               s2.factorizations ? 1e3 * s2.seconds_factorize / s2.factorizations : 0.0);
        vx_solver_destroy(s);
        vx_network_destroy(c);
      }
    }
    vx_network_destroy(net);
    vx_network_destroy(bal);
  }
  return 0;
}
