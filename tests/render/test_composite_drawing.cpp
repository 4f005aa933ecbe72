// A composite of more rods than a capsule instance holds (an E of five rods) is drawn as
// one body: fill wherever a point is nearer than the fill radius to some axis, the dark
// edge only along the outline, and no seam where one rod's edge band runs across another
// rod (as drawing rod by rod, or three rods at a time, would leave).
#include "gl_context.hpp"
#include "scene_renderer.hpp"
#include "staples/snapshot.hpp"
#include "view_transform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace staples::render {
namespace {

using Eigen::Vector2d;

int luma(const std::uint8_t* p) { return (299 * p[0] + 587 * p[1] + 114 * p[2]) / 1000; }
int difference(const std::uint8_t* a, const std::uint8_t* b) {
    return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

TEST(CompositeDrawing, FiveRodBodyHasOneOutlineAndNoSeams) {
    Snapshot s;
    s.N = 1;
    s.L = 10.0;
    s.A = 2.0;
    s.position = {Vector2d(0.0, 0.0)};
    s.theta = {0.0};
    // A spine of two rods at x = -1 and three prongs to x = 1.
    BodyRods body;
    const double rods[5][4] = {{-1, -2, -1, 0}, {-1, 0, -1, 2}, {-1, 2, 1, 2}, {-1, 0, 1, 0}, {-1, -2, 1, -2}};
    for (const auto& r : rods)
        body.axis[static_cast<std::size_t>(body.count++)] = {Vector2d(r[0], r[1]), Vector2d(r[2], r[3])};
    s.rods = {body};
    SceneStyle style;
    style.overlay = false;
    style.periodic_images = false;
    auto context = make_gl_context("osmesa");
    const int size = 400;
    SceneRenderer renderer(*context, size, size, style);
    const RgbaImage image = renderer.render(s);
    const ViewTransform view = make_view_transform(s.L, size, size, std::nullopt);
    ASSERT_GT(view.pixels_per_unit, 30.0);  // the edge band (0.42 to 0.5 from an axis) is 3 pixels
    auto at = [&](double x, double y) {
        return image.at(static_cast<int>(view.pixel_x(x)), static_cast<int>(view.pixel_y(y)));
    };
    const std::uint8_t* fill = at(0.0, 2.0);  // on the top prong's axis
    const std::uint8_t* background = at(3.5, 3.5);
    ASSERT_GT(difference(fill, background), 30);
    // On the spine's axis, 0.46 from a prong's axis (inside that prong's edge band): fill.
    for (double y : {0.46, -0.46, 2.0 - 0.46, -2.0 + 0.46, 1.0, -1.0})
        EXPECT_LE(difference(at(-1.0, y), fill), 3) << "y = " << y;
    // Where the prongs meet the spine, inside the corner: fill.
    EXPECT_LE(difference(at(-0.6, 0.2), fill), 3);
    // The outline, 0.46 from the outer axes: the same hue, darker.
    for (const Vector2d& p : {Vector2d(0.0, 2.46), Vector2d(0.0, -2.46), Vector2d(-1.46, 1.0), Vector2d(1.46, 0.0),
                              Vector2d(0.0, 0.46), Vector2d(0.0, 1.54)}) {
        const std::uint8_t* edge = at(p.x(), p.y());
        EXPECT_LT(luma(edge), luma(fill) - 30) << p.transpose();
        EXPECT_GT(difference(edge, background), 30) << p.transpose();
    }
    // Between the prongs, outside every capsule: background.
    EXPECT_LE(difference(at(0.3, 1.0), background), 3);
    EXPECT_LE(difference(at(0.3, -1.0), background), 3);
}

}  // namespace
}  // namespace staples::render
