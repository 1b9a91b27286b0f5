// The robot, simulation, outputs, seed and plugins sections of a configuration.
#include "config/sections.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <Eigen/Geometry>

namespace rmpkit::config {

void RobotSection::declare(ParamFields<RobotSection>& f) {
  f.path("urdf", &RobotSection::urdf, "the robot's URDF file").required();
  f.boolean("floating_base", &RobotSection::floating_base, "add a floating joint between the world and the URDF's root link");
  f.vector("base_position", 3, &RobotSection::base_position,
           "position of the root link (fixed base) or of the floating joint's frame", "m");
  f.vector("base_rpy", 3, &RobotSection::base_rpy, "roll, pitch, yaw of that frame", "rad");
  f.vector("q0", -1, &RobotSection::q0,
           "initial configuration (nq values; floating joints as x y z qw qx qy qz); empty: neutral", "");
  f.vector("qd0", -1, &RobotSection::qd0, "initial velocity (nv values; floating joints as the body twist); empty: zero", "");
}

void SpaceSection::declare(ParamFields<SpaceSection>& f) {
  f.integer("dim", &SpaceSection::dim, "dimension of the root space (coordinates q and velocity v alike)", "").required().min(1).max(1000);
  f.vector("q0", -1, &SpaceSection::q0, "initial coordinates (dim values); empty: zero", "");
  f.vector("qd0", -1, &SpaceSection::qd0, "initial velocity (dim values); empty: zero", "");
}

void SimulationSection::declare(ParamFields<SimulationSection>& f) {
  using S = SimulationSection;
  f.numberAt("duration", [](S& s) -> double& { return s.run.duration; }, "simulated time", "s").required().min(0, true);
  f.numberAt("dt", [](S& s) -> double& { return s.run.dt; }, "control period", "s").min(0, true).max(1.0);
  f.choiceAt("integrator", [](S& s) -> Integrator& { return s.run.integrator; },
             std::vector<std::pair<std::string, Integrator>>{{"semi_implicit_euler", Integrator::SemiImplicitEuler},
                                                             {"explicit_euler", Integrator::ExplicitEuler}},
             "integration of the configuration space");
  f.booleanAt("curvature_terms", [](S& s) -> bool& { return s.tree.curvature_terms; }, "include -M J̇ẏ in pullback");
  f.numberAt("regularization", [](S& s) -> double& { return s.tree.regularization; }, "λ in (M + λI) q̈ = f", "").min(0);
  f.choiceAt("condition_estimate", [](S& s) -> ConditionEstimate& { return s.tree.condition_estimate; },
             std::vector<std::pair<std::string, ConditionEstimate>>{{"cholesky_diagonal", ConditionEstimate::CholeskyDiagonal},
                                                                    {"exact", ConditionEstimate::Exact}},
             "how the root condition number is reported");
  f.numberAt("max_condition", [](S& s) -> double& { return s.tree.max_condition; },
             "above this condition estimate, resolve uses the pseudo-inverse", "").min(1, true);
  f.numberAt("stop_speed", [](S& s) -> double& { return s.run.stop_speed; },
             "stop once |v| stays below this for stop_hold (0: never)", "").min(0);
  f.numberAt("stop_hold", [](S& s) -> double& { return s.run.stop_hold; }, "how long |v| must stay below stop_speed", "s")
      .min(0);
  f.integerAt("max_faults", [](S& s) -> long long& { return s.run.max_faults; },
              "fail the run after more leaf or map faults than this (-1: never)", "").min(-1);
  f.numberAt("stop_after_input", [](S& s) -> double& { return s.run.stop_after_input; },
             "stop this long after the input source has finished (a simulated operator at the end of its sequence); "
             "0: never", "s").min(0);
}

void InputSpaceSection::declare(ParamFields<InputSpaceSection>& f) {
  f.list("nodes", &InputSpaceSection::nodes,
         "task-map nodes whose coordinates, stacked, make H (e.g. a surface chart and a surface orientation)")
      .required();
  f.vector("select", -1, &InputSpaceSection::select, "which of the stacked coordinates H keeps, by index from 0; empty: all", "");
  f.vector("scale", -1, &InputSpaceSection::scale, "K: per coordinate of H, the speed a full push asks for", "task units/s")
      .required().min(0, true);
}

void declareOutputs(ParamFields<OutputSettings>& f) {
  f.boolean("log", &OutputSettings::log, "write log.csv");
  f.integer("log_every", &OutputSettings::log_every, "one log row every this many control steps", "").min(1);
}

Pose poseFromPositionRpy(const Eigen::VectorXd& position, const Eigen::VectorXd& rpy) {
  Pose pose;
  pose.t = position;
  pose.R = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
               .toRotationMatrix();
  return pose;
}

void readSeed(YamlReader& reader, const YAML::Node& root, const LoadOptions& options, Configuration& configuration) {
  if (child(root, "seed").IsDefined()) {
    ParamSchema seed_schema;
    seed_schema.integer("seed", "random seed", "").min(0);
    if (auto seed = reader.convert(child(root, "seed"), *seed_schema.find("seed"), "seed", "/seed", "", "key"))
      configuration.seed = static_cast<unsigned long long>(std::get<long long>(*seed));
  }
  if (options.seed) configuration.seed = *options.seed;
}

namespace {

/// Each line of a load error as a note ("  note: " prefixes dropped).
std::vector<std::string> problemNotes(const std::vector<std::string>& problems) {
  std::vector<std::string> notes;
  for (const auto& line : problems) {
    std::stringstream split(line);
    std::string part;
    while (std::getline(split, part)) notes.push_back(part.rfind("  note: ", 0) == 0 ? part.substr(8) : part);
  }
  return notes;
}

void loadListedPlugins(YamlReader& reader, const YAML::Node& plugins, PluginRegistry& registry) {
  if (!plugins.IsSequence()) {
    reader.error(plugins, "plugins", "/plugins", "", "expected a list of plugin directories or library files; got " +
                 describeFound(plugins));
    return;
  }
  for (std::size_t i = 0; i < plugins.size(); ++i) {
    if (!plugins[i].IsScalar()) {
      reader.error(plugins[i], "plugins." + std::to_string(i), "/plugins", "", "expected a path; got " + describeFound(plugins[i]));
      continue;
    }
    const std::string path = reader.resolvePath(plugins[i].Scalar());
    try {
      std::error_code error;
      if (std::filesystem::is_directory(path, error))
        registry.loadDirectory(path);
      else
        registry.loadLibrary(path);
    } catch (const PluginLoadError& problem) {
      reader.error(plugins[i], "plugins." + std::to_string(i), "/plugins", "", "cannot load plugins from '" + path + "'",
                   problemNotes(problem.problems()));
    }
  }
}

}  // namespace

void readPlugins(YamlReader& reader, const YAML::Node& root, const LoadOptions& options, Configuration& configuration) {
  configuration.registry = options.registry ? options.registry : std::make_shared<PluginRegistry>();
  // A library of the default folders that fails is skipped (the caller warns with loadProblems()); an id of it that
  // the file uses is then unknown, with the reason in its notes.
  if (!options.registry) configuration.registry->loadDefaults();
  if (const YAML::Node plugins = child(root, "plugins"); plugins.IsDefined())
    loadListedPlugins(reader, plugins, *configuration.registry);
}

namespace {

constexpr const char* kRobotSkipped = "the tree's checks that need the robot (frames, joints, dimensions) are skipped until it loads";

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

/// q0 and qd0 against the loaded robot: their sizes and the floating joints' unit quaternions.
void readInitialState(YamlReader& reader, const YAML::Node& robot_node, const RobotSection& section,
                      Configuration& configuration) {
  const RobotModel& robot = *configuration.robot;
  const Eigen::VectorXd& q0 = section.q0;
  const Eigen::VectorXd& qd0 = section.qd0;
  configuration.q0 = q0.size() == 0 ? robot.neutralConfiguration() : q0;
  configuration.qd0 = qd0.size() == 0 ? Eigen::VectorXd::Zero(robot.nv()) : qd0;
  if (q0.size() != 0 && q0.size() != robot.nq()) {
    reader.error(child(robot_node, "q0"), "robot.q0", "/robot", "", "key 'q0' has the wrong size; got " +
                 std::to_string(q0.size()) + " values, expected nq = " + std::to_string(robot.nq()) + " for robot '" +
                 robot.name() + "'", {"configuration order: " + joined(robot.configurationNames())});
    configuration.q0 = robot.neutralConfiguration();
  } else {
    for (const auto& joint : robot.joints())
      if (joint.type == JointType::Floating && std::abs(configuration.q0.segment<4>(joint.q_index + 3).norm() - 1.0) > 1e-6)
        reader.error(child(robot_node, "q0"), "robot.q0", "/robot", "", "key 'q0': the quaternion of floating joint '" +
                     joint.name + "' is not of unit norm; got norm " +
                     numberText(configuration.q0.segment<4>(joint.q_index + 3).norm()) + ", expected 1 (qw qx qy qz)");
  }
  if (qd0.size() != 0 && qd0.size() != robot.nv()) {
    reader.error(child(robot_node, "qd0"), "robot.qd0", "/robot", "", "key 'qd0' has the wrong size; got " +
                 std::to_string(qd0.size()) + " values, expected nv = " + std::to_string(robot.nv()) + " for robot '" +
                 robot.name() + "'", {"velocity order: " + joined(robot.velocityNames())});
    configuration.qd0 = Eigen::VectorXd::Zero(robot.nv());
  }
}

}  // namespace

namespace {

/// robot.packages: package name → its folder (relative to the configuration file), each an existing folder.
std::map<std::string, std::string> readPackages(YamlReader& reader, const YAML::Node& robot_node) {
  std::map<std::string, std::string> packages;
  const YAML::Node node = child(robot_node, "packages");
  if (!node.IsDefined()) return packages;
  if (!node.IsMap()) {
    reader.error(node, "robot.packages", "/robot", "", "key 'packages' has the wrong type; got " + describeFound(node) +
                 ", expected a mapping of package name to folder (package://NAME/... meshes)");
    return packages;
  }
  for (const auto& entry : node) {
    const std::string name = entry.first.Scalar();
    if (!entry.second.IsScalar() || entry.second.Scalar().empty()) {
      reader.error(entry.second, "robot.packages." + name, "/robot", "", "package '" + name +
                   "': expected the path of its folder; got " + describeFound(entry.second));
      continue;
    }
    const std::string folder = reader.resolvePath(entry.second.Scalar());
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) {
      reader.error(entry.second, "robot.packages." + name, "/robot", "", "package '" + name + "': folder '" + folder +
                   "' does not exist");
      continue;
    }
    packages[name] = folder;
  }
  return packages;
}

}  // namespace

void readRobot(YamlReader& reader, const YAML::Node& root, const LoadOptions& options, Configuration& configuration) {
  static const ParamSchema schema = ParamFields<RobotSection>::schema();
  const YAML::Node robot_node = child(root, "robot");
  Parameters values;
  const std::size_t before = reader.diagnostics.size();
  bool valid = true;  // per key, below: q0 and qd0 problems do not stop the robot from loading
  if (robot_node.IsDefined())
    values = reader.validate(robot_node, keyOf(root, "robot"), schema, "robot", "/robot", "", "key", "keys", &valid,
                             {"collision_bodies", "packages"});
  const bool loadable = robot_node.IsDefined() && values.has("urdf") && values.has("floating_base") &&
                        values.has("base_position") && values.has("base_rpy");
  if (!loadable && reader.diagnostics.size() > before) reader.diagnostics.back().notes.push_back(kRobotSkipped);
  if (!loadable) return;
  const RobotSection section = ParamFields<RobotSection>::read(values);
  RobotLoadOptions load;
  load.floating_base = section.floating_base;
  load.root_pose = poseFromPositionRpy(section.base_position, section.base_rpy);
  load.packages = readPackages(reader, robot_node);
  load.package_paths = options.package_paths;
  try {
    configuration.robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(section.urdf, load));
  } catch (const RobotModelError& problem) {
    std::vector<std::string> notes = problemNotes({problem.what()});
    notes.push_back(kRobotSkipped);
    reader.error(child(robot_node, "urdf"), "robot.urdf", "/robot", "", "cannot load the robot from '" + section.urdf + "'",
                 notes);
  }
  if (configuration.robot) readInitialState(reader, robot_node, section, configuration);
}

int readSpace(YamlReader& reader, const YAML::Node& root, Configuration& configuration) {
  static const ParamSchema schema = ParamFields<SpaceSection>::schema();
  const YAML::Node node = child(root, "space");
  if (!node.IsDefined()) return 0;
  if (child(root, "robot").IsDefined()) {
    reader.error(keyOf(root, "space"), "space", "/space", "", "the file has both a 'robot' and a 'space' section; "
                 "expected one: a robot from its URDF, or a plain vector space of a given dimension");
    return 0;
  }
  bool ok = true;
  const Parameters values = reader.validate(node, keyOf(root, "space"), schema, "space", "/space", "", "key", "keys", &ok);
  if (!ok) return 0;
  const SpaceSection section = ParamFields<SpaceSection>::read(values);
  const int dim = static_cast<int>(section.dim);
  for (const auto& [key, value] : {std::pair{"q0", &section.q0}, std::pair{"qd0", &section.qd0}})
    if (value->size() != 0 && value->size() != dim) {
      reader.error(child(node, key), std::string("space.") + key, "/space", "", std::string("key '") + key +
                   "' has the wrong size; got " + std::to_string(value->size()) + " values, expected dim = " +
                   std::to_string(dim));
      ok = false;
    }
  configuration.q0 = section.q0.size() == dim ? section.q0 : Eigen::VectorXd::Zero(dim);
  configuration.qd0 = section.qd0.size() == dim ? section.qd0 : Eigen::VectorXd::Zero(dim);
  return ok ? dim : 0;
}

namespace {

/// The key a problem of duration / dt is shown at: the one a --set gave, else dt where written, else duration.
std::string stepsKey(const YamlReader& reader, const YAML::Node& node) {
  if (reader.locate(child(node, "duration"), "simulation.duration").rfind("--set ", 0) == 0) return "duration";
  return child(node, "dt").IsDefined() ? "dt" : "duration";
}

}  // namespace

TreeOptions readSimulation(YamlReader& reader, const YAML::Node& root, Configuration& configuration) {
  static const ParamSchema schema = ParamFields<SimulationSection>::schema();
  const YAML::Node node = child(root, "simulation");
  if (!node.IsDefined()) return TreeOptions{};
  bool ok = true;
  const Parameters values = reader.validate(node, keyOf(root, "simulation"), schema, "simulation", "/simulation", "",
                                            "key", "keys", &ok);
  if (!ok) return TreeOptions{};
  const SimulationSection section = ParamFields<SimulationSection>::read(values);
  configuration.simulation = section.run;
  const SimulationSettings& s = section.run;
  if (s.dt > s.duration)
    reader.error(child(node, "dt"), "simulation.dt", "/simulation", "", "key 'dt' is longer than the run; got " +
                 numberText(s.dt) + " s, expected at most duration = " + numberText(s.duration) + " s");
  // More steps than a long long holds ran none at all (the count wrapped); far fewer already take days.
  constexpr double kMaxSteps = 1e9;
  if (s.duration / s.dt > kMaxSteps)
    reader.error(child(node, stepsKey(reader, node)), "simulation." + stepsKey(reader, node), "/simulation", "",
                 "duration / dt is " + numberText(s.duration / s.dt) + " steps (duration " + numberText(s.duration) +
                     " s, dt " + numberText(s.dt) + " s); expected at most 1e+09 steps in one run");
  return section.tree;
}

void readOutputs(YamlReader& reader, const YAML::Node& root, Configuration& configuration) {
  static const ParamSchema schema = ParamFields<OutputSettings>::schemaOf(&declareOutputs);
  const YAML::Node outputs = child(root, "outputs");
  if (!outputs.IsDefined()) return;
  bool ok = true;
  const Parameters values = reader.validate(outputs, keyOf(root, "outputs"), schema, "outputs", "/outputs", "", "key",
                                            "keys", &ok);
  if (ok) configuration.outputs = ParamFields<OutputSettings>::readWith(values, &declareOutputs);
}

}  // namespace rmpkit::config
