// Mesh formats other than STL and OBJ (Collada .dae, PLY, ...) through assimp (internal to world.cpp).
#pragma once

#include <string>

#include "rmpkit/world.hpp"

namespace rmpkit {

/// Whether assimp reads files with this extension (lower case, without the dot).
bool assimpReads(const std::string& extension);

/// Appends the triangles of every mesh of the file's scene to mesh: node transforms applied, in metres (a Collada
/// file's <unit meter="..."> applied) and in the file's own axes (Collada's up_axis ignored, as ROS tools read URDF
/// meshes). Throws MeshError with assimp's message if the file cannot be read or has no triangle.
void readWithAssimp(const std::string& path, TriangleMesh& mesh);

}  // namespace rmpkit
