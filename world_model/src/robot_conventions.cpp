#include "octoclear/world_model/robot_conventions.h"

#include <algorithm>
#include <cmath>

#include "octoclear/world_model/error.h"

namespace octoclear::world_model {

double workingTorsoLift(const Table& table) {
  return std::clamp(table.height_m + kShoulderAboveTableTop_m - kShoulderHeightTorsoDown_m, 0.0, kTorsoLiftMax_m);
}

RobotPlacement defaultRobotPlacement(const Table& table, double standoff_m) {
  RobotPlacement p;
  p.base.x = 0.0;
  p.base.y = -0.5 * table.width_m - standoff_m;
  p.base.yaw = 0.5 * M_PI;
  p.torso_lift_m = workingTorsoLift(table);
  return p;
}

Vec3 headCameraPosition(const Table& table, const RobotPlacement& robot) {
  return Vec3(robot.base.x + kHeadCameraForwardOfBase_m * std::cos(robot.base.yaw),
              robot.base.y + kHeadCameraForwardOfBase_m * std::sin(robot.base.yaw),
              -table.height_m + kHeadCameraHeightAboveFloor_m);
}

Pose lookAtOpticalPose(const Vec3& eye_W, const Vec3& target_W) {
  const Vec3 d = target_W - eye_W;
  if (!(d.norm() > 1e-9)) throw Error("lookAtOpticalPose: the camera position equals the point it looks at");
  const Vec3 z = d.normalized();
  const Vec3 x_raw = z.cross(Vec3::UnitZ());  // right = forward x up
  if (!(x_raw.norm() > 1e-9)) throw Error("lookAtOpticalPose: the view direction is vertical; the image's up is undefined");
  const Vec3 x = x_raw.normalized();
  const Vec3 y = z.cross(x);
  Pose X = Pose::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye_W;
  return X;
}

Pose headCameraPose(const Table& table, const RobotPlacement& robot, const Vec3& look_at_W) {
  return lookAtOpticalPose(headCameraPosition(table, robot), look_at_W);
}

}  // namespace octoclear::world_model
