// Skip what a scene does not need (issue 6): no GL context without [render], no
// observable pass when the columns need no contacts, and heun_adaptive spends far fewer
// force evaluations per unit time on a dilute stage than on a dense one.
#include "stress_helpers.hpp"

namespace staples {
namespace {

TEST(StressSkip, NoRenderNoContextNoContactsNoPasses) {
    const auto dir = test::scratch_dir("skip");
    const auto r = stress::run_text(
        "[system]\nN = 64\nphi0 = 0.3\nseed = 4\n[[stage]]\nprotocol = \"compress\"\nrate = 1e-2\nuntil_phi = 0.5\n", dir,
        "every = 1\ncolumns = [\"t\", \"phi\", \"L\", \"strain\"]\n");
    ASSERT_EQ(r.summary.status, "ok");
    EXPECT_EQ(r.json.at("gl_contexts_created").get<long>(), 0);
    EXPECT_EQ(r.json.at("observable_passes").get<long>(), 0);
    EXPECT_GT(r.json.at("force_evaluations").get<long>(), 0);
}

TEST(StressSkip, ContactColumnsCostOnePassPerRow) {
    const auto dir = test::scratch_dir("passes");
    const auto r = stress::run_text(
        "[system]\nN = 64\nphi0 = 0.3\nseed = 4\n[[stage]]\nprotocol = \"relax\"\nduration = 10\n", dir,
        "every = 1\ncolumns = [\"t\", \"p\"]\n");
    ASSERT_EQ(r.summary.status, "ok");
    EXPECT_EQ(r.json.at("observable_passes").get<long>(), 11);  // t = 0, 1, ..., 10
}

TEST(StressSkip, AdaptiveDiluteStageIsCheap) {
    const auto dir = test::scratch_dir("adaptive");
    // RSA at 0.2 (no contacts) relaxes, is compressed to 0.75 and relaxes there.
    const auto r = stress::run_text(
        "[system]\nN = 64\nphi0 = 0.2\nseed = 8\n[integrator]\nmethod = \"heun_adaptive\"\ndt = 0.02\ntolerance = 1e-3\n"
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

}  // namespace
}  // namespace staples
