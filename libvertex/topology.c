/* Topology changes (docs/physics.md section 5.4): T1 transitions as a merge
 * of a short bond followed by the force test of every split of the merged
 * vertex (paper App. A "T1 transitions"), extrusion and division (App. A
 * "Constant cell-number ensemble"), and the network's event log
 * (docs/topology.md).
 *
 * Every operation is done on a copy of the network and validated with the
 * full invariant check before it is kept; a pass of vx_topology_apply()
 * works on one more copy that replaces the caller's state only when the
 * whole pass succeeded. So a rejected operation or a failure (out of
 * memory, bad random number) never leaves a half-changed network. */
#include "geometry.h"
#include "topology_edit.h"

#include <math.h>
#include <string.h>

/* Defaults of vx_topology_options (docs/topology.md: the T1 rate is
 * insensitive to l_T1 in [0.005, 0.02]; examples/t1_thresholds.c). */
#define VX_TOPO_L_T1 0.01
#define VX_TOPO_L_NEW 0.02
#define VX_TOPO_A_MIN 0.02

/* Random (cell, angle) draws before a constant-cell-number division gives
 * up; a cut fails only for a cell whose centroid lies outside it. */
#define VX_DIVISION_ATTEMPTS 64

static const double vx__pi = 3.14159265358979323846;

void vx_topology_options_init(vx_topology_options *opts)
{
  static const vx_topology_options defaults = {
      .struct_size = sizeof(vx_topology_options), .l_t1 = VX_TOPO_L_T1, .l_new = VX_TOPO_L_NEW,
      .a_min = VX_TOPO_A_MIN, .constant_cell_number = 1, .lambda0 = VX_TABLE1_LAMBDA0,
      .delta_lambda = VX_TABLE1_DELTA_LAMBDA};
  if (vx__struct_init(opts, sizeof *opts)) *opts = defaults;
}

vx_status vx__topology_options_validate(const vx_topology_options *o)
{
  vx_status st = vx__struct_size_check(NULL, "vx_topology_options", o->struct_size,
                                       sizeof(vx_topology_options), 0);
  if (st != VX_OK) return st;
  if (!isfinite(o->l_t1) || !(o->l_t1 >= 0))
    return vx__fail(VX_ERR_INVALID_ARG, "topology l_t1 = %g must be finite and >= 0", o->l_t1);
  if (!isfinite(o->l_new) || !(o->l_new > o->l_t1) || !(o->l_new > 0))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "topology l_new = %g must be finite, > 0 and > l_t1 = %g (else a new bond "
                    "would be merged again at once)",
                    o->l_new, o->l_t1);
  if (!isfinite(o->a_min) || !(o->a_min >= 0))
    return vx__fail(VX_ERR_INVALID_ARG, "topology a_min = %g must be finite and >= 0", o->a_min);
  if (o->constant_cell_number != 0 && o->constant_cell_number != 1)
    return vx__fail(VX_ERR_INVALID_ARG, "topology constant_cell_number = %d must be 0 or 1",
                    o->constant_cell_number);
  if (!isfinite(o->lambda0))
    return vx__fail(VX_ERR_INVALID_ARG, "topology lambda0 = %g must be finite", o->lambda0);
  if (!isfinite(o->delta_lambda) || !(o->delta_lambda >= 0))
    return vx__fail(VX_ERR_INVALID_ARG, "topology delta_lambda = %g must be finite and >= 0",
                    o->delta_lambda);
  return VX_OK;
}

const char *vx_event_type_name(vx_event_type type)
{
  switch (type) {
  case VX_EVENT_T1: return "t1";
  case VX_EVENT_T1_REVERTED: return "t1_reverted";
  case VX_EVENT_EXTRUSION: return "extrusion";
  case VX_EVENT_DIVISION: return "division";
  case VX_EVENT_MERGE: return "merge";
  case VX_EVENT_SPLIT: return "split";
  }
  return "unknown";
}

/* ---------------------------------------------------------------------- */
/* One pass                                                                 */

/* Skip lists of one pass (operations found impossible), by stable id. */
typedef struct vx__skip {
  long *id;      /* 2 n ids: (cell id, 0) or the vertex ids of a bond */
  size_t n, cap; /* pairs; capacity in ids */
} vx__skip;

static int vx__skip_has(const vx__skip *s, long a, long b)
{
  size_t i;
  for (i = 0; i < s->n; i++)
    if (s->id[2 * i] == a && s->id[2 * i + 1] == b) return 1;
  return 0;
}

static vx_status vx__skip_add(vx__skip *s, long a, long b)
{
  if (!VX_RESERVE(s->id, s->cap, 2 * s->n + 2))
    return vx__fail(VX_ERR_NOMEM, "out of memory in a topology pass");
  s->id[2 * s->n] = a;
  s->id[2 * s->n + 1] = b;
  s->n++;
  return VX_OK;
}

/* Replace *work by the result of an operation on a copy, if it succeeds;
 * returns VX_OK also when the operation was impossible (*ok = 0). */
typedef enum { VX__OP_MERGE, VX__OP_EXTRUDE, VX__OP_DIVIDE } vx__opkind;

static vx_status vx__attempt(vx_network **work, vx__opkind kind, size_t arg, double angle,
                             double tension, double time, vx__evbuf *log, int *ok)
{
  vx_network *t = NULL;
  vx_event ev;
  vx_status st;
  *ok = 0;
  if ((st = vx_network_clone(&t, *work)) != VX_OK) return st;
  switch (kind) {
  case VX__OP_MERGE: st = vx__op_merge(t, (int)arg, time, &ev); break;
  case VX__OP_EXTRUDE: st = vx__op_extrude(t, arg, time, &ev, NULL); break;
  default: st = vx__op_divide(t, arg, angle, tension, time, &ev); break;
  }
  if (st == VX_OK) st = vx__evbuf_push(log, &ev);
  if (st != VX_OK) {
    vx_network_destroy(t);
    return (st == VX_ERR_INVALID_ARG || st == VX_ERR_TOPOLOGY) ? VX_OK : st;
  }
  vx_network_destroy(*work);
  *work = t;
  *ok = 1;
  return VX_OK;
}

/* The smallest cell below area amin (extrusions) or the shortest bond
 * below length lmin (merges) that is not in the skip list, with the ids
 * that name it there; n (the cell or bond count) if there is none. */
static size_t vx__smallest_cell(const vx_network *w, double amin, const vx__skip *skip, long id[2])
{
  size_t c, best = w->nc;
  for (c = 0; c < w->nc; c++) {
    double a = vx__cell_area(w, c);
    if (a < amin && !vx__skip_has(skip, w->cid[c], 0)) {
      amin = a;
      best = c;
    }
  }
  if (best < w->nc) {
    id[0] = w->cid[best];
    id[1] = 0;
  }
  return best;
}

static size_t vx__shortest_bond(const vx_network *w, double lmin, const vx__skip *skip, long id[2])
{
  size_t b, best = w->nb;
  for (b = 0; b < w->nb; b++) {
    int m = w->bond_v[2 * b], n = w->bond_v[2 * b + 1];
    double len = vx__bond_length(w, b);
    if (len < lmin && !vx__skip_has(skip, w->vid[m], w->vid[n])) {
      lmin = len;
      best = b;
    }
  }
  if (best < w->nb) {
    id[0] = w->vid[w->bond_v[2 * best]];
    id[1] = w->vid[w->bond_v[2 * best + 1]];
  }
  return best;
}

/* Extrusions (kind VX__OP_EXTRUDE, cells below a_min) or merges
 * (VX__OP_MERGE, bonds below l_t1): operate on the smallest one until none
 * is left below the threshold; one found impossible is skipped for the rest
 * of the pass. *done counts the operations made. */
static vx_status vx__stage_threshold(vx_network **work, vx__opkind kind, double threshold,
                                     double time, vx__evbuf *log, size_t *done)
{
  vx__skip skip = {0};
  vx_status st = VX_OK;
  for (;;) {
    long id[2] = {0, 0}; /* set with best below */
    int ok;
    size_t best = kind == VX__OP_EXTRUDE ? vx__smallest_cell(*work, threshold, &skip, id)
                                         : vx__shortest_bond(*work, threshold, &skip, id);
    if (best == (kind == VX__OP_EXTRUDE ? (*work)->nc : (*work)->nb)) break;
    if ((st = vx__attempt(work, kind, best, 0, 0, time, log, &ok)) != VX_OK) break;
    if (ok) (*done)++;
    else if ((st = vx__skip_add(&skip, id[0], id[1])) != VX_OK) break;
  }
  vx__free(skip.id);
  return st;
}

static vx_status vx__stage_splits(vx_network **work, const vx_topology_options *o,
                                  const vx_random *rng, double time, vx__evbuf *log,
                                  vx_event_counts *cnt)
{
  size_t v = 0;
  vx_status st = VX_OK;
  int *deg = NULL;
  while (v < (*work)->nv) {
    vx_network *w = *work;
    size_t b;
    int done;
    /* degrees once per split (not per vertex): the next high-order vertex */
    vx__free(deg);
    deg = vx__calloc(w->nv + 1, sizeof(int));
    if (!deg) {
      st = vx__fail(VX_ERR_NOMEM, "out of memory in a topology pass");
      break;
    }
    for (b = 0; b < 2 * w->nb; b++) deg[w->bond_v[b]]++;
    while (v < w->nv && deg[v] < 4) v++;
    if (v == w->nv) break;
    if ((st = vx__try_split(work, (int)v, o, rng, time, log, cnt, &done)) != VX_OK) break;
    if (!done) v++; /* a split vertex may still be high-order: test it again */
  }
  vx__free(deg);
  return st;
}

static vx_status vx__stage_divisions(vx_network **work, size_t ndiv, const vx_topology_options *o,
                                     const vx_random *rng, double time, vx__evbuf *log,
                                     vx_event_counts *cnt)
{
  size_t i;
  vx_status st;
  for (i = 0; i < ndiv; i++) {
    int attempt, ok = 0;
    for (attempt = 0; attempt < VX_DIVISION_ATTEMPTS && !ok; attempt++) {
      double uc = 0, ua = 0, tension = 0; /* set by the draws below */
      size_t c;
      if ((st = vx__random_uniform(rng, "a division", &uc)) != VX_OK ||
          (st = vx__random_uniform(rng, "a division", &ua)) != VX_OK ||
          (st = vx__new_tension(rng, o, &tension)) != VX_OK)
        return st;
      c = (size_t)(uc * (double)(*work)->nc);
      if (c >= (*work)->nc) c = (*work)->nc - 1;
      /* paper App. A: angle uniform in [0, pi) */
      if ((st = vx__attempt(work, VX__OP_DIVIDE, c, ua * vx__pi, tension, time, log, &ok)) !=
          VX_OK)
        return st;
    }
    if (!ok)
      return vx__fail(VX_ERR_TOPOLOGY, "no cell could be divided in %d random attempts",
                      VX_DIVISION_ATTEMPTS);
    cnt->divisions++;
  }
  return VX_OK;
}

/* Anything for a pass to do? (cheap scan before copying the network) */
static int vx__pass_needed(const vx_network *net, const vx_topology_options *o)
{
  size_t c, b;
  int *deg;
  int need = 0;
  if (vx__any_area_below(net, o->a_min) || vx__any_bond_below(net, o->l_t1)) return 1;
  deg = vx__calloc(net->nv + 1, sizeof(int));
  if (!deg) return 1; /* let the pass report the memory failure */
  for (b = 0; b < 2 * net->nb; b++) deg[net->bond_v[b]]++;
  for (c = 0; c < net->nv && !need; c++) need = deg[c] >= 4;
  vx__free(deg);
  return need;
}

static void vx__counts_add(vx_event_counts *to, const vx_event_counts *c)
{
  to->t1 += c->t1;
  to->t1_reverted += c->t1_reverted;
  to->extrusions += c->extrusions;
  to->divisions += c->divisions;
  to->merges += c->merges;
  to->splits += c->splits;
}

vx_event_class vx_event_type_class(vx_event_type type)
{
  switch (type) {
  case VX_EVENT_EXTRUSION: return VX_EVENT_CLASS_EXTRUSION;
  case VX_EVENT_DIVISION: return VX_EVENT_CLASS_DIVISION;
  default: return VX_EVENT_CLASS_T1;
  }
}

/* State of one pass: the working copy, the events and counts not yet
 * committed to the caller's network, and the class report. */
typedef struct vx__pass {
  vx_network *net, *work;
  vx__evbuf log;
  vx_event_counts cnt;
  vx_event_counts *counts;
  vx_topology_class_fn on_class;
  void *ctx;
  size_t committed; /* events this pass committed at class ends */
} vx__pass;

/* Make the working copy (once per class after a commit). */
static vx_status vx__pass_work(vx__pass *ps)
{
  return ps->work ? VX_OK : vx__work_clone(ps->net, &ps->work);
}

/* Make the uncommitted events the caller's state: the network, its log and
 * the counts. */
static vx_status vx__pass_commit(vx__pass *ps)
{
  vx_status st;
  if (ps->log.n == 0) {
    vx_network_destroy(ps->work);
    ps->work = NULL;
    return VX_OK;
  }
  st = vx__commit(ps->net, ps->work, ps->log.ev, ps->log.n);
  ps->work = NULL; /* consumed by vx__commit, also on failure */
  if (st != VX_OK) return st;
  ps->committed += ps->log.n;
  ps->log.n = 0;
  if (ps->counts) vx__counts_add(ps->counts, &ps->cnt);
  memset(&ps->cnt, 0, sizeof ps->cnt);
  return VX_OK;
}

/* End of a class: with a class callback, commit the class and report it. */
static vx_status vx__pass_class_end(vx__pass *ps, vx_event_class cls)
{
  size_t n = ps->log.n;
  vx_status st;
  if (!ps->on_class || n == 0) return VX_OK;
  if ((st = vx__pass_commit(ps)) != VX_OK) return st;
  if ((st = ps->on_class(ps->ctx, ps->net, cls, ps->net->log.n_events - n, n)) != VX_OK)
    return vx__fail(st, "vx_topology_pass: the report of event class %d stopped the pass (%s): %s",
                    (int)cls, vx_status_string(st), vx_last_error());
  return VX_OK;
}

/* A T1 class whose merges all split back the way they came (and nothing
 * else changed since the last commit) leaves the topology it found: give
 * it back its indices too, so that solvers keep their pattern and factor
 * (topology_layout.c). */
static vx_status vx__pass_reverted_layout(vx__pass *ps)
{
  const vx_event_counts *c = &ps->cnt;
  int restored;
  if (c->t1_reverted == 0 || c->t1_reverted != c->merges || c->t1 || c->splits ||
      c->extrusions || c->divisions)
    return VX_OK;
  return vx__layout_restore(ps->work, ps->net, &restored);
}

/* The classes of a pass in the order the triangulation analyser books them
 * (docs/triangles.md section 9, step 4): extrusions, the T1 class (merges, then
 * splits of every high-order vertex, extrusion vertices included), and the
 * divisions that keep the cell number constant. */
static vx_status vx__pass_run(vx__pass *ps, const vx_topology_options *o, const vx_random *rng,
                              double time)
{
  size_t extruded = 0;
  vx_status st;
  if (o->a_min > 0) {
    if ((st = vx__pass_work(ps)) != VX_OK ||
        (st = vx__stage_threshold(&ps->work, VX__OP_EXTRUDE, o->a_min, time, &ps->log,
                                    &ps->cnt.extrusions)) != VX_OK)
      return st;
    extruded = ps->cnt.extrusions;
    if ((st = vx__pass_class_end(ps, VX_EVENT_CLASS_EXTRUSION)) != VX_OK) return st;
  }
  if ((st = vx__pass_work(ps)) != VX_OK) return st;
  if (o->l_t1 > 0 && (st = vx__stage_threshold(&ps->work, VX__OP_MERGE, o->l_t1, time, &ps->log,
                                               &ps->cnt.merges)) != VX_OK)
    return st;
  if ((st = vx__stage_splits(&ps->work, o, rng, time, &ps->log, &ps->cnt)) != VX_OK ||
      (st = vx__pass_reverted_layout(ps)) != VX_OK ||
      (st = vx__pass_class_end(ps, VX_EVENT_CLASS_T1)) != VX_OK)
    return st;
  if (o->constant_cell_number && extruded > 0) {
    if ((st = vx__pass_work(ps)) != VX_OK ||
        (st = vx__stage_divisions(&ps->work, extruded, o, rng, time, &ps->log, &ps->cnt)) !=
            VX_OK ||
        (st = vx__pass_class_end(ps, VX_EVENT_CLASS_DIVISION)) != VX_OK)
      return st;
  }
  return VX_OK;
}

static vx_status vx__topology_pass(vx_network *net, const vx_topology_options *opts,
                                   const vx_random *random, double time,
                                   vx_topology_class_fn on_class, void *ctx,
                                   vx_event_counts *counts, int *changed, const char *fn,
                                   int check)
{
  vx_topology_options o;
  vx__pass ps;
  vx_status st;
  int have_uniform = random && random->uniform;
  int have_normal = have_uniform || (random && random->gaussian);
  if (changed) *changed = 0;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "%s: net is NULL", fn);
  if (opts) o = *opts;
  else vx_topology_options_init(&o);
  if (opts && (st = vx__topology_options_validate(opts)) != VX_OK) return st;
  if (!isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: time %g is not finite", fn, time);
  if ((o.delta_lambda > 0 && !have_normal) ||
      (o.constant_cell_number && o.a_min > 0 && !have_uniform))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: random numbers are needed (delta_lambda = %g, constant_cell_number = "
                    "%d, a_min = %g) but the random source has %s",
                    fn, o.delta_lambda, o.constant_cell_number, o.a_min,
                    have_normal ? "no uniform callback" : "no callback");
  if (check && (st = vx__network_check(net)) != VX_OK) return st;
  if (!vx__pass_needed(net, &o)) return VX_OK;
  memset(&ps, 0, sizeof ps);
  ps.net = net;
  ps.counts = counts;
  ps.on_class = on_class;
  ps.ctx = ctx;
  st = vx__pass_run(&ps, &o, random, time);
  if (st == VX_OK) st = vx__pass_commit(&ps);
  vx_network_destroy(ps.work);
  vx__free(ps.log.ev);
  if (changed) *changed = ps.committed > 0;
  return st;
}

vx_status vx_topology_apply(vx_network *net, const vx_topology_options *opts,
                            vx_uniform_fn uniform, void *ctx, double time,
                            vx_event_counts *counts, int *changed)
{
  vx_random r;
  r.uniform = uniform;
  r.gaussian = NULL;
  r.ctx = ctx;
  return vx__topology_pass(net, opts, &r, time, NULL, NULL, counts, changed,
                           "vx_topology_apply", 1);
}

vx_status vx_topology_pass(vx_network *net, const vx_topology_options *opts,
                           const vx_random *random, double time, vx_topology_class_fn on_class,
                           void *ctx, vx_event_counts *counts, int *changed)
{
  return vx__topology_pass(net, opts, random, time, on_class, ctx, counts, changed,
                           "vx_topology_pass", 1);
}

/* ---------------------------------------------------------------------- */
/* Scripted operations                                                     */

vx_status vx_network_t1(vx_network *net, size_t bond, int turn, double length, double time)
{
  vx_network *work = NULL;
  vx_event ev;
  vx_status st;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_t1: net is NULL");
  if (bond >= net->nb)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_t1: bond %zu out of range (%zu bonds)", bond,
                    net->nb);
  if (turn != 1 && turn != -1)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_t1: turn = %d must be +1 or -1", turn);
  if (!isfinite(length) || !(length >= 0) || !isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_t1: length %g must be finite and >= 0, time "
                                        "%g finite",
                    length, time);
  if ((st = vx__work_clone(net, &work)) != VX_OK) return st;
  if ((st = vx__op_t1(work, (int)bond, turn, length, time, &ev)) != VX_OK) {
    vx_network_destroy(work);
    return st;
  }
  return vx__commit(net, work, &ev, 1);
}

vx_status vx_network_set_bond_length(vx_network *net, size_t bond, double length)
{
  vx_network *work = NULL;
  vx_status st;
  double l[2], len, e[2], P[2];
  int m, n, kb[2];
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_set_bond_length: net is NULL");
  if (bond >= net->nb)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_network_set_bond_length: bond %zu out of range (%zu bonds)", bond, net->nb);
  if (!isfinite(length) || !(length >= 0))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_network_set_bond_length: length %g must be finite and >= 0", length);
  m = net->bond_v[2 * bond];
  n = net->bond_v[2 * bond + 1];
  if (m == n)
    return vx__fail(VX_ERR_INVALID_ARG, "bond %zu joins vertex %d to its own periodic image",
                    bond, m);
  vx__bond_vector(net, (int)bond, l);
  len = hypot(l[0], l[1]);
  if (len > 0) {
    e[0] = l[0] / len;
    e[1] = l[1] / len;
  } else {
    /* zero length: the split direction, m taking its other bonds: the bond
     * m -> n points along -(sum of m's unit vectors - sum of n's) */
    size_t b;
    double u[2] = {0, 0}, nu;
    for (b = 0; b < net->nb; b++) {
      double lb[2], eb[2];
      if (b == bond) continue;
      vx__bond_vector(net, (int)b, lb);
      vx__unit(lb, eb);
      if (net->bond_v[2 * b] == m) u[0] += eb[0], u[1] += eb[1];
      if (net->bond_v[2 * b + 1] == m) u[0] -= eb[0], u[1] -= eb[1];
      if (net->bond_v[2 * b] == n) u[0] -= eb[0], u[1] -= eb[1];
      if (net->bond_v[2 * b + 1] == n) u[0] += eb[0], u[1] += eb[1];
    }
    nu = hypot(u[0], u[1]);
    if (!(nu > VX_DIRECTION_EPS))
      return vx__fail(VX_ERR_INVALID_ARG,
                      "bond %zu has zero length and no defined split direction", bond);
    e[0] = -u[0] / nu;
    e[1] = -u[1] / nu;
  }
  if ((st = vx__work_clone(net, &work)) != VX_OK) return st;
  P[0] = net->pos[2 * m] + 0.5 * l[0];
  P[1] = net->pos[2 * m + 1] + 0.5 * l[1];
  kb[0] = net->bond_k[2 * bond];
  kb[1] = net->bond_k[2 * bond + 1];
  vx__vertex_reframe(work, n, kb, -1);
  work->pos[2 * m] = P[0] - 0.5 * length * e[0];
  work->pos[2 * m + 1] = P[1] - 0.5 * length * e[1];
  work->pos[2 * n] = P[0] + 0.5 * length * e[0];
  work->pos[2 * n + 1] = P[1] + 0.5 * length * e[1];
  if ((st = vx__vertex_wrap(work, m)) != VX_OK || (st = vx__vertex_wrap(work, n)) != VX_OK ||
      (st = vx__edit_check(work)) != VX_OK) {
    if (st == VX_ERR_TOPOLOGY)
      vx__fail(VX_ERR_TOPOLOGY, "bond %zu at length %g would invert a cell: %s", bond, length,
               vx_last_error());
    vx_network_destroy(work);
    return st;
  }
  return vx__commit(net, work, NULL, 0);
}

vx_status vx_network_divide(vx_network *net, size_t cell, double angle, double tension,
                            double time)
{
  vx_network *work = NULL;
  vx_event ev;
  vx_status st;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_divide: net is NULL");
  if (cell >= net->nc)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_divide: cell %zu out of range (%zu cells)",
                    cell, net->nc);
  if (!isfinite(angle) || !isfinite(tension) || !isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_network_divide: angle %g, tension %g and time %g must be finite", angle,
                    tension, time);
  if ((st = vx__work_clone(net, &work)) != VX_OK) return st;
  if ((st = vx__op_divide(work, cell, angle, tension, time, &ev)) != VX_OK) {
    vx_network_destroy(work);
    return st;
  }
  return vx__commit(net, work, &ev, 1);
}

vx_status vx_network_extrude(vx_network *net, size_t cell, double time, size_t *vertex)
{
  vx_network *work = NULL;
  vx_event ev;
  vx_status st;
  int v = -1;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_extrude: net is NULL");
  if (cell >= net->nc)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_extrude: cell %zu out of range (%zu cells)",
                    cell, net->nc);
  if (!isfinite(time))
    return vx__fail(VX_ERR_INVALID_ARG, "vx_network_extrude: time %g is not finite", time);
  if ((st = vx__work_clone(net, &work)) != VX_OK) return st;
  if ((st = vx__op_extrude(work, cell, time, &ev, &v)) != VX_OK) {
    vx_network_destroy(work);
    return st;
  }
  if ((st = vx__commit(net, work, &ev, 1)) != VX_OK) return st;
  if (vertex) *vertex = (size_t)v;
  return VX_OK;
}

/* ---------------------------------------------------------------------- */
/* Accessors                                                               */

size_t vx_network_vertex_degree(const vx_network *net, size_t v)
{
  size_t b, d = 0;
  if (!net || v >= net->nv) return 0;
  for (b = 0; b < 2 * net->nb; b++)
    if (net->bond_v[b] == (int)v) d++;
  return d;
}

size_t vx_network_event_count(const vx_network *net) { return net ? net->log.n_events : 0; }

vx_status vx_network_event(const vx_network *net, size_t i, vx_event *ev)
{
  if (!net || !ev) return vx__fail(VX_ERR_INVALID_ARG, "vx_network_event: NULL argument");
  if (i >= net->log.n_events)
    return vx__fail(VX_ERR_INVALID_ARG, "event %zu out of range (%zu events)", i,
                    net->log.n_events);
  *ev = net->log.events[i];
  return VX_OK;
}

void vx_network_clear_events(vx_network *net)
{
  if (net) net->log.n_events = 0;
}

vx_status vx__topology_pass_trusted(vx_network *net, const vx_topology_options *opts,
                                    const vx_random *random, double time,
                                    vx_topology_class_fn on_class, void *ctx,
                                    vx_event_counts *counts, int *changed)
{
  return vx__topology_pass(net, opts, random, time, on_class, ctx, counts, changed,
                           "vx_topology_pass", 0);
}
