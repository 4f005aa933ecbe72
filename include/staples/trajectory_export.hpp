#pragma once
/// \file trajectory_export.hpp
/// Trajectories for other programs (docs/physics.md, "Other formats"):
/// - "ovito": extended XYZ with one row per rod, the properties OVITO maps to Position,
///   Orientation, Aspherical Shape (a spherocylinder of radius D/2 and axis A),
///   Molecule Identifier (the staple) and Color; OVITO keeps Orientation and Aspherical
///   Shape in single precision, so `axis` (to - from, double) gives the exact ends
///   Position -+ axis/2;
/// - "gsd": a GSD file (hoomd schema) written from the GSD file-layer specification:
///   box with the Lees-Edwards tilt, dimensions 2, positions, orientations, the type
///   shapes of each shape (a staple's outline Polygon; disks a Sphere type per diameter
///   with particles/diameter; a rod its axis as a Polygon rounded by D/2, one type per size;
///   a composite its rods' union outline as a Polygon, or a Mesh where that is not one
///   simple polygon), and log/ entries t, phi, strain, L, p, z.

#include "state.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace staples {

/// The formats export_trajectory() writes: "ovito", "gsd".
const std::vector<std::string>& export_formats();

/// One frame of the OVITO rod file.
std::string format_ovito_frame(const State& state);

/// The whole GSD file for these frames (the log entries need a contact pass per frame).
std::string gsd_file(const std::vector<State>& frames);

/// The outline of one staple in its body frame around r_i, counter-clockwise: the three
/// rods' union with the two notches where the spine meets the barbs filled, arcs as
/// `arc_segments` straight pieces.
std::vector<Eigen::Vector2d> staple_outline(const StapleShape& shape, int arc_segments = 8);

/// The counter-clockwise outline of one rod (axis a -> b, radius r), each cap in
/// `arc_segments` chords: 2 (arc_segments + 1) points, a circle when a = b.
std::vector<Eigen::Vector2d> rod_outline(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r,
                                         int arc_segments);

/// The outline of the union of a body's rods (diameter D, each cap in `arc_segments`
/// straight pieces) in the body frame, from Boost.Geometry's polygon union: each piece's
/// outer ring counter-clockwise, then its holes clockwise (no repeated closing vertex).
std::vector<std::vector<Eigen::Vector2d>> rods_outline(const StapleShape& shape, int arc_segments = 16);

/// The GSD particle types of a state (docs/physics.md, "Other formats"): names, their
/// type_shapes JSON, the type of each particle, and whether particles/diameter is written.
struct GsdTypes {
    std::vector<std::string> names;      ///< type names
    std::vector<std::string> shapes;     ///< type_shapes JSON of each type
    std::vector<std::uint32_t> typeid_;  ///< type of each particle
    bool diameter = false;               ///< particles/diameter is written
};
/// The GSD types of `state`.
GsdTypes gsd_types(const State& state);

/// Writes `frames` as `format` to `out` (atomically). Throws InputError for an unknown format.
void write_trajectory_as(const std::vector<State>& frames, const std::string& format, const std::filesystem::path& out);

/// Reads the extended-XYZ trajectory `in` and writes it as `format` to `out`.
void export_trajectory(const std::filesystem::path& in, const std::string& format, const std::filesystem::path& out);

}  // namespace staples
