/* Private declarations of the topology module used by other modules. */
#ifndef VX_TOPOLOGY_INTERNAL_H
#define VX_TOPOLOGY_INTERNAL_H

#include "network_internal.h"
#include "vertex/topology.h"

/* Validate topology options (message names the bad field). */
vx_status vx__topology_options_validate(const vx_topology_options *o);

/* vx_topology_pass() without the entry check of the network's invariants
 * (O(N) per call): for the protocol, whose network passed the check when it
 * was created and is only changed by passes that check what they commit. */
vx_status vx__topology_pass_trusted(vx_network *net, const vx_topology_options *opts,
                                    const vx_random *random, double time,
                                    vx_topology_class_fn on_class, void *ctx,
                                    vx_event_counts *counts, int *changed);

#endif
