#include "support/random_state.hpp"

#include <cmath>

namespace rmpkit::test {

Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> normal;
  Eigen::VectorXd q = model.neutralConfiguration();
  for (const auto& joint : model.joints()) {
    if (joint.nq == 1) {
      const double lo = std::isfinite(joint.limits.lower) ? joint.limits.lower : -M_PI;
      const double hi = std::isfinite(joint.limits.upper) ? joint.limits.upper : M_PI;
      q[joint.q_index] = lo + (hi - lo) * 0.5 * (unit(rng) + 1.0);
    } else if (joint.type == JointType::Floating) {
      for (int k = 0; k < 3; ++k) q[joint.q_index + k] = unit(rng);
      Eigen::Vector4d quaternion(normal(rng), normal(rng), normal(rng), normal(rng));
      q.segment<4>(joint.q_index + 3) = quaternion.normalized();
    }
  }
  return q;
}

Eigen::VectorXd randomVelocity(const RobotModel& model, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> unit(-scale, scale);
  Eigen::VectorXd v(model.nv());
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = unit(rng);
  return v;
}

}  // namespace rmpkit::test
