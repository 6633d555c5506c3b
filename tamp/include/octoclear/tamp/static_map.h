#pragma once
/// The static part of a perceived scene's occupancy map as a motion-level obstacle: every
/// occupied voxel not owned by a movable object (table, walls, unsegmented clutter), and, under
/// the default policy, the unknown space inside a box around the table. Unknown voxels hidden
/// behind a movable object k (on the ray from the voxel to the sensor, the first occupied voxel
/// is owned by k) form k's *shadow*: an obstacle while k stands where it was perceived; once the
/// plan moves k, the space it hid is assumed free (the robot looks there on the way), and every
/// such assumption is recorded in the plan ("space hidden by OBJECTk assumed free after it was
/// moved: N voxels").
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/occupancy_map.h"
#include "octoclear/world_model/scene.h"

namespace octomap {
class OcTree;
}

namespace octoclear::tamp {

/// What unknown (never observed) space is for the motion level.
enum class UnknownSpacePolicy {
  Obstacle,  ///< unknown voxels inside the box are obstacles (default for perceived scenes)
  Free,      ///< unknown voxels are free (optimistic; the plan says so in its assumptions)
};

/// "obstacle" or "free".
const char* toString(UnknownSpacePolicy p);
/// Parses "obstacle" / "free". Throws octoclear::Error naming the value otherwise.
UnknownSpacePolicy parseUnknownSpacePolicy(const std::string& text);

/// Settings of the static map.
struct StaticMapConfig {
  UnknownSpacePolicy unknown_space = UnknownSpacePolicy::Obstacle;
  /// Unknown voxels are considered only inside this box (W, metres; every voxel between the
  /// voxels holding its two corners, as OccupancyMap::staticTree). Empty box: the table's
  /// extent in x and y (support polygon, else length x width centred on W's origin) from
  /// z = 0.01 m (the first voxel layer above the table top) to the tallest object's top +
  /// 0.10 m (0.4 m without objects): the region where perception traces free space
  /// (docs/perception.md); above it the sensor's rays cross the space but are not traced.
  world_model::AlignedBox3 unknown_box_W;
  /// false (default): voxels owned by the table are dropped, since the motion level holds the
  /// table as its slab (the map's table voxels carry the sensor's noise above the top).
  bool keep_table_voxels = false;
  /// Shadow voxels of object k closer than this to k's fitted shape (metres) are taken as k's
  /// unseen back and left free from the start, so that k can be grasped; the plan records it
  /// ("space hidden by OBJECTk within 0.03 m of it assumed free: N voxels"). 0: off.
  double own_shadow_margin_m = 0.03;
};

/// The static map of one perceived scene, with the shadows of its movable objects.
class StaticMap {
 public:
  /// Computes the shadows of `scene`'s objects (owner label 2 + id) in `map` seen from
  /// `sensor_origin_W` (W, metres). Keeps a copy of the map. Never throws for a valid map.
  StaticMap(std::shared_ptr<const world_model::OccupancyMap> map, const world_model::Scene& scene,
            const Vec3& sensor_origin_W, const StaticMapConfig& config = {});

  /// The obstacle tree when the objects in `moved_ids` have left their perceived place:
  /// every scene object's own voxels are free (the motion level holds them as primitives),
  /// unknown space in the box is occupied under Obstacle, except the shadows of moved objects.
  std::shared_ptr<const octomap::OcTree> tree(const std::set<int>& moved_ids) const;

  /// Number of unknown voxels in object `id`'s shadow (0 for an unknown id, and under Free).
  std::size_t shadowSize(int id) const;
  /// The assumptions a plan that moved `moved_ids` rests on, in a fixed order: one for the Free
  /// policy, one per object with a near shadow (see own_shadow_margin_m), one per moved object
  /// with a non-empty shadow.
  std::vector<std::string> assumptions(const std::set<int>& moved_ids) const;

  const StaticMapConfig& config() const { return config_; }
  const world_model::AlignedBox3& unknownBox() const { return box_W_; }
  /// Number of unknown voxels inside the box (the obstacles the Obstacle policy adds).
  std::size_t unknownVoxels() const { return unknown_voxels_; }

 private:
  std::shared_ptr<const world_model::OccupancyMap> map_;
  StaticMapConfig config_;
  world_model::AlignedBox3 box_W_;
  std::set<int> object_ids_;
  std::map<int, std::vector<Vec3>> shadows_;  ///< object id -> unknown voxel centres (W)
  std::size_t unknown_voxels_ = 0;
  std::vector<Vec3> table_voxels_;
  std::map<int, std::vector<Vec3>> near_shadows_;  ///< within own_shadow_margin_m of the object  ///< centres of table-owned voxels, freed in tree()
  std::shared_ptr<const octomap::OcTree> base_tree_;  ///< nothing moved
};

}  // namespace octoclear::tamp
