// The plugin loader: discovery without environment, every failure by its message, library lifetime.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "rmpkit/controller.hpp"
#include "rmpkit/plugin_registry.hpp"
#include "support/plugin_test.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

std::string testPlugin(const std::string& name) { return std::string(RMPKIT_TEST_PLUGIN_DIR) + "/rmpkit_" + name + ".so"; }

bool isMapped(const std::string& path) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find(path) != std::string::npos) return true;
  return false;
}

std::string loadError(PluginRegistry& registry, const std::string& path) {
  try {
    registry.loadLibrary(path);
  } catch (const PluginLoadError& error) {
    return error.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("the in-tree plugins are found with no environment variable set", "[plugins]") {
  unsetenv("RMPKIT_PLUGIN_PATH");
  PluginRegistry registry;
  registry.loadDefaults();
  for (const char* id : {"map/identity", "map/joint_subset", "map/link_point", "rmp/damping", "rmp/spring_damper"})
    CHECK(registry.find(id) != nullptr);
  for (const auto& id : registry.ids(PluginKind::LeafPolicy)) CHECK(registry.find(id)->entry->kind == PluginKind::LeafPolicy);
  for (const auto& id : registry.ids(PluginKind::TaskMap)) CHECK(registry.find(id)->entry->kind == PluginKind::TaskMap);
  CHECK(registry.find("test/switch_weights") == nullptr);  // test plugins live elsewhere
}

TEST_CASE("RMPKIT_PLUGIN_PATH adds directories", "[plugins]") {
  const auto folder = std::filesystem::temp_directory_path() / ("rmpkit_plugin_path_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  std::filesystem::copy_file(testPlugin("test_kinds"), folder / "rmpkit_test_kinds.so",
                             std::filesystem::copy_options::overwrite_existing);
  setenv("RMPKIT_PLUGIN_PATH", ("/nonexistent/rmpkit:" + folder.string()).c_str(), 1);
  PluginRegistry registry;
  registry.loadDefaults();  // a missing directory is reported, and the others still load
  CHECK(registry.loadProblems() ==
        std::vector<std::string>{"/nonexistent/rmpkit: error: plugin directory does not exist (from RMPKIT_PLUGIN_PATH)"});
  CHECK(registry.find("test/switch_weights") != nullptr);  // the good directory still loaded
  CHECK(registry.find("rmp/damping") != nullptr);
  unsetenv("RMPKIT_PLUGIN_PATH");
  std::filesystem::remove_all(folder);
}

TEST_CASE("a missing plugin file is named", "[plugins]") {
  PluginRegistry registry;
  CHECK(loadError(registry, "/nonexistent/rmpkit_x.so") ==
        "/nonexistent/rmpkit_x.so: error: cannot load plugin library: the file does not exist");
}

TEST_CASE("a library that is not a plugin is named, with a hint", "[plugins]") {
  PluginRegistry registry;
  const std::string path = testPlugin("not_a_plugin");
  CHECK(loadError(registry, path) ==
        path + ": error: not an rmpkit plugin library: it exports neither 'rmpkit_plugin_abi_version' nor "
               "'rmpkit_plugin_manifest'\n  note: a plugin library registers its plugins with RMPKIT_PLUGIN_LIBRARY(...)");
}

TEST_CASE("a file that is not a shared library at all is named", "[plugins]") {
  const auto path = std::filesystem::temp_directory_path() / ("rmpkit_text_" + std::to_string(::getpid()) + ".so");
  std::ofstream(path) << "not an ELF file\n";
  PluginRegistry registry;
  CHECK_THAT(loadError(registry, path.string()),
             Catch::StartsWith(path.string() + ": error: cannot load plugin library: "));
  std::filesystem::remove(path);
}

TEST_CASE("a library with the ABI symbol but no manifest is named", "[plugins]") {
  PluginRegistry registry;
  const std::string path = testPlugin("missing_manifest");
  CHECK(loadError(registry, path) ==
        path + ": error: plugin library exports 'rmpkit_plugin_abi_version' but not 'rmpkit_plugin_manifest'\n"
               "  note: register plugins with RMPKIT_PLUGIN_LIBRARY(...) from <rmpkit/plugin.hpp>");
}

TEST_CASE("a library built for another ABI version is refused", "[plugins]") {
  PluginRegistry registry;
  const std::string path = testPlugin("abi_mismatch");
  REQUIRE(kPluginAbiVersion == 6);
  CHECK(loadError(registry, path) ==
        path + ": error: plugin ABI version 999, but this rmpkit has 6\n  note: rebuild the plugin against this rmpkit");
  CHECK(registry.find("test/old_abi") == nullptr);
  CHECK(registry.libraries().empty());
}

TEST_CASE("an id with another kind's prefix is a load error naming the file, the id, its kind and the prefix",
          "[plugins]") {
  PluginRegistry registry;
  const std::string path = testPlugin("wrong_prefix");
  CHECK(loadError(registry, path) ==
        path + ": error: plugin id 'map/misnamed_leaf' starts with 'map/', the prefix of a task map, but it is registered "
               "as a leaf policy\n  note: a leaf policy's id starts with 'rmp/'\n" +
        path + ": error: plugin id 'adapter/misnamed_input' starts with 'adapter/', the prefix of an adapter, but it is "
               "registered as an input source\n  note: an input source's id starts with 'input/'");
  CHECK(registry.find("map/misnamed_leaf") == nullptr);  // nothing of the library is registered
  CHECK(registry.find("adapter/misnamed_input") == nullptr);
  CHECK(registry.libraries().empty());
}

TEST_CASE("every in-tree and test plugin's id fits its kind", "[plugins]") {
  PluginRegistry registry;
  registry.loadDefaults();
  registry.loadLibrary(testPlugin("test_kinds"));
  REQUIRE(registry.ids().size() > 20);
  for (const auto& id : registry.ids()) {
    INFO(id << " from " << registry.find(id)->library_path);
    const PluginKind kind = registry.find(id)->entry->kind;
    const bool test_plugin = id.rfind("test/", 0) == 0;  // the test plugins' own prefix, of no kind
    CHECK((test_plugin || id.rfind(pluginKindPrefix(kind), 0) == 0));
    CHECK(pluginKindsOfId(id) == (test_plugin ? std::vector<PluginKind>{PluginKind::LeafPolicy, PluginKind::TaskMap,
                                                                         PluginKind::Adapter, PluginKind::InputSource}
                                              : std::vector<PluginKind>{kind}));
  }
}

TEST_CASE("a library whose schema is malformed is refused by file and plugin, and the others still load", "[plugins]") {
  const std::string path = testPlugin("malformed_schema");
  PluginRegistry registry;
  CHECK(loadError(registry, path) == path + ": error: plugin 'rmp/twice_declared': its parameter schema is malformed: "
                                            "parameter 'eta' is declared twice in one schema");
  CHECK(registry.find("rmp/twice_declared") == nullptr);
  // On RMPKIT_PLUGIN_PATH it is skipped with that reason; every other plugin loads, and its id's notes say why.
  const auto folder = std::filesystem::temp_directory_path() / ("rmpkit_malformed_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  std::filesystem::copy_file(path, folder / "rmpkit_malformed_schema.so", std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(testPlugin("test_kinds"), folder / "rmpkit_test_kinds.so",
                             std::filesystem::copy_options::overwrite_existing);
  setenv("RMPKIT_PLUGIN_PATH", folder.string().c_str(), 1);
  PluginRegistry defaults;
  defaults.loadDefaults();
  unsetenv("RMPKIT_PLUGIN_PATH");
  const std::string copy = (folder / "rmpkit_malformed_schema.so").string();
  const std::string problem = copy + ": error: plugin 'rmp/twice_declared': its parameter schema is malformed: "
                                     "parameter 'eta' is declared twice in one schema (from RMPKIT_PLUGIN_PATH)";
  CHECK(defaults.loadProblems() == std::vector<std::string>{problem});
  CHECK(defaults.find("rmp/damping") != nullptr);
  CHECK(defaults.find("test/nan_after") != nullptr);
  CHECK(defaults.unknownIdNotes("rmp/twice_declared").back() == "skipped, so its plugins are missing: " + problem);
  std::filesystem::remove_all(folder);
}

TEST_CASE("a plugin constructor that throws a non-std::exception gives an error naming the plugin", "[plugins]") {
  PluginRegistry registry;
  registry.loadLibrary(testPlugin("test_kinds"));
  const Parameters none = parseParameters("{}", registry.find("test/constructor_throws_int")->schema, "p.yaml");
  const ParentSpace space{3, 3, false, nullptr};
  REQUIRE_THROWS_WITH(registry.createLeaf("test/constructor_throws_int", PluginContext{none, space, nullptr, "/tree/x", 0}),
                      registry.find("test/constructor_throws_int")->library_path +
                          ": error: plugin 'test/constructor_throws_int': its constructor threw a value that is not a "
                          "std::exception");
}

TEST_CASE("a createWorkspace() that throws a non-std::exception is an error naming the node", "[plugins]") {
  PluginRegistry registry;
  registry.loadLibrary(testPlugin("test_kinds"));
  const ParentSpace space{3, 3, false, nullptr};
  for (const bool foreign : {false, true}) {
    const Parameters params = parseParameters(foreign ? "{foreign: true}" : "{}",
                                              registry.find("test/workspace_throws")->schema, "p.yaml");
    auto tree = std::make_shared<RmpTree>(3);
    tree->addLeaf(tree->root(), "w", registry.createLeaf("test/workspace_throws", PluginContext{params, space, nullptr,
                                                                                           "/tree/w", 0}),
                  NodeOptions(1.0, true, "test/workspace_throws"));
    // A std::exception keeps the plugin's own message (what its tests check); another value is named here.
    const std::string expected = foreign ? "/tree/w (test/workspace_throws): error: createWorkspace() threw a value "
                                           "that is not a std::exception"
                                         : "test/workspace_throws: thrown on purpose";
    REQUIRE_THROWS_WITH(tree->createData(), expected);
    REQUIRE_THROWS_WITH(Controller(tree, 0.01), expected);
  }
  // An adapter's, when a controller is built from it.
  const Parameters params = parseParameters("{workspace_throws_int: true}", registry.find("test/switch_weights")->schema,
                                            "p.yaml");
  const auto adapter = registry.createAdapter("test/switch_weights", PluginContext{params, space, nullptr, "/adapter", 0});
  REQUIRE_THROWS_WITH(Controller(std::make_shared<RmpTree>(3), 0.01, nullptr, adapter),
                      "error: the adapter's createWorkspace() threw a value that is not a std::exception");
}

TEST_CASE("a duplicate id names both libraries", "[plugins]") {
  PluginRegistry registry;
  registry.loadDefaults();
  const std::string original = registry.find("rmp/damping")->library_path;
  const std::string path = testPlugin("duplicate_id");
  CHECK(loadError(registry, path) == path + ": error: plugin id 'rmp/damping' is already registered by " + original);
  CHECK(registry.find("rmp/damping")->library_path == original);
}

TEST_CASE("loading the same library twice is a no-op", "[plugins]") {
  PluginRegistry registry;
  registry.loadLibrary(testPlugin("test_kinds"));
  registry.loadLibrary(testPlugin("test_kinds"));
  CHECK(registry.libraries().size() == 1);
}

TEST_CASE("a plugin object keeps its library loaded after the registry is gone", "[plugins]") {
  const std::string path = std::filesystem::canonical(testPlugin("test_kinds")).string();
  REQUIRE_FALSE(isMapped(path));
  std::shared_ptr<const LeafPolicy> leaf;
  {
    PluginRegistry registry;
    registry.loadLibrary(path);
    const Parameters params = parseParameters("{after: 1.0}", registry.find("test/nan_after")->schema, "p.yaml");
    const ParentSpace space = test::vectorSpace(2);
    const std::string node = "/tree/x";
    leaf = registry.createLeaf("test/nan_after", PluginContext{params, space, nullptr, node, 0});
  }
  CHECK(isMapped(path));
  const auto early = test::evaluateLeaf(*leaf, Eigen::Vector2d::Zero(), Eigen::Vector2d(1, 2), 0.5);  // a virtual call
  CHECK(early.f == Eigen::Vector2d(-1, -2));
  const auto late = test::evaluateLeaf(*leaf, Eigen::Vector2d::Zero(), Eigen::Vector2d(1, 2), 1.5);
  CHECK(std::isnan(late.f[0]));
  leaf.reset();
  CHECK_FALSE(isMapped(path));  // the last object took the library with it
}

TEST_CASE("creating a plugin of the wrong kind or an unknown id is refused by message", "[plugins]") {
  auto registry = test::pluginRegistry();
  const Parameters none;
  const ParentSpace space = test::vectorSpace(3);
  const std::string node = "/tree/x";
  const PluginContext context{none, space, nullptr, node, 0};
  REQUIRE_THROWS_WITH(registry->createLeaf("map/identity", context),
                      "error: plugin 'map/identity' is a task map, expected a leaf policy");
  // The article fits every kind.
  REQUIRE_THROWS_WITH(registry->createAdapter("input/csv_replay", context),
                      "error: plugin 'input/csv_replay' is an input source, expected an adapter");
  REQUIRE_THROWS_WITH(registry->createInputSource("adapter/ds_belief", context),
                      "error: plugin 'adapter/ds_belief' is an adapter, expected an input source");
  REQUIRE_THROWS_WITH(registry->createTaskMap("rmp/damping", context),
                      "error: plugin 'rmp/damping' is a leaf policy, expected a task map");
  REQUIRE_THROWS_WITH(registry->createLeaf("rmp/dampng", context),
                      "error: unknown plugin id 'rmp/dampng'\n  note: did you mean 'rmp/damping'?");
}

TEST_CASE("every registered schema's defaults pass their own validation", "[plugins]") {
  auto registry = test::pluginRegistry();
  for (const auto& id : registry->ids()) {
    INFO(id);
    CHECK(registry->find(id)->schema.checkDefaults().empty());
  }
}

namespace {

/// The formatted errors of a configuration (empty if it loads).
std::string configErrors(const std::string& yaml) {
  try {
    loadConfigurationFromString(yaml, "t.yaml", ".");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

/// A Panda configuration whose one tree node has the given type, plus `extra` top-level lines.
std::string nodeOfType(const std::string& type, const std::string& extra = "") {
  return "robot: {urdf: " + test::sourcePath("robots/panda/panda.urdf") + "}\ntree:\n  node: {type: " + type +
         "}\nsimulation: {duration: 1}\n" + extra;
}

}  // namespace

TEST_CASE("the registry records where it searched, and says so for an unknown id", "[plugins]") {
  unsetenv("RMPKIT_PLUGIN_PATH");
  PluginRegistry registry;
  registry.loadDefaults();
  REQUIRE(registry.searched().size() == 1);
  CHECK(registry.searched()[0].origin == PluginSearchEntry::Origin::Builtin);
  CHECK(registry.searched()[0].path == PluginRegistry::defaultDirectories()[0]);
  const std::string intro = "'rmp/x' may come from a library that is not on the configuration's 'plugins:' list or "
                            "on RMPKIT_PLUGIN_PATH (':'-separated directories): add its file or folder to either";
  CHECK(registry.unknownIdNotes("rmp/x") ==
        std::vector<std::string>{intro, "searched: rmpkit's plugin folder (rmpkit/plugins beside librmpkit); "
                                        "RMPKIT_PLUGIN_PATH: not set; no 'plugins:' list"});
  CHECK_THROWS_AS(registry.loadDirectory(RMPKIT_TEST_PLUGIN_DIR), PluginLoadError);  // the broken test plugins
  loadError(registry, "/nonexistent/rmpkit_x.so");  // a failed search is still a place searched
  setenv("RMPKIT_PLUGIN_PATH", "/nonexistent/a", 1);
  PluginRegistry with_path;
  with_path.loadDefaults();
  CHECK(with_path.loadProblems().size() == 1);
  unsetenv("RMPKIT_PLUGIN_PATH");
  CHECK(registry.unknownIdNotes("rmp/x").back() ==
        "searched: rmpkit's plugin folder (rmpkit/plugins beside librmpkit); RMPKIT_PLUGIN_PATH: not set; 'plugins:' "
        "list: " RMPKIT_TEST_PLUGIN_DIR ", /nonexistent/rmpkit_x.so");
  const auto notes = with_path.unknownIdNotes("rmp/x");
  REQUIRE(notes.size() == 3);  // the two ways, where it looked, and the library (here: folder) skipped
  CHECK(notes[1] == "searched: rmpkit's plugin folder (rmpkit/plugins beside librmpkit); RMPKIT_PLUGIN_PATH: "
                    "/nonexistent/a; no 'plugins:' list");
  CHECK(notes[2] == "skipped, so its plugins are missing: /nonexistent/a: error: plugin directory does not exist "
                    "(from RMPKIT_PLUGIN_PATH)");
}

TEST_CASE("an unknown id in a tree node is matched against its prefix's kind only", "[plugins][config]") {
  unsetenv("RMPKIT_PLUGIN_PATH");
  const std::string map_as_leaf = configErrors(nodeOfType("rmp/link_point"));
  CHECK_THAT(map_as_leaf, Catch::Contains("unknown plugin id 'rmp/link_point'"));
  CHECK_THAT(map_as_leaf, !Catch::Contains("map/link_point"));  // a task map is never offered for rmp/
  const std::string leaf_as_map = configErrors(nodeOfType("map/dampng"));
  CHECK_THAT(leaf_as_map, Catch::Contains("unknown plugin id 'map/dampng'"));
  CHECK_THAT(leaf_as_map, !Catch::Contains("rmp/damping"));
  CHECK_THAT(configErrors(nodeOfType("map/link_pont")), Catch::Contains("note: did you mean 'map/link_point'?"));
  // Another prefix: leaf policies and task maps alike.
  CHECK_THAT(configErrors(nodeOfType("rpm/damping")), Catch::Contains("note: did you mean 'rmp/damping'?"));
  CHECK_THAT(configErrors(nodeOfType("mpa/link_point")), Catch::Contains("note: did you mean 'map/link_point'?"));
  // Where it may come from, with the file's plugins: list.
  CHECK_THAT(configErrors(nodeOfType("rmp/elsewhere", "plugins: [" + testPlugin("test_kinds") + "]\n")),
             Catch::EndsWith("unknown plugin id 'rmp/elsewhere'\n"
                             "  note: 'rmpkit plugins' lists the leaf policies and task maps found\n"
                             "  note: 'rmp/elsewhere' may come from a library that is not on the configuration's "
                             "'plugins:' list or on RMPKIT_PLUGIN_PATH (':'-separated directories): add its file or "
                             "folder to either\n"
                             "  note: searched: rmpkit's plugin folder (rmpkit/plugins beside librmpkit); "
                             "RMPKIT_PLUGIN_PATH: not set; 'plugins:' list: " +
                             testPlugin("test_kinds")));
}

TEST_CASE("an unknown adapter or input source id is matched against that kind only, with where it may come from",
          "[plugins][config]") {
  unsetenv("RMPKIT_PLUGIN_PATH");
  const std::string adapter = configErrors(nodeOfType("rmp/damping", "adapter: {type: input/csv_replay}\n"));
  CHECK_THAT(adapter, Catch::Contains("plugin 'input/csv_replay' is an input source, expected an adapter"));
  CHECK_THAT(configErrors(nodeOfType("rmp/damping", "input: {type: adapter/ds_belief}\n")),
             Catch::Contains("plugin 'adapter/ds_belief' is an adapter, expected an input source"));
  CHECK_THAT(configErrors(nodeOfType("rmp/damping", "input: {type: rmp/damping}\n")),
             Catch::Contains("plugin 'rmp/damping' is a leaf policy, expected an input source"));
  CHECK_THAT(configErrors(nodeOfType("input/csv_replay")),
             Catch::Contains("(input/csv_replay): plugin is an input source; a tree node takes a leaf policy or a task "
                             "map"));
  CHECK_THAT(adapter, !Catch::Contains("searched:"));  // a known id of another kind: no search note
  const std::string input = configErrors(nodeOfType("rmp/damping", "input: {type: input/csv_replai}\n"));
  CHECK_THAT(input, Catch::Contains("note: did you mean 'input/csv_replay'?"));
  CHECK_THAT(input, Catch::Contains("note: searched: rmpkit's plugin folder"));
  const std::string cross = configErrors(nodeOfType("rmp/damping", "input: {type: adapter/ds_belef}\n"));
  CHECK_THAT(cross, !Catch::Contains("did you mean"));  // an adapter is never offered for an input source
}

TEST_CASE("a library in a plugin folder that is not named rmpkit_*.so is named in an unknown id's notes", "[plugins]") {
  unsetenv("RMPKIT_PLUGIN_PATH");
  const std::filesystem::path folder = test::scratchPath("rmpkit_unnamed_plugins");
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  std::filesystem::copy_file(testPlugin("test_kinds"), folder / "libtest_kinds.so");
  std::ofstream(folder / "notes.txt") << "not a library\n";
  PluginRegistry registry;
  registry.loadDirectory(folder.string());
  CHECK(registry.find("test/nan_after") == nullptr);  // not loaded: the name is the convention
  const auto notes = registry.unknownIdNotes("test/nan_after");
  CHECK(notes.back() == "not loaded: " + (folder / "libtest_kinds.so").string() + " (a folder's plugin libraries are "
                        "the files named rmpkit_*.so; rename it, or name the file itself on the 'plugins:' list)");
  CHECK(notes.size() == 3);  // the two ways, where it looked, the library not loaded (the text file is no library)
  std::filesystem::remove_all(folder);
}
