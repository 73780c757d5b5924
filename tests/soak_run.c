/* Driver of the soak / kill-and-resume test (scripts/soak.sh,
 * docs/reliability.md). Not a unit test.
 *
 *   soak_run CKPT FINAL NX NY DURATION EVERY SEED
 *
 * Runs a noisy simple-shear protocol (Table I defaults, DeltaLambda = 0.06,
 * v0 = 0.02 / tau, dt = 0.01) on an NX x NY hexagonal network for DURATION
 * tau, saving the checkpoint CKPT every EVERY steps. If CKPT exists the run
 * resumes from it instead of starting anew, so the program can be killed
 * (SIGKILL) at any moment and started again with the same arguments. When
 * the duration is reached it saves the final state to FINAL and prints
 * "done: step N, time T, events E". Exit 0 on success, 1 on a library
 * error (message on stderr), 2 on bad arguments.
 *
 * With SOAK_RSS=FILE in the environment it appends "time rss_kB" to FILE
 * every 100 tau (the resident set size from /proc/self/statm; nothing on
 * systems without it): the memory series of docs/reliability.md. */
#define _DEFAULT_SOURCE 1
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "vertex/protocol.h"

/* Append the resident set size at simulated time t to the file named by
 * SOAK_RSS, if set and /proc/self/statm is readable. */
static void rss_sample(double t)
{
  const char *path = getenv("SOAK_RSS");
  long pages = 0, resident = 0;
  FILE *f;
  if (!path) return;
  f = fopen("/proc/self/statm", "r");
  if (!f) return;
  if (fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = -1;
  fclose(f);
  if (resident < 0) return;
  f = fopen(path, "a");
  if (!f) return;
  fprintf(f, "%.2f %ld\n", t, resident * (sysconf(_SC_PAGESIZE) / 1024));
  fclose(f);
}

static int fail(const char *what)
{
  fprintf(stderr, "soak_run: %s: %s\n", what, vx_last_error());
  return 1;
}

int main(int argc, char **argv)
{
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_observables obs = {.struct_size = sizeof(vx_observables)};
  vx_event_counts c;
  long total, every;
  int nx, ny, rc = 0;
  double duration;
  unsigned long seed;
  if (argc != 8) {
    fprintf(stderr, "usage: soak_run CKPT FINAL NX NY DURATION EVERY SEED\n");
    return 2;
  }
  nx = atoi(argv[3]);
  ny = atoi(argv[4]);
  duration = atof(argv[5]);
  every = atol(argv[6]);
  seed = strtoul(argv[7], NULL, 10);
  if (!(duration > 0) || every < 1) {
    fprintf(stderr, "soak_run: need DURATION > 0 and EVERY >= 1\n");
    return 2;
  }
  if (access(argv[1], F_OK) == 0) {
    if (vx_protocol_load(&p, &net, argv[1]) != VX_OK) return fail("loading the checkpoint");
  } else {
    vx_protocol_options o;
    vx_protocol_options_init(&o);
    o.seed = seed;
    o.delta_lambda = VX_TABLE1_DELTA_LAMBDA;
    if (vx_network_create_hexagonal(&net, nx, ny, NULL) != VX_OK) return fail("create");
    if (vx_protocol_create(&p, net, &o) != VX_OK) {
      vx_network_destroy(net);
      return fail("protocol");
    }
    if (vx_protocol_set_box(p, VX_BOX_SIMPLE_SHEAR, 0.02) != VX_OK) {
      rc = fail("set_box");
      goto out;
    }
  }
  total = lround(duration / 0.01); /* dt = 0.01 (the default, Table I) */
  for (;;) {
    if (vx_protocol_observables(p, &obs) != VX_OK) {
      rc = fail("observables");
      goto out;
    }
    if (obs.step >= total) break;
    if (vx_protocol_step(p) != VX_OK) {
      rc = fail("step");
      goto out;
    }
    if ((obs.step + 1) % 10000 == 0) rss_sample(0.01 * (double)(obs.step + 1));
    if ((obs.step + 1) % every == 0 && vx_protocol_save(p, argv[1]) != VX_OK) {
      rc = fail("checkpoint");
      goto out;
    }
  }
  if (vx_protocol_save(p, argv[2]) != VX_OK) {
    rc = fail("final save");
    goto out;
  }
  vx_protocol_counts(p, &c);
  printf("done: step %ld, time %.17g, events %zu\n", obs.step, obs.time,
         c.t1 + c.t1_reverted + c.merges + c.splits + c.extrusions + c.divisions);
out:
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  return rc;
}
