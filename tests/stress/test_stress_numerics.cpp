// Numerical stress suite (issue 6): stability limits of the fixed-step integrators on a
// dense packing, violent starts, extreme protocols, tiny boxes and a large N.
#include "stress_helpers.hpp"

#include "io.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>

namespace staples {
namespace {

using stress::compressed;
using stress::energy;
using stress::finite;
using stress::run_text;

const State& dense_packing() {
    static const State s = compressed(64, 0.8, 5);
    return s;
}

// Relaxes `s` for `steps` steps; returns false at the first SimulationError, after
// checking that the state left behind is the last good one (bit for bit) and finite.
bool relax_survives(State s, Method m, double dt, int steps, double& energy_ratio) {
    ForceField field(s.shape, 0.5);
    Integrator integ(m, field);
    const double e0 = energy(s);
    Flow rest{0.0, 0.0, s.time, s.L, s.strain};
    for (int n = 1; n <= steps; ++n) {
        const State before = s;
        try {
            integ.step(s, rest, dt, rest.t0 + n * dt);
        } catch (const SimulationError& e) {
            EXPECT_TRUE(finite(s));
            EXPECT_EQ(s.position, before.position);
            EXPECT_EQ(s.theta, before.theta);
            EXPECT_EQ(s.time, before.time);
            EXPECT_NE(std::string(e.what()).find("reduce dt"), std::string::npos) << e.what();
            energy_ratio = INFINITY;
            return false;
        }
    }
    energy_ratio = energy(s) / e0;
    return true;
}

// dt from 0.01 upwards on a jammed packing at phi = 0.8 (N = 64), relaxed for t = 20:
// `limit` is the first dt at which the energy ends higher than it started (the stiffest
// contact mode grows: linear instability), `stop` the first at which the step guard
// stops the run with a SimulationError. Measured: euler 0.06 / 0.15, heun 0.07 / 0.22,
// rk4 0.12 / 0.32.
struct Limits {
    double limit = INFINITY, stop = INFINITY;
};
Limits stability_limit(Method m) {
    const State& s = dense_packing();
    Limits out;
    for (int k = 1; k < 60 && !std::isfinite(out.stop); ++k) {
        const double dt = 0.01 * k;
        double ratio = 0.0;
        const int steps = static_cast<int>(std::ceil(20.0 / dt));
        const bool ok = relax_survives(s, m, dt, steps, ratio);
        if (!std::isfinite(out.limit) && !(ratio <= 1.0)) out.limit = dt;
        if (!ok) out.stop = dt;
    }
    std::printf("%s: energy rises from dt = %.2f, SimulationError from dt = %.2f\n", to_string(m).c_str(), out.limit,
                out.stop);
    return out;
}

TEST(StressStability, LimitsOfFixedStepIntegratorsAtPhi08) {
    const Limits euler = stability_limit(Method::euler);
    const Limits heun = stability_limit(Method::heun);
    const Limits rk4 = stability_limit(Method::rk4);
    for (const auto& [name, l] : {std::pair{"euler", euler}, std::pair{"heun", heun}, std::pair{"rk4", rk4}}) {
        RecordProperty(std::string(name) + "_limit", std::to_string(l.limit));
        RecordProperty(std::string(name) + "_stop", std::to_string(l.stop));
        EXPECT_LT(l.stop, 0.6) << name << ": the step guard never stopped the run";
        EXPECT_LE(l.limit, l.stop) << name;
    }
    // The paper's dt = 0.02 is well inside every limit; rk4 reaches furthest.
    EXPECT_GT(euler.limit, 0.03);
    EXPECT_GT(heun.limit, 0.03);
    EXPECT_GE(rk4.limit, heun.limit);
}

TEST(StressStability, EnginePastTheLimitStopsWithLastGoodState) {
    const auto dir = test::scratch_dir("past_limit");
    write_state(dir / "dense.xyz", dense_packing());
    const auto r = run_text(
        "[system]\nstate = \"" + (dir / "dense.xyz").string() +
            "\"\n[integrator]\nmethod = \"euler\"\ndt = 0.5\n[[stage]]\nprotocol = \"relax\"\nduration = 100\n",
        dir);
    ASSERT_EQ(r.summary.status.rfind("failed: ", 0), 0u) << r.summary.status;
    EXPECT_NE(r.summary.status.find("unstable step"), std::string::npos) << r.summary.status;
    const State last = read_state(dir / "last_good.xyz");
    EXPECT_TRUE(finite(last));
    EXPECT_EQ(last.size(), 64);
}

// Random positions with no rejection at phi = 0.9 relax without NaN, the energy falls
// overall; single Heun steps may raise it a little (chatter at parallel contacts).
TEST(StressViolent, HeavyOverlapAtPhi09Relaxes) {
    std::mt19937_64 rng(17);
    const StapleShape shape = stress::shape4();
    const double L = shape.box_side(64, 0.9);
    State s = test::random_state(shape, 64, L, L, rng);
    ForceField field(shape, 0.5);
    Integrator heun(Method::heun, field);
    Flow rest{0.0, 0.0, 0.0, s.L, 0.0};
    const double e0 = energy(s);
    double e_prev = e0, worst_rise = 0.0, worst_rel = 0.0;
    for (int n = 1; n <= 2500; ++n) {
        ASSERT_NO_THROW(heun.step(s, rest, 0.02, n * 0.02)) << "step " << n;
        const double e = energy(s);
        ASSERT_TRUE(std::isfinite(e));
        if (e - e_prev > worst_rise) {
            worst_rise = e - e_prev;
            worst_rel = worst_rise / e_prev;
        }
        e_prev = e;
    }
    ASSERT_TRUE(finite(s));
    std::printf("phi 0.9 overlap relax: energy %g -> %g per staple, largest single-step rise %g (relative %g)\n",
                e0 / 64, e_prev / 64, worst_rise / 64, worst_rel);
    RecordProperty("largest_step_rise_per_staple", std::to_string(worst_rise / 64));
    EXPECT_LT(e_prev, 0.5 * e0);
}

// Two staples: i's spine through j's spine (crossing axes), and one exactly on top of
// the other. Forces stay finite and the pair separates.
void separates(State s) {
    ForceField field(s.shape, 0.5);
    const ContactReport rep = field.report(s.position, s.theta, s.box());
    EXPECT_GT(rep.crossings, 0);
    for (int i = 0; i < 2; ++i) {
        EXPECT_TRUE(std::isfinite(rep.forces.force[i].x()) && std::isfinite(rep.forces.force[i].y()));
        EXPECT_TRUE(std::isfinite(rep.forces.torque[i]));
    }
    Integrator heun(Method::heun, field);
    Flow rest{0.0, 0.0, 0.0, s.L, 0.0};
    const double e0 = rep.energy;
    for (int n = 1; n <= 5000; ++n) ASSERT_NO_THROW(heun.step(s, rest, 0.02, n * 0.02));
    EXPECT_TRUE(finite(s));
    // They may end interlocked (nested U's) with some energy left, but not crossed.
    const ContactReport end = field.report(s.position, s.theta, s.box());
    EXPECT_EQ(end.crossings, 0);
    EXPECT_LT(end.energy, 0.5 * e0);
}

TEST(StressViolent, CrossingAxes) {
    State s;
    s.L = 30.0;
    s.position = {{0.0, 0.0}, {0.3, 0.2}};
    s.theta = {0.0, test::pi / 2};
    separates(s);
}

TEST(StressViolent, IdenticalStaples) {
    State s;
    s.L = 30.0;
    s.position = {{1.0, -2.0}, {1.0, -2.0}};
    s.theta = {0.7, 0.7};
    separates(s);
}

std::string system_rsa(int N, double phi, int seed) {
    return "[system]\nN = " + std::to_string(N) + "\nphi0 = " + std::to_string(phi) +
           "\nseed = " + std::to_string(seed) + "\n";
}

// Compression to phi = 0.95 and decompression back to 0.3 in one scene.
TEST(StressProtocol, CompressTo095AndBackTo03) {
    const auto dir = test::scratch_dir("compress095");
    const auto r = run_text(system_rsa(64, 0.2, 3) +
                                "[[stage]]\nprotocol = \"compress\"\nrate = 5e-3\nuntil_phi = 0.95\n"
                                "[[stage]]\nprotocol = \"relax\"\nduration = 10\n"
                                "[[stage]]\nprotocol = \"compress\"\nrate = -5e-3\nuntil_phi = 0.3\n",
                            dir, "columns = [\"t\", \"phi\", \"energy\", \"p\", \"z\"]\n");
    ASSERT_EQ(r.summary.status, "ok");
    EXPECT_NEAR(r.summary.final_state.packing_fraction(), 0.3, 1e-9);
    EXPECT_TRUE(finite(r.summary.final_state));
    const std::string rows = test::slurp(dir / "measurements.csv");
    EXPECT_EQ(rows.find("nan"), std::string::npos);
    // The row at the end of the first stage: phi = 0.95, jammed (p > 0, z > 3).
    std::istringstream in(rows);
    std::string line;
    std::getline(in, line);
    std::getline(in, line);
    std::getline(in, line);
    double t, phi, e, p, z;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &phi, &e, &p, &z), 5) << line;
    EXPECT_NEAR(phi, 0.95, 1e-9);
    EXPECT_GT(p, 0.0);
    EXPECT_GT(z, 3.0);
}

// Fast shear of a dense packing.
TEST(StressProtocol, FastShearAtRate01) {
    const auto dir = test::scratch_dir("fastshear");
    write_state(dir / "p.xyz", compressed(64, 0.6, 9));
    const auto r = run_text("[system]\nstate = \"" + (dir / "p.xyz").string() +
                                "\"\n[[stage]]\nprotocol = \"shear\"\nrate = 0.1\nstrain = 20\n",
                            dir, "every = 10\ncolumns = [\"t\", \"strain\", \"p\", \"z\", \"energy\"]\n");
    ASSERT_EQ(r.summary.status, "ok");
    EXPECT_NEAR(r.summary.final_state.strain, 20.0, 1e-9);
    EXPECT_TRUE(finite(r.summary.final_state));
    EXPECT_EQ(test::slurp(dir / "measurements.csv").find("nan"), std::string::npos);
}

// Shear to a strain of 1e4: the Lees-Edwards offset stays in [0, L) and the images stay
// exact (the force on a pair across the boundary is the same as at strain mod 1).
TEST(StressProtocol, ShearToStrain1e4) {
    const auto dir = test::scratch_dir("strain1e4");
    const auto r = run_text(system_rsa(4, 0.2, 2) + "[[stage]]\nprotocol = \"shear\"\nrate = 2.0\nstrain = 1e4\n", dir);
    ASSERT_EQ(r.summary.status, "ok");
    const State& s = r.summary.final_state;
    EXPECT_NEAR(s.strain, 1e4, 1e-6);
    const Box box = s.box();
    EXPECT_GE(box.shift(), 0.0);
    EXPECT_LT(box.shift(), box.L);
    EXPECT_TRUE(finite(s));
    for (const auto& r_i : s.position) {
        EXPECT_GE(r_i.x(), -0.5 * s.L);
        EXPECT_LT(r_i.x(), 0.5 * s.L);
    }
    // The same configuration at a strain of 1e4 + 0.3 and of 0.3 has the same forces.
    State a = s, b = s;
    a.strain = 1e4 + 0.3;
    b.strain = 0.3;
    a.position[1] = {0.0, 0.5 * s.L - 1.0};
    a.position[0] = {0.5, -0.5 * s.L + 1.5};
    b.position = a.position;
    ForceField fa(s.shape, 0.5), fb(s.shape, 0.5);
    const auto ra = fa.report(a.position, a.theta, a.box());
    const auto rb = fb.report(b.position, b.theta, b.box());
    ASSERT_EQ(ra.contacts.size(), rb.contacts.size());
    for (int i = 0; i < s.size(); ++i) EXPECT_LT((ra.forces.force[i] - rb.forces.force[i]).norm(), 1e-9);
}

// N = 1 and N = 2 in boxes just above the smallest allowed side (8.2111 for A = 4).
TEST(StressTinyBox, OneAndTwoStaplesJustAboveMinimum) {
    const StapleShape shape = stress::shape4();
    ASSERT_NEAR(shape.min_box, 8.21110, 1e-5);
    std::mt19937_64 rng(5);
    for (int n : {1, 2}) {
        for (int rep = 0; rep < 20; ++rep) {
            State s = test::random_state(shape, n, shape.min_box + 1e-3, shape.min_box, rng);
            ForceField field(shape, 0.5);
            Forces f;
            field.evaluate(s.position, s.theta, s.box(), f);
            if (n == 1) {
                EXPECT_EQ(f.force[0], Eigen::Vector2d::Zero());  // no contact with its own image
                EXPECT_EQ(f.torque[0], 0.0);
            }
            Integrator heun(Method::heun, field);
            Flow shear{0.0, 0.05, 0.0, s.L, 0.0};
            for (int k = 1; k <= 300; ++k) ASSERT_NO_THROW(heun.step(s, shear, 0.02, k * 0.02));
            EXPECT_TRUE(finite(s));
        }
    }
}

TEST(StressTinyBox, CompressionPastMinimumIsRefusedBeforeTheRun) {
    const auto dir = test::scratch_dir("pastmin");
    // N = 2 at phi 0.2: L = 11.98; phi 0.5 would need L = 7.58 < 8.2111.
    try {
        run_text(system_rsa(2, 0.2, 1) + "[[stage]]\nprotocol = \"compress\"\nrate = 1e-2\nuntil_phi = 0.5\n", dir);
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("below the smallest allowed"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("until_phi"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "final.xyz"));
}

long resident_kib() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
    return 0;
}

// N = 65,536 on an overlapping lattice: a few Heun steps, memory and time per step.
TEST(StressLarge, N65536FewSteps) {
    const long before = resident_kib();
    State s = stress::lattice(256, 7.5, 3);
    ASSERT_EQ(s.size(), 65536);
    ForceField field(s.shape, 0.5);
    Integrator heun(Method::heun, field);
    Flow shear{0.0, 1e-3, 0.0, s.L, 0.0};
    heun.step(s, shear, 0.02, 0.02);  // builds the neighbour list
    const long after = resident_kib();
    const auto t0 = std::chrono::steady_clock::now();
    const int steps = 5;
    for (int n = 2; n <= steps + 1; ++n) heun.step(s, shear, 0.02, n * 0.02);
    const double per_step = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
    EXPECT_TRUE(finite(s));
    const double bytes = 1024.0 * static_cast<double>(after - before) / s.size();
    std::printf(
        "N = 65536: %.0f bytes per staple (resident, state + neighbour list + work), %.1f ms per Heun step, "
        "%zu rod pairs listed\n",
        bytes, 1e3 * per_step, field.neighbours().size());
    RecordProperty("bytes_per_staple", std::to_string(bytes));
    RecordProperty("ms_per_step", std::to_string(1e3 * per_step));
    EXPECT_LT(bytes, 20000.0);
}

}  // namespace
}  // namespace staples
