// map/collision: its parameters, its construction (bodies and obstacles, the pair plan, FCL objects) and its
// description for rmpkit describe. The per-step evaluation is in collision_evaluation.cpp.
#include "collision_map.hpp"
#include "support_distance.hpp"

#include <algorithm>
#include <sstream>

#include "fcl_distance.hpp"

namespace rmpkit::collision {
namespace {

/// FCL objects for the bodies and obstacles of the pairs FCL answers (made once, shared by every workspace).
void attachFclObjects(const std::vector<Pair>& pairs, std::vector<Body>& bodies, std::vector<Obstacle>& obstacles) {
  for (const Pair& pair : pairs) {
    if (pair.analytic) continue;
    Body& a = bodies[pair.a];
    if (!a.fcl) a.fcl = std::make_shared<const FclObject>(a.shape);
    if (pair.self) {
      Body& b = bodies[pair.b];
      if (!b.fcl) b.fcl = std::make_shared<const FclObject>(b.shape);
    } else {
      Obstacle& b = obstacles[pair.b];
      if (b.shape.kind == Shape::Kind::Plane)
        throw ParameterError("", "internal: a half-space pair of '" + pair.name_a + "' was sent to FCL");
      if (!b.fcl) b.fcl = std::make_shared<const FclObject>(b.shape);
    }
  }
}

}  // namespace

void CollisionMap::Settings::declare(ParamFields<Settings>& f) {
  using S = Settings;
  f.number("influence_radius", &S::influence_radius,
           "pairs farther apart than this are culled (rows beyond it read x = influence_radius)", "m")
      .min(0, true).max(5.0);
  f.boolean("world", &S::world, "check the robot's bodies against the world's obstacles");
  f.boolean("self_collision", &S::self_collision, "check pairs of robot bodies on non-adjacent links");
  f.list("allowed", &S::allowed, "link pairs never checked, each 'link_a link_b'");
  f.choice("cylinders", &S::cylinders,
           {{"capsule", CylinderAs::Capsule}, {"enclosing_capsule", CylinderAs::EnclosingCapsule},
            {"cylinder", CylinderAs::Cylinder}},
           "URDF cylinders as capsules of the same length, as capsules enclosing them (both exact without FCL), "
           "or as cylinders (exact without FCL, by their support functions)");
  f.choice("meshes", &S::meshes, {{"mesh", MeshAs::Mesh}, {"hull", MeshAs::Hull}},
           "the robot's mesh bodies by their triangles (a closed mesh has an inside) or by their convex hulls "
           "(faster; a signed distance inside); a mesh obstacle chooses with its own 'hull' key");
  f.integer("max_active_pairs", &S::max_active_pairs,
            "rows of the map: at most this many pairs act per step (the nearest); the default, the most, keeps every "
            "pair: a cap drops the farther ones abruptly in crowded places (issue #21's campaign)", "").min(1).max(4096);
  f.integer("always_overlapping_samples", &S::always_overlapping_samples,
            "self pairs that overlap in every one of this many random configurations (drawn from the experiment's "
            "seed) are skipped (0: none)", "")
      .min(0).max(100000);
  f.boolean("culling", &S::culling,
            "skip a pair whose bounding spheres are farther apart than influence_radius before its exact distance; "
            "off: every pair's distance every step (the same rows, only slower; for measuring what culling saves)");
}

ParamSchema CollisionMap::schema() { return ParamFields<Settings>::schema(); }

CollisionMap::CollisionMap(const PluginContext& context) : settings_(ParamFields<Settings>::read(context.params)) {
  if (!context.robot) throw ParameterError("", "needs a robot, and this tree has none");
  const RobotModel& robot = *context.robot;
  nv_ = robot.nv();
  bodies_ = buildBodies(robot, context.world, settings_.cylinders, settings_.meshes);
  if (settings_.world) obstacles_ = buildObstacles(context.world);
  PairPlanOptions options;
  options.allowed = allowedLinkPairs(robot, settings_.allowed);
  options.self_collision = settings_.self_collision;
  options.samples = settings_.always_overlapping_samples;
  options.seed = context.seed;  // the experiment's: `--seed` draws other configurations for the always-overlapping test
  // A box, cylinder or mesh body goes to FCL in every pair but against a half-space: its FCL object is made here, once,
  // rather than once for the plan's sampling and again for the map.
  for (Body& body : bodies_)
    if (!body.shape.sweptSphere()) body.fcl = std::make_shared<const FclObject>(body.shape);
  plan_ = planPairs(robot, bodies_, obstacles_, options);
  attachFclObjects(plan_.pairs, bodies_, obstacles_);
  if (plan_.pairs.empty())
    throw ParameterError("", "there is no pair to check: " + std::to_string(bodies_.size()) + " robot bodies, " +
                                 std::to_string(obstacles_.size()) + " obstacles" +
                                 (options.self_collision ? "" : ", self-collision off"),
                         "give the world obstacles, or turn on self_collision");
  rows_ = static_cast<int>(std::min<long long>(settings_.max_active_pairs, static_cast<long long>(plan_.pairs.size())));
}

CollisionMap::~CollisionMap() = default;

std::string CollisionMap::checkParent(const ParentSpace& parent) const {
  if (!parent.is_root || parent.robot == nullptr || parent.robot->nv() != nv_)
    return "reads the robot's kinematics, so it must hang directly below the root of the tree's robot";
  return {};
}

std::vector<std::string> CollisionMap::describe() const {
  std::vector<std::string> lines;
  const std::vector<Pair>& pairs = plan_.pairs;
  // How a pair is answered: "" in closed form, " (support functions)" (primitives, exact too), " (FCL)" (meshes, hulls).
  auto method = [&](const Pair& p) -> std::string {
    if (p.analytic) return "";
    const Shape& b = p.self ? bodies_[p.b].shape : obstacles_[p.b].shape;
    return bySupport(bodies_[p.a].shape, b) ? " (support functions)" : " (FCL)";
  };
  int self = 0, exact_pairs = 0;
  for (const Pair& p : pairs) self += p.self ? 1 : 0, exact_pairs += method(p) == " (FCL)" ? 0 : 1;
  std::ostringstream head;
  head << pairs.size() << " pairs checked (" << pairs.size() - self << " robot-world, " << self
       << " self-collision; " << exact_pairs << " exact without FCL), " << rows_ << " rows, influence radius "
       << settings_.influence_radius << " m";
  lines.push_back(head.str());
  std::ostringstream skipped;
  skipped << "not checked: " << plan_.count(SkipReason::Adjacent) << " body pairs on the same or adjacent links, "
          << plan_.count(SkipReason::Allowed) << " allowed, " << plan_.count(SkipReason::AlwaysOverlapping)
          << " overlapping in all " << plan_.samples << " sampled configurations (seed " << plan_.seed << "), "
          << plan_.count(SkipReason::Static) << " fixed body / static obstacle";
  lines.push_back(skipped.str());
  for (const auto& b : bodies_)
    lines.push_back("body " + b.name + ": " + kindName(b.shape.kind) + (b.moves ? "" : " (fixed to the world)"));
  for (const Pair& p : pairs)
    if (p.self) lines.push_back("self pair: " + p.name_a + " ~ " + p.name_b + method(p));
  // Every skipped pair, grouped by reason: "always overlapping, not checked: a ~ b".
  for (int reason = 0; reason < kSkipReasons; ++reason)
    for (const SkippedPair& s : plan_.skipped)
      if (static_cast<int>(s.reason) == reason)
        lines.push_back(std::string(skipReasonName(s.reason)) + ", not checked: " + s.name_a + " ~ " + s.name_b);
  return lines;
}

}  // namespace rmpkit::collision
