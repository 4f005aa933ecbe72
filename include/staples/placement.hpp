#pragma once
/// \file placement.hpp
/// Initial states by random sequential addition (docs/physics.md, "Initial states").

#include "state.hpp"

#include <atomic>
#include <cstdint>

namespace staples {

/// True when some rod of staple i comes within D of a rod of staple j or of any image of j.
bool staples_overlap(const StapleShape& shape, const Box& box, const Eigen::Vector2d& ri, double theta_i,
                     const Eigen::Vector2d& rj, double theta_j);
/// The same with the contact distance given (disks of two sizes: (D_i + D_j)/2) and the
/// scale of each body (polydisperse rods: d / D, StapleShape::scale).
bool staples_overlap(const StapleShape& shape, const Box& box, const Eigen::Vector2d& ri, double theta_i,
                     const Eigen::Vector2d& rj, double theta_j, double contact, double scale_i = 1.0,
                     double scale_j = 1.0);

/// Places N staples one by one at uniform random positions and angles in the box of
/// packing fraction phi, rejecting overlaps; at most 10^4 N attempts in all. Throws
/// SimulationError saying how many were placed and what phi that is when it gives up,
/// and InputError when the box would be smaller than docs/physics.md allows. Disks
/// without sizes get them first (assign_particle_sizes with the same seed).
/// Every 4096 attempts it looks at `stop` (and at the run's stop_flag(), error.hpp) and
/// throws Interrupted when one is set.
State random_sequential_addition(const StapleShape& shape, int N, double phi, std::uint64_t seed,
                                 const std::atomic<bool>* stop = nullptr);

/// The largest phi0 a scene may ask random sequential addition for: above the RSA
/// jamming limit of any shape of its kind (docs/outputs.md, "Inputs checked at the
/// door"), so a larger phi0 is refused when the scene is read. Below it RSA may still give up (a
/// staple of A = 4 stops near 0.4): the run reports that as an input error too.
double rsa_phi_limit(const StapleShape& shape);

}  // namespace staples
