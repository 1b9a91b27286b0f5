// Issue #22's problem: a 3-D point with a soft-normalised target and N spherical obstacles, as rmpkit trees of
// two shapes and as a flat loop of fixed-size 3x3 terms with the same policies (the reference the benchmark
// rmpkit_bench_core measures the trees against, and tests/test_tree.cpp checks them against to 1e-12).
#pragma once

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "rmpkit/capabilities.hpp"
#include "rmpkit/task_maps.hpp"
#include "rmpkit/tree.hpp"

namespace rmpkit::point_obstacles {

/// A sphere: centre c (m) and radius r (m).
struct Sphere {
  Eigen::Vector3d center;
  double radius;
};

/// The problem: the point's state, the goal and the obstacles.
struct Problem {
  Eigen::Vector3d x{0.1, 0.2, 0.3};      ///< position (m)
  Eigen::Vector3d xd{0.3, -0.2, 0.1};    ///< velocity (m/s)
  Eigen::Vector3d goal{0.8, -0.4, 0.5};  ///< target (m)
  std::vector<Sphere> spheres;
};

/// n spheres of radius 0.1 m with centres uniform in [-1, 1]³ m (seeded), each at least 0.05 m from the point.
inline Problem makeProblem(int n, unsigned seed = 22) {
  Problem problem;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  while (static_cast<int>(problem.spheres.size()) < n) {
    const Eigen::Vector3d c(unit(rng), unit(rng), unit(rng));
    if ((problem.x - c).norm() > 0.15) problem.spheres.push_back({c, 0.1});
  }
  return problem;
}

/// Target gains (rmpcpp's simple target policy): a = α s(x_g − x) − β ẋ, s(v) = v / h(‖v‖),
/// h(z) = z + c log(1 + e^{−2cz}) (α in m/s², β in 1/s, c in m), metric M = m I.
struct TargetGains {
  double alpha = 10.0, beta = 15.0, c = 0.1, metric = 1.0;
};
/// Obstacle gains: on d = ‖x − c‖ − r (m), g = e^{−d/ℓ}, a = k_rep g − k_damp g ḋ, metric m = w g².
struct ObstacleGains {
  double length = 0.2, k_rep = 5.0, k_damp = 2.0, weight = 3.0;
};

/// The target's f = M a and scalar metric m (M = m I) at (x, ẋ).
template <typename Vec, typename Out>
inline void targetForce(const TargetGains& g, const Eigen::Vector3d& goal, const Vec& x, const Vec& xd, Out&& f) {
  const Eigen::Vector3d v = goal - x;
  const double z = v.norm();
  const double h = z + g.c * std::log(1.0 + std::exp(-2.0 * g.c * z));
  f = g.metric * (g.alpha / h * v - g.beta * xd);
}

/// The obstacle's 1-D force f = m a and metric m at distance d (m) and rate ḋ (m/s).
inline void obstacleForce(const ObstacleGains& g, double d, double d_dot, double& f, double& m) {
  const double e = std::exp(-d / g.length);
  m = g.weight * e * e;
  f = m * (g.k_rep * e - g.k_damp * e * d_dot);
}

/// The target as a 3-D leaf on the root.
class SoftTargetLeaf : public LeafPolicy {
 public:
  SoftTargetLeaf(const Eigen::Vector3d& goal, TargetGains gains) : goal_(goal), gains_(gains) {}
  int dim() const override { return 3; }
  bool evaluate(const LeafInput& in, LeafOutput& out, Workspace*) const override {
    const Eigen::Map<const Eigen::Vector3d> x(in.x.data()), xd(in.xd.data());
    Eigen::Map<Eigen::Vector3d> f(out.f.data());
    targetForce(gains_, goal_, x, xd, f);
    out.M.diagonal().setConstant(gains_.metric);
    return true;
  }

 private:
  Eigen::Vector3d goal_;
  TargetGains gains_;
};

/// The obstacle as a 1-D leaf on the distance ρ = ‖x − c‖ to its centre (DistanceToPointMap): d = ρ − r.
class SphereDistanceLeaf : public LeafPolicy {
 public:
  SphereDistanceLeaf(double radius, ObstacleGains gains) : radius_(radius), gains_(gains) {}
  int dim() const override { return 1; }
  bool evaluate(const LeafInput& in, LeafOutput& out, Workspace*) const override {
    obstacleForce(gains_, in.x[0] - radius_, in.xd[0], out.f[0], out.M(0, 0));
    return true;
  }

 private:
  double radius_;
  ObstacleGains gains_;
};

/// The curvature-free pullback of one obstacle onto the point (J = nᵀ): adds n f_d to f and m n nᵀ to M; with
/// curvature, f_d − m J̇ẋ with J̇ẋ = (‖ẋ‖² − ḋ²)/ρ.
template <typename F, typename M>
inline void addObstacle(const ObstacleGains& g, const Sphere& s, const Eigen::Vector3d& x, const Eigen::Vector3d& xd,
                        bool curvature, F& f, M& metric) {
  const Eigen::Vector3d diff = x - s.center;
  const double rho = diff.norm();
  const double inverse = 1.0 / rho;
  const Eigen::Vector3d n = diff * inverse;
  const double d_dot = n.dot(xd);
  double fd, m;
  obstacleForce(g, rho - s.radius, d_dot, fd, m);
  if (curvature) fd -= m * (xd.squaredNorm() - d_dot * d_dot) * inverse;
  f += fd * n;
  metric += m * (n * n.transpose());
}

/// The obstacle as one 3-D leaf on the root (one node per obstacle): the distance and its pullback inside.
class SphereObstacleLeaf : public LeafPolicy {
 public:
  SphereObstacleLeaf(Sphere sphere, ObstacleGains gains, bool curvature)
      : sphere_(std::move(sphere)), gains_(gains), curvature_(curvature) {}
  int dim() const override { return 3; }
  bool evaluate(const LeafInput& in, LeafOutput& out, Workspace*) const override {
    Eigen::Map<Eigen::Vector3d> f(out.f.data());
    Eigen::Map<Eigen::Matrix3d> M(out.M.data());
    if ((in.x - sphere_.center).norm() == 0.0) return false;  // no direction at the centre
    addObstacle(gains_, sphere_, in.x, in.xd, curvature_, f, M);
    return true;
  }

 private:
  Sphere sphere_;
  ObstacleGains gains_;
  bool curvature_;
};

/// All N centre distances as one map: x_k = ρ_k = ‖y − c_k‖, J row k = n_kᵀ, J̇ẏ_k = (‖ẏ‖² − ḋ_k²)/ρ_k.
class SphereDistancesMap : public TaskMap {
 public:
  explicit SphereDistancesMap(std::vector<Sphere> spheres) : spheres_(std::move(spheres)) {}
  int dim() const override { return static_cast<int>(spheres_.size()); }
  std::string checkParent(const ParentSpace& parent) const override {
    return parent.velocity_dim == 3 && parent.position_dim == 3 ? "" : "expects a 3-D point";
  }
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override {
    const Eigen::Map<const Eigen::Vector3d> y(in.y.data()), yd(in.yd.data());
    for (std::size_t k = 0; k < spheres_.size(); ++k) {
      const Eigen::Vector3d diff = y - spheres_[k].center;
      const double rho = diff.norm();
      if (!(rho > 0.0)) return false;
      const double inverse = 1.0 / rho;
      const Eigen::Vector3d n = diff * inverse;
      const double d_dot = n.dot(yd);
      const Eigen::Index row = static_cast<Eigen::Index>(k);
      out.x[row] = rho;
      out.xd[row] = d_dot;
      out.J.row(row) = n.transpose();
      out.Jdot_yd[row] = (yd.squaredNorm() - d_dot * d_dot) * inverse;
    }
    return true;
  }

 private:
  std::vector<Sphere> spheres_;
};

/// The obstacles' 1-D policies on every coordinate of SphereDistancesMap at once (a diagonal metric).
class SphereDistancesLeaf : public LeafPolicy, public DiagonalMetricLeaf {
 public:
  SphereDistancesLeaf(std::vector<double> radii, ObstacleGains gains) : radii_(std::move(radii)), gains_(gains) {}
  int dim() const override { return static_cast<int>(radii_.size()); }
  bool evaluate(const LeafInput& in, LeafOutput& out, Workspace*) const override {
    for (Eigen::Index k = 0; k < in.x.size(); ++k)
      obstacleForce(gains_, in.x[k] - radii_[static_cast<std::size_t>(k)], in.xd[k], out.f[k], out.M(k, k));
    return true;
  }
  bool evaluateDiagonal(const LeafInput& in, Eigen::Ref<Eigen::VectorXd> f, Eigen::Ref<Eigen::VectorXd> m,
                        Workspace*) const override {
    for (Eigen::Index k = 0; k < in.x.size(); ++k)
      obstacleForce(gains_, in.x[k] - radii_[static_cast<std::size_t>(k)], in.xd[k], f[k], m[k]);
    return true;
  }

 private:
  std::vector<double> radii_;
  ObstacleGains gains_;
};

/// How the obstacles hang in the tree.
enum class Shape {
  MapAndLeaf,  ///< per obstacle a DistanceToPointMap and a SphereDistanceLeaf below it (two nodes)
  OneLeaf,     ///< per obstacle one SphereObstacleLeaf on the root
  Batch        ///< one SphereDistancesMap for all obstacles and one SphereDistancesLeaf below it (two nodes)
};

/// The tree over the 3-D point (plain vector space): the target on the root and the obstacles in the given shape.
inline RmpTree makeTree(const Problem& problem, Shape shape, bool curvature, TargetGains target = {},
                        ObstacleGains obstacle = {}) {
  TreeOptions options;
  options.curvature_terms = curvature;
  RmpTree tree(3, options);
  tree.addLeaf(tree.root(), "target", std::make_shared<SoftTargetLeaf>(problem.goal, target));
  if (shape == Shape::Batch) {
    std::vector<double> radii;
    for (const Sphere& s : problem.spheres) radii.push_back(s.radius);
    const NodeId distances =
        tree.addTaskMap(tree.root(), "obstacles", std::make_shared<SphereDistancesMap>(problem.spheres));
    tree.addLeaf(distances, "avoid", std::make_shared<SphereDistancesLeaf>(radii, obstacle));
    return tree;
  }
  for (std::size_t k = 0; k < problem.spheres.size(); ++k) {
    const Sphere& s = problem.spheres[k];
    const std::string name = "o" + std::to_string(k);
    if (shape == Shape::OneLeaf) {
      tree.addLeaf(tree.root(), name, std::make_shared<SphereObstacleLeaf>(s, obstacle, curvature));
    } else {
      const NodeId distance = tree.addTaskMap(tree.root(), name, std::make_shared<DistanceToPointMap>(s.center));
      tree.addLeaf(distance, "avoid", std::make_shared<SphereDistanceLeaf>(s.radius, obstacle));
    }
  }
  return tree;
}

/// The flat reference: Σ of fixed-size 3x3 terms, then (M + λI) a = f by a 3x3 Cholesky (λ of TreeOptions).
inline Eigen::Vector3d flatAcceleration(const Problem& problem, bool curvature, TargetGains target = {},
                                        ObstacleGains obstacle = {}, double regularization = 1e-6) {
  Eigen::Vector3d f;
  targetForce(target, problem.goal, problem.x, problem.xd, f);
  Eigen::Matrix3d M = target.metric * Eigen::Matrix3d::Identity();
  for (const Sphere& s : problem.spheres) addObstacle(obstacle, s, problem.x, problem.xd, curvature, f, M);
  Eigen::Matrix3d regularized = 0.5 * (M + M.transpose());
  regularized.diagonal().array() += regularization;
  return Eigen::LLT<Eigen::Matrix3d>(regularized).solve(f);
}

}  // namespace rmpkit::point_obstacles
