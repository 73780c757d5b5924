/**
 * @file vertex/protocol.h
 * @brief The quasistatic time loop: Ornstein-Uhlenbeck bond tensions, the
 *        box protocol (fixed, pure shear, simple shear), force balance,
 *        topology changes, observers and bitwise-restartable checkpoints.
 *
 * One step of length dt (physics.md section 5, paper Sec. II B-C, App. A):
 * 1. every bond tension takes an exact OU step (paper Eq. 2);
 * 2. the box takes its step and the vertices follow affinely;
 * 3. force balance (the solver);
 * 4. topology changes (T1 merges and splits, extrusions, divisions), each
 *    followed by force balance, until nothing changes.
 * A step whose affine map would invert a cell, or whose force balance
 * fails, is undone and split into sub-steps (observers are told with
 * ::VX_PHASE_RETRY); the protocol never accepts an unbalanced state
 * silently. Sub-step k of n (k = 1..n) belongs to the time t + k dt / n:
 * observers and the topology events within it see that time; at the end
 * of the step the time is exactly t_origin + steps dt.
 *
 * A protocol borrows its network (which must outlive it) and owns one
 * random number generator, seeded from the options: the same seed and
 * build give bitwise identical trajectories, also across
 * vx_protocol_save() / vx_protocol_load().
 *
 * @par Speed: set OMP_THREAD_LIMIT=1
 * The force balance factors with CHOLMOD, whose Debian build opens OpenMP
 * teams of a compiled-in size; with one realization per core they only
 * oversubscribe, and factorizations cost ~2x the CPU. Run programs with
 * `OMP_THREAD_LIMIT=1` in the environment (vertex/solver.h).
 */
#ifndef VERTEX_PROTOCOL_H
#define VERTEX_PROTOCOL_H

#include <stddef.h>
#include "vertex/common.h"
#include "vertex/network.h"
#include "vertex/solver.h"
#include "vertex/topology.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Opaque handle of a running protocol. @since 0.1 */
typedef struct vx_protocol vx_protocol;

/**
 * @brief How the vertices follow the tensions and the box within a step
 *        (docs/protocol.md, "Dynamics").
 * @since 0.2
 */
typedef enum vx_dynamics {
  VX_DYNAMICS_QUASISTATIC = 0, /**< Force balance after every change (the paper's model; default). */
  VX_DYNAMICS_OVERDAMPED = 1   /**< Overdamped motion xi dR/dt = -dW/dR, integrated by explicit Euler over each step; the quasistatic model is its limit xi -> 0. */
} vx_dynamics;

/**
 * @brief Protocol options; initialise with vx_protocol_options_init().
 * @since 0.1
 */
typedef struct vx_protocol_options {
  size_t struct_size;        /**< sizeof(vx_protocol_options), set by _init. */
  double dt;                 /**< Time step [tau_Lambda]. Default 0.01 (Table I). */
  double tau;                /**< OU correlation time tau_Lambda. Default 1. */
  double delta_lambda;       /**< Stationary std of the tensions DeltaLambda [K A0^{3/2}]. Default ::VX_TABLE1_DELTA_LAMBDA = 0.06; 0 switches the noise off. Also the standard deviation of the tension of every new bond (the protocol's one copy of DeltaLambda; vx_protocol_set_delta_lambda() changes it). */
  double lambda0;            /**< Mean tension Lambda0 of the OU process and of new bonds; NaN (default) means the network's vx_mechanics.Lambda0. */
  unsigned long seed;        /**< Seed of the protocol's generator (GSL mt19937). Default 1. */
  int topology;              /**< Apply T1 transitions, extrusions and divisions (1, default) or freeze the topology (0). */
  const vx_topology_options *topo; /**< Topology thresholds (see vertex/topology.h), read (copied) by vx_protocol_create(); the struct is borrowed only for that call. NULL (default) means the defaults of vx_topology_options_init(). Its lambda0 and delta_lambda are not used: new bonds get the protocol's tension law N(lambda0, delta_lambda^2). A pointer since 0.3 (0.2 held the struct by value, so that its growth shifted this one: docs/api-stability.md). */
  const vx_solver_options *solver; /**< Force balance options, read (copied) by vx_protocol_create(); borrowed only for that call. NULL (default) means the defaults of vx_solver_options_init(). A pointer since 0.3, as topo. */
  int record_interval;       /**< The observer is called every this many steps. Default 1. */
  int max_substep_depth;     /**< A failing step is halved up to this many times (2^depth sub-steps). Default 6. */
  int max_topology_rounds;   /**< Topology/relaxation rounds per sub-step before the step fails with VX_ERR_NOT_CONVERGED ("topology changes did not settle"). Each round applies the topology changes and relaxes again; a cascade of T1s takes one round per collapsing bond. 0 (default since 0.3; was 20) means automatic: 8 rounds per cell of the network, at least 20 (a 12x12 network at DeltaLambda/Lambda0 = 1.5 needed up to ~900 in one step; docs/reliability.md). Must be >= 0. */
  /* since 0.2 */
  vx_dynamics dynamics;      /**< VX_DYNAMICS_QUASISTATIC (default) or VX_DYNAMICS_OVERDAMPED; the solver options are unused with the latter. */
  double friction;           /**< Overdamped dynamics: vertex friction xi [K A0 tau_Lambda] (a force K A0^{3/2} moves a vertex by sqrt(A0) in xi/(K A0) tau_Lambda). Default 1e-3: cell-scale relaxation takes ~xi/(K A0) = 10^-3 tau_Lambda, close to the quasistatic limit. Must be finite and > 0. */
  double integrator_dt;      /**< Overdamped dynamics: largest explicit Euler step h [tau_Lambda] (each step dt is split into equal steps <= h). Default 0, meaning 0.1 xi/(K A0) (= 1e-4 at the default friction), a factor ~2.5 below the measured stability limit h ~ 0.25 xi/(K A0) of Table I networks; above the limit the integration blows up and the step fails with VX_ERR_NUMERIC. Must be finite and >= 0. */
  /* since 0.3 */
  int global_interval;       /**< Quasistatic dynamics: the whole network is brought to force balance every this many steps (K). In the K - 1 steps between, the tensions, the box and the topology change at every step as usual, but only the patches around short bonds and small cells (local_bond_length, local_cell_area: where T1s and extrusions happen) are relaxed, each with the rest of the network held at its last positions; the state those steps end in is balanced in the patches, not globally (vx_observables::balanced is 0). 1 = every step, the paper's method (vx_protocol_options_init_paper()). Default: see vx_protocol_options_init() and docs/performance.md. Must be >= 1. @since 0.3 */
  double local_bond_length;  /**< Between global force balances (global_interval > 1): the two ends of every bond shorter than this, with one ring of cells around them, are relaxed at every step [sqrt(A0)]. Default 0.1 (10 l_T1; a 30x30 network at the paper's noise has ~10-15 such bonds). Must be finite and > 0. @since 0.3 */
  double local_cell_area;    /**< Between global force balances: the vertices of every cell smaller than this are relaxed at every step [A0] (the extrusion candidates). Default 0.1 (5 a_min). Must be finite and >= 0. @since 0.3 */
  int stationary_tensions;   /**< 1: vx_protocol_create() draws every bond tension from the stationary OU distribution N(lambda0, delta_lambda^2) (with the protocol's generator, bonds in index order), so that a run needs no warm-up for the tensions; 0 (default): the network's tensions are kept. Not applied by vx_protocol_load(). @since 0.3 */
} vx_protocol_options;

/**
 * @brief Observables after a step.
 *
 * The fields that cost O(N) to compute (energy, stress, shear_stress and the
 * shape means) are filled at ::VX_PHASE_START, at ::VX_PHASE_STEP_END and by
 * vx_protocol_observables(); in the phases within a step
 * (::VX_PHASE_RELAXED, ::VX_PHASE_TOPOLOGY, ::VX_PHASE_RETRY) they are NaN
 * (since 0.3: observers of those phases read the network or the solver
 * statistics, and a step between global force balances has several of them).
 * @since 0.1
 */
typedef struct vx_observables {
  size_t struct_size;   /**< sizeof(vx_observables): set by the caller of vx_protocol_observables() (only the layout of that size is written); the library sets it in the struct observers receive. @since 0.3 */
  double time;          /**< Simulated time [tau_Lambda]; within a step the time of the current sub-step. */
  long step;            /**< Steps taken. */
  double lx;            /**< Box Lx (h = [[lx, skew], [0, ly]]). */
  double ly;            /**< Box Ly. */
  double skew;          /**< Box skew s (Lees-Edwards offset, |s| <= Lx/2). */
  double rho;           /**< Accumulated pure-shear strain rho (Lx = Lx0 e^rho). */
  double gamma;         /**< Accumulated simple-shear strain (sum of ds/Ly, remaps not subtracted). */
  double energy;        /**< Work function W [K A0^2]. */
  vx_tensor stress;     /**< Virial stress [K A0]. */
  vx_nematic shear_stress; /**< Its symmetric traceless part Sigma~. */
  vx_event_counts counts;  /**< Cumulative topology events. */
  vx_relax_stats solver;   /**< Statistics of the last force balance. */
  int substeps;         /**< Sub-steps of the current attempt of the step (within a step), or of the last step (1 = none). */
  int relaxations;      /**< Force balances so far in the current attempt of the step, or in the last step (1 + topology rounds). */
  /* since 0.3 (vx_network_mean_shape()) */
  double mean_area;        /**< Mean cell area sum A / N = det h / N [A0]. @since 0.3 */
  double mean_perimeter;   /**< Mean cell perimeter [sqrt(A0)]. @since 0.3 */
  double mean_shape_index; /**< Mean over cells of the shape index P / sqrt(A) (unweighted). @since 0.3 */
  vx_nematic mean_cell_elongation; /**< Area-weighted mean of the cell elongations vx_network_cell_elongation(): the subcellular triangulation's mean elongation Q. @since 0.3 */
  int balanced;         /**< 1 if the whole network was brought to force balance in the last step (every step unless vx_protocol_options::global_interval > 1), 0 if only its patches around short bonds and small cells were. @since 0.3 */
} vx_observables;

/**
 * @brief Phases at which observers are called within a step.
 * @since 0.1
 */
typedef enum vx_phase {
  VX_PHASE_START = 0,      /**< Once, before the first step (and after vx_protocol_load()). */
  VX_PHASE_RELAXED = 1,    /**< Vertices and box moved at fixed topology (a continuous motion). */
  VX_PHASE_TOPOLOGY = 2,   /**< The topology changed at fixed positions; the new events are the last entries of the network's event log. */
  VX_PHASE_STEP_END = 3,   /**< The step is complete (every record_interval steps). */
  VX_PHASE_RETRY = 4       /**< The step failed and was undone: the network is back at its state at the start of the step (after the tension update) and the step starts over with vx_observables::substeps sub-steps. @since 0.3 */
} vx_phase;

/**
 * @brief An observer: called with the borrowed network at each phase. A
 *        non-zero vx_status return aborts the step with that status.
 *
 * Phases may be added in later releases (0.3 added ::VX_PHASE_RETRY): an
 * observer should ignore a phase it does not know. Within a step the
 * observables' time is that of the current sub-step (see the file
 * comment); at ::VX_PHASE_TOPOLOGY the events of the class just applied
 * (extrusions, T1 class, divisions: one notification per class, in that
 * order) are the last entries of the network's event log. An observer
 * must not add or remove observers (vx_protocol_add_observer() refuses).
 * @since 0.1
 */
typedef vx_status (*vx_observer_fn)(void *ctx, const vx_network *net, vx_phase phase,
                                    const vx_observables *obs);

/**
 * @brief Rate schedule: called at the start of every step with the time t
 *        at the start of the step; sets the box mode and rate for it.
 * @return VX_OK, or an error status that aborts the step.
 * @since 0.1
 */
typedef vx_status (*vx_schedule_fn)(void *ctx, double t, vx_box_mode *mode, double *rate);

/**
 * @brief Fill @p opts with the documented defaults.
 * @param[out] opts Options; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_protocol_options_init(vx_protocol_options *opts);

/**
 * @brief Fill @p opts with the paper's method: the documented defaults of
 *        vx_protocol_options_init() except a fixed step dt = 0.01, the
 *        force tolerance 1e-10 (solver NULL: the solver's default is the
 *        paper's) and a force balance of the whole network at every step
 *        (global_interval = 1). The reference of the speed
 *        against accuracy chart (docs/performance.md).
 * @param[out] opts Options; NULL is ignored.
 * @since 0.3
 */
VX_API void vx_protocol_options_init_paper(vx_protocol_options *opts);

/**
 * @brief Create a protocol on a force-balanced network.
 * @param[out] out  New protocol (owned by the caller); NULL on failure.
 * @param[in]  net  Network, borrowed for the protocol's lifetime.
 * @param[in]  opts Options (copied); NULL means defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL, dt <= 0, tau <= 0,
 *         delta_lambda < 0, non-finite values, bad nested options);
 *         VX_ERR_TOPOLOGY (the network fails vx_network_check());
 *         VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_protocol_create(vx_protocol **out, vx_network *net,
                                    const vx_protocol_options *opts);

/** @brief Free a protocol (not its network); NULL is a no-op. @since 0.1 */
VX_API void vx_protocol_destroy(vx_protocol *p);

/**
 * @brief Set the box mode and rate from the next step on.
 * @param[in] p    Protocol.
 * @param[in] mode VX_BOX_FIXED, VX_BOX_PURE_SHEAR (rate = V~xx) or
 *                 VX_BOX_SIMPLE_SHEAR (rate = v0 = V~xy).
 * @param[in] rate Shear rate [1/tau_Lambda], finite (ignored for FIXED).
 * @return VX_OK; VX_ERR_INVALID_ARG.
 * @since 0.1
 */
VX_API vx_status vx_protocol_set_box(vx_protocol *p, vx_box_mode mode, double rate);

/**
 * @brief Install a rate schedule (replaces vx_protocol_set_box() values at
 *        every step); NULL removes it.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL protocol).
 * @since 0.1
 */
VX_API vx_status vx_protocol_set_schedule(vx_protocol *p, vx_schedule_fn fn, void *ctx);

/**
 * @brief Change the tension noise DeltaLambda from the next step on (the
 *        paper sets it after the 50 tau preparation, App. A).
 * @return VX_OK; VX_ERR_INVALID_ARG (negative or non-finite).
 * @since 0.1
 */
VX_API vx_status vx_protocol_set_delta_lambda(vx_protocol *p, double delta_lambda);

/**
 * @brief Install the user observer slot (NULL empties it). Observers are
 *        not saved in checkpoints.
 *
 * The slot is one observer called before those added with
 * vx_protocol_add_observer(); setting it replaces the previous one. The
 * next step starts with ::VX_PHASE_START.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL protocol).
 * @since 0.1
 */
VX_API vx_status vx_protocol_set_observer(vx_protocol *p, vx_observer_fn fn, void *ctx);

/**
 * @brief Add an observer; any number can be added (the triangulation
 *        analyser of vx_protocol_attach() is one).
 *
 * Observers are called in the order they were added, after the user slot
 * of vx_protocol_set_observer(). The next step starts with
 * ::VX_PHASE_START (to every observer). Observers are not saved in
 * checkpoints.
 * @param[in]  p   Protocol.
 * @param[in]  fn  Observer, not NULL.
 * @param[in]  ctx Passed to @p fn (borrowed: it must outlive the
 *                 observer's membership).
 * @param[out] id  Its id (>= 1, never reused by this protocol), for
 *                 vx_protocol_remove_observer(); may be NULL. Set to 0 on
 *                 failure.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p p or @p fn, the same @p fn and
 *         @p ctx already added, called from inside an observer);
 *         VX_ERR_NOMEM.
 * @since 0.3
 */
VX_API vx_status vx_protocol_add_observer(vx_protocol *p, vx_observer_fn fn, void *ctx, int *id);

/**
 * @brief Remove the observer with id @p id (from vx_protocol_add_observer()).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p p, no observer with that id,
 *         called from inside an observer).
 * @since 0.3
 */
VX_API vx_status vx_protocol_remove_observer(vx_protocol *p, int id);

/**
 * @brief The protocol's options as they are now: those it was created (or
 *        loaded) with, with the changes of the setters below.
 *
 * Set @p opts->struct_size first (vx_protocol_options_init() does);
 * only the layout of that size is written (docs/api-stability.md).
 * opts->topo and opts->solver are set to the protocol's own copies
 * (read-only; valid until vx_protocol_destroy(), and they show the later
 * changes of the setters, e.g. vx_protocol_set_tolerance()).
 * solver->stop_bond_length is the value given (0: the protocol stops
 * relaxations at topo->l_t1).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, unknown struct_size).
 * @since 0.3
 */
VX_API vx_status vx_protocol_get_options(const vx_protocol *p, vx_protocol_options *opts);

/**
 * @brief Change the dynamics from the next sub-step on.
 * @param[in] p        Protocol.
 * @param[in] dynamics ::VX_DYNAMICS_QUASISTATIC or ::VX_DYNAMICS_OVERDAMPED.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p p, unknown value).
 * @since 0.3
 */
VX_API vx_status vx_protocol_set_dynamics(vx_protocol *p, vx_dynamics dynamics);

/**
 * @brief Change the vertex friction xi of the overdamped dynamics
 *        [K A0 tau_Lambda] from the next sub-step on.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p p; not finite or <= 0).
 * @since 0.3
 */
VX_API vx_status vx_protocol_set_friction(vx_protocol *p, double friction);

/**
 * @brief Change the largest explicit Euler step of the overdamped dynamics
 *        [tau_Lambda] (0: 0.1 xi/(K A0)) from the next sub-step on.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p p; not finite or < 0).
 * @since 0.3
 */
VX_API vx_status vx_protocol_set_integrator_dt(vx_protocol *p, double integrator_dt);

/**
 * @brief Change the force tolerance of the protocol's force balance
 *        [K A0^{3/2}] from the next relaxation on (vx_solver_set_tolerance()
 *        on its solver; solver.force_tolerance of the options).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p p; not finite or <= 0).
 * @since 0.3
 */
VX_API vx_status vx_protocol_set_tolerance(vx_protocol *p, double force_tolerance);

/**
 * @brief The exact Ornstein-Uhlenbeck step of every bond tension (paper
 *        Eq. 2), the tension update of a protocol step:
 *        Lambda <- lambda0 + (Lambda - lambda0) e^{-dt/tau}
 *                  + delta_lambda sqrt(1 - e^{-2 dt/tau}) xi,
 *        xi ~ N(0, 1), bonds in index order.
 *
 * Exact for any dt: the stationary law N(lambda0, delta_lambda^2) and the
 * correlation e^{-|t|/tau} do not depend on it. One normal deviate per
 * bond is drawn from @p noise (none when delta_lambda or dt is 0).
 * @param[in,out] net          Network whose tensions move.
 * @param[in]     lambda0      Mean tension [K A0^{3/2}], finite.
 * @param[in]     delta_lambda Stationary standard deviation, finite, >= 0.
 * @param[in]     dt           Time step [tau_Lambda], finite, >= 0.
 * @param[in]     tau          Correlation time [tau_Lambda], finite, > 0.
 * @param[in]     noise        Normal deviates (::vx_random: its gaussian, or
 *                             the library's sampler on its uniforms); may
 *                             be NULL when no deviate is needed.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p net, a parameter out of range,
 *         no random source when one is needed, a bad number from it: the
 *         tensions are then unchanged); VX_ERR_NOMEM.
 * @since 0.3
 */
VX_API vx_status vx_network_ou_step(vx_network *net, double lambda0, double delta_lambda,
                                    double dt, double tau, const vx_random *noise);

/**
 * @brief One time step (see the file comment).
 * @return VX_OK; VX_ERR_NOT_CONVERGED (force balance failed even after
 *         sub-stepping: the network is left at the last balanced state and
 *         the time is not advanced); VX_ERR_NUMERIC; VX_ERR_NOMEM; an
 *         observer's or schedule's error status. Where the failed state
 *         lies in a region without a balanced state (|Sigma_a| > 2 Gamma;
 *         Gamma = 0 with a bond of negative tension; a box thinned by pure
 *         shear to ~2.5 cell diameters), vx_last_error() says so before
 *         the solver's report (docs/reliability.md, Stability map; since
 *         0.3).
 * @since 0.1
 */
VX_API vx_status vx_protocol_step(vx_protocol *p);

/**
 * @brief Steps until the time has advanced by @p duration (rounded to whole
 *        steps).
 * @return As vx_protocol_step(); VX_ERR_INVALID_ARG for a negative or
 *         non-finite duration.
 * @since 0.1
 */
VX_API vx_status vx_protocol_advance(vx_protocol *p, double duration);

/** @brief Simulated time [tau_Lambda]. @since 0.1 */
VX_API double vx_protocol_time(const vx_protocol *p);

/** @brief The borrowed network. @since 0.1 */
VX_API vx_network *vx_protocol_network(const vx_protocol *p);

/**
 * @brief Cumulative topology event counts.
 * @since 0.1
 */
VX_API void vx_protocol_counts(const vx_protocol *p, vx_event_counts *c);

/**
 * @brief Observables of the current state.
 *
 * Set @p obs->struct_size = sizeof *obs first: only the layout of that
 * size is written (docs/api-stability.md); nothing is written on error.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, unknown struct_size).
 * @since 0.1
 */
VX_API vx_status vx_protocol_observables(const vx_protocol *p, vx_observables *obs);

/**
 * @brief Wall-time split of the steps so far [s]: tensions, box, solver,
 *        topology, observers (any pointer may be NULL).
 * @since 0.1
 */
VX_API void vx_protocol_timing(const vx_protocol *p, double *tensions, double *box,
                               double *solver, double *topology, double *observers);

/**
 * @brief Save everything needed for a bitwise restart (network, tensions,
 *        box, time, generator state, options, counters) atomically
 *        (temporary file + rename: a crash during the save leaves the
 *        previous checkpoint intact).
 * @return VX_OK; VX_ERR_INVALID_ARG; VX_ERR_NUMERIC (non-finite state: not
 *         written); VX_ERR_IO.
 * @since 0.1
 */
VX_API vx_status vx_protocol_save(const vx_protocol *p, const char *path);

/**
 * @brief Load a checkpoint: creates the network and the protocol.
 * @param[out] out  The protocol (owned by the caller); NULL on failure.
 * @param[out] net  Its network (owned by the caller; destroy after the
 *                  protocol); NULL on failure.
 * @param[in]  path Checkpoint file.
 * @return VX_OK; VX_ERR_INVALID_ARG; VX_ERR_IO; VX_ERR_FORMAT (message
 *         names line and problem); VX_ERR_VERSION; VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_protocol_load(vx_protocol **out, vx_network **net, const char *path);

#ifdef __cplusplus
}
#endif
#endif
