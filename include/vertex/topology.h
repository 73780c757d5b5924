/**
 * @file vertex/topology.h
 * @brief Topology changes of the cell network: T1 transitions (merge of a
 *        short bond, split of a high-order vertex by the force rule),
 *        extrusion (T2) and division, and the network's event log.
 *
 * The rules (docs/physics.md section 5.4, paper App. A "T1 transitions" and
 * "Constant cell-number ensemble"; docs/topology.md):
 * - **Merge**: a bond shorter than @c l_t1 is removed and its two vertices
 *   merge into one vertex at the bond's midpoint: two 3-fold vertices give
 *   the 4-fold vertex of the paper's T1; an end that is already high-order
 *   (a 4-fold vertex that did not split yet) gives a vertex of degree
 *   d_m + d_n - 2, because a collapsing bond there has no force balance at
 *   finite length either.
 * - **Split**: every vertex of degree d >= 4 is tentatively split, in each
 *   of the d(d-3)/2 ways of cutting its cyclic sequence of bonds into two
 *   runs of at least two bonds, into two vertices joined by a new bond of
 *   length @c l_new. A split qualifies if the forces F = -dW/dR on the two
 *   new vertices a, b drive them apart, (F_a - F_b).(R_a - R_b) > 0; the
 *   qualifying split with the largest separating force
 *   (F_a - F_b).(R_a - R_b)/|R_a - R_b| is applied. If none qualifies, the
 *   vertex stays and is tested again by the next call (after the caller's
 *   next relaxation).
 * - A split of a 4-fold vertex made by merging two 3-fold vertices is a
 *   **full T1** (logged as
 *   ::VX_EVENT_T1) when the new bond separates cells other than the two
 *   that lost their bond in the merge, and a **reverted T1**
 *   (::VX_EVENT_T1_REVERTED, counted separately, not a T1) when it restores
 *   them.
 * - **Extrusion**: a cell with area below @c a_min is removed and its
 *   vertices merge into one vertex (degree = its number of neighbours) at
 *   its area-weighted centroid (the mean of its vertices if it has
 *   collapsed to zero area), resolved afterwards by the split rule.
 * - **Division**: a cell is cut by a new bond through its centroid at an
 *   angle to the x axis; both daughters keep the mother's K, A0 and Gamma.
 *   In the constant-cell-number ensemble every extrusion is followed by the
 *   division of a uniformly chosen cell at a uniform angle in [0, pi).
 * - Every new bond made by a split or a division gets the tension
 *   Lambda ~ N(@c lambda0, @c delta_lambda^2).
 *
 * Randomness: the library has no random number generator of its own. The
 * caller passes a ::vx_uniform_fn returning U[0, 1) (for instance a wrapper
 * around its gsl_rng) or a ::vx_random (uniform and normal deviates);
 * normal deviates missing from it are made from the uniforms by the
 * library's one Gaussian sampler (GSL's ziggurat; before 0.3 the
 * Box-Muller transform). The same stream gives bitwise the same result.
 *
 * Ids: cell ids (vx_network_cell_id()) and vertex ids
 * (vx_network_vertex_id()) are never reused. A cell keeps its id until it
 * is extruded or divides; both daughters of a division get fresh ids.
 * Indices of cells, bonds and vertices change with every topology change.
 *
 * Failure atomicity: every function here either succeeds or leaves the
 * network exactly as it was (positions, topology, tensions, ids, log).
 * Thread safety: as vertex/network.h (a modifying call needs exclusive
 * access to the network).
 */
#ifndef VERTEX_TOPOLOGY_H
#define VERTEX_TOPOLOGY_H

#include <stddef.h>
#include "vertex/common.h"
#include "vertex/network.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Parameters of the topology rules; fill with
 *        vx_topology_options_init(). Lengths in sqrt(A0), areas in A0,
 *        tensions in K A0^{3/2}.
 * @since 0.1
 */
typedef struct vx_topology_options {
  size_t struct_size;       /**< sizeof(vx_topology_options), set by _init. */
  double l_t1;              /**< Merge threshold l_T1: bonds shorter than this merge. Default 0.01 (the T1 rate is independent of it within its statistical error for 0.005 <= l_t1 <= 0.02, docs/topology.md). 0 disables merges. Must be finite and >= 0. */
  double l_new;             /**< Length of the bond created by a split. Default 0.02. Must be finite and > l_t1 (so that a new bond is not merged again at once); 2 l_t1 is the recommended choice. */
  double a_min;             /**< Extrusion threshold A_min: cells with a smaller area are extruded. Default 0.02. 0 disables extrusion. Must be finite and >= 0. */
  int constant_cell_number; /**< 1 (default): every extrusion is followed by a random division (paper App. A); 0: extruded cells are not replaced. */
  double lambda0;           /**< Mean tension of a new bond. Default ::VX_TABLE1_LAMBDA0 = 0.12. Must be finite. (Not used by a protocol, which gives new bonds its own law.) */
  double delta_lambda;      /**< Standard deviation of the tension of a new bond. Default ::VX_TABLE1_DELTA_LAMBDA = 0.06 (DeltaLambda/Lambda0 = 0.5). 0 gives every new bond exactly @c lambda0 and needs no random numbers. Must be finite and >= 0. */
} vx_topology_options;

/**
 * @brief Fill @p opts with the defaults documented field by field.
 * @param[out] opts Options to initialise; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_topology_options_init(vx_topology_options *opts);

/**
 * @brief Kind of a logged topology event.
 *
 * The log records elementary changes in the order they were made. A T1
 * done by vx_topology_apply() appears as a ::VX_EVENT_MERGE (two cells lose
 * their shared bond) followed, in the same call or a later one, by the
 * split of the merged vertex, ::VX_EVENT_T1 or ::VX_EVENT_T1_REVERTED (two
 * cells gain a shared bond). A forced T1 (vx_network_t1()) is one
 * ::VX_EVENT_T1 carrying both the lost and the gained pair.
 * @since 0.1
 */
typedef enum vx_event_type {
  VX_EVENT_T1 = 0,          /**< Neighbour exchange completed: the split of a merged 4-fold vertex gave a bond between the two cells that did not share the merged bond, or a forced T1. */
  VX_EVENT_T1_REVERTED = 1, /**< The split of a merged 4-fold vertex restored the merged bond between the same two cells: no neighbour change. */
  VX_EVENT_EXTRUSION = 2,   /**< A cell was removed and its vertices merged into one. */
  VX_EVENT_DIVISION = 3,    /**< A cell was cut into two daughters by a new bond. */
  VX_EVENT_MERGE = 4,       /**< A short bond was removed and its two ends merged into one vertex (4-fold for 3-fold ends). */
  VX_EVENT_SPLIT = 5        /**< Split of a vertex not made by a merge of two 3-fold vertices (an extrusion's vertex, a vertex of degree >= 5). */
} vx_event_type;

/** @brief Capacity of vx_event::ring. @since 0.1 */
#define VX_EVENT_RING_MAX 32

/**
 * @brief One logged topology event. Cells and vertices are named by their
 *        stable ids (never by index); -1 marks an unused entry.
 *
 * Uniform rule: cells_before, when both are set, is a pair of cells that
 * stopped sharing a bond in this event; cells_after, when both are set, a
 * pair that started sharing one (cells_after[0] on the left of the new
 * bond from vertices_after[0] to vertices_after[1]). Per type
 * (docs/topology.md has the full table):
 * - ::VX_EVENT_MERGE: the bond from vertices_before[0] to
 *   vertices_before[1], shared by cells_before[0] (on its left) and
 *   cells_before[1], was removed; its ends became vertices_after[0] (a
 *   fresh id). ring: the cells around the merged vertex, CCW.
 * - ::VX_EVENT_T1, ::VX_EVENT_T1_REVERTED, ::VX_EVENT_SPLIT from a split:
 *   vertex vertices_before[0] was split into vertices_after[0] (same id)
 *   and vertices_after[1] (fresh id), joined by a new bond shared by
 *   cells_after; cells_before unused. ring: the cells around the vertex
 *   before the split, CCW.
 * - ::VX_EVENT_T1 from vx_network_t1(): the bond shared by cells_before
 *   (A, B) now is shared by cells_after (C, D); vertices_before =
 *   vertices_after = its two ends (ids and indices kept). ring: the four
 *   cells around the bond, CCW (C, B, D, A).
 * - ::VX_EVENT_EXTRUSION: cell cells_before[0] was removed; its vertices
 *   became vertices_after[0] (fresh id). ring: its neighbours, CCW (= the
 *   cells around the new vertex).
 * - ::VX_EVENT_DIVISION: cell cells_before[0] was cut into cells_after[0]
 *   and cells_after[1] (both fresh ids) by a new bond from
 *   vertices_after[0] to vertices_after[1] (fresh ids; each splits one
 *   bond of the mother). ring: the mother's neighbour across each of its
 *   edges, CCW, starting with the edge cut at vertices_after[0];
 *   ring[ring_cut] is across the edge cut at vertices_after[1].
 *   ring[1..ring_cut-1] border cells_after[1] only,
 *   ring[ring_cut+1..ring_size-1] cells_after[0] only, ring[0] and
 *   ring[ring_cut] both.
 * @since 0.1
 */
typedef struct vx_event {
  vx_event_type type;      /**< What happened. */
  double time;             /**< The time passed by the caller [tau_Lambda]. */
  long cells_before[2];    /**< Cell ids before the event (see above). */
  long cells_after[2];     /**< Cell ids after the event (see above). */
  long vertices_before[2]; /**< Vertex ids before the event (see above). */
  long vertices_after[2];  /**< Vertex ids after the event (see above). */
  double position[2];      /**< Where it happened, wrapped into the box: the merged or split vertex, the middle of a forced T1's bond, the extruded or divided cell's centroid. */
  size_t ring_size;        /**< Number of valid entries of @c ring. */
  size_t ring_cut;         /**< ::VX_EVENT_DIVISION: index in @c ring of the second cut edge's neighbour; 0 otherwise. */
  long ring[VX_EVENT_RING_MAX]; /**< Cell ids around the event, CCW (see above). */
} vx_event;

/**
 * @brief Event counters; vx_topology_apply() adds the events of each call,
 *        so one struct (zeroed by the caller) accumulates a whole run.
 * @since 0.1
 */
typedef struct vx_event_counts {
  size_t t1;          /**< Full T1 transitions (::VX_EVENT_T1). */
  size_t t1_reverted; /**< Merges split back the old way (::VX_EVENT_T1_REVERTED). */
  size_t extrusions;  /**< Extruded cells (::VX_EVENT_EXTRUSION). */
  size_t divisions;   /**< Divisions (::VX_EVENT_DIVISION). */
  size_t merges;      /**< Short bonds merged (::VX_EVENT_MERGE). */
  size_t splits;      /**< Other splits (::VX_EVENT_SPLIT). */
} vx_event_counts;

/**
 * @brief One pass of topology changes at the current positions:
 *        extrusions, then merges, then splits, then (constant cell number)
 *        divisions.
 *
 * 1. Cells with area < a_min are extruded, smallest first, unless the
 *    extrusion would make a neighbour 2-sided, pinch a neighbour (it
 *    borders the cell along two edges), join two vertices twice, give the
 *    new vertex more than ::VX_EVENT_RING_MAX cells, or invert a cell; such
 *    a cell is left for a later call.
 * 2. Bonds shorter than l_t1 are merged, shortest first, when both cells
 *    beside the bond have at least 4 sides (a triangle's short bond is left
 *    to extrusion) and with the same exclusions as above.
 * 3. Every vertex of degree >= 4 is tested by the split rule (file
 *    comment), in index order; a vertex of degree >= 5 that splits is
 *    tested again in the same call. One new-bond tension is drawn per
 *    tested vertex and used both in the test and for the new bond.
 * 4. With constant_cell_number, one uniformly chosen cell divides per
 *    extrusion, at a uniform angle in [0, pi) (if the cut is not possible
 *    for that cell, another cell and angle are drawn).
 *
 * Every change is appended to the event log with @p time. Positions move
 * only where a change is made (merged vertices to the bond midpoint, split
 * vertices to +-l_new/2 about the old vertex, extrusion to the centroid);
 * the caller relaxes afterwards and calls again until nothing changes.
 * Vertex and bond indices change with the events, except that a call whose
 * merges all split back the old way (and that made no other change) leaves
 * the vertex and bond indices, and the bonds' directions, it found
 * (docs/topology.md "Indices after a pass"; since 0.3).
 *
 * @param[in,out] net     Network; must pass vx_network_check().
 * @param[in]     opts    Rules; NULL means vx_topology_options_init().
 * The normal deviates of the new-bond tensions are made from @p uniform
 * by the library's Gaussian sampler (::vx_random with a NULL gaussian);
 * vx_topology_pass() takes a full random source and reports the classes
 * of the pass one by one.
 *
 * @param[in]     uniform Random numbers; may be NULL only if delta_lambda
 *                        is 0 and no division can be needed
 *                        (constant_cell_number = 0 or a_min = 0).
 * @param[in]     ctx     Passed to @p uniform.
 * @param[in]     time    Time stamp of the events [tau_Lambda].
 * @param[in,out] counts  The events of this call are added to it (may be
 *                        NULL); unchanged on failure.
 * @param[out]    changed 1 if the topology changed, else 0 (also on
 *                        failure); may be NULL.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p net, bad options: struct_size,
 *         NaN, negative thresholds, l_new <= l_t1; NULL @p uniform when
 *         needed; @p uniform returned a value outside [0, 1); non-finite
 *         @p time); VX_ERR_TOPOLOGY (@p net fails vx_network_check(), or no
 *         cell can be divided); VX_ERR_NUMERIC (non-finite state);
 *         VX_ERR_NOMEM. On failure the network is unchanged.
 * @since 0.1
 */
VX_API vx_status vx_topology_apply(vx_network *net, const vx_topology_options *opts,
                                   vx_uniform_fn uniform, void *ctx, double time,
                                   vx_event_counts *counts, int *changed);

/**
 * @brief The class of a topology event: how the shear decomposition of
 *        the triangulation analyser books it (docs/triangles.md).
 * @since 0.3
 */
typedef enum vx_event_class {
  VX_EVENT_CLASS_EXTRUSION = 0, /**< ::VX_EVENT_EXTRUSION. */
  VX_EVENT_CLASS_T1 = 1,        /**< ::VX_EVENT_MERGE, ::VX_EVENT_T1, ::VX_EVENT_T1_REVERTED and ::VX_EVENT_SPLIT (also the split of an extrusion's vertex). */
  VX_EVENT_CLASS_DIVISION = 2   /**< ::VX_EVENT_DIVISION. */
} vx_event_class;

/**
 * @brief The class of an event type (every type has exactly one).
 * @param[in] type Any value; values that are not a ::vx_event_type give
 *                 ::VX_EVENT_CLASS_T1.
 * @since 0.3
 */
VX_API vx_event_class vx_event_type_class(vx_event_type type);

/**
 * @brief Report of one class of a vx_topology_pass(): called after the
 *        class changed the network, with the network in the state after
 *        the class.
 * @param ctx   The caller's context, passed through unchanged.
 * @param net   The network after the class (borrowed; do not modify it).
 * @param cls   The class: ::VX_EVENT_CLASS_EXTRUSION, then
 *              ::VX_EVENT_CLASS_T1, then ::VX_EVENT_CLASS_DIVISION, each at
 *              most once per pass and only if it made an event.
 * @param first Index in the network's event log of the class's first event.
 * @param count Number of events of the class (>= 1): log entries
 *              @p first .. @p first + @p count - 1, the last ones of the log.
 * @return VX_OK to go on; any other status stops the pass, which returns it.
 * @since 0.3
 */
typedef vx_status (*vx_topology_class_fn)(void *ctx, const vx_network *net, vx_event_class cls,
                                          size_t first, size_t count);

/**
 * @brief One pass of topology changes (as vx_topology_apply()) with a
 *        full random source and, optionally, a report after each class.
 *
 * The pass is the one of vx_topology_apply(), in the same order:
 * extrusions (::VX_EVENT_CLASS_EXTRUSION); merges, then splits of every
 * vertex of degree >= 4 (::VX_EVENT_CLASS_T1); with constant_cell_number,
 * one division per extrusion of this pass (::VX_EVENT_CLASS_DIVISION).
 * This is the only place of the library where T1s, extrusions and
 * divisions are made (the protocol calls it).
 *
 * Random numbers, in this order: per division attempt two uniforms (cell,
 * angle) and, when delta_lambda > 0, one normal deviate for the new bond's
 * tension lambda0 + delta_lambda z; per tested high-order vertex one normal
 * deviate (when delta_lambda > 0). Normal deviates come from
 * @p random->gaussian, or from the library's sampler driven by
 * @p random->uniform (::vx_random).
 *
 * Without @p on_class the pass is atomic: it succeeds or leaves the network
 * (and @p counts) exactly as it was. With @p on_class, each class that made
 * an event is committed to the network (state, log, @p counts) and then
 * reported; a failure, or an error returned by @p on_class, stops the pass
 * with the classes reported so far applied and nothing of the failing
 * class.
 *
 * @param[in,out] net      Network; must pass vx_network_check().
 * @param[in]     opts     Rules; NULL means vx_topology_options_init().
 * @param[in]     random   Random source (borrowed); may be NULL only if no
 *                         random number is needed (delta_lambda = 0 and no
 *                         division possible); @c uniform is needed for
 *                         divisions (constant_cell_number = 1, a_min > 0).
 * @param[in]     time     Time stamp of the events [tau_Lambda].
 * @param[in]     on_class Class report, or NULL.
 * @param[in]     ctx      Passed to @p on_class.
 * @param[in,out] counts   The committed events are added to it (may be NULL).
 * @param[out]    changed  1 if the pass committed an event, else 0 (may be
 *                         NULL).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p net, bad options, a needed
 *         callback missing, a uniform outside [0, 1) or a non-finite normal
 *         from the callbacks, non-finite @p time); VX_ERR_TOPOLOGY (@p net
 *         fails vx_network_check(), or no cell can be divided);
 *         VX_ERR_NUMERIC (non-finite state); VX_ERR_NOMEM; the status
 *         returned by @p on_class.
 * @since 0.3
 */
VX_API vx_status vx_topology_pass(vx_network *net, const vx_topology_options *opts,
                                  const vx_random *random, double time,
                                  vx_topology_class_fn on_class, void *ctx,
                                  vx_event_counts *counts, int *changed);

/**
 * @brief Forced T1 of bond @p bond (for scripted scenes such as paper
 *        Fig. 2C): the four cells around the bond exchange neighbours in
 *        one step, keeping every index.
 *
 * The bond (m -> n) shared by cells A (on its left) and B, whose ends are
 * 3-fold with third cells C (at m) and D (at n), becomes a bond shared by
 * C and D. With @p turn = +1 the bond turns counter-clockwise (m keeps the
 * bond next to the old one clockwise around m and takes one of n's), with
 * -1 clockwise; vx_network_t1(net, bond, -turn, ...) undoes
 * vx_network_t1(net, bond, turn, ...) exactly. The bond keeps its index,
 * direction (m -> n) and tension; m and n keep their indices and ids; no
 * other index changes. The two vertices are placed at the old midpoint
 * +- (@p length / 2) u, u the split direction of docs/topology.md (in a
 * regular lattice perpendicular to the old bond). Logged as one
 * ::VX_EVENT_T1 (not counted by vx_topology_apply()).
 *
 * Recipe for a T1 at zero length (fig2): shrink the bond with
 * vx_network_set_bond_length() under force balance of the rest (see
 * docs/topology.md: the bond's tension is the Lagrange multiplier of its
 * length), call vx_network_t1() with @p length = 0, then grow the new bond
 * with vx_network_set_bond_length(). A zero-length bond has no defined
 * force: grow it before relaxing.
 *
 * @param[in,out] net    Network.
 * @param[in]     bond   Bond index.
 * @param[in]     turn   +1 (counter-clockwise) or -1 (clockwise).
 * @param[in]     length Length of the new bond [sqrt(A0)], finite, >= 0.
 * @param[in]     time   Time stamp of the event [tau_Lambda], finite.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p net, index out of range, turn
 *         not +-1, negative or non-finite @p length or @p time, an end not
 *         3-fold, a cell beside the bond with 3 sides, C = D, or a loop or
 *         double bond would result; the message says which);
 *         VX_ERR_TOPOLOGY (a cell would get a non-positive area);
 *         VX_ERR_NOMEM. On failure the network is unchanged.
 * @since 0.1
 */
VX_API vx_status vx_network_t1(vx_network *net, size_t bond, int turn, double length,
                               double time);

/**
 * @brief Set the length of bond @p bond by moving its two ends
 *        symmetrically about their midpoint (no relaxation).
 *
 * The direction is kept; for a bond of zero length it is the split
 * direction of docs/topology.md. Nothing else moves.
 * @param[in,out] net    Network.
 * @param[in]     bond   Bond index.
 * @param[in]     length New length [sqrt(A0)], finite, >= 0.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p net, index out of range,
 *         negative or non-finite @p length, zero-length bond with no
 *         defined split direction); VX_ERR_TOPOLOGY (a cell would get a
 *         non-positive area); VX_ERR_NOMEM. On failure the network is
 *         unchanged.
 * @since 0.1
 */
VX_API vx_status vx_network_set_bond_length(vx_network *net, size_t bond, double length);

/**
 * @brief Divide cell @p cell along the line through its centroid at angle
 *        @p angle to the x axis.
 *
 * The line cuts the cell's boundary at the first crossing on either side
 * of the centroid; a crossing closer than 10% of its edge's length to an
 * end of the edge is moved to that distance so that no very short bond is
 * made. The two cut bonds are split in two (both halves keep the tension),
 * and the new bond between the cut points gets @p tension. The daughter on
 * the left of the new bond takes index @p cell, the other index
 * cell_count - 1 (after the call); both get fresh ids and the mother's K,
 * A0 and Gamma. The new bond is bond index bond_count - 1. Logged as
 * ::VX_EVENT_DIVISION.
 *
 * @param[in,out] net     Network.
 * @param[in]     cell    Cell index.
 * @param[in]     angle   Angle of the cut [rad], finite.
 * @param[in]     tension Tension of the new bond, finite.
 * @param[in]     time    Time stamp of the event.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p net, index out of range,
 *         non-finite argument, more than ::VX_EVENT_RING_MAX sides);
 *         VX_ERR_TOPOLOGY (the line does not cut the cell into two cells
 *         of positive area, e.g. a centroid outside a non-convex cell);
 *         VX_ERR_NOMEM. On failure the network is unchanged.
 * @since 0.1
 */
VX_API vx_status vx_network_divide(vx_network *net, size_t cell, double angle, double tension,
                                   double time);

/**
 * @brief Extrude cell @p cell: remove it and merge its vertices into one
 *        vertex at its centroid, whose degree is the cell's number of
 *        neighbours (for 3-fold vertices).
 *
 * The new vertex is not split here: vx_topology_apply() resolves it by
 * the split rule. Logged as ::VX_EVENT_EXTRUSION.
 * @param[in,out] net    Network.
 * @param[in]     cell   Cell index.
 * @param[in]     time   Time stamp of the event.
 * @param[out]    vertex Index of the new vertex (may be NULL).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p net, index out of range,
 *         non-finite @p time, or the extrusion would make a neighbour
 *         2-sided, pinch a neighbour, join two vertices twice or give the
 *         vertex more than ::VX_EVENT_RING_MAX cells); VX_ERR_TOPOLOGY (a
 *         cell would get a non-positive area); VX_ERR_NOMEM. On failure
 *         the network is unchanged.
 * @since 0.1
 */
VX_API vx_status vx_network_extrude(vx_network *net, size_t cell, double time, size_t *vertex);

/**
 * @brief Number of bonds at vertex @p v (3 normally, >= 4 for a
 *        high-order vertex); 0 if @p v is out of range.
 * @since 0.1
 */
VX_API size_t vx_network_vertex_degree(const vx_network *net, size_t v);

/**
 * @brief Number of events in the network's log (0 for NULL).
 *
 * The log grows until vx_network_clear_events(); it is copied by
 * vx_network_clone() and not stored by vx_network_write().
 * @since 0.1
 */
VX_API size_t vx_network_event_count(const vx_network *net);

/**
 * @brief Copy event @p i (0 = oldest) of the log.
 * @param[in]  net Network.
 * @param[in]  i   Index, < vx_network_event_count().
 * @param[out] ev  The event.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, index out of range).
 * @since 0.1
 */
VX_API vx_status vx_network_event(const vx_network *net, size_t i, vx_event *ev);

/**
 * @brief Empty the event log (keeps its memory); NULL is a no-op. The
 *        bookkeeping that classifies a later split as T1 or reverted T1 is
 *        kept.
 * @since 0.1
 */
VX_API void vx_network_clear_events(vx_network *net);

/** @brief Name of an event type ("t1", "extrusion", ...; "unknown" otherwise). @since 0.1 */
VX_API const char *vx_event_type_name(vx_event_type type);

#ifdef __cplusplus
}
#endif
#endif
