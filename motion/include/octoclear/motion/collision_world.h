#pragma once
/// The collision world (FCL inside): the robot's links, the table (slab, body and the walls at
/// its walled edges, world_model::wallBoxes), the movable objects as
/// primitives, an optional held object fixed to the TCP, and the static map as an OcTree.
/// Built once per scene and updated in place as the TAMP loop moves objects (move / remove /
/// add / attach / detach are cheap). Queries are const and thread-compatible (one world per
/// thread when querying concurrently).
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "octoclear/motion/robot_model.h"
#include "octoclear/world_model/scene.h"

namespace octomap {
class OcTree;
}

namespace octoclear::motion {

/// World settings.
struct CollisionConfig {
  /// OcTree voxels with occupancy probability >= this are obstacles. The perception engineer
  /// marks unknown space occupied when that policy is on, so unknown space is an obstacle
  /// whenever the map says so.
  double map_occupancy_threshold = 0.5;
  /// Robot geometry is inflated by this much against the table, static map and objects, metres.
  double padding_m = 0.0;
  /// The finger links may touch the object being grasped (only ever the target).
  bool allow_target_finger_contact = true;
  /// The held object's collision shape is this much shorter at its bottom and its top, so an
  /// object standing on the table (or being set down on it) does not count as touching it.
  double held_object_vertical_tolerance_m = 0.005;
};

/// What to check in a query.
struct CheckOptions {
  bool table = true;                    ///< the table and its walls
  bool self = true;
  bool static_map = true;
  bool movable_objects = true;          ///< false: ignore all movable objects
  std::vector<int> ignore_object_ids;   ///< these movable objects are never reported/checked
  bool held_object = true;              ///< the attached object, against everything but the gripper
  /// Stop at the first collision (isFree); false collects every touched object (report).
  bool first_only = false;
};

/// Outcome of a configuration check.
struct CollisionReport {
  bool table = false;  ///< the table or one of its walls
  bool self = false;
  bool static_map = false;
  std::vector<int> object_ids;   ///< movable objects touched, ascending, unique
  bool held_object = false;      ///< the held object touches the table, map or an object
  /// When `self`: the first pair found touching, link indices (RobotModel::links()); the
  /// first is -1 when it is the held object that touches link `self_link_b`.
  int self_link_a = -1;
  int self_link_b = -1;
  bool any() const { return table || self || static_map || held_object || !object_ids.empty(); }
  /// True when something other than movable objects collides.
  bool fixedObstacle() const { return table || self || static_map; }
};

/// Outcome of a path check.
struct PathCheckReport {
  bool free = true;                 ///< nothing collided anywhere
  bool fixed_obstacle = false;      ///< table, self or static map collided somewhere
  int first_fixed_collision_index = -1;  ///< interpolated sample index of that, -1 when none
  std::vector<int> object_ids;      ///< every movable object touched anywhere, ascending
  int samples_checked = 0;
  bool self = false;                ///< the robot (or its held object) touched itself somewhere
  bool table_or_map = false;        ///< the table, a wall or the static map was touched somewhere
  int first_self_collision_index = -1;  ///< interpolated sample index of the first self contact
  int self_link_a = -1;             ///< that contact's pair (CollisionReport::self_link_a/_b)
  int self_link_b = -1;
};

/// An object held in the gripper, fixed relative to the TCP.
struct HeldObject {
  world_model::MovableObject object;  ///< its id, shape (X_WO unused while held)
  Pose X_TO = Pose::Identity();       ///< object centre in the TCP frame
};

class CollisionWorld {
 public:
  /// An empty world for `robot`: table only (from `table`), no objects, no map.
  CollisionWorld(std::shared_ptr<const RobotModel> robot, const world_model::Table& table,
                 CollisionConfig config = {});
  /// Table, objects, base placement and torso of a scene, plus an optional static map.
  static CollisionWorld fromScene(std::shared_ptr<const RobotModel> robot,
                                  const world_model::Scene& scene,
                                  std::shared_ptr<const octomap::OcTree> static_map = nullptr,
                                  CollisionConfig config = {});
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  /// Deep copy (objects, map pointer shared, placement).
  CollisionWorld clone() const;

  const RobotModel& robot() const;
  std::shared_ptr<const RobotModel> robotPtr() const;
  const world_model::Table& table() const;
  double floorZ() const;  ///< -table.height_m

  // --- robot placement (base fixed during arm queries) ---
  /// Sets the base on the floor; keeps the other variables.
  void setBase(const Pose2D& base);
  const Pose2D& base() const;
  /// Sets the torso joint (ignored for robots without one). Throws when outside its limits.
  void setTorso(double torso_m);
  /// Sets the full variable vector (torso, head, fingers; the arm part is overridden per query).
  void setVariables(const Eigen::VectorXd& variables);
  const Eigen::VectorXd& variables() const;
  /// Pose of the arm base link in W for the current base and torso.
  Pose armBaseInWorld() const;
  /// TCP pose in W for arm joints q.
  Pose tcpInWorld(const JointVector& q) const;
  /// All link poses in W for arm joints q (index = link index).
  std::vector<Pose> linkPosesWorld(const JointVector& q) const;

  // --- movable objects ---
  /// Adds an object. Throws octoclear::Error when the id exists or the shape is invalid.
  void addObject(const world_model::MovableObject& object);
  /// Moves an object. Throws octoclear::Error when the id is unknown.
  void moveObject(int id, const Pose& X_WO);
  /// Removes an object. Throws octoclear::Error when the id is unknown.
  void removeObject(int id);
  /// Replaces all objects.
  void setObjects(const std::vector<world_model::MovableObject>& objects);
  bool hasObject(int id) const;
  /// The object with `id` (throws when unknown).
  const world_model::MovableObject& object(int id) const;
  /// Ids of all movable objects (not the held one), ascending.
  std::vector<int> objectIds() const;

  /// Attaches movable object `id` to the gripper: it is removed from the movable set and moves
  /// with the TCP, keeping X_TO = X_WT^-1 * X_WO for the current pose of that object and the
  /// arm configuration q_grasp. Throws when unknown or when something is already held.
  void attachObject(int id, const JointVector& q_grasp);
  /// Attaches an explicit held object. Throws when something is already held.
  void attachObject(const HeldObject& held);
  /// Detaches the held object and puts it back as a movable object at its pose for arm
  /// configuration q (or at X_WO when given). Throws when nothing is held.
  void detachObject(const JointVector& q, std::optional<Pose> X_WO = std::nullopt);
  const std::optional<HeldObject>& heldObject() const;

  // --- static map ---
  /// Sets (or clears with nullptr) the static map; occupied voxels are obstacles.
  void setStaticMap(std::shared_ptr<const octomap::OcTree> map);
  /// Gives movable object `id` a shadow: occupied voxels of `shadow` (W; they stay where they
  /// are when the object moves) count as part of that object: checks report them as `id`, and
  /// ignoring the object ignores them. Null clears it. Throws octoclear::Error for an unknown id.
  void setObjectShadow(int id, std::shared_ptr<const octomap::OcTree> shadow);
  /// True when object `id` has a non-empty shadow.
  bool hasObjectShadow(int id) const;
  bool hasStaticMap() const;

  // --- queries ---
  /// True when arm configuration q (base and other variables as set) is collision free.
  bool isFree(const JointVector& q, const CheckOptions& options = {}) const;
  /// Everything q collides with (every touched movable object is listed).
  CollisionReport check(const JointVector& q, const CheckOptions& options = {}) const;
  /// Checks the polyline through `waypoints` (arm joints), interpolated so that no point of the
  /// robot (nor the held object) moves more than `max_step_m` between checks (0.5 cm default:
  /// a 1 cm obstacle cannot be skipped). Endpoints are included.
  PathCheckReport checkPath(const std::vector<JointVector>& waypoints,
                            const CheckOptions& options = {}, double max_step_m = 0.005) const;
  /// The number of interpolation steps checkPath uses between two configurations.
  int interpolationSteps(const JointVector& a, const JointVector& b, double max_step_m) const;
  /// Densely interpolated configurations of a path (same rule as checkPath).
  std::vector<JointVector> densify(const std::vector<JointVector>& waypoints,
                                   double max_step_m) const;

  /// True when the base at `base` (arm at q, other variables as set) collides with the table,
  /// the static map or (when enabled in options) objects. Used by the base planner.
  bool baseFree(const Pose2D& base, const JointVector& q, const CheckOptions& options = {}) const;

  /// Opaque implementation (FCL).
  struct Impl;

 private:
  CollisionWorld() = default;
  std::unique_ptr<Impl> impl_;
};

}  // namespace octoclear::motion
