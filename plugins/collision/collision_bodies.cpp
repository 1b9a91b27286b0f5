// map/collision's scene: robot bodies and world obstacles as shapes, built once from the robot and the world.
#include "collision_bodies.hpp"

#include <algorithm>
#include <numeric>

#include <rmpkit/parameters.hpp>

namespace rmpkit::collision {
namespace {

/// The error for a mesh body whose file was not found: the <mesh> element's location and every place searched.
ParameterError unresolvedMesh(const CollisionBody& body, const std::string& link) {
  std::string searched;
  for (const auto& place : body.mesh_searched) searched += (searched.empty() ? "" : "; ") + place;
  const std::string where = body.mesh_location.empty() ? "" : " (" + body.mesh_location + ")";
  const bool package = body.mesh_filename.rfind("package://", 0) == 0;
  return ParameterError("", "collision body '" + body.name + "' of link '" + link + "': mesh '" + body.mesh_filename +
                                "'" + where + " cannot be found: " + searched,
                        std::string(package ? "give the package's folder with --package-path DIR or robot.packages, "
                                              "or replace"
                                            : "replace") +
                            " the link's bodies by primitives in robot.collision_bodies");
}

Shape shapeOfBody(const CollisionBody& body, CylinderAs cylinders, MeshAs meshes, const std::string& link) {
  Shape shape;
  shape.origin = body.origin;
  shape.radius = body.radius;
  shape.half_length = 0.5 * body.length;
  switch (body.shape) {
    case CollisionBody::Shape::Sphere: shape.kind = Shape::Kind::Sphere; break;
    case CollisionBody::Shape::Capsule: shape.kind = Shape::Kind::Capsule; break;
    case CollisionBody::Shape::Cylinder:
      shape.kind = cylinders == CylinderAs::Cylinder ? Shape::Kind::Cylinder : Shape::Kind::Capsule;
      // Same overall length: the caps end where the cylinder ends.
      if (cylinders == CylinderAs::Capsule) shape.half_length = std::max(0.5 * body.length - body.radius, 0.0);
      break;
    case CollisionBody::Shape::Box:
      shape.kind = Shape::Kind::Box;
      shape.half_size = 0.5 * body.box_size;
      break;
    case CollisionBody::Shape::Mesh: {
      if (body.mesh_path.empty()) throw unresolvedMesh(body, link);
      std::shared_ptr<const TriangleMesh> mesh;
      try {
        mesh = std::make_shared<const TriangleMesh>(loadMesh(body.mesh_path, body.mesh_scale));
      } catch (const MeshError& problem) {
        throw ParameterError("", "collision body '" + body.name + "' of link '" + link + "': cannot read mesh file '" +
                                     body.mesh_path + "': " + problem.what(),
                             "replace the link's bodies by primitives in robot.collision_bodies");
      }
      try {
        const Pose origin = shape.origin;
        shape = meshShape(std::move(mesh), meshes == MeshAs::Hull);
        shape.origin = origin;
      } catch (const Error& problem) {
        throw ParameterError("", "collision body '" + body.name + "' of link '" + link + "': mesh file '" +
                                     body.mesh_path + "': " + problem.what(),
                             "collide with its triangles (meshes: mesh), or replace the link's bodies by primitives "
                             "in robot.collision_bodies");
      }
      break;
    }
  }
  computeBound(shape);
  return shape;
}

Shape shapeOfObstacle(const ObstacleConfig& obstacle) {
  Shape shape;
  const Parameters& p = obstacle.params;
  if (obstacle.type == "sphere") shape.kind = Shape::Kind::Sphere;
  if (obstacle.type == "capsule") shape.kind = Shape::Kind::Capsule;
  if (obstacle.type == "cylinder") shape.kind = Shape::Kind::Cylinder;
  if (obstacle.type == "box") shape.kind = Shape::Kind::Box, shape.half_size = 0.5 * p.vector("size");
  if (obstacle.type == "plane") shape.kind = Shape::Kind::Plane;
  if (obstacle.type == "mesh") {
    auto mesh = obstacle.mesh ? obstacle.mesh
                              : std::make_shared<const TriangleMesh>(loadMesh(p.string("file"), p.vector("scale")));
    try {
      shape = meshShape(std::move(mesh), p.has("hull") && p.boolean("hull"));
    } catch (const Error& problem) {
      throw ParameterError("", "obstacle '" + obstacle.name + "': mesh file '" + p.string("file") + "': " +
                                   problem.what(),
                           "set hull: false to collide with its triangles");
    }
  }
  if (p.has("radius")) shape.radius = p.number("radius");
  if (p.has("length")) shape.half_length = 0.5 * p.number("length");
  computeBound(shape);
  return shape;
}

}  // namespace

Shape meshShape(std::shared_ptr<const TriangleMesh> mesh, bool hull) {
  Shape shape;
  shape.kind = Shape::Kind::Mesh;
  if (hull) {
    auto convex = std::make_shared<const ConvexHull>(convexHull(*mesh));
    auto triangles = std::make_shared<TriangleMesh>();
    triangles->vertices = convex->vertices;
    triangles->triangles = convex->triangles;
    shape.mesh = std::move(triangles);
    shape.hull = std::move(convex);
  } else {
    shape.closed = isClosedMesh(*mesh);
    shape.mesh = std::move(mesh);
  }
  return shape;
}

std::vector<int> rigidGroups(const RobotModel& robot) {
  std::vector<int> group(robot.links().size());
  std::iota(group.begin(), group.end(), 0);
  auto find = [&](int i) {
    while (group[i] != i) i = group[i] = group[group[i]];
    return i;
  };
  for (const auto& joint : robot.joints())
    if (joint.type == JointType::Fixed) group[find(joint.child_link)] = find(joint.parent_link);
  for (std::size_t i = 0; i < group.size(); ++i) group[i] = find(static_cast<int>(i));
  return group;
}

std::vector<Body> buildBodies(const RobotModel& robot, const World* world, CylinderAs cylinders, MeshAs meshes) {
  const std::vector<int> group = rigidGroups(robot);
  std::vector<Body> bodies;
  for (const auto& body : robotBodies(world, robot)) {
    const std::string& link = robot.links()[body.link].name;
    Body b;
    b.name = body.name.rfind(link + "/", 0) == 0 ? body.name : link + "/" + body.name;
    b.link = body.link;
    b.group = group[body.link];
    b.moves = !robot.links()[body.link].support_joints.empty();
    b.shape = shapeOfBody(body, cylinders, meshes, link);
    bodies.push_back(std::move(b));
  }
  return bodies;
}

std::vector<Obstacle> buildObstacles(const World* world) {
  std::vector<Obstacle> obstacles;
  if (!world) return obstacles;
  for (const auto& config : world->obstacles) {
    Obstacle o{config, config.motion.type != ObstacleMotion::Type::Static, shapeOfObstacle(config), nullptr};
    if (o.shape.kind == Shape::Kind::Box) o.box_slack = o.shape.bound_radius - o.shape.half_size.minCoeff();
    obstacles.push_back(std::move(o));
  }
  return obstacles;
}

}  // namespace rmpkit::collision
