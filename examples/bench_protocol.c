/* bench_protocol: speed of the quasistatic protocol.
 *
 * Runs an N x N network at DeltaLambda/Lambda0 = 0.5, dt = 0.01 with T1s
 * (fixed box, then optionally simple shear) and prints simulated tau per
 * wall second, the split of the step cost (tensions, box, solver, topology,
 * observers), solver work per step (Newton iterations, factorizations,
 * analyses, PCG iterations) and the event counts.
 *
 * Usage: bench_protocol [--n 30 | --in NETWORK_FILE] [--tau 100] [--shear 0]
 *                       [--seed 1] [--no-lagged] [--pcg N] [--warm T] [--stationary]
 * --in runs any network file (vx_network_read(); e.g. one written by
 * examples/convert --network) instead of N x N hexagons. --warm T runs T
 * tau before the timed part (the stationary state instead of the start
 * from hexagons); rates are given per wall and per CPU second. --vs-paper
 * also runs vx_protocol_options_init_paper() on a copy of the warmed-up
 * network, tau by tau in alternation, and prints the throughput ratio.
 * --stationary draws the starting tensions from the stationary OU law
 * (vx_protocol_options::stationary_tensions): with --warm 30 a 30x30
 * network then runs at the stationary T1 rate (~0.1 per cell per tau),
 * where a warm-up of a few tau from uniform tensions has a third of it.
 * The event counts and the T1 rate printed are those of the timed window. */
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

/* CPU time of this process: the rate that does not depend on the load of a
 * shared machine (tau per CPU second) */
static double cpu_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct {
  long steps, iterations, factorizations, analyses, pcg, substeps, last_step;
  double s_total, s_assembly, s_analysis, s_factorize, s_solve;
} totals;

static vx_status count(void *ctx, const vx_network *net, vx_phase phase, const vx_observables *o)
{
  totals *t = ctx;
  (void)net;
  if (phase == VX_PHASE_RELAXED) {
    /* (the observer sees no STEP_END, whose O(N) observables would be
     * part of the timing: the first RELAXED of a step counts it) */
    if (o->step != t->last_step) {
      t->last_step = o->step;
      t->steps++;
      t->substeps += o->substeps;
    }
    t->iterations += o->solver.iterations;
    t->factorizations += o->solver.factorizations;
    t->analyses += o->solver.analyses;
    t->pcg += o->solver.pcg_iterations;
    t->s_total += o->solver.seconds;
    t->s_assembly += o->solver.seconds_assembly;
    t->s_analysis += o->solver.seconds_analysis;
    t->s_factorize += o->solver.seconds_factorize;
    t->s_solve += o->solver.seconds_solve;
  }
  return VX_OK;
}

int main(int argc, char **argv)
{
  int n = 30, i, lagged = 1, reuse = 0;
  vx_ordering ordering = VX_ORDERING_AMD;
  double tol = 0, noise = VX_TABLE1_DELTA_LAMBDA, warm = 0;
  int frozen = 0, pcg = -1, global = 0, paper = 0, vs_paper = 0, stationary = 0;
  vx_network *net2 = NULL;
  vx_protocol *p2 = NULL;
  double cpu2 = 0;
  double tau = 100, shear = 0, t0, c0, wall, cpu, tt, tb, ts, tp, to, tt0, tb0, ts0, tp0, to0;
  unsigned long seed = 1;
  const char *in = NULL;
  char size[64];
  vx_network *net;
  vx_protocol *p;
  vx_protocol_options o;
  vx_solver_options so;
  vx_event_counts c, cw;
  totals tot;
  vx_status st;
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--n") && i + 1 < argc) n = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--tau") && i + 1 < argc) tau = atof(argv[++i]);
    else if (!strcmp(argv[i], "--shear") && i + 1 < argc) shear = atof(argv[++i]);
    else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoul(argv[++i], NULL, 10);
    else if (!strcmp(argv[i], "--no-lagged")) lagged = 0;
    else if (!strcmp(argv[i], "--reuse-ordering")) reuse = 1;
    else if (!strcmp(argv[i], "--metis")) ordering = VX_ORDERING_METIS;
    else if (!strcmp(argv[i], "--tol") && i + 1 < argc) tol = atof(argv[++i]);
    else if (!strcmp(argv[i], "--noise") && i + 1 < argc) noise = atof(argv[++i]);
    else if (!strcmp(argv[i], "--frozen")) frozen = 1;
    else if (!strcmp(argv[i], "--pcg") && i + 1 < argc) pcg = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--warm") && i + 1 < argc) warm = atof(argv[++i]);
    else if (!strcmp(argv[i], "--global") && i + 1 < argc) global = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--paper")) paper = 1;
    else if (!strcmp(argv[i], "--vs-paper")) vs_paper = 1;
    else if (!strcmp(argv[i], "--stationary")) stationary = 1;
    else if (!strcmp(argv[i], "--in") && i + 1 < argc) in = argv[++i];
    else {
      printf("usage: %s [--n 30 | --in NETWORK_FILE] [--tau 100] [--shear v0] [--seed S] "
             "[--no-lagged] [--reuse-ordering] [--metis] [--tol F] [--noise DeltaLambda] "
             "[--frozen] [--pcg N] [--warm T] [--stationary] [--global K] [--paper] [--vs-paper]\n", argv[0]);
      return strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  /* --in: any network file (vx_network_write(), examples/convert --network) */
  if ((in ? vx_network_read(&net, in) : vx_network_create_hexagonal(&net, n, n, NULL)) != VX_OK) {
    fprintf(stderr, "%s\n", vx_last_error());
    return 1;
  }
  if (in) snprintf(size, sizeof size, "%zu cells from %.40s", vx_network_cell_count(net), in);
  else snprintf(size, sizeof size, "%dx%d", n, n);
  if (paper) vx_protocol_options_init_paper(&o);
  else vx_protocol_options_init(&o);
  vx_solver_options_init(&so);
  o.solver = &so;
  o.seed = seed;
  /* no STEP_END notifications (the observer reads the solver statistics) */
  o.record_interval = 1 << 30;
  if (global > 0) o.global_interval = global;
  so.lagged_factor = lagged;
  so.reuse_ordering = reuse;
  so.ordering = ordering;
  if (tol > 0) so.force_tolerance = tol;
  o.delta_lambda = noise;
  o.topology = !frozen;
  o.stationary_tensions = stationary;
  if (pcg >= 0) so.max_pcg_iterations = pcg;
  if (vx_protocol_create(&p, net, &o) != VX_OK) {
    fprintf(stderr, "%s\n", vx_last_error());
    return 1;
  }
  if (shear > 0) vx_protocol_set_box(p, VX_BOX_SIMPLE_SHEAR, shear);
  if (warm > 0 && vx_protocol_advance(p, warm) != VX_OK) {
    /* untimed: the stationary state, not the start from hexagons */
    fprintf(stderr, "warm-up: %s\n", vx_last_error());
    return 1;
  }
  if (vs_paper) {
    /* the paper's method on a copy of the same (warmed-up) network, run in
     * alternation with the options above: the throughput ratio is
     * measured in one run, on a shared machine */
    vx_protocol_options po;
    vx_protocol_options_init_paper(&po);
    po.seed = seed + 1;
    po.delta_lambda = noise;
    po.topology = !frozen;
    if (vx_network_clone(&net2, net) != VX_OK || vx_protocol_create(&p2, net2, &po) != VX_OK) {
      fprintf(stderr, "%s\n", vx_last_error());
      return 1;
    }
    if (shear > 0) vx_protocol_set_box(p2, VX_BOX_SIMPLE_SHEAR, shear);
  }
  vx_protocol_counts(p, &cw);
  memset(&tot, 0, sizeof tot);
  tot.last_step = -1;
  vx_protocol_set_observer(p, count, &tot);
  printf("# libvertex %s bench_protocol: %s, DeltaLambda %g%s, dt %g, %g tau, shear %g, "
         "seed %lu, lagged factor %d, ordering %s%s, tolerance %g\n",
         vx_version(), size, noise, frozen ? " (topology frozen)" : "", o.dt, tau, shear, seed,
         lagged,
         ordering == VX_ORDERING_METIS ? "METIS" : "AMD", reuse ? " (reused)" : "",
         so.force_tolerance);
  /* the split below is of the measured window only (the warm-up's time
   * is in the protocol's timers already) */
  vx_protocol_timing(p, &tt0, &tb0, &ts0, &tp0, &to0);
  t0 = now();
  c0 = cpu_now();
  for (i = 0; i < (int)(tau + 0.5); i++) {
    st = vx_protocol_advance(p, 1.0);
    if (st != VX_OK) {
      fprintf(stderr, "t = %g: %s\n", vx_protocol_time(p), vx_last_error());
      return 1;
    }
    if (p2) {
      double a = cpu_now(), aw = now();
      st = vx_protocol_advance(p2, 1.0);
      cpu2 += cpu_now() - a;
      c0 += cpu_now() - a; /* not this protocol's time */
      t0 += now() - aw;
      if (st != VX_OK) {
        fprintf(stderr, "paper settings, t = %g: %s\n", vx_protocol_time(p2), vx_last_error());
        return 1;
      }
    }
    if ((i + 1) % 10 == 0)
      fprintf(stderr, "\r  t = %.0f / %.0f, %.2f tau/s", vx_protocol_time(p), tau,
              vx_protocol_time(p) / (now() - t0));
  }
  wall = now() - t0;
  cpu = cpu_now() - c0;
  fprintf(stderr, "\n");
  vx_protocol_counts(p, &c);
  vx_protocol_timing(p, &tt, &tb, &ts, &tp, &to);
  tt -= tt0;
  tb -= tb0;
  ts -= ts0;
  tp -= tp0;
  to -= to0;
  printf("simulated %.1f tau in %.2f s: %.2f tau per wall second (%.2f ms per step)\n",
         vx_protocol_time(p) - warm, wall, (vx_protocol_time(p) - warm) / wall,
         1e3 * wall / (double)tot.steps);
  printf("CPU %.2f s: %.3f tau per CPU second (%.2f ms CPU per step)\n", cpu,
         (vx_protocol_time(p) - warm) / cpu, 1e3 * cpu / (double)tot.steps);
  printf("split: tensions %.1f%%, box %.1f%%, solver %.1f%%, topology %.1f%%, observers %.1f%%, "
         "other %.1f%%\n",
         100 * tt / wall, 100 * tb / wall, 100 * ts / wall, 100 * tp / wall, 100 * to / wall,
         100 * (wall - tt - tb - ts - tp - to) / wall);
  printf("per step: %.2f Newton iterations, %.3f factorizations, %.4f analyses, %.2f PCG "
         "iterations, %.3f sub-steps\n",
         (double)tot.iterations / (double)tot.steps, (double)tot.factorizations / (double)tot.steps,
         (double)tot.analyses / (double)tot.steps, (double)tot.pcg / (double)tot.steps,
         (double)tot.substeps / (double)tot.steps);
  printf("solver split (share of solver time %.2f s): assembly %.1f%%, analysis %.1f%%, "
         "factorization %.1f%%, solves and PCG %.1f%%, other %.1f%%\n",
         tot.s_total, 100 * tot.s_assembly / tot.s_total, 100 * tot.s_analysis / tot.s_total,
         100 * tot.s_factorize / tot.s_total, 100 * tot.s_solve / tot.s_total,
         100 * (tot.s_total - tot.s_assembly - tot.s_analysis - tot.s_factorize - tot.s_solve) /
           tot.s_total);
  /* (the counts since the start, warm-up included, then the timed window's) */
  printf("events: %zu T1, %zu reverted, %zu extrusions, %zu divisions since the start (%.3f T1 "
         "per cell per tau); in the timed window %zu T1, %zu reverted (%.3f T1 per cell per "
         "tau)\n",
         c.t1, c.t1_reverted, c.extrusions, c.divisions,
         (double)c.t1 / (double)vx_network_cell_count(net) / vx_protocol_time(p),
         c.t1 - cw.t1, c.t1_reverted - cw.t1_reverted,
         (double)(c.t1 - cw.t1) / (double)vx_network_cell_count(net) /
           (vx_protocol_time(p) - warm));
  if (p2) {
    double tp2 = (double)(int)(tau + 0.5);
    printf("paper settings (vx_protocol_options_init_paper: dt 0.01, tolerance 1e-10, global "
           "balance every step), same network, alternated tau by tau: %.3f tau per CPU second\n",
           tp2 / cpu2);
    printf("throughput ratio, these options / the paper's: %.2f\n",
           ((vx_protocol_time(p) - warm) / cpu) / (tp2 / cpu2));
    vx_protocol_destroy(p2);
    vx_network_destroy(net2);
  }
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  return 0;
}
