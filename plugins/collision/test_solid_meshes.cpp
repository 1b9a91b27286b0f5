// Meshes as solids: hulls (qhull), closed meshes, the inside test, and the signed distances of spheres and boxes to
// a cube (as a hull and as a mesh) and to a closed L-shaped mesh (as a mesh and as its hull), by known answers;
// their J against finite differences in map/collision; no allocation; configuration errors by their text.
#include <cmath>
#include <fstream>
#include <random>

#include <catch2/catch.hpp>

#include "collision_bodies.hpp"
#include "fcl_distance.hpp"
#include "solid_mesh.hpp"
#include "rmpkit/kinematics.hpp"
#include "support/allocation_counter.hpp"
#include "support/task_map_check.hpp"
#include "test_helpers.hpp"

using namespace rmpkit;
using namespace rmpkit::collision;
using namespace rmpkit::collision::test_helpers;

namespace {

/// An OBJ file in tempDir() with these vertices (m) and triangles (0-based indices).
std::string writeObj(const std::string& name, const std::vector<Eigen::Vector3d>& vertices,
                     const std::vector<std::array<int, 3>>& triangles) {
  const std::string path = tempDir() + "/" + name;
  std::ofstream out(path);
  for (const auto& v : vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return path;
}

/// The L-shaped prism {[0,2]×[0,1] ∪ [0,1]×[0,2]} × [0,1] (m), outward triangles; without its top (z = 1) if open.
std::string lShapeObj(bool open) {
  const double corners[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};  // counter-clockwise seen from +z
  std::vector<Eigen::Vector3d> v;
  for (double z : {0.0, 1.0})
    for (const auto& c : corners) v.emplace_back(c[0], c[1], z);
  std::vector<std::array<int, 3>> t;
  for (int k = 1; k + 1 < 6; ++k) {  // both caps fanned from corner 0 (it sees every other corner)
    t.push_back({0, k + 1, k});        // bottom, normal −z
    if (!open) t.push_back({6, 6 + k, 6 + k + 1});  // top, normal +z
  }
  for (int k = 0; k < 6; ++k) {  // walls: normal (edge × z), outward for a counter-clockwise outline
    const int n = (k + 1) % 6;
    t.push_back({k, n, 6 + n});
    t.push_back({k, 6 + n, 6 + k});
  }
  return writeObj(open ? "l_open.obj" : "l_closed.obj", v, t);
}

Shape solidShape(const std::string& file, bool hull) {
  Shape s = meshShape(std::make_shared<const TriangleMesh>(loadMesh(file)), hull);
  computeBound(s);
  return s;
}

const Eigen::Matrix3d& turn() {
  static const Eigen::Matrix3d R = Eigen::AngleAxisd(1.3, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  return R;
}

}  // namespace

TEST_CASE("hulls by qhull and closed meshes by their edges", "[collision]") {
  const TriangleMesh cube = loadMesh(cubeObj(0.05, false));
  const ConvexHull hull = convexHull(cube);
  CHECK(hull.vertices.size() == 8);
  CHECK(hull.triangles.size() == 12);
  REQUIRE(hull.planes.size() == 12);
  for (std::size_t f = 0; f < hull.triangles.size(); ++f) {
    const auto& t = hull.triangles[f];
    const Eigen::Vector3d n =
        (hull.vertices[t[1]] - hull.vertices[t[0]]).cross(hull.vertices[t[2]] - hull.vertices[t[0]]).normalized();
    CHECK((n - hull.planes[f].head<3>()).norm() < 1e-12);      // counter-clockwise seen from outside
    CHECK(std::abs(n.cwiseAbs().maxCoeff() - 1.0) < 1e-12);     // a face of the cube
    CHECK(hull.planes[f][3] == Approx(-0.05).margin(1e-12));   // 5 cm from the centre
  }
  const TriangleMesh l_hull = [] {
    const ConvexHull h = convexHull(loadMesh(lShapeObj(false)));
    TriangleMesh m;
    m.vertices = h.vertices, m.triangles = h.triangles;
    return m;
  }();
  CHECK(l_hull.vertices.size() == 10);  // the L's inner corner edge is not on its hull
  CHECK(isClosedMesh(l_hull));
  CHECK(isClosedMesh(cube));
  CHECK(isClosedMesh(loadMesh(lShapeObj(false))));
  CHECK_FALSE(isClosedMesh(loadMesh(lShapeObj(true))));
  TriangleMesh flipped = cube;
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  CHECK_FALSE(isClosedMesh(flipped));  // every edge twice, but one triangle runs the wrong way
  // STL repeats each triangle's vertices: closed after welding.
  TriangleMesh unwelded;
  for (const auto& t : cube.triangles) {
    const int base = static_cast<int>(unwelded.vertices.size());
    for (int k = 0; k < 3; ++k) unwelded.vertices.push_back(cube.vertices[t[k]]);
    unwelded.triangles.push_back({base, base + 1, base + 2});
  }
  CHECK(isClosedMesh(unwelded));
}

TEST_CASE("the winding number is 1 inside a closed mesh and 0 outside, in the L's notch too", "[collision]") {
  const TriangleMesh l = loadMesh(lShapeObj(false));
  const Eigen::Vector3d low(0, 0, 0), high(2, 2, 1);
  CHECK(windingNumber(l, Eigen::Vector3d(1.6, 0.7, 0.5)) == Approx(1.0).margin(1e-12));
  CHECK(windingNumber(l, Eigen::Vector3d(0.5, 1.9, 0.5)) == Approx(1.0).margin(1e-12));
  CHECK(windingNumber(l, Eigen::Vector3d(1.5, 1.5, 0.5)) == Approx(0.0).margin(1e-12));  // the notch
  CHECK(windingNumber(l, Eigen::Vector3d(3, -1, 4)) == Approx(0.0).margin(1e-12));
  CHECK(insideClosedMesh(l, low, high, Eigen::Vector3d(1.6, 0.7, 0.5)));
  CHECK_FALSE(insideClosedMesh(l, low, high, Eigen::Vector3d(1.5, 1.5, 0.5)));
  CHECK_FALSE(insideClosedMesh(l, low, high, Eigen::Vector3d(2.5, 0.5, 0.5)));
}

TEST_CASE("a flat mesh has no hull: the error says why", "[collision]") {
  const std::string triangle = writeObj("triangle.obj", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {{0, 1, 2}});
  REQUIRE_THROWS_WITH(convexHull(loadMesh(triangle)),
                      "its convex hull cannot be made, the vertices span no volume (3 vertices)");
  const std::string flat_box = writeObj("flat.obj", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}},
                                        {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
  REQUIRE_THROWS_WITH(convexHull(loadMesh(flat_box)),
                      Catch::StartsWith("its convex hull cannot be made, the vertices span no volume (QH6154 "));
  // Through the configuration: the obstacle named, the file, the reason and what to do.
  World world;
  world.obstacles = loadObstacles({"{name: plate, type: mesh, file: flat.obj, hull: true}"}, tempDir());
  const auto robot = test::loadRobot("panda/panda.urdf");
  try {
    makeMap(robot, world, "{self_collision: false}");
    FAIL("no error");
  } catch (const ParameterError& error) {
    CHECK_THAT(std::string(error.what()),
               Catch::StartsWith("obstacle 'plate': mesh file '" + tempDir() + "/flat.obj': its convex hull cannot be "
                                 "made, the vertices span no volume (QH6154 "));
    CHECK(error.note() == "set hull: false to collide with its triangles");
  }
}

TEST_CASE("a sphere against a cube as a hull and as a closed mesh: apart, touching, cutting, centre inside, wholly inside", "[collision]") {
  // The 0.1 m cube (faces at ±0.05 m) turned and moved; the sphere's centre at (x, y, z) of the cube's frame. Every
  // answer by hand: the nearest face is +x; d = signed centre distance − r, n = +x of the cube (from B, the cube,
  // towards A, the sphere; the other way round when the cube is A).
  const Eigen::Vector3d t(0.2, 0.1, -0.3);
  const Pose cube_pose{turn(), t};
  const Eigen::Vector3d out = turn() * Eigen::Vector3d::UnitX();
  struct Case {
    const char* what;
    Eigen::Vector3d centre;
    double radius, distance;
  };
  const Case cases[] = {{"apart", {0.13, 0.01, 0.02}, 0.05, 0.03},
                        {"touching", {0.10, 0.01, 0.02}, 0.05, 0.0},
                        {"cutting the face", {0.08, 0.01, 0.02}, 0.05, -0.02},
                        {"centre inside", {0.03, 0.01, 0.02}, 0.05, -0.07},
                        {"wholly inside", {0.025, 0.01, 0.0}, 0.01, -0.035}};
  for (const bool hull : {true, false}) {
    const Shape cube = solidShape(cubeObj(0.05, false), hull);
    REQUIRE(cube.closed == !hull);
    const FclObject fcl_cube(cube);
    for (const auto& c : cases) {
      const FclObject sphere(sphereShape(c.radius));
      const Pose at{Eigen::Matrix3d::Identity(), turn() * c.centre + t};
      INFO((hull ? "hull, " : "mesh, ") << c.what);
      const PairGeometry g = fclPair(sphere, at, fcl_cube, cube_pose);
      CHECK(g.distance == Approx(c.distance).margin(1e-9));
      CHECK((g.normal - out).norm() < 1e-9);
      const Eigen::Vector3d face_point = turn() * Eigen::Vector3d(0.05, c.centre.y(), c.centre.z()) + t;
      CHECK((g.witness_b - face_point).norm() < 1e-9);
      CHECK((g.witness_a - (at.t - c.radius * out)).norm() < 1e-9);
      const PairGeometry swapped = fclPair(fcl_cube, cube_pose, sphere, at);
      CHECK(swapped.distance == Approx(c.distance).margin(1e-9));
      CHECK((swapped.normal + out).norm() < 1e-9);
      CHECK((swapped.witness_a - face_point).norm() < 1e-9);
    }
  }
}

TEST_CASE("inside the closed L-shaped mesh and inside its hull: depths and directions by hand", "[collision]") {
  // The L {[0,2]×[0,1] ∪ [0,1]×[0,2]} × [0,1] m. Its hull adds the notch: the face x + y = 3.
  const Eigen::Vector3d t(-0.4, 0.3, 0.1);
  const Pose l_pose{turn(), t};
  auto world = [&](const Eigen::Vector3d& p) { return Pose{Eigen::Matrix3d::Identity(), turn() * p + t}; };
  auto direction = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(turn() * v.normalized()); };
  const FclObject mesh(solidShape(lShapeObj(false), false)), hull(solidShape(lShapeObj(false), true));
  const FclObject open(solidShape(lShapeObj(true), false));
  const FclObject sphere(sphereShape(0.1));
  Shape box_shape;
  box_shape.kind = Shape::Kind::Box, box_shape.half_size = Eigen::Vector3d::Constant(0.05);
  computeBound(box_shape);
  const FclObject box(box_shape);
  const Pose box_at{turn(), turn() * Eigen::Vector3d(1.6, 0.7, 0.5) + t};  // aligned with the L
  SECTION("a sphere in the lower arm: 0.3 m below the face y = 1 of the mesh, 0.4 m inside the hull's face x = 2") {
    const PairGeometry in_mesh = fclPair(sphere, world({1.6, 0.7, 0.5}), mesh, l_pose);
    CHECK(in_mesh.distance == Approx(-0.4).margin(1e-9));
    CHECK((in_mesh.normal - direction({0, 1, 0})).norm() < 1e-9);
    const PairGeometry in_hull = fclPair(sphere, world({1.6, 0.7, 0.5}), hull, l_pose);
    CHECK(in_hull.distance == Approx(-0.5).margin(1e-9));
    CHECK((in_hull.normal - direction({1, 0, 0})).norm() < 1e-9);
  }
  SECTION("a sphere in the notch: 0.3 m from the mesh's face x = 1, inside the hull by (3 − 2.75)/√2") {
    const PairGeometry in_notch = fclPair(sphere, world({1.3, 1.45, 0.5}), mesh, l_pose);
    CHECK(in_notch.distance == Approx(0.2).margin(1e-9));
    CHECK((in_notch.normal - direction({1, 0, 0})).norm() < 1e-9);
    const PairGeometry in_hull = fclPair(sphere, world({1.3, 1.45, 0.5}), hull, l_pose);
    CHECK(in_hull.distance == Approx(-0.25 / std::sqrt(2.0) - 0.1).margin(1e-9));
    CHECK((in_hull.normal - direction({1, 1, 0})).norm() < 1e-9);
  }
  SECTION("a box wholly inside the mesh: minus its 0.25 m gap to the face y = 1, pushed towards it") {
    for (const bool box_first : {true, false}) {
      const PairGeometry g = box_first ? fclPair(box, box_at, mesh, l_pose) : fclPair(mesh, l_pose, box, box_at);
      INFO((box_first ? "box first" : "mesh first"));
      CHECK(g.distance == Approx(-0.25).margin(1e-9));
      CHECK((g.normal - (box_first ? 1.0 : -1.0) * direction({0, 1, 0})).norm() < 1e-9);
    }
  }
  SECTION("the same box in the hull: EPA's depth 0.45 m through the face x = 2") {
    const PairGeometry g = fclPair(box, box_at, hull, l_pose);
    CHECK(g.distance == Approx(-0.45).margin(1e-6));
    CHECK((g.normal - direction({1, 0, 0})).norm() < 1e-6);
  }
  SECTION("an open mesh has no inside: the box and the sphere read their gaps to its surface as distances") {
    const PairGeometry g = fclPair(box, box_at, open, l_pose);
    CHECK(g.distance == Approx(0.25).margin(1e-9));
    CHECK((g.normal + direction({0, 1, 0})).norm() < 1e-9);
    const PairGeometry s = fclPair(sphere, world({1.6, 0.7, 0.5}), open, l_pose);
    CHECK(s.distance == Approx(0.2).margin(1e-9));
  }
}

TEST_CASE("hull and closed-mesh queries allocate nothing", "[collision]") {
  const std::vector<Shape> solids = {solidShape(cubeObj(0.05, false), true), solidShape(lShapeObj(false), true),
                                     solidShape(lShapeObj(false), false), solidShape(lShapeObj(true), false)};
  Shape capsule, box, cylinder;
  capsule.kind = Shape::Kind::Capsule, capsule.radius = 0.04, capsule.half_length = 0.06;
  box.kind = Shape::Kind::Box, box.half_size = Eigen::Vector3d(0.05, 0.06, 0.07);
  cylinder.kind = Shape::Kind::Cylinder, cylinder.radius = 0.05, cylinder.half_length = 0.1;
  std::vector<Shape> others = {sphereShape(0.05), capsule, box, cylinder, solids[0], solids[1]};
  for (auto& o : others) computeBound(o);
  FclScratch scratch;
  PairGeometry g;
  for (const Shape& solid : solids)
    for (const Shape& other : others) {
      const FclObject a(solid), b(other);
      // Inside the L's lower arm (or the cube), cutting its surface, and 0.3 m off it.
      for (const Eigen::Vector3d& p : {Eigen::Vector3d(1.6, 0.7, 0.5), Eigen::Vector3d(2.0, 0.5, 0.5),
                                       Eigen::Vector3d(0.0, 0.0, 0.02), Eigen::Vector3d(2.3, 0.5, 0.5)}) {
        const Pose pa{turn(), Eigen::Vector3d::Zero()}, pb{Eigen::Matrix3d::Identity(), turn() * p};
        fclDistance(a, pa, b, pb, scratch, g);  // warm-up
        test::startCountingAllocations();
        for (int k = 0; k < 20; ++k) {
          fclDistance(a, pa, b, pb, scratch, g);
          fclDistance(b, pb, a, pa, scratch, g);
        }
        const std::size_t allocations = test::stopCountingAllocations();
        INFO("at " << p.transpose() << ": " << allocations << " allocations");
        CHECK(allocations == 0);
      }
    }
}

TEST_CASE("map/collision J against finite differences: spheres, boxes and capsules in and near hulls and a closed L", "[collision]") {
  // The body on the Panda's last link; each trial places the obstacle relative to the body at that trial's q: the
  // cube as a hull around a sphere (its nearest face nearer by 8 mm than the next), the cube as a hull 0.25 m away,
  // the closed L (scaled 0.5) around the body, wholly inside it (the face x = 1 nearest, 0.2 m from the centre).
  const auto robot = test::loadRobot("panda/panda.urdf");
  const std::string cube = cubeObj(0.05, false), l = lShapeObj(false);
  std::mt19937 rng(17);
  const Eigen::Vector3d rpy(0.4, 0.3, 0.2);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX())).toRotationMatrix();
  struct Placement {
    const char* what;
    std::string extra;
    Eigen::Vector3d body_in_obstacle;  ///< the body's centre in the obstacle's frame (m)
    bool sphere_only;                  ///< the other bodies are larger than the cube
  };
  const Placement placements[] = {
      {"inside the cube's hull", ", file: " + cube + ", hull: true", {0.012, 0.004, 0.0}, true},
      {"off the cube's hull", ", file: " + cube + ", hull: true", {0.25, 0.03, -0.02}, false},
      {"inside the closed L", ", file: " + l + ", scale: [0.5, 0.5, 0.5]", {0.8, 0.22, 0.25}, false}};
  for (auto shape : {CollisionBody::Shape::Sphere, CollisionBody::Shape::Box, CollisionBody::Shape::Capsule})
    for (const auto& placement : placements) {
      if (shape != CollisionBody::Shape::Sphere && placement.sphere_only) continue;
      const CollisionBody b = body(shape, "panda_link7", *robot,
                                   Pose{Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                                        Eigen::Vector3d(0.01, 0.02, 0.05)});
      for (int trial = 0; trial < 3; ++trial) {
        Eigen::VectorXd q = readyPose();
        for (int i = 0; i < 7; ++i) q[i] += std::uniform_real_distribution<double>(-0.03, 0.03)(rng);
        Kinematics kin(*robot);
        kin.update(q, Eigen::VectorXd::Zero(robot->nv()));
        const Eigen::Vector3d centre = (kin.linkPose(b.link) * b.origin).t;
        World world;
        world.has_robot_bodies = true;
        world.robot_bodies = {b};
        world.obstacles = {obstacle("mesh", centre - R * placement.body_in_obstacle, rpy, placement.extra)};
        const auto map = makeMap(robot, world, "{influence_radius: 1.0, self_collision: false}");
        REQUIRE(map->pairs().size() == 1);
        const Eigen::VectorXd v = test::randomVelocity(*robot, rng, 0.5);
        const auto result = test::checkMapOnRobot(*map, *robot, q, v, 1e-4);
        INFO(collisionShapeName(shape) << " " << placement.what << ": " << result.describe());
        CHECK(result.evaluated);
        CHECK(result.velocity_error < 1e-12);
        CHECK(map->obstacles()[0].shape.kind == Shape::Kind::Mesh);
        CHECK(result.jacobian_error < 2e-3);
      }
    }
}

TEST_CASE("meshes: hull makes the robot's mesh bodies hulls, and a mesh obstacle's hull key its own", "[collision]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  World world;
  world.has_robot_bodies = true;
  world.robot_bodies = {body(CollisionBody::Shape::Mesh, "panda_link7", *robot)};
  world.obstacles = loadObstacles({"{name: cube, type: mesh, file: " + cubeObj(0.05, false) + ", position: [2, 0, 0]}",
                                   "{name: cube_hull, type: mesh, file: " + cubeObj(0.05, false) +
                                       ", position: [0, 2, 0], hull: true}"});
  const auto as_meshes = makeMap(robot, world, "{self_collision: false}");
  const auto as_hulls = makeMap(robot, world, "{self_collision: false, meshes: hull}");
  REQUIRE(as_meshes->bodies().size() == 1);
  CHECK(as_meshes->bodies()[0].shape.hull == nullptr);
  CHECK(as_meshes->bodies()[0].shape.closed);  // the degenerate cube is closed once its zero-area triangles are gone
  REQUIRE(as_hulls->bodies()[0].shape.hull != nullptr);
  CHECK(as_hulls->bodies()[0].shape.hull->vertices.size() == 8);
  for (const auto& map : {as_meshes, as_hulls}) {
    REQUIRE(map->obstacles().size() == 2);
    CHECK(map->obstacles()[0].shape.hull == nullptr);
    CHECK(map->obstacles()[1].shape.hull != nullptr);
  }
  REQUIRE_THROWS_WITH(makeMap(robot, world, "{meshes: convex}"), Catch::Contains("meshes"));
}
