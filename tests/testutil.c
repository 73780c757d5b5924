#include "testutil.h"

#include <stdarg.h>
#include <stdlib.h>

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
