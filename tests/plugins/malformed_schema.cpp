// A library whose plugin declares a parameter twice: its schema() throws when the registry builds it, and the
// registry refuses the library, naming the file and the plugin, while every other library still loads.
#include <rmpkit/leaves.hpp>
#include <rmpkit/plugin.hpp>

namespace {

/// Damping whose schema names 'eta' twice.
class TwiceDeclared : public rmpkit::DampingLeaf {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.number("eta", "damping gain", "1/s").defaultsTo(1.0);
    s.number("eta", "damping gain, again", "1/s").defaultsTo(2.0);
    return s;
  }
  explicit TwiceDeclared(const rmpkit::PluginContext&) : DampingLeaf(1.0, 1.0) {}
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::leafPlugin<TwiceDeclared>("rmp/twice_declared", "a leaf whose schema is malformed"))
