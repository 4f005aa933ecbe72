#!/usr/bin/python3
"""The transient, steady averages and cross-checks of shear runs, from each run's own files.

    tools/shear_analysis.py RUN [RUN ...]          # each RUN: a run folder (staples run --out)
    tools/shear_analysis.py --sweep DIR --table T.csv --plots FIGDIR

For each run folder (measurements.csv, scene.toml, final.xyz; samples.csv and
observables.json with [observables]; trajectory.xyz with [output] trajectory_every) it
writes RUN/shear_analysis.json and RUN/shear_analysis_blocks.csv (or under --out DIR/<run>):

* the transient: for each series (p and <z> from measurements.csv over the whole shear;
  p, <z>, S2 and the fabric angle from samples.csv and the trajectory), the end of the
  transient by MSER (White 1997, "marginal standard error rule") on batch means, a batch
  being max(5, the series' correlation length) samples; the run's transient end is the
  latest of them. A truncation at the MSER search limit (half the series) means the series
  has not settled: `steady` is then false.
* averages after the transient with block errors: blocks of at least twice the
  integrated autocorrelation length g = 1 + 2 sum_t rho(t) (Sokal's automatic window,
  c = 5), with the number of blocks and `reliable` = at least --min-blocks (5) blocks.
* the overlap distribution: fractions of contacts with overlap > 0.1, 0.3, 0.5 D and the
  largest, from `staples eval` on each trajectory frame after the transient (else on
  final.xyz), and from the opt-in overlap_gt_* columns of measurements.csv when present.
* the cross-checks (docs/physics.md, "Cross-checks of the shear observables"): omega-bar
  from the unwrapped change of theta across the frames against the sampled theta-dot
  (and against the steps' rates, observables_omega_bar_step_over_rate, where the run has them);
  the collision part omega-bar/gamma-dot - <f> from theta-dot and <f> against
  L^2 (Pxy - Pyx) / (N I gamma-dot) from the stress; R-hat's lambda1 angle with its shape
  part and the rest.

--table FILE writes one CSV row per run; --plots DIR draws the observables against
gamma-dot (one line per phi) with the paper's values beside them (omega-bar/gamma-dot
plateau 1/2, lambda1 angle -30 degrees, <z> = 6 at phi = 0.555). Needs numpy (and
matplotlib for --plots); `staples eval` from --staples, $STAPLES_BIN or PATH.
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tomllib

import numpy as np

PAPER = {"omega_over_rate": 0.5, "fabric_angle_deg": -30.0, "z6_phi": 0.555}
OVERLAPS = ("0.1", "0.3", "0.5")


# ---------------------------------------------------------------- statistics

def integrated_autocorrelation(x, c=5.0):
    """g = 1 + 2 sum_{t>=1} rho(t): the samples per independent sample, so that the
    variance of the mean is g var / n. The sum stops at the first window M >= c g(M) / 2
    (Sokal's automatic windowing). Returns (g, M); g = 1 for fewer than 4 samples."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n < 4:
        return 1.0, 0
    d = x - x.mean()
    var = np.dot(d, d) / n
    if var <= 0:
        return 1.0, 0
    size = 1 << (2 * n - 1).bit_length()
    f = np.fft.rfft(d, size)
    acf = np.fft.irfft(f * np.conj(f), size)[:n] / (n * var)
    g = 1.0
    for m in range(1, n):
        g += 2 * acf[m]
        if m >= c * g / 2:
            return max(g, 1.0), m
    return max(g, 1.0), n - 1


def block_average(x, block):
    """Mean, standard error from the means of whole blocks of `block` samples, and the
    number of blocks (NaN error below 2)."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    block = max(1, int(block))
    nb = len(x) // block
    mean = float(x.mean()) if len(x) else math.nan
    if nb < 2:
        return mean, math.nan, nb
    means = x[: nb * block].reshape(nb, block).mean(axis=1)
    return mean, float(means.std(ddof=1) / math.sqrt(nb)), nb


def blocked(x, spacing=1.0, min_blocks=5):
    """Mean and error of a correlated series: blocks of ceil(2 g) samples (twice the
    integrated correlation length). `spacing`: strain between samples, for the reported
    correlation strain g * spacing."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    g, _ = integrated_autocorrelation(x)
    block = int(math.ceil(2 * g))
    mean, err, nb = block_average(x, block)
    var = float(x.var()) if len(x) else math.nan
    return {"mean": mean, "err": err, "blocks": nb, "block": block, "samples": int(len(x)),
            "g": g, "corr_strain": g * spacing, "err_from_g": math.sqrt(g * var / len(x)) if len(x) else math.nan,
            "reliable": bool(nb >= min_blocks)}


def blocked_ratio_of_means(num, den, block):
    """sum(num)/sum(den) with the error from per-block ratios."""
    num, den = np.asarray(num, float), np.asarray(den, float)
    ok = np.isfinite(num) & np.isfinite(den)
    num, den = num[ok], den[ok]
    block = max(1, int(block))
    nb = len(num) // block
    value = float(num.sum() / den.sum()) if len(num) and den.sum() != 0 else math.nan
    if nb < 2:
        return value, math.nan, nb
    r = num[: nb * block].reshape(nb, block).sum(1) / den[: nb * block].reshape(nb, block).sum(1)
    return value, float(r.std(ddof=1) / math.sqrt(nb)), nb


def mser(x, batch=5):
    """MSER-m truncation (White 1997; the 'marginal standard error rule'): with batch
    means Y_1..Y_k of `batch` samples, the number of batches d in [0, k/2] that minimises
    sum_{j>d} (Y_j - mean_{j>d} Y)^2 / (k - d)^2. Returns (samples cut = d * batch,
    at_limit): at_limit when the minimum is at the search limit (the series has not
    settled within half its length)."""
    x = np.asarray(x, dtype=float)
    batch = max(1, int(batch))
    k = len(x) // batch
    if k < 4:
        return 0, k > 0
    y = x[: k * batch].reshape(k, batch).mean(axis=1)
    # Suffix sums: for each d the mean and the sum of squares of y[d:].
    rs = np.cumsum(y[::-1])[::-1]
    rs2 = np.cumsum((y * y)[::-1])[::-1]
    cnt = np.arange(k, 0, -1, dtype=float)
    ss = rs2 - rs * rs / cnt
    limit = k // 2
    stat = ss[: limit + 1] / cnt[: limit + 1] ** 2
    d = int(np.argmin(stat))
    return d * batch, d >= limit


def transient(strain, x):
    """The transient of one series: MSER on batches of max(5, g of the series' second
    half) samples. Returns a dict with the end strain and whether it settled."""
    strain, x = np.asarray(strain, float), np.asarray(x, float)
    ok = np.isfinite(x) & np.isfinite(strain)
    strain, x = strain[ok], x[ok]
    if len(x) < 8:
        return {"end_strain": math.nan, "settled": False, "samples": int(len(x)), "batch": 0}
    g, _ = integrated_autocorrelation(x[len(x) // 2:])
    batch = max(5, int(math.ceil(g)))
    if len(x) // batch < 8:
        batch = max(1, len(x) // 8)
    cut, at_limit = mser(x, batch)
    return {"end_strain": float(strain[min(cut, len(x) - 1)]), "settled": not at_limit,
            "samples": int(len(x)), "batch": batch, "cut": int(cut)}


def unwrapped_omega(times, mean_theta, block=1):
    """omega from the unwrapped angles: the change of the mean angle between successive
    frames over the time between them, summed (it telescopes to
    (theta(t_end) - theta(t_start)) / (t_end - t_start)); error from blocks of `block`
    intervals. The angles are the staples' unwrapped theta as the engine writes them."""
    t, th = np.asarray(times, float), np.asarray(mean_theta, float)
    if len(t) < 2:
        return math.nan, math.nan, 0
    return blocked_ratio_of_means(np.diff(th), np.diff(t), block)


def circular_mean_deg(angles_deg, period=180.0):
    """Mean of axial angles (period 180 degrees) and its block-free standard error."""
    a = np.radians(np.asarray(angles_deg, float)) * (360.0 / period)
    a = a[np.isfinite(a)]
    if not len(a):
        return math.nan
    return math.degrees(math.atan2(np.sin(a).mean(), np.cos(a).mean())) * period / 360.0


def unwrap_axial_deg(angles_deg, centre):
    """Axial angles moved by multiples of 180 degrees next to `centre` (for block errors)."""
    a = np.asarray(angles_deg, float)
    return centre + (a - centre + 90.0) % 180.0 - 90.0


# ---------------------------------------------------------------- reading a run

def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = {}
    for k in (rows[0].keys() if rows else []):
        vals = []
        for r in rows:
            try:
                vals.append(float(r[k]))
            except (TypeError, ValueError):
                vals.append(math.nan)
        out[k] = np.array(vals)
    return out


def find_staples(given=None):
    for cand in (given, os.environ.get("STAPLES_BIN"), shutil.which("staples"),
                 os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "staples")):
        if cand and os.path.isfile(cand) and os.access(cand, os.X_OK):
            return cand
    return None


def eval_frames(staples, path):
    """`staples eval --all-frames --scalars` of a state or trajectory file: one dict a frame."""
    r = subprocess.run([staples, "eval", path, "--all-frames", "--scalars"], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("staples eval %s failed: %s" % (path, r.stderr.strip()))
    return [json.loads(line) for line in r.stdout.splitlines() if line.strip()]


class RunFolder:
    def __init__(self, folder):
        self.folder = folder
        with open(os.path.join(folder, "scene.toml"), "rb") as f:
            self.scene = tomllib.loads(f.read().decode())
        stages = self.scene.get("stage", [])
        self.rate = next((abs(s["rate"]) for s in stages if s.get("protocol") == "shear"), None)
        self.m = read_csv(self.path("measurements.csv")) if self.has("measurements.csv") else {}
        self.s = read_csv(self.path("samples.csv")) if self.has("samples.csv") else {}
        self.obs = json.load(open(self.path("observables.json"))) if self.has("observables.json") else {}

    def path(self, name):
        return os.path.join(self.folder, name)

    def has(self, name):
        return os.path.exists(self.path(name))


def spacing_of(strain):
    """The median strain between successive samples (NaN for fewer than two)."""
    return float(np.median(np.diff(strain))) if len(strain) > 1 else math.nan


def shear_rows(table):
    """Rows of a measurements/samples table from the shear (|strain| > 0), with |strain|."""
    if "strain" not in table:
        return None, np.array([], bool)
    strain = np.abs(table["strain"])
    return strain, strain > 0


# ---------------------------------------------------------------- one run

def analyse(folder, staples=None, min_blocks=5):
    run = RunFolder(folder)
    out = {"run": os.path.basename(os.path.normpath(folder)), "folder": folder, "rate": run.rate}
    rate = run.rate or math.nan
    series = {}  # name -> (strain, values, source)
    m_strain, m_shear = shear_rows(run.m)
    if m_strain is not None:
        for k in ("p", "z"):
            if k in run.m:
                series[k + "_measurements"] = (m_strain[m_shear], run.m[k][m_shear], "measurements.csv")
        if "phi" in run.m and m_shear.any():
            out["phi"] = float(run.m["phi"][m_shear][-1])
        out["strain_end"] = float(m_strain[m_shear][-1]) if m_shear.any() else math.nan
    s_strain, s_shear = shear_rows(run.s)
    if s_strain is not None and s_shear.any():
        for k in ("p", "z", "S2"):
            if k in run.s:
                series[k + "_samples"] = (s_strain[s_shear], run.s[k][s_shear], "samples.csv")
        out.setdefault("phi", float(run.s["phi"][s_shear][-1]))

    # The trajectory's frames through staples eval (overlaps, fabric, angles, stress).
    frames = []
    staples = find_staples(staples)
    if staples and run.has("trajectory.xyz"):
        frames = [f for f in eval_frames(staples, run.path("trajectory.xyz")) if abs(f.get("strain", 0)) > 0]
    final = eval_frames(staples, run.path("final.xyz"))[0] if staples and run.has("final.xyz") else None
    if frames:
        fs = np.abs([f["strain"] for f in frames])
        series["fabric_angle_trajectory"] = (fs, np.array([f["fabric"]["angle_deg"] for f in frames]), "trajectory.xyz")
        series["S2_trajectory"] = (fs, np.array([f["S2"] for f in frames]), "trajectory.xyz")

    # The transient: the latest end over the series (a fabric angle near +-90 degrees would
    # jump: the series is unwrapped about its circular mean first).
    tr = {}
    for name, (x, y, src) in series.items():
        if name.startswith("fabric_angle"):
            y = unwrap_axial_deg(y, circular_mean_deg(y))
        t = transient(x, y)
        t["source"] = src
        tr[name] = t
    ends = [t["end_strain"] for t in tr.values() if math.isfinite(t["end_strain"])]
    end = max(ends) if ends else 0.0
    out["transient"] = tr
    out["transient_end_strain"] = end
    out["steady"] = bool(tr) and all(t["settled"] for t in tr.values())

    # Averages after the transient, from the densest series.
    avg = {}
    if s_strain is not None and s_shear.any():
        keep = s_shear & (s_strain >= end)
        ss = s_strain[keep]
        spacing = spacing_of(ss)
        cols = run.s
        for k in ("p", "z"):
            if k in cols:
                avg[k] = blocked(cols[k][keep], spacing, min_blocks)
        if "S2" in cols and "theta2_deg" in cols:
            c = cols["S2"][keep] * np.cos(np.radians(2 * cols["theta2_deg"][keep]))
            s = cols["S2"][keep] * np.sin(np.radians(2 * cols["theta2_deg"][keep]))
            bc, bs = blocked(c, spacing, min_blocks), blocked(s, spacing, min_blocks)
            block = max(bc["block"], bs["block"])
            nb = len(c) // block
            S2 = math.hypot(c.mean(), s.mean()) if len(c) else math.nan
            if nb >= 2:
                Sb = np.hypot(c[: nb * block].reshape(nb, block).mean(1), s[: nb * block].reshape(nb, block).mean(1))
                S2_err = float(Sb.std(ddof=1) / math.sqrt(nb))
            else:
                S2_err = math.nan
            avg["S2"] = {"mean": S2, "err": S2_err, "blocks": nb, "block": block, "samples": int(len(c)),
                         "g": max(bc["g"], bs["g"]), "corr_strain": max(bc["corr_strain"], bs["corr_strain"]),
                         "reliable": bool(nb >= min_blocks),
                         "mean_of_sample_S2": float(np.mean(cols["S2"][keep])) if len(c) else math.nan}
        if "mean_rate" in cols and "mean_f" in cols and math.isfinite(rate):
            w = cols["mean_rate"][keep]
            sign = -1.0 if np.nanmean(w) < 0 else 1.0
            avg["omega_over_rate"] = blocked(sign * w / rate, spacing, min_blocks)
            avg["mean_f"] = blocked(cols["mean_f"][keep], spacing, min_blocks)
            avg["collision_over_rate"] = blocked(sign * w / rate - cols["mean_f"][keep], spacing, min_blocks)
        out["averaged_strain"] = [float(ss[0]), float(ss[-1])] if len(ss) else []
    out["averages"] = avg

    # Cross-checks.
    checks = {}
    if final:
        checks["moment"] = final["moment"]
        checks["fabric_final"] = final["fabric"]
        N, L, I = final["N"], final["L"], final["moment"]
        if m_strain is not None and "Pxy" in run.m and "Pyx" in run.m and math.isfinite(rate):
            keep = m_shear & (m_strain >= end)
            a = L * L * (run.m["Pxy"][keep] - run.m["Pyx"][keep]) / (N * I * rate)
            checks["collision_from_stress_measurements"] = blocked(a, spacing_of(m_strain[keep]), min_blocks)
    if frames:
        fs = np.abs([f["strain"] for f in frames])
        after = [f for f, x in zip(frames, fs) if x >= end]
        frame_spacing = spacing_of(fs[fs >= end])
        checks["frames_after_transient"] = len(after)
        if len(after) >= 2:
            t = [f["time"] for f in after]
            th = [f["mean_theta"] for f in after]
            g, _ = integrated_autocorrelation(np.diff(th) / np.diff(t))
            w, we, nb = unwrapped_omega(t, th, int(math.ceil(2 * g)))
            checks["omega_unwrapped_over_rate"] = {"mean": abs(w) / rate, "err": we / rate, "blocks": nb,
                                                   "window_time": t[-1] - t[0], "frames": len(after)}
        if after:
            el = np.array([f["elastic_rate"] for f in after]) / rate
            es = np.array([f["elastic_rate_from_stress"] for f in after]) / rate
            checks["collision_frames_torque"] = float(el.mean())
            checks["collision_frames_stress"] = float(es.mean())
            checks["collision_identity_max_diff"] = float(np.max(np.abs(el - es)))
            fab = {}
            for part in ("", "shape_", "rest_"):
                ang = np.array([f["fabric"][part + "angle_deg"] for f in after])
                dl = np.array([f["fabric"][part + "dlambda"] for f in after])
                centre = circular_mean_deg(ang)
                fab[part + "angle_deg"] = blocked(unwrap_axial_deg(ang, centre), frame_spacing, min_blocks)
                fab[part + "dlambda"] = blocked(dl, frame_spacing, min_blocks)
            checks["fabric_frames"] = fab
    if run.obs:
        o = run.obs
        for k in ("omega_bar_over_rate", "omega_bar_unwrapped_over_rate", "elastic_over_rate",
                  "elastic_from_stress_over_rate", "mean_f", "fabric_Rhat_angle_deg", "fabric_shape_angle_deg",
                  "fabric_rest_angle_deg", "fabric_shape_dlambda", "fabric_rest_dlambda", "S2", "mean_rate",
                  "mean_rate_unwrapped", "omega_bar_step_over_rate", "mean_rate_step"):
            if k in o:
                checks["observables_" + k] = [o[k], o.get(k + "_err")]
    out["checks"] = checks
    # Where the frames are missing (no trajectory.xyz), the observables' values over their
    # whole sampling window stand in (the table says which).
    fallback = {"fabric_angle_deg": (("fabric_frames", "angle_deg"), "observables_fabric_Rhat_angle_deg"),
                "fabric_shape_angle_deg": (("fabric_frames", "shape_angle_deg"), "observables_fabric_shape_angle_deg"),
                "fabric_rest_angle_deg": (("fabric_frames", "rest_angle_deg"), "observables_fabric_rest_angle_deg"),
                "omega_unwrapped_over_rate": (("omega_unwrapped_over_rate",), "observables_omega_bar_unwrapped_over_rate")}
    chosen = {}
    for key, (frames_path, obs_key) in fallback.items():
        v = checks
        for p in frames_path:
            v = v.get(p, {}) if isinstance(v, dict) else {}
        if isinstance(v, dict) and "mean" in v:
            chosen[key] = {"mean": v["mean"], "err": v.get("err"), "source": "frames after the transient"}
        elif obs_key in checks:
            chosen[key] = {"mean": checks[obs_key][0], "err": checks[obs_key][1],
                           "source": "observables.json (whole sampling window)"}
        elif key.startswith("fabric") and "fabric_final" in checks:
            chosen[key] = {"mean": checks["fabric_final"][key[len("fabric_"):]], "err": None,
                           "source": "final.xyz (one configuration)"}
    out["chosen"] = chosen

    # Overlap distribution.
    ov = {}
    if m_strain is not None:
        keep = m_shear & (m_strain >= end)
        for t in OVERLAPS:
            col = "overlap_gt_" + t
            if col in run.m:
                ov["measurements_gt_" + t] = float(np.nanmean(run.m[col][keep]))
        if "max_overlap" in run.m and keep.any():
            ov["measurements_max"] = float(np.nanmax(run.m["max_overlap"][keep]))
    src = None
    if frames:
        after = [f for f in frames if abs(f["strain"]) >= end] or frames
        src = ("trajectory.xyz", after)
    elif final:
        src = ("final.xyz", [final])
    if src:
        ov["source"] = src[0]
        ov["frames"] = len(src[1])
        for t in OVERLAPS:
            ov["gt_" + t] = float(np.mean([f["overlap_gt_" + t] for f in src[1]]))
        ov["max"] = float(max(f["max_overlap"] for f in src[1]))
    out["overlap"] = ov
    return out, series


def clean(x):
    """JSON without NaN (null instead)."""
    if isinstance(x, dict):
        return {k: clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [clean(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def running_blocks(series, width):
    """Block means of each series over strain windows of `width`, with their errors."""
    rows = []
    for name, (x, y, src) in series.items():
        if not len(x):
            continue
        lo = math.floor(np.nanmin(x) / width) * width
        while lo <= np.nanmax(x):
            sel = (x >= lo) & (x < lo + width) & np.isfinite(y)
            if sel.sum() >= 1:
                yy = y[sel]
                err = float(yy.std(ddof=1) / math.sqrt(len(yy))) if len(yy) > 1 else math.nan
                rows.append((name, src, lo, lo + width, int(sel.sum()), float(yy.mean()), err))
            lo += width
    return rows


def write_run(result, series, folder, width):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "shear_analysis.json"), "w") as f:
        json.dump(clean(result), f, indent=2)
        f.write("\n")
    with open(os.path.join(folder, "shear_analysis_blocks.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["series", "source", "strain_lo", "strain_hi", "samples", "mean", "error"])
        for r in running_blocks(series, width):
            w.writerow(list(r[:5]) + ["%.10g" % r[5], "%.10g" % r[6] if math.isfinite(r[6]) else "nan"])


# ---------------------------------------------------------------- several runs

def get(d, *path):
    for p in path:
        if not isinstance(d, dict) or p not in d:
            return math.nan
        d = d[p]
    return d if d is not None else math.nan


TABLE = [
    ("phi", ("phi",)), ("rate", ("rate",)), ("strain_end", ("strain_end",)),
    ("transient_end_strain", ("transient_end_strain",)), ("steady", ("steady",)),
    ("p", ("averages", "p", "mean")), ("p_err", ("averages", "p", "err")),
    ("z", ("averages", "z", "mean")), ("z_err", ("averages", "z", "err")),
    ("S2", ("averages", "S2", "mean")), ("S2_err", ("averages", "S2", "err")),
    ("S2_blocks", ("averages", "S2", "blocks")), ("S2_corr_strain", ("averages", "S2", "corr_strain")),
    ("S2_reliable", ("averages", "S2", "reliable")),
    ("omega_over_rate", ("averages", "omega_over_rate", "mean")),
    ("omega_over_rate_err", ("averages", "omega_over_rate", "err")),
    ("mean_f", ("averages", "mean_f", "mean")), ("mean_f_err", ("averages", "mean_f", "err")),
    ("mean_f_blocks", ("averages", "mean_f", "blocks")), ("mean_f_corr_strain", ("averages", "mean_f", "corr_strain")),
    ("mean_f_reliable", ("averages", "mean_f", "reliable")),
    ("collision_over_rate", ("averages", "collision_over_rate", "mean")),
    ("collision_over_rate_err", ("averages", "collision_over_rate", "err")),
    ("collision_from_stress", ("checks", "collision_from_stress_measurements", "mean")),
    ("collision_from_stress_err", ("checks", "collision_from_stress_measurements", "err")),
    ("omega_unwrapped_over_rate", ("chosen", "omega_unwrapped_over_rate", "mean")),
    ("omega_unwrapped_over_rate_err", ("chosen", "omega_unwrapped_over_rate", "err")),
    ("omega_unwrapped_source", ("chosen", "omega_unwrapped_over_rate", "source")),
    ("fabric_angle_deg", ("chosen", "fabric_angle_deg", "mean")),
    ("fabric_angle_deg_err", ("chosen", "fabric_angle_deg", "err")),
    ("fabric_shape_angle_deg", ("chosen", "fabric_shape_angle_deg", "mean")),
    ("fabric_rest_angle_deg", ("chosen", "fabric_rest_angle_deg", "mean")),
    ("fabric_angle_source", ("chosen", "fabric_angle_deg", "source")),
    ("fabric_split_source", ("chosen", "fabric_shape_angle_deg", "source")),
    ("fabric_shape_dlambda", ("checks", "fabric_frames", "shape_dlambda", "mean")),
    ("fabric_rest_dlambda", ("checks", "fabric_frames", "rest_dlambda", "mean")),
    ("overlap_gt_0.1", ("overlap", "gt_0.1")), ("overlap_gt_0.3", ("overlap", "gt_0.3")),
    ("overlap_gt_0.5", ("overlap", "gt_0.5")), ("max_overlap", ("overlap", "max")),
    ("overlap_source", ("overlap", "source")),
]


def fmt(v):
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, (int, np.integer)):
        return str(v)
    if isinstance(v, (float, np.floating)):
        return "%.6g" % v if math.isfinite(v) else "nan"
    return str(v)


def write_table(results, path):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run"] + [name for name, _ in TABLE])
        for r in sorted(results, key=lambda r: (get(r, "rate"), get(r, "phi"))):
            w.writerow([r["run"]] + [fmt(get(r, *p)) for _, p in TABLE])


def z6_crossing(phis, zs):
    """phi where <z> crosses 6, linear between the neighbouring runs (NaN when it does not)."""
    order = np.argsort(phis)
    p, z = np.asarray(phis, float)[order], np.asarray(zs, float)[order]
    for k in range(len(p) - 1):
        if math.isfinite(z[k]) and math.isfinite(z[k + 1]) and (z[k] - 6) * (z[k + 1] - 6) <= 0 and z[k] != z[k + 1]:
            return float(p[k] + (6 - z[k]) * (p[k + 1] - p[k]) / (z[k + 1] - z[k]))
    return math.nan


def plots(results, out):
    import warnings

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    warnings.filterwarnings("ignore", category=RuntimeWarning)  # all-NaN panels

    os.makedirs(out, exist_ok=True)
    panels = [("omega_over_rate", "ω̄/γ̇", PAPER["omega_over_rate"], "paper: plateau ½"),
              ("omega_unwrapped_over_rate", "ω̄/γ̇ (unwrapped θ)", PAPER["omega_over_rate"], "paper: plateau ½"),
              ("collision_over_rate", "ω̄/γ̇ − ⟨f⟩ (θ̇)", None, "paper: > 0"),
              ("collision_from_stress", "ω̄/γ̇ − ⟨f⟩ (stress)", None, "paper: > 0"),
              ("S2", "S₂", None, ""), ("mean_f", "⟨f(θ)⟩", None, ""),
              ("fabric_angle_deg", "λ₁ angle (°)", PAPER["fabric_angle_deg"], "paper: ≈ −30°"),
              ("fabric_rest_angle_deg", "λ₁ angle of R̂ − shape part (°)", PAPER["fabric_angle_deg"], "paper: ≈ −30°"),
              ("z", "⟨z⟩", 6.0, "isostatic 6"), ("transient_end_strain", "transient end (strain)", None, "")]
    cols = dict(TABLE)
    phis = sorted({round(get(r, "phi"), 4) for r in results if math.isfinite(get(r, "phi"))})
    cmap = plt.get_cmap("viridis")
    fig, axes = plt.subplots(4, 3, figsize=(14, 15))
    for ax, (key, label, paper, text) in zip(axes.flat, panels):
        path = cols[key]
        for i, phi in enumerate(phis):
            rs = sorted([r for r in results if round(get(r, "phi"), 4) == phi], key=lambda r: get(r, "rate"))
            x = [get(r, "rate") for r in rs]
            y = [get(r, *path) for r in rs]
            err_path = cols.get(key + "_err")
            e = [get(r, *err_path) if err_path else math.nan for r in rs]
            e = [v if isinstance(v, float) and math.isfinite(v) else 0.0 for v in e]
            ax.errorbar(x, y, yerr=e, marker="o", capsize=2, color=cmap(i / max(1, len(phis) - 1)), label="φ = %g" % phi)
        if paper is not None:
            ax.axhline(paper, color="k", ls="--", lw=1, label=text)
        if any(math.isfinite(get(r, *path)) for r in results):
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        else:
            ax.text(0.5, 0.5, "no data", ha="center", transform=ax.transAxes)
        ax.set_xlabel("γ̇")
        ax.set_ylabel(label)
    # <z> = 6 crossing against gamma-dot.
    ax = axes.flat[len(panels)]
    rates = sorted({get(r, "rate") for r in results if math.isfinite(get(r, "rate"))})
    cross = []
    for rate in rates:
        rs = [r for r in results if get(r, "rate") == rate]
        cross.append(z6_crossing([get(r, "phi") for r in rs], [get(r, "averages", "z", "mean") for r in rs]))
    ax.plot(rates, cross, "o-", label="⟨z⟩ = 6 crossing")
    ax.axhline(PAPER["z6_phi"], color="k", ls="--", lw=1, label="paper: φ ≈ 0.555")
    if any(math.isfinite(c) for c in cross):
        ax.set_xscale("log")
    else:
        ax.text(0.5, 0.5, "⟨z⟩ does not cross 6", ha="center", transform=ax.transAxes)
    ax.set_xlabel("γ̇")
    ax.set_ylabel("φ where ⟨z⟩ = 6")
    ax.legend(fontsize=7)
    for ax in axes.flat[len(panels) + 1:]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle("shear_analysis: averages after each run's transient (tools/shear_analysis.py)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "shear_analysis.png"), dpi=90)
    plt.close(fig)


def run_folders(root):
    found = []
    for d, _, files in os.walk(root):
        if "scene.toml" in files and "measurements.csv" in files:
            found.append(d)
    return sorted(found)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="*", help="run folders")
    ap.add_argument("--sweep", action="append", default=[], help="every run folder under DIR")
    ap.add_argument("--out", help="write each run's files under OUT/<run> (default: into the run folder)")
    ap.add_argument("--table", help="one CSV row per run")
    ap.add_argument("--plots", help="folder for the figure against gamma-dot")
    ap.add_argument("--staples", help="the staples binary (default: $STAPLES_BIN, PATH, build/staples)")
    ap.add_argument("--min-blocks", type=int, default=5, help="fewer blocks than this: the error is marked unreliable")
    ap.add_argument("--window", type=float, default=1.0, help="strain width of the running block averages (default 1)")
    a = ap.parse_args(argv)
    folders = list(a.runs)
    for s in a.sweep:
        if not os.path.isdir(s):
            print("shear_analysis.py: error: --sweep: %s: no such directory" % s, file=sys.stderr)
            return 1
        folders += run_folders(s)
    if not folders:
        print("shear_analysis.py: error: no run folders given (RUN ... or --sweep DIR)", file=sys.stderr)
        return 1
    results = []
    for folder in folders:
        if not os.path.exists(os.path.join(folder, "scene.toml")):
            print("shear_analysis.py: error: %s: not a run folder (no scene.toml)" % folder, file=sys.stderr)
            return 1
        result, series = analyse(folder, a.staples, a.min_blocks)
        dest = os.path.join(a.out, result["run"]) if a.out else folder
        write_run(result, series, dest, a.window)
        results.append(result)
        print("%s: transient ends at strain %.3g (%s)" % (folder, result["transient_end_strain"],
                                                         "steady" if result["steady"] else "NOT settled"))
    if a.table:
        write_table(results, a.table)
    if a.plots:
        plots(results, a.plots)
    return 0


if __name__ == "__main__":
    sys.exit(main())
