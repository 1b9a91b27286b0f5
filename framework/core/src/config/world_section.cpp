// The world section (obstacles: shape, pose, motion, meshes) and robot.collision_bodies (per-link replacements of the
// URDF's collision bodies by primitives).
#include <filesystem>
#include <set>

#include "config/sections.hpp"

namespace rmpkit::config {
namespace {

/// The keys of a shape by type: radius, length, size, or a mesh file and scale.
void addShapeKeys(ParamSchema& s, const std::string& type) {
  if (type == "sphere" || type == "cylinder" || type == "capsule")
    s.number("radius", "sphere, cylinder or capsule radius", "m").required().min(0, true);
  if (type == "cylinder" || type == "capsule")
    s.number("length", "length along the frame's z axis (a capsule's without its caps)", "m").required().min(0, true);
  if (type == "box") s.vector("size", 3, "full side lengths", "m").required().min(0, true);
  if (type == "mesh") {
    s.path("file", "mesh file (STL or OBJ)").required();
    s.vector("scale", 3, "per-axis scale", "").defaultsTo(std::vector<double>{1, 1, 1}).min(0, true);
  }
}

}  // namespace

ParamSchema obstacleSchema(const std::string& type) {
  ParamSchema s;
  s.string("name", "obstacle name, unique in the world").required();
  s.enumeration("type", {"sphere", "box", "cylinder", "capsule", "plane", "mesh"}, "shape").required();
  s.vector("position", 3, "origin of the obstacle frame in the world (the centre of its motion)", "m")
      .defaultsTo(std::vector<double>{0, 0, 0});
  s.vector("rpy", 3, "roll, pitch, yaw of the obstacle frame", "rad").defaultsTo(std::vector<double>{0, 0, 0});
  addShapeKeys(s, type);
  if (type == "mesh")
    s.boolean("hull", "collide with the mesh's convex hull (faster, a signed distance inside) instead of its triangles")
        .defaultsTo(false);
  return s;
}

ParamSchema motionSchema(const std::string& type) {
  ParamSchema s;
  s.enumeration("type", {"static", "linear", "circular"}, "how the obstacle moves").required();
  if (type == "linear") s.vector("amplitude", 3, "A in p(t) = position + A sin(2π t / period + phase)", "m").required();
  if (type == "circular") {
    s.number("radius", "R in p(t) = position + R (cos θ e₁ + sin θ e₂), θ = 2π t / period + phase", "m").required().min(0, true);
    s.vector("axis", 3, "normal of the circle's plane (normalised; e₁, e₂ span the plane)", "").defaultsTo(std::vector<double>{0, 0, 1});
  }
  if (type == "linear" || type == "circular") {
    s.number("period", "time of one back-and-forth or one turn", "s").required().min(0, true);
    s.number("phase", "phase at t = 0", "rad").defaultsTo(0.0);
  }
  return s;
}

ParamSchema bodyOverrideSchema(const std::string& type) {
  ParamSchema s;
  s.enumeration("type", {"sphere", "box", "cylinder", "capsule"}, "shape").required();
  s.vector("position", 3, "origin of the shape in the link frame", "m").defaultsTo(std::vector<double>{0, 0, 0});
  s.vector("rpy", 3, "roll, pitch, yaw of the shape in the link frame", "rad").defaultsTo(std::vector<double>{0, 0, 0});
  addShapeKeys(s, type);
  return s;
}

namespace {

/// The type key of a mapping selects its schema: checked alone first, so that a wrong type gives one error.
std::optional<std::string> typeOf(YamlReader& reader, const YAML::Node& map, const ParamSchema& any_type,
                                  const std::string& yaml_path, const std::string& path) {
  const YAML::Node type_node = child(map, "type");
  if (!map.IsMap()) return std::string();  // validate() reports it
  const ParamSpec& spec = *any_type.find("type");
  if (!type_node.IsDefined()) {
    reader.error(map, yaml_path, path, "", "missing required key 'type'; expected " + spec.expected(),
                 {"the type decides which other keys apply"});
    return std::nullopt;
  }
  if (auto checked = reader.convert(type_node, spec, yaml_path + ".type", path, "", "key"))
    return std::get<std::string>(*checked);
  return std::nullopt;
}

std::shared_ptr<const TriangleMesh> loadMeshAt(YamlReader& reader, const YAML::Node& at, const std::string& yaml_path,
                                               const std::string& path, const std::string& file,
                                               const Eigen::Vector3d& scale) {
  std::error_code error;
  if (!std::filesystem::exists(file, error)) {
    reader.error(at, yaml_path, path, "", "mesh file '" + file + "' does not exist");
  } else if (!std::filesystem::is_regular_file(file, error)) {
    reader.error(at, yaml_path, path, "", "mesh file '" + file + "' is not a regular file");
  } else {
    try {
      return std::make_shared<const TriangleMesh>(loadMesh(file, scale));
    } catch (const MeshError& problem) {
      reader.error(at, yaml_path, path, "", "cannot read mesh file '" + file + "': " + problem.what());
    }
  }
  return nullptr;
}

/// An obstacle's motion; false after reporting a problem.
bool readMotion(YamlReader& reader, const YAML::Node& motion_node, const std::string& yaml_path,
                const std::string& path, ObstacleMotion& motion) {
  const auto type = typeOf(reader, motion_node, motionSchema(""), yaml_path, path);
  if (!type) return false;
  bool ok = true;
  const ParamSchema schema = motionSchema(*type);
  const Parameters m = reader.validate(motion_node, motion_node, schema, yaml_path, path, "", "key", "keys", &ok);
  if (ok && *type == "linear") {
    motion.type = ObstacleMotion::Type::Linear;
    motion.amplitude = m.vector("amplitude");
  } else if (ok && *type == "circular") {
    motion.type = ObstacleMotion::Type::Circular;
    motion.radius = m.number("radius");
    const Eigen::Vector3d axis = m.vector("axis");
    if (axis.norm() < 1e-9) {
      reader.error(child(motion_node, "axis"), yaml_path + ".axis", path, "",
                   "key 'axis' is the zero vector; expected a direction normal to the circle");
      ok = false;
    } else {
      motion.axis = axis.normalized();
    }
  }
  if (ok && motion.type != ObstacleMotion::Type::Static) {
    motion.period = m.number("period");
    motion.phase = m.number("phase");
  }
  return ok;
}

/// One obstacle of world.obstacles, appended to the world unless it has a problem (reported).
void readObstacle(YamlReader& reader, const YAML::Node& obstacle, std::size_t i, std::set<std::string>& names,
                  World& world) {
  const std::string yaml_path = "world.obstacles." + std::to_string(i);
  const std::string path = "/world/obstacles/" + std::to_string(i);
  const auto type = typeOf(reader, obstacle, obstacleSchema(""), yaml_path, path);
  if (!type) return;
  bool ok = true;
  const ParamSchema schema = obstacleSchema(*type);
  Parameters p = reader.validate(obstacle, obstacle, schema, yaml_path, path, "", "key", "keys", &ok, {"motion"});
  ObstacleMotion motion;
  if (const YAML::Node motion_node = child(obstacle, "motion"); motion_node.IsDefined() && !motion_node.IsNull())
    ok = readMotion(reader, motion_node, yaml_path + ".motion", path + "/motion", motion) && ok;
  if (!ok) return;
  const std::string& name = p.string("name");
  // Names label log columns, closest pairs and the viewer's objects: text a reader can tell apart.
  if (name.empty() || name.find_first_of("/,\"") != std::string::npos ||
      name.find_first_not_of(" ") == std::string::npos) {
    reader.error(child(obstacle, "name"), yaml_path + ".name", path, "",
                 "obstacle name " + quotedExcerpt(name) + " cannot name an obstacle; expected a non-empty name "
                 "without '/', ',' or '\"'");
    return;
  }
  if (!names.insert(name).second) {
    reader.error(child(obstacle, "name"), yaml_path + ".name", path, "", "obstacle name '" + p.string("name") + "' is used twice");
    return;
  }
  ObstacleConfig config{p.string("name"), *type, poseFromPositionRpy(p.vector("position"), p.vector("rpy")), p, motion,
                        nullptr};
  if (*type == "mesh") {
    config.mesh = loadMeshAt(reader, child(obstacle, "file"), yaml_path + ".file", path, p.string("file"), p.vector("scale"));
    if (!config.mesh) return;
  }
  world.obstacles.push_back(std::move(config));
}

void readObstacles(YamlReader& reader, const YAML::Node& root, World& world) {
  const YAML::Node world_node = child(root, "world");
  if (!world_node.IsDefined() || world_node.IsNull()) return;
  if (!reader.checkKeys(world_node, {"obstacles"}, "world", "/world", "", "key", "keys")) return;
  const YAML::Node obstacles = child(world_node, "obstacles");
  if (obstacles.IsDefined() && !obstacles.IsSequence()) {
    reader.error(obstacles, "world.obstacles", "/world/obstacles", "", "expected a list of obstacles; got " + describeFound(obstacles));
    return;
  }
  if (!obstacles.IsDefined()) return;
  std::set<std::string> names;
  for (std::size_t i = 0; i < obstacles.size(); ++i) readObstacle(reader, obstacles[i], i, names, world);
}

/// One primitive of robot.collision_bodies.<link>[k], or nullopt after reporting a problem.
std::optional<CollisionBody> readBodyOverride(YamlReader& reader, const YAML::Node& shape, const std::string& link,
                                              int link_index, std::size_t k, const std::string& yaml_path,
                                              const std::string& path) {
  const std::string shape_path = yaml_path + "." + std::to_string(k);
  const auto type = typeOf(reader, shape, bodyOverrideSchema(""), shape_path, path);
  if (!type) return std::nullopt;
  bool ok = true;
  const ParamSchema schema = bodyOverrideSchema(*type);
  const Parameters p = reader.validate(shape, shape, schema, shape_path, path, "", "key", "keys", &ok);
  if (!ok) return std::nullopt;
  CollisionBody body;
  body.name = link + "/override_" + std::to_string(k);
  body.link = link_index;
  body.origin = poseFromPositionRpy(p.vector("position"), p.vector("rpy"));
  if (*type == "sphere") body.shape = CollisionBody::Shape::Sphere;
  if (*type == "box") body.shape = CollisionBody::Shape::Box, body.box_size = p.vector("size");
  if (*type == "cylinder") body.shape = CollisionBody::Shape::Cylinder;
  if (*type == "capsule") body.shape = CollisionBody::Shape::Capsule;
  if (p.has("radius")) body.radius = p.number("radius");
  if (p.has("length")) body.length = p.number("length");
  return body;
}

/// The link named by a key of robot.collision_bodies, or nullopt after reporting that the robot has none.
std::optional<int> overrideLink(YamlReader& reader, const RobotModel& robot, const YAML::Node& key,
                                const std::string& yaml_path, const std::string& path) {
  const std::string link = key.Scalar();
  if (const auto index = robot.findLink(link)) return *index;
  std::vector<std::string> names;
  for (const auto& l : robot.links()) names.push_back(l.name);
  const auto near = nearestNames(link, names);
  reader.error(key, yaml_path, path, "", "robot '" + robot.name() + "' has no link '" + link + "'",
               near.empty() ? std::vector<std::string>{} : std::vector<std::string>{"did you mean " + quotedList(near) + "?"});
  return std::nullopt;
}

void readCollisionBodies(YamlReader& reader, const YAML::Node& root, Configuration& configuration) {
  const YAML::Node overrides = child(child(root, "robot"), "collision_bodies");
  if (!configuration.robot || !overrides.IsDefined() || overrides.IsNull()) return;
  const RobotModel& robot = *configuration.robot;
  if (!overrides.IsMap()) {
    reader.error(overrides, "robot.collision_bodies", "/robot/collision_bodies", "",
                 "expected a mapping from link names to lists of shapes; got " + describeFound(overrides));
    return;
  }
  std::set<int> replaced;
  std::vector<CollisionBody> added;
  for (auto it = overrides.begin(); it != overrides.end(); ++it) {
    const std::string link = it->first.Scalar();
    const std::string yaml_path = "robot.collision_bodies." + link, path = "/robot/collision_bodies/" + link;
    const auto index = overrideLink(reader, robot, it->first, yaml_path, path);
    if (!index) continue;
    if (!it->second.IsSequence()) {
      reader.error(it->second, yaml_path, path, "", "expected a list of shapes (empty: no bodies on this link); got " +
                   describeFound(it->second));
      continue;
    }
    replaced.insert(*index);
    for (std::size_t k = 0; k < it->second.size(); ++k)
      if (auto body = readBodyOverride(reader, it->second[k], link, *index, k, yaml_path, path)) added.push_back(*body);
  }
  World& world = configuration.world;
  world.has_robot_bodies = true;
  for (const auto& body : robot.collisionBodies())
    if (!replaced.count(body.link)) world.robot_bodies.push_back(body);
  for (const auto& body : added) world.robot_bodies.push_back(body);
}

}  // namespace

void readWorld(YamlReader& reader, const YAML::Node& root, Configuration& configuration) {
  readObstacles(reader, root, configuration.world);
  readCollisionBodies(reader, root, configuration);
}

}  // namespace rmpkit::config
