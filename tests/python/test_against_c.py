"""Numbers that must agree with the C side: the hexagon energy per cell,
and seeded protocol runs bitwise equal to the same runs from C
(tests/python/c_run.c prints them as C99 hex floats)."""
import math

import numpy as np
import pytest

import vertex

from conftest import parse_c_run, run_c
from test_network import hex_side


def test_hexagon_energy_per_cell():
    ref = parse_c_run(run_c("--n", 10, "--steps", 0))
    with vertex.Network.hexagonal(10, 10) as net:
        # bitwise the C library's number, and the independent 1-D minimum
        assert net.energy() == ref["energy"]
        assert abs(net.energy() / net.cell_count - hex_side()[2]) < 1e-9
        assert [tuple(p) for p in net.positions] == ref["positions"]


@pytest.mark.parametrize("box,rate,steps,seed", [
    ("fixed", 0.0, 150, 1),
    ("pure_shear", 0.2, 150, 7),
    ("simple_shear", 0.3, 200, 11),  # with T1s and a Lees-Edwards remap
])
def test_seeded_protocol_is_bitwise_the_c_run(box, rate, steps, seed):
    ref = parse_c_run(run_c("--n", 10, "--seed", seed, "--steps", steps, "--box", box,
                            "--rate", rate))
    with vertex.Network.hexagonal(10, 10) as net, \
            vertex.Protocol(net, seed=seed, delta_lambda=vertex.TABLE1["DeltaLambda"]) as p:
        p.set_box(box, rate)
        for _ in range(steps):  # step by step, as c_run does
            p.step()
        assert p.time == ref["time"]
        assert net.energy() == ref["energy"]
        assert p.counts.t1 == ref["t1"]
        assert [tuple(x) for x in net.positions] == ref["positions"]
        assert list(net.tensions) == ref["tensions"]
    if box == "simple_shear":
        assert ref["t1"] > 0
    assert math.isclose(ref["time"], steps * 0.01)


def test_advance_is_bitwise_the_step_loop():
    ref = parse_c_run(run_c("--n", 8, "--seed", 3, "--steps", 120, "--box", "simple_shear",
                            "--rate", 0.2))
    with vertex.Network.hexagonal(8, 8) as net, vertex.Protocol(net, seed=3) as p:
        p.set_box("simple_shear", 0.2)
        p.advance(1.2)
        assert [tuple(x) for x in net.positions] == ref["positions"]
        assert np.array_equal(net.tensions, ref["tensions"])
