/* speed: speed against accuracy (issue 8, docs/performance.md).
 *
 * One run, on the same networks, measures:
 *
 *  1. Force balance (speed_relax.tsv, speed_relax.png): wall time of
 *     Newton/CHOLMOD, FIRE, FIRE 2.0, GSL BFGS2 and GSL CG from the same
 *     start (an NxN hexagonal network with i.i.d. tensions N(0.12, 0.03^2),
 *     docs/solver.md) to max force < 1e-4 ... 1e-12 (the same max_m
 *     |dW/dR_m| for every method, computed by the library), and the error of
 *     the result against a Newton minimum at 1e-13: |W - W_ref| and the max
 *     vertex distance after removing the mean translation. Every run starts
 *     from a fresh solver (the symbolic analysis is included for Newton).
 *
 *  2. Whole protocol (speed_protocol.tsv, speed_accuracy.png): the fig3
 *     geometry (10x40, prepared in a fixed box at DeltaLambda/Lambda0 = 0.5
 *     by quasistatic Newton), then pure shear at V~xx = 0.2, run with
 *     quasistatic Newton at several tolerances and dt, and with overdamped
 *     dynamics (VX_DYNAMICS_OVERDAMPED) at several frictions xi and Euler
 *     steps h. x = wall time of the shear, y = relative error of Q_xx(t)
 *     (dual triangulation) and Sigma~_xx(t) against a reference run
 *     (Newton 1e-12, dt = 0.0025) from the same prepared state. The tension
 *     noise is off during the shear: the protocol draws one normal per bond
 *     per step, so runs with different dt would see different noise
 *     realizations and their difference would measure the noise, not the
 *     method; with DeltaLambda = 0 the OU update is exact and identical for
 *     every dt (docs/performance.md).
 *
 *  3. Scaling (speed_scaling.tsv, speed_scaling.png): cost per quasistatic
 *     step (dt = 0.01, DeltaLambda = 0.06, T1s) from 10^2 to 10^4 cells,
 *     split into assembly / analysis / factorization / solve / topology /
 *     rest, with the fitted exponent of the total.
 *
 *  4. Optional features when off (speed_features.tsv): per-step cost of
 *     active stress, tension noise, an attached triangulation analyser and
 *     the topology checks, on and off.
 *
 * Ratios are measured within this run (the machine may be shared; absolute
 * times vary with load, ratios much less). speed_summary.tsv has the
 * issue's targets against the measured ratios.
 *
 * Every time is measured twice: wall time, and the CPU time of the process
 * (all threads), which a loaded machine disturbs much less; the targets
 * are evaluated on both.
 *
 * Usage: speed [--scale smoke|quick|paper] [--out DIR] [--seed S] [--in NETWORK_FILE]
 *
 * --in FILE: parts 1 (force balance), 3 (scaling) and the protocol runs of
 * part 4 (features) start from the network in FILE (vx_network_read(); e.g. written by
 * examples/convert --network) instead of N x N hexagons, at one size
 * (so no scaling exponent is fitted); part 2 keeps the fig3 geometry. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "speed.h"

const vx_method speed_methods[NMETH] = {VX_METHOD_NEWTON, VX_METHOD_FIRE, VX_METHOD_FIRE2,
                                         VX_METHOD_BFGS, VX_METHOD_CG};
const double speed_tols[NTOL] = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12};

/* ------------------------------------------------------------ helpers --- */

/* --in FILE: the start network of parts 1, 3 and 4 (NULL: hexagons). */
const char *speed_in;

vx_status speed_start(vx_network **net, int nx, int ny)
{
  return bench_start(net, speed_in, nx, ny);
}

int speed_fail(const char *what)
{
  fprintf(stderr, "speed: error: %s: %s\n", what, vx_last_error());
  return -1;
}

/* NxM hexagons with i.i.d. tensions N(0.12, noise^2). */
vx_network *speed_noisy(int nx, int ny, double noise, unsigned long long seed)
{
  vx_network *net;
  bench_rng r;
  if (speed_start(&net, nx, ny) != VX_OK) {
    speed_fail(speed_in ? speed_in : "vx_network_create_hexagonal");
    return NULL;
  }
  r.s = seed;
  bench_noisy_tensions(net, noise, &r);
  return net;
}

/* Max vertex distance between two networks of the same topology after
 * removing the mean translation (minimum image of each difference). */
double speed_distance(const vx_network *a, const vx_network *b)
{
  size_t n = vx_network_vertex_count(a), v;
  double *xa, *xb, mx = 0, my = 0, d = 0, lx, ly, s;
  if (n != vx_network_vertex_count(b)) return NAN;
  xa = malloc(2 * n * sizeof *xa);
  xb = malloc(2 * n * sizeof *xb);
  if (!xa || !xb) {
    free(xa);
    free(xb);
    return NAN;
  }
  vx_network_box(a, &lx, &ly, &s);
  vx_network_get_positions(a, xa);
  vx_network_get_positions(b, xb);
  for (v = 0; v < n; v++) {
    double dx = xb[2 * v] - xa[2 * v], dy = xb[2 * v + 1] - xa[2 * v + 1];
    double ky = round(dy / ly);
    dx -= s * ky;
    dy -= ly * ky;
    dx -= lx * round(dx / lx);
    xa[2 * v] = dx;
    xa[2 * v + 1] = dy;
    mx += dx;
    my += dy;
  }
  mx /= (double)n;
  my /= (double)n;
  for (v = 0; v < n; v++) {
    double e = hypot(xa[2 * v] - mx, xa[2 * v + 1] - my);
    if (e > d) d = e;
  }
  free(xa);
  free(xb);
  return d;
}

/* A protocol on an NxN network in the stationary state of the tension
 * noise: the hexagonal start is first driven by a protocol with a short
 * correlation time (tau = 0.25, DeltaLambda 0.06, dt 0.025, T1s) for 2 of
 * its tau (20 steps; the tension variance reaches 1 - e^-4 = 98% of the
 * stationary one, each step changes a tension by ~0.026), which
 * decorrelates the tensions from the ordered start without a jump that
 * force balance could not follow; the returned protocol (options o,
 * tau = 1) continues from there. */
vx_protocol *speed_stationary(int n, unsigned long seed, const vx_protocol_options *o,
                              vx_network **net)
{
  vx_protocol *p;
  vx_protocol_options fast;
  if (speed_start(net, n, n) != VX_OK) return speed_fail("create"), NULL;
  vx_protocol_options_init(&fast);
  fast.tau = 0.25;
  fast.dt = 0.025;
  fast.seed = seed;
  /* its tension jumps (2.5x those of dt = 0.01 at tau = 1) collapse many
   * bonds at once on 10^4 cells: steps there took up to 18 topology rounds
   * (measured), the default allows 20 */
  fast.max_topology_rounds = 100;
  if (vx_protocol_create(&p, *net, &fast) != VX_OK) return speed_fail("vx_protocol_create"), NULL;
  if (vx_protocol_advance(p, 0.5) != VX_OK) return speed_fail("stationary preparation"), NULL;
  vx_protocol_destroy(p);
  if (vx_protocol_create(&p, *net, o) != VX_OK) return speed_fail("vx_protocol_create"), NULL;
  return p;
}

/* The sizes of every part and the protocol variants of part 2, by scale. */
static void speed_configure(const fig_args *a, relax_scale *rs, proto_scale *ps,
                            scaling_scale *sc, variant *vars, int *n_vars)
{
  int nv = 0;
  /* quasistatic variants: tolerances at dt = 0.01, then dt at 1e-10 */
  vars[nv++] = (variant){"newton tol 1e-4", VX_DYNAMICS_QUASISTATIC, 0.01, 1e-4, 0, 0};
  vars[nv++] = (variant){"newton tol 1e-6", VX_DYNAMICS_QUASISTATIC, 0.01, 1e-6, 0, 0};
  vars[nv++] = (variant){"newton tol 1e-8", VX_DYNAMICS_QUASISTATIC, 0.01, 1e-8, 0, 0};
  vars[nv++] = (variant){"newton tol 1e-10", VX_DYNAMICS_QUASISTATIC, 0.01, 1e-10, 0, 0};
  if (a->scale == FIG_SMOKE) {
    *rs = (relax_scale){{6, 10, 0}, 2, 0x1f, 0, 1, 0};
    *ps = (proto_scale){6, 12, 0.3, 0.2, 0.2, 0.1};
    *sc = (scaling_scale){{8, 10, 14}, 3, 2, 3};
    vars[nv++] = (variant){"overdamped xi 1e-2", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-2, 0.1};
    vars[nv++] = (variant){"overdamped xi 1e-3 h/xi 2", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-3,
                           2.0};
  } else {
    if (a->scale == FIG_QUICK) {
      *rs = (relax_scale){{10, 30, 100}, 3, (1u << 1) | (1u << 3), 500, 3, 30000};
      *ps = (proto_scale){10, 40, 5, 2, 0.2, 0.1};
      /* 10^4 cells (100x100) only at paper scale: its preparation alone
       * takes minutes (a T1 in nearly every relaxation, each a new analysis
       * and factorization of 40,000 dofs) */
      *sc = (scaling_scale){{10, 20, 32, 50, 70, 0}, 5, 2, 4};
    } else {
      *rs = (relax_scale){{10, 30, 100}, 3, 0x1f, 20000, 5, 300000};
      *ps = (proto_scale){10, 40, 50, 6, 0.2, 0.1};
      *sc = (scaling_scale){{10, 20, 32, 50, 70, 100}, 6, 20, 50};
    }
    vars[nv++] = (variant){"newton dt 0.1", VX_DYNAMICS_QUASISTATIC, 0.1, 1e-10, 0, 0};
    vars[nv++] = (variant){"newton dt 0.05", VX_DYNAMICS_QUASISTATIC, 0.05, 1e-10, 0, 0};
    vars[nv++] = (variant){"newton dt 0.02", VX_DYNAMICS_QUASISTATIC, 0.02, 1e-10, 0, 0};
    vars[nv++] = (variant){"newton dt 0.005", VX_DYNAMICS_QUASISTATIC, 0.005, 1e-10, 0, 0};
    vars[nv++] = (variant){"overdamped xi 1e-2", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-2, 0.1};
    vars[nv++] = (variant){"overdamped xi 3e-3", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 3e-3, 0.1};
    vars[nv++] = (variant){"overdamped xi 1e-3", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-3, 0.1};
    vars[nv++] = (variant){"overdamped xi 1e-3 h/xi 0.3", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-3,
                           0.3};
    vars[nv++] = (variant){"overdamped xi 1e-3 h/xi 1", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-3,
                           1.0};
    if (a->scale == FIG_PAPER) {
      vars[nv++] = (variant){"overdamped xi 3e-4", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 3e-4, 0.1};
      vars[nv++] = (variant){"overdamped xi 1e-4", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-4, 0.1};
    }
  }
  *n_vars = nv;
}

/* speed_summary.tsv: the targets against the ratios of this run. */
static int speed_summary(const fig_args *a, int pm, const relax_scale *rs,
                         relax_result rres[2][3], const proto_result *pr,
                         const scaling_scale *sc, double expo, double t_start)
{
  fig_tsv *t;
  int sk, k, m;
  /* --- the targets, as ratios measured in this run --- */
  t = fig_tsv_open(a, "speed_summary.tsv", "issue 8 targets against the ratios of this run");
  if (!t) return -1;
  fig_tsv_columns(t, "target[name]", "measured[1]", "goal[1]", "met[1]", NULL);
  printf("\ntargets (ratios in this run; wall time, and CPU time in brackets):\n");
  for (sk = START_HEXAGONS; sk <= START_DISORDERED; sk++)
    for (k = 1; k < rs->nsizes; k++) {
      /* Newton to 1e-10 against the best of the others that reached it;
       * when none did (capped FIRE), the fastest capped run bounds the
       * ratio from below */
      const relax_result *rr = &rres[sk][k];
      const char *sfx = sk == START_DISORDERED ? "_disordered" : "";
      double best = INFINITY, bestc = INFINITY, lb = INFINITY, lbc = INFINITY, ratio, ratioc;
      int n = rs->sizes[k], bound;
      double goal = n >= 100 ? 50 : 20;
      if (isnan(rr->time[0][3])) continue;
      for (m = 1; m < NMETH; m++) {
        if (isnan(rr->time[m][3])) continue;
        if (rr->ok[m][3]) {
          if (rr->time[m][3] < best) best = rr->time[m][3];
          if (rr->cpu[m][3] < bestc) bestc = rr->cpu[m][3];
        } else if (speed_methods[m] == VX_METHOD_FIRE || speed_methods[m] == VX_METHOD_FIRE2) {
          if (rr->time[m][3] < lb) lb = rr->time[m][3];
          if (rr->cpu[m][3] < lbc) lbc = rr->cpu[m][3];
        }
      }
      bound = !isfinite(best) && isfinite(lb);
      ratio = (bound ? lb : best) / rr->time[0][3];
      ratioc = (bound ? lbc : bestc) / rr->cpu[0][3];
      fprintf(fig_tsv_file(t), "newton_vs_best_other_1e-10_%dx%d%s%s_wall\t%.4g\t%g\t%d\n", n,
              n, sfx, bound ? "_lower_bound" : "", ratio, goal, ratio >= goal);
      fprintf(fig_tsv_file(t), "newton_vs_best_other_1e-10_%dx%d%s%s_cpu\t%.4g\t%g\t%d\n", n, n,
              sfx, bound ? "_lower_bound" : "", ratioc, goal, ratioc >= goal);
      printf("  %s start, %dx%d: Newton to 1e-10 is %s%.1fx (%s%.1fx) faster than the best of "
             "FIRE/FIRE2/BFGS/CG %s (goal %gx)\n",
             sk == START_DISORDERED ? "disordered" : "hexagonal", n, n, bound ? ">= " : "", ratio,
             bound ? ">= " : "", ratioc,
             bound ? "(none reached it within its cap: a lower bound)" : "that reached it", goal);
    }
  if (pm & 2) {
    int have = isfinite(pr->best_od) && isfinite(pr->best_newton);
    double ratio = have ? pr->best_od / pr->best_newton : pr->od_best_err_time / pr->best_newton;
    double ratioc =
        have ? pr->best_od_cpu / pr->best_newton_cpu : pr->od_best_err_cpu / pr->best_newton_cpu;
    fprintf(fig_tsv_file(t), "protocol_overdamped_vs_newton_at_errQ_1e-3_wall\t%.4g\t10\t%d\n",
            ratio, have && ratio >= 10);
    fprintf(fig_tsv_file(t), "protocol_overdamped_vs_newton_at_errQ_1e-3_cpu\t%.4g\t10\t%d\n",
            ratioc, have && ratioc >= 10);
    if (have)
      printf("  protocol at Q_xx error <= 1e-3: quasistatic Newton %.3f s (%.3f), overdamped "
             "%.3f s (%.3f): %.1fx (%.1fx) (goal 10x)\n",
             pr->best_newton, pr->best_newton_cpu, pr->best_od, pr->best_od_cpu, ratio, ratioc);
    else
      printf("  protocol at Q_xx error <= 1e-3: quasistatic Newton %.3f s (%.3f); no overdamped "
             "run reached it (most accurate: error %.2e in %.3f s): ratio >= %.1fx (%.1fx) "
             "(goal 10x)\n",
             pr->best_newton, pr->best_newton_cpu, pr->od_best_err, pr->od_best_err_time, ratio,
             ratioc);
    if (isfinite(pr->el_newton_cpu) && isfinite(pr->el_od_cpu)) {
      double r = pr->el_od_cpu / pr->el_newton_cpu;
      fprintf(fig_tsv_file(t),
              "protocol_overdamped_vs_newton_at_errQ_elastic_1e-3_cpu\t%.4g\t10\t%d\n", r,
              r >= 10);
      printf("  elastic part (before the first topology change) at Q_xx error <= 1e-3: CPU "
             "%.3f s quasistatic, %.3f s overdamped: %.1fx (goal 10x)\n",
             pr->el_newton_cpu, pr->el_od_cpu, r);
    }
  }
  if ((pm & 4) && sc->nsizes < 2) {
    printf("  cost per step: one size only (--in), no exponent\n");
  } else if (pm & 4) {
    fprintf(fig_tsv_file(t), "scaling_exponent\t%.4g\t1.3\t%d\n", expo, expo <= 1.3);
    printf("  cost per step ~ N^%.2f (goal <= N^1.3)\n", expo);
  }
  fig_tsv_param(t, "wall", "%.1f s for the whole run", fig_now() - t_start);
  return fig_tsv_close(t);
}

/* --------------------------------------------------------------- main --- */

int main(int argc, char **argv)
{
  fig_args a;
  const int nreal[3] = {1, 1, 1};
  relax_scale rs;
  proto_scale ps;
  scaling_scale sc;
  relax_result rres[2][3];
  proto_result pr = {INFINITY, INFINITY, INFINITY, NAN, INFINITY, INFINITY, NAN, INFINITY,
                     INFINITY};
  variant vars[24];
  /* at most 4 + 12 variants below */
  int nv = 0, rc, k, m, nv_dummy;
  double expo = NAN, t_start, parts = 15;
  fig_option opts[] = {{"parts", "bit mask of the parts to run: 1 force balance, 2 protocol, 4 "
                                 "scaling, 8 features (default 15: all)",
                        &parts}};
  int pm, ac = 0;
  char **av = malloc(((size_t)argc + 1) * sizeof *av);

  /* --in FILE is taken out before the common parser (numeric options only) */
  if (!av) return 1;
  for (k = 0; k < argc; k++) {
    if (k > 0 && !strcmp(argv[k], "--in") && k + 1 < argc) speed_in = argv[++k];
    else av[ac++] = argv[k];
  }
  av[ac] = NULL;
  rc = fig_parse(&a, ac, av, "speed",
                 "speed against accuracy: force-balance methods, whole protocol (quasistatic "
                 "Newton vs overdamped dynamics), scaling, optional features; --in NETWORK_FILE "
                 "starts parts 1, 3 and 4 from a network file",
                 nreal, opts, 1);
  free(av);
  if (rc != 0) return fig_finish(&a, rc > 0 ? 0 : 1);
  if (!fig_is_root(&a)) return fig_finish(&a, 0);
  t_start = fig_now();
  memset(rres, 0, sizeof rres);
  memset(&sc, 0, sizeof sc);
  speed_configure(&a, &rs, &ps, &sc, vars, &nv);
  if (speed_in) { /* one network, the file's */
    rs.nsizes = 1;
    sc.nsizes = 1;
  }
  printf("# libvertex %s speed, scale %s, seed %lu%s%s\n", vx_version(), fig_scale_name(a.scale),
         a.seed, speed_in ? ", network from " : "", speed_in ? speed_in : "");
  pm = (int)parts;
  if (!(parts >= 1 && parts <= 15 && parts == pm)) {
    fprintf(stderr, "speed: error: --parts must be an integer in 1..15\n");
    return fig_finish(&a, 1);
  }
  for (k = 0; k < 3; k++)
    for (m = 0; m < NMETH; m++)
      for (nv_dummy = 0; nv_dummy < NTOL; nv_dummy++)
        rres[0][k].time[m][nv_dummy] = rres[1][k].time[m][nv_dummy] = NAN;
  if ((pm & 1) && (speed_run_relax(&a, &rs, rres[0], START_HEXAGONS) != 0 ||
                   speed_run_relax(&a, &rs, rres[1], START_DISORDERED) != 0))
    return fig_finish(&a, 1);
  if ((pm & 2) && speed_run_protocol(&a, &ps, vars, nv, &pr) != 0) return fig_finish(&a, 1);
  if ((pm & 4) && speed_run_scaling(&a, &sc, &expo) != 0) return fig_finish(&a, 1);
  if ((pm & 8) && speed_run_features(&a, a.scale == FIG_SMOKE ? 8 : 30,
                                     a.scale == FIG_SMOKE ? 2 : 5,
                                     a.scale == FIG_SMOKE ? 3 : 20) != 0)
    return fig_finish(&a, 1);

  if (speed_summary(&a, pm, &rs, rres, &pr, &sc, expo, t_start) != 0) return fig_finish(&a, 1);
  printf("total wall time %.1f s\n", fig_now() - t_start);
  if (pm == 15 && fig_plot(&a, "speed") != 0) return fig_finish(&a, 1);
  return fig_finish(&a, 0);
}
