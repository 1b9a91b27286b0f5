// libFuzzer target for the mesh reader: the first byte picks the format ('o' OBJ, anything else STL), the rest is
// the file. Any input either loads or gives a MeshError; anything else is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "rmpkit/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // loadMesh reads a file (its format from the extension): one scratch file per process, rewritten per input.
  static const std::string stem = (std::filesystem::temp_directory_path() / ("rmpkit_mesh_fuzz_" + std::to_string(getpid()))).string();
  const std::string path = stem + (data[0] == 'o' ? ".obj" : ".stl");
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data + 1),
                                                                 static_cast<std::streamsize>(size - 1));
  try {
    rmpkit::loadMesh(path);
  } catch (const rmpkit::MeshError&) {
  }
  return 0;
}
