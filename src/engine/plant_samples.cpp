#include "engine/plant_samples.hpp"

#include <fmt/format.h>

#include <random>

namespace ipbench::engine {
namespace {

std::string num(double v) { return fmt::format("{:.17g}", v); }  // round-trips exactly through --set

}  // namespace

std::vector<std::string> perturbed_plant_sets(const control::CartPoleParameters& p, std::uint64_t seed, int k,
                                              double uncertainty) {
  std::mt19937_64 rng(seed * 1000003ULL + static_cast<std::uint64_t>(k));
  std::uniform_real_distribution<double> u(1.0 - uncertainty, 1.0 + uncertainty);
  const double factors[5] = {u(rng), u(rng), u(rng), u(rng), u(rng)};
  return {"plant.cart_mass_kg=" + num(p.cart_mass_kg * factors[0]),
          "plant.pole_mass_kg=" + num(p.pole_mass_kg * factors[1]),
          "plant.pole_inertia_kgm2=" + num(p.pole_inertia_kgm2 * factors[2]),
          "plant.pole_com_length_m=" + num(p.pole_com_length_m * factors[3]),
          "plant.cart_damping_Nspm=" + num(p.cart_damping_Nspm * factors[4])};
}

}  // namespace ipbench::engine
