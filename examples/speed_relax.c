/* speed_relax.c: part 1 of speed, force balance (speed_relax.tsv). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "speed.h"

/* ------------------------------------------------- 1. force balance --- */



/* The disordered start: NxN hexagons brought to the stationary state of
 * the paper's noise (DeltaLambda = 0.06, T1s; speed_stationary), force
 * balanced, then every vertex displaced by N(0, sigma^2) per coordinate
 * with sigma = min(0.01, 0.1 x its shortest bond) [sqrt(A0)], so that no
 * bond can flip; the displacement excites every mode, the soft ones of the
 * disordered network included. Near a T1 threshold the basin of the
 * balanced state can be smaller than that (speed_run_relax then draws another
 * displacement). (One OU
 * update of the tensions, the perturbation of a protocol step, is not
 * used: at fixed topology it often has no minimum, a bond near the T1
 * threshold collapses; examples/bench_relax --perturb ou shows it.) */
static vx_network *stationary_network(int n, unsigned long long seed)
{
  vx_protocol_options o;
  vx_protocol *p;
  vx_network *net = NULL;
  vx_protocol_options_init(&o);
  if (!(p = speed_stationary(n, (unsigned long)seed, &o, &net))) return NULL;
  vx_protocol_destroy(p);
  return net;
}

static vx_network *displaced(const vx_network *balanced, unsigned long long seed)
{
  bench_rng r;
  vx_network *net;
  r.s = seed;
  if (!(net = bench_displaced(balanced, &r))) speed_fail("displacement");
  return net;
}

/* Relax a clone of `start`; returns the wall time, fills stats and the
 * result (caller destroys). */
static double relax_once(const vx_network *start, vx_method m, double tol, int maxit,
                         vx_network **out, vx_relax_stats *st, vx_status *status, double *cpu)
{
  vx_solver_options o;
  vx_solver *s;
  double t0, c0;
  *out = NULL;
  vx_solver_options_init(&o);
  o.method = m;
  o.force_tolerance = tol;
  o.max_iterations = maxit;
  if (vx_network_clone(out, start) != VX_OK) return speed_fail("clone"), NAN;
  t0 = fig_now();
  c0 = bench_cpu();
  if (vx_solver_create(&s, &o) != VX_OK) return speed_fail("vx_solver_create"), NAN;
  *status = vx_solver_relax(s, *out, st);
  vx_solver_destroy(s);
  *cpu = bench_cpu() - c0;
  return fig_now() - t0;
}



int speed_run_relax(const fig_args *a, const relax_scale *rs, relax_result *res,
                    start_kind kind)
{
  fig_tsv *t = fig_tsv_open(a, kind == START_HEXAGONS ? "speed_relax.tsv"
                                                      : "speed_relax_disordered.tsv",
                            "force balance: wall time to max force < tol per method, and the "
                            "error of the result against a Newton minimum at 1e-13");
  int k, m, j;
  if (!t) return -1;
  if (kind == START_HEXAGONS) {
    /* the sizes, for examples/plots/speed.gp */
    char path[1100];
    FILE *f;
    snprintf(path, sizeof path, "%s/speed_sizes.gp", a->out);
    if (!(f = fopen(path, "w"))) return fprintf(stderr, "speed: cannot write %s\n", path), -1;
    fprintf(f, "sizes = \"");
    for (k = 0; k < rs->nsizes; k++) fprintf(f, "%s%d", k ? " " : "", rs->sizes[k]);
    fprintf(f, "\"\n");
    if (fclose(f) != 0) return fprintf(stderr, "speed: cannot write %s\n", path), -1;
  }
  if (kind == START_HEXAGONS)
    fig_tsv_param(t, "start", "NxN regular hexagons, i.i.d. tensions N(0.12, 0.03^2), seed %lu",
                  a->seed);
  else
    fig_tsv_param(t, "start",
                  "NxN hexagons brought to the stationary state of DeltaLambda 0.06 with T1s "
                  "(20 steps of 0.025 at tau 0.25), force balanced, then random vertex "
                  "displacements N(0, min(0.01, 0.1 l_min)^2); seed %lu; FIRE/FIRE2 capped at "
                  "%d steps on the largest size",
                  a->seed, rs->fire_cap_disordered);
  fig_tsv_param(t, "timing",
                "fresh solver per run (creation and Newton's analysis included); sizes <= 30: "
                "the minimum of %d runs",
                rs->repeat);
  fig_tsv_columns(t, "n[1]", "cells[1]", "method[name]", "tol[K A0^1.5]", "seconds[s]",
                  "cpu_seconds[s]", "converged[1]", "iterations[1]", "factorizations[1]", "f_max[K A0^1.5]",
                  "dW[K A0^2]", "dR[sqrt(A0)]", NULL);
  for (k = 0; k < rs->nsizes; k++) {
    int n = rs->sizes[k], large = k == rs->nsizes - 1 && rs->nsizes > 1;
    unsigned long long sd = a->seed + 1000u * (unsigned)n;
    vx_network *start = NULL, *ref = NULL, *bal = NULL;
    vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
    vx_status status = VX_ERR_NOT_CONVERGED;
    double W_ref, cpu;
    /* reference minimum: 1e-13, at the round-off floor of W ~ 4e3 on 10^4
     * disordered cells 3e-13. From a displaced disordered start the
     * reference relaxation can end at a collapsing bond (a bond near the T1
     * threshold: the start lies outside the basin of a minimum with that
     * bond, or Newton's path left it); such a start is not used and the
     * next displacement is drawn (at most 5, each reported) */
    double reftol = kind == START_DISORDERED && n >= 100 ? 3e-13 : 1e-13;
    int attempt;
    if (kind == START_HEXAGONS) {
      if (!(start = speed_noisy(n, n, 0.03, sd))) return -1;
      relax_once(start, VX_METHOD_NEWTON, reftol, 0, &ref, &st, &status, &cpu);
    } else {
      if (!(bal = stationary_network(n, sd))) return -1;
      for (attempt = 0; attempt < 5; attempt++) {
        vx_network_destroy(start);
        vx_network_destroy(ref);
        ref = NULL;
        if (!(start = displaced(bal, sd + 7919u * (unsigned)attempt))) return -1;
        relax_once(start, VX_METHOD_NEWTON, reftol, 0, &ref, &st, &status, &cpu);
        if (status == VX_OK) break;
        printf("force balance, disordered start, %dx%d: from displacement %d the reference "
               "relaxation does not converge at fixed topology (%s); start not used, next one\n",
               n, n, attempt, vx_last_error());
      }
      vx_network_destroy(bal);
    }
    if (!ref || status != VX_OK) return speed_fail("reference minimum");
    W_ref = st.energy;
    printf("force balance, %s start, %dx%d (%zu cells, start f_max %.2e): reference W = %.15g "
           "(f_max %.1e)\n",
           kind == START_HEXAGONS ? "hexagonal" : "disordered", n, n,
           vx_network_cell_count(start), vx_network_max_force(start), W_ref, st.max_force);
    for (j = 0; j < NTOL; j++) {
      if (large && !(rs->tol_mask_large & (1u << j))) {
        for (m = 0; m < NMETH; m++) res[k].time[m][j] = NAN;
        continue;
      }
      for (m = 0; m < NMETH; m++) {
        vx_network *out;
        int cap = (speed_methods[m] == VX_METHOD_BFGS || speed_methods[m] == VX_METHOD_CG) && large
                      ? rs->gsl_cap_large
                      : 0;
        if (kind == START_DISORDERED && large &&
            (speed_methods[m] == VX_METHOD_FIRE || speed_methods[m] == VX_METHOD_FIRE2))
          cap = rs->fire_cap_disordered;
        double sec = relax_once(start, speed_methods[m], speed_tols[j], cap, &out, &st, &status, &cpu);
        double dW, dR;
        int rep;
        if (!out) return -1;
        /* the best of rs->repeat runs on small networks: on a shared
         * machine the minimum is the least disturbed measurement */
        for (rep = 1; rep < rs->repeat && n <= 30; rep++) {
          vx_network *again;
          vx_relax_stats st2 = {.struct_size = sizeof(vx_relax_stats)};
          vx_status status2;
          double c2;
          double s2 = relax_once(start, speed_methods[m], speed_tols[j], cap, &again, &st2, &status2, &c2);
          if (!again) return -1;
          vx_network_destroy(again);
          if (s2 < sec) sec = s2;
          if (c2 < cpu) cpu = c2;
        }
        if (status != VX_OK && status != VX_ERR_NOT_CONVERGED) {
          vx_network_destroy(out);
          return speed_fail(vx_method_name(speed_methods[m]));
        }
        dW = fabs(st.energy - W_ref);
        dR = speed_distance(ref, out);
        res[k].time[m][j] = sec;
        res[k].cpu[m][j] = cpu;
        res[k].ok[m][j] = status == VX_OK;
        fprintf(fig_tsv_file(t), "%d\t%zu\t%s\t%.0e\t%.6g\t%.6g\t%d\t%d\t%d\t%.3e\t%.3e\t%.3e\n",
                n, vx_network_cell_count(start), vx_method_name(speed_methods[m]), speed_tols[j], sec, cpu,
                status == VX_OK, st.iterations, st.factorizations, st.max_force, dW, dR);
        printf("  %-6s tol %.0e: %8.4f s (cpu %8.4f s) %s (%d it, f_max %.1e, dW %.1e, dR %.1e)\n",
               vx_method_name(speed_methods[m]), speed_tols[j], sec, cpu, status == VX_OK ? "  " : "NC",
               st.iterations, st.max_force, dW, dR);
        fflush(stdout);
        vx_network_destroy(out);
      }
    }
    vx_network_destroy(ref);
    vx_network_destroy(start);
  }
  return fig_tsv_close(t);
}
