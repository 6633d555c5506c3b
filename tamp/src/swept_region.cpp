#include "octoclear/tamp/swept_region.h"

#include <algorithm>
#include <cmath>

#include "octoclear/world_model/error.h"

namespace octoclear::tamp {

SweptRegion::SweptRegion(const Vec2& min_W, const Vec2& max_W, double resolution_m)
    : min_W_(min_W), resolution_m_(resolution_m) {
  if (!(resolution_m > 0.0))
    throw Error("SweptRegion: resolution_m must be > 0, got " + std::to_string(resolution_m));
  if (!(max_W.x() > min_W.x() && max_W.y() > min_W.y()))
    throw Error("SweptRegion: empty bounds (max must exceed min in x and y)");
  const double nx = std::ceil((max_W.x() - min_W.x()) / resolution_m);
  const double ny = std::ceil((max_W.y() - min_W.y()) / resolution_m);
  if (!(nx <= 1e8 && ny <= 1e8))
    throw Error("SweptRegion: " + std::to_string(nx) + " x " + std::to_string(ny) + " cells are too many (resolution " +
                std::to_string(resolution_m) + " m)");
  nx_ = static_cast<int>(nx);
  ny_ = static_cast<int>(ny);
}

void SweptRegion::cover(int x0, int y0, int x1, int y1) {
  if (bw_ > 0 && x0 >= bx0_ && y0 >= by0_ && x1 < bx0_ + bw_ && y1 < by0_ + bh_) return;
  if (bw_ > 0) {
    // Grow with some slack (a sweep extends the rectangle a little at a time).
    const int sx = std::max(16, bw_ / 2), sy = std::max(16, bh_ / 2);
    x0 = std::min(x0, x0 < bx0_ ? bx0_ - sx : bx0_);
    y0 = std::min(y0, y0 < by0_ ? by0_ - sy : by0_);
    x1 = std::max(x1, x1 >= bx0_ + bw_ ? bx0_ + bw_ - 1 + sx : bx0_ + bw_ - 1);
    y1 = std::max(y1, y1 >= by0_ + bh_ ? by0_ + bh_ - 1 + sy : by0_ + bh_ - 1);
    x0 = std::max(0, x0);
    y0 = std::max(0, y0);
    x1 = std::min(nx_ - 1, x1);
    y1 = std::min(ny_ - 1, y1);
  }
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  std::vector<double> grown(static_cast<std::size_t>(w) * h, std::numeric_limits<double>::infinity());
  for (int y = 0; y < bh_; ++y)
    std::copy_n(cells_.begin() + static_cast<std::ptrdiff_t>(y) * bw_, bw_,
                grown.begin() + static_cast<std::ptrdiff_t>(by0_ + y - y0) * w + (bx0_ - x0));
  cells_ = std::move(grown);
  bx0_ = x0;
  by0_ = y0;
  bw_ = w;
  bh_ = h;
}

SweptRegion SweptRegion::overTable(const world_model::Table& table, double resolution_m,
                                   double border_m) {
  Vec2 lo, hi;
  supportBounds(table, lo, hi);
  return SweptRegion(lo - Vec2(border_m, border_m), hi + Vec2(border_m, border_m), resolution_m);
}

Vec2 SweptRegion::cellCentre(int ix, int iy) const {
  return min_W_ + Vec2((ix + 0.5) * resolution_m_, (iy + 0.5) * resolution_m_);
}

std::size_t SweptRegion::occupiedCells() const {
  std::size_t n = 0;
  for (double z : cells_)
    if (std::isfinite(z)) ++n;
  return n;
}

void SweptRegion::addDisc(const Vec2& c, double r, double z_low) {
  Footprint f;
  f.type = world_model::ShapeType::Cylinder;
  f.centre_W = c;
  f.radius_m = r;
  addFootprint(f, z_low, 0.0);
}

void SweptRegion::addFootprint(const Footprint& f, double z_low, double inflate) {
  if (nx_ == 0) return;
  const double ext = (f.type == world_model::ShapeType::Cylinder
                          ? f.radius_m
                          : std::hypot(f.half_x_m, f.half_y_m)) + inflate + resolution_m_;
  const int x0 = std::max(0, static_cast<int>(std::floor((f.centre_W.x() - ext - min_W_.x()) / resolution_m_)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((f.centre_W.x() + ext - min_W_.x()) / resolution_m_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((f.centre_W.y() - ext - min_W_.y()) / resolution_m_)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((f.centre_W.y() + ext - min_W_.y()) / resolution_m_)));
  if (x0 > x1 || y0 > y1) return;
  bool grown = false;
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix)
      if (footprintContains(f, cellCentre(ix, iy), inflate + 0.5 * resolution_m_)) {
        if (!grown) {
          cover(x0, y0, x1, y1);
          grown = true;
        }
        double& z = cell(ix, iy);
        z = std::min(z, z_low);
      }
}

void SweptRegion::addObject(const world_model::Shape& shape, const Pose& X_WO) {
  addFootprint(footprintOf(shape, X_WO), X_WO.translation().z() - 0.5 * shape.height_m, 0.0);
}

void SweptRegion::unite(const SweptRegion& o) {
  if (o.nx_ == 0) return;
  if (nx_ == 0) {
    *this = o;
    return;
  }
  if (o.nx_ != nx_ || o.ny_ != ny_ || o.resolution_m_ != resolution_m_ || o.min_W_ != min_W_)
    throw Error("SweptRegion::unite: the two regions use different grids");
  if (o.bw_ == 0) return;
  cover(o.bx0_, o.by0_, o.bx0_ + o.bw_ - 1, o.by0_ + o.bh_ - 1);
  for (int y = 0; y < o.bh_; ++y) {
    const double* src = o.cells_.data() + static_cast<std::size_t>(y) * o.bw_;
    double* dst = &cell(o.bx0_, o.by0_ + y);
    for (int x = 0; x < o.bw_; ++x) dst[x] = std::min(dst[x], src[x]);
  }
}

bool SweptRegion::intersects(const world_model::Shape& shape, const Pose& X_WO, double inflate) const {
  if (bw_ == 0) return false;
  const Footprint f = footprintOf(shape, X_WO);
  const double top = X_WO.translation().z() + 0.5 * shape.height_m;
  const double ext = shape.footprintRadius() + inflate + resolution_m_;
  const int x0 = std::max(bx0_, static_cast<int>(std::floor((f.centre_W.x() - ext - min_W_.x()) / resolution_m_)));
  const int x1 = std::min(bx0_ + bw_ - 1, static_cast<int>(std::floor((f.centre_W.x() + ext - min_W_.x()) / resolution_m_)));
  const int y0 = std::max(by0_, static_cast<int>(std::floor((f.centre_W.y() - ext - min_W_.y()) / resolution_m_)));
  const int y1 = std::min(by0_ + bh_ - 1, static_cast<int>(std::floor((f.centre_W.y() + ext - min_W_.y()) / resolution_m_)));
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const double z = lowestZ(ix, iy);
      if (z < top && footprintContains(f, cellCentre(ix, iy), inflate + 0.5 * resolution_m_)) return true;
    }
  return false;
}

}  // namespace octoclear::tamp
