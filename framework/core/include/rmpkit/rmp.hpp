// RMPs, task maps and leaf policies: the three interfaces an RMP tree is made of.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rmpkit {

class Kinematics;
class RobotModel;

/// An RMP in natural form [f, M]: force-like f = M a and symmetric PSD metric M. Sums are taken in this form.
struct RmpNatural {
  Eigen::VectorXd f;  ///< M a
  Eigen::MatrixXd M;  ///< metric, symmetric PSD
};

/// An RMP in canonical form (a, M): desired acceleration a and metric M.
struct RmpCanonical {
  Eigen::VectorXd a;  ///< desired acceleration in task units / s^2
  Eigen::MatrixXd M;  ///< metric, symmetric PSD
};

/// [M a, M]. Allocates; for set-up and tests, not for the control step.
RmpNatural toNatural(const RmpCanonical& rmp);
/// (M⁺ f, M) with the pseudo-inverse of M (eigenvalues below tolerance * max dropped). Allocates.
RmpCanonical toCanonical(const RmpNatural& rmp, double tolerance = 1e-12);

/// Dimension value meaning "whatever the parent provides" (a leaf or map that adapts to its parent).
constexpr int kAnyDimension = -1;

/// The space a node lives in, as seen by the child that is attached to it.
struct ParentSpace {
  int position_dim = 0;               ///< size of the coordinates y (nq at the root)
  int velocity_dim = 0;               ///< size of the velocity ẏ (nv at the root)
  bool is_root = false;               ///< the robot's configuration space
  const RobotModel* robot = nullptr;  ///< the tree's robot, or null
};

/// Per-plugin scratch memory and state that a plugin allocates once in createWorkspace(); one per node or run.
class Workspace {
 public:
  virtual ~Workspace();
};

/// The base of every plugin object, whatever its kind (one factory type creates them all).
class Plugin {
 public:
  virtual ~Plugin();
};

/// What a task map reads in one step.
struct TaskMapInput {
  const Eigen::VectorXd& y;            ///< parent coordinates (the configuration q at the root)
  const Eigen::VectorXd& yd;           ///< parent velocity ẏ (the velocity v at the root)
  const Kinematics* kinematics;        ///< this step's robot kinematics, null for a tree without a robot
  double t = 0.0;                      ///< time since the start (s), for maps that move with time (moving obstacles)
  bool curvature = true;               ///< whether J̇ẏ is read this step; if false a map may leave Jdot_yd unwritten
};

/// What a task map writes in one step; every buffer is pre-sized by the tree.
struct TaskMapOutput {
  Eigen::Ref<Eigen::VectorXd> x;        ///< ψ(y)
  Eigen::Ref<Eigen::VectorXd> xd;       ///< ẋ = J ẏ
  Eigen::Ref<Eigen::MatrixXd> J;        ///< ∂ψ/∂y, child dim x parent velocity dim
  Eigen::Ref<Eigen::VectorXd> Jdot_yd;  ///< curvature term J̇ ẏ (may be skipped when TaskMapInput::curvature is false)
  /// Rows of J and J̇ẏ in use: a map that sets r (0 ≤ r ≤ dim) promises that rows r, r + 1, ... of J and J̇ẏ are
  /// zero; the tree then checks and pulls back only the first r (rows that add nothing, e.g. collision pairs out of
  /// range). x and ẋ are read whole. −1 (the default): every row.
  Eigen::Index rows_in_use = -1;
};

/// A task map ψ: Y -> X on an edge of the tree. Configured once, then const; evaluate() must not allocate or throw.
/// Optional capabilities (rmpkit/capabilities.hpp): MapReporting for figures, descriptions and coordinate names.
class TaskMap : public Plugin {
 public:
  /// Dimension of X.
  virtual int dim() const = 0;
  /// Empty if this map can hang below that parent, else the reason (names sizes: "expects 3, parent has 7").
  virtual std::string checkParent(const ParentSpace& parent) const = 0;
  /// Scratch memory for one node; null if none is needed.
  virtual std::unique_ptr<Workspace> createWorkspace(const ParentSpace& /*parent*/) const { return nullptr; }
  /// Computes x, ẋ, J and J̇ẏ (J̇ẏ only if in.curvature); returns false if it cannot (the subtree is then left out
  /// of this step).
  virtual bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace* workspace) const = 0;
};

/// What a leaf policy reads in one step.
struct LeafInput {
  const Eigen::VectorXd& x;      ///< task coordinates
  const Eigen::VectorXd& xd;     ///< task velocity
  double t;                      ///< time since the start (s)
  const Kinematics* kinematics;  ///< this step's robot kinematics, null for a tree without a robot
  const Eigen::VectorXd* operator_input = nullptr;  ///< this step's operator input u_H, or null without an input source
};

/// What a leaf writes: an RMP in natural form; both buffers are pre-sized and zeroed by the tree.
struct LeafOutput {
  Eigen::Ref<Eigen::VectorXd> f;  ///< M a
  Eigen::Ref<Eigen::MatrixXd> M;  ///< metric, symmetric PSD
};

/// A leaf RMP. Configured once, then const; evaluate() must not allocate or throw.
/// Optional capabilities (rmpkit/capabilities.hpp): GoalPolicy for a leaf that drives towards a goal (a target),
/// DiagonalMetricLeaf for a leaf whose metric is diagonal (pulled back in O(n)).
class LeafPolicy : public Plugin {
 public:
  /// Dimension of the task space it acts on, or kAnyDimension to take its parent's.
  virtual int dim() const = 0;
  /// Whether evaluate() reads the coordinates x (not only ẋ); such a leaf needs a vector-space parent.
  virtual bool usesPosition() const { return true; }
  /// Empty if this leaf can act on that parent space, else the reason.
  virtual std::string checkParent(const ParentSpace& parent) const;
  /// Scratch memory for one node; null if none is needed.
  virtual std::unique_ptr<Workspace> createWorkspace(int /*dim*/) const { return nullptr; }
  /// Writes [f, M]; returns false if it cannot (the leaf is then left out of this step).
  virtual bool evaluate(const LeafInput& in, LeafOutput& out, Workspace* workspace) const = 0;
};

}  // namespace rmpkit
