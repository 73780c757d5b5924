/* Overdamped vertex dynamics xi dR/dt = F = -dW/dR (docs/protocol.md,
 * "Dynamics"): the explicit integrator behind VX_DYNAMICS_OVERDAMPED.
 * Private to the library. */
#ifndef VX_OVERDAMPED_H
#define VX_OVERDAMPED_H

#include "vertex/solver.h"
#include "network_internal.h"

/* Integrate xi dR/dt = -dW/dR at fixed topology, box and tensions with
 * forward Euler steps of equal length h' <= h covering `duration`.
 *
 * The integration stops early, after the Euler step at which a bond becomes
 * shorter than l_stop or a cell smaller than a_stop (0 disables either;
 * a condition already true on entry is ignored for this call), so that the
 * caller can apply the topology change at that instant; *advanced is the
 * time integrated, *stopped 1 when it stopped early. Vertices are wrapped
 * into the box on return.
 *
 * Blow-up (explicit Euler above its stability limit h < 2 xi / lambda_max
 * of the Hessian) is detected at the first non-finite force or inverted cell:
 * VX_ERR_NUMERIC with a message naming h, xi and the step, and the network
 * left at the last state before that Euler step. stats gets the Euler steps
 * (iterations), final max force and energy, and the wall time. */
vx_status vx__overdamped_integrate(vx_network *net, double friction, double h, double duration,
                                   double l_stop, double a_stop, double *advanced, int *stopped,
                                   vx_relax_stats *stats);

#endif
