// package://NAME/PATH and relative mesh references of a URDF, resolved to files (internal to robot_model.cpp).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rmpkit/robot_model.hpp"

namespace rmpkit {

/// Where a mesh reference leads: the file, or nothing and every place that was looked at.
struct MeshResolution {
  std::string path;                   ///< the existing file, empty if not found
  std::vector<std::string> searched;  ///< the places looked at when not found, one per entry
};

/// Finds ROS packages by name: first the explicit folders (a configuration's packages: map), then every folder of
/// package_paths, ROS_PACKAGE_PATH and AMENT_PREFIX_PATH in order. Under a search folder a package is a folder
/// (the search folder itself, or one up to three levels below it) whose name is the package's name or whose
/// package.xml has it as <name>; under an AMENT_PREFIX_PATH prefix, also PREFIX/share/NAME.
class PackageResolver {
 public:
  /// Reads ROS_PACKAGE_PATH and AMENT_PREFIX_PATH from the environment now.
  explicit PackageResolver(const RobotLoadOptions& options);

  /// The file a URDF mesh filename names: package://NAME/PATH, file://PATH, or a path (relative to urdf_file).
  MeshResolution resolve(const std::string& filename, const std::string& urdf_file);

 private:
  /// A package's folder, or nullopt; searched once per name.
  std::optional<std::string> findPackage(const std::string& name);
  /// The package in --package-path or ROS_PACKAGE_PATH folders, or nullopt.
  std::optional<std::string> findInSearchFolders(const std::string& name) const;
  /// The package under an AMENT_PREFIX_PATH prefix's share/, or nullopt.
  std::optional<std::string> findInAmentPrefixes(const std::string& name) const;
  /// The places a package is looked for, as a message lists them.
  std::vector<std::string> searchedFor(const std::string& name) const;

  std::map<std::string, std::string> explicit_packages_;
  std::vector<std::string> package_paths_;
  std::vector<std::string> ros_package_path_;
  std::vector<std::string> ament_prefix_path_;
  std::map<std::string, std::optional<std::string>> found_;
};

}  // namespace rmpkit
