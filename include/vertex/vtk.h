/**
 * @file vertex/vtk.h
 * @brief VTK output for ParaView and VisIt: one network as a VTK XML
 *        PolyData file (.vtp), and a time series of such frames with a
 *        ParaView collection (.pvd), usable as a protocol observer.
 *
 * Layout of a .vtp file (docs/polygons-vtk.md has the full description):
 * - one Piece; every cell is a polygon with its own copy of its vertices,
 *   unwrapped (written whole, as ParaView users expect) and translated by
 *   a lattice vector so that its centroid lies in the box; with
 *   ::VX_VTK_BONDS every bond is also a line (its own two points, midpoint
 *   in the box);
 * - cell data, one value per VTK cell in VTK's order: the bond lines first
 *   (bond index b), then the polygons (cell index c). Cell fields are NaN
 *   (integers -1 or 0) on the lines, bond fields NaN on the polygons:
 *   "cell_id" (Int64), "area", "perimeter", "shape_index" (P/sqrt(A)),
 *   "elongation" (2 components: Q_xx, Q_xy, vx_network_cell_elongation()),
 *   "elongation_norm" (|Q|), "elongation_angle" (atan2(Q_xy, Q_xx)/2,
 *   rad), "sides" (Int32), "bond_index" (Int64), "tension", "length";
 * - point data "vertex_id" (Int64): the network vertex id of every point;
 * - field data "box" (1 tuple, 4 components: h_xx, h_xy, h_yx, h_yy) and,
 *   in a series, "TimeValue" and "step".
 * vx_network_write_vtk() (declared in vertex/network.h) writes every field;
 * vx_network_write_vtk_fields() a choice.
 * Arrays are inline base64 binary (exact doubles, NaN preserved), little
 * or big endian as the machine. Every file is written atomically
 * (temporary file, fsync, rename).
 */
#ifndef VERTEX_VTK_H
#define VERTEX_VTK_H

#include <stddef.h>
#include "vertex/common.h"
#include "vertex/network.h"
#include "vertex/protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Fields of a .vtp file (bit mask). "cell_id" needs ::VX_VTK_CELL_ID;
 *        the geometry (polygons, "vertex_id", "box") is always written.
 * @since 0.3
 */
typedef enum vx_vtk_field {
  VX_VTK_AREA = 1 << 0,        /**< "area" [A0]. */
  VX_VTK_PERIMETER = 1 << 1,   /**< "perimeter" [sqrt(A0)]. */
  VX_VTK_SHAPE_INDEX = 1 << 2, /**< "shape_index" P / sqrt(A). */
  VX_VTK_ELONGATION = 1 << 3,  /**< "elongation" (Q_xx, Q_xy), "elongation_norm", "elongation_angle". */
  VX_VTK_SIDES = 1 << 4,       /**< "sides" (number of bonds of the cell). */
  VX_VTK_CELL_ID = 1 << 5,     /**< "cell_id" (stable id, vx_network_cell_id()). */
  VX_VTK_BONDS = 1 << 6,       /**< Bonds as lines with "bond_index", "tension" [K A0^{3/2}] and "length" [sqrt(A0)]. */
  VX_VTK_ALL = (1 << 7) - 1    /**< Everything above (vx_network_write_vtk()). */
} vx_vtk_field;

/**
 * @brief Write @p net as VTK XML PolyData with a choice of fields.
 * @param[in] net    Network (positions, box and tensions must be finite).
 * @param[in] path   Output file (.vtp).
 * @param[in] fields Bitwise or of ::vx_vtk_field values (0: geometry only).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, unknown field bits);
 *         VX_ERR_NUMERIC (a non-finite position, box entry or tension: no
 *         file is written); VX_ERR_IO; VX_ERR_NOMEM.
 * @since 0.3
 */
VX_API vx_status vx_network_write_vtk_fields(const vx_network *net, const char *path,
                                             unsigned fields);

/** @brief Opaque handle of a VTK time series (frames + .pvd). @since 0.3 */
typedef struct vx_vtk_series vx_vtk_series;

/**
 * @brief Options of a VTK time series; fill with vx_vtk_series_options_init().
 * @since 0.3
 */
typedef struct vx_vtk_series_options {
  size_t struct_size; /**< sizeof(vx_vtk_series_options), set by _init. */
  long interval;      /**< As an observer: a frame at ::VX_PHASE_STEP_END when the step count is a multiple of @c interval (with vx_protocol_options.record_interval > 1, only steps the protocol reports are seen). Default 1. Must be >= 1. */
  unsigned fields;    /**< Fields of every frame (::vx_vtk_field bits). Default ::VX_VTK_ALL. */
  int write_start;    /**< As an observer: also a frame at ::VX_PHASE_START (1, default) or not (0). */
} vx_vtk_series_options;

/**
 * @brief Fill @p opts with the defaults.
 * @param[out] opts Options; NULL is ignored.
 * @since 0.3
 */
VX_API void vx_vtk_series_options_init(vx_vtk_series_options *opts);

/**
 * @brief Start a time series: frame k goes to PREFIX_kkkkkk.vtp (six digits,
 *        more when needed) and the collection PREFIX.pvd, rewritten
 *        atomically after every frame so that it always lists the frames
 *        written so far (with file names relative to its own directory).
 *        Nothing is written until the first frame; the directory must
 *        exist.
 * @param[out] out    New series (owned by the caller; vx_vtk_series_destroy()); NULL on failure.
 * @param[in]  prefix Path prefix, e.g. "out/run" (copied).
 * @param[in]  opts   Options (copied); NULL means defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p out or @p prefix, empty
 *         prefix, bad @c struct_size, interval < 1, unknown field bits);
 *         VX_ERR_NOMEM.
 * @since 0.3
 */
VX_API vx_status vx_vtk_series_create(vx_vtk_series **out, const char *prefix,
                                      const vx_vtk_series_options *opts);

/**
 * @brief Write one frame of @p net at time @p time and update the .pvd
 *        (the frame's "step" field is then its frame index).
 * @param[in,out] s    Series.
 * @param[in]     net  Network.
 * @param[in]     time Time stamp of the frame [tau_Lambda], finite.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, non-finite time);
 *         VX_ERR_NUMERIC, VX_ERR_IO, VX_ERR_NOMEM as
 *         vx_network_write_vtk_fields() (the series is unchanged: a failed
 *         frame is not listed).
 * @since 0.3
 */
VX_API vx_status vx_vtk_series_write(vx_vtk_series *s, const vx_network *net, double time);

/**
 * @brief The series as a protocol observer (a ::vx_observer_fn): pass it
 *        with the series as @p ctx to vx_protocol_set_observer(). Writes a
 *        frame at ::VX_PHASE_START (if @c write_start) and at
 *        ::VX_PHASE_STEP_END every @c interval steps, with the time and
 *        step of @p obs; other phases are ignored. The protocol does not
 *        own the series: destroy it after the protocol.
 * @param[in] ctx   The ::vx_vtk_series.
 * @param[in] net   The protocol's network.
 * @param[in] phase Phase of the call.
 * @param[in] obs   Observables (time, step); NULL writes with time 0.
 * @return VX_OK, or the status of vx_vtk_series_write() (which aborts the
 *         protocol step); VX_ERR_INVALID_ARG for a NULL @p ctx.
 * @since 0.3
 */
VX_API vx_status vx_vtk_series_observer(void *ctx, const vx_network *net, vx_phase phase,
                                        const vx_observables *obs);

/** @brief Number of frames written so far (0 for NULL). @since 0.3 */
VX_API size_t vx_vtk_series_frame_count(const vx_vtk_series *s);

/** @brief Free a series (the files stay); NULL is a no-op. @since 0.3 */
VX_API void vx_vtk_series_destroy(vx_vtk_series *s);

#ifdef __cplusplus
}
#endif
#endif
