"""Force balance (vertex/solver.h): minimise W over the vertex positions."""
import ctypes
from ctypes import byref, c_void_p

from . import _ffi
from ._base import Options, Resource, document, record
from ._ffi import check, lib
from .enums import Fallback, Method, Ordering
from .errors import VertexError

__all__ = ["SolverOptions", "RelaxStats", "Solver", "method_name"]


class SolverOptions(Options):
    _struct = _ffi.VxSolverOptions
    _init = "vx_solver_options_init"
    _fields = {
        "method": "newton, fire, bfgs, cg or fire2 (a Method)",
        "force_tolerance": "stop when max |dW/dR_m| < this [K A0^(3/2)]",
        "max_iterations": "iteration limit; 0: 200 for Newton, 10^6 for the others",
        "ordering": "Newton: fill-reducing ordering (an Ordering)",
        "reuse_ordering": "Newton: reuse the permutation after a topology change",
        "saddle_check": "Newton: 1 after an indefinite Hessian or a fallback, 2 always, 0 never",
        "fire_dt": "FIRE/FIRE2 initial time step",
        "fire_dt_max": "FIRE/FIRE2 maximum time step (0: 10 fire_dt)",
        "lagged_factor": "Newton: conjugate gradients preconditioned by the last factor",
        "max_pcg_iterations": "Newton with lagged_factor: CG iterations before refactoring",
        "stop_bond_length": "stop (NotConvergedError, short_bond set) when a bond is shorter "
                            "[sqrt(A0)]; 0 off",
    }
    _enums = {"method": Method, "ordering": Ordering}
    _bools = frozenset({"reuse_ordering", "lagged_factor"})


document(SolverOptions, """Options of a Solver (vx_solver_options); keyword arguments of
    Solver() and of Protocol(solver=...).""")


class RelaxStats:
    """Statistics of one relaxation (vx_relax_stats): iterations,
    factorizations, pcg_iterations, analyses, fallbacks (Fallback flags),
    max_force [K A0^(3/2)], energy [K A0^2], seconds (wall time) and its
    Newton split seconds_assembly, seconds_analysis, seconds_factorize,
    seconds_solve, short_bond (the bond that stopped the relaxation, or
    -1)."""

    def __init__(self, c):
        d = record(c)
        d["fallbacks"] = Fallback(d["fallbacks"])
        self.__dict__.update(d)

    def as_dict(self):
        """The fields as a dict."""
        return dict(self.__dict__)

    def __repr__(self):
        return "RelaxStats(iterations=%d, max_force=%.3e, energy=%.12g)" % (
            self.iterations, self.max_force, self.energy)


def method_name(method):
    """vx_method_name(): "newton", "fire", ..."""
    return lib.vx_method_name(int(Method.of(method))).decode()


class Solver(Resource):
    """A force-balance solver (vx_solver). ``Solver(method="newton",
    force_tolerance=1e-10, ...)``: every SolverOptions field as a keyword,
    with the C defaults (help(vertex.SolverOptions)). A solver may be reused
    for many networks; do not share one between threads."""

    _kind = "Solver"

    def __init__(self, options=None, **fields):
        opts = SolverOptions.coerce(options).copy().update(**fields)
        out = c_void_p()
        check(lib.vx_solver_create(byref(out), byref(opts._c)))
        self._adopt(out.value, lib.vx_solver_destroy)

    @property
    def options(self):
        """The options the solver runs with (a SolverOptions copy)."""
        o = SolverOptions()
        lib.vx_solver_get_options(self._ptr, byref(o._c))
        return o

    @property
    def force_tolerance(self):
        """Force tolerance [K A0^(3/2)]; assignable (vx_solver_set_tolerance)."""
        return self.options.force_tolerance

    @force_tolerance.setter
    def force_tolerance(self, value):
        check(lib.vx_solver_set_tolerance(self._ptr, float(value)))

    def relax(self, network):
        """Relax ``network`` to force balance; returns RelaxStats. On
        non-convergence raises NotConvergedError (its ``stats`` attribute
        holds the statistics; the network is left at the best state found)."""
        stats = _ffi.VxRelaxStats(struct_size=ctypes.sizeof(_ffi.VxRelaxStats))
        st = lib.vx_solver_relax(self._ptr, network._ptr, byref(stats))
        if st != 0:
            try:
                check(st)
            except VertexError as exc:
                exc.stats = RelaxStats(stats)
                raise
        return RelaxStats(stats)

    def __repr__(self):
        if self.closed:
            return "<vertex.Solver (closed)>"
        o = self.options
        return "<vertex.Solver %s, force_tolerance=%g>" % (o.method.name.lower(),
                                                           o.force_tolerance)
