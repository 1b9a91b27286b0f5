// map/collision at every step: the shapes' poses, the broad phase (bounding spheres), the narrow phase (exact or FCL),
// the nearest pairs as rows (x, ẋ, J, J̇ẏ), and the step's figures. No allocation, no throw.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include <rmpkit/kinematics.hpp>

#include "collision_map.hpp"
#include "fcl_distance.hpp"
#include "support_distance.hpp"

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

/// What the per-step functions read of the map: its bodies, obstacles and checked pairs.
struct Scene {
  const std::vector<Body>& bodies;
  const std::vector<Obstacle>& obstacles;
  const std::vector<Pair>& pairs;
};

/// This step's world poses and bounding-sphere centres of the bodies (from the kinematics) and obstacles (at time t).
void placeShapes(const Scene& scene, const Kinematics& kin, double t, CollisionWorkspace& ws) {
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    const Pose& link = kin.linkPose(scene.bodies[i].link);
    ws.body_pose[i] = shapePose(link, scene.bodies[i].shape);
    ws.body_bound[i] = link.transformPoint(scene.bodies[i].shape.bound_center);
  }
  for (std::size_t j = 0; j < scene.obstacles.size(); ++j) {
    ws.obstacle_state[j] = obstacleStateAt(scene.obstacles[j].config, t);
    ws.obstacle_pose[j] = ws.obstacle_state[j].pose;
    ws.obstacle_bound[j] = ws.obstacle_pose[j].transformPoint(scene.obstacles[j].shape.bound_center);
  }
}

/// A lower bound (m) of the pair's distance from bounding spheres: their gap; for a half-space the height of the body's
/// sphere above it; for a box, where the sphere gap is within the radius, the body sphere's distance to the box itself.
double broadPhaseGap(const Scene& scene, const Pair& pair, const CollisionWorkspace& ws, double radius) {
  const Body& a = scene.bodies[pair.a];
  if (pair.self)
    return (ws.body_bound[pair.a] - ws.body_bound[pair.b]).norm() - a.shape.bound_radius -
           scene.bodies[pair.b].shape.bound_radius;
  const Obstacle& b = scene.obstacles[pair.b];
  if (b.shape.kind == Shape::Kind::Plane) {
    const Pose& plane = ws.obstacle_pose[pair.b];
    return plane.R.col(2).dot(ws.body_bound[pair.a] - plane.t) - a.shape.bound_radius;
  }
  double lower = (ws.body_bound[pair.a] - ws.obstacle_bound[pair.b]).norm() - a.shape.bound_radius -
                 b.shape.bound_radius;
  // A box's bounding sphere is loose for long thin boxes (a tank's wall panels put every body inside the sphere of
  // some panel): where the spheres do not cull, the body sphere's distance to the box itself may, if it can exceed
  // the sphere gap by enough.
  if (lower <= radius && b.shape.kind == Shape::Kind::Box && lower + b.box_slack > radius)
    lower = pointBoxOutsideDistance(ws.obstacle_pose[pair.b], b.shape.half_size, ws.body_bound[pair.a]) -
            a.shape.bound_radius;
  return lower;
}

/// Narrow phase of one pair at the poses in the workspace; a pair's normal fallback is the last normal.
void pairGeometry(const Scene& scene, const Pair& pair, CollisionWorkspace& ws, int index) {
  const Body& a = scene.bodies[pair.a];
  const Shape& shape_b = pair.self ? scene.bodies[pair.b].shape : scene.obstacles[pair.b].shape;
  const Pose& pose_a = ws.body_pose[pair.a];
  const Pose& pose_b = pair.self ? ws.body_pose[pair.b] : ws.obstacle_pose[pair.b];
  PairGeometry& g = ws.geometry[index];
  if (pair.analytic) {
    distance(a.shape, pose_a, shape_b, pose_b, g);
  } else if (bySupport(a.shape, shape_b)) {
    supportDistance(supportShape(a.shape, pose_a), supportShape(shape_b, pose_b), g);
  } else {
    g.normal = ws.last_normal[index];
    const FclObject& fcl_b = pair.self ? *scene.bodies[pair.b].fcl : *scene.obstacles[pair.b].fcl;
    fclDistance(*a.fcl, pose_a, fcl_b, pose_b, ws.fcl, g);
  }
  ws.last_normal[index] = g.normal;
}

/// Broad phase (if culling), then the narrow phase of every pair it keeps: the pairs within the radius into
/// ws.candidates, the metrics (pairs checked, the smallest distance, else the smallest broad-phase gap).
void checkPairs(const Scene& scene, double radius, bool culling, CollisionWorkspace& ws) {
  ws.candidates.clear();
  ws.checked = 0;
  ws.closest = -1;
  ws.min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < scene.pairs.size(); ++p) {
    const Pair& pair = scene.pairs[p];
    if (culling) {
      const double lower = broadPhaseGap(scene, pair, ws, radius);
      if (lower > radius) {
        if (ws.checked == 0 && lower < ws.min_clearance) ws.min_clearance = lower, ws.closest = static_cast<int>(p);
        continue;
      }
    }
    pairGeometry(scene, pair, ws, static_cast<int>(p));
    const double d = ws.geometry[p].distance;
    if (ws.checked++ == 0 || d < ws.min_clearance) ws.min_clearance = d, ws.closest = static_cast<int>(p);
    if (d < radius) ws.candidates.push_back(static_cast<int>(p));
  }
}

/// slidingTerm for up to four parameters, some of them curved (a cylinder's rim): G_σσ,kl = δ_kᵀ H δ_l + δ_kl
/// free_curvature[k] (indefinite where the pair overlaps), solved by full-pivot LU; 0 where G is (nearly) singular.
double curvedSlidingTerm(const PairGeometry& g, const Eigen::Vector3d& w, const Eigen::Vector3d& omega_a,
                         const Eigen::Vector3d& omega_b) {
  // Fixed 4 x 4 (unused rows: identity, zero right-hand side): Eigen's decompositions of it allocate nothing.
  Eigen::Matrix4d G = Eigen::Matrix4d::Identity();
  Eigen::Vector4d gst = Eigen::Vector4d::Zero();
  for (int k = 0; k < g.free_count; ++k) {
    const Eigen::Vector3d edot = (g.free_side[k] == 0 ? omega_a : omega_b).cross(g.free[k]);
    gst[k] = g.free[k].dot(g.H * w) + g.normal.dot(edot);
    for (int l = 0; l < g.free_count; ++l) G(k, l) = g.free[k].dot(g.H * g.free[l]) + (k == l ? g.free_curvature[k] : 0.0);
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(G);
  if (lu.rank() < 4 || lu.rcond() < 1e-12) return 0.0;
  const Eigen::Vector4d solution = lu.solve(gst);
  return gst.dot(solution);
}

/// The part of d̈ that the closest-point parameters σ sliding inside their segments take off: g_σᵀ G_σσ⁻¹ g_σ (m/s²),
/// G_σσ,kl = δ_kᵀ H δ_l, g_σ,k = δ_kᵀ H w + nᵀ (ω × δ_k); 0 where G is (nearly) singular.
double slidingTerm(const PairGeometry& g, const Eigen::Vector3d& w, const Eigen::Vector3d& omega_a,
                   const Eigen::Vector3d& omega_b) {
  if (g.free_count > 2 || g.free_curvature[0] != 0.0 || g.free_curvature[1] != 0.0)
    return curvedSlidingTerm(g, w, omega_a, omega_b);
  Eigen::Matrix2d G = Eigen::Matrix2d::Identity();
  Eigen::Vector2d gst = Eigen::Vector2d::Zero();
  for (int k = 0; k < g.free_count; ++k) {
    const Eigen::Vector3d edot = (g.free_side[k] == 0 ? omega_a : omega_b).cross(g.free[k]);
    gst[k] = g.free[k].dot(g.H * w) + g.normal.dot(edot);
    for (int l = 0; l < g.free_count; ++l) G(k, l) = g.free[k].dot(g.H * g.free[l]);
  }
  if (g.free_count == 1) return G(0, 0) > 1e-12 ? gst[0] * gst[0] / G(0, 0) : 0.0;
  const double det = G.determinant();
  if (det > 1e-12 * G.trace() * G.trace()) return gst.dot(G.inverse() * gst);
  return G(0, 0) > 1e-12 ? gst[0] * gst[0] / G(0, 0) : 0.0;
}

/// Row `row` from pair p: x = d, J = nᵀ(J(c_a) − J(c_b)), ẋ = nᵀ w with w = v(c_a) − v(c_b), and (if curvature)
/// J̇ẏ = nᵀ(a(c_a) − a(c_b)), plus wᵀ H w − g_σᵀ G_σσ⁻¹ g_σ where the pair's second-order terms are exact.
void writeRow(const Scene& scene, const Kinematics& kin, int p, Eigen::Index row, bool curvature,
              CollisionWorkspace& ws, TaskMapOutput& out) {
  const Pair& pair = scene.pairs[p];
  const PairGeometry& g = ws.geometry[p];
  const int link_a = scene.bodies[pair.a].link;
  const Eigen::Vector3d offset_a = kin.linkPose(link_a).R.transpose() * (g.c_a - kin.linkPose(link_a).t);
  kin.pointJacobian(link_a, offset_a, ws.Ja);
  const Eigen::Vector3d v_a = kin.pointVelocity(link_a, offset_a);
  const Eigen::Vector3d acc_a = curvature ? kin.pointJdotV(link_a, offset_a) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d omega_a = kin.angularVelocity(link_a);
  Eigen::Vector3d v_b, acc_b, omega_b = Eigen::Vector3d::Zero();
  if (pair.self) {
    const int link_b = scene.bodies[pair.b].link;
    const Eigen::Vector3d offset_b = kin.linkPose(link_b).R.transpose() * (g.c_b - kin.linkPose(link_b).t);
    kin.pointJacobian(link_b, offset_b, ws.Jb);
    v_b = kin.pointVelocity(link_b, offset_b);
    if (curvature) acc_b = kin.pointJdotV(link_b, offset_b);
    omega_b = kin.angularVelocity(link_b);
    out.J.row(row).noalias() = g.normal.transpose() * (ws.Ja - ws.Jb);
  } else {
    v_b = ws.obstacle_state[pair.b].velocity;
    acc_b = ws.obstacle_state[pair.b].acceleration;
    out.J.row(row).noalias() = g.normal.transpose() * ws.Ja;
  }
  const Eigen::Vector3d w = v_a - v_b;
  out.x[row] = g.distance;
  out.xd[row] = g.normal.dot(w);
  if (!curvature) return;
  double jdot_yd = g.normal.dot(acc_a - acc_b);
  if (g.exact) {
    jdot_yd += w.dot(g.H * w);
    // Closest-point parameters inside their segments move with the bodies: d̈ = g_tt − g_σtᵀ G_σσ⁻¹ g_σt.
    if (g.free_count > 0) jdot_yd -= slidingTerm(g, w, omega_a, omega_b);
  }
  out.Jdot_yd[row] = jdot_yd;
}

/// J = 0 in one pass over its storage where its columns are contiguous (Eigen's setZero() on a Ref with an outer
/// stride goes entry by entry: 3.6 % of the 7-DoF step with 320 rows).
void fillZero(Eigen::Ref<Eigen::MatrixXd>& J) {
  if (J.outerStride() == J.rows())
    std::fill_n(J.data(), J.size(), 0.0);
  else
    J.setZero();
}

}  // namespace

std::unique_ptr<Workspace> CollisionMap::createWorkspace(const ParentSpace&) const {
  auto ws = std::make_unique<CollisionWorkspace>();
  ws->body_pose.resize(bodies_.size());
  ws->body_bound.resize(bodies_.size());
  ws->obstacle_state.resize(obstacles_.size());
  ws->obstacle_pose.resize(obstacles_.size());
  ws->obstacle_bound.resize(obstacles_.size());
  ws->geometry.resize(plan_.pairs.size());
  ws->last_normal.assign(plan_.pairs.size(), Eigen::Vector3d::UnitZ());
  ws->candidates.reserve(plan_.pairs.size());
  ws->Ja = Eigen::MatrixXd::Zero(3, nv_);
  ws->Jb = Eigen::MatrixXd::Zero(3, nv_);
  return ws;
}

bool CollisionMap::evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace* workspace) const {
  if (in.kinematics == nullptr || workspace == nullptr) return false;
  const Kinematics& kin = *in.kinematics;
  auto& ws = static_cast<CollisionWorkspace&>(*workspace);
  const Scene scene{bodies_, obstacles_, plan_.pairs};
  placeShapes(scene, kin, in.t, ws);
  checkPairs(scene, settings_.influence_radius, settings_.culling, ws);
  if (static_cast<int>(ws.candidates.size()) > rows_) {
    std::nth_element(ws.candidates.begin(), ws.candidates.begin() + rows_, ws.candidates.end(),
                     [&](int l, int r) { return ws.geometry[l].distance < ws.geometry[r].distance; });
    ws.candidates.resize(static_cast<std::size_t>(rows_));
  }
  std::sort(ws.candidates.begin(), ws.candidates.end());  // rows in pair order: deterministic
  // Rows beyond the candidates read the radius with J = 0: they pull back nothing, and the tree reads only the
  // candidates' rows of J and J̇ẏ.
  fillZero(out.J);
  out.x.setConstant(settings_.influence_radius);
  out.xd.setZero();
  if (in.curvature) out.Jdot_yd.setZero();
  for (std::size_t row = 0; row < ws.candidates.size(); ++row)
    writeRow(scene, kin, ws.candidates[row], static_cast<Eigen::Index>(row), in.curvature, ws, out);
  out.rows_in_use = static_cast<Eigen::Index>(ws.candidates.size());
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
    out[n].label[0] = &plan_.pairs[ws->closest].name_a;
    out[n].label[1] = &plan_.pairs[ws->closest].name_b;
    out[n].has_witness = true;
    // A closest pair found by the broad phase alone (nothing checked this step) has no nearest points.
    const bool measured = ws->checked > 0;
    out[n].witness[0] = measured ? &ws->geometry[ws->closest].witness_a : nullptr;
    out[n].witness[1] = measured ? &ws->geometry[ws->closest].witness_b : nullptr;
    ++n;
  }
  return n;
}

}  // namespace rmpkit::collision
