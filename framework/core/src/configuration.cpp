// Strict configuration loading: the file parsed, the overrides applied, then every section read by concern
// (config/: sections.cpp, world_section.cpp, tree_section.cpp, input_sections.cpp), all of the file's problems
// collected and reported at once, in file order.
#include "rmpkit/configuration.hpp"

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "config/overrides.hpp"
#include "config/sections.hpp"
#include "config/yaml_reader.hpp"

namespace rmpkit {

std::string Diagnostic::format() const {
  std::string text = location + ": error: ";
  if (!path.empty()) text += path + (plugin_id.empty() ? "" : " (" + plugin_id + ")") + ": ";
  text += message;
  for (const auto& note : notes) text += "\n  note: " + note;
  return text;
}

namespace {
std::string formatAll(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const auto& diagnostic : diagnostics) text += (text.empty() ? "" : "\n") + diagnostic.format();
  return text;
}
}  // namespace

ConfigError::ConfigError(std::vector<Diagnostic> diagnostics)
    : Error(formatAll(diagnostics)), diagnostics_(std::move(diagnostics)) {}

namespace {

using namespace config;

const std::vector<std::string> kTopKeys = {"robot", "world", "tree", "input_space", "adapter", "input", "simulation",
                                           "outputs", "plugins", "seed", "space"};

/// "FILE:LINE:COL" of a mark.
std::string placeOf(const std::string& source, const YAML::Mark& mark) {
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

/// Gives the alias at `segments` its own copy of the anchored value, so that a --set below it changes this place only
/// (as if the file had the value written out there): yaml-cpp keeps one node for an anchor and its aliases. The copy
/// replaces the alias in its mapping (moved to the mapping's end; its values located at the alias from now on).
/// False where the alias is a list entry, which yaml-cpp cannot re-point without writing into the shared node.
bool unshareAlias(YAML::Node& root, const std::vector<std::string>& segments) {
  if (segments.empty()) return false;
  YAML::Node parent = root;
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    if (parent.IsMap()) parent.reset(parent[segments[i]]);
    else if (parent.IsSequence()) parent.reset(parent[std::stoul(segments[i])]);
    else return false;
  }
  if (!parent.IsMap()) return false;
  const YAML::Node copy = YAML::Clone(parent[segments.back()]);
  parent.remove(segments.back());
  parent[segments.back()] = copy;
  return true;
}

/// Applies one override. Below an alias it first gives the alias its own copy (unshareAlias), so that only this place
/// changes; below an anchor it changes the anchor and so every alias of it, as an edit of the file would. Where the
/// alias cannot have its own copy (a list entry), the override is an error rather than a change of both places.
void applyUnshared(YAML::Node& root, const std::string& expression, const std::vector<AliasUse>& aliases,
                   const std::string& source, std::vector<Diagnostic>& diagnostics,
                   std::vector<std::pair<std::string, std::string>>& applied) {
  if (!aliases.empty()) {
    YAML::Node trial = YAML::Clone(root);  // where the override lands, as the validator names it
    std::vector<Diagnostic> trial_problems;
    std::vector<std::pair<std::string, std::string>> trial_applied;
    applyOverride(trial, expression, trial_problems, trial_applied);
    const AliasUse* alias = trial_applied.empty() ? nullptr : aliasHolding(aliases, trial_applied.front().first);
    if (alias != nullptr && !unshareAlias(root, alias->segments)) {
      diagnostics.push_back(Diagnostic{
          "--set " + expression, "", "",
          "'" + trial_applied.front().first + "' lies in the YAML alias *" + alias->anchor + " at '" + alias->path +
              "' (" + placeOf(source, alias->mark) + "), a list entry, one value with the anchor &" + alias->anchor +
              " at '" + alias->anchor_path + "' (" + placeOf(source, alias->anchor_mark) + "): setting it would change both",
          {"write the value out in place of the alias, or set it in the anchor to change every place"}});
      return;
    }
  }
  applyOverride(root, expression, diagnostics, applied);
}

/// The document with the overrides applied; the reader that locates values under them at "--set EXPR".
YAML::Node prepareDocument(const std::string& yaml, const std::string& source, const std::string& base_dir,
                           const LoadOptions& options, std::vector<Diagnostic>& diagnostics,
                           std::vector<std::pair<std::string, std::string>>& applied, std::vector<AliasUse>& aliases) {
  YAML::Node root = parseDocument(yaml, source);
  if (!root.IsMap()) {
    const YamlReader plain(source, base_dir);
    throw ConfigError({Diagnostic{root.IsDefined() && root.Mark().line >= 0 ? plain.locate(root, "") : source + ":1:1",
                                  "", "", "the file must be a mapping with 'robot', 'tree' and 'simulation'; got " +
                                  describeFound(root), {}}});
  }
  if (yaml.find('*') != std::string::npos) aliases = scanAliases(yaml);
  for (const auto& expression : options.overrides)
    applyUnshared(root, expression, aliases, source, diagnostics, applied);
  return root;
}

Configuration build(const std::string& yaml, const std::string& source, const std::string& base_dir,
                    const LoadOptions& options) {
  std::vector<Diagnostic> override_problems;
  std::vector<std::pair<std::string, std::string>> applied;
  std::vector<AliasUse> aliases;
  const YAML::Node root = prepareDocument(yaml, source, base_dir, options, override_problems, applied, aliases);
  YamlReader reader(source, base_dir, applied);
  reader.setAliases(std::move(aliases));
  reader.diagnostics = override_problems;
  Configuration configuration;
  configuration.config_file = source;
  reader.checkKeys(root, kTopKeys, "", "", "", "key", "top-level keys");
  for (const char* required : {"robot", "tree", "simulation"})
    if (!child(root, required).IsDefined() && !(required == std::string("robot") && child(root, "space").IsDefined()))
      reader.error(root, required, "", "", std::string("missing required section '") + required + "'");
  readSeed(reader, root, options, configuration);
  readPlugins(reader, root, options, configuration);
  readRobot(reader, root, options, configuration);
  const int space_dim = readSpace(reader, root, configuration);
  const TreeOptions tree_options = readSimulation(reader, root, configuration);  // before the tree: it holds its options
  readOutputs(reader, root, configuration);
  readWorld(reader, root, configuration);
  readTree(reader, root, tree_options, space_dim, configuration);
  readInputSpace(reader, root, configuration);
  readPluginSections(reader, root, configuration);
  if (!reader.diagnostics.empty()) throw ConfigError(reader.sorted(options.overrides));
  return configuration;
}

}  // namespace

Configuration loadConfiguration(const std::string& file, const LoadOptions& options) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error))
    throw ConfigError({Diagnostic{file, "", "", std::filesystem::exists(file, error)
                                                    ? "cannot read the configuration: not a regular file"
                                                    : "cannot read the configuration: the file does not exist", {}}});
  // Before reading it: a wrong file may be gigabytes.
  const auto size = std::filesystem::file_size(file, error);
  if (const std::string problem = documentSizeProblem(error ? 0 : size, "a configuration"); !problem.empty())
    throw ConfigError({Diagnostic{file, "", "", problem, {}}});
  std::ifstream stream(file, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  if (!stream) throw ConfigError({Diagnostic{file, "", "", "cannot read the configuration", {}}});
  return build(text.str(), file, std::filesystem::path(file).parent_path().string(), options);
}

Configuration loadConfigurationFromString(const std::string& yaml, const std::string& source_name,
                                          const std::string& base_dir, const LoadOptions& options) {
  return build(yaml, source_name, base_dir, options);
}

Parameters parseParameters(const std::string& yaml, const ParamSchema& schema, const std::string& source_name,
                           const std::string& path, const std::string& plugin_id) {
  YAML::Node node;
  try {
    node = YAML::Load(yaml);
  } catch (const YAML::ParserException& problem) {
    throw ConfigError({Diagnostic{source_name + ":" + std::to_string(problem.mark.line + 1) + ":" +
                                      std::to_string(problem.mark.column + 1),
                                  path, plugin_id, "invalid YAML: " + problem.msg, {}}});
  }
  YamlReader reader(source_name, "");
  bool ok = true;
  Parameters parameters = reader.validate(node, node, schema, "params", path, plugin_id, "parameter", "parameters", &ok);
  if (!reader.diagnostics.empty()) throw ConfigError(reader.diagnostics);
  return parameters;
}

std::vector<std::string> configurationNames(const Configuration& configuration) {
  if (configuration.robot) return configuration.robot->configurationNames();
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < configuration.q0.size(); ++i) names.push_back("x" + std::to_string(i));
  return names;
}

std::vector<std::string> velocityNames(const Configuration& configuration) {
  if (configuration.robot) return configuration.robot->velocityNames();
  return configurationNames(configuration);
}

std::vector<std::pair<std::string, ParamSchema>> configSectionSchemas() {
  return {{"robot", ParamFields<RobotSection>::schema()},
          {"space", ParamFields<SpaceSection>::schema()},
          {"simulation", ParamFields<SimulationSection>::schema()},
          {"input_space", ParamFields<InputSpaceSection>::schema()},
          {"outputs", ParamFields<OutputSettings>::schemaOf(&declareOutputs)},
          {"world.obstacles[] (sphere)", obstacleSchema("sphere")},
          {"world.obstacles[] (box)", obstacleSchema("box")},
          {"world.obstacles[] (cylinder, capsule)", obstacleSchema("cylinder")},
          {"world.obstacles[] (plane: the half-space below the frame's xy plane)", obstacleSchema("plane")},
          {"world.obstacles[] (mesh)", obstacleSchema("mesh")},
          {"world.obstacles[].motion (linear: back and forth)", motionSchema("linear")},
          {"world.obstacles[].motion (circular)", motionSchema("circular")},
          {"robot.collision_bodies.<link>[] (sphere)", bodyOverrideSchema("sphere")},
          {"robot.collision_bodies.<link>[] (box)", bodyOverrideSchema("box")},
          {"robot.collision_bodies.<link>[] (cylinder, capsule)", bodyOverrideSchema("capsule")}};
}

}  // namespace rmpkit
