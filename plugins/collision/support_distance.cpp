// sd(A, B) = max over unit n of f(n), f(n) = min_{p∈A} n·p − max_{p∈B} n·p = −h_A(−n) − h_B(n), for apart and
// overlapping convex A, B alike (apart: the separating-plane theorem; overlapping: a translation t separates them
// only if t·n ≥ −f(n) for the plane's normal n, and −f(n) n does, so the depth is min_n −f(n)). With A and B as
// Minkowski sums (SupportShape), f(n) = n·w − Σ_k |n·u_k| − Σ_j r_j |n × a_j| − r_ball on the unit sphere
// (w = c_a − c_b; the segments, disks and balls of both shapes). f is smooth but on the great circles n ⊥ u_k (a
// support that is a whole segment: a cylinder's side, a box's edge or face) and at n = ±a_j (a cylinder's cap), so
// its maximum is at one of: a point where two circles cross or a disk axis (finitely many: each evaluated), a smooth
// maximum along one circle (sampled, then Newton in the angle), or a smooth maximum off all circles (sampled, then
// Newton on the sphere). Every candidate is a unit n, so f(candidate) ≤ sd, and the best of them is sd once the one
// of the maximiser's kind is found.
#include "support_distance.hpp"
#include "polytope_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace rmpkit::collision {
namespace {

/// The pair's kinks: w, the segments and disks of both shapes (b's with their sign for the witness of b), r_ball.
struct PairSupport {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 6> u;
  std::array<int, 6> u_side{};  ///< 0: a segment of a, 1: of b
  int segments = 0;
  std::array<Eigen::Vector3d, 2> axis;
  std::array<double, 2> radius{};
  std::array<int, 2> axis_side{};
  int disks = 0;
  double ball = 0.0;
};

PairSupport pairSupport(const SupportShape& a, const SupportShape& b) {
  PairSupport p;
  p.w = a.centre - b.centre;
  p.ball = a.ball + b.ball;
  for (int side = 0; side < 2; ++side) {
    const SupportShape& s = side == 0 ? a : b;
    for (int k = 0; k < s.segments; ++k) p.u[p.segments] = s.segment[k], p.u_side[p.segments++] = side;
    if (s.disk > 0.0) p.axis[p.disks] = s.disk_axis, p.radius[p.disks] = s.disk, p.axis_side[p.disks++] = side;
  }
  return p;
}

/// f(n) for unit n (m).
double value(const PairSupport& p, const Eigen::Vector3d& n) {
  double f = n.dot(p.w) - p.ball;
  for (int k = 0; k < p.segments; ++k) f -= std::abs(n.dot(p.u[k]));
  // |P n| = |n × a|, not √(1 − (n·a)²): near the axis the latter is the square root of a rounding error (1e-8).
  for (int j = 0; j < p.disks; ++j) f -= p.radius[j] * n.cross(p.axis[j]).norm();
  return f;
}

/// Euclidean gradient g and Hessian G of f's smooth piece at n with the signs of n·u_k (those of `at`) held, the
/// segment `skip` left out (0 along its circle), for Newton steps on the sphere.
void smoothPiece(const PairSupport& p, const Eigen::Vector3d& n, const Eigen::Vector3d& at, int skip,
                 Eigen::Vector3d& g, Eigen::Matrix3d& G) {
  g = p.w;
  G.setZero();
  for (int k = 0; k < p.segments; ++k)
    if (k != skip) g -= (at.dot(p.u[k]) >= 0.0 ? 1.0 : -1.0) * p.u[k];
  for (int j = 0; j < p.disks; ++j) {
    const double x = n.dot(p.axis[j]), phi = n.cross(p.axis[j]).norm(), phi2 = phi * phi;
    if (phi <= 1e-12) continue;  // on the disk's axis: a kink, not a smooth piece
    g += p.radius[j] * x / phi * p.axis[j];
    G += p.radius[j] / (phi2 * phi) * p.axis[j] * p.axis[j].transpose();
  }
}

/// Two unit vectors spanning the plane ⊥ v (unit).
void planeBasis(const Eigen::Vector3d& v, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d other = std::abs(v.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = v.cross(other).normalized();
  e2 = v.cross(e1);
}

/// Keeps n if f(n) beats the best so far.
void consider(const PairSupport& p, const Eigen::Vector3d& n, double& best, Eigen::Vector3d& best_n) {
  const double f = value(p, n);
  if (f > best) best = f, best_n = n;
}

/// Newton steps and step halvings per start: a smooth maximum is reached in a few steps from a sample; a maximum at a
/// kink (already a candidate of its own) is only approached, so more steps there cost time and gain nothing.
constexpr int kNewtonSteps = 16;
constexpr int kHalvings = 12;

/// Below this step (rad) Newton's method goes on without asking f to grow: near a maximum f changes by its rounding
/// alone (1e-17 m) over 1e-8 rad, so a test on f would stop n there, and J with it (its FD curvature by 1e-4).
constexpr double kPolish = 1e-6;

/// Newton's method on the circle n(θ) = cos θ e1 + sin θ e2 (⊥ segment `skip`) from θ; returns the best θ reached.
double circleNewton(const PairSupport& p, int skip, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double theta) {
  auto at = [&](double t) { return Eigen::Vector3d(std::cos(t) * e1 + std::sin(t) * e2); };
  double f = value(p, at(theta));
  for (int iteration = 0; iteration < kNewtonSteps; ++iteration) {
    const Eigen::Vector3d n = at(theta), t = -std::sin(theta) * e1 + std::cos(theta) * e2;
    Eigen::Vector3d g;
    Eigen::Matrix3d G;
    smoothPiece(p, n, n, skip, g, G);
    const double d1 = g.dot(t), d2 = t.dot(G * t) - g.dot(n);
    if (std::abs(d1) < 1e-15) break;
    double step = d2 < -1e-12 ? -d1 / d2 : (d1 > 0 ? 0.05 : -0.05);
    step = std::max(-0.3, std::min(0.3, step));
    if (d2 < -1e-12 && std::abs(step) < kPolish) {
      // Within 1e-6 rad f changes by its rounding only (quadratic at the maximum): Newton's step decides.
      const double candidate = value(p, at(theta + step));
      if (candidate < f - 1e-14) break;
      f = candidate, theta += step;
      if (std::abs(step) < 1e-16) break;
      continue;
    }
    bool improved = false;
    for (int halving = 0; halving < kHalvings && !improved; ++halving, step *= 0.5) {
      const double candidate = value(p, at(theta + step));
      if (candidate > f) f = candidate, theta += step, improved = true;
    }
    if (!improved) break;
  }
  return theta;
}

/// Newton's method on the sphere from n off every circle; returns the best n reached.
Eigen::Vector3d sphereNewton(const PairSupport& p, Eigen::Vector3d n) {
  double f = value(p, n);
  for (int iteration = 0; iteration < kNewtonSteps; ++iteration) {
    Eigen::Vector3d t1, t2, g;
    Eigen::Matrix3d G;
    planeBasis(n, t1, t2);
    smoothPiece(p, n, n, -1, g, G);
    const Eigen::Vector2d grad(g.dot(t1), g.dot(t2));
    if (grad.norm() < 1e-15) break;
    Eigen::Matrix2d hess;
    hess << t1.dot(G * t1), t1.dot(G * t2), t2.dot(G * t1), t2.dot(G * t2);
    hess -= g.dot(n) * Eigen::Matrix2d::Identity();
    Eigen::Vector2d step = 0.05 * grad / grad.norm();
    if (hess.determinant() > 1e-18 && hess.trace() < 0.0) step = -hess.inverse() * grad;
    if (step.norm() > 0.3) step *= 0.3 / step.norm();
    if (hess.determinant() > 1e-18 && hess.trace() < 0.0 && step.norm() < kPolish) {
      const Eigen::Vector3d m = (n + step.x() * t1 + step.y() * t2).normalized();
      const double candidate = value(p, m);
      if (candidate < f - 1e-14) break;
      f = candidate, n = m;
      if (step.norm() < 1e-16) break;
      continue;
    }
    bool improved = false;
    for (int halving = 0; halving < kHalvings && !improved; ++halving, step *= 0.5) {
      const Eigen::Vector3d m = (n + step.x() * t1 + step.y() * t2).normalized();
      const double candidate = value(p, m);
      if (candidate > f) f = candidate, n = m, improved = true;
    }
    if (!improved) break;
  }
  return n;
}

/// A fixed spread of unit directions (a Fibonacci sphere), made once.
const std::array<Eigen::Vector3d, 96>& sphereSamples() {
  static const std::array<Eigen::Vector3d, 96> samples = [] {
    std::array<Eigen::Vector3d, 96> s;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < 96; ++i) {
      const double z = 1.0 - (i + 0.5) * 2.0 / 96.0, rho = std::sqrt(1.0 - z * z);
      s[static_cast<std::size_t>(i)] = Eigen::Vector3d(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
    }
    return s;
  }();
  return samples;
}

/// The unit n that maximises f (see the file comment).
Eigen::Vector3d maximiser(const PairSupport& p) {
  double best = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  // Kinks: n ⊥ two segments, n along a disk's axis.
  for (int k = 0; k < p.segments; ++k)
    for (int l = k + 1; l < p.segments; ++l) {
      const Eigen::Vector3d c = p.u[k].cross(p.u[l]);
      if (c.norm() <= 1e-12 * p.u[k].norm() * p.u[l].norm()) continue;
      consider(p, c.normalized(), best, best_n);
      consider(p, -c.normalized(), best, best_n);
    }
  for (int j = 0; j < p.disks; ++j) consider(p, p.axis[j], best, best_n), consider(p, -p.axis[j], best, best_n);
  // Along each circle n ⊥ u_k: the best of 48 angles, then Newton.
  for (int k = 0; k < p.segments; ++k) {
    if (p.u[k].norm() <= 0.0) continue;
    Eigen::Vector3d e1, e2;
    planeBasis(p.u[k].normalized(), e1, e2);
    double theta = 0.0, top = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < 48; ++i) {
      const double t = 2.0 * M_PI * i / 48.0, f = value(p, std::cos(t) * e1 + std::sin(t) * e2);
      if (f > top) top = f, theta = t;
    }
    theta = circleNewton(p, k, e1, e2, theta);
    consider(p, std::cos(theta) * e1 + std::sin(theta) * e2, best, best_n);
  }
  // Off the circles: Newton from the two best samples and from the best so far.
  const auto& samples = sphereSamples();
  int first = 0, second = 1;
  double f_first = -std::numeric_limits<double>::infinity(), f_second = f_first;
  for (int i = 0; i < static_cast<int>(samples.size()); ++i) {
    const double f = value(p, samples[static_cast<std::size_t>(i)]);
    if (f > f_first) second = first, f_second = f_first, first = i, f_first = f;
    else if (f > f_second) second = i, f_second = f;
  }
  const Eigen::Vector3d start_best = best_n;
  for (const Eigen::Vector3d& start : {samples[static_cast<std::size_t>(first)], samples[static_cast<std::size_t>(second)], start_best})
    consider(p, sphereNewton(p, start), best, best_n);
  return best_n;
}

/// |n·u|/|u| or |n × a| below this: the support is the whole segment or cap (n is a kink of f).
constexpr double kFlat = 1e-7;

/// n moved onto the kink it is within kFlat of (a disk's axis, a segment's circle), if f is no lower there.
Eigen::Vector3d snapToKink(const PairSupport& p, Eigen::Vector3d n) {
  for (int j = 0; j < p.disks; ++j) {
    const Eigen::Vector3d axis = n.dot(p.axis[j]) >= 0.0 ? p.axis[j] : Eigen::Vector3d(-p.axis[j]);
    if ((n - axis).norm() < kFlat && value(p, axis) >= value(p, n) - 1e-15) return axis;
  }
  for (int k = 0; k < p.segments; ++k) {
    const double length = p.u[k].norm();
    if (length <= 0.0 || std::abs(n.dot(p.u[k])) >= kFlat * length) continue;
    const Eigen::Vector3d on = (n - n.dot(p.u[k]) / (length * length) * p.u[k]).normalized();
    if (value(p, on) >= value(p, n) - 1e-15) n = on;
  }
  return n;
}

/// The support points of a (towards −n) and b (towards n) as their cores (balls left out: a ball's support does not
/// turn with its body) and as surface witnesses, with p_a − p_b = d n: the points of a whole segment, edge, face or
/// cap (where n·u_k or n × a vanishes) chosen by least squares on the part of p_a − p_b across n. Into out: c_a,
/// c_b (cores), witness_a, witness_b, and the parameters that slide with the pair (free: a segment's σ u_k, a cap's
/// two in-plane directions, a rim's angle with its curvature r |n × a|); exact false where a free parameter is at its
/// bound or more than four slide (degenerate contacts: parallel faces).
void supportPoints(const SupportShape& a, const SupportShape& b, const Eigen::Vector3d& n, PairGeometry& out) {
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 10> free(3, 0);
  int columns = 0;
  Eigen::Matrix<double, 3, 10> direction;  // the free direction of each column (m per unit parameter)
  std::array<int, 10> owner{};
  std::array<bool, 10> disk{};  // the first of a cap's two columns: its point stays within the disk
  auto add = [&](const Eigen::Vector3d& v, int side, bool first_of_disk) {
    direction.col(columns) = v;
    owner[static_cast<std::size_t>(columns)] = side;
    disk[static_cast<std::size_t>(columns)] = first_of_disk;
    ++columns;
  };
  out.free_count = 0;
  out.exact = true;
  auto slide = [&](const Eigen::Vector3d& delta, int side, double curvature) {
    if (out.free_count == 4) {
      out.exact = false;
      return;
    }
    out.free[out.free_count] = (side == 0 ? 1.0 : -1.0) * delta;
    out.free_side[out.free_count] = side;
    out.free_curvature[out.free_count++] = curvature;
  };
  for (int side = 0; side < 2; ++side) {
    const SupportShape& s = side == 0 ? a : b;
    const Eigen::Vector3d m = side == 0 ? Eigen::Vector3d(-n) : n;  // the direction of this shape's support
    Eigen::Vector3d& core = side == 0 ? out.c_a : out.c_b;
    core = s.centre;
    for (int k = 0; k < s.segments; ++k) {
      const double x = m.dot(s.segment[k]);
      if (std::abs(x) <= kFlat * s.segment[k].norm()) add(s.segment[k], side, false);
      else core += (x > 0 ? 1.0 : -1.0) * s.segment[k];
    }
    if (s.disk > 0.0) {
      const Eigen::Vector3d radial = m - m.dot(s.disk_axis) * s.disk_axis;
      if (radial.norm() > kFlat) {
        const Eigen::Vector3d outward = radial.normalized();
        core += s.disk * outward;
        // The rim point at angle φ: ∂/∂φ = r (a × ρ̂), and n·∂²/∂φ² of the pair's relative core = r |n × a|.
        slide(s.disk * s.disk_axis.cross(outward), side, s.disk * radial.norm());
      } else {
        Eigen::Vector3d e1, e2;
        planeBasis(s.disk_axis, e1, e2);
        add(s.disk * e1, side, true);
        add(s.disk * e2, side, false);
      }
    }
  }
  if (columns > 0) {
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - n * n.transpose();
    free.resize(3, columns);
    for (int c = 0; c < columns; ++c)
      free.col(c) = (owner[static_cast<std::size_t>(c)] == 0 ? 1.0 : -1.0) * (across * direction.col(c));
    const Eigen::Vector3d residual = -(across * (out.c_a - out.c_b));
    using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 10, 10>;
    Small normal = free.transpose() * free;
    normal.diagonal().array() += 1e-14 * normal.diagonal().maxCoeff() + 1e-300;  // parallel free directions: the shortest x
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 10, 1> x = normal.ldlt().solve(free.transpose() * residual);
    for (int c = 0; c + 1 < columns; ++c)
      if (disk[static_cast<std::size_t>(c)] && x.segment<2>(c).norm() > 1.0) x.segment<2>(c).normalize(), out.exact = false;
    for (int c = 0; c < columns; ++c) {
      const double step = std::max(-1.0, std::min(1.0, x[c]));  // stays on the segment, edge, face or cap
      if (step != x[c]) out.exact = false;
      (owner[static_cast<std::size_t>(c)] == 0 ? out.c_a : out.c_b) += step * direction.col(c);
      slide(direction.col(c), owner[static_cast<std::size_t>(c)], 0.0);
    }
  }
  out.witness_a = out.c_a - a.ball * n;
  out.witness_b = out.c_b + b.ball * n;
}

}  // namespace

bool hasSupportShape(Shape::Kind kind) {
  return kind == Shape::Kind::Sphere || kind == Shape::Kind::Capsule || kind == Shape::Kind::Cylinder ||
         kind == Shape::Kind::Box;
}

SupportShape supportShape(const Shape& shape, const Pose& pose) {
  SupportShape s;
  s.centre = pose.t;
  switch (shape.kind) {
    case Shape::Kind::Sphere: s.ball = shape.radius; break;
    case Shape::Kind::Capsule:
      s.segment[s.segments++] = shape.half_length * pose.R.col(2);
      s.ball = shape.radius;
      break;
    case Shape::Kind::Cylinder:
      s.segment[s.segments++] = shape.half_length * pose.R.col(2);
      s.disk = shape.radius;
      s.disk_axis = pose.R.col(2);
      break;
    case Shape::Kind::Box:
      for (int k = 0; k < 3; ++k) s.segment[s.segments++] = shape.half_size[k] * pose.R.col(k);
      break;
    default: break;
  }
  return s;
}

void supportDistance(const SupportShape& a, const SupportShape& b, PairGeometry& out) {
  const PairSupport p = pairSupport(a, b);
  const Eigen::Vector3d n = snapToKink(p, maximiser(p));
  out.distance = value(p, n);
  out.normal = n;
  supportPoints(a, b, n, out);
  // F(n, σ) = n·(c_a(σ) − c_b(σ)) − r_ball is stationary at the answer; on the sphere its n-block is −ρ I with
  // ρ = n·(c_a − c_b), which eliminated gives H = (I − nnᵀ)/ρ (negative where the cores overlap).
  const double rho = n.dot(out.c_a - out.c_b);
  if (std::abs(rho) > 1e-9) {
    out.H = (Eigen::Matrix3d::Identity() - n * n.transpose()) / rho;
  } else {
    out.H.setZero();
    out.exact = false;
  }
  if (!out.exact) out.free_count = 0;
}

namespace {
/// The segment [q0, q1] apart from the hull (both in its frame): the least distance to the surface's triangles, each
/// at one of its edges (closest points of two segments) or, for an end of the segment above the triangle, at the
/// end's foot on it; exact. Fills out in the world (pose) as segmentHullDistance does.
void segmentHullApart(const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, const ConvexHull& hull, const Pose& pose,
                      PairGeometry& out) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d a_local = q0, b_local = q0;
  for (const auto& t : hull.triangles) {
    Eigen::Vector3d on_segment, on_triangle;
    const double d = segmentTriangleApart(q0, q1, hull.vertices[static_cast<std::size_t>(t[0])],
                                          hull.vertices[static_cast<std::size_t>(t[1])],
                                          hull.vertices[static_cast<std::size_t>(t[2])], on_segment, on_triangle);
    if (d < best) best = d, a_local = on_segment, b_local = on_triangle;
  }
  out.distance = best;
  if (best > 1e-12) out.normal = pose.R * (a_local - b_local) / best;
  out.c_a = out.witness_a = pose.transformPoint(a_local);
  out.c_b = out.witness_b = pose.transformPoint(b_local);
  out.H.setZero();
  out.free_count = 0;
  out.exact = false;
}

/// max_v n·v over the hull's vertices (hull frame, m).
double hullSupport(const ConvexHull& hull, const Eigen::Vector3d& n) {
  double h = -std::numeric_limits<double>::infinity();
  for (const auto& v : hull.vertices) h = std::max(h, n.dot(v));
  return h;
}
}  // namespace

void segmentHullDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const ConvexHull& hull, const Pose& pose,
                        PairGeometry& out) {
  const Eigen::Vector3d q0 = pose.R.transpose() * (p0 - pose.t), q1 = pose.R.transpose() * (p1 - pose.t);
  const Eigen::Vector3d e = q1 - q0;
  double best = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  int best_edge_a = -1, best_edge_b = -1;  // the hull edge of an e × E candidate, else −1
  auto consider = [&](const Eigen::Vector3d& n, int edge_a, int edge_b) {
    const double f = std::min(n.dot(q0), n.dot(q1)) - hullSupport(hull, n);
    if (f > best) best = f, best_n = n, best_edge_a = edge_a, best_edge_b = edge_b;
  };
  for (const auto& plane : hull.planes) consider(plane.head<3>(), -1, -1);
  for (const auto& t : hull.triangles)
    for (int k = 0; k < 3; ++k) {
      const int i = t[static_cast<std::size_t>(k)], j = t[static_cast<std::size_t>((k + 1) % 3)];
      if (i > j) continue;  // each edge once (its two triangles run along it both ways)
      const Eigen::Vector3d c = e.cross(hull.vertices[static_cast<std::size_t>(j)] - hull.vertices[static_cast<std::size_t>(i)]);
      if (c.norm() <= 1e-12 * std::max(e.norm(), 1e-300)) continue;
      consider(c.normalized(), i, j);
      consider(-c.normalized(), i, j);
    }
  if (best > 0.0) {  // a separating axis: apart, the nearest points of the segment and the surface's triangles
    segmentHullApart(q0, q1, hull, pose, out);
    return;
  }
  Eigen::Vector3d a_local, b_local;
  if (best_edge_a >= 0) {
    // n ⊥ e and ⊥ E: the closest points of the segment and the edge's lines, d n apart.
    double s = 0.0, t = 0.0;
    const Eigen::Vector3d& v0 = hull.vertices[static_cast<std::size_t>(best_edge_a)];
    const Eigen::Vector3d& v1 = hull.vertices[static_cast<std::size_t>(best_edge_b)];
    closestSegmentParameters(q0, q1, v0, v1, s, t);
    a_local = q0 + s * e;
    b_local = a_local - best * best_n;
  } else {
    // A face's normal: the segment's end deepest along −n (its middle if it lies along the face), d n above the face.
    const double x0 = best_n.dot(q0), x1 = best_n.dot(q1);
    a_local = std::abs(x0 - x1) <= kFlat * e.norm() ? Eigen::Vector3d(0.5 * (q0 + q1)) : (x0 < x1 ? q0 : q1);
    b_local = a_local - best * best_n;
  }
  out.distance = best;
  out.normal = pose.R * best_n;
  out.c_a = out.witness_a = pose.transformPoint(a_local);
  out.c_b = out.witness_b = pose.transformPoint(b_local);
  out.H.setZero();
  out.free_count = 0;
  out.exact = false;
}

}  // namespace rmpkit::collision
