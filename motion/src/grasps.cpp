// Grasp generation for upright cylinders and boxes (paper 3.3).
#include "octoclear/motion/grasps.h"

#include <algorithm>
#include <cmath>

#include "octoclear/world_model/error.h"

namespace octoclear::motion {

GraspFamilies graspFamiliesFromString(const std::string& text) {
  if (text == "side") return GraspFamilies::Side;
  if (text == "top") return GraspFamilies::Top;
  if (text == "all") return GraspFamilies::All;
  throw Error("grasp families: expected side, top or all, got \"" + text + "\"");
}

const char* toString(GraspType type) { return type == GraspType::Side ? "side" : "top"; }

std::string Grasp::name() const { return std::string(toString(type)) + std::to_string(index); }

namespace {
// Width of the object measured along the horizontal unit direction d (finger closing axis).
double widthAlong(const world_model::MovableObject& o, const Vec3& d) {
  if (o.shape.type == world_model::ShapeType::Cylinder) return 2.0 * o.shape.radius_m;
  const Eigen::Matrix3d R = o.X_WO.linear();
  return std::abs(d.dot(R.col(0))) * o.shape.size_x_m + std::abs(d.dot(R.col(1))) * o.shape.size_y_m;
}

Pose tcpFrame(const Vec3& p, const Vec3& x_axis, const Vec3& y_axis) {
  Pose X = Pose::Identity();
  X.linear().col(0) = x_axis.normalized();
  X.linear().col(1) = y_axis.normalized();
  X.linear().col(2) = x_axis.normalized().cross(y_axis.normalized());
  X.translation() = p;
  return X;
}
}  // namespace

namespace {
// TCP height of a side grasp above the object's bottom.
double sideGraspHeight(const world_model::Shape& shape, const GraspConfig& config) {
  return std::max(config.side_min_height_m,
                  config.side_height_m >= 0.0 ? config.side_height_m : config.side_height_fraction * shape.height_m);
}
}  // namespace

bool sideGraspFitsHeight(const world_model::Shape& shape, const GraspConfig& config) {
  return sideGraspHeight(shape, config) <= shape.height_m - config.side_min_overlap_m;
}

std::vector<Grasp> generateGrasps(const world_model::MovableObject& object, GraspFamilies families,
                                  const GraspConfig& config) {
  const auto& s = object.shape;
  if (!(s.height_m > 0.0) ||
      (s.type == world_model::ShapeType::Cylinder ? !(s.radius_m > 0.0) : !(s.size_x_m > 0.0 && s.size_y_m > 0.0)))
    throw Error("generateGrasps: object " + std::to_string(object.id) + " has a non-positive size");
  if (config.rotations < 1) throw Error("generateGrasps: rotations must be >= 1, got " + std::to_string(config.rotations));
  std::vector<Grasp> out;
  const Vec3 c = object.X_WO.translation();
  const double bottom = c.z() - 0.5 * s.height_m;
  const double yaw0 = yawOf(object.X_WO) + config.angle_offset_rad;
  const Vec3 up = Vec3::UnitZ();
  // A cylinder is grasped at n rotations about its axis (paper 3.3); a box across its faces
  // (at 60 degrees to a face the fingers would span far more than the face's width).
  const bool box = s.type == world_model::ShapeType::Box;
  const int n = box ? 4 : config.rotations;
  if (families != GraspFamilies::Top) {
    const double h = sideGraspHeight(s, config);
    const bool hand_clears = sideGraspFitsHeight(s, config);
    for (int k = 0; k < n && hand_clears; ++k) {
      const double a = yaw0 + 2.0 * M_PI * k / n;
      const Vec3 out_dir(std::cos(a), std::sin(a), 0.0);  // from the axis towards the gripper
      const Vec3 approach = -out_dir;
      const Vec3 closing = up.cross(approach);
      Grasp g;
      g.object_id = object.id;
      g.type = GraspType::Side;
      g.index = k;
      g.angle_rad = wrapAngle(a);
      g.width_m = widthAlong(object, closing);
      if (g.width_m > config.max_opening_m) continue;
      const Vec3 p(c.x(), c.y(), bottom + h);
      g.X_WT = tcpFrame(p + config.side_axis_distance_m * out_dir, approach, closing);
      g.X_WP = g.X_WT;
      g.X_WP.translation() -= config.pregrasp_backoff_m * approach;
      g.X_TO = g.X_WT.inverse() * object.X_WO;
      out.push_back(g);
    }
  }
  if (families != GraspFamilies::Side) {
    const double h = s.height_m - config.top_depth_m;
    for (int k = 0; k < n; ++k) {
      const double a = yaw0 + 2.0 * M_PI * k / n;
      const Vec3 closing(std::cos(a), std::sin(a), 0.0);
      const Vec3 approach = -up;
      Grasp g;
      g.object_id = object.id;
      g.type = GraspType::Top;
      g.index = k;
      g.angle_rad = wrapAngle(a);
      g.width_m = widthAlong(object, closing);
      if (g.width_m > config.max_opening_m) continue;
      const Vec3 offset_dir = up.cross(closing);
      const Vec3 p(c.x(), c.y(), bottom + h);
      g.X_WT = tcpFrame(p + config.top_axis_distance_m * offset_dir, approach, closing);
      g.X_WP = g.X_WT;
      g.X_WP.translation() -= config.pregrasp_backoff_m * approach;
      g.X_TO = g.X_WT.inverse() * object.X_WO;
      out.push_back(g);
    }
  }
  return out;
}

Grasp regrasp(const Grasp& grasp, const Pose& X_WO_new) {
  Grasp g = grasp;
  const Pose X_WT = X_WO_new * grasp.X_TO.inverse();
  const Pose X_TP = grasp.X_WT.inverse() * grasp.X_WP;
  g.X_WT = X_WT;
  g.X_WP = X_WT * X_TP;
  g.angle_rad = wrapAngle(grasp.angle_rad + yawOf(X_WO_new) - yawOf(grasp.X_WT * grasp.X_TO));
  return g;
}

}  // namespace octoclear::motion
