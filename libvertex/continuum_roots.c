/* Real roots of polynomials up to degree 4 (the steady-state equations of
 * the continuum models reduce to quartics, docs/continuum.md): each root
 * once, accurate to round-off, by safeguarded Newton-bisection on the
 * monotone brackets between the critical points. */
#include "continuum_internal.h"

#include <float.h>
#include <math.h>

/* Safeguarded Newton-bisection iterations on one monotone bracket
 * (bisection alone halves the bracket: 2100 halvings span the doubles). */
#define VX__POLY_MAX_ITER 2200
/* Polynomial evaluation error bound factor (Horner: ~2 n eps sum |c_i x^i|). */
#define VX__POLY_EVAL_ERR (16.0 * DBL_EPSILON)
/* A bracket narrower than this relative to its end points holds the root
 * to the last bits. */
#define VX__POLY_BRACKET_EPS (4.0 * DBL_EPSILON)

static double vx__poly_eval(const double *c, int n, double x, double *dp, double *err)
{
  double p = c[n], d = 0.0, e = fabs(c[n]);
  int i;
  for (i = n - 1; i >= 0; i--) {
    d = d * x + p;
    p = p * x + c[i];
    e = e * fabs(x) + fabs(c[i]);
  }
  if (dp) *dp = d;
  if (err) *err = VX__POLY_EVAL_ERR * (double)(n + 1) * e;
  return p;
}

/* The root in (lo, hi) of a polynomial monotone there with
 * sign(p(lo)) != sign(p(hi)): Newton steps kept inside the bracket,
 * bisection otherwise. */
static double vx__poly_bracketed(const double *c, int n, double lo, double hi, double plo)
{
  double x = 0.5 * (lo + hi);
  int it;
  for (it = 0; it < VX__POLY_MAX_ITER; it++) {
    double d, p = vx__poly_eval(c, n, x, &d, NULL), xn;
    if (p == 0.0) return x;
    if ((p < 0.0) == (plo < 0.0))
      lo = x;
    else
      hi = x;
    /* Newton from x; bisection when it leaves the bracket (or d = 0) */
    xn = (d != 0.0) ? x - p / d : 0.5 * (lo + hi);
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
    if (xn == x || hi - lo <= VX__POLY_BRACKET_EPS * fmax(fabs(lo), fabs(hi))) return xn;
    x = xn;
  }
  return x;
}

/* Real roots of sum_{i<=n} c[i] x^i, n <= 4, ascending, each multiple root
 * once. Returns the count, or -1 if the polynomial is identically zero.
 * Recursive: the roots lie one per monotone interval between the critical
 * points (the roots of p'), inside the Cauchy bound; a critical point where
 * |p| is within its evaluation error is a (double) root. */
int vx__poly_roots(const double *c_in, int n, double *roots)
{
  double c[5], d[4] = {0.0, 0.0, 0.0, 0.0}, crit[3], x[5], B = 0.0;
  int i, nc, nx = 0, count = 0;
  for (i = 0; i <= n; i++) c[i] = c_in[i];
  for (;;) {
    while (n > 0 && c[n] == 0.0) n--;
    if (n == 0) return c[0] == 0.0 ? -1 : 0;
    /* a leading coefficient below every other by more than the double
     * range carries only roots beyond it: drop it */
    for (i = 0, B = 0.0; i < n; i++) B = fmax(B, fabs(c[i] / c[n]));
    if (isfinite(B)) break;
    c[n] = 0.0;
  }
  if (n == 1) {
    roots[0] = -c[0] / c[1];
    return 1;
  }
  for (i = 0; i < n; i++) d[i] = (double)(i + 1) * c[i + 1];
  nc = vx__poly_roots(d, n - 1, crit);
  if (nc < 0) nc = 0; /* cannot happen: the leading coefficient of p' is n c[n] != 0 */
  B += 1.0; /* Cauchy bound: every root has |x| < B; so do the critical points (Gauss-Lucas) */
  x[nx++] = -B;
  for (i = 0; i < nc; i++) x[nx++] = crit[i];
  x[nx++] = B;
  {
    double p[5], e[5];
    int zero[5];
    for (i = 0; i < nx; i++) {
      p[i] = vx__poly_eval(c, n, x[i], NULL, &e[i]);
      zero[i] = (i > 0 && i < nx - 1) && fabs(p[i]) <= e[i];
    }
    for (i = 0; i < nx; i++) {
      if (zero[i]) {
        if (count == 0 || roots[count - 1] != x[i]) roots[count++] = x[i];
      }
      if (i + 1 < nx && !zero[i] && !zero[i + 1] && x[i + 1] > x[i] &&
          ((p[i] < 0.0) != (p[i + 1] < 0.0)))
        roots[count++] = vx__poly_bracketed(c, n, x[i], x[i + 1], p[i]);
    }
  }
  return count;
}

/* c = a * b for polynomials of degree na, nb (coefficients ascending). */
void vx__poly_mul(const double *a, int na, const double *b, int nb, double *c)
{
  int i, j;
  for (i = 0; i <= na + nb; i++) c[i] = 0.0;
  for (i = 0; i <= na; i++)
    for (j = 0; j <= nb; j++) c[i + j] += a[i] * b[j];
}
