// libFuzzer harness (issue 7): the state-file reader, staples::parse_frames (extended
// XYZ), with and without a drag-model conversion, and the checkpoint reader. Only
// InputError may come out, and memory must stay bounded by the input's size.
#include "checkpoint.hpp"
#include "error.hpp"
#include "io.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    // The first byte picks the drag conversion; the rest is the file.
    const std::uint8_t mode = data[0];
    const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
    std::optional<staples::DragModel> drag;
    if (mode % 3 == 1) drag = staples::DragModel::thin_rod;
    if (mode % 3 == 2) drag = staples::DragModel::area;
    try {
        (void)staples::parse_frames(text, "fuzz.xyz", drag, 4);
    } catch (const staples::InputError&) {}
    if (mode & 0x80) {
        try {
            (void)staples::parse_checkpoint(text, "fuzz-checkpoint");
        } catch (const staples::InputError&) {}
    }
    return 0;
}
