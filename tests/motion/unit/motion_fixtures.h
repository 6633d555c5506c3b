#pragma once
// Shared fixtures for the motion tests: the PR2-like robot at its default place beside the
// default table, and helpers to build hand-made scenes.
#include <memory>

#include "octoclear/motion/collision_world.h"
#include "octoclear/motion/robot_model.h"
#include "octoclear_test_paths.h"
#include "standing_objects.h"

namespace octoclear::test {

inline std::shared_ptr<const motion::RobotModel> pr2() {
  static auto model = motion::RobotModel::load(datasetsDir() / "robots" / "pr2_like.json");
  return model;
}

/// The robot on the -y side of the default 1.6 x 0.9 m table, facing +y.
/// A TCP pose at (x, y, z) in W whose approach axis points along +y (from the robot's side).
inline Pose forward(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.linear().col(0) = Vec3::UnitY();
  X.linear().col(1) = -Vec3::UnitX();
  X.linear().col(2) = Vec3::UnitZ();
  X.translation() = Vec3(x, y, z);
  return X;
}

inline Pose2D defaultBase() { return Pose2D{0.0, -0.85, M_PI / 2}; }

inline world_model::MovableObject cylinder(int id, double x, double y, double radius, double height) {
  return standingCylinder(id, x, y, radius, height);
}

inline world_model::MovableObject box(int id, double x, double y, double sx, double sy, double h, double yaw = 0.0) {
  return standingBox(id, x, y, sx, sy, h, yaw);
}

inline motion::CollisionWorld defaultWorld(double torso = 0.2) {
  motion::CollisionWorld w(pr2(), world_model::Table{});
  w.setBase(defaultBase());
  w.setTorso(torso);
  return w;
}

}  // namespace octoclear::test
