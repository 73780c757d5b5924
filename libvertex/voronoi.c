/* A disordered start: the periodic Voronoi tessellation of random seeds,
 * with optional Lloyd steps (docs/polygons-vtk.md). The Delaunay
 * triangulation comes from Qhull's reentrant library on the seeds and
 * their periodic images within a margin of the box; the network is built
 * by the polygon constructor with exact image shifts. */
#include "network_internal.h"

#include <gsl/gsl_rng.h>
#include <libqhull_r/qhull_ra.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define VX_VORONOI_MIN_CELLS 4
#define VX_VORONOI_MAX_CELLS 10000000
#define VX_VORONOI_MIN_ASPECT 0.01
#define VX_VORONOI_MAX_ASPECT 100.0
#define VX_VORONOI_MAX_LLOYD 10000
/* In a box only a few cells wide a Voronoi cell can touch its own periodic
 * image (the same vertex twice in one cell, which the network does not
 * allow): the seeds are then drawn again, from the same generator, up to
 * this many times. Measured: 30% of 4-cell square boxes, none of 500 with
 * 8 to 40 cells; boxes 3 cells wide about 10%. */
#define VX_VORONOI_MAX_DRAWS 20
/* First margin of periodic images around the box, in mean cell diameters
 * sqrt(A0): a Delaunay triangle of a seed in the box has its circumcircle
 * within two circumradii of the seed, and the largest empty circle among
 * 10^4 Poisson seeds has a radius ~1.8 sqrt(A0). The margin doubles until
 * every triangle is certified, up to the last value below (in box sizes). */
#define VX_VORONOI_MARGIN0 4.0
#define VX_VORONOI_MAX_MARGIN 4.0
/* Qhull: 2-d Delaunay (d), triangulated output (Qt), paraboloid scaled
 * (Qbb), coplanar points kept (Qc), point at infinity (Qz), no error on wide
 * facets (Q12): the options scipy.spatial.Delaunay uses. */
#define VX_QHULL_OPTIONS "qhull d Qt Qbb Qc Qz Q12"

/* A Delaunay triangle of the replicated seeds with at least one vertex in
 * the box, in its periodic class's canonical form: vertices b[0..2] (seed
 * indices, CCW, rotated so that the sequence (b, shift relative to b[0])
 * is smallest), d[] the shifts of b[1], b[2] relative to b[0], s0 the
 * image of b[0] in this copy. */
typedef struct {
  size_t b[3];
  int d[4];
  int s0[2];
  int central[3]; /* vertex r of the canonical form lies in the box */
  size_t cls;     /* class index, after sorting */
} vx__dtri;

/* Entry of a Voronoi cell: class t seen from seed `cell` at image offset
 * (dx, dy) of its canonical copy, at angle `ang` around the seed. */
typedef struct {
  size_t cell, t;
  int dx, dy;
  double ang;
} vx__star;

typedef struct {
  size_t n;        /* seeds */
  double lx, ly;   /* box */
  double *seed;    /* 2 n, in the box */
  /* result of one tessellation */
  size_t ncls;     /* Voronoi vertices = periodic Delaunay triangles */
  double *vpos;    /* 2 ncls */
  vx__star *star;  /* nstar entries, sorted by (cell, angle) */
  size_t nstar;
  size_t *start;   /* n + 1 */
} vx__voronoi;

static int vx__cmp_key(const vx__dtri *x, const vx__dtri *y)
{
  int r;
  for (r = 0; r < 3; r++)
    if (x->b[r] != y->b[r]) return x->b[r] < y->b[r] ? -1 : 1;
  for (r = 0; r < 4; r++)
    if (x->d[r] != y->d[r]) return x->d[r] < y->d[r] ? -1 : 1;
  return 0;
}

static int vx__cmp_dtri(const void *a, const void *b)
{
  const vx__dtri *x = a, *y = b;
  int c = vx__cmp_key(x, y);
  if (c) return c;
  if (x->s0[0] != y->s0[0]) return x->s0[0] < y->s0[0] ? -1 : 1;
  return (x->s0[1] > y->s0[1]) - (x->s0[1] < y->s0[1]);
}

static int vx__cmp_star(const void *a, const void *b)
{
  const vx__star *x = a, *y = b;
  if (x->cell != y->cell) return x->cell < y->cell ? -1 : 1;
  if (x->ang != y->ang) return x->ang < y->ang ? -1 : 1;
  return (x->t > y->t) - (x->t < y->t);
}

/* Circumcentre of (a, b, c) relative to a, and its radius. */
static void vx__circumcentre(const double *a, const double *b, const double *c, double u[2],
                             double *radius)
{
  double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
  double d = 2 * (bx * cy - by * cx), b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  u[0] = (cy * b2 - by * c2) / d;
  u[1] = (bx * c2 - cx * b2) / d;
  *radius = hypot(u[0], u[1]);
}

/* The canonical form of the CCW triangle with seeds base[], images sx[], sy[]. */
static void vx__canonical(const size_t base[3], const int sx[3], const int sy[3], vx__dtri *t)
{
  int r, best = -1;
  vx__dtri cand = {0}; /* (every field but cls is set below; cls by the caller) */
  for (r = 0; r < 3; r++) {
    int i0 = r, i1 = (r + 1) % 3, i2 = (r + 2) % 3;
    cand.b[0] = base[i0];
    cand.b[1] = base[i1];
    cand.b[2] = base[i2];
    cand.d[0] = sx[i1] - sx[i0];
    cand.d[1] = sy[i1] - sy[i0];
    cand.d[2] = sx[i2] - sx[i0];
    cand.d[3] = sy[i2] - sy[i0];
    cand.s0[0] = sx[i0];
    cand.s0[1] = sy[i0];
    cand.central[0] = !sx[i0] && !sy[i0];
    cand.central[1] = !sx[i1] && !sy[i1];
    cand.central[2] = !sx[i2] && !sy[i2];
    if (best < 0 || vx__cmp_key(&cand, t) < 0) {
      *t = cand;
      best = r;
    }
  }
}

/* Seeds and their images within `margin` of the box; the seeds first. */
static vx_status vx__replicate(const vx__voronoi *v, double margin, coordT **pts, size_t **base,
                               int **img, size_t *count)
{
  int kx = (int)ceil(margin / v->lx), ky = (int)ceil(margin / v->ly), sx, sy;
  size_t cap = v->n, m = 0, i, pass;
  *pts = NULL;
  *base = NULL;
  *img = NULL;
  /* count, then fill */
  for (pass = 0; pass < 2; pass++) {
    if (pass == 1) {
      *pts = vx__malloc_array(2 * cap, sizeof(coordT));
      *base = vx__malloc_array(cap, sizeof(size_t));
      *img = vx__malloc_array(2 * cap, sizeof(int));
      if (!*pts || !*base || !*img)
        return vx__fail(VX_ERR_NOMEM, "out of memory replicating %zu Voronoi seeds", cap);
    }
    m = 0;
    for (i = 0; i < v->n; i++, m++)
      if (pass == 1) {
        (*pts)[2 * m] = v->seed[2 * i];
        (*pts)[2 * m + 1] = v->seed[2 * i + 1];
        (*base)[m] = i;
        (*img)[2 * m] = (*img)[2 * m + 1] = 0;
      }
    for (sy = -ky; sy <= ky; sy++)
      for (sx = -kx; sx <= kx; sx++) {
        if (!sx && !sy) continue;
        for (i = 0; i < v->n; i++) {
          double x = v->seed[2 * i] + sx * v->lx, y = v->seed[2 * i + 1] + sy * v->ly;
          if (x < -margin || x > v->lx + margin || y < -margin || y > v->ly + margin) continue;
          if (pass == 1) {
            (*pts)[2 * m] = x;
            (*pts)[2 * m + 1] = y;
            (*base)[m] = i;
            (*img)[2 * m] = sx;
            (*img)[2 * m + 1] = sy;
          }
          m++;
        }
      }
    cap = m;
  }
  *count = m;
  return VX_OK;
}

/* The last line Qhull wrote to its error stream, for the message. */
static void vx__qhull_message(const char *buf, size_t size, char *out, size_t cap)
{
  size_t end = size, beg;
  while (end > 0 && (buf[end - 1] == '\n' || buf[end - 1] == ' ')) end--;
  beg = end;
  while (beg > 0 && buf[beg - 1] != '\n') beg--;
  if (end - beg >= cap) beg = end - (cap - 1);
  memcpy(out, buf + beg, end - beg);
  out[end - beg] = 0;
}

/* The Delaunay triangle of the replicated seeds id[0..2] (indices into
 * pts, base and img), in canonical form in *tri; *keep = 0 (and nothing
 * written) unless one of its vertices is a central seed. Ordered
 * counter-clockwise; VX_ERR_NOT_CONVERGED when it is not certified at this
 * margin. */
static vx_status vx__delaunay_triangle(const vx__voronoi *v, double margin, const coordT *pts,
                                       const size_t *base, const int *img, size_t id[3],
                                       vx__dtri *tri, int *keep)
{
  size_t bs[3];
  int sx[3], sy[3], central = 0, r;
  double u[2], rad, o, cxy[2];
  const double *p0, *p1, *p2;
  *keep = 0;
  for (r = 0; r < 3; r++)
    if (id[r] < v->n) central = 1;
  if (!central) return VX_OK;
  p0 = pts + 2 * id[0];
  p1 = pts + 2 * id[1];
  p2 = pts + 2 * id[2];
  o = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
  if (o == 0)
    return vx__fail(VX_ERR_NUMERIC, "Qhull returned a flat Delaunay triangle (seeds %zu, "
                                    "%zu, %zu collinear)",
                    base[id[0]], base[id[1]], base[id[2]]);
  if (o < 0) { /* counter-clockwise */
    size_t tmp = id[1];
    id[1] = id[2];
    id[2] = tmp;
    p1 = pts + 2 * id[1];
    p2 = pts + 2 * id[2];
  }
  /* certificate: the circumcircle lies inside the replicated region, so no
   * periodic seed outside it can be inside the circle */
  vx__circumcentre(p0, p1, p2, u, &rad);
  cxy[0] = p0[0] + u[0];
  cxy[1] = p0[1] + u[1];
  if (!(cxy[0] - rad >= -margin && cxy[0] + rad <= v->lx + margin && cxy[1] - rad >= -margin &&
        cxy[1] + rad <= v->ly + margin))
    return VX_ERR_NOT_CONVERGED;
  for (r = 0; r < 3; r++) {
    bs[r] = base[id[r]];
    sx[r] = img[2 * id[r]];
    sy[r] = img[2 * id[r] + 1];
  }
  vx__canonical(bs, sx, sy, tri);
  *keep = 1;
  return VX_OK;
}

/* Run Qhull on the replicated points; collect the triangles with a vertex
 * in the box. Returns VX_OK, or VX_ERR_NOT_CONVERGED when a triangle is not
 * certified at this margin (retry with a larger one). */
static vx_status vx__delaunay(const vx__voronoi *v, double margin, vx__dtri **tris,
                              size_t *ntris)
{
  coordT *pts = NULL;
  size_t *base = NULL, m = 0, cap = 0, nt = 0;
  int *img = NULL;
  qhT *qh = NULL;
  FILE *err = NULL;
  char *ebuf = NULL;
  size_t esize = 0;
  vx__dtri *t = NULL;
  vx_status st;
  int exitcode, curlong, totlong;
  char options[] = VX_QHULL_OPTIONS;

  *tris = NULL;
  *ntris = 0;
  if ((st = vx__replicate(v, margin, &pts, &base, &img, &m)) != VX_OK) goto done;
  if (m > (size_t)INT32_MAX) {
    st = vx__fail(VX_ERR_INVALID_ARG, "%zu replicated Voronoi seeds are too many for Qhull", m);
    goto done;
  }
  qh = vx__calloc(1, sizeof *qh);
  err = open_memstream(&ebuf, &esize); /* Qhull's messages go here, never to stderr */
  if (!qh || !err) {
    st = vx__fail(VX_ERR_NOMEM, "out of memory starting Qhull");
    goto done;
  }
  qh_zero(qh, err);
  exitcode = qh_new_qhull(qh, 2, (int)m, pts, False, options, NULL, err);
  if (exitcode) {
    char msg[200];
    fflush(err);
    vx__qhull_message(ebuf ? ebuf : "", ebuf ? esize : 0, msg, sizeof msg);
    st = vx__fail(exitcode == qh_ERRmem ? VX_ERR_NOMEM : VX_ERR_NUMERIC,
                  "Qhull failed on %zu seeds (%zu with images), exit code %d: %s", v->n, m,
                  exitcode, msg[0] ? msg : "(no message)");
  } else {
    facetT *facet;
    vertexT *vertex, **vertexp;
    cap = 2 * (size_t)qh->num_facets + 16;
    t = vx__malloc_array(cap, sizeof *t);
    if (!t) {
      st = vx__fail(VX_ERR_NOMEM, "out of memory collecting %d Delaunay triangles",
                    qh->num_facets);
    } else {
      st = VX_OK;
      FORALLfacets {
        size_t id[3];
        int k = 0, keep;
        vx__dtri tri = {0};
        if (facet->upperdelaunay) continue;
        FOREACHvertex_(facet->vertices) {
          int pid = qh_pointid(qh, vertex->point);
          if (k < 3) id[k] = pid >= 0 && (size_t)pid < m ? (size_t)pid : SIZE_MAX;
          k++;
        }
        if (k != 3 || id[0] == SIZE_MAX || id[1] == SIZE_MAX || id[2] == SIZE_MAX) continue;
        st = vx__delaunay_triangle(v, margin, pts, base, img, id, &tri, &keep);
        if (st != VX_OK) break;
        if (!keep) continue;
        if (nt == cap) {
          vx__dtri *q = vx__realloc_array(t, 2 * cap, sizeof *t);
          if (!q) {
            st = vx__fail(VX_ERR_NOMEM, "out of memory collecting Delaunay triangles");
            break;
          }
          t = q;
          cap *= 2;
        }
        t[nt++] = tri;
      }
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  qh_memfreeshort(qh, &curlong, &totlong);
done:
  if (err) fclose(err);
  free(ebuf); /* allocated by open_memstream */
  vx__free(qh);
  vx__free(pts);
  vx__free(base);
  vx__free(img);
  if (st == VX_OK) {
    *tris = t;
    *ntris = nt;
  } else {
    vx__free(t);
  }
  return st;
}

static void vx__voronoi_clear(vx__voronoi *v)
{
  vx__free(v->vpos);
  v->vpos = NULL;
  vx__free(v->star);
  v->star = NULL;
  vx__free(v->start);
  v->start = NULL;
  v->ncls = v->nstar = 0;
}

/* One tessellation of the current seeds: the periodic Delaunay triangles
 * (classes of translates, numbered in canonical order), their
 * circumcentres (the Voronoi vertices, placed from the canonical copy, so
 * the same whichever copy Qhull made), and for every seed its Voronoi cell
 * as the counter-clockwise list of (vertex, image offset). */
static vx_status vx__tessellate(vx__voronoi *v)
{
  double margin = VX_VORONOI_MARGIN0 * sqrt(v->lx * v->ly / (double)v->n);
  double limit = VX_VORONOI_MAX_MARGIN * (v->lx > v->ly ? v->lx : v->ly);
  vx__dtri *t = NULL;
  size_t nt = 0, i, c, k;
  vx_status st;
  vx__voronoi_clear(v);
  for (;;) {
    st = vx__delaunay(v, margin, &t, &nt);
    if (st != VX_ERR_NOT_CONVERGED) break;
    if (margin > limit)
      return vx__fail(VX_ERR_NUMERIC,
                      "periodic Delaunay triangulation of %zu seeds not certified with images "
                      "up to %g from the box",
                      v->n, margin);
    margin *= 2;
  }
  if (st != VX_OK) return st;
  qsort(t, nt, sizeof *t, vx__cmp_dtri);
  v->vpos = vx__malloc_array(2 * (nt ? nt : 1), sizeof(double));
  v->star = vx__malloc_array(3 * (nt ? nt : 1), sizeof(vx__star));
  v->start = vx__malloc_array(v->n + 1, sizeof(size_t));
  if (!v->vpos || !v->star || !v->start) {
    vx__free(t);
    vx__voronoi_clear(v);
    return vx__fail(VX_ERR_NOMEM, "out of memory building the Voronoi cells of %zu seeds", v->n);
  }
  for (i = 0; i < nt; i++) {
    vx__dtri *d = &t[i];
    int r;
    if (i == 0 || vx__cmp_key(&t[i - 1], d) != 0) {
      /* a new class: its Voronoi vertex from the canonical copy */
      const double *s0 = v->seed + 2 * d->b[0];
      double p1[2], p2[2], u[2], rad;
      p1[0] = v->seed[2 * d->b[1]] + d->d[0] * v->lx;
      p1[1] = v->seed[2 * d->b[1] + 1] + d->d[1] * v->ly;
      p2[0] = v->seed[2 * d->b[2]] + d->d[2] * v->lx;
      p2[1] = v->seed[2 * d->b[2] + 1] + d->d[3] * v->ly;
      vx__circumcentre(s0, p1, p2, u, &rad);
      v->vpos[2 * v->ncls] = s0[0] + u[0];
      v->vpos[2 * v->ncls + 1] = s0[1] + u[1];
      v->ncls++;
    }
    d->cls = v->ncls - 1;
    /* every vertex of this copy inside the box sees the Voronoi vertex at
     * the canonical position + h s0 */
    for (r = 0; r < 3; r++)
      if (d->central[r]) {
        vx__star *s = &v->star[v->nstar++];
        double x, y;
        s->cell = d->b[r];
        s->t = d->cls;
        s->dx = d->s0[0];
        s->dy = d->s0[1];
        x = v->vpos[2 * s->t] + s->dx * v->lx - v->seed[2 * s->cell];
        y = v->vpos[2 * s->t + 1] + s->dy * v->ly - v->seed[2 * s->cell + 1];
        s->ang = atan2(y, x);
      }
  }
  vx__free(t);
  /* a Voronoi cell is convex around its seed: angle order is CCW order */
  qsort(v->star, v->nstar, sizeof *v->star, vx__cmp_star);
  for (c = 0, k = 0; c <= v->n; c++) {
    while (k < v->nstar && v->star[k].cell < c) k++;
    v->start[c] = k;
  }
  return VX_OK;
}

/* Lloyd step: every seed to the area-weighted centroid of its cell,
 * wrapped into the box. */
static void vx__lloyd(vx__voronoi *v)
{
  size_t c, k;
  for (c = 0; c < v->n; c++) {
    size_t s = v->start[c], n = v->start[c + 1] - s;
    double a2 = 0, cx = 0, cy = 0, *sd = v->seed + 2 * c;
    for (k = 0; k < n; k++) {
      const vx__star *p = &v->star[s + k], *q = &v->star[s + (k + 1) % n];
      double px = v->vpos[2 * p->t] + p->dx * v->lx - sd[0];
      double py = v->vpos[2 * p->t + 1] + p->dy * v->ly - sd[1];
      double qx = v->vpos[2 * q->t] + q->dx * v->lx - sd[0];
      double qy = v->vpos[2 * q->t + 1] + q->dy * v->ly - sd[1];
      double cr = px * qy - qx * py;
      a2 += cr;
      cx += (px + qx) * cr;
      cy += (py + qy) * cr;
    }
    if (n >= 3 && a2 > 0) {
      double x = sd[0] + cx / (3 * a2), y = sd[1] + cy / (3 * a2);
      x -= v->lx * floor(x / v->lx);
      y -= v->ly * floor(y / v->ly);
      sd[0] = x < v->lx ? x : 0; /* x / lx rounding up to 1 */
      sd[1] = y < v->ly ? y : 0;
    }
  }
}

/* Does some cell see one Voronoi vertex twice (itself across the box)? */
static int vx__self_touching(const vx__voronoi *v)
{
  size_t c, a, b;
  for (c = 0; c < v->n; c++)
    for (a = v->start[c]; a < v->start[c + 1]; a++)
      for (b = a + 1; b < v->start[c + 1]; b++)
        if (v->star[a].t == v->star[b].t) return 1;
  return 0;
}

/* The network of the current tessellation, through the polygon
 * constructor with exact image shifts (edge t1 -> t2 of cell c: k = offset
 * of t2 - offset of t1). */
static vx_status vx__voronoi_network(const vx__voronoi *v, const vx_mechanics *m,
                                     vx_network **out)
{
  size_t *cv = vx__malloc_array(v->nstar ? v->nstar : 1, sizeof(size_t)), c, k;
  int *shift = vx__malloc_array(2 * (v->nstar ? v->nstar : 1), sizeof(int));
  vx_polygon_options o;
  vx_tensor box;
  vx_status st;
  if (!cv || !shift) {
    vx__free(cv);
    vx__free(shift);
    return vx__fail(VX_ERR_NOMEM, "out of memory building a Voronoi network of %zu cells", v->n);
  }
  for (c = 0; c < v->n; c++) {
    size_t s = v->start[c], n = v->start[c + 1] - s;
    for (k = 0; k < n; k++) {
      const vx__star *p = &v->star[s + k], *q = &v->star[s + (k + 1) % n];
      cv[s + k] = p->t;
      shift[2 * (s + k)] = q->dx - p->dx;
      shift[2 * (s + k) + 1] = q->dy - p->dy;
    }
  }
  vx_polygon_options_init(&o);
  o.edge_shift = shift;
  o.merge_tolerance = 0; /* the vertices are exact classes already */
  box.xx = v->lx;
  box.xy = 0;
  box.yx = 0;
  box.yy = v->ly;
  st = vx_network_create_polygons_with_options(out, v->ncls, v->vpos, v->n, v->start, cv, &box,
                                               m, &o);
  if (st != VX_OK && st != VX_ERR_NOMEM)
    st = vx__fail(VX_ERR_NUMERIC, "the Voronoi tessellation of %zu seeds is degenerate: %s", v->n,
                  vx_last_error());
  vx__free(cv);
  vx__free(shift);
  return st;
}

vx_status vx_network_create_voronoi(vx_network **out, size_t n_cells, double aspect,
                                    unsigned long seed, int lloyd_steps,
                                    const vx_mechanics *mech)
{
  vx_mechanics m;
  vx__voronoi v;
  gsl_rng *rng;
  vx_status st;
  size_t i;
  int step, draw;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_create_voronoi: out is NULL");
  *out = NULL;
  if (mech) m = *mech;
  else vx_mechanics_init(&m);
  if ((st = vx__mechanics_validate(&m)) != VX_OK) return st;
  if (n_cells < VX_VORONOI_MIN_CELLS || n_cells > VX_VORONOI_MAX_CELLS)
    return vx__fail(VX_ERR_INVALID_ARG, "Voronoi network of %zu cells: need %d to %d", n_cells,
                    VX_VORONOI_MIN_CELLS, VX_VORONOI_MAX_CELLS);
  if (!(aspect >= VX_VORONOI_MIN_ASPECT && aspect <= VX_VORONOI_MAX_ASPECT))
    return vx__fail(VX_ERR_INVALID_ARG, "Voronoi aspect ratio Lx/Ly = %g must be in [%g, %g]",
                    aspect, VX_VORONOI_MIN_ASPECT, VX_VORONOI_MAX_ASPECT);
  if (lloyd_steps < 0 || lloyd_steps > VX_VORONOI_MAX_LLOYD)
    return vx__fail(VX_ERR_INVALID_ARG, "lloyd_steps = %d must be in [0, %d]", lloyd_steps,
                    VX_VORONOI_MAX_LLOYD);
  memset(&v, 0, sizeof v);
  v.n = n_cells;
  /* box area n A0, Lx / Ly = aspect */
  v.ly = sqrt((double)n_cells * m.A0 / aspect);
  v.lx = aspect * v.ly;
  v.seed = vx__malloc_array(2 * n_cells, sizeof(double));
  rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!v.seed || !rng) {
    vx__free(v.seed);
    if (rng) gsl_rng_free(rng);
    return vx__fail(VX_ERR_NOMEM, "out of memory drawing %zu Voronoi seeds", n_cells);
  }
  gsl_rng_set(rng, seed);
  for (draw = 0; draw < VX_VORONOI_MAX_DRAWS; draw++) {
    for (i = 0; i < n_cells; i++) {
      v.seed[2 * i] = v.lx * gsl_rng_uniform(rng);
      v.seed[2 * i + 1] = v.ly * gsl_rng_uniform(rng);
    }
    st = vx__tessellate(&v);
    for (step = 0; step < lloyd_steps && st == VX_OK; step++) {
      vx__lloyd(&v);
      st = vx__tessellate(&v);
    }
    if (st != VX_OK || !vx__self_touching(&v)) break;
  }
  gsl_rng_free(rng);
  if (st == VX_OK && draw == VX_VORONOI_MAX_DRAWS)
    st = vx__fail(VX_ERR_NUMERIC,
                  "in %d draws of %zu seeds some Voronoi cell touched its own periodic image: "
                  "the box %g x %g is too narrow (make it at least ~4 cells wide)",
                  VX_VORONOI_MAX_DRAWS, n_cells, v.lx, v.ly);
  else if (st == VX_OK)
    st = vx__voronoi_network(&v, &m, out);
  vx__voronoi_clear(&v);
  vx__free(v.seed);
  return st;
}
