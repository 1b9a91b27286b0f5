// The configuration's sections other than the tree: robot, simulation, outputs, world, seed and plugins; internal to
// the loader. Each section's keys are declared once (param_fields.hpp): the declaration gives the schema, reads the
// values and feeds the generated reference (docs/plugins/configuration.md).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config/yaml_reader.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/param_fields.hpp"

namespace rmpkit::config {

/// The robot section's keys (collision_bodies is read with the world).
struct RobotSection {
  std::string urdf;
  bool floating_base = false;
  Eigen::VectorXd base_position = Eigen::VectorXd::Zero(3);  ///< m
  Eigen::VectorXd base_rpy = Eigen::VectorXd::Zero(3);       ///< rad
  Eigen::VectorXd q0, qd0;                                   ///< empty: neutral, zero
  static void declare(ParamFields<RobotSection>& f);
};

/// The space section: a plain vector-space root of dimension dim (no robot, no URDF) and its initial state.
struct SpaceSection {
  long long dim = 1;
  Eigen::VectorXd q0, qd0;  ///< empty: zero
  static void declare(ParamFields<SpaceSection>& f);
};

/// The simulation section: the run's settings and the tree's resolve options.
struct SimulationSection {
  SimulationSettings run;
  TreeOptions tree;
  static void declare(ParamFields<SimulationSection>& f);
};

/// The input_space section's keys.
struct InputSpaceSection {
  std::vector<std::string> nodes;
  Eigen::VectorXd select, scale;
  static void declare(ParamFields<InputSpaceSection>& f);
};

/// The outputs section's keys.
void declareOutputs(ParamFields<OutputSettings>& f);

/// The schemas of world.obstacles[] by shape type, of their motion by type, of robot.collision_bodies.<link>[].
ParamSchema obstacleSchema(const std::string& type);
ParamSchema motionSchema(const std::string& type);
ParamSchema bodyOverrideSchema(const std::string& type);

/// The file's seed (configuration.seed), overridden by the load options' seed.
void readSeed(YamlReader& reader, const YAML::Node& root, const LoadOptions& options, Configuration& configuration);
/// The registry: the load options' one, or the default plugin folders and the file's plugins list.
void readPlugins(YamlReader& reader, const YAML::Node& root, const LoadOptions& options, Configuration& configuration);
/// The robot and its initial state q0, qd0 (the robot stays null if it cannot be loaded).
void readRobot(YamlReader& reader, const YAML::Node& root, const LoadOptions& options, Configuration& configuration);
/// A plain vector-space root from the space section: its dimension (0 without the section) and q0, qd0.
int readSpace(YamlReader& reader, const YAML::Node& root, Configuration& configuration);
/// configuration.simulation from the simulation section; returns the tree options it holds.
TreeOptions readSimulation(YamlReader& reader, const YAML::Node& root, Configuration& configuration);
/// configuration.outputs from the outputs section.
void readOutputs(YamlReader& reader, const YAML::Node& root, Configuration& configuration);
/// configuration.world: the obstacles, and robot.collision_bodies' replacements of the robot's bodies.
void readWorld(YamlReader& reader, const YAML::Node& root, Configuration& configuration);
/// configuration.input_space from the input_space section (needs the tree).
void readInputSpace(YamlReader& reader, const YAML::Node& root, Configuration& configuration);
/// configuration.input and .adapter from their {type, params} sections (need the tree and H).
void readPluginSections(YamlReader& reader, const YAML::Node& root, Configuration& configuration);
/// The tree below the root from the tree section: configuration.tree is made with options over the robot, or over a
/// plain vector space of dimension space_dim (> 0).
void readTree(YamlReader& reader, const YAML::Node& root, const TreeOptions& options, int space_dim,
              Configuration& configuration);

/// The pose of a frame at position (m) rotated by roll, pitch, yaw about fixed x, y, z (rad).
Pose poseFromPositionRpy(const Eigen::VectorXd& position, const Eigen::VectorXd& rpy);

}  // namespace rmpkit::config
