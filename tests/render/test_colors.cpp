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
    for (int k = 0; k < 10; ++k)
        EXPECT_LT(luminance(sequential_color(k / 10.0)), luminance(sequential_color((k + 1) / 10.0)));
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

// A dense packing (z from 6 to 11): under the fixed 1..8+ map 8..11 would share one
// colour; the scale spans the range present, so every value has its own.
TEST(ColorStaples, ContactScaleSpansTheContactNumbersPresent) {
    Snapshot snapshot;
    snapshot.L = 40.0;
    for (int z = 6; z <= 11; ++z) testing::add_staple(snapshot, -15.0 + 5.0 * (z - 6), 0.0, 0.0, 0.0, z);
    testing::add_staple(snapshot, 0.0, 12.0, 0.0, 0.0, 0);  // a rattler
    const StapleColors colors = color_staples(snapshot, ColorMode::contacts, std::nullopt);
    ASSERT_TRUE(colors.contact_range.has_value());
    EXPECT_EQ((*colors.contact_range)[0], 6);
    EXPECT_EQ((*colors.contact_range)[1], 11);
    for (int a = 0; a < 6; ++a)
        for (int b = a + 1; b < 6; ++b)
            EXPECT_GT(distance(colors.fill[a], colors.fill[b]), 0.05) << "z = " << 6 + a << " and " << 6 + b;
    // The ends of the range are the ends of the map: blue for the fewest, red for the most.
    EXPECT_EQ(distance(colors.fill[0], contact_number_color(2, 2, 8)), 0.0);  // even z, start of the map
    EXPECT_EQ(distance(colors.fill[5], contact_number_color(7, 1, 7)), 0.0);  // odd z, end of the map
    EXPECT_EQ(distance(colors.fill[6], contact_number_color(0)), 0.0);        // 0 stays grey

    // A fixed range holds across frames: z = 6 keeps its colour when 11 is absent.
    const StapleColors fixed = color_staples(snapshot, ColorMode::contacts, std::array<double, 2>{4.0, 12.0});
    EXPECT_EQ((*fixed.contact_range)[0], 4);
    EXPECT_EQ((*fixed.contact_range)[1], 12);
    EXPECT_EQ(distance(fixed.fill[0], contact_number_color(6, 4, 12)), 0.0);
}

}  // namespace
}  // namespace staples::render
