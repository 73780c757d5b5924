/**
 * @file vertex.h
 * @brief Umbrella header of libvertex: includes every public module header.
 */
#ifndef VERTEX_H
#define VERTEX_H

#include "vertex/common.h"
#include "vertex/version.h"
#include "vertex/network.h"
#include "vertex/solver.h"
#include "vertex/continuum.h"
#include "vertex/continuum_fit.h"
#include "vertex/topology.h"
#include "vertex/protocol.h"
#include "vertex/triangulation.h"
#include "vertex/vtk.h"

#endif
