// State files (docs/physics.md, "State files"): bit-for-bit round trips, wrapping on reading,
// drag conversion that keeps the rods in place, and InputErrors that name file and line.
#include "error.hpp"
#include "helpers.hpp"
#include "io.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace staples {
namespace {

const char* header(double L) {
    static std::string h;
    h = "Lattice=\"" + std::to_string(L) + " 0 0 0 " + std::to_string(L) +
        " 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1 Time=0 Strain=0";
    return h.c_str();
}

TEST(StateIO, RoundTripIsBitForBit) {
    std::mt19937_64 rng(81);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    const auto dir = test::scratch_dir("io");
    for (DragModel m : {DragModel::thin_rod, DragModel::area}) {
        State s;
        s.shape = StapleShape::make(m == DragModel::thin_rod ? 4.0 : 3.3, m);
        s.L = 23.456789012345678;
        s.strain = -2.3456789012345678;  // negative, unreduced
        s.time = 1234.5678901234567;
        for (int i = 0; i < 50; ++i) {
            s.position.emplace_back(s.L * u(rng), s.L * u(rng));
            s.theta.push_back(400.0 * u(rng) + 1e-7 * i);  // unwrapped
        }
        s.wrap_positions();
        const auto path = dir / ("rt_" + to_string(m) + ".xyz");
        write_state(path, s);
        const State r = read_state(path);
        EXPECT_EQ(r.shape.drag, m);
        EXPECT_EQ(r.shape.A, s.shape.A);
        EXPECT_EQ(r.L, s.L);
        EXPECT_EQ(r.strain, s.strain);
        EXPECT_EQ(r.time, s.time);
        ASSERT_EQ(r.size(), s.size());
        for (int i = 0; i < s.size(); ++i) {
            EXPECT_EQ(r.position[i].x(), s.position[i].x()) << i;
            EXPECT_EQ(r.position[i].y(), s.position[i].y()) << i;
            EXPECT_EQ(r.theta[i], s.theta[i]) << i;
        }
        // Written again, the file is the same text.
        EXPECT_EQ(format_frame(r), format_frame(s));
        // The lattice carries S = (gamma mod 1) L in [0, L).
        const std::string text = test::slurp(path);
        const double S = (s.strain - std::floor(s.strain)) * s.L;
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", S);
        EXPECT_NE(text.find(std::string(" 0 0 ") + buf + " "), std::string::npos) << text.substr(0, 200);
    }
}

// Readers (OVITO, ASE) place pos in the cell Origin + u (L, 0) + v (S, L): every row must
// lie inside it, the species must be a chemical symbol, pbc declared; x_le keeps the
// exact x of a tilted frame.
TEST(StateIO, PositionsLieInTheDeclaredCell) {
    std::mt19937_64 rng(83);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (double strain : {0.0, 0.3, -0.7, 0.999, 12.25}) {
        State s;
        s.L = 17.0;
        s.strain = strain;
        for (int i = 0; i < 400; ++i) {
            s.position.emplace_back(s.L * u(rng), s.L * u(rng));
            s.theta.push_back(u(rng));
        }
        s.position.emplace_back(-0.5 * s.L, -0.5 * s.L);  // corners of the rectangle
        s.theta.push_back(0.0);
        s.position.emplace_back(0.5 * s.L * (1.0 - 1e-12), 0.5 * s.L * (1.0 - 1e-12));
        s.theta.push_back(0.0);
        s.wrap_positions();
        const std::string text = format_frame(s);
        std::istringstream in(text);
        std::string line;
        std::getline(in, line);
        std::getline(in, line);
        const double S = s.box().shift();
        char origin[96];
        std::snprintf(origin, sizeof origin, "Origin=\"%.17g -8.5 -0.5\"", -0.5 * (s.L + S));
        EXPECT_NE(line.find(origin), std::string::npos) << line;
        EXPECT_NE(line.find("pbc=\"T T F\""), std::string::npos) << line;
        EXPECT_EQ(line.find("x_le") != std::string::npos, S != 0.0) << line;
        int outside = 0, moved = 0;
        for (int i = 0; i < s.size(); ++i) {
            std::getline(in, line);
            std::istringstream row(line);
            std::string sp;
            double x, y, z, th;
            row >> sp >> x >> y >> z >> th;
            EXPECT_EQ(sp, "X");
            const double v = (y + 0.5 * s.L) / s.L;
            const double uu = (x + 0.5 * (s.L + S) - v * S) / s.L;
            if (!(uu >= -1e-12 && uu < 1.0 + 1e-12 && v >= 0.0 && v < 1.0)) ++outside;
            if (x != s.position[i].x()) {
                ++moved;
                EXPECT_NEAR(std::abs(x - s.position[i].x()), s.L, 1e-12);
            }
        }
        EXPECT_EQ(outside, 0) << "strain " << strain;
        if (S > 1.0) EXPECT_GT(moved, 0) << "strain " << strain;
        const State r = parse_frames(text, "t.xyz", {}, 1).front();
        for (int i = 0; i < s.size(); ++i) {
            EXPECT_EQ(r.position[i].x(), s.position[i].x()) << i;
            EXPECT_EQ(r.position[i].y(), s.position[i].y()) << i;
        }
    }
}

TEST(StateIO, OldSpeciesAndExactColumn) {
    // Files written before Origin/pbc/x_le (species St) still load; an x_le that is not
    // pos moved by whole box sides is refused.
    const State s =
        parse_frames("1\nLattice=\"10 0 0 3 10 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\nSt 1 2 0 0.5\n",
                     "old.xyz", {}, 1)
            .front();
    EXPECT_EQ(s.position[0], Eigen::Vector2d(1, 2));
    const std::string h =
        "1\nLattice=\"10 0 0 3 10 0 0 0 1\" Origin=\"-6.5 -5 -0.5\" pbc=\"T T F\" "
        "Properties=species:S:1:pos:R:3:theta:R:1:x_le:R:1\n";
    EXPECT_EQ(parse_frames(h + "X 11.25 2 0 0.5 1.25\n", "a.xyz", {}, 1).front().position[0].x(), 1.25);
    EXPECT_THROW(parse_frames(h + "X 11.5 2 0 0.5 1.25\n", "b.xyz", {}, 1), InputError);
    EXPECT_THROW(
        parse_frames(
            "1\nLattice=\"10 0 0 0 10 0 0 0 1\" Origin=\"-5 -5\" Properties=species:S:1:pos:R:3:theta:R:1\nX 0 0 0 0\n",
            "c.xyz", {}, 1),
        InputError);
}

TEST(StateIO, TrajectoryAndExtraColumns) {
    const auto dir = test::scratch_dir("traj");
    State s;
    s.L = 12.0;
    s.position = {Eigen::Vector2d(1, 2), Eigen::Vector2d(-3, 4)};
    s.theta = {0.5, -7.25};
    const auto path = dir / "t.xyz";
    ExtraColumns extra;
    extra.angular_velocity = {0.125, -0.5};
    extra.contact_number = {3, 1};
    append_frame(path, s, extra);
    s.time = 2.5;
    s.strain = 0.75;
    append_frame(path, s);
    const auto frames = read_trajectory(path);
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(frames[0].theta[1], -7.25);
    EXPECT_EQ(frames[1].time, 2.5);
    EXPECT_EQ(frames[1].strain, 0.75);
    EXPECT_NE(test::slurp(path).find("omega:R:1:z:I:1"), std::string::npos);
}

TEST(StateIO, ReadingWrapsPositionsWithTheShift) {
    const auto dir = test::scratch_dir("wrap");
    // L = 10, strain 0.3 (shift 3): (1, 7) is (1 - 3, 7 - 10) = (-2, -3); theta stays.
    test::write_text(dir / "a.xyz",
                     "2\nLattice=\"10 0 0 3 10 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1 Time=0 Strain=0.3\n"
                     "St 1 7 0 12.5\nSt 14 -6 0 -9\n");
    State s = read_state(dir / "a.xyz");
    EXPECT_NEAR(s.position[0].x(), -2.0, 1e-14);
    EXPECT_NEAR(s.position[0].y(), -3.0, 1e-14);
    EXPECT_EQ(s.theta[0], 12.5);
    // (14, -6): one box up is (14 + 3, 4), then x wraps to -3.
    EXPECT_NEAR(s.position[1].x(), -3.0, 1e-14);
    EXPECT_NEAR(s.position[1].y(), 4.0, 1e-14);
    EXPECT_EQ(s.theta[1], -9.0);
    // Negative strain -0.3: shift 7; without Strain=, gamma = S / L.
    test::write_text(dir / "b.xyz",
                     "1\nLattice=\"10 0 0 7 10 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1 Strain=-0.3\n"
                     "St 1 7 0 0\n");
    s = read_state(dir / "b.xyz");
    EXPECT_EQ(s.strain, -0.3);
    EXPECT_NEAR(s.position[0].x(), 4.0, 1e-14);
    EXPECT_NEAR(s.position[0].y(), -3.0, 1e-14);
    test::write_text(dir / "c.xyz",
                     "1\nLattice=\"10 0 0 2.5 10 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\nSt 0 0 0 0\n");
    s = read_state(dir / "c.xyz");
    EXPECT_NEAR(s.strain, 0.25, 1e-15);
    EXPECT_EQ(s.time, 0.0);
    EXPECT_EQ(s.shape.drag, DragModel::thin_rod);  // the default
}

TEST(StateIO, DragConversionKeepsTheRodsInPlace) {
    const auto dir = test::scratch_dir("drag");
    std::mt19937_64 rng(82);
    for (auto [from, to] :
         {std::pair{DragModel::thin_rod, DragModel::area}, std::pair{DragModel::area, DragModel::thin_rod}}) {
        const State s = test::random_state(StapleShape::make(4.0, from), 10, 30.0, 20.0, rng, 0.0);
        write_state(dir / "d.xyz", s);
        const State r = read_state(dir / "d.xyz", to);
        EXPECT_EQ(r.shape.drag, to);
        for (int i = 0; i < s.size(); ++i) {
            // r_i moves by R(theta) (0, c_from - c_to): 8/7 - 4/3 for thin_rod -> area.
            const double dc = (from == DragModel::thin_rod ? 8.0 / 7.0 - 4.0 / 3.0 : 4.0 / 3.0 - 8.0 / 7.0);
            const Eigen::Vector2d want =
                s.position[i] + Eigen::Vector2d(-std::sin(s.theta[i]) * dc, std::cos(s.theta[i]) * dc);
            EXPECT_NEAR((r.position[i] - want).norm(), 0.0, 1e-12);
            EXPECT_EQ(r.theta[i], s.theta[i]);
            for (int k = 0; k < 3; ++k) {
                const auto a = test::model_rod(4.0, s.shape.offset, s.position[i], s.theta[i], k);
                const auto b = test::model_rod(4.0, r.shape.offset, r.position[i], r.theta[i], k);
                EXPECT_NEAR((a.from - b.from).norm(), 0.0, 1e-12);
                EXPECT_NEAR((a.to - b.to).norm(), 0.0, 1e-12);
            }
        }
        // Read under its own model: unchanged.
        const State same = read_state(dir / "d.xyz", from);
        for (int i = 0; i < s.size(); ++i) EXPECT_EQ(same.position[i], s.position[i]);
    }
}

// Expects InputError whose message contains "<file>:<line>" (and `also`, if given).
void expect_bad(const std::filesystem::path& dir, const std::string& name, const std::string& text, int line,
                const std::string& also = "") {
    const auto path = dir / name;
    test::write_text(path, text);
    try {
        read_state(path);
        ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        const std::string where = path.string() + ":" + std::to_string(line) + ":";
        EXPECT_NE(msg.find(where), std::string::npos) << name << ": expected '" << where << "' in: " << msg;
        if (!also.empty())
            EXPECT_NE(msg.find(also), std::string::npos) << name << ": expected '" << also << "' in: " << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
}

TEST(StateIO, BadInputNamesFileAndLine) {
    const auto dir = test::scratch_dir("bad");
    const std::string h = header(10.0);
    expect_bad(dir, "number.xyz", "2\n" + h + "\nSt 1 2 0 0\nSt 1.0x 2 0 0\n", 4, "1.0x");
    expect_bad(dir, "theta.xyz", "1\n" + h + "\nSt 1 2 0 zero\n", 3);
    expect_bad(dir, "truncated.xyz", "3\n" + h + "\nSt 1 2 0 0\nSt 1 3 0 0\n", 5, "truncated");
    expect_bad(dir, "columns.xyz", "1\n" + h + "\nSt 1 2\n", 3);
    expect_bad(dir, "nocomment.xyz", "3\n", 2, "truncated");
    expect_bad(dir, "nolattice.xyz", "1\nProperties=species:S:1:pos:R:3:theta:R:1 Time=0\nSt 0 0 0 0\n", 2, "Lattice");
    expect_bad(dir, "nonsquare.xyz",
               "1\nLattice=\"10 0 0 0 11 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\nSt 0 0 0 0\n", 2,
               "Lattice");
    expect_bad(dir, "tilted.xyz",
               "1\nLattice=\"10 1 0 0 10 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\nSt 0 0 0 0\n", 2,
               "Lattice");
    expect_bad(dir, "negL.xyz",
               "1\nLattice=\"-10 0 0 0 -10 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\nSt 0 0 0 0\n", 2,
               "Lattice");
    expect_bad(dir, "nan.xyz", "2\n" + h + "\nSt 0 0 0 0\nSt nan 1 0 0\n", 4);
    expect_bad(dir, "inf.xyz", "1\n" + h + "\nSt 0 0 0 inf\n", 3);
    expect_bad(dir, "infL.xyz",
               "1\nLattice=\"inf 0 0 0 inf 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\nSt 0 0 0 0\n", 2);
    expect_bad(dir, "nanstrain.xyz",
               "1\nLattice=\"10 0 0 0 10 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1 Strain=nan\nSt 0 0 0 0\n",
               2, "Strain");
    expect_bad(dir, "zero.xyz", "0\n" + h + "\n", 1);
    expect_bad(dir, "negative.xyz", "-3\n" + h + "\nSt 0 0 0 0\n", 1);
    expect_bad(dir, "word.xyz", "three\n" + h + "\nSt 0 0 0 0\n", 1);
    expect_bad(dir, "drag.xyz",
               "1\nLattice=\"10 0 0 0 10 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1 Drag=sticky\nSt 0 0 0 0\n",
               2, "Drag");
    expect_bad(dir, "noprops.xyz", "1\nLattice=\"10 0 0 0 10 0 0 0 1\" Time=0\nSt 0 0 0 0\n", 2, "Properties");
    // An empty file, and a missing one, name the file.
    test::write_text(dir / "empty.xyz", "");
    try {
        read_state(dir / "empty.xyz");
        ADD_FAILURE() << "empty file accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find((dir / "empty.xyz").string()), std::string::npos) << e.what();
    }
    try {
        read_state(dir / "missing.xyz");
        ADD_FAILURE() << "missing file accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find((dir / "missing.xyz").string()), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace staples
