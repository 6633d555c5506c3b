#pragma once
/// Random cluttered table scenes: upright cylinders and boxes of household size placed at
/// random on the table, without overlap, with a minimum gap and wholly on the table, plus the
/// robot's base placement, its head camera and a target. Deterministic: the same config gives
/// the same Scene on every run (own uniform/normal conversions over std::mt19937_64).
/// Placement is sequential, so a scene with N objects begins with the N' < N objects of the
/// same seed's smaller scene.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/world_model/robot_conventions.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::world_model {

/// A closed interval [min_m, max_m] in metres that a size is drawn from uniformly.
struct SizeRange {
  double min_m = 0.0;
  double max_m = 0.0;
};

/// Everything the generator needs. Start from generatorPreset(name) and override fields.
struct GeneratorConfig {
  std::string preset = "default";   ///< recorded in the scene; the numbers below are what count
  int objects = 25;                 ///< how many objects to place, >= 0
  std::uint64_t seed = 1;           ///< every random choice derives from it
  std::vector<ShapeType> shapes = {ShapeType::Cylinder, ShapeType::Box};  ///< drawn uniformly
  std::optional<int> target_id;     ///< the target's id; nullopt: auto (picked from the seed)

  Table table;                      ///< the table (rectangle; its support polygon stays empty)
  double min_gap_m = 0.02;          ///< smallest horizontal gap between two objects' footprints
  double edge_margin_m = 0.02;      ///< smallest distance of a footprint to the table's edge
  SizeRange cylinder_radius_m{0.025, 0.045};
  SizeRange cylinder_height_m{0.08, 0.25};
  SizeRange box_size_x_m{0.05, 0.12};  ///< the box's long side (object x)
  SizeRange box_size_y_m{0.04, 0.08};  ///< the box's short side (object y), graspable across
  SizeRange box_height_m{0.06, 0.22};
  /// Random positions tried for one object before giving up on the whole scene.
  int max_attempts_per_object = 2000;
  /// Auto target: chosen among objects whose centre has y between these fractions of the
  /// table's half width (0 to 1: the far half from the robot), or among all when none does.
  double auto_target_min_y_fraction = 0.0;
  double auto_target_max_y_fraction = 1.0;
  /// Auto target: drawn among those candidates that have at least this many other objects in
  /// the corridor of every approach direction of auto_target_approach_yaws_rad (the least
  /// blocked direction counts); when none has that many, among those with the most. 0: off.
  int auto_target_min_corridor_objects = 0;
  /// Auto target: drawn among the candidates with the most objects in the corridor of their
  /// least blocked approach direction (the most blocked objects within the band); overrides
  /// auto_target_min_corridor_objects.
  bool auto_target_most_blocked = false;
  /// The approach directions counted by auto_target_min_corridor_objects: the yaw in W, radians,
  /// of the direction from the candidate's centre towards the hand (-pi/2: straight from the
  /// -y edge). A corridor runs from the candidate that way, as wide as the candidate plus
  /// auto_target_corridor_margin_m per side; an object whose footprint reaches into it counts.
  std::vector<double> auto_target_approach_yaws_rad = {-M_PI / 2.0};
  double auto_target_corridor_margin_m = 0.04;  ///< per side, for the fingers and the forearm
  double robot_standoff_m = kBaseStandoffFromTableEdge_m;  ///< base centre to the near table edge
  Camera camera;                    ///< intrinsics and ranges; X_WC is set to the head camera
  /// Dense clutter (generateClutterScene): the share of objects placed touching an earlier one
  /// and the share stacked on an earlier one; both 0 (the default): random placement only.
  double touching_fraction = 0.0;
  double stacked_fraction = 0.0;
};

/// The preset names, in a stable order: "default", "paper", "paper-counter", "table1", "clutter".
std::vector<std::string> generatorPresetNames();

/// The config of a named preset (see docs/scenes.md for the numbers and why):
/// - "default": 25 objects, cylinders and boxes, 1.6 x 0.9 m table, gap 2 cm.
/// - "paper": the paper's experiment (15 to 40 cylinders of household size on a 1.2 x 0.7 m
///   table, gap 2 cm), 40 objects by default.
/// - "paper-counter": the same cylinders on a 1.6 x 0.5 m counter against the wall behind it
///   (reached from the front and the ends), the target 0.20-0.35 m behind the front edge.
/// - "table1": the paper's Table 1 setup: the paper's cylinders, the robot working from the
///   -y long side only (Table::base_edges), the target the most blocked object of the band it
///   reaches, counted over the side-grasp approaches from that side
///   (auto_target_approach_yaws_rad).
/// Throws octoclear::Error for an unknown name, listing the known ones.
GeneratorConfig generatorPreset(const std::string& name);

/// The "clutter" preset: generateClutterScene's dense, touching and stacked household objects
/// (docs/scenes.md, "Why `clutter`").
GeneratorConfig clutterPreset();

/// Dense clutter, for perception: each object in turn is stacked on an earlier object
/// (stacked_fraction; its `support_id` set), placed touching an earlier one (touching_fraction;
/// footprints 0.5-2 mm apart) or placed at random min_gap_m away from the rest. Same rules,
/// errors and determinism as generateScene, which calls it when either fraction is not 0.
Scene generateClutterScene(const GeneratorConfig& config);

/// Generates a scene: ids 0..N-1, names "object<id>", z = height / 2 (standing on the table
/// top), boxes at a random yaw, colours from a household palette; the robot from
/// defaultRobotPlacement, the camera at the head camera looking at the table centre; the
/// target as configured; GeneratorInfo filled (noise_model and cloud_file are left for the
/// caller that renders the cloud). Throws octoclear::Error for an invalid config, a target id
/// out of range, or when the objects cannot be fitted (saying how many fitted).
Scene generateScene(const GeneratorConfig& config);

}  // namespace octoclear::world_model
