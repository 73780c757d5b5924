/* The single triangle of the triangle method (docs/triangles.md section 3):
 * its shape S = e^s exp(q~) R(theta), the functions c(q) of the
 * corotational term, and the area-weighted mean elongation Q of a patch
 * (section 3.4). */
#include "shape.h"
#include "triangles_internal.h"

#include <math.h>

/* S = E C^-1 with the unit-area equilateral reference C of docs/triangles.md section 3.1
 * (side 2/3^{1/4}, corners at the origin, upper-left, lower-left), in
 * TissueMiner's component form (ShearFunctions.R::calcStateProps);
 * S = e^s exp(q~) R(theta) decomposed by the conformal split of
 * docs/triangles.md section 3.3: theta = atan2(b, a), |q~| = atanh(|B|/|A|),
 * 2 phi = theta + atan2(d, c). A clockwise (inverted) triangle has no such
 * decomposition (pitfall 10.1); it gets the elongation of its mirror image
 * mirrored back (the mirror convention above); a degenerate one (area 0)
 * gets 0. */
void vx__tri_shape(const double *e, int want_theta, vx__shape_t *out)
{
  const double k = 0.37991784282579627; /* 1 / (2 3^{1/4}) */
  const double k3 = 0.6580370064762462; /* sqrt(3) / (2 3^{1/4}) */
  double sxx = -k * (e[0] + e[2]), sxy = k3 * (e[0] - e[2]);
  double syx = -k * (e[1] + e[3]), syy = k3 * (e[1] - e[3]);
  double a = 0.5 * (sxx + syy), b = 0.5 * (syx - sxy);
  double c = 0.5 * (sxx - syy), d = 0.5 * (sxy + syx);
  double na2, nb, na, f, ar, my = 1;
  out->area = 0.5 * (e[0] * e[3] - e[1] * e[2]);
  out->theta = 0;
  out->q[0] = out->q[1] = out->qn = 0;
  if (!(out->area != 0) || !isfinite(out->area)) return;
  ar = out->area;
  if (ar < 0) {
    /* inverted: the elongation of the mirror image, mirrored back */
    vx__tri_mirror(&a, &b, &c, &d);
    ar = -ar;
    my = -1;
  }
  na2 = a * a + b * b;
  if (want_theta) out->theta = atan2(b, a);
  na = sqrt(na2);
  nb = sqrt(c * c + d * d);
  if (nb < VX_TRI_SMALL_ANISOTROPY * na) {
    f = 1.0 / na2;
    out->qn = nb / na;
  } else {
    /* |q~| = 1/2 ln[(|A|+|B|)/(|A|-|B|)] with |A|^2 - |B|^2 = det S = area
     * taken from the cross product, accurate for slivers (pitfall 10.2) */
    out->qn = 0.5 * log((na + nb) * (na + nb) / ar);
    f = out->qn / (na * nb);
  }
  /* (cos 2phi, sin 2phi) = (a c - b d, a d + b c) / (|A| |B|) */
  out->q[0] = f * (a * c - b * d);
  out->q[1] = my * f * (a * d + b * c);
}

/* c(q) = tanh(2q)/(2q) (docs/triangles.md section 4). */
double vx__tri_c(double q)
{
  double q2 = q * q;
  if (q < VX_TRI_SERIES_Q) return 1.0 - q2 * (4.0 / 3.0 - q2 * (32.0 / 15.0 - q2 * (1088.0 / 315.0)));
  return tanh(2.0 * q) / (2.0 * q);
}

/* (1 - c(q)) / q^2, regular at q = 0 (mean-field term (1 - C) Phi'). */
double vx__tri_one_minus_c_over_q2(double q)
{
  double q2 = q * q;
  if (q < VX_TRI_SERIES_Q)
    return 4.0 / 3.0 - q2 * (32.0 / 15.0 - q2 * (1088.0 / 315.0 - q2 * (15872.0 / 2835.0)));
  return (1.0 - tanh(2.0 * q) / (2.0 * q)) / q2;
}

/* wrap(x) = arg(e^{ix}) in (-pi, pi] (docs/triangles.md section 1). */
double vx__tri_wrap(double x) { return atan2(sin(x), cos(x)); }

/* ------------------------------------------------------------------------
 * Patch averages and their rates */

/* Area-weighted mean elongation Q = sum A q~ / sum A (docs/triangles.md section 3.4),
 * signed areas (the tiling, Stokes: sum A = det h), inverted triangles with
 * the mirror convention (see the constants above). */
void vx__tri_mean_q(size_t ntri, const double *e, double *W, double Q[2], size_t *ninv)
{
  double w = 0, qx = 0, qy = 0;
  size_t t, inv = 0;
  vx__shape_t sh;
  for (t = 0; t < ntri; t++) {
    vx__tri_shape(e + 4 * t, 0, &sh);
    w += sh.area;
    qx += sh.area * sh.q[0];
    qy += sh.area * sh.q[1];
    if (!(sh.area > 0)) inv++;
  }
  *W = w;
  Q[0] = w != 0 ? qx / w : 0;
  Q[1] = w != 0 ? qy / w : 0;
  if (ninv) *ninv = inv;
}

vx_status vx_triangle_shape(const double corners[6], double *area, vx_nematic *q, double *theta)
{
  double e[4];
  vx__shape_t sh;
  int i;
  if (!corners) return vx__fail(VX_ERR_INVALID_ARG, "vx_triangle_shape: corners is NULL");
  for (i = 0; i < 6; i++)
    if (!isfinite(corners[i]))
      return vx__fail(VX_ERR_INVALID_ARG, "vx_triangle_shape: corner coordinate %d is %g", i,
                      corners[i]);
  e[0] = corners[2] - corners[0];
  e[1] = corners[3] - corners[1];
  e[2] = corners[4] - corners[0];
  e[3] = corners[5] - corners[1];
  vx__tri_shape(e, 1, &sh);
  if (!(sh.area > 0)) sh.q[0] = sh.q[1] = sh.theta = 0; /* no decomposition */
  if (area) *area = sh.area;
  if (q) {
    q->xx = sh.q[0];
    q->xy = sh.q[1];
  }
  if (theta) *theta = sh.theta;
  if (!(sh.area > 0))
    return vx__fail(VX_ERR_NUMERIC,
                    "vx_triangle_shape: area %g <= 0 (clockwise or degenerate): no elongation",
                    sh.area);
  return VX_OK;
}

/* The single-triangle shape above, for the per-cell elongation (shape.c). */
void vx__triangle_elongation(const double e[4], double *area, double q[2])
{
  vx__shape_t sh;
  vx__tri_shape(e, 0, &sh);
  *area = sh.area;
  q[0] = sh.q[0];
  q[1] = sh.q[1];
}
