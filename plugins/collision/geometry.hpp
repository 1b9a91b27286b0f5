// Collision geometry of map/collision: shapes, bounding spheres, and the exact distances of swept spheres
// (spheres and capsules) to spheres, capsules, boxes and half-spaces, with the second-order terms that make the
// map's curvature J̇ẏ exact. Everything else goes to FCL (fcl_distance.hpp). No FCL header here.
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include <rmpkit/lie.hpp>
#include <rmpkit/world.hpp>

#include "solid_mesh.hpp"

namespace rmpkit::collision {

/// A convex shape (or a mesh) placed in its owner's frame (a link, or an obstacle's frame).
struct Shape {
  enum class Kind { Sphere, Capsule, Box, Plane, Cylinder, Mesh };  ///< a plane is the half-space z <= 0 of its frame
  Kind kind = Kind::Sphere;                               ///< which of the fields below apply
  Pose origin;                                            ///< shape frame in the owner's frame
  double radius = 0.0;                                    ///< sphere, capsule, cylinder (m)
  double half_length = 0.0;                               ///< capsule segment and cylinder: half length along z (m)
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();    ///< box: half side lengths (m)
  std::shared_ptr<const TriangleMesh> mesh;               ///< mesh, in the shape frame (a hull's triangles if hull)
  std::shared_ptr<const ConvexHull> hull;                 ///< mesh taken as its convex hull (FCL Convex), else null
  bool closed = false;                                    ///< mesh (not hull): closed (isClosedMesh), so it has an inside
  Eigen::Vector3d bound_center = Eigen::Vector3d::Zero(); ///< bounding sphere centre, in the owner's frame (m)
  double bound_radius = 0.0;                              ///< bounding sphere radius (m); infinite for a plane

  /// A sphere or a capsule: a point or a segment swept by a ball, handled exactly without FCL.
  bool sweptSphere() const { return kind == Kind::Sphere || kind == Kind::Capsule; }
};

/// Lower-case name of a kind ("sphere", ...).
const char* kindName(Shape::Kind kind);

/// Fills bound_center and bound_radius from the shape (and its mesh).
void computeBound(Shape& shape);

/// Distance of two shapes at one instant, and what its first and second derivatives need.
///
/// d = signed distance (m, negative when they overlap); n = ∂d/∂c_a (unit, from B towards A). c_a and c_b are the
/// points whose motion defines the Jacobian: J = nᵀ (J(c_a) − J(c_b)). For exact pairs, H is the Hessian of
/// the distance in the relative position c_a − c_b (1/m), and free[k] the derivatives ∂(c_a − c_b)/∂σ_k of the
/// relative position along the closest-point parameters σ that are interior (on side free_side[k]: 0 = A, 1 = B),
/// with free_curvature[k] their second derivative along n.
struct PairGeometry {
  double distance = 0.0;                                  ///< m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();      ///< unit, from B to A
  Eigen::Vector3d c_a = Eigen::Vector3d::Zero();          ///< world (m), fixed on A for this instant
  Eigen::Vector3d c_b = Eigen::Vector3d::Zero();          ///< world (m), fixed on B for this instant
  Eigen::Vector3d witness_a = Eigen::Vector3d::Zero();    ///< nearest point on A's surface (m)
  Eigen::Vector3d witness_b = Eigen::Vector3d::Zero();    ///< nearest point on B's surface (m)
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();            ///< 1/m; zero where unknown (FCL pairs)
  int free_count = 0;                                     ///< interior closest-point parameters (0..4)
  Eigen::Vector3d free[4] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                             Eigen::Vector3d::Zero()};    ///< m per unit parameter
  int free_side[4] = {0, 0, 0, 0};                        ///< 0: a parameter of A, 1: of B
  /// nᵀ ∂²(c_a − c_b)/∂σ_k² (m per unit parameter²): r |n × a| for the angle along a cylinder's rim, else 0.
  double free_curvature[4] = {0.0, 0.0, 0.0, 0.0};
  bool exact = false;                                     ///< J̇ẏ from these terms is exact (not the fixed-witness one)
};

/// Whether distance() handles the pair (shape a on the robot, b on the robot or in the world) without FCL.
bool analytic(const Shape& a, const Shape& b);

/// Exact distance of a (world pose pose_a of its shape frame) to b (pose_b); only for analytic(a, b). No allocation.
void distance(const Shape& a, const Pose& pose_a, const Shape& b, const Pose& pose_b, PairGeometry& out);

/// Distance (m) of a point p (world) to a box's volume (half sizes h, pose of its centre); 0 inside. No allocation.
/// Inline: the broad phase calls it for every body against every box obstacle.
inline double pointBoxOutsideDistance(const Pose& box, const Eigen::Vector3d& h, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = box.R.transpose() * (p - box.t);
  return (local - local.cwiseMax(-h).cwiseMin(h)).norm();
}

/// ∇D alone (unit, world) of pointBoxDistance() at p, by the same operations (the same bits): for searches along a
/// segment that need the slope only.
Eigen::Vector3d pointBoxGradient(const Pose& box, const Eigen::Vector3d& h, const Eigen::Vector3d& p);

/// Signed distance of a point p (world) to a box (half sizes h, pose of its centre): D, ∇D and the Hessian.
void pointBoxDistance(const Pose& box, const Eigen::Vector3d& h, const Eigen::Vector3d& p, double& D,
                      Eigen::Vector3d& n, Eigen::Matrix3d& H, Eigen::Vector3d& nearest);

/// Closest points of segments [p0, p1] and [q0, q1]: parameters s, t in [0, 1].
void closestSegmentParameters(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                              const Eigen::Vector3d& q1, double& s, double& t);

}  // namespace rmpkit::collision
