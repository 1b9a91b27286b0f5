// Reading YAML strictly (internal to rmpkit's libraries: the configuration loader and the study reader share it).
// yaml-cpp gives line and column of every node; every read goes through here so that each problem becomes a
// Diagnostic with its place (or the --set override that put the value there), and all of a file's problems are
// collected before anything stops.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "rmpkit/configuration.hpp"
#include "rmpkit/parameters.hpp"

namespace rmpkit::config {

/// map[key] without yaml-cpp's traps: an undefined (but valid) node when map is not a mapping or lacks the key.
YAML::Node child(const YAML::Node& map, const std::string& key);
/// The key node of map[key] (to point at the key itself), or map when absent.
YAML::Node keyOf(const YAML::Node& map, const std::string& key);
/// What a node is, for messages: "nothing", "a list", "a mapping", "'text'".
std::string describeFound(const YAML::Node& node);
/// A number as a message shows it (shortest round text).
std::string numberText(double value);
/// The largest configuration or study file read (bytes): yaml-cpp needs ~250 bytes of memory and ~5 µs per list
/// entry, so a wrong file (a log.csv, a 5-million-entry list) would take minutes and gigabytes before any message.
constexpr std::size_t kMaxDocumentBytes = std::size_t{1} << 20;
/// "the file is N bytes; a ... is at most 1 MiB" when size is over kMaxDocumentBytes, else empty.
std::string documentSizeProblem(std::size_t size, const char* what);
/// The text of a YAML document parsed; throws ConfigError "invalid YAML: ..." at its place, or when the text is
/// longer than kMaxDocumentBytes.
YAML::Node parseDocument(const std::string& text, const std::string& source);

/// Whether an integer is written in decimal: an optional sign, then digits without a leading zero ("0" itself
/// aside). yaml-cpp reads '010' as 8 and '0x10' as 16 (YAML 1.2 reads '010' as 10): other spellings are refused.
bool decimalInteger(const std::string& text);

/// The note of an integer refused by decimalInteger().
inline constexpr const char* kDecimalIntegerNote =
    "integers are written in decimal without leading zeros ('010' is 8 to some YAML readers and 10 to others, "
    "'0x10' is hexadecimal)";

/// Where a document uses an alias (*name): yaml-cpp's node there is the anchor's own, with the anchor's marks.
struct AliasUse {
  std::string path;         ///< the alias's place, as the validator names paths (child nodes without 'children')
  std::vector<std::string> segments;  ///< the alias's place in the document: keys and list indices, 'children' kept
  YAML::Mark mark;          ///< where *name is written
  std::string anchor;       ///< the anchor's name
  std::string anchor_path;  ///< the anchored value's place
  YAML::Mark anchor_mark;   ///< where &name is written
};
/// Every alias of a YAML text, in document order, from the parser's events (the text is valid: parseDocument read it).
std::vector<AliasUse> scanAliases(const std::string& text);
/// The alias whose place holds the value at yaml_path (the longest such), or null.
const AliasUse* aliasHolding(const std::vector<AliasUse>& aliases, const std::string& yaml_path);

/// One file's reader: where messages point, the overrides applied to it, and every diagnostic so far.
class YamlReader {
 public:
  /// Messages name source; relative paths resolve against base_dir; a value under an applied override's path
  /// (normalised path, expression) is located at "--set expression" instead of the file.
  YamlReader(std::string source, std::string base_dir, std::vector<std::pair<std::string, std::string>> overrides = {});

  std::vector<Diagnostic> diagnostics;  ///< every problem found, in the order found

  /// "file:line:col" of a node, or "--set EXPR" if an override put it there, or the file alone.
  std::string locate(const YAML::Node& node, const std::string& yaml_path) const;
  /// Records a problem at a node: yaml_path (dotted, for overrides), the node's tree path, its plugin id.
  void error(const YAML::Node& at, const std::string& yaml_path, const std::string& path, const std::string& plugin,
             const std::string& message, std::vector<std::string> notes = {});
  /// A path from the file, relative to its folder.
  std::string resolvePath(const std::string& path) const;
  /// Checks that a mapping has only accepted keys, each once; returns false (and reports) if it is not a mapping.
  bool checkKeys(const YAML::Node& map, const std::vector<std::string>& accepted, const std::string& yaml_path,
                 const std::string& path, const std::string& plugin, const char* noun, const char* nouns);
  /// Converts one YAML value by a spec (type, bounds, size, choices); on failure reports it and returns nullopt.
  std::optional<ParamValue> convert(const YAML::Node& value, const ParamSpec& spec, const std::string& yaml_path,
                                    const std::string& path, const std::string& plugin, const char* noun);
  /// Validates a mapping against a schema; missing optional values take their defaults. Sets *ok = false on errors.
  /// extra_keys are accepted without a spec (read by the caller).
  Parameters validate(const YAML::Node& map, const YAML::Node& owner, const ParamSchema& schema,
                      const std::string& yaml_path, const std::string& path, const std::string& plugin,
                      const char* noun, const char* nouns, bool* ok, const std::vector<std::string>& extra_keys = {});
  /// Reports an error a plugin's factory raised, at the offending parameter when it names one.
  void reportPluginError(const ParameterError& problem, const YAML::Node& params, const YAML::Node& fallback,
                         const std::string& yaml_path, const std::string& path, const std::string& plugin);
  /// The diagnostics in file order (line, then column); file-level ones first, command-line overrides last in
  /// the order given.
  std::vector<Diagnostic> sorted(const std::vector<std::string>& override_order) const;

  const std::string& source() const { return source_; }
  /// The document's aliases (scanAliases): a value reached through one is located at the alias, with a note.
  void setAliases(std::vector<AliasUse> aliases) { aliases_ = std::move(aliases); }

 private:
  std::optional<ParamValue> convertScalar(const YAML::Node& value, const ParamSpec& spec);
  std::optional<ParamValue> convertVector(const YAML::Node& value, const ParamSpec& spec, const std::string& yaml_path,
                                          const std::string& path, const std::string& plugin, const std::string& what);
  std::optional<ParamValue> convertList(const YAML::Node& value, const ParamSpec& spec, const std::string& yaml_path,
                                        const std::string& path, const std::string& plugin, const std::string& what);
  /// The --set expression that put the value at yaml_path there, or null.
  const std::string* overrideAt(const std::string& yaml_path) const;

  std::vector<AliasUse> aliases_;
  std::string source_;
  std::string base_dir_;
  std::vector<std::pair<std::string, std::string>> overrides_;
};

}  // namespace rmpkit::config
