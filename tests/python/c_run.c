/* c_run.c: a seeded protocol run in C, the reference of the Python
 * bindings' tests and overhead benchmark (tests/python/test_against_c.py,
 * python/examples/bench_overhead.py).
 *
 * usage: c_run [--n N] [--seed S] [--steps K] [--box fixed|pure_shear|simple_shear]
 *              [--rate R] [--delta-lambda D] [--repeat M] [--quiet]
 *
 * Creates an N x N hexagonal network (Table I), a protocol with seed S and
 * DeltaLambda D (default Table I), sets the box, and calls
 * vx_protocol_step() K times; with --repeat M the whole run (creation
 * included) is done M times. Prints, for the last run, "time", "energy",
 * "steps", "t1" and then every vertex position as "x X Y" and every tension
 * as "tension T", doubles in C99 hex (%a) so that a comparison is bitwise;
 * "seconds_wall W" and "seconds_cpu C" give the time of the step loop
 * alone, the smallest over the repeats (so that --repeat 2 measures a warm
 * process, as a benchmark in a running Python process is). --quiet prints
 * only the times. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <vertex.h>

static double now(clockid_t clock)
{
  struct timespec ts;
  clock_gettime(clock, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int fail(const char *what)
{
  fprintf(stderr, "c_run: %s: %s\n", what, vx_last_error());
  return 1;
}

int main(int argc, char **argv)
{
  int n = 10, steps = 100, repeat = 1, quiet = 0, i, r;
  unsigned long seed = 1;
  double rate = 0.0, delta_lambda = VX_TABLE1_DELTA_LAMBDA, wall = 1e300, cpu = 1e300;
  vx_box_mode mode = VX_BOX_FIXED;
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  vx_event_counts counts;
  for (i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--quiet")) {
      quiet = 1;
      continue;
    }
    if (!v) {
      fprintf(stderr, "c_run: %s needs a value\n", a);
      return 2;
    }
    i++;
    if (!strcmp(a, "--n")) n = atoi(v);
    else if (!strcmp(a, "--seed")) seed = strtoul(v, NULL, 10);
    else if (!strcmp(a, "--steps")) steps = atoi(v);
    else if (!strcmp(a, "--rate")) rate = strtod(v, NULL);
    else if (!strcmp(a, "--delta-lambda")) delta_lambda = strtod(v, NULL);
    else if (!strcmp(a, "--repeat")) repeat = atoi(v);
    else if (!strcmp(a, "--box")) {
      if (!strcmp(v, "fixed")) mode = VX_BOX_FIXED;
      else if (!strcmp(v, "pure_shear")) mode = VX_BOX_PURE_SHEAR;
      else if (!strcmp(v, "simple_shear")) mode = VX_BOX_SIMPLE_SHEAR;
      else {
        fprintf(stderr, "c_run: unknown box mode %s\n", v);
        return 2;
      }
    } else {
      fprintf(stderr, "c_run: unknown option %s\n", a);
      return 2;
    }
  }
  for (r = 0; r < repeat; r++) {
    double w0, c0;
    vx_protocol_destroy(p);
    vx_network_destroy(net);
    p = NULL;
    if (vx_network_create_hexagonal(&net, n, n, NULL) != VX_OK) return fail("create");
    vx_protocol_options_init(&o);
    o.seed = seed;
    o.delta_lambda = delta_lambda;
    if (vx_protocol_create(&p, net, &o) != VX_OK) return fail("protocol");
    if (vx_protocol_set_box(p, mode, rate) != VX_OK) return fail("set_box");
    w0 = now(CLOCK_MONOTONIC);
    c0 = now(CLOCK_PROCESS_CPUTIME_ID);
    for (i = 0; i < steps; i++)
      if (vx_protocol_step(p) != VX_OK) return fail("step");
    c0 = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
    w0 = now(CLOCK_MONOTONIC) - w0;
    if (c0 < cpu) cpu = c0;
    if (w0 < wall) wall = w0;
  }
  if (!quiet) {
    size_t v, nv = vx_network_vertex_count(net), b;
    double *xy = malloc(2 * nv * sizeof *xy);
    if (!xy) return 1;
    vx_network_get_positions(net, xy);
    vx_protocol_counts(p, &counts);
    printf("time %a\nenergy %a\nsteps %d\nt1 %zu\n", vx_protocol_time(p), vx_network_energy(net),
           steps, counts.t1);
    for (v = 0; v < nv; v++) printf("x %a %a\n", xy[2 * v], xy[2 * v + 1]);
    for (b = 0; b < vx_network_bond_count(net); b++)
      printf("tension %a\n", vx_network_tension(net, b));
    free(xy);
  }
  printf("seconds_wall %.6f\nseconds_cpu %.6f\n", wall, cpu);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  return 0;
}
