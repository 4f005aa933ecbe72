#pragma once
/// \file frame_writer.hpp
/// The [render] table of a scene as a FrameSink: frames drawn headless (OSMesa or EGL)
/// and written as numbered PNGs and/or one video.
///
/// Keys of [render] (unknown keys are errors; the parser takes them from the table in
/// src/scene_keys.cpp, which docs/scenes.md is generated from):
///   every = 10.0            take a frame each time t advanced by 10 since the first frame
///   every_strain = 0.05     ... or each time the strain advanced by 0.05
///   every_phi = 0.005       ... or each time phi changed by 0.005 (compression)
///                           (exactly one of the three; the first call always gives a frame)
///   width = 1024            image width in pixels (16..8192; even for .mp4)
///   height = 1024           image height in pixels
///   color = "distinct"      distinct | orientation | contacts | omega | energy
///   color_range = [lo, hi]  fixed scale of omega, energy or contacts (default: each frame's own range)
///   contacts = false        draw the contact network (branches through each contact, width ~ |F|)
///   images = true           draw periodic (Lees-Edwards) images of staples crossing the box edge
///   overlay = true          t, phi, strain, p, <z> and a colour bar or legend
///   window = [cx, cy, w]    show a window of width w centred at (cx, cy) instead of the whole box
///   png = "frames/f_%05d.png"  numbered PNG files, relative to the output directory
///   video = "movie.mp4"     .mp4 (H.264, libx264) or .mpg (MPEG-1), relative to the output directory
///   fps = 30                video frame rate (MPEG-1 takes only 23.976, 24, 25, 29.97, 30, 50, 59.94, 60)
///   crf = 20                H.264 quality, 0 (lossless) .. 51 (worst)
///   preset = "veryfast"     x264 speed preset
///   tune = "none"           x264 tuning, e.g. "animation"
///   bitrate = 8000          MPEG-1 bit rate in kbit/s (default: from size and fps)
///   gl = "auto"             auto (EGL, then OSMesa) | egl | osmesa
/// At least one of png and video is required. Every check (keys, values, writable outputs,
/// a codec that accepts size and frame rate, a GL context) happens in make_frame_sink,
/// before any simulation.

#include "frame_settings.hpp"

#include "staples/frame_sink.hpp"

#include <toml++/toml.h>

#include <filesystem>
#include <memory>
#include <string>

namespace staples::render {

/// A frame sink for the [render] table `render_table` of `scene_file`, writing under
/// `out_dir`. Creates the GL context and opens the outputs; throws InputError
/// ("scene.toml:12: render.fps: ...") for anything wrong with them.
std::unique_ptr<staples::FrameSink> make_frame_sink(const toml::table& render_table, const std::string& scene_file,
                                                    const std::filesystem::path& out_dir);

/// A frame sink from settings already parsed (the `staples render` command builds these
/// from its options); throws InputError like make_frame_sink.
std::unique_ptr<staples::FrameSink> make_frame_sink(const FrameSettings& settings,
                                                    const std::filesystem::path& out_dir);

/// GL contexts this process has created so far (none before the first frame sink).
int gl_contexts_created();

}  // namespace staples::render
