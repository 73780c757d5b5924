/* Failure injection (issue 9): in a build configured with
 * -Dfault_injection=true, allocation number k of a representative run is
 * made to fail, for every k the run reaches (or every stride-th k, see
 * VX_FAULT_STRIDE below), and every call must return VX_OK or VX_ERR_NOMEM
 * with a message; after a failure the objects must be usable (the run goes
 * on with injection off, every later call succeeding, the network passing
 * vx_network_check()) and destroyable without leaks (LeakSanitizer in the
 * ASan build checks every k at exit). The run: create a 4 x 4 network,
 * solver, relaxation with perturbed tensions, clone, analyser attached to a
 * sheared protocol with T1 events, a subcellular analyser fed with frames
 * across a division and a merge (vx_topology_apply), checkpoint
 * save and load, a step of the loaded protocol, network write and read,
 * a network from polygons, a Voronoi start, VTK output and a series frame.
 *
 * VX_FAULT_STRIDE=s injects every s-th k only (default 1: every k).
 *
 * CHOLMOD allocates through SuiteSparse_config.malloc_func & co (SuiteSparse
 * 5.x, not through libvertex's wrappers): a second sweep replaces those
 * hooks in this test process by counting wrappers and fails CHOLMOD
 * allocation number k in the same way. GSL allocations (gsl_rng_alloc, the
 * BFGS/CG minimisers) use malloc directly and GSL's error handler: they are
 * not injected (docs/reliability.md). */
#define _DEFAULT_SOURCE 1
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <suitesparse/SuiteSparse_config.h>

#include "testutil.h"
#include "vertex/fault.h"
#include "vertex/protocol.h"
#include "vertex/topology.h"
#include "vertex/triangulation.h"
#include "vertex/vtk.h"

/* ---- CHOLMOD allocation hooks (this test only) ------------------------ */
static long ss_countdown = -1, ss_count = 0;
static int ss_fail(void)
{
  ss_count++;
  if (ss_countdown < 0) return 0;
  if (ss_countdown == 0) {
    ss_countdown = -1;
    return 1;
  }
  ss_countdown--;
  return 0;
}
static void *ss_malloc(size_t n) { return ss_fail() ? NULL : malloc(n); }
static void *ss_calloc(size_t n, size_t s) { return ss_fail() ? NULL : calloc(n, s); }
static void *ss_realloc(void *p, size_t n) { return ss_fail() ? NULL : realloc(p, n); }
static void ss_inject(long k)
{
  ss_countdown = k;
  ss_count = 0;
}

/* ---- the representative run ------------------------------------------- */
typedef struct {
  int failures;     /* calls that returned an error */
  int bad;          /* violations (wrong status, unusable object) */
  size_t t1;        /* T1 events of the protocol (count run: must be > 0) */
  char first[256];  /* first failing call */
} run_result;

typedef struct {
  run_result *r;
  int injecting; /* 1 until the first failure; then injection is switched off */
} run_ctx;

/* vx_fault_inject_alloc() resets the allocation counter: keep the total */
static long vx_count_base = 0;
static long vx_total_count(void) { return vx_count_base + vx_fault_alloc_count(); }

static void stop_injection(void)
{
  vx_count_base += vx_fault_alloc_count();
  vx_fault_inject_alloc(-1);
  ss_countdown = -1;
}

/* Check the status of one call. On the first failure: it must be NOMEM
 * with a message; injection stops and the call is retried once, which
 * must then succeed (objects usable). Returns the final status. */
#define CALL(ctx, expr) call_check((ctx), #expr, (expr), __LINE__)
/* VX_FAULT_TRACE=1: print the allocation counts after every call of the
 * count run, and each k's first failing call, to locate an allocation */
static int trace = 0;
static vx_status call_check(run_ctx *c, const char *what, vx_status st, int line)
{
  if (trace)
    printf("  trace: after line %d (%s): %ld libvertex, %ld CHOLMOD allocations\n", line, what,
           vx_total_count(), ss_count);
  if (st == VX_OK) return st;
  c->r->failures++;
  if (c->r->failures == 1) snprintf(c->r->first, sizeof c->r->first, "line %d %s", line, what);
  if (st != VX_ERR_NOMEM || vx_last_error()[0] == 0) {
    printf("  line %d: %s returned %s (%s), expected VX_OK or VX_ERR_NOMEM\n", line, what,
           vx_status_string(st), vx_last_error());
    c->r->bad++;
  } else if (!c->injecting) {
    printf("  line %d: %s failed with injection off: %s\n", line, what, vx_last_error());
    c->r->bad++;
  }
  c->injecting = 0;
  stop_injection();
  return st;
}

/* A retry after an injected failure: must succeed now. */
#define RETRY(ctx, st, expr)                                                                  \
  do {                                                                                        \
    if ((st) == VX_ERR_NOMEM) {                                                               \
      vx_status st2_ = (expr);                                                                \
      if (st2_ != VX_OK) {                                                                    \
        printf("  line %d: retry of %s after NOMEM: %s (%s)\n", __LINE__, #expr,             \
               vx_status_string(st2_), vx_last_error());                                      \
        (ctx)->r->bad++;                                                                      \
      }                                                                                       \
      (st) = st2_;                                                                            \
    }                                                                                         \
  } while (0)

static void usable(run_ctx *c, const vx_network *net, const char *what)
{
  vx_status st;
  if (!net) return;
  stop_injection();
  st = vx_network_check(net);
  if (st != VX_OK) {
    printf("  %s: network fails vx_network_check after a failure: %s\n", what, vx_last_error());
    c->r->bad++;
  }
}

static double lcg_uniform(void *ctx)
{
  unsigned long long *x = ctx;
  *x = *x * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*x >> 11) / 9007199254740992.0;
}

static void scenario(run_result *r, const char *dir)
{
  unsigned long long seed = 7;
  run_ctx c = {r, 1};
  vx_network *net = NULL, *copy = NULL, *net2 = NULL, *back = NULL, *poly = NULL, *vor = NULL;
  vx_solver *s = NULL;
  vx_analyser *a = NULL, *a2 = NULL;
  vx_protocol *p = NULL, *p2 = NULL;
  vx_protocol_options o;
  vx_event_counts ec;
  vx_shear_decomposition d = {.struct_size = sizeof(vx_shear_decomposition)};
  vx_nematic q;
  char ckpt[512], netf[512], vtkf[512], series[512], pvd[600];
  vx_status st;
  size_t b;
  int k;
  memset(r, 0, sizeof *r);
  snprintf(ckpt, sizeof ckpt, "%s/faults-%ld.ckpt", dir, (long)getpid());
  snprintf(netf, sizeof netf, "%s/faults-%ld.net", dir, (long)getpid());
  snprintf(vtkf, sizeof vtkf, "%s/faults-%ld.vtp", dir, (long)getpid());
  snprintf(series, sizeof series, "%s/faults-%ld-series", dir, (long)getpid());

  st = CALL(&c, vx_network_create_hexagonal(&net, 4, 4, NULL));
  RETRY(&c, st, vx_network_create_hexagonal(&net, 4, 4, NULL));
  if (st != VX_OK) goto out;
  st = CALL(&c, vx_solver_create(&s, NULL));
  RETRY(&c, st, vx_solver_create(&s, NULL));
  if (st != VX_OK) goto out;
  for (b = 0; b < vx_network_bond_count(net); b++)
    vx_network_set_tension(net, b, 0.12 + 0.015 * ((double)((b * 7) % 5) - 2));
  st = CALL(&c, vx_solver_relax(s, net, NULL));
  if (st != VX_OK) usable(&c, net, "relax");
  RETRY(&c, st, vx_solver_relax(s, net, NULL));
  st = CALL(&c, vx_network_clone(&copy, net));
  RETRY(&c, st, vx_network_clone(&copy, net));

  vx_protocol_options_init(&o);
  o.seed = 11;
  o.dt = 0.02;
  o.delta_lambda = 0.1;
  /* every third step balances globally: the steps between take the
   * predictor (factoring when the lagged factor cannot represent the
   * network) and the patch relaxations; the loaded protocol's step is one
   * of them (the predictor on an imported factor) */
  o.global_interval = 3;
  st = CALL(&c, vx_protocol_create(&p, net, &o));
  RETRY(&c, st, vx_protocol_create(&p, net, &o));
  if (st != VX_OK) goto out;
  st = CALL(&c, vx_analyser_create(&a, VX_TRIANGULATION_DUAL, net));
  RETRY(&c, st, vx_analyser_create(&a, VX_TRIANGULATION_DUAL, net));
  if (st != VX_OK) goto out;
  if ((st = CALL(&c, vx_protocol_set_box(p, VX_BOX_SIMPLE_SHEAR, 1.0))) != VX_OK) goto out;
  if ((st = CALL(&c, vx_protocol_attach(p, a))) != VX_OK) goto out;
  for (k = 0; k < 12; k++) {
    st = CALL(&c, vx_protocol_step(p));
    if (st != VX_OK) usable(&c, net, "protocol step");
    RETRY(&c, st, vx_protocol_step(p));
    if (st != VX_OK) goto out;
  }
  vx_protocol_counts(p, &ec);
  r->t1 = ec.t1 + ec.t1_reverted + ec.merges;
  st = CALL(&c, vx_analyser_mean_elongation(a, net, &q));
  RETRY(&c, st, vx_analyser_mean_elongation(a, net, &q));
  if ((st = CALL(&c, vx_analyser_cumulative(a, &d))) != VX_OK) goto out;

  /* a subcellular analyser fed with frames: before and after the
   * division and the merge */
  st = CALL(&c, vx_analyser_create(&a2, VX_TRIANGULATION_SUBCELLULAR, copy));
  RETRY(&c, st, vx_analyser_create(&a2, VX_TRIANGULATION_SUBCELLULAR, copy));
  if (st != VX_OK) goto out;
  st = CALL(&c, vx_network_divide(copy, 3, 0.4, 0.12, 0.0));
  if (st != VX_OK) usable(&c, copy, "divide");
  RETRY(&c, st, vx_network_divide(copy, 3, 0.4, 0.12, 0.0));
  {
    vx_topology_options to;
    vx_topology_options_init(&to);
    st = CALL(&c, vx_network_set_bond_length(copy, 0, 0.005)); /* below l_T1: a merge */
    RETRY(&c, st, vx_network_set_bond_length(copy, 0, 0.005));
    st = CALL(&c, vx_topology_apply(copy, &to, lcg_uniform, &seed, 0.0, NULL, NULL));
    if (st != VX_OK) usable(&c, copy, "topology apply");
    RETRY(&c, st, vx_topology_apply(copy, &to, lcg_uniform, &seed, 0.0, NULL, NULL));
  }

  st = CALL(&c, vx_analyser_feed_frame(a2, copy, 1.0, NULL, 0));
  RETRY(&c, st, vx_analyser_feed_frame(a2, copy, 1.0, NULL, 0));
  st = CALL(&c, vx_analyser_mean_elongation(a2, copy, &q));
  RETRY(&c, st, vx_analyser_mean_elongation(a2, copy, &q));

  st = CALL(&c, vx_protocol_save(p, ckpt));
  RETRY(&c, st, vx_protocol_save(p, ckpt));
  if (st != VX_OK) goto out;
  st = CALL(&c, vx_protocol_load(&p2, &net2, ckpt));
  RETRY(&c, st, vx_protocol_load(&p2, &net2, ckpt));
  if (st != VX_OK) goto out;
  st = CALL(&c, vx_protocol_step(p2));
  if (st != VX_OK) usable(&c, net2, "loaded protocol step");
  RETRY(&c, st, vx_protocol_step(p2));
  st = CALL(&c, vx_network_write(net2, netf));
  RETRY(&c, st, vx_network_write(net2, netf));
  if (st != VX_OK) goto out;
  st = CALL(&c, vx_network_read(&back, netf));
  RETRY(&c, st, vx_network_read(&back, netf));
  if (st != VX_OK) goto out;

  /* issue 20: a network rebuilt from the polygons of another, a Voronoi
   * start (Qhull's own allocations are not injected), VTK output and a
   * series frame */
  {
    size_t nv = vx_network_vertex_count(back), nc = vx_network_cell_count(back), ne = 0, cc;
    double *xy = malloc(2 * nv * sizeof(double));
    size_t *start = malloc((nc + 1) * sizeof(size_t)), *cv = malloc(2 * 3 * nv * sizeof(size_t));
    vx_tensor box;
    vx_vtk_series *ser = NULL;
    vx_network_get_positions(back, xy);
    vx_network_box_matrix(back, &box);
    start[0] = 0;
    for (cc = 0; cc < nc; cc++) {
      ne += vx_network_cell_polygon(back, cc, 64, cv + ne, NULL);
      start[cc + 1] = ne;
    }
    st = CALL(&c, vx_network_create_polygons(&poly, nv, xy, nc, start, cv, &box, NULL));
    RETRY(&c, st, vx_network_create_polygons(&poly, nv, xy, nc, start, cv, &box, NULL));
    free(xy);
    free(start);
    free(cv);
    if (st != VX_OK) goto out;
    st = CALL(&c, vx_network_create_voronoi(&vor, 12, 1.0, 3, 1, NULL));
    RETRY(&c, st, vx_network_create_voronoi(&vor, 12, 1.0, 3, 1, NULL));
    if (st != VX_OK) goto out;
    st = CALL(&c, vx_network_write_vtk(vor, vtkf));
    RETRY(&c, st, vx_network_write_vtk(vor, vtkf));
    st = CALL(&c, vx_vtk_series_create(&ser, series, NULL));
    RETRY(&c, st, vx_vtk_series_create(&ser, series, NULL));
    if (st == VX_OK) {
      st = CALL(&c, vx_vtk_series_write(ser, poly, 0.0));
      RETRY(&c, st, vx_vtk_series_write(ser, poly, 0.0));
    }
    vx_vtk_series_destroy(ser);
  }
out:
  stop_injection();
  vx_protocol_destroy(p2);
  vx_network_destroy(net2);
  vx_network_destroy(back);
  vx_protocol_destroy(p);
  vx_analyser_destroy(a);
  vx_analyser_destroy(a2);
  vx_solver_destroy(s);
  vx_network_destroy(copy);
  vx_network_destroy(net);
  vx_network_destroy(poly);
  vx_network_destroy(vor);
  remove(ckpt);
  remove(netf);
  remove(vtkf);
  snprintf(pvd, sizeof pvd, "%s.pvd", series);
  remove(pvd);
  snprintf(pvd, sizeof pvd, "%s_000000.vtp", series);
  remove(pvd);
}

/* Sweep k = 0, stride, 2 stride, ... < n with the given injector. */
static void sweep(const char *name, long n, long stride, void (*inject)(long), const char *dir)
{
  long k, runs = 0, fired = 0, bad = 0;
  for (k = 0; k < n; k += stride) {
    run_result r;
    inject(k);
    scenario(&r, dir);
    runs++;
    if (r.failures) fired++;
    if (getenv("VX_FAULT_TRACE"))
      printf("  %s k = %ld: %s\n", name, k, r.failures ? r.first : "absorbed");
    if (r.bad) {
      bad++;
      printf("  %s k = %ld: %d violation(s); first failing call: %s\n", name, k, r.bad,
             r.first);
    }
  }
  printf("  %s: %ld of %ld allocation numbers injected (stride %ld), %ld runs saw the "
         "failure, %ld runs with violations\n",
         name, runs, n, stride, fired, bad);
  VXT_CHECK(bad == 0, "%s: every injected failure returns NOMEM and leaves usable objects", name);
  /* an injection that no call reports was absorbed on purpose: the
   * scratch array of vx_topology_apply()'s "is a pass needed" pre-test
   * (topology.c, vx__pass_needed) runs the pass anyway when it cannot be
   * allocated, with the same result (one per protocol step and per
   * vx_topology_apply() call in this run; located with VX_FAULT_TRACE).
   * Allowed, but most failures must reach the caller */
  VXT_CHECK(2 * fired >= runs, "%s: most injections reach the caller (%ld of %ld)", name, fired,
            runs);
}

/* A count run without injection, then every allocation of libvertex and
 * of CHOLMOD failed in turn (every VX_FAULT_STRIDE-th). */
static void test_sweeps(void)
{
  const char *dir = getenv("TMPDIR");
  const char *env = getenv("VX_FAULT_STRIDE");
  long n_vx, n_ss, stride = env ? atol(env) : 1;
  run_result r;
  /* every run saves a checkpoint and a network (each fsyncs): a tmpfs
   * keeps the sweep's wall time close to its CPU time */
  if (!dir || !*dir) dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : ".";
  if (stride < 1) stride = 1;
  SuiteSparse_config.malloc_func = ss_malloc;
  SuiteSparse_config.calloc_func = ss_calloc;
  SuiteSparse_config.realloc_func = ss_realloc;

  /* count run: no injection */
  vx_fault_inject_alloc(-1);
  ss_inject(-1);
  vx_count_base = 0;
  trace = getenv("VX_FAULT_TRACE") != NULL;
  scenario(&r, dir);
  trace = 0;
  n_vx = vx_total_count();
  n_ss = ss_count;
  printf("  count run: %ld libvertex allocations, %ld CHOLMOD allocations, %zu T1-class events\n",
         n_vx, n_ss, r.t1);
  VXT_CHECK(r.failures == 0, "the run without injection succeeds (%s)", r.first);
  VXT_CHECK(r.t1 > 0, "the run has topology events (%zu)", r.t1);
  VXT_CHECK(n_vx > 100 && n_ss > 10, "the run allocates (%ld, %ld)", n_vx, n_ss);

  sweep("libvertex", n_vx, stride, vx_fault_inject_alloc, dir);
  sweep("CHOLMOD", n_ss, stride, ss_inject, dir);
}

static const vxt_case cases[] = {VXT_CASE(test_sweeps)};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "faults", cases, VXT_NCASES(cases));
}
