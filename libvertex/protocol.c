/* The quasistatic time loop (physics.md section 5; paper Sec. II B-C and
 * App. A): OU tensions, box protocol, force balance, topology changes,
 * observers, checkpoints. */
#include "protocol_internal.h"
#include "shape.h"
#include "overdamped.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#define VX_DEFAULT_DT 0.01
#define VX_DEFAULT_DELTA_LAMBDA 0.06
#define VX_DEFAULT_SUBSTEP_DEPTH 6
#define VX_DEFAULT_TOPOLOGY_ROUNDS 20
#define VX_DEFAULT_FRICTION 1e-3
/* integrator_dt = 0: this fraction of xi / (K A0) (vertex/protocol.h) */
#define VX_AUTO_STEP_FRACTION 0.1

void vx_protocol_options_init(vx_protocol_options *o)
{
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->struct_size = sizeof *o;
  o->dt = VX_DEFAULT_DT;
  o->tau = 1.0;
  o->delta_lambda = VX_DEFAULT_DELTA_LAMBDA;
  o->lambda0 = NAN;
  o->seed = 1;
  o->topology = 1;
  vx_topology_options_init(&o->topo);
  vx_solver_options_init(&o->solver);
  o->record_interval = 1;
  o->max_substep_depth = VX_DEFAULT_SUBSTEP_DEPTH;
  o->max_topology_rounds = VX_DEFAULT_TOPOLOGY_ROUNDS;
  o->dynamics = VX_DYNAMICS_QUASISTATIC;
  o->friction = VX_DEFAULT_FRICTION;
  o->integrator_dt = 0;
}

vx_status vx__protocol_validate(const vx_protocol_options *o)
{
  if (o->struct_size < sizeof(vx_protocol_options))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_protocol_options.struct_size is %zu, expected %zu: call "
                    "vx_protocol_options_init()",
                    o->struct_size, sizeof(vx_protocol_options));
  if (!(o->dt > 0) || !isfinite(o->dt))
    return vx__fail(VX_ERR_INVALID_ARG, "protocol dt = %g must be finite and > 0", o->dt);
  if (!(o->tau > 0) || !isfinite(o->tau))
    return vx__fail(VX_ERR_INVALID_ARG, "protocol tau = %g must be finite and > 0", o->tau);
  if (!(o->delta_lambda >= 0) || !isfinite(o->delta_lambda))
    return vx__fail(VX_ERR_INVALID_ARG, "protocol delta_lambda = %g must be finite and >= 0",
                    o->delta_lambda);
  if (isinf(o->lambda0))
    return vx__fail(VX_ERR_INVALID_ARG, "protocol lambda0 must be finite (or NaN for default)");
  if (o->record_interval < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "record_interval = %d must be >= 1", o->record_interval);
  if (o->max_substep_depth < 0 || o->max_substep_depth > 20)
    return vx__fail(VX_ERR_INVALID_ARG, "max_substep_depth = %d must be in [0, 20]",
                    o->max_substep_depth);
  if (o->max_topology_rounds < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "max_topology_rounds = %d must be >= 1",
                    o->max_topology_rounds);
  if (o->dynamics != VX_DYNAMICS_QUASISTATIC && o->dynamics != VX_DYNAMICS_OVERDAMPED)
    return vx__fail(VX_ERR_INVALID_ARG, "unknown dynamics %d", (int)o->dynamics);
  if (!(o->friction > 0) || !isfinite(o->friction))
    return vx__fail(VX_ERR_INVALID_ARG, "friction = %g must be finite and > 0", o->friction);
  if (!(o->integrator_dt >= 0) || !isfinite(o->integrator_dt))
    return vx__fail(VX_ERR_INVALID_ARG, "integrator_dt = %g must be finite and >= 0",
                    o->integrator_dt);
  return vx__topology_options_validate(&o->topo);
}

vx_status vx__protocol_new(vx_protocol **out, vx_network *net, const vx_protocol_options *o)
{
  vx_protocol *p;
  vx_status st;
  *out = NULL;
  p = vx__calloc(1, sizeof *p);
  if (!p) return vx__fail(VX_ERR_NOMEM, "out of memory allocating a protocol");
  p->opt = *o;
  p->net = net;
  p->lambda0 = isnan(o->lambda0) ? net->mech.Lambda0 : o->lambda0;
  p->delta_lambda = o->delta_lambda;
  p->mode = VX_BOX_FIXED;
  p->lx0 = net->h[0];
  p->ly0 = net->h[3];
  p->rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!p->rng) {
    vx__free(p);
    return vx__fail(VX_ERR_NOMEM, "out of memory allocating the random number generator");
  }
  gsl_rng_set(p->rng, o->seed);
  {
    /* a bond collapsing below the T1 threshold stops the relaxation: the
     * topology step merges it (paper App. A) */
    vx_solver_options so = o->solver;
    if (o->topology && o->topo.l_t1 > 0 && so.stop_bond_length == 0)
      so.stop_bond_length = o->topo.l_t1;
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
  vx_status st;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_create: out is NULL");
  *out = NULL;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_create: network is NULL");
  if (opts) {
    /* the 0.1 layout ends before `dynamics` (docs/api-stability.md): its
     * fields are taken, the 0.2 fields keep their defaults */
    const size_t size_0_1 = offsetof(vx_protocol_options, dynamics);
    if (opts->struct_size == size_0_1) {
      vx_protocol_options_init(&o);
      memcpy((char *)&o + sizeof o.struct_size, (const char *)opts + sizeof o.struct_size,
             size_0_1 - sizeof o.struct_size);
    } else {
      if (opts->struct_size < sizeof o) return vx__protocol_validate(opts);
      o = *opts;
    }
  } else {
    vx_protocol_options_init(&o);
  }
  if ((st = vx__protocol_validate(&o)) != VX_OK) return st;
  if ((st = vx_network_check(net)) != VX_OK) return st;
  return vx__protocol_new(out, net, &o);
}

void vx_protocol_destroy(vx_protocol *p)
{
  if (!p) return;
  if (p->rng) gsl_rng_free(p->rng);
  vx_solver_destroy(p->solver);
  vx_network_destroy(p->snapshot);
  vx__free(p->lam_saved);
  vx__free(p);
}

vx_status vx_protocol_set_box(vx_protocol *p, vx_box_mode mode, double rate)
{
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_set_box: protocol is NULL");
  if (mode != VX_BOX_FIXED && mode != VX_BOX_PURE_SHEAR && mode != VX_BOX_SIMPLE_SHEAR)
    return vx__fail(VX_ERR_INVALID_ARG, "unknown box mode %d", (int)mode);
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

vx_status vx_protocol_set_delta_lambda(vx_protocol *p, double dl)
{
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_set_delta_lambda: protocol is NULL");
  if (!(dl >= 0) || !isfinite(dl))
    return vx__fail(VX_ERR_INVALID_ARG, "delta_lambda = %g must be finite and >= 0", dl);
  p->delta_lambda = dl;
  p->opt.delta_lambda = dl;
  return VX_OK;
}

vx_status vx_protocol_set_observer(vx_protocol *p, vx_observer_fn fn, void *ctx)
{
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_set_observer: protocol is NULL");
  p->hooks[0].fn = fn;
  p->hooks[0].ctx = ctx;
  if (p->nhooks < 1) p->nhooks = 1;
  p->started = 0;
  return VX_OK;
}

vx_status vx__protocol_add_hook(vx_protocol *p, vx_observer_fn fn, void *ctx)
{
  if (p->nhooks < 1) p->nhooks = 1; /* slot 0 is the user observer */
  if (p->nhooks >= VX_MAX_HOOKS)
    return vx__fail(VX_ERR_INVALID_ARG, "at most %d observers can be attached",
                    VX_MAX_HOOKS - 1);
  p->hooks[p->nhooks].fn = fn;
  p->hooks[p->nhooks].ctx = ctx;
  p->nhooks++;
  p->started = 0;
  return VX_OK;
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

static void vx__fill_obs(const vx_protocol *p, vx_observables *o)
{
  double s[4];
  memset(o, 0, sizeof *o);
  o->time = p->time;
  o->step = p->step;
  o->lx = p->net->h[0];
  o->ly = p->net->h[3];
  o->skew = p->net->h[1];
  o->rho = p->rho;
  o->gamma = p->gamma;
  o->energy = vx__energy(p->net);
  vx__stress(p->net, s);
  o->stress.xx = s[0];
  o->stress.xy = s[1];
  o->stress.yx = s[2];
  o->stress.yy = s[3];
  o->shear_stress.xx = 0.5 * (s[0] - s[3]);
  o->shear_stress.xy = 0.5 * (s[1] + s[2]);
  o->counts = p->counts;
  o->solver = p->last_stats;
  o->substeps = p->last_substeps;
  o->relaxations = p->last_relaxations;
  vx__shape_observables(p->net, o); /* since 0.3: shape.c */
}

vx_status vx_protocol_observables(const vx_protocol *p, vx_observables *obs)
{
  if (!p || !obs) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_observables: NULL argument");
  vx__fill_obs(p, obs);
  return VX_OK;
}

/* Call every observer; the first error aborts. The observables are only
 * computed when some observer is installed. */
static vx_status vx__notify(vx_protocol *p, vx_phase phase)
{
  vx_observables o;
  int i, any = 0;
  double t0 = vx__now();
  vx_status st = VX_OK;
  for (i = 0; i < p->nhooks; i++)
    if (p->hooks[i].fn) any = 1;
  if (!any) return VX_OK;
  vx__fill_obs(p, &o);
  for (i = 0; i < p->nhooks && st == VX_OK; i++)
    if (p->hooks[i].fn) st = p->hooks[i].fn(p->hooks[i].ctx, p->net, phase, &o);
  p->t_observers += vx__now() - t0;
  return st;
}

/* paper Eq. 2: exact Ornstein-Uhlenbeck step of every bond tension,
 * Lambda <- Lambda0 + (Lambda - Lambda0) e^{-dt/tau}
 *           + DeltaLambda sqrt(1 - e^{-2 dt/tau}) xi   (physics.md 5.1) */
static void vx__ou_step(vx_protocol *p, double dt)
{
  double a = exp(-dt / p->opt.tau), b = p->delta_lambda * sqrt(1.0 - a * a);
  size_t i;
  vx_network *net = p->net;
  if (b == 0 && a == 1) return;
  for (i = 0; i < net->nb; i++) {
    double xi = b > 0 ? gsl_ran_gaussian_ziggurat(p->rng, 1.0) : 0.0;
    net->tension[i] = p->lambda0 + (net->tension[i] - p->lambda0) * a + b * xi;
  }
}


/* Uniform [0, 1) from the protocol's generator, for the topology module. */
static double vx__uniform(void *ctx) { return gsl_rng_uniform((gsl_rng *)ctx); }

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
  vx_status st = vx_solver_relax(p->solver, p->net, &p->last_stats);
  p->t_solver += vx__now() - t0;
  p->last_relaxations++;
  return st;
}

/* One round of topology changes at fixed positions, in the order the
 * triangulation analyser needs (triangles.md 6.4, 9): extrusions (E), then
 * T1 merges and splits (T), then the divisions that keep the cell number
 * constant (C, paper App. A), each class followed by its own
 * VX_PHASE_TOPOLOGY notification. */
static vx_status vx__topology_round(vx_protocol *p, double time, int *changed)
{
  vx_topology_options o = p->opt.topo;
  vx_status st;
  size_t k, extruded = 0, cell;
  int ch;
  double t0 = vx__now();
  *changed = 0;
  /* the tension of new bonds follows the protocol's noise */
  o.lambda0 = p->lambda0;
  o.delta_lambda = p->delta_lambda;
  if (o.a_min > 0) {
    int any = 0;
    for (cell = 0; cell < p->net->nc && !any; cell++)
      if (vx_network_cell_area(p->net, cell) < o.a_min) any = 1;
    if (any) {
      vx_topology_options e = o;
      e.l_t1 = 0;
      e.constant_cell_number = 0;
      extruded = p->counts.extrusions;
      st = vx_topology_apply(p->net, &e, vx__uniform, p->rng, time, &p->counts, &ch);
      if (st != VX_OK) goto out;
      extruded = p->counts.extrusions - extruded;
      if (ch) {
        *changed = 1;
        p->t_topology += vx__now() - t0;
        if ((st = vx__notify(p, VX_PHASE_TOPOLOGY)) != VX_OK) return st;
        t0 = vx__now();
      }
    }
  }
  {
    vx_topology_options t = o;
    t.a_min = 0;
    st = vx_topology_apply(p->net, &t, vx__uniform, p->rng, time, &p->counts, &ch);
    if (st != VX_OK) goto out;
    if (ch) {
      *changed = 1;
      p->t_topology += vx__now() - t0;
      if ((st = vx__notify(p, VX_PHASE_TOPOLOGY)) != VX_OK) return st;
      t0 = vx__now();
    }
  }
  if (o.constant_cell_number && extruded > 0) {
    /* one uniformly chosen cell divides per extrusion, along a new bond
     * through its centroid at an angle uniform in [0, pi) (paper App. A);
     * a cell that cannot be cut at that angle is redrawn */
    for (k = 0; k < extruded; k++) {
      int tries;
      for (tries = 0; tries < 100; tries++) {
        size_t c0 = (size_t)(gsl_rng_uniform(p->rng) * (double)p->net->nc);
        double angle = 3.14159265358979323846 * gsl_rng_uniform(p->rng);
        double lam = p->lambda0 + (p->delta_lambda > 0 ? gsl_ran_gaussian_ziggurat(p->rng, p->delta_lambda) : 0);
        st = vx_network_divide(p->net, c0 < p->net->nc ? c0 : p->net->nc - 1, angle, lam, time);
        if (st == VX_OK) break;
        if (st == VX_ERR_NOMEM) goto out;
      }
      if (st != VX_OK) goto out;
      p->counts.divisions++;
    }
    *changed = 1;
    p->t_topology += vx__now() - t0;
    return vx__notify(p, VX_PHASE_TOPOLOGY);
  }
  st = VX_OK;
out:
  p->t_topology += vx__now() - t0;
  return st;
}

/* VX_DYNAMICS_OVERDAMPED (overdamped.c, docs/protocol.md "Dynamics"):
 * instead of force balance, integrate xi dR/dt = -dW/dR over the sub-step;
 * a bond falling below l_t1 or a cell below a_min interrupts the
 * integration for one topology round at that instant. */
static vx_status vx__overdamped_substep(vx_protocol *p, double dt)
{
  double left = dt, h = p->opt.integrator_dt;
  double ka = p->net->mech.K * p->net->mech.A0;
  vx_status st;
  if (h == 0) h = VX_AUTO_STEP_FRACTION * p->opt.friction / (ka > 0 ? ka : 1.0);
  while (left > 0) {
    double adv, t0 = vx__now();
    int stopped, changed;
    st = vx__overdamped_integrate(p->net, p->opt.friction, h, left,
                                  p->opt.topology ? p->opt.topo.l_t1 : 0,
                                  p->opt.topology ? p->opt.topo.a_min : 0, &adv, &stopped,
                                  &p->last_stats);
    p->t_solver += vx__now() - t0;
    p->last_relaxations++;
    if (st != VX_OK) return st;
    left = stopped ? left - adv : 0;
    if ((st = vx__notify(p, VX_PHASE_RELAXED)) != VX_OK) return st;
    if (p->opt.topology && (st = vx__topology_round(p, p->time + dt - left, &changed)) != VX_OK)
      return st;
  }
  return VX_OK;
}

/* One sub-step: box, force balance, topology rounds. */
static vx_status vx__substep(vx_protocol *p, double dt)
{
  vx_status st;
  int round;
  double t0 = vx__now();
  st = vx__box_step(p, dt);
  p->t_box += vx__now() - t0;
  if (st != VX_OK) return st;
  if (p->opt.dynamics == VX_DYNAMICS_OVERDAMPED) return vx__overdamped_substep(p, dt);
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
  for (round = 0; round < p->opt.max_topology_rounds; round++) {
    int changed = 0;
    vx_status ts = vx__topology_round(p, p->time + dt, &changed);
    if (ts != VX_OK) return ts;
    if (!changed) return st;
    st = vx__relax(p);
    if (st != VX_OK && st != VX_ERR_NOT_CONVERGED) return st;
    if ((ts = vx__notify(p, VX_PHASE_RELAXED)) != VX_OK) return ts;
  }
  return st == VX_OK ? vx__fail(VX_ERR_NOT_CONVERGED,
                                "topology changes did not settle in %d rounds at t = %g",
                                p->opt.max_topology_rounds, p->time + dt)
                     : st;
}

/* Swap the contents of two networks (the caller's handle stays valid). */
static void vx__swap_networks(vx_network *a, vx_network *b)
{
  vx_network t = *a;
  *a = *b;
  *b = t;
}

/* Save the restorable part of the protocol state. */
typedef struct {
  double rho, gamma;
  vx_event_counts counts;
} vx_protocol_mark;

vx_status vx_protocol_step(vx_protocol *p)
{
  vx_status st;
  double dt, t0;
  int depth, n = 1, k;
  vx_protocol_mark mark;
  double *lam_before;
  if (!p) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_step: protocol is NULL");
  dt = p->opt.dt;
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
  lam_before = p->lam_saved;
  memcpy(lam_before, p->net->tension, p->net->nb * sizeof(double));
  t0 = vx__now();
  vx__ou_step(p, dt);
  p->t_tensions += vx__now() - t0;
  /* snapshot for sub-stepping / failure: the last balanced state (with
   * the new tensions) */
  vx_network_destroy(p->snapshot);
  p->snapshot = NULL;
  if ((st = vx_network_clone(&p->snapshot, p->net)) != VX_OK) {
    memcpy(p->net->tension, lam_before, p->net->nb * sizeof(double));
    return st;
  }
  mark.rho = p->rho;
  mark.gamma = p->gamma;
  mark.counts = p->counts;
  for (depth = 0; depth <= p->opt.max_substep_depth; depth++) {
    n = 1 << depth;
    p->last_relaxations = 0;
    for (k = 0, st = VX_OK; k < n && st == VX_OK; k++) st = vx__substep(p, dt / n);
    if (st == VX_OK) break;
    if (st == VX_ERR_NOMEM || depth == p->opt.max_substep_depth) break;
    /* an unstable overdamped integration is not cured by shorter steps of
     * the protocol (the Euler step is set by integrator_dt) */
    if (st == VX_ERR_NUMERIC && p->opt.dynamics == VX_DYNAMICS_OVERDAMPED) break;
    /* undo and retry with twice as many sub-steps */
    vx__swap_networks(p->net, p->snapshot);
    vx_network_destroy(p->snapshot);
    p->snapshot = NULL;
    p->rho = mark.rho;
    p->gamma = mark.gamma;
    p->counts = mark.counts;
    {
      vx_status cs = vx_network_clone(&p->snapshot, p->net);
      if (cs != VX_OK) {
        memcpy(p->net->tension, lam_before, p->net->nb * sizeof(double));
            return cs;
      }
    }
  }
  if (st != VX_OK) {
    char msg[512];
    snprintf(msg, sizeof msg, "%s", vx_last_error());
    vx__swap_networks(p->net, p->snapshot);
    memcpy(p->net->tension, lam_before, p->net->nb * sizeof(double));
    p->rho = mark.rho;
    p->gamma = mark.gamma;
    p->counts = mark.counts;
    return vx__fail(st, "step at t = %g failed with %d sub-steps (network restored to the last "
                        "balanced state): %s",
                    p->time, n, msg);
  }
  p->last_substeps = n;
  p->step++;
  p->time = p->t_origin + (double)p->step * dt;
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
