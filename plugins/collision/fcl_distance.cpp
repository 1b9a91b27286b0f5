// Narrow FCL headers only: fcl/fcl.h costs seconds per translation unit.
//
// No heap allocation per query. FCL 0.7's top-level calls allocate (found with gdb, malloc after warm-up):
// - fcl::distance, primitive against mesh: 2, both in computeBV(primitive, tf2, node.model2_bv) of
//   setupMeshShapeDistanceOrientedNode (mesh_shape_distance_traversal_node-inl.h:405): the std::vector returned by
//   getBoundVertices (e.g. cylinder-inl.h:100) and the one in getRadiusAndOriginAndRectangleSize
//   (math/geometry-inl.h:729, through RSS fitn). Two primitives, or two meshes: none.
// - fcl::collide, overlapping primitives: the std::vector of contact points of
//   ShapeCollisionTraversalNode::leafTesting (shape_collision_traversal_node-inl.h:79), 1; GJK/EPA pairs also
//   EPA's two stores (EPA::initialize, epa-inl.h:116-117), 3 in all; box-box the local vector of
//   boxBoxIntersect (box_box-inl.h:861) too, 4 in all.
// So here: primitive-mesh builds FCL's own traversal node, with the primitive's OBBRSS fitted once in its own
// frame and moved to the world; an overlap calls FCL's narrow-phase routines (GJKSolver_indep::shapeIntersect,
// boxBox2, or GJK then an EPA kept in FclScratch) into a contact vector reserved in FclScratch.
// fclDistanceReference keeps the top-level calls, for the tests that compare the two.
#include "fcl_distance.hpp"
#include "polytope_distance.hpp"
#include "support_distance.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/geometry/shape/triangle_p.h>
#include <fcl/geometry/shape/utility.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/math/bv/utility.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/contact_point.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/epa.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/gjk.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/minkowski_diff.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/box_box.h>
#include <fcl/narrowphase/detail/traversal/collision_node.h>
#include <fcl/narrowphase/detail/traversal/distance/mesh_shape_distance_traversal_node.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

#include <rmpkit/errors.hpp>

namespace rmpkit::collision {

using Solver = fcl::detail::GJKSolver_indep<double>;

struct FclObject::Impl {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Shape::Kind kind = Shape::Kind::Sphere;
  bool is_mesh = false;  ///< a bounding-volume tree of triangles (not a hull)
  std::shared_ptr<const ConvexHull> hull;  ///< set for a mesh taken as its hull (geometry is an fcl::Convexd)
  std::shared_ptr<const TriangleMesh> mesh;  ///< a closed mesh's triangles, for the inside test (else null)
  Eigen::Vector3d low = Eigen::Vector3d::Zero(), high = Eigen::Vector3d::Zero();  ///< a closed mesh's bounding box (m)
  Eigen::Vector3d probe = Eigen::Vector3d::Zero();  ///< a point inside the shape, in its frame (m): origin or hull centroid
  fcl::OBBRSSd local_bv;  ///< a primitive's bounding volume in its own frame (what FCL fits in the world frame)
  std::shared_ptr<fcl::Sphered> centre;  ///< a sphere's centre (radius 0), for its distance to a mesh
  fcl::OBBRSSd centre_bv;                ///< the centre's bounding volume in its own frame
  double radius = 0.0;                   ///< a sphere's or capsule's radius (m)
  double half_length = 0.0;              ///< a capsule's half length (m)
  bool capsule = false;                  ///< a capsule: against a hull it goes by its core (capsuleHullDistance)
  std::shared_ptr<const Polytope> polytope;  ///< a box's or a hull's, for overlaps by the separating-axis test
  std::shared_ptr<const Polytope> prism;     ///< a cylinder's circumscribed prism (kPrismSides), against a hull
  std::vector<unsigned char> rim;  ///< a mesh kept as triangles: per triangle of its model, its edges on the rim
  Eigen::Vector3d bound_centre = Eigen::Vector3d::Zero();  ///< a bounding sphere's centre in the shape frame (m)
  double bound_radius = 0.0;                               ///< and its radius (m)
};

struct FclScratch::Impl {
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::CollisionRequestd collision_request;
  fcl::CollisionResultd collision_result;  ///< fclDistanceReference only
  std::vector<fcl::ContactPointd> contacts;
  /// One EPA for every overlap, with the sizes and tolerance that fcl::collide gives the one it makes per query
  /// (GJKSolver_indep's defaults, epa_tolerance = the request's gjk_tolerance); EPA::evaluate resets it.
  fcl::detail::EPA<double> epa;
  Impl()
      : epa(Solver().epa_max_face_num, Solver().epa_max_vertex_num, Solver().epa_max_iterations,
            collision_request.gjk_tolerance) {}
};

namespace {
/// The sides of the prism a cylinder takes against a hull when they overlap: it reads the depth at most
/// r (1 / cos(π / 128) − 1) ≈ 3.0e-4 r too deep (a 5 cm cylinder: 15 µm).
constexpr int kPrismSides = 128;

/// rimEdges of the model's triangles in the model's order (FCL reorders them when it builds the tree).
std::vector<unsigned char> modelRimEdges(const fcl::BVHModel<fcl::OBBRSSd>& model) {
  TriangleMesh mesh;
  mesh.vertices.assign(model.vertices, model.vertices + model.num_vertices);
  for (int t = 0; t < model.num_tris; ++t) {
    const fcl::Triangle& tri = model.tri_indices[t];
    mesh.triangles.push_back({static_cast<int>(tri[0]), static_cast<int>(tri[1]), static_cast<int>(tri[2])});
  }
  return rimEdges(mesh);
}
}  // namespace

FclObject::FclObject(const Shape& shape) : impl_(std::make_unique<Impl>()) {
  impl_->kind = shape.kind;
  switch (shape.kind) {
    case Shape::Kind::Sphere: impl_->geometry = std::make_shared<fcl::Sphered>(shape.radius); break;
    case Shape::Kind::Capsule:
      impl_->geometry = std::make_shared<fcl::Capsuled>(shape.radius, 2.0 * shape.half_length);
      break;
    case Shape::Kind::Cylinder:
      impl_->geometry = std::make_shared<fcl::Cylinderd>(shape.radius, 2.0 * shape.half_length);
      break;
    case Shape::Kind::Box: impl_->geometry = std::make_shared<fcl::Boxd>(2.0 * shape.half_size); break;  // full sides
    case Shape::Kind::Mesh: {
      if (shape.hull) {
        auto vertices = std::make_shared<const std::vector<Eigen::Vector3d>>(shape.hull->vertices);
        auto faces = std::make_shared<std::vector<int>>();
        for (const auto& t : shape.hull->triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
        impl_->geometry = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(shape.hull->triangles.size()),
                                                         std::shared_ptr<const std::vector<int>>(faces));
        impl_->hull = shape.hull;
        impl_->polytope = std::make_shared<const Polytope>(hullPolytope(*shape.hull));
        for (const auto& v : *vertices) impl_->probe += v / static_cast<double>(vertices->size());
        fcl::fit(vertices->data(), static_cast<int>(vertices->size()), impl_->local_bv);
        break;
      }
      impl_->probe = shape.mesh->vertices[0];
      if (shape.closed) {
        impl_->mesh = shape.mesh;
        impl_->low = impl_->high = shape.mesh->vertices[0];
        for (const auto& v : shape.mesh->vertices) impl_->low = impl_->low.cwiseMin(v), impl_->high = impl_->high.cwiseMax(v);
      }
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(shape.mesh->triangles.size());
      for (const auto& t : shape.mesh->triangles)
        triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
      model->beginModel();
      model->addSubModel(shape.mesh->vertices, triangles);
      model->endModel();
      impl_->geometry = model;
      impl_->is_mesh = true;
      impl_->rim = modelRimEdges(*model);
      break;
    }
    case Shape::Kind::Plane: throw Error("a half-space is handled without FCL");
  }
  impl_->geometry->computeLocalAABB();
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  switch (shape.kind) {
    case Shape::Kind::Sphere: fcl::computeBV(static_cast<const fcl::Sphered&>(*impl_->geometry), identity, impl_->local_bv); break;
    case Shape::Kind::Capsule: fcl::computeBV(static_cast<const fcl::Capsuled&>(*impl_->geometry), identity, impl_->local_bv); break;
    case Shape::Kind::Cylinder: fcl::computeBV(static_cast<const fcl::Cylinderd&>(*impl_->geometry), identity, impl_->local_bv); break;
    case Shape::Kind::Box: fcl::computeBV(static_cast<const fcl::Boxd&>(*impl_->geometry), identity, impl_->local_bv); break;
    default: break;
  }
  if (shape.kind == Shape::Kind::Box) impl_->polytope = std::make_shared<const Polytope>(boxPolytope(shape.half_size));
  impl_->bound_centre = impl_->probe;
  for (const auto& v : impl_->polytope ? impl_->polytope->vertices : std::vector<Eigen::Vector3d>())
    impl_->bound_radius = std::max(impl_->bound_radius, (v - impl_->probe).norm());
  if (shape.kind == Shape::Kind::Capsule) impl_->bound_radius = shape.half_length + shape.radius;
  if (shape.kind == Shape::Kind::Cylinder) impl_->bound_radius = std::hypot(shape.radius, shape.half_length);
  if (shape.kind == Shape::Kind::Cylinder) {
    impl_->radius = shape.radius, impl_->half_length = shape.half_length;
    impl_->prism = std::make_shared<const Polytope>(cylinderPrism(shape.radius, shape.half_length, kPrismSides));
  }
  if (shape.kind == Shape::Kind::Capsule) {
    impl_->capsule = true;
    impl_->radius = shape.radius;
    impl_->half_length = shape.half_length;
  }
  if (shape.kind == Shape::Kind::Sphere) {
    impl_->centre = std::make_shared<fcl::Sphered>(0.0);
    impl_->centre->computeLocalAABB();
    fcl::computeBV(*impl_->centre, identity, impl_->centre_bv);
    impl_->radius = shape.radius;
  }
}

FclObject::~FclObject() = default;

FclScratch::FclScratch() : impl_(std::make_unique<Impl>()) {
  impl_->request.enable_nearest_points = true;
  // Signed distance off on purpose: with it, FCL 0.7 answers an overlap by a collision query and aborts on an
  // assertion (distance-inl.h:177) when that query finds no contact, which happens for nearly touching
  // primitives. Off, an overlap returns -1, and the penetration comes from a collision query made here.
  impl_->request.enable_signed_distance = false;
  impl_->request.gjk_solver_type = fcl::GST_INDEP;
  impl_->request.distance_tolerance = 1e-9;
  impl_->collision_request.num_max_contacts = 1;
  impl_->collision_request.enable_contact = true;
  impl_->collision_request.gjk_solver_type = fcl::GST_INDEP;
  impl_->contacts.reserve(8);  // boxBox2 gives at most 4, GJK/EPA and the sphere routines 1
}

FclScratch::~FclScratch() = default;

namespace {
fcl::Transform3d transform(const Pose& pose) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = pose.R;
  tf.translation() = pose.t;
  return tf;
}

/// Calls f with the object's primitive (or hull) as its FCL type (not at all for a mesh: never asked for).
template <typename F>
void withPrimitive(const FclObject::Impl& o, F&& f) {
  if (o.hull) {
    f(static_cast<const fcl::Convexd&>(*o.geometry));
    return;
  }
  switch (o.kind) {
    case Shape::Kind::Sphere: f(static_cast<const fcl::Sphered&>(*o.geometry)); break;
    case Shape::Kind::Capsule: f(static_cast<const fcl::Capsuled&>(*o.geometry)); break;
    case Shape::Kind::Cylinder: f(static_cast<const fcl::Cylinderd&>(*o.geometry)); break;
    case Shape::Kind::Box: f(static_cast<const fcl::Boxd&>(*o.geometry)); break;
    default: break;
  }
}

/// fcl::distance of a mesh (first) and a primitive, as FCL 0.7 computes it (distance-inl.h: a GJKSolver_indep with
/// gjk_tolerance = distance_tolerance; distance_func_matrix-inl.h orientedBVHShapeDistance;
/// mesh_shape_distance_traversal_node-inl.h setupMeshShapeDistanceOrientedNode, then detail::distance), except the
/// primitive's OBBRSS: FCL fits it to the primitive's bound vertices in the world frame each query (two
/// std::vector), here it is the fit in the primitive's frame, made once, moved to the world. Both enclose the
/// primitive; the bounding volume only prunes and orders the triangles tested.
template <typename Primitive>
double meshPrimitiveDistance(const fcl::BVHModel<fcl::OBBRSSd>& mesh, const fcl::Transform3d& tf_mesh,
                             const Primitive& primitive, const fcl::OBBRSSd& local_bv, const fcl::Transform3d& tf_primitive,
                             const fcl::DistanceRequestd& request, fcl::DistanceResultd& result) {
  if (request.isSatisfied(result)) return result.min_distance;
  Solver solver;
  solver.gjk_tolerance = request.distance_tolerance;
  fcl::detail::MeshShapeDistanceTraversalNodeOBBRSS<Primitive, Solver> node;
  node.request = request;
  node.result = &result;
  node.model1 = &mesh;
  node.tf1 = tf_mesh;
  node.model2 = &primitive;
  node.tf2 = tf_primitive;
  node.nsolver = &solver;
  fcl::convertBV(local_bv.obb, tf_primitive, node.model2_bv.obb);
  fcl::convertBV(local_bv.rss, tf_primitive, node.model2_bv.rss);
  node.vertices = mesh.vertices;
  node.tri_indices = mesh.tri_indices;
  fcl::detail::distance(&node);
  return result.min_distance;
}

/// The pairs of our primitives that GJKSolver_indep::shapeIntersect answers by a routine of its own
/// (gjk_solver_indep-inl.h: FCL_GJK_INDEP_SHAPE_INTERSECT and _SHAPE_SHAPE_INTERSECT); the others by GJK and EPA.
template <typename A, typename B, typename X, typename Y>
constexpr bool kIsPair = std::is_same_v<A, X> && std::is_same_v<B, Y>;
template <typename A, typename B>
constexpr bool kOwnRoutine =
    kIsPair<A, B, fcl::Sphered, fcl::Sphered> || kIsPair<A, B, fcl::Sphered, fcl::Capsuled> ||
    kIsPair<A, B, fcl::Capsuled, fcl::Sphered> || kIsPair<A, B, fcl::Sphered, fcl::Boxd> ||
    kIsPair<A, B, fcl::Boxd, fcl::Sphered> || kIsPair<A, B, fcl::Sphered, fcl::Cylinderd> ||
    kIsPair<A, B, fcl::Cylinderd, fcl::Sphered>;

/// GJKSolver_indep::shapeIntersect(s1, tf1, s2, tf2, &contacts), as fcl::collide calls it (collision-inl.h:
/// gjk_tolerance = epa_tolerance = the request's gjk_tolerance; ShapeShapeCollide: the cached guess enabled, at its
/// initial value), without its allocations: the contacts go to a reserved vector; box-box calls boxBox2 as
/// boxBoxIntersect does, without its local vector; GJK/EPA pairs run ShapeIntersectIndepImpl::run's steps with
/// the EPA of FclScratch instead of a new one.
template <typename A, typename B>
bool intersect(const A& s1, const fcl::Transform3d& tf1, const B& s2, const fcl::Transform3d& tf2,
               FclScratch::Impl& s) {
  Solver solver;
  solver.gjk_tolerance = s.collision_request.gjk_tolerance;
  solver.epa_tolerance = s.collision_request.gjk_tolerance;
  solver.enableCachedGuess(true);
  s.contacts.clear();
  if constexpr (std::is_same_v<A, fcl::Boxd> && std::is_same_v<B, fcl::Boxd>) {
    int return_code = 0;
    Eigen::Vector3d normal;
    double depth = 0.0;
    fcl::detail::boxBox2(s1.side, tf1, s2.side, tf2, normal, &depth, &return_code, 4, s.contacts);
    return return_code != 0;
  } else if constexpr (kOwnRoutine<A, B>) {
    return solver.shapeIntersect(s1, tf1, s2, tf2, &s.contacts);
  } else {
    using GJK = fcl::detail::GJK<double>;
    using EPA = fcl::detail::EPA<double>;
    Eigen::Vector3d guess(1, 0, 0);
    if (solver.enable_cached_guess) guess = solver.cached_guess;
    fcl::detail::MinkowskiDiff<double> shape;
    shape.shapes[0] = &s1;
    shape.shapes[1] = &s2;
    shape.toshape1.noalias() = tf2.linear().transpose() * tf1.linear();
    shape.toshape0 = tf1.inverse(Eigen::Isometry) * tf2;
    GJK gjk(solver.gjk_max_iterations, solver.gjk_tolerance);
    if (gjk.evaluate(shape, -guess) != GJK::Inside) return false;
    if (s.epa.evaluate(gjk, -guess) == EPA::Failed) return false;
    Eigen::Vector3d w0 = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < s.epa.result.rank; ++i)
      w0.noalias() += shape.support(s.epa.result.c[i]->d, 0) * s.epa.result.p[i];
    // FCL 0.7 (gjk_solver_indep-inl.h) stores this contact with the depth negated and the normal in s1's frame, unlike
    // its other routines (depth > 0, world frame): an overlap read as a gap, pushed the wrong way once s1 turns.
    s.contacts.emplace_back(tf1.linear() * s.epa.normal, tf1 * (w0 - s.epa.normal * (s.epa.depth * 0.5)), s.epa.depth);
    return true;
  }
}

/// Whether FCL answers an overlap of these two primitives by GJK and EPA (a hull, or: no sphere, not box-box:
/// kOwnRoutine).
bool byEpa(const FclObject::Impl& a, const FclObject::Impl& b) {
  if (a.hull || b.hull) return true;
  return a.kind != Shape::Kind::Sphere && b.kind != Shape::Kind::Sphere &&
         !(a.kind == Shape::Kind::Box && b.kind == Shape::Kind::Box);
}

/// The contact that fcl::collide keeps with num_max_contacts = 1 (ShapeCollisionTraversalNode::leafTesting: the
/// first of the deepest), or null when there is none.
const fcl::ContactPointd* deepest(const std::vector<fcl::ContactPointd>& contacts) {
  const fcl::ContactPointd* best = nullptr;
  for (const auto& c : contacts)
    if (!best || best->penetration_depth < c.penetration_depth) best = &c;
  return best;
}

/// fcl::distance of first and second (a mesh first), or for a mesh and a primitive (not a sphere: see
/// sphereSolidDistance) the traversal of meshPrimitiveDistance (reference: always fcl::distance): the distance of
/// FCL's two nearest points (m, −1 when primitives overlap).
double fclSeparation(const FclObject& first, const fcl::Transform3d& tf_first, const FclObject& second,
                     const fcl::Transform3d& tf_second, FclScratch::Impl& s, bool reference) {
  if (reference || !first.impl().is_mesh || second.impl().is_mesh)
    return fcl::distance(first.impl().geometry.get(), tf_first, second.impl().geometry.get(), tf_second, s.request,
                         s.result);
  const auto& model = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(*first.impl().geometry);
  double d = 0.0;
  withPrimitive(second.impl(), [&](const auto& primitive) {
    d = meshPrimitiveDistance(model, tf_first, primitive, second.impl().local_bv, tf_second, s.request, s.result);
  });
  return d;
}

/// Overlapping primitives a and b: out from the deepest contact of a collision query (its normal points from a to
/// b, so n = −normal; both witnesses the contact point), or distance 0 with the last normal where it finds none.
void overlapGeometry(const FclObject& a, const Pose& pose_a, const FclObject& b, const Pose& pose_b,
                     FclScratch::Impl& s, bool reference, PairGeometry& out) {
  const fcl::Transform3d tf_a = transform(pose_a), tf_b = transform(pose_b);
  const fcl::ContactPointd* contact = nullptr;
  fcl::ContactPointd reference_contact;
  if (reference) {
    s.collision_result.clear();
    fcl::collide(a.impl().geometry.get(), tf_a, b.impl().geometry.get(), tf_b, s.collision_request, s.collision_result);
    if (s.collision_result.numContacts() > 0) {
      const auto& c = s.collision_result.getContact(0);
      reference_contact = fcl::ContactPointd(c.normal, c.pos, c.penetration_depth);
      if (byEpa(a.impl(), b.impl())) {  // FCL 0.7's two errors of GJK/EPA contacts, corrected (intersect())
        reference_contact.normal = tf_a.linear() * c.normal;
        reference_contact.penetration_depth = -c.penetration_depth;
      }
      contact = &reference_contact;
    }
  } else {
    bool hit = false;
    withPrimitive(a.impl(), [&](const auto& sa) {
      withPrimitive(b.impl(), [&](const auto& sb) { hit = intersect(sa, tf_a, sb, tf_b, s); });
    });
    if (hit) contact = deepest(s.contacts);
  }
  if (!contact) {  // touching: distance 0, keep the last normal
    out.distance = 0.0;
    out.c_a = out.witness_a = out.c_b = out.witness_b = 0.5 * (pose_a.t + pose_b.t);
    return;
  }
  out.distance = -contact->penetration_depth;
  if (contact->normal.norm() > 0.5) out.normal = -contact->normal.normalized();
  out.c_a = out.witness_a = contact->pos;
  out.c_b = out.witness_b = contact->pos;
}

/// Of two readings of FCL's nearest point p_solid (world, or the solid's own frame: FCL 0.7 returns either, by pair
/// kind), the world point that lies `apart` (m) from the point q (world).
Eigen::Vector3d worldReading(const Eigen::Vector3d& p_solid, const Pose& pose_solid, const Eigen::Vector3d& q,
                             double apart) {
  const Eigen::Vector3d moved = pose_solid.transformPoint(p_solid);
  return std::abs((moved - q).norm() - apart) < std::abs((p_solid - q).norm() - apart) ? moved : p_solid;
}

/// The centre c (world) of a sphere against a hull or a mesh: the signed distance of c to the solid's surface (m;
/// negative inside a hull or a closed mesh), the surface point nearest to c, and ∂/∂c of that distance (unit; left
/// as given where c lies on the surface). A hull inside: its nearest face plane (exact); else FCL's distance of
/// the centre (a sphere of radius 0), its sign from the winding number for a closed mesh.
double centreSignedDistance(const FclObject::Impl& solid, const Pose& pose_solid, const FclObject::Impl& sphere,
                            const Eigen::Vector3d& c, FclScratch::Impl& s, bool reference, Eigen::Vector3d& surface,
                            Eigen::Vector3d& gradient) {
  const Eigen::Vector3d local = pose_solid.R.transpose() * (c - pose_solid.t);
  if (solid.hull) {
    int face = 0;
    const double h = hullPlaneDistance(*solid.hull, local, face);
    if (h <= 0.0) {
      gradient = pose_solid.R * solid.hull->planes[static_cast<std::size_t>(face)].head<3>();
      surface = c - h * gradient;
      return h;
    }
  }
  const fcl::Transform3d tf_solid = transform(pose_solid), tf_centre = transform(Pose{Eigen::Matrix3d::Identity(), c});
  double apart = 0.0;
  if (reference || solid.hull)
    apart = fcl::distance(solid.geometry.get(), tf_solid, sphere.centre.get(), tf_centre, s.request, s.result);
  else
    apart = meshPrimitiveDistance(static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(*solid.geometry), tf_solid,
                                  *sphere.centre, sphere.centre_bv, tf_centre, s.request, s.result);
  apart = std::max(apart, 0.0);
  surface = worldReading(s.result.nearest_points[0], pose_solid, c, apart);
  const bool inside = solid.mesh && insideClosedMesh(*solid.mesh, solid.low, solid.high, local);
  const Eigen::Vector3d away = c - surface;
  if (away.norm() > 1e-12) gradient = (inside ? -1.0 : 1.0) * away.normalized();
  return inside ? -apart : apart;
}

/// A sphere against a hull or a mesh (solid_is_a: the solid is a): the centre's signed distance minus the radius,
/// exact for a hull and for a closed mesh inside and out, and for an open mesh wherever the centre is off it. FCL
/// 0.7's sphere–triangle routine is not used: it leaves the distance and the points unset where the sphere cuts a
/// triangle (sphere_triangle-inl.h), and its traversal reads them.
void sphereSolidDistance(const FclObject& solid, const Pose& pose_solid, const FclObject& sphere, const Pose& pose_sphere,
                         bool solid_is_a, FclScratch::Impl& s, bool reference, PairGeometry& out) {
  const Eigen::Vector3d c = pose_sphere.t;
  Eigen::Vector3d surface = c, gradient = solid_is_a ? Eigen::Vector3d(-out.normal) : out.normal;
  const double signed_centre =
      centreSignedDistance(solid.impl(), pose_solid, sphere.impl(), c, s, reference, surface, gradient);
  const Eigen::Vector3d on_sphere = c - sphere.impl().radius * gradient;
  out.distance = signed_centre - sphere.impl().radius;
  out.normal = solid_is_a ? Eigen::Vector3d(-gradient) : gradient;
  out.witness_a = out.c_a = solid_is_a ? surface : on_sphere;
  out.witness_b = out.c_b = solid_is_a ? on_sphere : surface;
}

/// A capsule against a hull (capsule_is_a: the capsule is a) by its core, sd(S ⊕ B_r, X) = sd(S, X) − r, with the
/// segment's exact distance (segmentHullDistance), not FCL: its GJK/EPA read capsule depths that are wrong (issue
/// #21: 0.086 m for 0.05 m into a box face), and even its GJK distance of the core (a radius-0 capsule) to a Convex
/// was up to 6e-4 m off. Jacobian points on the core and the hull.
void capsuleHullDistance(const FclObject::Impl& capsule, const Pose& pose_capsule, const FclObject::Impl& hull,
                         const Pose& pose_hull, bool capsule_is_a, PairGeometry& out) {
  const Eigen::Vector3d axis = capsule.half_length * pose_capsule.R.col(2);
  PairGeometry g;  // the core as a, the hull as b
  g.normal = capsule_is_a ? out.normal : Eigen::Vector3d(-out.normal);
  segmentHullDistance(pose_capsule.t - axis, pose_capsule.t + axis, *hull.hull, pose_hull, g);
  out = g;
  out.distance = g.distance - capsule.radius;
  out.witness_a = g.c_a - capsule.radius * g.normal;
  if (!capsule_is_a) {
    std::swap(out.c_a, out.c_b);
    std::swap(out.witness_a, out.witness_b);
    out.normal = -g.normal;
  }
}

/// A point inside a closed mesh that a primitive (or hull) whose inner point is `probe` (world) does not cut: the
/// primitive is wholly inside. False for an open mesh or without one.
bool whollyInside(const FclObject::Impl& mesh, const Pose& pose_mesh, const Eigen::Vector3d& probe) {
  return mesh.mesh && insideClosedMesh(*mesh.mesh, mesh.low, mesh.high, pose_mesh.R.transpose() * (probe - pose_mesh.t));
}

/// A capsule's core against one triangle (world points of the core q0, q1 and of the triangle, as a view at the
/// mesh's pose): the capsule's signed distance to it (the core's overlap, or its distance apart, less the radius),
/// capsule as a, the triangle as b; false when the capsule is clear of it.
bool capsuleTriangle(const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, double radius, const SmallPolytope& triangle,
                     unsigned rim, const Pose& pose_mesh, PairGeometry& g) {
  const Pose identity{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()};
  const SmallPolytope core = segmentPolytope(q0, q1);
  DepthAxes depth;
  depth.b_edges = rim;
  if (!polytopeOverlap(core.view(identity), triangle.view(pose_mesh), g, depth)) {
    const Eigen::Vector3d l0 = pose_mesh.R.transpose() * (q0 - pose_mesh.t), l1 = pose_mesh.R.transpose() * (q1 - pose_mesh.t);
    Eigen::Vector3d on_core, on_triangle;
    const double apart = segmentTriangleApart(l0, l1, triangle.vertices[0], triangle.vertices[1], triangle.vertices[2],
                                              on_core, on_triangle);
    if (apart >= radius || apart <= 1e-12) return false;
    g.distance = apart;
    g.normal = pose_mesh.R * (on_core - on_triangle) / apart;
    g.c_a = g.witness_a = pose_mesh.transformPoint(on_core);
    g.c_b = g.witness_b = pose_mesh.transformPoint(on_triangle);
  }
  g.distance -= radius;
  g.witness_a = g.c_a - radius * g.normal;
  return true;
}

/// max over the cylinder of m·p (world direction m, unit): m·c + h |m·a| + r |m × a|, and the point that attains it
/// (the middle of a tied cap or side).
double cylinderSupport(const FclObject::Impl& cylinder, const Pose& pose, const Eigen::Vector3d& m, Eigen::Vector3d& point) {
  const Eigen::Vector3d axis = pose.R.col(2);
  const double along = m.dot(axis);
  const Eigen::Vector3d across = m - along * axis;
  const double side = across.norm();
  point = pose.t;
  if (std::abs(along) > 1e-12) point += (along > 0 ? 1.0 : -1.0) * cylinder.half_length * axis;
  if (side > 1e-12) point += cylinder.radius * across / side;
  return m.dot(pose.t) + cylinder.half_length * std::abs(along) + cylinder.radius * side;
}

/// Whether a cylinder and the triangle t (world) intersect: FCL's GJK on their Minkowski difference, its yes or no
/// (no EPA). No allocation.
bool cylinderCutsTriangle(const FclObject::Impl& cylinder, const fcl::Transform3d& tf, const Eigen::Vector3d (&t)[3]) {
  const fcl::TriangleP<double> triangle(t[0], t[1], t[2]);
  fcl::detail::MinkowskiDiff<double> shape;
  shape.shapes[0] = static_cast<const fcl::ShapeBased*>(cylinder.geometry.get());
  shape.shapes[1] = &triangle;
  shape.toshape1.noalias() = tf.linear();  // the triangle's frame is the world
  shape.toshape0 = tf.inverse(Eigen::Isometry);
  const Solver solver;
  fcl::detail::GJK<double> gjk(solver.gjk_max_iterations, solver.gjk_tolerance);
  return gjk.evaluate(shape, Eigen::Vector3d(1, 0, 0)) == fcl::detail::GJK<double>::Inside;
}

/// A cylinder (a) cutting triangle t (world, of the mesh b): f(n) = −h_cyl(−n) − max_t n·v through the triangle's
/// plane (n = ±its normal; exact), contact points the cylinder's deepest point along −n and its foot; where the
/// triangle has rim edges (bit k of rim), also the separating axes of its rim edges and of the cylinder's
/// circumscribed prism (within 3.0e-4 r), the best of both. False where GJK finds them apart.
bool cylinderTriangle(const FclObject::Impl& cylinder, const Pose& pose, const fcl::Transform3d& tf,
                      const Eigen::Vector3d (&t)[3], unsigned rim, PairGeometry& g) {
  if (!cylinderCutsTriangle(cylinder, tf, t)) return false;
  const Eigen::Vector3d normal = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
  double best = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_n = normal;
  auto consider = [&](const Eigen::Vector3d& n) {
    Eigen::Vector3d point;
    const double f = -cylinderSupport(cylinder, pose, -n, point) - std::max({n.dot(t[0]), n.dot(t[1]), n.dot(t[2])});
    if (f > best) best = f, best_n = n;
  };
  consider(normal);
  consider(-normal);
  cylinderSupport(cylinder, pose, -best_n, g.c_a);
  g.distance = best;
  g.normal = best_n;
  g.c_b = g.c_a - best * best_n;
  // Over the mesh's rim: every axis of the rim edges and of the circumscribed prism's faces (within 3.0e-4 r).
  PairGeometry over_rim;
  DepthAxes depth;
  depth.b_edges = rim;
  const Pose world{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()};
  if (rim != 0 && polytopeOverlap(viewOf(*cylinder.prism, pose), trianglePolytope(t[0], t[1], t[2]).view(world), over_rim, depth) &&
      over_rim.distance > best) {
    g = over_rim;
    return true;
  }
  fixedWitness(g);
  return true;
}

/// Calls visit(t) for the triangles t (indices into the model's tri_indices) in the leaves of the mesh's bounding-volume
/// tree whose OBB comes within radius (m) of centre (mesh frame): a depth-first walk on a fixed stack that falls back
/// to every triangle if the tree is deeper than the stack. No allocation.
template <typename Visit>
void trianglesNear(const fcl::BVHModel<fcl::OBBRSSd>& model, const Eigen::Vector3d& centre, double radius, Visit&& visit) {
  std::array<int, 128> stack{};
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const fcl::BVNode<fcl::OBBRSSd>& node = model.getBV(stack[--top]);
    const fcl::OBBd& box = node.bv.obb;
    const Eigen::Vector3d local = box.axis.transpose() * (centre - box.To);
    if ((local - local.cwiseMax(-box.extent).cwiseMin(box.extent)).norm() > radius) continue;
    if (node.isLeaf()) {
      visit(node.primitiveId());
    } else if (top + 2 <= static_cast<int>(stack.size())) {
      stack[top++] = node.leftChild();
      stack[top++] = node.rightChild();
    } else {
      for (int t = 0; t < model.num_tris; ++t) visit(t);
      return;
    }
  }
}

/// Triangle t of a mesh's model (its own frame) as a polytope, with the bounding box of its vertices.
SmallPolytope modelTriangle(const fcl::BVHModel<fcl::OBBRSSd>& model, int t) {
  const fcl::Triangle& tri = model.tri_indices[t];
  return trianglePolytope(model.vertices[tri[0]], model.vertices[tri[1]], model.vertices[tri[2]]);
}

/// Whether the sphere (centre, radius; mesh frame) meets the bounding box of the triangle's vertices.
bool sphereMeetsTriangleBox(const SmallPolytope& t, const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d low = t.vertices[0].cwiseMin(t.vertices[1]).cwiseMin(t.vertices[2]);
  const Eigen::Vector3d high = t.vertices[0].cwiseMax(t.vertices[1]).cwiseMax(t.vertices[2]);
  return (centre - centre.cwiseMax(low).cwiseMin(high)).norm() <= radius;
}

/// A box, hull, capsule or cylinder (other) cutting a mesh kept as triangles: the deepest of the triangles it overlaps,
/// by the separating-axis test per triangle (polytopeOverlap; a capsule by its core, capsuleTriangle; a cylinder by
/// cylinderTriangle), with that triangle's direction, other as a: through the triangle's plane, or off it over the
/// mesh's rim (rimEdges; an edge between two triangles is no way out). Only the triangles near other's bounding
/// sphere are tested (trianglesNear). False for another kind (a sphere goes elsewhere) or when no triangle overlaps
/// (touching). No allocation.
bool meshOverlap(const FclObject::Impl& mesh, const Pose& pose_mesh, const FclObject::Impl& other,
                 const Pose& pose_other, PairGeometry& out) {
  const bool cylinder = other.kind == Shape::Kind::Cylinder;
  if (!other.polytope && !other.capsule && !cylinder) return false;
  const auto& model = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(*mesh.geometry);
  const fcl::Transform3d tf_other = transform(pose_other);
  const Eigen::Vector3d centre = pose_mesh.R.transpose() * (pose_other.transformPoint(other.bound_centre) - pose_mesh.t);
  const Eigen::Vector3d axis = other.half_length * pose_other.R.col(2);
  PairGeometry g, deepest;
  deepest.distance = std::numeric_limits<double>::infinity();
  trianglesNear(model, centre, other.bound_radius, [&](int f) {
    const SmallPolytope triangle = modelTriangle(model, f);
    if (!sphereMeetsTriangleBox(triangle, centre, other.bound_radius)) return;
    const unsigned rim = mesh.rim[static_cast<std::size_t>(f)];
    bool cut = false;
    if (cylinder) {
      const Eigen::Vector3d world[3] = {pose_mesh.transformPoint(triangle.vertices[0]),
                                        pose_mesh.transformPoint(triangle.vertices[1]),
                                        pose_mesh.transformPoint(triangle.vertices[2])};
      cut = cylinderTriangle(other, pose_other, tf_other, world, rim, g);
    } else if (other.capsule) {
      cut = capsuleTriangle(pose_other.t - axis, pose_other.t + axis, other.radius, triangle, rim, pose_mesh, g);
    } else {
      DepthAxes depth;
      depth.b_edges = rim;
      depth.a_faces = rim != 0;
      cut = polytopeOverlap(viewOf(*other.polytope, pose_other), triangle.view(pose_mesh), g, depth);
    }
    if (cut && g.distance < deepest.distance) deepest = g;
  });
  if (!(deepest.distance <= 0.0)) return false;
  out = deepest;
  return true;
}

/// Two meshes kept as triangles that cut each other: the deepest of their overlapping triangle pairs (polytopeOverlap
/// of two flat triangles; the depth through either's plane, or over edges that are both on their meshes' rims), a
/// as a. Each triangle of a near b's root box is tried against b's triangles near it (trianglesNear). False when no
/// pair overlaps (touching). No allocation.
bool meshMeshOverlap(const FclObject::Impl& a, const Pose& pose_a, const FclObject::Impl& b, const Pose& pose_b,
                     PairGeometry& out) {
  const auto& model_a = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(*a.geometry);
  const auto& model_b = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(*b.geometry);
  const Pose a_in_b{pose_b.R.transpose() * pose_a.R, pose_b.R.transpose() * (pose_a.t - pose_b.t)};
  PairGeometry g, deepest;
  deepest.distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < model_a.num_tris; ++i) {
    const SmallPolytope triangle_a = modelTriangle(model_a, i);
    const Eigen::Vector3d centre_local = (triangle_a.vertices[0] + triangle_a.vertices[1] + triangle_a.vertices[2]) / 3.0;
    double radius = 0.0;
    for (const auto& v : triangle_a.vertices) radius = std::max(radius, (v - centre_local).norm());
    const Eigen::Vector3d centre = a_in_b.transformPoint(centre_local);
    DepthAxes depth;
    depth.a_edges = a.rim[static_cast<std::size_t>(i)];
    trianglesNear(model_b, centre, radius, [&](int j) {
      const SmallPolytope triangle_b = modelTriangle(model_b, j);
      if (!sphereMeetsTriangleBox(triangle_b, centre, radius)) return;
      depth.b_edges = b.rim[static_cast<std::size_t>(j)];
      if (polytopeOverlap(triangle_a.view(pose_a), triangle_b.view(pose_b), g, depth) && g.distance < deepest.distance)
        deepest = g;
    });
  }
  if (!(deepest.distance <= 0.0)) return false;
  out = deepest;
  return true;
}

/// PairGeometry with a and b exchanged: the normal turned, the points swapped.
void swapSides(PairGeometry& g) {
  g.normal = -g.normal;
  std::swap(g.c_a, g.c_b);
  std::swap(g.witness_a, g.witness_b);
}

/// A mesh (a or b, kept as triangles) cut by a box, hull, capsule, cylinder or mesh: the deepest triangle's overlap
/// (meshOverlap, meshMeshOverlap), a as a. False where no triangle overlaps (touching).
bool anyMeshOverlap(const FclObject::Impl& a, const Pose& pose_a, const FclObject::Impl& b, const Pose& pose_b,
                    PairGeometry& out) {
  if (a.is_mesh && b.is_mesh) return meshMeshOverlap(a, pose_a, b, pose_b, out);
  if (b.is_mesh) return meshOverlap(b, pose_b, a, pose_a, out);
  if (!meshOverlap(a, pose_a, b, pose_b, out)) return false;
  swapSides(out);
  return true;
}

/// Two polytopes (a box or hull and a hull) overlapping: exact by the separating-axis test, not FCL's EPA (which read
/// a cylinder against a cube's hull up to 7.6 cm wrong); a cylinder against a hull as its circumscribed prism. False
/// for other pairs, or where no axis gives an overlap.
bool polytopePairOverlap(const FclObject::Impl& a, const Pose& pose_a, const FclObject::Impl& b, const Pose& pose_b,
                         PairGeometry& out) {
  const Polytope* polytope_a = a.polytope ? a.polytope.get() : b.hull ? a.prism.get() : nullptr;
  const Polytope* polytope_b = b.polytope ? b.polytope.get() : a.hull ? b.prism.get() : nullptr;
  return polytope_a && polytope_b && polytopeOverlap(viewOf(*polytope_a, pose_a), viewOf(*polytope_b, pose_b), out);
}

bool query(const FclObject& a, const Pose& pose_a, const FclObject& b, const Pose& pose_b, FclScratch& scratch,
           PairGeometry& out, bool reference) {
  auto& s = scratch.impl();
  s.result.clear();
  out.H.setZero();
  out.free_count = 0;
  out.exact = false;
  const auto solid = [](const FclObject& o) { return o.impl().is_mesh || o.impl().hull != nullptr; };
  if (a.impl().kind == Shape::Kind::Sphere && !a.impl().hull && solid(b)) {
    sphereSolidDistance(b, pose_b, a, pose_a, false, s, reference, out);
    return true;
  }
  if (b.impl().kind == Shape::Kind::Sphere && !b.impl().hull && solid(a)) {
    sphereSolidDistance(a, pose_a, b, pose_b, true, s, reference, out);
    return true;
  }
  if (a.impl().capsule && b.impl().hull) {
    capsuleHullDistance(a.impl(), pose_a, b.impl(), pose_b, true, out);
    return true;
  }
  if (b.impl().capsule && a.impl().hull) {
    capsuleHullDistance(b.impl(), pose_b, a.impl(), pose_a, false, out);
    return true;
  }
  const bool mesh = a.impl().is_mesh || b.impl().is_mesh;
  // With a mesh FCL puts the mesh first whatever the argument order and returns points in each object's own
  // frame; put b first when b is the mesh, so that nearest_points[k] always belongs to the k-th argument.
  const bool swap = b.impl().is_mesh && !a.impl().is_mesh;
  const Pose& pose_first = swap ? pose_b : pose_a;
  const Pose& pose_second = swap ? pose_a : pose_b;
  const FclObject& first = swap ? b : a;
  const FclObject& second = swap ? a : b;
  const double d = fclSeparation(first, transform(pose_first), second, transform(pose_second), s, reference);
  if (mesh && d <= 0.0) {
    if (anyMeshOverlap(a.impl(), pose_a, b.impl(), pose_b, out)) return true;
    out.distance = 0.0;
    out.c_a = out.witness_a = pose_a.t;
    out.c_b = out.witness_b = pose_b.t;
    return false;
  }
  if (d < 0.0) {
    if (polytopePairOverlap(a.impl(), pose_a, b.impl(), pose_b, out)) return true;
    overlapGeometry(a, pose_a, b, pose_b, s, reference, out);
    return true;
  }
  Eigen::Vector3d p_first = s.result.nearest_points[0], p_second = s.result.nearest_points[1];
  if (mesh) {
    // FCL 0.7 is not consistent here: box-, capsule- and cylinder-mesh (GJK per triangle) return world points,
    // other pairs each point in its object's frame. Take the reading whose points are d apart.
    const Eigen::Vector3d l_first = pose_first.transformPoint(p_first), l_second = pose_second.transformPoint(p_second);
    if (std::abs((l_first - l_second).norm() - d) < std::abs((p_first - p_second).norm() - d))
      p_first = l_first, p_second = l_second;
  }
  out.witness_a = swap ? p_second : p_first;
  out.witness_b = swap ? p_first : p_second;
  out.distance = d;
  const Eigen::Vector3d delta = out.witness_a - out.witness_b;
  if (delta.norm() > 1e-9) out.normal = delta.normalized();
  // A primitive, or a mesh, wholly inside a closed mesh cuts no triangle: FCL's distance is its gap to the surface.
  // Read it as an overlap of that depth, pushed towards the nearest surface point. (A mesh's probe is one of its
  // vertices: with no triangle cut, the mesh is inside if that vertex is.)
  const bool inside_first = whollyInside(first.impl(), pose_first, pose_second.transformPoint(second.impl().probe));
  const bool inside_second = second.impl().is_mesh &&
                             whollyInside(second.impl(), pose_second, pose_first.transformPoint(first.impl().probe));
  if (mesh && (inside_first || inside_second)) {
    out.distance = -d;
    out.normal = -out.normal;
  }
  out.c_a = out.witness_a;
  out.c_b = out.witness_b;
  return true;
}
}  // namespace

bool fclDistance(const FclObject& a, const Pose& pose_a, const FclObject& b, const Pose& pose_b, FclScratch& scratch,
                 PairGeometry& out) {
  return query(a, pose_a, b, pose_b, scratch, out, false);
}

bool fclDistanceReference(const FclObject& a, const Pose& pose_a, const FclObject& b, const Pose& pose_b,
                          FclScratch& scratch, PairGeometry& out) {
  return query(a, pose_a, b, pose_b, scratch, out, true);
}

}  // namespace rmpkit::collision
