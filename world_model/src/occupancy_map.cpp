#include "octoclear/world_model/occupancy_map.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"

namespace octoclear::world_model {
namespace {

// OctoMap reports progress on std::cout / std::cerr while reading and writing; library code
// must not print, so the streams are muted for the duration of the call.
class MuteStdout {
 public:
  MuteStdout() : saved_(std::cout.rdbuf(nullptr)), saved_err_(std::cerr.rdbuf(nullptr)) {}
  ~MuteStdout() {
    std::cout.rdbuf(saved_);
    std::cerr.rdbuf(saved_err_);
  }
  MuteStdout(const MuteStdout&) = delete;
  MuteStdout& operator=(const MuteStdout&) = delete;

 private:
  std::streambuf* saved_;
  std::streambuf* saved_err_;
};

octomap::point3d toOcto(const Vec3& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}

// Clips the segment a->b to the box; false when it misses the box.
bool clipSegment(const Vec3& a, const Vec3& b, const AlignedBox3& box, Vec3& a_out, Vec3& b_out) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (a[i] < box.min[i] || a[i] > box.max[i]) return false;
      continue;
    }
    double ta = (box.min[i] - a[i]) / d[i];
    double tb = (box.max[i] - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  a_out = a + t0 * d;
  b_out = a + t1 * d;
  return true;
}

// Owner priority on ties: objects (lower id first) over the table over unassigned.
int tieRank(int owner) { return owner >= 2 ? 1000000 - owner : owner; }
int betterOwner(int owner_a, int count_a, int owner_b, int count_b) {
  if (count_a != count_b) return count_a > count_b ? owner_a : owner_b;
  return tieRank(owner_a) >= tieRank(owner_b) ? owner_a : owner_b;
}

// Largest ray box (cells) written directly as a tree (the free-count table takes 4 bytes a cell).
constexpr std::size_t kMaxDirectBuildCells = 16u * 1000u * 1000u;

// Morton code of a key: bit b of x, y, z at 3b, 3b + 1, 3b + 2 (OctoMap's child index order:
// x is bit 0, y bit 1, z bit 2), so every octree cube is one contiguous range of codes.
std::uint64_t morton(const octomap::OcTreeKey& k) {
  auto spread = [](std::uint64_t v) {
    v &= 0xffff;
    v = (v | (v << 32)) & 0x1f00000000ffffULL;
    v = (v | (v << 16)) & 0x1f0000ff0000ffULL;
    v = (v | (v << 8)) & 0x100f00f00f00f00fULL;
    v = (v | (v << 4)) & 0x10c30c30c30c30c3ULL;
    v = (v | (v << 2)) & 0x1249249249249249ULL;
    return v;
  };
  return spread(k[0]) | (spread(k[1]) << 1) | (spread(k[2]) << 2);
}

}  // namespace

void OccupancyMap::buildDirect(std::vector<std::pair<octomap::OcTreeKey, int>> occupied,
                               const std::vector<std::uint8_t>& free_grid,
                               const octomap::OcTreeKey& kmin, const octomap::OcTreeKey& kmax) {
  const bool has_grid = kmin[0] <= kmax[0] && kmin[1] <= kmax[1] && kmin[2] <= kmax[2];
  const long nx = has_grid ? kmax[0] - kmin[0] + 1 : 0;
  const long ny = has_grid ? kmax[1] - kmin[1] + 1 : 0;
  const long nz = has_grid ? kmax[2] - kmin[2] + 1 : 0;
  // Summed-volume table of the free cells: S(x, y, z) = free cells in [0,x) x [0,y) x [0,z).
  std::vector<std::uint32_t> S(has_grid ? static_cast<std::size_t>((nx + 1) * (ny + 1) * (nz + 1)) : 0, 0);
  auto sidx = [&](long x, long y, long z) {
    return static_cast<std::size_t>((z * (ny + 1) + y) * (nx + 1) + x);
  };
  for (long z = 1; z <= nz; ++z)
    for (long y = 1; y <= ny; ++y)
      for (long x = 1; x <= nx; ++x) {
        const std::uint32_t f = free_grid[static_cast<std::size_t>(((z - 1) * ny + (y - 1)) * nx + (x - 1))];
        S[sidx(x, y, z)] = f + S[sidx(x - 1, y, z)] + S[sidx(x, y - 1, z)] + S[sidx(x, y, z - 1)] -
                           S[sidx(x - 1, y - 1, z)] - S[sidx(x - 1, y, z - 1)] - S[sidx(x, y - 1, z - 1)] +
                           S[sidx(x - 1, y - 1, z - 1)];
      }
  std::vector<std::uint64_t> codes(occupied.size());
  std::sort(occupied.begin(), occupied.end(),
            [](const auto& a, const auto& b) { return morton(a.first) < morton(b.first); });
  for (std::size_t i = 0; i < occupied.size(); ++i) codes[i] = morton(occupied[i].first);

  // Node kinds, as in the .bt stream: 0 unknown, 1 occupied leaf, 2 free leaf, 3 inner node.
  const int depth = static_cast<int>(tree_->getTreeDepth());
  auto kind = [&](int level, const long base[3]) -> int {
    const int shift = depth - level;  // cube edge 2^shift keys
    const long size = 1L << shift;
    std::uint64_t m0 = morton(octomap::OcTreeKey(static_cast<octomap::key_type>(base[0]),
                                                 static_cast<octomap::key_type>(base[1]),
                                                 static_cast<octomap::key_type>(base[2])));
    const std::uint64_t m1 = m0 + (std::uint64_t{1} << (3 * shift));
    const auto lo = std::lower_bound(codes.begin(), codes.end(), m0);
    const bool any_occ = lo != codes.end() && *lo < m1;
    if (any_occ) return size == 1 ? 1 : 3;
    if (!has_grid) return 0;
    long a[3], b[3];  // cube intersected with the grid, grid coordinates [a, b)
    const long kmn[3] = {kmin[0], kmin[1], kmin[2]};
    const long dims[3] = {nx, ny, nz};
    for (int i = 0; i < 3; ++i) {
      a[i] = std::max(base[i] - kmn[i], 0L);
      b[i] = std::min(base[i] + size - kmn[i], dims[i]);
      if (a[i] >= b[i]) return 0;
    }
    const std::int64_t f = static_cast<std::int64_t>(S[sidx(b[0], b[1], b[2])]) - S[sidx(a[0], b[1], b[2])] -
                           S[sidx(b[0], a[1], b[2])] - S[sidx(b[0], b[1], a[2])] + S[sidx(a[0], a[1], b[2])] +
                           S[sidx(a[0], b[1], a[2])] + S[sidx(b[0], a[1], a[2])] - S[sidx(a[0], a[1], a[2])];
    if (f == 0) return 0;
    const std::int64_t vol = static_cast<std::int64_t>(size) * size * size;
    if (f == vol) return 2;  // the whole cube lies in the grid and is free
    return 3;
  };
  std::string bytes;
  bytes.reserve(occupied.size() * 4 + 4096);
  // Depth-first, children in index order: each inner node writes its 8 children's kinds
  // (2 bits each, children 0-3 in the first byte), then the inner children's subtrees.
  std::function<void(int, const long*)> write = [&](int level, const long base[3]) {
    const long half = 1L << (depth - level - 1);
    long child_base[8][3];
    int kinds[8];
    unsigned char b0 = 0, b1 = 0;
    for (int i = 0; i < 8; ++i) {
      child_base[i][0] = base[0] + ((i & 1) ? half : 0);
      child_base[i][1] = base[1] + ((i & 2) ? half : 0);
      child_base[i][2] = base[2] + ((i & 4) ? half : 0);
      kinds[i] = kind(level + 1, child_base[i]);
      unsigned bits = 0;
      if (kinds[i] == 1) bits = 2;       // "01": bit 2i+1
      else if (kinds[i] == 2) bits = 1;  // "10": bit 2i
      else if (kinds[i] == 3) bits = 3;
      if (i < 4) b0 |= static_cast<unsigned char>(bits << (2 * i));
      else b1 |= static_cast<unsigned char>(bits << (2 * (i - 4)));
    }
    bytes.push_back(static_cast<char>(b0));
    bytes.push_back(static_cast<char>(b1));
    for (int i = 0; i < 8; ++i)
      if (kinds[i] == 3) write(level + 1, child_base[i]);
  };
  const long root[3] = {0, 0, 0};
  if (kind(0, root) == 0) return;  // nothing observed
  write(0, root);
  std::istringstream in(bytes);
  tree_->readBinaryData(in);
  if (!in) throw Error("occupancy map: internal error building the tree");
  // readBinaryData sets every inner node to its children's maximum, except the root.
  if (octomap::OcTreeNode* r = tree_->getRoot()) r->setLogOdds(r->getMaxChildLogOdds());
  for (const auto& [key, owner] : occupied) owners_[key] = owner;
}

OccupancyMap::OccupancyMap(double resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw Error("occupancy map: resolution_m must be > 0 (got " + std::to_string(resolution_m) +
                ")");
  }
  tree_ = std::make_shared<octomap::OcTree>(resolution_m);
}

namespace {

/// The owners voting for one end voxel. A voxel rarely holds points of more than a few owners:
/// up to 4 inline, the rest spill into a vector (no heap allocation per voxel in the common case).
struct OwnerVotes {
  std::pair<int, int> inline_counts[4];  // owner, count
  int n_inline = 0;
  std::vector<std::pair<int, int>> more;
  void add(int owner) {
    for (int i = 0; i < n_inline; ++i) {
      if (inline_counts[i].first == owner) {
        ++inline_counts[i].second;
        return;
      }
    }
    for (auto& c : more) {
      if (c.first == owner) {
        ++c.second;
        return;
      }
    }
    if (n_inline < 4) inline_counts[n_inline++] = {owner, 1};
    else more.emplace_back(owner, 1);
  }
  int best() const {
    int o = inline_counts[0].first, n = inline_counts[0].second;
    auto consider = [&](const std::pair<int, int>& c) {
      if (betterOwner(o, n, c.first, c.second) != o) {
        o = c.first;
        n = c.second;
      }
    };
    for (int i = 1; i < n_inline; ++i) consider(inline_counts[i]);
    for (const auto& c : more) consider(c);
    return o;
  }
};
using EndVoxels = std::unordered_map<octomap::OcTreeKey, OwnerVotes, octomap::OcTreeKey::KeyHash>;

/// The end voxels of the finite points within max_range_m of the sensor, with their owners'
/// votes (kOwnerUnassigned without labels).
EndVoxels endVoxels(const octomap::OcTree& tree, const std::vector<Vec3>& points_W, const std::vector<int>& labels,
                    const Vec3& sensor_origin_W, double max_range_m) {
  EndVoxels ends;
  ends.reserve(points_W.size() / 4 + 16);
  for (std::size_t i = 0; i < points_W.size(); ++i) {
    const Vec3& p = points_W[i];
    if (!p.allFinite()) continue;
    if ((p - sensor_origin_W).norm() > max_range_m) continue;
    octomap::OcTreeKey key;
    if (!tree.coordToKeyChecked(toOcto(p), key)) continue;
    ends[key].add(labels.empty() ? kOwnerUnassigned : labels[i]);
  }
  return ends;
}

/// Each end voxel with its owner (the most votes), in the iteration order of `ends`.
std::vector<std::pair<octomap::OcTreeKey, int>> ownersOf(const EndVoxels& ends) {
  std::vector<std::pair<octomap::OcTreeKey, int>> occupied;
  occupied.reserve(ends.size());
  for (const auto& e : ends) occupied.emplace_back(e.first, e.second.best());
  return occupied;
}

/// The box the rays carve: `ray_box_W`, or when empty the box of the sensor and the end voxels.
AlignedBox3 rayBox(const octomap::OcTree& tree, const AlignedBox3& ray_box_W, const EndVoxels& ends,
                   const Vec3& sensor_origin_W) {
  AlignedBox3 box = ray_box_W;
  if (box.empty()) {
    box.min = box.max = sensor_origin_W;
    for (const auto& e : ends) {
      const octomap::point3d c = tree.keyToCoord(e.first);
      const Vec3 v(c.x(), c.y(), c.z());
      box.min = box.min.cwiseMin(v);
      box.max = box.max.cwiseMax(v);
    }
  }
  return box;
}

/// Free space over the keys [kmin, kmax] of `box` (a dense bit grid, x fastest, that
/// deduplicates the keys): rays from the sensor to each end voxel's centre, clipped to the box;
/// the end voxels themselves are occupied, not free. `end_keys`: the keys of `ends` in key
/// order, so that the result does not depend on hashing.
std::vector<std::uint8_t> carveFreeSpace(const octomap::OcTree& tree, const EndVoxels& ends,
                                         const std::vector<octomap::OcTreeKey>& end_keys, const Vec3& sensor_origin_W,
                                         const AlignedBox3& box, const octomap::OcTreeKey& kmin,
                                         const octomap::OcTreeKey& kmax) {
  const std::size_t nx = kmax[0] - kmin[0] + 1, ny = kmax[1] - kmin[1] + 1, nz = kmax[2] - kmin[2] + 1;
  std::vector<std::uint8_t> free_grid(nx * ny * nz, 0);
  octomap::KeyRay ray;
  // Rays that end outside the box only pass through it: one per 2x2x2-voxel end cell
  // carves the same free space (neighbouring rays are < 1 voxel apart inside the box).
  std::unordered_set<std::uint64_t> coarse_seen;
  for (const auto& k : end_keys) {
    const octomap::point3d c = tree.keyToCoord(k);
    const Vec3 end(c.x(), c.y(), c.z());
    if (!box.contains(end)) {
      const std::uint64_t ck = (static_cast<std::uint64_t>(k[0] >> 1) << 32) |
                               (static_cast<std::uint64_t>(k[1] >> 1) << 16) | static_cast<std::uint64_t>(k[2] >> 1);
      if (!coarse_seen.insert(ck).second) continue;
    }
    Vec3 a, b;
    if (!clipSegment(sensor_origin_W, end, box, a, b)) continue;
    if (!tree.computeRayKeys(toOcto(a), toOcto(b), ray)) continue;
    for (const auto& rk : ray) {
      if (rk[0] < kmin[0] || rk[0] > kmax[0] || rk[1] < kmin[1] || rk[1] > kmax[1] ||
          rk[2] < kmin[2] || rk[2] > kmax[2]) {
        continue;
      }
      free_grid[(static_cast<std::size_t>(rk[2] - kmin[2]) * ny + (rk[1] - kmin[1])) * nx +
                (rk[0] - kmin[0])] = 1;
    }
  }
  for (const auto& e : ends) {  // end voxels are occupied, not free
    const auto& k = e.first;
    if (k[0] < kmin[0] || k[0] > kmax[0] || k[1] < kmin[1] || k[1] > kmax[1] || k[2] < kmin[2] ||
        k[2] > kmax[2]) {
      continue;
    }
    free_grid[(static_cast<std::size_t>(k[2] - kmin[2]) * ny + (k[1] - kmin[1])) * nx + (k[0] - kmin[0])] = 0;
  }
  return free_grid;
}

}  // namespace

void OccupancyMap::insertCloud(const std::vector<Vec3>& points_W, const std::vector<int>& labels,
                               const Vec3& sensor_origin_W, const OccupancyMapConfig& config) {
  if (!labels.empty() && labels.size() != points_W.size()) {
    throw Error("occupancy map: " + std::to_string(labels.size()) + " labels for " +
                std::to_string(points_W.size()) + " points (expected one label per point)");
  }
  if (std::abs(config.resolution_m - tree_->getResolution()) > 1e-12) {
    throw Error("occupancy map: config.resolution_m " + std::to_string(config.resolution_m) +
                " differs from the map's resolution " + std::to_string(tree_->getResolution()));
  }
  octomap::OcTree& tree = *tree_;
  const EndVoxels ends = endVoxels(tree, points_W, labels, sensor_origin_W, config.max_range_m);
  const AlignedBox3 box = rayBox(tree, config.ray_box_W, ends, sensor_origin_W);
  octomap::OcTreeKey kmin, kmax;
  const bool box_ok = tree.coordToKeyChecked(toOcto(box.min), kmin) &&
                      tree.coordToKeyChecked(toOcto(box.max), kmax);
  const std::size_t nx = box_ok ? kmax[0] - kmin[0] + 1 : 0;
  const std::size_t ny = box_ok ? kmax[1] - kmin[1] + 1 : 0;
  const std::size_t nz = box_ok ? kmax[2] - kmin[2] + 1 : 0;
  const std::size_t cells = nx * ny * nz;
  if (box_ok && cells > 0 && cells <= 400u * 1000u * 1000u) {
    // Iterate the end voxels in key order so the result does not depend on hashing.
    std::vector<octomap::OcTreeKey> end_keys;
    end_keys.reserve(ends.size());
    for (const auto& e : ends) end_keys.push_back(e.first);
    std::sort(end_keys.begin(), end_keys.end(), KeyLess());
    const std::vector<std::uint8_t> free_grid = carveFreeSpace(tree, ends, end_keys, sensor_origin_W, box, kmin, kmax);
    if (tree.size() == 0 && cells <= kMaxDirectBuildCells) {
      // Empty map: write the whole tree at once as an OctoMap binary stream (free space pruned
      // to the coarsest uniform cubes) instead of descending the tree once per voxel.
      buildDirect(ownersOf(ends), free_grid, kmin, kmax);
      return;
    }
    octomap::OcTreeKey k;
    for (std::size_t z = 0; z < nz; ++z) {
      for (std::size_t y = 0; y < ny; ++y) {
        for (std::size_t x = 0; x < nx; ++x) {
          if (!free_grid[(z * ny + y) * nx + x]) continue;
          k[0] = static_cast<octomap::key_type>(kmin[0] + x);
          k[1] = static_cast<octomap::key_type>(kmin[1] + y);
          k[2] = static_cast<octomap::key_type>(kmin[2] + z);
          tree.updateNode(k, false, true);
        }
      }
    }
  } else if (tree.size() == 0) {
    buildDirect(ownersOf(ends), {}, octomap::OcTreeKey(1, 1, 1), octomap::OcTreeKey(0, 0, 0));
    return;
  }
  std::vector<std::pair<octomap::OcTreeKey, int>> occupied = ownersOf(ends);
  std::sort(occupied.begin(), occupied.end(),
            [](const auto& a, const auto& b) { return KeyLess()(a.first, b.first); });
  for (const auto& [key, owner] : occupied) {
    tree.updateNode(key, true, true);
    const octomap::OcTreeNode* n = tree.search(key);
    if (n && tree.isNodeOccupied(n)) {
      owners_[key] = owner;
    } else {
      owners_.erase(key);
    }
  }
  tree.updateInnerOccupancy();
}

std::size_t OccupancyMap::fillObjectVolume(const UprightVolume& v, int owner) {
  return fillObjectVolumes({{v, owner}});
}

std::size_t OccupancyMap::fillObjectVolumes(const std::vector<std::pair<UprightVolume, int>>& volumes) {
  octomap::OcTree& tree = *tree_;
  std::size_t marked = 0;
  for (const auto& [v, owner] : volumes) {
  const double res = tree.getResolution();
  const double r_xy = v.cylinder ? v.radius_m
                                 : 0.5 * std::hypot(v.size_x_m, v.size_y_m);
  const Vec3 c = v.X_WO.translation();
  const Pose X_OW = v.X_WO.inverse();
  const double h = 0.5 * v.height_m;
  for (double z = c.z() - h + 0.5 * res; z < c.z() + h; z += res) {
    for (double y = c.y() - r_xy; y <= c.y() + r_xy; y += res) {
      for (double x = c.x() - r_xy; x <= c.x() + r_xy; x += res) {
        const Vec3 p_O = X_OW * Vec3(x, y, z);
        const bool inside =
            v.cylinder ? std::hypot(p_O.x(), p_O.y()) <= v.radius_m
                       : std::abs(p_O.x()) <= 0.5 * v.size_x_m && std::abs(p_O.y()) <= 0.5 * v.size_y_m;
        if (!inside) continue;
        octomap::OcTreeKey key;
        if (!tree.coordToKeyChecked(toOcto(Vec3(x, y, z)), key)) continue;
        if (tree.search(key) != nullptr) continue;  // observed: free stays free, hits keep owner
        tree.updateNode(key, true, true);
        owners_[key] = owner;
        ++marked;
      }
    }
  }
  }
  tree.updateInnerOccupancy();  // once for all volumes (lazy updates above)
  return marked;
}

Occupancy OccupancyMap::state(const Vec3& p_W) const {
  octomap::OcTreeKey key;
  if (!p_W.allFinite() || !tree_->coordToKeyChecked(toOcto(p_W), key)) return Occupancy::Unknown;
  const octomap::OcTreeNode* n = tree_->search(key);
  if (!n) return Occupancy::Unknown;
  return tree_->isNodeOccupied(n) ? Occupancy::Occupied : Occupancy::Free;
}

int OccupancyMap::owner(const Vec3& p_W) const {
  octomap::OcTreeKey key;
  if (!p_W.allFinite() || !tree_->coordToKeyChecked(toOcto(p_W), key)) return -1;
  const octomap::OcTreeNode* n = tree_->search(key);
  if (!n || !tree_->isNodeOccupied(n)) return -1;
  const auto it = owners_.find(key);
  return it == owners_.end() ? kOwnerUnassigned : it->second;
}

double OccupancyMap::unknownFraction(const AlignedBox3& box_W) const {
  if (box_W.empty()) return 0.0;
  octomap::OcTreeKey kmin, kmax;
  if (!tree_->coordToKeyChecked(toOcto(box_W.min), kmin) ||
      !tree_->coordToKeyChecked(toOcto(box_W.max), kmax)) {
    return 1.0;
  }
  std::size_t total = 0, unknown = 0;
  octomap::OcTreeKey k;
  for (unsigned z = kmin[2]; z <= kmax[2]; ++z) {
    for (unsigned y = kmin[1]; y <= kmax[1]; ++y) {
      for (unsigned x = kmin[0]; x <= kmax[0]; ++x) {
        k[0] = static_cast<octomap::key_type>(x);
        k[1] = static_cast<octomap::key_type>(y);
        k[2] = static_cast<octomap::key_type>(z);
        ++total;
        if (tree_->search(k) == nullptr) ++unknown;
      }
    }
  }
  return total ? static_cast<double>(unknown) / static_cast<double>(total) : 0.0;
}

std::size_t OccupancyMap::countOwned(int owner) const {
  std::size_t n = 0;
  for (const auto& e : owners_) n += e.second == owner ? 1 : 0;
  return n;
}

std::shared_ptr<octomap::OcTree> OccupancyMap::staticTree(const std::set<int>& removed_object_ids,
                                                          bool unknown_as_occupied,
                                                          const AlignedBox3& bbox_W) const {
  auto out = std::make_shared<octomap::OcTree>(*tree_);
  const float free_logodds = out->getClampingThresMinLog();
  const float occ_logodds = out->getClampingThresMaxLog();
  std::set<int> removed_owners;
  for (int id : removed_object_ids) removed_owners.insert(ownerOfObject(id));
  for (const auto& [key, owner] : owners_) {
    if (removed_owners.count(owner)) out->setNodeValue(key, free_logodds, true);
  }
  if (unknown_as_occupied && !bbox_W.empty()) {
    octomap::OcTreeKey kmin, kmax;
    if (out->coordToKeyChecked(toOcto(bbox_W.min), kmin) &&
        out->coordToKeyChecked(toOcto(bbox_W.max), kmax)) {
      octomap::OcTreeKey k;
      for (unsigned z = kmin[2]; z <= kmax[2]; ++z) {
        for (unsigned y = kmin[1]; y <= kmax[1]; ++y) {
          for (unsigned x = kmin[0]; x <= kmax[0]; ++x) {
            k[0] = static_cast<octomap::key_type>(x);
            k[1] = static_cast<octomap::key_type>(y);
            k[2] = static_cast<octomap::key_type>(z);
            if (tree_->search(k) == nullptr) out->setNodeValue(k, occ_logodds, true);
          }
        }
      }
    }
  }
  out->updateInnerOccupancy();
  out->prune();
  return out;
}

std::filesystem::path OccupancyMap::ownersPath(const std::filesystem::path& path) {
  return std::filesystem::path(path.string() + ".owners");
}

void OccupancyMap::save(const std::filesystem::path& path) const {
  // The standard .bt layout (the header AbstractOccupancyOcTree::writeBinary writes, then the
  // node bits), assembled here because OctoMap's writer prints progress to stderr.
  std::ostringstream bt;
  bt << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n";
  bt << "id " << tree_->getTreeType() << "\n";
  bt << "size " << tree_->size() << "\n";
  bt << "res " << tree_->getResolution() << "\n";
  bt << "data\n";
  // The node bits as writeBinaryData writes them, without its progress line (printed with
  // fprintf, which no stream redirection mutes, where the library's own copy of it is used).
  if (tree_->getRoot()) tree_->writeBinaryNode(bt, tree_->getRoot());
  if (!bt) throw Error("cannot serialise the OctoMap for " + path.string());
  writeFileAtomic(path, bt.str());
  std::string text;
  text.reserve(owners_.size() * 32 + 64);
  char line[128];
  std::snprintf(line, sizeof line, "octoclear.owners/1\nresolution %.9g\nvoxels %zu\n",
                tree_->getResolution(), owners_.size());
  text += line;
  // One line per voxel, "%.5f %.5f %.5f %d" (std::to_chars gives printf's digits, faster).
  for (const auto& [key, owner] : owners_) {
    const octomap::point3d c = tree_->keyToCoord(key);
    char* p = line;
    char* const end = line + sizeof line;
    for (const float v : {c.x(), c.y(), c.z()}) {
      p = std::to_chars(p, end, static_cast<double>(v), std::chars_format::fixed, 5).ptr;
      *p++ = ' ';
    }
    p = std::to_chars(p, end, owner).ptr;
    *p++ = '\n';
    text.append(line, p);
  }
  writeFileAtomic(ownersPath(path), text);
}

OccupancyMap OccupancyMap::load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open the OctoMap file");
  auto tree = std::make_shared<octomap::OcTree>(0.01);
  bool ok = false;
  {
    MuteStdout mute;
    ok = tree->readBinary(in);
  }
  if (!ok) {
    throw Error(path.string() + ": not a readable OctoMap binary tree (.bt) file");
  }
  OccupancyMap map(tree->getResolution());
  map.tree_ = tree;
  const std::filesystem::path side = ownersPath(path);
  if (std::filesystem::exists(side)) {
    std::istringstream s(readFile(side));
    std::string magic, word;
    double res = 0.0;
    std::size_t n = 0;
    std::getline(s, magic);
    if (magic != "octoclear.owners/1") {
      throw Error(side.string() + ": line 1: expected 'octoclear.owners/1', got '" + magic + "'");
    }
    if (!(s >> word >> res) || word != "resolution" || std::abs(res - tree->getResolution()) > 1e-9) {
      throw Error(side.string() + ": line 2: expected 'resolution " +
                  std::to_string(tree->getResolution()) + "' matching the .bt file");
    }
    if (!(s >> word >> n) || word != "voxels") {
      throw Error(side.string() + ": line 3: expected 'voxels <count>'");
    }
    for (std::size_t i = 0; i < n; ++i) {
      double x, y, z;
      int owner;
      if (!(s >> x >> y >> z >> owner)) {
        throw Error(side.string() + ": line " + std::to_string(4 + i) +
                    ": expected '<x> <y> <z> <label>' (" + std::to_string(n) + " voxels declared)");
      }
      octomap::OcTreeKey key;
      if (!tree->coordToKeyChecked(toOcto(Vec3(x, y, z)), key)) {
        throw Error(side.string() + ": line " + std::to_string(4 + i) + ": voxel outside the map");
      }
      map.owners_[key] = owner;
    }
  } else {
    for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
      if (!tree->isNodeOccupied(*it)) continue;
      // Expand pruned leaves into full-resolution keys.
      const double size = it.getSize();
      const double res = tree->getResolution();
      const octomap::point3d c = it.getCoordinate();
      const int n = static_cast<int>(std::lround(size / res));
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) {
            const Vec3 p(c.x() - 0.5 * size + (i + 0.5) * res, c.y() - 0.5 * size + (j + 0.5) * res,
                         c.z() - 0.5 * size + (k + 0.5) * res);
            octomap::OcTreeKey key;
            if (tree->coordToKeyChecked(toOcto(p), key)) map.owners_[key] = kOwnerUnassigned;
          }
    }
  }
  return map;
}

}  // namespace octoclear::world_model
