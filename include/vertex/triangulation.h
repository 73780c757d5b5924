/**
 * @file vertex/triangulation.h
 * @brief The triangle method: dual-lattice and subcellular triangulations
 *        of the periodic network, triangle elongation, and the
 *        decomposition of the large-scale shear
 *        V~ = DQ/Dt + T + C + E + D (paper Sec. III A-B and App. B;
 *        Merkel et al., PRE 95, 032401 (2017); docs/triangles.md).
 *
 * Two triangulations (paper Fig. 2A), one per analyser:
 * - ::VX_TRIANGULATION_DUAL: one triangle per 3-fold vertex, its corners
 *   the area-weighted centroids of the three cells meeting there; a vertex
 *   of degree n >= 4 is fanned into n triangles about the mean of its n
 *   cell centroids.
 * - ::VX_TRIANGULATION_SUBCELLULAR: per cell, the triangles (centroid,
 *   v_k, v_k+1) over consecutive vertices of its boundary.
 * Both tile the periodic box (the areas sum to det h). Edge vectors are
 * computed exactly from the bonds' integer image shifts (never by a
 * minimum-image rule), so any box shear and Lees-Edwards remap is handled.
 *
 * Per triangle: area A, elongation q~ (a nematic, |q~| = ln of the square
 * root of the ratio of principal stretches with respect to the equilateral
 * reference triangle of unit area) and orientation angle theta. The mean
 * elongation of the network is the area-weighted mean
 * Q = sum_n A_n q~_n / sum_n A_n (signed areas; a rare inverted triangle
 * counts with the elongation of its mirror image, docs/triangles.md).
 *
 * The analyser accumulates, from its creation on, the cumulative
 * (time-integrated) contributions to the patch shear of the whole box:
 * - total: V~, the area-weighted mean triangle shear rate (for the whole
 *   periodic box it equals symtl(dh/dt h^-1): zero in a fixed box);
 * - elongation: DQ/Dt = dQ/dt + J (corotational term J of the mean
 *   elongation), including the jumps of Q at topology changes;
 * - t1, extrusion, division: minus the jump of Q at each topology change
 *   of that class, at fixed positions;
 * - correlation D = rotation-elongation (mean(j) - J) + growth-elongation
 *   (-Cov_A(tr L, q~)) parts;
 * - residual: total - (elongation + t1 + division + extrusion +
 *   correlation), the integration (closure) error, reported rather than
 *   absorbed in any term.
 * All tensors are lab-frame (xx, xy) components of symmetric traceless
 * tensors; cumulative values are dimensionless (rates times time).
 *
 * Feeding. The analyser is fed the motion of one network:
 * - attached to a protocol with vx_protocol_attach(): every relaxation is
 *   integrated as continuous motion at fixed topology, and every topology
 *   change is a jump of Q at fixed positions, classified from the
 *   network's event log (vertex/topology.h);
 * - by hand: vx_analyser_advance() (continuous motion at fixed topology)
 *   and vx_analyser_rearrange() (topology change at fixed positions, with
 *   its class given by the caller);
 * - from recorded frames: vx_analyser_feed_frame(), a network per frame
 *   matched to the previous frame through stable cell and vertex ids, any
 *   number of topology changes between frames.
 *
 * Ownership: an analyser borrows nothing; every function takes the network
 * it reads as an argument, and the analyser keeps no pointer into it
 * (a copy of the previous frame is kept for vx_analyser_feed_frame()).
 * Thread safety: one analyser must not be used from two threads at once;
 * distinct analysers are independent.
 */
#ifndef VERTEX_TRIANGULATION_H
#define VERTEX_TRIANGULATION_H

#include <stddef.h>
#include "vertex/common.h"
#include "vertex/network.h"
#include "vertex/protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Opaque handle of a triangulation analyser. @since 0.1 */
typedef struct vx_analyser vx_analyser;

/**
 * @brief Which triangulation an analyser uses (exactly one per analyser;
 *        attach two analysers to get both).
 * @since 0.1
 */
typedef enum vx_triangulation {
  VX_TRIANGULATION_DUAL = 1,       /**< Dual lattice: triangles of cell centroids around vertices. */
  VX_TRIANGULATION_SUBCELLULAR = 2 /**< Subcellular: cell centroid and two consecutive vertices. */
} vx_triangulation;

/**
 * @brief How the continuous motion between two states is integrated. In
 *        both schemes the triangle corners move on straight lines
 *        (linear interpolation of the triangles' edge vectors, which is
 *        linear interpolation of the centroids and of the box).
 * @since 0.1
 */
typedef enum vx_integration {
  /** Exact instantaneous rates (L = dE E^-1 per triangle, the rate
   *  identities of docs/triangles.md) integrated by Gauss-Legendre
   *  quadrature on each sub-interval. DQ/Dt uses the exact change of Q, so
   *  the closure residual is the quadrature error (order 2 x points). */
  VX_INTEGRATION_GAUSS = 0,
  /** TissueMiner's finite-step scheme (docs/triangles.md section 7b): per sub-step the
   *  deformation gradient F = E_k E_{k-1}^-1, shear symtl(F - I),
   *  rotation rotang(F - I), growth ln(A_k / A_{k-1}), angle changes,
   *  all averaged with the areas at the start of the sub-step. First
   *  order: the closure residual falls as 1/substeps. */
  VX_INTEGRATION_FIRST_ORDER = 1
} vx_integration;

/**
 * @brief Class of a topology change, for vx_analyser_rearrange().
 * @since 0.1
 */
typedef enum vx_rearrangement {
  VX_REARRANGEMENT_T1 = 0,        /**< T1 transitions, merges, splits (contributes to t1). */
  VX_REARRANGEMENT_EXTRUSION = 1, /**< Cell extrusions (contributes to extrusion). */
  VX_REARRANGEMENT_DIVISION = 2   /**< Cell divisions (contributes to division). */
} vx_rearrangement;

/**
 * @brief Analyser options; initialise with vx_analyser_options_init().
 * @since 0.1
 */
typedef struct vx_analyser_options {
  size_t struct_size;         /**< sizeof(vx_analyser_options), set by _init. */
  vx_integration integration; /**< Integration scheme. Default ::VX_INTEGRATION_GAUSS. */
  int gauss_points;           /**< Gauss-Legendre points per sub-interval (::VX_INTEGRATION_GAUSS), 1 to 4. Default 1 (the midpoint rule; docs/triangles.md compares 1 and 2). */
  int substeps;               /**< Sub-intervals per continuous update (vx_analyser_advance(), protocol relaxations), >= 1. Default 1 (docs/triangles.md gives the measured closure). */
  int frame_substeps;         /**< Sub-intervals per frame interval (vx_analyser_feed_frame()), >= 1. Default 100 (docs/triangles.md section 7b). */
  double fine_strain;         /**< ::VX_INTEGRATION_GAUSS: a triangle whose strain over the interval, max(|F - I|, |I - F^-1|) (Frobenius, F = E_new E_old^-1), exceeds fine_strain x sub-intervals gets its own ceil(strain / fine_strain) sub-intervals for its per-triangle terms (typically the few triangles next to a T1). > 0. Default 0.05. */
  int max_fine_substeps;      /**< Cap of those per-triangle sub-intervals (also used for triangles inverted or degenerate at an end), >= 1. Default 256. */
} vx_analyser_options;

/**
 * @brief Cumulative shear decomposition of the whole periodic box since
 *        the analyser was created (docs/triangles.md sections 5, 6 and 8).
 *
 * total = elongation + t1 + division + extrusion + correlation + residual
 * holds by construction; the residual is the integration error.
 * @since 0.1
 */
typedef struct vx_shear_decomposition {
  size_t struct_size;              /**< sizeof(vx_shear_decomposition): set by the caller of vx_analyser_cumulative(), which writes only the layout of that size (docs/api-stability.md). @since 0.3 */
  double time;                     /**< Time of the last update [tau_Lambda] (the time given to the feeding call; for the protocol, its time at that call). */
  vx_nematic total;                /**< Cumulative large-scale shear V~. */
  vx_nematic elongation;           /**< Cumulative cell-shape term DQ/Dt = (Q now - Q at creation) + cumulative corotational term. */
  vx_nematic t1;                   /**< Cumulative T1 term T. */
  vx_nematic division;             /**< Cumulative division term C. */
  vx_nematic extrusion;            /**< Cumulative extrusion term E. */
  vx_nematic correlation;          /**< Cumulative correlation term D = rotation_elongation + growth_elongation. */
  vx_nematic rotation_elongation;  /**< Rotation-elongation correlation mean(j) - J, area-weighted mean over triangles (TissueMiner "crc"). */
  vx_nematic growth_elongation;    /**< Growth-elongation correlation -(mean(tr L q~) - mean(tr L) Q) (TissueMiner "cagc"). */
  vx_nematic corotation;           /**< Cumulative corotational term J alone (part of elongation). */
  vx_nematic mean_elongation;      /**< Mean elongation Q of the current state (not cumulative). */
  double mean_area;                /**< Mean triangle area of the current state [A0] (box area / triangle count). */
  double rotation;                 /**< Cumulative area-weighted mean rotation angle [rad], ccw positive. */
  vx_nematic residual;             /**< total - (elongation + t1 + division + extrusion + correlation). */
  vx_nematic inverted_shear;       /**< The part of total carried by inverted triangles (negative area; docs/triangles.md pitfall 10.1). ::VX_INTEGRATION_GAUSS gives them the elongation of their mirror image (docs/triangles.md), so they take part in every term and this is a diagnostic only; ::VX_INTEGRATION_FIRST_ORDER leaves them out of the finite-step terms (as TissueMiner does), so it is part of residual. */
} vx_shear_decomposition;

/**
 * @brief Bookkeeping counters of an analyser.
 * @since 0.1
 */
typedef struct vx_analyser_stats {
  size_t struct_size;         /**< sizeof(vx_analyser_stats): set by the caller of vx_analyser_statistics(), which writes only the layout of that size (docs/api-stability.md). @since 0.3 */
  size_t continuous_updates;  /**< Continuous updates integrated (advance, relaxations, frame intervals). */
  size_t t1_updates;          /**< Topology jumps attributed to T1. */
  size_t extrusion_updates;   /**< Topology jumps attributed to extrusion. */
  size_t division_updates;    /**< Topology jumps attributed to division. */
  size_t mixed_updates;       /**< Protocol topology notifications whose new log entries held several classes (attributed to the first class in the order extrusion, division, T1). */
  size_t rollbacks;           /**< Protocol steps retried after a failure: the analyser went back to its state at the start of the step. */
  size_t rebases;             /**< Protocol starts on a network whose topology differs from the analyser's state: re-based without accumulating. */
  size_t inverted;            /**< Triangles with non-positive area in the current state (see vx_shear_decomposition::inverted_shear). */
  size_t max_inverted;        /**< Largest value of @c inverted seen in any fed state. */
  size_t triangles;           /**< Triangles of the current state. */
} vx_analyser_stats;

/**
 * @brief One triangle of the analyser's current state.
 * @since 0.1
 */
typedef struct vx_triangle {
  double corners[6];  /**< x0, y0, x1, y1, x2, y2 [sqrt(A0)], counter-clockwise; corner 0 in the box's primary cell or near it, corners 1 and 2 unwrapped from it. */
  double area;        /**< Signed area A [A0] (positive for a counter-clockwise triangle). */
  vx_nematic q;       /**< Elongation q~. For area < 0 (an inverted triangle) the analyser's convention: the elongation of the mirror image y -> -y, mirrored back (docs/triangles.md); (0, 0) for area 0. */
  double theta;       /**< Orientation angle theta [rad] in (-pi, pi] (docs/triangles.md section 3.3; -5 pi / 6 for an equilateral triangle with a side along +x); for area < 0 that of the mirror image, 0 for area 0. */
  long owner;         /**< Dual: id of the network vertex the triangle belongs to; subcellular: id of its cell. */
  long corner_id[3];  /**< Dual: id of the cell whose centroid is corner k (-1 for the centre of a fanned high-order vertex); subcellular: -1 for corner 0 (the cell centroid), the vertex ids for corners 1 and 2. */
} vx_triangle;

/**
 * @brief Fill @p opts with the defaults documented field by field.
 * @param[out] opts Options; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_analyser_options_init(vx_analyser_options *opts);

/**
 * @brief Create an analyser with default options on the current state of
 *        @p net; all cumulative values start at zero.
 * @param[out] out  The analyser (owned by the caller; vx_analyser_destroy());
 *                  NULL on failure.
 * @param[in]  kind ::VX_TRIANGULATION_DUAL or ::VX_TRIANGULATION_SUBCELLULAR.
 * @param[in]  net  Network (read only; not kept).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, unknown @p kind);
 *         VX_ERR_TOPOLOGY (@p net fails vx_network_check()); VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_analyser_create(vx_analyser **out, vx_triangulation kind,
                                    const vx_network *net);

/**
 * @brief As vx_analyser_create(), with options.
 * @param[out] out  The analyser; NULL on failure.
 * @param[in]  kind Triangulation.
 * @param[in]  net  Network (read only; not kept).
 * @param[in]  opts Options (copied); NULL means defaults.
 * @return As vx_analyser_create(); VX_ERR_INVALID_ARG also for bad options
 *         (struct_size, unknown scheme, gauss_points outside 1..4,
 *         substeps < 1).
 * @since 0.1
 */
VX_API vx_status vx_analyser_create_with_options(vx_analyser **out, vx_triangulation kind,
                                                 const vx_network *net,
                                                 const vx_analyser_options *opts);

/** @brief Free an analyser; NULL is a no-op. @since 0.1 */
VX_API void vx_analyser_destroy(vx_analyser *a);

/** @brief The triangulation of @p a (0 for NULL). @since 0.1 */
VX_API vx_triangulation vx_analyser_kind(const vx_analyser *a);

/**
 * @brief Integrate a continuous motion: @p net has the topology of the
 *        analyser's state and its vertices and box moved since the last
 *        update (corners interpolated linearly in between).
 * @param[in,out] a    Analyser.
 * @param[in]     net  The network now.
 * @param[in]     time Time of the new state [tau_Lambda], finite.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL, non-finite time);
 *         VX_ERR_TOPOLOGY (@p net does not have the analyser's topology:
 *         other counts, or a topology change that was not reported with
 *         vx_analyser_rearrange()); VX_ERR_NUMERIC (non-finite geometry).
 *         On failure the analyser is unchanged.
 * @since 0.1
 */
VX_API vx_status vx_analyser_advance(vx_analyser *a, const vx_network *net, double time);

/**
 * @brief Record a topology change at fixed positions: the contribution of
 *        class @p cls grows by minus the jump of Q from the analyser's
 *        state to @p net (docs/triangles.md section 6.2). Vertices that the topology
 *        change moved (a merge to the bond midpoint, a split by
 *        +-l_new/2) are part of the jump.
 * @param[in,out] a    Analyser.
 * @param[in]     net  The network after the change.
 * @param[in]     cls  Class of the change.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL, unknown class); VX_ERR_NUMERIC;
 *         VX_ERR_NOMEM. On failure the analyser is unchanged.
 * @since 0.1
 */
VX_API vx_status vx_analyser_rearrange(vx_analyser *a, const vx_network *net,
                                       vx_rearrangement cls);

/**
 * @brief Feed a recorded frame: a network state at a later time, matched
 *        to the previous frame (the network given at creation, or the
 *        last frame) through stable cell ids and vertex ids.
 *
 * Between two frames cells may have rearranged (T1), been extruded
 * (cells of the previous frame absent now, not mothers) and divided
 * (daughters: cells new now, each with a mother in the previous frame).
 * The interval is split as TissueMiner does (docs/triangles.md section 6.4), with the
 * conventions of docs/triangles.md: extruded cells collapse at the old
 * time (E), the old triangulation deforms continuously to the new
 * positions (integrated over frame_substeps sub-intervals), the topology
 * changes at the new positions with daughters merged at their
 * area-weighted centroid (T), and the daughters separate (C).
 *
 * Requirements: each triangle's edges change by less than half the
 * shortest box vector between frames; the analyser must be fed only by
 * frames (mixing with vx_analyser_advance() or a protocol is an error).
 *
 * @param[in,out] a        Analyser.
 * @param[in]     net      The new frame (read only; copied).
 * @param[in]     time     Its time [tau_Lambda], finite.
 * @param[in]     lineage  Pairs (daughter cell id, mother cell id), 2 *
 *                         @p n_lineage longs; NULL to take them from the
 *                         ::VX_EVENT_DIVISION entries of @p net's event log.
 * @param[in]     n_lineage Number of pairs.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL, non-finite time, the analyser
 *         was fed otherwise, a new cell without a mother, a mother not in
 *         the previous frame); VX_ERR_TOPOLOGY (@p net fails
 *         vx_network_check(); a surviving point of the old triangulation
 *         could not be placed, e.g. every neighbour of a vanished vertex
 *         vanished too); VX_ERR_NUMERIC; VX_ERR_NOMEM. On failure the
 *         analyser is unchanged.
 * @since 0.1
 */
VX_API vx_status vx_analyser_feed_frame(vx_analyser *a, const vx_network *net, double time,
                                        const long *lineage, size_t n_lineage);

/**
 * @brief Attach an analyser to a protocol: from then on every step feeds
 *        it (relaxations as continuous motion, topology changes as jumps
 *        classified from the event log: extrusions, divisions, and T1
 *        class for merges, T1s, reverted T1s and splits; the protocol
 *        reports one class per notification). When the protocol retries a
 *        step after a failure (::VX_PHASE_RETRY) the analyser returns to
 *        its state at the start of the step.
 *
 * The analyser is an observer added with vx_protocol_add_observer(), after
 * the observers added before it; any number of analysers can be attached.
 * @param[in,out] p Protocol.
 * @param[in]     a Analyser, borrowed: it must outlive the protocol's use
 *                  of it (destroy the protocol first, or stop stepping).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, the analyser is
 *         already attached to @p p or is fed with frames); VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_protocol_attach(vx_protocol *p, vx_analyser *a);

/**
 * @brief The cumulative decomposition since creation.
 * @param[in]  a Analyser.
 * @param[out] d Filled; set d->struct_size = sizeof *d first (only the
 *               layout of that size is written).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, unknown struct_size:
 *         nothing written).
 * @since 0.1
 */
VX_API vx_status vx_analyser_cumulative(const vx_analyser *a, vx_shear_decomposition *d);

/**
 * @brief Area-weighted mean elongation Q of @p net now, in the
 *        analyser's triangulation; the analyser's state is not changed.
 * @param[in,out] a   Analyser (its scratch memory is used).
 * @param[in]     net Any valid network.
 * @param[out]    q   Q.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument); VX_ERR_NUMERIC;
 *         VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_analyser_mean_elongation(vx_analyser *a, const vx_network *net,
                                             vx_nematic *q);

/**
 * @brief Counters (see ::vx_analyser_stats).
 * @param[in]  a Analyser.
 * @param[out] s Filled; set s->struct_size = sizeof *s first (only the
 *               layout of that size is written).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, unknown struct_size:
 *         nothing written).
 * @since 0.1
 */
VX_API vx_status vx_analyser_statistics(const vx_analyser *a, vx_analyser_stats *s);

/** @brief Number of triangles of the analyser's current state (0 for NULL). @since 0.1 */
VX_API size_t vx_analyser_triangle_count(const vx_analyser *a);

/**
 * @brief Triangle @p i of the analyser's current state (the state of the
 *        last update); the order is stable at fixed topology.
 * @param[in]  a   Analyser.
 * @param[in]  i   Index, < vx_analyser_triangle_count().
 * @param[out] tri Filled.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, index out of range).
 * @since 0.1
 */
VX_API vx_status vx_analyser_triangle(const vx_analyser *a, size_t i, vx_triangle *tri);

/**
 * @brief Shape of a single triangle (docs/triangles.md section 3): area, elongation
 *        q~ and orientation angle theta with respect to the equilateral
 *        reference triangle of unit area.
 * @param[in]  corners x0, y0, x1, y1, x2, y2, finite.
 * @param[out] area    Signed area (may be NULL).
 * @param[out] q       Elongation q~ (may be NULL); (0, 0) if area <= 0.
 * @param[out] theta   Orientation angle in (-pi, pi] (may be NULL); 0 if
 *                     area <= 0.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p corners, non-finite value);
 *         VX_ERR_NUMERIC (area <= 0: the outputs are still written).
 * @since 0.1
 */
VX_API vx_status vx_triangle_shape(const double corners[6], double *area, vx_nematic *q,
                                   double *theta);

#ifdef __cplusplus
}
#endif
#endif
