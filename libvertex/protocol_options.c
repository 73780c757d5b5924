/* Protocol options: defaults, the paper's method, the layouts callers may
 * have been compiled with, validation, and the values that may be read
 * back and changed during a run (vertex/protocol.h; docs/protocol.md,
 * "Options read back and changed during a run"). */
#include "protocol_internal.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define VX_DEFAULT_SUBSTEP_DEPTH 6
/* the far field is balanced every this many steps (vertex/protocol.h) */
#define VX_DEFAULT_GLOBAL_INTERVAL 1
#define VX_DEFAULT_LOCAL_BOND 0.1 /* sqrt(A0) */
#define VX_DEFAULT_LOCAL_AREA 0.1 /* A0 */
#define VX_DEFAULT_FRICTION 1e-3

void vx_protocol_options_init(vx_protocol_options *o)
{
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->struct_size = sizeof *o;
  o->dt = VX_TABLE1_DT;
  o->tau = VX_TABLE1_TAU;
  o->delta_lambda = VX_TABLE1_DELTA_LAMBDA;
  o->lambda0 = NAN;
  o->seed = 1;
  o->topology = 1;
  o->topo = NULL; /* vx_topology_options_init() */
  o->solver = NULL; /* vx_solver_options_init() */
  o->record_interval = 1;
  o->max_substep_depth = VX_DEFAULT_SUBSTEP_DEPTH;
  o->max_topology_rounds = 0; /* automatic: vx__topology_round_limit */
  o->dynamics = VX_DYNAMICS_QUASISTATIC;
  o->friction = VX_DEFAULT_FRICTION;
  o->integrator_dt = 0;
  o->global_interval = VX_DEFAULT_GLOBAL_INTERVAL;
  o->local_bond_length = VX_DEFAULT_LOCAL_BOND;
  o->local_cell_area = VX_DEFAULT_LOCAL_AREA;
  o->stationary_tensions = 0;
}

void vx_protocol_options_init_paper(vx_protocol_options *o)
{
  if (!o) return;
  vx_protocol_options_init(o);
  o->dt = VX_TABLE1_DT;
  o->global_interval = 1;
}

/* The layouts of vx_protocol_options of this SOVERSION (vx__layout_size;
 * docs/api-stability.md): append the size of the current one before a
 * field is added. 0.3 started the list (SOVERSION 1): the 0.1 and 0.2
 * layouts held topo and solver by value. */
static const size_t vx__options_layouts[] = {sizeof(vx_protocol_options)};
#define VX_OPTIONS_LAYOUTS (sizeof vx__options_layouts / sizeof vx__options_layouts[0])

/* The checks shared by the options and the setters of values that may
 * change during a run. */
static vx_status vx__check_delta_lambda(double dl)
{
  if (!(dl >= 0) || !isfinite(dl))
    return vx__fail(VX_ERR_INVALID_ARG, "protocol delta_lambda = %g must be finite and >= 0", dl);
  return VX_OK;
}

static vx_status vx__check_dynamics(vx_dynamics d)
{
  if (d != VX_DYNAMICS_QUASISTATIC && d != VX_DYNAMICS_OVERDAMPED)
    return vx__fail(VX_ERR_INVALID_ARG, "unknown dynamics %d", (int)d);
  return VX_OK;
}

static vx_status vx__check_friction(double xi)
{
  if (!(xi > 0) || !isfinite(xi))
    return vx__fail(VX_ERR_INVALID_ARG, "friction = %g must be finite and > 0", xi);
  return VX_OK;
}

static vx_status vx__check_integrator_dt(double h)
{
  if (!(h >= 0) || !isfinite(h))
    return vx__fail(VX_ERR_INVALID_ARG, "integrator_dt = %g must be finite and >= 0", h);
  return VX_OK;
}

vx_status vx__protocol_validate(const vx_protocol_options *o)
{
  vx_status st;
  if (!(o->dt > 0) || !isfinite(o->dt))
    return vx__fail(VX_ERR_INVALID_ARG, "protocol dt = %g must be finite and > 0", o->dt);
  if (!(o->tau > 0) || !isfinite(o->tau))
    return vx__fail(VX_ERR_INVALID_ARG, "protocol tau = %g must be finite and > 0", o->tau);
  if (isinf(o->lambda0))
    return vx__fail(VX_ERR_INVALID_ARG, "protocol lambda0 must be finite (or NaN for default)");
  if (o->record_interval < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "record_interval = %d must be >= 1", o->record_interval);
  if (o->max_substep_depth < 0 || o->max_substep_depth > 20)
    return vx__fail(VX_ERR_INVALID_ARG, "max_substep_depth = %d must be in [0, 20]",
                    o->max_substep_depth);
  if (o->max_topology_rounds < 0)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "max_topology_rounds = %d must be >= 0 (0: automatic)",
                    o->max_topology_rounds);
  if (o->global_interval < 1)
    return vx__fail(VX_ERR_INVALID_ARG, "global_interval = %d must be >= 1", o->global_interval);
  if (!(o->local_bond_length > 0) || !isfinite(o->local_bond_length))
    return vx__fail(VX_ERR_INVALID_ARG, "local_bond_length = %g must be finite and > 0",
                    o->local_bond_length);
  if (!(o->local_cell_area >= 0) || !isfinite(o->local_cell_area))
    return vx__fail(VX_ERR_INVALID_ARG, "local_cell_area = %g must be finite and >= 0",
                    o->local_cell_area);
  if (o->stationary_tensions != 0 && o->stationary_tensions != 1)
    return vx__fail(VX_ERR_INVALID_ARG, "stationary_tensions = %d must be 0 or 1",
                    o->stationary_tensions);
  if ((st = vx__check_dynamics(o->dynamics)) != VX_OK ||
      (st = vx__check_friction(o->friction)) != VX_OK ||
      (st = vx__check_integrator_dt(o->integrator_dt)) != VX_OK ||
      (st = vx__check_delta_lambda(o->delta_lambda)) != VX_OK)
    return st;
  return vx__topology_options_validate(o->topo);
}

/* The options of vx_protocol_create() in the current layout, with the
 * nested options copied into *to and *so (their defaults for NULL). */
vx_status vx__protocol_options_take(const vx_protocol_options *opts, vx_protocol_options *o,
                                    vx_topology_options *to, vx_solver_options *so)
{
  vx_protocol_options_init(o);
  vx_topology_options_init(to);
  vx_solver_options_init(so);
  if (opts) {
    /* an older layout: its fields are taken, the later ones keep their
     * defaults */
    size_t n = vx__layout_size(opts->struct_size, vx__options_layouts, VX_OPTIONS_LAYOUTS);
    if (n == 0)
      return vx__struct_size_check("vx_protocol_create", "vx_protocol_options",
                                   opts->struct_size, sizeof *opts, 1);
    memcpy((char *)o + sizeof o->struct_size, (const char *)opts + sizeof o->struct_size,
           n - sizeof o->struct_size);
    /* the nested options are checked by their own rules (exact layouts
     * for the topology, at least the current one for the solver) */
    if (o->topo) {
      vx_status st = vx__topology_options_validate(o->topo);
      if (st != VX_OK) return st;
      *to = *o->topo;
    }
    if (o->solver) {
      if (o->solver->struct_size < sizeof *so)
        return vx__struct_size_check("vx_protocol_create", "vx_solver_options",
                                     o->solver->struct_size, sizeof *so, 0);
      *so = *o->solver;
    }
  }
  o->topo = to;
  o->solver = so;
  return VX_OK;
}

/* The status of a setter: a NULL protocol, else the check of the value. */
static vx_status vx__setter(const vx_protocol *p, const char *fn, vx_status check)
{
  return p ? check : vx__fail(VX_ERR_INVALID_ARG, "%s: protocol is NULL", fn);
}

vx_status vx_protocol_set_delta_lambda(vx_protocol *p, double dl)
{
  vx_status st = vx__setter(p, "vx_protocol_set_delta_lambda", vx__check_delta_lambda(dl));
  if (st == VX_OK) p->opt.delta_lambda = dl;
  return st;
}

vx_status vx_protocol_set_dynamics(vx_protocol *p, vx_dynamics dynamics)
{
  vx_status st = vx__setter(p, "vx_protocol_set_dynamics", vx__check_dynamics(dynamics));
  if (st == VX_OK) p->opt.dynamics = dynamics;
  return st;
}

vx_status vx_protocol_set_friction(vx_protocol *p, double friction)
{
  vx_status st = vx__setter(p, "vx_protocol_set_friction", vx__check_friction(friction));
  if (st == VX_OK) p->opt.friction = friction;
  return st;
}

vx_status vx_protocol_set_integrator_dt(vx_protocol *p, double h)
{
  vx_status st = vx__setter(p, "vx_protocol_set_integrator_dt", vx__check_integrator_dt(h));
  if (st == VX_OK) p->opt.integrator_dt = h;
  return st;
}

vx_status vx_protocol_set_tolerance(vx_protocol *p, double tol)
{
  vx_status st = vx__setter(p, "vx_protocol_set_tolerance",
                            p ? vx_solver_set_tolerance(p->solver, tol) : VX_OK);
  if (st == VX_OK) p->solver_opt.force_tolerance = tol;
  return st;
}

vx_status vx_protocol_get_options(const vx_protocol *p, vx_protocol_options *opts)
{
  size_t n;
  if (!p || !opts) return vx__fail(VX_ERR_INVALID_ARG, "vx_protocol_get_options: NULL argument");
  n = vx__layout_size(opts->struct_size, vx__options_layouts, VX_OPTIONS_LAYOUTS);
  if (n == 0)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "vx_protocol_get_options: opts.struct_size is %zu, expected %zu: call "
                    "vx_protocol_options_init() first",
                    opts->struct_size, sizeof *opts);
  /* only the layout the caller was compiled with (docs/api-stability.md) */
  memcpy((char *)opts + sizeof n, (const char *)&p->opt + sizeof n, n - sizeof n);
  return VX_OK;
}
