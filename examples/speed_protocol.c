/* speed_protocol.c: part 2 of speed, the whole protocol (speed_protocol.tsv). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "speed.h"

/* ------------------------------------------------ 2. whole protocol --- */



/* Run one variant from the prepared checkpoint; fill Q_xx (dual
 * triangulation) and Sigma~_xx at the samples (ns = shear/sample + 1,
 * including t = 0) and the wall and CPU time of the shear. The protocol is
 * advanced sample interval by sample interval without an observer, and
 * the samples are taken between the timed intervals, so that nothing but
 * the protocol is timed. */
static int run_variant(const char *ckpt, const proto_scale *ps, const variant *v, double *q,
                       double *s, double *ev, double *wall, double *cpu, long *steps_out)
{
  vx_protocol *p, *pre;
  vx_network *net;
  vx_protocol_options o;
  vx_solver_options so;
  vx_analyser *an;
  vx_nematic qn;
  vx_observables ob = {.struct_size = sizeof(vx_observables)};
  vx_event_counts ec;
  int ns = (int)lround(ps->shear / ps->sample) + 1, k;
  long every = lround(ps->sample / v->dt);
  *wall = *cpu = 0;
  /* the prepared state, then a fresh protocol on it with this variant */
  if (vx_protocol_load(&pre, &net, ckpt) != VX_OK) return speed_fail("vx_protocol_load");
  vx_protocol_destroy(pre);
  vx_protocol_options_init(&o);
  vx_solver_options_init(&so);
  o.solver = &so;
  o.dt = v->dt;
  o.delta_lambda = 0;
  o.seed = 1;
  o.dynamics = v->dyn;
  if (v->tol > 0) so.force_tolerance = v->tol;
  if (v->dyn == VX_DYNAMICS_OVERDAMPED) {
    o.friction = v->friction;
    o.integrator_dt = v->h_over_xi * v->friction;
  }
  if (vx_protocol_create(&p, net, &o) != VX_OK) return speed_fail("vx_protocol_create (variant)");
  if (vx_analyser_create(&an, VX_TRIANGULATION_DUAL, net) != VX_OK)
    return speed_fail("vx_analyser_create");
  vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, ps->rate);
  for (k = 0; k < ns; k++) {
    if (k > 0) {
      double t0 = fig_now(), c0 = bench_cpu();
      vx_status st = vx_protocol_advance(p, (double)every * v->dt);
      *wall += fig_now() - t0;
      *cpu += bench_cpu() - c0;
      if (st != VX_OK) {
        fprintf(stderr, "speed: variant %s: %s\n", v->label, vx_last_error());
        vx_analyser_destroy(an);
        vx_protocol_destroy(p);
        vx_network_destroy(net);
        return -2;
      }
    }
    if (vx_analyser_mean_elongation(an, net, &qn) != VX_OK ||
        vx_protocol_observables(p, &ob) != VX_OK)
      return speed_fail("sampling");
    q[k] = qn.xx;
    s[k] = ob.shear_stress.xx;
    vx_protocol_counts(p, &ec);
    ev[k] = (double)(ec.merges + ec.extrusions);
  }
  *steps_out = (ns - 1) * every;
  vx_analyser_destroy(an);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  return 0;
}

/* max_k |x_k - r_k| / max_k |r_k - r_0| over the first n samples */
static double rel_error(const double *x, const double *r, int n)
{
  double e = 0, d = 0;
  int k;
  for (k = 0; k < n; k++) {
    if (fabs(x[k] - r[k]) > e) e = fabs(x[k] - r[k]);
    if (fabs(r[k] - r[0]) > d) d = fabs(r[k] - r[0]);
  }
  return d > 0 ? e / d : NAN;
}



int speed_run_protocol(const fig_args *a, const proto_scale *ps, const variant *vars, int nv,
                       proto_result *pr)
{
  char ckpt[1100];
  vx_network *net;
  vx_protocol *p;
  vx_protocol_options o;
  int ns = (int)lround(ps->shear / ps->sample) + 1, i, k, rc;
  double *qr = calloc((size_t)ns, sizeof *qr), *sr = calloc((size_t)ns, sizeof *sr);
  double *q = calloc((size_t)ns, sizeof *q), *s = calloc((size_t)ns, sizeof *s);
  double *evr = calloc((size_t)ns, sizeof *evr), *ev = calloc((size_t)ns, sizeof *ev);
  int n_el; /* samples before the reference's first topology change (elastic part) */
  double wall_ref, cpu_ref, t0;
  long steps;
  fig_tsv *t, *ts;
  const variant ref = {"reference", VX_DYNAMICS_QUASISTATIC, 0.0025, 1e-12, 0, 0};
  if (!qr || !sr || !q || !s || !evr || !ev) return fprintf(stderr, "speed: out of memory\n"), -1;
  /* the outputs first: fig_tsv_open creates the output directory, where
   * the prepared state is saved */
  ts = fig_tsv_open(a, "speed_protocol_series.tsv",
                    "Q_xx(t) and Sigma~_xx(t) of every variant of the whole-protocol chart");
  t = fig_tsv_open(a, "speed_protocol.tsv",
                   "whole protocol: wall time of the pure shear against the relative error of "
                   "Q_xx(t) and Sigma~_xx(t) versus the reference run");
  if (!t || !ts) return -1;
  snprintf(ckpt, sizeof ckpt, "%s/speed_prepared.ckpt", a->out);
  /* the prepared state: fig3's preparation (fixed box, DeltaLambda 0.06) */
  if (vx_network_create_hexagonal(&net, ps->nx, ps->ny, NULL) != VX_OK) return speed_fail("create");
  vx_protocol_options_init(&o);
  o.seed = a->seed;
  if (vx_protocol_create(&p, net, &o) != VX_OK) return speed_fail("vx_protocol_create");
  t0 = fig_now();
  if (vx_protocol_advance(p, ps->prepare) != VX_OK) return speed_fail("preparation");
  printf("\nprotocol %dx%d: prepared for %g tau in %.1f s\n", ps->nx, ps->ny, ps->prepare,
         fig_now() - t0);
  if (vx_protocol_save(p, ckpt) != VX_OK) return speed_fail("vx_protocol_save");
  vx_protocol_destroy(p);
  vx_network_destroy(net);

  if (run_variant(ckpt, ps, &ref, qr, sr, evr, &wall_ref, &cpu_ref, &steps) != 0) return -1;
  for (n_el = 1; n_el < ns && evr[n_el] == evr[0]; n_el++) continue;
  printf("  reference (Newton 1e-12, dt 0.0025): %.2f s, Q_xx %.4f -> %.4f, Sigma~_xx %.4f -> "
         "%.4f, %.0f topology events, the first after t = %g\n",
         wall_ref, qr[0], qr[ns - 1], sr[0], sr[ns - 1], evr[ns - 1] - evr[0],
         (n_el - 1) * ps->sample);
  fig_tsv_param(t, "protocol",
                "%dx%d hexagons, prepared %g tau at DeltaLambda 0.06 (fixed box, Newton), then "
                "pure shear V~xx = %g for %g tau with the noise off; samples every %g tau",
                ps->nx, ps->ny, ps->prepare, ps->rate, ps->shear, ps->sample);
  fig_tsv_param(t, "reference", "quasistatic Newton, tol 1e-12, dt 0.0025: %.4g s", wall_ref);
  fig_tsv_param(t, "error", "max_t |X(t) - X_ref(t)| / max_t |X_ref(t) - X_ref(0)|");
  fig_tsv_param(t, "err_Q_elastic",
                "the same for Q_xx over the samples before the reference's first topology "
                "change (t < %g): the part without plastic events",
                n_el * ps->sample);
  fig_tsv_columns(t, "label[name]", "dynamics[name]", "dt[tau]", "tol[K A0^1.5]",
                  "friction[K A0 tau]", "h[tau]", "seconds[s]", "cpu_seconds[s]", "steps[1]",
                  "err_Q[1]",
                  "err_S[1]", "err_Q_elastic[1]", "events[1]", NULL);
  fig_tsv_columns(ts, "label[name]", "t[tau]", "Q_xx[1]", "Sigma_xx[K A0]", NULL);
  for (k = 0; k < ns; k++)
    fprintf(fig_tsv_file(ts), "reference\t%.4f\t%.10g\t%.10g\n", k * ps->sample, qr[k], sr[k]);
  pr->best_newton = pr->best_od = pr->best_newton_cpu = pr->best_od_cpu = INFINITY;
  pr->el_newton_cpu = pr->el_od_cpu = INFINITY;
  pr->od_best_err = INFINITY;
  pr->od_best_err_time = NAN;
  for (i = 0; i < nv; i++) {
    const variant *v = &vars[i];
    double wall, cpu, eq, es, eqe;
    rc = run_variant(ckpt, ps, v, q, s, ev, &wall, &cpu, &steps);
    if (rc == -2) {
      /* a variant whose step fails (an overdamped Euler step above the
       * stability limit) is a result too: recorded in the header */
      fig_tsv_param(t, "failed", "%s: %s", v->label, vx_last_error());
      continue;
    }
    if (rc != 0) return -1;
    eq = rel_error(q, qr, ns);
    es = rel_error(s, sr, ns);
    eqe = n_el > 1 ? rel_error(q, qr, n_el) : NAN;
    fprintf(fig_tsv_file(t), "%s\t%s\t%g\t%.0e\t%g\t%g\t%.6g\t%.6g\t%ld\t%.4e\t%.4e\t%.4e\t%.0f\n",
            v->label, v->dyn == VX_DYNAMICS_OVERDAMPED ? "overdamped" : "quasistatic", v->dt,
            v->tol, v->friction, v->h_over_xi * v->friction, wall, cpu, steps, eq, es,
            n_el > 1 ? eqe : 0.0, ev[ns - 1] - ev[0]);
    for (k = 0; k < ns; k++)
      fprintf(fig_tsv_file(ts), "%s\t%.4f\t%.10g\t%.10g\n", v->label, k * ps->sample, q[k], s[k]);
    printf("  %-28s %8.3f s (cpu %8.3f s)  err Q_xx %.2e  err Sigma~_xx %.2e  elastic part %.2e  "
           "(%.0f events)\n",
           v->label, wall, cpu, eq, es, eqe, ev[ns - 1] - ev[0]);
    fflush(stdout);
    if (n_el > 1 && eqe <= 1e-3) {
      double *b = v->dyn == VX_DYNAMICS_QUASISTATIC ? &pr->el_newton_cpu : &pr->el_od_cpu;
      if (cpu < *b) *b = cpu;
    }
    if (v->dyn == VX_DYNAMICS_QUASISTATIC && eq <= 1e-3) {
      if (wall < pr->best_newton) pr->best_newton = wall;
      if (cpu < pr->best_newton_cpu) pr->best_newton_cpu = cpu;
    }
    if (v->dyn == VX_DYNAMICS_OVERDAMPED) {
      if (eq <= 1e-3 && wall < pr->best_od) pr->best_od = wall;
      if (eq <= 1e-3 && cpu < pr->best_od_cpu) pr->best_od_cpu = cpu;
      if (eq < pr->od_best_err) {
        pr->od_best_err = eq;
        pr->od_best_err_time = wall;
        pr->od_best_err_cpu = cpu;
      }
    }
  }
  remove(ckpt);
  free(qr);
  free(sr);
  free(q);
  free(s);
  free(evr);
  free(ev);
  if (fig_tsv_close(ts) != 0) return -1;
  return fig_tsv_close(t);
}
