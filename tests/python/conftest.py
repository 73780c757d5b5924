"""Shared fixtures of the Python bindings' tests (tests/python/meson.build
sets the environment: VERTEX_LIBRARY, PYTHONPATH, VX_C_RUN, VX_ABI,
VX_SOURCE_ROOT, VX_BUILD_ROOT, VX_SANITIZED, VX_FAULT_INJECTION).

Every call of a bound C function is counted (the prototyped functions of
vertex._ffi.lib are wrapped before any test runs): test_zz_coverage.py
checks at the end that every one was called by some test.
"""
import collections
import os
import subprocess

import pytest

import vertex
from vertex import _ffi

CALLS = collections.Counter()


def _counted(name, fn):
    def call(*args):
        CALLS[name] += 1
        return fn(*args)
    call.__name__ = name
    return call


for _name in _ffi.PROTOTYPES:
    setattr(_ffi.lib, _name, _counted(_name, getattr(_ffi.lib, _name)))


def mark_called(name):
    """For a C function the library calls itself (a C observer handed to
    the protocol by raw pointer): the test that checked its effect says so."""
    CALLS[name] += 1


SANITIZED = os.environ.get("VX_SANITIZED") == "1"
SOURCE_ROOT = os.environ.get("VX_SOURCE_ROOT",
                             os.path.dirname(os.path.dirname(os.path.dirname(
                                 os.path.abspath(__file__)))))


def c_program(env):
    path = os.environ.get(env)
    if not path or not os.path.exists(path):
        pytest.skip("%s is not set (run the suite through meson test)" % env)
    return path


def run_c(*args):
    """Run tests/python/c_run with args; returns its stdout lines."""
    exe = c_program("VX_C_RUN")
    out = subprocess.run([exe] + [str(a) for a in args], check=True, capture_output=True,
                         text=True)
    return out.stdout.splitlines()


def parse_c_run(lines):
    """c_run's output: dict with time, energy, t1, positions (list of pairs),
    tensions (list), all exact floats (from %a)."""
    out = {"positions": [], "tensions": []}
    for line in lines:
        key, *vals = line.split()
        if key == "x":
            out["positions"].append(tuple(float.fromhex(v) for v in vals))
        elif key == "tension":
            out["tensions"].append(float.fromhex(vals[0]))
        elif key in ("time", "energy"):
            out[key] = float.fromhex(vals[0])
        elif key in ("steps", "t1"):
            out[key] = int(vals[0])
        else:
            out[key] = float(vals[0])
    return out


@pytest.fixture
def hexnet():
    """A 6 x 6 hexagonal network, closed after the test."""
    with vertex.Network.hexagonal(6, 6) as net:
        yield net


@pytest.fixture
def noisy():
    """A 6 x 6 network after 0.3 tau of a seeded noisy protocol (disordered,
    force balanced, T1-free is not guaranteed)."""
    net = vertex.Network.hexagonal(6, 6)
    with vertex.Protocol(net, seed=3) as p:
        p.advance(0.3)
    yield net
    net.close()
