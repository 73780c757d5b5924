/* Why a failed step failed, where the model itself has no balanced state
 * (docs/reliability.md "Stability map", findings 1, 4, 5 and 6). The solver
 * reports a symptom (an iteration limit, an inverted cell, a pinch); these
 * are the parameter regions where the stability map showed that no
 * relaxation can succeed, each with the argument that the work function
 * has no minimum there. vx_protocol_step() appends the cause to its error
 * message when the failed state is in one of them. */
#include "network_internal.h"
#include "protocol_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Below this many mean cell diameters sqrt(A) across, a periodic box under
 * pure shear leaves no valid network: 12x12 networks failed at 1.4-1.6
 * cell rows, rho = 1.99-2.07 (finding 6). */
#define VX_CAUSE_THIN_BOX 2.5

/* The largest |Sigma_a| / (2 Gamma_c) over the cells (0 without active
 * stress), and its cell. Per cell W holds Gamma/2 L^2 + Sigma_a-terms: a
 * cell drawn out along the polarity to a length l at fixed area has
 * L ~ 2 l and gains -Sigma_a l^2 from its two long bonds (each shared by
 * two cells, paper Eq. 7), so (2 Gamma - |Sigma_a|) l^2 is unbounded
 * below once |Sigma_a| > 2 Gamma, whatever the tensions (linear in l). */
static double vx__active_excess(const vx_network *net, size_t *cell)
{
  double sa = fabs(net->mech.Sigma_a), worst = 0;
  size_t c;
  *cell = 0;
  if (sa == 0) return 0;
  for (c = 0; c < net->nc; c++) {
    double r = net->cGamma[c] > 0 ? sa / (2 * net->cGamma[c]) : INFINITY;
    if (r > worst) {
      worst = r;
      *cell = c;
    }
  }
  return worst;
}

/* Format the cause into buf; its length as written (a long one is cut). */
static size_t vx__cause(char *buf, size_t n, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, n, fmt, ap);
  va_end(ap);
  return strlen(buf);
}

size_t vx__no_state_cause(const vx_protocol *p, char *buf, size_t n)
{
  const vx_network *net = p->net;
  size_t c, b, cell, neg = 0;
  double d;
  int gamma_zero = net->nc > 0;
  if (n == 0) return 0;
  buf[0] = 0;
  if (vx__active_excess(net, &cell) > 1)
    return vx__cause(
        buf, n,
        "the model has no balanced state here: |Sigma_a| = %g exceeds 2 Gamma = %g (cell %zu), "
        "and a cell drawn out along the polarity at fixed area then lowers W without bound "
        "(the boundary is |Sigma_a| = 2 Gamma; docs/reliability.md, Stability map)",
        fabs(net->mech.Sigma_a), 2 * net->cGamma[cell], cell);
  /* Gamma = 0 everywhere and a bond of negative tension: nothing bounds a
   * bond that pulls apart, and T1s let it lengthen; in the stability map
   * W fell from 13.7 to -1.4e4 in a relax-and-T1 loop at frozen tensions
   * (Lambda0 = 0.12, 2% of the bonds negative), and every such point
   * failed while those without a negative bond ran (finding 4) */
  for (c = 0; c < net->nc && gamma_zero; c++) gamma_zero = net->cGamma[c] == 0;
  for (b = 0; b < net->nb; b++)
    if (net->tension[b] < net->tension[neg]) neg = b;
  if (gamma_zero && net->nb > 0 && net->tension[neg] < 0)
    return vx__cause(
        buf, n,
        "the model has no balanced state here: Gamma = 0 in every cell and bond %zu has the "
        "negative tension %g, and with no perimeter stiffness a bond of negative tension "
        "lengthens without bound once T1s rearrange the cells: W has no lower bound "
        "(docs/reliability.md, Stability map)",
        neg, net->tension[neg]);
  d = net->nc ? sqrt(vx__box_area(net) / (double)net->nc) : 0;
  if (p->mode == VX_BOX_PURE_SHEAR && d > 0) {
    double thin = fmin(fabs(net->h[0]), fabs(net->h[3])) / d;
    if (thin < VX_CAUSE_THIN_BOX)
      return vx__cause(
          buf, n,
          "the imposed deformation leaves no valid network: at pure-shear strain rho = %g the "
          "box is %.2f cell diameters across (Lx = %g, Ly = %g), so cells meet themselves "
          "across the periodic box (the limit is rho ~ ln(rows / 1.5) for a network of that "
          "many cell rows; docs/reliability.md, Stability map)",
          p->rho, thin, net->h[0], net->h[3]);
  }
  return 0;
}
