#pragma once
/// \file video_encoder.hpp
/// Frames to a video file with the FFmpeg libraries, in-process: `.mp4` as H.264
/// (libx264) or `.mpg` as MPEG-1 in an MPEG program stream.

#include "rgba_image.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace staples::render {

/// Encoder settings; which apply depends on the container.
struct VideoSettings {
    double fps = 30.0;  ///< frames per second of the video
    int crf = 20;       ///< H.264 constant rate factor, 0 (lossless) .. 51
    /// x264 speed preset and tuning ("none": no tuning). Measured in `staples render` of a
    /// 1024 x 1024 movie of N = 1024 (README): superfast encodes faster but blurs (lower
    /// PSNR and SSIM), the animation tuning is crisper but slower and larger, so the
    /// default stays veryfast untuned.
    std::string preset = "veryfast";
    std::string tune = "none";
    int bitrate_kbps = 0;  ///< MPEG-1 bit rate; 0 picks one from size and fps
};

/// Whether `file`'s extension names a container the encoder writes (.mp4, .mpg, .mpeg).
bool is_video_file(const std::filesystem::path& file);

/// One open video file. The constructor opens the encoder and writes the header, so a
/// frame rate or size the codec refuses, or a file that cannot be written, fails at once.
class VideoEncoder {
public:
    /// Opens `file` for `width` x `height` frames; throws std::invalid_argument for
    /// settings the codec refuses (odd size for H.264, a frame rate MPEG-1 lacks) and
    /// std::runtime_error when the file cannot be written.
    VideoEncoder(const std::filesystem::path& file, int width, int height, const VideoSettings& settings);
    ~VideoEncoder();
    VideoEncoder(const VideoEncoder&) = delete;
    VideoEncoder& operator=(const VideoEncoder&) = delete;

    /// Encodes one frame (of the size given at construction).
    void add_frame(const RgbaImage& image);
    /// Flushes the encoder and closes the file; later calls do nothing.
    void finish();

    /// Frames added so far.
    long frames() const { return frames_; }
    /// FFmpeg's name of the codec ("libx264", "mpeg1video").
    const std::string& codec_name() const { return codec_name_; }

private:
    struct Streams;
    void write_packets();

    std::unique_ptr<Streams> streams_;
    std::string codec_name_;
    long frames_ = 0;
    bool finished_ = false;
};

}  // namespace staples::render
