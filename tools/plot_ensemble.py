#!/usr/bin/python3
"""The bias plot and table of bench_accuracy's ensemble mode (issue 17).

    /usr/bin/python3 tools/plot_ensemble.py DIR

Reads DIR/ensemble_{compress,shear}_summary.csv (those present) and writes
DIR/ensemble.png: one panel per scene, the difference of each setting's ensemble mean
from the reference's (Heun at dt = 0.01) in units of its combined standard error, one
column per observable (the legend gives each setting's force evaluations against Heun at
dt = 0.02); the grey band is |z| <= 2, the unbiased range. Filled markers
are the combined z (the verdict), hollow ones the paired z (per-seed differences, the
same seeds for every setting). It also prints a Markdown table per scene: the
reference's ensemble mean +- its standard error, and each setting's difference from it
+- the combined standard error.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

OBS = [("p", "p"), ("z", "⟨z⟩"), ("S2", "S₂"), ("theta2_deg", "θ₂ (°)"), ("omega_over_rate", "ω̄/γ̇"),
       ("energy", "energy")]
COLORS = ["tab:orange", "tab:blue", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:olive", "tab:cyan",
          "tab:pink", "tab:gray"]


def label(r):
    if r["method"] == "heun_adaptive":
        s = "heun_adaptive tol=%g" % float(r["tolerance"])
    else:
        s = "%s dt=%g" % (r["method"], float(r["dt"]))
    cap = fnum(r.get("dt_max", "0"))
    if math.isfinite(cap) and cap > 0:
        s += " dt_max=%g" % cap
    return s


def fnum(x):
    try:
        v = float(x)
    except ValueError:
        return math.nan
    return v


def fmt(x):
    if not math.isfinite(x):
        return "n/a"
    return "%.3g" % x


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "docs/accuracy"
    scenes = [s for s in ("compress", "shear") if os.path.exists(os.path.join(out, "ensemble_%s_summary.csv" % s))]
    if not scenes:
        sys.exit("plot_ensemble: no ensemble_*_summary.csv in " + out)
    fig, axes = plt.subplots(1, len(scenes), figsize=(6.5 * len(scenes), 6.4), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        with open(os.path.join(out, "ensemble_%s_summary.csv" % scene)) as f:
            rows = list(csv.DictReader(f))
        ref = rows[0]
        others = rows[1:]
        obs = [(k, name) for k, name in OBS if math.isfinite(fnum(ref[k + "_mean"]))]
        x = range(len(obs))
        ax.axhspan(-2, 2, color="0.88", zorder=0)
        ax.axhline(0, color="0.5", lw=0.8)
        width = 0.8 / max(len(others), 1)
        for i, r in enumerate(others):
            off = -0.4 + width * (i + 0.5)
            z = [fnum(r[k + "_z"]) for k, _ in obs]
            zp = [fnum(r[k + "_z_paired"]) for k, _ in obs]
            c = COLORS[i % len(COLORS)]
            verdict = "unbiased" if r["unbiased"] == "yes" else "biased"
            ax.plot([j + off for j in x], z, "o", color=c,
                    label="%s: %s, %.2f× fewer evaluations" % (label(r), verdict,
                                                                  fnum(r["evaluations_ratio_vs_heun_0.02"])))
            ax.plot([j + off for j in x], zp, "o", mfc="none", color=c, ms=5)
        ax.set_xticks(list(x))
        ax.set_xticklabels([name for _, name in obs])
        ax.set_ylabel("(mean − mean_ref) / standard error")
        m = int(float(ref["starts"]))
        ax.set_title("%s: %d starts per setting, reference heun dt=0.01" % (scene, m), fontsize=10)
        lim = max([2.5] + [abs(fnum(r[k + "_z"])) * 1.15 for r in others for k, _ in obs
                           if math.isfinite(fnum(r[k + "_z"]))])
        ax.set_ylim(-lim, lim)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=1)
        # The table.
        print("\n**%s** (%d starts per setting; the reference row is its ensemble mean ± standard error, "
              "the others the difference from it ± the combined standard error)\n" % (scene, m))
        print("| setting | speed-up vs heun 0.02 (wall) | evaluations vs heun 0.02 | "
              + " | ".join(name for _, name in obs) + " | unbiased |")
        print("|---|---|---|" + "---|" * len(obs) + "---|")
        cells = []
        for k, _ in obs:
            mean, sd = fnum(ref[k + "_mean"]), fnum(ref[k + "_sd"])
            cells.append("%s ± %s" % (fmt(mean), fmt(sd / math.sqrt(m))))
        print("| %s (reference) | %.2f× | %.2f× | %s | — |" % (
            label(ref), fnum(ref["wall_speedup_vs_heun_0.02"]), fnum(ref["evaluations_ratio_vs_heun_0.02"]),
            " | ".join(cells)))
        for r in others:
            cells = []
            for k, _ in obs:
                cells.append("%+.2g ± %.2g (%+.1fσ)" % (fnum(r[k + "_diff"]), fnum(r[k + "_se"]), fnum(r[k + "_z"])))
            print("| %s | %.2f× | %.2f× | %s | %s |" % (
                label(r), fnum(r["wall_speedup_vs_heun_0.02"]), fnum(r["evaluations_ratio_vs_heun_0.02"]),
                " | ".join(cells), r["unbiased"]))
    fig.suptitle("bench_accuracy --ensemble: bias of each setting in standard errors\n"
                 "(filled: combined z, the verdict; hollow: paired z; grey: |z| ≤ 2)", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out, "ensemble.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    print("\nwrote " + path, file=sys.stderr)


if __name__ == "__main__":
    main()
