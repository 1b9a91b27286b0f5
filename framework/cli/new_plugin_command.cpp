// `rmpkit new-plugin NAME [--dir DIR]`: a plugin folder that builds against the installed rmpkit and passes its tests
// as created: CMakeLists.txt, a leaf policy rmp/NAME, its tests (the conformance kit and one behaviour test), a
// README, a point robot and a configuration that loads the plugin.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli.hpp"
#include "rmpkit/plugin_registry.hpp"

namespace rmpkit::cli {
namespace {

constexpr const char* kUsage = "usage: rmpkit new-plugin NAME [--dir DIR]   writes the plugin folder DIR/NAME (DIR: .)\n";

constexpr const char* kCMakeLists = R"TEMPLATE(# The rmpkit plugin rmp/@NAME@, built against an installed rmpkit:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<rmpkit prefix> && cmake --build build && (cd build && ctest)
cmake_minimum_required(VERSION 3.22)
project(@NAME@ LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(rmpkit 0.1 REQUIRED)
enable_testing()

rmpkit_add_plugin(@NAME@
  SOURCES @NAME@.cpp
  TESTS test_@NAME@.cpp)
)TEMPLATE";

constexpr const char* kSource = R"TEMPLATE(// rmp/@NAME@: a spring-damper to a goal point, a = k_p (goal − x) − k_d ẋ, with metric M = m I (3-D).
//
//   @NAME@:
//     type: rmp/@NAME@
//     params: {goal: [0.3, 0.2, 0.1], k_p: 10, k_d: 6, metric: 1}
#include <rmpkit/plugin.hpp>

namespace {

class @CLASS@ : public rmpkit::LeafPolicy {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.vector("goal", 3, "goal point in the parent's coordinates", "m").defaultsTo(std::vector<double>{0, 0, 0});
    s.number("k_p", "stiffness", "1/s^2").defaultsTo(10.0).min(0);
    s.number("k_d", "damping", "1/s").defaultsTo(6.0).min(0);
    s.number("metric", "metric scale m in M = m I", "").defaultsTo(1.0).min(0, true);
    return s;
  }

  explicit @CLASS@(const rmpkit::PluginContext& context)
      : goal_(context.params.vector("goal")),
        k_p_(context.params.number("k_p")),
        k_d_(context.params.number("k_d")),
        metric_(context.params.number("metric")) {}

  int dim() const override { return 3; }

  bool evaluate(const rmpkit::LeafInput& in, rmpkit::LeafOutput& out, rmpkit::Workspace*) const override {
    out.M.setIdentity();
    out.M *= metric_;
    out.f = metric_ * (k_p_ * (goal_ - in.x) - k_d_ * in.xd);  // f = M a, no allocation
    return true;
  }

 private:
  Eigen::Vector3d goal_;
  double k_p_, k_d_, metric_;
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::leafPlugin<@CLASS@>("rmp/@NAME@", "spring-damper to a goal point (3-D, m)"))
)TEMPLATE";

constexpr const char* kTest = R"TEMPLATE(// rmp/@NAME@: the conformance battery and its behaviour.
#include <catch2/catch.hpp>
#include <Eigen/Cholesky>

#include "conformance/conformance.hpp"
#include "support/plugin_test.hpp"

using namespace rmpkit;

RMPKIT_CONFORMANCE_TESTS("rmp/@NAME@")

TEST_CASE("rmp/@NAME@ accelerates towards its goal and settles there", "[@NAME@]") {
  const auto leaf = test::leafFromYaml("rmp/@NAME@", "{goal: [0.3, 0.2, 0.1], k_p: 10, k_d: 6}", test::vectorSpace(3));
  const Eigen::Vector3d goal(0.3, 0.2, 0.1);
  const auto at_rest = test::evaluateLeaf(*leaf, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  REQUIRE(at_rest.ok);
  CHECK(at_rest.M.ldlt().solve(at_rest.f).isApprox(10 * goal));  // a = k_p (goal − x) at rest
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), xd = Eigen::Vector3d::Zero();
  for (int step = 0; step < 5000; ++step) {  // 5 s of a point mass driven by the policy alone
    const auto rmp = test::evaluateLeaf(*leaf, x, xd);
    xd += 1e-3 * rmp.M.ldlt().solve(rmp.f);
    x += 1e-3 * xd;
  }
  CHECK((x - goal).norm() < 1e-3);
}
)TEMPLATE";

constexpr const char* kReadme = R"TEMPLATE(# rmp/@NAME@

A leaf policy on a 3-D position space (below `map/link_point`, for example): a spring-damper to a goal point,
`a = k_p (goal − x) − k_d ẋ`, with the constant metric `M = m I`, so `f = M a`.

| parameter | meaning | unit | default |
|---|---|---|---|
| `goal` | goal point in the parent's coordinates | m | `[0, 0, 0]` |
| `k_p` | stiffness | 1/s² | `10` |
| `k_d` | damping | 1/s | `6` |
| `metric` | metric scale m | | `1` |

Build and test against an installed rmpkit, then run the configuration (its `plugins:` list names the build's
plugin folder):

```sh
cmake -S . -B build -DCMAKE_PREFIX_PATH=<rmpkit prefix>
cmake --build build
(cd build && ctest)
rmpkit run @NAME@.yaml
```

Tests (`test_@NAME@.cpp`): the conformance battery (`RMPKIT_CONFORMANCE_TESTS`: finite outputs, symmetric PSD
metrics, determinism, no allocation in `evaluate()`, valid defaults); the acceleration at rest is `k_p (goal − x)`
and a point mass driven by the policy settles at the goal.
)TEMPLATE";

constexpr const char* kRobot = R"TEMPLATE(<?xml version="1.0"?>
<!-- A point that moves along x, y and z (three prismatic joints): the smallest robot to try a 3-D policy on. -->
<robot name="point_robot">
  <link name="base"/>
  <link name="slide_x"/>
  <link name="slide_y"/>
  <link name="tip"/>
  <joint name="x" type="prismatic">
    <parent link="base"/><child link="slide_x"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="slide_x"/><child link="slide_y"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="slide_y"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>
)TEMPLATE";

constexpr const char* kConfig = R"TEMPLATE(# A point robot's tip driven to a goal by rmp/@NAME@:  rmpkit run @NAME@.yaml  (after building into build/)
robot:
  urdf: point_robot.urdf

tree:
  tip:
    type: map/link_point
    params: {link: tip}
    children:
      @NAME@:
        type: rmp/@NAME@
        params: {goal: [0.3, 0.2, 0.1], k_p: 10, k_d: 6, metric: 1}

simulation:
  duration: 5.0
  dt: 0.001

plugins: [build/lib/rmpkit/plugins]   # where `cmake --build build` puts the plugin; relative to this file
)TEMPLATE";

/// The template with every @NAME@ and @CLASS@ replaced.
std::string fill(std::string text, const std::string& name, const std::string& class_name) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"@NAME@", name}, {"@CLASS@", class_name}})
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
      text.replace(at, key.size(), value);
  return text;
}

/// "keep_out" -> "KeepOutLeaf".
std::string className(const std::string& name) {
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
  return result + "Leaf";
}

/// Empty if the name can be a plugin (folder, library rmpkit_NAME, id rmp/NAME), else why not.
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

void writeFile(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error("cannot write '" + file.string() + "'");
}

}  // namespace

int runNewPluginCommand(const std::vector<std::string>& args) {
  std::string name, dir = ".";
  bool have_name = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--dir") {
      if (i + 1 >= args.size()) throw UsageError("--dir needs a value\n" + std::string(kUsage));
      dir = args[++i];
    } else if (args[i] == "--help" || args[i] == "-h") {
      std::cout << kUsage;
      return kExitOk;
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw UsageError("unknown option '" + args[i] + "'\n" + kUsage);
    } else if (have_name) {
      throw UsageError("one plugin name expected, got '" + name + "' and '" + args[i] + "'\n" + kUsage);
    } else {
      name = args[i];
      have_name = true;
    }
  }
  if (!have_name) throw UsageError("missing plugin name\n" + std::string(kUsage));
  if (const std::string problem = nameProblem(name); !problem.empty()) throw UsageError(problem);
  PluginRegistry registry;
  try {
    registry.loadDefaults();
  } catch (const PluginLoadError&) {  // a broken plugin elsewhere does not stop a new one
  }
  if (registry.find("rmp/" + name) != nullptr)
    throw UsageError("the plugin id 'rmp/" + name + "' is already registered (" +
                     registry.find("rmp/" + name)->library_path + "); choose another name");
  const std::filesystem::path folder = std::filesystem::path(dir) / name;
  std::error_code error;
  if (std::filesystem::exists(folder, error))
    throw UsageError("'" + folder.string() + "' already exists; choose another name or --dir");
  if (!std::filesystem::create_directories(folder, error))
    throw UsageError("cannot create '" + folder.string() + "': " + error.message());
  const std::string class_name = className(name);
  writeFile(folder / "CMakeLists.txt", fill(kCMakeLists, name, class_name));
  writeFile(folder / (name + ".cpp"), fill(kSource, name, class_name));
  writeFile(folder / ("test_" + name + ".cpp"), fill(kTest, name, class_name));
  writeFile(folder / "README.md", fill(kReadme, name, class_name));
  writeFile(folder / "point_robot.urdf", kRobot);
  writeFile(folder / (name + ".yaml"), fill(kConfig, name, class_name));
  std::cout << "wrote " << folder.string() << "/: CMakeLists.txt " << name << ".cpp test_" << name
            << ".cpp README.md point_robot.urdf " << name << ".yaml\n"
            << "next: cmake -S " << folder.string() << " -B " << (folder / "build").string()
            << " -DCMAKE_PREFIX_PATH=<rmpkit prefix> && cmake --build " << (folder / "build").string() << "\n";
  return kExitOk;
}

}  // namespace rmpkit::cli
