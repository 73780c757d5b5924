#include "testutil.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int vxt_failures = 0;
int vxt_checks = 0;

void vxt_check(int ok, const char *file, int line, const char *fmt, ...)
{
  va_list ap;
  vxt_checks++;
  if (!ok) vxt_failures++;
  printf("%s %s:%d: ", ok ? "ok  " : "FAIL", file, line);
  va_start(ap, fmt);
  vprintf(fmt, ap);
  va_end(ap);
  printf("\n");
}

void vxt_near(double a, double b, double tol, const char *file, int line, const char *what)
{
  double d = fabs(a - b);
  int ok = (d <= tol) && !isnan(a) && !isnan(b);
  vxt_check(ok, file, line, "%s: %.17g vs %.17g (|diff| %.3g, tol %.3g)", what, a, b, d, tol);
}

void vxt_status(vx_status st, vx_status expected, const char *file, int line, const char *what)
{
  vxt_check(st == expected, file, line, "%s: status %d (%s) expected %d [%s]", what, (int)st,
            vx_status_string(st), (int)expected, st == VX_OK ? "" : vx_last_error());
}

int vxt_finish(const char *suite)
{
  printf("%s: %d passed, %d failed\n", suite, vxt_checks - vxt_failures, vxt_failures);
  return vxt_failures ? 1 : 0;
}

char *vxt_slurp(const char *path, size_t *n)
{
  FILE *f = fopen(path, "rb");
  char *b = NULL;
  long len;
  *n = 0;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (len = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
    b = malloc((size_t)len + 1);
    if (b && fread(b, 1, (size_t)len, f) != (size_t)len) {
      free(b);
      b = NULL;
    }
    if (b) {
      b[len] = 0;
      *n = (size_t)len;
    }
  }
  fclose(f);
  return b;
}

int vxt_same_file(const char *a, const char *b)
{
  size_t na, nb;
  char *x = vxt_slurp(a, &na), *y = vxt_slurp(b, &nb);
  int same = x && y && na == nb && memcmp(x, y, na) == 0;
  free(x);
  free(y);
  return same;
}

double vxt_distance(const vx_network *a, const vx_network *b)
{
  size_t n = vx_network_vertex_count(a), v;
  double *xa, *xb, mx = 0, my = 0, dmax = 0, inv[4], det;
  vx_tensor h;
  if (n != vx_network_vertex_count(b)) return NAN;
  xa = malloc(2 * (n + 1) * sizeof(double));
  xb = malloc(2 * (n + 1) * sizeof(double));
  if (!xa || !xb) {
    free(xa);
    free(xb);
    return NAN;
  }
  vx_network_get_positions(a, xa);
  vx_network_get_positions(b, xb);
  vx_network_box_matrix(a, &h);
  det = h.xx * h.yy - h.xy * h.yx;
  inv[0] = h.yy / det;
  inv[1] = -h.xy / det;
  inv[2] = -h.yx / det;
  inv[3] = h.xx / det;
  for (v = 0; v < n; v++) {
    double dx = xb[2 * v] - xa[2 * v], dy = xb[2 * v + 1] - xa[2 * v + 1];
    double f0 = round(inv[0] * dx + inv[1] * dy), f1 = round(inv[2] * dx + inv[3] * dy);
    dx -= h.xx * f0 + h.xy * f1;
    dy -= h.yx * f0 + h.yy * f1;
    xa[2 * v] = dx;
    xa[2 * v + 1] = dy;
    mx += dx;
    my += dy;
  }
  mx /= (double)(n ? n : 1);
  my /= (double)(n ? n : 1);
  for (v = 0; v < n; v++) {
    double e = hypot(xa[2 * v] - mx, xa[2 * v + 1] - my);
    if (e > dmax) dmax = e;
  }
  free(xa);
  free(xb);
  return dmax;
}

double vxt_uniform(vxt_rng *r)
{
  /* splitmix64 */
  unsigned long long z = (r->s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

double vxt_normal(vxt_rng *r)
{
  double u1 = vxt_uniform(r), u2 = vxt_uniform(r);
  if (u1 < 1e-300) u1 = 1e-300;
  return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

/* The registered name of a case: its function name without "test_". */
static const char *vxt_case_name(const vxt_case *c)
{
  return strncmp(c->name, "test_", 5) == 0 ? c->name + 5 : c->name;
}

/* 1 if NAME is a prefix of the name of case c. */
static int vxt_selects(const char *name, const vxt_case *c)
{
  return strncmp(vxt_case_name(c), name, strlen(name)) == 0;
}

static void vxt_usage(FILE *f, const char *prog, const vxt_case *cases, size_t n)
{
  size_t i;
  fprintf(f, "usage: %s [-l] [-s NAME]...\n"
             "  (no option)  run every case\n"
             "  -l           list the cases\n"
             "  -s NAME      run the case NAME (exact name), else the cases whose names start\n"
             "               with NAME\n"
             "cases:",
          prog);
  for (i = 0; i < n; i++) fprintf(f, " %s", vxt_case_name(&cases[i]));
  fprintf(f, "\n");
}

int vxt_main(int argc, char **argv, const char *suite, const vxt_case *cases, size_t n)
{
  const char *prog = argc > 0 ? argv[0] : suite;
  unsigned char *run = calloc(n ? n : 1, 1);
  size_t i;
  int k, selected = 0, rc;
  if (!run) {
    fprintf(stderr, "%s: out of memory\n", prog);
    return 2;
  }
  for (k = 1; k < argc; k++) {
    if (!strcmp(argv[k], "-l")) {
      for (i = 0; i < n; i++) printf("%s\n", vxt_case_name(&cases[i]));
      free(run);
      return 0;
    }
    if (!strcmp(argv[k], "-s") && k + 1 < argc) {
      const char *name = argv[++k];
      int any = 0;
      for (i = 0; i < n; i++) /* an exact name selects that case alone */
        if (!strcmp(vxt_case_name(&cases[i]), name)) run[i] = 1, any = 1;
      for (i = 0; i < n && !any; i++)
        if (vxt_selects(name, &cases[i])) run[i] = 1, any = 1;
      if (!any) {
        fprintf(stderr, "%s: no case named %s\n", prog, name);
        vxt_usage(stderr, prog, cases, n);
        free(run);
        return 2;
      }
      selected = 1;
      continue;
    }
    vxt_usage(strcmp(argv[k], "-h") && strcmp(argv[k], "--help") ? stderr : stdout, prog, cases,
              n);
    free(run);
    return strcmp(argv[k], "-h") && strcmp(argv[k], "--help") ? 2 : 0;
  }
  for (i = 0; i < n; i++) {
    if (selected && !run[i]) continue;
    printf("== %s: %s\n", suite, vxt_case_name(&cases[i]));
    fflush(stdout);
    cases[i].fn();
  }
  free(run);
  rc = vxt_finish(suite);
  return rc;
}
