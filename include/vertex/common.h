/**
 * @file vertex/common.h
 * @brief Status codes, error messages and the small value types shared by
 *        every module.
 *
 * Error model: every function that can fail returns a ::vx_status. On
 * failure it also sets a detailed, thread-local message readable with
 * vx_last_error() ("cell 17 has negative area -0.031"). The library never
 * aborts, exits or prints.
 */
#ifndef VERTEX_COMMON_H
#define VERTEX_COMMON_H

#include <stddef.h>
#include "vertex/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Return codes. 0 is success, errors are negative. The numeric
 *        values are permanent: a value is never reused for another meaning.
 * @since 0.1
 */
typedef enum vx_status {
  VX_OK = 0,                   /**< Success. */
  VX_ERR_NOMEM = -1,           /**< An allocation failed. */
  VX_ERR_INVALID_ARG = -2,     /**< An argument is out of range, NULL or NaN. */
  VX_ERR_TOPOLOGY = -3,        /**< The network violates an invariant (orientation, tiling, Euler). */
  VX_ERR_NOT_CONVERGED = -4,   /**< An iterative method did not reach its tolerance. */
  VX_ERR_NUMERIC = -5,         /**< NaN/Inf met, or a numerical library failed. */
  VX_ERR_IO = -6,              /**< A file could not be opened, read or written. */
  VX_ERR_FORMAT = -7,          /**< A file is malformed (the message names line and problem). */
  VX_ERR_VERSION = -8,         /**< A file has an unsupported format version. */
  VX_ERR_NO_STABLE_STATE = -9, /**< A continuum model has no stable steady state. */
  VX_ERR_UNSUPPORTED = -10     /**< The request is valid but not supported by this build or method. */
} vx_status;

/**
 * @brief Short, static description of a status code.
 * @param[in] status Any value; unknown values give "unknown status".
 * @return Never NULL.
 * @since 0.1
 */
VX_API const char *vx_status_string(vx_status status);

/**
 * @brief Detailed message of the last failure on the calling thread.
 * @return A thread-local string, valid until the next libvertex call on
 *         this thread that fails; "" if nothing has failed yet.
 * @since 0.1
 */
VX_API const char *vx_last_error(void);

/**
 * @brief A symmetric traceless 2x2 tensor [[xx, xy], [xy, -xx]]
 *        (elongation Q, shear rate V~, shear stress Sigma~).
 * @since 0.1
 */
typedef struct vx_nematic {
  double xx; /**< xx component (= -yy). */
  double xy; /**< xy component (= yx). */
} vx_nematic;

/**
 * @brief A general 2x2 tensor, row-major: [[xx, xy], [yx, yy]].
 * @since 0.1
 */
typedef struct vx_tensor {
  double xx; /**< Row x, column x. */
  double xy; /**< Row x, column y. */
  double yx; /**< Row y, column x. */
  double yy; /**< Row y, column y. */
} vx_tensor;

/**
 * @brief Boundary condition of the periodic box; shared by the protocol
 *        and the continuum models.
 * @since 0.1
 */
typedef enum vx_box_mode {
  VX_BOX_FIXED = 0,       /**< Box constant in time. */
  VX_BOX_PURE_SHEAR = 1,  /**< Lx = Lx0 e^rho, Ly = Ly0 e^-rho, d rho/dt = V~xx. */
  VX_BOX_SIMPLE_SHEAR = 2 /**< Lees-Edwards skew ds/dt = 2 v0 Ly, V~xy = v0. */
} vx_box_mode;

#ifdef __cplusplus
}
#endif
#endif
