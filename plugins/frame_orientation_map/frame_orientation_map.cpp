// map/frame_orientation: the rotation error e = log(R_gᵀ R) ∈ R³ (rad) of a link's frame from a goal orientation.
//
//   tool_rotation:
//     type: map/frame_orientation
//     params: {link: panda_hand_tcp, goal_rpy: [3.14159, 0, 0]}
//
// ė = J_r⁻¹(e) ω_b with ω_b = Rᵀ ω the body angular velocity, so J = J_r⁻¹(e) Rᵀ J_ω (exact, no Euler angles),
// and J̇v = (d/dt J_r⁻¹(e)) ω_b + J_r⁻¹(e) Rᵀ α with α the frame's angular J̇v. The log map is not smooth at
// ‖e‖ = π: within 1e-4 rad of it the map reports failure for that step.
#include <cmath>

#include <rmpkit/kinematics.hpp>
#include <rmpkit/lie.hpp>
#include <rmpkit/plugin.hpp>

namespace {

constexpr double kPiMargin = 1e-4;  // rad

int checkedLink(const rmpkit::PluginContext& context) {
  if (!context.robot) throw rmpkit::ParameterError("", "needs a robot, and this tree has none");
  const rmpkit::RobotModel& robot = *context.robot;
  const std::string& link = context.params.string("link");
  if (const auto index = robot.findLink(link)) return *index;
  std::vector<std::string> names;
  for (const auto& l : robot.links()) names.push_back(l.name);
  const std::string note = rmpkit::suggestionNote(link, names, "its frames");
  throw rmpkit::ParameterError("link", "robot '" + robot.name() + "' has no frame '" + link + "'",
                               note.substr(note.find("note: ") + 6));
}

Eigen::Matrix3d goalRotation(const rmpkit::PluginContext& context) {
  const Eigen::VectorXd rpy = context.params.vector("goal_rpy");
  const Eigen::VectorXd quaternion = context.params.vector("goal_quaternion");
  if (rpy.size() != 0 && quaternion.size() != 0)
    throw rmpkit::ParameterError("goal_quaternion", "give the goal as goal_rpy or as goal_quaternion, not both");
  if (quaternion.size() != 0) {
    if (quaternion.size() != 4)
      throw rmpkit::ParameterError("goal_quaternion", "got " + std::to_string(quaternion.size()) +
                                                          " values, expected 4 (w x y z)");
    if (std::abs(quaternion.norm() - 1.0) > 1e-6)
      throw rmpkit::ParameterError("goal_quaternion", "is not of unit norm (norm " + std::to_string(quaternion.norm()) +
                                                          "); expected w x y z with w² + x² + y² + z² = 1");
    return Eigen::Quaterniond(quaternion[0], quaternion[1], quaternion[2], quaternion[3]).toRotationMatrix();
  }
  if (rpy.size() == 0) return Eigen::Matrix3d::Identity();
  if (rpy.size() != 3)
    throw rmpkit::ParameterError("goal_rpy", "got " + std::to_string(rpy.size()) + " values, expected 3 (roll pitch yaw)");
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// β(θ) of J_r⁻¹ = I + ½[e] + β[e]², and β'(θ)/θ, with their series near 0.
void beta(double theta, double* b, double* db_over_theta) {
  if (theta < 1e-2) {
    const double t2 = theta * theta;
    *b = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
    *db_over_theta = 1.0 / 360.0 + t2 / 7560.0;
    return;
  }
  const double s = std::sin(theta), c = std::cos(theta);
  const double g = (1.0 + c) / (2.0 * theta * s);
  const double dg = (-s * 2.0 * theta * s - (1.0 + c) * (2.0 * s + 2.0 * theta * c)) / (4.0 * theta * theta * s * s);
  *b = 1.0 / (theta * theta) - g;
  *db_over_theta = (-2.0 / (theta * theta * theta) - dg) / theta;
}

class FrameOrientation : public rmpkit::TaskMap {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.string("link", "the link (frame) whose orientation is measured").required();
    s.vector("goal_rpy", -1, "goal orientation as roll, pitch, yaw in the world (or give goal_quaternion)", "rad")
        .defaultsTo(std::vector<double>{});
    s.vector("goal_quaternion", -1, "goal orientation as a unit quaternion w x y z in the world", "")
        .defaultsTo(std::vector<double>{});
    return s;
  }
  explicit FrameOrientation(const rmpkit::PluginContext& context)
      : link_(checkedLink(context)), goal_(goalRotation(context)), nv_(context.robot->nv()) {}

  int outputDim() const override { return 3; }
  std::string checkParent(const rmpkit::ParentSpace& parent) const override {
    if (!parent.is_root || parent.robot == nullptr || parent.robot->nv() != nv_)
      return "reads the robot's kinematics, so it must hang directly below the root of a tree with a robot";
    return {};
  }

  bool evaluate(const rmpkit::TaskMapInput& in, rmpkit::TaskMapOutput& out, rmpkit::Workspace*) const override {
    if (in.kinematics == nullptr) return false;
    const rmpkit::Kinematics& kinematics = *in.kinematics;
    const Eigen::Matrix3d& R = kinematics.linkPose(link_).R;
    const Eigen::Vector3d e = rmpkit::so3Log(goal_.transpose() * R);
    const double theta = e.norm();
    if (theta > M_PI - kPiMargin) return false;
    const Eigen::Matrix3d Jr_inv = rmpkit::so3RightJacobianInverse(e);
    // Angular rows of the frame Jacobian, expressed in the body frame: ω_b = Rᵀ J_ω v.
    out.J.setZero();
    const auto& model = kinematics.model();
    for (int j : model.links()[link_].support_joints) {
      const auto& joint = model.joints()[j];
      if (joint.type == rmpkit::JointType::Revolute || joint.type == rmpkit::JointType::Continuous) {
        const Eigen::Matrix3d& Rc = kinematics.linkPose(joint.child_link).R;
        out.J.col(joint.v_index) = R.transpose() * (Rc * joint.axis);
      } else if (joint.type == rmpkit::JointType::Floating) {
        out.J.middleCols<3>(joint.v_index + 3) = R.transpose() * kinematics.linkPose(joint.child_link).R;
      }
    }
    const Eigen::Vector3d omega_b = R.transpose() * kinematics.angularVelocity(link_);
    const Eigen::Vector3d alpha_b = R.transpose() * kinematics.frameJdotV(link_, Eigen::Vector3d::Zero()).tail<3>();
    for (Eigen::Index c = 0; c < out.J.cols(); ++c) {  // J = J_r⁻¹ (Rᵀ J_ω), column by column: no temporary
      const Eigen::Vector3d column = out.J.col(c);
      out.J.col(c) = Jr_inv * column;
    }
    out.x = e;
    const Eigen::Vector3d ed = Jr_inv * omega_b;
    out.xd = ed;
    double b, db_over_theta;
    beta(theta, &b, &db_over_theta);
    const Eigen::Matrix3d W = rmpkit::skew(e), Wd = rmpkit::skew(ed);
    const Eigen::Matrix3d dJr_inv = 0.5 * Wd + db_over_theta * e.dot(ed) * W * W + b * (Wd * W + W * Wd);
    out.Jdot_yd = dJr_inv * omega_b + Jr_inv * alpha_b;
    return true;
  }

 private:
  int link_;
  Eigen::Matrix3d goal_;
  int nv_;
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::taskMapPlugin<FrameOrientation>(
    "map/frame_orientation", "rotation error log(R_goal^T R) of a link frame (3-D, rad), exact log-map Jacobian"))
