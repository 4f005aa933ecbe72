"""The Python package is all there or not there (issue 25): a configured, unbuilt tree
has no build/python/staples/; without its compiled half `import staples` raises an
ImportError that says how to build it; Simulation.run() writes the [render] table's
frames as `staples run` does."""

import os
import shutil
import subprocess
import sys

import pytest

import staples
from conftest import SCENE, SOURCE, cli, scratch


def test_configure_alone_makes_no_package_directory():
    d = scratch("package_configure")
    r = subprocess.run(["cmake", "-S", str(SOURCE), "-B", str(d / "build"), "-DCMAKE_BUILD_TYPE=Release",
                        "-DSTAPLES_TESTS=OFF", "-DSTAPLES_BENCH=OFF"], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    if not (d / "build" / "python").exists():
        pytest.skip("this configuration has no Python module (pybind11 not found)")
    assert not (d / "build" / "python" / "staples").exists(), \
        "configure made build/python/staples/ without the compiled module"
    # The built tree has both halves together.
    package = os.path.dirname(staples.__file__)
    names = os.listdir(package)
    assert "__init__.py" in names and any(n.startswith("_core") and n.endswith(".so") for n in names), names


def test_import_without_the_extension_says_how_to_build_it():
    d = scratch("package_half")
    (d / "staples").mkdir()
    shutil.copy(SOURCE / "python/staples/__init__.py", d / "staples" / "__init__.py")
    env = dict(os.environ, PYTHONPATH=str(d))
    r = subprocess.run([sys.executable, "-c", "import staples"], capture_output=True, text=True, env=env, cwd=d)
    assert r.returncode != 0
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: staples: the compiled module staples._core is missing"), r.stderr
    assert "cmake --build build --target staples_python" in last, r.stderr


@pytest.mark.skipif(not staples.has_render, reason="built without the renderer")
def test_simulation_run_writes_the_render_table_as_staples_run_does():
    d = scratch("package_render")
    scene = d / "scene.toml"
    scene.write_text(SCENE + '\n[render]\nevery = 10.0\nwidth = 64\nheight = 64\npng = "frames/f_%03d.png"\ngl = "osmesa"\n')
    sim = staples.Simulation(scene, out=d / "py")
    assert sim.run()["status"] == "ok"
    cli("run", scene, "--out", d / "cli", "--quiet", "--threads", "1")
    py_frames = sorted(p.name for p in (d / "py" / "frames").iterdir())
    cli_frames = sorted(p.name for p in (d / "cli" / "frames").iterdir())
    assert py_frames and py_frames == cli_frames
    assert (d / "py" / "frames" / py_frames[-1]).read_bytes() == (d / "cli" / "frames" / cli_frames[-1]).read_bytes()


def test_simulation_run_refuses_what_does_not_fit_unless_forced(monkeypatch):
    d = scratch("package_budget")
    scene = d / "scene.toml"
    scene.write_text(SCENE)
    monkeypatch.setenv("STAPLES_DISK_AVAILABLE", "100")
    with pytest.raises(staples.InputError, match=r"the run would write about .* is free \(STAPLES_DISK_AVAILABLE\)"):
        staples.Simulation(scene, out=d / "py").run()
    assert not (d / "py").exists()
    assert staples.Simulation(scene, out=d / "py").run(force=True)["status"] == "ok"
