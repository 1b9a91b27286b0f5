// A plugin that registers an id the in-tree plugins already have.
#include <rmpkit/leaves.hpp>
#include <rmpkit/plugin.hpp>

namespace {
class Copy : public rmpkit::DampingLeaf {
 public:
  static rmpkit::ParamSchema schema() { return {}; }
  explicit Copy(const rmpkit::PluginContext&) : DampingLeaf(1.0, 1.0) {}
};
}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::leafPlugin<Copy>("rmp/damping", "a second rmp/damping"))
