#pragma once
/// \file rods.hpp
/// The rod axes of all staples in structure-of-arrays form, as the pair kernel, the
/// neighbour list and a GPU kernel would read them. Rod m (0 spine, 1 left barb, 2 right
/// barb) of staple k (the force field's internal order) is rod m N + k: one block of N
/// per rod of the body, so that placing them is one vector store per quantity.

#include "staple.hpp"
#include "team.hpp"

#include <cstddef>
#include <new>
#include <vector>

namespace staples {

/// Rods per staple (other shapes have RodArrays::per_body rods, 1 to max_body_rods).
inline constexpr std::size_t rods_per_staple = 3;

/// An allocator of storage aligned to 64-byte cache lines: arrays of 32-byte records
/// whose records each lie within one line.
template <class T>
struct CacheLineAllocator {
    using value_type = T;  ///< the element type
    /// Stateless.
    CacheLineAllocator() = default;
    /// From another element type's (stateless).
    template <class U>
    CacheLineAllocator(const CacheLineAllocator<U>&) {}
    /// Room for n elements, at a multiple of 64 bytes.
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{64})); }
    /// Frees what allocate() gave.
    void deallocate(T* p, std::size_t) { ::operator delete (p, std::align_val_t{64}); }
    /// Any two are interchangeable.
    template <class U>
    bool operator==(const CacheLineAllocator<U>&) const {
        return true;
    }
};

/// A vector of doubles that starts on a cache line.
using AlignedDoubles = std::vector<double, CacheLineAllocator<double>>;

/// Rod axes from end 0 ("from" of docs/physics.md's table) along u to end 1 ("to"), in real
/// coordinates around the staple's r (which need not be wrapped). End 0 is r + R(theta)
/// times its body-frame point (one rounding, however far r lies from the origin) and u
/// is R(theta) times the body-frame axis. The arm from r to end 0 of body rod m is
/// alpha_m u + beta_m perp(u), perp(x, y) = (-y, x): the body-frame point in the rod's
/// own frame, which rotates with it.
struct RodArrays {
    /// Rod r is axes[4 r .. 4 r + 3] = end 0 (x, y), axis u = end 1 - end 0 (x, y): one
    /// record of 32 bytes, so that a pair reads two cache lines however its rods lie.
    AlignedDoubles axes;
    std::size_t staples = 0;  ///< N
    /// Rods m N' + k for N' = stride >= N: the blocks are padded so that they do not lie
    /// a multiple of 4 KiB apart (loads and stores at such distances stall on x86, "4K
    /// aliasing"); the padding rods are never listed.
    std::size_t stride = 0;
    double inv_len2 = 0.0;  ///< 1/|u|^2 of every rod when uniform_length (a staple's three have length A)
    double alpha[max_body_rods] = {}, beta[max_body_rods] = {};  ///< the arm of body rod m, as above
    std::size_t per_body = rods_per_staple;  ///< rods per particle (1..max_body_rods): blocks 0 .. per_body-1 are used
    bool uniform_length = true;              ///< every rod has the same length (inv_len2 applies to all)
    /// Per rod slot, its particle's diameter (empty: every rod has the shape's D).
    std::vector<double> diameter;
    /// Polydisperse rods (StapleShape::scale): each particle's body is scaled by its
    /// diameter over D, read from `diameter` when placing.
    bool scaled = false;

    /// Room for the rods of N staples of this shape.
    void resize(std::size_t n, const StapleShape& shape);
    /// Number of rod slots (padding included).
    std::size_t size() const { return axes.size() / 4; }
    /// Rod r's start, x.
    double x0(std::size_t r) const { return axes[4 * r]; }
    /// Rod r's start, y.
    double y0(std::size_t r) const { return axes[4 * r + 1]; }
    /// Rod r's axis vector, x.
    double ux(std::size_t r) const { return axes[4 * r + 2]; }
    /// Rod r's axis vector, y.
    double uy(std::size_t r) const { return axes[4 * r + 3]; }
    /// Rod m of staple k.
    std::size_t index(std::size_t k, std::size_t m) const { return m * stride + k; }
    /// The body rod and the staple of rod r: for 1..3 blocks two comparisons, no division
    /// (right since a slot never lies past the used blocks); for more, r / stride.
    std::size_t body_rod_of(std::size_t r) const {
        static_assert(rods_per_staple == 3);
        if (per_body <= rods_per_staple)
            return static_cast<std::size_t>(r >= stride) + static_cast<std::size_t>(r >= 2 * stride);
        return r / stride;
    }
    /// The staple of rod r.
    std::size_t staple_of(std::size_t r) const { return r - body_rod_of(r) * stride; }
    /// False for a padding slot.
    bool is_rod(std::size_t r) const { return staple_of(r) < staples; }
};

/// Places the rods of staples [range.begin, range.end) at positions (x, y) and angles
/// theta, and writes sin theta and cos theta. Sines and cosines come from the vector
/// library when the build has one, the same for every staple whatever the range
/// (results do not depend on the split).
void place_rods(const StapleShape& shape, const double* x, const double* y, const double* theta, IndexRange range,
                RodArrays& rods, double* sines, double* cosines);

}  // namespace staples
