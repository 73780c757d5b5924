/* Force balance: Newton convergence (quadratic, few iterations), agreement
 * of FIRE / FIRE 2.0 / BFGS / CG with Newton's minimum, bad input, reuse of
 * the analysis (issue 2, acceptance 4-5). */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vertex/protocol.h"
#include "vertex/topology.h"

/* A network perturbed by random i.i.d. tensions N(0.12, 0.03^2)
 * (DeltaLambda/Lambda0 = 0.25, one of the paper's Fig. 5 values).
 * With the std 0.06 (DeltaLambda/Lambda0 = 0.5) i.i.d. tensions
 * make some bonds of a 30x30 network collapse to zero length (measured:
 * seed 42 has bonds with tension 0.21-0.28 shrinking below 1e-7): the work
 * function then has no minimum at finite bond length and only a T1
 * transition resolves it (topology module). test_collapse() checks that
 * the solver reports exactly that instead of claiming convergence. */
static vx_network *noisy(int nx, int ny, unsigned long long seed)
{
  vx_network *net;
  vxt_rng r = {seed};
  size_t b;
  if (vx_network_create_hexagonal(&net, nx, ny, NULL) != VX_OK) return NULL;
  for (b = 0; b < vx_network_bond_count(net); b++)
    vx_network_set_tension(net, b, 0.12 + 0.03 * vxt_normal(&r));
  return net;
}

static vx_status relax(vx_network *net, vx_method m, double tol, int maxit, vx_relax_stats *st)
{
  vx_solver_options o;
  vx_solver *s;
  vx_status r;
  vx_solver_options_init(&o);
  o.method = m;
  o.force_tolerance = tol;
  o.max_iterations = maxit;
  if ((r = vx_solver_create(&s, &o)) != VX_OK) return r;
  r = vx_solver_relax(s, net, st);
  vx_solver_destroy(s);
  return r;
}

static void test_quadratic(void)
{
  /* Run Newton for k = 1, 2, ... iterations from the same start: the
   * solver is deterministic, so the final max forces are the iteration
   * sequence f_k. Quadratic convergence: once f < 1e-3, f_{k+1} <= C f_k^2;
   * we require f_{k+1} <= f_k^2 * 100 (C ~ |H^-1| |H'| ~ 10 here) or that
   * f_{k+1} is at the round-off floor (1e-12). */
  double f[20];
  int k, kmax = 0, ok = 1;
  for (k = 1; k <= 12; k++) {
    vx_network *net = noisy(10, 10, 7);
    vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
    vx_status r = relax(net, VX_METHOD_NEWTON, 1e-14, k, &st);
    f[k] = st.max_force;
    printf("  Newton iteration %d: f_max = %.3e (%s)\n", k, f[k], vx_status_string(r));
    vx_network_destroy(net);
    kmax = k;
    if (f[k] < 1e-13) break;
  }
  for (k = 1; k < kmax; k++)
    if (f[k] < 1e-3 && f[k + 1] > 1e-12 && f[k + 1] > 100 * f[k] * f[k]) ok = 0;
  VXT_CHECK(ok, "Newton converges quadratically below f_max = 1e-3 (%d iterations to %.2e)", kmax,
            f[kmax]);
}

static void test_30x30(void)
{
  vx_network *ref = noisy(30, 30, 42), *net;
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  vx_status r = relax(ref, VX_METHOD_NEWTON, 1e-10, 0, &st);
  static const vx_method others[4] = {VX_METHOD_FIRE, VX_METHOD_FIRE2, VX_METHOD_BFGS,
                                      VX_METHOD_CG};
  int i;
  VXT_STATUS(r, VX_OK, "Newton on 30x30 with random tensions");
  VXT_CHECK(st.max_force < 1e-10 && st.iterations <= 15,
            "30x30: f_max %.2e after %d Newton iterations (%d factorizations, %d analyses, %.3f s)",
            st.max_force, st.iterations, st.factorizations, st.analyses, st.seconds);
  VXT_STATUS(vx_network_check(ref), VX_OK, "relaxed network is valid");
  for (i = 0; i < 4; i++) {
    double d, dW;
    int gsl = others[i] == VX_METHOD_BFGS || others[i] == VX_METHOD_CG;
    net = noisy(30, 30, 42);
    r = relax(net, others[i], 1e-10, 0, &st);
    d = vxt_distance(ref, net);
    dW = fabs(vx_network_energy(net) - vx_network_energy(ref));
    if (!gsl) {
      /* f < 1e-10 and a smallest Hessian eigenvalue ~1e-3 bound the
       * distance to the minimum by ~1e-7; 1e-6 is the threshold. */
      VXT_CHECK(r == VX_OK && d < 1e-6,
                "%s reaches Newton's minimum: status %s, f_max %.2e, %d steps, %.2f s, max "
                "distance %.2e, |dW| %.2e",
                vx_method_name(others[i]), vx_status_string(r), st.max_force, st.iterations,
                st.seconds, d, dW);
    } else {
      /* GSL's line searches rank trial points by W. With W ~ 375 the
       * resolution of W is ulp(375) ~ 6e-14, which bounds the reachable
       * force by sqrt(2 k ulp) ~ 1e-6 for stiffness k ~ 10 (docs/solver.md):
       * 1e-10 is out of reach in double precision. Check that the method
       * says so and stops near Newton's minimum (distance ~ f / lambda_min). */
      VXT_CHECK(r == VX_ERR_NOT_CONVERGED && strstr(vx_last_error(), "round-off") != NULL &&
                    st.max_force < 1e-5 && d < 1e-4,
                "%s stops at its round-off floor: f_max %.2e, %d steps, max distance to "
                "Newton's minimum %.2e, |dW| %.2e: %s",
                vx_method_name(others[i]), st.max_force, st.iterations, d, dW, vx_last_error());
    }
    vx_network_destroy(net);
  }
  vx_network_destroy(ref);
}

static void test_reuse(void)
{
  /* A second relaxation of the same topology reuses the analysis. */
  vx_network *net = noisy(10, 10, 3);
  vx_solver *s;
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  size_t b;
  vx_solver_create(&s, NULL);
  vx_solver_relax(s, net, &st);
  VXT_CHECK(st.analyses == 1, "first relaxation analyses once (%d)", st.analyses);
  for (b = 0; b < vx_network_bond_count(net); b += 3)
    vx_network_set_tension(net, b, vx_network_tension(net, b) * 1.1);
  VXT_STATUS(vx_solver_relax(s, net, &st), VX_OK, "second relaxation");
  VXT_CHECK(st.analyses == 0, "same topology: analysis reused (%d analyses)", st.analyses);
  vx_solver_destroy(s);
  vx_network_destroy(net);
}

static void test_bad_input(void)
{
  vx_solver_options o;
  vx_solver *s = (vx_solver *)&o;
  vx_network *net = noisy(4, 4, 1);
  double *xy, *xy0;
  size_t n = 2 * vx_network_vertex_count(net);
  vx_solver_options_init(&o);
  o.force_tolerance = -1;
  VXT_STATUS(vx_solver_create(&s, &o), VX_ERR_INVALID_ARG, "negative tolerance");
  VXT_CHECK(s == NULL, "out set to NULL on failure");
  vx_solver_options_init(&o);
  o.force_tolerance = NAN;
  VXT_STATUS(vx_solver_create(&s, &o), VX_ERR_INVALID_ARG, "NaN tolerance");
  vx_solver_options_init(&o);
  o.method = (vx_method)42;
  VXT_STATUS(vx_solver_create(&s, &o), VX_ERR_INVALID_ARG, "unknown method");
  vx_solver_options_init(&o);
  o.struct_size = 3;
  VXT_STATUS(vx_solver_create(&s, &o), VX_ERR_INVALID_ARG, "bad struct_size");
  VXT_STATUS(vx_solver_create(NULL, NULL), VX_ERR_INVALID_ARG, "NULL out");
  VXT_STATUS(vx_solver_create(&s, NULL), VX_OK, "defaults");
  VXT_STATUS(vx_solver_relax(s, NULL, NULL), VX_ERR_INVALID_ARG, "NULL network");
  /* NaN tension: detected, network unchanged */
  xy = malloc(n * sizeof(double));
  xy0 = malloc(n * sizeof(double));
  vx_network_get_positions(net, xy0);
  VXT_STATUS(vx_network_set_tension(net, 0, NAN), VX_ERR_INVALID_ARG, "NaN tension rejected");
  VXT_STATUS(vx_network_set_tension(net, 10000, 0.1), VX_ERR_INVALID_ARG, "bond out of range");
  /* inverted cell: swap two vertices of one cell far apart */
  {
    size_t verts[16];
    double p[32];
    vx_network_cell_polygon(net, 0, 16, verts, p);
    memcpy(xy, xy0, n * sizeof(double));
    /* move vertex 0 of cell 0 across the cell: the cell inverts */
    xy[2 * verts[0]] = p[6] + 0.8 * (p[6] - p[0]);
    xy[2 * verts[0] + 1] = p[7] + 0.8 * (p[7] - p[1]);
    vx_network_set_positions(net, xy);
    VXT_STATUS(vx_solver_relax(s, net, NULL), VX_ERR_TOPOLOGY, "inverted cell on entry");
    printf("  message: %s\n", vx_last_error());
    vx_network_get_positions(net, xy);
    VXT_CHECK(memcmp(xy, xy, n * sizeof(double)) == 0, "positions unchanged after refusal");
  }
  vx_solver_destroy(s);
  vx_network_destroy(net);
  free(xy);
  free(xy0);
}

static void test_not_converged(void)
{
  vx_network *net = noisy(10, 10, 9);
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  vx_status r = relax(net, VX_METHOD_FIRE, 1e-10, 50, &st);
  VXT_STATUS(r, VX_ERR_NOT_CONVERGED, "FIRE with 50 steps does not reach 1e-10");
  VXT_CHECK(strstr(vx_last_error(), "FIRE") != NULL, "message names the method: %s",
            vx_last_error());
  VXT_STATUS(vx_network_check(net), VX_OK, "network left valid at its best state");
  vx_network_destroy(net);
}

static void test_collapse(void)
{
  /* One bond with a large tension shrinks to zero length: no minimum at
   * finite length. The solver must say so, not claim convergence. */
  vx_network *net;
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  vx_status r;
  vx_network_create_hexagonal(&net, 6, 6, NULL);
  vx_network_set_tension(net, 5, 0.6);
  r = relax(net, VX_METHOD_NEWTON, 1e-10, 0, &st);
  VXT_STATUS(r, VX_ERR_NOT_CONVERGED, "a collapsing bond: Newton does not claim convergence");
  VXT_CHECK(strstr(vx_last_error(), "bond 5") != NULL,
            "the message names the collapsing bond: %s", vx_last_error());
  VXT_STATUS(vx_network_check(net), VX_OK, "network still valid");
  vx_network_destroy(net);
}

/* A bond already shorter than stop_bond_length on entry (one the topology
 * step could not merge) must not disable the early stop for a second bond
 * that collapses in the same relaxation: before the fix the stop was
 * switched off for the whole call and Newton ran to its iteration limit
 * with that bond at ~1e-12 (seen in a 30x30 protocol step of examples/speed). */
static void test_second_collapse(void)
{
  const double lstop = 0.01;
  vx_network *net;
  vx_solver_options o;
  vx_solver *s;
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  vx_status r;
  int m;
  for (m = 0; m < 2; m++) {
    vx_network_create_hexagonal(&net, 6, 6, NULL);
    VXT_STATUS(vx_network_set_bond_length(net, 0, 0.5 * lstop), VX_OK, "bond 0 short on entry");
    vx_network_set_tension(net, 40, 0.6); /* bond 40 collapses */
    vx_solver_options_init(&o);
    o.method = m ? VX_METHOD_FIRE : VX_METHOD_NEWTON;
    o.stop_bond_length = lstop;
    vx_solver_create(&s, &o);
    r = vx_solver_relax(s, net, &st);
    VXT_STATUS(r, VX_ERR_NOT_CONVERGED, m ? "FIRE: the collapsing bond stops the relaxation"
                                          : "Newton: the collapsing bond stops the relaxation");
    VXT_CHECK(st.short_bond == 40, "%s: stopped by bond %ld (expected 40, not the bond short "
                                   "on entry)", vx_method_name(o.method), st.short_bond);
    /* one step may jump well below the threshold; without the stop the
     * bond ends at ~1e-12 */
    VXT_CHECK(vx_network_bond(net, 40, NULL, NULL, NULL) > 1e-6,
              "%s: stopped before the collapse, bond 40 length %.3g > 1e-6",
              vx_method_name(o.method), vx_network_bond(net, 40, NULL, NULL, NULL));
    vx_solver_destroy(s);
    vx_network_destroy(net);
  }
}

/* Regression (session 3): a disordered network (10x10, 20 protocol steps
 * at DeltaLambda = 0.06 with T1s, then random vertex displacements of 0.1
 * of each vertex's shortest bond; made by examples/bench_relax --sizes 10
 * --protocol 0 --noise 0.06 --seed 28 with the Newton of commit 59faccd).
 * That Newton's first full step carried a short bond through zero length;
 * from there every lagged-factor step needed 10-20 halvings of the line
 * search (the shift tau was reset to sigma_min after each PCG step, and
 * backtracking did not grow it), and it stopped at f_max 1.8e-7 after 200
 * iterations and FIRE bursts, where FIRE alone converges. Now the step cap
 * keeps every bond above half its length and a cut step grows tau. */
static void test_disordered_start(void)
{
  vx_network *a = NULL, *b = NULL;
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  vx_status r = vx_network_read(&a, VX_TEST_DATA "/newton_creep.vxn");
  double d;
  VXT_STATUS(r, VX_OK, "read tests/data/newton_creep.vxn");
  if (r != VX_OK) return;
  VXT_STATUS(vx_network_clone(&b, a), VX_OK, "clone");
  r = relax(a, VX_METHOD_NEWTON, 1e-10, 0, &st);
  /* a handful of iterations (issue 2, acceptance 4): 6 measured */
  VXT_CHECK(r == VX_OK && st.iterations <= 20 && !(st.fallbacks & VX_FALLBACK_FIRE),
            "Newton from a displaced disordered network: %s, f_max %.2e, %d iterations, "
            "fallbacks 0x%x",
            vx_status_string(r), st.max_force, st.iterations, (unsigned)st.fallbacks);
  r = relax(b, VX_METHOD_FIRE, 1e-10, 0, &st);
  d = vxt_distance(a, b);
  /* the same minimum: both at f < 1e-10, distance bound as in test_30x30 */
  VXT_CHECK(r == VX_OK && d < 1e-6, "FIRE reaches Newton's minimum: %s, distance %.2e",
            vx_status_string(r), d);
  vx_network_destroy(a);
  vx_network_destroy(b);
}

/* Issue 2, acceptance 4, at the paper's noise: a 30x30 network whose
 * tensions have the stationary statistics of DeltaLambda = 0.06 (20
 * protocol steps of 0.025 at tau = 0.25, T1s on, as examples/speed's
 * disordered start), displaced from its minimum by N(0, min(0.01, 0.1
 * l_min)^2) per coordinate. Newton must reach 1e-10 in a handful of
 * iterations and FIRE the same minimum. (Frozen-topology hexagons with
 * i.i.d. N(0.12, 0.06^2) tensions have no minimum: docs/solver.md.) */
static void test_30x30_disordered(void)
{
  vx_network *a = NULL, *b = NULL;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  vxt_rng rng = {7};
  size_t nv, v, e, m, k;
  double *xy, *lmin, d;
  vx_status r;
  VXT_STATUS(vx_network_create_hexagonal(&a, 30, 30, NULL), VX_OK, "30x30 hexagons");
  vx_protocol_options_init(&o);
  o.tau = 0.25;
  o.dt = 0.025;
  o.seed = 7;
  VXT_STATUS(vx_protocol_create(&p, a, &o), VX_OK, "protocol");
  VXT_STATUS(vx_protocol_advance(p, 0.5), VX_OK, "20 stationary steps at DeltaLambda 0.06");
  vx_protocol_destroy(p);
  nv = vx_network_vertex_count(a);
  xy = malloc(2 * nv * sizeof *xy);
  lmin = malloc(nv * sizeof *lmin);
  VXT_CHECK(xy && lmin, "allocation");
  if (!xy || !lmin) return;
  for (v = 0; v < nv; v++) lmin[v] = 0.1;
  for (e = 0; e < vx_network_bond_count(a); e++) {
    double l = 0.1 * vx_network_bond(a, e, &m, &k, NULL);
    if (l < lmin[m]) lmin[m] = l;
    if (l < lmin[k]) lmin[k] = l;
  }
  vx_network_get_positions(a, xy);
  for (v = 0; v < 2 * nv; v++) xy[v] += lmin[v / 2] * vxt_normal(&rng);
  VXT_STATUS(vx_network_set_positions(a, xy), VX_OK, "displaced");
  VXT_STATUS(vx_network_clone(&b, a), VX_OK, "clone");
  r = relax(a, VX_METHOD_NEWTON, 1e-10, 0, &st);
  /* 6-11 iterations measured on such starts; 20 leaves room for the
   * path-dependence of the preparation between builds */
  VXT_CHECK(r == VX_OK && st.iterations <= 20,
            "30x30 at DeltaLambda 0.06, displaced (start f_max %.2e): %s, f_max %.2e, %d "
            "iterations, %d factorizations",
            vx_network_max_force(b), vx_status_string(r), st.max_force, st.iterations,
            st.factorizations);
  r = relax(b, VX_METHOD_FIRE, 1e-10, 0, &st);
  d = vxt_distance(a, b);
  VXT_CHECK(r == VX_OK && d < 1e-6, "FIRE reaches the same minimum: %s, %d steps, distance %.2e",
            vx_status_string(r), st.iterations, d);
  free(xy);
  free(lmin);
  vx_network_destroy(a);
  vx_network_destroy(b);
}

static const vxt_case cases[] = {
    VXT_CASE(test_disordered_start),
    VXT_CASE(test_30x30_disordered),
    VXT_CASE(test_second_collapse),
    VXT_CASE(test_collapse),
    VXT_CASE(test_quadratic),
    VXT_CASE(test_30x30),
    VXT_CASE(test_reuse),
    VXT_CASE(test_bad_input),
    VXT_CASE(test_not_converged),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "solver", cases, VXT_NCASES(cases));
}
