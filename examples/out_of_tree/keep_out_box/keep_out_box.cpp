// rmp/keep_out_box: keeps a point (below map/link_point, for example) out of an axis-aligned box.
//
//   keep_out:
//     type: rmp/keep_out_box
//     params: {center: [0.4, 0.1, 0.45], size: [0.1, 0.1, 0.1], radius: 0.1, k_p: 40, k_d: 10, metric: 20}
//
// d is the signed distance from x to the box and n = ∇d its outward normal; s = max(r − d, 0) / r grows from 0 at
// the influence radius r to 1 at the surface (more inside). With the approach speed v⁻ = max(−nᵀẋ, 0):
//   a = (k_p s² + k_d s v⁻) n,   M = w s² n nᵀ.
// The metric acts only along n (other policies keep the freedom across it) and vanishes beyond r, as does a.
#include <algorithm>
#include <cmath>

#include <rmpkit/plugin.hpp>

namespace {

class KeepOutBox : public rmpkit::LeafPolicy {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.vector("center", 3, "centre of the box, in the parent's coordinates", "m").defaultsTo(std::vector<double>{0, 0, 0});
    s.vector("size", 3, "full side lengths of the box along x, y, z", "m").defaultsTo(std::vector<double>{0.2, 0.2, 0.2})
        .min(0, true);
    s.number("radius", "influence distance r: the policy acts within r of the box", "m").defaultsTo(0.1).min(0, true);
    s.number("k_p", "repulsion at the surface", "m/s^2").defaultsTo(40.0).min(0);
    s.number("k_d", "damping of the approach speed at the surface", "1/s").defaultsTo(10.0).min(0);
    s.number("metric", "metric scale w at the surface", "").defaultsTo(20.0).min(0, true);
    return s;
  }

  explicit KeepOutBox(const rmpkit::PluginContext& context)
      : center_(toVector3(context.params.vector("center"))),
        half_size_(0.5 * toVector3(context.params.vector("size"))),
        radius_(context.params.number("radius")),
        k_p_(context.params.number("k_p")),
        k_d_(context.params.number("k_d")),
        metric_(context.params.number("metric")) {}

  int dim() const override { return 3; }

  bool evaluate(const rmpkit::LeafInput& in, rmpkit::LeafOutput& out, rmpkit::Workspace*) const override {
    Eigen::Vector3d normal;
    const double distance = signedDistance(in.x, normal);
    const double s = std::max(radius_ - distance, 0.0) / radius_;
    if (s == 0.0) return true;  // beyond the influence radius: f = 0, M = 0 (the buffers come zeroed)
    const double approach_speed = std::max(-normal.dot(in.xd), 0.0);
    const double acceleration = k_p_ * s * s + k_d_ * s * approach_speed;
    const double weight = metric_ * s * s;
    out.M.noalias() = weight * normal * normal.transpose();
    out.f = weight * acceleration * normal;
    return true;
  }

  /// Signed distance from x to the box (negative inside) and its gradient, the outward unit normal.
  double signedDistance(const Eigen::VectorXd& x, Eigen::Vector3d& normal) const {
    const Eigen::Vector3d offset = x.head<3>() - center_;
    const Eigen::Vector3d sign = offset.unaryExpr([](double v) { return v < 0.0 ? -1.0 : 1.0; });
    const Eigen::Vector3d excess = offset.cwiseAbs() - half_size_;  // > 0 along the axes where x is outside
    if ((excess.array() > 0.0).any()) {
      const Eigen::Vector3d outside = excess.cwiseMax(0.0);
      const double distance = outside.norm();
      normal = sign.cwiseProduct(outside) / distance;
      return distance;
    }
    Eigen::Index axis = 0;  // inside or on the surface: the nearest face
    const double distance = excess.maxCoeff(&axis);
    normal = Eigen::Vector3d::Unit(axis) * sign[axis];
    return distance;
  }

 private:
  static Eigen::Vector3d toVector3(const Eigen::VectorXd& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

  Eigen::Vector3d center_, half_size_;
  double radius_, k_p_, k_d_, metric_;
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::leafPlugin<KeepOutBox>("rmp/keep_out_box",
                                                     "keeps a 3-D point out of an axis-aligned box (m)"))
