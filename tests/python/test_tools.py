"""tools/figures.py on real runs of the CLI: every figure is written, and its --table
holds each run's phi, shear rate, strain and window averages as the run wrote them."""

import csv
import json
import math
import shutil
import subprocess
import sys

import pytest

from conftest import SOURCE, cli, scratch

pytest.importorskip("matplotlib")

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
until_phi = 0.40
[[stage]]
protocol = "shear"
rate = RATE
strain = 1.5
[output]
dir = "out"
every = 5.0
checkpoint_every = 0
[observables]
during = "shear"
start_strain = 0.5
every_strain = 0.02
strain_window = 0.5
"""


@pytest.fixture(scope="module")
def runs():
    d = scratch("tools")
    for name, rate in (("fast", 0.02), ("slow", 0.01)):
        scene = d / f"{name}.toml"
        scene.write_text(SHEAR.replace("RATE", str(rate)))
        cli("run", scene, "--out", d / "runs" / name, "--quiet", "--threads", "1")
    return d


def test_figures_writes_every_figure_and_the_table(runs):
    out = runs / "figures"
    table = runs / "table.csv"
    r = subprocess.run([sys.executable, str(SOURCE / "tools/figures.py"), "--shear", str(runs / "runs"),
                        "--out", str(out), "--table", str(table), "--label", "test"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in ("shear_p_vs_strain", "shear_p_z", "shear_p_over_rate", "shear_c_y", "shear_p_theta", "shear_order",
                 "shear_g_m", "shear_rotation", "shear_fabric", "shear_c_omega"):
        assert (out / f"{name}.png").stat().st_size > 1000, name

    rows = list(csv.DictReader(table.open()))
    assert [row["run"] for row in rows] == ["fast", "slow"]  # the faster rate first
    for row in rows:
        folder = runs / "runs" / row["run"]
        summary = json.loads((folder / "summary.json").read_text())
        obs = json.loads((folder / "observables.json").read_text())
        assert float(row["rate"]) == {"fast": 0.02, "slow": 0.01}[row["run"]]
        assert int(row["N"]) == 48 and int(row["steps"]) == summary["steps"]
        assert float(row["phi"]) == pytest.approx(0.40, abs=1e-5)
        assert float(row["strain"]) == pytest.approx(1.5, abs=1e-9)
        for key in ("p", "z", "p_over_rate", "S2", "theta2_deg", "omega_bar_over_rate", "fabric_Rhat_angle_deg"):
            assert key in obs, key
            assert float(row[key]) == pytest.approx(obs[key], rel=1e-5, abs=1e-12), key
            assert float(row[key + "_err"]) == pytest.approx(obs[key + "_err"], rel=1e-2, abs=1e-12), key
        # p / gamma-dot is p over the run's own rate
        assert float(row["p_over_rate"]) == pytest.approx(float(row["p"]) / float(row["rate"]), rel=1e-4)
        assert not math.isnan(float(row["omega_bar_over_rate"]))


def fake_run(folder, phi, files):
    """A finished shear run folder with only the files figures.py --flags reads."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "summary.json").write_text(json.dumps({"N": 1024, "status": "ok", "final": {"phi": phi}}))
    (folder / "scene.toml").write_text('[[stage]]\nprotocol = "shear"\nrate = 1e-4\n')
    (folder / "observables.json").write_text("{}")
    for name, text in files.items():
        (folder / name).write_text(text)


def test_figures_flags_bins_outside_unit_range_and_sparse_bins():
    d = scratch("tools_flags")
    # The layout before the flag columns (as the first shear pass wrote it): the bin at
    # x = 1 is -3.2 C_y(0) and must be found from C_y_norm; C_omega at r = 1 is 65 times
    # C_omega(0) and must be found from the r = 0 row.
    fake_run(d / "runs" / "old", 0.55, {
        "c_y.csv": "x,C_y,C_y_err,C_y_norm,pairs\n0,2,0.1,1,140\n1,-6.4,1,-3.2,40\n3,0.5,0.1,0.25,9000\n",
        "c_omega.csv": "r,C_omega,C_omega_err,pairs\n0,100,5,140\n1,-6500,900,80\n3,-20,3,40000\n"})
    # The new layout: flags as written, a bin without pairs left out.
    fake_run(d / "runs" / "new", 0.45, {
        "c_y.csv": "x,C_y,C_y_err,C_y_norm,pairs,pair_density,sparse,out_of_range,C_y_pair_norm\n"
                   "0,2,0.1,1,140,nan,0,0,1\n1,nan,nan,nan,0,0,1,0,nan\n3,0.1,0.1,0.05,12,0.01,1,0,0.04\n"
                   "5,0.5,0.1,0.25,9000,0.9,0,0,0.24\n"})
    r = subprocess.run([sys.executable, str(SOURCE / "tools/figures.py"), "--shear", str(d / "runs"), "--flags"],
                       capture_output=True, text=True, cwd=d)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(r.stdout.splitlines()))
    got = {(row["run"], row["file"], row["x"]): row for row in rows}
    assert set(got) == {("old", "c_y.csv", "1"), ("old", "c_omega.csv", "1"), ("new", "c_y.csv", "3")}, rows
    assert got[("old", "c_y.csv", "1")]["out_of_range"] == "1" and got[("old", "c_y.csv", "1")]["normalised"] == "-3.2"
    assert got[("old", "c_omega.csv", "1")]["out_of_range"] == "1"
    assert float(got[("old", "c_omega.csv", "1")]["normalised"]) == pytest.approx(-65)
    assert got[("new", "c_y.csv", "3")]["sparse"] == "1" and got[("new", "c_y.csv", "3")]["out_of_range"] == "0"
    assert not (d / "docs").exists()  # --flags draws nothing (not even the default docs/figures)


def test_figures_skips_a_missing_observable_with_a_warning(runs):
    # A copy of the runs in which one observable's CSV is missing: its curve is skipped,
    # with a warning naming the file, and every figure is still written.
    d = runs / "missing"
    if d.exists():
        shutil.rmtree(d)
    shutil.copytree(runs / "runs", d / "runs")
    (d / "runs" / "slow" / "c_y.csv").unlink()
    r = subprocess.run([sys.executable, str(SOURCE / "tools/figures.py"), "--shear", str(d / "runs"),
                        "--out", str(d / "figures"), "--label", "test"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    assert f"figures.py: warning: {d / 'runs' / 'slow' / 'c_y.csv'} is missing; skipping it" in r.stderr, r.stderr
    assert (d / "figures" / "shear_c_y.png").stat().st_size > 1000
