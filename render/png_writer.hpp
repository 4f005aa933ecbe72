#pragma once
/// \file png_writer.hpp
/// PNG files of rendered frames (stb_image_write).

#include "rgba_image.hpp"

#include <filesystem>

namespace staples::render {

/// Writes `image` as an 8-bit RGBA PNG; throws std::runtime_error when it cannot.
void write_png(const std::filesystem::path& file, const RgbaImage& image);

/// Reads an 8-bit PNG into RGBA (for tests and golden images); throws std::runtime_error.
RgbaImage read_png(const std::filesystem::path& file);

}  // namespace staples::render
