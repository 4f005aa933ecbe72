// Issue 16, library side: the manifest and --overwrite's removals, the key table against
// the parser, the nearest-key suggestion, checkpoint checksums.
#include "checkpoint.hpp"
#include "error.hpp"
#include "helpers.hpp"
#include "io.hpp"
#include "output_dir.hpp"
#include "scene.hpp"
#include "scene_keys.hpp"

#include <gtest/gtest.h>

namespace staples {
namespace {

namespace fs = std::filesystem;

TEST(OutputDir, RemovesOnlyTheManifestsFilesAndFrames) {
    const auto dir = test::scratch_dir("outdir_remove");
    const fs::path run = dir / "run";
    fs::create_directories(run / "frames");
    for (const char* f : {"measurements.csv", "trajectory.xyz", "frames/f_00000.png", "frames/f_00020.png",
                          "frames/notes.txt", "mine.txt", "final.xyz.tmp"})
        test::write_text(run / f, "x");
    test::write_text(dir / "outside.txt", "x");
    Manifest m;
    m.identity = {"0123", 1, "scene.toml"};
    m.files = {"measurements.csv", "trajectory.xyz", "final.xyz", "../outside.txt", "/etc/passwd"};
    m.patterns = {"frames/f_%05d.png"};
    write_manifest(run, m);
    const auto back = read_manifest(run);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->identity.hash, "0123");
    EXPECT_EQ(back->patterns, m.patterns);
    EXPECT_EQ(remove_run_files(run, *back), 6);  // 2 files, 1 leftover .tmp, 2 frames, the manifest
    EXPECT_FALSE(fs::exists(run / "measurements.csv"));
    EXPECT_FALSE(fs::exists(run / "trajectory.xyz"));
    EXPECT_FALSE(fs::exists(run / "final.xyz.tmp"));
    EXPECT_FALSE(fs::exists(run / "frames/f_00020.png"));
    EXPECT_FALSE(fs::exists(run / manifest_name));
    EXPECT_TRUE(fs::exists(run / "frames/notes.txt"));
    EXPECT_TRUE(fs::exists(run / "mine.txt"));
    EXPECT_TRUE(fs::exists(dir / "outside.txt")) << "a manifest entry outside the directory was removed";

    // What the new run has opened stays, and so do the directories it writes into.
    fs::create_directories(run / "frames");
    for (const char* f : {"movie.mp4", "old.mp4", "frames/f_00003.png"}) test::write_text(run / f, "x");
    Manifest again;
    again.files = {"movie.mp4", "old.mp4"};
    again.patterns = {"frames/f_%05d.png"};
    fs::remove(run / "frames/notes.txt");
    remove_run_files(run, again, {"movie.mp4"}, {"frames/f_%05d.png"});
    EXPECT_TRUE(fs::exists(run / "movie.mp4"));
    EXPECT_FALSE(fs::exists(run / "old.mp4"));
    EXPECT_FALSE(fs::exists(run / "frames/f_00003.png"));
    EXPECT_TRUE(fs::is_directory(run / "frames")) << "the new run's frame directory was removed";
}

TEST(OutputDir, ClaimRefusesAnotherRunAndReportsTheSameOne) {
    const auto dir = test::scratch_dir("outdir_claim");
    const fs::path run = dir / "run";
    const RunIdentity a{"aaaa", 1, "a.toml"}, b{"bbbb", 2, "b.toml"};
    EXPECT_EQ(claim_output_dir(run, a, false, "--out").claim, Claim::fresh);
    EXPECT_FALSE(fs::exists(run)) << "claiming must not create the directory";
    fs::create_directories(run);
    test::write_text(run / "checkpoint", "x");
    Manifest m;
    m.identity = a;
    m.files = {"checkpoint"};
    write_manifest(run, m);
    try {
        claim_output_dir(run, b, false, "--out");
        ADD_FAILURE() << "another run's directory was accepted";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind("--out: ", 0), 0u) << msg;
        EXPECT_NE(msg.find("another run"), std::string::npos) << msg;
    }
    EXPECT_THROW(claim_output_dir(run, a, false, "--out"), InputError);  // unfinished, has a checkpoint
    m.complete = true;
    write_manifest(run, m);
    EXPECT_EQ(claim_output_dir(run, a, false, "--out").claim, Claim::same_complete);
    const ClaimResult over = claim_output_dir(run, b, true, "--out");
    EXPECT_EQ(over.claim, Claim::fresh);
    ASSERT_TRUE(over.remove);
    EXPECT_TRUE(fs::exists(run / "checkpoint")) << "claiming removes nothing itself";
    remove_run_files(run, *over.remove);
    EXPECT_FALSE(fs::exists(run / "checkpoint"));
    // A directory of an older staples (outputs, no manifest): refused, then removed.
    test::write_text(run / "summary.json", "{}");
    EXPECT_THROW(claim_output_dir(run, a, false, "--out"), InputError);
    const ClaimResult legacy = claim_output_dir(run, a, true, "--out");
    ASSERT_TRUE(legacy.remove);
    remove_run_files(run, *legacy.remove);
    EXPECT_FALSE(fs::exists(run / "summary.json"));
}

// The files a run wrote are noted in that run's own set, not in the process: two sets
// see only their own files, a write without a set notes nothing, and take() gives the
// paths inside the directory (relative, sorted) once.
TEST(OutputDir, EachRunNotesItsFilesInItsOwnSet) {
    const auto dir = test::scratch_dir("outdir_outputs");
    const fs::path a = dir / "a", b = dir / "b";
    fs::create_directories(a / "sub");
    fs::create_directories(b);
    OutputSet first, second;
    write_file_atomic(first, a / "summary.json", "{}\n", true);
    write_file_atomic(first, a / "sub" / "x.csv", "x\n");
    write_file_atomic(second, b / "summary.json", "{}\n");
    write_file_atomic(a / "plain.txt", "not noted\n");
    first.note(dir / "outside.txt");
    EXPECT_EQ(second.take(a), std::vector<std::string>{});
    EXPECT_EQ(first.take(a), (std::vector<std::string>{"sub/x.csv", "summary.json"}));
    EXPECT_EQ(first.take(a), std::vector<std::string>{});  // taken once
    EXPECT_EQ(first.take(dir), std::vector<std::string>{"outside.txt"});
    EXPECT_EQ(second.take(b), std::vector<std::string>{"summary.json"});
}

TEST(OutputDir, PatternMatching) {
    EXPECT_TRUE(matches_pattern("frames/f_%05d.png", "f_00012.png"));
    EXPECT_TRUE(matches_pattern("f_%d.png", "f_123456.png"));
    EXPECT_FALSE(matches_pattern("f_%05d.png", "f_0001a.png"));
    EXPECT_FALSE(matches_pattern("f_%05d.png", "g_00012.png"));
    EXPECT_FALSE(matches_pattern("f_%05d.png", "f_.png"));
    EXPECT_FALSE(matches_pattern("f_%05d.png", "f_00012.png.bak"));
}

TEST(SceneKeys, EveryDocumentedKeyIsAcceptedAndNoOtherIs) {
    // Each key of the table reaches the parser's checks of its value (never "unknown key");
    // any key outside the table is unknown. Together with the doc test (docs/scenes.md is
    // the table's text) every key the parser accepts is documented.
    const std::string base = "[system]\nN = 4\nphi0 = 0.1\n[[stage]]\nprotocol = \"relax\"\nduration = 1\n";
    for (const char* section : {"system", "integrator", "neighbours", "stage", "output"}) {
        for (const std::string& key : section_keys(section)) {
            const std::string path =
                std::string(section) == "stage" ? "stage.0." + key : std::string(section) + "." + key;
            SCOPED_TRACE(path);
            try {
                (void)parse_scene(base, "scene.toml", ".", {path + "=[{}]"});  // a value of the wrong type
            } catch (const InputError& e) {
                EXPECT_EQ(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
            }
        }
        const std::string bogus = std::string(section) == "stage" ? "stage.0.bogus" : std::string(section) + ".bogus";
        EXPECT_THROW((void)parse_scene(base, "scene.toml", ".", {bogus + "=1"}), InputError) << bogus;
    }
    for (const SceneKey& k : scene_keys()) {
        EXPECT_NE(std::string(k.type), "") << k.name;
        EXPECT_NE(std::string(k.meaning), "") << k.name;
        EXPECT_NE(scene_keys_markdown().find("| `" + std::string(k.name) + "` |"), std::string::npos) << k.name;
    }
}

TEST(SceneKeys, NearestKey) {
    EXPECT_EQ(nearest("sed", {"N", "A", "drag", "phi0", "seed", "state"}), "seed");
    EXPECT_EQ(nearest("n", {"N", "A"}), "N");
    EXPECT_EQ(nearest("trajectory_evry", section_keys("output")), "trajectory_every");
    EXPECT_EQ(nearest("xyzzy", section_keys("output")), "");
    EXPECT_EQ(did_you_mean("protocl", section_keys("stage")), "; did you mean `protocol`?");
}

TEST(CheckpointChecksum, DetectsTruncationAndFlips) {
    Checkpoint c;
    c.scene_hash = "0000000000000001";
    c.method = "heun";
    c.state.shape = StapleShape::make(4.0, DragModel::thin_rod);
    c.state.L = 20;
    c.state.position = {{1.0, 2.0}};
    c.state.theta = {0.5};
    const std::string text = format_checkpoint(c);
    EXPECT_EQ(checkpoint_damage(text), "");
    EXPECT_NO_THROW((void)parse_checkpoint(text, "ck"));
    EXPECT_NE(checkpoint_damage(text.substr(0, text.size() - 30)), "");
    for (std::size_t at : {std::size_t(25), text.size() / 2, text.size() - 40}) {
        std::string bad = text;
        bad[at] = static_cast<char>(bad[at] ^ 0x04);
        EXPECT_NE(checkpoint_damage(bad), "") << at;
        EXPECT_THROW((void)parse_checkpoint(bad, "ck"), InputError) << at;
    }
}

}  // namespace
}  // namespace staples
