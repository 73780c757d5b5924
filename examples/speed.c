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

#include <time.h>

#include "figcommon.h"

#define NMETH 5
static const vx_method methods[NMETH] = {VX_METHOD_NEWTON, VX_METHOD_FIRE, VX_METHOD_FIRE2,
                                         VX_METHOD_BFGS, VX_METHOD_CG};
#define NTOL 5
static const double tols[NTOL] = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12};

/* ------------------------------------------------------------ helpers --- */

/* CPU time of the process, all threads [s]. */
static double cpu_now(void)
{
  struct timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return NAN;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* --in FILE: the start network of parts 1, 3 and 4 (NULL: hexagons). */
static const char *speed_in;

static vx_status start_network(vx_network **net, int nx, int ny)
{
  return speed_in ? vx_network_read(net, speed_in) : vx_network_create_hexagonal(net, nx, ny, NULL);
}

static int fail(const char *what)
{
  fprintf(stderr, "speed: error: %s: %s\n", what, vx_last_error());
  return -1;
}

/* splitmix64 + Box-Muller: the start networks do not depend on the
 * library's generator */
typedef struct {
  unsigned long long s;
} rng_t;
static double uniform01(rng_t *r)
{
  unsigned long long z = (r->s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}
static double normal01(rng_t *r)
{
  double u = uniform01(r), v = uniform01(r);
  return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* NxM hexagons with i.i.d. tensions N(0.12, noise^2). */
static vx_network *noisy(int nx, int ny, double noise, unsigned long long seed)
{
  vx_network *net;
  rng_t r = {seed};
  size_t b;
  if (start_network(&net, nx, ny) != VX_OK) {
    fail(speed_in ? speed_in : "vx_network_create_hexagonal");
    return NULL;
  }
  for (b = 0; b < vx_network_bond_count(net); b++)
    vx_network_set_tension(net, b, VX_TABLE1_LAMBDA0 + noise * normal01(&r));
  return net;
}

/* Max vertex distance between two networks of the same topology after
 * removing the mean translation (minimum image of each difference). */
static double distance(const vx_network *a, const vx_network *b)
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
static vx_protocol *stationary_protocol(int n, unsigned long seed, const vx_protocol_options *o,
                                        vx_network **net)
{
  vx_protocol *p;
  vx_protocol_options fast;
  if (start_network(net, n, n) != VX_OK) return fail("create"), NULL;
  vx_protocol_options_init(&fast);
  fast.tau = 0.25;
  fast.dt = 0.025;
  fast.seed = seed;
  /* its tension jumps (2.5x those of dt = 0.01 at tau = 1) collapse many
   * bonds at once on 10^4 cells: steps there took up to 18 topology rounds
   * (measured), the default allows 20 */
  fast.max_topology_rounds = 100;
  if (vx_protocol_create(&p, *net, &fast) != VX_OK) return fail("vx_protocol_create"), NULL;
  if (vx_protocol_advance(p, 0.5) != VX_OK) return fail("stationary preparation"), NULL;
  vx_protocol_destroy(p);
  if (vx_protocol_create(&p, *net, o) != VX_OK) return fail("vx_protocol_create"), NULL;
  return p;
}

/* ------------------------------------------------- 1. force balance --- */

typedef struct {
  int sizes[3], nsizes;
  unsigned tol_mask_large; /* tolerances run at the largest size (bit k: tols[k]) */
  int gsl_cap_large;       /* iteration cap of BFGS/CG at the largest size (0: none) */
  int repeat;              /* runs per measurement on sizes <= 30 (the minimum is kept) */
  int fire_cap_disordered; /* iteration cap of FIRE/FIRE2 on the disordered start at the
                              largest size (0: none); a capped run gives a lower bound */
} relax_scale;

/* The two starts of part 1. */
typedef enum { START_HEXAGONS = 0, START_DISORDERED = 1 } start_kind;

/* The disordered start: NxN hexagons brought to the stationary state of
 * the paper's noise (DeltaLambda = 0.06, T1s; stationary_protocol), force
 * balanced, then every vertex displaced by N(0, sigma^2) per coordinate
 * with sigma = min(0.01, 0.1 x its shortest bond) [sqrt(A0)], so that no
 * bond can flip; the displacement excites every mode, the soft ones of the
 * disordered network included. Near a T1 threshold the basin of the
 * balanced state can be smaller than that (run_relax then draws another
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
  if (!(p = stationary_protocol(n, (unsigned long)seed, &o, &net))) return NULL;
  vx_protocol_destroy(p);
  return net;
}

static vx_network *displaced(const vx_network *balanced, unsigned long long seed)
{
  vx_network *net = NULL;
  rng_t r = {seed};
  size_t nv, b, v, m, k;
  double *xy, *lmin;
  if (vx_network_clone(&net, balanced) != VX_OK) return fail("clone"), NULL;
  nv = vx_network_vertex_count(net);
  xy = malloc(2 * nv * sizeof *xy);
  lmin = malloc(nv * sizeof *lmin);
  if (!xy || !lmin) return free(xy), free(lmin), fail("out of memory"), NULL;
  for (v = 0; v < nv; v++) lmin[v] = 0.1;
  for (b = 0; b < vx_network_bond_count(net); b++) {
    double l = 0.1 * vx_network_bond(net, b, &m, &k, NULL);
    if (l < lmin[m]) lmin[m] = l;
    if (l < lmin[k]) lmin[k] = l;
  }
  vx_network_get_positions(net, xy);
  for (v = 0; v < nv; v++) {
    xy[2 * v] += lmin[v] * normal01(&r);
    xy[2 * v + 1] += lmin[v] * normal01(&r);
  }
  if (vx_network_set_positions(net, xy) != VX_OK) {
    fail("displacement");
    vx_network_destroy(net);
    net = NULL;
  }
  free(xy);
  free(lmin);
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
  if (vx_network_clone(out, start) != VX_OK) return fail("clone"), NAN;
  t0 = fig_now();
  c0 = cpu_now();
  if (vx_solver_create(&s, &o) != VX_OK) return fail("vx_solver_create"), NAN;
  *status = vx_solver_relax(s, *out, st);
  vx_solver_destroy(s);
  *cpu = cpu_now() - c0;
  return fig_now() - t0;
}

/* Per size: time[method][tol] (NAN when not run), converged flag. */
typedef struct {
  double time[NMETH][NTOL], cpu[NMETH][NTOL];
  int ok[NMETH][NTOL];
} relax_result;

static int run_relax(const fig_args *a, const relax_scale *rs, relax_result *res,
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
    vx_relax_stats st;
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
      if (!(start = noisy(n, n, 0.03, sd))) return -1;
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
    if (!ref || status != VX_OK) return fail("reference minimum");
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
        int cap = (methods[m] == VX_METHOD_BFGS || methods[m] == VX_METHOD_CG) && large
                      ? rs->gsl_cap_large
                      : 0;
        if (kind == START_DISORDERED && large &&
            (methods[m] == VX_METHOD_FIRE || methods[m] == VX_METHOD_FIRE2))
          cap = rs->fire_cap_disordered;
        double sec = relax_once(start, methods[m], tols[j], cap, &out, &st, &status, &cpu);
        double dW, dR;
        int rep;
        if (!out) return -1;
        /* the best of rs->repeat runs on small networks: on a shared
         * machine the minimum is the least disturbed measurement */
        for (rep = 1; rep < rs->repeat && n <= 30; rep++) {
          vx_network *again;
          vx_relax_stats st2;
          vx_status status2;
          double c2;
          double s2 = relax_once(start, methods[m], tols[j], cap, &again, &st2, &status2, &c2);
          if (!again) return -1;
          vx_network_destroy(again);
          if (s2 < sec) sec = s2;
          if (c2 < cpu) cpu = c2;
        }
        if (status != VX_OK && status != VX_ERR_NOT_CONVERGED) {
          vx_network_destroy(out);
          return fail(vx_method_name(methods[m]));
        }
        dW = fabs(st.energy - W_ref);
        dR = distance(ref, out);
        res[k].time[m][j] = sec;
        res[k].cpu[m][j] = cpu;
        res[k].ok[m][j] = status == VX_OK;
        fprintf(fig_tsv_file(t), "%d\t%zu\t%s\t%.0e\t%.6g\t%.6g\t%d\t%d\t%d\t%.3e\t%.3e\t%.3e\n",
                n, vx_network_cell_count(start), vx_method_name(methods[m]), tols[j], sec, cpu,
                status == VX_OK, st.iterations, st.factorizations, st.max_force, dW, dR);
        printf("  %-6s tol %.0e: %8.4f s (cpu %8.4f s) %s (%d it, f_max %.1e, dW %.1e, dR %.1e)\n",
               vx_method_name(methods[m]), tols[j], sec, cpu, status == VX_OK ? "  " : "NC",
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

/* ------------------------------------------------ 2. whole protocol --- */

typedef struct {
  int nx, ny;
  double prepare, shear, rate, sample;
} proto_scale;

typedef struct {
  const char *label;
  vx_dynamics dyn;
  double dt, tol, friction, h_over_xi;
} variant;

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
  vx_analyser *an;
  vx_nematic qn;
  vx_observables ob;
  vx_event_counts ec;
  int ns = (int)lround(ps->shear / ps->sample) + 1, k;
  long every = lround(ps->sample / v->dt);
  *wall = *cpu = 0;
  /* the prepared state, then a fresh protocol on it with this variant */
  if (vx_protocol_load(&pre, &net, ckpt) != VX_OK) return fail("vx_protocol_load");
  vx_protocol_destroy(pre);
  vx_protocol_options_init(&o);
  o.dt = v->dt;
  o.delta_lambda = 0;
  o.seed = 1;
  o.dynamics = v->dyn;
  if (v->tol > 0) o.solver.force_tolerance = v->tol;
  if (v->dyn == VX_DYNAMICS_OVERDAMPED) {
    o.friction = v->friction;
    o.integrator_dt = v->h_over_xi * v->friction;
  }
  if (vx_protocol_create(&p, net, &o) != VX_OK) return fail("vx_protocol_create (variant)");
  if (vx_analyser_create(&an, VX_TRIANGULATION_DUAL, net) != VX_OK)
    return fail("vx_analyser_create");
  vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, ps->rate);
  for (k = 0; k < ns; k++) {
    if (k > 0) {
      double t0 = fig_now(), c0 = cpu_now();
      vx_status st = vx_protocol_advance(p, (double)every * v->dt);
      *wall += fig_now() - t0;
      *cpu += cpu_now() - c0;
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
      return fail("sampling");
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

typedef struct {
  double best_newton, best_od; /* cheapest wall time reaching rel. error 1e-3 in Q_xx */
  double od_best_err, od_best_err_time;
  double best_newton_cpu, best_od_cpu, od_best_err_cpu; /* the same in CPU time */
  double el_newton_cpu, el_od_cpu; /* cheapest CPU time with the elastic-part error <= 1e-3 */
} proto_result;

static int run_protocol(const fig_args *a, const proto_scale *ps, const variant *vars, int nv,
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
  if (vx_network_create_hexagonal(&net, ps->nx, ps->ny, NULL) != VX_OK) return fail("create");
  vx_protocol_options_init(&o);
  o.seed = a->seed;
  if (vx_protocol_create(&p, net, &o) != VX_OK) return fail("vx_protocol_create");
  t0 = fig_now();
  if (vx_protocol_advance(p, ps->prepare) != VX_OK) return fail("preparation");
  printf("\nprotocol %dx%d: prepared for %g tau in %.1f s\n", ps->nx, ps->ny, ps->prepare,
         fig_now() - t0);
  if (vx_protocol_save(p, ckpt) != VX_OK) return fail("vx_protocol_save");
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
    if (vx_protocol_step(p) != VX_OK) return fail("warm-up step");
  if (split) vx_protocol_set_observer(p, split_obs, &c->split);
  vx_protocol_timing(p, &a0[0], &a0[1], &a0[2], &a0[3], &a0[4]);
  t0 = fig_now();
  c0 = cpu_now();
  for (i = 0; i < meas; i++)
    if (vx_protocol_step(p) != VX_OK) return fail("measured step");
  c->total = fig_now() - t0;
  c->cpu = (cpu_now() - c0) / meas;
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

typedef struct {
  int sizes[8], nsizes, warm, meas;
} scaling_scale;

static int run_scaling(const fig_args *a, const scaling_scale *sc, double *exponent)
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
    if (!(p = stationary_protocol(sc->sizes[k], a->seed + 7u, &o, &net))) return -1;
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

static int run_features(const fig_args *a, int n, int warm, int meas)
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
  if (!(p = stationary_protocol(n, a->seed + 11u, &o, &net))) return -1;
  if (measure_steps(p, warm, meas, 0, &base) != 0) return -1;
  step = base.total;
  fprintf(f, "step\tbaseline\t%.6g\t1\n", step);
  printf("  baseline step %.3f ms\n", 1e3 * step);
  /* tension noise: the OU update, with and without draws */
  fprintf(f, "noise\ton\t%.6g\t%.4g\n", base.tensions, base.tensions / step);
  if (vx_protocol_set_delta_lambda(p, 0) != VX_OK) return fail("set_delta_lambda");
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
      return fail("vx_analyser_create");
    if (vx_protocol_attach(p, an) != VX_OK) return fail("vx_protocol_attach");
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
      if (vx_network_create_hexagonal(&net, n, n, NULL) != VX_OK) return fail("create");
      if (vx_protocol_create(&p, net, &ot) != VX_OK) return fail("vx_protocol_create");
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
    if (vx_network_create_hexagonal(&a0, n, n, &m) != VX_OK) return fail("create");
    m.Sigma_a = 0.04;
    if (vx_network_create_hexagonal(&a1, n, n, &m) != VX_OK) return fail("create active");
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
  int nv = 0, rc, k, m, nv_dummy, sk;
  double expo = NAN, t_start, parts = 15;
  fig_tsv *t;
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
  /* quasistatic variants: tolerances at dt = 0.01, then dt at 1e-10 */
  vars[nv++] = (variant){"newton tol 1e-4", VX_DYNAMICS_QUASISTATIC, 0.01, 1e-4, 0, 0};
  vars[nv++] = (variant){"newton tol 1e-6", VX_DYNAMICS_QUASISTATIC, 0.01, 1e-6, 0, 0};
  vars[nv++] = (variant){"newton tol 1e-8", VX_DYNAMICS_QUASISTATIC, 0.01, 1e-8, 0, 0};
  vars[nv++] = (variant){"newton tol 1e-10", VX_DYNAMICS_QUASISTATIC, 0.01, 1e-10, 0, 0};
  if (a.scale == FIG_SMOKE) {
    rs = (relax_scale){{6, 10, 0}, 2, 0x1f, 0, 1, 0};
    ps = (proto_scale){6, 12, 0.3, 0.2, 0.2, 0.1};
    sc = (scaling_scale){{8, 10, 14}, 3, 2, 3};
    vars[nv++] = (variant){"overdamped xi 1e-2", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-2, 0.1};
    vars[nv++] = (variant){"overdamped xi 1e-3 h/xi 2", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-3,
                           2.0};
  } else {
    if (a.scale == FIG_QUICK) {
      rs = (relax_scale){{10, 30, 100}, 3, (1u << 1) | (1u << 3), 500, 3, 30000};
      ps = (proto_scale){10, 40, 5, 2, 0.2, 0.1};
      /* 10^4 cells (100x100) only at paper scale: its preparation alone
       * takes minutes (a T1 in nearly every relaxation, each a new analysis
       * and factorization of 40,000 dofs) */
      sc = (scaling_scale){{10, 20, 32, 50, 70, 0}, 5, 2, 4};
    } else {
      rs = (relax_scale){{10, 30, 100}, 3, 0x1f, 20000, 5, 300000};
      ps = (proto_scale){10, 40, 50, 6, 0.2, 0.1};
      sc = (scaling_scale){{10, 20, 32, 50, 70, 100}, 6, 20, 50};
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
    if (a.scale == FIG_PAPER) {
      vars[nv++] = (variant){"overdamped xi 3e-4", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 3e-4, 0.1};
      vars[nv++] = (variant){"overdamped xi 1e-4", VX_DYNAMICS_OVERDAMPED, 0.01, 0, 1e-4, 0.1};
    }
  }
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
  if ((pm & 1) && (run_relax(&a, &rs, rres[0], START_HEXAGONS) != 0 ||
                   run_relax(&a, &rs, rres[1], START_DISORDERED) != 0))
    return fig_finish(&a, 1);
  if ((pm & 2) && run_protocol(&a, &ps, vars, nv, &pr) != 0) return fig_finish(&a, 1);
  if ((pm & 4) && run_scaling(&a, &sc, &expo) != 0) return fig_finish(&a, 1);
  if ((pm & 8) && run_features(&a, a.scale == FIG_SMOKE ? 8 : 30, a.scale == FIG_SMOKE ? 2 : 5,
                               a.scale == FIG_SMOKE ? 3 : 20) != 0)
    return fig_finish(&a, 1);

  /* --- the targets, as ratios measured in this run --- */
  t = fig_tsv_open(&a, "speed_summary.tsv", "issue 8 targets against the ratios of this run");
  if (!t) return fig_finish(&a, 1);
  fig_tsv_columns(t, "target[name]", "measured[1]", "goal[1]", "met[1]", NULL);
  printf("\ntargets (ratios in this run; wall time, and CPU time in brackets):\n");
  for (sk = START_HEXAGONS; sk <= START_DISORDERED; sk++)
    for (k = 1; k < rs.nsizes; k++) {
      /* Newton to 1e-10 against the best of the others that reached it;
       * when none did (capped FIRE), the fastest capped run bounds the
       * ratio from below */
      const relax_result *rr = &rres[sk][k];
      const char *sfx = sk == START_DISORDERED ? "_disordered" : "";
      double best = INFINITY, bestc = INFINITY, lb = INFINITY, lbc = INFINITY, ratio, ratioc;
      int n = rs.sizes[k], bound;
      double goal = n >= 100 ? 50 : 20;
      if (isnan(rr->time[0][3])) continue;
      for (m = 1; m < NMETH; m++) {
        if (isnan(rr->time[m][3])) continue;
        if (rr->ok[m][3]) {
          if (rr->time[m][3] < best) best = rr->time[m][3];
          if (rr->cpu[m][3] < bestc) bestc = rr->cpu[m][3];
        } else if (methods[m] == VX_METHOD_FIRE || methods[m] == VX_METHOD_FIRE2) {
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
    int have = isfinite(pr.best_od) && isfinite(pr.best_newton);
    double ratio = have ? pr.best_od / pr.best_newton : pr.od_best_err_time / pr.best_newton;
    double ratioc =
        have ? pr.best_od_cpu / pr.best_newton_cpu : pr.od_best_err_cpu / pr.best_newton_cpu;
    fprintf(fig_tsv_file(t), "protocol_overdamped_vs_newton_at_errQ_1e-3_wall\t%.4g\t10\t%d\n",
            ratio, have && ratio >= 10);
    fprintf(fig_tsv_file(t), "protocol_overdamped_vs_newton_at_errQ_1e-3_cpu\t%.4g\t10\t%d\n",
            ratioc, have && ratioc >= 10);
    if (have)
      printf("  protocol at Q_xx error <= 1e-3: quasistatic Newton %.3f s (%.3f), overdamped "
             "%.3f s (%.3f): %.1fx (%.1fx) (goal 10x)\n",
             pr.best_newton, pr.best_newton_cpu, pr.best_od, pr.best_od_cpu, ratio, ratioc);
    else
      printf("  protocol at Q_xx error <= 1e-3: quasistatic Newton %.3f s (%.3f); no overdamped "
             "run reached it (most accurate: error %.2e in %.3f s): ratio >= %.1fx (%.1fx) "
             "(goal 10x)\n",
             pr.best_newton, pr.best_newton_cpu, pr.od_best_err, pr.od_best_err_time, ratio,
             ratioc);
    if (isfinite(pr.el_newton_cpu) && isfinite(pr.el_od_cpu)) {
      double r = pr.el_od_cpu / pr.el_newton_cpu;
      fprintf(fig_tsv_file(t),
              "protocol_overdamped_vs_newton_at_errQ_elastic_1e-3_cpu\t%.4g\t10\t%d\n", r,
              r >= 10);
      printf("  elastic part (before the first topology change) at Q_xx error <= 1e-3: CPU "
             "%.3f s quasistatic, %.3f s overdamped: %.1fx (goal 10x)\n",
             pr.el_newton_cpu, pr.el_od_cpu, r);
    }
  }
  if ((pm & 4) && sc.nsizes < 2) {
    printf("  cost per step: one size only (--in), no exponent\n");
  } else if (pm & 4) {
    fprintf(fig_tsv_file(t), "scaling_exponent\t%.4g\t1.3\t%d\n", expo, expo <= 1.3);
    printf("  cost per step ~ N^%.2f (goal <= N^1.3)\n", expo);
  }
  fig_tsv_param(t, "wall", "%.1f s for the whole run", fig_now() - t_start);
  if (fig_tsv_close(t) != 0) return fig_finish(&a, 1);
  printf("total wall time %.1f s\n", fig_now() - t_start);
  if (pm == 15 && fig_plot(&a, "speed") != 0) return fig_finish(&a, 1);
  return fig_finish(&a, 0);
}
