"""The project's pair correlations against freud's: on a saved, sheared packing of 1024
staples, G~_2(r), G~_4(r) and C~_omega(r) as `staples run` writes them (g2.csv, g4.csv,
c_omega.csv, one sample) equal freud.density.CorrelationFunction over the values
e^{i m theta} and omega with the same bins, to within rounding (freud computes distances
in single precision: a pair within rounding of a bin edge may land in the next bin; the
test finds such pairs in double precision and allows for exactly them):

    G~_m(r)     = Re <conj(e^{i m theta_i}) e^{i m theta_j}>_{|r_ij| in bin} - S_m^2
    C~_omega(r) = (<omega_i omega_j>_{|r_ij| in bin} - <omega>^2) / gamma-dot^2

freud counts ordered pairs (i, j) and (j, i), the project each pair once: the means are
the same and freud's bin counts twice the project's. The Lees-Edwards box of strain
gamma is freud's triclinic box with tilt xy = gamma (mod 1)."""

import csv
import json

import numpy as np
import pytest

import staples
from conftest import SOURCE, cli, scratch

freud = pytest.importorskip("freud")

RATE = 1e-3
WIDTH = 2.0
R_MAX = 24.0


def read_curve(path, column):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    first = list(rows[0])[0]  # the separation
    r = np.array([float(row[first]) for row in rows])
    return r, np.array([float(row[column]) for row in rows]), np.array([float(row["pairs"]) for row in rows])


@pytest.fixture(scope="module")
def sampled():
    """One observables sample of the packing, sheared to strain 0.3 first: the state
    after one Heun step (final.xyz) and the project's curves for it."""
    d = scratch("freud")
    packing = staples.read_state(SOURCE / "bench" / "scenes" / "packing_1024_0.55.xyz")
    start = staples.State(packing.positions, packing.theta, packing.L, strain=0.3, A=packing.A, drag=packing.drag)
    start.write(d / "start.xyz")
    (d / "scene.toml").write_text(f"""
[system]
state = "start.xyz"
[integrator]
method = "heun"
dt = 0.02
[[stage]]
protocol = "shear"
rate = {RATE}
duration = 0.02
[output]
every = 1.0
checkpoint_every = 0
[observables]
every = 1e9
select = ["order", "g_m", "omega", "c_omega"]
bin_width = {WIDTH}
r_max = {R_MAX}
""")
    cli("run", d / "scene.toml", "--out", d / "out", "--quiet", "--threads", "1")
    out = d / "out"
    assert json.loads((out / "summary.json").read_text())["steps"] == 1
    return out


def separations(state):
    """Every pair's Lees-Edwards nearest-image distance, in double precision (numpy)."""
    p, L = state.positions, state.L
    i, j = np.triu_indices(state.N, 1)
    dx, dy = p[j, 0] - p[i, 0], p[j, 1] - p[i, 1]
    k = np.round(dy / L)
    dx -= k * (state.strain - np.floor(state.strain)) * L
    dy -= k * L
    dx -= np.round(dx / L) * L
    return np.hypot(dx, dy)


def rounding_slack(state, pairs):
    """Per bin: the pairs that lie within single-precision rounding of one of its edges
    (freud computes distances in single precision and may bin them on the other side),
    after checking that the project bins exactly the pairs double precision gives."""
    r = separations(state)
    nb = len(pairs)
    exact = np.histogram(r, bins=nb, range=(0, R_MAX))[0]
    assert np.array_equal(pairs, exact)
    # single precision: |x| < 32 holds 2e-6 of rounding, a distance a few times that
    near = (np.abs(r - np.round(r / WIDTH) * WIDTH) < 1e-5) & (r < R_MAX + 1e-5)
    assert np.sum(near) <= 3  # a rare event, not a different binning
    edge = np.round(r[near] / WIDTH).astype(int)
    slack = np.zeros(nb)
    for b in range(nb):
        slack[b] = np.sum((edge == b) | (edge == b + 1))
    return slack


def agree(ours, pairs, theirs, counts, slack, bound):
    """Bin by bin: the same pair counts and means, up to the edge pairs of `slack`, each of
    which moves a mean by at most 2 bound / pairs."""
    assert np.all(np.abs(pairs - counts / 2.0) <= slack), (pairs, counts / 2.0, slack)
    tol = 1e-9 * np.abs(theirs) + 1e-12 + 2 * bound * slack / np.maximum(pairs, 1)
    assert np.all(np.abs(ours - theirs) <= tol), np.abs(ours - theirs) - tol


def freud_correlation(state, values):
    L = state.L
    tilt = state.strain - np.floor(state.strain + 0.5)  # gamma mod 1, in [-1/2, 1/2)
    box = freud.box.Box(Lx=L, Ly=L, xy=tilt, is2D=True)
    points = np.zeros((state.N, 3))
    points[:, :2] = state.positions
    points = box.wrap(points)
    cf = freud.density.CorrelationFunction(bins=int(round(R_MAX / WIDTH)), r_max=R_MAX)
    cf.compute(system=(box, points), values=values)
    return cf.bin_centers, cf.correlation, cf.bin_counts


@pytest.mark.parametrize("m", [2, 4])
def test_orientation_correlation_equals_freud(sampled, m):
    s = staples.read_state(sampled / "final.xyz")
    assert s.strain > 0.3
    v = np.exp(1j * m * s.theta)
    centres, corr, counts = freud_correlation(s, v)
    S = abs(v.mean())
    r, G, pairs = read_curve(sampled / f"g{m}.csv", "G")
    assert r[0] == 0  # the first row is the i = j term
    r, G, pairs = r[1:], G[1:], pairs[1:]
    assert np.allclose(r, centres, rtol=0, atol=1e-12)
    assert pairs.sum() > 30000
    assert np.max(np.abs(corr.imag)) < 1e-12  # symmetric pairs: the mean is real
    # (the CSV holds 10 significant digits; |cos| <= 1)
    agree(G, pairs, corr.real - S * S, counts, rounding_slack(s, pairs), 1.0)
    # And the S_m^2 the project subtracts is the one of these angles.
    obs = json.loads((sampled / "observables.json").read_text())
    assert obs[f"g{m}_S_squared"] == pytest.approx(S * S, rel=1e-12)


def test_angular_velocity_correlation_equals_freud(sampled):
    s = staples.read_state(sampled / "final.xyz")
    info = json.loads(cli("info", "--A", s.A, "--drag", s.drag).stdout)
    torque = np.asarray(staples.evaluate(s)["torque"])
    # Overdamped rotation (docs/physics.md): theta-dot = tau / I - gamma-dot f(theta),
    # f(theta) = (1 - C cos 2 theta) / 2.
    omega = torque / info["I"] - RATE * (1 - info["C"] * np.cos(2 * s.theta)) / 2
    centres, corr, counts = freud_correlation(s, omega)
    r, C, pairs = read_curve(sampled / "c_omega.csv", "C_omega")
    # The first row of c_omega.csv is r = 0, the variance; the bins follow.
    assert r[0] == 0
    var = (np.mean(omega * omega) - omega.mean() ** 2) / RATE**2
    assert C[0] == pytest.approx(var, rel=1e-9)
    r, C, pairs = r[1:], C[1:], pairs[1:]
    assert np.allclose(r, centres, rtol=0, atol=1e-12)
    expect = (corr - omega.mean() ** 2) / RATE**2
    bound = (np.max(np.abs(omega)) ** 2 + omega.mean() ** 2) / RATE**2
    agree(C, pairs, expect, counts, rounding_slack(s, pairs), bound)
