// The exports of every shape (trajectory_export.hpp): the outline of a composite's rods
// against the closed-form area of an L and the engine's independent slice integration of
// the union (shape.hpp's area_moments), holes and pieces, and the GSD types and type
// shapes of disks, rods and composites. (tests/python/test_shapes.py reads the files
// with the gsd package and OVITO.)
#include "error.hpp"
#include "shape.hpp"
#include "trajectory_export.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

namespace staples {
namespace {

constexpr double pi = std::numbers::pi;

double ring_area(const std::vector<Eigen::Vector2d>& v) {
    double a = 0.0;
    for (std::size_t k = 0; k < v.size(); ++k) a += cross2(v[k], v[(k + 1) % v.size()]);
    return 0.5 * a;
}

// A cap drawn as 16 chords loses r^2 (pi/2 - 8 sin(pi/16))... per half circle: 0.0025.
constexpr double chord_loss = 0.125 * (pi - 16.0 * std::sin(pi / 16.0));

TEST(RodsOutline, LShapeHasTheClosedFormArea) {
    // Two capsules (3 + pi/4 each) sharing an end, less their common part: the square
    // [0, 1/2]^2 and three quarter disks of radius 1/2.
    const StapleShape L = make_composite_shape({{0, 0, 3, 0}, {0, 0, 0, 3}}, DragModel::thin_rod);
    const auto rings = rods_outline(L);
    ASSERT_EQ(rings.size(), 1u);
    const double want = 5.75 + 5.0 * pi / 16.0;
    const double got = ring_area(rings[0]);
    EXPECT_LT(got, want);
    EXPECT_GT(got, want - 3.0 * chord_loss);  // two caps and a quarter arc, as chords
    EXPECT_GT(rings[0].size(), 30u);
}

TEST(RodsOutline, AreaEqualsTheSliceIntegralOfTheUnion) {
    const std::vector<std::vector<std::array<double, 4>>> bodies{
        {{-2, 0, 2, 0}, {0, 0, 0, -3}},                   // a T
        {{-2, 1, 0, 0}, {0, 0, 2, 0}, {2, 0, 3, -2}},     // a zigzag of three
        {{-2, 0, 2, 0}, {-2, 0, -2, -4}, {2, 0, 2, -4}},  // the staple's three rods
        {{0, 0, 4, 0}, {1, -1, 3, 1}},                    // two crossing rods
    };
    for (const auto& rods : bodies) {
        const StapleShape s = make_composite_shape(rods, DragModel::thin_rod);
        const auto rings = rods_outline(s);
        ASSERT_EQ(rings.size(), 1u);
        const double numeric = area_moments(rods, true).area;
        const double got = ring_area(rings[0]);
        EXPECT_LT(got, numeric + 1e-4);
        EXPECT_GT(got, numeric - 2.0 * s.rods * chord_loss) << got << " vs " << numeric;
    }
}

TEST(RodsOutline, HolesAndPiecesAreSeparateRings) {
    // A triangle of rods encloses a hole; two rods far apart are two pieces.
    const std::vector<std::array<double, 4>> triangle{{0, 0, 6, 0}, {6, 0, 3, 5}, {3, 5, 0, 0}};
    const auto rings = rods_outline(make_composite_shape(triangle, DragModel::thin_rod));
    ASSERT_EQ(rings.size(), 2u);
    EXPECT_GT(ring_area(rings[0]), 0.0);
    EXPECT_LT(ring_area(rings[1]), 0.0);  // the hole, clockwise
    const double numeric = area_moments(triangle, true).area;
    EXPECT_NEAR(ring_area(rings[0]) + ring_area(rings[1]), numeric, 6.0 * chord_loss);
    const auto apart = rods_outline(make_composite_shape({{0, 0, 2, 0}, {0, 3, 2, 3}}, DragModel::thin_rod));
    ASSERT_EQ(apart.size(), 2u);
    for (const auto& r : apart) EXPECT_NEAR(ring_area(r), 2.0 + pi / 4 - 2.0 * chord_loss, 1e-9);  // two caps as chords
    // Neither is a simple polygon: the GSD type shape is then a Mesh of the rods.
    State st;
    st.shape = make_composite_shape(triangle, DragModel::thin_rod);
    st.L = 20;
    st.position = {Eigen::Vector2d(0, 0)};
    st.theta = {0.0};
    const auto j = nlohmann::json::parse(gsd_types(st).shapes.at(0));
    EXPECT_EQ(j["type"], "Mesh");
    EXPECT_EQ(j["indices"].size(), 3u * 34u);  // 34 outline points per rod, a fan each
    for (const auto& v : j["vertices"]) EXPECT_EQ(v[2], 0.0);
}

State two_particles(StapleShape shape) {
    State s;
    s.shape = std::move(shape);
    s.L = 20;
    s.position = {Eigen::Vector2d(0, 0), Eigen::Vector2d(5, 0), Eigen::Vector2d(-5, 0)};
    s.theta = {0.0, 1.0, 2.0};
    return s;
}

TEST(GsdTypes, DisksAreOneSphereTypePerDiameter) {
    State s = two_particles(make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::thin_rod));
    s.shape.particle_D = {1.4, 1.0, 1.4};
    const GsdTypes t = gsd_types(s);
    EXPECT_EQ(t.names, (std::vector<std::string>{"disk_1", "disk_1.4"}));
    EXPECT_EQ(t.typeid_, (std::vector<std::uint32_t>{1, 0, 1}));
    EXPECT_TRUE(t.diameter);
    ASSERT_EQ(t.shapes.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
        const auto j = nlohmann::json::parse(t.shapes[k]);
        EXPECT_EQ(j["type"], "Sphere");
        EXPECT_EQ(j["diameter"].get<double>(), k ? 1.4 : 1.0);
    }
}

TEST(GsdTypes, RodsAreRoundedSegmentsPerSize) {
    const GsdTypes mono = gsd_types(two_particles(make_rod_shape(3.0, DragModel::area)));
    EXPECT_EQ(mono.names, std::vector<std::string>{"rod"});
    EXPECT_FALSE(mono.diameter);
    auto j = nlohmann::json::parse(mono.shapes.at(0));
    EXPECT_EQ(j["type"], "Polygon");
    EXPECT_EQ(j["rounding_radius"].get<double>(), 0.5);
    EXPECT_EQ(j["vertices"], nlohmann::json::parse("[[-1.5, 0], [1.5, 0], [0, 0]]"));
    State s = two_particles(make_rod_shape(3.0, DragModel::thin_rod, {1.0, 2.0}, {0.5, 0.5}));
    s.shape.particle_D = {2.0, 2.0, 1.0};
    const GsdTypes t = gsd_types(s);
    EXPECT_EQ(t.names, (std::vector<std::string>{"rod_1", "rod_2"}));
    EXPECT_EQ(t.typeid_, (std::vector<std::uint32_t>{1, 1, 0}));
    j = nlohmann::json::parse(t.shapes.at(1));  // a rod of diameter 2: axis 6, radius 1
    EXPECT_EQ(j["rounding_radius"].get<double>(), 1.0);
    EXPECT_EQ(j["vertices"], nlohmann::json::parse("[[-3, 0], [3, 0], [0, 0]]"));
}

TEST(GsdTypes, StapleKeepsItsOutline) {
    const GsdTypes t = gsd_types(two_particles(StapleShape::make(4.0, DragModel::thin_rod)));
    EXPECT_EQ(t.names, std::vector<std::string>{"staple"});
    const auto j = nlohmann::json::parse(t.shapes.at(0));
    EXPECT_EQ(j["type"], "Polygon");
    EXPECT_EQ(j["vertices"].size(), staple_outline(StapleShape::make(4.0, DragModel::thin_rod)).size());
}

TEST(GsdFile, FramesWithOtherSizesAreRefused) {
    State a = two_particles(make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::thin_rod));
    a.shape.particle_D = {1.4, 1.0, 1.4};
    State b = a;
    b.shape.particle_D = {1.0, 1.0, 1.4};
    EXPECT_NO_THROW(gsd_file({a, a}));
    EXPECT_THROW(gsd_file({a, b}), InputError);
}

}  // namespace
}  // namespace staples
