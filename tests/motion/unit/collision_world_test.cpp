#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "motion_fixtures.h"
#include "octoclear/world_model/error.h"

namespace octoclear::motion {
namespace {

using test::box;
using test::cylinder;
using test::forward;

// An arm configuration whose TCP is at X_WT (IK without collision filter).
JointVector armAt(const CollisionWorld& w, const Pose& X_WT) {
  IkConfig cfg;
  IkResult r = solveIk(w.robot(), w.armBaseInWorld().inverse() * X_WT, w.robot().home(), cfg);
  EXPECT_EQ(r.status, IkStatus::Solved);
  return r.q;
}

// TCP pointing along +y (away from the robot), fingers horizontal.

TEST(CollisionWorld, HomeIsFreeAndTheTableIsAnObstacle) {
  CollisionWorld w = test::defaultWorld();
  EXPECT_TRUE(w.isFree(w.robot().home()));
  // TCP 5 cm below the table top, inside the slab region
  const JointVector q = armAt(w, forward(0.19, -0.25, -0.02));
  const CollisionReport rep = w.check(q);
  EXPECT_TRUE(rep.table);
  EXPECT_TRUE(rep.object_ids.empty());
  CheckOptions no_table;
  no_table.table = false;
  EXPECT_TRUE(w.isFree(q, no_table) || w.check(q, no_table).self);
}

TEST(CollisionWorld, ReportsEveryTouchedObjectAndHonoursIgnores) {
  CollisionWorld w = test::defaultWorld();
  const JointVector q = armAt(w, forward(0.19, -0.2, 0.08));
  ASSERT_TRUE(w.isFree(q));
  const Pose X_WT = w.tcpInWorld(q);
  w.addObject(cylinder(3, X_WT.translation().x(), X_WT.translation().y(), 0.05, 0.2));  // wider than the open fingers
  w.addObject(cylinder(5, X_WT.translation().x(), X_WT.translation().y() - 0.12, 0.03, 0.2));  // under the wrist
  w.addObject(cylinder(9, 0.6, 0.3, 0.03, 0.2));  // far away
  CollisionReport rep = w.check(q);
  EXPECT_EQ(rep.object_ids, (std::vector<int>{3, 5}));
  EXPECT_FALSE(rep.table);
  EXPECT_FALSE(w.isFree(q));
  CheckOptions ign;
  ign.ignore_object_ids = {3, 5};
  EXPECT_TRUE(w.isFree(q, ign));
  CheckOptions none;
  none.movable_objects = false;
  EXPECT_TRUE(w.isFree(q, none));
  // move / remove
  w.moveObject(5, poseFromXYZYaw(0.7, 0.3, 0.1, 0.0));
  EXPECT_EQ(w.check(q).object_ids, (std::vector<int>{3}));
  w.removeObject(3);
  EXPECT_TRUE(w.isFree(q));
  EXPECT_THROW(w.removeObject(3), Error);
  EXPECT_THROW(w.moveObject(42, Pose::Identity()), Error);
  EXPECT_THROW(w.addObject(cylinder(9, 0, 0, 0.03, 0.2)), Error);
}

TEST(CollisionWorld, StaticMapVoxelsAreObstacles) {
  CollisionWorld w = test::defaultWorld();
  const JointVector q = armAt(w, forward(0.19, -0.2, 0.08));
  const Vec3 p = w.tcpInWorld(q).translation();
  auto tree = std::make_shared<octomap::OcTree>(0.02);
  tree->updateNode(octomap::point3d(0.6, 0.3, 0.1), true);  // elsewhere
  w.setStaticMap(tree);
  EXPECT_TRUE(w.isFree(q));
  auto tree2 = std::make_shared<octomap::OcTree>(0.02);
  tree2->updateNode(octomap::point3d(p.x(), p.y() - 0.08, p.z()), true);  // inside the palm
  tree2->updateNode(octomap::point3d(0.6, 0.3, 0.1), true);
  w.setStaticMap(tree2);
  const CollisionReport rep = w.check(q);
  EXPECT_TRUE(rep.static_map);
  CheckOptions no_map;
  no_map.static_map = false;
  EXPECT_TRUE(w.isFree(q, no_map));
  // free (not occupied) voxels are not obstacles
  auto tree3 = std::make_shared<octomap::OcTree>(0.02);
  tree3->updateNode(octomap::point3d(p.x(), p.y() - 0.08, p.z()), false);
  w.setStaticMap(tree3);
  EXPECT_TRUE(w.isFree(q));
}

TEST(CollisionWorld, PathCheckCannotSkipAOneCentimetreObstacle) {
  CollisionWorld w = test::defaultWorld();
  // sideways sweep of the gripper across a 1 cm thin wall
  const JointVector a = armAt(w, forward(0.05, -0.2, 0.12));
  const JointVector b = armAt(w, forward(0.33, -0.2, 0.12));
  w.addObject(box(1, 0.19, -0.2, 0.01, 0.04, 0.30));
  ASSERT_TRUE(w.isFree(a));
  ASSERT_TRUE(w.isFree(b));
  const PathCheckReport rep = w.checkPath({a, b});
  EXPECT_FALSE(rep.free);
  EXPECT_EQ(rep.object_ids, (std::vector<int>{1}));
  EXPECT_FALSE(rep.fixed_obstacle);
  EXPECT_GE(rep.samples_checked, 2);
  // the bound: between consecutive samples no point moves more than max_step
  const auto dense = w.densify({a, b}, 0.005);
  for (size_t i = 1; i < dense.size(); ++i) {
    const auto Xa = w.linkPosesWorld(dense[i - 1]), Xb = w.linkPosesWorld(dense[i]);
    const int tip = w.robot().armTipLink();
    EXPECT_LE((Xa[tip] * w.robot().tcpInTip().translation() - Xb[tip] * w.robot().tcpInTip().translation()).norm(), 0.005 + 1e-9);
  }
}

TEST(CollisionWorld, HeldObjectMovesWithTheGripper) {
  CollisionWorld w = test::defaultWorld();
  const JointVector q = armAt(w, forward(0.19, -0.2, 0.08));
  const Pose X_WT = w.tcpInWorld(q);
  world_model::MovableObject held = cylinder(7, X_WT.translation().x(), X_WT.translation().y(), 0.03, 0.16);
  w.addObject(held);
  w.attachObject(7, q);
  EXPECT_FALSE(w.hasObject(7));
  {
    const CollisionReport r0 = w.check(q);
    EXPECT_FALSE(r0.any()) << r0.table << r0.self << r0.static_map << r0.held_object;
  }
  ASSERT_TRUE(w.heldObject().has_value());
  // standing on the table while held does not count as a collision (vertical tolerance)
  EXPECT_TRUE(w.isFree(q));
  // another object next to where the held object will be when the arm moves 10 cm in +x
  const JointVector q2 = armAt(w, forward(0.29, -0.2, 0.10));
  {
    const CollisionReport r2 = w.check(q2);
    EXPECT_FALSE(r2.any()) << r2.table << r2.self << r2.static_map << r2.held_object << r2.object_ids.size();
  }
  w.addObject(cylinder(8, 0.29, -0.2 + 0.055, 0.03, 0.2));  // just beyond the finger tips: touches the held object only
  const CollisionReport rep = w.check(q2);
  EXPECT_TRUE(rep.held_object);
  EXPECT_EQ(rep.object_ids, (std::vector<int>{8}));
  CheckOptions no_held;
  no_held.held_object = false;
  EXPECT_TRUE(w.isFree(q2, no_held));
  w.detachObject(q2);
  EXPECT_TRUE(w.hasObject(7));
  EXPECT_NEAR(w.object(7).X_WO.translation().x(), 0.29, 1e-3);
  EXPECT_THROW(w.detachObject(q2), Error);
}

TEST(CollisionWorld, BaseFootprintAgainstTheTable) {
  CollisionWorld w = test::defaultWorld();
  const JointVector home = w.robot().home();
  EXPECT_TRUE(w.baseFree(test::defaultBase(), home));
  EXPECT_FALSE(w.baseFree(Pose2D{0.0, -0.5, M_PI / 2}, home));  // base under the table top
  EXPECT_FALSE(w.baseFree(Pose2D{0.0, 0.0, 0.0}, home));
}

// A table against a wall (+y): the wall is an obstacle for the base and the arm, reported as
// the table; the same poses are free at a free-standing table.
TEST(CollisionWorld, TheWallBehindATableIsAnObstacle) {
  world_model::Table shallow;  // 1.6 x 0.2: the arm reaches past its far edge
  shallow.width_m = 0.2;
  world_model::Table walled = shallow;
  walled.walls = {world_model::TableEdge::PlusY};
  const Pose2D front{0.0, -0.1 - 0.45, M_PI / 2};
  const Pose2D behind{0.0, 0.1 + 0.3, -M_PI / 2};  // base 0.3 m off the far edge: in the wall
  for (bool with_wall : {false, true}) {
    CollisionWorld w(test::pr2(), with_wall ? walled : shallow);
    w.setBase(front);
    w.setTorso(0.2);
    const JointVector home = w.robot().home();
    EXPECT_TRUE(w.baseFree(front, home));
    EXPECT_EQ(w.baseFree(behind, home), !with_wall);
    const JointVector q = armAt(w, forward(0.19, 0.15, 0.10));  // TCP 5 cm past the far edge
    const CollisionReport rep = w.check(q);
    EXPECT_EQ(rep.table, with_wall) << (with_wall ? "walled" : "free-standing");
    EXPECT_TRUE(rep.object_ids.empty());
  }
}

}  // namespace
}  // namespace octoclear::motion
