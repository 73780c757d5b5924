/* The triangulation analyser (docs/triangles.md; paper Sec. III A-B and
 * App. B; Merkel et al., PRE 95, 032401 (2017)): the state of one
 * triangulation of the network and the shear decomposition
 * V~ = DQ/Dt + T + C + E + D accumulated over a protocol run (as one of its
 * observers) or over vx_analyser_advance/_rearrange calls. Recorded frames
 * are in triangles_frames.c; the single triangle, the plan and the
 * integration of one interval in triangles_shape.c, triangles_plan.c and
 * triangles_integrate.c. */
#include "triangles_internal.h"
#include "vertex/protocol.h"
#include "vertex/topology.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

void vx_analyser_options_init(vx_analyser_options *o)
{
  static const vx_analyser_options defaults = {
      .struct_size = sizeof(vx_analyser_options), .integration = VX_INTEGRATION_GAUSS,
      .gauss_points = VX_TRI_DEFAULT_GAUSS_POINTS, .substeps = VX_TRI_DEFAULT_SUBSTEPS,
      .frame_substeps = VX_TRI_DEFAULT_FRAME_SUBSTEPS, .fine_strain = VX_TRI_DEFAULT_FINE_STRAIN,
      .max_fine_substeps = VX_TRI_DEFAULT_MAX_FINE};
  if (vx__struct_init(o, sizeof *o)) *o = defaults;
}

static vx_status vx__options_validate(const vx_analyser_options *o)
{
  vx_status st = vx__struct_size_check(NULL, "vx_analyser_options", o->struct_size,
                                       sizeof(vx_analyser_options), 0);
  if (st != VX_OK) return st;
  if (o->integration != VX_INTEGRATION_GAUSS && o->integration != VX_INTEGRATION_FIRST_ORDER)
    return vx__fail(VX_ERR_INVALID_ARG, "unknown integration scheme %d", (int)o->integration);
  if (o->gauss_points < 1 || o->gauss_points > VX_TRI_MAX_GAUSS_POINTS)
    return vx__fail(VX_ERR_INVALID_ARG, "gauss_points = %d must be in [1, %d]", o->gauss_points,
                    VX_TRI_MAX_GAUSS_POINTS);
  if (o->substeps < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "substeps = %d must be >= 1", o->substeps);
  if (o->frame_substeps < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "frame_substeps = %d must be >= 1", o->frame_substeps);
  if (!(o->fine_strain > 0) || !isfinite(o->fine_strain))
    return vx__fail(VX_ERR_INVALID_ARG, "fine_strain = %g must be finite and > 0", o->fine_strain);
  if (o->max_fine_substeps < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "max_fine_substeps = %d must be >= 1",
                    o->max_fine_substeps);
  return VX_OK;
}

static void vx__swap_plans(vx__plan *a, vx__plan *b)
{
  vx__plan t = *a;
  *a = *b;
  *b = t;
}

static void vx__swap_geoms(vx__geom *a, vx__geom *b)
{
  vx__geom t = *a;
  *a = *b;
  *b = t;
}

static size_t vx__log_count(const vx_network *net) { return net->log.n_events; }

/* Build plan_tmp and geom_tmp for @p net (the state is not touched). */
vx_status vx__tri_build_tmp(vx_analyser *a, const vx_network *net)
{
  vx_status st;
  if ((st = vx__tri_plan_build(&a->plan_tmp, a->kind, net)) != VX_OK) return st;
  if ((st = vx__tri_geom_build(&a->geom_tmp, &a->plan_tmp, net)) != VX_OK) return st;
  return vx__tri_geom_check(&a->geom_tmp);
}

/* Make geom_tmp (on plan_tmp if @p new_plan) the current state. */
void vx__tri_commit(vx_analyser *a, const vx_network *net, int new_plan, const double q[2],
                    double w, size_t ninv)
{
  if (new_plan) vx__swap_plans(&a->plan, &a->plan_tmp);
  vx__swap_geoms(&a->geom, &a->geom_tmp);
  a->s.q[0] = q[0];
  a->s.q[1] = q[1];
  a->s.w = w;
  a->s.ntri = a->geom.ntri;
  a->s.ninv = ninv;
  a->s.version = net->topology_version;
  a->s.log_seen = vx__log_count(net);
  a->st.triangles = a->geom.ntri;
  a->st.inverted = ninv;
  if (ninv > a->st.max_inverted) a->st.max_inverted = ninv;
}

vx_status vx_analyser_create_with_options(vx_analyser **out, vx_triangulation kind,
                                          const vx_network *net, const vx_analyser_options *opts)
{
  vx_analyser *a;
  vx_status st;
  double q[2], w;
  size_t ninv;
  if (!out) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_create: out is NULL");
  *out = NULL;
  if (!net) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_create: network is NULL");
  if (kind != VX_TRIANGULATION_DUAL && kind != VX_TRIANGULATION_SUBCELLULAR)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "unknown triangulation %d (VX_TRIANGULATION_DUAL or VX_TRIANGULATION_SUBCELLULAR)",
                    (int)kind);
  if (opts && (st = vx__options_validate(opts)) != VX_OK) return st;
  if ((st = vx_network_check(net)) != VX_OK) return st;
  a = vx__calloc(1, sizeof *a);
  if (!a) return vx__fail(VX_ERR_NOMEM, "out of memory allocating an analyser");
  a->kind = kind;
  if (opts) a->opt = *opts;
  else vx_analyser_options_init(&a->opt);
  a->opt.struct_size = sizeof a->opt;
  if ((st = vx__tri_build_tmp(a, net)) != VX_OK) {
    vx_analyser_destroy(a);
    return st;
  }
  vx__tri_mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, q, &ninv);
  vx__tri_commit(a, net, 1, q, w, ninv);
  a->s.q_init[0] = q[0];
  a->s.q_init[1] = q[1];
  a->cp_step = -1;
  *out = a;
  return VX_OK;
}

vx_status vx_analyser_create(vx_analyser **out, vx_triangulation kind, const vx_network *net)
{
  return vx_analyser_create_with_options(out, kind, net, NULL);
}

void vx_analyser_destroy(vx_analyser *a)
{
  if (!a) return;
  vx__tri_plan_free(&a->plan);
  vx__tri_plan_free(&a->plan_tmp);
  vx__tri_geom_free(&a->geom);
  vx__tri_geom_free(&a->geom_tmp);
  vx__free(a->cp_e);
  vx__free(a->cp_x0);
  vx__free(a->work.nfine);
  vx__free(a->work.qs);
  vx__free(a);
}

vx_triangulation vx_analyser_kind(const vx_analyser *a)
{
  return a ? a->kind : (vx_triangulation)0;
}

void vx__tri_add_incr(vx__sums *s, const vx__incr *inc)
{
  int i;
  s->rot += inc->rot;
  for (i = 0; i < 2; i++) {
    s->total[i] += inc->total[i];
    s->cor[i] += inc->cor[i];
    s->crc[i] += inc->crc[i];
    s->cagc[i] += inc->cagc[i];
    s->inv[i] += inc->inv[i];
  }
}

/* Continuous update to @p net (same topology as the state). */
static vx_status vx__advance(vx_analyser *a, const vx_network *net, double time)
{
  vx_status st;
  vx__incr inc;
  double q[2], w;
  size_t ninv;
  if (!vx__tri_plan_matches(&a->plan, net))
    return vx__fail(VX_ERR_TOPOLOGY,
                    "vx_analyser_advance: the network's topology differs from the analyser's "
                    "(%zu cells, %zu vertices, %zu bonds, version %lu; analyser: %zu, %zu, %zu, "
                    "%lu): report topology changes with vx_analyser_rearrange()",
                    net->nc, net->nv, net->nb, net->topology_version, a->plan.nc, a->plan.nv,
                    a->plan.nb, a->plan.version);
  if ((st = vx__tri_geom_build(&a->geom_tmp, &a->plan, net)) != VX_OK) return st;
  if ((st = vx__tri_geom_check(&a->geom_tmp)) != VX_OK) return st;
  vx__tri_mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, q, &ninv);
  if ((st = vx__tri_integrate(&a->work, &a->opt, a->opt.substeps, a->plan.ntri, a->geom.e,
                          a->geom_tmp.e, a->s.q, q, &inc)) != VX_OK)
    return st;
  vx__tri_add_incr(&a->s, &inc);
  vx__tri_commit(a, net, 0, q, w, ninv);
  a->s.time = time;
  a->st.continuous_updates++;
  return VX_OK;
}

vx_status vx_analyser_advance(vx_analyser *a, const vx_network *net, double time)
{
  if (!a || !net) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_advance: NULL argument");
  if (!isfinite(time)) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_advance: time %g", time);
  if (a->fed == VX_FED_FRAMES)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_analyser_advance: this analyser is fed with frames (vx_analyser_feed_frame)");
  a->fed = VX_FED_CONTINUOUS;
  return vx__advance(a, net, time);
}

/* Topology jump at fixed positions: contribution of class cls -= jump of
 * Q (docs/triangles.md sections 6.2, 6.3: every topological term is minus the jump of Q
 * it causes). */
static vx_status vx__rearrange(vx_analyser *a, const vx_network *net, vx_rearrangement cls)
{
  vx_status st;
  double q[2], w, *dst;
  size_t ninv;
  if ((st = vx__tri_build_tmp(a, net)) != VX_OK) return st;
  vx__tri_mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, q, &ninv);
  switch (cls) {
  case VX_REARRANGEMENT_EXTRUSION:
    dst = a->s.ext;
    a->st.extrusion_updates++;
    break;
  case VX_REARRANGEMENT_DIVISION:
    dst = a->s.div;
    a->st.division_updates++;
    break;
  default:
    dst = a->s.t1;
    a->st.t1_updates++;
    break;
  }
  dst[0] -= q[0] - a->s.q[0];
  dst[1] -= q[1] - a->s.q[1];
  vx__tri_commit(a, net, 1, q, w, ninv);
  return VX_OK;
}

vx_status vx_analyser_rearrange(vx_analyser *a, const vx_network *net, vx_rearrangement cls)
{
  if (!a || !net) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_rearrange: NULL argument");
  if (cls != VX_REARRANGEMENT_T1 && cls != VX_REARRANGEMENT_EXTRUSION &&
      cls != VX_REARRANGEMENT_DIVISION)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_rearrange: unknown class %d", (int)cls);
  if (a->fed == VX_FED_FRAMES)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_analyser_rearrange: this analyser is fed with frames (vx_analyser_feed_frame)");
  a->fed = VX_FED_CONTINUOUS;
  return vx__rearrange(a, net, cls);
}

/* The layouts of the analyser's results of this SOVERSION
 * (vx__layout_size): append the size of the current one before a field
 * is added. */
static const size_t vx__decomposition_layouts[] = {sizeof(vx_shear_decomposition)};
static const size_t vx__analyser_stats_layouts[] = {sizeof(vx_analyser_stats)};

vx_status vx_analyser_cumulative(const vx_analyser *a, vx_shear_decomposition *out)
{
  vx_shear_decomposition dd, *d = &dd;
  const vx__sums *s;
  int i;
  if (!a || !out) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_cumulative: NULL argument");
  if (vx__layout_size(out->struct_size, vx__decomposition_layouts, 1) == 0)
    return vx__result_out("vx_analyser_cumulative", "vx_shear_decomposition", out, out,
                          vx__decomposition_layouts, 1);
  s = &a->s;
  memset(d, 0, sizeof *d);
  d->time = s->time;
  d->total.xx = s->total[0];
  d->total.xy = s->total[1];
  d->corotation.xx = s->cor[0];
  d->corotation.xy = s->cor[1];
  /* DQ/Dt = dQ/dt + J, with dQ the true change including the jumps
   * (docs/triangles.md sections 6.1, 6.2, 8: cumulative DQ/Dt is not Q(t) - Q(0)) */
  d->elongation.xx = s->q[0] - s->q_init[0] + s->cor[0];
  d->elongation.xy = s->q[1] - s->q_init[1] + s->cor[1];
  d->t1.xx = s->t1[0];
  d->t1.xy = s->t1[1];
  d->division.xx = s->div[0];
  d->division.xy = s->div[1];
  d->extrusion.xx = s->ext[0];
  d->extrusion.xy = s->ext[1];
  d->rotation_elongation.xx = s->crc[0];
  d->rotation_elongation.xy = s->crc[1];
  d->growth_elongation.xx = s->cagc[0];
  d->growth_elongation.xy = s->cagc[1];
  /* D = crc + cagc (TissueMiner correlationEffects; Dye 2021) */
  d->correlation.xx = s->crc[0] + s->cagc[0];
  d->correlation.xy = s->crc[1] + s->cagc[1];
  d->mean_elongation.xx = s->q[0];
  d->mean_elongation.xy = s->q[1];
  d->mean_area = s->ntri ? s->w / (double)s->ntri : 0;
  d->rotation = s->rot;
  d->inverted_shear.xx = s->inv[0];
  d->inverted_shear.xy = s->inv[1];
  for (i = 0; i < 2; i++) {
    double parts = (s->q[i] - s->q_init[i] + s->cor[i]) + s->t1[i] + s->div[i] + s->ext[i] +
                   s->crc[i] + s->cagc[i];
    if (i == 0) d->residual.xx = s->total[0] - parts;
    else d->residual.xy = s->total[1] - parts;
  }
  return vx__result_out("vx_analyser_cumulative", "vx_shear_decomposition", out, d,
                        vx__decomposition_layouts, 1);
}

vx_status vx_analyser_mean_elongation(vx_analyser *a, const vx_network *net, vx_nematic *q)
{
  vx_status st;
  double qq[2], w;
  if (!a || !net || !q)
    return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_mean_elongation: NULL argument");
  if ((st = vx__tri_build_tmp(a, net)) != VX_OK) return st;
  vx__tri_mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, qq, NULL);
  q->xx = qq[0];
  q->xy = qq[1];
  return VX_OK;
}

vx_status vx_analyser_statistics(const vx_analyser *a, vx_analyser_stats *s)
{
  if (!a || !s) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_statistics: NULL argument");
  return vx__result_out("vx_analyser_statistics", "vx_analyser_stats", s, &a->st,
                        vx__analyser_stats_layouts, 1);
}

size_t vx_analyser_triangle_count(const vx_analyser *a) { return a ? a->geom.ntri : 0; }

vx_status vx_analyser_triangle(const vx_analyser *a, size_t i, vx_triangle *tri)
{
  const double *e;
  vx__shape_t sh;
  int k;
  if (!a || !tri) return vx__fail(VX_ERR_INVALID_ARG, "vx_analyser_triangle: NULL argument");
  if (i >= a->geom.ntri)
    return vx__fail(VX_ERR_INVALID_ARG, "triangle index %zu out of range (%zu triangles)", i,
                    a->geom.ntri);
  e = a->geom.e + 4 * i;
  vx__tri_shape(e, 1, &sh);
  tri->corners[0] = a->geom.x0[2 * i];
  tri->corners[1] = a->geom.x0[2 * i + 1];
  tri->corners[2] = tri->corners[0] + e[0];
  tri->corners[3] = tri->corners[1] + e[1];
  tri->corners[4] = tri->corners[0] + e[2];
  tri->corners[5] = tri->corners[1] + e[3];
  tri->area = sh.area;
  tri->q.xx = sh.q[0];
  tri->q.xy = sh.q[1];
  tri->theta = sh.theta;
  tri->owner = a->plan.tri_owner[i];
  for (k = 0; k < 3; k++) tri->corner_id[k] = a->plan.tri_id[3 * i + k];
  return VX_OK;
}

/* ------------------------------------------------------------------------
 * Protocol attachment */

/* Class of the topology change reported by one VX_PHASE_TOPOLOGY call:
 * the event-log entries appended since the analyser's last update. The
 * protocol reports extrusions, T1s and divisions in separate calls; merges,
 * T1 splits, reverted T1s and splits of high-order vertices are the T1
 * class (TissueMiner also counts the removal of an extruded cell's
 * triangles after the extrusion in the T1 term, docs/triangles.md section 6.2). */
static vx_rearrangement vx__classify(const vx_analyser *a, const vx_network *net, int *mixed)
{
  size_t n = net->log.n_events, i, i0 = a->s.log_seen <= n ? a->s.log_seen : 0;
  int ext = 0, div = 0, t1 = 0;
  for (i = i0; i < n; i++) {
    switch (net->log.events[i].type) {
    case VX_EVENT_EXTRUSION: ext = 1; break;
    case VX_EVENT_DIVISION: div = 1; break;
    default: t1 = 1; break;
    }
  }
  *mixed = ext + div + t1 > 1;
  if (ext) return VX_REARRANGEMENT_EXTRUSION;
  if (div) return VX_REARRANGEMENT_DIVISION;
  return VX_REARRANGEMENT_T1;
}

/* State at the start of a protocol step; a retried step (the protocol
 * restores its network and starts over) goes back to it. Allocates only
 * when the triangle count grew (after a topology change). */
static vx_status vx__checkpoint(vx_analyser *a, long step)
{
  size_t n = a->geom.ntri;
  if (!VX_RESERVE(a->cp_e, a->cp_cap, 4 * n) || !VX_RESERVE(a->cp_x0, a->cp_x0_cap, 2 * n))
    return vx__tri_nomem("the step checkpoint", n);
  memcpy(a->cp_e, a->geom.e, 4 * n * sizeof *a->cp_e);
  memcpy(a->cp_x0, a->geom.x0, 2 * n * sizeof *a->cp_x0);
  a->cp = a->s;
  a->cp_step = step;
  a->cp_valid = 1;
  a->dirty = 0;
  return VX_OK;
}

static vx_status vx__restore(vx_analyser *a, const vx_network *net)
{
  vx_status st;
  size_t n = a->cp.ntri;
  if (net->topology_version != a->cp.version)
    return vx__fail(VX_ERR_TOPOLOGY,
                    "analyser: the protocol retried a step but the network's topology (version "
                    "%lu) is not the one at the start of the step (version %lu)",
                    net->topology_version, a->cp.version);
  if ((st = vx__tri_plan_build(&a->plan_tmp, a->kind, net)) != VX_OK) return st;
  if (a->plan_tmp.ntri != n)
    return vx__fail(VX_ERR_TOPOLOGY,
                    "analyser: the retried step's network has %zu triangles, the checkpoint %zu",
                    a->plan_tmp.ntri, n);
  if (!VX_RESERVE(a->geom_tmp.e, a->geom_tmp.cap_e, 4 * n) ||
      !VX_RESERVE(a->geom_tmp.x0, a->geom_tmp.cap_x0, 2 * n))
    return vx__tri_nomem("triangle edges", n);
  memcpy(a->geom_tmp.e, a->cp_e, 4 * n * sizeof *a->cp_e);
  memcpy(a->geom_tmp.x0, a->cp_x0, 2 * n * sizeof *a->cp_x0);
  a->geom_tmp.ntri = n;
  vx__swap_plans(&a->plan, &a->plan_tmp);
  vx__swap_geoms(&a->geom, &a->geom_tmp);
  a->s = a->cp;
  a->st.rollbacks++;
  a->st.triangles = n;
  a->st.inverted = a->s.ninv;
  return VX_OK;
}

/* Protocol START: continue if the network is the one the analyser holds
 * (same topology), otherwise re-base on it without accumulating anything
 * (Q's reference is shifted so that DQ/Dt is unchanged). */
static vx_status vx__hook_start(vx_analyser *a, const vx_network *net, const vx_observables *obs)
{
  vx_status st;
  uintptr_t tag = (uintptr_t)net;
  if ((a->net_tag == 0 || a->net_tag == tag) && vx__tri_plan_matches(&a->plan, net)) {
    if ((st = vx__advance(a, net, obs->time)) != VX_OK) return st;
  } else {
    double q[2], w;
    size_t ninv;
    if ((st = vx__tri_build_tmp(a, net)) != VX_OK) return st;
    vx__tri_mean_q(a->geom_tmp.ntri, a->geom_tmp.e, &w, q, &ninv);
    a->s.q_init[0] += q[0] - a->s.q[0];
    a->s.q_init[1] += q[1] - a->s.q[1];
    vx__tri_commit(a, net, 1, q, w, ninv);
    a->s.time = obs->time;
    a->st.rebases++;
  }
  a->net_tag = tag;
  return vx__checkpoint(a, obs->step);
}

static vx_status vx__hook(void *ctx, const vx_network *net, vx_phase phase,
                          const vx_observables *obs)
{
  vx_analyser *a = ctx;
  vx_status st;
  if (!a || !net || !obs) return vx__fail(VX_ERR_INVALID_ARG, "analyser observer: NULL argument");
  if (a->fed == VX_FED_FRAMES)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "analyser attached to a protocol is fed with frames (vx_analyser_feed_frame)");
  a->fed = VX_FED_CONTINUOUS;
  if (phase == VX_PHASE_START) return vx__hook_start(a, net, obs);
  if (phase == VX_PHASE_STEP_END) {
    a->s.time = obs->time;
    return VX_OK;
  }
  if (phase == VX_PHASE_RETRY) {
    /* the protocol undid the step and starts it over on its restored
     * network: back to the state saved at the step's first notification */
    if (a->cp_valid && obs->step == a->cp_step && a->dirty) {
      if ((st = vx__restore(a, net)) != VX_OK) return st;
      a->dirty = 0;
    }
    return VX_OK;
  }
  if (phase != VX_PHASE_RELAXED && phase != VX_PHASE_TOPOLOGY)
    return vx__fail(VX_ERR_INVALID_ARG, "analyser observer: unknown phase %d", (int)phase);
  /* the first notification of a step saves the state */
  if (!a->cp_valid || obs->step != a->cp_step) {
    if ((st = vx__checkpoint(a, obs->step)) != VX_OK) return st;
  }
  a->dirty = 1;
  if (phase == VX_PHASE_RELAXED) return vx__advance(a, net, obs->time);
  {
    int mixed;
    vx_rearrangement cls = vx__classify(a, net, &mixed);
    if ((st = vx__rearrange(a, net, cls)) != VX_OK) return st;
    if (mixed) a->st.mixed_updates++;
    a->s.time = obs->time;
    return VX_OK;
  }
}

/* The analyser is an ordinary observer of the protocol (public API only). */
vx_status vx_protocol_attach(vx_protocol *p, vx_analyser *a)
{
  vx_status st;
  if (!p || !a) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_attach: NULL argument");
  if (a->fed == VX_FED_FRAMES)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_protocol_attach: this analyser is fed with frames (vx_analyser_feed_frame)");
  st = vx_protocol_add_observer(p, vx__hook, a, NULL);
  if (st == VX_ERR_INVALID_ARG)
    return vx__fail(st, "vx_protocol_attach: %s", vx_last_error());
  if (st == VX_OK) a->cp_valid = 0;
  return st;
}
