/* Versioned text format for networks (docs/file-format.md): exact doubles
 * as C99 hex floats, a validating reader that never trusts a count, and
 * atomic writes. */
#include "io_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define VX_NETWORK_MAGIC "libvertex-network"
#define VX_NETWORK_FORMAT 1
#define VX_MAX_SHIFT 1000000L /* image shifts beyond this are corrupt */
#define VX_MAX_FILE_BYTES ((size_t)1 << 34)

void vx__reader_init(vx_reader *r, const char *data, size_t size)
{
  r->p = data;
  r->end = data + size;
  r->line = 1;
  r->tok[0] = 0;
}

int vx__read_token(vx_reader *r)
{
  size_t n = 0;
  r->tok[0] = 0;
  for (;;) {
    while (r->p < r->end && (*r->p == ' ' || *r->p == '\t' || *r->p == '\r' || *r->p == '\n')) {
      if (*r->p == '\n') r->line++;
      r->p++;
    }
    if (r->p < r->end && *r->p == '#') {
      while (r->p < r->end && *r->p != '\n') r->p++;
      continue;
    }
    break;
  }
  if (r->p >= r->end) return 0;
  while (r->p < r->end && !(*r->p == ' ' || *r->p == '\t' || *r->p == '\r' || *r->p == '\n' ||
                            *r->p == '#')) {
    if (n + 1 >= sizeof r->tok) {
      r->tok[0] = 0;
      vx__fail(VX_ERR_FORMAT, "line %ld: token longer than %zu characters", r->line,
               sizeof r->tok - 1);
      return 0;
    }
    /* NUL bytes are not text */
    if (*r->p == 0) {
      r->tok[0] = 0;
      vx__fail(VX_ERR_FORMAT, "line %ld: NUL byte in the file", r->line);
      return 0;
    }
    r->tok[n++] = *r->p++;
  }
  r->tok[n] = 0;
  return 1;
}

static vx_status vx__missing(vx_reader *r, const char *what)
{
  if (vx_last_error()[0] && strstr(vx_last_error(), "token longer"))
    return VX_ERR_FORMAT;
  return vx__fail(VX_ERR_FORMAT, "line %ld: expected %s, found end of file", r->line, what);
}

vx_status vx__read_keyword(vx_reader *r, const char *kw)
{
  if (!vx__read_token(r)) return vx__missing(r, kw);
  if (strcmp(r->tok, kw) != 0)
    return vx__fail(VX_ERR_FORMAT, "line %ld: expected keyword '%s', found '%s'", r->line, kw,
                    r->tok);
  return VX_OK;
}

vx_status vx__read_double(vx_reader *r, const char *what, double *x)
{
  char *e;
  double v;
  if (!vx__read_token(r)) return vx__missing(r, what);
  errno = 0;
  v = strtod(r->tok, &e);
  if (e == r->tok || *e != 0)
    return vx__fail(VX_ERR_FORMAT, "line %ld: %s: '%s' is not a number", r->line, what, r->tok);
  if (!isfinite(v))
    return vx__fail(VX_ERR_FORMAT, "line %ld: %s is not finite ('%s')", r->line, what, r->tok);
  *x = v;
  return VX_OK;
}

vx_status vx__read_long(vx_reader *r, const char *what, long lo, long hi, long *x)
{
  char *e;
  long v;
  if (!vx__read_token(r)) return vx__missing(r, what);
  errno = 0;
  v = strtol(r->tok, &e, 10);
  if (e == r->tok || *e != 0 || errno == ERANGE)
    return vx__fail(VX_ERR_FORMAT, "line %ld: %s: '%s' is not an integer", r->line, what, r->tok);
  if (v < lo || v > hi)
    return vx__fail(VX_ERR_FORMAT, "line %ld: %s = %ld out of range [%ld, %ld]", r->line, what, v,
                    lo, hi);
  *x = v;
  return VX_OK;
}

vx_status vx__read_size(vx_reader *r, const char *what, size_t hi, size_t *x)
{
  long v = 0; /* set on success; initialised for -O3's flow analysis */
  vx_status st = vx__read_long(r, what, 0, hi > (size_t)LONG_MAX ? LONG_MAX : (long)hi, &v);
  if (st == VX_OK) *x = (size_t)v;
  return st;
}

vx_status vx__slurp(const char *path, char **data, size_t *size)
{
  FILE *f = fopen(path, "rb");
  char *buf = NULL;
  size_t n = 0, cap = 0;
  *data = NULL;
  *size = 0;
  if (!f) return vx__fail(VX_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
  for (;;) {
    size_t got;
    if (cap - n < 65536) {
      size_t nc = cap ? 2 * cap : 65536;
      char *q;
      if (nc > VX_MAX_FILE_BYTES) {
        fclose(f);
        vx__free(buf);
        return vx__fail(VX_ERR_IO, "'%s' is larger than %zu bytes", path, VX_MAX_FILE_BYTES);
      }
      q = vx__realloc(buf, nc + 1);
      if (!q) {
        fclose(f);
        vx__free(buf);
        return vx__fail(VX_ERR_NOMEM, "out of memory reading '%s'", path);
      }
      buf = q;
      cap = nc;
    }
    got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) break;
  }
  if (ferror(f)) {
    fclose(f);
    vx__free(buf);
    return vx__fail(VX_ERR_IO, "read error on '%s'", path);
  }
  fclose(f);
  buf[n] = 0;
  *data = buf;
  *size = n;
  return VX_OK;
}

/* ---------------------------------------------------------------------- */

static int vx__cmp_long(const void *a, const void *b)
{
  long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

/* ids must be distinct: sort a copy */
static vx_status vx__check_unique(const long *ids, size_t n, const char *what)
{
  long *c = vx__malloc_array(n ? n : 1, sizeof(long));
  size_t i;
  vx_status st = VX_OK;
  if (!c) return vx__fail(VX_ERR_NOMEM, "out of memory checking %s ids", what);
  if (n) { /* ids is NULL for an empty network: memcpy/qsort need non-NULL */
    memcpy(c, ids, n * sizeof(long));
    qsort(c, n, sizeof(long), vx__cmp_long);
  }
  for (i = 1; i < n; i++)
    if (c[i] == c[i - 1]) {
      st = vx__fail(VX_ERR_FORMAT, "%s id %ld appears twice", what, c[i]);
      break;
    }
  vx__free(c);
  return st;
}

/* The double attributes of item i of kind k (the fields with a file name,
 * in table order) after its structure columns. */
static void vx__print_attributes(FILE *f, const vx_network *net, vx__field_kind k, size_t i)
{
  size_t j;
  for (j = 0; j < vx__network_field_count; j++) {
    const vx__field *fl = &vx__network_fields[j];
    if (fl->kind == k && fl->file) fprintf(f, " %a", ((const double *)vx__field_data(net, fl))[i]);
  }
}

static vx_status vx__read_attributes(vx_reader *r, vx_network *net, vx__field_kind k, size_t i)
{
  size_t j;
  vx_status st;
  for (j = 0; j < vx__network_field_count; j++) {
    const vx__field *fl = &vx__network_fields[j];
    if (fl->kind != k || !fl->file) continue;
    if ((st = vx__read_double(r, fl->file, &((double *)vx__field_data(net, fl))[i])) != VX_OK)
      return st;
  }
  return VX_OK;
}

/* The header of the network section: box, mechanics, the next ids. */
static vx_status vx__parse_head(vx_reader *r, double h[4], vx_mechanics *m, long *nci, long *nvi)
{
  vx_status st;
  size_t k;
  if ((st = vx__read_keyword(r, "box")) != VX_OK) return st;
  for (k = 0; k < 4; k++)
    if ((st = vx__read_double(r, "box matrix entry", &h[k])) != VX_OK) return st;
  if (!(h[0] * h[3] - h[1] * h[2] > 0))
    return vx__fail(VX_ERR_FORMAT, "line %ld: box matrix has det h = %g <= 0", r->line,
                    h[0] * h[3] - h[1] * h[2]);
  if ((st = vx__read_keyword(r, "mechanics")) != VX_OK ||
      (st = vx__read_double(r, "K", &m->K)) != VX_OK ||
      (st = vx__read_double(r, "A0", &m->A0)) != VX_OK ||
      (st = vx__read_double(r, "Gamma", &m->Gamma)) != VX_OK ||
      (st = vx__read_double(r, "Lambda0", &m->Lambda0)) != VX_OK ||
      (st = vx__read_double(r, "Sigma_a", &m->Sigma_a)) != VX_OK ||
      (st = vx__read_double(r, "psi", &m->psi)) != VX_OK)
    return st;
  if ((st = vx__mechanics_validate(m)) != VX_OK)
    return vx__fail(VX_ERR_FORMAT, "line %ld: %s", r->line, vx_last_error());
  if ((st = vx__read_keyword(r, "ids")) != VX_OK ||
      (st = vx__read_long(r, "next cell id", 0, LONG_MAX, nci)) != VX_OK ||
      (st = vx__read_long(r, "next vertex id", 0, LONG_MAX, nvi)) != VX_OK)
    return st;

  return VX_OK;
}

/* The bond section into net (its vertices read). */
static vx_status vx__parse_bonds(vx_reader *r, vx_network *net)
{
  size_t nv = net->nv, nb, i, left;
  vx_status st;
  left = (size_t)(r->end - r->p);
  if ((st = vx__read_keyword(r, "bonds")) != VX_OK ||
      (st = vx__read_size(r, "bond count", left / 10 < INT_MAX / 4 ? left / 10 : INT_MAX / 4,
                          &nb)) != VX_OK)
    return st;
  if ((st = vx__network_reserve(net, nv, nb, 1, 1)) != VX_OK) return st;
  for (i = 0; i < nb; i++) {
    long a, b, kx, ky;
    if (nv == 0) {
      st = vx__fail(VX_ERR_FORMAT, "line %ld: bonds but no vertices", r->line);
      return st;
    }
    if ((st = vx__read_long(r, "bond start vertex", 0, (long)nv - 1, &a)) != VX_OK ||
        (st = vx__read_long(r, "bond end vertex", 0, (long)nv - 1, &b)) != VX_OK ||
        (st = vx__read_long(r, "bond shift kx", -VX_MAX_SHIFT, VX_MAX_SHIFT, &kx)) != VX_OK ||
        (st = vx__read_long(r, "bond shift ky", -VX_MAX_SHIFT, VX_MAX_SHIFT, &ky)) != VX_OK ||
        (st = vx__read_attributes(r, net, VX__PER_BOND, i)) != VX_OK)
      return st;
    net->bond_v[2 * i] = (int)a;
    net->bond_v[2 * i + 1] = (int)b;
    net->bond_k[2 * i] = (int)kx;
    net->bond_k[2 * i + 1] = (int)ky;
  }
  net->nb = nb;
  return VX_OK;
}

/* The cell section into net (its bonds read); ids below nci. */
static vx_status vx__parse_cells(vx_reader *r, vx_network *net, long nci)
{
  size_t nv = net->nv, nb = net->nb, nc, i, k, ne = 0, left;
  vx_status st;
  left = (size_t)(r->end - r->p);
  if ((st = vx__read_keyword(r, "cells")) != VX_OK ||
      (st = vx__read_size(r, "cell count", left / 12, &nc)) != VX_OK)
    return st;
  if ((st = vx__network_reserve(net, nv, nb, nc, 2 * nb)) != VX_OK) return st;
  net->cell_start[0] = 0;
  for (i = 0; i < nc; i++) {
    long id, e;
    size_t ns;
    if ((st = vx__read_long(r, "cell id", 0, nci - 1, &id)) != VX_OK ||
        (st = vx__read_attributes(r, net, VX__PER_CELL, i)) != VX_OK ||
        (st = vx__read_size(r, "cell side count", 2 * nb - ne, &ns)) != VX_OK)
      return st;
    if (!(net->cK[i] >= 0) || !(net->cA0[i] > 0) || !(net->cGamma[i] >= 0)) {
      st = vx__fail(VX_ERR_FORMAT, "line %ld: cell %zu needs K >= 0, A0 > 0, Gamma >= 0",
                    r->line, i);
      return st;
    }
    if (ns < 3) {
      st = vx__fail(VX_ERR_FORMAT, "line %ld: cell %zu has %zu sides (at least 3)", r->line, i,
                    ns);
      return st;
    }
    net->cid[i] = id;
    for (k = 0; k < ns; k++) {
      if ((st = vx__read_long(r, "cell edge (signed 1-based bond)", -(long)nb, (long)nb, &e)) !=
          VX_OK)
        return st;
      if (e == 0) {
        st = vx__fail(VX_ERR_FORMAT, "line %ld: cell edge 0 (edges are +-(bond index + 1))",
                      r->line);
        return st;
      }
      net->cell_edge[ne++] = e > 0 ? VX_EDGE(e - 1, 0) : VX_EDGE(-e - 1, 1);
    }
    net->cell_start[i + 1] = ne;
  }
  net->nc = nc;
  return VX_OK;
}

vx_status vx__network_parse(vx_reader *r, vx_network **out)
{
  vx_network *net = NULL;
  vx_status st;
  size_t nv, i;
  double h[4];
  vx_mechanics m;
  long nci, nvi;
  /* a count can never exceed the bytes left: each record takes > 1 byte */
  size_t left;

  *out = NULL;
  vx_mechanics_init(&m);
  if ((st = vx__parse_head(r, h, &m, &nci, &nvi)) != VX_OK) return st;

  left = (size_t)(r->end - r->p);
  if ((st = vx__read_keyword(r, "vertices")) != VX_OK ||
      (st = vx__read_size(r, "vertex count", left / 6 < INT_MAX / 2 ? left / 6 : INT_MAX / 2,
                          &nv)) != VX_OK)
    return st;
  if ((st = vx__network_alloc(&net, nv, 1, 1, 1)) != VX_OK) return st;
  net->mech = m;
  memcpy(net->h, h, sizeof h);
  net->next_cell_id = nci;
  net->next_vertex_id = nvi;
  for (i = 0; i < nv; i++) {
    long id;
    if ((st = vx__read_long(r, "vertex id", 0, nvi - 1, &id)) != VX_OK ||
        (st = vx__read_double(r, "vertex x", &net->pos[2 * i])) != VX_OK ||
        (st = vx__read_double(r, "vertex y", &net->pos[2 * i + 1])) != VX_OK)
      goto fail;
    net->vid[i] = id;
  }
  net->nv = nv;
  if ((st = vx__check_unique(net->vid, nv, "vertex")) != VX_OK) goto fail;

  if ((st = vx__parse_bonds(r, net)) != VX_OK) goto fail;
  if ((st = vx__parse_cells(r, net, nci)) != VX_OK) goto fail;
  if ((st = vx__read_keyword(r, "end")) != VX_OK) goto fail;
  if ((st = vx__check_unique(net->cid, net->nc, "cell")) != VX_OK) goto fail;
  /* positions are kept exactly as written (no re-wrapping): a bitwise
   * restart needs the same representation, not just the same geometry */
  if ((st = vx__network_check(net)) != VX_OK) {
    if (st != VX_ERR_NOMEM)
      st = vx__fail(VX_ERR_FORMAT, "invalid network: %s", vx_last_error());
    goto fail;
  }
  *out = net;
  return VX_OK;
fail:
  vx_network_destroy(net);
  return st;
}

vx_status vx__network_print(FILE *f, const vx_network *net)
{
  size_t i, k;
  const vx_mechanics *m = &net->mech;
  /* never write a state that cannot be read back */
  vx_status st = vx__network_check(net);
  if (st != VX_OK) return st;
  fprintf(f, "box %a %a %a %a\n", net->h[0], net->h[1], net->h[2], net->h[3]);
  fprintf(f, "mechanics %a %a %a %a %a %a\n", m->K, m->A0, m->Gamma, m->Lambda0, m->Sigma_a,
          m->psi);
  fprintf(f, "ids %ld %ld\n", net->next_cell_id, net->next_vertex_id);
  fprintf(f, "vertices %zu\n", net->nv);
  for (i = 0; i < net->nv; i++)
    fprintf(f, "%ld %a %a\n", net->vid[i], net->pos[2 * i], net->pos[2 * i + 1]);
  fprintf(f, "bonds %zu\n", net->nb);
  for (i = 0; i < net->nb; i++) {
    fprintf(f, "%d %d %d %d", net->bond_v[2 * i], net->bond_v[2 * i + 1], net->bond_k[2 * i],
            net->bond_k[2 * i + 1]);
    vx__print_attributes(f, net, VX__PER_BOND, i);
    fputc('\n', f);
  }
  fprintf(f, "cells %zu\n", net->nc);
  for (i = 0; i < net->nc; i++) {
    size_t s = net->cell_start[i], n = net->cell_start[i + 1] - s;
    fprintf(f, "%ld", net->cid[i]);
    vx__print_attributes(f, net, VX__PER_CELL, i);
    fprintf(f, " %zu", n);
    for (k = 0; k < n; k++) {
      int e = net->cell_edge[s + k];
      fprintf(f, " %d", VX_EDGE_REV(e) ? -(VX_EDGE_BOND(e) + 1) : VX_EDGE_BOND(e) + 1);
    }
    fputc('\n', f);
  }
  fprintf(f, "end\n");
  return VX_OK;
}

vx_status vx__atomic_write(const char *path, vx_write_fn fn, const void *ctx)
{
  size_t len = strlen(path);
  char *tmp = vx__malloc(len + 48);
  FILE *f;
  int fd = -1, k;
  vx_status st;
  if (!tmp) return vx__fail(VX_ERR_NOMEM, "out of memory writing '%s'", path);
  /* PATH.tmp.PID.K, created exclusively: O_EXCL makes the name unique
   * among threads and processes without any shared counter, and mode 0666
   * lets the umask decide the permissions, as for any file the caller
   * creates (mkstemp would make every output file 0600) */
  for (k = 0; k < 10000 && fd < 0; k++) {
    snprintf(tmp, len + 48, "%s.tmp.%ld.%d", path, (long)getpid(), k);
    fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    st = vx__fail(VX_ERR_IO, "cannot create a temporary file next to '%s': %s", path,
                  strerror(errno));
    vx__free(tmp);
    return st;
  }
  f = fdopen(fd, "w");
  if (!f) {
    st = vx__fail(VX_ERR_IO, "fdopen failed for '%s': %s", tmp, strerror(errno));
    close(fd);
    unlink(tmp);
    vx__free(tmp);
    return st;
  }
  st = fn(f, ctx);
  if (st == VX_OK && (fflush(f) != 0 || ferror(f) || fsync(fileno(f)) != 0))
    st = vx__fail(VX_ERR_IO, "write error on '%s': %s", tmp, strerror(errno));
  if (fclose(f) != 0 && st == VX_OK)
    st = vx__fail(VX_ERR_IO, "close failed on '%s': %s", tmp, strerror(errno));
  if (st == VX_OK && rename(tmp, path) != 0)
    st = vx__fail(VX_ERR_IO, "cannot rename '%s' to '%s': %s", tmp, path, strerror(errno));
  if (st != VX_OK) unlink(tmp);
  vx__free(tmp);
  return st;
}

static vx_status vx__network_file(FILE *f, const void *ctx)
{
  fprintf(f, "%s %d\n", VX_NETWORK_MAGIC, VX_NETWORK_FORMAT);
  fprintf(f, "# written by libvertex %s; format: docs/file-format.md\n", vx_version());
  return vx__network_print(f, ctx);
}

vx_status vx_network_write(const vx_network *net, const char *path)
{
  vx_status st;
  if (!net || !path) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_write: NULL argument");
  /* refuse NaN before touching the file system */
  if ((st = vx__network_check(net)) != VX_OK) return st;
  return vx__atomic_write(path, vx__network_file, net);
}

vx_status vx_network_read_buffer(vx_network **out, const char *data, size_t size)
{
  vx_reader r;
  long ver;
  vx_status st;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_read_buffer: out is NULL");
  *out = NULL;
  if (!data && size) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_read_buffer: data is NULL");
  vx__reader_init(&r, data ? data : "", size);
  if (!vx__read_token(&r) || strcmp(r.tok, VX_NETWORK_MAGIC) != 0)
    return vx__fail(VX_ERR_FORMAT, "line %ld: not a libvertex network file (expected '%s')",
                    r.line, VX_NETWORK_MAGIC);
  if ((st = vx__read_long(&r, "format version", 0, LONG_MAX, &ver)) != VX_OK) return st;
  if (ver != VX_NETWORK_FORMAT)
    return vx__fail(VX_ERR_VERSION, "network file format %ld is not supported (this is %d)", ver,
                    VX_NETWORK_FORMAT);
  return vx__network_parse(&r, out);
}

vx_status vx_network_read(vx_network **out, const char *path)
{
  char *data;
  size_t size;
  vx_status st;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_read: out is NULL");
  *out = NULL;
  if (!path) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_read: path is NULL");
  if ((st = vx__slurp(path, &data, &size)) != VX_OK) return st;
  st = vx_network_read_buffer(out, data, size);
  if (st != VX_OK && st != VX_ERR_NOMEM && st != VX_ERR_VERSION)
    st = vx__fail(st, "%s: %s", path, vx_last_error());
  vx__free(data);
  return st;
}
