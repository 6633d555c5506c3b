#pragma once
/// The occupancy map of a scene: an octomap::OcTree in the world frame W (z up, table top at
/// z = 0), built by inserting a point cloud with its sensor origin (rays mark free space, the
/// end points occupied, everything never crossed by a ray stays unknown), in which every
/// occupied voxel knows its owner: an object id, the table, or nobody (unassigned: floor, walls,
/// clutter). The planner removes a moved object's voxels with staticTree() and keeps knowing
/// what was never seen.
///
/// Files: `map.bt` is a standard OctoMap binary tree (octovis, `octomap::OcTree::readBinary`);
/// the owners sidecar `map.bt.owners` beside it is a text file:
///   line 1: `octoclear.owners/1`
///   line 2: `resolution <metres>`
///   line 3: `voxels <N>`
///   then N lines `<x> <y> <z> <label>`: the centre of one occupied leaf voxel in W (metres,
///   printed with 5 decimals, sorted by OcTreeKey) and its owner in the ground-truth label
///   scheme: 0 unassigned, 1 table, 2 + k object k.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include <octomap/OcTree.h>

#include "octoclear/world_model/geometry.h"

namespace octoclear::world_model {

/// An axis-aligned box in W, metres.
struct AlignedBox3 {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  bool empty() const { return (max.array() <= min.array()).any(); }
};

/// What a voxel of the map is.
enum class Occupancy { Free, Occupied, Unknown };

/// Owner labels of occupied voxels (the ground-truth label scheme of the clouds).
inline constexpr int kOwnerUnassigned = 0;
inline constexpr int kOwnerTable = 1;
/// Owner label of object `id`.
inline constexpr int ownerOfObject(int id) { return 2 + id; }

/// How a cloud is inserted.
struct OccupancyMapConfig {
  double resolution_m = 0.01;  ///< leaf voxel edge, metres (> 0)
  double max_range_m = 4.0;    ///< points farther than this from the sensor are ignored
  /// Free space is traced only inside this box (W); end points outside it are still inserted
  /// as occupied. Empty box: trace whole rays (slow for long rays at 1 cm).
  AlignedBox3 ray_box_W;
};

/// An upright shape volume (cylinder or box) used to mark the unseen interior of an object as
/// occupied by that object (see OccupancyMap::fillObjectVolume).
struct UprightVolume {
  bool cylinder = true;
  Pose X_WO = Pose::Identity();  ///< centre of the shape, z axis up
  double radius_m = 0.0;         ///< cylinder
  double size_x_m = 0.0, size_y_m = 0.0;  ///< box, in the object's frame
  double height_m = 0.0;
};

class OccupancyMap {
 public:
  /// An empty map (every voxel unknown). Throws octoclear::Error when resolution_m <= 0.
  explicit OccupancyMap(double resolution_m = 0.01);

  /// Inserts points (W, metres) seen from `sensor_origin_W`, with one owner label each
  /// (`labels` empty: all unassigned; else the same size as `points_W`). Rays from the sensor
  /// to each end voxel become free (inside config.ray_box_W), end voxels occupied. A voxel hit
  /// by points of several owners takes the most frequent owner (objects win ties over the
  /// table, the table over unassigned). Non-finite points are skipped. Throws Error on size
  /// mismatch or a bad resolution.
  void insertCloud(const std::vector<Vec3>& points_W, const std::vector<int>& labels,
                   const Vec3& sensor_origin_W, const OccupancyMapConfig& config);

  /// Marks the voxels inside `volume` that are still unknown as occupied by `owner` (an
  /// object's hidden back half and inside); observed free voxels stay free (the fit is wrong
  /// there). Returns the number of voxels marked.
  std::size_t fillObjectVolume(const UprightVolume& volume, int owner);

  /// Occupancy of the leaf voxel containing `p_W`.
  Occupancy state(const Vec3& p_W) const;
  /// Owner label of the occupied voxel containing `p_W`; -1 when that voxel is not occupied.
  int owner(const Vec3& p_W) const;
  /// Fraction (0..1) of the leaf voxels whose centres lie inside `box_W` that are unknown.
  /// Returns 0 for an empty box.
  double unknownFraction(const AlignedBox3& box_W) const;
  /// Number of occupied leaf voxels owned by `owner`.
  std::size_t countOwned(int owner) const;

  /// The static part of the map for collision checking (e.g. wrapped by fcl::OcTree): a new
  /// tree of the same resolution holding
  ///   - every occupied voxel whose owner is not an object in `removed_object_ids` (the table,
  ///     unassigned voxels and the objects not removed), as occupied (log-odds of a hit),
  ///   - every observed free voxel as free,
  ///   - the voxels of removed objects as FREE (the object has been taken away, and its
  ///     interior was filled by fillObjectVolume, so its whole fitted volume is freed),
  ///   - the unknown space (including the shadow behind a removed object, which nobody has
  ///     seen yet) left unknown, or, when `unknown_as_occupied`, every unknown leaf voxel whose
  ///     centre lies inside `bbox_W` set occupied (owner: none) so a conservative planner
  ///     collides with it. fcl::OcTree treats only occupied nodes as obstacles.
  /// The returned tree is independent of this map (a deep copy). Never throws for valid ids;
  /// unknown ids are ignored.
  std::shared_ptr<octomap::OcTree> staticTree(const std::set<int>& removed_object_ids,
                                              bool unknown_as_occupied,
                                              const AlignedBox3& bbox_W) const;

  /// The underlying tree (read-only).
  const octomap::OcTree& tree() const { return *tree_; }
  double resolution() const { return tree_->getResolution(); }

  /// Writes `path` (standard OctoMap binary, max-likelihood occupied/free) and the owners
  /// sidecar `path + ".owners"`, both atomically. Throws Error.
  void save(const std::filesystem::path& path) const;
  /// Reads a map written by save(): the .bt and, when present, its sidecar (absent: every
  /// occupied voxel unassigned). Throws Error naming the file on unreadable or corrupt input.
  static OccupancyMap load(const std::filesystem::path& path);
  /// The sidecar path of a map file: `path` + ".owners".
  static std::filesystem::path ownersPath(const std::filesystem::path& path);

 private:
  struct KeyLess {
    bool operator()(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) const {
      if (a[0] != b[0]) return a[0] < b[0];
      if (a[1] != b[1]) return a[1] < b[1];
      return a[2] < b[2];
    }
  };
  std::shared_ptr<octomap::OcTree> tree_;
  std::map<octomap::OcTreeKey, int, KeyLess> owners_;  ///< occupied leaf voxels -> owner
};

}  // namespace octoclear::world_model
