"""Shared helpers of the Python tests: the staples CLI, scratch directories under the
build tree, a small scene, and a PNG reader (zlib only)."""

import json
import os
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

BIN = os.environ.get("STAPLES_BIN", "staples")
SOURCE = Path(os.environ.get("STAPLES_SOURCE", Path(__file__).resolve().parents[2]))
TMP = Path(os.environ.get("STAPLES_TEST_TMP", "/tmp/staples_python_tests"))

# 48 staples compressed, then sheared past a strain of 0.5 (tilted frames), a trajectory.
SCENE = """
[system]
N = 48
phi0 = 0.25
seed = 7
[integrator]
method = "heun"
dt = 0.05
[[stage]]
protocol = "compress"
rate = 0.02
until_phi = 0.45
[[stage]]
protocol = "shear"
rate = 0.05
strain = 0.7
[output]
dir = "out"
every = 2.0
trajectory_every = 4.0
checkpoint_every = 0
"""


def cli(*args, check=True):
    r = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError("staples %s failed (%d): %s" % (" ".join(map(str, args)), r.returncode, r.stderr))
    return r


def scratch(name):
    d = TMP / name
    if d.exists():
        for p in sorted(d.rglob("*"), reverse=True):
            p.unlink() if p.is_file() or p.is_symlink() else p.rmdir()
    d.mkdir(parents=True, exist_ok=True)
    return d


@pytest.fixture(scope="session")
def run_dir():
    """A finished run of SCENE by the CLI (trajectory in all formats)."""
    d = scratch("run")
    scene = d / "scene.toml"
    scene.write_text(SCENE.replace('checkpoint_every = 0', 'checkpoint_every = 0\ntrajectory_format = ["xyz", "gsd", "ovito"]'))
    cli("run", scene, "--out", d / "out", "--quiet", "--threads", "1")
    return d / "out"


def read_png(path):
    """RGBA pixels (H x W x 4) of an 8-bit RGBA or RGB PNG, non-interlaced."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0
            channels = 4 if ctype == 6 else 3
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = width * channels
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=y * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, dtype=np.int32)
        for x in range(stride):
            a = cur[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 0:
                p = 0
            elif f == 1:
                p = a
            elif f == 2:
                p = b
            elif f == 3:
                p = (a + b) // 2
            else:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[x] = (line[x] + p) & 255
        out[y] = cur
        prev = cur
    img = out.reshape(height, width, channels)
    if channels == 3:
        img = np.concatenate([img, np.full((height, width, 1), 255, np.uint8)], axis=2)
    return img


def xyz_frames(path):
    """(header dict, rows as lists of strings) of every frame of an extended-XYZ file."""
    lines = Path(path).read_text().splitlines()
    frames, i = [], 0
    while i < len(lines):
        if not lines[i].strip():
            i += 1
            continue
        n = int(lines[i])
        frames.append((lines[i + 1], [l.split() for l in lines[i + 2:i + 2 + n]]))
        i += 2 + n
    return frames
