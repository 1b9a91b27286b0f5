// rmp/keep_out_box: the conformance battery, its parameter errors by message, its geometry and a closed loop.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>
#include <Eigen/Cholesky>

#include "conformance/conformance.hpp"
#include "support/plugin_test.hpp"

using namespace rmpkit;

RMPKIT_CONFORMANCE_TESTS("rmp/keep_out_box")

namespace {

const char* kBox = "{center: [1, 2, 3], size: [0.2, 0.4, 0.6], radius: 0.1, k_p: 40, k_d: 10, metric: 20}";

/// The signed distance to the box of kBox, written out by cases.
double boxDistance(const Eigen::Vector3d& x) {
  const Eigen::Vector3d half(0.1, 0.2, 0.3);
  const Eigen::Vector3d excess = (x - Eigen::Vector3d(1, 2, 3)).cwiseAbs() - half;
  return excess.maxCoeff() > 0 ? excess.cwiseMax(0.0).norm() : excess.maxCoeff();
}

}  // namespace

TEST_CASE("rmp/keep_out_box rejects bad parameters with located messages", "[keep_out_box]") {
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/keep_out_box", "{size: [0.1, 0, 0.1]}", test::vectorSpace(3)),
                      Catch::Contains("/tree/test (rmp/keep_out_box): parameter 'size'") &&
                          Catch::Contains("must be > 0"));
  REQUIRE_THROWS_WITH(test::leafFromYaml("rmp/keep_out_box", "{center: [1, 2]}", test::vectorSpace(3)),
                      Catch::Contains("parameter 'center'") && Catch::Contains("3 numbers"));
  const auto leaf = test::leafFromYaml("rmp/keep_out_box", "{}", test::vectorSpace(7));
  CHECK(leaf->checkParent(test::vectorSpace(7)) == "acts on a space of dimension 3, but its parent has dimension 7");
}

TEST_CASE("rmp/keep_out_box pushes along the box's outward normal within its radius only", "[keep_out_box]") {
  const auto leaf = test::leafFromYaml("rmp/keep_out_box", kBox, test::vectorSpace(3));
  const Eigen::Vector3d rest = Eigen::Vector3d::Zero();
  SECTION("beyond the radius: nothing") {
    const auto rmp = test::evaluateLeaf(*leaf, Eigen::Vector3d(1.25, 2, 3), rest);
    REQUIRE(rmp.ok);
    CHECK(rmp.f.norm() == 0.0);
    CHECK(rmp.M.norm() == 0.0);
  }
  SECTION("in front of a face: along the face normal, k_p s² with s = (r − d) / r") {
    const Eigen::Vector3d x(1.15, 2.05, 3.1);  // 0.05 beyond the +x face
    const auto rmp = test::evaluateLeaf(*leaf, x, rest);
    REQUIRE(rmp.ok);
    const double s = (0.1 - boxDistance(x)) / 0.1;
    CHECK(s == Approx(0.5));
    CHECK(rmp.M.isApprox(20 * s * s * Eigen::Vector3d::UnitX() * Eigen::Vector3d::UnitX().transpose()));
    CHECK(rmp.f.isApprox(20 * s * s * 40 * s * s * Eigen::Vector3d::UnitX()));
  }
  SECTION("beside an edge: along the direction from the nearest edge point") {
    const Eigen::Vector3d x(1.13, 2.24, 3.0);  // 0.03 beyond +x, 0.04 beyond +y: distance 0.05
    const auto rmp = test::evaluateLeaf(*leaf, x, rest);
    REQUIRE(rmp.ok);
    CHECK(boxDistance(x) == Approx(0.05));
    CHECK(rmp.f.normalized().isApprox(Eigen::Vector3d(0.6, 0.8, 0)));
    CHECK(test::isSymmetricPsd(rmp.M));
  }
  SECTION("approaching adds damping, leaving does not") {
    const Eigen::Vector3d x(1.15, 2, 3);
    const auto still = test::evaluateLeaf(*leaf, x, rest);
    const auto approaching = test::evaluateLeaf(*leaf, x, Eigen::Vector3d(-1, 0, 0));
    const auto leaving = test::evaluateLeaf(*leaf, x, Eigen::Vector3d(1, 0, 0));
    CHECK(approaching.f.x() == Approx(still.f.x() + 20 * 0.25 * 10 * 0.5 * 1.0));
    CHECK(leaving.f.x() == Approx(still.f.x()));
  }
  SECTION("inside: out through the nearest face, harder than at the surface") {
    const auto rmp = test::evaluateLeaf(*leaf, Eigen::Vector3d(1, 2.15, 3), rest);  // nearest: the +y face
    REQUIRE(rmp.ok);
    CHECK(rmp.f.normalized().isApprox(Eigen::Vector3d::UnitY()));
    CHECK(rmp.f.y() > 20 * 40);
  }
}

TEST_CASE("rmp/keep_out_box keeps a point mass pulled through the box outside it", "[keep_out_box]") {
  // ẍ resolved from the two RMPs as the tree's root would: (M_box + M_goal)⁻¹ (f_box + f_goal).
  const auto box = test::leafFromYaml("rmp/keep_out_box", kBox, test::vectorSpace(3));
  const auto goal = test::leafFromYaml("rmp/position_target", "{goal: [1, 2.4, 3], k_p: 20, k_d: 10}",
                                       test::vectorSpace(3));
  Eigen::Vector3d x(1, 1.6, 3), xd = Eigen::Vector3d::Zero();  // goal behind the box along +y
  double closest = boxDistance(x);
  const double dt = 1e-3;
  for (int step = 0; step < 6000; ++step) {
    const auto box_rmp = test::evaluateLeaf(*box, x, xd), goal_rmp = test::evaluateLeaf(*goal, x, xd);
    const Eigen::Matrix3d M = box_rmp.M + goal_rmp.M;
    xd += dt * M.ldlt().solve(box_rmp.f + goal_rmp.f);
    x += dt * xd;
    closest = std::min(closest, boxDistance(x));
  }
  INFO("closest approach " << closest << " m, final x " << x.transpose());
  CHECK(closest > 0.0);                  // never inside
  CHECK(xd.norm() < 1e-3);               // at rest, in front of the -y face,
  CHECK(x.y() < 2.0 - 0.2);
  // where the pulls balance: m k_g = w s² k_p s² (goal: metric 1, acceleration 20; box: w = 20, k_p = 40)
  const double s = std::pow(1.0 * 20.0 / (20.0 * 40.0), 0.25);
  CHECK(boxDistance(x) == Approx(0.1 * (1.0 - s)).margin(1e-3));
}
