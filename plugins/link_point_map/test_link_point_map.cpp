// map/link_point: loaded by id, frame names checked with suggestions, Jacobian and J̇v by finite differences.
#include <random>

#include <catch2/catch.hpp>

#include "support/plugin_test.hpp"
#include "support/task_map_check.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

TEST_CASE("map/link_point on every robot against finite differences", "[link_point_map]") {
  std::mt19937 rng(63);
  for (const char* file : {"panda/panda.urdf", "free_flyer/inspection_drone.urdf", "planar_3link/planar_3link.urdf"}) {
    const auto robot = test::loadRobot(file);
    const std::string link = robot->links().back().name;
    const auto map = test::mapFromYaml("map/link_point", "{link: " + link + ", offset: [0.02, -0.01, 0.05]}",
                                       test::robotRoot(*robot), robot);
    for (int trial = 0; trial < 10; ++trial) {
      const auto result = test::checkMapOnRobot(*map, *robot, test::randomConfiguration(*robot, rng),
                                                test::randomVelocity(*robot, rng));
      INFO(file << ": " << result.describe());
      CHECK(result.evaluated);
      CHECK(result.jacobian_error < 1e-6);
      CHECK(result.curvature_error < 1e-6);
    }
  }
}

TEST_CASE("map/link_point names an unknown frame with the nearest ones", "[link_point_map]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  REQUIRE_THROWS_WITH(test::mapFromYaml("map/link_point", "{link: panda_hand}", test::robotRoot(*robot), robot),
                      "robot 'panda' has no frame 'panda_hand'");
  try {
    test::mapFromYaml("map/link_point", "{link: panda_hand}", test::robotRoot(*robot), robot);
  } catch (const ParameterError& error) {
    CHECK(error.parameter() == "link");
    CHECK(error.note() == "did you mean 'panda_hand_tcp'?");
  }
  REQUIRE_THROWS_WITH(test::mapFromYaml("map/link_point", "{link: [a, b]}", test::robotRoot(*robot), robot),
                      "params.yaml:1:8: error: /tree/test (map/link_point): parameter 'link' has the wrong type; got a "
                      "list, expected a string");
  REQUIRE_THROWS_WITH(test::mapFromYaml("map/link_point", "{link: panda_link8, offset: [0, 0]}",
                                        test::robotRoot(*robot), robot),
                      "params.yaml:1:29: error: /tree/test (map/link_point): parameter 'offset' has 2 entries; got "
                      "[0, 0], expected a list of 3 numbers");
}

TEST_CASE("map/link_point without a robot says so", "[link_point_map]") {
  REQUIRE_THROWS_WITH(test::mapFromYaml("map/link_point", "{link: a}", test::vectorSpace(3)),
                      "needs a robot, and this tree has none");
}
