#pragma once
// Objects standing on the table (their bottom at z = 0), named "object<id>", for test scenes
// of every module.
#include <string>

#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::test {

inline world_model::MovableObject standingObject(int id, world_model::Shape shape, double x, double y, double height,
                                                 double yaw) {
  world_model::MovableObject o;
  o.id = id;
  o.name = "object" + std::to_string(id);
  o.shape = shape;
  o.X_WO = poseFromXYZYaw(x, y, height / 2, yaw);
  return o;
}

/// An upright cylinder of `radius` and `height` at (x, y).
inline world_model::MovableObject standingCylinder(int id, double x, double y, double radius, double height) {
  return standingObject(id, world_model::Shape::cylinder(radius, height), x, y, height, 0.0);
}

/// A box of sx x sy x h at (x, y), turned by `yaw` about the vertical.
inline world_model::MovableObject standingBox(int id, double x, double y, double sx, double sy, double h, double yaw) {
  return standingObject(id, world_model::Shape::box(sx, sy, h), x, y, h, yaw);
}

}  // namespace octoclear::test
