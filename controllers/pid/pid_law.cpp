#include "controllers/pid/pid_law.hpp"

#include <cmath>

namespace ipbench::controllers {

void FilteredDerivative::configure(double tf, double period_s) {
  tf_s = tf;
  a = std::exp(-period_s / tf);
  reset();
}

PidStates pid_states(const PidGains& g) {
  PidStates s;
  if (g.ki > 0.0) s.integral = s.count++;
  if (g.kd > 0.0) s.theta_filter = s.count++;
  if (g.cascade && g.kd_x > 0.0) s.x_filter = s.count++;
  return s;
}

control::StateSpace pid_state_space(const PidGains& g) {
  const PidStates st = pid_states(g);
  const int n = st.count;
  control::StateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(n, n);
  ss.B = Eigen::MatrixXd::Zero(n, 2);
  ss.C = Eigen::MatrixXd::Zero(1, n);
  ss.D = Eigen::MatrixXd::Zero(1, 2);
  // The error e = theta_ref - theta as a row over [states | inputs (x~, theta)].
  Eigen::RowVectorXd e_state = Eigen::RowVectorXd::Zero(n);
  Eigen::RowVector2d e_in(0.0, -1.0);
  if (g.cascade) {
    e_in(0) += g.kp_x;
    if (st.x_filter >= 0) {
      // d/dt(x)_f = (x~ - z_x) / tf_x, z_x' = (x~ - z_x) / tf_x
      e_in(0) += g.kd_x / g.tf_x_s;
      e_state(st.x_filter) -= g.kd_x / g.tf_x_s;
      ss.A(st.x_filter, st.x_filter) = -1.0 / g.tf_x_s;
      ss.B(st.x_filter, 0) = 1.0 / g.tf_x_s;
    }
  }
  // u = kp e + v - kd d/dt(theta)_f
  ss.C += g.kp * e_state;
  ss.D += g.kp * e_in;
  if (st.integral >= 0) {
    // v' = ki e
    ss.A.row(st.integral) += g.ki * e_state;
    ss.B.row(st.integral) += g.ki * e_in;
    ss.C(st.integral) += 1.0;
  }
  if (st.theta_filter >= 0) {
    // d/dt(theta)_f = (theta - z_th) / tf, z_th' = (theta - z_th) / tf
    ss.A(st.theta_filter, st.theta_filter) = -1.0 / g.tf_s;
    ss.B(st.theta_filter, 1) = 1.0 / g.tf_s;
    ss.D(0, 1) -= g.kd / g.tf_s;
    ss.C(st.theta_filter) += g.kd / g.tf_s;
  }
  return ss;
}

Eigen::RowVector4d pid_equivalent_state_feedback(const PidGains& g) {
  const double kx = g.cascade ? g.kp * g.kp_x : 0.0, kxd = g.cascade ? g.kp * g.kd_x : 0.0;
  return Eigen::RowVector4d(-kx, -kxd, g.kp, g.kd);
}

PidGains pid_from_state_feedback(const Eigen::RowVector4d& K, const PidGains& filters) {
  PidGains g = filters;
  g.kp = K(2);
  g.kd = K(3);
  g.ki = 0.0;
  g.cascade = true;
  g.kp_x = -K(0) / K(2);
  g.kd_x = -K(1) / K(2);
  return g;
}

}  // namespace ipbench::controllers
