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
/* format 2 adds the "dynamics" line; format 1 files (without it) load with
 * the quasistatic defaults. Format 3 adds the solver's stop_bond_length
 * (formats 1-2 load with 0: the protocol's default, l_t1), stores
 * delta_lambda once (the "noise" line keeps the resolved lambda0 only) and
 * stores the solver's preconditioner ("precond") instead of the matrix of
 * its factor ("factor") and the "local" line (global_interval and the
 * local relaxation thresholds). */
#define VX_CHECKPOINT_FORMAT 3
#define VX_RNG_NAME "mt19937"

static void vx__topology_options_print(FILE *f, const vx_topology_options *t)
{
  fprintf(f, "topology %a %a %a %d %a %a\n", t->l_t1, t->l_new, t->a_min,
          t->constant_cell_number, t->lambda0, t->delta_lambda);
}

static vx_status vx__topology_options_parse(vx_reader *r, vx_topology_options *t)
{
  vx_status st;
  long ccn;
  vx_topology_options_init(t);
  if ((st = vx__read_keyword(r, "topology")) != VX_OK ||
      (st = vx__read_double(r, "l_t1", &t->l_t1)) != VX_OK ||
      (st = vx__read_double(r, "l_new", &t->l_new)) != VX_OK ||
      (st = vx__read_double(r, "a_min", &t->a_min)) != VX_OK ||
      (st = vx__read_long(r, "constant cell number flag", 0, 1, &ccn)) != VX_OK ||
      (st = vx__read_double(r, "new bond lambda0", &t->lambda0)) != VX_OK ||
      (st = vx__read_double(r, "new bond delta_lambda", &t->delta_lambda)) != VX_OK)
    return st;
  t->constant_cell_number = (int)ccn;
  return VX_OK;
}

static int vx__finite_state(const vx_protocol *p)
{
  return isfinite(p->time) && isfinite(p->rate) && isfinite(p->rho) && isfinite(p->gamma) &&
         isfinite(p->lx0) && isfinite(p->ly0) && isfinite(p->lambda0);
}

static vx_status vx__checkpoint_file(FILE *f, const void *ctx)
{
  const vx_protocol *p = ctx;
  const vx_protocol_options *o = &p->opt;
  const vx_solver_options *so = &o->solver;
  const unsigned char *state = gsl_rng_state(p->rng);
  size_t i, n = gsl_rng_size(p->rng);
  fprintf(f, "%s %d\n", VX_CHECKPOINT_MAGIC, VX_CHECKPOINT_FORMAT);
  fprintf(f, "# written by libvertex %s; format: docs/file-format.md\n", vx_version());
  fprintf(f, "time %a %a %ld\n", p->time, p->t_origin, p->step);
  fprintf(f, "boxmode %d %a %a %a %a %a\n", (int)p->mode, p->rate, p->lx0, p->ly0, p->rho,
          p->gamma);
  fprintf(f, "noise %a\n", p->lambda0);
  fprintf(f, "options %a %a %a %a %lu %d %d %d %d\n", o->dt, o->tau, o->delta_lambda,
          o->lambda0, o->seed, o->topology, o->record_interval, o->max_substep_depth,
          o->max_topology_rounds);
  vx__topology_options_print(f, &o->topo);
  fprintf(f, "solver %d %a %d %d %d %d %a %a %d %d %a\n", (int)so->method, so->force_tolerance,
          so->max_iterations, (int)so->ordering, so->reuse_ordering, so->saddle_check,
          so->fire_dt, so->fire_dt_max, so->lagged_factor, so->max_pcg_iterations,
          so->stop_bond_length);
  fprintf(f, "dynamics %d %a %a\n", (int)o->dynamics, o->friction, o->integrator_dt);
  fprintf(f, "local %d %a %a %d\n", o->global_interval, o->local_bond_length, o->local_cell_area,
          o->stationary_tensions);
  fprintf(f, "counts %zu %zu %zu %zu %zu %zu\n", p->counts.t1, p->counts.t1_reverted,
          p->counts.extrusions, p->counts.divisions, p->counts.merges, p->counts.splits);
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

static vx_status vx__read_int(vx_reader *r, const char *what, long lo, long hi, int *x)
{
  long v;
  vx_status st = vx__read_long(r, what, lo, hi, &v);
  if (st == VX_OK) *x = (int)v;
  return st;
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

static int vx__hexval(char c)
{
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/* The "time", "boxmode" and "noise" lines into p (before format 3 the noise
 * line holds delta_lambda: into *noise_dl). */
static vx_status vx__checkpoint_parse_state(vx_reader *r, long version, vx_protocol *p,
                                            double *noise_dl)
{
  vx_status st;
  long mode;
  if ((st = vx__read_keyword(r, "time")) != VX_OK ||
      (st = vx__read_double(r, "time", &p->time)) != VX_OK ||
      (st = vx__read_double(r, "time origin", &p->t_origin)) != VX_OK ||
      (st = vx__read_long(r, "step", 0, LONG_MAX, &p->step)) != VX_OK)
    return st;
  if ((st = vx__read_keyword(r, "boxmode")) != VX_OK ||
      (st = vx__read_long(r, "box mode", 0, INT_MAX, &mode)) != VX_OK ||
      (st = vx__read_double(r, "rate", &p->rate)) != VX_OK ||
      (st = vx__read_double(r, "Lx0", &p->lx0)) != VX_OK ||
      (st = vx__read_double(r, "Ly0", &p->ly0)) != VX_OK ||
      (st = vx__read_double(r, "rho", &p->rho)) != VX_OK ||
      (st = vx__read_double(r, "gamma", &p->gamma)) != VX_OK)
    return st;
  if (!vx_box_mode_name((vx_box_mode)mode))
    return vx__fail(VX_ERR_FORMAT, "line %ld: box mode %ld is not a vx_box_mode", r->line, mode);
  p->mode = (vx_box_mode)mode;
  if ((st = vx__read_keyword(r, "noise")) != VX_OK ||
      (st = vx__read_double(r, "lambda0", &p->lambda0)) != VX_OK ||
      (version < 3 && (st = vx__read_double(r, "delta_lambda", noise_dl)) != VX_OK))
    return st;
  return VX_OK;
}

/* The "options" line and the topology options into o; *noise_dl is the
 * noise line's delta_lambda (before format 3). */
static vx_status vx__checkpoint_parse_options(vx_reader *r, long version, vx_protocol_options *o,
                                              const double *noise_dl)
{
  vx_status st;
  long seed;
  if ((st = vx__read_keyword(r, "options")) != VX_OK ||
      (st = vx__read_double(r, "dt", &o->dt)) != VX_OK ||
      (st = vx__read_double(r, "tau", &o->tau)) != VX_OK ||
      (st = vx__read_double(r, "delta_lambda option", &o->delta_lambda)) != VX_OK ||
      (st = vx__read_maybe_nan(r, "lambda0 option", &o->lambda0)) != VX_OK ||
      (st = vx__read_long(r, "seed", 0, LONG_MAX, &seed)) != VX_OK ||
      (st = vx__read_int(r, "topology flag", 0, 1, &o->topology)) != VX_OK ||
      (st = vx__read_int(r, "record interval", 1, INT_MAX, &o->record_interval)) != VX_OK ||
      (st = vx__read_int(r, "max substep depth", 0, 20, &o->max_substep_depth)) != VX_OK ||
      (st = vx__read_int(r, "max topology rounds", 0, INT_MAX, &o->max_topology_rounds)) !=
          VX_OK)
    return st;
  o->seed = (unsigned long)seed;
  /* before format 3 delta_lambda was stored twice; the library kept the
   * copies equal, so a difference is a damaged file */
  if (version < 3 && !(*noise_dl == o->delta_lambda))
    return vx__fail(VX_ERR_FORMAT, "line %ld: delta_lambda %g of the \"noise\" line differs from "
                                   "the options' %g",
                    r->line, *noise_dl, o->delta_lambda);
  return vx__topology_options_parse(r, &o->topo);
}

/* The "solver", "dynamics" (format 2 on) and "local" (format 3 on) lines into o. */
static vx_status vx__checkpoint_parse_solver(vx_reader *r, long version, vx_protocol_options *o)
{
  vx_status st;
  vx_solver_options *so = &o->solver;
  int method, ordering;
  if ((st = vx__read_keyword(r, "solver")) != VX_OK ||
      (st = vx__read_int(r, "solver method", 0, 4, &method)) != VX_OK ||
      (st = vx__read_double(r, "force tolerance", &so->force_tolerance)) != VX_OK ||
      (st = vx__read_int(r, "max iterations", 0, INT_MAX, &so->max_iterations)) != VX_OK ||
      (st = vx__read_int(r, "ordering", 0, 3, &ordering)) != VX_OK ||
      (st = vx__read_int(r, "reuse ordering", 0, 1, &so->reuse_ordering)) != VX_OK ||
      (st = vx__read_int(r, "saddle check", 0, 2, &so->saddle_check)) != VX_OK ||
      (st = vx__read_double(r, "fire dt", &so->fire_dt)) != VX_OK ||
      (st = vx__read_double(r, "fire dt max", &so->fire_dt_max)) != VX_OK ||
      (st = vx__read_int(r, "lagged factor", 0, 1, &so->lagged_factor)) != VX_OK ||
      (st = vx__read_int(r, "max pcg iterations", 0, INT_MAX, &so->max_pcg_iterations)) != VX_OK)
    return st;
  if (version >= 3 &&
      (st = vx__read_double(r, "stop bond length", &so->stop_bond_length)) != VX_OK)
    return st;
  so->method = (vx_method)method;
  so->ordering = (vx_ordering)ordering;
  if (version >= 2) {
    int dyn;
    if ((st = vx__read_keyword(r, "dynamics")) != VX_OK ||
        (st = vx__read_int(r, "dynamics", 0, 1, &dyn)) != VX_OK ||
        (st = vx__read_double(r, "friction", &o->friction)) != VX_OK ||
        (st = vx__read_double(r, "integrator dt", &o->integrator_dt)) != VX_OK)
      return st;
    o->dynamics = (vx_dynamics)dyn;
  }
  if (version >= 3) {
    /* older formats balance globally at every step, as 0.2 did */
    if ((st = vx__read_keyword(r, "local")) != VX_OK ||
        (st = vx__read_int(r, "global interval", 1, INT_MAX, &o->global_interval)) != VX_OK ||
        (st = vx__read_double(r, "local bond length", &o->local_bond_length)) != VX_OK ||
        (st = vx__read_double(r, "local cell area", &o->local_cell_area)) != VX_OK ||
        (st = vx__read_int(r, "stationary tensions", 0, 1, &o->stationary_tensions)) != VX_OK)
      return st;
  } else {
    o->global_interval = 1;
  }
  return VX_OK;
}

/* The "rng" line: the generator state (*rng_n bytes, allocated into *rng_state). */
static vx_status vx__checkpoint_parse_rng(vx_reader *r, unsigned char **rng_state, size_t *rng_n)
{
  vx_status st;
  size_t n, i;
  const size_t max_rng = 1 << 16;
  if ((st = vx__read_keyword(r, "rng")) != VX_OK || (st = vx__read_keyword(r, VX_RNG_NAME)) != VX_OK ||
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

/* Parse the protocol section into p (fields) and o (options). */
static vx_status vx__checkpoint_parse(vx_reader *r, long version, vx_protocol *p,
                                      vx_protocol_options *o, unsigned char **rng_state, size_t *rng_n,
                                      vx__pc_saved *pcs, double **fvals, size_t *fn, double *ftau,
                                      long **merges, size_t *nm, double *noise_dl)
{
  vx_status st;
  size_t i;
  vx_protocol_options_init(o);
  if ((st = vx__checkpoint_parse_state(r, version, p, noise_dl)) != VX_OK ||
      (st = vx__checkpoint_parse_options(r, version, o, noise_dl)) != VX_OK ||
      (st = vx__checkpoint_parse_solver(r, version, o)) != VX_OK)
    return st;
  if ((st = vx__read_keyword(r, "counts")) != VX_OK ||
      (st = vx__read_size(r, "T1 count", (size_t)LONG_MAX, &p->counts.t1)) != VX_OK ||
      (st = vx__read_size(r, "reverted T1 count", (size_t)LONG_MAX, &p->counts.t1_reverted)) !=
          VX_OK ||
      (st = vx__read_size(r, "extrusion count", (size_t)LONG_MAX, &p->counts.extrusions)) !=
          VX_OK ||
      (st = vx__read_size(r, "division count", (size_t)LONG_MAX, &p->counts.divisions)) != VX_OK ||
      (st = vx__read_size(r, "merge count", (size_t)LONG_MAX, &p->counts.merges)) != VX_OK ||
      (st = vx__read_size(r, "split count", (size_t)LONG_MAX, &p->counts.splits)) != VX_OK)
    return st;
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
  double *fvals = NULL, ftau = 0, noise_dl = 0;
  long *merges = NULL;
  size_t nm = 0;
  vx__pc_saved pcs;
  vx_reader r;
  vx_protocol tmp, *p = NULL;
  vx_protocol_options o;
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
  if ((st = vx__checkpoint_parse(&r, ver, &tmp, &o, &rng_state, &rng_n, &pcs, &fvals, &fn, &ftau,
                                  &merges, &nm, &noise_dl)) != VX_OK)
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
