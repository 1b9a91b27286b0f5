#include "support/task_map_check.hpp"

#include <sstream>

namespace rmpkit::test {
namespace {

struct Evaluation {
  bool ok = false;
  Eigen::VectorXd x, xd, Jdot_yd;
  Eigen::MatrixXd J;
};

Evaluation evaluateMap(const TaskMap& map, const ParentSpace& parent, const Eigen::VectorXd& y,
                       const Eigen::VectorXd& yd, const Kinematics* kinematics) {
  const int n = map.outputDim();
  Evaluation e;
  e.x = Eigen::VectorXd::Zero(n);
  e.xd = Eigen::VectorXd::Zero(n);
  e.Jdot_yd = Eigen::VectorXd::Zero(n);
  e.J = Eigen::MatrixXd::Zero(n, parent.velocity_dim);
  auto workspace = map.createWorkspace(parent);
  TaskMapInput in{y, yd, kinematics};
  TaskMapOutput out{e.x, e.xd, e.J, e.Jdot_yd};
  e.ok = map.evaluate(in, out, workspace.get());
  return e;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1.0);
}

MapCheckResult check(const TaskMap& map, const ParentSpace& parent, const Eigen::VectorXd& y,
                     const Eigen::VectorXd& yd, double step, const ParentIntegrator& integrate,
                     const std::function<Evaluation(const Eigen::VectorXd&, const Eigen::VectorXd&)>& at) {
  MapCheckResult result;
  const Evaluation base = at(y, yd);
  result.evaluated = base.ok;
  if (!base.ok) return result;
  Eigen::MatrixXd J_fd(map.outputDim(), parent.velocity_dim);
  for (int k = 0; k < parent.velocity_dim; ++k) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(parent.velocity_dim, k);
    const Evaluation plus = at(integrate(y, e, step), yd);
    const Evaluation minus = at(integrate(y, e, -step), yd);
    J_fd.col(k) = (plus.x - minus.x) / (2 * step);
  }
  result.jacobian_error = relative(base.J, J_fd);
  const Evaluation plus = at(integrate(y, yd, step), yd);
  const Evaluation minus = at(integrate(y, yd, -step), yd);
  const Eigen::VectorXd jdot_fd = (plus.J * yd - minus.J * yd) / (2 * step);
  result.curvature_error = relative(base.Jdot_yd, jdot_fd);
  result.velocity_error = relative(base.xd, base.J * yd);
  return result;
}

}  // namespace

std::string MapCheckResult::describe() const {
  std::ostringstream text;
  text << "evaluated " << evaluated << ", J error " << jacobian_error << ", J̇ẏ error " << curvature_error
       << ", ẋ error " << velocity_error;
  return text.str();
}

MapCheckResult checkMapOnVectorSpace(const TaskMap& map, const Eigen::VectorXd& y, const Eigen::VectorXd& yd,
                                     double step) {
  const ParentSpace parent{static_cast<int>(y.size()), static_cast<int>(y.size()), false, nullptr};
  auto integrate = [](const Eigen::VectorXd& p, const Eigen::VectorXd& w, double dt) -> Eigen::VectorXd {
    return p + w * dt;
  };
  auto at = [&](const Eigen::VectorXd& p, const Eigen::VectorXd& pd) { return evaluateMap(map, parent, p, pd, nullptr); };
  return check(map, parent, y, yd, step, integrate, at);
}

MapCheckResult checkMapOnRobot(const TaskMap& map, const RobotModel& robot, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& v, double step) {
  const ParentSpace parent{robot.nq(), robot.nv(), true, &robot};
  auto integrate = [&](const Eigen::VectorXd& p, const Eigen::VectorXd& w, double dt) -> Eigen::VectorXd {
    Eigen::VectorXd out = p;
    robot.integrate(p, w, dt, out);
    return out;
  };
  auto at = [&](const Eigen::VectorXd& p, const Eigen::VectorXd& pd) {
    Kinematics kinematics(robot);
    kinematics.update(p, pd);
    return evaluateMap(map, parent, p, pd, &kinematics);
  };
  return check(map, parent, q, v, step, integrate, at);
}

}  // namespace rmpkit::test
