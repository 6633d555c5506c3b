#pragma once
// Small 2D geometry helpers of perception (private).
#include <algorithm>
#include <cmath>
#include <vector>

#include "octoclear/world_model/geometry.h"

namespace octoclear::perception::detail {

inline double cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// Convex hull, counter-clockwise, no repeated first point (Andrew's monotone chain).
inline std::vector<Vec2> convexHull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

/// Signed distance of p to a CCW convex polygon: negative inside.
inline double polygonSignedDistance(const std::vector<Vec2>& poly, const Vec2& p) {
  if (poly.size() < 3) return 1e9;
  double max_out = -1e9;
  double min_edge = 1e9;
  bool inside = true;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const Vec2 e = b - a;
    const double len = e.norm();
    if (len < 1e-12) continue;
    const double side = cross2(a, b, p) / len;  // > 0 inside (left of edge)
    if (side < 0) inside = false;
    max_out = std::max(max_out, -side);
    const double t = std::clamp((p - a).dot(e) / (len * len), 0.0, 1.0);
    min_edge = std::min(min_edge, (a + t * e - p).norm());
  }
  return inside ? -min_edge : min_edge;
}

struct OrientedRect {
  Vec2 center = Vec2::Zero();
  Vec2 axis_long = Vec2::UnitX();  // unit
  double length = 0.0;             // along axis_long
  double width = 0.0;
};

/// Minimum-area enclosing rectangle of a convex polygon (rotating edges).
inline OrientedRect minAreaRect(const std::vector<Vec2>& hull) {
  OrientedRect best;
  double best_area = 1e300;
  if (hull.size() < 3) {
    if (!hull.empty()) best.center = hull.front();
    return best;
  }
  for (std::size_t i = 0; i < hull.size(); ++i) {
    Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() < 1e-12) continue;
    e.normalize();
    const Vec2 n(-e.y(), e.x());
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    for (const auto& p : hull) {
      u0 = std::min(u0, p.dot(e));
      u1 = std::max(u1, p.dot(e));
      v0 = std::min(v0, p.dot(n));
      v1 = std::max(v1, p.dot(n));
    }
    const double area = (u1 - u0) * (v1 - v0);
    if (area < best_area - 1e-12) {
      best_area = area;
      best.center = 0.5 * (u0 + u1) * e + 0.5 * (v0 + v1) * n;
      if (u1 - u0 >= v1 - v0) {
        best.axis_long = e;
        best.length = u1 - u0;
        best.width = v1 - v0;
      } else {
        best.axis_long = n;
        best.length = v1 - v0;
        best.width = u1 - u0;
      }
    }
  }
  return best;
}

}  // namespace octoclear::perception::detail
