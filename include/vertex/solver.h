/**
 * @file vertex/solver.h
 * @brief Force balance: minimise the work function W over vertex positions.
 *
 * The default method is Newton's method with the analytic sparse Hessian
 * factored by CHOLMOD (pattern and symbolic analysis reused while the
 * topology is unchanged, a Levenberg-Marquardt shift when the Hessian is not
 * positive definite, backtracking line search, a FIRE fallback and a saddle
 * check at convergence; docs/solver.md). FIRE, FIRE 2.0 and GSL's BFGS2 and
 * Polak-Ribiere conjugate gradients are alternatives with the same interface,
 * for comparison and for the rare networks where Newton struggles.
 *
 * A solver owns its workspace (one CHOLMOD common each) and may be reused
 * for many networks; it is not shared between threads. Two solvers on two
 * threads never interfere: results are bitwise those of the same runs one
 * after the other. For that the library serializes CHOLMOD's supernodal
 * factorizations and solves across threads (one process-wide lock), since
 * the BLAS beneath them may not be thread-safe: Debian 12's
 * libopenblas0-serial is not (two threads calling dsyrk at once got
 * results off by up to 1%). Threads therefore share the factorization
 * work instead of doing it in parallel (fig7 at smoke scale with 2 threads:
 * 6.8 s wall, 4.3 s without the lock and with wrong last bits); for
 * parallel ensembles use processes (MPI ranks of the figure programs,
 * speed_noise --procs).
 *
 * @par Threads inside CHOLMOD: set OMP_THREAD_LIMIT=1
 * Debian's CHOLMOD (and other builds with OpenMP) opens an OpenMP team of a
 * compiled-in size (CHOLMOD_OMP_NUM_THREADS, 4 on Debian 12) inside every
 * supernodal factorization; OMP_NUM_THREADS does not change it, and the
 * library cannot without changing process-wide OpenMP state. When
 * realizations already run one per core those threads only oversubscribe:
 * a 30x30 network's factorization takes 11 ms of CPU with
 * `OMP_THREAD_LIMIT=1` in the environment and 25 ms without it (measured
 * in one run on a loaded 2-core machine; docs/performance.md). Set
 * `OMP_THREAD_LIMIT=1` before the program starts (the OpenMP runtime reads
 * it once). The simplicial factorization, which has no OpenMP regions, is
 * no way out: it takes 45 ms of CPU on the same matrix.
 */
#ifndef VERTEX_SOLVER_H
#define VERTEX_SOLVER_H

#include <stddef.h>
#include "vertex/common.h"
#include "vertex/network.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Minimisation method. @since 0.1 */
typedef enum vx_method {
  VX_METHOD_NEWTON = 0, /**< Newton + CHOLMOD sparse Cholesky (default). */
  VX_METHOD_FIRE = 1,   /**< FIRE (Bitzek et al. 2006). */
  VX_METHOD_BFGS = 2,   /**< GSL vector_bfgs2. */
  VX_METHOD_CG = 3,     /**< GSL conjugate_pr (Polak-Ribiere). */
  VX_METHOD_FIRE2 = 4   /**< FIRE 2.0 (Guenole et al. 2020), LAMMPS parameters. */
} vx_method;

/** @brief Fill-reducing ordering used by the Newton method's analysis. @since 0.1 */
typedef enum vx_ordering {
  VX_ORDERING_AUTO = 0,  /**< CHOLMOD's default choice (AMD, METIS tried when large). */
  VX_ORDERING_AMD = 1,   /**< Approximate minimum degree. */
  VX_ORDERING_METIS = 2, /**< METIS nested dissection (falls back to AMD if not compiled in). */
  VX_ORDERING_NATURAL = 3 /**< No permutation (for measurements only). */
} vx_ordering;

/** @brief Fallbacks a relaxation used (bit flags in vx_relax_stats::fallbacks). @since 0.1 */
enum vx_fallback {
  VX_FALLBACK_SHIFT = 1,          /**< Hessian not positive definite: shifted by tau I. */
  VX_FALLBACK_FIRE = 2,           /**< Newton stalled: a burst of FIRE steps was used. */
  VX_FALLBACK_SADDLE = 4,         /**< Converged at a saddle; stepped along negative curvature. */
  VX_FALLBACK_ROUNDOFF = 8,       /**< Energy decrease below round-off; accepted on force decrease. */
  VX_FALLBACK_GAUSS_NEWTON = 16   /**< Gauss-Newton (PSD) matrix used instead of the Hessian. */
};

/**
 * @brief Solver options; initialise with vx_solver_options_init().
 * @since 0.1
 */
typedef struct vx_solver_options {
  size_t struct_size;     /**< sizeof(vx_solver_options), set by _init. */
  vx_method method;       /**< Default VX_METHOD_NEWTON. */
  double force_tolerance; /**< Stop when max_m |dW/dR_m| < this [K A0^{3/2}]. Default 1e-10. */
  int max_iterations;     /**< Iteration limit (Newton iterations, or steps for FIRE/GSL). Default 200 for Newton, 10^6 for the others when left at 0. */
  vx_ordering ordering;   /**< Newton: fill-reducing ordering. Default VX_ORDERING_AMD. */
  int reuse_ordering;     /**< Newton: after a topology change, reuse the previous permutation when the size is unchanged (1) or re-order (0). Default 0. */
  int saddle_check;       /**< Newton: verify at convergence that the Hessian is positive definite (a minimum, not a saddle) by a Cholesky factorization: 1 (default) when the relaxation met an indefinite Hessian or used a fallback, 2 always, 0 never. */
  double fire_dt;         /**< FIRE/FIRE2 initial time step. Default 0.05. */
  double fire_dt_max;     /**< FIRE/FIRE2 maximum time step. Default 10 fire_dt. */
  int lagged_factor;      /**< Newton: solve each Newton system by conjugate gradients preconditioned with the last Cholesky factor while that converges within max_pcg_iterations, refactoring only when it does not (1, default); 0 factors every iteration (plain Newton). The factor survives between vx_solver_relax() calls on the same topology. */
  int max_pcg_iterations; /**< Newton with lagged_factor: CG iterations before refactoring. Default 12. */
  double stop_bond_length; /**< Stop early, with VX_ERR_NOT_CONVERGED and vx_relax_stats::short_bond set, when a bond becomes shorter than this [sqrt(A0)]: a bond collapsing to zero length has no minimum to converge to, and the protocol merges it by a T1 instead (it sets this to the T1 threshold). Default 0 (off). */
} vx_solver_options;

/**
 * @brief Statistics of one vx_solver_relax() call.
 * @since 0.1
 */
typedef struct vx_relax_stats {
  size_t struct_size;    /**< sizeof(vx_relax_stats): set by the caller before vx_solver_relax(), which writes only the layout of that size (docs/api-stability.md; before 0.3 the library set it and wrote the whole struct). */
  int iterations;        /**< Iterations (Newton steps or minimiser steps). */
  int factorizations;    /**< Numeric Cholesky factorizations (Newton). */
  int pcg_iterations;    /**< Preconditioned CG iterations with a lagged factor (Newton). */
  int analyses;          /**< Symbolic analyses (Newton; 0 when the pattern was reused). */
  int fallbacks;         /**< Bitwise OR of ::vx_fallback flags used. */
  double max_force;      /**< Final max_m |dW/dR_m|. */
  double energy;         /**< Final W. */
  double seconds;        /**< Wall time of the call. */
  double seconds_assembly; /**< Newton: time assembling gradient and Hessian. */
  double seconds_analysis; /**< Newton: time building the sparsity pattern and in cholmod_analyze (once per topology). */
  double seconds_factorize;/**< Newton: time in numeric factorization. */
  double seconds_solve;    /**< Newton: time in triangular solves and the conjugate-gradient iterations of lagged-factor steps. */
  long short_bond;         /**< Index of a bond shorter than stop_bond_length that stopped the relaxation, else -1. */
} vx_relax_stats;

/** @brief Opaque solver handle. @since 0.1 */
typedef struct vx_solver vx_solver;

/**
 * @brief Fill @p opts with the defaults documented field by field.
 * @param[out] opts Options to initialise; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_solver_options_init(vx_solver_options *opts);

/**
 * @brief Create a solver.
 * @param[out] out  New solver (owned by the caller; vx_solver_destroy()); NULL on failure.
 * @param[in]  opts Options (copied); NULL means defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p out, unknown method or ordering,
 *         non-positive or non-finite tolerance, negative iteration limit,
 *         struct_size too small); VX_ERR_NOMEM; VX_ERR_NUMERIC (CHOLMOD
 *         could not start).
 * @since 0.1
 */
VX_API vx_status vx_solver_create(vx_solver **out, const vx_solver_options *opts);

/** @brief Free a solver; NULL is a no-op. @since 0.1 */
VX_API void vx_solver_destroy(vx_solver *s);

/**
 * @brief The options the solver was created with.
 *
 * Set @p opts->struct_size first (vx_solver_options_init() does): only
 * the layout of that size is written, and nothing for an unknown size
 * (since 0.3; before, the whole struct was written).
 * @param[in]     s    Solver; NULL is ignored.
 * @param[in,out] opts Options; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_solver_get_options(const vx_solver *s, vx_solver_options *opts);

/**
 * @brief Change the force tolerance of an existing solver.
 * @return VX_OK; VX_ERR_INVALID_ARG (non-positive or non-finite value).
 * @since 0.1
 */
VX_API vx_status vx_solver_set_tolerance(vx_solver *s, double force_tolerance);

/**
 * @brief Relax @p net to force balance (max force below the tolerance).
 *
 * The solver borrows @p net for the duration of the call. Vertex positions
 * are changed; topology, box and tensions are not. On non-convergence the
 * network is left at the best state found (smallest max force).
 *
 * @param[in]     s     Solver.
 * @param[in,out] net   Network to relax.
 * @param[out]    stats Statistics (may be NULL); set stats->struct_size =
 *                      sizeof *stats first: only the layout of that size
 *                      is written.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, unknown
 *         stats->struct_size: then nothing is relaxed); VX_ERR_NUMERIC
 *         (NaN/Inf in the state, or a numerical library failure, named in
 *         the message); VX_ERR_TOPOLOGY (a cell is inverted on entry);
 *         VX_ERR_NOT_CONVERGED (the reason, the iterations and the final
 *         max force in the message; the network holds the best state);
 *         VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_solver_relax(vx_solver *s, vx_network *net, vx_relax_stats *stats);

/** @brief Human-readable name of a method ("newton", "fire", ...). @since 0.1 */
VX_API const char *vx_method_name(vx_method method);

#ifdef __cplusplus
}
#endif
#endif
