// rmp/joint_limits: RMPflow's joint-limit policy (see joint_limits.cpp for the formulas).
#pragma once

#include <vector>

#include <rmpkit/plugin.hpp>

namespace rmpkit::plugins {

/// The barrier a(q, q̇) = b⁻² of one joint and its partial derivatives (1/rad, s/rad for revolute joints).
struct JointLimitTerms {
  double a = 1.0;
  double da_dq = 0.0;
  double da_dqd = 0.0;
};

/// a, ∂a/∂q, ∂a/∂q̇ for one joint at (q, q̇) with limits [lower, upper], speed scale sigma, clamp margin.
JointLimitTerms jointLimitTerms(double q, double qd, double lower, double upper, double sigma, double margin);

/// Leaf on the robot's configuration space: writes the diagonal entries of the guarded joints only.
class JointLimits : public LeafPolicy {
 public:
  static ParamSchema schema();
  explicit JointLimits(const PluginContext& context);
  int dim() const override { return nv_; }
  std::string checkParent(const ParentSpace& parent) const override;
  bool evaluate(const LeafInput& in, LeafOutput& out, Workspace*) const override;

 private:
  struct Guarded {
    int q_index, v_index;
    double lower, upper, rest;
  };
  std::vector<Guarded> guarded_;
  double lambda_, sigma_, nu_p_, nu_d_, barrier_, margin_;
  int nv_ = 0;
};

}  // namespace rmpkit::plugins
