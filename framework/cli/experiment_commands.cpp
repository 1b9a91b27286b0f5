// `rmpkit check`, `describe`, `run` and `plugins`.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <unistd.h>

#include "cli.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/controller.hpp"
#include "rmpkit/experiments/json.hpp"
#include "rmpkit/experiments/simulation.hpp"

namespace rmpkit::cli {
namespace {

/// Options shared by the commands that read configurations.
struct ConfigArguments {
  std::vector<std::string> files;
  LoadOptions load;
  std::string out_dir;
  bool quiet = false;
  bool json = false;
};

ConfigArguments parseArguments(const std::vector<std::string>& args, const std::string& usage, bool allow_out,
                               bool allow_run_flags) {
  ConfigArguments parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value\n" + usage);
      return args[++i];
    };
    if (arg == "--set") {
      parsed.load.overrides.push_back(value());
    } else if (arg.rfind("--set=", 0) == 0) {
      parsed.load.overrides.push_back(arg.substr(6));
    } else if (arg == "--package-path") {
      parsed.load.package_paths.push_back(existingFolder(arg, value()));
    } else if (arg == "--seed" && allow_run_flags) {
      parsed.load.seed = parseWholeNumber("--seed", value(), 0, kMaxSeed);
    } else if (arg == "--out" && allow_out) {
      parsed.out_dir = value();
    } else if (arg == "--quiet" && allow_run_flags) {
      parsed.quiet = true;
    } else if (arg == "--help" || arg == "-h") {
      std::cout << usage;
      std::exit(kExitOk);
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'\n" + usage);
    } else {
      parsed.files.push_back(arg);
    }
  }
  if (parsed.files.empty()) throw UsageError("missing configuration file\n" + usage);
  return parsed;
}

void printDiagnostics(const ConfigError& error) {
  // A wrong file can hold thousands of problems: the first ones are the ones to read.
  constexpr std::size_t kShown = 100;
  const std::size_t n = error.diagnostics().size();
  for (std::size_t i = 0; i < std::min(n, kShown); ++i) std::cerr << error.diagnostics()[i].format() << "\n";
  if (n > kShown) std::cerr << "... and " << n - kShown << " more, not shown\n";
  std::cerr << n << (n == 1 ? " error" : " errors") << "\n";
}

/// The robot's load warnings (a <limit> without bounds, ...) on stderr, one "file:line:col: warning: ..." a line.
void printRobotWarnings(const Configuration& configuration) {
  if (!configuration.robot) return;
  for (const auto& warning : configuration.robot->warnings()) std::cerr << warning << "\n";
}

/// The one configuration of a describe or run command, or nothing after printing its errors.
std::optional<Configuration> loadOrReport(const ConfigArguments& parsed) {
  try {
    Configuration configuration = loadConfiguration(parsed.files[0], parsed.load);
    warnSkippedPlugins(*configuration.registry);
    printRobotWarnings(configuration);
    return configuration;
  } catch (const ConfigError& error) {
    printDiagnostics(error);
    return std::nullopt;
  }
}

std::string numberText(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace

void warnSkippedPlugins(const PluginRegistry& registry) {
  static std::set<std::string> warned;
  for (const auto& problem : registry.loadProblems())
    if (warned.insert(problem).second)
      std::cerr << "rmpkit: warning: skipped a plugin library that does not load (its plugins are not available): "
                << problem << "\n";
}

int runCheckCommand(const std::vector<std::string>& args) {
  const std::string usage = "usage: rmpkit check FILE... [--set PATH=VALUE]... [--package-path DIR]...\n";
  const ConfigArguments parsed = parseArguments(args, usage, false, false);
  bool all_ok = true;
  for (const auto& file : parsed.files) {
    try {
      const Configuration configuration = loadConfiguration(file, parsed.load);
      warnSkippedPlugins(*configuration.registry);
      printRobotWarnings(configuration);
      std::cout << (parsed.files.size() > 1 ? file + ": ok" : std::string("ok")) << "\n";
    } catch (const ConfigError& error) {
      printDiagnostics(error);
      all_ok = false;
    }
  }
  return all_ok ? kExitOk : kExitBadInput;
}

int runDescribeCommand(const std::vector<std::string>& args) {
  const std::string usage = "usage: rmpkit describe FILE [--set PATH=VALUE]... [--package-path DIR]...\n";
  const ConfigArguments parsed = parseArguments(args, usage, false, false);
  if (parsed.files.size() != 1) throw UsageError("describe takes one configuration file\n" + usage);
  std::optional<Configuration> loaded = loadOrReport(parsed);
  if (!loaded) return kExitBadInput;
  Configuration& experiment = *loaded;
  std::cout << "experiment " << experiment.config_file << " (seed " << experiment.seed << ")\n";
  if (const RobotModel* robot = experiment.robot.get())
    std::cout << "robot '" << robot->name() << "' from " << robot->sourceFile() << ": nq " << robot->nq() << ", nv "
              << robot->nv() << "\n";
  else
    std::cout << "no robot: a vector space of dimension " << experiment.tree->nodes()[0].dim << "\n";
  std::cout << "tree (" << experiment.tree->nodes().size() << " nodes):\n";
  for (const auto& node : experiment.tree->nodes()) {
    int depth = 0;
    for (NodeId p = node.parent; p >= 0; p = experiment.tree->node(p).parent) ++depth;
    std::cout << std::string(2 + 2 * depth, ' ') << node.path;
    if (node.kind == TreeNode::Kind::Root) {
      std::cout << "  root, configuration space of dimension " << node.dim << "\n";
      continue;
    }
    std::cout << "  " << node.type << "  " << (node.kind == TreeNode::Kind::Leaf ? "leaf policy" : "task map")
              << ", dim " << node.dim << ", weight " << numberText(node.initial.weight)
              << (node.initial.enabled ? "" : ", disabled") << (node.initial.mission ? ", mission" : "")
              << (node.initial.group.empty() ? "" : ", group " + node.initial.group) << "\n";
    if (node.reporting)
      for (const auto& line : node.reporting->describe()) std::cout << std::string(4 + 2 * depth, ' ') << line << "\n";
  }
  std::cout << "mission policies: " << experiment.mission_nodes.size();
  for (NodeId id : experiment.mission_nodes) std::cout << " " << experiment.tree->node(id).path;
  if (experiment.input_space) {
    std::cout << "\ninput space H (" << experiment.input_space->dim() << "):";
    for (int k = 0; k < experiment.input_space->dim(); ++k)
      std::cout << " " << experiment.input_space->labels[static_cast<std::size_t>(k)] << " (K "
                << numberText(experiment.input_space->scale[k]) << ")";
  }
  std::cout << "\nadapter: " << (experiment.adapter ? experiment.adapter_id : "none")
            << "\ninput: " << (experiment.input ? experiment.input_id : "none") << "\n";
  const auto& s = experiment.simulation;
  const auto& options = experiment.tree->options();
  std::cout << "simulation: " << numberText(s.duration) << " s at dt " << numberText(s.dt) << " s ("
            << std::llround(s.duration / s.dt) << " steps), "
            << (s.integrator == Integrator::SemiImplicitEuler ? "semi_implicit_euler" : "explicit_euler")
            << ", curvature terms " << (options.curvature_terms ? "on" : "off") << ", regularization "
            << numberText(options.regularization) << "\n";
  std::cout << "world: " << experiment.world.obstacles.size() << " obstacles\n";
  std::cout << "plugins from " << experiment.registry->libraries().size() << " libraries\n";
  return kExitOk;
}

int runRunCommand(const std::vector<std::string>& args) {
  const std::string usage =
      "usage: rmpkit run FILE [--out DIR] [--set PATH=VALUE]... [--seed N] [--quiet] [--package-path DIR]...\n";
  const ConfigArguments parsed = parseArguments(args, usage, true, true);
  if (parsed.files.size() != 1) throw UsageError("run takes one configuration file\n" + usage);
  std::optional<Configuration> loaded = loadOrReport(parsed);
  if (!loaded) return kExitBadInput;
  Configuration& experiment = *loaded;
  RunOptions options;
  options.out_dir = parsed.out_dir.empty()
                        ? "out/" + std::filesystem::path(parsed.files[0]).stem().string()
                        : parsed.out_dir;
  prepareOutputDirectory("--out", options.out_dir);
  const bool terminal = isatty(STDERR_FILENO) != 0;
  if (!parsed.quiet && terminal) {
    options.progress = [&](double fraction, double t) {
      const int width = 40;
      const int filled = static_cast<int>(std::lround(fraction * width));
      std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] "
                << std::lround(fraction * 100) << "%  t = " << numberText(std::round(t * 1000) / 1000) << " s   "
                << std::flush;
    };
  }
  const RunResult result = runExperiment(experiment, options);
  if (options.progress) std::cerr << "\n";
  if (!parsed.quiet) {
    std::cout << (result.ok ? "done" : "FAILED") << ": " << result.steps << " steps to t = " << numberText(result.t_end)
              << " s (" << result.stop_reason << ") in " << numberText(result.wall_time_s) << " s wall, "
              << result.fault_events << " faults, " << result.joint_limit_violations << " joint-limit violations\n"
              << "wrote " << options.out_dir << "/summary.json"
              << (experiment.outputs.log ? " and " + options.out_dir + "/log.csv" : "") << "\n";
    if (!result.input_report.empty()) std::cout << result.input_report;
  }
  // A run that went on without a node still says which node and why (summary.json: faults_by_node).
  for (const auto& note : result.fault_notes) std::cerr << "rmpkit run: warning: " << note << "\n";
  if (!result.ok) {
    std::cerr << "rmpkit run: error: the run failed (" << result.stop_reason << ") at t = " << numberText(result.t_end)
              << " s; " << options.out_dir << " holds what it had\n";
    return kExitInternal;
  }
  return kExitOk;
}

namespace {

constexpr const char* kStepUsage =
    "usage: rmpkit step FILE [--q v1,...] [--qd v1,...] [--t T] [--u v1,...] [--set PATH=VALUE]... [--seed N] [--json]\n"
    "       [--package-path DIR]...\n"
    "  one control step of the configuration's controller at (q, qd, t): prints qdd (17 significant digits);\n"
    "  defaults: robot.q0, robot.qd0, t = 0, u_H from the input source; --json adds every leaf's status and\n"
    "  weight, u_H and the resolve report\n";

/// The options of `rmpkit step`: the state, the input and the configuration's own arguments.
struct StepArguments {
  std::optional<std::string> q, qd, t, u;
  bool json = false;
  std::vector<std::string> rest;  ///< FILE, --set, --seed: parsed as for check
};

StepArguments parseStepArguments(const std::vector<std::string>& args) {
  StepArguments parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value\n" + kStepUsage);
      return args[++i];
    };
    if (arg == "--q") parsed.q = value();
    else if (arg == "--qd") parsed.qd = value();
    else if (arg == "--t") parsed.t = value();
    else if (arg == "--u") parsed.u = value();
    else if (arg == "--json") parsed.json = true;
    else if (arg == "--set" || arg == "--seed") parsed.rest.insert(parsed.rest.end(), {arg, value()});
    else parsed.rest.push_back(arg);
  }
  return parsed;
}

/// A list of numbers of one state argument, checked against the size it must have (names what the entries are).
Eigen::VectorXd stateArgument(const std::string& option, const std::string& text, long size, const std::string& what,
                              const std::vector<std::string>& names) {
  const std::vector<double> values = parseNumberList(option, text);
  if (static_cast<long>(values.size()) != size) {
    std::string order;
    for (const auto& name : names) order += (order.empty() ? "" : ", ") + name;
    throw UsageError(option + " has " + std::to_string(values.size()) + " values, expected " + what + " = " +
                     std::to_string(size) + (order.empty() ? "" : " (" + order + ")"));
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), size);
}

/// Refuses a floating joint whose quaternion in q is not of unit norm.
void checkQuaternions(const RobotModel& robot, const Eigen::VectorXd& q) {
  for (const auto& joint : robot.joints()) {
    if (joint.type != JointType::Floating) continue;
    const double norm = q.segment<4>(joint.q_index + 3).norm();
    if (std::abs(norm - 1.0) > 1e-6)
      throw UsageError("--q: the quaternion of floating joint '" + joint.name + "' has norm " + numberText(norm) +
                       ", expected 1 (order qw qx qy qz)");
  }
}

/// The time of --t: a finite number >= 0 (s).
double stepTime(const std::optional<std::string>& text) {
  if (!text) return 0.0;
  const std::vector<double> values = parseNumberList("--t", *text);
  if (values.size() != 1 || values[0] < 0.0)
    throw UsageError("--t: expected one time >= 0 s, got '" + *text + "'");
  return values[0];
}

/// Numbers with 17 significant digits (they read back as the same doubles): "[a, b, c]".
std::string exactList(const Eigen::VectorXd& values) {
  std::string text = "[";
  char buffer[32];
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%.17g", values[i]);
    text += (i ? ", " : "") + std::string(buffer);
  }
  return text + "]";
}

std::vector<double> asList(const Eigen::VectorXd& values) { return {values.data(), values.data() + values.size()}; }

/// The step as JSON: the state, u_H and where it came from, q̈, every leaf's status and weight, the resolve report.
std::string stepJson(const Configuration& c, const Controller& controller, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& v, double t, const std::string& u_source) {
  const TreeData& data = controller.data();
  JsonWriter out;
  out.beginObject().key("config").value(c.config_file).key("seed").value(c.seed).key("t").value(t);
  out.key("q").value(asList(q)).key("qd").value(asList(v)).key("u").value(asList(controller.input()));
  out.key("u_source").value(u_source).key("qdd").value(asList(controller.acceleration()));
  out.key("leaves").beginArray();
  const auto& nodes = controller.tree().nodes();
  for (NodeId id = 0; id < static_cast<NodeId>(nodes.size()); ++id) {
    const TreeNode& node = nodes[static_cast<std::size_t>(id)];
    if (node.kind != TreeNode::Kind::Leaf) continue;
    out.beginObject().key("path").value(node.path).key("type").value(node.type);
    out.key("status").value(nodeStatusName(data.status(id))).key("weight").value(data.weight(id)).endObject();
  }
  const ResolveReport& report = data.resolveReport();
  out.endArray().key("resolve").beginObject().key("condition_number").value(report.condition_number);
  out.key("used_pseudo_inverse").value(report.used_pseudo_inverse).key("result_finite").value(report.result_finite);
  const ControllerFaults& faults = controller.faults();
  out.endObject().key("faults").beginObject().key("input_failed").value(faults.input_failed);
  out.key("adapter_failed").value(faults.adapter_failed).endObject().endObject();
  return out.text();
}

}  // namespace

int runStepCommand(const std::vector<std::string>& args) {
  const StepArguments step = parseStepArguments(args);
  const ConfigArguments parsed = parseArguments(step.rest, kStepUsage, false, true);
  if (parsed.files.size() != 1) throw UsageError("step takes one configuration file\n" + std::string(kStepUsage));
  if (parsed.quiet) throw UsageError("unknown option '--quiet'\n" + std::string(kStepUsage));
  const double t = stepTime(step.t);  // argument errors before the configuration is loaded
  std::optional<Configuration> loaded = loadOrReport(parsed);
  if (!loaded) return kExitBadInput;
  const Configuration& c = *loaded;
  // A vector-space root (space: in the file) has no robot: its coordinates are y, its velocities ẏ.
  const RobotModel* robot = c.robot.get();
  const Eigen::VectorXd q = step.q ? stateArgument("--q", *step.q, c.q0.size(), robot ? "nq" : "the space's dim",
                                                   robot ? robot->configurationNames() : std::vector<std::string>{})
                                   : c.q0;
  const Eigen::VectorXd v = step.qd ? stateArgument("--qd", *step.qd, c.qd0.size(), robot ? "nv" : "the space's dim",
                                                    robot ? robot->velocityNames() : std::vector<std::string>{})
                                    : c.qd0;
  if (step.q && robot) checkQuaternions(*robot, q);
  Controller controller(c);
  std::string u_source = controller.inputSource() ? c.input_id : controller.inputDim() > 0 ? "zero" : "none";
  if (step.u) {
    if (controller.inputDim() == 0)
      throw UsageError("--u: this configuration reads no operator input (no input source, input_space or adapter "
                       "that reads u_H)");
    controller.setInput(stateArgument("--u", *step.u, controller.inputDim(), "dim u_H", {}));
    u_source = "--u";
  }
  const Eigen::VectorXd& qdd = controller.step(q, v, t);
  const TreeData& data = controller.data();
  for (NodeId id : data.faultsThisStep()) {
    const TreeNode& node = controller.tree().node(id);
    std::cerr << "rmpkit step: warning: " << node.path << " (" << node.type << ") was left out of the step: "
              << (data.status(id) == NodeStatus::Threw ? "it threw " + quotedExcerpt(data.lastFaultText(id))
                                                      : std::string(nodeStatusName(data.status(id))))
              << "\n";
  }
  if (step.json) std::cout << stepJson(c, controller, q, v, t, u_source) << "\n";
  else std::cout << "qdd: " << exactList(qdd) << "\n";
  return kExitOk;
}

namespace {

/// File name of a plugin's documentation page: "rmp/damping" -> "rmp_damping.md".
std::string pageName(const std::string& id) {
  std::string name = id;
  for (char& c : name)
    if (c == '/') c = '_';
  return name + ".md";
}

/// One markdown page per plugin, generated from its schema, plus an index.
void writeMarkdown(const PluginRegistry& registry, const std::string& directory) {
  std::filesystem::create_directories(directory);
  std::string index = "# Plugin reference\n\nGenerated from the plugins' schemas by `rmpkit plugins --markdown "
                      "docs/plugins`; do not edit by hand.\n\n| id | kind | description |\n|---|---|---|\n";
  for (const auto& id : registry.ids()) {
    const RegisteredPlugin& plugin = *registry.find(id);
    index += "| [`" + id + "`](" + pageName(id) + ") | " + pluginKindName(plugin.entry->kind) + " | " +
             plugin.entry->description + " |\n";
    std::string page = "# `" + id + "`\n\n" + std::string(pluginKindName(plugin.entry->kind)) + ": " +
                       plugin.entry->description + "\n\nLibrary: `" +
                       std::filesystem::path(plugin.library_path).filename().string() + "`\n\n";
    if (plugin.schema.specs().empty()) {
      page += "No parameters.\n";
    } else {
      page += "| parameter | expected | unit | default | description |\n|---|---|---|---|---|\n";
      for (const auto& spec : plugin.schema.specs())
        page += "| `" + spec.name() + "` | " + spec.expected() + " | " + spec.unit() + " | " +
                (spec.isRequired() ? std::string("required")
                                   : (spec.defaultValue() ? "`" + ParamSpec::format(*spec.defaultValue()) + "`" : "")) +
                " | " + spec.description() + " |\n";
    }
    std::ofstream(directory + "/" + pageName(id)) << page;
  }
  std::ofstream(directory + "/README.md") << index;
}

}  // namespace

int runPluginsCommand(const std::vector<std::string>& args) {
  const std::string usage = "usage: rmpkit plugins [--json | --markdown DIR] [--plugin-dir DIR]...\n";
  bool json = false;
  std::string markdown_dir;
  PluginRegistry registry;
  std::vector<std::string> extra;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") json = true;
    else if (args[i] == "--markdown" && i + 1 < args.size()) markdown_dir = args[++i];
    else if (args[i] == "--plugin-dir" && i + 1 < args.size()) extra.push_back(args[++i]);
    else if (args[i] == "--help" || args[i] == "-h") {
      std::cout << usage;
      return kExitOk;
    } else throw UsageError("unknown argument '" + args[i] + "'\n" + usage);
  }
  if (json && !markdown_dir.empty()) throw UsageError("--json and --markdown exclude each other; give one\n" + usage);
  registry.loadDefaults();
  std::vector<std::string> problems = registry.loadProblems();
  for (const auto& directory : extra) {
    try {
      std::error_code error;
      if (std::filesystem::is_directory(directory, error)) registry.loadDirectory(directory);
      else registry.loadLibrary(directory);
    } catch (const PluginLoadError& error) {
      problems.insert(problems.end(), error.problems().begin(), error.problems().end());
    }
  }
  for (const auto& problem : problems) std::cerr << problem << "\n";
  if (!markdown_dir.empty()) {
    prepareOutputDirectory("--markdown", markdown_dir);
    writeMarkdown(registry, markdown_dir);
    std::cout << "wrote " << registry.ids().size() + 1 << " pages to " << markdown_dir << "\n";
  } else if (json) {
    JsonWriter out;
    out.beginObject().key("plugins").beginArray();
    for (const auto& id : registry.ids()) {
      const RegisteredPlugin& plugin = *registry.find(id);
      out.beginObject().key("id").value(id).key("kind").value(pluginKindName(plugin.entry->kind));
      out.key("description").value(plugin.entry->description).key("library").value(plugin.library_path);
      out.key("parameters").beginArray();
      for (const auto& spec : plugin.schema.specs()) {
        out.beginObject().key("name").value(spec.name()).key("type").value(paramTypeName(spec.type()));
        out.key("required").value(spec.isRequired());
        if (spec.defaultValue()) out.key("default").value(ParamSpec::format(*spec.defaultValue()));
        out.key("expected").value(spec.expected()).key("unit").value(spec.unit());
        out.key("description").value(spec.description()).endObject();
      }
      out.endArray().endObject();
    }
    out.endArray().key("errors").value(problems).endObject();
    std::cout << out.text() << "\n";
  } else {
    std::cout << registry.ids().size() << " plugins from " << registry.libraries().size() << " libraries\n";
    for (const auto& id : registry.ids()) {
      const RegisteredPlugin& plugin = *registry.find(id);
      std::cout << "\n" << id << "  (" << pluginKindName(plugin.entry->kind) << ")  " << plugin.entry->description
                << "\n  library: " << plugin.library_path << "\n";
      for (const auto& spec : plugin.schema.specs()) {
        std::cout << "  " << spec.name() << ": " << spec.expected() << (spec.unit().empty() ? "" : " (" + spec.unit() + ")");
        if (spec.isRequired()) std::cout << ", required";
        else if (spec.defaultValue()) std::cout << ", default " << ParamSpec::format(*spec.defaultValue());
        std::cout << "  — " << spec.description() << "\n";
      }
    }
  }
  return problems.empty() ? kExitOk : kExitBadInput;
}

}  // namespace rmpkit::cli
