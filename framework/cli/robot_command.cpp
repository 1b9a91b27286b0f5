// `rmpkit robot`: inspect a URDF, or print a frame's pose, Jacobian and J̇q̇ at a state.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "rmpkit/kinematics.hpp"
#include "rmpkit/robot_model.hpp"

namespace rmpkit::cli {
namespace {

constexpr const char* kRobotUsage =
    "usage: rmpkit robot URDF [--floating-base] [--package-path DIR]...\n"
    "       rmpkit robot URDF --frame F --q v1,v2,... [--qd v1,v2,...] [--json] [--floating-base]\n"
    "  --package-path DIR: a folder holding ROS packages for package:// meshes (searched before ROS_PACKAGE_PATH\n"
    "  and AMENT_PREFIX_PATH)\n";

std::string number(double value, const char* format = "%.6g") {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

std::string jsonNumber(double value) { return number(value, "%.17g"); }

std::string vectorText(const Eigen::Vector3d& v) {
  return "[" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + "]";
}

std::string limitsText(const Joint& joint) {
  const char* unit = joint.type == JointType::Prismatic ? "m" : "rad";
  std::string text;
  if (joint.type == JointType::Revolute || joint.type == JointType::Prismatic || joint.limits.lower != joint.urdf_limits.lower ||
      joint.limits.upper != joint.urdf_limits.upper)
    text += "  limits [" + number(joint.limits.lower) + ", " + number(joint.limits.upper) + "] " + unit;
  if (joint.limits.lower != joint.urdf_limits.lower || joint.limits.upper != joint.urdf_limits.upper)
    text += " (URDF [" + number(joint.urdf_limits.lower) + ", " + number(joint.urdf_limits.upper) +
            "], narrowed by its mimic joints)";
  if (std::isfinite(joint.limits.velocity))
    text += "  |v| <= " + number(joint.limits.velocity) + " " + unit + "/s";
  return text;
}

void listRobot(const RobotModel& model) {
  std::cout << "robot '" << model.name() << "' from " << model.sourceFile() << "\n";
  std::cout << "  nq = " << model.nq() << ", nv = " << model.nv()
            << (model.hasFloatingJoint() ? ", floating joint: yes\n" : ", floating joint: no\n");
  std::cout << "links (" << model.links().size() << "):\n";
  for (const auto& link : model.links()) {
    std::cout << "  " << link.name;
    if (link.parent_joint < 0) std::cout << "  (root)";
    else std::cout << "  parent joint " << model.joints()[link.parent_joint].name;
    std::cout << "\n";
  }
  std::cout << "joints (" << model.joints().size() << "):\n";
  for (const auto& joint : model.joints()) {
    std::cout << "  " << joint.name << "  " << jointTypeName(joint.type) << "  "
              << model.links()[joint.parent_link].name << " -> " << model.links()[joint.child_link].name;
    if (joint.type == JointType::Revolute || joint.type == JointType::Continuous ||
        joint.type == JointType::Prismatic)
      std::cout << "  axis " << vectorText(joint.axis);
    std::cout << limitsText(joint);
    if (joint.nq > 0) std::cout << "  q[" << joint.q_index << "] v[" << joint.v_index << "]";
    if (joint.isMimic())
      std::cout << "  mimic: q = " << number(joint.mimic_multiplier) << " * " << model.joints()[joint.mimic_of].name
                << " + " << number(joint.mimic_offset) << " (no coordinate of its own)";
    std::cout << "\n";
  }
  std::cout << "frames (" << model.links().size() << "): every link is a frame:";
  for (const auto& link : model.links()) std::cout << " " << link.name;
  std::cout << "\n";
  std::cout << "collision bodies (" << model.collisionBodies().size() << "):\n";
  for (const auto& body : model.collisionBodies()) {
    std::cout << "  " << body.name << "  on " << model.links()[body.link].name << "  "
              << collisionShapeName(body.shape);
    switch (body.shape) {
      case CollisionBody::Shape::Sphere: std::cout << " radius " << number(body.radius) << " m"; break;
      case CollisionBody::Shape::Cylinder:
      case CollisionBody::Shape::Capsule:
        std::cout << " radius " << number(body.radius) << " m, length " << number(body.length) << " m";
        break;
      case CollisionBody::Shape::Box: std::cout << " size " << vectorText(body.box_size) << " m"; break;
      case CollisionBody::Shape::Mesh:
        std::cout << " '" << body.mesh_filename << "'"
                  << (body.mesh_path.empty() ? " (unresolved" + (body.mesh_location.empty() ? "" : ", " + body.mesh_location) +
                                                   "; --package-path DIR names a folder of packages)"
                                             : " -> " + body.mesh_path);
        break;
    }
    std::cout << "  at " << vectorText(body.origin.t) << "\n";
  }
}

void printFrame(const RobotModel& model, const Kinematics& kinematics, int link, bool json) {
  const Pose& pose = kinematics.linkPose(link);
  Eigen::MatrixXd J(6, model.nv());
  kinematics.frameJacobian(link, Eigen::Vector3d::Zero(), J);
  const Eigen::Matrix<double, 6, 1> jdot = kinematics.frameJdotV(link, Eigen::Vector3d::Zero());
  if (json) {
    auto list = [](auto&& values, int count) {
      std::string text = "[";
      for (int i = 0; i < count; ++i) text += (i ? ", " : "") + jsonNumber(values(i));
      return text + "]";
    };
    std::cout << "{\"frame\": \"" << model.links()[link].name << "\", \"position\": " << list(pose.t, 3)
              << ", \"rotation\": [";
    for (int r = 0; r < 3; ++r) std::cout << (r ? ", " : "") << list(pose.R.row(r), 3);
    std::cout << "], \"jacobian\": [";
    for (int r = 0; r < 6; ++r) std::cout << (r ? ", " : "") << list(J.row(r), static_cast<int>(J.cols()));
    std::cout << "], \"jdot_qdot\": " << list(jdot, 6) << "}\n";
    return;
  }
  std::cout << "frame '" << model.links()[link].name << "' of robot '" << model.name() << "'\n";
  std::cout << "position (m): " << vectorText(pose.t) << "\n";
  std::cout << "rotation (frame to world):\n";
  for (int r = 0; r < 3; ++r) std::cout << "  " << vectorText(pose.R.row(r).transpose()) << "\n";
  std::cout << "jacobian (6 x " << model.nv() << ", rows vx vy vz wx wy wz, world frame):\n";
  for (int r = 0; r < 6; ++r) {
    std::cout << " ";
    for (int c = 0; c < J.cols(); ++c) std::cout << " " << number(J(r, c), "%10.6f");
    std::cout << "\n";
  }
  std::cout << "jdot_qdot (m/s^2, rad/s^2): [";
  for (int i = 0; i < 6; ++i) std::cout << (i ? ", " : "") << number(jdot[i]);
  std::cout << "]\n";
}

}  // namespace

int runRobotCommand(const std::vector<std::string>& args) {
  std::optional<std::string> urdf, frame, q_text, qd_text;
  bool json = false, floating_base = false;
  std::vector<std::string> package_paths;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value\n" + kRobotUsage);
      return args[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << kRobotUsage;
      return kExitOk;
    } else if (arg == "--frame") {
      frame = value();
    } else if (arg == "--q") {
      q_text = value();
    } else if (arg == "--qd") {
      qd_text = value();
    } else if (arg == "--json") {
      json = true;
    } else if (arg == "--floating-base") {
      floating_base = true;
    } else if (arg == "--package-path") {
      package_paths.push_back(existingFolder(arg, value()));
    } else if (!arg.empty() && arg[0] == '-' && arg.size() > 1 && !std::isdigit(static_cast<unsigned char>(arg[1]))) {
      throw UsageError("unknown option '" + arg + "'\n" + kRobotUsage);
    } else if (!urdf) {
      urdf = arg;
    } else {
      throw UsageError("unexpected argument '" + arg + "'; only one URDF is taken\n" + kRobotUsage);
    }
  }
  if (!urdf) throw UsageError(std::string("missing URDF file\n") + kRobotUsage);
  RobotLoadOptions options;
  options.floating_base = floating_base;
  options.package_paths = package_paths;
  const RobotModel model = RobotModel::fromUrdfFile(*urdf, options);
  for (const auto& warning : model.warnings()) std::cerr << warning << "\n";
  if (!frame) {
    if (q_text || qd_text || json) throw UsageError("--q, --qd and --json need --frame F\n" + std::string(kRobotUsage));
    listRobot(model);
    return kExitOk;
  }
  const int link = model.linkIndex(*frame);
  if (!q_text) throw UsageError("--frame needs --q with " + std::to_string(model.nq()) + " values");
  const auto q_values = parseNumberList("--q", *q_text);
  if (static_cast<int>(q_values.size()) != model.nq())
    throw UsageError("--q has " + std::to_string(q_values.size()) + " values, robot '" + model.name() +
                     "' expects nq = " + std::to_string(model.nq()) +
                     (model.hasFloatingJoint() ? " (a floating joint takes x y z qw qx qy qz)" : ""));
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(q_values.data(), model.nq());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  if (qd_text) {
    const auto v_values = parseNumberList("--qd", *qd_text);
    if (static_cast<int>(v_values.size()) != model.nv())
      throw UsageError("--qd has " + std::to_string(v_values.size()) + " values, robot '" + model.name() +
                       "' expects nv = " + std::to_string(model.nv()) +
                       (model.hasFloatingJoint() ? " (a floating joint takes the body twist vx vy vz wx wy wz)" : ""));
    v = Eigen::Map<const Eigen::VectorXd>(v_values.data(), model.nv());
  }
  for (const auto& joint : model.joints()) {
    if (joint.type != JointType::Floating) continue;
    const double norm = q.segment<4>(joint.q_index + 3).norm();
    if (std::abs(norm - 1.0) > 1e-6)
      throw UsageError("--q: the quaternion of floating joint '" + joint.name + "' has norm " + number(norm) +
                       ", expected 1 (order qw qx qy qz)");
  }
  Kinematics kinematics(model);
  kinematics.update(q, v);
  printFrame(model, kinematics, link, json);
  return kExitOk;
}

}  // namespace rmpkit::cli
