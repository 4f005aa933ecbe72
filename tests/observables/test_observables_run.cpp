// The observables inside a run: an isolated staple in shear against docs/physics.md's analytic
// P(theta) and <|theta-dot|>, and the [observables] table's error messages.
#include "error.hpp"
#include "forces.hpp"
#include "observables.hpp"
#include "run.hpp"
#include "scene.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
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
         << "[observables]\nevery = 0\nduring = \"shear\"\ntheta_bins = 36\nselect = [\"p_theta\", \"omega\", "
            "\"order\"]\n";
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
    const std::string base =
        "[system]\nN = 4\n[[stage]]\nprotocol = \"relax\"\nduration = 1\n[observables]\nevery = 1\n";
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
    EXPECT_EQ(message("select = [\"p_theta\", \"nope\"]\n").find(":8: observables.select: unknown observable 'nope'"),
              tmp.size());
    EXPECT_EQ(message("every_strain = 1\n"),
              tmp + ":8: observables.every_strain: give either every or every_strain, not both");
    EXPECT_EQ(message("theta_bins = 0\n"), tmp + ":8: observables.theta_bins: must be between 1 and 100000");
    EXPECT_EQ(message("during = \"sometimes\"\n").rfind(tmp + ":8: observables.during: must be", 0), 0u);
    EXPECT_EQ(message("theta_dot = \"later\"\n"), tmp + ":8: observables.theta_dot: must be \"state\" or \"step\"");
    EXPECT_EQ(message("theta_dot = 1\n"), tmp + ":8: observables.theta_dot: expected a string");
    EXPECT_EQ(message("", {"observables.bin_width=-1"}), "--set: observables.bin_width: must be > 0");
    EXPECT_EQ(message("strain_window = \"five\"\n"), tmp + ":8: observables.strain_window: expected a number");
    EXPECT_EQ(message("min_pair_distance = -1\n"), tmp + ":8: observables.min_pair_distance: must be >= 0");
    EXPECT_EQ(message("min_pairs = 1.5\n"), tmp + ":8: observables.min_pairs: expected an integer");
    EXPECT_EQ(message("min_pair_density = \"low\"\n"), tmp + ":8: observables.min_pair_density: expected a number");
    EXPECT_EQ(message("min_pair_distanse = 2\n")
                  .rfind(tmp + ":8: observables.min_pair_distanse: unknown key; did you mean", 0),
              0u);
}

// ---- pair counts, flags and the checkpoint record of the correlations -------------

namespace {

// N = 8 staples in a box of 64: staples 0 and 1 overlap deeply (centres 0.54 apart, |dy|
// = 0.2 < strip), pushed apart along y with +-0.4 and turned with torques +-tau; the six
// others are free and far from every other (|dy| >= 3, |r| > 2). So every sample has
// one pair in the first bin of c_y and of c_omega and none elsewhere in it, and the
// normalisation by the all-staple C(0) gives -N/2 = -4 there; the same pair's own
// variance gives -1.
struct OverlapPair {
    State state;
    ContactReport report;
    OverlapPair() {
        state.L = 64;
        state.position = {{0, 0}, {0.5, 0.2}};
        for (int k = 0; k < 6; ++k) state.position.emplace_back(-20 + 7.0 * k, 3.0 + 6.0 * k);
        state.theta.assign(8, 0.3);
        report.forces.force.assign(8, Eigen::Vector2d::Zero());
        report.forces.torque.assign(8, 0.0);
        report.forces.force[0] = {0, -0.4};
        report.forces.force[1] = {0, 0.4};
        report.forces.torque[0] = 0.05;
        report.forces.torque[1] = -0.05;
        report.contact_number.assign(8, 0);
        report.staple_energy.assign(8, 0.0);
    }
};

Scene pair_scene(const fs::path& out, const std::string& extra) {
    std::ostringstream text;
    text << "[system]\nN = 8\n[[stage]]\nprotocol = \"relax\"\nduration = 1\n"
         << "[output]\ndir = \"" << out.string() << "\"\n"
         << "[observables]\nevery = 0\nselect = [\"c_y\", \"c_omega\"]\n"
         << extra;
    return parse_scene(text.str(), (out.parent_path() / "pair.toml").string(), out.parent_path());
}

void sample(Writer& w, OverlapPair& p, int times) {
    for (int k = 0; k < times; ++k) {
        p.state.time += 1;
        Moment m;
        m.time = p.state.time;
        Instant in{p.state, m};
        in.report = &p.report;
        w.write(in);
    }
}

void finish(Writer& w, OverlapPair& p) {
    Moment m;
    Instant in{p.state, m};
    in.report = &p.report;
    w.finish(in);
}

std::string test_read(const fs::path& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

nlohmann::json read_json(const fs::path& path) {
    std::ifstream j(path);
    return nlohmann::json::parse(j);
}

}  // namespace

// The configuration that gave |C(x)/C(0)| > 1: flagged out of range (column and warning),
// sparse (5 pairs < min_pairs), left out of xi; the pairs column counts one pair per
// sample; the bounded column is -1. A cutoff above the pair's distance removes it.
TEST(ObservablesRun, OverlappingPairIsFlaggedAndCutoffRemovesIt) {
    const fs::path out = fs::path(STAPLES_TEST_TMP) / "pair_flags";
    fs::remove_all(out);
    fs::create_directories(out);
    OverlapPair p;
    {
        const Scene scene = pair_scene(out, "");
        auto w = make_observables(*scene.observables, scene);
        w->begin(false);
        sample(*w, p, 5);
        finish(*w, p);
    }
    auto cy = read_csv(out / "c_y.csv");
    ASSERT_EQ(cy.size(), 17u);  // r = 0, then 16 bins of 2 up to L/2
    EXPECT_EQ(cy[0].at("C_y_norm"), 1.0);
    EXPECT_EQ(cy[1].at("x"), 1.0);
    EXPECT_EQ(cy[1].at("pairs"), 5.0);
    EXPECT_NEAR(cy[1].at("C_y_norm"), -4.0, 1e-12);
    EXPECT_EQ(cy[1].at("out_of_range"), 1.0);
    EXPECT_EQ(cy[1].at("sparse"), 1.0);
    EXPECT_NEAR(cy[1].at("C_y_pair_norm"), -1.0, 1e-12);
    // One pair a sample where uniform centres give 28 * 8 / 64^2 of one.
    EXPECT_NEAR(cy[1].at("pair_density"), 1.0 / (28.0 * 8 / (64.0 * 64)), 1e-7);
    for (std::size_t k = 2; k < cy.size(); ++k) {
        EXPECT_EQ(cy[k].at("pairs"), 0.0) << k;
        EXPECT_EQ(cy[k].at("sparse"), 1.0) << k;
        EXPECT_EQ(cy[k].at("out_of_range"), 0.0) << k;
    }
    auto cw = read_csv(out / "c_omega.csv");
    EXPECT_EQ(cw[1].at("pairs"), 5.0);
    EXPECT_NEAR(cw[1].at("C_omega_norm"), -4.0, 1e-12);
    EXPECT_EQ(cw[1].at("out_of_range"), 1.0);
    EXPECT_NEAR(cw[1].at("C_omega_pair_norm"), -1.0, 1e-12);
    EXPECT_NEAR(cw[1].at("pair_density"), 1.0 / (28.0 * 4 * pi / (64.0 * 64)), 1e-7);
    // xi: the only finite bin is sparse, so there is none (the old code said 1.0).
    auto xi = read_csv(out / "xi.csv");
    EXPECT_TRUE(std::isnan(xi[0].at("xi")));
    auto j = read_json(out / "observables.json");
    EXPECT_EQ(j["c_y_out_of_range_bins"].get<long>(), 1);
    EXPECT_EQ(j["c_omega_out_of_range_bins"].get<long>(), 1);
    EXPECT_EQ(j["c_y_sparse_bins"].get<long>(), 16);
    EXPECT_EQ(j["c_y_pair_norm_samples"].get<long>(), 5);
    bool warned = false;
    for (const auto& line : j["warnings"])
        warned = warned || line.get<std::string>().rfind(
                               "c_y: C_y_norm = C_y(x)/C_y(0) outside [-1, 1] in 1 bin(s) at x = 1", 0) == 0;
    EXPECT_TRUE(warned) << j["warnings"].dump();

    // With min_pairs = 1 and min_pair_density = 0 the bin is not sparse and is xi.
    fs::remove_all(out);
    fs::create_directories(out);
    {
        const Scene scene = pair_scene(out, "min_pairs = 1\nmin_pair_density = 0\n");
        auto w = make_observables(*scene.observables, scene);
        w->begin(false);
        sample(*w, p, 5);
        finish(*w, p);
    }
    EXPECT_EQ(read_csv(out / "c_y.csv")[1].at("sparse"), 0.0);
    EXPECT_EQ(read_csv(out / "xi.csv")[0].at("xi"), 1.0);

    // A cutoff of 0.6 > 0.54: the pair is gone from every bin, nothing is out of range.
    fs::remove_all(out);
    fs::create_directories(out);
    {
        const Scene scene = pair_scene(out, "min_pair_distance = 0.6\n");
        auto w = make_observables(*scene.observables, scene);
        w->begin(false);
        sample(*w, p, 5);
        finish(*w, p);
    }
    cy = read_csv(out / "c_y.csv");
    EXPECT_EQ(cy[1].at("pairs"), 0.0);
    EXPECT_TRUE(std::isnan(cy[1].at("C_y_norm")));
    EXPECT_EQ(cy[1].at("out_of_range"), 0.0);
    EXPECT_EQ(read_json(out / "observables.json")["c_y_out_of_range_bins"].get<long>(), 0);
    // And 0.5 < 0.54 keeps it.
    fs::remove_all(out);
    fs::create_directories(out);
    {
        const Scene scene = pair_scene(out, "min_pair_distance = 0.5\n");
        auto w = make_observables(*scene.observables, scene);
        w->begin(false);
        sample(*w, p, 5);
        finish(*w, p);
    }
    EXPECT_EQ(read_csv(out / "c_y.csv")[1].at("pairs"), 5.0);
    fs::remove_all(out);
}

// A checkpoint record of the observables as staples wrote it before the pooled pair sums
// (everything up to the strain window's sums, then nothing) still loads: the series and
// pair counts carry on, the pooled sums cover the samples after the resume only. The old
// record is this writer's record with the appended section cut off, which is the old
// layout token for token (the section is only ever appended).
TEST(ObservablesRun, CheckpointRecordWithoutPooledSumsResumes) {
    const fs::path out = fs::path(STAPLES_TEST_TMP) / "pair_resume";
    fs::remove_all(out);
    fs::create_directories(out);
    OverlapPair p;
    const Scene scene = pair_scene(out, "");
    std::string record;
    {
        auto w = make_observables(*scene.observables, scene);
        w->begin(false);
        sample(*w, p, 3);
        std::ostringstream o;
        w->save(o);
        record = o.str();
    }
    const auto cut = record.find(" pooled-pairs");
    ASSERT_NE(cut, std::string::npos);
    const std::string old_record = record.substr(0, cut);
    // The old layout ends with the strain window's 3 x 3 sums.
    EXPECT_EQ(old_record.find("pooled"), std::string::npos);
    const OverlapPair before = p;

    for (const std::string& r : {old_record, record}) {
        p = before;
        auto w = make_observables(*scene.observables, scene);
        w->begin(true);
        std::istringstream in(r);
        w->load(in);
        sample(*w, p, 2);
        finish(*w, p);
        const auto cy = read_csv(out / "c_y.csv");
        EXPECT_EQ(cy[0].at("pairs"), 5.0);  // samples
        EXPECT_EQ(cy[1].at("pairs"), 5.0);
        EXPECT_NEAR(cy[1].at("C_y_norm"), -4.0, 1e-12);
        EXPECT_NEAR(cy[1].at("C_y_pair_norm"), -1.0, 1e-12);
        EXPECT_NEAR(cy[1].at("pair_density"), 1.0 / (28.0 * 8 / (64.0 * 64)), 1e-7);
        const auto j = read_json(out / "observables.json");
        EXPECT_EQ(j["samples"].get<long>(), 5);
        EXPECT_EQ(j["c_y_pair_norm_samples"].get<long>(), r == record ? 5 : 2);
        // samples.csv: the header and five rows (three before the checkpoint).
        std::ifstream s(out / "samples.csv");
        int lines = 0;
        for (std::string line; std::getline(s, line);) ++lines;
        EXPECT_EQ(lines, 6);
        // The next checkpoint is in the new layout.
        std::ostringstream o;
        w->save(o);
        EXPECT_NE(o.str().find(" pooled-pairs"), std::string::npos);
        // Back to the checkpoint's samples.csv (load truncates it to its length then).
        std::istringstream again(record);
        auto w2 = make_observables(*scene.observables, scene);
        w2->begin(true);
        w2->load(again);
    }
    // A damaged appended section is refused, not half read.
    auto w = make_observables(*scene.observables, scene);
    w->begin(true);
    std::istringstream bad(old_record + " pooled-pairs 3 0x1p+0");
    EXPECT_THROW(w->load(bad), InputError);
    fs::remove_all(out);
}

// Every observable's share of the record is read back as it was written: a record loaded
// into a new writer saves to the same text, and a run interrupted after 5 of 8 samples and
// resumed from its record ends with the record, samples.csv, stress_windows.csv and
// observables.json of the same 8 samples uninterrupted (every observable selected, the
// strain crossing windows of stress_windows.csv, the angles and stress changing).
TEST(ObservablesRun, EveryObservablesRecordResumesToTheUninterruptedRun) {
    const fs::path root = fs::path(STAPLES_TEST_TMP) / "record_round_trip";
    fs::remove_all(root);
    auto scene_in = [&](const fs::path& out) {
        fs::create_directories(out);
        const std::string text =
            "[system]\nN = 8\n[[stage]]\nprotocol = \"shear\"\nrate = 0.01\nstrain = 1\n"
            "[output]\ndir = \"" +
            out.string() + "\"\n[observables]\nevery = 0\nstrain_window = 1\nr_max = 30\n";
        return parse_scene(text, (root / "all.toml").string(), root);
    };
    auto step = [](Writer& w, OverlapPair& p, int k) {
        p.state.time += 1;
        p.state.strain += 0.3;
        for (double& t : p.state.theta) t += 0.1 * k;
        p.report.stress << 0.2 + 0.01 * k, -0.03 * k, 0.02, 0.3 - 0.01 * k;
        p.report.energy = 0.001 * k;
        Moment m;
        m.time = p.state.time;
        m.strain = p.state.strain;
        Instant in{p.state, m};
        in.shear_rate = 0.01;
        in.report = &p.report;
        w.write(in);
    };
    auto record = [](const Writer& w) {
        std::ostringstream o;
        w.save(o);
        return o.str();
    };
    const Scene cut = scene_in(root / "cut"), whole = scene_in(root / "whole");
    OverlapPair a, b, at_cut;
    std::string saved;
    {
        auto w = make_observables(*cut.observables, cut);
        w->begin(false);
        for (int k = 0; k < 5; ++k) step(*w, a, k);
        saved = record(*w);
        at_cut = a;
        for (int k = 5; k < 7; ++k) step(*w, a, k);  // lost: the resume truncates its rows
    }
    auto resumed = make_observables(*cut.observables, cut);
    resumed->begin(true);
    std::istringstream in(saved);
    resumed->load(in);
    EXPECT_EQ(record(*resumed), saved);
    a = at_cut;
    for (int k = 5; k < 8; ++k) step(*resumed, a, k);
    auto fresh = make_observables(*whole.observables, whole);
    fresh->begin(false);
    for (int k = 0; k < 8; ++k) step(*fresh, b, k);
    EXPECT_EQ(record(*resumed), record(*fresh));
    finish(*resumed, a);
    finish(*fresh, b);
    for (const char* name : {"samples.csv", "stress_windows.csv", "observables.json", "p_theta.csv", "order.csv",
                             "omega.csv", "g2.csv", "c_y.csv", "c_omega.csv", "fabric.csv", "stress.csv"})
        EXPECT_EQ(test_read(root / "cut" / name), test_read(root / "whole" / name)) << name;
    EXPECT_EQ(read_json(root / "whole" / "observables.json")["samples"].get<long>(), 8);
    EXPECT_GT(test_read(root / "whole" / "stress_windows.csv").size(), 100u);
    fs::remove_all(root);
}

// A checkpoint written by staples 0.1.0-ecb3a93 (the main branch before the pooled pair
// sums; fixtures/README.md) resumes: the run finishes, its old columns are those of the
// same run uninterrupted, and the same-pairs normalisation covers the samples after the
// resume (150 - 65).
TEST(ObservablesRun, CheckpointOfAnOlderStaplesResumes) {
    const fs::path root = fs::path(STAPLES_TEST_TMP) / "old_checkpoint";
    fs::remove_all(root);
    fs::create_directories(root);
    const fs::path run = root / "run", fresh = root / "fresh";
    fs::copy(fs::path(STAPLES_TEST_FIXTURES) / "checkpoint_ecb3a93", run, fs::copy_options::recursive);
    auto shell = [](const std::string& args) {
        return std::system((std::string("\"") + STAPLES_BIN + "\" " + args).c_str());
    };
    ASSERT_EQ(shell("run --resume \"" + run.string() + "\" --quiet"), 0);
    ASSERT_EQ(shell("run \"" + (run / "scene.toml").string() + "\" --out \"" + fresh.string() + "\" --quiet"), 0);
    std::ifstream summary(run / "summary.json");
    EXPECT_EQ(nlohmann::json::parse(summary)["status"], "ok");
    const auto j = read_json(run / "observables.json");
    EXPECT_EQ(j["samples"].get<long>(), 150);
    EXPECT_EQ(j["c_y_pair_norm_samples"].get<long>(), 85);
    EXPECT_EQ(j["c_omega_pair_norm_samples"].get<long>(), 85);
    EXPECT_EQ(read_json(fresh / "observables.json")["c_y_pair_norm_samples"].get<long>(), 150);
    for (const char* name : {"c_y.csv", "c_omega.csv"}) {
        const auto a = read_csv(run / name), b = read_csv(fresh / name);
        ASSERT_EQ(a.size(), b.size()) << name;
        ASSERT_GT(a.size(), 3u);
        for (std::size_t k = 0; k < a.size(); ++k)
            for (const auto& [column, value] : b[k]) {
                if (column.find("pair_norm") != std::string::npos) continue;  // fewer samples after the resume
                if (std::isnan(value))
                    EXPECT_TRUE(std::isnan(a[k].at(column))) << name << " " << column << " " << k;
                else
                    EXPECT_EQ(a[k].at(column), value) << name << " " << column << " " << k;
            }
        for (std::size_t k = 1; k < a.size(); ++k) {
            const double v = a[k].at(std::string(name) == "c_y.csv" ? "C_y_pair_norm" : "C_omega_pair_norm");
            if (std::isfinite(v)) EXPECT_LE(std::abs(v), 1.0) << name << " " << k;
        }
    }
    EXPECT_EQ(test_read(run / "xi.csv"), test_read(fresh / "xi.csv"));
    fs::remove_all(root);
}
