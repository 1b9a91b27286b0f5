// Surface charts for inspection tasks: where a point on a link is on a vertical cylinder or a plane, in surface
// coordinates (map/cylinder_chart, map/plane_chart), and how a link frame is turned against the local surface
// frame (map/surface_orientation).
//
//   along_surface:
//     type: map/cylinder_chart
//     params: {link: tool_tip, center: [0, 0], radius: 1.0, coordinates: [arc, height]}
//     children:
//       inspect: {type: rmp/spring_damper, params: {goal: [0.9, 1.4], k_p: 4, k_d: 4, metric: 10}}
//
// Cylinder (axis vertical through c, radius R): d = (x − c_x, y − c_y), ρ = ‖d‖, θ = atan2(d_y, d_x) − θ₀ wrapped to
// (−π, π]; arc R θ (m), height z (m), distance ρ − R (m). ∇θ = (−d_y, d_x, 0)/ρ², ∇ρ = (d_x, d_y, 0)/ρ, and with ṗ, p̈
// the point's velocity and J̇v: θ̈ = (d × p̈)/ρ² − 2 (d × ṗ)(d · ṗ)/ρ⁴, ρ̈ = (‖ṗ_xy‖² + d · p̈)/ρ − (d · ṗ)²/ρ³ (2-D
// cross and dot products in x, y). Plane (origin o, unit axes u, v = n × u, n): (u, v, n) · (p − o), linear in p.
// Surface frame S: cylinder [e_θ, e_z, e_ρ] (turning with ω_S = θ̇ e_z), plane [u, v, n] (fixed). Orientation map:
// x = log(R_gᵀ R_Sᵀ R_F), the rotation error of F seen from S (rmpkit::rotationError) with ω = R_Sᵀ(ω_F − ω_S).
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <rmpkit/capabilities.hpp>
#include <rmpkit/param_fields.hpp>
#include <rmpkit/plugin.hpp>
#include <rmpkit/plugin_helpers.hpp>
#include <rmpkit/task_maps.hpp>

namespace {

/// Closer than this to the cylinder's axis (m), θ and the surface frame are undefined and the maps report failure.
constexpr double kMinAxisDistance = 1e-9;

/// 3 x nv scratch for the point Jacobian J_p (m/s per unit of v), made once per node.
struct PointJacobian : rmpkit::Workspace {
  explicit PointJacobian(int nv) : J(Eigen::MatrixXd::Zero(3, nv)) {}
  Eigen::MatrixXd J;
};

/// One step of three scalar coordinates x_k(p) of a point p: values, ∇x_k (row k, per m), ẋ_k and ẍ_k at v̇ = 0.
struct PointChart {
  Eigen::Vector3d value;     ///< x_k(p) (m)
  Eigen::Matrix3d gradient;  ///< row k: ∂x_k/∂p
  Eigen::Vector3d rate;      ///< ẋ_k = ∇x_k · ṗ (m/s)
  Eigen::Vector3d bias;      ///< ẍ_k at v̇ = 0: ṗᵀ(∇²x_k)ṗ + ∇x_k · J̇v (m/s²)
};

/// The local surface frame S at a point, with its rotation rate: ω_S = axis (∇φ · ṗ), ω̇_S at v̇ = 0 = axis φ̈.
struct SurfaceFrame {
  Eigen::Matrix3d R;         ///< columns x_S, y_S, z_S in the world (z_S: the outward normal)
  Eigen::Vector3d axis;      ///< world axis S turns about (unit), or zero for a fixed frame
  Eigen::Vector3d gradient;  ///< ∇φ of the angle φ S turns by, per m (zero for a fixed frame)
  double rate = 0.0;         ///< φ̇ (rad/s)
  double bias = 0.0;         ///< φ̈ at v̇ = 0 (rad/s²)
};

/// A vertical cylinder: axis through (c_x, c_y) (m) along world z, radius R (m), chart angle measured from θ₀ (rad).
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< m
  double radius = 1.0;                               ///< m
  double theta0 = 0.0;                               ///< rad; the chart's cut is at θ₀ + π

  /// Chart (R θ, z, ρ − R) (m) and frame [e_θ, e_z, e_ρ] at p from its velocity ṗ and J̇v p̈; false within
  /// kMinAxisDistance of the axis (nothing is then written).
  bool evaluate(const Eigen::Vector3d& p, const Eigen::Vector3d& pd, const Eigen::Vector3d& pdd, PointChart& chart,
                SurfaceFrame& frame) const {
    const double dx = p.x() - center.x(), dy = p.y() - center.y();
    const double rho2 = dx * dx + dy * dy, rho = std::sqrt(rho2);
    if (!(rho > kMinAxisDistance)) return false;
    const double c0 = std::cos(theta0), s0 = std::sin(theta0);
    double theta = std::atan2(c0 * dy - s0 * dx, c0 * dx + s0 * dy);  // angle of d from θ₀, in [−π, π]
    if (theta <= -M_PI) theta = M_PI;                                  // (−π, π]
    const double cross_v = dx * pd.y() - dy * pd.x(), dot_v = dx * pd.x() + dy * pd.y();
    const double cross_a = dx * pdd.y() - dy * pdd.x(), dot_a = dx * pdd.x() + dy * pdd.y();
    const double speed2 = pd.x() * pd.x() + pd.y() * pd.y();
    const Eigen::Vector3d grad_theta(-dy / rho2, dx / rho2, 0.0), e_rho(dx / rho, dy / rho, 0.0);
    const double theta_rate = cross_v / rho2;
    const double theta_bias = cross_a / rho2 - 2.0 * cross_v * dot_v / (rho2 * rho2);
    const double rho_bias = (speed2 + dot_a) / rho - dot_v * dot_v / (rho2 * rho);
    chart.value << radius * theta, p.z(), rho - radius;
    chart.gradient.row(0) = radius * grad_theta.transpose();
    chart.gradient.row(1) = Eigen::RowVector3d(0.0, 0.0, 1.0);
    chart.gradient.row(2) = e_rho.transpose();
    chart.rate << radius * theta_rate, pd.z(), dot_v / rho;
    chart.bias << radius * theta_bias, pdd.z(), rho_bias;
    frame.R.col(0) = Eigen::Vector3d(-e_rho.y(), e_rho.x(), 0.0);
    frame.R.col(1) = Eigen::Vector3d::UnitZ();
    frame.R.col(2) = e_rho;
    frame.axis = Eigen::Vector3d::UnitZ();
    frame.gradient = grad_theta;
    frame.rate = theta_rate;
    frame.bias = theta_bias;
    return true;
  }
};

/// A plane through origin o (m) with orthonormal axes u, v = n × u and normal n: chart (u, v, n) · (p − o) (m).
struct Plane {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< m
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns u, v, n (world)

  /// Chart (u, v, n) · (p − o) (m), its rates and J̇v terms, and the fixed frame [u, v, n]. Always true.
  bool evaluate(const Eigen::Vector3d& p, const Eigen::Vector3d& pd, const Eigen::Vector3d& pdd, PointChart& chart,
                SurfaceFrame& frame) const {
    chart.value = axes.transpose() * (p - origin);
    chart.gradient = axes.transpose();
    chart.rate = axes.transpose() * pd;
    chart.bias = axes.transpose() * pdd;
    frame.R = axes;
    frame.axis.setZero();
    frame.gradient.setZero();
    frame.rate = 0.0;
    frame.bias = 0.0;
    return true;
  }
};

/// The surface a map reads: a cylinder or a plane, chosen at set-up.
struct Surface {
  bool is_cylinder = true;
  Cylinder cylinder;  ///< used if is_cylinder
  Plane plane;        ///< used otherwise

  /// The chosen surface's chart and frame at p (Cylinder::evaluate or Plane::evaluate).
  bool evaluate(const Eigen::Vector3d& p, const Eigen::Vector3d& pd, const Eigen::Vector3d& pdd, PointChart& chart,
                SurfaceFrame& frame) const {
    return is_cylinder ? cylinder.evaluate(p, pd, pdd, chart, frame) : plane.evaluate(p, pd, pdd, chart, frame);
  }
};

/// The world point and local frame [x_S, y_S, z_S] at full chart coordinates c (m): the inverse of the chart.
rmpkit::Pose surfaceFrameAt(const Surface& surface, const Eigen::Vector3d& c) {
  rmpkit::Pose frame;
  if (!surface.is_cylinder) {
    frame.R = surface.plane.axes;
    frame.t = surface.plane.origin + surface.plane.axes * c;
    return frame;
  }
  const Cylinder& cylinder = surface.cylinder;
  const double phi = cylinder.theta0 + c[0] / cylinder.radius;
  const Eigen::Vector3d e_rho(std::cos(phi), std::sin(phi), 0.0);
  frame.t = Eigen::Vector3d(cylinder.center.x(), cylinder.center.y(), c[1]) + (cylinder.radius + c[2]) * e_rho;
  frame.R.col(0) = Eigen::Vector3d(-e_rho.y(), e_rho.x(), 0.0);
  frame.R.col(1) = Eigen::Vector3d::UnitZ();
  frame.R.col(2) = e_rho;
  return frame;
}

/// Grid lines on the surface over [lower, upper] of the two tangential chart coordinates (m), `count` per direction.
std::vector<std::vector<Eigen::Vector3d>> surfaceGrid(const Surface& surface, const Eigen::Vector2d& lower,
                                                      const Eigen::Vector2d& upper, int count) {
  constexpr int kSegments = 48;
  std::vector<std::vector<Eigen::Vector3d>> lines;
  for (int direction = 0; direction < 2; ++direction) {
    for (int i = 0; i < count; ++i) {
      std::vector<Eigen::Vector3d> line;
      const double fixed = lower[1 - direction] + (upper[1 - direction] - lower[1 - direction]) * i / (count - 1);
      for (int j = 0; j <= kSegments; ++j) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        c[direction] = lower[direction] + (upper[direction] - lower[direction]) * j / kSegments;
        c[1 - direction] = fixed;
        line.push_back(surfaceFrameAt(surface, c).t);
      }
      lines.push_back(std::move(line));
    }
  }
  return lines;
}

/// Declares `center` (2 entries, m), `radius` (m, > 0) and `theta0` (rad) into T's `Cylinder cylinder`.
template <typename T>
void declareCylinder(rmpkit::ParamFields<T>& f) {
  f.vectorAt("center", 2, rmpkit::memberOf(&T::cylinder, &Cylinder::center),
             "the cylinder's vertical axis passes through (cx, cy) in the world", "m").required();
  f.numberAt("radius", rmpkit::memberOf(&T::cylinder, &Cylinder::radius), "the cylinder's radius R", "m")
      .required().min(0, true);
  f.numberAt("theta0", rmpkit::memberOf(&T::cylinder, &Cylinder::theta0),
             "angle θ is measured from (about world z, from +x); the chart's cut is at theta0 + π", "rad");
}

/// A plane as given: parameters origin (m), u_axis and normal; readPlane makes the Plane.
struct PlaneParams {
  Eigen::VectorXd origin;  ///< a point of the plane (m, world)
  Eigen::VectorXd u_axis;  ///< first in-plane axis, before normalisation
  Eigen::VectorXd normal;  ///< the normal, before normalisation
};

/// The plane's parameters by name, in declaration order.
std::array<std::pair<const char*, const Eigen::VectorXd*>, 3> planeParts(const PlaneParams& plane) {
  return {{{"origin", &plane.origin}, {"u_axis", &plane.u_axis}, {"normal", &plane.normal}}};
}

/// Declares `origin` (m), `u_axis` and `normal` of a plane into T's `PlaneParams plane`: 3 entries each and required,
/// or (optional) of any size with an empty default, checked by requireForSurface.
template <typename T>
void declarePlane(rmpkit::ParamFields<T>& f, bool optional) {
  const std::string when = optional ? " (surface: plane)" : "";
  const int size = optional ? -1 : 3;
  rmpkit::ParamSpec& origin = f.vectorAt("origin", size, rmpkit::memberOf(&T::plane, &PlaneParams::origin),
                                         "a point of the plane, in the world" + when, "m");
  rmpkit::ParamSpec& u = f.vectorAt("u_axis", size, rmpkit::memberOf(&T::plane, &PlaneParams::u_axis),
                                    "first in-plane axis (normalised; only its part perpendicular to the normal is "
                                    "used)" + when, "");
  rmpkit::ParamSpec& n = f.vectorAt("normal", size, rmpkit::memberOf(&T::plane, &PlaneParams::normal),
                                    "the plane's normal, towards positive distance (normalised)" + when, "");
  if (!optional)
    for (rmpkit::ParamSpec* spec : {&origin, &u, &n}) spec->required();
}

/// The plane given (origin, u_axis and normal of 3 entries each); throws ParameterError for a zero or parallel axis.
Plane readPlane(const PlaneParams& given) {
  const Eigen::Vector3d n = rmpkit::requireDirection(given.normal, "normal");
  const Eigen::Vector3d u_given = rmpkit::requireDirection(given.u_axis, "u_axis");
  const Eigen::Vector3d u_in_plane = u_given - u_given.dot(n) * n;
  if (u_in_plane.norm() < 1e-6)
    throw rmpkit::ParameterError("u_axis", "is parallel to the normal, so it gives no direction in the plane; give an "
                                           "axis that is not along the normal");
  Plane plane;
  plane.origin = given.origin;
  plane.axes.col(0) = u_in_plane.normalized();
  plane.axes.col(2) = n;
  plane.axes.col(1) = n.cross(plane.axes.col(0));
  return plane;
}

/// The point on a link a surface is read at: parameters link and offset.
struct SurfacePoint {
  std::string link;                                  ///< the link; required
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< the point in the link's frame (m)
};

/// Declares `link` (required; described by `what`) and `offset` (m) into T's `SurfacePoint point`.
template <typename T>
void declarePoint(rmpkit::ParamFields<T>& f, const std::string& what) {
  f.stringAt("link", rmpkit::memberOf(&T::point, &SurfacePoint::link), what).required();
  f.vectorAt("offset", 3, rmpkit::memberOf(&T::point, &SurfacePoint::offset), "the point in the link's frame", "m");
}

/// The world frame on the point's link at its offset, rotated by `rotation` in the link's frame.
rmpkit::RelativeFrame pointFrame(const rmpkit::PluginContext& context, const SurfacePoint& point,
                                 const Eigen::Matrix3d& rotation) {
  const rmpkit::RobotModel& robot = rmpkit::requireRobot(context);
  return rmpkit::RelativeFrame(rmpkit::requireLink(robot, point.link, "link"), point.offset, rotation, -1, robot.nv());
}

/// Indices into `names` of the entries `given` of list parameter "coordinates"; throws ParameterError for an empty
/// list, an unknown name (with the nearest ones) or a repeated one.
std::vector<int> readCoordinates(const std::vector<std::string>& given, const std::vector<std::string>& names) {
  if (given.empty())
    throw rmpkit::ParameterError("coordinates", "is empty; choose one or more of " + rmpkit::quotedList(names));
  std::vector<int> selected;
  for (std::size_t k = 0; k < given.size(); ++k) {
    int found = -1;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == given[k]) found = static_cast<int>(i);
    if (found < 0) {
      const std::string note = rmpkit::suggestionNote(given[k], names, "the coordinates");
      throw rmpkit::ParameterError("coordinates", "has no coordinate '" + given[k] + "'",
                                   note.substr(note.find("note: ") + 6), static_cast<int>(k));
    }
    for (int earlier : selected)
      if (earlier == found)
        throw rmpkit::ParameterError("coordinates", "names '" + given[k] + "' twice; list each coordinate once", "",
                                     static_cast<int>(k));
    selected.push_back(found);
  }
  return selected;
}

/// Base of the surface maps: a frame on the point's link at its offset (rotated by `rotation` in the link), read in
/// the world, with a 3 x nv scratch for its point Jacobian.
class SurfacePointMap : public rmpkit::RelativeFrameMap {
 public:
  SurfacePointMap(const rmpkit::PluginContext& context, const SurfacePoint& point, const Eigen::Matrix3d& rotation,
                  const Surface& surface)
      : RelativeFrameMap(rmpkit::requireRobot(context), pointFrame(context, point, rotation)),
        surface_(surface),
        nv_(rmpkit::requireRobot(context).nv()) {}

  std::unique_ptr<rmpkit::Workspace> createWorkspace(const rmpkit::ParentSpace&) const override {
    return std::make_unique<PointJacobian>(nv_);
  }

 protected:
  /// The surface the map reads.
  const Surface& surface() const { return surface_; }
  /// This step's world state of the frame, the surface's chart and frame at its point, and the scratch holding
  /// its point Jacobian J_p; null without kinematics or the workspace, or where the surface is undefined.
  PointJacobian* readSurface(const rmpkit::TaskMapInput& in, rmpkit::Workspace* workspace,
                             rmpkit::RelativeFrameState& state, PointChart& chart, SurfaceFrame& surface_frame) const {
    auto* scratch = dynamic_cast<PointJacobian*>(workspace);
    if (scratch == nullptr || !frameState(in, nullptr, state) ||
        !surface_.evaluate(state.position, state.velocity, state.acceleration, chart, surface_frame))
      return nullptr;
    frame().linearJacobian(*in.kinematics, state, scratch->J);
    return scratch;
  }

 private:
  Surface surface_;
  int nv_;
};

/// Selected chart coordinates x_i = x_k(p) of a point on a link (m): J row i = ∇x_kᵀ J_p, J̇ẏ_i = ẍ_k at v̇ = 0.
class ChartMap : public SurfacePointMap, public rmpkit::MapReporting, public rmpkit::WorldDrawing {
 public:
  /// names: the surface's three coordinates, in chart order; coordinates: those to output (parameter coordinates).
  ChartMap(const rmpkit::PluginContext& context, const Surface& surface, const std::vector<std::string>& names,
           const SurfacePoint& point, const std::vector<std::string>& coordinates)
      : SurfacePointMap(context, point, Eigen::Matrix3d::Identity(), surface),
        selected_(readCoordinates(coordinates, names)) {
    for (int k : selected_) names_.push_back(names[static_cast<std::size_t>(k)]);
  }

  int dim() const override { return static_cast<int>(selected_.size()); }
  std::vector<std::string> coordinateNames() const override { return names_; }

  bool evaluate(const rmpkit::TaskMapInput& in, rmpkit::TaskMapOutput& out, rmpkit::Workspace* workspace) const override {
    rmpkit::RelativeFrameState state;
    PointChart chart;
    SurfaceFrame surface_frame;
    const PointJacobian* scratch = readSurface(in, workspace, state, chart, surface_frame);
    if (scratch == nullptr) return false;
    for (std::size_t i = 0; i < selected_.size(); ++i) {
      const int k = selected_[i];
      const Eigen::Vector3d g = chart.gradient.row(k).transpose();
      for (Eigen::Index c = 0; c < out.J.cols(); ++c) out.J(static_cast<Eigen::Index>(i), c) = g.dot(scratch->J.col(c));
      out.x[static_cast<Eigen::Index>(i)] = chart.value[k];
      out.xd[static_cast<Eigen::Index>(i)] = chart.rate[k];
      out.Jdot_yd[static_cast<Eigen::Index>(i)] = chart.bias[k];
    }
    return true;
  }

  /// The surface point and frame at x; false unless x holds both tangential coordinates (a distance is optional).
  bool worldFrameAt(const Eigen::VectorXd& x, rmpkit::Pose& world_frame) const override {
    Eigen::Vector3d c;
    if (!fullCoordinates(x, c)) return false;
    world_frame = surfaceFrameAt(surface(), c);
    return true;
  }

  /// Nine grid lines each way over the points' tangential range, 0.25 m beyond it on every side.
  std::vector<std::vector<Eigen::Vector3d>> surfaceLines(const std::vector<Eigen::VectorXd>& around) const override {
    constexpr double kMargin = 0.25;  // m
    Eigen::Vector2d lower = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), upper = -lower;
    for (const Eigen::VectorXd& x : around) {
      Eigen::Vector3d c;
      if (!fullCoordinates(x, c)) continue;
      lower = lower.cwiseMin(c.head<2>());
      upper = upper.cwiseMax(c.head<2>());
    }
    if (!(lower.array() <= upper.array()).all()) return {};
    lower.array() -= kMargin;
    upper.array() += kMargin;
    if (surface().is_cylinder) {  // at most once around the cylinder
      const double circumference = 2.0 * M_PI * surface().cylinder.radius;
      if (upper[0] - lower[0] > circumference) lower[0] = -circumference / 2, upper[0] = circumference / 2;
    }
    return surfaceGrid(surface(), lower, upper, 9);
  }

 private:
  /// The three chart coordinates from x (the selected ones; the distance 0 if not selected); false unless x holds
  /// both tangential coordinates.
  bool fullCoordinates(const Eigen::VectorXd& x, Eigen::Vector3d& c) const {
    if (x.size() != static_cast<Eigen::Index>(selected_.size())) return false;
    c.setZero();
    bool tangential[2] = {false, false};
    for (std::size_t i = 0; i < selected_.size(); ++i) {
      c[selected_[i]] = x[static_cast<Eigen::Index>(i)];
      if (selected_[i] < 2) tangential[selected_[i]] = true;
    }
    return tangential[0] && tangential[1];
  }

  std::vector<int> selected_;
  std::vector<std::string> names_;  // the selected coordinates' names, in output order
};

/// Declares "coordinates" into T's coordinates (its initialiser, the default: every coordinate in chart order).
template <typename T>
rmpkit::ParamSpec& declareCoordinates(rmpkit::ParamFields<T>& f, const std::vector<std::string>& names) {
  return f.list("coordinates", &T::coordinates,
                "which chart coordinates to output, in this order: any of " + rmpkit::quotedList(names));
}

const std::vector<std::string> kCylinderCoordinates = {"arc", "height", "distance"};
const std::vector<std::string> kPlaneCoordinates = {"u", "v", "distance"};

/// x ⊆ (R θ, z, ρ − R) (m) of a point on a link for a vertical cylinder; J = [R ∇θ; e_z; e_ρ]ᵀ J_p rows, J̇ẏ exact.
class CylinderChart : public ChartMap {
 public:
  /// The parameters, each declared once with its default as the initialiser.
  struct Settings {
    SurfacePoint point;                                          ///< link, offset
    Cylinder cylinder;                                           ///< center, radius, theta0
    std::vector<std::string> coordinates = kCylinderCoordinates;  ///< the coordinates to output, in order
    static void declare(rmpkit::ParamFields<Settings>& f) {
      declarePoint(f, "the link (frame) the point is fixed on");
      declareCylinder(f);
      declareCoordinates(f, kCylinderCoordinates);
    }
  };
  static rmpkit::ParamSchema schema() { return rmpkit::ParamFields<Settings>::schema(); }
  explicit CylinderChart(const rmpkit::PluginContext& context)
      : CylinderChart(context, rmpkit::ParamFields<Settings>::read(context.params)) {}

 private:
  CylinderChart(const rmpkit::PluginContext& context, const Settings& s)
      : ChartMap(context, Surface{true, s.cylinder, Plane()}, kCylinderCoordinates, s.point, s.coordinates) {}
};

/// x ⊆ (u, v, n) · (p − o) (m) of a point on a link for a plane; J = rows of [u v n]ᵀ J_p, J̇ẏ = [u v n]ᵀ J̇v.
class PlaneChart : public ChartMap {
 public:
  /// The parameters, each declared once with its default as the initialiser.
  struct Settings {
    SurfacePoint point;                                       ///< link, offset
    PlaneParams plane;                                        ///< origin, u_axis, normal
    std::vector<std::string> coordinates = kPlaneCoordinates;  ///< the coordinates to output, in order
    static void declare(rmpkit::ParamFields<Settings>& f) {
      declarePoint(f, "the link (frame) the point is fixed on");
      declarePlane(f, false);
      declareCoordinates(f, kPlaneCoordinates);
    }
  };
  static rmpkit::ParamSchema schema() { return rmpkit::ParamFields<Settings>::schema(); }
  explicit PlaneChart(const rmpkit::PluginContext& context)
      : PlaneChart(context, rmpkit::ParamFields<Settings>::read(context.params)) {}

 private:
  PlaneChart(const rmpkit::PluginContext& context, const Settings& s)
      : ChartMap(context, Surface{false, Cylinder(), readPlane(s.plane)}, kPlaneCoordinates, s.point, s.coordinates) {}
};

}  // namespace

namespace {

/// The value of vector parameter `name` of surface `surface`: it must have `size` entries; throws ParameterError
/// otherwise.
const Eigen::VectorXd& requireForSurface(const Eigen::VectorXd& value, const std::string& name, int size,
                                         const std::string& surface) {
  if (value.size() == 0)
    throw rmpkit::ParameterError(name, "is needed for surface: " + surface + " (" + std::to_string(size) + " numbers)");
  if (value.size() != size)
    throw rmpkit::ParameterError(name, "has " + std::to_string(value.size()) + " entries; expected " +
                                           std::to_string(size) + " for surface: " + surface);
  return value;
}

/// Throws ParameterError if `value` of the vector parameter `name`, which belongs to surface `owner`, is given for
/// `surface`.
void rejectForSurface(const Eigen::VectorXd& value, const std::string& name, const std::string& owner,
                      const std::string& surface) {
  if (value.size() != 0)
    throw rmpkit::ParameterError(name, "belongs to surface: " + owner + ", and this map has surface: " + surface +
                                           "; leave it out");
}

/// x = log(R_gᵀ R_Sᵀ R_F) ∈ R³ (rad) of a link frame F against the surface frame S at its point; with
/// ω = R_Sᵀ(ω_F − ω_S), ω_S = θ̇ e_z on a cylinder (0 on a plane): J = J_r⁻¹(x) Rᵀ R_Sᵀ(J_ωF − e_z ∇θᵀ J_p), J̇ẏ exact.
class SurfaceOrientation : public SurfacePointMap {
 public:
  /// The parameters, each declared once with its default as the initialiser.
  struct Settings {
    SurfacePoint point;                      ///< link, offset
    rmpkit::RotationParams offset_rotation;  ///< offset_rpy or offset_quaternion; neither: identity
    rmpkit::RotationParams goal;             ///< goal_rpy or goal_quaternion, in S; neither: identity
    bool is_cylinder = true;                 ///< surface: cylinder, or plane; required
    Eigen::VectorXd center;                  ///< the cylinder's axis (cx, cy) (m); surface cylinder only
    PlaneParams plane;                       ///< origin, u_axis, normal; surface plane only
    static void declare(rmpkit::ParamFields<Settings>& f) {
      declarePoint(f, "the link (frame) whose orientation is measured; S is taken at its point (origin + offset)");
      rmpkit::declareRotation(f, &Settings::offset_rotation, "offset", "rotation of the measured frame",
                              "in the link's frame");
      rmpkit::declareRotation(f, &Settings::goal, "goal", "goal orientation of the frame", "in the surface frame S");
      f.choice("surface", &Settings::is_cylinder, {{"cylinder", true}, {"plane", false}},
               "the surface whose local frame S the orientation is measured in").required();
      f.vector("center", -1, &Settings::center,
               "the vertical cylinder's axis passes through (cx, cy) in the world (surface: cylinder)", "m");
      declarePlane(f, true);
    }
  };
  static rmpkit::ParamSchema schema() { return rmpkit::ParamFields<Settings>::schema(); }
  explicit SurfaceOrientation(const rmpkit::PluginContext& context)
      : SurfaceOrientation(context, rmpkit::ParamFields<Settings>::read(context.params)) {}

  int dim() const override { return 3; }

  bool evaluate(const rmpkit::TaskMapInput& in, rmpkit::TaskMapOutput& out, rmpkit::Workspace* workspace) const override {
    rmpkit::RelativeFrameState state;
    PointChart chart;
    SurfaceFrame S;
    const PointJacobian* scratch = readSurface(in, workspace, state, chart, S);
    if (scratch == nullptr) return false;
    // F seen from S, as from a reference frame turning with ω_S: R = R_Sᵀ R_F, ω = R_Sᵀ(ω_F − ω_S) and
    // ω̇ = R_Sᵀ(ω̇_F − ω̇_S − ω_S × ω_F); the Jacobian of ω_S is axis ∇φᵀ J_p.
    const Eigen::Vector3d omega_S = S.axis * S.rate, alpha_S = S.axis * S.bias;
    const Eigen::Matrix3d RST = S.R.transpose();
    rmpkit::RelativeFrameState relative = state;
    relative.rotation = RST * state.rotation;
    relative.angular_velocity = RST * (state.angular_velocity - omega_S);
    relative.angular_acceleration =
        RST * (state.angular_acceleration - alpha_S - omega_S.cross(state.angular_velocity));
    frame().angularJacobian(*in.kinematics, state, out.J);
    for (Eigen::Index c = 0; c < out.J.cols(); ++c) {
      const Eigen::Vector3d column = out.J.col(c) - S.axis * S.gradient.dot(scratch->J.col(c));
      out.J.col(c) = RST * column;
    }
    return rmpkit::rotationError(goal_, relative, out.J, out.x, out.xd, out.Jdot_yd);
  }

 private:
  SurfaceOrientation(const rmpkit::PluginContext& context, const Settings& s)
      : SurfacePointMap(context, s.point, rmpkit::requireRotation(s.offset_rotation, "offset", "offset"),
                        surfaceFrom(s)),
        goal_(rmpkit::requireRotation(s.goal, "goal", "goal")) {}

  /// The surface named by `surface`, from its own parameters; the other surface's parameters must be left out.
  static Surface surfaceFrom(const Settings& s) {
    Surface surface;
    surface.is_cylinder = s.is_cylinder;
    if (surface.is_cylinder) {
      for (const auto& [name, value] : planeParts(s.plane)) rejectForSurface(*value, name, "plane", "cylinder");
      surface.cylinder.center = requireForSurface(s.center, "center", 2, "cylinder");
    } else {
      rejectForSurface(s.center, "center", "cylinder", "plane");
      for (const auto& [name, value] : planeParts(s.plane)) requireForSurface(*value, name, 3, "plane");
      surface.plane = readPlane(s.plane);
    }
    return surface;
  }

  Eigen::Matrix3d goal_;
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(
    rmpkit::taskMapPlugin<CylinderChart>(
        "map/cylinder_chart",
        "a point on a link in vertical-cylinder coordinates (arc R theta, height z, distance rho - R; m), exact J"),
    rmpkit::taskMapPlugin<PlaneChart>(
        "map/plane_chart", "a point on a link in plane coordinates (along u, along v = n x u, distance along n; m)"),
    rmpkit::taskMapPlugin<SurfaceOrientation>(
        "map/surface_orientation",
        "rotation error log(R_goal^T R_S^T R) of a link frame against the local frame S of a cylinder or plane (3-D, rad)"))
