#!/usr/bin/python3
"""Paper Fig. 4 from Python (the analysis of examples/fig4.c): pure-shear
ensembles at V~xx = 0.05 and 0.2, the linear continuum model (sigma~ =
mu_s q, r = k1 q) fitted to the 0.05 ensemble means of Q_xx (dual
triangulation) and Sigma~_xx, and its prediction at 0.2. Paper: mu_s = 0.47,
k1 = 0.40; the prediction at 0.2 overestimates Q.

usage: fig4_linear_fit.py [--scale smoke|quick|paper] [--threads T] [--out DIR]
Writes DIR/py_fig4.png. Scales as examples/support/pureshear.c (quick: 12
runs per rate of 6 x 24 cells, 30 tau preparation, 6 tau shear, 6 tau
relaxation).
The runs use Python threads: the protocol steps release the GIL.
"""
import argparse
import concurrent.futures
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vertex  # noqa: E402

SCALES = {"smoke": (4, 8, 1.0, 1.0, 0.5, 2), "quick": (6, 24, 30.0, 6.0, 6.0, 12),
          "paper": (10, 40, 50.0, 6.0, 6.0, 100)}  # nx, ny, prepare, shear, relax, runs
DT_SAMPLE = 0.1


def run(seed, rate, nx, ny, prepare, shear, relax):
    """One realization: (Q_xx, Q_xy, Sigma~_xx) every 0.1 tau from the shear onset."""
    with vertex.Network.hexagonal(nx, ny) as net, vertex.Protocol(net, seed=seed) as p:
        p.advance(prepare)  # fixed box, DeltaLambda = 0.5 Lambda0 (Table I)
        with vertex.Analyser(net, "dual") as an:
            p.attach(an)
            rows = []
            for k in range(int(round((shear + relax) / DT_SAMPLE)) + 1):
                if k:
                    p.set_box("pure_shear" if k * DT_SAMPLE <= shear + 1e-9 else "fixed", rate)
                    p.advance(DT_SAMPLE)
                q = an.cumulative().mean_elongation
                rows.append((q.xx, q.xy, net.shear_stress().xx))
    return np.array(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scale", choices=SCALES, default="quick")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default=".")
    a = ap.parse_args()
    nx, ny, prepare, shear, relax, n = SCALES[a.scale]
    data = {}
    with concurrent.futures.ThreadPoolExecutor(a.threads) as pool:
        for rate in (0.05, 0.2):
            seeds = [1 + i + 1000003 * round(1e4 * rate) for i in range(n)]
            runs = list(pool.map(lambda s: run(s, rate, nx, ny, prepare, shear, relax), seeds))
            data[rate] = (np.mean(runs, axis=0), np.std(runs, axis=0, ddof=1) / np.sqrt(n))
    t = DT_SAMPLE * np.arange(data[0.05][0].shape[0])
    sched = {r: vertex.Schedule("pure_shear", r, t_on=0.0, t_off=shear) for r in data}
    mean, se = data[0.05]
    weights = n >= 3  # with fewer runs the standard errors are too noisy to weight by
    series = vertex.Series(t[1:], q_xx=mean[1:, 0], stress_xx=mean[1:, 2], schedule=sched[0.05],
                           q_xx_sigma=se[1:, 0] if weights else None,
                           stress_xx_sigma=se[1:, 2] if weights else None, q0=mean[0, :2])
    fit = vertex.fit_series(vertex.ContinuumModel("linear"), series)  # mu_s and k1 free
    print("py_fig4: %d runs per rate of %d x %d cells; linear fit at V~xx = 0.05: %s "
          "(paper: mu_s = 0.47, k1 = 0.40)" % (n, nx, ny, ", ".join(
              "%s = %.4f +- %.4f" % (k, v, fit.std_errors[k]) for k, v in fit.values.items())))
    fig, (ax_q, ax_s) = plt.subplots(1, 2, figsize=(11, 4.2))
    for rate, color in ((0.05, "C0"), (0.2, "C3")):
        mean, se = data[rate]
        model = fit.model.integrate(sched[rate], t, q0=mean[0, :2])
        ax_q.errorbar(t, mean[:, 0], se[:, 0], fmt=".", color=color, ms=3,
                      label="V~xx = %g" % rate)
        ax_q.plot(t, model[:, 0], "-", color=color, label="linear model" + (
            " (fit)" if rate == 0.05 else " (prediction)"))
        ax_s.errorbar(t, mean[:, 2], se[:, 2], fmt=".", color=color, ms=3)
        ax_s.plot(t, fit.model.mu_s * model[:, 0], "-", color=color)
        print("  V~xx = %g: Q_xx at the end of the shear %.4f (data) %.4f (model)" % (
            rate, mean[int(round(shear / DT_SAMPLE)), 0], model[int(round(shear / DT_SAMPLE)), 0]))
    ax_q.set(xlabel="t [tau]", ylabel="Q_xx (dual triangulation)")
    ax_s.set(xlabel="t [tau]", ylabel="Sigma~_xx [K A0]")
    ax_q.legend(fontsize=8)
    fig.suptitle("linear model: mu_s = %.3f, k1 = %.3f (fitted at V~xx = 0.05)" % (
        fit.model.mu_s, fit.model.k1))
    os.makedirs(a.out, exist_ok=True)
    fig.savefig(os.path.join(a.out, "py_fig4.png"), dpi=110)
    print("  wrote %s" % os.path.join(a.out, "py_fig4.png"))


if __name__ == "__main__":
    main()
