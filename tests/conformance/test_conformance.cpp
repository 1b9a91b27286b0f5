// The conformance battery (conformance.cpp, the same code plugin authors get from the installed kit) over every
// registered leaf policy and task map, with the fixtures of every plugins/*/conformance.yaml.
#include <filesystem>
#include <fstream>

#include "conformance/conformance.hpp"
#include "support/plugin_test.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

/// The fixtures of every in-tree plugin folder.
std::vector<conformance::Fixture> inTreeFixtures() {
  std::vector<conformance::Fixture> fixtures;
  for (const auto& folder : std::filesystem::directory_iterator(test::sourcePath("plugins"))) {
    const auto more = conformance::loadFixtureFile((folder.path() / "conformance.yaml").string());
    fixtures.insert(fixtures.end(), more.begin(), more.end());
  }
  return fixtures;
}

/// Every registered leaf policy and task map.
std::vector<std::string> leafAndMapIds() {
  std::vector<std::string> ids = test::pluginRegistry()->ids(PluginKind::LeafPolicy);
  const auto maps = test::pluginRegistry()->ids(PluginKind::TaskMap);
  ids.insert(ids.end(), maps.begin(), maps.end());
  return ids;
}

}  // namespace

TEST_CASE("every registered leaf policy and task map passes the conformance battery", "[conformance]") {
  const auto fixtures = inTreeFixtures();
  const auto ids = leafAndMapIds();
  REQUIRE(ids.size() >= 6);
  for (const auto& id : ids) {
    DYNAMIC_SECTION(id) { conformance::checkPlugin(id, fixtures, RMPKIT_ROBOTS_DIR); }
  }
}

TEST_CASE("every fixture names a registered plugin", "[conformance]") {
  conformance::checkFixturesNamePlugins(leafAndMapIds(), inTreeFixtures());
}

TEST_CASE("a malformed fixture file is an error naming the file and line", "[conformance]") {
  const std::string file = test::scratchPath("conformance.yaml");
  {
    std::ofstream out(file);
    out << "- {id: rmp/damping, parent: vector:3}\n- {id: rmp/damping}\n";
  }
  REQUIRE_THROWS_WITH(conformance::loadFixtureFile(file), file + ":2: a fixture needs id and parent");
  {
    std::ofstream out(file);
    out << "{id: rmp/damping}\n";
  }
  REQUIRE_THROWS_WITH(conformance::loadFixtureFile(file), file + ": expected a list of {id, parent, params} fixtures");
  std::filesystem::remove(file);
  CHECK(conformance::loadFixtureFile(file).empty());  // no file: no fixtures
}

// [!shouldfail]: this test passes only if the battery fails. The standard parents include the Panda's and the free
// flyer's roots; with no robots there the battery must fail rather than take them for parents that do not fit.
TEST_CASE("the battery fails when the robots of its parents cannot be loaded", "[conformance][!shouldfail]") {
  conformance::checkPlugin("rmp/damping", {}, test::scratchPath("no_robots_here"));
}
