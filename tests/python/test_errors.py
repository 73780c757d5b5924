"""Every vx_status error becomes its own exception class, derived from
VertexError, carrying vx_last_error()'s message."""
import os

import numpy as np
import pytest

import vertex
from vertex import errors

from conftest import SOURCE_ROOT


def test_one_class_per_status():
    classes = errors.STATUS_CLASSES
    assert sorted(classes) == list(range(-10, 0))
    assert len(set(classes.values())) == 10
    for status, cls in classes.items():
        assert issubclass(cls, vertex.VertexError)
        assert cls.status == status
        assert getattr(vertex, cls.__name__) is cls
        # the status string of the C library names the same condition
        assert vertex.status_string(status) not in ("", "unknown status")
    assert vertex.status_string(0) == "success"
    assert vertex.status_string(-999) == "unknown status"


def test_python_base_classes():
    assert issubclass(vertex.InvalidArgumentError, ValueError)
    assert issubclass(vertex.InputOutputError, OSError)
    assert issubclass(vertex.NoMemoryError, MemoryError)
    assert issubclass(vertex.NumericError, ArithmeticError)
    assert issubclass(vertex.UnsupportedError, NotImplementedError)
    assert issubclass(vertex.FormatError, ValueError)


def test_from_status_unknown_value():
    exc = errors.from_status(-77, "something new")
    assert type(exc) is vertex.VertexError and exc.status == -77
    assert str(exc) == "something new"
    assert isinstance(errors.from_status(-10, "x"), vertex.UnsupportedError)
    assert str(errors.from_status(-2, "", "what")) == "what: libvertex returned status -2"


def test_invalid_argument_message():
    with pytest.raises(vertex.InvalidArgumentError) as info:
        vertex.Network.hexagonal(6, 7)
    # the message is vx_last_error()'s, read right after the failing call
    assert str(info.value) == vertex.last_error()
    assert "ny" in str(info.value) or "even" in str(info.value)
    assert info.value.status == -2 and info.value.status_name == "VX_ERR_INVALID_ARG"
    with pytest.raises(vertex.InvalidArgumentError, match="Gamma|negative|>= 0"):
        vertex.Network.hexagonal(4, 4, Gamma=-1.0)
    with pytest.raises(TypeError, match="unknown Mechanics option 'gamma'"):
        vertex.Network.hexagonal(4, 4, gamma=0.1)


# The README's "bring your own tissue" cells (tests/infra/downstream/tissue.c)
TISSUE_XY = [(0, 0.5), (0.5, 0), (1, 0.5), (1.5, 0), (0, 1.5), (0.5, 2), (1, 1.5), (1.5, 2)]
TISSUE_CELLS = [[5, 4, 0, 1, 2, 6], [7, 6, 2, 3, 0, 4], [2, 1, 5, 6, 7, 3], [0, 3, 7, 4, 5, 1]]


def test_topology_error():
    cells = [list(reversed(TISSUE_CELLS[0]))] + TISSUE_CELLS[1:]
    with pytest.raises(vertex.TopologyError, match="cell 0"):
        vertex.Network.from_polygons(TISSUE_XY, cells, (2.0, 3.0))


def test_not_converged_carries_stats(noisy):
    net = noisy.clone()
    net.tensions = net.tensions * 1.3
    with vertex.Solver(method="fire", max_iterations=3) as s:
        with pytest.raises(vertex.NotConvergedError) as info:
            s.relax(net)
    assert info.value.stats.iterations >= 1
    assert info.value.stats.max_force > 1e-10
    assert "3" in str(info.value)
    net.close()


def test_numeric_error():
    with pytest.raises(vertex.NumericError):
        vertex.triangle_shape([(0, 0), (0, 1), (1, 0)])  # clockwise: area <= 0


def test_io_format_version_errors(tmp_path):
    with pytest.raises(vertex.InputOutputError) as info:
        vertex.Network.read(tmp_path / "missing.vxn")
    assert "missing.vxn" in str(info.value)
    with pytest.raises(vertex.FormatError):
        vertex.Network.from_bytes(b"libvertex-network 1\nbox x\n")
    with open(os.path.join(SOURCE_ROOT, "tests", "data", "newton_creep.vxn"), "rb") as f:
        data = f.read()
    with pytest.raises(vertex.VersionError):
        vertex.Network.from_bytes(data.replace(b"libvertex-network 1", b"libvertex-network 999",
                                               1))


def test_no_stable_state():
    m = vertex.ContinuumModel("linear", k1=-0.1)
    with pytest.raises(vertex.NoStableStateError):
        m.steady_state("pure_shear", 0.1)


def test_missing_symbol_is_unsupported():
    fn = vertex._ffi._Missing("vx_future_function")
    with pytest.raises(vertex.UnsupportedError, match="vx_future_function"):
        fn(1)


@pytest.mark.skipif(os.environ.get("VX_FAULT_INJECTION") != "1",
                    reason="needs a -Dfault_injection=true build (the ASan run of scripts/test.sh)")
def test_no_memory():
    import ctypes
    inject = vertex._ffi.optional("vx_fault_inject_alloc", None, [ctypes.c_long])
    assert inject is not None
    inject(0)
    try:
        with pytest.raises(vertex.NoMemoryError):
            vertex.Network.hexagonal(4, 4)
    finally:
        inject(-1)
    vertex.Network.hexagonal(4, 4).close()


def test_errors_are_per_call_not_sticky(hexnet):
    with pytest.raises(vertex.InvalidArgumentError):
        hexnet.set_tension(10 ** 6, 0.1)
    # a later successful call does not raise on the old message
    hexnet.set_tension(0, 0.11)
    assert hexnet.tension(0) == 0.11
    with pytest.raises(IndexError):
        hexnet.tension(10 ** 6)
    with pytest.raises(vertex.InvalidArgumentError):
        hexnet.positions = np.full((hexnet.vertex_count, 2), np.nan)
