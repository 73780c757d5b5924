/* Numerical faults (issue 9): NaN/Inf injected into positions, tensions,
 * per-cell parameters, the box and the protocol state; degenerate cells
 * (zero area, self-intersecting polygon). The library must detect each one
 * (vx_network_check, the solver, a protocol step), return VX_ERR_NUMERIC or
 * VX_ERR_TOPOLOGY with the vertex, bond or cell named in the message, and
 * never write a checkpoint or network file containing it (the previous
 * checkpoint stays bitwise intact). White-box: the faults are written into
 * the internal arrays, as a memory corruption or a bug upstream would. */
#define _DEFAULT_SOURCE 1
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "network_internal.h"
#include "protocol_internal.h"
#include "testutil.h"
#include "vertex/protocol.h"

static char dir[256];

static int file_exists(const char *path) { return access(path, F_OK) == 0; }

static vx_network *relaxed(void)
{
  vx_network *net = NULL;
  vx_solver *s = NULL;
  size_t b;
  if (vx_network_create_hexagonal(&net, 4, 4, NULL) != VX_OK) return NULL;
  for (b = 0; b < vx_network_bond_count(net); b++)
    vx_network_set_tension(net, b, 0.12 + 0.01 * (double)(b % 3));
  if (vx_solver_create(&s, NULL) == VX_OK) vx_solver_relax(s, net, NULL);
  vx_solver_destroy(s);
  return net;
}

/* st is one of the two statuses and the message contains `name` */
static void detected(vx_status st, const char *name, const char *what)
{
  VXT_CHECK((st == VX_ERR_NUMERIC || st == VX_ERR_TOPOLOGY) && strstr(vx_last_error(), name),
            "%s: %s (%s), names '%s'", what, vx_status_string(st), vx_last_error(), name);
}

/* Every consumer refuses the network: check, write (no file), relax.
 * relax_may_fix: the solver only tests areas on entry, so a network that is
 * finite with positive areas (a self-intersecting cell) may be relaxed; the
 * result must then be a valid network. */
static void refused_everywhere(vx_network *net, const char *name, const char *what,
                               int relax_may_fix)
{
  char path[512], label[256];
  vx_solver *s = NULL;
  vx_status st;
  snprintf(path, sizeof path, "%s/numeric-%ld.net", dir, (long)getpid());
  remove(path);
  snprintf(label, sizeof label, "%s: vx_network_check", what);
  detected(vx_network_check(net), name, label);
  snprintf(label, sizeof label, "%s: vx_network_write", what);
  detected(vx_network_write(net, path), name, label);
  VXT_CHECK(!file_exists(path), "%s: no network file written", what);
  remove(path);
  if (vx_solver_create(&s, NULL) == VX_OK) {
    vx_network *copy = NULL;
    if (vx_network_clone(&copy, net) == VX_OK) {
      st = vx_solver_relax(s, copy, NULL);
      if (relax_may_fix && st == VX_OK)
        VXT_STATUS(vx_network_check(copy), VX_OK, "the solver untangled the cell: valid now");
      else
        VXT_CHECK(st == VX_ERR_NUMERIC || st == VX_ERR_TOPOLOGY,
                  "%s: vx_solver_relax refuses (%s: %s)", what, vx_status_string(st),
                  vx_last_error());
      vx_network_destroy(copy);
    }
    vx_solver_destroy(s);
  }
}

/* The value x written into *field (of net; `where`, `name`: what it is,
 * for the messages) is refused everywhere; then the field is restored. */
static void inject(vx_network *net, double *field, double x, const char *where, const char *name)
{
  char what[128];
  double save = *field;
  *field = x;
  snprintf(what, sizeof what, "%s %g", name, x);
  refused_everywhere(net, where, what, 0);
  *field = save;
}

/* A protocol whose state gets a fault after a good checkpoint: the step
 * fails with NUMERIC/TOPOLOGY, the save refuses, the checkpoint on disk is
 * bitwise the one saved before. inject(p) writes the fault. */
static void protocol_fault(void (*inject)(vx_protocol *), const char *name, int step_detects,
                           const char *what)
{
  char path[512];
  vx_network *net = relaxed();
  vx_protocol *p = NULL;
  vx_protocol_options o;
  char *before, *after;
  size_t nb, na;
  vx_status st;
  snprintf(path, sizeof path, "%s/numeric-%ld.ckpt", dir, (long)getpid());
  vx_protocol_options_init(&o);
  o.delta_lambda = 0.02;
  o.seed = 3;
  st = vx_protocol_create(&p, net, &o);
  VXT_STATUS(st, VX_OK, "protocol on a valid network");
  if (st != VX_OK) {
    vx_network_destroy(net);
    return;
  }
  VXT_STATUS(vx_protocol_step(p), VX_OK, "a good step");
  VXT_STATUS(vx_protocol_save(p, path), VX_OK, "a good checkpoint");
  before = vxt_slurp(path, &nb);
  inject(p);
  if (step_detects) {
    char label[256];
    snprintf(label, sizeof label, "%s: vx_protocol_step", what);
    st = vx_protocol_step(p);
    VXT_CHECK(st == VX_ERR_NUMERIC || st == VX_ERR_TOPOLOGY, "%s refuses (%s: %s)", label,
              vx_status_string(st), vx_last_error());
    inject(p); /* whatever the failed step restored, the fault is present again */
  }
  st = vx_protocol_save(p, path);
  VXT_CHECK((st == VX_ERR_NUMERIC || st == VX_ERR_TOPOLOGY) && strstr(vx_last_error(), name),
            "%s: vx_protocol_save refuses (%s: %s), names '%s'", what, vx_status_string(st),
            vx_last_error(), name);
  after = vxt_slurp(path, &na);
  VXT_CHECK(before && after && nb == na && memcmp(before, after, nb) == 0,
            "%s: the previous checkpoint is bitwise intact (%zu bytes)", what, na);
  free(before);
  free(after);
  remove(path);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

static const double bad_values[3] = {NAN, INFINITY, -INFINITY};
static int bad_k = 0;
static void inj_pos(vx_protocol *p) { p->net->pos[2 * 5 + 1] = bad_values[bad_k]; }
static void inj_tension(vx_protocol *p) { p->net->tension[7] = bad_values[bad_k]; }
static void inj_cellK(vx_protocol *p) { p->net->cK[3] = bad_values[bad_k]; }
static void inj_box(vx_protocol *p) { p->net->h[0] = bad_values[bad_k]; }
static void inj_rho(vx_protocol *p) { p->rho = bad_values[bad_k]; }
static void inj_time(vx_protocol *p) { p->time = bad_values[bad_k]; }

/* The faults injected into a protocol's state (protocol_fault): what is
 * changed, the name its message must contain, and step_detects. */
static const struct {
  void (*inject)(vx_protocol *);
  const char *name, *where;
  int flag;
} faults[] = {
    {inj_pos, "position", "vertex 5", 1}, {inj_tension, "tension", "bond 7", 1},
    {inj_cellK, "cell K", "cell 3", 1},   {inj_box, "box", "box", 1},
    {inj_rho, "rho", "not finite", 0},    {inj_time, "time", "not finite", 0},
};

static void nonfinite(void)
{
  for (bad_k = 0; bad_k < 3; bad_k++) {
    double x = bad_values[bad_k];
    vx_network *net = relaxed();
    char what[128];
    vx_tensor F = {1, 0, 0, 1};
    size_t k;
    printf("  -- injected value %g\n", x);

    inject(net, &net->pos[2 * 5 + 1], x, "vertex 5", "position");
    inject(net, &net->tension[7], x, "bond 7", "tension");
    inject(net, &net->cK[3], x, "cell 3", "cell K");
    inject(net, &net->cA0[3], x, "cell 3", "cell A0");
    inject(net, &net->cGamma[3], x, "cell 3", "cell Gamma");
    inject(net, &net->h[1], x, "box", "box skew");
    VXT_STATUS(vx_network_check(net), VX_OK, "restored network is valid again");

    /* the public setters refuse the value before it gets in */
    {
      double *xy = malloc(2 * vx_network_vertex_count(net) * sizeof(double));
      vx_network_get_positions(net, xy);
      xy[3] = x;
      VXT_STATUS(vx_network_set_positions(net, xy), VX_ERR_INVALID_ARG, "set_positions");
      free(xy);
    }
    VXT_STATUS(vx_network_set_tension(net, 2, x), VX_ERR_INVALID_ARG, "set_tension");
    VXT_STATUS(vx_network_set_cell_mechanics(net, 2, x, 1, 0.04), VX_ERR_INVALID_ARG,
               "set_cell_mechanics K");
    VXT_STATUS(vx_network_set_cell_mechanics(net, 2, 1, x, 0.04), VX_ERR_INVALID_ARG,
               "set_cell_mechanics A0");
    F.xy = x;
    VXT_STATUS(vx_network_deform(net, &F), VX_ERR_INVALID_ARG, "deform");
    {
      vx_mechanics m;
      vx_network *n2 = NULL;
      vx_mechanics_init(&m);
      m.Gamma = x;
      VXT_STATUS(vx_network_create_hexagonal(&n2, 4, 4, &m), VX_ERR_INVALID_ARG,
                 "create with Gamma");
      VXT_CHECK(n2 == NULL, "no network made");
    }
    VXT_STATUS(vx_network_check(net), VX_OK, "refused setters left the network valid");
    vx_network_destroy(net);

    for (k = 0; k < sizeof faults / sizeof faults[0]; k++) {
      snprintf(what, sizeof what, "protocol, %s %g", faults[k].name, x);
      protocol_fault(faults[k].inject, faults[k].where, faults[k].flag, what);
    }
  }
}

/* ---- degenerate cells ---------------------------------------------------- */

/* Cell c collapsed to its first vertex: zero area. */
static void zero_area(void)
{
  vx_network *net = relaxed();
  size_t verts[16], nv = vx_network_vertex_count(net), n, k;
  double xy[32], *pos = malloc(2 * nv * sizeof(double));
  vx_network_get_positions(net, pos);
  n = vx_network_cell_polygon(net, 6, 16, verts, xy);
  for (k = 1; k < n; k++) {
    pos[2 * verts[k]] = pos[2 * verts[0]];
    pos[2 * verts[k] + 1] = pos[2 * verts[0] + 1];
  }
  VXT_STATUS(vx_network_set_positions(net, pos), VX_OK, "positions accepted (finite)");
  VXT_NEAR(vx_network_cell_area(net, 6), 0.0, 1e-15, "cell 6 has zero area");
  refused_everywhere(net, "cell ", "zero-area cell", 0);
  free(pos);
  vx_network_destroy(net);
}

static double orient(const double *a, const double *b, const double *c)
{
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* does the closed polygon (n corners, unwrapped) have two non-adjacent
 * edges that cross properly? */
static int self_intersecting(const double *xy, size_t n)
{
  size_t i, j;
  for (i = 0; i < n; i++)
    for (j = i + 2; j < n; j++) {
      const double *a = xy + 2 * i, *b = xy + 2 * ((i + 1) % n);
      const double *c = xy + 2 * j, *d = xy + 2 * ((j + 1) % n);
      if ((j + 1) % n == i) continue;
      if (orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0)
        return 1;
    }
  return 0;
}

/* Two corners of a cell pushed past each other, in steps, until its polygon
 * crosses itself. Two cases (the test searches the cell, corner and push):
 * (a) a self-intersecting cell whose signed area is not positive (or that
 *     makes a neighbour's non-positive): detected as VX_ERR_TOPOLOGY with
 *     the cell named, refused by the solver and by the writer;
 * (b) a self-intersecting cell with every signed area positive: a state
 *     the protocol itself passes through (a T1 split next to a short bond
 *     can momentarily cross two edges; measured in test_threads' runs), so
 *     the library accepts it by design (docs/reliability.md): the check
 *     passes, the energy is finite, and the solver relaxes it to a valid
 *     network or fails cleanly. */
static void bow_tie(void)
{
  vx_network *net = relaxed();
  size_t nv = vx_network_vertex_count(net), nc = vx_network_cell_count(net), c, k, t;
  double *pos = malloc(2 * nv * sizeof(double)), *orig = malloc(2 * nv * sizeof(double));
  int found_pos = 0, found_neg = 0;
  vx_network_get_positions(net, orig);
  for (c = 0; c < nc && !(found_pos && found_neg); c++) {
    size_t verts[16];
    double xy[32];
    size_t n = vx_network_cell_polygon(net, c, 16, verts, xy);
    for (k = 0; k < n && !(found_pos && found_neg); k++) {
      for (t = 1; t <= 12; t++) {
        double f = 0.15 * (double)t, poly[32];
        size_t a = verts[k], b = verts[(k + 1) % n], cc;
        int bad = 0;
        memcpy(pos, orig, 2 * nv * sizeof(double));
        pos[2 * a] += f * (xy[2 * ((k + 1) % n)] - xy[2 * k]);
        pos[2 * a + 1] += f * (xy[2 * ((k + 1) % n) + 1] - xy[2 * k + 1]);
        pos[2 * b] -= f * (xy[2 * ((k + 1) % n)] - xy[2 * k]);
        pos[2 * b + 1] -= f * (xy[2 * ((k + 1) % n) + 1] - xy[2 * k + 1]);
        if (vx_network_set_positions(net, pos) != VX_OK) continue;
        vx_network_cell_polygon(net, c, 16, NULL, poly);
        if (!self_intersecting(poly, n)) continue;
        for (cc = 0; cc < nc; cc++)
          if (!(vx_network_cell_area(net, cc) > 0)) bad = 1;
        if (bad && !found_neg) {
          found_neg = 1;
          printf("  (a) cell %zu, corners %zu-%zu pushed by %.2f edge lengths\n", c, k,
                 (k + 1) % n, f);
          refused_everywhere(net, "non-positive area", "self-intersecting, area <= 0", 0);
        } else if (!bad && !found_pos) {
          vx_solver *s = NULL;
          vx_status st;
          found_pos = 1;
          printf("  (b) cell %zu, corners %zu-%zu pushed by %.2f edge lengths\n", c, k,
                 (k + 1) % n, f);
          VXT_STATUS(vx_network_check(net), VX_OK, "(b) accepted by vx_network_check");
          VXT_CHECK(isfinite(vx_network_energy(net)), "(b) finite energy");
          if (vx_solver_create(&s, NULL) == VX_OK) {
            st = vx_solver_relax(s, net, NULL);
            VXT_CHECK(st == VX_OK || st == VX_ERR_NOT_CONVERGED || st == VX_ERR_TOPOLOGY,
                      "(b) relax: %s (%s)", vx_status_string(st), vx_last_error());
            if (st == VX_OK) VXT_STATUS(vx_network_check(net), VX_OK, "(b) relaxed: valid");
            vx_solver_destroy(s);
          }
        }
        if (bad) break; /* larger pushes of this corner pair are worse */
      }
      vx_network_set_positions(net, orig);
    }
  }
  VXT_CHECK(found_neg, "found case (a)");
  VXT_CHECK(found_pos, "found case (b)");
  free(pos);
  free(orig);
  vx_network_destroy(net);
}

static const vxt_case cases[] = {VXT_CASE(nonfinite), VXT_CASE(zero_area), VXT_CASE(bow_tie)};

int main(int argc, char **argv)
{
  const char *t = getenv("TMPDIR");
  snprintf(dir, sizeof dir, "%s", t && *t ? t : ".");
  return vxt_main(argc, argv, "numeric", cases, VXT_NCASES(cases));
}
