// rmp/collision_avoidance: one 1-D avoidance RMP per coordinate of its parent, each coordinate read as a signed
// distance (m), with a diagonal metric; in RMPflow's form by default, in the Isaac Sim / RMP2 style as an option.
// It needs no FCL and no robot: it hangs below any map whose coordinates are distances (map/collision's rows, or a
// plugin's own distance map; see README.md).
//
//   avoid:
//     type: rmp/collision_avoidance
//     params: {form: rmpflow, r: 0.2, alpha: 1e-4, eta: 2.0}
#pragma once

#include <rmpkit/param_fields.hpp>
#include <rmpkit/plugin.hpp>

namespace rmpkit::collision_avoidance {

/// One coordinate's RMP in natural form [f, m] at a distance x (m) and rate ẋ (m/s): f = m a, a in m/s².
struct AvoidanceTerm {
  double f = 0.0;  ///< m a (m/s², times the metric)
  double m = 0.0;  ///< metric (≥ 0, dimensionless)
};

/// The leaf: x ∈ ℝⁿ, every x_i a signed distance (m); f_i, M_ii per coordinate, M diagonal (README.md: formulas).
class CollisionAvoidance : public LeafPolicy, public DiagonalMetricLeaf {
 public:
  /// The parameters, each declared once (declare(): the parameter names) with its default as the initialiser.
  struct Settings {
    bool rmp2 = false;    ///< form: rmp2 (Isaac Sim / RMP2 style), or rmpflow
    double x_min = 0.002;  ///< m: distances are read as at least this
    // RMPflow: w = max(r − x, 0)/x, u = ε + (1 − exp(−ẋ²/2σ²)) for ẋ < 0, g = w u.
    double r = 0.2, alpha = 1e-4, eta = 4.0, sigma = 0.3, epsilon = 0.05, scale = 1.0;
    // RMP2 style: a = k_r exp(−x/ℓ_r) − k_d γ(ẋ) ẋ / (x/ℓ_d + ε_d), m = μ max(1 − x/r_m, 0)² / (x/ℓ_m + ε_m).
    double k_r = 800.0, l_r = 0.01, k_d = 50.0, l_d = 0.04, eps_d = 0.01, v_gate = 0.01;
    double r_m = 0.2, mu = 1.0, l_m = 0.02, eps_m = 1e-3;
    /// form, x_min (m), the RMPflow constants and the RMP2-style constants, each bounded, with its unit.
    static void declare(ParamFields<Settings>& f);
  };
  /// The schema of Settings.
  static ParamSchema schema();
  /// Reads the parameters; throws ParameterError if x_min >= r (rmpflow).
  explicit CollisionAvoidance(const PluginContext& context);
  /// kAnyDimension: n = the parent's dimension, one distance (m) per coordinate.
  int dim() const override { return kAnyDimension; }
  /// f_i, M_ii = term(x_i, ẋ_i) for every coordinate i (off the diagonal M stays 0). No allocation, no throw.
  bool evaluate(const LeafInput& in, LeafOutput& out, Workspace* workspace) const override;
  /// f_i, m_i = term(x_i, ẋ_i): the same RMP with M = diag(m), for the tree's O(n) pullback. No allocation, no throw.
  bool evaluateDiagonal(const LeafInput& in, Eigen::Ref<Eigen::VectorXd> f, Eigen::Ref<Eigen::VectorXd> m,
                        Workspace* workspace) const override;
  /// [f, m] of one distance: x in m (read as max(x, x_min)), ẋ in m/s; zero for x ≥ r (rmp2: r_m). No allocation.
  AvoidanceTerm term(double x, double xd) const;

 private:
  Settings settings_;
};

}  // namespace rmpkit::collision_avoidance
