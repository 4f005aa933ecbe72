#pragma once
/// \file observables.hpp
/// The [observables] table of a scene turned into a writer (writer.hpp): streaming
/// accumulators of the paper's observables, written out at the end of the run.

#include "writer.hpp"
#include "scene.hpp"

#include <memory>

namespace staples {

/// Builds the writer the scene's [observables] table asks for; throws InputError
/// (file, line, key) on bad keys or values.
std::unique_ptr<Writer> make_observables(const toml::table& table, const Scene& scene);

}  // namespace staples
