// support_distance.cpp: signed distances of spheres, capsules, cylinders and boxes from their support functions,
// against known answers (overlaps shallow and deep, turned three ways), against FCL where they are apart, against a
// dense search of directions and FCL where they overlap (the normal pushes them out), and without allocation; a
// capsule against a hull (the 0.1 m cube) against the same capsule and the cube as a box.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "collision_bodies.hpp"
#include "fcl_distance.hpp"
#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"
#include "support_distance.hpp"
#include "test_helpers.hpp"

using namespace rmpkit;
using namespace rmpkit::collision;
using namespace rmpkit::collision::test_helpers;

namespace {


/// The frame whose z axis is `axis` (unit), at `at`.
Pose along(const Eigen::Vector3d& axis, const Eigen::Vector3d& at) {
  return Pose{Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix(), at};
}

PairGeometry supportPair(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb) {
  PairGeometry g;
  supportDistance(supportShape(a, pa), supportShape(b, pb), g);
  return g;
}

/// A pair with its known signed distance and normal (from b to a) in the scene's frame.
struct KnownPair {
  std::string what;
  Shape a;
  Pose pose_a;
  Shape b;
  Pose pose_b;
  double distance;
  Eigen::Vector3d normal;
};

std::vector<KnownPair> knownPairs() {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  std::vector<KnownPair> pairs;
  // A capsule of radius 0.1 m lying on a box's top face, into it by δ (FCL 0.7's EPA: 0.086 m for 0.05 m, and
  // the normal flipped at 0.08 m); the box is a (a box body against a capsule obstacle).
  for (double depth : {0.02, 0.05, 0.08, 0.15}) {
    pairs.push_back({"box under a lying capsule, depth " + std::to_string(depth), boxShape({0.3, 0.3, 0.2}), Pose{},
                     capsuleShape(0.1, 0.15), along(x, {0.0, 0.0, 0.3 - depth}), -depth, -z});
    pairs.push_back({"box under a standing capsule, depth " + std::to_string(depth), boxShape({0.3, 0.3, 0.2}), Pose{},
                     capsuleShape(0.1, 0.15), along(z, {0.05, 0.0, 0.45 - depth}), -depth, -z});
  }
  // Two parallel cylinders side by side: the depth is the radii less the axes' distance.
  for (double apart : {0.1, 0.03})
    pairs.push_back({"parallel cylinders " + std::to_string(apart) + " apart", cylinderShape(0.07, 0.2), Pose{},
                     cylinderShape(0.065, 0.15), along(z, {apart, 0.0, 0.05}), apart - 0.135, -x});
  // Crossed cylinders (side against side): the axes' distance less the radii.
  for (double apart : {0.06, 0.02})
    pairs.push_back({"crossed cylinders " + std::to_string(apart) + " apart", cylinderShape(0.05, 0.3), Pose{},
                     cylinderShape(0.04, 0.3), along(x, {0.0, apart, 0.02}), apart - 0.09, -y});
  // Coaxial cylinders end to end: cap into cap.
  pairs.push_back({"coaxial cylinders end to end", cylinderShape(0.05, 0.1), Pose{}, cylinderShape(0.06, 0.08),
                   along(z, {0.0, 0.0, 0.16}), -0.02, -z});
  // A capsule across a cylinder's side, and a capsule's end into a cylinder's cap deeper than its radius (the core
  // inside the cylinder).
  pairs.push_back({"capsule across a cylinder's side", capsuleShape(0.03, 0.1), along(x, {0.0, 0.05, 0.0}),
                   cylinderShape(0.05, 0.2), Pose{}, -0.03, y});
  pairs.push_back({"capsule end into a cylinder's cap", capsuleShape(0.03, 0.1), along(z, {0.01, 0.0, 0.28}),
                   cylinderShape(0.05, 0.2), Pose{}, -0.05, z});
  // Box on box, face into face; a sphere inside a cylinder near its side; a cylinder standing in a box's top face
  // and tilted so that its rim cuts it.
  pairs.push_back({"box on box", boxShape({0.1, 0.1, 0.1}), Pose{}, boxShape({0.2, 0.2, 0.05}), Pose{Eigen::Matrix3d::Identity(), {0.03, 0.0, 0.12}},
                   -0.03, -z});
  pairs.push_back({"sphere inside a cylinder by its side", sphereShape(0.05), Pose{Eigen::Matrix3d::Identity(), {0.08, 0.0, 0.0}},
                   cylinderShape(0.1, 0.2), Pose{}, -0.07, x});
  pairs.push_back({"cylinder standing in a box", cylinderShape(0.05, 0.1), along(z, {0.0, 0.0, 0.17}), boxShape({0.3, 0.3, 0.1}),
                   Pose{}, -0.03, z});
  const double tilt = 0.3, lowest = 0.2 - 0.1 * std::cos(tilt) - 0.05 * std::sin(tilt);
  pairs.push_back({"cylinder tilted into a box", cylinderShape(0.05, 0.1),
                   along(Eigen::Vector3d(0.0, std::sin(tilt), std::cos(tilt)), {0.0, 0.0, 0.2}), boxShape({0.3, 0.3, 0.1}),
                   Pose{}, lowest - 0.1, z});
  return pairs;
}

/// The pair's FCL distance (GJK apart; negative when it overlaps).
double fclSignedDistance(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb) {
  FclScratch scratch;
  const FclObject fa(a), fb(b);
  PairGeometry g;
  fclDistanceReference(fa, pa, fb, pb, scratch, g);
  return g.distance;
}

/// f(n) of support_distance.cpp, from the shapes' support points (a direct sum over their parts).
double separationAlong(const SupportShape& a, const SupportShape& b, const Eigen::Vector3d& n) {
  auto support = [](const SupportShape& s, const Eigen::Vector3d& m) {
    double h = m.dot(s.centre) + s.ball * m.norm();
    for (int k = 0; k < s.segments; ++k) h += std::abs(m.dot(s.segment[k]));
    if (s.disk > 0.0) h += s.disk * (m - m.dot(s.disk_axis) * s.disk_axis).norm();
    return h;
  };
  return -support(a, -n) - support(b, n);
}

}  // namespace

TEST_CASE("support distances of overlapping primitives: known depths and normals that push them apart", "[collision]") {
  const Eigen::Matrix3d turns[3] = {
      Eigen::Matrix3d::Identity(),
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
      Eigen::AngleAxisd(2.5, Eigen::Vector3d(-1, 0.5, 0.2).normalized()).toRotationMatrix()};
  for (const KnownPair& known : knownPairs())
    for (int turn = 0; turn < 3; ++turn)
      for (int order = 0; order < 2; ++order) {
        const Eigen::Matrix3d& R = turns[turn];
        Pose pa{R * known.pose_a.R, R * known.pose_a.t}, pb{R * known.pose_b.R, R * known.pose_b.t};
        const Shape& a = order == 0 ? known.a : known.b;
        const Shape& b = order == 0 ? known.b : known.a;
        if (order == 1) std::swap(pa, pb);
        const Eigen::Vector3d normal = (order == 0 ? 1.0 : -1.0) * (R * known.normal);
        const PairGeometry g = supportPair(a, pa, b, pb);
        INFO(known.what << ", turn " << turn << (order == 1 ? ", swapped" : "") << ": d " << g.distance << " n "
                        << g.normal.transpose());
        CHECK(g.distance == Approx(known.distance).margin(1e-12));
        CHECK(g.normal.dot(normal) > 1.0 - 1e-12);
        CHECK((g.witness_a - g.witness_b - g.distance * g.normal).norm() < 1e-12);
        // Pushed along n by the depth and 0.1 mm more, a is 0.1 mm clear of b; by 0.1 mm less, it still overlaps
        // (FCL's GJK and collision query, independent of the support functions).
        const double depth = -g.distance;
        const Pose out{pa.R, pa.t + (depth + 1e-4) * g.normal}, short_of{pa.R, pa.t + (depth - 1e-4) * g.normal};
        CHECK(fclSignedDistance(a, out, b, pb) == Approx(1e-4).margin(2e-6));
        CHECK(fclSignedDistance(a, short_of, b, pb) < 0.0);
      }
}

TEST_CASE("a capsule's core through a thin box reads the segment's depth, not its deepest point's", "[collision]") {
  // A vertical capsule (r 0.01 m, core ±0.1 m) through a plate 0.04 m thick: lifting it clear takes 0.13 m
  // (sideways 0.21 m); the smallest signed distance along the core is the plate's half thickness, 0.02 m.
  const Shape plate = boxShape({0.2, 0.2, 0.02}), rod = capsuleShape(0.01, 0.1);
  for (double tilt : {0.0, 0.2}) {
    const Pose pose_rod = along(Eigen::Vector3d(std::sin(tilt), 0.0, std::cos(tilt)), Eigen::Vector3d::Zero());
    PairGeometry g;
    distance(rod, pose_rod, plate, Pose{}, g);
    INFO("tilt " << tilt << ": d " << g.distance);
    if (tilt == 0.0) {
      CHECK(g.distance == Approx(-0.13).margin(1e-12));
      CHECK(std::abs(g.normal.z()) > 1.0 - 1e-12);
    }
    const double depth = -g.distance;
    const Pose out{pose_rod.R, pose_rod.t + (depth + 1e-4) * g.normal};
    CHECK(fclSignedDistance(rod, out, plate, Pose{}) == Approx(1e-4).margin(2e-6));
    CHECK(g.distance < -0.1);
  }
}

TEST_CASE("support distances agree with FCL apart and with a dense search of directions overlapping", "[collision]") {
  const std::vector<Shape> shapes = {sphereShape(0.05), capsuleShape(0.04, 0.06), cylinderShape(0.05, 0.1), boxShape({0.05, 0.06, 0.07})};
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto randomPose = [&](double spread) {
    return Pose{Eigen::AngleAxisd(3.0 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized()).toRotationMatrix(),
                spread * Eigen::Vector3d(unit(rng), unit(rng), unit(rng))};
  };
  // 4000 directions, Fibonacci-spread, and the best of them polished by nothing: a lower bound of sd.
  std::vector<Eigen::Vector3d> directions;
  for (int i = 0; i < 4000; ++i) {
    const double zz = 1.0 - (i + 0.5) * 2.0 / 4000.0, rho = std::sqrt(1.0 - zz * zz), phi = i * M_PI * (3.0 - std::sqrt(5.0));
    directions.emplace_back(rho * std::cos(phi), rho * std::sin(phi), zz);
  }
  int apart = 0, overlapping = 0;
  const int trials = test::sampleCount(30, 8);
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j)
      for (int trial = 0; trial < trials; ++trial) {
        const Pose pa = randomPose(0.02), pb = randomPose(0.12);
        const PairGeometry g = supportPair(shapes[i], pa, shapes[j], pb);
        const SupportShape sa = supportShape(shapes[i], pa), sb = supportShape(shapes[j], pb);
        double sampled = -1.0;
        for (const auto& n : directions) sampled = std::max(sampled, separationAlong(sa, sb, n));
        INFO(kindName(shapes[i].kind) << " vs " << kindName(shapes[j].kind) << " trial " << trial << ": d " << g.distance
                                      << ", best sampled " << sampled);
        CHECK(separationAlong(sa, sb, g.normal) == Approx(g.distance).margin(1e-14));
        CHECK(sampled <= g.distance + 1e-13);  // no direction separates them more
        CHECK(sampled > g.distance - 1e-2);     // the sampling's resolution (4000 directions, kinked maxima)
        CHECK((g.witness_a - g.witness_b - g.distance * g.normal).norm() < 1e-9);
        if (g.distance > 1e-3) {
          CHECK(fclSignedDistance(shapes[i], pa, shapes[j], pb) == Approx(g.distance).margin(2e-6));
          ++apart;
        } else if (g.distance < -1e-3) {
          const Pose out{pa.R, pa.t + (-g.distance + 1e-4) * g.normal};
          CHECK(fclSignedDistance(shapes[i], out, shapes[j], pb) == Approx(1e-4).margin(2e-6));
          ++overlapping;
        }
      }
  CHECK(apart > 4 * trials);
  CHECK(overlapping > 2 * trials);
}

TEST_CASE("support distances allocate nothing", "[collision]") {
  const std::vector<Shape> shapes = {sphereShape(0.05), capsuleShape(0.04, 0.06), cylinderShape(0.05, 0.1), boxShape({0.05, 0.06, 0.07})};
  const Pose apart{Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix(), {0.2, 0.05, 0.0}};
  const Pose inside{Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitY()).toRotationMatrix(), {0.02, 0.01, 0.03}};
  PairGeometry g;
  supportPair(shapes[0], Pose{}, shapes[1], apart);  // the direction samples are made once, on first use
  for (const Shape& a : shapes)
    for (const Shape& b : shapes)
      for (const Pose* pose : {&apart, &inside}) {
        const SupportShape sa = supportShape(a, Pose{}), sb = supportShape(b, *pose);
        test::startCountingAllocations();
        supportDistance(sa, sb, g);
        const std::size_t allocations = test::stopCountingAllocations();
        INFO(kindName(a.kind) << " vs " << kindName(b.kind) << (pose == &inside ? ", overlapping" : ", apart"));
        CHECK(allocations == 0);
      }
}

TEST_CASE("a capsule against a hull: the cube's hull reads the cube's box, apart and overlapping", "[collision]") {
  // The cube OBJ (half size 0.05 m) as a hull (FCL Convex), against the same cube as a box by the support functions:
  // known answers first (a capsule lying into the top face by 0.01, 0.02 and 0.035 m, the last with its core inside;
  // one through the cube's upper half; one 0.03 m above), then random poses, both argument orders.
  const Shape hull = meshShape(std::make_shared<const TriangleMesh>(loadMesh(test_helpers::cubeObj(0.05, false))), true);
  const Shape cube = boxShape({0.05, 0.05, 0.05});
  const FclObject hull_fcl(hull);
  FclScratch scratch;
  struct Known {
    Shape capsule;
    Pose pose;
    double distance;
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const std::vector<Known> known = {
      {capsuleShape(0.02, 0.04), along(x, {0.0, 0.01, 0.06}), -0.01},
      {capsuleShape(0.02, 0.04), along(x, {0.0, 0.01, 0.05}), -0.02},
      {capsuleShape(0.02, 0.04), along(x, {0.01, 0.0, 0.035}), -0.035},
      {capsuleShape(0.02, 0.08), along(x, {0.0, 0.0, 0.02}), -0.05},
      {capsuleShape(0.02, 0.04), along(x, {0.0, 0.0, 0.1}), 0.03},
  };
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Pose pose_hull{turn, Eigen::Vector3d(0.01, -0.02, 0.03)};
  for (std::size_t k = 0; k < known.size(); ++k) {
    const Pose pose{turn * known[k].pose.R, pose_hull.transformPoint(known[k].pose.t)};
    const FclObject capsule_fcl(known[k].capsule);
    PairGeometry g;
    fclDistance(capsule_fcl, pose, hull_fcl, pose_hull, scratch, g);
    INFO("case " << k << ": d " << g.distance << " n " << g.normal.transpose());
    CHECK(g.distance == Approx(known[k].distance).margin(1e-9));
    CHECK(g.normal.dot(turn.col(2)) > 1.0 - 1e-9);  // up, out of the top face
    CHECK((g.witness_a - g.witness_b - g.distance * g.normal).norm() < 1e-9);
  }
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int apart = 0, overlapping = 0;
  const Shape rod = capsuleShape(0.02, 0.06);
  const FclObject rod_fcl(rod);
  for (int trial = 0; trial < test::sampleCount(200, 40); ++trial) {
    const Pose pose_rod{Eigen::AngleAxisd(3.0 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized()).toRotationMatrix(),
                        0.12 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng))};
    const PairGeometry exact = supportPair(rod, pose_rod, cube, pose_hull);
    PairGeometry g, swapped;
    fclDistance(rod_fcl, pose_rod, hull_fcl, pose_hull, scratch, g);
    fclDistance(hull_fcl, pose_hull, rod_fcl, pose_rod, scratch, swapped);
    INFO("trial " << trial << ": box " << exact.distance << ", hull " << g.distance << ", swapped " << swapped.distance);
    CHECK(g.distance == Approx(exact.distance).margin(1e-9));
    CHECK(swapped.distance == Approx(exact.distance).margin(1e-9));
    CHECK(g.normal.dot(exact.normal) > 1.0 - 1e-6);
    CHECK(swapped.normal.dot(-exact.normal) > 1.0 - 1e-6);
    CHECK((g.witness_a - g.witness_b - g.distance * g.normal).norm() < 1e-6);
    (exact.distance < 0.0 ? overlapping : apart)++;
  }
  CHECK(overlapping > 10);
  CHECK(apart > 10);
}
