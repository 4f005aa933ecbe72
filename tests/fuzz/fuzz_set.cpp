// libFuzzer harness (issue 7): the --set override parser, staples::apply_override, on a
// small base table, then the whole scene with those overrides. The input is up to 8
// assignments, one per line. Only InputError may come out.
#include "error.hpp"
#include "scene.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {
const char* base_scene = R"(
[system]
N = 16
phi0 = 0.2
seed = 1

[integrator]
method = "heun"
dt = 0.02

[[stage]]
protocol = "compress"
rate = 1e-3
until_phi = 0.3

[[stage]]
protocol = "shear"
rate = 1e-3
strain = 1.0

[output]
every = 1.0
columns = ["t", "phi", "p"]
)";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> sets;
    std::size_t start = 0;
    while (start <= text.size() && sets.size() < 8) {
        const std::size_t end = text.find('\n', start);
        sets.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
        if (end == std::string::npos) break;
        start = end + 1;
    }
    try {
        toml::table root = toml::parse(base_scene);
        for (const auto& s : sets) staples::apply_override(root, s);
    } catch (const staples::InputError&) {}
    try {
        (void)staples::parse_scene(base_scene, "base.toml", "/nonexistent-fuzz-dir", sets);
    } catch (const staples::InputError&) {}
    return 0;
}
