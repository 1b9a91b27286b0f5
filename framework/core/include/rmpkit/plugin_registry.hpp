// Finds, loads and keeps plugin libraries (Boost.DLL); creates plugin objects that keep their library loaded.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rmpkit/plugin.hpp"

namespace rmpkit {

/// A plugin library could not be loaded; what() has one line per problem, each naming the file.
class PluginLoadError : public Error {
 public:
  explicit PluginLoadError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

/// One id the registry knows.
struct RegisteredPlugin {
  const PluginEntry* entry = nullptr;       ///< lives in the library's manifest
  ParamSchema schema;                       ///< entry->schema(), evaluated once
  std::string library_path;                 ///< the file it came from
  std::shared_ptr<const void> library;      ///< keeps the library mapped
};

/// The prefix every id of a kind starts with: "rmp/" (leaf policy), "map/" (task map), "adapter/", "input/".
const char* pluginKindPrefix(PluginKind kind);
/// The kinds whose prefix the id starts with: one kind, or every kind for an id with another prefix ("test/x").
std::vector<PluginKind> pluginKindsOfId(const std::string& id);

/// A directory or library file the registry looked in for plugins, and why.
struct PluginSearchEntry {
  enum class Origin {
    Builtin,      ///< rmpkit's own plugin folder, next to librmpkit (loadDefaults)
    Environment,  ///< a directory of RMPKIT_PLUGIN_PATH (loadDefaults)
    Given,        ///< given to loadDirectory() or loadLibrary(): a configuration's plugins: list, --plugin-dir
    Program       ///< loaded by the program for its own plugins (the Python module's py/ ids): not named in notes
  };
  std::string path;  ///< as given (the built-in folder: absolute)
  Origin origin = Origin::Given;
};

/// All loaded plugin libraries and the ids they register.
class PluginRegistry {
 public:
  /// The directories searched by default: the plugin folder next to librmpkit (build tree or install),
  /// then every directory of RMPKIT_PLUGIN_PATH (':'-separated).
  static std::vector<std::string> defaultDirectories();

  /// Loads every file named rmpkit_*.so in a directory (a missing directory is an error). Throws PluginLoadError
  /// with every problem after loading all the files that work.
  void loadDirectory(const std::string& directory);
  /// Loads one library file. Throws PluginLoadError: missing file, not a plugin, missing symbol, ABI mismatch,
  /// duplicate id, an id whose kind prefix (rmp/, map/, adapter/, input/) is not its kind's. Loading the same file
  /// twice is a no-op. The origin says who asked for it (for unknownIdNotes()).
  void loadLibrary(const std::string& path, PluginSearchEntry::Origin origin = PluginSearchEntry::Origin::Given);
  /// loadDirectory() for each default directory that exists; the RMPKIT_PLUGIN_PATH ones must exist. Never throws
  /// for a library that fails: it loads every other one and lists the failure in loadProblems().
  void loadDefaults();
  /// What loadDefaults() could not load, one "FILE: error: ..." per problem (a missing RMPKIT_PLUGIN_PATH directory,
  /// a library that does not load or whose plugins are malformed): callers print these as warnings.
  const std::vector<std::string>& loadProblems() const { return load_problems_; }

  /// The plugin with this id, or null.
  const RegisteredPlugin* find(const std::string& id) const;
  /// Every id, sorted.
  std::vector<std::string> ids() const;
  /// Every id of one kind, sorted.
  std::vector<std::string> ids(PluginKind kind) const;
  /// Loaded library files, in load order.
  const std::vector<std::string>& libraries() const { return library_paths_; }
  /// Every directory and file the registry was asked to search, in order (also those that failed).
  const std::vector<PluginSearchEntry>& searched() const { return searched_; }
  /// Notes for a plugin id no loaded library registers: the two ways to load another library (a configuration's
  /// plugins: list, RMPKIT_PLUGIN_PATH) and where this registry looked. Build-independent text: the built-in folder
  /// is named by its place beside librmpkit, the others as given.
  std::vector<std::string> unknownIdNotes(const std::string& id) const;

  /// Creates a plugin object of the given id and kind; the object keeps its library loaded.
  /// Throws Error for an unknown id or the wrong kind, and whatever std::exception the plugin's constructor throws
  /// (anything else it throws becomes an Error naming the plugin and its library).
  std::shared_ptr<const LeafPolicy> createLeaf(const std::string& id, const PluginContext& context) const;
  std::shared_ptr<const TaskMap> createTaskMap(const std::string& id, const PluginContext& context) const;
  std::shared_ptr<const Adapter> createAdapter(const std::string& id, const PluginContext& context) const;
  std::shared_ptr<const InputSource> createInputSource(const std::string& id, const PluginContext& context) const;

 private:
  const RegisteredPlugin& require(const std::string& id, PluginKind kind) const;
  void searchDirectory(const std::string& directory);
  void loadFile(const std::string& path);
  void record(const std::string& path, PluginSearchEntry::Origin origin);
  std::map<std::string, RegisteredPlugin> plugins_;
  std::vector<std::string> library_paths_;
  std::vector<PluginSearchEntry> searched_;
  std::vector<std::string> load_problems_;
  std::vector<std::string> unnamed_libraries_;  // .so files in searched folders not named rmpkit_*.so (not loaded)
};

}  // namespace rmpkit
