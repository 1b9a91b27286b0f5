#include "rmpkit/controller.hpp"

#include <limits>

#include "plugin_boundary.hpp"
#include "rmpkit/capabilities.hpp"

namespace rmpkit {
namespace {

int inputDimension(const InputSource* input, const Adapter* adapter, int requested) {
  if (input) return input->dim();
  if (requested >= 0) return requested;
  if (adapter && adapter->dim() != kAnyDimension) return adapter->dim();
  return 0;
}

}  // namespace

Controller::Controller(const Configuration& configuration, double dt)
    : Controller(configuration.tree, dt > 0.0 ? dt : configuration.simulation.dt, configuration.input,
                 configuration.adapter, configuration.input_space ? configuration.input_space->dim() : -1) {}

Controller::Controller(std::shared_ptr<const RmpTree> tree, double dt, std::shared_ptr<const InputSource> input,
                       std::shared_ptr<const Adapter> adapter, int input_dim)
    : tree_(std::move(tree)), input_(std::move(input)), adapter_(std::move(adapter)), dt_(dt) {
  if (!tree_) throw Error("error: a controller needs a tree, got a null pointer");
  if (!(dt_ > 0.0)) throw Error("error: a controller needs a control period dt > 0 s, got " + std::to_string(dt_));
  const int dim = inputDimension(input_.get(), adapter_.get(), input_dim);
  if (input_ && input_dim >= 0 && input_dim != dim)
    throw Error("error: the input source gives u_H of size " + std::to_string(dim) + ", expected " +
                std::to_string(input_dim) + " (the input manifold H's dimension)");
  if (adapter_ && adapter_->dim() != kAnyDimension && adapter_->dim() != dim)
    throw Error("error: the adapter reads u_H of size " + std::to_string(adapter_->dim()) + ", but u_H has size " +
                std::to_string(dim));
  input_channels_ = dynamic_cast<const ChannelReporting*>(input_.get());
  adapter_channels_ = dynamic_cast<const ChannelReporting*>(adapter_.get());
  u_ = Eigen::VectorXd::Zero(dim);
  external_u_ = Eigen::VectorXd::Zero(dim);
  prepare();
}

void Controller::prepare() {
  data_ = tree_->createData();
  input_workspace_ = input_ ? callAtSetUp("error: the input source's createWorkspace()",
                                          [&] { return input_->createWorkspace(*tree_); })
                            : nullptr;
  adapter_workspace_ = adapter_ ? callAtSetUp("error: the adapter's createWorkspace()",
                                              [&] { return adapter_->createWorkspace(*tree_); })
                                : nullptr;
  u_.setZero();
  // Leaves that read the operator's input (rmp/operator_velocity) see this step's u_H.
  data_.setOperatorInput(u_.size() > 0 ? &u_ : nullptr);
  weights_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(tree_->nodes().size()));
  adapter_channel_names_ = adapter_channels_ ? adapter_channels_->channelNames(adapter_workspace_.get())
                                             : std::vector<std::string>{};
  input_channel_names_ = input_channels_ ? input_channels_->channelNames(input_workspace_.get())
                                         : std::vector<std::string>{};
  adapter_values_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(adapter_channel_names_.size()));
  input_values_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(input_channel_names_.size()));
  faults_ = ControllerFaults{};
  input_fault_count_ = adapter_fault_count_ = 0;
  t_ = 0.0;
}

void Controller::reset() { prepare(); }

const Eigen::VectorXd& Controller::step(const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v, double t) noexcept {
  pushforward(q, v, t);
  readInput();
  evaluateLeaves();
  adapt();
  return resolve();
}

void Controller::pushforward(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                             double t) noexcept {
  t_ = t;
  const bool rejected = faults_.input_rejected && external_input_;  // set by setInput() for the coming steps
  faults_ = ControllerFaults{};
  faults_.input_rejected = rejected;
  tree_->pushforward(data_, q, v, t);
}

void Controller::readInput() noexcept {
  if (external_input_) {
    u_ = external_u_;
    return;
  }
  if (!input_) return;
  bool ok = false;
  try {
    ok = input_->update(InputSourceInput{*tree_, data_, t_, dt_}, u_, input_workspace_.get());
  } catch (...) {
    faults_.input_threw = true;
  }
  if (!ok || !u_.allFinite()) {
    u_.setZero();
    faults_.input_failed = true;
    ++input_fault_count_;
  }
}

void Controller::evaluateLeaves() noexcept { tree_->evaluateLeaves(data_, t_); }

void Controller::adapt() noexcept {
  if (!adapter_) return;
  const Eigen::Index n = weights_.size();
  for (Eigen::Index i = 0; i < n; ++i) weights_[i] = data_.weight(static_cast<NodeId>(i));
  bool ok = false;
  try {
    ok = adapter_->update(AdapterInput{*tree_, data_, u_, t_, dt_}, weights_, adapter_workspace_.get());
  } catch (...) {
    faults_.adapter_threw = true;
  }
  if (!ok) {
    faults_.adapter_failed = true;
    ++adapter_fault_count_;
    return;
  }
  for (Eigen::Index i = 1; i < n; ++i) data_.setWeight(static_cast<NodeId>(i), weights_[i]);
}

const Eigen::VectorXd& Controller::resolve() noexcept {
  tree_->pullback(data_);
  tree_->resolve(data_);
  return data_.acceleration();
}

bool Controller::setInput(const Eigen::Ref<const Eigen::VectorXd>& u) noexcept {
  external_input_ = true;
  const bool usable = u.size() == external_u_.size() && u.allFinite();
  if (usable)
    external_u_ = u;
  else
    external_u_.setZero();
  faults_.input_rejected = !usable;
  return usable;
}

void Controller::useInputSource() noexcept {
  external_input_ = false;
  faults_.input_rejected = false;
}

bool Controller::inputFinished() const noexcept {
  if (!input_) return false;
  try {
    return input_->finished(input_workspace_.get());
  } catch (...) {
    return false;
  }
}

const Eigen::VectorXd& Controller::adapterChannels() noexcept {
  if (adapter_channels_ && adapter_values_.size() > 0) {
    try {
      adapter_channels_->channels(adapter_workspace_.get(), adapter_values_);
    } catch (...) {
      adapter_values_.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  return adapter_values_;
}

const Eigen::VectorXd& Controller::inputChannels() noexcept {
  if (input_channels_ && input_values_.size() > 0) {
    try {
      input_channels_->channels(input_workspace_.get(), input_values_);
    } catch (...) {
      input_values_.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  return input_values_;
}

}  // namespace rmpkit
