// Helpers shared by the collision tests: primitive shapes, FCL's distance of a pair, the Panda's ready pose, worlds
// through the real loader, maps by YAML, probe bodies, obstacles and cube meshes.
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "collision_map.hpp"
#include "fcl_distance.hpp"
#include "geometry.hpp"
#include "rmpkit/configuration.hpp"
#include "support/plugin_test.hpp"
#include "support/test_support.hpp"

namespace rmpkit::collision::test_helpers {

/// A sphere of radius r (m), its bound computed.
inline Shape sphereShape(double r) {
  Shape s;
  s.kind = Shape::Kind::Sphere, s.radius = r;
  computeBound(s);
  return s;
}

/// A capsule of radius r and core half-length half_length (m) along its z axis, its bound computed.
inline Shape capsuleShape(double r, double half_length) {
  Shape s;
  s.kind = Shape::Kind::Capsule, s.radius = r, s.half_length = half_length;
  computeBound(s);
  return s;
}

/// A cylinder of radius r and half-length half_length (m) along its z axis, its bound computed.
inline Shape cylinderShape(double r, double half_length) {
  Shape s;
  s.kind = Shape::Kind::Cylinder, s.radius = r, s.half_length = half_length;
  computeBound(s);
  return s;
}

/// A box of these half sizes (m), its bound computed.
inline Shape boxShape(const Eigen::Vector3d& half) {
  Shape s;
  s.kind = Shape::Kind::Box, s.half_size = half;
  computeBound(s);
  return s;
}

/// fclDistance of a (at pose pa) and b (at pb), with a fallback normal (0.6, 0, 0.8) that no answer of the tests equals.
inline PairGeometry fclPair(const FclObject& a, const Pose& pa, const FclObject& b, const Pose& pb) {
  FclScratch scratch;
  PairGeometry g;
  g.normal = Eigen::Vector3d(0.6, 0.0, 0.8);
  fclDistance(a, pa, b, pb, scratch, g);
  return g;
}

/// The Panda's ready pose (rad).
inline const Eigen::VectorXd& readyPose() {
  static const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785).finished();
  return q;
}

/// "[x, y, z]".
inline std::string vec(const Eigen::Vector3d& v) {
  return "[" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + "]";
}

/// Obstacles from YAML list entries, through the real loader (schemas, motion, meshes relative to base_dir).
inline std::vector<ObstacleConfig> loadObstacles(const std::vector<std::string>& entries, const std::string& base_dir = "") {
  std::string list;
  for (const auto& e : entries) list += (list.empty() ? "" : ", ") + e;
  const std::string config = "robot: {urdf: " + test::sourcePath("robots/panda/panda.urdf") + "}\nworld: {obstacles: [" +
                             list + "]}\ntree: {d: {type: rmp/damping}}\nsimulation: {duration: 1}\n";
  LoadOptions options;
  options.registry = test::pluginRegistry();
  return loadConfigurationFromString(config, "world.yaml", base_dir, options).world.obstacles;
}

/// map/collision with parameters from YAML, for a world (used during construction only).
inline std::shared_ptr<const CollisionMap> makeMap(const std::shared_ptr<const RobotModel>& robot, const World& world,
                                                   const std::string& params_yaml) {
  const ParamSchema schema = CollisionMap::schema();
  const Parameters params = parseParameters(params_yaml, schema, "params.yaml", "/tree/collision", "map/collision");
  const ParentSpace parent = test::robotRoot(*robot);
  const std::string path = "/tree/collision";
  return std::make_shared<const CollisionMap>(PluginContext{params, parent, robot, path, 1, &world});
}

/// A scratch folder for the tests' mesh files.
inline std::string tempDir() {
  const auto dir = std::filesystem::path(test::scratchPath("rmpkit_collision_test"));
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// A unit-cube OBJ (half size h, m) in tempDir(), with three zero-area triangles and a repeated vertex if degenerate.
inline std::string cubeObj(double h, bool degenerate) {
  const std::string path = tempDir() + (degenerate ? "/cube_degenerate.obj" : "/cube.obj");
  std::ofstream out(path);
  for (int k = 0; k < 8; ++k)
    out << "v " << (k & 1 ? h : -h) << " " << (k & 2 ? h : -h) << " " << (k & 4 ? h : -h) << "\n";
  const int faces[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (const auto& f : faces) out << "f " << f[0] << " " << f[1] << " " << f[2] << " " << f[3] << "\n";
  if (degenerate) {
    out << "v 0 0 " << h << "\n";  // vertex 9: on the top face, between others
    out << "f 5 5 6\nf 6 9 6\nf 1 1 1\n";  // three zero-area triangles
  }
  return path;
}

/// A probe body "probe" of the given shape on a link: radius 0.04 m, length 0.12 m, box 0.06 x 0.08 x 0.1 m, or the
/// degenerate cube mesh scaled (0.6, 0.8, 1).
inline CollisionBody body(CollisionBody::Shape shape, const std::string& link, const RobotModel& robot,
                          const Pose& origin = {}) {
  CollisionBody b;
  b.name = "probe";
  b.link = robot.linkIndex(link);
  b.shape = shape;
  b.origin = origin;
  b.radius = 0.04;
  b.length = 0.12;
  b.box_size = Eigen::Vector3d(0.06, 0.08, 0.1);
  if (shape == CollisionBody::Shape::Mesh) {
    b.mesh_filename = b.mesh_path = cubeObj(0.05, true);
    b.mesh_scale = Eigen::Vector3d(0.6, 0.8, 1.0);
  }
  return b;
}

/// An obstacle named after its type at a position (m) and rpy (rad) through the loader: sphere r 0.05 m, capsule and
/// cylinder r 0.03 m and length 0.15 m, box 0.1 x 0.14 x 0.08 m unless extra (more YAML keys) gives a size.
inline ObstacleConfig obstacle(const std::string& type, const Eigen::Vector3d& position, const Eigen::Vector3d& rpy,
                               const std::string& extra = "") {
  std::string yaml = "{name: " + type + ", type: " + type + ", position: [" + std::to_string(position.x()) + ", " +
                     std::to_string(position.y()) + ", " + std::to_string(position.z()) + "], rpy: [" +
                     std::to_string(rpy.x()) + ", " + std::to_string(rpy.y()) + ", " + std::to_string(rpy.z()) + "]";
  if (type == "sphere") yaml += ", radius: 0.05";
  if (type == "capsule" || type == "cylinder") yaml += ", radius: 0.03, length: 0.15";
  if (type == "box" && extra.find("size") == std::string::npos) yaml += ", size: [0.1, 0.14, 0.08]";
  yaml += extra + "}";
  return loadObstacles({yaml}, tempDir()).at(0);
}

}  // namespace rmpkit::collision::test_helpers
