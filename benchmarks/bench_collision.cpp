// Collision avoidance costs (issues #5 and #7), every tree built from YAML through the framework's loader:
//  - per pair, for every kind of pair (robot body sphere, capsule, box, cylinder, mesh against obstacle sphere,
//    capsule, box, cylinder, plane, mesh): map/collision's evaluate() on a one-body floating probe with 8 obstacles
//    of the kind around it, all within the influence radius, none overlapping; time per pair = time / 8;
//  - the collision step (map/collision + rmp/collision_avoidance) on the Panda in cluttered rooms of 0 to 500
//    obstacles, culling on and off;
//  - issue #5's rows: worlds of 0, 10 and 20 obstacles in the arm's workspace, URDF cylinders as capsules or as
//    cylinders (FCL), a world beyond the radius, and a full reaching step;
//  - meshes against their convex hulls (#25): a probe body among 8 closed meshes, each as triangles and as its hull
//    (hull: true), apart; and a sphere inside one of them. Two meshes: a UV sphere (every vertex on the hull: the
//    hull's worst case) and a cube whose faces are n × n grids (as CAD exports of flat faces: its hull has 8 vertices).
#include <cmath>
#include <random>
#include <sstream>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "rmpkit/capabilities.hpp"

using namespace rmpkit;

namespace {

/// Collision-body and obstacle kinds of the pair grid, with their sizes (m).
const char* const kBodyKinds[] = {"sphere", "capsule", "box", "cylinder", "mesh"};
const char* const kObstacleKinds[] = {"sphere", "capsule", "box", "cylinder", "plane", "mesh"};

/// The shape's size keys as YAML (sphere r 0.05; capsule and cylinder r 0.04, length 0.12; box 0.1 × 0.08 × 0.06).
std::string shapeSize(const std::string& kind) {
  if (kind == "sphere") return "radius: 0.05";
  if (kind == "capsule" || kind == "cylinder") return "radius: 0.04, length: 0.12";
  if (kind == "box") return "size: [0.1, 0.08, 0.06]";
  return "";
}

/// The wedge mesh (configs/examples/meshes/wedge.stl, 0.16 × 0.12 × 0.1 m from a corner) and its centre.
const Eigen::Vector3d kWedgeCentre(0.08, 0.06, 0.05);

/// A one-link robot whose single collision body is of the kind, on a floating base (the body's centre at the
/// link origin), the 8 obstacles of a kind around it, and map/collision below the root.
std::string probeConfig(const std::string& body, const std::string& obstacle) {
  std::ostringstream urdf;
  urdf << "<?xml version=\"1.0\"?>\n<robot name=\"probe\">\n  <link name=\"probe\">\n"
       << "    <inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>\n";
  if (body == "mesh")
    urdf << "    <collision><origin xyz=\"" << -kWedgeCentre.x() << " " << -kWedgeCentre.y() << " " << -kWedgeCentre.z()
         << "\"/><geometry><mesh filename=\"" << bench::sourcePath("configs/examples/meshes/wedge.stl")
         << "\"/></geometry></collision>\n";
  urdf << "  </link>\n</robot>\n";
  const std::string urdf_path = bench::writeTemporaryFile("probe_" + body + ".urdf", urdf.str());

  std::ostringstream text;
  text << "robot:\n  urdf: " << urdf_path << "\n  floating_base: true\n  q0: [0, 0, 1, 1, 0, 0, 0]\n";
  if (body != "mesh") text << "  collision_bodies: {probe: [{type: " << body << ", " << shapeSize(body) << "}]}\n";
  // Centres 0.3 m from the body's along the 8 diagonals: bounding spheres apart, every distance below 0.3 m.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  text << "world:\n  obstacles:\n";
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d direction =
        Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1).normalized();
    const Eigen::Vector3d centre = Eigen::Vector3d(0, 0, 1) + 0.3 * direction;
    text << "    - {name: o" << k << ", type: " << obstacle << ", ";
    if (obstacle == "plane") {
      // The half-space below a plane 0.2 m from the body's centre, its normal towards the body.
      text << "position: " << bench::yamlVector(Eigen::Vector3d(0, 0, 1) - 0.2 * direction)
           << ", rpy: " << bench::yamlVector(bench::rpyWithZAlong(direction)) << "}\n";
    } else if (obstacle == "mesh") {
      text << "file: " << bench::sourcePath("configs/examples/meshes/wedge.stl")
           << ", position: " << bench::yamlVector(centre - kWedgeCentre) << "}\n";
    } else {
      text << shapeSize(obstacle) << ", position: " << bench::yamlVector(centre) << ", rpy: "
           << bench::yamlVector(Eigen::Vector3d(angle(rng), angle(rng), angle(rng))) << "}\n";
    }
  }
  text << "tree:\n  collision:\n    type: map/collision\n"
       << "    params: {self_collision: false, cylinders: cylinder, max_active_pairs: 8}\n"
       << "    children: {avoid: {type: rmp/collision_avoidance}}\n"
       << "simulation: {duration: 1}\n";
  return text.str();
}

/// From `rmpkit describe`'s first line of map/collision ("N pairs checked (...; E exact without FCL) ..."): E / N.
double exactShare(const MapReporting& map) {
  const std::string head = map.describe().at(0);
  const double pairs = std::stod(head);
  const std::size_t semicolon = head.find("; ");
  return semicolon == std::string::npos ? 0.0 : std::stod(head.substr(semicolon + 2)) / pairs;
}

/// Times /tree/collision's evaluate() alone at the configuration's q0 (6-DoF probe, ẏ = 0.3 each), kinematics
/// computed once outside the loop; returns the last rows x (m).
Eigen::VectorXd timeCollisionMap(benchmark::State& state, const Configuration& e) {
  const NodeId id = *e.tree->findNode("/tree/collision");
  const TaskMap& map = *e.tree->node(id).map;
  Kinematics kinematics(*e.robot);
  const Eigen::VectorXd q = e.q0, v = Eigen::VectorXd::Constant(6, 0.3);
  kinematics.update(q, v);
  auto workspace = map.createWorkspace(e.tree->parentSpace(RmpTree::root()));
  const int m = map.dim();
  Eigen::VectorXd x(m), xd(m), jdot(m);
  Eigen::MatrixXd J(m, 6);
  const TaskMapInput in{q, v, &kinematics, 0.0};
  for (auto _ : state) {
    TaskMapOutput out{x, xd, J, jdot};
    benchmark::DoNotOptimize(map.evaluate(in, out, workspace.get()));
    benchmark::DoNotOptimize(J.data());
  }
  return x;
}

/// map/collision's evaluate() alone on the probe, kinematics computed once outside the loop.
void pairCost(benchmark::State& state, const std::string& body, const std::string& obstacle) {
  const Configuration e = bench::loadConfigurationText(probeConfig(body, obstacle));
  const Eigen::VectorXd x = timeCollisionMap(state, e);
  const auto m = static_cast<int>(x.size());
  int active = 0;
  for (int r = 0; r < m; ++r) active += x[r] < 0.3 ? 1 : 0;
  state.counters["pairs_within_radius"] = active;
  state.counters["min_distance_m"] = x.minCoeff();
  state.counters["exact_share"] = exactShare(*e.tree->node(*e.tree->findNode("/tree/collision")).reporting);
  state.counters["per_pair"] = benchmark::Counter(m, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// The collision map's figures after the last step: pairs in all, pairs that reached the narrow phase, active rows.
void collisionCounters(benchmark::State& state, const Configuration& e, const TreeData& data) {
  const NodeId id = *e.tree->findNode("/tree/collision");
  const MapReporting& map = *e.tree->node(id).reporting;  // map/collision reports; found once by the tree
  StepMetric metrics[2];
  const int n = map.stepMetrics(data.workspace(id), metrics, 2);
  const std::string head = map.describe().at(0);  // "N pairs checked (...), R rows, influence radius r m"
  state.counters["pairs"] = std::stod(head);
  if (n > 0) state.counters["narrow_phase_pairs"] = metrics[0].value;
  const double radius = std::stod(head.substr(head.find("influence radius ") + 17));  // inactive rows read it
  int active = 0;
  for (Eigen::Index r = 0; r < data.x(id).size(); ++r) active += data.x(id)[r] < radius ? 1 : 0;
  state.counters["active_rows"] = active;
}

/// One tree step at the fixed Panda state.
void treeStep(benchmark::State& state, const Configuration& e) {
  TreeData data = e.tree->createData();
  const Eigen::VectorXd q = bench::pandaQ(), v = bench::pandaV();
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e.tree->step(data, q, v, t).data());
    t += 1e-3;
  }
  collisionCounters(state, e, data);
}

/// map/collision + rmp/collision_avoidance on the Panda in a room of n obstacles, culling on or off.
void roomCollisionStep(benchmark::State& state, bool culling) {
  const int n = static_cast<int>(state.range(0));
  const RobotModel panda = RobotModel::fromUrdfFile(bench::sourcePath("robots/panda/panda.urdf"));
  std::ostringstream text;
  text << "robot: {urdf: " << bench::sourcePath("robots/panda/panda.urdf") << "}\n"
       << bench::obstaclesInRoom(n, panda, bench::pandaQ()) << "tree:\n  collision:\n    type: map/collision\n"
       << "    params: {culling: " << (culling ? "true" : "false") << "}\n"
       << "    children: {avoid: {type: rmp/collision_avoidance}}\nsimulation: {duration: 1}\n";
  treeStep(state, bench::loadConfigurationText(text.str()));
}

/// Issue #5's configurations: n obstacles in the arm's workspace (far: 3 m further out), cylinders as given.
std::string nearArmConfig(int n, bool far, const std::string& cylinders, bool full) {
  const std::string world = bench::obstaclesNearArm(n, far ? 3.0 : 0.0);
  std::ostringstream text;
  text << "robot: {urdf: " << bench::sourcePath("robots/panda/panda.urdf") << "}\n" << world << "tree:\n"
       << "  collision:\n    type: map/collision\n    params: {cylinders: " << cylinders << "}\n"
       << "    children: {avoid: {type: rmp/collision_avoidance}}\n";
  if (full)
    text << "  hand:\n    type: map/link_point\n    params: {link: panda_hand_tcp}\n"
         << "    children: {reach: {type: rmp/position_target, params: {goal: [0.5, 0.2, 0.4]}}}\n"
         << "  limits: {type: rmp/joint_limits}\n"
         << "  joints: {type: map/joint_subset, children: {damping: {type: rmp/damping}}}\n";
  text << "simulation: {duration: 1}\n";
  return text.str();
}

void nearArmStep(benchmark::State& state, int n, bool far, const std::string& cylinders, bool full) {
  treeStep(state, bench::loadConfigurationText(nearArmConfig(n, far, cylinders, full)));
}

/// A closed UV sphere mesh (radius 0.1 m, `segments` around, segments / 2 rings) as an OBJ file; its triangle count.
std::string sphereMesh(int segments, int& triangles) {
  const int rings = segments / 2;
  std::ostringstream obj;
  obj << "v 0 0 0.1\n";
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double theta = M_PI * i / rings, phi = 2 * M_PI * j / segments;
      obj << "v " << 0.1 * std::sin(theta) * std::cos(phi) << " " << 0.1 * std::sin(theta) * std::sin(phi) << " "
          << 0.1 * std::cos(theta) << "\n";
    }
  obj << "v 0 0 -0.1\n";
  auto ring = [&](int i, int j) { return 2 + (i - 1) * segments + (j % segments); };  // 1-based OBJ index
  const int bottom = 2 + (rings - 1) * segments;
  triangles = 0;
  for (int j = 0; j < segments; ++j) {
    obj << "f 1 " << ring(1, j) << " " << ring(1, j + 1) << "\n";
    obj << "f " << bottom << " " << ring(rings - 1, j + 1) << " " << ring(rings - 1, j) << "\n";
    triangles += 2;
    for (int i = 1; i + 1 < rings; ++i) {
      obj << "f " << ring(i, j) << " " << ring(i + 1, j) << " " << ring(i + 1, j + 1) << "\n";
      obj << "f " << ring(i, j) << " " << ring(i + 1, j + 1) << " " << ring(i, j + 1) << "\n";
      triangles += 2;
    }
  }
  return bench::writeTemporaryFile("sphere_mesh_" + std::to_string(segments) + ".obj", obj.str());
}

/// A closed cube mesh (half size 0.1 m) whose faces are n × n grids of squares, as an OBJ file; its triangle count.
std::string gridCubeMesh(int n, int& triangles) {
  std::ostringstream obj;
  int vertex = 0;
  triangles = 0;
  auto coordinate = [n](int i) { return -0.1 + 0.2 * i / n; };  // the same bits for a vertex on every face it is on
  for (int axis = 0; axis < 3; ++axis)
    for (const int side : {-1, 1}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      const int first = vertex + 1;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          double p[3];
          p[axis] = 0.1 * side, p[u] = coordinate(i), p[w] = coordinate(j);
          obj << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
          ++vertex;
        }
      auto at = [&](int i, int j) { return first + i * (n + 1) + j; };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {  // e_u × e_w = e_axis: counter-clockwise from outside on the + side
          if (side > 0)
            obj << "f " << at(i, j) << " " << at(i + 1, j) << " " << at(i + 1, j + 1) << " " << at(i, j + 1) << "\n";
          else
            obj << "f " << at(i, j) << " " << at(i, j + 1) << " " << at(i + 1, j + 1) << " " << at(i + 1, j) << "\n";
          triangles += 2;
        }
    }
  return bench::writeTemporaryFile("grid_cube_" + std::to_string(n) + ".obj", obj.str());
}

/// map/collision's evaluate() on a one-body probe (sphere, box or capsule) among 8 meshes (shape "sphere": a UV
/// sphere of range(0) segments; "cube": a cube of range(0) × range(0) grids), as triangles or as hulls, apart (their
/// centres 0.3 m away); inside: one mesh around the probe instead (its centre 0.02 m from the probe's).
void meshOrHull(benchmark::State& state, const std::string& body, const std::string& shape, bool hull, bool inside) {
  int triangles = 0;
  const int n = static_cast<int>(state.range(0));
  const std::string mesh = shape == "sphere" ? sphereMesh(n, triangles) : gridCubeMesh(n, triangles);
  const std::string urdf = bench::writeTemporaryFile(
      "probe_solid.urdf",
      "<?xml version=\"1.0\"?>\n<robot name=\"probe\"><link name=\"probe\"><inertial><mass value=\"1\"/><inertia "
      "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link></robot>\n");
  std::ostringstream text;
  text << "robot:\n  urdf: " << urdf << "\n  floating_base: true\n  q0: [0, 0, 1, 1, 0, 0, 0]\n"
       << "  collision_bodies: {probe: [{type: " << body << ", " << shapeSize(body) << "}]}\nworld:\n  obstacles:\n";
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d direction = Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1).normalized();
    const Eigen::Vector3d centre = Eigen::Vector3d(0, 0, 1) + (inside && k == 0 ? 0.02 : 0.3) * direction;
    text << "    - {name: o" << k << ", type: mesh, file: " << mesh << ", hull: " << (hull ? "true" : "false")
         << ", position: " << bench::yamlVector(centre) << "}\n";
  }
  text << "tree:\n  collision:\n    type: map/collision\n"
       << "    params: {self_collision: false, max_active_pairs: 8}\n"
       << "    children: {avoid: {type: rmp/collision_avoidance}}\nsimulation: {duration: 1}\n";
  const Configuration e = bench::loadConfigurationText(text.str());
  const Eigen::VectorXd x = timeCollisionMap(state, e);
  const auto m = static_cast<int>(x.size());
  state.counters["triangles"] = triangles;
  state.counters["min_distance_m"] = x.minCoeff();
  state.counters["per_pair"] = benchmark::Counter(m, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// The pair grid, named pair/<body>_vs_<obstacle>.
[[maybe_unused]] const bool kPairsRegistered = [] {
  for (const char* body : kBodyKinds)
    for (const char* obstacle : kObstacleKinds)
      benchmark::RegisterBenchmark((std::string("pair/") + body + "_vs_" + obstacle).c_str(), pairCost,
                                   std::string(body), std::string(obstacle));
  return true;
}();

}  // namespace

BENCHMARK_CAPTURE(roomCollisionStep, culling_on, true)->ArgName("obstacles")->Arg(0)->Arg(10)->Arg(50)->Arg(100)->Arg(500);
BENCHMARK_CAPTURE(roomCollisionStep, culling_off, false)->ArgName("obstacles")->Arg(0)->Arg(10)->Arg(50)->Arg(100)->Arg(500);

BENCHMARK_CAPTURE(meshOrHull, sphere_vs_sphere_mesh, std::string("sphere"), std::string("sphere"), false, false)->Arg(8)->Arg(32)->Arg(128);
BENCHMARK_CAPTURE(meshOrHull, sphere_vs_sphere_hull, std::string("sphere"), std::string("sphere"), true, false)->Arg(8)->Arg(32)->Arg(128);
BENCHMARK_CAPTURE(meshOrHull, box_vs_sphere_mesh, std::string("box"), std::string("sphere"), false, false)->Arg(8)->Arg(32)->Arg(128);
BENCHMARK_CAPTURE(meshOrHull, box_vs_sphere_hull, std::string("box"), std::string("sphere"), true, false)->Arg(8)->Arg(32)->Arg(128);
BENCHMARK_CAPTURE(meshOrHull, capsule_vs_sphere_mesh, std::string("capsule"), std::string("sphere"), false, false)->Arg(8)->Arg(32)->Arg(128);
BENCHMARK_CAPTURE(meshOrHull, capsule_vs_sphere_hull, std::string("capsule"), std::string("sphere"), true, false)->Arg(8)->Arg(32)->Arg(128);
BENCHMARK_CAPTURE(meshOrHull, sphere_inside_sphere_mesh, std::string("sphere"), std::string("sphere"), false, true)->Arg(8)->Arg(32)->Arg(128);
BENCHMARK_CAPTURE(meshOrHull, sphere_inside_sphere_hull, std::string("sphere"), std::string("sphere"), true, true)->Arg(8)->Arg(32)->Arg(128);
BENCHMARK_CAPTURE(meshOrHull, sphere_vs_cube_mesh, std::string("sphere"), std::string("cube"), false, false)->Arg(1)->Arg(8)->Arg(64);
BENCHMARK_CAPTURE(meshOrHull, sphere_vs_cube_hull, std::string("sphere"), std::string("cube"), true, false)->Arg(1)->Arg(8)->Arg(64);
BENCHMARK_CAPTURE(meshOrHull, box_vs_cube_mesh, std::string("box"), std::string("cube"), false, false)->Arg(1)->Arg(8)->Arg(64);
BENCHMARK_CAPTURE(meshOrHull, box_vs_cube_hull, std::string("box"), std::string("cube"), true, false)->Arg(1)->Arg(8)->Arg(64);
BENCHMARK_CAPTURE(meshOrHull, capsule_vs_cube_mesh, std::string("capsule"), std::string("cube"), false, false)->Arg(1)->Arg(8)->Arg(64);
BENCHMARK_CAPTURE(meshOrHull, capsule_vs_cube_hull, std::string("capsule"), std::string("cube"), true, false)->Arg(1)->Arg(8)->Arg(64);
BENCHMARK_CAPTURE(meshOrHull, sphere_inside_cube_mesh, std::string("sphere"), std::string("cube"), false, true)->Arg(1)->Arg(8)->Arg(64);
BENCHMARK_CAPTURE(meshOrHull, sphere_inside_cube_hull, std::string("sphere"), std::string("cube"), true, true)->Arg(1)->Arg(8)->Arg(64);

BENCHMARK_CAPTURE(nearArmStep, self_only_capsules, 0, false, std::string("capsule"), false);
BENCHMARK_CAPTURE(nearArmStep, world10_capsules, 10, false, std::string("capsule"), false);
BENCHMARK_CAPTURE(nearArmStep, world20_capsules, 20, false, std::string("capsule"), false);
BENCHMARK_CAPTURE(nearArmStep, world20_far_capsules, 20, true, std::string("capsule"), false);
BENCHMARK_CAPTURE(nearArmStep, world20_cylinders_fcl, 20, false, std::string("cylinder"), false);
BENCHMARK_CAPTURE(nearArmStep, full_step_world20_capsules, 20, false, std::string("capsule"), true);
