/* Stability where methods fail (issue 8, docs/performance.md "Where methods
 * fail"): every regime in which a method breaks is provoked here, and the
 * test checks what the library does there: the fallback it uses, the
 * sub-stepping, or the precise error, never a NaN or a silently accepted
 * unbalanced state.
 *
 *  1. FIRE stalls above any tolerance when a bond collapses (no minimum at
 *     finite length, frozen topology): VX_ERR_NOT_CONVERGED naming the
 *     collapsing bond, best state kept; inside the protocol the T1 step
 *     resolves it.
 *  2. BFGS's line search fails near round-off: VX_ERR_NOT_CONVERGED
 *     "round-off floor" at a force far above 1e-10, state finite.
 *  3. Newton started at a saddle (regular hexagons at Lambda0 = -0.5):
 *     the saddle check steps along negative curvature (VX_FALLBACK_SADDLE)
 *     and ends at a minimum of lower W; without the check it stays put.
 *  4. Overdamped dynamics above its critical Euler step: VX_ERR_NUMERIC
 *     "blew up", the network restored bitwise, time not advanced; below
 *     the limit the same protocol runs.
 *  5. Pure-shear steps too large for one affine map plus one force
 *     balance: the protocol sub-steps and reports it.
 *  6. The low-noise glassy regime: every step still ends force balanced
 *     and plastic T1s still happen under shear. */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vertex/protocol.h"

/* the force tolerance of a protocol with solver = NULL (vx_solver_options_init) */
#define VX_TEST_TOL 1e-10

static vx_solver *solver(vx_method m, double tol, int maxit, int saddle)
{
  vx_solver_options o;
  vx_solver *s = NULL;
  vx_solver_options_init(&o);
  o.method = m;
  o.force_tolerance = tol;
  o.max_iterations = maxit;
  o.saddle_check = saddle;
  VXT_STATUS(vx_solver_create(&s, &o), VX_OK, "solver create");
  return s;
}

static int all_finite(const vx_network *net)
{
  size_t n = vx_network_vertex_count(net), i;
  double *x = malloc(2 * n * sizeof(double));
  int ok = x != NULL;
  if (ok) {
    vx_network_get_positions(net, x);
    for (i = 0; i < 2 * n; i++)
      if (!isfinite(x[i])) ok = 0;
  }
  free(x);
  return ok;
}

/* 1. A single bond at tension 0.5 (4x Lambda0) in a 6x6 network collapses:
 * docs/solver.md measured that one bond collapses above Lambda ~ 0.28 in a
 * regular neighbourhood. */
static void test_fire_collapse(void)
{
  vx_network *net, *copy;
  vx_solver *s = solver(VX_METHOD_FIRE, 1e-8, 20000, 1);
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  vx_status r;
  double l;
  if (vx_network_create_hexagonal(&net, 6, 6, NULL) != VX_OK) return;
  vx_network_set_tension(net, 0, 0.5);
  VXT_STATUS(vx_network_clone(&copy, net), VX_OK, "clone");
  r = vx_solver_relax(s, net, &st);
  VXT_STATUS(r, VX_ERR_NOT_CONVERGED, "FIRE on a collapsing bond");
  VXT_CHECK(strstr(vx_last_error(), "collapsing") != NULL, "message names the collapse: %s",
            vx_last_error());
  /* the stall is far above the tolerance (the force on the collapsing
   * bond's ends stays ~ its tension minus the neighbours' pull) */
  VXT_CHECK(st.max_force > 1e3 * 1e-8 && isfinite(st.max_force),
            "FIRE stalls at f_max %.3g, above the tolerance 1e-8", st.max_force);
  l = vx_network_bond(net, 0, NULL, NULL, NULL);
  VXT_CHECK(l < 1e-3 && all_finite(net), "bond 0 collapsed to %.3g, positions finite", l);
  vx_solver_destroy(s);
  /* the protocol (T1s on, FIRE as its solver): the relaxation stops at the
   * T1 threshold, the merge resolves it, and the step succeeds balanced */
  {
    vx_protocol *p;
    vx_protocol_options o;
    vx_solver_options so;
    vx_observables ob = {.struct_size = sizeof(vx_observables)};
    vx_protocol_options_init(&o);
    vx_solver_options_init(&so);
    o.delta_lambda = 0;
    so.method = VX_METHOD_FIRE;
    so.force_tolerance = 1e-8;
    so.max_iterations = 20000;
    o.solver = &so;
    VXT_STATUS(vx_protocol_create(&p, copy, &o), VX_OK, "protocol create");
    /* the OU step pulls bond 0 back towards Lambda0 only by e^{-0.01}: it
     * still collapses within this step */
    VXT_STATUS(vx_protocol_step(p), VX_OK, "protocol step with a collapsing bond");
    vx_protocol_observables(p, &ob);
    VXT_CHECK(ob.counts.merges >= 1 && ob.solver.max_force < 1e-8,
              "T1 merge resolved it: %zu merges, f_max %.2e", ob.counts.merges,
              ob.solver.max_force);
    vx_protocol_destroy(p);
  }
  vx_network_destroy(copy);
  vx_network_destroy(net);
}

/* 2. BFGS to 1e-10 on a 10x10 noisy network: GSL's line search compares
 * values of W ~ 40 whose resolution ulp(40) ~ 7e-15 limits the force it can
 * resolve to ~sqrt(2 k ulp(W)) ~ 1e-7 (docs/solver.md). */
static void test_bfgs_roundoff(void)
{
  vx_network *net;
  vxt_rng rng = {7};
  vx_solver *s = solver(VX_METHOD_BFGS, 1e-10, 0, 1);
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  vx_status r;
  size_t b;
  if (vx_network_create_hexagonal(&net, 10, 10, NULL) != VX_OK) return;
  for (b = 0; b < vx_network_bond_count(net); b++)
    vx_network_set_tension(net, b, 0.12 + 0.03 * vxt_normal(&rng));
  r = vx_solver_relax(s, net, &st);
  VXT_STATUS(r, VX_ERR_NOT_CONVERGED, "BFGS to 1e-10");
  VXT_CHECK(strstr(vx_last_error(), "round-off") != NULL, "reason is the round-off floor: %s",
            vx_last_error());
  /* the floor is orders of magnitude above 1e-10 and far below the start
   * (f_max ~ 1e-2 after the noise): the result is usable, not garbage */
  VXT_CHECK(st.max_force > 1e-10 && st.max_force < 1e-4 && all_finite(net),
            "BFGS stops at f_max %.3g in (1e-10, 1e-4)", st.max_force);
  /* Newton continues from there to the tolerance */
  vx_solver_destroy(s);
  s = solver(VX_METHOD_NEWTON, 1e-10, 0, 1);
  VXT_STATUS(vx_solver_relax(s, net, &st), VX_OK, "Newton from BFGS's floor");
  VXT_CHECK(st.max_force < 1e-10, "Newton reaches %.2e", st.max_force);
  vx_solver_destroy(s);
  vx_network_destroy(net);
}

/* 3. Regular hexagons are force balanced by symmetry for any parameters;
 * at Lambda0 = -0.5 (Gamma 0.04) they are a saddle of W (measured: the
 * minimum found is 3.6 K A0^2 lower on 6x6). */
static void test_newton_saddle(void)
{
  vx_mechanics m;
  vx_network *net, *copy;
  vx_solver *s;
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  double W0;
  vx_mechanics_init(&m);
  m.Lambda0 = -0.5;
  if (vx_network_create_hexagonal(&net, 6, 6, &m) != VX_OK) return;
  VXT_STATUS(vx_network_clone(&copy, net), VX_OK, "clone");
  W0 = vx_network_energy(net);
  /* without the saddle check the start already satisfies the tolerance */
  s = solver(VX_METHOD_NEWTON, 1e-10, 0, 0);
  VXT_STATUS(vx_solver_relax(s, copy, &st), VX_OK, "Newton, no saddle check");
  VXT_CHECK(st.iterations == 0 && st.energy == W0,
            "stays at the saddle: %d iterations, W - W0 = %.3g", st.iterations, st.energy - W0);
  vx_solver_destroy(s);
  /* with it (2 = always; 1, the default, checks after fallbacks only) */
  s = solver(VX_METHOD_NEWTON, 1e-10, 0, 2);
  VXT_STATUS(vx_solver_relax(s, net, &st), VX_OK, "Newton with the saddle check");
  VXT_CHECK((st.fallbacks & VX_FALLBACK_SADDLE) != 0, "saddle fallback used (flags %d)",
            st.fallbacks);
  VXT_CHECK(st.energy < W0 - 1.0 && st.max_force < 1e-10,
            "left the saddle: W - W0 = %.3f, f_max %.2e", st.energy - W0, st.max_force);
  /* the end point is a minimum: the check passes again without a step */
  VXT_STATUS(vx_solver_relax(s, net, &st), VX_OK, "relax again");
  VXT_CHECK((st.fallbacks & VX_FALLBACK_SADDLE) == 0 && st.iterations == 0,
            "the result is a minimum (flags %d, %d iterations)", st.fallbacks, st.iterations);
  vx_solver_destroy(s);
  vx_network_destroy(copy);
  vx_network_destroy(net);
}

/* 4. Overdamped dynamics: forward Euler is stable for h < 2 xi/lambda_max;
 * for Table I networks lambda_max ~ 2.4 K A0 (measured limit h ~ 0.8 xi,
 * docs/protocol.md). h = 2 xi is far above it, h = 0.1 xi (the default)
 * well below. */
static void test_overdamped_blowup(void)
{
  vx_network *net, *before;
  vx_protocol *p;
  vx_protocol_options o;
  vx_status r;
  size_t n, i;
  double *xa, *xb, t0;
  int same = 1;
  if (vx_network_create_hexagonal(&net, 6, 6, NULL) != VX_OK) return;
  vx_protocol_options_init(&o);
  o.dynamics = VX_DYNAMICS_OVERDAMPED;
  o.friction = 1e-3;
  o.integrator_dt = 2e-3;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "overdamped protocol");
  vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, 0.2);
  /* a few steps: the unstable mode grows by |1 - h lambda/xi| ~ 3.8 per
   * Euler step from round-off, so it inverts a cell within ~30 steps */
  for (i = 0; i < 20; i++) {
    t0 = vx_protocol_time(p);
    VXT_STATUS(vx_network_clone(&before, net), VX_OK, "clone");
    r = vx_protocol_step(p);
    if (r != VX_OK) break;
    vx_network_destroy(before);
    before = NULL;
  }
  VXT_STATUS(r, VX_ERR_NUMERIC, "unstable Euler step is an error");
  VXT_CHECK(strstr(vx_last_error(), "blew up") != NULL &&
                strstr(vx_last_error(), "integrator_dt") != NULL,
            "message says what and how to fix: %s", vx_last_error());
  VXT_CHECK(vx_protocol_time(p) == t0, "time not advanced (%g)", vx_protocol_time(p));
  n = vx_network_vertex_count(net);
  VXT_CHECK(before && n == vx_network_vertex_count(before), "vertex count restored");
  if (before && n == vx_network_vertex_count(before)) {
    xa = malloc(2 * n * sizeof(double));
    xb = malloc(2 * n * sizeof(double));
    vx_network_get_positions(net, xa);
    vx_network_get_positions(before, xb);
    for (i = 0; i < 2 * n; i++)
      if (xa[i] != xb[i]) same = 0;
    VXT_CHECK(same, "network restored bitwise to the state before the step");
    free(xa);
    free(xb);
  }
  VXT_CHECK(all_finite(net), "no NaN left in the network");
  vx_network_destroy(before);
  vx_protocol_destroy(p);
  vx_network_destroy(net);

  /* the default step (0.1 xi) on the same protocol: 20 steps succeed and
   * the result stays close to the quasistatic one (the lag of the
   * cell-scale relaxation is ~ xi/(K A0) * rate ~ 2e-4 in strain) */
  if (vx_network_create_hexagonal(&net, 6, 6, NULL) != VX_OK) return;
  o.integrator_dt = 0;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "overdamped protocol, default step");
  vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, 0.2);
  VXT_STATUS(vx_protocol_advance(p, 0.2), VX_OK, "20 stable steps");
  {
    vx_observables ob = {.struct_size = sizeof(vx_observables)};
    vx_protocol_observables(p, &ob);
    /* after 20 steps the residual force is set by the drive: the box moves
     * at rate 0.2 and the vertices lag by ~xi * rate, forces ~1e-3 * 0.2 * k */
    VXT_CHECK(ob.solver.iterations == 100 && ob.solver.max_force < 1e-2,
              "Euler steps per step %d (dt/h = 0.01/1e-4), residual force %.2e",
              ob.solver.iterations, ob.solver.max_force);
  }
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* 5. Pure shear at V = 0.5 with dt = 1 on 6x6: a strain step of 0.5 (Lx
 * grows by e^0.5 = 1.65 per step) is too large for one affine map and one
 * force balance: bonds pass through zero length and need T1s in between.
 * The protocol sub-steps (measured: the second step needs 2 sub-steps, the
 * third 64) until every part is balanced. After a strain of ~1.5 the box
 * (Ly = 6 * 0.93 e^-1.5 ~ 1.2) is barely thicker than a cell and a merge
 * would make a cell meet a vertex twice: that step fails with a clear error
 * and the last balanced state, never with an unbalanced one. */
static void test_large_shear_step(void)
{
  vx_network *net;
  vx_protocol *p;
  vx_protocol_options o;
  vx_observables ob = {.struct_size = sizeof(vx_observables)};
  int i, maxsub = 1, ok_steps = 0;
  double fmax = 0, t_before = 0;
  vx_status r = VX_OK;
  if (vx_network_create_hexagonal(&net, 6, 6, NULL) != VX_OK) return;
  vx_protocol_options_init(&o);
  o.dt = 1.0;
  o.seed = 3;
  /* the former fixed round limit, under which the cascade of T1s of one
   * such step does not settle and the step is sub-stepped (this test's
   * subject); with the automatic limit it settles in one step */
  o.max_topology_rounds = 20;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol");
  vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, 0.5);
  for (i = 0; i < 6 && r == VX_OK; i++) {
    t_before = vx_protocol_time(p);
    r = vx_protocol_step(p);
    if (r != VX_OK) break;
    ok_steps++;
    vx_protocol_observables(p, &ob);
    if (ob.substeps > maxsub) maxsub = ob.substeps;
    if (ob.solver.max_force > fmax) fmax = ob.solver.max_force;
  }
  VXT_CHECK(ok_steps >= 2 && maxsub > 1, "%d large steps succeeded, up to %d sub-steps", ok_steps,
            maxsub);
  VXT_CHECK(fmax < VX_TEST_TOL, "every accepted step balanced (worst f_max %.2e)",
            fmax);
  VXT_CHECK(r != VX_OK, "straining the 6-row box to Ly ~ one cell fails (status %d)", (int)r);
  if (r != VX_OK) {
    VXT_CHECK(strstr(vx_last_error(), "sub-steps") != NULL && all_finite(net) &&
                  vx_protocol_time(p) == t_before,
              "cleanly, at the last balanced state: %s", vx_last_error());
    VXT_STATUS(vx_network_check(net), VX_OK, "restored network is valid");
    vx_protocol_observables(p, &ob);
    VXT_CHECK(vx_network_max_force(net) < VX_TEST_TOL,
              "restored network is balanced (f_max %.2e)", vx_network_max_force(net));
  }
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* 6. Low noise DeltaLambda/Lambda0 = 0.05: the glassy regime in which
 * spontaneous T1s stop; under pure shear at 0.2 the network yields
 * plastically, each step is still force balanced to the tolerance. */
static void test_glassy(void)
{
  vx_network *net;
  vx_protocol *p;
  vx_protocol_options o;
  vx_observables ob = {.struct_size = sizeof(vx_observables)};
  vx_event_counts c0;
  int i;
  double fmax = 0;
  vx_status r = VX_OK;
  if (vx_network_create_hexagonal(&net, 8, 8, NULL) != VX_OK) return;
  vx_protocol_options_init(&o);
  o.delta_lambda = 0.006;
  o.seed = 5;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol");
  VXT_STATUS(vx_protocol_advance(p, 1.0), VX_OK, "1 tau at low noise, fixed box");
  vx_protocol_counts(p, &c0);
  VXT_CHECK(c0.t1 == 0, "no spontaneous T1 in 1 tau at low noise (%zu)", c0.t1);
  vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, 0.2);
  for (i = 0; i < 300 && r == VX_OK; i++) {
    r = vx_protocol_step(p);
    vx_protocol_observables(p, &ob);
    if (ob.solver.max_force > fmax) fmax = ob.solver.max_force;
  }
  VXT_STATUS(r, VX_OK, "3 tau of pure shear at low noise");
  VXT_CHECK(fmax < VX_TEST_TOL, "every step balanced: worst f_max %.2e", fmax);
  VXT_CHECK(ob.counts.t1 > 0, "plastic T1s under shear: %zu", ob.counts.t1);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* Checkpoint of an overdamped protocol: the dynamics options survive. */
static void test_overdamped_checkpoint(void)
{
  vx_network *net, *net2;
  vx_protocol *p, *q;
  vx_protocol_options o;
  vx_observables a = {.struct_size = sizeof(vx_observables)}, b = a;
  const char *path = "test_failure.ckpt";
  if (vx_network_create_hexagonal(&net, 4, 4, NULL) != VX_OK) return;
  vx_protocol_options_init(&o);
  o.dynamics = VX_DYNAMICS_OVERDAMPED;
  o.friction = 2e-3;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol");
  VXT_STATUS(vx_protocol_advance(p, 0.05), VX_OK, "advance");
  VXT_STATUS(vx_protocol_save(p, path), VX_OK, "save");
  VXT_STATUS(vx_protocol_load(&q, &net2, path), VX_OK, "load");
  VXT_STATUS(vx_protocol_advance(p, 0.05), VX_OK, "advance original");
  VXT_STATUS(vx_protocol_advance(q, 0.05), VX_OK, "advance restored");
  vx_protocol_observables(p, &a);
  vx_protocol_observables(q, &b);
  VXT_CHECK(a.energy == b.energy && a.stress.xx == b.stress.xx,
            "restart is bitwise (W %.17g vs %.17g)", a.energy, b.energy);
  remove(path);
  vx_protocol_destroy(q);
  vx_network_destroy(net2);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

static const vxt_case cases[] = {
    VXT_CASE(test_fire_collapse),
    VXT_CASE(test_bfgs_roundoff),
    VXT_CASE(test_newton_saddle),
    VXT_CASE(test_overdamped_blowup),
    VXT_CASE(test_large_shear_step),
    VXT_CASE(test_glassy),
    VXT_CASE(test_overdamped_checkpoint),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "failure", cases, VXT_NCASES(cases));
}
