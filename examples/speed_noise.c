/* speed_noise: speed against accuracy with the noise on (issue 18, item 1;
 * docs/performance.md, "Speed against accuracy with the noise on").
 *
 * The paper's scene: N x N hexagons, Table I parameters, DeltaLambda = 0.06
 * (DeltaLambda/Lambda0 = 0.5), T1s on (library defaults for the topology),
 * in a fixed box and under simple shear at V~xy = 0.01. For every protocol
 * VARIANT in the table below (a name and a function that edits
 * vx_protocol_options) and every seed it measures
 *   - the CPU seconds per simulated tau of the measured window, and the
 *     solver work per step;
 *   - the stationary means of the paper's observables: |Q| and Q_xy of the
 *     area-weighted mean elongation of the dual triangulation, the shear
 *     stress Sigma~ (|Sigma~| and Sigma~_xy), the T1 rate per cell per tau
 *     and the mean shape index P/sqrt(A) over cells,
 * and writes each observable's deviation from the reference variant (the
 * paper's method: dt 0.01, force tolerance 1e-10) in units of the combined
 * standard error.
 *
 * Per seed S + r (r = 0 .. realizations-1): one preparation from the
 * hexagonal start, --prep tau in a fixed box with the reference settings,
 * saved with vx_protocol_save (OUT/runs/...prep...ckpt) and shared by every
 * variant of that seed. Each run (variant, seed, box) loads it, creates a
 * new protocol on its network with the variant's options and its own noise
 * seed (a hash of seed, variant and box: variants see independent noise
 * and share only the start), switches the box, discards --ttrans tau, then
 * samples every --sample tau for --tmeas tau.
 *
 * Statistics: in each run the samples are cut into blocks of --block tau;
 * a variant's mean is the mean over its runs, its standard error that of
 * the pooled block means (blocks of all runs); the SE from the spread of
 * the run means and the integrated autocorrelation time of each
 * observable are written next to it, to check that the blocks are long
 * against the correlation time.
 *
 * Each run writes OUT/runs/KEY-sSEED.res (hex floats, atomically, with the
 * run key, the variant's option summary and the libvertex version in the
 * header line; a file that does not match is recomputed) and is skipped
 * when present, so a sweep resumes across sessions. Runs execute one at a
 * time per process, so that the process CPU clock is attributable to a run;
 * --procs K forks K processes (part k of K each: the seeds r with
 * r % K == k), --part k/K runs one part (job arrays). The tables are
 * written by the process that finds every run on disk.
 *
 * Usage: speed_noise [--scale smoke|quick|paper] [--out DIR] [--variants a,b]
 *                    [--list] [--procs K] [--part k/K] [--n N] ... (--help) */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include "figcommon.h"

#define PROG "speed_noise"
/** The target: SE <= 2% of each observable. */
#define SE_TARGET 0.02
/** Sokal's window constant for the integrated autocorrelation time. */
#define SOKAL_C 6.0
/** Longest lag of the stored autocorrelation [tau]. */
#define ACF_MAX_TAU 30.0
/** Seconds between progress lines. */
#define PROGRESS_INTERVAL 10.0
#define PATH_LEN 4096

/* ============================================================ variants === */

/* A variant edits options that hold vx_protocol_options_init() defaults
 * with the scene already applied (delta_lambda, topology on); the seed is
 * set afterwards. Adding a method is one line in `variants[]`. */
typedef struct {
  const char *name;                     /* file-name safe, used in --variants */
  const char *what;                     /* one line for --list and the TSV header */
  /* NULL: no change (library defaults); so is the struct o->solver points at */
  void (*edit)(vx_protocol_options *o, vx_solver_options *so);
} variant;

/* The paper's method, set explicitly so that it stays the paper's when the
 * library defaults change. When vx_protocol_options_init_paper() exists
 * (issue 18, item 6), call it here instead, then re-apply the scene: it is
 * the one place that defines "the paper's method" for this chart. */
static void v_reference(vx_protocol_options *o, vx_solver_options *so)
{
  vx_protocol_options p;
  vx_solver_options ps;
  vx_protocol_options_init_paper(&p);
  vx_solver_options_init(&ps);
  o->dt = p.dt;
  so->force_tolerance = p.solver ? p.solver->force_tolerance : ps.force_tolerance;
  o->global_interval = p.global_interval;
}
#define V_DT(tag, value)                                                                           \
  static void v_dt##tag(vx_protocol_options *o, vx_solver_options *so)                             \
  {                                                                                                \
    v_reference(o, so);                                                                            \
    o->dt = value;                                                                                 \
  }
#define V_TOL(tag, value)                                                                          \
  static void v_tol##tag(vx_protocol_options *o, vx_solver_options *so)                            \
  {                                                                                                \
    v_reference(o, so);                                                                            \
    so->force_tolerance = value;                                                                   \
  }
V_DT(0025, 0.0025)
V_DT(005, 0.005)
V_DT(02, 0.02)
V_DT(05, 0.05)
V_DT(1, 0.1)
V_TOL(8, 1e-8)
V_TOL(6, 1e-6)
V_TOL(4, 1e-4)
/* the whole network balanced every K steps (issue 18), the steps between
 * relax only the patches around short bonds and small cells */
#define V_GLOBAL(K, tol, tag)                                                                      \
  static void v_global##K##tag(vx_protocol_options *o, vx_solver_options *so)                     \
  {                                                                                                \
    v_reference(o, so);                                                                            \
    o->global_interval = K;                                                                        \
    so->force_tolerance = tol;                                                                     \
  }
V_GLOBAL(2, 1e-6, _tol6)
V_GLOBAL(5, 1e-6, _tol6)
V_GLOBAL(10, 1e-6, _tol6)
V_GLOBAL(20, 1e-6, _tol6)
V_GLOBAL(50, 1e-6, _tol6)
V_GLOBAL(5, 1e-10, _tol10)
V_GLOBAL(10, 1e-10, _tol10)

static const variant variants[] = {
  /* the reference: must stay first (deviations are measured against it) */
  {"reference", "the paper's method: dt 0.01, force tolerance 1e-10", v_reference},
  /* ---- library defaults: vx_protocol_options_init() untouched. Today
   * they equal the reference (an independent replicate of it: its
   * deviations show the statistics' own scatter); issue 18 item 6 makes
   * the defaults the fast settings, and this row then measures them. */
  {"defaults", "vx_protocol_options_init() untouched (library defaults)", NULL},
  /* ---- time step at the reference tolerance */
  {"dt0.0025", "dt 0.0025, tolerance 1e-10", v_dt0025},
  {"dt0.005", "dt 0.005, tolerance 1e-10", v_dt005},
  {"dt0.02", "dt 0.02, tolerance 1e-10", v_dt02},
  {"dt0.05", "dt 0.05, tolerance 1e-10", v_dt05},
  {"dt0.1", "dt 0.1, tolerance 1e-10", v_dt1},
  /* ---- force tolerance at the reference dt */
  {"tol1e-8", "dt 0.01, tolerance 1e-8", v_tol8},
  {"tol1e-6", "dt 0.01, tolerance 1e-6", v_tol6},
  {"tol1e-4", "dt 0.01, tolerance 1e-4", v_tol4},
  /* ---- global force balance every K steps (issue 18) */
  {"global2_tol6", "dt 0.01, global balance every 2 steps, tolerance 1e-6", v_global2_tol6},
  {"global5_tol6", "dt 0.01, global balance every 5 steps, tolerance 1e-6", v_global5_tol6},
  {"global10_tol6", "dt 0.01, global balance every 10 steps, tolerance 1e-6", v_global10_tol6},
  {"global20_tol6", "dt 0.01, global balance every 20 steps, tolerance 1e-6", v_global20_tol6},
  {"global50_tol6", "dt 0.01, global balance every 50 steps, tolerance 1e-6", v_global50_tol6},
  {"global5", "dt 0.01, global balance every 5 steps, tolerance 1e-10", v_global5_tol10},
  {"global10", "dt 0.01, global balance every 10 steps, tolerance 1e-10", v_global10_tol10},
};
#define NVAR ((int)(sizeof variants / sizeof variants[0]))

/* Variants run by default at each scale (NULL: all). */
static const char *default_variants[3] = {"reference,dt0.02,tol1e-6", NULL, NULL};

/* =========================================================== observables === */

enum { OBS_QNORM, OBS_QXY, OBS_SNORM, OBS_SXY, OBS_T1, OBS_SHAPE, NOBS };
static const char *obs_name[NOBS] = {"Q_norm", "Q_xy", "Sigma_norm", "Sigma_xy", "T1_rate",
                                     "shape_index"};
static const char *obs_unit[NOBS] = {"[1]", "[1]", "[K A0]", "[K A0]", "[1/(cell tau)]", "[1]"};
static const char *obs_what[NOBS] = {
  "|Q|, time mean of the norm of the area-weighted mean elongation of the dual triangulation "
  "(vx_analyser_mean_elongation, the paper's Q; not a per-cell shape tensor)",
  "Q_xy of the same Q",
  "|Sigma~|, time mean of the norm of the shear stress (vx_network_shear_stress)",
  "Sigma~_xy of the same",
  "full T1 transitions (vx_event_counts.t1) per cell per tau",
  "mean over cells of P/sqrt(A) (vx_network_cell_perimeter, vx_network_cell_area)"};

enum { BOX_FIXED, BOX_SHEAR, NBOX };
static const char *box_name[NBOX] = {"fixed", "shear"};
/* The observables reported per box: in the fixed box Q and Sigma~ average
 * to zero (by symmetry), so there their norms are reported (finite-size
 * fluctuations, ~ 1/sqrt(cells)). */
static const int reported[NBOX][NOBS] = {
  {1, 0, 1, 0, 1, 1},
  {1, 1, 0, 1, 1, 1},
};

/* ============================================================ settings === */

typedef struct {
  fig_args a;
  int n;                  /* network N x N */
  double prep, ttrans, tmeas, block, sample, rate, dl;
  int nblocks, samples_per_block;
  int acf_lags;           /* autocorrelation stored up to this lag [samples] */
  int nsel, sel[NVAR];    /* selected variants, reference first */
  int part, nparts;       /* this process's part */
  int procs;              /* --procs K */
  int user_part;          /* --part given */
  char part_label[32];    /* " [part k/K]" or "" */
} config;

/* Fields of one run's result. */
enum {
  R_FAILED,      /* 1 if the protocol failed (then only R_T_FAIL is meaningful) */
  R_T_FAIL,      /* time of the failure since the run's start [tau] */
  R_CELLS,       /* cells at the end */
  R_SEED,        /* the run's protocol seed */
  R_TAU,         /* measured simulated time [tau] */
  R_CPU,         /* CPU s of the measured window (process clock, steps only) */
  R_WALL,        /* wall s of the same */
  R_CPU_TRANS,   /* CPU s of the transient */
  R_STEPS,       /* protocol steps in the window */
  R_ITER,        /* Newton iterations in the window */
  R_FACT,        /* numeric factorizations */
  R_ANAL,        /* symbolic analyses */
  R_PCG,         /* lagged-factor CG iterations */
  R_RELAX,       /* force balances (relaxations) */
  R_SUBSTEPS,    /* extra sub-steps (sum of substeps - 1) */
  R_T1,          /* full T1s in the window */
  R_T1REV,       /* reverted merges */
  R_MERGES,      /* merges */
  R_EXTR,        /* extrusions */
  R_DIV,         /* divisions */
  R_W_SOLVER,    /* wall s in the solver (vx_protocol_timing) */
  R_W_TOPO,      /* wall s in topology */
  R_W_OBS,       /* wall s in observers (the counting observer below) */
  R_MEAN,        /* NOBS run means */
  R_TAUINT = R_MEAN + NOBS,   /* NOBS integrated autocorrelation times of the run [tau] */
  R_BLOCKS = R_TAUINT + NOBS  /* NOBS x nblocks block means, then NOBS x (acf_lags + 1)
                                 autocorrelation coefficients rho(0 .. acf_lags samples) */
};

static int r_acf(const config *c)
{
  return R_BLOCKS + NOBS * c->nblocks;
}

static int result_size(const config *c)
{
  return r_acf(c) + NOBS * (c->acf_lags + 1);
}

/* ============================================================= helpers === */

static double cpu_now(void)
{
  struct timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return NAN;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int lib_fail(const char *what)
{
  fprintf(stderr, PROG ": error: %s: %s\n", what, vx_last_error());
  return -1;
}

static unsigned long long splitmix(unsigned long long z)
{
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

static unsigned long long fnv1a(const char *s)
{
  unsigned long long h = 1469598103934665603ULL;
  for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ULL;
  return h;
}

/* The noise seed of run (variant, prep seed, box): independent streams for
 * every run, reproducible from the names. 32 bits (GSL's mt19937 uses the
 * low 32 bits of its seed), never 0. */
static unsigned long run_seed(const char *vname, unsigned long seed, int box)
{
  unsigned long long h = splitmix(splitmix(fnv1a(vname)) ^ (seed * 2 + (unsigned long long)box));
  unsigned long s = (unsigned long)(h & 0xffffffffULL);
  return s ? s : 1;
}

static void put(FILE *f, double v, const char *fmt)
{
  if (isfinite(v)) {
    fputc('\t', f);
    fprintf(f, fmt, v);
  } else {
    fputs("\tNA", f);
  }
}

static void format_duration(char *buf, size_t size, double s)
{
  if (!isfinite(s) || s < 0) snprintf(buf, size, "?");
  else if (s < 60) snprintf(buf, size, "%.0fs", s);
  else if (s < 3600) snprintf(buf, size, "%dm%02ds", (int)(s / 60), (int)fmod(s, 60));
  else snprintf(buf, size, "%dh%02dm", (int)(s / 3600), (int)fmod(s / 60, 60));
}

/* The scene and a variant's options. */
/* The scene and a variant's options; o->solver points at *so, which must
 * outlive o's use. */
static void variant_options(const config *c, const variant *v, vx_protocol_options *o,
                            vx_solver_options *so)
{
  vx_protocol_options_init(o);
  vx_solver_options_init(so);
  o->solver = so;
  o->delta_lambda = c->dl;
  o->topology = 1;
  /* the limit of libvertex 0.3.0's runs of this chart, kept so that their
   * stored results stay valid (no run at the paper's noise reached it) */
  o->max_topology_rounds = 20;
  if (v->edit) v->edit(o, so);
}

/* What a result depends on besides the key: the options that a variant
 * edits, so that editing a variant's function recomputes its runs. */
static void options_summary(const vx_protocol_options *o, char *buf, size_t size)
{
  vx_topology_options t;
  vx_solver_options so;
  vx_topology_options_init(&t);
  vx_solver_options_init(&so);
  if (o->topo) t = *o->topo;
  if (o->solver) so = *o->solver;
  snprintf(buf, size,
           "dt=%.17g,tol=%.17g,method=%d,lagged=%d,pcg=%d,ord=%d,reuse=%d,saddle=%d,maxit=%d,"
           "depth=%d,rounds=%d,dyn=%d,lt1=%.17g,lnew=%.17g,amin=%.17g,tau=%.17g,K=%d,lb=%.17g,"
           "la=%.17g,stat=%d",
           o->dt, so.force_tolerance, (int)so.method, so.lagged_factor, so.max_pcg_iterations,
           (int)so.ordering, so.reuse_ordering, so.saddle_check, so.max_iterations,
           o->max_substep_depth, o->max_topology_rounds, (int)o->dynamics, t.l_t1, t.l_new, t.a_min,
           o->tau, o->global_interval, o->local_bond_length, o->local_cell_area,
           o->stationary_tensions);
}

/* Sizes of a run's key and options summary. */
#define KEY_LEN 512
#define OPTS_LEN 1024

static void run_key(const config *c, const variant *v, int box, char *buf, size_t size)
{
  snprintf(buf, size, "sn1-n%d-p%g-tr%g-tm%g-b%g-s%g-dl%g-r%g-%s-%s", c->n, c->prep, c->ttrans,
           c->tmeas, c->block, c->sample, c->dl, c->rate, v->name, box_name[box]);
}

/* The key and the options summary of the runs of the selected variant vi
 * in box mode box; returns the variant. */
static const variant *variant_run(const config *c, int vi, int box, char key[KEY_LEN],
                                  char opts[OPTS_LEN])
{
  vx_protocol_options o;
  vx_solver_options o_solver; /* o.solver */
  const variant *v = &variants[c->sel[vi]];
  variant_options(c, v, &o, &o_solver);
  options_summary(&o, opts, OPTS_LEN);
  run_key(c, v, box, key, KEY_LEN);
  return v;
}

/* ======================================================= result files === */

#define RES_MAGIC "# speed_noise-result v1"

static int res_path(const config *c, const char *key, unsigned long seed, char *buf, size_t size)
{
  char file[600];
  snprintf(file, sizeof file, "runs/%s-s%lu.res", key, seed);
  return fig_out_path(&c->a, file, buf, size);
}

/* 1 loaded, 0 absent or stale (a note says why, unless quiet). */
static int load_result(const config *c, const char *key, unsigned long seed, const char *opts,
                       int n, double *row, int quiet)
{
  char path[PATH_LEN], *line = NULL, fkey[256], fver[64], fopts[1024];
  size_t cap = 0;
  unsigned long fseed;
  int fn, k, ok = 0;
  FILE *f;
  if (res_path(c, key, seed, path, sizeof path) != 0) return 0;
  f = fopen(path, "r");
  if (!f) {
    if (errno != ENOENT && !quiet)
      fprintf(stderr, PROG ": note: cannot read %s (%s): recomputing it\n", path,
              strerror(errno));
    return 0;
  }
  if (getline(&line, &cap, f) < 0 || strncmp(line, RES_MAGIC " ", strlen(RES_MAGIC) + 1) != 0 ||
      sscanf(line + strlen(RES_MAGIC), " key %255s seed %lu n %d library %63s options %1023s",
             fkey, &fseed, &fn, fver, fopts) != 5) {
    if (!quiet) fprintf(stderr, PROG ": note: %s has no valid header line: recomputing it\n", path);
    goto out;
  }
  if (strcmp(fver, vx_version()) != 0) {
    if (!quiet)
      fprintf(stderr, PROG ": note: %s was computed by libvertex %s, this is %s: recomputing it\n",
              path, fver, vx_version());
    goto out;
  }
  if (strcmp(fkey, key) != 0 || fseed != seed || fn != n || strcmp(fopts, opts) != 0) {
    if (!quiet)
      fprintf(stderr, PROG ": note: %s belongs to another run or variant definition "
              "(key, seed, size or options differ): recomputing it\n", path);
    goto out;
  }
  for (k = 0; k < n; k++) {
    char *end;
    if (getline(&line, &cap, f) < 0) break;
    row[k] = strtod(line, &end);
    if (end == line || (*end != '\n' && *end != '\0')) break;
  }
  if (k < n || getline(&line, &cap, f) < 0 || strcmp(line, "# end\n") != 0) {
    if (!quiet)
      fprintf(stderr, PROG ": note: %s is truncated or malformed at value %d: recomputing it\n",
              path, k);
    goto out;
  }
  ok = 1;
out:
  free(line);
  fclose(f);
  return ok;
}

static int save_result(const config *c, const char *key, unsigned long seed, const char *opts,
                       int n, const double *row)
{
  char path[PATH_LEN], tmp[PATH_LEN + 32];
  FILE *f;
  int k;
  if (res_path(c, key, seed, path, sizeof path) != 0) return -1;
  snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
  f = fopen(tmp, "w");
  if (!f) {
    fprintf(stderr, PROG ": error: cannot open %s for writing: %s\n", tmp, strerror(errno));
    return -1;
  }
  fprintf(f, RES_MAGIC " key %s seed %lu n %d library %s options %s\n", key, seed, n,
          vx_version(), opts);
  for (k = 0; k < n; k++) fprintf(f, "%a\n", row[k]);
  fprintf(f, "# end\n");
  return fig_commit_file(f, tmp, path, PROG);
}

/* ======================================================== preparation === */

static int prep_path(const config *c, unsigned long seed, char *buf, size_t size)
{
  char file[400];
  snprintf(file, sizeof file, "runs/sn1-prep-n%d-p%g-dl%g-s%lu-v%s.ckpt", c->n, c->prep, c->dl,
           seed, vx_version());
  return fig_out_path(&c->a, file, buf, size);
}

/* The prepared state of seed `seed`, computed (and saved) when absent:
 * the hexagonal start, --prep tau in a fixed box with the reference
 * settings. Returns 0 and *out_net with the network (the caller owns it). */
static int prepared_network(const config *c, unsigned long seed, vx_network **out_net)
{
  char path[PATH_LEN];
  vx_protocol *p = NULL;
  vx_network *net = NULL;
  *out_net = NULL;
  if (prep_path(c, seed, path, sizeof path) != 0) return -1;
  if (access(path, R_OK) != 0) {
    vx_protocol_options o;
    vx_solver_options o_solver; /* o.solver */
    double t0 = fig_now(), c0 = cpu_now(), last = t0;
    variant_options(c, &variants[0], &o, &o_solver);
    o.seed = seed;
    if (vx_network_create_hexagonal(&net, c->n, c->n, NULL) != VX_OK)
      return lib_fail("vx_network_create_hexagonal");
    if (vx_protocol_create(&p, net, &o) != VX_OK) {
      vx_network_destroy(net);
      return lib_fail("vx_protocol_create (preparation)");
    }
    while (vx_protocol_time(p) < c->prep - 1e-9) {
      double step = fmin(1.0, c->prep - vx_protocol_time(p));
      if (vx_protocol_advance(p, step) != VX_OK) {
        fprintf(stderr, PROG ": error: preparation of seed %lu failed at t = %g: %s\n", seed,
                vx_protocol_time(p), vx_last_error());
        vx_protocol_destroy(p);
        vx_network_destroy(net);
        return -1;
      }
      if (fig_now() - last > PROGRESS_INTERVAL) {
        last = fig_now();
        fprintf(stderr, PROG ": preparing seed %lu: t %.1f/%g\n", seed, vx_protocol_time(p),
                c->prep);
      }
    }
    if (vx_protocol_save(p, path) != VX_OK) {
      vx_protocol_destroy(p);
      vx_network_destroy(net);
      return lib_fail("vx_protocol_save (preparation)");
    }
    vx_protocol_destroy(p);
    vx_network_destroy(net);
    fprintf(stderr, PROG ": prepared seed %lu (%dx%d, %g tau in a fixed box, reference settings): "
            "%.1f s CPU, %.1f s wall\n", seed, c->n, c->n, c->prep, cpu_now() - c0,
            fig_now() - t0);
  }
  /* Every run starts from the file, also right after computing it, so
   * that a run is the same whether the preparation was computed in this
   * session or an earlier one. */
  if (vx_protocol_load(&p, &net, path) != VX_OK) {
    fprintf(stderr, PROG ": error: cannot load the prepared state %s: %s (delete it to "
            "recompute)\n", path, vx_last_error());
    return -1;
  }
  vx_protocol_destroy(p);
  *out_net = net;
  return 0;
}

/* ================================================================ runs === */

/* Solver work, counted by the observer. */
typedef struct {
  double steps, iter, fact, anal, pcg, relax, substeps;
} work;

static vx_status count_work(void *ctx, const vx_network *net, vx_phase phase,
                            const vx_observables *o)
{
  work *w = ctx;
  (void)net;
  if (phase == VX_PHASE_RELAXED) {
    w->iter += o->solver.iterations;
    w->fact += o->solver.factorizations;
    w->anal += o->solver.analyses;
    w->pcg += o->solver.pcg_iterations;
    w->relax += 1;
  } else if (phase == VX_PHASE_STEP_END) {
    w->steps += 1;
    w->substeps += o->substeps - 1;
  }
  return VX_OK;
}

/* Observables of the current state, except the T1 rate. */
static int sample_state(vx_analyser *an, const vx_network *net, double *x)
{
  vx_nematic q, s;
  size_t nc = vx_network_cell_count(net), k;
  double sum = 0;
  if (vx_analyser_mean_elongation(an, net, &q) != VX_OK)
    return lib_fail("vx_analyser_mean_elongation");
  if (vx_network_shear_stress(net, &s) != VX_OK) return lib_fail("vx_network_shear_stress");
  for (k = 0; k < nc; k++)
    sum += vx_network_cell_perimeter(net, k) / sqrt(vx_network_cell_area(net, k));
  x[OBS_QNORM] = hypot(q.xx, q.xy);
  x[OBS_QXY] = q.xy;
  x[OBS_SNORM] = hypot(s.xx, s.xy);
  x[OBS_SXY] = s.xy;
  x[OBS_SHAPE] = sum / (double)nc;
  return 0;
}

/* Autocorrelation rho(0 .. L) of x[0..n) (mean of the run subtracted,
 * the standard biased estimator: sums over n - lag terms divided by n);
 * rho = 1, 0, 0, ... for a constant series. */
static void autocorr(const double *x, int n, int L, double *rho)
{
  double m = 0, c0 = 0;
  int i, lag;
  for (i = 0; i < n; i++) m += x[i];
  m /= n;
  for (i = 0; i < n; i++) c0 += (x[i] - m) * (x[i] - m);
  for (lag = 0; lag <= L; lag++) {
    double cl = 0;
    if (!(c0 > 0)) {
      rho[lag] = lag == 0;
      continue;
    }
    for (i = 0; i + lag < n; i++) cl += (x[i] - m) * (x[i + lag] - m);
    rho[lag] = cl / c0;
  }
}

/* Integrated autocorrelation time [samples] from rho(0 .. L): tau_int =
 * 1/2 + sum_{t=1}^{M} rho(t) with Sokal's self-consistent window, the
 * smallest M >= SOKAL_C tau_int (or L); the SE of the mean of n samples is
 * then sd sqrt(2 tau_int / n). */
static double sokal(const double *rho, int L)
{
  double t = 0.5;
  int lag;
  for (lag = 1; lag <= L; lag++) {
    t += rho[lag];
    if (lag >= SOKAL_C * t) break;
  }
  return t;
}

/* One run; fills r (result_size values). Returns 0 (also for a run whose
 * protocol failed: recorded with R_FAILED = 1), -1 on an error of the
 * program (file, memory). */
static int run_one(const config *c, const variant *v, int box, unsigned long seed, double *r,
                   const char *label, double eta_base, int run_no, int n_runs)
{
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_analyser *an = NULL;
  vx_protocol_options o;
  vx_solver_options o_solver; /* o.solver */
  vx_event_counts e0, e1;
  work w;
  int ns = c->nblocks * c->samples_per_block, k, j, rc = -1;
  double *series = NULL, x[NOBS], t_start, cpu0, wall0, tw0[3], tw1[3], last = fig_now();
  double cpu_steps = 0, wall_steps = 0;
  for (k = 0; k < result_size(c); k++) r[k] = NAN;
  r[R_FAILED] = 0;
  if (prepared_network(c, seed, &net) != 0) return -1;
  variant_options(c, v, &o, &o_solver);
  o.seed = run_seed(v->name, seed, box);
  r[R_SEED] = (double)o.seed;
  memset(&w, 0, sizeof w);
  if (vx_protocol_create(&p, net, &o) != VX_OK) {
    lib_fail("vx_protocol_create");
    goto out;
  }
  if (box == BOX_SHEAR && vx_protocol_set_box(p, VX_BOX_SIMPLE_SHEAR, c->rate) != VX_OK) {
    lib_fail("vx_protocol_set_box");
    goto out;
  }
  if (vx_protocol_set_observer(p, count_work, &w) != VX_OK) {
    lib_fail("vx_protocol_set_observer");
    goto out;
  }
  if (vx_analyser_create(&an, VX_TRIANGULATION_DUAL, net) != VX_OK) {
    lib_fail("vx_analyser_create");
    goto out;
  }
  series = malloc((size_t)NOBS * (size_t)(ns > 0 ? ns : 1) * sizeof *series);
  if (!series) {
    fprintf(stderr, PROG ": error: out of memory\n");
    goto out;
  }
  t_start = vx_protocol_time(p);
  /* transient: the variant's settings and (shear) the new box mode */
  cpu0 = cpu_now();
  if (vx_protocol_advance(p, c->ttrans) != VX_OK) {
    r[R_FAILED] = 1;
    r[R_T_FAIL] = vx_protocol_time(p) - t_start;
    fprintf(stderr, PROG ": note: run %s failed in the transient at t = %g: %s (recorded as "
            "failed)\n", label, r[R_T_FAIL], vx_last_error());
    rc = 0;
    goto out;
  }
  r[R_CPU_TRANS] = cpu_now() - cpu0;
  memset(&w, 0, sizeof w);
  vx_protocol_counts(p, &e0);
  vx_protocol_timing(p, NULL, NULL, &tw0[0], &tw0[1], &tw0[2]);
  t_start = vx_protocol_time(p);
  for (k = 0; k < ns; k++) {
    double target = t_start + (k + 1) * c->sample, tb = vx_protocol_time(p), c1, w1;
    size_t t1_before;
    vx_event_counts ek;
    vx_protocol_counts(p, &ek);
    t1_before = ek.t1;
    cpu0 = cpu_now();
    wall0 = fig_now();
    if (vx_protocol_advance(p, target - tb) != VX_OK) {
      r[R_FAILED] = 1;
      r[R_T_FAIL] = vx_protocol_time(p) - t_start + c->ttrans;
      fprintf(stderr, PROG ": note: run %s failed at t = %g after the start: %s (recorded as "
              "failed)\n", label, r[R_T_FAIL], vx_last_error());
      rc = 0;
      goto out;
    }
    c1 = cpu_now();
    w1 = fig_now();
    cpu_steps += c1 - cpu0;
    wall_steps += w1 - wall0;
    if (fabs(vx_protocol_time(p) - target) > 1e-6 * c->sample) {
      fprintf(stderr, PROG ": error: variant %s: dt %g does not divide the sample interval %g "
              "(t = %.10g, wanted %.10g)\n", v->name, o.dt, c->sample, vx_protocol_time(p),
              target);
      goto out;
    }
    if (sample_state(an, net, x) != 0) goto out;
    vx_protocol_counts(p, &ek);
    x[OBS_T1] = (double)(ek.t1 - t1_before) / (double)vx_network_cell_count(net) /
                (vx_protocol_time(p) - tb);
    for (j = 0; j < NOBS; j++) series[(size_t)j * (size_t)ns + (size_t)k] = x[j];
    if (fig_now() - last > PROGRESS_INTERVAL) {
      char eta[32];
      double frac = (run_no + (k + 1.0) / ns) / n_runs, el = fig_now() - eta_base;
      last = fig_now();
      format_duration(eta, sizeof eta, frac > 0 ? el * (1 - frac) / frac : NAN);
      fprintf(stderr, PROG "%s: run %d/%d %s: t %.1f/%g, ETA %s\n", c->part_label,
              run_no + 1, n_runs, label,
              vx_protocol_time(p) - t_start + c->ttrans, c->ttrans + c->tmeas, eta);
    }
  }
  vx_protocol_counts(p, &e1);
  vx_protocol_timing(p, NULL, NULL, &tw1[0], &tw1[1], &tw1[2]);
  r[R_CELLS] = (double)vx_network_cell_count(net);
  r[R_TAU] = vx_protocol_time(p) - t_start;
  r[R_CPU] = cpu_steps;
  r[R_WALL] = wall_steps;
  r[R_STEPS] = w.steps;
  r[R_ITER] = w.iter;
  r[R_FACT] = w.fact;
  r[R_ANAL] = w.anal;
  r[R_PCG] = w.pcg;
  r[R_RELAX] = w.relax;
  r[R_SUBSTEPS] = w.substeps;
  r[R_T1] = (double)(e1.t1 - e0.t1);
  r[R_T1REV] = (double)(e1.t1_reverted - e0.t1_reverted);
  r[R_MERGES] = (double)(e1.merges - e0.merges);
  r[R_EXTR] = (double)(e1.extrusions - e0.extrusions);
  r[R_DIV] = (double)(e1.divisions - e0.divisions);
  r[R_W_SOLVER] = tw1[0] - tw0[0];
  r[R_W_TOPO] = tw1[1] - tw0[1];
  r[R_W_OBS] = tw1[2] - tw0[2];
  for (j = 0; j < NOBS; j++) {
    const double *s = series + (size_t)j * (size_t)ns;
    double sum = 0;
    int b;
    for (k = 0; k < ns; k++) sum += s[k];
    r[R_MEAN + j] = sum / ns;
    autocorr(s, ns, c->acf_lags, r + r_acf(c) + j * (c->acf_lags + 1));
    r[R_TAUINT + j] = sokal(r + r_acf(c) + j * (c->acf_lags + 1), c->acf_lags) * c->sample;
    for (b = 0; b < c->nblocks; b++) {
      double bs = 0;
      for (k = 0; k < c->samples_per_block; k++) bs += s[b * c->samples_per_block + k];
      r[R_BLOCKS + j * c->nblocks + b] = bs / c->samples_per_block;
    }
  }
  rc = 0;
out:
  free(series);
  vx_analyser_destroy(an);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  return rc;
}

/* ===================================================== the work of a part === */

/* Runs of this part that are not on disk yet: computes them. Returns 0 or
 * -1. */
static int run_part(config *c)
{
  int nres = result_size(c), ri, vi, box, total = 0, todo = 0, done = 0, loaded = 0, k = 0;
  double *row = malloc((size_t)nres * sizeof *row), t0 = fig_now();
  char key[KEY_LEN], opts[OPTS_LEN], label[256];
  if (!row) return -1;
  if (c->nparts > 1) snprintf(c->part_label, sizeof c->part_label, " [part %d/%d]", c->part, c->nparts);
  for (ri = c->part; ri < c->a.realizations; ri += c->nparts)
    for (vi = 0; vi < c->nsel; vi++)
      for (box = 0; box < NBOX; box++) {
        variant_run(c, vi, box, key, opts);
        total++;
        if (!c->a.fresh && load_result(c, key, c->a.seed + (unsigned long)ri, opts, nres, row, 0))
          loaded++;
        else
          todo++;
      }
  for (ri = c->part; ri < c->a.realizations; ri += c->nparts)
    for (vi = 0; vi < c->nsel; vi++)
      for (box = 0; box < NBOX; box++) {
        const variant *v = variant_run(c, vi, box, key, opts);
        unsigned long seed = c->a.seed + (unsigned long)ri;
        if (!c->a.fresh && load_result(c, key, seed, opts, nres, row, 1)) continue;
        snprintf(label, sizeof label, "%s %s seed %lu", v->name, box_name[box], seed);
        if (run_one(c, v, box, seed, row, label, t0, k, todo) != 0 ||
            save_result(c, key, seed, opts, nres, row) != 0) {
          fprintf(stderr, PROG ": error: run %s did not finish (finished runs are kept in %s/runs)\n",
                  label, c->a.out);
          free(row);
          return -1;
        }
        k++;
        done++;
        {
          char eta[32];
          double el = fig_now() - t0;
          format_duration(eta, sizeof eta, el * (todo - k) / k);
          fprintf(stderr, PROG "%s: run %d/%d done: %s, %s, %.1f s CPU in transient and window "
                  "(%.3g s per tau in the window), ETA %s\n", c->part_label, k, todo, label,
                  row[R_FAILED] != 0 ? "FAILED" : "ok", row[R_CPU_TRANS] + row[R_CPU],
                  row[R_FAILED] != 0 ? NAN : row[R_CPU] / row[R_TAU], eta);
        }
      }
  if (c->nparts > 1)
    fprintf(stderr, PROG ": part %d/%d: %d runs, %d computed, %d loaded from disk\n", c->part,
            c->nparts, total, done, loaded);
  else if (loaded > 0)
    fprintf(stderr, PROG ": %d of %d runs loaded from disk (%s/runs; --fresh recomputes)\n",
            loaded, total, c->a.out);
  free(row);
  return 0;
}

/* ============================================================ analysis === */

typedef struct {
  int n_runs, n_failed;
  double tau, cpu, wall, cpu_trans, steps, iter, fact, anal, pcg, relax, substeps, t1, t1rev,
    w_solver, w_topo, w_obs;
  double mean[NOBS], se[NOBS], se_runs[NOBS], tauint[NOBS], half_diff[NOBS], half_se[NOBS];
} summary;

static void mean_se(const double *x, int n, double *m, double *se)
{
  double s = 0, ss = 0;
  int i;
  for (i = 0; i < n; i++) s += x[i];
  *m = n > 0 ? s / n : NAN;
  for (i = 0; i < n; i++) ss += (x[i] - *m) * (x[i] - *m);
  *se = n > 1 ? sqrt(ss / (n - 1) / n) : NAN;
}

/* Loads every run of the selected variants; 1 if all were on disk. */
static int collect(const config *c, double *all)
{
  int nres = result_size(c), ri, vi, box, ok = 1;
  char key[KEY_LEN], opts[OPTS_LEN];
  for (vi = 0; vi < c->nsel; vi++)
    for (box = 0; box < NBOX; box++) {
      variant_run(c, vi, box, key, opts);
      for (ri = 0; ri < c->a.realizations; ri++) {
        double *row = all + ((size_t)(vi * NBOX + box) * (size_t)c->a.realizations + (size_t)ri) *
                              (size_t)nres;
        if (!load_result(c, key, c->a.seed + (unsigned long)ri, opts, nres, row, 1)) ok = 0;
      }
    }
  return ok;
}

static void summarize(const config *c, const double *all, int vi, int box, summary *s)
{
  int nres = result_size(c), ri, j, b, nb = c->nblocks, h = nb / 2;
  double *blk = malloc((size_t)c->a.realizations * (size_t)(nb > 0 ? nb : 1) * sizeof *blk);
  double *rm = malloc((size_t)c->a.realizations * sizeof *rm);
  double *d = malloc((size_t)c->a.realizations * sizeof *d);
  double *acf = malloc((size_t)(c->acf_lags + 1) * sizeof *acf);
  memset(s, 0, sizeof *s);
  for (ri = 0; ri < c->a.realizations; ri++) {
    const double *r = all + ((size_t)(vi * NBOX + box) * (size_t)c->a.realizations + (size_t)ri) *
                              (size_t)nres;
    if (r[R_FAILED] != 0) {
      s->n_failed++;
      continue;
    }
    s->n_runs++;
    s->tau += r[R_TAU];
    s->cpu += r[R_CPU];
    s->wall += r[R_WALL];
    s->cpu_trans += r[R_CPU_TRANS];
    s->steps += r[R_STEPS];
    s->iter += r[R_ITER];
    s->fact += r[R_FACT];
    s->anal += r[R_ANAL];
    s->pcg += r[R_PCG];
    s->relax += r[R_RELAX];
    s->substeps += r[R_SUBSTEPS];
    s->t1 += r[R_T1];
    s->t1rev += r[R_T1REV];
    s->w_solver += r[R_W_SOLVER];
    s->w_topo += r[R_W_TOPO];
    s->w_obs += r[R_W_OBS];
  }
  for (j = 0; j < NOBS; j++) {
    int n = 0, nr = 0, l;
    double dm;
    for (l = 0; l <= c->acf_lags; l++) acf[l] = 0;
    for (ri = 0; ri < c->a.realizations; ri++) {
      const double *r = all +
                        ((size_t)(vi * NBOX + box) * (size_t)c->a.realizations + (size_t)ri) *
                          (size_t)nres;
      double first = 0, second = 0;
      if (r[R_FAILED] != 0) continue;
      for (b = 0; b < nb; b++) blk[n++] = r[R_BLOCKS + j * nb + b];
      rm[nr] = r[R_MEAN + j];
      for (l = 0; l <= c->acf_lags; l++) acf[l] += r[r_acf(c) + j * (c->acf_lags + 1) + l];
      /* first half of the window against the second: a transient left in
       * the window shows as a difference */
      for (b = 0; b < h; b++) first += r[R_BLOCKS + j * nb + b] / h;
      for (b = nb - h; b < nb; b++) second += r[R_BLOCKS + j * nb + b] / h;
      d[nr] = first - second;
      nr++;
    }
    mean_se(blk, n, &s->mean[j], &s->se[j]);
    mean_se(rm, nr, &dm, &s->se_runs[j]);
    /* the run-averaged autocorrelation: one run's is too noisy for the
     * window to find the slow tail (measured: Q_xy under shear at 12x12
     * has rho(10 tau) ~ 0.1) */
    for (l = 0; l <= c->acf_lags; l++) acf[l] /= nr > 0 ? nr : 1;
    s->tauint[j] = nr > 0 ? sokal(acf, c->acf_lags) * c->sample : NAN;
    if (h > 0) {
      mean_se(d, nr, &s->half_diff[j], &s->half_se[j]);
    } else {
      s->half_diff[j] = s->half_se[j] = NAN;
    }
  }
  free(blk);
  free(rm);
  free(d);
  free(acf);
}

/* ===================================================== dt -> 0 limit === */

/* Weighted least squares y = a + b x (weights 1/s^2); 0, or -1 with fewer
 * than 3 points or distinct x. */
static int line_fit(const double *x, const double *y, const double *sd, int n, double *a,
                    double *b, double *sa, double *sb, double *chi2)
{
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0, D;
  int i;
  if (n < 3) return -1;
  for (i = 0; i < n; i++) {
    double w = 1 / (sd[i] * sd[i]);
    if (!isfinite(w)) return -1;
    S += w;
    Sx += w * x[i];
    Sy += w * y[i];
    Sxx += w * x[i] * x[i];
    Sxy += w * x[i] * y[i];
  }
  D = S * Sxx - Sx * Sx;
  if (!(D > 0)) return -1;
  *a = (Sxx * Sy - Sx * Sxy) / D;
  *b = (S * Sxy - Sx * Sy) / D;
  *sa = sqrt(Sxx / D);
  *sb = sqrt(S / D);
  *chi2 = 0;
  for (i = 0; i < n; i++) {
    double r = (y[i] - *a - *b * x[i]) / sd[i];
    *chi2 += r * r;
  }
  return 0;
}

/* The variants that differ from the reference only in dt (the option
 * summary after its "dt=...," field is the reference's): each observable
 * against dt, fitted by a line, gives the dt -> 0 limit and how far the
 * reference's dt is from it (issue 18 item 3), over all their dt and over
 * dt <= 2 dt_ref. A line is the first-order error of a fixed step; the
 * chi2 says whether it describes the points. */
static int write_dt_limit(const config *c, const summary *sum)
{
  char ref_opts[1024], opts[1024];
  vx_protocol_options o;
  vx_solver_options o_solver; /* o.solver */
  double dt[NVAR], dt_ref, x[NVAR], y[NVAR], sd[NVAR];
  int fam[NVAR], nfam = 0, ndistinct = 0, vi, box, j, k, range;
  fig_tsv *t;
  FILE *f;
  variant_options(c, &variants[c->sel[0]], &o, &o_solver);
  dt_ref = o.dt;
  options_summary(&o, ref_opts, sizeof ref_opts);
  for (vi = 0; vi < c->nsel; vi++) {
    int dup = 0;
    variant_options(c, &variants[c->sel[vi]], &o, &o_solver);
    options_summary(&o, opts, sizeof opts);
    if (strcmp(strchr(opts, ','), strchr(ref_opts, ',')) != 0) continue;
    for (k = 0; k < nfam; k++)
      if (dt[k] == o.dt) dup = 1;
    if (!dup) ndistinct++;
    dt[nfam] = o.dt;
    fam[nfam++] = vi;
  }
  if (ndistinct < 3) return 0;
  t = fig_tsv_open(&c->a, PROG "_dt.tsv", "speed against accuracy with the noise on: the dt -> 0 "
                   "limit of each observable from the variants that differ from the reference "
                   "only in dt (weighted line fit y = y0 + slope dt)");
  f = fig_tsv_file(t);
  fig_tsv_param(t, "points", "%d variants, %d distinct dt; the reference dt is %g", nfam,
                ndistinct, dt_ref);
  fig_tsv_param(t, "bias_ref", "100 slope dt_ref / y0: how far the reference's dt is from the "
                "dt -> 0 limit [%%], with its SE (from the slope's) and in SE units");
  fig_tsv_columns(t, "box", "observable", "dt_max[tau]", "n_points[1]", "y0[unit of observable]",
                  "y0_se[unit of observable]", "slope[unit/tau]", "slope_se[unit/tau]",
                  "chi2[1]", "dof[1]", "bias_ref[%]", "bias_ref_se[%]", "bias_ref_z[SE]", NULL);
  printf("# dt -> 0 limit (line fit over the variants that differ from the reference only in "
         "dt): bias of dt = %g against it\n", dt_ref);
  for (box = 0; box < NBOX; box++)
    for (j = 0; j < NOBS; j++) {
      if (!reported[box][j]) continue;
      int n_all = -1; /* the points of the full range: a range with as many is the same fit */
      for (range = 0; range < 2; range++) {
        double dmax = range == 0 ? INFINITY : 2 * dt_ref, a, b, sa, sb, chi2;
        int n = 0;
        for (k = 0; k < nfam; k++) {
          const summary *s = &sum[fam[k] * NBOX + box];
          if (dt[k] > dmax * (1 + 1e-12) || s->n_runs < 2) continue;
          x[n] = dt[k];
          y[n] = s->mean[j];
          sd[n] = s->se[j];
          n++;
        }
        if (range == 0) n_all = n;
        else if (n == n_all) continue;
        if (line_fit(x, y, sd, n, &a, &b, &sa, &sb, &chi2) != 0) continue;
        if (f) {
          double bias = 100 * b * dt_ref / fabs(a), bias_se = 100 * sb * dt_ref / fabs(a);
          double xmax = x[0];
          for (k = 1; k < n; k++)
            if (x[k] > xmax) xmax = x[k];
          fprintf(f, "%s\t%s", box_name[box], obs_name[j]);
          put(f, xmax, "%g");
          fprintf(f, "\t%d", n);
          put(f, a, "%.6g");
          put(f, sa, "%.3g");
          put(f, b, "%.4g");
          put(f, sb, "%.3g");
          put(f, chi2, "%.3g");
          fprintf(f, "\t%d", n - 2);
          put(f, bias, "%.3g");
          put(f, bias_se, "%.3g");
          put(f, bias / bias_se, "%.3g");
          fputc('\n', f);
          printf("#   %-5s %-12s dt <= %-5g: y0 = %.5g +- %.2g, dt = %g is %+.3g%% +- %.2g%% "
                 "(%+.1f SE) from it, chi2 %.1f / %d\n", box_name[box], obs_name[j], xmax, a, sa,
                 dt_ref, bias, bias_se, bias / bias_se, chi2, n - 2);
        }
      }
    }
  return fig_tsv_close(t);
}

static int write_outputs(const config *c, const double *all)
{
  summary *sum = calloc((size_t)c->nsel * NBOX, sizeof *sum);
  int vi, box, j, ri, nres = result_size(c), bad = 0;
  fig_tsv *t;
  FILE *f;
  char desc[256];
  if (!sum) return -1;
  for (vi = 0; vi < c->nsel; vi++)
    for (box = 0; box < NBOX; box++) summarize(c, all, vi, box, &sum[vi * NBOX + box]);

  /* ---- per run ---- */
  t = fig_tsv_open(&c->a, PROG "_runs.tsv", "speed against accuracy with the noise on: one row "
                   "per run (variant, box, seed)");
  f = fig_tsv_file(t);
  fig_tsv_param(t, "scene", "%dx%d hexagons, Table I, DeltaLambda %g, T1s on; prep %g tau fixed box "
                "(reference settings) per seed; transient %g tau; window %g tau; samples every %g "
                "tau; simple shear V~xy %g", c->n, c->n, c->dl, c->prep, c->ttrans, c->tmeas,
                c->sample, c->rate);
  fig_tsv_param(t, "cpu", "CPU s of the window's protocol steps (CLOCK_PROCESS_CPUTIME_ID around "
                "vx_protocol_advance; one run at a time per process); sampling excluded");
  fig_tsv_columns(t, "variant", "box", "seed[1]", "run_seed[1]", "failed[1]", "tau[tau]",
                  "cpu[s]", "wall[s]", "cpu_transient[s]", "steps[1]", "newton_per_step[1]",
                  "fact_per_step[1]", "analyses_per_step[1]", "pcg_per_step[1]", "t1[1]",
                  "t1_reverted[1]", "Q_norm[1]", "Q_xy[1]", "Sigma_norm[K A0]", "Sigma_xy[K A0]",
                  "T1_rate[1/(cell tau)]", "shape_index[1]", NULL);
  for (vi = 0; vi < c->nsel; vi++)
    for (box = 0; box < NBOX; box++)
      for (ri = 0; ri < c->a.realizations; ri++) {
        const double *r = all + ((size_t)(vi * NBOX + box) * (size_t)c->a.realizations +
                                 (size_t)ri) * (size_t)nres;
        double st = r[R_STEPS];
        if (!f) break;
        fprintf(f, "%s\t%s\t%lu", variants[c->sel[vi]].name, box_name[box],
                c->a.seed + (unsigned long)ri);
        put(f, r[R_SEED], "%.0f");
        put(f, r[R_FAILED], "%.0f");
        put(f, r[R_FAILED] != 0 ? r[R_T_FAIL] : r[R_TAU], "%.6g");
        put(f, r[R_CPU], "%.6g");
        put(f, r[R_WALL], "%.6g");
        put(f, r[R_CPU_TRANS], "%.6g");
        put(f, st, "%.0f");
        put(f, r[R_ITER] / st, "%.4g");
        put(f, r[R_FACT] / st, "%.4g");
        put(f, r[R_ANAL] / st, "%.4g");
        put(f, r[R_PCG] / st, "%.4g");
        put(f, r[R_T1], "%.0f");
        put(f, r[R_T1REV], "%.0f");
        for (j = 0; j < NOBS; j++) put(f, r[R_MEAN + j], "%.8g");
        fputc('\n', f);
      }
  if (fig_tsv_close(t) != 0) bad = 1;

  /* ---- cost per variant and box ---- */
  t = fig_tsv_open(&c->a, PROG "_cost.tsv", "speed against accuracy with the noise on: CPU cost "
                   "and solver work per variant and box (measured window)");
  f = fig_tsv_file(t);
  fig_tsv_columns(t, "variant", "box", "dt[tau]", "tol[K A0^1.5]", "n_runs[1]", "n_failed[1]",
                  "tau_total[tau]", "cpu_per_tau[s/tau]", "cpu_ratio[1]", "wall_per_tau[s/tau]",
                  "steps_per_tau[1/tau]", "ms_per_step[ms]", "newton_per_step[1]",
                  "fact_per_step[1]", "analyses_per_step[1]", "pcg_per_step[1]",
                  "relaxations_per_step[1]", "substeps_per_step[1]", "solver_share[1]",
                  "topology_share[1]", "observer_share[1]", NULL);
  for (vi = 0; vi < c->nsel; vi++)
    for (box = 0; box < NBOX; box++) {
      const summary *s = &sum[vi * NBOX + box], *r0 = &sum[box];
      vx_protocol_options o;
      vx_solver_options o_solver; /* o.solver */
      if (!f) break;
      variant_options(c, &variants[c->sel[vi]], &o, &o_solver);
      fprintf(f, "%s\t%s", variants[c->sel[vi]].name, box_name[box]);
      put(f, o.dt, "%g");
      put(f, o_solver.force_tolerance, "%g");
      fprintf(f, "\t%d\t%d", s->n_runs, s->n_failed);
      put(f, s->tau, "%.6g");
      put(f, s->cpu / s->tau, "%.5g");
      put(f, (s->cpu / s->tau) / (r0->cpu / r0->tau), "%.4g");
      put(f, s->wall / s->tau, "%.5g");
      put(f, s->steps / s->tau, "%.5g");
      put(f, 1e3 * s->cpu / s->steps, "%.4g");
      put(f, s->iter / s->steps, "%.4g");
      put(f, s->fact / s->steps, "%.4g");
      put(f, s->anal / s->steps, "%.4g");
      put(f, s->pcg / s->steps, "%.4g");
      put(f, s->relax / s->steps, "%.4g");
      put(f, s->substeps / s->steps, "%.4g");
      put(f, s->w_solver / s->wall, "%.3g");
      put(f, s->w_topo / s->wall, "%.3g");
      put(f, s->w_obs / s->wall, "%.3g");
      fputc('\n', f);
    }
  if (fig_tsv_close(t) != 0) bad = 1;

  /* ---- the chart's table ---- */
  snprintf(desc, sizeof desc, "speed against accuracy with the noise on (issue 18 item 1): one "
           "row per variant, box and observable");
  t = fig_tsv_open(&c->a, PROG ".tsv", desc);
  f = fig_tsv_file(t);
  fig_tsv_param(t, "scene", "%dx%d hexagons, Table I, DeltaLambda %g (DeltaLambda/Lambda0 %g), "
                "T1s on (library topology defaults); fixed box and simple shear V~xy = %g",
                c->n, c->n, c->dl, c->dl / 0.12, c->rate);
  fig_tsv_param(t, "runs", "%d seeds per variant and box; per seed one preparation (%g tau, "
                "fixed box, reference settings) shared by every variant; each run: %g tau "
                "transient discarded, %g tau measured, samples every %g tau", c->a.realizations,
                c->prep, c->ttrans, c->tmeas, c->sample);
  fig_tsv_param(t, "statistics", "mean over runs; se from the pooled block means (blocks of %g "
                "tau, %d per run); se_runs from the spread of the run means; tau_int = "
                "integrated autocorrelation time of the samples from the run-averaged "
                "autocorrelation (lags up to %g tau, Sokal window %g tau_int; blocks should be "
                ">> 2 tau_int); dev_ref = (mean - mean_ref) / sqrt(se^2 + se_ref^2); half_diff "
                "= (first half of the window - second half) / its SE over runs (a transient "
                "left in the window shows here)", c->block, c->nblocks, c->acf_lags * c->sample,
                SOKAL_C);
  fig_tsv_param(t, "target", "se <= %g of |mean| (se_ok); tau_for_target = tau_total "
                "(rel_se / %g)^2", SE_TARGET, SE_TARGET);
  for (j = 0; j < NOBS; j++) fig_tsv_param(t, obs_name[j], "%s", obs_what[j]);
  for (vi = 0; vi < c->nsel; vi++)
    fig_tsv_param(t, "variant", "%s: %s", variants[c->sel[vi]].name, variants[c->sel[vi]].what);
  fig_tsv_param(t, "cpu", "CPU s per simulated tau of the measured window: process CPU clock "
                "around the protocol steps (sampling excluded; includes the counting observer, "
                "observer_share in " PROG "_cost.tsv), one run at a time per process");
  fig_tsv_columns(t, "variant", "box", "observable", "unit", "mean[unit of observable]",
                  "se[unit of observable]", "rel_se[1]", "se_runs[unit of observable]",
                  "tau_int[tau]", "n_runs[1]", "tau_total[tau]", "dev_ref[combined SE]",
                  "rel_dev[%]", "rel_dev_se[%]", "cpu_per_tau[s/tau]", "cpu_ratio[1]",
                  "se_ok[1]", "tau_for_target[tau]", "half_diff[SE]", NULL);
  printf("# speed_noise: %dx%d, DeltaLambda %g, %d seeds x %g tau per variant and box "
         "(blocks of %g tau)\n", c->n, c->n, c->dl, c->a.realizations, c->tmeas, c->block);
  printf("%-10s %-5s %-12s %12s %10s %7s %7s %8s %9s %7s %9s\n", "variant", "box", "observable",
         "mean", "se", "rel_se", "dev/SE", "rel_dev%", "cpu/tau", "ratio", "tau_int");
  for (box = 0; box < NBOX; box++)
    for (vi = 0; vi < c->nsel; vi++)
      for (j = 0; j < NOBS; j++) {
        const summary *s = &sum[vi * NBOX + box], *r0 = &sum[box];
        double rse = s->se[j] / fabs(s->mean[j]), dev, rdev, rdev_se, cpt = s->cpu / s->tau;
        double ratio = cpt / (r0->cpu / r0->tau), need;
        if (!reported[box][j]) continue;
        if (vi == 0) {
          dev = 0;
          rdev = 0;
          rdev_se = 100 * rse;
        } else {
          double comb = sqrt(s->se[j] * s->se[j] + r0->se[j] * r0->se[j]);
          dev = (s->mean[j] - r0->mean[j]) / comb;
          rdev = 100 * (s->mean[j] - r0->mean[j]) / fabs(r0->mean[j]);
          rdev_se = 100 * comb / fabs(r0->mean[j]);
        }
        need = s->tau * (rse / SE_TARGET) * (rse / SE_TARGET);
        if (f) {
          fprintf(f, "%s\t%s\t%s\t%s", variants[c->sel[vi]].name, box_name[box], obs_name[j],
                  obs_unit[j]);
          put(f, s->mean[j], "%.8g");
          put(f, s->se[j], "%.4g");
          put(f, rse, "%.4g");
          put(f, s->se_runs[j], "%.4g");
          put(f, s->tauint[j], "%.4g");
          fprintf(f, "\t%d", s->n_runs);
          put(f, s->tau, "%.6g");
          put(f, dev, "%.4g");
          put(f, rdev, "%.4g");
          put(f, rdev_se, "%.4g");
          put(f, cpt, "%.5g");
          put(f, ratio, "%.4g");
          fprintf(f, "\t%d", rse <= SE_TARGET ? 1 : 0);
          put(f, need, "%.4g");
          put(f, s->half_diff[j] / s->half_se[j], "%.3g");
          fputc('\n', f);
        }
        printf("%-10s %-5s %-12s %12.6g %10.3g %6.2f%%%s %7.2f %+8.2f %9.4g %7.3f %9.3g\n",
               variants[c->sel[vi]].name, box_name[box], obs_name[j], s->mean[j], s->se[j],
               100 * rse, rse <= SE_TARGET ? " " : "*", dev, rdev, cpt, ratio, s->tauint[j]);
      }
  if (fig_tsv_close(t) != 0) bad = 1;

  /* ---- what 2% would take ---- */
  printf("# * = se above %g%% of the value. Blocks of %g tau against tau_int above "
         "(blocks should be >> 2 tau_int).\n", 100 * SE_TARGET, c->block);
  printf("# To reach se <= %g%% of every reported observable at %dx%d (estimate from these "
         "runs; se ~ 1/sqrt(tau)):\n", 100 * SE_TARGET, c->n, c->n);
  for (vi = 0; vi < c->nsel; vi++) {
    double cpu_total = 0;
    printf("#   %-10s", variants[c->sel[vi]].name);
    for (box = 0; box < NBOX; box++) {
      const summary *s = &sum[vi * NBOX + box];
      double need = 0, per_run;
      int worst = -1;
      for (j = 0; j < NOBS; j++) {
        double rse = s->se[j] / fabs(s->mean[j]), nj;
        if (!reported[box][j]) continue;
        /* a mean of zero (no T1 at all in a tiny run) leaves it undetermined */
        nj = isfinite(rse) ? s->tau * (rse / SE_TARGET) * (rse / SE_TARGET) : INFINITY;
        if (!(nj <= need)) {
          need = nj;
          worst = j;
        }
      }
      per_run = s->n_runs > 0 ? s->tau / s->n_runs : c->tmeas;
      printf("  %s: %.0f tau (%.0f more; %.0f runs of %g tau; limited by %s)", box_name[box],
             need, fmax(0, need - s->tau), ceil(need / per_run), per_run,
             worst >= 0 ? obs_name[worst] : "-");
      cpu_total += need * s->cpu / s->tau +
                   ceil(need / per_run) * (s->n_runs > 0 ? s->cpu_trans / s->n_runs : 0);
    }
    printf("  => ~%.2g CPU h\n", cpu_total / 3600);
  }
  for (vi = 0; vi < c->nsel; vi++)
    for (box = 0; box < NBOX; box++) {
      const summary *s = &sum[vi * NBOX + box];
      if (s->n_failed > 0)
        printf("# %s %s: %d of %d runs FAILED (left out)\n", variants[c->sel[vi]].name,
               box_name[box], s->n_failed, s->n_failed + s->n_runs);
    }
  if (write_dt_limit(c, sum) != 0) bad = 1;
  free(sum);
  if (bad) return -1;
  return fig_plot(&c->a, PROG) != 0 ? -1 : 0;
}

/* ======================================================== the arguments === */

static int select_variants(config *c, const char *list)
{
  char buf[1024], *tok, *save = NULL;
  int i;
  c->nsel = 0;
  c->sel[c->nsel++] = 0; /* the reference is always run: deviations are against it */
  if (!list) {
    for (i = 1; i < NVAR; i++) c->sel[c->nsel++] = i;
    return 0;
  }
  if (strlen(list) >= sizeof buf) {
    fprintf(stderr, PROG ": error: --variants list is too long\n");
    return -1;
  }
  strcpy(buf, list);
  for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    int found = -1, k, dup = 0;
    for (i = 0; i < NVAR; i++)
      if (!strcmp(tok, variants[i].name)) found = i;
    if (found < 0) {
      fprintf(stderr, PROG ": error: --variants: no variant '%s' (--list prints them)\n", tok);
      return -1;
    }
    for (k = 0; k < c->nsel; k++)
      if (c->sel[k] == found) dup = 1;
    if (!dup) c->sel[c->nsel++] = found;
  }
  return 0;
}

static void list_variants(void)
{
  int i;
  for (i = 0; i < NVAR; i++) printf("%-10s  %s\n", variants[i].name, variants[i].what);
}

static const char *own_help =
  "options of " PROG " (besides the numbers above):\n"
  "  --variants a,b,...         variants to run, by name (the reference is always run);\n"
  "                             default: all at quick and paper scale, reference,dt0.02,tol1e-6\n"
  "                             at smoke scale\n"
  "  --list                     print the variants and exit\n"
  "  --procs K                  run K processes (fork), part k of K each (the seeds r with\n"
  "                             r % K == k); then write the tables (default 1)\n"
  "  --part k/K                 run only part k of K (job arrays); the tables are written\n"
  "                             when every run is on disk, else run again without --part\n"
  "  --realizations N           seeds per variant and box\n"
  "  --threads 1                only 1: runs execute one at a time per process so that the\n"
  "                             process CPU clock is attributable (use --procs)\n";

/* Pulls the program's non-numeric options out of argv (into c and the
 * returned argv copy). Returns 0, 1 (--list or --help handled: exit 0), -1. */
static int own_options(config *c, int argc, char **argv, int *nargc, char **nargv,
                       const char **vlist, int *want_help)
{
  int i, n = 0;
  *vlist = NULL;
  *want_help = 0;
  c->procs = 1;
  c->part = 0;
  c->nparts = 1;
  c->user_part = 0;
  for (i = 0; i < argc; i++) {
    const char *o = argv[i];
    if (i > 0 && !strcmp(o, "--list")) {
      list_variants();
      return 1;
    }
    if (i > 0 && (!strcmp(o, "--help") || !strcmp(o, "-h"))) *want_help = 1;
    if (i > 0 && (!strcmp(o, "--variants") || !strcmp(o, "--procs") || !strcmp(o, "--part") ||
                  !strcmp(o, "--threads"))) {
      const char *val;
      if (i + 1 >= argc) {
        fprintf(stderr, PROG ": error: option %s needs a value (try --help)\n", o);
        return -1;
      }
      val = argv[++i];
      if (!strcmp(o, "--variants")) {
        *vlist = val;
      } else if (!strcmp(o, "--procs")) {
        char *end;
        long k = strtol(val, &end, 10);
        if (end == val || *end || k < 1 || k > 256) {
          fprintf(stderr, PROG ": error: --procs needs an integer in [1, 256], not '%s'\n", val);
          return -1;
        }
        c->procs = (int)k;
      } else if (!strcmp(o, "--part")) {
        int k, K;
        char extra;
        if (sscanf(val, "%d/%d%c", &k, &K, &extra) != 2 || K < 1 || k < 0 || k >= K) {
          fprintf(stderr, PROG ": error: --part needs k/K with 0 <= k < K, not '%s'\n", val);
          return -1;
        }
        c->part = k;
        c->nparts = K;
        c->user_part = 1;
      } else if (strcmp(val, "1") != 0) {
        fprintf(stderr, PROG ": error: --threads must be 1: runs execute one at a time per "
                "process so that the process CPU clock is attributable; use --procs K\n");
        return -1;
      }
      continue;
    }
    nargv[n++] = argv[i];
  }
  nargv[n] = NULL;
  *nargc = n;
  if (c->user_part && c->procs > 1) {
    fprintf(stderr, PROG ": error: --part and --procs exclude each other\n");
    return -1;
  }
  return 0;
}

static double pick(double v, double smoke, double quick, double paper, fig_scale s)
{
  if (!isnan(v)) return v;
  return s == FIG_SMOKE ? smoke : s == FIG_QUICK ? quick : paper;
}

/* Part k of n of the sweep (a fig_fork_parts part, in its own process). */
static int run_part_fn(void *ctx, int k, int n)
{
  config *c = ctx;
  c->part = k;
  c->nparts = n;
  return run_part(c);
}

int main(int argc, char **argv)
{
  /* paper: 12 x 100 tau per variant and box, the pilot estimate for
   * SE <= 2% of every observable at 30x30 (docs/performance.md section 6) */
  static const int realizations[3] = {2, 6, 12};
  config c;
  double n = NAN, prep = NAN, ttrans = NAN, tmeas = NAN, block = NAN, sample = 0.1, rate = 0.01,
         dl = 0.06;
  const fig_option extra[] = {
    {"n", "network N x N, N even (default 6 smoke, 12 quick, 30 paper)", &n},
    {"prep", "preparation per seed, fixed box, reference settings [tau] (default 2, 20, 50)",
     &prep},
    {"ttrans", "transient discarded per run [tau] (default 0.5, 5, 5)", &ttrans},
    {"tmeas", "measured window per run [tau] (default 2, 50, 100)", &tmeas},
    {"block", "block length of the SE [tau], divides tmeas (default 0.5, 25, 25)", &block},
    {"sample", "sample interval [tau] (default 0.1); every variant's dt divides it", &sample},
    {"rate", "simple-shear rate V~xy [1/tau] (default 0.01)", &rate},
    {"dl", "tension noise DeltaLambda [K A0^1.5] (default 0.06, DeltaLambda/Lambda0 0.5)", &dl},
  };
  char **nargv = malloc((size_t)(argc + 1) * sizeof *nargv);
  const char *vlist;
  int nargc, st, want_help, i;
  size_t len = 0;
  double *all;
  if (!nargv) return 1;
  memset(&c, 0, sizeof c);
  st = own_options(&c, argc, argv, &nargc, nargv, &vlist, &want_help);
  if (st != 0) {
    free(nargv);
    return st > 0 ? 0 : 1;
  }
  st = fig_parse(&c.a, nargc, nargv, PROG,
                 "speed against accuracy with the noise on (issue 18 item 1): CPU per tau and "
                 "deviation of the paper's observables from the reference method, per protocol "
                 "variant",
                 realizations, extra, (int)(sizeof extra / sizeof extra[0]));
  if (st != 0) {
    if (st > 0) printf("%s", own_help);
    free(nargv);
    return fig_finish(&c.a, st > 0 ? 0 : 1);
  }
  (void)want_help;
  /* the command line as typed, with the options taken out above */
  for (i = 0; i < argc && len + 2 < sizeof c.a.command_line; i++) {
    int r = snprintf(c.a.command_line + len, sizeof c.a.command_line - len, "%s%s", i ? " " : "",
                     argv[i]);
    if (r < 0 || (size_t)r >= sizeof c.a.command_line - len) break;
    len += (size_t)r;
  }
  if (c.a.mpi_size > 1) {
    fprintf(stderr, PROG ": error: this program does not use MPI ranks; use --procs K or "
            "--part k/K\n");
    free(nargv);
    return fig_finish(&c.a, 1);
  }
  n = pick(n, 6, 12, 30, c.a.scale);
  c.n = n >= 4 && n <= 4096 ? (int)n : 0;
  /* paper: 50 tau, as the paper's preparation (App. A); at quick scale
   * 20 tau leave the fixed-box |Q| and |Sigma~| still growing slightly
   * (docs/performance.md section 6) */
  c.prep = pick(prep, 2, 20, 50, c.a.scale);
  c.ttrans = pick(ttrans, 0.5, 5, 5, c.a.scale);
  c.tmeas = pick(tmeas, 2, 50, 100, c.a.scale);
  /* Blocks of 25 tau: at 12x12 the block SE of Q_xy under shear grows
   * up to blocks of ~20 tau (0.00112, 0.00135, 0.00167 for 5, 10, 20 tau
   * in one 400 tau run; its autocorrelation is still 0.1 at 10 tau) */
  c.block = pick(block, 0.5, 25, 25, c.a.scale);
  c.sample = sample;
  c.rate = rate;
  c.dl = dl;
  if (c.n < 4 || c.n % 2 != 0 || (double)c.n != n) {
    fprintf(stderr, PROG ": error: --n needs an even integer in [4, 4096]\n");
    st = -1;
  } else if (!(c.sample > 0) || !(c.prep >= 0) || !(c.ttrans >= 0) || !(c.tmeas > 0) ||
             !(c.block > 0) || !(c.dl >= 0)) {
    fprintf(stderr, PROG ": error: --sample, --tmeas and --block must be > 0, --prep, --ttrans "
            "and --dl >= 0\n");
    st = -1;
  } else {
    double spb = c.block / c.sample, nb = c.tmeas / c.block;
    c.samples_per_block = (int)lround(spb);
    c.nblocks = (int)lround(nb);
    if (fabs(spb - c.samples_per_block) > 1e-9 * spb || c.samples_per_block < 1) {
      fprintf(stderr, PROG ": error: --block %g must be a multiple of --sample %g\n", c.block,
              c.sample);
      st = -1;
    } else if (fabs(nb - c.nblocks) > 1e-9 * nb || c.nblocks < 2) {
      fprintf(stderr, PROG ": error: --tmeas %g must be at least 2 blocks of --block %g, a whole "
              "number of them\n", c.tmeas, c.block);
      st = -1;
    }
    c.acf_lags = c.nblocks * c.samples_per_block / 2;
    if (c.acf_lags > (int)lround(ACF_MAX_TAU / c.sample)) c.acf_lags = (int)lround(ACF_MAX_TAU / c.sample);
  }
  if (st == 0 && select_variants(&c, vlist ? vlist : default_variants[c.a.scale]) != 0) st = -1;
  free(nargv);
  if (st != 0) return fig_finish(&c.a, 1);

  /* the sweep */
  if (c.procs > 1 ? fig_fork_parts(c.procs, run_part_fn, &c, PROG) != 0 : run_part(&c) != 0) {
    if (c.procs > 1)
      fprintf(stderr, PROG ": error: a part failed (finished runs are kept in %s/runs)\n",
              c.a.out);
    return fig_finish(&c.a, 1);
  }

  all = malloc((size_t)c.nsel * NBOX * (size_t)c.a.realizations * (size_t)result_size(&c) *
               sizeof *all);
  if (!all) return fig_finish(&c.a, 1);
  if (!collect(&c, all)) {
    fprintf(stderr, PROG ": part %d/%d done; runs of other parts are not on disk yet: run again "
            "(without --part) when they are, to write the tables\n", c.part, c.nparts);
    free(all);
    return fig_finish(&c.a, 0);
  }
  if (c.user_part || c.procs > 1)
    fprintf(stderr, PROG ": every run is on disk: writing the tables\n");
  st = write_outputs(&c, all);
  free(all);
  return fig_finish(&c.a, st == 0 ? 0 : 1);
}
