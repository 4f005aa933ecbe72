// Minimize and quasistatic scenes (src/energy_run.hpp): their keys are checked with
// errors that name file, line and key, and a run writes the files docs/outputs.md lists.
#include "energy_run.hpp"
#include "error.hpp"
#include "helpers.hpp"
#include "io.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "stepper.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace staples {
namespace {

std::string error_of(const std::string& text) {
    try {
        parse_scene(text, "s.toml", ".");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

const char* base = "[system]\nN = 4\nphi0 = 0.1\n";

TEST(EnergyScene, ParsesTheStageAndTheMinimizer) {
    const Scene s =
        parse_scene(std::string(base) +
                        "[[stage]]\nprotocol = \"quasistatic\"\nphi_step = 0.02\nphi_tolerance = 1e-4\n"
                        "until_phi = 0.7\ndof = 2\n[minimizer]\nforce_tolerance = 1e-10\nmax_iterations = 99\n",
                    "s.toml", ".");
    ASSERT_EQ(s.stages.size(), 1u);
    EXPECT_EQ(s.stages[0].protocol, Protocol::quasistatic);
    EXPECT_EQ(*s.stages[0].phi_step, 0.02);
    EXPECT_EQ(*s.stages[0].phi_tolerance, 1e-4);
    EXPECT_EQ(*s.stages[0].until_phi, 0.7);
    EXPECT_EQ(*s.stages[0].dof, 2);
    EXPECT_EQ(s.minimizer.force_tolerance, 1e-10);
    EXPECT_EQ(s.minimizer.max_iterations, 99);
    EXPECT_EQ(s.minimizer.energy_tolerance, 1e-16);  // the default
    EXPECT_TRUE(is_energy_scene(s));
}

TEST(EnergyScene, BadKeysNameFileLineAndKey) {
    const std::string q = std::string(base) + "[[stage]]\nprotocol = \"quasistatic\"\n";
    EXPECT_EQ(error_of(q + "rate = 1e-3\n"), "s.toml:6: stage.0.rate: quasistatic takes no rate");
    EXPECT_EQ(error_of(std::string(base) + "[[stage]]\nprotocol = \"minimize\"\nphi_step = 0.01\n"),
              "s.toml:6: stage.0.phi_step: only a quasistatic stage takes this key");
    EXPECT_NE(error_of(q + "[[stage]]\nprotocol = \"relax\"\nduration = 1\n")
                  .find("stage.0.protocol: a quasistatic stage must be the scene's only stage"),
              std::string::npos);
    EXPECT_EQ(error_of(q + "phi_step = 0.5\n"), "s.toml:6: stage.0.phi_step: must be in (0, 0.1]");
    EXPECT_EQ(error_of(q + "phi_step = 0.01\nphi_tolerance = 0.02\n"),
              "s.toml:7: stage.0.phi_tolerance: must not exceed phi_step");
    EXPECT_EQ(error_of(q + "dof = 4\n"), "s.toml:6: stage.0.dof: must be 2 (disks) or 3 (bodies that turn)");
    EXPECT_EQ(error_of(q + "[minimizer]\nf_dec = 2\n"), "s.toml:7: minimizer.f_dec: must be in (0, 1)");
    EXPECT_NE(error_of(q + "[minimizer]\nforce_tolerence = 1\n")
                  .find("minimizer.force_tolerence: unknown key; did you mean `force_tolerance`?"),
              std::string::npos);
    EXPECT_NE(error_of(q + "[output]\nevery = 1.0\n")
                  .find("s.toml:7: output.every: not used by a minimize or quasistatic scene"),
              std::string::npos);
    EXPECT_NE(error_of(std::string(base) + "[[stage]]\nprotocol = \"relax\"\nduration = 1\n[minimizer]\ndt = 0.1\n")
                  .find("minimizer: only a minimize or quasistatic stage uses [minimizer]"),
              std::string::npos);
    EXPECT_EQ(error_of(std::string(base) + "[[stage]]\nprotocol = \"relax\"\nduration = 1\nphi_step = 0.01\n"),
              "s.toml:7: stage.0.phi_step: only a quasistatic or minimize stage takes this key");
}

TEST(EnergyScene, AMinimizeRunSeparatesTwoStaplesAndWritesItsFiles) {
    const auto dir = test::scratch_dir("energy_run");
    State s;
    s.shape = StapleShape::make(4.0, DragModel::thin_rod);
    s.L = 40.0;
    s.position = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(6.8, 0.0)};
    s.theta = {0.0, 0.5};
    write_state(dir / "pair.xyz", s);
    test::write_text(dir / "m.toml",
                     "[system]\nstate = \"pair.xyz\"\n[[stage]]\nprotocol = \"minimize\"\n[output]\ndir = \"out\"\n");
    Scene scene = load_scene(dir / "m.toml");
    RunOptions options;
    const RunSummary summary = run_scene(scene, options);
    EXPECT_EQ(summary.status, "ok");
    // measurements.csv: the header, the state as given, the minimised state.
    std::istringstream csv(test::slurp(dir / "out" / "measurements.csv"));
    std::string header, start, end, extra;
    std::getline(csv, header);
    std::getline(csv, start);
    std::getline(csv, end);
    EXPECT_FALSE(std::getline(csv, extra));
    EXPECT_EQ(header.rfind("trial,phi,L,jammed,energy,p,", 0), 0u) << header;
    EXPECT_NE(start.find(",start,"), std::string::npos) << start;
    const nlohmann::json j = nlohmann::json::parse(test::slurp(dir / "out" / "summary.json"));
    EXPECT_EQ(j["protocol"], "minimize");
    EXPECT_GT(j["start"]["energy_per_particle"].get<double>(), 1e-3);
    EXPECT_LT(j["minimized"]["energy_per_particle"].get<double>(), 1e-16);
    EXPECT_GT(j["minimized"]["iterations"].get<long>(), 0);
    EXPECT_EQ(j["minimized"]["z_isostatic"], 6);
    // final.xyz is the minimised state: its energy, recomputed, is zero to the threshold.
    const State f = read_state(dir / "out" / "final.xyz");
    EXPECT_LT(test::brute_force(f).energy / 2, 1e-16);
    const nlohmann::json m = nlohmann::json::parse(test::slurp(dir / "out" / "manifest.json"));
    EXPECT_TRUE(m["complete"].get<bool>());
    // The manifest lists exactly the files this run noted in its own set (no checkpoint).
    EXPECT_EQ(m["files"],
              nlohmann::json::array({"final.xyz", "manifest.json", "measurements.csv", "scene.toml", "summary.json"}));
    // The same run again is complete: nothing to do.
    RunOptions again;
    again.overwrite = false;
    EXPECT_EQ(run_scene(scene, again).status, "complete");
    // A scene that cannot be time-stepped says so when asked for its legs.
    try {
        scene_legs(scene, s);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(
            std::string(e.what()).find("stage.0.protocol: a minimize or quasistatic stage is no time integration"),
            std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace staples
