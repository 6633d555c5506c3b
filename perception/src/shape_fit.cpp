// Shape fitting: one upright cylinder or box per object, from its points and normals in W.
#include <algorithm>
#include <cmath>

#include "geometry2d.h"
#include "pipeline.h"

namespace octoclear::perception::detail {
namespace {

// An object's points as the fits read them: footprint points, side points (near-horizontal
// normals) with their normals' yaw, the top's mean.
struct ShapeSamples {
  const std::vector<Vec3>& P;
  const std::vector<Vec3>& N;
  double height = 0.0;
  std::vector<Vec2> side, all;
  std::vector<double> side_yaw;
  Vec2 top_mean = Vec2::Zero();
  int ntop = 0;

  ShapeSamples(const std::vector<Vec3>& p, const std::vector<Vec3>& n) : P(p), N(n) {
    std::vector<double> zs;
    for (const auto& q : P) zs.push_back(q.z());
    height = std::max(0.01, percentile(zs, 0.98));
    for (std::size_t i = 0; i < P.size(); ++i) {
      const Vec2 q(P[i].x(), P[i].y());
      all.push_back(q);
      if (std::abs(N[i].z()) < 0.6) {
        side.push_back(q);
        side_yaw.push_back(std::atan2(N[i].y(), N[i].x()));
      } else if (N[i].z() > 0.8) {
        top_mean += q;
        ++ntop;
      }
    }
    if (ntop) top_mean /= ntop;
  }
  // Adds the top's squared distances from the fitted height.
  void topResidual(double& sum, int& n) const {
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (N[i].z() > 0.8) {
        sum += (P[i].z() - height) * (P[i].z() - height);
        ++n;
      }
    }
  }
};

struct CylinderFit {
  Vec2 c;
  double r = 0.0;
  double res = 1e9;
  bool ok = false;
  double trimmed_m = 0.0;  // side points farther than this from the circle were left out of it
};

CylinderFit fitCylinder(const ShapeSamples& s, const PerceptionConfig& cfg) {
  CylinderFit f;
  if (s.side.size() >= 20 && fitCircleRobust(s.side, f.c, f.r, f.trimmed_m) && f.r <= cfg.max_cylinder_radius_m &&
      f.r > 0.005) {
    double sum = 0;
    int n = 0;
    for (const auto& q : s.side) {
      const double e = (q - f.c).norm() - f.r;
      sum += e * e;
      ++n;
    }
    s.topResidual(sum, n);
    f.res = std::sqrt(sum / std::max(1, n));
    f.ok = true;
  } else if (s.side.size() < 20 && s.ntop >= 20) {
    // Seen from above only: the top disk.
    f.c = s.top_mean;
    std::vector<double> d;
    for (const auto& q : s.all) d.push_back((q - f.c).norm());
    f.r = std::max(0.005, percentile(d, 0.97));
    double sum = 0;
    int n = 0;
    s.topResidual(sum, n);
    f.res = std::sqrt(sum / std::max(1, n));
    f.ok = f.r <= cfg.max_cylinder_radius_m;
  }
  return f;
}

struct BoxFit {
  double yaw = 0.0;
  Vec2 ex, ey;
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  double res = 0.0;
};

// Box: yaw from the side normals (mod 90 deg), else from the footprint's rectangle.
BoxFit fitBox(const ShapeSamples& s, const Vec3& sensor_W, const PerceptionConfig& cfg) {
  BoxFit b;
  if (s.side_yaw.size() >= 10) {
    double sx = 0, sy = 0;
    for (double a : s.side_yaw) {
      sx += std::cos(4 * a);
      sy += std::sin(4 * a);
    }
    b.yaw = std::atan2(sy, sx) / 4.0;
  } else {
    const auto rect = detail::minAreaRect(detail::convexHull(s.all));
    b.yaw = std::atan2(rect.axis_long.y(), rect.axis_long.x());
  }
  b.ex = Vec2(std::cos(b.yaw), std::sin(b.yaw));
  b.ey = Vec2(-std::sin(b.yaw), std::cos(b.yaw));
  std::vector<double> us, vs;
  for (const auto& q : s.all) {
    us.push_back(q.dot(b.ex));
    vs.push_back(q.dot(b.ey));
  }
  b.u0 = percentile(us, 0.01);
  b.u1 = percentile(us, 0.99);
  b.v0 = percentile(vs, 0.01);
  b.v1 = percentile(vs, 0.99);
  // One face seen only: extend away from the sensor to a plausible depth.
  const Vec2 s2(sensor_W.x(), sensor_W.y());
  const double min_extent = 0.02;
  if (b.u1 - b.u0 < min_extent) {
    const double depth = std::max(cfg.default_box_depth_m, b.u1 - b.u0);
    if (s2.dot(b.ex) < 0.5 * (b.u0 + b.u1)) b.u1 = b.u0 + depth; else b.u0 = b.u1 - depth;
  }
  if (b.v1 - b.v0 < min_extent) {
    const double depth = std::max(cfg.default_box_depth_m, b.v1 - b.v0);
    if (s2.dot(b.ey) < 0.5 * (b.v0 + b.v1)) b.v1 = b.v0 + depth; else b.v0 = b.v1 - depth;
  }
  double sum = 0;
  int n = 0;
  for (const auto& q : s.side.size() >= 20 ? s.side : s.all) {
    const double u = q.dot(b.ex), v = q.dot(b.ey);
    const double e = std::min(std::min(std::abs(u - b.u0), std::abs(u - b.u1)),
                              std::min(std::abs(v - b.v0), std::abs(v - b.v1)));
    sum += e * e;
    ++n;
  }
  s.topResidual(sum, n);
  b.res = std::sqrt(sum / std::max(1, n));
  return b;
}

// A cylinder is at least as wide as what the sensor sees of it: a circle fitted to a
// flattish, noisy far arc can come out far too small. Across the viewing direction the
// visible points span (2nd to 98th percentile) at most the diameter; when the fit is
// narrower, widen it and put its centre a radius behind the visible front. Points the
// robust fit left out beyond the circle (a handle) do not count.
void widenToView(const ShapeSamples& s, const Vec3& sensor_W, const PerceptionConfig& cfg, CylinderFit& f) {
  std::vector<Vec2> body;
  for (const auto& q : s.all)
    if (f.trimmed_m == 0.0 || (q - f.c).norm() <= f.r + f.trimmed_m) body.push_back(q);
  Vec2 mean = Vec2::Zero();
  for (const auto& q : body) mean += q;
  mean /= static_cast<double>(std::max<std::size_t>(1, body.size()));
  Vec2 d = mean - Vec2(sensor_W.x(), sensor_W.y());
  if (!(d.norm() > 1e-6 && body.size() >= 20)) return;
  d.normalize();
  const Vec2 e(-d.y(), d.x());
  std::vector<double> across, along;
  for (const auto& q : body) {
    across.push_back(q.dot(e));
    along.push_back(q.dot(d));
  }
  const double lo = percentile(across, 0.02), hi = percentile(across, 0.98);
  const double width = hi - lo;
  if (2.0 * f.r < 0.9 * width && 0.5 * width <= cfg.max_cylinder_radius_m) {
    f.r = 0.5 * width;
    const double front = percentile(along, 0.05);
    f.c = 0.5 * (lo + hi) * e + (front + f.r) * d;
  }
}

}  // namespace

FittedShape fitShape(const std::vector<Vec3>& P, const std::vector<Vec3>& N, const Vec3& sensor_W,
                     const PerceptionConfig& cfg) {
  const ShapeSamples s(P, N);
  CylinderFit cyl = fitCylinder(s, cfg);
  const BoxFit box = fitBox(s, sensor_W, cfg);
  FittedShape out;
  if (cyl.ok && cyl.res <= box.res * cfg.cylinder_preference) {
    widenToView(s, sensor_W, cfg, cyl);
    out.shape = world_model::Shape::cylinder(cyl.r, s.height);
    out.X_WO = poseFromXYZYaw(cyl.c.x(), cyl.c.y(), s.height / 2, 0.0);
    out.residual_m = cyl.res;
  } else {
    const Vec2 c = 0.5 * (box.u0 + box.u1) * box.ex + 0.5 * (box.v0 + box.v1) * box.ey;
    out.shape = world_model::Shape::box(std::max(0.005, box.u1 - box.u0), std::max(0.005, box.v1 - box.v0), s.height);
    out.X_WO = poseFromXYZYaw(c.x(), c.y(), s.height / 2, wrapAngle(box.yaw));
    out.residual_m = box.res;
  }
  return out;
}

}  // namespace octoclear::perception::detail
