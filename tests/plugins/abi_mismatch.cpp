// A plugin built for another ABI version (RMPKIT_PLUGIN_ABI_VERSION_VALUE=999 from CMake).
#include <rmpkit/leaves.hpp>
#include <rmpkit/plugin.hpp>

namespace {
class Old : public rmpkit::DampingLeaf {
 public:
  static rmpkit::ParamSchema schema() { return {}; }
  explicit Old(const rmpkit::PluginContext&) : DampingLeaf(1.0, 1.0) {}
};
}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::leafPlugin<Old>("test/old_abi", "built for ABI 999"))
