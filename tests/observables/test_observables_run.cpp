// The observables inside a run: an isolated staple in shear against docs/physics.md's analytic
// P(theta) and <|theta-dot|>, and the [observables] table's error messages.
#include "error.hpp"
#include "observables.hpp"
#include "run.hpp"
#include "scene.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

using namespace staples;
namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;

namespace {

std::vector<std::map<std::string, double>> read_csv(const fs::path& path) {
    std::ifstream in(path);
    std::string line;
    std::vector<std::string> header;
    std::getline(in, line);
    std::stringstream hs(line);
    for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
    std::vector<std::map<std::string, double>> rows;
    while (std::getline(in, line)) {
        std::stringstream ls(line);
        std::map<std::string, double> row;
        std::size_t k = 0;
        for (std::string v; std::getline(ls, v, ','); ++k)
            if (k < header.size()) row[header[k]] = v == "nan" ? NAN : std::atof(v.c_str());
        rows.push_back(row);
    }
    return rows;
}

std::map<std::string, std::string> quantities(const fs::path& path) {
    std::ifstream in(path);
    std::string line;
    std::map<std::string, std::string> out;
    std::getline(in, line);
    while (std::getline(in, line)) {
        const auto c = line.find(',');
        out[line.substr(0, c)] = line.substr(c + 1);
    }
    return out;
}

}  // namespace

// One staple in a big box rotates with theta-dot = -gamma-dot f(theta); sampled at every
// step over exactly two turns, P(theta) = omega-bar / (2 pi gamma-dot f(theta)) and
// <|theta-dot|> / gamma-dot = sqrt(1 - C^2) / 2 = 0.409537 (docs/physics.md).
TEST(ObservablesRun, IsolatedStapleMatchesAnalyticForms) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    const double ratio = shape.isolated_rotation_ratio();
    ASSERT_NEAR(ratio, 0.409537, 1e-6);
    const double turns_strain = 2 * (2 * pi / ratio);
    const fs::path out = fs::path(STAPLES_TEST_TMP) / "isolated";
    fs::remove_all(out);
    std::ostringstream text;
    text.precision(17);
    text << "[system]\nN = 1\nphi0 = 0.01\nseed = 3\n"
         << "[[stage]]\nprotocol = \"shear\"\nrate = 0.05\nstrain = " << turns_strain << "\n"
         << "[output]\ndir = \"" << out.string() << "\"\nevery = 0\n"
         << "[observables]\nevery = 0\nduring = \"shear\"\ntheta_bins = 36\nselect = [\"p_theta\", \"omega\", \"order\"]\n";
    const Scene scene = parse_scene(text.str(), "isolated.toml", ".");
    RunOptions options;
    const RunSummary s = run_scene(scene, options);
    ASSERT_EQ(s.status, "ok");

    const auto rows = read_csv(out / "p_theta.csv");
    ASSERT_EQ(rows.size(), 36u);
    const double C = shape.anisotropy;
    auto F = [&](double t) { return 2 / std::sqrt(1 - C * C) * std::atan(std::sqrt((1 + C) / (1 - C)) * std::tan(t)); };
    double total = 0;
    int checked = 0;
    for (const auto& r : rows) {
        const double lo = r.at("theta_lo"), hi = r.at("theta_hi");
        total += r.at("P") * (hi - lo);
        double a = lo - pi * std::round(lo / pi);
        if (a + (hi - lo) > pi / 2 - 1e-9) continue;
        const double exact = ratio / (2 * pi) * (F(a + (hi - lo)) - F(a)) / (hi - lo);
        EXPECT_NEAR(r.at("P"), exact, 0.01 * exact) << "bin at " << lo;
        EXPECT_NEAR(r.at("P_isolated"), exact, 1e-6 * exact);
        ++checked;
    }
    EXPECT_GE(checked, 30);
    EXPECT_NEAR(total, 1.0, 1e-9);

    const auto w = quantities(out / "omega.csv");
    const double abs_ratio = std::atof(w.at("mean_abs_rate_over_rate").c_str());
    const double omega_bar = std::atof(w.at("omega_bar_over_rate").c_str());
    const double mean_f = std::atof(w.at("mean_f").c_str());
    EXPECT_NEAR(abs_ratio, ratio, 2e-4);
    EXPECT_NEAR(omega_bar, ratio, 2e-4);
    EXPECT_NEAR(mean_f, ratio, 2e-4);  // no torque: omega-bar / gamma-dot = <f>
    // The time average of f over a turn is sqrt(1 - C^2)/2 too; S_2 of an isolated staple:
    // <cos 2 theta> = (1 - sqrt(1 - C^2)) / C (from P), theta_2 = 0.
    const auto order = read_csv(out / "order.csv");
    EXPECT_NEAR(order[1].at("S"), (1 - std::sqrt(1 - C * C)) / C, 2e-3);
    EXPECT_NEAR(order[1].at("theta_deg"), 0.0, 0.5);
    EXPECT_NEAR(order[0].at("S"), 0.0, 5e-3);

    std::ifstream j(out / "observables.json");
    const auto json = nlohmann::json::parse(j);
    EXPECT_GT(json["samples"].get<long>(), 20000);
}

TEST(ObservablesRun, BadKeysNameFileLineAndKey) {
    const std::string base = "[system]\nN = 4\n[[stage]]\nprotocol = \"relax\"\nduration = 1\n[observables]\nevery = 1\n";
    const std::string tmp = (fs::path(STAPLES_TEST_TMP) / "obs.toml").string();
    auto message = [&](const std::string& extra, const std::vector<std::string>& sets = {}) {
        const fs::path file = fs::path(STAPLES_TEST_TMP) / "obs.toml";
        fs::create_directories(file.parent_path());
        std::ofstream(file) << base + extra;
        const Scene scene = load_scene(file, sets);
        try {
            (void)make_observables(*scene.observables, scene);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("bogus = 2\n"), tmp + ":8: observables.bogus: unknown key");
    EXPECT_EQ(message("select = [\"p_theta\", \"nope\"]\n").find(":8: observables.select: unknown observable 'nope'"), tmp.size());
    EXPECT_EQ(message("every_strain = 1\n"), tmp + ":8: observables.every_strain: give either every or every_strain, not both");
    EXPECT_EQ(message("theta_bins = 0\n"), tmp + ":8: observables.theta_bins: must be between 1 and 100000");
    EXPECT_EQ(message("during = \"sometimes\"\n").rfind(tmp + ":8: observables.during: must be", 0), 0u);
    EXPECT_EQ(message("", {"observables.bin_width=-1"}), "--set: observables.bin_width: must be > 0");
    EXPECT_EQ(message("strain_window = \"five\"\n"), tmp + ":8: observables.strain_window: expected a number");
}
