"""Every shape downstream of the engine, from Python: runs of bidisperse disks, bidisperse
rods and an L-shaped composite by the CLI (trajectory.xyz, .gsd and .ovito.xyz), read
back by the gsd package and OVITO, and by the staples module (State of every shape,
read_state, evaluate against `staples eval`, render against `staples render`)."""

import json
import math

import numpy as np
import pytest

import staples
from conftest import cli, read_png, scratch, xyz_frames

OUTPUT = """
[integrator]
method = "heun"
dt = 0.05
[output]
dir = "out"
every = 2.0
trajectory_every = 4.0
checkpoint_every = 0
trajectory_format = ["xyz", "gsd", "ovito"]
"""

SCENES = {
    # 50:50 disks of diameters 1 and 1.4, compressed into contact.
    "disk": """
[system]
N = 40
shape = "disk"
diameters = [1.0, 1.4]
fractions = [0.5, 0.5]
phi0 = 0.5
seed = 5
[[stage]]
protocol = "compress"
rate = 0.02
until_phi = 0.86
""",
    # Spherocylinders of aspect ratio A/D = 2, diameters 1 and 1.4 (axes 2 and 2.8).
    "rod": """
[system]
N = 40
shape = "rod"
A = 2.0
diameters = [1.0, 1.4]
fractions = [0.5, 0.5]
phi0 = 0.3
seed = 6
[[stage]]
protocol = "compress"
rate = 0.02
until_phi = 0.8
""",
    # An L of two rods of length 3 sharing an end.
    "composite": """
[system]
N = 30
shape = "composite"
rods = [[0.0, 0.0, 3.0, 0.0], [0.0, 0.0, 0.0, 3.0]]
phi0 = 0.3
seed = 7
[[stage]]
protocol = "compress"
rate = 0.02
until_phi = 0.72
""",
}

L_RODS = [[0.0, 0.0, 3.0, 0.0], [0.0, 0.0, 0.0, 3.0]]


@pytest.fixture(scope="module")
def runs():
    out = {}
    for kind, scene in SCENES.items():
        d = scratch("shapes_" + kind)
        (d / "scene.toml").write_text(scene + OUTPUT)
        cli("run", d / "scene.toml", "--out", d / "out", "--quiet", "--threads", "1")
        out[kind] = d / "out"
    return out


def columns(header):
    """Column name -> first word index of an extended-XYZ Properties string."""
    props = header.split("Properties=")[1].split()[0].split(":")
    out, k = {}, 0
    for name, _, n in zip(props[0::3], props[1::3], props[2::3]):
        out[name] = k
        k += int(n)
    return out


def xyz_table(path):
    """Per frame: (header, positions N x 2, theta N, diameter N or None) from the text."""
    frames = []
    for header, rows in xyz_frames(path):
        c = columns(header)
        x = "x_le" if "x_le" in c else "pos"
        pos = np.array([[float(r[c[x]]), float(r[c["pos"] + 1])] for r in rows])
        theta = np.array([float(r[c["theta"]]) for r in rows])
        diameter = np.array([float(r[c["diameter"]]) for r in rows]) if "diameter" in c else None
        frames.append((header, pos, theta, diameter))
    return frames


def header_value(header, key):
    word = header.split(key + "=")[1]
    return word[1:].split('"')[0] if word.startswith('"') else word.split()[0]


def polygon_area(v):
    v = np.asarray(v, float)
    return 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])


def segment_distance(p, a, b):
    d = b - a
    t = np.clip(np.dot(p - a, d) / max(np.dot(d, d), 1e-300), 0.0, 1.0)
    return np.linalg.norm(p - (a + t * d))


# ---- the state files themselves -------------------------------------------------------------

def test_state_files_carry_the_shape_and_sizes(runs):
    for kind in ("disk", "rod"):
        header, pos, theta, diameter = xyz_table(runs[kind] / "trajectory.xyz")[-1]
        assert header_value(header, "Shape") == kind and header_value(header, "Diameters") == "1 1.3999999999999999"
        assert sorted(set(diameter)) == [1.0, 1.4] and np.sum(diameter == 1.0) == 20
        s = staples.read_state(runs[kind] / "final.xyz")
        assert s.shape == kind and np.array_equal(s.diameters, xyz_table(runs[kind] / "final.xyz")[0][3])
        assert s.species == [(1.0, 0.5), (1.4, 0.5)]
    header, *_ = xyz_table(runs["composite"] / "final.xyz")[0]
    assert header_value(header, "Shape") == "composite"
    s = staples.read_state(runs["composite"] / "final.xyz")
    # The composite's rods as the file gives them (its Rods=), the body frame's about r_i.
    assert s.shape == "composite" and np.array_equal(s.rods, np.array(L_RODS)) and list(s.diameters) == [1.0] * 30
    assert s.body_rods.shape == (2, 2, 2) and staples.rod_axes(s).shape == (30, 2, 2, 2)
    lengths = np.linalg.norm(s.body_rods[:, 1] - s.body_rods[:, 0], axis=1)
    assert np.allclose(lengths, 3.0, atol=1e-12)
    # The two body rods still meet at one end, at a right angle.
    ends = s.body_rods.reshape(4, 2)
    assert min(np.linalg.norm(ends[i] - ends[j]) for i in (0, 1) for j in (2, 3)) < 1e-12
    u, v = (s.body_rods[:, 1] - s.body_rods[:, 0])
    assert abs(np.dot(u, v)) < 1e-12


# ---- GSD --------------------------------------------------------------------------------------

def gsd_frames(path):
    hoomd = pytest.importorskip("gsd.hoomd")
    with hoomd.open(str(path), "r") as traj:
        return [f for f in traj]


def check_common(frames, table):
    assert len(frames) == len(table)
    for k, (f, (header, pos, theta, _)) in enumerate(zip(frames, table)):
        L = float(header.split('Lattice="')[1].split()[0])
        assert f.configuration.step == k and f.configuration.dimensions == 2
        assert np.array_equal(f.configuration.box, np.array([L, L, 1, 0, 0, 0], np.float32))
        assert np.array_equal(f.particles.position[:, :2], pos.astype(np.float32))
        q = np.stack([np.cos(theta / 2), 0 * theta, 0 * theta, np.sin(theta / 2)], axis=1)
        assert np.array_equal(f.particles.orientation, q.astype(np.float32))


def test_gsd_disks_are_spheres_with_diameters(runs):
    d = scratch("shapes_gsd_disk")
    cli("export", runs["disk"] / "trajectory.xyz", d / "t.gsd", "--to", "gsd")
    assert (d / "t.gsd").read_bytes() == (runs["disk"] / "trajectory.gsd").read_bytes()
    frames, table = gsd_frames(d / "t.gsd"), xyz_table(runs["disk"] / "trajectory.xyz")
    check_common(frames, table)
    for f, (header, pos, theta, diameter) in zip(frames, table):
        # One type per diameter, a Sphere of that diameter; particles/diameter per particle.
        assert f.particles.types == ["disk_1", "disk_1.4"]
        assert f.particles.type_shapes == [{"type": "Sphere", "diameter": 1.0}, {"type": "Sphere", "diameter": 1.4}]
        assert np.array_equal(f.particles.diameter, diameter.astype(np.float32))
        by_type = np.array([f.particles.type_shapes[t]["diameter"] for t in f.particles.typeid])
        assert np.array_equal(by_type, diameter)
        L = float(header.split('Lattice="')[1].split()[0])
        phi = np.sum(np.pi * diameter ** 2 / 4) / L ** 2
        assert f.log["phi"][0] == pytest.approx(phi, rel=1e-12)
    assert frames[-1].log["z"][0] > 2  # the last frame is a packing in contact


def test_gsd_rods_are_rounded_axis_polygons(runs):
    frames, table = gsd_frames(runs["rod"] / "trajectory.gsd"), xyz_table(runs["rod"] / "trajectory.xyz")
    check_common(frames, table)
    A = 2.0
    f, (_, pos, theta, diameter) = frames[-1], table[-1]
    assert f.particles.types == ["rod_1", "rod_1.4"]
    for t, dd in enumerate((1.0, 1.4)):
        shape = f.particles.type_shapes[t]
        assert shape["type"] == "Polygon" and shape["rounding_radius"] == pytest.approx(dd / 2, rel=1e-9)
        # The axis' ends and its midpoint (OVITO needs 3 vertices), rounded by d / 2.
        assert np.allclose(shape["vertices"], [[-A * dd / 2, 0], [A * dd / 2, 0], [0, 0]], rtol=1e-9, atol=0)
    # Each particle's type polygon, turned by its orientation and moved to its position,
    # has the engine's rod ends (staples.rod_axes), and its rounding radius is d_i / 2.
    s = staples.read_trajectory(runs["rod"] / "trajectory.xyz")[-1]
    axes = staples.rod_axes(s)[:, 0]
    assert np.array_equal(s.positions, pos)
    for i in range(s.N):
        shape = f.particles.type_shapes[f.particles.typeid[i]]
        w, _, _, z = f.particles.orientation[i].astype(float)
        c, sn = w * w - z * z, 2 * w * z
        R = np.array([[c, -sn], [sn, c]])
        ends = [f.particles.position[i, :2] + R @ np.array(v) for v in shape["vertices"][:2]]
        assert np.abs(ends[0] - axes[i, 0]).max() < 1e-4 and np.abs(ends[1] - axes[i, 1]).max() < 1e-4
        assert shape["rounding_radius"] == pytest.approx(diameter[i] / 2, rel=1e-9)


def test_gsd_composite_is_the_union_outline(runs):
    frames = gsd_frames(runs["composite"] / "trajectory.gsd")
    check_common(frames, xyz_table(runs["composite"] / "trajectory.xyz"))
    f = frames[0]
    assert f.particles.types == ["composite"]
    shape = f.particles.type_shapes[0]
    assert shape["type"] == "Polygon" and shape["rounding_radius"] == 0
    v = np.array(shape["vertices"])
    # The union of two capsules of radius 1/2 along (0,0)-(3,0) and (0,0)-(0,3): the two
    # capsules (3 + pi/4 each) less their common part, the square [0, 1/2]^2 and three
    # quarter disks: 5.75 + 5 pi / 16 (the caps drawn as 16 chords lose about 0.01).
    want = 5.75 + 5 * math.pi / 16
    assert want - 0.015 < polygon_area(v) < want
    # Every vertex lies on the union's boundary: at 1/2 from the nearest axis (a chord's
    # sag below it where two outlines cross), in the body frame of the state.
    s = staples.read_state(runs["composite"] / "final.xyz")
    rods = s.body_rods
    for p in v:
        dist = min(segment_distance(p, r[0], r[1]) for r in rods)
        assert 0.5 - 0.5 * (1 - math.cos(math.pi / 16)) - 1e-6 < dist < 0.5 + 1e-6


def test_ovito_reads_the_shapes_gsd_files(runs):
    ovito_io = pytest.importorskip("ovito.io")
    ovito_vis = pytest.importorskip("ovito.vis")
    # Disks: OVITO takes particles/diameter as each particle's radius (half of it).
    data = ovito_io.import_file(str(runs["disk"] / "trajectory.gsd")).compute(0)
    table = xyz_table(runs["disk"] / "trajectory.xyz")
    assert data.particles.count == 40
    assert np.allclose(data.particles["Radius"][...], table[0][3] / 2, rtol=1e-7)
    assert np.allclose(data.particles.positions[...][:, :2], table[0][1], atol=1e-5)
    # and each type's Sphere diameter as the type's radius.
    types = data.particles.particle_types.types
    assert [t.name for t in types] == ["disk_1", "disk_1.4"]
    assert [t.radius for t in types] == pytest.approx([0.5, 0.7])
    # Rods and the composite: OVITO builds each type's polygon (the rod's rounded) into a mesh.
    for kind, names in (("rod", ["rod_1", "rod_1.4"]), ("composite", ["composite"])):
        data = ovito_io.import_file(str(runs[kind] / "trajectory.gsd")).compute(0)
        types = data.particles.particle_types.types
        assert [t.name for t in types] == names
        for t in types:
            assert t.shape == ovito_vis.ParticlesVis.Shape.Mesh and t.mesh is not None and t.mesh.face_count >= 8
        verts = types[-1].mesh.get_vertices()
        if kind == "rod":  # the rounded rod of diameter 1.4 reaches A d / 2 + d / 2 along x
            assert np.max(verts[:, 0]) == pytest.approx(0.5 * 2.0 * 1.4 + 0.7, rel=1e-3)
            assert np.max(verts[:, 1]) == pytest.approx(0.7, rel=1e-3)


def test_ovito_rod_file_of_disks_has_their_radii(runs):
    ovito_io = pytest.importorskip("ovito.io")
    p = ovito_io.import_file(str(runs["disk"] / "trajectory.ovito.xyz")).compute(0).particles
    _, pos, _, diameter = xyz_table(runs["disk"] / "trajectory.xyz")[0]
    shape = p["Aspherical Shape"][...]
    assert p.count == 40 and np.allclose(shape[:, 0], diameter / 2) and np.allclose(shape[:, 2], 0.0)
    assert np.allclose(p.positions[...][:, :2], pos, atol=1e-9)


# ---- the staples module -----------------------------------------------------------------------

def state_from_text(path, kind):
    """A State made from the numbers of a state file, read here from its text."""
    header, pos, theta, diameter = xyz_table(path)[0]
    L = float(header.split('Lattice="')[1].split()[0])
    kw = {}
    if kind == "rod":
        kw["A"] = float(header_value(header, "A"))
    if diameter is not None:
        kw["diameters"] = diameter
    if kind == "composite":
        kw["rods"] = np.array([float(x) for x in header_value(header, "Rods").split()]).reshape(-1, 4)
    return staples.State(pos, theta, L=L, shape=kind, **kw)


@pytest.mark.parametrize("kind", ["disk", "rod", "composite"])
def test_state_of_every_shape_evaluates_as_staples_eval(runs, kind):
    path = runs[kind] / "final.xyz"
    s = state_from_text(path, kind)
    assert s.shape == kind and s.N == {"disk": 40, "rod": 40, "composite": 30}[kind]
    want = json.loads(cli("eval", path).stdout)
    got = staples.evaluate(s)
    assert want["shape"] == kind and got["shape"] == kind
    assert want["energy"] > 0 and want["contacts"] > 0
    for key in ("N", "L", "phi", "energy", "pressure", "contacts", "z", "max_overlap"):
        assert got[key] == want[key], key
    assert np.array_equal(got["force"], np.array(want["force"]))
    assert np.array_equal(got["torque"], np.array(want["torque"]))
    # The state written from Python is the CLI's file, bit for bit.
    out = scratch("shapes_module_" + kind) / "again.xyz"
    s.write(out)
    assert out.read_text().splitlines()[2:] == path.read_text().splitlines()[2:]
    assert staples.evaluate(staples.read_state(out))["energy"] == want["energy"]


def test_disk_state_sizes_matter():
    # Two disks 1.1 apart. docs/physics.md: U = (1/2)(1 - d/D_ij)^2 with D_ij = (D_i + D_j)/2,
    # a force of magnitude (1/D_ij)(1 - d/D_ij) along the line of centres.
    pos = np.array([[0.0, 0.0], [1.1, 0.0]])
    for diameters, D_ij in (([1.4, 1.4], 1.4), ([1.0, 1.4], 1.2), ([1.0, 1.0], None)):
        e = staples.evaluate(staples.State(pos, np.zeros(2), L=10.0, shape="disk", diameters=diameters))
        if D_ij is None:
            assert e["contacts"] == 0 and e["energy"] == 0
            continue
        assert e["contacts"] == 1
        assert e["energy"] == pytest.approx(0.5 * (1 - 1.1 / D_ij) ** 2, rel=1e-12)
        assert e["force"][0, 0] == pytest.approx(-(1 - 1.1 / D_ij) / D_ij, rel=1e-12)
        assert e["force"][1, 0] == -e["force"][0, 0] and e["force"][0, 1] == 0
        assert np.all(e["torque"] == 0)


def test_state_shape_errors():
    pos, th = np.zeros((2, 2)), np.zeros(2)
    with pytest.raises(staples.InputError, match="diameters"):
        staples.State(pos, th, L=10.0, shape="disk", diameters=[1.0])
    with pytest.raises(staples.InputError, match="rods"):
        staples.State(pos, th, L=10.0, shape="staple", rods=L_RODS)
    with pytest.raises(staples.InputError, match="rods"):
        staples.State(pos, th, L=10.0, shape="composite")
    with pytest.raises(staples.InputError, match="shape"):
        staples.State(pos, th, L=10.0, shape="cube")
    with pytest.raises(staples.InputError, match="diameters"):
        staples.State(pos, th, L=10.0, shape="disk", diameters=[1.0, -1.0])


@pytest.mark.parametrize("kind", ["disk", "rod", "composite"])
def test_render_of_every_shape_equals_staples_render(runs, kind):
    if not staples.has_render:
        pytest.skip("built without the renderer")
    d = scratch("shapes_render_" + kind)
    s = staples.read_state(runs[kind] / "final.xyz")
    img = staples.render(s, 96, 96, color="distinct", overlay=False, gl="osmesa")
    cli("render", runs[kind] / "final.xyz", "--out", d, "--png", "f_%d.png", "--size", "96x96", "--no-overlay",
        "--gl", "osmesa")
    assert np.array_equal(img, read_png(next(d.glob("f_*.png"))))
    # The particles cover about phi of the box (the box fills the image less a margin).
    covered = (255 * 3 - img[:, :, :3].astype(int).sum(axis=2)) > 30
    assert covered.mean() > 0.25
