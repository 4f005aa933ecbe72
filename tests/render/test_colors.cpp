// Colour maps: in gamut, deterministic, and telling staples apart.
#include "color.hpp"
#include "staple_coloring.hpp"
#include "staple_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace staples::render {
namespace {

double distance(const Rgba& a, const Rgba& b) {
    return std::sqrt((a.r - b.r) * (a.r - b.r) + (a.g - b.g) * (a.g - b.g) + (a.b - b.b) * (a.b - b.b));
}

TEST(DistinctColor, NeighbouringIndicesDiffer) {
    for (int i = 0; i < 200; ++i) {
        EXPECT_GT(distance(distinct_color(i), distinct_color(i + 1)), 0.1) << i;
        EXPECT_EQ(distance(distinct_color(i), distinct_color(i)), 0.0);
    }
}

TEST(CyclicColor, WrapsAround) {
    EXPECT_LT(distance(cyclic_color(0.0), cyclic_color(1.0)), 1e-6);
    EXPECT_LT(distance(cyclic_color(0.25), cyclic_color(-0.75)), 1e-6);
    EXPECT_GT(distance(cyclic_color(0.0), cyclic_color(0.5)), 0.2);
}

TEST(SequentialColor, GetsLighter) {
    auto luminance = [](const Rgba& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; };
    for (int k = 0; k < 10; ++k) EXPECT_LT(luminance(sequential_color(k / 10.0)), luminance(sequential_color((k + 1) / 10.0)));
}

TEST(DivergingColor, IsNeutralInTheMiddle) {
    const Rgba middle = diverging_color(0.5);
    EXPECT_NEAR(middle.r, middle.b, 0.02);
    EXPECT_GT(diverging_color(0.0).b, diverging_color(0.0).r);
    EXPECT_GT(diverging_color(1.0).r, diverging_color(1.0).b);
}

TEST(ColorStaples, OmegaScaleIsSymmetricAndGreyWithoutData) {
    Snapshot snapshot = testing::golden_scene();
    const StapleColors colors = color_staples(snapshot, ColorMode::omega, std::nullopt);
    ASSERT_TRUE(colors.scale.has_value());
    EXPECT_DOUBLE_EQ(colors.scale->lower, -1.0);
    EXPECT_DOUBLE_EQ(colors.scale->upper, 1.0);
    snapshot.angular_velocity.clear();
    const StapleColors grey = color_staples(snapshot, ColorMode::omega, std::nullopt);
    EXPECT_EQ(distance(grey.fill[0], unknown_value_color()), 0.0);
}

TEST(ColorStaples, ContactNumbersBeyondTheMapShareItsLastColour) {
    EXPECT_EQ(distance(contact_number_color(8), contact_number_color(12)), 0.0);
    for (int z = 0; z < max_distinct_contact_number; ++z)
        EXPECT_GT(distance(contact_number_color(z), contact_number_color(z + 1)), 0.08) << z;
}

}  // namespace
}  // namespace staples::render
