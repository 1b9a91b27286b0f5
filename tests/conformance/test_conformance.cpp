// The conformance battery: every registered leaf policy and task map, by itself.
//
// A plugin is instantiated from the fixtures in its folder's conformance.yaml (parent and parameters);
// a plugin without fixtures is tried with its defaults below every standard parent, and the battery fails
// if it fits none (so every plugin is covered just by existing). Each instance is checked for: finite
// outputs over random states, symmetric PSD metrics, J and J̇ẏ against finite differences (maps),
// determinism, no heap allocation in evaluate(), and schema defaults that pass their own validation.
#include <filesystem>
#include <random>

#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include "rmpkit/kinematics.hpp"
#include "support/allocation_counter.hpp"
#include "support/plugin_test.hpp"
#include "support/task_map_check.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

struct Fixture {
  std::string id, parent, params, source;
};

/// A parent the battery can build: a robot's root ("robot:<file under robots/>") or a vector space ("vector:N").
struct Parent {
  std::shared_ptr<const RobotModel> robot;
  int dim = 0;
  ParentSpace space() const { return robot ? test::robotRoot(*robot) : test::vectorSpace(dim); }
};

Parent makeParent(const std::string& text) {
  Parent parent;
  if (text.rfind("robot:", 0) == 0) parent.robot = test::loadRobot(text.substr(6));
  else if (text.rfind("vector:", 0) == 0) parent.dim = std::stoi(text.substr(7));
  else FAIL("unknown parent '" << text << "'; expected robot:<file> or vector:<dim>");
  return parent;
}

const std::vector<std::string> kStandardParents = {"vector:1", "vector:3", "vector:7", "robot:panda/panda.urdf",
                                                   "robot:free_flyer/inspection_drone.urdf"};

std::vector<Fixture> loadFixtures() {
  std::vector<Fixture> fixtures;
  for (const auto& folder : std::filesystem::directory_iterator(test::sourcePath("plugins"))) {
    const auto file = folder.path() / "conformance.yaml";
    if (!std::filesystem::exists(file)) continue;
    const YAML::Node list = YAML::LoadFile(file.string());
    for (const auto& item : list) {
      YAML::Emitter params;
      params << YAML::Flow << item["params"];
      fixtures.push_back(Fixture{item["id"].as<std::string>(), item["parent"].as<std::string>(),
                                 item["params"] ? std::string(params.c_str()) : "{}", file.string()});
    }
  }
  return fixtures;
}

/// A random state of the parent: (y, ẏ) and, for a robot, its kinematics.
struct State {
  Eigen::VectorXd y, yd;
  std::unique_ptr<Kinematics> kinematics;
};

State randomState(const Parent& parent, std::mt19937& rng) {
  State state;
  if (parent.robot) {
    state.y = test::randomConfiguration(*parent.robot, rng);
    state.yd = test::randomVelocity(*parent.robot, rng, 1.5);
    state.kinematics = std::make_unique<Kinematics>(*parent.robot);
    state.kinematics->update(state.y, state.yd);
  } else {
    std::uniform_real_distribution<double> unit(-2.0, 2.0);
    state.y.resize(parent.dim);
    state.yd.resize(parent.dim);
    for (int i = 0; i < parent.dim; ++i) state.y[i] = unit(rng), state.yd[i] = unit(rng);
  }
  return state;
}

void checkLeaf(const LeafPolicy& leaf, const Parent& parent) {
  const int n = parent.space().velocity_dim;
  std::mt19937 rng(81);
  auto workspace = leaf.createWorkspace(n);
  Eigen::VectorXd f(n), f2(n);
  Eigen::MatrixXd M(n, n), M2(n, n);
  for (int trial = 0; trial < 100; ++trial) {
    const State state = randomState(parent, rng);
    LeafInput in{state.y, state.yd, 0.1 * trial, state.kinematics.get()};
    f.setZero();
    M.setZero();
    LeafOutput out{f, M};
    test::startCountingAllocations();
    const bool ok = leaf.evaluate(in, out, workspace.get());
    const std::size_t allocations = test::stopCountingAllocations();
    CHECK(allocations == 0);
    REQUIRE(ok);
    CHECK(f.allFinite());
    CHECK(test::isSymmetricPsd(M, 1e-9));
    f2.setZero();
    M2.setZero();
    LeafOutput again{f2, M2};
    leaf.evaluate(in, again, workspace.get());
    CHECK(f2 == f);  // determinism, bit for bit
    CHECK(M2 == M);
  }
}

void checkMap(const TaskMap& map, const Parent& parent) {
  std::mt19937 rng(82);
  const ParentSpace space = parent.space();
  auto workspace = map.createWorkspace(space);
  const int m = map.outputDim();
  Eigen::VectorXd x(m), xd(m), jdot(m), x2(m), xd2(m), jdot2(m);
  Eigen::MatrixXd J(m, space.velocity_dim), J2(m, space.velocity_dim);
  for (int trial = 0; trial < 30; ++trial) {
    const State state = randomState(parent, rng);
    TaskMapInput in{state.y, state.yd, state.kinematics.get()};
    TaskMapOutput out{x, xd, J, jdot};
    test::startCountingAllocations();
    const bool ok = map.evaluate(in, out, workspace.get());
    const std::size_t allocations = test::stopCountingAllocations();
    CHECK(allocations == 0);
    REQUIRE(ok);
    CHECK((x.allFinite() && xd.allFinite() && J.allFinite() && jdot.allFinite()));
    TaskMapOutput again{x2, xd2, J2, jdot2};
    map.evaluate(in, again, workspace.get());
    CHECK((x2 == x && xd2 == xd && J2 == J && jdot2 == jdot));
    const auto result = parent.robot ? test::checkMapOnRobot(map, *parent.robot, state.y, state.yd)
                                     : test::checkMapOnVectorSpace(map, state.y, state.yd);
    INFO(result.describe());
    CHECK(result.jacobian_error < 1e-6);
    CHECK(result.curvature_error < 1e-6);
    CHECK(result.velocity_error < 1e-12);
  }
}

/// Instantiates and checks one plugin below one parent; returns false if the plugin does not fit there.
bool checkPlugin(const RegisteredPlugin& plugin, const std::string& parent_text, const std::string& params,
                 bool must_fit) {
  const Parent parent = makeParent(parent_text);
  const ParentSpace space = parent.space();
  try {
    if (plugin.entry->kind == PluginKind::LeafPolicy) {
      const auto leaf = test::leafFromYaml(plugin.entry->id, params, space, parent.robot);
      const std::string reason = leaf->checkParent(space);
      if (!reason.empty()) {
        if (must_fit) FAIL(plugin.entry->id << " does not fit below " << parent_text << ": " << reason);
        return false;
      }
      checkLeaf(*leaf, parent);
    } else {
      const auto map = test::mapFromYaml(plugin.entry->id, params, space, parent.robot);
      const std::string reason = map->checkParent(space);
      if (!reason.empty()) {
        if (must_fit) FAIL(plugin.entry->id << " does not fit below " << parent_text << ": " << reason);
        return false;
      }
      checkMap(*map, parent);
    }
  } catch (const Error& error) {
    if (must_fit) FAIL(plugin.entry->id << " below " << parent_text << " with " << params << ": " << error.what());
    return false;
  }
  return true;
}

}  // namespace

TEST_CASE("every registered leaf policy and task map passes the conformance battery", "[conformance]") {
  auto registry = test::pluginRegistry();
  const auto fixtures = loadFixtures();
  std::vector<std::string> ids = registry->ids(PluginKind::LeafPolicy);
  const auto maps = registry->ids(PluginKind::TaskMap);
  ids.insert(ids.end(), maps.begin(), maps.end());
  REQUIRE(ids.size() >= 6);
  for (const auto& id : ids) {
    const RegisteredPlugin& plugin = *registry->find(id);
    DYNAMIC_SECTION(id) {
      CHECK(plugin.schema.checkDefaults().empty());
      int covered = 0;
      for (const auto& fixture : fixtures) {
        if (fixture.id != id) continue;
        INFO(fixture.source << ": " << fixture.parent << " " << fixture.params);
        covered += checkPlugin(plugin, fixture.parent, fixture.params, true) ? 1 : 0;
      }
      if (covered == 0)  // no fixture: defaults below every standard parent that accepts it
        for (const auto& parent : kStandardParents) covered += checkPlugin(plugin, parent, "{}", false) ? 1 : 0;
      INFO(id << ": add a conformance.yaml to its folder naming a parent and parameters it works with");
      CHECK(covered > 0);
    }
  }
}

TEST_CASE("every fixture names a registered plugin", "[conformance]") {
  for (const auto& fixture : loadFixtures()) {
    INFO(fixture.source);
    CHECK(test::pluginRegistry()->find(fixture.id) != nullptr);
  }
}
