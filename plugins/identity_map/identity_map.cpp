// map/identity: x = y on its parent's space (a vector space: not the root of a floating-base robot).
//
//   same:
//     type: map/identity
#include <rmpkit/plugin.hpp>
#include <rmpkit/task_maps.hpp>

namespace {

int parentDimension(const rmpkit::PluginContext& context) {
  if (context.parent.velocity_dim <= 0) throw rmpkit::ParameterError("", "needs a parent space of positive dimension");
  return context.parent.velocity_dim;
}

/// x = y, J = I, J̇ẏ = 0, of the parent's dimension.
class IdentityPlugin : public rmpkit::IdentityMap {
 public:
  static rmpkit::ParamSchema schema() { return {}; }
  explicit IdentityPlugin(const rmpkit::PluginContext& context) : IdentityMap(parentDimension(context)) {}
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::taskMapPlugin<IdentityPlugin>("map/identity", "x = y on the parent's vector space"))
