#!/usr/bin/python3
"""phi_J from compression runs, two ways, as the paper (Sec. 3, Fig. 3) takes it.

    /usr/bin/python3 tools/plot_phi_j.py RUNS_DIR [--fit 0.53,0.60] [--z-target 6] [--out DIR] [--csv FILE]

RUNS_DIR holds run folders of compressions (staples run / staples sweep outputs: each
with summary.json, scene.toml and measurements.csv with phi, p, z columns). Per run:
  phiJ_z6   the packing fraction where <z> reaches the isostatic 6 (the last upward
            crossing of 6, linearly interpolated between measurement rows); with
            --z-target Z (4 for disks) the column is phiJ_zZ and the crossing is of Z;
  phiJ_p0   the zero of a least-squares line through p(phi) over the --fit range
            (default 0.53 to 0.60, the roughly linear part above jamming).
It prints one row per run and, per (epsilon, phi0), the mean +- the standard error over
seeds; --csv writes the per-run rows; --out DIR writes DIR/phi_j.png (p and <z> against
phi with the fit lines and the two estimates).
"""
import argparse
import csv
import json
import math
import os
import sys
import tomllib
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_measurements(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in ("phi", "p", "z")}


def z_crossing(phi, z, target):
    k = None
    for i in range(1, len(z)):
        if z[i - 1] < target <= z[i]:
            k = i
    if k is None:
        return math.nan
    f = (target - z[k - 1]) / (z[k] - z[k - 1])
    return phi[k - 1] + f * (phi[k] - phi[k - 1])


def p0_extrapolation(phi, p, lo, hi):
    sel = (phi >= lo) & (phi <= hi)
    if sel.sum() < 3:
        return math.nan, (math.nan, math.nan)
    a, b = np.polyfit(phi[sel], p[sel], 1)
    return -b / a, (a, b)


def mean_se(v):
    v = [x for x in v if math.isfinite(x)]
    if not v:
        return math.nan, math.nan
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, math.nan
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, sd / math.sqrt(len(v))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs")
    ap.add_argument("--fit", default="0.53,0.60")
    ap.add_argument("--z-target", type=float, default=6.0)
    ap.add_argument("--out")
    ap.add_argument("--csv")
    args = ap.parse_args()
    lo, hi = (float(x) for x in args.fit.split(","))
    zt = args.z_target
    zkey = "phiJ_z%g" % zt
    rows = []
    for name in sorted(os.listdir(args.runs)):
        d = os.path.join(args.runs, name)
        if not os.path.exists(os.path.join(d, "summary.json")):
            continue
        summary = json.load(open(os.path.join(d, "summary.json")))
        if summary.get("status") != "ok":
            print(f"plot_phi_j: skipping {d}: {summary.get('status')}", file=sys.stderr)
            continue
        scene = tomllib.loads(open(os.path.join(d, "scene.toml"), "rb").read().decode())
        m = read_measurements(os.path.join(d, "measurements.csv"))
        rate = next(s["rate"] for s in scene["stage"] if s.get("protocol") == "compress")
        fit = p0_extrapolation(m["phi"], m["p"], lo, hi)
        rows.append({"run": name, "N": summary.get("N"), "rate": rate, "phi0": scene["system"].get("phi0", 0.2),
                     "seed": summary.get("seed"), zkey: z_crossing(m["phi"], m["z"], zt), "phiJ_p0": fit[0],
                     "slope": fit[1][0], "wall_s": summary.get("wall_seconds"), "steps": summary.get("steps"),
                     "m": m, "fit": fit[1]})
    if not rows:
        sys.exit("plot_phi_j: no finished runs in " + args.runs)
    keys = ["run", "N", "rate", "phi0", "seed", zkey, "phiJ_p0", "slope", "wall_s", "steps"]
    print("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys))
    for r in rows:
        print("| " + " | ".join(("%.4f" % r[k]) if isinstance(r[k], float) and k.startswith("phiJ") else str(r[k])
                                for k in keys) + " |")
    groups = defaultdict(list)
    for r in rows:
        groups[(r["N"], r["rate"], r["phi0"])].append(r)
    print("\n| N | epsilon | phi0 | seeds | phi_J (<z> = %g) | phi_J (p -> 0, fit %g-%g) |\n|---|---|---|---|---|---|" % (zt, lo, hi))
    for (n, rate, phi0), g in sorted(groups.items()):
        z6 = mean_se([r[zkey] for r in g])
        p0 = mean_se([r["phiJ_p0"] for r in g])
        print("| %s | %g | %g | %s | %.4f ± %.4f | %.4f ± %.4f |" % (
            n, rate, phi0, ",".join(str(r["seed"]) for r in g), z6[0], z6[1], p0[0], p0[1]))
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(keys)
            for r in rows:
                w.writerow([r[k] for k in keys])
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        fig, (a, b) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
        for r in rows:
            m = r["m"]
            lab = "eps=%g phi0=%g seed %s" % (r["rate"], r["phi0"], r["seed"])
            line, = a.plot(m["phi"], m["p"], lw=1, label=lab)
            x = np.linspace(r["phiJ_p0"], hi, 10)
            a.plot(x, r["fit"][0] * x + r["fit"][1], "--", color=line.get_color(), lw=0.8)
            b.plot(m["phi"], m["z"], lw=1, color=line.get_color())
            b.axvline(r[zkey], color=line.get_color(), lw=0.6, ls=":")
        a.set_ylabel("p")
        a.set_ylim(0, None)
        a.legend(fontsize=7)
        a.set_title("dashed: line through p over phi in [%g, %g], extrapolated to p = 0" % (lo, hi), fontsize=8)
        b.axhline(zt, color="k", ls="--", lw=0.8)
        b.set_ylabel("<z>")
        b.set_xlabel("phi")
        b.set_ylim(0, 10)
        phis = np.concatenate([r["m"]["phi"] for r in rows])
        b.set_xlim(max(phis.min(), 2 * lo - hi), hi)
        b.set_title("dotted: phi where <z> = %g" % zt, fontsize=8)
        fig.tight_layout()
        path = os.path.join(args.out, "phi_j.png")
        fig.savefig(path, dpi=110)
        print("wrote " + path, file=sys.stderr)


if __name__ == "__main__":
    main()
