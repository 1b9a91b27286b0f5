// Meshes as solids: the convex hull of a mesh (qhull), whether a mesh is closed (every edge shared by two triangles
// in opposite directions), and whether a point lies inside a closed mesh (generalized winding number). No FCL here.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include <rmpkit/world.hpp>

namespace rmpkit::collision {

/// A convex polytope: its vertices, its outward triangles (counter-clockwise seen from outside) and face planes.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;      ///< m, in the mesh frame: the hull's vertices only
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices, outward (n = (v1 − v0) × (v2 − v0) points out)
  std::vector<Eigen::Vector4d> planes;        ///< (n, o) per face: nᵀx + o = 0, n unit and outward, o in m
};

/// The convex hull of the mesh's vertices (qhull, triangulated facets). Throws Error with qhull's reason when the
/// vertices span no volume (all on a plane, a line or a point).
ConvexHull convexHull(const TriangleMesh& mesh);

/// Whether the mesh is closed: after welding vertices at equal coordinates, every edge belongs to exactly two
/// triangles that run along it in opposite directions (an oriented 2-manifold edge set, so inside is defined).
bool isClosedMesh(const TriangleMesh& mesh);

/// Per triangle, which of its edges (bit k: from vertex k to k + 1) lie on the mesh's rim: no other triangle has
/// that edge once vertices at equal coordinates are welded. A body can leave a mesh over its rim, not over an
/// edge between two of its triangles.
std::vector<unsigned char> rimEdges(const TriangleMesh& mesh);

/// Generalized winding number of the mesh around p (mesh frame, m): Σ Ω_t / 4π over its triangles, Ω_t the signed
/// solid angle of triangle t seen from p (Van Oosterom–Strackee). ±1 inside a closed mesh, 0 outside. No allocation.
double windingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p);

/// Whether p (mesh frame, m) lies inside a closed mesh: inside its bounding box and |windingNumber| > 1/2.
/// low, high: the mesh's bounding box (m). No allocation.
bool insideClosedMesh(const TriangleMesh& mesh, const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                      const Eigen::Vector3d& p);

/// Largest signed face-plane distance max_f (n_fᵀ p + o_f) of p (hull frame, m) and its face index: the signed
/// distance to the hull's surface where it is ≤ 0 (p inside: the nearest face's plane), a lower bound outside.
double hullPlaneDistance(const ConvexHull& hull, const Eigen::Vector3d& p, int& face);

}  // namespace rmpkit::collision
