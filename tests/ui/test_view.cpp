// `staples view` driven by a script under Xvfb: the simulation follows the scripted
// edits, the screenshot shows the UI and the staples, and without a display it says what to do.
#include "png_writer.hpp"
#include "video_probe.hpp"
#include "scene.hpp"
#include "scene_export.hpp"
#include "snapshot_builder.hpp"
#include "placement.hpp"
#include "run.hpp"

#include "staple_coloring.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Command {
    int status = -1;
    std::string output;
};

Command run(const std::string& command) {
    Command result;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return result;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) result.output += buffer;
    const int raw = pclose(pipe);
    result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return result;
}

struct Row {
    long frame = 0;
    double t = 0, strain = 0, phi = 0, shear_rate = 0, compression_rate = 0;
    long steps = 0;
    int holding = 0;
};

std::vector<Row> read_log(const fs::path& file) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);  // header
    std::vector<Row> rows;
    while (std::getline(in, line)) {
        Row r;
        if (std::sscanf(line.c_str(), "%ld,%lf,%lf,%lf,%lf,%lf,%ld,%d", &r.frame, &r.t, &r.strain, &r.phi,
                        &r.shear_rate, &r.compression_rate, &r.steps, &r.holding) == 8)
            rows.push_back(r);
    }
    return rows;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// Strain rate between the first and last rows with this shear rate.
double measured_shear_rate(const std::vector<Row>& rows, double shear_rate, int& count) {
    const Row* first = nullptr;
    const Row* last = nullptr;
    count = 0;
    for (const Row& r : rows)
        if (r.shear_rate == shear_rate) {
            if (!first) first = &r;
            last = &r;
            ++count;
        }
    if (!first || last->t == first->t) return 0.0;
    return (last->strain - first->strain) / (last->t - first->t);
}

// The frame a script's `record` at `scripted` started: a recording waits for a drawn
// scene, and the log's first row is the frame that first drew one.
long recording_start(const std::vector<Row>& rows, long scripted) {
    return rows.empty() ? scripted : std::max(scripted, rows.front().frame + 1);
}

// The count a finished recording reports on stderr ("... (N frames; D frames dropped
// (...))"); 0 when it dropped none.
long dropped_frames(const std::string& output) {
    const auto at = output.find(" dropped (speed too high");
    if (at == std::string::npos) return 0;
    const auto start = output.rfind("; ", at);
    if (start == std::string::npos) return -1;
    return std::atol(output.c_str() + start + 2);
}

}  // namespace

TEST(View, ScriptedRunFollowsTheEditsAndTheScreenshotShowsUiAndStaples) {
    const fs::path dir = fs::current_path() / "scripted";
    fs::create_directories(dir);
    write(dir / "scene.toml",
          "[system]\nN = 64\nphi0 = 0.2\nseed = 3\n\n[[stage]]\nprotocol = \"shear\"\n"
          "rate = 0.01\nduration = 1e6\n\n[output]\ndir = \"out\"\n");
    write(dir / "script.txt",
          "# change gamma-dot, then compress to a target phi and hold it\n"
          "at 20 set shear_rate 0.03\n"
          "at 60 set compression_rate 0.05\n"
          "at 60 set target_phi 0.3\n"
          "at 60 set protocol compress\n"
          "at 60 set color orientation\n");
    const fs::path log = dir / "log.csv", shot = dir / "shot.png";
    fs::remove(log);
    fs::remove(shot);
    const Command c = run(std::string(STAPLES_EXECUTABLE) + " view " + (dir / "scene.toml").string() + " --script " +
                          (dir / "script.txt").string() + " --size 1280x800 --frames 160 --screenshot " +
                          shot.string() + " --exit --log " + log.string());
    ASSERT_EQ(c.status, 0) << c.output;

    const std::vector<Row> rows = read_log(log);
    ASSERT_GE(rows.size(), 150u);
    int slow = 0, fast = 0;
    EXPECT_NEAR(measured_shear_rate(rows, 0.01, slow), 0.01, 1e-9);
    EXPECT_NEAR(measured_shear_rate(rows, 0.03, fast), 0.03, 1e-9);
    EXPECT_GE(slow, 2);
    EXPECT_GE(fast, 2);
    // Edits apply between steps, never before the frame that made them.
    for (const Row& r : rows) {
        if (r.frame < 20) {
            EXPECT_EQ(r.shear_rate, 0.01) << "frame " << r.frame;
        }
        if (r.frame < 60) {
            EXPECT_EQ(r.compression_rate, 0.0) << "frame " << r.frame;
        }
    }

    // phi reached the target and held it; the strain stopped with the shear.
    const Row& end = rows.back();
    EXPECT_EQ(end.holding, 1);
    EXPECT_NEAR(end.phi, 0.3, 1e-9);
    const Row& earlier = rows[rows.size() - 20];
    EXPECT_EQ(earlier.holding, 1) << "the target was reached late (frame " << earlier.frame << ")";
    EXPECT_NEAR(earlier.phi, end.phi, 1e-12);
    EXPECT_EQ(earlier.strain, end.strain);
    EXPECT_GT(end.t, earlier.t);
    for (const Row& r : rows) EXPECT_LE(r.phi, 0.3 + 1e-9);

    const staples::render::RgbaImage image = staples::render::read_png(shot);
    ASSERT_EQ(image.width, 1280);
    ASSERT_EQ(image.height, 800);
    // The ImGui control panel (left, 340 px): its dark window background.
    long dark = 0, panel = 0;
    for (int y = 0; y < image.height; y += 2)
        for (int x = 0; x < 330; x += 2, ++panel) {
            const auto* p = image.at(x, y);
            if (p[0] < 60 && p[1] < 60 && p[2] < 70) ++dark;
        }
    EXPECT_GT(dark, panel / 3) << "no ImGui panel in the screenshot";
    // The scene (between the panels): white background and coloured staples.
    long colored = 0, white = 0, scene = 0;
    for (int y = 0; y < image.height; y += 2)
        for (int x = 350; x < 910; x += 2, ++scene) {
            const auto* p = image.at(x, y);
            const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
            if (hi - lo > 60) ++colored;
            if (lo > 240) ++white;
        }
    EXPECT_GT(colored, scene / 50) << "no coloured staples in the scene area";
    EXPECT_GT(white, scene / 5) << "no scene background";
}

TEST(View, WithoutADisplayItFailsAndSuggestsWhatToUse) {
    const Command c =
        run("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(STAPLES_EXECUTABLE) + " view --frames 1 --exit");
    EXPECT_NE(c.status, 0);
    EXPECT_NE(c.output.find("staples run"), std::string::npos) << c.output;
    EXPECT_NE(c.output.find("xvfb-run -a staples view"), std::string::npos) << c.output;
}

TEST(View, ABadScriptIsRefusedWithItsLine) {
    const fs::path dir = fs::current_path() / "bad-script";
    fs::create_directories(dir);
    write(dir / "script.txt", "at 5 set shear_rate 1e-3\nat 7 set warp_speed 9\n");
    const Command c = run(std::string(STAPLES_EXECUTABLE) + " view --set system.N=16 --script " +
                          (dir / "script.txt").string() + " --frames 10 --exit");
    EXPECT_EQ(c.status, 1);
    EXPECT_NE(c.output.find("script.txt:2: unknown setting 'warp_speed'"), std::string::npos) << c.output;
}

TEST(View, SavedSceneIsOneThatStaplesRunAccepts) {
    const fs::path dir = fs::current_path() / "saved";
    fs::create_directories(dir);
    const staples::StapleShape shape = staples::StapleShape::make(4.0, staples::DragModel::thin_rod);
    const staples::State state = staples::random_sequential_addition(shape, 32, 0.2, 5);
    const staples::Snapshot snapshot = staples::make_snapshot(state, false);
    for (auto drive : {staples::ui::Drive::relax, staples::ui::Drive::compress, staples::ui::Drive::decompress,
                       staples::ui::Drive::shear}) {
        staples::ui::Controls controls;
        controls.drive = drive;
        controls.target_phi = drive == staples::ui::Drive::decompress ? 0.1 : 0.4;
        controls.shear_rate = -2e-3;
        controls.stepping.method = staples::Method::rk4;
        const staples::Scene scene = staples::ui::save_scene(dir / "saved.toml", snapshot, shape, controls, false);
        EXPECT_EQ(scene.method, staples::Method::rk4);
        ASSERT_EQ(scene.stages.size(), 1u);
        if (drive == staples::ui::Drive::shear) {
            EXPECT_EQ(scene.stages[0].rate, -2e-3);
        }
        if (drive == staples::ui::Drive::decompress) {
            EXPECT_LT(scene.stages[0].rate, 0.0);
        }
        const staples::State reloaded = staples::initial_state(scene);
        EXPECT_EQ(reloaded.size(), 32);
        EXPECT_EQ(reloaded.position[7], state.position[7]);
    }
}

namespace {

// A sheared scene with everything the panels can show: the rotation text line, the
// omega colour scale, the contact network.
fs::path lecture_scene(const fs::path& dir) {
    fs::create_directories(dir);
    write(dir / "scene.toml",
          "[system]\nN = 64\nphi0 = 0.3\nseed = 5\n\n[[stage]]\nprotocol = \"shear\"\n"
          "rate = 0.01\nduration = 1e6\n\n[output]\ndir = \"out\"\n");
    return dir / "scene.toml";
}

staples::render::RgbaImage screenshot(const fs::path& dir, const std::string& size, const std::string& extra_script,
                                      const std::string& options) {
    fs::create_directories(dir);  // a clean build tree has none yet
    write(dir / "script.txt", "at 0 set color omega\nat 0 set contacts on\n" + extra_script + "at 200 screenshot " +
                                  (dir / "shot.png").string() + "\nat 201 quit\n");
    fs::remove(dir / "shot.png");
    const Command c = run(std::string(STAPLES_EXECUTABLE) + " view " + lecture_scene(dir).string() + " --size " + size +
                          " --script " + (dir / "script.txt").string() + " --exit " + options);
    EXPECT_EQ(c.status, 0) << c.output;
    if (!fs::exists(dir / "shot.png")) return {};
    return staples::render::read_png(dir / "shot.png");
}

bool same_color(const std::uint8_t* a, const std::uint8_t* b) {
    for (int k = 0; k < 3; ++k)
        if (std::abs(int(a[k]) - int(b[k])) > 3) return false;
    return true;
}

// Columns `from` .. `to` counted from the right edge (1 = the last column), rows below
// the title bar: all the panel's background, so no text or widget reaches the edge.
int foreign_pixels_at_right_edge(const staples::render::RgbaImage& image, int from, int to, int top) {
    const std::uint8_t* background = image.at(image.width - 3, image.height - 3);
    int foreign = 0;
    for (int y = top; y < image.height - 2; ++y)
        for (int x = image.width - to; x <= image.width - from; ++x)
            if (!same_color(image.at(x, y), background)) ++foreign;
    return foreign;
}

// Columns x0 .. x1 of the controls panel, rows from `top`: every pixel the panels'
// background, or on a collapsing header's row the header's own colour (the bar spans the
// row from the panel's left, so a header is told from text that ran into the columns).
int foreign_pixels_in_columns(const staples::render::RgbaImage& image, int x0, int x1, int top) {
    const std::uint8_t* background = image.at(image.width - 3, image.height - 3);
    int foreign = 0;
    for (int y = top; y < image.height - 2; ++y)
        for (int x = x0; x <= x1; ++x) {
            const std::uint8_t* p = image.at(x, y);
            if (same_color(p, background)) continue;
            if (same_color(p, image.at(x0 - 40, y)) && same_color(p, image.at(x0 - 20, y))) continue;
            ++foreign;
        }
    return foreign;
}

// Whether column x shows the scroll bar's grab (lighter than the background) somewhere.
bool scroll_grab_in_column(const staples::render::RgbaImage& image, int x) {
    const std::uint8_t* background = image.at(image.width - 3, image.height - 3);
    int lighter = 0;
    for (int y = 0; y < image.height; ++y)
        if (image.at(x, y)[0] > background[0] + 30) ++lighter;
    return lighter > 40;
}

// The omega-bar / gamma-dot plot's reference lines (isolated staple: green; 1/2: grey)
// and their labels, found in the plots panel (columns from `panel_left`).
bool greenish(const std::uint8_t* p) { return p[1] > p[0] + 40 && p[1] > p[2] + 40; }
bool neutral_grey(const std::uint8_t* p) {
    for (int k = 0; k < 3; ++k)
        if (std::abs(int(p[k]) - 128) > 3) return false;
    return true;
}

struct ReferenceLabels {
    bool found = false;           // the green line, a row of the plot's width
    int stray_green = 0;          // green pixels in the plot area off the green line
    int stray_grey = 0;           // grey pixels in the plot area off the grey line
    int legend_green = 0;         // green pixels in the rows above the plot (the label)
    int grey_in_green_label = 0;  // grey or title pixels inside the green label's box
};

ReferenceLabels reference_labels(const staples::render::RgbaImage& image, int panel_left) {
    ReferenceLabels result;
    const std::uint8_t* background = image.at(image.width - 3, image.height - 3);
    // Rows of a plot's area: across the panel, mostly not the panel's background.
    int x0 = panel_left + 20, x1 = image.width - 20;
    auto in_plot = [&](int y) {
        int plain = 0;
        for (int x = x0; x <= x1; ++x) plain += same_color(image.at(x, y), background);
        return 2 * plain < x1 - x0 + 1;
    };
    // The green line: the plot row with the most green pixels (the curve covers some).
    int line_row = -1, widest = 0;
    for (int y = 0; y < image.height; ++y) {
        if (!in_plot(y)) continue;
        int count = 0;
        for (int x = panel_left; x < image.width; ++x) count += greenish(image.at(x, y));
        if (count > widest) {
            widest = count;
            line_row = y;
        }
    }
    if (widest < (image.width - panel_left) / 5) return result;
    result.found = true;
    x0 = image.width;
    x1 = 0;
    for (int x = panel_left; x < image.width; ++x)
        if (greenish(image.at(x, line_row))) {
            x0 = std::min(x0, x);
            x1 = std::max(x1, x);
        }
    int top = line_row, bottom = line_row;
    while (top > 0 && in_plot(top - 1)) --top;
    while (bottom + 1 < image.height && in_plot(bottom + 1)) ++bottom;
    int grey_row = -1, most_grey = 0;
    for (int y = top; y <= bottom; ++y) {
        int count = 0;
        for (int x = x0; x <= x1; ++x) count += neutral_grey(image.at(x, y));
        if (count > most_grey) {
            most_grey = count;
            grey_row = y;
        }
    }
    for (int y = top; y <= bottom; ++y)
        for (int x = x0; x <= x1; ++x) {
            if (std::abs(y - line_row) > 1 && greenish(image.at(x, y))) ++result.stray_green;
            if (std::abs(y - grey_row) > 1 && neutral_grey(image.at(x, y))) ++result.stray_grey;
        }
    // The label: green pixels in the rows between the plot above and this plot's top.
    int above = top - 1;
    while (above > 0 && !in_plot(above - 1)) --above;
    int lx0 = image.width, lx1 = 0, ly0 = image.height, ly1 = 0;
    for (int y = above; y < top; ++y)
        for (int x = panel_left; x < image.width; ++x)
            if (greenish(image.at(x, y))) {
                ++result.legend_green;
                lx0 = std::min(lx0, x);
                lx1 = std::max(lx1, x);
                ly0 = std::min(ly0, y);
                ly1 = std::max(ly1, y);
            }
    for (int y = ly0; y <= ly1; ++y)
        for (int x = lx0; x <= lx1; ++x) result.grey_in_green_label += neutral_grey(image.at(x, y));
    return result;
}

// The labels of the reference lines ("isolated", "1/2") sit outside the plot, in the row
// of its title, apart from each other: the plot area has no green or grey pixel off its
// two lines (a label inside it would cover the curve), and the green label's box holds
// no grey pixel (the grey label or the title's anti-aliased text over it).
void expect_reference_labels_apart(const staples::render::RgbaImage& image, int panel_left) {
    const ReferenceLabels labels = reference_labels(image, panel_left);
    ASSERT_TRUE(labels.found) << "no green reference line in the plots panel";
    EXPECT_EQ(labels.stray_green, 0);
    EXPECT_EQ(labels.stray_grey, 0);
    EXPECT_GT(labels.legend_green, 20) << "no green label above the plot";
    EXPECT_EQ(labels.grey_in_green_label, 0);
}

// Text of the small plots' numbers (light grey, 0xC0C0C0, at full strength inside a
// glyph's strokes) is a light neutral pixel; the curves (orange), the reference lines
// (red, green, mid grey), the histogram's bars (yellow) and the frame (dark blue) are not.
bool light_neutral(const std::uint8_t* p) {
    const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
    return lo >= 150 && hi - lo <= 12;
}

struct PlotAreas {
    int areas = 0;        // plot frames found in the plots panel
    int text_pixels = 0;  // light neutral pixels inside them
    std::string where;    // the areas, and the first such pixel
};

// The plot areas of the plots panel (columns from `panel_left`, rows from `top`, below the
// title bar): bands of rows mostly not
// the panel's background, each area's columns those of its band that are nearly all frame
// or curve (the gutter beside it, with the y range's numbers, is mostly background).
// The areas are found from the image alone, so the test holds for any layout of them.
PlotAreas text_in_plot_areas(const staples::render::RgbaImage& image, int panel_left, int top) {
    PlotAreas result;
    const std::uint8_t* background = image.at(image.width - 3, image.height - 3);
    const int x0 = panel_left + 20, x1 = image.width - 20;
    auto in_plot = [&](int y) {
        int plain = 0;
        for (int x = x0; x <= x1; ++x) plain += same_color(image.at(x, y), background);
        return 2 * plain < x1 - x0 + 1;
    };
    for (int y = top; y < image.height;) {
        if (!in_plot(y)) {
            ++y;
            continue;
        }
        int end = y;
        while (end + 1 < image.height && in_plot(end + 1)) ++end;
        const int rows = end - y + 1;
        if (rows >= 12) {
            // The widest run of such columns (the window's border is a column of its own).
            int left = image.width, right = -1, run_start = -1;
            for (int x = panel_left; x <= image.width; ++x) {
                int filled = 0;
                for (int r = y; r <= end && x < image.width; ++r)
                    filled += !same_color(image.at(x, r), background) && !light_neutral(image.at(x, r));
                if (x < image.width && 5 * filled >= 4 * rows) {
                    if (run_start < 0) run_start = x;
                } else if (run_start >= 0) {
                    if (x - 1 - run_start > right - left) {
                        left = run_start;
                        right = x - 1;
                    }
                    run_start = -1;
                }
            }
            if (right - left > (image.width - panel_left) / 2) {
                ++result.areas;
                result.where += " area x " + std::to_string(left) + ".." + std::to_string(right) + " y " +
                                std::to_string(y) + ".." + std::to_string(end);
                // The first four are the xy plots. The last, P(theta), has no numbers, but
                // Xvfb's pointer rests at the screen's centre, over it at 1280x720, and its
                // tooltip is text: it is not searched.
                if (result.areas > 4) break;
                for (int r = y; r <= end; ++r)
                    for (int x = left; x <= right; ++x)
                        if (light_neutral(image.at(x, r)) && result.text_pixels++ == 0)
                            result.where += " (text at " + std::to_string(x) + ", " + std::to_string(r) + ")";
            }
        }
        y = end + 1;
    }
    return result;
}

// No number of a plot's ranges lies inside its plot area (over the curve): the y range
// is in the gutter left of it, the x range on a line below the last plot.
void expect_no_text_in_plot_areas(const staples::render::RgbaImage& image, int panel_left, int top) {
    const PlotAreas plots = text_in_plot_areas(image, panel_left, top);
    EXPECT_EQ(plots.areas, 5) << "p, <z>, S2, omega-bar / gamma-dot and P(theta):" << plots.where;
    EXPECT_EQ(plots.text_pixels, 0) << "text inside the plot areas:" << plots.where;
}

}  // namespace

// At scale 2 on 1920x1080 the plots panel is collapsed (docked beside the controls it
// would leave the scene 27% of the width); the script opens it over the scene, where it
// takes the same 720 px at the right it had when docked.
TEST(View, AtScaleTwoOn1920x1080NothingReachesThePlotsPanelsRightEdge) {
    const fs::path dir = fs::current_path() / "lecture2";
    const staples::render::RgbaImage image = screenshot(dir, "1920x1080", "at 0 set plots on\n", "--ui-scale 2");
    ASSERT_EQ(image.width, 1920);
    ASSERT_EQ(image.height, 1080);
    // Window padding is 16 px at scale 2 and ImGui clips at half of it: text that ran
    // past the content area would show in these columns.
    EXPECT_EQ(foreign_pixels_at_right_edge(image, 2, 12, 70), 0);
    expect_reference_labels_apart(image, 1920 - 720);
    expect_no_text_in_plot_areas(image, 1920 - 720, 70);  // below the title bar
    // The panel grew with the scale (720 px, not 360): still its background 700 px in.
    EXPECT_TRUE(same_color(image.at(image.width - 700, image.height - 3), image.at(image.width - 3, image.height - 3)));
    // The controls panel (680 px) is taller than the window: it scrolls (its grab in the
    // scroll bar's 28 px at the right), and between its content and the scroll bar
    // (padding 16 px, clipped at half of it) nothing but background and header bars.
    EXPECT_TRUE(scroll_grab_in_column(image, 680 - 14));
    EXPECT_EQ(foreign_pixels_in_columns(image, 680 - 28 - 14, 680 - 28 - 2, 70), 0);
}

// At 1280 px the plots panel is collapsed at scale 1 too (the scene keeps 55% of the
// width); the script opens it over the scene at the right, 360 px (540 at scale 1.5).
TEST(View, At1280x720NothingReachesThePlotsPanelsRightEdgeAndCtrlScaleWorksByScript) {
    const fs::path dir = fs::current_path() / "lecture1";
    const staples::render::RgbaImage image = screenshot(dir, "1280x720", "at 0 set plots on\n", "");
    ASSERT_EQ(image.width, 1280);
    EXPECT_EQ(foreign_pixels_at_right_edge(image, 2, 6, 40), 0);
    expect_reference_labels_apart(image, 1280 - 360);
    expect_no_text_in_plot_areas(image, 1280 - 360, 40);
    // The controls panel (340 px): it scrolls too at this height; nothing runs into the
    // columns left of its scroll bar (14 px) either.
    EXPECT_TRUE(scroll_grab_in_column(image, 340 - 7));
    EXPECT_EQ(foreign_pixels_in_columns(image, 340 - 14 - 7, 340 - 14 - 2, 40), 0);
    // The scale set while running (as the slider and Ctrl +/- do) takes effect.
    const staples::render::RgbaImage larger =
        screenshot(dir, "1280x720", "at 0 set plots on\nat 5 set ui_scale 1.5\n", "");
    ASSERT_EQ(larger.width, 1280);
    EXPECT_EQ(foreign_pixels_at_right_edge(larger, 2, 9, 50), 0);
    EXPECT_TRUE(
        same_color(larger.at(larger.width - 520, larger.height - 3), larger.at(larger.width - 3, larger.height - 3)));
    EXPECT_FALSE(
        same_color(image.at(image.width - 520, image.height - 3), image.at(image.width - 3, image.height - 3)));
}

TEST(View, CanvasOnlyShowsTheSceneAcrossTheWholeWindow) {
    const fs::path dir = fs::current_path() / "canvas_only";
    const staples::render::RgbaImage image = screenshot(dir, "1280x720", "at 5 set canvas_only on\n", "");
    ASSERT_EQ(image.width, 1280);
    // Where the panels were (left 340 px above the legend, right 360 px; the columns miss
    // the box's outline at x = 300 and 980): the scene (its
    // light background or a coloured staple), not the panels' dark grey. How much of it
    // is background depends on where the staples are when the shot is taken, so the test
    // counts scene pixels of either kind (with the panels shown, nearly none are).
    long scene = 0, dark = 0, total = 0;
    for (int y = 300; y < 560; y += 3)
        for (int x : {20, 150, 250, 1020, 1150, 1270}) {
            const auto* p = image.at(x, y);
            const int low = std::min({p[0], p[1], p[2]}), high = std::max({p[0], p[1], p[2]});
            ++total;
            if (low > 200 || high - low > 40) ++scene;
            if (high < 60) ++dark;
        }
    EXPECT_GT(scene, total * 4 / 5) << scene << " of " << total;
    EXPECT_LT(dark, total / 5) << dark << " of " << total;  // outlines and contact lines only
}

// Record keeps the simulation's clock: one frame per record_every of simulated time from
// the first, however many UI frames went by; the log carries the UI's frame rate and the
// physics' steps per second.
TEST(View, RecordWritesFramesAtTheSimulationClocksCadence) {
    const fs::path dir = fs::current_path() / "record_clock";
    const fs::path scene = lecture_scene(dir), movie = dir / "clock.mp4", log = dir / "log.csv";
    fs::remove(movie);
    fs::remove(log);
    write(dir / "script.txt", "at 0 set record_every 0.5\nat 0 set speed 40\nat 30 record " + movie.string() +
                                  "\nat 150 stop\nat 151 quit\n");
    const Command c = run(std::string(STAPLES_EXECUTABLE) + " view " + scene.string() + " --size 640x480 --script " +
                          (dir / "script.txt").string() + " --exit --log " + log.string());
    ASSERT_EQ(c.status, 0) << c.output;
    std::ifstream in(log);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line,
              "frame,t,strain,phi,shear_rate,compression_rate,steps,holding,wall,ui_fps,steps_per_second,ui_scale");
    double t_start = -1, t_last = -1, last_fps = 0, last_rate = 0;
    const long start = recording_start(read_log(log), 30);
    ASSERT_LT(start, 100) << "the scene was drawn late";
    while (std::getline(in, line)) {
        long frame = 0;
        double t = 0, rest[7], fps = 0, rate = 0;
        if (std::sscanf(line.c_str(), "%ld,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &frame, &t, &rest[0], &rest[1],
                        &rest[2], &rest[3], &rest[4], &rest[5], &rest[6], &fps, &rate) != 11)
            continue;
        if (frame == start) t_start = t;
        if (frame == 149) t_last = t;
        last_fps = fps;
        last_rate = rate;
    }
    ASSERT_GE(t_start, 0.0);
    ASSERT_GT(t_last, t_start + 1.0) << "the simulation hardly advanced while recording";
    EXPECT_GT(last_fps, 0.0);
    EXPECT_GT(last_rate, 0.0);
    const long expected = 1 + long(std::floor((t_last - t_start) / 0.5 + 1e-6));
    const staples::render::testing::DecodedVideo video = staples::render::testing::decode_video(movie);
    // The log's t of frames `start` and 149 bracket the recording up to one snapshot at either
    // end (the physics thread publishes between UI frames), hence +-1; a recording on the
    // UI's clock would hold one frame per UI frame (120) instead. When the clock moved
    // more than 0.5 between two drawn frames (a slow machine) the intervals without a
    // frame of their own are counted as dropped, not written as copies.
    const long dropped = dropped_frames(c.output);
    EXPECT_LE(long(video.luma.size()), 150 - start);
    EXPECT_NEAR(double(video.luma.size() + dropped), double(expected), 1.0)
        << "t from " << t_start << " to " << t_last << "; " << c.output;
}

// "As fast as possible" with an interval shorter than a step: every drawn frame is past
// several intervals. The movie holds at most one frame per drawn frame (it used to hold a
// copy for every interval: 1.5 GB in 10 minutes), and the viewer says how many it dropped.
TEST(View, RecordAtFullSpeedWritesAtMostOneFramePerDrawnFrameAndCountsTheDropped) {
    const fs::path dir = fs::current_path() / "record_full_speed";
    const fs::path scene = lecture_scene(dir), movie = dir / "fast.mp4", log = dir / "log.csv";
    fs::remove(movie);
    fs::remove(log);
    write(dir / "script.txt", "at 0 set record_every 0.001\nat 0 set speed max\nat 10 record " + movie.string() +
                                  "\nat 40 screenshot " + (dir / "shot.png").string() + "\nat 70 stop\nat 71 quit\n");
    const Command c = run(std::string(STAPLES_EXECUTABLE) + " view " + scene.string() + " --size 640x480 --script " +
                          (dir / "script.txt").string() + " --exit --log " + log.string());
    ASSERT_EQ(c.status, 0) << c.output;
    double t_start = -1, t_last = -1;
    const std::vector<Row> rows = read_log(log);
    const long start = recording_start(rows, 10);
    ASSERT_LT(start, 60) << "the scene was drawn late";
    for (const Row& r : rows) {
        if (r.frame == start) t_start = r.t;
        if (r.frame == 69) t_last = r.t;
    }
    ASSERT_GE(t_start, 0.0);
    ASSERT_GT(t_last, t_start);
    const staples::render::testing::DecodedVideo video = staples::render::testing::decode_video(movie);
    EXPECT_GE(video.luma.size(), 2u);
    EXPECT_LE(long(video.luma.size()), 70 - start) << "more frames than were drawn while recording";
    const long dropped = dropped_frames(c.output);
    EXPECT_GT(dropped, 0) << c.output;
    EXPECT_NE(c.output.find("frames dropped (speed too high for 1 frame per 0.001 t)"), std::string::npos) << c.output;
    // Frames and dropped ones together: one per interval from the first frame to the last.
    const long expected = 1 + long(std::floor((t_last - t_start) / 0.001 + 1e-6));
    EXPECT_NEAR(double(long(video.luma.size()) + dropped), double(expected), 1.0) << c.output;
}

namespace {

using staples::render::RgbaImage;

// Whether the block of `side` x `side` pixels at (x, y) is all within 2 of `color`.
bool block_of(const RgbaImage& image, int x, int y, int side, const staples::render::Rgba& color) {
    const int want[3] = {int(color.r * 255.0f + 0.5f), int(color.g * 255.0f + 0.5f), int(color.b * 255.0f + 0.5f)};
    for (int dy = 0; dy < side; ++dy)
        for (int dx = 0; dx < side; ++dx) {
            const auto* p = image.at(x + dx, y + dy);
            for (int k = 0; k < 3; ++k)
                if (std::abs(int(p[k]) - want[k]) > 2) return false;
        }
    return true;
}

// How many of `colors` fill a 3 x 3 block somewhere in the columns [x0, x1) and rows
// [y0, y1) of the image.
int colors_shown(const RgbaImage& image, const std::vector<staples::render::Rgba>& colors, int x0, int x1, int y0,
                 int y1) {
    int shown = 0;
    for (const auto& color : colors) {
        bool found = false;
        for (int y = y0; y + 3 <= y1 && !found; ++y)
            for (int x = x0; x + 3 <= x1 && !found; ++x) found = block_of(image, x, y, 3, color);
        shown += found ? 1 : 0;
    }
    return shown;
}

// The 48 steps of a continuous mode's colour bar, as the legend draws it.
std::vector<staples::render::Rgba> bar_colors(staples::render::ColorMode mode) {
    std::vector<staples::render::Rgba> colors;
    for (int k = 0; k < 48; ++k) colors.push_back(staples::render::color_map_at(mode, (k + 0.5) / 48));
    return colors;
}

// Every colour the contacts legend can give a z >= 1 (any range of z from 1 to 16).
std::vector<staples::render::Rgba> contact_colors() {
    std::vector<staples::render::Rgba> colors;
    for (int lowest = 1; lowest <= 12; ++lowest)
        for (int highest = lowest; highest <= 16; ++highest)
            for (int z = lowest; z <= highest; ++z)
                colors.push_back(staples::render::contact_number_color(z, lowest, highest));
    return colors;
}

// A dense packing (N = 1024 at phi = 0.55, many contacts) relaxing slowly.
fs::path dense_scene(const fs::path& dir) {
    fs::create_directories(dir);
    write(dir / "scene.toml", "[system]\nstate = \"" + std::string(STAPLES_SOURCE_DIR) +
                                  "/bench/scenes/packing_1024_0.55.xyz\"\n\n[[stage]]\nprotocol = \"relax\"\n"
                                  "duration = 1e6\n\n[output]\ndir = \"out\"\n");
    return dir / "scene.toml";
}

}  // namespace

// The legend of every colour mode, read off one run's screenshots: the controls panel
// shows the mode's own colour bar (or, for contacts, its swatches) and not the others'.
TEST(View, EveryColourModeHasALegendWithItsColours) {
    const fs::path dir = fs::current_path() / "legends";
    const fs::path scene = dense_scene(dir);
    const std::vector<std::string> modes = {"distinct", "orientation", "contacts", "omega", "energy"};
    std::string script = "at 0 set speed 1\n";
    for (std::size_t k = 0; k < modes.size(); ++k) {
        script += "at " + std::to_string(10 + 20 * k) + " set color " + modes[k] + "\n";
        script += "at " + std::to_string(25 + 20 * k) + " screenshot " + (dir / (modes[k] + ".png")).string() + "\n";
        fs::remove(dir / (modes[k] + ".png"));
    }
    script += "at 130 set canvas_only on\nat 145 screenshot " + (dir / "floating.png").string() + "\nat 146 quit\n";
    write(dir / "script.txt", script);
    const Command c = run(std::string(STAPLES_EXECUTABLE) + " view " + scene.string() + " --size 1280x800 --script " +
                          (dir / "script.txt").string() + " --exit");
    ASSERT_EQ(c.status, 0) << c.output;
    using staples::render::ColorMode;
    const std::vector<std::pair<std::string, std::vector<staples::render::Rgba>>> sets = {
        {"orientation", bar_colors(ColorMode::orientation)},
        {"contacts", contact_colors()},
        {"omega", bar_colors(ColorMode::omega)},
        {"energy", bar_colors(ColorMode::energy)}};
    for (const std::string& mode : modes) {
        const RgbaImage image = staples::render::read_png(dir / (mode + ".png"));
        ASSERT_EQ(image.width, 1280) << mode;
        for (const auto& [owner, colors] : sets) {
            // The controls panel only (340 px): the scene's staples are not in it.
            const int shown = colors_shown(image, colors, 0, 330, 0, image.height);
            if (owner == mode && owner == "contacts") {
                EXPECT_GE(shown, 4) << mode << " legend: too few contact-number swatches";
            } else if (owner == mode) {
                EXPECT_GE(shown, 40) << mode << " legend: its colour bar is not shown";
            } else {
                EXPECT_LE(shown, owner == "contacts" ? 1 : 3) << owner << "'s colours in the " << mode << " legend";
            }
        }
    }
    // Canvas only (Tab): the legend floats at the bottom left, over the scene.
    const RgbaImage floating = staples::render::read_png(dir / "floating.png");
    ASSERT_EQ(floating.width, 1280);
    EXPECT_GE(colors_shown(floating, bar_colors(ColorMode::energy), 0, 400, floating.height - 200, floating.height),
              40);
}

namespace {

// The viewer as a child process (its pid, so the test can stop it).
pid_t start_viewer(const std::vector<std::string>& arguments) {
    std::vector<char*> argv;
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = -1;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
    return pid;
}

// The last ui_scale of the frame log (its last column); -1 before the first row.
double last_ui_scale(const fs::path& log) {
    std::ifstream in(log);
    std::string line, last;
    std::getline(in, line);  // header
    while (std::getline(in, line))
        if (!line.empty() && line.back() != ',') last = line;
    if (last.empty()) return -1.0;
    return std::atof(last.substr(last.rfind(',') + 1).c_str());
}

// Waits up to 60 s for the log to show `scale`.
bool reaches_scale(const fs::path& log, double scale) {
    for (int k = 0; k < 600; ++k) {
        if (std::abs(last_ui_scale(log) - scale) < 1e-6) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
}

}  // namespace

// Ctrl + / Ctrl - / Ctrl 0 as real key presses: xdotool sends them through the X server
// (XTEST) to the focused window, so they take GLFW's and ImGui's own path to the viewer.
TEST(View, CtrlPlusMinusAndZeroKeysScaleTheUi) {
    if (run("command -v xdotool").status != 0) GTEST_SKIP() << "xdotool is not installed (tools/install-deps.sh)";
    const fs::path dir = fs::current_path() / "ctrl_keys";
    const fs::path scene = lecture_scene(dir), log = dir / "log.csv";
    fs::remove(log);
    const pid_t viewer = start_viewer({STAPLES_EXECUTABLE, "view", scene.string(), "--size", "800x600", "--log",
                                       log.string(), "--frames", "100000", "--exit"});
    ASSERT_GT(viewer, 0);
    ASSERT_TRUE(reaches_scale(log, 1.0)) << "the viewer did not start";
    // The window has the keyboard focus (no window manager runs under Xvfb).
    ASSERT_EQ(run("xdotool search --sync --name 'staples view' windowfocus --sync").status, 0);
    const std::vector<std::pair<std::string, double>> presses = {
        {"ctrl+equal", 1.25}, {"ctrl+equal", 1.5}, {"ctrl+minus", 1.25},  {"ctrl+KP_Subtract", 1.0},
        {"ctrl+minus", 0.75}, {"ctrl+0", 1.0},     {"ctrl+KP_Add", 1.25}, {"equal", 1.25}};
    for (const auto& [keys, scale] : presses) {
        EXPECT_EQ(run("xdotool key --delay 50 " + keys).status, 0) << keys;
        // Without Ctrl, = leaves the scale alone: wait a little before reading it.
        if (keys == "equal") std::this_thread::sleep_for(std::chrono::seconds(2));
        EXPECT_TRUE(reaches_scale(log, scale))
            << keys << " did not give scale " << scale << " (log shows " << last_ui_scale(log) << ")";
    }
    kill(viewer, SIGTERM);
    int status = 0;
    waitpid(viewer, &status, 0);
}

// SIGINT (and SIGTERM) while recording: the viewer finishes the movie as Stop does (its
// index written, so the file plays) and exits with 130, as `staples render` does.
TEST(View, SigintWhileRecordingFinishesTheMovie) {
    const fs::path dir = fs::current_path() / "record_sigint";
    const fs::path scene = lecture_scene(dir), movie = dir / "cut.mp4", log = dir / "log.csv";
    fs::remove(movie);
    fs::remove(log);
    write(dir / "script.txt", "at 0 set record_every 0.1\nat 0 set speed 20\nat 5 record " + movie.string() + "\n");
    const pid_t viewer = start_viewer({STAPLES_EXECUTABLE, "view", scene.string(), "--size", "640x480", "--script",
                                       (dir / "script.txt").string(), "--log", log.string()});
    ASSERT_GT(viewer, 0);
    // Interrupt once the recording has run for a while (frame 40 of the log).
    bool recording = false;
    for (int k = 0; k < 1200 && !recording; ++k) {
        const std::vector<Row> rows = read_log(log);
        recording = !rows.empty() && rows.back().frame >= 40;
        if (!recording) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    EXPECT_TRUE(recording) << "the viewer did not reach frame 40";
    ASSERT_TRUE(fs::exists(movie));
    kill(viewer, SIGINT);
    int status = 0;
    ASSERT_EQ(waitpid(viewer, &status, 0), viewer);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal: the movie was not finished";
    EXPECT_EQ(WEXITSTATUS(status), 130);
    const staples::render::testing::DecodedVideo video = staples::render::testing::decode_video(movie);
    EXPECT_GE(video.luma.size(), 1u);
    EXPECT_EQ(video.width, 640);
    // The index ("moov") is in the file: it was finished, not cut off.
    std::ifstream in(movie, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(bytes.find("moov"), std::string::npos);
}

// A script's request the viewer cannot honour is an error naming the file, the line and
// the command, before the window runs (it used to be ignored, exit 0).
TEST(View, RecordingToAnUnsupportedContainerIsAnErrorNamingTheScriptLine) {
    const fs::path dir = fs::current_path() / "record_avi";
    fs::create_directories(dir);
    fs::remove(dir / "x.avi");
    write(dir / "script.txt", "at 2 set speed 5\nat 5 record " + (dir / "x.avi").string() + "\nat 20 quit\n");
    const Command c = run(std::string(STAPLES_EXECUTABLE) + " view --set system.N=16 --size 640x480 --script " +
                          (dir / "script.txt").string() + " --exit");
    EXPECT_EQ(c.status, 1) << c.output;
    EXPECT_NE(c.output.find("staples: error: view: " + (dir / "script.txt").string() + ":2: record: "),
              std::string::npos)
        << c.output;
    EXPECT_NE(c.output.find(".mp4"), std::string::npos) << c.output;
    EXPECT_FALSE(fs::exists(dir / "x.avi"));
}

// --screenshot and --exit without --frames: the shot of the first frame that shows the
// scene, then the viewer quits (it used to quit at once, writing nothing, with status 0).
TEST(View, ScreenshotWithoutFramesIsTakenOnceTheSceneIsDrawn) {
    const fs::path dir = fs::current_path() / "shot_no_frames";
    fs::create_directories(dir);
    const fs::path shot = dir / "first.png";
    fs::remove(shot);
    const Command c = run(std::string(STAPLES_EXECUTABLE) + " view " + lecture_scene(dir).string() +
                          " --size 800x600 --screenshot " + shot.string() + " --exit");
    ASSERT_EQ(c.status, 0) << c.output;
    ASSERT_TRUE(fs::exists(shot)) << c.output;
    const RgbaImage image = staples::render::read_png(shot);
    EXPECT_EQ(image.width, 800);
    EXPECT_EQ(image.height, 600);
    // The scene is in it: its white background in the canvas (right of the controls).
    long white = 0, total = 0;
    for (int y = 100; y < 500; y += 4)
        for (int x = 400; x < 790; x += 4, ++total)
            white += *std::min_element(image.at(x, y), image.at(x, y) + 3) > 240;
    EXPECT_GT(white, total / 5);
}

namespace {

struct Box {
    std::string name;
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

Box box_of(const std::string& name, const nlohmann::json& rect) {
    return {name, rect[0].get<float>(), rect[1].get<float>(), rect[2].get<float>(), rect[3].get<float>()};
}

// Checks one `layout` report: the canvas keeps its share, the windows drawn over it
// (docked panels, overlays, the floating legend, the toggles) overlap neither each other
// nor leave the window, no item of a window reaches past its content region (a label cut
// off), and the labelled widgets lie inside their window's content region.
void expect_layout_sound(const fs::path& file, float width, float height, const std::string& what) {
    SCOPED_TRACE(what);
    ASSERT_TRUE(fs::exists(file));
    std::ifstream in(file);
    const nlohmann::json layout = nlohmann::json::parse(in);
    EXPECT_EQ(layout["window"][0].get<float>(), width);
    const float share = layout["canvas_share"].get<float>();
    EXPECT_GE(share, layout["min_canvas_share"].get<float>());
    EXPECT_GE(share, 0.55f);
    std::vector<Box> windows;
    for (const auto& w : layout["windows"]) {
        windows.push_back(box_of(w["name"].get<std::string>(), w["rect"]));
        const Box& b = windows.back();
        EXPECT_GE(b.x0, 0.0f) << b.name;
        EXPECT_GE(b.y0, 0.0f) << b.name;
        EXPECT_LE(b.x1, width) << b.name;
        EXPECT_LE(b.y1, height) << b.name;
        EXPECT_LE(w["items_right"].get<float>(), w["content_right"].get<float>() + 0.5f)
            << b.name << ": an item reaches past the content region (a label cut off)";
    }
    for (std::size_t a = 0; a < windows.size(); ++a)
        for (std::size_t b = a + 1; b < windows.size(); ++b)
            EXPECT_FALSE(windows[a].overlaps(windows[b])) << windows[a].name << " overlaps " << windows[b].name;
    // Docked panels lie beside the canvas, not over it.
    const Box canvas = box_of("canvas", layout["canvas"]);
    for (const auto& w : layout["windows"]) {
        const std::string name = w["name"].get<std::string>();
        if ((name == "controls" && layout["controls"] == "docked") ||
            (name == "plots" && layout["plots"] == "docked")) {
            EXPECT_FALSE(box_of(name, w["rect"]).overlaps(canvas)) << name << " covers the canvas";
        }
    }
    for (const auto& item : layout["items"]) {
        const Box b = box_of(item["name"].get<std::string>(), item["rect"]);
        EXPECT_LE(b.x1, item["content_right"].get<float>() + 0.5f) << b.name << " is cut off at the right";
        EXPECT_GT(b.x1, b.x0) << b.name;
    }
}

}  // namespace

// Lecture layout (issue 25): at UI scale 2 the scene keeps at least 55% of the width,
// in a 1280x800 window (both panels collapse to toggles and open over the scene one at
// a time) and in 1920x1080 (the controls stay docked, the plots collapse); no panel
// covers another and no label is cut off, with each collapsed panel shut or opened; a
// recording holds the canvas at its own size.
TEST(View, AtScaleTwoTheSceneKeepsItsShareAndNoPanelCoversAnother) {
    for (const auto& [size, width, height] : {std::tuple{std::string("1280x800"), 1280.0f, 800.0f},
                                              std::tuple{std::string("1920x1080"), 1920.0f, 1080.0f}}) {
        const fs::path dir = fs::current_path() / ("lecture_layout_" + size);
        const fs::path scene = lecture_scene(dir), movie = dir / "canvas.mp4";
        fs::remove(movie);
        auto file = [&](const std::string& name) { return (dir / name).string(); };
        for (const char* name : {"shut.json", "controls.json", "plots.json", "shut.png", "controls.png", "plots.png"})
            fs::remove(dir / name);
        write(dir / "script.txt", "at 0 set color omega\nat 0 set contacts on\nat 5 record " + file("canvas.mp4") +
                                      "\nat 20 layout " + file("shut.json") + "\nat 20 screenshot " + file("shut.png") +
                                      "\nat 21 set controls on\nat 30 layout " + file("controls.json") +
                                      "\nat 30 screenshot " + file("controls.png") + "\nat 31 set plots on\n" +
                                      "at 40 layout " + file("plots.json") + "\nat 40 screenshot " + file("plots.png") +
                                      "\nat 41 stop\nat 42 quit\n");
        const Command c = run(std::string(STAPLES_EXECUTABLE) + " view " + scene.string() + " --size " + size +
                              " --ui-scale 2 --script " + file("script.txt") + " --exit");
        ASSERT_EQ(c.status, 0) << c.output;
        expect_layout_sound(dir / "shut.json", width, height, size + ", collapsed panels shut");
        expect_layout_sound(dir / "controls.json", width, height, size + ", controls opened");
        expect_layout_sound(dir / "plots.json", width, height, size + ", plots opened");
        std::ifstream in(dir / "plots.json");
        const nlohmann::json layout = nlohmann::json::parse(in);
        EXPECT_EQ(layout["plots"], "overlay");
        EXPECT_EQ(layout["controls"], size == "1280x800" ? "closed" : "docked");  // one overlay at a time at 1280
        // The recording is the canvas alone, at the canvas's size.
        const staples::render::testing::DecodedVideo video = staples::render::testing::decode_video(movie);
        const float canvas_width = layout["canvas"][2].get<float>() - layout["canvas"][0].get<float>();
        EXPECT_EQ(video.width, int(canvas_width) & ~1);
        EXPECT_EQ(video.height, int(height) & ~1);
        EXPECT_EQ(layout["recording_size"][0].get<int>(), video.width);
    }
}

// Without --size the window takes the screen's work area: under this Xvfb (tests/ui's
// CMakeLists: -screen 0 1920x1080x24, no window manager, no desktop panels) all of it.
TEST(View, WithoutASizeTheWindowTakesTheScreensWorkArea) {
    const fs::path dir = fs::current_path() / "screen_size";
    fs::create_directories(dir);
    const fs::path shot = dir / "shot.png";
    fs::remove(shot);
    const Command c = run(std::string(STAPLES_EXECUTABLE) + " view --set system.N=16 --frames 3 --screenshot " +
                          shot.string() + " --exit");
    ASSERT_EQ(c.status, 0) << c.output;
    const RgbaImage image = staples::render::read_png(shot);
    EXPECT_EQ(image.width, 1920);
    EXPECT_EQ(image.height, 1080);
}
