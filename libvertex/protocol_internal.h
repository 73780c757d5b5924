/* Private state of vx_protocol (protocol.c, checkpoint.c, triangulation
 * attachment). */
#ifndef VX_PROTOCOL_INTERNAL_H
#define VX_PROTOCOL_INTERNAL_H

#include <gsl/gsl_rng.h>

#include "energy.h"
#include "vertex/protocol.h"
#include "topology_internal.h"

#define VX_MAX_HOOKS 9 /* slot 0: user observer; then attached analysers */

typedef struct {
  vx_observer_fn fn;
  void *ctx;
} vx_hook;

struct vx_protocol {
  vx_protocol_options opt;
  vx_network *net; /* borrowed */
  vx_solver *solver;
  gsl_rng *rng;
  /* the tensions before this step's OU update, restored if the step fails
   * (kept between steps: no allocation per step once grown) */
  double *lam_saved;
  size_t lam_cap;
  double lambda0, delta_lambda;

  /* box protocol */
  vx_box_mode mode;
  double rate;
  double lx0, ly0; /* pure shear reference: Lx = lx0 e^rho */
  double rho, gamma;
  vx_schedule_fn schedule;
  void *schedule_ctx;

  /* time */
  double time, t_origin;
  long step;

  vx_event_counts counts;
  vx_relax_stats last_stats;
  int last_substeps, last_relaxations;

  vx_hook hooks[VX_MAX_HOOKS];
  int nhooks, started;

  vx_network *snapshot; /* last balanced state, for sub-stepping */

  /* wall time split [s] */
  double t_tensions, t_box, t_solver, t_topology, t_observers;
};

vx_status vx__protocol_validate(const vx_protocol_options *o);
vx_status vx__protocol_new(vx_protocol **out, vx_network *net, const vx_protocol_options *o);
/* Attach an internal observer (the triangulation analyser). */
vx_status vx__protocol_add_hook(vx_protocol *p, vx_observer_fn fn, void *ctx);

#endif
