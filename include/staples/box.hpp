#pragma once
/// \file box.hpp
/// The periodic box [-L/2, L/2)^2 with Lees-Edwards images: the image of the box at
/// y + n L is shifted by n (gamma mod 1) L along x (docs/physics.md, "Equations of motion").

#include <Eigen/Core>
#include <cmath>

namespace staples {

/// Nearest integer to x for |x| < 2^51 (ties to even), in two additions: std::round is a
/// library call on baseline x86-64, and the force loop rounds twice per pair. Adding and
/// subtracting 1.5 * 2^52 leaves no fraction bits; the order of IEEE operations is
/// kept (no -ffast-math here). The nearest image only differs at exact ties, where both
/// images are equally near.
inline double round_nearest(double x) {
    constexpr double magic = 6755399441055744.0;                    // 1.5 * 2^52
    if (!(std::abs(x) < 2251799813685248.0)) return std::round(x);  // 2^51
    return (x + magic) - magic;
}

/// Box side and accumulated strain at one instant.
struct Box {
    double L = 0.0;       ///< box side
    double strain = 0.0;  ///< accumulated strain gamma, unreduced

    /// gamma mod 1 in [0, 1): only this part matters for the images, and keeping it
    /// bounded keeps the image offsets precise at any accumulated strain.
    double reduced_strain() const { return strain - std::floor(strain); }
    /// x offset of the image one box up: (gamma mod 1) L.
    double shift() const { return reduced_strain() * L; }

    /// Wraps a position into the box, moving it with the Lees-Edwards shift when it
    /// crosses the top or bottom edge.
    Eigen::Vector2d wrap(Eigen::Vector2d r) const {
        const double ny = std::floor((r.y() + 0.5 * L) / L);
        r.y() -= ny * L;
        r.x() -= ny * shift();
        r.x() -= std::floor((r.x() + 0.5 * L) / L) * L;
        // Rounding can leave a coordinate exactly at +L/2; the box is half-open.
        if (r.y() >= 0.5 * L) {
            r.y() -= L;
            r.x() -= shift();
            r.x() -= std::floor((r.x() + 0.5 * L) / L) * L;
        }
        if (r.x() >= 0.5 * L) r.x() -= L;
        return r;
    }

    /// Nearest-image displacement (the image of the target nearest along y, then x).
    Eigen::Vector2d nearest_image(Eigen::Vector2d d) const { return nearest_image(d, 1.0 / L, shift()); }
    /// The same with 1/L and shift() given (loops over pairs compute them once).
    Eigen::Vector2d nearest_image(Eigen::Vector2d d, double inv_L, double shift) const {
        const double ny = round_nearest(d.y() * inv_L);
        d.y() -= ny * L;
        d.x() -= ny * shift;
        d.x() -= round_nearest(d.x() * inv_L) * L;
        return d;
    }

    /// Calls visit(offset) for every image offset n_y (shift, L) + n_x (L, 0) with
    /// |d + offset| < cutoff componentwise, where d is a displacement between two points.
    /// In a box wider than twice the cutoff there is at most one such image.
    template <class Visit>
    void for_each_image(const Eigen::Vector2d& d, double cutoff, Visit&& visit) const {
        const double s = shift();
        const int ny_lo = static_cast<int>(std::ceil((-cutoff - d.y()) / L));
        const int ny_hi = static_cast<int>(std::floor((cutoff - d.y()) / L));
        for (int ny = ny_lo; ny <= ny_hi; ++ny) {
            const double dx = d.x() + ny * s;
            const int nx_lo = static_cast<int>(std::ceil((-cutoff - dx) / L));
            const int nx_hi = static_cast<int>(std::floor((cutoff - dx) / L));
            for (int nx = nx_lo; nx <= nx_hi; ++nx) visit(Eigen::Vector2d(ny * s + nx * L, ny * L));
        }
    }
};

}  // namespace staples
