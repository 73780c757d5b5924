/* speed_scaling.c: parts 3 and 4 of speed, the cost per step against the
 * number of cells (speed_scaling.tsv) and of the optional features
 * (speed_features.tsv). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "speed.h"

/* ------------------------------------------------------- 3. scaling --- */

typedef struct {
  double assembly, analysis, factorize, solve;
  long relaxations;
} split_acc;

static vx_status split_obs(void *ctx, const vx_network *net, vx_phase phase,
                           const vx_observables *o)
{
  split_acc *s = ctx;
  (void)net;
  if (phase == VX_PHASE_RELAXED) {
    s->assembly += o->solver.seconds_assembly;
    s->analysis += o->solver.seconds_analysis;
    s->factorize += o->solver.seconds_factorize;
    s->solve += o->solver.seconds_solve;
    s->relaxations++;
  }
  return VX_OK;
}

/* Per-step cost of a running protocol over `meas` steps after `warm`:
 * total (without observers), tensions, box, solver, topology, observer. */
typedef struct {
  double total, cpu, tensions, box, solver, topology, observers;
  split_acc split;
} step_cost;

static int measure_steps(vx_protocol *p, int warm, int meas, int split, step_cost *c)
{
  double t0, c0, a0[5], a1[5];
  int i;
  memset(c, 0, sizeof *c);
  for (i = 0; i < warm; i++)
    if (vx_protocol_step(p) != VX_OK) return speed_fail("warm-up step");
  if (split) vx_protocol_set_observer(p, split_obs, &c->split);
  vx_protocol_timing(p, &a0[0], &a0[1], &a0[2], &a0[3], &a0[4]);
  t0 = fig_now();
  c0 = bench_cpu();
  for (i = 0; i < meas; i++)
    if (vx_protocol_step(p) != VX_OK) return speed_fail("measured step");
  c->total = fig_now() - t0;
  c->cpu = (bench_cpu() - c0) / meas;
  vx_protocol_timing(p, &a1[0], &a1[1], &a1[2], &a1[3], &a1[4]);
  if (split) vx_protocol_set_observer(p, NULL, NULL);
  c->tensions = (a1[0] - a0[0]) / meas;
  c->box = (a1[1] - a0[1]) / meas;
  c->solver = (a1[2] - a0[2]) / meas;
  c->topology = (a1[3] - a0[3]) / meas;
  c->observers = (a1[4] - a0[4]) / meas;
  c->total = c->total / meas - c->observers;
  c->split.assembly /= meas;
  c->split.analysis /= meas;
  c->split.factorize /= meas;
  c->split.solve /= meas;
  return 0;
}



int speed_run_scaling(const fig_args *a, const scaling_scale *sc, double *exponent)
{
  fig_tsv *t = fig_tsv_open(a, "speed_scaling.tsv",
                            "cost per quasistatic step against the number of cells, split");
  double lx[8], ly[8], lc[8], sx = 0, sy = 0, sxx = 0, sxy = 0, sc_ = 0, sxc = 0, expo_cpu;
  int k;
  if (!t) return -1;
  fig_tsv_param(t, "protocol",
                "NxN hexagons brought to the stationary tension noise (20 steps of 0.025 at tau 0.25), then "
                "fixed box, dt 0.01, tau 1, DeltaLambda 0.06, T1s, Newton 1e-10 (lagged factor); "
                "%d warm-up steps, %d measured",
                sc->warm, sc->meas);
  fig_tsv_columns(t, "cells[1]", "step[s]", "step_cpu[s]", "assembly[s]", "analysis[s]", "factorization[s]",
                  "solve[s]", "topology[s]", "rest[s]", "relaxations[1]", NULL);
  printf("\nscaling (cost per quasistatic step):\n");
  for (k = 0; k < sc->nsizes; k++) {
    vx_network *net;
    vx_protocol_options o;
    vx_protocol *p;
    step_cost c;
    double ncell, rest;
    vx_protocol_options_init(&o);
    o.seed = a->seed;
    if (!(p = speed_stationary(sc->sizes[k], a->seed + 7u, &o, &net))) return -1;
    if (measure_steps(p, sc->warm, sc->meas, 1, &c) != 0) return -1;
    ncell = (double)vx_network_cell_count(net);
    rest = c.total - c.split.assembly - c.split.analysis - c.split.factorize - c.split.solve -
           c.topology;
    fprintf(fig_tsv_file(t), "%.0f\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.3f\n",
            ncell, c.total, c.cpu, c.split.assembly, c.split.analysis, c.split.factorize, c.split.solve,
            c.topology, rest, (double)c.split.relaxations / sc->meas);
    printf("  %6.0f cells: %9.3f ms/step (cpu %9.3f; assembly %.2f, analysis %.2f, factorization %.2f, "
           "solve %.2f, topology %.2f, rest %.2f ms; %.2f relaxations)\n",
           ncell, 1e3 * c.total, 1e3 * c.cpu, 1e3 * c.split.assembly, 1e3 * c.split.analysis,
           1e3 * c.split.factorize, 1e3 * c.split.solve, 1e3 * c.topology, 1e3 * rest,
           (double)c.split.relaxations / sc->meas);
    fflush(stdout);
    lx[k] = log(ncell);
    ly[k] = log(c.total);
    lc[k] = log(c.cpu);
    vx_protocol_destroy(p);
    vx_network_destroy(net);
  }
  for (k = 0; k < sc->nsizes; k++) {
    sx += lx[k];
    sy += ly[k];
    sxx += lx[k] * lx[k];
    sxy += lx[k] * ly[k];
    sc_ += lc[k];
    sxc += lx[k] * lc[k];
  }
  if (sc->nsizes < 2) return fig_tsv_close(t); /* --in: one size, nothing to fit */
  *exponent = (sc->nsizes * sxy - sx * sy) / (sc->nsizes * sxx - sx * sx);
  expo_cpu = (sc->nsizes * sxc - sx * sc_) / (sc->nsizes * sxx - sx * sx);
  fig_tsv_param(t, "fit",
                "step cost ~ N^%.3f in wall time, N^%.3f in CPU time (least squares in log-log)",
                *exponent, expo_cpu);
  printf("  fitted: cost per step ~ N^%.2f (wall), N^%.2f (CPU)\n", *exponent, expo_cpu);
  return fig_tsv_close(t);
}

/* ------------------------------------------------------ 4. features --- */

static double gradient_time(vx_network *net, int reps)
{
  size_t n = 2 * vx_network_vertex_count(net);
  double *g = malloc(n * sizeof *g), t0;
  int i;
  if (!g) return NAN;
  t0 = fig_now();
  for (i = 0; i < reps; i++) vx_network_gradient(net, g);
  t0 = fig_now() - t0;
  free(g);
  return t0 / reps;
}

int speed_run_features(const fig_args *a, int n, int warm, int meas)
{
  fig_tsv *t = fig_tsv_open(a, "speed_features.tsv",
                            "cost of each optional feature, on and off, per quasistatic step");
  vx_protocol_options o;
  vx_protocol *p;
  vx_network *net;
  step_cost base, c;
  double g_off, g_on, step;
  FILE *f;
  if (!t) return -1;
  f = fig_tsv_file(t);
  fig_tsv_param(t, "network", "%dx%d, dt 0.01, DeltaLambda 0.06, T1s, Newton 1e-10", n, n);
  fig_tsv_columns(t, "feature[name]", "state[name]", "cost[s]", "fraction_of_step[1]", NULL);
  printf("\noptional features (%dx%d, per step):\n", n, n);
  /* baseline: noise on, topology on, no analyser, Sigma_a = 0 */
  vx_protocol_options_init(&o);
  o.seed = a->seed;
  if (!(p = speed_stationary(n, a->seed + 11u, &o, &net))) return -1;
  if (measure_steps(p, warm, meas, 0, &base) != 0) return -1;
  step = base.total;
  fprintf(f, "step\tbaseline\t%.6g\t1\n", step);
  printf("  baseline step %.3f ms\n", 1e3 * step);
  /* tension noise: the OU update, with and without draws */
  fprintf(f, "noise\ton\t%.6g\t%.4g\n", base.tensions, base.tensions / step);
  if (vx_protocol_set_delta_lambda(p, 0) != VX_OK) return speed_fail("set_delta_lambda");
  if (measure_steps(p, 0, meas, 0, &c) != 0) return -1;
  fprintf(f, "noise\toff\t%.6g\t%.4g\n", c.tensions, c.tensions / step);
  printf("  noise: on %.4f ms (%.2f%%), off %.4f ms (%.2f%%)\n", 1e3 * base.tensions,
         100 * base.tensions / step, 1e3 * c.tensions, 100 * c.tensions / step);
  vx_protocol_set_delta_lambda(p, VX_TABLE1_DELTA_LAMBDA);
  /* the topology rounds of a step with T1s (DeltaLambda 0.06) */
  fprintf(f, "topology(active)\ton\t%.6g\t%.4g\n", base.topology, base.topology / step);
  printf("  topology rounds with T1s: %.4f ms (%.2f%%)\n", 1e3 * base.topology,
         100 * base.topology / step);
  /* analyser: attached vs not (the observers' time and the step) */
  {
    vx_analyser *an;
    step_cost ca;
    if (vx_analyser_create(&an, VX_TRIANGULATION_DUAL, net) != VX_OK)
      return speed_fail("vx_analyser_create");
    if (vx_protocol_attach(p, an) != VX_OK) return speed_fail("vx_protocol_attach");
    if (measure_steps(p, 0, meas, 0, &ca) != 0) return -1;
    fprintf(f, "analyser\toff\t%.6g\t%.4g\n", base.observers, base.observers / step);
    fprintf(f, "analyser\ton\t%.6g\t%.4g\n", ca.observers, ca.observers / step);
    printf("  analyser: off %.4f ms (%.2f%%), on %.3f ms (%.1f%%)\n", 1e3 * base.observers,
           100 * base.observers / step, 1e3 * ca.observers, 100 * ca.observers / step);
    vx_protocol_destroy(p);
    vx_analyser_destroy(an);
    vx_network_destroy(net);
  }
  /* topology checks, on but idle and off: a network without T1s (regular
   * hexagons at DeltaLambda/Lambda0 = 0.05, where no bond approaches the
   * threshold; with T1s frozen at 0.5 a bond collapses within a few steps) */
  {
    step_cost con, coff;
    int pass;
    for (pass = 0; pass < 2; pass++) {
      vx_protocol_options ot = o;
      ot.delta_lambda = 0.006;
      ot.topology = pass == 0;
      if (vx_network_create_hexagonal(&net, n, n, NULL) != VX_OK) return speed_fail("create");
      if (vx_protocol_create(&p, net, &ot) != VX_OK) return speed_fail("vx_protocol_create");
      if (measure_steps(p, warm, meas, 0, pass == 0 ? &con : &coff) != 0) return -1;
      vx_protocol_destroy(p);
      vx_network_destroy(net);
    }
    fprintf(f, "topology(idle)\ton\t%.6g\t%.4g\n", con.topology, con.topology / con.total);
    fprintf(f, "topology(idle)\toff\t%.6g\t%.4g\n", coff.topology, coff.topology / coff.total);
    printf("  topology checks with nothing to do (low noise): on %.4f ms (%.2f%% of its %.3f ms "
           "step), off %.4f ms\n",
           1e3 * con.topology, 100 * con.topology / con.total, 1e3 * con.total,
           1e3 * coff.topology);
  }
  /* active stress: one gradient evaluation with Sigma_a = 0 and 0.04 */
  {
    vx_mechanics m;
    vx_network *a0, *a1;
    int reps = 200;
    vx_mechanics_init(&m);
    if (vx_network_create_hexagonal(&a0, n, n, &m) != VX_OK) return speed_fail("create");
    m.Sigma_a = 0.04;
    if (vx_network_create_hexagonal(&a1, n, n, &m) != VX_OK) return speed_fail("create active");
    g_off = gradient_time(a0, reps);
    g_on = gradient_time(a1, reps);
    g_off = fmin(g_off, gradient_time(a0, reps));
    g_on = fmin(g_on, gradient_time(a1, reps));
    fprintf(f, "active_stress(gradient)\toff\t%.6g\t%.4g\n", g_off, g_off / step);
    fprintf(f, "active_stress(gradient)\ton\t%.6g\t%.4g\n", g_on, g_on / step);
    printf("  one gradient: Sigma_a = 0 %.4f ms, Sigma_a = 0.04 %.4f ms (ratio %.3f)\n",
           1e3 * g_off, 1e3 * g_on, g_on / g_off);
    vx_network_destroy(a0);
    vx_network_destroy(a1);
  }
  return fig_tsv_close(t);
}
