// Renderer speed at 1024x1024: draw + readback for N = 1024 and 4096 staples on each GL
// context (RGBA, and yuv420p converted on the GPU side), video encoding per frame (from
// yuv420p, and from RGBA with swscale's conversion) for each codec, and the
// whole pipelined [render] sink (draw, pixel-buffer readback and H.264 on the worker
// thread overlapping) per frame.
// "Time" (real time, ms) is the time per frame.
//   ./bench_render --benchmark_min_time=2
#include "staple_fixture.hpp"

#include "frame_writer.hpp"
#include "gl_context.hpp"
#include "scene_renderer.hpp"
#include "video_encoder.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace staples::render {
namespace {

constexpr int side = 1024;

void draw_and_read_back(benchmark::State& state, const char* backend, PixelLayout layout) {
    const Snapshot snapshot = testing::random_scene(int(state.range(0)), 0.5);
    std::unique_ptr<GlContext> context;
    try {
        context = make_gl_context(backend);
    } catch (const std::runtime_error& error) {
        state.SkipWithError(error.what());
        return;
    }
    SceneRenderer renderer(*context, side, side, SceneStyle{});
    renderer.set_read_back_layout(layout);
    RgbaImage image;
    for (auto _ : state) {
        renderer.render(snapshot, image);
        benchmark::DoNotOptimize(image.pixels.data());
    }
    state.SetLabel(renderer.gl_renderer());
}

// Encoding alone, from RGBA (swscale converts) or from the GPU-side yuv420p frames, with
// the default x264 settings (veryfast, no tuning) or with superfast + animation.
void encode(benchmark::State& state, const char* file, PixelLayout layout, bool superfast_animation) {
    auto context = make_gl_context("osmesa");
    SceneRenderer renderer(*context, side, side, SceneStyle{});
    renderer.set_read_back_layout(layout);
    Snapshot snapshot = testing::random_scene(1024, 0.5);
    const RgbaImage first = renderer.render(snapshot);
    for (auto& position : snapshot.position) position.x() += 0.5;  // a second, moved frame
    for (auto& rods : snapshot.rods)
        for (auto& rod : rods) rod.from.x() += 0.5, rod.to.x() += 0.5;
    const RgbaImage second = renderer.render(snapshot);
    const std::filesystem::path path = std::filesystem::temp_directory_path() / file;
    VideoSettings settings;
    if (superfast_animation) settings.preset = "superfast", settings.tune = "animation";
    VideoEncoder encoder(path, side, side, settings);
    long frame = 0;
    for (auto _ : state) encoder.add_frame(++frame % 2 ? first : second);
    encoder.finish();
    std::filesystem::remove(path);
    state.SetLabel(encoder.codec_name());
}

// Frames through make_frame_sink as `staples render` sends them: a staple moves a little
// each frame so the encoder sees motion.
void pipelined_sink(benchmark::State& state) {
    Snapshot snapshot = testing::random_scene(int(state.range(0)), 0.5);
    const std::filesystem::path out_dir = std::filesystem::temp_directory_path() / "bench_render_sink";
    FrameSettings settings;
    settings.width = settings.height = side;
    settings.video = "sink.mp4";
    settings.gl = "osmesa";
    settings.cadence = {Clock::time, 0.0};
    auto sink = make_frame_sink(settings, out_dir);
    long frame = 0;
    for (auto _ : state) {
        const double shift = (++frame % 2 ? 0.3 : -0.3);
        for (auto& position : snapshot.position) position.x() += shift;
        for (auto& rods : snapshot.rods)
            for (auto& rod : rods) rod.from.x() += shift, rod.to.x() += shift;
        snapshot.time = double(frame);
        sink->consume(snapshot);
    }
    sink->finish();  // the last frames' encoding belongs to the time measured only in part
    std::filesystem::remove_all(out_dir);
}

BENCHMARK_CAPTURE(draw_and_read_back, osmesa, "osmesa", PixelLayout::rgba)
    ->Arg(1024)
    ->Arg(4096)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(draw_and_read_back, egl, "egl", PixelLayout::rgba)
    ->Arg(1024)
    ->Arg(4096)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(draw_and_read_back, osmesa_yuv420p, "osmesa", PixelLayout::yuv420p)
    ->Arg(1024)
    ->Arg(4096)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(pipelined_sink)->Arg(1024)->Arg(4096)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(encode, h264_mp4, "bench_render.mp4", PixelLayout::yuv420p, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(encode, h264_mp4_from_rgba, "bench_render.mp4", PixelLayout::rgba, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(encode, h264_mp4_superfast_animation, "bench_render.mp4", PixelLayout::yuv420p, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(encode, mpeg1_mpg, "bench_render.mpg", PixelLayout::yuv420p, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace staples::render

BENCHMARK_MAIN();
