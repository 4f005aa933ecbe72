#include "video_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace staples::render {
namespace {

std::string lowercase_extension(const std::filesystem::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return extension;
}

std::string av_error_text(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return text;
}

// MPEG-1 stores the VBV buffer size in 10 bits of 16 kbit units.
constexpr std::int64_t mpeg1_largest_vbv_bits = 16 * 1024 * 1023;

std::string fps_text(double fps) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", fps);
    return text;
}

}  // namespace

struct VideoEncoder::Streams {
    AVFormatContext* format = nullptr;
    AVCodecContext* codec = nullptr;
    AVStream* stream = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    SwsContext* converter = nullptr;
    bool header_written = false;

    ~Streams() {
        sws_freeContext(converter);
        av_packet_free(&packet);
        av_frame_free(&frame);
        avcodec_free_context(&codec);
        if (format != nullptr && format->pb != nullptr) avio_closep(&format->pb);
        avformat_free_context(format);
    }
};

bool is_video_file(const std::filesystem::path& file) {
    const std::string extension = lowercase_extension(file);
    return extension == ".mp4" || extension == ".mpg" || extension == ".mpeg";
}

VideoEncoder::VideoEncoder(const std::filesystem::path& file, int width, int height, const VideoSettings& settings)
    : streams_(std::make_unique<Streams>()) {
    if (!is_video_file(file))
        throw std::invalid_argument("video file must end in .mp4 (H.264) or .mpg (MPEG-1): " + file.string());
    const bool h264 = lowercase_extension(file) == ".mp4";
    if (h264 && (width % 2 != 0 || height % 2 != 0))
        throw std::invalid_argument("H.264 needs an even width and height, not " + std::to_string(width) + "x" +
                                    std::to_string(height));
    if (!(settings.fps > 0.0) || settings.fps > 240.0) throw std::invalid_argument("fps must be in (0, 240]");
    av_log_set_level(AV_LOG_WARNING);  // hide x264's informational banner and statistics

    Streams& s = *streams_;
    if (avformat_alloc_output_context2(&s.format, nullptr, h264 ? "mp4" : "mpeg", file.c_str()) < 0)
        throw std::runtime_error("FFmpeg has no muxer for " + file.string());
    const AVCodec* codec =
        h264 ? avcodec_find_encoder_by_name("libx264") : avcodec_find_encoder(AV_CODEC_ID_MPEG1VIDEO);
    if (codec == nullptr)
        throw std::runtime_error(std::string("FFmpeg lacks the ") + (h264 ? "libx264" : "mpeg1video") + " encoder");
    codec_name_ = codec->name;
    s.stream = avformat_new_stream(s.format, nullptr);
    s.codec = avcodec_alloc_context3(codec);
    if (s.stream == nullptr || s.codec == nullptr) throw std::runtime_error("FFmpeg out of memory");

    const AVRational frame_rate = av_d2q(settings.fps, 1001000);
    s.codec->width = width;
    s.codec->height = height;
    s.codec->framerate = frame_rate;
    s.codec->time_base = av_inv_q(frame_rate);
    s.codec->pix_fmt = AV_PIX_FMT_YUV420P;  // the only format MPEG-1 takes; what players expect of H.264
    s.codec->gop_size = std::max(1, int(settings.fps + 0.5));
    if (h264) {
        if (settings.crf < 0 || settings.crf > 51) throw std::invalid_argument("crf must be in 0..51");
        if (av_opt_set(s.codec->priv_data, "preset", settings.preset.c_str(), 0) < 0)
            throw std::invalid_argument("unknown x264 preset '" + settings.preset + "'");
        if (settings.tune != "none" && !settings.tune.empty() &&
            av_opt_set(s.codec->priv_data, "tune", settings.tune.c_str(), 0) < 0)
            throw std::invalid_argument("unknown x264 tune '" + settings.tune + "'");
        av_opt_set_int(s.codec->priv_data, "crf", settings.crf, 0);
    } else {
        const double automatic = std::max(1000.0, 0.4 * width * height * settings.fps / 1000.0);
        const auto kbps = std::int64_t(settings.bitrate_kbps > 0 ? settings.bitrate_kbps : automatic);
        // Without a rate-control buffer and a peak rate the program-stream muxer cannot
        // size its own buffer and warns of underflow on every packet.
        s.codec->bit_rate = kbps * 1000;
        // Peaks far above the mean: frames of a trajectory can differ completely.
        s.codec->rc_max_rate = s.codec->bit_rate * 4;
        s.codec->rc_buffer_size = int(std::min<std::int64_t>(s.codec->rc_max_rate, mpeg1_largest_vbv_bits));
        s.codec->max_b_frames = 0;
    }
    if (s.format->oformat->flags & AVFMT_GLOBALHEADER) s.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

    // The refusal is reported below in one line; FFmpeg's own log line would repeat it.
    av_log_set_level(AV_LOG_FATAL);
    const int opened = avcodec_open2(s.codec, codec, nullptr);
    av_log_set_level(AV_LOG_WARNING);
    if (const int code = opened; code < 0)
        throw std::invalid_argument(codec_name_ + " refuses " + std::to_string(width) + "x" + std::to_string(height) +
                                    " at " + fps_text(settings.fps) + " fps (" + av_error_text(code) + ")" +
                                    (h264 ? "" : "; MPEG-1 takes 23.976, 24, 25, 29.97, 30, 50, 59.94 or 60 fps"));
    if (avcodec_parameters_from_context(s.stream->codecpar, s.codec) < 0)
        throw std::runtime_error("FFmpeg cannot copy the encoder's parameters");
    s.stream->time_base = s.codec->time_base;
    // FFmpeg 5.1 does not copy the encoder's coded side data (MPEG-1's VBV buffer size,
    // AV_PKT_DATA_CPB_PROPERTIES); without it the program-stream muxer guesses a buffer.
    for (int k = 0; k < s.codec->nb_coded_side_data; ++k) {
        const AVPacketSideData& side = s.codec->coded_side_data[k];
        std::uint8_t* copy = av_stream_new_side_data(s.stream, side.type, side.size);
        if (copy == nullptr) throw std::runtime_error("FFmpeg out of memory");
        std::memcpy(copy, side.data, side.size);
    }

    if (const int code = avio_open(&s.format->pb, file.c_str(), AVIO_FLAG_WRITE); code < 0)
        throw std::runtime_error("cannot write " + file.string() + " (" + av_error_text(code) + ")");
    AVDictionary* options = nullptr;
    if (!h264) av_dict_set_int(&options, "muxrate", s.codec->rc_max_rate * 2 + 1000000, 0);
    // The index (moov) at the front, so a browser plays the file while it downloads; the
    // muxer moves it there when the trailer is written.
    if (h264) av_dict_set(&options, "movflags", "+faststart", 0);
    const int code = avformat_write_header(s.format, &options);
    av_dict_free(&options);
    if (code < 0) throw std::runtime_error("cannot start " + file.string() + " (" + av_error_text(code) + ")");
    s.header_written = true;

    s.frame = av_frame_alloc();
    s.packet = av_packet_alloc();
    if (s.frame == nullptr || s.packet == nullptr) throw std::runtime_error("FFmpeg out of memory");
    s.frame->format = s.codec->pix_fmt;
    s.frame->width = width;
    s.frame->height = height;
    if (av_frame_get_buffer(s.frame, 0) < 0) throw std::runtime_error("FFmpeg out of memory");
    s.converter = sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P, SWS_BILINEAR,
                                 nullptr, nullptr, nullptr);
    if (s.converter == nullptr) throw std::runtime_error("swscale cannot convert RGBA to yuv420p");
}

VideoEncoder::~VideoEncoder() {
    try {
        finish();
    } catch (...) {
        // A destructor must not throw; finish() reports errors when called directly.
    }
}

void VideoEncoder::write_packets() {
    Streams& s = *streams_;
    while (true) {
        const int code = avcodec_receive_packet(s.codec, s.packet);
        if (code == AVERROR(EAGAIN) || code == AVERROR_EOF) return;
        if (code < 0) throw std::runtime_error("video encoding failed (" + av_error_text(code) + ")");
        // The muxer may have changed the stream's time base when writing the header.
        av_packet_rescale_ts(s.packet, s.codec->time_base, s.stream->time_base);
        s.packet->stream_index = s.stream->index;
        const int written = av_interleaved_write_frame(s.format, s.packet);
        if (written < 0) throw std::runtime_error("cannot write video (" + av_error_text(written) + ")");
    }
}

void VideoEncoder::add_frame(const RgbaImage& image) {
    if (finished_) throw std::logic_error("frame added to a finished video");
    Streams& s = *streams_;
    if (image.width != s.codec->width || image.height != s.codec->height)
        throw std::invalid_argument("frame size differs from the video's");
    if (av_frame_make_writable(s.frame) < 0) throw std::runtime_error("FFmpeg out of memory");
    if (image.layout == PixelLayout::yuv420p) {
        // Converted already (on the GPU side): the planes are copied row by row into the
        // frame, whose rows may be padded.
        const int widths[3] = {image.width, image.width / 2, image.width / 2};
        const int heights[3] = {image.height, image.height / 2, image.height / 2};
        if (image.pixels.size() != std::size_t(image.width) * image.height * 3 / 2)
            throw std::invalid_argument("yuv420p frame of the wrong size");
        const std::uint8_t* plane = image.pixels.data();
        for (int k = 0; k < 3; ++k) {
            for (int row = 0; row < heights[k]; ++row)
                std::memcpy(s.frame->data[k] + std::size_t(row) * s.frame->linesize[k],
                            plane + std::size_t(row) * widths[k], std::size_t(widths[k]));
            plane += std::size_t(widths[k]) * heights[k];
        }
    } else {
        const std::uint8_t* source[1] = {image.pixels.data()};
        const int source_stride[1] = {4 * image.width};
        sws_scale(s.converter, source, source_stride, 0, image.height, s.frame->data, s.frame->linesize);
    }
    s.frame->pts = frames_;
    if (const int code = avcodec_send_frame(s.codec, s.frame); code < 0)
        throw std::runtime_error("video encoding failed (" + av_error_text(code) + ")");
    write_packets();
    ++frames_;
}

void VideoEncoder::finish() {
    if (finished_) return;
    finished_ = true;
    Streams& s = *streams_;
    avcodec_send_frame(s.codec, nullptr);  // drain the frames the encoder still holds
    write_packets();
    if (s.header_written && av_write_trailer(s.format) < 0) throw std::runtime_error("cannot finish the video file");
    avio_closep(&s.format->pb);
}

}  // namespace staples::render
