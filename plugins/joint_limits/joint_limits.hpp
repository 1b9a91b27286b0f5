// rmp/joint_limits: RMPflow's joint-limit policy (see joint_limits.cpp for the formulas).
#pragma once

#include <string>
#include <vector>

#include <rmpkit/param_fields.hpp>
#include <rmpkit/plugin.hpp>
#include <rmpkit/robot_model.hpp>

namespace rmpkit::plugins {

/// The barrier a(q, q̇) = b⁻² of one joint and its partial derivatives (1/rad, s/rad for revolute joints).
struct JointLimitTerms {
  double a = 1.0;
  double da_dq = 0.0;
  double da_dqd = 0.0;
};

/// Whether a joint has a range to guard: revolute or prismatic, not a mimic joint, finite limits, lower < upper.
bool hasGuardableRange(const Joint& joint);

/// a, ∂a/∂q, ∂a/∂q̇ for one joint at (q, q̇) with limits [lower, upper], speed scale sigma, clamp margin.
JointLimitTerms jointLimitTerms(double q, double qd, double lower, double upper, double sigma, double margin);

/// The proximity barrier of one joint, φ = ζ/d − 1 in a band of width ζ next to each limit (d the distance to it).
struct ProximityTerms {
  double metric = 0.0;      ///< φ(d_l)² + φ(d_u)² (dimensionless)
  double dmetric_dq = 0.0;  ///< its derivative in q (1/rad or 1/m)
  double push = 0.0;        ///< φ(d_l)² − φ(d_u)²: positive pushes up, away from the lower limit
};

/// φ terms for one joint at q with limits [lower, upper], band width zone and clamp margin (fraction of the range).
ProximityTerms proximityTerms(double q, double lower, double upper, double zone, double margin);

/// Leaf on the robot's configuration space: writes the diagonal entries of the guarded joints only.
class JointLimits : public LeafPolicy {
 public:
  /// The parameters, each declared once (declare()) with its default as the initialiser.
  struct Settings {
    std::vector<std::string> joints;  ///< empty: every revolute and prismatic joint with a finite range
    double metric = 0.1;              ///< λ
    double sigma = 0.3;               ///< σ of the velocity gates (rad/s or m/s)
    double nu_p = 0.0;                ///< ν_p, pull towards the rest position (1/s²)
    double nu_d = 1.0;                ///< ν_d, damping (1/s)
    Eigen::VectorXd rest;             ///< q₀ per guarded joint (rad or m); empty: the middles of the ranges
    double zone = 0.2;                ///< ζ, width of the proximity band (rad or m)
    double barrier_metric = 1.0;      ///< μ of the proximity metric
    double barrier = 1.0;             ///< κ of the proximity push (rad/s² or m/s²)
    double margin = 1e-3;             ///< clamp margin, a fraction of the range
    static void declare(ParamFields<Settings>& f);
  };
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
  Settings settings_;
  std::vector<Guarded> guarded_;
  int nv_ = 0;
};

}  // namespace rmpkit::plugins
