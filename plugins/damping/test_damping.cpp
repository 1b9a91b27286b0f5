// rmp/damping: loaded by id from YAML, its parameters validated by message, and its behaviour.
#include <random>

#include <catch2/catch.hpp>

#include "support/plugin_test.hpp"

using namespace rmpkit;

TEST_CASE("rmp/damping is registered as a leaf policy with its schema", "[damping]") {
  const RegisteredPlugin* plugin = test::pluginRegistry()->find("rmp/damping");
  REQUIRE(plugin != nullptr);
  CHECK(plugin->entry->kind == PluginKind::LeafPolicy);
  CHECK(plugin->schema.names() == std::vector<std::string>{"eta", "metric"});
  CHECK(plugin->schema.checkDefaults().empty());
}

TEST_CASE("rmp/damping rejects bad parameters with located messages", "[damping]") {
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/damping", "{eta: -1}", test::vectorSpace(3)),
                      "params.yaml:1:7: error: /tree/test (rmp/damping): parameter 'eta' must be >= 0; got -1, "
                      "expected a number >= 0");
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/damping", "{metric: fast}", test::vectorSpace(3)),
                      "params.yaml:1:10: error: /tree/test (rmp/damping): parameter 'metric' has the wrong type; got "
                      "'fast', expected a number > 0");
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/damping", "{etaa: 1}", test::vectorSpace(3)),
                      "params.yaml:1:2: error: /tree/test (rmp/damping): unknown parameter 'etaa'\n"
                      "  note: did you mean 'eta'?\n  note: accepted parameters: eta, metric");
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/damping", "{eta: .nan}", test::vectorSpace(3)),
                      Catch::Contains("parameter 'eta' must be finite; got .nan"));
}

TEST_CASE("rmp/damping opposes the velocity and removes energy, on any dimension", "[damping]") {
  std::mt19937 rng(61);
  std::normal_distribution<double> normal;
  for (int dim : {1, 3, 7}) {
    const auto leaf = test::leafFromYaml("rmp/damping", "{eta: 2.5, metric: 0.5}", test::vectorSpace(dim));
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd x(dim), xd(dim);
      for (int i = 0; i < dim; ++i) x[i] = normal(rng), xd[i] = normal(rng);
      const auto rmp = test::evaluateLeaf(*leaf, x, xd);
      REQUIRE(rmp.ok);
      CHECK(test::isSymmetricPsd(rmp.M));
      const Eigen::VectorXd a = rmp.M.ldlt().solve(rmp.f);
      CHECK((a + 2.5 * xd).norm() < 1e-12 * std::max(1.0, xd.norm()));
      CHECK(xd.dot(rmp.f) < 0.0);  // power of the force on the motion: energy only leaves
    }
  }
}
