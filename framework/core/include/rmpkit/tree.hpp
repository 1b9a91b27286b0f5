// The RMP tree: an immutable model (RmpTree) and its per-run state (TreeData), with the three passes
// of a control step: pushforward, pullback (with the curvature term) and resolve.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "rmpkit/capabilities.hpp"
#include "rmpkit/errors.hpp"
#include "rmpkit/kinematics.hpp"
#include "rmpkit/rmp.hpp"
#include "rmpkit/robot_model.hpp"

namespace rmpkit {

/// Index of a node in its tree; the root is 0.
using NodeId = int;

/// How the root metric's condition number is reported.
enum class ConditionEstimate {
  CholeskyDiagonal,  ///< (max L_ii / min L_ii)^2 of the Cholesky factor: free, a lower bound of κ₂
  Exact              ///< ratio of extreme eigenvalues of M + λI: one symmetric eigen-solve per step
};

/// Per-tree switches and resolve settings.
struct TreeOptions {
  bool curvature_terms = true;      ///< include −M J̇ẏ in pullback (off only for comparison; maps then skip J̇ẏ)
  double regularization = 1e-6;     ///< λ in (M + λI) q̈ = f, in the root metric's units
  double max_condition = 1e12;      ///< above this estimate, resolve falls back to the pseudo-inverse
  ConditionEstimate condition_estimate = ConditionEstimate::CholeskyDiagonal;
};

/// Options of one node when it is added.
struct NodeOptions {
  /// Weight α ≥ 0, enabled flag and listing label.
  NodeOptions(double weight_ = 1.0, bool enabled_ = true, std::string type_ = {}, bool mission_ = false)
      : weight(weight_), enabled(enabled_), type(std::move(type_)), mission(mission_) {}
  double weight;     ///< α ≥ 0, scales the node's metric as it is pulled back
  bool enabled;      ///< a disabled node and its subtree are skipped
  std::string type;  ///< a label for listings (the plugin id when loaded from YAML)
  bool mission;      ///< a mission policy: an adapter may reweight it
  std::string group; ///< conflict group of a mission policy for task adaptation; empty: found automatically
};

/// One node of the tree model.
struct TreeNode {
  enum class Kind { Root, TaskMap, Leaf };
  Kind kind = Kind::Root;
  std::string name;                        ///< unique among siblings
  std::string path;                        ///< "/tree" for the root, "/tree/parent/name" below it
  std::string type;                        ///< label, see NodeOptions::type
  NodeId parent = -1;
  std::vector<NodeId> children;
  int dim = 0;                             ///< velocity dimension of the node's space
  int position_dim = 0;                    ///< coordinate dimension (differs from dim only at a floating root)
  NodeOptions initial;                     ///< weight and enabled flag a new TreeData starts with
  std::shared_ptr<const TaskMap> map;      ///< set for Kind::TaskMap
  std::shared_ptr<const LeafPolicy> leaf;  ///< set for Kind::Leaf
  const GoalPolicy* goal = nullptr;        ///< the leaf as a target (a leaf with a goal), or null; found once
  const MapReporting* reporting = nullptr; ///< the map's reporting capability, or null; found once
  const DiagonalMetricLeaf* diagonal = nullptr;  ///< the leaf as one with a diagonal metric, or null; found once
};

/// Why a node did not contribute to a step.
enum class NodeStatus : std::uint8_t {
  Active,          ///< evaluated and pulled back
  Disabled,        ///< disabled or zero weight (it or an ancestor)
  Failed,          ///< its map or leaf returned false
  Threw,           ///< its map or leaf threw an exception (caught at the plugin boundary)
  NonFinite,       ///< its map or leaf produced NaN or Inf
  ParentExcluded,  ///< an ancestor map failed
  NoContribution   ///< a task map none of whose children contributed
};

/// Lower-case name of a status ("active", "non_finite", ...).
const char* nodeStatusName(NodeStatus status);

/// What the resolve step did.
struct ResolveReport {
  double condition_number = 1.0;  ///< estimate of κ(M + λI), see ConditionEstimate
  bool used_pseudo_inverse = false;  ///< Cholesky failed or the estimate exceeded max_condition
  bool result_finite = true;         ///< false only if q̈ had to be zeroed
};

class RmpTree;

/// Everything a tree changes while it runs: per-node buffers, weights, statuses, counters.
/// Made by RmpTree::createData(); one step with it allocates nothing.
class TreeData {
 public:
  /// Current weight α of a node.
  double weight(NodeId id) const { return weight_[id]; }
  /// Every node's weight α, by node id (read in place by the Python bindings' views).
  const std::vector<double>& weights() const { return weight_; }
  /// Sets the weight α ≥ 0 of a node (negative or non-finite values are clamped to 0).
  void setWeight(NodeId id, double weight);
  /// Whether a node is enabled.
  bool enabled(NodeId id) const { return enabled_[id] != 0; }
  /// Enables or disables a node and its subtree.
  void setEnabled(NodeId id, bool enabled) { enabled_[id] = enabled ? 1 : 0; }
  /// The operator input u_H that leaves see in LeafInput::operator_input (null: none); the vector must outlive the steps.
  void setOperatorInput(const Eigen::VectorXd* u) { operator_input_ = u; }
  /// The operator input set by setOperatorInput(), or null.
  const Eigen::VectorXd* operatorInput() const { return operator_input_; }

  /// Coordinates x of the root or a task-map node after the last pushforward (empty for leaves).
  const Eigen::VectorXd& x(NodeId id) const { return x_[id]; }
  /// Velocity ẋ of the root or a task-map node after the last pushforward (empty for leaves).
  const Eigen::VectorXd& xd(NodeId id) const { return xd_[id]; }
  /// Jacobian of the map into a task-map node (child dim x parent dim; empty for leaves and the root).
  const Eigen::MatrixXd& J(NodeId id) const { return J_[id]; }
  /// Curvature term J̇ẏ of the map into a task-map node (empty for leaves and the root). With the tree's curvature
  /// terms off a map may skip it (TaskMapInput::curvature): it then stays zero.
  const Eigen::VectorXd& JdotYd(NodeId id) const { return Jdot_yd_[id]; }
  /// The node's RMP in natural form after the last pullback (unweighted: α is applied by its parent).
  const Eigen::VectorXd& f(NodeId id) const { return f_[id]; }
  const Eigen::MatrixXd& M(NodeId id) const { return M_[id]; }
  /// Status of a node in the last step.
  NodeStatus status(NodeId id) const { return status_[id]; }
  /// How many steps a node was left out for NaN/Inf or failure, since creation.
  std::uint64_t faultCount(NodeId id) const { return fault_count_[id]; }
  /// Nodes left out of the last step for NaN/Inf or failure (not the disabled ones).
  const std::vector<NodeId>& faultsThisStep() const { return faults_; }
  /// The status of the node's last fault (Active if it never had one).
  NodeStatus lastFault(NodeId id) const { return last_fault_[id]; }
  /// What the node's plugin threw at its last fault of status Threw (the exception's what(), cut to
  /// kFaultTextSize − 1 bytes; "" for other faults): kept in a buffer made once, so no allocation.
  const char* lastFaultText(NodeId id) const { return fault_text_[id].data(); }
  static constexpr std::size_t kFaultTextSize = 160;  ///< bytes kept of a thrown exception's text
  /// Resolved acceleration q̈ of the last step (size nv).
  const Eigen::VectorXd& acceleration() const { return qdd_; }
  /// What the last resolve did.
  const ResolveReport& resolveReport() const { return report_; }
  /// The robot's kinematics of the last step (null for a tree without a robot).
  const Kinematics* kinematics() const { return kinematics_.get(); }
  /// The scratch memory of a node's map or leaf (null if it has none), e.g. for MapReporting::stepMetrics().
  const Workspace* workspace(NodeId id) const { return workspace_[id].get(); }

 private:
  friend class RmpTree;
  void recordFault(NodeId id);
  std::vector<double> weight_;
  std::vector<std::uint8_t> enabled_;
  std::vector<Eigen::VectorXd> x_, xd_, Jdot_yd_, f_, f_tmp_;
  std::vector<Eigen::MatrixXd> J_, M_, MJ_tmp_;
  std::vector<NodeStatus> status_;
  std::vector<std::uint8_t> diagonal_;  // per inner node: its M of this pullback has only diagonal entries
  std::vector<Eigen::Index> rows_in_use_;  // per task map: the rows of J its last evaluate() used (the rest zero)
  std::vector<std::uint64_t> fault_count_;
  std::vector<NodeStatus> last_fault_;
  std::vector<std::array<char, kFaultTextSize>> fault_text_;
  std::vector<NodeId> faults_;  // capacity reserved for every node
  std::vector<std::unique_ptr<Workspace>> workspace_;
  std::vector<std::shared_ptr<const void>> owners_;  // keeps plugin code alive while its workspaces exist
  std::shared_ptr<const RobotModel> robot_;  // keeps the model alive for kinematics_
  std::unique_ptr<Kinematics> kinematics_;
  Eigen::VectorXd qdd_, resolve_tmp_;
  Eigen::MatrixXd regularized_;
  // Held by pointer: Eigen 3.4 leaves their status fields uninitialised until compute(), so copying or
  // assigning a fresh solver reads an indeterminate enum (UBSan reports it).
  std::unique_ptr<Eigen::LLT<Eigen::MatrixXd>> llt_;
  std::unique_ptr<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> eigen_;  // eigenvalues only (Exact estimate)
  Eigen::MatrixXd eigenvectors_;                           // pseudo-inverse fallback
  Eigen::VectorXd eigenvalues_;
  ResolveReport report_;
  const Eigen::VectorXd* operator_input_ = nullptr;
};

/// The tree model: the robot's configuration space at the root, task maps on the edges, leaves at the ends.
class RmpTree {
 public:
  /// A tree whose root is a robot's configuration space (dimension nv); the robot is shared.
  explicit RmpTree(std::shared_ptr<const RobotModel> robot, TreeOptions options = {});
  /// A tree over a plain vector space of the given dimension (no robot; for maths and tests).
  explicit RmpTree(int root_dim, TreeOptions options = {});

  /// The root node id (0).
  static constexpr NodeId root() { return 0; }

  /// Adds a task map under a task map or the root; throws TreeError naming the path and the reason.
  NodeId addTaskMap(NodeId parent, const std::string& name, std::shared_ptr<const TaskMap> map,
                    NodeOptions options = {});
  /// Adds a leaf policy under a task map or the root; throws TreeError naming the path and the reason.
  NodeId addLeaf(NodeId parent, const std::string& name, std::shared_ptr<const LeafPolicy> leaf,
                 NodeOptions options = {});

  /// All nodes; parents always come before their children.
  const std::vector<TreeNode>& nodes() const { return nodes_; }
  const TreeNode& node(NodeId id) const { return nodes_.at(static_cast<std::size_t>(id)); }
  /// Node by its path ("/tree/hand/reach"), or nullopt.
  std::optional<NodeId> findNode(const std::string& path) const;
  const TreeOptions& options() const { return options_; }
  /// The robot, or null for a plain vector-space tree.
  const std::shared_ptr<const RobotModel>& robot() const { return robot_; }
  /// Root dimension: nv of the robot, or the plain dimension.
  int rootDim() const { return nodes_[0].dim; }

  /// Allocates all per-run state, with every node's initial weight and enabled flag.
  TreeData createData() const;

  /// Root to leaves at time t (s): updates the kinematics (if any), then every node's x, ẋ, J and J̇ẏ. No allocation.
  void pushforward(TreeData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& v, double t = 0.0) const;
  /// Evaluates every active leaf at time t (s), leaving out any that fails or is not finite. No allocation.
  void evaluateLeaves(TreeData& data, double t) const;
  /// Leaves to root: f_y = Σ α_j J_jᵀ(f_j − M_j J̇_j ẏ), M_y = Σ α_j J_jᵀ M_j J_j. No allocation.
  void pullback(TreeData& data) const;
  /// q̈ = (M + λI)⁻¹ f by Cholesky, or M⁺ f if that fails or is ill-conditioned. No allocation.
  void resolve(TreeData& data) const;
  /// One control step: pushforward, leaves, pullback, resolve; returns q̈ (size nv). No allocation, no throw.
  const Eigen::VectorXd& step(TreeData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& v, double t) const;

  /// The space a child of this node lives below (what checkParent() of a new child receives).
  ParentSpace parentSpace(NodeId id) const;

  /// Checks that a TreeData was made by this tree (sizes); throws TreeError otherwise.
  void checkData(const TreeData& data) const;

 private:
  NodeId addNode(NodeId parent, const std::string& name, TreeNode node, const char* what);
  /// Adds α Jᵀ(f − M J̇ẏ) and α Jᵀ M J of task-map node i to its parent's f and M (its kernel: see pull_).
  void pullMap(TreeData& data, NodeId i, double alpha) const;

  /// How a task map's RMP is pulled back, chosen once when it is added from its and its parent's dimensions.
  enum class PullKernel : std::uint8_t {
    Row,      ///< a 1-D map (a distance): J is one row, the metric a scalar; a rank-one update (the same sums)
    Dynamic   ///< any other size: dynamic products, with a diagonal metric (a per-row policy) exploited
  };

  std::shared_ptr<const RobotModel> robot_;
  TreeOptions options_;
  std::vector<TreeNode> nodes_;
  std::vector<PullKernel> pull_;  // per node (used for task maps)
};

}  // namespace rmpkit
