/* bench.h: what the benchmark programs (bench_relax, speed) share: wall
 * and CPU clocks, a small seeded generator that does not depend on the
 * library's, and their start networks (N x N hexagons or a network file,
 * perturbed tensions, displaced vertices). Part of the examples' support
 * library (examples/support/meson.build); not part of the library API. */
#ifndef BENCH_H
#define BENCH_H

#include "vertex.h"

/** Wall-clock seconds (monotonic). */
double bench_wall(void);

/** CPU time of this process, all threads [s] (NAN if unavailable): the
 *  rate that a loaded machine disturbs much less than the wall time. */
double bench_cpu(void);

/** splitmix64 state; seed it with any value. */
typedef struct {
  unsigned long long s;
} bench_rng;

/** Uniform deviate in (0, 1). */
double bench_uniform01(bench_rng *r);

/** Standard normal deviate (Box-Muller on two uniforms, in that order). */
double bench_normal01(bench_rng *r);

/** The start network: the network in file `in` (vx_network_read) if `in`
 *  is not NULL, otherwise nx x ny hexagons at the Table I ground state. */
vx_status bench_start(vx_network **net, const char *in, int nx, int ny);

/** Set every line tension to Lambda0 + noise N(0, 1) (Table I Lambda0),
 *  bond by bond, from r. */
vx_status bench_noisy_tensions(vx_network *net, double noise, bench_rng *r);

/** A clone of `balanced` with every vertex displaced by N(0, sigma^2) per
 *  coordinate, sigma = min(0.01, 0.1 x its shortest bond) [sqrt(A0)]: the
 *  balanced state stays the minimum (no bond can flip) and every mode is
 *  excited. NULL on failure (message in vx_last_error()). */
vx_network *bench_displaced(const vx_network *balanced, bench_rng *r);

#endif
