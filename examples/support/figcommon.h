/* figcommon.h: the shared plumbing of the figure examples (examples/fig*.c).
 *
 * Not part of the library API: argument handling, TSV output with a full
 * header, ensembles of realizations in threads (and MPI ranks when built
 * with -Dmpi=enabled), per-realization results on disk so an interrupted
 * sweep resumes without redoing finished work, a progress line on stderr,
 * and gnuplot.
 *
 * Conventions every figure program follows:
 *  - realization i of a sweep uses seed (args.seed + i);
 *  - every output goes under args.out (created if missing);
 *  - files are written atomically (temporary file + rename);
 *  - exit status 0 on success, 1 on error (message on stderr), and the
 *    program says which call failed with vx_last_error().
 */
#ifndef FIGCOMMON_H
#define FIGCOMMON_H

#include <stdio.h>

#include "vertex.h"

/** Scale of a run: smoke (CI, seconds), quick (README main job, minutes),
 *  paper (the paper's sizes and ensemble). */
typedef enum { FIG_SMOKE = 0, FIG_QUICK = 1, FIG_PAPER = 2 } fig_scale;

/** Extra numeric option of one program: `--name value`. */
typedef struct {
  const char *name;  /**< without the leading dashes, e.g. "rate" */
  const char *help;  /**< one line, with units and default */
  double *value;     /**< in: default, out: parsed value */
} fig_option;

/** The common arguments. */
typedef struct {
  const char *name;          /**< program name, e.g. "fig3" (file prefix) */
  fig_scale scale;           /**< --scale smoke|quick|paper (default quick) */
  const char *out;           /**< --out DIR (default "figures") */
  unsigned long seed;        /**< --seed S (default 1) */
  int realizations;          /**< --realizations N (default: per scale) */
  int threads;               /**< --threads N (default: online cores) */
  int fresh;                 /**< --fresh: ignore finished realizations on disk */
  int mpi_rank, mpi_size;    /**< 0, 1 without MPI */
  char command_line[1024];   /**< the command as run, for TSV headers */
} fig_args;

/** Parse argv. `realizations[3]` = default realization count at smoke,
 *  quick and paper scale. `extra` (may be NULL, n_extra entries) are the
 *  program's own options. `summary` is the one-line description printed by
 *  --help. Returns 0 to run, 1 when --help was handled (exit 0), -1 on a
 *  bad argument (message printed, exit 1). Initialises MPI when built with
 *  it (fig_finish finalises; when fig_parse returns nonzero MPI is already
 *  finalised and fig_finish does nothing more). Under MPI with more than
 *  one rank the default of --threads is 1 (one rank per core). */
int fig_parse(fig_args *a, int argc, char **argv, const char *name, const char *summary,
              const int realizations[3], const fig_option *extra, int n_extra);

/** 1 on the rank that writes outputs (always 1 without MPI). */
int fig_is_root(const fig_args *a);

/** Shut down (MPI_Finalize when built with MPI). Returns `status`. */
int fig_finish(const fig_args *a, int status);

/** Name of the scale ("smoke", "quick", "paper"). */
const char *fig_scale_name(fig_scale s);

/* ---------------------------------------------------------------- TSV --- */

typedef struct fig_tsv fig_tsv;

/** Open OUT/FILE for writing (atomically: OUT/FILE.tmp, renamed by
 *  fig_tsv_close). Writes the header lines
 *    # libvertex VERSION NAME: DESCRIPTION
 *    # command: ...   scale: ...   seed: ...   realizations: ...
 *  Returns NULL with a message on stderr on failure. */
fig_tsv *fig_tsv_open(const fig_args *a, const char *file, const char *description);

/** The stream, for extra `# key: value` lines and data rows. */
FILE *fig_tsv_file(fig_tsv *t);

/** Write `# key: value` (printf-style value). */
void fig_tsv_param(fig_tsv *t, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
  __attribute__((format(printf, 3, 4)))
#endif
  ;

/** Write the column line: the NULL-terminated list of column names, each
 *  with its unit in brackets, e.g. "t[tau]", "Q_xx[1]", "Sigma_xx[K A0]";
 *  the line starts without '#', tab-separated (gnuplot reads it with
 *  `set key autotitle columnhead`). */
void fig_tsv_columns(fig_tsv *t, ...);

/** Flush, check for write errors, rename into place, free. Returns 0 on
 *  success, -1 (message on stderr) otherwise. Accepts NULL (returns -1). */
int fig_tsv_close(fig_tsv *t);

/** One fit-result row `name value se paper_value paper_se` (NAN where
 *  unknown; a non-finite value, i.e. a failed fit, is written as NA, the
 *  missing-value marker of the data rows) into a fit TSV whose columns are
 *  parameter, value, se, paper, paper_se; also prints it to stdout as
 *  "  name = value +- se   (paper: ...)". */
void fig_fit_row(fig_tsv *t, const char *name, double value, double se, double paper,
                 double paper_se);

/* ----------------------------------------------------------- ensembles --- */

/** What a running task sees. */
typedef struct {
  int index;                 /**< realization index i */
  unsigned long seed;        /**< args.seed + i */
  const char *checkpoint;    /**< path the task may use with vx_protocol_save/
                                  load for mid-run checkpoints (may not exist);
                                  removed by the runner when the task is done */
  double *result;            /**< n_result doubles to fill (NAN-initialised) */
  void *runner_private;      /**< for fig_task_progress */
} fig_task;

/** One realization. Return 0 on success, nonzero on failure (print why
 *  to stderr, with vx_last_error()). Must be thread-safe: use only `ctx`
 *  read-only and the task's own objects. */
typedef int (*fig_task_fn)(fig_task *task, const fig_args *a, void *ctx);

/** Report progress of a task in simulated time (t of total, any unit);
 *  the runner prints at most one line every 2 s to stderr:
 *  "fig3 [tag]: 3/16 done, 2 running, t 12.5/56, ETA 2m10s". Thread-safe. */
void fig_task_progress(fig_task *task, double t, double total);

/** Run tasks 0..n_tasks-1 of one sweep named `tag` (file-name safe, and it
 *  must identify the sweep completely: program family, scale and every
 *  parameter, e.g. "pureshear-quick-v0.20"; programs that share a sweep,
 *  like fig3/fig4/fig6, reuse its results by using the same tag). Each task
 *  writes n_result doubles. Finished tasks are stored in
 *  OUT/runs/TAG-IIII.res (exact, hex floats, with the tag, seed and
 *  n_result, which are checked when read back) and skipped when a program
 *  runs again (unless --fresh); mid-task checkpoints live in
 *  OUT/runs/TAG-IIII.ckpt. Tasks run in args.threads threads, and with MPI
 *  task i runs on rank i % size; on return every rank holds all results in
 *  `results` (n_tasks * n_result, row-major by task), bitwise the same as a
 *  serial run. Returns 0 when every task succeeded.
 *  Job arrays without MPI: with the environment variable FIG_SHARD=k/K
 *  the process computes only the tasks i with i % K == k and loads the
 *  others from OUT/runs; when some of those are not finished yet it exits
 *  with status 0 after its own tasks (it never returns incomplete results),
 *  so the next run, or the last shard to finish, carries on from there
 *  (docs/figures.md). */
int fig_run_ensemble(const fig_args *a, const char *tag, int n_tasks, int n_result,
                     fig_task_fn fn, void *ctx, double *results);

/** 1 if fig_run_ensemble(a, tag, n_tasks, n_result, ...) would find every
 *  task of this rank finished on disk (and --fresh is not set), else 0.
 *  For work shared by all tasks of a sweep (a preparation run) that can
 *  be skipped when nothing is left to compute. Prints nothing. */
int fig_ensemble_finished(const fig_args *a, const char *tag, int n_tasks, int n_result);

/* ------------------------------------------------------------ helpers --- */

/** Mean and standard error of the mean of x[0], x[stride], ... (n values,
 *  NaNs skipped; se = NAN when fewer than 2 values). */
void fig_mean_se(const double *x, int n, int stride, double *mean, double *se);

/** Run gnuplot on examples/plots/SCRIPT.gp with `-e "dir='OUT'"` (the
 *  script reads its TSVs from dir and writes dir/PNG). When gnuplot is not
 *  installed print a note and return 0; return -1 if gnuplot failed.
 *  The scripts are looked up in the source tree's examples/plots (compiled
 *  in) or in $FIG_PLOTS_DIR when set. Does nothing on MPI ranks other
 *  than the root. */
int fig_plot(const fig_args *a, const char *script);

/** OUT/FILE into buf (size bytes), creating OUT and the directories of
 *  FILE's path (e.g. "runs/x.ckpt" creates OUT/runs). Returns 0, or -1
 *  with a message on stderr naming the directory and the errno text. */
int fig_out_path(const fig_args *a, const char *file, char *buf, size_t size);

/** Wall-clock seconds (monotonic). */
double fig_now(void);

/* Flushes and closes f, written as the temporary file tmp, and renames it
 * to path, so that a reader of path sees the old file or the whole new
 * one. 0, or -1 with a message prefixed by prog (tmp removed). */
int fig_commit_file(FILE *f, const char *tmp, const char *path, const char *prog);

/* Runs part(ctx, k, n) in n forked processes, k = 0..n-1 (n <= 1: in this
 * process), and waits for them. 0 if every part returned 0; -1 otherwise
 * (a fork error is printed with the program name prog). */
int fig_fork_parts(int n, int (*part)(void *ctx, int k, int n), void *ctx, const char *prog);

#endif
