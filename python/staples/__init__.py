"""Staples from Python: state files, forces, simulations and the headless renderer.

    import staples
    s = staples.read_state("out/demo/final.xyz")   # positions (N x 2), theta (N), L, strain, time
    e = staples.evaluate(s)                          # the keys of `staples eval`; force N x 2, torque N
    sim = staples.Simulation("scene.toml", overrides={"system.N": 64}, out="out/py")
    sim.run()                                        # the scene's stages, as `staples run`
    sim.measurements                                 # measurements.csv as a NumPy structured array
    img = staples.render(s, 512, 512, color="orientation")   # H x W x 4 uint8

Errors are staples.InputError (a ValueError) and staples.SimulationError (a RuntimeError)
with the messages the command line prints.
"""

import json as _json
import math as _math
import os as _os

import numpy as _np

try:
    from . import _core  # noqa: F401
except ImportError as _e:  # the compiled half is missing: say how to build it
    raise ImportError(
        "staples: the compiled module staples._core is missing from %s (%s); build it with "
        "`cmake -S . -B build && cmake --build build --target staples_python` and put build/python on "
        "PYTHONPATH, or install the package with `pip install .` (docs/outputs.md, 'Python')"
        % (_os.path.dirname(__file__), _e)) from None

from ._core import (  # noqa: F401
    InputError,
    SimulationError,
    State,
    __version__,
    evaluate,
    export_trajectory,
    has_render,
    read_state,
    read_trajectory,
    rod_axes,
    write_state,
)

if has_render:
    from ._core import render  # noqa: F401

__all__ = [
    "InputError", "SimulationError", "State", "Simulation", "evaluate", "export_trajectory",
    "read_state", "read_trajectory", "rod_axes", "write_state", "render", "read_measurements",
]


def _toml_value(value):
    """A Python value as a TOML literal for an override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if _math.isnan(value):
            return "nan"
        if _math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, (str, _os.PathLike)):
        return _json.dumps(str(value))
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise InputError("overrides: cannot write %r (%s) as a TOML value" % (value, type(value).__name__))


def _overrides(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return ["%s=%s" % (k, _toml_value(v)) for k, v in overrides.items()]
    return [str(o) for o in overrides]  # "key.path=value" strings, as --set takes them


def read_measurements(path):
    """measurements.csv as a structured array (one field per column)."""
    with open(path) as f:
        names = f.readline().strip().split(",")
        rows = [tuple(float(x) for x in line.split(",")) for line in f if line.strip()]
    return _np.array(rows, dtype=[(n, "f8") for n in names])


class Simulation:
    """A scene (TOML file) with overrides ({"system.N": 64, "stage.0.rate": 1e-3} or
    ["system.N=64", ...], as `--set`), writing its outputs to `out` (default: the
    scene's output.dir).

    run() runs the scene's stages from its initial state as `staples run` does (all the
    outputs are written) and returns a summary; step(n) takes n steps through the
    stages from the current state as `staples run` takes them (fixed steps, or
    heun_adaptive's controlled ones; after the last stage it relaxes) and records one
    measurement row. `state` is a copy of the current state; `measurements` the rows
    (structured array), `observables` the [observables] results of run()."""

    def __init__(self, scene, overrides=None, out=None):
        self._sim = _core_Simulation(str(scene), _overrides(overrides), None if out is None else str(out))
        self._rows = None

    def run(self, force=False):
        """Runs the scene as `staples run` does and writes what it writes: measurements,
        trajectory, final state, summary, checkpoint, observables and the [render] table's
        PNG frames and video. A run whose estimated memory or outputs do not fit the
        machine is refused (InputError) unless force=True, as `staples run --force`."""
        summary = self._sim.run(bool(force))
        self._rows = read_measurements(_os.path.join(self._sim.out_dir, "measurements.csv"))
        return summary

    def step(self, n=1):
        self._sim.step(int(n))

    @property
    def state(self):
        return self._sim.state

    @property
    def out_dir(self):
        return self._sim.out_dir

    @property
    def steps(self):
        return self._sim.steps

    @property
    def measurements(self):
        """The rows of run() (its measurements.csv), then one row per step() call."""
        dtype = [(c, "f8") for c in self._sim.columns]
        rows = [] if self._rows is None else self._rows.tolist()
        rows += [tuple(r) for r in self._sim.rows]
        return _np.array(rows, dtype=dtype)

    @property
    def observables(self):
        path = _os.path.join(self._sim.out_dir, "observables.json")
        if not self._sim.ran or not _os.path.exists(path):
            return {}
        with open(path) as f:
            return _json.load(f)


from ._core import _Simulation as _core_Simulation  # noqa: E402
