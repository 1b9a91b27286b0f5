#include "rmpkit/plugin_registry.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include "plugin_kind_article.hpp"

namespace rmpkit {

const char* pluginKindName(PluginKind kind) {
  switch (kind) {
    case PluginKind::LeafPolicy: return "leaf policy";
    case PluginKind::TaskMap: return "task map";
    case PluginKind::Adapter: return "adapter";
    case PluginKind::InputSource: return "input source";
  }
  return "unknown";
}

const char* pluginKindPrefix(PluginKind kind) {
  switch (kind) {
    case PluginKind::LeafPolicy: return "rmp/";
    case PluginKind::TaskMap: return "map/";
    case PluginKind::Adapter: return "adapter/";
    case PluginKind::InputSource: return "input/";
  }
  return "";
}

std::vector<PluginKind> pluginKindsOfId(const std::string& id) {
  const std::vector<PluginKind> all = {PluginKind::LeafPolicy, PluginKind::TaskMap, PluginKind::Adapter,
                                       PluginKind::InputSource};
  for (PluginKind kind : all)
    if (id.rfind(pluginKindPrefix(kind), 0) == 0) return {kind};
  return all;
}

namespace {
std::string joinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += (text.empty() ? "" : "\n") + line;
  return text;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

/// Why an entry's id does not fit its kind (an id with another kind's prefix), or empty.
std::string prefixProblem(const PluginEntry& entry) {
  const std::vector<PluginKind> kinds = pluginKindsOfId(entry.id);
  if (kinds.size() != 1 || kinds[0] == entry.kind) return {};
  return "plugin id '" + entry.id + "' starts with '" + pluginKindPrefix(kinds[0]) + "', the prefix of " +
         pluginKindWithArticle(kinds[0]) + ", but it is registered as " + pluginKindWithArticle(entry.kind) +
         "\n  note: " + pluginKindWithArticle(entry.kind) + "'s id starts with '" + pluginKindPrefix(entry.kind) + "'";
}
}  // namespace

PluginLoadError::PluginLoadError(std::vector<std::string> problems)
    : Error(joinLines(problems)), problems_(std::move(problems)) {}

std::vector<std::string> PluginRegistry::defaultDirectories() {
  std::vector<std::string> directories;
  // librmpkit lives in <prefix>/lib; its plugins in <prefix>/lib/rmpkit/plugins (build tree and install alike).
  const std::filesystem::path library = boost::dll::this_line_location().native();
  directories.push_back((library.parent_path() / "rmpkit" / "plugins").string());
  if (const char* extra = std::getenv("RMPKIT_PLUGIN_PATH")) {
    std::stringstream stream(extra);
    std::string directory;
    while (std::getline(stream, directory, ':'))
      if (!directory.empty()) directories.push_back(directory);
  }
  return directories;
}

void PluginRegistry::loadDefaults() {
  const auto directories = defaultDirectories();
  for (std::size_t i = 0; i < directories.size(); ++i) {
    std::error_code error;
    record(directories[i], i == 0 ? PluginSearchEntry::Origin::Builtin : PluginSearchEntry::Origin::Environment);
    if (i == 0 && !std::filesystem::is_directory(directories[i], error)) continue;  // no in-tree plugins built
    try {
      searchDirectory(directories[i]);
    } catch (const PluginLoadError& load_error) {
      for (const auto& problem : load_error.problems())
        load_problems_.push_back(i == 0 ? problem : problem + " (from RMPKIT_PLUGIN_PATH)");
    }
  }
}

void PluginRegistry::record(const std::string& path, PluginSearchEntry::Origin origin) {
  for (const auto& entry : searched_)
    if (entry.path == path && entry.origin == origin) return;
  searched_.push_back(PluginSearchEntry{path, origin});
}

void PluginRegistry::loadDirectory(const std::string& directory) {
  record(directory, PluginSearchEntry::Origin::Given);
  searchDirectory(directory);
}

void PluginRegistry::loadLibrary(const std::string& path, PluginSearchEntry::Origin origin) {
  record(path, origin);
  loadFile(path);
}

void PluginRegistry::searchDirectory(const std::string& directory) {
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error))
    throw PluginLoadError({directory + ": error: plugin directory does not exist"});
  std::vector<std::string> files;
  for (const auto& item : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = item.path().filename().string();
    if (item.path().extension() != ".so") continue;
    if (name.rfind("rmpkit_", 0) == 0)
      files.push_back(item.path().string());
    else if (std::find(unnamed_libraries_.begin(), unnamed_libraries_.end(), item.path().string()) ==
             unnamed_libraries_.end())
      unnamed_libraries_.push_back(item.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::string> problems;
  for (const auto& file : files) {
    try {
      loadFile(file);
    } catch (const PluginLoadError& load_error) {
      problems.insert(problems.end(), load_error.problems().begin(), load_error.problems().end());
    }
  }
  if (!problems.empty()) throw PluginLoadError(problems);
}

void PluginRegistry::loadFile(const std::string& path_text) {
  std::error_code error;
  std::filesystem::path path(path_text);
  if (!std::filesystem::exists(path, error))
    throw PluginLoadError({path_text + ": error: cannot load plugin library: the file does not exist"});
  // Boost.DLL resolves a bare relative name against the working directory only when it is absolute; make it so.
  path = std::filesystem::canonical(path, error);
  const std::string canonical = path.string();
  if (std::find(library_paths_.begin(), library_paths_.end(), canonical) != library_paths_.end()) return;

  auto library = std::make_shared<boost::dll::shared_library>();
  try {
    library->load(boost::dll::fs::path(canonical), boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& load_error) {
    throw PluginLoadError({path_text + ": error: cannot load plugin library: " + load_error.what()});
  }
  const bool has_abi = library->has(RMPKIT_PLUGIN_ABI_SYMBOL);
  const bool has_manifest = library->has(RMPKIT_PLUGIN_MANIFEST_SYMBOL);
  if (!has_abi && !has_manifest)
    throw PluginLoadError({path_text + ": error: not an rmpkit plugin library: it exports neither '" +
                           RMPKIT_PLUGIN_ABI_SYMBOL + "' nor '" + RMPKIT_PLUGIN_MANIFEST_SYMBOL +
                           "'\n  note: a plugin library registers its plugins with RMPKIT_PLUGIN_LIBRARY(...)"});
  if (!has_abi || !has_manifest)
    throw PluginLoadError({path_text + ": error: plugin library exports '" +
                           std::string(has_abi ? RMPKIT_PLUGIN_ABI_SYMBOL : RMPKIT_PLUGIN_MANIFEST_SYMBOL) +
                           "' but not '" + (has_abi ? RMPKIT_PLUGIN_MANIFEST_SYMBOL : RMPKIT_PLUGIN_ABI_SYMBOL) +
                           "'\n  note: register plugins with RMPKIT_PLUGIN_LIBRARY(...) from <rmpkit/plugin.hpp>"});
  const int abi = library->get<int()>(RMPKIT_PLUGIN_ABI_SYMBOL)();
  if (abi != kPluginAbiVersion)
    throw PluginLoadError({path_text + ": error: plugin ABI version " + std::to_string(abi) + ", but this rmpkit has " +
                           std::to_string(kPluginAbiVersion) + "\n  note: rebuild the plugin against this rmpkit"});
  const PluginManifest* manifest = library->get<const PluginManifest*()>(RMPKIT_PLUGIN_MANIFEST_SYMBOL)();
  std::vector<std::string> problems;
  std::shared_ptr<const void> handle = library;
  std::vector<std::string> seen;
  for (const auto& entry : manifest->entries) {
    if (auto existing = plugins_.find(entry.id); existing != plugins_.end()) {
      problems.push_back(path_text + ": error: plugin id '" + entry.id + "' is already registered by " +
                         existing->second.library_path);
      continue;
    }
    if (std::find(seen.begin(), seen.end(), entry.id) != seen.end()) {
      problems.push_back(path_text + ": error: plugin id '" + entry.id + "' is registered twice in this library");
      continue;
    }
    seen.push_back(entry.id);
    if (const std::string problem = prefixProblem(entry); !problem.empty())
      problems.push_back(path_text + ": error: " + problem);
  }
  // The schemas are the plugins' own code: one that throws (a parameter declared twice, say) refuses its library.
  std::vector<ParamSchema> schemas;
  for (const auto& entry : manifest->entries) {
    try {
      schemas.push_back(entry.schema());
    } catch (const std::exception& problem) {
      std::string what = problem.what();
      if (what.rfind("error: ", 0) == 0) what.erase(0, 7);  // rmpkit's own errors start so; said once here
      problems.push_back(path_text + ": error: plugin '" + entry.id + "': its parameter schema is malformed: " + what);
    } catch (...) {
      problems.push_back(path_text + ": error: plugin '" + entry.id + "': building its parameter schema threw a "
                         "value that is not a std::exception");
    }
  }
  if (!problems.empty()) throw PluginLoadError(problems);
  for (std::size_t k = 0; k < manifest->entries.size(); ++k) {
    const auto& entry = manifest->entries[k];
    RegisteredPlugin plugin;
    plugin.entry = &entry;
    plugin.schema = std::move(schemas[k]);
    plugin.library_path = canonical;
    plugin.library = handle;
    plugins_.emplace(entry.id, std::move(plugin));
  }
  library_paths_.push_back(canonical);
}

std::vector<std::string> PluginRegistry::unknownIdNotes(const std::string& id) const {
  std::vector<std::string> environment, given;
  bool builtin = false;
  for (const auto& entry : searched_) {
    if (entry.origin == PluginSearchEntry::Origin::Builtin) builtin = true;
    else if (entry.origin != PluginSearchEntry::Origin::Program)
      (entry.origin == PluginSearchEntry::Origin::Environment ? environment : given).push_back(entry.path);
  }
  std::string where = builtin ? "rmpkit's plugin folder (rmpkit/plugins beside librmpkit); " : "";
  where += environment.empty() ? "RMPKIT_PLUGIN_PATH: not set" : "RMPKIT_PLUGIN_PATH: " + joined(environment);
  where += given.empty() ? "; no 'plugins:' list" : "; 'plugins:' list: " + joined(given);
  std::vector<std::string> notes = {"'" + id + "' may come from a library that is not on the configuration's "
                                    "'plugins:' list or on RMPKIT_PLUGIN_PATH (':'-separated directories): add its "
                                    "file or folder to either",
                                    "searched: " + where};
  for (const auto& problem : load_problems_) notes.push_back("skipped, so its plugins are missing: " + problem);
  for (const auto& library : unnamed_libraries_)
    notes.push_back("not loaded: " + library + " (a folder's plugin libraries are the files named rmpkit_*.so; "
                    "rename it, or name the file itself on the 'plugins:' list)");
  return notes;
}

const RegisteredPlugin* PluginRegistry::find(const std::string& id) const {
  auto it = plugins_.find(id);
  return it == plugins_.end() ? nullptr : &it->second;
}

std::vector<std::string> PluginRegistry::ids() const {
  std::vector<std::string> result;
  for (const auto& [id, plugin] : plugins_) result.push_back(id);
  return result;
}

std::vector<std::string> PluginRegistry::ids(PluginKind kind) const {
  std::vector<std::string> result;
  for (const auto& [id, plugin] : plugins_)
    if (plugin.entry->kind == kind) result.push_back(id);
  return result;
}

const RegisteredPlugin& PluginRegistry::require(const std::string& id, PluginKind kind) const {
  const RegisteredPlugin* plugin = find(id);
  if (plugin == nullptr) throw Error("error: unknown plugin id '" + id + "'" + suggestionNote(id, ids(kind), "known ids"));
  if (plugin->entry->kind != kind)
    throw Error("error: plugin '" + id + "' is " + pluginKindWithArticle(plugin->entry->kind) + ", expected " +
                pluginKindWithArticle(kind));
  return *plugin;
}

namespace {
// The object as its kind's interface; the deleter runs the plugin's destructor, then drops the library reference it
// holds (in that order).
template <typename T>
std::shared_ptr<const T> createAs(const RegisteredPlugin& plugin, const PluginContext& context) {
  Plugin* object = nullptr;
  try {
    object = plugin.entry->create(context);
  } catch (const std::exception&) {
    throw;
  } catch (...) {
    throw Error(plugin.library_path + ": error: plugin '" + plugin.entry->id + "': its constructor threw a value "
                "that is not a std::exception");
  }
  T* typed = dynamic_cast<T*>(object);
  if (typed == nullptr) {
    delete object;
    throw Error(plugin.library_path + ": error: plugin '" + plugin.entry->id + "' is registered as " +
                pluginKindWithArticle(plugin.entry->kind) + " but its factory made another kind of object");
  }
  const std::shared_ptr<const void> library = plugin.library;
  return std::shared_ptr<const T>(typed, [library, object](const T*) { delete object; });
}
}  // namespace

std::shared_ptr<const LeafPolicy> PluginRegistry::createLeaf(const std::string& id, const PluginContext& context) const {
  return createAs<LeafPolicy>(require(id, PluginKind::LeafPolicy), context);
}

std::shared_ptr<const TaskMap> PluginRegistry::createTaskMap(const std::string& id, const PluginContext& context) const {
  return createAs<TaskMap>(require(id, PluginKind::TaskMap), context);
}

std::shared_ptr<const Adapter> PluginRegistry::createAdapter(const std::string& id, const PluginContext& context) const {
  return createAs<Adapter>(require(id, PluginKind::Adapter), context);
}

std::shared_ptr<const InputSource> PluginRegistry::createInputSource(const std::string& id,
                                                                     const PluginContext& context) const {
  return createAs<InputSource>(require(id, PluginKind::InputSource), context);
}

}  // namespace rmpkit
