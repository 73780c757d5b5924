#!/usr/bin/env python3
"""MPI ensemble test: mpi.py HAVE_MPI NAME PROGRAM

Runs `PROGRAM --scale smoke` twice into fresh directories: once with
2 threads, once as `mpirun -np 2` (one thread per rank), and compares
the data rows of every TSV (check.data_rows: the '#' header lines, which
hold the command line, differ by design). Realizations i run on rank
i % 2 and are gathered exactly (examples/support/fig_ensemble.c), so the two must be
identical. Exit status 77 (skipped) when the build has no MPI
(HAVE_MPI = 0, i.e. not configured with -Dmpi=enabled) or mpirun is not
installed, or when mpirun cannot start 2 ranks of a trivial program (an
MPI runtime unusable on this machine, which says nothing about the
figure programs; the reason is printed); 0 on success, 1 on a difference
or failure.
"""
import os
import shutil
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check  # noqa: E402


def run(cmd):
    print("+ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    sys.stdout.write(p.stdout)
    return p.returncode


def main(argv):
    if len(argv) != 4:
        print(__doc__)
        return 2
    have_mpi, name, prog = argv[1] == "1", argv[2], argv[3]
    mpirun = shutil.which("mpirun")
    if not have_mpi or not mpirun:
        print("skipped: %s" % ("this build has no MPI (-Dmpi=enabled)" if not have_mpi
                               else "mpirun is not installed"))
        return 77
    # as root in containers Open MPI needs --allow-run-as-root; more ranks
    # than cores needs --oversubscribe (both harmless otherwise)
    extra = ["--allow-run-as-root", "--oversubscribe"] if "Open MPI" in subprocess.run(
        [mpirun, "--version"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
        text=True).stdout else []
    if run([mpirun] + extra + ["-np", "2", sys.executable, "-c", "pass"]) != 0:
        print("skipped: mpirun cannot start 2 ranks of a trivial program here "
              "(output above)")
        return 77
    a = tempfile.mkdtemp(prefix="mpi-%s-threads-" % name, dir=os.getcwd())
    b = tempfile.mkdtemp(prefix="mpi-%s-ranks-" % name, dir=os.getcwd())
    if run([prog, "--scale", "smoke", "--out", a, "--threads", "2"]) != 0:
        print("FAIL: the threaded run failed")
        return 1
    if run([mpirun] + extra + ["-np", "2", prog, "--scale", "smoke", "--out", b,
                               "--threads", "1"]) != 0:
        print("FAIL: the MPI run failed")
        return 1
    ra, rb = check.data_rows(a), check.data_rows(b)
    if not ra:
        print("FAIL: the threaded run wrote no TSV")
        return 1
    if ra != rb:
        diff = sorted(k for k in set(ra) | set(rb) if ra.get(k) != rb.get(k))
        print("FAIL: the MPI run wrote different data in: " + ", ".join(diff))
        print("(outputs kept in %s and %s)" % (a, b))
        return 1
    print("ok: %d TSV files, data identical between 2 threads and 2 MPI ranks" % len(ra))
    shutil.rmtree(a)
    shutil.rmtree(b)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
