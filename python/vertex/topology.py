"""Topology changes (vertex/topology.h): options, logged events, event
counts, and random sources for the functions that draw random numbers.

The operations themselves are Network methods: Network.t1(),
set_bond_length(), divide(), extrude(), apply_topology(),
topology_pass(), ou_step(), events(), clear_events().
"""
import ctypes
import math

from . import _ffi
from ._base import Options, document
from .enums import EventType

__all__ = ["TopologyOptions", "Event", "EventCounts", "RandomSource", "event_type_name",
           "event_type_class"]


class TopologyOptions(Options):
    _struct = _ffi.VxTopologyOptions
    _init = "vx_topology_options_init"
    _fields = {
        "l_t1": "merge threshold l_T1 [sqrt(A0)]: bonds shorter than this merge; 0 disables merges",
        "l_new": "length of the bond a split creates [sqrt(A0)], > l_t1",
        "a_min": "extrusion threshold A_min [A0]: smaller cells are extruded; 0 disables",
        "constant_cell_number": "every extrusion is followed by a random division",
        "lambda0": "mean tension of a new bond [K A0^(3/2)] (a Protocol uses its own)",
        "delta_lambda": "std of the tension of a new bond [K A0^(3/2)] (a Protocol uses its own)",
    }
    _bools = frozenset({"constant_cell_number"})


document(TopologyOptions, """Thresholds of the topology rules (vx_topology_options).

    ``TopologyOptions(l_t1=0.005)``: every field not given keeps its C
    default (vx_topology_options_init()).""")


class EventCounts(tuple):
    """Cumulative topology event counts (vx_event_counts): ``t1``,
    ``t1_reverted``, ``extrusions``, ``divisions``, ``merges``, ``splits``.
    Counts add with ``+``."""

    __slots__ = ()
    _names = ("t1", "t1_reverted", "extrusions", "divisions", "merges", "splits")

    def __new__(cls, t1=0, t1_reverted=0, extrusions=0, divisions=0, merges=0, splits=0):
        return tuple.__new__(cls, (t1, t1_reverted, extrusions, divisions, merges, splits))

    @classmethod
    def from_c(cls, c):
        """From a VxEventCounts struct."""
        return cls(*(getattr(c, n) for n in cls._names))

    def to_c(self):
        """As a VxEventCounts struct."""
        return _ffi.VxEventCounts(*self)

    def __add__(self, other):
        if not isinstance(other, EventCounts):
            return NotImplemented
        return EventCounts(*(a + b for a, b in zip(self, other)))

    def as_dict(self):
        """The six counts by name."""
        return dict(zip(self._names, self))

    def __repr__(self):
        return "EventCounts(%s)" % ", ".join("%s=%d" % kv for kv in self.as_dict().items())


for _i, _n in enumerate(EventCounts._names):
    setattr(EventCounts, _n, property(lambda self, i=_i: tuple.__getitem__(self, i),
                                      doc="Number of %s events." % _n))


class Event:
    """One logged topology event (vx_event); cells and vertices by their
    stable ids, -1 where unused (see vertex/topology.h for the per-type
    meaning). ``time`` [tau_Lambda]; ``position`` (x, y) [sqrt(A0)];
    ``ring`` the cell ids around the event, CCW."""

    __slots__ = ("type", "time", "cells_before", "cells_after", "vertices_before",
                 "vertices_after", "position", "ring", "ring_cut")

    def __init__(self, c):
        self.type = EventType.of(c.type)
        self.time = c.time
        self.cells_before = tuple(c.cells_before)
        self.cells_after = tuple(c.cells_after)
        self.vertices_before = tuple(c.vertices_before)
        self.vertices_after = tuple(c.vertices_after)
        self.position = tuple(c.position)
        self.ring = tuple(c.ring[:c.ring_size])
        self.ring_cut = c.ring_cut

    @property
    def event_class(self):
        """How the shear decomposition books it (vx_event_type_class())."""
        return event_type_class(self.type)

    def __repr__(self):
        return "Event(%s, t=%g, cells_before=%s, cells_after=%s)" % (
            self.type.name.lower(), self.time, self.cells_before, self.cells_after)


def event_type_name(t):
    """vx_event_type_name(): "t1", "extrusion", ... ("unknown" otherwise)."""
    return _ffi.lib.vx_event_type_name(int(t)).decode()


def event_type_class(t):
    """vx_event_type_class(): the EventClass of an event type."""
    from .enums import EventClass
    return EventClass.of(_ffi.lib.vx_event_type_class(int(t)))


class CallbackError:
    """An exception raised by a Python callback that C called: kept here and
    raised again once the C call has returned (C sees only an error value)."""

    __slots__ = ("exc",)

    def __init__(self):
        self.exc = None

    def capture(self, exc):
        if self.exc is None:
            self.exc = exc

    def guard(self, fn, nargs=0):
        """A callback for C returning a double: fn(first nargs arguments) as
        a float (the rest, the C context, is ignored), or NaN, which the
        library refuses, when fn raised (the exception is kept)."""
        def call(*args):
            try:
                return float(fn(*args[:nargs]))
            except BaseException as exc:
                self.capture(exc)
                return math.nan
        return call

    def reraise(self, note=None):
        exc, self.exc = self.exc, None
        if exc is not None:
            if note and hasattr(exc, "add_note"):
                exc.add_note(note)
            raise exc


class RandomSource:
    """A random source for the library (a vx_random): ``uniform()`` returns
    U[0, 1); ``gaussian()`` N(0, 1), or None to let the library make the
    normal deviates from the uniforms with its own sampler (GSL's
    ziggurat, as a protocol does).

    ``RandomSource.of(rng)`` accepts a numpy Generator (uniform
    ``rng.random``, gaussian ``rng.standard_normal``), a random.Random
    (``random``, ``gauss(0, 1)``), any object with ``random()``, a
    zero-argument callable (uniform only), a RandomSource, or None.
    An exception raised by the callbacks makes the C call fail and is
    raised again by the Python call that made it.
    """

    def __init__(self, uniform, gaussian=None):
        self.uniform = uniform
        self.gaussian = gaussian
        self.error = CallbackError()
        self._cu = _ffi.UNIFORM_FN(self.error.guard(uniform))
        self._cg = (_ffi.GAUSSIAN_FN(self.error.guard(gaussian)) if gaussian is not None
                    else _ffi.GAUSSIAN_FN())
        self._c = _ffi.VxRandom(self._cu, self._cg, None)

    @classmethod
    def of(cls, rng, library_gaussian=False):
        """See the class docstring; ``library_gaussian=True`` ignores the
        rng's own normal sampler."""
        if rng is None or isinstance(rng, RandomSource):
            return rng
        if hasattr(rng, "random"):
            gauss = None
            if not library_gaussian:
                if hasattr(rng, "standard_normal"):
                    gauss = rng.standard_normal
                elif hasattr(rng, "gauss"):
                    gauss = (lambda g=rng.gauss: g(0.0, 1.0))
            return cls(rng.random, gauss)
        if callable(rng):
            return cls(rng, None)
        raise TypeError("not a random source: %r" % (rng,))

    @property
    def _ref(self):
        return ctypes.byref(self._c)
