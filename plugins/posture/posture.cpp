// rmp/posture: a c-space target on the robot's 1-DoF joints, below the root (fixed and floating bases):
// a = k_p (q₀ − q) − k_d q̇ per guarded joint, M = m on those joints. A weak regulariser for redundant robots.
// With ik_link, q₀ is the inverse-kinematics solution of that link's pose goal nearest `goal` (global guidance for
// a reactive tree): solved when the tree is built, re-solved off the control thread by retarget() (IkGuided).
//
//   posture:
//     type: rmp/posture
//     params: {goal: [0, -0.785, 0, -2.356, 0, 1.571, 0.785], k_p: 2, k_d: 3, metric: 0.005}
//   guide:
//     type: rmp/posture
//     params: {ik_link: panda_hand_tcp, ik_position: [0.45, 0.2, 0.35], ik_orientation_rpy: [3.0, 0.3, 0.5]}
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include <rmpkit/async_ik.hpp>
#include <rmpkit/param_fields.hpp>
#include <rmpkit/plugin.hpp>
#include <rmpkit/plugin_helpers.hpp>

namespace {

class Posture : public rmpkit::LeafPolicy, public rmpkit::IkGuided {
 public:
  /// The parameters, each declared once with its default as the initialiser.
  struct Settings {
    std::vector<std::string> joints;  ///< empty: every 1-DoF joint
    Eigen::VectorXd goal;             ///< q₀ per joint (rad or m); empty: the middles of the ranges
    double k_p = 2.0;                 ///< stiffness (1/s²)
    double k_d = 3.0;                 ///< damping (1/s)
    double metric = 0.01;             ///< m on each joint
    std::string ik_link;              ///< empty: q₀ = goal; else the link whose pose goal gives q₀ by IK
    Eigen::VectorXd ik_position;      ///< world position goal of ik_link's origin (m); empty: free
    rmpkit::RotationParams ik_orientation;  ///< world orientation goal of ik_link; neither given: free
    double ik_margin = 0.0;           ///< the IK solution kept this far inside the joint limits (rad or m)
    int ik_restarts = 24;             ///< seeded random starts of the IK beyond `goal` itself
    int ik_seed = 1;                  ///< seed of those starts
    bool ik_closest = false;          ///< a goal out of reach: q₀ the closest configuration, or an error
    static void declare(rmpkit::ParamFields<Settings>& f) {
      f.list("joints", &Settings::joints, "1-DoF joints it acts on; empty: all of them");
      f.vector("goal", -1, &Settings::goal,
               "q₀ per joint; empty: the middle of each bounded range, 0 for unbounded joints", "rad or m");
      f.number("k_p", &Settings::k_p, "stiffness", "1/s^2").min(0, true);
      f.number("k_d", &Settings::k_d, "damping", "1/s").min(0);
      f.number("metric", &Settings::metric, "metric m on each joint", "").min(0, true);
      f.string("ik_link", &Settings::ik_link,
               "link whose pose goal gives q₀ by inverse kinematics, the solution nearest `goal`; empty: q₀ = goal");
      f.vector("ik_position", -1, &Settings::ik_position,
               "with ik_link: world position goal of the link's origin (3 values); empty: free", "m");
      rmpkit::declareRotation(f, &Settings::ik_orientation, "ik_orientation",
                              "with ik_link: goal orientation of the link", "in the world frame; neither: free");
      f.number("ik_margin", &Settings::ik_margin,
               "with ik_link: the solution kept this far inside each joint's limits (rmp/joint_limits' zone)",
               "rad or m").min(0);
      f.integer("ik_restarts", &Settings::ik_restarts, "with ik_link: seeded random starts of the solver").min(0);
      f.integer("ik_seed", &Settings::ik_seed, "with ik_link: seed of the random starts").min(0);
      f.choice("ik_unreachable", &Settings::ik_closest, {{"error", false}, {"closest", true}},
               "with ik_link, a goal out of reach inside the joint limits: a configuration error, or q₀ the closest "
               "configuration found");
    }
  };
  static rmpkit::ParamSchema schema() { return rmpkit::ParamFields<Settings>::schema(); }

  explicit Posture(const rmpkit::PluginContext& context)
      : settings_(rmpkit::ParamFields<Settings>::read(context.params)), path_(context.node_path) {
    if (!context.robot) throw rmpkit::ParameterError("", "needs a robot, and this tree has none");
    const rmpkit::RobotModel& robot = *context.robot;
    nv_ = robot.nv();
    std::vector<std::string> names = settings_.joints;
    if (names.empty())
      for (const auto& joint : robot.joints())
        if (joint.nv == 1) names.push_back(joint.name);
    if (names.empty()) throw rmpkit::ParameterError("joints", "robot '" + robot.name() + "' has no 1-DoF joint");
    for (std::size_t k = 0; k < names.size(); ++k) {
      const rmpkit::Joint& joint = rmpkit::requireCoordinateJoint(
          robot, names[k], "joints", static_cast<int>(k), "its position follows its master's, name the master");
      if (joint.nv != 1)
        throw rmpkit::ParameterError("joints", "joint '" + names[k] + "' is " + rmpkit::jointTypeName(joint.type) +
                                                   "; expected revolute, continuous or prismatic joints",
                                     "", static_cast<int>(k));
      const bool bounded = std::isfinite(joint.limits.lower) && std::isfinite(joint.limits.upper);
      joints_.push_back(Target{joint.q_index, joint.v_index,
                               bounded ? 0.5 * (joint.limits.lower + joint.limits.upper) : 0.0});
    }
    const Eigen::VectorXd& goal = settings_.goal;
    if (goal.size() != 0) {
      if (goal.size() != static_cast<Eigen::Index>(joints_.size()))
        throw rmpkit::ParameterError("goal", "got " + std::to_string(goal.size()) + " values, expected " +
                                                 std::to_string(joints_.size()) + " (one per joint)");
      for (std::size_t k = 0; k < joints_.size(); ++k) joints_[k].goal = goal[static_cast<Eigen::Index>(k)];
    }
    if (!settings_.ik_link.empty()) startInverseKinematics(context);
    else if (settings_.ik_position.size() != 0 || givenRotation(settings_.ik_orientation))
      throw rmpkit::ParameterError("ik_link", "is empty, but ik_position or ik_orientation_* is given: name the link "
                                              "whose pose goal that is");
  }

  int dim() const override { return nv_; }
  std::string checkParent(const rmpkit::ParentSpace& parent) const override {
    if (!parent.is_root || parent.robot == nullptr || parent.robot->nv() != nv_)
      return "reads joint coordinates by their index, so it must hang directly below the root of the tree's robot";
    return {};
  }

  /// f = m (k_p (q₀ − q) − k_d q̇), M = m on each guarded joint; q₀ the newest IK solution with ik_link (wait-free).
  bool evaluate(const rmpkit::LeafInput& in, rmpkit::LeafOutput& out, rmpkit::Workspace*) const override {
    const Settings& s = settings_;
    const Eigen::VectorXd* solved = ik_ ? &ik_->latest().q : nullptr;
    for (const Target& t : joints_) {
      const double goal = solved ? (*solved)[t.q_index] : t.goal;
      out.M(t.v_index, t.v_index) = s.metric;
      out.f[t.v_index] = s.metric * (s.k_p * (goal - in.x[t.q_index]) - s.k_d * in.xd[t.v_index]);
    }
    return true;
  }

  /// A new pose goal of ik_link, solved from start nearest `goal` on the solver's worker thread.
  std::uint64_t retarget(const std::optional<Eigen::Vector3d>& position,
                         const std::optional<Eigen::Matrix3d>& orientation,
                         const Eigen::VectorXd& start) const override {
    if (!ik_) throw rmpkit::Error(path_ + " (rmp/posture): has no ik_link, so there is no pose goal to change");
    rmpkit::FrameGoal goal = frame_goal_;
    goal.position = position;
    goal.orientation = orientation;
    return ik_->request(goal, start, reference_);
  }
  /// Blocks until that request's solution is what evaluate() reads next.
  void waitForGoal(std::uint64_t generation) const override {
    if (ik_) ik_->waitFor(generation);
  }

 private:
  struct Target {
    int q_index, v_index;
    double goal;
  };
  static bool givenRotation(const rmpkit::RotationParams& r) { return r.rpy.size() != 0 || r.quaternion.size() != 0; }

  /// The frame goal of the ik_ parameters; throws ParameterError if it is malformed or constrains nothing.
  rmpkit::FrameGoal frameGoal(const rmpkit::RobotModel& robot) const {
    const Settings& s = settings_;
    rmpkit::FrameGoal goal;
    goal.link = rmpkit::requireLink(robot, s.ik_link, "ik_link");
    if (s.ik_position.size() != 0) {
      if (s.ik_position.size() != 3)
        throw rmpkit::ParameterError("ik_position", "got " + std::to_string(s.ik_position.size()) +
                                                        " values, expected 3 (x, y, z in m)");
      goal.position = s.ik_position.head<3>();
    }
    if (givenRotation(s.ik_orientation)) goal.orientation = rmpkit::requireRotation(s.ik_orientation, "ik_orientation", "goal");
    if (!goal.position && !goal.orientation)
      throw rmpkit::ParameterError("ik_link", "has no pose goal: give ik_position, ik_orientation_rpy or "
                                              "ik_orientation_quaternion (or both a position and an orientation)");
    return goal;
  }

  /// The IK's reference: the neutral configuration with each guarded joint at its q₀ (`goal`, or the middle).
  Eigen::VectorXd referenceConfiguration(const rmpkit::RobotModel& robot) const {
    Eigen::VectorXd reference = robot.neutralConfiguration();
    for (const Target& t : joints_) reference[t.q_index] = t.goal;
    return reference;
  }

  /// Solves the frame goal once, now (when the tree is built), and hands it to the solver that re-solves it later.
  void startInverseKinematics(const rmpkit::PluginContext& context) {
    frame_goal_ = frameGoal(*context.robot);
    reference_ = referenceConfiguration(*context.robot);
    rmpkit::IkOptions options;
    options.restarts = settings_.ik_restarts;
    options.limit_margin = settings_.ik_margin;
    options.seed = static_cast<unsigned long long>(settings_.ik_seed);
    const rmpkit::IkSolution first = rmpkit::IkSolver(*context.robot, options).solve(frame_goal_, reference_, reference_);
    if (!first.reached && !settings_.ik_closest) {
      char residual[96];
      std::snprintf(residual, sizeof residual, "%.3g m and %.3g rad", first.position_error, first.rotation_error);
      throw rmpkit::ParameterError("ik_link", "'" + settings_.ik_link + "' cannot reach its pose goal inside the "
                                   "joint limits: the closest configuration found is " + residual + " from it",
                                   "ik_unreachable: closest takes that configuration as q₀");
    }
    ik_ = std::make_shared<rmpkit::AsyncIkSolver>(context.robot, options, first);
  }

  Settings settings_;
  std::vector<Target> joints_;
  int nv_ = 0;
  std::shared_ptr<rmpkit::AsyncIkSolver> ik_;  // null without ik_link; shared by copies, read wait-free per step
  rmpkit::FrameGoal frame_goal_;
  Eigen::VectorXd reference_;
  std::string path_;
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::leafPlugin<Posture>("rmp/posture",
                                                  "c-space target q0 on the 1-DoF joints, a weak regulariser (below the root)"))
