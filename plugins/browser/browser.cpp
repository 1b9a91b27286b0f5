// input/browser: the operator's input u_H from the page of `rmpkit live CONFIG --serve`: the keys held in the page
// (as input/keyboard has them, arrows too) or a gamepad through the browser's Gamepad API. The page sends a
// direction in [-1, 1] per coordinate of H at a fixed rate; the server checks every message and hands the latest
// good one over through rmpkit::live::browserInputChannel(); update() ramps towards push · direction like a stick,
// allocates nothing and never blocks.
//
//   input:
//     type: input/browser
//     params: {push: 0.8, ramp: 0.25, timeout: 0.3}
#include <algorithm>
#include <cmath>

#include <rmpkit/capabilities.hpp>
#include <rmpkit/input_space.hpp>
#include <rmpkit/live/device_input.hpp>
#include <rmpkit/live/live_frame.hpp>
#include <rmpkit/param_fields.hpp>
#include <rmpkit/plugin.hpp>

namespace rmpkit::plugins::browser {
namespace {

using live::BrowserInputSample;
using live::DeviceState;

/// The parameters, declared once.
struct BrowserSettings {
  double push = 1.0, ramp = 0.25, timeout = 0.3;
  static void declare(ParamFields<BrowserSettings>& f) {
    f.number("push", &BrowserSettings::push, "|u| of a coordinate at a full key press or stick push", "").min(0, true).max(1);
    f.number("ramp", &BrowserSettings::ramp, "time from 0 to a full push and back", "s").min(0).max(10);
    f.number("timeout", &BrowserSettings::timeout,
             "the page's latest message is stale after this long (the page sends 50 a second)", "s").min(0, true).max(60);
  }
};

/// The control thread's state: the latest sample, the ramped u, the device state.
struct BrowserState : Workspace {
  explicit BrowserState(int dim) : u(Eigen::VectorXd::Zero(dim)) {}
  BrowserInputSample sample;
  Eigen::VectorXd u;
  DeviceState state;
  bool started = false;
};

class Browser : public InputSource, public live::DeviceInput, public ChannelReporting {
 public:
  static ParamSchema schema() { return ParamFields<BrowserSettings>::schema(); }

  explicit Browser(const PluginContext& context) : settings_(ParamFields<BrowserSettings>::read(context.params)) {
    if (context.input_space == nullptr)
      throw ParameterError("", "needs the operator's input manifold H (the page drives H's coordinates); add an "
                               "input_space section");
    dim_ = context.input_space->dim();
    if (dim_ > BrowserInputSample::kMaxDim)
      throw ParameterError("", "H has " + std::to_string(dim_) + " coordinates; the page drives at most " +
                                   std::to_string(BrowserInputSample::kMaxDim));
  }

  int dim() const override { return dim_; }
  std::unique_ptr<Workspace> createWorkspace(const RmpTree&) const override {
    return std::make_unique<BrowserState>(dim_);
  }

  bool update(const InputSourceInput& in, Eigen::Ref<Eigen::VectorXd> u, Workspace* workspace) const override {
    auto& s = *static_cast<BrowserState*>(workspace);
    if (!s.started) {
      u.setZero();
      return false;
    }
    live::browserInputChannel().load(s.sample);  // a read that met a write keeps the previous sample
    const double age = static_cast<double>(live::monotonicNanoseconds() - s.sample.stamp_ns) / 1e9;
    const bool usable = s.sample.connected && s.sample.dim == dim_;
    s.state = DeviceState{usable, age > settings_.timeout, false, true, s.sample.hold, s.sample.arm_presses, age};
    const double step = settings_.ramp > 0.0 ? in.dt / settings_.ramp : 2.0;
    for (Eigen::Index i = 0; i < s.u.size(); ++i) {
      const double target = usable ? settings_.push * std::clamp(s.sample.direction[i], -1.0, 1.0) : 0.0;
      s.u[i] += std::clamp(target - s.u[i], -step, step);
    }
    s.state.non_finite = !s.u.allFinite();
    if (!usable || s.state.stale || s.state.non_finite) {
      s.u.setZero();
      u.setZero();
      return false;
    }
    u = s.u;
    return true;
  }

  void start(Workspace* workspace) const override {
    if (!live::browserPageServed().load())
      throw Error("input/browser: error: no page is served; run rmpkit live with --serve [ADDR:]PORT and open the "
                  "address it prints");
    static_cast<BrowserState*>(workspace)->started = true;
  }
  DeviceState deviceState(const Workspace* workspace) const override {
    return static_cast<const BrowserState*>(workspace)->state;
  }
  std::vector<std::string> channelNames(const Workspace*) const override {
    return {"browser/connected", "browser/hold", "browser/arm_presses", "browser/age_s"};
  }
  void channels(const Workspace* workspace, Eigen::Ref<Eigen::VectorXd> values) const override {
    const DeviceState& d = static_cast<const BrowserState*>(workspace)->state;
    values << (d.connected ? 1.0 : 0.0), (d.hold ? 1.0 : 0.0), static_cast<double>(d.arm_presses),
        std::min(d.age_s, 1e6);
  }

 private:
  BrowserSettings settings_;
  int dim_ = 0;
};

}  // namespace
}  // namespace rmpkit::plugins::browser

RMPKIT_PLUGIN_LIBRARY(rmpkit::inputSourcePlugin<rmpkit::plugins::browser::Browser>(
    "input/browser", "u_H from the page of rmpkit live --serve (keys or a gamepad in the browser), ramped like a stick"))
