// The separating-axis test for overlapping convex polytopes. With D = A ⊕ (−B), f(n) = min_{p∈A} n·p − max_{p∈B} n·p
// = min_{x∈D} n·x, and sd = max over unit n of f (support_distance.cpp's file comment). When the origin lies in the
// polytope D, that maximum is at n = −m for an outward facet normal m of D, and D's facets are A's faces, (−B)'s faces
// and the parallelograms of an edge of A and an edge of B whose arcs cross on the Gauss map (Gregorius, "The
// Separating Axis Test between Convex Polyhedra", GDC 2013). So the largest f over these candidates is sd exactly.
#include "polytope_distance.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <Eigen/Geometry>

namespace rmpkit::collision {

Polytope boxPolytope(const Eigen::Vector3d& h) {
  Polytope p;
  for (int i = 0; i < 8; ++i)
    p.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) p.normals.push_back(sign * Eigen::Vector3d::Unit(axis));  // face 2·axis (+), 2·axis+1 (−)
  // An edge along `axis` joins vertex i (bit `axis` clear) and i + 2^axis; it lies on the faces of the other two axes
  // on the sides of i's bits.
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < 8; ++i) {
      if (i & (1 << axis)) continue;
      const int other1 = (axis + 1) % 3, other2 = (axis + 2) % 3;
      PolytopeEdge e;
      e.v0 = i;
      e.v1 = i | (1 << axis);
      e.face0 = 2 * other1 + ((i & (1 << other1)) ? 0 : 1);
      e.face1 = 2 * other2 + ((i & (1 << other2)) ? 0 : 1);
      p.edges.push_back(e);
    }
  return p;
}

Polytope cylinderPrism(double r, double h, int sides) {
  Polytope p;
  const double circumradius = r / std::cos(M_PI / sides);
  for (int k = 0; k < sides; ++k) {
    const double angle = 2.0 * M_PI * k / sides;
    for (double z : {-h, h}) p.vertices.emplace_back(circumradius * std::cos(angle), circumradius * std::sin(angle), z);
  }
  // Face k: the side between corners k and k + 1 (normal at the middle angle); then the caps −z, +z.
  for (int k = 0; k < sides; ++k) {
    const double middle = 2.0 * M_PI * (k + 0.5) / sides;
    p.normals.emplace_back(std::cos(middle), std::sin(middle), 0.0);
  }
  p.normals.emplace_back(0.0, 0.0, -1.0);
  p.normals.emplace_back(0.0, 0.0, 1.0);
  const int bottom = sides, top = sides + 1;
  for (int k = 0; k < sides; ++k) {
    const int next = (k + 1) % sides, before = (k + sides - 1) % sides;
    p.edges.push_back(PolytopeEdge{2 * k, 2 * k + 1, before, k});            // vertical, between sides k − 1 and k
    p.edges.push_back(PolytopeEdge{2 * k, 2 * next, k, bottom});             // bottom rim
    p.edges.push_back(PolytopeEdge{2 * k + 1, 2 * next + 1, k, top});        // top rim
  }
  return p;
}

Polytope hullPolytope(const ConvexHull& hull) {
  Polytope p;
  p.vertices = hull.vertices;
  std::vector<int> face_of(hull.planes.size());
  for (std::size_t t = 0; t < hull.planes.size(); ++t) {
    const Eigen::Vector3d n = hull.planes[t].head<3>();
    int found = -1;
    for (std::size_t k = 0; k < p.normals.size() && found < 0; ++k)
      if ((p.normals[k] - n).norm() < 1e-9) found = static_cast<int>(k);
    if (found < 0) found = static_cast<int>(p.normals.size()), p.normals.push_back(n);
    face_of[t] = found;
  }
  std::map<std::pair<int, int>, int> first_face;  // an edge (lower vertex, higher) → the face of its first triangle
  for (std::size_t t = 0; t < hull.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int i = hull.triangles[t][static_cast<std::size_t>(k)], j = hull.triangles[t][static_cast<std::size_t>((k + 1) % 3)];
      const auto key = std::make_pair(std::min(i, j), std::max(i, j));
      const auto it = first_face.find(key);
      if (it == first_face.end()) {
        first_face.emplace(key, face_of[t]);
      } else if (it->second != face_of[t]) {
        p.edges.push_back(PolytopeEdge{key.first, key.second, it->second, face_of[t]});
      }
    }
  return p;
}

PolytopeView viewOf(const Polytope& polytope, const Pose& pose) {
  PolytopeView v;
  v.vertices = polytope.vertices.data();
  v.vertex_count = static_cast<int>(polytope.vertices.size());
  v.normals = polytope.normals.data();
  v.normal_count = static_cast<int>(polytope.normals.size());
  v.edges = polytope.edges.data();
  v.edge_count = static_cast<int>(polytope.edges.size());
  v.pose = pose;
  return v;
}

PolytopeView SmallPolytope::view(const Pose& pose) const {
  PolytopeView v;
  v.vertices = vertices;
  v.vertex_count = vertex_count;
  v.normals = normals;
  v.normal_count = vertex_count == 3 ? 2 : 0;
  v.edges = edges;
  v.edge_count = vertex_count == 3 ? 3 : 1;
  v.pose = pose;
  return v;
}

SmallPolytope trianglePolytope(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2) {
  SmallPolytope s;
  s.vertex_count = 3;
  s.vertices[0] = p0, s.vertices[1] = p1, s.vertices[2] = p2;
  s.normals[0] = (p1 - p0).cross(p2 - p0).normalized();
  s.normals[1] = -s.normals[0];
  for (int k = 0; k < 3; ++k) s.edges[k] = PolytopeEdge{k, (k + 1) % 3, 0, 1};
  return s;
}

SmallPolytope segmentPolytope(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
  SmallPolytope s;
  s.vertex_count = 2;
  s.vertices[0] = p0, s.vertices[1] = p1;
  s.edges[0] = PolytopeEdge{0, 1, -1, -1};
  return s;
}

namespace {

/// max over the view's vertices of m·p (world direction m, m) and the vertex that attains it.
double maxAlong(const PolytopeView& p, const Eigen::Vector3d& m, int& index) {
  const Eigen::Vector3d local = p.pose.R.transpose() * m;
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < p.vertex_count; ++i) {
    const double x = local.dot(p.vertices[i]);
    if (x > best) best = x, index = i;
  }
  return best + m.dot(p.pose.t);
}

/// The mean (world) of the view's vertices within rounding of max m·p: one point of a tied face or edge, so that a
/// face resting on a face reads its centre, not one corner.
Eigen::Vector3d extremePoint(const PolytopeView& p, const Eigen::Vector3d& m) {
  int index = 0;
  const double top = maxAlong(p, m, index) - m.dot(p.pose.t);
  const Eigen::Vector3d local = p.pose.R.transpose() * m;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (int i = 0; i < p.vertex_count; ++i)
    if (local.dot(p.vertices[i]) >= top - 1e-12 * (1.0 + std::abs(top))) sum += p.vertices[i], ++count;
  return p.pose.transformPoint(sum / count);
}

/// Of the view's edges parallel to edge `edge` (one with the same direction gives the same axis), the one lying
/// furthest along m (world): the edge of the contact.
int supportingEdge(const PolytopeView& p, int edge, const Eigen::Vector3d& m) {
  const Eigen::Vector3d local = p.pose.R.transpose() * m;
  const Eigen::Vector3d dir = (p.vertices[p.edges[edge].v1] - p.vertices[p.edges[edge].v0]).normalized();
  int best = edge;
  double top = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < p.edge_count; ++i) {
    const Eigen::Vector3d& v0 = p.vertices[p.edges[i].v0];
    const Eigen::Vector3d& v1 = p.vertices[p.edges[i].v1];
    if ((v1 - v0).normalized().cross(dir).norm() > 1e-9) continue;
    const double height = local.dot(v0 + v1);
    if (height > top) top = height, best = i;
  }
  return best;
}

/// Whether edge (a, b) of A and the edge of −B with face normals (c, d) (A's frame) form a facet of A ⊕ (−B): their arcs
/// cross on the Gauss map. An edge without two distinct faces (a flat polytope's) is kept: no pruning.
bool crossOnGaussMap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& d, const Eigen::Vector3d& dxc) {
  const Eigen::Vector3d bxa = b.cross(a);
  if (bxa.norm() <= 1e-12) return true;
  const double cba = c.dot(bxa), dba = d.dot(bxa), adc = a.dot(dxc), bdc = b.dot(dxc);
  return cba * dba < 0.0 && adc * bdc < 0.0 && cba * bdc > 0.0;
}

/// Whether edge i is in a DepthAxes mask: bit i of the first 32 edges; an edge past them (a hull's, a prism's) only
/// where the mask is the default, every edge.
bool inMask(unsigned mask, int i) { return i < 32 ? (mask >> i & 1u) != 0u : mask == ~0u; }

/// The best candidate so far: f, its n, and where it came from (0: a face of a, 1: of b, 2: edges edge_a, edge_b).
struct Best {
  double f = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  int kind = 0, edge_a = -1, edge_b = -1;
};

/// Both edge-pair candidates ±(e_a × e_b) of every pair that forms a facet; false at a separating one. Only pairs
/// of edges in depth may become best.
bool edgeCandidates(const PolytopeView& a, const PolytopeView& b, const DepthAxes& depth, Best& best) {
  const Eigen::Matrix3d b_in_a = a.pose.R.transpose() * b.pose.R;
  for (int j = 0; j < b.edge_count; ++j) {
    const PolytopeEdge& eb = b.edges[j];
    const Eigen::Vector3d dir_b = b_in_a * (b.vertices[eb.v1] - b.vertices[eb.v0]);
    bool prune = eb.face0 >= 0 && eb.face1 >= 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), d = Eigen::Vector3d::Zero(), dxc = Eigen::Vector3d::Zero();
    if (prune) {
      c = -(b_in_a * b.normals[eb.face0]);
      d = -(b_in_a * b.normals[eb.face1]);
      dxc = d.cross(c);
      prune = dxc.norm() > 1e-12;
    }
    for (int i = 0; i < a.edge_count; ++i) {
      const PolytopeEdge& ea = a.edges[i];
      if (prune && ea.face0 >= 0 && ea.face1 >= 0 &&
          !crossOnGaussMap(a.normals[ea.face0], a.normals[ea.face1], c, d, dxc))
        continue;
      const Eigen::Vector3d dir_a = a.vertices[ea.v1] - a.vertices[ea.v0];
      const Eigen::Vector3d axis = dir_a.cross(dir_b);
      const double norm = axis.norm();
      if (norm <= 1e-12 * dir_a.norm() * dir_b.norm()) continue;  // parallel: no facet of their own
      const Eigen::Vector3d n = a.pose.R * (axis / norm);
      for (double sign : {1.0, -1.0}) {
        int ia = 0, ib = 0;
        const double f = -maxAlong(a, -sign * n, ia) - maxAlong(b, sign * n, ib);
        if (f > 0.0) return false;
        if (f > best.f && inMask(depth.b_edges, j) && inMask(depth.a_edges, i)) best.f = f, best.n = sign * n, best.kind = 2, best.edge_a = i, best.edge_b = j;
      }
    }
  }
  return true;
}
}  // namespace

bool polytopeOverlap(const PolytopeView& a, const PolytopeView& b, PairGeometry& out, const DepthAxes& depth) {
  Best best;
  const bool a_faces_count = depth.a_faces;
  auto face = [&](const Eigen::Vector3d& n, int kind, bool counts) {
    int ia = 0, ib = 0;
    const double f = -maxAlong(a, -n, ia) - maxAlong(b, n, ib);
    if (f > best.f && counts) best.f = f, best.n = n, best.kind = kind;
    return f <= 0.0;
  };
  for (int k = 0; k < a.normal_count; ++k)
    if (!face(-(a.pose.R * a.normals[k]), 0, a_faces_count)) return false;
  for (int k = 0; k < b.normal_count; ++k)
    if (!face(b.pose.R * b.normals[k], 1, true)) return false;
  if (!edgeCandidates(a, b, depth, best)) return false;
  if (best.f == -std::numeric_limits<double>::infinity()) return false;  // nothing may give a depth (b without faces)
  const Eigen::Vector3d& n = best.n;
  if (best.kind == 0) {  // a's face: b's deepest point along n and its foot on that face
    out.c_b = extremePoint(b, n);
    out.c_a = out.c_b + best.f * n;
  } else if (best.kind == 1) {
    out.c_a = extremePoint(a, -n);
    out.c_b = out.c_a - best.f * n;
  } else {  // two edges: their closest points
    const PolytopeEdge& ea = a.edges[supportingEdge(a, best.edge_a, -n)];
    const PolytopeEdge& eb = b.edges[supportingEdge(b, best.edge_b, n)];
    const Eigen::Vector3d p0 = a.pose.transformPoint(a.vertices[ea.v0]), p1 = a.pose.transformPoint(a.vertices[ea.v1]);
    const Eigen::Vector3d q0 = b.pose.transformPoint(b.vertices[eb.v0]), q1 = b.pose.transformPoint(b.vertices[eb.v1]);
    double s = 0.0, t = 0.0;
    closestSegmentParameters(p0, p1, q0, q1, s, t);
    out.c_a = p0 + s * (p1 - p0);
    out.c_b = q0 + t * (q1 - q0);
  }
  out.distance = best.f;
  out.normal = n;
  fixedWitness(out);
  return true;
}

double segmentTriangleApart(const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, const Eigen::Vector3d& t0,
                            const Eigen::Vector3d& t1, const Eigen::Vector3d& t2, Eigen::Vector3d& on_segment,
                            Eigen::Vector3d& on_triangle) {
  const Eigen::Vector3d* v[3] = {&t0, &t1, &t2};
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    const double d = (p - q).norm();
    if (d < best) best = d, on_segment = p, on_triangle = q;
  };
  for (int k = 0; k < 3; ++k) {
    double s = 0.0, u = 0.0;
    const Eigen::Vector3d& e0 = *v[k];
    const Eigen::Vector3d& e1 = *v[(k + 1) % 3];
    closestSegmentParameters(q0, q1, e0, e1, s, u);
    consider(q0 + s * (q1 - q0), e0 + u * (e1 - e0));
  }
  const Eigen::Vector3d n = (t1 - t0).cross(t2 - t0).normalized();
  for (const Eigen::Vector3d* q : {&q0, &q1}) {
    const Eigen::Vector3d foot = *q - n.dot(*q - t0) * n;
    bool inside = true;  // on the inner side of the three edges
    for (int k = 0; k < 3 && inside; ++k) inside = n.dot((*v[(k + 1) % 3] - *v[k]).cross(foot - *v[k])) >= 0.0;
    if (inside) consider(*q, foot);
  }
  return best;
}

}  // namespace rmpkit::collision
