#include "rmpkit/experiments/recorder.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "rmpkit/experiments/json.hpp"
#include "rmpkit/experiments/scene.hpp"
#include "rmpkit/experiments/summary.hpp"

namespace rmpkit {
namespace {

constexpr int kMetricsPerMap = 8;
constexpr std::size_t kMetricKeys = 32;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One figure of MapReporting::stepMetrics combined over the steps; fixed-size, so that a step does not allocate.
struct MetricAccumulator {
  const char* key = nullptr;
  StepMetric::Combine combine = StepMetric::Combine::Min;
  double value = 0.0;
  long long steps = 0;
  const char* label_key = nullptr;
  const std::string* label[2] = {nullptr, nullptr};
};

void accumulate(std::vector<MetricAccumulator>& metrics, const StepMetric& m) {
  MetricAccumulator* slot = nullptr;
  for (auto& a : metrics)
    if (std::strcmp(a.key, m.key) == 0) slot = &a;
  if (slot == nullptr) {
    if (metrics.size() == metrics.capacity()) return;  // more distinct keys than reserved: left out, no allocation
    metrics.push_back(MetricAccumulator{m.key, m.combine, m.value, 0, m.label_key, {m.label[0], m.label[1]}});
    slot = &metrics.back();
  } else if (m.combine == StepMetric::Combine::Mean) {
    slot->value += m.value;
  } else if (m.combine == StepMetric::Combine::Min ? m.value < slot->value : m.value > slot->value) {
    slot->value = m.value;
    slot->label[0] = m.label[0];
    slot->label[1] = m.label[1];
  }
  ++slot->steps;
}

/// One log.csv column metric/<key>: a step figure of the task maps, combined over the maps that report it this step.
struct StepColumn {
  const char* key = nullptr;
  StepMetric::Combine combine = StepMetric::Combine::Min;
  double value = 0.0;
  int count = 0;             ///< maps that reported it this step
  bool has_witness = false;  ///< six more columns witness/<key>/a_x ... b_z: the two points of the extreme value
  Eigen::Vector3d witness[2] = {Eigen::Vector3d::Constant(kNaN), Eigen::Vector3d::Constant(kNaN)};
};

/// Keeps the figure's witness points with its value (NaN where the map gave none this step).
void takeWitness(StepColumn& column, const StepMetric& m) {
  for (int i = 0; i < 2; ++i) column.witness[i] = m.witness[i] ? *m.witness[i] : Eigen::Vector3d::Constant(kNaN);
}

/// Adds one map's figure to this step's column of its key; a new key gets a column only at the first step
/// (the header is written then) and within the reserved capacity, so that a step does not allocate.
void combineStep(std::vector<StepColumn>& columns, const StepMetric& m, bool first_step) {
  StepColumn* slot = nullptr;
  for (auto& c : columns)
    if (std::strcmp(c.key, m.key) == 0) slot = &c;
  if (slot == nullptr) {
    if (!first_step || columns.size() == columns.capacity()) return;
    columns.push_back(StepColumn{m.key, m.combine, 0.0, 0, m.has_witness && m.combine != StepMetric::Combine::Mean});
    slot = &columns.back();
  }
  if (slot->count == 0) {
    slot->value = m.value;
    takeWitness(*slot, m);
  } else if (slot->combine == StepMetric::Combine::Mean) {
    slot->value += m.value;
  } else if (slot->combine == StepMetric::Combine::Min ? m.value < slot->value : m.value > slot->value) {
    slot->value = m.value;
    takeWitness(*slot, m);
  }
  ++slot->count;
}

/// This step's value of a metric/ column: NaN if no map reported it.
double stepValue(const StepColumn& column) {
  if (column.count == 0) return std::numeric_limits<double>::quiet_NaN();
  return column.combine == StepMetric::Combine::Mean ? column.value / column.count : column.value;
}

}  // namespace

struct Recorder::State {
  std::vector<NodeId> target_nodes;        // leaves with a goal, in tree order
  std::vector<double> within_since;        // per target: start of the current streak within tolerance (−1: none)
  std::vector<double> target_errors;       // this step's goal errors, for log.csv
  std::vector<NodeId> map_nodes;           // task maps that report figures
  std::vector<MetricAccumulator> metrics;  // combined over the run
  std::vector<StepColumn> step_columns;    // this step's metric/ columns, keys from the first step
  StepMetric step_metrics[kMetricsPerMap];
  std::ofstream log;
};

Recorder::Recorder(const Configuration& configuration, const std::string& out_dir)
    : configuration_(configuration), out_dir_(out_dir), state_(std::make_unique<State>()) {
  const RmpTree& tree = *configuration.tree;
  State& s = *state_;
  for (std::size_t i = 1; i < tree.nodes().size(); ++i) {
    const TreeNode& node = tree.nodes()[i];
    if (node.kind == TreeNode::Kind::Leaf && node.goal) {
      s.target_nodes.push_back(static_cast<NodeId>(i));
      result_.targets.push_back(TargetResult{node.path, 0.0, node.goal->reachTolerance(), std::nullopt, {}});
    }
    if (node.kind == TreeNode::Kind::TaskMap && node.reporting) s.map_nodes.push_back(static_cast<NodeId>(i));
  }
  s.within_since.assign(s.target_nodes.size(), -1.0);
  s.target_errors.assign(s.target_nodes.size(), 0.0);
  s.metrics.reserve(kMetricKeys);
  s.step_columns.reserve(kMetricKeys);
  result_.stop_reason = "duration";
  if (out_dir_.empty()) return;
  std::filesystem::create_directories(out_dir_);
  // An earlier run's files in the same folder would be read with this run's (a log without outputs.log, say).
  for (const char* earlier : {"log.csv", "scene.json", "summary.json"}) {
    const std::filesystem::path file = std::filesystem::path(out_dir_) / earlier;
    std::error_code error;  // remove() of a file that is not there is false without an error
    if (!std::filesystem::remove(file, error) && error)
      throw Error(file.string() + ": error: cannot remove this file of an earlier run: " + error.message());
  }
  if (!configuration.outputs.log) return;
  s.log.open(out_dir_ + "/log.csv");
  if (!s.log) throw Error(out_dir_ + "/log.csv: error: cannot write the log");
  s.log.precision(10);
  // What `rmpkit view` draws the run with (the robot, the world, the goals): written once, beside the log.
  std::ofstream scene(out_dir_ + "/scene.json");
  scene << sceneJson(configuration) << "\n";
  if (!scene) throw Error(out_dir_ + "/scene.json: error: cannot write the scene");
}

Recorder::~Recorder() = default;

// Out of line: the capability's type information lives in librmpkit_experiments (see rmp.cpp).
RunReporting::~RunReporting() = default;

namespace {

/// The header of log.csv, written at the first logged step (k = 0) once the maps' step figures are known.
void writeHeader(std::ostream& log, const Configuration& c, Controller& controller, const RunResult& result,
                 const std::vector<StepColumn>& step_columns) {
  const RmpTree& tree = *c.tree;
  const std::size_t node_count = tree.nodes().size();
  log << "t";
  for (const auto& name : configurationNames(c)) log << ",q/" << name;
  for (const auto& name : velocityNames(c)) log << ",qd/" << name;
  for (Eigen::Index i = 0; i < controller.input().size(); ++i) log << ",u/" << i;
  for (std::size_t i = 1; i < node_count; ++i) log << ",weight" << tree.nodes()[i].path;
  for (std::size_t i = 1; i < node_count; ++i)
    if (tree.nodes()[i].kind == TreeNode::Kind::Leaf) log << ",status" << tree.nodes()[i].path;
  for (const auto& name : controller.adapterChannelNames()) log << "," << name;
  for (const auto& name : controller.inputChannelNames()) log << "," << name;
  log << ",condition";
  for (const TargetResult& target : result.targets) log << ",error" << target.path;
  if (c.input_space)
    for (const auto& label : c.input_space->labels) log << ",x" << label;
  for (const StepColumn& column : step_columns) {
    log << ",metric/" << column.key;
    if (column.has_witness)
      for (const char* point : {"a", "b"})
        for (const char* axis : {"x", "y", "z"}) log << ",witness/" << column.key << "/" << point << "_" << axis;
  }
  log << "\n";
}

/// One row of log.csv after a step.
void writeRow(std::ostream& log, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Configuration& c,
              Controller& controller, const std::vector<double>& target_errors,
              const std::vector<StepColumn>& step_columns) {
  const RmpTree& tree = *c.tree;
  const TreeData& data = controller.data();
  const std::size_t node_count = tree.nodes().size();
  log << t;
  for (Eigen::Index i = 0; i < q.size(); ++i) log << "," << q[i];
  for (Eigen::Index i = 0; i < v.size(); ++i) log << "," << v[i];
  for (Eigen::Index i = 0; i < controller.input().size(); ++i) log << "," << controller.input()[i];
  for (std::size_t i = 1; i < node_count; ++i) log << "," << data.weight(static_cast<NodeId>(i));
  for (std::size_t i = 1; i < node_count; ++i)
    if (tree.nodes()[i].kind == TreeNode::Kind::Leaf) log << "," << nodeStatusName(data.status(static_cast<NodeId>(i)));
  const Eigen::VectorXd& adapter_values = controller.adapterChannels();
  const Eigen::VectorXd& input_values = controller.inputChannels();
  for (Eigen::Index i = 0; i < adapter_values.size(); ++i) log << "," << adapter_values[i];
  for (Eigen::Index i = 0; i < input_values.size(); ++i) log << "," << input_values[i];
  log << "," << data.resolveReport().condition_number;
  for (double error : target_errors) log << "," << error;
  if (c.input_space)
    for (const auto& coordinate : c.input_space->coordinates) log << "," << data.x(coordinate.node)[coordinate.index];
  for (const StepColumn& column : step_columns) {
    log << "," << stepValue(column);
    if (!column.has_witness) continue;
    const bool reported = column.count > 0;
    for (const Eigen::Vector3d& point : column.witness)
      for (int i = 0; i < 3; ++i) log << "," << (reported ? point[i] : kNaN);
  }
  log << "\n";
}

}  // namespace

void Recorder::record(long long k, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                      Controller& controller) {
  State& s = *state_;
  const RmpTree& tree = *configuration_.tree;
  const TreeData& data = controller.data();
  for (StepColumn& column : s.step_columns) column.count = 0;
  for (NodeId id : s.map_nodes) {
    if (data.status(id) != NodeStatus::Active && data.status(id) != NodeStatus::NoContribution) continue;
    const int n = tree.node(id).reporting->stepMetrics(data.workspace(id), s.step_metrics, kMetricsPerMap);
    for (int m = 0; m < n; ++m) {
      if (s.step_metrics[m].key == nullptr) continue;
      accumulate(s.metrics, s.step_metrics[m]);
      combineStep(s.step_columns, s.step_metrics[m], k == 0);
    }
  }
  for (std::size_t j = 0; j < s.target_nodes.size(); ++j) {
    const TreeNode& node = tree.node(s.target_nodes[j]);
    const LeafInput in{data.x(node.parent), data.xd(node.parent), t, data.kinematics()};
    const double error = node.goal->goalError(in);
    result_.targets[j].final_error = error;
    s.target_errors[j] = error;
    if (error <= result_.targets[j].tolerance) {
      if (s.within_since[j] < 0.0) s.within_since[j] = t;
    } else {
      s.within_since[j] = -1.0;
    }
  }
  result_.fault_events += data.faultsThisStep().size();
  if (data.resolveReport().used_pseudo_inverse) ++result_.pseudo_inverse_steps;
  result_.max_condition_number = std::max(result_.max_condition_number, data.resolveReport().condition_number);
  if (!s.log.is_open() || k % configuration_.outputs.log_every != 0) return;
  if (k == 0) writeHeader(s.log, configuration_, controller, result_, s.step_columns);
  writeRow(s.log, t, q, v, configuration_, controller, s.target_errors, s.step_columns);
}

void Recorder::finish(const Controller& controller, RunResult& result) {
  State& s = *state_;
  const RmpTree& tree = *configuration_.tree;
  const TreeData& data = controller.data();
  result.fault_events = result_.fault_events;
  result.pseudo_inverse_steps = result_.pseudo_inverse_steps;
  result.max_condition_number = result_.max_condition_number;
  result.targets = result_.targets;
  for (const MetricAccumulator& a : s.metrics) {
    RunMetric metric{a.key, a.value, a.steps, a.label_key ? a.label_key : "", {}};
    if (a.combine == StepMetric::Combine::Mean && a.steps > 0) metric.value /= static_cast<double>(a.steps);
    if (a.label_key)
      for (const std::string* name : a.label)
        if (name) metric.label.push_back(*name);
    result.metrics.push_back(std::move(metric));
  }
  for (std::size_t j = 0; j < s.target_nodes.size(); ++j) {
    if (s.within_since[j] >= 0.0) result.targets[j].reach_time_s = s.within_since[j];
    // The goal in the parent's coordinates, x + d at the last pushforward (for plots).
    const TreeNode& node = tree.node(s.target_nodes[j]);
    const Eigen::VectorXd& x = data.x(node.parent);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(x.size());
    if (node.goal->goalDisplacement(LeafInput{x, data.xd(node.parent), result.t_end, data.kinematics()}, d)) {
      d += x;
      result.targets[j].goal.assign(d.data(), d.data() + d.size());
    }
  }
  if (const auto* reporting = dynamic_cast<const RunReporting*>(controller.inputSource().get())) {
    result.input_report = reporting->report(controller.inputWorkspace());
    result.input_results = reporting->resultTable(controller.inputWorkspace());
  }
  for (std::size_t i = 1; i < tree.nodes().size(); ++i) {
    const auto id = static_cast<NodeId>(i);
    if (data.faultCount(id) == 0) continue;
    const NodeStatus last = data.lastFault(id);
    result.fault_notes.push_back(tree.nodes()[i].path + " (" + tree.nodes()[i].type + "): " +
                                 std::to_string(data.faultCount(id)) + (data.faultCount(id) == 1 ? " fault" : " faults") +
                                 ", the last one " +
                                 (last == NodeStatus::Threw ? "threw " + quotedExcerpt(data.lastFaultText(id))
                                                            : std::string(nodeStatusName(last))));
  }
  if (s.log.is_open()) s.log.flush();
  if (!out_dir_.empty()) writeSummary(out_dir_ + "/summary.json", configuration_, result, controller);
}

}  // namespace rmpkit
