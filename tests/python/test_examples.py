"""The Python examples run (at smoke scale) and write their figures; the
README's Python example is tests/infra/downstream/hello.py verbatim and
runs from the build tree (the downstream test runs it against the
installed package and library)."""
import os
import re
import subprocess
import sys

import pytest

from conftest import SOURCE_ROOT

EXAMPLES = os.path.join(SOURCE_ROOT, "python", "examples")


def run(args, cwd=None):
    return subprocess.run([sys.executable] + args, capture_output=True, text=True,
                          env=dict(os.environ, MPLBACKEND="Agg"), cwd=cwd)


def readme_block(lang, n, doc="README.md"):
    """The n-th ```lang block of README.md (or another doc; 1-based)."""
    blocks = re.findall(r"^```%s[ \t]*\n(.*?)^```" % lang,
                        open(os.path.join(SOURCE_ROOT, doc)).read(), re.S | re.M)
    return blocks[n - 1]


def test_fig1_snapshot(tmp_path):
    pytest.importorskip("matplotlib")
    out = run([os.path.join(EXAMPLES, "fig1_snapshot.py"), "--scale", "smoke", "--out",
               str(tmp_path)])
    assert out.returncode == 0, out.stderr
    png = tmp_path / "py_fig1.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000
    assert "6 x 6 cells" in out.stdout


def test_fig4_linear_fit(tmp_path):
    """The Python fig4 is examples/fig4.c's analysis: at the same scale the
    same runs (same seeds, same protocol) give the same fit."""
    pytest.importorskip("matplotlib")
    out = run([os.path.join(EXAMPLES, "fig4_linear_fit.py"), "--scale", "smoke", "--threads",
               "2", "--out", str(tmp_path)])
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "py_fig4.png").read_bytes()[:4] == b"\x89PNG"
    m = re.search(r"mu_s = ([0-9.]+) \+- ([0-9.]+), k1 = (-?[0-9.]+) \+- ([0-9.]+)", out.stdout)
    assert m, out.stdout
    py = [float(x) for x in m.groups()]
    fig4 = os.path.join(os.environ.get("VX_BUILD_ROOT", ""), "examples", "fig4")
    if not os.path.exists(fig4):
        pytest.skip("examples/fig4 not built (-Dexamples=false)")
    cdir = tmp_path / "c"
    subprocess.run([fig4, "--scale", "smoke", "--out", str(cdir), "--threads", "2"], check=True,
                   capture_output=True)
    rows = {}
    for line in open(cdir / "fig4_fit.tsv"):
        if line.strip() and not line.startswith("#"):
            name, value, *_rest = line.split("\t")
            rows[name] = value
    c = [float(rows[k]) for k in ("mu_s", "mu_s_lsq_se", "k1", "k1_lsq_se")]
    # the Python output is printed with 4 decimals; the ensemble means are
    # summed in another order, so only the last printed digit may differ
    assert all(abs(a - b) <= 6e-5 for a, b in zip(py, c)), (py, c)


def test_example_sizes():
    """The fig4 example is "a few dozen lines" of code."""
    code = [line for line in open(os.path.join(EXAMPLES, "fig4_linear_fit.py"))
            if line.strip() and not line.strip().startswith("#")]
    assert len(code) < 100


def test_readme_python_example(tmp_path):
    block = readme_block("python", 1)
    hello = open(os.path.join(SOURCE_ROOT, "tests", "infra", "downstream", "hello.py")).read()
    assert block == hello, "README.md's Python example differs from tests/infra/downstream/hello.py"
    assert len(block.strip().splitlines()) == 5
    out = run([os.path.join(SOURCE_ROOT, "tests", "infra", "downstream", "hello.py")],
              cwd=str(tmp_path))
    assert out.returncode == 0, out.stderr
    assert re.fullmatch(r"t = 1\.00 tau, W/N = 0\.4\d+, T1s = \d+\n", out.stdout), out.stdout


def test_docs_python_md_example(tmp_path):
    """docs/python.md's first example runs and prints what its comment says."""
    script = tmp_path / "example.py"
    script.write_text(readme_block("python", 1, os.path.join("docs", "python.md")))
    out = run([str(script)], cwd=str(tmp_path))
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("1.0 0.41787") and out.stdout.rstrip().endswith("(72, 2)")
