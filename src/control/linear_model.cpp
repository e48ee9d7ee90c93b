#include "control/linear_model.hpp"

#include <stdexcept>
#include <string>

namespace ipbench::control {

int state_index(std::string_view name) {
  for (int i = 0; i < kStateSize; ++i)
    if (kStateNames[i] == name) return i;
  return -1;
}

double cartpole_psi(const CartPoleParameters& p) {
  const double ml = p.pole_mass_kg * p.pole_com_length_m;
  return (p.cart_mass_kg + p.pole_mass_kg) *
             (p.pole_inertia_kgm2 + p.pole_mass_kg * p.pole_com_length_m * p.pole_com_length_m) -
         ml * ml;
}

StateSpace analytic_cartpole(const CartPoleParameters& p) {
  const double M = p.cart_mass_kg, m = p.pole_mass_kg, I = p.pole_inertia_kgm2, l = p.pole_com_length_m;
  const double b = p.cart_damping_Nspm, g = p.gravity_mps2;
  const double psi = cartpole_psi(p);
  if (!(psi > 0.0))
    throw std::invalid_argument("analytic_cartpole: psi = (M+m)(I+ml^2)-(ml)^2 = " + std::to_string(psi) +
                                " must be positive (M=" + std::to_string(M) + ", m=" + std::to_string(m) +
                                ", I=" + std::to_string(I) + ", l=" + std::to_string(l) + ")");
  const double J = I + m * l * l;  // pole inertia about the pivot
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(4, 4);
  s.A(0, 1) = 1.0;
  s.A(1, 1) = -J * b / psi;
  s.A(1, 2) = m * m * g * l * l / psi;
  s.A(2, 3) = 1.0;
  s.A(3, 1) = -m * l * b / psi;
  s.A(3, 2) = m * g * l * (M + m) / psi;
  s.B = Eigen::MatrixXd::Zero(4, 1);
  s.B(1, 0) = J / psi;
  s.B(3, 0) = m * l / psi;
  s.C = Eigen::MatrixXd::Identity(4, 4);
  s.D = Eigen::MatrixXd::Zero(4, 1);
  return s;
}

StateSpace measured_plant(const StateSpace& plant, const Eigen::MatrixXd& C) {
  if (C.cols() != plant.A.rows())
    throw std::invalid_argument("measured_plant: C has " + std::to_string(C.cols()) + " columns for " +
                                std::to_string(plant.A.rows()) + " states");
  StateSpace s = plant;
  s.C = C;
  s.D = Eigen::MatrixXd::Zero(C.rows(), plant.B.cols());
  return s;
}

Eigen::MatrixXd output_matrix(const std::vector<std::string>& output_names) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(output_names.size()), kStateSize);
  for (size_t r = 0; r < output_names.size(); ++r) {
    const int i = state_index(output_names[r]);
    if (i < 0)
      throw std::invalid_argument("unknown output '" + output_names[r] + "'; expected x, x_dot, theta or theta_dot");
    C(static_cast<Eigen::Index>(r), i) = 1.0;
  }
  return C;
}

}  // namespace ipbench::control
