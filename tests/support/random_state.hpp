// Random states of a robot for tests: configurations inside the joint limits and bounded velocities.
#pragma once

#include <random>

#include <Eigen/Core>

#include "rmpkit/robot_model.hpp"

namespace rmpkit::test {

/// Uniform configuration inside bounded limits ([-pi, pi] for unbounded ones); random poses for floating joints.
Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng);
/// Velocity with entries uniform in [-scale, scale].
Eigen::VectorXd randomVelocity(const RobotModel& model, std::mt19937& rng, double scale = 1.0);

}  // namespace rmpkit::test
