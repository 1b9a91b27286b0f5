#include "support/adapter_loop.hpp"

namespace rmpkit::test {

AdapterLoop::AdapterLoop(const std::string& yaml, const std::string& file_name)
    : experiment(loadExperimentFromString(yaml, file_name, "")),
      data(experiment.tree->createData()),
      workspace(experiment.adapter->prepare(*experiment.tree)),
      q(experiment.q0),
      v(experiment.qd0),
      weights(static_cast<Eigen::Index>(experiment.tree->nodes().size())),
      u(Eigen::VectorXd::Zero(experiment.input_space ? experiment.input_space->dim() : 0)) {}

NodeId AdapterLoop::id(const std::string& path) const { return *experiment.tree->findNode(path); }

double AdapterLoop::alpha(const std::string& path) const { return data.weight(id(path)); }

Eigen::VectorXd AdapterLoop::channels() const {
  Eigen::VectorXd values(static_cast<Eigen::Index>(experiment.adapter->channelNames(workspace.get()).size()));
  experiment.adapter->channels(workspace.get(), values);
  return values;
}

bool AdapterLoop::step() {
  const RmpTree& tree = *experiment.tree;
  const double dt = experiment.simulation.dt;
  tree.pushforward(data, q, v);
  tree.evaluateLeaves(data, t);
  for (Eigen::Index i = 0; i < weights.size(); ++i) weights[i] = data.weight(static_cast<NodeId>(i));
  const bool ok = experiment.adapter->update(AdapterInput{tree, data, u, t, dt}, weights, workspace.get());
  for (Eigen::Index i = 1; i < weights.size(); ++i) data.setWeight(static_cast<NodeId>(i), weights[i]);
  tree.pullback(data);
  tree.resolve(data);
  v += dt * data.acceleration();
  experiment.robot->integrate(q, v, dt, q);
  t += dt;
  return ok;
}

bool AdapterLoop::run(double seconds) {
  for (int k = 0; k < static_cast<int>(seconds / experiment.simulation.dt); ++k)
    if (!step()) return false;
  return true;
}

}  // namespace rmpkit::test
