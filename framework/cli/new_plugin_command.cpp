// `rmpkit new-plugin NAME [--kind leaf|map|adapter|input] [--dir DIR]`: a plugin folder that builds against the
// installed rmpkit and passes its tests as created: CMakeLists.txt, the plugin (a leaf policy rmp/NAME, a task map
// map/NAME, an adapter adapter/NAME or an input source input/NAME), its tests, a README, a point robot and a
// configuration that loads the plugin and runs it. The templates are in templates/.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli.hpp"
#include "rmpkit/plugin_registry.hpp"
#include "templates/adapter.hpp"
#include "templates/input.hpp"
#include "templates/leaf.hpp"
#include "templates/map.hpp"

namespace rmpkit::cli {
namespace {

constexpr const char* kUsage =
    "usage: rmpkit new-plugin NAME [--kind leaf|map|adapter|input] [--dir DIR]\n"
    "  writes the plugin folder DIR/NAME (DIR: .): a leaf policy rmp/NAME (the default), a task map map/NAME,\n"
    "  an adapter adapter/NAME or an input source input/NAME, with its tests, README and a configuration\n";

/// Every kind's templates, in the order the usage lists them.
const std::vector<templates::Kind>& kinds() {
  static const std::vector<templates::Kind> all = {templates::leafKind(), templates::mapKind(),
                                                   templates::adapterKind(), templates::inputKind()};
  return all;
}

/// The template with @BUILD@ (the README's build steps), then every @NAME@, @ID@ and @CLASS@ replaced.
std::string fill(std::string text, const std::string& name, const std::string& id, const std::string& class_name) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"@BUILD@", templates::kBuildSteps},
                                   {"@NAME@", name}, {"@ID@", id}, {"@CLASS@", class_name}})
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
      text.replace(at, key.size(), value);
  return text;
}

/// "keep_out" with suffix "Leaf" -> "KeepOutLeaf".
std::string className(const std::string& name, const std::string& suffix) {
  std::string result;
  bool upper = true;
  for (char c : name) {
    if (c == '_') {
      upper = true;
      continue;
    }
    result += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return result + suffix;
}

/// Empty if the name can be a plugin (folder, library rmpkit_NAME, id PREFIX/NAME), else why not.
std::string nameProblem(const std::string& name) {
  const std::string rule = "a plugin name is lower-case letters, digits and underscores, starting with a letter "
                           "(e.g. keep_out_box)";
  if (name.empty()) return "the plugin name is empty; " + rule;
  if (name.size() > 40) return "the plugin name '" + name + "' is longer than 40 characters";
  if (!(name[0] >= 'a' && name[0] <= 'z'))
    return "the plugin name '" + name + "' does not start with a lower-case letter; " + rule;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
      return "the plugin name '" + name + "' contains '" + std::string(1, c) + "'; " + rule;
  if (name.back() == '_' || name.find("__") != std::string::npos)
    return "the plugin name '" + name + "' has a trailing or doubled underscore; " + rule;
  return {};
}

/// The kind named by --kind; throws UsageError naming the kinds for any other word.
const templates::Kind& kindNamed(const std::string& word) {
  for (const auto& kind : kinds())
    if (word == kind.name) return kind;
  throw UsageError("unknown plugin kind '" + word + "'; expected leaf, map, adapter or input\n" + kUsage);
}

/// Throws UsageError if a loaded plugin already has the id (a broken library elsewhere does not stop a new plugin).
void checkIdIsFree(const std::string& id) {
  PluginRegistry registry;
  registry.loadDefaults();
  if (const RegisteredPlugin* taken = registry.find(id))
    throw UsageError("the plugin id '" + id + "' is already registered (" + taken->library_path +
                     "); choose another name");
}

void writeFile(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error("cannot write '" + file.string() + "'");
}

}  // namespace

int runNewPluginCommand(const std::vector<std::string>& args) {
  std::string name, dir = ".";
  const templates::Kind* kind = nullptr;
  bool have_name = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value\n" + kUsage);
      return args[++i];
    };
    if (arg == "--dir") {
      dir = value();
    } else if (arg == "--kind") {
      kind = &kindNamed(value());  // given once: main() refuses repeated options
    } else if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return kExitOk;
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'\n" + kUsage);
    } else if (have_name) {
      throw UsageError("one plugin name expected, got '" + name + "' and '" + arg + "'\n" + kUsage);
    } else {
      name = arg;
      have_name = true;
    }
  }
  if (!have_name) throw UsageError("missing plugin name\n" + std::string(kUsage));
  if (const std::string problem = nameProblem(name); !problem.empty()) throw UsageError(problem);
  if (kind == nullptr) kind = &kinds().front();
  const std::string id = kind->prefix + name;
  checkIdIsFree(id);
  const std::filesystem::path folder = std::filesystem::path(dir) / name;
  std::error_code error;
  if (std::filesystem::exists(folder, error))
    throw UsageError("'" + folder.string() + "' already exists; choose another name or --dir");
  if (!std::filesystem::create_directories(folder, error))
    throw UsageError("cannot create '" + folder.string() + "': " + error.message());
  const std::string class_name = className(name, kind->class_suffix);
  std::string listed;
  for (const auto& file : kind->files) {
    const std::string file_name = fill(file.name, name, id, class_name);
    writeFile(folder / file_name, fill(file.text, name, id, class_name));
    listed += " " + file_name;
  }
  std::cout << "wrote " << folder.string() << "/ (" << pluginKindName(pluginKindsOfId(id).front()) << " " << id
            << "):" << listed << "\n"
            << "next: cmake -S " << folder.string() << " -B " << (folder / "build").string()
            << " -DCMAKE_PREFIX_PATH=<rmpkit prefix> && cmake --build " << (folder / "build").string() << "\n";
  return kExitOk;
}

}  // namespace rmpkit::cli
