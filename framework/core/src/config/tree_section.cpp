// The tree section (task maps and leaf policies by plugin id, with their node attributes and parameters).
#include <set>

#include "config/overrides.hpp"
#include "config/sections.hpp"
#include "plugin_kind_article.hpp"

namespace rmpkit::config {
namespace {

/// A tree node's attributes besides type, params and children, declared once.
struct NodeAttributes {
  double weight = 1.0;
  bool enabled = true;
  bool mission = false;
  std::string group;
  static void declare(ParamFields<NodeAttributes>& f) {
    f.number("weight", &NodeAttributes::weight, "initial weight α", "").min(0);
    f.boolean("enabled", &NodeAttributes::enabled, "whether the node takes part");
    f.boolean("mission", &NodeAttributes::mission, "a mission policy an adapter may reweight");
    f.string("group", &NodeAttributes::group, "conflict group of a mission policy (empty: found by the adapter)");
  }
};

/// Builds the tree below a parent, one YAML mapping of named nodes.
class TreeBuilder {
 public:
  TreeBuilder(YamlReader& reader, Configuration& configuration) : reader_(reader), c_(configuration) {}

  void buildChildren(const YAML::Node& nodes, std::optional<NodeId> parent, const std::string& parent_path,
                     const std::string& yaml_path) {
    if (!nodes.IsMap()) {
      // Below a node, the value is its 'children' key (and a --set of it names that key).
      const bool top = parent_path == "/tree";
      reader_.error(nodes, top ? yaml_path : yaml_path + ".children", parent_path, "",
                    std::string(top ? "expected" : "'children' must be") + " a mapping of named nodes; got " +
                        describeFound(nodes));
      return;
    }
    std::set<std::string> names;
    for (auto it = nodes.begin(); it != nodes.end(); ++it) {
      const std::string name = it->first.Scalar();
      const std::string path = parent_path + "/" + name;
      const std::string node_yaml = yaml_path + "." + name;
      if (!names.insert(name).second) {
        reader_.error(it->first, node_yaml, path, "", "duplicate sibling name '" + name + "'",
                      {"siblings must have distinct names; the first '" + name + "' is kept"});
        continue;
      }
      if (name.empty() || name.find('/') != std::string::npos || name.find('.') != std::string::npos) {
        reader_.error(it->first, node_yaml, path, "", "node name '" + name + "' must be non-empty, without '/' or '.'");
        continue;
      }
      buildNode(it->second, it->first, name, parent, path, node_yaml);
    }
  }

 private:
  /// The registered plugin of a node's type (a leaf policy or a task map), or null after reporting why not.
  const RegisteredPlugin* nodePlugin(const YAML::Node& type_node, const YAML::Node& key, const std::string& path,
                                     const std::string& yaml_path) {
    if (!type_node.IsDefined() || !type_node.IsScalar()) {
      reader_.error(type_node.IsDefined() ? type_node : key, yaml_path + ".type", path, "",
                    type_node.IsDefined() ? "'type' must be a plugin id; got " + describeFound(type_node)
                                          : "missing required key 'type'; expected a plugin id such as 'rmp/damping'");
      return nullptr;
    }
    const std::string id = type_node.Scalar();
    const RegisteredPlugin* plugin = c_.registry->find(id);
    if (plugin == nullptr) {
      std::vector<std::string> candidates;  // rmp/: leaf policies only, map/: task maps only, other prefixes: both
      for (PluginKind kind : pluginKindsOfId(id)) {
        if (kind != PluginKind::LeafPolicy && kind != PluginKind::TaskMap) continue;
        const auto of_kind = c_.registry->ids(kind);
        candidates.insert(candidates.end(), of_kind.begin(), of_kind.end());
      }
      std::vector<std::string> notes;
      const auto near = nearestNames(id, candidates);
      if (!near.empty()) notes.push_back("did you mean " + quotedList(near) + "?");
      notes.push_back("'rmpkit plugins' lists the leaf policies and task maps found");
      for (const auto& note : c_.registry->unknownIdNotes(id)) notes.push_back(note);
      reader_.error(type_node, yaml_path + ".type", path, "", "unknown plugin id '" + id + "'", notes);
      return nullptr;
    }
    if (plugin->entry->kind != PluginKind::LeafPolicy && plugin->entry->kind != PluginKind::TaskMap) {
      reader_.error(type_node, yaml_path + ".type", path, id,
                    "plugin is " + pluginKindWithArticle(plugin->entry->kind) +
                        "; a tree node takes a leaf policy or a task map");
      return nullptr;
    }
    return plugin;
  }

  /// The node's weight, enabled, mission and group into options; false after reporting a problem.
  bool readAttributes(const YAML::Node& node, const std::string& id, const std::string& path,
                      const std::string& yaml_path, NodeOptions& options) {
    static const ParamSchema attributes = ParamFields<NodeAttributes>::schema();
    Parameters values(&attributes);
    bool ok = true;
    for (const auto& spec : attributes.specs()) {
      const YAML::Node value = child(node, spec.name());
      if (!value.IsDefined()) continue;
      if (auto converted = reader_.convert(value, spec, yaml_path + "." + spec.name(), path, id, "key"))
        values.set(spec.name(), *converted);
      else
        ok = false;
    }
    const NodeAttributes read = ParamFields<NodeAttributes>::read(values);  // absent keys keep their defaults
    options.weight = read.weight;
    options.enabled = read.enabled;
    options.mission = read.mission;
    options.group = read.group;
    return ok;
  }

  /// Creates the node's plugin object and adds it below parent; returns its id, or nullopt after reporting.
  std::optional<NodeId> addNode(const RegisteredPlugin& plugin, const Parameters& params, const YAML::Node& params_node,
                                const YAML::Node& type_node, const std::string& name, NodeId parent,
                                const std::string& path, const std::string& yaml_path, const NodeOptions& options) {
    const std::string& id = plugin.entry->id;
    const ParentSpace space = c_.tree->parentSpace(parent);
    const PluginContext context{params, space, c_.robot, path, c_.seed, &c_.world};
    auto misfit = [&](const std::string& reason) {
      reader_.error(type_node, yaml_path + ".type", path, id, "does not fit below '" + c_.tree->node(parent).path + "': " + reason);
      return std::nullopt;
    };
    try {
      if (plugin.entry->kind == PluginKind::TaskMap) {
        auto map = c_.registry->createTaskMap(id, context);
        const std::string reason = map->checkParent(space);
        if (!reason.empty()) return misfit(reason);
        map->createWorkspace(space);  // once here, so that what it throws is reported at the node
        return c_.tree->addTaskMap(parent, name, map, options);
      }
      auto leaf = c_.registry->createLeaf(id, context);
      const std::string reason = leaf->checkParent(space);
      if (!reason.empty()) return misfit(reason);
      leaf->createWorkspace(space.velocity_dim);
      return c_.tree->addLeaf(parent, name, leaf, options);
    } catch (const ParameterError& problem) {
      reader_.reportPluginError(problem, params_node, type_node, yaml_path, path, id);
    } catch (const std::exception& problem) {
      reader_.error(type_node, yaml_path + ".type", path, id, std::string("cannot be created: ") + problem.what());
    } catch (...) {  // the constructor's non-std throws are the registry's; createWorkspace() is called here
      reader_.error(type_node, yaml_path + ".type", path, id,
                    "cannot be created: its createWorkspace() threw a value that is not a std::exception");
    }
    return std::nullopt;
  }

  void buildNode(const YAML::Node& node, const YAML::Node& key, const std::string& name, std::optional<NodeId> parent,
                 const std::string& path, const std::string& yaml_path) {
    if (!node.IsMap()) {
      reader_.error(node.IsNull() ? key : node, yaml_path, path, "",
                    "a tree node must be a mapping with 'type'; got " + describeFound(node));
      return;
    }
    const YAML::Node type_node = child(node, "type");
    const std::string known_id = type_node.IsDefined() && type_node.IsScalar() ? type_node.Scalar() : "";
    bool ok = reader_.checkKeys(node, kNodeKeys, yaml_path, path, known_id, "key", "keys");
    const RegisteredPlugin* plugin = nodePlugin(type_node, key, path, yaml_path);
    ok = ok && plugin != nullptr;
    const std::string id = plugin ? plugin->entry->id : (type_node.IsScalar() ? type_node.Scalar() : "");
    NodeOptions options(1.0, true, id, false);
    ok = readAttributes(node, id, path, yaml_path, options) && ok;
    Parameters params;
    const YAML::Node params_node = child(node, "params");
    if (plugin != nullptr)
      params = reader_.validate(params_node, type_node, plugin->schema, yaml_path + ".params", path, id, "parameter",
                                "parameters", &ok);
    const YAML::Node children = child(node, "children");
    const bool has_children = children.IsDefined() && !children.IsNull() && !(children.IsMap() && children.size() == 0);
    if (plugin != nullptr && plugin->entry->kind == PluginKind::LeafPolicy && has_children) {
      reader_.error(children, yaml_path + ".children", path, id, "children under a leaf policy; only task maps have children");
      return;
    }
    std::optional<NodeId> built;
    if (ok && parent) built = addNode(*plugin, params, params_node, type_node, name, *parent, path, yaml_path, options);
    if (built && options.mission) c_.mission_nodes.push_back(*built);
    if (has_children) buildChildren(children, built, path, yaml_path);
  }

  YamlReader& reader_;
  Configuration& c_;
};

}  // namespace

void readTree(YamlReader& reader, const YAML::Node& root, const TreeOptions& options, int space_dim,
              Configuration& configuration) {
  const YAML::Node tree_node = child(root, "tree");
  if (configuration.robot) configuration.tree = std::make_shared<RmpTree>(configuration.robot, options);
  if (space_dim > 0) configuration.tree = std::make_shared<RmpTree>(space_dim, options);
  if (!tree_node.IsDefined()) return;
  if (tree_node.IsMap() && tree_node.size() == 0) {
    reader.error(tree_node, "tree", "/tree", "", "the tree is empty; expected at least one node");
    return;
  }
  TreeBuilder builder(reader, configuration);
  builder.buildChildren(tree_node, configuration.tree ? std::optional<NodeId>(RmpTree::root()) : std::nullopt, "/tree",
                        "tree");
}

}  // namespace rmpkit::config
