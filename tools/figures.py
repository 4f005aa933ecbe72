#!/usr/bin/python3
"""Regenerates the paper's figure set (Marschall, Franklin & Teitel 2015) from run outputs.

Inputs are the output folders of `staples sweep` (each holds run folders with
summary.json, scene.toml, measurements.csv and the observables' CSVs):

  tools/figures.py --compress out/paper/compress-sweep-quick \
                   --shear out/paper/shear-sweep-quick \
                   --out docs/figures --label "QUICK: N = 256"

--compress gives Fig. 3 (p, <z> vs phi for each epsilon); --shear gives Figs. 4-8 and
10-14 (p vs strain; p, <z> vs phi; p/gamma-dot; C_y with xi; P(theta); S_m, theta_m;
G~_2, G~_4; omega-bar/gamma-dot and <f>; Delta-lambda; C~_omega with its variance).
Each figure is written as a PNG named after its content (paper figure number in the
title); --table FILE also writes the shear runs' averages and error bars as CSV. --label goes into every title so quick runs are never mistaken for the paper's.

Correlation bins that are not to be trusted (docs/physics.md, "Pair counts and bounds")
are drawn hollow and not joined to the curve: `sparse` ones (too few pairs) and those
whose normalised value C(x)/C(0) lies outside [-1, 1]; each such bin is also printed as
a warning line on stderr. --flags prints them all as CSV (run, phi, rate, file, x,
value, normalised, pairs, pair_density, sparse, out_of_range, pair_norm) and draws
nothing (bins without pairs are left out of both). Outputs written before these columns existed are read too: their
out-of-range bins are found from C_y_norm and from C_omega / C_omega(0).
Needs python3-numpy and python3-matplotlib (Agg backend, no display).
"""

import argparse
import csv
import json
import math
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    """The columns of a CSV as arrays; None, with a warning naming the file, when it is
    missing (a run without that observable): its curve is skipped."""
    if not os.path.exists(path):
        print(f"figures.py: warning: {path} is missing; skipping it", file=sys.stderr)
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = {}
    for k in rows[0].keys() if rows else []:
        vals = []
        for r in rows:
            try:
                vals.append(float(r[k]))
            except (TypeError, ValueError):
                vals.append(math.nan)
        out[k] = np.array(vals)
    return out


def read_quantities(path):
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            out[r["quantity"]] = (float(r["mean"]), float(r["error"]))
    return out


class Run:
    """One run folder: its scene as run, summary and outputs."""

    def __init__(self, folder):
        self.folder = folder
        with open(os.path.join(folder, "summary.json")) as f:
            self.summary = json.load(f)
        with open(os.path.join(folder, "scene.toml"), "rb") as f:
            text = f.read().decode()
        self.scene = tomllib.loads(text)
        stages = self.scene.get("stage", [])
        self.shear_rate = next((s["rate"] for s in stages if s.get("protocol") == "shear"), None)
        self.compress_rate = next((s["rate"] for s in stages if s.get("protocol") == "compress"), None)
        self.N = self.summary.get("N")
        self.phi = self.summary["final"]["phi"]
        self.ok = self.summary.get("status") == "ok"
        obs = os.path.join(folder, "observables.json")
        self.obs = json.load(open(obs)) if os.path.exists(obs) else {}

    def path(self, name):
        return os.path.join(self.folder, name)

    def has(self, name):
        return os.path.exists(self.path(name))


def load_runs(root):
    runs = []
    for name in sorted(os.listdir(root)):
        folder = os.path.join(root, name)
        if os.path.isdir(folder) and os.path.exists(os.path.join(folder, "summary.json")):
            run = Run(folder)
            if run.ok:
                runs.append(run)
            else:
                print(f"figures: skipping {folder}: status {run.summary.get('status')}", file=sys.stderr)
    return runs


def sci(x):
    if x is None:
        return "?"
    e = int(math.floor(math.log10(abs(x))))
    m = x / 10**e
    return f"{m:g}e{e}" if abs(m - 1) > 1e-9 else f"1e{e}"


def save(fig, out, name, label, title):
    fig.suptitle(f"{title}\n{label}", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"figures: wrote {path}")


def by_rate(runs):
    rates = sorted({r.shear_rate for r in runs}, reverse=True)
    return [(g, sorted([r for r in runs if r.shear_rate == g], key=lambda r: r.phi)) for g in rates]


def phi_colors(phis):
    cmap = plt.get_cmap("viridis")
    n = max(len(phis) - 1, 1)
    return {p: cmap(i / n) for i, p in enumerate(sorted(phis))}


def compression_figure(runs, out, label):
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    for r in sorted(runs, key=lambda r: -r.compress_rate):
        m = read_csv(r.path("measurements.csv"))
        if m is None:
            continue
        a.plot(m["phi"], m["p"], label=f"epsilon = {sci(r.compress_rate)}")
        b.plot(m["phi"], m["z"], label=f"epsilon = {sci(r.compress_rate)}")
    a.set_ylabel("p")
    a.set_ylim(0, None)
    a.legend(fontsize=8)
    ins = a.inset_axes([0.12, 0.45, 0.35, 0.4])
    for r in sorted(runs, key=lambda r: -r.compress_rate):
        m = read_csv(r.path("measurements.csv"))
        if m is None:
            continue
        ins.semilogy(m["phi"], np.maximum(m["p"], 1e-9))
    ins.set_ylim(1e-6, None)
    ins.set_title("log scale", fontsize=7)
    ins.tick_params(labelsize=6)
    b.axhline(6, color="k", ls="--", lw=0.8, label="z_iso = 6")
    b.set_ylabel("<z>")
    b.set_xlabel("phi")
    b.set_ylim(0, 10)
    b.legend(fontsize=8)
    save(fig, out, "compress_p_z.png", label, "Fig. 3: pressure and contact number in compression")


def transient_figure(runs, out, label, window):
    g, group = by_rate(runs)[0]
    colors = phi_colors([r.phi for r in group])
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for r in group:
        m = read_csv(r.path("measurements.csv"))
        if m is None:
            continue
        sel = m["strain"] > 0
        s, p = m["strain"][sel], m["p"][sel]
        k = np.floor(s / window)
        centres, means = [], []
        for kk in np.unique(k):
            centres.append((kk + 0.5) * window)
            means.append(p[k == kk].mean())
        ax.plot(centres, means, "o-", ms=3, color=colors[r.phi], label=f"phi = {r.phi:.2f}")
    ax.set_yscale("log")
    ax.set_xlabel("strain gamma")
    ax.set_ylabel(f"p (windows of {window:g})")
    ax.legend(fontsize=7, ncol=2)
    save(fig, out, "shear_p_vs_strain.png", label, f"Fig. 4: p against strain, gamma-dot = {sci(g)}")


def obs(run, key):
    v = run.obs.get(key)
    e = run.obs.get(key + "_err")
    return (math.nan if v is None else v), (math.nan if e is None else e)


# Correlation files: the value column drawn, its normalised column (computed from the
# r = 0 row when an older file lacks it) and the same-pairs normalised column.
CURVES = {"c_y.csv": ("C_y", "C_y_norm", "C_y_pair_norm"), "c_omega.csv": ("C_omega", "C_omega_norm", "C_omega_pair_norm"),
          "g2.csv": ("G", None, None), "g4.csv": ("G", None, None)}


def curve_flags(c, name):
    """Per row of a correlation file: (sparse, out_of_range, normalised) arrays; the
    r = 0 row is never flagged."""
    value, norm_key, _ = CURVES[name]
    x = c["x"] if "x" in c else c["r"]
    n = len(x)
    sparse = c["sparse"] > 0.5 if "sparse" in c else np.zeros(n, dtype=bool)
    if norm_key is None:
        normalised = np.full(n, math.nan)
    elif norm_key in c:
        normalised = c[norm_key]
    else:
        normalised = c[value] / c[value][0]
    with np.errstate(invalid="ignore"):
        out_of_range = c["out_of_range"] > 0.5 if "out_of_range" in c else np.abs(normalised) > 1 + 1e-12
    out_of_range = out_of_range & np.isfinite(normalised)
    sparse = sparse & (x > 0)
    out_of_range = out_of_range & (x > 0)
    return sparse, out_of_range, normalised


def flagged_rows(run, name):
    """The flagged bins of one correlation file, as dicts (for --flags and the warnings)."""
    if not run.has(name):
        return []
    c = read_csv(run.path(name))
    if not c:
        return []
    value, _, pair_key = CURVES[name]
    sparse, out_of_range, normalised = curve_flags(c, name)
    x = c["x"] if "x" in c else c["r"]
    rows = []
    for k in np.nonzero((sparse | out_of_range) & (c["pairs"] > 0))[0]:  # an empty bin draws nothing
        rows.append({"run": os.path.basename(run.folder), "phi": f"{run.phi:.4g}", "rate": f"{run.shear_rate:g}",
                     "file": name, "x": f"{x[k]:g}", "value": f"{c[value][k]:.4g}", "normalised": f"{normalised[k]:.4g}",
                     "pairs": f"{c['pairs'][k]:g}",
                     "pair_density": f"{c['pair_density'][k]:.3g}" if "pair_density" in c else "nan",
                     "sparse": int(sparse[k]), "out_of_range": int(out_of_range[k]),
                     "pair_norm": f"{c[pair_key][k]:.4g}" if pair_key and pair_key in c else "nan"})
    return rows


def warn_flags(run, name):
    for f in flagged_rows(run, name):
        why = " and ".join(w for w, on in (("sparse (too few pairs)", f["sparse"]),
                                           (f"normalised {f['normalised']} outside [-1, 1]", f["out_of_range"])) if on)
        print(f"figures: warning: {run.folder}: {name}: bin at {f['x']} ({f['pairs']} pairs): {why}; drawn hollow",
              file=sys.stderr)


def plot_flagged(ax, x, y, flagged, color, label):
    """The trusted bins filled and joined, the flagged ones hollow and on their own."""
    good = np.where(flagged, math.nan, y)
    ax.plot(x, good, "o-", ms=3, color=color, label=label)
    if np.any(flagged):
        ax.plot(x[flagged], y[flagged], "o", ms=4, mfc="none", color=color)


def write_flags(runs, stream):
    w = csv.DictWriter(stream, ["run", "phi", "rate", "file", "x", "value", "normalised", "pairs", "pair_density",
                                "sparse", "out_of_range", "pair_norm"], lineterminator="\n")
    w.writeheader()
    for r in sorted(runs, key=lambda r: (-r.shear_rate, r.phi)):
        for name in CURVES:
            for row in flagged_rows(r, name):
                w.writerow(row)


def shear_pz_figure(runs, out, label):
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    for g, group in by_rate(runs):
        phi = [r.phi for r in group]
        p = [obs(r, "p") for r in group]
        z = [obs(r, "z") for r in group]
        a.errorbar(phi, [v for v, _ in p], [e for _, e in p], marker="o", ms=4, capsize=2, label=f"gamma-dot = {sci(g)}")
        line = b.errorbar(phi, [v for v, _ in z], [e for _, e in z], marker="o", ms=4, capsize=2,
                          label=f"gamma-dot = {sci(g)}")
        zs = np.array([v for v, _ in z])
        for i in range(len(zs) - 1):  # where <z> crosses 6
            if (zs[i] - 6) * (zs[i + 1] - 6) <= 0 and zs[i] != zs[i + 1]:
                x = phi[i] + (6 - zs[i]) * (phi[i + 1] - phi[i]) / (zs[i + 1] - zs[i])
                for axis in (a, b):
                    axis.axvline(x, color=line[0].get_color(), ls="--", lw=0.8)
    a.set_yscale("log")
    a.set_ylabel("p")
    a.legend(fontsize=8)
    b.axhline(6, color="k", lw=0.6)
    b.set_ylabel("<z>")
    b.set_xlabel("phi")
    b.legend(fontsize=8)
    save(fig, out, "shear_p_z.png", label, "Fig. 5: steady-shear p and <z> (dashed: <z> = 6)")


def viscosity_figure(runs, out, label):
    phis = sorted({round(r.phi, 4) for r in runs})
    colors = phi_colors(phis)
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for ph in phis:
        group = sorted([r for r in runs if round(r.phi, 4) == ph], key=lambda r: r.shear_rate)
        g = [r.shear_rate for r in group]
        v = [obs(r, "p_over_rate") for r in group]
        ax.errorbar(g, [x for x, _ in v], [e for _, e in v], marker="o", ms=4, capsize=2, color=colors[ph],
                    label=f"phi = {ph:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("gamma-dot")
    ax.set_ylabel("p / gamma-dot")
    ax.legend(fontsize=7, ncol=2)
    save(fig, out, "shear_p_over_rate.png", label, "Fig. 6: pressure analogue of viscosity")


def slowest(runs):
    g = min(r.shear_rate for r in runs)
    return g, sorted([r for r in runs if r.shear_rate == g], key=lambda r: r.phi)


def cy_figure(runs, out, label):
    g, group = slowest(runs)
    colors = phi_colors([r.phi for r in group])
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for r in group:
        c = read_csv(r.path("c_y.csv"))
        if c is None:
            continue
        sparse, out_of_range, norm = curve_flags(c, "c_y.csv")
        plot_flagged(ax, c["x"], norm, sparse | out_of_range, colors[r.phi], f"phi = {r.phi:.2f}")
        warn_flags(r, "c_y.csv")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("x (along the flow)")
    ax.set_ylabel("C_y(x) / C_y(0) (hollow: flagged bins)")
    ax.legend(fontsize=7, loc="upper right")
    ins = ax.inset_axes([0.45, 0.45, 0.3, 0.3])
    for gg, grp in by_rate(runs):
        xi = [obs(r, "xi") for r in grp]
        ins.errorbar([r.phi for r in grp], [v for v, _ in xi], [e for _, e in xi], marker="o", ms=3, capsize=1,
                     label=sci(gg))
    ins.set_xlabel("phi", fontsize=7)
    ins.set_ylabel("xi", fontsize=7)
    ins.tick_params(labelsize=6)
    save(fig, out, "shear_c_y.png", label, f"Fig. 7: transverse velocity correlation, gamma-dot = {sci(g)} (inset: xi)")


def ptheta_figure(runs, out, label):
    g, group = slowest(runs)
    colors = phi_colors([r.phi for r in group])
    fig, ax = plt.subplots(figsize=(6, 4.2))
    iso = None
    for r in group:
        p = read_csv(r.path("p_theta.csv"))
        if p is None:
            continue
        ax.plot(np.degrees(p["theta"]), p["P"], "-", color=colors[r.phi], label=f"phi = {r.phi:.2f}")
        iso = p
    if iso is not None:
        ax.plot(np.degrees(iso["theta"]), iso["P_isolated"], "k-", lw=2, label="isolated staple")
    ax.set_xlabel("theta (degrees)")
    ax.set_ylabel("P(theta)")
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 45))
    ax.legend(fontsize=7, ncol=2)
    save(fig, out, "shear_p_theta.png", label, f"Fig. 8: orientation distribution, gamma-dot = {sci(g)}")


def order_figure(runs, out, label):
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    markers = ["s", "o", "D", "^", "v"]
    for k, (g, group) in enumerate(by_rate(runs)):
        phi = [r.phi for r in group]
        for m, color in ((1, "C0"), (2, "C1"), (4, "C2")):
            v = [obs(r, f"S{m}") for r in group]
            a.errorbar(phi, [x for x, _ in v], [e for _, e in v], marker=markers[k % 5], color=color, ms=4, capsize=2,
                       label=f"S_{m}, gamma-dot = {sci(g)}")
        for m, color in ((2, "C1"), (4, "C2")):
            v = [obs(r, f"theta{m}_deg") for r in group]
            b.errorbar(phi, [x for x, _ in v], [e for _, e in v], marker=markers[k % 5], color=color, ms=4, capsize=2,
                       label=f"theta_{m}, gamma-dot = {sci(g)}")
    a.set_ylabel("S_m")
    a.legend(fontsize=6, ncol=2)
    b.axhline(0, color="k", lw=0.6)
    b.set_ylabel("theta_m (degrees)")
    b.set_xlabel("phi")
    b.legend(fontsize=6, ncol=2)
    save(fig, out, "shear_order.png", label, "Fig. 10: orientational order S_m and direction theta_m")


def gm_figure(runs, out, label):
    g, group = slowest(runs)
    colors = phi_colors([r.phi for r in group])
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    for r in group:
        for axis, name in ((a, "g2.csv"), (b, "g4.csv")):
            c = read_csv(r.path(name))
            if c is None:
                continue
            sel = c["r"] > 0
            sparse, _, _ = curve_flags(c, name)
            plot_flagged(axis, c["r"][sel], c["G"][sel], sparse[sel], colors[r.phi], f"phi = {r.phi:.2f}")
            warn_flags(r, name)
    for axis, m in ((a, 2), (b, 4)):
        axis.axhline(0, color="k", lw=0.6)
        axis.set_ylabel(f"G~_{m}(r)")
        axis.set_xlim(0, 30)
    a.legend(fontsize=7, ncol=2)
    b.set_xlabel("r")
    save(fig, out, "shear_g_m.png", label, f"Fig. 11: orientational correlations, gamma-dot = {sci(g)}")


def rotation_figure(runs, out, label):
    fig, ax = plt.subplots(figsize=(6, 4.2))
    iso = None
    for k, (g, group) in enumerate(by_rate(runs)):
        phi = [r.phi for r in group]
        w = [obs(r, "omega_bar_over_rate") for r in group]
        f = [obs(r, "mean_f") for r in group]
        ax.errorbar(phi, [x for x, _ in w], [e for _, e in w], marker="o", color=f"C{k}", ms=4, capsize=2,
                    label=f"omega-bar / gamma-dot, {sci(g)}")
        ax.errorbar(phi, [x for x, _ in f], [e for _, e in f], marker="s", mfc="none", ls="--", color=f"C{k}", ms=4,
                    capsize=2, label=f"<f(theta)>, {sci(g)}")
        if group and os.path.exists(group[0].path("omega.csv")):
            iso = read_quantities(group[0].path("omega.csv"))["isolated_ratio"][0]
    if iso is not None:
        ax.axhline(iso, color="k", lw=0.8, ls=":", label=f"isolated staple {iso:.4f}")
    ax.axhline(0.5, color="gray", lw=0.6)
    ax.set_xlabel("phi")
    ax.set_ylabel("omega-bar / gamma-dot,  <f>")
    ax.legend(fontsize=7)
    save(fig, out, "shear_rotation.png", label, "Fig. 12: mean rotation and its flow part <f(theta)>")


def fabric_figure(runs, out, label):
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    for k, (g, group) in enumerate(by_rate(runs)):
        phi = [r.phi for r in group]
        d = [obs(r, "fabric_Rhat_dlambda") for r in group]
        t = [obs(r, "fabric_Rhat_angle_deg") for r in group]
        a.errorbar(phi, [x for x, _ in d], [e for _, e in d], marker="o", ms=4, capsize=2, label=f"gamma-dot = {sci(g)}")
        b.errorbar(phi, [x for x, _ in t], [e for _, e in t], marker="o", ms=4, capsize=2, label=f"gamma-dot = {sci(g)}")
    a.set_ylabel("Delta lambda (unit-arm fabric R^)")
    a.legend(fontsize=8)
    b.axhline(-30, color="k", ls=":", lw=0.8, label="paper: about -30")
    b.set_ylabel("lambda_1 eigenvector angle (deg)")
    b.set_xlabel("phi")
    b.legend(fontsize=8)
    save(fig, out, "shear_fabric.png", label, "Fig. 13: fabric anisotropy and its direction")


def comega_figure(runs, out, label):
    g, group = slowest(runs)
    colors = phi_colors([r.phi for r in group])
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for r in group:
        c = read_csv(r.path("c_omega.csv"))
        if c is None:
            continue
        sel = c["r"] > 0
        sparse, out_of_range, _ = curve_flags(c, "c_omega.csv")
        plot_flagged(ax, c["r"][sel], c["C_omega"][sel], (sparse | out_of_range)[sel], colors[r.phi],
                     f"phi = {r.phi:.2f}")
        warn_flags(r, "c_omega.csv")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlim(0, 30)
    ax.set_xlabel("r")
    ax.set_ylabel("C~_omega(r), r > 0 (hollow: flagged bins)")
    ax.legend(fontsize=7, loc="lower right", ncol=2)
    ins = ax.inset_axes([0.5, 0.55, 0.3, 0.3])
    for gg, grp in by_rate(runs):
        v = [obs(r, "c_omega_0") for r in grp]
        ins.errorbar([r.phi for r in grp], [x for x, _ in v], [e for _, e in v], marker="o", ms=3, capsize=1,
                     label=sci(gg))
    ins.set_yscale("log")
    ins.set_xlabel("phi", fontsize=7)
    ins.set_ylabel("C~_omega(0)", fontsize=7)
    ins.tick_params(labelsize=6)
    ins.legend(fontsize=5)
    save(fig, out, "shear_c_omega.png", label,
         f"Fig. 14: angular-velocity correlation, gamma-dot = {sci(g)} (inset: variance)")


TABLE_KEYS = ["p", "z", "p_over_rate", "S1", "S2", "theta2_deg", "S4", "theta4_deg", "omega_bar_over_rate",
              "mean_f", "fabric_Rhat_dlambda", "fabric_Rhat_angle_deg", "xi", "c_omega_0"]


def write_table(runs, path):
    """One row per shear run: phi, gamma-dot, the strain reached, the cost, and each
    window-averaged observable with its error bar (the numbers docs/paper.md quotes)."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["run", "N", "seed", "phi", "rate", "strain", "steps", "wall_s"]
                   + [c for k in TABLE_KEYS for c in (k, k + "_err")])
        for r in sorted(runs, key=lambda r: (-r.shear_rate, r.phi)):
            final = r.summary.get("final", {})
            row = [os.path.basename(r.folder), r.N, r.summary.get("seed"), f"{r.phi:.6g}", f"{r.shear_rate:g}",
                   f"{abs(final.get('strain', math.nan)):.6g}", r.summary.get("steps"),
                   f"{r.summary.get('wall_seconds', math.nan):.1f}"]
            for k in TABLE_KEYS:
                v, e = obs(r, k)
                row += [f"{v:.6g}", f"{e:.3g}"]
            w.writerow(row)
    print(f"figures: wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--compress", help="output folder of a compression sweep")
    ap.add_argument("--shear", help="output folder of a steady-shear sweep")
    ap.add_argument("--out", default="docs/figures", help="where the PNGs go")
    ap.add_argument("--label", default="", help="put into every title (say QUICK and the sizes)")
    ap.add_argument("--window", type=float, default=5.0, help="strain window of p(gamma) (paper: 5)")
    ap.add_argument("--table", help="with --shear: also write this CSV, one row per run of its averages and errors")
    ap.add_argument("--flags", action="store_true",
                    help="with --shear: print the flagged correlation bins as CSV on stdout and draw nothing")
    args = ap.parse_args()
    if not args.compress and not args.shear:
        ap.error("give --compress and/or --shear")
    if args.table and not args.shear:
        ap.error("--table needs --shear")
    if args.flags:
        if not args.shear:
            ap.error("--flags needs --shear")
        runs = [r for r in load_runs(args.shear) if r.shear_rate]
        if not runs:
            sys.exit(f"figures: no finished shear runs in {args.shear}")
        write_flags(runs, sys.stdout)
        return
    os.makedirs(args.out, exist_ok=True)
    if args.compress:
        runs = load_runs(args.compress)
        if not runs:
            sys.exit(f"figures: no finished runs in {args.compress}")
        label = args.label or f"N = {runs[0].N}"
        compression_figure(runs, args.out, label)
    if args.shear:
        runs = [r for r in load_runs(args.shear) if r.shear_rate]
        if not runs:
            sys.exit(f"figures: no finished shear runs in {args.shear}")
        label = args.label or f"N = {runs[0].N}"
        if args.table:
            write_table(runs, args.table)
        transient_figure(runs, args.out, label, args.window)
        shear_pz_figure(runs, args.out, label)
        viscosity_figure(runs, args.out, label)
        cy_figure(runs, args.out, label)
        ptheta_figure(runs, args.out, label)
        order_figure(runs, args.out, label)
        gm_figure(runs, args.out, label)
        rotation_figure(runs, args.out, label)
        fabric_figure(runs, args.out, label)
        comega_figure(runs, args.out, label)


if __name__ == "__main__":
    main()
