"""The periodic cell network (vertex/network.h, the network half of
vertex/topology.h and vertex/vtk.h).

Units (docs/conventions.md): lengths in sqrt(A0), areas in A0, energies in
K A0^2, forces in K A0^(3/2), stresses in K A0, tensions in K A0^(3/2),
time in tau_Lambda. Arrays returned are copies (numpy, float64 unless said
otherwise); changing them does not change the network.
"""
import collections
import ctypes
from ctypes import byref, c_double, c_int, c_size_t, c_void_p

import numpy as np

from . import _ffi
from ._base import Options, Resource, as_doubles, c_tensor, darray_ptr, document, nematic, tensor
from ._ffi import check, cstr, lib
from .enums import EventClass, VtkField
from .topology import CallbackError, Event, EventCounts, RandomSource, TopologyOptions

__all__ = ["Mechanics", "Network", "Box", "Bond", "MeanShape"]

#: The vx_status a Python callback returns to C after raising (the exception
#: itself is raised again once the C call has returned).
_ABORT = -2


class Mechanics(Options):
    _struct = _ffi.VxMechanics
    _init = "vx_mechanics_init"
    _fields = {
        "K": "area elasticity K (unit), >= 0",
        "A0": "preferred area A0 (unit), > 0",
        "Gamma": "perimeter elasticity Gamma [K A0], >= 0",
        "Lambda0": "mean line tension Lambda0 [K A0^(3/2)]; initial tension of every bond",
        "Sigma_a": "active stress magnitude Sigma_a [K A0]",
        "psi": "polarity angle of the active stress [rad] from +x",
    }


document(Mechanics, """Mechanical parameters of the work function (vx_mechanics; paper Eqs.
    1 and 7). The defaults are paper Table I with Sigma_a = 0.""")

Box = collections.namedtuple("Box", "lx ly skew")
Box.__doc__ = "The box h = [[lx, skew], [0, ly]] [sqrt(A0)]."
Bond = collections.namedtuple("Bond", "m n shift length")
Bond.__doc__ = ("Bond endpoints m -> n (vertex indices), image shift (kx, ky): l = R_n - R_m "
                "+ h k, and length |l| [sqrt(A0)].")
MeanShape = collections.namedtuple("MeanShape", "area perimeter shape_index elongation")
MeanShape.__doc__ = ("Network means of the cell shapes: mean area [A0], mean perimeter "
                     "[sqrt(A0)], mean shape index P/sqrt(A), area-weighted mean elongation "
                     "(a Nematic).")


def _mechanics(kw):
    return Mechanics(**kw)


def _box_tensor(box):
    """(lx, ly), (lx, ly, skew) or a 2x2 matrix h -> VxTensor."""
    a = np.asarray(box, dtype=float)
    if a.shape == (2,):
        return _ffi.VxTensor(a[0], 0.0, 0.0, a[1])
    if a.shape == (3,):
        return _ffi.VxTensor(a[0], a[2], 0.0, a[1])
    return c_tensor(a)


class Network(Resource):
    """A periodic network of polygonal cells (an owned vx_network).

    Create one with Network.hexagonal(), Network.from_polygons(),
    Network.voronoi(), Network.read() or Network.from_bytes(); copy with
    clone(). Free it with close() or a ``with`` block (or let it be
    collected); closing a network first closes the protocols that borrow
    it. Indices (vertex, bond, cell) are dense and change with topology
    changes; ids (cell_ids, vertex_ids) are stable.
    """

    _kind = "Network"

    def __init__(self, *args, **kwargs):
        raise TypeError("create a Network with Network.hexagonal(), Network.from_polygons(), "
                        "Network.voronoi(), Network.read() or Network.from_bytes()")

    @classmethod
    def _own(cls, ptr):
        net = cls.__new__(cls)
        net._adopt(ptr, lib.vx_network_destroy)
        return net

    @classmethod
    def _create(cls, fn, *args):
        out = c_void_p()
        check(fn(byref(out), *args))
        return cls._own(out.value)

    # ------------------------------------------------------------ creation
    @classmethod
    def hexagonal(cls, nx, ny, **mechanics):
        """nx x ny regular hexagons in their ground state (ny even, 2 to
        4096 each). ``mechanics``: K, A0, Gamma, Lambda0, Sigma_a, psi
        (see Mechanics; defaults Table I). The hexagon side minimises W per
        cell; box Lx = nx sqrt(3) a, Ly = ny (3/2) a.
        Raises InvalidArgumentError for bad sizes or parameters."""
        mech = _mechanics(mechanics)
        return cls._create(lib.vx_network_create_hexagonal, int(nx), int(ny), byref(mech._c))

    @classmethod
    def from_polygons(cls, xy, cells, box, *, edge_shift=None, tension=None, cell_K=None,
                      cell_A0=None, cell_Gamma=None, merge_tolerance=None, **mechanics):
        """A network from vertex positions and counter-clockwise cells in a
        periodic box (vx_network_create_polygons[_with_options]).

        xy: (n_vertices, 2) positions [sqrt(A0)], any periodic image.
        cells: a sequence of cells, each a sequence of vertex indices,
            counter-clockwise (clockwise cells are refused).
        box: (Lx, Ly), (Lx, Ly, skew) or the 2x2 matrix h.
        Per edge (aligned with the concatenated cells; edge k of a cell runs
        from its vertex k to the next): ``edge_shift`` (n_edges, 2) ints,
        ``tension`` (n_edges,) [K A0^(3/2)]. Per cell: ``cell_K``,
        ``cell_A0``, ``cell_Gamma``. ``merge_tolerance``: vertices closer
        than this many mean cell diameters modulo the box are one (C
        default 1e-9). ``mechanics`` as for hexagonal().
        Raises InvalidArgumentError or TopologyError naming the cell, edge or
        vertex at fault (docs/polygons-vtk.md)."""
        xy = as_doubles(xy)
        if xy.ndim != 2 or xy.shape[1] != 2:
            raise ValueError("xy must have shape (n_vertices, 2), got %s" % (xy.shape,))
        start = [0]
        flat = []
        for c in cells:
            c = [int(v) for v in c]
            flat.extend(c)
            start.append(len(flat))
        start_a = np.asarray(start, dtype=np.uintp)
        flat_a = np.asarray(flat, dtype=np.uintp)
        h = _box_tensor(box)
        mech = _mechanics(mechanics)
        sp = ctypes.POINTER(c_size_t)
        args = (c_size_t(xy.shape[0]), darray_ptr(xy), c_size_t(len(start) - 1),
                start_a.ctypes.data_as(sp), flat_a.ctypes.data_as(sp), byref(h), byref(mech._c))
        extras = (edge_shift, tension, cell_K, cell_A0, cell_Gamma, merge_tolerance)
        if all(e is None for e in extras):
            return cls._create(lib.vx_network_create_polygons, *args)
        opts = _ffi.VxPolygonOptions()
        lib.vx_polygon_options_init(byref(opts))
        keep = []
        n_edges, n_cells = len(flat), len(start) - 1
        if edge_shift is not None:
            es = np.ascontiguousarray(edge_shift, dtype=np.intc)
            if es.shape != (n_edges, 2):
                raise ValueError("edge_shift must have shape (%d, 2)" % n_edges)
            keep.append(es)
            opts.edge_shift = es.ctypes.data_as(ctypes.POINTER(c_int))
        for name, arr, n in (("tension", tension, n_edges), ("cell_K", cell_K, n_cells),
                             ("cell_A0", cell_A0, n_cells), ("cell_Gamma", cell_Gamma, n_cells)):
            if arr is not None:
                a = as_doubles(arr, (n,), name)
                keep.append(a)
                setattr(opts, name, darray_ptr(a))
        if merge_tolerance is not None:
            opts.merge_tolerance = float(merge_tolerance)
        return cls._create(lib.vx_network_create_polygons_with_options, *args, byref(opts))

    @classmethod
    def voronoi(cls, n_cells, aspect=1.0, seed=0, lloyd_steps=0, **mechanics):
        """The periodic Voronoi tessellation of n_cells uniformly random
        seeds (Qhull), optionally Lloyd-relaxed; box area n_cells A0,
        Lx/Ly = aspect. Same seed, same network (bitwise). Not force
        balanced: relax it (a raw start, lloyd_steps=0, may need T1s; ~20-30
        Lloyd steps avoid that). ``seed`` 0 is GSL's default seed."""
        mech = _mechanics(mechanics)
        return cls._create(lib.vx_network_create_voronoi, c_size_t(int(n_cells)),
                           float(aspect), int(seed), int(lloyd_steps), byref(mech._c))

    @classmethod
    def read(cls, path):
        """Read a network file (docs/file-format.md; exact hex doubles).
        Raises InputOutputError, FormatError (line and problem named),
        VersionError."""
        return cls._create(lib.vx_network_read, cstr(path))

    @classmethod
    def from_bytes(cls, data):
        """Parse a network from the bytes of a network file."""
        if isinstance(data, str):
            data = data.encode()
        data = bytes(data)
        return cls._create(lib.vx_network_read_buffer, data, c_size_t(len(data)))

    def clone(self):
        """A deep copy (positions, topology, parameters, ids, event log)."""
        return self._create(lib.vx_network_clone, self._ptr)

    __copy__ = clone

    def __deepcopy__(self, memo):
        return self.clone()

    # ------------------------------------------------------------ output
    def write(self, path):
        """Write the versioned text format atomically (reads back exactly)."""
        check(lib.vx_network_write(self._ptr, cstr(path)))

    def write_vtk(self, path, fields=None):
        """Write VTK XML PolyData (.vtp) for ParaView: ``fields`` a VtkField
        mask (default: every field, vx_network_write_vtk())."""
        if fields is None:
            check(lib.vx_network_write_vtk(self._ptr, cstr(path)))
        else:
            check(lib.vx_network_write_vtk_fields(self._ptr, cstr(path),
                                                  int(VtkField(int(fields)))))

    # ------------------------------------------------------------ counts, box
    @property
    def vertex_count(self):
        """Number of vertices."""
        return lib.vx_network_vertex_count(self._ptr)

    @property
    def cell_count(self):
        """Number of cells."""
        return lib.vx_network_cell_count(self._ptr)

    @property
    def bond_count(self):
        """Number of bonds."""
        return lib.vx_network_bond_count(self._ptr)

    @property
    def box(self):
        """Box(lx, ly, skew) [sqrt(A0)]."""
        lx, ly, s = c_double(), c_double(), c_double()
        lib.vx_network_box(self._ptr, byref(lx), byref(ly), byref(s))
        return Box(lx.value, ly.value, s.value)

    @property
    def box_matrix(self):
        """The box matrix h (2x2; columns are the lattice vectors)."""
        h = _ffi.VxTensor()
        lib.vx_network_box_matrix(self._ptr, byref(h))
        return tensor(h)

    @property
    def mechanics(self):
        """The Mechanics the network was created with (a copy)."""
        m = Mechanics()
        lib.vx_network_mechanics(self._ptr, byref(m._c))
        return m

    # ------------------------------------------------------------ mechanics
    def energy(self):
        """Work function W [K A0^2] (paper Eq. 1 with the active term)."""
        return lib.vx_network_energy(self._ptr)

    def max_force(self):
        """max_m |dW/dR_m| [K A0^(3/2)]."""
        return lib.vx_network_max_force(self._ptr)

    def gradient(self):
        """dW/dR, (vertex_count, 2) [K A0^(3/2)]."""
        g = np.empty((self.vertex_count, 2))
        check(lib.vx_network_gradient(self._ptr, darray_ptr(g)))
        return g

    def forces(self):
        """Forces F = -dW/dR on the vertices, (vertex_count, 2)."""
        return -self.gradient()

    def stress(self):
        """Virial stress tensor (2x2) [K A0]."""
        s = _ffi.VxTensor()
        check(lib.vx_network_stress(self._ptr, byref(s)))
        return tensor(s)

    def shear_stress(self):
        """Shear stress Sigma~ (symmetric traceless part), a Nematic [K A0]."""
        s = _ffi.VxNematic()
        check(lib.vx_network_shear_stress(self._ptr, byref(s)))
        return nematic(s)

    def deform(self, F):
        """Affine map r -> F r of box and vertices (F 2x2, det F > 0).
        Raises TopologyError (unchanged network) if a cell would invert."""
        f = c_tensor(F)
        check(lib.vx_network_deform(self._ptr, byref(f)))

    def tension(self, b):
        """Line tension of bond b [K A0^(3/2)]."""
        v = lib.vx_network_tension(self._ptr, self._index(b, self.bond_count, "bond"))
        return v

    def set_tension(self, b, value):
        """Set the line tension of bond b [K A0^(3/2)] (finite)."""
        check(lib.vx_network_set_tension(self._ptr, c_size_t(int(b)), float(value)))

    @property
    def tensions(self):
        """Every bond's line tension, (bond_count,) [K A0^(3/2)]; assign an
        array of that length to set them all (nothing changes if a value is
        refused)."""
        return self._per_index(lib.vx_network_tension, float, self.bond_count)

    @tensions.setter
    def tensions(self, values):
        v = as_doubles(values, (self.bond_count,), "tensions")
        if not np.all(np.isfinite(v)):
            raise ValueError("tensions must be finite")
        ptr = self._ptr
        for b, x in enumerate(v):
            check(lib.vx_network_set_tension(ptr, b, x))

    def set_cell_mechanics(self, c, K=None, A0=None, Gamma=None):
        """Per-cell K, A0, Gamma of cell c (None keeps the current value)."""
        k0, a0, g0 = self.cell_mechanics(c)
        check(lib.vx_network_set_cell_mechanics(
            self._ptr, c_size_t(int(c)), k0 if K is None else float(K),
            a0 if A0 is None else float(A0), g0 if Gamma is None else float(Gamma)))

    def cell_mechanics(self, c):
        """(K, A0, Gamma) of cell c."""
        k, a, g = c_double(), c_double(), c_double()
        check(lib.vx_network_cell_mechanics(self._ptr, c_size_t(int(c)), byref(k), byref(a),
                                            byref(g)))
        return k.value, a.value, g.value

    # ------------------------------------------------------------ geometry
    @property
    def positions(self):
        """Vertex positions wrapped into the box, (vertex_count, 2)
        [sqrt(A0)]. Assign an (n, 2) array to move the vertices (the stored
        image shifts keep every bond vector as the new positions give)."""
        xy = np.empty((self.vertex_count, 2))
        lib.vx_network_get_positions(self._ptr, darray_ptr(xy))
        return xy

    @positions.setter
    def positions(self, xy):
        a = as_doubles(xy, (self.vertex_count, 2), "positions")
        check(lib.vx_network_set_positions(self._ptr, darray_ptr(a)))

    def _index(self, i, n, what):
        i = int(i)
        if not 0 <= i < n:
            raise IndexError("%s index %d out of range (%d %ss)" % (what, i, n, what))
        return i

    def _per_index(self, fn, dtype=float, count=None):
        """fn(net, i) for every cell index i (or every index below count)."""
        ptr = self._ptr
        n = self.cell_count if count is None else count
        return np.array([fn(ptr, i) for i in range(n)], dtype=dtype)

    @property
    def cell_areas(self):
        """Signed cell areas (CCW positive), (cell_count,) [A0]."""
        return self._per_index(lib.vx_network_cell_area)

    @property
    def cell_perimeters(self):
        """Cell perimeters, (cell_count,) [sqrt(A0)]."""
        return self._per_index(lib.vx_network_cell_perimeter)

    @property
    def cell_shape_indices(self):
        """Shape index P/sqrt(A) per cell (3.722 for a regular hexagon)."""
        return self._per_index(lib.vx_network_cell_shape_index)

    @property
    def cell_sides(self):
        """Number of sides (= neighbours) per cell, int array."""
        return self._per_index(lib.vx_network_cell_sides, np.int64)

    @property
    def cell_ids(self):
        """Stable id of every cell index, int array."""
        return self._per_index(lib.vx_network_cell_id, np.int64)

    @property
    def vertex_ids(self):
        """Stable id of every vertex index, int array."""
        return self._per_index(lib.vx_network_vertex_id, np.int64, self.vertex_count)

    @property
    def vertex_degrees(self):
        """Bonds at every vertex (3, or >= 4 for a high-order vertex)."""
        return self._per_index(lib.vx_network_vertex_degree, np.int64, self.vertex_count)

    @property
    def cell_centroids(self):
        """Area-weighted centroids, (cell_count, 2) [sqrt(A0)], in each
        cell's unwrapped copy (may lie outside the box)."""
        ptr = self._ptr
        out = np.empty((self.cell_count, 2))
        for c in range(self.cell_count):
            check(lib.vx_network_cell_centroid(ptr, c, darray_ptr(out[c])))
        return out

    @property
    def cell_elongations(self):
        """Cell elongation Q (xx, xy) per cell, (cell_count, 2)
        (dimensionless; the triangle method's cell elongation)."""
        ptr = self._ptr
        out = np.empty((self.cell_count, 2))
        q = _ffi.VxNematic()
        for c in range(self.cell_count):
            check(lib.vx_network_cell_elongation(ptr, c, byref(q)))
            out[c] = (q.xx, q.xy)
        return out

    def mean_shape(self):
        """MeanShape(area, perimeter, shape_index, elongation): network means."""
        a, p, s = c_double(), c_double(), c_double()
        q = _ffi.VxNematic()
        check(lib.vx_network_mean_shape(self._ptr, byref(a), byref(p), byref(s), byref(q)))
        return MeanShape(a.value, p.value, s.value, nematic(q))

    def cell_polygon(self, c):
        """(vertex indices, (n, 2) positions) of cell c, CCW, unwrapped into
        one connected copy starting at its first vertex."""
        ptr = self._ptr
        c = self._index(c, self.cell_count, "cell")
        n = lib.vx_network_cell_sides(ptr, c)
        verts = np.empty(n, dtype=np.uintp)
        xy = np.empty((n, 2))
        got = lib.vx_network_cell_polygon(ptr, c, n, verts.ctypes.data_as(
            ctypes.POINTER(c_size_t)), darray_ptr(xy))
        assert got == n
        return verts.astype(np.int64), xy

    def polygons(self):
        """Every cell's unwrapped polygon, a list of (n_c, 2) arrays."""
        return [self.cell_polygon(c)[1] for c in range(self.cell_count)]

    def bond(self, b):
        """Bond(m, n, shift, length) of bond b."""
        b = self._index(b, self.bond_count, "bond")
        m, n = c_size_t(), c_size_t()
        k = (c_int * 2)()
        length = lib.vx_network_bond(self._ptr, b, byref(m), byref(n), k)
        return Bond(m.value, n.value, (k[0], k[1]), length)

    def bonds(self):
        """(endpoints (nb, 2) int, shifts (nb, 2) int, lengths (nb,))."""
        nb = self.bond_count
        ends = np.empty((nb, 2), dtype=np.int64)
        shifts = np.empty((nb, 2), dtype=np.int64)
        lengths = np.empty(nb)
        ptr = self._ptr
        m, n = c_size_t(), c_size_t()
        k = (c_int * 2)()
        for b in range(nb):
            lengths[b] = lib.vx_network_bond(ptr, b, byref(m), byref(n), k)
            ends[b] = (m.value, n.value)
            shifts[b] = (k[0], k[1])
        return ends, shifts, lengths

    def check(self):
        """Check every invariant; raises TopologyError or NumericError naming
        the offending cell, bond or vertex."""
        check(lib.vx_network_check(self._ptr))

    # ------------------------------------------------------------ topology
    def t1(self, bond, turn=1, length=0.02, time=0.0):
        """Forced T1 of a bond (turn +1 CCW, -1 CW); the new bond gets
        ``length`` [sqrt(A0)]. Logged as one T1 event."""
        check(lib.vx_network_t1(self._ptr, c_size_t(int(bond)), int(turn), float(length),
                                float(time)))

    def set_bond_length(self, bond, length):
        """Move a bond's ends symmetrically to the given length [sqrt(A0)]."""
        check(lib.vx_network_set_bond_length(self._ptr, c_size_t(int(bond)), float(length)))

    def divide(self, cell, angle, tension=None, time=0.0):
        """Divide a cell through its centroid at ``angle`` [rad] to +x; the
        new bond gets ``tension`` (default the network's Lambda0). The
        daughters take index ``cell`` and cell_count - 1."""
        if tension is None:
            tension = self.mechanics.Lambda0
        check(lib.vx_network_divide(self._ptr, c_size_t(int(cell)), float(angle),
                                    float(tension), float(time)))

    def extrude(self, cell, time=0.0):
        """Remove a cell, merging its vertices into one at its centroid;
        returns that vertex's index (resolve it with apply_topology())."""
        v = c_size_t()
        check(lib.vx_network_extrude(self._ptr, c_size_t(int(cell)), float(time), byref(v)))
        return v.value

    @property
    def event_count(self):
        """Number of events in the log."""
        return lib.vx_network_event_count(self._ptr)

    def event(self, i):
        """Event i of the log (0 = oldest)."""
        ev = _ffi.VxEvent()
        check(lib.vx_network_event(self._ptr, c_size_t(int(i)), byref(ev)))
        return Event(ev)

    def events(self):
        """The event log, a list of Event (oldest first)."""
        return [self.event(i) for i in range(self.event_count)]

    def clear_events(self):
        """Empty the event log."""
        lib.vx_network_clear_events(self._ptr)

    def apply_topology(self, options=None, rng=None, time=0.0):
        """One pass of topology changes (vx_topology_apply): extrusions,
        merges, splits, divisions. ``options`` a TopologyOptions or dict;
        ``rng`` a random source (RandomSource.of(); may be None only when no
        random number is needed). Returns (EventCounts of the pass,
        changed). The network is unchanged on failure."""
        opts = TopologyOptions.coerce(options)
        src = RandomSource.of(rng, library_gaussian=True)
        counts = _ffi.VxEventCounts()
        changed = c_int()
        uniform = src._cu if src is not None else _ffi.UNIFORM_FN()
        st = lib.vx_topology_apply(self._ptr, byref(opts._c), uniform, None, float(time),
                                   byref(counts), byref(changed))
        if src is not None:
            src.error.reraise()
        check(st)
        return EventCounts.from_c(counts), bool(changed.value)

    def topology_pass(self, options=None, rng=None, time=0.0, on_class=None):
        """One pass with a full random source and an optional report per
        class (vx_topology_pass). ``on_class(network, event_class, events)``
        is called after each class that made an event (EventClass, the list
        of its Event); an exception it raises stops the pass (the classes
        reported so far stay applied) and is raised here.
        Returns (EventCounts, changed)."""
        opts = TopologyOptions.coerce(options)
        src = RandomSource.of(rng)
        counts = _ffi.VxEventCounts()
        changed = c_int()
        err = CallbackError()
        if on_class is not None:
            def _report(_ctx, _net, cls, first, count):
                try:
                    on_class(self, EventClass.of(cls), [self.event(first + i)
                                                        for i in range(count)])
                    return 0
                except BaseException as exc:
                    err.capture(exc)
                    return _ABORT
            cb = _ffi.TOPOLOGY_CLASS_FN(_report)
        else:
            cb = _ffi.TOPOLOGY_CLASS_FN()
        st = lib.vx_topology_pass(self._ptr, byref(opts._c), src._ref if src else None,
                                  float(time), cb, None, byref(counts), byref(changed))
        if src is not None:
            src.error.reraise()
        err.reraise()
        check(st)
        return EventCounts.from_c(counts), bool(changed.value)

    def ou_step(self, delta_lambda, dt, lambda0=None, tau=1.0, rng=None):
        """The exact Ornstein-Uhlenbeck step of every tension (paper Eq. 2):
        Lambda <- lambda0 + (Lambda - lambda0) e^(-dt/tau) + delta_lambda
        sqrt(1 - e^(-2dt/tau)) xi. ``lambda0`` defaults to the network's
        Lambda0; dt, tau [tau_Lambda]; ``rng`` gives the normal deviates."""
        if lambda0 is None:
            lambda0 = self.mechanics.Lambda0
        src = RandomSource.of(rng)
        st = lib.vx_network_ou_step(self._ptr, float(lambda0), float(delta_lambda), float(dt),
                                    float(tau), src._ref if src else None)
        if src is not None:
            src.error.reraise()
        check(st)

    def __repr__(self):
        if self.closed:
            return "<vertex.Network (closed)>"
        return "<vertex.Network %d cells, %d bonds, %d vertices>" % (
            self.cell_count, self.bond_count, self.vertex_count)
