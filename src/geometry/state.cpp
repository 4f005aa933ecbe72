#include "state.hpp"

namespace staples {

void State::wrap_positions() {
    const Box b = box();
    for (auto& r : position) r = b.wrap(r);
}

}  // namespace staples
