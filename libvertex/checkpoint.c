/* Protocol checkpoints (docs/file-format.md, "Checkpoints"): everything a
 * bitwise restart needs, written atomically, validated on reading. */
#include "io_internal.h"
#include "protocol_internal.h"
#include "solver_internal.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define VX_CHECKPOINT_MAGIC "libvertex-checkpoint"
/* Format 4 (0.3) writes every scalar of the state and the options as one
 * "key = value" line from the field table below, which the reader uses
 * too (a field added to the table is written and read; a file that lacks
 * one is refused), then the generator, the solver's state, the pending
 * merges and the network as format 3. Formats 1-3 had positional lines,
 * read through the same table (the `line` of each field, in table
 * order): format 2 added the "dynamics" line (format 1 loads with the
 * quasistatic defaults); format 3 the solver's stop_bond_length (formats
 * 1-2 load with 0: the protocol's default, l_t1), delta_lambda once (the
 * "noise" line kept the resolved lambda0 only), the preconditioner
 * ("precond") instead of the matrix of the factor ("factor") and the
 * "local" line. */
#define VX_CHECKPOINT_FORMAT 4
#define VX_RNG_NAME "mt19937"

/* What a checkpoint's scalars are read into and written from. */
typedef struct vx__cp_record {
  vx_protocol *p; /* time, box, resolved lambda0, counts */
  vx_protocol_options *o;
  vx_topology_options *to;
  vx_solver_options *so;
  double noise_dl; /* formats 1-2: the "noise" line's copy of delta_lambda */
} vx__cp_record;

typedef enum { VX__CP_P, VX__CP_O, VX__CP_TO, VX__CP_SO, VX__CP_REC } vx__cp_base;
typedef enum {
  VX__CP_DOUBLE, /* finite */
  VX__CP_NAN,    /* finite or NaN */
  VX__CP_INT,    /* int or enum, in [lo, hi] */
  VX__CP_LONG,   /* long in [lo, hi] */
  VX__CP_ULONG,  /* unsigned long in [0, hi] */
  VX__CP_SIZE    /* size_t in [0, LONG_MAX] */
} vx__cp_type;

typedef struct vx__cp_field {
  const char *key;  /* format 4: "key = value" (also the name in messages) */
  const char *line; /* formats 1-3: the positional line it is on */
  vx__cp_base base;
  size_t offset;
  vx__cp_type type;
  long lo, hi;
  int since, until; /* the formats that have it: since <= v, and v < until (0: all) */
} vx__cp_field;

#define P_(f) VX__CP_P, offsetof(vx_protocol, f)
#define O_(f) VX__CP_O, offsetof(vx_protocol_options, f)
#define TO_(f) VX__CP_TO, offsetof(vx_topology_options, f)
#define SO_(f) VX__CP_SO, offsetof(vx_solver_options, f)

/* Every scalar of a checkpoint, once. The order is that of the lines and
 * positions of formats 1-3, which must not change; a new field goes at
 * the end with since = its format. Observers and schedules are not
 * saved (docs/protocol.md). */
static const vx__cp_field vx__cp_fields[] = {
    {"time", "time", P_(time), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"time_origin", "time", P_(t_origin), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"step", "time", P_(step), VX__CP_LONG, 0, LONG_MAX, 1, 0},
    {"box_mode", "boxmode", P_(mode), VX__CP_INT, 0, INT_MAX, 1, 0},
    {"rate", "boxmode", P_(rate), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"lx0", "boxmode", P_(lx0), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"ly0", "boxmode", P_(ly0), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"rho", "boxmode", P_(rho), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"gamma", "boxmode", P_(gamma), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"resolved_lambda0", "noise", P_(lambda0), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"noise_delta_lambda", "noise", VX__CP_REC, offsetof(vx__cp_record, noise_dl), VX__CP_DOUBLE,
     0, 0, 1, 3},
    {"dt", "options", O_(dt), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"tau", "options", O_(tau), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"delta_lambda", "options", O_(delta_lambda), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"lambda0", "options", O_(lambda0), VX__CP_NAN, 0, 0, 1, 0},
    {"seed", "options", O_(seed), VX__CP_ULONG, 0, LONG_MAX, 1, 0},
    {"topology", "options", O_(topology), VX__CP_INT, 0, 1, 1, 0},
    {"record_interval", "options", O_(record_interval), VX__CP_INT, 1, INT_MAX, 1, 0},
    {"max_substep_depth", "options", O_(max_substep_depth), VX__CP_INT, 0, 20, 1, 0},
    {"max_topology_rounds", "options", O_(max_topology_rounds), VX__CP_INT, 0, INT_MAX, 1, 0},
    {"topo.l_t1", "topology", TO_(l_t1), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"topo.l_new", "topology", TO_(l_new), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"topo.a_min", "topology", TO_(a_min), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"topo.constant_cell_number", "topology", TO_(constant_cell_number), VX__CP_INT, 0, 1, 1, 0},
    {"topo.lambda0", "topology", TO_(lambda0), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"topo.delta_lambda", "topology", TO_(delta_lambda), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"solver.method", "solver", SO_(method), VX__CP_INT, 0, 4, 1, 0},
    {"solver.force_tolerance", "solver", SO_(force_tolerance), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"solver.max_iterations", "solver", SO_(max_iterations), VX__CP_INT, 0, INT_MAX, 1, 0},
    {"solver.ordering", "solver", SO_(ordering), VX__CP_INT, 0, 3, 1, 0},
    {"solver.reuse_ordering", "solver", SO_(reuse_ordering), VX__CP_INT, 0, 1, 1, 0},
    {"solver.saddle_check", "solver", SO_(saddle_check), VX__CP_INT, 0, 2, 1, 0},
    {"solver.fire_dt", "solver", SO_(fire_dt), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"solver.fire_dt_max", "solver", SO_(fire_dt_max), VX__CP_DOUBLE, 0, 0, 1, 0},
    {"solver.lagged_factor", "solver", SO_(lagged_factor), VX__CP_INT, 0, 1, 1, 0},
    {"solver.max_pcg_iterations", "solver", SO_(max_pcg_iterations), VX__CP_INT, 0, INT_MAX, 1,
     0},
    {"solver.stop_bond_length", "solver", SO_(stop_bond_length), VX__CP_DOUBLE, 0, 0, 3, 0},
    {"dynamics", "dynamics", O_(dynamics), VX__CP_INT, 0, 1, 2, 0},
    {"friction", "dynamics", O_(friction), VX__CP_DOUBLE, 0, 0, 2, 0},
    {"integrator_dt", "dynamics", O_(integrator_dt), VX__CP_DOUBLE, 0, 0, 2, 0},
    {"global_interval", "local", O_(global_interval), VX__CP_INT, 1, INT_MAX, 3, 0},
    {"local_bond_length", "local", O_(local_bond_length), VX__CP_DOUBLE, 0, 0, 3, 0},
    {"local_cell_area", "local", O_(local_cell_area), VX__CP_DOUBLE, 0, 0, 3, 0},
    {"stationary_tensions", "local", O_(stationary_tensions), VX__CP_INT, 0, 1, 3, 0},
    {"counts.t1", "counts", P_(counts.t1), VX__CP_SIZE, 0, 0, 1, 0},
    {"counts.t1_reverted", "counts", P_(counts.t1_reverted), VX__CP_SIZE, 0, 0, 1, 0},
    {"counts.extrusions", "counts", P_(counts.extrusions), VX__CP_SIZE, 0, 0, 1, 0},
    {"counts.divisions", "counts", P_(counts.divisions), VX__CP_SIZE, 0, 0, 1, 0},
    {"counts.merges", "counts", P_(counts.merges), VX__CP_SIZE, 0, 0, 1, 0},
    {"counts.splits", "counts", P_(counts.splits), VX__CP_SIZE, 0, 0, 1, 0},
};
#define VX_CP_NFIELDS (sizeof vx__cp_fields / sizeof vx__cp_fields[0])

#undef P_
#undef O_
#undef TO_
#undef SO_

static int vx__cp_in(const vx__cp_field *f, long version)
{
  return f->since <= version && (f->until == 0 || version < f->until);
}

static void *vx__cp_addr(const vx__cp_field *f, const vx__cp_record *rec)
{
  char *b = NULL;
  switch (f->base) {
  case VX__CP_P: b = (char *)rec->p; break;
  case VX__CP_O: b = (char *)rec->o; break;
  case VX__CP_TO: b = (char *)rec->to; break;
  case VX__CP_SO: b = (char *)rec->so; break;
  case VX__CP_REC: b = (char *)rec; break;
  }
  return b + f->offset;
}

static void vx__cp_print_value(FILE *out, const vx__cp_field *f, const void *a)
{
  switch (f->type) {
  case VX__CP_DOUBLE:
  case VX__CP_NAN: fprintf(out, "%a", *(const double *)a); break;
  case VX__CP_INT: fprintf(out, "%d", *(const int *)a); break;
  case VX__CP_LONG: fprintf(out, "%ld", *(const long *)a); break;
  case VX__CP_ULONG: fprintf(out, "%lu", *(const unsigned long *)a); break;
  case VX__CP_SIZE: fprintf(out, "%zu", *(const size_t *)a); break;
  }
}

static int vx__finite_state(const vx_protocol *p)
{
  return isfinite(p->time) && isfinite(p->rate) && isfinite(p->rho) && isfinite(p->gamma) &&
         isfinite(p->lx0) && isfinite(p->ly0) && isfinite(p->lambda0);
}

static vx_status vx__checkpoint_file(FILE *f, const void *ctx)
{
  const vx_protocol *p = ctx;
  vx__cp_record rec;
  const unsigned char *state = gsl_rng_state(p->rng);
  size_t i, n = gsl_rng_size(p->rng);
  /* the table addresses the protocol's own structs (read only here) */
  rec.p = (vx_protocol *)p;
  rec.o = (vx_protocol_options *)&p->opt;
  rec.to = (vx_topology_options *)&p->topo_opt;
  rec.so = (vx_solver_options *)&p->solver_opt;
  rec.noise_dl = p->opt.delta_lambda;
  fprintf(f, "%s %d\n", VX_CHECKPOINT_MAGIC, VX_CHECKPOINT_FORMAT);
  fprintf(f, "# written by libvertex %s; format: docs/file-format.md\n", vx_version());
  for (i = 0; i < VX_CP_NFIELDS; i++) {
    const vx__cp_field *fl = &vx__cp_fields[i];
    if (!vx__cp_in(fl, VX_CHECKPOINT_FORMAT)) continue;
    fprintf(f, "%s = ", fl->key);
    vx__cp_print_value(f, fl, vx__cp_addr(fl, &rec));
    fputc('\n', f);
  }
  fprintf(f, "rng %s %zu ", VX_RNG_NAME, n);
  for (i = 0; i < n; i++) fprintf(f, "%02x", state[i]);
  fputc('\n', f);
  {
    /* the solver's lagged factor (as a preconditioner), for a bitwise restart */
    vx_status st = vx__solver_state_print(f, p->solver);
    if (st != VX_OK) return st;
  }
  /* pending merges of the topology module (they classify later splits) */
  fprintf(f, "merges %zu\n", p->net->log.n_merges);
  for (i = 0; i < p->net->log.n_merges; i++)
    fprintf(f, "%ld %ld %ld\n", p->net->log.merges[3 * i], p->net->log.merges[3 * i + 1],
            p->net->log.merges[3 * i + 2]);
  fprintf(f, "network\n");
  return vx__network_print(f, p->net);
}

vx_status vx_protocol_save(const vx_protocol *p, const char *path)
{
  vx_status st;
  if (!p || !path) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_save: NULL argument");
  if (!vx__finite_state(p))
    return vx__fail(VX_ERR_NUMERIC, "protocol state is not finite: checkpoint not written");
  /* never write a NaN: the network check refuses before the file is touched */
  if ((st = vx__network_check(p->net)) != VX_OK) return st;
  return vx__atomic_write(path, vx__checkpoint_file, p);
}

static vx_status vx__read_maybe_nan(vx_reader *r, const char *what, double *x)
{
  char *e;
  if (!vx__read_token(r))
    return vx__fail(VX_ERR_FORMAT, "line %ld: expected %s, found end of file", r->line, what);
  *x = strtod(r->tok, &e);
  if (e == r->tok || *e != 0 || isinf(*x))
    return vx__fail(VX_ERR_FORMAT, "line %ld: %s: '%s' is not a number", r->line, what, r->tok);
  return VX_OK;
}

/* One value of field f into its place in rec. */
static vx_status vx__cp_read_value(vx_reader *r, const vx__cp_field *f, vx__cp_record *rec)
{
  void *a = vx__cp_addr(f, rec);
  vx_status st = VX_OK;
  long v;
  switch (f->type) {
  case VX__CP_DOUBLE: return vx__read_double(r, f->key, a);
  case VX__CP_NAN: return vx__read_maybe_nan(r, f->key, a);
  case VX__CP_INT:
    if ((st = vx__read_long(r, f->key, f->lo, f->hi, &v)) == VX_OK) *(int *)a = (int)v;
    return st;
  case VX__CP_LONG: return vx__read_long(r, f->key, f->lo, f->hi, a);
  case VX__CP_ULONG:
    if ((st = vx__read_long(r, f->key, 0, f->hi, &v)) == VX_OK) *(unsigned long *)a = (unsigned long)v;
    return st;
  case VX__CP_SIZE: return vx__read_size(r, f->key, (size_t)LONG_MAX, a);
  }
  return vx__fail(VX_ERR_FORMAT, "line %ld: %s: unknown field type", r->line, f->key);
}

/* Formats 1-3: the positional lines, each keyword followed by the values
 * of its fields in table order. */
static vx_status vx__cp_read_lines(vx_reader *r, long version, vx__cp_record *rec)
{
  size_t i = 0;
  vx_status st;
  while (i < VX_CP_NFIELDS) {
    const char *line = vx__cp_fields[i].line;
    int opened = 0;
    for (; i < VX_CP_NFIELDS && strcmp(vx__cp_fields[i].line, line) == 0; i++) {
      if (!vx__cp_in(&vx__cp_fields[i], version)) continue;
      if (!opened && (st = vx__read_keyword(r, line)) != VX_OK) return st;
      opened = 1;
      if ((st = vx__cp_read_value(r, &vx__cp_fields[i], rec)) != VX_OK) return st;
    }
  }
  return VX_OK;
}

/* Format 4: "key = value" lines in any order up to the "rng" keyword
 * (consumed); every field of the table exactly once. */
static vx_status vx__cp_read_keys(vx_reader *r, long version, vx__cp_record *rec)
{
  unsigned char seen[VX_CP_NFIELDS];
  size_t i;
  vx_status st;
  memset(seen, 0, sizeof seen);
  for (;;) {
    if (!vx__read_token(r))
      /* before the end: the reader's own error (a NUL byte, a long token) */
      return r->p < r->end ? VX_ERR_FORMAT
                           : vx__fail(VX_ERR_FORMAT, "line %ld: expected a field or 'rng', "
                                                     "found end of file",
                                      r->line);
    if (strcmp(r->tok, "rng") == 0) break;
    for (i = 0; i < VX_CP_NFIELDS; i++)
      if (vx__cp_in(&vx__cp_fields[i], version) && strcmp(vx__cp_fields[i].key, r->tok) == 0)
        break;
    if (i == VX_CP_NFIELDS)
      return vx__fail(VX_ERR_FORMAT, "line %ld: unknown field '%s'", r->line, r->tok);
    if (seen[i])
      return vx__fail(VX_ERR_FORMAT, "line %ld: field '%s' given twice", r->line, r->tok);
    seen[i] = 1;
    if ((st = vx__read_keyword(r, "=")) != VX_OK ||
        (st = vx__cp_read_value(r, &vx__cp_fields[i], rec)) != VX_OK)
      return st;
  }
  for (i = 0; i < VX_CP_NFIELDS; i++)
    if (vx__cp_in(&vx__cp_fields[i], version) && !seen[i])
      return vx__fail(VX_ERR_FORMAT, "line %ld: field '%s' is missing", r->line,
                      vx__cp_fields[i].key);
  return VX_OK;
}

/* The scalars of a checkpoint into rec (options initialised first: the
 * fields an older format lacks keep their defaults), checked. */
static vx_status vx__cp_read_fields(vx_reader *r, long version, vx__cp_record *rec)
{
  vx_status st;
  vx_protocol_options_init(rec->o);
  vx_topology_options_init(rec->to);
  vx_solver_options_init(rec->so);
  rec->o->topo = rec->to;
  rec->o->solver = rec->so;
  /* older formats balance globally at every step, as 0.2 did */
  rec->o->global_interval = 1;
  st = version >= 4 ? vx__cp_read_keys(r, version, rec) : vx__cp_read_lines(r, version, rec);
  if (st != VX_OK) return st;
  if (!vx_box_mode_name(rec->p->mode))
    return vx__fail(VX_ERR_FORMAT, "line %ld: box mode %d is not a vx_box_mode", r->line,
                    (int)rec->p->mode);
  /* before format 3 delta_lambda was stored twice; the library kept the
   * copies equal, so a difference is a damaged file */
  if (version < 3 && !(rec->noise_dl == rec->o->delta_lambda))
    return vx__fail(VX_ERR_FORMAT, "delta_lambda %g of the \"noise\" line differs from the "
                                   "options' %g",
                    rec->noise_dl, rec->o->delta_lambda);
  return VX_OK;
}

static int vx__hexval(char c)
{
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/* The "rng" line after its keyword: the generator state (*rng_n bytes,
 * allocated into *rng_state). */
static vx_status vx__checkpoint_parse_rng(vx_reader *r, unsigned char **rng_state, size_t *rng_n)
{
  vx_status st;
  size_t n, i;
  const size_t max_rng = 1 << 16;
  if ((st = vx__read_keyword(r, VX_RNG_NAME)) != VX_OK ||
      (st = vx__read_size(r, "generator state size", max_rng, &n)) != VX_OK)
    return st;
  /* the hex string may be longer than a token: read it byte pair by pair */
  while (r->p < r->end && (*r->p == ' ' || *r->p == '\t')) r->p++;
  if ((size_t)(r->end - r->p) < 2 * n)
    return vx__fail(VX_ERR_FORMAT, "line %ld: generator state truncated", r->line);
  *rng_state = vx__malloc(n ? n : 1);
  if (!*rng_state) return vx__fail(VX_ERR_NOMEM, "out of memory reading the generator state");
  for (i = 0; i < n; i++) {
    int hi = vx__hexval(r->p[2 * i]), lo = vx__hexval(r->p[2 * i + 1]);
    if (hi < 0 || lo < 0) {
      vx__free(*rng_state);
      *rng_state = NULL;
      return vx__fail(VX_ERR_FORMAT, "line %ld: generator state: bad hex digit", r->line);
    }
    (*rng_state)[i] = (unsigned char)(16 * hi + lo);
  }
  r->p += 2 * n;
  *rng_n = n;
  return VX_OK;
}

/* Parse the protocol section into rec (scalars), the generator state,
 * the solver's state and the pending merges. */
static vx_status vx__checkpoint_parse(vx_reader *r, long version, vx__cp_record *rec,
                                      unsigned char **rng_state, size_t *rng_n, vx__pc_saved *pcs,
                                      double **fvals, size_t *fn, double *ftau, long **merges,
                                      size_t *nm)
{
  vx_status st;
  size_t i;
  if ((st = vx__cp_read_fields(r, version, rec)) != VX_OK) return st;
  /* format 4's field list ends at (and consumed) the "rng" keyword */
  if (version < 4 && (st = vx__read_keyword(r, "rng")) != VX_OK) return st;
  if ((st = vx__checkpoint_parse_rng(r, rng_state, rng_n)) != VX_OK) return st;
  if (version >= 3) {
    if ((st = vx__pc_parse(r, pcs)) != VX_OK) return st;
  } else {
    /* formats 1-2: the matrix of a factor of the network's own pattern */
    if ((st = vx__read_keyword(r, "factor")) != VX_OK ||
        (st = vx__read_size(r, "factor size", (size_t)(r->end - r->p) / 4, fn)) != VX_OK ||
        (st = vx__read_double(r, "factor shift", ftau)) != VX_OK)
      return st;
    *fvals = vx__malloc_array(*fn ? *fn : 1, sizeof(double));
    if (!*fvals) return vx__fail(VX_ERR_NOMEM, "out of memory reading the stored factor");
    for (i = 0; i < *fn; i++)
      if ((st = vx__read_double(r, "factor value", &(*fvals)[i])) != VX_OK) return st;
  }
  if ((st = vx__read_keyword(r, "merges")) != VX_OK ||
      (st = vx__read_size(r, "pending merge count", (size_t)(r->end - r->p) / 6, nm)) != VX_OK)
    return st;
  *merges = vx__malloc_array(3 * (*nm ? *nm : 1), sizeof(long));
  if (!*merges) return vx__fail(VX_ERR_NOMEM, "out of memory reading pending merges");
  for (i = 0; i < 3 * *nm; i++)
    if ((st = vx__read_long(r, "pending merge id", 0, LONG_MAX, &(*merges)[i])) != VX_OK)
      return st;
  return vx__read_keyword(r, "network");
}

vx_status vx_protocol_load(vx_protocol **out, vx_network **netp, const char *path)
{
  char *data = NULL;
  size_t size, rng_n = 0, fn = 0;
  unsigned char *rng_state = NULL;
  double *fvals = NULL, ftau = 0;
  long *merges = NULL;
  size_t nm = 0;
  vx__pc_saved pcs;
  vx_reader r;
  vx_protocol tmp, *p = NULL;
  vx_protocol_options o;
  vx_topology_options to;
  vx_solver_options so;
  vx__cp_record rec;
  vx_network *net = NULL;
  vx_status st;
  long ver;
  if (!out || !netp) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_load: NULL argument");
  *out = NULL;
  *netp = NULL;
  if (!path) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_load: path is NULL");
  if ((st = vx__slurp(path, &data, &size)) != VX_OK) return st;
  vx__reader_init(&r, data, size);
  memset(&tmp, 0, sizeof tmp);
  memset(&pcs, 0, sizeof pcs);
  if (!vx__read_token(&r) || strcmp(r.tok, VX_CHECKPOINT_MAGIC) != 0) {
    st = vx__fail(VX_ERR_FORMAT, "%s: line %ld: not a libvertex checkpoint", path, r.line);
    goto done;
  }
  if ((st = vx__read_long(&r, "format version", 0, LONG_MAX, &ver)) != VX_OK) goto done;
  if (ver < 1 || ver > VX_CHECKPOINT_FORMAT) {
    st = vx__fail(VX_ERR_VERSION, "%s: checkpoint format %ld is not supported (this is %d)", path,
                  ver, VX_CHECKPOINT_FORMAT);
    goto done;
  }
  rec.p = &tmp;
  rec.o = &o;
  rec.to = &to;
  rec.so = &so;
  rec.noise_dl = 0;
  if ((st = vx__checkpoint_parse(&r, ver, &rec, &rng_state, &rng_n, &pcs, &fvals, &fn, &ftau,
                                  &merges, &nm)) != VX_OK)
    goto done;
  if ((st = vx__network_parse(&r, &net)) != VX_OK) goto done;
  if ((st = vx__protocol_validate(&o)) != VX_OK) {
    st = vx__fail(VX_ERR_FORMAT, "%s: invalid options: %s", path, vx_last_error());
    goto done;
  }
  if ((st = vx__protocol_new(&p, net, &o)) != VX_OK) goto done;
  if (nm) {
    vx__free(net->log.merges);
    net->log.merges = merges;
    net->log.n_merges = nm;
    net->log.cap_merges = 3 * nm;
    merges = NULL;
  }
  if (rng_n != gsl_rng_size(p->rng)) {
    st = vx__fail(VX_ERR_FORMAT, "%s: generator state has %zu bytes, this build expects %zu",
                  path, rng_n, gsl_rng_size(p->rng));
    goto done;
  }
  memcpy(gsl_rng_state(p->rng), rng_state, rng_n);
  if (ver < 3 && fn > 0) {
    /* an older checkpoint: its factor was of the network's own pattern */
    if ((st = vx__solver_factor_values_import(p->solver, net, fn, fvals, ftau)) != VX_OK) {
      st = vx__fail(st == VX_ERR_NOMEM ? st : VX_ERR_FORMAT, "%s: %s", path, vx_last_error());
      goto done;
    }
  } else if ((st = vx__solver_state_import(p->solver, net, &pcs)) != VX_OK) {
    st = vx__fail(st == VX_ERR_NOMEM ? st : VX_ERR_FORMAT, "%s: %s", path, vx_last_error());
    goto done;
  }
  p->time = tmp.time;
  p->t_origin = tmp.t_origin;
  p->step = tmp.step;
  p->mode = tmp.mode;
  p->rate = tmp.rate;
  p->lx0 = tmp.lx0;
  p->ly0 = tmp.ly0;
  p->rho = tmp.rho;
  p->gamma = tmp.gamma;
  p->lambda0 = tmp.lambda0;
  p->counts = tmp.counts;
  *out = p;
  *netp = net;
  p = NULL;
  net = NULL;
  st = VX_OK;
done:
  if (st != VX_OK && st != VX_ERR_NOMEM && strncmp(vx_last_error(), path, strlen(path)) != 0)
    vx__fail(st, "%s: %s", path, vx_last_error());
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  vx__free(rng_state);
  vx__free(fvals);
  vx__free(merges);
  vx__pc_saved_free(&pcs);
  vx__free(data);
  return st;
}
