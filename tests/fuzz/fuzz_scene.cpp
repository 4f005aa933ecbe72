// libFuzzer harness (issue 7): the scene parser, staples::parse_scene, and the
// [observables] table reader behind it. Every input must parse or throw InputError;
// anything else (another exception, a crash, a sanitizer report, a hang) is a bug.
#include "error.hpp"
#include "observables.hpp"
#include "scene.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const staples::Scene scene = staples::parse_scene(text, "fuzz.toml", "/nonexistent-fuzz-dir");
        if (scene.observables) (void)staples::make_observables(*scene.observables, scene);
    } catch (const staples::InputError&) {}
    return 0;
}
