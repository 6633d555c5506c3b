#pragma once
// Hand-built scenes with known answers for the TAMP tests (paper-sized table 1.2 x 0.7 m,
// robot centred on the -y side facing +y, as the generator places it).
#include "octoclear/world_model/scene.h"
#include "octoclear/world_model/robot_conventions.h"

namespace octoclear::tamp::test {

inline world_model::Scene emptyScene() {
  world_model::Scene s;
  s.table.length_m = 1.2;
  s.table.width_m = 0.7;
  s.robot = world_model::defaultRobotPlacement(s.table);
  return s;
}

inline void addCylinder(world_model::Scene& s, int id, double x, double y, double r = 0.03, double h = 0.12) {
  world_model::MovableObject o;
  o.id = id;
  o.name = "object" + std::to_string(id);
  o.shape = world_model::Shape::cylinder(r, h);
  o.X_WO = poseFromXYZYaw(x, y, 0.5 * h, 0.0);
  s.objects.push_back(o);
}

/// The target (1) straight ahead of the robot behind one blocker (36), as in the paper's Fig. 13.
inline world_model::Scene oneBlockerScene() {
  auto s = emptyScene();
  addCylinder(s, 1, 0.0, 0.10);
  addCylinder(s, 36, 0.0, -0.15);
  addCylinder(s, 7, 0.40, 0.0);  // off the corridor: never moved
  s.target_id = 1;
  return s;
}

/// The target (1) behind two objects in a row: 2 right in front of it, 3 in front of 2.
/// Every path to 1 touches both; every path to 2 touches 3.
inline world_model::Scene chainScene() {
  auto s = emptyScene();
  addCylinder(s, 1, 0.0, 0.15);
  addCylinder(s, 2, 0.0, 0.0);
  addCylinder(s, 3, 0.0, -0.18);
  addCylinder(s, 9, -0.35, 0.05);
  s.target_id = 1;
  return s;
}

/// One blocker (36) in front of the target (1), and the workspace's grid points off the
/// target's corridor all taken by other objects: the only free grid points are on the
/// corridor itself (and, out of reach, along the far edge). A plain put-down on a free grid
/// point often lands on the corridor again; the NGR never does.
inline world_model::Scene naivePutDownScene() {
  auto s = emptyScene();
  addCylinder(s, 1, 0.0, 0.15);
  addCylinder(s, 36, 0.0, -0.15);
  int id = 10;
  for (double y : {-0.30, -0.15, 0.0})
    for (double x : {-0.55, -0.275, 0.275, 0.55}) addCylinder(s, id++, x, y);
  for (double x : {-0.275, 0.275}) addCylinder(s, id++, x, 0.15);
  s.target_id = 1;
  return s;
}

}  // namespace octoclear::tamp::test
