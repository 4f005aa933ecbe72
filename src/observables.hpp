#pragma once
/// \file observables.hpp
/// The [observables] table of a scene turned into a Sampler.

#include "sampler.hpp"
#include "scene.hpp"

#include <memory>

namespace staples {

/// Builds the sampler the scene's [observables] table asks for; throws InputError
/// (file, line, key) on bad keys or values.
std::unique_ptr<Sampler> make_observables(const toml::table& table, const Scene& scene);

}  // namespace staples
