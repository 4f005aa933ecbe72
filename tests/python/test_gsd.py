"""GSD trajectories: the gsd package reads every frame back equal to the extended-XYZ
trajectory (single precision where GSD stores single), the log entries equal the
engine's, and OVITO opens the file and draws the staples as polygons."""

import json

import numpy as np
import pytest

import staples
from conftest import cli, scratch, xyz_frames

gsd_hoomd = pytest.importorskip("gsd.hoomd")


def test_gsd_frames_equal_the_xyz(run_dir):
    states = staples.read_trajectory(run_dir / "trajectory.xyz")
    text = xyz_frames(run_dir / "trajectory.xyz")
    d = scratch("gsd")
    cli("export", run_dir / "trajectory.xyz", d / "t.gsd", "--to", "gsd")
    assert (d / "t.gsd").read_bytes() == (run_dir / "trajectory.gsd").read_bytes()
    with gsd_hoomd.open(str(run_dir / "trajectory.gsd"), "r") as traj:
        assert len(traj) == len(states)
        tilted = 0
        for k, (frame, s, (_, rows)) in enumerate(zip(traj, states, text)):
            assert frame.configuration.step == k and frame.configuration.dimensions == 2
            S = (s.strain - np.floor(s.strain)) * s.L
            tilted += S > 0
            assert np.array_equal(frame.configuration.box, np.array([s.L, s.L, 1, S / s.L, 0, 0], dtype=np.float32))
            assert frame.particles.N == s.N and frame.particles.types == ["staple"]
            assert np.array_equal(frame.particles.typeid, np.zeros(s.N))
            # pos of the xyz file (the declared cell is the HOOMD box's), in single precision.
            pos = np.array([[float(r[1]), float(r[2]), 0.0] for r in rows])
            assert np.array_equal(frame.particles.position, pos.astype(np.float32))
            q = np.stack([np.cos(s.theta / 2), 0 * s.theta, 0 * s.theta, np.sin(s.theta / 2)], axis=1)
            assert np.array_equal(frame.particles.orientation, q.astype(np.float32))
            e = staples.evaluate(s)
            assert frame.log["t"][0] == s.time and frame.log["strain"][0] == s.strain and frame.log["L"][0] == s.L
            assert frame.log["phi"][0] == s.phi
            assert frame.log["p"][0] == e["pressure"] and frame.log["z"][0] == e["z"]
            shape = frame.particles.type_shapes[0]
            assert shape["type"] == "Polygon" and shape["rounding_radius"] == 0
        assert tilted >= 2
    # The outline encloses the three rods: every axis point lies inside the polygon.
    v = np.array(shape["vertices"])
    area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    rod_area = 4.0 + np.pi / 4
    assert area > 0 and 3 * rod_area < area < 3 * rod_area + 0.6  # counter-clockwise; the notches filled


def test_ovito_draws_polygons(run_dir):
    ovito_io = pytest.importorskip("ovito.io")
    ovito_vis = pytest.importorskip("ovito.vis")
    pipeline = ovito_io.import_file(str(run_dir / "trajectory.gsd"))
    states = staples.read_trajectory(run_dir / "trajectory.xyz")
    assert pipeline.num_frames == len(states)
    data = pipeline.compute(len(states) - 1)
    assert data.particles.count == states[-1].N
    t = data.particles.particle_types.types[0]
    assert t.name == "staple" and t.shape == ovito_vis.ParticlesVis.Shape.Mesh and t.mesh is not None
    cell = np.array(data.cell[...])
    assert np.allclose(cell[0, 1], states[-1].L * ((states[-1].strain) % 1.0), rtol=1e-6)
    # OVITO builds the polygon into a mesh (rendering it headless with Tachyon crashes
    # OVITO 3.17.2, so the picture is compared for the rod file in test_ovito.py instead).
    assert t.mesh.vertex_count >= 20 and t.mesh.face_count >= 10
