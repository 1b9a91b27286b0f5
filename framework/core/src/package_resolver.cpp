#include "package_resolver.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <tinyxml.h>

namespace rmpkit {
namespace {

namespace fs = std::filesystem;

constexpr int kSearchDepth = 3;  // folders below a search folder that may be packages

/// A colon-separated list from the environment, empty entries left out.
std::vector<std::string> environmentList(const char* variable) {
  std::vector<std::string> entries;
  const char* value = std::getenv(variable);
  if (value == nullptr) return entries;
  std::string text = value;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(':', begin), text.size());
    if (end > begin) entries.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return entries;
}

bool isDirectory(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error);
}

bool isFile(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error);
}

/// The <name> of folder/package.xml, or empty.
std::string packageXmlName(const fs::path& folder) {
  const fs::path manifest = folder / "package.xml";
  if (!isFile(manifest)) return "";
  TiXmlDocument document(manifest.string());
  if (!document.LoadFile()) return "";
  const TiXmlElement* package = document.RootElement();
  const TiXmlElement* name = package ? package->FirstChildElement("name") : nullptr;
  const char* text = name ? name->GetText() : nullptr;
  std::string result = text ? text : "";
  result.erase(0, result.find_first_not_of(" \t\r\n"));
  result.erase(result.find_last_not_of(" \t\r\n") + 1);
  return result;
}

bool namesPackage(const fs::path& folder, const std::string& name) {
  return folder.filename() == name || packageXmlName(folder) == name;
}

/// The package folder at or below folder (depth levels, sorted, hidden folders and packages' insides skipped).
std::optional<fs::path> searchFolder(const fs::path& folder, const std::string& name, int depth) {
  if (namesPackage(folder, name)) return folder;
  if (depth == 0 || isFile(folder / "package.xml")) return std::nullopt;
  std::vector<fs::path> children;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error))
    if (isDirectory(it->path()) && it->path().filename().string().rfind('.', 0) != 0) children.push_back(it->path());
  std::sort(children.begin(), children.end());
  for (const auto& child : children)
    if (auto found = searchFolder(child, name, depth - 1)) return found;
  return std::nullopt;
}

std::string joined(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

}  // namespace

PackageResolver::PackageResolver(const RobotLoadOptions& options)
    : explicit_packages_(options.packages),
      package_paths_(options.package_paths),
      ros_package_path_(environmentList("ROS_PACKAGE_PATH")),
      ament_prefix_path_(environmentList("AMENT_PREFIX_PATH")) {}

std::optional<std::string> PackageResolver::findInSearchFolders(const std::string& name) const {
  std::vector<std::string> folders = package_paths_;
  folders.insert(folders.end(), ros_package_path_.begin(), ros_package_path_.end());
  for (const auto& folder : folders)
    if (isDirectory(folder))
      if (auto found = searchFolder(folder, name, kSearchDepth)) return found->lexically_normal().string();
  return std::nullopt;
}

std::optional<std::string> PackageResolver::findInAmentPrefixes(const std::string& name) const {
  for (const auto& prefix : ament_prefix_path_) {
    const fs::path share = fs::path(prefix) / "share";
    if (!isDirectory(share)) continue;
    if (isDirectory(share / name)) return (share / name).lexically_normal().string();
    if (auto found = searchFolder(share, name, 1)) return found->lexically_normal().string();
  }
  return std::nullopt;
}

std::optional<std::string> PackageResolver::findPackage(const std::string& name) {
  if (const auto cached = found_.find(name); cached != found_.end()) return cached->second;
  std::optional<std::string> result;
  if (const auto given = explicit_packages_.find(name); given != explicit_packages_.end()) result = given->second;
  if (!result) result = findInSearchFolders(name);
  if (!result) result = findInAmentPrefixes(name);
  found_[name] = result;
  return result;
}

std::vector<std::string> PackageResolver::searchedFor(const std::string& name) const {
  std::vector<std::string> places;
  places.push_back("robot.packages: " + (explicit_packages_.empty() ? std::string("none given")
                                                                     : "no entry '" + name + "'"));
  places.push_back("--package-path: " + (package_paths_.empty() ? std::string("none given") : joined(package_paths_)));
  places.push_back("ROS_PACKAGE_PATH: " + (ros_package_path_.empty() ? std::string("not set") : joined(ros_package_path_)));
  places.push_back("AMENT_PREFIX_PATH: " +
                   (ament_prefix_path_.empty() ? std::string("not set") : joined(ament_prefix_path_)));
  places.push_back("a package is a folder named '" + name + "' or with <name>" + name + "</name> in its package.xml, "
                   "the search folder itself or up to " + std::to_string(kSearchDepth) +
                   " levels below it; under an AMENT_PREFIX_PATH prefix, PREFIX/share/" + name +
                   " or a folder of PREFIX/share with that package.xml");
  return places;
}

MeshResolution PackageResolver::resolve(const std::string& filename, const std::string& urdf_file) {
  MeshResolution resolution;
  std::string path = filename;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  if (path.rfind("package://", 0) == 0) {
    const std::string rest = path.substr(10);
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    const auto folder = findPackage(name);
    if (!folder) {
      resolution.searched = searchedFor(name);
      resolution.searched.insert(resolution.searched.begin(), "package '" + name + "' was not found");
      return resolution;
    }
    const fs::path file = (fs::path(*folder) / inside).lexically_normal();
    if (isFile(file)) resolution.path = file.string();
    else resolution.searched.push_back("package '" + name + "' is " + *folder + ", which has no file '" + inside + "'");
    return resolution;
  }
  fs::path resolved(path);
  if (resolved.is_relative() && !urdf_file.empty()) resolved = fs::path(urdf_file).parent_path() / resolved;
  resolved = resolved.lexically_normal();
  if (isFile(resolved)) resolution.path = resolved.string();
  else resolution.searched.push_back("no file " + resolved.string());
  return resolution;
}

}  // namespace rmpkit
