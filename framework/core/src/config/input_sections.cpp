// The operator's input manifold H (input_space) and the {type, params} sections of the input source and the adapter.
#include <algorithm>
#include <cmath>

#include "config/sections.hpp"
#include "plugin_kind_article.hpp"

namespace rmpkit::config {
namespace {

const std::vector<std::string> kPluginSectionKeys = {"type", "params"};

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

/// The coordinates of the task-map nodes H stacks, with their labels; false after reporting a node that is none.
bool stackNodes(YamlReader& reader, const YAML::Node& space_node, const RmpTree& tree,
                const std::vector<std::string>& nodes, std::vector<InputSpace::Coordinate>& stacked,
                std::vector<std::string>& labels) {
  std::vector<std::string> map_paths;
  for (const auto& node : tree.nodes())
    if (node.kind == TreeNode::Kind::TaskMap) map_paths.push_back(node.path);
  bool ok = true;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const YAML::Node at = child(space_node, "nodes")[k];
    const auto id = tree.findNode(nodes[k]);
    if (!id || tree.nodes()[static_cast<std::size_t>(*id)].kind != TreeNode::Kind::TaskMap) {
      std::string message = (id ? "'" + nodes[k] + "' is a leaf; " : "there is no node '" + nodes[k] + "'; ") +
                            std::string("expected the path of a task-map node, such as ") +
                            (map_paths.empty() ? std::string("/tree/chart") : map_paths.front());
      if (!id) message += suggestionNote(nodes[k], map_paths, "the task-map nodes");
      reader.error(at, "input_space.nodes." + std::to_string(k), "/input_space", "", message);
      ok = false;
      continue;
    }
    const int dim = tree.nodes()[static_cast<std::size_t>(*id)].dim;
    for (int i = 0; i < dim; ++i) {
      stacked.push_back(InputSpace::Coordinate{*id, i});
      labels.push_back(nodes[k] + "[" + std::to_string(i) + "]");
    }
  }
  return ok;
}

/// The selected coordinates (all without select); false after reporting an index that is not one.
bool selectCoordinates(YamlReader& reader, const YAML::Node& space_node, const Eigen::VectorXd& select,
                       const std::vector<InputSpace::Coordinate>& stacked, const std::vector<std::string>& labels,
                       InputSpace& space) {
  if (select.size() == 0) {
    space.coordinates = stacked;
    space.labels = labels;
    return true;
  }
  bool ok = true;
  for (Eigen::Index k = 0; k < select.size(); ++k) {
    const double value = select[k];
    if (value != std::floor(value) || value < 0 || value >= static_cast<double>(stacked.size())) {
      reader.error(child(space_node, "select")[static_cast<std::size_t>(k)], "input_space.select." + std::to_string(k),
                   "/input_space", "", "'select' entry " + std::to_string(k) + " is not a coordinate index; got " +
                   numberText(value) + ", expected a whole number from 0 to " + std::to_string(stacked.size() - 1));
      ok = false;
      continue;
    }
    space.coordinates.push_back(stacked[static_cast<std::size_t>(value)]);
    space.labels.push_back(labels[static_cast<std::size_t>(value)]);
  }
  return ok;
}

}  // namespace

void readInputSpace(YamlReader& reader, const YAML::Node& root, Configuration& configuration) {
  static const ParamSchema schema = ParamFields<InputSpaceSection>::schema();
  const YAML::Node space_node = child(root, "input_space");
  if (!space_node.IsDefined() || !configuration.tree) return;
  bool ok = true;
  const Parameters values = reader.validate(space_node, keyOf(root, "input_space"), schema, "input_space",
                                            "/input_space", "", "key", "keys", &ok);
  if (!ok) return;
  const InputSpaceSection section = ParamFields<InputSpaceSection>::read(values);
  auto space = std::make_shared<InputSpace>();
  std::vector<InputSpace::Coordinate> stacked;
  std::vector<std::string> labels;
  if (!stackNodes(reader, space_node, *configuration.tree, section.nodes, stacked, labels)) return;
  if (!selectCoordinates(reader, space_node, section.select, stacked, labels, *space)) return;
  if (section.scale.size() != space->dim()) {
    const std::string count = std::to_string(section.scale.size()) + (section.scale.size() == 1 ? " value" : " values");
    reader.error(child(space_node, "scale"), "input_space.scale", "/input_space", "",
                 "'scale' has " + count + ", expected " + std::to_string(space->dim()) + " (one per coordinate of H: " +
                     joined(space->labels) + ")");
    return;
  }
  space->scale = section.scale;
  configuration.input_space = space;
}

namespace {

/// The registered plugin of a section's type, of the section's kind, or null after reporting why not.
const RegisteredPlugin* sectionPlugin(YamlReader& reader, const YAML::Node& root, const YAML::Node& type_node,
                                      const char* section, PluginKind kind, const PluginRegistry& registry) {
  const std::string path = std::string("/") + section;
  if (!type_node.IsDefined() || !type_node.IsScalar()) {
    reader.error(type_node.IsDefined() ? type_node : keyOf(root, section), std::string(section) + ".type", path, "",
                 type_node.IsDefined() ? "'type' must be a plugin id; got " + describeFound(type_node)
                                       : "missing required key 'type'; expected the id of " +
                                             pluginKindWithArticle(kind));
    return nullptr;
  }
  const std::string id = type_node.Scalar();
  const RegisteredPlugin* plugin = registry.find(id);
  if (plugin != nullptr && plugin->entry->kind == kind) return plugin;
  std::vector<std::string> notes;
  const auto candidates = registry.ids(kind);
  const auto near = nearestNames(id, candidates);
  if (!near.empty()) notes.push_back("did you mean " + quotedList(near) + "?");
  notes.push_back("known " + std::string(pluginKindName(kind)) + " ids: " +
                  (candidates.empty() ? std::string("none") : joined(candidates)));
  if (plugin == nullptr)
    for (const auto& note : registry.unknownIdNotes(id)) notes.push_back(note);
  reader.error(type_node, std::string(section) + ".type", path, "",
               plugin == nullptr ? "unknown plugin id '" + id + "'"
                                 : "plugin '" + id + "' is " + pluginKindWithArticle(plugin->entry->kind) +
                                       ", expected " + pluginKindWithArticle(kind),
               notes);
  return nullptr;
}

/// An adapter or input source from its section: validated, created, and its workspace tried on the tree.
template <typename Create>
void readPluginSection(YamlReader& reader, const YAML::Node& root, const char* section, PluginKind kind,
                       Configuration& c, Create create, std::string* id_out) {
  const YAML::Node node = child(root, section);
  if (!node.IsDefined() || node.IsNull()) return;
  const std::string path = std::string("/") + section;
  if (!reader.checkKeys(node, kPluginSectionKeys, section, path, "", "key", "keys")) return;
  const YAML::Node type_node = child(node, "type");
  const RegisteredPlugin* plugin = sectionPlugin(reader, root, type_node, section, kind, *c.registry);
  if (plugin == nullptr) return;
  const std::string& id = plugin->entry->id;
  bool ok = true;
  const Parameters params = reader.validate(child(node, "params"), type_node, plugin->schema,
                                            std::string(section) + ".params", path, id, "parameter", "parameters", &ok);
  if (!ok || !c.tree) return;
  // An input_space section that failed has said why; this plugin's "needs an input_space" would only repeat it.
  if (const YAML::Node space = child(root, "input_space"); space.IsDefined() && !space.IsNull() && !c.input_space) return;
  const ParentSpace none{};
  const PluginContext context{params, none, c.robot, path, c.seed, &c.world, c.input_space.get()};
  try {
    create(id, context);
    *id_out = id;
  } catch (const ParameterError& problem) {
    reader.reportPluginError(problem, child(node, "params"), type_node, section, path, id);
  } catch (const std::exception& problem) {
    reader.error(type_node, std::string(section) + ".type", path, id, std::string("cannot be created: ") + problem.what());
  } catch (...) {  // the constructor's non-std throws are the registry's; createWorkspace() is called here
    reader.error(type_node, std::string(section) + ".type", path, id,
                 "cannot be created: its createWorkspace() threw a value that is not a std::exception");
  }
}

}  // namespace

void readPluginSections(YamlReader& reader, const YAML::Node& root, Configuration& c) {
  // A tree with nodes left out (their errors reported) is not the tree the file describes: checking the input
  // source and adapter against it (mission nodes, dimensions) would report follow-ons of those errors.
  const bool tree_whole = std::none_of(reader.diagnostics.begin(), reader.diagnostics.end(),
                                       [](const Diagnostic& d) { return d.path.rfind("/tree", 0) == 0; });
  readPluginSection(reader, root, "input", PluginKind::InputSource, c, [&](const std::string& id, const PluginContext& context) {
    auto input = c.registry->createInputSource(id, context);
    if (tree_whole) input->createWorkspace(*c.tree);  // throws ParameterError if the tree does not fit
    c.input = input;
  }, &c.input_id);
  readPluginSection(reader, root, "adapter", PluginKind::Adapter, c, [&](const std::string& id, const PluginContext& context) {
    auto adapter = c.registry->createAdapter(id, context);
    if (tree_whole) adapter->createWorkspace(*c.tree);
    c.adapter = adapter;
  }, &c.adapter_id);
}

}  // namespace rmpkit::config
