/* Network construction, hexagonal ground state, invariants, accessors,
 * affine maps and bad input (issue 2, acceptance 3 and 5). */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

/* Independent 1-D minimisation of W per regular hexagon of side a,
 * W(a) = K/2 (A - A0)^2 + 3 Lambda a + Gamma/2 (6 a)^2, A = 3 sqrt(3)/2 a^2
 * (each of the six bonds is shared by two cells): Newton's method on
 * dW/da with the second derivative written out here, from a = 0.45, to
 * round-off. (The library brackets and bisects instead.) */
static double hex_W(double a, double K, double A0, double Lam, double Gam)
{
  double A = 1.5 * sqrt(3.0) * a * a;
  return 0.5 * K * (A - A0) * (A - A0) + 3 * Lam * a + 18 * Gam * a * a;
}

static double hex_side(double K, double A0, double Lam, double Gam)
{
  double a = 0.45;
  int i;
  for (i = 0; i < 50; i++) {
    double c = 1.5 * sqrt(3.0), A = c * a * a;
    double d1 = K * (A - A0) * 2 * c * a + 3 * Lam + 36 * Gam * a;
    double d2 = K * (2 * c * a) * (2 * c * a) + K * (A - A0) * 2 * c + 36 * Gam;
    a -= d1 / d2;
  }
  return a;
}

static void test_ground_state(void)
{
  vx_network *net;
  vx_mechanics m;
  vx_tensor s;
  double a, A, W, lx, ly, skew, f;
  size_t c;
  vx_mechanics_init(&m);
  VXT_NEAR(m.K, 1.0, 0, "default K (Table I)");
  VXT_NEAR(m.Lambda0, 0.12, 0, "default Lambda0 (Table I)");
  VXT_NEAR(m.Gamma, 0.04, 0, "default Gamma (Table I)");
  VXT_NEAR(m.Sigma_a, 0.0, 0, "default Sigma_a");
  VXT_STATUS(vx_network_create_hexagonal(&net, 6, 8, &m), VX_OK, "6x8 hexagonal network");
  VXT_CHECK(vx_network_cell_count(net) == 48 && vx_network_vertex_count(net) == 96 &&
                vx_network_bond_count(net) == 144,
            "counts: %zu cells, %zu vertices, %zu bonds", vx_network_cell_count(net),
            vx_network_vertex_count(net), vx_network_bond_count(net));
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants hold");
  /* the minimiser lies between the two roots of dW/da below a(A = A0) */
  a = hex_side(m.K, m.A0, m.Lambda0, m.Gamma);
  A = 1.5 * sqrt(3.0) * a * a;
  W = hex_W(a, m.K, m.A0, m.Lambda0, m.Gamma);
  VXT_NEAR(vx_network_energy(net) / 48, W, 1e-9, "W per cell vs independent 1-D minimisation");
  for (c = 0; c < 48; c++) {
    if (fabs(vx_network_cell_area(net, c) - A) > 1e-9) break;
  }
  VXT_CHECK(c == 48, "every cell area equals the independent ground-state area %.12f", A);
  VXT_NEAR(vx_network_cell_perimeter(net, 0), 6 * a, 1e-9, "perimeter 6 a");
  vx_network_box(net, &lx, &ly, &skew);
  VXT_NEAR(lx, 6 * sqrt(3.0) * a, 1e-9, "Lx = nx sqrt(3) a");
  VXT_NEAR(ly, 8 * 1.5 * a, 1e-9, "Ly = ny 3a/2");
  VXT_NEAR(skew, 0, 0, "no skew");
  /* zero-strain stress: dW/da = 0 makes the isotropic part vanish, the
   * hexagonal symmetry the shear part */
  vx_network_stress(net, &s);
  VXT_NEAR(s.xx, 0, 1e-9, "ground state stress xx");
  VXT_NEAR(s.yy, 0, 1e-9, "ground state stress yy");
  VXT_NEAR(s.xy, 0, 1e-9, "ground state stress xy");
  f = vx_network_max_force(net);
  VXT_CHECK(f < 1e-12, "regular lattice is force balanced (f_max %.2e)", f);
  {
    vx_solver *sv;
    vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
    double *x0 = malloc(2 * 96 * sizeof(double)), *x1 = malloc(2 * 96 * sizeof(double)), d = 0;
    size_t i;
    vx_network_get_positions(net, x0);
    vx_solver_create(&sv, NULL);
    VXT_STATUS(vx_solver_relax(sv, net, &st), VX_OK, "relax the ground state");
    vx_network_get_positions(net, x1);
    for (i = 0; i < 2 * 96; i++) d = fmax(d, fabs(x1[i] - x0[i]));
    VXT_CHECK(d < 1e-12 && st.iterations == 0, "ground state stays put (max move %.2e, %d iterations)",
              d, st.iterations);
    vx_solver_destroy(sv);
    free(x0);
    free(x1);
  }
  vx_network_destroy(net);
  /* Lambda0 = Gamma = 0: W = K/2 (A - A0)^2 alone, whose minimum is every
   * cell at area A0 (degenerate in shape). 0.3.0 refused it as "W decreases
   * without bound" (the stability map's finding 2, docs/reliability.md). */
  m.Lambda0 = 0;
  m.Gamma = 0;
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, &m), VX_OK, "Lambda0 = Gamma = 0 hexagons");
  VXT_NEAR(vx_network_cell_area(net, 5), m.A0, 1e-12, "their cells at A0");
  VXT_NEAR(vx_network_energy(net), 0, 1e-20, "W = 0, the minimum");
  VXT_CHECK(vx_network_max_force(net) < 1e-12, "force balanced (f_max %.2e)",
            vx_network_max_force(net));
  vx_network_destroy(net);
}

static void test_bad_input(void)
{
  vx_network *net = (vx_network *)1;
  vx_mechanics m;
  VXT_STATUS(vx_network_create_hexagonal(&net, 1, 4, NULL), VX_ERR_INVALID_ARG, "nx = 1");
  VXT_CHECK(net == NULL, "out set to NULL on failure");
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 5, NULL), VX_ERR_INVALID_ARG, "odd ny");
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 0, NULL), VX_ERR_INVALID_ARG, "ny = 0");
  VXT_STATUS(vx_network_create_hexagonal(&net, 5000, 4, NULL), VX_ERR_INVALID_ARG, "nx too big");
  VXT_STATUS(vx_network_create_hexagonal(NULL, 4, 4, NULL), VX_ERR_INVALID_ARG, "NULL out");
  vx_mechanics_init(&m);
  m.K = NAN;
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, &m), VX_ERR_INVALID_ARG, "NaN K");
  vx_mechanics_init(&m);
  m.A0 = -1;
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, &m), VX_ERR_INVALID_ARG, "negative A0");
  vx_mechanics_init(&m);
  m.Gamma = -0.1;
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, &m), VX_ERR_INVALID_ARG, "negative Gamma");
  vx_mechanics_init(&m);
  m.Lambda0 = INFINITY;
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, &m), VX_ERR_INVALID_ARG, "infinite Lambda0");
  vx_mechanics_init(&m);
  m.struct_size = 0;
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, &m), VX_ERR_INVALID_ARG, "struct_size 0");
  vx_mechanics_init(&m);
  m.Lambda0 = 2.0; /* tension so large that no hexagon of positive size is stable */
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, &m), VX_ERR_INVALID_ARG,
             "no positive ground state");
  printf("  message: %s\n", vx_last_error());

  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, NULL), VX_OK, "valid network");
  {
    size_t n = 2 * vx_network_vertex_count(net);
    double *xy = malloc(n * sizeof(double)), *xy0 = malloc(n * sizeof(double));
    vx_tensor F = {1, 0, 0, -1}, G = {NAN, 0, 0, 1};
    double e0 = vx_network_energy(net);
    vx_network_get_positions(net, xy0);
    memcpy(xy, xy0, n * sizeof(double));
    xy[3] = NAN;
    VXT_STATUS(vx_network_set_positions(net, xy), VX_ERR_INVALID_ARG, "NaN position rejected");
    VXT_STATUS(vx_network_deform(net, &F), VX_ERR_INVALID_ARG, "det F < 0 rejected");
    VXT_STATUS(vx_network_deform(net, &G), VX_ERR_INVALID_ARG, "NaN in F rejected");
    VXT_STATUS(vx_network_set_cell_mechanics(net, 0, 1, -1, 0.04), VX_ERR_INVALID_ARG,
               "negative per-cell A0 rejected");
    VXT_STATUS(vx_network_set_cell_mechanics(net, 99, 1, 1, 0.04), VX_ERR_INVALID_ARG,
               "cell index out of range");
    vx_network_get_positions(net, xy);
    VXT_CHECK(memcmp(xy, xy0, n * sizeof(double)) == 0 && vx_network_energy(net) == e0,
              "network unchanged after every refused call");
    free(xy);
    free(xy0);
  }
  VXT_CHECK(isnan(vx_network_tension(net, 1000)), "tension out of range is NaN");
  VXT_CHECK(vx_network_cell_id(net, 1000) == -1, "cell id out of range is -1");
  vx_network_destroy(net);
  vx_network_destroy(NULL);
}

static void test_deform_clone(void)
{
  vx_network *net, *c;
  vx_tensor F = {1.0, 0.4, 0.0, 1.0}, h;
  double lx, ly, s, e;
  size_t b;
  vx_network_create_hexagonal(&net, 4, 6, NULL);
  vx_network_box(net, &lx, &ly, &s);
  VXT_STATUS(vx_network_deform(net, &F), VX_OK, "simple shear deform");
  vx_network_box_matrix(net, &h);
  VXT_NEAR(h.xy, 0.4 * ly, 1e-12, "skew = 0.4 Ly after simple shear by 0.4");
  VXT_STATUS(vx_network_check(net), VX_OK, "sheared network valid");
  e = vx_network_energy(net);
  VXT_STATUS(vx_network_clone(&c, net), VX_OK, "clone");
  VXT_CHECK(vx_network_energy(c) == e, "clone has the same energy bitwise");
  for (b = 0; b < vx_network_bond_count(net); b++)
    if (vx_network_bond(net, b, NULL, NULL, NULL) != vx_network_bond(c, b, NULL, NULL, NULL)) break;
  VXT_CHECK(b == vx_network_bond_count(net), "clone has identical bonds");
  vx_network_set_tension(c, 0, 0.5);
  VXT_CHECK(vx_network_tension(net, 0) == 0.12, "clone is deep (original tension unchanged)");
  /* area conservation of an area-preserving map */
  {
    vx_tensor P = {exp(0.3), 0, 0, exp(-0.3)};
    double A0 = 0, A1 = 0;
    size_t k;
    for (k = 0; k < vx_network_cell_count(c); k++) A0 += vx_network_cell_area(c, k);
    vx_network_deform(c, &P);
    for (k = 0; k < vx_network_cell_count(c); k++) A1 += vx_network_cell_area(c, k);
    VXT_NEAR(A1, A0, 1e-12 * A0, "pure shear conserves the total cell area");
  }
  vx_network_destroy(c);
  vx_network_destroy(net);
}

/* The paper's Table I values by name (vertex/common.h), the defaults
 * that use them, and the one table of box modes. */
static void test_table1_and_box_modes(void)
{
  vx_mechanics m;
  VXT_CHECK(VX_TABLE1_K == 1.0 && VX_TABLE1_A0 == 1.0 && VX_TABLE1_GAMMA == 0.04 &&
                VX_TABLE1_LAMBDA0 == 0.12 && VX_TABLE1_DELTA_LAMBDA == 0.06 &&
                VX_TABLE1_SIGMA_A == 0.04 && VX_TABLE1_DT == 0.01 && VX_TABLE1_TAU == 1.0,
            "VX_TABLE1_*: K 1, A0 1, Gamma 0.04, Lambda0 0.12, DeltaLambda 0.06, Sigma_a 0.04, "
            "dt 0.01, tau 1 (paper Table I)");
  vx_mechanics_init(&m);
  VXT_CHECK(m.K == VX_TABLE1_K && m.A0 == VX_TABLE1_A0 && m.Gamma == VX_TABLE1_GAMMA &&
                m.Lambda0 == VX_TABLE1_LAMBDA0 && m.Sigma_a == 0,
            "vx_mechanics_init: the Table I values, no active stress");
  VXT_CHECK(!strcmp(vx_box_mode_name(VX_BOX_FIXED), "fixed") &&
                !strcmp(vx_box_mode_name(VX_BOX_PURE_SHEAR), "pure_shear") &&
                !strcmp(vx_box_mode_name(VX_BOX_SIMPLE_SHEAR), "simple_shear") &&
                vx_box_mode_name((vx_box_mode)3) == NULL &&
                vx_box_mode_name((vx_box_mode)-1) == NULL,
            "box mode names; NULL for a value that is not a box mode");
}

static const vxt_case cases[] = {
    VXT_CASE(test_table1_and_box_modes),
    VXT_CASE(test_ground_state),
    VXT_CASE(test_bad_input),
    VXT_CASE(test_deform_clone),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "network", cases, VXT_NCASES(cases));
}
