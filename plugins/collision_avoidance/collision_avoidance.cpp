// rmp/collision_avoidance: the schema, the parameters and the per-coordinate RMP (formulas in README.md).
#include "collision_avoidance.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rmpkit::collision_avoidance {
namespace {
std::string numberText(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}
}  // namespace

void CollisionAvoidance::Settings::declare(ParamFields<Settings>& f) {
  using S = Settings;
  f.choice("form", &S::rmp2, {{"rmpflow", false}, {"rmp2", true}},
           "RMPflow's avoidance RMP, or the Isaac Sim / RMP2 style");
  f.number("x_min", &S::x_min, "distances below this (overlap included) are read as x_min: the push is largest there",
           "m").min(0, true).max(0.1);
  // RMPflow.
  f.number("r", &S::r, "rmpflow: influence radius r; nothing acts beyond it (at most map/collision's influence_radius)",
           "m").min(0, true).max(5.0);
  f.number("alpha", &S::alpha, "rmpflow: gain α of the barrier potential ½ α w(x)²", "m^2/s^2").min(0).max(1e3);
  f.number("eta", &S::eta, "rmpflow: damping gain η", "1/s").min(0).max(1e3);
  f.number("sigma", &S::sigma, "rmpflow: approach-speed scale σ of the velocity gate u(ẋ)", "m/s").min(0, true).max(100);
  f.number("epsilon", &S::epsilon, "rmpflow: metric floor ε of u(ẋ) (acts also when not approaching)", "")
      .min(0).max(10);
  f.number("metric", &S::scale, "rmpflow: scale of the whole RMP (f and M)", "").min(0, true).max(1e6);
  // RMP2 / Isaac style.
  f.number("repulsion_gain", &S::k_r, "rmp2: k_r, repulsion k_r exp(-x / repulsion_length)", "m/s^2").min(0).max(1e6);
  f.number("repulsion_length", &S::l_r, "rmp2: length scale ℓ_r of the repulsion", "m").min(0, true).max(5);
  f.number("damping_gain", &S::k_d, "rmp2: k_d of the damping −k_d γ(ẋ) ẋ / (x/ℓ_d + ε_d)", "1/s").min(0).max(1e6);
  f.number("damping_length", &S::l_d, "rmp2: length scale ℓ_d of the damping", "m").min(0, true).max(5);
  f.number("damping_epsilon", &S::eps_d, "rmp2: ε_d, bounds the damping at contact", "").min(0, true).max(10);
  f.number("damping_gate_speed", &S::v_gate, "rmp2: v_d of the approach gate γ = 1 − exp(−ẋ²/2v_d²) for ẋ < 0, else 0",
           "m/s").min(0, true).max(100);
  f.number("metric_radius", &S::r_m, "rmp2: r_m, the metric is zero beyond it", "m").min(0, true).max(5);
  f.number("metric_scale", &S::mu, "rmp2: μ of the metric μ max(1 − x/r_m, 0)² / (x/ℓ_m + ε_m)", "")
      .min(0, true).max(1e6);
  f.number("metric_length", &S::l_m, "rmp2: length scale ℓ_m of the metric's growth near contact", "m")
      .min(0, true).max(5);
  f.number("metric_epsilon", &S::eps_m, "rmp2: ε_m, bounds the metric at contact", "").min(0, true).max(10);
}

ParamSchema CollisionAvoidance::schema() { return ParamFields<Settings>::schema(); }

CollisionAvoidance::CollisionAvoidance(const PluginContext& context)
    : settings_(ParamFields<Settings>::read(context.params)) {
  const Settings& s = settings_;
  if (!s.rmp2 && s.x_min >= s.r)
    throw ParameterError("x_min", "must be below r; got x_min = " + numberText(s.x_min) + " m, r = " + numberText(s.r) +
                                      " m");
}

AvoidanceTerm CollisionAvoidance::term(double x_in, double xd) const {
  const Settings& s = settings_;
  AvoidanceTerm t;
  const double x = std::max(x_in, s.x_min);
  if (s.rmp2) {
    if (x >= s.r_m) return t;
    const double fade = 1.0 - x / s.r_m;
    t.m = s.mu * fade * fade / (x / s.l_m + s.eps_m);
    const double gate = xd < 0.0 ? 1.0 - std::exp(-xd * xd / (2.0 * s.v_gate * s.v_gate)) : 0.0;
    const double a = s.k_r * std::exp(-x / s.l_r) - s.k_d * gate * xd / (x / s.l_d + s.eps_d);
    t.f = t.m * a;
    return t;
  }
  if (x >= s.r) return t;
  // RMPflow: w(x) = (r − x)/x, w' = −r/x²; at the floor x_min the push keeps its largest value.
  const double w = (s.r - x) / x, dw = -s.r / (x * x);
  const double gauss = std::exp(-xd * xd / (2.0 * s.sigma * s.sigma));
  const double u = s.epsilon + (xd < 0.0 ? 1.0 - gauss : 0.0);
  const double du = xd < 0.0 ? gauss * xd / (s.sigma * s.sigma) : 0.0;
  const double g = w * u;
  t.m = s.scale * (g + 0.5 * xd * w * du);
  t.f = s.scale * (-s.alpha * w * dw - 0.5 * xd * xd * u * dw - s.eta * g * xd);
  return t;
}

bool CollisionAvoidance::evaluate(const LeafInput& in, LeafOutput& out, Workspace*) const {
  for (Eigen::Index i = 0; i < in.x.size(); ++i) {
    const AvoidanceTerm t = term(in.x[i], in.xd[i]);
    out.f[i] = t.f;
    out.M(i, i) = t.m;
  }
  return true;
}

bool CollisionAvoidance::evaluateDiagonal(const LeafInput& in, Eigen::Ref<Eigen::VectorXd> f,
                                          Eigen::Ref<Eigen::VectorXd> m, Workspace*) const {
  for (Eigen::Index i = 0; i < in.x.size(); ++i) {
    const AvoidanceTerm t = term(in.x[i], in.xd[i]);
    f[i] = t.f;
    m[i] = t.m;
  }
  return true;
}

}  // namespace rmpkit::collision_avoidance
