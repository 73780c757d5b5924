"""Exceptions: one class per vx_status error, all derived from VertexError.

Every library call that returns a vx_status other than VX_OK raises the
class of that status, with the detailed message of vx_last_error() (the C
library's thread-local message, read right after the failing call). The
numeric status is the class attribute ``status`` (permanent values,
docs/errors.md); ``str(exc)`` is the message. Where a Python base class
fits, the exception also derives from it (``except ValueError`` catches an
InvalidArgumentError, ``except OSError`` an InputOutputError).
"""

__all__ = [
    "VertexError", "NoMemoryError", "InvalidArgumentError", "TopologyError",
    "NotConvergedError", "NumericError", "InputOutputError", "FormatError", "VersionError",
    "NoStableStateError", "UnsupportedError", "from_status", "STATUS_CLASSES",
]


class VertexError(Exception):
    """Base class of every libvertex error. ``status`` is the vx_status
    value (negative; None for the base class itself), ``status_name`` its
    C name."""

    status = None
    status_name = None

    def __init__(self, message=""):
        super().__init__(message)
        self.message = message


class NoMemoryError(VertexError, MemoryError):
    """VX_ERR_NOMEM (-1): an allocation failed."""
    status, status_name = -1, "VX_ERR_NOMEM"


class InvalidArgumentError(VertexError, ValueError):
    """VX_ERR_INVALID_ARG (-2): an argument is out of range, NULL or NaN."""
    status, status_name = -2, "VX_ERR_INVALID_ARG"


class TopologyError(VertexError):
    """VX_ERR_TOPOLOGY (-3): the network violates an invariant
    (orientation, tiling, Euler characteristic, an inverted cell)."""
    status, status_name = -3, "VX_ERR_TOPOLOGY"


class NotConvergedError(VertexError):
    """VX_ERR_NOT_CONVERGED (-4): an iterative method did not reach its
    tolerance. Raised by Solver.relax() with the statistics of the call in
    ``stats`` (a RelaxStats; the network holds the best state found)."""
    status, status_name = -4, "VX_ERR_NOT_CONVERGED"
    stats = None


class NumericError(VertexError, ArithmeticError):
    """VX_ERR_NUMERIC (-5): NaN/Inf met, or a numerical library failed."""
    status, status_name = -5, "VX_ERR_NUMERIC"


class InputOutputError(VertexError, OSError):
    """VX_ERR_IO (-6): a file could not be opened, read or written."""
    status, status_name = -6, "VX_ERR_IO"


class FormatError(VertexError, ValueError):
    """VX_ERR_FORMAT (-7): a file is malformed (the message names line and
    problem)."""
    status, status_name = -7, "VX_ERR_FORMAT"


class VersionError(VertexError):
    """VX_ERR_VERSION (-8): a file has an unsupported format version."""
    status, status_name = -8, "VX_ERR_VERSION"


class NoStableStateError(VertexError):
    """VX_ERR_NO_STABLE_STATE (-9): a continuum model has no stable steady
    state."""
    status, status_name = -9, "VX_ERR_NO_STABLE_STATE"


class UnsupportedError(VertexError, NotImplementedError):
    """VX_ERR_UNSUPPORTED (-10): valid but not supported by this build or
    method."""
    status, status_name = -10, "VX_ERR_UNSUPPORTED"


STATUS_CLASSES = {cls.status: cls for cls in (
    NoMemoryError, InvalidArgumentError, TopologyError, NotConvergedError, NumericError,
    InputOutputError, FormatError, VersionError, NoStableStateError, UnsupportedError)}


def from_status(status, message, what=None):
    """The exception for a vx_status (VertexError itself for a value this
    package does not know, with ``status`` set on the instance)."""
    cls = STATUS_CLASSES.get(status)
    text = message or "libvertex returned status %d" % status
    if what:
        text = "%s: %s" % (what, text)
    if cls is None:
        exc = VertexError(text)
        exc.status = status
        exc.status_name = "status %d" % status
        return exc
    return cls(text)
