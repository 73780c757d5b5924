/* fig_args.c: arguments, output paths and the small helpers of the figure
 * programs (figcommon.h); MPI start and end when built with it. */
#include "fig_internal.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#ifdef FIG_HAVE_MPI
#include <mpi.h>
#endif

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

int fig__join_path(char *buf, size_t size, const char *dir, const char *file)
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

int fig__mkdir_p(const char *dir)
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
  if (fig__join_path(buf, size, a->out, file) != 0) return -1;
  if (!slash) return fig__mkdir_p(a->out);
  {
    char dir[FIG_PATH_MAX];
    size_t n = strlen(buf) - strlen(slash);
    if (n >= sizeof dir) {
      fprintf(stderr, "%s: error: path %s is too long\n", a->name, buf);
      return -1;
    }
    memcpy(dir, buf, n);
    dir[n] = '\0';
    return fig__mkdir_p(dir);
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
int fig__shard_of(int *k, int *n)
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
    int sk, sn, sh = fig__shard_of(&sk, &sn);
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
