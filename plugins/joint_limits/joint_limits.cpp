// rmp/joint_limits: RMPflow's joint-limit policy on every bounded joint, hanging directly below the root.
//
//   limits:
//     type: rmp/joint_limits
//     params: {metric: 0.1, sigma: 0.3, nu_d: 1.0}
//
// Per joint with limits [l, u]: s = (q − l)/(u − l), d = 4 s (1 − s),
// α_l = 1 − exp(−min(q̇, 0)² / 2σ²), α_u = 1 − exp(−max(q̇, 0)² / 2σ²),
// b = s (α_u d + 1 − α_u) + (1 − s)(α_l d + 1 − α_l), a = b⁻²,
// M = λ a + ½ λ q̇ ∂a/∂q̇,  f = λ a (ν_p (q₀ − q) − ν_d q̇) − ½ λ (∂a/∂q) q̇².
// The metric grows without bound only while moving towards a limit. That velocity gate alone lets a joint
// creep through a limit under a steady pull (at q̇ → 0 the barrier vanishes), so [choice] a proximity barrier
// is added in a band of width ζ next to each limit: with d_l = q − l, d_u = u − q and φ(d) = ζ/d − 1 for d < ζ
// (else 0), a second GDS with metric m_b = μ (φ(d_l)² + φ(d_u)²) and acceleration κ (φ(d_l)² − φ(d_u)²) − ν_d q̇
// adds M += m_b, f += m_b (κ (φ_l² − φ_u²) − ν_d q̇) − ½ (∂m_b/∂q) q̇². It is zero (with its slope) outside the
// band and grows without bound at the limit whatever the speed. μ = κ = 0 gives RMPflow's form exactly.
// s, d_l and d_u are clamped to a margin of the range, so a joint pushed past its limit still gets the largest
// metric and push.
#include "joint_limits.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <rmpkit/kinematics.hpp>
#include <rmpkit/plugin_helpers.hpp>

namespace rmpkit::plugins {

bool hasGuardableRange(const Joint& joint) {
  // A continuous joint has finite limits only where a mimic joint narrowed them (its box is then guarded too).
  const bool limited_type = joint.type == JointType::Revolute || joint.type == JointType::Prismatic ||
                            joint.type == JointType::Continuous;
  return !joint.isMimic() && limited_type && std::isfinite(joint.limits.lower) && std::isfinite(joint.limits.upper) &&
         joint.limits.lower < joint.limits.upper;
}

JointLimitTerms jointLimitTerms(double q, double qd, double lower, double upper, double sigma, double margin) {
  const double range = upper - lower;
  double s = (q - lower) / range;
  double ds_dq = 1.0 / range;
  if (s < margin || s > 1.0 - margin) {  // outside: hold the edge value, no position gradient
    s = s < margin ? margin : 1.0 - margin;
    ds_dq = 0.0;
  }
  const double d = 4.0 * s * (1.0 - s);
  const double dd_ds = 4.0 * (1.0 - 2.0 * s);
  const double gauss = std::exp(-qd * qd / (2.0 * sigma * sigma));
  const double alpha_l = qd < 0.0 ? 1.0 - gauss : 0.0;
  const double alpha_u = qd > 0.0 ? 1.0 - gauss : 0.0;
  const double dalpha_l = qd < 0.0 ? gauss * qd / (sigma * sigma) : 0.0;  // d α_l / d q̇
  const double dalpha_u = qd > 0.0 ? gauss * qd / (sigma * sigma) : 0.0;  // d α_u / d q̇
  const double upper_part = alpha_u * d + 1.0 - alpha_u;
  const double lower_part = alpha_l * d + 1.0 - alpha_l;
  const double b = s * upper_part + (1.0 - s) * lower_part;
  const double db_ds = upper_part - lower_part + (s * alpha_u + (1.0 - s) * alpha_l) * dd_ds;
  const double db_dqd = s * (d - 1.0) * dalpha_u + (1.0 - s) * (d - 1.0) * dalpha_l;
  JointLimitTerms terms;
  terms.a = 1.0 / (b * b);
  terms.da_dq = -2.0 / (b * b * b) * db_ds * ds_dq;
  terms.da_dqd = -2.0 / (b * b * b) * db_dqd;
  return terms;
}

ProximityTerms proximityTerms(double q, double lower, double upper, double zone, double margin) {
  const double floor = margin * (upper - lower);
  // φ(d) = ζ/d − 1 inside the band, held at its floor value below the floor; dφ/dd = −ζ/d² in between.
  auto phi = [&](double d, double& dphi_dd) {
    dphi_dd = 0.0;
    if (d >= zone) return 0.0;
    if (d <= floor) return zone / floor - 1.0;
    dphi_dd = -zone / (d * d);
    return zone / d - 1.0;
  };
  double dphi_l = 0.0, dphi_u = 0.0;
  const double phi_l = phi(q - lower, dphi_l), phi_u = phi(upper - q, dphi_u);
  ProximityTerms terms;
  terms.metric = phi_l * phi_l + phi_u * phi_u;
  terms.dmetric_dq = 2.0 * (phi_l * dphi_l - phi_u * dphi_u);  // d(q − l)/dq = 1, d(u − q)/dq = −1
  terms.push = phi_l * phi_l - phi_u * phi_u;
  return terms;
}

void JointLimits::Settings::declare(ParamFields<Settings>& f) {
  f.list("joints", &Settings::joints, "bounded joints to guard; empty: every revolute and prismatic joint with finite limits, lower < upper");
  f.number("metric", &Settings::metric, "metric scale λ", "").min(0, true);
  f.number("sigma", &Settings::sigma, "speed scale σ of the velocity gates α_l, α_u", "rad/s or m/s").min(0, true);
  f.number("nu_p", &Settings::nu_p, "gain ν_p of the pull towards the rest position", "1/s^2").min(0);
  f.number("nu_d", &Settings::nu_d, "damping ν_d", "1/s").min(0);
  f.vector("rest", -1, &Settings::rest, "rest position q₀ per guarded joint; empty: the middle of each range",
           "rad or m");
  f.number("zone", &Settings::zone, "width ζ of the band next to each limit where the proximity barrier acts",
           "rad or m").min(0, true);
  f.number("barrier_metric", &Settings::barrier_metric,
           "scale μ of the proximity metric μ φ², φ = ζ/d − 1; 0: RMPflow's form alone", "").min(0);
  f.number("barrier", &Settings::barrier, "gain κ of the proximity push κ (φ(d_l)² − φ(d_u)²)", "rad/s^2 or m/s^2")
      .min(0);
  f.number("margin", &Settings::margin, "s is clamped to [margin, 1 - margin], d_l and d_u to margin·(u − l)", "")
      .min(0, true).max(0.1);
}

ParamSchema JointLimits::schema() { return ParamFields<Settings>::schema(); }

JointLimits::JointLimits(const PluginContext& context) : settings_(ParamFields<Settings>::read(context.params)) {
  if (!context.robot) throw ParameterError("", "needs a robot, and this tree has none");
  const RobotModel& robot = *context.robot;
  nv_ = robot.nv();
  std::vector<std::string> names = settings_.joints;
  const bool all = names.empty();
  if (all)
    for (const auto& joint : robot.joints())
      if (hasGuardableRange(joint)) names.push_back(joint.name);
  if (names.empty()) throw ParameterError("joints", "robot '" + robot.name() + "' has no bounded joint to guard");
  for (std::size_t k = 0; k < names.size(); ++k) {
    const Joint& joint = requireCoordinateJoint(robot, names[k], "joints", static_cast<int>(k),
                                                "its limits already narrow its master's, guard the master");
    if (joint.type != JointType::Revolute && joint.type != JointType::Prismatic && !hasGuardableRange(joint))
      throw ParameterError("joints", "joint '" + names[k] + "' is " + jointTypeName(joint.type) +
                                         " and has no position limits; expected revolute or prismatic joints",
                           "", static_cast<int>(k));
    if (!hasGuardableRange(joint)) {
      std::ostringstream range;
      range << "[" << joint.limits.lower << ", " << joint.limits.upper << "]";
      throw ParameterError("joints", "joint '" + names[k] + "' has the range " + range.str() +
                                         "; expected finite limits with lower < upper to guard",
                           "", static_cast<int>(k));
    }
    guarded_.push_back(Guarded{joint.q_index, joint.v_index, joint.limits.lower, joint.limits.upper,
                               0.5 * (joint.limits.lower + joint.limits.upper)});
  }
  const Eigen::VectorXd& rest = settings_.rest;
  if (rest.size() != 0) {
    if (rest.size() != static_cast<Eigen::Index>(guarded_.size()))
      throw ParameterError("rest", "got " + std::to_string(rest.size()) + " values, expected " +
                                       std::to_string(guarded_.size()) + " (one per guarded joint)");
    for (std::size_t k = 0; k < guarded_.size(); ++k) guarded_[k].rest = rest[static_cast<Eigen::Index>(k)];
  }
}

std::string JointLimits::checkParent(const ParentSpace& parent) const {
  if (!parent.is_root || parent.robot == nullptr || parent.robot->nv() != nv_)
    return "reads joint coordinates by their index in the configuration, so it must hang directly below the root "
           "of the tree's robot";
  return {};
}

bool JointLimits::evaluate(const LeafInput& in, LeafOutput& out, Workspace*) const {
  const Settings& s = settings_;
  const double lambda = s.metric;
  for (const Guarded& g : guarded_) {
    const double q = in.x[g.q_index], qd = in.xd[g.v_index];
    const JointLimitTerms t = jointLimitTerms(q, qd, g.lower, g.upper, s.sigma, s.margin);
    const double G = lambda * t.a;
    const ProximityTerms p = proximityTerms(q, g.lower, g.upper, s.zone, s.margin);
    const double m_b = s.barrier_metric * p.metric, dm_b = s.barrier_metric * p.dmetric_dq;
    out.M(g.v_index, g.v_index) = G + 0.5 * lambda * qd * t.da_dqd + m_b;
    out.f[g.v_index] = G * (s.nu_p * (g.rest - q) - s.nu_d * qd) - 0.5 * lambda * t.da_dq * qd * qd +
                       m_b * (s.barrier * p.push - s.nu_d * qd) - 0.5 * dm_b * qd * qd;
  }
  return true;
}

}  // namespace rmpkit::plugins

RMPKIT_PLUGIN_LIBRARY(rmpkit::leafPlugin<rmpkit::plugins::JointLimits>(
    "rmp/joint_limits", "RMPflow joint-limit policy on every bounded joint (below the root)"))
