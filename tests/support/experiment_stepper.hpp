// An experiment's closed loop, one control step at a time, as runExperiment (framework/src/simulation.cpp) takes
// it but without log.csv and summary.json: for the allocation tests, which count a step's heap allocations, and
// the benchmarks, which time a step and its phases. Header-only and free of Catch2 so that both can use it.
// Keep the order of the phases in step with runExperiment; tests/test_allocation.cpp checks that both end a run
// in the same state, bit for bit.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "rmpkit/config.hpp"

namespace rmpkit::test {

/// The per-run state of one experiment (tree data, the input source's and the adapter's workspaces, u_H, the
/// weights) and its state (q, v, t). step() and its phases allocate nothing; the constructor and reset() do.
class ExperimentStepper {
 public:
  /// Prepares the input source and the adapter on the experiment's tree and starts at q0, qd0, t = 0.
  explicit ExperimentStepper(const Experiment& experiment) : experiment_(experiment) { reset(); }

  /// Back to q0, qd0 and t = 0 with fresh tree data and workspaces (the adapter's weights, the operator's task).
  void reset() {
    const RmpTree& tree = *experiment_.tree;
    data_ = tree.createData();
    input_workspace_.reset();
    adapter_workspace_.reset();
    u_.resize(0);
    if (experiment_.input) {
      input_workspace_ = experiment_.input->prepare(tree);
      u_ = Eigen::VectorXd::Zero(experiment_.input->dim());
      data_.setOperatorInput(&u_);
    }
    if (experiment_.adapter) adapter_workspace_ = experiment_.adapter->prepare(tree);
    weights_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(tree.nodes().size()));
    map_nodes_.clear();
    target_nodes_.clear();
    for (std::size_t i = 1; i < tree.nodes().size(); ++i) {
      const TreeNode& node = tree.nodes()[i];
      if (node.kind == TreeNode::Kind::TaskMap) map_nodes_.push_back(static_cast<NodeId>(i));
      if (node.kind == TreeNode::Kind::Leaf && node.leaf->hasGoal()) target_nodes_.push_back(static_cast<NodeId>(i));
    }
    q_ = experiment_.q0;
    v_ = experiment_.qd0;
    k_ = 0;
    input_done_since_ = -1.0;
    below_speed_since_ = -1.0;
    fault_events_ = 0;
  }

  /// Time t = k dt of the next step (s).
  double time() const { return static_cast<double>(k_) * experiment_.simulation.dt; }

  /// Whether the steps also read what the run records (the maps' step metrics, the targets' goal errors); on by
  /// default, as in runExperiment. Benchmarks of the control step alone turn it off.
  void setRecording(bool on) { recording_ = on; }

  /// Phase 1: kinematics and every task map at (q, v, t), then the maps' step metrics (as the run reads them).
  void pushforward() {
    const RmpTree& tree = *experiment_.tree;
    tree.pushforward(data_, q_, v_, time());
    if (!recording_) return;
    for (NodeId id : map_nodes_) {
      if (data_.status(id) != NodeStatus::Active) continue;
      tree.node(id).map->stepMetrics(data_.workspace(id), step_metrics_, kMetricCapacity);
    }
  }
  /// Phase 2: the operator's input u_H for this step (zero if the source fails or gives NaN).
  void readInput() {
    if (!experiment_.input) return;
    const InputSourceInput in{*experiment_.tree, data_, time(), experiment_.simulation.dt};
    if (!experiment_.input->update(in, u_, input_workspace_.get()) || !u_.allFinite()) u_.setZero();
  }
  /// Phase 3: every leaf, then each target's goal error (as the run reads them).
  void evaluateLeaves() {
    const RmpTree& tree = *experiment_.tree;
    tree.evaluateLeaves(data_, time());
    if (!recording_) return;
    for (NodeId id : target_nodes_) {
      const TreeNode& node = tree.node(id);
      const LeafInput in{data_.x(node.parent), data_.xd(node.parent), time(), data_.kinematics()};
      last_goal_error_ = node.leaf->goalError(in);
    }
  }
  /// Phase 4: the adapter's new weights α (task adaptation), if the experiment has an adapter.
  void adapt() {
    if (!experiment_.adapter) return;
    const std::size_t n = experiment_.tree->nodes().size();
    for (std::size_t i = 0; i < n; ++i) weights_[static_cast<Eigen::Index>(i)] = data_.weight(static_cast<NodeId>(i));
    const AdapterInput in{*experiment_.tree, data_, u_, time(), experiment_.simulation.dt};
    if (experiment_.adapter->update(in, weights_, adapter_workspace_.get()))
      for (std::size_t i = 1; i < n; ++i) data_.setWeight(static_cast<NodeId>(i), weights_[static_cast<Eigen::Index>(i)]);
  }
  /// Phase 5: pullback and resolve; returns q̈ (size nv).
  const Eigen::VectorXd& resolve() {
    experiment_.tree->pullback(data_);
    experiment_.tree->resolve(data_);
    fault_events_ += data_.faultsThisStep().size();
    return data_.acceleration();
  }
  /// Phase 6: integrates q̈ over dt with the experiment's integrator and advances t.
  void integrate() {
    const double dt = experiment_.simulation.dt;
    const Eigen::VectorXd& qdd = data_.acceleration();
    if (experiment_.simulation.integrator == Integrator::SemiImplicitEuler) {
      v_ += dt * qdd;
      experiment_.robot->integrate(q_, v_, dt, q_);
    } else {
      experiment_.robot->integrate(q_, v_, dt, q_);
      v_ += dt * qdd;
    }
    ++k_;
  }

  /// One control step at the current state (phases 1 to 5); returns q̈. No allocation.
  const Eigen::VectorXd& controlStep() {
    pushforward();
    readInput();
    evaluateLeaves();
    adapt();
    return resolve();
  }

  /// Whether runExperiment would stop after the step just resolved (the duration, a second after the input
  /// source's end with stop_after_input, or settled with stop_speed); call it before integrate().
  bool runEndsHere() {
    const SimulationSettings& s = experiment_.simulation;
    const double t = time();
    if (experiment_.input && s.stop_after_input > 0.0 && experiment_.input->finished(input_workspace_.get())) {
      if (input_done_since_ < 0.0) input_done_since_ = t;
      if (t - input_done_since_ >= s.stop_after_input) return true;
    }
    if (s.stop_speed > 0.0) {
      if (v_.norm() < s.stop_speed) {
        if (below_speed_since_ < 0.0) below_speed_since_ = t;
        if (t - below_speed_since_ >= s.stop_hold && t > 0.0) return true;
      } else {
        below_speed_since_ = -1.0;
      }
    }
    return k_ >= static_cast<long long>(std::llround(s.duration / s.dt));
  }

  /// Steps and integrates until runExperiment would stop; returns the number of steps taken. No allocation.
  long long runToEnd() {
    const long long start = k_;
    for (;;) {
      controlStep();
      if (runEndsHere()) return k_ - start + 1;
      integrate();
    }
  }

  const Eigen::VectorXd& q() const { return q_; }          ///< configuration (nq)
  const Eigen::VectorXd& v() const { return v_; }          ///< velocity (nv)
  const Eigen::VectorXd& input() const { return u_; }      ///< this step's u_H (empty without an input source)
  const TreeData& data() const { return data_; }           ///< this step's tree data
  const Workspace* inputWorkspace() const { return input_workspace_.get(); }  ///< the input source's state
  /// Goal error of the last target leaf in tree order after the last step (its space's units; 0 without targets).
  double lastGoalError() const { return last_goal_error_; }
  unsigned long long faultEvents() const { return fault_events_; }  ///< leaf/map faults summed over the steps
  /// Whether the input source has nothing more to give (the simulated operator at the end of its sequence).
  bool inputFinished() const { return experiment_.input && experiment_.input->finished(input_workspace_.get()); }

 private:
  static constexpr int kMetricCapacity = 8;
  const Experiment& experiment_;
  TreeData data_;
  std::unique_ptr<Workspace> input_workspace_, adapter_workspace_;
  Eigen::VectorXd u_, weights_, q_, v_;
  std::vector<NodeId> map_nodes_, target_nodes_;
  StepMetric step_metrics_[kMetricCapacity];
  double last_goal_error_ = 0.0;
  bool recording_ = true;
  long long k_ = 0;
  double input_done_since_ = -1.0, below_speed_since_ = -1.0;
  unsigned long long fault_events_ = 0;
};

}  // namespace rmpkit::test
