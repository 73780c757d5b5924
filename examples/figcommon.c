/* figcommon.c: the shared plumbing of the figure examples (figcommon.h).
 *
 * Threads: a pool of args.threads workers takes tasks from a
 * mutex-protected "next task" counter, one realization per thread.
 * Results: a finished task is written to OUT/runs/TAG-IIII.res as hex
 * floats (exact) behind a header line naming tag, seed, index, n_result and
 * the library version (results of another version are recomputed),
 * atomically (temporary file + rename); the next run reads and validates
 * it and skips the task (unless --fresh).
 * MPI (FIG_HAVE_MPI): task i runs on rank i % size; every rank fills only
 * its own rows and leaves the others at -0.0, the identity of IEEE
 * addition (x + -0.0 == x bitwise for every x, including -0.0), so the
 * MPI_Allreduce(MPI_SUM) that combines them is exact. */
#include "figcommon.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#ifdef FIG_HAVE_MPI
#include <mpi.h>
#endif

#ifndef FIG_PLOTS_DIR
#define FIG_PLOTS_DIR "examples/plots"
#endif

/** Seconds between two progress lines (figcommon.h: at most one every 2 s). */
#define FIG_PROGRESS_INTERVAL 2.0
/** Longest path the plumbing builds. */
#define FIG_PATH_MAX 4096

/* ------------------------------------------------------------ helpers --- */

double fig_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

const char *fig_scale_name(fig_scale s)
{
  switch (s) {
  case FIG_SMOKE: return "smoke";
  case FIG_QUICK: return "quick";
  case FIG_PAPER: return "paper";
  }
  return "unknown";
}

/* DIR/FILE into buf without a doubled '/'; -1 (message) if too long. */
static int join_path(char *buf, size_t size, const char *dir, const char *file)
{
  size_t n = strlen(dir);
  int r;
  while (n > 1 && dir[n - 1] == '/') n--;
  r = snprintf(buf, size, "%.*s/%s", (int)n, dir, file);
  if (r < 0 || (size_t)r >= size) {
    fprintf(stderr, "error: path %s/%s is too long\n", dir, file);
    return -1;
  }
  return 0;
}

/* mkdir -p; 0 or -1 with a message naming the directory. */
static int mkdir_p(const char *dir)
{
  char buf[FIG_PATH_MAX];
  size_t n = strlen(dir), i;
  struct stat sb;
  if (n == 0) return 0;
  if (n >= sizeof buf) {
    fprintf(stderr, "error: directory name %s is too long\n", dir);
    return -1;
  }
  memcpy(buf, dir, n + 1);
  for (i = 1; i <= n; i++) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    buf[i] = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
      fprintf(stderr, "error: cannot create directory %s: %s\n", buf, strerror(errno));
      return -1;
    }
    if (i < n) buf[i] = '/';
  }
  if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
    fprintf(stderr, "error: %s is not a directory\n", dir);
    return -1;
  }
  return 0;
}

int fig_out_path(const fig_args *a, const char *file, char *buf, size_t size)
{
  const char *slash = strrchr(file, '/');
  if (join_path(buf, size, a->out, file) != 0) return -1;
  if (!slash) return mkdir_p(a->out);
  {
    char dir[FIG_PATH_MAX];
    size_t n = strlen(buf) - strlen(slash);
    if (n >= sizeof dir) {
      fprintf(stderr, "%s: error: path %s is too long\n", a->name, buf);
      return -1;
    }
    memcpy(dir, buf, n);
    dir[n] = '\0';
    return mkdir_p(dir);
  }
}

void fig_mean_se(const double *x, int n, int stride, double *mean, double *se)
{
  double s = 0, ss = 0, m;
  int i, k = 0;
  for (i = 0; i < n; i++) {
    double v = x[(size_t)i * (size_t)stride];
    if (isnan(v)) continue;
    s += v;
    k++;
  }
  if (k == 0) {
    *mean = NAN;
    *se = NAN;
    return;
  }
  m = s / k;
  for (i = 0; i < n; i++) {
    double v = x[(size_t)i * (size_t)stride];
    if (isnan(v)) continue;
    ss += (v - m) * (v - m);
  }
  *mean = m;
  *se = k >= 2 ? sqrt(ss / (k - 1) / k) : NAN;
}

/* ----------------------------------------------------------- arguments --- */

static int online_cores(void)
{
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n >= 1 ? (int)(n > 1024 ? 1024 : n) : 1;
}

/* FIG_SHARD=k/K (a job array without MPI, docs/figures.md): this process
 * computes the tasks i with i % K == k of a sweep and takes the others
 * from OUT/runs; if some are not finished yet it exits (status 0) after
 * its own, since it cannot return complete results. Returns 0 and *k = 0, *n = 1 when unset, 1 when set, -1 when
 * malformed. */
static int shard_of(int *k, int *n)
{
  const char *s = getenv("FIG_SHARD");
  char *end;
  long a, b;
  *k = 0;
  *n = 1;
  if (!s || !*s) return 0;
  errno = 0;
  a = strtol(s, &end, 10);
  if (errno || end == s || *end != '/') return -1;
  s = end + 1;
  b = strtol(s, &end, 10);
  if (errno || end == s || *end != '\0' || b < 1 || b > 1000000 || a < 0 || a >= b) return -1;
  *k = (int)a;
  *n = (int)b;
  return 1;
}

static void usage(FILE *f, const fig_args *a, const char *summary, const int realizations[3],
                  const fig_option *extra, int n_extra)
{
  int i;
  fprintf(f, "usage: %s [options]\n%s\n\n", a->name, summary);
  fprintf(f, "common options:\n"
             "  --scale smoke|quick|paper  size of the run: smoke (seconds, CI), quick\n"
             "                             (minutes on 2 cores), paper (the paper's sizes);\n"
             "                             default quick\n"
             "  --out DIR                  output directory, created if missing (default\n"
             "                             figures); finished realizations go to DIR/runs/\n"
             "  --seed S                   seed of realization 0; realization i uses S+i\n"
             "                             (default 1)\n");
  fprintf(f, "  --realizations N           realizations per sweep (default %d smoke, %d quick,\n"
             "                             %d paper)\n",
          realizations[0], realizations[1], realizations[2]);
  fprintf(f, "  --threads N                worker threads, one realization each (default:\n"
             "                             online cores = %d; 1 per rank under MPI)\n"
             "  --fresh                    recompute realizations already finished on disk\n"
             "  --help                     print this text\n",
          online_cores());
  if (n_extra > 0) {
    fprintf(f, "options of %s:\n", a->name);
    for (i = 0; i < n_extra; i++) {
      int w = 25 - (int)strlen(extra[i].name) - 8;
      fprintf(f, "  --%s VALUE%*s  %s\n", extra[i].name, w > 0 ? w : 1, "", extra[i].help);
    }
  }
}

static int parse_long(const char *s, long lo, long hi, long *out)
{
  char *end;
  long v;
  errno = 0;
  v = strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return -1;
  *out = v;
  return 0;
}

int fig_parse(fig_args *a, int argc, char **argv, const char *name, const char *summary,
              const int realizations[3], const fig_option *extra, int n_extra)
{
  int i, j, explicit_n = 0, explicit_threads = 0, root, status = 0;
  size_t len = 0;
  memset(a, 0, sizeof *a);
  a->name = name;
  a->scale = FIG_QUICK;
  a->out = "figures";
  a->seed = 1;
  a->threads = online_cores();
  a->mpi_rank = 0;
  a->mpi_size = 1;
#ifdef FIG_HAVE_MPI
  {
    int inited = 0;
    MPI_Initialized(&inited);
    if (!inited && MPI_Init(&argc, &argv) != MPI_SUCCESS) {
      fprintf(stderr, "%s: error: MPI_Init failed\n", name);
      return -1;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &a->mpi_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &a->mpi_size);
  }
#endif
  root = a->mpi_rank == 0;
  for (i = 0; i < argc; i++) {
    int r = snprintf(a->command_line + len, sizeof a->command_line - len, "%s%s", i ? " " : "",
                     argv[i]);
    if (r < 0 || (size_t)r >= sizeof a->command_line - len) {
      /* Keep what fits and mark the cut. */
      strcpy(a->command_line + sizeof a->command_line - 4, "...");
      break;
    }
    len += (size_t)r;
  }
  for (i = 1; i < argc && status == 0; i++) {
    const char *opt = argv[i], *val = NULL;
    long v = 0;
    if (!strcmp(opt, "--help") || !strcmp(opt, "-h")) {
      status = 1;
      break;
    }
    if (!strcmp(opt, "--fresh")) {
      a->fresh = 1;
      continue;
    }
    if (strncmp(opt, "--", 2) != 0) {
      if (root) fprintf(stderr, "%s: error: unexpected argument '%s' (try --help)\n", name, opt);
      status = -1;
      break;
    }
    if (i + 1 >= argc) {
      if (root) fprintf(stderr, "%s: error: option %s needs a value (try --help)\n", name, opt);
      status = -1;
      break;
    }
    val = argv[++i];
    if (!strcmp(opt, "--scale")) {
      if (!strcmp(val, "smoke")) a->scale = FIG_SMOKE;
      else if (!strcmp(val, "quick")) a->scale = FIG_QUICK;
      else if (!strcmp(val, "paper")) a->scale = FIG_PAPER;
      else {
        if (root) fprintf(stderr, "%s: error: --scale must be smoke, quick or paper, not '%s'\n",
                          name, val);
        status = -1;
      }
    } else if (!strcmp(opt, "--out")) {
      if (val[0] == '\0') {
        if (root) fprintf(stderr, "%s: error: --out needs a directory name\n", name);
        status = -1;
      }
      {
        /* "figures/" and "figures" name the same directory: drop trailing
         * slashes (argv strings are writable) so paths print cleanly */
        char *o = argv[i];
        size_t n = strlen(o);
        while (n > 1 && o[n - 1] == '/') o[--n] = '\0';
      }
      a->out = val;
    } else if (!strcmp(opt, "--seed")) {
      char *end;
      unsigned long s;
      errno = 0;
      s = strtoul(val, &end, 10);
      if (errno != 0 || end == val || *end != '\0' || val[0] == '-') {
        if (root) fprintf(stderr, "%s: error: --seed needs a non-negative integer, not '%s'\n",
                          name, val);
        status = -1;
      }
      a->seed = s;
    } else if (!strcmp(opt, "--realizations")) {
      if (parse_long(val, 1, 1000000, &v) != 0) {
        if (root) fprintf(stderr, "%s: error: --realizations needs an integer in [1, 1e6], not '%s'\n",
                          name, val);
        status = -1;
      }
      a->realizations = (int)v;
      explicit_n = 1;
    } else if (!strcmp(opt, "--threads")) {
      if (parse_long(val, 1, 1024, &v) != 0) {
        if (root) fprintf(stderr, "%s: error: --threads needs an integer in [1, 1024], not '%s'\n",
                          name, val);
        status = -1;
      }
      a->threads = (int)v;
      explicit_threads = 1;
    } else {
      int found = 0;
      for (j = 0; j < n_extra; j++) {
        char *end;
        double d;
        if (strcmp(opt + 2, extra[j].name) != 0) continue;
        found = 1;
        errno = 0;
        d = strtod(val, &end);
        if (errno != 0 || end == val || *end != '\0' || !isfinite(d)) {
          if (root) fprintf(stderr, "%s: error: %s needs a finite number, not '%s'\n", name, opt, val);
          status = -1;
        } else {
          *extra[j].value = d;
        }
        break;
      }
      if (!found) {
        if (root) fprintf(stderr, "%s: error: unknown option %s (try --help)\n", name, opt);
        status = -1;
      }
    }
  }
  if (status == 0) {
    int sk, sn, sh = shard_of(&sk, &sn);
    if (sh < 0) {
      if (root) fprintf(stderr, "%s: error: FIG_SHARD='%s' must be k/K with 0 <= k < K\n", name,
                        getenv("FIG_SHARD"));
      status = -1;
    } else if (sh > 0 && a->mpi_size > 1) {
      if (root) fprintf(stderr, "%s: error: FIG_SHARD and MPI exclude each other (use one)\n", name);
      status = -1;
    }
  }
  if (!explicit_n) a->realizations = realizations[a->scale];
  /* Under MPI the usual layout is one rank per core. */
  if (!explicit_threads && a->mpi_size > 1) a->threads = 1;
  if (status == 1 && root) usage(stdout, a, summary, realizations, extra, n_extra);
#ifdef FIG_HAVE_MPI
  /* The caller may exit right away: finalise here (fig_finish checks). */
  if (status != 0) {
    int fin = 0;
    MPI_Finalized(&fin);
    if (!fin) MPI_Finalize();
  }
#endif
  return status;
}

int fig_is_root(const fig_args *a)
{
  return a->mpi_rank == 0;
}

int fig_finish(const fig_args *a, int status)
{
  (void)a;
#ifdef FIG_HAVE_MPI
  {
    int inited = 0, fin = 0;
    MPI_Initialized(&inited);
    MPI_Finalized(&fin);
    if (inited && !fin) {
      /* A rank that fails may be out of step with the collectives of the
       * others: abort the whole job rather than leave them waiting. */
      if (status != 0 && a->mpi_size > 1) MPI_Abort(MPI_COMM_WORLD, status);
      MPI_Finalize();
    }
  }
#endif
  return status;
}

/* ---------------------------------------------------------------- TSV --- */

struct fig_tsv {
  FILE *f;
  char path[FIG_PATH_MAX];
  char tmp[FIG_PATH_MAX + 32];
};

fig_tsv *fig_tsv_open(const fig_args *a, const char *file, const char *description)
{
  fig_tsv *t;
  if (mkdir_p(a->out) != 0) return NULL;
  t = calloc(1, sizeof *t);
  if (!t) {
    fprintf(stderr, "%s: error: out of memory opening %s\n", a->name, file);
    return NULL;
  }
  if (join_path(t->path, sizeof t->path, a->out, file) != 0) {
    free(t);
    return NULL;
  }
  snprintf(t->tmp, sizeof t->tmp, "%s.tmp%ld", t->path, (long)getpid());
  t->f = fopen(t->tmp, "w");
  if (!t->f) {
    fprintf(stderr, "%s: error: cannot open %s for writing: %s\n", a->name, t->tmp,
            strerror(errno));
    free(t);
    return NULL;
  }
  fprintf(t->f, "# libvertex %s %s: %s\n", vx_version(), a->name, description);
  fprintf(t->f, "# command: %s   scale: %s   seed: %lu   realizations: %d\n", a->command_line,
          fig_scale_name(a->scale), a->seed, a->realizations);
  return t;
}

FILE *fig_tsv_file(fig_tsv *t)
{
  /* A NULL table writes nowhere rather than crashing (the caller's
   * fig_tsv_close(NULL) then reports the failure). */
  return t ? t->f : NULL;
}

void fig_tsv_param(fig_tsv *t, const char *key, const char *fmt, ...)
{
  va_list ap;
  if (!t) return;
  fprintf(t->f, "# %s: ", key);
  va_start(ap, fmt);
  vfprintf(t->f, fmt, ap);
  va_end(ap);
  fputc('\n', t->f);
}

void fig_tsv_columns(fig_tsv *t, ...)
{
  va_list ap;
  const char *c;
  int first = 1;
  if (!t) return;
  va_start(ap, t);
  while ((c = va_arg(ap, const char *)) != NULL) {
    fprintf(t->f, "%s%s", first ? "" : "\t", c);
    first = 0;
  }
  va_end(ap);
  fputc('\n', t->f);
}

int fig_tsv_close(fig_tsv *t)
{
  int bad;
  if (!t) return -1;
  bad = fflush(t->f) != 0 || ferror(t->f);
  if (bad) fprintf(stderr, "error: writing %s failed: %s\n", t->tmp, strerror(errno));
  if (fclose(t->f) != 0 && !bad) {
    fprintf(stderr, "error: closing %s failed: %s\n", t->tmp, strerror(errno));
    bad = 1;
  }
  if (!bad && rename(t->tmp, t->path) != 0) {
    fprintf(stderr, "error: cannot rename %s to %s: %s\n", t->tmp, t->path, strerror(errno));
    bad = 1;
  }
  if (bad) remove(t->tmp);
  free(t);
  return bad ? -1 : 0;
}

void fig_fit_row(fig_tsv *t, const char *name, double value, double se, double paper,
                 double paper_se)
{
  /* a value that could not be fitted is missing: NA, as in every data row
   * (docs/figures.md); se, paper and paper_se are nan when unknown */
  if (t && isfinite(value))
    fprintf(t->f, "%s\t%.10g\t%.10g\t%.10g\t%.10g\n", name, value, se, paper, paper_se);
  else if (t)
    fprintf(t->f, "%s\tNA\t%.10g\t%.10g\t%.10g\n", name, se, paper, paper_se);
  printf("  %s = %.4g +- %.2g   (paper: ", name, value, se);
  if (isnan(paper)) printf("none)\n");
  else if (isnan(paper_se)) printf("%.4g)\n", paper);
  else printf("%.4g +- %.2g)\n", paper, paper_se);
}

/* ----------------------------------------------------------- ensembles --- */

/* v2 adds the library version: results of another version are recomputed
 * (a changed solver changes the trajectories, docs/figures.md) */
#define RES_MAGIC "# libvertex-fig-result v2"

typedef struct runner runner;

typedef struct {
  runner *r;
  int index;
  int running;
  double t, total;
} slot;

struct runner {
  const fig_args *a;
  const char *tag;
  int n_tasks, n_result;
  fig_task_fn fn;
  void *ctx;
  double *results;
  const int *todo; /* task indices this rank runs */
  int n_todo;
  pthread_mutex_t lock; /* guards everything below */
  int next;             /* next entry of todo to hand out */
  int done_here, failed, n_running;
  int n_finished_total; /* done on this rank, loaded included */
  int n_owned;
  slot *slots; /* one per worker */
  int n_slots;
  double start, last_print;
  int printed;
};

static int res_path(char *buf, size_t size, const fig_args *a, const char *tag, int i,
                    const char *suffix)
{
  char file[512];
  int r = snprintf(file, sizeof file, "runs/%s-%04d.%s", tag, i, suffix);
  if (r < 0 || (size_t)r >= sizeof file) {
    fprintf(stderr, "%s: error: sweep tag %s is too long\n", a->name, tag);
    return -1;
  }
  return join_path(buf, size, a->out, file);
}

/* Read OUT/runs/TAG-IIII.res into row. 1 loaded, 0 absent or stale (a note
 * says why when it exists), never fails hard: a bad file is recomputed. */
static int load_result(const fig_args *a, const char *tag, int i, unsigned long seed,
                       int n_result, double *row, int quiet)
{
  char path[FIG_PATH_MAX], line[512], ftag[256], fver[64];
  unsigned long fseed;
  int findex, fn, k, ok = 0;
  FILE *f;
  if (res_path(path, sizeof path, a, tag, i, "res") != 0) return 0;
  f = fopen(path, "r");
  if (!f) {
    if (errno != ENOENT && !quiet)
      fprintf(stderr, "%s: note: cannot read %s (%s): recomputing it\n", a->name, path,
              strerror(errno));
    return 0;
  }
  if (!fgets(line, sizeof line, f) || strncmp(line, RES_MAGIC " ", strlen(RES_MAGIC) + 1) != 0 ||
      sscanf(line + strlen(RES_MAGIC), " tag %255s seed %lu index %d n_result %d library %63s",
             ftag, &fseed, &findex, &fn, fver) != 5) {
    if (!quiet)
      fprintf(stderr,
              "%s: note: %s has no valid header line (or one of an older format, without the "
              "library version): recomputing it\n",
              a->name, path);
    goto out;
  }
  if (strcmp(fver, vx_version()) != 0) {
    if (!quiet)
      fprintf(stderr, "%s: note: %s was computed by libvertex %s, this is %s: recomputing it\n",
              a->name, path, fver, vx_version());
    goto out;
  }
  if (strcmp(ftag, tag) != 0 || findex != i || fn != n_result || fseed != seed) {
    if (!quiet) fprintf(stderr,
            "%s: note: %s holds tag %s, index %d, seed %lu, %d values; this run needs %s, %d, "
            "%lu, %d: recomputing it\n",
            a->name, path, ftag, findex, fseed, fn, tag, i, seed, n_result);
    goto out;
  }
  for (k = 0; k < n_result; k++) {
    char *end;
    if (!fgets(line, sizeof line, f)) break;
    row[k] = strtod(line, &end);
    if (end == line || (*end != '\n' && *end != '\0')) break;
  }
  if (k < n_result || !fgets(line, sizeof line, f) || strcmp(line, "# end\n") != 0) {
    if (!quiet) fprintf(stderr, "%s: note: %s is truncated or malformed at value %d: recomputing it\n",
            a->name, path, k);
    goto out;
  }
  ok = 1;
out:
  fclose(f);
  if (!ok)
    for (k = 0; k < n_result; k++) row[k] = NAN;
  return ok;
}

/* Write the result atomically; 0 or -1 with a message. */
static int save_result(const fig_args *a, const char *tag, int i, unsigned long seed,
                       int n_result, const double *row)
{
  char path[FIG_PATH_MAX], tmp[FIG_PATH_MAX + 32];
  FILE *f;
  int k, bad;
  if (res_path(path, sizeof path, a, tag, i, "res") != 0) return -1;
  snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
  f = fopen(tmp, "w");
  if (!f) {
    fprintf(stderr, "%s: error: cannot open %s for writing: %s\n", a->name, tmp, strerror(errno));
    return -1;
  }
  fprintf(f, RES_MAGIC " tag %s seed %lu index %d n_result %d library %s\n", tag, seed, i,
          n_result, vx_version());
  for (k = 0; k < n_result; k++) fprintf(f, "%a\n", row[k]);
  fprintf(f, "# end\n");
  bad = fflush(f) != 0 || ferror(f);
  if (bad) fprintf(stderr, "%s: error: writing %s failed: %s\n", a->name, tmp, strerror(errno));
  if (fclose(f) != 0 && !bad) {
    fprintf(stderr, "%s: error: closing %s failed: %s\n", a->name, tmp, strerror(errno));
    bad = 1;
  }
  if (!bad && rename(tmp, path) != 0) {
    fprintf(stderr, "%s: error: cannot rename %s to %s: %s\n", a->name, tmp, path,
            strerror(errno));
    bad = 1;
  }
  if (bad) remove(tmp);
  return bad ? -1 : 0;
}

static void format_duration(char *buf, size_t size, double s)
{
  if (!isfinite(s) || s < 0) snprintf(buf, size, "?");
  else if (s < 60) snprintf(buf, size, "%.0fs", s);
  else if (s < 3600) snprintf(buf, size, "%dm%02ds", (int)(s / 60), (int)fmod(s, 60));
  else snprintf(buf, size, "%dh%02dm", (int)(s / 3600), (int)fmod(s / 60, 60));
}

/* One progress line; caller holds the lock. */
static void print_progress(runner *r, double now, int final)
{
  char eta[32], rank[48] = "";
  double t = 0, total = 0, work = r->done_here;
  int k, n_with_t = 0;
  for (k = 0; k < r->n_slots; k++) {
    slot *s = &r->slots[k];
    if (!s->running || !(s->total > 0)) continue;
    t += s->t;
    total += s->total;
    work += fmin(1.0, fmax(0.0, s->t / s->total));
    n_with_t++;
  }
  if (r->a->mpi_size > 1) snprintf(rank, sizeof rank, " rank %d/%d", r->a->mpi_rank, r->a->mpi_size);
  if (final) {
    format_duration(eta, sizeof eta, now - r->start);
    fprintf(stderr, "%s [%s]%s: %d/%d done (%d loaded from disk), %s\n", r->a->name, r->tag, rank,
            r->n_finished_total, r->n_owned, r->n_finished_total - r->done_here, eta);
    return;
  }
  format_duration(eta, sizeof eta,
                  work > 0 ? (now - r->start) * (r->n_todo - work) / work : NAN);
  fprintf(stderr, "%s [%s]%s: %d/%d done, %d running", r->a->name, r->tag, rank,
          r->n_finished_total, r->n_owned, r->n_running);
  if (n_with_t > 0) fprintf(stderr, ", t %.3g/%.3g", t / n_with_t, total / n_with_t);
  fprintf(stderr, ", ETA %s\n", eta);
  r->printed = 1;
}

static void maybe_print(runner *r)
{
  double now = fig_now();
  if (now - r->last_print >= FIG_PROGRESS_INTERVAL) {
    r->last_print = now;
    print_progress(r, now, 0);
  }
}

void fig_task_progress(fig_task *task, double t, double total)
{
  slot *s = task->runner_private;
  runner *r;
  if (!s) return;
  r = s->r;
  pthread_mutex_lock(&r->lock);
  s->t = t;
  s->total = total;
  maybe_print(r);
  pthread_mutex_unlock(&r->lock);
}

static void *worker(void *arg)
{
  slot *s = arg;
  runner *r = s->r;
  char ckpt[FIG_PATH_MAX];
  for (;;) {
    fig_task task;
    int i, k, rc;
    pthread_mutex_lock(&r->lock);
    if (r->failed || r->next >= r->n_todo) {
      pthread_mutex_unlock(&r->lock);
      break;
    }
    i = r->todo[r->next++];
    s->index = i;
    s->running = 1;
    s->t = 0;
    s->total = 0;
    r->n_running++;
    pthread_mutex_unlock(&r->lock);

    task.index = i;
    task.seed = r->a->seed + (unsigned long)i;
    task.result = r->results + (size_t)i * (size_t)r->n_result;
    task.runner_private = s;
    for (k = 0; k < r->n_result; k++) task.result[k] = NAN;
    rc = res_path(ckpt, sizeof ckpt, r->a, r->tag, i, "ckpt");
    task.checkpoint = ckpt;
    if (rc == 0) {
      rc = r->fn(&task, r->a, r->ctx);
      if (rc != 0)
        fprintf(stderr, "%s: error: realization %d (seed %lu) of %s failed\n", r->a->name, i,
                task.seed, r->tag);
    }
    if (rc == 0) rc = save_result(r->a, r->tag, i, task.seed, r->n_result, task.result);
    if (rc == 0 && remove(ckpt) != 0 && errno != ENOENT)
      fprintf(stderr, "%s: note: cannot remove checkpoint %s: %s\n", r->a->name, ckpt,
              strerror(errno));

    pthread_mutex_lock(&r->lock);
    s->running = 0;
    r->n_running--;
    if (rc != 0) r->failed++;
    else {
      r->done_here++;
      r->n_finished_total++;
    }
    maybe_print(r);
    pthread_mutex_unlock(&r->lock);
  }
  return NULL;
}

static int valid_tag(const char *tag)
{
  const char *c;
  /* 200: the result header holds the tag in a 255-character field */
  if (!tag || !*tag || strlen(tag) > 200) return 0;
  for (c = tag; *c; c++)
    if (!isalnum((unsigned char)*c) && *c != '-' && *c != '_' && *c != '.' && *c != '+') return 0;
  return 1;
}

int fig_ensemble_finished(const fig_args *a, const char *tag, int n_tasks, int n_result)
{
  double *row;
  int i, ok = 1;
  if (a->fresh || !valid_tag(tag) || n_tasks < 0 || n_result < 0) return 0;
  row = malloc((size_t)(n_result > 0 ? n_result : 1) * sizeof *row);
  if (!row) return 0;
  for (i = a->mpi_rank; i < n_tasks && ok; i += a->mpi_size)
    ok = load_result(a, tag, i, a->seed + (unsigned long)i, n_result, row, 1);
  free(row);
  return ok;
}

int fig_run_ensemble(const fig_args *a, const char *tag, int n_tasks, int n_result,
                     fig_task_fn fn, void *ctx, double *results)
{
  runner r;
  pthread_t *threads = NULL;
  int *todo = NULL, i, k, n_threads, started = 0, failed, shard, n_shards, n_other = 0;
  int n_other_done = 0;
  char runs[FIG_PATH_MAX];
  size_t n_all = (size_t)n_tasks * (size_t)n_result;
  if (!valid_tag(tag)) {
    fprintf(stderr, "%s: error: sweep tag '%s' must have 1 to 200 characters from [A-Za-z0-9._+-]\n",
            a->name, tag ? tag : "(null)");
    return -1;
  }
  if (n_tasks < 0 || n_result < 0 || !fn || (n_all > 0 && !results)) {
    fprintf(stderr, "%s: error: fig_run_ensemble(%s): bad arguments\n", a->name, tag);
    return -1;
  }
  memset(&r, 0, sizeof r);
  failed = 0;
  if (join_path(runs, sizeof runs, a->out, "runs") != 0 || mkdir_p(runs) != 0) failed = 1;
  if (!failed && n_tasks > 0) {
    todo = malloc((size_t)n_tasks * sizeof *todo);
    if (!todo) {
      fprintf(stderr, "%s: error: out of memory for %d tasks\n", a->name, n_tasks);
      failed = 1;
    }
  }
  r.a = a;
  r.tag = tag;
  r.n_tasks = n_tasks;
  r.n_result = n_result;
  r.fn = fn;
  r.ctx = ctx;
  r.results = results;
  r.todo = todo;
  r.start = r.last_print = fig_now();
  shard_of(&shard, &n_shards);
  /* Rows of other ranks stay -0.0 (exact identity of the sum below). A
   * FIG_SHARD run computes its own tasks and takes the others' from disk
   * when they are finished (NaN otherwise). */
  for (i = 0; i < n_tasks; i++) {
    double *row = results + (size_t)i * (size_t)n_result;
    int mine = n_shards > 1 ? i % n_shards == shard : i % a->mpi_size == a->mpi_rank;
    for (k = 0; k < n_result; k++) row[k] = mine || n_shards > 1 ? NAN : -0.0;
    if (!mine && n_shards > 1 && !failed) {
      n_other++;
      n_other_done += load_result(a, tag, i, a->seed + (unsigned long)i, n_result, row, 1);
    }
    if (!mine || failed) continue;
    r.n_owned++;
    if (!a->fresh && load_result(a, tag, i, a->seed + (unsigned long)i, n_result, row, 0)) {
      r.n_finished_total++;
      continue;
    }
    todo[r.n_todo++] = i;
  }
  if (!failed && r.n_todo > 0) {
    n_threads = a->threads < r.n_todo ? a->threads : r.n_todo;
    if (n_threads < 1) n_threads = 1;
    r.slots = calloc((size_t)n_threads, sizeof *r.slots);
    threads = malloc((size_t)n_threads * sizeof *threads);
    if (!r.slots || !threads || pthread_mutex_init(&r.lock, NULL) != 0) {
      fprintf(stderr, "%s: error: cannot set up %d worker threads\n", a->name, n_threads);
      failed = 1;
    } else {
      r.n_slots = n_threads;
      for (k = 0; k < n_threads; k++) r.slots[k].r = &r;
      /* Worker 0 is the calling thread; a thread that cannot be created
       * only means fewer workers. */
      for (k = 1; k < n_threads; k++) {
        int e = pthread_create(&threads[k], NULL, worker, &r.slots[k]);
        if (e != 0) {
          fprintf(stderr, "%s: note: only %d of %d threads started (%s)\n", a->name, k,
                  n_threads, strerror(e));
          break;
        }
        started = k;
      }
      worker(&r.slots[0]);
      for (k = 1; k <= started; k++) pthread_join(threads[k], NULL);
      if (r.failed) failed = 1;
      if (r.printed || r.n_finished_total > r.done_here ||
          fig_now() - r.start >= FIG_PROGRESS_INTERVAL)
        print_progress(&r, fig_now(), 1);
      pthread_mutex_destroy(&r.lock);
    }
  }
  if (!failed && n_shards > 1 && n_other_done < n_other) {
    /* Results of other shards are missing: nothing valid to return. */
    fprintf(stderr, "%s [%s]: shard %d/%d done: its %d realizations are in %s; %d of the other "
            "shards' %d are not finished yet, so this run stops here (exit status 0); run again "
            "when they are\n", a->name, tag, shard, n_shards, r.n_owned, runs,
            n_other - n_other_done, n_other);
    free(threads);
    free(r.slots);
    free(todo);
    fflush(stdout);
    exit(0);
  }
  if (!failed && r.n_todo == 0 && r.n_owned > 0)
    fprintf(stderr, "%s [%s]%s: all %d realizations loaded from disk (%s; --fresh recomputes)\n",
            a->name, tag, a->mpi_size > 1 ? " (this rank)" : "", r.n_owned, runs);
  free(threads);
  free(r.slots);
  free(todo);
#ifdef FIG_HAVE_MPI
  if (a->mpi_size > 1) {
    int any = 0;
    MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    failed = any;
    if (!failed && n_all > 0) {
      /* MPI counts are int: combine in chunks. */
      size_t off = 0, chunk = (size_t)1 << 28;
      while (off < n_all) {
        int cnt = (int)(n_all - off < chunk ? n_all - off : chunk);
        if (MPI_Allreduce(MPI_IN_PLACE, results + off, cnt, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD) !=
            MPI_SUCCESS) {
          fprintf(stderr, "%s: error: MPI_Allreduce of the %s results failed\n", a->name, tag);
          failed = 1;
          break;
        }
        off += (size_t)cnt;
      }
    }
  }
#else
  (void)n_all;
#endif
  if (failed)
    fprintf(stderr, "%s: error: sweep %s did not finish (finished realizations are kept in %s)\n",
            a->name, tag, runs);
  return failed ? -1 : 0;
}

/* ------------------------------------------------------------ gnuplot --- */

/* Is PROG an executable in $PATH? */
static int in_path(const char *prog)
{
  const char *p = getenv("PATH");
  char buf[FIG_PATH_MAX];
  if (!p) p = "/usr/bin:/bin";
  while (*p) {
    const char *e = strchr(p, ':');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    int r = snprintf(buf, sizeof buf, "%.*s/%s", (int)n, n ? p : ".", prog);
    if (n == 0) r = snprintf(buf, sizeof buf, "./%s", prog);
    if (r > 0 && (size_t)r < sizeof buf && access(buf, X_OK) == 0) return 1;
    if (!e) break;
    p = e + 1;
  }
  return 0;
}

int fig_plot(const fig_args *a, const char *script)
{
  char gp[FIG_PATH_MAX], expr[FIG_PATH_MAX * 2 + 16], file[512];
  const char *dir = getenv("FIG_PLOTS_DIR"), *c;
  size_t n = 0, len;
  pid_t pid;
  int wst;
  if (!fig_is_root(a)) return 0;
  if (!dir || !*dir) dir = FIG_PLOTS_DIR;
  snprintf(file, sizeof file, "%s.gp", script);
  if (join_path(gp, sizeof gp, dir, file) != 0) return -1;
  if (access(gp, R_OK) != 0) {
    fprintf(stderr, "%s: error: gnuplot script %s: %s\n", a->name, gp, strerror(errno));
    return -1;
  }
  if (!in_path("gnuplot")) {
    fprintf(stderr,
            "%s: note: gnuplot is not installed, no PNG drawn (the data are in %s; install "
            "gnuplot-nox and run: gnuplot -e \"dir='%s'\" %s)\n",
            a->name, a->out, a->out, gp);
    return 0;
  }
  /* dir='OUT' as a gnuplot string: a quote inside doubles ('' is ').
   * No shell is involved (fork/exec), so nothing else needs quoting. */
  len = strlen(a->out);
  while (len > 1 && a->out[len - 1] == '/') len--;
  n = (size_t)snprintf(expr, sizeof expr, "dir='");
  for (c = a->out; c < a->out + len && n + 4 < sizeof expr; c++) {
    if (*c == '\'') expr[n++] = '\'';
    expr[n++] = *c;
  }
  if (n + 2 >= sizeof expr) {
    fprintf(stderr, "%s: error: output directory name too long for gnuplot\n", a->name);
    return -1;
  }
  expr[n++] = '\'';
  expr[n] = '\0';
  fflush(stdout);
  fflush(stderr);
  pid = fork();
  if (pid < 0) {
    fprintf(stderr, "%s: error: cannot start gnuplot: fork: %s\n", a->name, strerror(errno));
    return -1;
  }
  if (pid == 0) {
    char *argv[5];
    argv[0] = (char *)"gnuplot";
    argv[1] = (char *)"-e";
    argv[2] = expr;
    argv[3] = gp;
    argv[4] = NULL;
    execvp("gnuplot", argv);
    fprintf(stderr, "%s: error: cannot run gnuplot: %s\n", a->name, strerror(errno));
    _exit(127);
  }
  while (waitpid(pid, &wst, 0) < 0) {
    if (errno != EINTR) {
      fprintf(stderr, "%s: error: waiting for gnuplot: %s\n", a->name, strerror(errno));
      return -1;
    }
  }
  if (!WIFEXITED(wst) || WEXITSTATUS(wst) != 0) {
    if (WIFEXITED(wst))
      fprintf(stderr, "%s: error: gnuplot %s failed with exit status %d\n", a->name, gp,
              WEXITSTATUS(wst));
    else
      fprintf(stderr, "%s: error: gnuplot %s was killed by signal %d\n", a->name, gp,
              WTERMSIG(wst));
    return -1;
  }
  return 0;
}
