// Hulls through qhull's reentrant C API (libqhull_r): one qhT per call, so hulls may be built on several threads.
#include "solid_mesh.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>
#include <utility>

#include <Eigen/Geometry>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <rmpkit/errors.hpp>

namespace rmpkit::collision {
namespace {

/// qhull's message for a failed hull: its first line (e.g. "QH6154 qhull precision error: initial simplex is flat"),
/// without its long advice.
std::string firstLine(const std::string& text) {
  const std::size_t start = text.find_first_not_of(" \n");
  if (start == std::string::npos) return "qhull gave no reason";
  const std::size_t end = text.find('\n', start);
  return text.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

/// The hull of the points (x, y, z per point) read from qhull's facets; throws Error with qhull's first message line.
ConvexHull runQhull(std::vector<coordT>& points) {
  char* message = nullptr;
  std::size_t message_size = 0;
  FILE* errors = open_memstream(&message, &message_size);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors);
  char command[] = "qhull Qt";  // triangulated output: every facet a triangle
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size() / 3), points.data(), False, command,
                                     nullptr, errors);
  ConvexHull hull;
  if (exit_code == 0) {
    std::map<int, int> index;  // qhull point id → hull vertex
    facetT* facet = nullptr;
    vertexT* vertex = nullptr;
    vertexT** vertexp = nullptr;
    FORALLfacets {
      std::array<int, 3> triangle{};
      int k = 0;
      FOREACHvertex_(facet->vertices) {
        const int id = qh_pointid(qh, vertex->point);
        auto [it, added] = index.emplace(id, static_cast<int>(hull.vertices.size()));
        if (added) hull.vertices.emplace_back(vertex->point[0], vertex->point[1], vertex->point[2]);
        if (k < 3) triangle[k] = it->second;
        ++k;
      }
      const Eigen::Vector3d normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      const Eigen::Vector3d& v0 = hull.vertices[triangle[0]];
      if ((hull.vertices[triangle[1]] - v0).cross(hull.vertices[triangle[2]] - v0).dot(normal) < 0.0)
        std::swap(triangle[1], triangle[2]);
      hull.triangles.push_back(triangle);
      hull.planes.emplace_back(normal.x(), normal.y(), normal.z(), facet->offset);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  std::fclose(errors);
  const std::string text = message ? std::string(message, message_size) : std::string();
  std::free(message);
  if (exit_code != 0) throw Error("its convex hull cannot be made, the vertices span no volume (" + firstLine(text) + ")");
  return hull;
}

}  // namespace

ConvexHull convexHull(const TriangleMesh& mesh) {
  std::vector<coordT> points;
  points.reserve(3 * mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.insert(points.end(), {v.x(), v.y(), v.z()});
  if (mesh.vertices.size() < 4)
    throw Error("its convex hull cannot be made, the vertices span no volume (" + std::to_string(mesh.vertices.size()) +
                " vertices)");
  return runQhull(points);
}

namespace {
/// Per vertex, one id per distinct coordinate triple (vertices at equal coordinates welded).
std::vector<int> weldedIds(const TriangleMesh& mesh) {
  std::map<std::array<double, 3>, int> welded;
  std::vector<int> id(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    id[i] = welded.emplace(std::array<double, 3>{v.x(), v.y(), v.z()}, static_cast<int>(welded.size())).first->second;
  }
  return id;
}
}  // namespace

std::vector<unsigned char> rimEdges(const TriangleMesh& mesh) {
  const std::vector<int> id = weldedIds(mesh);
  std::map<std::pair<int, int>, int> uses;  // an undirected edge (lower id, higher) → how many triangles have it
  auto key = [&](const std::array<int, 3>& t, int k) {
    const int i = id[t[k]], j = id[t[(k + 1) % 3]];
    return std::make_pair(std::min(i, j), std::max(i, j));
  };
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++uses[key(t, k)];
  std::vector<unsigned char> rim(mesh.triangles.size(), 0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (uses[key(mesh.triangles[f], k)] == 1) rim[f] |= static_cast<unsigned char>(1u << k);
  return rim;
}

bool isClosedMesh(const TriangleMesh& mesh) {
  const std::vector<int> id = weldedIds(mesh);
  std::map<std::pair<int, int>, int> directed;  // (from, to) → how many triangles run along it that way
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{id[t[k]], id[t[(k + 1) % 3]]}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto opposite = directed.find({edge.second, edge.first});
    if (opposite == directed.end() || opposite->second != 1) return false;
  }
  return !mesh.triangles.empty();
}

double windingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - p, b = mesh.vertices[t[1]] - p, c = mesh.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * M_PI);
}

bool insideClosedMesh(const TriangleMesh& mesh, const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                      const Eigen::Vector3d& p) {
  if ((p.array() < low.array()).any() || (p.array() > high.array()).any()) return false;
  return std::abs(windingNumber(mesh, p)) > 0.5;
}

double hullPlaneDistance(const ConvexHull& hull, const Eigen::Vector3d& p, int& face) {
  double largest = -std::numeric_limits<double>::infinity();
  face = 0;
  for (std::size_t f = 0; f < hull.planes.size(); ++f) {
    const double h = hull.planes[f].head<3>().dot(p) + hull.planes[f][3];
    if (h > largest) largest = h, face = static_cast<int>(f);
  }
  return largest;
}

}  // namespace rmpkit::collision
