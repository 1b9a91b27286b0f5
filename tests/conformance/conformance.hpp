// The conformance battery for leaf policies and task maps: the checks every in-tree plugin passes, for any plugin.
//
// A plugin author's test file gets them with one line (the rmpkit::conformance library, installed with rmpkit):
//
//   #include "conformance/conformance.hpp"
//   RMPKIT_CONFORMANCE_TESTS("rmp/my_policy")
//
// Each plugin is instantiated from the fixtures of its folder's conformance.yaml (a list of {id, parent, params};
// parent is "vector:<dim>" or "robot:<URDF file>", the file absolute or under rmpkit's robots/), or, without a
// fixture, with its defaults below every standard parent that accepts it; it fails if it fits none. Each instance is
// checked for: finite outputs over random states, symmetric PSD metrics, J and J̇ẏ against finite differences
// (maps), determinism, no heap allocation in evaluate(), and schema defaults that pass their own validation.
#pragma once

#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace rmpkit::conformance {

/// One way to instantiate a plugin: its id, a parent ("vector:3", "robot:panda/panda.urdf") and parameters (YAML).
struct Fixture {
  std::string id;      ///< plugin id, "rmp/position_target"
  std::string parent;  ///< "vector:<dim>" or "robot:<URDF file>"
  std::string params;  ///< a YAML mapping in flow style, "{}" for the defaults
  std::string source;  ///< the file it was read from, for messages
};

/// The parents a plugin without fixtures is tried below: vector spaces of 1, 3 and 7 dimensions, the Panda's and
/// the free flyer's roots.
const std::vector<std::string>& standardParents();

/// The fixtures of one conformance.yaml; none if the file does not exist. Throws rmpkit::Error on a malformed file.
std::vector<Fixture> loadFixtureFile(const std::string& file);

/// Runs the whole battery on one registered leaf policy or task map (Catch2 assertions: call it inside a test case).
/// `robots_dir` is where "robot:<file>" parents with a relative file are looked up.
void checkPlugin(const std::string& id, const std::vector<Fixture>& fixtures, const std::string& robots_dir);

/// Checks that every fixture names one of `ids` and that each id is a registered leaf policy or task map.
void checkFixturesNamePlugins(const std::vector<std::string>& ids, const std::vector<Fixture>& fixtures);

/// The battery on the plugins `ids` with the fixtures of `fixture_file`, one Catch2 section per id.
void runConformanceTests(const std::vector<std::string>& ids, const std::string& fixture_file,
                         const std::string& robots_dir);

}  // namespace rmpkit::conformance

#ifndef RMPKIT_PLUGIN_SOURCE_DIR
/// The plugin's folder, where its conformance.yaml is; rmpkit_add_plugin() defines it for the plugin's tests.
#define RMPKIT_PLUGIN_SOURCE_DIR "."
#endif
#ifndef RMPKIT_ROBOTS_DIR
#error "RMPKIT_ROBOTS_DIR is not defined: link the test against rmpkit::conformance"
#endif

/// One test case running the conformance battery on the listed plugin ids (a section each), with the fixtures of the
/// plugin folder's conformance.yaml (if it has one): RMPKIT_CONFORMANCE_TESTS("rmp/my_policy", "map/my_map"). Once per
/// test binary. (The test case's name holds no quotes or ids: ctest passes it to Catch2 as a filter, where quotes
/// would not match.)
#define RMPKIT_CONFORMANCE_TESTS(...)                                                                          \
  TEST_CASE("the conformance battery on this plugin's leaf policies and task maps", "[conformance]") {         \
    ::rmpkit::conformance::runConformanceTests({__VA_ARGS__}, RMPKIT_PLUGIN_SOURCE_DIR "/conformance.yaml",   \
                                               RMPKIT_ROBOTS_DIR);                                             \
  }
