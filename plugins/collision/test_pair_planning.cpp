// map/collision's pair planning alone (pair_planning.hpp): the reason of every skipped pair on a robot written for the
// test, the seed and the sample count of the always-overlapping test, and the Panda's plan over seeds.
#include <algorithm>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "test_helpers.hpp"

using namespace rmpkit;
using namespace rmpkit::collision;
using namespace rmpkit::collision::test_helpers;

namespace {

// Three prismatic sliders along x, y, z, a tip fixed 0.5 m above the last one, every frame axis-aligned:
// slider1 at (x, 0, 0), slider2 at (x, y, 0), slider3 at (x, y, z), x, y in [0.5, 1.5] m, z in [-0.5, 0.5] m.
// Bodies (spheres but the plate): base/foot r 0.1 at the origin and base/plate, a 4 x 4 x 0.1 m box at the origin, both
// fixed to the world; slider1/s1 r 0.05, slider2/puck r 0.05 (inside the plate wherever x, y are: always
// overlapping), slider3/ball r 0.2 (cuts the plate for |z| < 0.25 m: half the configurations), tip/tip_ball r 0.05
// (cuts it for z < -0.4 m).
const char* kSliders = R"(<robot name="sliders">
  <link name="base">
    <collision name="foot"><geometry><sphere radius="0.1"/></geometry></collision>
    <collision name="plate"><geometry><box size="4 4 0.1"/></geometry></collision>
  </link>
  <link name="slider1"><collision name="s1"><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="slider2"><collision name="puck"><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="slider3"><collision name="ball"><geometry><sphere radius="0.2"/></geometry></collision></link>
  <link name="tip"><collision name="tip_ball"><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="prismatic"><parent link="base"/><child link="slider1"/><axis xyz="1 0 0"/>
    <limit lower="0.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="slider1"/><child link="slider2"/><axis xyz="0 1 0"/>
    <limit lower="0.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="j3" type="prismatic"><parent link="slider2"/><child link="slider3"/><axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="slider3"/><child link="tip"/><origin xyz="0 0 0.5"/></joint>
</robot>)";

std::shared_ptr<const RobotModel> sliders() {
  return std::make_shared<const RobotModel>(RobotModel::fromUrdfString(kSliders, "sliders.urdf"));
}

/// A static wall far away and a moving drone.
World slidersWorld() {
  World world;
  world.obstacles = loadObstacles({"{name: wall, type: box, size: [0.1, 2, 2], position: [5, 0, 0]}",
                                   "{name: drone, type: sphere, radius: 0.1, position: [0, 3, 1], "
                                   "motion: {type: linear, amplitude: [0.5, 0, 0], period: 2}}"});
  return world;
}

/// "a ~ b" of every skipped pair with that reason, in plan order.
std::vector<std::string> skippedNames(const PairPlan& plan, SkipReason reason) {
  std::vector<std::string> names;
  for (const auto& s : plan.skipped)
    if (s.reason == reason) names.push_back(s.name_a + " ~ " + s.name_b);
  return names;
}

/// "a ~ b" of every checked self pair.
std::vector<std::string> selfPairNames(const PairPlan& plan) {
  std::vector<std::string> names;
  for (const auto& p : plan.pairs)
    if (p.self) names.push_back(p.name_a + " ~ " + p.name_b);
  return names;
}

/// The skipped pairs as set of "reason: a ~ b", and the checked pairs, for comparing two plans.
std::string planText(const PairPlan& plan) {
  std::string text;
  for (const auto& s : plan.skipped) text += std::string(skipReasonName(s.reason)) + ": " + s.name_a + " ~ " + s.name_b + "\n";
  for (const auto& p : plan.pairs) text += "checked: " + p.name_a + " ~ " + p.name_b + (p.analytic ? "\n" : " (FCL)\n");
  return text;
}

PairPlan planSliders(int samples, unsigned long long seed, const World& world = slidersWorld()) {
  const auto robot = sliders();
  PairPlanOptions options;
  options.allowed = allowedLinkPairs(*robot, {"slider3 slider1"});
  options.samples = samples;
  options.seed = seed;
  return planPairs(*robot, buildBodies(*robot, &world, CylinderAs::Capsule), buildObstacles(&world), options);
}

}  // namespace

TEST_CASE("pair planning: every skipped pair of a robot written for the test has its reason", "[collision][pairs]") {
  const PairPlan plan = planSliders(200, 3);
  // Same rigid group (ball and tip_ball: a fixed joint), or one moving joint apart.
  CHECK(skippedNames(plan, SkipReason::Adjacent) ==
        std::vector<std::string>{"base/foot ~ base/plate", "base/foot ~ slider1/s1", "base/plate ~ slider1/s1",
                                 "slider1/s1 ~ slider2/puck", "slider2/puck ~ slider3/ball",
                                 "slider2/puck ~ tip/tip_ball", "slider3/ball ~ tip/tip_ball"});
  // 'slider3 slider1' names the links, in either order; tip/tip_ball is on link tip, so s1 ~ tip_ball stays checked.
  CHECK(skippedNames(plan, SkipReason::Allowed) == std::vector<std::string>{"slider1/s1 ~ slider3/ball"});
  // The swept sphere first: the puck against the plate (not in closed form: by the support functions).
  CHECK(skippedNames(plan, SkipReason::AlwaysOverlapping) == std::vector<std::string>{"slider2/puck ~ base/plate"});
  // The bodies fixed to the world against the static wall; against the moving drone they are checked.
  CHECK(skippedNames(plan, SkipReason::Static) == std::vector<std::string>{"base/foot ~ wall", "base/plate ~ wall"});
  CHECK(selfPairNames(plan) == std::vector<std::string>{"base/foot ~ slider2/puck", "base/foot ~ slider3/ball",
                                                        "base/foot ~ tip/tip_ball", "slider3/ball ~ base/plate",
                                                        "tip/tip_ball ~ base/plate", "slider1/s1 ~ tip/tip_ball"});
  CHECK(plan.pairs.size() == 6 + 10);  // 6 self pairs, 6 bodies x 2 obstacles but the 2 static ones
  CHECK(plan.skipped.size() == 7 + 1 + 1 + 2);
  CHECK(plan.count(SkipReason::Adjacent) == 7);
  CHECK(plan.count(SkipReason::Static) == 2);
  for (std::size_t k = 0; k < 10; ++k) CHECK_FALSE(plan.pairs[k].self);  // robot-world first, then self
  CHECK((plan.samples == 200 && plan.seed == 3));
}

TEST_CASE("pair planning: the same seed gives the same plan, and with few samples the seed decides", "[collision][pairs]") {
  CHECK(planText(planSliders(200, 7)) == planText(planSliders(200, 7)));
  CHECK(planText(planSliders(1, 7)) == planText(planSliders(1, 7)));
  // One configuration: the ball, which cuts the plate in half of them, is skipped for some seeds and not for others;
  // with 200 (the default) it never is: P = 0.5^200.
  const std::string half = "slider3/ball ~ base/plate";
  int skipped_with_one = 0;
  for (unsigned long long seed = 0; seed < 20; ++seed) {
    const auto one = skippedNames(planSliders(1, seed), SkipReason::AlwaysOverlapping);
    skipped_with_one += std::count(one.begin(), one.end(), half) > 0;
    CHECK(skippedNames(planSliders(200, seed), SkipReason::AlwaysOverlapping) ==
          std::vector<std::string>{"slider2/puck ~ base/plate"});
  }
  CHECK(skipped_with_one > 0);
  CHECK(skipped_with_one < 20);
  // The 64-bit seed is used whole: seeds that differ in the high half only draw other configurations.
  int differ = 0;
  for (unsigned long long seed = 0; seed < 20; ++seed)
    differ += planText(planSliders(1, seed)) != planText(planSliders(1, seed + (1ULL << 32)));
  CHECK(differ > 0);
}

TEST_CASE("pair planning: 0 samples skip nothing as overlapping, more samples a subset of what fewer skip",
          "[collision][pairs]") {
  for (unsigned long long seed = 0; seed < 10; ++seed) {
    INFO("seed " << seed);
    CHECK(planSliders(0, seed).count(SkipReason::AlwaysOverlapping) == 0);
    CHECK(selfPairNames(planSliders(0, seed)).size() == 7);  // the puck against the plate is checked then
    std::set<std::string> fewer;
    for (const int samples : {1, 2, 5, 20, 200}) {
      const auto names = skippedNames(planSliders(samples, seed), SkipReason::AlwaysOverlapping);
      const std::set<std::string> more(names.begin(), names.end());
      INFO(samples << " samples");
      CHECK(more.count("slider2/puck ~ base/plate") == 1);
      if (samples > 1) CHECK(std::includes(fewer.begin(), fewer.end(), more.begin(), more.end()));
      fewer = more;
    }
  }
}

TEST_CASE("pair planning: self_collision off plans no self pair and lists none as skipped", "[collision][pairs]") {
  const auto robot = sliders();
  const World world = slidersWorld();
  PairPlanOptions options;
  options.self_collision = false;
  const PairPlan plan = planPairs(*robot, buildBodies(*robot, &world, CylinderAs::Capsule), buildObstacles(&world), options);
  CHECK(selfPairNames(plan).empty());
  CHECK(plan.pairs.size() == 10);
  CHECK(plan.skipped.size() == 2);  // the static ones only
  CHECK(plan.count(SkipReason::Static) == 2);
}

TEST_CASE("pair planning: allowed entries are two link names, else an error naming the entry", "[collision][pairs]") {
  const auto robot = sliders();
  CHECK(allowedLinkPairs(*robot, {"tip base", "slider1 slider2"}) ==
        std::vector<std::pair<int, int>>{{robot->linkIndex("base"), robot->linkIndex("tip")},
                                         {robot->linkIndex("slider1"), robot->linkIndex("slider2")}});
  try {
    allowedLinkPairs(*robot, {"base tip", "slider1 slider2 slider3"});
    FAIL("no error");
  } catch (const ParameterError& error) {
    CHECK(error.parameter() == "allowed");
    CHECK(error.index() == 1);
    CHECK(std::string(error.what()) == "entry 'slider1 slider2 slider3' is not two link names separated by a space");
  }
  try {
    allowedLinkPairs(*robot, {"base slider4"});
    FAIL("no error");
  } catch (const ParameterError& error) {
    CHECK(std::string(error.what()) == "robot 'sliders' has no link 'slider4'");
    CHECK_THAT(error.note(), Catch::Contains("slider1"));
  }
}

TEST_CASE("pair planning: the Panda's plan is the same for seeds 0 to 20 and the old fixed seed 12345",
          "[collision][pairs]") {
  // Measured with 200000 configurations: the five skipped pairs overlap in all of them, the next most overlapping
  // pair (the upper arm against link 4's offset capsule) in 46 %, so 200 samples skip it with P = 0.46^200 < 1e-67.
  const auto robot = test::loadRobot("panda/panda.urdf");
  const std::vector<Body> bodies = buildBodies(*robot, nullptr, CylinderAs::Capsule);
  PairPlanOptions options;
  options.seed = 12345;
  const std::string reference = planText(planPairs(*robot, bodies, {}, options));
  for (unsigned long long seed = 0; seed <= 20; ++seed) {
    options.seed = seed;
    const PairPlan plan = planPairs(*robot, bodies, {}, options);
    INFO("seed " << seed);
    CHECK(planText(plan) == reference);
    CHECK(skippedNames(plan, SkipReason::AlwaysOverlapping) ==
          std::vector<std::string>{"panda_link2/link2_upper_arm ~ panda_link4/link4_elbow",
                                   "panda_link3/link3_elbow ~ panda_link5/link5_forearm",
                                   "panda_link3/link3_elbow ~ panda_link5/link5_lower_forearm",
                                   "panda_link5/link5_wrist ~ panda_link7/link7_body",
                                   "panda_link5/link5_wrist ~ panda_link7/link7_flange"});
  }
}

TEST_CASE("map/collision takes the experiment's seed and describes every skipped pair with its reason",
          "[collision][pairs]") {
  const auto robot = sliders();
  const World world = slidersWorld();
  const Parameters params = parseParameters("{allowed: ['slider1 slider3']}", CollisionMap::schema(), "params.yaml",
                                            "/tree/collision", "map/collision");
  const ParentSpace parent = test::robotRoot(*robot);
  const std::string path = "/tree/collision";
  const CollisionMap map(PluginContext{params, parent, robot, path, 42, &world});
  CHECK(map.plan().seed == 42);
  const std::vector<std::string> lines = map.describe();
  auto has = [&](const std::string& line) { return std::find(lines.begin(), lines.end(), line) != lines.end(); };
  // Every pair exact without FCL: 13 in closed form, the plate (a box) against the drone, the ball and the tip ball
  // by the support functions.
  CHECK(has("16 pairs checked (10 robot-world, 6 self-collision; 16 exact without FCL), 16 rows, influence radius 0.3 m"));
  CHECK(has("not checked: 7 body pairs on the same or adjacent links, 1 allowed, 1 overlapping in all 200 sampled "
            "configurations (seed 42), 2 fixed body / static obstacle"));
  CHECK(has("same or adjacent links, not checked: slider3/ball ~ tip/tip_ball"));
  CHECK(has("allowed, not checked: slider1/s1 ~ slider3/ball"));
  CHECK(has("always overlapping, not checked: slider2/puck ~ base/plate"));
  CHECK(has("fixed body / static obstacle, not checked: base/plate ~ wall"));
  CHECK(has("self pair: slider3/ball ~ base/plate (support functions)"));
}
