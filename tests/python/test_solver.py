"""Solver: options as keywords with the C defaults, every method, the
statistics."""
import numpy as np
import pytest

import vertex


def perturbed(net):
    t = net.tensions
    t[::5] *= np.where(np.arange(0, net.bond_count, 5) % 2 == 1, 1.1, 0.9)
    net.tensions = t


def test_defaults_are_the_c_defaults():
    d = vertex.SolverOptions.defaults()
    assert d["method"] == vertex.Method.NEWTON and d["force_tolerance"] == 1e-10
    assert d["ordering"] == vertex.Ordering.AMD and d["lagged_factor"] is True
    assert d["max_pcg_iterations"] == 12 and d["stop_bond_length"] == 0.0
    assert "force_tolerance=1e-10" in vertex.SolverOptions.__doc__
    with vertex.Solver() as s:
        assert s.options == vertex.SolverOptions()
    assert vertex.method_name("fire2") == "fire2" and vertex.method_name(0) == "newton"


@pytest.mark.parametrize("method", ["newton", "fire", "fire2", "bfgs", "cg"])
def test_every_method_relaxes(hexnet, method):
    perturbed(hexnet)
    # GSL's line searches stall at a round-off floor near 1e-8 (docs/solver.md)
    tol = {"newton": 1e-10, "fire": 1e-8, "fire2": 1e-8}.get(method, 1e-6)
    with vertex.Solver(method=method, force_tolerance=tol) as s:
        stats = s.relax(hexnet)
        assert s.options.method == vertex.Method.of(method)
    assert isinstance(stats, vertex.RelaxStats)
    assert stats.max_force < tol and stats.iterations > 0
    assert stats.energy == hexnet.energy()
    assert stats.short_bond == -1 and stats.seconds >= 0
    assert isinstance(stats.fallbacks, vertex.Fallback)
    assert "max_force" in repr(stats) and "energy" in stats.as_dict()


def test_newton_statistics_and_hello_numbers(hexnet):
    """The README's C example (tests/infra/downstream/hello.c), from Python."""
    for b in range(0, hexnet.bond_count, 5):
        hexnet.set_tension(b, hexnet.tension(b) * (1.1 if b % 2 else 0.9))
    with vertex.Solver(method="newton", force_tolerance=1e-10) as s:
        stats = s.relax(hexnet)
    assert stats.max_force < 1e-10 and stats.factorizations >= 1 and stats.analyses >= 1
    sigma = hexnet.stress()
    assert np.isfinite(sigma).all()


def test_options_and_setters(hexnet):
    with vertex.Solver(vertex.SolverOptions(method="fire"), fire_dt=0.02) as s:
        assert s.options.method == vertex.Method.FIRE and s.options.fire_dt == 0.02
    with vertex.Solver({"max_iterations": 7}) as s:
        assert s.options.max_iterations == 7
        s.force_tolerance = 1e-6
        assert s.force_tolerance == 1e-6 and s.options.force_tolerance == 1e-6
        with pytest.raises(vertex.InvalidArgumentError):
            s.force_tolerance = -1.0
        assert "newton" in repr(s)
    with pytest.raises(vertex.InvalidArgumentError):
        vertex.Solver(force_tolerance=0.0)
    with pytest.raises(TypeError, match="unknown SolverOptions option 'tolerance'"):
        vertex.Solver(tolerance=1e-8)
    with pytest.raises(ValueError):
        vertex.Solver(method="magic")
    with pytest.raises(TypeError):
        vertex.Solver(options=42)


def test_stop_bond_length(hexnet):
    hexnet.set_bond_length(0, 0.05)
    hexnet.set_tension(0, 0.5)
    with vertex.Solver(stop_bond_length=0.04) as s:
        with pytest.raises(vertex.NotConvergedError) as info:
            s.relax(hexnet)
    assert info.value.stats.short_bond == 0
