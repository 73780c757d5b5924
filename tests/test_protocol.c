/* The shear protocol: exact OU statistics, pure and simple shear boxes,
 * Lees-Edwards remaps, checkpoints (bitwise restart, crash during save),
 * reproducibility (issue 4, acceptance 1-5). */
#define _DEFAULT_SOURCE 1
#include <signal.h>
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
  vx_protocol *p = NULL;
  vx_protocol_options_init(&o);
  o.dt = dt;
  o.delta_lambda = dl;
  o.topology = topology;
  o.seed = seed;
  o.solver.force_tolerance = 1e-11;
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
   * central differences (physics.md 3: Sigma_0 = (1/A) dW/drho = 2 Sigma~xx).
   * Both are O(rho^2) accurate; at rho = 0.01 they agree to ~1e-4 relative. */
  {
    double sig[2], W[3], A, d = 0.01, mu_p, mu_w;
    int sgn;
    vx_observables ob;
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
  vx_observables ob;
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

static void test_checkpoint(void)
{
  vx_network *n1, *n2, *n3;
  vx_protocol *p1, *p2, *p3;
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
  n3 = stiff(6, 6);
  p3 = make(n3, 0.01, DL_FROZEN, 0, 77);
  vx_protocol_set_box(p3, CKPT_MODE, CKPT_RATE);
  vx_protocol_advance(p3, 10.01);
  VXT_CHECK(same_state(n1, n3), "same seed: bitwise identical trajectory");
  vx_protocol_destroy(p3);
  vx_network_destroy(n3);
  n3 = stiff(6, 6);
  p3 = make(n3, 0.01, DL_FROZEN, 0, 78);
  vx_protocol_set_box(p3, CKPT_MODE, CKPT_RATE);
  vx_protocol_advance(p3, 10.01);
  VXT_CHECK(!same_state(n1, n3), "different seed: different trajectory");
  vx_protocol_destroy(p3);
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

/* Options compiled against the 0.1 headers (struct ending before
 * `dynamics`) are accepted; the appended fields take their defaults and
 * whatever lies beyond the old size is not read (docs/api-stability.md). */
static void test_options_0_1(void)
{
  vx_network *net;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  vx_network_create_hexagonal(&net, 4, 4, NULL);
  vx_protocol_options_init(&o);
  o.struct_size = offsetof(vx_protocol_options, dynamics);
  o.dynamics = (vx_dynamics)7; /* garbage beyond the 0.1 size */
  o.friction = -1;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "0.1 layout accepted");
  if (p) VXT_STATUS(vx_protocol_step(p), VX_OK, "0.1 layout: quasistatic step");
  vx_protocol_destroy(p);
  p = NULL;
  o.struct_size = offsetof(vx_protocol_options, dynamics) - 1;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_ERR_INVALID_ARG, "unknown size rejected");
  VXT_CHECK(p == NULL, "no protocol on error");
  o.struct_size = sizeof o;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_ERR_INVALID_ARG,
             "current layout: the garbage dynamics is read and rejected");
  vx_network_destroy(net);
}

int main(void)
{
  test_options_0_1();
  test_checkpoint_topology();
  ou_stats(0.05, 400);
  ou_stats(0.001, 40);
  test_pure_shear();
  test_simple_shear();
  test_checkpoint();
  return vxt_finish("protocol");
}
