// Convex polytopes (boxes, hulls, single triangles of a mesh, segments) by the separating-axis test: the exact
// signed distance of two that overlap, its direction and contact points. No FCL, no allocation per query.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry.hpp"

namespace rmpkit::collision {

/// An edge of a polytope: its two vertices and the faces on either side (−1: none, as for a segment).
struct PolytopeEdge {
  int v0 = 0, v1 = 0;        ///< vertex indices
  int face0 = -1, face1 = -1;  ///< indices into the face normals
};

/// A convex polytope in its own frame, made once: vertices, outward unit face normals (one per face plane), edges.
struct Polytope {
  std::vector<Eigen::Vector3d> vertices;  ///< m
  std::vector<Eigen::Vector3d> normals;   ///< outward, unit
  std::vector<PolytopeEdge> edges;        ///< each edge once, between two faces of different planes
};

/// A box of half sides h (m) about its frame's origin: 8 vertices, 6 faces, 12 edges.
Polytope boxPolytope(const Eigen::Vector3d& h);

/// A convex hull as a polytope: its vertices, its distinct face planes' normals, and the edges between two faces
/// of different planes (the diagonals of a triangulated flat facet are no edges).
Polytope hullPolytope(const ConvexHull& hull);

/// The prism circumscribed about a cylinder (radius r, half length h, axis z; m): a regular `sides`-gon of
/// circumradius r / cos(π / sides) swept along [−h, h]. It contains the cylinder and lies within
/// r (1 / cos(π / sides) − 1) of it, so a signed distance to it is at most that much below the cylinder's.
Polytope cylinderPrism(double r, double h, int sides);

/// A polytope placed in the world by a pose, as pointers into storage that outlives the view (no copy).
struct PolytopeView {
  const Eigen::Vector3d* vertices = nullptr;  ///< own frame (m)
  int vertex_count = 0;                       ///< how many vertices
  const Eigen::Vector3d* normals = nullptr;   ///< own frame, outward unit
  int normal_count = 0;                       ///< how many face normals
  const PolytopeEdge* edges = nullptr;        ///< edges
  int edge_count = 0;                         ///< how many edges
  Pose pose;                                  ///< own frame in the world
};

/// Marks g as a fixed-witness pair: witnesses at the Jacobian points c_a, c_b, no second-order terms (H = 0).
inline void fixedWitness(PairGeometry& g) {
  g.witness_a = g.c_a;
  g.witness_b = g.c_b;
  g.H.setZero();
  g.free_count = 0;
  g.exact = false;
}

/// The view of a stored polytope at a pose.
PolytopeView viewOf(const Polytope& polytope, const Pose& pose);

/// One triangle (or a segment) as a polytope of fixed size, for a mesh's triangles one at a time.
struct SmallPolytope {
  Eigen::Vector3d vertices[3];  ///< own frame (m)
  Eigen::Vector3d normals[2];   ///< a triangle's two sides ±n
  PolytopeEdge edges[3];        ///< a triangle's three edges (between its two sides), a segment's one
  int vertex_count = 0;         ///< 3 or 2
  /// The view at a pose (the vertices are in that pose's frame).
  PolytopeView view(const Pose& pose) const;
};

/// Triangle p0 p1 p2 (of non-zero area) as a two-sided flat polytope.
SmallPolytope trianglePolytope(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2);

/// Segment [p0, p1] as a polytope (no faces, one edge).
SmallPolytope segmentPolytope(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1);

/// sd(a, b) when they overlap (m, ≤ 0), exact: f(n) = min_{p∈a} n·p − max_{p∈b} n·p over the facet normals of
/// a ⊕ (−b) (n = −(a's face normals), b's face normals, and ±e_a × e_b for the edge pairs whose arcs cross on the
/// Gauss map, every pair where an edge has no two faces), whose largest is sd when none of them is positive.
/// Returns false, out untouched, at the first candidate with f > 0 (a separating axis: apart). Fills distance,
/// normal n (from b to a), witness_a = c_a on a and witness_b = c_b on b with c_a − c_b = d n (a vertex and its foot
/// on the other's face, or the closest points of two edges); fixed-witness (exact = false, H = 0). No allocation.
/// depth: which candidates may give the depth; the others still decide overlap (a mesh's triangle: an edge shared
/// with a neighbour is no way out).
struct DepthAxes {
  unsigned a_edges = ~0u;  ///< bit i: edge i of a; an edge pair counts when both bits are set
  unsigned b_edges = ~0u;  ///< bit j: edge j of b
  bool a_faces = true;     ///< a's face normals
};
bool polytopeOverlap(const PolytopeView& a, const PolytopeView& b, PairGeometry& out, const DepthAxes& depth = {});

/// Distance (m, ≥ 0) of segment [q0, q1] to triangle t0 t1 t2 (same frame) where the segment does not cross the
/// triangle, with the nearest points: the least of the segment against each edge and each end's foot on the
/// triangle when the foot lies inside it. Exact; no allocation.
double segmentTriangleApart(const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, const Eigen::Vector3d& t0,
                            const Eigen::Vector3d& t1, const Eigen::Vector3d& t2, Eigen::Vector3d& on_segment,
                            Eigen::Vector3d& on_triangle);

}  // namespace rmpkit::collision
