// VoxelSet: sorted packed keys; shape queries walk the footprint columns.
#include "octoclear/world_model/voxel_set.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "octoclear/world_model/error.h"

namespace octoclear::world_model {
namespace {
constexpr std::int64_t kOffset = 1 << 20;
constexpr std::uint64_t kMask = (1ull << 21) - 1;

std::int32_t checkedIndex(double v) {
  const double f = std::floor(v);
  if (!(f >= -static_cast<double>(kOffset) && f < static_cast<double>(kOffset)))
    throw Error("VoxelSet: coordinate " + std::to_string(v) + " (in voxels) is outside the grid of +-2^20 voxels");
  return static_cast<std::int32_t>(f);
}
}  // namespace

VoxelSet::VoxelSet(double resolution_m) : resolution_m_(resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    throw Error("VoxelSet: resolution_m must be positive and finite, got " + std::to_string(resolution_m));
}

double VoxelSet::volume_m3() const { return static_cast<double>(count()) * resolution_m_ * resolution_m_ * resolution_m_; }

std::uint64_t VoxelSet::pack(std::int32_t x, std::int32_t y, std::int32_t z) {
  return (static_cast<std::uint64_t>(x + kOffset) << 42) | (static_cast<std::uint64_t>(y + kOffset) << 21) |
         static_cast<std::uint64_t>(z + kOffset);
}
VoxelKey VoxelSet::unpack(std::uint64_t p) {
  VoxelKey k;
  k.x = static_cast<std::int32_t>(static_cast<std::int64_t>((p >> 42) & kMask) - kOffset);
  k.y = static_cast<std::int32_t>(static_cast<std::int64_t>((p >> 21) & kMask) - kOffset);
  k.z = static_cast<std::int32_t>(static_cast<std::int64_t>(p & kMask) - kOffset);
  return k;
}

VoxelKey VoxelSet::keyOf(const Vec3& p) const {
  return {checkedIndex(p.x() / resolution_m_), checkedIndex(p.y() / resolution_m_), checkedIndex(p.z() / resolution_m_)};
}
Vec3 VoxelSet::centreOf(const VoxelKey& k) const {
  return Vec3((k.x + 0.5) * resolution_m_, (k.y + 0.5) * resolution_m_, (k.z + 0.5) * resolution_m_);
}

void VoxelSet::insert(const VoxelKey& k) {
  if (k.x < -kOffset || k.x >= kOffset || k.y < -kOffset || k.y >= kOffset || k.z < -kOffset || k.z >= kOffset)
    throw Error("VoxelSet::insert: key outside the grid of +-2^20 voxels");
  pending_.push_back(pack(k.x, k.y, k.z));
}
void VoxelSet::insertColumn(std::int32_t x, std::int32_t y, std::int32_t z_lo, std::int32_t z_hi) {
  for (std::int32_t z = z_lo; z <= z_hi; ++z) insert({x, y, z});
}

void VoxelSet::flush() const {
  if (pending_.empty()) return;
  std::sort(pending_.begin(), pending_.end());
  pending_.erase(std::unique(pending_.begin(), pending_.end()), pending_.end());
  if (keys_.empty()) {
    keys_.swap(pending_);
  } else {
    std::vector<std::uint64_t> merged;
    merged.reserve(keys_.size() + pending_.size());
    std::set_union(keys_.begin(), keys_.end(), pending_.begin(), pending_.end(), std::back_inserter(merged));
    keys_.swap(merged);
  }
  pending_.clear();
}

bool VoxelSet::contains(const VoxelKey& k) const {
  flush();
  return std::binary_search(keys_.begin(), keys_.end(), pack(k.x, k.y, k.z));
}

bool VoxelSet::columnHasRange(std::int32_t x, std::int32_t y, std::int32_t z_lo, std::int32_t z_hi) const {
  auto it = std::lower_bound(keys_.begin(), keys_.end(), pack(x, y, z_lo));
  return it != keys_.end() && *it <= pack(x, y, z_hi);
}
std::size_t VoxelSet::columnCountRange(std::int32_t x, std::int32_t y, std::int32_t z_lo, std::int32_t z_hi) const {
  auto lo = std::lower_bound(keys_.begin(), keys_.end(), pack(x, y, z_lo));
  auto hi = std::upper_bound(lo, keys_.end(), pack(x, y, z_hi));
  return static_cast<std::size_t>(hi - lo);
}

// Calls f(ix, iy, iz_lo, iz_hi) for every footprint column of voxels overlapping the shape.
template <class F>
void VoxelSet::forEachShapeColumn(const Shape& shape, const Pose& X_WO, double margin_m, F&& f) const {
  if (margin_m < 0.0) throw Error("VoxelSet: margin_m must be >= 0");
  const double r = resolution_m_;
  const Vec3 c = X_WO.translation();
  const double h = 0.5 * shape.height_m + margin_m;
  const std::int32_t z_lo = checkedIndex((c.z() - h) / r), z_hi = checkedIndex((c.z() + h) / r);
  if (shape.type == ShapeType::Cylinder) {
    const double R = shape.radius_m + margin_m;
    if (!(R > 0.0)) throw Error("VoxelSet: cylinder radius must be positive");
    const std::int32_t x0 = checkedIndex((c.x() - R) / r), x1 = checkedIndex((c.x() + R) / r);
    const std::int32_t y0 = checkedIndex((c.y() - R) / r), y1 = checkedIndex((c.y() + R) / r);
    for (std::int32_t ix = x0; ix <= x1; ++ix) {
      // distance from the circle centre to the cell [ix*r, (ix+1)*r] along x
      const double cx0 = ix * r, cx1 = cx0 + r;
      const double dx = c.x() < cx0 ? cx0 - c.x() : (c.x() > cx1 ? c.x() - cx1 : 0.0);
      for (std::int32_t iy = y0; iy <= y1; ++iy) {
        const double cy0 = iy * r, cy1 = cy0 + r;
        const double dy = c.y() < cy0 ? cy0 - c.y() : (c.y() > cy1 ? c.y() - cy1 : 0.0);
        if (dx * dx + dy * dy <= R * R) {
          if (f(ix, iy, z_lo, z_hi)) return;
        }
      }
    }
  } else {
    const double hx = 0.5 * shape.size_x_m + margin_m, hy = 0.5 * shape.size_y_m + margin_m;
    if (!(hx > 0.0 && hy > 0.0)) throw Error("VoxelSet: box size must be positive");
    const double yaw = yawOf(X_WO);
    const double ca = std::cos(yaw), sa = std::sin(yaw);
    const double ex = std::abs(ca) * hx + std::abs(sa) * hy, ey = std::abs(sa) * hx + std::abs(ca) * hy;
    const std::int32_t x0 = checkedIndex((c.x() - ex) / r), x1 = checkedIndex((c.x() + ex) / r);
    const std::int32_t y0 = checkedIndex((c.y() - ey) / r), y1 = checkedIndex((c.y() + ey) / r);
    const double half = 0.5 * r;
    for (std::int32_t ix = x0; ix <= x1; ++ix)
      for (std::int32_t iy = y0; iy <= y1; ++iy) {
        // separating axes: the box's own axes (the world axes are covered by the loop bounds)
        const double px = (ix + 0.5) * r - c.x(), py = (iy + 0.5) * r - c.y();
        const double u = ca * px + sa * py, v = -sa * px + ca * py;
        const double cell_u = half * (std::abs(ca) + std::abs(sa)), cell_v = cell_u;
        if (std::abs(u) <= hx + cell_u && std::abs(v) <= hy + cell_v) {
          if (f(ix, iy, z_lo, z_hi)) return;
        }
      }
  }
}

void VoxelSet::insertShape(const Shape& shape, const Pose& X_WO) {
  forEachShapeColumn(shape, X_WO, 0.0, [&](std::int32_t x, std::int32_t y, std::int32_t z0, std::int32_t z1) {
    for (std::int32_t z = z0; z <= z1; ++z) pending_.push_back(pack(x, y, z));
    return false;
  });
}

bool VoxelSet::intersects(const Shape& shape, const Pose& X_WO, double margin_m) const {
  flush();
  if (keys_.empty()) return false;
  bool hit = false;
  forEachShapeColumn(shape, X_WO, margin_m, [&](std::int32_t x, std::int32_t y, std::int32_t z0, std::int32_t z1) {
    hit = columnHasRange(x, y, z0, z1);
    return hit;
  });
  return hit;
}

std::size_t VoxelSet::countIntersecting(const Shape& shape, const Pose& X_WO, double margin_m) const {
  flush();
  std::size_t n = 0;
  forEachShapeColumn(shape, X_WO, margin_m, [&](std::int32_t x, std::int32_t y, std::int32_t z0, std::int32_t z1) {
    n += columnCountRange(x, y, z0, z1);
    return false;
  });
  return n;
}

void VoxelSet::unite(const VoxelSet& other) {
  if (other.resolution_m_ != resolution_m_)
    throw Error("VoxelSet::unite: resolutions differ (" + std::to_string(resolution_m_) + " vs " +
                std::to_string(other.resolution_m_) + " m)");
  other.flush();
  pending_.insert(pending_.end(), other.keys_.begin(), other.keys_.end());
  flush();
}
void VoxelSet::subtract(const VoxelSet& other) {
  if (other.resolution_m_ != resolution_m_)
    throw Error("VoxelSet::subtract: resolutions differ (" + std::to_string(resolution_m_) + " vs " +
                std::to_string(other.resolution_m_) + " m)");
  flush();
  other.flush();
  std::vector<std::uint64_t> out;
  out.reserve(keys_.size());
  std::set_difference(keys_.begin(), keys_.end(), other.keys_.begin(), other.keys_.end(), std::back_inserter(out));
  keys_.swap(out);
}

std::vector<VoxelKey> VoxelSet::keys() const {
  flush();
  std::vector<VoxelKey> out;
  out.reserve(keys_.size());
  for (auto p : keys_) out.push_back(unpack(p));
  return out;
}

void VoxelSet::bounds(Vec3& lo, Vec3& hi) const {
  flush();
  lo = hi = Vec3::Zero();
  if (keys_.empty()) return;
  VoxelKey a = unpack(keys_.front());
  Eigen::Vector3i mn(a.x, a.y, a.z), mx = mn;
  for (auto p : keys_) {
    VoxelKey k = unpack(p);
    mn = mn.cwiseMin(Eigen::Vector3i(k.x, k.y, k.z));
    mx = mx.cwiseMax(Eigen::Vector3i(k.x, k.y, k.z));
  }
  lo = mn.cast<double>() * resolution_m_;
  hi = (mx.cast<double>() + Eigen::Vector3d::Ones()) * resolution_m_;
}

void VoxelSet::assignSortedPacked(std::vector<std::uint64_t> sorted) {
  pending_.clear();
  keys_ = std::move(sorted);
}

bool VoxelSet::operator==(const VoxelSet& o) const {
  flush();
  o.flush();
  return resolution_m_ == o.resolution_m_ && keys_ == o.keys_;
}

}  // namespace octoclear::world_model
