/* fig_ensemble.c: ensembles of realizations of the figure programs
 * (figcommon.h), resumable from per-realization results on disk.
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
#include "fig_internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/wait.h>

#ifdef FIG_HAVE_MPI
#include <mpi.h>
#endif

/** Seconds between two progress lines (figcommon.h: at most one every 2 s). */
#define FIG_PROGRESS_INTERVAL 2.0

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
  return fig__join_path(buf, size, a->out, file);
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
  if (fig__join_path(runs, sizeof runs, a->out, "runs") != 0 || fig__mkdir_p(runs) != 0) failed = 1;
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
  fig__shard_of(&shard, &n_shards);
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

int fig_fork_parts(int n, int (*part)(void *ctx, int k, int n), void *ctx, const char *prog)
{
  pid_t *pid;
  int k, failed = 0;
  if (n <= 1) return part(ctx, 0, 1) == 0 ? 0 : -1;
  pid = calloc((size_t)n, sizeof *pid);
  if (!pid) {
    fprintf(stderr, "%s: error: out of memory for %d worker processes\n", prog, n);
    return -1;
  }
  fflush(stdout);
  fflush(stderr);
  for (k = 0; k < n; k++) {
    pid[k] = fork();
    if (pid[k] < 0) {
      fprintf(stderr, "%s: error: fork: %s\n", prog, strerror(errno));
      failed = 1;
      break;
    }
    if (pid[k] == 0) _exit(part(ctx, k, n) == 0 ? 0 : 1);
  }
  for (k = 0; k < n; k++) {
    int ws;
    if (pid[k] <= 0) continue;
    while (waitpid(pid[k], &ws, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(ws) || WEXITSTATUS(ws) != 0) failed = 1;
  }
  free(pid);
  return failed ? -1 : 0;
}

int fig_commit_file(FILE *f, const char *tmp, const char *path, const char *prog)
{
  int bad = fflush(f) != 0 || ferror(f);
  if (fclose(f) != 0) bad = 1;
  if (!bad && rename(tmp, path) != 0) bad = 1;
  if (bad) {
    fprintf(stderr, "%s: error: writing %s failed: %s\n", prog, path, strerror(errno));
    remove(tmp);
    return -1;
  }
  return 0;
}
