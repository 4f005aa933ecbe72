#pragma once
/// \file frame_settings.hpp
/// The settings of a frame writer, as read from a scene's [render] table or the
/// command line, with where each came from so that errors can point at it.

#include "scene_style.hpp"
#include "video_encoder.hpp"

#include "staples/budget.hpp"
#include "staples/frame_sink.hpp"

#include <toml++/toml.h>

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>

namespace staples::render {

/// When frames are taken: each time `clock` has advanced by `interval` since the first
/// frame's value (interval 0: at every call).
struct FrameCadence {
    Clock clock = Clock::time;
    double interval = 0.0;
};

/// Where a setting was written, for "file:line: key: message" errors.
struct SettingsOrigin {
    std::string source;                        ///< scene file, or "command line"
    std::string key_prefix;                    ///< "render." for scenes, "--" for options
    std::string table_key;                     ///< names the whole table in errors ("render")
    std::map<std::string, int> lines;          ///< line of each key given (scenes only)
    std::set<std::string> from_set;            ///< keys given with --set (reported as "--set")
    std::map<std::string, std::string> names;  ///< key -> the option that carried it ("width" -> "size")
};

/// Everything a frame writer needs.
struct FrameSettings {
    FrameCadence cadence;
    int width = 1024;
    int height = 1024;
    SceneStyle style;
    std::optional<std::string> png_pattern;      ///< relative to the output directory
    std::optional<std::filesystem::path> video;  ///< relative to the output directory
    VideoSettings video_settings;
    std::string gl = "auto";  ///< "auto", "osmesa" or "egl"
    SettingsOrigin origin;

    /// An InputError message "source:line: key: message" for setting `key`.
    std::string located_message(const std::string& key, const std::string& message) const;
};

/// Reads a [render] table; throws InputError at the first unknown key, wrong type or
/// value out of range. Checks that need the outputs (writable paths, a codec that
/// accepts the frame rate) are the frame writer's, when it is created.
/// `overridden` holds the scene keys given with --set ("render.fps"): their errors
/// name "--set" instead of the scene file.
FrameSettings parse_frame_settings(const toml::table& render_table, const std::string& scene_file,
                                   const std::set<std::string>& overridden = {});

/// The frames these settings write, for the estimate of a run's outputs
/// (staples/budget.hpp): a PNG 3 bytes a pixel (measured: 3.5 at 200 x 200, 1.24 for the
/// demo's 720 x 720 snapshot), a video frame 0.25 bytes a pixel (measured at 200 x 200).
std::vector<staples::FrameBudget> frame_budgets(const FrameSettings& settings);

}  // namespace staples::render
