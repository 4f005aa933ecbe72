#!/usr/bin/python3
"""Step sizes heun_adaptive chose over a run, from the `dt` column of measurements.csv.

    /usr/bin/python3 tools/plot_steps.py OUT.png RUN_DIR ...

Each RUN_DIR is a `staples run` output directory whose measurements.csv has the columns
t, phi, strain, dt and evaluations (bench/scenes/steps-*.toml write them). Runs that
compress are drawn against phi, runs that shear against the strain; the label is the
tolerance from the run's scene.toml. Left: the step; right: force evaluations so far.
"""
import csv
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def tolerance(run):
    text = open(os.path.join(run, "scene.toml")).read()
    m = re.search(r"^tolerance\s*=\s*([0-9.eE+-]+)", text, re.M)
    return m.group(1) if m else "?"


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: plot_steps.py OUT.png RUN_DIR ...")
    out, runs = sys.argv[1], sys.argv[2:]
    kinds = {}
    for run in runs:
        rows = list(csv.DictReader(open(os.path.join(run, "measurements.csv"))))
        if not rows or "dt" not in rows[0]:
            sys.exit(f"{run}/measurements.csv: no dt column")
        phi = [float(r["phi"]) for r in rows]
        kind = "compress" if phi[-1] > phi[0] + 1e-9 else "shear"
        kinds.setdefault(kind, []).append((tolerance(run), rows))
    fig, axes = plt.subplots(len(kinds), 2, figsize=(11, 3.8 * len(kinds)), squeeze=False)
    for row, (kind, series) in enumerate(sorted(kinds.items())):
        x_key, x_label = ("phi", "φ") if kind == "compress" else ("strain", "strain γ")
        for tol, rows in sorted(series, key=lambda s: float(s[0]) if s[0] != "?" else 0):
            x = [float(r[x_key]) for r in rows]
            axes[row][0].semilogy(x, [float(r["dt"]) for r in rows], label=f"tol {float(tol):g}")
            axes[row][1].plot(x, [float(r["evaluations"]) for r in rows], label=f"tol {float(tol):g}")
        axes[row][0].axhline(0.02, color="k", ls="--", lw=0.8, label="heun dt = 0.02")
        rows = series[0][1]
        axes[row][1].plot([float(r[x_key]) for r in rows], [100.0 * float(r["t"]) for r in rows], "k--", lw=0.8,
                          label="heun dt = 0.02 (100 per unit time)")
        axes[row][0].set_ylabel("step dt")
        axes[row][1].set_ylabel("force evaluations so far")
        for ax in axes[row]:
            ax.set_xlabel(x_label)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        axes[row][0].set_title(f"heun_adaptive, {kind} (N = 256)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print("wrote", out)


if __name__ == "__main__":
    main()
