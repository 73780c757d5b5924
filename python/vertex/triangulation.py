"""The triangle method (vertex/triangulation.h): dual and subcellular
triangulations, triangle shapes, and the decomposition of the large-scale
shear V~ = DQ/Dt + T + C + E + D (paper Sec. III A-B, App. B;
docs/triangles.md). Cumulative values are dimensionless (rates times
time); times in tau_Lambda; areas in A0; lengths in sqrt(A0).
"""
import ctypes
from ctypes import byref, c_double, c_long, c_size_t, c_void_p

import numpy as np

from . import _ffi
from ._base import Options, Resource, as_doubles, darray_ptr, document, nematic, record
from ._ffi import check, lib
from .enums import Integration, Rearrangement, Triangulation

__all__ = ["AnalyserOptions", "Analyser", "ShearDecomposition", "AnalyserStats",
           "triangle_shape"]


class AnalyserOptions(Options):
    _struct = _ffi.VxAnalyserOptions
    _init = "vx_analyser_options_init"
    _fields = {
        "integration": "gauss (exact rates, Gauss-Legendre) or first_order (TissueMiner)",
        "gauss_points": "Gauss-Legendre points per sub-interval, 1 to 4",
        "substeps": "sub-intervals per continuous update, >= 1",
        "frame_substeps": "sub-intervals per frame interval (feed_frame), >= 1",
        "fine_strain": "strain above which a triangle gets its own sub-intervals, > 0",
        "max_fine_substeps": "cap of those per-triangle sub-intervals, >= 1",
    }
    _enums = {"integration": Integration}


document(AnalyserOptions, """Options of an Analyser (vx_analyser_options); keyword arguments of
    Analyser().""")


class ShearDecomposition:
    """Cumulative shear decomposition since the analyser's creation
    (vx_shear_decomposition): every term a Nematic (xx, xy). ``total`` =
    ``elongation`` + ``t1`` + ``division`` + ``extrusion`` +
    ``correlation`` + ``residual`` holds by construction. Also
    ``rotation_elongation``, ``growth_elongation`` (the two parts of
    correlation), ``corotation`` (part of elongation), ``mean_elongation``
    (Q now, not cumulative), ``inverted_shear``, ``mean_area`` [A0],
    ``rotation`` [rad], ``time`` [tau_Lambda]. as_array() gives the terms
    of TERMS as a (len(TERMS), 2) array."""

    TERMS = ("total", "elongation", "t1", "division", "extrusion", "correlation", "residual",
             "rotation_elongation", "growth_elongation", "corotation", "mean_elongation",
             "inverted_shear")

    def __init__(self, c):
        self.__dict__.update(record(c))

    def as_array(self):
        """The terms of TERMS as a (len(TERMS), 2) array of (xx, xy)."""
        return np.array([tuple(getattr(self, t)) for t in self.TERMS])

    def as_dict(self):
        """The fields as a dict."""
        return dict(self.__dict__)

    def __repr__(self):
        return "ShearDecomposition(time=%g, total=%s, t1=%s)" % (self.time, tuple(self.total),
                                                                  tuple(self.t1))


class AnalyserStats:
    """Bookkeeping counters of an analyser (vx_analyser_stats):
    continuous_updates, t1_updates, extrusion_updates, division_updates,
    mixed_updates, rollbacks, rebases, inverted, max_inverted, triangles."""

    def __init__(self, c):
        self.__dict__.update(record(c))

    def as_dict(self):
        """The fields as a dict."""
        return dict(self.__dict__)

    def __repr__(self):
        return "AnalyserStats(%s)" % ", ".join("%s=%d" % kv for kv in self.__dict__.items())


def triangle_shape(corners):
    """(area, q, theta) of one triangle with corners (3, 2) [sqrt(A0)]:
    signed area [A0], elongation q~ (Nematic), orientation angle [rad].
    Raises NumericError for area <= 0."""
    c = as_doubles(corners).reshape(-1)
    if c.shape != (6,):
        raise ValueError("corners must have 6 values (3 corners x, y)")
    area, theta = c_double(), c_double()
    q = _ffi.VxNematic()
    check(lib.vx_triangle_shape(darray_ptr(c), byref(area), byref(q), byref(theta)))
    return area.value, nematic(q), theta.value


class Analyser(Resource):
    """A triangulation analyser on the current state of a network.

    ``Analyser(net, "dual")`` or ``"subcellular"``; AnalyserOptions fields
    as keywords. It borrows nothing (every call takes the network it
    reads). Feed it with Protocol.attach(), advance()/rearrange(), or
    feed_frame() for recorded frames; read cumulative()."""

    _kind = "Analyser"

    def __init__(self, network, kind="dual", options=None, **fields):
        k = int(Triangulation.of(kind))
        out = c_void_p()
        if options is None and not fields:
            check(lib.vx_analyser_create(byref(out), k, network._ptr))
        else:
            opts = AnalyserOptions.coerce(options).copy().update(**fields)
            check(lib.vx_analyser_create_with_options(byref(out), k, network._ptr,
                                                      byref(opts._c)))
        self._adopt(out.value, lib.vx_analyser_destroy)

    @property
    def kind(self):
        """The Triangulation (dual or subcellular)."""
        return Triangulation.of(lib.vx_analyser_kind(self._ptr))

    def advance(self, network, time):
        """Integrate a continuous motion (same topology) up to ``time``."""
        check(lib.vx_analyser_advance(self._ptr, network._ptr, float(time)))

    def rearrange(self, network, cls="t1"):
        """Record a topology change at fixed positions (a Rearrangement)."""
        check(lib.vx_analyser_rearrange(self._ptr, network._ptr, int(Rearrangement.of(cls))))

    def feed_frame(self, network, time, lineage=None):
        """Feed a recorded frame matched through stable ids. ``lineage``:
        pairs (daughter id, mother id), or None to take them from the
        network's division events."""
        if lineage is None:
            check(lib.vx_analyser_feed_frame(self._ptr, network._ptr, float(time), None, 0))
            return
        lin = np.ascontiguousarray(lineage, dtype=np.dtype(c_long)).reshape(-1, 2)
        check(lib.vx_analyser_feed_frame(self._ptr, network._ptr, float(time),
                                         lin.ctypes.data_as(ctypes.POINTER(c_long)),
                                         c_size_t(lin.shape[0])))

    def cumulative(self):
        """The cumulative ShearDecomposition since creation."""
        d = _ffi.VxShearDecomposition(struct_size=ctypes.sizeof(_ffi.VxShearDecomposition))
        check(lib.vx_analyser_cumulative(self._ptr, byref(d)))
        return ShearDecomposition(d)

    def mean_elongation(self, network):
        """Mean elongation Q of ``network`` in this triangulation (Nematic)."""
        q = _ffi.VxNematic()
        check(lib.vx_analyser_mean_elongation(self._ptr, network._ptr, byref(q)))
        return nematic(q)

    def statistics(self):
        """The AnalyserStats counters."""
        s = _ffi.VxAnalyserStats(struct_size=ctypes.sizeof(_ffi.VxAnalyserStats))
        check(lib.vx_analyser_statistics(self._ptr, byref(s)))
        return AnalyserStats(s)

    @property
    def triangle_count(self):
        """Number of triangles of the current state."""
        return lib.vx_analyser_triangle_count(self._ptr)

    def triangle(self, i):
        """Triangle i as a dict: corners (3, 2), area, q (Nematic), theta,
        owner, corner_id (3,)."""
        t = _ffi.VxTriangle()
        check(lib.vx_analyser_triangle(self._ptr, c_size_t(int(i)), byref(t)))
        d = record(t)
        d["corners"] = d["corners"].reshape(3, 2)
        return d

    def triangles(self):
        """Every triangle of the current state as arrays: corners (n, 3, 2)
        [sqrt(A0)], area (n,) [A0], q (n, 2), theta (n,) [rad], owner (n,),
        corner_id (n, 3)."""
        n = self.triangle_count
        out = {"corners": np.empty((n, 3, 2)), "area": np.empty(n), "q": np.empty((n, 2)),
               "theta": np.empty(n), "owner": np.empty(n, dtype=np.int64),
               "corner_id": np.empty((n, 3), dtype=np.int64)}
        t = _ffi.VxTriangle()
        ptr = self._ptr
        for i in range(n):
            check(lib.vx_analyser_triangle(ptr, i, byref(t)))
            out["corners"][i] = np.reshape(t.corners, (3, 2))
            out["area"][i] = t.area
            out["q"][i] = (t.q.xx, t.q.xy)
            out["theta"][i] = t.theta
            out["owner"][i] = t.owner
            out["corner_id"][i] = tuple(t.corner_id)
        return out

    def __repr__(self):
        if self.closed:
            return "<vertex.Analyser (closed)>"
        return "<vertex.Analyser %s, %d triangles>" % (self.kind.name.lower(),
                                                       self.triangle_count)
