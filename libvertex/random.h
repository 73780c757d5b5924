/* The caller's random source (vx_random, vertex/common.h) and the
 * library's one Gaussian sampler. Private to the library. */
#ifndef VX_RANDOM_H
#define VX_RANDOM_H

#include <gsl/gsl_rng.h>

#include "internal.h"

/* The one Gaussian sampler of the library: a standard normal deviate by
 * GSL's ziggurat method on r. Every normal the library draws (the OU
 * tensions, the tension of a new bond) comes from here, directly on the
 * protocol's generator or through vx__random_gaussian() on a caller's
 * uniforms. */
double vx__gaussian(gsl_rng *r);

/* A random source over a GSL generator (borrowed): uniform =
 * gsl_rng_uniform, gaussian = vx__gaussian. */
vx_random vx__random_of_gsl(gsl_rng *r);

/* U[0, 1) from the source: VX_ERR_INVALID_ARG (the message names `what`
 * needs it) for a NULL callback or a value outside [0, 1). */
vx_status vx__random_uniform(const vx_random *r, const char *what, double *u);

/* N(0, 1) from the source: its gaussian callback (a non-finite value is
 * VX_ERR_INVALID_ARG), else vx__gaussian() driven by its uniform callback;
 * a uniform outside [0, 1), or a stream the sampler rejects for
 * VX_GAUSSIAN_MAX_UNIFORMS numbers in a row (no random stream does), is
 * VX_ERR_INVALID_ARG. */
vx_status vx__random_gaussian(const vx_random *r, const char *what, double *z);

#endif
