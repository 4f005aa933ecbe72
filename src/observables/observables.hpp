#pragma once
/// \file observables.hpp
/// The [observables] table of a scene turned into a writer (writer.hpp): streaming
/// accumulators of the paper's observables, written out at the end of the run.

#include "output_dir.hpp"
#include "scene.hpp"
#include "writer.hpp"

#include <memory>

namespace staples {

/// Builds the writer the scene's [observables] table asks for; throws InputError
/// (file, line, key) on bad keys or values. The files it writes are noted in `outputs`
/// (the run's; output_dir.hpp), or without one in a set of the writer's own.
std::unique_ptr<Writer> make_observables(const toml::table& table, const Scene& scene, OutputSet* outputs = nullptr);

}  // namespace staples
