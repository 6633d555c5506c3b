// Put-down candidates: free grid points in the paper's region order, roomy ones (space for the
// gripper around the object) before cramped ones.
#include <gtest/gtest.h>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/pose_generation.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

std::vector<PutDownCandidate> candidates(const world_model::Scene& s, double roomy_gap_m) {
  PointArmMotion motion(s);
  WorldState w = initialWorldState(s, motion);
  w.held_id = 1;
  CandidateQuery q;
  q.max_refinements = 0;  // the 4 x 4 grid only: a known, small set of points
  q.max_candidates = 100;
  q.roomy_gap_m = roomy_gap_m;
  return putDownCandidates(s, w, 1, s.robot.base, motion, q);
}

TEST(PutDownCandidates, RoomyPointsComeBeforeCrampedOnes) {
  auto s = test::emptyScene();
  test::addCylinder(s, 1, 0.0, -0.25);  // the held object (its own footprint is ignored)
  const auto plain = candidates(s, 0.0);
  ASSERT_GE(plain.size(), 4u);
  for (const auto& c : plain) EXPECT_TRUE(c.roomy);
  // A neighbour 2 cm from the first point: still free (gap 1 cm) but not roomy (5 cm).
  const Vec3 p = plain.front().X_WO.translation();
  test::addCylinder(s, 2, p.x() + 0.03 + 0.03 + 0.02, p.y());
  const auto off = candidates(s, 0.0);
  ASSERT_FALSE(off.empty());
  EXPECT_LT((off.front().X_WO.translation() - p).norm(), 1e-9) << "without the roomy rule the order is the paper's";
  const auto on = candidates(s, 0.05);
  ASSERT_EQ(on.size(), off.size());
  EXPECT_GT((on.front().X_WO.translation() - p).norm(), 1e-9);
  // Within its region the cramped point comes after every roomy one of that region.
  bool seen_cramped = false;
  for (const auto& c : on) {
    if (c.needs_base_move != plain.front().needs_base_move) continue;
    if (!c.roomy) {
      EXPECT_LT((c.X_WO.translation() - p).norm(), 1e-9);
      seen_cramped = true;
    } else {
      EXPECT_FALSE(seen_cramped) << "a roomy point after a cramped one";
    }
  }
  EXPECT_TRUE(seen_cramped);
}

// Base poses never stand at a walled edge: a point near the far edge of a table against a wall
// is reached from the front (or an end), not from behind.
TEST(BasePoses, NeverAtAWalledEdge) {
  auto s = test::emptyScene();
  PointArmMotion motion(s);
  const Vec2 far(0.0, 0.30);  // 5 cm from the +y edge
  const auto open = basePosesFor(s.table, s.robot.base, far, motion);
  ASSERT_FALSE(open.empty());
  EXPECT_GT(open.front().y, 0.35) << "a free-standing table is reached from the nearest edge";
  s.table.walls = {world_model::TableEdge::PlusY};
  const auto walled = basePosesFor(s.table, s.robot.base, far, motion);
  ASSERT_FALSE(walled.empty());
  for (const auto& b : walled) EXPECT_LT(b.y, 0.35) << b.x << ", " << b.y;
  // From an end of the table the base keeps the standoff from the wall behind it (a base at the
  // corner would stand in the wall).
  int from_the_end = 0;
  for (const auto& b : basePosesFor(s.table, s.robot.base, Vec2(0.55, 0.30), motion)) {
    if (std::abs(b.yaw - M_PI) > 1e-9) continue;
    ++from_the_end;
    EXPECT_LE(b.y, 0.35 - (std::abs(s.robot.base.y) - 0.35) + 1e-9);
  }
  EXPECT_EQ(from_the_end, 1);
  s.table.walls = {world_model::TableEdge::PlusY, world_model::TableEdge::MinusX, world_model::TableEdge::PlusX};
  const auto front_only = basePosesFor(s.table, s.robot.base, Vec2(0.55, 0.0), motion);
  ASSERT_FALSE(front_only.empty());
  for (const auto& b : front_only) {
    EXPECT_NEAR(b.y, s.robot.base.y, 1e-12) << "only the front is open";
    EXPECT_NEAR(b.yaw, M_PI / 2, 1e-12);
  }
}

// Table::base_edges confines the base to the listed edges (the paper's robot works along one
// long side): a point near the far edge or an end gets base poses on the front only, and the
// grasp candidates keep the home side; without the list every open edge is used as before.
TEST(BasePoses, OnlyOffTheListedBaseEdges) {
  auto s = test::emptyScene();
  PointArmMotion motion(s);
  const Vec2 far(0.0, 0.30), end(0.55, 0.0);
  const auto all_far = basePosesFor(s.table, s.robot.base, far, motion);
  ASSERT_FALSE(all_far.empty());
  EXPECT_GT(all_far.front().y, 0.35) << "without base_edges the far edge is used";
  bool end_used = false;
  for (const auto& b : basePosesFor(s.table, s.robot.base, end, motion)) end_used |= std::abs(b.yaw - M_PI) < 1e-9;
  EXPECT_TRUE(end_used) << "without base_edges the +x end is used";

  s.table.base_edges = {world_model::TableEdge::MinusY};
  for (const Vec2& p : {far, end, Vec2(-0.5, 0.2), Vec2(0.3, -0.2)}) {
    const auto bases = basePosesFor(s.table, s.robot.base, p, motion);
    for (const auto& b : bases) {
      EXPECT_NEAR(b.y, s.robot.base.y, 1e-12) << "a base off another edge, for (" << p.x() << ", " << p.y() << ")";
      EXPECT_NEAR(b.yaw, M_PI / 2, 1e-12);
    }
    for (const auto& b : graspBaseCandidates(s.table, s.robot.base, Vec3(p.x(), p.y(), 0.05), motion)) {
      EXPECT_NEAR(b.y, s.robot.base.y, 1e-12);
      EXPECT_NEAR(b.yaw, M_PI / 2, 1e-12);
    }
  }
  // The front along its whole length: a point at the +x end is reached from a base moved along it.
  const auto along = basePosesFor(s.table, s.robot.base, end, motion);
  ASSERT_EQ(along.size(), 1u);
  EXPECT_NEAR(along.front().x, end.x(), 1e-12);

  // Two long sides listed: the far edge is back, the ends stay shut.
  s.table.base_edges = {world_model::TableEdge::MinusY, world_model::TableEdge::PlusY};
  const auto two = basePosesFor(s.table, s.robot.base, far, motion);
  ASSERT_FALSE(two.empty());
  EXPECT_GT(two.front().y, 0.35);
  for (const auto& b : basePosesFor(s.table, s.robot.base, end, motion)) EXPECT_GT(std::abs(b.y), 0.35);
}

// The point arm treats walls as fixed: no base route behind a walled table, no grasp whose path
// runs into the wall, and its path checks report the wall.
TEST(PointArmWalls, NoRouteBehindTheWallNoGraspThroughIt) {
  auto s = test::emptyScene();
  test::addCylinder(s, 1, 0.0, 0.30);  // 2 cm of table behind it, then the wall
  WorldState w0;
  {
    PointArmMotion free_standing(s);
    w0 = initialWorldState(s, free_standing);
    EXPECT_EQ(free_standing.moveBase(w0, Pose2D{0.0, 0.8, -M_PI / 2}).status, MotionStatus::Ok);
  }
  s.table.walls = {world_model::TableEdge::PlusY};
  PointArmMotion motion(s);
  const WorldState w = initialWorldState(s, motion);
  EXPECT_NE(motion.moveBase(w, Pose2D{0.0, 0.8, -M_PI / 2}).status, MotionStatus::Ok);
  const BaseMoveResult end = motion.moveBase(w, Pose2D{0.6 + 0.45, 0.0, M_PI});
  ASSERT_EQ(end.status, MotionStatus::Ok);
  for (const auto& b : end.trajectory.waypoints) EXPECT_LT(b.y, 0.35);
  // Every grasp whose pre-grasp lies beyond the object, in the wall, is dropped.
  const auto grasps = motion.grasps(*s.findObject(1), GraspSet::Side);
  MotionQuery q;
  const MotionResult r = motion.reach(w, 1, grasps, q);
  ASSERT_EQ(r.status, MotionStatus::Ok);
  EXPECT_FALSE(motion.checkArmPath(w, r.trajectory).hits_static);
  int into_wall = 0;
  for (const auto& g : grasps) {
    const MotionResult one = motion.reach(w, 1, {g}, q);
    const Pose X_WG = s.findObject(1)->X_WO * g.X_OG;
    const Vec3 pre = X_WG.translation() - motion.config().approach_m * X_WG.linear().col(0);
    if (pre.y() + motion.config().gripper_radius_m > 0.35) {
      ++into_wall;
      EXPECT_EQ(one.status, MotionStatus::Unreachable) << "grasp " << g.index;
    }
  }
  EXPECT_GE(into_wall, 1);
}

}  // namespace
}  // namespace octoclear::tamp
