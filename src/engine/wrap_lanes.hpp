#pragma once
/// \file wrap_lanes.hpp
/// Box::wrap for V = double or simd::vdouble (a vector of positions at once): the same
/// operations in the same order, its two branches as selects, so that each lane is
/// Box::wrap's result bit for bit (tests/engine/test_lees_edwards.cpp checks the edges).

#include "simd.hpp"

#include <cmath>

namespace staples {

template <class V>
inline void wrap_lanes(V& x, V& y, double L, double shift) {
    using std::floor;
    const V vL(L), half(0.5 * L), vs(shift);
    const V ny = floor((y + half) / vL);
    y = y - ny * vL;
    x = x - ny * vs;
    x = x - floor((x + half) / vL) * vL;
    // Rounding can leave a coordinate exactly at +L/2; the box is half-open.
    const auto top = y >= half;
    const V across = x - vs;
    const V x_top = across - floor((across + half) / vL) * vL;
    y = simd::select(top, y - vL, y);
    x = simd::select(top, x_top, x);
    x = simd::select(x >= half, x - vL, x);
}

}  // namespace staples
