// Configuration files: strict YAML validation against schemas, with every error located, and everything the file
// describes, built (robot, tree of plugins, adapter, input source, simulation and output settings).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rmpkit/parameters.hpp"
#include "rmpkit/plugin.hpp"
#include "rmpkit/input_space.hpp"
#include "rmpkit/plugin_registry.hpp"
#include "rmpkit/tree.hpp"
#include "rmpkit/world.hpp"

namespace rmpkit {

/// One problem found in a configuration, compiler style:
/// `FILE:LINE:COL: error: /tree/hand/reach (rmp/target): what; got X, expected Y` plus note lines.
struct Diagnostic {
  std::string location;            ///< "file.yaml:12:5", or "--set a.b=c" for a command-line override
  std::string path;                ///< "/tree/hand/reach", "/simulation", ... (may be empty)
  std::string plugin_id;           ///< the node's plugin id, or empty
  std::string message;             ///< what is wrong, with "; got X, expected Y" where it applies
  std::vector<std::string> notes;  ///< hints ("did you mean ...?", "accepted keys: ...")
  /// The diagnostic as printed: the error line, then "  note: ..." lines.
  std::string format() const;
};

/// A configuration with one or more problems; what() is every diagnostic, formatted, one after another.
class ConfigError : public Error {
 public:
  explicit ConfigError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// How the configuration space is integrated each step.
enum class Integrator {
  SemiImplicitEuler,  ///< v += q̈ dt, then q ← q ⊕ v dt
  ExplicitEuler       ///< q ← q ⊕ v dt, then v += q̈ dt
};

/// The simulation section.
struct SimulationSettings {
  double duration = 1.0;                 ///< s
  double dt = 0.001;                     ///< s
  Integrator integrator = Integrator::SemiImplicitEuler;
  double stop_speed = 0.0;               ///< stop once ‖v‖ stays below this for stop_hold (0: never)
  double stop_hold = 0.2;                ///< s
  long long max_faults = -1;             ///< fail the run after more leaf/map faults than this (-1: never)
  double stop_after_input = 0.0;         ///< s: stop this long after the input source is finished (0: never)
};

/// The outputs section.
struct OutputSettings {
  long long log_every = 10;  ///< write a log row every this many steps
  bool log = true;           ///< write log.csv
};

/// Everything an experiment run needs, built and validated.
struct Configuration {
  std::string config_file;                       ///< as given
  unsigned long long seed = 0;
  std::shared_ptr<const RobotModel> robot;      ///< null for a plain vector-space root (the space section)
  std::shared_ptr<RmpTree> tree;
  std::vector<NodeId> mission_nodes;             ///< nodes with mission: true
  std::shared_ptr<const InputSpace> input_space; ///< the operator's input manifold H, or null
  std::shared_ptr<const Adapter> adapter;        ///< or null
  std::string adapter_id;
  std::shared_ptr<const InputSource> input;      ///< or null
  std::string input_id;
  Eigen::VectorXd q0, qd0;                       ///< initial state (nq, nv)
  SimulationSettings simulation;
  OutputSettings outputs;
  World world;                                   ///< obstacles and the robot's collision bodies
  std::shared_ptr<PluginRegistry> registry;      ///< the libraries the plugins came from
};

/// Names of q's coordinates: the robot's (joint names, x y z qw qx qy qz of a floating joint), or x0, x1, ... of a
/// plain vector-space root.
std::vector<std::string> configurationNames(const Configuration& configuration);
/// Names of v's coordinates: the robot's, or x0, x1, ... of a plain vector-space root.
std::vector<std::string> velocityNames(const Configuration& configuration);

/// How to load: command-line overrides, seed, extra plugin directories.
struct LoadOptions {
  /// "tree.hand.reach.params.k_p=20": a dotted path (child nodes by name, no 'children') and a YAML value.
  std::vector<std::string> overrides;
  std::optional<unsigned long long> seed;        ///< replaces the file's seed
  /// Folders holding ROS packages for the URDF's package:// meshes (--package-path), after robot.packages.
  std::vector<std::string> package_paths;
  /// A registry to use (plugins already loaded); null: load the default directories and the file's plugins list.
  std::shared_ptr<PluginRegistry> registry;
};

/// Reads, validates and builds an experiment. Throws ConfigError with every problem of the file.
Configuration loadConfiguration(const std::string& file, const LoadOptions& options = {});
/// Same, from YAML text; source_name stands for the file in messages and relative paths resolve against base_dir.
Configuration loadConfigurationFromString(const std::string& yaml, const std::string& source_name,
                                    const std::string& base_dir, const LoadOptions& options = {});

/// Validates a YAML mapping of parameters (text) against a schema, as the loader does for a node's params.
/// Throws ConfigError naming source_name, the path and the plugin id. For plugin tests and tools.
Parameters parseParameters(const std::string& yaml, const ParamSchema& schema, const std::string& source_name,
                           const std::string& path = "", const std::string& plugin_id = "");

/// The schemas of the configuration's own sections, for documentation ("robot", "simulation", "outputs", ...).
std::vector<std::pair<std::string, ParamSchema>> configSectionSchemas();

}  // namespace rmpkit
