"""Handles are freed deterministically and exactly once: close(), context
managers, __del__, the cascade from a network to the protocols borrowing
it; no leak under repeated create/destroy (RSS measured)."""
import gc
import os
import subprocess
import sys
import weakref

import numpy as np
import pytest

import vertex

from conftest import CALLS, SANITIZED


def test_close_is_idempotent_and_frees_once():
    n0 = CALLS["vx_network_destroy"]
    net = vertex.Network.hexagonal(4, 4)
    assert not net.closed
    net.close()
    net.close()
    assert net.closed and "closed" in repr(net)
    del net
    gc.collect()
    assert CALLS["vx_network_destroy"] == n0 + 1
    net = vertex.Network.hexagonal(4, 4)
    net.close()
    with pytest.raises(ValueError, match="closed Network"):
        net.energy()
    with pytest.raises(ValueError):
        with net:
            pass


def test_context_managers_and_del():
    n0 = CALLS["vx_solver_destroy"]
    with vertex.Solver() as s:
        pass
    assert s.closed and CALLS["vx_solver_destroy"] == n0 + 1
    s = vertex.Solver()
    del s  # reference counting: freed at once
    assert CALLS["vx_solver_destroy"] == n0 + 2
    for cls in ("Solver", "Analyser", "VtkSeries"):
        assert "closed" in repr(_closed(cls))


def _closed(name):
    if name == "Solver":
        obj = vertex.Solver()
    elif name == "Analyser":
        with vertex.Network.hexagonal(4, 4) as net:
            obj = vertex.Analyser(net)
    else:
        obj = vertex.VtkSeries("/tmp/never-written")
    obj.close()
    return obj


def test_closing_a_network_closes_its_protocols_first():
    p0 = CALLS["vx_protocol_destroy"]
    net = vertex.Network.hexagonal(4, 4)
    p = vertex.Protocol(net, seed=1)
    q = vertex.Protocol(net, seed=2)
    q.close()
    net.close()
    assert p.closed and net.closed
    assert CALLS["vx_protocol_destroy"] == p0 + 2
    p.close()
    assert CALLS["vx_protocol_destroy"] == p0 + 2
    assert "closed" in repr(p)
    with pytest.raises(ValueError, match="closed Protocol"):
        p.advance(0.1)


def test_cycles_are_collected():
    """An observer that refers to its protocol makes a cycle; the cyclic
    collector frees it (the callback registry holds only weak references)."""
    p0 = CALLS["vx_protocol_destroy"]
    net = vertex.Network.hexagonal(4, 4)
    p = vertex.Protocol(net, seed=1)
    p.add_observer(lambda n, ph, o: p.time)
    p.set_observer(lambda n, ph, o: p.time)
    p.set_schedule(lambda t: ("fixed", 0.0) if p else None)
    p.advance(0.02)
    ref = weakref.ref(p)
    del p, net
    gc.collect()
    assert ref() is None
    assert CALLS["vx_protocol_destroy"] == p0 + 1
    from vertex import protocol
    assert not [k for k, r in protocol._callbacks.items() if r() is not None and r().fns]


def test_interpreter_exit_with_open_handles(tmp_path):
    """Nothing closed explicitly, cycles included: the process exits
    cleanly (no 'Exception ignored in __del__', status 0)."""
    code = (
        "import vertex\n"
        "net = vertex.Network.hexagonal(4, 4)\n"
        "p = vertex.Protocol(net, seed=1)\n"
        "a = vertex.Analyser(net)\n"
        "p.attach(a)\n"
        "s = vertex.VtkSeries(%r)\n"
        "p.add_observer(s)\n"
        "p.add_observer(lambda n, ph, o: p.time)\n"
        "p.advance(0.02)\n"
        "solver = vertex.Solver()\n" % str(tmp_path / "exit"))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=os.environ)
    assert out.returncode == 0, out.stderr
    assert "Exception ignored" not in out.stderr and "Error" not in out.stderr


def _rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def _cycle(i, tmp):
    net = vertex.Network.hexagonal(6, 6)
    twin = net.clone()
    with vertex.Solver(method="newton") as s:
        s.relax(twin)
    p = vertex.Protocol(net, seed=i, box=("pure_shear", 0.1))
    an = vertex.Analyser(net, "dual")
    p.attach(an)
    p.add_observer(lambda n, ph, o: None)
    p.step()
    vertex.ContinuumModel("linear").integrate(vertex.Schedule("pure_shear", 0.1), [1.0])
    if i % 2:
        # explicit, in the documented order
        p.close()
        an.close()
        twin.close()
        net.close()
    # else: dropped, freed by reference counting (__del__)


@pytest.mark.skipif(SANITIZED, reason="ASan's quarantine keeps freed memory resident: RSS is no measure "
                                      "there (LeakSanitizer checks the C tests)")
def test_no_leak_under_repeated_create_destroy(tmp_path):
    """RSS after 300 warm-up cycles and after 1200 more. Measured: 0 KiB.
    One leaked 6 x 6 network per cycle would add ~7 MiB (1200 of them kept
    alive take 6.9 MiB, test_rss_check_detects_a_leak), a leaked protocol
    or analyser more; the bound, 3 MiB, leaves room for allocator noise."""
    for i in range(300):
        _cycle(i, tmp_path)
    gc.collect()
    before = _rss_kib()
    for i in range(300, 1500):
        _cycle(i, tmp_path)
    gc.collect()
    grown = _rss_kib() - before
    assert grown < 3 * 1024, "RSS grew by %d KiB over 1200 create/destroy cycles" % grown


@pytest.mark.skipif(SANITIZED, reason="RSS is no measure under ASan")
def test_rss_check_detects_a_leak():
    """The measurement above is able to see a leak: keeping every network
    alive makes RSS grow by far more than its bound."""
    gc.collect()
    before = _rss_kib()
    kept = [vertex.Network.hexagonal(6, 6) for _ in range(1200)]
    grown = _rss_kib() - before
    assert grown > 3 * 1024
    for n in kept:
        n.close()
    assert np.all([n.closed for n in kept])
