// A closed loop of an experiment's tree and adapter driven step by step with a chosen operator input u_H, for the
// adapter plugins' tests (the simulation's loop, without its input source, logs or stop rules).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rmpkit/config.hpp"

namespace rmpkit::test {

/// The experiment loaded from YAML text; `u` (the operator's input, dim H) is the test's to set between steps.
struct AdapterLoop {
  Experiment experiment;
  TreeData data;
  std::unique_ptr<Workspace> workspace;
  Eigen::VectorXd q, v, weights, u;
  double t = 0.0;  ///< s

  /// Loads `yaml` (named `file_name` in messages), prepares the adapter, starts at q0, qd0 with u = 0.
  AdapterLoop(const std::string& yaml, const std::string& file_name);

  /// The node at a tree path (which must exist).
  NodeId id(const std::string& path) const;
  /// α of the node at a tree path.
  double alpha(const std::string& path) const;
  /// The adapter's logged channels (Adapter::channels) now.
  Eigen::VectorXd channels() const;

  /// One control step of dt: pushforward, leaves, adapter update, pullback, resolve, semi-implicit Euler.
  /// Returns the adapter's update result (false: it failed this step).
  bool step();
  /// Steps for `seconds`; false at the first step that fails.
  bool run(double seconds);
};

}  // namespace rmpkit::test
