/* Private state of vx_protocol (protocol.c, checkpoint.c). */
#ifndef VX_PROTOCOL_INTERNAL_H
#define VX_PROTOCOL_INTERNAL_H

#include <gsl/gsl_rng.h>

#include "energy.h"
#include "random.h"
#include "vertex/protocol.h"
#include "topology_internal.h"

/* An observer: the user slot of vx_protocol_set_observer() (id 0) or one
 * added by vx_protocol_add_observer() (id >= 1, never reused). */
typedef struct {
  vx_observer_fn fn;
  void *ctx;
  int id;
} vx_hook;

struct vx_protocol {
  vx_protocol_options opt; /* the one stored copy of every option (delta_lambda included);
                            * opt.topo and opt.solver point at topo_opt and solver_opt */
  vx_topology_options topo_opt;
  vx_solver_options solver_opt; /* as given: stop_bond_length 0 means l_t1 */
  vx_network *net; /* borrowed */
  vx_solver *solver;
  gsl_rng *rng;
  vx_random random; /* the protocol's noise source over rng, for the topology module */
  /* the tensions before this step's OU update, restored if the step fails
   * (kept between steps: no allocation per step once grown) */
  double *lam_saved;
  size_t lam_cap;
  double lambda0; /* opt.lambda0 resolved (NaN: the network's Lambda0) */

  /* box protocol */
  vx_box_mode mode;
  double rate;
  double lx0, ly0; /* pure shear reference: Lx = lx0 e^rho */
  double rho, gamma;
  vx_schedule_fn schedule;
  void *schedule_ctx;

  /* time: between steps t_origin + step dt; within a step the time of the
   * current sub-step */
  double time, t_origin;
  long step;

  vx_event_counts counts;
  vx_relax_stats last_stats;
  int last_substeps, last_relaxations;

  /* observers: the user slot first, then the added ones in order */
  vx_hook user;
  vx_hook *obs;
  size_t nobs, cap_obs;
  int next_obs_id, notifying, started;

  vx_network *snapshot; /* last balanced state, for sub-stepping */

  /* steps between global force balances (global_interval): the seed
   * vertices of the local patches (groups in seeds[start[k] .. start[k+1])) */
  int balanced; /* the last step ended with a global force balance */
  int *seeds;
  size_t *seed_start;
  size_t cap_seeds, cap_groups;
  long local_iterations;

  /* wall time split [s] */
  double t_tensions, t_box, t_solver, t_topology, t_observers;
  double topology_clock; /* start of the running topology interval */
};

/* The checks of vx_protocol_create() on options of the current layout
 * whose topo and solver point at full structs (not NULL). */
vx_status vx__protocol_validate(const vx_protocol_options *o);

/* The options of vx_protocol_create() (opts may be NULL: the defaults) in
 * the current layout, with the nested options copied into *to and *so
 * (their defaults for NULL) and o->topo, o->solver pointing at them;
 * VX_ERR_INVALID_ARG for a struct_size of no layout (protocol_options.c). */
vx_status vx__protocol_options_take(const vx_protocol_options *opts, vx_protocol_options *o,
                                    vx_topology_options *to, vx_solver_options *so);
vx_status vx__protocol_new(vx_protocol **out, vx_network *net, const vx_protocol_options *o);

/* The cause of a failed step where the model has no balanced state (an
 * active stress above 2 Gamma, Gamma = 0 with a bond of negative tension, a
 * box thinned by pure shear below ~2.5 cells), written to buf; 0 and an
 * empty buf if the failed state shows none (protocol_cause.c). */
size_t vx__no_state_cause(const vx_protocol *p, char *buf, size_t n);

#endif
