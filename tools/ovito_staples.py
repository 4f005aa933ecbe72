#!/usr/bin/env python3
"""Loads a Staples rod file (`staples export TRAJ.xyz --to ovito OUT.xyz`, or
trajectory.ovito.xyz of a run) into OVITO with every rod drawn as a spherocylinder.

    .venv/bin/python tools/ovito_staples.py OUT.xyz [--png image.png] [--size 800] [--frame K]

As a module: `pipeline = ovito_staples.load("OUT.xyz")` returns the OVITO pipeline
(its Particles visual element set to spherocylinders; the file's Aspherical Shape gives
radius D/2 and axis length A, Orientation turns the local z axis onto the rod's axis,
Molecule Identifier is the staple, Color its colour)."""

import argparse
import sys

from ovito.io import import_file
from ovito.vis import ParticlesVis, TachyonRenderer, Viewport


def _spherocylinders(frame, data):
    data.particles_.vis.shape = ParticlesVis.Shape.Spherocylinder
    if data.cell is not None:
        data.cell_.vis.enabled = False


def load(path):
    pipeline = import_file(path)
    pipeline.modifiers.append(_spherocylinders)
    return pipeline


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("file")
    ap.add_argument("--png", help="render this frame to a PNG (OVITO's Tachyon software renderer)")
    ap.add_argument("--size", type=int, default=800)
    ap.add_argument("--frame", type=int, default=0)
    args = ap.parse_args(argv)
    pipeline = load(args.file)
    data = pipeline.compute(args.frame)
    staples = len(set(data.particles["Molecule Identifier"][...]))
    print("%s: %d frames, %d rods of %d staples, drawn as %s" % (
        args.file, pipeline.num_frames, data.particles.count, staples, "spherocylinders"))
    if args.png:
        pipeline.add_to_scene()
        vp = Viewport(type=Viewport.Type.Top)
        vp.zoom_all()
        vp.render_image(filename=args.png, size=(args.size, args.size), frame=args.frame,
                        renderer=TachyonRenderer(), background=(1, 1, 1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
