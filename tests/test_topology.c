/* Topology changes (issue 3): T1 by merge and split, forced T1, extrusion,
 * division, the event log, invariants after any event sequence, periodic
 * and skewed boxes, failure atomicity, determinism. White-box: the test
 * reads the network's arrays to compare states exactly. */
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "network_internal.h"
#include "random.h"
#include "testutil.h"
#include "vertex/protocol.h"
#include "vertex/topology.h"

/* ---------------------------------------------------------------------- */
/* Helpers                                                                 */

static double uniform_cb(void *ctx) { return vxt_uniform((vxt_rng *)ctx); }

static vx_status relax(vx_network *net, double tol, vx_relax_stats *st)
{
  vx_solver_options o;
  vx_solver *s;
  vx_status r;
  vx_solver_options_init(&o);
  o.force_tolerance = tol;
  if ((r = vx_solver_create(&s, &o)) != VX_OK) return r;
  r = vx_solver_relax(s, net, st);
  vx_solver_destroy(s);
  return r;
}

/* 1 if the two cells (indices) share a bond. */
static int share_bond(const vx_network *net, size_t a, size_t b)
{
  size_t p, q;
  for (p = net->cell_start[a]; p < net->cell_start[a + 1]; p++)
    for (q = net->cell_start[b]; q < net->cell_start[b + 1]; q++)
      if (VX_EDGE_BOND(net->cell_edge[p]) == VX_EDGE_BOND(net->cell_edge[q])) return 1;
  return 0;
}

static size_t cell_index(const vx_network *net, long id)
{
  size_t c;
  for (c = 0; c < net->nc; c++)
    if (net->cid[c] == id) return c;
  return (size_t)-1;
}

/* Topology as a set of facts independent of array order: for every cell
 * (by id) the cyclic sequence of its vertices (by id), and for every bond
 * the pair of vertex ids and the pair of cell ids. Two networks have the
 * same topology iff every cell's vertex cycle agrees up to rotation. */
static int same_topology(const vx_network *a, const vx_network *b)
{
  size_t c;
  if (a->nv != b->nv || a->nb != b->nb || a->nc != b->nc) return 0;
  for (c = 0; c < a->nc; c++) {
    size_t cb = cell_index(b, a->cid[c]), n = a->cell_start[c + 1] - a->cell_start[c], k, r;
    int found = 0;
    if (cb == (size_t)-1 || b->cell_start[cb + 1] - b->cell_start[cb] != n) return 0;
    for (r = 0; r < n && !found; r++) {
      int ok = 1;
      for (k = 0; k < n && ok; k++) {
        int ea = a->cell_edge[a->cell_start[c] + k];
        int eb = b->cell_edge[b->cell_start[cb] + (k + r) % n];
        ok = a->vid[vx__edge_from(a, ea)] == b->vid[vx__edge_from(b, eb)];
      }
      found = ok;
    }
    if (!found) return 0;
  }
  return 1;
}

/* The same indexed topology: bond ends, cell edge lists and (except the
 * two ends of bond b, which a merge and its split renew) vertex ids, index
 * by index. A merge split back the way it came leaves this
 * (topology_layout.c), so that solvers keep their sparsity pattern. */
static int same_layout(const vx_network *a, const vx_network *b, size_t bond)
{
  size_t v;
  if (a->nv != b->nv || a->nb != b->nb || a->nc != b->nc ||
      memcmp(a->bond_v, b->bond_v, 2 * a->nb * sizeof *a->bond_v) ||
      memcmp(a->cell_start, b->cell_start, (a->nc + 1) * sizeof *a->cell_start) ||
      memcmp(a->cell_edge, b->cell_edge, a->cell_start[a->nc] * sizeof *a->cell_edge))
    return 0;
  for (v = 0; v < a->nv; v++)
    if ((int)v != b->bond_v[2 * bond] && (int)v != b->bond_v[2 * bond + 1] &&
        a->vid[v] != b->vid[v])
      return 0;
  return 1;
}

/* Bitwise equality of two states (arrays, ids, counters). */
static int identical(const vx_network *a, const vx_network *b)
{
  return a->nv == b->nv && a->nb == b->nb && a->nc == b->nc &&
         !memcmp(a->h, b->h, sizeof a->h) &&
         !memcmp(a->pos, b->pos, 2 * a->nv * sizeof(double)) &&
         !memcmp(a->vid, b->vid, a->nv * sizeof(long)) &&
         !memcmp(a->bond_v, b->bond_v, 2 * a->nb * sizeof(int)) &&
         !memcmp(a->bond_k, b->bond_k, 2 * a->nb * sizeof(int)) &&
         !memcmp(a->tension, b->tension, a->nb * sizeof(double)) &&
         !memcmp(a->cell_start, b->cell_start, (a->nc + 1) * sizeof(size_t)) &&
         !memcmp(a->cell_edge, b->cell_edge, a->cell_start[a->nc] * sizeof(int)) &&
         !memcmp(a->cid, b->cid, a->nc * sizeof(long)) &&
         !memcmp(a->cA0, b->cA0, a->nc * sizeof(double)) && a->log.n_events == b->log.n_events &&
         a->next_cell_id == b->next_cell_id && a->next_vertex_id == b->next_vertex_id;
}

static size_t count_high_order(const vx_network *net)
{
  size_t v, n = 0;
  for (v = 0; v < net->nv; v++)
    if (vx_network_vertex_degree(net, v) >= 4) n++;
  return n;
}

/* The four cells around bond b: A left of m -> n, B right, C the third
 * cell at m, D at n (both ends 3-fold). */
static void t1_cells(const vx_network *net, size_t b, long *A, long *B, long *C, long *D)
{
  size_t c, p;
  int m = net->bond_v[2 * b], n = net->bond_v[2 * b + 1];
  *A = *B = *C = *D = -1;
  for (c = 0; c < net->nc; c++) {
    int hasm = 0, hasn = 0;
    for (p = net->cell_start[c]; p < net->cell_start[c + 1]; p++) {
      int e = net->cell_edge[p];
      if (e == (int)VX_EDGE(b, 0)) *A = net->cid[c];
      if (e == (int)VX_EDGE(b, 1)) *B = net->cid[c];
      if (vx__edge_from(net, e) == m) hasm = 1;
      if (vx__edge_from(net, e) == n) hasn = 1;
    }
    if (hasm && !hasn) *C = net->cid[c];
    if (hasn && !hasm) *D = net->cid[c];
  }
}

/* ---------------------------------------------------------------------- */

static void test_options(void)
{
  vx_topology_options o, bad;
  vx_network *net, *copy;
  vx_event_counts cnt;
  int changed = 7;
  vx_topology_options_init(&o);
  VXT_NEAR(o.l_t1, 0.01, 0, "default l_t1");
  VXT_NEAR(o.l_new, 0.02, 0, "default l_new");
  VXT_CHECK(o.constant_cell_number == 1, "default: constant cell number");
  VXT_NEAR(o.lambda0, 0.12, 0, "default lambda0 (Table I)");
  VXT_NEAR(o.delta_lambda, 0.06, 0, "default delta_lambda");
  vx_network_create_hexagonal(&net, 4, 4, NULL);
  vx_network_clone(&copy, net);
  memset(&cnt, 0, sizeof cnt);
  bad = o;
  bad.l_new = bad.l_t1;
  VXT_STATUS(vx_topology_apply(net, &bad, NULL, NULL, 0, &cnt, &changed), VX_ERR_INVALID_ARG,
             "l_new <= l_t1 rejected");
  VXT_CHECK(changed == 0, "changed = 0 on failure");
  bad = o;
  bad.a_min = NAN;
  VXT_STATUS(vx_topology_apply(net, &bad, NULL, NULL, 0, &cnt, NULL), VX_ERR_INVALID_ARG,
             "NaN a_min rejected");
  bad = o;
  bad.struct_size = 0;
  VXT_STATUS(vx_topology_apply(net, &bad, NULL, NULL, 0, &cnt, NULL), VX_ERR_INVALID_ARG,
             "struct_size 0 rejected");
  VXT_STATUS(vx_topology_apply(net, &o, NULL, NULL, 0, &cnt, NULL), VX_ERR_INVALID_ARG,
             "random numbers needed (delta_lambda > 0) but no callback");
  VXT_STATUS(vx_topology_apply(NULL, &o, NULL, NULL, 0, &cnt, NULL), VX_ERR_INVALID_ARG,
             "NULL network");
  VXT_STATUS(vx_network_t1(net, net->nb, 1, 0.1, 0), VX_ERR_INVALID_ARG, "t1: bond out of range");
  VXT_STATUS(vx_network_t1(net, 0, 1, -1, 0), VX_ERR_INVALID_ARG, "t1: negative length");
  VXT_STATUS(vx_network_t1(net, 0, 0, 0.1, 0), VX_ERR_INVALID_ARG, "t1: turn 0");
  VXT_STATUS(vx_network_divide(net, 0, NAN, 0.12, 0), VX_ERR_INVALID_ARG, "divide: NaN angle");
  VXT_STATUS(vx_network_extrude(net, net->nc, 0, NULL), VX_ERR_INVALID_ARG,
             "extrude: cell out of range");
  VXT_STATUS(vx_network_set_bond_length(net, 0, INFINITY), VX_ERR_INVALID_ARG,
             "set_bond_length: infinite length");
  VXT_CHECK(identical(net, copy), "failed calls leave the network unchanged");
  VXT_CHECK(cnt.t1 + cnt.merges + cnt.extrusions == 0, "failed calls count nothing");
  {
    /* a ground-state hexagonal network: nothing to do */
    vx_topology_options q = o;
    q.delta_lambda = 0;
    q.constant_cell_number = 0;
    VXT_STATUS(vx_topology_apply(net, &q, NULL, NULL, 0, &cnt, &changed), VX_OK,
               "apply on a relaxed hexagonal network");
    VXT_CHECK(changed == 0 && identical(net, copy), "nothing changed");
  }
  VXT_CHECK(strcmp(vx_event_type_name(VX_EVENT_T1), "t1") == 0 &&
                strcmp(vx_event_type_name((vx_event_type)99), "unknown") == 0,
            "event type names");
  vx_network_destroy(net);
  vx_network_destroy(copy);
}

/* Acceptance 2: a forced T1 and the reverse T1 restore the topology and,
 * after relaxation, the positions. */
static void test_forced_t1_reverse(void)
{
  vx_network *net, *ref, *mid;
  vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
  vx_event ev;
  long A, B, C, D;
  size_t b = 7;
  double d;
  vx_status st;
  vx_network_create_hexagonal(&net, 6, 6, NULL);
  VXT_STATUS(relax(net, 1e-12, &rs), VX_OK, "hexagonal ground state relaxes");
  vx_network_clone(&ref, net);
  t1_cells(net, b, &A, &B, &C, &D);
  VXT_STATUS(vx_network_t1(net, b, 1, 0.2, 1.5), VX_OK, "forced T1");
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants after the forced T1");
  VXT_CHECK(!share_bond(net, cell_index(net, A), cell_index(net, B)) &&
                share_bond(net, cell_index(net, C), cell_index(net, D)),
            "A, B lost their bond; C, D share one");
  VXT_CHECK(vx_network_cell_sides(net, cell_index(net, A)) == 5 &&
                vx_network_cell_sides(net, cell_index(net, C)) == 7,
            "hexagons became 5- and 7-sided");
  VXT_CHECK(vx_network_event_count(net) == 1, "one event logged");
  vx_network_event(net, 0, &ev);
  /* turn +1: the bond turns counter-clockwise, C (m's third cell) is now on
   * the left of m -> n */
  VXT_CHECK(ev.type == VX_EVENT_T1 && ev.time == 1.5 && ev.cells_before[0] == A &&
                ev.cells_before[1] == B && ev.cells_after[0] == C && ev.cells_after[1] == D,
            "T1 event: A|B -> C|D (C on the left of m -> n)");
  /* the ends sit at P +- 0.1 u: round-off of a few ulps of the positions */
  VXT_NEAR(vx_network_bond(net, b, NULL, NULL, NULL), 0.2, 1e-14, "new bond length");
  st = relax(net, 1e-12, &rs);
  VXT_STATUS(st, VX_OK, "the T1'd network relaxes");
  vx_network_clone(&mid, net);
  printf("  after T1 + relax: new bond length %.6f, energy %.9f vs %.9f\n",
         vx_network_bond(net, b, NULL, NULL, NULL), vx_network_energy(net),
         vx_network_energy(ref));
  VXT_STATUS(vx_network_t1(net, b, -1, 0.2, 2.5), VX_OK, "reverse T1 on the same bond");
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants after the reverse T1");
  VXT_CHECK(same_topology(net, ref), "the original topology is restored");
  VXT_STATUS(relax(net, 1e-12, &rs), VX_OK, "relaxes back");
  d = vxt_distance(net, ref);
  /* Newton stops at max force 1e-12; the softest non-translational mode of
   * a 6x6 network has stiffness ~1e-2, so positions agree to ~1e-10 */
  VXT_CHECK(d < 1e-9, "original positions restored: max |dR| = %.3g < 1e-9", d);
  vx_network_destroy(net);
  vx_network_destroy(ref);
  vx_network_destroy(mid);
}

/* ---------------------------------------------------------------------- */
/* Acceptance 3: the split rule on a hand-made 4-fold vertex               */

/* The test's own construction of a split of the point P where both ends of
 * bond b sit: m moves to P + (len/2) u, n to P - (len/2) u, with u the sum
 * of the unit vectors from P to m's other neighbours minus those to n's
 * (docs/topology.md), computed from the arrays directly. */
static void place_split(vx_network *net, size_t b, double len)
{
  int m = net->bond_v[2 * b], n = net->bond_v[2 * b + 1];
  double l[2], P[2], u[2] = {0, 0}, nu, *xy = malloc(2 * net->nv * sizeof(double));
  size_t bb;
  vx__bond_vector(net, (int)b, l);
  P[0] = net->pos[2 * m] + 0.5 * l[0];
  P[1] = net->pos[2 * m + 1] + 0.5 * l[1];
  /* vectors from P: to m's neighbour x, R_m + l_mx - P = l_mx - l/2; to n's
   * neighbour y, l/2 + l_ny */
  for (bb = 0; bb < net->nb; bb++) {
    double lb[2], a[2], e;
    int q;
    if (bb == b) continue;
    vx__bond_vector(net, (int)bb, lb);
    for (q = 0; q < 2; q++) {
      int v = net->bond_v[2 * bb + q];
      double sg = q == 0 ? 1.0 : -1.0; /* vector from v to the other end */
      if (v != m && v != n) continue;
      a[0] = sg * lb[0] + (v == m ? -0.5 * l[0] : 0.5 * l[0]);
      a[1] = sg * lb[1] + (v == m ? -0.5 * l[1] : 0.5 * l[1]);
      e = hypot(a[0], a[1]);
      u[0] += (v == m ? 1.0 : -1.0) * a[0] / e;
      u[1] += (v == m ? 1.0 : -1.0) * a[1] / e;
    }
  }
  nu = hypot(u[0], u[1]);
  u[0] /= nu;
  u[1] /= nu;
  memcpy(xy, net->pos, 2 * net->nv * sizeof(double));
  xy[2 * m] = P[0] + 0.5 * len * u[0];
  xy[2 * m + 1] = P[1] + 0.5 * len * u[1];
  /* n in m's frame is P - l/2 + ..., i.e. its own frame minus h k */
  xy[2 * n] = P[0] - 0.5 * len * u[0] - net->h[0] * net->bond_k[2 * b] - net->h[1] * net->bond_k[2 * b + 1];
  xy[2 * n + 1] = P[1] - 0.5 * len * u[1] - net->h[2] * net->bond_k[2 * b] - net->h[3] * net->bond_k[2 * b + 1];
  vx_network_set_positions(net, xy);
  free(xy);
}

/* Separating force (F_m - F_n).(R_m - R_n)/|R_m - R_n| of bond b, from the
 * public gradient. */
static double separating_force(const vx_network *net, size_t b)
{
  size_t m, n;
  double *g = malloc(2 * vx_network_vertex_count(net) * sizeof(double)), l[2], len, s;
  vx_network_bond(net, b, &m, &n, NULL);
  vx_network_gradient(net, g);
  vx__bond_vector(net, (int)b, l);
  len = hypot(l[0], l[1]);
  /* F = -g, R_m - R_n = -l */
  s = ((g[2 * m] - g[2 * n]) * l[0] + (g[2 * m + 1] - g[2 * n + 1]) * l[1]) / len;
  free(g);
  return s;
}

/* Separating forces of the two splits of the 4-fold vertex made by merging
 * bond b of net, for a new bond of tension lambda and length len:
 * *s_old restores the old topology, *s_new is the T1. */
static void split_forces(const vx_network *net, size_t b, double len, double lambda,
                         double *s_old, double *s_new)
{
  vx_network *a, *c;
  vx_network_clone(&a, net);
  vx_network_clone(&c, net);
  place_split(a, b, len);
  vx_network_set_tension(a, b, lambda);
  *s_old = separating_force(a, b);
  vx_network_t1(c, b, 1, 0.3, 0); /* the T1 topology; geometry set below */
  place_split(c, b, len);
  vx_network_set_tension(c, b, lambda);
  *s_new = separating_force(c, b);
  vx_network_destroy(a);
  vx_network_destroy(c);
}

/* Topology options of the split tests: no extrusion (a_min 0), no
 * division (constant_cell_number 0), new bonds with the tension lambda0
 * exactly (no noise) and, unless l_new is 0, of length l_new. */
static void split_options(vx_topology_options *o, double l_new, double lambda0)
{
  vx_topology_options_init(o);
  if (l_new != 0) o->l_new = l_new;
  o->a_min = 0;
  o->constant_cell_number = 0;
  o->delta_lambda = 0;
  o->lambda0 = lambda0;
}

/* Run the library's merge + split on bond b (shrunk below l_t1) with the
 * new-bond tension lambda; returns the type of the split event, or -1 if
 * the 4-fold vertex stayed. */
static int library_split(const vx_network *net0, size_t b, double len, double lambda,
                         vx_network **out)
{
  vx_network *net;
  vx_topology_options o;
  vx_event_counts cnt;
  vx_event ev;
  int changed, type = -1;
  vx_network_clone(&net, net0);
  split_options(&o, len, lambda);
  o.l_t1 = 0.01;
  memset(&cnt, 0, sizeof cnt);
  vx_network_set_bond_length(net, b, 0.004);
  VXT_STATUS(vx_topology_apply(net, &o, NULL, NULL, 0, &cnt, &changed), VX_OK, "merge + split test");
  VXT_CHECK(cnt.merges == 1 && changed, "exactly the shrunk bond merged");
  if (vx_network_event_count(net) >= 2) {
    vx_network_event(net, 1, &ev);
    type = (int)ev.type;
  }
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants after merge + split");
  if (out) *out = net;
  else vx_network_destroy(net);
  return type;
}

static int split_case(const vx_network *net0, size_t b, const char *what)
{
  const double len = 0.02;
  double s_old, s_new, s_old1, s_new1, lam, smax, smin;
  int want, got;
  vx_network *res;
  split_forces(net0, b, len, 0.0, &s_old, &s_new);
  split_forces(net0, b, len, 0.1, &s_old1, &s_new1);
  printf("  %s: separating forces at lambda = 0: old way %.6f, T1 %.6f\n", what, s_old, s_new);
  /* the new bond's tension pulls its ends together with 2 lambda
   * (exactly linear); checks the test's own construction (round-off) */
  VXT_NEAR(s_old - s_old1, 0.2, 1e-12, "separating force linear in lambda (old way)");
  VXT_NEAR(s_new - s_new1, 0.2, 1e-12, "separating force linear in lambda (T1)");
  smax = fmax(s_old, s_new);
  smin = fmin(s_old, s_new);
  want = s_new > s_old ? VX_EVENT_T1 : VX_EVENT_T1_REVERTED;
  VXT_CHECK(smax - smin > 1e-3, "%s: the two splits differ (%.4g vs %.4g)", what, s_old, s_new);
  /* only the stronger split separates: lambda halfway between the two
   * thresholds s/2 */
  lam = 0.25 * (s_old + s_new);
  got = library_split(net0, b, len, lam, &res);
  VXT_CHECK(got == want, "%s, lambda %.4f (only one separates): the library picks %s (got %d)",
            what, lam, vx_event_type_name((vx_event_type)want), got);
  {
    /* and it builds exactly the test's geometry: the split vertices sit
     * where place_split() puts them (round-off of the midpoint only) */
    vx_network *ref;
    vx_network_clone(&ref, net0);
    if (want == VX_EVENT_T1) vx_network_t1(ref, b, 1, 0.3, 0);
    place_split(ref, b, len);
    vx_network_set_tension(ref, b, lam);
    VXT_CHECK(count_high_order(res) == 0, "no high-order vertex left");
    VXT_NEAR(vx_network_energy(res), vx_network_energy(ref), 1e-12,
             "the library's split is the test's construction (same W)");
    if (want == VX_EVENT_T1_REVERTED)
      VXT_CHECK(same_layout(res, net0, b) && res->tension[b] == lam,
                "%s: split back the old way, with the old indices (the new bond is bond %zu)",
                what, b);
    vx_network_destroy(ref);
  }
  vx_network_destroy(res);
  /* neither separates: the 4-fold vertex stays */
  lam = 0.5 * smax + 0.01;
  got = library_split(net0, b, len, lam, &res);
  VXT_CHECK(got == -1 && count_high_order(res) == 1,
            "%s, lambda %.4f (neither separates): the 4-fold vertex stays", what, lam);
  {
    /* re-tested by the next pass: still stays (same state, same answer) */
    vx_topology_options o;
    vx_event_counts cnt;
    int changed;
    split_options(&o, len, lam);
    memset(&cnt, 0, sizeof cnt);
    VXT_STATUS(vx_topology_apply(res, &o, NULL, NULL, 1, &cnt, &changed), VX_OK, "re-test");
    VXT_CHECK(!changed && count_high_order(res) == 1, "re-tested at the same state: stays");
    o.lambda0 = 0.25 * (s_old + s_new);
    VXT_STATUS(vx_topology_apply(res, &o, NULL, NULL, 2, &cnt, &changed), VX_OK, "re-test");
    VXT_CHECK(changed && count_high_order(res) == 0 && (cnt.t1 + cnt.t1_reverted) == 1,
              "re-tested with a weaker new bond: splits");
  }
  vx_network_destroy(res);
  /* both separate: the larger separating force wins */
  lam = 0.5 * smin - 0.01;
  got = library_split(net0, b, len, lam, NULL);
  VXT_CHECK(got == want, "%s, lambda %.4f (both separate): the larger force wins (%s)", what,
            lam, vx_event_type_name((vx_event_type)want));
  return want;
}

static void test_split_rule(void)
{
  vx_network *net;
  vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
  vxt_rng r = {11};
  size_t b;
  int seen[6] = {0};
  vx_network_create_hexagonal(&net, 6, 6, NULL);
  /* case 1: the hexagonal ground state; by symmetry the splits are not
   * equivalent (the T1 split is perpendicular to the lattice bond) */
  seen[split_case(net, 20, "hexagonal")] = 1;
  /* case 2: random tensions make the two splits' forces different again */
  for (b = 0; b < net->nb; b++) vx_network_set_tension(net, b, 0.12 + 0.02 * vxt_normal(&r));
  VXT_STATUS(relax(net, 1e-12, &rs), VX_OK, "noisy 6x6 relaxes");
  seen[split_case(net, 20, "noisy, bond 20")] = 1;
  seen[split_case(net, 33, "noisy, bond 33")] = 1;
  vx_network_destroy(net);
  /* case 3: a box compressed along y and stretched along x: for a
   * vertical bond the T1 (horizontal new bond) now separates more than
   * the old way, so both orderings are covered */
  {
    vx_tensor F = {1.6, 0, 0, 1 / 1.6};
    size_t bv = (size_t)-1;
    vx_network_create_hexagonal(&net, 6, 6, NULL);
    vx_network_deform(net, &F);
    VXT_STATUS(relax(net, 1e-12, &rs), VX_OK, "stretched network relaxes");
    for (b = 0; b < net->nb && bv == (size_t)-1; b++) {
      double l[2];
      vx__bond_vector(net, (int)b, l);
      if (fabs(l[1]) > 3 * fabs(l[0])) bv = b;
    }
    seen[split_case(net, bv, "stretched box, vertical bond")] = 1;
    vx_network_destroy(net);
  }
  VXT_CHECK(seen[VX_EVENT_T1] && seen[VX_EVENT_T1_REVERTED],
            "cases where the T1 wins and cases where the old way wins were both tested");
}

/* ---------------------------------------------------------------------- */
/* Acceptance 5: T1 on bonds crossing the periodic boundary                */

/* Store bond b the other way round (n -> m, shift -k): the same geometry,
 * so that both signs of every image shift can be tested. */
static void flip_bond(vx_network *net, size_t b)
{
  size_t p;
  int t = net->bond_v[2 * b];
  net->bond_v[2 * b] = net->bond_v[2 * b + 1];
  net->bond_v[2 * b + 1] = t;
  net->bond_k[2 * b] = -net->bond_k[2 * b];
  net->bond_k[2 * b + 1] = -net->bond_k[2 * b + 1];
  for (p = 0; p < net->cell_start[net->nc]; p++)
    if (VX_EDGE_BOND(net->cell_edge[p]) == (int)b) net->cell_edge[p] ^= 1;
}

/* A bond whose shift is (sx, sy) in sign (0 = zero), made by flipping a
 * bond of the opposite sign if needed; (size_t)-1 if none exists. */
static size_t crossing_bond(vx_network *net, int sx, int sy)
{
  size_t b;
  int pass;
  for (pass = 0; pass < 2; pass++)
    for (b = 0; b < net->nb; b++) {
      int kx = net->bond_k[2 * b], ky = net->bond_k[2 * b + 1], f = pass ? -1 : 1;
      if ((kx * f > 0) - (kx * f < 0) == sx && (ky * f > 0) - (ky * f < 0) == sy) {
        if (pass) flip_bond(net, b);
        return b;
      }
    }
  return (size_t)-1;
}

/* Forced T1 of bond b and its reverse: invariants, topology and (after
 * relaxation) positions restored. */
static void t1_round_trip(const vx_network *net0, size_t b, const char *what)
{
  vx_network *net;
  vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
  long A, B, C, D;
  double d;
  vx_network_clone(&net, net0);
  t1_cells(net, b, &A, &B, &C, &D);
  VXT_STATUS(vx_network_t1(net, b, 1, 0.2, 0), VX_OK, what);
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants after the T1");
  VXT_CHECK(share_bond(net, cell_index(net, C), cell_index(net, D)) &&
                !share_bond(net, cell_index(net, A), cell_index(net, B)),
            "%s: neighbours exchanged (shift now (%d, %d))", what, net->bond_k[2 * b],
            net->bond_k[2 * b + 1]);
  /* the T1'd state need not be a minimum (the new bond may shrink back to
   * zero): a weak new bond makes it one; the tension is restored below */
  vx_network_set_tension(net, b, 0.02);
  VXT_STATUS(relax(net, 1e-12, &rs), VX_OK, "relaxes after the T1");
  VXT_STATUS(vx_network_t1(net, b, -1, 0.2, 0), VX_OK, "reverse T1");
  vx_network_set_tension(net, b, net0->tension[b]);
  VXT_CHECK(same_topology(net, net0), "%s: topology restored", what);
  VXT_STATUS(relax(net, 1e-12, &rs), VX_OK, "relaxes after the reverse T1");
  d = vxt_distance(net, net0);
  VXT_CHECK(d < 1e-9, "%s: positions restored, max |dR| = %.3g < 1e-9", what, d);
  vx_network_destroy(net);
}

/* The automatic path on a crossing bond: shrink, merge, split, relax. */
static void auto_t1_crossing(const vx_network *net0, size_t b, const char *what)
{
  vx_network *net;
  vx_topology_options o;
  vx_event_counts cnt;
  vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
  int changed, round;
  vx_status st = VX_OK;
  vx_network_clone(&net, net0);
  split_options(&o, 0, 0.0); /* a tension-free new bond: some split separates */
  memset(&cnt, 0, sizeof cnt);
  VXT_STATUS(vx_network_set_bond_length(net, b, 0.005), VX_OK, "shrink the crossing bond");
  VXT_STATUS(vx_topology_apply(net, &o, NULL, NULL, 0, &cnt, &changed), VX_OK, what);
  VXT_CHECK(cnt.merges == 1 && cnt.t1 + cnt.t1_reverted == 1,
            "%s: merged and split in one pass (t1 %zu, reverted %zu)", what, cnt.t1,
            cnt.t1_reverted);
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants after merge + split across the boundary");
  if (cnt.t1_reverted == 1) {
    double d[2], d0[2];
    vx__bond_vector(net, (int)b, d);
    vx__bond_vector(net0, (int)b, d0);
    VXT_CHECK(same_layout(net, net0, b) && d[0] * d0[0] + d[1] * d0[1] > 0,
              "%s: split back with the old indices and the bond's old direction", what);
  }
  for (round = 0; round < 10; round++) {
    st = relax(net, 1e-10, &rs);
    vx_topology_apply(net, &o, NULL, NULL, 0, &cnt, &changed);
    if (!changed && st == VX_OK) break;
  }
  VXT_STATUS(st, VX_OK, "relaxes after the automatic T1 across the boundary");
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants after relaxation");
  vx_network_destroy(net);
}

/* Translate the whole network so that the midpoint of bond b sits at the
 * box corner: after wrapping, a slanted bond crosses both boundaries. */
static void straddle_corner(vx_network *net, size_t b)
{
  double *xy = malloc(2 * net->nv * sizeof(double)), l[2], mx, my;
  size_t v;
  vx__bond_vector(net, (int)b, l);
  mx = net->pos[2 * net->bond_v[2 * b]] + 0.5 * l[0];
  my = net->pos[2 * net->bond_v[2 * b] + 1] + 0.5 * l[1];
  vx_network_get_positions(net, xy);
  for (v = 0; v < net->nv; v++) {
    xy[2 * v] -= mx;
    xy[2 * v + 1] -= my;
  }
  vx_network_set_positions(net, xy);
  free(xy);
}

static void periodic_cases(vx_network *net, const char *box)
{
  static const int dirs[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}};
  int k, found = 0;
  char what[160];
  for (k = 0; k < 6; k++) {
    size_t b = crossing_bond(net, dirs[k][0], dirs[k][1]);
    if (b == (size_t)-1) continue;
    found++;
    snprintf(what, sizeof what, "%s box, bond %zu with shift (%d, %d)", box, b,
             net->bond_k[2 * b], net->bond_k[2 * b + 1]);
    t1_round_trip(net, b, what);
    auto_t1_crossing(net, b, what);
  }
  VXT_CHECK(found >= 4, "%s box: bonds crossing in +x, -x, +y, -y tested (%d kinds)", box, found);
  {
    /* a bond across the corner, shift (+-1, +-1), stored both ways */
    size_t b, bs = (size_t)-1;
    int pass;
    for (b = 0; b < net->nb && bs == (size_t)-1; b++) {
      double l[2];
      vx__bond_vector(net, (int)b, l);
      if (fabs(l[0]) > 0.2 * fabs(l[1]) && fabs(l[1]) > 0.2 * fabs(l[0])) bs = b;
    }
    straddle_corner(net, bs);
    for (pass = 0; pass < 2; pass++) {
      int kx = net->bond_k[2 * bs], ky = net->bond_k[2 * bs + 1];
      VXT_CHECK(kx != 0 && ky != 0, "%s box: bond %zu crosses the corner, shift (%d, %d)", box, bs,
                kx, ky);
      snprintf(what, sizeof what, "%s box, bond %zu across the corner, shift (%d, %d)", box, bs,
               kx, ky);
      t1_round_trip(net, bs, what);
      auto_t1_crossing(net, bs, what);
      flip_bond(net, bs);
    }
  }
}

static void test_periodic(void)
{
  vx_network *net;
  vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
  vx_tensor F = {1, 0.3, 0, 1}, G = {1.05, 0.2, 0.15, 0.97};
  vx_network_create_hexagonal(&net, 6, 6, NULL);
  periodic_cases(net, "rectangular");
  /* Lees-Edwards-like skew s = 0.3 Ly */
  VXT_STATUS(vx_network_deform(net, &F), VX_OK, "skew the box");
  VXT_STATUS(relax(net, 1e-12, &rs), VX_OK, "skewed network relaxes");
  periodic_cases(net, "skewed");
  /* a general box with h_yx != 0 */
  VXT_STATUS(vx_network_deform(net, &G), VX_OK, "general affine box");
  VXT_STATUS(relax(net, 1e-12, &rs), VX_OK, "general box relaxes");
  VXT_CHECK(net->h[2] != 0, "h_yx = %g != 0", net->h[2]);
  periodic_cases(net, "general");
  vx_network_destroy(net);
  {
    /* the automatic full T1 (merge, then the split into the new pairing)
     * on vertical bonds crossing the y boundary either way: in a box
     * stretched along x their T1 separates more than the old way */
    vx_tensor S = {1.6, 0, 0, 1 / 1.6};
    int dir;
    vx_network_create_hexagonal(&net, 6, 6, NULL);
    vx_network_deform(net, &S);
    VXT_STATUS(relax(net, 1e-12, &rs), VX_OK, "stretched network relaxes");
    size_t bv = (size_t)-1, b, v;
    for (b = 0; b < net->nb && bv == (size_t)-1; b++) {
      double l[2];
      vx__bond_vector(net, (int)b, l);
      if (fabs(l[1]) > 3 * fabs(l[0])) bv = b;
    }
    {
      /* translate everything so that this vertical bond straddles y = 0:
       * after wrapping it crosses the boundary (shift (0, +-1)) */
      double *xy = malloc(2 * net->nv * sizeof(double)), l[2];
      double ymid = net->pos[2 * net->bond_v[2 * bv] + 1];
      vx__bond_vector(net, (int)bv, l);
      ymid += 0.5 * l[1];
      vx_network_get_positions(net, xy);
      for (v = 0; v < net->nv; v++) xy[2 * v + 1] -= ymid;
      vx_network_set_positions(net, xy);
      free(xy);
    }
    for (dir = 1; dir >= -1; dir -= 2) {
      char what[96];
      if (net->bond_k[2 * bv + 1] != dir) flip_bond(net, bv);
      b = net->bond_k[2 * bv] == 0 && net->bond_k[2 * bv + 1] == dir ? bv : (size_t)-1;
      snprintf(what, sizeof what, "stretched box, bond %zu crossing with shift (0, %d)", b, dir);
      VXT_CHECK(b != (size_t)-1 && split_case(net, b, what) == VX_EVENT_T1,
                "%s: the automatic T1 across the boundary is a full T1", what);
    }
    vx_network_destroy(net);
  }
}

/* ---------------------------------------------------------------------- */
/* Extrusion and division                                                  */

/* 1 if the ring of cell ids goes once counter-clockwise around point p. */
static int ring_ccw(const vx_network *net, const long *ring, size_t n, const double p[2])
{
  double turn = 0, inv[4], det = net->h[0] * net->h[3] - net->h[1] * net->h[2];
  double prev = 0;
  size_t k;
  inv[0] = net->h[3] / det;
  inv[1] = -net->h[1] / det;
  inv[2] = -net->h[2] / det;
  inv[3] = net->h[0] / det;
  for (k = 0; k <= n; k++) {
    size_t c = cell_index(net, ring[k % n]), nn = vx_network_cell_sides(net, c), j;
    double *xy = malloc(2 * nn * sizeof(double)), cx = 0, cy = 0, dx, dy, f0, f1, ang;
    vx_network_cell_polygon(net, c, nn, NULL, xy);
    for (j = 0; j < nn; j++) {
      cx += xy[2 * j] / (double)nn;
      cy += xy[2 * j + 1] / (double)nn;
    }
    free(xy);
    dx = cx - p[0];
    dy = cy - p[1];
    f0 = round(inv[0] * dx + inv[1] * dy);
    f1 = round(inv[2] * dx + inv[3] * dy);
    dx -= net->h[0] * f0 + net->h[1] * f1;
    dy -= net->h[2] * f0 + net->h[3] * f1;
    ang = atan2(dy, dx);
    if (k) {
      double d = ang - prev;
      while (d > M_PI) d -= 2 * M_PI;
      while (d < -M_PI) d += 2 * M_PI;
      turn += d;
    }
    prev = ang;
  }
  return fabs(turn - 2 * M_PI) < 1e-6;
}

static void resolve(vx_network *net, const vx_topology_options *o, vxt_rng *r, int rounds,
                    vx_event_counts *cnt, vx_status *last)
{
  int k, changed = 1;
  vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
  *last = VX_OK;
  for (k = 0; k < rounds; k++) {
    *last = relax(net, 1e-10, &rs);
    vx_topology_apply(net, o, uniform_cb, r, k, cnt, &changed);
    if (!changed && *last == VX_OK) break;
  }
}

static void test_extrusion(void)
{
  vx_network *net;
  vx_event ev;
  vx_topology_options o;
  vx_event_counts cnt;
  vx_status st;
  vxt_rng r = {5};
  size_t c = 14, v, nc, k;
  long id, nbr[6];
  int nn = 0;
  vx_network_create_hexagonal(&net, 6, 6, NULL);
  nc = net->nc;
  id = net->cid[c];
  for (k = 0; k < net->nc; k++)
    if (k != c && share_bond(net, k, c)) nbr[nn++] = net->cid[k];
  VXT_STATUS(vx_network_extrude(net, c, 3.0, &v), VX_OK, "extrude a hexagon");
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants after the extrusion");
  VXT_CHECK(net->nc == nc - 1 && cell_index(net, id) == (size_t)-1, "one cell fewer, id gone");
  VXT_CHECK(vx_network_vertex_degree(net, v) == 6, "new vertex has degree 6 (= neighbours)");
  vx_network_event(net, 0, &ev);
  VXT_CHECK(ev.type == VX_EVENT_EXTRUSION && ev.cells_before[0] == id && ev.ring_size == 6 &&
                ev.vertices_after[0] == net->vid[v],
            "extrusion event: cell, new vertex, 6 neighbours");
  {
    int all = 1, j;
    for (k = 0; k < 6; k++) {
      int in = 0;
      for (j = 0; j < nn; j++) in |= nbr[j] == ev.ring[k];
      all &= in && share_bond(net, cell_index(net, ev.ring[k]), cell_index(net, ev.ring[(k + 1) % 6]));
    }
    VXT_CHECK(nn == 6 && all, "ring = the neighbours, consecutive ones sharing a bond");
    VXT_CHECK(ring_ccw(net, ev.ring, 6, &net->pos[2 * v]), "ring is counter-clockwise");
  }
  /* resolve the 6-fold vertex by the split rule, relaxing in between */
  vx_topology_options_init(&o);
  o.a_min = 0;
  o.constant_cell_number = 0;
  memset(&cnt, 0, sizeof cnt);
  resolve(net, &o, &r, 30, &cnt, &st);
  VXT_STATUS(st, VX_OK, "force balance after resolving the extrusion vertex");
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants");
  printf("  6-fold vertex: %zu splits, %zu T1, %zu merges; %zu high-order vertices left\n",
         cnt.splits, cnt.t1, cnt.merges, count_high_order(net));
  VXT_CHECK(cnt.splits >= 1, "the extrusion vertex was split (%zu splits)", cnt.splits);
  vx_network_destroy(net);
}

static void test_division(void)
{
  vx_network *net;
  vx_event ev;
  size_t c = 9, nc, nb, k, L, R;
  double area, a0;
  long id, next;
  vx_network_create_hexagonal(&net, 6, 6, NULL);
  vx_network_set_cell_mechanics(net, c, 1.5, 1.25, 0.05);
  nc = net->nc;
  nb = net->nb;
  id = net->cid[c];
  next = net->next_cell_id;
  area = vx_network_cell_area(net, c);
  VXT_STATUS(vx_network_divide(net, c, 0.3, 0.07, 4.0), VX_OK, "divide a hexagon at 0.3 rad");
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants after the division");
  L = c;
  R = net->nc - 1;
  VXT_CHECK(net->nc == nc + 1 && net->nb == nb + 3 && net->cid[L] == next &&
                net->cid[R] == next + 1 && cell_index(net, id) == (size_t)-1,
            "two daughters with fresh ids, mother's id retired, 3 bonds more");
  /* the daughters tile the mother: sum of areas to round-off */
  VXT_NEAR(vx_network_cell_area(net, L) + vx_network_cell_area(net, R), area, 1e-13,
           "daughter areas sum to the mother's");
  vx_network_cell_mechanics(net, R, NULL, &a0, NULL);
  VXT_NEAR(a0, 1.25, 0, "daughter keeps the mother's A0");
  VXT_NEAR(vx_network_tension(net, net->nb - 1), 0.07, 0, "new bond has the given tension");
  VXT_CHECK(share_bond(net, L, R), "daughters share the new bond");
  vx_network_event(net, 0, &ev);
  VXT_CHECK(ev.type == VX_EVENT_DIVISION && ev.cells_before[0] == id && ev.cells_after[0] == next &&
                ev.cells_after[1] == next + 1 && ev.ring_size == 6 && ev.time == 4.0,
            "division event");
  {
    /* ring semantics: ring[1..cut-1] border the right daughter only,
     * ring[cut+1..] the left only, ring[0] and ring[cut] both */
    int ok = ev.ring_cut > 0 && ev.ring_cut < ev.ring_size;
    for (k = 0; k < ev.ring_size && ok; k++) {
      size_t ci = cell_index(net, ev.ring[k]);
      int l = share_bond(net, ci, L), rr = share_bond(net, ci, R);
      if (k == 0 || k == ev.ring_cut) ok = l && rr;
      else if (k < ev.ring_cut) ok = rr && !l;
      else ok = l && !rr;
    }
    VXT_CHECK(ok, "division ring: which neighbours border which daughter (cut at %zu)", ev.ring_cut);
  }
  {
    /* a cut through a vertex exactly (pi/2 hits the top corner of a
     * pointy-top hexagon) is moved 10% along the edge: no short bond */
    size_t c2 = 20, b, m, n;
    double lmin = 1e9, side = vx_network_bond(net, (size_t)VX_EDGE_BOND(net->cell_edge[net->cell_start[c2]]), NULL, NULL, NULL);
    VXT_STATUS(vx_network_divide(net, c2, M_PI / 2, 0.12, 5.0), VX_OK, "cut through a corner");
    VXT_STATUS(vx_network_check(net), VX_OK, "invariants after the corner cut");
    vx_network_event(net, 1, &ev);
    for (b = 0; b < net->nb; b++) {
      vx_network_bond(net, b, &m, &n, NULL);
      if (net->vid[m] == ev.vertices_after[0] || net->vid[n] == ev.vertices_after[0] ||
          net->vid[m] == ev.vertices_after[1] || net->vid[n] == ev.vertices_after[1])
        lmin = fmin(lmin, vx_network_bond(net, b, NULL, NULL, NULL));
    }
    /* 10% of the side, to round-off */
    VXT_CHECK(lmin >= 0.1 * side * (1 - 1e-9), "bonds at the cut points %.4f >= 10%% of the side %.4f",
              lmin, side);
  }
  vx_network_destroy(net);
}

/* Reduce cell c to a triangle by forced T1s on its bonds. */
static void make_triangle(vx_network *net, size_t c)
{
  size_t p, tries;
  for (tries = 0; tries < 6 && vx_network_cell_sides(net, c) > 3; tries++)
    for (p = net->cell_start[c]; p < net->cell_start[c + 1]; p++)
      if (vx_network_t1(net, (size_t)VX_EDGE_BOND(net->cell_edge[p]), 1, 0.2, 0) == VX_OK) break;
}

/* Regression: a triangle whose bond collapsed (area ~1e-16, far from the
 * origin) must be extrudable. The centroid used to be computed from
 * absolute coordinates, where the shoelace sum cancels to <= 0, and the
 * extrusion was refused: force balance then failed for ever (seen in an
 * 8x8 stress run). */
static void test_collapsed_triangle(void)
{
  static const size_t cells[] = {33, 35, 29, 23, 27, 21, 34, 28};
  size_t i, ok_extrude = 0, ok_pass = 0, n = sizeof cells / sizeof cells[0];
  double amax = 0;
  for (i = 0; i < n; i++) {
    vx_network *net, *copy;
    vx_topology_options o;
    vx_event_counts cnt;
    size_t c = cells[i], b, v;
    double a;
    int changed;
    vx_network_create_hexagonal(&net, 6, 6, NULL);
    make_triangle(net, c);
    b = (size_t)VX_EDGE_BOND(net->cell_edge[net->cell_start[c]]);
    vx_network_set_bond_length(net, b, 1e-15);
    a = vx_network_cell_area(net, c);
    if (vx_network_cell_sides(net, c) != 3 || !(a > 0) || vx_network_check(net) != VX_OK) {
      vx_network_destroy(net);
      continue;
    }
    amax = fmax(amax, a);
    vx_network_clone(&copy, net);
    if (vx_network_extrude(copy, c, 0, &v) == VX_OK && vx_network_check(copy) == VX_OK)
      ok_extrude++;
    vx_topology_options_init(&o);
    o.constant_cell_number = 0;
    o.delta_lambda = 0;
    memset(&cnt, 0, sizeof cnt);
    if (vx_topology_apply(net, &o, NULL, NULL, 0, &cnt, &changed) == VX_OK && cnt.extrusions == 1)
      ok_pass++;
    vx_network_destroy(net);
    vx_network_destroy(copy);
  }
  VXT_CHECK(amax < 1e-14, "collapsed triangles (areas up to %.3g)", amax);
  VXT_CHECK(ok_extrude == n && ok_pass == n,
            "every collapsed triangle is extruded, by vx_network_extrude (%zu/%zu) and by a "
            "pass (%zu/%zu)",
            ok_extrude, n, ok_pass, n);
}

/* A cell made small (tiny A0, contractile bonds) and the thresholds that
 * catch it. */
static vx_network *small_cell_network(size_t *cell)
{
  vx_network *net;
  vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
  size_t c = 27, p;
  vx_network_create_hexagonal(&net, 8, 8, NULL);
  vx_network_set_cell_mechanics(net, c, 1.0, 0.05, 0.04);
  for (p = net->cell_start[c]; p < net->cell_start[c + 1]; p++)
    vx_network_set_tension(net, (size_t)VX_EDGE_BOND(net->cell_edge[p]), 0.2);
  relax(net, 1e-10, &rs);
  *cell = c;
  return net;
}

static void test_constant_cell_number(void)
{
  vx_network *net;
  vx_topology_options o;
  vx_event_counts cnt;
  vx_event ev;
  vx_status st;
  vxt_rng r = {77};
  size_t c, nc, k, first_div = 0, last_ext = 0;
  int changed;
  long id;
  double a;
  net = small_cell_network(&c);
  a = vx_network_cell_area(net, c);
  id = net->cid[c];
  nc = net->nc;
  printf("  small cell: area %.4f\n", a);
  vx_topology_options_init(&o);
  o.a_min = a + 0.01;
  memset(&cnt, 0, sizeof cnt);
  VXT_STATUS(vx_topology_apply(net, &o, uniform_cb, &r, 7.0, &cnt, &changed), VX_OK,
             "constant cell number pass");
  VXT_CHECK(cnt.extrusions == 1 && cnt.divisions == 1 && net->nc == nc,
            "one extrusion, one division, cell count constant (%zu)", net->nc);
  VXT_CHECK(cell_index(net, id) == (size_t)-1, "the small cell is gone");
  for (k = 0; k < vx_network_event_count(net); k++) {
    vx_network_event(net, k, &ev);
    if (ev.type == VX_EVENT_EXTRUSION) last_ext = k;
    if (ev.type == VX_EVENT_DIVISION && !first_div) first_div = k;
  }
  VXT_CHECK(first_div > last_ext, "log order: extrusion, (splits), division");
  resolve(net, &o, &r, 30, &cnt, &st);
  VXT_STATUS(st, VX_OK, "force balance after extrusion + division");
  VXT_CHECK(net->nc == nc, "cell count still %zu", nc);
  VXT_STATUS(vx_network_check(net), VX_OK, "invariants");
  vx_network_destroy(net);
  /* without the constant-cell-number ensemble the cell is just removed */
  net = small_cell_network(&c);
  o.constant_cell_number = 0;
  o.delta_lambda = 0;
  memset(&cnt, 0, sizeof cnt);
  VXT_STATUS(vx_topology_apply(net, &o, NULL, NULL, 0, &cnt, &changed), VX_OK,
             "extrusion only, no random numbers needed");
  VXT_CHECK(cnt.extrusions == 1 && cnt.divisions == 0 && net->nc == nc - 1,
            "one cell fewer without constant cell number");
  vx_network_destroy(net);
}

/* ---------------------------------------------------------------------- */
/* vx_topology_pass: classes reported one by one (issue 17)                */

typedef struct {
  int ncls, cls[4], bad, fail_at; /* fail_at: class whose report returns an error, -1 none */
  size_t nc[4], total;
  const vx_event_counts *counts;
  size_t ext_seen, div_seen;
} class_log;

static vx_status on_class(void *ctx, const vx_network *net, vx_event_class cls, size_t first,
                          size_t count)
{
  class_log *l = ctx;
  size_t i;
  if (l->ncls >= 4) return VX_ERR_INVALID_ARG;
  l->cls[l->ncls] = (int)cls;
  l->nc[l->ncls++] = net->nc;
  /* the class's events are the last entries of the log, all of its class */
  if (first + count != net->log.n_events || count == 0) l->bad++;
  for (i = first; i < first + count; i++)
    if (vx_event_type_class(net->log.events[i].type) != cls) l->bad++;
  if (vx_network_check(net) != VX_OK) l->bad++;
  l->total += count;
  l->ext_seen = l->counts->extrusions;
  l->div_seen = l->counts->divisions;
  return (int)cls == l->fail_at ? VX_ERR_IO : VX_OK;
}

static double half_gaussian(void *ctx)
{
  (void)ctx;
  return 0.5;
}

static double nan_gaussian(void *ctx)
{
  (void)ctx;
  return NAN;
}

static void test_class_reports(void)
{
  vx_network *net, *ref, *copy;
  vx_topology_options o;
  vx_event_counts cnt, cref;
  vxt_rng r1 = {77}, r2 = {77};
  vx_random src = {uniform_cb, NULL, &r1};
  class_log l;
  size_t c, nc, b, fresh = 0;
  int changed = 0;
  vx_status st;
  VXT_CHECK(vx_event_type_class(VX_EVENT_EXTRUSION) == VX_EVENT_CLASS_EXTRUSION &&
                vx_event_type_class(VX_EVENT_DIVISION) == VX_EVENT_CLASS_DIVISION &&
                vx_event_type_class(VX_EVENT_MERGE) == VX_EVENT_CLASS_T1 &&
                vx_event_type_class(VX_EVENT_T1) == VX_EVENT_CLASS_T1 &&
                vx_event_type_class(VX_EVENT_T1_REVERTED) == VX_EVENT_CLASS_T1 &&
                vx_event_type_class(VX_EVENT_SPLIT) == VX_EVENT_CLASS_T1,
            "event classes: extrusion, division, and the T1 class for the rest");
  net = small_cell_network(&c);
  nc = net->nc;
  vx_network_clone(&ref, net);
  vx_topology_options_init(&o);
  o.a_min = vx_network_cell_area(net, c) + 0.01;
  memset(&cnt, 0, sizeof cnt);
  memset(&cref, 0, sizeof cref);
  memset(&l, 0, sizeof l);
  l.fail_at = -1;
  l.counts = &cnt;
  VXT_STATUS(vx_topology_pass(net, &o, &src, 7.0, on_class, &l, &cnt, &changed), VX_OK,
             "pass with class reports");
  VXT_CHECK(l.ncls == 3 && l.cls[0] == VX_EVENT_CLASS_EXTRUSION && l.cls[1] == VX_EVENT_CLASS_T1 &&
                l.cls[2] == VX_EVENT_CLASS_DIVISION && l.bad == 0,
            "reported E, T, C (%d classes), each with its own events as the last log entries, "
            "the network valid at every report (%d problems)", l.ncls, l.bad);
  VXT_CHECK(l.nc[0] == nc - 1 && l.nc[1] == nc - 1 && l.nc[2] == nc && l.ext_seen == 1 &&
                l.div_seen == 1 && l.total == net->log.n_events && changed,
            "the network and the counts at each report are those after its class");
  /* the same pass without reports, from the same stream: the same result */
  VXT_STATUS(vx_topology_apply(ref, &o, uniform_cb, &r2, 7.0, &cref, NULL), VX_OK,
             "the same pass by vx_topology_apply");
  VXT_CHECK(identical(net, ref) && !memcmp(&cnt, &cref, sizeof cnt) &&
                !memcmp(net->log.events, ref->log.events,
                        net->log.n_events * sizeof *net->log.events),
            "reported class by class or at once: bitwise the same network, log and counts");
  vx_network_destroy(net);
  vx_network_destroy(ref);

  /* a report that fails stops the pass after its class */
  net = small_cell_network(&c);
  vx_network_clone(&copy, net);
  memset(&cnt, 0, sizeof cnt);
  memset(&l, 0, sizeof l);
  l.fail_at = VX_EVENT_CLASS_T1;
  l.counts = &cnt;
  r1.s = 77;
  st = vx_topology_pass(net, &o, &src, 7.0, on_class, &l, &cnt, &changed);
  VXT_STATUS(st, VX_ERR_IO, "the T1 class report fails");
  VXT_CHECK(l.ncls == 2 && net->nc == nc - 1 && cnt.extrusions == 1 && cnt.divisions == 0 &&
                changed && vx_network_check(net) == VX_OK,
            "stopped after the failing report: extrusion and splits kept, no division");
  vx_network_destroy(net);

  /* a random source with a gaussian callback: every new bond gets
   * lambda0 + delta_lambda z exactly; a NaN normal is refused atomically */
  net = copy;
  vx_network_clone(&copy, net);
  src.gaussian = half_gaussian;
  r1.s = 77;
  VXT_STATUS(vx_topology_pass(net, &o, &src, 7.0, NULL, NULL, NULL, NULL), VX_OK,
             "pass with a gaussian callback");
  for (b = 0; b < net->nb; b++) fresh += net->tension[b] == o.lambda0 + o.delta_lambda * 0.5;
  VXT_CHECK(fresh >= 2, "%zu new bonds (splits and the division's) with tension lambda0 + "
            "delta_lambda z, z = 0.5 from the callback", fresh);
  src.gaussian = nan_gaussian;
  VXT_STATUS(vx_topology_pass(copy, &o, &src, 7.0, NULL, NULL, NULL, NULL), VX_ERR_INVALID_ARG,
             "a NaN normal");
  src.uniform = NULL;
  src.gaussian = half_gaussian;
  VXT_STATUS(vx_topology_pass(copy, &o, &src, 7.0, NULL, NULL, NULL, NULL), VX_ERR_INVALID_ARG,
             "divisions need uniforms: a source without them is refused");
  VXT_STATUS(vx_topology_pass(copy, &o, NULL, 7.0, NULL, NULL, NULL, NULL), VX_ERR_INVALID_ARG,
             "no source at all");
  vx_network_destroy(net);
  vx_network_destroy(copy);
}

/* The one Gaussian sampler: on a caller's uniforms it reproduces the
 * protocol's normals bitwise when the uniforms are the protocol's
 * generator's (vertex/common.h, vx_random), and it never hangs on a
 * stream that is not random. */
static double gsl_uniform_cb(void *ctx) { return gsl_rng_uniform((gsl_rng *)ctx); }

typedef struct {
  double u;
  long calls;
} const_stream;
static double const_uniform(void *ctx)
{
  const_stream *c = ctx;
  c->calls++;
  return c->u;
}

static void test_gaussian_sampler(void)
{
  gsl_rng *g1 = gsl_rng_alloc(gsl_rng_mt19937), *g2 = gsl_rng_alloc(gsl_rng_mt19937);
  vx_random over = {gsl_uniform_cb, NULL, g2};
  vx_network *net, *twin;
  vx_protocol *p;
  vx_protocol_options o;
  long i, differ = 0, bad = 0, limit = 0, most = 0;
  size_t b;
  gsl_rng_set(g1, 12345);
  gsl_rng_set(g2, 12345);
  for (i = 0; i < 100000; i++) {
    double z1 = vx__gaussian(g1), z2 = 0;
    if (vx__random_gaussian(&over, "test", &z2) != VX_OK || z1 != z2) differ++;
  }
  VXT_CHECK(differ == 0, "10^5 normals of the sampler on mt19937 and on its uniforms through a "
            "callback: bitwise equal (%ld differ)", differ);
  /* the protocol's tension update is that sampler on its generator */
  vx_network_create_hexagonal(&net, 4, 4, NULL);
  vx_network_clone(&twin, net);
  vx_protocol_options_init(&o);
  o.seed = 4242;
  o.topology = 0;
  o.delta_lambda = 0.02;
  vx_protocol_create(&p, net, &o);
  VXT_STATUS(vx_protocol_step(p), VX_OK, "one protocol step");
  gsl_rng_set(g2, 4242);
  VXT_STATUS(vx_network_ou_step(twin, VX_TABLE1_LAMBDA0, 0.02, o.dt, o.tau, &over), VX_OK,
             "vx_network_ou_step on a twin generator's uniforms");
  for (b = 0; b < net->nb && net->tension[b] == twin->tension[b]; b++) continue;
  VXT_CHECK(b == net->nb, "the protocol's tensions after a step = vx_network_ou_step's, bitwise");
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  vx_network_destroy(twin);
  /* constant streams: bounded work, a result or an error, never a hang */
  for (i = 0; i < 1000; i++) {
    const_stream cs = {((double)i + 0.5) / 1000.0, 0};
    vx_random r = {const_uniform, NULL, &cs};
    double z = 0;
    vx_status st = vx__random_gaussian(&r, "test", &z);
    if (st == VX_ERR_INVALID_ARG) limit++;
    else if (st != VX_OK || !isfinite(z)) bad++;
    if (cs.calls > most) most = cs.calls;
  }
  VXT_CHECK(bad == 0 && most <= 256, "1000 constant streams: %ld refused as not random, the "
            "others a finite normal; at most %ld uniforms per draw", limit, most);
  gsl_rng_free(g1);
  gsl_rng_free(g2);
}

/* ---------------------------------------------------------------------- */
/* Acceptance 4: random stress test                                        */

typedef struct stress_result {
  size_t steps, apply_fail, check_fail, relax_fail, count_fail, max_rounds;
  vx_event_counts cnt;
  double seconds;
} stress_result;

/* nx x ny network, tensions redrawn every step by an exact OU step with
 * correlation corr (corr = exp(-dt/tau)), thresholds making events
 * frequent; every pass is checked. Returns the final network. */
static vx_network *stress_run(int nx, int ny, const vx_tensor *F, long steps, double corr,
                              unsigned long long seed, stress_result *res)
{
  vx_network *net;
  vx_solver_options so;
  vx_solver *s;
  vx_topology_options o;
  vxt_rng r = {seed};
  size_t nc0, b;
  long k;
  double t0 = vx__now();
  memset(res, 0, sizeof *res);
  vx_network_create_hexagonal(&net, nx, ny, NULL);
  if (F) vx_network_deform(net, F);
  nc0 = net->nc;
  vx_topology_options_init(&o);
  /* frequent events: l_T1 ten times the default, cells extruded below 30%
   * of A0 (the ground-state cell has area 0.8; at 0.4 the daughters of a
   * division fall below the threshold and extrusions avalanche) */
  o.l_t1 = 0.1;
  o.l_new = 0.2;
  o.a_min = 0.3;
  vx_solver_options_init(&so);
  /* as the protocol does: a bond collapsing below l_T1 stops the
   * relaxation and is merged, instead of being chased to zero length */
  so.stop_bond_length = o.l_t1;
  vx_solver_create(&s, &so);
  for (k = 0; k < steps; k++) {
    int round, changed = 1;
    vx_status st = VX_OK;
    for (b = 0; b < net->nb; b++) {
      double l = net->tension[b];
      net->tension[b] = 0.12 + (l - 0.12) * corr + 0.06 * sqrt(1 - corr * corr) * vxt_normal(&r);
    }
    for (round = 0; round < 50; round++) {
      vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
      vx_status ts;
      st = vx_solver_relax(s, net, &rs);
      ts = vx_topology_apply(net, &o, uniform_cb, &r, (double)k, &res->cnt, &changed);
      if (ts != VX_OK) {
        if (!res->apply_fail++) printf("  step %ld: apply failed: %s\n", k, vx_last_error());
        break;
      }
      if (vx_network_check(net) != VX_OK) {
        if (!res->check_fail++) printf("  step %ld: invariant: %s\n", k, vx_last_error());
        break;
      }
      if (!changed && st == VX_OK) break;
    }
    if (st != VX_OK || changed) {
      if (!res->relax_fail++) printf("  step %ld: no force balance: %s\n", k, vx_last_error());
    }
    if ((size_t)round + 1 > res->max_rounds) res->max_rounds = (size_t)round + 1;
    if (net->nc != nc0) res->count_fail++;
    vx_network_clear_events(net);
    res->steps++;
  }
  vx_solver_destroy(s);
  res->seconds = vx__now() - t0;
  return net;
}

/* Steps per stress run: 400 in CI (15-40 s for both boxes, a few minutes
 * under ASan; the solver dominates the cost), the 10^4 with
 * VX_TOPOLOGY_STRESS_STEPS=10000 (about 25 minutes; docs/topology.md gives
 * the measured result). */
static long stress_steps(void)
{
  const char *e = getenv("VX_TOPOLOGY_STRESS_STEPS");
  long n = e ? strtol(e, NULL, 10) : 0;
  return n > 0 ? n : 400;
}

static size_t stress_case(const char *what, const vx_tensor *F)
{
  stress_result res;
  vx_network *net = stress_run(20, 20, F, stress_steps(), 0.99, 2024, &res);
  printf("  %s: %zu steps in %.1f s: %zu T1, %zu reverted, %zu merges, %zu splits, %zu "
         "extrusions, %zu divisions; at most %zu relaxations in a step\n",
         what, res.steps, res.seconds, res.cnt.t1, res.cnt.t1_reverted, res.cnt.merges,
         res.cnt.splits, res.cnt.extrusions, res.cnt.divisions, res.max_rounds);
  VXT_CHECK(res.apply_fail == 0 && res.check_fail == 0,
            "%s: every pass succeeds and passes the invariant check", what);
  VXT_CHECK(res.relax_fail == 0, "%s: force balance converges every step (%zu failures)", what,
            res.relax_fail);
  VXT_CHECK(res.count_fail == 0, "%s: cell count constant every step", what);
  VXT_CHECK(res.cnt.t1 > 0 && res.cnt.divisions == res.cnt.extrusions,
            "%s: T1s happened, one division per extrusion", what);
  vx_network_destroy(net);
  return res.cnt.extrusions;
}

static void test_stress(void)
{
  vx_tensor F = {1, 0.3, 0, 1};
  size_t ext = stress_case("20x20 fixed box", NULL);
  ext += stress_case("20x20 skewed box (s = 0.3 Ly)", &F);
  /* the fixed box has few extrusions in 400 steps (1 in the reference
   * build), so they are required over both runs */
  VXT_CHECK(ext > 0, "extrusions (and divisions) happened: %zu", ext);
}

/* Same seed, same result, bitwise. */
static void test_determinism(void)
{
  stress_result r1, r2;
  vx_network *a = stress_run(8, 8, NULL, 60, 0.9, 99, &r1);
  vx_network *b = stress_run(8, 8, NULL, 60, 0.9, 99, &r2);
  VXT_CHECK(r1.cnt.merges > 0, "the short run had events (%zu merges)", r1.cnt.merges);
  VXT_CHECK(identical(a, b) && r1.cnt.t1 == r2.cnt.t1 && r1.cnt.t1_reverted == r2.cnt.t1_reverted,
            "same seed: bitwise identical networks and counts");
  vx_network_destroy(a);
  vx_network_destroy(b);
}

/* ---------------------------------------------------------------------- */
/* Failure atomicity and the log API                                        */

/* The fault-injection hook (vertex/fault.h) exists only in builds with
 * -Dfault_injection=true; a weak reference is NULL otherwise. */
#if defined(__GNUC__)
void vx_fault_inject_alloc(long k) __attribute__((weak));
#define VXT_HAVE_FAULT_HOOK 1
#else
#define VXT_HAVE_FAULT_HOOK 0
#endif

/* Every allocation of a pass that merges, splits, extrudes and divides is
 * made to fail in turn: the pass must report VX_ERR_NOMEM and leave the
 * network bitwise unchanged, until it succeeds. */
static void test_fault_injection(void)
{
#if VXT_HAVE_FAULT_HOOK
  vx_network *net, *t;
  vx_topology_options o;
  size_t c;
  long k;
  int bad = 0, failures = 0, ok = 0;
  if (!vx_fault_inject_alloc) {
    printf("  fault injection not built in (-Dfault_injection=false): skipped\n");
    return;
  }
  net = small_cell_network(&c);
  vx_network_set_bond_length(net, 3, 0.004);
  vx_topology_options_init(&o);
  o.a_min = vx_network_cell_area(net, c) + 0.01;
  for (k = 0; k < 100000 && !ok; k++) {
    vxt_rng r = {3};
    vx_event_counts cnt;
    int changed;
    vx_status st;
    memset(&cnt, 0, sizeof cnt);
    vx_network_clone(&t, net);
    vx_fault_inject_alloc(k);
    st = vx_topology_apply(t, &o, uniform_cb, &r, 0, &cnt, &changed);
    vx_fault_inject_alloc(-1);
    if (st == VX_OK) {
      ok = cnt.extrusions == 1 && cnt.divisions == 1 && cnt.merges >= 1;
      if (!ok) bad++;
    } else {
      failures++;
      if (st != VX_ERR_NOMEM || !identical(t, net) || changed || cnt.merges) bad++;
    }
    vx_network_destroy(t);
  }
  VXT_CHECK(ok && bad == 0,
            "allocation failure %d times over: always VX_ERR_NOMEM with the network unchanged, "
            "then success (%d bad)",
            failures, bad);
  vx_network_destroy(net);
#else
  printf("  no weak symbols with this compiler: fault injection test skipped\n");
#endif
}

static double bad_uniform(void *ctx)
{
  (void)ctx;
  return 1.0;
}

static void test_atomicity(void)
{
  vx_network *net, *copy;
  vx_topology_options o;
  vx_event_counts cnt;
  int changed = 1;
  size_t k;
  vx_network_create_hexagonal(&net, 6, 6, NULL);
  vx_network_set_bond_length(net, 5, 0.004);
  vx_network_clone(&copy, net);
  vx_topology_options_init(&o);
  memset(&cnt, 0, sizeof cnt);
  /* the merge succeeds, then the split needs a tension draw, which fails */
  VXT_STATUS(vx_topology_apply(net, &o, bad_uniform, NULL, 0, &cnt, &changed),
             VX_ERR_INVALID_ARG, "a uniform callback returning 1.0 is rejected");
  VXT_CHECK(identical(net, copy) && changed == 0 && cnt.merges == 0,
            "a pass failing half-way leaves the network, log and counts unchanged");
  {
    /* a bond length that inverts a cell: the first length that fails */
    double len;
    vx_status st = VX_OK;
    for (len = 1.0; len < 10 && st == VX_OK; len += 0.25) {
      vx_network *t;
      vx_network_clone(&t, net);
      st = vx_network_set_bond_length(t, 6, len);
      if (st != VX_OK) {
        VXT_CHECK(identical(t, net), "a failed set_bond_length leaves the network unchanged");
      }
      vx_network_destroy(t);
    }
    VXT_STATUS(st, VX_ERR_TOPOLOGY, "a bond length that inverts a cell is rejected");
    printf("  bond length %.2f inverts a cell: %s\n", len - 0.25, vx_last_error());
  }
  /* a T1 that would make a 2-sided cell: reduce a hexagon to a triangle */
  {
    size_t c = 14, p;
    make_triangle(net, c);
    VXT_CHECK(vx_network_cell_sides(net, c) == 3, "cell reduced to a triangle by forced T1s");
    vx_network_destroy(copy);
    vx_network_clone(&copy, net);
    p = net->cell_start[c];
    VXT_STATUS(vx_network_t1(net, (size_t)VX_EDGE_BOND(net->cell_edge[p]), 1, 0.2, 0),
               VX_ERR_INVALID_ARG, "T1 on a triangle's bond is refused");
    VXT_CHECK(identical(net, copy), "unchanged");
  }
  /* the log API */
  k = vx_network_event_count(net);
  VXT_CHECK(k > 0, "events logged (%zu)", k);
  {
    vx_event ev;
    VXT_STATUS(vx_network_event(net, k, &ev), VX_ERR_INVALID_ARG, "event index out of range");
    VXT_STATUS(vx_network_event(net, 0, NULL), VX_ERR_INVALID_ARG, "NULL event");
    vx_network_clear_events(net);
    VXT_CHECK(vx_network_event_count(net) == 0, "log cleared");
    VXT_CHECK(vx_network_event_count(copy) == k, "the clone kept its own copy of the log");
  }
  vx_network_destroy(net);
  vx_network_destroy(copy);
}

static const vxt_case cases[] = {
    VXT_CASE(test_options),
    VXT_CASE(test_forced_t1_reverse),
    VXT_CASE(test_split_rule),
    VXT_CASE(test_periodic),
    VXT_CASE(test_extrusion),
    VXT_CASE(test_division),
    VXT_CASE(test_constant_cell_number),
    VXT_CASE(test_class_reports),
    VXT_CASE(test_gaussian_sampler),
    VXT_CASE(test_collapsed_triangle),
    VXT_CASE(test_atomicity),
    VXT_CASE(test_fault_injection),
    VXT_CASE(test_determinism),
    VXT_CASE(test_stress),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "topology", cases, VXT_NCASES(cases));
}
