#!/usr/bin/python3
"""Work-precision plots from bench_accuracy's CSV (issue 6).

    /usr/bin/python3 tools/plot_accuracy.py docs/accuracy [accuracy.csv]

One PNG per scene, DIR/<scene>.png (or <scene>_quick.png for accuracy_quick.csv):
left, the trajectory error (max over staples of |r - r_ref|) at the scene's horizon;
right, the error in the pressure at the end; both against wall time, log-log, one line
per method (fixed-step points labelled with dt, adaptive points with the tolerance).
Unstable runs are left out.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"euler": ("tab:blue", "o"), "heun": ("tab:orange", "s"), "rk4": ("tab:green", "^"),
         "heun_adaptive": ("tab:red", "D")}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "docs/accuracy"
    name = sys.argv[2] if len(sys.argv) > 2 else "accuracy.csv"
    suffix = "_quick" if "quick" in name else ""
    rows = list(csv.DictReader(open(os.path.join(out, name))))
    scenes = []
    for r in rows:
        if r["scene"] not in scenes:
            scenes.append(r["scene"])
    for scene in scenes:
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
        panels = [("traj_dr", "trajectory error max |r - r_ref| (D)"), ("err_p", "|p - p_ref| at the end")]
        for ax, (key, title) in zip(axes, panels):
            for method, (colour, marker) in STYLE.items():
                pts = []
                for r in rows:
                    if r["scene"] != scene or r["method"] != method or r["status"] != "ok":
                        continue
                    err, wall = float(r[key]), float(r["wall_s"])
                    lab = r["tolerance"] if method == "heun_adaptive" else r["dt"]
                    pts.append((wall, max(err, 1e-16), lab))
                if not pts:
                    continue
                pts.sort()
                ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker=marker, color=colour, label=method)
                for w, e, lab in pts:
                    ax.annotate(lab, (w, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
            ref = [r for r in rows if r["scene"] == scene and r["method"] == "reference_rk4"]
            if ref:
                ax.axvline(float(ref[0]["wall_s"]), color="grey", ls=":", lw=1, label="reference (rk4)")
            heun = [r for r in rows if r["scene"] == scene and r["method"] == "heun" and
                    math.isclose(float(r["dt"]), 0.02) and r["status"] == "ok"]
            if heun:
                ax.axhline(max(float(heun[0][key]), 1e-16), color="tab:orange", ls="--", lw=0.8,
                           label="heun dt=0.02 (paper)")
            ax.set_xlabel("wall time of the whole scene (s)")
            ax.set_ylabel(title)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        fig.suptitle(f"work-precision, scene '{scene}' (N = 256){' --quick' if suffix else ''}")
        fig.tight_layout()
        path = os.path.join(out, f"{scene}{suffix}.png")
        fig.savefig(path, dpi=110)
        print("wrote", path)


if __name__ == "__main__":
    main()
