// The shear cross-checks of issue 26 against hand-computed configurations: the overlap
// distribution, R-hat's split into its shape part and the rest, the collision part of the
// rotation from the torques and from the antisymmetric stress, omega-bar from the
// unwrapped angles (a rigid rotation by more than pi across the window, and an isolated
// staple over two turns), and a checkpoint of the layout before them loading.
#include "error.hpp"
#include "forces.hpp"
#include "io.hpp"
#include "observables.hpp"
#include "observables_fabric.hpp"
#include "observables_overlaps.hpp"
#include "observables_rotation.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "state_checks.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

using namespace staples;
namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;

namespace {

// Staple j of a back-to-back pair (as tests/engine/test_cli.cpp's two_staples): staple 0 at
// `at` with angle `turn`, staple 1 upside down above it (in its frame) at a gap `gap`
// between the spines and between the barbs' ends. Three contacts of overlap 1 - gap.
void add_pair(State& s, Eigen::Vector2d at, double turn, double gap) {
    const double c = s.shape.offset;
    s.position.push_back(at);
    s.theta.push_back(turn);
    s.position.push_back(at + rotation(turn) * Eigen::Vector2d(0, 2 * c + gap));
    s.theta.push_back(turn + pi);
}

ContactReport report_of(const State& s) {
    ForceField field(s.shape, 0.5);
    return field.report(s.position, s.theta, s.box());
}

}  // namespace

TEST(ShearChecks, OverlapFractionsOfTwoPairs) {
    State s;
    s.L = 60;
    add_pair(s, {0, 0}, 0.0, 0.6);    // overlaps 0.4
    add_pair(s, {25, 0}, 0.0, 0.85);  // overlaps 0.15
    const ContactReport r = report_of(s);
    ASSERT_EQ(r.contacts.size(), 6u);
    EXPECT_NEAR(r.max_overlap, 0.4, 1e-12);
    EXPECT_DOUBLE_EQ(overlap_fraction(r, 0.1), 1.0);
    EXPECT_DOUBLE_EQ(overlap_fraction(r, 0.3), 0.5);
    EXPECT_DOUBLE_EQ(overlap_fraction(r, 0.5), 0.0);
    EXPECT_DOUBLE_EQ(overlap_fraction(ContactReport{}, 0.1), 0.0);
    EXPECT_EQ(overlap_column(0.3), "overlap_gt_0.3");
    EXPECT_EQ(overlap_column_threshold("overlap_gt_0.5").value_or(0), 0.5);
    EXPECT_FALSE(overlap_column_threshold("overlap_gt_0.2"));
    const StateChecks c = state_checks(s, r);
    EXPECT_DOUBLE_EQ(c.overlap_fraction[1], 0.5);
}

// Pair A (angles 0, pi), pair B = pair A turned by 90 degrees, and two staples alone at
// angle 0. Each touching staple's three arms end at (0, a), (+-3, a) in its body frame,
// a = c + 0.3, so b_i = beta = -1 + 2 (9 - a^2) / (9 + a^2) (real) for the four of them
// and 0 for the two alone. With N = 6: <e^{2 i theta}> = (2 - 2 + 2)/6 = 1/3,
// <b> = 4 beta / 6, D = (beta + beta - beta - beta)/6 = 0, so the shape part is
// 2 beta / 9 along 0 degrees and the rest -2 beta / 9 (along 90 degrees).
TEST(ShearChecks, FabricSplitOfKnownContacts) {
    State s;
    s.L = 60;
    add_pair(s, {0, 0}, 0.0, 0.6);
    add_pair(s, {25, 0}, pi / 2, 0.6);
    s.position.push_back({0, 25});
    s.theta.push_back(0.0);
    s.position.push_back({25, 25});
    s.theta.push_back(2 * pi);  // unwrapped: the same orientation
    const ContactReport r = report_of(s);
    ASSERT_EQ(r.contacts.size(), 6u);
    const double a = s.shape.offset + 0.3;
    const double beta = -1 + 2 * (9 - a * a) / (9 + a * a);
    ASSERT_GT(beta, 0.1);
    const FabricSplit f = fabric_split(r, s.theta);
    EXPECT_NEAR(std::abs(f.total), 0.0, 1e-12);
    EXPECT_NEAR(f.order2.real(), 1.0 / 3, 1e-12);
    EXPECT_NEAR(f.order2.imag(), 0.0, 1e-12);
    EXPECT_NEAR(f.body.real(), 4 * beta / 6, 1e-12);
    EXPECT_NEAR(f.body.imag(), 0.0, 1e-12);
    EXPECT_NEAR(f.shape.real(), 2 * beta / 9, 1e-12);
    EXPECT_NEAR(f.rest.real(), -2 * beta / 9, 1e-12);
    // D is R-hat's traceless part.
    const FabricTensors t = fabric_tensors(r, s.size());
    EXPECT_NEAR(f.total.real(), t.unit(0, 0) - t.unit(1, 1), 1e-12);
    EXPECT_NEAR(f.total.imag(), 2 * t.unit(0, 1), 1e-12);
    const StateChecks c = state_checks(s, r);
    EXPECT_NEAR(c.shape.dlambda, 2 * beta / 9, 1e-12);
    EXPECT_NEAR(c.shape.angle, 0.0, 1e-9);
    EXPECT_NEAR(c.rest.dlambda, 2 * beta / 9, 1e-12);
    EXPECT_NEAR(std::remainder(c.rest.angle - pi / 2, pi), 0.0, 1e-9);  // +-90 degrees: one axis
    EXPECT_NEAR(c.order2_S, 1.0 / 3, 1e-12);

    // Turning everything by alpha turns D, the shape part and the rest by alpha; <b> stays.
    State turned = s;
    const double alpha = 0.4;
    for (int i = 0; i < turned.size(); ++i) {
        turned.position[i] = rotation(alpha) * s.position[i];
        turned.theta[i] += alpha;
    }
    turned.L = 200;  // room for the turned positions without images
    const FabricSplit g = fabric_split(report_of(turned), turned.theta);
    EXPECT_NEAR(std::abs(g.body - f.body), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(g.shape - f.shape * std::polar(1.0, 2 * alpha)), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(g.rest - f.rest * std::polar(1.0, 2 * alpha)), 0.0, 1e-12);
    EXPECT_NEAR(amplitude_anisotropy(g.shape).angle, alpha, 1e-9);
}

// sum_i tau_i = -L^2 (P_xy - P_yx): the collision part of the rotation from the torques
// and from the antisymmetric stress agree for a tilted, torqued pair.
TEST(ShearChecks, CollisionPartFromAntisymmetricStress) {
    State s;
    s.L = 30;
    s.position = {{0, 0}, {0.7, 2 * s.shape.offset + 0.2}};
    s.theta = {0.0, pi + 0.25};
    const ContactReport r = report_of(s);
    ASSERT_GT(r.contacts.size(), 0u);
    const StateChecks c = state_checks(s, r);
    EXPECT_GT(std::abs(c.elastic_rate), 1e-3);
    EXPECT_NEAR(c.elastic_rate_from_stress, c.elastic_rate, 1e-12 * (1 + std::abs(c.elastic_rate)));
    EXPECT_NEAR(c.antisymmetric_stress * 2 * s.L * s.L, -(r.forces.torque[0] + r.forces.torque[1]), 1e-12);
}

namespace {

// Drives the observables writer by hand: `frames` instants of staples far apart (no
// contacts) turned rigidly, theta_i(t) = theta_i(0) + omega t, at shear rate `rate`.
nlohmann::json rigid_rotation(const fs::path& out, double omega, double rate, const std::vector<double>& times,
                              std::string* saved = nullptr) {
    fs::remove_all(out);
    fs::create_directories(out);
    const std::string text =
        "[system]\nN = 4\nphi0 = 0.01\n[[stage]]\nprotocol = \"shear\"\nrate = 1e-3\nstrain = 1\n"
        "[output]\ndir = \"" +
        out.string() + "\"\n[observables]\nevery = 0\nselect = [\"omega\", \"fabric\"]\n";
    const Scene scene = parse_scene(text, "rigid.toml", ".");
    auto w = make_observables(*scene.observables, scene);
    w->begin(false);
    State s;
    s.L = 200;
    const std::vector<double> theta0 = {0.1, 1.0, 2.5, -0.7};
    for (int i = 0; i < 4; ++i) s.position.push_back({-60.0 + 40 * i, 0.0});
    ForceField field(s.shape, 0.5);
    ContactReport rep;
    for (double t : times) {
        s.time = t;
        s.theta.clear();
        for (double a : theta0) s.theta.push_back(a + omega * t);
        rep = field.report(s.position, s.theta, s.box());
        Instant in{s, Moment{}, rate};
        in.report = &rep;
        w->write(in);
        if (saved && t == times[times.size() / 2]) {
            std::ostringstream o;
            w->save(o);
            *saved = o.str();
        }
    }
    Instant last{s, Moment{}, rate};
    last.report = &rep;
    w->finish(last);
    std::ifstream j(out / "observables.json");
    return nlohmann::json::parse(j);
}

}  // namespace

// omega = -0.5 over t = 0 ... 10: a rotation by 5 rad across the window, and one interval
// of 8 rad (more than pi) between two samples; the unwrapped estimate is omega exactly.
// The sampled theta-dot of staples without contacts is -gamma-dot <f> instead: the two
// estimators measure different things when the angles are driven by hand.
TEST(ShearChecks, UnwrappedOmegaOfRigidRotation) {
    const double omega = -0.5, rate = 0.1;
    const fs::path out = fs::path(STAPLES_TEST_TMP) / "rigid";
    const nlohmann::json j = rigid_rotation(out, omega, rate, {0, 0.5, 1, 2, 10});
    EXPECT_NEAR(j["mean_rate_unwrapped"].get<double>(), omega, 1e-13);
    EXPECT_NEAR(j["omega_bar_unwrapped_over_rate"].get<double>(), std::abs(omega) / rate, 1e-12);
    EXPECT_EQ(j["unwrapped_intervals"].get<long>(), 4);
    EXPECT_NEAR(j["unwrapped_time"].get<double>(), 10.0, 1e-12);
    EXPECT_GT(std::abs(j["mean_rate"].get<double>() - omega), 0.3);
    // No contacts: nothing from the torques or the stress.
    EXPECT_NEAR(j["elastic_over_rate"].get<double>(), 0.0, 1e-15);
    EXPECT_NEAR(j["elastic_from_stress_over_rate"].get<double>(), 0.0, 1e-15);
    EXPECT_TRUE(j.contains("fabric_shape_angle_deg"));
    EXPECT_TRUE(j.contains("fabric_rest_dlambda"));
}

// A checkpoint record of the layout before the angle increments (what the current main
// writes: the same tokens without the tagged section at the end) loads; the unwrapped
// estimate then covers the samples after the resume only.
TEST(ShearChecks, ObservablesCheckpointOfTheOldLayoutLoads) {
    const fs::path out = fs::path(STAPLES_TEST_TMP) / "old_layout";
    std::string saved;
    rigid_rotation(out, -0.5, 0.1, {0, 1, 2, 3, 4, 5, 6}, &saved);
    const auto at = saved.find("angle-increments");
    ASSERT_NE(at, std::string::npos);
    const std::string old = saved.substr(0, at);

    const std::string text =
        "[system]\nN = 4\nphi0 = 0.01\n[[stage]]\nprotocol = \"shear\"\nrate = 1e-3\nstrain = 1\n"
        "[output]\ndir = \"" +
        out.string() + "\"\n[observables]\nevery = 0\nselect = [\"omega\", \"fabric\"]\n";
    const Scene scene = parse_scene(text, "rigid.toml", ".");
    for (const std::string& record : {saved, old}) {
        auto w = make_observables(*scene.observables, scene);
        std::istringstream in(record);
        EXPECT_NO_THROW(w->load(in));
    }
    // Garbage after the old layout is refused.
    auto w = make_observables(*scene.observables, scene);
    std::istringstream bad(old + " no-such-section 1");
    EXPECT_THROW(w->load(bad), InputError);
}

// One staple alone over exactly two turns: omega-bar from the unwrapped angle (a rotation
// by 4 pi across the window) is the isolated ratio sqrt(1 - C^2)/2, as the sampled one.
TEST(ShearChecks, IsolatedStapleUnwrappedOmega) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    const double ratio = shape.isolated_rotation_ratio();
    const double strain = 2 * (2 * pi / ratio);
    const fs::path out = fs::path(STAPLES_TEST_TMP) / "isolated_unwrap";
    fs::remove_all(out);
    std::ostringstream text;
    text.precision(17);
    text << "[system]\nN = 1\nphi0 = 0.01\nseed = 3\n"
         << "[[stage]]\nprotocol = \"shear\"\nrate = 0.05\nstrain = " << strain << "\n"
         << "[output]\ndir = \"" << out.string() << "\"\nevery = 0\n"
         << "[observables]\nevery = 0\nduring = \"shear\"\nselect = [\"omega\"]\n";
    const Scene scene = parse_scene(text.str(), "isolated.toml", ".");
    RunOptions options;
    ASSERT_EQ(run_scene(scene, options).status, "ok");
    std::ifstream f(out / "observables.json");
    const auto j = nlohmann::json::parse(f);
    // The window runs from the first sample (one step in) to the end: 2 dt short of two turns.
    EXPECT_NEAR(j["omega_bar_unwrapped_over_rate"].get<double>(), ratio, 2e-4);
    EXPECT_NEAR(j["omega_bar_over_rate"].get<double>(), ratio, 2e-4);
}

// omega-bar from the steps that reached the samples (observables.json's mean_rate_step):
// sampled at every step, the mean of the steps' rates is the change of theta over the run
// divided by its time, to rounding, however far the instantaneous rate at the sampled
// states is from the rate the integrator moved the staple at. With theta_dot = "step" the
// rotation observables' own theta-dot is the step's rate. One staple alone from a known
// angle, Heun at dt = 0.05.
TEST(ShearChecks, StepRatesAddUpToTheChangeOfTheta) {
    const fs::path out = fs::path(STAPLES_TEST_TMP) / "step_rates";
    fs::remove_all(out);
    fs::create_directories(out);
    const double theta0 = 0.3;
    {
        std::ofstream f(out / "start.xyz");
        f << "1\nLattice=\"50 0 0 0 50 0 0 0 1\" Origin=\"-25 -25 -0.5\" pbc=\"T T F\" "
             "Properties=species:S:1:pos:R:3:theta:R:1 Time=0 Strain=0 A=4 D=1 Drag=thin_rod\n"
             "X 1 2 0 0.3\n";
    }
    auto run = [&](const std::string& theta_dot) {
        const fs::path dir = out / theta_dot;
        const std::string text =
            "[system]\nstate = \"start.xyz\"\n[integrator]\nmethod = \"heun\"\ndt = 0.05\n"
            "[[stage]]\nprotocol = \"shear\"\nrate = 0.05\nstrain = 3\n"
            "[output]\ndir = \"" +
            dir.string() +
            "\"\nevery = 0\n"
            "[observables]\nevery = 0\nduring = \"shear\"\nselect = [\"omega\"]\ntheta_dot = \"" +
            theta_dot + "\"\n";
        const Scene scene = parse_scene(text, (out / "step.toml").string(), out);
        RunOptions options;
        EXPECT_EQ(run_scene(scene, options).status, "ok");
        std::ifstream f(dir / "observables.json");
        return std::pair{nlohmann::json::parse(f), read_state(dir / "final.xyz")};
    };
    const auto [j, last] = run("state");
    ASSERT_EQ(last.size(), 1);
    const double exact = (last.theta[0] - theta0) / last.time;
    EXPECT_NEAR(j["mean_rate_step"].get<double>(), exact, 1e-12 * std::abs(exact));
    EXPECT_NEAR(j["omega_bar_step_over_rate"].get<double>(), std::abs(exact) / 0.05, 1e-11);
    // The instantaneous rates at the sampled states average to something else.
    EXPECT_GT(std::abs(j["mean_rate"].get<double>() - exact), 1e-9);
    const auto [js, same] = run("step");
    EXPECT_EQ(same.theta[0], last.theta[0]);  // the estimator changes no step
    EXPECT_NEAR(js["mean_rate"].get<double>(), exact, 1e-12 * std::abs(exact));
    EXPECT_NEAR(js["omega_bar_over_rate"].get<double>(), std::abs(exact) / 0.05, 1e-11);
    // Per staple too (what c_omega correlates): the staple turns one way throughout.
    EXPECT_NEAR(js["mean_abs_rate_over_rate"].get<double>(), std::abs(exact) / 0.05, 1e-11);
}

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

// `staples eval` on the two pairs of OverlapFractionsOfTwoPairs written as a state file,
// and --all-frames on a trajectory of that frame twice: the overlap fractions, the
// identity of the collision part's two forms, and R-hat's split (both pairs at angle 0:
// S_2 = 1, so the shape part is all of D and the rest 0).
TEST(ShearChecks, EvalPrintsOverlapsAndFabricSplit) {
    const fs::path dir = fs::path(STAPLES_TEST_TMP) / "eval_checks";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const double c = 8.0 / 7.0;
    std::ostringstream frame;
    frame.precision(17);
    frame << "4\nLattice=\"60 0 0 0 60 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1 Time=2.5 Strain=0 A=4 D=1 "
             "Drag=thin_rod\n"
          << "St 0 0 0 0\nSt 0 " << 2 * c + 0.6 << " 0 " << pi << "\n"
          << "St 25 0 0 0\nSt 25 " << 2 * c + 0.85 << " 0 " << pi << "\n";
    std::ofstream(dir / "two.xyz") << frame.str();
    std::ofstream(dir / "traj.xyz") << frame.str() << frame.str();
    const std::string cmd = "'" STAPLES_BIN "' eval '" + (dir / "two.xyz").string() + "' > '" +
                            (dir / "one.json").string() + "' && '" STAPLES_BIN "' eval '" +
                            (dir / "traj.xyz").string() + "' --all-frames --scalars > '" +
                            (dir / "all.jsonl").string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const auto j = nlohmann::json::parse(slurp(dir / "one.json"));
    EXPECT_DOUBLE_EQ(j["overlap_gt_0.1"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(j["overlap_gt_0.3"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(j["overlap_gt_0.5"].get<double>(), 0.0);
    EXPECT_NEAR(j["max_overlap"].get<double>(), 0.4, 1e-12);
    EXPECT_NEAR(j["time"].get<double>(), 2.5, 0);
    EXPECT_NEAR(j["mean_theta"].get<double>(), pi / 2, 1e-15);
    EXPECT_NEAR(j["elastic_rate_from_stress"].get<double>(), j["elastic_rate"].get<double>(), 1e-14);
    EXPECT_NEAR(j["S2"].get<double>(), 1.0, 1e-12);
    const auto& f = j["fabric"];
    EXPECT_NEAR(f["shape_dlambda"].get<double>(), f["dlambda"].get<double>(), 1e-12);
    EXPECT_NEAR(f["rest_dlambda"].get<double>(), 0.0, 1e-12);
    EXPECT_TRUE(j.contains("torque"));

    std::istringstream lines(slurp(dir / "all.jsonl"));
    int frames = 0;
    for (std::string line; std::getline(lines, line); ++frames) {
        const auto k = nlohmann::json::parse(line);
        EXPECT_FALSE(k.contains("torque"));
        EXPECT_DOUBLE_EQ(k["overlap_gt_0.3"].get<double>(), 0.5);
    }
    EXPECT_EQ(frames, 2);
}

// The overlap columns are opt-in: not among the default columns (default outputs stay as
// they were), accepted by name, and a near miss is named.
TEST(ShearChecks, OverlapColumnsAreOptIn) {
    const std::string base = "[system]\nN = 4\nphi0 = 0.01\n[[stage]]\nprotocol = \"relax\"\nduration = 1\n[output]\n";
    const Scene plain = parse_scene(base, "plain.toml", ".");
    for (const std::string& c : plain.columns) EXPECT_EQ(c.find("overlap_gt"), std::string::npos) << c;
    const Scene asked =
        parse_scene(base + "columns = [\"t\", \"overlap_gt_0.3\", \"max_overlap\"]\n", "asked.toml", ".");
    EXPECT_EQ(asked.columns, (std::vector<std::string>{"t", "overlap_gt_0.3", "max_overlap"}));
    EXPECT_TRUE(asked.needs_contacts());
    try {
        parse_scene(base + "columns = [\"overlap_gt_0.4\"]\n", "bad.toml", ".");
        FAIL() << "accepted an unknown column";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("bad.toml:8"), std::string::npos) << m;
        EXPECT_NE(m.find("output.columns"), std::string::npos) << m;
        EXPECT_NE(m.find("did you mean `overlap_gt_0."), std::string::npos) << m;
    }
}
