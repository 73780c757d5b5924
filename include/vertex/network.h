/**
 * @file vertex/network.h
 * @brief The periodic polygonal cell network: state, work function,
 *        stress, file format and invariant check.
 *
 * Conventions (docs/conventions.md, physics.md sections 1-4):
 * - Dimensionless units: length sqrt(A0), energy K A0^2, time tau_Lambda.
 * - The periodic box is the upper-triangular matrix h = [[Lx, s], [0, Ly]];
 *   its columns are the lattice vectors (Lx, 0) and (s, Ly).
 * - Vertices are stored wrapped into the box. Every bond m -> n carries an
 *   integer image shift k, so its unwrapped vector is l = R_n - R_m + h k.
 * - Cells are counter-clockwise cycles of bonds; every bond is shared by
 *   exactly two cells (once in each direction).
 * - Indices (vertex, bond, cell) are dense 0..count-1 and change when the
 *   topology changes; ids (vx_network_cell_id()) are stable.
 *
 * Thread safety: a network may be read from several threads at once; any
 * function that modifies it needs exclusive access.
 */
#ifndef VERTEX_NETWORK_H
#define VERTEX_NETWORK_H

#include <stddef.h>
#include "vertex/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Opaque handle to a periodic cell network. @since 0.1 */
typedef struct vx_network vx_network;

/**
 * @brief Mechanical parameters of the work function (paper Eqs. 1 and 7).
 *
 * Filled with the paper's Table I values by vx_mechanics_init(). Per-cell
 * overrides of K, A0 and Gamma and per-bond tensions are set on the network.
 * @since 0.1
 */
typedef struct vx_mechanics {
  size_t struct_size; /**< sizeof(vx_mechanics), set by vx_mechanics_init(). */
  double K;           /**< Area elasticity K (unit). Default 1. Must be >= 0. */
  double A0;          /**< Preferred area A0 (unit). Default 1. Must be > 0. */
  double Gamma;       /**< Perimeter elasticity Gamma [K A0]. Default ::VX_TABLE1_GAMMA = 0.04. Must be >= 0. */
  double Lambda0;     /**< Mean line tension Lambda0 [K A0^{3/2}]; initial tension of every bond. Default ::VX_TABLE1_LAMBDA0 = 0.12. */
  double Sigma_a;     /**< Active stress magnitude Sigma_a [K A0]. Default 0 (Table I gives 0.04 where a scene has active stress). */
  double psi;         /**< Polarity angle psi of the active stress [rad], measured from +x. Default 0. */
} vx_mechanics;

/**
 * @brief Fill @p mech with the defaults (paper Table I, Sigma_a = 0).
 * @param[out] mech Parameters to initialise; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_mechanics_init(vx_mechanics *mech);

/**
 * @brief Create a network of nx x ny regular hexagons in its ground state.
 *
 * The hexagon side is the minimiser of W per cell (a 1-D minimisation over
 * the hexagon size with K, A0, Gamma, Lambda0 of @p mech), the box is
 * Lx = nx sqrt(3) a, Ly = ny (3/2) a, s = 0. Hexagons have a vertex pointing
 * along +y; rows alternate by half a cell, so ny must be even. The regular
 * lattice is force balanced by symmetry.
 *
 * @param[out] out  The new network (owned by the caller; vx_network_destroy()).
 *                  Set to NULL on failure.
 * @param[in]  nx   Cells per row, 2 <= nx <= 4096.
 * @param[in]  ny   Rows, even, 2 <= ny <= 4096.
 * @param[in]  mech Parameters; NULL means vx_mechanics_init() defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG for a NULL @p out, nx/ny out of range or
 *         odd ny, or invalid parameters (NaN, K < 0, A0 <= 0, Gamma < 0,
 *         non-finite Lambda0/Sigma_a/psi, or no positive ground-state size);
 *         VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_network_create_hexagonal(vx_network **out, int nx, int ny,
                                             const vx_mechanics *mech);

/**
 * @brief Deep copy of a network (positions, topology, parameters, ids, log).
 * @param[out] out Copy owned by the caller; NULL on failure.
 * @param[in]  net Network to copy.
 * @return VX_OK, VX_ERR_INVALID_ARG (NULL argument), VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_network_clone(vx_network **out, const vx_network *net);

/** @brief Free a network; NULL is a no-op. @since 0.1 */
VX_API void vx_network_destroy(vx_network *net);

/** @brief Number of vertices. @since 0.1 */
VX_API size_t vx_network_vertex_count(const vx_network *net);
/** @brief Number of cells. @since 0.1 */
VX_API size_t vx_network_cell_count(const vx_network *net);
/** @brief Number of bonds. @since 0.1 */
VX_API size_t vx_network_bond_count(const vx_network *net);

/**
 * @brief The box h = [[Lx, s], [0, Ly]] (Lx = h_xx, Ly = h_yy, s = h_xy).
 * @param[in]  net  Network.
 * @param[out] lx   Lx (may be NULL).
 * @param[out] ly   Ly (may be NULL).
 * @param[out] skew s (may be NULL).
 * @since 0.1
 */
VX_API void vx_network_box(const vx_network *net, double *lx, double *ly, double *skew);

/**
 * @brief The full box matrix h (row-major; columns are the lattice vectors).
 * @param[in]  net Network.
 * @param[out] h   h = [[xx, xy], [yx, yy]]; yx = 0 unless a general
 *                 vx_network_deform() was applied.
 * @since 0.1
 */
VX_API void vx_network_box_matrix(const vx_network *net, vx_tensor *h);

/**
 * @brief The mechanical parameters the network was created with.
 * @param[in]  net  Network.
 * @param[out] mech Copy of the parameters (per-cell overrides not included).
 * @since 0.1
 */
VX_API void vx_network_mechanics(const vx_network *net, vx_mechanics *mech);

/**
 * @brief Work function W (paper Eq. 1 with the active term of Eq. 7).
 *
 * W = sum_a K_a/2 (A_a - A0_a)^2 + sum_b Lambda_b l_b + sum_a Gamma_a/2 L_a^2
 *     - Sigma_a sum_b l_b^T P l_b, with P the unit nematic at angle psi.
 * @return W in units K A0^2 (NaN if a position is NaN).
 * @since 0.1
 */
VX_API double vx_network_energy(const vx_network *net);

/**
 * @brief Largest force max_m |dW/dR_m| on a vertex [K A0^{3/2}].
 * @return The force; NaN if @p net is NULL or scratch memory could not be
 *         allocated (use vx_network_gradient() to avoid the allocation).
 * @since 0.1
 */
VX_API double vx_network_max_force(const vx_network *net);

/**
 * @brief Gradient dW/dR of the work function.
 * @param[in]  net  Network.
 * @param[out] grad 2 * vertex_count doubles (x0, y0, x1, y1, ...).
 * @return VX_OK, VX_ERR_INVALID_ARG (NULL argument).
 * @since 0.1
 */
VX_API vx_status vx_network_gradient(const vx_network *net, double *grad);

/**
 * @brief Virial stress Sigma_ij = (1/A_box) dW/dF_ij under the affine map
 *        l -> F l of all bond vectors at F = I (physics.md section 3).
 * @param[in]  net    Network.
 * @param[out] stress Full tensor [K A0]; it is symmetric when W is
 *                    rotation invariant (no active stress) and the network
 *                    is force balanced.
 * @return VX_OK, VX_ERR_INVALID_ARG (NULL argument).
 * @since 0.1
 */
VX_API vx_status vx_network_stress(const vx_network *net, vx_tensor *stress);

/**
 * @brief Shear stress: the symmetric traceless part of vx_network_stress(),
 *        Sigma~xx = (Sxx - Syy)/2, Sigma~xy = (Sxy + Syx)/2.
 * @return VX_OK, VX_ERR_INVALID_ARG.
 * @since 0.1
 */
VX_API vx_status vx_network_shear_stress(const vx_network *net, vx_nematic *shear);

/**
 * @brief Affine deformation r -> F r of the box and all vertices.
 *
 * The new box matrix is F h and every vertex R maps to F R; image shifts
 * are unchanged, so every unwrapped bond vector maps exactly to F l. A
 * general F (with F_yx != 0) makes h lower-left nonzero: all functions
 * support that (vx_network_box_matrix() returns it). Fails without changing
 * the network if a cell would invert.
 * @param[in,out] net Network.
 * @param[in]     F   Deformation gradient, det F > 0, finite.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL, non-finite, det F <= 0);
 *         VX_ERR_TOPOLOGY (a cell would get a non-positive area; named).
 * @since 0.1
 */
VX_API vx_status vx_network_deform(vx_network *net, const vx_tensor *F);

/**
 * @brief Line tension Lambda of bond @p b; NaN for an index out of range.
 * @since 0.1
 */
VX_API double vx_network_tension(const vx_network *net, size_t b);

/**
 * @brief Set the line tension of bond @p b.
 * @return VX_OK; VX_ERR_INVALID_ARG (index out of range, non-finite value).
 * @since 0.1
 */
VX_API vx_status vx_network_set_tension(vx_network *net, size_t b, double value);

/**
 * @brief Per-cell overrides of K, A0 and Gamma for cell index @p c.
 * @return VX_OK; VX_ERR_INVALID_ARG (index out of range; K < 0, A0 <= 0,
 *         Gamma < 0 or non-finite).
 * @since 0.1
 */
VX_API vx_status vx_network_set_cell_mechanics(vx_network *net, size_t c, double K,
                                               double A0, double Gamma);

/**
 * @brief Read the per-cell K, A0, Gamma of cell @p c (any pointer may be NULL).
 * @return VX_OK; VX_ERR_INVALID_ARG (index out of range).
 * @since 0.1
 */
VX_API vx_status vx_network_cell_mechanics(const vx_network *net, size_t c, double *K,
                                           double *A0, double *Gamma);

/**
 * @brief Vertex positions, wrapped into the box.
 * @param[in]  net Network.
 * @param[out] xy  2 * vertex_count doubles (x0, y0, x1, y1, ...).
 * @since 0.1
 */
VX_API void vx_network_get_positions(const vx_network *net, double *xy);

/**
 * @brief Set vertex positions (wrapped into the box on entry, keeping every
 *        bond's unwrapped vector as given by the new positions and the
 *        stored image shifts).
 * @param[in,out] net Network.
 * @param[in]     xy  2 * vertex_count finite doubles.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL, non-finite value; the network is
 *         unchanged).
 * @since 0.1
 */
VX_API vx_status vx_network_set_positions(vx_network *net, const double *xy);

/** @brief Signed area of cell index @p c (CCW positive); NaN if out of range. @since 0.1 */
VX_API double vx_network_cell_area(const vx_network *net, size_t c);
/** @brief Perimeter of cell index @p c; NaN if out of range. @since 0.1 */
VX_API double vx_network_cell_perimeter(const vx_network *net, size_t c);
/** @brief Number of sides (bonds) of cell index @p c; 0 if out of range. @since 0.1 */
VX_API size_t vx_network_cell_sides(const vx_network *net, size_t c);
/** @brief Stable id of cell index @p c (-1 if out of range). @since 0.1 */
VX_API long vx_network_cell_id(const vx_network *net, size_t c);
/** @brief Stable id of vertex index @p v (-1 if out of range). @since 0.1 */
VX_API long vx_network_vertex_id(const vx_network *net, size_t v);

/**
 * @brief Vertices of cell @p c in CCW order, unwrapped into one connected
 *        copy starting at the cell's first vertex.
 * @param[in]  net  Network.
 * @param[in]  c    Cell index.
 * @param[in]  cap  Capacity of the arrays, in vertices.
 * @param[out] verts Vertex indices (may be NULL), @p cap entries.
 * @param[out] xy   Unwrapped positions (may be NULL), 2 * @p cap doubles.
 * @return The number of sides n (only min(n, cap) entries written); 0 if
 *         @p c is out of range.
 * @since 0.1
 */
VX_API size_t vx_network_cell_polygon(const vx_network *net, size_t c, size_t cap,
                                      size_t *verts, double *xy);

/**
 * @brief Endpoints, image shift and current length of bond @p b.
 * @param[out] m, n  Vertex indices (may be NULL).
 * @param[out] shift Image shift (kx, ky) (may be NULL): l = R_n - R_m + h k.
 * @return The bond length |l|; NaN if @p b is out of range.
 * @since 0.1
 */
VX_API double vx_network_bond(const vx_network *net, size_t b, size_t *m, size_t *n,
                              int shift[2]);

/**
 * @brief Check every invariant of the network: finite state, index ranges,
 *        bond cycles closing (in vertices and in image shifts), every bond
 *        in exactly two cells with opposite directions, V - E + F = 0,
 *        positive cell areas, total area = det h (relative 1e-9).
 * @return VX_OK; VX_ERR_TOPOLOGY or VX_ERR_NUMERIC with the offending
 *         cell, bond or vertex named in vx_last_error().
 * @since 0.1
 */
VX_API vx_status vx_network_check(const vx_network *net);

/**
 * @brief Write the network in the versioned text format (docs/file-format.md):
 *        doubles as C99 hex floats, so reading back is exact.
 *        The write is atomic (temporary file + rename).
 * @return VX_OK; VX_ERR_INVALID_ARG; VX_ERR_NUMERIC (a non-finite value: no
 *         file is written); VX_ERR_IO.
 * @since 0.1
 */
VX_API vx_status vx_network_write(const vx_network *net, const char *path);

/**
 * @brief Read a network written by vx_network_write(), validating counts,
 *        indices, image shifts, orientation and tiling.
 * @param[out] out  The network (owned by the caller); NULL on failure.
 * @param[in]  path File name.
 * @return VX_OK; VX_ERR_INVALID_ARG; VX_ERR_IO (cannot open/read);
 *         VX_ERR_FORMAT (malformed: the message names the line and problem,
 *         including a network that parses but violates an invariant of
 *         vx_network_check(), e.g. does not tile the box);
 *         VX_ERR_VERSION (unknown format version); VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_network_read(vx_network **out, const char *path);

/**
 * @brief Parse a network from a memory buffer in the file format (as
 *        vx_network_read(); used by the fuzzer and for embedded data).
 * @param[out] out  The network; NULL on failure.
 * @param[in]  data Bytes (need not be NUL-terminated).
 * @param[in]  size Number of bytes.
 * @return As vx_network_read(), except VX_ERR_IO.
 * @since 0.1
 */
VX_API vx_status vx_network_read_buffer(vx_network **out, const char *data, size_t size);

#ifdef __cplusplus
}
#endif
#endif
