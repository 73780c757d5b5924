#!/usr/bin/python3
"""Paper Fig. 1D from Python (the scene of examples/fig1.c): a noisy network
relaxed in a fixed box, then continued from the same checkpoint under the
three boundary conditions (fixed box, pure shear, simple shear with its
Lees-Edwards skew), cells coloured by their number of sides.

usage: fig1_snapshot.py [--scale smoke|quick|paper] [--seed S] [--out DIR]
Writes DIR/py_fig1.png. Scales as fig1.c: 10 x 10 cells, 10 tau (quick) or
50 tau (paper) of preparation, 2 tau per panel; smoke: 6 x 6, 0.5 + 0.5 tau.
"""
import argparse
import os
import tempfile

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

import vertex  # noqa: E402

SCALES = {"smoke": (6, 0.5, 0.5), "quick": (10, 10.0, 2.0), "paper": (10, 50.0, 2.0)}
PANELS = [("fixed box", "fixed", 0.0), ("pure shear", "pure_shear", 0.1),
          ("simple shear", "simple_shear", 0.07)]


def wrapped_polygons(net):
    """Cell polygons, each shifted by whole lattice vectors so that its
    centroid lies in the box (the picture tiles the box)."""
    lx, ly, s = net.box
    out = []
    for xy in net.polygons():
        cx, cy = xy.mean(axis=0)
        fy = np.floor(cy / ly)
        fx = np.floor((cx - s * cy / ly) / lx)
        out.append(xy - (fx * lx + fy * s, fy * ly))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scale", choices=SCALES, default="quick")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=".")
    a = ap.parse_args()
    n, t_prep, t_box = SCALES[a.scale]
    os.makedirs(a.out, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        ckpt = os.path.join(tmp, "prepared.ckpt")
        # preparation: Table I, DeltaLambda/Lambda0 = 0.5, fixed box
        with vertex.Network.hexagonal(n, n) as net, vertex.Protocol(net, seed=a.seed) as p:
            p.advance(t_prep)
            p.save(ckpt)
        fig, axes = plt.subplots(1, 3, figsize=(13, 4.8))
        cmap = plt.get_cmap("coolwarm", 6)  # 4 ... 9 sides
        for ax, (title, mode, rate) in zip(axes, PANELS):
            with vertex.Protocol.load(ckpt) as p:  # the same noise for every panel
                p.set_box(mode, rate)
                p.advance(t_box)
                net = p.network
                sides = net.cell_sides
                cells = PolyCollection(wrapped_polygons(net), array=sides, cmap=cmap,
                                       edgecolors="k", linewidths=0.6)
                cells.set_clim(3.5, 9.5)
                ax.add_collection(cells)
                lx, ly, s = net.box
                ax.plot([0, lx, lx + s, s, 0], [0, 0, ly, ly, 0], "k--", lw=1)
                ax.set_title("%s, t = %.3g tau, %d T1" % (title, p.time, p.counts.t1))
                ax.set_aspect("equal")
                ax.autoscale_view()
                ax.set_axis_off()
            net.close()  # a loaded protocol's network belongs to the caller
        fig.colorbar(cells, ax=axes, ticks=range(4, 10), label="number of sides", shrink=0.8)
        path = os.path.join(a.out, "py_fig1.png")
        fig.savefig(path, dpi=110)
    print("py_fig1: %d x %d cells, %g tau preparation, %g tau per panel; wrote %s" % (
        n, n, t_prep, t_box, path))


if __name__ == "__main__":
    main()
