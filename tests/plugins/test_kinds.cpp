// Test plugins of every kind: an adapter, an input source, and leaves that turn NaN or throw.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <rmpkit/plugin.hpp>
#include <rmpkit/tree.hpp>

namespace {

/// Sets every mission node's weight to `weight` once t >= after (s).
class SwitchWeights : public rmpkit::Adapter {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.number("weight", "weight of the mission nodes after the switch", "").defaultsTo(0.5).min(0);
    s.number("after", "switch time", "s").defaultsTo(0.0).min(0);
    s.boolean("need_mission", "refuse a tree without mission nodes").defaultsTo(false);
    s.boolean("workspace_throws_int", "createWorkspace() throws an int").defaultsTo(false);
    return s;
  }
  explicit SwitchWeights(const rmpkit::PluginContext& context)
      : weight_(context.params.number("weight")), after_(context.params.number("after")),
        need_mission_(context.params.boolean("need_mission")),
        workspace_throws_int_(context.params.boolean("workspace_throws_int")) {}
  int dim() const override { return rmpkit::kAnyDimension; }
  std::unique_ptr<rmpkit::Workspace> createWorkspace(const rmpkit::RmpTree& tree) const override {
    if (workspace_throws_int_) throw 5;
    bool any = false;
    for (const auto& node : tree.nodes()) any = any || node.initial.mission;
    if (need_mission_ && !any) throw rmpkit::ParameterError("need_mission", "the tree has no mission node");
    return nullptr;
  }
  bool update(const rmpkit::AdapterInput& in, Eigen::Ref<Eigen::VectorXd> weights, rmpkit::Workspace*) const override {
    if (in.t < after_) return true;
    for (std::size_t i = 0; i < in.tree.nodes().size(); ++i)
      if (in.tree.nodes()[i].initial.mission) weights[static_cast<Eigen::Index>(i)] = weight_;
    return true;
  }

 private:
  double weight_, after_;
  bool need_mission_;
  bool workspace_throws_int_;
};

/// u_H = value, always.
class ConstantInput : public rmpkit::InputSource {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.vector("value", -1, "the constant input", "").required();
    return s;
  }
  explicit ConstantInput(const rmpkit::PluginContext& context) : value_(context.params.vector("value")) {}
  int dim() const override { return static_cast<int>(value_.size()); }
  std::unique_ptr<rmpkit::Workspace> createWorkspace(const rmpkit::RmpTree&) const override { return nullptr; }
  bool update(const rmpkit::InputSourceInput&, Eigen::Ref<Eigen::VectorXd> u, rmpkit::Workspace*) const override {
    u = value_;
    return true;
  }

 private:
  Eigen::VectorXd value_;
};

/// Damping on any space that returns NaN from time `after` on.
class NanAfter : public rmpkit::LeafPolicy {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.number("after", "time from which the output is NaN", "s").defaultsTo(0.0).min(0);
    return s;
  }
  explicit NanAfter(const rmpkit::PluginContext& context) : after_(context.params.number("after")) {}
  int dim() const override { return rmpkit::kAnyDimension; }
  bool evaluate(const rmpkit::LeafInput& in, rmpkit::LeafOutput& out, rmpkit::Workspace*) const override {
    out.M.setIdentity();
    out.f = -in.xd;
    if (in.t >= after_) out.f[0] = std::numeric_limits<double>::quiet_NaN();
    return true;
  }

 private:
  double after_;
};

/// Damping on any space whose evaluate() throws from time `after` on: a std::runtime_error, or with
/// `foreign: true` an int (what a plugin's third-party code may throw).
class ThrowAfter : public rmpkit::LeafPolicy {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.number("after", "time from which evaluate() throws", "s").defaultsTo(0.0).min(0);
    s.boolean("foreign", "throw an int rather than a std::exception").defaultsTo(false);
    return s;
  }
  explicit ThrowAfter(const rmpkit::PluginContext& context)
      : after_(context.params.number("after")), foreign_(context.params.boolean("foreign")) {}
  int dim() const override { return rmpkit::kAnyDimension; }
  bool evaluate(const rmpkit::LeafInput& in, rmpkit::LeafOutput& out, rmpkit::Workspace*) const override {
    out.M.setIdentity();
    out.f = -in.xd;
    if (in.t >= after_) {
      if (foreign_) throw 42;
      throw std::runtime_error("test/throw_after: thrown on purpose");
    }
    return true;
  }

 private:
  double after_;
  bool foreign_;
};

/// A leaf whose constructor throws an int: the registry must turn it into an error naming the plugin.
class ForeignThrowInConstructor : public rmpkit::LeafPolicy {
 public:
  static rmpkit::ParamSchema schema() { return {}; }
  explicit ForeignThrowInConstructor(const rmpkit::PluginContext&) { throw 7; }
  int dim() const override { return rmpkit::kAnyDimension; }
  bool evaluate(const rmpkit::LeafInput&, rmpkit::LeafOutput&, rmpkit::Workspace*) const override { return true; }
};

/// Damping whose createWorkspace() throws: a std::runtime_error, or with `foreign: true` an int.
class WorkspaceThrows : public rmpkit::LeafPolicy {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.boolean("foreign", "throw an int rather than a std::exception").defaultsTo(false);
    return s;
  }
  explicit WorkspaceThrows(const rmpkit::PluginContext& context) : foreign_(context.params.boolean("foreign")) {}
  int dim() const override { return rmpkit::kAnyDimension; }
  std::unique_ptr<rmpkit::Workspace> createWorkspace(int) const override {
    if (foreign_) throw 9;
    throw std::runtime_error("test/workspace_throws: thrown on purpose");
  }
  bool evaluate(const rmpkit::LeafInput& in, rmpkit::LeafOutput& out, rmpkit::Workspace*) const override {
    out.M.setIdentity();
    out.f = -in.xd;
    return true;
  }

 private:
  bool foreign_;
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::adapterPlugin<SwitchWeights>("test/switch_weights", "sets mission weights at a time"),
                      rmpkit::inputSourcePlugin<ConstantInput>("test/constant_input", "a constant operator input"),
                      rmpkit::leafPlugin<NanAfter>("test/nan_after", "damping that turns NaN after a time"),
                      rmpkit::leafPlugin<ThrowAfter>("test/throw_after", "damping whose evaluate() throws after a time"),
                      rmpkit::leafPlugin<ForeignThrowInConstructor>("test/constructor_throws_int",
                                                                    "a leaf whose constructor throws an int"),
                      rmpkit::leafPlugin<WorkspaceThrows>("test/workspace_throws",
                                                          "damping whose createWorkspace() throws"))
