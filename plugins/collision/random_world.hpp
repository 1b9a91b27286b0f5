// Random worlds for closed loops of the Panda among obstacles, shared by test_collision_loop.cpp and the campaigns
// (tests/campaigns): random obstacles (sphere, box, capsule, cylinder) whose centres a sampler draws, each kept only
// if it leaves given configurations clear, and random configurations clear of a world and of the robot itself.
// Every draw comes from the caller's generator, in a fixed order: one seed gives one world.
#pragma once

#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "rmpkit/kinematics.hpp"
#include "test_helpers.hpp"

namespace rmpkit::collision::test_helpers {

/// A uniform draw in [0, 1) from the generator.
inline double unitDraw(std::mt19937& rng) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng); }

/// Smallest signed distance (m) of the map's pairs at configuration q, at rest, at time t (s); +inf if it reports none.
inline double clearanceAt(const CollisionMap& map, const RobotModel& robot, const Eigen::VectorXd& q, double t = 0.0) {
  Kinematics kin(robot);
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(robot.nv());
  kin.update(q, v);
  auto ws = map.createWorkspace(test::robotRoot(robot));
  const int m = map.dim();
  Eigen::VectorXd x(m), xd(m), jd(m);
  Eigen::MatrixXd J(m, robot.nv());
  TaskMapInput in{q, v, &kin, t};
  TaskMapOutput out{x, xd, J, jd};
  map.evaluate(in, out, ws.get());
  StepMetric metrics[4];
  const int n = map.stepMetrics(ws.get(), metrics, 4);
  for (int k = 0; k < n; ++k)
    if (std::strcmp(metrics[k].key, "min_clearance_m") == 0) return metrics[k].value;
  return std::numeric_limits<double>::infinity();
}

/// World position (m) of the Panda's tool point (panda_hand_tcp) at configuration q.
inline Eigen::Vector3d handPosition(const RobotModel& robot, const Eigen::VectorXd& q) {
  Kinematics kin(robot);
  kin.update(q, Eigen::VectorXd::Zero(robot.nv()));
  return kin.linkPose(robot.linkIndex("panda_hand_tcp")).t;
}

/// A random obstacle at centre (m) as a YAML list entry: uniformly a sphere (radius s), a box (2s × 1.5s × s), a
/// capsule (radius s/2, length 3s) or a cylinder (radius 0.6s, length 2s), s uniform in [0.03, 0.1) m, roll, pitch
/// and yaw each uniform in [0, 3) rad.
inline std::string randomObstacleEntry(std::mt19937& rng, const std::string& name, const Eigen::Vector3d& centre) {
  const double roll = 3 * unitDraw(rng), pitch = 3 * unitDraw(rng), yaw = 3 * unitDraw(rng);
  const double size = 0.03 + 0.07 * unitDraw(rng);
  const int kind = static_cast<int>(unitDraw(rng) * 4);
  std::string entry = "{name: " + name + ", position: " + vec(centre) + ", rpy: " + vec(Eigen::Vector3d(roll, pitch, yaw));
  if (kind == 0) return entry + ", type: sphere, radius: " + std::to_string(size) + "}";
  if (kind == 1) return entry + ", type: box, size: " + vec(Eigen::Vector3d(2 * size, 1.5 * size, size)) + "}";
  if (kind == 2)
    return entry + ", type: capsule, radius: " + std::to_string(0.5 * size) + ", length: " + std::to_string(3 * size) + "}";
  return entry + ", type: cylinder, radius: " + std::to_string(0.6 * size) + ", length: " + std::to_string(2 * size) + "}";
}

/// The floor every random world has: a plane 2 cm below the robot's base.
inline const std::string& floorEntry() {
  static const std::string entry = "{name: floor, type: plane, position: [0, 0, -0.02]}";
  return entry;
}

/// A random world: its obstacles as YAML list entries (for a configuration's world.obstacles) and as loaded.
struct RandomWorld {
  std::vector<std::string> entries;  ///< the floor first, then o1, o2, ...
  World world;
};

/// Where randomWorld() puts its obstacles and what they must leave clear.
struct RandomWorldSpec {
  int count = 10;                                        ///< obstacles wanted besides the floor
  std::function<Eigen::Vector3d(std::mt19937&)> centre;  ///< draws an obstacle's centre (m, world frame)
  std::vector<Eigen::VectorXd> keep_clear;               ///< configurations every obstacle must leave clear ...
  double margin = 0.08;                                  ///< ... by more than this signed distance (m)
  int attempts = 500;                                    ///< candidate obstacles drawn at most
};

/// The floor and up to spec.count obstacles from randomObstacleEntry() at centres from spec.centre(); a candidate is
/// kept only if its distance to the robot's bodies (self pairs aside) exceeds spec.margin in every configuration of
/// spec.keep_clear. Fewer obstacles if spec.attempts candidates run out first.
inline RandomWorld randomWorld(std::mt19937& rng, const std::shared_ptr<const RobotModel>& robot,
                               const RandomWorldSpec& spec) {
  RandomWorld result;
  result.entries.push_back(floorEntry());
  result.world.obstacles = loadObstacles(result.entries);
  for (int attempt = 0; attempt < spec.attempts && static_cast<int>(result.entries.size()) < spec.count + 1; ++attempt) {
    const Eigen::Vector3d centre = spec.centre(rng);
    const std::string entry = randomObstacleEntry(rng, "o" + std::to_string(result.entries.size()), centre);
    // The obstacles already kept leave the configurations clear, so the candidate alone decides.
    World alone;
    alone.obstacles = loadObstacles({entry});
    const auto probe = makeMap(robot, alone, "{self_collision: false, influence_radius: 0.5}");
    bool clear = true;
    for (const Eigen::VectorXd& q : spec.keep_clear) clear = clear && clearanceAt(*probe, *robot, q) > spec.margin;
    if (!clear) continue;
    result.entries.push_back(entry);
    result.world.obstacles.push_back(alone.obstacles.front());
  }
  return result;
}

/// Obstacle centres near a segment: c = a + s (b − a) + r u, s uniform in [0, 1], u uniform on the unit sphere,
/// r uniform in [0, near) m; so every centre is within `near` of the segment from a to b.
inline std::function<Eigen::Vector3d(std::mt19937&)> nearSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                                  double near) {
  return [a, b, near](std::mt19937& rng) {
    const double s = unitDraw(rng);
    const double z = 2 * unitDraw(rng) - 1, azimuth = 2 * M_PI * unitDraw(rng);
    const double r = near * unitDraw(rng);
    const double ring = std::sqrt(std::max(0.0, 1 - z * z));
    return Eigen::Vector3d(a + s * (b - a) + r * Eigen::Vector3d(ring * std::cos(azimuth), ring * std::sin(azimuth), z));
  };
}

/// Obstacle centres uniform in the box [−0.5, 0.8] × [−0.8, 0.8] × [0.05, 0.95] m around the Panda.
inline Eigen::Vector3d aroundThePanda(std::mt19937& rng) {
  const double x = -0.5 + 1.3 * unitDraw(rng), y = -0.8 + 1.6 * unitDraw(rng), z = 0.05 + 0.9 * unitDraw(rng);
  return Eigen::Vector3d(x, y, z);
}

/// A random Panda configuration about the ready pose (joint 1 ± 1 rad, the others ± 0.5 rad, clamped to the limits)
/// whose tool point is above z = 0.15 m, farther than world_margin from the world (map world_only) and than
/// self_margin from every checked pair (map all_pairs, self pairs included); nullopt if `attempts` draws fail.
inline std::optional<Eigen::VectorXd> randomClearConfiguration(std::mt19937& rng, const RobotModel& robot,
                                                               const CollisionMap& world_only,
                                                               const CollisionMap& all_pairs, double world_margin = 0.05,
                                                               double self_margin = 0.005, int attempts = 200) {
  for (int attempt = 0; attempt < attempts; ++attempt) {
    Eigen::VectorXd q = readyPose();
    for (int i = 0; i < 7; ++i) q[i] += (unitDraw(rng) - 0.5) * (i == 0 ? 2.0 : 1.0);
    q = q.cwiseMax(robot.lowerLimits()).cwiseMin(robot.upperLimits());
    if (handPosition(robot, q).z() > 0.15 && clearanceAt(world_only, robot, q) > world_margin &&
        clearanceAt(all_pairs, robot, q) > self_margin)
      return q;
  }
  return std::nullopt;
}

}  // namespace rmpkit::collision::test_helpers
