// The likelihood, prior and sharpening of task adaptation (docs/task_adaptation.md), free of the tree: unit-testable alone.
#pragma once

#include <Eigen/Core>

namespace rmpkit::plugins {

/// The likelihood of one mission policy from its own task space (docs/task_adaptation.md, Eqs. 7–10 and the prior).
struct TaskLikelihood {
  double cosine = 0.0;       ///< e g: the direction agreement along the horizon, weighted by the evidence
  double conditional = 0.5;  ///< P_cond = ½ (1 + cos)
  double prior = 1.0;        ///< P_prior = p_min + (1 − p_min) exp(−½ dᵀ(M/λ_max)d / σ²)
  double likelihood = 0.5;   ///< P = P_cond · P_prior
};

/// Constants of the likelihood (task units: m or rad).
struct LikelihoodParams {
  double sigma = 1.0;         ///< prior width σ
  double p_min = 0.05;        ///< prior floor
  double horizon = 0.2;       ///< T: how far ahead (s) the desired velocity is followed to judge its direction
  double slow_speed = 0.05;   ///< v₀: desired motions much slower than this (task units/s) say little
  double epsilon = 1e-9;      ///< norms below count as zero
};

/// P of a policy with metric M (symmetric PSD, largest eigenvalue lambda_max > 0), way to its goal d = x* − x and the
/// desired velocity v = B(ḣ_R + K u_H) in its space.
/// [choice] Eq. 9's cosine is taken along a short horizon T: g = (‖d‖_M − ‖d − Tv‖_M) / (T‖v‖_M) ∈ [−1, 1], which is
/// cos(v, d) for a goal far compared to T‖v‖ and turns to −1 at the optimum, where any motion leads away (the
/// cosine is undefined there); it is weighted by the evidence e = ‖v‖²/(‖v‖² + v₀²), so that a near-zero desired
/// motion gives the guard's ½ smoothly. cos = e g, P_cond = ½(1 + cos).
TaskLikelihood taskLikelihood(const Eigen::MatrixXd& M, double lambda_max, const Eigen::VectorXd& d,
                              const Eigen::VectorXd& v, const LikelihoodParams& params);

/// λ_max of a symmetric metric M (n × n): the largest diagonal entry if M is diagonal; for n = 2 the closed form
/// (a + c)/2 + √(((a − c)/2)² + b²); for n = 3 Eigen's computeDirect (relative error about 1e-15, near 1e-8 where
/// the two largest eigenvalues nearly coincide); else by cyclic Jacobi in the pre-sized scratch (n × n, n × n, n);
/// NaN if that does not converge or M holds a NaN. No allocation.
double largestEigenvalue(const Eigen::MatrixXd& M, Eigen::MatrixXd& scratch, Eigen::MatrixXd& vectors,
                         Eigen::VectorXd& values);

/// w = 1 − exp(−½ dᵀ(M/λ_max)d / r²): 0 at the policy's optimum, 1 away from it (r = goal_radius).
double awayFromOptimum(const Eigen::MatrixXd& M, double lambda_max, const Eigen::VectorXd& d, double goal_radius,
                       double epsilon);

/// How target weights α̂ are drawn from the likelihoods of a conflict group.
enum class Sharpening { Softmax, Power, Winner };

/// α̂_j for a group member with likelihood p, given the leader's likelihood p_leader and the hysteresis margin h:
/// the leader gets 1; softmax exp(−(p_leader + h − p)/τ), power (p/(p_leader + h))^n, winner 0; all in [0, 1].
double targetWeight(Sharpening sharpening, bool is_leader, double p, double p_leader, double hysteresis,
                    double temperature, double exponent);

}  // namespace rmpkit::plugins
