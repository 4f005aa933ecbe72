// Videos through the [render] sink: frame count, size, and that frames change only where
// a staple moved.
#include "staple_fixture.hpp"
#include "video_probe.hpp"

#include "frame_writer.hpp"
#include "gl_context.hpp"
#include "scene_renderer.hpp"
#include "view_transform.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace staples::render {
namespace {

struct VideoCase {
    const char* file;
    const char* decoder;
    double fps;
};

class Video : public ::testing::TestWithParam<VideoCase> {};

// A staple sliding right by 1 per frame along y = 0; a second one fixed at the bottom.
Snapshot frame_scene(int frame) {
    Snapshot s;
    s.L = 20.0;
    s.time = frame;
    testing::add_staple(s, -6.0 + frame, 2.0, 0.0);
    testing::add_staple(s, 0.0, -7.0, 1.0);
    return s;
}

TEST_P(Video, HoldsEveryFrameAndShowsTheMotion) {
    const VideoCase& video_case = GetParam();
    const std::filesystem::path out_dir = std::filesystem::path("video_out") / video_case.file;
    std::filesystem::remove_all(out_dir);
    toml::table table{
        {"every", 1.0},          {"width", 160},  {"height", 128}, {"overlay", false}, {"video", video_case.file},
        {"fps", video_case.fps}, {"gl", "osmesa"}};
    constexpr int frames = 12;
    {
        auto sink = make_frame_sink(table, "video.toml", out_dir);
        for (int k = 0; k < frames; ++k) {
            const Snapshot snapshot = frame_scene(k);
            ASSERT_TRUE(sink->due(snapshot.time, 0.0, 0.1));
            sink->consume(snapshot);
        }
        sink->finish();
        EXPECT_NE(sink->summary_json().find("\"frames\":12"), std::string::npos) << sink->summary_json();
    }
    const testing::DecodedVideo video = testing::decode_video(out_dir / video_case.file);
    EXPECT_EQ(video.codec, video_case.decoder);
    EXPECT_EQ(video.width, 160);
    EXPECT_EQ(video.height, 128);
    EXPECT_NEAR(video.fps, video_case.fps, 0.01);
    ASSERT_EQ(int(video.luma.size()), frames);

    // Rows of the moving staple (y from 2 - 2.9 to 2 + 1.6) differ between frames; the
    // rows of the fixed staple near the bottom barely do.
    const ViewTransform view = make_view_transform(20.0, 160, 128, std::nullopt);
    const int moving_top = int(view.pixel_y(4.0)), moving_bottom = int(view.pixel_y(-1.5));
    const int still_top = int(view.pixel_y(-5.0)), still_bottom = int(view.pixel_y(-9.5));
    for (int k = 1; k < frames; ++k) {
        double moving = 0.0, still = 0.0;
        for (int row = 0; row < 128; ++row)
            for (int column = 0; column < 160; ++column) {
                const std::size_t at = std::size_t(row) * 160 + column;
                const double d = std::abs(int(video.luma[k][at]) - int(video.luma[k - 1][at]));
                if (row >= moving_top && row <= moving_bottom) moving += d;
                if (row >= still_top && row <= still_bottom) still += d;
            }
        const double moving_rows = moving_bottom - moving_top + 1, still_rows = still_bottom - still_top + 1;
        EXPECT_GT(moving / (moving_rows * 160), 2.0) << "frame " << k;
        EXPECT_LT(still / (still_rows * 160), 1.0) << "frame " << k;
    }
}

// The top-level boxes of an MP4 file, in file order ("ftyp", "moov", "mdat", ...).
std::vector<std::string> mp4_top_level_boxes(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::vector<std::string> boxes;
    const auto size = std::uint64_t(std::filesystem::file_size(file));
    std::uint64_t at = 0;
    while (at + 8 <= size) {
        unsigned char header[16];
        in.seekg(std::streamoff(at));
        in.read(reinterpret_cast<char*>(header), 8);
        std::uint64_t box = (std::uint64_t(header[0]) << 24) | (header[1] << 16) | (header[2] << 8) | header[3];
        if (box == 1) {  // 64-bit size follows the type
            in.read(reinterpret_cast<char*>(header + 8), 8);
            box = 0;
            for (int k = 8; k < 16; ++k) box = (box << 8) | header[k];
        }
        boxes.emplace_back(reinterpret_cast<char*>(header + 4), 4);
        if (box < 8) break;
        at += box;
    }
    return boxes;
}

Snapshot ordered_frame(int frame) { return frame_scene(frame % 12); }

TEST(VideoFile, Mp4HasItsIndexBeforeTheMediaData) {
    const std::filesystem::path out_dir = "video_out/faststart";
    std::filesystem::remove_all(out_dir);
    toml::table table{{"every", 1.0},     {"width", 96},         {"height", 96},
                      {"overlay", false}, {"video", "fast.mp4"}, {"gl", "osmesa"}};
    {
        auto sink = make_frame_sink(table, "video.toml", out_dir);
        for (int k = 0; k < 20; ++k) {
            ASSERT_TRUE(sink->due(k, 0.0, 0.1));
            sink->consume(ordered_frame(k));
        }
        sink->finish();
    }
    const std::vector<std::string> boxes = mp4_top_level_boxes(out_dir / "fast.mp4");
    const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
    const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
    ASSERT_NE(moov, boxes.end());
    ASSERT_NE(mdat, boxes.end());
    EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin()) << "moov after mdat: not faststart";
}

// A run that ends in an exception destroys its sink without finish(): the frames drawn
// so far (those still in the pixel buffers and the worker's queue included) are
// written, in order, and the file plays.
TEST(VideoFile, SinkDestroyedWithoutFinishLeavesAPlayableVideoOfEveryFrame) {
    const std::filesystem::path out_dir = "video_out/unfinished";
    std::filesystem::remove_all(out_dir);
    toml::table table{{"every", 1.0},       {"width", 160}, {"height", 128}, {"overlay", false},
                      {"video", "cut.mp4"}, {"crf", 0},     {"gl", "osmesa"}};
    constexpr int frames = 9;
    try {
        auto sink = make_frame_sink(table, "video.toml", out_dir);
        for (int k = 0; k < frames; ++k) {
            ASSERT_TRUE(sink->due(k, 0.0, 0.1));
            sink->consume(frame_scene(k));
        }
        throw std::runtime_error("the simulation blew up");
    } catch (const std::runtime_error&) {}
    const testing::DecodedVideo video = testing::decode_video(out_dir / "cut.mp4");
    ASSERT_EQ(int(video.luma.size()), frames);
    // Frames in the order drawn: decoded frame k looks most like frame_scene(k) drawn
    // directly (luma as BT.601 limited range, what swscale writes).
    auto context = make_gl_context("osmesa");
    SceneStyle style;
    style.overlay = false;
    SceneRenderer renderer(*context, 160, 128, style);
    std::vector<std::vector<double>> references;
    for (int k = 0; k < frames; ++k) {
        const RgbaImage image = renderer.render(frame_scene(k));
        std::vector<double> luma(std::size_t(160) * 128);
        for (std::size_t at = 0; at < luma.size(); ++at) {
            const std::uint8_t* p = image.pixels.data() + 4 * at;
            luma[at] = 16.0 + (65.738 * p[0] + 129.057 * p[1] + 25.064 * p[2]) / 256.0;
        }
        references.push_back(std::move(luma));
    }
    for (int k = 0; k < frames; ++k) {
        int best = -1;
        double best_difference = 1e300;
        for (int candidate = 0; candidate < frames; ++candidate) {
            double difference = 0.0;
            for (std::size_t at = 0; at < references[candidate].size(); ++at)
                difference += std::abs(references[candidate][at] - video.luma[k][at]);
            if (difference < best_difference) best_difference = difference, best = candidate;
        }
        EXPECT_EQ(best, k) << "decoded frame " << k << " shows frame " << best;
    }
}

// The frame read back in the encoder's layout (converted on the GPU side) against the
// RGBA frame converted here with BT.601's published coefficients for 8-bit limited range
// (Y = 16 + (65.481 R + 128.553 G + 24.966 B), Cb = 128 + (-37.797 R - 74.203 G + 112 B),
// Cr = 128 + (112 R - 93.786 G - 18.214 B), R, G, B in [0, 1]); chroma the mean of each
// 2 x 2 block. Rows from the top of the image, as the RGBA read-back gives them.
TEST(YuvReadBack, IsBt601OfTheRgbaFrameWithChromaOverEach2x2Block) {
    auto context = make_gl_context("osmesa");
    constexpr int width = 96, height = 72;
    SceneRenderer renderer(*context, width, height, SceneStyle{});
    const Snapshot snapshot = testing::random_scene(24, 0.4);
    const RgbaImage rgba = renderer.render(snapshot);
    renderer.set_read_back_layout(PixelLayout::yuv420p);
    const RgbaImage yuv = renderer.render(snapshot);
    ASSERT_EQ(yuv.layout, PixelLayout::yuv420p);
    ASSERT_EQ(yuv.pixels.size(), std::size_t(width) * height * 3 / 2);
    auto channel = [&](int x, int y, int k) { return rgba.at(x, y)[k] / 255.0; };
    int worst_luma = 0, worst_chroma = 0;
    long colored = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double luma =
                16.0 + 65.481 * channel(x, y, 0) + 128.553 * channel(x, y, 1) + 24.966 * channel(x, y, 2);
            worst_luma =
                std::max(worst_luma, std::abs(int(yuv.pixels[std::size_t(y) * width + x]) - int(std::lround(luma))));
        }
    const std::size_t cb_plane = std::size_t(width) * height,
                      cr_plane = cb_plane + std::size_t(width / 2) * (height / 2);
    for (int y = 0; y < height / 2; ++y)
        for (int x = 0; x < width / 2; ++x) {
            double r = 0, g = 0, b = 0;
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    r += 0.25 * channel(2 * x + dx, 2 * y + dy, 0);
                    g += 0.25 * channel(2 * x + dx, 2 * y + dy, 1);
                    b += 0.25 * channel(2 * x + dx, 2 * y + dy, 2);
                }
            const double cb = 128.0 - 37.797 * r - 74.203 * g + 112.0 * b;
            const double cr = 128.0 + 112.0 * r - 93.786 * g - 18.214 * b;
            const std::size_t at = std::size_t(y) * (width / 2) + x;
            worst_chroma = std::max({worst_chroma, std::abs(int(yuv.pixels[cb_plane + at]) - int(std::lround(cb))),
                                     std::abs(int(yuv.pixels[cr_plane + at]) - int(std::lround(cr)))});
            if (std::abs(cb - 128.0) > 10.0 || std::abs(cr - 128.0) > 10.0) ++colored;
        }
    EXPECT_LE(worst_luma, 1);
    EXPECT_LE(worst_chroma, 1);
    EXPECT_GT(colored, width * height / 4 / 20) << "the scene has hardly any colour to check";
    // A height the layout cannot hold is refused.
    SceneRenderer odd(*context, 96, 70, SceneStyle{});
    EXPECT_THROW(odd.set_read_back_layout(PixelLayout::yuv420p), std::invalid_argument);
    // Back to RGBA: the same frame as before.
    renderer.set_read_back_layout(PixelLayout::rgba);
    EXPECT_EQ(renderer.render(snapshot).pixels, rgba.pixels);
}

INSTANTIATE_TEST_SUITE_P(Containers, Video,
                         ::testing::Values(VideoCase{"movie.mp4", "h264", 30.0},
                                           VideoCase{"movie.mpg", "mpeg1video", 25.0}),
                         [](const auto& info) {
                             return std::string(info.param.file).substr(6);  // "mp4", "mpg"
                         });

}  // namespace
}  // namespace staples::render
