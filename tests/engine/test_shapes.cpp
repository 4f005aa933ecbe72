// Shapes other than the staple (docs/physics.md, "Other shapes"): the body constants
// against closed forms and independent integrations, forces and torques against finite
// differences of the energy for every shape, the disk contact against its closed form,
// a composite given the staple's rods against the staple, and state files per shape.
#include "checkpoint.hpp"
#include "error.hpp"
#include "forces.hpp"
#include "helpers.hpp"
#include "io.hpp"
#include "placement.hpp"
#include "shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace staples {
namespace {

using test::pi;

std::vector<std::array<double, 4>> staple_rods(double A) {
    const double h = (A + 2) / 2;
    return {{-A / 2, 0, A / 2, 0}, {-h, 0, -h, -A}, {h, 0, h, -A}};
}

// ---- constants --------------------------------------------------------------------

TEST(ShapeConstants, CompositeOfTheStapleRodsIsTheStapleUnderAreaDrag) {
    for (double A : {4.0, 2.5, 7.0}) {
        const StapleShape st = StapleShape::make(A, DragModel::area);
        const StapleShape c = make_composite_shape(staple_rods(A), DragModel::area);
        EXPECT_EQ(c.delta, 0.0);
        EXPECT_NEAR(c.area, st.area, 1e-12 * st.area);
        EXPECT_NEAR(c.moment, st.moment, 1e-12 * st.moment);
        EXPECT_NEAR(c.anisotropy, st.anisotropy, 1e-12);
        EXPECT_NEAR(c.centre.y(), -st.offset, 1e-12);  // r_i lies c = A/3 below the spine
        EXPECT_NEAR(c.min_box, st.min_box, 1e-12);
        EXPECT_NEAR(c.reach, st.reach, 1e-12);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR((c.body_from[k] - st.body_from[k]).norm(), 0.0, 1e-12) << k;
            EXPECT_NEAR((c.body_to[k] - st.body_to[k]).norm(), 0.0, 1e-12) << k;
        }
    }
    // The table of docs/physics.md (A = 4, area): I = 8.88937, C = 0.505948.
    const StapleShape c = make_composite_shape(staple_rods(4.0), DragModel::area);
    EXPECT_NEAR(c.moment, 8.88937, 5e-6);
    EXPECT_NEAR(c.anisotropy, 0.505948, 5e-7);
}

TEST(ShapeConstants, RodClosedForms) {
    const double A = 3.0, R = 0.5;
    const StapleShape t = make_rod_shape(A, DragModel::thin_rod);
    EXPECT_EQ(t.rods, 1);
    EXPECT_DOUBLE_EQ(t.area, A + pi / 4);
    EXPECT_DOUBLE_EQ(t.moment, A * A / 12);  // a uniform line about its middle
    EXPECT_DOUBLE_EQ(t.anisotropy, 1.0);     // all of the line's moment lies along x
    const StapleShape a = make_rod_shape(A, DragModel::area);
    // Rectangle A x 1 plus a disk of radius 1/2 split at the ends, about the centre.
    const double rect_xx = A * A * A / 12, rect_yy = A / 12;
    const double disk = pi * R * R;
    const double cap_yy = pi * R * R * R * R / 4;
    // The two half disks: x moment of a half disk about its flat side is pi R^4/8, its
    // centroid 4R/(3 pi) from the side; moved to the cap's x = A/2 + 4R/(3pi) offset.
    const double ybar = 4 * R / (3 * pi);
    const double half_xx_own = pi * R * R * R * R / 8 - (disk / 2) * ybar * ybar;
    const double cap_xx = 2 * (half_xx_own + (disk / 2) * (A / 2 + ybar) * (A / 2 + ybar));
    const double Mxx = rect_xx + cap_xx, Myy = rect_yy + cap_yy;
    EXPECT_NEAR(a.area, A + disk, 1e-14);
    EXPECT_NEAR(a.moment, (Mxx + Myy) / (A + disk), 1e-13);
    EXPECT_NEAR(a.anisotropy, (Mxx - Myy) / (Mxx + Myy), 1e-13);
    EXPECT_NEAR(a.isolated_rotation_ratio(), 0.5 * std::sqrt(1 - a.anisotropy * a.anisotropy), 1e-15);
}

TEST(ShapeConstants, NumericUnionMatchesTheClosedFormsWhenRodsDoNotOverlap) {
    const auto rods = staple_rods(4.0);
    const AreaMoments exact = area_moments(rods, false), numeric = area_moments(rods, true);
    EXPECT_NEAR(numeric.area, exact.area, 1e-7 * exact.area);
    EXPECT_NEAR((numeric.first - exact.first).norm(), 0.0, 1e-7 * exact.area);
    EXPECT_NEAR((numeric.second - exact.second).norm(), 0.0, 1e-7 * exact.second.norm());
}

// An L of two rods sharing a corner (their caps overlap): the union's area and second
// moments by counting the cells of a fine grid, an independent integration.
TEST(ShapeConstants, OverlappingLAgainstAGridCount) {
    const std::vector<std::array<double, 4>> L = {{0, 0, 3, 0}, {0, 0, 0, 2}};
    const StapleShape s = make_composite_shape(L, DragModel::area);
    const int n = 2400;
    const double lo = -0.5, hi = 3.5, h = (hi - lo) / n;
    double area = 0, mx = 0, my = 0, mxx = 0, myy = 0, mxy = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const Eigen::Vector2d p(lo + (i + 0.5) * h, lo + (j + 0.5) * h);
            bool in = false;
            for (const auto& r : L)
                in = in || segment_distance(p, p, Eigen::Vector2d(r[0], r[1]), Eigen::Vector2d(r[2], r[3])) <= 0.5;
            if (!in) continue;
            area += h * h;
            mx += p.x() * h * h;
            my += p.y() * h * h;
            mxx += p.x() * p.x() * h * h;
            myy += p.y() * p.y() * h * h;
            mxy += p.x() * p.y() * h * h;
        }
    const Eigen::Vector2d c(mx / area, my / area);
    Eigen::Matrix2d M;
    M << mxx - area * c.x() * c.x(), mxy - area * c.x() * c.y(), mxy - area * c.x() * c.y(), myy - area * c.y() * c.y();
    const double rel = 2e-3;
    EXPECT_NEAR(s.area, area, rel * area);
    // Union area: two rods minus the shared disk and the corner square's overlap.
    EXPECT_LT(s.area, 2 * (0.5 * 0.5 * pi) + 3 + 2);
    EXPECT_NEAR((s.centre - c).norm(), 0.0, rel);
    EXPECT_NEAR(s.moment, M.trace() / area, rel * s.moment);
    const double C = std::sqrt(std::pow(M(0, 0) - M(1, 1), 2) + 4 * M(0, 1) * M(0, 1)) / M.trace();
    EXPECT_NEAR(s.anisotropy, C, rel);
    // The body frame is the principal frame: the turned second moment is diagonal.
    EXPECT_NEAR(s.delta, 0.5 * std::atan2(2 * M(0, 1), M(0, 0) - M(1, 1)), 1e-3);
}

TEST(ShapeConstants, CompositeThinRodAgainstSampledAxes) {
    // An L of unequal arms under thin_rod: drag uniform along the axes, by sampling.
    const std::vector<std::array<double, 4>> L = {{0, 0, 4, 0}, {0, 0, 0, 2}};
    const StapleShape s = make_composite_shape(L, DragModel::thin_rod);
    const int n = 200000;
    double w = 0;
    Eigen::Vector2d first = Eigen::Vector2d::Zero();
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    for (const auto& r : L) {
        const Eigen::Vector2d a(r[0], r[1]), b(r[2], r[3]);
        const double l = (b - a).norm();
        for (int k = 0; k < n; ++k) {
            const Eigen::Vector2d p = a + (k + 0.5) / n * (b - a);
            w += l / n;
            first += p * l / n;
            second += p * p.transpose() * l / n;
        }
    }
    const Eigen::Vector2d c = first / w;
    const Eigen::Matrix2d M = second - w * c * c.transpose();
    EXPECT_NEAR((s.centre - c).norm(), 0.0, 1e-9);
    EXPECT_NEAR(s.moment, M.trace() / w, 1e-8);
    const double C = std::sqrt(std::pow(M(0, 0) - M(1, 1), 2) + 4 * M(0, 1) * M(0, 1)) / M.trace();
    EXPECT_NEAR(s.anisotropy, C, 1e-9);
    // Centre (16/12, 4/12) = (4/3, 1/3): arm midpoints weighted by length.
    EXPECT_NEAR(s.centre.x(), 4.0 / 3, 1e-14);
    EXPECT_NEAR(s.centre.y(), 1.0 / 3, 1e-14);
}

TEST(ShapeConstants, DisksAndTheirSizes) {
    const StapleShape d = make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::thin_rod);
    EXPECT_NEAR(d.area, 0.5 * pi / 4 * (1 + 1.96), 1e-15);
    EXPECT_EQ(d.anisotropy, 0.0);
    EXPECT_EQ(d.max_D, 1.4);
    StapleShape sized = d;
    assign_particle_sizes(sized, 101, 7);
    ASSERT_EQ(sized.particle_D.size(), 101u);
    const long big = std::count(sized.particle_D.begin(), sized.particle_D.end(), 1.4);
    EXPECT_EQ(big, 101 - std::lround(0.5 * 101));
    StapleShape again = d;
    assign_particle_sizes(again, 101, 7);
    EXPECT_EQ(again.particle_D, sized.particle_D);  // from the seed
    assign_particle_sizes(again, 101, 8);
    EXPECT_NE(again.particle_D, sized.particle_D);
    EXPECT_THROW(make_disk_shape({1.0, 1.4}, {0.5, 0.4}, DragModel::thin_rod), InputError);
    EXPECT_THROW(make_composite_shape({}, DragModel::thin_rod), InputError);
}

// ---- forces -----------------------------------------------------------------------

// Random clusters of one shape with smooth contacts only (no crossing, axes apart and
// not near parallel), then forces and torques against central differences of the
// energy, and the per-step kernel against the detailed pass.
void check_shape_gradient(const StapleShape& shape, int N, double spread, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    int checked = 0;
    for (int attempt = 0; attempt < 200000 && checked < 3; ++attempt) {
        State s = test::random_state(shape, N, 60.0, spread, rng);
        if (shape.sized()) assign_particle_sizes(s.shape, N, seed + attempt);
        ForceField ff(s.shape, 0.5);
        const ContactReport rep = ff.report(s.position, s.theta, s.box());
        if (rep.contacts.size() < 2 || rep.crossings > 0 || rep.max_overlap > 0.85) continue;
        if (!test::contacts_not_near_parallel(s, rep)) continue;
        ++checked;
        auto derivative = [&](auto&& move) { return test::energy_derivative(ff, s, move); };
        for (int i = 0; i < N; ++i) {
            for (int k = 0; k < 2; ++k) {
                const double fd = -derivative([&](State& t, double h) { t.position[i][k] += h; });
                EXPECT_NEAR(rep.forces.force[i][k], fd, 1e-8 * std::max(1.0, std::abs(fd)))
                    << to_string(shape.kind) << " force " << i << "," << k;
            }
            const double fd = -derivative([&](State& t, double h) { t.theta[i] += h; });
            EXPECT_NEAR(rep.forces.torque[i], fd, 1e-8 * std::max(1.0, std::abs(fd)))
                << to_string(shape.kind) << " torque " << i;
            if (shape.kind == ShapeKind::disk) EXPECT_EQ(rep.forces.torque[i], 0.0);
        }
        Forces fast;
        ForceField ff2(s.shape, 0.5);
        ff2.evaluate(s.position, s.theta, s.box(), fast);
        for (int i = 0; i < N; ++i) {
            EXPECT_NEAR((fast.force[i] - rep.forces.force[i]).norm(), 0.0, 1e-13) << i;
            EXPECT_NEAR(fast.torque[i], rep.forces.torque[i], 1e-13) << i;
        }
    }
    EXPECT_EQ(checked, 3) << "too few smooth clusters of " << to_string(shape.kind);
}

TEST(ShapeForces, RodGradient) { check_shape_gradient(make_rod_shape(3.0, DragModel::thin_rod), 8, 6.0, 11); }
TEST(ShapeForces, BidisperseRodGradient) {
    // Marschall & Teitel's system: rods of diameters 1 and 1.4, one aspect ratio (A = 2).
    check_shape_gradient(make_rod_shape(2.0, DragModel::thin_rod, {1.0, 1.4}, {0.5, 0.5}), 8, 5.0, 16);
}
TEST(ShapeForces, DiskGradient) {
    check_shape_gradient(make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::thin_rod), 10, 3.2, 12);
}
TEST(ShapeForces, LShapeGradient) {
    check_shape_gradient(make_composite_shape({{0, 0, 3, 0}, {0, 0, 0, 2}}, DragModel::thin_rod), 6, 6.0, 13);
}
TEST(ShapeForces, ZShapeGradient) {
    check_shape_gradient(make_composite_shape({{-2, 1, 0, 1}, {0, 1, 0, -1}, {0, -1, 2, -1}}, DragModel::area), 6, 7.0,
                         14);
}
TEST(ShapeForces, StapleAsCompositeGradient) {
    check_shape_gradient(make_composite_shape(staple_rods(4.0), DragModel::thin_rod), 4, 9.0, 15);
}

TEST(ShapeForces, DiskContactClosedForm) {
    State s;
    s.shape = make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::thin_rod);
    s.shape.particle_D = {1.0, 1.4, 1.4};
    s.L = 20.0;
    // 0-1 overlap (contact distance 1.2 at d = 1.0); 1-2 touch across the box edge at
    // d = 1.3 < 1.4; 0-2 are apart.
    s.position = {Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(0.3 + 0.6, 0.2 + 0.8), Eigen::Vector2d(-9.5, 1.0)};
    s.position[2] = Eigen::Vector2d(0.9 + 1.3 - 20.0, 1.0);
    s.theta = {0.1, 2.0, -1.0};
    s.wrap_positions();
    ForceField ff(s.shape, 0.5);
    const ContactReport rep = ff.report(s.position, s.theta, s.box());
    ASSERT_EQ(rep.contacts.size(), 2u);
    auto closed = [](double d, double Dij, const Eigen::Vector2d& dir) {
        return Eigen::Vector2d((1 / Dij) * (1 - d / Dij) * dir);
    };
    const Eigen::Vector2d f01 = closed(1.0, 1.2, Eigen::Vector2d(-0.6, -0.8));  // on 0, from 1 to 0
    const Eigen::Vector2d f12 = closed(1.3, 1.4, Eigen::Vector2d(-1.0, 0.0));   // on 1, from 2's image to 1
    EXPECT_NEAR((rep.forces.force[0] - f01).norm(), 0.0, 1e-14);
    EXPECT_NEAR((rep.forces.force[1] - (f12 - f01)).norm(), 0.0, 1e-14);
    EXPECT_NEAR((rep.forces.force[2] + f12).norm(), 0.0, 1e-14);
    const double e = 0.5 * std::pow(1 - 1.0 / 1.2, 2) + 0.5 * std::pow(1 - 1.3 / 1.4, 2);
    EXPECT_NEAR(rep.energy, e, 1e-15);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(rep.forces.torque[i], 0.0);
    EXPECT_NEAR(s.packing_fraction(), pi / 4 * (1 + 2 * 1.96) / 400, 1e-16);
}

TEST(ShapeForces, BidisperseRodContactClosedForm) {
    // Rod 0 (d = 1, axis 2 along x at the origin) and rod 1 (d = 1.4, so axis 2.8, upright
    // at x = 0.3 with its lower end 1.0 above rod 0's axis): one end-to-side contact at
    // distance 1.0 < (1 + 1.4)/2 = 1.2. Were rod 1 not scaled (axis 2), its end would lie
    // 1.4 above and the pair would not touch.
    State s;
    s.shape = make_rod_shape(2.0, DragModel::thin_rod, {1.0, 1.4}, {0.5, 0.5});
    s.shape.particle_D = {1.0, 1.4};
    s.L = 30.0;
    s.position = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.3, 1.0 + 1.4)};
    s.theta = {0.0, pi / 2};
    ForceField ff(s.shape, 0.5);
    const ContactReport rep = ff.report(s.position, s.theta, s.box());
    ASSERT_EQ(rep.contacts.size(), 1u);
    const double Dij = 1.2, d = 1.0;
    const double f = (1 / Dij) * (1 - d / Dij);  // -dU/dd of U = (1 - d/Dij)^2 / 2
    EXPECT_NEAR((rep.forces.force[0] - Eigen::Vector2d(0.0, -f)).norm(), 0.0, 1e-14);
    EXPECT_NEAR((rep.forces.force[1] - Eigen::Vector2d(0.0, f)).norm(), 0.0, 1e-14);
    EXPECT_NEAR(rep.forces.torque[0], 0.3 * -f, 1e-14);  // the force acts at x = 0.3 on rod 0
    EXPECT_NEAR(rep.forces.torque[1], 0.0, 1e-14);       // and along rod 1's own axis
    EXPECT_NEAR(rep.energy, 0.5 * (1 - d / Dij) * (1 - d / Dij), 1e-15);
    // Both small: the same pair no longer touches (the axis is 2, the end 1.4 above).
    s.shape.particle_D = {1.0, 1.0};
    ForceField ff1(s.shape, 0.5);
    EXPECT_EQ(ff1.report(s.position, s.theta, s.box()).contacts.size(), 0u);
}

TEST(ShapeConstants, BidisperseRodsScaleTheUnitRod) {
    const double A = 2.0;
    const StapleShape r = make_rod_shape(A, DragModel::thin_rod, {1.0, 1.4}, {0.5, 0.5});
    ASSERT_TRUE(r.sized());
    EXPECT_NEAR(r.area, 0.5 * (1 + 1.96) * (A + pi / 4), 1e-14);  // a(d) = d^2 (A + pi/4)
    EXPECT_DOUBLE_EQ(r.max_len, 1.4 * A);
    EXPECT_DOUBLE_EQ(r.reach, 0.7 * A);
    EXPECT_DOUBLE_EQ(r.min_box, 1.4 * A + 1.4);
    EXPECT_DOUBLE_EQ(r.moment, A * A / 12);  // the D = 1 rod's constants
    EXPECT_EQ(shape_word(r), "rod:1,1.3999999999999999:0.5,0.5");
    StapleShape back;
    ASSERT_TRUE(parse_shape_word(shape_word(r), DragModel::thin_rod, A, back));
    EXPECT_EQ(back.species_D, r.species_D);
    EXPECT_FALSE(make_rod_shape(A, DragModel::thin_rod, {1.0}, {1.0}).sized());  // diameters = [1]: monodisperse
    EXPECT_THROW(make_rod_shape(A, DragModel::thin_rod, {1.0, 1.4}, {0.5}), InputError);
    // Random sequential addition places the scaled rods without overlaps, at phi.
    State s = random_sequential_addition(r, 64, 0.35, 3);
    ASSERT_EQ(s.shape.particle_D.size(), 64u);
    EXPECT_EQ(std::count(s.shape.particle_D.begin(), s.shape.particle_D.end(), 1.4), 32);
    double area = 0.0;
    for (double d : s.shape.particle_D) area += d * d * (A + pi / 4);
    EXPECT_NEAR(s.packing_fraction(), 0.35, 1e-12);
    EXPECT_NEAR(area / (s.L * s.L), 0.35, 1e-12);
    ForceField ff(s.shape, 0.5);
    EXPECT_EQ(ff.report(s.position, s.theta, s.box()).contacts.size(), 0u);
}

TEST(ShapeForces, CompositeOfTheStapleRodsGivesTheStapleForces) {
    std::mt19937_64 rng(21);
    const StapleShape st = StapleShape::make(4.0, DragModel::area);
    const StapleShape c = make_composite_shape(staple_rods(4.0), DragModel::area);
    for (int rep_k = 0; rep_k < 4; ++rep_k) {
        State s = test::random_state(st, 24, 30.0, 14.0, rng);
        State t = s;
        t.shape = c;
        ForceField fs(st, 0.5), fc(c, 0.5);
        const ContactReport a = fs.report(s.position, s.theta, s.box());
        const ContactReport b = fc.report(t.position, t.theta, t.box());
        ASSERT_EQ(a.contacts.size(), b.contacts.size());
        EXPECT_GT(a.contacts.size(), 0u);
        EXPECT_NEAR(a.energy, b.energy, 1e-11 * std::max(1.0, a.energy));
        for (int i = 0; i < s.size(); ++i) {
            EXPECT_NEAR((a.forces.force[i] - b.forces.force[i]).norm(), 0.0, 1e-11) << i;
            EXPECT_NEAR(a.forces.torque[i], b.forces.torque[i], 1e-10) << i;
        }
    }
}

TEST(ShapeForces, ThreadCountDoesNotChangeDiskForces) {
    // A packing of 400 disks: the general path through the team gives the same bits for
    // any number of threads.
    StapleShape d = make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::thin_rod);
    State s = random_sequential_addition(d, 400, 0.5, 3);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(0.0, 0.15);
    for (auto& r : s.position) r += Eigen::Vector2d(g(rng), g(rng));  // some overlaps
    s.wrap_positions();
    std::vector<Forces> out;
    for (int threads : {1, 2, 3}) {
        ForceField ff(s.shape, 0.5);
        Forces f;
        run_team(threads, [&](const Team& team) { ff.evaluate(team, s.position, s.theta, s.box(), f); });
        out.push_back(f);
    }
    for (std::size_t k = 1; k < out.size(); ++k)
        for (int i = 0; i < s.size(); ++i) {
            EXPECT_EQ(out[k].force[i], out[0].force[i]) << i;
            EXPECT_EQ(out[k].torque[i], out[0].torque[i]) << i;
        }
}

// ---- state files ------------------------------------------------------------------

void expect_same_state(const State& a, const State& b) {
    EXPECT_EQ(a.shape.kind, b.shape.kind);
    EXPECT_EQ(a.shape.drag, b.shape.drag);
    EXPECT_EQ(a.shape.rods, b.shape.rods);
    EXPECT_EQ(a.shape.moment, b.shape.moment);
    EXPECT_EQ(a.shape.anisotropy, b.shape.anisotropy);
    EXPECT_EQ(a.shape.particle_D, b.shape.particle_D);
    EXPECT_EQ(a.L, b.L);
    EXPECT_EQ(a.strain, b.strain);
    ASSERT_EQ(a.size(), b.size());
    for (int i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a.position[i], b.position[i]) << i;
        EXPECT_EQ(a.theta[i], b.theta[i]) << i;
    }
}

TEST(ShapeStateFiles, RoundTripPerShape) {
    const auto dir = test::scratch_dir("shape_files");
    const std::vector<StapleShape> shapes = {make_rod_shape(2.5, DragModel::area),
                                             make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::thin_rod),
                                             make_rod_shape(1.5, DragModel::thin_rod, {1.0, 1.4}, {0.5, 0.5}),
                                             make_composite_shape({{0, 0, 3, 0}, {0, 0, 0, 2}}, DragModel::thin_rod),
                                             make_composite_shape(staple_rods(4.0), DragModel::area)};
    int k = 0;
    for (const StapleShape& shape : shapes) {
        State s = random_sequential_addition(shape, 30, 0.3, 9);
        s.strain = 0.37;  // a tilted frame (x_le column)
        s.time = 12.5;
        s.wrap_positions();
        const auto path = dir / ("s" + std::to_string(k++) + ".xyz");
        write_state(path, s);
        const std::string text = test::slurp(path);
        EXPECT_NE(text.find("Shape=" + to_string(shape.kind)), std::string::npos);
        EXPECT_EQ(text.find("diameter:R:1") != std::string::npos, shape.sized());
        const State back = read_state(path);
        expect_same_state(s, back);
        EXPECT_EQ(back.shape.particle_D, s.shape.particle_D);
        EXPECT_EQ(back.shape.species_D, s.shape.species_D);
        // The forces are those of the state written.
        ForceField f1(s.shape, 0.5), f2(back.shape, 0.5);
        EXPECT_EQ(f1.report(s.position, s.theta, s.box()).energy,
                  f2.report(back.position, back.theta, back.box()).energy);
    }
}

TEST(ShapeStateFiles, StapleFilesCarryNoShapeKey) {
    const auto dir = test::scratch_dir("staple_file");
    State s = random_sequential_addition(StapleShape::make(4.0, DragModel::thin_rod), 5, 0.2, 1);
    write_state(dir / "s.xyz", s);
    EXPECT_EQ(test::slurp(dir / "s.xyz").find("Shape="), std::string::npos);
    EXPECT_EQ(read_state(dir / "s.xyz").shape.kind, ShapeKind::staple);
}

TEST(ShapeStateFiles, ConvertingTheDragKeepsTheRodsInPlace) {
    const auto dir = test::scratch_dir("shape_drag");
    State s =
        random_sequential_addition(make_composite_shape({{0, 0, 3, 0}, {0, 0, 0, 2}}, DragModel::thin_rod), 6, 0.2, 4);
    write_state(dir / "l.xyz", s);
    const State t = read_state(dir / "l.xyz", DragModel::area);
    EXPECT_EQ(t.shape.drag, DragModel::area);
    for (int i = 0; i < s.size(); ++i)
        for (int k = 0; k < 2; ++k) {
            const Eigen::Vector2d a = s.position[i] + rotation(s.theta[i]) * s.shape.body_to[k];
            Eigen::Vector2d b = t.position[i] + rotation(t.theta[i]) * t.shape.body_to[k];
            b = a + s.box().nearest_image(b - a);
            EXPECT_NEAR((a - b).norm(), 0.0, 1e-12) << i << " rod " << k;
        }
}

TEST(ShapeStateFiles, BadShapeKeysNameFileLineAndKey) {
    const auto dir = test::scratch_dir("shape_bad");
    const std::string head = "1\nLattice=\"20 0 0 0 20 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1";
    auto message = [&](const std::string& text) {
        test::write_text(dir / "bad.xyz", text);
        try {
            read_state(dir / "bad.xyz");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(head + " Shape=blob\nX 0 0 0 0\n").find("bad.xyz:2: Shape"), std::string::npos);
    EXPECT_NE(message(head + " Shape=disk Diameters=\"1 1.4\" Fractions=\"0.5 0.5\"\nX 0 0 0 0\n")
                  .find("bad.xyz:2: Properties"),
              std::string::npos);
    EXPECT_NE(message(head + ":diameter:R:1 Shape=disk Diameters=\"1 1.4\" Fractions=\"0.5 0.5\"\nX 0 0 0 0 1.2\n")
                  .find("bad.xyz:3: diameter"),
              std::string::npos);
    EXPECT_NE(message(head + " Shape=composite Rods=\"0 0 1\"\nX 0 0 0 0\n").find("bad.xyz:2: Rods"),
              std::string::npos);
    EXPECT_NE(message(head + " Shape=disk Fractions=\"1\"\nX 0 0 0 0\n").find("bad.xyz:2: Diameters"),
              std::string::npos);
}

TEST(ShapeStateFiles, CheckpointKeepsTheShape) {
    for (const StapleShape& shape :
         {make_disk_shape({1.0, 1.4}, {0.5, 0.5}, DragModel::area),
          make_composite_shape({{0, 0, 3, 0}, {0, 0, 0, 2}}, DragModel::thin_rod),
          make_rod_shape(3.0, DragModel::thin_rod), make_rod_shape(1.0, DragModel::area, {1.0, 1.4}, {0.5, 0.5})}) {
        Checkpoint c;
        c.version = "test";
        c.scene_hash = "0";
        c.method = "heun";
        c.state = random_sequential_addition(shape, 20, 0.3, 2);
        const Checkpoint back = parse_checkpoint(format_checkpoint(c), "ck");
        expect_same_state(c.state, back.state);
        EXPECT_EQ(back.state.shape.input_rods, c.state.shape.input_rods);
        EXPECT_EQ(back.state.shape.species_D, c.state.shape.species_D);
        EXPECT_EQ(back.state.shape.particle_D, c.state.shape.particle_D);
    }
}

}  // namespace
}  // namespace staples
