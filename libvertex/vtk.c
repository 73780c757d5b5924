/* VTK XML PolyData output (.vtp) of a network and time series of frames
 * with a ParaView collection (.pvd); vertex/vtk.h and docs/polygons-vtk.md
 * describe the layout. Everything is computed before the file system is
 * touched, and every file is written atomically (io.c). */
#include "geometry.h"
#include "io_internal.h"
#include "shape.h"
#include "vertex/vtk.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* ---------------------------------------------------------------------- */
/* base64 (RFC 4648) of one contiguous stream: VTK's inline binary format  */
/* is the base64 of the UInt64 byte count followed by the raw data.         */

typedef struct {
  FILE *f;
  unsigned char carry[3];
  int n;
} vx__b64;

static void vx__b64_emit(vx__b64 *b, int len)
{
  static const char tab[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  unsigned v = ((unsigned)b->carry[0] << 16) | ((unsigned)b->carry[1] << 8) | b->carry[2];
  char out[4];
  out[0] = tab[(v >> 18) & 63];
  out[1] = tab[(v >> 12) & 63];
  out[2] = len > 1 ? tab[(v >> 6) & 63] : '=';
  out[3] = len > 2 ? tab[v & 63] : '=';
  fwrite(out, 1, 4, b->f);
}

static void vx__b64_put(vx__b64 *b, const void *data, size_t len)
{
  const unsigned char *p = data;
  size_t i;
  for (i = 0; i < len; i++) {
    b->carry[b->n++] = p[i];
    if (b->n == 3) {
      vx__b64_emit(b, 3);
      b->n = 0;
    }
  }
}

static void vx__b64_end(vx__b64 *b)
{
  if (b->n) {
    int k;
    for (k = b->n; k < 3; k++) b->carry[k] = 0;
    vx__b64_emit(b, b->n);
    b->n = 0;
  }
}

static void vx__vtk_array(FILE *f, const char *type, const char *name, int ncomp,
                          const void *data, size_t count, size_t elem)
{
  vx__b64 b;
  uint64_t bytes = (uint64_t)(count * elem);
  fprintf(f, "        <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" "
             "NumberOfTuples=\"%zu\" format=\"binary\">\n          ",
          type, name, ncomp, count / (size_t)ncomp);
  b.f = f;
  b.n = 0;
  vx__b64_put(&b, &bytes, sizeof bytes);
  if (count) vx__b64_put(&b, data, count * elem);
  vx__b64_end(&b);
  fprintf(f, "\n        </DataArray>\n");
}

/* ---------------------------------------------------------------------- */
/* the data of one file                                                    */

typedef struct {
  const vx_network *net;
  unsigned fields;
  int series;   /* write TimeValue and step */
  double time;
  long step;
  size_t npts, nl, np; /* points, lines (bonds), polygons (cells) */
  double *pts;         /* 3 npts */
  int64_t *vid;        /* npts */
  int64_t *lconn, *loff, *pconn, *poff;
  /* cell data, nl + np entries, lines first */
  int64_t *cell_id, *bond_index;
  int32_t *sides;
  double *area, *perim, *shape, *elong, *enorm, *eangle, *tension, *length;
} vx__vtk;

static void vx__vtk_free(vx__vtk *v)
{
  vx__free(v->pts);
  vx__free(v->vid);
  vx__free(v->lconn);
  vx__free(v->loff);
  vx__free(v->pconn);
  vx__free(v->poff);
  vx__free(v->cell_id);
  vx__free(v->bond_index);
  vx__free(v->sides);
  vx__free(v->area);
  vx__free(v->perim);
  vx__free(v->shape);
  vx__free(v->elong);
  vx__free(v->enorm);
  vx__free(v->eangle);
  vx__free(v->tension);
  vx__free(v->length);
}

/* The lattice vector h floor(h^-1 r) that brings r into the box. */
static void vx__box_offset(const vx_network *net, const double r[2], double off[2])
{
  const double *h = net->h;
  double det = vx__box_area(net);
  double u0 = (h[3] * r[0] - h[1] * r[1]) / det, u1 = (-h[2] * r[0] + h[0] * r[1]) / det;
  double f0 = floor(u0), f1 = floor(u1);
  off[0] = h[0] * f0 + h[1] * f1;
  off[1] = h[2] * f0 + h[3] * f1;
}

static vx_status vx__vtk_prepare(vx__vtk *v)
{
  const vx_network *net = v->net;
  size_t nc = net->nc, ne = net->cell_start[nc], n, b, c, k, i;
  int bonds = (v->fields & VX_VTK_BONDS) != 0;
  int *verts = NULL;
  double *xy = NULL;
  v->np = nc;
  v->nl = bonds ? net->nb : 0;
  v->npts = ne + 2 * v->nl;
  n = v->nl + v->np;
  v->pts = vx__malloc_array(3 * (v->npts ? v->npts : 1), sizeof(double));
  v->vid = vx__malloc_array(v->npts ? v->npts : 1, sizeof(int64_t));
  v->lconn = vx__malloc_array(2 * (v->nl ? v->nl : 1), sizeof(int64_t));
  v->loff = vx__malloc_array(v->nl ? v->nl : 1, sizeof(int64_t));
  v->pconn = vx__malloc_array(ne ? ne : 1, sizeof(int64_t));
  v->poff = vx__malloc_array(nc ? nc : 1, sizeof(int64_t));
  v->cell_id = vx__malloc_array(n ? n : 1, sizeof(int64_t));
  v->bond_index = vx__malloc_array(n ? n : 1, sizeof(int64_t));
  v->sides = vx__malloc_array(n ? n : 1, sizeof(int32_t));
  v->area = vx__malloc_array(n ? n : 1, sizeof(double));
  v->perim = vx__malloc_array(n ? n : 1, sizeof(double));
  v->shape = vx__malloc_array(n ? n : 1, sizeof(double));
  v->elong = vx__malloc_array(2 * (n ? n : 1), sizeof(double));
  v->enorm = vx__malloc_array(n ? n : 1, sizeof(double));
  v->eangle = vx__malloc_array(n ? n : 1, sizeof(double));
  v->tension = vx__malloc_array(n ? n : 1, sizeof(double));
  v->length = vx__malloc_array(n ? n : 1, sizeof(double));
  n = vx__max_sides(net);
  verts = vx__malloc_array(n ? n : 1, sizeof(int));
  xy = vx__malloc_array(2 * (n ? n : 1), sizeof(double));
  if (!v->pts || !v->vid || !v->lconn || !v->loff || !v->pconn || !v->poff || !v->cell_id ||
      !v->bond_index || !v->sides || !v->area || !v->perim || !v->shape || !v->elong ||
      !v->enorm || !v->eangle || !v->tension || !v->length || !verts || !xy) {
    vx__free(verts);
    vx__free(xy);
    return vx__fail(VX_ERR_NOMEM, "out of memory preparing the VTK file of %zu cells", nc);
  }
  /* bond lines: points 0 .. 2 nl - 1, midpoint in the box */
  for (b = 0; b < v->nl; b++) {
    int m = net->bond_v[2 * b];
    double l[2], r[2], off[2];
    vx__bond_vector(net, (int)b, l);
    r[0] = net->pos[2 * m] + 0.5 * l[0];
    r[1] = net->pos[2 * m + 1] + 0.5 * l[1];
    vx__box_offset(net, r, off);
    v->pts[6 * b] = net->pos[2 * m] - off[0];
    v->pts[6 * b + 1] = net->pos[2 * m + 1] - off[1];
    v->pts[6 * b + 2] = 0;
    v->pts[6 * b + 3] = v->pts[6 * b] + l[0];
    v->pts[6 * b + 4] = v->pts[6 * b + 1] + l[1];
    v->pts[6 * b + 5] = 0;
    v->vid[2 * b] = net->vid[m];
    v->vid[2 * b + 1] = net->vid[net->bond_v[2 * b + 1]];
    v->lconn[2 * b] = (int64_t)(2 * b);
    v->lconn[2 * b + 1] = (int64_t)(2 * b + 1);
    v->loff[b] = (int64_t)(2 * b + 2);
    v->cell_id[b] = -1;
    v->bond_index[b] = (int64_t)b;
    v->sides[b] = 0;
    v->area[b] = v->perim[b] = v->shape[b] = v->enorm[b] = v->eangle[b] = NAN;
    v->elong[2 * b] = v->elong[2 * b + 1] = NAN;
    v->tension[b] = net->tension[b];
    v->length[b] = vx__bond_length(net, b);
  }
  /* cell polygons: whole, centroid in the box */
  for (c = 0, i = 2 * v->nl; c < nc; c++) {
    size_t j = v->nl + c, ns = vx__cell_polygon(net, c, verts, xy);
    vx__cell_shape sh;
    double off[2] = {0, 0};
    int ok = vx__cell_shape_of(net, c, &sh);
    if (ok) vx__box_offset(net, sh.centroid, off);
    for (k = 0; k < ns; k++, i++) {
      v->pts[3 * i] = xy[2 * k] - off[0];
      v->pts[3 * i + 1] = xy[2 * k + 1] - off[1];
      v->pts[3 * i + 2] = 0;
      v->vid[i] = net->vid[verts[k]];
      v->pconn[net->cell_start[c] + k] = (int64_t)i;
    }
    v->poff[c] = (int64_t)(net->cell_start[c + 1]);
    v->cell_id[j] = net->cid[c];
    v->bond_index[j] = -1;
    v->sides[j] = (int32_t)ns;
    v->area[j] = sh.area;
    v->perim[j] = sh.perimeter;
    v->shape[j] = ok ? sh.perimeter / sqrt(sh.area) : NAN;
    v->elong[2 * j] = sh.q[0];
    v->elong[2 * j + 1] = sh.q[1];
    v->enorm[j] = hypot(sh.q[0], sh.q[1]);
    v->eangle[j] = ok ? 0.5 * atan2(sh.q[1], sh.q[0]) : NAN;
    v->tension[j] = v->length[j] = NAN;
  }
  vx__free(verts);
  vx__free(xy);
  return VX_OK;
}

static vx_status vx__vtk_file(FILE *f, const void *ctx)
{
  const vx__vtk *v = ctx;
  const vx_network *net = v->net;
  const uint16_t one = 1;
  size_t n = v->nl + v->np;
  double box[4];
  box[0] = net->h[0];
  box[1] = net->h[1];
  box[2] = net->h[2];
  box[3] = net->h[3];
  fprintf(f, "<?xml version=\"1.0\"?>\n");
  fprintf(f, "<!-- written by libvertex %s; layout: docs/polygons-vtk.md -->\n", vx_version());
  fprintf(f, "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"%s\" "
             "header_type=\"UInt64\">\n",
          *(const unsigned char *)&one ? "LittleEndian" : "BigEndian");
  fprintf(f, "  <PolyData>\n    <FieldData>\n");
  vx__vtk_array(f, "Float64", "box", 4, box, 4, sizeof(double));
  if (v->series) {
    int64_t step = v->step;
    vx__vtk_array(f, "Float64", "TimeValue", 1, &v->time, 1, sizeof(double));
    vx__vtk_array(f, "Int64", "step", 1, &step, 1, sizeof step);
  }
  fprintf(f, "    </FieldData>\n");
  fprintf(f, "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"0\" NumberOfLines=\"%zu\" "
             "NumberOfStrips=\"0\" NumberOfPolys=\"%zu\">\n",
          v->npts, v->nl, v->np);
  fprintf(f, "      <PointData>\n");
  vx__vtk_array(f, "Int64", "vertex_id", 1, v->vid, v->npts, sizeof(int64_t));
  fprintf(f, "      </PointData>\n      <CellData>\n");
  if (v->fields & VX_VTK_CELL_ID)
    vx__vtk_array(f, "Int64", "cell_id", 1, v->cell_id, n, sizeof(int64_t));
  if (v->fields & VX_VTK_AREA) vx__vtk_array(f, "Float64", "area", 1, v->area, n, sizeof(double));
  if (v->fields & VX_VTK_PERIMETER)
    vx__vtk_array(f, "Float64", "perimeter", 1, v->perim, n, sizeof(double));
  if (v->fields & VX_VTK_SHAPE_INDEX)
    vx__vtk_array(f, "Float64", "shape_index", 1, v->shape, n, sizeof(double));
  if (v->fields & VX_VTK_ELONGATION) {
    vx__vtk_array(f, "Float64", "elongation", 2, v->elong, 2 * n, sizeof(double));
    vx__vtk_array(f, "Float64", "elongation_norm", 1, v->enorm, n, sizeof(double));
    vx__vtk_array(f, "Float64", "elongation_angle", 1, v->eangle, n, sizeof(double));
  }
  if (v->fields & VX_VTK_SIDES) vx__vtk_array(f, "Int32", "sides", 1, v->sides, n, sizeof(int32_t));
  if (v->fields & VX_VTK_BONDS) {
    vx__vtk_array(f, "Int64", "bond_index", 1, v->bond_index, n, sizeof(int64_t));
    vx__vtk_array(f, "Float64", "tension", 1, v->tension, n, sizeof(double));
    vx__vtk_array(f, "Float64", "length", 1, v->length, n, sizeof(double));
  }
  fprintf(f, "      </CellData>\n      <Points>\n");
  vx__vtk_array(f, "Float64", "Points", 3, v->pts, 3 * v->npts, sizeof(double));
  fprintf(f, "      </Points>\n      <Verts>\n");
  vx__vtk_array(f, "Int64", "connectivity", 1, NULL, 0, sizeof(int64_t));
  vx__vtk_array(f, "Int64", "offsets", 1, NULL, 0, sizeof(int64_t));
  fprintf(f, "      </Verts>\n      <Lines>\n");
  vx__vtk_array(f, "Int64", "connectivity", 1, v->lconn, 2 * v->nl, sizeof(int64_t));
  vx__vtk_array(f, "Int64", "offsets", 1, v->loff, v->nl, sizeof(int64_t));
  fprintf(f, "      </Lines>\n      <Strips>\n");
  vx__vtk_array(f, "Int64", "connectivity", 1, NULL, 0, sizeof(int64_t));
  vx__vtk_array(f, "Int64", "offsets", 1, NULL, 0, sizeof(int64_t));
  fprintf(f, "      </Strips>\n      <Polys>\n");
  vx__vtk_array(f, "Int64", "connectivity", 1, v->pconn, net->cell_start[net->nc],
                sizeof(int64_t));
  vx__vtk_array(f, "Int64", "offsets", 1, v->poff, v->np, sizeof(int64_t));
  fprintf(f, "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
  return VX_OK;
}

/* Positions, box and tensions finite (the only state a VTK file cannot
 * show); inverted cells are written, with NaN shape fields. */
static vx_status vx__vtk_check(const vx_network *net)
{
  size_t i;
  for (i = 0; i < 4; i++)
    if (!isfinite(net->h[i]))
      return vx__fail(VX_ERR_NUMERIC, "VTK output: box entry %zu is not finite", i);
  if (!(vx__box_area(net) > 0))
    return vx__fail(VX_ERR_NUMERIC, "VTK output: box area det h = %g is not positive",
                    vx__box_area(net));
  for (i = 0; i < 2 * net->nv; i++)
    if (!isfinite(net->pos[i]))
      return vx__fail(VX_ERR_NUMERIC, "VTK output: vertex %zu has a non-finite position", i / 2);
  for (i = 0; i < net->nb; i++)
    if (!isfinite(net->tension[i]))
      return vx__fail(VX_ERR_NUMERIC, "VTK output: bond %zu has a non-finite tension", i);
  return VX_OK;
}

static vx_status vx__vtk_write(const vx_network *net, const char *path, unsigned fields,
                               int series, double time, long step)
{
  vx__vtk v;
  vx_status st;
  if (!net || !path) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_write_vtk: NULL argument");
  if (fields & ~(unsigned)VX_VTK_ALL)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_write_vtk: unknown field bits 0x%x",
                    fields & ~(unsigned)VX_VTK_ALL);
  if ((st = vx__vtk_check(net)) != VX_OK) return st;
  memset(&v, 0, sizeof v);
  v.net = net;
  v.fields = fields;
  v.series = series;
  v.time = time;
  v.step = step;
  st = vx__vtk_prepare(&v);
  if (st == VX_OK) st = vx__atomic_write(path, vx__vtk_file, &v);
  vx__vtk_free(&v);
  return st;
}

vx_status vx_network_write_vtk_fields(const vx_network *net, const char *path, unsigned fields)
{
  return vx__vtk_write(net, path, fields, 0, 0, 0);
}

vx_status vx_network_write_vtk(const vx_network *net, const char *path)
{
  return vx__vtk_write(net, path, VX_VTK_ALL, 0, 0, 0);
}

/* ---------------------------------------------------------------------- */
/* time series                                                             */

struct vx_vtk_series {
  char *prefix;
  const char *base; /* file part of prefix */
  vx_vtk_series_options o;
  size_t nframes, cap;
  double *times;
};

void vx_vtk_series_options_init(vx_vtk_series_options *opts)
{
  if (!vx__struct_init(opts, sizeof *opts)) return;
  opts->interval = 1;
  opts->fields = VX_VTK_ALL;
  opts->write_start = 1;
}

vx_status vx_vtk_series_create(vx_vtk_series **out, const char *prefix,
                               const vx_vtk_series_options *opts)
{
  vx_vtk_series *s;
  vx_vtk_series_options o;
  size_t len;
  const char *slash;
  vx_status st;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_vtk_series_create: out is NULL");
  *out = NULL;
  if (!prefix || !prefix[0])
    return vx__fail(VX_ERR_INVALID_ARG, "vx_vtk_series_create: prefix is NULL or empty");
  if (opts) o = *opts;
  else vx_vtk_series_options_init(&o);
  if ((st = vx__struct_size_check(NULL, "vx_vtk_series_options", o.struct_size, sizeof o, 1)) !=
      VX_OK)
    return st;
  if (o.interval < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_vtk_series_options.interval = %ld must be >= 1",
                    o.interval);
  if (o.fields & ~(unsigned)VX_VTK_ALL)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_vtk_series_options.fields: unknown bits 0x%x",
                    o.fields & ~(unsigned)VX_VTK_ALL);
  len = strlen(prefix);
  if (prefix[len - 1] == '/')
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_vtk_series_create: prefix '%s' names a directory, not a file prefix",
                    prefix);
  s = vx__calloc(1, sizeof *s);
  if (s) s->prefix = vx__malloc(len + 1);
  if (!s || !s->prefix) {
    vx__free(s);
    return vx__fail(VX_ERR_NOMEM, "out of memory creating a VTK series");
  }
  memcpy(s->prefix, prefix, len + 1);
  slash = strrchr(s->prefix, '/');
  s->base = slash ? slash + 1 : s->prefix;
  s->o = o;
  *out = s;
  return VX_OK;
}

void vx_vtk_series_destroy(vx_vtk_series *s)
{
  if (!s) return;
  vx__free(s->prefix);
  vx__free(s->times);
  vx__free(s);
}

size_t vx_vtk_series_frame_count(const vx_vtk_series *s) { return s ? s->nframes : 0; }

/* XML attribute text of a file name. */
static void vx__xml_text(FILE *f, const char *s)
{
  for (; *s; s++) switch (*s) {
    case '&': fputs("&amp;", f); break;
    case '<': fputs("&lt;", f); break;
    case '>': fputs("&gt;", f); break;
    case '"': fputs("&quot;", f); break;
    case '\'': fputs("&apos;", f); break;
    default: fputc(*s, f);
    }
}

typedef struct {
  const vx_vtk_series *s;
  size_t nframes;
  const double *times;
} vx__pvd;

static vx_status vx__pvd_file(FILE *f, const void *ctx)
{
  const vx__pvd *p = ctx;
  const uint16_t one = 1;
  size_t k;
  fprintf(f, "<?xml version=\"1.0\"?>\n");
  fprintf(f, "<!-- written by libvertex %s -->\n", vx_version());
  fprintf(f, "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"%s\">\n  <Collection>\n",
          *(const unsigned char *)&one ? "LittleEndian" : "BigEndian");
  for (k = 0; k < p->nframes; k++) {
    fprintf(f, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"", p->times[k]);
    vx__xml_text(f, p->s->base);
    fprintf(f, "_%06zu.vtp\"/>\n", k);
  }
  fprintf(f, "  </Collection>\n</VTKFile>\n");
  return VX_OK;
}

static vx_status vx__series_frame(vx_vtk_series *s, const vx_network *net, double time,
                                  long step)
{
  size_t len;
  char *path, *pvd;
  vx_status st;
  vx__pvd p;
  if (!s || !net) return vx__fail(VX_ERR_INVALID_ARG, "vx_vtk_series_write: NULL argument");
  if (!isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG, "vx_vtk_series_write: time %g is not finite", time);
  if (s->nframes == s->cap) {
    size_t nc = s->cap ? 2 * s->cap : 64;
    double *t = vx__realloc_array(s->times, nc, sizeof(double));
    if (!t) return vx__fail(VX_ERR_NOMEM, "out of memory growing a VTK series");
    s->times = t;
    s->cap = nc;
  }
  len = strlen(s->prefix) + 32;
  path = vx__malloc(len);
  pvd = vx__malloc(len);
  if (!path || !pvd) {
    vx__free(path);
    vx__free(pvd);
    return vx__fail(VX_ERR_NOMEM, "out of memory naming a VTK frame");
  }
  snprintf(path, len, "%s_%06zu.vtp", s->prefix, s->nframes);
  snprintf(pvd, len, "%s.pvd", s->prefix);
  st = vx__vtk_write(net, path, s->o.fields, 1, time, step);
  if (st == VX_OK) {
    s->times[s->nframes] = time;
    p.s = s;
    p.nframes = s->nframes + 1;
    p.times = s->times;
    st = vx__atomic_write(pvd, vx__pvd_file, &p);
    if (st == VX_OK) s->nframes++;
  }
  vx__free(path);
  vx__free(pvd);
  return st;
}

vx_status vx_vtk_series_write(vx_vtk_series *s, const vx_network *net, double time)
{
  return vx__series_frame(s, net, time, s ? (long)s->nframes : 0);
}

vx_status vx_vtk_series_observer(void *ctx, const vx_network *net, vx_phase phase,
                                 const vx_observables *obs)
{
  vx_vtk_series *s = ctx;
  double t = obs ? obs->time : 0;
  long step = obs ? obs->step : 0;
  if (!s) return vx__fail(VX_ERR_INVALID_ARG, "vx_vtk_series_observer: ctx is NULL");
  if (phase == VX_PHASE_START && s->o.write_start) return vx__series_frame(s, net, t, step);
  if (phase == VX_PHASE_STEP_END && step % s->o.interval == 0)
    return vx__series_frame(s, net, t, step);
  return VX_OK;
}
