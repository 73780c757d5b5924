/* fig_internal.h: what the files of the figure support library
 * (fig_args.c, fig_tsv.c, fig_ensemble.c, fig_plot.c) share. Not part of
 * the programs' interface (figcommon.h). */
#ifndef FIG_INTERNAL_H
#define FIG_INTERNAL_H

#include <stddef.h>

#include "figcommon.h"

/** Longest path the plumbing builds. */
#define FIG_PATH_MAX 4096

/* DIR/FILE into buf without a doubled '/'; -1 (message) if too long. */
int fig__join_path(char *buf, size_t size, const char *dir, const char *file);
/* mkdir -p; 0 or -1 with a message naming the directory. */
int fig__mkdir_p(const char *dir);
/* FIG_SHARD=k/K (a job array without MPI, docs/figures.md): 0 and k = 0,
 * n = 1 when unset, 1 when set, -1 when malformed. */
int fig__shard_of(int *k, int *n);

#endif
