// Robot model read from URDF: an immutable kinematic tree of links and joints.
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rmpkit/errors.hpp"
#include "rmpkit/lie.hpp"

namespace rmpkit {

/// Joint kinds; the number of configuration (nq) and velocity (nv) coordinates is given per kind.
enum class JointType {
  Fixed,       ///< nq = nv = 0
  Revolute,    ///< nq = nv = 1, angle (rad), bounded
  Continuous,  ///< nq = nv = 1, angle (rad), unbounded
  Prismatic,   ///< nq = nv = 1, displacement (m), bounded
  Floating     ///< nq = 7 (x y z qw qx qy qz), nv = 6 (body twist v, w)
};

/// Lower-case URDF name of a joint type ("revolute", ...).
const char* jointTypeName(JointType type);

/// Joint limits; unbounded joints have infinite position limits.
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();  ///< rad or m
  double upper = std::numeric_limits<double>::infinity();   ///< rad or m
  double velocity = std::numeric_limits<double>::infinity();  ///< rad/s or m/s
  double effort = std::numeric_limits<double>::infinity();    ///< N m or N
};

/// One joint: child frame = parent frame * origin * motion(q).
struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;                           ///< index into RobotModel::links()
  int child_link = -1;                            ///< index into RobotModel::links()
  Pose origin;                                    ///< parent link frame to joint frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis in the joint frame
  JointLimits limits;       ///< in effect: a mimic joint's master has its box narrowed to what the mimic allows
  JointLimits urdf_limits;  ///< as the URDF gives them
  int q_index = -1;  ///< first configuration coordinate, -1 for fixed joints; a mimic joint: its master's
  int v_index = -1;  ///< first velocity coordinate, -1 for fixed joints; a mimic joint: its master's
  int nq = 0;        ///< number of configuration coordinates (0 for a mimic joint: it has none of its own)
  int nv = 0;        ///< number of velocity coordinates (0 for a mimic joint)
  int mimic_of = -1;              ///< a mimic joint: index of the joint it follows, q = multiplier q_master + offset
  double mimic_multiplier = 1.0;  ///< dimensionless (rad/rad, m/m, or m/rad and rad/m across kinds)
  double mimic_offset = 0.0;      ///< rad or m
  /// Whether this joint follows another (URDF <mimic>).
  bool isMimic() const { return mimic_of >= 0; }
  /// dq_this/dq_coordinate: the mimic multiplier, or 1 for a joint with its own coordinate.
  double rateScale() const { return mimic_of >= 0 ? mimic_multiplier : 1.0; }
};

/// A collision element of a link, as given in the URDF (Capsule only from a configuration's per-link override).
struct CollisionBody {
  enum class Shape { Sphere, Box, Cylinder, Mesh, Capsule };
  std::string name;       ///< the URDF's name attribute, or "<link>/collision_<k>"
  int link = -1;          ///< owning link index
  Shape shape = Shape::Sphere;
  Pose origin;            ///< element frame in the link frame
  double radius = 0.0;    ///< sphere, cylinder and capsule radius (m)
  double length = 0.0;    ///< cylinder or capsule length along its z axis (m; a capsule's without its caps)
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();   ///< full box side lengths (m)
  std::string mesh_filename;                             ///< mesh reference as written in the URDF
  std::string mesh_path;                                 ///< resolved file path, empty if unresolved
  std::string mesh_location;  ///< "file:line:col" of the URDF's <mesh> element (meshes only; empty if unknown)
  std::vector<std::string> mesh_searched;  ///< where an unresolved mesh was looked for, one place per entry
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< per-axis mesh scale
};

/// Lower-case name of a collision shape ("sphere", ...).
const char* collisionShapeName(CollisionBody::Shape shape);

/// One link (a frame of the robot).
struct Link {
  std::string name;
  int parent_joint = -1;             ///< -1 for the root link
  std::vector<int> child_joints;
  std::vector<int> support_joints;   ///< moving joints (with coordinates, or mimic) from the root to this link, in order
};

/// Options for loading a URDF.
struct RobotLoadOptions {
  /// Adds a floating joint between a static world and the URDF's root link.
  bool floating_base = false;
  /// Pose of the root link in the world (fixed-base robots), or of the floating joint's reference frame.
  Pose root_pose;
  /// package://NAME → folder of package NAME, searched first (a configuration's robot.packages).
  std::map<std::string, std::string> packages;
  /// Folders holding packages (--package-path), searched after packages, before ROS_PACKAGE_PATH and
  /// AMENT_PREFIX_PATH.
  std::vector<std::string> package_paths;
};

/// Immutable robot model: links, joints in depth-first order, configuration layout and collision bodies.
class RobotModel {
 public:
  /// Reads a URDF file; throws RobotModelError naming the file, with every problem found and urdfdom's own text
  /// (a .xacro file: that it has to be expanded first).
  static RobotModel fromUrdfFile(const std::string& path, const RobotLoadOptions& options = {});
  /// Reads URDF text; source_name stands in for the file name in messages.
  static RobotModel fromUrdfString(const std::string& xml, const std::string& source_name,
                                   const RobotLoadOptions& options = {});

  const std::string& name() const { return name_; }              ///< the URDF robot name
  const std::string& sourceFile() const { return source_file_; }  ///< file the model was read from
  int nq() const { return nq_; }   ///< configuration size
  int nv() const { return nv_; }   ///< velocity (tangent) size: the RMP tree's root dimension
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }  ///< parents before children
  const std::vector<CollisionBody>& collisionBodies() const { return collision_bodies_; }
  /// Every <visual> <mesh> filename as written → the file it resolves to (package://, file://, relative to the
  /// URDF; the same search as collision meshes), empty where none was found. For viewers; the controller never reads it.
  const std::map<std::string, std::string>& visualMeshFiles() const { return visual_mesh_files_; }
  const Pose& rootPose() const { return root_pose_; }
  bool hasFloatingJoint() const { return has_floating_; }
  /// What loading noticed and accepted, one "file:line:col: warning: ..." per entry (e.g. a <limit> without bounds).
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Index of a link by name, or nullopt.
  std::optional<int> findLink(const std::string& name) const;
  /// Index of a joint by name, or nullopt.
  std::optional<int> findJoint(const std::string& name) const;
  /// Index of a link; throws RobotModelError naming the file and the nearest link names.
  int linkIndex(const std::string& name) const;
  /// Index of a joint; throws RobotModelError naming the file and the nearest joint names.
  int jointIndex(const std::string& name) const;

  /// Names of the configuration coordinates ("joint", or "joint/x" ... "joint/qz" for a floating joint).
  std::vector<std::string> configurationNames() const;
  /// Names of the velocity coordinates ("joint", or "joint/vx" ... "joint/wz").
  std::vector<std::string> velocityNames() const;

  /// Zero joint values and identity floating poses.
  Eigen::VectorXd neutralConfiguration() const;
  /// Per velocity coordinate: lower and upper position limits (infinite where unbounded or floating).
  Eigen::VectorXd lowerLimits() const;
  Eigen::VectorXd upperLimits() const;
  /// Per velocity coordinate: the URDF velocity limit (rad/s or m/s; infinite if not given).
  Eigen::VectorXd velocityLimits() const;

  /// q_out = q (+) v dt: joints add, floating joints compose T <- T exp(xi dt) and renormalise.
  void integrate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                 double dt, Eigen::Ref<Eigen::VectorXd> q_out) const;

  /// Throws RobotModelError unless q has size nq and v size nv and both are finite.
  void checkState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) const;

 private:
  RobotModel() = default;
  friend class UrdfBuilder;

  std::string name_;
  std::string source_file_;
  int nq_ = 0;
  int nv_ = 0;
  bool has_floating_ = false;
  Pose root_pose_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<CollisionBody> collision_bodies_;
  std::map<std::string, std::string> visual_mesh_files_;
  std::vector<std::string> warnings_;
};

}  // namespace rmpkit
