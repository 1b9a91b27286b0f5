#include "collision_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>

#include <Eigen/Dense>

#include <rmpkit/kinematics.hpp>

#include "fcl_distance.hpp"

namespace rmpkit::collision {
namespace {

/// Per-node state: this step's poses and pair geometry, the rows' pairs, FCL scratch, metrics.
struct CollisionWorkspace : Workspace {
  std::vector<Pose> body_pose;                 // world pose of each body's shape frame
  std::vector<Eigen::Vector3d> body_bound;     // world centre of each body's bounding sphere
  std::vector<ObstacleState> obstacle_state;   // this step's obstacle frames and motion
  std::vector<Pose> obstacle_pose;             // world pose of each obstacle's shape frame
  std::vector<Eigen::Vector3d> obstacle_bound;
  std::vector<PairGeometry> geometry;          // per pair, valid for the pairs checked this step
  std::vector<Eigen::Vector3d> last_normal;    // per pair: fallback where FCL gives no normal
  std::vector<int> candidates;                 // pairs within the radius this step
  Eigen::MatrixXd Ja, Jb;                      // 3 x nv point Jacobians
  FclScratch fcl;
  double min_clearance = 0.0;  // smallest distance of the checked pairs, else the smallest broad-phase gap
  int closest = -1;
  int checked = 0;
};

/// How URDF cylinders become shapes (parameter 'cylinders').
enum class CylinderAs { Capsule, EnclosingCapsule, Cylinder };

Shape shapeOfBody(const CollisionBody& body, CylinderAs cylinders, const std::string& link) {
  Shape shape;
  shape.origin = body.origin;
  shape.radius = body.radius;
  shape.half_length = 0.5 * body.length;
  switch (body.shape) {
    case CollisionBody::Shape::Sphere: shape.kind = Shape::Kind::Sphere; break;
    case CollisionBody::Shape::Capsule: shape.kind = Shape::Kind::Capsule; break;
    case CollisionBody::Shape::Cylinder:
      shape.kind = cylinders == CylinderAs::Cylinder ? Shape::Kind::Cylinder : Shape::Kind::Capsule;
      // Same overall length: the caps end where the cylinder ends.
      if (cylinders == CylinderAs::Capsule) shape.half_length = std::max(0.5 * body.length - body.radius, 0.0);
      break;
    case CollisionBody::Shape::Box:
      shape.kind = Shape::Kind::Box;
      shape.half_size = 0.5 * body.box_size;
      break;
    case CollisionBody::Shape::Mesh: {
      shape.kind = Shape::Kind::Mesh;
      if (body.mesh_path.empty())
        throw ParameterError("", "collision body '" + body.name + "' of link '" + link + "': mesh '" +
                                     body.mesh_filename + "' cannot be resolved to a file",
                             "replace the link's bodies by primitives in robot.collision_bodies");
      try {
        shape.mesh = std::make_shared<const TriangleMesh>(loadMesh(body.mesh_path, body.mesh_scale));
      } catch (const MeshError& problem) {
        throw ParameterError("", "collision body '" + body.name + "' of link '" + link + "': cannot read mesh file '" +
                                     body.mesh_path + "': " + problem.what(),
                             "replace the link's bodies by primitives in robot.collision_bodies");
      }
      break;
    }
  }
  computeBound(shape);
  return shape;
}

Shape shapeOfObstacle(const ObstacleConfig& obstacle) {
  Shape shape;
  const Parameters& p = obstacle.params;
  if (obstacle.type == "sphere") shape.kind = Shape::Kind::Sphere;
  if (obstacle.type == "capsule") shape.kind = Shape::Kind::Capsule;
  if (obstacle.type == "cylinder") shape.kind = Shape::Kind::Cylinder;
  if (obstacle.type == "box") shape.kind = Shape::Kind::Box, shape.half_size = 0.5 * p.vector("size");
  if (obstacle.type == "plane") shape.kind = Shape::Kind::Plane;
  if (obstacle.type == "mesh") {
    shape.kind = Shape::Kind::Mesh;
    shape.mesh = obstacle.mesh ? obstacle.mesh
                               : std::make_shared<const TriangleMesh>(loadMesh(p.string("file"), p.vector("scale")));
  }
  if (p.has("radius")) shape.radius = p.number("radius");
  if (p.has("length")) shape.half_length = 0.5 * p.number("length");
  computeBound(shape);
  return shape;
}

/// Rigid groups: links joined by fixed joints form one rigid body.
std::vector<int> rigidGroups(const RobotModel& robot) {
  std::vector<int> group(robot.links().size());
  std::iota(group.begin(), group.end(), 0);
  auto find = [&](int i) {
    while (group[i] != i) i = group[i] = group[group[i]];
    return i;
  };
  for (const auto& joint : robot.joints())
    if (joint.type == JointType::Fixed) group[find(joint.child_link)] = find(joint.parent_link);
  for (std::size_t i = 0; i < group.size(); ++i) group[i] = find(static_cast<int>(i));
  return group;
}

bool sameOrAdjacent(const RobotModel& robot, const std::vector<int>& group, int link_a, int link_b) {
  const int ga = group[link_a], gb = group[link_b];
  if (ga == gb) return true;
  for (const auto& joint : robot.joints()) {
    if (joint.type == JointType::Fixed) continue;
    const int p = group[joint.parent_link], c = group[joint.child_link];
    if ((p == ga && c == gb) || (p == gb && c == ga)) return true;
  }
  return false;
}

Pose shapePose(const Pose& owner, const Shape& shape) { return owner * shape.origin; }

/// Narrow phase of one pair at the poses in the workspace; a pair's normal fallback is the last normal.
void pairGeometry(const Pair& pair, const std::vector<Body>& bodies, const std::vector<Obstacle>& obstacles,
                  CollisionWorkspace& ws, int index) {
  const Body& a = bodies[pair.a];
  const Shape& shape_b = pair.self ? bodies[pair.b].shape : obstacles[pair.b].shape;
  const Pose& pose_a = ws.body_pose[pair.a];
  const Pose& pose_b = pair.self ? ws.body_pose[pair.b] : ws.obstacle_pose[pair.b];
  PairGeometry& g = ws.geometry[index];
  if (pair.analytic) {
    distance(a.shape, pose_a, shape_b, pose_b, g);
  } else {
    g.normal = ws.last_normal[index];
    const FclObject& fcl_b = pair.self ? *bodies[pair.b].fcl : *obstacles[pair.b].fcl;
    fclDistance(*a.fcl, pose_a, fcl_b, pose_b, ws.fcl, g);
  }
  ws.last_normal[index] = g.normal;
}

}  // namespace

ParamSchema CollisionMap::schema() {
  ParamSchema s;
  s.number("influence_radius", "pairs farther apart than this are culled (rows beyond it read x = influence_radius)", "m")
      .defaultsTo(0.3).min(0, true).max(5.0);
  s.boolean("world", "check the robot's bodies against the world's obstacles").defaultsTo(true);
  s.boolean("self_collision", "check pairs of robot bodies on non-adjacent links").defaultsTo(true);
  s.list("allowed", "link pairs never checked, each 'link_a link_b'").defaultsTo(std::vector<std::string>{});
  s.enumeration("cylinders", {"capsule", "enclosing_capsule", "cylinder"},
                "URDF cylinders as capsules of the same length, as capsules enclosing them (both exact without FCL), "
                "or as cylinders (FCL)")
      .defaultsTo(std::string("capsule"));
  s.integer("max_active_pairs", "rows of the map: at most this many pairs act per step (the nearest)", "")
      .defaultsTo(32LL).min(1).max(4096);
  s.integer("always_overlapping_samples",
            "self pairs that overlap in every one of this many random configurations are skipped (0: none)", "")
      .defaultsTo(200LL).min(0).max(100000);
  s.boolean("culling",
            "skip a pair whose bounding spheres are farther apart than influence_radius before its exact distance; "
            "off: every pair's distance every step (the same rows, only slower; for measuring what culling saves)")
      .defaultsTo(true);
  return s;
}

CollisionMap::CollisionMap(const PluginContext& context)
    : radius_(context.params.number("influence_radius")), culling_(context.params.boolean("culling")) {
  if (!context.robot) throw ParameterError("", "needs a robot, and this tree has none");
  const RobotModel& robot = *context.robot;
  nv_ = robot.nv();
  const std::string& cylinder_text = context.params.string("cylinders");
  const CylinderAs capsules = cylinder_text == "capsule"             ? CylinderAs::Capsule
                              : cylinder_text == "enclosing_capsule" ? CylinderAs::EnclosingCapsule
                                                                     : CylinderAs::Cylinder;
  const std::vector<int> group = rigidGroups(robot);
  for (const auto& body : robotBodies(context.world, robot)) {
    const std::string& link = robot.links()[body.link].name;
    Body b;
    b.name = body.name.rfind(link + "/", 0) == 0 ? body.name : link + "/" + body.name;
    b.link = body.link;
    b.group = group[body.link];
    b.moves = !robot.links()[body.link].support_joints.empty();
    b.shape = shapeOfBody(body, capsules, link);
    bodies_.push_back(std::move(b));
  }
  if (context.world && context.params.boolean("world"))
    for (const auto& config : context.world->obstacles) {
      Obstacle o{config, config.motion.type != ObstacleMotion::Type::Static, shapeOfObstacle(config), nullptr};
      if (o.shape.kind == Shape::Kind::Box) o.box_slack = o.shape.bound_radius - o.shape.half_size.minCoeff();
      obstacles_.push_back(std::move(o));
    }

  // Allowed link pairs.
  std::vector<std::pair<int, int>> allowed;
  const std::vector<std::string> entries = context.params.list("allowed");
  for (std::size_t k = 0; k < entries.size(); ++k) {
    std::istringstream words(entries[k]);
    std::string first, second, extra;
    words >> first >> second;
    if (first.empty() || second.empty() || (words >> extra))
      throw ParameterError("allowed", "entry '" + entries[k] + "' is not two link names separated by a space",
                           "example: 'panda_link5 panda_link7'", static_cast<int>(k));
    int links[2];
    for (int side = 0; side < 2; ++side) {
      const std::string& name = side == 0 ? first : second;
      const auto index = robot.findLink(name);
      if (!index) {
        std::vector<std::string> names;
        for (const auto& l : robot.links()) names.push_back(l.name);
        const std::string note = suggestionNote(name, names, "its links");
        throw ParameterError("allowed", "robot '" + robot.name() + "' has no link '" + name + "'",
                             note.substr(note.find("note: ") + 6), static_cast<int>(k));
      }
      links[side] = *index;
    }
    allowed.emplace_back(std::min(links[0], links[1]), std::max(links[0], links[1]));
  }

  // Self pairs: every two bodies on links that are neither the same rigid group nor joined by one joint.
  std::vector<Pair> self;
  if (context.params.boolean("self_collision")) {
    for (std::size_t i = 0; i < bodies_.size(); ++i)
      for (std::size_t j = i + 1; j < bodies_.size(); ++j) {
        const Body& a = bodies_[i];
        const Body& b = bodies_[j];
        if (sameOrAdjacent(robot, group, a.link, b.link)) {
          ++skipped_adjacent_;
          continue;
        }
        const std::pair<int, int> key(std::min(a.link, b.link), std::max(a.link, b.link));
        if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) {
          ++skipped_allowed_;
          continue;
        }
        if (!a.moves && !b.moves) continue;
        Pair pair;
        // The swept sphere first, so that more pairs are analytic.
        const bool swap = !a.shape.sweptSphere() && b.shape.sweptSphere();
        pair.a = static_cast<int>(swap ? j : i);
        pair.b = static_cast<int>(swap ? i : j);
        pair.self = true;
        pair.analytic = bodies_[pair.a].shape.sweptSphere() && bodies_[pair.b].shape.sweptSphere();
        pair.name_a = bodies_[pair.a].name;
        pair.name_b = bodies_[pair.b].name;
        self.push_back(pair);
      }
  }

  // Skip self pairs that overlap in every sampled configuration: no motion can separate them.
  samples_ = static_cast<int>(context.params.integer("always_overlapping_samples"));
  for (const Pair& pair : self)
    if (!pair.analytic)
      for (const int index : {pair.a, pair.b})
        if (!bodies_[index].fcl) bodies_[index].fcl = std::make_shared<const FclObject>(bodies_[index].shape);
  if (samples_ > 0 && !self.empty()) {
    FclScratch scratch;
    std::vector<int> overlapping(self.size(), 0);
    Kinematics kinematics(robot);
    std::mt19937 rng(12345);
    Eigen::VectorXd q = robot.neutralConfiguration();
    const Eigen::VectorXd v = Eigen::VectorXd::Zero(robot.nv());
    for (int k = 0; k < samples_; ++k) {
      for (const auto& joint : robot.joints()) {
        if (joint.nq != 1) continue;
        const double lo = std::isfinite(joint.limits.lower) ? joint.limits.lower : -M_PI;
        const double hi = std::isfinite(joint.limits.upper) ? joint.limits.upper : M_PI;
        q[joint.q_index] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      kinematics.update(q, v);
      for (std::size_t p = 0; p < self.size(); ++p) {
        const Body& a = bodies_[self[p].a];
        const Body& b = bodies_[self[p].b];
        PairGeometry g;
        const Pose pose_a = shapePose(kinematics.linkPose(a.link), a.shape);
        const Pose pose_b = shapePose(kinematics.linkPose(b.link), b.shape);
        if (self[p].analytic) distance(a.shape, pose_a, b.shape, pose_b, g);
        else fclDistance(*a.fcl, pose_a, *b.fcl, pose_b, scratch, g);
        if (g.distance < 0.0) ++overlapping[p];
      }
    }
    std::vector<Pair> kept;
    for (std::size_t p = 0; p < self.size(); ++p) {
      if (overlapping[p] == samples_) skipped_always_.push_back(self[p].name_a + " ~ " + self[p].name_b);
      else kept.push_back(self[p]);
    }
    self = std::move(kept);
  }

  // World pairs: every body against every obstacle, except fixed bodies against static obstacles.
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    for (std::size_t j = 0; j < obstacles_.size(); ++j) {
      if (!bodies_[i].moves && !obstacles_[j].moves) {
        ++skipped_static_;
        continue;
      }
      Pair pair;
      pair.a = static_cast<int>(i);
      pair.b = static_cast<int>(j);
      pair.analytic = analytic(bodies_[i].shape, obstacles_[j].shape);
      pair.name_a = bodies_[i].name;
      pair.name_b = obstacles_[j].config.name;
      pairs_.push_back(pair);
    }
  pairs_.insert(pairs_.end(), self.begin(), self.end());

  // FCL objects for the bodies and obstacles that have a pair FCL must answer.
  for (const Pair& pair : pairs_) {
    if (pair.analytic) continue;
    Body& a = bodies_[pair.a];
    if (!a.fcl) a.fcl = std::make_shared<const FclObject>(a.shape);
    if (pair.self) {
      Body& b = bodies_[pair.b];
      if (!b.fcl) b.fcl = std::make_shared<const FclObject>(b.shape);
    } else {
      Obstacle& b = obstacles_[pair.b];
      if (b.shape.kind == Shape::Kind::Plane)
        throw ParameterError("", "internal: a half-space pair of '" + pair.name_a + "' was sent to FCL");
      if (!b.fcl) b.fcl = std::make_shared<const FclObject>(b.shape);
    }
  }
  if (pairs_.empty())
    throw ParameterError("", "there is no pair to check: " + std::to_string(bodies_.size()) + " robot bodies, " +
                                 std::to_string(obstacles_.size()) + " obstacles" +
                                 (context.params.boolean("self_collision") ? "" : ", self-collision off"),
                         "give the world obstacles, or turn on self_collision");
  rows_ = static_cast<int>(std::min<long long>(context.params.integer("max_active_pairs"),
                                                static_cast<long long>(pairs_.size())));
}

CollisionMap::~CollisionMap() = default;

std::string CollisionMap::checkParent(const ParentSpace& parent) const {
  if (!parent.is_root || parent.robot == nullptr || parent.robot->nv() != nv_)
    return "reads the robot's kinematics, so it must hang directly below the root of the tree's robot";
  return {};
}

std::unique_ptr<Workspace> CollisionMap::createWorkspace(const ParentSpace&) const {
  auto ws = std::make_unique<CollisionWorkspace>();
  ws->body_pose.resize(bodies_.size());
  ws->body_bound.resize(bodies_.size());
  ws->obstacle_state.resize(obstacles_.size());
  ws->obstacle_pose.resize(obstacles_.size());
  ws->obstacle_bound.resize(obstacles_.size());
  ws->geometry.resize(pairs_.size());
  ws->last_normal.assign(pairs_.size(), Eigen::Vector3d::UnitZ());
  ws->candidates.reserve(pairs_.size());
  ws->Ja = Eigen::MatrixXd::Zero(3, nv_);
  ws->Jb = Eigen::MatrixXd::Zero(3, nv_);
  return ws;
}

bool CollisionMap::evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace* workspace) const {
  if (in.kinematics == nullptr || workspace == nullptr) return false;
  const Kinematics& kin = *in.kinematics;
  auto& ws = static_cast<CollisionWorkspace&>(*workspace);
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const Pose& link = kin.linkPose(bodies_[i].link);
    ws.body_pose[i] = shapePose(link, bodies_[i].shape);
    ws.body_bound[i] = link.transformPoint(bodies_[i].shape.bound_center);
  }
  for (std::size_t j = 0; j < obstacles_.size(); ++j) {
    ws.obstacle_state[j] = obstacleStateAt(obstacles_[j].config, in.t);
    ws.obstacle_pose[j] = ws.obstacle_state[j].pose;
    ws.obstacle_bound[j] = ws.obstacle_pose[j].transformPoint(obstacles_[j].shape.bound_center);
  }

  // Broad phase: bounding spheres (a half-space: the height of the body's sphere; a box: the sphere centre's distance
  // to the box); then the narrow phase.
  ws.candidates.clear();
  ws.checked = 0;
  ws.closest = -1;
  ws.min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const Pair& pair = pairs_[p];
    if (culling_) {
      const Body& a = bodies_[pair.a];
      double lower;
      if (pair.self) {
        lower = (ws.body_bound[pair.a] - ws.body_bound[pair.b]).norm() - a.shape.bound_radius -
                bodies_[pair.b].shape.bound_radius;
      } else if (obstacles_[pair.b].shape.kind == Shape::Kind::Plane) {
        const Pose& plane = ws.obstacle_pose[pair.b];
        lower = plane.R.col(2).dot(ws.body_bound[pair.a] - plane.t) - a.shape.bound_radius;
      } else {
        lower = (ws.body_bound[pair.a] - ws.obstacle_bound[pair.b]).norm() - a.shape.bound_radius -
                obstacles_[pair.b].shape.bound_radius;
        // A box's bounding sphere is loose for long thin boxes (a tank's wall panels put every body inside the
        // sphere of some panel): where the spheres do not cull, the body sphere's distance to the box itself may,
        // if it can exceed the sphere gap by enough.
        const Obstacle& b = obstacles_[pair.b];
        if (lower <= radius_ && b.shape.kind == Shape::Kind::Box && lower + b.box_slack > radius_)
          lower = pointBoxOutsideDistance(ws.obstacle_pose[pair.b], b.shape.half_size, ws.body_bound[pair.a]) -
                  a.shape.bound_radius;
      }
      if (lower > radius_) {
        if (ws.checked == 0 && lower < ws.min_clearance) ws.min_clearance = lower, ws.closest = static_cast<int>(p);
        continue;
      }
    }
    pairGeometry(pair, bodies_, obstacles_, ws, static_cast<int>(p));
    const double d = ws.geometry[p].distance;
    if (ws.checked++ == 0 || d < ws.min_clearance) ws.min_clearance = d, ws.closest = static_cast<int>(p);
    if (d < radius_) ws.candidates.push_back(static_cast<int>(p));
  }
  if (static_cast<int>(ws.candidates.size()) > rows_) {
    std::nth_element(ws.candidates.begin(), ws.candidates.begin() + rows_, ws.candidates.end(),
                     [&](int l, int r) { return ws.geometry[l].distance < ws.geometry[r].distance; });
    ws.candidates.resize(static_cast<std::size_t>(rows_));
  }
  std::sort(ws.candidates.begin(), ws.candidates.end());  // rows in pair order: deterministic

  // Rows: x = d, J = nᵀ(J(c_a) − J(c_b)), ẋ, and J̇ẏ with the exact second-order terms where known.
  out.J.setZero();
  out.x.setConstant(radius_);
  out.xd.setZero();
  out.Jdot_yd.setZero();
  for (std::size_t row = 0; row < ws.candidates.size(); ++row) {
    const int p = ws.candidates[row];
    const Pair& pair = pairs_[p];
    const PairGeometry& g = ws.geometry[p];
    const int link_a = bodies_[pair.a].link;
    const Eigen::Vector3d offset_a = kin.linkPose(link_a).R.transpose() * (g.c_a - kin.linkPose(link_a).t);
    kin.pointJacobian(link_a, offset_a, ws.Ja);
    const Eigen::Vector3d v_a = kin.pointVelocity(link_a, offset_a), acc_a = kin.pointJdotV(link_a, offset_a);
    const Eigen::Vector3d omega_a = kin.angularVelocity(link_a);
    Eigen::Vector3d v_b, acc_b, omega_b = Eigen::Vector3d::Zero();
    const auto r = static_cast<Eigen::Index>(row);
    if (pair.self) {
      const int link_b = bodies_[pair.b].link;
      const Eigen::Vector3d offset_b = kin.linkPose(link_b).R.transpose() * (g.c_b - kin.linkPose(link_b).t);
      kin.pointJacobian(link_b, offset_b, ws.Jb);
      v_b = kin.pointVelocity(link_b, offset_b);
      acc_b = kin.pointJdotV(link_b, offset_b);
      omega_b = kin.angularVelocity(link_b);
      out.J.row(r).noalias() = g.normal.transpose() * (ws.Ja - ws.Jb);
    } else {
      v_b = ws.obstacle_state[pair.b].velocity;
      acc_b = ws.obstacle_state[pair.b].acceleration;
      out.J.row(r).noalias() = g.normal.transpose() * ws.Ja;
    }
    const Eigen::Vector3d w = v_a - v_b;
    out.x[r] = g.distance;
    out.xd[r] = g.normal.dot(w);
    double curvature = g.normal.dot(acc_a - acc_b);
    if (g.exact) {
      curvature += w.dot(g.H * w);
      // Closest-point parameters inside their segments move with the bodies: d̈ = g_tt − g_σtᵀ G_σσ⁻¹ g_σt.
      if (g.free_count > 0) {
        Eigen::Matrix2d G = Eigen::Matrix2d::Identity();
        Eigen::Vector2d gst = Eigen::Vector2d::Zero();
        for (int k = 0; k < g.free_count; ++k) {
          const Eigen::Vector3d edot = (g.free_side[k] == 0 ? omega_a : omega_b).cross(g.free[k]);
          gst[k] = g.free[k].dot(g.H * w) + g.normal.dot(edot);
          for (int l = 0; l < g.free_count; ++l) G(k, l) = g.free[k].dot(g.H * g.free[l]);
        }
        if (g.free_count == 1) {
          if (G(0, 0) > 1e-12) curvature -= gst[0] * gst[0] / G(0, 0);
        } else {
          const double det = G.determinant();
          if (det > 1e-12 * G.trace() * G.trace()) curvature -= gst.dot(G.inverse() * gst);
          else if (G(0, 0) > 1e-12) curvature -= gst[0] * gst[0] / G(0, 0);
        }
      }
    }
    out.Jdot_yd[r] = curvature;
  }
  return true;
}

int CollisionMap::stepMetrics(const Workspace* workspace, StepMetric* out, int capacity) const {
  const auto* ws = static_cast<const CollisionWorkspace*>(workspace);
  if (ws == nullptr || capacity < 2) return 0;
  int n = 0;
  out[n].key = "pairs_checked_per_step";
  out[n].value = ws->checked;
  out[n].combine = StepMetric::Combine::Mean;
  ++n;
  if (ws->closest >= 0) {
    out[n].key = "min_clearance_m";
    out[n].value = ws->min_clearance;
    out[n].combine = StepMetric::Combine::Min;
    out[n].label_key = "closest_pair";
    out[n].label[0] = &pairs_[ws->closest].name_a;
    out[n].label[1] = &pairs_[ws->closest].name_b;
    ++n;
  }
  return n;
}

std::vector<std::string> CollisionMap::describe() const {
  std::vector<std::string> lines;
  int self = 0, analytic_pairs = 0;
  for (const Pair& p : pairs_) self += p.self ? 1 : 0, analytic_pairs += p.analytic ? 1 : 0;
  std::ostringstream head;
  head << pairs_.size() << " pairs checked (" << pairs_.size() - self << " robot-world, " << self
       << " self-collision; " << analytic_pairs << " exact without FCL), " << rows_ << " rows, influence radius "
       << radius_ << " m";
  lines.push_back(head.str());
  std::ostringstream skipped;
  skipped << "not checked: " << skipped_adjacent_ << " body pairs on the same or adjacent links, " << skipped_allowed_
          << " allowed, " << skipped_always_.size() << " overlapping in all " << samples_ << " sampled configurations, "
          << skipped_static_ << " fixed body / static obstacle";
  lines.push_back(skipped.str());
  for (const auto& b : bodies_)
    lines.push_back("body " + b.name + ": " + kindName(b.shape.kind) + (b.moves ? "" : " (fixed to the world)"));
  for (const Pair& p : pairs_)
    if (p.self) lines.push_back("self pair: " + p.name_a + " ~ " + p.name_b + (p.analytic ? "" : " (FCL)"));
  for (const auto& s : skipped_always_) lines.push_back("always overlapping, not checked: " + s);
  return lines;
}

}  // namespace rmpkit::collision
