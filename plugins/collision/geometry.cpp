#include "geometry.hpp"
#include "support_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rmpkit::collision {
namespace {

double clamp01(double v) { return std::min(1.0, std::max(0.0, v)); }

/// The two ends of a swept sphere's core in the world (equal for a sphere).
void coreEnds(const Shape& shape, const Pose& pose, Eigen::Vector3d& p0, Eigen::Vector3d& p1) {
  const Eigen::Vector3d axis = pose.R.col(2) * shape.half_length;
  if (shape.kind == Shape::Kind::Capsule) {
    p0 = pose.t - axis;
    p1 = pose.t + axis;
  } else {
    p0 = p1 = pose.t;
  }
}

/// Two swept spheres: closest points of their cores, d = |c_a − c_b| − r_a − r_b, H = (I − nnᵀ)/|c_a − c_b|.
void sweptSweptDistance(const Shape& a, const Pose& pose_a, const Shape& b, const Pose& pose_b, PairGeometry& out) {
  Eigen::Vector3d a0, a1, b0, b1;
  coreEnds(a, pose_a, a0, a1);
  coreEnds(b, pose_b, b0, b1);
  double s = 0.0, t = 0.0;
  closestSegmentParameters(a0, a1, b0, b1, s, t);
  const Eigen::Vector3d ea = a1 - a0, eb = b1 - b0;
  out.c_a = a0 + s * ea;
  out.c_b = b0 + t * eb;
  const Eigen::Vector3d delta = out.c_a - out.c_b;
  const double rho = delta.norm();
  out.free_count = 0;
  if (rho > 1e-12) {
    out.normal = delta / rho;
    out.H = (Eigen::Matrix3d::Identity() - out.normal * out.normal.transpose()) / rho;
    out.exact = true;
    constexpr double kInterior = 1e-9;
    if (a.kind == Shape::Kind::Capsule && s > kInterior && s < 1.0 - kInterior)
      out.free[out.free_count] = ea, out.free_side[out.free_count++] = 0;
    if (b.kind == Shape::Kind::Capsule && t > kInterior && t < 1.0 - kInterior)
      out.free[out.free_count] = -eb, out.free_side[out.free_count++] = 1;
  } else {
    // Cores meet: any direction is a normal; take the one between the shapes' centres, else z.
    const Eigen::Vector3d centres = pose_a.t - pose_b.t;
    out.normal = centres.norm() > 1e-12 ? Eigen::Vector3d(centres.normalized()) : Eigen::Vector3d::UnitZ();
    out.H.setZero();
    out.exact = false;
  }
  out.distance = rho - a.radius - b.radius;
  out.witness_a = out.c_a - a.radius * out.normal;
  out.witness_b = out.c_b + b.radius * out.normal;
}

/// D, ∇D, Hessian and nearest point of a point to a box or a half-space obstacle (world).
void pointObstacleDistance(const Shape& b, const Pose& pose_b, const Eigen::Vector3d& p, double& D, Eigen::Vector3d& n,
                           Eigen::Matrix3d& H, Eigen::Vector3d& nearest) {
  if (b.kind == Shape::Kind::Plane) {
    n = pose_b.R.col(2);
    D = n.dot(p - pose_b.t);
    H.setZero();
    nearest = p - D * n;
  } else {
    pointBoxDistance(pose_b, b.half_size, p, D, n, H, nearest);
  }
}

/// A swept sphere against a box or a half-space (translating obstacle): min over the core of D − r.
void sweptObstacleDistance(const Shape& a, const Pose& pose_a, const Shape& b, const Pose& pose_b, PairGeometry& out) {
  Eigen::Vector3d a0, a1;
  coreEnds(a, pose_a, a0, a1);
  const Eigen::Vector3d ea = a1 - a0;
  double D = 0.0;
  Eigen::Vector3d n, nearest;
  Eigen::Matrix3d H;
  double s = 0.0;
  if (a.kind == Shape::Kind::Capsule) {
    // D is convex along the segment: bisection on the sign of dD/ds = ∇D · e_a, which needs ∇D only (not the
    // Hessian and nearest point of pointBoxDistance, the bulk of its cost; the same operations give the same ∇D).
    auto slope = [&](double at) {
      if (b.kind == Shape::Kind::Box) return pointBoxGradient(pose_b, b.half_size, a0 + at * ea).dot(ea);
      pointObstacleDistance(b, pose_b, a0 + at * ea, D, n, H, nearest);
      return n.dot(ea);
    };
    if (slope(0.0) >= 0.0) {
      s = 0.0;
    } else if (slope(1.0) <= 0.0) {
      s = 1.0;
    } else {
      double lo = 0.0, hi = 1.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (slope(mid) < 0.0 ? lo : hi) = mid;
      }
      s = 0.5 * (lo + hi);
    }
  }
  out.c_a = a0 + s * ea;
  pointObstacleDistance(b, pose_b, out.c_a, D, n, H, nearest);
  out.c_b = nearest;
  out.normal = n;
  out.H = H;
  out.distance = D - a.radius;
  out.exact = true;
  out.free_count = 0;
  const double G = ea.dot(H * ea);
  if (a.kind == Shape::Kind::Capsule && s > 1e-9 && s < 1.0 - 1e-9 && G > 1e-9 * ea.squaredNorm())
    out.free[0] = ea, out.free_side[0] = 0, out.free_count = 1;
  out.witness_a = out.c_a - a.radius * n;
  out.witness_b = nearest;
}

/// A box, mesh or cylinder against a half-space: the lowest point of the shape along the plane's normal.
void supportPlaneDistance(const Shape& a, const Pose& pose_a, const Pose& pose_b, PairGeometry& out) {
  const Eigen::Vector3d n = pose_b.R.col(2);
  double lowest = std::numeric_limits<double>::infinity();
  auto consider = [&](const Eigen::Vector3d& p) {
    const double h = n.dot(p - pose_b.t);
    if (h < lowest) lowest = h, out.c_a = p;
  };
  if (a.kind == Shape::Kind::Box) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1 ? 1 : -1) * a.half_size.x(), (k & 2 ? 1 : -1) * a.half_size.y(),
                                   (k & 4 ? 1 : -1) * a.half_size.z());
      consider(pose_a.transformPoint(corner));
    }
  } else if (a.kind == Shape::Kind::Mesh) {
    for (const auto& v : a.mesh->vertices) consider(pose_a.transformPoint(v));
  } else {  // cylinder: the lowest rim point
    const Eigen::Vector3d axis = pose_a.R.col(2);
    const double z = n.dot(axis);
    const Eigen::Vector3d radial = n - z * axis;
    Eigen::Vector3d p = pose_a.t - (z >= 0 ? 1.0 : -1.0) * a.half_length * axis;
    if (radial.norm() > 1e-12) p -= a.radius * radial.normalized();
    consider(p);
  }
  out.distance = lowest;
  out.normal = n;
  out.c_b = out.c_a - lowest * n;
  out.witness_a = out.c_a;
  out.witness_b = out.c_b;
  out.H.setZero();
  out.free_count = 0;
  // A vertex is fixed on the body, so nᵀ a(vertex) is exact; a cylinder's rim point slides (fixed-witness value).
  out.exact = a.kind != Shape::Kind::Cylinder;
}

}  // namespace

const char* kindName(Shape::Kind kind) {
  switch (kind) {
    case Shape::Kind::Sphere: return "sphere";
    case Shape::Kind::Capsule: return "capsule";
    case Shape::Kind::Box: return "box";
    case Shape::Kind::Plane: return "plane";
    case Shape::Kind::Cylinder: return "cylinder";
    case Shape::Kind::Mesh: return "mesh";
  }
  return "unknown";
}

void computeBound(Shape& shape) {
  shape.bound_center = shape.origin.t;
  switch (shape.kind) {
    case Shape::Kind::Sphere: shape.bound_radius = shape.radius; break;
    case Shape::Kind::Capsule: shape.bound_radius = shape.half_length + shape.radius; break;
    case Shape::Kind::Box: shape.bound_radius = shape.half_size.norm(); break;
    case Shape::Kind::Cylinder: shape.bound_radius = std::hypot(shape.half_length, shape.radius); break;
    case Shape::Kind::Plane: shape.bound_radius = std::numeric_limits<double>::infinity(); break;
    case Shape::Kind::Mesh: {
      Eigen::Vector3d low = shape.mesh->vertices[0], high = low;
      for (const auto& v : shape.mesh->vertices) low = low.cwiseMin(v), high = high.cwiseMax(v);
      const Eigen::Vector3d centre = 0.5 * (low + high);
      double radius = 0.0;
      for (const auto& v : shape.mesh->vertices) radius = std::max(radius, (v - centre).norm());
      shape.bound_center = shape.origin.transformPoint(centre);
      shape.bound_radius = radius;
      break;
    }
  }
}

bool analytic(const Shape& a, const Shape& b) {
  if (a.sweptSphere()) return b.sweptSphere() || b.kind == Shape::Kind::Box || b.kind == Shape::Kind::Plane;
  return b.kind == Shape::Kind::Plane;
}

void distance(const Shape& a, const Pose& pose_a, const Shape& b, const Pose& pose_b, PairGeometry& out) {
  if (a.sweptSphere() && b.sweptSphere()) {
    sweptSweptDistance(a, pose_a, b, pose_b, out);
  } else if (a.sweptSphere()) {
    sweptObstacleDistance(a, pose_a, b, pose_b, out);
    // A capsule's core inside a box: min over the core of D is the depth of its deepest point, not of the segment
    // (a core through a thin plate reads the plate's half thickness); the support functions give the segment's.
    if (a.kind == Shape::Kind::Capsule && b.kind == Shape::Kind::Box && out.distance + a.radius < 0.0)
      supportDistance(supportShape(a, pose_a), supportShape(b, pose_b), out);
  } else {
    supportPlaneDistance(a, pose_a, pose_b, out);
  }
}

namespace {
/// A point seen from a box: its coordinates in the box frame, the nearest point of the box's volume (clamped) and
/// outside = |local − clamped| (0 inside); inside, the nearest face's axis and depth below it; the unit normal n_local
/// (box frame) of the signed distance's gradient.
struct BoxPoint {
  Eigen::Vector3d local, clamped, delta, n_local;
  double outside = 0.0, depth = 0.0;
  int axis = 0;
};

BoxPoint boxPoint(const Pose& box, const Eigen::Vector3d& h, const Eigen::Vector3d& p) {
  BoxPoint b;
  b.local = box.R.transpose() * (p - box.t);
  b.clamped = b.local.cwiseMax(-h).cwiseMin(h);
  b.delta = b.local - b.clamped;
  b.outside = b.delta.norm();
  if (b.outside > 0.0) {
    b.n_local = b.delta / b.outside;
  } else {
    b.depth = h[0] - std::abs(b.local[0]);
    for (int i = 1; i < 3; ++i)
      if (h[i] - std::abs(b.local[i]) < b.depth) b.depth = h[i] - std::abs(b.local[i]), b.axis = i;
    b.n_local.setZero();
    b.n_local[b.axis] = b.local[b.axis] >= 0.0 ? 1.0 : -1.0;
  }
  return b;
}
}  // namespace

Eigen::Vector3d pointBoxGradient(const Pose& box, const Eigen::Vector3d& h, const Eigen::Vector3d& p) {
  return box.R * boxPoint(box, h, p).n_local;
}

void pointBoxDistance(const Pose& box, const Eigen::Vector3d& h, const Eigen::Vector3d& p, double& D,
                      Eigen::Vector3d& n, Eigen::Matrix3d& H, Eigen::Vector3d& nearest) {
  const BoxPoint b = boxPoint(box, h, p);
  n = box.R * b.n_local;
  if (b.outside > 0.0) {
    // Outside: the distance to the clamped point; curved (H ≠ 0) only across the clamped axes beyond a face.
    D = b.outside;
    Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i)
      if (b.local[i] != b.clamped[i]) P(i, i) = 1.0;
    H = box.R * ((P - b.n_local * b.n_local.transpose()) / b.outside) * box.R.transpose();
    nearest = box.transformPoint(b.clamped);
  } else {
    // Inside: minus the depth below the nearest face; flat.
    D = -b.depth;
    H.setZero();
    Eigen::Vector3d face = b.local;
    face[b.axis] = b.n_local[b.axis] * h[b.axis];
    nearest = box.transformPoint(face);
  }
}

void closestSegmentParameters(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                              const Eigen::Vector3d& q1, double& s, double& t) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-20;
  if (a <= kTiny && e <= kTiny) {
    s = t = 0.0;
    return;
  }
  if (a <= kTiny) {
    s = 0.0;
    t = clamp01(f / e);
    return;
  }
  const double c = d1.dot(r);
  if (e <= kTiny) {
    t = 0.0;
    s = clamp01(-c / a);
    return;
  }
  const double b = d1.dot(d2), denominator = a * e - b * b;
  // Parallel segments (denominator 0): any s works for the infinite lines; start from s = 0.
  s = denominator > 1e-14 * a * e ? clamp01((b * f - c * e) / denominator) : 0.0;
  t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = clamp01(-c / a);
  } else if (t > 1.0) {
    t = 1.0;
    s = clamp01((b - c) / a);
  }
}

}  // namespace rmpkit::collision
