// Tree identities (deep = flat, weights, identity maps), the curvature term, resolve, faults and build errors.
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <catch2/catch.hpp>
#include <Eigen/SVD>

#include "rmpkit/leaves.hpp"
#include "rmpkit/symmetric_eigen.hpp"
#include "rmpkit/task_maps.hpp"
#include "rmpkit/tree.hpp"
#include "support/allocation_counter.hpp"
#include "support/point_obstacles.hpp"
#include "support/test_support.hpp"

using namespace rmpkit;

namespace {

/// A leaf with a state-dependent, full-rank metric and force, to make the identities non-trivial.
class WavyLeaf : public LeafPolicy {
 public:
  WavyLeaf(int dim, unsigned seed) : dim_(dim) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    B_ = Eigen::MatrixXd(dim, dim);
    c_ = Eigen::VectorXd(dim);
    for (int i = 0; i < dim; ++i) {
      c_[i] = unit(rng);
      for (int j = 0; j < dim; ++j) B_(i, j) = unit(rng);
    }
  }
  int dim() const override { return dim_; }
  bool evaluate(const LeafInput& in, LeafOutput& out, Workspace*) const override {
    for (int i = 0; i < dim_; ++i) out.f[i] = std::sin(in.x[i] + c_[i]) - 0.5 * in.xd[i];
    out.M.noalias() = B_ * B_.transpose();
    out.M.diagonal().array() += 0.1 + 0.05 * in.x.squaredNorm();
    return true;
  }

 private:
  int dim_;
  Eigen::MatrixXd B_;
  Eigen::VectorXd c_;
};

/// A leaf that returns NaN, or fails, or does fine, as asked.
class FaultyLeaf : public LeafPolicy {
 public:
  enum class Mode { NaN, Inf, Fail };
  FaultyLeaf(int dim, Mode mode) : dim_(dim), mode_(mode) {}
  int dim() const override { return dim_; }
  bool evaluate(const LeafInput&, LeafOutput& out, Workspace*) const override {
    if (mode_ == Mode::Fail) return false;
    out.f.setConstant(1.0);
    out.M.setIdentity();
    out.M(0, 0) = mode_ == Mode::NaN ? std::numeric_limits<double>::quiet_NaN()
                                     : std::numeric_limits<double>::infinity();
    return true;
  }

 private:
  int dim_;
  Mode mode_;
};

/// A leaf whose metric is fixed (possibly singular or indefinite) and whose force is fixed.
class FixedLeaf : public LeafPolicy {
 public:
  FixedLeaf(Eigen::VectorXd f, Eigen::MatrixXd M) : f_(std::move(f)), M_(std::move(M)) {}
  int dim() const override { return static_cast<int>(f_.size()); }
  bool evaluate(const LeafInput&, LeafOutput& out, Workspace*) const override {
    out.f = f_;
    out.M = M_;
    return true;
  }

 private:
  Eigen::VectorXd f_;
  Eigen::MatrixXd M_;
};

/// x_i = y_i + 0.3 y_i^3: a diagonal, invertible, curved map; J = diag(1 + 0.9 y²), J̇ẏ = 1.8 y ẏ².
class CubicMap : public TaskMap {
 public:
  explicit CubicMap(int dim) : dim_(dim) {}
  int dim() const override { return dim_; }
  std::string checkParent(const ParentSpace&) const override { return {}; }
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override {
    out.J.setZero();
    for (int i = 0; i < dim_; ++i) {
      const double y = in.y[i], yd = in.yd[i];
      out.x[i] = y + 0.3 * y * y * y;
      out.J(i, i) = 1.0 + 0.9 * y * y;
      out.xd[i] = out.J(i, i) * yd;
      out.Jdot_yd[i] = 1.8 * y * yd * yd;
    }
    return true;
  }

 private:
  int dim_;
};

/// ψ2 ∘ ψ1 as one edge: J = J2 J1, J̇ẏ = J2 (J̇1 ẏ) + J̇2 (J1 ẏ); the "flat" counterpart of a two-level chain.
class ComposedMap : public TaskMap {
 public:
  ComposedMap(std::shared_ptr<const TaskMap> first, std::shared_ptr<const TaskMap> second, int parent_dim)
      : first_(std::move(first)), second_(std::move(second)), parent_dim_(parent_dim) {}
  int dim() const override { return second_->dim(); }
  std::string checkParent(const ParentSpace& parent) const override { return first_->checkParent(parent); }
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override {
    const int m = first_->dim();
    Eigen::VectorXd x1(m), xd1(m), jdot1(m);
    Eigen::MatrixXd J1(m, parent_dim_);
    TaskMapOutput out1{x1, xd1, J1, jdot1};
    if (!first_->evaluate(in, out1, nullptr)) return false;
    const int n = second_->dim();
    Eigen::VectorXd jdot2(n);
    Eigen::MatrixXd J2(n, m);
    TaskMapInput in2{x1, xd1, in.kinematics};
    TaskMapOutput out2{out.x, out.xd, J2, jdot2};
    if (!second_->evaluate(in2, out2, nullptr)) return false;
    out.J = J2 * J1;
    out.Jdot_yd = J2 * jdot1 + jdot2;
    return true;
  }

 private:
  std::shared_ptr<const TaskMap> first_, second_;
  int parent_dim_;
};

Eigen::VectorXd randomVector(int n, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> unit(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = unit(rng);
  return v;
}

}  // namespace

TEST_CASE("a deep tree equals the same leaves pulled back flat (vector space)", "[tree]") {
  std::mt19937 rng(41);
  const int n = 4;
  // Seeded (Eigen's Random draws from std::rand, whose state depends on the tests run before).
  Eigen::MatrixXd A(3, n);
  for (int r = 0; r < 3; ++r) A.row(r) = randomVector(n, rng).transpose();
  auto linear = std::make_shared<LinearMap>(A, randomVector(3, rng));
  auto distance = std::make_shared<DistanceToPointMap>(Eigen::Vector3d(0.3, -0.2, 0.5));
  auto cubic = std::make_shared<CubicMap>(3);
  auto leaf_a = std::make_shared<WavyLeaf>(1, 1), leaf_b = std::make_shared<WavyLeaf>(3, 2);
  auto leaf_c = std::make_shared<WavyLeaf>(3, 3);

  RmpTree deep(n);
  const NodeId l = deep.addTaskMap(deep.root(), "linear", linear, {0.7});
  const NodeId d = deep.addTaskMap(l, "distance", distance, {1.3});
  deep.addLeaf(d, "a", leaf_a, {0.9});
  const NodeId c = deep.addTaskMap(l, "cubic", cubic);
  deep.addLeaf(c, "b", leaf_b, {2.0});
  deep.addLeaf(l, "c", leaf_c);
  // Every leaf reads y through the 3 x 4 linear map: without a leaf on the root itself M would be singular and
  // q̈ would be set by the regularisation λ, amplifying rounding by 1/λ. Damping on the root makes M full rank.
  auto damping = std::make_shared<DampingLeaf>(1.0, 0.5);
  deep.addLeaf(deep.root(), "damping", damping);

  RmpTree flat(n);
  flat.addLeaf(flat.addTaskMap(flat.root(), "a", std::make_shared<ComposedMap>(linear, distance, n)), "a", leaf_a,
               {0.7 * 1.3 * 0.9});
  flat.addLeaf(flat.addTaskMap(flat.root(), "b", std::make_shared<ComposedMap>(linear, cubic, n)), "b", leaf_b,
               {0.7 * 2.0});
  flat.addLeaf(flat.addTaskMap(flat.root(), "c", linear), "c", leaf_c, {0.7});
  flat.addLeaf(flat.root(), "damping", damping);

  for (bool curvature : {true, false}) {
    TreeOptions options;
    options.curvature_terms = curvature;
    // Options are per tree: rebuild both with the switch.
    RmpTree deep_opt(n, options), flat_opt(n, options);
    for (const RmpTree* source : {&deep, &flat}) {
      RmpTree& target = source == &deep ? deep_opt : flat_opt;
      for (std::size_t i = 1; i < source->nodes().size(); ++i) {
        const TreeNode& node = source->nodes()[i];
        if (node.map) target.addTaskMap(node.parent, node.name, node.map, node.initial);
        else target.addLeaf(node.parent, node.name, node.leaf, node.initial);
      }
    }
    TreeData deep_data = deep_opt.createData(), flat_data = flat_opt.createData();
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd y = randomVector(n, rng), yd = randomVector(n, rng, 2.0);
      const Eigen::VectorXd qdd_deep = deep_opt.step(deep_data, y, yd, 0.0);
      const Eigen::VectorXd qdd_flat = flat_opt.step(flat_data, y, yd, 0.0);
      INFO("curvature " << curvature << " trial " << trial);
      CHECK(test::relativelyClose(deep_data.M(0), flat_data.M(0), 1e-12));
      CHECK(test::relativelyClose(deep_data.f(0), flat_data.f(0), 1e-12));
      CHECK(test::relativelyClose(qdd_deep, qdd_flat, 1e-9));
    }
  }
}

TEST_CASE("a deep tree equals the flat one on a robot (Panda hand point, then a distance)", "[tree]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  auto point = std::make_shared<LinkPointMap>(*robot, "panda_hand_tcp", Eigen::Vector3d(0.0, 0.02, 0.01));
  auto distance = std::make_shared<DistanceToPointMap>(Eigen::Vector3d(0.5, 0.3, 0.4));
  auto leaf_distance = std::make_shared<WavyLeaf>(1, 5), leaf_point = std::make_shared<WavyLeaf>(3, 6);
  auto posture = std::make_shared<SpringDamperLeaf>(Eigen::VectorXd::Zero(7), 1.0, 2.0, 0.1);

  RmpTree deep(robot), flat(robot);
  const NodeId p = deep.addTaskMap(deep.root(), "hand", point);
  deep.addLeaf(deep.addTaskMap(p, "distance", distance, {0.5}), "avoid", leaf_distance, {3.0});
  deep.addLeaf(p, "reach", leaf_point);
  deep.addLeaf(deep.root(), "posture", posture);
  flat.addLeaf(flat.addTaskMap(flat.root(), "d", std::make_shared<ComposedMap>(point, distance, 7)), "avoid",
               leaf_distance, {1.5});
  flat.addLeaf(flat.addTaskMap(flat.root(), "hand", point), "reach", leaf_point);
  flat.addLeaf(flat.root(), "posture", posture);

  TreeData deep_data = deep.createData(), flat_data = flat.createData();
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*robot, rng), v = test::randomVelocity(*robot, rng);
    const Eigen::VectorXd qdd_deep = deep.step(deep_data, q, v, 0.0);
    const Eigen::VectorXd qdd_flat = flat.step(flat_data, q, v, 0.0);
    CHECK(test::relativelyClose(deep_data.M(0), flat_data.M(0), 1e-12));
    CHECK(test::relativelyClose(deep_data.f(0), flat_data.f(0), 1e-12));
    CHECK(test::relativelyClose(qdd_deep, qdd_flat, 1e-8));
  }
}

TEST_CASE("with the curvature term, a square invertible map reproduces the leaf's acceleration", "[tree]") {
  // ẍ = J q̈ + J̇ẏ must equal the leaf's a when the leaf alone determines q̈; without the term it must not.
  const int n = 3;
  const Eigen::VectorXd goal = Eigen::Vector3d(0.4, -0.3, 0.2);
  const double k_p = 4.0, k_d = 1.5;
  for (bool curvature : {true, false}) {
    TreeOptions options;
    options.curvature_terms = curvature;
    options.regularization = 1e-14;
    RmpTree tree(n, options);
    const NodeId map = tree.addTaskMap(tree.root(), "cubic", std::make_shared<CubicMap>(n));
    tree.addLeaf(map, "target", std::make_shared<SpringDamperLeaf>(goal, k_p, k_d, 2.0));
    TreeData data = tree.createData();
    const Eigen::VectorXd y = Eigen::Vector3d(0.8, -0.5, 1.1), yd = Eigen::Vector3d(1.2, 0.7, -0.9);
    const Eigen::VectorXd qdd = tree.step(data, y, yd, 0.0);
    const Eigen::VectorXd xdd = data.J(map) * qdd + data.JdotYd(map);
    const Eigen::VectorXd desired = k_p * (goal - data.x(map)) - k_d * data.xd(map);
    if (curvature) {
      CHECK(test::relativelyClose(xdd, desired, 1e-10));
    } else {
      // Off, the task acceleration is off by exactly the curvature term.
      CHECK(test::relativelyClose(xdd - data.JdotYd(map), desired, 1e-10));
      CHECK((xdd - desired).norm() > 0.1);
    }
  }
}

TEST_CASE("a weight scales the metric and force and leaves the acceleration alone", "[tree]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  auto posture = std::make_shared<WavyLeaf>(7, 7);
  auto reach = std::make_shared<WavyLeaf>(3, 8);
  auto point = std::make_shared<LinkPointMap>(*robot, "panda_link7", Eigen::Vector3d::Zero());
  TreeOptions options;
  options.regularization = 0.0;  // λ would make α (M + λ/α I) differ from α M: the identity is for λ = 0
  RmpTree tree(robot, options);
  const NodeId posture_id = tree.addLeaf(tree.root(), "posture", posture);
  const NodeId hand = tree.addTaskMap(tree.root(), "hand", point);
  tree.addLeaf(hand, "reach", reach);
  TreeData data = tree.createData();
  std::mt19937 rng(43);
  const Eigen::VectorXd q = test::randomConfiguration(*robot, rng), v = test::randomVelocity(*robot, rng);

  // One leaf alone: weight changes [f, M] by the factor and q̈ not at all.
  data.setEnabled(hand, false);
  const Eigen::VectorXd alone = tree.step(data, q, v, 0.0);
  const Eigen::MatrixXd M1 = data.M(0);
  const Eigen::VectorXd f1 = data.f(0);
  data.setWeight(posture_id, 5.0);
  const Eigen::VectorXd weighted = tree.step(data, q, v, 0.0);
  CHECK(test::relativelyClose(data.M(0), 5.0 * M1, 1e-14));
  CHECK(test::relativelyClose(data.f(0), 5.0 * f1, 1e-14));
  CHECK(test::relativelyClose(weighted, alone, 1e-9));

  // Two leaves: the weighted combination is (αM1 + M2)⁻¹(αf1 + f2).
  data.setEnabled(hand, true);
  data.setWeight(posture_id, 1.0);
  data.setWeight(hand, 1.0);
  tree.step(data, q, v, 0.0);
  const Eigen::MatrixXd M_both = data.M(0);
  const Eigen::VectorXd f_both = data.f(0);
  const Eigen::MatrixXd M2 = M_both - M1;
  const Eigen::VectorXd f2 = f_both - f1;
  for (double alpha : {0.1, 3.0}) {
    data.setWeight(posture_id, alpha);
    const Eigen::VectorXd qdd = tree.step(data, q, v, 0.0);
    const Eigen::MatrixXd M = alpha * M1 + M2;
    CHECK(test::relativelyClose(qdd, M.ldlt().solve(alpha * f1 + f2), 1e-9));
  }
}

TEST_CASE("a leaf on an identity map is unchanged by pullback", "[tree]") {
  const int n = 5;
  auto leaf = std::make_shared<WavyLeaf>(n, 9);
  RmpTree direct(n), through(n);
  direct.addLeaf(direct.root(), "leaf", leaf);
  const NodeId id = through.addTaskMap(through.root(), "identity", std::make_shared<IdentityMap>(n));
  through.addLeaf(id, "leaf", leaf);
  TreeData a = direct.createData(), b = through.createData();
  std::mt19937 rng(44);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd y = randomVector(n, rng), yd = randomVector(n, rng);
    direct.step(a, y, yd, 0.0);
    through.step(b, y, yd, 0.0);
    CHECK(b.M(0) == a.M(0));
    CHECK(b.f(0) == a.f(0));
    CHECK(b.M(id) == a.M(1));
  }
}

TEST_CASE("resolve of a singular metric is finite and equals the pseudo-inverse solution", "[tree][resolve]") {
  // A rank-1 metric on R^3: only the direction u matters.
  const Eigen::Vector3d u = Eigen::Vector3d(1.0, 2.0, -1.0).normalized();
  const Eigen::MatrixXd M = 4.0 * u * u.transpose();
  const Eigen::VectorXd f = 3.0 * u;
  const Eigen::VectorXd expected = M.completeOrthogonalDecomposition().pseudoInverse() * f;

  SECTION("Cholesky of M + λI") {
    RmpTree tree(3);
    tree.addLeaf(tree.root(), "rank_one", std::make_shared<FixedLeaf>(f, M));
    TreeData data = tree.createData();
    const Eigen::VectorXd qdd = tree.step(data, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
    CHECK(qdd.allFinite());
    CHECK(test::relativelyClose(qdd, expected, 1e-5));
    CHECK_FALSE(data.resolveReport().used_pseudo_inverse);
    // The Cholesky-diagonal estimate is a lower bound of κ₂(M + λI) = (4 + λ)/λ.
    const double exact = (4.0 + 1e-6) / 1e-6;
    CHECK(data.resolveReport().condition_number > 1e3);
    CHECK(data.resolveReport().condition_number <= exact * (1 + 1e-9));
  }
  SECTION("pseudo-inverse when the estimate exceeds max_condition") {
    TreeOptions options;
    options.max_condition = 1e3;
    RmpTree tree(3, options);
    tree.addLeaf(tree.root(), "rank_one", std::make_shared<FixedLeaf>(f, M));
    TreeData data = tree.createData();
    const Eigen::VectorXd qdd = tree.step(data, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
    CHECK(data.resolveReport().used_pseudo_inverse);
    CHECK(test::relativelyClose(qdd, expected, 1e-12));
  }
  SECTION("pseudo-inverse when Cholesky fails on an indefinite metric") {
    Eigen::MatrixXd indefinite = M;
    indefinite(2, 2) -= 1.0;
    RmpTree tree(3);
    tree.addLeaf(tree.root(), "bad", std::make_shared<FixedLeaf>(f, indefinite));
    TreeData data = tree.createData();
    const Eigen::VectorXd qdd = tree.step(data, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
    CHECK(data.resolveReport().used_pseudo_inverse);
    CHECK(qdd.allFinite());
  }
  SECTION("no leaf at all gives zero acceleration") {
    RmpTree tree(3);
    TreeData data = tree.createData();
    CHECK(tree.step(data, Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones(), 0.0).isZero(0.0));
  }
}

TEST_CASE("the exact condition number is the eigenvalue ratio of M + λI", "[tree][resolve]") {
  TreeOptions options;
  options.condition_estimate = ConditionEstimate::Exact;
  options.regularization = 0.0;
  RmpTree tree(3, options);
  Eigen::MatrixXd M = Eigen::Vector3d(2.0, 50.0, 0.5).asDiagonal();
  tree.addLeaf(tree.root(), "leaf", std::make_shared<FixedLeaf>(Eigen::Vector3d::Ones(), M));
  TreeData data = tree.createData();
  tree.step(data, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
  CHECK(data.resolveReport().condition_number == Approx(100.0).epsilon(1e-12));
}

TEST_CASE("a leaf returning NaN or Inf, or failing, is left out, counted and named", "[tree][faults]") {
  const auto robot = test::loadRobot("panda/panda.urdf");
  auto reach = std::make_shared<WavyLeaf>(3, 10);
  auto posture = std::make_shared<SpringDamperLeaf>(Eigen::VectorXd::Zero(7), 1.0, 2.0, 0.5);
  auto point = std::make_shared<LinkPointMap>(*robot, "panda_link8", Eigen::Vector3d::Zero());
  for (auto mode : {FaultyLeaf::Mode::NaN, FaultyLeaf::Mode::Inf, FaultyLeaf::Mode::Fail}) {
    RmpTree clean(robot), faulty(robot);
    for (RmpTree* tree : {&clean, &faulty}) {
      const NodeId hand = tree->addTaskMap(tree->root(), "hand", point);
      tree->addLeaf(hand, "reach", reach);
      tree->addLeaf(tree->root(), "posture", posture);
    }
    const NodeId bad = faulty.addLeaf(*faulty.findNode("/tree/hand"), "broken", std::make_shared<FaultyLeaf>(3, mode));
    TreeData clean_data = clean.createData(), faulty_data = faulty.createData();
    std::mt19937 rng(45);
    for (int step = 0; step < 3; ++step) {
      const Eigen::VectorXd q = test::randomConfiguration(*robot, rng), v = test::randomVelocity(*robot, rng);
      const Eigen::VectorXd expected = clean.step(clean_data, q, v, 0.0);
      const Eigen::VectorXd qdd = faulty.step(faulty_data, q, v, 0.0);
      CHECK(qdd.allFinite());
      CHECK(qdd == expected);
      REQUIRE(faulty_data.faultsThisStep().size() == 1);
      CHECK(faulty.node(faulty_data.faultsThisStep()[0]).path == "/tree/hand/broken");
      CHECK(faulty_data.status(bad) ==
            (mode == FaultyLeaf::Mode::Fail ? NodeStatus::Failed : NodeStatus::NonFinite));
      CHECK(faulty_data.faultCount(bad) == static_cast<std::uint64_t>(step + 1));
    }
  }
}

TEST_CASE("a map that fails excludes its subtree and the rest still resolves", "[tree][faults]") {
  RmpTree tree(3);
  const NodeId distance = tree.addTaskMap(tree.root(), "distance", std::make_shared<DistanceToPointMap>(
                                                                       Eigen::Vector3d::Zero()));
  const NodeId below = tree.addLeaf(distance, "push", std::make_shared<WavyLeaf>(1, 11));
  tree.addLeaf(tree.root(), "keep", std::make_shared<WavyLeaf>(3, 12));
  TreeData data = tree.createData();
  const Eigen::VectorXd qdd = tree.step(data, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 0.0);
  CHECK(qdd.allFinite());
  CHECK(data.status(distance) == NodeStatus::Failed);
  CHECK(data.status(below) == NodeStatus::ParentExcluded);
  CHECK(data.faultsThisStep() == std::vector<NodeId>{distance});
  // Away from the centre the map works again and the fault list empties.
  tree.step(data, Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 0, 0), 0.0);
  CHECK(data.status(below) == NodeStatus::Active);
  CHECK(data.faultsThisStep().empty());
  CHECK(data.faultCount(distance) == 1);
}

TEST_CASE("disabled and zero-weight nodes are skipped as if absent", "[tree]") {
  RmpTree with(3), without(3);
  for (RmpTree* tree : {&with, &without}) tree->addLeaf(tree->root(), "a", std::make_shared<WavyLeaf>(3, 13));
  const NodeId extra = with.addLeaf(with.root(), "b", std::make_shared<WavyLeaf>(3, 14));
  TreeData with_data = with.createData(), without_data = without.createData();
  const Eigen::VectorXd y = Eigen::Vector3d(0.1, 0.2, 0.3), yd = Eigen::Vector3d(-0.3, 0.2, 0.1);
  const Eigen::VectorXd expected = without.step(without_data, y, yd, 0.0);
  with_data.setEnabled(extra, false);
  CHECK(with.step(with_data, y, yd, 0.0) == expected);
  CHECK(with_data.status(extra) == NodeStatus::Disabled);
  with_data.setEnabled(extra, true);
  with_data.setWeight(extra, 0.0);
  CHECK(with.step(with_data, y, yd, 0.0) == expected);
  with_data.setWeight(extra, std::numeric_limits<double>::quiet_NaN());
  CHECK(with_data.weight(extra) == 0.0);
  with_data.setWeight(extra, 1.0);
  CHECK_FALSE(with.step(with_data, y, yd, 0.0) == expected);
}

TEST_CASE("building a wrong tree gives a message with the path and the sizes", "[tree][errors]") {
  RmpTree tree(4);
  const NodeId linear = tree.addTaskMap(tree.root(), "linear", std::make_shared<LinearMap>(
                                                                   Eigen::MatrixXd::Ones(3, 4), Eigen::VectorXd::Zero(3)));
  const NodeId leaf = tree.addLeaf(linear, "leaf", std::make_shared<WavyLeaf>(3, 15), {1.0, true, "test/wavy"});
  REQUIRE_THROWS_WITH(tree.addLeaf(linear, "two", std::make_shared<WavyLeaf>(2, 16), {1.0, true, "test/wavy"}),
                      "/tree/linear/two (test/wavy): error: acts on a space of dimension 2, but its parent has dimension 3");
  REQUIRE_THROWS_WITH(tree.addTaskMap(linear, "wrong", std::make_shared<LinearMap>(
                                                           Eigen::MatrixXd::Ones(2, 4), Eigen::VectorXd::Zero(2))),
                      "/tree/linear/wrong: error: expects a parent of dimension 4, but its parent has dimension 3");
  REQUIRE_THROWS_WITH(tree.addLeaf(leaf, "child", std::make_shared<WavyLeaf>(3, 17)),
                      "/tree/linear/leaf/child: error: cannot add a child under '/tree/linear/leaf', which is a leaf policy; "
                      "only task maps and the root have children");
  REQUIRE_THROWS_WITH(tree.addLeaf(linear, "leaf", std::make_shared<WavyLeaf>(3, 18)),
                      "/tree/linear/leaf: error: '/tree/linear' already has a child named 'leaf'");
  REQUIRE_THROWS_WITH(tree.addLeaf(linear, "a/b", std::make_shared<WavyLeaf>(3, 19)),
                      "/tree/linear/a/b: error: a node name must be non-empty and contain no '/', got 'a/b'");
  REQUIRE_THROWS_WITH(tree.addLeaf(linear, "heavy", std::make_shared<WavyLeaf>(3, 20), {-1.0}),
                      "/tree/linear/heavy: error: weight must be finite and >= 0, got -1.000000");
  REQUIRE_THROWS_WITH(tree.addLeaf(99, "lost", std::make_shared<WavyLeaf>(3, 21)),
                      "error: cannot add leaf 'lost': parent id 99 does not exist (the tree has 3 nodes)");
  CHECK(tree.findNode("/tree/linear/leaf") == leaf);
  CHECK_FALSE(tree.findNode("/tree/linear/missing").has_value());
}

TEST_CASE("a TreeData from another tree is refused", "[tree][errors]") {
  RmpTree small(2), big(3);
  big.addLeaf(big.root(), "leaf", std::make_shared<WavyLeaf>(3, 22));
  const TreeData data = small.createData();
  REQUIRE_THROWS_WITH(big.checkData(data),
                      "error: this TreeData was made for another tree (1 nodes, root dimension 2; this tree has 2 "
                      "nodes, root dimension 3); make it with createData()");
}

TEST_CASE("the allocation-free symmetric eigen-solver agrees with Eigen's", "[resolve]") {
  std::mt19937 rng(46);
  for (int n : {1, 2, 3, 7, 12, 30}) {
    Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
    Eigen::MatrixXd A = B + B.transpose();
    if (n > 2) A.col(0) = A.col(1), A.row(0) = A.row(1);  // a repeated row: singular, with a zero eigenvalue
    Eigen::MatrixXd work = A, V(n, n);
    Eigen::VectorXd values(n);
    REQUIRE(symmetricEigenInPlace(work, V, values) >= 0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> reference(A);
    INFO("n = " << n);
    CHECK((values - reference.eigenvalues()).norm() < 1e-12 * std::max(1.0, A.norm()));
    CHECK((V * values.asDiagonal() * V.transpose() - A).norm() < 1e-12 * std::max(1.0, A.norm()));
    CHECK((V.transpose() * V - Eigen::MatrixXd::Identity(n, n)).norm() < 1e-12);
  }
}

TEST_CASE("issue 22's point among spheres: the three tree shapes give the flat fixed-size loop's acceleration",
          "[tree][point_obstacles]") {
  namespace po = point_obstacles;
  for (int n : {1, 10, 100}) {
    const po::Problem problem = po::makeProblem(n);
    const Eigen::VectorXd x = problem.x, xd = problem.xd;
    for (bool curvature : {false, true}) {
      const Eigen::Vector3d reference = po::flatAcceleration(problem, curvature);
      REQUIRE(reference.norm() > 0.1);  // a non-trivial acceleration to compare against
      for (po::Shape shape : {po::Shape::MapAndLeaf, po::Shape::OneLeaf, po::Shape::Batch}) {
        const RmpTree tree = po::makeTree(problem, shape, curvature);
        TreeData data = tree.createData();
        const Eigen::VectorXd qdd = tree.step(data, x, xd, 0.0);
        INFO("n = " << n << ", curvature " << curvature << ", shape " << static_cast<int>(shape) << ", tree "
                    << qdd.transpose() << ", flat " << reference.transpose());
        CHECK(data.faultsThisStep().empty());
        CHECK((qdd - reference).norm() <= 1e-12 * reference.norm());
      }
    }
    // The curvature terms change the answer (else the comparison above would not test them).
    CHECK((po::flatAcceleration(problem, true) - po::flatAcceleration(problem, false)).norm() > 1e-6);
  }
}

namespace {
/// A leaf that hides the DiagonalMetricLeaf capability of another: the tree takes its full n x n metric.
class FullMetricView : public LeafPolicy {
 public:
  explicit FullMetricView(std::shared_ptr<const LeafPolicy> inner) : inner_(std::move(inner)) {}
  int dim() const override { return inner_->dim(); }
  bool evaluate(const LeafInput& in, LeafOutput& out, Workspace* workspace) const override {
    return inner_->evaluate(in, out, workspace);
  }

 private:
  std::shared_ptr<const LeafPolicy> inner_;
};

/// A diagonal-metric leaf whose evaluateDiagonal() writes NaN into m, or throws.
class FaultyDiagonalLeaf : public LeafPolicy, public DiagonalMetricLeaf {
 public:
  explicit FaultyDiagonalLeaf(bool throws) : throws_(throws) {}
  int dim() const override { return kAnyDimension; }
  bool evaluate(const LeafInput&, LeafOutput& out, Workspace*) const override {
    out.M.diagonal().setConstant(1.0);
    return true;
  }
  bool evaluateDiagonal(const LeafInput&, Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd> m,
                        Workspace*) const override {
    if (throws_) throw std::runtime_error("diagonal leaf failure");
    m[0] = std::numeric_limits<double>::quiet_NaN();
    return true;
  }

 private:
  bool throws_;
};
}  // namespace

TEST_CASE("a diagonal-metric leaf is pulled back as its full metric is, and its faults are caught per node",
          "[tree][faults]") {
  namespace po = point_obstacles;
  const po::Problem problem = po::makeProblem(12);
  auto distances = std::make_shared<po::SphereDistancesMap>(problem.spheres);
  std::vector<double> radii(problem.spheres.size(), 0.1);
  auto avoid = std::make_shared<po::SphereDistancesLeaf>(radii, po::ObstacleGains{});
  const Eigen::VectorXd x = problem.x, xd = problem.xd;
  for (bool curvature : {false, true}) {
    TreeOptions options;
    options.curvature_terms = curvature;
    RmpTree diagonal(3, options), full(3, options);
    const NodeId map = diagonal.addTaskMap(diagonal.root(), "obstacles", distances);
    const NodeId leaf = diagonal.addLeaf(map, "avoid", avoid);
    const NodeId full_map = full.addTaskMap(full.root(), "obstacles", distances);
    full.addLeaf(full_map, "avoid", std::make_shared<FullMetricView>(avoid));
    REQUIRE(diagonal.node(leaf).diagonal != nullptr);
    TreeData diagonal_data = diagonal.createData(), full_data = full.createData();
    const Eigen::VectorXd expected = full.step(full_data, x, xd, 0.0);
    CHECK(diagonal.step(diagonal_data, x, xd, 0.0) == expected);  // the same sums, bit for bit
    CHECK(diagonal_data.M(leaf) == full_data.M(leaf));
    CHECK(diagonal_data.f(leaf) == full_data.f(leaf));
    CHECK(diagonal_data.M(map) == full_data.M(map));
    CHECK(diagonal_data.M(leaf).diagonal().minCoeff() > 0.0);
  }
  for (bool throws : {false, true}) {
    RmpTree clean(3), faulty(3);
    for (RmpTree* tree : {&clean, &faulty}) tree->addLeaf(tree->root(), "target", std::make_shared<po::SoftTargetLeaf>(
                                                                                      problem.goal, po::TargetGains{}));
    const NodeId map = faulty.addTaskMap(faulty.root(), "obstacles", distances);
    const NodeId bad = faulty.addLeaf(map, "broken", std::make_shared<FaultyDiagonalLeaf>(throws));
    TreeData clean_data = clean.createData(), faulty_data = faulty.createData();
    const Eigen::VectorXd expected = clean.step(clean_data, x, xd, 0.0);
    CHECK(faulty.step(faulty_data, x, xd, 0.0) == expected);
    CHECK(faulty_data.status(bad) == (throws ? NodeStatus::Threw : NodeStatus::NonFinite));
    CHECK(faulty_data.lastFault(bad) == faulty_data.status(bad));
    CHECK(std::string(faulty_data.lastFaultText(bad)) == (throws ? "diagonal leaf failure" : ""));
    CHECK(faulty_data.lastFault(map) == NodeStatus::Active);  // never faulted
    CHECK(faulty_data.status(map) == NodeStatus::NoContribution);
    CHECK(faulty_data.faultsThisStep() == std::vector<NodeId>{bad});
  }
}

namespace {
/// x = A y with A 5 x 3 (15 entries in J: the finiteness check's groups of four and its tail), J̇ẏ = (1, ..., 5);
/// one chosen entry of one output buffer (0 x, 1 ẋ, 2 J, 3 J̇ẏ) set to NaN or Inf, or none (buffer -1).
class PoisonedLinearMap : public TaskMap {
 public:
  PoisonedLinearMap(int buffer, Eigen::Index entry, double poison) : buffer_(buffer), entry_(entry), poison_(poison) {
    A_ = Eigen::MatrixXd(5, 3);
    A_ << 1, 0, 2, 0, 1, 0, 3, 1, 0, 0, 2, 1, 1, 1, 1;
  }
  int dim() const override { return 5; }
  std::string checkParent(const ParentSpace&) const override { return {}; }
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override {
    out.x.noalias() = A_ * in.y;
    out.xd.noalias() = A_ * in.yd;
    out.J = A_;
    if (in.curvature) out.Jdot_yd = Eigen::VectorXd::LinSpaced(5, 1.0, 5.0);
    double* buffers[] = {out.x.data(), out.xd.data(), out.J.data(), out.Jdot_yd.data()};
    if (buffer_ >= 0) buffers[buffer_][entry_] = poison_;
    return true;
  }

 private:
  int buffer_;
  Eigen::Index entry_;
  double poison_;
  Eigen::MatrixXd A_;
};
}  // namespace

TEST_CASE("a map's NaN or Inf in any entry of x, xd, J or its curvature term is caught, the last only when read",
          "[tree][faults]") {
  const Eigen::Vector3d y(0.3, -0.2, 0.5), yd(0.1, 0.4, -0.3);
  const Eigen::Index sizes[] = {5, 5, 15, 5};
  for (bool curvature : {false, true}) {
    TreeOptions options;
    options.curvature_terms = curvature;
    RmpTree clean(3, options);
    clean.addLeaf(clean.root(), "keep", std::make_shared<WavyLeaf>(3, 21));
    TreeData clean_data = clean.createData();
    const Eigen::VectorXd expected = clean.step(clean_data, y, yd, 0.0);
    for (int buffer = 0; buffer < 4; ++buffer)
      for (Eigen::Index entry = 0; entry < sizes[buffer]; ++entry)
        for (double poison : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity()}) {
          RmpTree faulty(3, options);
          faulty.addLeaf(faulty.root(), "keep", std::make_shared<WavyLeaf>(3, 21));
          const NodeId map =
              faulty.addTaskMap(faulty.root(), "poisoned", std::make_shared<PoisonedLinearMap>(buffer, entry, poison));
          faulty.addLeaf(map, "push", std::make_shared<WavyLeaf>(5, 22));
          TreeData data = faulty.createData();
          const Eigen::VectorXd qdd = faulty.step(data, y, yd, 0.0);
          INFO("curvature " << curvature << ", buffer " << buffer << ", entry " << entry << ", value " << poison);
          if (buffer == 3 && !curvature) {  // J̇ẏ is not read: not a fault
            CHECK(data.status(map) == NodeStatus::Active);
            CHECK(data.faultsThisStep().empty());
          } else {
            CHECK(data.status(map) == NodeStatus::NonFinite);
            CHECK(data.faultsThisStep() == std::vector<NodeId>{map});
            CHECK(data.faultCount(map) == 1);
            CHECK(qdd == expected);
          }
        }
  }
}

namespace {
/// A map that passes every call to another one, telling it that J̇ẏ is read (what the maps saw before they could
/// skip it).
class CurvatureAlwaysMap : public TaskMap {
 public:
  explicit CurvatureAlwaysMap(std::shared_ptr<const TaskMap> map) : map_(std::move(map)) {}
  int dim() const override { return map_->dim(); }
  std::string checkParent(const ParentSpace& parent) const override { return map_->checkParent(parent); }
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace* workspace) const override {
    const TaskMapInput always{in.y, in.yd, in.kinematics, in.t, true};
    return map_->evaluate(always, out, workspace);
  }

 private:
  std::shared_ptr<const TaskMap> map_;
};
}  // namespace

TEST_CASE("with the curvature terms off the maps skip J̇ẏ and the acceleration does not change", "[tree]") {
  namespace po = point_obstacles;
  const po::Problem problem = po::makeProblem(5);
  auto distance = std::make_shared<DistanceToPointMap>(Eigen::Vector3d(0.4, -0.1, 0.2));
  for (bool curvature : {false, true}) {
    TreeOptions options;
    options.curvature_terms = curvature;
    RmpTree skipping(3, options), computing(3, options);
    NodeId map = 0;
    for (RmpTree* tree : {&skipping, &computing}) {
      map = tree->addTaskMap(tree->root(), "distance",
                             tree == &skipping ? std::shared_ptr<const TaskMap>(distance)
                                               : std::make_shared<CurvatureAlwaysMap>(distance));
      tree->addLeaf(map, "push", std::make_shared<WavyLeaf>(1, 23));
      tree->addLeaf(tree->root(), "keep", std::make_shared<WavyLeaf>(3, 24));
    }
    TreeData skipping_data = skipping.createData(), computing_data = computing.createData();
    const Eigen::VectorXd qdd = skipping.step(skipping_data, problem.x, problem.xd, 0.0);
    CHECK(qdd == computing.step(computing_data, problem.x, problem.xd, 0.0));  // bit for bit
    // J̇ẏ of a distance: (|ẏ|² − ḋ²)/d, positive for a velocity not along the radius.
    const double d = computing_data.x(map)[0], speed = computing_data.xd(map)[0];
    const double jdot_yd = (problem.xd.squaredNorm() - speed * speed) / d;
    REQUIRE(jdot_yd > 1e-3);
    CHECK(computing_data.JdotYd(map)[0] == Approx(jdot_yd).epsilon(1e-13));
    CHECK(skipping_data.JdotYd(map)[0] == (curvature ? computing_data.JdotYd(map)[0] : 0.0));
  }
}

namespace {
/// x = A y with A of `rows` rows whose first `used` are random (seeded) and the rest zero, J̇ẏ random on the used
/// rows; it declares TaskMapOutput::rows_in_use = `declared` (−1: not at all), and may put NaN into a row past it.
class PartlyUsedRowsMap : public TaskMap {
 public:
  PartlyUsedRowsMap(int rows, int cols, int used, Eigen::Index declared, bool poison_unused = false)
      : A_(Eigen::MatrixXd::Zero(rows, cols)), Jdot_yd_(Eigen::VectorXd::Zero(rows)), declared_(declared),
        poison_unused_(poison_unused) {
    std::mt19937 rng(static_cast<unsigned>(rows * 131 + cols * 7 + used));
    std::normal_distribution<double> normal;
    for (int i = 0; i < used; ++i) {
      Jdot_yd_[i] = normal(rng);
      for (int j = 0; j < cols; ++j) A_(i, j) = normal(rng);
    }
  }
  int dim() const override { return static_cast<int>(A_.rows()); }
  std::string checkParent(const ParentSpace&) const override { return {}; }
  bool evaluate(const TaskMapInput& in, TaskMapOutput& out, Workspace*) const override {
    out.x.noalias() = A_ * in.y;
    out.xd.noalias() = A_ * in.yd;
    out.J = A_;
    if (in.curvature) out.Jdot_yd = Jdot_yd_;
    if (poison_unused_ && declared_ < A_.rows()) {
      out.J(A_.rows() - 1, 0) = std::numeric_limits<double>::quiet_NaN();
      out.Jdot_yd[A_.rows() - 1] = std::numeric_limits<double>::infinity();
    }
    out.rows_in_use = declared_;
    return true;
  }

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd Jdot_yd_;
  Eigen::Index declared_;
  bool poison_unused_;
};

/// A per-row leaf with a diagonal metric: f_i = sin(x_i + i) − ẋ_i / 2, m_i = 1 + (i mod 5) / 4, non-zero on every
/// row (also the rows a map does not use).
class PerRowLeaf : public LeafPolicy, public DiagonalMetricLeaf {
 public:
  int dim() const override { return kAnyDimension; }
  bool evaluate(const LeafInput& in, LeafOutput& out, Workspace* workspace) const override {
    Eigen::VectorXd m(in.x.size());
    evaluateDiagonal(in, out.f, m, workspace);
    out.M.diagonal() = m;
    return true;
  }
  bool evaluateDiagonal(const LeafInput& in, Eigen::Ref<Eigen::VectorXd> f, Eigen::Ref<Eigen::VectorXd> m,
                        Workspace*) const override {
    for (Eigen::Index i = 0; i < in.x.size(); ++i) {
      f[i] = std::sin(in.x[i] + static_cast<double>(i)) - 0.5 * in.xd[i];
      m[i] = 1.0 + static_cast<double>(i % 5) / 4.0;
    }
    return true;
  }
};

/// q̈, the root's f and M of a root of dimension n with a WavyLeaf and the map below it with a PerRowLeaf (or, dense,
/// a WavyLeaf of the map's dimension: a full metric).
struct PartlyUsedResult {
  Eigen::VectorXd qdd, f, M;
  NodeStatus status;
  std::vector<NodeId> faults;
};
PartlyUsedResult stepPartlyUsed(std::shared_ptr<const TaskMap> map, int n, bool curvature, bool dense) {
  TreeOptions options;
  options.curvature_terms = curvature;
  RmpTree tree(n, options);
  tree.addLeaf(tree.root(), "keep", std::make_shared<WavyLeaf>(n, 25));
  const NodeId node = tree.addTaskMap(tree.root(), "rows", std::move(map));
  const int rows = tree.node(node).dim;
  if (dense)
    tree.addLeaf(node, "push", std::make_shared<WavyLeaf>(rows, 26));
  else
    tree.addLeaf(node, "push", std::make_shared<PerRowLeaf>());
  TreeData data = tree.createData();
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(n, -0.4, 0.6), yd = Eigen::VectorXd::LinSpaced(n, 0.3, -0.2);
  PartlyUsedResult result;
  result.qdd = tree.step(data, y, yd, 0.0);
  result.f = data.f(tree.root());
  result.M = Eigen::Map<const Eigen::VectorXd>(data.M(tree.root()).data(), n * n);
  result.status = data.status(node);
  result.faults = data.faultsThisStep();
  return result;
}
}  // namespace

TEST_CASE("a map that declares the rows it uses gives the result of every row bit for bit", "[tree]") {
  for (int n : {1, 3, 7, 9})
    for (int rows : {1, 20, 40, 195, 320, 700})
      for (int used : {0, 1, 15, 16, 17, 33, rows / 2, rows - 1, rows}) {
        if (used < 0 || used > rows) continue;
        for (bool curvature : {false, true})
          for (bool dense : {false, true}) {
            if (dense && rows > 40) continue;  // a dense metric costs rows³ per step (and reads every row anyway)
            INFO("root " << n << ", rows " << rows << ", used " << used << ", curvature " << curvature
                         << ", dense metric " << dense);
            const auto every =
                stepPartlyUsed(std::make_shared<PartlyUsedRowsMap>(rows, n, used, -1), n, curvature, dense);
            const auto declared =
                stepPartlyUsed(std::make_shared<PartlyUsedRowsMap>(rows, n, used, used), n, curvature, dense);
            REQUIRE(every.status == NodeStatus::Active);
            REQUIRE(declared.status == NodeStatus::Active);
            CHECK(declared.qdd == every.qdd);  // == on doubles: bit for bit (no NaN here)
            CHECK(declared.f == every.f);
            CHECK(declared.M == every.M);
          }
      }
}

TEST_CASE("rows past a map's declared rows in use are not read, and more rows than it has is a fault", "[tree][faults]") {
  for (bool curvature : {false, true}) {
    INFO("curvature " << curvature);
    const auto clean = stepPartlyUsed(std::make_shared<PartlyUsedRowsMap>(40, 7, 12, 12), 7, curvature, false);
    const auto poisoned = stepPartlyUsed(std::make_shared<PartlyUsedRowsMap>(40, 7, 12, 12, true), 7, curvature, false);
    CHECK(poisoned.status == NodeStatus::Active);
    CHECK(poisoned.qdd == clean.qdd);
    const auto undeclared = stepPartlyUsed(std::make_shared<PartlyUsedRowsMap>(40, 7, 12, -1, true), 7, curvature, false);
    CHECK(undeclared.status == NodeStatus::NonFinite);
    const auto too_many = stepPartlyUsed(std::make_shared<PartlyUsedRowsMap>(40, 7, 12, 41), 7, curvature, false);
    CHECK(too_many.status == NodeStatus::Failed);
    CHECK(too_many.faults.size() == 1);
    CHECK(too_many.qdd.allFinite());
  }
}

namespace {
/// A leaf whose evaluate() throws a std::runtime_error with a given text.
class ThrowingLeaf : public LeafPolicy {
 public:
  explicit ThrowingLeaf(std::string text) : text_(std::move(text)) {}
  int dim() const override { return kAnyDimension; }
  bool evaluate(const LeafInput&, LeafOutput&, Workspace*) const override { throw std::runtime_error(text_); }

 private:
  std::string text_;
};
}  // namespace

TEST_CASE("what a leaf threw is kept per node, cut to the buffer, without an allocation", "[tree][faults]") {
  RmpTree tree(3);
  tree.addLeaf(tree.root(), "keep", std::make_shared<WavyLeaf>(3, 27));
  const std::string long_text(500, 'x');
  const NodeId thrower = tree.addLeaf(tree.root(), "throws", std::make_shared<ThrowingLeaf>(long_text));
  TreeData data = tree.createData();
  const Eigen::Vector3d y(0.1, 0.2, 0.3), yd(0.0, 0.1, 0.0);
  tree.step(data, y, yd, 0.0);  // the first step may set up what the exception machinery needs
  test::startCountingAllocations(true);
  tree.step(data, y, yd, 0.0);
  const std::size_t allocations = test::stopCountingAllocations();
  CHECK(allocations <= 2);  // the plugin's throw: the exception object and its message; the tree adds none
  CHECK(data.status(thrower) == NodeStatus::Threw);
  CHECK(data.faultCount(thrower) == 2);
  CHECK(std::string(data.lastFaultText(thrower)) == long_text.substr(0, TreeData::kFaultTextSize - 1));
}
