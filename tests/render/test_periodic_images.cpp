// Periodic and Lees-Edwards images: where the image offsets are, and that the renderer
// puts a staple straddling the top-right corner's pieces at the right shifted places.
#include "image_compare.hpp"
#include "staple_fixture.hpp"

#include "color.hpp"
#include "gl_context.hpp"
#include "periodic_images.hpp"
#include "scene_renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace staples::render {
namespace {

bool contains(const std::vector<Eigen::Vector2d>& offsets, double x, double y) {
    return std::any_of(offsets.begin(), offsets.end(), [&](const Eigen::Vector2d& o) {
        return std::abs(o.x() - x) < 1e-9 && std::abs(o.y() - y) < 1e-9;
    });
}

TEST(LeesEdwardsShift, IsFloorModOfStrainTimesSide) {
    EXPECT_DOUBLE_EQ(lees_edwards_shift(20.0, 0.3), 6.0);
    EXPECT_NEAR(lees_edwards_shift(20.0, 1.3), 6.0, 1e-12);
    EXPECT_NEAR(lees_edwards_shift(20.0, -0.3), 14.0, 1e-12);
    EXPECT_DOUBLE_EQ(lees_edwards_shift(20.0, 0.0), 0.0);
}

TEST(PeriodicImageOffsets, InteriorObjectHasOnlyItself) {
    const PlaneRect visible{-10.5, -10.5, 10.5, 10.5};
    const auto offsets = periodic_image_offsets({-1, -1, 1, 1}, visible, 20.0, 0.3);
    ASSERT_EQ(offsets.size(), 1u);
    EXPECT_TRUE(contains(offsets, 0.0, 0.0));
}

TEST(PeriodicImageOffsets, CornerObjectUnderShearGetsShiftedImages) {
    // An object over the top-right corner; the box below is shifted by -S = -6 along x.
    const PlaneRect visible{-10.0, -10.0, 10.0, 10.0};
    const auto offsets = periodic_image_offsets({8, 8, 11, 11}, visible, 20.0, 0.3);
    EXPECT_TRUE(contains(offsets, 0.0, 0.0));
    EXPECT_TRUE(contains(offsets, -20.0, 0.0));
    EXPECT_TRUE(contains(offsets, -6.0, -20.0));
    EXPECT_FALSE(contains(offsets, -20.0, -20.0));  // the unsheared corner image
    EXPECT_EQ(offsets.size(), 3u);
}

// One staple with its spine above the top edge and its right barb beyond the right edge.
Snapshot corner_staple(double strain) {
    Snapshot s;
    s.L = 20.0;
    s.strain = strain;
    testing::add_staple(s, 9.0, 9.0, 0.0);
    return s;
}

class CornerStaple : public ::testing::TestWithParam<double> {};

TEST_P(CornerStaple, ImagePiecesAppearAtLeesEdwardsOffsets) {
    const double strain = GetParam();
    const Snapshot snapshot = corner_staple(strain);
    SceneStyle style;
    style.overlay = false;
    auto context = make_gl_context("osmesa");
    SceneRenderer renderer(*context, 400, 400, style);
    const RgbaImage image = renderer.render(snapshot);
    const ViewTransform view = make_view_transform(snapshot.L, 400, 400, std::nullopt);
    const auto fill = testing::as_bytes(distinct_color(0));
    const auto white = std::array<int, 3>{255, 255, 255};
    const double spine_y = 9.0 + testing::spine_offset(4.0, 1.0);  // 10.14, above the top edge
    const double shift = lees_edwards_shift(snapshot.L, strain);

    // The original, inside the box: left barb at x = 6.
    EXPECT_TRUE(testing::near(testing::pixel_at(image, view, 6.0, 8.0), fill));
    // Right barb (x = 12) comes back on the left at x = -8, same height.
    EXPECT_TRUE(testing::near(testing::pixel_at(image, view, -8.0, 8.0), fill));
    // The spine above the top comes back below the bottom, shifted by -S along x
    // (wrapped into view): its middle at 9 - S.
    double image_x = 9.0 - shift;
    if (image_x < -10.0) image_x += snapshot.L;
    EXPECT_TRUE(testing::near(testing::pixel_at(image, view, image_x, spine_y - snapshot.L), fill))
        << "strain " << strain << ": expected the spine's image at x = " << image_x;
    // Where it would be without the shift (or with the opposite sign) there is nothing.
    if (std::abs(shift) > 2.0) {
        EXPECT_TRUE(testing::near(testing::pixel_at(image, view, 9.0, spine_y - snapshot.L), white));
        double wrong_x = 9.0 + shift;
        while (wrong_x > 10.0) wrong_x -= snapshot.L;
        if (std::abs(wrong_x - image_x) > 3.0) {
            EXPECT_TRUE(testing::near(testing::pixel_at(image, view, wrong_x, spine_y - snapshot.L), white));
        }
    }
}

TEST(CornerStaple, WithoutImagesNothingWraps) {
    const Snapshot snapshot = corner_staple(0.3);
    SceneStyle style;
    style.overlay = false;
    style.periodic_images = false;
    auto context = make_gl_context("osmesa");
    SceneRenderer renderer(*context, 400, 400, style);
    const RgbaImage image = renderer.render(snapshot);
    const ViewTransform view = make_view_transform(snapshot.L, 400, 400, std::nullopt);
    EXPECT_TRUE(testing::near(testing::pixel_at(image, view, -8.0, 8.0), {255, 255, 255}));
    EXPECT_TRUE(testing::near(testing::pixel_at(image, view, 6.0, 8.0), testing::as_bytes(distinct_color(0))));
}

INSTANTIATE_TEST_SUITE_P(Strains, CornerStaple, ::testing::Values(0.3, -0.3, 1.3, 0.75));

TEST(ViewWindow, ShowsTheChosenRegion) {
    Snapshot snapshot = corner_staple(0.0);
    SceneStyle style;
    style.overlay = false;
    style.window = ViewWindow{6.0, 8.0, 4.0};  // 4 units wide around the left barb
    auto context = make_gl_context("osmesa");
    SceneRenderer renderer(*context, 200, 100, style);
    const RgbaImage image = renderer.render(snapshot);
    const ViewTransform view = make_view_transform(snapshot.L, 200, 100, style.window);
    EXPECT_DOUBLE_EQ(view.pixels_per_unit, 50.0);
    EXPECT_TRUE(testing::near(testing::pixel_at(image, view, 6.0, 8.0), testing::as_bytes(distinct_color(0))));
    EXPECT_TRUE(testing::near(testing::pixel_at(image, view, 7.2, 8.0), {255, 255, 255}));
}

}  // namespace
}  // namespace staples::render
