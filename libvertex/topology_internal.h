/* Private declarations of the topology module used by other modules. */
#ifndef VX_TOPOLOGY_INTERNAL_H
#define VX_TOPOLOGY_INTERNAL_H

#include "network_internal.h"
#include "vertex/topology.h"

/* Validate topology options (message names the bad field). */
vx_status vx__topology_options_validate(const vx_topology_options *o);

#endif
