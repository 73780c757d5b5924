"""advance() is one C call with no Python between steps; step() is one C
call per step; the overhead benchmark runs (its ratio is a measurement,
not asserted: a test never fails because the machine was slow)."""
import os
import re
import subprocess
import sys

import vertex

from conftest import CALLS, SOURCE_ROOT, c_program


def python_calls_during(fn):
    """Number of Python-level function calls (and C calls made from Python)
    while fn() runs."""
    count = [0]

    def prof(frame, event, arg):
        if event in ("call", "c_call"):
            count[0] += 1

    sys.setprofile(prof)
    try:
        fn()
    finally:
        sys.setprofile(None)
    return count[0]


def test_advance_has_no_per_step_python_cost():
    with vertex.Network.hexagonal(6, 6) as net, vertex.Protocol(net, seed=1) as p:
        p.advance(0.01)  # warm up (first-call imports, caches)
        steps0, adv0 = CALLS["vx_protocol_step"], CALLS["vx_protocol_advance"]
        short = python_calls_during(lambda: p.advance(0.05))   # 5 steps
        long = python_calls_during(lambda: p.advance(0.50))    # 50 steps
        assert short == long, (short, long)
        assert CALLS["vx_protocol_advance"] == adv0 + 2
        assert CALLS["vx_protocol_step"] == steps0  # the steps ran inside C
        assert abs(p.time - 0.56) < 1e-12
        # step() is one C call per step: its Python cost grows with the steps
        one = python_calls_during(lambda: p.step())
        ten = python_calls_during(lambda: [p.step() for _ in range(10)])
        assert ten >= 3 * 10 > one  # step, its handle check, the C call: per step
        # an observer written in Python is called from inside advance(): then
        # there is Python per step, by construction
        p.add_observer(lambda n, ph, o: None)
        with_obs = python_calls_during(lambda: p.advance(0.05))
        assert with_obs > short + 5


def test_benchmark_script_runs():
    exe = c_program("VX_C_RUN")
    script = os.path.join(SOURCE_ROOT, "python", "examples", "bench_overhead.py")
    out = subprocess.run([sys.executable, script, "--c-run", exe, "--n", "6", "--steps", "10",
                          "--repeats", "1"], capture_output=True, text=True, env=os.environ)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "same final positions (bitwise) in all three: yes" in out.stdout
    m = re.search(r"ratio Python step-by-step / C: ([0-9.]+) \(cpu\)", out.stdout)
    assert m and float(m.group(1)) > 0
