#pragma once
/// The static part of a perceived scene's occupancy map as a motion-level obstacle: every
/// occupied voxel not owned by a movable object (table, walls, unsegmented clutter), and, under
/// the default policy, the unknown space inside a box around the table. Unknown voxels hidden
/// behind a movable object k (on the ray from the voxel to the sensor, the first occupied voxel
/// is owned by k) form k's *shadow*: an obstacle while k stands where it was perceived; once the
/// plan moves k, the space it hid is assumed free (the robot looks there on the way), and every
/// such assumption is recorded in the plan ("space hidden by OBJECTk assumed free after it was
/// moved: N voxels").
///
/// Every unknown voxel in the box is classified by its line of sight to the sensor:
///   - shadow of object k: the first occupied voxel on it is k's (obstacle until k is moved);
///   - occluded by static: the first occupied voxel is the table's or unassigned (obstacle);
///   - seen free: nothing occupied in front, and within `seen_free_max_gap_m` of it towards the
///     sensor the first observed voxel is free: it lies between neighbouring traced rays (free);
///   - unobstructed: nothing occupied in front and no observed voxel near it: a pixel without a
///     return (NaN, cropped, out of range), or, with the scene's camera model, outside the
///     camera's view (counted apart). Free by default (`unobstructed_free`), recorded as an
///     assumption; an obstacle with unobstructed_free = false.
#include <array>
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
  double own_shadow_margin_m = 0.08;
  /// Unknown voxels with nothing occupied between them and the sensor whose first observed
  /// voxel towards the sensor, within this distance (metres), is free are "seen free": they lie
  /// between neighbouring rays. 0: off.
  double seen_free_max_gap_m = 0.05;
  /// Under Obstacle: unknown voxels with nothing occupied between them and the sensor (no
  /// return on that line of sight, or outside the camera's view) are free (true, default; the
  /// plan records how many) or obstacles (false: every unknown voxel not seen free blocks).
  bool unobstructed_free = true;
  /// Objects whose whole shadow is assumed free from the start, recorded in the assumptions:
  /// `run` puts the target here, which stays until it is grasped, so that moving it could
  /// never reveal what it hides and every path through its shadow would be impossible.
  std::set<int> shadow_free_ids;
};

/// How the unknown voxels inside the box were classified (see StaticMap). Counts of voxels.
struct StaticMapCounts {
  std::size_t box_voxels = 0;       ///< voxels in the box
  std::size_t unknown = 0;          ///< of them unknown in the map
  std::size_t shadow = 0;           ///< in some object's shadow (sum over the objects)
  std::size_t near_shadow = 0;      ///< of the shadows, within own_shadow_margin_m of their object
  std::size_t occluded_static = 0;  ///< behind a table or unassigned voxel
  std::size_t seen_free = 0;        ///< between traced rays: taken as observed free
  std::size_t unobstructed = 0;     ///< nothing in front, no ray near, inside the camera's view
                                    ///< (or no camera model)
  std::size_t out_of_view = 0;      ///< nothing in front, outside the camera's view or range
  /// Unknown voxels that are obstacles before any object is moved.
  std::size_t obstacles = 0;
  /// Unknown voxels assumed free before any object is moved (near shadows, unobstructed and
  /// out of view under unobstructed_free; every unknown voxel under Free).
  std::size_t assumed_free = 0;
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

  /// The obstacle tree with no object's shadow in it (tree() with every object moved): for a
  /// motion level that holds each shadow with its object (shadowTree).
  std::shared_ptr<const octomap::OcTree> treeWithoutShadows() const;
  /// Object `id`'s shadow beyond own_shadow_margin_m as a tree of occupied voxels (W): an
  /// obstacle that belongs to the object until it is moved. Null when empty or under Free.
  std::shared_ptr<const octomap::OcTree> shadowTree(int id) const;
  /// Number of unknown voxels in object `id`'s shadow (0 for an unknown id, and under Free).
  std::size_t shadowSize(int id) const;
  /// The assumptions a plan that moved `moved_ids` rests on, in a fixed order: one for the Free
  /// policy, one per object with a near shadow (see own_shadow_margin_m), one per moved object
  /// with a non-empty shadow.
  std::vector<std::string> assumptions(const std::set<int>& moved_ids) const;

  /// The object whose shadow holds the voxel containing p_W (W, metres), or -1.
  int shadowOwnerAt(const Vec3& p_W) const;

  const StaticMapConfig& config() const { return config_; }
  const world_model::AlignedBox3& unknownBox() const { return box_W_; }
  /// Number of unknown voxels inside the box.
  std::size_t unknownVoxels() const { return counts_.unknown; }
  /// The classification of the unknown voxels in the box (all zero but box_voxels, unknown
  /// and assumed_free under Free, where nothing is classified).
  const StaticMapCounts& counts() const { return counts_; }
  /// Centres (W, metres) of the unknown voxels that are obstacles when `moved_ids` have been
  /// moved: shadows of unmoved objects (beyond the near margin), static occlusions and, with
  /// unobstructed_free = false, the unobstructed ones. Sorted by key; empty under Free.
  std::vector<Vec3> unknownObstacleVoxels(const std::set<int>& moved_ids = {}) const;
  /// Centres (W, metres) of the occupied voxels the map keeps as static obstacles (not owned
  /// by a scene object; table voxels only with keep_table_voxels), inside the box grown by
  /// `margin_m` in x and y and from the table top down by 0 up to the box top.
  std::vector<Vec3> staticOccupiedVoxels(double margin_m = 0.0) const;

 private:
  std::shared_ptr<const world_model::OccupancyMap> map_;
  StaticMapConfig config_;
  world_model::AlignedBox3 box_W_;
  std::set<int> object_ids_;
  std::map<int, std::vector<Vec3>> shadows_;  ///< object id -> unknown voxel centres (W)
  StaticMapCounts counts_;
  std::vector<Vec3> table_voxels_;  ///< centres of table-owned voxels, freed in tree()
  std::map<int, std::vector<Vec3>> near_shadows_;  ///< within own_shadow_margin_m of the object
  std::map<std::array<unsigned, 3>, int> shadow_owner_;  ///< shadow voxel key -> object id
  std::map<int, std::vector<Vec3>> far_shadows_;   ///< the rest: obstacles until moved
  std::map<int, std::size_t> freed_shadows_;       ///< config.shadow_free_ids: voxels assumed free
  std::vector<Vec3> occluded_static_;  ///< unknown voxels behind static voxels
  std::vector<Vec3> unobstructed_;     ///< unknown, nothing in front (in view or not)
  std::vector<Vec3> seen_free_;        ///< unknown between traced rays
  std::shared_ptr<const octomap::OcTree> no_shadows_tree_;  ///< tree() with every shadowed object moved, built once
};

}  // namespace octoclear::tamp
