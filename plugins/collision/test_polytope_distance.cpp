// polytope_distance.cpp and its use in fcl_distance.cpp: overlapping boxes and hulls by the separating-axis test
// against the exact support-function distance of the same boxes; known depths of a box, a hull and a capsule cut by
// an open mesh kept as triangles (face, edge against edge, a core through the mesh); the direction pushes them out;
// the distance's rate against finite differences along rigid motions; no allocation.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "collision_bodies.hpp"
#include "fcl_distance.hpp"
#include "polytope_distance.hpp"
#include "solid_mesh.hpp"
#include "support/allocation_counter.hpp"
#include "support_distance.hpp"
#include "test_helpers.hpp"

using namespace rmpkit;
using namespace rmpkit::collision;
using namespace rmpkit::collision::test_helpers;

namespace {

/// A mesh shape of these vertices and triangles, kept as triangles (hull false) or as its hull.
Shape meshOf(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& triangles, bool hull) {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->vertices = vertices;
  mesh->triangles = triangles;
  Shape s = meshShape(mesh, hull);
  computeBound(s);
  return s;
}

/// The open square [−1, 1]² at z = 0 as two triangles (m): a wall with no inside.
Shape squareSheet() {
  return meshOf({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {{{0, 1, 2}}, {{0, 2, 3}}}, false);
}

/// A cube of half side h (m) as a mesh, kept as triangles or as its hull.
Shape cubeMesh(double h, bool hull) {
  std::vector<Eigen::Vector3d> v;
  for (int k = 0; k < 8; ++k) v.emplace_back(k & 1 ? h : -h, k & 2 ? h : -h, k & 4 ? h : -h);
  const std::vector<std::array<int, 3>> t = {{{0, 2, 3}}, {{0, 3, 1}}, {{4, 5, 7}}, {{4, 7, 6}}, {{0, 1, 5}}, {{0, 5, 4}},
                                             {{2, 6, 7}}, {{2, 7, 3}}, {{0, 4, 6}}, {{0, 6, 2}}, {{1, 3, 7}}, {{1, 7, 5}}};
  return meshOf(v, t, hull);
}

Eigen::Matrix3d rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// a moved by −d n (out along the normal by the depth) plus `more` (m): FCL's signed distance of the moved pair.
double afterPush(const FclObject& a, const Pose& pa, const FclObject& b, const Pose& pb, const PairGeometry& g, double more) {
  Pose moved = pa;
  moved.t += (-g.distance + more) * g.normal;
  return fclPair(a, moved, b, pb).distance;
}

/// A pose turned by ω t and moved by v t about its own origin.
Pose moveBy(const Pose& p, const Eigen::Vector3d& v, const Eigen::Vector3d& omega, double t) {
  Pose q = p;
  if (omega.norm() > 0.0) q.R = rotation(omega.norm() * t, omega) * p.R;
  q.t = p.t + v * t;
  return q;
}

}  // namespace

TEST_CASE("box and hull overlaps by separating axes equal the exact support distance of the same boxes", "[collision]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d ha(0.1, 0.05, 0.03), hb(0.04, 0.08, 0.06);
  const Polytope pa = boxPolytope(ha), pb = boxPolytope(hb);
  const Shape sa = boxShape(ha), sb = boxShape(hb);
  int overlapping = 0, apart = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Pose a{rotation(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng))), Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.12};
    const Pose b{rotation(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng))), Eigen::Vector3d::Zero()};
    PairGeometry exact, sat;
    supportDistance(supportShape(sa, a), supportShape(sb, b), exact);
    const bool overlap = polytopeOverlap(viewOf(pa, a), viewOf(pb, b), sat);
    INFO("trial " << trial << ": support distance " << exact.distance);
    if (std::abs(exact.distance) < 1e-9) continue;  // touching: either answer
    REQUIRE(overlap == (exact.distance < 0.0));
    if (!overlap) {
      ++apart;
      continue;
    }
    ++overlapping;
    CHECK(sat.distance == Approx(exact.distance).margin(1e-12));
    CHECK((sat.normal - exact.normal).norm() < 1e-6);
    CHECK((sat.c_a - sat.c_b - sat.distance * sat.normal).norm() < 1e-12);
  }
  CHECK(overlapping > 50);
  CHECK(apart > 50);
  // The same through FCL objects: a box against the hull of a box mesh, both ways round, and hull against hull.
  const Shape cube_hull = cubeMesh(0.05, true), box = boxShape(Eigen::Vector3d(0.05, 0.05, 0.05));
  const FclObject hull_object(cube_hull), box_object(box);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose a{rotation(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng))), Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.06};
    const Pose b{rotation(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng))), Eigen::Vector3d::Zero()};
    PairGeometry exact;
    supportDistance(supportShape(box, a), supportShape(box, b), exact);
    if (exact.distance > -1e-6) continue;
    INFO("trial " << trial << ": support distance " << exact.distance);
    CHECK(fclPair(box_object, a, hull_object, b).distance == Approx(exact.distance).margin(1e-12));
    CHECK(fclPair(hull_object, a, box_object, b).distance == Approx(exact.distance).margin(1e-12));
    CHECK(fclPair(hull_object, a, hull_object, b).distance == Approx(exact.distance).margin(1e-12));
  }
}

TEST_CASE("two cubes crossing edge on edge overlap by the depth along both edges' normal", "[collision]") {
  // Cube a (half side 1 m) turned 45° about x has an edge along x at its top, z = √2; cube b turned 45° about y has
  // one along y at its bottom, z = c − √2. Crossed, they overlap by 2√2 − c along z, less than along any face.
  const Polytope cube = boxPolytope(Eigen::Vector3d::Ones());
  for (double depth : {0.01, 0.05, 0.2}) {
    const double c = 2.0 * std::sqrt(2.0) - depth;
    const Pose a{rotation(M_PI / 4, Eigen::Vector3d::UnitX()), Eigen::Vector3d::Zero()};
    const Pose b{rotation(M_PI / 4, Eigen::Vector3d::UnitY()), Eigen::Vector3d(0.1, -0.2, c)};
    PairGeometry g;
    REQUIRE(polytopeOverlap(viewOf(cube, a), viewOf(cube, b), g));
    CHECK(g.distance == Approx(-depth).margin(1e-12));
    CHECK((g.normal + Eigen::Vector3d::UnitZ()).norm() < 1e-12);  // b above: a pushed down
    CHECK((g.c_a - Eigen::Vector3d(0.1, 0.0, std::sqrt(2.0))).norm() < 1e-12);          // on a's edge, under b's
    CHECK((g.c_b - Eigen::Vector3d(0.1, 0.0, std::sqrt(2.0) - depth)).norm() < 1e-12);  // on b's edge
    PairGeometry swapped;
    REQUIRE(polytopeOverlap(viewOf(cube, b), viewOf(cube, a), swapped));
    CHECK(swapped.distance == Approx(-depth).margin(1e-12));
    CHECK((swapped.normal - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  }
}

TEST_CASE("a box, a hull, a capsule and a cylinder cut by an open mesh read the depth of the deepest triangle and are pushed out", "[collision]") {
  const Shape sheet = squareSheet();
  const FclObject sheet_object(sheet);
  const Shape box = boxShape(Eigen::Vector3d(0.1, 0.05, 0.08)), cube_hull = cubeMesh(0.05, true);
  const Shape capsule = capsuleShape(0.02, 0.1), cylinder = cylinderShape(0.03, 0.1);
  const FclObject box_object(box), hull_object(cube_hull), capsule_object(capsule), cylinder_object(cylinder);
  for (const Eigen::Matrix3d& turn : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), rotation(0.7, {1, 2, 3}), rotation(2.4, {-1, 0.5, 2})}) {
    const Pose sheet_pose{turn, turn * Eigen::Vector3d(0.1, 0.2, 0.0)};
    const Eigen::Vector3d up = turn.col(2);
    auto at = [&](const Eigen::Matrix3d& R, double height) {  // a frame above the sheet's point (0.3, 0.1)
      return Pose{turn * R, sheet_pose.transformPoint(Eigen::Vector3d(0.3, 0.1, height))};
    };
    for (double depth : {0.01, 0.03}) {
      INFO("depth " << depth);
      // The box's bottom face through the sheet (its centre above: pushed up), and the box below (pushed down).
      PairGeometry g = fclPair(box_object, at(Eigen::Matrix3d::Identity(), 0.08 - depth), sheet_object, sheet_pose);
      CHECK(g.distance == Approx(-depth).margin(1e-12));
      CHECK((g.normal - up).norm() < 1e-12);
      CHECK(afterPush(box_object, at(Eigen::Matrix3d::Identity(), 0.08 - depth), sheet_object, sheet_pose, g, 1e-4) > 0.0);
      g = fclPair(box_object, at(Eigen::Matrix3d::Identity(), -0.08 + depth), sheet_object, sheet_pose);
      CHECK(g.distance == Approx(-depth).margin(1e-12));
      CHECK((g.normal + up).norm() < 1e-12);
      // The sheet as a: the same depth, the normal turned.
      g = fclPair(sheet_object, sheet_pose, box_object, at(Eigen::Matrix3d::Identity(), 0.08 - depth));
      CHECK(g.distance == Approx(-depth).margin(1e-12));
      CHECK((g.normal + up).norm() < 1e-12);
      // The cube's hull stood on an edge: its lowest edge 0.05 √2 below the centre.
      const Eigen::Matrix3d on_edge = rotation(M_PI / 4, Eigen::Vector3d::UnitX());
      g = fclPair(hull_object, at(on_edge, 0.05 * std::sqrt(2.0) - depth), sheet_object, sheet_pose);
      CHECK(g.distance == Approx(-depth).margin(1e-12));
      CHECK((g.normal - up).norm() < 1e-12);
      // A capsule (radius 0.02 m) lying on the sheet, its side into it by half the depth; and one standing through it,
      // its core crossing the sheet: out by the core's part below plus the radius (0.1 − h + 0.02, centre at h).
      const Eigen::Matrix3d lying = rotation(M_PI / 2, Eigen::Vector3d::UnitY());
      g = fclPair(capsule_object, at(lying, 0.02 - depth / 2), sheet_object, sheet_pose);
      CHECK(g.distance == Approx(-depth / 2).margin(1e-12));
      CHECK((g.normal - up).norm() < 1e-12);
      g = fclPair(capsule_object, at(Eigen::Matrix3d::Identity(), 0.03 + depth), sheet_object, sheet_pose);
      CHECK(g.distance == Approx(-(0.1 - 0.03 - depth + 0.02)).margin(1e-12));
      CHECK((g.normal - up).norm() < 1e-12);
      CHECK(afterPush(capsule_object, at(Eigen::Matrix3d::Identity(), 0.03 + depth), sheet_object, sheet_pose, g, 1e-4) > 0.0);
      CHECK(afterPush(capsule_object, at(Eigen::Matrix3d::Identity(), 0.03 + depth), sheet_object, sheet_pose, g, -1e-4) <= 0.0);
      // A cylinder (radius 0.03 m) lying on the sheet, its side in by half the depth; standing through it, its lower cap
      // 0.1 − h below (centre at h); tilted by 0.3 rad about x, its lowest rim point r sin 0.3 + h_c cos 0.3 below.
      g = fclPair(cylinder_object, at(lying, 0.03 - depth / 2), sheet_object, sheet_pose);
      CHECK(g.distance == Approx(-depth / 2).margin(1e-12));
      CHECK((g.normal - up).norm() < 1e-12);
      g = fclPair(cylinder_object, at(Eigen::Matrix3d::Identity(), 0.1 - depth), sheet_object, sheet_pose);
      CHECK(g.distance == Approx(-depth).margin(1e-12));
      CHECK((g.normal - up).norm() < 1e-12);
      CHECK(afterPush(cylinder_object, at(Eigen::Matrix3d::Identity(), 0.1 - depth), sheet_object, sheet_pose, g, 1e-4) > 0.0);
      // Standing through the sheet 1 cm inside its border x = 1 (centre at 0.03 m): off over the rim, 4 cm along +x,
      // beats lifting it 7 cm (the prism there reads at most 3.0e-4 r deeper).
      const Pose at_border{turn, sheet_pose.transformPoint(Eigen::Vector3d(0.99, 0.1, 0.03))};
      g = fclPair(cylinder_object, at_border, sheet_object, sheet_pose);
      CHECK(g.distance <= -0.04 + 1e-12);
      CHECK(g.distance >= -0.04 - 0.03 * (1.0 / std::cos(M_PI / 128) - 1.0) - 1e-12);
      CHECK((g.normal - turn.col(0)).norm() < 1e-9);
      const double low = 0.03 * std::sin(0.3) + 0.1 * std::cos(0.3);
      g = fclPair(sheet_object, sheet_pose, cylinder_object, at(rotation(0.3, Eigen::Vector3d::UnitX()), low - depth));
      CHECK(g.distance == Approx(-depth).margin(1e-12));
      CHECK((g.normal + up).norm() < 1e-12);
    }
  }
}

TEST_CASE("a mesh cut by a box, a hull, a cylinder or a mesh: the distance's rate along rigid motions is n·(v(c_a) − v(c_b))", "[collision]") {
  // The fixed-witness Jacobian of map/collision: ḋ = nᵀ(ṗ(c_a) − ṗ(c_b)), ṗ(c) = v + ω × (c − origin), against
  // central differences, for the box moving and for the sheet moving, in generic overlapping states.
  const Shape sheet = squareSheet(), box = boxShape(Eigen::Vector3d(0.1, 0.05, 0.08)), cube_hull = cubeMesh(0.05, true);
  const Shape cylinder = cylinderShape(0.03, 0.1);
  const Shape panel = meshOf({{-0.1, -0.1, 0}, {0.1, -0.1, 0}, {0.1, 0.1, 0}, {-0.1, 0.1, 0}}, {{{0, 1, 2}}, {{0, 2, 3}}}, false);
  const FclObject sheet_object(sheet), box_object(box), hull_object(cube_hull), cylinder_object(cylinder),
      panel_object(panel);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const FclObject* bodies[4] = {&box_object, &hull_object, &cylinder_object, &panel_object};
    const FclObject& body = *bodies[trial % 4];
    const Pose sheet_pose{rotation(u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng))), Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1};
    Pose pose{rotation(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng))), Eigen::Vector3d::Zero()};
    pose.t = sheet_pose.transformPoint(Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 0.04 * u(rng)));
    const PairGeometry g = fclPair(body, pose, sheet_object, sheet_pose);
    if (g.distance > -1e-3) continue;
    const Eigen::Vector3d v(u(rng), u(rng), u(rng)), omega(u(rng), u(rng), u(rng)), v_s(u(rng), u(rng), u(rng)),
        omega_s(u(rng), u(rng), u(rng));
    const double h = 1e-6;
    const double plus = fclPair(body, moveBy(pose, v, omega, h), sheet_object, moveBy(sheet_pose, v_s, omega_s, h)).distance;
    const double minus = fclPair(body, moveBy(pose, v, omega, -h), sheet_object, moveBy(sheet_pose, v_s, omega_s, -h)).distance;
    const double rate = g.normal.dot(v + omega.cross(g.c_a - pose.t) - v_s - omega_s.cross(g.c_b - sheet_pose.t));
    INFO("trial " << trial << ": d = " << g.distance);
    CHECK((plus - minus) / (2 * h) == Approx(rate).margin(1e-6));
    ++checked;
  }
  CHECK(checked > 35);
}

TEST_CASE("mesh overlaps by separating axes allocate nothing", "[collision]") {
  const Shape sheet = squareSheet(), box = boxShape(Eigen::Vector3d(0.1, 0.05, 0.08)), cube_hull = cubeMesh(0.05, true);
  const Shape capsule = capsuleShape(0.02, 0.1), cylinder = cylinderShape(0.03, 0.1);
  const FclObject sheet_object(sheet), box_object(box), hull_object(cube_hull), capsule_object(capsule),
      cylinder_object(cylinder);
  FclScratch scratch;
  PairGeometry g;
  const Pose sheet_pose{rotation(0.4, {1, 1, 0}), Eigen::Vector3d(0.0, 0.0, 0.01)};
  const Shape panel = meshOf({{-0.3, -0.5, 0}, {0.2, -0.5, 0}, {0.2, 0.5, 0}, {-0.3, 0.5, 0}}, {{{0, 1, 2}}, {{0, 2, 3}}}, false);
  const FclObject panel_object(panel);
  for (const FclObject* other : {&box_object, &hull_object, &capsule_object, &cylinder_object, &panel_object}) {
    const Pose pose{rotation(0.3, {0, 1, 1}), Eigen::Vector3d(0.05, 0.0, 0.02)};
    fclDistance(*other, pose, sheet_object, sheet_pose, scratch, g);
    REQUIRE(g.distance < 0.0);
    test::startCountingAllocations();
    for (int k = 0; k < 20; ++k) {
      fclDistance(*other, pose, sheet_object, sheet_pose, scratch, g);
      fclDistance(sheet_object, sheet_pose, *other, pose, scratch, g);
      fclDistance(*other, pose, hull_object, Pose{}, scratch, g);
    }
    CHECK(test::stopCountingAllocations() == 0);
  }
}

TEST_CASE("two meshes kept as triangles cutting each other read the depth of their deepest triangle pair", "[collision]") {
  // Sheet a: [−1, 1]² at z = 0. Sheet b: upright in the plane x = 0.3, y in [−0.5, 0.5], z from −δ to 0.95: its lower
  // rim is δ below a. Leaving through a's plane takes δ (a down, or b up); through b's plane 0.7 at least.
  const Shape sheet = squareSheet();
  const FclObject a(sheet);
  const Eigen::Matrix3d upright = rotation(M_PI / 2, Eigen::Vector3d::UnitY());  // b's z axis along world x
  for (const Eigen::Matrix3d& turn : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), rotation(0.9, {1, -1, 2})}) {
    for (double depth : {0.02, 0.05}) {
      INFO("depth " << depth);
      const double low = -depth, high = 0.95;  // b's extent in world z
      const Shape panel = meshOf({{-high, -0.5, 0}, {-low, -0.5, 0}, {-low, 0.5, 0}, {-high, 0.5, 0}},
                                 {{{0, 1, 2}}, {{0, 2, 3}}}, false);  // local x = −world z under `upright`
      const FclObject b(panel);
      const Pose pa{turn, Eigen::Vector3d(0.0, 0.1, 0.2)};
      const Pose pb{turn * upright, pa.transformPoint(Eigen::Vector3d(0.3, 0.0, 0.0))};
      PairGeometry g = fclPair(a, pa, b, pb);
      CHECK(g.distance == Approx(-depth).margin(1e-12));
      CHECK((g.normal + turn.col(2)).norm() < 1e-12);  // a pushed down, away from b
      CHECK(afterPush(a, pa, b, pb, g, 1e-4) > 0.0);
      g = fclPair(b, pb, a, pa);
      CHECK(g.distance == Approx(-depth).margin(1e-12));
      CHECK((g.normal - turn.col(2)).norm() < 1e-12);
    }
  }
  // Apart (b lifted clear of a), FCL's distance stands.
  const Shape panel = meshOf({{-0.95, -0.5, 0}, {-0.1, -0.5, 0}, {-0.1, 0.5, 0}, {-0.95, 0.5, 0}}, {{{0, 1, 2}}, {{0, 2, 3}}}, false);
  const FclObject b(panel);
  const PairGeometry g = fclPair(a, Pose{}, b, Pose{upright, Eigen::Vector3d(0.3, 0.0, 0.0)});
  CHECK(g.distance == Approx(0.1).margin(1e-9));
}

TEST_CASE("a cylinder against a hull overlapping: the exact depth to within the prism's bound, pushed apart", "[collision]") {
  // A cube's hull against a cylinder: the same pair with the cube as a box is exact (support functions). The
  // circumscribed 128-gon prism reads at most r (1 / cos(π / 128) − 1) deeper, never shallower. (FCL's EPA: up to
  // 7.6 cm off here.)
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Shape cube_hull = cubeMesh(0.05, true), box = boxShape(Eigen::Vector3d(0.05, 0.05, 0.05));
  const Shape cylinder = cylinderShape(0.03, 0.06);
  const FclObject hull_object(cube_hull), cylinder_object(cylinder);
  const double bound = 0.03 * (1.0 / std::cos(M_PI / 128) - 1.0);
  int overlapping = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Pose a{rotation(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng))), Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.07};
    const Pose b{rotation(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng))), Eigen::Vector3d::Zero()};
    PairGeometry exact;
    supportDistance(supportShape(cylinder, a), supportShape(box, b), exact);
    if (exact.distance > -1e-4) continue;
    ++overlapping;
    INFO("trial " << trial << ": exact " << exact.distance);
    for (const bool cylinder_first : {true, false}) {
      const PairGeometry g = cylinder_first ? fclPair(cylinder_object, a, hull_object, b) : fclPair(hull_object, b, cylinder_object, a);
      CHECK(g.distance <= exact.distance + 1e-12);
      CHECK(g.distance >= exact.distance - bound - 1e-12);
      // n pushes them apart: moved by the depth and 0.1 mm along it, FCL reads them apart (where two ways out are
      // nearly as deep, n may be the other one than the exact pair's).
      if (cylinder_first) CHECK(afterPush(cylinder_object, a, hull_object, b, g, 1e-4) > 0.0);
      else CHECK(afterPush(hull_object, b, cylinder_object, a, g, 1e-4) > 0.0);
      CHECK((g.c_a - g.c_b - g.distance * g.normal).norm() < 1e-12);
    }
    // The rate along a rigid motion of the cylinder: n·(v + ω × (c_a − origin)) against central differences.
    const Eigen::Vector3d v(u(rng), u(rng), u(rng)), omega(u(rng), u(rng), u(rng));
    const PairGeometry g = fclPair(cylinder_object, a, hull_object, b);
    const double h = 1e-7;
    const double rate = (fclPair(cylinder_object, moveBy(a, v, omega, h), hull_object, b).distance -
                         fclPair(cylinder_object, moveBy(a, v, omega, -h), hull_object, b).distance) / (2 * h);
    CHECK(rate == Approx(g.normal.dot(v + omega.cross(g.c_a - a.t))).margin(1e-6));
  }
  CHECK(overlapping > 100);
}

TEST_CASE("a mesh wholly inside a closed mesh reads an overlap of its gap, pushed towards the nearer wall", "[collision]") {
  // A cube mesh of half side 0.05 m, centre (0.2, 0, 0), in a closed cube mesh of half side 0.5 m: no triangle cut,
  // its gap to the +x wall 0.25 m. An open sheet inside the big cube is inside too (0.4 m from the nearest wall); the
  // open sheet has no inside: the small cube above it reads its gap, apart.
  const Shape big = cubeMesh(0.5, false), small = cubeMesh(0.05, false);
  const FclObject big_object(big), small_object(small), sheet_object(squareSheet());
  const Pose inside{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.2, 0.0, 0.0)};
  for (const Eigen::Matrix3d& turn : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), rotation(1.1, {2, -1, 1})}) {
    const Pose big_pose{turn, Eigen::Vector3d(0.3, -0.1, 0.4)};
    const Pose small_pose{turn, big_pose.transformPoint(inside.t)};
    PairGeometry g = fclPair(small_object, small_pose, big_object, big_pose);
    CHECK(g.distance == Approx(-0.25).margin(1e-9));
    CHECK((g.normal - turn.col(0)).norm() < 1e-9);
    g = fclPair(big_object, big_pose, small_object, small_pose);
    CHECK(g.distance == Approx(-0.25).margin(1e-9));
    CHECK((g.normal + turn.col(0)).norm() < 1e-9);
    const Pose sheet_pose{turn * rotation(0.0, Eigen::Vector3d::UnitX()), big_pose.t};
    Shape small_sheet = meshOf({{-0.1, -0.1, 0}, {0.1, -0.1, 0}, {0.1, 0.1, 0}, {-0.1, 0.1, 0}}, {{{0, 1, 2}}, {{0, 2, 3}}}, false);
    const FclObject small_sheet_object(small_sheet);
    CHECK(fclPair(small_sheet_object, sheet_pose, big_object, big_pose).distance == Approx(-0.4).margin(1e-9));
    const Pose above{turn, big_pose.transformPoint(Eigen::Vector3d(0.0, 0.0, 0.2))};
    CHECK(fclPair(small_object, above, sheet_object, big_pose).distance == Approx(0.15).margin(1e-9));
  }
}
