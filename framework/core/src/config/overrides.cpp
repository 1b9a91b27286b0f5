// Command-line overrides, `--set a.b.c=VALUE`: a dotted path into the document (tree nodes by name, without
// 'children') and a YAML value, applied before validation so that every check sees the changed document.
#include "config/overrides.hpp"

#include <algorithm>
#include <sstream>

#include "rmpkit/errors.hpp"

namespace rmpkit::config {

const std::vector<std::string> kNodeKeys = {"type", "params", "weight", "enabled", "mission", "group", "children"};

namespace {

bool isIndex(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// Walks one override's path down the document, creating missing mappings, and sets the value at its end.
class OverrideWalk {
 public:
  OverrideWalk(const std::string& expression, std::vector<Diagnostic>& diagnostics)
      : expression_(expression), diagnostics_(diagnostics) {}

  /// Sets value at segments below root; returns the normalised path, or nullopt after reporting why not.
  std::optional<std::string> apply(YAML::Node& root, const std::vector<std::string>& segments, const YAML::Node& value) {
    current_.reset(root);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const std::string& key = segments[i];
      const bool last = i + 1 == segments.size();
      if (!enterChildren(key, last)) return std::nullopt;
      if (level_ == Level::TreeNode && key == "children" && !last) {
        level_ = Level::TreeNodes;
        continue;  // enterChildren went through 'children' already
      }
      if (level_ == Level::TreeNodes && !child(current_, key).IsDefined()) return noNode(key);
      normalized_ += (normalized_.empty() ? "" : ".") + key;
      const Level next = (i == 0 && key == "tree") ? Level::TreeNodes
                         : level_ == Level::TreeNodes ? Level::TreeNode
                                                      : Level::Plain;
      if (!step(key, i + 1 == segments.size() ? nullptr : &segments[i + 1], value)) return std::nullopt;
      level_ = next;
    }
    return normalized_;
  }

 private:
  enum class Level { Plain, TreeNodes, TreeNode };

  void fail(const std::string& message, std::vector<std::string> notes = {}) {
    diagnostics_.push_back(Diagnostic{"--set " + expression_, "", "", message, std::move(notes)});
  }

  /// A child addressed by name directly under its parent node goes through 'children'; 'children' as the last
  /// segment is the node's key itself (the value replaces the children).
  bool enterChildren(const std::string& key, bool last) {
    if (level_ != Level::TreeNode) return true;
    const bool node_key = std::find(kNodeKeys.begin(), kNodeKeys.end(), key) != kNodeKeys.end();
    if (node_key && (key != "children" || last)) return true;
    YAML::Node children = child(current_, "children");
    if (!children.IsDefined() || !children.IsMap()) {
      if (key == "children")
        fail("'" + normalized_ + "' has no children");
      else
        fail("'" + normalized_ + "' has no child node '" + key + "'",
             {"a node's keys are: type, params, weight, enabled, mission, children"});
      return false;
    }
    current_.reset(children);
    if (!node_key) level_ = Level::TreeNodes;
    return true;
  }

  std::optional<std::string> noNode(const std::string& key) {
    std::vector<std::string> names;
    if (current_.IsMap())
      for (auto it = current_.begin(); it != current_.end(); ++it) names.push_back(it->first.Scalar());
    const auto near = nearestNames(key, names);
    std::string under = "/" + normalized_;
    std::replace(under.begin(), under.end(), '.', '/');
    fail("there is no node '" + key + "' under '" + under + "'",
         near.empty() ? std::vector<std::string>{} : std::vector<std::string>{"did you mean " + quotedList(near) + "?"});
    return std::nullopt;
  }

  /// Goes one segment down (next: the following segment, null at the last); sets the value at the last.
  bool step(const std::string& key, const std::string* next, const YAML::Node& value) {
    if (current_.IsSequence()) {
      // More than 9 digits is past any list a configuration holds (and past what stoul may read).
      const std::size_t index = isIndex(key) && key.size() <= 9 ? std::stoul(key) : current_.size();
      if (index >= current_.size()) {
        fail("'" + key + "' is not an index of the list it names (" + std::to_string(current_.size()) + " entries)");
        return false;
      }
      if (!next) {
        current_[index] = value;
      } else {
        YAML::Node down = current_[index];
        current_.reset(down);
      }
      return true;
    }
    if (!current_.IsMap()) {
      fail("'" + key + "' cannot be set: what contains it is not a mapping");
      return false;
    }
    if (!next) {
      current_[key] = value;
      return true;
    }
    if (!child(current_, key).IsDefined() || child(current_, key).IsNull()) {
      if (isIndex(*next)) {
        fail("'" + normalized_ + "' does not exist, so its entry " + *next + " cannot be set");
        return false;
      }
      current_[key] = YAML::Node(YAML::NodeType::Map);
    }
    YAML::Node down = current_[key];
    current_.reset(down);
    return true;
  }

  const std::string& expression_;
  std::vector<Diagnostic>& diagnostics_;
  YAML::Node current_;
  Level level_ = Level::Plain;
  std::string normalized_;  // the path as the validator names it: child nodes without 'children'
};

/// The dotted path split at '.', or nullopt after reporting an empty segment.
std::optional<std::vector<std::string>> segmentsOf(const std::string& path, const std::string& expression,
                                                   std::vector<Diagnostic>& diagnostics) {
  std::vector<std::string> segments;
  std::stringstream stream(path);
  std::string segment;
  while (std::getline(stream, segment, '.')) segments.push_back(segment);
  for (const auto& s : segments)
    if (s.empty()) {
      diagnostics.push_back(Diagnostic{"--set " + expression, "", "", "the path has an empty segment", {}});
      return std::nullopt;
    }
  return segments;
}

}  // namespace

void applyOverride(YAML::Node& root, const std::string& expression, std::vector<Diagnostic>& diagnostics,
                   std::vector<std::pair<std::string, std::string>>& applied) {
  auto fail = [&](const std::string& message) {
    diagnostics.push_back(Diagnostic{"--set " + expression, "", "", message, {}});
  };
  const auto equals = expression.find('=');
  if (equals == std::string::npos || equals == 0) {
    fail("expected PATH=VALUE, for example tree.hand.reach.params.k_p=20");
    return;
  }
  if (equals + 1 == expression.size()) {
    fail("the value is empty; expected PATH=VALUE (write PATH='' for an empty string)");
    return;
  }
  YAML::Node value;
  try {
    value = YAML::Load(expression.substr(equals + 1));
  } catch (const YAML::Exception& problem) {
    fail("the value is not valid YAML: " + problem.msg);
    return;
  }
  const auto segments = segmentsOf(expression.substr(0, equals), expression, diagnostics);
  if (!segments || !root.IsMap()) return;
  OverrideWalk walk(expression, diagnostics);
  if (const auto normalized = walk.apply(root, *segments, value)) applied.emplace_back(*normalized, expression);
}

}  // namespace rmpkit::config
