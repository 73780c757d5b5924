/* fig_plot.c: gnuplot on the scripts of examples/plots (figcommon.h). */
#include "fig_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef FIG_PLOTS_DIR
#define FIG_PLOTS_DIR "examples/plots"
#endif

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
  if (fig__join_path(gp, sizeof gp, dir, file) != 0) return -1;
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
