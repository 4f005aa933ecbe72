// Composites of more than three rods (docs/physics.md, "Other shapes"): bodies of 4 to
// max_body_rods = 8 rods. Their constants against closed forms (a chain of collinear
// touching rods is one long rod; a square frame and a star have I and C by hand), forces
// and torques against finite differences of the energy and against an independent
// brute-force sum over all rods and images, and state files and checkpoints that give
// back the same bits.
#include "checkpoint.hpp"
#include "error.hpp"
#include "forces.hpp"
#include "helpers.hpp"
#include "io.hpp"
#include "placement.hpp"
#include "shape.hpp"
#include "trajectory_export.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace staples {
namespace {

using test::pi;
using Rods = std::vector<std::array<double, 4>>;

// An E of five rods of length 2: a spine of two rods up the y axis, three prongs to +x.
const Rods e_shape = {{0, -2, 0, 0}, {0, 0, 0, 2}, {0, 2, 2, 2}, {0, 0, 2, 0}, {0, -2, 2, -2}};
// A comb of six rods of two lengths: a spine of 6 and five teeth of 1.5.
const Rods comb = {{-3, 0, 3, 0},   {-3, 0, -3, -1.5},   {-1.5, 0, -1.5, -1.5},
                   {0, 0, 0, -1.5}, {1.5, 0, 1.5, -1.5}, {3, 0, 3, -1.5}};
// A zig-zag of six rods of length 2 turned by +-60 degrees, given off its centre and
// tilted (the body frame is found from it).
Rods zig_zag() {
    Rods r;
    Eigen::Vector2d p(1.0, -0.5);
    for (int k = 0; k < 6; ++k) {
        const double a = 0.3 + (k % 2 ? -pi / 3 : pi / 3) / 2;
        const Eigen::Vector2d q = p + 2.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
        r.push_back({p.x(), p.y(), q.x(), q.y()});
        p = q;
    }
    return r;
}

// ---- constants --------------------------------------------------------------------

// n collinear rods touching end to end, each of length 2A/n, are one rod of length 2A:
// under thin_rod the line moments add to those of the long line (l m m^T + l^3/12 u u^T
// summed over the pieces is exactly (2A)^3/12 along x); under area the union of the n
// capsules is the long capsule (each joint's caps lie inside it), so the numerical union
// gives the long rod's closed forms to the integration's 1e-7.
TEST(CompositeConstants, CollinearTouchingRodsAreOneLongRod) {
    const double A = 2.5;
    for (int n : {2, 5, 8}) {
        Rods pieces;
        for (int k = 0; k < n; ++k) pieces.push_back({-A + 2 * A * k / n, 0.0, -A + 2 * A * (k + 1) / n, 0.0});
        for (DragModel drag : {DragModel::thin_rod, DragModel::area}) {
            SCOPED_TRACE(std::to_string(n) + " rods, " + to_string(drag));
            const StapleShape c = make_composite_shape(pieces, drag);
            const StapleShape r = make_rod_shape(2 * A, drag);
            EXPECT_EQ(c.rods, n);
            const double tol = drag == DragModel::thin_rod ? 1e-13 : 1e-7;
            EXPECT_NEAR(c.moment, r.moment, tol * r.moment);
            EXPECT_NEAR(c.anisotropy, r.anisotropy, tol);
            EXPECT_NEAR(c.area, r.area, 1e-7 * r.area);  // the union, whatever the drag
            EXPECT_NEAR(c.centre.norm(), 0.0, 1e-9);
            EXPECT_EQ(c.delta, 0.0);
            EXPECT_NEAR(c.reach, A, 1e-14);
            EXPECT_NEAR(c.min_box, 2 * A + 1, 1e-14);
            EXPECT_NEAR(c.isolated_rotation_ratio(), r.isolated_rotation_ratio(), 1e-6);
        }
    }
    // A ninth rod is one too many.
    Rods nine;
    for (int k = 0; k < 9; ++k) nine.push_back({double(k), 0.0, k + 1.0, 0.0});
    EXPECT_THROW(make_composite_shape(nine, DragModel::thin_rod), InputError);
}

// A square frame of four rods of side a (corner to corner) under thin_rod: each rod adds
// a (a/2)^2 + a^3/12 = a^3/3 to Tr M, so I = (4 a^3/3)/(4 a) = a^2/3, and C = 0 (M is
// a multiple of the identity by the 90-degree symmetry). A star of k rods of length l
// from the centre: each adds l (l/2)^2 + l^3/12 = l^3/3, I = l^2/3, and C = 0 for k >= 3
// (sum of cos 2phi over k evenly spaced angles vanishes). Both are bodies an isolated
// shear turns with the vorticity, <|theta-dot|>/gamma-dot = 1/2.
TEST(CompositeConstants, SquareFrameAndStarByHand) {
    const double a = 3.0;
    const StapleShape sq =
        make_composite_shape({{0, 0, a, 0}, {a, 0, a, a}, {a, a, 0, a}, {0, a, 0, 0}}, DragModel::thin_rod);
    EXPECT_NEAR(sq.moment, a * a / 3, 1e-14);
    EXPECT_NEAR(sq.anisotropy, 0.0, 1e-14);
    EXPECT_NEAR((sq.centre - Eigen::Vector2d(a / 2, a / 2)).norm(), 0.0, 1e-14);
    EXPECT_NEAR(sq.reach, a / std::sqrt(2.0), 1e-14);
    EXPECT_NEAR(sq.min_box, a * std::sqrt(2.0) + 1, 1e-14);
    EXPECT_NEAR(sq.isolated_rotation_ratio(), 0.5, 1e-14);
    // Under area the frame's rods overlap at the corners; its area is the union's:
    // the square ring (a + 1)^2 - (a - 1)^2 with its four outer corners rounded, each
    // short of a quarter disk by (1/2)^2 - pi (1/2)^2 / 4.
    const StapleShape sq_area =
        make_composite_shape({{0, 0, a, 0}, {a, 0, a, a}, {a, a, 0, a}, {0, a, 0, 0}}, DragModel::area);
    const double ring = (a + 1) * (a + 1) - (a - 1) * (a - 1) - 4 * (0.25 - pi / 16);
    EXPECT_NEAR(sq_area.area, ring, 1e-6 * ring);
    EXPECT_NEAR(sq_area.anisotropy, 0.0, 1e-6);
    for (int k : {5, 7, 8}) {
        const double l = 2.0;
        Rods star;
        for (int q = 0; q < k; ++q)
            star.push_back({0.0, 0.0, l * std::cos(2 * pi * q / k + 0.1), l * std::sin(2 * pi * q / k + 0.1)});
        const StapleShape s = make_composite_shape(star, DragModel::thin_rod);
        EXPECT_EQ(s.rods, k);
        EXPECT_NEAR(s.moment, l * l / 3, 1e-13) << k;
        EXPECT_NEAR(s.anisotropy, 0.0, 1e-13) << k;
        EXPECT_NEAR(s.centre.norm(), 0.0, 1e-14) << k;
        EXPECT_NEAR(s.reach, l, 1e-13) << k;
    }
}

// The body frame holds every rod, not the first three: turned back by delta and moved
// by the centre, the body rods are the rods given.
TEST(CompositeConstants, BodyFrameKeepsAllRods) {
    const Rods given = zig_zag();
    for (DragModel drag : {DragModel::thin_rod, DragModel::area}) {
        const StapleShape s = make_composite_shape(given, drag);
        ASSERT_EQ(s.rods, 6);
        EXPECT_NE(s.delta, 0.0);
        const Eigen::Matrix2d R = rotation(s.delta);
        for (int k = 0; k < 6; ++k) {
            const Eigen::Vector2d f = s.centre + R * s.body_from[k], t = s.centre + R * s.body_to[k];
            EXPECT_NEAR((f - Eigen::Vector2d(given[k][0], given[k][1])).norm(), 0.0, 1e-12) << k;
            EXPECT_NEAR((t - Eigen::Vector2d(given[k][2], given[k][3])).norm(), 0.0, 1e-12) << k;
        }
        // Principal frame: the body-frame line moments (thin_rod) are diagonal.
        if (drag == DragModel::thin_rod) {
            Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
            for (int k = 0; k < 6; ++k) {
                const Eigen::Vector2d m = 0.5 * (s.body_from[k] + s.body_to[k]), u = s.body_to[k] - s.body_from[k];
                M += 2.0 * m * m.transpose() + u * u.transpose() / 6.0;  // l m m^T + (l^3/12) (u/l)(u/l)^T, l = 2
            }
            EXPECT_NEAR(M(0, 1), 0.0, 1e-12);
            EXPECT_NEAR(s.moment, M.trace() / 12.0, 1e-12);
            EXPECT_NEAR(s.anisotropy, (M(0, 0) - M(1, 1)) / M.trace(), 1e-12);
        }
    }
}

// ---- forces -----------------------------------------------------------------------

// All pairs of bodies, all rod pairs, every image (Lees-Edwards offsets ny (gamma L, L)
// + nx (L, 0) with the unreduced strain): the energy, forces and torques by rod_contact
// alone, without the neighbour list, the rod arrays or the kernels.
struct Brute {
    double energy = 0.0;
    std::vector<Eigen::Vector2d> force;
    std::vector<double> torque;
    int contacts = 0;
};
Brute brute_force(const State& s) {
    const int n = s.size(), rods = s.shape.rods;
    const double L = s.L, gamma = s.strain;
    Brute out;
    out.force.assign(n, Eigen::Vector2d::Zero());
    out.torque.assign(n, 0.0);
    // Bodies whose centres lie further apart than twice the farthest axis point plus D
    // cannot touch.
    double reach = 0.0;
    for (int a = 0; a < rods; ++a) reach = std::max({reach, s.shape.body_from[a].norm(), s.shape.body_to[a].norm()});
    const double cut = 2 * reach + 1.0 + 1e-9;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            for (int ny = -3; ny <= 3; ++ny)
                for (int nx = -5; nx <= 5; ++nx) {
                    const Eigen::Vector2d off(ny * gamma * L + nx * L, ny * L);
                    const Eigen::Vector2d rj = s.position[j] + off;
                    if ((rj - s.position[i]).norm() > cut) continue;
                    for (int a = 0; a < rods; ++a)
                        for (int b = 0; b < rods; ++b) {
                            const Eigen::Matrix2d Ri = rotation(s.theta[i]), Rj = rotation(s.theta[j]);
                            RodContact rc;
                            if (!rod_contact(s.position[i] + Ri * s.shape.body_from[a],
                                             s.position[i] + Ri * s.shape.body_to[a], rj + Rj * s.shape.body_from[b],
                                             rj + Rj * s.shape.body_to[b], 1.0, rc))
                                continue;
                            ++out.contacts;
                            out.energy += rc.energy;
                            out.force[i] += rc.force_on_a;
                            out.force[j] -= rc.force_on_a;
                            out.torque[i] += cross2(rc.point - s.position[i], rc.force_on_a);
                            out.torque[j] -= cross2(rc.point - rj, rc.force_on_a);
                        }
                }
    return out;
}

// N bodies at random in a small sheared box (rods touch through images), states with
// smooth contacts only (no crossing, axes at least 0.15 apart and not near parallel):
// forces and torques against central differences of the energy (Richardson), the
// detailed pass against the brute-force sum, the per-step kernel against the detailed
// pass.
void check_gradient(const StapleShape& shape, int N, double L, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-0.5, 0.5), ang(0.0, 2 * pi);
    int checked = 0, images = 0;
    for (int attempt = 0; attempt < 200000 && checked < 3; ++attempt) {
        State s;
        s.shape = shape;
        s.L = L;
        s.strain = 0.3;
        for (int i = 0; i < N; ++i) {
            s.position.emplace_back(L * u(rng), L * u(rng));
            s.theta.push_back(ang(rng));
        }
        s.wrap_positions();
        ForceField ff(s.shape, 0.5);
        const ContactReport rep = ff.report(s.position, s.theta, s.box());
        if (rep.contacts.size() < 3 || rep.crossings > 0 || rep.max_overlap > 0.85) continue;
        if (!test::contacts_not_near_parallel(s, rep)) continue;
        ++checked;
        bool high_rod = false;  // a contact on a rod past the first three
        for (const ContactRecord& c : rep.contacts) {
            high_rod = high_rod || c.rod_i >= 3 || c.rod_j >= 3;
            if ((c.separation - (s.position[c.j] - s.position[c.i])).norm() > 1e-9) ++images;
        }
        EXPECT_TRUE(high_rod) << "attempt " << attempt;
        const Brute bf = brute_force(s);
        EXPECT_EQ(bf.contacts, static_cast<int>(rep.contacts.size()));
        EXPECT_NEAR(bf.energy, rep.energy, 1e-13 * std::max(1.0, bf.energy));
        auto derivative = [&](auto&& move) { return test::energy_derivative(ff, s, move); };
        for (int i = 0; i < N; ++i) {
            EXPECT_NEAR((rep.forces.force[i] - bf.force[i]).norm(), 0.0, 1e-12) << i;
            EXPECT_NEAR(rep.forces.torque[i], bf.torque[i], 1e-11) << i;
            for (int k = 0; k < 2; ++k) {
                const double fd = -derivative([&](State& t, double h) { t.position[i][k] += h; });
                EXPECT_NEAR(rep.forces.force[i][k], fd, 1e-8 * std::max(1.0, std::abs(fd)))
                    << "force " << i << "," << k;
            }
            const double fd = -derivative([&](State& t, double h) { t.theta[i] += h; });
            EXPECT_NEAR(rep.forces.torque[i], fd, 1e-8 * std::max(1.0, std::abs(fd))) << "torque " << i;
        }
        Forces fast;
        ForceField ff2(s.shape, 0.5);
        ff2.evaluate(s.position, s.theta, s.box(), fast);
        for (int i = 0; i < N; ++i) {
            EXPECT_NEAR((fast.force[i] - rep.forces.force[i]).norm(), 0.0, 1e-13) << i;
            EXPECT_NEAR(fast.torque[i], rep.forces.torque[i], 1e-12) << i;
        }
    }
    EXPECT_EQ(checked, 3) << "too few smooth states";
    EXPECT_GT(images, 0) << "no contact through a periodic image";
}

// Rods of one length: the per-step forces take the vector kernel (the box is wider than
// twice the cutoff 2 + 1).
TEST(CompositeForces, FiveRodEGradient) { check_gradient(make_composite_shape(e_shape, DragModel::area), 3, 7.5, 31); }
// Rods of two lengths: the general pair path, several images within reach (L < 2 (6 + 1)).
TEST(CompositeForces, SixRodCombGradient) {
    check_gradient(make_composite_shape(comb, DragModel::thin_rod), 3, 9.0, 32);
}
TEST(CompositeForces, SixRodZigZagGradient) {
    check_gradient(make_composite_shape(zig_zag(), DragModel::thin_rod), 3, 11.0, 33);
}

// A packing of 8-rod stars: the forces are the same for any number of threads and for
// both pair kernels, and random sequential addition leaves no overlap.
TEST(CompositeForces, EightRodStarPacking) {
    Rods star;
    for (int q = 0; q < 8; ++q) star.push_back({0.0, 0.0, 1.5 * std::cos(pi * q / 4), 1.5 * std::sin(pi * q / 4)});
    const StapleShape shape = make_composite_shape(star, DragModel::area);
    State s = random_sequential_addition(shape, 200, 0.25, 5);
    {
        ForceField ff(s.shape, 0.5);
        EXPECT_EQ(ff.report(s.position, s.theta, s.box()).contacts.size(), 0u);
    }
    std::mt19937_64 rng(6);
    std::normal_distribution<double> g(0.0, 0.5);
    for (int i = 0; i < s.size(); ++i) {
        s.position[i] += Eigen::Vector2d(g(rng), g(rng));
        s.theta[i] += g(rng);
    }
    s.wrap_positions();
    ForceField ref(s.shape, 0.5);
    const ContactReport rep = ref.report(s.position, s.theta, s.box());
    ASSERT_GT(rep.contacts.size(), 40u);
    const Brute bf = brute_force(s);
    EXPECT_EQ(bf.contacts, static_cast<int>(rep.contacts.size()));
    EXPECT_NEAR(bf.energy, rep.energy, 1e-12 * bf.energy);
    std::vector<Forces> out;
    for (PairKernel kernel : {PairKernel::scalar, default_pair_kernel()})
        for (int threads : {1, 2, 3}) {
            ForceField ff(s.shape, 0.5);
            ff.set_pair_kernel(kernel);
            Forces f;
            run_team(threads, [&](const Team& team) { ff.evaluate(team, s.position, s.theta, s.box(), f); });
            out.push_back(f);
        }
    for (int i = 0; i < s.size(); ++i) {
        EXPECT_NEAR((out[0].force[i] - bf.force[i]).norm(), 0.0, 1e-12) << i;
        EXPECT_NEAR(out[0].torque[i], bf.torque[i], 1e-11) << i;
        for (std::size_t k = 1; k < out.size(); ++k) {
            if (k < 3) {  // one kernel, any team: the same bits
                EXPECT_EQ(out[k].force[i], out[0].force[i]) << i;
                EXPECT_EQ(out[k].torque[i], out[0].torque[i]) << i;
            } else {
                EXPECT_EQ(out[k].force[i], out[3].force[i]) << i;
                EXPECT_EQ(out[k].torque[i], out[3].torque[i]) << i;
                EXPECT_NEAR((out[k].force[i] - out[0].force[i]).norm(), 0.0, 1e-12) << i;
            }
        }
    }
}

// ---- state files and checkpoints -------------------------------------------------------

void expect_same_shape(const StapleShape& a, const StapleShape& b) {
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.drag, b.drag);
    EXPECT_EQ(a.rods, b.rods);
    EXPECT_EQ(a.input_rods, b.input_rods);
    EXPECT_EQ(a.moment, b.moment);
    EXPECT_EQ(a.anisotropy, b.anisotropy);
    EXPECT_EQ(a.area, b.area);
    EXPECT_EQ(a.reach, b.reach);
    EXPECT_EQ(a.min_box, b.min_box);
    EXPECT_EQ(a.centre, b.centre);
    EXPECT_EQ(a.delta, b.delta);
    for (int k = 0; k < a.rods; ++k) {
        EXPECT_EQ(a.body_from[k], b.body_from[k]) << k;
        EXPECT_EQ(a.body_to[k], b.body_to[k]) << k;
    }
}

TEST(CompositeStateFiles, SixRodRoundTripIsBitIdentical) {
    const auto dir = test::scratch_dir("composite6");
    // Coordinates that are not short decimals (0.1 + 1/3 ...): 17 digits must carry them.
    Rods given = zig_zag();
    given[2][0] += 1.0 / 3;
    given[2][1] += 0.1;
    for (DragModel drag : {DragModel::thin_rod, DragModel::area}) {
        SCOPED_TRACE(to_string(drag));
        State s = random_sequential_addition(make_composite_shape(given, drag), 40, 0.3, 8);
        s.strain = 0.41;
        s.time = 3.25;
        s.wrap_positions();
        write_state(dir / "s.xyz", s);
        const State back = read_state(dir / "s.xyz");
        expect_same_shape(s.shape, back.shape);
        ASSERT_EQ(back.size(), s.size());
        for (int i = 0; i < s.size(); ++i) {
            EXPECT_EQ(back.position[i], s.position[i]) << i;
            EXPECT_EQ(back.theta[i], s.theta[i]) << i;
        }
        // Written again, the same bytes.
        write_state(dir / "t.xyz", back);
        EXPECT_EQ(test::slurp(dir / "t.xyz"), test::slurp(dir / "s.xyz"));

        Checkpoint c;
        c.version = "test";
        c.scene_hash = "0";
        c.method = "heun";
        c.state = s;
        const std::string text = format_checkpoint(c);
        const Checkpoint ck = parse_checkpoint(text, "ck");
        expect_same_shape(s.shape, ck.state.shape);
        for (int i = 0; i < s.size(); ++i) {
            EXPECT_EQ(ck.state.position[i], s.position[i]) << i;
            EXPECT_EQ(ck.state.theta[i], s.theta[i]) << i;
        }
        EXPECT_EQ(format_checkpoint(ck), text);
        // The forces of the state read back are those of the state written, bit for bit.
        ForceField f1(s.shape, 0.5), f2(ck.state.shape, 0.5);
        Forces a, b;
        f1.evaluate(s.position, s.theta, s.box(), a);
        f2.evaluate(ck.state.position, ck.state.theta, ck.state.box(), b);
        EXPECT_EQ(a.force, b.force);
        EXPECT_EQ(a.torque, b.torque);
    }
}

// The OVITO rod file has one row per rod of every body: 6 N rows, rod numbers 0..5, each
// row's axis the rod's axis turned with the body.
TEST(CompositeStateFiles, OvitoRowsPerRod) {
    State s = random_sequential_addition(make_composite_shape(zig_zag(), DragModel::thin_rod), 7, 0.2, 3);
    std::istringstream in(format_ovito_frame(s));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(std::stoi(line), 6 * 7);
    std::getline(in, line);
    int rows = 0;
    while (std::getline(in, line)) {
        std::istringstream row(line);
        std::string species;
        double v[10];
        int molecule = 0, rod = 0;
        double color[3], axis[3];
        row >> species;
        for (double& x : v) row >> x;
        row >> molecule >> rod >> color[0] >> color[1] >> color[2] >> axis[0] >> axis[1] >> axis[2];
        ASSERT_TRUE(row) << line;
        const int i = rows / 6, k = rows % 6;
        EXPECT_EQ(molecule, i + 1);
        EXPECT_EQ(rod, k);
        const Eigen::Vector2d u = rotation(s.theta[i]) * (s.shape.body_to[k] - s.shape.body_from[k]);
        EXPECT_NEAR(axis[0], u.x(), 1e-12);
        EXPECT_NEAR(axis[1], u.y(), 1e-12);
        EXPECT_NEAR(v[9], u.norm(), 1e-12);  // aspherical_shape's length: the rod's own (2)
        EXPECT_NEAR(v[9], 2.0, 1e-12);
        ++rows;
    }
    EXPECT_EQ(rows, 6 * 7);
}

}  // namespace
}  // namespace staples
