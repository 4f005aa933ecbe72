#include "image_compare.hpp"

#include "png_writer.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace staples::render::testing {

ImageDifference compare_images(const RgbaImage& a, const RgbaImage& b) {
    ImageDifference difference;
    if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size()) {
        difference.max_abs = 256;
        return difference;
    }
    long total = 0, different = 0;
    for (std::size_t pixel = 0; pixel < a.pixels.size(); pixel += 4) {
        int largest = 0;
        for (std::size_t channel = 0; channel < 4; ++channel) {
            const int d = std::abs(int(a.pixels[pixel + channel]) - int(b.pixels[pixel + channel]));
            total += d;
            largest = std::max(largest, d);
        }
        difference.max_abs = std::max(difference.max_abs, largest);
        if (largest > 24) ++different;
    }
    difference.mean_abs = double(total) / double(a.pixels.size());
    difference.fraction_different = double(different) / double(a.pixels.size() / 4);
    return difference;
}

std::array<int, 3> pixel_at(const RgbaImage& image, const ViewTransform& view, double x, double y) {
    const int column = int(std::floor(view.pixel_x(x)));
    const int row = int(std::floor(view.pixel_y(y)));
    if (column < 0 || row < 0 || column >= image.width || row >= image.height) return {-1, -1, -1};
    const std::uint8_t* p = image.at(column, row);
    return {p[0], p[1], p[2]};
}

std::array<int, 3> as_bytes(const Rgba& color) {
    return {int(std::lround(color.r * 255)), int(std::lround(color.g * 255)), int(std::lround(color.b * 255))};
}

bool near(const std::array<int, 3>& a, const std::array<int, 3>& b, int tolerance) {
    for (int k = 0; k < 3; ++k)
        if (std::abs(a[k] - b[k]) > tolerance) return false;
    return true;
}

std::string golden_directory() { return STAPLES_RENDER_GOLDEN_DIR; }

bool updating_goldens() {
    const char* flag = std::getenv("STAPLES_UPDATE_GOLDEN");
    return flag != nullptr && std::strcmp(flag, "1") == 0;
}

std::string keep_actual_image(const std::string& name, const RgbaImage& image) {
    const std::filesystem::path dir = std::filesystem::path(STAPLES_TEST_TMP) / "golden_actual";
    std::filesystem::create_directories(dir);
    const std::filesystem::path file = dir / (name + "_actual.png");
    write_png(file, image);
    return file.string();
}

}  // namespace staples::render::testing
