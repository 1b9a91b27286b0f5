#include "rmpkit/input_space.hpp"

#include <cmath>

namespace rmpkit {

InputSpaceKinematics::InputSpaceKinematics(const RmpTree& tree, const InputSpace& space, std::vector<NodeId> nodes)
    : tree_(tree), space_(space), nodes_(std::move(nodes)) {
  const auto& all = tree.nodes();
  const int nv = tree.rootDim();
  needed_.assign(all.size(), 0);
  auto mark = [&](NodeId id) {
    for (NodeId n = id; n >= 0 && !needed_[static_cast<std::size_t>(n)]; n = all[static_cast<std::size_t>(n)].parent)
      needed_[static_cast<std::size_t>(n)] = 1;
  };
  for (NodeId n : nodes_) mark(n);
  for (const auto& c : space.coordinates) mark(c.node);
  root_J_.resize(all.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    if (needed_[i]) root_J_[i] = Eigen::MatrixXd::Zero(all[i].dim, nv);
  const int d = space.dim();
  h_ = Eigen::VectorXd::Zero(d);
  hd_ = Eigen::VectorXd::Zero(d);
  J_H_ = Eigen::MatrixXd::Zero(d, nv);
  gram_ = Eigen::MatrixXd::Zero(d, d);
  J_H_pinv_ = Eigen::MatrixXd::Zero(nv, d);
  solved_ = Eigen::MatrixXd::Zero(d, nv);
  llt_ = std::make_unique<Eigen::LLT<Eigen::MatrixXd>>(d);
  for (NodeId n : nodes_) B_.push_back(Eigen::MatrixXd::Zero(all[static_cast<std::size_t>(n)].dim, d));
}

bool InputSpaceKinematics::updateJacobians(const TreeData& data) {
  const auto& all = tree_.nodes();
  // Parents come before children, so one pass in node order chains J_root(n) = J(n) J_root(parent); below the root
  // J_root(parent) = I, whose product would only copy J(n).
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!needed_[i]) continue;
    if (i == 0) {
      root_J_[0].setIdentity();
      continue;
    }
    if (all[i].parent == 0) root_J_[i] = data.J(static_cast<NodeId>(i));
    else root_J_[i].noalias() = data.J(static_cast<NodeId>(i)) * root_J_[static_cast<std::size_t>(all[i].parent)];
  }
  for (int k = 0; k < space_.dim(); ++k) {
    const auto& c = space_.coordinates[static_cast<std::size_t>(k)];
    h_[k] = data.x(c.node)[c.index];
    hd_[k] = data.xd(c.node)[c.index];
    J_H_.row(k) = root_J_[static_cast<std::size_t>(c.node)].row(c.index);
  }
  // J_H⁺ = J_Hᵀ (J_H J_Hᵀ + εI)⁻¹, ε relative to the Gram matrix's scale.
  gram_.noalias() = J_H_ * J_H_.transpose();
  const double epsilon = 1e-10 * (1.0 + gram_.diagonal().maxCoeff());
  gram_.diagonal().array() += epsilon;
  llt_->compute(gram_);
  return llt_->info() == Eigen::Success && h_.allFinite() && hd_.allFinite();
}

bool InputSpaceKinematics::update(const TreeData& data) {
  const bool factored = updateJacobians(data);
  if (llt_->info() != Eigen::Success) return false;
  solved_ = J_H_;
  llt_->solveInPlace(solved_);  // (J_H J_Hᵀ + εI)⁻¹ J_H, the transpose of J_H⁺
  J_H_pinv_ = solved_.transpose();
  for (std::size_t k = 0; k < nodes_.size(); ++k) B_[k].noalias() = rootJacobian(k) * J_H_pinv_;
  return factored && J_H_pinv_.allFinite();
}

void InputSpaceKinematics::pseudoInverseTimes(Eigen::Ref<Eigen::VectorXd> w, Eigen::Ref<Eigen::VectorXd> y) const {
  llt_->solveInPlace(w);
  y.noalias() = J_H_.transpose() * w;
}

}  // namespace rmpkit
