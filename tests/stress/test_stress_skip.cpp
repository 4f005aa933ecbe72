// Skip what a scene does not need (issue 6): no GL context without [render], no
// observable pass when the columns need no contacts, and heun_adaptive spends far fewer
// force evaluations per unit time on a dilute stage than on a dense one.
#include "stress_helpers.hpp"

#include <sstream>
#include <vector>

namespace staples {
namespace {

TEST(StressSkip, NoRenderNoContextNoContactsNoPasses) {
    const auto dir = test::scratch_dir("skip");
    const auto r = stress::run_text(
        "[system]\nN = 64\nphi0 = 0.3\nseed = 4\n[[stage]]\nprotocol = \"compress\"\nrate = 1e-2\nuntil_phi = 0.5\n",
        dir, "every = 1\ncolumns = [\"t\", \"phi\", \"L\", \"strain\"]\n");
    ASSERT_EQ(r.summary.status, "ok");
    EXPECT_EQ(r.json.at("gl_contexts_created").get<long>(), 0);
    EXPECT_EQ(r.json.at("observable_passes").get<long>(), 0);
    EXPECT_GT(r.json.at("force_evaluations").get<long>(), 0);
}

TEST(StressSkip, ContactColumnsCostOnePassPerRow) {
    const auto dir = test::scratch_dir("passes");
    const auto r =
        stress::run_text("[system]\nN = 64\nphi0 = 0.3\nseed = 4\n[[stage]]\nprotocol = \"relax\"\nduration = 10\n",
                         dir, "every = 1\ncolumns = [\"t\", \"p\"]\n");
    ASSERT_EQ(r.summary.status, "ok");
    EXPECT_EQ(r.json.at("observable_passes").get<long>(), 11);  // t = 0, 1, ..., 10
}

TEST(StressSkip, AdaptiveDiluteStageIsCheap) {
    const auto dir = test::scratch_dir("adaptive");
    // RSA at 0.2 (no contacts) relaxes, is compressed to 0.75 and relaxes there.
    const auto r = stress::run_text(
        "[system]\nN = 64\nphi0 = 0.2\nseed = 8\n[integrator]\nmethod = \"heun_adaptive\"\ndt = 0.02\ntolerance = "
        "1e-3\n"
        "[[stage]]\nprotocol = \"relax\"\nduration = 100\n"
        "[[stage]]\nprotocol = \"compress\"\nrate = 1e-2\nuntil_phi = 0.75\n"
        "[[stage]]\nprotocol = \"relax\"\nduration = 10\n",
        dir);
    ASSERT_EQ(r.summary.status, "ok");
    const auto& st = r.json.at("stages");
    ASSERT_EQ(st.size(), 3u);
    const double dilute = st[0].at("force_evaluations_per_time").get<double>();
    const double dense = st[2].at("force_evaluations_per_time").get<double>();
    std::printf("heun_adaptive: %g force evaluations per unit time dilute, %g dense (dt_mean %g and %g)\n", dilute,
                dense, st[0].at("dt_mean").get<double>(), st[2].at("dt_mean").get<double>());
    EXPECT_LT(dilute * 10, dense);
}

// The rows of a measurements.csv as numbers (header skipped).
std::vector<std::vector<double>> rows_of(const std::filesystem::path& path) {
    std::vector<std::vector<double>> out;
    std::istringstream in(test::slurp(path));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::istringstream cells(line);
        std::string cell;
        while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
        out.push_back(row);
    }
    return out;
}

TEST(StressSkip, StepAndEvaluationColumnsTrackTheIntegrator) {
    // Heun at dt = 0.02: two evaluations per step, so 100 per unit time, and dt constant;
    // the columns need no contact pass.
    const auto fixed = test::scratch_dir("columns_fixed");
    const auto f =
        stress::run_text("[system]\nN = 32\nphi0 = 0.3\nseed = 4\n[[stage]]\nprotocol = \"relax\"\nduration = 4\n",
                         fixed, "every = 1\ncolumns = [\"t\", \"dt\", \"evaluations\"]\n");
    ASSERT_EQ(f.summary.status, "ok");
    EXPECT_EQ(f.json.at("observable_passes").get<long>(), 0);
    const auto rows = rows_of(fixed / "measurements.csv");
    ASSERT_EQ(rows.size(), 5u);
    for (const auto& r : rows) {
        EXPECT_DOUBLE_EQ(r[1], 0.02);
        EXPECT_NEAR(r[2], 100.0 * r[0], 1e-9) << "t = " << r[0];
    }
    EXPECT_EQ(static_cast<long>(rows.back()[2]), f.json.at("force_evaluations").get<long>());

    // heun_adaptive: the dt column is the controller's step, large while dilute and
    // small once compressed; evaluations only grow.
    const auto adaptive = test::scratch_dir("columns_adaptive");
    const auto a = stress::run_text(
        "[system]\nN = 64\nphi0 = 0.2\nseed = 8\n[integrator]\nmethod = \"heun_adaptive\"\ndt = 0.02\ntolerance = "
        "1e-3\n"
        "[[stage]]\nprotocol = \"relax\"\nduration = 50\n"
        "[[stage]]\nprotocol = \"compress\"\nrate = 1e-2\nuntil_phi = 0.75\n",
        adaptive, "every = 5\ncolumns = [\"phi\", \"dt\", \"evaluations\"]\n");
    ASSERT_EQ(a.summary.status, "ok");
    const auto ar = rows_of(adaptive / "measurements.csv");
    ASSERT_GT(ar.size(), 12u);
    EXPECT_GT(ar[9][1], 0.2);      // t = 45, dilute
    EXPECT_LT(ar.back()[1], 0.1);  // phi = 0.75
    EXPECT_NEAR(ar.back()[0], 0.75, 1e-9);
    for (std::size_t k = 1; k < ar.size(); ++k) EXPECT_GE(ar[k][2], ar[k - 1][2]);
}

}  // namespace
}  // namespace staples
