"""tools/shear_analysis.py: its estimators on synthetic series with known answers (the
block error of an AR(1) series, the end of an exponential transient, omega from unwrapped
angles), and the whole tool on a real run of the CLI (overlap columns, eval --all-frames,
the per-run JSON, the table and the figure)."""

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import BIN, SOURCE, cli, scratch

sys.path.insert(0, str(SOURCE / "tools"))
import shear_analysis as sa  # noqa: E402


def ar1(n, phi, seed):
    rng = np.random.default_rng(seed)
    e = rng.normal(size=n)
    x = np.empty(n)
    x[0] = e[0] / math.sqrt(1 - phi * phi)
    for k in range(1, n):
        x[k] = phi * x[k - 1] + e[k]
    return x


@pytest.mark.parametrize("phi", [0.5, 0.9, 0.97])
def test_block_error_of_ar1_matches_the_analytic_error(phi):
    # AR(1): rho(t) = phi^t, tau_int = (1/2)(1 + phi)/(1 - phi), var = 1/(1 - phi^2);
    # the error of the mean of n samples is sqrt(2 tau_int var / n).
    n = 200_000
    x = ar1(n, phi, seed=11)
    tau = 0.5 * (1 + phi) / (1 - phi)
    var = 1 / (1 - phi * phi)
    analytic = math.sqrt(2 * tau * var / n)
    est = sa.blocked(x, spacing=0.05)
    assert est["g"] == pytest.approx(2 * tau, rel=0.2)
    assert est["corr_strain"] == pytest.approx(0.05 * est["g"])
    assert est["block"] >= 2 * est["g"]
    assert est["err"] == pytest.approx(analytic, rel=0.3)
    assert est["err_from_g"] == pytest.approx(analytic, rel=0.3)
    assert est["reliable"] and est["blocks"] >= 5


def test_few_blocks_are_marked_unreliable():
    # A random walk never decorrelates: g comes out near the series' length.
    x = np.cumsum(np.random.default_rng(3).normal(size=600))
    est = sa.blocked(x, min_blocks=5)
    assert est["blocks"] < 5
    assert not est["reliable"]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_transient_of_an_exponential_relaxation_is_found(seed):
    # x = 10 sigma e^{-strain/0.5} + AR(1) noise (phi = 0.5), one sample per 0.01 of strain
    # over a strain of 20. The transient falls below the noise (sigma) at
    # 0.5 ln 10 = 1.15; MSER ends it at 0.95 ... 1.95 over seeds 1-8 (it trades the bias
    # left against the samples kept); the tolerance is 0.7 ... 2.5.
    n, d = 2000, 0.01
    strain = d * np.arange(n)
    sigma = math.sqrt(1 / (1 - 0.25))
    x = 3.0 + 10 * sigma * np.exp(-strain / 0.5) + ar1(n, 0.5, seed)
    t = sa.transient(strain, x)
    assert t["settled"]
    assert 0.7 <= t["end_strain"] <= 2.5, t
    keep = strain >= t["end_strain"]
    est = sa.blocked(x[keep])
    assert abs(est["mean"] - 3.0) < 4 * est["err"]


def test_a_series_still_falling_is_not_settled():
    strain = 0.01 * np.arange(1000)
    x = np.exp(-strain / 20) + 0.01 * np.random.default_rng(5).normal(size=1000)
    assert not sa.transient(strain, x)["settled"]


def test_unwrapped_omega_of_a_rigid_rotation():
    # theta(t) = 0.3 - 0.7 t, frames at uneven times, one gap of 6 time units (4.2 rad, more
    # than pi), 35 rad across the window: the telescoped estimate is exact.
    t = np.array([0, 0.5, 1, 7, 8, 20, 30, 50.0])
    th = 0.3 - 0.7 * t
    w, err, nb = sa.unwrapped_omega(t, th, block=2)
    assert w == pytest.approx(-0.7, rel=1e-13)
    assert err == pytest.approx(0.0, abs=1e-12)
    assert nb == 3


def test_mser_on_a_flat_series_cuts_little():
    x = np.random.default_rng(9).normal(size=5000)
    cut, at_limit = sa.mser(x, 5)
    assert not at_limit and cut < 1000


def test_z6_crossing_is_linear_between_runs():
    assert sa.z6_crossing([0.5, 0.55, 0.45], [5.7, 6.6, 4.8]) == pytest.approx(0.5 + 0.3 / 0.9 * 0.05)
    assert math.isnan(sa.z6_crossing([0.3, 0.4], [3, 4]))


SHEAR = """
[system]
N = 48
phi0 = 0.25
seed = 3
[integrator]
method = "heun"
dt = 0.05
[[stage]]
protocol = "compress"
rate = 0.02
until_phi = 0.55
[[stage]]
protocol = "shear"
rate = RATE
strain = 3.0
[output]
dir = "out"
every = 2.0
trajectory_every = 4.0
checkpoint_every = 0
columns = ["t", "phi", "strain", "p", "Pxy", "Pyx", "z", "max_overlap", "overlap_gt_0.1", "overlap_gt_0.3", "overlap_gt_0.5"]
[observables]
during = "shear"
start_strain = 0.2
every_strain = 0.01
"""


@pytest.fixture(scope="module")
def runs():
    d = scratch("shear_analysis")
    for name, rate in (("fast", 0.02), ("slow", 0.01)):
        scene = d / f"{name}.toml"
        scene.write_text(SHEAR.replace("RATE", str(rate)))
        cli("run", scene, "--out", d / "sweep" / name, "--quiet", "--threads", "1")
    return d


def test_overlap_columns_and_eval_all_frames(runs):
    run = runs / "sweep" / "fast"
    with open(run / "measurements.csv") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        a, b, c = (float(r["overlap_gt_" + t]) for t in ("0.1", "0.3", "0.5"))
        assert 0 <= c <= b <= a <= 1
        if float(r["max_overlap"]) <= 0.1:
            assert a == 0
    frames = cli("eval", run / "trajectory.xyz", "--all-frames", "--scalars").stdout.splitlines()
    n_frames = sum(1 for line in open(run / "trajectory.xyz") if line.startswith("Lattice="))
    assert len(frames) == n_frames > 3
    j = json.loads(frames[-1])
    assert "force" not in j and "torque" not in j
    for k in ("overlap_gt_0.1", "mean_theta", "moment", "elastic_rate", "elastic_rate_from_stress", "fabric", "time"):
        assert k in j
    assert j["elastic_rate"] == pytest.approx(j["elastic_rate_from_stress"], abs=1e-12)
    # The last row of measurements.csv is final.xyz's state: the columns and eval agree.
    last = json.loads(cli("eval", run / "final.xyz").stdout)
    for t in ("0.1", "0.3", "0.5"):
        assert last["overlap_gt_" + t] == pytest.approx(float(rows[-1]["overlap_gt_" + t]), abs=1e-11)
    assert last["max_overlap"] == pytest.approx(float(rows[-1]["max_overlap"]), rel=1e-11)
    assert "torque" in last


def test_tool_writes_run_files_table_and_figure(runs):
    pytest.importorskip("matplotlib")
    table, figs, out = runs / "table.csv", runs / "figs", runs / "analysis"
    r = subprocess.run([sys.executable, str(SOURCE / "tools/shear_analysis.py"), "--sweep", str(runs / "sweep"),
                        "--out", str(out), "--table", str(table), "--plots", str(figs), "--staples", BIN],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (figs / "shear_analysis.png").stat().st_size > 10_000
    with open(table) as f:
        rows = list(csv.DictReader(f))
    assert [row["run"] for row in rows] == ["slow", "fast"]
    for name in ("fast", "slow"):
        j = json.load(open(out / name / "shear_analysis.json"))
        assert j["transient_end_strain"] is not None
        assert {"p_measurements", "z_samples", "S2_samples", "fabric_angle_trajectory"} <= set(j["transient"])
        av = j["averages"]
        for k in ("p", "z", "S2", "omega_over_rate", "mean_f", "collision_over_rate"):
            assert av[k]["mean"] is not None
            assert av[k]["blocks"] >= 0
        # omega-bar / gamma-dot - <f> is -<tau>/(I gamma-dot), whose stress form holds frame by frame.
        ch = j["checks"]
        assert ch["collision_identity_max_diff"] < 1e-9
        assert ch["observables_omega_bar_unwrapped_over_rate"][0] == pytest.approx(
            ch["observables_omega_bar_over_rate"][0], abs=0.15)
        assert ch["observables_elastic_from_stress_over_rate"][0] == pytest.approx(
            ch["observables_elastic_over_rate"][0], rel=1e-9, abs=1e-12)
        assert "angle_deg" in ch["fabric_frames"] and "shape_angle_deg" in ch["fabric_frames"]
        ov = j["overlap"]
        assert ov["source"] == "trajectory.xyz"
        assert 0 <= ov["gt_0.5"] <= ov["gt_0.3"] <= ov["gt_0.1"] <= 1
        assert (out / name / "shear_analysis_blocks.csv").exists()
    # Not a run folder: one line, exit 1.
    r = subprocess.run([sys.executable, str(SOURCE / "tools/shear_analysis.py"), str(runs)],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "not a run folder" in r.stderr


def test_tool_on_the_files_of_a_run_by_the_binary_before_issue_26():
    # tests/restart/old_checkpoint holds measurements.csv and samples.csv as staples
    # 0.1.0-ecb3a93 wrote them (no overlap columns, no trajectory, no final.xyz).
    import shutil

    d = scratch("shear_analysis_old") / "run"
    d.mkdir()
    for name in ("scene.toml", "measurements.csv", "samples.csv"):
        shutil.copy(SOURCE / "tests/restart/old_checkpoint" / name, d / name)
    shutil.copy(SOURCE / "tests/restart/old_checkpoint/observables.main.json", d / "observables.json")
    table = d.parent / "t.csv"
    r = subprocess.run([sys.executable, str(SOURCE / "tools/shear_analysis.py"), str(d), "--table", str(table),
                        "--staples", BIN], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    row = next(csv.DictReader(open(table)))
    assert row["omega_unwrapped_over_rate"] == "nan"
    assert row["fabric_angle_source"] == "observables.json (whole sampling window)"
    assert float(row["omega_over_rate"]) > 0 and float(row["mean_f"]) > 0
    assert row["collision_from_stress"] == "nan"  # no final.xyz: no N, L, I
    j = json.load(open(d / "shear_analysis.json"))
    assert j["overlap"]["measurements_max"] > 0
