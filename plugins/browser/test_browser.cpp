// input/browser: refuses to start without a served page, ramps towards the page's direction like a stick, and fails
// (u = 0) for a stale message, a page that went away or another dimension; no allocation per step.
#include <catch2/catch.hpp>

#include "rmpkit/configuration.hpp"
#include "rmpkit/controller.hpp"
#include "rmpkit/live/device_input.hpp"
#include "rmpkit/live/live_frame.hpp"
#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

std::string config(const std::string& input) {
  return "robot:\n  urdf: " + test::sourcePath("robots/planar_3link/planar_3link.urdf") + "\n"
         "tree:\n  tool:\n    type: map/link_point\n    params: {link: tool}\n"
         "    children:\n      calm: {type: rmp/damping}\n" + input +
         "simulation: {duration: 1.0, dt: 0.01}\n";
}

const std::string kInput = "input_space: {nodes: [/tree/tool], select: [0, 1], scale: [0.5, 0.5]}\n"
                           "input: {type: input/browser, params: {push: 0.8, ramp: 0.1, timeout: 0.5}}\n";

/// What the page's server stores after a good message: directions, connected, stamped now.
void pageSends(double a, double b, int dim = 2, bool connected = true) {
  live::BrowserInputSample s;
  s.direction[0] = a;
  s.direction[1] = b;
  s.dim = dim;
  s.connected = connected;
  s.stamp_ns = live::monotonicNanoseconds();
  live::browserInputChannel().store(s);
}

}  // namespace

TEST_CASE("input/browser needs an input space and a served page", "[browser]") {
  try {
    loadConfigurationFromString(config("input: {type: input/browser}\n"), "page.yaml", "");
    FAIL("no error");
  } catch (const ConfigError& error) {
    CHECK_THAT(error.what(), Catch::Contains("needs the operator's input manifold H (the page drives H's coordinates); "
                                             "add an input_space section"));
  }
  const Configuration c = loadConfigurationFromString(config(kInput), "page.yaml", "");
  Controller controller(c);
  const auto* device = dynamic_cast<const live::DeviceInput*>(c.input.get());
  REQUIRE(device != nullptr);
  live::browserPageServed().store(false);
  CHECK_THROWS_WITH(device->start(const_cast<Workspace*>(controller.inputWorkspace())),
                    "input/browser: error: no page is served; run rmpkit live with --serve [ADDR:]PORT and open the "
                    "address it prints");
  controller.step(c.q0, c.qd0, 0.0);
  CHECK(controller.faults().input_failed);  // not started
}

TEST_CASE("input/browser ramps to push times the page's direction and fails safe when the page stops", "[browser]") {
  const Configuration c = loadConfigurationFromString(config(kInput), "page.yaml", "");
  Controller controller(c);
  const auto* device = dynamic_cast<const live::DeviceInput*>(c.input.get());
  live::browserPageServed().store(true);
  device->start(const_cast<Workspace*>(controller.inputWorkspace()));
  const Eigen::VectorXd q = c.q0, v = Eigen::VectorXd::Zero(q.size());
  auto state = [&] { return device->deviceState(controller.inputWorkspace()); };

  pageSends(1.0, -0.5);
  controller.step(q, v, 0.0);
  // dt 0.01 and ramp 0.1: at most 0.1 of a full push per step, towards (0.8, -0.4).
  CHECK(controller.input()[0] == Approx(0.1).margin(1e-12));
  CHECK(controller.input()[1] == Approx(-0.1).margin(1e-12));
  for (int i = 0; i < 10; ++i) controller.step(q, v, 0.0);
  CHECK(controller.input()[0] == Approx(0.8));
  CHECK(controller.input()[1] == Approx(-0.4));
  CHECK(state().connected);
  CHECK_FALSE(state().stale);
  test::startCountingAllocations();
  for (int i = 0; i < 100; ++i) controller.step(q, v, 0.0);
  CHECK(test::stopCountingAllocations() == 0);

  SECTION("a message older than timeout is stale: u = 0") {
    live::BrowserInputSample old;
    old.dim = 2;
    old.direction[0] = 1.0;
    old.connected = true;
    old.stamp_ns = live::monotonicNanoseconds() - 600000000;  // 0.6 s ago, timeout 0.5 s
    live::browserInputChannel().store(old);
    controller.step(q, v, 0.0);
    CHECK(state().stale);
    CHECK(controller.faults().input_failed);
    CHECK(controller.input().isZero());
  }
  SECTION("the page went away: not connected, u = 0") {
    pageSends(1.0, 0.0, 2, false);
    controller.step(q, v, 0.0);
    CHECK_FALSE(state().connected);
    CHECK(controller.input().isZero());
  }
  SECTION("a sample of another dimension is not used") {
    pageSends(1.0, 0.0, 3);
    controller.step(q, v, 0.0);
    CHECK_FALSE(state().connected);
    CHECK(controller.input().isZero());
  }
  live::browserPageServed().store(false);
}
