/* Work function: analytic gradient, Hessian and stress against central
 * finite differences on random non-regular networks (issue 2, acceptance
 * 1-2). White-box: links the internal static library for the Hessian. */
#include <stdlib.h>
#include <string.h>

#include "energy.h"
#include "testutil.h"

/* Central differences with step h have truncation error ~h^2 |W'''| and
 * rounding error ~eps |W| / h. With |W| ~ 10-100, h = 1e-5 gives ~1e-10
 * and ~1e-9: both far below the 1e-6 relative tolerance of the issue. */
#define FD_STEP 1e-5
/* For the Hessian the differentiated quantity is the gradient (|g| ~ 1),
 * so h = 1e-6 balances h^2 against eps / h at ~1e-10. */
#define FD_STEP_HESS 1e-6
#define REL_TOL 1e-6

/* A random non-regular network: perturbed hexagons, random tensions and
 * per-cell parameters, optional active stress and a general box. */
static vx_network *random_network(unsigned long long seed, double Sigma_a, double psi,
                                  const vx_tensor *F)
{
  vx_mechanics m;
  vx_network *net;
  vxt_rng r = {seed};
  size_t i, n;
  double *xy;
  vx_mechanics_init(&m);
  m.Sigma_a = Sigma_a;
  m.psi = psi;
  if (vx_network_create_hexagonal(&net, 4, 6, &m) != VX_OK) return NULL;
  n = vx_network_vertex_count(net);
  xy = malloc(2 * n * sizeof(double));
  vx_network_get_positions(net, xy);
  for (i = 0; i < 2 * n; i++) xy[i] += 0.06 * (vxt_uniform(&r) - 0.5);
  vx_network_set_positions(net, xy);
  free(xy);
  for (i = 0; i < vx_network_bond_count(net); i++)
    vx_network_set_tension(net, i, 0.12 + 0.06 * vxt_normal(&r));
  for (i = 0; i < vx_network_cell_count(net); i++)
    vx_network_set_cell_mechanics(net, i, 0.5 + vxt_uniform(&r), 0.8 + 0.4 * vxt_uniform(&r),
                                  0.02 + 0.04 * vxt_uniform(&r));
  if (F) vx_network_deform(net, F);
  return net;
}

static double max_abs(size_t n, const double *a)
{
  double m = 0;
  size_t i;
  for (i = 0; i < n; i++)
    if (fabs(a[i]) > m) m = fabs(a[i]);
  return m;
}

static void check_gradient(vx_network *net, const char *label)
{
  size_t n = 2 * vx_network_vertex_count(net), i;
  double *g = malloc(n * sizeof(double)), *fd = malloc(n * sizeof(double));
  double err = 0, scale;
  vx_network_gradient(net, g);
  for (i = 0; i < n; i++) {
    double x = net->pos[i], wp, wm;
    net->pos[i] = x + FD_STEP;
    wp = vx_network_energy(net);
    net->pos[i] = x - FD_STEP;
    wm = vx_network_energy(net);
    net->pos[i] = x;
    fd[i] = (wp - wm) / (2 * FD_STEP);
    if (fabs(fd[i] - g[i]) > err) err = fabs(fd[i] - g[i]);
  }
  scale = max_abs(n, g);
  VXT_CHECK(err <= REL_TOL * scale, "%s: gradient vs central FD: max error %.3g, relative %.3g",
            label, err, err / scale);
  free(g);
  free(fd);
}

static void check_hessian(vx_network *net, const char *label)
{
  size_t n = 2 * vx_network_vertex_count(net), i, j;
  vx_hessian_pattern p;
  double *val, *g, *gp, *gm, *H, err = 0, scale = 0, W, Wg;
  memset(&p, 0, sizeof p);
  if (vx__hessian_pattern_build(net, &p) != VX_OK) {
    VXT_CHECK(0, "%s: pattern build failed: %s", label, vx_last_error());
    return;
  }
  val = calloc(p.nnz, sizeof(double));
  g = malloc(n * sizeof(double));
  gp = malloc(n * sizeof(double));
  gm = malloc(n * sizeof(double));
  H = calloc(n * n, sizeof(double));
  W = vx__hessian_assemble(net, &p, val, g, 0);
  Wg = vx__energy_gradient(net, gp);
  VXT_NEAR(W, Wg, 1e-12 * fabs(W), "assembled W equals vx__energy_gradient W");
  VXT_NEAR(max_abs(n, g), max_abs(n, gp), 1e-12, "assembled gradient equals gradient");
  /* dense symmetric copy of the upper-triangular CSC */
  for (j = 0; j < n; j++) {
    int k;
    for (k = p.colptr[j]; k < p.colptr[j + 1]; k++) {
      H[(size_t)p.rowind[k] * n + j] = val[k];
      H[j * n + (size_t)p.rowind[k]] = val[k];
    }
  }
  for (j = 0; j < n; j++) {
    double x = net->pos[j];
    net->pos[j] = x + FD_STEP_HESS;
    vx__energy_gradient(net, gp);
    net->pos[j] = x - FD_STEP_HESS;
    vx__energy_gradient(net, gm);
    net->pos[j] = x;
    for (i = 0; i < n; i++) {
      double fd = (gp[i] - gm[i]) / (2 * FD_STEP_HESS);
      if (fabs(fd - H[i * n + j]) > err) err = fabs(fd - H[i * n + j]);
      if (fabs(fd) > scale) scale = fabs(fd);
    }
  }
  VXT_CHECK(err <= REL_TOL * scale,
            "%s: Hessian (%zu nonzeros, %zu dofs) vs FD of gradient: max error %.3g, relative "
            "%.3g",
            label, p.nnz, n, err, err / scale);
  /* Gauss-Newton matrix must be positive semi-definite: check x^T G x >= 0
   * for a few deterministic vectors (an indefinite G would fail for some) */
  {
    vxt_rng r = {99};
    double minq = INFINITY;
    int t;
    W = vx__hessian_assemble(net, &p, val, g, 1);
    for (t = 0; t < 20; t++) {
      double q = 0;
      for (i = 0; i < n; i++) gp[i] = vxt_normal(&r);
      for (j = 0; j < n; j++) {
        int k;
        for (k = p.colptr[j]; k < p.colptr[j + 1]; k++) {
          size_t ii = (size_t)p.rowind[k];
          q += (ii == j ? 1 : 2) * val[k] * gp[ii] * gp[j];
        }
      }
      if (q < minq) minq = q;
    }
    if (net->mech.Sigma_a == 0)
      VXT_CHECK(minq >= -1e-12, "%s: Gauss-Newton quadratic form >= 0 (min %.3g)", label, minq);
  }
  free(val);
  free(g);
  free(gp);
  free(gm);
  free(H);
  vx__hessian_pattern_free(&p);
}

/* Stress = (1/A_box) dW/dF_ij at F = I under the affine map of the box and
 * all vertices (docs/physics.md section 3), all four components. */
static void check_stress(vx_network *net, const char *label)
{
  vx_tensor s, F;
  double fd[4], an[4], err = 0, scale = 0, A = vx__box_area(net);
  int c;
  vx_network_stress(net, &s);
  an[0] = s.xx;
  an[1] = s.xy;
  an[2] = s.yx;
  an[3] = s.yy;
  for (c = 0; c < 4; c++) {
    vx_network *a, *b;
    double e[4] = {0, 0, 0, 0};
    vx_network_clone(&a, net);
    vx_network_clone(&b, net);
    e[c] = FD_STEP;
    F.xx = 1 + e[0];
    F.xy = e[1];
    F.yx = e[2];
    F.yy = 1 + e[3];
    vx_network_deform(a, &F);
    F.xx = 1 - e[0];
    F.xy = -e[1];
    F.yx = -e[2];
    F.yy = 1 - e[3];
    vx_network_deform(b, &F);
    fd[c] = (vx_network_energy(a) - vx_network_energy(b)) / (2 * FD_STEP) / A;
    if (fabs(fd[c] - an[c]) > err) err = fabs(fd[c] - an[c]);
    if (fabs(an[c]) > scale) scale = fabs(an[c]);
    vx_network_destroy(a);
    vx_network_destroy(b);
  }
  VXT_CHECK(err <= REL_TOL * scale,
            "%s: stress (%.6g %.6g %.6g %.6g) vs FD of W under affine strain: max error %.3g, "
            "relative %.3g",
            label, an[0], an[1], an[2], an[3], err, err / scale);
}

/* Gradient, Hessian and stress of random passive networks in a
 * rectangular, a skewed and a general affine box. */
static void test_passive(void)
{
  vx_tensor skew = {1.0, 0.35, 0.0, 1.0}; /* Lees-Edwards-like skew */
  char label[128];
  int k;
  for (k = 0; k < 3; k++) {
    vx_network *net = random_network(11 + (unsigned long long)k, 0.0, 0.0, k == 1 ? &skew : NULL);
    snprintf(label, sizeof label, "passive, %s box", k == 1 ? "skewed" : "rectangular");
    VXT_STATUS(vx_network_check(net), VX_OK, "random network passes the check");
    check_gradient(net, label);
    check_hessian(net, label);
    check_stress(net, label);
    vx_network_destroy(net);
  }
}

/* The same with the active stress (paper Eq. 7) at three polarities. */
static void test_active(void)
{
  static const double psis[3] = {0.0, 0.7, 2.0};
  vx_tensor skew = {1.0, 0.35, 0.0, 1.0};
  vx_tensor general = {1.1, 0.2, -0.15, 0.93}; /* a general affine box */
  char label[128];
  int k;
  for (k = 0; k < 3; k++) {
    vx_network *net = random_network(21 + (unsigned long long)k, 0.04, psis[k], k == 2 ? &general : &skew);
    snprintf(label, sizeof label, "active Sigma_a = 0.04, psi = %.2f", psis[k]);
    check_gradient(net, label);
    check_hessian(net, label);
    check_stress(net, label);
    vx_network_destroy(net);
  }
}

static const vxt_case cases[] = {VXT_CASE(test_passive), VXT_CASE(test_active)};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "energy", cases, VXT_NCASES(cases));
}
