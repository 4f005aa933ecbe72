"""Every kind of extended-XYZ file the project writes opens in ASE and OVITO with N
particles inside the declared cell (Lattice + Origin), pbc T T F."""

import numpy as np
import pytest

import staples
from conftest import SOURCE, cli, scratch, xyz_frames


def kinds(run_dir):
    """(path, frames, particles per frame, all inside the cell) of every kind of file. The
    rod files keep each staple's rods together around r_i, so rods of staples on the box
    edge stick out of the cell (OVITO draws them whole)."""
    d = scratch("formats")
    state = staples.read_state(run_dir / "final.xyz")
    untilted = staples.State(state.positions, state.theta, L=state.L, strain=0.0)
    untilted.write(d / "untilted.xyz")
    cli("export", run_dir / "trajectory.xyz", d / "rods.xyz", "--to", "ovito")
    n = state.N
    return [
        (run_dir / "final.xyz", 1, n, True),                 # sheared: tilted cell, x_le column
        (run_dir / "last_good.xyz", 1, n, True) if (run_dir / "last_good.xyz").exists() else (d / "untilted.xyz", 1, n, True),
        (d / "untilted.xyz", 1, n, True),
        (run_dir / "trajectory.xyz", None, n, True),         # untilted and tilted frames
        (run_dir / "trajectory.ovito.xyz", None, 3 * n, False),
        (d / "rods.xyz", None, 3 * n, False),
        (SOURCE / "docs" / "accuracy" / "packing_0.55.xyz", 1, None, True),
        (SOURCE / "bench" / "scenes" / "packing_1024_0.55.xyz", 1, 1024, True),
    ]


def cell_fractions(positions, cell, origin):
    """Fractional coordinates of positions in the cell (rows = cell vectors) at origin."""
    return np.linalg.solve(np.asarray(cell).T, (np.asarray(positions) - np.asarray(origin)).T).T


def test_ase_reads_every_kind(run_dir):
    ase_io = pytest.importorskip("ase.io")
    for path, nframes, n, inside in kinds(run_dir):
        text_frames = xyz_frames(path)
        frames = ase_io.read(str(path), index=":", format="extxyz")
        assert len(frames) == len(text_frames), path
        if nframes:
            assert len(frames) == nframes
        for atoms, (_, rows) in zip(frames, text_frames):
            assert len(atoms) == len(rows) and (n is None or len(atoms) == n), path
            assert list(atoms.pbc) == [True, True, False]
            f = cell_fractions(atoms.positions, atoms.cell[:], atoms.info["Origin"])
            assert not inside or (np.all(f >= -1e-12) and np.all(f < 1 + 1e-12)), path
            assert np.array_equal(atoms.positions[:, :2], np.array([[float(r[1]), float(r[2])] for r in rows]))


def test_ovito_reads_every_kind(run_dir):
    ovito_io = pytest.importorskip("ovito.io")
    for path, _, n, inside in kinds(run_dir):
        text_frames = xyz_frames(path)
        pipeline = ovito_io.import_file(str(path))
        assert pipeline.num_frames == len(text_frames), path
        for k in sorted({0, len(text_frames) - 1}):
            data = pipeline.compute(k)
            rows = text_frames[k][1]
            assert data.particles.count == len(rows) and (n is None or data.particles.count == n)
            cell = np.array(data.cell[...])
            assert tuple(data.cell.pbc) == (True, True, False)
            f = cell_fractions(data.particles.positions[...], cell[:, :3].T, cell[:, 3])
            assert not inside or (np.all(f >= -1e-9) and np.all(f < 1 + 1e-9)), (path, k)
