/* The caller's random source and the library's one Gaussian sampler
 * (vertex/common.h, vx_random). */
#include "random.h"

#include <gsl/gsl_randist.h>
#include <math.h>

/* Uniforms one normal deviate may take through a caller's callback before
 * the stream is declared broken: the ziggurat accepts ~99% of its tries,
 * one or two uniforms each, so a random stream needs more than 10 with
 * probability ~1e-20; a constant callback can be rejected for ever. */
#define VX_GAUSSIAN_MAX_UNIFORMS 256

double vx__gaussian(gsl_rng *r) { return gsl_ran_gaussian_ziggurat(r, 1.0); }

static double vx__gsl_uniform(void *ctx) { return gsl_rng_uniform((gsl_rng *)ctx); }
static double vx__gsl_gaussian(void *ctx) { return vx__gaussian((gsl_rng *)ctx); }

vx_random vx__random_of_gsl(gsl_rng *r)
{
  vx_random s;
  s.uniform = vx__gsl_uniform;
  s.gaussian = vx__gsl_gaussian;
  s.ctx = r;
  return s;
}

vx_status vx__random_uniform(const vx_random *r, const char *what, double *u)
{
  double x;
  if (!r || !r->uniform)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s needs random numbers but the uniform callback is NULL", what);
  x = r->uniform(r->ctx);
  if (!(x >= 0 && x < 1))
    return vx__fail(VX_ERR_INVALID_ARG, "the uniform callback returned %g, not in [0, 1)", x);
  *u = x;
  return VX_OK;
}

/* A caller's uniform callback as a GSL generator of 32-bit words, so that
 * the ziggurat sampler runs on it unchanged. gsl_rng_uniform() of mt19937
 * is its word / 2^32, so floor(u 2^32) gives back the very word: a source
 * over a protocol's uniforms yields the protocol's normals bitwise. A bad
 * value or too many numbers stop the stream (it then returns 0, which the
 * sampler accepts at once) and are reported after the draw. */
typedef struct vx__adapter {
  const vx_random *r;
  int used, bad;
  double value;
} vx__adapter;

static double vx__adapter_double(void *state)
{
  vx__adapter *a = state;
  double x;
  if (a->bad) return 0.0;
  if (++a->used > VX_GAUSSIAN_MAX_UNIFORMS) {
    a->bad = 2;
    return 0.0;
  }
  x = a->r->uniform(a->r->ctx);
  if (!(x >= 0 && x < 1)) {
    a->bad = 1;
    a->value = x;
    return 0.0;
  }
  return x;
}

static unsigned long vx__adapter_get(void *state)
{
  return (unsigned long)(vx__adapter_double(state) * 4294967296.0);
}

static void vx__adapter_set(void *state, unsigned long seed)
{
  (void)state;
  (void)seed;
}

static const gsl_rng_type vx__adapter_type = {
    "libvertex-uniform-callback", 0xffffffffUL, 0, sizeof(vx__adapter),
    vx__adapter_set, vx__adapter_get, vx__adapter_double};

vx_status vx__random_gaussian(const vx_random *r, const char *what, double *z)
{
  vx__adapter a;
  gsl_rng g;
  double x;
  if (r && r->gaussian) {
    x = r->gaussian(r->ctx);
    if (!isfinite(x))
      return vx__fail(VX_ERR_INVALID_ARG, "the gaussian callback returned %g, not finite", x);
    *z = x;
    return VX_OK;
  }
  if (!r || !r->uniform)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s needs random numbers but the uniform callback is NULL", what);
  a.r = r;
  a.used = a.bad = 0;
  a.value = 0;
  g.type = &vx__adapter_type;
  g.state = &a;
  x = vx__gaussian(&g);
  if (a.bad == 1)
    return vx__fail(VX_ERR_INVALID_ARG, "the uniform callback returned %g, not in [0, 1)",
                    a.value);
  if (a.bad == 2)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "the uniform callback gave no normal deviate in %d numbers (the ziggurat "
                    "sampler rejected them all): it is not a random stream",
                    VX_GAUSSIAN_MAX_UNIFORMS);
  *z = x;
  return VX_OK;
}
