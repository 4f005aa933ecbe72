#include "placement.hpp"

#include "contact.hpp"
#include "error.hpp"
#include "shape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

namespace staples {
namespace {

// Uniform double in [0, 1) from 53 random bits (the same on every platform, unlike
// std::uniform_real_distribution).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

bool staples_overlap(const StapleShape& shape, const Box& box, const Eigen::Vector2d& ri, double theta_i,
                     const Eigen::Vector2d& rj, double theta_j) {
    return staples_overlap(shape, box, ri, theta_i, rj, theta_j, shape.D);
}

bool staples_overlap(const StapleShape& shape, const Box& box, const Eigen::Vector2d& ri, double theta_i,
                     const Eigen::Vector2d& rj, double theta_j, double contact, double scale_i, double scale_j) {
    const Eigen::Matrix2d Ri = scale_i * rotation(theta_i), Rj = scale_j * rotation(theta_j);
    const double cutoff = 2 * shape.reach + std::max(shape.D, contact);
    const int rods = shape.rods;
    const Eigen::Vector2d d = rj - ri;
    bool hit = false;
    box.for_each_image(d, cutoff, [&](const Eigen::Vector2d& offset) {
        if (hit || (d + offset).squaredNorm() >= cutoff * cutoff) return;
        for (int a = 0; a < rods && !hit; ++a) {
            const Eigen::Vector2d a0 = ri + Ri * shape.body_from[a], a1 = ri + Ri * shape.body_to[a];
            for (int b = 0; b < rods && !hit; ++b) {
                const Eigen::Vector2d b0 = rj + offset + Rj * shape.body_from[b];
                const Eigen::Vector2d b1 = rj + offset + Rj * shape.body_to[b];
                if (segment_distance(a0, a1, b0, b1) < contact) hit = true;
            }
        }
    });
    return hit;
}

double rsa_phi_limit(const StapleShape& shape) {
    // Above the RSA jamming limit of every shape of the kind (docs/scenes.md): equal disks
    // 0.547, ellipses and spherocylinders at most about 0.58 (near aspect ratio 2), and a
    // staple, an L or any non-convex body less than the convex hull it fills; bodies of
    // several sizes fill the gaps between the large ones with the small ones.
    return shape.sized() ? 0.75 : 0.6;
}

State random_sequential_addition(const StapleShape& shape, int N, double phi, std::uint64_t seed,
                                 const std::atomic<bool>* stop) {
    State s;
    s.shape = shape;
    if (s.shape.sized() && s.shape.particle_D.size() != static_cast<std::size_t>(N))
        assign_particle_sizes(s.shape, N, seed);
    s.L = s.shape.box_side(N, phi);
    s.strain = 0.0;
    s.time = 0.0;
    if (s.L < shape.min_box) {
        std::ostringstream msg;
        msg << "box side L = " << s.L << " for N = " << N << " at phi = " << phi << " is below the smallest allowed "
            << shape.min_box << " (a staple would reach its own image)";
        throw InputError(msg.str());
    }
    std::mt19937_64 rng(seed);
    const Box box = s.box();
    const double L = s.L;
    // Staples whose centres are in cells more than one apart cannot touch.
    const double cutoff = 2 * shape.reach + shape.max_D;
    const int nc = static_cast<int>(std::floor(L / cutoff));
    const bool use_cells = nc >= 3;
    std::vector<std::vector<int>> cells(use_cells ? nc * nc : 0);
    auto cell_of = [&](double x) { return std::min(nc - 1, static_cast<int>(std::floor((x + 0.5 * L) / L * nc))); };

    // The contact distance of the next particle (index s.size()) with particle j.
    auto contact = [&](int j) {
        return s.shape.particle_D.empty() ? shape.D : 0.5 * (s.shape.diameter(s.size()) + s.shape.diameter(j));
    };
    const long long max_attempts = 10000LL * N;
    long long attempts = 0;
    // A stop requested before placement began (a caller asking for the start and one step)
    // is the run loop's to honour; one that arrives during a long placement (N = 1e7 takes
    // minutes) stops it within a fraction of a second.
    const std::atomic<bool>* run_stop = stop_flag();
    const bool stop_at_start = (stop && stop->load()) || (run_stop && run_stop->load());
    while (s.size() < N) {
        if (!stop_at_start && (attempts & 4095) == 0) {
            if (stop ? stop->load() : false)
                throw Interrupted("interrupted during placement (random sequential addition)");
            poll_stop("placement (random sequential addition)");
        }
        if (attempts >= max_attempts) {
            std::ostringstream msg;
            msg << "random sequential addition gave up after " << attempts << " attempts: placed " << s.size() << " of "
                << N << " staples, phi = " << StapleShape(shape).packing_fraction(s.size(), L) << " of the requested "
                << phi;
            throw SimulationError(msg.str());
        }
        ++attempts;
        // The order of the draws is spelled out: the arguments of one call are evaluated in
        // an unspecified order (GCC: last first, Clang: first first). y is drawn first, as
        // GCC builds always did, so that every compiler places the same staples.
        const double y = (uniform01(rng) - 0.5) * L;
        const double x = (uniform01(rng) - 0.5) * L;
        const Eigen::Vector2d r(x, y);
        const double theta = 2 * std::numbers::pi * uniform01(rng);
        bool rejected = false;
        if (use_cells) {
            const int cx = cell_of(r.x()), cy = cell_of(r.y());
            for (int dy = -1; dy <= 1 && !rejected; ++dy)
                for (int dx = -1; dx <= 1 && !rejected; ++dx) {
                    const int c = ((cy + dy + nc) % nc) * nc + (cx + dx + nc) % nc;
                    for (int j : cells[c])
                        if (staples_overlap(shape, box, r, theta, s.position[j], s.theta[j], contact(j),
                                            s.shape.scale(s.size()), s.shape.scale(j))) {
                            rejected = true;
                            break;
                        }
                }
        } else {
            for (int j = 0; j < s.size() && !rejected; ++j)
                rejected = staples_overlap(shape, box, r, theta, s.position[j], s.theta[j], contact(j),
                                           s.shape.scale(s.size()), s.shape.scale(j));
        }
        if (rejected) continue;
        if (use_cells) cells[cell_of(r.y()) * nc + cell_of(r.x())].push_back(s.size());
        s.position.push_back(r);
        s.theta.push_back(theta);
    }
    return s;
}

}  // namespace staples
