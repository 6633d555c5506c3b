#pragma once
/// Where the robot and its head camera stand relative to the table, shared by the scene
/// generator (which renders the cloud from the head camera) and the robot model (whose URDF
/// head camera must sit at the same place). Frames: W as in scene.h; the base frame B lies on
/// the floor (z_W = -table.height_m), x forward, z up; the camera frame C is the optical frame
/// (z forward, x right, y down).
#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::world_model {

/// Horizontal distance from the base centre to the near (-y) long edge of the table, metres.
inline constexpr double kBaseStandoffFromTableEdge_m = 0.45;
/// Height of the head camera's optical centre above the floor, metres (PR2-like, torso down).
inline constexpr double kHeadCameraHeightAboveFloor_m = 1.55;
/// Forward offset (along the base's x) of the head camera's optical centre from the base
/// centre, metres.
inline constexpr double kHeadCameraForwardOfBase_m = 0.05;

/// Height above the floor of the PR2-like robot's torso_lift_link (its arms' shoulders) with
/// the torso down, metres (the torso_lift_joint origin in datasets/robots/pr2_like.urdf).
inline constexpr double kShoulderHeightTorsoDown_m = 0.688675;
/// Travel of the torso lift joint, metres (PR2: 0 to 0.33).
inline constexpr double kTorsoLiftMax_m = 0.33;
/// Working height of the shoulders above the table top for tabletop manipulation, metres. With
/// the torso down the PR2's shoulders are below a 0.74 m table top, the upper arm and elbow
/// sweep through the objects near the edge, and side grasps of far objects are blocked by
/// every object in between; a PR2 works at a table with its torso up.
inline constexpr double kShoulderAboveTableTop_m = 0.25;

/// The torso lift that puts the shoulders kShoulderAboveTableTop_m above the table top,
/// clamped to [0, kTorsoLiftMax_m]. The head camera convention above is for the torso down:
/// the robot takes its picture first, then raises the torso to work.
double workingTorsoLift(const Table& table);

/// The default base placement for a table: centred on the -y long side, facing +y
/// (yaw = +pi/2), its centre `standoff_m` from the near edge, the torso at workingTorsoLift.
RobotPlacement defaultRobotPlacement(const Table& table, double standoff_m = kBaseStandoffFromTableEdge_m);

/// Position in W of the head camera's optical centre for a base placement.
Vec3 headCameraPosition(const Table& table, const RobotPlacement& robot);

/// An optical-frame pose X_WC at `eye_W` looking at `target_W` with the image's "up" towards
/// W's +z. Throws octoclear::Error when the view direction is vertical or eye == target.
Pose lookAtOpticalPose(const Vec3& eye_W, const Vec3& target_W);

/// The head camera pose X_WC for a base placement, looking at `look_at_W` (default: the
/// centre of the table top).
Pose headCameraPose(const Table& table, const RobotPlacement& robot, const Vec3& look_at_W = Vec3::Zero());

}  // namespace octoclear::world_model
