// Optional capabilities of plugins, beside the interface of their kind (rmp.hpp, plugin.hpp). A plugin class
// derives from the ones it offers; the tree and its callers find them once, when the tree is built, never per step.
//
//   class MyTarget : public rmpkit::LeafPolicy, public rmpkit::GoalPolicy { ... };   // a leaf with a goal
//   class MyMap : public rmpkit::TaskMap, public rmpkit::MapReporting { ... };       // a map that reports figures
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rmpkit/lie.hpp"
#include "rmpkit/rmp.hpp"

namespace rmpkit {

/// A leaf that drives towards a goal (a target): adapters read the way to its goal, recorders its error.
class GoalPolicy {
 public:
  virtual ~GoalPolicy();
  /// Writes d = x* − x, the way from x to the goal in the leaf's task space (the direction −∇Φ of its potential);
  /// d has the leaf's dimension. Returns false if it cannot. No allocation.
  virtual bool goalDisplacement(const LeafInput& in, Eigen::Ref<Eigen::VectorXd> d) const = 0;
  /// Distance to the goal in the leaf's task space (m, rad or the space's units). No allocation.
  virtual double goalError(const LeafInput& in) const = 0;
  /// Goal error at or below which the goal counts as reached (same units as goalError()).
  virtual double reachTolerance() const = 0;
};

/// A leaf whose metric is diagonal (one policy per coordinate, e.g. avoidance per distance row). The tree then asks it
/// for f and diag(M) alone, checks and pulls back O(n) numbers instead of an n x n matrix, and keeps M(id) equal to
/// diag(m). Both entry points must give the same f and M (the conformance of such a leaf checks it).
class DiagonalMetricLeaf {
 public:
  virtual ~DiagonalMetricLeaf();
  /// Writes f = M a and the metric's diagonal m (both pre-sized to the leaf's dimension and zeroed by the tree);
  /// returns false if it cannot, like LeafPolicy::evaluate(). No allocation, no throw.
  virtual bool evaluateDiagonal(const LeafInput& in, Eigen::Ref<Eigen::VectorXd> f, Eigen::Ref<Eigen::VectorXd> m,
                                Workspace* workspace) const = 0;
};

/// One figure a task map reports after a step, for the run's summary (e.g. the smallest clearance).
struct StepMetric {
  enum class Combine { Min, Max, Mean };  ///< how a run combines the steps' values
  const char* key = nullptr;              ///< summary key, e.g. "min_clearance_m"; a string literal
  double value = 0.0;                     ///< this step's value, in the unit the key names
  Combine combine = Combine::Min;
  const char* label_key = nullptr;        ///< optional key for two names kept with the extreme value ("closest_pair")
  const std::string* label[2] = {nullptr, nullptr};  ///< those names (owned by the map; stable while it lives)
  /// The figure is a distance between two world points (the closest pair's): log.csv gets their columns.
  bool has_witness = false;
  /// This step's two points (world, m; owned by the map's workspace), or null where the step has none.
  const Eigen::Vector3d* witness[2] = {nullptr, nullptr};
};

/// What a task map can say about itself for reports: figures per step, description lines, coordinate names.
class MapReporting {
 public:
  virtual ~MapReporting();
  /// Figures of the last evaluate() for the run's summary, written into out[0 .. capacity); returns how many.
  /// No allocation.
  virtual int stepMetrics(const Workspace* /*workspace*/, StepMetric* /*out*/, int /*capacity*/) const { return 0; }
  /// Extra lines for `rmpkit describe` (e.g. which collision pairs are checked); empty by default.
  virtual std::vector<std::string> describe() const { return {}; }
  /// Names of X's coordinates, one per dimension (a surface chart: {"arc", "height"}), for summaries and plots;
  /// empty if the map does not name them.
  virtual std::vector<std::string> coordinateNames() const { return {}; }
};

/// What a task map can draw of itself in the world, for viewers (`rmpkit view`, the live page): where a point of its
/// task space lies, and the surface its coordinates chart. Set-up only: may allocate.
class WorldDrawing {
 public:
  virtual ~WorldDrawing();
  /// The world frame at task-space point x (m): a surface chart gives the surface point at x with the surface's local
  /// frame (x along the first tangential coordinate, z out of the surface). False where x has no place in the world.
  virtual bool worldFrameAt(const Eigen::VectorXd& x, Pose& frame) const = 0;
  /// Polylines of world points (m) drawing the surface over the region around the given task-space points (with a
  /// margin), e.g. the grid lines of a chart around its targets' goals; empty if the map draws no surface.
  virtual std::vector<std::vector<Eigen::Vector3d>> surfaceLines(const std::vector<Eigen::VectorXd>& around) const = 0;
};

/// Figures an adapter or an input source reports every step (log.csv columns, the viewer, the bindings): the
/// likelihoods P of task adaptation, the operator's current task.
class ChannelReporting {
 public:
  virtual ~ChannelReporting();
  /// Names of the figures (e.g. "P/tree/chart/t1"); fixed once the workspace is made.
  virtual std::vector<std::string> channelNames(const Workspace* workspace) const = 0;
  /// This step's figures in channelNames() order into values (pre-sized). No allocation.
  virtual void channels(const Workspace* workspace, Eigen::Ref<Eigen::VectorXd> values) const = 0;
};

}  // namespace rmpkit
