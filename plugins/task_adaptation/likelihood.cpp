#include "likelihood.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include <rmpkit/symmetric_eigen.hpp>

namespace rmpkit::plugins {

namespace {
// aᵀMb by rows, as plain loops: M * b would make a temporary on the heap, and Eigen's strided row dot products cost
// more than the few multiplications of a 2 × 2 or 3 × 3 metric.
double form(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::VectorXd>& a,
            const Eigen::Ref<const Eigen::VectorXd>& b) {
  const Eigen::Index n = M.rows();
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double row = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) row += M(i, j) * b[j];
    sum += a[i] * row;
  }
  return sum;
}
}  // namespace

double largestEigenvalue(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::MatrixXd& scratch, Eigen::MatrixXd& vectors,
                         Eigen::VectorXd& values) {
  switch (M.rows()) {
    case 1:
      return M(0, 0);
    case 2: {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver;
      solver.computeDirect(Eigen::Matrix2d(M), Eigen::EigenvaluesOnly);
      return solver.eigenvalues()[1];
    }
    case 3: {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
      solver.computeDirect(Eigen::Matrix3d(M), Eigen::EigenvaluesOnly);
      return solver.eigenvalues()[2];
    }
    default:
      scratch = M;
      if (symmetricEigenInPlace(scratch, vectors, values) < 0) return std::numeric_limits<double>::quiet_NaN();
      return values.maxCoeff();
  }
}

double awayFromOptimum(const Eigen::Ref<const Eigen::MatrixXd>& M, double lambda_max,
                       const Eigen::Ref<const Eigen::VectorXd>& d, double goal_radius, double epsilon) {
  const double shaped = lambda_max > epsilon ? form(M, d, d) / lambda_max : 0.0;
  return -std::expm1(-0.5 * shaped / (goal_radius * goal_radius));
}

TaskLikelihood taskLikelihood(const Eigen::Ref<const Eigen::MatrixXd>& M, double lambda_max,
                              const Eigen::Ref<const Eigen::VectorXd>& d, const Eigen::Ref<const Eigen::VectorXd>& v,
                              const LikelihoodParams& params) {
  TaskLikelihood result;
  const double T = params.horizon;
  // dᵀMd, vᵀMv and vᵀMd in one pass over M (symmetric: vᵀMd = dᵀMv).
  double dd = 0.0, vv = 0.0, vd = 0.0;
  const Eigen::Index n = M.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    double Md = 0.0, Mv = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) Md += M(i, j) * d[j], Mv += M(i, j) * v[j];
    dd += d[i] * Md;
    vv += v[i] * Mv;
    vd += v[i] * Md;
  }
  const double norm_d = std::sqrt(std::max(dd, 0.0)), norm_v = std::sqrt(std::max(vv, 0.0));
  if (norm_v > params.epsilon) {
    const double after = std::sqrt(std::max(dd - 2.0 * T * vd + T * T * vv, 0.0));  // ‖d − T v‖_M
    const double agreement = std::clamp((norm_d - after) / (T * norm_v), -1.0, 1.0);
    const double speed2 = v.squaredNorm(), v0 = params.slow_speed;
    result.cosine = agreement * speed2 / (speed2 + v0 * v0);
  }
  result.conditional = 0.5 * (1.0 + result.cosine);
  const double shaped = lambda_max > params.epsilon ? dd / lambda_max : 0.0;
  result.prior = params.p_min + (1.0 - params.p_min) * std::exp(-0.5 * shaped / (params.sigma * params.sigma));
  result.likelihood = result.conditional * result.prior;
  return result;
}

double targetWeight(Sharpening sharpening, bool is_leader, double p, double p_leader, double hysteresis,
                    double temperature, double exponent) {
  if (is_leader) return 1.0;
  const double bar = p_leader + hysteresis;  // what a rival must reach to take over
  switch (sharpening) {
    case Sharpening::Softmax:
      return std::min(1.0, std::exp(-(bar - p) / temperature));
    case Sharpening::Power:
      return bar > 0.0 ? std::min(1.0, std::pow(std::max(p, 0.0) / bar, exponent)) : 1.0;
    case Sharpening::Winner:
      return 0.0;
  }
  return 0.0;
}

}  // namespace rmpkit::plugins
