#include "rmpkit/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "assimp_mesh.hpp"

namespace rmpkit {
namespace {

constexpr double kTwoPi = 6.283185307179586;

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string lineText(int line, const std::string& what) { return "line " + std::to_string(line) + ": " + what; }

/// A finite number from a whole token, or throws MeshError at the line.
double parseNumber(const std::string& token, int line) {
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  if (token.empty() || end != token.c_str() + token.size() || !std::isfinite(value))
    throw MeshError(lineText(line, "expected a finite number; got " + quotedExcerpt(token)));
  return value;
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string token; in >> token;) out.push_back(token);
  return out;
}

void readAsciiStl(std::istream& in, TriangleMesh& mesh) {
  std::string text;
  int line = 0, in_loop = -1;  // in_loop: vertices seen in the current loop, -1 outside a loop
  bool ended = false;
  while (std::getline(in, text)) {
    ++line;
    const auto t = tokens(text);
    if (t.empty()) continue;
    const std::string key = lower(t[0]);
    if (key == "vertex") {
      if (in_loop < 0) throw MeshError(lineText(line, "'vertex' outside 'outer loop' ... 'endloop'"));
      if (t.size() != 4) throw MeshError(lineText(line, "expected 'vertex X Y Z'; got " + quotedExcerpt(text)));
      mesh.vertices.emplace_back(parseNumber(t[1], line), parseNumber(t[2], line), parseNumber(t[3], line));
      ++in_loop;
    } else if (key == "outer") {
      in_loop = 0;
    } else if (key == "endloop") {
      if (in_loop != 3)
        throw MeshError(lineText(line, "a facet has " + std::to_string(std::max(in_loop, 0)) + " vertices; expected 3"));
      const int n = static_cast<int>(mesh.vertices.size());
      mesh.triangles.push_back({n - 3, n - 2, n - 1});
      in_loop = -1;
    } else if (key == "endsolid") {
      ended = true;
    } else if (key != "solid" && key != "facet" && key != "endfacet") {
      throw MeshError(lineText(line, "unexpected '" + t[0] + "' in an ASCII STL file"));
    }
  }
  if (in_loop >= 0) throw MeshError(lineText(line, "the file ends inside a facet"));
  if (!ended) throw MeshError(lineText(line, "the file ends without 'endsolid'"));
}

void readBinaryStl(const std::string& bytes, TriangleMesh& mesh) {
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  for (std::uint32_t k = 0; k < count; ++k) {
    const char* facet = bytes.data() + 84 + 50 * static_cast<std::size_t>(k);
    for (int v = 0; v < 3; ++v) {
      float xyz[3];
      std::memcpy(xyz, facet + 12 + 12 * v, 12);
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        throw MeshError("facet " + std::to_string(k) + " of the binary STL file has a non-finite vertex");
      mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    const int n = static_cast<int>(mesh.vertices.size());
    mesh.triangles.push_back({n - 3, n - 2, n - 1});
  }
}

/// The OBJ statements other than v and f (Wavefront's list): they carry no surface geometry and are skipped.
bool objStatementWithoutSurface(const std::string& keyword) {
  static const std::set<std::string> kSkipped = {
      "vt", "vn", "vp", "o", "g", "s", "usemtl", "mtllib", "l", "p", "cstype", "deg", "bmat", "step", "curv",
      "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con", "mg", "bevel", "c_interp", "d_interp",
      "lod", "maplib", "usemap", "shadow_obj", "trace_obj", "ctech", "stech"};
  return kSkipped.count(keyword) > 0;
}

void readObj(std::istream& in, TriangleMesh& mesh) {
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const auto t = tokens(text);
    if (t.empty() || t[0][0] == '#') continue;
    if (t[0] == "v") {
      if (t.size() != 4 && t.size() != 5 && t.size() != 7)  // X Y Z, with W, or with a colour R G B
        throw MeshError(lineText(line, "expected 'v X Y Z [W]' or 'v X Y Z R G B'; got " + quotedExcerpt(text)));
      for (std::size_t k = 4; k < t.size(); ++k) parseNumber(t[k], line);  // read only to refuse text
      mesh.vertices.emplace_back(parseNumber(t[1], line), parseNumber(t[2], line), parseNumber(t[3], line));
    } else if (t[0] == "f") {
      if (t.size() < 4) throw MeshError(lineText(line, "a face needs at least 3 vertices; got " + quotedExcerpt(text)));
      std::vector<int> face;
      for (std::size_t k = 1; k < t.size(); ++k) {
        const std::string index = t[k].substr(0, t[k].find('/'));
        char* end = nullptr;
        const long value = std::strtol(index.c_str(), &end, 10);
        const long n = static_cast<long>(mesh.vertices.size());
        if (index.empty() || end != index.c_str() + index.size() || value == 0)
          throw MeshError(lineText(line, "expected a vertex index (1-based, or negative from the end); got " + quotedExcerpt(t[k])));
        const long resolved = value > 0 ? value - 1 : n + value;
        if (resolved < 0 || resolved >= n)
          throw MeshError(lineText(line, "face refers to vertex " + std::to_string(value) + ", but " +
                                             std::to_string(n) + " vertices are defined before it"));
        face.push_back(static_cast<int>(resolved));
      }
      for (std::size_t k = 1; k + 1 < face.size(); ++k) mesh.triangles.push_back({face[0], face[k], face[k + 1]});
    } else if (!objStatementWithoutSurface(t[0])) {
      throw MeshError(lineText(line, "unknown OBJ statement " + quotedExcerpt(t[0]) + " (in " + quotedExcerpt(text) +
                                         "); expected v, f, or a statement without surface geometry (vt, vn, o, g, "
                                         "s, usemtl, mtllib, l, p, ...)"));
    }
  }
}

}  // namespace

TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  const auto dot = path.rfind('.');
  const std::string extension = dot == std::string::npos ? "" : lower(path.substr(dot + 1));
  const bool own = extension == "stl" || extension == "obj";
  if (!own && !assimpReads(extension))
    throw MeshError("unsupported mesh format '" + (extension.empty() ? path : "." + extension) +
                    "'; expected .stl or .obj, or a format assimp reads (.dae, .ply, .3ds, .fbx, ...)");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw MeshError("cannot open the file");
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  TriangleMesh mesh;
  if (!own) {
    readWithAssimp(path, mesh);
  } else if (extension == "obj") {
    if (const std::size_t bad = firstInvalidUtf8(bytes); bad != std::string::npos)
      throw MeshError(lineText(1 + static_cast<int>(std::count(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bad), '\n')),
                               notUtf8Problem(bytes, bad) + "; an OBJ file is text (is it the right file?)"));
    std::istringstream in(bytes);
    readObj(in, mesh);
  } else {
    std::uint32_t count = 0;
    if (bytes.size() >= 84) std::memcpy(&count, bytes.data() + 80, 4);
    if (bytes.size() >= 84 && bytes.size() == 84 + 50 * static_cast<std::size_t>(count)) {
      readBinaryStl(bytes, mesh);
    } else if (lower(bytes.substr(0, 5)) == "solid") {
      std::istringstream in(bytes);
      readAsciiStl(in, mesh);
    } else {
      throw MeshError("neither ASCII STL (starts with 'solid') nor binary STL (84 + 50 n bytes for n facets; the "
                      "file has " + std::to_string(bytes.size()) + " bytes)");
    }
  }
  for (auto& v : mesh.vertices) v = v.cwiseProduct(scale);
  if (mesh.vertices.empty()) throw MeshError("the mesh has no vertices");
  Eigen::Vector3d low = mesh.vertices[0], high = mesh.vertices[0];
  for (const auto& v : mesh.vertices) low = low.cwiseMin(v), high = high.cwiseMax(v);
  const double extent = (high - low).maxCoeff();
  // Zero-area triangles make FCL's mesh distance return 0 everywhere: drop them here.
  std::vector<std::array<int, 3>> kept;
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    const double area2 = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a).norm();
    if (area2 > 2e-12 * extent * extent) kept.push_back(tri);
  }
  mesh.dropped_degenerate = static_cast<int>(mesh.triangles.size() - kept.size());
  mesh.triangles = std::move(kept);
  if (mesh.triangles.empty())
    throw MeshError("the mesh has no triangle of non-zero area (all " + std::to_string(mesh.dropped_degenerate) +
                    " are degenerate)");
  return mesh;
}

ObstacleState obstacleStateAt(const ObstacleConfig& obstacle, double t) {
  ObstacleState state;
  state.pose = obstacle.pose;
  const ObstacleMotion& m = obstacle.motion;
  const double w = kTwoPi / m.period, theta = w * t + m.phase;
  if (m.type == ObstacleMotion::Type::Linear) {
    state.pose.t += m.amplitude * std::sin(theta);
    state.velocity = m.amplitude * (w * std::cos(theta));
    state.acceleration = m.amplitude * (-w * w * std::sin(theta));
  } else if (m.type == ObstacleMotion::Type::Circular) {
    // e₁, e₂: a right-handed basis of the plane normal to the axis, e₁ from the world axis least aligned with it.
    const Eigen::Vector3d& n = m.axis;
    Eigen::Vector3d seed = Eigen::Vector3d::Zero();
    Eigen::Index least = 0;
    n.cwiseAbs().minCoeff(&least);
    seed[least] = 1.0;
    const Eigen::Vector3d e1 = (seed - n * n.dot(seed)).normalized(), e2 = n.cross(e1);
    const double c = std::cos(theta), s = std::sin(theta);
    state.pose.t += m.radius * (c * e1 + s * e2);
    state.velocity = m.radius * w * (-s * e1 + c * e2);
    state.acceleration = -m.radius * w * w * (c * e1 + s * e2);
  }
  return state;
}

const std::vector<CollisionBody>& robotBodies(const World* world, const RobotModel& robot) {
  return world != nullptr && world->has_robot_bodies ? world->robot_bodies : robot.collisionBodies();
}

}  // namespace rmpkit
