#include "rmpkit/experiments/scene.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "rmpkit/capabilities.hpp"
#include "rmpkit/controller.hpp"
#include "rmpkit/experiments/json.hpp"
#include "rmpkit/task_maps.hpp"
#include "rmpkit/world.hpp"

namespace rmpkit {
namespace {

void writePose(JsonWriter& json, const Pose& pose) {
  const Eigen::Quaterniond q(pose.R);
  json.beginObject();
  json.key("p").value(std::vector<double>{pose.t.x(), pose.t.y(), pose.t.z()});
  json.key("q").value(std::vector<double>{q.w(), q.x(), q.y(), q.z()});
  json.endObject();
}

std::vector<double> numbers(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// A triangle mesh as {v: [x0, y0, z0, ...], f: [i0, j0, k0, ...]} (m, in its own frame).
void writeMesh(JsonWriter& json, const TriangleMesh& mesh) {
  std::vector<double> vertices, faces;
  vertices.reserve(mesh.vertices.size() * 3);
  for (const Eigen::Vector3d& v : mesh.vertices) vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
  faces.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) faces.insert(faces.end(), {double(t[0]), double(t[1]), double(t[2])});
  json.beginObject();
  json.key("v").value(vertices);
  json.key("f").value(faces);
  json.endObject();
}

/// A mesh file read as the collision code reads it, or null (the viewer then leaves the shape out).
std::shared_ptr<const TriangleMesh> tryLoadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  if (path.empty()) return nullptr;
  try {
    return std::make_shared<const TriangleMesh>(loadMesh(path, scale));
  } catch (const Error&) {
    return nullptr;
  }
}

void writeBody(JsonWriter& json, const RobotModel& robot, const CollisionBody& body) {
  json.beginObject();
  json.key("name").value(body.name);
  json.key("link").value(robot.links()[static_cast<std::size_t>(body.link)].name);
  json.key("shape").value(collisionShapeName(body.shape));
  json.key("origin");
  writePose(json, body.origin);
  json.key("radius").value(body.radius);
  json.key("length").value(body.length);
  json.key("size").value(numbers(body.box_size));
  json.key("mesh");
  const auto mesh = body.shape == CollisionBody::Shape::Mesh ? tryLoadMesh(body.mesh_path, body.mesh_scale) : nullptr;
  if (mesh) writeMesh(json, *mesh); else json.null();
  json.endObject();
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": error: cannot read the robot's URDF for the scene");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The meshes the URDF's <visual> elements name, as the robot resolved them (package://, file://, relative to the
/// URDF), keyed by the name as written; one the robot could not find is left out, and the viewer says it is missing.
void writeVisualMeshes(JsonWriter& json, const RobotModel& robot) {
  json.key("meshes").beginObject();
  for (const auto& [name, path] : robot.visualMeshFiles()) {
    if (path.empty()) continue;
    // urdf-loader applies the element's scale itself: the mesh goes in unscaled.
    if (const auto loaded = tryLoadMesh(path, Eigen::Vector3d::Ones())) {
      json.key(name);
      writeMesh(json, *loaded);
    }
  }
  json.endObject();
}

/// The links of the maps that read a frame on the robot: the tools a viewer draws the path of (mission maps first).
std::vector<std::string> toolLinks(const Configuration& c) {
  std::vector<std::string> mission, other;
  const RmpTree& tree = *c.tree;
  for (const TreeNode& node : tree.nodes()) {
    const auto* map = node.kind == TreeNode::Kind::TaskMap ? dynamic_cast<const RelativeFrameMap*>(node.map.get()) : nullptr;
    if (map == nullptr) continue;
    bool has_mission = false;
    for (NodeId child : node.children) has_mission = has_mission || tree.node(child).initial.mission;
    const std::string& link = c.robot->links()[static_cast<std::size_t>(map->frame().link())].name;
    auto& list = has_mission ? mission : other;
    if (std::find(list.begin(), list.end(), link) == list.end()) list.push_back(link);
  }
  for (const auto& link : other)
    if (std::find(mission.begin(), mission.end(), link) == mission.end()) mission.push_back(link);
  return mission;
}

void writeRobot(JsonWriter& json, const Configuration& c) {
  const RobotModel& robot = *c.robot;
  const std::string urdf = readText(robot.sourceFile());
  json.key("robot").beginObject();
  json.key("name").value(robot.name());
  json.key("urdf").value(urdf);
  json.key("has_visuals").value(urdf.find("<visual") != std::string::npos);
  json.key("root");
  writePose(json, robot.rootPose());
  json.key("q_names").value(configurationNames(c));
  json.key("joints").beginArray();
  for (const Joint& joint : robot.joints()) {
    if (joint.q_index < 0) continue;
    json.beginObject();
    json.key("name").value(joint.name);
    json.key("type").value(jointTypeName(joint.type));
    json.key("q_index").value(joint.q_index);
    json.key("origin");
    writePose(json, joint.origin);
    json.endObject();
  }
  json.endArray();
  json.key("bodies").beginArray();
  for (const CollisionBody& body : robotBodies(&c.world, robot)) writeBody(json, robot, body);
  json.endArray();
  writeVisualMeshes(json, robot);
  json.key("tool_links").value(toolLinks(c));
  json.endObject();
}

void writeMotion(JsonWriter& json, const ObstacleMotion& m) {
  json.beginObject();
  const char* type = m.type == ObstacleMotion::Type::Linear ? "linear"
                     : m.type == ObstacleMotion::Type::Circular ? "circular" : "static";
  json.key("type").value(type);
  json.key("amplitude").value(numbers(m.amplitude));
  json.key("radius").value(m.radius);
  // The circle's basis as world.cpp's obstacleStateAt builds it, so that the page needs no rule of its own:
  // its points at θ = 0 and θ = π/2 less the centre.
  ObstacleConfig probe;
  probe.motion = m;
  probe.motion.type = ObstacleMotion::Type::Circular;
  probe.motion.radius = 1.0;
  probe.motion.period = 4.0;
  probe.motion.phase = 0.0;
  json.key("e1").value(numbers(obstacleStateAt(probe, 0.0).pose.t));
  json.key("e2").value(numbers(obstacleStateAt(probe, 1.0).pose.t));
  json.key("period").value(m.period);
  json.key("phase").value(m.phase);
  json.endObject();
}

void writeObstacles(JsonWriter& json, const World& world) {
  json.key("obstacles").beginArray();
  for (const ObstacleConfig& o : world.obstacles) {
    json.beginObject();
    json.key("name").value(o.name);
    json.key("type").value(o.type);
    json.key("pose");
    writePose(json, o.pose);
    if (o.params.has("radius")) json.key("radius").value(o.params.number("radius"));
    if (o.params.has("length")) json.key("length").value(o.params.number("length"));
    if (o.params.has("size")) {
      const Eigen::VectorXd size = o.params.vector("size");
      json.key("size").value(std::vector<double>(size.data(), size.data() + size.size()));
    }
    if (o.type == "plane") json.key("extent").value(4.0);  // drawn as a 4 m square about its point
    json.key("mesh");
    if (o.mesh) writeMesh(json, *o.mesh); else json.null();
    json.key("motion");
    writeMotion(json, o.motion);
    json.endObject();
  }
  json.endArray();
}

/// The goal x* = x + d of a leaf with a goal at the controller's last pushforward, in its parent's coordinates.
bool goalOf(const Controller& controller, const TreeNode& leaf, Eigen::VectorXd& goal) {
  const TreeData& data = controller.data();
  const Eigen::VectorXd& x = data.x(leaf.parent);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(x.size());
  if (!leaf.goal->goalDisplacement(LeafInput{x, data.xd(leaf.parent), 0.0, data.kinematics()}, d)) return false;
  goal = x + d;
  return goal.allFinite();
}

/// Goals' world frames and the drawn surfaces of every map with WorldDrawing, at q0.
void writeDrawings(JsonWriter& json, const Configuration& c) {
  Controller controller(c);
  controller.pushforward(c.q0, c.qd0, 0.0);
  const RmpTree& tree = *c.tree;
  JsonWriter goals, surfaces;
  goals.beginArray();
  surfaces.beginArray();
  for (const TreeNode& node : tree.nodes()) {
    const auto* drawing = node.kind == TreeNode::Kind::TaskMap ? dynamic_cast<const WorldDrawing*>(node.map.get()) : nullptr;
    if (drawing == nullptr) continue;
    std::vector<Eigen::VectorXd> points;
    for (NodeId id : node.children) {
      const TreeNode& child = tree.node(id);
      Eigen::VectorXd goal;
      Pose frame;
      if (child.kind != TreeNode::Kind::Leaf || child.goal == nullptr || !goalOf(controller, child, goal)) continue;
      points.push_back(goal);
      if (!drawing->worldFrameAt(goal, frame)) continue;
      goals.beginObject();
      goals.key("node").value(child.path);
      goals.key("group").value(child.initial.group);
      goals.key("mission").value(child.initial.mission);
      goals.key("frame");
      writePose(goals, frame);
      goals.endObject();
    }
    const auto lines = drawing->surfaceLines(points);
    if (lines.empty()) continue;
    surfaces.beginObject();
    surfaces.key("node").value(node.path);
    surfaces.key("lines").beginArray();
    for (const auto& line : lines) {
      std::vector<double> flat;
      for (const Eigen::Vector3d& p : line) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
      surfaces.value(flat);
    }
    surfaces.endArray();
    surfaces.endObject();
  }
  goals.endArray();
  surfaces.endArray();
  json.key("goals").raw(goals.text());
  json.key("surfaces").raw(surfaces.text());
}

}  // namespace

std::string sceneJson(const Configuration& c) {
  JsonWriter json;
  json.beginObject();
  json.key("config").value(c.config_file);
  json.key("dt").value(c.simulation.dt);
  json.key("q0").value(std::vector<double>(c.q0.data(), c.q0.data() + c.q0.size()));
  if (c.robot) writeRobot(json, c); else json.key("robot").null();
  writeObstacles(json, c.world);
  writeDrawings(json, c);
  json.key("missions").beginArray();
  for (NodeId id : c.mission_nodes) {
    const TreeNode& node = c.tree->node(id);
    json.beginObject();
    json.key("node").value(node.path);
    json.key("group").value(node.initial.group);
    json.endObject();
  }
  json.endArray();
  json.key("input").beginObject();
  const int dim = c.input ? c.input->dim() : 0;
  json.key("dim").value(dim);
  std::vector<std::string> names;
  for (int i = 0; i < dim; ++i)
    names.push_back(c.input_space && c.input_space->dim() == dim ? c.input_space->labels[static_cast<std::size_t>(i)]
                                                                 : "u/" + std::to_string(i));
  json.key("names").value(names);
  json.endObject();
  json.endObject();
  return json.text();
}

}  // namespace rmpkit
