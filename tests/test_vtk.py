#!/usr/bin/python3
"""VTK output read back by a real reader (issue 20, acceptance 3).

usage: test_vtk.py VTK_EXPORT WORKDIR

Runs VTK_EXPORT WORKDIR/vtk-test (tests/vtk_export.c), then reads what it
wrote with VTK's own vtkXMLPolyDataReader (Debian: python3-vtk9) and
compares with the library's accessors that vtk_export printed next to the
files:
  * run30.vtp (30x30 after a sheared protocol run): the cell and bond
    counts, the name, type, length and component count of every array,
    every value (exactly: the arrays are binary doubles), NaN where a field
    does not apply, the box; the geometry: every polygon has its cell's
    sides, its shoelace area is the cell area, its centroid lies in the
    box, its points carry the cell's vertex ids; every bond line has its
    length;
  * area30.vtp: only the requested field;
  * series.pvd (10x10 protocol run, a frame every 5 steps): every frame
    listed is loaded one by one; times, steps, 100 polygons, the mean
    shape index of each frame against the observables; the last frame
    against the final network.
Exit 77 (skip) when the vtk module is not installed.
"""
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError:
    print("SKIP: python3 module vtk not found (Debian: python3-vtk9)")
    sys.exit(77)

passed = 0
failed = 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
        print("ok   " + what)
    else:
        failed += 1
        print("FAIL " + what)


def same(a, b):
    """Bitwise-equal doubles, NaN equal to NaN."""
    return (math.isnan(a) and math.isnan(b)) or a == b


def read(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        return None
    return r.GetOutput()


def read_ref(path):
    ref = {"cells": [], "bonds": [], "frames": []}
    with open(path) as f:
        for line in f:
            w = line.split()
            if w[0] == "box":
                ref["box"] = [float(x) for x in w[1:5]]
            elif w[0] == "cell":
                n = int(w[10])
                ref["cells"].append({
                    "id": int(w[2]), "area": float(w[3]), "perimeter": float(w[4]),
                    "shape_index": float(w[5]), "qxx": float(w[6]), "qxy": float(w[7]),
                    "norm": float(w[8]), "angle": float(w[9]), "sides": n,
                    "vids": [int(x) for x in w[11:11 + n]]})
            elif w[0] == "bond":
                ref["bonds"].append({"tension": float(w[2]), "length": float(w[3])})
            elif w[0] == "frame":
                ref["frames"].append({"time": float(w[2]), "step": int(w[3]),
                                      "shape_index": float(w[4]), "area": float(w[5])})
    return ref


CELL_FIELDS = {  # name: (VTK type, components)
    "cell_id": ("long long", 1), "area": ("double", 1), "perimeter": ("double", 1),
    "shape_index": ("double", 1), "elongation": ("double", 2),
    "elongation_norm": ("double", 1), "elongation_angle": ("double", 1),
    "sides": ("int", 1), "bond_index": ("long long", 1), "tension": ("double", 1),
    "length": ("double", 1)}


def arrays(data):
    return {data.GetArrayName(i): data.GetArray(i) for i in range(data.GetNumberOfArrays())}


def polygons(pd):
    """Point ids of every polygon, in order."""
    polys = pd.GetPolys()
    conn = vtk_to_numpy(polys.GetConnectivityArray())
    offs = vtk_to_numpy(polys.GetOffsetsArray())
    return [conn[offs[i]:offs[i + 1]] for i in range(len(offs) - 1)]


def check_network(pd, ref, name, geometry=True):
    nc, nb = len(ref["cells"]), len(ref["bonds"])
    check(pd is not None, name + ": read by vtkXMLPolyDataReader")
    if pd is None:
        return
    check(pd.GetNumberOfPolys() == nc, "%s: %d polygons = %d cells" % (name, pd.GetNumberOfPolys(), nc))
    check(pd.GetNumberOfLines() == nb, "%s: %d lines = %d bonds" % (name, pd.GetNumberOfLines(), nb))
    cd = arrays(pd.GetCellData())
    check(set(cd) == set(CELL_FIELDS), "%s: cell fields %s" % (name, sorted(cd)))
    for f, (typ, comp) in CELL_FIELDS.items():
        a = cd.get(f)
        check(a is not None and a.GetNumberOfTuples() == nb + nc and
              a.GetNumberOfComponents() == comp and a.GetDataTypeAsString() == typ,
              "%s: '%s' is %s x %d with %d tuples (bonds then cells)" % (
                  name, f, a.GetDataTypeAsString() if a else "-", a.GetNumberOfComponents() if a else 0,
                  a.GetNumberOfTuples() if a else 0))
    v = {f: vtk_to_numpy(cd[f]) for f in CELL_FIELDS if f in cd}
    bad = []
    for c, r in enumerate(ref["cells"]):
        j = nb + c
        want = {"cell_id": r["id"], "area": r["area"], "perimeter": r["perimeter"],
                "shape_index": r["shape_index"], "elongation_norm": r["norm"],
                "elongation_angle": r["angle"], "sides": r["sides"], "bond_index": -1}
        for f, x in want.items():
            if not same(float(v[f][j]), float(x)):
                bad.append("cell %d %s %r != %r" % (c, f, v[f][j], x))
        if not (same(v["elongation"][j][0], r["qxx"]) and same(v["elongation"][j][1], r["qxy"])):
            bad.append("cell %d elongation" % c)
        if not (math.isnan(v["tension"][j]) and math.isnan(v["length"][j])):
            bad.append("cell %d has bond fields" % c)
    check(not bad, "%s: every cell field equals the accessors, bitwise (%s)" % (name, bad[:3]))
    bad = []
    for b, r in enumerate(ref["bonds"]):
        if not (same(v["tension"][b], r["tension"]) and same(v["length"][b], r["length"]) and
                v["bond_index"][b] == b and v["cell_id"][b] == -1 and v["sides"][b] == 0):
            bad.append("bond %d" % b)
        if not all(math.isnan(v[f][b]) for f in ("area", "perimeter", "shape_index",
                                                  "elongation_norm", "elongation_angle")):
            bad.append("bond %d has cell fields" % b)
    check(not bad, "%s: every bond field equals the accessors, NaN cell fields (%s)" % (name, bad[:3]))
    box = vtk_to_numpy(pd.GetFieldData().GetArray("box"))
    check(list(box.ravel()) == ref["box"], "%s: field data box %s" % (name, list(box.ravel())))
    if not geometry:
        return
    pts = vtk_to_numpy(pd.GetPoints().GetData())
    vid = vtk_to_numpy(pd.GetPointData().GetArray("vertex_id"))
    h = ref["box"]
    det = h[0] * h[3] - h[1] * h[2]
    bad = []
    for c, ids in enumerate(polygons(pd)):
        r = ref["cells"][c]
        xy = pts[ids][:, :2]
        n = len(ids)
        a2 = sum(xy[k][0] * xy[(k + 1) % n][1] - xy[(k + 1) % n][0] * xy[k][1] for k in range(n))
        cx = sum((xy[k][0] + xy[(k + 1) % n][0]) * (xy[k][0] * xy[(k + 1) % n][1] - xy[(k + 1) % n][0] * xy[k][1]) for k in range(n)) / (3 * a2)
        cy = sum((xy[k][1] + xy[(k + 1) % n][1]) * (xy[k][0] * xy[(k + 1) % n][1] - xy[(k + 1) % n][0] * xy[k][1]) for k in range(n)) / (3 * a2)
        u0 = (h[3] * cx - h[1] * cy) / det
        u1 = (-h[2] * cx + h[0] * cy) / det
        if n != r["sides"] or abs(0.5 * a2 - r["area"]) > 1e-9 * abs(r["area"]) + 1e-12:
            bad.append("cell %d polygon: %d points, area %g vs %g" % (c, n, 0.5 * a2, r["area"]))
        if not (-1e-9 <= u0 < 1 + 1e-9 and -1e-9 <= u1 < 1 + 1e-9):
            bad.append("cell %d centroid (%g, %g) outside the box" % (c, u0, u1))
        if list(vid[ids]) != r["vids"]:
            bad.append("cell %d vertex ids" % c)
    check(not bad, "%s: polygons whole (unwrapped), shoelace area = cell area, centroid in the box, "
          "vertex ids (%s)" % (name, bad[:3]))
    lines = pd.GetLines()
    conn = vtk_to_numpy(lines.GetConnectivityArray())
    bad = [b for b, r in enumerate(ref["bonds"])
           if abs(math.dist(pts[conn[2 * b]][:2], pts[conn[2 * b + 1]][:2]) - r["length"]) > 1e-12]
    check(not bad, "%s: every bond line has the bond's length (%s)" % (name, bad[:3]))
    xs = pts[:, 0]
    check(xs.min() < 0 or xs.max() > h[0] or pts[:, 1].min() < 0 or pts[:, 1].max() > h[3],
          "%s: some cells cross the box edge and are written whole (x in [%.3f, %.3f])" % (
              name, xs.min(), xs.max()))


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    exe, work = sys.argv[1], os.path.join(sys.argv[2], "vtk-test")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run = subprocess.run([exe, work], capture_output=True, text=True)
    sys.stdout.write(run.stdout + run.stderr)
    check(run.returncode == 0, "vtk_export ran (exit %d)" % run.returncode)
    if run.returncode:
        return 1

    ref = read_ref(os.path.join(work, "run30_ref.tsv"))
    check_network(read(os.path.join(work, "run30.vtp")), ref, "run30.vtp")

    pd = read(os.path.join(work, "area30.vtp"))
    check(pd is not None and sorted(arrays(pd.GetCellData())) == ["area"] and
          pd.GetNumberOfLines() == 0 and pd.GetNumberOfPolys() == 900,
          "area30.vtp: only 'area', no bond lines, 900 polygons")
    if pd is not None:
        a = vtk_to_numpy(pd.GetCellData().GetArray("area"))
        check(all(same(a[c], r["area"]) for c, r in enumerate(ref["cells"])),
              "area30.vtp: the areas are the accessors'")

    sref = read_ref(os.path.join(work, "series_ref.tsv"))
    frames = ET.parse(os.path.join(work, "series.pvd")).getroot().findall("./Collection/DataSet")
    check(len(frames) == len(sref["frames"]) == 11,
          "series.pvd lists %d frames, the observer wrote %d (start + 50 steps / 5)" % (
              len(frames), len(sref["frames"])))
    last = None
    for k, (ds, fr) in enumerate(zip(frames, sref["frames"])):
        pd = read(os.path.join(work, ds.get("file")))
        ok = pd is not None and pd.GetNumberOfPolys() == 100
        if ok:
            fd = pd.GetFieldData()
            t = vtk_to_numpy(fd.GetArray("TimeValue"))[0]
            step = vtk_to_numpy(fd.GetArray("step"))[0]
            si = vtk_to_numpy(pd.GetCellData().GetArray("shape_index"))[-100:]
            area = vtk_to_numpy(pd.GetCellData().GetArray("area"))[-100:]
            ok = (float(ds.get("timestep")) == fr["time"] == t and step == fr["step"] and
                  abs(si.mean() - fr["shape_index"]) < 1e-12 and abs(area.mean() - fr["area"]) < 1e-12)
            check(ok, "frame %d (%s): t = %g, step %d, 100 polygons, mean shape index %.6f, mean "
                  "area %.6f as the observables" % (k, ds.get("file"), t, step, si.mean(), area.mean()))
        else:
            check(False, "frame %d (%s) loads with 100 polygons" % (k, ds.get("file")))
        last = pd
    if last is not None:
        check_network(last, read_ref(os.path.join(work, "series_last_ref.tsv")), "last frame",
                      geometry=False)

    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
