// A tree built by hand in C++: the Panda's hand reaches a point while a posture term and damping
// keep the redundant arm calm. Writes DIR/log.csv and DIR/summary.json and prints a short report.
//
//   rmpkit_reach_by_hand [URDF] [--out DIR]
#include <chrono>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>

#include "rmpkit/leaves.hpp"
#include "rmpkit/task_maps.hpp"
#include "rmpkit/tree.hpp"

using namespace rmpkit;

int main(int argc, char** argv) {
  std::string urdf = std::string(RMPKIT_SOURCE_DIR) + "/robots/panda/panda.urdf";
  std::string out_dir = "out/reach_by_hand";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--out" && i + 1 < argc) out_dir = argv[++i];
    else if (!arg.empty() && arg[0] != '-') urdf = arg;
    else {
      std::cerr << "usage: rmpkit_reach_by_hand [URDF] [--out DIR]\n";
      return 2;
    }
  }
  try {
    auto robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(urdf));
    const Eigen::Vector3d goal(0.45, 0.25, 0.35);  // m, world frame
    Eigen::VectorXd home(7);
    home << 0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398;

    // The tree: root (7 joints) -> hand point -> target; root -> joints -> damping; root -> posture.
    RmpTree tree(robot);
    const NodeId hand = tree.addTaskMap(tree.root(), "hand",
                                        std::make_shared<LinkPointMap>(*robot, "panda_hand_tcp", Eigen::Vector3d::Zero()));
    tree.addLeaf(hand, "reach", std::make_shared<SpringDamperLeaf>(goal, 25.0, 10.0, 10.0));
    const NodeId joints = tree.addTaskMap(tree.root(), "joints",
                                          std::make_shared<JointSubsetMap>(*robot, JointSubsetMap::allSingleDofJoints(*robot)));
    tree.addLeaf(joints, "damping", std::make_shared<DampingLeaf>(2.0, 0.05));
    tree.addLeaf(tree.root(), "posture", std::make_shared<SpringDamperLeaf>(home, 2.0, 3.0, 0.005));
    TreeData data = tree.createData();

    std::filesystem::create_directories(out_dir);
    std::ofstream log(out_dir + "/log.csv");
    log << "t,distance_m,condition";
    for (const auto& name : robot->configurationNames()) log << ",q/" << name;
    log << "\n";

    Eigen::VectorXd q = home, v = Eigen::VectorXd::Zero(7);
    const double dt = 0.001, duration = 3.0;
    const Eigen::VectorXd lower = robot->lowerLimits(), upper = robot->upperLimits();
    int violations = 0;
    double reach_time = -1.0;
    const auto start = std::chrono::steady_clock::now();
    std::cout << "rmpkit: Panda hand to [" << goal.transpose() << "] m, dt " << dt << " s\n"
              << "   t (s)   distance (m)   cond(M)\n";
    const int steps = static_cast<int>(std::lround(duration / dt));
    for (int k = 0; k <= steps; ++k) {
      const double t = k * dt;
      const Eigen::VectorXd& qdd = tree.step(data, q, v, t);
      const double distance = (data.x(hand) - goal).norm();
      if (reach_time < 0 && distance < 1e-3) reach_time = t;
      if (k % 10 == 0) {
        log << t << "," << distance << "," << data.resolveReport().condition_number;
        for (int i = 0; i < q.size(); ++i) log << "," << q[i];
        log << "\n";
      }
      if (k % 500 == 0)
        std::cout << std::setw(8) << std::fixed << std::setprecision(2) << t << std::setw(15) << std::setprecision(6)
                  << distance << std::setw(10) << std::setprecision(1) << data.resolveReport().condition_number << "\n";
      if (k == steps) break;
      v += dt * qdd;  // semi-implicit Euler on the configuration space
      robot->integrate(q, v, dt, q);
      violations += ((q.array() < lower.array()) || (q.array() > upper.array())).count();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double final_distance = (data.x(hand) - goal).norm();
    std::ofstream summary(out_dir + "/summary.json");
    summary << std::setprecision(17) << "{\"robot\": \"" << urdf << "\", \"steps\": " << steps
            << ", \"dt\": " << dt << ", \"final_distance_m\": " << final_distance << ", \"reach_time_s\": "
            << (reach_time < 0 ? std::string("null") : std::to_string(reach_time))
            << ", \"joint_limit_violations\": " << violations << ", \"wall_time_s\": " << wall << "}\n";
    std::cout << "final distance " << std::scientific << std::setprecision(2) << final_distance << " m, reached (<1 mm) at "
              << (reach_time < 0 ? std::string("never") : std::to_string(reach_time) + " s") << ", "
              << std::fixed << std::setprecision(1) << (wall / (steps + 1)) * 1e6 << " us per step, "
              << violations << " joint-limit violations\nwrote " << out_dir << "/log.csv and " << out_dir
              << "/summary.json\n";
    return 0;
  } catch (const Error& error) {
    std::cerr << error.what() << "\n";
    return 2;
  }
}
