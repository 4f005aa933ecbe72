// Golden images: the hand-made scene at 256x256 in every colour mode, compared with the
// reviewed PNGs in golden/ within what llvmpipe's rounding on another CPU allows.
#include "image_compare.hpp"
#include "staple_fixture.hpp"

#include "gl_context.hpp"
#include "png_writer.hpp"
#include "scene_renderer.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace staples::render {
namespace {

struct GoldenCase {
    const char* name;
    ColorMode color;
    bool contact_network;
    bool overlay;
};

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesReviewedImage) {
    const GoldenCase& golden = GetParam();
    SceneStyle style;
    style.color = golden.color;
    style.contact_network = golden.contact_network;
    style.overlay = golden.overlay;
    auto context = make_gl_context("osmesa");
    SceneRenderer renderer(*context, 256, 256, style);
    const RgbaImage image = renderer.render(testing::golden_scene());
    const std::filesystem::path file =
        std::filesystem::path(testing::golden_directory()) / (std::string(golden.name) + ".png");
    if (testing::updating_goldens()) {
        write_png(file, image);
        GTEST_SKIP() << "rewrote " << file;
    }
    const RgbaImage reference = read_png(file);
    const testing::ImageDifference difference = testing::compare_images(image, reference);
    EXPECT_LT(difference.mean_abs, 1.0) << file;
    EXPECT_LT(difference.fraction_different, 0.005) << file;
    if (HasFailure()) ADD_FAILURE() << "rendered image kept as " << testing::keep_actual_image(golden.name, image);
}

// A failed comparison keeps its image in the scratch directory: the working directory
// (the source tree when run from there) stays as it was.
TEST(GoldenFailure, KeepsTheActualImageUnderTheScratchDirectory) {
    const std::filesystem::path here = std::filesystem::current_path();
    const std::filesystem::path cwd = std::filesystem::path(STAPLES_TEST_TMP) / "golden_failure_cwd";
    std::filesystem::remove_all(cwd);
    std::filesystem::create_directories(cwd);
    std::filesystem::current_path(cwd);
    RgbaImage image;
    image.width = image.height = 2;
    image.pixels.assign(16, 200);
    const std::filesystem::path kept = testing::keep_actual_image("probe", image);
    std::filesystem::current_path(here);
    EXPECT_TRUE(std::filesystem::is_empty(cwd));
    EXPECT_TRUE(std::filesystem::exists(kept));
    EXPECT_EQ(kept.parent_path().parent_path(), std::filesystem::path(STAPLES_TEST_TMP));
}

INSTANTIATE_TEST_SUITE_P(ColorModes, Golden,
                         ::testing::Values(GoldenCase{"distinct", ColorMode::distinct, false, false},
                                           GoldenCase{"orientation", ColorMode::orientation, false, false},
                                           GoldenCase{"contacts_network", ColorMode::contacts, true, false},
                                           GoldenCase{"omega_overlay", ColorMode::omega, false, true},
                                           GoldenCase{"energy", ColorMode::energy, false, false},
                                           GoldenCase{"contacts_overlay", ColorMode::contacts, false, true}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace staples::render
