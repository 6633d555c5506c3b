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
  nx_ = static_cast<int>(std::ceil((max_W.x() - min_W.x()) / resolution_m));
  ny_ = static_cast<int>(std::ceil((max_W.y() - min_W.y()) / resolution_m));
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, std::numeric_limits<double>::infinity());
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
  if (cells_.empty()) return;
  const double ext = (f.type == world_model::ShapeType::Cylinder
                          ? f.radius_m
                          : std::hypot(f.half_x_m, f.half_y_m)) + inflate + resolution_m_;
  const int x0 = std::max(0, static_cast<int>(std::floor((f.centre_W.x() - ext - min_W_.x()) / resolution_m_)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((f.centre_W.x() + ext - min_W_.x()) / resolution_m_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((f.centre_W.y() - ext - min_W_.y()) / resolution_m_)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((f.centre_W.y() + ext - min_W_.y()) / resolution_m_)));
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix)
      if (footprintContains(f, cellCentre(ix, iy), inflate + 0.5 * resolution_m_)) {
        double& z = cells_[static_cast<std::size_t>(iy) * nx_ + ix];
        z = std::min(z, z_low);
      }
}

void SweptRegion::addObject(const world_model::Shape& shape, const Pose& X_WO) {
  addFootprint(footprintOf(shape, X_WO), X_WO.translation().z() - 0.5 * shape.height_m, 0.0);
}

void SweptRegion::unite(const SweptRegion& o) {
  if (o.cells_.empty()) return;
  if (cells_.empty()) {
    *this = o;
    return;
  }
  if (o.nx_ != nx_ || o.ny_ != ny_ || o.resolution_m_ != resolution_m_ || o.min_W_ != min_W_)
    throw Error("SweptRegion::unite: the two regions use different grids");
  for (std::size_t i = 0; i < cells_.size(); ++i) cells_[i] = std::min(cells_[i], o.cells_[i]);
}

bool SweptRegion::intersects(const world_model::Shape& shape, const Pose& X_WO, double inflate) const {
  if (cells_.empty()) return false;
  const Footprint f = footprintOf(shape, X_WO);
  const double top = X_WO.translation().z() + 0.5 * shape.height_m;
  const double ext = shape.footprintRadius() + inflate + resolution_m_;
  const int x0 = std::max(0, static_cast<int>(std::floor((f.centre_W.x() - ext - min_W_.x()) / resolution_m_)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((f.centre_W.x() + ext - min_W_.x()) / resolution_m_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((f.centre_W.y() - ext - min_W_.y()) / resolution_m_)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((f.centre_W.y() + ext - min_W_.y()) / resolution_m_)));
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const double z = cells_[static_cast<std::size_t>(iy) * nx_ + ix];
      if (z < top && footprintContains(f, cellCentre(ix, iy), inflate + 0.5 * resolution_m_)) return true;
    }
  return false;
}

}  // namespace octoclear::tamp
