// Issue 11: the vector pair kernel, the internal spatial order and the thread team
// change no result. The scalar and the vector kernel agree to 1e-12 (relative, per
// force and torque component) on the stress suite's packings, crossing, parallel and
// collinear pairs and small boxes; in fact they agree bit for bit, and so do runs with
// and without the spatial order and with one or two threads. A step allocates nothing.
#include "pair_kernel.hpp"
#include "spatial_order.hpp"
#include "stress_helpers.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <set>
#include <string>

// Every allocation of this test program, counted (the test of "no allocation per step").
namespace {
std::atomic<long> allocations{0};
}
void* operator new(std::size_t n) {
    ++allocations;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
    ++allocations;
    const std::size_t al = static_cast<std::size_t>(a);
    if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace staples {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Forces forces_with(const State& s, PairKernel kernel, bool spatial_order = true) {
    ForceField field(s.shape, 0.5);
    field.set_pair_kernel(kernel);
    field.set_spatial_order(spatial_order);
    Forces f;
    field.evaluate(s.position, s.theta, s.box(), f);
    return f;
}

// |a - b| <= 1e-12 max(|a|, |b|) for every component; returns how many were bit-equal.
long expect_agree(const Forces& a, const Forces& b, const std::string& what) {
    long identical = 0;
    auto check = [&](double x, double y, int i, const char* part) {
        EXPECT_LE(std::abs(x - y), 1e-12 * std::max(std::abs(x), std::abs(y)))
            << what << ", staple " << i << " " << part;
        identical += same_bits(x, y) ? 1 : 0;
    };
    for (std::size_t i = 0; i < a.force.size(); ++i) {
        const int k = static_cast<int>(i);
        check(a.force[i].x(), b.force[i].x(), k, "Fx");
        check(a.force[i].y(), b.force[i].y(), k, "Fy");
        check(a.torque[i], b.torque[i], k, "torque");
    }
    return identical;
}

struct Case {
    std::string name;
    State state;
};

// Two staples with exactly parallel rods (the same angle) side by side, overlapping.
State parallel_pair(double theta) {
    State s;
    s.shape = stress::shape4();
    s.L = 30.0;
    s.position = {{0.0, 0.0}, {0.3 * std::cos(theta + 1.2), 0.3 * std::sin(theta + 1.2)}};
    s.theta = {theta, theta};
    s.wrap_positions();
    return s;
}

std::vector<Case> cases() {
    std::vector<Case> c;
    c.push_back({"compressed N=256 phi=0.2", stress::compressed(256, 0.2, 3)});
    c.push_back({"compressed N=256 phi=0.55", stress::compressed(256, 0.55, 4)});
    c.push_back({"compressed N=256 phi=0.8", stress::compressed(256, 0.8, 5)});
    c.push_back({"lattice 16x16, overlapping", stress::lattice(16, 6.0, 6)});
    std::mt19937_64 rng(7);
    const StapleShape shape = stress::shape4();
    const double L = shape.box_side(256, 0.9);
    c.push_back({"random at phi=0.9 (crossings)", test::random_state(shape, 256, L, L, rng)});
    c.push_back({"random at phi=0.9, strain 0.37", test::random_state(shape, 256, L, L, rng, 0.37)});
    c.push_back({"two crossing spines", [] {
                     State s;
                     s.L = 30.0;
                     s.position = {{0.0, 0.0}, {0.3, 0.2}};
                     s.theta = {0.0, test::pi / 2};
                     return s;
                 }()});
    c.push_back({"identical staples (collinear overlaps)", [] {
                     State s;
                     s.L = 30.0;
                     s.position = {{1.0, -2.0}, {1.0, -2.0}};
                     s.theta = {0.7, 0.7};
                     return s;
                 }()});
    c.push_back({"parallel rods at theta = 0", parallel_pair(0.0)});
    c.push_back({"parallel rods at theta = 1.1", parallel_pair(1.1)});
    c.push_back({"box a few staples wide", test::random_state(shape, 5, 9.0, 9.0, rng, 0.5)});
    return c;
}

TEST(Kernels, ScalarAndVectorAgree) {
    std::printf("vector kernel: %s\n", describe(default_pair_kernel()).c_str());
    long crossings = 0, total = 0, identical = 0;
    for (const Case& c : cases()) {
        const Forces scalar = forces_with(c.state, PairKernel::scalar);
        const Forces vector = forces_with(c.state, PairKernel::vector);
        identical += expect_agree(scalar, vector, c.name);
        total += 3 * c.state.size();
        ForceField field(c.state.shape, 0.5);
        crossings += field.report(c.state.position, c.state.theta, c.state.box()).crossings;
    }
    // The cases hold contacts under the crossing rule (the kernels' fallback lanes).
    EXPECT_GT(crossings, 10);
    std::printf("%ld of %ld components bit-identical\n", identical, total);
    RecordProperty("bit_identical_components", std::to_string(identical) + " of " + std::to_string(total));
}

TEST(Kernels, ParallelCasesReallyAreParallel) {
    // The parallel cases test what they say: their rods' axes are exactly parallel, and
    // they touch.
    for (double theta : {0.0, 1.1}) {
        const State s = parallel_pair(theta);
        const test::BruteForces bf = test::brute_force(s);
        bool parallel = false;
        for (const auto& k : bf.contacts) {
            const test::Rod ra = test::model_rod(s.shape.A, s.shape.offset, s.position[k.i], s.theta[k.i], k.a);
            const test::Rod rb =
                test::model_rod(s.shape.A, s.shape.offset, s.position[k.j] + k.offset, s.theta[k.j], k.b);
            parallel = parallel || test::rod_sine(ra, rb) < 1e-12;
        }
        EXPECT_TRUE(parallel) << theta;
    }
}

// Heun steps of a violent start with each kernel: the trajectories stay bit-identical.
TEST(Kernels, TrajectoriesAgreeBitForBit) {
    std::mt19937_64 rng(9);
    const StapleShape shape = stress::shape4();
    const double L = shape.box_side(200, 0.85);
    const State start = test::random_state(shape, 200, L, L, rng, 0.2);
    auto run = [&](PairKernel kernel, bool order) {
        State s = start;
        ForceField field(shape, 0.5);
        field.set_pair_kernel(kernel);
        field.set_spatial_order(order);
        Integrator heun(Method::heun, field);
        const Flow shear{0.0, 1e-2, s.time, s.L, s.strain};
        for (int n = 1; n <= 60; ++n) heun.step(s, shear, 0.01, shear.t0 + n * 0.01);
        return s;
    };
    const State a = run(PairKernel::scalar, true), b = run(PairKernel::vector, true),
                c = run(PairKernel::vector, false);
    for (int i = 0; i < start.size(); ++i) {
        for (int d = 0; d < 2; ++d) {
            EXPECT_TRUE(same_bits(a.position[i][d], b.position[i][d])) << "scalar vs vector, staple " << i;
            EXPECT_TRUE(same_bits(b.position[i][d], c.position[i][d])) << "spatial order on vs off, staple " << i;
        }
        EXPECT_TRUE(same_bits(a.theta[i], b.theta[i])) << i;
        EXPECT_TRUE(same_bits(b.theta[i], c.theta[i])) << i;
    }
}

// Forces in the user's order do not depend on the internal spatial order.
TEST(Kernels, SpatialOrderChangesNoBit) {
    for (const Case& c : cases()) {
        const Forces with = forces_with(c.state, default_pair_kernel(), true);
        const Forces without = forces_with(c.state, default_pair_kernel(), false);
        for (std::size_t i = 0; i < with.force.size(); ++i) {
            EXPECT_TRUE(same_bits(with.force[i].x(), without.force[i].x())) << c.name << " " << i;
            EXPECT_TRUE(same_bits(with.force[i].y(), without.force[i].y())) << c.name << " " << i;
            EXPECT_TRUE(same_bits(with.torque[i], without.torque[i])) << c.name << " " << i;
        }
    }
}

// N = 1024 now runs on two threads; one and two give the same bits over many steps,
// rebuilds (and renewals of the internal order) included.
TEST(Kernels, OneAndTwoThreadsAtN1024) {
    const State start = stress::compressed(1024, 0.55, 11, 2e-2, 2.0);
    ASSERT_GE(static_cast<int>(start.size()), parallel_min_staples());
    auto run = [&](int threads) {
        set_threads(threads);
        State s = start;
        ForceField field(s.shape, 0.5);
        Integrator heun(Method::heun, field);
        const Flow shear{0.0, 5e-3, s.time, s.L, s.strain};
        for (int n = 1; n <= 300; ++n) heun.step(s, shear, 0.02, shear.t0 + n * 0.02);
        EXPECT_GT(field.rebuilds(), 2);
        return s;
    };
    const State one = run(1), two = run(2);
    set_threads(0);
    EXPECT_EQ(std::memcmp(one.position.data(), two.position.data(), one.position.size() * sizeof(Eigen::Vector2d)), 0);
    EXPECT_EQ(std::memcmp(one.theta.data(), two.theta.data(), one.theta.size() * sizeof(double)), 0);
}

// A list of more pairs than a ring holds (ForceField::set_record_ring): each member keeps
// only the records of its last pairs and computes the pairs of its waiting staples again.
// One, two and three members, and a team that changes its size at every step, give the
// bits of every record kept, over steps with rebuilds.
TEST(Kernels, RecordRingsChangeNoBit) {
    const State start = stress::lattice(128, 4.5, 22);  // 16,384 overlapping staples
    // ring: 0 keeps every record; the smallest ring (one block) also makes staples wait
    // whose pairs spread wider than the ring.
    auto run = [&](int threads, std::size_t ring, bool changing = false) {
        set_threads(threads);
        State s = start;
        ForceField field(s.shape, 0.5);
        if (ring) {
            field.set_record_ring(0, ring);
        } else {
            field.set_record_ring(std::numeric_limits<std::size_t>::max());
        }
        Integrator heun(Method::heun, field);
        const Flow shear{0.0, 1e-2, s.time, s.L, s.strain};
        for (int n = 1; n <= 30; ++n) {
            if (changing) set_team_size_limit(1 + n % 2);
            heun.step(s, shear, 0.01, shear.t0 + n * 0.01);
        }
        set_team_size_limit(0);
        // Every member's pairs fill its ring several times over.
        EXPECT_GT(field.neighbours().size(), 3 * 3 * 8192u);
        EXPECT_GT(field.rebuilds(), 1);
        return s;
    };
    const State all = run(1, 0);
    struct Run {
        int threads;
        std::size_t ring;
        bool changing;
    };
    for (const Run& r : {Run{1, 8192, false}, Run{2, 8192, false}, Run{3, 8192, false}, Run{2, 8192, true},
                         Run{1, 2048, false}, Run{2, 2048, false}}) {
        const State s = run(r.threads, r.ring, r.changing);
        const std::string what = std::to_string(r.threads) + " threads, ring " + std::to_string(r.ring);
        EXPECT_EQ(std::memcmp(all.position.data(), s.position.data(), s.position.size() * sizeof(Eigen::Vector2d)), 0)
            << what << (r.changing ? ", changing" : "");
        EXPECT_EQ(std::memcmp(all.theta.data(), s.theta.data(), s.theta.size() * sizeof(double)), 0) << what;
    }
    set_threads(0);
}

// Once the buffers have grown, Heun steps (rebuilds of the list included) allocate
// nothing.
TEST(Kernels, StepsAllocateNothing) {
    const long counted = allocations.load();
    {
        const std::vector<double> probe(100, 1.0);
        EXPECT_EQ(probe.size(), 100u);
    }
    ASSERT_GT(allocations.load(), counted) << "the counting operator new is not in use";
    // At a fixed team size: the size changes of an adaptive team on a busy machine (ctest
    // -j2) are the next test's subject, where they are made to happen.
    set_adaptive_threads(false);
    State s = stress::compressed(1024, 0.55, 12, 2e-2, 2.0);
    ForceField field(s.shape, 0.5);
    Integrator heun(Method::heun, field);
    const Flow shear{0.0, 1e-2, s.time, s.L, s.strain};
    int n = 1;
    for (; n <= 300; ++n) heun.step(s, shear, 0.02, shear.t0 + n * 0.02);
    const long rebuilds = field.rebuilds(), before = allocations.load();
    for (; n <= 600; ++n) heun.step(s, shear, 0.02, shear.t0 + n * 0.02);
    EXPECT_GT(field.rebuilds(), rebuilds + 2);
    EXPECT_EQ(allocations.load() - before, 0);
    set_adaptive_threads(true);
}

// Nor when the team changes its size (issue 28: adaptation on a busy machine): the pool
// keeps its threads and the list its members' buffers.
TEST(Kernels, StepsAllocateNothingWhenTheTeamChangesSize) {
    set_threads(2);
    State s = stress::compressed(1024, 0.55, 12, 2e-2, 2.0);
    ForceField field(s.shape, 0.5);
    Integrator heun(Method::heun, field);
    const Flow shear{0.0, 1e-2, s.time, s.L, s.strain};
    int n = 1;
    for (; n <= 300; ++n) {
        set_team_size_limit(1 + n % 2);
        heun.step(s, shear, 0.02, shear.t0 + n * 0.02);
    }
    const long rebuilds = field.rebuilds(), before = allocations.load();
    for (; n <= 600; ++n) {
        set_team_size_limit(1 + (n / 7) % 2);  // lists built by one member and by two
        heun.step(s, shear, 0.02, shear.t0 + n * 0.02);
    }
    set_team_size_limit(0);
    set_threads(0);
    EXPECT_GT(field.rebuilds(), rebuilds + 2);
    EXPECT_EQ(allocations.load() - before, 0);
}

// The internal order runs through the cells row by row, and within a cell in the user's
// order, for strained and shrunk boxes too.
TEST(Kernels, SpatialOrderRunsThroughTheCellsRowByRow) {
    std::mt19937_64 rng(17);
    const StapleShape shape = stress::shape4();
    for (double strain : {0.0, 0.37, -1.6}) {
        const double L = shape.box_side(500, 0.5);
        const State s = test::random_state(shape, 500, L, L, rng, strain);
        const double cell = shape.max_len + shape.max_D + 0.5;
        std::vector<std::uint32_t> order;
        SpatialOrder sorter;
        sorter.sort(s.position, s.box(), cell, order);
        ASSERT_EQ(order.size(), 500u);
        std::vector<std::uint32_t> seen(order.begin(), order.end());
        std::sort(seen.begin(), seen.end());
        for (std::uint32_t i = 0; i < 500; ++i) ASSERT_EQ(seen[i], i) << "a permutation";
        const int nc = static_cast<int>(std::floor(L / cell));
        for (std::size_t k = 1; k < order.size(); ++k) {
            const std::uint32_t before = SpatialOrder::cell_of(s.position[order[k - 1]], s.box(), cell);
            const std::uint32_t here = SpatialOrder::cell_of(s.position[order[k]], s.box(), cell);
            ASSERT_LT(here, static_cast<std::uint32_t>(nc * nc));
            EXPECT_TRUE(before < here || (before == here && order[k - 1] < order[k])) << k;
        }
        // Cell (row, column) of a staple from its wrapped position, by hand.
        const Eigen::Vector2d r = s.box().wrap(s.position[order.back()]);
        const double w = L / nc;
        const int row = static_cast<int>(std::floor((r.y() + 0.5 * L) / w));
        const int col = static_cast<int>(std::floor((r.x() + 0.5 * L) / w));
        EXPECT_EQ(SpatialOrder::cell_of(s.position[order.back()], s.box(), cell),
                  static_cast<std::uint32_t>(row * nc + col));
    }
}

}  // namespace
}  // namespace staples
