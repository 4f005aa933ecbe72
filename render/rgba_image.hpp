#pragma once
/// \file rgba_image.hpp
/// A rendered frame in memory.

#include <cstdint>
#include <vector>

namespace staples::render {

/// 8-bit RGBA pixels, rows from the top of the image down (as PNG and video expect).
struct RgbaImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> pixels;  ///< 4 * width * height bytes

    /// The four bytes of pixel (column x, row y from the top).
    const std::uint8_t* at(int x, int y) const { return pixels.data() + 4 * (std::size_t(y) * width + x); }
};

}  // namespace staples::render
