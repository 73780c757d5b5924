"""The shear protocol (vertex/protocol.h): OU tensions, box modes, force
balance, topology changes, observers and bitwise-restartable checkpoints.

Time is in tau_Lambda, rates in 1/tau_Lambda. One step of length dt:
tensions (exact OU step), box, force balance, topology rounds (docs/protocol.md).
"""
import ctypes
import itertools
import weakref
from ctypes import byref, c_double, c_int, c_void_p

from . import _ffi
from ._base import Handle, Options, Resource, document, nematic, tensor
from ._ffi import check, cstr, lib
from .enums import BoxMode, Dynamics, Phase
from .network import Network
from .solver import RelaxStats, SolverOptions
from .topology import EventCounts, TopologyOptions

__all__ = ["ProtocolOptions", "Observables", "Protocol", "box_mode_name"]


class ProtocolOptions(Options):
    _struct = _ffi.VxProtocolOptions
    _init = "vx_protocol_options_init"
    _fields = {
        "dt": "time step [tau_Lambda]",
        "tau": "OU correlation time tau_Lambda",
        "delta_lambda": "stationary std of the tensions DeltaLambda [K A0^(3/2)]; 0: no noise",
        "lambda0": "mean tension Lambda0 of the OU process and new bonds; nan: the network's",
        "seed": "seed of the protocol's generator (GSL mt19937)",
        "topology": "apply T1s, extrusions and divisions (False freezes the topology)",
        "record_interval": "observers get STEP_END every this many steps",
        "max_substep_depth": "a failing step is halved up to this many times",
        "max_topology_rounds": "topology/relaxation rounds per sub-step before giving up (0: automatic, 8 per cell, at least 20)",
        "dynamics": "quasistatic (force balance, the paper's model) or overdamped",
        "friction": "overdamped: vertex friction xi [K A0 tau_Lambda]",
        "integrator_dt": "overdamped: largest Euler step [tau_Lambda]; 0: 0.1 xi/(K A0)",
        "global_interval": "force balance of the whole network every this many steps; "
                           "between, only the patches at short bonds and small cells "
                           "(1 = every step, the paper's method)",
        "local_bond_length": "between global balances: bonds shorter than this are relaxed "
                             "locally [sqrt(A0)]",
        "local_cell_area": "between global balances: cells smaller than this are relaxed "
                           "locally [A0]",
        "stationary_tensions": "draw the tensions from N(lambda0, delta_lambda^2) at creation",
    }
    _enums = {"dynamics": Dynamics}
    _bools = frozenset({"topology", "stationary_tensions"})
    _nested = {"topo": TopologyOptions, "solver": SolverOptions}


def _paper_options(**fields):
    """The paper's method (vx_protocol_options_init_paper: dt 0.01, force
    tolerance 1e-10, global balance every step), then ``fields``."""
    opts = ProtocolOptions()
    _ffi.lib.vx_protocol_options_init_paper(ctypes.byref(opts._c))
    opts._point()  # NULL: the defaults, as the nested structs hold
    return opts.update(**fields)


ProtocolOptions.paper = staticmethod(_paper_options)


document(ProtocolOptions, """Options of a Protocol (vx_protocol_options); the keyword arguments
    of Protocol(). ``topo`` and ``solver`` take a TopologyOptions /
    SolverOptions or a dict of their fields (e.g. ``solver={"method":
    "fire"}``).""")


def box_mode_name(mode):
    """vx_box_mode_name(): "fixed", "pure_shear", "simple_shear"."""
    name = lib.vx_box_mode_name(int(mode))
    return name.decode() if name is not None else None


class Observables:
    """Observables of a protocol state (vx_observables), read lazily from a
    copy of the C struct: time [tau_Lambda], step, lx, ly, skew [sqrt(A0)],
    rho, gamma (accumulated strains), energy [K A0^2], stress (2x2) and
    shear_stress (Nematic) [K A0], counts (EventCounts), solver (RelaxStats
    of the last force balance), substeps, relaxations, mean_area [A0],
    mean_perimeter [sqrt(A0)], mean_shape_index, mean_cell_elongation
    (Nematic), balanced (1 if the whole network was force balanced in the
    last step). energy, stress, shear_stress and the shape means are NaN in
    the phases within a step (relaxed, topology, retry)."""

    __slots__ = ("_c",)
    _names = tuple(n for n, _t in _ffi.VxObservables._fields_ if n != "struct_size")

    def __init__(self, c):
        self._c = c

    @classmethod
    def _copy(cls, ptr):
        """From a POINTER(VxObservables) valid only during the call: a copy."""
        return cls(_ffi.VxObservables.from_buffer_copy(ptr.contents))

    def __getattr__(self, name):
        if name not in Observables._names:
            raise AttributeError(name)
        v = getattr(self._c, name)
        if name == "counts":
            return EventCounts.from_c(v)
        if name == "solver":
            return RelaxStats(v)
        if name == "stress":
            return tensor(v)
        if isinstance(v, _ffi.VxNematic):
            return nematic(v)
        return v

    def as_dict(self):
        """Every field, converted, as a dict."""
        return {n: getattr(self, n) for n in self._names}

    def __repr__(self):
        return "Observables(time=%g, step=%d, energy=%.12g)" % (self.time, self.step, self.energy)


# ----------------------------------------------------------------------------
# Python callbacks called from C. The C side gets one trampoline per kind and
# an integer key as its context; the key maps to the Python function here.

_ABORT = -2  # the vx_status a callback returns to C after a Python exception
_callbacks = {}
_keys = itertools.count(1)


class _State:
    """What the callbacks of one protocol share: its network, its Python
    callbacks by key, and the exception a callback raised during the
    current C call. The module registry holds only a weak reference, so a
    protocol whose observer refers back to it is still collected."""

    __slots__ = ("network", "pending", "phase", "fns", "__weakref__")

    def __init__(self, network):
        self.network = network
        self.pending = None
        self.phase = None
        self.fns = {}

    def register(self, fn):
        key = next(_keys)
        self.fns[key] = fn
        _callbacks[key] = weakref.ref(self)
        return key

    def release(self, key=None):
        for k in ([key] if key is not None else list(self.fns)):
            _callbacks.pop(k, None)
            self.fns.pop(k, None)

    def reraise(self, status):
        exc, self.pending = self.pending, None
        if exc is None:
            return
        if hasattr(exc, "add_note"):
            where = "phase %s" % self.phase.name if self.phase is not None else "the schedule"
            note = ("raised in a vertex.Protocol callback (%s); the C library stopped the "
                    "step (status %d)" % (where, status))
            if status != 0:
                note += ": " + _ffi.last_error()
            exc.add_note(note)
        raise exc


def _lookup(key):
    ref = _callbacks.get(key)
    state = ref() if ref is not None else None
    if state is None:
        return None, None
    return state, state.fns.get(key)


def _observer_trampoline(key, _net, phase, obs):
    state, fn = _lookup(key)
    if fn is None:
        return _ABORT
    if state.pending is not None:  # a callback already raised in this call: stop
        return _ABORT
    try:
        ph = _PHASES.get(phase, phase)  # a phase a later library adds: a plain int
        state.phase = ph if ph is not phase else None
        fn(state.network, ph, Observables._copy(obs))
        return 0
    except BaseException as exc:
        state.pending = exc
        return _ABORT


def _schedule_trampoline(key, t, mode, rate):
    state, fn = _lookup(key)
    if fn is None:
        return _ABORT
    if state.pending is not None:
        return _ABORT
    try:
        state.phase = None
        m, r = fn(t)
        mode[0] = int(BoxMode.of(m))
        rate[0] = float(r)
        return 0
    except BaseException as exc:
        state.pending = exc
        return _ABORT


_PHASES = {int(p): p for p in Phase}
_OBSERVER = _ffi.OBSERVER_FN(_observer_trampoline)
_SCHEDULE = _ffi.SCHEDULE_FN(_schedule_trampoline)
_NO_OBSERVER = _ffi.OBSERVER_FN()
_NO_SCHEDULE = _ffi.SCHEDULE_FN()


class Protocol(Resource):
    """A running shear protocol on a network (vx_protocol).

    ``Protocol(net, delta_lambda=0.06, seed=1, ...)``: every
    ProtocolOptions field is a keyword argument with the C default of
    vx_protocol_options_init() (help(vertex.ProtocolOptions));
    ``topo=`` and ``solver=`` take dicts of TopologyOptions /
    SolverOptions fields. ``box=(mode, rate)`` sets the box from the first
    step (BoxMode or "fixed", "pure_shear", "simple_shear"; rate
    [1/tau_Lambda]).

    The protocol borrows the network: it keeps a reference to it, and
    closing the network closes the protocol first. advance(duration) is
    one C call (no Python between steps, unless an observer written in
    Python is installed); step() is one C call per step.

    Observers written in Python, ``fn(network, phase, observables)``, are
    called at every Phase. An exception raised in one stops the step: the
    observer returns an error to C, the library undoes the step (the
    network is back at its last balanced state and the time is not
    advanced; at Phase.STEP_END the step was already complete) and
    step()/advance() raise the exception itself, with a note.
    """

    _kind = "Protocol"

    def __init__(self, network, *, box=None, options=None, **fields):
        if not isinstance(network, Network):
            raise TypeError("Protocol needs a vertex.Network, got %r" % (network,))
        opts = ProtocolOptions.coerce(options).copy().update(**fields)
        out = c_void_p()
        check(lib.vx_protocol_create(byref(out), network._ptr, byref(opts._c)))
        self._setup(out.value, network)
        if box is not None:
            self.set_box(*box) if isinstance(box, (tuple, list)) else self.set_box(box)

    def _setup(self, ptr, network):
        self._adopt(ptr, lib.vx_protocol_destroy)
        self._network = network
        self._state = _State(network)
        self._handle.on_free = self._state.release
        self._observers = {}
        self._attached = []
        self._schedule_key = None
        self._user_key = None
        network._handle.add_dependent(self._handle)

    @classmethod
    def load(cls, path):
        """Load a checkpoint written by save(): a new protocol with its own
        network (``.network``), bitwise the saved state. Observers and
        schedules are not saved."""
        out, net = c_void_p(), c_void_p()
        check(lib.vx_protocol_load(byref(out), byref(net), cstr(path)))
        network = Network._own(net.value)
        self = cls.__new__(cls)
        self._setup(out.value, network)
        assert lib.vx_protocol_network(out.value) == net.value
        return self

    def save(self, path):
        """Write a checkpoint atomically (everything for a bitwise restart)."""
        check(lib.vx_protocol_save(self._ptr, cstr(path)))

    # ------------------------------------------------------------ running
    def _raise(self, status):
        self._state.reraise(status)
        check(status)

    def step(self):
        """One time step. Raises NotConvergedError etc. with the network at
        the last balanced state and the time not advanced."""
        st = lib.vx_protocol_step(self._ptr)
        if st != 0 or self._state.pending is not None:
            self._raise(st)

    def advance(self, duration):
        """Steps until the time has advanced by ``duration`` [tau_Lambda]
        (rounded to whole steps), in one C call."""
        st = lib.vx_protocol_advance(self._ptr, float(duration))
        if st != 0 or self._state.pending is not None:
            self._raise(st)

    @property
    def time(self):
        """Simulated time [tau_Lambda]."""
        return lib.vx_protocol_time(self._ptr)

    @property
    def network(self):
        """The borrowed Network."""
        return self._network

    @property
    def counts(self):
        """Cumulative topology EventCounts."""
        c = _ffi.VxEventCounts()
        lib.vx_protocol_counts(self._ptr, byref(c))
        return EventCounts.from_c(c)

    def observables(self):
        """Observables of the current state."""
        o = _ffi.VxObservables(struct_size=ctypes.sizeof(_ffi.VxObservables))
        check(lib.vx_protocol_observables(self._ptr, byref(o)))
        return Observables(o)

    def timing(self):
        """Wall time [s] of the steps so far, by part: tensions, box,
        solver, topology, observers."""
        v = [c_double() for _ in range(5)]
        lib.vx_protocol_timing(self._ptr, *(byref(x) for x in v))
        return dict(zip(("tensions", "box", "solver", "topology", "observers"),
                        (x.value for x in v)))

    @property
    def options(self):
        """The options now (creation values plus the setters' changes)."""
        o = ProtocolOptions()
        check(lib.vx_protocol_get_options(self._ptr, byref(o._c)))
        o._point(adopt=True)
        return o

    # ------------------------------------------------------------ setters
    def set_box(self, mode, rate=0.0):
        """Box mode and rate [1/tau_Lambda] from the next step on: fixed,
        pure_shear (rate = V~xx) or simple_shear (rate = v0 = V~xy)."""
        check(lib.vx_protocol_set_box(self._ptr, int(BoxMode.of(mode)), float(rate)))

    def _install(self, fn, call):
        """Register a Python callback and hand its key to C with call(key);
        undo the registration if C refuses. Returns the key."""
        key = self._state.register(fn)
        st = call(key)
        if st != 0:
            self._state.release(key)
            check(st)
        return key

    def _replace(self, attr, key):
        """Keep ``key`` in the slot ``attr``, releasing the callback it held."""
        old = getattr(self, attr)
        if old is not None:
            self._state.release(old)
        setattr(self, attr, key)

    def set_schedule(self, fn):
        """``fn(t) -> (mode, rate)`` called at the start of every step with
        its start time t; None removes it. An exception stops the step."""
        ptr = self._ptr
        if fn is None:
            check(lib.vx_protocol_set_schedule(ptr, _NO_SCHEDULE, None))
            key = None
        else:
            key = self._install(fn, lambda k: lib.vx_protocol_set_schedule(ptr, _SCHEDULE, k))
        self._replace("_schedule_key", key)

    def set_delta_lambda(self, value):
        """Tension noise DeltaLambda [K A0^(3/2)] from the next step on."""
        check(lib.vx_protocol_set_delta_lambda(self._ptr, float(value)))

    def set_dynamics(self, dynamics):
        """"quasistatic" or "overdamped" from the next sub-step on."""
        check(lib.vx_protocol_set_dynamics(self._ptr, int(Dynamics.of(dynamics))))

    def set_friction(self, value):
        """Overdamped vertex friction xi [K A0 tau_Lambda]."""
        check(lib.vx_protocol_set_friction(self._ptr, float(value)))

    def set_integrator_dt(self, value):
        """Overdamped: largest Euler step [tau_Lambda] (0: 0.1 xi/(K A0))."""
        check(lib.vx_protocol_set_integrator_dt(self._ptr, float(value)))

    def set_tolerance(self, value):
        """Force tolerance of the force balance [K A0^(3/2)]."""
        check(lib.vx_protocol_set_tolerance(self._ptr, float(value)))

    # ------------------------------------------------------------ observers
    def add_observer(self, observer):
        """Add an observer; returns its id (for remove_observer()).

        ``observer`` is a Python callable ``fn(network, phase,
        observables)`` (phase a Phase; its return value is ignored; raise
        to stop the run) or a VtkSeries (then the library's own
        vx_vtk_series_observer writes the frames, with no Python per
        step). The next step starts with Phase.START."""
        from .vtk import VtkSeries
        ptr = self._ptr
        oid = c_int()
        if isinstance(observer, VtkSeries):
            fn = _ffi.raw_function("vx_vtk_series_observer", _ffi.OBSERVER_FN)
            check(lib.vx_protocol_add_observer(ptr, fn, observer._ptr, byref(oid)))
            phandle = self._handle
            link = Handle(oid.value, lambda i: phandle.ptr and lib.vx_protocol_remove_observer(
                phandle.ptr, i))
            observer._handle.add_dependent(link)
            self._observers[oid.value] = (None, observer, fn, link)
            return oid.value
        if not callable(observer):
            raise TypeError("an observer is a callable fn(network, phase, observables) or a "
                            "VtkSeries, got %r" % (observer,))
        key = self._install(observer, lambda k: lib.vx_protocol_add_observer(
            ptr, _OBSERVER, k, byref(oid)))
        self._observers[oid.value] = (key, observer, None, None)
        return oid.value

    def remove_observer(self, observer_id):
        """Remove the observer with that id."""
        check(lib.vx_protocol_remove_observer(self._ptr, int(observer_id)))
        key, obj, _fn, link = self._observers.pop(int(observer_id))
        if key is not None:
            self._state.release(key)
        if link is not None:
            link.ptr = None
            obj._handle.remove_dependent(link)

    def set_observer(self, observer):
        """Set the one "user" observer slot (called before the added
        observers); None empties it. Same rules as add_observer() (a
        Python callable)."""
        ptr = self._ptr
        if observer is None:
            check(lib.vx_protocol_set_observer(ptr, _NO_OBSERVER, None))
            key = None
        else:
            if not callable(observer):
                raise TypeError("an observer is a callable fn(network, phase, observables)")
            key = self._install(observer, lambda k: lib.vx_protocol_set_observer(
                ptr, _OBSERVER, k))
        self._replace("_user_key", key)

    def attach(self, analyser):
        """Feed an Analyser from every step (vx_protocol_attach). The C API
        has no detach: closing the analyser closes this protocol."""
        check(lib.vx_protocol_attach(self._ptr, analyser._ptr))
        analyser._handle.add_dependent(self._handle)
        self._attached.append(analyser)

    def __repr__(self):
        if self.closed:
            return "<vertex.Protocol (closed)>"
        return "<vertex.Protocol t=%g on %r>" % (self.time, self._network)
