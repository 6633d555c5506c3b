#include "octoclear/world_model/footprint.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace octoclear::world_model {
namespace {

struct Footprint {
  bool is_circle = true;
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;         // circle
  Vec2 axis_x = Vec2::UnitX(); // box: unit axes in W
  Vec2 axis_y = Vec2::UnitY();
  double half_x = 0.0, half_y = 0.0;
  std::array<Vec2, 4> corners;  // box, counter-clockwise
};

Footprint footprintOf(const MovableObject& o) {
  Footprint f;
  f.centre = o.X_WO.translation().head<2>();
  if (o.shape.type == ShapeType::Cylinder) {
    f.is_circle = true;
    f.radius = o.shape.radius_m;
    return f;
  }
  f.is_circle = false;
  const double yaw = yawOf(o.X_WO);
  f.axis_x = Vec2(std::cos(yaw), std::sin(yaw));
  f.axis_y = Vec2(-f.axis_x.y(), f.axis_x.x());
  f.half_x = 0.5 * o.shape.size_x_m;
  f.half_y = 0.5 * o.shape.size_y_m;
  const Vec2 ex = f.axis_x * f.half_x, ey = f.axis_y * f.half_y;
  f.corners = {f.centre - ex - ey, f.centre + ex - ey, f.centre + ex + ey, f.centre - ex + ey};
  return f;
}

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Signed distance from a point to a box footprint (negative inside).
double pointBoxSignedDistance(const Vec2& p, const Footprint& box) {
  const Vec2 d = p - box.centre;
  const double qx = std::abs(d.dot(box.axis_x)) - box.half_x;
  const double qy = std::abs(d.dot(box.axis_y)) - box.half_y;
  const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  const double inside = std::min(std::max(qx, qy), 0.0);
  return outside + inside;
}

double boxBoxClearance(const Footprint& a, const Footprint& b) {
  // Separating axis test on the four edge normals; when separated, the distance between two
  // convex polygons is reached between a vertex of one and an edge of the other.
  const std::array<Vec2, 4> axes = {a.axis_x, a.axis_y, b.axis_x, b.axis_y};
  double max_sep = -std::numeric_limits<double>::infinity();
  for (const Vec2& n : axes) {
    double amin = std::numeric_limits<double>::infinity(), amax = -amin;
    double bmin = amin, bmax = -amin;
    for (const Vec2& c : a.corners) {
      amin = std::min(amin, c.dot(n));
      amax = std::max(amax, c.dot(n));
    }
    for (const Vec2& c : b.corners) {
      bmin = std::min(bmin, c.dot(n));
      bmax = std::max(bmax, c.dot(n));
    }
    max_sep = std::max(max_sep, std::max(bmin - amax, amin - bmax));
  }
  if (max_sep <= 0.0) return max_sep;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      best = std::min(best, pointSegmentDistance(a.corners[i], b.corners[j], b.corners[(j + 1) % 4]));
      best = std::min(best, pointSegmentDistance(b.corners[i], a.corners[j], a.corners[(j + 1) % 4]));
    }
  }
  return best;
}

// Signed distance of a point to the line of the polygon edge (a -> b), positive on the left
// (inside for a counter-clockwise polygon).
double insideDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double len = e.norm();
  if (len <= 0.0) return std::numeric_limits<double>::infinity();
  return (e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x())) / len;
}

}  // namespace

double footprintClearance(const MovableObject& a, const MovableObject& b) {
  const Footprint fa = footprintOf(a), fb = footprintOf(b);
  if (fa.is_circle && fb.is_circle) return (fa.centre - fb.centre).norm() - fa.radius - fb.radius;
  if (fa.is_circle) return pointBoxSignedDistance(fa.centre, fb) - fa.radius;
  if (fb.is_circle) return pointBoxSignedDistance(fb.centre, fa) - fb.radius;
  return boxBoxClearance(fa, fb);
}

std::vector<Vec2> supportPolygon(const Table& table) {
  if (!table.support_polygon_W.empty()) return table.support_polygon_W;
  const double hx = 0.5 * table.length_m, hy = 0.5 * table.width_m;
  return {Vec2(-hx, -hy), Vec2(hx, -hy), Vec2(hx, hy), Vec2(-hx, hy)};
}

double supportMargin(const Table& table, const MovableObject& object) {
  const std::vector<Vec2> poly = supportPolygon(table);
  const Footprint f = footprintOf(object);
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    if (f.is_circle) {
      margin = std::min(margin, insideDistance(f.centre, a, b) - f.radius);
    } else {
      for (const Vec2& c : f.corners) margin = std::min(margin, insideDistance(c, a, b));
    }
  }
  return margin;
}

bool isUpright(const MovableObject& object, double tolerance_rad) {
  const Vec3 z = object.X_WO.linear().col(2);
  return z.z() > 0.0 && std::acos(std::clamp(z.z(), -1.0, 1.0)) <= tolerance_rad;
}

}  // namespace octoclear::world_model
