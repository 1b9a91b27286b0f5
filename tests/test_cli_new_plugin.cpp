// `rmpkit new-plugin`: the files it writes, and every bad name or folder by message with exit code 2. That the folder
// builds and passes its tests is checked against the installed package by tests/out_of_tree_test.cmake (tutorial).
#include <filesystem>
#include <fstream>
#include <sstream>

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
  CHECK_THAT(run.out, Catch::StartsWith("wrote " + (dir / "look_at_thing").string() + "/: CMakeLists.txt"));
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
      {"", "rmpkit new-plugin: error: missing plugin name\nusage: rmpkit new-plugin NAME [--dir DIR]"},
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
  };
  for (const auto& c : cases) {
    INFO("rmpkit new-plugin " << c.arguments);
    const CliRun run = runCli("new-plugin " + c.arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::StartsWith(c.message));
    CHECK(run.out.empty());
  }
}

TEST_CASE("rmpkit new-plugin refuses the name of a registered plugin", "[cli][new-plugin]") {
  const CliRun run = runCli("new-plugin damping --dir " + rmpkit::test::scratchPath("new_plugin_taken"));
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::StartsWith("rmpkit new-plugin: error: the plugin id 'rmp/damping' is already registered (") &&
                          Catch::EndsWith("rmpkit_damping.so); choose another name\n"));
  CHECK(!std::filesystem::exists(rmpkit::test::scratchPath("new_plugin_taken")));
}
