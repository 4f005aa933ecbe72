// Videos through the [render] sink: frame count, size, and that frames change only where
// a staple moved.
#include "staple_fixture.hpp"
#include "video_probe.hpp"

#include "frame_writer.hpp"
#include "view_transform.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>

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
    toml::table table{{"every", 1.0},     {"width", 160},   {"height", 128}, {"overlay", false},
                      {"video", video_case.file}, {"fps", video_case.fps}, {"gl", "osmesa"}};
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

INSTANTIATE_TEST_SUITE_P(Containers, Video,
                         ::testing::Values(VideoCase{"movie.mp4", "h264", 30.0},
                                           VideoCase{"movie.mpg", "mpeg1video", 25.0}),
                         [](const auto& info) {
                             return std::string(info.param.file).substr(6);  // "mp4", "mpg"
                         });

}  // namespace
}  // namespace staples::render
