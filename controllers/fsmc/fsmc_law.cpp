#include "controllers/fsmc/fsmc_law.hpp"

namespace ipbench::controllers {

Eigen::RowVector4d fsmc_linear_gain(const Eigen::Matrix4d& A, const Eigen::RowVector4d& c, double eta) {
  return c * A + eta * c;
}

}  // namespace ipbench::controllers
