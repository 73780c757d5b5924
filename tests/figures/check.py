#!/usr/bin/env python3
"""Checks of the outputs of one figure program (examples/fig*.c).

check_outputs(name, out, log) runs
  * the generic checks on every OUT/*.tsv (header lines, column line with
    units, every data row as wide as the column line, every numeric field
    finite, at least one data row), no temporary files left behind, and
    OUT/NAME.png (or the files listed in PNGS[name]) when gnuplot is
    installed;
  * then CHECKS[name](out, tables, log) if the figure has one.
Each check returns a list of error strings (empty: passed).

To add a figure: write `def check_figN(out, tables, log)` and add it to
CHECKS; `tables` maps each TSV file name to a Table (below). Add the name
to RERUN if the program runs ensembles and should be rerun to check that
finished realizations are loaded back exactly.

Standalone: check.py NAME OUTDIR   (checks an existing output directory)
"""
import glob
import math
import os
import re
import shutil
import sys


class Table:
    """A TSV written by fig_tsv_*: header (# lines), columns, rows.

    rows: list of lists of strings, blocks: the rows split at blank lines
    (one blank line between blocks; gnuplot `index` counts two), params:
    list of (key, value) from `# key: value` lines."""

    def __init__(self, path):
        self.path = path
        self.header = []
        self.params = []
        self.columns = None
        self.rows = []
        self.blocks = [[]]
        with open(path) as f:
            for line in f:
                line = line.rstrip("\n")
                if line.startswith("#"):
                    self.header.append(line)
                    m = re.match(r"# ([^:]+): (.*)$", line)
                    if m:
                        self.params.append((m.group(1), m.group(2)))
                elif line.strip() == "":
                    if self.blocks[-1]:
                        self.blocks.append([])
                elif self.columns is None:
                    self.columns = line.split("\t")
                else:
                    row = line.split("\t")
                    self.rows.append(row)
                    self.blocks[-1].append(row)
        if not self.blocks[-1]:
            self.blocks.pop()

    def col(self, name):
        """Index of the column whose name (without the [unit]) is name."""
        for i, c in enumerate(self.columns or []):
            if c.split("[")[0] == name:
                return i
        raise KeyError("%s has no column %s" % (self.path, name))

    def values(self, name, rows=None):
        i = self.col(name)
        return [float(r[i]) for r in (self.rows if rows is None else rows)]

    def param(self, key):
        return [v for k, v in self.params if k == key]


def is_number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def check_table(t):
    """Generic checks of one TSV."""
    e = []
    name = os.path.basename(t.path)
    if not t.header or not t.header[0].startswith("# libvertex "):
        e.append("%s: first line is not '# libvertex VERSION NAME: ...'" % name)
    if not any(h.startswith("# command: ") for h in t.header):
        e.append("%s: no '# command:' header line" % name)
    if t.columns is None:
        e.append("%s: no column line" % name)
        return e
    # every column name carries its unit (fig_tsv_columns), except label
    # columns (no numeric value in any row) and fit tables (fig_fit_row)
    for i, c in enumerate(t.columns):
        labels = all(len(r) > i and not is_number(r[i]) for r in t.rows)
        if not re.match(r"^[^\[\]\s]+\[[^\]]*\]$", c) and not labels and t.columns[0] != "parameter":
            e.append("%s: column name '%s' has no [unit]" % (name, c))
    if not t.rows:
        e.append("%s: no data row" % name)
    # fig_fit_row writes NAN for an unknown standard error or paper value
    nan_ok = set()
    if t.columns[0] == "parameter":
        nan_ok = {i for i, c in enumerate(t.columns) if c.split("[")[0] in ("se", "paper", "paper_se")}
    for n, r in enumerate(t.rows):
        if len(r) != len(t.columns):
            e.append("%s: data row %d has %d fields, the column line %d" % (name, n + 1, len(r), len(t.columns)))
            break
        for i, v in enumerate(r):
            if is_number(v) and not math.isfinite(float(v)) and i not in nan_ok:
                e.append("%s: data row %d, column %s: %s is not finite" % (name, n + 1, t.columns[i], v))
                break
    return e


def is_png(path):
    try:
        with open(path, "rb") as f:
            return f.read(8) == b"\x89PNG\r\n\x1a\n"
    except OSError:
        return False


# ----------------------------------------------------------------- fig1 ---

def polygon_area(xy):
    return 0.5 * sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(xy, xy[1:]))


def check_fig1(out, tables, log):
    e = []
    cells, box = tables.get("fig1_cells.tsv"), tables.get("fig1_box.tsv")
    if cells is None or box is None:
        return ["fig1: fig1_cells.tsv or fig1_box.tsv missing"]
    boxes = {}
    for r in box.rows:
        boxes.setdefault(int(r[0]), []).append((float(r[1]), float(r[2])))
    if sorted(boxes) != [0, 1, 2]:
        return ["fig1: fig1_box.tsv has panels %s, not 0, 1, 2" % sorted(boxes)]
    polys = {0: [], 1: [], 2: []}
    for blk in cells.blocks:
        panel = int(blk[0][0])
        if panel not in polys or any(int(r[0]) != panel or r[1] != blk[0][1] for r in blk):
            e.append("fig1: a polygon block mixes panels or cells (cell %s)" % blk[0][1])
            continue
        xy = [(float(r[4]), float(r[5])) for r in blk]
        sides = int(blk[0][2])
        if len(blk) != sides + 1 or xy[0] != xy[-1]:
            e.append("fig1: cell %s of panel %d: %d rows for %d sides, or not closed" % (blk[0][1], panel, len(blk), sides))
        if sides < 3:
            e.append("fig1: cell %s has %d neighbours" % (blk[0][1], sides))
        # vertices counter-clockwise: positive area
        if polygon_area(xy) <= 0:
            e.append("fig1: cell %s of panel %d is not counter-clockwise" % (blk[0][1], panel))
        polys[panel].append(xy)
    counts = [len(polys[p]) for p in range(3)]
    if len(set(counts)) != 1 or counts[0] == 0:
        e.append("fig1: cells per panel %s (expected the same nonzero number)" % counts)
    for p in range(3):
        b = boxes[p]
        lx, ly, s = b[1][0], b[2][1], b[3][0]
        # the cells tile the box: their areas add up to det h = Lx Ly. The
        # TSV holds 9 significant digits, so the relative error of the sum is
        # ~1e-8; the library keeps total area = det h to 1e-9 relative.
        area = sum(polygon_area(xy) for xy in polys[p])
        if abs(area - lx * ly) > 1e-6 * lx * ly:
            e.append("fig1: panel %d: cell areas sum to %.9g, box area %.9g" % (p, area, lx * ly))
        if abs(s) > 0.5 * lx * (1 + 1e-9):
            e.append("fig1: panel %d: skew %g beyond the Lees-Edwards range Lx/2 = %g" % (p, s, lx / 2))
        # every polygon's centroid lies in the box (they are wrapped there)
        for xy in polys[p]:
            cx = sum(x for x, _ in xy[:-1]) / (len(xy) - 1)
            cy = sum(y for _, y in xy[:-1]) / (len(xy) - 1)
            fy = cy / ly
            fx = (cx - s * fy) / lx
            if not (-1e-9 <= fx <= 1 + 1e-9 and -1e-9 <= fy <= 1 + 1e-9):
                e.append("fig1: panel %d: a cell centroid (%g, %g) is outside the box" % (p, cx, cy))
                break
    b0, b1, b2 = boxes[0], boxes[1], boxes[2]
    # fixed and simple shear keep Lx, Ly; pure shear keeps the area; only
    # simple shear skews (its skew is the visible Lees-Edwards offset)
    if b0[3][0] != 0 or b1[3][0] != 0:
        e.append("fig1: the fixed or pure-shear box is skewed")
    if b2[3][0] == 0:
        e.append("fig1: the simple-shear box has no skew")
    if abs(b2[1][0] - b0[1][0]) > 1e-9 * b0[1][0] or abs(b2[2][1] - b0[2][1]) > 1e-9 * b0[2][1]:
        e.append("fig1: the simple-shear box changed Lx or Ly")
    a0, a1 = b0[1][0] * b0[2][1], b1[1][0] * b1[2][1]
    if abs(a1 - a0) > 1e-8 * a0 or not b1[1][0] > b0[1][0]:
        e.append("fig1: pure shear should keep the area (%g vs %g) and stretch Lx (%g vs %g)"
                 % (a1, a0, b1[1][0], b0[1][0]))
    return e


# ----------------------------------------------------------------- fig2 ---

def check_fig2(out, tables, log):
    e = []
    t = tables.get("fig2.tsv")
    if t is None:
        return ["fig2: fig2.tsv missing"]
    steps = t.values("t")
    if len(t.rows) != 102 or steps[50] != 50 or steps[51] != 50:
        return ["fig2: expected 102 rows (0..100 and two at t_k = 50), got %d" % len(t.rows)]
    k = 51  # first row after the swap

    def v(name):
        return t.values(name)

    # The box is fixed: the total shear is zero at every state, up to the
    # round-off of summing ~10^3 triangle rates of size 1e-2 (1e-12, as
    # the library's own fixed-box tests; measured 3e-17).
    for tri in ("dual", "sub"):
        m = max(max(abs(x) for x in v("total_%s_xx" % tri)), max(abs(x) for x in v("total_%s_xy" % tri)))
        if m > 1e-12:
            e.append("fig2: max |total shear| (%s) = %.3e > 1e-12" % (tri, m))
    # Subcellular: the T1 at zero length removes and creates only
    # zero-area triangles, so T = 0 (paper Eq. B1); 1e-15 is round-off of a
    # Q of size 1e-2.
    m = max(max(abs(x) for x in v("T1_sub_xx")), max(abs(x) for x in v("T1_sub_xy")))
    if m > 1e-15:
        e.append("fig2: max |T1 subcellular| = %.3e, should be 0" % m)
    # Dual: T1 is exactly 0 before the swap (nothing rearranged), jumps at
    # t_k, and is constant after it (no other topology change).
    t1 = v("T1_dual_xx")
    if any(x != 0 for x in t1[:k]):
        e.append("fig2: dual T1 term nonzero before the swap")
    jump = t1[k] - t1[k - 1]
    if not abs(jump) > 1e-3:
        e.append("fig2: dual T1 jump at t_k = %.3e, expected a finite jump (> 1e-3)" % jump)
    if any(x != t1[k] for x in t1[k:]):
        e.append("fig2: dual T1 term changes after the swap")
    # At the swap the positions do not move: the jump of T1 is minus the
    # jump of the cell-shape term (DQ/Dt includes the jump of Q), so their
    # sum, and the total, do not change (to round-off).
    shape = v("shape_dual_xx")
    if abs((shape[k] - shape[k - 1]) + jump) > 1e-12:
        e.append("fig2: at the swap, shape jump %.6e does not cancel the T1 jump %.6e" % (shape[k] - shape[k - 1], jump))
    # Closure: total = shape + T1 + correlation + residual; the residual is
    # the integration error, bounded by 1e-6 for this scene (the unit test
    # of the same scene without force balance uses 1e-6: the slivers next
    # to the collapsing bond; measured 1e-8 dual, 3e-7 subcellular).
    for tri in ("dual", "sub"):
        m = max(abs(x) for x in v("residual_%s_xx" % tri) + v("residual_%s_xy" % tri))
        if m > 1e-6:
            e.append("fig2: max |residual| (%s) = %.3e > 1e-6" % (tri, m))
    # Compensation (paper Fig. 2D, App. B): in the subcellular
    # triangulation the correlation term carries what the dual T1 term
    # carries, so the rearrangement shear T1 + D is the same in both; the
    # two differ by the triangulation dependence of DQ/Dt, an order of
    # magnitude below T1 (measured 1.5%; 10% allowed).
    rd = t1[-1] + v("corr_dual_xx")[-1]
    rs = v("T1_sub_xx")[-1] + v("corr_sub_xx")[-1]
    if not abs(rd - rs) < 0.1 * abs(jump):
        e.append("fig2: T1 + D at the end: dual %.6e, subcellular %.6e (differ by more than 10%% of the T1 jump %.3e)" % (rd, rs, jump))
    if not abs(v("corr_sub_xx")[-1]) > 0.5 * abs(jump):
        e.append("fig2: the subcellular correlation term (%.3e) does not carry the rearrangement (dual T1 %.3e)" % (v("corr_sub_xx")[-1], jump))
    # The held bond has the imposed length at every balanced state.
    for L, l in zip(v("L"), v("l")):
        if abs(L - l) > 1e-8:
            e.append("fig2: bond length %.10g where %.10g was imposed" % (l, L))
            break
    return e

# ---------------------------------------------------------------- speed ---

def check_speed_relax(name, r):
    """One force-balance table of examples/speed (hexagonal or disordered
    start): every method present, Newton reaches every tolerance and is
    within its reach of the 1e-13 reference."""
    e = []
    im, it, ic, idr = r.col("method"), r.col("tol"), r.col("converged"), r.col("dR")
    methods = {row[im] for row in r.rows}
    if methods != {"newton", "fire", "fire2", "bfgs", "cg"}:
        e.append("speed: %s: methods %s" % (name, sorted(methods)))
    for row in r.rows:
        tol, dr = float(row[it]), float(row[idr])
        if row[im] == "newton":
            # Newton converges quadratically: it always reaches the tolerance,
            # and its distance to the minimum is ~ f_max / stiffness, far
            # below sqrt(tol) (stiffness >= 1e-3 K A0 on these sizes)
            if row[ic] != "1":
                e.append("speed: %s: newton did not reach %s" % (name, row[it]))
            if not dr < max(1e3 * tol, 1e-11):
                e.append("speed: %s: " % name + "newton at tol %g is %g from the minimum" % (tol, dr))
        if row[ic] == "1" and tol <= 1e-8 and not dr < 1e-3:
            e.append("speed: %s: " % name + "%s converged to %g but is %g from the minimum" % (row[im], tol, dr))
    return e


def check_speed(out, tables, log):
    """examples/speed: every method and size present, Newton converges at
    every tolerance and its result is within the tolerance's reach of the
    1e-13 reference, the protocol chart has both dynamics, the scaling fit
    and the target rows exist. Timings are not checked (shared machines)."""
    e = []
    for f in ("speed_relax.tsv", "speed_protocol.tsv", "speed_scaling.tsv",
              "speed_features.tsv", "speed_summary.tsv"):
        if f not in tables:
            e.append("speed: %s missing" % f)
    if e:
        return e
    if "speed_relax_disordered.tsv" not in tables:
        e.append("speed: speed_relax_disordered.tsv missing")
        return e
    for name in ("speed_relax.tsv", "speed_relax_disordered.tsv"):
        e += check_speed_relax(name, tables[name])
    p = tables["speed_protocol.tsv"]
    dyn = {row[p.col("dynamics")] for row in p.rows}
    if not {"quasistatic", "overdamped"} <= dyn:
        e.append("speed: protocol chart lacks a dynamics: %s" % sorted(dyn))
    for row in p.rows:
        if float(row[p.col("err_Q")]) < 0 or float(row[p.col("seconds")]) <= 0:
            e.append("speed: bad protocol row %s" % row)
    sc = tables["speed_scaling.tsv"]
    cells = sc.values("cells")
    if len(cells) < 2 or cells != sorted(cells):
        e.append("speed: scaling sizes %s" % cells)
    if not sc.param("fit"):
        e.append("speed: scaling fit missing")
    if len(tables["speed_summary.tsv"].rows) < 2:
        e.append("speed: summary has %d rows" % len(tables["speed_summary.tsv"].rows))
    return e



# ------------------------------------------------------ fig5, fig7, fig9 ---

def _plateau_tol(t):
    """The drift tolerance of the plateau test, from the '# plateau:' line."""
    for v in t.param("plateau"):
        m = re.search(r"\|drift\| <= ([0-9.eE+-]+)", v)
        if m:
            return float(m.group(1))
    return None


def _rowdict(t, r):
    return dict(zip([c.split("[")[0] for c in t.columns], r))


def _steady_common(name, t, e):
    """Checks shared by the steady-state tables of fig5 and fig7 (steady.h)."""
    tol = _plateau_tol(t)
    if tol is None:
        e.append("%s: no plateau tolerance in the header" % name)
    for r in t.rows:
        row = _rowdict(t, r)
        where = "%s row v0 = %s" % (name, row["v0"])
        # A smoke run must not fail (a failed protocol step is recorded, not
        # hidden; at smoke scale it would leave nothing to check).
        if row["failed"] != "0":
            e.append("%s: run recorded as failed" % where)
            continue
        v0 = float(row["v0"])
        # The imposed shear: the rate read back from the box strain (gamma /
        # 2t for simple shear, rho / t for pure shear) equals V~ up to the
        # round-off of summing ~10^3 exact per-step increments (~1e-13
        # relative; the TSV has 8 digits, so 1e-7 relative is allowed).
        vm = float(row["rate_measured"])
        if abs(vm - v0) > 1e-12 + 1e-7 * abs(v0):
            e.append("%s: rate from the box %.10g differs from the imposed %.10g" % (where, vm, v0))
        # Plateau bookkeeping: reached = 1 only with both drifts within the
        # tolerance.
        if tol is not None and row["reached"] == "1":
            if abs(float(row["drift_xx"])) > tol or abs(float(row["drift_xy"])) > tol:
                e.append("%s: plateau flagged reached with drift (%s, %s) > %g"
                         % (where, row["drift_xx"], row["drift_xy"], tol))
    return tol


def check_fig5(out, tables, log):
    e = []
    for f in ("fig5_steady.tsv", "fig5_fit.tsv", "fig5_series.tsv", "fig5_model.tsv", "fig5_stress.tsv"):
        if f not in tables:
            e.append("fig5: %s missing" % f)
    if e:
        return e
    t, fit = tables["fig5_steady.tsv"], tables["fig5_fit.tsv"]
    _steady_common("fig5", t, e)
    for r in t.rows:
        row = _rowdict(t, r)
        if row["failed"] != "0":
            continue
        where = "fig5: dl %s v0 %s" % (row["dl"], row["v0"])
        qxy, qn, sn = float(row["Qxy"]), float(row["Qnorm"]), float(row["Snorm"])
        # Simple shear with v0 > 0 stretches cells along +45 degrees:
        # Q_xy^ss > 0 (the smoke rates 0.02, 0.05 give Q_xy ~ 0.06-0.25, four
        # or more standard errors above 0).
        if not qxy > 0:
            e.append("%s: Q_xy^ss = %g is not positive" % (where, qxy))
        # |Q| < 1: triangles stretched less than e^2 ~ 7:1 on average; the
        # paper's steady states are all below 0.4.
        if not 0 < qn < 1:
            e.append("%s: |Q^ss| = %g outside (0, 1)" % (where, qn))
        # |Sigma~| / |Q| is the shear modulus, 0.44-0.47 K A0 in the paper;
        # a factor of two off would be a wrong stress or elongation.
        if not 0.2 < sn / qn < 0.9:
            e.append("%s: |Sigma~|/|Q| = %g outside (0.2, 0.9) K A0" % (where, sn / qn))
    names = [r[0] for r in fit.rows]
    if "mu_s" not in names or not any(n.startswith("k1_dl") for n in names):
        e.append("fig5: fig5_fit.tsv lacks the mu_s or k1 rows")
    for r in fit.rows:
        if r[0] == "mu_s" and not 0.2 < float(r[1]) < 0.9:
            e.append("fig5: fitted mu_s = %s outside (0.2, 0.9) K A0" % r[1])
    return e


def check_fig7(out, tables, log):
    e = []
    for f in ("fig7_steady.tsv", "fig7_fit.tsv", "fig7_susc.tsv", "fig7_model.tsv", "fig7_series.tsv"):
        if f not in tables:
            e.append("fig7: %s missing" % f)
    if e:
        return e
    t = tables["fig7_steady.tsv"]
    _steady_common("fig7", t, e)
    for r in t.rows:
        row = _rowdict(t, r)
        if row["failed"] != "0":
            continue
        qn, dphi = float(row["Qnorm"]), float(row["dphi"])
        if not 0 < qn < 1:
            e.append("fig7: psi %s v0 %s: |Q^ss| = %g outside (0, 1)" % (row["psi"], row["v0"], qn))
        if float(row["v0"]) == 0:
            # Without shear the active stress (Sigma_a = 0.04 > 0) elongates
            # the cells along psi (docs/physics.md section 2): |Q0| well above the ~0.03
            # noise of an isotropic 64-cell network (smoke: ~0.27), the angle
            # within pi/4 of psi (smoke: within 0.08 rad).
            if not qn > 0.05:
                e.append("fig7: psi %s: |Q0^ss| = %g, no active elongation" % (row["psi"], qn))
            if not abs(dphi) < math.pi / 4:
                e.append("fig7: psi %s: Phi0 - psi = %g, not along the polarity" % (row["psi"], dphi))
            if float(row["dQ"]) != 0:
                e.append("fig7: psi %s: |Q^ss| - |Q0^ss| at v0 = 0 is %s, not 0" % (row["psi"], row["dQ"]))
    return e


def check_fig9(out, tables, log):
    e = []
    for f in ("fig9_stress.tsv", "fig9_fit.tsv", "fig9_model.tsv"):
        if f not in tables:
            e.append("fig9: %s missing" % f)
    if e:
        return e
    t = tables["fig9_stress.tsv"]
    for r in t.rows:
        row = _rowdict(t, r)
        where = "fig9: psi %s v0 %s" % (row["psi"], row["v0"])
        s, sxx, sxy = float(row["S"]), float(row["Sxx"]), float(row["Sxy"])
        # |Sigma~^ss| is the norm of the averaged tensor (8 printed digits).
        if abs(s - math.hypot(sxx, sxy)) > 1e-6 * s:
            e.append("%s: S = %g is not |(Sxx, Sxy)| = %g" % (where, s, math.hypot(sxx, sxy)))
        # The active stress Sigma_a = 0.04 plus mu_s |Q| ~ 0.44 * 0.3: the
        # magnitude is of order 0.05-0.2 K A0, certainly in (0, 1).
        if not 0 < s < 1:
            e.append("%s: |Sigma~^ss| = %g outside (0, 1) K A0" % (where, s))
    fit = tables["fig9_fit.tsv"]
    if sorted(r[0] for r in fit.rows if r[0] in ("xi0", "xi1", "chi0")) != ["chi0", "xi0", "xi1"]:
        e.append("fig9: fig9_fit.tsv lacks xi0, xi1 or chi0")
    return e

# ------------------------------------------------------ fig3, fig4, fig6 ---
# Pure-shear ensembles (examples/support/pureshear.c): V~xx = rate for the shear
# time, then a fixed box; dual and subcellular shear decompositions.

def _ps_protocol(t):
    """(rate, shear time) from the '# protocol:' header line."""
    for v in t.param("protocol"):
        m = re.search(r"pure shear V~xx = ([0-9.eE+-]+) for ([0-9.eE+-]+) tau", v)
        if m:
            return float(m.group(1)), float(m.group(2))
    return None, None


def _ps_scale(t):
    for h in t.header:
        m = re.search(r"scale: (\w+)", h)
        if m:
            return m.group(1)
    return None


def _ps_fit(t):
    """parameter -> (value, se, paper) of a fit-style table."""
    return {r[0]: (float(r[1]), float(r[2]), float(r[3])) for r in t.rows}


def check_fig3(out, tables, log):
    e = []
    t, s = tables.get("fig3_series.tsv"), tables.get("fig3_summary.tsv")
    if t is None or s is None:
        return ["fig3: fig3_series.tsv or fig3_summary.tsv missing"]
    rate, t_shear = _ps_protocol(t)
    if rate is None:
        return ["fig3: no '# protocol:' line with the rate"]
    v = {c.split("[")[0]: t.values(c.split("[")[0]) for c in t.columns}
    n = len(v["t"])
    for i in range(n):
        ti = v["t"][i]
        imposed = rate * min(ti, t_shear)
        if abs(v["imposed_xx"][i] - imposed) > 1e-9:
            e.append("fig3: imposed_xx %.12g at t = %g, expected %.12g" % (v["imposed_xx"][i], ti, imposed))
        for tri in ("dual", "sub"):
            tot = v[tri + "_total_xx"][i]
            # The analyser integrates V~ of the whole box exactly (the box
            # shear of each linear step, docs/triangles.md), so the total is
            # the imposed rho = rate t up to round-off: ~1e-16 per update,
            # <= 1e5 updates: 1e-9 (measured 2e-15).
            if abs(tot - imposed) > 1e-9:
                e.append("fig3: %s total %.12g != imposed %.12g at t = %g" % (tri, tot, imposed, ti))
            # The decomposition sums to the total: an identity of the
            # analyser (the residual is defined as the difference); the TSV
            # has 10 significant digits, so 1e-8.
            parts = sum(v[tri + c][i] for c in ("_shape_xx", "_t1_xx", "_corr_xx", "_ec_xx", "_resid_xx"))
            if abs(parts - tot) > 1e-8:
                e.append("fig3: %s terms sum to %.10g, the total is %.10g (t = %g)" % (tri, parts, tot, ti))
            # ... and the residual (the midpoint-rule quadrature error) is
            # small: measured 6e-5 to 8e-5 of |V~| (docs/triangles.md, and
            # this program at quick scale); 1e-3 of |V~| (at least 1e-5)
            # leaves a factor > 10.
            if abs(v[tri + "_resid_xx"][i]) > 1e-3 * max(abs(imposed), 0.01):
                e.append("fig3: %s closure residual %.3g at t = %g (|V~| = %g)" % (tri, v[tri + "_resid_xx"][i], ti, imposed))
            if abs(v[tri + "_t1_xx"][i] + v[tri + "_corr_xx"][i] - v[tri + "_rearr_xx"][i]) > 1e-8:
                e.append("fig3: %s rearr != T1 + corr at t = %g" % (tri, ti))
        if abs(v["sub_rearr_xx"][i] - v["dual_rearr_xx"][i] - v["rearr_diff_xx"][i]) > 1e-8:
            e.append("fig3: rearr_diff != sub - dual at t = %g" % ti)
        if i > 0 and v["t1_count"][i] < v["t1_count"][i - 1]:
            e.append("fig3: the cumulative T1 count decreases at t = %g" % ti)
        if e:
            return e
    # The elastic response: at the end of the shear the cells are elongated
    # along x (Q_xx rose) and the shear stress is positive. Q cannot rise by
    # more than the imposed shear: Q - Q0 = V~ - (T + D) - (E + C) and the
    # rearrangement shear is >= 0 on average; 0.05 allows for the
    # fluctuation of a 2-realization smoke mean (SE there ~0.002).
    ke = min(range(n), key=lambda i: abs(v["t"][i] - t_shear))
    for tri in ("dual", "sub"):
        rise = v[tri + "_Q_xx"][ke] - v[tri + "_Q_xx"][0]
        if not 0 < rise <= rate * t_shear + 0.05:
            e.append("fig3: %s Q_xx rose by %.4g during the shear, outside (0, %g]" % (tri, rise, rate * t_shear + 0.05))
    if not v["stress_xx"][ke] > 0:
        e.append("fig3: shear stress %.4g <= 0 at the end of the shear" % v["stress_xx"][ke])
    # Subcellular T1 term: exactly 0 for a T1 at zero length, O(l_T1) here;
    # measured 14x smaller than the dual one (docs/triangles.md). Half of
    # the dual value (plus 1e-3 for a smoke run with a few T1s) is a loose
    # bound that a swapped or mislabelled term would break.
    if abs(v["sub_t1_xx"][-1]) > 0.5 * abs(v["dual_t1_xx"][-1]) + 1e-3:
        e.append("fig3: subcellular T1 term %.4g is not small against the dual %.4g" % (v["sub_t1_xx"][-1], v["dual_t1_xx"][-1]))
    f = _ps_fit(s)
    for k, tol in (("max_abs_total_minus_imposed", 1e-9), ("max_abs_total_xy", 1e-9),
                   ("max_abs_residual", 1e-3 * rate * t_shear)):
        if k not in f or not f[k][0] <= tol:
            e.append("fig3: %s = %s (tolerance %g)" % (k, f.get(k, ("missing",))[0], tol))
    if _ps_scale(t) != "smoke" and "rearr_diff_end_of_shear" in f:
        # Inset of Fig. 3B: T + D is essentially the same in both
        # triangulations (measured 1.7% of T + D at quick scale); 10%.
        d, ref = f["rearr_diff_end_of_shear"][0], f["rearr_dual_end_of_shear"][0]
        if not abs(d) < 0.1 * abs(ref):
            e.append("fig3: T + D differ by %.4g of %.4g between the triangulations" % (d, ref))
    return e


def _ps_check_model(name, tables, files):
    e = []
    for fn in files:
        t = tables.get(fn)
        if t is None:
            e.append("%s: %s missing" % (name, fn))
            continue
        q, mq, mr = t.values("Q_xx"), t.values("model_q_xx"), t.values("model_rearr_xx")
        # the model starts from the measured ensemble mean q0 with no
        # rearrangement shear yet (both exact)
        if abs(mq[0] - q[0]) > 1e-9 or abs(mr[0]) > 1e-12:
            e.append("%s: %s: the model does not start from the measured q0" % (name, fn))
    return e


def _ps_check_fit(name, t, params, positive):
    e = []
    if t is None:
        return ["%s: fit table missing" % name]
    f = _ps_fit(t)
    smoke = _ps_scale(t) == "smoke"
    for p in params:
        if p not in f:
            e.append("%s: no fitted %s" % (name, p))
            continue
        val, se, paper = f[p]
        if not math.isfinite(paper):
            e.append("%s: %s has no paper value" % (name, p))
        # jackknife SE need >= 3 realizations per rate (smoke has 2)
        if not smoke and not (math.isfinite(se) and se > 0):
            e.append("%s: %s = %g has no standard error" % (name, p, val))
        # With an ensemble (not smoke: 2 realizations of 32 cells for 1 tau
        # do not determine the fit) the shear modulus is positive and, at
        # DeltaLambda/Lambda0 = 0.5 (a fluid), so is the linear k1.
        if not smoke and p in positive and not val > 0:
            e.append("%s: fitted %s = %g is not positive" % (name, p, val))
    return e


def check_fig4(out, tables, log):
    e = _ps_check_fit("fig4", tables.get("fig4_fit.tsv"), ("mu_s", "k1"), ("mu_s", "k1"))
    return e + _ps_check_model("fig4", tables, ("fig4_v0.05.tsv", "fig4_v0.2.tsv"))


def check_fig6(out, tables, log):
    e = _ps_check_fit("fig6", tables.get("fig6_fit.tsv"), ("mu_s", "k1", "k3"), ("mu_s",))
    return e + _ps_check_model("fig6", tables, ("fig6_v0.05.tsv", "fig6_v0.2.tsv"))



# ---------------------------------------------------------- speed_noise ---

SPEED_NOISE_COLUMNS = [
    "variant", "box", "observable", "unit", "mean", "se", "rel_se", "se_runs", "tau_int",
    "n_runs", "tau_total", "dev_ref", "rel_dev", "rel_dev_se", "cpu_per_tau", "cpu_ratio",
    "se_ok", "tau_for_target", "half_diff"]
SPEED_NOISE_REPORTED = {
    "fixed": {"Q_norm", "Sigma_norm", "T1_rate", "shape_index"},
    "shear": {"Q_norm", "Q_xy", "Sigma_xy", "T1_rate", "shape_index"}}


def check_speed_noise(out, tables, log):
    """examples/speed_noise: the three tables with the expected columns, a
    row for every variant, box and reported observable with finite numbers
    (rel_se and what depends on it may be NA only where the mean is 0: no
    T1 at all in a tiny run), the reference's own deviation 0 and CPU ratio
    1, every run finished. Timings are not checked (shared machines)."""
    e = []
    for f in ("speed_noise.tsv", "speed_noise_runs.tsv", "speed_noise_cost.tsv"):
        if f not in tables:
            e.append("speed_noise: %s missing" % f)
    if e:
        return e
    t = tables["speed_noise.tsv"]
    cols = [c.split("[")[0] for c in t.columns]
    if cols != SPEED_NOISE_COLUMNS:
        return ["speed_noise: speed_noise.tsv columns %s, expected %s" % (cols, SPEED_NOISE_COLUMNS)]
    variants = []
    seen = {}
    for r in t.rows:
        row = _rowdict(t, r)
        v, box, obs = row["variant"], row["box"], row["observable"]
        if v not in variants:
            variants.append(v)
        seen.setdefault((v, box), set()).add(obs)
        where = "speed_noise.tsv %s %s %s" % (v, box, obs)
        # a deviation is NA where it has no scale: no T1 at all in the
        # variant and the reference of a tiny run (both means and SEs 0)
        no_scale = is_number(row["mean"]) and float(row["mean"]) == 0 and \
            is_number(row["se"]) and float(row["se"]) == 0
        for c in ("mean", "se", "n_runs", "tau_total", "dev_ref", "rel_dev", "cpu_per_tau",
                  "cpu_ratio", "se_ok"):
            if no_scale and c in ("dev_ref", "rel_dev") and row[c] == "NA":
                continue
            if not is_number(row[c]) or not math.isfinite(float(row[c])):
                e.append("%s: %s = %s is not a finite number" % (where, c, row[c]))
        if not e and float(row["mean"]) != 0:
            for c in ("rel_se", "tau_for_target"):
                if not is_number(row[c]):
                    e.append("%s: %s = %s is not a number" % (where, c, row[c]))
        if e:
            return e
        if float(row["se"]) < 0 or float(row["cpu_per_tau"]) <= 0 or float(row["n_runs"]) < 2:
            e.append("%s: se %s, cpu_per_tau %s, n_runs %s" % (where, row["se"],
                     row["cpu_per_tau"], row["n_runs"]))
        if v == "reference" and (float(row["dev_ref"]) != 0 or float(row["cpu_ratio"]) != 1):
            e.append("%s: the reference deviates from itself (%s) or costs %s of itself"
                     % (where, row["dev_ref"], row["cpu_ratio"]))
    if not variants or variants[0] != "reference":
        e.append("speed_noise: the reference is not the first variant: %s" % variants)
    for v in variants:
        for box, want in SPEED_NOISE_REPORTED.items():
            if seen.get((v, box)) != want:
                e.append("speed_noise: %s %s reports %s, expected %s"
                         % (v, box, sorted(seen.get((v, box), [])), sorted(want)))
    runs = tables["speed_noise_runs.tsv"]
    failed = runs.values("failed")
    if any(failed):
        e.append("speed_noise: %d runs failed" % sum(1 for x in failed if x))
    n_seeds = len({r[runs.col("seed")] for r in runs.rows})
    if len(runs.rows) != len(variants) * 2 * n_seeds:
        e.append("speed_noise: %d runs for %d variants, 2 boxes and %d seeds"
                 % (len(runs.rows), len(variants), n_seeds))
    cost = tables["speed_noise_cost.tsv"]
    if len(cost.rows) != 2 * len(variants) or not all(x > 0 for x in cost.values("cpu_per_tau")):
        e.append("speed_noise: cost table rows %d, cpu_per_tau %s"
                 % (len(cost.rows), cost.values("cpu_per_tau")))
    return e


CHECKS = {
    "speed": check_speed,
    "speed_noise": check_speed_noise,
    "fig1": check_fig1,
    "fig2": check_fig2,
    "fig5": check_fig5,
    "fig7": check_fig7,
    "fig9": check_fig9,
    "fig3": check_fig3,
    "fig4": check_fig4,
    "fig6": check_fig6,
}

# PNG files a program writes, when not just NAME.png.
PNGS = {"speed": ["speed_relax.png", "speed_relax_disordered.png", "speed_accuracy.png", "speed_scaling.png"],
        "speed_noise": ["speed_noise.png", "speed_noise_rel.png"]}

# Programs rerun by smoke.py on the same output directory (resume check).
RERUN = {"fig1", "fig3", "fig4", "fig5", "fig6", "fig7", "fig9", "speed_noise"}

# Columns that measure time, per program and file: a realization that is
# recomputed (the third run of a RERUN program) reproduces every other
# number bitwise, but not these. The second run, which loads every
# realization from disk, must reproduce them too.
VOLATILE = {
    "speed_noise": {
        "speed_noise.tsv": ["cpu_per_tau", "cpu_ratio"],
        "speed_noise_runs.tsv": ["cpu", "wall", "cpu_transient"],
        "speed_noise_cost.tsv": ["cpu_per_tau", "cpu_ratio", "wall_per_tau", "ms_per_step",
                                 "solver_share", "topology_share", "observer_share"],
    },
}


def load_tables(out):
    return {os.path.basename(p): Table(p) for p in sorted(glob.glob(os.path.join(out, "*.tsv")))}


def check_outputs(name, out, log):
    errors = []
    tables = load_tables(out)
    if not tables:
        return ["%s wrote no TSV in %s" % (name, out)]
    for t in tables.values():
        errors += check_table(t)
    for p in glob.glob(os.path.join(out, "**", "*.tmp*"), recursive=True):
        errors.append("%s: temporary file left behind: %s" % (name, p))
    if shutil.which("gnuplot"):
        for png in PNGS.get(name, [name + ".png"]):
            if not is_png(os.path.join(out, png)):
                errors.append("%s: gnuplot is installed but %s is missing or not a PNG" % (name, png))
    if errors:
        return errors
    fn = CHECKS.get(name)
    if fn:
        errors += fn(out, tables, log)
    return errors


def data_rows(out, volatile=None):
    """The data rows of every TSV in out; with volatile (a VOLATILE entry),
    the values of those columns are blanked."""
    rows = {}
    for n, t in load_tables(out).items():
        drop = set()
        for c in (volatile or {}).get(n, []):
            drop.add(t.col(c))
        rows[n] = [[("" if i in drop else v) for i, v in enumerate(r)] for r in t.rows]
    return rows


def check_rerun(name, first, second, log):
    e = []
    if "loaded from disk" not in log:
        e.append("%s: the second run did not report loading finished realizations" % name)
    if first != second:
        e.append("%s: the second run (realizations from OUT/runs) wrote different data" % name)
    return e


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    errs = check_outputs(sys.argv[1], sys.argv[2], "")
    for x in errs:
        print("FAIL: " + x)
    sys.exit(1 if errs else 0)
