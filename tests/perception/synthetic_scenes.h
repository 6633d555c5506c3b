#pragma once
// Hand-built scenes with known answers for the perception tests, rendered by the simulated
// depth camera (world_model/depth_camera.h).
#include "octoclear/world_model/depth_camera.h"
#include "octoclear/world_model/robot_conventions.h"
#include "octoclear/world_model/scene.h"
#include "standing_objects.h"

namespace octoclear::test {

/// A 1.2 x 0.7 m table, the robot's head camera at the -y side, and the given objects.
inline world_model::Scene tableScene(std::vector<world_model::MovableObject> objects) {
  world_model::Scene s;
  s.table.length_m = 1.2;
  s.table.width_m = 0.7;
  s.table.height_m = 0.74;
  s.objects = std::move(objects);
  s.robot = world_model::defaultRobotPlacement(s.table);
  world_model::Camera cam;
  cam.X_WC = world_model::headCameraPose(s.table, s.robot);
  s.camera = cam;
  return s;
}

inline world_model::MovableObject cylinderAt(int id, double x, double y, double r, double h) {
  return standingCylinder(id, x, y, r, h);
}

inline world_model::MovableObject boxAt(int id, double x, double y, double sx, double sy, double h, double yaw) {
  return standingBox(id, x, y, sx, sy, h, yaw);
}

/// Three objects: two cylinders and a box, well apart.
inline world_model::Scene threeObjectScene() {
  return tableScene({cylinderAt(0, -0.3, 0.05, 0.04, 0.20), cylinderAt(1, 0.05, 0.15, 0.03, 0.12),
                     boxAt(2, 0.3, 0.0, 0.10, 0.06, 0.15, 0.4)});
}

inline world_model::PointCloud render(const world_model::Scene& s, bool noise) {
  world_model::DepthCameraConfig c;
  c.noise = noise ? world_model::DepthNoiseModel::Kinect : world_model::DepthNoiseModel::None;
  return world_model::renderDepthCloud(s, c);
}

}  // namespace octoclear::test
