#pragma once
/// Perception: from a tabletop point cloud to the Scene model (table, objects with fitted
/// upright cylinders or boxes, the world frame W, the sensor pose), per-point labels in the
/// ground-truth scheme (0 none, 1 table, 2 + k object k) and an OccupancyMap whose voxels know
/// their owners.
///
/// Pipeline: invalid points and range crop -> normals -> candidate planes (RANSAC on a
/// subsample) -> the supporting table (the plane with objects standing on it, not the largest)
/// -> support region (convex hull, minimum-area rectangle -> W) -> points above the support
/// region -> smooth patches (distance + normal angle on the image grid when the cloud is
/// organized, on a k-nearest-neighbour graph otherwise) merged across convex junctions
/// (convexity between patch centroids and normals, as in LCCP) -> one upright shape per segment.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/world_model/occupancy_map.h"
#include "octoclear/world_model/point_cloud.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::perception {

/// Every tunable of perceive(), typed, with units in the names. Defaults are tuned for
/// Kinect-class RGB-D clouds of a tabletop at 0.5 to 2.5 m.
struct PerceptionConfig {
  // Input.
  double min_range_m = 0.2;   ///< points nearer the sensor than this are dropped
  double max_range_m = 4.0;   ///< points farther than this are dropped
  /// Sensor origin in the cloud's frame S; unset: the cloud's VIEWPOINT translation.
  std::optional<Vec3> sensor_origin_S;
  std::size_t max_points = 2000000;  ///< larger clouds are refused (Error)

  // Table plane.
  double plane_sample_leaf_m = 0.02;      ///< voxel size of the subsample RANSAC runs on
  double plane_distance_m = 0.015;        ///< RANSAC inlier distance
  int plane_max_candidates = 6;           ///< planes extracted one after another
  /// Walls: a candidate plane within wall_max_tilt_deg of vertical, facing the table across
  /// one of its edges (not the sensor's side) within the same angle, its points at most
  /// wall_max_offset_m outside that edge (and at most 5 cm inside it), along at least
  /// wall_min_coverage of the edge's length, rising at least wall_min_height_m above the
  /// table top. wall_min_coverage = 0 turns it off.
  double wall_max_tilt_deg = 10.0;
  double wall_max_offset_m = 0.30;
  double wall_min_coverage = 0.5;
  double wall_min_height_m = 0.15;
  double plane_min_fraction = 0.03;       ///< of the subsample, for a plane to count
  int ransac_iterations = 300;            ///< per plane
  unsigned ransac_seed = 1;               ///< RANSAC is seeded: same cloud, same result
  /// Optional "up" direction in S to prefer (e.g. 0,0,1 for a z-up cloud); unset: none.
  std::optional<Vec3> up_hint_S;
  double up_hint_max_angle_deg = 35.0;    ///< planes farther from up_hint_S are rejected
  double table_inlier_m = 0.012;          ///< full-resolution table inlier band (|distance|)
  double table_default_height_m = 0.74;   ///< when no floor is seen below the table
  double floor_min_drop_m = 0.3;          ///< a parallel plane this far below is a floor
  double floor_max_drop_m = 1.3;

  // Objects.
  double object_min_height_m = 0.010;     ///< points lower than this above the table are table
  double object_max_height_m = 0.60;      ///< points higher are ignored (people, shelves)
  double hull_margin_m = 0.04;            ///< object points may lie this far outside the table's hull (objects hiding the table's edge)
  double neighbour_distance_m = 0.008;    ///< base 3D distance for neighbours to connect
  double neighbour_distance_per_m2 = 0.006; ///< + this * range^2 (noise grows with range)
  double smooth_angle_deg = 8.0;          ///< neighbours connect when normals differ less
  double convex_tolerance_deg = 12.0;     ///< patches merge when convex or this near parallel
  /// Convex only when each side lies behind the other's tangent plane and near-parallel sides
  /// do not bend concavely (touching objects, occluding edges); false: the summed LCCP test.
  bool strict_convexity = true;
  int min_patch_points = 30;              ///< smaller patches join their best neighbour
  double max_curvature = 0.04;            ///< points more curved (PCA, 0..1/3) are creases
  int junction_depth = 4;                 ///< graph steps around a junction judged for convexity
  int min_junction_edges = 3;             ///< patches closer than this count are not adjacent
  int attach_max_points = 400;            ///< segments this small join the larger one they touch
  double attach_distance_m = 0.02;        ///< "touch": points within this distance
  double attach_min_lift_m = 0.015;       ///< segments whose lowest point is this far above the table float...
  int attach_lifted_max_points = 0;       ///< ... and join what they touch up to this size (0: off; 3000 joins a mug handle, but merges mOSD parts)
  /// Object parts (a cap, a handle, a sliver beside a body): a segment of at most this many
  /// points that is too small or too thin to be a graspable object by itself (see the two
  /// limits below) joins a segment at least twice its size that it touches (within
  /// part_touch_distance_m) when it lies within that segment's footprint grown by
  /// part_footprint_margin_m. 0: off.
  int part_max_points = 3000;
  double part_max_width_m = 0.025;        ///< "thin": its second-largest extent (3D) is below this
  double part_max_extent_m = 0.06;        ///< "small": its largest extent (4 sigma, 3D) is below this (a 4-5 cm cap)
  double part_touch_distance_m = 0.03;    ///< "touch" for parts (bridges stereo gaps at a handle)
  double part_footprint_margin_m = 0.04;  ///< beside the footprint: within this of its radius
  /// A lifted segment that is neither small nor thin joins as a handle only when its bottom
  /// is lifted by more than attach_min_lift_m + 2 sigma of the Kinect noise at its range and
  /// the sensor's view below it is not blocked by the body (it stands behind it) or by a third
  /// segment (it rests on one). false: the lift and side tests alone.
  bool handle_lift_evidence = true;
  /// The inside of an open container (a cup's inner wall seen over its rim): a segment that
  /// floats (attach_min_lift_m), whose top is at most inside_wall_top_tolerance_m above the
  /// top of a segment standing on the table that it touches, and whose points lie on one
  /// vertical cylinder wall with that segment's (a circle fitted to both footprints, RMS
  /// distance at most this, radius at most max_cylinder_radius_m) joins it, whatever its size.
  /// 0: off.
  double inside_wall_max_residual_m = 0.004;
  double inside_wall_top_tolerance_m = 0.01;
  /// Bowls: when no one wall fits both footprints, the inside still joins when the rims (the
  /// points within rim_band_m of each segment's top; their tops within
  /// inside_wall_top_tolerance_m) lie on one circle (RMS at most rim_max_residual_m), 90 % of the
  /// inside lies within it (+ 1 cm), and the normals face as above. 0: off.
  double rim_max_residual_m = 0.005;
  double rim_band_m = 0.01;
  /// Stacks: an object whose lowest points (5th percentile) lie at least stack_min_lift_m above
  /// the table rests on another object when that bottom is within stack_top_tolerance_m of the
  /// other's top (below it, or up to twice that above it), most of its points (60 %) lie over
  /// the other's fitted footprint (grown by 2 cm), and its lowest points touch the other's
  /// points (within stack_contact_m). It then gets that object as its support and its shape
  /// starts at the support's top. 0: off (every object stands on the table).
  double stack_min_lift_m = 0.03;
  double stack_top_tolerance_m = 0.02;
  double stack_contact_m = 0.02;
  /// Stacks seen as one segment (the upper object's sides continue the support's): where the
  /// outline of a segment's sides as the sensor sees them (left, right, front) steps by at
  /// least this between the 3 cm bands below and above a height (at least stack_min_lift_m
  /// above the table, 3 cm below the segment's top) and stays put within each band, the
  /// segment is split there. 0: off.
  double stack_split_min_step_m = 0.01;
  /// Touching neighbours seen as one segment, one shorter: where, below a height, one edge of
  /// the outline reaches out by at least this while the other stays, the outline above stays
  /// put and the shorter one's top face shows just below that height beyond the edge, the
  /// points beyond the taller one's edge up to that height are split off. 0: off.
  double neighbour_split_min_extent_m = 0.02;
  /// Upright objects side by side seen as one segment: where the front of the segment's sides
  /// (across the viewing direction, their nearest depths over the whole height) recedes at
  /// least this behind its convex hull, two objects meet there and the segment is split
  /// across the view at that place. 0: off.
  double front_notch_min_depth_m = 0.012;
  /// Stacks seen as one segment, told by depth: where the sides seen in the same columns
  /// across the view step by at least this in depth along it between the bands below and
  /// above a height, and each band's beyond lies at its band's depth, the segment is split
  /// there. 0: off.
  double stack_depth_step_m = 0.004;
  
  int min_object_points = 60;             ///< smaller segments are dropped (label 0)
  int normal_window_px = 3;               ///< organized normals: half window, pixels
  int normal_knn = 12;                    ///< unorganized normals / graph: neighbours
  double color_max_distance = 0.0;        ///< RGB distance (0..441) that splits patches; 0: off

  // Shapes.
  double default_box_depth_m = 0.06;      ///< depth of a box seen from one face only
  double max_cylinder_radius_m = 0.15;
  double cylinder_preference = 1.15;      ///< cylinder chosen when its residual <= box * this

  // OctoMap.
  double map_resolution_m = 0.01;
  double map_margin_m = 0.10;             ///< free space is traced over the table region grown by this, up to the tallest object + this (from 3 cm below the top)
  bool fill_object_volumes = true;        ///< mark each object's unseen inside as its own

  // Robot base.
  double robot_standoff_m = 0.45;         ///< base centre outside the table edge nearest the camera
};

/// Reads a config from JSON: an object whose keys are the field names above (any subset;
/// vectors as [x, y, z]). Unknown keys, wrong types and out-of-range values are errors naming
/// `source`, the field and the value. Throws octoclear::Error.
PerceptionConfig perceptionConfigFromJson(const std::string& text,
                                          const std::string& source = "config");
/// Reads `path` with perceptionConfigFromJson. Throws octoclear::Error.
PerceptionConfig loadPerceptionConfig(const std::filesystem::path& path);
/// Checks ranges (positive sizes, min < max, ...). Throws octoclear::Error naming the field.
void validateConfig(const PerceptionConfig& config);

/// Outcome of perceive().
enum class PerceptionStatus {
  Ok,          ///< table and at least one object
  NoObjects,   ///< a table, nothing on it: empty scene plus a warning
  NoTable,     ///< no supporting plane: scene holds defaults, labels all 0
  NoPoints,    ///< no finite point inside the range
};
const char* toString(PerceptionStatus s);

/// Wall time of each stage, milliseconds; and the calling thread's CPU time of the two parts
/// with speed targets (on a shared machine wall time includes waiting for a core).
struct StageTimings {
  double preprocess_ms = 0, normals_ms = 0, table_ms = 0, segmentation_ms = 0, shapes_ms = 0,
         octomap_ms = 0, total_ms = 0;
  double segmentation_cpu_ms = 0;  ///< CPU: preprocess, table, normals and segmentation
  double octomap_cpu_ms = 0;       ///< CPU: the OctoMap stage (insertion, unknown fraction, volumes)
};

/// A pair of objects that may be one physical object split, or two merged: what is known to
/// still go wrong, reported rather than hidden.
/// A wall the table stands against, found as a vertical plane beside one of its edges
/// (PerceptionConfig::wall_*); it goes into scene.table.walls.
struct WallReport {
  world_model::TableEdge edge = world_model::TableEdge::PlusY;
  double offset_m = 0.0;   ///< the plane's distance outside the edge (median of its points), metres
  double width_m = 0.0;    ///< its extent along the edge (5th to 95th percentile), metres
  double height_m = 0.0;   ///< how far it rises above the table top (95th percentile), metres
  int points = 0;          ///< its inliers in the plane subsample
};

struct MergeReport {
  int object_id = 0;
  std::string reason;  ///< e.g. "footprint 0.31 x 0.12 m larger than the largest expected"
};

struct PerceptionResult {
  PerceptionStatus status = PerceptionStatus::NoPoints;
  world_model::Scene scene;          ///< scene.perception always set
  std::vector<std::int32_t> labels;  ///< one per input point, original order; GT scheme
  /// As `labels`, one level finer: the segments before the insides of containers joined their
  /// walls (PerceptionConfig::inside_wall_max_residual_m), 2 + k in the order of their first
  /// point; the same as `labels` when none joined. mOSD labels a cup's outer and inner wall as
  /// two parts of one object: the per-part scores compare against these.
  std::vector<std::int32_t> part_labels;
  world_model::OccupancyMap map;     ///< W frame; empty when there is no table
  /// The sensor origin the map's rays start from (W, metres; valid when there is a table).
  Vec3 sensor_origin_W = Vec3::Zero();
  StageTimings timings;
  std::vector<MergeReport> suspected_merges;
  std::vector<WallReport> walls;     ///< in the order of scene.table.walls
  std::size_t finite_points = 0;
  std::size_t table_points = 0;
  bool organized_path = false;       ///< the image-grid segmentation was used
};

/// Runs the pipeline on a cloud in frame S (a camera frame, or any frame whose VIEWPOINT or
/// config.sensor_origin_S gives the sensor origin). Expected outcomes (nothing on the table,
/// no table) are statuses; throws octoclear::Error only for a bad config or a cloud larger than
/// config.max_points or with inconsistent width x height.
PerceptionResult perceive(const world_model::PointCloud& cloud, const PerceptionConfig& config);

/// Draws perception.png: left the camera image of the cloud (organized clouds by pixel,
/// others projected with the scene's camera) with the table and every object outlined and
/// numbered; right a top view of the table with the fitted shapes. Throws Error when the file
/// cannot be written.
void writePerceptionImage(const std::filesystem::path& path, const world_model::PointCloud& cloud,
                          const PerceptionResult& result);

}  // namespace octoclear::perception
