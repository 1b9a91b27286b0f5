// `rmpkit new-plugin`: the files it writes for every kind, and every bad name, kind or folder by message with exit code
// 2. That each kind's folder builds, passes its tests and runs is checked against the installed package by
// tests/out_of_tree_test.cmake (tutorial: the leaf; kinds: the task map, the adapter and the input source).
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <vector>

#include <catch2/catch.hpp>

#include "support/test_support.hpp"

using rmpkit::test::CliRun;
using rmpkit::test::runCli;

namespace {

std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("rmpkit new-plugin writes a plugin folder named after the plugin", "[cli][new-plugin]") {
  const std::filesystem::path dir = rmpkit::test::scratchPath("new_plugin_dir");
  std::filesystem::remove_all(dir);
  const CliRun run = runCli("new-plugin look_at_thing --dir " + dir.string());
  REQUIRE(run.exit_code == 0);
  CHECK(run.out == "wrote " + (dir / "look_at_thing").string() + "/ (leaf policy rmp/look_at_thing): CMakeLists.txt "
                   "look_at_thing.cpp test_look_at_thing.cpp README.md point_robot.urdf look_at_thing.yaml\n"
                   "next: cmake -S " + (dir / "look_at_thing").string() + " -B " + (dir / "look_at_thing/build").string() +
                   " -DCMAKE_PREFIX_PATH=<rmpkit prefix> && cmake --build " + (dir / "look_at_thing/build").string() +
                   "\n");
  const std::filesystem::path folder = dir / "look_at_thing";
  for (const char* file : {"CMakeLists.txt", "look_at_thing.cpp", "test_look_at_thing.cpp", "README.md",
                           "point_robot.urdf", "look_at_thing.yaml"})
    CHECK(std::filesystem::exists(folder / file));
  CHECK_THAT(readFile(folder / "CMakeLists.txt"), Catch::Contains("find_package(rmpkit 0.1 REQUIRED)") &&
                                                       Catch::Contains("rmpkit_add_plugin(look_at_thing"));
  CHECK_THAT(readFile(folder / "look_at_thing.cpp"),
             Catch::Contains("class LookAtThingLeaf : public rmpkit::LeafPolicy") &&
                 Catch::Contains("leafPlugin<LookAtThingLeaf>(\"rmp/look_at_thing\""));
  CHECK_THAT(readFile(folder / "test_look_at_thing.cpp"), Catch::Contains("RMPKIT_CONFORMANCE_TESTS(\"rmp/look_at_thing\")"));
  CHECK_THAT(readFile(folder / "look_at_thing.yaml"), Catch::Contains("type: rmp/look_at_thing"));
  CHECK(readFile(folder / "look_at_thing.cpp").find('@') == std::string::npos);  // every placeholder filled

  const CliRun again = runCli("new-plugin look_at_thing --dir " + dir.string());
  CHECK(again.exit_code == 2);
  CHECK(again.err == "rmpkit new-plugin: error: '" + (dir / "look_at_thing").string() +
                         "' already exists; choose another name or --dir\n");
  std::filesystem::remove_all(dir);
}

TEST_CASE("rmpkit new-plugin refuses bad names with exit code 2", "[cli][new-plugin]") {
  const std::string rule = "; a plugin name is lower-case letters, digits and underscores, starting with a letter "
                           "(e.g. keep_out_box)\n";
  struct Case {
    std::string arguments, message;
  };
  const std::vector<Case> cases = {
      {"", "rmpkit new-plugin: error: missing plugin name\nusage: rmpkit new-plugin NAME [--kind leaf|map|adapter|input] "
           "[--dir DIR]\n"},
      {"''", "rmpkit new-plugin: error: the plugin name is empty" + rule},
      {"KeepOut", "rmpkit new-plugin: error: the plugin name 'KeepOut' does not start with a lower-case letter" + rule},
      {"2box", "rmpkit new-plugin: error: the plugin name '2box' does not start with a lower-case letter" + rule},
      {"keep-out", "rmpkit new-plugin: error: the plugin name 'keep-out' contains '-'" + rule},
      {"rmp/box", "rmpkit new-plugin: error: the plugin name 'rmp/box' contains '/'" + rule},
      {"box_", "rmpkit new-plugin: error: the plugin name 'box_' has a trailing or doubled underscore" + rule},
      {std::string(41, 'a'), "rmpkit new-plugin: error: the plugin name '" + std::string(41, 'a') +
                                 "' is longer than 40 characters\n"},
      {"one two", "rmpkit new-plugin: error: one plugin name expected, got 'one' and 'two'\n"},
      {"box --frobnicate", "rmpkit new-plugin: error: unknown option '--frobnicate'\n"},
      {"box --dir", "rmpkit new-plugin: error: --dir needs a value\n"},
      {"box --kind", "rmpkit new-plugin: error: --kind needs a value\n"},
      {"box --kind policy", "rmpkit new-plugin: error: unknown plugin kind 'policy'; expected leaf, map, adapter or input\n"},
      {"box --kind Map", "rmpkit new-plugin: error: unknown plugin kind 'Map'; expected leaf, map, adapter or input\n"},
      {"box --kind rmp", "rmpkit new-plugin: error: unknown plugin kind 'rmp'; expected leaf, map, adapter or input\n"},
      {"box --kind map --kind leaf", "rmpkit new-plugin: error: --kind is given twice; give it once (only --set, "
                                     "--package-path and --plugin-dir may be repeated)\n"},
      {"Box --kind map", "rmpkit new-plugin: error: the plugin name 'Box' does not start with a lower-case letter" + rule},
  };
  for (const auto& c : cases) {
    INFO("rmpkit new-plugin " << c.arguments);
    const CliRun run = runCli("new-plugin " + c.arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::StartsWith(c.message));
    CHECK(run.out.empty());
  }
}

TEST_CASE("rmpkit new-plugin refuses the id of a registered plugin of the same kind", "[cli][new-plugin]") {
  const std::string dir = rmpkit::test::scratchPath("new_plugin_taken");
  std::filesystem::remove_all(dir);
  for (const auto& [arguments, id, library] :
       std::vector<std::tuple<std::string, std::string, std::string>>{{"damping", "rmp/damping", "rmpkit_damping.so"},
                                                                      {"identity --kind map", "map/identity", "rmpkit_identity_map.so"},
                                                                      {"ds_belief --kind adapter", "adapter/ds_belief", "rmpkit_ds_belief.so"},
                                                                      {"csv_replay --kind input", "input/csv_replay", "rmpkit_csv_replay.so"}}) {
    INFO("rmpkit new-plugin " << arguments);
    const CliRun run = runCli("new-plugin " + arguments + " --dir " + dir);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::StartsWith("rmpkit new-plugin: error: the plugin id '" + id + "' is already registered (") &&
                            Catch::EndsWith(library + "); choose another name\n"));
  }
  CHECK(!std::filesystem::exists(dir));
  const CliRun other_kind = runCli("new-plugin damping --kind map --dir " + dir);  // map/damping is free
  CHECK(other_kind.exit_code == 0);
  CHECK(std::filesystem::exists(std::filesystem::path(dir) / "damping" / "conformance.yaml"));
  std::filesystem::remove_all(dir);
}

namespace {

/// Lines of a C++ file that declare something public (a class, struct, member function, field or constant) without
/// a one-line doc comment (///) on the line before or at its end.
std::vector<std::string> undocumented(const std::string& text) {
  std::vector<std::string> lines, missing;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const bool declaration = line.rfind("class ", 0) == 0 || line.rfind("struct ", 0) == 0 ||
                             line.find(" override") != std::string::npos || line.find("  static ") == 0 ||
                             line.find("  explicit ") == 0 || line.find("  double ") == 0 ||
                             line.find("  Eigen::VectorXd ") == 0 || line.find("  std::vector<") == 0;
    std::size_t start = i;  // a declaration over several lines: its continuation lines are indented further
    while (start > 1 && lines[start].rfind("   ", 0) == 0) --start;
    const bool documented = lines[start - 1].find("///") != std::string::npos || line.find("///") != std::string::npos;
    if (declaration && !documented) missing.push_back(line);
  }
  return missing;
}

}  // namespace

TEST_CASE("rmpkit new-plugin --kind writes a task map, an adapter or an input source folder", "[cli][new-plugin]") {
  const std::filesystem::path dir = rmpkit::test::scratchPath("new_plugin_kinds");
  std::filesystem::remove_all(dir);
  struct Kind {
    std::string kind, id, class_line, registration, extra_file, config_line;
  };
  const std::vector<Kind> kinds = {
      {"leaf", "rmp/blob", "class BlobLeaf : public rmpkit::LeafPolicy {", "rmpkit::leafPlugin<BlobLeaf>(\"rmp/blob\"",
       "", "type: rmp/blob"},
      {"map", "map/blob", "class BlobMap : public rmpkit::TaskMap {", "rmpkit::taskMapPlugin<BlobMap>(\"map/blob\"",
       "conformance.yaml", "type: map/blob"},
      {"adapter", "adapter/blob", "class BlobAdapter : public rmpkit::Adapter {",
       "rmpkit::adapterPlugin<BlobAdapter>(\"adapter/blob\"", "", "type: adapter/blob"},
      {"input", "input/blob", "class BlobInput : public rmpkit::InputSource {",
       "rmpkit::inputSourcePlugin<BlobInput>(\"input/blob\"", "", "type: input/blob"},
  };
  for (const auto& k : kinds) {
    INFO("--kind " << k.kind);
    const std::filesystem::path folder = dir / k.kind / "blob";
    const CliRun run = runCli("new-plugin blob --kind " + k.kind + " --dir " + (dir / k.kind).string());
    REQUIRE(run.exit_code == 0);
    CHECK_THAT(run.out, Catch::StartsWith("wrote " + folder.string() + "/ ("));
    std::vector<std::string> files = {"CMakeLists.txt", "blob.cpp", "test_blob.cpp", "README.md", "point_robot.urdf",
                                      "blob.yaml"};
    if (!k.extra_file.empty()) files.push_back(k.extra_file);
    std::size_t written = 0;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) written += entry.is_regular_file() ? 1 : 0;
    CHECK(written == files.size());
    for (const auto& file : files) {
      INFO(file);
      REQUIRE(std::filesystem::exists(folder / file));
      CHECK(readFile(folder / file).find('@') == std::string::npos);  // every placeholder filled
      CHECK_THAT(run.out, Catch::Contains(" " + file));
    }
    const std::string source = readFile(folder / "blob.cpp");
    const std::string params = "Blob" + std::string(1, static_cast<char>(std::toupper(k.kind[0]))) + k.kind.substr(1) +
                               "Params";  // BlobLeafParams, BlobMapParams, ...
    CHECK_THAT(source, Catch::Contains(k.class_line) && Catch::Contains(k.registration) &&
                           Catch::Contains("rmpkit::ParamFields<" + params + ">::schema()") &&
                           Catch::Contains("static void declare(rmpkit::ParamFields<" + params + ">& f)"));
    CHECK(undocumented(source) == std::vector<std::string>{});
    CHECK_THAT(readFile(folder / "blob.yaml"), Catch::Contains(k.config_line) &&
                                                   Catch::Contains("plugins: [build/lib/rmpkit/plugins]"));
    CHECK_THAT(readFile(folder / "README.md"), Catch::StartsWith("# " + k.id + "\n") &&
                                                   Catch::Contains("cmake -S . -B build -DCMAKE_PREFIX_PATH="));
    CHECK_THAT(readFile(folder / "CMakeLists.txt"), Catch::StartsWith("# The rmpkit plugin " + k.id + ", built"));
    CHECK_THAT(readFile(folder / "test_blob.cpp"), Catch::Contains("TEST_CASE(\"" + k.id));
  }
  CHECK_THAT(readFile(dir / "map/blob/test_blob.cpp"), Catch::Contains("RMPKIT_CONFORMANCE_TESTS(\"map/blob\")"));
  CHECK_THAT(readFile(dir / "map/blob/conformance.yaml"), Catch::Contains("- {id: map/blob, parent: vector:3"));
  CHECK_THAT(readFile(dir / "map/blob/blob.cpp"), Catch::Contains("std::string checkParent(") &&
                                                    Catch::Contains("out.Jdot_yd[0] ="));
  CHECK_THAT(readFile(dir / "adapter/blob/blob.cpp"), Catch::Contains("createWorkspace(const rmpkit::RmpTree& tree)"));
  CHECK_THAT(readFile(dir / "input/blob/blob.cpp"), Catch::Contains("bool finished(const rmpkit::Workspace*"));
  // --kind leaf is the default: the same files, byte for byte.
  REQUIRE(runCli("new-plugin blob --dir " + (dir / "default").string()).exit_code == 0);
  for (const auto& entry : std::filesystem::directory_iterator(dir / "leaf/blob"))
    CHECK(readFile(entry.path()) == readFile(dir / "default/blob" / entry.path().filename()));
  std::filesystem::remove_all(dir);
}

TEST_CASE("docs/writing_a_plugin.md shows the skeletons and a library of several plugins as the files are",
          "[cli][new-plugin][docs]") {
  const std::filesystem::path dir = rmpkit::test::scratchPath("new_plugin_doc");
  std::filesystem::remove_all(dir);
  REQUIRE(runCli("new-plugin my_policy --dir " + dir.string()).exit_code == 0);
  REQUIRE(runCli("new-plugin my_map --kind map --dir " + dir.string()).exit_code == 0);
  const std::string doc = readFile(rmpkit::test::sourcePath("docs/writing_a_plugin.md"));
  REQUIRE_FALSE(doc.empty());
  const auto shown = [&](const std::string& text) { return doc.find("```cpp\n" + text + "```\n") != std::string::npos; };
  for (const char* file : {"my_policy/my_policy.cpp", "my_policy/test_my_policy.cpp", "my_map/my_map.cpp"}) {
    INFO(file << ": copy the file rmpkit new-plugin writes into its ```cpp block of the doc");
    CHECK(shown(readFile(dir / file)));
  }
  const std::string source = readFile(rmpkit::test::sourcePath("plugins/axis_alignment/axis_alignment.cpp"));
  const auto registration = source.find("RMPKIT_PLUGIN_LIBRARY(");
  REQUIRE(registration != std::string::npos);
  INFO("section 8 shows plugins/axis_alignment/axis_alignment.cpp from RMPKIT_PLUGIN_LIBRARY( to its end");
  CHECK(shown(source.substr(registration)));
  std::filesystem::remove_all(dir);
}
