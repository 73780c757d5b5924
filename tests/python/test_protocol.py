"""Protocol: options as keywords with the C defaults, box modes,
schedules, step/advance, observables, counts, setters, checkpoints,
observers written in Python and the exception path."""
import math

import numpy as np
import pytest

import vertex


def test_defaults_are_the_c_defaults(hexnet):
    d = vertex.ProtocolOptions.defaults()
    expect = {"dt": 0.01, "tau": 1.0, "delta_lambda": 0.06, "seed": 1, "topology": True,
              "record_interval": 1, "max_substep_depth": 6, "max_topology_rounds": 0,
              "dynamics": vertex.Dynamics.QUASISTATIC, "friction": 1e-3, "integrator_dt": 0.0}
    for k, v in expect.items():
        assert d[k] == v, k
    assert math.isnan(d["lambda0"])
    assert d["topo"] == vertex.TopologyOptions.defaults()
    assert d["solver"] == vertex.SolverOptions.defaults()
    assert d["topo"]["l_t1"] == 0.01 and d["topo"]["a_min"] == 0.02
    with vertex.Protocol(hexnet) as p:
        assert p.options == vertex.ProtocolOptions()
    doc = vertex.ProtocolOptions.__doc__
    assert "delta_lambda=0.06" in doc and "topo.l_t1=0.01" in doc
    assert "solver.force_tolerance=1e-10" in doc


def test_paper_options_and_global_interval(hexnet):
    """vx_protocol_options_init_paper and the 0.3 options through Python: a
    run balanced every 5 steps reports which steps were balanced."""
    paper = vertex.ProtocolOptions.paper()
    assert (paper.dt, paper.solver.force_tolerance, paper.global_interval) == (0.01, 1e-10, 1)
    assert vertex.ProtocolOptions.paper(seed=3).seed == 3
    seen = []
    with vertex.Protocol(hexnet, global_interval=5, seed=2) as p:
        assert p.options.global_interval == 5 and p.options.local_bond_length == 0.1
        p.add_observer(lambda net, phase, o: seen.append((o.step, o.balanced))
                       if phase == vertex.Phase.STEP_END else None)
        p.advance(0.1)
    assert [b for _s, b in seen] == [int(s % 5 == 0) for s, _b in seen] and len(seen) == 10


def test_keyword_options(hexnet):
    with vertex.Protocol(hexnet, delta_lambda=0.03, seed=5, dt=0.02, topology=False,
                         topo={"l_t1": 0.005, "l_new": 0.01},
                         solver={"force_tolerance": 1e-9, "method": "newton"},
                         box=("pure_shear", 0.1)) as p:
        o = p.options
        assert (o.delta_lambda, o.seed, o.dt, o.topology) == (0.03, 5, 0.02, False)
        assert o.topo.l_t1 == 0.005 and o.solver.force_tolerance == 1e-9
        assert "<vertex.Protocol" in repr(p)
    opts = vertex.ProtocolOptions(seed=9)
    opts.topo = vertex.TopologyOptions(l_t1=0.002, l_new=0.004)
    opts.topo.a_min = 0.01  # a live view of the nested struct
    opts.solver = {"max_pcg_iterations": 20}
    with vertex.Protocol(hexnet, options=opts, delta_lambda=0.0) as p:
        o = p.options
        assert (o.seed, o.delta_lambda, o.topo.l_t1, o.topo.a_min) == (9, 0.0, 0.002, 0.01)
        assert o.solver.max_pcg_iterations == 20
    with pytest.raises(TypeError, match="unknown ProtocolOptions option 'sed'"):
        vertex.Protocol(hexnet, sed=1)
    with pytest.raises(TypeError):
        opts.topo = 3
    with pytest.raises(vertex.InvalidArgumentError, match="dt"):
        vertex.Protocol(hexnet, dt=-1.0)
    with pytest.raises(TypeError):
        vertex.Protocol("not a network")


def test_box_modes():
    for mode, rate in (("fixed", 0.0), ("pure_shear", 0.1), ("simple_shear", 0.05)):
        with vertex.Network.hexagonal(6, 6) as net, vertex.Protocol(net, seed=2) as p:
            lx, ly, _s = net.box
            p.set_box(mode, rate)
            p.advance(0.5)
            o = p.observables()
            assert math.isclose(p.time, 0.5)
            if mode == "fixed":
                assert (o.lx, o.ly, o.skew) == (lx, ly, 0.0)
            elif mode == "pure_shear":
                assert math.isclose(o.lx, lx * math.exp(rate * 0.5), rel_tol=1e-12)
                assert math.isclose(o.rho, rate * 0.5, rel_tol=1e-9)
            else:
                assert math.isclose(o.skew, 2 * rate * ly * 0.5, rel_tol=1e-9)
                assert math.isclose(o.gamma, 2 * rate * 0.5, rel_tol=1e-9)
            assert net.box == (o.lx, o.ly, o.skew)
    assert vertex.box_mode_name(vertex.BoxMode.SIMPLE_SHEAR) == "simple_shear"
    assert vertex.box_mode_name(17) is None


def test_step_advance_time_observables(hexnet):
    twin = hexnet.clone()
    with vertex.Protocol(hexnet, seed=4, box=("pure_shear", 0.2)) as p, \
            vertex.Protocol(twin, seed=4, box=("pure_shear", 0.2)) as q:
        for _ in range(20):
            p.step()
        q.advance(0.2)  # 20 steps in one C call
        assert p.time == q.time == 20 * 0.01
        assert np.array_equal(hexnet.positions, twin.positions)
        assert np.array_equal(hexnet.tensions, twin.tensions)
        o = p.observables()
        assert isinstance(o, vertex.Observables) and o.step == 20 and o.time == p.time
        assert o.energy == hexnet.energy()
        assert np.array_equal(o.stress, hexnet.stress())
        assert o.shear_stress == hexnet.shear_stress()
        ms = hexnet.mean_shape()
        assert (o.mean_area, o.mean_perimeter, o.mean_shape_index) == ms[:3]
        assert o.mean_cell_elongation == ms.elongation
        assert isinstance(o.solver, vertex.RelaxStats) and o.solver.max_force < 1e-10
        assert isinstance(o.counts, vertex.EventCounts) and o.counts == p.counts
        assert o.substeps == 1 and o.relaxations >= 1
        assert set(o.as_dict()) >= {"time", "lx", "stress", "counts"} and "step=20" in repr(o)
        with pytest.raises(AttributeError):
            o.nonsense
        t = p.timing()
        assert set(t) == {"tensions", "box", "solver", "topology", "observers"}
        assert t["solver"] > 0 and all(v >= 0 for v in t.values())
        assert p.network is hexnet
        with pytest.raises(vertex.InvalidArgumentError):
            p.advance(-1.0)
    twin.close()


def test_simple_shear_makes_t1s():
    with vertex.Network.hexagonal(8, 8) as net, \
            vertex.Protocol(net, seed=11, box=("simple_shear", 0.2)) as p:
        p.advance(1.5)
        c = p.counts
        assert c.t1 > 0 and c.merges >= c.t1
        net.check()


def test_schedule(hexnet):
    calls = []

    def schedule(t):
        calls.append(t)
        return ("pure_shear", 0.1) if t < 0.05 - 1e-12 else (vertex.BoxMode.FIXED, 0.0)

    with vertex.Protocol(hexnet, seed=1) as p:
        lx = hexnet.box.lx
        p.set_schedule(schedule)
        p.advance(0.1)
        assert len(calls) == 10 and calls[0] == 0.0
        assert math.isclose(hexnet.box.lx, lx * math.exp(0.1 * 0.05), rel_tol=1e-12)
        p.set_schedule(None)
        p.advance(0.02)
        assert len(calls) == 10
        # an exception in the schedule stops the step before anything moved
        p.set_schedule(lambda t: 1 / 0)
        x, t0 = hexnet.positions, p.time
        with pytest.raises(ZeroDivisionError) as info:
            p.step()
        assert any("schedule" in n for n in getattr(info.value, "__notes__", ["schedule"]))
        assert p.time == t0 and np.array_equal(hexnet.positions, x)
        p.set_schedule(lambda t: ("simple_shear", 0.1))
        p.step()
        assert hexnet.box.skew > 0


def test_setters(hexnet):
    with vertex.Protocol(hexnet, seed=1) as p:
        p.set_delta_lambda(0.03)
        p.set_tolerance(1e-9)
        p.set_friction(2e-3)
        p.set_integrator_dt(1e-4)
        o = p.options
        assert (o.delta_lambda, o.solver.force_tolerance, o.friction, o.integrator_dt) == (
            0.03, 1e-9, 2e-3, 1e-4)
        p.set_dynamics("overdamped")
        assert p.options.dynamics == vertex.Dynamics.OVERDAMPED
        p.advance(0.02)
        p.set_dynamics(vertex.Dynamics.QUASISTATIC)
        p.advance(0.02)
        assert math.isclose(p.time, 0.04)
        for bad in (p.set_delta_lambda, p.set_tolerance, p.set_friction, p.set_integrator_dt):
            with pytest.raises(vertex.InvalidArgumentError):
                bad(-1.0)
        with pytest.raises(ValueError):
            p.set_dynamics("ballistic")
        with pytest.raises(ValueError):
            p.set_box("spiral", 1.0)


def test_checkpoint_restart_is_bitwise(tmp_path, hexnet):
    path = str(tmp_path / "run.ckpt")
    with vertex.Protocol(hexnet, seed=8, box=("simple_shear", 0.1)) as p:
        p.advance(0.3)
        p.save(path)
        p.advance(0.4)
        ref_x, ref_t, ref_time, ref_counts = (hexnet.positions, hexnet.tensions, p.time,
                                              p.counts)
    with vertex.Protocol.load(path) as q:
        net = q.network
        assert isinstance(net, vertex.Network) and net is not hexnet
        assert math.isclose(q.time, 0.3)
        q.advance(0.4)
        assert q.time == ref_time and q.counts == ref_counts
        assert np.array_equal(net.positions, ref_x)
        assert np.array_equal(net.tensions, ref_t)
    # the loaded network outlives its protocol (the caller owns it)
    assert net.cell_count == 36
    net.close()
    with pytest.raises(vertex.InputOutputError):
        vertex.Protocol.load(str(tmp_path / "nothing.ckpt"))
    (tmp_path / "bad.ckpt").write_text("not a checkpoint\n")
    with pytest.raises(vertex.FormatError):
        vertex.Protocol.load(str(tmp_path / "bad.ckpt"))


def test_observers_see_every_phase(hexnet):
    seen, user = [], []
    with vertex.Protocol(hexnet, seed=1, record_interval=2) as p:
        oid = p.add_observer(lambda net, phase, o: seen.append((phase, o.time, o.step)))
        p.set_observer(lambda net, phase, o: user.append((phase, len(seen))))
        p.advance(0.04)
        phases = [s[0] for s in seen]
        assert phases[0] == vertex.Phase.START
        assert phases.count(vertex.Phase.STEP_END) == 2  # every record_interval = 2 steps
        assert phases.count(vertex.Phase.RELAXED) >= 4
        assert all(isinstance(ph, vertex.Phase) for ph in phases)
        # the user slot is called first, before the added observers
        assert user[0] == (vertex.Phase.START, 0)
        ends = [s for s in seen if s[0] == vertex.Phase.STEP_END]
        assert [s[2] for s in ends] == [2, 4] and math.isclose(ends[-1][1], 0.04)
        n = len(seen)
        p.remove_observer(oid)
        p.set_observer(None)
        p.advance(0.02)
        assert len(seen) == n
        with pytest.raises(vertex.InvalidArgumentError):
            p.remove_observer(oid)
        with pytest.raises(TypeError):
            p.add_observer(42)
        with pytest.raises(TypeError):
            p.set_observer("nope")


def _balanced_state(net):
    return net.positions, net.tensions


def test_observer_exception_stops_the_run_cleanly():
    """An exception raised in a Python observer: the observer returns an
    error to C, the library undoes the step (last balanced state, time not
    advanced), step()/advance() raise the exception itself."""
    with vertex.Network.hexagonal(6, 6) as net, \
            vertex.Protocol(net, seed=5, box=("pure_shear", 0.1)) as p:
        p.advance(0.1)
        calls = []

        def observer(network, phase, obs):
            calls.append(phase)
            if phase == vertex.Phase.RELAXED and obs.time > 0.13 - 1e-9:
                raise RuntimeError("observer says stop at t = %.2f" % obs.time)

        p.add_observer(observer)
        before = {}

        def remember(network, phase, obs):
            if phase == vertex.Phase.STEP_END:
                before["x"], before["t"] = _balanced_state(network)
                before["time"] = obs.time

        p.set_observer(remember)
        with pytest.raises(RuntimeError, match="observer says stop") as info:
            p.advance(1.0)
        notes = getattr(info.value, "__notes__", [])
        assert notes and "phase RELAXED" in notes[0]
        # one step from 0.12 failed: the time is that of the last completed step
        assert math.isclose(p.time, 0.12) and math.isclose(before["time"], 0.12)
        x, t = _balanced_state(net)
        assert np.array_equal(x, before["x"]) and np.array_equal(t, before["t"])
        assert net.max_force() < 1e-10
        # the observer was not called again after raising in that C call
        assert calls.count(vertex.Phase.RETRY) == 0
        net.check()
        # the protocol goes on once the observer is gone
        p.set_observer(None)
        p2_calls = len(calls)
        for oid in list(p._observers):
            p.remove_observer(oid)
        p.advance(0.05)
        assert math.isclose(p.time, 0.17) and len(calls) == p2_calls


def test_observer_exception_at_step_end_and_start(hexnet):
    class Stop(BaseException):
        """Not an Exception: like KeyboardInterrupt, it must get through too."""

    with vertex.Protocol(hexnet, seed=1) as p:
        oid = p.add_observer(lambda n, ph, o: (_ for _ in ()).throw(Stop())
                             if ph == vertex.Phase.START else None)
        with pytest.raises(Stop):
            p.step()
        assert p.time == 0.0
        p.remove_observer(oid)

        def at_end(n, ph, o):
            if ph == vertex.Phase.STEP_END:
                raise ValueError("after the step")

        p.add_observer(at_end)
        with pytest.raises(ValueError):
            p.step()
        # at STEP_END the step was complete: it stays done
        assert math.isclose(p.time, 0.01)


def test_observer_may_not_add_observers(hexnet):
    with vertex.Protocol(hexnet, seed=1) as p:
        def sneaky(n, ph, o):
            p.add_observer(lambda *a: None)

        p.add_observer(sneaky)
        with pytest.raises(vertex.InvalidArgumentError, match="inside an observer"):
            p.step()


def test_network_is_kept_alive_by_its_protocol():
    net = vertex.Network.hexagonal(4, 4)
    p = vertex.Protocol(net, seed=1)
    del net  # the protocol keeps a reference: nothing is freed
    import gc
    gc.collect()
    p.advance(0.05)
    assert p.network.cell_count == 16
    p.close()
