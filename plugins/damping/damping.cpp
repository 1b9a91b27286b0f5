// rmp/damping: a = −η ẋ with metric w I, on any space (joint space or a task space).
//
//   calm:
//     type: rmp/damping
//     params: {eta: 2.0, metric: 0.05}
#include <rmpkit/leaves.hpp>
#include <rmpkit/plugin.hpp>

namespace {

class DampingPlugin : public rmpkit::DampingLeaf {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.number("eta", "damping rate η", "1/s").defaultsTo(1.0).min(0);
    s.number("metric", "metric scale w in M = w I", "").defaultsTo(1.0).min(0, true);
    return s;
  }
  explicit DampingPlugin(const rmpkit::PluginContext& context)
      : DampingLeaf(context.params.number("eta"), context.params.number("metric")) {}
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::leafPlugin<DampingPlugin>("rmp/damping", "damping a = -eta xd with metric w I, any space"))
