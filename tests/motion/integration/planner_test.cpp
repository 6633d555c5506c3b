#include <gtest/gtest.h>

#include "../unit/motion_fixtures.h"
#include <octomap/OcTree.h>

#include "octoclear/motion/planner.h"
#include "octoclear/motion/swept_volume.h"
#include "octoclear/world_model/error.h"

namespace octoclear::motion {
namespace {

using test::box;
using test::cylinder;
using test::forward;


// The side grasp whose approach points along +y (the gripper comes from the robot's side).
Grasp facingGrasp(const world_model::MovableObject& o) {
  GraspConfig gc;
  gc.rotations = 4;
  gc.angle_offset_rad = -M_PI / 2;  // first rotation: gripper on the -y side of the object
  return generateGrasps(o, GraspFamilies::Side, gc).at(0);
}

TEST(Planner, SolvesAnOpenSpaceMotion) {
  CollisionWorld w = test::defaultWorld();
  MotionPlanner p(w);
  ArmPlanRequest req;
  req.start = w.robot().home();
  req.goal_pose_W = forward(0.19, -0.2, 0.12);
  const ArmPlanResult r = p.planArm(req);
  ASSERT_EQ(r.status, ArmPlanStatus::Solved);
  ASSERT_GE(r.path.waypoints.size(), 2u);
  EXPECT_EQ(r.path.waypoints.front(), req.start);
  EXPECT_LT((w.tcpInWorld(r.path.waypoints.back()).translation() - req.goal_pose_W->translation()).norm(), 1e-3);
  EXPECT_TRUE(w.checkPath(r.path.waypoints).free);
}

TEST(Planner, IkAskedAgainAfterTheWorldChangedIsAnsweredForTheNewWorld) {
  // The planner keeps the IK starts of a target it was asked for; asked again after an object
  // was put where its first answer puts the gripper, it must answer as a new planner does.
  CollisionWorld w = test::defaultWorld();
  MotionPlanner p(w);
  const JointVector home = w.robot().home();
  const Pose X_WT = forward(0.19, -0.25, 0.12);
  CheckOptions opts;
  const IkResult first = p.ik(X_WT, home, opts);
  ASSERT_EQ(first.status, IkStatus::Solved);
  w.addObject(box(7, 0.19, -0.25, 0.16, 0.16, 0.24));
  ASSERT_FALSE(w.isFree(first.q, opts));
  const IkResult again = p.ik(X_WT, home, opts);
  MotionPlanner fresh(w);
  const IkResult expected = fresh.ik(X_WT, home, opts);
  auto same = [](const JointVector& a, const JointVector& b) { return a.size() == b.size() && (a.size() == 0 || a == b); };
  EXPECT_EQ(again.status, expected.status);
  EXPECT_TRUE(same(again.q, expected.q));
  EXPECT_EQ(again.attempts, expected.attempts);
  EXPECT_EQ(again.rejected_by_filter, expected.rejected_by_filter);
  EXPECT_FALSE(same(again.q, first.q));
  // And back: the object gone, the first answer again.
  w.removeObject(7);
  const IkResult back = p.ik(X_WT, home, opts);
  EXPECT_TRUE(same(back.q, first.q));
  EXPECT_EQ(back.attempts, first.attempts);
}

TEST(Planner, EveryStatusCanBeProvoked) {
  CollisionWorld w = test::defaultWorld();
  MotionPlanner p(w);
  const JointVector home = w.robot().home();
  // NoIk: far out of reach
  {
    ArmPlanRequest req;
    req.start = home;
    req.goal_pose_W = forward(0.19, 1.5, 0.1);
    EXPECT_EQ(p.planArm(req).status, ArmPlanStatus::NoIk);
  }
  // GoalInCollision: a goal configuration inside the table
  IkResult under = solveIk(w.robot(), w.armBaseInWorld().inverse() * forward(0.19, -0.25, -0.02), home, IkConfig{});
  ASSERT_EQ(under.status, IkStatus::Solved);
  {
    ArmPlanRequest req;
    req.start = home;
    req.goals = {under.q};
    EXPECT_EQ(p.planArm(req).status, ArmPlanStatus::GoalInCollision);
  }
  // StartInCollision
  {
    ArmPlanRequest req;
    req.start = under.q;
    req.goals = {home};
    EXPECT_EQ(p.planArm(req).status, ArmPlanStatus::StartInCollision);
  }
  // Timeout: the goal lies at the end of a tight tunnel through a solid static map
  {
    IkResult goal = solveIk(w.robot(), w.armBaseInWorld().inverse() * forward(0.19, -0.1, 0.12), home, IkConfig{});
    ASSERT_EQ(goal.status, IkStatus::Solved);
    ArmPath at_goal;
    at_goal.waypoints = {goal.q};
    SweepConfig sc;
    sc.resolution_m = 0.02;
    sc.padding_m = 0.02;
    const world_model::VoxelSet tunnel = sweepArmPath(w, at_goal, sc);
    auto tree = std::make_shared<octomap::OcTree>(0.02);
    for (double x = -0.39; x < 0.8; x += 0.02)
      for (double y = -0.43; y < 0.3; y += 0.02)
        for (double z = 0.01; z < 0.7; z += 0.02)
          if (!tunnel.containsPoint(Vec3(x, y, z))) tree->updateNode(octomap::point3d(x, y, z), true);
    CollisionWorld cw = test::defaultWorld();
    cw.setStaticMap(tree);
    ASSERT_TRUE(cw.isFree(goal.q));
    ASSERT_TRUE(cw.isFree(home));
    PlannerConfig cfg;
    cfg.time_limit_s = 0.1;
    MotionPlanner cp(cw, cfg);
    ArmPlanRequest req;
    req.start = home;
    req.goals = {goal.q};
    EXPECT_EQ(cp.planArm(req).status, ArmPlanStatus::Timeout);
  }
  // unknown planner name and object id: misuse
  PlannerConfig bad;
  bad.planner = "NoSuchPlanner";
  EXPECT_THROW(MotionPlanner(w, bad), Error);
  ReachRequest rr;
  rr.object_id = 12345;
  EXPECT_THROW(p.reach(rr), Error);
}

TEST(Planner, OtherPlannersByName) {
  CollisionWorld w = test::defaultWorld();
  w.addObject(box(1, 0.19, -0.30, 0.30, 0.04, 0.12));  // a low wall in front: no straight line
  for (const char* name : {"RRT", "KPIECE1", "PRM"}) {
    PlannerConfig c;
    c.planner = name;
    c.time_limit_s = 2.0;
    MotionPlanner p(w, c);
    ArmPlanRequest req;
    req.start = w.robot().home();
    req.goal_pose_W = forward(0.19, -0.15, 0.20);
    const ArmPlanResult r = p.planArm(req);
    EXPECT_EQ(r.status, ArmPlanStatus::Solved) << name;
    if (r.status == ArmPlanStatus::Solved) {
      EXPECT_TRUE(w.checkPath(r.path.waypoints).free) << name;
    }
  }
}

TEST(Planner, DeterministicForASeed) {
  CollisionWorld w = test::defaultWorld();
  w.addObject(box(1, 0.19, -0.30, 0.30, 0.04, 0.12));
  ArmPlanRequest req;
  req.start = w.robot().home();
  req.goal_pose_W = forward(0.19, -0.15, 0.20);
  PlannerConfig c;
  c.seed = 99;
  MotionPlanner p1(w, c);
  const ArmPlanResult a = p1.planArm(req);
  const ArmPlanResult b = p1.planArm(req);
  ASSERT_EQ(a.status, ArmPlanStatus::Solved);
  ASSERT_EQ(a.path.waypoints.size(), b.path.waypoints.size());
  for (size_t i = 0; i < a.path.waypoints.size(); ++i) EXPECT_EQ(a.path.waypoints[i], b.path.waypoints[i]);
}

TEST(Reach, FreeTargetIsSolvedWithAnApproachAlongTheGraspAxis) {
  CollisionWorld w = test::defaultWorld();
  w.addObject(cylinder(1, 0.19, -0.15, 0.03, 0.16));
  w.addObject(cylinder(2, -0.5, 0.2, 0.03, 0.16));
  MotionPlanner p(w);
  ReachRequest rr;
  rr.object_id = 1;
  const ReachResult r = p.reach(rr);
  ASSERT_EQ(r.status, ArmPlanStatus::Solved);
  EXPECT_TRUE(r.blocking_ids.empty());
  ASSERT_TRUE(r.grasp.has_value());
  EXPECT_EQ(r.grasp->object_id, 1);
  const Pose X_end = w.tcpInWorld(r.approach_path.waypoints.back());
  EXPECT_LT((X_end.translation() - r.grasp->X_WT.translation()).norm(), 1e-3);
  // the approach is a straight line along the grasp's x axis
  const Vec3 axis = r.grasp->X_WT.linear().col(0);
  for (const auto& q : r.approach_path.waypoints) {
    const Vec3 d = w.tcpInWorld(q).translation() - r.grasp->X_WT.translation();
    EXPECT_LT((d - d.dot(axis) * axis).norm(), 2e-3);
  }
  CheckOptions o;
  o.ignore_object_ids = {1};
  EXPECT_TRUE(w.checkPath(r.fullPath().waypoints, o).free);
}

TEST(Reach, NamesTheObjectRightInFrontOfTheTarget) {
  CollisionWorld w = test::defaultWorld();
  const auto target = cylinder(1, 0.19, -0.05, 0.03, 0.16);
  w.addObject(target);
  w.addObject(cylinder(2, 0.19, -0.20, 0.035, 0.20));  // in front, on the robot's side
  w.addObject(cylinder(3, 0.60, 0.25, 0.03, 0.16));    // far away
  MotionPlanner p(w);
  ReachRequest rr;
  rr.object_id = 1;
  rr.grasps = {facingGrasp(target)};
  rr.avoid_time_s = 0.0;
  const ReachResult r = p.reach(rr);
  ASSERT_EQ(r.status, ArmPlanStatus::Blocked);
  EXPECT_EQ(r.blocking_ids, (std::vector<int>{2}));
  ASSERT_EQ(r.per_grasp.size(), 1u);
  EXPECT_EQ(r.per_grasp[0].status, ArmPlanStatus::Blocked);
  // the TAMP loop moves the blocker away: now free
  w.moveObject(2, poseFromXYZYaw(-0.6, 0.3, 0.1, 0.0));
  const ReachResult r2 = p.reach(rr);
  EXPECT_EQ(r2.status, ArmPlanStatus::Solved);
  EXPECT_TRUE(r2.blocking_ids.empty());
  // two in a row: both named
  w.moveObject(2, poseFromXYZYaw(0.19, -0.20, 0.1, 0.0));
  w.addObject(cylinder(4, 0.19, -0.33, 0.035, 0.20));
  const ReachResult r3 = p.reach(rr);
  ASSERT_EQ(r3.status, ArmPlanStatus::Blocked);
  EXPECT_EQ(r3.blocking_ids, (std::vector<int>{2, 4}));
}

TEST(Reach, PrefersTheGraspWithFewestBlockers) {
  CollisionWorld w = test::defaultWorld();
  const auto target = cylinder(1, 0.19, -0.05, 0.03, 0.16);
  w.addObject(target);
  w.addObject(cylinder(2, 0.19, -0.20, 0.035, 0.20));
  w.addObject(cylinder(4, 0.19, -0.33, 0.035, 0.20));
  w.addObject(cylinder(5, 0.05, -0.05, 0.035, 0.20));  // beside the target, -x side
  GraspConfig gc;
  gc.rotations = 4;
  gc.angle_offset_rad = -M_PI / 2;
  std::vector<Grasp> all = generateGrasps(target, GraspFamilies::Side, gc);
  // grasp 0: from -y (through 2 and 4); grasp 3: from -x side... pick the one from -x
  std::vector<Grasp> cands = {all[0]};
  for (const auto& g : all)
    if (g.X_WT.linear().col(0).x() > 0.9) cands.push_back(g);  // approach along +x: from the -x side
  ASSERT_EQ(cands.size(), 2u);
  MotionPlanner p(w);
  ReachRequest rr;
  rr.object_id = 1;
  rr.grasps = cands;
  rr.avoid_time_s = 0.0;
  const ReachResult r = p.reach(rr);
  ASSERT_TRUE(r.status == ArmPlanStatus::Blocked || r.status == ArmPlanStatus::Solved);
  ASSERT_EQ(r.per_grasp.size(), 2u);
  if (r.per_grasp[1].status == ArmPlanStatus::Blocked || r.per_grasp[1].status == ArmPlanStatus::Solved) {
    EXPECT_LE(r.blocking_ids.size(), r.per_grasp[0].blocking_ids.size());
    EXPECT_LE(r.blocking_ids.size(), r.per_grasp[1].blocking_ids.size());
  }
  EXPECT_EQ(r.per_grasp[0].blocking_ids, (std::vector<int>{2, 4}));
}

TEST(Place, CarriesTheHeldObjectAndReportsWhatItHits) {
  CollisionWorld w = test::defaultWorld();
  w.addObject(cylinder(1, 0.19, -0.15, 0.03, 0.16));
  MotionPlanner p(w);
  ReachRequest rr;
  rr.object_id = 1;
  const ReachResult r = p.reach(rr);
  ASSERT_EQ(r.status, ArmPlanStatus::Solved);
  const JointVector q_grasp = r.approach_path.waypoints.back();
  w.attachObject(1, q_grasp);
  PlaceRequest pr;
  pr.start = q_grasp;
  pr.X_WO_goal = poseFromXYZYaw(0.40, -0.10, 0.08, 0.0);
  const PlaceResult res = p.place(pr);
  ASSERT_EQ(res.status, ArmPlanStatus::Solved);
  const Pose X_end = w.tcpInWorld(res.fullPath().waypoints.back()) * w.heldObject()->X_TO;
  EXPECT_LT((X_end.translation() - pr.X_WO_goal.translation()).norm(), 2e-3);
  // an object standing at the put-down spot is reported as a blocker
  w.addObject(cylinder(7, 0.40, -0.10, 0.03, 0.16));
  pr.avoid_time_s = 0.0;
  const PlaceResult res2 = p.place(pr);
  EXPECT_EQ(res2.status, ArmPlanStatus::Blocked);
  EXPECT_NE(std::find(res2.blocking_ids.begin(), res2.blocking_ids.end(), 7), res2.blocking_ids.end());
  w.removeObject(7);
  w.detachObject(res.fullPath().waypoints.back());
  EXPECT_THROW(p.place(pr), Error);
}

TEST(BasePlanner, DrivesAroundTheTable) {
  CollisionWorld w = test::defaultWorld();
  MotionPlanner p(w);
  BasePlanRequest req;
  req.start = test::defaultBase();
  req.goal = Pose2D{0.0, 0.85, -M_PI / 2};  // the other side
  req.arm = w.robot().home();
  const BasePlanResult r = p.planBase(req);
  ASSERT_EQ(r.status, ArmPlanStatus::Solved);
  ASSERT_GE(r.path.size(), 3u);  // not straight through the table
  for (const auto& b : r.path) EXPECT_TRUE(w.baseFree(b, req.arm));
  req.goal = Pose2D{0.0, 0.0, 0.0};
  EXPECT_EQ(p.planBase(req).status, ArmPlanStatus::GoalInCollision);
}

// A yaw of exactly pi (the base facing -x from the +x edge) is outside what OMPL's SO(2)
// bounds accept; without normalising it, RRTConnect waited for goal samples until the
// wall-clock cap and the move came back as a timeout.
TEST(BasePlanner, GoalYawOfPiIsPlanned) {
  CollisionWorld w = test::defaultWorld();
  PlannerConfig pc;
  pc.time_limit_s = 0.3;
  MotionPlanner p(w, pc);
  BasePlanRequest req;
  req.start = test::defaultBase();
  const double x_edge = 0.5 * w.table().length_m + 0.45;
  req.goal = Pose2D{x_edge, 0.0, M_PI};
  req.arm = w.robot().home();
  ASSERT_TRUE(w.baseFree(req.goal, req.arm));
  const BasePlanResult r = p.planBase(req);
  ASSERT_EQ(r.status, ArmPlanStatus::Solved);
  EXPECT_FALSE(r.time_capped);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_NEAR(r.path.back().x, req.goal.x, 1e-9);
  EXPECT_NEAR(std::abs(wrapAngle(r.path.back().yaw - M_PI)), 0.0, 1e-9);
}

// With a wall along the far edge the far side cannot be reached, and the base keeps in front
// of the wall on its way to an end of the table.
TEST(BasePlanner, KeepsInFrontOfTheWall) {
  world_model::Table t;
  t.walls = {world_model::TableEdge::PlusY};
  CollisionWorld w(test::pr2(), t);
  w.setBase(test::defaultBase());
  w.setTorso(0.2);
  MotionPlanner p(w);
  BasePlanRequest req;
  req.start = test::defaultBase();
  req.arm = w.robot().home();
  req.goal = Pose2D{0.0, 0.85, -M_PI / 2};
  EXPECT_EQ(p.planBase(req).status, ArmPlanStatus::GoalInCollision);
  req.goal = Pose2D{0.5 * t.length_m + 0.45, 0.0, M_PI};
  const BasePlanResult r = p.planBase(req);
  ASSERT_EQ(r.status, ArmPlanStatus::Solved);
  for (const auto& b : r.path) {
    EXPECT_TRUE(w.baseFree(b, req.arm));
    EXPECT_LT(b.y, 0.5 * t.width_m);
  }
}

// A grasp the arm reaches only at the edge of its workspace (cramped in front of the robot, or
// stretched out to the side) can close on the object but not lift it. With
// ReachRequest::lift_m such a grasp is NoIk; the same grasp alone, without lift_m, is Solved
// and its end configuration indeed cannot follow a line straight up.
TEST(Reach, AGraspThatCannotLiftIsNoPick) {
  CollisionWorld w = test::defaultWorld();
  w.addObject(cylinder(1, 0.19, -0.15, 0.03, 0.16));
  MotionPlanner p(w);
  CheckOptions none;
  none.movable_objects = false;
  int rejected = 0, kept = 0;
  // Found by a scan of the table: the cramped spots just in front of the robot and the far
  // right end have grasps that close but cannot lift; the others lift.
  for (double x : {0.0, 0.3, 0.6})
    for (double y : {-0.35, -0.3, 0.0, 0.2}) {
      w.moveObject(1, poseFromXYZYaw(x, y, 0.08, 0.0));
      ReachRequest rr;
      rr.object_id = 1;
      rr.avoid_time_s = 0.0;
      rr.stop_at_first_free = false;
      const ReachResult plain = p.reach(rr);
      rr.lift_m = 0.10;
      const ReachResult lifted = p.reach(rr);
      ASSERT_EQ(plain.per_grasp.size(), lifted.per_grasp.size());
      for (std::size_t gi = 0; gi < plain.per_grasp.size(); ++gi) {
        if (plain.per_grasp[gi].status != ArmPlanStatus::Solved) continue;
        if (lifted.per_grasp[gi].status == ArmPlanStatus::Solved) {
          ++kept;
          continue;
        }
        ASSERT_EQ(lifted.per_grasp[gi].status, ArmPlanStatus::NoIk) << x << ", " << y << " grasp " << gi;
        ReachRequest one;
        one.object_id = 1;
        one.avoid_time_s = 0.0;
        one.grasps = {plain.per_grasp[gi].grasp};
        const ReachResult r = p.reach(one);
        ASSERT_EQ(r.status, ArmPlanStatus::Solved);
        const JointVector q = r.fullPath().waypoints.back();
        Pose X_up = w.tcpInWorld(q);
        X_up.translation().z() += 0.10;
        EXPECT_NE(p.planLinear(q, X_up, none).status, ArmPlanStatus::Solved) << x << ", " << y << " grasp " << gi;
        ++rejected;
      }
    }
  EXPECT_GE(rejected, 1) << "no grasp at the edge of the workspace that cannot lift";
  EXPECT_GE(kept, 10) << "grasps that can lift are kept";
}

}  // namespace
}  // namespace octoclear::motion
