// YAML text of numbers, for tests and benchmarks that write configurations or overrides (header-only).
#pragma once

#include <sstream>
#include <string>

#include <Eigen/Core>

namespace rmpkit::test {

/// A vector as a YAML flow list "[a, b, ...]", every entry with 17 significant digits (round-trips exactly).
inline std::string yamlList(const Eigen::VectorXd& values) {
  std::ostringstream text;
  text.precision(17);
  text << "[";
  for (Eigen::Index i = 0; i < values.size(); ++i) text << (i ? ", " : "") << values[i];
  text << "]";
  return text.str();
}

}  // namespace rmpkit::test
