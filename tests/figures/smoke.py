#!/usr/bin/env python3
"""Smoke test of one figure program: smoke.py NAME PROGRAM [ARGS...]

Runs `PROGRAM --scale smoke --out TMPDIR --threads 1 [ARGS...]` in a fresh
temporary directory (under the current directory), then the checks of
check.py on TMPDIR. Programs listed in check.RERUN are run a second time
on the same directory: the second run must take every finished
realization from OUT/runs/ and write the same data rows.
Every program must also answer --help (exit 0, a usage text) and reject
an unknown option (exit 1) and the option values listed for it in
BAD_VALUES (exit 1, an error message naming the option, nothing written
to the output directory). A RERUN program is then run a third time after
one of its result files was truncated: it must notice, recompute that
realization and again write the same data (except the timing columns
listed in check.VOLATILE: a recomputation cannot reproduce a CPU time).
Exit status 0 on success, 1 on failure (the directory is then kept and
named); the program's own output is shown.
"""
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # keep the source tree clean (no __pycache__)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check  # noqa: E402


# Option values a program must reject before it computes anything.
BAD_VALUES = {
    "fig5": [["--n", "5"], ["--dl", "0.45"]],  # odd N; not a row of Table II
    # no such variant; odd N; a part outside 0..K-1
    "speed_noise": [["--variants", "nosuch"], ["--n", "5"], ["--part", "2/2"]],
}


def run(cmd):
    print("+ " + " ".join(cmd), flush=True)
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    sys.stdout.write(p.stdout)
    print("  (exit status %d, %.2f s)" % (p.returncode, time.monotonic() - t0), flush=True)
    return p.returncode, p.stdout


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    name, prog, extra = argv[1], argv[2], argv[3:]
    out = tempfile.mkdtemp(prefix="smoke-%s-" % name, dir=os.getcwd())
    # One thread: the rerun checks compare a recomputed realization with the
    # first run bitwise, and realizations computed concurrently in threads
    # are not bitwise reproducible with Debian's serial OpenBLAS
    # (docs/reliability.md, "Threads"; a flaky fig5 failure). The threaded
    # runner is covered by fig3-mpi (2 threads) and test_threads.
    cmd = [prog, "--scale", "smoke", "--out", out, "--threads", "1"] + extra
    errors = []
    rc, log = run([prog, "--help"])
    if rc != 0 or "usage:" not in log:
        errors.append("%s --help: exit status %d, usage text %s" % (name, rc, "usage:" in log))
    rc, log = run([prog, "--no-such-option", "1"])
    if rc != 1:
        errors.append("%s --no-such-option: exit status %d, expected 1" % (name, rc))
    for bad in BAD_VALUES.get(name, []):
        rc, log = run([prog, "--scale", "smoke", "--out", out] + bad)
        if rc != 1 or "error: " + bad[0] not in log:
            errors.append("%s %s: exit status %d, expected 1 and an error naming %s"
                          % (name, " ".join(bad), rc, bad[0]))
        if os.listdir(out):
            errors.append("%s %s: wrote %s before rejecting the value"
                          % (name, " ".join(bad), ", ".join(sorted(os.listdir(out)))))
    rc, log = run(cmd)
    if rc != 0:
        errors.append("%s exited with status %d" % (name, rc))
    else:
        errors += check.check_outputs(name, out, log)
        if not errors and name in check.RERUN:
            first = check.data_rows(out)
            # timing columns cannot be reproduced by a recomputation
            first_fixed = check.data_rows(out, check.VOLATILE.get(name))
            rc, log2 = run(cmd)
            if rc != 0:
                errors.append("second run of %s exited with status %d" % (name, rc))
            else:
                errors += check.check_rerun(name, first, check.data_rows(out), log2)
            res = sorted(glob.glob(os.path.join(out, "runs", "*.res")))
            if not errors and res:
                # a result file cut in the middle (as by a full disk) must
                # be detected and recomputed, with the same numbers
                with open(res[0]) as f:
                    text = f.read()
                with open(res[0], "w") as f:
                    f.write(text[: len(text) // 2])
                rc, log3 = run(cmd)
                if rc != 0:
                    errors.append("third run of %s exited with status %d" % (name, rc))
                elif "recomputing" not in log3:
                    errors.append("%s did not report the truncated %s" % (name, res[0]))
                elif check.data_rows(out, check.VOLATILE.get(name)) != first_fixed:
                    errors.append("%s: recomputing a realization changed the data" % name)
    if errors:
        for e in errors:
            print("FAIL: " + e)
        print("outputs kept in " + out)
        return 1
    print("%s: all checks passed" % name)
    shutil.rmtree(out, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
