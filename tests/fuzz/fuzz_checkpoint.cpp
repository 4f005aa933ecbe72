// libFuzzer harness (issue 16): checkpoint files. A mutated checkpoint almost always
// fails its checksum, so each input is also parsed with its checksum line recomputed,
// which lets the fuzzer reach the token parser behind it; the sampler's saved state
// (observables) is loaded into a sampler too. Only InputError may come out.
#include "checkpoint.hpp"
#include "error.hpp"
#include "observables.hpp"
#include "scene.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

namespace {

const staples::Scene& scene() {
    static const staples::Scene s = staples::parse_scene(
        "[system]\nN = 4\nphi0 = 0.1\n[[stage]]\nprotocol = \"shear\"\nrate = 1e-3\nstrain = 1\n"
        "[observables]\nevery = 1\n",
        "fuzz.toml", ".");
    return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string raw(reinterpret_cast<const char*>(data), size);
    try {
        (void)staples::parse_checkpoint(raw, "fuzz-checkpoint");
    } catch (const staples::InputError&) {}
    std::string body = raw;
    if (const auto at = body.rfind("\nchecksum "); at != std::string::npos) body.resize(at + 1);
    const std::string fixed = body + "checksum " + staples::hex64(staples::fnv1a64(body)) + "\n";
    try {
        const staples::Checkpoint c = staples::parse_checkpoint(fixed, "fuzz-checkpoint");
        auto observables = staples::make_observables(*scene().observables, scene());
        for (const auto& [name, tokens] : c.writers) {
            if (name != "observables") continue;
            std::istringstream in(tokens);
            observables->load(in);
        }
    } catch (const staples::InputError&) {}
    return 0;
}
