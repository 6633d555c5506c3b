// Determinism of every planning call: OMPL is ended by work done (validity checks), not by the
// wall clock, so the same world and seed give identical paths in one process, from a fresh
// world, and whatever the wall-clock cap (as long as the cap does not end the call).
#include <gtest/gtest.h>

#include "../unit/motion_fixtures.h"

#include "octoclear/motion/planner.h"
#include "octoclear/world_model/error.h"

namespace octoclear::motion {
namespace {

using test::box;
using test::cylinder;
using test::forward;


void expectSamePath(const ArmPath& a, const ArmPath& b) {
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]) << "waypoint " << i;
}

// A wall in front of the robot between home and the goal: the direct and the ready-pose
// segments collide, so OMPL has to search.
CollisionWorld walledWorld() {
  CollisionWorld w = test::defaultWorld();
  w.addObject(box(1, 0.19, -0.30, 0.30, 0.04, 0.12));
  w.addObject(box(2, -0.15, -0.22, 0.04, 0.20, 0.25));
  return w;
}

ArmPlanRequest walledRequest(const CollisionWorld& w) {
  ArmPlanRequest req;
  req.start = w.robot().home();
  req.goal_pose_W = forward(0.19, -0.15, 0.20);
  return req;
}

TEST(Determinism, ArmPlanIsIdenticalTwiceAndFromAFreshWorld) {
  PlannerConfig c;
  c.seed = 5;
  CollisionWorld w1 = walledWorld();
  MotionPlanner p1(w1, c);
  const ArmPlanResult a = p1.planArm(walledRequest(w1));
  const ArmPlanResult b = p1.planArm(walledRequest(w1));
  ASSERT_EQ(a.status, ArmPlanStatus::Solved);
  EXPECT_FALSE(a.time_capped);
  EXPECT_GT(a.validity_checks, 0);
  EXPECT_EQ(a.validity_checks, b.validity_checks);
  expectSamePath(a.path, b.path);
  // a fresh world and planner, with a far larger wall-clock cap: the same work, the same path
  CollisionWorld w2 = walledWorld();
  PlannerConfig c2 = c;
  c2.wall_cap_factor = 1000.0;
  MotionPlanner p2(w2, c2);
  const ArmPlanResult d = p2.planArm(walledRequest(w2));
  EXPECT_EQ(d.validity_checks, a.validity_checks);
  expectSamePath(a.path, d.path);
  EXPECT_TRUE(w2.checkPath(d.path.waypoints).free);
}

TEST(Determinism, TheWorkLimitEndsACallDeterministically) {
  CollisionWorld w = walledWorld();
  MotionPlanner free_run(w);
  const ArmPlanResult full = free_run.planArm(walledRequest(w));
  ASSERT_EQ(full.status, ArmPlanStatus::Solved);
  ASSERT_GT(full.path.waypoints.size(), 2u) << "the wall should force a search";
  // The search alone needs more than this many checks: stop it there.
  PlannerConfig c;
  c.max_checks = full.validity_checks / 20;
  c.wall_cap_factor = 1000.0;  // the work limit, not the clock, must end the call
  MotionPlanner p(w, c);
  const ArmPlanResult a = p.planArm(walledRequest(w));
  ASSERT_EQ(a.status, ArmPlanStatus::Timeout) << full.validity_checks << " checks for the full plan";
  EXPECT_FALSE(a.time_capped);
  EXPECT_GE(a.validity_checks, c.max_checks);
  EXPECT_LT(a.validity_checks, full.validity_checks);
  const ArmPlanResult b = p.planArm(walledRequest(w));
  EXPECT_EQ(b.status, ArmPlanStatus::Timeout);
  EXPECT_EQ(a.validity_checks, b.validity_checks);
  PlannerConfig bad;
  bad.max_checks = -1;
  EXPECT_THROW(MotionPlanner(w, bad), Error);
  bad.max_checks = 0;
  bad.checks_per_second = 0.0;
  EXPECT_THROW(MotionPlanner(w, bad), Error);
}

CollisionWorld clutteredWorld() {
  CollisionWorld w = test::defaultWorld();
  w.addObject(cylinder(1, 0.19, -0.05, 0.03, 0.16));  // target
  w.addObject(cylinder(2, 0.19, -0.20, 0.035, 0.20));
  w.addObject(cylinder(3, 0.06, -0.12, 0.035, 0.20));
  w.addObject(cylinder(4, 0.32, -0.12, 0.035, 0.20));
  w.addObject(cylinder(5, 0.30, 0.08, 0.035, 0.20));
  return w;
}

TEST(Determinism, ReachWithAvoidPlanningIsIdentical) {
  PlannerConfig c;
  c.seed = 3;
  ReachRequest rr;
  rr.object_id = 1;
  rr.paths_per_grasp = 2;
  rr.avoid_time_s = 0.05;
  rr.stop_at_first_free = false;
  CollisionWorld w1 = clutteredWorld();
  MotionPlanner p1(w1, c);
  const ReachResult a = p1.reach(rr);
  const ReachResult b = p1.reach(rr);
  CollisionWorld w2 = clutteredWorld();
  MotionPlanner p2(w2, c);
  const ReachResult d = p2.reach(rr);
  ASSERT_TRUE(a.status == ArmPlanStatus::Solved || a.status == ArmPlanStatus::Blocked) << toString(a.status);
  EXPECT_FALSE(a.time_capped);
  for (const ReachResult* r : {&b, &d}) {
    EXPECT_EQ(r->status, a.status);
    EXPECT_EQ(r->blocking_ids, a.blocking_ids);
    EXPECT_EQ(r->validity_checks, a.validity_checks);
    EXPECT_EQ(r->motion_planner_calls, a.motion_planner_calls);
    expectSamePath(r->fullPath(), a.fullPath());
    ASSERT_EQ(r->per_grasp.size(), a.per_grasp.size());
    for (size_t i = 0; i < a.per_grasp.size(); ++i) {
      EXPECT_EQ(r->per_grasp[i].status, a.per_grasp[i].status);
      EXPECT_EQ(r->per_grasp[i].blocking_ids, a.per_grasp[i].blocking_ids);
      EXPECT_EQ(r->per_grasp[i].path_length, a.per_grasp[i].path_length);
    }
  }
}

TEST(Determinism, PlaceAndBasePlanAreIdentical) {
  auto run = [](PlaceResult& place, BasePlanResult& base) {
    CollisionWorld w = test::defaultWorld();
    w.addObject(cylinder(1, 0.19, -0.15, 0.03, 0.16));
    w.addObject(cylinder(2, 0.40, -0.02, 0.035, 0.20));
    w.addObject(cylinder(3, 0.30, -0.22, 0.035, 0.20));
    MotionPlanner p(w);
    ReachRequest rr;
    rr.object_id = 1;
    const ReachResult r = p.reach(rr);
    ASSERT_EQ(r.status, ArmPlanStatus::Solved);
    const JointVector q = r.approach_path.waypoints.back();
    w.attachObject(1, q);
    PlaceRequest pr;
    pr.start = q;
    pr.X_WO_goal = poseFromXYZYaw(0.40, -0.14, 0.08, 0.0);
    pr.avoid_time_s = 0.05;
    place = p.place(pr);
    w.detachObject(q);
    BasePlanRequest br;
    br.start = test::defaultBase();
    br.goal = Pose2D{0.0, 0.85, -M_PI / 2};
    br.arm = w.robot().home();
    base = p.planBase(br);
  };
  PlaceResult pa, pb;
  BasePlanResult ba, bb;
  run(pa, ba);
  run(pb, bb);
  ASSERT_TRUE(pa.status == ArmPlanStatus::Solved || pa.status == ArmPlanStatus::Blocked) << toString(pa.status);
  EXPECT_EQ(pa.status, pb.status);
  EXPECT_EQ(pa.blocking_ids, pb.blocking_ids);
  EXPECT_EQ(pa.validity_checks, pb.validity_checks);
  EXPECT_TRUE(pa.X_WO.isApprox(pb.X_WO, 0.0));
  expectSamePath(pa.fullPath(), pb.fullPath());
  ASSERT_EQ(ba.status, ArmPlanStatus::Solved);
  EXPECT_FALSE(ba.time_capped);
  EXPECT_GT(ba.validity_checks, 0);
  EXPECT_EQ(ba.validity_checks, bb.validity_checks);
  ASSERT_EQ(ba.path.size(), bb.path.size());
  for (size_t i = 0; i < ba.path.size(); ++i) {
    EXPECT_EQ(ba.path[i].x, bb.path[i].x);
    EXPECT_EQ(ba.path[i].y, bb.path[i].y);
    EXPECT_EQ(ba.path[i].yaw, bb.path[i].yaw);
  }
}

}  // namespace
}  // namespace octoclear::motion

namespace octoclear::motion {
namespace {

// A put-down behind a tall object: the ordinary carry (5 cm lift, 5 cm pre-place) swings the
// held object through it; the high carry lifts it over and descends vertically.
TEST(PlaceHighCarry, LiftsOverATallNeighbourAndDescendsVertically) {
  CollisionWorld w = test::defaultWorld();
  w.addObject(cylinder(1, 0.19, -0.15, 0.03, 0.16));
  MotionPlanner p(w);
  ReachRequest rr;
  rr.object_id = 1;
  const ReachResult r = p.reach(rr);
  ASSERT_EQ(r.status, ArmPlanStatus::Solved);
  const JointVector q = r.approach_path.waypoints.back();
  w.attachObject(1, q);
  w.addObject(cylinder(2, 0.31, -0.04, 0.035, 0.10));  // beside the way from the grasp to the put-down, low
  w.addObject(cylinder(3, 0.50, -0.25, 0.035, 0.10));
  PlaceRequest pr;
  pr.start = q;
  pr.X_WO_goal = poseFromXYZYaw(0.42, -0.10, 0.08, 0.0);
  pr.avoid_time_s = 0.0;
  pr.high_carry = false;
  const PlaceResult low = p.place(pr);
  pr.high_carry = true;
  const PlaceResult high = p.place(pr);
  ASSERT_EQ(high.status, ArmPlanStatus::Solved) << "low carry: " << toString(low.status);
  EXPECT_TRUE(w.checkPath(high.fullPath().waypoints).free);
  const Pose X_end = w.tcpInWorld(high.fullPath().waypoints.back()) * w.heldObject()->X_TO;
  EXPECT_LT((X_end.translation() - pr.X_WO_goal.translation()).norm(), 2e-3);
  if (low.status == ArmPlanStatus::Blocked) {
    // the high carry went over: the held object's bottom cleared the 10 cm objects
    double max_bottom = -1.0;
    for (const auto& qq : high.fullPath().waypoints)
      max_bottom = std::max(max_bottom, (w.tcpInWorld(qq) * w.heldObject()->X_TO).translation().z() - 0.08);
    EXPECT_GE(max_bottom, 0.10 + 0.03 - 1e-3);
    // and came down vertically onto the put-down
    const Vec3 a = w.tcpInWorld(high.descent_path.waypoints.front()).translation();
    const Vec3 b = w.tcpInWorld(high.descent_path.waypoints.back()).translation();
    EXPECT_LT(std::hypot(a.x() - b.x(), a.y() - b.y()), 2e-3);
    EXPECT_GT(a.z() - b.z(), 0.05);
  }
}

}  // namespace
}  // namespace octoclear::motion
