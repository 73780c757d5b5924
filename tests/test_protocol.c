/* The shear protocol: exact OU statistics, pure and simple shear boxes,
 * Lees-Edwards remaps, checkpoints (bitwise restart, crash during save),
 * reproducibility (issue 4, acceptance 1-5). */
#define _DEFAULT_SOURCE 1
#include <signal.h>
#include <stdio.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"
#include "vertex/protocol.h"

/* Tension noise of the frozen-topology tests. With the topology frozen, a
 * bond whose tension fluctuates above ~0.21-0.28 shrinks to zero length and
 * the work function has no minimum without a T1 (the solver says so); at
 * DeltaLambda = 0.02 that is a 5-8 sigma event, so these tests see none.
 * The OU update does not depend on the value. */
#define DL_FROZEN 0.02

static vx_network *stiff(int nx, int ny)
{
  vx_network *net;
  if (vx_network_create_hexagonal(&net, nx, ny, NULL) != VX_OK) return NULL;
  return net;
}

static vx_protocol *make(vx_network *net, double dt, double dl, int topology, unsigned long seed)
{
  vx_protocol_options o;
  vx_solver_options so;
  vx_protocol *p = NULL;
  vx_protocol_options_init(&o);
  vx_solver_options_init(&so);
  o.dt = dt;
  o.delta_lambda = dl;
  o.topology = topology;
  o.seed = seed;
  so.force_tolerance = 1e-11;
  o.solver = &so;
  if (vx_protocol_create(&p, net, &o) != VX_OK)
    printf("  protocol_create failed: %s\n", vx_last_error());
  return p;
}

/* OU statistics at a given dt: sample every bond every `lag` time units
 * after a burn-in of 5 tau; mean, std and the autocorrelation at lag 1 tau
 * against exp(-1). Samples one tau apart have correlation e^-1 = 0.37, so
 * the effective sample size is N (1 - rho)/(1 + rho) = 0.46 N; each
 * tolerance is 5 standard errors of that effective size. */
static void ou_stats(double dt, double T)
{
  vx_network *net = stiff(4, 6);
  vx_protocol *p = make(net, dt, DL_FROZEN, 0, 3);
  size_t nb = vx_network_bond_count(net), b, n = 0;
  double *prev = malloc(nb * sizeof(double)), sum = 0, sum2 = 0, cxy = 0, cx = 0, cy = 0,
         cxx = 0, cyy = 0;
  long k, every = lround(1.0 / dt), steps = lround(T / dt);
  int have = 0;
  vx_status st = VX_OK;
  for (k = 0; k < lround(5.0 / dt) && st == VX_OK; k++) st = vx_protocol_step(p);
  for (k = 0; k < steps && st == VX_OK; k++) {
    st = vx_protocol_step(p);
    if ((k + 1) % every) continue;
    for (b = 0; b < nb; b++) {
      double x = vx_network_tension(net, b);
      sum += x;
      sum2 += x * x;
      if (have) {
        cx += prev[b];
        cy += x;
        cxx += prev[b] * prev[b];
        cyy += x * x;
        cxy += prev[b] * x;
      }
      prev[b] = x;
    }
    n += have ? nb : 0;
    have = 1;
  }
  VXT_STATUS(st, VX_OK, "OU run");
  {
    size_t N = (size_t)(T)*nb;
    double mean = sum / (double)N, var = sum2 / (double)N - mean * mean, sd = sqrt(var);
    double neff = 0.46 * (double)N;
    double mx = cx / (double)n, my = cy / (double)n;
    double rho = (cxy / (double)n - mx * my) /
                 sqrt((cxx / (double)n - mx * mx) * (cyy / (double)n - my * my));
    char what[96];
    snprintf(what, sizeof what, "dt = %g: stationary mean = Lambda0 (%zu samples)", dt, N);
    VXT_NEAR(mean, 0.12, 5 * DL_FROZEN / sqrt(neff), what);
    snprintf(what, sizeof what, "dt = %g: stationary std = DeltaLambda", dt);
    VXT_NEAR(sd, DL_FROZEN, 5 * DL_FROZEN / sqrt(2 * neff), what);
    snprintf(what, sizeof what, "dt = %g: autocorrelation at 1 tau = exp(-1)", dt);
    VXT_NEAR(rho, exp(-1.0), 5 * (1 - exp(-2.0)) / sqrt((double)n), what);
  }
  free(prev);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

static void test_pure_shear(void)
{
  vx_network *net;
  vx_protocol *p;
  double lx0, ly0, lx, ly, s, A0 = 0, A1 = 0, maxerr = 0;
  size_t c;
  int k;
  vx_network_create_hexagonal(&net, 6, 6, NULL);
  p = make(net, 0.01, 0, 0, 1);
  vx_network_box(net, &lx0, &ly0, &s);
  for (c = 0; c < vx_network_cell_count(net); c++) A0 += vx_network_cell_area(net, c);
  vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, 0.1);
  for (k = 1; k <= 200; k++) {
    double t;
    if (vx_protocol_step(p) != VX_OK) break;
    t = vx_protocol_time(p);
    vx_network_box(net, &lx, &ly, &s);
    maxerr = fmax(maxerr, fmax(fabs(lx / (lx0 * exp(0.1 * t)) - 1), fabs(ly / (ly0 * exp(-0.1 * t)) - 1)));
  }
  VXT_CHECK(k == 201, "200 pure-shear steps");
  VXT_CHECK(maxerr < 1e-12, "Lx, Ly follow exp(+-V0 t): max relative error %.2e", maxerr);
  for (c = 0; c < vx_network_cell_count(net); c++) A1 += vx_network_cell_area(net, c);
  VXT_NEAR(A1, A0, 1e-12 * A0, "pure shear conserves the area");
  vx_protocol_destroy(p);
  vx_network_destroy(net);

  /* modulus: slope of Sigma~xx against rho at small strain from the protocol
   * (symmetric: +rho and -rho) vs (1/(2 A)) d2W/drho2 of relaxed networks by
   * central differences (docs/physics.md section 3: Sigma_0 = (1/A) dW/drho = 2 Sigma~xx).
   * Both are O(rho^2) accurate; at rho = 0.01 they agree to ~1e-4 relative. */
  {
    double sig[2], W[3], A, d = 0.01, mu_p, mu_w;
    int sgn;
    vx_observables ob = {.struct_size = sizeof(vx_observables)};
    for (sgn = 0; sgn < 2; sgn++) {
      vx_network_create_hexagonal(&net, 6, 6, NULL);
      p = make(net, 0.01, 0, 0, 1);
      vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, sgn ? -0.1 : 0.1);
      vx_protocol_advance(p, 0.1);
      vx_protocol_observables(p, &ob);
      sig[sgn] = ob.shear_stress.xx;
      vx_protocol_destroy(p);
      vx_network_destroy(net);
    }
    mu_p = (sig[0] - sig[1]) / (2 * d);
    for (sgn = -1; sgn <= 1; sgn++) {
      vx_tensor F = {exp(sgn * d), 0, 0, exp(-sgn * d)};
      vx_solver *sv;
      vx_solver_options so;
      vx_network_create_hexagonal(&net, 6, 6, NULL);
      vx_network_deform(net, &F);
      vx_solver_options_init(&so);
      so.force_tolerance = 1e-12;
      vx_solver_create(&sv, &so);
      vx_solver_relax(sv, net, NULL);
      W[sgn + 1] = vx_network_energy(net);
      vx_network_box(net, &lx, &ly, &s);
      A = lx * ly;
      vx_solver_destroy(sv);
      vx_network_destroy(net);
    }
    mu_w = (W[2] - 2 * W[1] + W[0]) / (d * d) / (2 * A);
    VXT_CHECK(fabs(mu_p - mu_w) < 1e-3 * fabs(mu_w),
              "hexagonal shear modulus: protocol dSigma~xx/drho = %.8f vs FD of W %.8f", mu_p,
              mu_w);
  }
}

static void test_simple_shear(void)
{
  /* a tall, narrow box remaps every gamma = Lx / (2 Ly) ~ 0.1 */
  vx_network *net, *ref;
  vx_protocol *p;
  vx_observables ob = {.struct_size = sizeof(vx_observables)};
  double gamma, lx, ly, s, maxjump = 0, maxinc = 0, prev = NAN, prevd = NAN;
  int k, remaps = 0;
  double sprev;
  size_t b, nb;
  vx_network_create_hexagonal(&net, 2, 12, NULL);
  p = make(net, 0.01, 0, 0, 1);
  vx_protocol_set_box(p, VX_BOX_SIMPLE_SHEAR, 0.1);
  vx_network_box(net, &lx, &ly, &sprev);
  for (k = 0; k < 400; k++) {
    if (vx_protocol_step(p) != VX_OK) break;
    vx_network_box(net, &lx, &ly, &s);
    if (s < sprev) remaps++;
    sprev = s;
    vx_protocol_observables(p, &ob);
    if (!isnan(prev)) {
      double d = ob.shear_stress.xy - prev;
      if (s < 0 && remaps > 0 && fabs(s + 0.5 * lx) < 2 * 0.1 * ly * 0.01)
        maxjump = fmax(maxjump, fabs(d - prevd));
      else if (!isnan(prevd))
        maxinc = fmax(maxinc, fabs(d - prevd));
      prevd = d;
    }
    prev = ob.shear_stress.xy;
  }
  VXT_CHECK(k == 400, "400 simple-shear steps (%s)", k == 400 ? "" : vx_last_error());
  VXT_CHECK(remaps >= 4, "%d Lees-Edwards remaps", remaps);
  vx_protocol_observables(p, &ob);
  gamma = ob.gamma;
  VXT_NEAR(gamma, 2 * 0.1 * 4.0, 1e-12, "accumulated shear 2 v0 t");
  /* the same network sheared by gamma in one affine map without remaps */
  vx_network_create_hexagonal(&ref, 2, 12, NULL);
  {
    vx_tensor F = {1, gamma, 0, 1};
    vx_solver *sv;
    vx_solver_options so;
    double maxd = 0;
    vx_network_deform(ref, &F);
    vx_solver_options_init(&so);
    so.force_tolerance = 1e-12;
    vx_solver_create(&sv, &so);
    vx_solver_relax(sv, ref, NULL);
    vx_solver_relax(sv, net, NULL);
    vx_solver_destroy(sv);
    nb = vx_network_bond_count(net);
    for (b = 0; b < nb; b++) {
      size_t m1, n1, m2, n2;
      int k1[2], k2[2];
      double l1, l2;
      /* compare bond vectors via lengths and endpoints: same indices */
      l1 = vx_network_bond(net, b, &m1, &n1, k1);
      l2 = vx_network_bond(ref, b, &m2, &n2, k2);
      maxd = fmax(maxd, fabs(l1 - l2));
    }
    VXT_CHECK(maxd < 1e-10, "after %d remaps all bond lengths equal the unremapped network's "
                            "(max diff %.2e)", remaps, maxd);
    VXT_NEAR(vx_network_energy(net), vx_network_energy(ref), 1e-10, "same energy as unremapped");
  }
  VXT_CHECK(maxjump <= 10 * maxinc + 1e-12,
            "stress continuous across remaps: second difference at a remap %.2e vs elsewhere "
            "%.2e", maxjump, maxinc);
  vx_network_destroy(ref);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* The checkpoint test runs with the topology frozen; shearing would drive
 * bonds to zero length (T1s needed), so the box is fixed. */
#define CKPT_MODE VX_BOX_FIXED
#define CKPT_RATE 0.0

static int same_state(const vx_network *a, const vx_network *b)
{
  size_t nv = vx_network_vertex_count(a), nb = vx_network_bond_count(a), i;
  double *x = malloc(2 * nv * sizeof(double)), *y = malloc(2 * nv * sizeof(double));
  int ok = nv == vx_network_vertex_count(b) && nb == vx_network_bond_count(b);
  if (ok) {
    vx_network_get_positions(a, x);
    vx_network_get_positions(b, y);
    ok = memcmp(x, y, 2 * nv * sizeof(double)) == 0;
    for (i = 0; ok && i < nb; i++) ok = vx_network_tension(a, i) == vx_network_tension(b, i);
  }
  free(x);
  free(y);
  return ok;
}

/* test_checkpoint's uninterrupted run (6x6, frozen noise, the box
 * CKPT_MODE at CKPT_RATE) to t = 10.01 with the given seed: its network. */
static vx_network *seeded_run(unsigned long seed)
{
  vx_network *n = stiff(6, 6);
  vx_protocol *p = make(n, 0.01, DL_FROZEN, 0, seed);
  vx_protocol_set_box(p, CKPT_MODE, CKPT_RATE);
  vx_protocol_advance(p, 10.01);
  vx_protocol_destroy(p);
  return n;
}

static void test_checkpoint(void)
{
  vx_network *n1, *n2, *n3;
  vx_protocol *p1, *p2;
  vx_status st;
  n1 = stiff(6, 6);
  p1 = make(n1, 0.01, DL_FROZEN, 0, 77);
  vx_protocol_set_box(p1, CKPT_MODE, CKPT_RATE);
  VXT_STATUS(vx_protocol_advance(p1, 5.0), VX_OK, "run to t = 5");
  VXT_STATUS(vx_protocol_save(p1, "proto.ckpt"), VX_OK, "save at t = 5");
  VXT_STATUS(vx_protocol_advance(p1, 5.0), VX_OK, "continue to t = 10");
  VXT_STATUS(vx_protocol_load(&p2, &n2, "proto.ckpt"), VX_OK, "load the t = 5 checkpoint");
  if (p2) {
    VXT_NEAR(vx_protocol_time(p2), 5.0, 1e-12, "loaded time");
    VXT_STATUS(vx_protocol_advance(p2, 5.0), VX_OK, "resumed run to t = 10");
    VXT_CHECK(same_state(n1, n2), "resumed state bitwise equal to the uninterrupted run");
    {
      vx_event_counts c1, c2;
      vx_protocol_counts(p1, &c1);
      vx_protocol_counts(p2, &c2);
      VXT_CHECK(memcmp(&c1, &c2, sizeof c1) == 0, "event counts equal");
    }
    /* same generator state: one more step each stays identical */
    vx_protocol_step(p1);
    vx_protocol_step(p2);
    VXT_CHECK(same_state(n1, n2), "generator states equal (next step identical)");
    vx_protocol_destroy(p2);
    vx_network_destroy(n2);
  }
  /* reproducibility: same seed bitwise, different seed differs */
  n3 = seeded_run(77);
  VXT_CHECK(same_state(n1, n3), "same seed: bitwise identical trajectory");
  vx_network_destroy(n3);
  n3 = seeded_run(78);
  VXT_CHECK(!same_state(n1, n3), "different seed: different trajectory");
  vx_network_destroy(n3);

  /* crash during a save: a child saves in a loop and is killed with SIGKILL
   * at pseudo-random moments; the checkpoint always loads */
  {
    int kill_round, good = 0;
    for (kill_round = 0; kill_round < 8; kill_round++) {
      pid_t pid = fork();
      if (pid == 0) {
        for (;;) vx_protocol_save(p1, "proto.ckpt");
      }
      usleep(2000 + 1500 * (useconds_t)kill_round);
      kill(pid, SIGKILL);
      waitpid(pid, NULL, 0);
      st = vx_protocol_load(&p2, &n2, "proto.ckpt");
      if (st == VX_OK) good++;
      else printf("  load after kill %d: %s\n", kill_round, vx_last_error());
      vx_protocol_destroy(p2);
      vx_network_destroy(n2);
    }
    VXT_CHECK(good == 8, "checkpoint loadable after %d of 8 SIGKILLs during saves", good);
    system("rm -f proto.ckpt.tmp.*");
  }
  /* bad input */
  VXT_STATUS(vx_protocol_load(&p2, &n2, "/nonexistent/ckpt"), VX_ERR_IO, "missing checkpoint");
  VXT_STATUS(vx_protocol_set_box(p1, (vx_box_mode)9, 0.1), VX_ERR_INVALID_ARG, "bad box mode");
  VXT_STATUS(vx_protocol_set_box(p1, VX_BOX_PURE_SHEAR, NAN), VX_ERR_INVALID_ARG, "NaN rate");
  VXT_STATUS(vx_protocol_advance(p1, -1), VX_ERR_INVALID_ARG, "negative duration");
  {
    vx_protocol_options o;
    vx_protocol *q = NULL;
    vx_protocol_options_init(&o);
    o.dt = 0;
    VXT_STATUS(vx_protocol_create(&q, n1, &o), VX_ERR_INVALID_ARG, "dt = 0");
    vx_protocol_options_init(&o);
    o.delta_lambda = -1;
    VXT_STATUS(vx_protocol_create(&q, n1, &o), VX_ERR_INVALID_ARG, "negative DeltaLambda");
  }
  remove("proto.ckpt");
  vx_protocol_destroy(p1);
  vx_network_destroy(n1);
}

/* The same checkpoint property with everything on: DeltaLambda = 0.06,
 * T1s (merges, splits, new-bond tensions drawn from the generator), simple
 * shear with Lees-Edwards remaps, and the solver's lagged factor (stored in
 * the checkpoint). */
static void test_checkpoint_topology(void)
{
  vx_network *n1, *n2, *n3;
  vx_protocol *p1, *p2 = NULL, *p3;
  vx_event_counts c1, c2;
  vx_network_create_hexagonal(&n1, 8, 8, NULL);
  p1 = make(n1, 0.01, 0.06, 1, 5);
  vx_protocol_set_box(p1, VX_BOX_SIMPLE_SHEAR, 0.1);
  VXT_STATUS(vx_protocol_advance(p1, 3.0), VX_OK, "noisy sheared run with T1s to t = 3");
  VXT_STATUS(vx_protocol_save(p1, "proto_t1.ckpt"), VX_OK, "save at t = 3");
  VXT_STATUS(vx_protocol_advance(p1, 3.0), VX_OK, "continue to t = 6");
  vx_protocol_counts(p1, &c1);
  VXT_CHECK(c1.t1 > 0, "T1 transitions happened (%zu T1, %zu reverted)", c1.t1, c1.t1_reverted);
  VXT_STATUS(vx_protocol_load(&p2, &n2, "proto_t1.ckpt"), VX_OK, "load");
  if (p2) {
    VXT_STATUS(vx_protocol_advance(p2, 3.0), VX_OK, "resume to t = 6");
    vx_protocol_counts(p2, &c2);
    VXT_CHECK(same_state(n1, n2) && memcmp(&c1, &c2, sizeof c1) == 0,
              "with T1s and shear: resumed run bitwise equal to the uninterrupted one");
    vx_protocol_destroy(p2);
    vx_network_destroy(n2);
  }
  vx_network_create_hexagonal(&n3, 8, 8, NULL);
  p3 = make(n3, 0.01, 0.06, 1, 5);
  vx_protocol_set_box(p3, VX_BOX_SIMPLE_SHEAR, 0.1);
  vx_protocol_advance(p3, 6.0);
  VXT_CHECK(same_state(n1, n3), "with T1s: same seed, bitwise identical trajectory");
  VXT_STATUS(vx_network_check(n1), VX_OK, "network valid after the run");
  vx_protocol_destroy(p3);
  vx_network_destroy(n3);
  remove("proto_t1.ckpt");
  vx_protocol_destroy(p1);
  vx_network_destroy(n1);
}

/* The layouts of SOVERSION 0 (0.1 and 0.2, with topo and solver nested
 * by value) are not layouts of this one: a size of neither the current
 * layout nor an earlier one of SOVERSION 1 is refused, with nothing
 * created (docs/api-stability.md). */
static void test_options_0_1(void)
{
  vx_network *net;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  vx_network_create_hexagonal(&net, 4, 4, NULL);
  vx_protocol_options_init(&o);
  o.struct_size = offsetof(vx_protocol_options, dynamics);
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_ERR_INVALID_ARG, "a size of no layout refused");
  VXT_CHECK(p == NULL, "no protocol on error");
  o.struct_size = sizeof o;
  o.dynamics = (vx_dynamics)7;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_ERR_INVALID_ARG,
             "current layout: the garbage dynamics is read and rejected");
  vx_network_destroy(net);
}

/* Regression (issue 17, bug a): the solver's stop_bond_length is part of
 * the checkpoint. A value other than l_t1 changes where the relaxation of
 * a collapsing bond stops (the merge then happens from another state), so
 * a restart that lost it (and fell back to l_t1, as before format 3) is
 * not bitwise the uninterrupted run. */
static void test_checkpoint_stop_bond_length(void)
{
  vx_network *n1, *n2 = NULL;
  vx_protocol *p1, *p2 = NULL;
  vx_protocol_options o, got;
  vx_solver_options so;
  vx_topology_options to;
  vx_event_counts c1, c2;
  vx_network_create_hexagonal(&n1, 8, 8, NULL);
  vx_protocol_options_init(&o);
  vx_solver_options_init(&so);
  vx_topology_options_init(&to);
  o.seed = 9;
  so.force_tolerance = 1e-11;
  so.stop_bond_length = 0.5 * to.l_t1;
  o.solver = &so;
  VXT_STATUS(vx_protocol_create(&p1, n1, &o), VX_OK, "protocol with stop_bond_length l_t1/2");
  vx_protocol_set_box(p1, VX_BOX_SIMPLE_SHEAR, 0.1);
  VXT_STATUS(vx_protocol_advance(p1, 2.0), VX_OK, "run to t = 2");
  VXT_STATUS(vx_protocol_save(p1, "proto_stop.ckpt"), VX_OK, "save");
  VXT_STATUS(vx_protocol_advance(p1, 2.0), VX_OK, "continue to t = 4");
  vx_protocol_counts(p1, &c1);
  VXT_CHECK(c1.merges > 0, "bonds collapsed and merged (%zu merges)", c1.merges);
  VXT_STATUS(vx_protocol_load(&p2, &n2, "proto_stop.ckpt"), VX_OK, "load");
  if (p2) {
    vx_protocol_options_init(&got);
    VXT_STATUS(vx_protocol_get_options(p2, &got), VX_OK, "options of the loaded protocol");
    VXT_CHECK(got.solver->stop_bond_length == so.stop_bond_length,
              "loaded stop_bond_length %.17g = the one set, %.17g",
              got.solver->stop_bond_length, so.stop_bond_length);
    VXT_STATUS(vx_protocol_advance(p2, 2.0), VX_OK, "resume to t = 4");
    vx_protocol_counts(p2, &c2);
    VXT_CHECK(same_state(n1, n2) && memcmp(&c1, &c2, sizeof c1) == 0,
              "stop_bond_length != l_t1: resumed run bitwise equal to the uninterrupted one");
  }
  remove("proto_stop.ckpt");
  vx_protocol_destroy(p2);
  vx_network_destroy(n2);
  vx_protocol_destroy(p1);
  vx_network_destroy(n1);
}

/* An observer that checks the time of every notification and of every
 * event, and makes chosen steps fail once (an unreachable force tolerance
 * from their first relaxation on, restored at VX_PHASE_RETRY), so that
 * they are retried with 2 sub-steps. */
typedef struct {
  vx_protocol *p;
  double dt, tol, t0;
  size_t log_seen;
  int sabotaged;
  long retries, bad_retry, notes_sub, max_k, bad_time, events, events_sub, bad_event, bad_end;
  long steps;
} time_check;

static vx_status time_obs(void *ctx, const vx_network *net, vx_phase phase,
                          const vx_observables *o)
{
  time_check *c = ctx;
  size_t n_ev = vx_network_event_count(net), i;
  if (phase == VX_PHASE_START || phase == VX_PHASE_STEP_END) {
    /* the end of a step: exactly step dt (t_origin = 0) */
    if (phase == VX_PHASE_STEP_END && o->time != (double)o->step * c->dt) c->bad_end++;
    if (phase == VX_PHASE_STEP_END) c->steps++;
    c->t0 = o->time;
    c->log_seen = n_ev;
    c->sabotaged = 0;
    return VX_OK;
  }
  if (phase == VX_PHASE_RETRY) {
    c->retries++;
    /* the restored step: its start time, an empty log, 2 sub-steps */
    if (o->time != c->t0 || o->substeps != 2 || n_ev != 0) c->bad_retry++;
    c->log_seen = n_ev;
    return vx_protocol_set_tolerance(c->p, c->tol);
  }
  {
    /* sub-step k of n belongs to t0 + k dt / n */
    int n = o->substeps;
    long k = lround((o->time - c->t0) * n / c->dt);
    if (k < 1 || k > n || o->time != c->t0 + (double)k * c->dt / n) c->bad_time++;
    if (n > 1) {
      c->notes_sub++;
      if (k > c->max_k) c->max_k = k;
    }
    for (i = c->log_seen; phase == VX_PHASE_TOPOLOGY && i < n_ev; i++) {
      vx_event ev;
      vx_network_event(net, i, &ev);
      c->events++;
      if (n > 1) c->events_sub++;
      if (ev.time != o->time) c->bad_event++;
    }
    c->log_seen = n_ev;
  }
  if (phase == VX_PHASE_RELAXED && o->substeps == 1 && o->step % 4 == 1 && !c->sabotaged) {
    c->sabotaged = 1;
    return vx_protocol_set_tolerance(c->p, 1e-300);
  }
  return VX_OK;
}

/* Regression (issue 17, bug b): sub-steps advance the protocol time.
 * Every fourth step is made to fail once and retried with 2 sub-steps;
 * the notifications of sub-step k must carry t0 + k dt / 2 and every event
 * the time of the notification that reports it; steps end exactly at
 * step dt. */
static void test_substep_time(void)
{
  vx_network *net;
  vx_protocol *p;
  vx_protocol_options o;
  vx_solver_options so;
  time_check c;
  int id = -1;
  vx_network_create_hexagonal(&net, 8, 8, NULL);
  vx_protocol_options_init(&o);
  vx_solver_options_init(&so);
  o.seed = 21;
  so.force_tolerance = 1e-11;
  o.solver = &so;
  vx_protocol_create(&p, net, &o);
  vx_protocol_set_box(p, VX_BOX_SIMPLE_SHEAR, 0.2);
  memset(&c, 0, sizeof c);
  c.p = p;
  c.dt = o.dt;
  c.tol = so.force_tolerance;
  VXT_STATUS(vx_protocol_add_observer(p, time_obs, &c, &id), VX_OK, "add the time observer");
  VXT_STATUS(vx_protocol_advance(p, 1.0), VX_OK, "100 steps, every fourth retried once");
  VXT_CHECK(c.steps == 100 && c.bad_end == 0 && vx_protocol_time(p) == 100 * o.dt,
            "%ld steps, every one ending exactly at step dt (%ld did not); time %.17g",
            c.steps, c.bad_end, vx_protocol_time(p));
  VXT_CHECK(c.retries == 25 && c.bad_retry == 0,
            "%ld retries announced by VX_PHASE_RETRY, %ld of them not at the step's start "
            "with an empty log and 2 sub-steps", c.retries, c.bad_retry);
  VXT_CHECK(c.bad_time == 0 && c.max_k == 2 && c.notes_sub > 0,
            "every notification at t0 + k dt/n (%ld were not); %ld in sub-stepped steps, up to "
            "k = %ld", c.bad_time, c.notes_sub, c.max_k);
  VXT_CHECK(c.events > 0 && c.events_sub > 0 && c.bad_event == 0,
            "%ld events (%ld in sub-stepped steps), %ld stamped with another time than their "
            "notification's", c.events, c.events_sub, c.bad_event);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* Observers: several, in order, ids never reused, the user slot first;
 * the wrong calls refused without changing anything. */
typedef struct {
  char trace[64];
  int n;
  vx_protocol *p;
  vx_status inner;
} order_log;

static vx_status obs_mark(order_log *l, char c)
{
  if (l->n + 1 < (int)sizeof l->trace) l->trace[l->n++] = c;
  l->trace[l->n] = 0;
  return VX_OK;
}
static vx_status obs_a(void *ctx, const vx_network *net, vx_phase ph, const vx_observables *o)
{
  (void)net;
  (void)o;
  return ph == VX_PHASE_STEP_END ? obs_mark(ctx, 'a') : VX_OK;
}
static vx_status obs_b(void *ctx, const vx_network *net, vx_phase ph, const vx_observables *o)
{
  order_log *l = ctx;
  (void)net;
  (void)o;
  if (ph != VX_PHASE_STEP_END) return VX_OK;
  /* changing the list from inside an observer is refused */
  l->inner = vx_protocol_add_observer(l->p, obs_a, NULL, NULL);
  return obs_mark(l, 'b');
}
static vx_status obs_u(void *ctx, const vx_network *net, vx_phase ph, const vx_observables *o)
{
  (void)net;
  (void)o;
  return ph == VX_PHASE_STEP_END ? obs_mark(ctx, 'u') : VX_OK;
}

static void test_observers(void)
{
  vx_network *net = stiff(4, 4);
  vx_protocol *p = make(net, 0.01, 0, 0, 1);
  order_log l;
  int ia = 0, ib = 0, ic = 0, bad = 7;
  memset(&l, 0, sizeof l);
  l.p = p;
  l.inner = VX_OK;
  VXT_STATUS(vx_protocol_add_observer(p, obs_a, &l, &ia), VX_OK, "add a");
  VXT_STATUS(vx_protocol_add_observer(p, obs_b, &l, &ib), VX_OK, "add b");
  VXT_STATUS(vx_protocol_set_observer(p, obs_u, &l), VX_OK, "the user slot");
  VXT_CHECK(ia >= 1 && ib > ia, "ids %d, %d", ia, ib);
  VXT_STATUS(vx_protocol_add_observer(p, obs_a, &l, &bad), VX_ERR_INVALID_ARG,
             "the same observer twice");
  VXT_CHECK(bad == 0, "no id on failure");
  VXT_STATUS(vx_protocol_add_observer(p, NULL, &l, NULL), VX_ERR_INVALID_ARG, "NULL observer");
  VXT_STATUS(vx_protocol_remove_observer(p, 999), VX_ERR_INVALID_ARG, "unknown id");
  VXT_STATUS(vx_protocol_step(p), VX_OK, "step");
  VXT_CHECK(strcmp(l.trace, "uab") == 0, "order: user slot, then as added (%s)", l.trace);
  VXT_STATUS(l.inner, VX_ERR_INVALID_ARG, "vx_protocol_add_observer from inside an observer");
  VXT_STATUS(vx_protocol_remove_observer(p, ia), VX_OK, "remove a");
  VXT_STATUS(vx_protocol_remove_observer(p, ia), VX_ERR_INVALID_ARG, "remove a again");
  VXT_STATUS(vx_protocol_add_observer(p, obs_a, &l, &ic), VX_OK, "add a again");
  VXT_CHECK(ic > ib, "a new id (%d), never a reused one", ic);
  l.n = 0;
  VXT_STATUS(vx_protocol_step(p), VX_OK, "step");
  VXT_CHECK(strcmp(l.trace, "uba") == 0, "order after remove and add (%s)", l.trace);
  vx_protocol_set_observer(p, NULL, NULL);
  l.n = 0;
  VXT_STATUS(vx_protocol_step(p), VX_OK, "step");
  VXT_CHECK(strcmp(l.trace, "ba") == 0, "user slot emptied, the others stay (%s)", l.trace);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* A whole file as a string (NULL on failure; the caller frees it). */
static char *read_text(const char *path)
{
  FILE *f = fopen(path, "rb");
  char *buf = NULL;
  long n;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
      (buf = malloc((size_t)n + 1)) != NULL) {
    if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
      free(buf);
      buf = NULL;
    } else {
      buf[n] = 0;
    }
  }
  fclose(f);
  return buf;
}

static int write_text(const char *path, const char *text)
{
  FILE *f = fopen(path, "wb");
  int ok = f && fputs(text, f) >= 0;
  if (f && fclose(f) != 0) ok = 0;
  return ok;
}

/* The load status of `text` with the line starting with `key` edited:
 * removed (repl NULL) or replaced by repl, or repl added after it
 * (dup). */
static vx_status load_edited(const char *text, const char *key, const char *repl, int dup)
{
  const char *at = strstr(text, key), *eol;
  char *buf;
  size_t n = strlen(text), head, lk;
  vx_protocol *p = NULL;
  vx_network *net = NULL;
  vx_status st;
  if (!at) return VX_ERR_IO;
  eol = strchr(at, '\n');
  head = (size_t)(at - text);
  lk = (size_t)(eol - at) + 1;
  buf = malloc(n + (repl ? strlen(repl) : 0) + lk + 2);
  if (!buf) return VX_ERR_NOMEM;
  memcpy(buf, text, head);
  buf[head] = 0;
  if (dup) {
    strncat(buf, at, lk); /* the line, then it again with the rest */
    strcat(buf, at);
  } else {
    if (repl) strcat(buf, repl);
    strcat(buf, eol + 1);
  }
  st = write_text("proto_edit.ckpt", buf) ? vx_protocol_load(&p, &net, "proto_edit.ckpt")
                                          : VX_ERR_IO;
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  free(buf);
  remove("proto_edit.ckpt");
  return st;
}

/* Checkpoint formats (docs/file-format.md, "Checkpoints"): a format 3
 * file of 0.3.0 still loads, and its restart saved again (format 4, the
 * field table) is bitwise the run from the format 3 file; format 4 has
 * one "key = value" line per field, and a file that lacks a field, has
 * one twice or one the table does not know is refused. */
static void test_checkpoint_formats(void)
{
  const char *v3 = VX_TEST_DATA "/checkpoint-v3.ckpt";
  vx_protocol *p1 = NULL, *p2 = NULL;
  vx_network *n1 = NULL, *n2 = NULL;
  vx_protocol_options g;
  char *text = NULL;
  VXT_STATUS(vx_protocol_load(&p1, &n1, v3), VX_OK, "format 3 (0.3.0) loads");
  if (!p1) return;
  vx_protocol_options_init(&g);
  vx_protocol_get_options(p1, &g);
  /* make_seeds' simple2x2: seed 3, DeltaLambda 0.1, 5 steps of 0.01 */
  VXT_CHECK(g.seed == 3 && g.delta_lambda == 0.1 && g.solver->stop_bond_length == 0 &&
                g.global_interval == 1 && vx_protocol_time(p1) == 0.05,
            "format 3: seed %lu, delta_lambda %g, time %g as written", g.seed, g.delta_lambda,
            vx_protocol_time(p1));
  VXT_STATUS(vx_protocol_save(p1, "proto_v4.ckpt"), VX_OK, "saved again (format 4)");
  VXT_STATUS(vx_protocol_load(&p2, &n2, "proto_v4.ckpt"), VX_OK, "format 4 loads");
  if (p2) {
    int k, ok = 1;
    for (k = 0; k < 10 && ok; k++)
      ok = vx_protocol_step(p1) == VX_OK && vx_protocol_step(p2) == VX_OK;
    VXT_CHECK(ok && same_state(n1, n2), "10 steps from format 3 and from format 4: bitwise equal");
  }
  text = read_text("proto_v4.ckpt");
  VXT_CHECK(text && strncmp(text, "libvertex-checkpoint 4\n", 23) == 0 &&
                strstr(text, "\nsolver.stop_bond_length = ") && strstr(text, "\ntopo.l_t1 = ") &&
                strstr(text, "\ncounts.splits = "),
            "format 4: one key = value line per field");
  if (text) {
    VXT_STATUS(load_edited(text, "solver.stop_bond_length =", NULL, 0), VX_ERR_FORMAT,
               "a field missing");
    VXT_CHECK(strstr(vx_last_error(), "'solver.stop_bond_length' is missing") != NULL,
              "named: %s", vx_last_error());
    VXT_STATUS(load_edited(text, "seed =", NULL, 1), VX_ERR_FORMAT, "a field twice");
    VXT_STATUS(load_edited(text, "seed =", "sead = 3\n", 0), VX_ERR_FORMAT, "an unknown field");
    VXT_STATUS(load_edited(text, "seed =", "seed 3\n", 0), VX_ERR_FORMAT, "no '='");
    VXT_STATUS(load_edited(text, "tau =", "tau = 0x1p+1\n", 0), VX_OK,
               "a changed value is still a valid file");
  }
  free(text);
  remove("proto_v4.ckpt");
  vx_protocol_destroy(p1);
  vx_protocol_destroy(p2);
  vx_network_destroy(n1);
  vx_network_destroy(n2);
}

/* Options read back, and the setters of what may change during a run:
 * validated (a refused value changes nothing), visible in
 * vx_protocol_get_options, kept by checkpoints. */
static void test_options_setters(void)
{
  vx_network *net = stiff(4, 4), *n2 = NULL;
  vx_protocol *p, *p2 = NULL;
  vx_protocol_options o, g;
  vx_topology_options to;
  vx_solver_options so;
  vx_protocol_options_init(&o);
  vx_topology_options_init(&to);
  vx_solver_options_init(&so);
  o.dt = 0.02;
  o.seed = 33;
  to.l_t1 = 0.012;
  to.l_new = 0.03;
  so.max_pcg_iterations = 9;
  o.topo = &to;
  o.solver = &so;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol");
  vx_protocol_options_init(&g);
  VXT_STATUS(vx_protocol_get_options(p, &g), VX_OK, "get options");
  VXT_CHECK(g.dt == 0.02 && g.seed == 33 && g.topo->l_t1 == 0.012 && g.topo->l_new == 0.03 &&
                g.solver->max_pcg_iterations == 9 && isnan(g.lambda0) &&
                g.delta_lambda == VX_TABLE1_DELTA_LAMBDA && g.solver->stop_bond_length == 0,
            "read back as given (lambda0 NaN = the network's, stop_bond_length 0 = l_t1)");
  VXT_STATUS(vx_protocol_set_dynamics(p, (vx_dynamics)5), VX_ERR_INVALID_ARG, "bad dynamics");
  VXT_STATUS(vx_protocol_set_friction(p, 0), VX_ERR_INVALID_ARG, "friction 0");
  VXT_STATUS(vx_protocol_set_friction(p, NAN), VX_ERR_INVALID_ARG, "friction NaN");
  VXT_STATUS(vx_protocol_set_integrator_dt(p, -1e-4), VX_ERR_INVALID_ARG, "negative Euler step");
  VXT_STATUS(vx_protocol_set_integrator_dt(p, INFINITY), VX_ERR_INVALID_ARG, "infinite step");
  VXT_STATUS(vx_protocol_set_tolerance(p, 0), VX_ERR_INVALID_ARG, "tolerance 0");
  VXT_STATUS(vx_protocol_set_delta_lambda(p, -0.1), VX_ERR_INVALID_ARG, "negative DeltaLambda");
  VXT_STATUS(vx_protocol_set_tolerance(NULL, 1e-9), VX_ERR_INVALID_ARG, "NULL protocol");
  vx_protocol_options_init(&g);
  vx_protocol_get_options(p, &g);
  VXT_CHECK(g.dynamics == VX_DYNAMICS_QUASISTATIC && g.friction == o.friction &&
                g.integrator_dt == o.integrator_dt &&
                g.solver->force_tolerance == so.force_tolerance &&
                g.delta_lambda == o.delta_lambda,
            "refused values changed nothing");
  VXT_STATUS(vx_protocol_set_tolerance(p, 1e-9), VX_OK, "tolerance 1e-9");
  VXT_STATUS(vx_protocol_set_friction(p, 2e-3), VX_OK, "friction 2e-3");
  VXT_STATUS(vx_protocol_set_integrator_dt(p, 5e-5), VX_OK, "Euler step 5e-5");
  VXT_STATUS(vx_protocol_set_dynamics(p, VX_DYNAMICS_OVERDAMPED), VX_OK, "overdamped");
  VXT_STATUS(vx_protocol_set_delta_lambda(p, 0.01), VX_OK, "DeltaLambda 0.01");
  VXT_STATUS(vx_protocol_step(p), VX_OK, "an overdamped step after the switch");
  VXT_STATUS(vx_protocol_save(p, "proto_opts.ckpt"), VX_OK, "save");
  VXT_STATUS(vx_protocol_load(&p2, &n2, "proto_opts.ckpt"), VX_OK, "load");
  if (p2) {
    vx_protocol_options_init(&g);
    VXT_STATUS(vx_protocol_get_options(p2, &g), VX_OK, "options of the loaded protocol");
    VXT_CHECK(g.dynamics == VX_DYNAMICS_OVERDAMPED && g.friction == 2e-3 &&
                  g.integrator_dt == 5e-5 && g.solver->force_tolerance == 1e-9 &&
                  g.delta_lambda == 0.01 && g.dt == 0.02 && g.seed == 33 &&
                  g.topo->l_t1 == 0.012 && g.solver->max_pcg_iterations == 9,
              "the checkpoint keeps the values set during the run");
    VXT_STATUS(vx_protocol_step(p), VX_OK, "next step");
    VXT_STATUS(vx_protocol_step(p2), VX_OK, "next step after the restart");
    VXT_CHECK(same_state(net, n2), "and the restart is bitwise the uninterrupted run");
  }
  {
    /* a size of no layout: refused, nothing written */
    vx_protocol_options old;
    memset(&old, 0x5a, sizeof old);
    old.struct_size = 3;
    VXT_STATUS(vx_protocol_get_options(p, &old), VX_ERR_INVALID_ARG, "unknown struct_size");
    VXT_CHECK(old.dt != 0.02 && ((unsigned char *)&old.dt)[0] == 0x5a,
              "unknown struct_size: nothing written");
  }
  remove("proto_opts.ckpt");
  vx_protocol_destroy(p2);
  vx_network_destroy(n2);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* vx_network_ou_step, the protocol's tension update (paper Eq. 2), with
 * a given normal sequence: the formula to round-off, its exact special
 * cases, and a bad normal leaves the tensions unchanged. */
typedef struct {
  const double *xi;
  int i, n;
} xi_seq;
static double xi_next(void *ctx)
{
  xi_seq *q = ctx;
  return q->i < q->n ? q->xi[q->i++] : NAN;
}

static void test_ou_step(void)
{
  vx_network *net = stiff(2, 2);
  size_t nb = vx_network_bond_count(net), b;
  const double xi[12] = {0.3, -1.2, 2.5, 0.0, -0.7, 1.1, 0.05, -2.2, 0.9, -0.4, 1.7, -1.0};
  double before[12], a = exp(-0.05 / 2.0), maxerr = 0;
  xi_seq q = {xi, 0, 12};
  vx_random r = {NULL, xi_next, &q};
  VXT_CHECK(nb == 12, "2x2 network: 12 bonds");
  for (b = 0; b < nb; b++) {
    vx_network_set_tension(net, b, 0.1 + 0.01 * (double)b);
    before[b] = vx_network_tension(net, b);
  }
  VXT_STATUS(vx_network_ou_step(net, 0.12, 0.06, 0.05, 2.0, &r), VX_OK, "OU step");
  for (b = 0; b < nb; b++) {
    double want = 0.12 + (before[b] - 0.12) * a + 0.06 * sqrt(1 - a * a) * xi[b];
    maxerr = fmax(maxerr, fabs(vx_network_tension(net, b) - want));
    before[b] = vx_network_tension(net, b);
  }
  VXT_CHECK(q.i == 12 && maxerr < 1e-16, "one normal per bond, in bond order; formula to "
            "round-off (max error %.1e)", maxerr);
  q.i = 0;
  VXT_STATUS(vx_network_ou_step(net, 0.12, 0.0, 0.05, 2.0, NULL), VX_OK,
             "DeltaLambda 0 needs no random source");
  VXT_STATUS(vx_network_ou_step(net, 0.12, 0.06, 0.0, 2.0, NULL), VX_OK, "dt 0 is the identity");
  VXT_CHECK(vx_network_tension(net, 0) == 0.12 + (before[0] - 0.12) * a,
            "DeltaLambda 0: pure relaxation towards lambda0");
  for (b = 0; b < nb; b++) before[b] = vx_network_tension(net, b);
  q.n = 5; /* the sixth normal is NaN */
  VXT_STATUS(vx_network_ou_step(net, 0.12, 0.06, 0.05, 2.0, &r), VX_ERR_INVALID_ARG,
             "a NaN normal half-way");
  for (b = 0; b < nb && vx_network_tension(net, b) == before[b]; b++) continue;
  VXT_CHECK(b == nb, "the tensions are unchanged after the failure");
  VXT_STATUS(vx_network_ou_step(net, 0.12, 0.06, 0.05, 2.0, NULL), VX_ERR_INVALID_ARG,
             "noise needed but no source");
  VXT_STATUS(vx_network_ou_step(net, 0.12, 0.06, 0.05, 0.0, &r), VX_ERR_INVALID_ARG, "tau 0");
  VXT_STATUS(vx_network_ou_step(net, NAN, 0.06, 0.05, 1.0, &r), VX_ERR_INVALID_ARG, "NaN lambda0");
  vx_network_destroy(net);
}

/* Issue 18: the whole network is balanced every global_interval steps; in
 * between only the patches around short bonds and small cells relax, and
 * observables say which kind of step they see. The T1s still happen, a
 * checkpoint taken between two global steps resumes bitwise, and every
 * balanced step ends below the force tolerance. */
typedef struct {
  long steps, balanced, wrong;
  int K;
  double fmax_balanced;
} balance_log;

static vx_status balance_observer(void *ctx, const vx_network *net, vx_phase phase,
                                  const vx_observables *o)
{
  balance_log *b = ctx;
  if (phase != VX_PHASE_STEP_END) return VX_OK;
  b->steps++;
  if (o->balanced) {
    double f = vx_network_max_force(net);
    b->balanced++;
    if (f > b->fmax_balanced) b->fmax_balanced = f;
  }
  if (o->balanced != (o->step % b->K == 0)) b->wrong++;
  return VX_OK;
}

static void test_global_interval(void)
{
  vx_network *n1, *n2 = NULL;
  vx_protocol *p1, *p2 = NULL;
  vx_protocol_options o;
  vx_event_counts c1, c2;
  balance_log log;
  vx_network_create_hexagonal(&n1, 8, 8, NULL);
  vx_protocol_options_init(&o);
  o.seed = 21;
  o.global_interval = 5; /* the solver's default tolerance, 1e-10 */
  VXT_STATUS(vx_protocol_create(&p1, n1, &o), VX_OK, "protocol with global_interval 5");
  memset(&log, 0, sizeof log);
  log.K = 5;
  vx_protocol_set_observer(p1, balance_observer, &log);
  VXT_STATUS(vx_protocol_advance(p1, 3.02), VX_OK, "3 tau between global balances");
  vx_protocol_counts(p1, &c1);
  VXT_CHECK(c1.merges > 0 && c1.t1 + c1.t1_reverted > 0, "T1s happen (%zu merges, %zu T1)",
            c1.merges, c1.t1);
  VXT_CHECK(log.wrong == 0 && log.balanced == log.steps / 5,
            "balanced exactly every 5th step (%ld of %ld, %ld wrong)", log.balanced, log.steps,
            log.wrong);
  /* the solver's tolerance is met at every balanced step (the stop at a
   * short bond ends relaxations early only before a topology round) */
  VXT_CHECK(log.fmax_balanced < 1e-9, "max force at balanced steps %.2e", log.fmax_balanced);
  vx_protocol_set_observer(p1, NULL, NULL);
  /* step 302: between two global balances */
  VXT_STATUS(vx_protocol_save(p1, "proto_global.ckpt"), VX_OK, "save between global steps");
  VXT_STATUS(vx_protocol_advance(p1, 1.0), VX_OK, "continue 1 tau");
  vx_protocol_counts(p1, &c1);
  VXT_STATUS(vx_protocol_load(&p2, &n2, "proto_global.ckpt"), VX_OK, "load");
  if (p2) {
    vx_protocol_options q;
    vx_protocol_options_init(&q);
    vx_protocol_get_options(p2, &q);
    VXT_CHECK(q.global_interval == 5, "the checkpoint keeps global_interval (%d)",
              q.global_interval);
    VXT_STATUS(vx_protocol_advance(p2, 1.0), VX_OK, "resume 1 tau");
    vx_protocol_counts(p2, &c2);
    VXT_CHECK(same_state(n1, n2) && memcmp(&c1, &c2, sizeof c1) == 0,
              "global_interval 5: resumed run bitwise equal to the uninterrupted one");
  }
  VXT_STATUS(vx_network_check(n1), VX_OK, "network valid");
  remove("proto_global.ckpt");
  vx_protocol_destroy(p2);
  vx_network_destroy(n2);
  vx_protocol_destroy(p1);
  vx_network_destroy(n1);
}

/* The paper's settings, the validation of the 0.3 options, and the 0.2
 * size (ending before global_interval) refused. */
static void test_options_0_3(void)
{
  vx_protocol_options o, d;
  vx_network *net;
  vx_protocol *p = NULL;
  vx_protocol_options_init_paper(&o);
  vx_protocol_options_init(&d);
  {
    /* the paper's tolerance is the solver's default (solver NULL) */
    vx_solver_options so;
    vx_solver_options_init(&so);
    VXT_CHECK(o.dt == 0.01 && o.solver == NULL && so.force_tolerance == 1e-10 &&
                  o.global_interval == 1,
              "init_paper: dt %g, solver defaults (tolerance %g), global_interval %d", o.dt,
              so.force_tolerance, o.global_interval);
  }
  VXT_CHECK(o.delta_lambda == d.delta_lambda && o.topo == NULL && d.topo == NULL &&
                o.local_bond_length == d.local_bond_length,
            "init_paper keeps the other defaults");
  vx_network_create_hexagonal(&net, 4, 4, NULL);
  {
    struct {
      const char *what;
      int K, st;
      double lb, la;
    } bad[] = {{"global_interval 0", 0, 0, 0.1, 0.1},
               {"local_bond_length 0", 5, 0, 0, 0.1},
               {"local_bond_length NaN", 5, 0, NAN, 0.1},
               {"local_cell_area -1", 5, 0, 0.1, -1},
               {"stationary_tensions 2", 5, 2, 0.1, 0.1}};
    size_t i;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
      vx_protocol_options_init(&o);
      o.global_interval = bad[i].K;
      o.stationary_tensions = bad[i].st;
      o.local_bond_length = bad[i].lb;
      o.local_cell_area = bad[i].la;
      VXT_STATUS(vx_protocol_create(&p, net, &o), VX_ERR_INVALID_ARG, bad[i].what);
      VXT_CHECK(p == NULL, "%s: no protocol", bad[i].what);
    }
  }
  /* the 0.2 layout (of SOVERSION 0) is not one of this SOVERSION */
  vx_protocol_options_init(&o);
  o.struct_size = offsetof(vx_protocol_options, global_interval);
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_ERR_INVALID_ARG, "0.2 size refused");
  VXT_CHECK(p == NULL, "0.2 size: no protocol");
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* stationary_tensions draws every tension from N(lambda0, delta_lambda^2):
 * on 1200 bonds the mean is within 5 SE (delta_lambda / sqrt(n)) of
 * lambda0 and the standard deviation within 5 SE (~delta_lambda /
 * sqrt(2 n)) of delta_lambda; without it the tensions are kept. */
static void test_stationary_tensions(void)
{
  vx_network *net;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  size_t nb, b;
  double m = 0, v = 0, dl = 0.06, l0 = 0.12;
  vx_network_create_hexagonal(&net, 20, 20, NULL);
  nb = vx_network_bond_count(net);
  vx_protocol_options_init(&o);
  o.stationary_tensions = 1;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol with stationary tensions");
  for (b = 0; b < nb; b++) m += vx_network_tension(net, b);
  m /= (double)nb;
  for (b = 0; b < nb; b++) v += (vx_network_tension(net, b) - m) * (vx_network_tension(net, b) - m);
  v = sqrt(v / (double)(nb - 1));
  VXT_NEAR(m, l0, 5 * dl / sqrt((double)nb), "mean tension after the stationary draw");
  VXT_NEAR(v, dl, 5 * dl / sqrt(2.0 * (double)nb), "its standard deviation");
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  vx_network_create_hexagonal(&net, 4, 4, NULL);
  vx_protocol_options_init(&o);
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol without");
  VXT_CHECK(vx_network_tension(net, 3) == l0, "tensions kept (%.17g)", vx_network_tension(net, 3));
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* The OU statistics at two time steps (the exact update at any dt). */
static void test_ou_stats(void)
{
  ou_stats(0.05, 400);
  ou_stats(0.001, 40);
}

/* A cascade of T1s (issue: high noise). At DeltaLambda/Lambda0 = 1.5 an
 * 8x8 network needs more than 20 topology rounds in some steps (each
 * round merges the bonds that collapsed in the relaxation before, and new
 * bonds with a high drawn tension collapse again): the former fixed limit
 * of 20 failed the step even with 64 sub-steps at t ~ 0.15 for every
 * seed tried; the automatic limit (0, 8 rounds per cell) runs through.
 * Asserted: the failure with 20 names the rounds, leaves a valid network,
 * and the default completes 0.4 tau with a valid network and T1s. */
static void test_t1_cascade(void)
{
  vx_network *net;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  vx_observables ob;
  vx_status st;
  vx_network_create_hexagonal(&net, 8, 8, NULL);
  vx_protocol_options_init_paper(&o);
  VXT_CHECK(o.max_topology_rounds == 0, "automatic rounds by default (%d)", o.max_topology_rounds);
  o.delta_lambda = 0.18;
  o.max_topology_rounds = 20;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol, 20 rounds");
  st = vx_protocol_advance(p, 0.4);
  VXT_STATUS(st, VX_ERR_NOT_CONVERGED, "a cascade beyond 20 rounds fails the step");
  VXT_CHECK(strstr(vx_last_error(), "did not settle in 20 rounds") != NULL, "message: %s",
            vx_last_error());
  VXT_STATUS(vx_network_check(net), VX_OK, "network valid after the failed step");
  vx_protocol_destroy(p);
  vx_network_destroy(net);

  vx_network_create_hexagonal(&net, 8, 8, NULL);
  vx_protocol_options_init_paper(&o);
  o.delta_lambda = 0.18;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol, automatic rounds");
  VXT_STATUS(vx_protocol_advance(p, 0.4), VX_OK, "the cascade settles with automatic rounds");
  ob.struct_size = sizeof ob;
  VXT_STATUS(vx_protocol_observables(p, &ob), VX_OK, "observables");
  VXT_NEAR(ob.time, 0.4, 1e-9, "time reached");
  VXT_CHECK(ob.counts.t1 > 0 && isfinite(ob.energy), "T1s (%zu) and a finite energy", ob.counts.t1);
  VXT_STATUS(vx_network_check(net), VX_OK, "network valid");
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* A step that fails where the model has no balanced state says so
 * (protocol_cause.c; the stability map's findings 1, 4, 5, 6 in
 * docs/reliability.md): 8x8, stationary tensions at DeltaLambda 0.06, a
 * few tau, each failing within them in the map. The network is restored
 * (valid) and the message names the cause before the solver's report. */
static void no_state_point(double lambda0, double gamma, double sigma_a, vx_box_mode mode,
                           double rate, double tau, const char *cause, const char *what)
{
  vx_mechanics m;
  vx_network *net;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  vx_status st;
  vx_mechanics_init(&m);
  m.Lambda0 = lambda0;
  m.Gamma = gamma;
  m.Sigma_a = sigma_a;
  VXT_CHECK(vx_network_create_hexagonal(&net, 8, 8, &m) == VX_OK, "%s: hexagons", what);
  vx_protocol_options_init_paper(&o);
  o.delta_lambda = 0.06;
  o.stationary_tensions = 1;
  o.seed = 1;
  VXT_CHECK(vx_protocol_create(&p, net, &o) == VX_OK, "%s: protocol", what);
  if (mode != VX_BOX_FIXED)
    VXT_CHECK(vx_protocol_set_box(p, mode, rate) == VX_OK, "%s: box mode set", what);
  st = vx_protocol_advance(p, tau);
  VXT_CHECK(st != VX_OK && strstr(vx_last_error(), cause) != NULL,
            "%s: fails, naming the cause (%s): %s", what, cause, vx_last_error());
  VXT_CHECK(strstr(vx_last_error(), "the solver's last report") != NULL,
            "%s: the solver's report follows the cause", what);
  VXT_CHECK(vx_network_check(net) == VX_OK, "%s: network valid after the failed step", what);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

static void test_no_state_causes(void)
{
  no_state_point(-0.3, 0, 0, VX_BOX_FIXED, 0, 1, "Gamma = 0 in every cell and bond",
                 "Lambda0 = -0.3, Gamma = 0");
  no_state_point(VX_TABLE1_LAMBDA0, 0, 0, VX_BOX_FIXED, 0, 0.1, "has the negative tension",
                 "Lambda0 = 0.12, Gamma = 0 (2% of the bonds negative)");
  no_state_point(VX_TABLE1_LAMBDA0, VX_TABLE1_GAMMA, 0.1, VX_BOX_FIXED, 0, 1,
                 "exceeds 2 Gamma", "Sigma_a = 0.1 > 2 Gamma = 0.08");
  no_state_point(VX_TABLE1_LAMBDA0, VX_TABLE1_GAMMA, 0, VX_BOX_PURE_SHEAR, 1, 3,
                 "cell diameters across", "pure shear at rate 1");
}

static const vxt_case cases[] = {
    VXT_CASE(test_no_state_causes),
    VXT_CASE(test_options_0_3),
    VXT_CASE(test_stationary_tensions),
    VXT_CASE(test_global_interval),
    VXT_CASE(test_options_0_1),
    VXT_CASE(test_checkpoint_stop_bond_length),
    VXT_CASE(test_checkpoint_formats),
    VXT_CASE(test_substep_time),
    VXT_CASE(test_observers),
    VXT_CASE(test_options_setters),
    VXT_CASE(test_ou_step),
    VXT_CASE(test_checkpoint_topology),
    VXT_CASE(test_ou_stats),
    VXT_CASE(test_t1_cascade),
    VXT_CASE(test_pure_shear),
    VXT_CASE(test_simple_shear),
    VXT_CASE(test_checkpoint),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "protocol", cases, VXT_NCASES(cases));
}
