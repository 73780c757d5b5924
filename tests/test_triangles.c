/* Triangulation analyser (issue 5; docs/triangles.md sections 11
 * and 12; paper Sec. III A-B, App. B): single-triangle reference values
 * and invariances, periodic tiling, whole-box identities (V~ = box shear,
 * V~ = 0 in a fixed box at every step, with T1s), closure, affine
 * deformation, rigid rotation, isotropic growth, T1 at zero length in the
 * subcellular triangulation, recorded frames, the protocol attachment
 * (incl. a retried step), covariance, error handling. White-box where it
 * needs the network's arrays. Tolerances are explained where they are set. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "network_internal.h"
#include "protocol_internal.h"
#include "testutil.h"
#include "vertex/protocol.h"
#include "vertex/topology.h"
#include "vertex/triangulation.h"

/* Reference values of docs/triangles.md section 11 are printed to 6 decimals. */
#define TOL_REF 1e-6
/* Identities that hold up to rounding of sums over ~10^4 triangles of
 * O(1) terms, accumulated over <= 10^3 updates. */
#define TOL_EXACT 1e-12

#define PI 3.14159265358979323846

static const vx_triangulation kinds[2] = {VX_TRIANGULATION_DUAL, VX_TRIANGULATION_SUBCELLULAR};
static const char *kind_name(vx_triangulation k)
{
  return k == VX_TRIANGULATION_DUAL ? "dual" : "subcellular";
}

/* ---------------------------------------------------------------------- */
/* Helpers                                                                 */

static double uniform_cb(void *ctx) { return vxt_uniform((vxt_rng *)ctx); }

static vx_status relax(vx_network *net)
{
  vx_solver_options o;
  vx_solver *s;
  vx_status r;
  vx_relax_stats st = {.struct_size = sizeof(vx_relax_stats)};
  vx_solver_options_init(&o);
  if ((r = vx_solver_create(&s, &o)) != VX_OK) return r;
  r = vx_solver_relax(s, net, &st);
  vx_solver_destroy(s);
  return r;
}

/* Hexagonal network with i.i.d. tensions N(0.12, sd^2), relaxed: a
 * disordered packing (sd = 0.03 keeps every bond finite, test_solver.c). */
static vx_network *disordered(int nx, int ny, double sd, unsigned long long seed)
{
  vx_network *net;
  vxt_rng r = {seed};
  size_t b;
  if (vx_network_create_hexagonal(&net, nx, ny, NULL) != VX_OK) return NULL;
  for (b = 0; b < vx_network_bond_count(net); b++)
    vx_network_set_tension(net, b, 0.12 + sd * vxt_normal(&r));
  if (relax(net) != VX_OK) {
    vx_network_destroy(net);
    return NULL;
  }
  return net;
}

static double nrm(vx_nematic n) { return sqrt(n.xx * n.xx + n.xy * n.xy); }

/* symtl and rotang of log(G) for a 2x2 G (docs/triangles.md section 7c closed form). */
static void log_parts(const double G[4], double *sxx, double *sxy, double *rot)
{
  double det = G[0] * G[3] - G[1] * G[2], lam = sqrt(det), tau = 0.5 * (G[0] + G[3]) / lam, f;
  if (tau > 1) {
    double mu = acosh(tau);
    f = mu / sinh(mu);
  } else if (tau < 1) {
    double mu = acos(tau);
    f = mu / sin(mu);
  } else {
    f = 1;
  }
  *sxx = f / lam * 0.5 * (G[0] - G[3]);
  *sxy = f / lam * 0.5 * (G[1] + G[2]);
  *rot = f / lam * 0.5 * (G[2] - G[1]);
}

/* G = h1 h0^-1 */
static void box_change(const double h0[4], const double h1[4], double G[4])
{
  double d = h0[0] * h0[3] - h0[1] * h0[2];
  double i0[4] = {h0[3] / d, -h0[1] / d, -h0[2] / d, h0[0] / d};
  G[0] = h1[0] * i0[0] + h1[1] * i0[2];
  G[1] = h1[0] * i0[1] + h1[1] * i0[3];
  G[2] = h1[2] * i0[0] + h1[3] * i0[2];
  G[3] = h1[2] * i0[1] + h1[3] * i0[3];
}

static vx_analyser *make(vx_triangulation k, const vx_network *net, vx_integration scheme,
                         int substeps)
{
  vx_analyser_options o;
  vx_analyser *a = NULL;
  vx_analyser_options_init(&o);
  o.integration = scheme;
  o.substeps = substeps;
  o.frame_substeps = substeps;
  VXT_STATUS(vx_analyser_create_with_options(&a, k, net, &o), VX_OK, "create analyser");
  return a;
}

static vx_shear_decomposition cum(const vx_analyser *a)
{
  vx_shear_decomposition d = {.struct_size = sizeof(vx_shear_decomposition)};
  vx_analyser_cumulative(a, &d);
  return d;
}

/* Sum of the triangle areas of the analyser's current state. */
static double tri_area_sum(const vx_analyser *a)
{
  size_t i, n = vx_analyser_triangle_count(a);
  double s = 0;
  vx_triangle t;
  for (i = 0; i < n; i++) {
    vx_analyser_triangle(a, i, &t);
    s += t.area;
  }
  return s;
}

/* One round of vx_topology_apply; returns 1 if anything changed and the
 * class of the round (extrusion if the round extruded a cell, else T1). */
static int topo_round(vx_network *net, const vx_topology_options *to, vxt_rng *r, double t,
                      vx_rearrangement *cls)
{
  int changed = 0;
  size_t n0 = vx_network_event_count(net), i;
  vx_status st = vx_topology_apply(net, to, uniform_cb, r, t, NULL, &changed);
  VXT_STATUS(st, VX_OK, "vx_topology_apply");
  *cls = VX_REARRANGEMENT_T1;
  for (i = n0; i < vx_network_event_count(net); i++) {
    vx_event ev;
    vx_network_event(net, i, &ev);
    if (ev.type == VX_EVENT_EXTRUSION) *cls = VX_REARRANGEMENT_EXTRUSION;
  }
  return changed;
}

/* ---------------------------------------------------------------------- */
/* 1. Single triangle (docs/triangles.md section 11, 12.1)                             */

static void test_single_triangle(void)
{
  double A, th, th2, A2;
  vx_nematic q, q2;
  {
    /* (0,0),(1.3,0.2),(0.1,0.6): A = 0.38, theta = -2.199455,
     * |q~| = 0.436248, 2phi = -0.123401, q~ = (0.432931, -0.053697) */
    const double c[6] = {0, 0, 1.3, 0.2, 0.1, 0.6};
    VXT_STATUS(vx_triangle_shape(c, &A, &q, &th), VX_OK, "shape of the reference triangle");
    VXT_NEAR(A, 0.38, TOL_REF, "reference triangle: area");
    VXT_NEAR(th, -2.199455, TOL_REF, "reference triangle: theta");
    VXT_NEAR(q.xx, 0.432931, TOL_REF, "reference triangle: q~xx");
    VXT_NEAR(q.xy, -0.053697, TOL_REF, "reference triangle: q~xy");
    VXT_NEAR(nrm(q), 0.436248, TOL_REF, "reference triangle: |q~|");
    VXT_NEAR(atan2(q.xy, q.xx), -0.123401, TOL_REF, "reference triangle: 2 phi");
    {
      /* S = e^s exp(q~) R(theta) must be [[-0.531885, 0.789644],
       * [-0.303934, -0.263215]] (the decomposition of 3.2) */
      double n = nrm(q), es = sqrt(A), ch = cosh(n), sh = sinh(n), c2 = q.xx / n, s2 = q.xy / n;
      double Ex[4] = {ch + sh * c2, sh * s2, sh * s2, ch - sh * c2};
      double R[4] = {cos(th), -sin(th), sin(th), cos(th)};
      double S[4];
      S[0] = es * (Ex[0] * R[0] + Ex[1] * R[2]);
      S[1] = es * (Ex[0] * R[1] + Ex[1] * R[3]);
      S[2] = es * (Ex[2] * R[0] + Ex[3] * R[2]);
      S[3] = es * (Ex[2] * R[1] + Ex[3] * R[3]);
      VXT_NEAR(S[0], -0.531885, TOL_REF, "S_xx from e^s exp(q~) R(theta)");
      VXT_NEAR(S[1], 0.789644, TOL_REF, "S_xy");
      VXT_NEAR(S[2], -0.303934, TOL_REF, "S_yx");
      VXT_NEAR(S[3], -0.263215, TOL_REF, "S_yy");
    }
    {
      /* cyclic relabelling and translation change neither A nor q~ (12.1);
       * theta shifts by the reference's 2 pi / 3 rotation symmetry */
      const double c1[6] = {1.3 + 5, 0.2 - 2, 0.1 + 5, 0.6 - 2, 5, -2};
      VXT_STATUS(vx_triangle_shape(c1, &A2, &q2, &th2), VX_OK, "relabelled");
      VXT_NEAR(A2, A, 1e-14, "relabelled: area");
      VXT_NEAR(q2.xx, q.xx, 1e-14, "relabelled: q~xx");
      VXT_NEAR(q2.xy, q.xy, 1e-14, "relabelled: q~xy");
      VXT_NEAR(cos(3 * (th2 - th)), 1, 1e-14, "relabelled: theta shifts by a multiple of 2pi/3");
    }
    {
      /* scale invariance (3.3): q~ and theta unchanged, area * lambda^2 */
      const double l = 3.7, c1[6] = {0, 0, 1.3 * l, 0.2 * l, 0.1 * l, 0.6 * l};
      vx_triangle_shape(c1, &A2, &q2, &th2);
      VXT_NEAR(A2, A * l * l, 1e-13, "scaled: area");
      VXT_NEAR(q2.xx, q.xx, 1e-14, "scaled: q~xx");
      VXT_NEAR(q2.xy, q.xy, 1e-14, "scaled: q~xy");
      VXT_NEAR(th2, th, 1e-14, "scaled: theta");
    }
    {
      /* rotation by alpha: dtheta = alpha, d(2phi) = 2 alpha, d|q~| = 0 */
      double al = 0.7, ca = cos(al), sa = sin(al), c1[6];
      int i;
      for (i = 0; i < 3; i++) {
        c1[2 * i] = ca * c[2 * i] - sa * c[2 * i + 1];
        c1[2 * i + 1] = sa * c[2 * i] + ca * c[2 * i + 1];
      }
      vx_triangle_shape(c1, &A2, &q2, &th2);
      VXT_NEAR(atan2(sin(th2 - th - al), cos(th2 - th - al)), 0, 1e-14, "rotated: dtheta = alpha");
      {
        double d2 = atan2(q2.xy, q2.xx) - atan2(q.xy, q.xx) - 2 * al;
        VXT_NEAR(atan2(sin(d2), cos(d2)), 0, 1e-14, "rotated: d(2 phi) = 2 alpha");
      }
      VXT_NEAR(nrm(q2), nrm(q), 1e-14, "rotated: |q~| unchanged");
      VXT_NEAR(A2, A, 1e-14, "rotated: area unchanged");
    }
  }
  {
    /* equilateral: q~ = 0, theta = -5 pi / 6 */
    const double c[6] = {0, 0, 1, 0, 0.5, 0.8660254037844386};
    vx_triangle_shape(c, &A, &q, &th);
    VXT_NEAR(nrm(q), 0, 1e-15, "equilateral: q~ = 0");
    VXT_NEAR(th, -5 * PI / 6, 1e-14, "equilateral: theta = -5 pi / 6");
  }
  {
    const double c[6] = {0, 0, 2, 0, 1, 0.5};
    vx_triangle_shape(c, &A, &q, &th);
    VXT_NEAR(A, 0.5, 1e-15, "(0,0),(2,0),(1,0.5): area");
    VXT_NEAR(q.xx, 0.621227, TOL_REF, "(0,0),(2,0),(1,0.5): q~xx");
    VXT_NEAR(q.xy, 0, 1e-15, "(0,0),(2,0),(1,0.5): q~xy");
  }
  {
    /* stretch of an equilateral by diag(lambda, 1/lambda): q~ = (ln lambda, 0),
     * also for a tiny anisotropy (the series branch) */
    const double lams[3] = {1.8, 1 + 1e-9, 1.0 / 3};
    int i;
    for (i = 0; i < 3; i++) {
      double l = lams[i], c[6] = {0, 0, l, 0, 0.5 * l, 0.8660254037844386 / l};
      vx_triangle_shape(c, &A, &q, &th);
      VXT_NEAR(q.xx, log(l), 1e-14, "stretched equilateral: q~xx = ln lambda");
      VXT_NEAR(q.xy, 0, 1e-14, "stretched equilateral: q~xy = 0");
    }
  }
  {
    /* a sliver: |q~| ~ ln(1/A)/2 stays finite and accurate; A q~ -> 0 */
    const double c[6] = {0, 0, 1, 0, 0.5, 1e-10};
    vx_triangle_shape(c, &A, &q, &th);
    VXT_CHECK(isfinite(q.xx) && q.xx > 10 && A * nrm(q) < 1e-8,
              "sliver: q~xx = %g finite, A |q~| = %g -> 0", q.xx, A * nrm(q));
  }
  {
    const double cw[6] = {0, 0, 0.1, 0.6, 1.3, 0.2}, bad[6] = {0, 0, NAN, 0, 1, 1};
    VXT_STATUS(vx_triangle_shape(cw, &A, &q, &th), VX_ERR_NUMERIC, "clockwise triangle");
    VXT_CHECK(A < 0 && q.xx == 0 && q.xy == 0, "clockwise: signed area %g, q~ = 0", A);
    VXT_STATUS(vx_triangle_shape(bad, &A, &q, &th), VX_ERR_INVALID_ARG, "NaN corner");
    VXT_STATUS(vx_triangle_shape(NULL, &A, &q, &th), VX_ERR_INVALID_ARG, "NULL corners");
  }
}

/* ---------------------------------------------------------------------- */
/* 2. Triangulations of a network: counts, tiling, ids, mean elongation   */

static void test_tiling(void)
{
  vx_network *hex, *net;
  int k;
  VXT_STATUS(vx_network_create_hexagonal(&hex, 6, 4, NULL), VX_OK, "hexagonal 6x4");
  net = disordered(6, 6, 0.03, 7);
  VXT_CHECK(net != NULL, "disordered 6x6 network relaxed");
  if (!net) return;
  for (k = 0; k < 2; k++) {
    vx_analyser *a = make(kinds[k], hex, VX_INTEGRATION_GAUSS, 1), *b;
    size_t n = vx_analyser_triangle_count(a), i, nc = vx_network_cell_count(hex);
    double lx, ly, sk, qmax = 0;
    vx_nematic Q;
    vx_triangle t;
    vx_analyser_stats s = {.struct_size = sizeof(vx_analyser_stats)};
    vx_network_box(hex, &lx, &ly, &sk);
    /* dual: one triangle per vertex = 2 per cell (Euler on the torus);
     * subcellular: one per cell side = 6 per hexagon */
    VXT_CHECK(n == (kinds[k] == VX_TRIANGULATION_DUAL ? 2 * nc : 6 * nc),
              "%s: %zu triangles for %zu hexagons", kind_name(kinds[k]), n, nc);
    VXT_NEAR(tri_area_sum(a), lx * ly, 1e-11, "hexagonal: triangle areas tile the box");
    /* every triangle of a regular hexagonal lattice is equilateral */
    for (i = 0; i < n; i++) {
      vx_analyser_triangle(a, i, &t);
      if (nrm(t.q) > qmax) qmax = nrm(t.q);
    }
    VXT_NEAR(qmax, 0, 1e-12, "hexagonal: every triangle equilateral, q~ = 0");
    vx_analyser_triangle(a, 0, &t);
    if (kinds[k] == VX_TRIANGULATION_DUAL)
      VXT_CHECK(t.corner_id[0] >= 0 && t.corner_id[1] >= 0 && t.corner_id[2] >= 0 &&
                    t.corner_id[0] != t.corner_id[1] && t.owner >= 0,
                "dual triangle 0: vertex %ld, cells %ld %ld %ld", t.owner, t.corner_id[0],
                t.corner_id[1], t.corner_id[2]);
    else
      VXT_CHECK(t.corner_id[0] == -1 && t.corner_id[1] >= 0 && t.corner_id[2] >= 0 &&
                    t.owner == vx_network_cell_id(hex, 0),
                "subcellular triangle 0: cell %ld, vertices %ld %ld", t.owner, t.corner_id[1],
                t.corner_id[2]);
    VXT_STATUS(vx_analyser_triangle(a, n, &t), VX_ERR_INVALID_ARG, "triangle index out of range");
    vx_analyser_statistics(a, &s);
    VXT_CHECK(s.triangles == n && s.inverted == 0, "statistics: %zu triangles, %zu inverted",
              s.triangles, s.inverted);
    {
      /* an affine stretch diag(l, 1/l) of equilateral triangles gives
       * Q = (ln l, 0) exactly, in both triangulations */
      vx_network *st;
      vx_tensor F = {1.3, 0, 0, 1 / 1.3};
      vx_network_clone(&st, hex);
      vx_network_deform(st, &F);
      VXT_STATUS(vx_analyser_mean_elongation(a, st, &Q), VX_OK, "mean elongation of a stretch");
      VXT_NEAR(Q.xx, log(1.3), 1e-13, "stretched hexagons: Qxx = ln 1.3");
      VXT_NEAR(Q.xy, 0, 1e-13, "stretched hexagons: Qxy = 0");
      vx_network_destroy(st);
    }
    /* mean_elongation does not touch the state */
    VXT_NEAR(nrm(cum(a).mean_elongation), 0, 1e-13, "state unchanged by mean_elongation");
    vx_analyser_destroy(a);

    b = make(kinds[k], net, VX_INTEGRATION_GAUSS, 1);
    vx_network_box(net, &lx, &ly, &sk);
    VXT_NEAR(tri_area_sum(b), lx * ly, 1e-10, "disordered: triangle areas tile the box");
    {
      /* the per-triangle mean reproduces the analyser's Q */
      double w = 0, qx = 0, qy = 0;
      vx_shear_decomposition d = cum(b);
      for (i = 0; i < vx_analyser_triangle_count(b); i++) {
        vx_analyser_triangle(b, i, &t);
        w += t.area;
        if (t.area > 0) {
          qx += t.area * t.q.xx;
          qy += t.area * t.q.xy;
        }
      }
      VXT_NEAR(qx / w, d.mean_elongation.xx, 1e-14, "Q = sum A q~ / sum A (xx)");
      VXT_NEAR(qy / w, d.mean_elongation.xy, 1e-14, "Q = sum A q~ / sum A (xy)");
      VXT_NEAR(d.mean_area, lx * ly / vx_analyser_triangle_count(b), 1e-12,
               "mean triangle area = box area / count");
      VXT_CHECK(nrm(d.mean_elongation) > 1e-5 && nrm(d.mean_elongation) < 0.3,
                "%s: disordered packing has a small mean elongation |Q| = %g",
                kind_name(kinds[k]), nrm(d.mean_elongation));
    }
    {
      /* corners: corner 1 - corner 0 and corner 2 - corner 0 reproduce
       * the triangle; the dual corner 0 is a cell centroid */
      vx_analyser_triangle(b, 3, &t);
      double ar;
      vx_triangle_shape(t.corners, &ar, NULL, NULL);
      VXT_NEAR(ar, t.area, 1e-14, "corners reproduce the area");
    }
    vx_analyser_destroy(b);
  }
  vx_network_destroy(hex);
  vx_network_destroy(net);
}

/* ---------------------------------------------------------------------- */
/* A hand-made protocol: OU tensions, box step, force balance, T1s; every
 * analyser is fed continuous motion after each relaxation and a T1 jump
 * after each topology round (what the protocol does, without it).        */

typedef struct {
  double dt, rate, sigma; /* step, box rate, tension noise DeltaLambda */
  vx_box_mode mode;
  int topology;
  unsigned long long seed;
  /* filled */
  double max_step_dev;    /* max over steps of |V~ step - symtl log(box step)| */
  double sum_abs_resid;   /* sum over steps of |residual increment| */
  double sum_abs_total;   /* sum over steps of |V~ increment| */
  size_t t1;              /* topology rounds that changed something */
  double box_sxx, box_sxy, box_rot; /* cumulative symtl/rotang log(box steps) */
  /* optional: called with the network after every `every` steps */
  void (*frame)(void *ctx, const vx_network *net, double t);
  void *frame_ctx;
  int every;
} run_spec;

static void run_by_hand(vx_network *net, vx_analyser **an, int na, int nsteps, run_spec *rs) /* na <= 8 */
{
  vxt_rng r = {rs->seed};
  vx_topology_options to;
  vx_solver *solver;
  vx_solver_options so;
  vx_relax_stats rst = {.struct_size = sizeof(vx_relax_stats)};
  double a = exp(-rs->dt), b = rs->sigma * sqrt(1 - a * a), t = 0;
  vx_shear_decomposition prev[8];
  int step, i;
  vx_topology_options_init(&to);
  to.constant_cell_number = 0; /* T1s and (rare) extrusions, no divisions */
  to.delta_lambda = rs->sigma;
  rs->max_step_dev = rs->sum_abs_resid = rs->sum_abs_total = 0;
  rs->box_sxx = rs->box_sxy = rs->box_rot = 0;
  rs->t1 = 0;
  vx_solver_options_init(&so);
  /* as the protocol does: a collapsing bond stops the relaxation for the
   * topology step instead of costing FIRE fallbacks */
  if (rs->topology) so.stop_bond_length = to.l_t1;
  VXT_STATUS(vx_solver_create(&solver, &so), VX_OK, "solver");
  for (i = 0; i < na; i++) prev[i] = cum(an[i]);
  for (step = 0; step < nsteps; step++) {
    size_t bnd;
    double h0[4], G[4], sxx, sxy, rot;
    vx_tensor F = {1, 0, 0, 1};
    vx_status st;
    int round;
    for (bnd = 0; bnd < vx_network_bond_count(net); bnd++) {
      double l = vx_network_tension(net, bnd);
      vx_network_set_tension(net, bnd, 0.12 + (l - 0.12) * a + b * vxt_normal(&r));
    }
    memcpy(h0, net->h, sizeof h0);
    if (rs->mode == VX_BOX_PURE_SHEAR) {
      F.xx = exp(rs->rate * rs->dt);
      F.yy = exp(-rs->rate * rs->dt);
    } else if (rs->mode == VX_BOX_SIMPLE_SHEAR) {
      F.xy = 2 * rs->rate * rs->dt;
    }
    if (rs->mode != VX_BOX_FIXED) VXT_STATUS(vx_network_deform(net, &F), VX_OK, "box step");
    box_change(h0, net->h, G);
    log_parts(G, &sxx, &sxy, &rot);
    rs->box_sxx += sxx;
    rs->box_sxy += sxy;
    rs->box_rot += rot;
    t += rs->dt;
    st = vx_solver_relax(solver, net, &rst);
    if (st != VX_OK && !(st == VX_ERR_NOT_CONVERGED && rs->topology))
      VXT_STATUS(st, VX_OK, "relaxation");
    for (i = 0; i < na; i++) VXT_STATUS(vx_analyser_advance(an[i], net, t), VX_OK, "advance");
    for (round = 0; rs->topology && round < 20; round++) {
      vx_rearrangement cls;
      if (!topo_round(net, &to, &r, t, &cls)) break;
      rs->t1++;
      for (i = 0; i < na; i++)
        VXT_STATUS(vx_analyser_rearrange(an[i], net, cls), VX_OK, "rearrange");
      st = vx_solver_relax(solver, net, &rst);
      for (i = 0; i < na; i++) VXT_STATUS(vx_analyser_advance(an[i], net, t), VX_OK, "advance");
    }
    for (i = 0; i < na; i++) {
      vx_shear_decomposition d = cum(an[i]);
      double dvx = d.total.xx - prev[i].total.xx - sxx, dvy = d.total.xy - prev[i].total.xy - sxy;
      double dev = sqrt(dvx * dvx + dvy * dvy);
      double rx = d.residual.xx - prev[i].residual.xx, ry = d.residual.xy - prev[i].residual.xy;
      double tx = d.total.xx - prev[i].total.xx, ty = d.total.xy - prev[i].total.xy;
      if (dev > rs->max_step_dev) rs->max_step_dev = dev;
      rs->sum_abs_resid += sqrt(rx * rx + ry * ry);
      rs->sum_abs_total += sqrt(tx * tx + ty * ty);
      prev[i] = d;
    }
    if (rs->frame && (step + 1) % rs->every == 0) rs->frame(rs->frame_ctx, net, t);
  }
  vx_solver_destroy(solver);
}

/* ---------------------------------------------------------------------- */
/* 3. Whole periodic box: V~ = box shear at every step (docs/triangles.md section 5,
 *    12.4): 0 in a fixed box with T1s, symtl log(h1 h0^-1) otherwise.    */

static void test_whole_box(void)
{
  const vx_box_mode modes[3] = {VX_BOX_FIXED, VX_BOX_PURE_SHEAR, VX_BOX_SIMPLE_SHEAR};
  int m, k;
  for (m = 0; m < 3; m++) {
    vx_network *net = disordered(8, 8, 0.03, 11 + m);
    vx_analyser *an[2];
    run_spec rs;
    if (!net) {
      VXT_CHECK(0, "network");
      return;
    }
    for (k = 0; k < 2; k++) an[k] = make(kinds[k], net, VX_INTEGRATION_GAUSS, 1);
    memset(&rs, 0, sizeof rs);
    rs.dt = 0.01;
    rs.rate = 0.2;
    rs.sigma = 0.06; /* DeltaLambda / Lambda0 = 0.5: T1s are frequent */
    rs.mode = modes[m];
    rs.topology = 1;
    rs.seed = 100 + m;
    run_by_hand(net, an, 2, 300, &rs);
    VXT_CHECK(rs.t1 > 0, "box mode %d: %zu topology rounds with T1s in 3 tau", m, rs.t1);
    /* each step's V~ against the exact box shear of that step: rounding of
     * the area-weighted sums only (the Gauss error of the box integral
     * ∫ dh h^-1 is ~(rate dt)^5, far below) */
    VXT_CHECK(rs.max_step_dev < TOL_EXACT,
              "box mode %d: max_step |V~ - symtl log(h1 h0^-1)| = %.2e at every step (both "
              "triangulations)",
              m, rs.max_step_dev);
    for (k = 0; k < 2; k++) {
      vx_shear_decomposition d = cum(an[k]);
      VXT_NEAR(d.total.xx, rs.box_sxx, TOL_EXACT, "cumulative V~xx = box");
      VXT_NEAR(d.total.xy, rs.box_sxy, TOL_EXACT, "cumulative V~xy = box");
      VXT_NEAR(tri_area_sum(an[k]), net->h[0] * net->h[3] - net->h[1] * net->h[2], 1e-9,
               "triangles tile the box after T1s");
      if (m == VX_BOX_SIMPLE_SHEAR) {
        /* simple shear gamma = 2 v0 t: V~xy = gamma/2, rotation -gamma/2 (12.13) */
        VXT_NEAR(d.total.xy, 0.2 * 3.0, 1e-9, "simple shear: V~xy = v0 t");
        VXT_NEAR(d.rotation, rs.box_rot, 1e-9, "simple shear: rotation = -v0 t");
      }
      if (m == VX_BOX_PURE_SHEAR) VXT_NEAR(d.total.xx, 0.2 * 3.0, 1e-9, "pure shear: V~xx = V0 t");
      vx_analyser_destroy(an[k]);
    }
    vx_network_destroy(net);
  }
}

/* ---------------------------------------------------------------------- */
/* 4. Closure over a 10 tau noisy pure-shear run with T1s (acceptance 3)   */

static void test_closure(void)
{
  vx_network *net = disordered(10, 10, 0.03, 5);
  vx_analyser *an[6];
  run_spec rs;
  int k, nv = 0;
  /* the default (2-point Gauss), 1-point Gauss, and the first-order scheme
   * for comparison (docs/triangles.md: why Gauss is the default) */
  struct { vx_integration s; int pts, sub; } var[3] = {
      {VX_INTEGRATION_GAUSS, 2, 1}, {VX_INTEGRATION_GAUSS, 1, 1},
      {VX_INTEGRATION_FIRST_ORDER, 1, 1}};
  if (!net) return;
  for (k = 0; k < 6; k++) {
    vx_analyser_options o;
    vx_analyser_options_init(&o);
    o.integration = var[k / 2].s;
    o.gauss_points = var[k / 2].pts;
    o.substeps = var[k / 2].sub;
    vx_analyser_create_with_options(&an[k], kinds[k % 2], net, &o);
    nv++;
  }
  memset(&rs, 0, sizeof rs);
  rs.dt = 0.01;
  rs.rate = 0.2;
  rs.sigma = 0.06;
  rs.mode = VX_BOX_PURE_SHEAR;
  rs.topology = 1;
  rs.seed = 77;
  run_by_hand(net, an, nv, 1000, &rs);
  for (k = 0; k < nv; k++) {
    vx_shear_decomposition d = cum(an[k]);
    printf("# closure %s scheme %d pts %d sub %d: |V~| = %.6f |residual| = %.3e rel %.3e; "
           "T = (%.5f %.5f) D = (%.5f %.5f) DQ = (%.5f %.5f) T+D = (%.5f %.5f)\n",
           kind_name(kinds[k % 2]), var[k / 2].s, var[k / 2].pts, var[k / 2].sub, nrm(d.total),
           nrm(d.residual), nrm(d.residual) / nrm(d.total), d.t1.xx, d.t1.xy, d.correlation.xx,
           d.correlation.xy, d.elongation.xx, d.elongation.xy, d.t1.xx + d.correlation.xx,
           d.t1.xy + d.correlation.xy);
    /* acceptance 3 of the analyser: the summed residual of the Gauss
     * schemes stays below 1e-3 |V~| over 10 tau (it is quadrature error
     * of O(dt^2) per step plus rounding; measured ~1e-5) */
    if (var[k / 2].s == VX_INTEGRATION_GAUSS)
      VXT_CHECK(nrm(d.residual) < 1e-3 * nrm(d.total),
                "closure %s, Gauss %d points: residual %.2e < 1e-3 |V~| = %.2e",
                kind_name(kinds[k % 2]), var[k / 2].pts, nrm(d.residual), 1e-3 * nrm(d.total));
  }
  /* the imposed shear: V~xx = V0 t exactly (whole-box identity) */
  VXT_NEAR(cum(an[0]).total.xx, 0.2 * 10.0, 1e-9, "closure run: V~xx = V0 t (dual)");
  VXT_NEAR(cum(an[1]).total.xx, 0.2 * 10.0, 1e-9, "closure run: V~xx = V0 t (subcellular)");
  printf("# closure: %zu topology rounds\n", rs.t1);
  for (k = 0; k < nv; k++) vx_analyser_destroy(an[k]);
  vx_network_destroy(net);
}

/* ---------------------------------------------------------------------- */
/* 5. Affine deformation, rigid rotation, isotropic growth (12.7-12.9)     */

/* Apply F to a copy of net and feed it to a (continuous update). */
static vx_shear_decomposition affine_run(vx_triangulation k, const vx_network *net,
                                         const vx_tensor *F, vx_integration scheme, int pts,
                                         int substeps)
{
  vx_analyser_options o;
  vx_analyser *a;
  vx_network *c;
  vx_shear_decomposition d = {.struct_size = sizeof(vx_shear_decomposition)};
  vx_analyser_options_init(&o);
  o.integration = scheme;
  o.gauss_points = pts;
  o.substeps = substeps;
  vx_analyser_create_with_options(&a, k, net, &o);
  vx_network_clone(&c, net);
  VXT_STATUS(vx_network_deform(c, F), VX_OK, "affine deformation");
  VXT_STATUS(vx_analyser_advance(a, c, 1.0), VX_OK, "advance over the deformation");
  d = cum(a);
  vx_analyser_destroy(a);
  vx_network_destroy(c);
  return d;
}

static void test_affine(void)
{
  vx_network *net = disordered(8, 8, 0.03, 21);
  const vx_tensor F = {1.4, 0.5, -0.3, 0.8};
  const double G[4] = {1.4, 0.5, -0.3, 0.8};
  double sxx, sxy, rot;
  int k;
  if (!net) return;
  log_parts(G, &sxx, &sxy, &rot);
  /* docs/triangles.md section 11: symtl(log F) = (0.268349, 0.089450), rotang = -0.357799 */
  VXT_NEAR(sxx, 0.268349, TOL_REF, "closed form symtl(log F)xx");
  VXT_NEAR(sxy, 0.089450, TOL_REF, "closed form symtl(log F)xy");
  VXT_NEAR(rot, -0.357799, TOL_REF, "closed form rotang(log F)");
  for (k = 0; k < 2; k++) {
    /* every triangle has F_n = F. First-order scheme with N = 100
     * sub-steps: the reference (0.268668, 0.089556), -0.358224 */
    vx_shear_decomposition d1 = affine_run(kinds[k], net, &F, VX_INTEGRATION_FIRST_ORDER, 1, 100);
    /* Gauss, 2 points x 100 sub-intervals: error ~ (1/100)^4 |F - I|^5
     * ~ 1e-9, so the exact symtl(log F) to the printed digits */
    vx_shear_decomposition d2 = affine_run(kinds[k], net, &F, VX_INTEGRATION_GAUSS, 2, 100);
    printf("# affine %s: first-order V~ (%.6f %.6f) rot %.6f; Gauss V~ (%.6f %.6f) rot %.6f; "
           "crc (%.3e %.3e) cagc (%.1e %.1e) residual %.1e\n",
           kind_name(kinds[k]), d1.total.xx, d1.total.xy, d1.rotation, d2.total.xx, d2.total.xy,
           d2.rotation, d2.rotation_elongation.xx, d2.rotation_elongation.xy,
           d2.growth_elongation.xx, d2.growth_elongation.xy, nrm(d2.residual));
    VXT_NEAR(d1.total.xx, 0.268668, TOL_REF, "affine, first order N = 100: V~xx");
    VXT_NEAR(d1.total.xy, 0.089556, TOL_REF, "affine, first order N = 100: V~xy");
    VXT_NEAR(d1.rotation, -0.358224, TOL_REF, "affine, first order N = 100: rotation");
    VXT_NEAR(d2.total.xx, sxx, TOL_REF, "affine, Gauss: V~xx = symtl(log F)xx");
    VXT_NEAR(d2.total.xy, sxy, TOL_REF, "affine, Gauss: V~xy = symtl(log F)xy");
    VXT_NEAR(d2.rotation, rot, TOL_REF, "affine, Gauss: rotation = rotang(log F)");
    /* T = C = E = 0 (no topology change); cagc = 0: every triangle grows
     * alike, so the covariance of growth and elongation vanishes (rounding
     * of the area-weighted sums only). crc is not tested: it does not
     * vanish for a heterogeneous packing (12.7). */
    VXT_CHECK(nrm(d2.t1) == 0 && nrm(d2.division) == 0 && nrm(d2.extrusion) == 0,
              "affine: T = C = E = 0");
    VXT_NEAR(nrm(d2.growth_elongation), 0, 1e-13, "affine: cagc = 0 (Gauss)");
    VXT_NEAR(nrm(d1.growth_elongation), 0, 1e-13, "affine: cagc = 0 (first order)");
    VXT_CHECK(nrm(d2.residual) < 1e-8, "affine, Gauss: closure residual %.2e", nrm(d2.residual));
  }
  for (k = 0; k < 2; k++) {
    /* rigid rotation by 0.5 rad of tissue and box (12.8): V~ = cagc = crc
     * = 0 (per-node identities, rounding only); DQ/Dt = dQ + J -> 0 and
     * the rotation -> 0.5 with the quadrature error (~1e-10 here) */
    const double al = 0.5;
    vx_tensor R = {cos(al), -sin(al), sin(al), cos(al)};
    vx_tensor S = {1.3, 0, 0, 1.3};
    vx_shear_decomposition d = affine_run(kinds[k], net, &R, VX_INTEGRATION_GAUSS, 2, 100), g;
    printf("# rotation %s: |V~| %.1e |cagc| %.1e |crc| %.1e |DQ/Dt| %.1e rot %.12f\n",
           kind_name(kinds[k]), nrm(d.total), nrm(d.growth_elongation),
           nrm(d.rotation_elongation), nrm(d.elongation), d.rotation);
    VXT_NEAR(nrm(d.total), 0, 1e-13, "rotation: V~ = 0");
    VXT_NEAR(nrm(d.growth_elongation), 0, 1e-13, "rotation: cagc = 0");
    VXT_NEAR(nrm(d.rotation_elongation), 0, 1e-12, "rotation: crc = 0");
    VXT_NEAR(nrm(d.elongation), 0, 1e-8, "rotation: DQ/Dt = 0");
    VXT_NEAR(d.rotation, al, 1e-8, "rotation: Omega t = 0.5");
    VXT_CHECK(nrm(d.mean_elongation) > 1e-5, "rotation: Q itself rotated (|Q| = %g)",
              nrm(d.mean_elongation));
    /* uniform isotropic growth (12.9): V~ = 0, dQ = 0, cagc = crc = 0 */
    g = affine_run(kinds[k], net, &S, VX_INTEGRATION_GAUSS, 1, 1);
    VXT_NEAR(nrm(g.total), 0, 1e-14, "growth: V~ = 0");
    VXT_NEAR(nrm(g.elongation), 0, 1e-14, "growth: DQ/Dt = 0");
    VXT_NEAR(nrm(g.growth_elongation), 0, 1e-14, "growth: cagc = 0");
    VXT_NEAR(nrm(g.rotation_elongation), 0, 1e-14, "growth: crc = 0");
  }
  vx_network_destroy(net);
}

/* ---------------------------------------------------------------------- */
/* 6. A T1 in the subcellular triangulation: T = 0 at zero bond length,
 *    O(l) at length l (paper App. B); the dual T is finite.              */

/* The bond between two hexagons near the middle of a regular network. */
static size_t middle_bond(const vx_network *net)
{
  size_t b, best = 0;
  double lx, ly, sk, bd = 1e300;
  vx_network_box(net, &lx, &ly, &sk);
  for (b = 0; b < vx_network_bond_count(net); b++) {
    size_t m, n;
    int sh[2];
    double mx, my, d;
    vx_network_bond(net, b, &m, &n, sh);
    if (sh[0] || sh[1]) continue;
    mx = 0.5 * (net->pos[2 * m] + net->pos[2 * n]);
    my = 0.5 * (net->pos[2 * m + 1] + net->pos[2 * n + 1]);
    /* a vertical bond (along y), as in paper Fig. 2C */
    if (fabs(net->pos[2 * m] - net->pos[2 * n]) > 1e-9) continue;
    d = (mx - 0.5 * lx) * (mx - 0.5 * lx) + (my - 0.5 * ly) * (my - 0.5 * ly);
    if (d < bd) {
      bd = d;
      best = b;
    }
  }
  return best;
}

/* Shrink the middle bond to l, T1 with a new bond of length l; returns the
 * T contribution of the jump (|T|) in triangulation k. */
static double t1_jump(vx_triangulation k, double l)
{
  vx_network *net;
  vx_analyser *a;
  size_t b;
  double t;
  vx_network_create_hexagonal(&net, 10, 10, NULL);
  b = middle_bond(net);
  VXT_STATUS(vx_network_set_bond_length(net, b, l), VX_OK, "shrink the bond");
  a = make(k, net, VX_INTEGRATION_GAUSS, 1);
  VXT_STATUS(vx_network_t1(net, b, 1, l, 1.0), VX_OK, "forced T1");
  VXT_STATUS(vx_analyser_rearrange(a, net, VX_REARRANGEMENT_T1), VX_OK, "T1 jump");
  t = nrm(cum(a).t1);
  vx_analyser_destroy(a);
  vx_network_destroy(net);
  return t;
}

static void test_t1_subcellular(void)
{
  const double ls[4] = {0.1, 0.05, 0.025, 0.0125};
  double t0s = t1_jump(VX_TRIANGULATION_SUBCELLULAR, 0), t0d = t1_jump(VX_TRIANGULATION_DUAL, 0);
  double prev = 0;
  int i;
  /* at zero length only zero-area triangles are removed and created and
   * nothing else moves: T = 0 exactly (paper Eq. B1) */
  VXT_CHECK(t0s == 0, "subcellular: T1 at zero bond length gives |T| = %g", t0s);
  VXT_CHECK(t0d > 1e-4, "dual: the same T1 gives |T| = %g", t0d);
  for (i = 0; i < 4; i++) {
    double ts = t1_jump(VX_TRIANGULATION_SUBCELLULAR, ls[i]);
    printf("# T1 at bond length %.4f: subcellular |T| = %.4e (|T|/l = %.4f), dual |T| = %.4e\n",
           ls[i], ts, ts / ls[i], t1_jump(VX_TRIANGULATION_DUAL, ls[i]));
    /* O(l) up to the logarithm of the slivers' elongation (|q~| ~ ln(1/l)):
     * halving l divides |T| by 2 / (1 + ln 2 / ln(1/l)) ~ 1.6-1.7 here */
    if (i > 0)
      VXT_CHECK(prev / ts > 1.5 && prev / ts < 2.1, "subcellular |T|(2l)/|T|(l) = %.3f",
                prev / ts);
    VXT_CHECK(ts / (ls[i] * log(1 / ls[i])) < 0.02,
              "subcellular |T| / (l ln(1/l)) = %.4f bounded", ts / (ls[i] * log(1 / ls[i])));
    prev = ts;
  }
}

/* ---------------------------------------------------------------------- */
/* 7. The fig2 scene without force balance (qualitative paper Fig. 2D):
 *    shrink a bond to zero in 50 steps, T1, grow the new bond in 50.    */

static void test_fig2_scene(void)
{
  vx_network *net;
  vx_analyser *an[2];
  size_t b;
  int k, step;
  double l0, maxtot = 0;
  vx_shear_decomposition before[2], d[2];
  vx_network_create_hexagonal(&net, 10, 10, NULL);
  b = middle_bond(net);
  l0 = vx_network_bond(net, b, NULL, NULL, NULL);
  for (k = 0; k < 2; k++) an[k] = make(kinds[k], net, VX_INTEGRATION_GAUSS, 1);
  for (step = 1; step <= 100; step++) {
    double l = step <= 50 ? l0 * (50 - step) / 50.0 : l0 * (step - 50) / 50.0;
    if (step == 51) {
      for (k = 0; k < 2; k++) before[k] = cum(an[k]);
      VXT_STATUS(vx_network_t1(net, b, 1, 0, 0.5), VX_OK, "T1 at zero length");
      for (k = 0; k < 2; k++) vx_analyser_rearrange(an[k], net, VX_REARRANGEMENT_T1);
    }
    VXT_STATUS(vx_network_set_bond_length(net, b, l), VX_OK, "bond length");
    for (k = 0; k < 2; k++) {
      vx_analyser_advance(an[k], net, step * 0.01);
      if (nrm(cum(an[k]).total) > maxtot) maxtot = nrm(cum(an[k]).total);
    }
  }
  for (k = 0; k < 2; k++) d[k] = cum(an[k]);
  printf("# fig2 scene (no force balance): dual Q (%.5f %.5f) T (%.5f %.5f) D (%.5f %.5f) DQ "
         "(%.5f %.5f); subcellular Q (%.5f %.5f) T (%.1e %.1e) D (%.5f %.5f) DQ (%.5f %.5f)\n",
         d[0].mean_elongation.xx, d[0].mean_elongation.xy, d[0].t1.xx, d[0].t1.xy,
         d[0].correlation.xx, d[0].correlation.xy, d[0].elongation.xx, d[0].elongation.xy,
         d[1].mean_elongation.xx, d[1].mean_elongation.xy, d[1].t1.xx, d[1].t1.xy,
         d[1].correlation.xx, d[1].correlation.xy, d[1].elongation.xx, d[1].elongation.xy);
  /* fixed box: total shear zero at all times */
  VXT_CHECK(maxtot < TOL_EXACT, "fig2: |V~| <= %.1e at every step", maxtot);
  /* subcellular: no T1 term; the dual T1 term is a jump at t_k */
  VXT_CHECK(nrm(d[1].t1) == 0, "fig2: subcellular T = 0");
  VXT_CHECK(nrm(d[0].t1) > 1e-4 && nrm(before[0].t1) == 0,
            "fig2: dual T jumps at t_k (|T| = %g after, 0 before)", nrm(d[0].t1));
  /* what the T1 term does in the dual, the correlation term does in the
   * subcellular triangulation (paper Fig. 2D): DQ/Dt + T + D = 0 in both */
  for (k = 0; k < 2; k++)
    VXT_NEAR(d[k].elongation.xx + d[k].t1.xx + d[k].correlation.xx, 0, 1e-6,
             "fig2: DQ/Dt + T + D = V~ = 0 (closure at 1e-6: the shrinking slivers)");
  VXT_CHECK(nrm(d[1].correlation) > 0.5 * nrm(d[0].t1),
            "fig2: subcellular D (%g) carries the rearrangement", nrm(d[1].correlation));
  for (k = 0; k < 2; k++) vx_analyser_destroy(an[k]);
  vx_network_destroy(net);
}

/* ---------------------------------------------------------------------- */
/* 8. Recorded frames (docs/triangles.md section 6.4, 7b)                              */

typedef struct {
  vx_analyser *a[4]; /* fed with the frames (and rotated frames) */
  int n;
  double alpha;      /* rotation of the frames fed to a[2], a[3] */
  vx_status st;
} frame_sink;

static void feed(void *ctx, const vx_network *net, double t)
{
  frame_sink *fs = ctx;
  int k;
  for (k = 0; k < fs->n; k++) {
    vx_status st;
    if (k >= 2) {
      vx_network *c;
      vx_tensor R = {cos(fs->alpha), -sin(fs->alpha), sin(fs->alpha), cos(fs->alpha)};
      vx_network_clone(&c, net);
      vx_network_deform(c, &R);
      st = vx_analyser_feed_frame(fs->a[k], c, t, NULL, 0);
      vx_network_destroy(c);
    } else {
      st = vx_analyser_feed_frame(fs->a[k], net, t, NULL, 0);
    }
    if (st != VX_OK && fs->st == VX_OK) {
      fs->st = st;
      printf("# feed_frame failed: %s\n", vx_last_error());
    }
  }
}

static void rotate2(vx_nematic n, double al, double *xx, double *xy)
{
  *xx = cos(2 * al) * n.xx - sin(2 * al) * n.xy;
  *xy = sin(2 * al) * n.xx + cos(2 * al) * n.xy;
}

static void test_frames_same_topology(void)
{
  /* without topology changes the frame path integrates exactly what the
   * continuous path does (same nodes; the frame's edges are the nearest
   * images of the new positions, which are the exact ones): equal to
   * rounding */
  vx_network *net = disordered(6, 6, 0.03, 31);
  vx_analyser *c[2];
  frame_sink fs;
  run_spec rs;
  int k;
  if (!net) return;
  memset(&fs, 0, sizeof fs);
  for (k = 0; k < 2; k++) {
    c[k] = make(kinds[k], net, VX_INTEGRATION_GAUSS, 4);
    fs.a[k] = make(kinds[k], net, VX_INTEGRATION_GAUSS, 4);
  }
  fs.n = 2;
  memset(&rs, 0, sizeof rs);
  rs.dt = 0.01;
  rs.rate = 0.2;
  rs.sigma = 0.01; /* no bond collapses without T1s */
  rs.mode = VX_BOX_SIMPLE_SHEAR;
  rs.topology = 0;
  rs.seed = 9;
  rs.frame = feed;
  rs.frame_ctx = &fs;
  rs.every = 1;
  run_by_hand(net, c, 2, 50, &rs);
  VXT_STATUS(fs.st, VX_OK, "frames fed");
  for (k = 0; k < 2; k++) {
    vx_shear_decomposition a = cum(c[k]), b = cum(fs.a[k]);
    double dev = fabs(a.total.xx - b.total.xx) + fabs(a.total.xy - b.total.xy) +
                 fabs(a.elongation.xx - b.elongation.xx) + fabs(a.elongation.xy - b.elongation.xy) +
                 fabs(a.correlation.xx - b.correlation.xx) +
                 fabs(a.correlation.xy - b.correlation.xy) + nrm(b.t1) + nrm(b.division) +
                 nrm(b.extrusion) + fabs(a.rotation - b.rotation);
    VXT_CHECK(dev < 1e-12, "%s: frames without topology change = continuous path (deviation %.1e)",
              kind_name(kinds[k]), dev);
    vx_analyser_destroy(c[k]);
    vx_analyser_destroy(fs.a[k]);
  }
  vx_network_destroy(net);
}

static void test_frames_t1(void)
{
  /* frames every 10 steps of a run with T1s: the frame path must keep the
   * whole-box identity exactly and close; it lumps the T1s of 10 steps
   * into one jump, so its T and D differ from the continuous path's (only
   * their sum with DQ/Dt is fixed); frames rotated by alpha give every
   * contribution rotated by 2 alpha (12.12) */
  const vx_box_mode modes[2] = {VX_BOX_FIXED, VX_BOX_PURE_SHEAR};
  int m, k;
  for (m = 0; m < 2; m++) {
    vx_network *net = disordered(8, 8, 0.03, 41 + m);
    vx_analyser *c[2];
    frame_sink fs;
    run_spec rs;
    if (!net) return;
    memset(&fs, 0, sizeof fs);
    fs.n = 4;
    fs.alpha = 0.4;
    for (k = 0; k < 4; k++) {
      vx_network *r;
      vx_tensor R = {cos(fs.alpha), -sin(fs.alpha), sin(fs.alpha), cos(fs.alpha)};
      vx_network_clone(&r, net);
      if (k >= 2) vx_network_deform(r, &R);
      fs.a[k] = make(kinds[k % 2], r, VX_INTEGRATION_GAUSS, 100);
      vx_network_destroy(r);
    }
    for (k = 0; k < 2; k++) c[k] = make(kinds[k], net, VX_INTEGRATION_GAUSS, 1);
    memset(&rs, 0, sizeof rs);
    rs.dt = 0.01;
    rs.rate = 0.2;
    rs.sigma = 0.06;
    rs.mode = modes[m];
    rs.topology = 1;
    rs.seed = 300 + m;
    rs.frame = feed;
    rs.frame_ctx = &fs;
    rs.every = 10;
    run_by_hand(net, c, 2, 300, &rs);
    VXT_STATUS(fs.st, VX_OK, "frames fed");
    for (k = 0; k < 2; k++) {
      vx_shear_decomposition a = cum(c[k]), b = cum(fs.a[k]), r = cum(fs.a[k + 2]);
      vx_analyser_stats st = {.struct_size = sizeof(vx_analyser_stats)};
      double rx, ry, dev = 0;
      vx_analyser_statistics(fs.a[k], &st);
      printf("# frames (every 10 steps, box %d) %s: V~ (%.6f %.6f) box (%.6f %.6f) residual %.1e "
             "T1 jumps %zu | frames T (%.5f %.5f) D (%.5f %.5f) DQ (%.5f %.5f) | continuous T "
             "(%.5f %.5f) D (%.5f %.5f) DQ (%.5f %.5f)\n",
             m, kind_name(kinds[k]), b.total.xx, b.total.xy, rs.box_sxx, rs.box_sxy,
             nrm(b.residual), st.t1_updates, b.t1.xx, b.t1.xy, b.correlation.xx,
             b.correlation.xy, b.elongation.xx, b.elongation.xy, a.t1.xx, a.t1.xy,
             a.correlation.xx, a.correlation.xy, a.elongation.xx, a.elongation.xy);
      VXT_NEAR(b.total.xx, rs.box_sxx, 1e-9, "frames: V~xx = box shear");
      VXT_NEAR(b.total.xy, rs.box_sxy, 1e-9, "frames: V~xy = box shear");
      /* same Q in the end: the frame path ends on the same network */
      VXT_NEAR(b.mean_elongation.xx, a.mean_elongation.xx, 1e-14, "frames: same final Q");
      /* closure: the residual is the quadrature error only (1e-4 of V~
       * allows the log singularity of d(A q~)/ds where a triangle passes
       * through zero area inside an interval); the T1s of an interval invert
       * some triangles of the old triangulation at the new positions, which
       * take part with the mirror convention (their shear is reported) */
      printf("#   frames closure: |residual| %.2e, |inverted shear| %.2e\n", nrm(b.residual),
             nrm(b.inverted_shear));
      VXT_CHECK(nrm(b.residual) < 1e-4 * (nrm(b.total) + nrm(b.elongation) + nrm(b.t1)),
                "frames: closure residual %.2e", nrm(b.residual));
      /* rotated frames: every nematic rotated by 2 alpha (rounding of the
       * rotated positions only) */
#define ROT_CHECK(field)                                                                       \
  rotate2(b.field, fs.alpha, &rx, &ry);                                                        \
  if (fabs(rx - r.field.xx) + fabs(ry - r.field.xy) > dev)                                     \
    dev = fabs(rx - r.field.xx) + fabs(ry - r.field.xy);
      ROT_CHECK(total)
      ROT_CHECK(elongation)
      ROT_CHECK(t1)
      ROT_CHECK(correlation)
      ROT_CHECK(rotation_elongation)
      ROT_CHECK(growth_elongation)
      ROT_CHECK(mean_elongation)
      ROT_CHECK(residual)
#undef ROT_CHECK
      VXT_CHECK(dev < 1e-10, "%s: rotating the frames by %.1f rotates every contribution by "
                "2 alpha (max deviation %.1e)", kind_name(kinds[k]), fs.alpha, dev);
      VXT_NEAR(r.rotation, b.rotation, 1e-10, "rotated frames: same rotation");
    }
    for (k = 0; k < 4; k++) vx_analyser_destroy(fs.a[k]);
    for (k = 0; k < 2; k++) vx_analyser_destroy(c[k]);
    vx_network_destroy(net);
  }
}

static void test_frames_division_extrusion(void)
{
  /* a division and an extrusion between two frames (fixed box): V~ = 0
   * exactly, C and E reported, the lineage from the event log or given */
  vx_network *f0 = disordered(8, 8, 0.03, 51), *f1;
  vx_topology_options to;
  vxt_rng r = {3};
  int k, round, changed;
  size_t ext = 0;
  long daughters[2], mother;
  if (!f0) return;
  vx_network_clone(&f1, f0);
  vx_topology_options_init(&to);
  to.constant_cell_number = 0;
  mother = vx_network_cell_id(f1, 5);
  VXT_STATUS(vx_network_divide(f1, 5, 0.3, 0.12, 1.0), VX_OK, "divide cell 5");
  daughters[0] = vx_network_cell_id(f1, 5);
  daughters[1] = vx_network_cell_id(f1, vx_network_cell_count(f1) - 1);
  VXT_STATUS(vx_network_extrude(f1, 20, 1.0, &ext), VX_OK, "extrude cell 20");
  for (round = 0; round < 20; round++) {
    relax(f1);
    vx_topology_apply(f1, &to, uniform_cb, &r, 1.0, NULL, &changed);
    if (!changed) break;
  }
  relax(f1);
  VXT_STATUS(vx_network_check(f1), VX_OK, "frame 1 valid");
  for (k = 0; k < 2; k++) {
    vx_analyser *a = make(kinds[k], f0, VX_INTEGRATION_GAUSS, 100);
    vx_analyser *b = make(kinds[k], f0, VX_INTEGRATION_GAUSS, 100);
    vx_shear_decomposition d = {.struct_size = sizeof(vx_shear_decomposition)}, d0 = d, e = d;
    vx_analyser_stats st = {.struct_size = sizeof(vx_analyser_stats)};
    long lin[4] = {daughters[0], mother, daughters[1], mother}, bad[2] = {daughters[0], mother};
    VXT_STATUS(vx_analyser_feed_frame(a, f1, 1.0, NULL, 0), VX_OK, "frame with lineage from the log");
    d = cum(a);
    vx_analyser_statistics(a, &st);
    printf("# division + extrusion between frames, %s: V~ (%.1e %.1e) E (%.5f %.5f) T (%.5f %.5f) "
           "C (%.5f %.5f) D (%.5f %.5f) DQ (%.5f %.5f) residual %.1e\n",
           kind_name(kinds[k]), d.total.xx, d.total.xy, d.extrusion.xx, d.extrusion.xy, d.t1.xx,
           d.t1.xy, d.division.xx, d.division.xy, d.correlation.xx, d.correlation.xy,
           d.elongation.xx, d.elongation.xy, nrm(d.residual));
    VXT_NEAR(nrm(d.total), 0, TOL_EXACT, "division + extrusion frames: V~ = 0 in a fixed box");
    VXT_CHECK(st.extrusion_updates == 1 && st.division_updates == 1,
              "one extrusion, one division found (%zu, %zu)", st.extrusion_updates,
              st.division_updates);
    VXT_CHECK(nrm(d.division) > 0 && nrm(d.extrusion) > 0, "C and E are nonzero");
    VXT_CHECK(nrm(d.residual) < 1e-3 * (nrm(d.elongation) + nrm(d.t1) + 1e-3),
              "closure residual %.1e", nrm(d.residual));
    /* an explicit lineage gives the same; a lineage missing a daughter is
     * an error that leaves the analyser unchanged */
    d0 = cum(b);
    VXT_STATUS(vx_analyser_feed_frame(b, f1, 1.0, bad, 1), VX_ERR_INVALID_ARG,
               "a new cell without a mother");
    e = cum(b);
    VXT_CHECK(!memcmp(&d0, &e, sizeof d0), "failed frame leaves the analyser unchanged");
    VXT_STATUS(vx_analyser_feed_frame(b, f1, 1.0, lin, 2), VX_OK, "explicit lineage");
    e = cum(b);
    VXT_NEAR(e.division.xx, d.division.xx, 1e-15, "explicit lineage = log lineage");
    VXT_NEAR(e.t1.xy, d.t1.xy, 1e-15, "explicit lineage = log lineage (T)");
    vx_analyser_destroy(a);
    vx_analyser_destroy(b);
  }
  vx_network_destroy(f0);
  vx_network_destroy(f1);
}

/* ---------------------------------------------------------------------- */
/* 9. The protocol attachment                                             */

/* The user observer of the protocol tests: the largest deviation of the
 * analysers' V~ from the box shear at the end of a step; with `every` > 0
 * it also makes the steps 2, 2 + every, ... fail once (an unreachable
 * force tolerance from their first relaxation on, restored at
 * VX_PHASE_RETRY) so that the protocol retries them with 2 sub-steps. */
typedef struct {
  vx_analyser *a[2];
  double rho0, max_dev;
  long steps;
  vx_protocol *p;
  double tol;
  long every, retries;
  int sabotaged;
} proto_check;

static vx_status proto_obs(void *ctx, const vx_network *net, vx_phase phase,
                           const vx_observables *o)
{
  proto_check *pc = ctx;
  int k;
  (void)net;
  if (phase == VX_PHASE_RETRY) {
    pc->retries++;
    return vx_protocol_set_tolerance(pc->p, pc->tol);
  }
  if (phase == VX_PHASE_RELAXED && pc->every && o->substeps == 1 && o->step % pc->every == 2 &&
      !pc->sabotaged) {
    pc->sabotaged = 1;
    return vx_protocol_set_tolerance(pc->p, 1e-300);
  }
  if (phase != VX_PHASE_STEP_END) return VX_OK;
  pc->steps++;
  pc->sabotaged = 0;
  for (k = 0; k < 2 && pc->a[k]; k++) {
    vx_shear_decomposition d = cum(pc->a[k]);
    /* pure shear: the exact box shear is (rho - rho0, 0) */
    double dev = fabs(d.total.xx - (o->rho - pc->rho0)) + fabs(d.total.xy);
    if (dev > pc->max_dev) pc->max_dev = dev;
  }
  return VX_OK;
}

static void test_protocol(void)
{
  const double rates[2] = {0, 0.2};
  int m, k;
  for (m = 0; m < 2; m++) {
    vx_network *net = disordered(8, 8, 0.03, 61 + m);
    vx_protocol *p;
    vx_protocol_options o;
    proto_check pc;
    vx_observables ob = {.struct_size = sizeof(vx_observables)};
    if (!net) return;
    vx_protocol_options_init(&o);
    o.seed = 5 + m;
    VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol");
    vx_protocol_set_box(p, rates[m] > 0 ? VX_BOX_PURE_SHEAR : VX_BOX_FIXED, rates[m]);
    memset(&pc, 0, sizeof pc);
    for (k = 0; k < 2; k++) {
      pc.a[k] = make(kinds[k], net, VX_INTEGRATION_GAUSS, 1);
      VXT_STATUS(vx_protocol_attach(p, pc.a[k]), VX_OK, "attach");
    }
    vx_protocol_observables(p, &ob);
    pc.rho0 = ob.rho;
    vx_protocol_set_observer(p, proto_obs, &pc);
    VXT_STATUS(vx_protocol_advance(p, 2.0), VX_OK, "protocol run 2 tau");
    /* at every step, V~ = the box's shear (rounding of the sums) */
    VXT_CHECK(pc.steps > 0 && pc.max_dev < TOL_EXACT,
              "protocol (rate %.1f): max over %ld steps |V~ - (rho, 0)| = %.1e", rates[m],
              pc.steps, pc.max_dev);
    for (k = 0; k < 2; k++) {
      vx_shear_decomposition d = cum(pc.a[k]);
      vx_analyser_stats st = {.struct_size = sizeof(vx_analyser_stats)};
      vx_event_counts c;
      vx_analyser_statistics(pc.a[k], &st);
      vx_protocol_counts(p, &c);
      printf("# protocol rate %.1f %s: V~ (%.6f %.6f) T (%.5f %.5f) D (%.5f %.5f) DQ (%.5f %.5f) "
             "residual %.1e (inverted %.1e); updates: %zu continuous, %zu T1, %zu extrusion, %zu "
             "division, %zu mixed, %zu rollbacks; protocol: %zu T1, %zu extrusions\n",
             rates[m], kind_name(kinds[k]), d.total.xx, d.total.xy, d.t1.xx, d.t1.xy,
             d.correlation.xx, d.correlation.xy, d.elongation.xx, d.elongation.xy,
             nrm(d.residual), nrm(d.inverted_shear), st.continuous_updates, st.t1_updates, st.extrusion_updates,
             st.division_updates, st.mixed_updates, st.rollbacks, c.t1, c.extrusions);
      VXT_CHECK(st.t1_updates > 0, "protocol: T1 jumps recorded");
      /* closure against the size of the terms that move (in a fixed box
       * V~ = 0 and DQ/Dt, T, D are O(1e-3) here) */
      VXT_CHECK(nrm(d.residual) <
                    1e-3 * (nrm(d.total) + nrm(d.elongation) + nrm(d.t1) + nrm(d.correlation)),
                "protocol: closure residual %.1e", nrm(d.residual));
      VXT_NEAR(d.time, vx_protocol_time(p), 1e-12, "cumulative time = protocol time");
    }
    vx_protocol_destroy(p);
    for (k = 0; k < 2; k++) vx_analyser_destroy(pc.a[k]);
    vx_network_destroy(net);
  }
}

/* A retried protocol step (the protocol restores its network and starts
 * the step over): the analyser returns to its state at the start of the
 * step. Driven through the observer the attachment installs. */
static void test_rollback(void)
{
  vx_network *net = disordered(6, 6, 0.03, 71), *snap, *ref;
  vx_protocol *p;
  vx_analyser *a, *b;
  vx_observables ob = {.struct_size = sizeof(vx_observables)};
  vx_observer_fn fn;
  void *ctx;
  vx_tensor F1 = {1.02, 0, 0, 1 / 1.02}, F2 = {1.0, 0.03, 0, 1.0};
  vx_shear_decomposition da = {.struct_size = sizeof(vx_shear_decomposition)}, db = da;
  vx_analyser_stats st = {.struct_size = sizeof(vx_analyser_stats)};
  if (!net) return;
  VXT_STATUS(vx_protocol_create(&p, net, NULL), VX_OK, "protocol");
  a = make(VX_TRIANGULATION_DUAL, net, VX_INTEGRATION_GAUSS, 1);
  VXT_STATUS(vx_protocol_attach(p, a), VX_OK, "attach");
  VXT_STATUS(vx_protocol_attach(p, a), VX_ERR_INVALID_ARG, "attach twice");
  fn = p->obs[p->nobs - 1].fn;
  ctx = p->obs[p->nobs - 1].ctx;
  memset(&ob, 0, sizeof ob);
  VXT_STATUS(fn(ctx, net, VX_PHASE_START, &ob), VX_OK, "start");
  vx_network_clone(&snap, net);
  vx_network_clone(&ref, net);
  b = make(VX_TRIANGULATION_DUAL, ref, VX_INTEGRATION_GAUSS, 1);
  /* failed attempt: a motion, a T1, another motion */
  ob.relaxations = 1;
  vx_network_deform(net, &F1);
  VXT_STATUS(fn(ctx, net, VX_PHASE_RELAXED, &ob), VX_OK, "relaxed (attempt 1)");
  VXT_STATUS(vx_network_t1(net, middle_bond(net), 1, 0.05, 0), VX_OK, "T1 in attempt 1");
  VXT_STATUS(fn(ctx, net, VX_PHASE_TOPOLOGY, &ob), VX_OK, "topology (attempt 1)");
  ob.relaxations = 2;
  VXT_STATUS(fn(ctx, net, VX_PHASE_RELAXED, &ob), VX_OK, "relaxed (attempt 1, round 2)");
  /* the protocol swaps the snapshot back in and retries */
  {
    vx_network tmp = *net;
    *net = *snap;
    *snap = tmp;
  }
  ob.relaxations = 0;
  ob.substeps = 2;
  VXT_STATUS(fn(ctx, net, VX_PHASE_RETRY, &ob), VX_OK, "retry");
  ob.relaxations = 1;
  vx_network_deform(net, &F2);
  VXT_STATUS(fn(ctx, net, VX_PHASE_RELAXED, &ob), VX_OK, "relaxed (attempt 2)");
  ob.step = 1;
  VXT_STATUS(fn(ctx, net, VX_PHASE_STEP_END, &ob), VX_OK, "step end");
  vx_network_deform(ref, &F2);
  vx_analyser_advance(b, ref, 0);
  da = cum(a);
  db = cum(b);
  vx_analyser_statistics(a, &st);
  VXT_CHECK(st.rollbacks == 1, "one rollback detected (%zu)", st.rollbacks);
  VXT_NEAR(da.total.xy, db.total.xy, 1e-15, "after the retry: V~ as if only attempt 2 ran");
  VXT_NEAR(nrm(da.t1), 0, 1e-15, "after the retry: no T1 left from attempt 1");
  VXT_NEAR(da.elongation.xx, db.elongation.xx, 1e-15, "after the retry: same DQ/Dt");
  /* the next step starts from there: no rollback */
  ob.step = 1;
  ob.relaxations = 1;
  VXT_STATUS(fn(ctx, net, VX_PHASE_RELAXED, &ob), VX_OK, "relaxed (step 2)");
  vx_analyser_statistics(a, &st);
  VXT_CHECK(st.rollbacks == 1, "a new step is not a rollback");
  vx_protocol_destroy(p);
  vx_analyser_destroy(a);
  vx_analyser_destroy(b);
  vx_network_destroy(net);
  vx_network_destroy(snap);
  vx_network_destroy(ref);
}

/* A real retried step (issue 17): every fifth step is made to fail once
 * and redone with 2 sub-steps (proto_obs). The attached analyser goes back
 * to its state at the start of the step when told by VX_PHASE_RETRY, so V~
 * stays the box shear exactly; with extrusions on, every topology
 * notification holds one class (the topology module reports extrusions,
 * the T1 class and divisions separately). */
static void test_protocol_retry(void)
{
  vx_network *net = disordered(8, 8, 0.03, 91);
  vx_protocol *p;
  vx_protocol_options o;
  vx_topology_options to;
  proto_check c;
  vx_observables ob = {.struct_size = sizeof(vx_observables)};
  vx_analyser_stats st = {.struct_size = sizeof(vx_analyser_stats)};
  vx_event_counts cnt;
  vx_shear_decomposition d = {.struct_size = sizeof(vx_shear_decomposition)};
  if (!net) return;
  vx_protocol_options_init(&o);
  o.seed = 17;
  o.delta_lambda = 0.08;
  /* frequent extrusions (docs/topology.md: a_min well below half a cell) */
  vx_topology_options_init(&to);
  to.a_min = 0.3;
  to.l_t1 = 0.05;
  to.l_new = 0.1;
  o.topo = &to;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol");
  vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, 0.2);
  memset(&c, 0, sizeof c);
  c.p = p;
  c.tol = 1e-10; /* the protocol's default (solver NULL) */
  c.every = 5;
  c.a[0] = make(VX_TRIANGULATION_DUAL, net, VX_INTEGRATION_GAUSS, 1);
  VXT_STATUS(vx_protocol_attach(p, c.a[0]), VX_OK, "attach");
  vx_protocol_observables(p, &ob);
  c.rho0 = ob.rho;
  vx_protocol_set_observer(p, proto_obs, &c);
  VXT_STATUS(vx_protocol_advance(p, 3.0), VX_OK, "3 tau, every fifth step retried");
  vx_analyser_statistics(c.a[0], &st);
  vx_protocol_counts(p, &cnt);
  d = cum(c.a[0]);
  VXT_CHECK(c.steps == 300 && c.retries == 60 && st.rollbacks == (size_t)c.retries,
            "%ld retries, %zu analyser rollbacks", c.retries, st.rollbacks);
  VXT_CHECK(c.max_dev < TOL_EXACT, "with retries: max over %ld steps |V~ - (rho, 0)| = %.1e",
            c.steps, c.max_dev);
  VXT_CHECK(cnt.extrusions > 0 && st.extrusion_updates > 0 && st.division_updates > 0 &&
                st.t1_updates > 0 && st.mixed_updates == 0,
            "%zu extrusions: %zu extrusion, %zu T1, %zu division updates, %zu mixed",
            cnt.extrusions, st.extrusion_updates, st.t1_updates, st.division_updates,
            st.mixed_updates);
  VXT_CHECK(nrm(d.residual) <
                1e-3 * (nrm(d.total) + nrm(d.elongation) + nrm(d.t1) + nrm(d.correlation) +
                        nrm(d.extrusion) + nrm(d.division)),
            "closure residual %.1e", nrm(d.residual));
  vx_protocol_destroy(p);
  vx_analyser_destroy(c.a[0]);
  vx_network_destroy(net);
}

/* ---------------------------------------------------------------------- */
/* 10. Errors                                                             */

static void test_errors(void)
{
  static const char *const bad[] = {"gauss_points 5", "substeps 0", "fine_strain NaN",
                                    "struct_size", "unknown scheme"};
  vx_network *net = disordered(4, 4, 0.03, 81), *c;
  vx_analyser *a = NULL, *f;
  vx_analyser_options o;
  vx_shear_decomposition d0 = {.struct_size = sizeof(vx_shear_decomposition)}, d1 = d0;
  vx_nematic q;
  size_t k;
  if (!net) return;
  VXT_STATUS(vx_analyser_create(NULL, VX_TRIANGULATION_DUAL, net), VX_ERR_INVALID_ARG, "NULL out");
  VXT_STATUS(vx_analyser_create(&a, VX_TRIANGULATION_DUAL, NULL), VX_ERR_INVALID_ARG, "NULL net");
  VXT_CHECK(a == NULL, "out set to NULL on failure");
  VXT_STATUS(vx_analyser_create(&a, (vx_triangulation)3, net), VX_ERR_INVALID_ARG, "unknown kind");
  for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    /* the defaults with one field out of range */
    vx_analyser_options_init(&o);
    switch (k) {
    case 0: o.gauss_points = 5; break;
    case 1: o.substeps = 0; break;
    case 2: o.fine_strain = NAN; break;
    case 3: o.struct_size = 8; break;
    default: o.integration = (vx_integration)7; break;
    }
    VXT_STATUS(vx_analyser_create_with_options(&a, VX_TRIANGULATION_DUAL, net, &o),
               VX_ERR_INVALID_ARG, bad[k]);
  }
  VXT_STATUS(vx_analyser_create(&a, VX_TRIANGULATION_SUBCELLULAR, net), VX_OK, "create");
  VXT_CHECK(vx_analyser_kind(a) == VX_TRIANGULATION_SUBCELLULAR && vx_analyser_kind(NULL) == 0,
            "kind");
  VXT_STATUS(vx_analyser_advance(a, net, NAN), VX_ERR_INVALID_ARG, "NaN time");
  VXT_STATUS(vx_analyser_rearrange(a, net, (vx_rearrangement)9), VX_ERR_INVALID_ARG, "bad class");
  /* a topology change not reported: advance refuses, state unchanged */
  vx_network_clone(&c, net);
  VXT_STATUS(vx_network_t1(c, 0, 1, 0.05, 0), VX_OK, "T1 on bond 0");
  d0 = cum(a);
  VXT_STATUS(vx_analyser_advance(a, c, 1), VX_ERR_TOPOLOGY, "unreported topology change");
  d1 = cum(a);
  VXT_CHECK(!memcmp(&d0, &d1, sizeof d0), "failed advance leaves the analyser unchanged");
  VXT_STATUS(vx_analyser_rearrange(a, c, VX_REARRANGEMENT_T1), VX_OK, "reported");
  VXT_STATUS(vx_analyser_advance(a, c, 1), VX_OK, "then advance works");
  /* continuous and frame feeding do not mix */
  VXT_STATUS(vx_analyser_feed_frame(a, c, 2, NULL, 0), VX_ERR_INVALID_ARG, "frame after advance");
  f = make(VX_TRIANGULATION_DUAL, net, VX_INTEGRATION_GAUSS, 1);
  VXT_STATUS(vx_analyser_feed_frame(f, c, 1, NULL, 0), VX_OK, "frame");
  VXT_STATUS(vx_analyser_advance(f, c, 2), VX_ERR_INVALID_ARG, "advance after frames");
  VXT_STATUS(vx_analyser_rearrange(f, c, VX_REARRANGEMENT_T1), VX_ERR_INVALID_ARG,
             "rearrange after frames");
  VXT_STATUS(vx_analyser_feed_frame(f, c, 1, NULL, 3), VX_ERR_INVALID_ARG, "NULL lineage, n = 3");
  VXT_STATUS(vx_analyser_cumulative(NULL, &d0), VX_ERR_INVALID_ARG, "cumulative NULL");
  VXT_STATUS(vx_analyser_cumulative(a, NULL), VX_ERR_INVALID_ARG, "cumulative NULL out");
  VXT_STATUS(vx_analyser_mean_elongation(a, NULL, &q), VX_ERR_INVALID_ARG, "mean elongation NULL");
  VXT_STATUS(vx_analyser_statistics(a, NULL), VX_ERR_INVALID_ARG, "statistics NULL");
  VXT_STATUS(vx_protocol_attach(NULL, a), VX_ERR_INVALID_ARG, "attach NULL protocol");
  VXT_CHECK(vx_analyser_triangle_count(NULL) == 0, "triangle count of NULL");
  vx_analyser_destroy(NULL);
  vx_analyser_destroy(a);
  vx_analyser_destroy(f);
  vx_network_destroy(c);
  vx_network_destroy(net);
}

/* ---------------------------------------------------------------------- */
/* 11. Cost of the attachment (acceptance 7): the same 30x30 protocol run
 *     (same prepared state and seed) with and without both analysers.
 *     Printed, never failed: a test does not fail because the machine is
 *     slow or loaded (process CPU time, to be less sensitive to load).     */

static double cpu_seconds(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void test_cost(void)
{
  vx_network *net, *na, *nb;
  vx_protocol *p, *pa, *pb;
  vx_protocol_options o;
  vx_analyser *an[2];
  double t0, ca, cb, obs;
  int k;
  /* 16x16: big enough for T1s in the measured tau; the speed figures for
   * 30x30 and larger come from examples/speed (docs/performance.md) */
  vx_network_create_hexagonal(&net, 16, 16, NULL);
  vx_protocol_options_init(&o);
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "cost: protocol");
  /* 2 tau at DeltaLambda / Lambda0 = 0.5 disorder the lattice: T1s */
  VXT_STATUS(vx_protocol_advance(p, 2.0), VX_OK, "cost: preparation");
  vx_protocol_destroy(p);
  vx_network_clone(&na, net);
  vx_network_clone(&nb, net);
  o.seed = 2;
  vx_protocol_create(&pa, na, &o);
  vx_protocol_create(&pb, nb, &o);
  vx_protocol_set_box(pa, VX_BOX_PURE_SHEAR, 0.2);
  vx_protocol_set_box(pb, VX_BOX_PURE_SHEAR, 0.2);
  for (k = 0; k < 2; k++) {
    an[k] = make(kinds[k], nb, VX_INTEGRATION_GAUSS, 1);
    vx_protocol_attach(pb, an[k]);
  }
  t0 = cpu_seconds();
  VXT_STATUS(vx_protocol_advance(pa, 1.0), VX_OK, "cost: run without analysers");
  ca = cpu_seconds() - t0;
  t0 = cpu_seconds();
  VXT_STATUS(vx_protocol_advance(pb, 1.0), VX_OK, "cost: run with both analysers");
  cb = cpu_seconds() - t0;
  vx_protocol_timing(pb, NULL, NULL, NULL, NULL, &obs);
  {
    vx_event_counts c;
    vx_protocol_counts(pb, &c);
    /* the ratio in one run: the protocol's observer timer (both
     * analysers and the observables the protocol computes for every
     * notification) against the rest of the same run */
    printf("# cost: 16x16, 1 tau (100 steps, %zu T1): with both analysers %.2f s CPU, of which "
           "observers %.2f s = %.1f%% of the rest; the same run without analysers %.2f s CPU\n",
           c.t1, cb, obs, 100 * obs / (cb - obs), ca);
  }
  VXT_CHECK(!memcmp(na->pos, nb->pos, 2 * na->nv * sizeof(double)),
            "cost: observers do not change the trajectory (bitwise)");
  vx_protocol_destroy(pa);
  vx_protocol_destroy(pb);
  for (k = 0; k < 2; k++) vx_analyser_destroy(an[k]);
  vx_network_destroy(net);
  vx_network_destroy(na);
  vx_network_destroy(nb);
}

static const vxt_case cases[] = {
    VXT_CASE(test_single_triangle),
    VXT_CASE(test_tiling),
    VXT_CASE(test_whole_box),
    VXT_CASE(test_affine),
    VXT_CASE(test_t1_subcellular),
    VXT_CASE(test_fig2_scene),
    VXT_CASE(test_frames_same_topology),
    VXT_CASE(test_frames_t1),
    VXT_CASE(test_frames_division_extrusion),
    VXT_CASE(test_protocol),
    VXT_CASE(test_rollback),
    VXT_CASE(test_protocol_retry),
    VXT_CASE(test_errors),
    VXT_CASE(test_closure),
    VXT_CASE(test_cost),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "triangles", cases, VXT_NCASES(cases));
}
