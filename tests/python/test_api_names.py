"""The names downstream scripts use (issue 21), with exactly these
spellings and signatures."""
import numpy as np

import vertex


def test_names_downstream_scripts_use():
    net = vertex.Network.hexagonal(6, 6, Lambda0=0.12, Gamma=0.04)
    assert isinstance(net.energy(), float)
    assert net.cell_count == 36
    assert isinstance(net.positions, np.ndarray) and net.positions.shape == (72, 2)
    solver = vertex.Solver(method="newton", force_tolerance=1e-10)
    stats = solver.relax(net)
    assert stats.max_force < 1e-10
    p = vertex.Protocol(net, delta_lambda=0.06, seed=1, dt=0.01)
    p.advance(0.05)
    assert abs(p.time - 0.05) < 1e-12
    assert issubclass(vertex.InvalidArgumentError, vertex.VertexError)
    try:
        vertex.Network.hexagonal(3, 3)
    except vertex.VertexError as exc:
        assert exc.status == -2 and str(exc)
    else:
        raise AssertionError("odd ny accepted")
    p.close()
    solver.close()
    net.close()
