#include "rmpkit/tree.hpp"

#include "plugin_boundary.hpp"
#include "rmpkit/symmetric_eigen.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rmpkit {

const char* nodeStatusName(NodeStatus status) {
  switch (status) {
    case NodeStatus::Active: return "active";
    case NodeStatus::Disabled: return "disabled";
    case NodeStatus::Failed: return "failed";
    case NodeStatus::Threw: return "threw";
    case NodeStatus::NonFinite: return "non_finite";
    case NodeStatus::ParentExcluded: return "parent_excluded";
    case NodeStatus::NoContribution: return "no_contribution";
  }
  return "unknown";
}

void TreeData::setWeight(NodeId id, double weight) {
  weight_[id] = (std::isfinite(weight) && weight > 0.0) ? weight : 0.0;
}

RmpTree::RmpTree(std::shared_ptr<const RobotModel> robot, TreeOptions options)
    : robot_(std::move(robot)), options_(options) {
  if (!robot_) throw TreeError("error: RmpTree needs a robot model, got a null pointer");
  TreeNode root;
  root.name = "";
  root.path = "/tree";
  root.type = "robot";
  root.dim = robot_->nv();
  root.position_dim = robot_->nq();
  nodes_.push_back(std::move(root));
  pull_.push_back(PullKernel::Dynamic);
}

RmpTree::RmpTree(int root_dim, TreeOptions options) : options_(options) {
  if (root_dim <= 0)
    throw TreeError("error: the root of an RmpTree needs a positive dimension, got " + std::to_string(root_dim));
  TreeNode root;
  root.path = "/tree";
  root.type = "vector_space";
  root.dim = root.position_dim = root_dim;
  nodes_.push_back(std::move(root));
  pull_.push_back(PullKernel::Dynamic);
}

ParentSpace RmpTree::parentSpace(NodeId id) const {
  const TreeNode& node = nodes_[id];
  return ParentSpace{node.position_dim, node.dim, id == 0, robot_.get()};
}

NodeId RmpTree::addNode(NodeId parent, const std::string& name, TreeNode node, const char* what) {
  if (parent < 0 || parent >= static_cast<NodeId>(nodes_.size()))
    throw TreeError("error: cannot add " + std::string(what) + " '" + name + "': parent id " +
                    std::to_string(parent) + " does not exist (the tree has " + std::to_string(nodes_.size()) +
                    " nodes)");
  const TreeNode& parent_node = nodes_[parent];
  const std::string path = parent_node.path + "/" + name;
  if (name.empty() || name.find('/') != std::string::npos)
    throw TreeError(path + ": error: a node name must be non-empty and contain no '/', got '" + name + "'");
  if (parent_node.kind == TreeNode::Kind::Leaf)
    throw TreeError(path + ": error: cannot add a child under '" + parent_node.path +
                    "', which is a leaf policy; only task maps and the root have children");
  for (NodeId sibling : parent_node.children)
    if (nodes_[sibling].name == name)
      throw TreeError(path + ": error: '" + parent_node.path + "' already has a child named '" + name + "'");
  if (!(std::isfinite(node.initial.weight) && node.initial.weight >= 0.0))
    throw TreeError(path + ": error: weight must be finite and >= 0, got " + std::to_string(node.initial.weight));
  node.name = name;
  node.path = path;
  node.parent = parent;
  const NodeId id = static_cast<NodeId>(nodes_.size());
  const PullKernel kernel = node.dim == 1 ? PullKernel::Row : PullKernel::Dynamic;
  nodes_.push_back(std::move(node));
  pull_.push_back(kernel);
  nodes_[parent].children.push_back(id);
  return id;
}

NodeId RmpTree::addTaskMap(NodeId parent, const std::string& name, std::shared_ptr<const TaskMap> map,
                           NodeOptions options) {
  if (!map) throw TreeError("error: task map '" + name + "' is a null pointer");
  if (parent >= 0 && parent < static_cast<NodeId>(nodes_.size())) {
    const std::string reason = map->checkParent(parentSpace(parent));
    if (!reason.empty()) {
      const std::string path = nodes_[parent].path + "/" + name;
      throw TreeError(path + (options.type.empty() ? "" : " (" + options.type + ")") + ": error: " + reason);
    }
  }
  const int dim = map->dim();
  if (dim <= 0) throw TreeError("error: task map '" + name + "' has output dimension " + std::to_string(dim));
  TreeNode node;
  node.kind = TreeNode::Kind::TaskMap;
  node.type = options.type;
  node.dim = node.position_dim = dim;
  node.initial = options;
  node.reporting = dynamic_cast<const MapReporting*>(map.get());
  node.map = std::move(map);
  return addNode(parent, name, std::move(node), "task map");
}

NodeId RmpTree::addLeaf(NodeId parent, const std::string& name, std::shared_ptr<const LeafPolicy> leaf,
                        NodeOptions options) {
  if (!leaf) throw TreeError("error: leaf '" + name + "' is a null pointer");
  int dim = 0;
  if (parent >= 0 && parent < static_cast<NodeId>(nodes_.size())) {
    const ParentSpace space = parentSpace(parent);
    const std::string reason = leaf->checkParent(space);
    if (!reason.empty()) {
      const std::string path = nodes_[parent].path + "/" + name;
      throw TreeError(path + (options.type.empty() ? "" : " (" + options.type + ")") + ": error: " + reason);
    }
    dim = space.velocity_dim;
  }
  TreeNode node;
  node.kind = TreeNode::Kind::Leaf;
  node.type = options.type;
  node.dim = node.position_dim = dim;
  node.initial = options;
  node.goal = dynamic_cast<const GoalPolicy*>(leaf.get());
  node.diagonal = dynamic_cast<const DiagonalMetricLeaf*>(leaf.get());
  node.leaf = std::move(leaf);
  return addNode(parent, name, std::move(node), "leaf");
}

std::optional<NodeId> RmpTree::findNode(const std::string& path) const {
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].path == path) return static_cast<NodeId>(i);
  return std::nullopt;
}

TreeData RmpTree::createData() const {
  TreeData data;
  const std::size_t n = nodes_.size();
  data.weight_.resize(n);
  data.enabled_.resize(n);
  data.x_.resize(n);
  data.xd_.resize(n);
  data.Jdot_yd_.resize(n);
  data.f_.resize(n);
  data.f_tmp_.resize(n);
  data.J_.resize(n);
  data.M_.resize(n);
  data.MJ_tmp_.resize(n);
  data.status_.assign(n, NodeStatus::Active);
  data.diagonal_.assign(n, 1);  // every M starts as zero
  data.rows_in_use_.assign(n, 0);
  data.fault_count_.assign(n, 0);
  data.last_fault_.assign(n, NodeStatus::Active);
  data.fault_text_.assign(n, {});
  data.faults_.reserve(n);
  data.workspace_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const TreeNode& node = nodes_[i];
    data.weight_[i] = node.initial.weight;
    data.enabled_[i] = node.initial.enabled ? 1 : 0;
    if (node.kind != TreeNode::Kind::Leaf) {  // a leaf reads its parent's x and ẋ
      data.x_[i] = Eigen::VectorXd::Zero(node.position_dim);
      data.xd_[i] = Eigen::VectorXd::Zero(node.dim);
    }
    data.f_[i] = Eigen::VectorXd::Zero(node.dim);
    data.M_[i] = Eigen::MatrixXd::Zero(node.dim, node.dim);
    if (node.kind == TreeNode::Kind::TaskMap) {
      const int parent_dim = nodes_[node.parent].dim;
      data.J_[i] = Eigen::MatrixXd::Zero(node.dim, parent_dim);
      data.rows_in_use_[i] = node.dim;
      data.Jdot_yd_[i] = Eigen::VectorXd::Zero(node.dim);
      data.f_tmp_[i] = Eigen::VectorXd::Zero(node.dim);
      data.MJ_tmp_[i] = Eigen::MatrixXd::Zero(node.dim, parent_dim);
    }
    if (node.diagonal) data.f_tmp_[i] = Eigen::VectorXd::Zero(node.dim);  // the metric's diagonal m
    const std::string call = node.path + (node.type.empty() ? "" : " (" + node.type + ")") + ": error: createWorkspace()";
    if (node.map)
      data.workspace_[i] = callAtSetUp(call, [&] { return node.map->createWorkspace(parentSpace(node.parent)); });
    if (node.leaf) data.workspace_[i] = callAtSetUp(call, [&] { return node.leaf->createWorkspace(node.dim); });
    if (node.map) data.owners_.push_back(node.map);  // a workspace's code lives with its map or leaf
    if (node.leaf) data.owners_.push_back(node.leaf);
  }
  if (robot_) {
    data.robot_ = robot_;
    data.kinematics_ = std::make_unique<Kinematics>(*robot_);
    data.x_[0] = robot_->neutralConfiguration();
  }
  const int nv = nodes_[0].dim;
  data.qdd_ = Eigen::VectorXd::Zero(nv);
  data.resolve_tmp_ = Eigen::VectorXd::Zero(nv);
  data.regularized_ = Eigen::MatrixXd::Zero(nv, nv);
  data.llt_ = std::make_unique<Eigen::LLT<Eigen::MatrixXd>>(nv);
  data.eigen_ = std::make_unique<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>>(nv);
  data.eigenvectors_ = Eigen::MatrixXd::Zero(nv, nv);
  data.eigenvalues_ = Eigen::VectorXd::Zero(nv);
  return data;
}

void RmpTree::checkData(const TreeData& data) const {
  if (data.status_.size() != nodes_.size() || data.qdd_.size() != nodes_[0].dim)
    throw TreeError("error: this TreeData was made for another tree (" + std::to_string(data.status_.size()) +
                    " nodes, root dimension " + std::to_string(data.qdd_.size()) + "; this tree has " +
                    std::to_string(nodes_.size()) + " nodes, root dimension " + std::to_string(nodes_[0].dim) +
                    "); make it with createData()");
}

namespace {
/// Eigenvalues of the root metric below this fraction of the largest are dropped by the pseudo-inverse.
constexpr double kPseudoInverseTolerance = 1e-9;

/// Whether every entry of a node buffer is finite, in one pass without temporaries: Σ_k 0·v_k is 0 while every v_k
/// is finite and NaN as soon as one is NaN or ±Inf (what Eigen's allFinite() tests, without its per-call set-up);
/// four partial sums, so that long buffers (collision rows) are not one chain of dependent additions.
template <typename Buffer>
bool finite(const Buffer& buffer) {
  const double* v = buffer.data();
  const Eigen::Index n = buffer.size();
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  Eigen::Index k = 0;
  for (; k + 4 <= n; k += 4) s0 += 0.0 * v[k], s1 += 0.0 * v[k + 1], s2 += 0.0 * v[k + 2], s3 += 0.0 * v[k + 3];
  for (; k < n; ++k) s0 += 0.0 * v[k];
  return (s0 + s1) + (s2 + s3) == 0.0;
}

/// finite() of the first `rows` rows of a column-major matrix, column by column.
bool finiteTopRows(const Eigen::MatrixXd& J, Eigen::Index rows) {
  if (rows == J.rows()) return finite(J);
  for (Eigen::Index c = 0; c < J.cols(); ++c)
    if (!finite(J.col(c).head(rows))) return false;
  return true;
}

/// A plugin's evaluate() at the plugin boundary: Active, Failed (it returned false) or Threw (whatever it threw),
/// the exception's text copied into text (kFaultTextSize bytes, cut; no allocation).
template <typename Evaluate>
NodeStatus guarded(Evaluate&& evaluate, char* text) noexcept {
  try {
    return evaluate() ? NodeStatus::Active : NodeStatus::Failed;
  } catch (const std::exception& error) {
    std::snprintf(text, TreeData::kFaultTextSize, "%s", error.what());
  } catch (...) {
    std::snprintf(text, TreeData::kFaultTextSize, "%s", "an exception that is not a std::exception");
  }
  return NodeStatus::Threw;
}
}  // namespace

void TreeData::recordFault(NodeId id) {
  ++fault_count_[id];
  last_fault_[id] = status_[id];
  if (status_[id] != NodeStatus::Threw) fault_text_[id][0] = '\0';
  faults_.push_back(id);  // capacity reserved for every node: no allocation
}

void RmpTree::pushforward(TreeData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v, double t) const {
  data.faults_.clear();
  data.x_[0] = q;
  data.xd_[0] = v;
  data.status_[0] = NodeStatus::Active;
  if (data.kinematics_) data.kinematics_->update(q, v);
  const Kinematics* kinematics = data.kinematics_.get();
  const bool curvature = options_.curvature_terms;
  for (std::size_t i = 1; i < nodes_.size(); ++i) {
    const TreeNode& node = nodes_[i];
    const NodeStatus parent_status = data.status_[node.parent];
    if (parent_status != NodeStatus::Active) {
      data.status_[i] = parent_status == NodeStatus::Disabled ? NodeStatus::Disabled : NodeStatus::ParentExcluded;
      continue;
    }
    if (!data.enabled_[i] || data.weight_[i] <= 0.0) {
      data.status_[i] = NodeStatus::Disabled;
      continue;
    }
    data.status_[i] = NodeStatus::Active;
    if (node.kind != TreeNode::Kind::TaskMap) continue;
    TaskMapInput in{data.x_[node.parent], data.xd_[node.parent], kinematics, t, curvature};
    TaskMapOutput out{data.x_[i], data.xd_[i], data.J_[i], data.Jdot_yd_[i]};
    data.status_[i] =
        guarded([&] { return node.map->evaluate(in, out, data.workspace_[i].get()); }, data.fault_text_[i].data());
    // A map that names more rows in use than it has has broken its contract: left out as if it had failed.
    const Eigen::Index rows = out.rows_in_use < 0 ? node.dim : out.rows_in_use;
    if (data.status_[i] == NodeStatus::Active && rows > node.dim) data.status_[i] = NodeStatus::Failed;
    data.rows_in_use_[i] = std::min<Eigen::Index>(rows, node.dim);
    // J̇ẏ is read (and checked) only with the curvature terms on; off, a map may leave it unwritten (zero).
    if (data.status_[i] == NodeStatus::Active &&
        !(finite(data.x_[i]) && finite(data.xd_[i]) && finiteTopRows(data.J_[i], rows) &&
          (!curvature || finite(data.Jdot_yd_[i].head(rows)))))
      data.status_[i] = NodeStatus::NonFinite;
    if (data.status_[i] != NodeStatus::Active) data.recordFault(static_cast<NodeId>(i));
  }
}

namespace {
/// Sets a node's buffer to zero (a 1 x 1 one without a call to memset: most leaves below distances are 1-D).
template <typename Buffer>
void zero(Buffer& buffer) {
  if (buffer.size() == 1)
    buffer.data()[0] = 0.0;
  else
    buffer.setZero();
}
}  // namespace

void RmpTree::evaluateLeaves(TreeData& data, double t) const {
  const Kinematics* kinematics = data.kinematics_.get();
  for (std::size_t i = 1; i < nodes_.size(); ++i) {
    const TreeNode& node = nodes_[i];
    if (node.kind != TreeNode::Kind::Leaf || data.status_[i] != NodeStatus::Active) continue;
    LeafInput in{data.x_[node.parent], data.xd_[node.parent], t, kinematics, data.operator_input_};
    Workspace* workspace = data.workspace_[i].get();
    zero(data.f_[i]);
    if (node.diagonal) {
      // Only the diagonal: M's other entries are zero since createData() and nothing writes them.
      Eigen::VectorXd& m = data.f_tmp_[i];
      zero(m);
      data.status_[i] = guarded([&] { return node.diagonal->evaluateDiagonal(in, data.f_[i], m, workspace); },
                                data.fault_text_[i].data());
      data.M_[i].diagonal() = m;
      if (data.status_[i] == NodeStatus::Active && !(finite(data.f_[i]) && finite(m)))
        data.status_[i] = NodeStatus::NonFinite;
    } else {
      zero(data.M_[i]);
      LeafOutput out{data.f_[i], data.M_[i]};
      data.status_[i] = guarded([&] { return node.leaf->evaluate(in, out, workspace); }, data.fault_text_[i].data());
      if (data.status_[i] == NodeStatus::Active && !(finite(data.f_[i]) && finite(data.M_[i])))
        data.status_[i] = NodeStatus::NonFinite;
    }
    if (data.status_[i] != NodeStatus::Active) data.recordFault(static_cast<NodeId>(i));
  }
}

namespace {
/// Whether every entry of a square matrix off its diagonal is zero (a per-coordinate policy's metric).
bool offDiagonalZero(const Eigen::MatrixXd& M) {
  const Eigen::Index n = M.rows();
  for (Eigen::Index c = 0; c < n; ++c)
    if (M.col(c).head(c).cwiseAbs().sum() != 0.0 || M.col(c).tail(n - c - 1).cwiseAbs().sum() != 0.0) return false;
  return true;
}

/// What pulling one task map back reads and writes: its J, M, f, J̇ẏ, scratch, and its parent's f and M.
struct PullTerms {
  const Eigen::MatrixXd& J;
  const Eigen::MatrixXd& M;
  const Eigen::VectorXd& f;
  const Eigen::VectorXd& Jdot_yd;
  Eigen::VectorXd& f_child;  // scratch: f − M J̇ẏ
  Eigen::MatrixXd& MJ;       // scratch: M J
  Eigen::VectorXd& f_parent;
  Eigen::MatrixXd& M_parent;
  Eigen::Index rows_in_use;  // rows of J (and J̇ẏ) that may be non-zero: the first ones
};

/// A 1-D map (J one row j, metric m) into a parent of dimension N: f_p += α jᵀ(f − m J̇ẏ), M_p += α jᵀ(m j), entry
/// by entry, j and m j copied first (so that the compiler knows the parent's buffers do not alias them).
template <int N>
void pullRowOf(const PullTerms& t, bool curvature, double alpha) {
  double j[N], mj[N];
  const double m = t.M(0, 0);
  double f_child = t.f[0];
  if (curvature) f_child -= m * t.Jdot_yd[0];
  for (int a = 0; a < N; ++a) j[a] = t.J.data()[a], mj[a] = m * j[a];
  double* f = t.f_parent.data();
  for (int a = 0; a < N; ++a) f[a] += alpha * (j[a] * f_child);
  double* M = t.M_parent.data();
  for (int b = 0; b < N; ++b)
    for (int a = 0; a < N; ++a) M[b * N + a] += alpha * (j[a] * mj[b]);
}

/// pullRowOf() for a parent of any dimension.
void pullRow(const PullTerms& t, bool curvature, double alpha) {
  const Eigen::Index n = t.J.cols();
  if (n == 3) return pullRowOf<3>(t, curvature, alpha);
  if (n == 6) return pullRowOf<6>(t, curvature, alpha);
  if (n == 7) return pullRowOf<7>(t, curvature, alpha);
  const double m = t.M(0, 0);
  double f_child = t.f[0];
  if (curvature) f_child -= m * t.Jdot_yd[0];
  const double* j = t.J.data();
  double* f = t.f_parent.data();
  for (Eigen::Index a = 0; a < n; ++a) f[a] += alpha * (j[a] * f_child);
  double* M = t.M_parent.data();
  for (Eigen::Index b = 0; b < n; ++b) {
    const double mj = m * j[b];
    double* column = M + b * n;
    for (Eigen::Index a = 0; a < n; ++a) column[a] += alpha * (j[a] * mj);
  }
}

/// How many leading rows of a map's J the diagonal pullback reads when rows `used`, ... of its `rows` are zero:
/// `used` rounded up to a multiple of 16, at least 32 (at most `rows`), where the product's depth `rows` is one of
/// Eigen's depth blocks (else every row). Eigen's products over these rows then sum the same non-zero terms in the same
/// order as over every row, so the result is the full product's bit for bit (tests/test_tree.cpp checks it on random
/// rows): rows that are not used cost nothing, and no result changes.
Eigen::Index pulledRows(Eigen::Index used, Eigen::Index rows, Eigen::Index cols) {
  if (used >= rows) return rows;
  Eigen::Index depth_block = rows, m = cols, n = cols;
  Eigen::internal::computeProductBlockingSizes<double, double, 1>(depth_block, m, n, Eigen::Index(1));
  if (depth_block < rows) return rows;
  return std::min(rows, std::max<Eigen::Index>(32, (used + 15) / 16 * 16));
}

/// The dynamic pullback of a map whose metric is diagonal (per-row policies, e.g. collision avoidance), over its
/// first r rows (pulledRows()): M J and M J̇ẏ are then exactly what the dense products give (each entry one product
/// plus exact zeros) for a fraction of the work, and Jᵀ(M J) is the same dynamic product as over every row.
void pullDiagonal(const PullTerms& t, Eigen::Index r, bool curvature, double alpha) {
  auto f_child = t.f_child.head(r);
  f_child = t.f.head(r);
  if (curvature) f_child -= t.M.diagonal().head(r).cwiseProduct(t.Jdot_yd.head(r));
  const auto J = t.J.topRows(r);
  t.f_parent.noalias() += alpha * (J.transpose() * f_child);
  auto MJ = t.MJ.topRows(r);
  MJ.noalias() = t.M.diagonal().head(r).asDiagonal() * J;
  t.M_parent.noalias() += alpha * (J.transpose() * MJ);
}

/// Any size with dynamic products (Eigen's order of the sums: the results of the dense products, bit for bit); a
/// diagonal metric by pullDiagonal().
void pullDynamic(const PullTerms& t, bool diagonal, bool curvature, double alpha) {
  if (diagonal) return pullDiagonal(t, pulledRows(t.rows_in_use, t.J.rows(), t.J.cols()), curvature, alpha);
  t.f_child = t.f;
  if (curvature) t.f_child.noalias() -= t.M * t.Jdot_yd;
  t.f_parent.noalias() += alpha * (t.J.transpose() * t.f_child);
  t.MJ.noalias() = t.M * t.J;
  t.M_parent.noalias() += alpha * (t.J.transpose() * t.MJ);
}
}  // namespace

void RmpTree::pullMap(TreeData& data, NodeId i, double alpha) const {
  const NodeId p = nodes_[i].parent;
  const PullTerms terms{data.J_[i],     data.M_[i],      data.f_[i], data.Jdot_yd_[i], data.f_tmp_[i],
                        data.MJ_tmp_[i], data.f_[p],      data.M_[p], data.rows_in_use_[i]};
  switch (pull_[i]) {
    case PullKernel::Row: pullRow(terms, options_.curvature_terms, alpha); break;
    case PullKernel::Dynamic: pullDynamic(terms, data.diagonal_[i] != 0, options_.curvature_terms, alpha); break;
  }
}

void RmpTree::pullback(TreeData& data) const {
  // Inner nodes start empty (a diagonal metric until a child adds more); a task map contributes only if at least
  // one child did.
  std::vector<NodeStatus>& status = data.status_;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].kind == TreeNode::Kind::Leaf) continue;
    zero(data.f_[i]);
    // A task map whose metric was diagonal in the last pullback (tracked exactly for the Dynamic kernel's maps) holds
    // zeros off the diagonal: only the diagonal needs clearing (n, not n² entries below many distance rows).
    if (i != 0 && pull_[i] == PullKernel::Dynamic && data.diagonal_[i])
      data.M_[i].diagonal().setZero();
    else
      zero(data.M_[i]);
    data.diagonal_[i] = 1;
    if (status[i] == NodeStatus::Active && i != 0) status[i] = NodeStatus::NoContribution;
  }
  for (std::size_t i = nodes_.size() - 1; i >= 1; --i) {
    const TreeNode& node = nodes_[i];
    if (status[i] != NodeStatus::Active) continue;
    const NodeId p = node.parent;
    const double alpha = data.weight_[i];
    if (node.kind == TreeNode::Kind::Leaf) {
      // A leaf acts on its parent's space itself: no map, no Jacobian, no curvature.
      if (node.dim == 1) {
        data.f_[p][0] += alpha * data.f_[i][0];
        data.M_[p](0, 0) += alpha * data.M_[i](0, 0);
      } else if (node.diagonal) {
        data.f_[p].noalias() += alpha * data.f_[i];
        data.M_[p].diagonal().noalias() += alpha * data.f_tmp_[i];  // the same sums: the rest adds zeros
      } else {
        data.f_[p].noalias() += alpha * data.f_[i];
        data.M_[p].noalias() += alpha * data.M_[i];
        // Only a task map's metric is read as diagonal (pullDynamic()), so only there is it checked.
        if (p != 0 && data.diagonal_[p] && pull_[p] == PullKernel::Dynamic)
          data.diagonal_[p] = offDiagonalZero(data.M_[i]) ? 1 : 0;
      }
    } else {
      pullMap(data, static_cast<NodeId>(i), alpha);
      if (nodes_[p].dim > 1) data.diagonal_[p] = 0;  // a pulled-back map fills its parent's metric
    }
    if (p != 0 && status[p] == NodeStatus::NoContribution) status[p] = NodeStatus::Active;
  }
}

namespace {
/// The Cholesky resolve of a root of fixed dimension N with the diagonal condition estimate, on the stack: q̈ =
/// (sym(M) + λI)⁻¹ f. False (nothing written but the estimate) if the factorisation fails or the estimate exceeds
/// max_condition, as in the dynamic path; the caller then takes the pseudo-inverse.
template <int N>
bool choleskyFixed(const Eigen::MatrixXd& M_root, const Eigen::VectorXd& f, const TreeOptions& options,
                   Eigen::VectorXd& qdd, ResolveReport& report) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Eigen::Map<const Matrix> M(M_root.data());
  Matrix regularized = 0.5 * (M + M.transpose());
  regularized.diagonal().array() += options.regularization;
  const Eigen::LLT<Matrix> llt(regularized);
  if (llt.info() != Eigen::Success) return false;
  const auto diagonal = llt.matrixLLT().diagonal();
  const double ratio = diagonal.maxCoeff() / diagonal.minCoeff();
  const double condition = ratio * ratio;
  report.condition_number = condition;
  if (!(std::isfinite(condition) && condition > 0.0 && condition <= options.max_condition)) return false;
  // The factor is the dynamic LLT's, bit for bit; the triangular solves are the dynamic ones (the fixed-size solves
  // sum in another order), so that q̈ is what the dynamic path gives.
  const Eigen::Map<const Eigen::MatrixXd> L(llt.matrixLLT().data(), N, N);
  qdd = f;
  L.triangularView<Eigen::Lower>().solveInPlace(qdd);
  L.triangularView<Eigen::Lower>().adjoint().solveInPlace(qdd);
  return true;
}

/// choleskyFixed() for the common small roots (a 3-D point, a 6-DoF floating base, a 7-DoF arm); false otherwise.
bool choleskyFixedSize(int n, const Eigen::MatrixXd& M, const Eigen::VectorXd& f, const TreeOptions& options,
                       Eigen::VectorXd& qdd, ResolveReport& report, bool& handled) {
  handled = options.condition_estimate == ConditionEstimate::CholeskyDiagonal && (n == 3 || n == 6 || n == 7);
  if (!handled) return false;
  if (n == 3) return choleskyFixed<3>(M, f, options, qdd, report);
  if (n == 6) return choleskyFixed<6>(M, f, options, qdd, report);
  return choleskyFixed<7>(M, f, options, qdd, report);
}
}  // namespace

void RmpTree::resolve(TreeData& data) const {
  const int n = nodes_[0].dim;
  ResolveReport& report = data.report_;
  report = ResolveReport{};
  bool fixed_size = false;
  bool solved = choleskyFixedSize(n, data.M_[0], data.f_[0], options_, data.qdd_, report, fixed_size);
  if (!fixed_size) {
    // Symmetrise: J^T M J is symmetric in exact arithmetic only.
    data.regularized_ = 0.5 * (data.M_[0] + data.M_[0].transpose());
    data.regularized_.diagonal().array() += options_.regularization;
    data.llt_->compute(data.regularized_);
  }
  if (!fixed_size && data.llt_->info() == Eigen::Success) {
    const auto diagonal = data.llt_->matrixLLT().diagonal();
    double condition;
    if (options_.condition_estimate == ConditionEstimate::Exact) {
      data.eigen_->compute(data.regularized_, Eigen::EigenvaluesOnly);
      const auto& values = data.eigen_->eigenvalues();
      condition = values[n - 1] / values[0];
    } else {
      const double ratio = diagonal.maxCoeff() / diagonal.minCoeff();
      condition = ratio * ratio;
    }
    report.condition_number = condition;
    if (std::isfinite(condition) && condition > 0.0 && condition <= options_.max_condition) {
      data.qdd_ = data.f_[0];
      data.llt_->solveInPlace(data.qdd_);
      solved = true;
    }
  }
  if (!solved) {
    // Pseudo-inverse of the unregularised metric: drop the directions no leaf cares about.
    report.used_pseudo_inverse = true;
    data.regularized_ = 0.5 * (data.M_[0] + data.M_[0].transpose());
    if (!data.regularized_.allFinite() ||
        symmetricEigenInPlace(data.regularized_, data.eigenvectors_, data.eigenvalues_) < 0) {
      data.qdd_.setZero();
      report.result_finite = false;
      return;
    }
    const Eigen::VectorXd& values = data.eigenvalues_;
    const Eigen::MatrixXd& vectors = data.eigenvectors_;
    const double largest = std::max(std::abs(values[0]), std::abs(values[n - 1]));
    const double threshold = kPseudoInverseTolerance * largest;
    data.resolve_tmp_.noalias() = vectors.transpose() * data.f_[0];
    double smallest_kept = largest;
    for (int k = 0; k < n; ++k) {
      if (values[k] > threshold) {
        data.resolve_tmp_[k] /= values[k];
        smallest_kept = std::min(smallest_kept, values[k]);
      } else {
        data.resolve_tmp_[k] = 0.0;
      }
    }
    data.qdd_.noalias() = vectors * data.resolve_tmp_;
    report.condition_number = largest > 0.0 ? largest / smallest_kept : 1.0;
  }
  if (!data.qdd_.allFinite()) {
    data.qdd_.setZero();
    report.result_finite = false;
  }
}

const Eigen::VectorXd& RmpTree::step(TreeData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v, double t) const {
  pushforward(data, q, v, t);
  evaluateLeaves(data, t);
  pullback(data);
  resolve(data);
  return data.qdd_;
}

}  // namespace rmpkit
