#pragma once
// Monte Carlo plants: the physical parameters of a plant scaled by independent factors U(1 - u, 1 + u), as --set
// assignments on its scenario. Table 4's robustness row and `ipbench tune`'s optional Monte Carlo episodes draw
// them the same way: one random stream per sample k, so a sample does not depend on how work is split.
#include <cstdint>
#include <string>
#include <vector>

#include "control/linear_model.hpp"

namespace ipbench::engine {

/// The --set assignments of Monte Carlo sample k (cart and pole mass, pole inertia, centre-of-mass distance, cart
/// damping, each times its own factor in [1 - uncertainty, 1 + uncertainty]) drawn from stream (seed, k).
std::vector<std::string> perturbed_plant_sets(const control::CartPoleParameters& nominal, std::uint64_t seed, int k,
                                              double uncertainty);

}  // namespace ipbench::engine
