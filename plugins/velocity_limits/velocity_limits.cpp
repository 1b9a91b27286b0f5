// rmp/velocity_limits: per joint, acts only above v_max − Δ and pushes the speed back, below the root.
//
//   speed:
//     type: rmp/velocity_limits
//     params: {margin: 0.3, gain: 10, metric: 10}
//
// With v_max the URDF velocity limit times `scale`, v_on = v_max − Δ and excess e = |q̇| − v_on:
// e <= 0: M = 0, f = 0 (the policy is silent); e > 0: w = min(e/Δ, 1)², M = m w,
// a = −k (q̇ − sign(q̇) v_on), f = M a. The metric rises smoothly from zero at v_on to m at v_max.
#include <cmath>

#include <rmpkit/param_fields.hpp>
#include <rmpkit/plugin.hpp>
#include <rmpkit/plugin_helpers.hpp>

namespace {

class VelocityLimits : public rmpkit::LeafPolicy {
 public:
  /// The parameters, each declared once with its default as the initialiser.
  struct Settings {
    std::vector<std::string> joints;  ///< empty: every 1-DoF joint with a velocity limit
    double scale = 1.0;               ///< v_max as a fraction of the URDF limit
    double margin = 0.3;              ///< Δ (rad/s or m/s)
    double gain = 10.0;               ///< k (1/s)
    double metric = 10.0;             ///< m reached at v_max
    static void declare(rmpkit::ParamFields<Settings>& f) {
      f.list("joints", &Settings::joints, "joints to guard; empty: every 1-DoF joint with a URDF velocity limit");
      f.number("scale", &Settings::scale, "fraction of the URDF velocity limit taken as v_max", "")
          .min(0, true).max(1.0);
      f.number("margin", &Settings::margin, "Δ: the policy acts above v_max - Δ", "rad/s or m/s").min(0, true);
      f.number("gain", &Settings::gain, "k in a = -k (qd - sign(qd) v_on)", "1/s").min(0, true);
      f.number("metric", &Settings::metric, "metric m reached at v_max", "").min(0, true);
    }
  };
  static rmpkit::ParamSchema schema() { return rmpkit::ParamFields<Settings>::schema(); }

  explicit VelocityLimits(const rmpkit::PluginContext& context)
      : settings_(rmpkit::ParamFields<Settings>::read(context.params)) {
    if (!context.robot) throw rmpkit::ParameterError("", "needs a robot, and this tree has none");
    const rmpkit::RobotModel& robot = *context.robot;
    nv_ = robot.nv();
    std::vector<std::string> names = settings_.joints;
    if (names.empty())
      for (const auto& joint : robot.joints())
        if (joint.nv == 1 && std::isfinite(joint.limits.velocity)) names.push_back(joint.name);
    if (names.empty())
      throw rmpkit::ParameterError("joints", "robot '" + robot.name() + "' has no 1-DoF joint with a velocity limit");
    for (std::size_t k = 0; k < names.size(); ++k) {
      const rmpkit::Joint& joint = rmpkit::requireCoordinateJoint(
          robot, names[k], "joints", static_cast<int>(k),
          "its speed limit already narrows its master's, guard the master");
      if (joint.nv != 1 || !std::isfinite(joint.limits.velocity))
        throw rmpkit::ParameterError("joints", "joint '" + names[k] + "' has no velocity limit in the URDF", "",
                                     static_cast<int>(k));
      const double v_max = settings_.scale * joint.limits.velocity;
      if (v_max <= settings_.margin)
        throw rmpkit::ParameterError("margin", "is not below v_max = " + std::to_string(v_max) + " of joint '" +
                                                   names[k] + "'");
      guarded_.push_back(Guarded{joint.v_index, v_max - settings_.margin});
    }
  }

  int dim() const override { return nv_; }
  bool usesPosition() const override { return false; }
  std::string checkParent(const rmpkit::ParentSpace& parent) const override {
    if (!parent.is_root || parent.robot == nullptr || parent.robot->nv() != nv_)
      return "reads joint velocities by their index, so it must hang directly below the root of the tree's robot";
    return {};
  }

  bool evaluate(const rmpkit::LeafInput& in, rmpkit::LeafOutput& out, rmpkit::Workspace*) const override {
    for (const Guarded& g : guarded_) {
      const double qd = in.xd[g.v_index];
      const double excess = std::abs(qd) - g.v_on;
      if (excess <= 0.0) continue;  // outputs stay zero: the tree zeroes them
      const double ratio = std::min(excess / settings_.margin, 1.0);
      const double M = settings_.metric * ratio * ratio;
      const double a = -settings_.gain * (qd - std::copysign(g.v_on, qd));
      out.M(g.v_index, g.v_index) = M;
      out.f[g.v_index] = M * a;
    }
    return true;
  }

 private:
  struct Guarded {
    int v_index;
    double v_on;
  };
  Settings settings_;
  std::vector<Guarded> guarded_;
  int nv_ = 0;
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::leafPlugin<VelocityLimits>(
    "rmp/velocity_limits", "per-joint speed limit, active only above v_max - margin (below the root)"))
