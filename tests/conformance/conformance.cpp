// The conformance battery (see conformance.hpp): the in-tree suite and the installed kit are this file.
#include "conformance/conformance.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <random>

#include <yaml-cpp/yaml.h>

#include "rmpkit/capabilities.hpp"
#include "rmpkit/errors.hpp"
#include "rmpkit/kinematics.hpp"
#include "support/allocation_counter.hpp"
#include "support/plugin_test.hpp"
#include "support/random_state.hpp"
#include "support/task_map_check.hpp"

namespace rmpkit::conformance {
namespace {

/// A parent the battery can build: a robot's root ("robot:<URDF file>") or a vector space ("vector:N").
struct Parent {
  std::shared_ptr<const RobotModel> robot;
  int dim = 0;
  ParentSpace space() const { return robot ? test::robotRoot(*robot) : test::vectorSpace(dim); }
};

Parent makeParent(const std::string& text, const std::string& robots_dir) {
  Parent parent;
  if (text.rfind("robot:", 0) == 0) {
    std::filesystem::path file = text.substr(6);
    if (file.is_relative()) file = std::filesystem::path(robots_dir) / file;
    parent.robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(file.string()));
  } else if (text.rfind("vector:", 0) == 0) {
    parent.dim = std::stoi(text.substr(7));
  } else {
    FAIL("unknown parent '" << text << "'; expected robot:<URDF file> or vector:<dim>");
  }
  return parent;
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
    if (const auto* diagonal = dynamic_cast<const DiagonalMetricLeaf*>(&leaf)) {
      // The tree's O(n) entry point gives the same RMP: f bit for bit, M = diag(m) with zeros off the diagonal.
      Eigen::VectorXd f3 = Eigen::VectorXd::Zero(n), m = Eigen::VectorXd::Zero(n);
      test::startCountingAllocations();
      const bool diagonal_ok = diagonal->evaluateDiagonal(in, f3, m, workspace.get());
      CHECK(test::stopCountingAllocations() == 0);
      REQUIRE(diagonal_ok);
      CHECK(f3 == f);
      CHECK(M == Eigen::MatrixXd(m.asDiagonal()));
    }
  }
}

void checkMap(const TaskMap& map, const Parent& parent) {
  std::mt19937 rng(82);
  const ParentSpace space = parent.space();
  auto workspace = map.createWorkspace(space);
  const int m = map.dim();
  Eigen::VectorXd x(m), xd(m), jdot(m), x2(m), xd2(m), jdot2(m);
  Eigen::MatrixXd J(m, space.velocity_dim), J2(m, space.velocity_dim);
  for (int trial = 0; trial < 30; ++trial) {
    const State state = randomState(parent, rng);
    TaskMapInput in{state.y, state.yd, state.kinematics.get()};
    // NaN in every output buffer first: what the map does not write is caught by the finiteness check below.
    for (Eigen::VectorXd* buffer : {&x, &xd, &jdot}) buffer->setConstant(std::numeric_limits<double>::quiet_NaN());
    J.setConstant(std::numeric_limits<double>::quiet_NaN());
    TaskMapOutput out{x, xd, J, jdot};
    test::startCountingAllocations();
    const bool ok = map.evaluate(in, out, workspace.get());
    const std::size_t allocations = test::stopCountingAllocations();
    CHECK(allocations == 0);
    REQUIRE(ok);
    CHECK((x.allFinite() && xd.allFinite() && J.allFinite() && jdot.allFinite()));
    // Rows past those it declares in use are zero (the tree does not read them).
    CHECK(out.rows_in_use >= -1);
    CHECK(out.rows_in_use <= m);
    if (out.rows_in_use >= 0 && out.rows_in_use <= m) {
      const Eigen::Index unused = m - out.rows_in_use;
      CHECK(J.bottomRows(unused).isZero(0.0));
      CHECK(jdot.bottomRows(unused).isZero(0.0));
    }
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
bool checkPluginBelow(const RegisteredPlugin& plugin, const std::string& parent_text, const std::string& params,
                      bool must_fit, const std::string& robots_dir) {
  Parent parent;
  try {  // a parent that cannot be built is a broken fixture or installation, never a plugin that does not fit
    parent = makeParent(parent_text, robots_dir);
  } catch (const Error& error) {
    FAIL("cannot build the parent '" << parent_text << "' (robots from " << robots_dir << "): " << error.what());
  }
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

const std::vector<std::string>& standardParents() {
  static const std::vector<std::string> parents = {"vector:1", "vector:3", "vector:7", "robot:panda/panda.urdf",
                                                   "robot:free_flyer/inspection_drone.urdf"};
  return parents;
}

std::vector<Fixture> loadFixtureFile(const std::string& file) {
  std::vector<Fixture> fixtures;
  if (!std::filesystem::exists(file)) return fixtures;
  YAML::Node list;
  try {
    list = YAML::LoadFile(file);
  } catch (const YAML::Exception& error) {
    throw Error(file + ": " + error.what());
  }
  if (!list.IsSequence() && !list.IsNull())
    throw Error(file + ": expected a list of {id, parent, params} fixtures");
  for (const auto& item : list) {
    if (!item.IsMap() || !item["id"] || !item["parent"])
      throw Error(file + ":" + std::to_string(item.Mark().line + 1) + ": a fixture needs id and parent");
    YAML::Emitter params;
    params << YAML::Flow << item["params"];
    fixtures.push_back(Fixture{item["id"].as<std::string>(), item["parent"].as<std::string>(),
                               item["params"] ? std::string(params.c_str()) : "{}", file});
  }
  return fixtures;
}

void checkPlugin(const std::string& id, const std::vector<Fixture>& fixtures, const std::string& robots_dir) {
  const RegisteredPlugin* plugin = test::pluginRegistry()->find(id);
  if (plugin == nullptr) FAIL(id << " is not registered: is it built, and its folder in RMPKIT_PLUGIN_PATH?");
  REQUIRE((plugin->entry->kind == PluginKind::LeafPolicy || plugin->entry->kind == PluginKind::TaskMap));
  CHECK(plugin->schema.checkDefaults().empty());
  int covered = 0;
  for (const auto& fixture : fixtures) {
    if (fixture.id != id) continue;
    INFO(fixture.source << ": " << fixture.parent << " " << fixture.params);
    covered += checkPluginBelow(*plugin, fixture.parent, fixture.params, true, robots_dir) ? 1 : 0;
  }
  if (covered == 0)  // no fixture: defaults below every standard parent that accepts it
    for (const auto& parent : standardParents())
      covered += checkPluginBelow(*plugin, parent, "{}", false, robots_dir) ? 1 : 0;
  INFO(id << ": add a conformance.yaml to its folder naming a parent and parameters it works with");
  CHECK(covered > 0);
}

void checkFixturesNamePlugins(const std::vector<std::string>& ids, const std::vector<Fixture>& fixtures) {
  for (const auto& fixture : fixtures) {
    INFO(fixture.source << ": fixture for '" << fixture.id << "'");
    CHECK(std::find(ids.begin(), ids.end(), fixture.id) != ids.end());
    CHECK(test::pluginRegistry()->find(fixture.id) != nullptr);
  }
}

void runConformanceTests(const std::vector<std::string>& ids, const std::string& fixture_file,
                         const std::string& robots_dir) {
  const std::vector<Fixture> fixtures = loadFixtureFile(fixture_file);
  REQUIRE(!ids.empty());
  SECTION("every fixture names a listed, registered plugin") { checkFixturesNamePlugins(ids, fixtures); }
  for (const auto& id : ids) {
    DYNAMIC_SECTION(id) { checkPlugin(id, fixtures, robots_dir); }
  }
}

}  // namespace rmpkit::conformance
