#include "video_probe.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <cstring>
#include <stdexcept>

namespace staples::render::testing {
namespace {

void keep_luma(const AVFrame* frame, DecodedVideo& video) {
    std::vector<std::uint8_t> plane(std::size_t(frame->width) * frame->height);
    for (int row = 0; row < frame->height; ++row)
        std::memcpy(plane.data() + std::size_t(row) * frame->width, frame->data[0] + row * frame->linesize[0],
                    std::size_t(frame->width));
    video.luma.push_back(std::move(plane));
}

}  // namespace

DecodedVideo decode_video(const std::filesystem::path& file) {
    AVFormatContext* format = nullptr;
    if (avformat_open_input(&format, file.c_str(), nullptr, nullptr) < 0)
        throw std::runtime_error("cannot open " + file.string());
    DecodedVideo video;
    AVCodecContext* decoder = nullptr;
    AVPacket* packet = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    try {
        if (avformat_find_stream_info(format, nullptr) < 0) throw std::runtime_error("no stream info");
        const AVCodec* codec = nullptr;
        const int stream = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
        if (stream < 0 || codec == nullptr) throw std::runtime_error("no video stream");
        decoder = avcodec_alloc_context3(codec);
        avcodec_parameters_to_context(decoder, format->streams[stream]->codecpar);
        if (avcodec_open2(decoder, codec, nullptr) < 0) throw std::runtime_error("cannot open decoder");
        video.codec = codec->name;
        video.width = decoder->width;
        video.height = decoder->height;
        video.fps = av_q2d(format->streams[stream]->r_frame_rate);
        auto drain = [&] {
            while (avcodec_receive_frame(decoder, frame) == 0) keep_luma(frame, video);
        };
        while (av_read_frame(format, packet) >= 0) {
            if (packet->stream_index == stream && avcodec_send_packet(decoder, packet) == 0) drain();
            av_packet_unref(packet);
        }
        avcodec_send_packet(decoder, nullptr);
        drain();
    } catch (...) {
        av_frame_free(&frame);
        av_packet_free(&packet);
        avcodec_free_context(&decoder);
        avformat_close_input(&format);
        throw;
    }
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&decoder);
    avformat_close_input(&format);
    return video;
}

}  // namespace staples::render::testing
