/* Networks from polygons (vx_network_create_polygons, issue 20,
 * acceptance 1) and the per-cell shape accessors (issue 20, item 5):
 * a network rebuilt from its own polygons is the same network (energy,
 * forces, stress to round-off), also from per-cell vertex copies that must
 * be matched across the periodic boundary, with per-cell mechanics and
 * per-bond tensions; every kind of bad input gets its documented status
 * and creates nothing (leaks are caught by the ASan build). */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vertex/protocol.h"
#include "vertex/topology.h"
#include "vertex/triangulation.h"

/* A polygon description, as a caller would pass it. */
typedef struct {
  size_t nv, nc;
  double *xy;
  size_t *start, *cv;
  double *tension; /* per edge */
  int *shift;      /* per edge, 2 */
  vx_tensor box;
} poly;

static void poly_free(poly *p)
{
  free(p->xy);
  free(p->start);
  free(p->cv);
  free(p->tension);
  free(p->shift);
  memset(p, 0, sizeof *p);
}

/* The polygons of @p net: its vertices, its cells as vertex lists, the
 * tension and image shift of every cell edge (shift w.r.t. the wrapped
 * positions, found from the bonds). */
static void poly_of(const vx_network *net, poly *p)
{
  size_t c, k, ne = 0, nb = vx_network_bond_count(net);
  double xy[64];
  size_t verts[32];
  memset(p, 0, sizeof *p);
  p->nv = vx_network_vertex_count(net);
  p->nc = vx_network_cell_count(net);
  p->xy = malloc(2 * p->nv * sizeof(double));
  p->start = malloc((p->nc + 1) * sizeof(size_t));
  for (c = 0; c < p->nc; c++) ne += vx_network_cell_sides(net, c);
  p->cv = malloc(ne * sizeof(size_t));
  p->tension = malloc(ne * sizeof(double));
  p->shift = malloc(2 * ne * sizeof(int));
  vx_network_get_positions(net, p->xy);
  vx_network_box_matrix(net, &p->box);
  ne = 0;
  p->start[0] = 0;
  for (c = 0; c < p->nc; c++) {
    size_t n = vx_network_cell_polygon(net, c, 32, verts, xy);
    for (k = 0; k < n; k++) {
      size_t a = verts[k], bv = verts[(k + 1) % n], b;
      double lx = (k + 1 < n ? xy[2 * k + 2] : xy[0]) - xy[2 * k];
      double ly = (k + 1 < n ? xy[2 * k + 3] : xy[1]) - xy[2 * k + 1];
      /* the bond of this edge: same ends, same vector */
      for (b = 0; b < nb; b++) {
        size_t m, nn;
        int s[2];
        double mx, my, l = vx_network_bond(net, b, &m, &nn, s);
        double sgn = 0;
        (void)l;
        if (m == a && nn == bv) sgn = 1;
        else if (m == bv && nn == a) sgn = -1;
        else continue;
        mx = p->xy[2 * nn] - p->xy[2 * m] + p->box.xx * s[0] + p->box.xy * s[1];
        my = p->xy[2 * nn + 1] - p->xy[2 * m + 1] + p->box.yy * s[1];
        if (fabs(sgn * mx - lx) > 1e-9 || fabs(sgn * my - ly) > 1e-9) continue;
        p->tension[ne + k] = vx_network_tension(net, b);
        p->shift[2 * (ne + k)] = (int)sgn * s[0];
        p->shift[2 * (ne + k) + 1] = (int)sgn * s[1];
        break;
      }
      p->cv[ne + k] = a;
    }
    ne += n;
    p->start[c + 1] = ne;
  }
}

static vx_status build(const poly *p, vx_network **out, const vx_polygon_options *o)
{
  return vx_network_create_polygons_with_options(out, p->nv, p->xy, p->nc, p->start, p->cv,
                                                 &p->box, NULL, o);
}

/* Energy, gradient and stress of @p a and @p b agree to @p tol (relative
 * to the energy scale); the same counts. Vertex v of b is vertex perm[v]
 * of a (perm NULL: the same index). */
static void same_network_perm(const vx_network *a, const vx_network *b, const size_t *perm,
                              double tol, const char *what)
{
  size_t nv = vx_network_vertex_count(a), i;
  double *ga, *gb, d = 0;
  vx_tensor sa, sb;
  char msg[200];
  VXT_CHECK(nv == vx_network_vertex_count(b) && vx_network_bond_count(a) == vx_network_bond_count(b) &&
                vx_network_cell_count(a) == vx_network_cell_count(b),
            "%s: counts %zu/%zu/%zu vs %zu/%zu/%zu", what, nv, vx_network_bond_count(a),
            vx_network_cell_count(a), vx_network_vertex_count(b), vx_network_bond_count(b),
            vx_network_cell_count(b));
  if (nv != vx_network_vertex_count(b)) return;
  snprintf(msg, sizeof msg, "%s: energy", what);
  VXT_NEAR(vx_network_energy(b), vx_network_energy(a), tol * fabs(vx_network_energy(a)), msg);
  ga = malloc(2 * nv * sizeof(double));
  gb = malloc(2 * nv * sizeof(double));
  vx_network_gradient(a, ga);
  vx_network_gradient(b, gb);
  for (i = 0; i < 2 * nv; i++) {
    size_t ia = perm ? 2 * perm[i / 2] + (i & 1) : i;
    if (fabs(ga[ia] - gb[i]) > d) d = fabs(ga[ia] - gb[i]);
  }
  VXT_CHECK(d <= tol, "%s: forces agree vertex by vertex (max |diff| %.3g, tol %.1g)", what, d,
            tol);
  vx_network_stress(a, &sa);
  vx_network_stress(b, &sb);
  d = fmax(fmax(fabs(sa.xx - sb.xx), fabs(sa.xy - sb.xy)), fmax(fabs(sa.yx - sb.yx), fabs(sa.yy - sb.yy)));
  VXT_CHECK(d <= tol, "%s: stress agrees (max |diff| %.3g, tol %.1g)", what, d, tol);
  free(ga);
  free(gb);
}

static void same_network(const vx_network *a, const vx_network *b, double tol, const char *what)
{
  same_network_perm(a, b, NULL, tol, what);
}

/* A disordered network with T1s, per-bond tensions and per-cell mechanics:
 * a 10x10 protocol run. */
static vx_network *disordered(void)
{
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  size_t c;
  vx_network_create_hexagonal(&net, 10, 10, NULL);
  vx_protocol_options_init(&o);
  o.seed = 7;
  vx_protocol_create(&p, net, &o);
  vx_protocol_set_box(p, VX_BOX_SIMPLE_SHEAR, 0.5);
  vx_protocol_advance(p, 1.0);
  vx_protocol_destroy(p);
  for (c = 0; c < vx_network_cell_count(net); c += 7)
    vx_network_set_cell_mechanics(net, c, 1.0 + 0.01 * (double)c, 1.0 - 0.001 * (double)c,
                                  0.04 + 0.0001 * (double)c);
  return net;
}

/* Rebuild: hexagonal ground state (fixed signature), a sheared
 * disordered network with its tensions, per-cell mechanics and explicit
 * shifts (options). Tolerance 1e-12: the same terms summed in another bond
 * order (|W| ~ 10-100, eps ~ 2e-16 per term). */
static void test_rebuild(void)
{
  vx_network *h = NULL, *r = NULL, *d = NULL;
  poly p;
  vx_polygon_options o;
  size_t c, b;
  int same = 1;
  VXT_STATUS(vx_network_create_hexagonal(&h, 6, 8, NULL), VX_OK, "6x8 hexagonal");
  poly_of(h, &p);
  VXT_STATUS(vx_network_create_polygons(&r, p.nv, p.xy, p.nc, p.start, p.cv, &p.box, NULL), VX_OK,
             "hexagonal network rebuilt from its own polygons");
  same_network(h, r, 1e-12, "hexagonal rebuilt");
  VXT_CHECK(vx_network_max_force(r) < 1e-12, "rebuilt ground state is force balanced (%.2e)",
            vx_network_max_force(r));
  /* indices and ids are the caller's, bonds in order of first appearance */
  for (c = 0; c < p.nc && same; c++) {
    size_t v1[8], v2[8], n = vx_network_cell_polygon(r, c, 8, v1, NULL), k;
    vx_network_cell_polygon(h, c, 8, v2, NULL);
    for (k = 0; k < n; k++) same &= v1[k] == v2[k];
    same &= vx_network_cell_id(r, (size_t)c) == (long)c;
  }
  VXT_CHECK(same, "cells keep their vertex lists, indices and ids");
  {
    size_t m, n;
    vx_network_bond(r, 0, &m, &n, NULL);
    VXT_CHECK(m == p.cv[0] && n == p.cv[1], "bond 0 is cell 0's first edge, in its direction");
  }
  vx_network_destroy(r);
  r = NULL;
  poly_free(&p);

  d = disordered();
  VXT_STATUS(vx_network_check(d), VX_OK, "disordered 10x10 network after simple shear and T1s");
  poly_of(d, &p);
  vx_polygon_options_init(&o);
  o.tension = p.tension;
  {
    double *K = malloc(p.nc * sizeof(double)), *A0 = malloc(p.nc * sizeof(double)),
           *G = malloc(p.nc * sizeof(double));
    for (c = 0; c < p.nc; c++) vx_network_cell_mechanics(d, c, &K[c], &A0[c], &G[c]);
    o.cell_K = K;
    o.cell_A0 = A0;
    o.cell_Gamma = G;
    VXT_STATUS(build(&p, &r, &o), VX_OK, "disordered network rebuilt with tensions and mechanics");
    same_network(d, r, 1e-12, "disordered rebuilt (minimum image)");
    vx_network_destroy(r);
    r = NULL;
    o.edge_shift = p.shift;
    VXT_STATUS(build(&p, &r, &o), VX_OK, "rebuilt with explicit image shifts");
    same_network(d, r, 1e-12, "disordered rebuilt (explicit shifts)");
    {
      double t = 0;
      for (b = 0; b < vx_network_bond_count(r); b++) t += vx_network_tension(r, b);
      for (b = 0; b < vx_network_bond_count(d); b++) t -= vx_network_tension(d, b);
      VXT_NEAR(t, 0, 1e-12, "the tensions are carried over (sum of differences)");
    }
    vx_network_destroy(r);
    r = NULL;
    /* without the tensions and mechanics the energy differs */
    VXT_STATUS(build(&p, &r, NULL), VX_OK, "rebuilt with defaults");
    VXT_CHECK(fabs(vx_network_energy(r) - vx_network_energy(d)) > 1e-6,
              "defaults give another energy (%.6f vs %.6f): the options matter",
              vx_network_energy(r), vx_network_energy(d));
    vx_network_destroy(r);
    r = NULL;
    free(K);
    free(A0);
    free(G);
  }
  poly_free(&p);
  vx_network_destroy(d);
  vx_network_destroy(h);
}

/* Every cell with its own copies of its vertices at its unwrapped
 * positions (one copy per cell corner, partly outside the box): the
 * copies are matched modulo the box, and the network is the original. */
static void test_matching(void)
{
  vx_network *h = NULL, *r = NULL, *d = disordered();
  const vx_network *src[2];
  int i;
  vx_network_create_hexagonal(&h, 6, 6, NULL);
  src[0] = h;
  src[1] = d;
  for (i = 0; i < 2; i++) {
    const vx_network *net = src[i];
    size_t nc = vx_network_cell_count(net), ne = 0, c, k;
    size_t *start = malloc((nc + 1) * sizeof(size_t)), *cv;
    double *xy;
    vx_tensor box;
    vx_status st;
    size_t *orig, *perm;
    for (c = 0; c < nc; c++) ne += vx_network_cell_sides(net, c);
    cv = malloc(ne * sizeof(size_t));
    orig = malloc(ne * sizeof(size_t));
    perm = malloc(ne * sizeof(size_t));
    xy = malloc(2 * ne * sizeof(double));
    start[0] = 0;
    for (c = 0; c < nc; c++) {
      size_t n = vx_network_cell_polygon(net, c, 32, orig + start[c], xy + 2 * start[c]);
      for (k = 0; k < n; k++) cv[start[c] + k] = start[c] + k;
      start[c + 1] = start[c] + n;
    }
    vx_network_box_matrix(net, &box);
    {
      /* the tensions and mechanics of net, edge by edge (same cell order) */
      poly pp;
      vx_polygon_options o;
      double *K = malloc(nc * sizeof(double)), *A0 = malloc(nc * sizeof(double)),
             *G = malloc(nc * sizeof(double));
      poly_of(net, &pp);
      for (c = 0; c < nc; c++) vx_network_cell_mechanics(net, c, &K[c], &A0[c], &G[c]);
      vx_polygon_options_init(&o);
      o.tension = pp.tension;
      o.cell_K = K;
      o.cell_A0 = A0;
      o.cell_Gamma = G;
      st = vx_network_create_polygons_with_options(&r, ne, xy, nc, start, cv, &box, NULL, &o);
      poly_free(&pp);
      free(K);
      free(A0);
      free(G);
    }
    VXT_STATUS(st, VX_OK, i ? "disordered network from per-cell vertex copies"
                            : "hexagonal network from per-cell vertex copies");
    if (st == VX_OK) {
      /* network vertex v stands for input copy vertex_id(v) of original
       * vertex orig[vertex_id(v)] */
      for (k = 0; k < vx_network_vertex_count(r); k++)
        perm[k] = orig[vx_network_vertex_id(r, k)];
      same_network_perm(net, r, perm, 1e-10,
                        i ? "copies matched (disordered)" : "copies matched (hexagonal)");
      VXT_CHECK(vx_network_vertex_id(r, 0) == 0 && vx_network_vertex_id(r, 1) == 1,
                "vertex ids are the input indices of the first copies");
    }
    vx_network_destroy(r);
    r = NULL;
    free(start);
    free(cv);
    free(orig);
    free(perm);
    free(xy);
  }
  vx_network_destroy(h);
  vx_network_destroy(d);
}

/* ---------------------------------------------------------------------- */
/* bad input                                                               */

static int nbad = 0;

/* Expect @p st with @p needle in the message, and nothing created. */
static void expect(vx_status st, vx_network **pnet, vx_status want, const char *needle,
                   const char *what)
{
  /* *pnet is read here, after the call in the argument list has run */
  vx_network *net = pnet ? *pnet : NULL;
  if (pnet) *pnet = NULL;
  nbad++;
  VXT_CHECK(st == want && net == NULL && strstr(vx_last_error(), needle) != NULL,
            "bad input %d, %s: status %d (want %d), out %s, message '%s' (want '%s')", nbad,
            what, (int)st, (int)want, net ? "SET" : "NULL", vx_last_error(), needle);
  vx_network_destroy(net);
}

static void poly_clone(const poly *a, poly *b)
{
  size_t ne = a->start[a->nc];
  *b = *a;
  b->xy = malloc(2 * a->nv * sizeof(double));
  memcpy(b->xy, a->xy, 2 * a->nv * sizeof(double));
  b->start = malloc((a->nc + 1) * sizeof(size_t));
  memcpy(b->start, a->start, (a->nc + 1) * sizeof(size_t));
  b->cv = malloc(ne * sizeof(size_t));
  memcpy(b->cv, a->cv, ne * sizeof(size_t));
  b->tension = malloc(ne * sizeof(double));
  memcpy(b->tension, a->tension, ne * sizeof(double));
  b->shift = malloc(2 * ne * sizeof(int));
  memcpy(b->shift, a->shift, 2 * ne * sizeof(int));
}

static vx_status make(const poly *p, vx_network **out)
{
  *out = (vx_network *)p; /* must be reset to NULL */
  return vx_network_create_polygons(out, p->nv, p->xy, p->nc, p->start, p->cv, &p->box, NULL);
}

/* The tiling of @p net repeated twice along x, in a box twice as wide:
 * vertex v + k nv is vertex v shifted by k Lx, cell c + k nc cell c shifted
 * by k Lx; every corner uses the copy at its unwrapped position (modulo
 * 2 Lx). Given with the narrow box, it covers the box twice. */
static void double_cover(const vx_network *net, poly *d)
{
  size_t nv = vx_network_vertex_count(net), nc = vx_network_cell_count(net), ne = 0, c, k, v;
  double pos[2 * 256], xy[64];
  size_t verts[32];
  memset(d, 0, sizeof *d);
  for (c = 0; c < nc; c++) ne += vx_network_cell_sides(net, c);
  d->nv = 2 * nv;
  d->nc = 2 * nc;
  d->xy = malloc(2 * d->nv * sizeof(double));
  d->start = malloc((d->nc + 1) * sizeof(size_t));
  d->cv = malloc(2 * ne * sizeof(size_t));
  vx_network_box_matrix(net, &d->box);
  vx_network_get_positions(net, pos);
  for (v = 0; v < nv; v++)
    for (k = 0; k < 2; k++) {
      d->xy[2 * (v + k * nv)] = pos[2 * v] + (double)k * d->box.xx;
      d->xy[2 * (v + k * nv) + 1] = pos[2 * v + 1];
    }
  d->start[0] = 0;
  for (c = 0; c < d->nc; c++) {
    size_t n = vx_network_cell_polygon(net, c % nc, 32, verts, xy), kk = c / nc;
    for (k = 0; k < n; k++) {
      double X = xy[2 * k] + (double)kk * d->box.xx;
      long j = lround((X - pos[2 * verts[k]]) / d->box.xx);
      d->cv[d->start[c] + k] = verts[k] + (size_t)(((j % 2) + 2) % 2) * nv;
    }
    d->start[c + 1] = d->start[c] + n;
  }
  d->box.xx *= 2; /* the wide box: a proper tiling */
}

static void test_bad_input(void)
{
  vx_network *h = NULL, *net = NULL;
  poly p, q;
  vx_mechanics m;
  vx_polygon_options o;
  vx_tensor box;
  size_t ne;
  vx_network_create_hexagonal(&h, 6, 6, NULL);
  poly_of(h, &p);
  ne = p.start[p.nc];

  /* arguments */
  expect(vx_network_create_polygons(NULL, p.nv, p.xy, p.nc, p.start, p.cv, &p.box, NULL), NULL,
         VX_ERR_INVALID_ARG, "out is NULL", "NULL out");
  net = h;
  expect(vx_network_create_polygons(&net, p.nv, NULL, p.nc, p.start, p.cv, &p.box, NULL), &net,
         VX_ERR_INVALID_ARG, "xy is NULL", "NULL xy");
  net = h;
  expect(vx_network_create_polygons(&net, p.nv, p.xy, p.nc, p.start, p.cv, NULL, NULL), &net,
         VX_ERR_INVALID_ARG, "box is NULL", "NULL box");
  net = h;
  expect(vx_network_create_polygons(&net, 0, p.xy, p.nc, p.start, p.cv, &p.box, NULL), &net,
         VX_ERR_INVALID_ARG, "n_vertices = 0", "no vertex");
  net = h;
  expect(vx_network_create_polygons(&net, p.nv, p.xy, 0, p.start, p.cv, &p.box, NULL), &net,
         VX_ERR_INVALID_ARG, "n_cells = 0", "no cell");
  /* bad boxes */
  box = p.box;
  box.yx = 0.1;
  net = h;
  expect(vx_network_create_polygons(&net, p.nv, p.xy, p.nc, p.start, p.cv, &box, NULL), &net,
         VX_ERR_INVALID_ARG, "h_yx = 0.1 must be 0", "box with h_yx != 0");
  box = p.box;
  box.yy = -box.yy;
  net = h;
  expect(vx_network_create_polygons(&net, p.nv, p.xy, p.nc, p.start, p.cv, &box, NULL), &net,
         VX_ERR_INVALID_ARG, "must be > 0", "box with Ly < 0");
  box = p.box;
  box.xy = NAN;
  net = h;
  expect(vx_network_create_polygons(&net, p.nv, p.xy, p.nc, p.start, p.cv, &box, NULL), &net,
         VX_ERR_INVALID_ARG, "non-finite entry", "box with a NaN skew");
  /* mechanics */
  vx_mechanics_init(&m);
  m.A0 = 0;
  net = h;
  expect(vx_network_create_polygons(&net, p.nv, p.xy, p.nc, p.start, p.cv, &p.box, &m), &net,
         VX_ERR_INVALID_ARG, "A0 = 0", "mechanics A0 = 0");
  /* coordinates */
  poly_clone(&p, &q);
  q.xy[2 * 5 + 1] = NAN;
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "vertex 5 has a non-finite coordinate",
         "NaN coordinate");
  q.xy[2 * 5 + 1] = 1e9 * p.box.yy;
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "box lengths from the box",
         "vertex 10^9 boxes away");
  poly_free(&q);
  /* offsets and indices */
  poly_clone(&p, &q);
  q.start[0] = 1;
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "cell_start[0] = 1", "cell_start[0] != 0");
  poly_free(&q);
  poly_clone(&p, &q);
  q.start[3] = q.start[2] - 1;
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "cell_start decreases at cell 2",
         "decreasing offsets");
  poly_free(&q);
  poly_clone(&p, &q);
  q.start[2] = q.start[1];
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "cell 1 is empty", "empty cell");
  poly_free(&q);
  poly_clone(&p, &q);
  q.start[2] = q.start[1] + 2;
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "cell 1 has 2 vertices", "2-vertex cell");
  poly_free(&q);
  poly_clone(&p, &q);
  q.cv[8] = q.nv;
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "cell 1 vertex 2: index 72 out of range",
         "vertex index out of range");
  poly_free(&q);
  poly_clone(&p, &q);
  q.cv[9] = q.cv[7];
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "cell 1 lists vertex", "repeated vertex");
  poly_free(&q);
  /* two input vertices at one point, both in one cell */
  poly_clone(&p, &q);
  q.xy[2 * q.cv[1]] = q.xy[2 * q.cv[0]];
  q.xy[2 * q.cv[1] + 1] = q.xy[2 * q.cv[0] + 1];
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "coincide modulo the box",
         "two vertices of a cell at one point (merged)");
  /* ... and with merging off: a zero-length edge */
  vx_polygon_options_init(&o);
  o.merge_tolerance = 0;
  net = h;
  expect(build(&q, &net, &o), &net, VX_ERR_TOPOLOGY, "has zero length", "zero-length edge");
  poly_free(&q);
  /* a vertex moved by half the box: its edges are ambiguous */
  poly_clone(&p, &q);
  q.xy[2 * 3] += 0.5 * q.box.xx;
  expect(make(&q, &net), &net, VX_ERR_INVALID_ARG, "the minimum image is ambiguous",
         "edge spanning half the box");
  poly_free(&q);
  /* a cell listed twice (in place of another one) */
  poly_clone(&p, &q);
  memcpy(q.cv + q.start[4], q.cv + q.start[3], 6 * sizeof(size_t));
  {
    size_t t = q.cv[q.start[4]]; /* rotated: another first vertex */
    memmove(q.cv + q.start[4], q.cv + q.start[4] + 1, 5 * sizeof(size_t));
    q.cv[q.start[4] + 5] = t;
  }
  expect(make(&q, &net), &net, VX_ERR_TOPOLOGY, "cell 4 repeats cell 3", "cell listed twice");
  poly_free(&q);
  /* a cell removed: a hole */
  poly_clone(&p, &q);
  q.nc--;
  expect(make(&q, &net), &net, VX_ERR_TOPOLOGY, "has no partner", "a gap (cell missing)");
  poly_free(&q);
  /* a cell cut short by one corner: a gap */
  poly_clone(&p, &q);
  {
    size_t s = q.start[3];
    /* a pentagon, skipping its vertex 1 */
    memmove(q.cv + s + 1, q.cv + s + 2, (ne - s - 2) * sizeof(size_t));
    for (size_t c = 4; c <= q.nc; c++) q.start[c]--;
  }
  expect(make(&q, &net), &net, VX_ERR_TOPOLOGY, "has no partner", "a corner cut off a cell");
  poly_free(&q);
  {
    /* an extra cell: a copy of cell 0 cut by one corner, overlapping it */
    poly r2;
    size_t s0 = p.start[0];
    memset(&r2, 0, sizeof r2);
    r2 = p;
    r2.nc = p.nc + 1;
    r2.start = malloc((r2.nc + 1) * sizeof(size_t));
    memcpy(r2.start, p.start, (p.nc + 1) * sizeof(size_t));
    r2.cv = malloc((ne + 5) * sizeof(size_t));
    memcpy(r2.cv, p.cv, ne * sizeof(size_t));
    r2.cv[ne] = p.cv[s0];
    memcpy(r2.cv + ne + 1, p.cv + s0 + 2, 4 * sizeof(size_t));
    r2.start[r2.nc] = ne + 5;
    expect(make(&r2, &net), &net, VX_ERR_TOPOLOGY, "the two cells overlap",
           "an extra cell overlapping another");
    free(r2.start);
    free(r2.cv);
  }
  /* orientation */
  poly_clone(&p, &q);
  {
    size_t s = q.start[2], k;
    for (k = 0; k < 3; k++) {
      size_t t = q.cv[s + k];
      q.cv[s + k] = q.cv[s + 5 - k];
      q.cv[s + 5 - k] = t;
    }
  }
  expect(make(&q, &net), &net, VX_ERR_TOPOLOGY, "in the same direction", "one cell reversed");
  poly_free(&q);
  poly_clone(&p, &q);
  {
    size_t c, k;
    for (c = 0; c < q.nc; c++) {
      size_t s = q.start[c];
      for (k = 0; k < 3; k++) {
        size_t t = q.cv[s + k];
        q.cv[s + k] = q.cv[s + 5 - k];
        q.cv[s + 5 - k] = t;
      }
    }
  }
  expect(make(&q, &net), &net, VX_ERR_TOPOLOGY, "every cell is clockwise", "all cells clockwise");
  poly_free(&q);
  /* an unused vertex */
  poly_clone(&p, &q);
  q.xy = realloc(q.xy, 2 * (q.nv + 1) * sizeof(double));
  q.xy[2 * q.nv] = 0.3;
  q.xy[2 * q.nv + 1] = 0.4;
  q.nv++;
  expect(make(&q, &net), &net, VX_ERR_TOPOLOGY, "vertex 72 has degree 0", "vertex in no cell");
  poly_free(&q);
  /* geometry: a vertex pushed through its cells */
  poly_clone(&p, &q);
  q.xy[2 * q.cv[q.start[7]] + 1] -= 1.6;
  expect(make(&q, &net), &net, VX_ERR_TOPOLOGY, "cell 7 is clockwise",
         "wrong orientation: a vertex pushed through its cell");
  poly_free(&q);
  poly_clone(&p, &q);
  q.xy[2 * q.cv[q.start[7]]] -= 1.2;
  q.xy[2 * q.cv[q.start[7]] + 1] -= 0.6;
  expect(make(&q, &net), &net, VX_ERR_TOPOLOGY, "cell 7 is self-intersecting",
         "a vertex pulled across its cell (positive areas, crossing edges)");
  poly_free(&q);
  /* a double cover: the hexagonal tiling of a box twice as wide, given
   * with the narrow box and merging off (all checks pass but the area) */
  {
    poly d;
    double_cover(h, &d);
    net = NULL;
    VXT_STATUS(vx_network_create_polygons(&net, d.nv, d.xy, d.nc, d.start, d.cv, &d.box, NULL),
               VX_OK, "double-width tiling in its own box");
    vx_network_destroy(net);
    net = h;
    d.box.xx *= 0.5;
    expect(build(&d, &net, &o), &net, VX_ERR_TOPOLOGY, "do not tile this box",
           "total area twice the box area (double cover)");
    /* the same with one vertex shared by both copies: covered twice there */
    {
      size_t k, e2 = d.start[d.nc];
      /* vertex nv + 10 becomes 10; the last vertex takes its slot */
      for (k = 0; k < e2; k++)
        if (d.cv[k] == p.nv + 10) d.cv[k] = 10;
        else if (d.cv[k] == d.nv - 1) d.cv[k] = p.nv + 10;
      d.xy[2 * (p.nv + 10)] = d.xy[2 * (d.nv - 1)];
      d.xy[2 * (p.nv + 10) + 1] = d.xy[2 * (d.nv - 1) + 1];
      d.nv--;
    }
    net = h;
    expect(build(&d, &net, &o), &net, VX_ERR_TOPOLOGY, "cells overlap at vertex 10",
           "a vertex covered twice (corner angles sum to 4 pi)");
    /* with merging on, the two copies of every vertex are one */
    net = h;
    expect(vx_network_create_polygons(&net, d.nv, d.xy, d.nc, d.start, d.cv, &d.box, NULL), &net,
           VX_ERR_TOPOLOGY, "repeats cell", "double cover with its copies merged");
    poly_free(&d);
  }
  /* options */
  vx_polygon_options_init(&o);
  o.struct_size = 8;
  net = h;
  expect(build(&p, &net, &o), &net, VX_ERR_INVALID_ARG, "struct_size is 8", "bad struct_size");
  vx_polygon_options_init(&o);
  o.merge_tolerance = 0.5;
  net = h;
  expect(build(&p, &net, &o), &net, VX_ERR_INVALID_ARG, "merge_tolerance = 0.5",
         "merge tolerance too large");
  vx_polygon_options_init(&o);
  poly_clone(&p, &q);
  o.tension = q.tension;
  q.tension[4] = NAN;
  net = h;
  expect(build(&q, &net, &o), &net, VX_ERR_INVALID_ARG, "tension of cell 0 edge 4 is not finite",
         "NaN tension");
  q.tension[4] = 0.5;
  net = h;
  expect(build(&q, &net, &o), &net, VX_ERR_INVALID_ARG, "but the same bond as cell",
         "the two sides of a bond with different tensions");
  poly_free(&q);
  vx_polygon_options_init(&o);
  poly_clone(&p, &q);
  o.edge_shift = q.shift;
  q.shift[6] = 2000000;
  net = h;
  expect(build(&q, &net, &o), &net, VX_ERR_INVALID_ARG, "out of range", "image shift out of range");
  q.shift[6] += 1 - 2000000;
  net = h;
  expect(build(&q, &net, &o), &net, VX_ERR_TOPOLOGY, "does not close",
         "explicit shifts: a cell that wraps around the torus");
  poly_free(&q);
  {
    double *K = malloc(p.nc * sizeof(double));
    size_t c;
    for (c = 0; c < p.nc; c++) K[c] = 1;
    K[17] = -1;
    vx_polygon_options_init(&o);
    o.cell_K = K;
    net = h;
    expect(build(&p, &net, &o), &net, VX_ERR_INVALID_ARG, "cell 17: need finite K >= 0",
           "negative per-cell K");
    free(K);
  }
  printf("%d kinds of bad input tested\n", nbad);
  VXT_CHECK(nbad >= 20, "at least 20 kinds of bad input (%d)", nbad);
  poly_free(&p);
  vx_network_destroy(h);
}

/* ---------------------------------------------------------------------- */
/* shape accessors                                                         */

static void test_shape(void)
{
  vx_network *h = NULL, *d;
  vx_nematic q;
  vx_tensor F = {0, 0, 0, 0};
  double xy[2], a, p, s, eps = 0.1;
  size_t c;
  int ok = 1;
  vx_network_create_hexagonal(&h, 6, 6, NULL);
  VXT_NEAR(vx_network_cell_shape_index(h, 3), sqrt(8 * sqrt(3.0)), 1e-12,
           "regular hexagon: shape index sqrt(8 sqrt 3)");
  VXT_STATUS(vx_network_cell_elongation(h, 3, &q), VX_OK, "elongation of a hexagon");
  VXT_CHECK(fabs(q.xx) < 1e-14 && fabs(q.xy) < 1e-14, "regular hexagon: Q = 0 (%.2g, %.2g)", q.xx,
            q.xy);
  {
    double pxy[12];
    size_t k;
    double mx = 0, my = 0;
    vx_network_cell_polygon(h, 3, 6, NULL, pxy);
    for (k = 0; k < 6; k++) {
      mx += pxy[2 * k] / 6;
      my += pxy[2 * k + 1] / 6;
    }
    vx_network_cell_centroid(h, 3, xy);
    VXT_CHECK(fabs(xy[0] - mx) < 1e-12 && fabs(xy[1] - my) < 1e-12,
              "hexagon centroid = mean of its vertices");
  }
  /* affine pure shear by eps: every subcellular triangle (equilateral) gets
   * q~ = (eps, 0), so every cell does (docs/triangles.md section 3.3) */
  F.xx = exp(eps);
  F.yy = exp(-eps);
  vx_network_deform(h, &F);
  for (c = 0; c < vx_network_cell_count(h); c++) {
    vx_network_cell_elongation(h, c, &q);
    ok &= fabs(q.xx - eps) < 1e-12 && fabs(q.xy) < 1e-12;
  }
  VXT_CHECK(ok, "pure shear by 0.1: every cell elongation is (0.1, 0) to 1e-12");
  VXT_STATUS(vx_network_mean_shape(h, &a, &p, &s, &q), VX_OK, "network means");
  {
    double lx, ly;
    vx_network_box(h, &lx, &ly, NULL);
    VXT_NEAR(a, lx * ly / 36, 1e-12, "mean area = det h / N");
  }
  VXT_NEAR(q.xx, eps, 1e-12, "mean cell elongation = 0.1");
  /* bad arguments */
  VXT_STATUS(vx_network_cell_elongation(h, 36, &q), VX_ERR_INVALID_ARG, "elongation: index out of range");
  VXT_STATUS(vx_network_cell_elongation(h, 0, NULL), VX_ERR_INVALID_ARG, "elongation: NULL");
  VXT_STATUS(vx_network_cell_centroid(NULL, 0, xy), VX_ERR_INVALID_ARG, "centroid: NULL net");
  VXT_STATUS(vx_network_mean_shape(NULL, &a, NULL, NULL, NULL), VX_ERR_INVALID_ARG, "means: NULL");
  VXT_CHECK(isnan(vx_network_cell_shape_index(h, 99)), "shape index out of range is NaN");
  vx_network_destroy(h);

  /* the area-weighted mean cell elongation is the subcellular analyser's Q */
  d = disordered();
  {
    vx_analyser *an = NULL;
    vx_nematic qa;
    vx_analyser_create(&an, VX_TRIANGULATION_SUBCELLULAR, d);
    VXT_STATUS(vx_analyser_mean_elongation(an, d, &qa), VX_OK, "subcellular analyser Q");
    vx_network_mean_shape(d, NULL, NULL, NULL, &q);
    VXT_CHECK(fabs(q.xx - qa.xx) < 1e-12 && fabs(q.xy - qa.xy) < 1e-12,
              "mean cell elongation (%.15f, %.15f) = subcellular Q (%.15f, %.15f)", q.xx, q.xy,
              qa.xx, qa.xy);
    vx_analyser_destroy(an);
  }
  vx_network_destroy(d);
}

/* The observables carry the means (protocol.c's vx__fill_obs) where a
 * step's state is reported (START, STEP_END); within a step they are NaN
 * (vertex/protocol.h). */
static vx_status obs_check(void *ctx, const vx_network *net, vx_phase phase,
                           const vx_observables *o)
{
  int *bad = ctx;
  double a, p, s;
  vx_nematic q;
  if (phase != VX_PHASE_START && phase != VX_PHASE_STEP_END) {
    if (!isnan(o->mean_area) || !isnan(o->mean_shape_index)) (*bad)++;
    return VX_OK;
  }
  vx_network_mean_shape(net, &a, &p, &s, &q);
  if (a != o->mean_area || p != o->mean_perimeter || s != o->mean_shape_index ||
      q.xx != o->mean_cell_elongation.xx || q.xy != o->mean_cell_elongation.xy)
    (*bad)++;
  bad[1]++;
  return VX_OK;
}

static void test_observables(void)
{
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_observables o = {.struct_size = sizeof(vx_observables)};
  int bad[2] = {0, 0};
  double s;
  vx_network_create_hexagonal(&net, 6, 6, NULL);
  vx_protocol_create(&p, net, NULL);
  vx_protocol_set_observer(p, obs_check, bad);
  vx_protocol_advance(p, 0.2);
  VXT_CHECK(bad[0] == 0 && bad[1] > 20,
            "observer: shape means equal vx_network_mean_shape() at every step (%d calls, %d "
            "differ or are not NaN within a step)",
            bad[1], bad[0]);
  vx_protocol_observables(p, &o);
  vx_network_mean_shape(net, NULL, NULL, &s, NULL);
  VXT_CHECK(o.mean_shape_index == s && s > 3.7,
            "vx_protocol_observables: mean shape index %.6f", o.mean_shape_index);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

static const vxt_case cases[] = {
    VXT_CASE(test_rebuild),
    VXT_CASE(test_matching),
    VXT_CASE(test_bad_input),
    VXT_CASE(test_shape),
    VXT_CASE(test_observables),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "polygons", cases, VXT_NCASES(cases));
}
