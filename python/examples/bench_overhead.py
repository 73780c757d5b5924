#!/usr/bin/python3
"""Overhead of driving a protocol from Python (issue 21, acceptance 2).

The same seeded 10 x 10 protocol run (Table I, pure shear 0.1/tau) three
ways: in C (tests/python/c_run, vx_protocol_step() in a C loop), from Python
step by step (Protocol.step() in a Python loop: one ctypes call per step),
and from Python with Protocol.advance() (one C call for the whole run).
Each is repeated, alternating, and the best (smallest) CPU and wall time of
each is kept; the three runs must end in bitwise the same positions.
Prints the ratio Python-step-by-step / C (CPU and wall time; on a loaded
machine their noise is a few percent) and, as a check that does not depend
on the load, the Python cost of one step() call measured without the step
(the wrapper around a C function that does nothing) as a fraction of a C
step: a few microseconds against ~1 ms of force balance.

usage: bench_overhead.py --c-run BUILD/tests/python/c_run [--n 10] [--steps 500]
                         [--repeats 5] [--seed 1]
(the package and library come from PYTHONPATH / VERTEX_LIBRARY, or the
installed package; `meson devenv -C BUILD` sets them.)
"""
import argparse
import os
import subprocess
import sys
import time

import vertex


def c_run(exe, n, steps, seed, rate):
    # --repeat 2: the faster of a cold and a warm run, as the Python runs
    # are made in a warm process
    out = subprocess.run([exe, "--n", str(n), "--steps", str(steps), "--seed", str(seed),
                          "--box", "pure_shear", "--rate", str(rate), "--repeat", "2"],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    vals, xy = {}, []
    for line in out:
        key, *rest = line.split()
        if key == "x":
            xy.append(tuple(float.fromhex(v) for v in rest))
        elif key.startswith("seconds"):
            vals[key] = float(rest[0])
    return vals["seconds_cpu"], vals["seconds_wall"], xy


def py_run(n, steps, seed, rate, mode):
    with vertex.Network.hexagonal(n, n) as net, \
            vertex.Protocol(net, seed=seed, box=("pure_shear", rate)) as p:
        c0, w0 = time.process_time(), time.perf_counter()
        if mode == "step":
            step = p.step
            for _ in range(steps):
                step()
        else:
            p.advance(steps * p.options.dt)
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        return cpu, wall, [tuple(x) for x in net.positions]


def call_cost(n, calls=200000):
    """Seconds per Python-side call of the step() path without the step: the
    same wrapper shape (handle check, one ctypes call, a status test) around
    vx_protocol_time(), a C function that does nothing. Best of 5."""
    with vertex.Network.hexagonal(n, n) as net, vertex.Protocol(net, seed=1) as p:
        best = 1e300
        for _ in range(5):
            c0 = time.process_time()
            for _ in range(calls):
                if p.time < 0 or p._state.pending is not None:
                    raise AssertionError
            best = min(best, time.process_time() - c0)
        return best / calls


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--c-run", required=True, help="path of the built tests/python/c_run")
    ap.add_argument("--n", type=int, default=10)
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rate", type=float, default=0.1)
    a = ap.parse_args(argv)
    best = {"C": [1e300, 1e300], "step": [1e300, 1e300], "advance": [1e300, 1e300]}
    ends = {}
    for _ in range(a.repeats):
        for name in ("C", "step", "advance"):
            if name == "C":
                cpu, wall, xy = c_run(a.c_run, a.n, a.steps, a.seed, a.rate)
            else:
                cpu, wall, xy = py_run(a.n, a.steps, a.seed, a.rate, name)
            best[name] = [min(best[name][0], cpu), min(best[name][1], wall)]
            ends[name] = xy
    same = ends["C"] == ends["step"] == ends["advance"]
    print("libvertex %s (%s), OMP_THREAD_LIMIT=%s" % (
        vertex.version(), vertex.library_path, os.environ.get("OMP_THREAD_LIMIT", "unset")))
    print("%d x %d network, %d steps of dt = 0.01, pure shear %g/tau, seed %d; best of %d "
          "alternating repeats" % (a.n, a.n, a.steps, a.rate, a.seed, a.repeats))
    for name, label in (("C", "C loop (c_run)"), ("step", "Python step() loop"),
                        ("advance", "Python advance()")):
        cpu, wall = best[name]
        print("  %-20s cpu %8.4f s  wall %8.4f s  %7.3f ms/step" % (label, cpu, wall,
                                                                  1e3 * cpu / a.steps))
    per_call = call_cost(a.n)
    c_step = best["C"][0] / a.steps
    r_cpu = best["step"][0] / best["C"][0]
    r_wall = best["step"][1] / best["C"][1]
    print("same final positions (bitwise) in all three: %s" % ("yes" if same else "NO"))
    print("Python cost of one step() call without the step: %.2f us = %.3f%% of a C step "
          "(%.0f calls per second)" % (1e6 * per_call, 100 * per_call / c_step, 1 / per_call))
    print("ratio Python step-by-step / C: %.4f (cpu), %.4f (wall); advance / C: %.4f (cpu); "
          "limit 1.05" % (r_cpu, r_wall, best["advance"][0] / best["C"][0]))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
