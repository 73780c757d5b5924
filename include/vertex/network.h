/**
 * @file vertex/network.h
 * @brief The periodic polygonal cell network: state, work function,
 *        stress, file format and invariant check.
 *
 * Conventions (docs/conventions.md, docs/physics.md sections 1-4):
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
 *        l -> F l of all bond vectors at F = I (docs/physics.md section 3).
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

/* ------------------------------------------------------------------------ */
/* Since 0.3: networks from polygons and from Voronoi seeds, cell shape      */

/**
 * @brief Optional extras of vx_network_create_polygons_with_options();
 *        initialise with vx_polygon_options_init().
 *
 * Every array is borrowed for the duration of the call only; NULL means
 * "not given". Per-edge arrays are aligned with @c cell_vertices: entry
 * @c cell_start[c] + k belongs to edge k of cell c, the edge from
 * @c cell_vertices[cell_start[c] + k] to the next vertex of the cell (the
 * last edge closes the cycle). docs/polygons-vtk.md has the full rules.
 * @since 0.3
 */
typedef struct vx_polygon_options {
  size_t struct_size;        /**< sizeof(vx_polygon_options), set by vx_polygon_options_init(). */
  const int *edge_shift;     /**< 2 ints per edge, (k1, k2): the edge vector is R_n - R_m + h k with R the positions as given. NULL (default): the minimum-image rule (every edge must span less than half the box along each lattice vector). Entries in [-1000000, 1000000]. */
  const double *tension;     /**< 1 line tension per edge [K A0^{3/2}], finite; the two edges of a bond (one in each of its cells) must carry the same value. NULL (default): every bond gets vx_mechanics.Lambda0. */
  const double *cell_K;      /**< Per-cell K (n_cells values, >= 0); NULL (default): vx_mechanics.K. */
  const double *cell_A0;     /**< Per-cell A0 (n_cells values, > 0); NULL (default): vx_mechanics.A0. */
  const double *cell_Gamma;  /**< Per-cell Gamma (n_cells values, >= 0); NULL (default): vx_mechanics.Gamma. */
  double merge_tolerance;    /**< Vertices closer than merge_tolerance x sqrt(det h / n_cells) (the mean cell diameter), modulo the box, are one vertex (e.g. a boundary vertex exported once on each side of the box). Default 1e-9; 0 switches merging off; at most 1e-2. */
} vx_polygon_options;

/**
 * @brief Fill @p opts with the defaults (nothing given: minimum-image
 *        edges, tensions Lambda0, uniform cell mechanics).
 * @param[out] opts Options; NULL is ignored.
 * @since 0.3
 */
VX_API void vx_polygon_options_init(vx_polygon_options *opts);

/**
 * @brief Create a network from vertex positions and cells given as
 *        counter-clockwise vertex-index lists in a periodic box.
 *
 * Bonds are derived from the cell edges: an edge m -> n of one cell and the
 * edge n -> m (opposite image shift) of another are one bond. Cell indices
 * and ids are kept as given. Vertices that coincide modulo the box (within
 * vx_polygon_options.merge_tolerance, default 1e-9 cell diameters) are
 * merged into the one with the smallest index; vertex indices are the
 * input indices when nothing is merged, and the vertex id is always the
 * input index of the vertex (vx_network_vertex_id()). Bond b is numbered
 * in the order of first appearance as a cell edge (cell 0 edge 0, edge 1,
 * ...) and points the way that first edge runs. Positions are wrapped into
 * the box, keeping every edge vector.
 *
 * Periodicity: a vertex may be given at any periodic image, inside or
 * outside the box (within 10^6 box lengths). An edge's image shift comes
 * from the minimum-image rule in lattice coordinates u = h^-1 R: the edge
 * from m to n is the vector R_n - R_m + h k with k the integer vector
 * nearest to -(u_n - u_m), so every edge must span less than half the box
 * along each lattice vector (edges spanning 0.4999 or more are refused as
 * ambiguous). Give explicit shifts (vx_polygon_options.edge_shift, through
 * vx_network_create_polygons_with_options()) for longer edges or strongly
 * sheared boxes.
 *
 * Checks, in this order, each with a message naming the cell, edge or
 * vertex and the numbers involved (docs/polygons-vtk.md lists them):
 * arguments, box and mechanics; finite coordinates; offsets and indices;
 * a cell with fewer than 3 vertices or a repeated vertex; an edge spanning
 * half the box; a zero-length edge; a cell listed twice; an edge used twice
 * in the same direction or with no partner (overlap, gap, unmatched
 * periodic vertex); a vertex of degree < 2; a cell that wraps around the
 * torus; a clockwise or degenerate cell; a self-intersecting cell; cells
 * overlapping at a vertex (angles around it not summing to 2 pi);
 * V - E + F != 0; a total cell area different from the box area det h
 * (relative 1e-9); finally vx_network_check().
 *
 * @param[out] out           The new network (owned by the caller;
 *                           vx_network_destroy()); NULL on failure.
 * @param[in]  n_vertices    Number of vertices, 1 to INT_MAX / 2.
 * @param[in]  xy            2 * @p n_vertices finite coordinates (x0, y0, x1, ...) [sqrt(A0)].
 * @param[in]  n_cells       Number of cells, >= 1.
 * @param[in]  cell_start    @p n_cells + 1 offsets into @p cell_vertices:
 *                           cell c is cell_vertices[cell_start[c] ..
 *                           cell_start[c+1] - 1]; cell_start[0] = 0,
 *                           non-decreasing, total <= INT_MAX / 2.
 * @param[in]  cell_vertices Vertex indices of every cell in counter-clockwise
 *                           order (CCW = positive signed area; clockwise
 *                           cells are refused, not reversed).
 * @param[in]  box           h: xx = Lx > 0, xy = skew s, yx = 0, yy = Ly > 0, finite.
 * @param[in]  mech          Parameters; NULL means vx_mechanics_init() defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG (a NULL pointer, a count out of range,
 *         a bad box or mechanics, a non-finite coordinate, a bad offset,
 *         an index out of range, an empty or 2-vertex cell, a repeated
 *         vertex in a cell, an ambiguous edge); VX_ERR_TOPOLOGY (the cells
 *         do not form a tiling of the torus: the message says how);
 *         VX_ERR_NOMEM. On failure nothing is allocated and nothing the
 *         caller passed is changed.
 * @since 0.3
 */
VX_API vx_status vx_network_create_polygons(vx_network **out, size_t n_vertices,
                                            const double *xy, size_t n_cells,
                                            const size_t *cell_start,
                                            const size_t *cell_vertices,
                                            const vx_tensor *box, const vx_mechanics *mech);

/**
 * @brief vx_network_create_polygons() with explicit edge image shifts,
 *        per-bond tensions and per-cell mechanics.
 * @param[out] out           As vx_network_create_polygons().
 * @param[in]  n_vertices    As vx_network_create_polygons().
 * @param[in]  xy            As vx_network_create_polygons().
 * @param[in]  n_cells       As vx_network_create_polygons().
 * @param[in]  cell_start    As vx_network_create_polygons().
 * @param[in]  cell_vertices As vx_network_create_polygons().
 * @param[in]  box           As vx_network_create_polygons().
 * @param[in]  mech          As vx_network_create_polygons().
 * @param[in]  opts          Extras (see vx_polygon_options); NULL means
 *                           vx_polygon_options_init() defaults.
 * @return As vx_network_create_polygons(), plus VX_ERR_INVALID_ARG for a
 *         bad @c struct_size, a shift out of range, a non-finite or
 *         mismatched tension, or a bad per-cell K, A0 or Gamma;
 *         VX_ERR_TOPOLOGY when explicit shifts make a cell not close.
 * @since 0.3
 */
VX_API vx_status vx_network_create_polygons_with_options(
    vx_network **out, size_t n_vertices, const double *xy, size_t n_cells,
    const size_t *cell_start, const size_t *cell_vertices, const vx_tensor *box,
    const vx_mechanics *mech, const vx_polygon_options *opts);

/**
 * @brief Create a disordered network: the periodic Voronoi tessellation of
 *        @p n_cells uniformly random seeds, optionally Lloyd-relaxed.
 *
 * The box is rectangular (no skew) with area n_cells * A0 and Lx / Ly =
 * @p aspect. The seeds are drawn from GSL's mt19937 seeded with @p seed
 * (owned by the call: no global state); each of @p lloyd_steps Lloyd steps
 * moves every seed to the area-weighted centroid of its Voronoi cell. The
 * Delaunay triangulation comes from Qhull's reentrant library (qhull_r) on
 * the seeds and their periodic images within a margin of the box; every
 * triangle used is certified periodic-Delaunay (its circumcircle lies inside
 * the replicated region; otherwise the margin is doubled). The network is
 * then built by vx_network_create_polygons_with_options() with exact image
 * shifts: vertex m is the Voronoi vertex of Delaunay triangle m, cell c the
 * Voronoi cell of seed c. Vertices are 3-fold. The network is not force
 * balanced: relax it with vx_solver_relax() (a raw Poisson-Voronoi start,
 * @p lloyd_steps = 0, has bonds that collapse: force balance then needs T1
 * transitions; ~20-30 Lloyd steps avoid that, docs/polygons-vtk.md). The
 * same seed, arguments and build give a bitwise identical network. In a
 * box only a few cells wide a cell can touch its own periodic image, which
 * a network cannot represent: the seeds are then drawn again from the same
 * generator (deterministically), up to 20 times; a box less than ~2 cells
 * wide fails. Qhull prints nothing (its messages are captured and quoted
 * in vx_last_error()).
 *
 * @param[out] out         The new network (owned by the caller); NULL on failure.
 * @param[in]  n_cells     Number of cells, 4 to 10^7.
 * @param[in]  aspect      Lx / Ly, finite, in [0.01, 100].
 * @param[in]  seed        Seed of the generator (0 is GSL's default seed 4357).
 * @param[in]  lloyd_steps Lloyd steps, 0 to 10000.
 * @param[in]  mech        Parameters (A0 sets the box area); NULL means defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p out, a count or aspect out of
 *         range, bad mechanics); VX_ERR_NUMERIC (Qhull failed, the box is
 *         too narrow, or the tessellation is degenerate, e.g. cocircular
 *         seeds; the message says which); VX_ERR_NOMEM.
 * @since 0.3
 */
VX_API vx_status vx_network_create_voronoi(vx_network **out, size_t n_cells, double aspect,
                                           unsigned long seed, int lloyd_steps,
                                           const vx_mechanics *mech);

/**
 * @brief Write @p net as VTK XML PolyData (.vtp) for ParaView / VisIt with
 *        every field: cells as polygons, written whole (unwrapped), with
 *        area, perimeter, shape index, elongation (Q_xx, Q_xy, |Q|, angle),
 *        sides and cell id; bonds as lines with tension and length; the box
 *        as field data. The layout and the choice of fields
 *        (vx_network_write_vtk_fields(), time series) are in vertex/vtk.h.
 *        The write is atomic (temporary file, fsync, rename).
 * @param[in] net  Network (positions, box and tensions must be finite).
 * @param[in] path Output file, conventionally ending in .vtp.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument); VX_ERR_NUMERIC (a
 *         non-finite position, box entry or tension: no file is written);
 *         VX_ERR_IO; VX_ERR_NOMEM.
 * @since 0.3
 */
VX_API vx_status vx_network_write_vtk(const vx_network *net, const char *path);

/**
 * @brief Shape index P / sqrt(A) of cell @p c (3.722 for a regular hexagon).
 * @param[in] net Network.
 * @param[in] c   Cell index.
 * @return The shape index (dimensionless); NaN if @p c is out of range or
 *         the area is not positive.
 * @since 0.3
 */
VX_API double vx_network_cell_shape_index(const vx_network *net, size_t c);

/**
 * @brief Area-weighted centroid of cell @p c (docs/triangles.md), in the
 *        unwrapped copy of vx_network_cell_polygon() (it may lie outside
 *        the box).
 * @param[in]  net Network.
 * @param[in]  c   Cell index.
 * @param[out] xy  The centroid (x, y) [sqrt(A0)].
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, index out of range);
 *         VX_ERR_NUMERIC (the cell area is not positive).
 * @since 0.3
 */
VX_API vx_status vx_network_cell_centroid(const vx_network *net, size_t c, double xy[2]);

/**
 * @brief Elongation Q of cell @p c: the area-weighted mean of the
 *        elongations q~ of its subcellular triangles (centroid, v_k,
 *        v_k+1), the triangle method's cell elongation (Merkel et al. 2017;
 *        docs/triangles.md section 2.3). The area-weighted mean of Q
 *        over all cells is the subcellular analyser's mean elongation.
 *        |Q| = sqrt(Q_xx^2 + Q_xy^2) and the axis angle
 *        atan2(Q_xy, Q_xx) / 2 [rad] follow (docs/physics.md section 6).
 * @param[in]  net Network.
 * @param[in]  c   Cell index.
 * @param[out] q   Q (dimensionless; 0 for a regular polygon).
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL argument, index out of range);
 *         VX_ERR_NUMERIC (the cell area is not positive).
 * @since 0.3
 */
VX_API vx_status vx_network_cell_elongation(const vx_network *net, size_t c, vx_nematic *q);

/**
 * @brief Network means of the cell shapes (the values vx_observables
 *        carries): mean area sum A / N, mean perimeter, unweighted mean
 *        shape index, and the area-weighted mean cell elongation
 *        sum A_c Q_c / sum A_c. Any output pointer may be NULL.
 * @param[in]  net              Network.
 * @param[out] mean_area        Mean cell area [A0].
 * @param[out] mean_perimeter   Mean cell perimeter [sqrt(A0)].
 * @param[out] mean_shape_index Mean of P / sqrt(A).
 * @param[out] mean_elongation  Area-weighted mean cell elongation.
 * @return VX_OK; VX_ERR_INVALID_ARG (NULL @p net); VX_ERR_NUMERIC (a cell
 *         area is not positive: outputs are NaN).
 * @since 0.3
 */
VX_API vx_status vx_network_mean_shape(const vx_network *net, double *mean_area,
                                       double *mean_perimeter, double *mean_shape_index,
                                       vx_nematic *mean_elongation);

#ifdef __cplusplus
}
#endif
#endif
