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

/**
 * @brief Name of a box mode: "fixed", "pure_shear", "simple_shear".
 * @param[in] mode Any value.
 * @return A static string; NULL for a value that is not a ::vx_box_mode
 *         (the one test of "is this a box mode" that the library uses).
 * @since 0.3
 */
VX_API const char *vx_box_mode_name(vx_box_mode mode);

/**
 * @name Paper Table I (dimensionless units: K = A0 = tau_Lambda = 1)
 * The defaults of vx_mechanics_init(), vx_protocol_options_init() and
 * vx_topology_options_init() are these values; programs that need "the
 * paper's value" should use them instead of repeating the literals.
 * @since 0.3
 * @{
 */
#define VX_TABLE1_K 1.0             /**< Area stiffness K. */
#define VX_TABLE1_A0 1.0            /**< Preferred area A0. */
#define VX_TABLE1_GAMMA 0.04        /**< Perimeter stiffness Gamma [K A0]. */
#define VX_TABLE1_LAMBDA0 0.12      /**< Mean line tension Lambda0 [K A0^{3/2}]. */
#define VX_TABLE1_DELTA_LAMBDA 0.06 /**< Tension noise DeltaLambda [K A0^{3/2}] (= 0.5 Lambda0). */
#define VX_TABLE1_SIGMA_A 0.04      /**< Active stress Sigma_a [K A0] of the scenes that have one (the vx_mechanics default is 0). */
#define VX_TABLE1_DT 0.01           /**< Time step dt [tau_Lambda]. */
#define VX_TABLE1_TAU 1.0           /**< Tension correlation time tau_Lambda. */
/** @} */

/**
 * @brief A caller-supplied uniform random number generator.
 * @param ctx The caller's context pointer, passed through unchanged.
 * @return A number in [0, 1). Any other value (NaN, < 0, >= 1) makes the
 *         calling function fail with ::VX_ERR_INVALID_ARG.
 * @since 0.1 (in vertex/topology.h until 0.2)
 */
typedef double (*vx_uniform_fn)(void *ctx);

/**
 * @brief A caller-supplied standard normal generator.
 * @param ctx The caller's context pointer, passed through unchanged.
 * @return A deviate of N(0, 1). A non-finite value makes the calling
 *         function fail with ::VX_ERR_INVALID_ARG.
 * @since 0.3
 */
typedef double (*vx_gaussian_fn)(void *ctx);

/**
 * @brief A caller's random source: uniform and normal deviates from one
 *        stream (a value type: its layout is fixed).
 *
 * The library has no generator of its own outside a protocol; functions
 * that need randomness (vx_topology_pass(), vx_network_ou_step()) take
 * one of these. When @c gaussian is NULL the library makes normal deviates
 * from @c uniform with its one Gaussian sampler, the ziggurat method of
 * GSL (gsl_ran_gaussian_ziggurat()) with @c uniform as its generator of
 * 32-bit words (floor(u 2^32)) and of uniforms: a protocol's stream of
 * normals is that sampler on its mt19937, so a vx_random over the same
 * mt19937 uniforms reproduces it bitwise.
 * @since 0.3
 */
typedef struct vx_random {
  vx_uniform_fn uniform;   /**< U[0, 1); may be NULL only where no random number is needed. */
  vx_gaussian_fn gaussian; /**< N(0, 1), or NULL: the library's sampler driven by @c uniform. */
  void *ctx;               /**< Passed to both. */
} vx_random;

#ifdef __cplusplus
}
#endif
#endif
