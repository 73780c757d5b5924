/* The quasistatic time loop (physics.md section 5; paper Sec. II B-C and
 * App. A): OU tensions, box protocol, force balance, topology changes,
 * observers, checkpoints. */
#include "protocol_internal.h"
#include "shape.h"
#include "overdamped.h"
#include "solver_patches.h"

#include <limits.h>
#include <stdio.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

/* max_topology_rounds = 0: this many rounds per cell of the network, and
 * at least VX_MIN_TOPOLOGY_ROUNDS. A cascade of T1s (each new bond
 * collapsing again in the relaxation after it) takes one round per merge:
 * ~30 rounds in a step at 12x12 with DeltaLambda/Lambda0 = 1 and up to
 * ~900 at 1.5, where the former fixed limit of 20 failed the step
 * (docs/reliability.md, "Cascades of T1s"). */
#define VX_TOPOLOGY_ROUNDS_PER_CELL 8
#define VX_MIN_TOPOLOGY_ROUNDS 20
/* integrator_dt = 0: this fraction of xi / (K A0) (vertex/protocol.h) */
#define VX_AUTO_STEP_FRACTION 0.1

static vx_status vx__ou_apply(vx_network *net, double lambda0, double dl, double dt, double tau,
                              const vx_random *noise);

vx_status vx__protocol_new(vx_protocol **out, vx_network *net, const vx_protocol_options *o)
{
  vx_protocol *p;
  vx_status st;
  *out = NULL;
  p = vx__calloc(1, sizeof *p);
  if (!p) return vx__fail(VX_ERR_NOMEM, "out of memory allocating a protocol");
  p->opt = *o;
  p->topo_opt = *o->topo;
  p->solver_opt = *o->solver;
  p->opt.topo = &p->topo_opt;
  p->opt.solver = &p->solver_opt;
  p->net = net;
  p->lambda0 = isnan(o->lambda0) ? net->mech.Lambda0 : o->lambda0;
  p->mode = VX_BOX_FIXED;
  p->lx0 = net->h[0];
  p->ly0 = net->h[3];
  p->rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!p->rng) {
    vx__free(p);
    return vx__fail(VX_ERR_NOMEM, "out of memory allocating the random number generator");
  }
  gsl_rng_set(p->rng, o->seed);
  p->random = vx__random_of_gsl(p->rng);
  {
    /* a bond collapsing below the T1 threshold stops the relaxation: the
     * topology step merges it (paper App. A) */
    vx_solver_options so = p->solver_opt;
    if (o->topology && p->topo_opt.l_t1 > 0 && so.stop_bond_length == 0)
      so.stop_bond_length = p->topo_opt.l_t1;
    st = vx_solver_create(&p->solver, &so);
  }
  if (st != VX_OK) {
    vx_protocol_destroy(p);
    return st;
  }
  *out = p;
  return VX_OK;
}

vx_status vx_protocol_create(vx_protocol **out, vx_network *net, const vx_protocol_options *opts)
{
  vx_protocol_options o;
  vx_topology_options to;
  vx_solver_options so;
  vx_status st;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_create: out is NULL");
  *out = NULL;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_create: network is NULL");
  if ((st = vx__protocol_options_take(opts, &o, &to, &so)) != VX_OK) return st;
  if ((st = vx__protocol_validate(&o)) != VX_OK) return st;
  if ((st = vx_network_check(net)) != VX_OK) return st;
  if ((st = vx__protocol_new(out, net, &o)) != VX_OK) return st;
  if (o.stationary_tensions && o.delta_lambda > 0) {
    /* the OU step over an infinite time: N(lambda0, delta_lambda^2) */
    st = vx__ou_apply(net, (*out)->lambda0, o.delta_lambda, INFINITY, o.tau, &(*out)->random);
    if (st != VX_OK) {
      vx_protocol_destroy(*out);
      *out = NULL;
    }
  }
  return st;
}

void vx_protocol_destroy(vx_protocol *p)
{
  if (!p) return;
  if (p->rng) gsl_rng_free(p->rng);
  vx_solver_destroy(p->solver);
  vx_network_destroy(p->snapshot);
  vx__free(p->lam_saved);
  vx__free(p->seeds);
  vx__free(p->seed_start);
  vx__free(p->obs);
  vx__free(p);
}

vx_status vx_protocol_set_box(vx_protocol *p, vx_box_mode mode, double rate)
{
  vx_status st;
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_set_box: protocol is NULL");
  if ((st = vx__box_mode_check(mode, 1, "vx_protocol_set_box", "box mode")) != VX_OK) return st;
  if (!isfinite(rate)) return vx__fail(VX_ERR_INVALID_ARG, "shear rate %g is not finite", rate);
  if (mode != VX_BOX_FIXED && fabs(p->net->h[2]) > 0)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "shear protocols need an upper-triangular box (h_yx = %g after a general "
                    "deformation)",
                    p->net->h[2]);
  p->mode = mode;
  p->rate = mode == VX_BOX_FIXED ? 0 : rate;
  return VX_OK;
}

vx_status vx_protocol_set_schedule(vx_protocol *p, vx_schedule_fn fn, void *ctx)
{
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_set_schedule: protocol is NULL");
  p->schedule = fn;
  p->schedule_ctx = ctx;
  return VX_OK;
}

vx_status vx_protocol_set_observer(vx_protocol *p, vx_observer_fn fn, void *ctx)
{
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_set_observer: protocol is NULL");
  p->user.fn = fn;
  p->user.ctx = ctx;
  p->started = 0;
  return VX_OK;
}

vx_status vx_protocol_add_observer(vx_protocol *p, vx_observer_fn fn, void *ctx, int *id)
{
  size_t i;
  if (id) *id = 0;
  if (!p || !fn)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_add_observer: %s is NULL",
                    p ? "the observer" : "protocol");
  if (p->notifying)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_protocol_add_observer: called from inside an observer");
  for (i = 0; i < p->nobs; i++)
    if (p->obs[i].fn == fn && p->obs[i].ctx == ctx)
      return vx__fail(VX_ERR_INVALID_ARG,
                      "vx_protocol_add_observer: this observer (function and context) is "
                      "already added, with id %d",
                      p->obs[i].id);
  if (p->next_obs_id == INT_MAX)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_add_observer: observer ids exhausted");
  if (p->nobs == p->cap_obs) {
    size_t cap = p->cap_obs ? 2 * p->cap_obs : 4;
    vx_hook *q = vx__realloc_array(p->obs, cap, sizeof *q);
    if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory adding observer %zu", p->nobs + 1);
    p->obs = q;
    p->cap_obs = cap;
  }
  p->obs[p->nobs].fn = fn;
  p->obs[p->nobs].ctx = ctx;
  p->obs[p->nobs].id = ++p->next_obs_id;
  if (id) *id = p->obs[p->nobs].id;
  p->nobs++;
  p->started = 0;
  return VX_OK;
}

vx_status vx_protocol_remove_observer(vx_protocol *p, int id)
{
  size_t i;
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_remove_observer: protocol is NULL");
  if (p->notifying)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_protocol_remove_observer: called from inside an observer");
  for (i = 0; i < p->nobs; i++)
    if (p->obs[i].id == id) {
      memmove(&p->obs[i], &p->obs[i + 1], (p->nobs - i - 1) * sizeof *p->obs);
      p->nobs--;
      return VX_OK;
    }
  return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_remove_observer: no observer with id %d", id);
}

double vx_protocol_time(const vx_protocol *p) { return p ? p->time : NAN; }
vx_network *vx_protocol_network(const vx_protocol *p) { return p ? p->net : NULL; }

void vx_protocol_counts(const vx_protocol *p, vx_event_counts *c)
{
  if (p && c) *c = p->counts;
}

void vx_protocol_timing(const vx_protocol *p, double *tensions, double *box, double *solver,
                        double *topology, double *observers)
{
  if (!p) return;
  if (tensions) *tensions = p->t_tensions;
  if (box) *box = p->t_box;
  if (solver) *solver = p->t_solver;
  if (topology) *topology = p->t_topology;
  if (observers) *observers = p->t_observers;
}

/* The observables. The O(N) ones (energy, stress, the shape means) only
 * where a step's state is reported (full = 1: START, STEP_END and
 * vx_protocol_observables); in the phases within a step they are NaN
 * (vertex/protocol.h), which keeps observers of every phase cheap. */
static void vx__fill_obs(const vx_protocol *p, vx_observables *o, int full)
{
  memset(o, 0, sizeof *o);
  o->struct_size = sizeof *o;
  o->time = p->time;
  o->step = p->step;
  o->lx = p->net->h[0];
  o->ly = p->net->h[3];
  o->skew = p->net->h[1];
  o->rho = p->rho;
  o->gamma = p->gamma;
  o->counts = p->counts;
  o->solver = p->last_stats;
  o->substeps = p->last_substeps;
  o->relaxations = p->last_relaxations;
  o->balanced = p->balanced;
  if (full) {
    double s[4];
    o->energy = vx__energy(p->net);
    vx__stress(p->net, s);
    o->stress.xx = s[0];
    o->stress.xy = s[1];
    o->stress.yx = s[2];
    o->stress.yy = s[3];
    o->shear_stress.xx = 0.5 * (s[0] - s[3]);
    o->shear_stress.xy = 0.5 * (s[1] + s[2]);
    vx__shape_observables(p->net, o); /* shape.c */
  } else {
    o->energy = NAN;
    o->stress.xx = o->stress.xy = o->stress.yx = o->stress.yy = NAN;
    o->shear_stress.xx = o->shear_stress.xy = NAN;
    o->mean_area = o->mean_perimeter = o->mean_shape_index = NAN;
    o->mean_cell_elongation.xx = o->mean_cell_elongation.xy = NAN;
  }
}

vx_status vx_protocol_observables(const vx_protocol *p, vx_observables *obs)
{
  /* the layouts of vx_observables of this SOVERSION (vx__layout_size):
   * append the size of the current one before a field is added */
  static const size_t layouts[] = {sizeof(vx_observables)};
  vx_observables o;
  if (!p || !obs) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_observables: NULL argument");
  if (vx__layout_size(obs->struct_size, layouts, 1) == 0)
    return vx__result_out("vx_protocol_observables", "vx_observables", obs, obs, layouts, 1);
  vx__fill_obs(p, &o, 1);
  return vx__result_out("vx_protocol_observables", "vx_observables", obs, &o, layouts, 1);
}

/* Call every observer; the first error aborts. The observables are only
 * computed when some observer is installed. */
static vx_status vx__notify(vx_protocol *p, vx_phase phase)
{
  vx_observables o;
  size_t i;
  double t0;
  vx_status st = VX_OK;
  if (!p->user.fn && p->nobs == 0) return VX_OK;
  t0 = vx__now();
  vx__fill_obs(p, &o, phase == VX_PHASE_START || phase == VX_PHASE_STEP_END);
  p->notifying = 1;
  if (p->user.fn) st = p->user.fn(p->user.ctx, p->net, phase, &o);
  for (i = 0; i < p->nobs && st == VX_OK; i++) st = p->obs[i].fn(p->obs[i].ctx, p->net, phase, &o);
  p->notifying = 0;
  p->t_observers += vx__now() - t0;
  return st;
}

/* paper Eq. 2: exact Ornstein-Uhlenbeck step of every bond tension, in
 * bond index order,
 * Lambda <- Lambda0 + (Lambda - Lambda0) e^{-dt/tau}
 *           + DeltaLambda sqrt(1 - e^{-2 dt/tau}) xi   (physics.md 5.1).
 * A bad normal from a caller's source stops it half-way (the callers
 * restore the tensions). */
static vx_status vx__ou_apply(vx_network *net, double lambda0, double dl, double dt, double tau,
                              const vx_random *noise)
{
  double a = exp(-dt / tau), b = dl * sqrt(1.0 - a * a);
  size_t i;
  vx_status st;
  if (b == 0 && a == 1) return VX_OK;
  for (i = 0; i < net->nb; i++) {
    double xi = 0.0;
    if (b > 0 && (st = vx__random_gaussian(noise, "the OU step of the tensions", &xi)) != VX_OK)
      return st;
    net->tension[i] = lambda0 + (net->tension[i] - lambda0) * a + b * xi;
  }
  return VX_OK;
}

vx_status vx_network_ou_step(vx_network *net, double lambda0, double delta_lambda, double dt,
                             double tau, const vx_random *noise)
{
  double *saved;
  vx_status st;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_ou_step: net is NULL");
  if (!isfinite(lambda0) || !(delta_lambda >= 0) || !isfinite(delta_lambda) || !(dt >= 0) ||
      !isfinite(dt) || !(tau > 0) || !isfinite(tau))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_network_ou_step: lambda0 = %g must be finite, delta_lambda = %g and dt "
                    "= %g finite and >= 0, tau = %g finite and > 0",
                    lambda0, delta_lambda, dt, tau);
  if (net->nb == 0) return VX_OK;
  saved = vx__malloc_array(net->nb, sizeof *saved);
  if (!saved) return vx__fail(VX_ERR_NOMEM, "out of memory saving %zu tensions", net->nb);
  memcpy(saved, net->tension, net->nb * sizeof *saved);
  st = vx__ou_apply(net, lambda0, delta_lambda, dt, tau, noise);
  if (st != VX_OK) memcpy(net->tension, saved, net->nb * sizeof *saved);
  vx__free(saved);
  return st;
}

/* Lees-Edwards remap (physics.md 5.2): when s > Lx/2, s -> s - Lx and every
 * image shift (k1, k2) -> (k1 + k2, k2); the geometry is unchanged. */
static void vx__lees_edwards_remap(vx_network *net)
{
  size_t b;
  while (net->h[1] > 0.5 * net->h[0] || net->h[1] < -0.5 * net->h[0]) {
    int dir = net->h[1] > 0 ? 1 : -1;
    net->h[1] -= dir * net->h[0];
    for (b = 0; b < net->nb; b++) net->bond_k[2 * b] += dir * net->bond_k[2 * b + 1];
  }
}

/* Box change of one (sub-)step of length dt, with the vertices mapped
 * affinely. Pure shear sets Lx, Ly from rho exactly (no drift). */
static vx_status vx__box_step(vx_protocol *p, double dt)
{
  vx_tensor F = {1, 0, 0, 1};
  vx_status st;
  if (p->mode == VX_BOX_PURE_SHEAR) {
    double rho1 = p->rho + p->rate * dt;
    /* target Lx0 e^rho1 from the current Lx: F = diag(e^{drho}, e^{-drho}) */
    F.xx = p->lx0 * exp(rho1) / p->net->h[0];
    F.yy = p->ly0 * exp(-rho1) / p->net->h[3];
    if ((st = vx_network_deform(p->net, &F)) != VX_OK) return st;
    p->rho = rho1;
  } else if (p->mode == VX_BOX_SIMPLE_SHEAR) {
    /* ds/dt = 2 v0 Ly: dv_x/dy = 2 v0, V~xy = v0 (paper App. D) */
    F.xy = 2.0 * p->rate * dt;
    if ((st = vx_network_deform(p->net, &F)) != VX_OK) return st;
    p->gamma += F.xy;
    vx__lees_edwards_remap(p->net);
  }
  return VX_OK;
}

static vx_status vx__relax(vx_protocol *p)
{
  double t0 = vx__now();
  vx_status st;
  p->last_stats.struct_size = sizeof p->last_stats;
  st = vx_solver_relax(p->solver, p->net, &p->last_stats);
  p->t_solver += vx__now() - t0;
  p->last_relaxations++;
  return st;
}

/* The topology module reports each class of its pass (extrusions, T1
 * class, divisions; triangles.md 6.4, 9) with the network in the state
 * after it: one VX_PHASE_TOPOLOGY per class. */
static vx_status vx__on_class(void *ctx, const vx_network *net, vx_event_class cls, size_t first,
                              size_t count)
{
  vx_protocol *p = ctx;
  vx_status st;
  (void)net;
  (void)cls;
  (void)first;
  (void)count;
  p->t_topology += vx__now() - p->topology_clock;
  st = vx__notify(p, VX_PHASE_TOPOLOGY);
  p->topology_clock = vx__now();
  return st;
}

/* One round of topology changes at fixed positions and the current time:
 * one pass of the topology module with the protocol's noise source. New
 * bonds get the tension law of the OU process, N(lambda0, delta_lambda^2)
 * of the protocol (paper App. A), whatever opt.topo says about it. */
static vx_status vx__topology_round(vx_protocol *p, int *changed)
{
  vx_topology_options o = p->topo_opt;
  vx_status st;
  o.lambda0 = p->lambda0;
  o.delta_lambda = p->opt.delta_lambda;
  p->topology_clock = vx__now();
  st = vx__topology_pass_trusted(p->net, &o, &p->random, p->time, vx__on_class, p, &p->counts,
                                 changed);
  p->t_topology += vx__now() - p->topology_clock;
  return st;
}

/* VX_DYNAMICS_OVERDAMPED (overdamped.c, docs/protocol.md "Dynamics"):
 * instead of force balance, integrate xi dR/dt = -dW/dR over the sub-step
 * from the current time to t_end; a bond falling below l_t1 or a cell
 * below a_min interrupts the integration for one topology round at that
 * instant, which is the time observers and events see. */
static vx_status vx__overdamped_substep(vx_protocol *p, double dt, double t_end)
{
  double left = dt, h = p->opt.integrator_dt, t_start = p->time;
  double ka = p->net->mech.K * p->net->mech.A0;
  vx_status st;
  if (h == 0) h = VX_AUTO_STEP_FRACTION * p->opt.friction / (ka > 0 ? ka : 1.0);
  while (left > 0) {
    double adv, t0 = vx__now();
    int stopped, changed;
    st = vx__overdamped_integrate(p->net, p->opt.friction, h, left,
                                  p->opt.topology ? p->topo_opt.l_t1 : 0,
                                  p->opt.topology ? p->topo_opt.a_min : 0, &adv, &stopped,
                                  &p->last_stats);
    p->t_solver += vx__now() - t0;
    p->last_relaxations++;
    if (st != VX_OK) return st;
    left = stopped ? left - adv : 0;
    p->time = left > 0 ? t_start + (dt - left) : t_end;
    if ((st = vx__notify(p, VX_PHASE_RELAXED)) != VX_OK) return st;
    if (p->opt.topology && (st = vx__topology_round(p, &changed)) != VX_OK) return st;
  }
  return VX_OK;
}

/* Append a group of seed vertices for a local relaxation. */
static vx_status vx__seed_group(vx_protocol *p, const int *v, size_t n, size_t *ns, size_t *ng)
{
  if (*ns + n > p->cap_seeds) {
    size_t cap = 2 * (*ns + n) + 64;
    int *q = vx__realloc_array(p->seeds, cap, sizeof(int));
    if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory for the local relaxations");
    p->seeds = q;
    p->cap_seeds = cap;
  }
  if (*ng + 2 > p->cap_groups) {
    size_t cap = 2 * (*ng + 2) + 32;
    size_t *q = vx__realloc_array(p->seed_start, cap, sizeof(size_t));
    if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory for the local relaxations");
    p->seed_start = q;
    p->cap_groups = cap;
  }
  if (*ng == 0) p->seed_start[0] = 0;
  memcpy(p->seeds + *ns, v, n * sizeof(int));
  *ns += n;
  p->seed_start[++*ng] = *ns;
  return VX_OK;
}

/* Between global force balances (global_interval): relax the patches
 * around the bonds shorter than local_bond_length and the cells smaller
 * than local_cell_area, where T1s and extrusions happen, each with the
 * rest of the network held fixed. A bond that crosses the T1 threshold
 * stops it (the topology round merges it). */
static vx_status vx__local_relax_patches(vx_protocol *p)
{
  vx_network *net = p->net;
  size_t b, c, ns = 0, ng = 0;
  double lb = p->opt.local_bond_length, la = p->opt.local_cell_area, t0 = vx__now();
  long sb = -1, it0 = p->local_iterations;
  vx_status st = VX_OK;
  for (b = 0; b < net->nb && st == VX_OK; b++) {
    double l[2];
    vx__bond_vector(net, (int)b, l);
    if (l[0] * l[0] + l[1] * l[1] < lb * lb) st = vx__seed_group(p, net->bond_v + 2 * b, 2, &ns, &ng);
  }
  for (c = 0; la > 0 && c < net->nc && st == VX_OK; c++) {
    if (!(vx_network_cell_area(net, c) < la)) continue;
    {
      int v[VX_EVENT_RING_MAX];
      size_t k, n = net->cell_start[c + 1] - net->cell_start[c];
      if (n > VX_EVENT_RING_MAX) n = VX_EVENT_RING_MAX;
      for (k = 0; k < n; k++) v[k] = vx__edge_from(net, net->cell_edge[net->cell_start[c] + k]);
      st = vx__seed_group(p, v, n, &ns, &ng);
    }
  }
  if (st == VX_OK && ng > 0)
    st = vx__solver_relax_patches(p->solver, net, p->seeds, p->seed_start, ng, &sb,
                                  &p->local_iterations);
  /* the statistics of this "relaxation": local Newton iterations only */
  {
    memset(&p->last_stats, 0, sizeof p->last_stats);
    p->last_stats.struct_size = sizeof p->last_stats;
    p->last_stats.short_bond = sb;
    p->last_stats.iterations = (int)(p->local_iterations - it0);
    p->last_stats.seconds = vx__now() - t0;
  }
  p->t_solver += p->last_stats.seconds;
  return st;
}

/* The topology rounds a sub-step may take (max_topology_rounds, or with
 * 0 its automatic value for the network's present size). */
static int vx__topology_round_limit(const vx_protocol *p)
{
  size_t n;
  if (p->opt.max_topology_rounds > 0) return p->opt.max_topology_rounds;
  n = VX_TOPOLOGY_ROUNDS_PER_CELL * p->net->nc;
  if (n < VX_MIN_TOPOLOGY_ROUNDS) n = VX_MIN_TOPOLOGY_ROUNDS;
  return n > INT_MAX ? INT_MAX : (int)n;
}

/* The failure of a sub-step whose topology rounds did not settle; last is
 * the status of its last relaxation (its message is kept as the cause). */
static vx_status vx__unsettled(const vx_protocol *p, int rounds, vx_status last)
{
  if (last != VX_OK) {
    char cause[256];
    snprintf(cause, sizeof cause, "%s", vx_last_error()); /* (the message is rewritten) */
    return vx__fail(VX_ERR_NOT_CONVERGED,
                    "topology changes did not settle in %d rounds (max_topology_rounds) at "
                    "t = %g; the last relaxation: %s",
                    rounds, p->time, cause);
  }
  return vx__fail(VX_ERR_NOT_CONVERGED,
                  "topology changes did not settle in %d rounds (max_topology_rounds) at t = %g",
                  rounds, p->time);
}

/* A quasistatic sub-step between global force balances: the box moved
 * affinely, the patches relax, topology rounds as in vx__substep with
 * local relaxations after each. */
static vx_status vx__local_substep(vx_protocol *p)
{
  vx_status st;
  int round, limit;
  vx_relax_stats pred;
  memset(&pred, 0, sizeof pred);
  {
    /* the far field: one inexact Newton step (vx__solver_predict) */
    double t0 = vx__now();
    st = vx__solver_predict(p->solver, p->net, &pred);
    pred.seconds = vx__now() - t0;
    p->t_solver += pred.seconds;
    if (st != VX_OK) return st;
  }
  if ((st = vx__local_relax_patches(p)) != VX_OK) return st;
  {
    /* the first RELAXED of the sub-step reports the predictor's work too */
    vx_relax_stats *ls = &p->last_stats;
    ls->seconds += pred.seconds;
    ls->factorizations += pred.factorizations;
    ls->analyses += pred.analyses;
    ls->pcg_iterations += pred.pcg_iterations;
    ls->seconds_assembly += pred.seconds_assembly;
    ls->seconds_analysis += pred.seconds_analysis;
    ls->seconds_factorize += pred.seconds_factorize;
    ls->seconds_solve += pred.seconds_solve;
  }
  if ((st = vx__notify(p, VX_PHASE_RELAXED)) != VX_OK) return st;
  if (!p->opt.topology) return VX_OK;
  limit = vx__topology_round_limit(p);
  for (round = 0; round < limit; round++) {
    int changed = 0;
    if ((st = vx__topology_round(p, &changed)) != VX_OK) return st;
    if (!changed) return VX_OK;
    if ((st = vx__local_relax_patches(p)) != VX_OK) return st;
    if ((st = vx__notify(p, VX_PHASE_RELAXED)) != VX_OK) return st;
  }
  return vx__unsettled(p, limit, VX_OK);
}

/* One sub-step of length dt ending at t_end: box, force balance, topology
 * rounds. The state it leaves, and everything observers and the event log
 * see in it, belongs to t_end. */
static vx_status vx__substep(vx_protocol *p, double dt, double t_end)
{
  vx_status st;
  int round, limit;
  double t0 = vx__now();
  st = vx__box_step(p, dt);
  p->t_box += vx__now() - t0;
  if (st != VX_OK) return st;
  if (p->opt.dynamics == VX_DYNAMICS_OVERDAMPED) return vx__overdamped_substep(p, dt, t_end);
  p->time = t_end;
  /* between global force balances (a retried step balances globally) */
  if (p->opt.global_interval > 1 && p->last_substeps == 1 &&
      (p->step + 1) % p->opt.global_interval != 0) {
    p->balanced = 0;
    return vx__local_substep(p);
  }
  p->balanced = 1;
  st = vx__relax(p);
  /* a relaxation that fails because a bond collapses is resolved by the
   * T1 merge below; anything else is a failure of this sub-step */
  if (st != VX_OK && !(st == VX_ERR_NOT_CONVERGED && p->opt.topology)) return st;
  {
    /* the vertices moved continuously (balanced or not): observers such
     * as the triangulation analyser integrate that motion */
    vx_status ob = vx__notify(p, VX_PHASE_RELAXED);
    if (ob != VX_OK) return ob;
  }
  if (!p->opt.topology) return st;
  limit = vx__topology_round_limit(p);
  for (round = 0; round < limit; round++) {
    int changed = 0;
    vx_status ts = vx__topology_round(p, &changed);
    if (ts != VX_OK) return ts;
    if (!changed) return st;
    st = vx__relax(p);
    if (st != VX_OK && st != VX_ERR_NOT_CONVERGED) return st;
    if ((ts = vx__notify(p, VX_PHASE_RELAXED)) != VX_OK) return ts;
  }
  return vx__unsettled(p, limit, st);
}

/* Swap the contents of two networks (the caller's handle stays valid). */
static void vx__swap_networks(vx_network *a, vx_network *b)
{
  vx_network t = *a;
  *a = *b;
  *b = t;
}

/* The restorable part of the protocol state at the start of a step. */
typedef struct {
  double rho, gamma, time;
  vx_event_counts counts;
} vx_protocol_mark;

static void vx__mark_restore(vx_protocol *p, const vx_protocol_mark *m)
{
  p->rho = m->rho;
  p->gamma = m->gamma;
  p->time = m->time;
  p->counts = m->counts;
}

/* Start of a step: START, the schedule, the event log, the OU update of the
 * tensions (those before it saved in lam_saved) and the snapshot of the
 * balanced state with the new tensions. */
static vx_status vx__step_begin(vx_protocol *p)
{
  vx_status st;
  double t0;
  if (!p->started) {
    if ((st = vx__notify(p, VX_PHASE_START)) != VX_OK) return st;
    p->started = 1;
  }
  if (p->schedule) {
    vx_box_mode mode = p->mode;
    double rate = p->rate;
    if ((st = p->schedule(p->schedule_ctx, p->time, &mode, &rate)) != VX_OK) return st;
    if ((st = vx_protocol_set_box(p, mode, rate)) != VX_OK) return st;
  }
  /* the event log holds the events of the current step only (observers
   * read them at VX_PHASE_TOPOLOGY and VX_PHASE_STEP_END); clearing it keeps
   * the per-step copies O(N) on long runs */
  vx_network_clear_events(p->net);
  /* the tensions before the OU update: a failed step restores them too, so
   * that the network it leaves is the last balanced state */
  if (p->net->nb > p->lam_cap || !p->lam_saved) {
    double *q = vx__realloc_array(p->lam_saved, p->net->nb ? p->net->nb : 1, sizeof(double));
    if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory saving the tensions");
    p->lam_saved = q;
    p->lam_cap = p->net->nb ? p->net->nb : 1;
  }
  memcpy(p->lam_saved, p->net->tension, p->net->nb * sizeof(double));
  t0 = vx__now();
  st = vx__ou_apply(p->net, p->lambda0, p->opt.delta_lambda, p->opt.dt, p->opt.tau, &p->random);
  p->t_tensions += vx__now() - t0;
  /* snapshot for sub-stepping / failure: the last balanced state (with
   * the new tensions) */
  vx_network_destroy(p->snapshot);
  p->snapshot = NULL;
  if (st == VX_OK) st = vx_network_clone(&p->snapshot, p->net);
  if (st != VX_OK) memcpy(p->net->tension, p->lam_saved, p->net->nb * sizeof(double));
  return st;
}

/* Undo a failed attempt: the snapshot becomes the network again (and a
 * fresh copy of it the snapshot), the marked state is restored. */
static vx_status vx__step_undo(vx_protocol *p, const vx_protocol_mark *m)
{
  vx_status st;
  vx__swap_networks(p->net, p->snapshot);
  vx_network_destroy(p->snapshot);
  p->snapshot = NULL;
  vx__mark_restore(p, m);
  st = vx_network_clone(&p->snapshot, p->net);
  if (st != VX_OK) memcpy(p->net->tension, p->lam_saved, p->net->nb * sizeof(double));
  return st;
}

/* The attempts of a step: n = 1, 2, 4, ... sub-steps; sub-step k of n
 * sees the time t0 + k dt / n. A retry is announced as VX_PHASE_RETRY on
 * the restored network. */
static vx_status vx__step_attempts(vx_protocol *p, const vx_protocol_mark *m, int *n)
{
  double dt = p->opt.dt;
  vx_status st = VX_OK;
  int depth, k;
  for (depth = 0; depth <= p->opt.max_substep_depth; depth++) {
    *n = 1 << depth;
    p->last_substeps = *n;
    p->last_relaxations = 0;
    if (depth > 0 && (st = vx__notify(p, VX_PHASE_RETRY)) != VX_OK) return st;
    for (k = 1, st = VX_OK; k <= *n && st == VX_OK; k++)
      st = vx__substep(p, dt / *n, m->time + (double)k * dt / *n);
    if (st == VX_OK || st == VX_ERR_NOMEM || depth == p->opt.max_substep_depth) return st;
    /* an unstable overdamped integration is not cured by shorter steps of
     * the protocol (the Euler step is set by integrator_dt) */
    if (st == VX_ERR_NUMERIC && p->opt.dynamics == VX_DYNAMICS_OVERDAMPED) return st;
    /* undo and retry with twice as many sub-steps */
    if ((st = vx__step_undo(p, m)) != VX_OK) return st;
  }
  return st;
}

vx_status vx_protocol_step(vx_protocol *p)
{
  vx_status st;
  int n = 1;
  vx_protocol_mark mark;
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_step: protocol is NULL");
  if ((st = vx__step_begin(p)) != VX_OK) return st;
  mark.rho = p->rho;
  mark.gamma = p->gamma;
  mark.time = p->time;
  mark.counts = p->counts;
  st = vx__step_attempts(p, &mark, &n);
  if (st != VX_OK) {
    char msg[1024], cause[512];
    snprintf(msg, sizeof msg, "%s", vx_last_error());
    /* where the model has no state, say so (protocol_cause.c), from the
     * failed state before it is undone */
    vx__no_state_cause(p, cause, sizeof cause);
    if (p->snapshot) vx__swap_networks(p->net, p->snapshot);
    memcpy(p->net->tension, p->lam_saved, p->net->nb * sizeof(double));
    vx__mark_restore(p, &mark);
    return vx__fail(st, "step at t = %g failed with %d sub-steps (network restored to the last "
                        "balanced state): %s%s%s",
                    p->time, n, cause, cause[0] ? "; the solver's last report: " : "", msg);
  }
  p->step++;
  /* exactly t_origin + step dt, whatever the sub-steps summed to */
  p->time = p->t_origin + (double)p->step * p->opt.dt;
  if (p->step % p->opt.record_interval == 0 && (st = vx__notify(p, VX_PHASE_STEP_END)) != VX_OK)
    return st;
  return VX_OK;
}

vx_status vx_protocol_advance(vx_protocol *p, double duration)
{
  long n, i;
  vx_status st;
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_advance: protocol is NULL");
  if (!(duration >= 0) || !isfinite(duration))
    return vx__fail(VX_ERR_INVALID_ARG, "duration %g must be finite and >= 0", duration);
  n = lround(duration / p->opt.dt);
  for (i = 0; i < n; i++)
    if ((st = vx_protocol_step(p)) != VX_OK) return st;
  return VX_OK;
}
