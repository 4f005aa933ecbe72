// OSMesa and EGL in one process give the same frames (GL goes through each context's
// own loaded function pointers).
#include "image_compare.hpp"
#include "staple_fixture.hpp"

#include "gl_context.hpp"
#include "scene_renderer.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace staples::render {
namespace {

TEST(Backends, OsmesaAndEglDrawTheSameImage) {
    std::unique_ptr<GlContext> egl;
    try {
        egl = make_gl_context("egl");
    } catch (const std::runtime_error& error) {
        GTEST_SKIP() << "no EGL surfaceless here: " << error.what();
    }
    auto osmesa = make_gl_context("osmesa");
    SceneStyle style;
    style.color = ColorMode::omega;
    style.contact_network = true;
    SceneRenderer on_osmesa(*osmesa, 256, 256, style);
    SceneRenderer on_egl(*egl, 256, 256, style);
    const Snapshot snapshot = testing::golden_scene();
    // Interleaved, so each draw must make its own context current again.
    const RgbaImage first_osmesa = on_osmesa.render(snapshot);
    const RgbaImage first_egl = on_egl.render(snapshot);
    const RgbaImage second_osmesa = on_osmesa.render(snapshot);
    const testing::ImageDifference difference = testing::compare_images(first_osmesa, first_egl);
    EXPECT_LT(difference.mean_abs, 0.5);
    EXPECT_LT(difference.fraction_different, 0.001);
    EXPECT_EQ(testing::compare_images(first_osmesa, second_osmesa).max_abs, 0);
    EXPECT_FALSE(on_egl.gl_renderer().empty());
}

TEST(Backends, AutoPicksOne) {
    auto context = make_gl_context("auto");
    EXPECT_TRUE(context->backend() == "egl" || context->backend() == "osmesa");
    EXPECT_THROW(make_gl_context("vulkan"), std::runtime_error);
}

}  // namespace
}  // namespace staples::render
