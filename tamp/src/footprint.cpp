#include "octoclear/tamp/footprint.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace octoclear::tamp {
namespace {

using world_model::ShapeType;

// Point expressed in the rectangle's own frame.
Vec2 toLocal(const Footprint& f, const Vec2& p) {
  const double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
  const Vec2 d = p - f.centre_W;
  return Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
}

// Distance from a point to the rectangle (0 inside).
double rectDistance(const Footprint& f, const Vec2& p) {
  const Vec2 l = toLocal(f, p);
  const double dx = std::max(std::abs(l.x()) - f.half_x_m, 0.0);
  const double dy = std::max(std::abs(l.y()) - f.half_y_m, 0.0);
  return std::hypot(dx, dy);
}

std::array<Vec2, 4> corners(const Footprint& f, double inflate) {
  const double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
  const Vec2 ax(c, s), ay(-s, c);
  const double hx = f.half_x_m + inflate, hy = f.half_y_m + inflate;
  return {f.centre_W + hx * ax + hy * ay, f.centre_W - hx * ax + hy * ay,
          f.centre_W - hx * ax - hy * ay, f.centre_W + hx * ax - hy * ay};
}

bool separatedOnAxis(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b, const Vec2& axis) {
  double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
  for (const auto& p : a) {
    const double v = p.dot(axis);
    amin = std::min(amin, v);
    amax = std::max(amax, v);
  }
  for (const auto& p : b) {
    const double v = p.dot(axis);
    bmin = std::min(bmin, v);
    bmax = std::max(bmax, v);
  }
  return amax <= bmin || bmax <= amin;
}

bool polygonContains(const std::vector<Vec2>& poly, const Vec2& p, double margin) {
  // Convex, counter-clockwise: the point must be at least `margin` left of every edge.
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % n];
    const Vec2 e = b - a;
    const double len = e.norm();
    if (len <= 0.0) continue;
    const double cross = (e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x())) / len;
    if (cross < margin) return false;
  }
  return true;
}

}  // namespace

Footprint footprintOf(const world_model::Shape& shape, const Pose& X_WO) {
  Footprint f;
  f.type = shape.type;
  f.centre_W = X_WO.translation().head<2>();
  f.yaw_rad = yawOf(X_WO);
  f.radius_m = shape.radius_m;
  f.half_x_m = 0.5 * shape.size_x_m;
  f.half_y_m = 0.5 * shape.size_y_m;
  return f;
}

bool footprintContains(const Footprint& f, const Vec2& p_W, double inflate_m) {
  if (f.type == ShapeType::Cylinder) return (p_W - f.centre_W).norm() <= f.radius_m + inflate_m;
  return rectDistance(f, p_W) <= inflate_m;
}

bool footprintsOverlap(const Footprint& a, const Footprint& b, double gap_m) {
  const double g = std::max(gap_m, 0.0);
  if (a.type == ShapeType::Cylinder && b.type == ShapeType::Cylinder)
    return (a.centre_W - b.centre_W).norm() < a.radius_m + b.radius_m + g;
  if (a.type == ShapeType::Cylinder) return rectDistance(b, a.centre_W) < a.radius_m + g;
  if (b.type == ShapeType::Cylinder) return rectDistance(a, b.centre_W) < b.radius_m + g;
  // Two rectangles: inflate one by the gap (corners squared off: conservative by < gap).
  const auto ca = corners(a, g), cb = corners(b, 0.0);
  const double angles[2] = {a.yaw_rad, b.yaw_rad};
  for (double yaw : angles) {
    const Vec2 ax(std::cos(yaw), std::sin(yaw)), ay(-std::sin(yaw), std::cos(yaw));
    if (separatedOnAxis(ca, cb, ax) || separatedOnAxis(ca, cb, ay)) return false;
  }
  return true;
}

void supportBounds(const world_model::Table& table, Vec2& min_W, Vec2& max_W) {
  if (table.support_polygon_W.size() >= 3) {
    min_W = Vec2(1e300, 1e300);
    max_W = Vec2(-1e300, -1e300);
    for (const auto& p : table.support_polygon_W) {
      min_W = min_W.cwiseMin(p);
      max_W = max_W.cwiseMax(p);
    }
    return;
  }
  min_W = Vec2(-0.5 * table.length_m, -0.5 * table.width_m);
  max_W = Vec2(0.5 * table.length_m, 0.5 * table.width_m);
}

bool pointOnSupport(const world_model::Table& table, const Vec2& p, double margin_m) {
  if (table.support_polygon_W.size() >= 3) return polygonContains(table.support_polygon_W, p, margin_m);
  return std::abs(p.x()) <= 0.5 * table.length_m - margin_m &&
         std::abs(p.y()) <= 0.5 * table.width_m - margin_m;
}

bool footprintOnSupport(const world_model::Table& table, const Footprint& f, double margin_m) {
  if (f.type == ShapeType::Cylinder) return pointOnSupport(table, f.centre_W, margin_m + f.radius_m);
  for (const auto& c : corners(f, 0.0))
    if (!pointOnSupport(table, c, margin_m)) return false;
  return true;
}

}  // namespace octoclear::tamp
