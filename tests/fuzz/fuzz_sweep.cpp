// libFuzzer harness (issue 16): the sweep file (staples::cli::expand_sweep: TOML, keys,
// aliases, the check that every key set is a scene key (issue 25), the grid and its
// expansion into runs) and the viewer's script
// (staples::ui::parse_script). The first byte picks the parser. Only InputError may
// come out, and memory must stay bounded (a grid is capped at 100000 runs).
#include "error.hpp"
#include "sweep.hpp"
#include "view_script.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
    try {
        if (data[0] & 1)
            (void)staples::ui::parse_script(text, "fuzz.script");
        else
            (void)staples::cli::expand_sweep(text, "fuzz-sweep.toml");
    } catch (const staples::InputError&) {}
    return 0;
}
