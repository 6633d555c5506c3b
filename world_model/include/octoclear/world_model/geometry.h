#pragma once
/// Geometry vocabulary: poses are Eigen isometries named `X_AB` (pose of frame B in frame A),
/// lengths in metres, angles in radians.
#include <Eigen/Geometry>
#include <cmath>

namespace octoclear {

using Pose = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

/// A planar pose on the floor or the table plane: x, y in metres, yaw about +z in radians.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  bool operator==(const Pose2D& o) const { return x == o.x && y == o.y && yaw == o.yaw; }
};

/// A pose from a translation and a yaw about +z.
inline Pose poseFromXYZYaw(double x, double y, double z, double yaw) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(x, y, z);
  X.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  return X;
}

/// Yaw (rotation about +z) of a pose whose z axis is (close to) vertical.
inline double yawOf(const Pose& X) {
  const Eigen::Matrix3d R = X.linear();
  return std::atan2(R(1, 0), R(0, 0));
}

/// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

}  // namespace octoclear
