#include "rmpkit/task_maps.hpp"

#include <algorithm>
#include <cmath>

#include "rmpkit/errors.hpp"
#include "rmpkit/kinematics.hpp"

namespace rmpkit {
namespace {

std::string needsVectorSpace(const ParentSpace& parent, int expected) {
  if (parent.position_dim != parent.velocity_dim)
    return "needs a vector-space parent, but the parent's coordinates (" + std::to_string(parent.position_dim) +
           ") and velocity (" + std::to_string(parent.velocity_dim) +
           ") differ in size (a floating base); hang it below a joint-subset or frame map instead";
  if (expected != kAnyDimension && parent.velocity_dim != expected)
    return "expects a parent of dimension " + std::to_string(expected) + ", but its parent has dimension " +
           std::to_string(parent.velocity_dim);
  return {};
}

std::string needsRobotRoot(const ParentSpace& parent, int robot_nv) {
  if (!parent.is_root || parent.robot == nullptr)
    return "reads the robot's kinematics, so it must hang directly below the root of a tree with a robot";
  if (parent.robot->nv() != robot_nv)
    return "was made for a robot with nv = " + std::to_string(robot_nv) + ", but the tree's robot has nv = " +
           std::to_string(parent.robot->nv());
  return {};
}

}  // namespace

IdentityMap::IdentityMap(int dim) : dim_(dim) {
  if (dim <= 0) throw TreeError("error: identity map needs a positive dimension, got " + std::to_string(dim));
}

std::string IdentityMap::checkParent(const ParentSpace& parent) const { return needsVectorSpace(parent, dim_); }

bool IdentityMap::evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const {
  out.x = in.y;
  out.xd = in.yd;
  out.J.setIdentity();
  out.Jdot_yd.setZero();
  return true;
}

LinearMap::LinearMap(Eigen::MatrixXd A, Eigen::VectorXd b) : A_(std::move(A)), b_(std::move(b)) {
  if (A_.rows() == 0 || A_.rows() != b_.size())
    throw TreeError("error: linear map x = A y + b needs A with as many rows as b has entries, got A " +
                    std::to_string(A_.rows()) + "x" + std::to_string(A_.cols()) + " and b of size " +
                    std::to_string(b_.size()));
}

std::string LinearMap::checkParent(const ParentSpace& parent) const {
  return needsVectorSpace(parent, static_cast<int>(A_.cols()));
}

bool LinearMap::evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const {
  out.x.noalias() = A_ * in.y;
  out.x += b_;
  out.xd.noalias() = A_ * in.yd;
  out.J = A_;
  out.Jdot_yd.setZero();
  return true;
}

DistanceToPointMap::DistanceToPointMap(Eigen::VectorXd center) : center_(std::move(center)) {
  if (center_.size() == 0) throw TreeError("error: distance-to-point map needs a non-empty centre");
}

std::string DistanceToPointMap::checkParent(const ParentSpace& parent) const {
  return needsVectorSpace(parent, static_cast<int>(center_.size()));
}

namespace {
/// DistanceToPointMap::evaluate() on a space of fixed dimension N (3: a point): the same operations, unrolled.
template <int N>
bool distanceToPoint(const Eigen::VectorXd& center, const TaskMapInput& in, TaskMapOutput& out) {
  using Vector = Eigen::Matrix<double, N, 1>;
  const Vector diff = Eigen::Map<const Vector>(in.y.data()) - Eigen::Map<const Vector>(center.data());
  const double distance = diff.norm();
  if (!(distance > 0.0)) return false;  // the direction is undefined at the centre
  const double inverse = 1.0 / distance;
  const Eigen::Map<const Vector> yd(in.yd.data());
  const Vector row = diff * inverse;
  const double radial_speed = row.dot(yd);
  out.x[0] = distance;
  out.J.row(0) = row.transpose();
  out.xd[0] = radial_speed;
  if (in.curvature) out.Jdot_yd[0] = (yd.squaredNorm() - radial_speed * radial_speed) * inverse;
  return true;
}
}  // namespace

bool DistanceToPointMap::evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const {
  if (center_.size() == 3) return distanceToPoint<3>(center_, in, out);
  const double distance = (in.y - center_).norm();
  if (!(distance > 0.0)) return false;  // the direction is undefined at the centre
  const double inverse = 1.0 / distance;
  out.x[0] = distance;
  out.J.row(0) = (in.y - center_).transpose() * inverse;
  const double radial_speed = out.J.row(0).dot(in.yd);
  out.xd[0] = radial_speed;
  if (in.curvature) out.Jdot_yd[0] = (in.yd.squaredNorm() - radial_speed * radial_speed) * inverse;
  return true;
}

JointSubsetMap::JointSubsetMap(const RobotModel& robot, const std::vector<std::string>& joint_names)
    : robot_nv_(robot.nv()) {
  if (joint_names.empty()) throw RobotModelError(robot.sourceFile() + ": error: a joint subset needs at least one joint");
  for (std::size_t k = 0; k < joint_names.size(); ++k) {
    const std::string& name = joint_names[k];
    // A joint named twice would count twice in every metric below the map.
    if (std::find(joint_names.begin(), joint_names.begin() + static_cast<std::ptrdiff_t>(k), name) !=
        joint_names.begin() + static_cast<std::ptrdiff_t>(k))
      throw RobotModelError(robot.sourceFile() + ": error: joint '" + name + "' is named twice in the joint subset; "
                            "name each joint once");
    const Joint& joint = robot.joints()[robot.jointIndex(name)];
    if (joint.isMimic())
      throw RobotModelError(robot.sourceFile() + ": error: joint '" + name + "' is a mimic joint of '" +
                            robot.joints()[joint.mimic_of].name + "' and has no coordinate of its own; name the master");
    if (joint.nv != 1)
      throw RobotModelError(robot.sourceFile() + ": error: joint '" + name + "' is " + jointTypeName(joint.type) +
                            "; a joint subset takes revolute, continuous or prismatic joints");
    q_index_.push_back(joint.q_index);
    v_index_.push_back(joint.v_index);
  }
}

std::vector<std::string> JointSubsetMap::allSingleDofJoints(const RobotModel& robot) {
  std::vector<std::string> names;
  for (const auto& joint : robot.joints())
    if (joint.nv == 1) names.push_back(joint.name);
  return names;
}

std::string JointSubsetMap::checkParent(const ParentSpace& parent) const { return needsRobotRoot(parent, robot_nv_); }

bool JointSubsetMap::evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const {
  out.J.setZero();
  for (std::size_t k = 0; k < q_index_.size(); ++k) {
    out.x[k] = in.y[q_index_[k]];
    out.xd[k] = in.yd[v_index_[k]];
    out.J(k, v_index_[k]) = 1.0;
  }
  out.Jdot_yd.setZero();
  return true;
}

RelativeFrameMap::RelativeFrameMap(const RobotModel& robot, const RelativeFrame& frame)
    : frame_(frame), robot_nv_(robot.nv()) {}

std::string RelativeFrameMap::checkParent(const ParentSpace& parent) const { return needsRobotRoot(parent, robot_nv_); }

std::unique_ptr<Workspace> RelativeFrameMap::createWorkspace(const ParentSpace&) const {
  return frame_.createWorkspace();
}

bool RelativeFrameMap::frameState(const TaskMapInput& in, Workspace* workspace, RelativeFrameState& state) const {
  return in.kinematics != nullptr && frame_.update(*in.kinematics, workspace, state);
}

LinkPointMap::LinkPointMap(const RobotModel& robot, const std::string& link, const Eigen::Vector3d& offset)
    : LinkPointMap(robot, robot.linkIndex(link), offset, -1) {}

LinkPointMap::LinkPointMap(const RobotModel& robot, int link, const Eigen::Vector3d& offset, int reference)
    : RelativeFrameMap(robot, RelativeFrame(link, offset, Eigen::Matrix3d::Identity(), reference, robot.nv())) {}

bool LinkPointMap::worldFrameAt(const Eigen::VectorXd& x, Pose& world_frame) const {
  if (frame().reference() >= 0 || x.size() != 3) return false;
  world_frame = Pose{Eigen::Matrix3d::Identity(), x};
  return true;
}

bool LinkPointMap::evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace* workspace) const {
  RelativeFrameState state;
  if (!frameState(in, workspace, state)) return false;
  frame().linearJacobian(*in.kinematics, state, out.J);
  out.x = state.position;
  out.xd = state.velocity;
  out.Jdot_yd = state.acceleration;
  return true;
}

}  // namespace rmpkit
