"""`import staples`: state files as views, evaluate() against `staples eval`, Simulation
against `staples run`, render() against `staples render`, and the CLI's error messages."""

import json

import numpy as np
import pytest

import staples
from conftest import SCENE, cli, read_png, scratch


def test_read_state_views_and_round_trip(run_dir):
    s = staples.read_state(run_dir / "final.xyz")
    assert s.positions.shape == (s.N, 2) and s.theta.shape == (s.N,) and s.N == 48
    assert s.positions.dtype == np.float64 and s.strain == pytest.approx(0.7, abs=1e-12)
    # Views of the state's own storage: a write shows through, and keeps the state alive.
    p = s.positions
    assert p.base is not None and not p.flags.owndata
    x0 = float(p[3, 0])
    p[3, 0] = x0 + 0.25
    assert s.positions[3, 0] == x0 + 0.25
    p[3, 0] = x0
    # Written again, the file is the same text (bit for bit).
    out = scratch("module") / "again.xyz"
    s.write(out)
    assert out.read_text() == (run_dir / "final.xyz").read_text()
    t = staples.read_trajectory(run_dir / "trajectory.xyz")
    assert len(t) >= 3 and t[0].time == 0.0 and t[-1].time < s.time


def test_state_from_arrays():
    rng = np.random.default_rng(3)
    pos = rng.uniform(-10, 10, size=(20, 2))
    th = rng.uniform(-7, 7, size=20)
    s = staples.State(pos, th, L=20.0, strain=0.3)
    assert s.N == 20 and s.L == 20.0 and np.array_equal(s.theta, th)
    assert np.all(s.positions >= -10) and np.all(s.positions < 10)
    with pytest.raises(staples.InputError):
        staples.State(pos[:, :1], th, L=20.0)


def test_evaluate_equals_staples_eval(run_dir):
    path = run_dir / "final.xyz"
    want = json.loads(cli("eval", path).stdout)
    got = staples.evaluate(staples.read_state(path))
    assert set(got) == set(want)
    for key in ("N", "L", "strain", "phi", "drag", "energy", "pressure", "contacts", "crossings", "z", "max_overlap",
                "time", "overlap_gt_0.1", "overlap_gt_0.3", "overlap_gt_0.5", "mean_theta", "elastic_rate",
                "elastic_rate_from_stress", "S2", "fabric"):
        assert got[key] == want[key], key
    assert np.array_equal(got["stress"], np.array(want["stress"]))
    assert got["force"].shape == (48, 2) and np.array_equal(got["force"], np.array(want["force"]))
    assert np.array_equal(got["torque"], np.array(want["torque"]))
    assert want["contacts"] > 0 and np.abs(got["force"]).max() > 0
    # Under the other drag model, as `staples eval --drag area`.
    want = json.loads(cli("eval", path, "--drag", "area").stdout)
    got = staples.evaluate(staples.read_state(path), drag="area")
    assert np.array_equal(got["torque"], np.array(want["torque"])) and got["drag"] == "area"


def test_errors_carry_the_cli_messages():
    d = scratch("errors")
    bad = d / "bad.xyz"
    bad.write_text('1\nLattice="10 0 0 0 10 0 0 0 1" Properties=species:S:1:pos:R:3:theta:R:1\nX 1.0x 2 0 0\n')
    r = cli("eval", bad, check=False)
    assert r.returncode == 1
    with pytest.raises(staples.InputError) as e:
        staples.read_state(bad)
    assert r.stderr.strip() == "staples: error: " + str(e.value)
    assert isinstance(e.value, ValueError)
    scene = d / "scene.toml"
    scene.write_text(SCENE)
    r = cli("run", scene, "--set", "stage.0.rate=0", check=False)
    with pytest.raises(staples.InputError) as e:
        staples.Simulation(scene, overrides={"stage.0.rate": 0})
    assert r.stderr.strip() == "staples: error: " + str(e.value)


def test_simulation_run_and_step_equal_staples_run(run_dir):
    d = scratch("simulation")
    scene = d / "scene.toml"
    scene.write_text(SCENE)
    sim = staples.Simulation(scene, overrides={"output.trajectory_every": 4.0}, out=d / "py")
    summary = sim.run()
    assert summary["status"] == "ok"
    assert (d / "py" / "final.xyz").read_text() == (run_dir / "final.xyz").read_text()
    m = sim.measurements
    assert m.dtype.names[:4] == ("t", "phi", "L", "strain")
    csv = np.genfromtxt(run_dir / "measurements.csv", delimiter=",", names=True)
    assert len(m) == len(csv) and np.array_equal(m["t"], csv["t"]) and np.array_equal(m["p"], csv["p"])
    # step(): the same stages in fixed steps reach the same state, bit for bit.
    st = staples.Simulation(scene, out=d / "steps")
    n = 0
    while st._sim.stage < 2:
        st.step(1)
        n += 1
    final = staples.read_state(run_dir / "final.xyz")
    s = st.state
    assert s.time == final.time and s.strain == final.strain and s.L == final.L
    assert np.array_equal(s.positions, final.positions) and np.array_equal(s.theta, final.theta)
    assert len(st.measurements) == n and st.measurements["t"][-1] == final.time
    assert n == summary["steps"]
    assert st.observables == {}


def test_step_takes_heun_adaptive_steps_as_run_does():
    # step() goes through the same Stepper as run(): heun_adaptive with its controller,
    # reaching run()'s state bit for bit (no measurement times to land on: every = 0).
    d = scratch("adaptive")
    scene = d / "scene.toml"
    scene.write_text(SCENE)
    over = {"integrator.method": "heun_adaptive", "integrator.tolerance": 1e-3, "output.every": 0,
            "output.trajectory_every": 0}
    summary = staples.Simulation(scene, overrides=over, out=d / "run").run()
    final = staples.read_state(d / "run" / "final.xyz")
    st = staples.Simulation(scene, overrides=over, out=d / "steps")
    n = 0
    while st._sim.stage < 2:
        st.step(1)
        n += 1
    assert n == summary["steps"]
    s = st.state
    assert s.time == final.time and np.array_equal(s.theta, final.theta)
    dts = st.measurements["dt"]
    assert len(set(dts.tolist())) > 3  # the controller's step varies


@pytest.mark.skipif(not staples.has_render, reason="built without the renderer")
def test_render_equals_staples_render(run_dir):
    d = scratch("render")
    s = staples.read_state(run_dir / "final.xyz")
    img = staples.render(s, 96, 80, color="orientation", overlay=False, gl="osmesa")
    assert img.shape == (80, 96, 4) and img.dtype == np.uint8 and not img.flags.owndata
    cli("render", run_dir / "final.xyz", "--out", d, "--png", "f_%d.png", "--size", "96x80", "--color", "orientation",
        "--no-overlay", "--gl", "osmesa")
    png = read_png(next(d.glob("f_*.png")))
    assert np.array_equal(img, png)
    assert len(np.unique(img.reshape(-1, 4), axis=0)) > 10  # staples in many colours


def test_rod_axes_of_a_composite_give_every_rod():
    # An E of five rods of length 2: its thin_rod drag centre is (0.6, 0) (the axis
    # midpoints weighted by length) and it is symmetric in y, so its body frame is the
    # given frame moved by -(0.6, 0). One E at (1, 2), theta = 0; one at (-5, -5) turned
    # by 90 degrees, (x, y) -> (-y, x).
    rods = [(0, -2, 0, 0), (0, 0, 0, 2), (0, 2, 2, 2), (0, 0, 2, 0), (0, -2, 2, -2)]
    flat = " ".join(str(v) for r in rods for v in r)
    path = scratch("module") / "e.xyz"
    path.write_text('2\nLattice="20 0 0 0 20 0 0 0 1" Properties=species:S:1:pos:R:3:theta:R:1 '
                    f'Shape=composite Rods="{flat}"\nX 1 2 0 0\nX -5 -5 0 1.5707963267948966\n')
    s = staples.read_state(path)
    a = staples.rod_axes(s)
    assert a.shape == (2, 5, 2, 2)
    for k, (x0, y0, x1, y1) in enumerate(rods):
        np.testing.assert_allclose(a[0, k], [[x0 - 0.6 + 1, y0 + 2], [x1 - 0.6 + 1, y1 + 2]], atol=1e-12)
        np.testing.assert_allclose(a[1, k], [[-y0 - 5, x0 - 0.6 - 5], [-y1 - 5, x1 - 0.6 - 5]], atol=1e-12)
