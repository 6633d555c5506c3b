#pragma once
/// A sparse set of occupied voxels on a regular grid in W (swept volumes, the NGR).
/// Voxel (i, j, k) is the cube [i*r, (i+1)*r) x [j*r, (j+1)*r) x [k*r, (k+1)*r) for resolution
/// r. Stored as sorted packed keys (x-major, z-minor), so every z column is contiguous and a
/// shape query costs one binary search per footprint column. Iteration order is deterministic.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::world_model {

/// Integer voxel coordinates; each must lie in [-2^20, 2^20) (about +-10 km at 1 cm).
struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

class VoxelSet {
 public:
  /// An empty set at `resolution_m` (edge length of a voxel, metres; default 1 cm).
  /// Throws octoclear::Error when resolution_m is not positive and finite.
  explicit VoxelSet(double resolution_m = 0.01);

  /// Edge length of one voxel, metres.
  double resolution() const { return resolution_m_; }
  /// Number of voxels in the set.
  std::size_t count() const { flush(); return keys_.size(); }
  bool empty() const { flush(); return keys_.empty(); }
  /// count() * resolution^3, cubic metres.
  double volume_m3() const;
  void clear() { keys_.clear(); pending_.clear(); }

  /// The key of the voxel holding point p_W.
  VoxelKey keyOf(const Vec3& p_W) const;
  /// Centre of voxel `key` in W.
  Vec3 centreOf(const VoxelKey& key) const;

  /// Adds one voxel / the voxel holding a point. Cheap; batched insertions are merged lazily.
  void insert(const VoxelKey& key);
  void insertPoint(const Vec3& p_W) { insert(keyOf(p_W)); }
  /// Adds the z range [z_lo, z_hi] (inclusive key indices) of column (x, y).
  void insertColumn(std::int32_t x, std::int32_t y, std::int32_t z_lo, std::int32_t z_hi);
  /// Adds every voxel that overlaps the upright shape `shape` with centre pose X_WO
  /// (conservative: a voxel touching the shape counts).
  void insertShape(const Shape& shape, const Pose& X_WO);

  /// True when voxel `key` is in the set.
  bool contains(const VoxelKey& key) const;
  bool containsPoint(const Vec3& p_W) const { return contains(keyOf(p_W)); }

  /// True when any voxel of the set overlaps the upright shape (cylinder or box, z axis of
  /// X_WO vertical; its yaw is honoured) with centre pose X_WO. Microseconds for a household
  /// object. `margin_m` inflates the shape's footprint and height (>= 0).
  bool intersects(const Shape& shape, const Pose& X_WO, double margin_m = 0.0) const;
  /// Number of voxels of the set that overlap the shape (same rule as intersects()).
  std::size_t countIntersecting(const Shape& shape, const Pose& X_WO, double margin_m = 0.0) const;

  /// this := this ∪ other. Throws octoclear::Error when the resolutions differ.
  void unite(const VoxelSet& other);
  /// this := this \ other. Throws octoclear::Error when the resolutions differ.
  void subtract(const VoxelSet& other);
  /// Free-function forms.
  friend VoxelSet unionOf(VoxelSet a, const VoxelSet& b) { a.unite(b); return a; }
  friend VoxelSet differenceOf(VoxelSet a, const VoxelSet& b) { a.subtract(b); return a; }

  /// All voxels, sorted (x, then y, then z).
  std::vector<VoxelKey> keys() const;
  /// Axis-aligned bounds of the set in W (min corner, max corner); both zero when empty.
  void bounds(Vec3& min_W, Vec3& max_W) const;

  /// Packed representation (exposed for fast bulk builders such as the motion sweep):
  /// key = (x + 2^20) << 42 | (y + 2^20) << 21 | (z + 2^20).
  static std::uint64_t pack(std::int32_t x, std::int32_t y, std::int32_t z);
  static VoxelKey unpack(std::uint64_t packed);
  /// Replaces the content by `sorted_unique_packed` (must be sorted ascending and unique).
  void assignSortedPacked(std::vector<std::uint64_t> sorted_unique_packed);
  /// The packed keys, sorted ascending.
  const std::vector<std::uint64_t>& packed() const { flush(); return keys_; }

  bool operator==(const VoxelSet& o) const;

 private:
  void flush() const;
  bool columnHasRange(std::int32_t x, std::int32_t y, std::int32_t z_lo, std::int32_t z_hi) const;
  std::size_t columnCountRange(std::int32_t x, std::int32_t y, std::int32_t z_lo,
                               std::int32_t z_hi) const;
  template <class F>
  void forEachShapeColumn(const Shape& shape, const Pose& X_WO, double margin_m, F&& f) const;

  double resolution_m_;
  mutable std::vector<std::uint64_t> keys_;     // sorted unique
  mutable std::vector<std::uint64_t> pending_;  // unsorted insertions not merged yet
};

}  // namespace octoclear::world_model
