// Task maps every tree needs. More maps come as plugins.
#pragma once

#include <vector>

#include "rmpkit/relative_frame.hpp"
#include "rmpkit/capabilities.hpp"
#include "rmpkit/robot_model.hpp"

namespace rmpkit {

/// x = y on a vector space of dimension dim: J = I, J̇ẏ = 0.
class IdentityMap : public TaskMap {
 public:
  explicit IdentityMap(int dim);
  int dim() const override { return dim_; }
  std::string checkParent(const ParentSpace& parent) const override;
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override;

 private:
  int dim_;
};

/// x = A y + b: J = A, J̇ẏ = 0.
class LinearMap : public TaskMap {
 public:
  LinearMap(Eigen::MatrixXd A, Eigen::VectorXd b);
  int dim() const override { return static_cast<int>(A_.rows()); }
  std::string checkParent(const ParentSpace& parent) const override;
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override;

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
};

/// x = ‖y − c‖ (1-D): J = nᵀ with n = (y − c)/‖y − c‖, J̇ẏ = (‖ẏ‖² − (nᵀẏ)²)/‖y − c‖. Fails at y = c.
class DistanceToPointMap : public TaskMap {
 public:
  explicit DistanceToPointMap(Eigen::VectorXd center);
  int dim() const override { return 1; }
  std::string checkParent(const ParentSpace& parent) const override;
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override;

 private:
  Eigen::VectorXd center_;
};

/// Selected 1-DoF joints of the robot, from the root: x = q_sel (rad or m), J selects their velocity columns.
class JointSubsetMap : public TaskMap {
 public:
  /// Throws RobotModelError for an unknown joint (with the nearest names) or one without exactly one coordinate.
  JointSubsetMap(const RobotModel& robot, const std::vector<std::string>& joint_names);
  /// All 1-DoF joints of the robot, in model order.
  static std::vector<std::string> allSingleDofJoints(const RobotModel& robot);
  int dim() const override { return static_cast<int>(q_index_.size()); }
  std::string checkParent(const ParentSpace& parent) const override;
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override;

 private:
  std::vector<int> q_index_, v_index_;
  int robot_nv_;
};

/// Base of the task maps that read a frame on a link (RelativeFrame), hanging directly below the robot's root.
class RelativeFrameMap : public TaskMap {
 public:
  /// frame: the frame and its reference; robot: the robot it was made for (its nv is checked against the parent).
  RelativeFrameMap(const RobotModel& robot, const RelativeFrame& frame);
  std::string checkParent(const ParentSpace& parent) const override;
  /// The frame's scratch (the reference's Jacobian), null without a reference.
  std::unique_ptr<Workspace> createWorkspace(const ParentSpace& parent) const override;
  /// The frame this map reads (its link: the tool a viewer draws the path of).
  const RelativeFrame& frame() const { return frame_; }

 protected:
  /// This step's state of the frame; false without kinematics, or without the workspace a reference needs.
  bool frameState(const TaskMapInput& in, Workspace* workspace, RelativeFrameState& state) const;

 private:
  RelativeFrame frame_;
  int robot_nv_;
};

/// Position (m) of a point fixed on a link, in the world or in a reference link's frame, R_rᵀ(p − p_r), from the
/// root: J = 3 x nv point Jacobian (with the reference's motion), J̇ẏ from the kinematics.
class LinkPointMap : public RelativeFrameMap, public MapReporting, public WorldDrawing {
 public:
  /// World position; throws RobotModelError for an unknown link, with the nearest names.
  LinkPointMap(const RobotModel& robot, const std::string& link, const Eigen::Vector3d& offset);
  /// Position in the frame of link `reference` (an index; -1: the world); link is an index too.
  LinkPointMap(const RobotModel& robot, int link, const Eigen::Vector3d& offset, int reference);
  int dim() const override { return 3; }
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace* workspace) const override;
  std::vector<std::string> coordinateNames() const override { return {"x", "y", "z"}; }
  /// The world point x with the world's axes; false for a position in a reference link's frame (it moves).
  bool worldFrameAt(const Eigen::VectorXd& x, Pose& world_frame) const override;
  /// None: the world's space has no surface to draw.
  std::vector<std::vector<Eigen::Vector3d>> surfaceLines(const std::vector<Eigen::VectorXd>&) const override { return {}; }
};

}  // namespace rmpkit
