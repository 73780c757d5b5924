/* fig_tsv.c: TSV files with a full header, written atomically (temporary
 * file + rename), and the rows of fit results (figcommon.h). */
#include "fig_internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---------------------------------------------------------------- TSV --- */

struct fig_tsv {
  FILE *f;
  char path[FIG_PATH_MAX];
  char tmp[FIG_PATH_MAX + 32];
};

fig_tsv *fig_tsv_open(const fig_args *a, const char *file, const char *description)
{
  fig_tsv *t;
  if (fig__mkdir_p(a->out) != 0) return NULL;
  t = calloc(1, sizeof *t);
  if (!t) {
    fprintf(stderr, "%s: error: out of memory opening %s\n", a->name, file);
    return NULL;
  }
  if (fig__join_path(t->path, sizeof t->path, a->out, file) != 0) {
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
