// Task maps every tree needs. More maps come as plugins.
#pragma once

#include <vector>

#include "rmpkit/rmp.hpp"
#include "rmpkit/robot_model.hpp"

namespace rmpkit {

/// x = y on a vector space of dimension dim: J = I, J̇ẏ = 0.
class IdentityMap : public TaskMap {
 public:
  explicit IdentityMap(int dim);
  int outputDim() const override { return dim_; }
  std::string checkParent(const ParentSpace& parent) const override;
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override;

 private:
  int dim_;
};

/// x = A y + b: J = A, J̇ẏ = 0.
class LinearMap : public TaskMap {
 public:
  LinearMap(Eigen::MatrixXd A, Eigen::VectorXd b);
  int outputDim() const override { return static_cast<int>(A_.rows()); }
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
  int outputDim() const override { return 1; }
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
  int outputDim() const override { return static_cast<int>(q_index_.size()); }
  std::string checkParent(const ParentSpace& parent) const override;
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override;

 private:
  std::vector<int> q_index_, v_index_;
  int robot_nv_;
};

/// World position (m) of a point fixed on a link, from the root: J = 3 x nv point Jacobian, J̇ẏ from the kinematics.
class LinkPointMap : public TaskMap {
 public:
  /// Throws RobotModelError for an unknown link, with the nearest names.
  LinkPointMap(const RobotModel& robot, const std::string& link, const Eigen::Vector3d& offset);
  int outputDim() const override { return 3; }
  std::string checkParent(const ParentSpace& parent) const override;
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override;

 private:
  int link_;
  Eigen::Vector3d offset_;
  int robot_nv_;
};

}  // namespace rmpkit
