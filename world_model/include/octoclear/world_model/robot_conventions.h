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

/// The default base placement for a table: centred on the -y long side, facing +y
/// (yaw = +pi/2), its centre `standoff_m` from the near edge.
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
