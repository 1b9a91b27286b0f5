// map/collision: the signed distances of every checked (robot body, obstacle) and (robot body, robot body) pair,
// as rows of one task map, the pairs within the influence radius first.
//
//   collision:
//     type: map/collision
//     params: {influence_radius: 0.3, allowed: ["panda_link5 panda_link7"]}
//     children:
//       avoid: {type: rmp/collision_avoidance, params: {r: 0.2}}
//
// Row k: x_k = d (m, signed), J_k = nᵀ (J(c_a) − J(c_b)), ẋ_k = nᵀ (v(c_a) − v(c_b)) (v(c_b) the obstacle's own
// velocity when it moves), J̇ẏ_k = nᵀ (a(c_a) − a(c_b)) + wᵀ H w − g_σᵀ G_σσ⁻¹ g_σ (see README.md).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <rmpkit/param_fields.hpp>
#include <rmpkit/plugin.hpp>
#include <rmpkit/world.hpp>

#include "collision_bodies.hpp"
#include "pair_planning.hpp"

namespace rmpkit::collision {

/// The collision task map (see the file comment). evaluate() allocates and throws nothing, exact and FCL pairs alike.
class CollisionMap : public TaskMap, public MapReporting {
 public:
  /// The parameters, each declared once (declare()) with its default as the initialiser.
  struct Settings {
    double influence_radius = 0.3;           ///< m: pairs farther apart are culled
    bool world = true;                       ///< check the robot against the world's obstacles
    bool self_collision = true;              ///< check pairs of robot bodies on non-adjacent links
    std::vector<std::string> allowed;        ///< link pairs never checked, each "link_a link_b"
    CylinderAs cylinders = CylinderAs::Capsule;  ///< how URDF cylinders become shapes
    MeshAs meshes = MeshAs::Mesh;            ///< how the robot's mesh bodies collide: triangles or convex hulls
    long long max_active_pairs = 4096;       ///< rows of the map: at most this many (default: every pair)
    int always_overlapping_samples = 200;    ///< configurations of the always-overlapping test (0: none)
    bool culling = true;                     ///< bounding-sphere broad phase on (off: every pair reaches the narrow phase)
    /// influence_radius (m), world, self_collision, allowed, cylinders, meshes, max_active_pairs,
    /// always_overlapping_samples, culling.
    static void declare(ParamFields<Settings>& f);
  };
  /// The schema of Settings.
  static ParamSchema schema();
  /// Builds the bodies, obstacles and pair plan (planPairs, seeded with context.seed) from the robot and
  /// context.world; throws ParameterError.
  explicit CollisionMap(const PluginContext& context);
  ~CollisionMap() override;  ///< out of line: FclObject is complete in fcl_distance.cpp only

  /// Rows m = min(max_active_pairs, number of checked pairs), each a signed distance (m).
  int dim() const override { return rows_; }
  /// Only directly below the root of the robot it was made for.
  std::string checkParent(const ParentSpace& parent) const override;
  /// Per-step poses, pair geometry, FCL scratch and metrics, all sized here.
  std::unique_ptr<Workspace> createWorkspace(const ParentSpace& parent) const override;
  /// Broad phase, narrow phase, then x (m), ẋ (m/s), J (m per velocity unit), J̇ẏ (m/s²) of the nearest pairs.
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace* workspace) const override;
  /// Of the last evaluate(): pairs_checked_per_step (mean over the run) and min_clearance_m (min, with
  /// closest_pair): the smallest signed distance of the checked pairs (m), or, if none was within the
  /// influence radius, the smallest broad-phase gap (a lower bound of the distance, above the radius).
  int stepMetrics(const Workspace* workspace, StepMetric* out, int capacity) const override;
  /// The plan: pairs checked, counts per skip reason (with the samples and seed), the bodies, every self pair, and
  /// every skipped pair with its reason ("allowed, not checked: a ~ b").
  std::vector<std::string> describe() const override;

  const std::vector<Pair>& pairs() const { return plan_.pairs; }    ///< every checked pair
  const PairPlan& plan() const { return plan_; }                     ///< the checked pairs and the skipped ones
  const std::vector<Body>& bodies() const { return bodies_; }       ///< the robot's bodies
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }  ///< the world's obstacles (world: true)
  double influenceRadius() const { return settings_.influence_radius; }  ///< m

 private:
  Settings settings_;
  int rows_ = 0;
  int nv_ = 0;
  std::vector<Body> bodies_;
  std::vector<Obstacle> obstacles_;
  PairPlan plan_;
};

}  // namespace rmpkit::collision
