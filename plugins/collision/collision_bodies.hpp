// map/collision's scene, built once: the robot's collision bodies as shapes in their link frames (the URDF's
// elements, or robot.collision_bodies' overrides) and the world's obstacles as shapes in their own frames.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <rmpkit/robot_model.hpp>
#include <rmpkit/world.hpp>

#include "geometry.hpp"

namespace rmpkit::collision {

class FclObject;  // fcl_distance.hpp: the FCL geometry of a shape

/// One robot collision body as map/collision uses it.
struct Body {
  std::string name;  ///< "link/element"
  int link = -1;     ///< owning link
  int group = -1;    ///< rigid group: links joined by fixed joints share one
  bool moves = true; ///< false for a body fixed to the world (no joint between it and the root)
  Shape shape;       ///< in the link frame
  std::shared_ptr<const FclObject> fcl;  ///< set when a pair of it goes to FCL
};

/// One world obstacle as map/collision uses it.
struct Obstacle {
  ObstacleConfig config;  ///< pose and motion
  bool moves = false;     ///< its motion is not static (its state is read at every step's time t)
  Shape shape;            ///< in the obstacle frame
  std::shared_ptr<const FclObject> fcl;  ///< set when a pair of it goes to FCL
  double box_slack = 0.0;  ///< a box: bound radius − smallest half size, the most its box test adds to a sphere gap (m)
};

/// How URDF cylinders become shapes (parameter 'cylinders').
enum class CylinderAs {
  Capsule,           ///< same overall length: half length max(l/2 − r, 0) (m), the caps end where the cylinder ends
  EnclosingCapsule,  ///< half length l/2 (m): the caps reach r beyond the cylinder's ends (conservative)
  Cylinder,          ///< kept a cylinder: its pairs go to FCL
};

/// How the robot's mesh bodies collide (parameter 'meshes').
enum class MeshAs {
  Mesh,  ///< by their triangles (FCL's bounding-volume tree); a closed mesh has an inside
  Hull,  ///< by their convex hull (FCL Convex: GJK, EPA): faster, and a signed distance inside
};

/// The mesh shape of a loaded mesh: its convex hull (hull true) or its triangles with closed = isClosedMesh(); throws
/// Error (from convexHull) when a hull is asked of vertices that span no volume.
Shape meshShape(std::shared_ptr<const TriangleMesh> mesh, bool hull);

/// Rigid group of every link (index: link): links joined by fixed joints share one, named by its topmost link.
std::vector<int> rigidGroups(const RobotModel& robot);

/// The robot's bodies for a world (robotBodies(world, robot): overrides applied), named "link/element", each with its
/// link's rigid group and whether a moving joint lies between it and the root, mesh elements as meshes or hulls;
/// throws ParameterError for a mesh element that cannot be resolved or read, or whose hull cannot be made.
std::vector<Body> buildBodies(const RobotModel& robot, const World* world, CylinderAs cylinders,
                              MeshAs meshes = MeshAs::Mesh);

/// The world's obstacles in file order (their meshes as loaded, as hulls where `hull: true`; a box's box_slack for
/// the broad phase), or none without a world; throws ParameterError for a hull that cannot be made.
std::vector<Obstacle> buildObstacles(const World* world);

/// World pose of a shape's frame, T_world,owner · T_owner,shape (m, rotation).
inline Pose shapePose(const Pose& owner, const Shape& shape) { return owner * shape.origin; }

}  // namespace rmpkit::collision
