#pragma once
/// \file video_probe.hpp
/// Decodes a video file with libavformat/libavcodec for the tests: frame count, size,
/// and the luma plane of every frame.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace staples::render::testing {

/// What a decoded video holds.
struct DecodedVideo {
    std::string codec;  ///< decoder name, e.g. "h264"
    int width = 0;
    int height = 0;
    double fps = 0.0;                             ///< the stream's frame rate (r_frame_rate)
    std::vector<std::vector<std::uint8_t>> luma;  ///< per frame, width*height bytes
};

/// Decodes every frame of `file`; throws std::runtime_error when it cannot.
DecodedVideo decode_video(const std::filesystem::path& file);

}  // namespace staples::render::testing
