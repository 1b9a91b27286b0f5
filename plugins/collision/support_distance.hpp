// The signed distance of two convex primitives (sphere, capsule, cylinder, box) from their support functions, exact
// apart and overlapping, without FCL: sd(A, B) = max over unit n of (min_{p∈A} n·p − max_{p∈B} n·p).
#pragma once

#include <Eigen/Core>

#include "geometry.hpp"

namespace rmpkit::collision {

/// A primitive in the world as a Minkowski sum: centre c, up to three segments [−u_k, u_k], a ball and a flat disk
/// (normal axis a); support function h(m) = m·c + Σ_k |m·u_k| + r_ball |m| + r_disk |m − (m·a) a| (m).
struct SupportShape {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();                 ///< c (m)
  Eigen::Vector3d segment[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< u_k (m)
  int segments = 0;                                                 ///< how many u_k
  double ball = 0.0;                                                ///< r_ball (m)
  double disk = 0.0;                                                ///< r_disk (m), 0: no disk
  Eigen::Vector3d disk_axis = Eigen::Vector3d::UnitZ();             ///< a (unit)
};

/// Whether a shape of this kind has a SupportShape: sphere, capsule, cylinder or box.
bool hasSupportShape(Shape::Kind kind);


/// Whether a pair that the plan does not answer in closed form (Pair::analytic) goes to supportDistance (both shapes
/// primitives: hasSupportShape) rather than to FCL (a mesh or a hull). A self pair of a sphere or capsule and a box
/// is one: the closed form of geometry.cpp takes the box as translating.
inline bool bySupport(const Shape& a, const Shape& b) { return hasSupportShape(a.kind) && hasSupportShape(b.kind); }

/// The shape (sphere: ball; capsule: axis segment and ball; cylinder: axis segment and disk; box: three edge
/// half-vectors) at the world pose of its shape frame.
SupportShape supportShape(const Shape& shape, const Pose& pose);

/// sd(a, b) (m, negative when they overlap) = max over unit n of f(n) = n·(c_a − c_b) − Σ|n·u_k| − Σ r_disk |P n| −
/// r_ball (the segments, disks and balls of both): found among the kinks of f (n ⊥ two segments, n along a disk's
/// axis), its maxima along each kink circle (n ⊥ one segment) and its smooth maxima, by sampling and Newton's method
/// on the sphere to |∇f| < 1e-15 m. Fills distance, normal n (from b to a), the support points p_a, p_b with
/// p_a − p_b = d n as witnesses, their cores (balls left out) as c_a, c_b, and the second-order terms of the
/// stationary F(n, σ) = n·(c_a(σ) − c_b(σ)): H = (I − nnᵀ)/ρ, ρ = n·(c_a − c_b), and the sliding parameters σ
/// (segments, caps, rims) with their curvature; exact unless the contact is degenerate. No allocation.
void supportDistance(const SupportShape& a, const SupportShape& b, PairGeometry& out);

/// Signed distance (m) of a segment [p0, p1] (world) to a convex hull (world pose of its frame), exact: overlapping,
/// by the separating-axis candidates (the hull's face normals, and e × E for the segment's direction e and each hull
/// edge E, both signs), which contain every facet normal of hull ⊕ (−segment), so that when none separates them the
/// largest f(n) = min(n·p0, n·p1) − max_v n·v among them is sd (≤ 0); apart, the least distance to the hull's
/// triangles (edges and faces). Fills distance, normal (from the hull to the segment), c_a/witness_a on the segment and
/// c_b/witness_b on the hull with c_a − c_b = d n; not exact (fixed-witness J̇ẏ). O(faces × vertices), no allocation.
void segmentHullDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const ConvexHull& hull, const Pose& pose,
                         PairGeometry& out);

}  // namespace rmpkit::collision
