/* stability: a stability map of the protocol over the parameters users try
 * (issue 19, item 1; docs/reliability.md, "Stability map").
 *
 * Every point of a grid is one scene: an N x N hexagonal network
 * (vx_network_create_hexagonal) with the point's mechanics (Lambda0, Gamma,
 * active stress Sigma_a; K = A0 = 1), a protocol with
 * vx_protocol_options_init() defaults except what the point sets (the
 * tension noise DeltaLambda, dt, the force tolerance, global_interval),
 * stationary_tensions = 1 (the tensions start in their stationary law, so
 * that no separate preparation is needed), the point's box
 * (vx_protocol_set_box: fixed, pure or simple shear at a rate), and then
 * vx_protocol_advance for the run length, in chunks of 0.1 tau.
 *
 * Each run executes in a forked child with a wall-clock timeout (alarm), so
 * that whatever happens in it is recorded as one of these outcomes and
 * never ends the sweep:
 *   ok       completed: the time asked was reached, every value finite, the
 *            network valid (vx_network_check) and, when the last step
 *            balanced the whole network, its max force within 10 x the
 *            force tolerance;
 *   error    a libvertex call failed: the vx_status name and the library's
 *            message (vx_last_error()) are recorded (the network after the
 *            failure is checked too: a failure that leaves it invalid or
 *            non-finite is recorded as invalid or nan instead);
 *   invalid  completed (or failed) with a network that fails
 *            vx_network_check, a time that is not the one asked, or a
 *            state reported balanced that is not;
 *   nan      completed with a non-finite energy, stress or position;
 *   hang     the run exceeded the timeout (killed by SIGALRM);
 *   crash    the child was killed by another signal (the number and name).
 * For every run the time reached, the T1 count, the CPU seconds of the
 * child and the mean shape index P/sqrt(A) are recorded.
 *
 * Results: OUT/runs/KEY.res per run (KEY names the grid, the point, the
 * seed, N and the run length; the header holds the scene's definition and
 * the libvertex version, a file that does not match is recomputed), skipped
 * when present, so a sweep resumes. --procs K forks K worker processes (run
 * i of the list in worker i % K). Then OUT/stability.tsv (one row per run),
 * OUT/stability_summary.tsv (per grid cell: counts per outcome, the worst,
 * the fraction ok), OUT/stability_grids.gp (the grids' axes for gnuplot)
 * and, with gnuplot, OUT/stability.png (every grid) and
 * OUT/stability_GRID.png (examples/plots/stability.gp).
 *
 * Exit status: 0 when every run is ok or a documented error; 2 when some
 * run crashed, hung, gave NaN or an invalid network (the tables are
 * written); 1 on an error of the program itself (arguments, files).
 *
 * Usage: stability [--scale smoke|quick|paper] [--out DIR] [--grids a,b]
 *                  [--point GRID:X:Y] [--procs K] [--list] ... (--help) */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "figcommon.h"

#define PROG "stability"
#define PATH_LEN 4096
#define MSG_LEN 600
/** Seconds between progress lines. */
#define PROGRESS_INTERVAL 10.0
/** A run advances in chunks of this many tau (every dt of the grids divides it). */
#define CHUNK 0.1
/** An ok run whose last step balanced the whole network must have its max
 *  force within this factor of the force tolerance. */
#define FORCE_SLACK 10.0

/* ============================================================== scenes === */

/* What a point sets; NAN / 0 fields keep the library's defaults. */
typedef struct {
  double lambda0, gamma, sigma_a; /* vx_mechanics */
  double dl;                      /* DeltaLambda [K A0^1.5] */
  vx_box_mode box;
  double rate;                    /* [1/tau] */
  double dt, tol;                 /* NAN: defaults */
  int global_interval;            /* 0: default */
} scene;

static void scene_defaults(scene *s)
{
  s->lambda0 = VX_TABLE1_LAMBDA0;
  s->gamma = VX_TABLE1_GAMMA;
  s->sigma_a = 0;
  s->dl = VX_TABLE1_DELTA_LAMBDA;
  s->box = VX_BOX_FIXED;
  s->rate = 0;
  s->dt = NAN;
  s->tol = NAN;
  s->global_interval = 0;
}

#define MAXV 8
/* A grid: a parameter pair (x, y), values with file-name safe labels, and
 * a function that applies the point (x[ix], y[iy]) to a scene. */
typedef struct {
  const char *name, *what, *xname, *yname;
  int nx, ny;
  const char *xl[MAXV];
  double xv[MAXV];
  const char *yl[MAXV];
  double yv[MAXV];
  void (*apply)(scene *s, double x, double y);
  int nsmoke;          /* the points run at smoke scale */
  int smoke[3][2];
} grid;

/* y of the noise and active grids: 0 fixed box, 1 simple shear at 0.01 */
static void box_of(scene *s, double y)
{
  if (y > 0) {
    s->box = VX_BOX_SIMPLE_SHEAR;
    s->rate = 0.01;
  }
}
static void g_noise(scene *s, double x, double y)
{
  s->dl = x * VX_TABLE1_LAMBDA0;
  box_of(s, y);
}
static void g_mechanics(scene *s, double x, double y)
{
  s->lambda0 = x;
  s->gamma = y;
}
static void g_shear(scene *s, double x, double y)
{
  s->box = y > 0 ? VX_BOX_SIMPLE_SHEAR : VX_BOX_PURE_SHEAR;
  s->rate = x;
}
static void g_active(scene *s, double x, double y)
{
  s->sigma_a = x;
  box_of(s, y);
}
static void g_numerics(scene *s, double x, double y)
{
  s->dt = x;
  if (y > 0) {
    s->tol = 1e-6;
    s->global_interval = 20;
  } else {
    s->tol = 1e-10;
    s->global_interval = 1;
  }
}

static const grid grids[] = {
  {"noise", "tension noise DeltaLambda/Lambda0 (Lambda0 0.12) in a fixed box and under simple "
   "shear V~xy 0.01", "DeltaLambda/Lambda0", "box", 7, 2,
   {"0", "0.25", "0.5", "0.75", "1", "1.25", "1.5"}, {0, 0.25, 0.5, 0.75, 1, 1.25, 1.5},
   {"fixed", "simple0.01"}, {0, 1}, g_noise, 2, {{2, 0}, {6, 1}}},
  {"mechanics", "mean tension Lambda0 and perimeter stiffness Gamma (DeltaLambda 0.06, fixed "
   "box); target shape index p0 = -Lambda0/(2 Gamma)", "Lambda0", "Gamma", 5, 6,
   {"-0.3", "-0.15", "0", "0.12", "0.3"}, {-0.3, -0.15, 0, 0.12, 0.3},
   {"0", "0.04", "0.05", "0.1", "0.15", "0.2"}, {0, 0.04, 0.05, 0.1, 0.15, 0.2}, g_mechanics, 2,
   {{3, 1}, {0, 1}}},
  {"shear", "shear rate in pure (V~xx) and simple (V~xy) shear (Table I otherwise)", "rate",
   "mode", 5, 2, {"0.01", "0.03", "0.1", "0.3", "1"}, {0.01, 0.03, 0.1, 0.3, 1},
   {"pure", "simple"}, {0, 1}, g_shear, 2, {{4, 0}, {4, 1}}},
  {"active", "active stress Sigma_a (psi 0) in a fixed box and under simple shear V~xy 0.01",
   "Sigma_a", "box", 5, 2, {"0", "0.05", "0.1", "0.15", "0.2"}, {0, 0.05, 0.1, 0.15, 0.2},
   {"fixed", "simple0.01"}, {0, 1}, g_active, 1, {{4, 1}}},
  {"numerics", "time step dt and the solver settings: tolerance 1e-10 with the whole network "
   "balanced every step (K = 1), or tolerance 1e-6 with K = global_interval 20", "dt",
   "solver", 4, 2, {"0.01", "0.02", "0.05", "0.1"}, {0.01, 0.02, 0.05, 0.1},
   {"tol1e-10_K1", "tol1e-6_K20"}, {0, 1}, g_numerics, 2, {{3, 0}, {3, 1}}},
};
#define NGRID ((int)(sizeof grids / sizeof grids[0]))

/* ============================================================ outcomes === */

enum { OC_OK, OC_ERROR, OC_INVALID, OC_NAN, OC_HANG, OC_CRASH, NOC };
/* in the order of severity (the worst of a cell is the largest) */
static const char *oc_name[NOC] = {"ok", "error", "invalid", "nan", "hang", "crash"};

typedef struct {
  int outcome;
  char status[32];     /* the vx_status name, or "-" */
  double t;            /* time reached [tau] */
  double t1;           /* full T1 transitions */
  double cpu, wall;    /* child CPU and wall seconds */
  double shape;        /* mean P/sqrt(A) at the end */
  double max_force;    /* vx_network_max_force at the end */
  int sig;             /* signal of a crash or hang, else 0 */
  char msg[MSG_LEN];
} result;

static const char *status_name(vx_status s)
{
  switch (s) {
  case VX_OK: return "VX_OK";
  case VX_ERR_NOMEM: return "VX_ERR_NOMEM";
  case VX_ERR_INVALID_ARG: return "VX_ERR_INVALID_ARG";
  case VX_ERR_TOPOLOGY: return "VX_ERR_TOPOLOGY";
  case VX_ERR_NOT_CONVERGED: return "VX_ERR_NOT_CONVERGED";
  case VX_ERR_NUMERIC: return "VX_ERR_NUMERIC";
  case VX_ERR_IO: return "VX_ERR_IO";
  case VX_ERR_FORMAT: return "VX_ERR_FORMAT";
  case VX_ERR_VERSION: return "VX_ERR_VERSION";
  case VX_ERR_NO_STABLE_STATE: return "VX_ERR_NO_STABLE_STATE";
  case VX_ERR_UNSUPPORTED: return "VX_ERR_UNSUPPORTED";
  }
  return "unknown_status";
}

/* A message as one TSV field: tabs and newlines become spaces. */
static void set_msg(result *r, const char *fmt, ...)
#if defined(__GNUC__)
  __attribute__((format(printf, 2, 3)))
#endif
  ;
static void set_msg(result *r, const char *fmt, ...)
{
  va_list ap;
  char *c;
  va_start(ap, fmt);
  vsnprintf(r->msg, sizeof r->msg, fmt, ap);
  va_end(ap);
  for (c = r->msg; *c; c++)
    if (*c == '\t' || *c == '\n' || *c == '\r') *c = ' ';
}

/* ============================================================ settings === */

typedef struct {
  int g, ix, iy;
  unsigned long seed;
} point;

typedef struct {
  fig_args a;
  int n;                 /* N x N network */
  double T;              /* run length [tau] */
  double timeout;        /* wall seconds per run */
  int gsel[NGRID];       /* grids selected */
  int one;               /* --point given: only (one_g, one_x, one_y) */
  int one_g, one_x, one_y;
  int procs;
  point *pts;
  int npts;
} config;

static double cpu_now(void)
{
  struct timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return NAN;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void format_duration(char *buf, size_t size, double s)
{
  if (!isfinite(s) || s < 0) snprintf(buf, size, "?");
  else if (s < 60) snprintf(buf, size, "%.0fs", s);
  else if (s < 3600) snprintf(buf, size, "%dm%02ds", (int)(s / 60), (int)fmod(s, 60));
  else snprintf(buf, size, "%dh%02dm", (int)(s / 3600), (int)fmod(s / 60, 60));
}

static void point_scene(const point *p, scene *s)
{
  const grid *g = &grids[p->g];
  scene_defaults(s);
  g->apply(s, g->xv[p->ix], g->yv[p->iy]);
}

static void point_label(const point *p, char *buf, size_t size)
{
  const grid *g = &grids[p->g];
  snprintf(buf, size, "%s %s=%s %s=%s seed %lu", g->name, g->xname, g->xl[p->ix], g->yname,
           g->yl[p->iy], p->seed);
}

/* The options of a scene; o->solver points at *so. */
static void scene_options(const scene *s, unsigned long seed, vx_protocol_options *o,
                          vx_solver_options *so)
{
  vx_protocol_options_init(o);
  vx_solver_options_init(so);
  o->seed = seed;
  o->delta_lambda = s->dl;
  o->stationary_tensions = 1;
  if (!isnan(s->dt)) o->dt = s->dt;
  if (!isnan(s->tol)) {
    so->force_tolerance = s->tol;
    o->solver = so;
  }
  if (s->global_interval > 0) o->global_interval = s->global_interval;
}

/* Everything a result depends on besides the key. */
static void scene_definition(const scene *s, char *buf, size_t size)
{
  vx_protocol_options o;
  vx_solver_options so;
  scene_options(s, 1, &o, &so);
  snprintf(buf, size, "L0=%.17g,G=%.17g,Sa=%.17g,dl=%.17g,box=%s,rate=%.17g,dt=%.17g,tol=%.17g,"
           "K=%d,rounds=%d,depth=%d", s->lambda0, s->gamma, s->sigma_a, s->dl,
           vx_box_mode_name(s->box), s->rate, o.dt, so.force_tolerance, o.global_interval,
           o.max_topology_rounds, o.max_substep_depth);
}

static void run_key(const config *c, const point *p, char *buf, size_t size)
{
  const grid *g = &grids[p->g];
  snprintf(buf, size, "st1-n%d-T%g-%s-%s-%s-s%lu", c->n, c->T, g->name, g->xl[p->ix],
           g->yl[p->iy], p->seed);
}

/* ======================================================= result files === */

#define RES_MAGIC "# stability-result v1"

static int res_path(const config *c, const point *p, char *buf, size_t size)
{
  char key[256], file[320];
  run_key(c, p, key, sizeof key);
  snprintf(file, sizeof file, "runs/%s.res", key);
  return fig_out_path(&c->a, file, buf, size);
}

static void put(FILE *f, double v)
{
  if (isfinite(v)) fprintf(f, "\t%.17g", v);
  else fputs("\tnan", f);
}

static int save_result(const config *c, const point *p, const result *r)
{
  char path[PATH_LEN], tmp[PATH_LEN + 32], key[256], def[512];
  scene s;
  FILE *f;
  if (res_path(c, p, path, sizeof path) != 0) return -1;
  run_key(c, p, key, sizeof key);
  point_scene(p, &s);
  scene_definition(&s, def, sizeof def);
  snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
  f = fopen(tmp, "w");
  if (!f) {
    fprintf(stderr, PROG ": error: cannot open %s for writing: %s\n", tmp, strerror(errno));
    return -1;
  }
  fprintf(f, RES_MAGIC " key %s library %s timeout %.17g def %s\n", key, vx_version(),
          c->timeout, def);
  fprintf(f, "%s\t%s", oc_name[r->outcome], r->status);
  put(f, r->t);
  put(f, r->t1);
  put(f, r->cpu);
  put(f, r->wall);
  put(f, r->shape);
  put(f, r->max_force);
  fprintf(f, "\t%d\t%s\n# end\n", r->sig, r->msg);
  return fig_commit_file(f, tmp, path, PROG);
}

/* 1 loaded, 0 absent or stale (a note says why, unless quiet). */
static int load_result(const config *c, const point *p, result *r, int quiet)
{
  char path[PATH_LEN], key[256], def[512], fkey[256], fver[64], fdef[512], *line = NULL;
  char *fld[10], *tok;
  size_t cap = 0;
  double ftimeout;
  int ok = 0, k;
  scene s;
  FILE *f;
  if (res_path(c, p, path, sizeof path) != 0) return 0;
  f = fopen(path, "r");
  if (!f) {
    if (errno != ENOENT && !quiet)
      fprintf(stderr, PROG ": note: cannot read %s (%s): recomputing it\n", path, strerror(errno));
    return 0;
  }
  run_key(c, p, key, sizeof key);
  point_scene(p, &s);
  scene_definition(&s, def, sizeof def);
  if (getline(&line, &cap, f) < 0 || strncmp(line, RES_MAGIC " ", strlen(RES_MAGIC) + 1) != 0 ||
      sscanf(line + strlen(RES_MAGIC), " key %255s library %63s timeout %lg def %511s", fkey,
             fver, &ftimeout, fdef) != 4) {
    if (!quiet) fprintf(stderr, PROG ": note: %s has no valid header line: recomputing it\n", path);
    goto out;
  }
  if (strcmp(fver, vx_version()) != 0 || strcmp(fkey, key) != 0 || strcmp(fdef, def) != 0) {
    if (!quiet)
      fprintf(stderr, PROG ": note: %s belongs to another library version or scene definition: "
              "recomputing it\n", path);
    goto out;
  }
  if (getline(&line, &cap, f) < 0) goto trunc;
  line[strcspn(line, "\n")] = '\0';
  /* 9 tab-separated fields, then the message (may be empty) */
  for (k = 0; k < 10; k++) fld[k] = NULL;
  tok = line;
  for (k = 0; k < 9; k++) {
    char *tab = strchr(tok, '\t');
    if (!tab) goto trunc;
    *tab = '\0';
    fld[k] = tok;
    tok = tab + 1;
  }
  fld[9] = tok;
  for (k = 0; k < NOC; k++)
    if (!strcmp(fld[0], oc_name[k])) break;
  if (k == NOC) goto trunc;
  r->outcome = k;
  snprintf(r->status, sizeof r->status, "%s", fld[1]);
  {
    double *dst[6] = {&r->t, &r->t1, &r->cpu, &r->wall, &r->shape, &r->max_force};
    for (k = 0; k < 6; k++) {
      char *end;
      *dst[k] = strtod(fld[2 + k], &end);
      if (end == fld[2 + k] || *end) goto trunc;
    }
  }
  r->sig = atoi(fld[8]);
  snprintf(r->msg, sizeof r->msg, "%s", fld[9]);
  if (getline(&line, &cap, f) < 0 || strcmp(line, "# end\n") != 0) goto trunc;
  if (r->outcome == OC_HANG && ftimeout < c->timeout) {
    if (!quiet)
      fprintf(stderr, PROG ": note: %s hung with a timeout of %g s, now %g s: recomputing it\n",
              path, ftimeout, c->timeout);
    goto out;
  }
  ok = 1;
  goto out;
trunc:
  if (!quiet) fprintf(stderr, PROG ": note: %s is truncated or malformed: recomputing it\n", path);
out:
  free(line);
  fclose(f);
  return ok;
}

/* ========================================================== the child === */

static void progress_write(int fd, double t, double t1)
{
  char buf[64];
  int n = snprintf(buf, sizeof buf, "%.17g %.17g\n", t, t1);
  if (fd >= 0 && n > 0) {
    ssize_t w = write(fd, buf, (size_t)n);
    (void)w;
  }
}

/* The state after a run or a failure: nan, invalid or (keep) the outcome
 * given. The result's end values are filled. */
static void inspect(const config *c, vx_protocol *p, vx_network *net, double tol, result *r,
                    int completed)
{
  vx_observables ob;
  size_t nv = vx_network_vertex_count(net), k;
  double *xy = malloc(2 * (nv ? nv : 1) * sizeof *xy);
  int finite = 1;
  vx_event_counts ec;
  vx_protocol_counts(p, &ec);
  r->t = vx_protocol_time(p);
  r->t1 = (double)ec.t1;
  memset(&ob, 0, sizeof ob);
  ob.struct_size = sizeof ob;
  if (vx_protocol_observables(p, &ob) != VX_OK) {
    r->outcome = OC_INVALID;
    set_msg(r, "vx_protocol_observables failed after the run: %s", vx_last_error());
    free(xy);
    return;
  }
  r->shape = ob.mean_shape_index;
  r->max_force = vx_network_max_force(net);
  if (xy) {
    vx_network_get_positions(net, xy);
    for (k = 0; k < 2 * nv; k++)
      if (!isfinite(xy[k])) finite = 0;
  }
  free(xy);
  if (!isfinite(ob.energy) || !isfinite(ob.stress.xx) || !isfinite(ob.stress.xy) ||
      !isfinite(ob.stress.yx) || !isfinite(ob.stress.yy) || !finite ||
      !isfinite(r->max_force)) {
    char prev[MSG_LEN];
    snprintf(prev, sizeof prev, "%s", r->msg);
    r->outcome = OC_NAN;
    set_msg(r, "non-finite state %s the run: energy %g, stress (%g %g %g %g), positions %s, max "
            "force %g%s%s", completed ? "after" : "after the failure of", ob.energy, ob.stress.xx,
            ob.stress.xy, ob.stress.yx, ob.stress.yy, finite ? "finite" : "NOT finite",
            r->max_force, *prev ? "; the failure: " : "", prev);
    return;
  }
  if (vx_network_check(net) != VX_OK) {
    char prev[MSG_LEN];
    snprintf(prev, sizeof prev, "%s", r->msg);
    r->outcome = OC_INVALID;
    set_msg(r, "vx_network_check fails %s the run: %s%s%s", completed ? "after" : "after the "
            "failure of", vx_last_error(), *prev ? "; the failure: " : "", prev);
    return;
  }
  if (!completed) return;
  if (fabs(r->t - c->T) > 1e-9 * c->T) {
    r->outcome = OC_INVALID;
    set_msg(r, "vx_protocol_advance returned VX_OK at t = %.10g, not the %g asked", r->t, c->T);
    return;
  }
  if (ob.balanced && !(r->max_force <= FORCE_SLACK * tol)) {
    r->outcome = OC_INVALID;
    set_msg(r, "the last step reports the whole network balanced, but its max force is %g > %g x "
            "the tolerance %g", r->max_force, FORCE_SLACK, tol);
    return;
  }
}

/* The run of point p (in the child); fills r. */
static void child_run(const config *c, const point *p, int pfd, result *r)
{
  scene s;
  vx_mechanics m;
  vx_protocol_options o;
  vx_solver_options so;
  vx_network *net = NULL;
  vx_protocol *pr = NULL;
  vx_status st;
  double c0 = cpu_now(), w0 = fig_now(), tol;
  const char *stage;
  point_scene(p, &s);
  scene_options(&s, p->seed, &o, &so);
  tol = so.force_tolerance;
  vx_mechanics_init(&m);
  m.Lambda0 = s.lambda0;
  m.Gamma = s.gamma;
  m.Sigma_a = s.sigma_a;
  r->outcome = OC_OK;
  strcpy(r->status, "-");
  r->t = 0;
  stage = "vx_network_create_hexagonal";
  st = vx_network_create_hexagonal(&net, c->n, c->n, &m);
  if (st == VX_OK) {
    stage = "vx_protocol_create";
    st = vx_protocol_create(&pr, net, &o);
  }
  if (st == VX_OK) {
    stage = "vx_protocol_set_box";
    st = vx_protocol_set_box(pr, s.box, s.rate);
  }
  if (st == VX_OK) {
    stage = "vx_protocol_advance";
    while (vx_protocol_time(pr) < c->T - 1e-9) {
      vx_event_counts ec;
      double left = c->T - vx_protocol_time(pr);
      st = vx_protocol_advance(pr, left < CHUNK ? left : CHUNK);
      if (st != VX_OK) break;
      vx_protocol_counts(pr, &ec);
      progress_write(pfd, vx_protocol_time(pr), (double)ec.t1);
    }
  }
  if (st != VX_OK) {
    r->outcome = OC_ERROR;
    snprintf(r->status, sizeof r->status, "%s", status_name(st));
    set_msg(r, "%s: %s", stage, vx_last_error());
  }
  if (pr) inspect(c, pr, net, tol, r, st == VX_OK);
  r->cpu = cpu_now() - c0;
  r->wall = fig_now() - w0;
  vx_protocol_destroy(pr);
  vx_network_destroy(net);
}

/* ========================================================= the parent === */

/* Runs point p in a forked child with the timeout; fills r. Returns 0, or
 * -1 on an error of the program. */
static int run_point(const config *c, const point *p, result *r, const char *label, int run_no,
                     int n_runs, double t0)
{
  int fds[2], ws = 0, done = 0;
  double t_last = 0, t1_last = 0, start = fig_now(), last_print = fig_now();
  char buf[256];
  size_t have = 0;
  pid_t pid;
  memset(r, 0, sizeof *r);
  if (pipe(fds) != 0) {
    fprintf(stderr, PROG ": error: pipe: %s\n", strerror(errno));
    return -1;
  }
  fflush(stdout);
  fflush(stderr);
  pid = fork();
  if (pid < 0) {
    fprintf(stderr, PROG ": error: fork: %s\n", strerror(errno));
    close(fds[0]);
    close(fds[1]);
    return -1;
  }
  if (pid == 0) {
    result cr;
    close(fds[0]);
    signal(SIGALRM, SIG_DFL);
    alarm((unsigned)ceil(c->timeout));
    memset(&cr, 0, sizeof cr);
    child_run(c, p, fds[1], &cr);
    alarm(0);
    _exit(save_result(c, p, &cr) == 0 ? 0 : 3);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  while (!done) {
    struct pollfd pf;
    pid_t w;
    pf.fd = fds[0];
    pf.events = POLLIN;
    pf.revents = 0;
    poll(&pf, 1, 200);
    for (;;) {
      ssize_t n = read(fds[0], buf + have, sizeof buf - 1 - have);
      char *nl;
      if (n <= 0) break;
      have += (size_t)n;
      buf[have] = '\0';
      while ((nl = strchr(buf, '\n')) != NULL) {
        double a, b;
        *nl = '\0';
        if (sscanf(buf, "%lg %lg", &a, &b) == 2) {
          t_last = a;
          t1_last = b;
        }
        memmove(buf, nl + 1, have - (size_t)(nl + 1 - buf) + 1);
        have -= (size_t)(nl + 1 - buf);
      }
      if (have >= sizeof buf - 1) have = 0;
    }
    w = waitpid(pid, &ws, WNOHANG);
    if (w == pid) done = 1;
    else if (w < 0 && errno != EINTR) {
      fprintf(stderr, PROG ": error: waitpid: %s\n", strerror(errno));
      close(fds[0]);
      return -1;
    }
    if (!done && fig_now() - start > c->timeout + 60) {
      /* the alarm did not end it (it cannot be blocked by the library, but
       * a child stuck in the kernel may take long): kill it */
      kill(pid, SIGKILL);
    }
    if (!done && fig_now() - last_print > PROGRESS_INTERVAL) {
      char eta[32];
      double frac = (run_no + t_last / c->T) / n_runs, el = fig_now() - t0;
      last_print = fig_now();
      format_duration(eta, sizeof eta, frac > 0 ? el * (1 - frac) / frac : NAN);
      fprintf(stderr, PROG ": run %d/%d %s: t %.1f/%g, %.0f T1s, %.0f s, ETA %s\n", run_no + 1,
              n_runs, label, t_last, c->T, t1_last, fig_now() - start, eta);
    }
  }
  close(fds[0]);
  if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0) {
    if (!load_result(c, p, r, 0)) {
      fprintf(stderr, PROG ": error: run %s ended without a readable result\n", label);
      return -1;
    }
    return 0;
  }
  if (WIFEXITED(ws)) {
    fprintf(stderr, PROG ": error: run %s: the child exited with status %d (it could not write "
            "its result)\n", label, WEXITSTATUS(ws));
    return -1;
  }
  /* killed by a signal: a hang (the alarm, or our SIGKILL after it) or a crash */
  r->sig = WTERMSIG(ws);
  r->t = t_last;
  r->t1 = t1_last;
  r->cpu = NAN;
  r->wall = fig_now() - start;
  r->shape = NAN;
  r->max_force = NAN;
  strcpy(r->status, "-");
  if (r->sig == SIGALRM || (r->sig == SIGKILL && r->wall > c->timeout)) {
    r->outcome = OC_HANG;
    set_msg(r, "no end within the timeout of %g s wall (last progress t = %g)", c->timeout,
            t_last);
  } else {
    r->outcome = OC_CRASH;
    set_msg(r, "killed by signal %d (%s) at t >= %g", r->sig, strsignal(r->sig), t_last);
  }
  return save_result(c, p, r);
}

/* The runs of worker k of K not on disk yet. Returns 0 or -1. */
static int run_part(const config *c, int k, int K)
{
  int i, todo = 0, loaded = 0, done = 0;
  double t0 = fig_now();
  result r;
  char label[256];
  for (i = k; i < c->npts; i += K) {
    if (!c->a.fresh && load_result(c, &c->pts[i], &r, 0)) loaded++;
    else todo++;
  }
  for (i = k; i < c->npts; i += K) {
    if (!c->a.fresh && load_result(c, &c->pts[i], &r, 1)) continue;
    point_label(&c->pts[i], label, sizeof label);
    if (run_point(c, &c->pts[i], &r, label, done, todo, t0) != 0) {
      fprintf(stderr, PROG ": error: run %s did not finish (finished runs are kept in %s/runs)\n",
              label, c->a.out);
      return -1;
    }
    done++;
    {
      char eta[32];
      format_duration(eta, sizeof eta, (fig_now() - t0) * (todo - done) / done);
      fprintf(stderr, PROG "%s: run %d/%d done: %s: %s%s%s (t %g, %.0f T1s, %.1f s CPU, %.1f s "
              "wall), ETA %s\n", K > 1 ? " [worker]" : "", done, todo, label,
              oc_name[r.outcome], r.outcome != OC_OK ? " " : "",
              r.outcome != OC_OK ? r.status : "", r.t, r.t1, r.cpu, r.wall, eta);
    }
  }
  if (loaded > 0)
    fprintf(stderr, PROG ": %d of %d runs loaded from disk (%s/runs; --fresh recomputes)\n",
            loaded, loaded + todo, c->a.out);
  return 0;
}

/* ============================================================ outputs === */

static int is_bad(int oc)
{
  return oc == OC_CRASH || oc == OC_HANG || oc == OC_NAN || oc == OC_INVALID;
}

static void putna(FILE *f, double v, const char *fmt)
{
  fputc('\t', f);
  if (isfinite(v)) fprintf(f, fmt, v);
  else fputs("NA", f);
}

/* gnuplot string literal: double quotes, with " and \ escaped */
static void gp_string(FILE *f, const char *s)
{
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\') fputc('\\', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

/* "\nVAR[k] = " and the gnuplot command "set AXIS ('label' 0, ...)" as a
 * string: the tic labels of one axis of grid k. */
static void gp_tics(FILE *f, const char *var, int k, const char *axis, const char *const *labels,
                    int n)
{
  char tics[1024];
  size_t len = (size_t)snprintf(tics, sizeof tics, "set %s (", axis);
  int i;
  for (i = 0; i < n && len < sizeof tics; i++)
    len += (size_t)snprintf(tics + len, sizeof tics - len, "%s'%s' %d", i ? ", " : "", labels[i],
                            i);
  if (len < sizeof tics) snprintf(tics + len, sizeof tics - len, ")");
  fprintf(f, "\n%s[%d] = ", var, k);
  gp_string(f, tics);
}

static int write_grids_gp(const config *c)
{
  char path[PATH_LEN], tmp[PATH_LEN + 8];
  int g, n = 0, k;
  FILE *f;
  if (fig_out_path(&c->a, "stability_grids.gp", path, sizeof path) != 0) return -1;
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  f = fopen(tmp, "w");
  if (!f) {
    fprintf(stderr, PROG ": error: cannot open %s: %s\n", tmp, strerror(errno));
    return -1;
  }
  for (g = 0; g < NGRID; g++) n += c->gsel[g];
  fprintf(f, "# the grids of this run of examples/stability, loaded by examples/plots/"
          "stability.gp\nNG = %d\narray G[%d]\narray GT[%d]\narray XL[%d]\narray YL[%d]\n"
          "array XT[%d]\narray YT[%d]\narray NX[%d]\narray NY[%d]\n", n, n, n, n, n, n, n, n, n);
  for (g = 0, k = 1; g < NGRID; g++) {
    const grid *gr = &grids[g];
    if (!c->gsel[g]) continue;
    fprintf(f, "G[%d] = ", k);
    gp_string(f, gr->name);
    fprintf(f, "\nGT[%d] = ", k);
    gp_string(f, gr->what);
    fprintf(f, "\nXL[%d] = ", k);
    gp_string(f, gr->xname);
    fprintf(f, "\nYL[%d] = ", k);
    gp_string(f, gr->yname);
    gp_tics(f, "XT", k, "xtics", gr->xl, gr->nx);
    gp_tics(f, "YT", k, "ytics", gr->yl, gr->ny);
    fprintf(f, "\nNX[%d] = %d\nNY[%d] = %d\n", k, gr->nx, k, gr->ny);
    k++;
  }
  return fig_commit_file(f, tmp, path, PROG);
}

/* Writes the tables and plots from the results on disk. Returns 0 (every
 * run ok or error), 2 (some run bad), -1 (program error). */
static int write_outputs(const config *c)
{
  result *res = calloc((size_t)c->npts, sizeof *res);
  fig_tsv *t;
  FILE *f;
  int i, g, nbad = 0, cnt[NOC] = {0}, rc = 0;
  if (!res) return -1;
  for (i = 0; i < c->npts; i++)
    if (!load_result(c, &c->pts[i], &res[i], 0)) {
      fprintf(stderr, PROG ": error: the result of run %d is not on disk\n", i);
      free(res);
      return -1;
    }

  /* ---- one row per run ---- */
  t = fig_tsv_open(&c->a, PROG ".tsv", "stability map: one row per run (grid, point, seed) with "
                   "its outcome (docs/reliability.md, \"Stability map\")");
  if (!t) {
    free(res);
    return -1;
  }
  f = fig_tsv_file(t);
  fig_tsv_param(t, "network", "%dx%d hexagonal, stationary tensions, %g tau per run", c->n, c->n,
                c->T);
  fig_tsv_param(t, "timeout", "%g s wall per run", c->timeout);
  fig_tsv_param(t, "outcomes", "ok, error (vx_status + vx_last_error), invalid "
                "(vx_network_check fails, wrong time or a balanced state that is not), nan, hang "
                "(timeout), crash (signal)");
  for (g = 0; g < NGRID; g++)
    if (c->gsel[g]) fig_tsv_param(t, grids[g].name, "%s", grids[g].what);
  fig_tsv_columns(t, "grid", "x_name", "x[unit of x_name]", "y_name", "y[unit of y_name]", "seed[1]", "outcome", "status",
                  "t_reached[tau]", "t1[1]", "cpu[s]", "shape_index[1]", "max_force[K A0^1.5]",
                  "signal[1]", "message", NULL);
  for (i = 0; i < c->npts; i++) {
    const point *p = &c->pts[i];
    const grid *gr = &grids[p->g];
    const result *r = &res[i];
    fprintf(f, "%s\t%s\t%s\t%s\t%s\t%lu\t%s\t%s", gr->name, gr->xname, gr->xl[p->ix], gr->yname,
            gr->yl[p->iy], p->seed, oc_name[r->outcome], r->status);
    putna(f, r->t, "%.6g");
    putna(f, r->t1, "%.0f");
    putna(f, r->cpu, "%.3f");
    putna(f, r->shape, "%.6f");
    putna(f, r->max_force, "%.3g");
    fprintf(f, "\t%d\t%s\n", r->sig, *r->msg ? r->msg : "-");
    cnt[r->outcome]++;
    if (is_bad(r->outcome)) nbad++;
  }
  if (fig_tsv_close(t) != 0) rc = -1;

  /* ---- per grid cell ---- */
  t = fig_tsv_open(&c->a, PROG "_summary.tsv", "stability map: per grid cell, the runs per "
                   "outcome, the worst outcome (ok < error < invalid < nan < hang < crash) and "
                   "the fraction ok");
  if (!t) {
    free(res);
    return -1;
  }
  f = fig_tsv_file(t);
  fig_tsv_param(t, "network", "%dx%d hexagonal, %g tau per run, %d seeds", c->n, c->n, c->T,
                c->a.realizations);
  fig_tsv_columns(t, "grid", "x[unit of the grid's x]", "y[unit of the grid's y]", "ix[1]", "iy[1]", "runs[1]", "ok[1]", "error[1]",
                  "invalid[1]", "nan[1]", "hang[1]", "crash[1]", "worst_code[1]", "worst",
                  "frac_ok[1]", "mean_t_reached[tau]", "mean_t1[1]", "mean_cpu[s]",
                  "mean_shape_index[1]", "label", NULL);
  for (i = 0; i < c->npts;) {
    const point *p = &c->pts[i];
    int j, n = 0, k, worst = 0, oc[NOC] = {0}, nok = 0;
    double st = 0, st1 = 0, scpu = 0, ssh = 0;
    char label[128];
    size_t len = 0;
    for (j = i; j < c->npts && c->pts[j].g == p->g && c->pts[j].ix == p->ix &&
                c->pts[j].iy == p->iy; j++) {
      const result *r = &res[j];
      n++;
      oc[r->outcome]++;
      if (r->outcome > worst) worst = r->outcome;
      st += r->t;
      st1 += r->t1;
      if (r->outcome == OC_OK) {
        nok++;
        scpu += r->cpu;
        ssh += r->shape;
      }
    }
    fprintf(f, "%s\t%s\t%s\t%d\t%d\t%d", grids[p->g].name, grids[p->g].xl[p->ix],
            grids[p->g].yl[p->iy], p->ix, p->iy, n);
    for (k = 0; k < NOC; k++) fprintf(f, "\t%d", oc[k]);
    fprintf(f, "\t%d\t%s\t%.4g", worst, oc_name[worst], (double)oc[OC_OK] / n);
    putna(f, st / n, "%.4g");
    putna(f, st1 / n, "%.4g");
    putna(f, nok ? scpu / nok : NAN, "%.3f");
    putna(f, nok ? ssh / nok : NAN, "%.5f");
    label[0] = '\0';
    for (k = 0; k < NOC; k++)
      if (oc[k] && len < sizeof label)
        len += (size_t)snprintf(label + len, sizeof label - len, "%s%d %s", len ? ", " : "",
                                oc[k], oc_name[k]);
    fprintf(f, "\t%s\n", label);
    i = j;
  }
  if (fig_tsv_close(t) != 0) rc = -1;
  free(res);
  if (rc == 0 && write_grids_gp(c) != 0) rc = -1;
  if (rc == 0 && fig_plot(&c->a, PROG) != 0) rc = -1;
  printf("# stability: %d runs (%dx%d, %g tau each):", c->npts, c->n, c->n, c->T);
  for (i = 0; i < NOC; i++) printf(" %d %s%s", cnt[i], oc_name[i], i + 1 < NOC ? "," : "\n");
  printf("# tables: %s/stability.tsv, %s/stability_summary.tsv\n", c->a.out, c->a.out);
  if (rc != 0) return -1;
  if (nbad > 0) {
    fprintf(stderr, PROG ": %d runs crashed, hung, gave NaN or an invalid network (outcome "
            "column of %s/stability.tsv): exit status 2\n", nbad, c->a.out);
    return 2;
  }
  return 0;
}

/* ========================================================= arguments === */

static void list_grids(void)
{
  int g, i;
  for (g = 0; g < NGRID; g++) {
    const grid *gr = &grids[g];
    printf("%s: %s\n  x = %s:", gr->name, gr->what, gr->xname);
    for (i = 0; i < gr->nx; i++) printf(" %s", gr->xl[i]);
    printf("\n  y = %s:", gr->yname);
    for (i = 0; i < gr->ny; i++) printf(" %s", gr->yl[i]);
    printf("\n  smoke points:");
    for (i = 0; i < gr->nsmoke; i++)
      printf(" %s:%s", gr->xl[gr->smoke[i][0]], gr->yl[gr->smoke[i][1]]);
    printf("\n");
  }
}

static int find_grid(const char *name)
{
  int g;
  for (g = 0; g < NGRID; g++)
    if (!strcmp(grids[g].name, name)) return g;
  return -1;
}

static int select_grids(config *c, const char *list)
{
  char buf[256], *tok, *save = NULL;
  int g;
  if (!list) {
    for (g = 0; g < NGRID; g++) c->gsel[g] = 1;
    return 0;
  }
  if (strlen(list) >= sizeof buf) {
    fprintf(stderr, PROG ": error: --grids list is too long\n");
    return -1;
  }
  strcpy(buf, list);
  for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    if ((g = find_grid(tok)) < 0) {
      fprintf(stderr, PROG ": error: --grids: no grid '%s' (--list prints them)\n", tok);
      return -1;
    }
    c->gsel[g] = 1;
  }
  return 0;
}

/* --point GRID:X:Y (labels as --list prints them) */
static int select_point(config *c, const char *spec)
{
  char buf[256], *x, *y;
  int g, i;
  if (strlen(spec) >= sizeof buf) goto bad;
  strcpy(buf, spec);
  x = strchr(buf, ':');
  if (!x) goto bad;
  *x++ = '\0';
  y = strchr(x, ':');
  if (!y) goto bad;
  *y++ = '\0';
  if ((g = find_grid(buf)) < 0) goto bad;
  c->one = 1;
  c->one_g = g;
  c->one_x = c->one_y = -1;
  for (i = 0; i < grids[g].nx; i++)
    if (!strcmp(grids[g].xl[i], x)) c->one_x = i;
  for (i = 0; i < grids[g].ny; i++)
    if (!strcmp(grids[g].yl[i], y)) c->one_y = i;
  if (c->one_x < 0 || c->one_y < 0) goto bad;
  c->gsel[g] = 1;
  return 0;
bad:
  fprintf(stderr, PROG ": error: --point needs GRID:X:Y with the labels --list prints (e.g. "
          "noise:1.5:fixed), not '%s'\n", spec);
  return -1;
}

static int build_points(config *c)
{
  int g, ix, iy, r, n = 0, pass;
  for (pass = 0; pass < 2; pass++) {
    n = 0;
    for (g = 0; g < NGRID; g++) {
      const grid *gr = &grids[g];
      if (!c->gsel[g]) continue;
      for (ix = 0; ix < gr->nx; ix++)
        for (iy = 0; iy < gr->ny; iy++) {
          int take = 1, k;
          if (c->one) take = g == c->one_g && ix == c->one_x && iy == c->one_y;
          else if (c->a.scale == FIG_SMOKE) {
            take = 0;
            for (k = 0; k < gr->nsmoke; k++)
              if (gr->smoke[k][0] == ix && gr->smoke[k][1] == iy) take = 1;
          }
          if (!take) continue;
          for (r = 0; r < c->a.realizations; r++) {
            if (pass == 1) {
              c->pts[n].g = g;
              c->pts[n].ix = ix;
              c->pts[n].iy = iy;
              c->pts[n].seed = c->a.seed + (unsigned long)r;
            }
            n++;
          }
        }
    }
    if (pass == 0) {
      c->pts = calloc((size_t)(n ? n : 1), sizeof *c->pts);
      if (!c->pts) return -1;
    }
  }
  c->npts = n;
  return n > 0 ? 0 : -1;
}

static const char *own_help =
  "options of " PROG " (besides the numbers above):\n"
  "  --grids a,b,...            grids to run (default all; --list prints them)\n"
  "  --point GRID:X:Y           run one cell only (every seed), e.g. noise:1.5:fixed: the\n"
  "                             reproducer of one finding\n"
  "  --list                     print the grids and exit\n"
  "  --procs K                  K worker processes (run i in worker i % K; default 1)\n"
  "  --threads 1                only 1 (each run is one forked process; use --procs)\n"
  "exit status: 0 every run ok or a documented error; 2 some run crashed, hung, gave NaN or\n"
  "an invalid network (tables written); 1 an error of the program\n";

/* run_part as a fig_fork_parts part. */
static int run_part_fn(void *ctx, int k, int n) { return run_part(ctx, k, n); }

int main(int argc, char **argv)
{
  static const int realizations[3] = {1, 2, 3};
  config c;
  double n = NAN, T = NAN, timeout = NAN;
  const fig_option extra[] = {
    {"n", "network N x N, N even (default 4 smoke, 8 quick, 12 paper)", &n},
    {"T", "run length [tau] (default 1 smoke, 5 quick, 20 paper)", &T},
    {"timeout", "wall seconds per run before it counts as a hang (default 120 smoke, 1200 "
     "quick, 3600 paper)", &timeout},
  };
  char **nargv = malloc((size_t)(argc + 1) * sizeof *nargv);
  const char *glist = NULL, *pspec = NULL;
  int nargc = 0, st, i, list = 0;
  size_t len = 0;
  if (!nargv) return 1;
  memset(&c, 0, sizeof c);
  c.procs = 1;
  for (i = 0; i < argc; i++) {
    const char *o = argv[i];
    if (i > 0 && !strcmp(o, "--list")) {
      list = 1;
      continue;
    }
    if (i > 0 && (!strcmp(o, "--grids") || !strcmp(o, "--point") || !strcmp(o, "--procs") ||
                  !strcmp(o, "--threads"))) {
      const char *val;
      if (i + 1 >= argc) {
        fprintf(stderr, PROG ": error: option %s needs a value (try --help)\n", o);
        free(nargv);
        return 1;
      }
      val = argv[++i];
      if (!strcmp(o, "--grids")) glist = val;
      else if (!strcmp(o, "--point")) pspec = val;
      else if (!strcmp(o, "--procs")) {
        char *end;
        long k = strtol(val, &end, 10);
        if (end == val || *end || k < 1 || k > 256) {
          fprintf(stderr, PROG ": error: --procs needs an integer in [1, 256], not '%s'\n", val);
          free(nargv);
          return 1;
        }
        c.procs = (int)k;
      } else if (strcmp(val, "1") != 0) {
        fprintf(stderr, PROG ": error: --threads must be 1: each run is one forked process; use "
                "--procs K\n");
        free(nargv);
        return 1;
      }
      continue;
    }
    nargv[nargc++] = argv[i];
  }
  nargv[nargc] = NULL;
  if (list) {
    list_grids();
    free(nargv);
    return 0;
  }
  st = fig_parse(&c.a, nargc, nargv, PROG,
                 "stability map (issue 19): short protocol runs over grids of the parameters "
                 "users try, each in a forked child with a timeout; outcome per run: ok, "
                 "error, invalid, nan, hang, crash",
                 realizations, extra, (int)(sizeof extra / sizeof extra[0]));
  free(nargv);
  if (st != 0) {
    if (st > 0) fputs(own_help, stdout);
    return fig_finish(&c.a, st > 0 ? 0 : 1);
  }
  for (i = 0; i < argc && len + 2 < sizeof c.a.command_line; i++) {
    int r = snprintf(c.a.command_line + len, sizeof c.a.command_line - len, "%s%s", i ? " " : "",
                     argv[i]);
    if (r < 0 || (size_t)r >= sizeof c.a.command_line - len) break;
    len += (size_t)r;
  }
  if (c.a.mpi_size > 1) {
    fprintf(stderr, PROG ": error: this program does not use MPI ranks; use --procs K\n");
    return fig_finish(&c.a, 1);
  }
  n = isnan(n) ? (c.a.scale == FIG_SMOKE ? 4 : c.a.scale == FIG_QUICK ? 8 : 12) : n;
  c.T = isnan(T) ? (c.a.scale == FIG_SMOKE ? 1 : c.a.scale == FIG_QUICK ? 5 : 20) : T;
  c.timeout = isnan(timeout) ? (c.a.scale == FIG_SMOKE ? 120 : c.a.scale == FIG_QUICK ? 1200
                                                                                     : 3600)
                             : timeout;
  c.n = (int)n;
  if (!(n >= 4 && n <= 4096) || c.n % 2 != 0 || (double)c.n != n) {
    fprintf(stderr, PROG ": error: --n needs an even integer in [4, 4096]\n");
    return fig_finish(&c.a, 1);
  }
  if (!(c.T > 0) || fabs(c.T / CHUNK - floor(c.T / CHUNK + 0.5)) > 1e-9 * c.T / CHUNK) {
    fprintf(stderr, PROG ": error: --T needs a positive multiple of %g tau\n", CHUNK);
    return fig_finish(&c.a, 1);
  }
  if (!(c.timeout >= 1 && c.timeout <= 1e6)) {
    fprintf(stderr, PROG ": error: --timeout needs seconds in [1, 1e6]\n");
    return fig_finish(&c.a, 1);
  }
  if (pspec ? select_point(&c, pspec) != 0 : select_grids(&c, glist) != 0)
    return fig_finish(&c.a, 1);
  if (build_points(&c) != 0) {
    fprintf(stderr, PROG ": error: no run selected\n");
    return fig_finish(&c.a, 1);
  }
  fprintf(stderr, PROG ": %d runs (%dx%d, %g tau each, timeout %g s), %d worker process%s\n",
          c.npts, c.n, c.n, c.T, c.timeout, c.procs, c.procs > 1 ? "es" : "");

  if (fig_fork_parts(c.procs, run_part_fn, &c, PROG) != 0) {
    if (c.procs > 1)
      fprintf(stderr, PROG ": error: a worker failed (finished runs are kept in %s/runs)\n",
              c.a.out);
    free(c.pts);
    return fig_finish(&c.a, 1);
  }
  st = write_outputs(&c);
  free(c.pts);
  return fig_finish(&c.a, st < 0 ? 1 : st);
}
