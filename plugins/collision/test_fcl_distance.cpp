// fcl_distance.cpp and geometry.cpp without the map: exact distances against FCL, fclDistance against FCL's own
// top-level calls, FCL overlaps of known geometry, a sphere against a mesh, no allocation per FCL query.
#include <cmath>
#include <iomanip>
#include <random>

#include <catch2/catch.hpp>

#include "fcl_distance.hpp"
#include "support/allocation_counter.hpp"
#include "test_helpers.hpp"

using namespace rmpkit;
using namespace rmpkit::collision;
using namespace rmpkit::collision::test_helpers;

TEST_CASE("exact distances agree with FCL for every pair of primitives", "[collision]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto robot = test::loadRobot("panda/panda.urdf");
  FclScratch scratch;
  int compared = 0;
  for (auto shape_a : {CollisionBody::Shape::Sphere, CollisionBody::Shape::Capsule})
    for (const std::string type : {"sphere", "capsule", "box"})
      for (int trial = 0; trial < 20; ++trial) {
        const Pose pa{(Eigen::AngleAxisd(3 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), 1).normalized())).toRotationMatrix(),
                      Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 0.1};
        const ObstacleConfig o = obstacle(type, Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 0.15,
                                          Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 3);
        CollisionBody b = body(shape_a, "panda_link7", *robot);
        Shape sa;
        sa.kind = shape_a == CollisionBody::Shape::Sphere ? Shape::Kind::Sphere : Shape::Kind::Capsule;
        sa.radius = b.radius;
        sa.half_length = 0.5 * b.length;
        computeBound(sa);
        Shape sb;
        sb.kind = type == "sphere" ? Shape::Kind::Sphere : type == "capsule" ? Shape::Kind::Capsule : Shape::Kind::Box;
        sb.radius = type == "sphere" ? 0.05 : 0.03;
        sb.half_length = 0.075;
        sb.half_size = Eigen::Vector3d(0.05, 0.07, 0.04);
        computeBound(sb);
        PairGeometry exact, by_fcl;
        distance(sa, pa, sb, o.pose, exact);
        FclObject fa(sa), fb(sb);
        fclDistance(fa, pa, fb, o.pose, scratch, by_fcl);
        if (exact.distance <= 1e-4) continue;  // FCL's penetration depths are not comparable
        INFO(kindName(sa.kind) << " vs " << type << " trial " << trial);
        CHECK(std::abs(exact.distance - by_fcl.distance) < 1e-6);
        CHECK((exact.witness_a - by_fcl.witness_a).norm() < 1e-3);
        CHECK(std::abs(exact.normal.dot(by_fcl.normal) - 1.0) < 1e-4);
        ++compared;
      }
  CHECK(compared > 60);
}

namespace {
/// The shapes that reach FCL: the four primitives, the cube OBJ (half size 5 cm) and the wedge STL.
std::vector<std::pair<std::string, Shape>> fclShapes() {
  std::vector<std::pair<std::string, Shape>> shapes;
  Shape s;
  s.kind = Shape::Kind::Sphere, s.radius = 0.05;
  shapes.emplace_back("sphere", s);
  s = Shape(), s.kind = Shape::Kind::Capsule, s.radius = 0.04, s.half_length = 0.06;
  shapes.emplace_back("capsule", s);
  s = Shape(), s.kind = Shape::Kind::Cylinder, s.radius = 0.05, s.half_length = 0.1;
  shapes.emplace_back("cylinder", s);
  s = Shape(), s.kind = Shape::Kind::Box, s.half_size = Eigen::Vector3d(0.05, 0.06, 0.07);
  shapes.emplace_back("box", s);
  s = Shape(), s.kind = Shape::Kind::Mesh, s.mesh = std::make_shared<const TriangleMesh>(loadMesh(cubeObj(0.05, false)));
  shapes.emplace_back("cube mesh", s);
  s.mesh = std::make_shared<const TriangleMesh>(loadMesh(test::sourcePath("configs/examples/meshes/wedge.stl")));
  shapes.emplace_back("wedge mesh", s);
  for (auto& [name, shape] : shapes) computeBound(shape);
  return shapes;
}
}  // namespace

namespace {
/// One side of a compared pair: its name, shape and FCL object.
struct Side {
  const std::string& name;
  const Shape& shape;
  const FclObject& fcl;
};

/// Tallies of fclDistance against fclDistanceReference over random poses.
struct Tally {
  int separated = 0, overlapping = 0, skipped = 0, bit_identical = 0, by_centre = 0;
};

/// A sphere that cuts a mesh's surface or lies in it (its centre, a 1 µm probe, within the 0.05 m radius): not
/// comparable with FCL's sphere there, and fclDistance must report the overlap, the centre's signed distance minus
/// the radius. True if the pose was such a one (checked and tallied as skipped).
bool sphereCutsMesh(const Side& a, const Pose& pa, const Side& b, const Pose& pb, int trial, FclScratch& scratch,
                    FclScratch& reference_scratch, Tally& tally) {
  const bool mesh = a.shape.kind == Shape::Kind::Mesh || b.shape.kind == Shape::Kind::Mesh;
  if (!mesh || (a.shape.kind != Shape::Kind::Sphere && b.shape.kind != Shape::Kind::Sphere)) return false;
  // A sphere that cuts a mesh's surface: FCL 0.7's sphere-triangle distance returns false without
  // setting the distance or the points, which its mesh traversal then reads (uninitialised, either way).
  Shape point;
  point.kind = Shape::Kind::Sphere, point.radius = 1e-6;
  computeBound(point);
  const FclObject probe(point);
  const bool sphere_a = a.shape.kind == Shape::Kind::Sphere;
  PairGeometry centre;
  fclDistanceReference(probe, sphere_a ? pa : pb, sphere_a ? b.fcl : a.fcl, sphere_a ? pb : pa, reference_scratch, centre);
  if (!(centre.distance + point.radius < 0.05 + 1e-6)) return false;
  // Not comparable with FCL here; fclDistance goes by the centre and must report the overlap.
  PairGeometry g;
  g.normal = Eigen::Vector3d::UnitY();
  const bool ok = fclDistance(a.fcl, pa, b.fcl, pb, scratch, g);
  INFO(a.name << " vs " << b.name << " trial " << trial << ": centre " << centre.distance + point.radius
              << " m from the mesh");
  CHECK(ok);
  CHECK(g.distance == Approx(centre.distance + point.radius - 0.05).margin(1e-12));
  CHECK(g.distance < 0.0);
  ++tally.skipped;
  return true;
}

/// fclDistance against fclDistanceReference at one pose: whether they agree (bit for bit but with a mesh, 1e-12 m).
bool sameAsReference(const Side& a, const Pose& pa, const Side& b, const Pose& pb, int trial, FclScratch& scratch,
                     FclScratch& reference_scratch, Tally& tally) {
  const bool mesh = a.shape.kind == Shape::Kind::Mesh || b.shape.kind == Shape::Kind::Mesh;
  PairGeometry g, r;
  g.normal = r.normal = Eigen::Vector3d::UnitY();
  const bool ok = fclDistance(a.fcl, pa, b.fcl, pb, scratch, g);
  const bool ok_reference = fclDistanceReference(a.fcl, pa, b.fcl, pb, reference_scratch, r);
  (!mesh && r.witness_a == r.witness_b ? tally.overlapping : tally.separated) += 1;
  // Bit for bit, but with a mesh FCL fits the primitive's bounding volume in the world frame where here it is
  // fitted once in the primitive's frame and moved: the traversal can then meet the nearest of two
  // triangles that share the nearest point in another order (the points differ in the last bits).
  const double tolerance = mesh ? 1e-12 : 0.0;
  const bool same = ok == ok_reference && std::abs(g.distance - r.distance) <= tolerance &&
                    (g.witness_a - r.witness_a).lpNorm<Eigen::Infinity>() <= tolerance &&
                    (g.witness_b - r.witness_b).lpNorm<Eigen::Infinity>() <= tolerance &&
                    (g.normal - r.normal).lpNorm<Eigen::Infinity>() <= tolerance &&
                    (g.c_a - r.c_a).lpNorm<Eigen::Infinity>() <= tolerance &&
                    (g.c_b - r.c_b).lpNorm<Eigen::Infinity>() <= tolerance;
  // A sphere against a mesh goes by its centre here (fcl_distance.cpp), another computation than FCL's: equal
  // within the tolerance, not bit for bit. Every other pair runs FCL's own algorithm.
  const bool by_centre = mesh && (a.shape.kind == Shape::Kind::Sphere || b.shape.kind == Shape::Kind::Sphere);
  if (!by_centre)
    tally.bit_identical += g.distance == r.distance && g.witness_a == r.witness_a && g.witness_b == r.witness_b &&
                           g.normal == r.normal;
  else
    ++tally.by_centre;
  if (!same)
    UNSCOPED_INFO(std::setprecision(17) << a.name << " vs " << b.name << " trial " << trial << ": d " << g.distance
                                        << " vs " << r.distance << "\n witness_a " << g.witness_a.transpose()
                                        << "\n        vs " << r.witness_a.transpose() << "\n witness_b "
                                        << g.witness_b.transpose() << "\n        vs " << r.witness_b.transpose()
                                        << "\n normal " << g.normal.transpose() << " vs " << r.normal.transpose());
  return same;
}
}  // namespace

TEST_CASE("fclDistance gives the answers of FCL's own fcl::distance and fcl::collide", "[collision]") {
  // fclDistance calls FCL's traversal and narrow-phase routines itself so as not to allocate
  // (fcl_distance.cpp); fclDistanceReference makes the top-level calls. Random poses, separated and overlapping.
  const auto shapes = fclShapes();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), gap(0.0, 0.25);
  FclScratch scratch, reference_scratch;
  Tally tally;
  for (const auto& [name_a, shape_a] : shapes)
    for (const auto& [name_b, shape_b] : shapes) {
      const FclObject a(shape_a), b(shape_b);
      const Side side_a{name_a, shape_a, a}, side_b{name_b, shape_b, b};
      int differing = 0;
      for (int trial = 0; trial < 200; ++trial) {
        auto rotation = [&] {
          return Eigen::AngleAxisd(3 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized()).toRotationMatrix();
        };
        const Pose pa{rotation(), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 0.05};
        const Pose pb{rotation(), pa.t + Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized() * gap(rng)};
        if (sphereCutsMesh(side_a, pa, side_b, pb, trial, scratch, reference_scratch, tally)) continue;
        if (!sameAsReference(side_a, pa, side_b, pb, trial, scratch, reference_scratch, tally)) ++differing;
      }
      INFO(name_a << " vs " << name_b);
      CHECK(differing == 0);
    }
  INFO(tally.separated << " separated, " << tally.overlapping << " overlapping primitives, " << tally.skipped
                       << " skipped, " << tally.bit_identical << " bit for bit, " << tally.by_centre
                       << " spheres against meshes by the centre");
  CHECK(tally.separated > 4000);
  CHECK(tally.overlapping > 1000);
  CHECK(tally.by_centre > 300);
  CHECK(tally.bit_identical >= tally.separated + tally.overlapping - tally.by_centre - 10);
}

TEST_CASE("overlapping FCL pairs read as overlaps, with the world-frame normal, in any orientation", "[collision]") {
  // A cylinder (r 0.1 m, half length 0.2 m, axis along the box's z) whose side cuts 0.05 m into the +x face of a
  // 1 m cube: the signed distance is -0.05 m and n points from the cube to the cylinder (+x of the cube's frame).
  // Then the whole scene turned and moved. Cylinder-box goes through FCL's GJK/EPA, which in FCL 0.7 reports the
  // depth with the wrong sign and the normal in the first shape's frame; sphere-box has its own routine.
  Shape cylinder, box, sphere;
  cylinder.kind = Shape::Kind::Cylinder, cylinder.radius = 0.1, cylinder.half_length = 0.2;
  box.kind = Shape::Kind::Box, box.half_size = Eigen::Vector3d::Constant(0.5);
  sphere.kind = Shape::Kind::Sphere, sphere.radius = 0.1;
  for (Shape* shape : {&cylinder, &box, &sphere}) computeBound(*shape);
  const FclObject fcl_cylinder(cylinder), fcl_box(box), fcl_sphere(sphere);
  FclScratch scratch;
  const Eigen::Matrix3d turns[] = {Eigen::Matrix3d::Identity(),
                                   Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                                   Eigen::AngleAxisd(-1.1, Eigen::Vector3d(-3, 1, 0.5).normalized()).toRotationMatrix()};
  for (const Eigen::Matrix3d& R : turns) {
    const Eigen::Vector3d t(0.3, -0.2, 0.7);
    const Pose box_pose{R, t}, inside_pose{R, R * Eigen::Vector3d(0.55, 0, 0) + t};
    const Eigen::Vector3d outward = R * Eigen::Vector3d::UnitX();
    INFO("turn\n" << R);
    for (const FclObject* body : {&fcl_cylinder, &fcl_sphere}) {
      INFO((body == &fcl_cylinder ? "cylinder" : "sphere") << " against the box");
      PairGeometry g;
      REQUIRE(fclDistance(*body, inside_pose, fcl_box, box_pose, scratch, g));
      CHECK(g.distance == Approx(-0.05).margin(1e-5));
      CHECK((g.normal - outward).norm() < 1e-5);
      PairGeometry swapped;  // the same pair the other way round: n from the body to the box
      REQUIRE(fclDistance(fcl_box, box_pose, *body, inside_pose, scratch, swapped));
      CHECK(swapped.distance == Approx(-0.05).margin(1e-5));
      CHECK((swapped.normal + outward).norm() < 1e-5);
    }
  }
}

TEST_CASE("a sphere against a mesh: the centre's distance minus the radius, cutting the surface too", "[collision]") {
  // The 0.1 m cube mesh (faces at ±0.05 m) and a sphere of radius 0.05 m off its +x face, in the mesh's frame, then
  // the scene turned and moved. FCL 0.7's sphere-triangle routine leaves the distance unset where the sphere cuts a
  // triangle; the random poses of the comparison test above catch that.
  const auto shapes = fclShapes();
  const Shape& sphere = shapes[0].second;
  const Shape& cube = shapes[4].second;
  REQUIRE(shapes[4].first == "cube mesh");
  const FclObject fcl_sphere(sphere), fcl_cube(cube);
  FclScratch scratch;
  const std::vector<Eigen::Matrix3d> turns{Eigen::Matrix3d::Identity(),
                                          Eigen::AngleAxisd(1.3, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix()};
  for (const Eigen::Matrix3d& R : turns) {
    const Eigen::Vector3d t(0.2, 0.1, -0.3);
    const Pose cube_pose{R, t};
    auto at = [&](double x) { return Pose{Eigen::Matrix3d::Identity(), R * Eigen::Vector3d(x, 0.01, 0.02) + t}; };
    INFO("turn\n" << R);
    SECTION("apart: 0.03 m, witnesses on the face and on the sphere, n from the sphere to the cube") {
      PairGeometry g;
      g.normal = Eigen::Vector3d::UnitY();
      REQUIRE(fclDistance(fcl_cube, cube_pose, fcl_sphere, at(0.13), scratch, g));
      CHECK(g.distance == Approx(0.03).margin(1e-12));
      CHECK((g.witness_a - (R * Eigen::Vector3d(0.05, 0.01, 0.02) + t)).norm() < 1e-12);
      CHECK((g.witness_b - (R * Eigen::Vector3d(0.08, 0.01, 0.02) + t)).norm() < 1e-12);
      CHECK((g.normal + R * Eigen::Vector3d::UnitX()).norm() < 1e-12);  // from B (the sphere) towards A (the cube)
      PairGeometry swapped;
      swapped.normal = Eigen::Vector3d::UnitY();
      REQUIRE(fclDistance(fcl_sphere, at(0.13), fcl_cube, cube_pose, scratch, swapped));
      CHECK(swapped.distance == Approx(0.03).margin(1e-12));
      CHECK((swapped.witness_a - g.witness_b).norm() < 1e-12);
      CHECK((swapped.normal - R * Eigen::Vector3d::UnitX()).norm() < 1e-12);
    }
    SECTION("cutting the face (centre 0.03 m outside): an overlap of 0.02 m, n out of the face") {
      for (const bool sphere_first : {false, true}) {
        PairGeometry g;
        g.normal = Eigen::Vector3d::UnitY();
        const bool usable = sphere_first ? fclDistance(fcl_sphere, at(0.08), fcl_cube, cube_pose, scratch, g)
                                         : fclDistance(fcl_cube, cube_pose, fcl_sphere, at(0.08), scratch, g);
        CHECK(usable);
        CHECK(g.distance == Approx(-0.02).margin(1e-12));
        CHECK((g.normal - (sphere_first ? 1.0 : -1.0) * (R * Eigen::Vector3d::UnitX())).norm() < 1e-12);
      }
    }
  }
}

TEST_CASE("FCL queries allocate nothing: every pair kind, separated and overlapping", "[collision]") {
  // Before fcl_distance.cpp called FCL's lower-level routines: 2 allocations per primitive-mesh query (computeBV
  // of the primitive), 1 to 3 per overlapping primitive query (fcl::collide's contact vector, EPA's stores).
  const auto shapes = fclShapes();
  FclScratch scratch;
  PairGeometry g;
  // y's bounding-sphere centre `offset` along x from x's.
  auto count = [&](const Shape& sx, const FclObject& x, const Shape& sy, const FclObject& y, double offset) {
    const Pose px{Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix(), Eigen::Vector3d::Zero()};
    Pose py{Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix(), Eigen::Vector3d::Zero()};
    py.t = px.transformPoint(sx.bound_center) - py.R * sy.bound_center + Eigen::Vector3d(offset, 0.0, 0.0);
    fclDistance(x, px, y, py, scratch, g);  // warm-up
    test::startCountingAllocations();
    for (int k = 0; k < 100; ++k) fclDistance(x, px, y, py, scratch, g);
    return test::stopCountingAllocations();
  };
  int overlaps = 0;
  for (const auto& [name_a, shape_a] : shapes)
    for (const auto& [name_b, shape_b] : shapes) {
      const FclObject a(shape_a), b(shape_b);
      // Separated: bounding spheres 5 cm apart; overlapping: their centres 5 cm apart.
      const double apart = shape_a.bound_radius + shape_b.bound_radius + 0.05;
      const bool sphere_mesh = (shape_a.kind == Shape::Kind::Sphere && shape_b.kind == Shape::Kind::Mesh) ||
                               (shape_a.kind == Shape::Kind::Mesh && shape_b.kind == Shape::Kind::Sphere);
      for (const bool overlap : {false, true}) {
        const std::size_t allocations = count(shape_a, a, shape_b, b, overlap ? 0.05 : apart);
        overlaps += overlap && g.witness_a == g.witness_b;  // the collision query's one contact point
        INFO(name_a << " vs " << name_b << (overlap ? ", overlapping" : ", separated") << " (d = " << g.distance
                    << "): " << allocations << " allocations in 100 queries");
        // A sphere against a mesh goes by its centre: its overlap is a negative distance with two witnesses.
        CHECK((overlap ? g.distance <= 0.0 || g.witness_a == g.witness_b : g.distance > 0.04));
        if (overlap && sphere_mesh) CHECK(g.distance < 0.0);
        CHECK(allocations == 0);
      }
    }
  // Every pair of primitives but box-box went to the collision query (a mesh pair does not; two boxes, as
  // polytopes, go by the separating-axis test: two witnesses d n apart).
  CHECK(overlaps == 15);
}

