#pragma once
/// The scene model: the table, the movable objects on it, the robot's base placement and the
/// camera, in the world frame W (z up, origin at the centre of the table top, x along the
/// table's long side, the robot on the -y side by default). This is what the generator writes
/// as ground truth and what perception estimates, so everything after them runs on either.
/// Its JSON form ("format": "octoclear.scene/1") is read and written by scene_io.h.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/world_model/geometry.h"

namespace octoclear::world_model {

inline constexpr const char* kSceneFormat = "octoclear.scene/1";

enum class ShapeType { Cylinder, Box };
/// "cylinder" or "box".
std::string shapeTypeName(ShapeType type);
/// Parses "cylinder" / "box" (case-sensitive). Throws octoclear::Error otherwise.
ShapeType shapeTypeFromName(const std::string& name);

/// An upright primitive. Cylinder: radius_m and height_m (axis along the object's z).
/// Box: size_x_m, size_y_m (in the object's frame) and height_m.
struct Shape {
  ShapeType type = ShapeType::Cylinder;
  double radius_m = 0.0;
  double size_x_m = 0.0;
  double size_y_m = 0.0;
  double height_m = 0.0;

  static Shape cylinder(double radius_m, double height_m) {
    Shape s;
    s.type = ShapeType::Cylinder;
    s.radius_m = radius_m;
    s.height_m = height_m;
    return s;
  }
  static Shape box(double size_x_m, double size_y_m, double height_m) {
    Shape s;
    s.type = ShapeType::Box;
    s.size_x_m = size_x_m;
    s.size_y_m = size_y_m;
    s.height_m = height_m;
    return s;
  }
  /// Radius of the smallest vertical cylinder about the object's axis that contains it.
  double footprintRadius() const;
};

struct Color {
  std::uint8_t r = 128, g = 128, b = 128;
  bool operator==(const Color& o) const { return r == o.r && g == o.g && b == o.b; }
};

/// A movable object. `X_WO` is the pose of the shape's *geometric centre* in W (so an object
/// standing on the table top has z = height_m / 2); its z axis is the object's axis.
struct MovableObject {
  int id = 0;            ///< unique, >= 0; the cloud label of its points is 2 + id
  std::string name;      ///< readable, e.g. "object3"
  Shape shape;
  Pose X_WO = Pose::Identity();
  Color color;
  // Perception's estimates (ground truth scenes leave the defaults).
  int point_count = 0;          ///< points of the cluster it was fitted to (0: ground truth)
  double confidence = 1.0;      ///< 0..1
  double fit_residual_m = 0.0;  ///< RMS distance of the cluster's points to the fitted surface
  /// The object it rests on (its bottom on that object's top), by id; unset: the table.
  std::optional<int> support_id;
};

/// The table. Its top is the plane z = 0 of W; the floor is at z = -height_m.
/// The support region is the rectangle [-length/2, length/2] x [-width/2, width/2], or, when
/// `support_polygon_W` is not empty, that convex polygon (counter-clockwise, in W's xy plane)
/// which then lies inside the rectangle (perception fills both: the convex hull, and the
/// oriented rectangle that W's axes were aligned with).
/// An edge of the table rectangle, named by its outward direction in W ("-y" is the robot's
/// side by default).
enum class TableEdge { MinusX, PlusX, MinusY, PlusY };

/// "-x", "+x", "-y" or "+y".
std::string tableEdgeName(TableEdge edge);
/// Parses "-x", "+x", "-y", "+y"; nullopt for anything else.
std::optional<TableEdge> tableEdgeFromName(const std::string& name);
/// The edge's outward unit normal in W's xy: (-1, 0) for "-x", (0, 1) for "+y", ...
Vec2 tableEdgeOutward(TableEdge edge);

struct Table {
  double length_m = 1.6;     ///< along x
  double width_m = 0.9;      ///< along y
  double height_m = 0.74;    ///< table top above the floor
  double thickness_m = 0.04; ///< of the top slab
  std::vector<Vec2> support_polygon_W;
  /// Edges the table stands against: a wall (or a cabinet side) along each, so the robot
  /// can neither stand nor reach there (see wallBoxes). Empty: a free-standing table.
  std::vector<TableEdge> walls;
  /// Edges the robot's base may stand off to work (MoveBase along those sides only, as the
  /// paper's PR2 along one long side, its Fig. 12). Empty: every edge without a wall. Never a
  /// walled edge; the home base (RobotPlacement::base) stands off one of them.
  std::vector<TableEdge> base_edges;
};

/// True when the robot's base may stand off `edge` to work: the edge has no wall and is one of
/// table.base_edges (any edge when that list is empty).
bool baseMayStandAt(const Table& table, TableEdge edge);

/// The wall along a walled edge: a wall of the room, 10 cm thick, its inner face on the
/// table's edge, from the floor to 2 m above it, running on 1.5 m past both corners of the
/// table (as far as the base planner looks), so the robot cannot drive around it. An
/// axis-aligned box in W.
inline constexpr double kWallThickness_m = 0.10;
inline constexpr double kWallHeightAboveFloor_m = 2.0;
inline constexpr double kWallOverhang_m = 1.5;
struct WallBox {
  TableEdge edge = TableEdge::PlusY;
  Vec3 center_W = Vec3::Zero();
  Vec3 size_m = Vec3::Zero();  ///< full extents along W's x, y, z
};
/// One box per entry of table.walls, in that order.
std::vector<WallBox> wallBoxes(const Table& table);

/// Where the robot's base stands on the floor (W's xy, yaw about +z) and its URDF.
struct RobotPlacement {
  Pose2D base;                 ///< pose of the base frame on the floor (z = -table.height_m)
  std::string urdf = "pr2_like.urdf";  ///< relative to datasets/robots/ unless absolute
  double torso_lift_m = 0.0;   ///< torso joint value used for the scene
};

/// A pinhole depth camera. Camera frame C is the optical frame as a sensor writes it:
/// z forward, x right, y down.
struct Camera {
  int width_px = 640;
  int height_px = 480;
  double fx = 525.0, fy = 525.0;
  double cx = 319.5, cy = 239.5;
  double min_range_m = 0.4;
  double max_range_m = 4.0;
  Pose X_WC = Pose::Identity();
};

/// What the generator recorded about how the scene was made.
struct GeneratorInfo {
  std::string preset;
  std::uint64_t seed = 0;
  int requested_objects = 0;
  double min_gap_m = 0.0;
  std::vector<std::string> shapes;   ///< shape kinds drawn from: "cylinder", "box"
  std::string target_choice = "auto"; ///< "auto" (picked from the seed) or "given"
  std::string noise_model = "none";  ///< depth noise of the cloud: "kinect" or "none"
  std::string cloud_file;            ///< the cloud rendered with it, beside scene.json ("" none)
};

/// What perception recorded about how it reached the scene.
struct PerceptionInfo {
  std::string cloud_file;
  /// Pose of the input cloud's frame (S) in W: p_W = X_WS * p_S.
  Pose X_WS = Pose::Identity();
  /// Table plane a*x + b*y + c*z + d = 0 in the cloud's frame S, normal towards the sensor.
  Eigen::Vector4d table_plane_S = Eigen::Vector4d(0, 0, 1, 0);
  /// Fraction of the voxels of the table's neighbourhood (support region up to the tallest
  /// object) that the cloud left unknown.
  double unknown_fraction = 0.0;
  std::vector<std::string> warnings;
};

struct Scene {
  Table table;
  std::vector<MovableObject> objects;
  RobotPlacement robot;
  std::optional<Camera> camera;
  std::optional<int> target_id;           ///< the object to grasp, when chosen
  std::optional<GeneratorInfo> generator; ///< set by the generator
  std::optional<PerceptionInfo> perception; ///< set by perception
  std::string static_map_file;            ///< OctoMap (.bt) beside scene.json, "" when none

  const MovableObject* findObject(int id) const;
  MovableObject* findObject(int id);
};

}  // namespace octoclear::world_model
