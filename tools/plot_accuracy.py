#!/usr/bin/python3
"""Work-precision plots and the adaptive speed-up table from bench_accuracy's CSVs (issue 6).

    /usr/bin/python3 tools/plot_accuracy.py DIR [CSV ...]   (default CSV: DIR/accuracy.csv)

Rows of all the CSVs given are merged (for example a full run and a multi-seed run of
the adaptive settings). For every scene it writes DIR/<scene>[_quick].png with three
panels against wall time, log-log, one line per method (fixed steps labelled with dt,
adaptive points with the tolerance):
  1. the trajectory error max |r - r_ref| at the scene's short horizon;
  2. |p - p_ref| at the end of the scene;
  3. |<p> - <p>_ref|, the pressure averaged over the scene's measurement window.
Lines are the sweep on the first start (seed 11); with several seeds the hollow
markers are the means over all starts of the settings that ran on every start. The grey band is the noise floor: the reference run again from a start moved by
1e-9, whose difference from the reference no integrator can be judged below.

It also prints, per scene (means over every start), a Markdown table of every heun_adaptive tolerance against
heun at dt = 0.02 (the paper's integrator): the wall-time and force-evaluation ratios and
each observable error relative to heun's (below 1: adaptive is more accurate).
Unstable runs are left out.
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"euler": ("tab:blue", "o"), "heun": ("tab:orange", "s"), "rk4": ("tab:green", "^"),
         "heun_adaptive": ("tab:red", "D")}
ERRORS = ["err_p", "err_z", "err_energy", "err_p_mean", "err_z_mean", "err_energy_mean"]


def setting(r):
    return (r["method"], float(r["tolerance"]) if r["method"] == "heun_adaptive" else float(r["dt"]))


def cap(r):
    return float(r.get("dt_max") or 0.0)


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def aggregate(rows):
    """Mean over seeds of wall, evaluations and every error, per (scene, method, dt or tol).

    A setting counts only where it ran on every seed its scene's reference ran on."""
    seeds = defaultdict(set)
    for r in rows:
        if r["method"] == "reference_rk4":
            seeds[r["scene"]].add(r.get("seed", "11"))
    groups = defaultdict(list)
    for r in rows:
        # Runs with a dt_max cap are left to capped_table.
        if r["status"].strip('"') == "ok" and cap(r) == 0.0:
            groups[(r["scene"],) + setting(r)].append(r)
    out = {}
    for key, rs in groups.items():
        if {r.get("seed", "11") for r in rs} != seeds[key[0]]:
            continue
        agg = {"wall": mean([float(r["wall_s"]) for r in rs]),
               "evals": mean([float(r["force_evaluations"]) for r in rs]),
               "traj_dr": mean([float(r["traj_dr"]) for r in rs]), "seeds": len(rs),
               "dt_mean": rs[0].get("stage_dt_mean", "")}
        for e in ERRORS:
            agg[e] = mean([float(r[e]) for r in rs])
        out[key] = agg
    return out


def plot(out_dir, suffix, scene, agg, multi):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    panels = [("traj_dr", "trajectory error max |r - r_ref| (D)"), ("err_p", "|p - p_ref| at the end"),
              ("err_p_mean", "|<p> - <p>_ref| over the window")]
    floor = agg.get((scene, "floor", next((k[2] for k in agg if k[0] == scene and k[1] == "floor"), 0.0)))
    nseeds = max((a["seeds"] for k, a in multi.items() if k[0] == scene), default=1)
    for ax, (key, title) in zip(axes, panels):
        for method, (colour, marker) in STYLE.items():
            pts = sorted((a["wall"], max(a[key], 1e-16), k[2]) for k, a in agg.items()
                         if k[0] == scene and k[1] == method and math.isfinite(a[key]))
            if not pts:
                continue
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker=marker, color=colour, label=method)
            for w, e, lab in pts:
                ax.annotate(f"{lab:g}", (w, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
        if nseeds > 1:
            for method in ("heun", "heun_adaptive"):
                colour, marker = STYLE[method]
                pts = sorted((a["wall"], max(a[key], 1e-16), k[2]) for k, a in multi.items()
                             if k[0] == scene and k[1] == method and math.isfinite(a[key]))
                if pts:
                    ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker=marker, color=colour, ls=":",
                              mfc="none", ms=9, label=f"{method}, mean of {nseeds} seeds")
        ref = agg.get((scene, "reference_rk4", next((k[2] for k in agg if k[0] == scene and k[1] == "reference_rk4"), 0)))
        if ref:
            ax.axvline(ref["wall"], color="grey", ls=":", lw=1, label="reference (rk4)")
        heun = agg.get((scene, "heun", 0.02))
        if heun and math.isfinite(heun[key]):
            ax.axhline(max(heun[key], 1e-16), color="tab:orange", ls="--", lw=0.8, label="heun dt=0.02 (paper)")
        if floor and key != "traj_dr" and math.isfinite(floor[key]):
            ax.axhspan(1e-16, max(floor[key], 1e-16), color="grey", alpha=0.15, label="noise floor (1e-9 start)")
        ax.set_xlabel("wall time of the whole scene (s)")
        ax.set_ylabel(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        lo = [a[key] for k, a in agg.items() if k[0] == scene and k[1] not in ("floor", "reference_rk4")
              and math.isfinite(a[key]) and a[key] > 0]
        if lo:
            ax.set_ylim(bottom=min(lo) / 3)
    seeds = f"; hollow: mean over {nseeds} starts" if nseeds > 1 else ""
    fig.suptitle(f"work-precision, scene '{scene}' (N = 256{seeds}){' --quick' if suffix else ''}")
    fig.tight_layout()
    path = os.path.join(out_dir, f"{scene}{suffix}.png")
    fig.savefig(path, dpi=100)
    print("wrote", path)


def table(scene, agg):
    heun = agg.get((scene, "heun", 0.02))
    rows = sorted((k[2], a) for k, a in agg.items() if k[0] == scene and k[1] == "heun_adaptive")
    if not heun or not rows:
        return
    print(f"\n### {scene} ({heun['seeds']} seed{'s' if heun['seeds'] > 1 else ''}): heun_adaptive against heun dt = 0.02\n")
    print("| tolerance | speed-up (wall) | fewer evaluations | p end | z end | e end | p window | z window | e window |"
          " mean dt per stage |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    print(f"| heun 0.02 | {heun['wall']:.3g} s | {heun['evals']:.3g} evaluations | "
          + " | ".join(f"{heun[e]:.2g}" for e in ERRORS) + " | 0.02 |")
    for tol, a in rows:
        ratios = []
        for e in ERRORS:
            r = a[e] / heun[e] if heun[e] > 0 else float("inf")
            ratios.append(f"{r:.2f}×")
        dts = "; ".join(f"{float(x):.3g}" for x in str(a["dt_mean"]).split(";") if x)
        print(f"| {tol:g} | {heun['wall'] / a['wall']:.2f}× | {heun['evals'] / a['evals']:.2f}× | "
              + " | ".join(ratios) + f" | {dts} |")


def capped_table(scene, rows):
    """heun_adaptive with a dt_max cap, per (tolerance, cap), against heun dt = 0.02 on the
    same starts (means over the starts where both ran)."""
    capped = defaultdict(dict)
    heun = {}
    for r in rows:
        if r["scene"] != scene or r["status"].strip('"') != "ok":
            continue
        if r["method"] == "heun" and math.isclose(float(r["dt"]), 0.02):
            heun[r.get("seed", "11")] = r
        elif r["method"] == "heun_adaptive" and cap(r) > 0:
            capped[(float(r["tolerance"]), cap(r))][r.get("seed", "11")] = r
    if not capped:
        return
    print(f"\n### {scene}: heun_adaptive with a dt_max cap against heun dt = 0.02\n")
    print("| tolerance | dt_max | starts | speed-up (wall) | p end | z end | e end | p window | z window | e window |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for (tol, c), by_seed in sorted(capped.items()):
        seeds = sorted(set(by_seed) & set(heun))
        if not seeds:
            continue
        def m(rs, key):
            return mean([float(x[key]) for x in rs])
        a = [by_seed[k] for k in seeds]
        h = [heun[k] for k in seeds]
        ratios = " | ".join(f"{m(a, e) / m(h, e):.2f}×" if m(h, e) > 0 else "inf" for e in ERRORS)
        print(f"| {tol:g} | {c:g} | {len(seeds)} | {m(h, 'wall_s') / m(a, 'wall_s'):.2f}× | {ratios} |")


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "docs/accuracy"
    names = sys.argv[2:] or ["accuracy.csv"]
    suffix = "_quick" if "quick" in names[0] else ""
    rows = []
    for name in names:
        rows += list(csv.DictReader(open(name if os.path.exists(name) else os.path.join(out, name))))
    # The sweep over every setting ran on the first start (seed 11); the multi-seed
    # means use the settings that ran on every start.
    first = aggregate([r for r in rows if r.get("seed", "11") == "11"])
    agg = aggregate(rows)
    scenes = []
    for r in rows:
        if r["scene"] not in scenes:
            scenes.append(r["scene"])
    for scene in scenes:
        plot(out, suffix, scene, first, agg)
    for scene in scenes:
        table(scene, agg)
        capped_table(scene, rows)


if __name__ == "__main__":
    main()
