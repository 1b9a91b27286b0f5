// map/collision's pair planning: adjacency, allowed link pairs, the always-overlapping test over sampled
// configurations, static bodies against static obstacles.
#include "pair_planning.hpp"
#include "support_distance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>

#include <Eigen/Core>

#include <rmpkit/errors.hpp>
#include <rmpkit/kinematics.hpp>
#include <rmpkit/parameters.hpp>

#include "fcl_distance.hpp"

namespace rmpkit::collision {
namespace {

/// Whether two links are in one rigid group or joined by one moving joint (their groups are parent and child).
bool sameOrAdjacent(const RobotModel& robot, const std::vector<int>& group, int link_a, int link_b) {
  const int ga = group[link_a], gb = group[link_b];
  if (ga == gb) return true;
  for (const auto& joint : robot.joints()) {
    if (joint.type == JointType::Fixed) continue;
    const int p = group[joint.parent_link], c = group[joint.child_link];
    if ((p == ga && c == gb) || (p == gb && c == ga)) return true;
  }
  return false;
}

SkippedPair skippedSelfPair(const std::vector<Body>& bodies, int i, int j, SkipReason reason) {
  SkippedPair skipped;
  skipped.a = i;
  skipped.b = j;
  skipped.self = true;
  skipped.reason = reason;
  skipped.name_a = bodies[i].name;
  skipped.name_b = bodies[j].name;
  return skipped;
}

/// Self pairs that are neither Adjacent nor Allowed; those go to plan.skipped. Two bodies fixed to the world are
/// always Adjacent: only fixed joints lie between them and the root, so they are in the root's rigid group.
std::vector<Pair> selfCandidates(const RobotModel& robot, const std::vector<Body>& bodies,
                                 const std::vector<std::pair<int, int>>& allowed, PairPlan& plan) {
  const std::vector<int> group = rigidGroups(robot);
  std::vector<Pair> self;
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      const Body& a = bodies[i];
      const Body& b = bodies[j];
      const int ia = static_cast<int>(i), jb = static_cast<int>(j);
      if (sameOrAdjacent(robot, group, a.link, b.link)) {
        plan.skipped.push_back(skippedSelfPair(bodies, ia, jb, SkipReason::Adjacent));
        continue;
      }
      const std::pair<int, int> key(std::min(a.link, b.link), std::max(a.link, b.link));
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) {
        plan.skipped.push_back(skippedSelfPair(bodies, ia, jb, SkipReason::Allowed));
        continue;
      }
      Pair pair;
      // The swept sphere first, so that more pairs are analytic.
      const bool swap = !a.shape.sweptSphere() && b.shape.sweptSphere();
      pair.a = swap ? jb : ia;
      pair.b = swap ? ia : jb;
      pair.self = true;
      pair.analytic = bodies[pair.a].shape.sweptSphere() && bodies[pair.b].shape.sweptSphere();
      pair.name_a = bodies[pair.a].name;
      pair.name_b = bodies[pair.b].name;
      self.push_back(pair);
    }
  return self;
}

/// Per candidate: whether its signed distance is < 0 in each of `samples` configurations drawn from the generator.
/// A pair found apart once is not measured again (its answer is known), and the drawing stops when none is left.
std::vector<bool> alwaysOverlapping(const RobotModel& robot, const std::vector<Body>& bodies,
                                    const std::vector<Pair>& candidates, int samples, std::mt19937& rng) {
  // FCL objects for the candidates FCL answers: the bodies' own, else made here for the test only.
  std::vector<std::shared_ptr<const FclObject>> fcl(bodies.size());
  for (const Pair& pair : candidates)
    if (!pair.analytic)
      for (const int index : {pair.a, pair.b})
        if (!fcl[index]) fcl[index] = bodies[index].fcl ? bodies[index].fcl : std::make_shared<const FclObject>(bodies[index].shape);
  std::vector<bool> always(candidates.size(), true);
  std::size_t left = candidates.size();
  FclScratch scratch;
  Kinematics kinematics(robot);
  Eigen::VectorXd q = robot.neutralConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(robot.nv());
  for (int k = 0; k < samples && left > 0; ++k) {
    for (const auto& joint : robot.joints()) {
      if (joint.nq != 1) continue;
      const double lo = std::isfinite(joint.limits.lower) ? joint.limits.lower : -M_PI;
      const double hi = std::isfinite(joint.limits.upper) ? joint.limits.upper : M_PI;
      q[joint.q_index] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    kinematics.update(q, v);
    for (std::size_t p = 0; p < candidates.size(); ++p) {
      if (!always[p]) continue;
      const Body& a = bodies[candidates[p].a];
      const Body& b = bodies[candidates[p].b];
      PairGeometry g;
      const Pose pose_a = shapePose(kinematics.linkPose(a.link), a.shape);
      const Pose pose_b = shapePose(kinematics.linkPose(b.link), b.shape);
      if (candidates[p].analytic) distance(a.shape, pose_a, b.shape, pose_b, g);
      else if (bySupport(a.shape, b.shape)) supportDistance(supportShape(a.shape, pose_a), supportShape(b.shape, pose_b), g);
      else fclDistance(*fcl[candidates[p].a], pose_a, *fcl[candidates[p].b], pose_b, scratch, g);
      if (!(g.distance < 0.0)) always[p] = false, --left;
    }
  }
  return always;
}

/// Robot–world pairs into plan.pairs, the Static ones into plan.skipped.
void worldPairs(const std::vector<Body>& bodies, const std::vector<Obstacle>& obstacles, PairPlan& plan) {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      if (!bodies[i].moves && !obstacles[j].moves) {
        SkippedPair skipped;
        skipped.a = static_cast<int>(i);
        skipped.b = static_cast<int>(j);
        skipped.reason = SkipReason::Static;
        skipped.name_a = bodies[i].name;
        skipped.name_b = obstacles[j].config.name;
        plan.skipped.push_back(skipped);
        continue;
      }
      Pair pair;
      pair.a = static_cast<int>(i);
      pair.b = static_cast<int>(j);
      pair.analytic = analytic(bodies[i].shape, obstacles[j].shape);
      pair.name_a = bodies[i].name;
      pair.name_b = obstacles[j].config.name;
      plan.pairs.push_back(pair);
    }
}

}  // namespace

const char* skipReasonName(SkipReason reason) {
  switch (reason) {
    case SkipReason::Adjacent: return "same or adjacent links";
    case SkipReason::Allowed: return "allowed";
    case SkipReason::AlwaysOverlapping: return "always overlapping";
    case SkipReason::Static: return "fixed body / static obstacle";
  }
  return "";
}

int PairPlan::count(SkipReason reason) const {
  return static_cast<int>(std::count_if(skipped.begin(), skipped.end(),
                                        [&](const SkippedPair& s) { return s.reason == reason; }));
}

std::vector<std::pair<int, int>> allowedLinkPairs(const RobotModel& robot, const std::vector<std::string>& entries) {
  std::vector<std::pair<int, int>> allowed;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    std::istringstream words(entries[k]);
    std::string first, second, extra;
    words >> first >> second;
    if (first.empty() || second.empty() || (words >> extra))
      throw ParameterError("allowed", "entry '" + entries[k] + "' is not two link names separated by a space",
                           "example: 'panda_link5 panda_link7'", static_cast<int>(k));
    int links[2];
    for (int side = 0; side < 2; ++side) {
      const std::string& name = side == 0 ? first : second;
      const auto index = robot.findLink(name);
      if (!index) {
        std::vector<std::string> names;
        for (const auto& l : robot.links()) names.push_back(l.name);
        const std::string note = suggestionNote(name, names, "its links");
        throw ParameterError("allowed", "robot '" + robot.name() + "' has no link '" + name + "'",
                             note.substr(note.find("note: ") + 6), static_cast<int>(k));
      }
      links[side] = *index;
    }
    allowed.emplace_back(std::min(links[0], links[1]), std::max(links[0], links[1]));
  }
  return allowed;
}

PairPlan planPairs(const RobotModel& robot, const std::vector<Body>& bodies, const std::vector<Obstacle>& obstacles,
                   const PairPlanOptions& options) {
  PairPlan plan;
  plan.samples = options.samples;
  plan.seed = options.seed;
  std::vector<Pair> self;
  if (options.self_collision) self = selfCandidates(robot, bodies, options.allowed, plan);
  if (options.samples > 0 && !self.empty()) {
    // Both halves of the 64-bit seed reach the generator (mt19937 itself takes 32 bits).
    std::seed_seq sequence{static_cast<std::uint32_t>(options.seed), static_cast<std::uint32_t>(options.seed >> 32)};
    std::mt19937 rng(sequence);
    const std::vector<bool> always = alwaysOverlapping(robot, bodies, self, options.samples, rng);
    std::vector<Pair> kept;
    for (std::size_t p = 0; p < self.size(); ++p) {
      if (!always[p]) {
        kept.push_back(self[p]);
        continue;
      }
      SkippedPair skipped{self[p].a, self[p].b, true, SkipReason::AlwaysOverlapping, self[p].name_a, self[p].name_b};
      plan.skipped.push_back(std::move(skipped));
    }
    self = std::move(kept);
  }
  worldPairs(bodies, obstacles, plan);
  plan.pairs.insert(plan.pairs.end(), self.begin(), self.end());
  return plan;
}

}  // namespace rmpkit::collision
