// Issue 16: an output directory belongs to one run (manifest, --overwrite, nothing
// written before validation), the command line's errors and exit codes, progress lines
// off a terminal, Ctrl-C, damaged checkpoints, and the scene-key documentation.
#include "helpers.hpp"
#include "io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

namespace staples {
namespace {

namespace fs = std::filesystem;

struct Result {
    int code;
    std::string out, err;
};

Result run(const fs::path& dir, const std::string& args) {
    const std::string cmd =
        "cd '" + dir.string() + "' && '" STAPLES_BIN "' " + args + " > stdout.txt 2> stderr.txt < /dev/null";
    const int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = test::slurp(dir / "stdout.txt");
    r.err = test::slurp(dir / "stderr.txt");
    return r;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

// A short run: 4 staples relaxing for t = 1, with a trajectory when asked.
std::string small_scene(bool trajectory) {
    return std::string(
               "[system]\nN = 4\nphi0 = 0.1\nseed = 1\n[[stage]]\nprotocol = \"relax\"\nduration = 1\n"
               "[output]\ndir = \"out\"\nevery = 0.5\n") +
           (trajectory ? "trajectory_every = 0.25\n" : "");
}

TEST(RunDir, SecondRunWithAnotherSeedIsRefusedAndOverwriteRemovesStaleFiles) {
    const auto dir = test::scratch_dir("rundir");
    test::write_text(dir / "scene.toml", small_scene(true));
    ASSERT_EQ(run(dir, "run scene.toml --quiet").code, 0);
    ASSERT_TRUE(fs::exists(dir / "out/trajectory.xyz"));
    ASSERT_TRUE(fs::exists(dir / "out/manifest.json"));
    const std::string first_summary = test::slurp(dir / "out/summary.json");
    const std::string first_scene = test::slurp(dir / "out/scene.toml");

    // Another seed, no trajectory: refused, exit 1, one line; nothing of the first run touched.
    test::write_text(dir / "scene.toml", small_scene(false));
    Result r = run(dir, "run scene.toml --quiet --set system.seed=2");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("staples: error: ", 0), 0u) << r.err;
    EXPECT_TRUE(contains(r.err, "another run")) << r.err;
    EXPECT_TRUE(contains(r.err, "--overwrite")) << r.err;
    EXPECT_TRUE(contains(r.err, "seed 2")) << r.err;
    EXPECT_EQ(test::slurp(dir / "out/summary.json"), first_summary);
    EXPECT_EQ(test::slurp(dir / "out/scene.toml"), first_scene);

    // A file of the user's own in the directory is not the run's: --overwrite keeps it.
    test::write_text(dir / "out/notes.txt", "mine\n");
    r = run(dir, "run scene.toml --quiet --set system.seed=2 --overwrite");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out/trajectory.xyz")) << "the first run's trajectory stayed behind";
    EXPECT_TRUE(fs::exists(dir / "out/notes.txt"));
    const auto summary = nlohmann::json::parse(test::slurp(dir / "out/summary.json"));
    EXPECT_EQ(summary["seed"], 2);
    const auto manifest = nlohmann::json::parse(test::slurp(dir / "out/manifest.json"));
    EXPECT_EQ(manifest["seed"], 2);
    EXPECT_EQ(manifest["complete"], true);
    const auto files = manifest["files"].get<std::vector<std::string>>();
    for (const char* f : {"scene.toml", "measurements.csv", "final.xyz", "summary.json", "checkpoint", "manifest.json"})
        EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
    EXPECT_EQ(std::find(files.begin(), files.end(), "trajectory.xyz"), files.end());
    EXPECT_EQ(std::find(files.begin(), files.end(), "notes.txt"), files.end());

    // The same run again, finished: reported, exit 0, nothing rewritten.
    const auto before = fs::last_write_time(dir / "out/summary.json");
    r = run(dir, "run scene.toml --set system.seed=2");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "already holds this run")) << r.err;
    EXPECT_EQ(fs::last_write_time(dir / "out/summary.json"), before);
}

TEST(RunDir, NumberedFramesOfAnEarlierRenderAreRemovedByOverwrite) {
    // The manifest's patterns cover PNG frames: a 5-frame re-run leaves no frames 5..20.
    const auto dir = test::scratch_dir("rundir_frames");
    test::write_text(dir / "scene.toml", small_scene(false));
    ASSERT_EQ(run(dir, "run scene.toml --quiet").code, 0);
    fs::create_directories(dir / "out/frames");
    test::write_text(dir / "out/frames/f_00017.png", "stale");
    test::write_text(dir / "out/frames/keep.txt", "mine");
    auto manifest = nlohmann::json::parse(test::slurp(dir / "out/manifest.json"));
    manifest["patterns"] = {"frames/f_%05d.png"};
    test::write_text(dir / "out/manifest.json", manifest.dump());
    ASSERT_EQ(run(dir, "run scene.toml --quiet --set system.seed=3 --overwrite").code, 0);
    EXPECT_FALSE(fs::exists(dir / "out/frames/f_00017.png"));
    EXPECT_TRUE(fs::exists(dir / "out/frames/keep.txt"));
}

TEST(RunDir, RerunWithFewerFramesLeavesNoStaleFrames) {
    // The case: PNG frames 5..20 of a 21-frame run after a 5-frame re-run.
    const auto dir = test::scratch_dir("rundir_render");
    if (!contains(run(dir, "--version").out, "renderer: yes")) GTEST_SKIP() << "built without the renderer";
    test::write_text(dir / "scene.toml",
                     "[system]\nN = 4\nphi0 = 0.1\n[[stage]]\nprotocol = \"relax\"\nduration = 2\n"
                     "[output]\ndir = \"out\"\n[render]\nevery = 0.1\nwidth = 32\nheight = 32\n"
                     "png = \"frames/f_%05d.png\"\n");
    Result r = run(dir, "run scene.toml --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir / "out/frames/f_00020.png"));
    r = run(dir, "run scene.toml --quiet --set render.every=0.5");
    EXPECT_EQ(r.code, 1) << "a run with other frames was let into the directory";
    r = run(dir, "run scene.toml --quiet --set render.every=0.5 --overwrite");
    ASSERT_EQ(r.code, 0) << r.err;
    int frames = 0;
    for (const auto& e : fs::directory_iterator(dir / "out/frames")) frames += e.path().extension() == ".png";
    EXPECT_EQ(frames, 5);
    EXPECT_TRUE(fs::exists(dir / "out/frames/f_00004.png"));
    EXPECT_FALSE(fs::exists(dir / "out/frames/f_00005.png"));
    // A video is the run's too: another video name, and the first one is gone.
    r = run(dir, "run scene.toml --quiet --set render.video='\"a.mpg\"' --set render.fps=25 --overwrite");
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir / "out/a.mpg"));
    r = run(dir, "run scene.toml --quiet --set render.video='\"b.mpg\"' --set render.fps=25 --overwrite");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "out/b.mpg"));
    EXPECT_FALSE(fs::exists(dir / "out/a.mpg")) << "the earlier run's video stayed behind";
}

TEST(RunDir, OverwriteKeepsTheEarlierRunWhenTheNewOneFailsItsLastChecks) {
    // An odd width for H.264 is found only when the video encoder opens, after the scene,
    // the state and the directory were checked: --overwrite must not have removed anything.
    const auto dir = test::scratch_dir("rundir_sinkfail");
    if (!contains(run(dir, "--version").out, "renderer: yes")) GTEST_SKIP() << "built without the renderer";
    test::write_text(dir / "scene.toml", small_scene(true));
    ASSERT_EQ(run(dir, "run scene.toml --quiet").code, 0);
    const std::string summary = test::slurp(dir / "out/summary.json");
    std::vector<std::string> before;
    for (const auto& e : fs::recursive_directory_iterator(dir / "out")) before.push_back(e.path().string());
    test::write_text(dir / "render.toml", small_scene(false) +
                                              "[render]\nevery = 0.5\nwidth = 33\nheight = 32\n"
                                              "video = \"m.mp4\"\npng = \"fr/f_%03d.png\"\n");
    const Result r = run(dir, "run render.toml --quiet --overwrite");
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(contains(r.err, "render.width")) << r.err;
    std::vector<std::string> after;
    for (const auto& e : fs::recursive_directory_iterator(dir / "out")) after.push_back(e.path().string());
    std::sort(before.begin(), before.end());
    std::sort(after.begin(), after.end());
    EXPECT_EQ(after, before);
    EXPECT_EQ(test::slurp(dir / "out/summary.json"), summary);
}

TEST(RunDir, UnfinishedRunOfTheSameSceneAsksForResume) {
    const auto dir = test::scratch_dir("rundir_unfinished");
    test::write_text(dir / "scene.toml", small_scene(false));
    ASSERT_EQ(run(dir, "run scene.toml --quiet").code, 0);
    auto manifest = nlohmann::json::parse(test::slurp(dir / "out/manifest.json"));
    manifest["complete"] = false;
    test::write_text(dir / "out/manifest.json", manifest.dump());
    const Result r = run(dir, "run scene.toml --quiet");
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(contains(r.err, "unfinished run")) << r.err;
    EXPECT_TRUE(contains(r.err, "staples run --resume")) << r.err;
}

TEST(RunDir, NothingIsWrittenForARunThatFailsValidation) {
    const auto dir = test::scratch_dir("rundir_validate");
    // Compression that would shrink the box below a staple: found when the stage lengths
    // are checked, after the scene parsed.
    const std::string bad =
        "[system]\nN = 1\nphi0 = 0.1\n[[stage]]\nprotocol = \"compress\"\nrate = 1e-3\nuntil_phi = 0.3\n"
        "[output]\ndir = \"out\"\n";
    test::write_text(dir / "bad.toml", bad);
    Result r = run(dir, "run bad.toml --quiet");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "the directory was created for a run that failed validation";

    // Into the directory of a good run, even with --overwrite: the good run's files stay,
    // so its --resume still works.
    test::write_text(dir / "scene.toml", small_scene(false));
    ASSERT_EQ(run(dir, "run scene.toml --quiet").code, 0);
    const std::string scene = test::slurp(dir / "out/scene.toml");
    const std::string manifest = test::slurp(dir / "out/manifest.json");
    r = run(dir, "run bad.toml --quiet --overwrite");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(test::slurp(dir / "out/scene.toml"), scene);
    EXPECT_EQ(test::slurp(dir / "out/manifest.json"), manifest);
    r = run(dir, "run --resume out --quiet");
    EXPECT_EQ(r.code, 0) << r.err;

    // An output directory that is a file.
    test::write_text(dir / "plain", "x");
    r = run(dir, "run scene.toml --quiet --out plain");
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(contains(r.err, "--out")) << r.err;
    EXPECT_TRUE(contains(r.err, "not a directory")) << r.err;
}

TEST(RunDir, DamagedCheckpointIsRefusedAndThePreviousOneResumes) {
    const auto dir = test::scratch_dir("rundir_checkpoint");
    test::write_text(
        dir / "scene.toml",
        "[system]\nN = 6\nphi0 = 0.2\nseed = 4\n[[stage]]\nprotocol = \"shear\"\nrate = 1e-2\nduration = 4\n"
        "[output]\ndir = \"out\"\nevery = 0.5\ncheckpoint_every_time = 1\n");
    ASSERT_EQ(run(dir, "run scene.toml --quiet").code, 0);
    const std::string final_state = test::slurp(dir / "out/final.xyz");
    const std::string measurements = test::slurp(dir / "out/measurements.csv");
    const std::string checkpoint = test::slurp(dir / "out/checkpoint");
    const std::string previous = test::slurp(dir / "out/checkpoint.prev");
    ASSERT_FALSE(previous.empty());
    ASSERT_NE(previous, checkpoint);

    // Truncated: refused, exit 1, one line naming the file and the previous checkpoint.
    test::write_text(dir / "out/checkpoint", checkpoint.substr(0, checkpoint.size() / 2));
    Result r = run(dir, "run --resume out");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_TRUE(contains(r.err, "out/checkpoint: damaged")) << r.err;
    EXPECT_TRUE(contains(r.err, "--from-previous")) << r.err;
    EXPECT_EQ(test::slurp(dir / "out/checkpoint.prev"), previous);

    // One bit flipped in the middle of a number: refused the same way.
    std::string flipped = checkpoint;
    const auto at = flipped.find("0x1.", flipped.size() / 2);
    ASSERT_NE(at, std::string::npos);
    flipped[at + 5] = static_cast<char>(flipped[at + 5] ^ 0x01);
    test::write_text(dir / "out/checkpoint", flipped);
    r = run(dir, "run --resume out");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "checksum does not match")) << r.err;

    // The previous checkpoint (one checkpoint before the end) resumes and gives the
    // same final state and rows as the uninterrupted run.
    r = run(dir, "run --resume out --from-previous --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(test::slurp(dir / "out/final.xyz"), final_state);
    EXPECT_EQ(test::slurp(dir / "out/measurements.csv"), measurements);
}

TEST(Cli16, ParserErrorsPrintOneLineAndExitOne) {
    const auto dir = test::scratch_dir("cli16");
    struct Case {
        const char* args;
        const char* expect;
    };
    const Case cases[] = {
        {"run --threads 0", "--threads"},
        {"run --thread 2", "did you mean `--threads`?"},
        {"rn", "did you mean `run`?"},
        {"", "a command is required"},
        {"run --progress sometimes", "--progress"},
        {"info --A x", "--A"},
        {"eval", "state"},
    };
    for (const Case& c : cases) {
        const Result r = run(dir, c.args);
        SCOPED_TRACE(c.args);
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
        EXPECT_EQ(r.err.rfind("staples: error: ", 0), 0u) << r.err;
        EXPECT_TRUE(contains(r.err, c.expect)) << r.err;
    }
}

TEST(Cli16, VersionPrintsTheBuildOptions) {
    const auto dir = test::scratch_dir("cli16_version");
    const Result r = run(dir, "--version");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("staples ", 0), 0u) << r.out;
    for (const char* part : {"SIMD:", "renderer:", "FFmpeg:", "viewer:", "MPI:", "Python:"})
        EXPECT_TRUE(contains(r.out, part)) << part << " in " << r.out;
}

TEST(Cli16, MistypedSceneKeySuggestsTheNearestAndMissingFileSaysWhy) {
    const auto dir = test::scratch_dir("cli16_keys");
    test::write_text(dir / "scene.toml",
                     "[system]\nN = 4\nphi0 = 0.1\nsed = 3\n[[stage]]\nprotocol = \"relax\"\nduration = 1\n");
    Result r = run(dir, "run scene.toml --quiet");
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(contains(r.err, "scene.toml:4: system.sed: unknown key; did you mean `seed`?")) << r.err;
    test::write_text(dir / "scene.toml", small_scene(false));
    r = run(dir, "run scene.toml --quiet --set stage.0.duraton=2");
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(contains(r.err, "--set: stage.0.duraton: unknown key; did you mean `duration`?")) << r.err;
    r = run(dir, "run scene.toml --quiet --set output.columns='[\"enrgy\"]'");
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(contains(r.err, "did you mean `energy`?")) << r.err;
    r = run(dir, "run nowhere.toml --quiet");
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(contains(r.err, "nowhere.toml")) << r.err;
    EXPECT_TRUE(contains(r.err, "No such file or directory")) << r.err;
}

TEST(Cli16, RenderErrorsNameTheOptionThatCarriedTheValue) {
    const auto dir = test::scratch_dir("cli16_render");
    if (!contains(run(dir, "--version").out, "renderer: yes")) GTEST_SKIP() << "built without the renderer";
    test::write_text(dir / "scene.toml", small_scene(false) + "[render]\nevery = 0.5\npng = \"f_%03d.png\"\n");
    Result r = run(dir, "run scene.toml --quiet --set render.fps=-1");
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(contains(r.err, "--set: render.fps:")) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
    r = run(dir, "run scene.toml --quiet --set render.colr=1");
    EXPECT_TRUE(contains(r.err, "did you mean `color`?")) << r.err;
    // --size carries width and height: an odd width for H.264 names --size.
    test::write_text(dir / "one.xyz",
                     "1\nLattice=\"20 0 0 0 20 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\nSt 0 0 0 0\n");
    r = run(dir, "render one.xyz --size 721x600 --video movie.mp4");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "--size")) << r.err;
    EXPECT_FALSE(contains(r.err, "--width")) << r.err;
}

TEST(Cli16, ProgressLinesOffATerminal) {
    const auto dir = test::scratch_dir("cli16_progress");
    // 7500 steps of 64 staples (about 0.05 s or more): long enough for lines 0.01 s apart,
    // short enough for the sanitizer build.
    test::write_text(dir / "scene.toml",
                     "[system]\nN = 64\nphi0 = 0.3\n[[stage]]\nprotocol = \"shear\"\nrate = 1e-3\n"
                     "duration = 150\n[output]\ndir = \"out\"\ncolumns = [\"t\"]\n");
    Result r = run(dir, "run scene.toml --progress-every 0.01");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "staples: started scene.toml -> out: 64 staples")) << r.err;
    EXPECT_TRUE(contains(r.err, "% done, ETA ")) << r.err;
    EXPECT_TRUE(contains(r.err, "strain = ")) << r.err;
    EXPECT_TRUE(contains(r.err, "steps/s")) << r.err;
    EXPECT_FALSE(contains(r.err, "\r")) << "a live line in a log";
    r = run(dir, "run scene.toml --overwrite --progress never");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(contains(r.err, "% done")) << r.err;
    r = run(dir, "run scene.toml --overwrite --quiet");
    EXPECT_TRUE(r.err.empty()) << r.err;
    r = run(dir, "run scene.toml --overwrite --quiet --progress always --progress-every 0.01");
    EXPECT_TRUE(contains(r.err, "% done")) << r.err;
}

TEST(Cli16, InterruptSaysHowToResume) {
    const auto dir = test::scratch_dir("cli16_sigint");
    test::write_text(dir / "scene.toml",
                     "[system]\nN = 64\nphi0 = 0.3\n[[stage]]\nprotocol = \"relax\"\nduration = 1e6\n"
                     "[output]\ndir = \"out\"\ncolumns = [\"t\"]\n");
    const std::string cmd = "cd '" + dir.string() +
                            "' && ('" STAPLES_BIN
                            "' run scene.toml --progress always --progress-every 1000 2> stderr.txt & "
                            // SIGINT once the run is stepping (placement, slow under the
                            // sanitizers, has its own message: test_limits.cpp)
                            "pid=$!; for i in $(seq 600); do grep -q started stderr.txt && break; sleep 0.1; done; "
                            "sleep 0.5; kill -INT $pid; wait $pid; echo $? > code.txt)";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_EQ(test::slurp(dir / "code.txt"), "130\n");
    const std::string err = test::slurp(dir / "stderr.txt");
    EXPECT_TRUE(contains(err, "interrupted; continue with: staples run --resume out")) << err;
}

TEST(Cli16, SceneKeysDocIsTheParsersTable) {
    const auto dir = test::scratch_dir("cli16_doc");
    const fs::path root = fs::path(STAPLES_TEST_DATA).parent_path().parent_path();
    const Result r = run(dir, "keys --markdown");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(test::slurp(root / "docs/scenes.md"), r.out)
        << "docs/scenes.md is out of date: regenerate it with `staples keys --markdown > docs/scenes.md`";
}

TEST(Cli16, ViewHelpListsTheScriptCommands) {
    const auto dir = test::scratch_dir("cli16_view");
    if (!contains(run(dir, "--version").out, "viewer:   yes")) GTEST_SKIP() << "built without the viewer";
    const Result r = run(dir, "view --help");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* part : {"at FRAME set KEY VALUE", "shear_rate", "target_phi", "screenshot FILE", "record FILE",
                             "at FRAME quit", "exits with code 2"})
        EXPECT_TRUE(contains(r.out, part)) << part;
}

TEST(Cli16, EvalGivesTheEnergyTotalAndPerStaple) {
    const auto dir = test::scratch_dir("cli16_eval");
    // Two staples, spines parallel at gap 0.6 and barb ends 0.6 apart: three contacts of
    // U = 0.4^2 / 2 each (test_cli's hand computation).
    test::write_text(dir / "two.xyz",
                     "2\nLattice=\"20 0 0 0 20 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\n"
                     "St 0 0 0 0\nSt 0 2.8857142857142857 0 3.141592653589793\n");
    const Result r = run(dir, "eval two.xyz");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["energy"].get<double>(), 0.24, 1e-12);
    EXPECT_NEAR(j["energy_per_staple"].get<double>(), 0.12, 1e-12);
}

TEST(Cli16, InfoExplainGivesALinePerNumber) {
    const auto dir = test::scratch_dir("cli16_info");
    const Result r = run(dir, "info --explain");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(count_lines(r.out), 10) << r.out;
    EXPECT_TRUE(contains(r.out, "min_box")) << r.out;
    EXPECT_TRUE(contains(r.out, "D^2")) << r.out;
}

}  // namespace
}  // namespace staples
