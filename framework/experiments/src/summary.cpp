#include "rmpkit/experiments/summary.hpp"

#include <fstream>

#include "rmpkit/experiments/json.hpp"

namespace rmpkit {
namespace {

/// The URDF limits of every one-coordinate joint, for plots (null where unbounded).
void writeJointLimits(JsonWriter& json, const RobotModel& robot) {
  json.key("joint_limits").beginObject();
  for (const auto& joint : robot.joints()) {
    if (joint.nq != 1) continue;
    json.key(joint.name).beginObject();
    json.key("type").value(joint.type == JointType::Prismatic    ? "prismatic"
                           : joint.type == JointType::Continuous ? "continuous"
                                                                 : "revolute");
    json.key("lower").value(joint.limits.lower);
    json.key("upper").value(joint.limits.upper);
    json.key("velocity").value(joint.limits.velocity);
    json.endObject();
  }
  json.endObject();
}

std::vector<double> values(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

/// Faults per node (the nodes that had any), then the joint-limit counts.
void writeFaults(JsonWriter& json, const RunResult& result, const RmpTree& tree, const TreeData& data) {
  json.key("nan_events").value(result.fault_events);
  json.key("faults_by_node").beginObject();
  for (std::size_t i = 1; i < tree.nodes().size(); ++i)
    if (data.faultCount(static_cast<NodeId>(i)) > 0)
      json.key(tree.nodes()[i].path).value(static_cast<unsigned long long>(data.faultCount(static_cast<NodeId>(i))));
  json.endObject();
  // What each of them did at its last fault: its status, and what its plugin threw if it threw.
  json.key("last_fault_by_node").beginObject();
  for (std::size_t i = 1; i < tree.nodes().size(); ++i) {
    const auto id = static_cast<NodeId>(i);
    if (data.faultCount(id) == 0) continue;
    json.key(tree.nodes()[i].path).beginObject().key("status").value(nodeStatusName(data.lastFault(id)));
    json.key("type").value(tree.nodes()[i].type);
    if (data.lastFault(id) == NodeStatus::Threw) json.key("threw").value(std::string(data.lastFaultText(id)));
    json.endObject();
  }
  json.endObject();
  json.key("joint_limit_violations").value(result.joint_limit_violations);
  json.key("max_joint_limit_violation").value(result.max_limit_violation);
}

/// Every target's final error, tolerance, reach time and goal; then the task maps' figures.
void writeTargetsAndMetrics(JsonWriter& json, const RunResult& result) {
  json.key("targets").beginObject();
  for (const TargetResult& target : result.targets) {
    json.key(target.path).beginObject();
    json.key("final_error").value(target.final_error);
    json.key("tolerance").value(target.tolerance);
    json.key("reach_time_s");
    if (target.reach_time_s)
      json.value(*target.reach_time_s);
    else
      json.null();
    json.key("goal").value(target.goal);
    json.endObject();
  }
  json.endObject();
  for (const RunMetric& metric : result.metrics) {
    json.key(metric.key).value(metric.value);
    if (!metric.label_key.empty()) json.key(metric.label_key).value(metric.label);
  }
}

/// Every node but the root: its plugin, kind, dimension, mission flag, final weight, group, coordinate names.
void writeNodes(JsonWriter& json, const RmpTree& tree, const TreeData& data) {
  json.key("nodes").beginObject();
  for (std::size_t i = 1; i < tree.nodes().size(); ++i) {
    const TreeNode& node = tree.nodes()[i];
    json.key(node.path).beginObject();
    json.key("type").value(node.type);
    json.key("kind").value(node.kind == TreeNode::Kind::Leaf ? "leaf" : "task_map");
    json.key("dim").value(node.dim);
    json.key("mission").value(node.initial.mission);
    json.key("final_weight").value(data.weight(static_cast<NodeId>(i)));
    if (!node.initial.group.empty()) json.key("group").value(node.initial.group);
    // The names of a task map's coordinates, if it names them (a surface chart: arc, height), for plots.
    if (node.reporting) {
      const std::vector<std::string> names = node.reporting->coordinateNames();
      if (static_cast<int>(names.size()) == node.dim) json.key("coordinates").value(names);
    }
    json.endObject();
  }
  json.endObject();
}

}  // namespace

void writeSummary(const std::string& path, const Configuration& c, const RunResult& result,
                  const Controller& controller) {
  JsonWriter json;
  json.beginObject();
  json.key("config").value(c.config_file);
  json.key("seed").value(c.seed);
  json.key("status").value(result.ok ? "ok" : "failed");
  json.key("stop_reason").value(result.stop_reason);
  json.key("steps").value(result.steps);
  json.key("dt").value(c.simulation.dt);
  json.key("t_end").value(result.t_end);
  json.key("wall_time_s").value(result.wall_time_s);
  json.key("robot").value(c.robot ? c.robot->name() : std::string("vector_space"));
  json.key("configuration_names").value(configurationNames(c));
  if (c.robot) writeJointLimits(json, *c.robot);
  if (c.input_space) json.key("input_space").value(c.input_space->labels);
  json.key("final_q").value(values(result.final_q));
  json.key("final_qd").value(values(result.final_qd));
  writeFaults(json, result, *c.tree, controller.data());
  writeTargetsAndMetrics(json, result);
  if (c.input) {
    json.key("input").beginObject();
    json.key("type").value(c.input_id);
    if (const auto* reporting = dynamic_cast<const RunReporting*>(c.input.get()))
      reporting->summarize(controller.inputWorkspace(), json);
    json.endObject();
  }
  json.key("pseudo_inverse_steps").value(result.pseudo_inverse_steps);
  json.key("max_condition_number").value(result.max_condition_number);
  writeNodes(json, *c.tree, controller.data());
  json.endObject();
  std::ofstream file(path);
  file << json.text() << "\n";
  if (!file) throw Error(path + ": error: cannot write the summary");
}

}  // namespace rmpkit
