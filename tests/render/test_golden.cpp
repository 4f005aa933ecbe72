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
    if (HasFailure()) write_png(std::string(golden.name) + "_actual.png", image);
}

INSTANTIATE_TEST_SUITE_P(
    ColorModes, Golden,
    ::testing::Values(GoldenCase{"distinct", ColorMode::distinct, false, false},
                      GoldenCase{"orientation", ColorMode::orientation, false, false},
                      GoldenCase{"contacts_network", ColorMode::contacts, true, false},
                      GoldenCase{"omega_overlay", ColorMode::omega, false, true},
                      GoldenCase{"energy", ColorMode::energy, false, false},
                      GoldenCase{"contacts_overlay", ColorMode::contacts, false, true}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace staples::render
