#include "support/plugin_test.hpp"

#include <Eigen/Eigenvalues>

namespace rmpkit::test {

std::shared_ptr<PluginRegistry> pluginRegistry() {
  static std::shared_ptr<PluginRegistry> registry = [] {
    auto r = std::make_shared<PluginRegistry>();
    r->loadDefaults();
    return r;
  }();
  return registry;
}

ParentSpace vectorSpace(int dim) { return ParentSpace{dim, dim, false, nullptr}; }

ParentSpace robotRoot(const RobotModel& robot) { return ParentSpace{robot.nq(), robot.nv(), true, &robot}; }

namespace {
const RegisteredPlugin& registered(const std::string& id) {
  const RegisteredPlugin* plugin = pluginRegistry()->find(id);
  if (plugin == nullptr) throw Error("test: plugin '" + id + "' is not registered; was it built?");
  return *plugin;
}
}  // namespace

std::shared_ptr<const LeafPolicy> leafFromYaml(const std::string& id, const std::string& params_yaml,
                                               const ParentSpace& parent, std::shared_ptr<const RobotModel> robot,
                                               const std::string& node_path) {
  const Parameters params = parseParameters(params_yaml, registered(id).schema, "params.yaml", node_path, id);
  const PluginContext context{params, parent, std::move(robot), node_path, 1};
  return pluginRegistry()->createLeaf(id, context);
}

std::shared_ptr<const TaskMap> mapFromYaml(const std::string& id, const std::string& params_yaml,
                                           const ParentSpace& parent, std::shared_ptr<const RobotModel> robot,
                                           const std::string& node_path) {
  const Parameters params = parseParameters(params_yaml, registered(id).schema, "params.yaml", node_path, id);
  const PluginContext context{params, parent, std::move(robot), node_path, 1};
  return pluginRegistry()->createTaskMap(id, context);
}

LeafEvaluation evaluateLeaf(const LeafPolicy& leaf, const Eigen::VectorXd& x, const Eigen::VectorXd& xd, double t,
                            const Kinematics* kinematics) {
  const int n = static_cast<int>(xd.size());
  LeafEvaluation result;
  result.f = Eigen::VectorXd::Zero(n);
  result.M = Eigen::MatrixXd::Zero(n, n);
  auto workspace = leaf.createWorkspace(n);
  LeafInput in{x, xd, t, kinematics};
  LeafOutput out{result.f, result.M};
  result.ok = leaf.evaluate(in, out, workspace.get());
  return result;
}

bool isSymmetricPsd(const Eigen::MatrixXd& M, double tolerance) {
  if (!M.allFinite()) return false;
  const double scale = std::max(1.0, M.norm());
  if ((M - M.transpose()).norm() > tolerance * scale) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(M, Eigen::EigenvaluesOnly);
  return solver.eigenvalues().minCoeff() >= -tolerance * scale;
}

}  // namespace rmpkit::test
