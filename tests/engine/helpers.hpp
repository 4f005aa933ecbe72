#pragma once
// Shared test helpers: an independent brute-force force sum over all staple pairs and
// all periodic images, random configurations, and scratch directories.

#include "contact.hpp"
#include "forces.hpp"
#include "state.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sys/wait.h>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

namespace staples::test {

inline constexpr double pi = 3.14159265358979323846;

// The total contact energy of s under ff.
inline double field_energy(ForceField& ff, const State& s) { return ff.report(s.position, s.theta, s.box()).energy; }

// Whether every contact of rep joins rods at least asin(min_sin) apart in direction
// (rods of zero length pass): near-parallel contacts have kinks in the energy, where
// finite differences do not test the gradient.
inline bool contacts_not_near_parallel(const State& s, const ContactReport& rep, double min_sin = 0.15) {
    for (const ContactRecord& c : rep.contacts) {
        const Eigen::Vector2d u = rotation(s.theta[c.i]) * (s.shape.body_to[c.rod_i] - s.shape.body_from[c.rod_i]);
        const Eigen::Vector2d v = rotation(s.theta[c.j]) * (s.shape.body_to[c.rod_j] - s.shape.body_from[c.rod_j]);
        if (u.norm() > 0 && v.norm() > 0 && std::abs(cross2(u.normalized(), v.normalized())) < min_sin) return false;
    }
    return true;
}

// dE/dh at h = 0 as move(state, h) displaces a copy of s: central differences at h and
// h/2, Richardson-extrapolated (error O(h^4)). For gradient tests: F = -dE/dx.
template <class Move>
double energy_derivative(ForceField& ff, const State& s, Move&& move, double h = 1e-4) {
    auto central = [&](double step) {
        State sp = s, sm = s;
        move(sp, step);
        move(sm, -step);
        return (field_energy(ff, sp) - field_energy(ff, sm)) / (2 * step);
    };
    return (4 * central(h / 2) - central(h)) / 3;
}

// Rod k of a staple at r, theta, in real coordinates, built from docs/physics.md's table
// (not from StapleShape's body frame): spine (-A/2, c)-(A/2, c), barbs at x = -+h
// from y = c down to c - A, with c the drag model's offset below the spine.
struct Rod {
    Eigen::Vector2d from, to;
};
inline Rod model_rod(double A, double c, const Eigen::Vector2d& r, double theta, int k) {
    const double h = (A + 2.0) / 2.0;
    Eigen::Vector2d f, t;
    if (k == 0) {
        f = {-A / 2, c};
        t = {A / 2, c};
    } else if (k == 1) {
        f = {-h, c};
        t = {-h, c - A};
    } else {
        f = {h, c};
        t = {h, c - A};
    }
    const double co = std::cos(theta), si = std::sin(theta);
    auto rot = [&](const Eigen::Vector2d& v) {
        return Eigen::Vector2d(co * v.x() - si * v.y(), si * v.x() + co * v.y());
    };
    return {r + rot(f), r + rot(t)};
}

// One contact found by the brute-force sum.
struct BruteContact {
    int i, j, a, b;
    Eigen::Vector2d offset;  // image offset of j
    RodContact c;
};

struct BruteForces {
    std::vector<Eigen::Vector2d> force;
    std::vector<double> torque;
    double energy = 0.0;
    std::vector<BruteContact> contacts;
};

// All pairs i < j, all rods, every image of j within reach: image offsets
// ny (gamma L, L) + nx (L, 0) with the unreduced strain (an independent parametrisation
// from Box's reduced one), cut off only by a generous staple-centre distance.
inline BruteForces brute_force(const State& s, double gamma, double L) {
    const int n = s.size();
    const double A = s.shape.A, c = s.shape.offset;
    BruteForces out;
    out.force.assign(n, Eigen::Vector2d::Zero());
    out.torque.assign(n, 0.0);
    const double reach = std::hypot((A + 2.0) / 2.0, A + std::abs(c)) + 1.0;  // > any axis point's distance
    const double cut = 2.0 * reach + 1.0;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const Eigen::Vector2d d = s.position[j] - s.position[i];
            const int ny_max = static_cast<int>(std::ceil((cut + std::abs(d.y())) / L));
            for (int ny = -ny_max; ny <= ny_max; ++ny) {
                const double dx = d.x() + ny * gamma * L;
                const int nx0 = static_cast<int>(std::floor((-cut - dx) / L)) - 1;
                const int nx1 = static_cast<int>(std::ceil((cut - dx) / L)) + 1;
                for (int nx = nx0; nx <= nx1; ++nx) {
                    const Eigen::Vector2d off(ny * gamma * L + nx * L, ny * L);
                    if ((d + off).norm() > cut) continue;
                    for (int a = 0; a < 3; ++a)
                        for (int b = 0; b < 3; ++b) {
                            const Rod ra = model_rod(A, c, s.position[i], s.theta[i], a);
                            const Rod rb = model_rod(A, c, s.position[j] + off, s.theta[j], b);
                            RodContact rc;
                            if (!rod_contact(ra.from, ra.to, rb.from, rb.to, 1.0, rc)) continue;
                            out.contacts.push_back({i, j, a, b, off, rc});
                            out.energy += rc.energy;
                            out.force[i] += rc.force_on_a;
                            out.force[j] -= rc.force_on_a;
                            const Eigen::Vector2d ai = rc.point - s.position[i];
                            const Eigen::Vector2d aj = rc.point - (s.position[j] + off);
                            out.torque[i] += ai.x() * rc.force_on_a.y() - ai.y() * rc.force_on_a.x();
                            out.torque[j] -= aj.x() * rc.force_on_a.y() - aj.y() * rc.force_on_a.x();
                        }
                }
            }
        }
    return out;
}
inline BruteForces brute_force(const State& s) { return brute_force(s, s.strain, s.L); }

// |a-hat x b-hat| of two rods.
inline double rod_sine(const Rod& a, const Rod& b) {
    const Eigen::Vector2d u = (a.to - a.from).normalized(), v = (b.to - b.from).normalized();
    return std::abs(u.x() * v.y() - u.y() * v.x());
}

// True when every contact is smooth: no crossing, axes well apart and far from parallel
// (docs/physics.md: U has kinks at parallel overlapping rods and at crossings).
inline bool smooth_contacts(const State& s, const BruteForces& bf, double min_sine = 0.15, double min_d = 0.15) {
    for (const auto& k : bf.contacts) {
        if (k.c.crossing) return false;
        const double d = 1.0 - k.c.overlap;
        if (d < min_d) return false;
        const Rod ra = model_rod(s.shape.A, s.shape.offset, s.position[k.i], s.theta[k.i], k.a);
        const Rod rb = model_rod(s.shape.A, s.shape.offset, s.position[k.j] + k.offset, s.theta[k.j], k.b);
        if (rod_sine(ra, rb) < min_sine) return false;
    }
    return true;
}

// N staples at uniform random positions in a square of side `spread` about the origin,
// random angles, in a box of side L.
inline State random_state(const StapleShape& shape, int N, double L, double spread, std::mt19937_64& rng,
                          double strain = 0.0) {
    std::uniform_real_distribution<double> u(-0.5, 0.5), ang(0.0, 2 * pi);
    State s;
    s.shape = shape;
    s.L = L;
    s.strain = strain;
    for (int i = 0; i < N; ++i) {
        s.position.emplace_back(spread * u(rng), spread * u(rng));
        s.theta.push_back(ang(rng));
    }
    s.wrap_positions();
    return s;
}

// A random state in which no contact is ill-conditioned: every contact either uses the
// crossing rule or has its axes at least min_d apart. Moving a staple by a box vector
// rounds its coordinates by up to half an ulp of L, a true displacement of ~1e-15 D, and
// a contact's force turns by that over d: at d = 0.002 the exact forces of the moved and
// the unmoved input already differ by ~1e-12, whatever the arithmetic.
inline State conditioned_random_state(const StapleShape& shape, int N, double L, double spread, std::mt19937_64& rng,
                                      double strain, double min_d = 0.05) {
    for (int attempt = 0; attempt < 100000; ++attempt) {
        State s = random_state(shape, N, L, spread, rng, strain);
        const BruteForces bf = brute_force(s);
        bool ok = true;
        for (const auto& k : bf.contacts) ok = ok && (k.c.crossing || 1.0 - k.c.overlap >= min_d);
        if (ok) return s;
    }
    ADD_FAILURE() << "no well-conditioned random state found";
    return random_state(shape, N, L, spread, rng, strain);
}

// A random state whose contacts are all smooth and at least `min_contacts` in number.
inline State smooth_random_state(const StapleShape& shape, int N, double L, double spread, std::mt19937_64& rng,
                                 int min_contacts, double strain = 0.0) {
    for (int attempt = 0; attempt < 200000; ++attempt) {
        State s = random_state(shape, N, L, spread, rng, strain);
        const BruteForces bf = brute_force(s);
        if (static_cast<int>(bf.contacts.size()) >= min_contacts && smooth_contacts(s, bf)) return s;
    }
    ADD_FAILURE() << "no smooth random state found";
    return random_state(shape, N, L, spread, rng, strain);
}

// A fresh scratch directory for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string tag = name;
    if (info) tag = std::string(info->test_suite_name()) + "." + info->name();
    const std::filesystem::path dir =
        std::filesystem::path(STAPLES_TEST_TMP) / (tag + "." + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
}

inline std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

#ifdef STAPLES_BIN
/// What one `staples` command did: its exit code, stdout and stderr.
struct CliResult {
    int code;
    std::string out, err;
};

/// Runs `staples ARGS` in dir (with env, e.g. "FOO=1", before it), its outputs in dir.
inline CliResult run_cli(const std::filesystem::path& dir, const std::string& args, const std::string& env = "") {
    const std::string cmd =
        "cd '" + dir.string() + "' && " + env + " '" STAPLES_BIN "' " + args + " > stdout.txt 2> stderr.txt";
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir / "stdout.txt");
    r.err = slurp(dir / "stderr.txt");
    return r;
}

/// The lines of a text (its newlines).
inline int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}
#endif

}  // namespace staples::test
