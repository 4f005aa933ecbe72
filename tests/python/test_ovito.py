"""The OVITO rod file: the end points implied by OVITO's Position, Orientation and
Aspherical Shape are the engine's; OVITO's software renderer (Tachyon, headless) covers
the pixels that `staples render` covers; tools/ovito_staples.py loads it."""

import math
import subprocess
import sys

import numpy as np
import pytest

import staples
from conftest import SOURCE, scratch

ovito_io = pytest.importorskip("ovito.io")
ovito_vis = pytest.importorskip("ovito.vis")


def quat_rotate(q, v):
    """Rotates v by OVITO's quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    u = np.array([x, y, z])
    return 2 * np.dot(u, v) * u + (w * w - np.dot(u, u)) * v + 2 * w * np.cross(u, v)


def test_end_points_equal_the_engines(run_dir):
    states = staples.read_trajectory(run_dir / "trajectory.xyz")
    pipeline = ovito_io.import_file(str(run_dir / "trajectory.ovito.xyz"))
    assert pipeline.num_frames == len(states)
    for k in (0, len(states) - 1):
        p = pipeline.compute(k).particles
        want = staples.rod_axes(states[k]).reshape(-1, 2, 2)
        pos, q, shape = p.positions[...], p.orientations[...], p["Aspherical Shape"][...]
        mol = p["Molecule Identifier"][...]
        assert p.count == 3 * states[k].N and np.array_equal(mol, np.repeat(np.arange(1, states[k].N + 1), 3))
        assert np.allclose(shape[:, :2], 0.5) and np.allclose(shape[:, 2], states[k].A)
        exact = p["axis"][...]
        assert p["axis"].dtype == np.float64 and pos.dtype == np.float64
        # Position -+ axis/2: the engine's ends to 1e-9.
        assert np.abs(pos[:, :2] - 0.5 * exact[:, :2] - want[:, 0]).max() < 1e-9
        assert np.abs(pos[:, :2] + 0.5 * exact[:, :2] - want[:, 1]).max() < 1e-9
        # What OVITO draws: the local z axis turned by Orientation, Aspherical Shape's length
        # (both single precision in OVITO).
        for r in range(p.count):
            axis = quat_rotate(q[r].astype(float), np.array([0.0, 0.0, 1.0]))
            ends = [pos[r] - 0.5 * shape[r, 2] * axis, pos[r] + 0.5 * shape[r, 2] * axis]
            assert np.abs(ends[0][:2] - want[r, 0]).max() < 1e-5 and np.abs(ends[1][:2] - want[r, 1]).max() < 1e-5
            assert abs(ends[0][2]) < 1e-6
        assert "Color" in p.keys()


def covered(rgb):
    """Pixels that are not white (the background of both renderers)."""
    return (255 * 3 - rgb[:, :, :3].astype(int).sum(axis=2)) > 30


def ovito_image(pipeline, center, width, size):
    vp = ovito_vis.Viewport(type=ovito_vis.Viewport.Type.Top, camera_pos=(center[0], center[1], 50.0),
                            camera_dir=(0, 0, -1), fov=width / 2)
    renderer = ovito_vis.TachyonRenderer(antialiasing=True, ambient_occlusion=False, shadows=False)
    img = vp.render_image(size=(size, size), renderer=renderer, background=(1, 1, 1))
    a = np.frombuffer(img.constBits(), dtype=np.uint8, count=img.sizeInBytes())
    return a.reshape(size, img.bytesPerLine() // 4, 4)[:, :size, [2, 1, 0]]  # BGRA


def test_tachyon_covers_the_pixels_of_staples_render(run_dir):
    if not staples.has_render:
        pytest.skip("built without the renderer")
    d = scratch("ovito_render")
    state = staples.read_trajectory(run_dir / "trajectory.xyz")[-1]
    state.write(d / "frame.xyz")
    staples.export_trajectory(d / "frame.xyz", "ovito", d / "frame.ovito.xyz")
    sys.path.insert(0, str(SOURCE / "tools"))
    import ovito_staples
    pipeline = ovito_staples.load(str(d / "frame.ovito.xyz"))
    pipeline.add_to_scene()
    # A window of 24 D at 300 pixels (12.5 pixels per D, a rod 12.5 pixels wide).
    size, width = 300, 24.0
    try:
        got = covered(ovito_image(pipeline, (0.0, 0.0), width, size))
    finally:
        pipeline.remove_from_scene()
    img = staples.render(state, size, size, color="distinct", images=False, overlay=False,
                         window=[0.0, 0.0, width], gl="osmesa")
    want = covered(img)
    # staples render draws the box edges; OVITO here does not: leave them out.
    band = np.zeros((size, size), bool)
    for edge in (-0.5 * state.L, 0.5 * state.L):
        c = int((edge + width / 2) / width * size)
        if 0 <= c < size:
            band[:, max(0, c - 2):c + 3] = True
            band[max(0, size - c - 2):size - c + 3, :] = True
    got, want = got & ~band, want & ~band
    both, either = np.logical_and(got, want).sum(), np.logical_or(got, want).sum()
    assert want.sum() > 0.2 * size * size
    assert both / either > 0.9, (both, either, got.sum(), want.sum())
    # A mirrored view (OVITO's image flipped) agrees far less: the test sees the geometry.
    flipped = got[:, ::-1]
    assert np.logical_and(flipped, want).sum() / np.logical_or(flipped, want).sum() < 0.7


def test_ovito_script_runs(run_dir):
    r = subprocess.run([sys.executable, str(SOURCE / "tools" / "ovito_staples.py"), str(run_dir / "trajectory.ovito.xyz")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "spherocylinder" in r.stdout
