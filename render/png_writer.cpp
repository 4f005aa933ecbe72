#include "png_writer.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

#include <stdexcept>

namespace staples::render {

void write_png(const std::filesystem::path& file, const RgbaImage& image) {
    // Under a temporary name, renamed into place: a frame is whole or absent.
    const std::filesystem::path tmp = file.string() + ".tmp";
    if (!stbi_write_png(tmp.c_str(), image.width, image.height, 4, image.pixels.data(), 4 * image.width)) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw std::runtime_error("cannot write " + file.string());
    }
    std::error_code error;
    std::filesystem::rename(tmp, file, error);
    if (error) throw std::runtime_error("cannot rename " + tmp.string() + " into place: " + error.message());
}

RgbaImage read_png(const std::filesystem::path& file) {
    int width = 0, height = 0, channels = 0;
    unsigned char* pixels = stbi_load(file.c_str(), &width, &height, &channels, 4);
    if (pixels == nullptr) throw std::runtime_error("cannot read PNG " + file.string());
    RgbaImage image{width, height, std::vector<std::uint8_t>(pixels, pixels + std::size_t(4) * width * height)};
    stbi_image_free(pixels);
    return image;
}

}  // namespace staples::render
