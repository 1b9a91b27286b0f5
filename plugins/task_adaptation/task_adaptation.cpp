// adapter/task_adaptation: the operator pushes a joystick in the input manifold H; the adapter infers which
// mission policy they mean and raises its weight (Allenspach et al., RSS 2024; docs/task_adaptation.md).
//
//   input_space: {nodes: [/tree/chart, /tree/heading], scale: [0.2, 0.2, 0.5, 0.5, 0.5]}
//   adapter:
//     type: adapter/task_adaptation
//     params: {sigma: 1.0, group_sigma: [rotation=0.3], p_min: 0.05, sharpening: softmax, temperature: 0.02}
//
// Per step, for every mission leaf i (tree attribute `mission: true`, a leaf with a goal) with task space X_i
// (the defaults are the set the inspection study validated; plugins/task_adaptation/README.md):
//   −∇Φ_des = ḣ_R + K u_H (Eq. 7), read in X_i through B_i = ∂x_i/∂h = J_i J_H⁺: v_i = B_i(w_L ḣ_R + K u_H), with
//   w_L = 1, or with `settling` 1 − exp(−½ d_Lᵀ(M_L/λ_max)d_L / r²) of the group's leader L; d_i = x*_i − x_i (the
//   policy's −∇Φ_i direction), as the operator saw it `operator_delay` ago;
//   Eq. 9's metric-weighted cosine (literal, or along a horizon T), weighted by the evidence of the motion's speed
//   (see likelihood.hpp); P_cond = ½(1 + cos) (Eq. 10);
//   P_prior = p_min + (1 − p_min) exp(−½ d_iᵀ(M_i/λ_max)d_i / σ²) (× the importance factor); P_i = P_cond P_prior (Eq. 8).
// Conflict groups: leaves whose X_i depend on a common coordinate of H (the column supports of B_i overlap),
// found at the first step, or named by the node attribute `group`. Per group a recursive belief over the tasks
// (Bayes over time with a hazard towards the prior), or the shares P̃_i = P_i/ΣP; the leader is the policy with the
// largest share (a rival takes over only when its share exceeds the leader's by `hysteresis`); target weights α̂
// from the sharpening of the shares; α ← α + γΔt(α̂ − α), clamped to [α_min, 1]. Position and rotation groups
// adapt independently.
#include "task_adaptation.hpp"

#include "way_history.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>


namespace rmpkit::plugins {

namespace {

struct State : Workspace {
  std::unique_ptr<InputSpaceKinematics> kinematics;
  std::vector<NodeId> leaves;
  std::vector<std::string> paths, group_names;  // group_names: per leaf, explicit or empty
  std::vector<LikelihoodParams> params;         // per leaf: its group's σ
  std::vector<int> group;                       // per leaf
  std::vector<int> leader;                      // per group, a leaf index
  int group_count = 0;
  bool grouped = false, initialised = false;
  std::vector<double> alpha, likelihood, conditional, prior, share;
  Eigen::VectorXd operator_part;                // K u_H
  std::vector<double> away, lambda_max;         // per leaf: w (0 at the optimum; leaders only) and λ_max(M)
  std::vector<char> valid;                      // per leaf: evaluated this step
  std::vector<int> members, group_begin;        // leaf indices by group (tree order within), and where each group starts
  std::vector<int> group_next;                  // scratch of formGroups()
  std::vector<Eigen::VectorXd> way, velocity;   // d_i, v_i per leaf
  std::vector<Eigen::VectorXd> desired_root_velocity;  // per group: J_H⁺ (w ḣ_R + K u_H), nv
  Eigen::VectorXd h_scratch;                    // d_H: the right-hand side of a solve with J_H J_Hᵀ
  Eigen::VectorXd robot_push, robot_motion;     // nv: J_H⁺ K u_H and J_H⁺ ḣ_R
  std::vector<Eigen::MatrixXd> metric_copy, eigenvectors;  // per leaf: scratch of largestEigenvalue() above 3 × 3
  std::vector<Eigen::VectorXd> eigenvalues;
  std::vector<std::uint64_t> support;           // per leaf: the H coordinates its space depends on
  std::vector<WayHistory> seen;                 // per leaf: its way over the last operator_delay s (if any)
  std::vector<double> log_evidence;             // per leaf, shares mode: ln P̄, ln P integrated over evidence_time
  std::vector<double> integrated;               // per leaf: P̄ = exp(ln P̄), what the shares compare
  std::vector<double> slow_speed;               // per leaf: its group's v₀
};

// y = A x for a column-major A of R rows, into register accumulators: for the 1–3-row root Jacobians of the mission
// leaves, Eigen's general matrix-vector kernel, or updates of y through memory, cost several times the
// multiplications themselves.
template <int R>
void multiplyInto(const double* a, Eigen::Index cols, const double* x, double* y) {
  double sum[R] = {};
  for (Eigen::Index j = 0; j < cols; ++j, a += R)
    for (int i = 0; i < R; ++i) sum[i] += a[i] * x[j];
  for (int i = 0; i < R; ++i) y[i] = sum[i];
}

void multiply(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  switch (A.rows()) {
    case 1: return multiplyInto<1>(A.data(), A.cols(), x.data(), y.data());
    case 2: return multiplyInto<2>(A.data(), A.cols(), x.data(), y.data());
    case 3: return multiplyInto<3>(A.data(), A.cols(), x.data(), y.data());
    default: y.noalias() = A * x;  // into y's own storage: no allocation
  }
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)];
  return i;
}

// Forms the conflict groups once B is known; allocation-free (every vector was sized in createWorkspace()).
void formGroups(State& s) {
  const std::size_t n = s.leaves.size();
  std::vector<int>& root = s.leader;  // reused as union-find parents, then as leaders
  for (std::size_t i = 0; i < n; ++i) root[i] = static_cast<int>(i);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool named = !s.group_names[i].empty() || !s.group_names[j].empty();
      const bool together = named ? s.group_names[i] == s.group_names[j] : (s.support[i] & s.support[j]) != 0;
      if (together) {
        const int a = findRoot(root, static_cast<int>(i)), b = findRoot(root, static_cast<int>(j));
        if (a != b) root[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      }
    }
  // Number the groups by their first member in tree order.
  s.group_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int r = findRoot(root, static_cast<int>(i));
    if (r == static_cast<int>(i)) s.group[i] = s.group_count++;
    else s.group[i] = s.group[static_cast<std::size_t>(r)];
  }
  for (std::size_t g = 0; g < n; ++g) s.leader[g] = -1;
  // Members by group, in tree order within each group (a counting sort).
  for (std::size_t g = 0; g <= n; ++g) s.group_begin[g] = 0;
  for (std::size_t i = 0; i < n; ++i) ++s.group_begin[static_cast<std::size_t>(s.group[i]) + 1];
  for (std::size_t g = 0; g < n; ++g) s.group_begin[g + 1] += s.group_begin[g];
  std::vector<int>& next = s.group_next;  // per group: where its next member goes
  for (std::size_t g = 0; g < n; ++g) next[g] = s.group_begin[g];
  for (std::size_t i = 0; i < n; ++i) s.members[static_cast<std::size_t>(next[static_cast<std::size_t>(s.group[i])]++)] = static_cast<int>(i);
  s.grouped = true;
}

// The way d_i to member i's goal and its metric's λ_max; false (and not valid) if it is left out this step.
bool evaluateMember(State& s, const AdapterInput& in, std::size_t i) {
  const NodeId leaf = s.leaves[i];
  s.valid[i] = 0;
  if (in.data.status(leaf) != NodeStatus::Active) return false;  // left out this step: keep its last likelihood
  const TreeNode& node = in.tree.nodes()[static_cast<std::size_t>(leaf)];
  const LeafInput leaf_in{in.data.x(node.parent), in.data.xd(node.parent), in.t, in.data.kinematics()};
  if (!node.goal->goalDisplacement(leaf_in, s.way[i]) || !s.way[i].allFinite()) return false;
  s.lambda_max[i] = largestEigenvalue(in.data.M(leaf), s.metric_copy[i], s.eigenvectors[i], s.eigenvalues[i]);
  if (!std::isfinite(s.lambda_max[i])) return false;
  s.valid[i] = 1;
  return true;
}

}  // namespace

void TaskAdaptationParams::declare(ParamFields<TaskAdaptationParams>& f) {
  using P = TaskAdaptationParams;
  f.number("sigma", &P::sigma, "width σ of the prior's region of attraction around each task's optimum; to leave a "
           "reached task the next one's prior must exceed 1/2, so σ should reach the neighbouring tasks",
           "task units (m or rad)").min(0, true);
  f.list("group_sigma", &P::group_sigma, "σ for named groups (the node attribute 'group'), as name=value, e.g. "
         "rotation=0.3; other groups use sigma");
  f.number("p_min", &P::p_min, "floor of the prior, so that a distant task can still be chosen", "").min(0, true).max(1);
  f.number("importance", &P::importance, "κ of the prior's second part, each policy's importance against the others "
           "of its group: P_prior × (λ_max(M_i) / max_group λ_max)^κ; 0: off (every policy alike)", "").min(0).max(10);
  f.choice("cosine", &P::cosine, {{"horizon", CosineForm::Horizon}, {"literal", CosineForm::Literal}},
           "Eq. 9's cosine: literal (the paper's, ½ where a norm is zero), or along the horizon (−1 at the optimum)");
  f.number("horizon", &P::horizon, "T: the desired velocity is followed this long to judge whether it leads to a goal "
           "(cosine: horizon)", "s").min(0, true);
  f.choice("evidence", &P::evidence, {{"speed", EvidenceForm::Speed}, {"metric", EvidenceForm::Metric},
                                      {"none", EvidenceForm::None}},
           "how much a desired motion says: speed ‖v‖²/(‖v‖² + v₀²), metric (the same with ‖v‖ in the policy's "
           "metric shaped by its λ_max), or none (the paper's: any nonzero motion fully)");
  f.number("slow_speed", &P::slow_speed, "v₀: desired motions much slower than this carry little evidence",
           "task units/s").min(0, true);
  f.list("group_slow_speed", &P::group_slow_speed, "v₀ for named groups as name=value (e.g. rotation=0.1, in rad/s); "
         "other groups use slow_speed");
  f.boolean("settling", &P::settling, "near the group leader's optimum (within goal_radius) the robot's own motion is "
            "settling, not a wish: ḣ_R counts with w_L");
  f.number("goal_radius", &P::goal_radius, "r: within about r of the leader's optimum, the robot's own motion is "
           "settling, not a wish", "task units (m or rad)").min(0, true);
  f.boolean("recursive", &P::recursive, "the shares are a recursive belief over the group's tasks (Bayes' rule over "
            "time): b ← normalise(((1 − hΔt) b + hΔt π) P_cond^(Δt/τ_e)), π ∝ P_prior; off: the shares of P = P_cond "
            "P_prior (Eq. 8) alone");
  f.number("evidence_time", &P::evidence_time, "τ_e: how long evidence takes to count; shares: ln P is a leaky mean "
           "over τ_e (0: each step alone); recursive: each step's P_cond counts as Δt/τ_e of an observation", "s")
      .min(0).max(10);
  f.number("hazard", &P::hazard, "h, recursive: the rate at which the operator's intent may change; the belief mixes "
           "towards the prior at this rate, so that it never locks", "1/s").min(0).max(100);
  f.number("operator_delay", &P::operator_delay, "τ_h: the operator's push is judged against each policy's way to "
           "its goal as it was this long ago, what the operator saw when it pushed; 0: now", "s").min(0).max(2);
  f.choice("sharpening", &P::sharpening, {{"softmax", Sharpening::Softmax}, {"power", Sharpening::Power},
                                          {"winner", Sharpening::Winner}},
           "how target weights are drawn from the likelihoods");
  f.number("temperature", &P::temperature, "softmax: α̂ = exp(−(P̃_leader + h − P̃)/τ) on the group's shares P̃ = P/ΣP",
           "").min(0, true);
  f.number("exponent", &P::exponent, "power: α̂ = (P̃/(P̃_leader + h))^n", "").min(0, true);
  f.number("rate", &P::rate, "γ of the first-order filter α ← α + γΔt(α̂ − α)", "1/s").min(0, true);
  f.number("alpha_min", &P::alpha_min, "lowest weight a mission policy keeps", "").min(0).max(1);
  f.number("hysteresis", &P::hysteresis, "how much a rival's share P̃ must exceed the leader's to take over", "").min(0).max(1);
  f.number("epsilon", &P::epsilon, "metric norms below this count as zero (the guard of the cosine)", "task units")
      .min(0, true);
}

namespace {

/// "name=value" entries of a list parameter (value > 0); throws ParameterError at the entry that is not one.
std::vector<std::pair<std::string, double>> namedValues(const std::vector<std::string>& entries,
                                                        const std::string& parameter) {
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const std::string& entry = entries[k];
    const std::size_t equals = entry.find('=');
    double value = 0.0;
    bool ok = equals != std::string::npos && equals > 0;
    if (ok) {
      char* end = nullptr;
      value = std::strtod(entry.c_str() + equals + 1, &end);
      ok = end != entry.c_str() + equals + 1 && *end == '\0' && std::isfinite(value) && value > 0.0;
    }
    if (!ok)
      throw ParameterError(parameter, "entry '" + entry + "' is not name=value with a value > 0; expected e.g. "
                           "rotation=0.3", "", static_cast<int>(k));
    const std::string name = entry.substr(0, equals);
    for (std::size_t j = 0; j < out.size(); ++j)
      if (out[j].first == name)
        throw ParameterError(parameter, "entry '" + entry + "' names group '" + name + "' again (entry " +
                             std::to_string(j) + "); give each group once", "", static_cast<int>(k));
    out.emplace_back(name, value);
  }
  return out;
}

/// Throws ParameterError at the first entry of a group parameter that names a group no mission leaf has (a
/// misspelt group would otherwise change nothing).
void requireKnownGroups(const std::vector<std::pair<std::string, double>>& entries, const std::string& parameter,
                        const std::vector<std::string>& leaf_groups) {
  std::vector<std::string> groups;
  for (const auto& group : leaf_groups)
    if (!group.empty() && std::find(groups.begin(), groups.end(), group) == groups.end()) groups.push_back(group);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const std::string& name = entries[k].first;
    if (std::find(groups.begin(), groups.end(), name) != groups.end()) continue;
    const auto near = nearestNames(name, groups);
    throw ParameterError(parameter, "names group '" + name + "', which no mission leaf has",
                         near.empty() ? (groups.empty() ? "no mission leaf has a group ('group:' on a tree node)"
                                                        : "expected one of the mission leaves' groups: " + quotedList(groups))
                                      : "did you mean " + quotedList(near) + "?",
                         static_cast<int>(k));
  }
}

}  // namespace

TaskAdaptation::TaskAdaptation(const PluginContext& context)
    : p_(ParamFields<TaskAdaptationParams>::read(context.params)) {
  if (context.input_space == nullptr)
    throw ParameterError("", "needs the operator's input manifold H; add an input_space section "
                             "(nodes: [...], scale: [...])");
  space_ = *context.input_space;
  if (space_.dim() > 64) throw ParameterError("", "H has " + std::to_string(space_.dim()) + " coordinates, at most 64");
  group_sigma_ = namedValues(p_.group_sigma, "group_sigma");
  group_slow_ = namedValues(p_.group_slow_speed, "group_slow_speed");
  likelihood_.sigma = p_.sigma;
  likelihood_.p_min = p_.p_min;
  likelihood_.cosine = p_.cosine;
  likelihood_.horizon = p_.horizon;
  likelihood_.evidence = p_.evidence;
  likelihood_.slow_speed = p_.slow_speed;
  likelihood_.epsilon = p_.epsilon;
}

std::unique_ptr<Workspace> TaskAdaptation::createWorkspace(const RmpTree& tree) const {
  auto state = std::make_unique<State>();
  std::vector<NodeId> parents;
  std::vector<std::string> without_goal;
  for (std::size_t i = 1; i < tree.nodes().size(); ++i) {
    const TreeNode& node = tree.nodes()[i];
    if (!node.initial.mission || node.kind != TreeNode::Kind::Leaf) continue;
    if (!node.goal) {
      without_goal.push_back(node.path);
      continue;
    }
    state->leaves.push_back(static_cast<NodeId>(i));
    state->paths.push_back(node.path);
    state->group_names.push_back(node.initial.group);
    LikelihoodParams leaf_params = likelihood_;
    for (const auto& [name, sigma] : group_sigma_)
      if (name == node.initial.group) leaf_params.sigma = sigma;
    for (const auto& [name, slow] : group_slow_)
      if (name == node.initial.group) leaf_params.slow_speed = slow;
    state->params.push_back(leaf_params);
    parents.push_back(node.parent);
  }
  if (!without_goal.empty())
    throw ParameterError("", "mission leaf '" + without_goal.front() + "' has no goal; task adaptation reweights "
                             "targets (position, orientation, spring-damper)");
  requireKnownGroups(group_sigma_, "group_sigma", state->group_names);
  requireKnownGroups(group_slow_, "group_slow_speed", state->group_names);
  if (state->leaves.empty())
    throw ParameterError("", "the tree has no mission leaf; mark the task targets with 'mission: true'");
  const std::size_t n = state->leaves.size();
  state->kinematics = std::make_unique<InputSpaceKinematics>(tree, space_, parents);
  for (auto* v : {&state->group, &state->members, &state->group_next}) v->assign(n, 0);
  state->group_begin.assign(n + 1, 0);
  state->leader.assign(n, -1);
  state->alpha.assign(n, 1.0);
  state->likelihood.assign(n, 0.5);
  state->conditional.assign(n, 0.5);
  state->prior.assign(n, 1.0);
  state->share.assign(n, 0.0);
  state->support.assign(n, 0);
  state->away.assign(n, 1.0);
  state->lambda_max.assign(n, 1.0);
  state->valid.assign(n, 0);
  state->log_evidence.assign(n, std::log(0.5));
  state->integrated.assign(n, 0.5);
  state->operator_part = Eigen::VectorXd::Zero(space_.dim());
  state->h_scratch = Eigen::VectorXd::Zero(space_.dim());
  state->robot_push = Eigen::VectorXd::Zero(tree.rootDim());
  state->robot_motion = Eigen::VectorXd::Zero(tree.rootDim());
  for (std::size_t i = 0; i < n; ++i) {
    const int dim = tree.nodes()[static_cast<std::size_t>(state->leaves[i])].dim;
    state->way.push_back(Eigen::VectorXd::Zero(dim));
    state->velocity.push_back(Eigen::VectorXd::Zero(dim));
    state->desired_root_velocity.push_back(Eigen::VectorXd::Zero(tree.rootDim()));  // groups ≤ leaves
    state->metric_copy.push_back(Eigen::MatrixXd::Zero(dim, dim));
    state->eigenvectors.push_back(Eigen::MatrixXd::Zero(dim, dim));
    state->eigenvalues.push_back(Eigen::VectorXd::Zero(dim));
    state->seen.emplace_back(dim, p_.operator_delay);
  }
  return state;
}

namespace {

/// The supports of every B_i (which coordinates of H each policy's space depends on), then the groups.
void groupByInputSupport(State& s) {
  for (std::size_t i = 0; i < s.leaves.size(); ++i) {
    const Eigen::MatrixXd& B = s.kinematics->B(i);
    const double largest = B.cwiseAbs().maxCoeff();
    std::uint64_t mask = 0;
    for (Eigen::Index c = 0; c < B.cols(); ++c)
      if (B.col(c).cwiseAbs().maxCoeff() > 1e-6 * largest) mask |= std::uint64_t{1} << c;
    s.support[i] = mask;
  }
  formGroups(s);
}

}  // namespace

namespace {

/// P̄ of the members in [begin, end): shares mode, exp of ln P's leaky mean over τ_e; recursive mode, the belief
/// b ← normalise(((1 − hΔt) b + hΔt π) P_cond^(Δt/τ_e)) with π the normalised priors.
void integrateEvidence(State& s, const AdapterInput& in, const int* begin, const int* end, const TaskAdaptationParams& p_) {
  constexpr double kFloor = 1e-6;  // one step of P = 0 (cos = −1) does not end a task for good
  if (!p_.recursive) {
    const double gain = p_.evidence_time > 0.0 ? std::min(1.0, in.dt / p_.evidence_time) : 1.0;
    for (const int* m = begin; m != end; ++m) {
      const std::size_t i = static_cast<std::size_t>(*m);
      const double now = std::log(std::max(s.likelihood[i], kFloor));
      s.log_evidence[i] = s.initialised ? s.log_evidence[i] + gain * (now - s.log_evidence[i]) : now;
      s.integrated[i] = std::exp(s.log_evidence[i]);
    }
    return;
  }
  double prior_total = 0.0, alpha_total = 0.0;
  for (const int* m = begin; m != end; ++m) {
    prior_total += s.prior[static_cast<std::size_t>(*m)];
    alpha_total += s.alpha[static_cast<std::size_t>(*m)];
  }
  const double mix = std::min(1.0, p_.hazard * in.dt);
  const double power = p_.evidence_time > 0.0 ? in.dt / p_.evidence_time : 1.0;
  double total = 0.0;
  for (const int* m = begin; m != end; ++m) {
    const std::size_t i = static_cast<std::size_t>(*m);
    // The first step starts from the initial weights: the task the robot is set on.
    const double before = s.initialised ? s.integrated[i] : s.alpha[i] / alpha_total;
    const double prior = prior_total > 0.0 ? s.prior[i] / prior_total : 0.0;
    const double predicted = (1.0 - mix) * before + mix * prior;
    s.integrated[i] = predicted * std::pow(std::max(s.conditional[i], kFloor), power);
    total += s.integrated[i];
  }
  for (const int* m = begin; m != end; ++m) {
    const std::size_t i = static_cast<std::size_t>(*m);
    s.integrated[i] = total > 0.0 ? s.integrated[i] / total : 0.0;  // the belief; ln P̄ is the shares mode's alone
  }
}

/// Per step and group g: the leader's way and w, every member's way, desired velocity, likelihood (with the prior's
/// second part), then the integrated evidence P̄.
void groupLikelihoods(State& s, const AdapterInput& in, int g, const TaskAdaptationParams& p_) {
  const int* const begin = s.members.data() + s.group_begin[static_cast<std::size_t>(g)];
  const int* const end = s.members.data() + s.group_begin[static_cast<std::size_t>(g) + 1];
  const int leader = s.leader[static_cast<std::size_t>(g)];
  // [choice] Near the group leader's optimum the robot's own motion is that task settling (or overshooting), not a
  // wish: ḣ_R counts with the leader's w, the operator's K u_H in full. B_i (w ḣ_R + K u_H) = J_i c with
  // c = J_H⁺ (w ḣ_R + K u_H) = w (J_H⁺ ḣ_R) + J_H⁺ K u_H, the same for the whole group.
  double settle = 1.0;
  if (leader >= 0 && evaluateMember(s, in, static_cast<std::size_t>(leader)) && p_.settling) {
    const std::size_t l = static_cast<std::size_t>(leader);
    s.away[l] = awayFromOptimum(in.data.M(s.leaves[l]), s.lambda_max[l], s.way[l], p_.goal_radius, p_.epsilon);
    settle = s.away[l];
  }
  Eigen::VectorXd& desired = s.desired_root_velocity[static_cast<std::size_t>(g)];
  for (Eigen::Index j = 0; j < desired.size(); ++j) desired[j] = settle * s.robot_motion[j] + s.robot_push[j];
  double largest = 0.0;  // of the members' λ_max: the prior's second part compares against it
  for (const int* m = begin; m != end; ++m) {
    const std::size_t i = static_cast<std::size_t>(*m);
    if (*m != leader && !evaluateMember(s, in, i)) continue;
    if (*m == leader && !s.valid[i]) continue;
    largest = std::max(largest, s.lambda_max[i]);
    multiply(s.kinematics->rootJacobian(i), desired, s.velocity[i]);
    // [choice] The operator acted on what it saw τ_h ago: the cosine reads the way as it was then.
    const Eigen::VectorXd* seen = &s.way[i];
    if (p_.operator_delay > 0.0) {
      s.seen[i].record(in.t, s.way[i]);
      seen = &s.seen[i].seenAt(in.t);
    }
    const TaskLikelihood p = taskLikelihood(in.data.M(s.leaves[i]), s.lambda_max[i], s.way[i], s.velocity[i], s.params[i], *seen);
    s.likelihood[i] = p.likelihood;
    s.conditional[i] = p.conditional;
    s.prior[i] = p.prior;
  }
  if (p_.importance > 0.0 && largest > p_.epsilon)
    for (const int* m = begin; m != end; ++m) {
      const std::size_t i = static_cast<std::size_t>(*m);
      if (!s.valid[i]) continue;
      const double factor = std::pow(std::clamp(s.lambda_max[i] / largest, 0.0, 1.0), p_.importance);
      s.prior[i] *= factor;
      s.likelihood[i] *= factor;
    }
  integrateEvidence(s, in, begin, end, p_);
}

/// Per group g: the shares of P̄, the leader (with hysteresis), the sharpened targets α̂ and the filter on α.
void groupWeights(State& s, const AdapterInput& in, int g, Eigen::Ref<Eigen::VectorXd> weights, const TaskAdaptationParams& p_) {
  const int* const begin = s.members.data() + s.group_begin[static_cast<std::size_t>(g)];
  const int* const end = s.members.data() + s.group_begin[static_cast<std::size_t>(g) + 1];
  int& leader = s.leader[static_cast<std::size_t>(g)];
  // Within the group, likelihoods as shares P̃_i = P̄_i / Σ P̄: the leader and the sharpening compare shares.
  double total = 0.0;
  for (const int* m = begin; m != end; ++m) total += s.integrated[static_cast<std::size_t>(*m)];
  int best = -1;
  for (const int* m = begin; m != end; ++m) {
    const std::size_t i = static_cast<std::size_t>(*m);
    s.share[i] = total > 0.0 ? s.integrated[i] / total : 0.0;
    if (best < 0 || s.share[i] > s.share[static_cast<std::size_t>(best)]) best = *m;
  }
  if (leader < 0) {
    leader = best;  // the first step: the most likely, or the heaviest where the input says nothing yet
    for (const int* m = begin; m != end; ++m)
      if (s.alpha[static_cast<std::size_t>(*m)] > s.alpha[static_cast<std::size_t>(leader)] + 1e-12) leader = *m;
  } else if (s.share[static_cast<std::size_t>(best)] > s.share[static_cast<std::size_t>(leader)] + p_.hysteresis) {
    leader = best;
  }
  const double p_leader = s.share[static_cast<std::size_t>(leader)];
  for (const int* m = begin; m != end; ++m) {
    const std::size_t i = static_cast<std::size_t>(*m);
    const double target =
        targetWeight(p_.sharpening, *m == leader, s.share[i], p_leader, p_.hysteresis, p_.temperature, p_.exponent);
    s.alpha[i] = std::clamp(s.alpha[i] + p_.rate * in.dt * (target - s.alpha[i]), p_.alpha_min, 1.0);
    weights[s.leaves[i]] = s.alpha[i];
  }
}

}  // namespace

bool TaskAdaptation::update(const AdapterInput& in, Eigen::Ref<Eigen::VectorXd> weights, Workspace* workspace) const {
  auto& s = *static_cast<State*>(workspace);
  // The groups come from the supports of every B_i, formed once; after that B_i is only ever applied to ḣ_R and
  // K u_H, so each step takes J_H⁺ times those two (two solves) and then J_i times the results, not B_i itself.
  if (!(s.grouped ? s.kinematics->updateJacobians(in.data) : s.kinematics->update(in.data))) return false;
  const std::size_t n = s.leaves.size();
  if (!s.initialised) {
    for (std::size_t i = 0; i < n; ++i) s.alpha[i] = std::clamp(weights[s.leaves[i]], p_.alpha_min, 1.0);
  }
  s.operator_part.setZero();
  if (in.u.size() == space_.dim()) s.operator_part.array() = space_.scale.array() * in.u.array();
  s.h_scratch = s.operator_part;
  s.kinematics->pseudoInverseTimes(s.h_scratch, s.robot_push);
  s.h_scratch = s.kinematics->hd();
  s.kinematics->pseudoInverseTimes(s.h_scratch, s.robot_motion);
  if (!s.grouped) groupByInputSupport(s);
  for (int g = 0; g < s.group_count; ++g) {
    groupLikelihoods(s, in, g, p_);
    groupWeights(s, in, g, weights, p_);
  }
  s.initialised = true;
  return true;
}

std::vector<std::string> TaskAdaptation::channelNames(const Workspace* workspace) const {
  const auto& s = *static_cast<const State*>(workspace);
  std::vector<std::string> names;
  for (const char* prefix : {"P", "P_cond", "P_prior", "share"})
    for (const auto& path : s.paths) names.push_back(std::string(prefix) + path);
  for (const auto& path : s.paths) names.push_back("group" + path);
  return names;
}

void TaskAdaptation::channels(const Workspace* workspace, Eigen::Ref<Eigen::VectorXd> values) const {
  const auto& s = *static_cast<const State*>(workspace);
  const Eigen::Index n = static_cast<Eigen::Index>(s.leaves.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    values[i] = s.likelihood[k];
    values[n + i] = s.conditional[k];
    values[2 * n + i] = s.prior[k];
    values[3 * n + i] = s.share[k];  // what the leader and the sharpening compare: P̃, or the belief b (recursive)
    values[4 * n + i] = s.grouped ? s.group[k] : -1;
  }
}

}  // namespace rmpkit::plugins

RMPKIT_PLUGIN_LIBRARY(rmpkit::adapterPlugin<rmpkit::plugins::TaskAdaptation>(
    "adapter/task_adaptation",
    "infers the operator's intended task from u_H and raises its policies' weights (Allenspach et al., RSS 2024)"))
