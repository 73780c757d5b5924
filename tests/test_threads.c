/* Thread safety (issue 9): two threads running independent protocols
 * (different seeds, each with its own network, solver and analyser) give
 * bitwise the same final checkpoints as the same two runs one after the
 * other on the main thread. The library has no global mutable state, so
 * any difference is a data race (run under helgrind: meson test --setup
 * helgrind threads). The runs are 4 x 4 sheared protocols with noise, long
 * enough for T1 events (asserted), so the topology code runs in both
 * threads at once. */
#define _DEFAULT_SOURCE 1
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"
#include "vertex/protocol.h"
#include "vertex/triangulation.h"

#define STEPS 40

typedef struct {
  int n, steps; /* network n x n, protocol steps */
  unsigned long seed;
  char path[512];
  vx_status st;
  char err[512];
  size_t events;
  double shear_xy; /* analyser's cumulative total shear, xy */
} job;

static void *run(void *arg)
{
  job *j = arg;
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_analyser *a = NULL;
  vx_protocol_options o;
  vx_event_counts c;
  vx_shear_decomposition d = {.struct_size = sizeof(vx_shear_decomposition)};
  int k;
  vx_protocol_options_init(&o);
  o.seed = j->seed;
  o.dt = 0.02;
  o.delta_lambda = 0.1;
  j->st = vx_network_create_hexagonal(&net, j->n, j->n, NULL);
  if (j->st == VX_OK) j->st = vx_protocol_create(&p, net, &o);
  if (j->st == VX_OK) j->st = vx_analyser_create(&a, VX_TRIANGULATION_DUAL, net);
  if (j->st == VX_OK) j->st = vx_protocol_attach(p, a);
  if (j->st == VX_OK) j->st = vx_protocol_set_box(p, VX_BOX_SIMPLE_SHEAR, 0.5);
  for (k = 0; k < j->steps && j->st == VX_OK; k++) j->st = vx_protocol_step(p);
  if (j->st == VX_OK) j->st = vx_protocol_save(p, j->path);
  if (j->st == VX_OK) j->st = vx_analyser_cumulative(a, &d);
  if (j->st == VX_OK) {
    vx_protocol_counts(p, &c);
    j->events = c.t1 + c.t1_reverted + c.merges + c.splits;
    memcpy(&j->shear_xy, &d.total.xy, sizeof(double));
  } else {
    snprintf(j->err, sizeof j->err, "%s", vx_last_error());
  }
  vx_protocol_destroy(p);
  vx_analyser_destroy(a);
  vx_network_destroy(net);
  return NULL;
}

/* Two protocol runs one after the other and on two threads at once give
 * bitwise the same results (no global mutable state). */
static void two_threads(int n, int steps)
{
  const char *t = getenv("TMPDIR");
  const char *dir = t && *t ? t : ".";
  job seq[2], par[2];
  pthread_t th[2];
  int i;
  for (i = 0; i < 2; i++) {
    memset(&seq[i], 0, sizeof seq[i]);
    memset(&par[i], 0, sizeof par[i]);
    seq[i].n = par[i].n = n;
    seq[i].steps = par[i].steps = steps;
    seq[i].seed = par[i].seed = 101 + 7 * (unsigned long)i;
    snprintf(seq[i].path, sizeof seq[i].path, "%s/threads-%ld-seq%d.ckpt", dir, (long)getpid(), i);
    snprintf(par[i].path, sizeof par[i].path, "%s/threads-%ld-par%d.ckpt", dir, (long)getpid(), i);
  }
  /* one after the other */
  for (i = 0; i < 2; i++) run(&seq[i]);
  /* both at once */
  for (i = 0; i < 2; i++)
    VXT_CHECK(pthread_create(&th[i], NULL, run, &par[i]) == 0, "thread %d started", i);
  for (i = 0; i < 2; i++) pthread_join(th[i], NULL);

  for (i = 0; i < 2; i++) {
    VXT_CHECK(seq[i].st == VX_OK, "sequential run %d: %s", i, seq[i].err);
    VXT_CHECK(par[i].st == VX_OK, "threaded run %d: %s", i, par[i].err);
    VXT_CHECK(seq[i].events > 0, "run %d has topology events (%zu)", i, seq[i].events);
    VXT_CHECK(seq[i].events == par[i].events, "run %d: same event counts (%zu, %zu)", i,
              seq[i].events, par[i].events);
    VXT_CHECK(memcmp(&seq[i].shear_xy, &par[i].shear_xy, sizeof(double)) == 0,
              "run %d: analyser total shear bitwise equal (%.17g, %.17g)", i, seq[i].shear_xy,
              par[i].shear_xy);
    VXT_CHECK(vxt_same_file(seq[i].path, par[i].path),
              "run %d: threaded checkpoint bitwise equal to the sequential one", i);
  }
  /* different seeds give different runs (the comparison is not vacuous) */
  VXT_CHECK(!vxt_same_file(seq[0].path, seq[1].path), "the two seeds give different checkpoints");
  for (i = 0; i < 2; i++) {
    remove(seq[i].path);
    remove(par[i].path);
  }
}

static void test_two_threads(void) { two_threads(4, STEPS); }

/* The same at 12 x 12, where CHOLMOD factors supernodally, through BLAS
 * (a 4 x 4 network is factored simplicially, without BLAS). Debian 12's
 * serial OpenBLAS (libopenblas0-serial) is not safe for concurrent calls:
 * two threads calling dsyrk at once got results off by up to 1% (a
 * standalone check, docs/performance.md); before the library serialized
 * its factorizations this test failed. */
static void test_two_threads_supernodal(void) { two_threads(12, 150); }

static const vxt_case cases[] = {VXT_CASE(test_two_threads), VXT_CASE(test_two_threads_supernodal)};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "threads", cases, VXT_NCASES(cases));
}
