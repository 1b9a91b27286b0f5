#include "rmpkit/rmp.hpp"

#include <Eigen/Eigenvalues>

#include "rmpkit/capabilities.hpp"

namespace rmpkit {

// Out of line: each interface's type information lives in librmpkit, so that a capability found with dynamic_cast
// is found across plugin libraries built with hidden visibility.
Workspace::~Workspace() = default;
Plugin::~Plugin() = default;
GoalPolicy::~GoalPolicy() = default;
DiagonalMetricLeaf::~DiagonalMetricLeaf() = default;
MapReporting::~MapReporting() = default;
WorldDrawing::~WorldDrawing() = default;
ChannelReporting::~ChannelReporting() = default;

std::string LeafPolicy::checkParent(const ParentSpace& parent) const {
  if (usesPosition() && parent.position_dim != parent.velocity_dim)
    return "reads its parent's coordinates, but the parent's coordinates (" + std::to_string(parent.position_dim) +
           ") and velocity (" + std::to_string(parent.velocity_dim) +
           ") differ in size (a floating base); hang it below a joint-subset or frame map instead";
  if (dim() == kAnyDimension || dim() == parent.velocity_dim) return {};
  return "acts on a space of dimension " + std::to_string(dim()) + ", but its parent has dimension " +
         std::to_string(parent.velocity_dim);
}

RmpNatural toNatural(const RmpCanonical& rmp) { return RmpNatural{rmp.M * rmp.a, rmp.M}; }

RmpCanonical toCanonical(const RmpNatural& rmp, double tolerance) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(0.5 * (rmp.M + rmp.M.transpose()));
  const Eigen::VectorXd& values = solver.eigenvalues();
  const double largest = values.size() ? values.cwiseAbs().maxCoeff() : 0.0;
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(values.size());
  for (Eigen::Index k = 0; k < values.size(); ++k)
    if (values[k] > tolerance * largest) inverse[k] = 1.0 / values[k];
  const Eigen::MatrixXd& V = solver.eigenvectors();
  return RmpCanonical{V * inverse.asDiagonal() * V.transpose() * rmp.f, rmp.M};
}

}  // namespace rmpkit
