"""vertex: Python bindings of libvertex, the 2D vertex model of epithelial
tissues (pure Python over the C library's stable API, through ctypes).

    import vertex
    net = vertex.Network.hexagonal(6, 6)
    stats = vertex.Solver(method="newton", force_tolerance=1e-10).relax(net)
    p = vertex.Protocol(net, delta_lambda=0.06, seed=1)
    p.advance(1.0)                      # 100 steps, one C call

Units: lengths sqrt(A0), energies K A0^2, stresses K A0, time tau_Lambda
(docs/conventions.md). Every vx_status error raises a subclass of
VertexError with vx_last_error()'s message. docs/python.md is the guide.
"""
from . import _ffi
from .continuum import (ContinuumModel, FitOptions, FitResult, IntegrateOptions, ReducedData,
                        ReducedModel, Root, Schedule, Series, SteadyData, SteadyStates,
                        StressData, fit_reduced, fit_series, fit_steady, fit_stress, param_name)
from .enums import (TABLE1, BoxMode, ContinuumKind, Dynamics, EventClass, EventType, Fallback,
                    Integration, Method, Ordering, Param, Phase, Rearrangement, Triangulation,
                    VtkField)
from .errors import (FormatError, InputOutputError, InvalidArgumentError, NoMemoryError,
                     NoStableStateError, NotConvergedError, NumericError, TopologyError,
                     UnsupportedError, VersionError, VertexError)
from ._base import Nematic
from .network import Bond, Box, Mechanics, MeanShape, Network
from .protocol import Observables, Protocol, ProtocolOptions, box_mode_name
from .solver import RelaxStats, Solver, SolverOptions, method_name
from .topology import (Event, EventCounts, RandomSource, TopologyOptions, event_type_class,
                       event_type_name)
from .triangulation import (Analyser, AnalyserOptions, AnalyserStats, ShearDecomposition,
                            triangle_shape)
from .vtk import VtkSeries, VtkSeriesOptions


def version():
    """vx_version(): the version of the libvertex actually loaded."""
    return _ffi.lib.vx_version().decode()


def status_string(status):
    """vx_status_string(): short static description of a status value."""
    return _ffi.lib.vx_status_string(int(status)).decode()


def last_error():
    """vx_last_error(): the message of the last failure on this thread."""
    return _ffi.last_error()


__version__ = version()
#: Path of the shared library this package loaded.
library_path = _ffi.library_path

__all__ = [n for n in dir() if not n.startswith("_")]
