#pragma once
// The two plant presets as control::CartPoleParameters, for the control-layer tests (which link no plant).
#include "control/linear_model.hpp"

namespace ipbench::test {

/// The CTMS example's plant: Table 2 with I = 0.006 kg m^2 (the default parameters are the paper preset).
inline control::CartPoleParameters ctms() {
  control::CartPoleParameters p;
  p.pole_inertia_kgm2 = 0.006;
  return p;
}

}  // namespace ipbench::test
