// The writers of a run (writer.hpp, run_writers.hpp): the observables are streaming
// accumulators, so a run ten times longer leaves a checkpoint of the same size; a
// writer's rows follow its trigger.
#include "checkpoint.hpp"
#include "helpers.hpp"
#include "io.hpp"
#include "run.hpp"
#include "run_writers.hpp"
#include "scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace staples {
namespace {

Scene scene_of(const std::filesystem::path& dir, double duration) {
    std::ostringstream text;
    text << "[system]\nN = 24\nA = 4.0\nphi0 = 0.25\nseed = 3\n"
         << "[integrator]\nmethod = \"heun\"\ndt = 0.02\n"
         << "[[stage]]\nprotocol = \"shear\"\nrate = 0.01\nduration = " << duration << "\n"
         << "[output]\ndir = \"" << dir.string() << "\"\nevery = 1.0\n"
         << "[observables]\nevery = 0.1\nstrain_window = 100\n";
    return parse_scene(text.str(), (dir.parent_path() / "scene.toml").string(), dir.parent_path());
}

long tokens(const std::string& text) {
    std::istringstream in(text);
    long n = 0;
    for (std::string w; in >> w;) ++n;
    return n;
}

std::size_t lines(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
}

TEST(Writers, TenTimesLongerRunHasTheSameCheckpointSize) {
    const auto dir = test::scratch_dir("writers_size");
    RunOptions options;
    const Scene short_run = scene_of(dir / "short", 40.0);
    const Scene long_run = scene_of(dir / "long", 400.0);
    ASSERT_EQ(run_scene(short_run, options).status, "ok");
    ASSERT_EQ(run_scene(long_run, options).status, "ok");
    const std::string a = read_file(dir / "short" / "checkpoint"), b = read_file(dir / "long" / "checkpoint");
    const Checkpoint ca = parse_checkpoint(a, "short"), cb = parse_checkpoint(b, "long");
    // 400 and 4000 samples (the sample series is in samples.csv, not in the checkpoint).
    EXPECT_EQ(lines(dir / "short" / "samples.csv"), 401u);
    EXPECT_EQ(lines(dir / "long" / "samples.csv"), 4001u);
    ASSERT_EQ(ca.writers.size(), cb.writers.size());
    for (std::size_t k = 0; k < ca.writers.size(); ++k) {
        EXPECT_EQ(ca.writers[k].first, cb.writers[k].first);
        EXPECT_EQ(tokens(ca.writers[k].second), tokens(cb.writers[k].second)) << ca.writers[k].first;
    }
    EXPECT_EQ(tokens(a), tokens(b));
    // Bytes differ only by the digits of the numbers: a hexfloat token is at most 24
    // bytes with its space (block sums still zero in the short run are "0x0p+0").
    EXPECT_LE(b.size(), static_cast<std::size_t>(24 * tokens(b))) << b.size();
    EXPECT_LT(static_cast<double>(b.size()), 1.3 * static_cast<double>(a.size())) << a.size() << " vs " << b.size();
    // Keeping the samples would take 4000 x 72 P(theta) bins alone.
    EXPECT_LT(tokens(b), 4000 * 72);
}

TEST(Writers, MeasurementRowsAtStartEveryPeriodAndStageEnds) {
    const auto dir = test::scratch_dir("writers_rows");
    const std::string text =
        "[system]\nN = 16\nA = 4.0\nphi0 = 0.2\nseed = 3\n[integrator]\nmethod = \"heun\"\ndt = 0.02\n"
        "[[stage]]\nprotocol = \"relax\"\nduration = 2.5\n[[stage]]\nprotocol = \"relax\"\nduration = 1.25\n"
        "[output]\ndir = \"" +
        (dir / "out").string() + "\"\nevery = 1.0\ncolumns = [\"t\"]\n";
    RunOptions options;
    ASSERT_EQ(run_scene(parse_scene(text, (dir / "s.toml").string(), dir), options).status, "ok");
    std::ifstream in(dir / "out" / "measurements.csv");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "t");
    std::vector<double> t;
    while (std::getline(in, line)) t.push_back(std::stod(line));
    // 0; 1, 2 and the stage end 2.5; then 3 (the grid from the run's start) and the end 3.75.
    const std::vector<double> expected{0.0, 1.0, 2.0, 2.5, 3.0, 3.75};
    ASSERT_EQ(t.size(), expected.size());
    for (std::size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(t[k], expected[k], 1e-9) << k;
}

}  // namespace
}  // namespace staples

namespace staples {
namespace {

std::string read_back(std::FILE* f) {
    std::string text;
    std::rewind(f);
    for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
    return text;
}

// Asks the writer's trigger at wall-clock second `wall` and writes when it fires, as the
// run loop does.
bool offer(Writer& w, const State& s, double wall, double done, long steps, double shear_rate) {
    Moment m;
    m.time = s.time;
    m.strain = s.strain;
    m.phi = s.packing_fraction();
    m.wall = wall;
    if (!w.trigger()(m)) return false;
    Instant in{s, m};
    in.shear_rate = shear_rate;
    in.done = done;
    in.counters.steps = steps;
    w.write(in);
    return true;
}

TEST(Writers, ProgressLinesOnTheWallClock) {
    // Lines mode, every 1 s: the first line when the run begins, then one each time a
    // second of wall clock has passed since the last line (not at the start).
    State s;
    s.shape = StapleShape::make(4.0, DragModel::thin_rod);
    s.L = 40.0;
    s.time = 3.0;
    s.strain = 0.003;
    std::FILE* out = std::tmpfile();
    ASSERT_NE(out, nullptr);
    ProgressSettings settings;
    settings.mode = ProgressMode::lines;
    settings.every = 1.0;
    settings.description = "scene.toml -> out: 0 staples";
    settings.first_steps = 200;  // resumed after 200 steps: the rate counts this run's own
    auto w = make_progress_writer(settings, out);
    w->begin(false);
    EXPECT_FALSE(offer(*w, s, 0.0, 0.0, 200, 1e-3));
    EXPECT_FALSE(offer(*w, s, 0.9, 0.1, 1100, 1e-3));
    // 25% after 1.2 s: ETA 1.2 * 0.75 / 0.25 = 3.6 s; (1400 - 200) / 1.2 = 1000 steps/s.
    EXPECT_TRUE(offer(*w, s, 1.2, 0.25, 1400, 1e-3));
    EXPECT_FALSE(offer(*w, s, 2.1, 0.4, 2300, 1e-3));
    EXPECT_TRUE(offer(*w, s, 2.2, 0.5, 2400, 0.0));  // a compression leg shows phi
    w->finish(Instant{s, Moment{}});
    const std::string text = read_back(out);
    std::fclose(out);
    char phi[64];
    std::snprintf(phi, sizeof phi, "phi = %.6g", s.packing_fraction());
    const std::string expected =
        "staples: started scene.toml -> out: 0 staples\n"
        "staples: 25.0% done, ETA 4 s, t = 3, strain = 0.003, 1000 steps/s, 1 s elapsed\n"
        "staples: 50.0% done, ETA 2 s, t = 3, " +
        std::string(phi) + ", 1000 steps/s, 2 s elapsed\n";
    EXPECT_EQ(text, expected);
}

TEST(Writers, ProgressOnATerminalRedrawsOneLineAndEndsIt) {
    State s;
    s.shape = StapleShape::make(4.0, DragModel::thin_rod);
    s.L = 40.0;
    std::FILE* out = std::tmpfile();
    ASSERT_NE(out, nullptr);
    ProgressSettings settings;
    settings.mode = ProgressMode::terminal;
    settings.every = 30.0;  // a terminal's line is redrawn every 0.5 s whatever `every` says
    auto w = make_progress_writer(settings, out);
    w->begin(false);  // no "started" line on a terminal
    EXPECT_FALSE(offer(*w, s, 0.4, 0.1, 10, 1e-3));
    EXPECT_TRUE(offer(*w, s, 0.5, 0.2, 20, 1e-3));
    EXPECT_TRUE(offer(*w, s, 1.0, 0.25, 40, 1e-3));
    w->finish(Instant{s, Moment{}});
    const std::string text = read_back(out);
    std::fclose(out);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 2) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    EXPECT_EQ(text.back(), '\n');
    EXPECT_NE(text.find(" 25.0%  ETA      3s  t=0"), std::string::npos) << text;  // 1.0 * 0.75 / 0.25
    // Mode none never writes.
    std::FILE* none_out = std::tmpfile();
    auto none = make_progress_writer(ProgressSettings{}, none_out);
    none->begin(false);
    EXPECT_FALSE(offer(*none, s, 1e6, 0.5, 10, 0.0));
    none->finish(Instant{s, Moment{}});
    EXPECT_EQ(read_back(none_out), "");
    std::fclose(none_out);
}

}  // namespace
}  // namespace staples
