#include "config/yaml_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "rmpkit/errors.hpp"

namespace rmpkit::config {

YAML::Node child(const YAML::Node& map, const std::string& key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& const_map = map;
  YAML::Node value = const_map[key];
  if (!value.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
  return value;
}

YAML::Node keyOf(const YAML::Node& map, const std::string& key) {
  if (map.IsDefined() && map.IsMap())
    for (auto it = map.begin(); it != map.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->first;
  return map;
}

std::string numberText(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::string describeFound(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return quotedExcerpt(node.Scalar());
    default: return "nothing";
  }
}

std::string documentSizeProblem(std::size_t size, const char* what) {
  if (size <= kMaxDocumentBytes) return "";
  return "the file holds " + std::to_string(size) + " bytes; " + what + " is at most " +
         std::to_string(kMaxDocumentBytes) + " bytes (1 MiB): is it the right file?";
}

bool decimalInteger(const std::string& text) {
  const std::size_t start = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
  if (start == text.size() || text.find_first_not_of("0123456789", start) != std::string::npos) return false;
  return text[start] != '0' || text.size() == start + 1;
}

namespace {

/// Finds an alias inside the value of its own anchor (&t {a: *t}): yaml-cpp builds a node that contains itself, and
/// every walk over it would recurse without end.
class AliasCycleFinder : public YAML::EventHandler {
 public:
  std::optional<Diagnostic> cycle;
  explicit AliasCycleFinder(std::string source) : source_(std::move(source)) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { pending_.reset(); }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override { pending_.reset(); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const Open& open : open_)
      if (open.anchor == anchor && anchor != YAML::NullAnchor && !cycle)
        cycle = Diagnostic{place(mark), "", "",
                           "the alias *" + open.name + " lies inside the value of its own anchor &" + open.name + " (" +
                               place(open.mark) + "): a value cannot contain itself",
                           {}};
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(anchor);
  }
  void OnSequenceEnd() override { open_.pop_back(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(anchor);
  }
  void OnMapEnd() override { open_.pop_back(); }
  void OnAnchor(const YAML::Mark& mark, const std::string& name) override { pending_ = Open{0, name, mark}; }

 private:
  struct Open {
    YAML::anchor_t anchor = YAML::NullAnchor;
    std::string name;
    YAML::Mark mark;
  };
  void open(YAML::anchor_t anchor) {
    Open entry = pending_ ? *pending_ : Open{};
    entry.anchor = anchor;
    open_.push_back(entry);
    pending_.reset();
  }
  std::string place(const YAML::Mark& mark) const {
    return source_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  }
  std::string source_;
  std::vector<Open> open_;
  std::optional<Open> pending_;
};

/// The first line (from 1) up to last_line whose indentation holds a tab, or 0.
int firstTabIndentedLine(const std::string& text, int last_line) {
  int line = 1;
  for (std::size_t start = 0; start < text.size() && line <= last_line; ++line) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::size_t indent_end = text.find_first_not_of(" \t", start);
    if (text.find('\t', start) < std::min(indent_end, end)) return line;
    start = end + 1;
  }
  return 0;
}

/// Throws ConfigError at an alias that lies inside its own anchor's value (see AliasCycleFinder).
void refuseAliasCycles(const std::string& text, const std::string& source) {
  AliasCycleFinder finder(source);
  std::istringstream in(text);
  try {
    YAML::Parser parser(in);
    parser.HandleNextDocument(finder);
  } catch (const YAML::Exception&) {  // YAML::Load reports it, located
    return;
  }
  if (finder.cycle) throw ConfigError({*finder.cycle});
}

}  // namespace

YAML::Node parseDocument(const std::string& text, const std::string& source) {
  if (const std::string problem = documentSizeProblem(text.size(), "a YAML document"); !problem.empty())
    throw ConfigError({Diagnostic{source, "", "", problem, {}}});
  if (const std::size_t bad = firstInvalidUtf8(text); bad != std::string::npos)
    throw ConfigError({Diagnostic{source + ":" + textPosition(text, bad), "", "",
                                  notUtf8Problem(text, bad) + "; YAML is UTF-8 text: is it the right file?", {}}});
  if (text.find('*') != std::string::npos) refuseAliasCycles(text, source);
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& problem) {
    std::vector<std::string> notes;
    if (const int tabbed = firstTabIndentedLine(text, problem.mark.line + 1); tabbed > 0)
      notes.push_back("line " + std::to_string(tabbed) + " is indented with a tab; YAML indents with spaces only");
    throw ConfigError({Diagnostic{source + ":" + std::to_string(problem.mark.line + 1) + ":" +
                                      std::to_string(problem.mark.column + 1),
                                  "", "", "invalid YAML: " + problem.msg, notes}});
  } catch (const YAML::Exception& problem) {
    throw ConfigError({Diagnostic{source, "", "", std::string("invalid YAML: ") + problem.what(), {}}});
  }
}

namespace {

/// Builds the place of every node from the parser's events and records each alias with its anchor.
class AliasScanner : public YAML::EventHandler {
 public:
  std::vector<AliasUse> aliases;

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t anchor) override { leaf(anchor); }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    if (!frames_.empty() && frames_.back().map && frames_.back().expecting_key) {
      frames_.back().key = value;
      frames_.back().expecting_key = false;
      return;
    }
    leaf(anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto place = nextPlace();
    const auto found = anchors_.find(anchor);
    if (place && found != anchors_.end())
      aliases.push_back(
          AliasUse{normalized(*place), *place, mark, found->second.name, found->second.path, found->second.mark});
    advance();
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(false, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(true, anchor);
  }
  void OnMapEnd() override { close(); }
  void OnAnchor(const YAML::Mark& mark, const std::string& name) override { pending_ = Anchor{name, "", mark}; }

 private:
  struct Frame {
    bool map = false;
    std::optional<std::vector<std::string>> path;  ///< nullopt inside a mapping used as a key
    bool expecting_key = true;                     ///< a mapping's next node is a key
    std::string key;                               ///< a mapping's current key
    std::size_t index = 0;                         ///< a sequence's next entry
  };
  struct Anchor {
    std::string name, path;
    YAML::Mark mark;
  };

  /// The place of the node that comes next (nullopt for a key, or inside one).
  std::optional<std::vector<std::string>> nextPlace() const {
    if (frames_.empty()) return std::vector<std::string>{};
    const Frame& parent = frames_.back();
    if (!parent.path || (parent.map && parent.expecting_key)) return std::nullopt;
    std::vector<std::string> place = *parent.path;
    place.push_back(parent.map ? parent.key : std::to_string(parent.index));
    return place;
  }
  /// After a node of the parent: the mapping expects a key again, the sequence its next entry.
  void advance() {
    if (frames_.empty()) return;
    Frame& parent = frames_.back();
    if (parent.map) parent.expecting_key = !parent.expecting_key;
    else ++parent.index;
  }
  void remember(YAML::anchor_t anchor, const std::optional<std::vector<std::string>>& place) {
    if (anchor != YAML::NullAnchor && pending_ && place) anchors_[anchor] = Anchor{pending_->name, normalized(*place), pending_->mark};
    pending_.reset();
  }
  void leaf(YAML::anchor_t anchor) {
    remember(anchor, nextPlace());
    advance();
  }
  void open(bool map, YAML::anchor_t anchor) {
    const auto place = nextPlace();
    remember(anchor, place);
    Frame frame;
    frame.map = map;
    frame.path = place;
    frames_.push_back(frame);
  }
  void close() {
    frames_.pop_back();
    advance();
  }
  /// Dotted, as the validator names places: tree nodes' 'children' left out (tree.hand.reach.params.k_p).
  static std::string normalized(const std::vector<std::string>& place) {
    std::string text;
    bool node_chain = !place.empty() && place[0] == "tree";
    for (std::size_t i = 0; i < place.size(); ++i) {
      if (node_chain && i >= 2 && i % 2 == 0) {
        if (place[i] == "children") continue;
        node_chain = false;
      }
      text += (text.empty() ? "" : ".") + place[i];
    }
    return text;
  }

  std::vector<Frame> frames_;
  std::map<YAML::anchor_t, Anchor> anchors_;
  std::optional<Anchor> pending_;
};

bool under(const std::string& yaml_path, const std::string& place) {
  return yaml_path == place || (yaml_path.size() > place.size() && yaml_path.compare(0, place.size(), place) == 0 &&
                                yaml_path[place.size()] == '.');
}

}  // namespace

std::vector<AliasUse> scanAliases(const std::string& text) {
  AliasScanner scanner;
  std::istringstream in(text);
  try {
    YAML::Parser parser(in);
    parser.HandleNextDocument(scanner);
  } catch (const YAML::Exception&) {  // parseDocument has reported it
  }
  return scanner.aliases;
}

const AliasUse* aliasHolding(const std::vector<AliasUse>& aliases, const std::string& yaml_path) {
  const AliasUse* best = nullptr;
  for (const auto& alias : aliases)
    if (under(yaml_path, alias.path) && (best == nullptr || alias.path.size() > best->path.size())) best = &alias;
  return best;
}

YamlReader::YamlReader(std::string source, std::string base_dir,
                       std::vector<std::pair<std::string, std::string>> overrides)
    : source_(std::move(source)), base_dir_(std::move(base_dir)), overrides_(std::move(overrides)) {}

const std::string* YamlReader::overrideAt(const std::string& yaml_path) const {
  for (const auto& [path, expression] : overrides_)
    if (under(yaml_path, path)) return &expression;
  return nullptr;
}

std::string YamlReader::locate(const YAML::Node& node, const std::string& yaml_path) const {
  if (const std::string* expression = overrideAt(yaml_path)) return "--set " + *expression;
  // Through an alias yaml-cpp's node is the anchor's, with the anchor's place: point at the alias instead, or at the
  // --set that changed the anchor's value.
  const AliasUse* alias = aliasHolding(aliases_, yaml_path);
  if (alias != nullptr)
    if (const std::string* expression = overrideAt(alias->anchor_path + yaml_path.substr(alias->path.size())))
      return "--set " + *expression;
  const YAML::Mark mark = alias ? alias->mark : node.Mark();
  if (mark.line < 0) return source_;
  return source_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

void YamlReader::error(const YAML::Node& at, const std::string& yaml_path, const std::string& path,
                       const std::string& plugin, const std::string& message, std::vector<std::string> notes) {
  const std::string location = locate(at, yaml_path);
  if (const AliasUse* alias = aliasHolding(aliases_, yaml_path); alias && !overrideAt(yaml_path)) {
    auto place = [&](const YAML::Mark& mark) {
      return source_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    };
    const std::string anchor = "the anchor &" + alias->anchor + " (" + place(alias->anchor_mark) + ")";
    notes.push_back(location.rfind("--set ", 0) == 0
                        ? "reached through the alias *" + alias->anchor + " at " + place(alias->mark) + " (" +
                              alias->path + "), whose anchor the --set changed"
                        : "through the alias *" + alias->anchor + ": the value is written at " + place(at.Mark()) +
                              ", under " + anchor);
  }
  diagnostics.push_back(Diagnostic{location, path, plugin, message, std::move(notes)});
}

std::string YamlReader::resolvePath(const std::string& path) const {
  if (path.empty() || std::filesystem::path(path).is_absolute() || base_dir_.empty()) return path;
  return (std::filesystem::path(base_dir_) / path).lexically_normal().string();
}

namespace {

/// The notes for an unknown key: nearest names, then the accepted ones.
std::vector<std::string> keyNotes(const std::string& key, const std::vector<std::string>& accepted, const char* what) {
  const auto near = nearestNames(key, accepted);
  std::vector<std::string> notes;
  if (!near.empty()) notes.push_back("did you mean " + quotedList(near) + "?");
  std::string list;
  for (const auto& name : accepted) list += (list.empty() ? "" : ", ") + name;
  notes.push_back(std::string("accepted ") + what + ": " + (list.empty() ? "none" : list));
  return notes;
}

/// Whether a scalar is written as a number that does not fit: beyond a double (1e400) or, for an integer, beyond a
/// 64-bit integer; such a value is "out of range", not of the wrong type.
bool outOfRange(const YAML::Node& node, bool integer) {
  if (!node.IsScalar() || node.Scalar().empty()) return false;
  const std::string& text = node.Scalar();
  const char* end = text.data() + text.size();
  if (integer) {
    long long parsed = 0;
    const auto [ptr, problem] = std::from_chars(text.data() + (text[0] == '+' ? 1 : 0), end, parsed);
    return ptr == end && problem == std::errc::result_out_of_range;
  }
  char* stop = nullptr;
  errno = 0;
  const double parsed = std::strtod(text.c_str(), &stop);
  return stop == end && errno == ERANGE && std::isinf(parsed);
}

bool scalarNumber(const YAML::Node& node, double* out) {
  if (!node.IsScalar()) return false;
  try {
    *out = node.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

template <typename T>
std::optional<ParamValue> scalarAs(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  try {
    return ParamValue(node.as<T>());
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

}  // namespace

bool YamlReader::checkKeys(const YAML::Node& map, const std::vector<std::string>& accepted,
                           const std::string& yaml_path, const std::string& path, const std::string& plugin,
                           const char* noun, const char* nouns) {
  if (!map.IsMap()) {
    error(map, yaml_path, path, plugin, std::string("expected a mapping; got ") + describeFound(map));
    return false;
  }
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string key_path = yaml_path.empty() ? key : yaml_path + "." + key;
    if (!seen.insert(key).second) {
      error(it->first, key_path, path, plugin, std::string(noun) + " '" + key + "' is given twice");
      continue;
    }
    if (key == "<<" && std::find(accepted.begin(), accepted.end(), key) == accepted.end())
      error(it->first, key_path, path, plugin, "a YAML merge key ('<<') is not read here",
            {"yaml-cpp, the YAML reader of rmpkit, does not merge mappings: write the keys out, or give the whole "
             "value as an alias (key: *anchor)"});
    else if (std::find(accepted.begin(), accepted.end(), key) == accepted.end())
      error(it->first, key_path, path, plugin, std::string("unknown ") + noun + " '" + key + "'",
            keyNotes(key, accepted, nouns));
  }
  return true;
}

std::optional<ParamValue> YamlReader::convertScalar(const YAML::Node& value, const ParamSpec& spec) {
  switch (spec.type()) {
    case ParamType::Number: {
      double number = 0;
      if (!scalarNumber(value, &number)) return std::nullopt;
      return ParamValue(number);
    }
    case ParamType::Integer:
      if (!value.IsScalar() || !decimalInteger(value.Scalar())) return std::nullopt;
      return scalarAs<long long>(value);
    case ParamType::Bool: return scalarAs<bool>(value);
    default:  // String, Enum, Path
      if (!value.IsScalar()) return std::nullopt;
      return ParamValue(value.Scalar());
  }
}

std::optional<ParamValue> YamlReader::convertVector(const YAML::Node& value, const ParamSpec& spec,
                                                    const std::string& yaml_path, const std::string& path,
                                                    const std::string& plugin, const std::string& what) {
  std::vector<double> numbers;
  for (std::size_t i = 0; i < value.size(); ++i) {
    double number = 0;
    if (!scalarNumber(value[i], &number)) {
      error(value[i], yaml_path + "." + std::to_string(i), path, plugin,
            what + " entry " + std::to_string(i) + (outOfRange(value[i], false) ? " is out of range" : " is not a number") +
                "; got " + describeFound(value[i]) + ", expected " + spec.expected());
      return std::nullopt;
    }
    numbers.push_back(number);
  }
  // An entry out of bounds or not finite is pointed at by itself.
  ParamSpec entry(spec.name(), ParamType::Number, "", "");
  if (spec.lowerBound()) entry.min(*spec.lowerBound(), spec.lowerExclusive());
  if (spec.upperBound()) entry.max(*spec.upperBound(), spec.upperExclusive());
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    const std::string complaint = entry.check(numbers[i]);
    if (complaint.empty()) continue;
    error(value[i], yaml_path + "." + std::to_string(i), path, plugin,
          what + " entry " + std::to_string(i) + " " + complaint + "; got " + value[i].Scalar() + ", expected " +
              spec.expected());
    return std::nullopt;
  }
  return ParamValue(numbers);
}

std::optional<ParamValue> YamlReader::convertList(const YAML::Node& value, const ParamSpec& spec,
                                                  const std::string& yaml_path, const std::string& path,
                                                  const std::string& plugin, const std::string& what) {
  std::vector<std::string> texts;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].IsScalar()) {
      error(value[i], yaml_path + "." + std::to_string(i), path, plugin,
            what + " entry " + std::to_string(i) + " is not a string; got " + describeFound(value[i]) + ", expected " +
                spec.expected());
      return std::nullopt;
    }
    texts.push_back(value[i].Scalar());
  }
  return ParamValue(texts);
}

std::optional<ParamValue> YamlReader::convert(const YAML::Node& value, const ParamSpec& spec,
                                              const std::string& yaml_path, const std::string& path,
                                              const std::string& plugin, const char* noun) {
  const std::string what = std::string(noun) + " '" + spec.name() + "'";
  const bool sequence_type = spec.type() == ParamType::Vector || spec.type() == ParamType::List;
  if (sequence_type ? !value.IsSequence() : false) {
    error(value, yaml_path, path, plugin, what + " has the wrong type; got " + describeFound(value) + ", expected " +
                                              spec.expected());
    return std::nullopt;
  }
  std::optional<ParamValue> result =
      spec.type() == ParamType::Vector ? convertVector(value, spec, yaml_path, path, plugin, what)
      : spec.type() == ParamType::List ? convertList(value, spec, yaml_path, path, plugin, what)
                                       : convertScalar(value, spec);
  if (!result) {
    const bool number = spec.type() == ParamType::Number || spec.type() == ParamType::Integer;
    const bool spelling = spec.type() == ParamType::Integer && value.IsScalar() && scalarAs<long long>(value);
    const char* problem = number && outOfRange(value, spec.type() == ParamType::Integer) ? " is out of range"
                          : spelling ? " is not written as a decimal integer"
                                     : " has the wrong type";
    std::vector<std::string> notes;
    if (spelling) notes.push_back(kDecimalIntegerNote);
    if (!sequence_type)
      error(value, yaml_path, path, plugin,
            what + problem + "; got " + describeFound(value) + ", expected " + spec.expected(), notes);
    return std::nullopt;
  }
  const std::string complaint = spec.check(*result);
  if (!complaint.empty()) {
    std::vector<std::string> notes;
    if (spec.type() == ParamType::Enum) {
      const auto near = nearestNames(std::get<std::string>(*result), spec.choices());
      if (!near.empty()) notes.push_back("did you mean " + quotedList(near) + "?");
    }
    const std::string found = spec.type() == ParamType::Enum || spec.type() == ParamType::Vector
                                  ? ParamSpec::format(*result)
                                  : (value.IsScalar() ? value.Scalar() : ParamSpec::format(*result));
    error(value, yaml_path, path, plugin, what + " " + complaint + "; got " + found + ", expected " + spec.expected(),
          notes);
    return std::nullopt;
  }
  if (spec.type() == ParamType::Path) result = resolvePath(std::get<std::string>(*result));
  return result;
}

Parameters YamlReader::validate(const YAML::Node& map, const YAML::Node& owner, const ParamSchema& schema,
                                const std::string& yaml_path, const std::string& path, const std::string& plugin,
                                const char* noun, const char* nouns, bool* ok,
                                const std::vector<std::string>& extra_keys) {
  Parameters parameters(&schema);
  const std::size_t before = diagnostics.size();
  const bool is_map = map.IsDefined() && !map.IsNull() && map.IsMap();
  if (map.IsDefined() && !map.IsNull() && !map.IsMap()) {
    // A section ("simulation") or a list entry ("world.obstacles.0") is named by its path; a key inside a node
    // ("params", "motion") by its name.
    const std::size_t dot = yaml_path.rfind('.');
    const std::string key = dot == std::string::npos ? "" : yaml_path.substr(dot + 1);
    const bool named = !key.empty() && key.find_first_not_of("0123456789") != std::string::npos;
    const std::string what = named ? "'" + key + "' must be a mapping of " : std::string("expected a mapping of ");
    error(map, yaml_path, path, plugin, what + nouns + "; got " + describeFound(map));
    *ok = false;
    return parameters;
  } else if (is_map) {
    std::vector<std::string> accepted = schema.names();
    accepted.insert(accepted.end(), extra_keys.begin(), extra_keys.end());
    checkKeys(map, accepted, yaml_path, path, plugin, noun, nouns);
  }
  for (const auto& spec : schema.specs()) {
    const YAML::Node value = is_map ? child(map, spec.name()) : YAML::Node(YAML::NodeType::Undefined);
    const std::string value_path = yaml_path.empty() ? spec.name() : yaml_path + "." + spec.name();
    if (value.IsDefined() && value.IsNull()) {
      // "eta:" or "eta: ~" is a key without a value, never a request for the default.
      const auto& fallback = spec.defaultValue();
      error(value, value_path, path, plugin,
            std::string(noun) + " '" + spec.name() + "' has no value (null); expected " + spec.expected(),
            {fallback ? "leave the key out for its default, " + ParamSpec::format(*fallback)
                      : std::string(spec.isRequired() ? "it is required" : "leave the key out if it is not wanted")});
    } else if (value.IsDefined()) {
      if (auto converted = convert(value, spec, value_path, path, plugin, noun)) parameters.set(spec.name(), *converted);
    } else if (spec.isRequired()) {
      std::string expected = spec.expected() + (spec.unit().empty() ? "" : " (" + spec.unit() + ")");
      error(is_map ? map : owner, yaml_path, path, plugin,
            std::string("missing required ") + noun + " '" + spec.name() + "'; expected " + expected,
            {spec.name() + ": " + spec.description()});
    } else if (spec.defaultValue()) {
      parameters.set(spec.name(), *spec.defaultValue());
    }
  }
  if (diagnostics.size() != before) *ok = false;
  return parameters;
}

void YamlReader::reportPluginError(const ParameterError& problem, const YAML::Node& params, const YAML::Node& fallback,
                                   const std::string& yaml_path, const std::string& path, const std::string& plugin) {
  std::vector<std::string> notes;
  if (!problem.note().empty()) notes.push_back(problem.note());
  YAML::Node at = fallback;
  std::string at_path = yaml_path;
  const YAML::Node value = problem.parameter().empty() ? YAML::Node(YAML::NodeType::Undefined)
                                                       : child(params, problem.parameter());
  if (value.IsDefined()) {
    at = value;
    at_path = yaml_path + ".params." + problem.parameter();
    if (problem.index() >= 0 && value.IsSequence() && static_cast<std::size_t>(problem.index()) < value.size()) {
      at = value[static_cast<std::size_t>(problem.index())];
      at_path += "." + std::to_string(problem.index());
    }
  }
  const std::string prefix = problem.parameter().empty() ? "" : "parameter '" + problem.parameter() + "': ";
  error(at, at_path, path, plugin, prefix + problem.what(), notes);
}

std::vector<Diagnostic> YamlReader::sorted(const std::vector<std::string>& override_order) const {
  auto rank = [&](const Diagnostic& d) -> std::pair<long, long> {
    if (d.location.rfind("--set ", 0) == 0) {  // in command-line order
      const auto it = std::find(override_order.begin(), override_order.end(), d.location.substr(6));
      return {1L << 40, static_cast<long>(it - override_order.begin())};
    }
    if (d.location.rfind(source_ + ":", 0) != 0) return {-1, 0};
    long line = 0, column = 0;
    std::sscanf(d.location.c_str() + source_.size() + 1, "%ld:%ld", &line, &column);
    return {line, column};
  };
  std::vector<Diagnostic> result = diagnostics;
  std::stable_sort(result.begin(), result.end(), [&](const Diagnostic& a, const Diagnostic& b) { return rank(a) < rank(b); });
  return result;
}

}  // namespace rmpkit::config
