// The world around the robot as configured: obstacles (shape, pose, prescribed motion), the robot's collision
// bodies (the URDF's, with per-link overrides), and triangle meshes read from STL and OBJ files.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rmpkit/errors.hpp"
#include "rmpkit/lie.hpp"
#include "rmpkit/parameters.hpp"
#include "rmpkit/robot_model.hpp"

namespace rmpkit {

/// A triangle mesh in its own frame (m), scale applied, zero-area triangles removed.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;      ///< m, in the mesh frame
  std::vector<std::array<int, 3>> triangles;  ///< vertex indices, every triangle of non-zero area
  int dropped_degenerate = 0;                 ///< zero-area triangles left out when loading
};

/// A mesh file that cannot be read; what() is "line N: what is wrong" (or just what is wrong), without the file name.
class MeshError : public Error {
 public:
  using Error::Error;
};

/// Reads an STL (ASCII or binary) or OBJ file with rmpkit's own loader (errors by line), any other format assimp
/// reads (Collada .dae: in metres, its own axes) through assimp; scaled per axis, dropping triangles of area below
/// 1e-12 · (largest extent)²; throws MeshError for an unknown extension, a malformed file or no triangle left.
TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// A prescribed translation of an obstacle; its orientation stays as configured.
struct ObstacleMotion {
  enum class Type { Static, Linear, Circular };  ///< none, back and forth along A, around a circle
  Type type = Type::Static;
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  ///< Linear: p(t) = p₀ + A sin(2π t / T + φ), A in m
  double radius = 0.0;                                  ///< Circular: p(t) = p₀ + R (cos θ e₁ + sin θ e₂) (m)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();      ///< Circular: unit normal of the circle, θ = 2π t / T + φ
  double period = 1.0;                                  ///< T (s)
  double phase = 0.0;                                   ///< φ (rad)
};

/// A world obstacle as configured (used by collision avoidance).
struct ObstacleConfig {
  std::string name;     ///< unique in the world
  std::string type;     ///< sphere, box, cylinder, capsule, plane, mesh
  Pose pose;            ///< obstacle frame in the world at t = 0 without motion (the motion's centre)
  Parameters params;    ///< validated shape parameters (radius, size, length, file, ...)
  ObstacleMotion motion;  ///< static unless the configuration gives a motion
  std::shared_ptr<const TriangleMesh> mesh;  ///< type mesh: the loaded file
};

/// Where an obstacle is at a time: its frame, and the velocity and acceleration shared by all its points.
struct ObstacleState {
  Pose pose;                                               ///< obstacle frame in the world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< m/s²
};

/// The obstacle's frame, velocity and acceleration at time t (s) under its motion. No allocation.
ObstacleState obstacleStateAt(const ObstacleConfig& obstacle, double t);

/// The collision geometry of an experiment: the obstacles, and the robot's bodies (the URDF's, where a link
/// has an override in the configuration replaced by the override's primitives).
struct World {
  std::vector<ObstacleConfig> obstacles;    ///< in file order
  std::vector<CollisionBody> robot_bodies;  ///< the robot's bodies with overrides applied (if has_robot_bodies)
  bool has_robot_bodies = false;  ///< false: use the robot model's own collision bodies
};

/// The robot's collision bodies for a world: world.robot_bodies if it has them, else the model's.
const std::vector<CollisionBody>& robotBodies(const World* world, const RobotModel& robot);

}  // namespace rmpkit
