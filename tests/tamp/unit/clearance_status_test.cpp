// Every outcome of the loop is a status with its reason; the loop with a scripted motion level
// (the point arm with some answers overridden); determinism; plan.json round trip.
#include <gtest/gtest.h>

#include <set>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/plan_rules.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/error.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

/// The point arm with scripted answers: objects it cannot grasp, a put-down that is always
/// blocked, and a log of the queries.
class ScriptedMotion : public PointArmMotion {
 public:
  using PointArmMotion::PointArmMotion;
  std::set<int> ungraspable;
  bool places_blocked = false;
  std::optional<Pose2D> only_base;  ///< reaches only from this base pose
  std::vector<int> reached;
  MotionResult reach(const WorldState& s, int id, const std::vector<GraspCandidate>& g, const MotionQuery& q) override {
    reached.push_back(id);
    if (ungraspable.count(id) || (only_base && !(s.base == *only_base))) {
      MotionResult r;
      r.status = MotionStatus::Unreachable;
      r.message = "scripted: no IK";
      return r;
    }
    return PointArmMotion::reach(s, id, g, q);
  }
  MotionResult place(const WorldState& s, const Pose& X, const MotionQuery& q) override {
    MotionResult r = PointArmMotion::place(s, X, q);
    if (places_blocked) {
      r.status = MotionStatus::Blocked;
      r.blockers = {7};
    }
    return r;
  }
};

/// Plans, and sends every plan through the validator (a failed run's prefix without the goal).
PlanResult run(const world_model::Scene& s, MotionInterface& m, TampConfig cfg = {}) {
  auto tp = makeEmbeddedTaskPlanner();
  PlanResult r = planClearance(s, cfg, m, *tp);
  PointArmMotion geometry(s);
  ValidatorConfig vc;
  vc.require_goal = r.success();
  if (cfg.goal_region) vc.goal_region = &*cfg.goal_region;
  const ValidationReport rep = validatePlan(s, planFromJson(planToJson(r)), geometry, vc);
  EXPECT_TRUE(rep.valid) << rep.summary();
  return r;
}

TEST(ClearanceStatus, TargetUnreachable) {
  const auto s = test::oneBlockerScene();
  ScriptedMotion m(s);
  m.ungraspable = {1};
  m.only_base = s.robot.base;
  const PlanResult r = run(s, m);
  EXPECT_EQ(r.status, PlanStatus::TargetUnreachable);
  EXPECT_NE(r.reason.find("OBJECT1"), std::string::npos) << r.reason;
}

TEST(ClearanceStatus, TargetOutOfReachOfEveryBasePose) {
  auto s = test::oneBlockerScene();
  PointArmConfig short_arm;
  short_arm.reach_m = 0.3;  // reaches nothing on the table from any edge
  PointArmMotion m(s, short_arm);
  const PlanResult r = run(s, m);
  EXPECT_EQ(r.status, PlanStatus::TargetUnreachable) << r.reason;
}

TEST(ClearanceStatus, AnUngraspableObstacleIsAvoidedFromAnotherSide) {
  // 36 cannot be grasped: it stays, and the target is grasped from the far side of the table.
  const auto s = test::oneBlockerScene();
  ScriptedMotion m(s);
  m.ungraspable = {36};
  const PlanResult r = run(s, m);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  for (const auto& a : r.actions) EXPECT_NE(a.object_id, 36);
  EXPECT_GT(r.actions.back().base.y, 0.0);  // standing at the +y edge
  PointArmMotion g(s);
  const auto rep = validatePlan(s, planFromJson(planToJson(r)), g);
  EXPECT_TRUE(rep.valid) << rep.summary();
}

TEST(ClearanceStatus, ObstacleUnreachable) {
  const auto s = test::oneBlockerScene();
  ScriptedMotion m(s);
  m.ungraspable = {36};
  m.only_base = s.robot.base;
  const PlanResult r = run(s, m);
  // 36 stays; every path to 1 runs through it, so the target cannot be reached.
  EXPECT_EQ(r.status, PlanStatus::ObstacleUnreachable);
  EXPECT_NE(r.reason.find("without moving OBJECT36"), std::string::npos) << r.reason;
  // The verified prefix is kept and valid as far as it goes.
  PointArmMotion g(s);
  ValidatorConfig vc;
  vc.require_goal = false;
  EXPECT_TRUE(validatePlan(s, planFromJson(planToJson(r)), g, vc).valid);
}

TEST(ClearanceStatus, AnUngraspableObstacleIsWorkedAround) {
  // Object 3 blocks 2 (which blocks the target) but cannot be grasped: the loop keeps 3 where
  // it is and looks for another way to the target; here the chain is straight, so none.
  const auto s = test::chainScene();
  ScriptedMotion m(s);
  m.ungraspable = {3};
  m.only_base = s.robot.base;
  const PlanResult r = run(s, m);
  EXPECT_EQ(r.status, PlanStatus::ObstacleUnreachable) << r.reason;
  bool learned = false;
  for (const auto& rr : r.rounds)
    for (const auto& f : rr.learned) learned |= f == "unmovable OBJECT3";
  EXPECT_TRUE(learned);
}

TEST(ClearanceStatus, NoClearanceLocation) {
  const auto s = test::oneBlockerScene();
  ScriptedMotion m(s);
  m.places_blocked = true;
  const PlanResult r = run(s, m);
  EXPECT_EQ(r.status, PlanStatus::NoClearanceLocation);
  // Every put-down is blocked: the blockers of 36's put-downs are learned and cleared first,
  // until an object's put-downs cannot be had at all; that object is not picked up, so the
  // robot is never left holding it.
  EXPECT_NE(r.reason.find("was not picked up"), std::string::npos) << r.reason;
  for (const auto& a : r.actions) EXPECT_NE(a.kind, ActionKind::PickUp) << "picked " << a.object_id;
}

TEST(ClearanceStatus, BudgetExhausted) {
  const auto s = test::oneBlockerScene();
  PointArmMotion m(s);
  TampConfig cfg;
  cfg.time_budget_s = 0.0;
  const PlanResult r = run(s, m, cfg);
  EXPECT_EQ(r.status, PlanStatus::Timeout);  // the wall-clock cap, not the motion budget
  EXPECT_TRUE(r.time_capped);
  PointArmMotion m2(s);
  TampConfig calls;
  calls.max_motion_calls = 1;  // the target's reach only
  const PlanResult c = run(s, m2, calls);
  EXPECT_EQ(c.status, PlanStatus::BudgetExhausted);
  EXPECT_FALSE(c.time_capped);
  EXPECT_EQ(c.stats.motion_planner_calls, 1);
}

TEST(ClearanceStatus, ReplanLimit) {
  const auto s = test::oneBlockerScene();
  PointArmMotion m(s);
  TampConfig cfg;
  cfg.max_replans = 0;  // the first plan is blocked, and no second round is allowed
  const PlanResult r = run(s, m, cfg);
  EXPECT_EQ(r.status, PlanStatus::ReplanLimit);
  EXPECT_EQ(r.stats.task_planner_calls, 1);
}

TEST(ClearanceStatus, BadInputThrows) {
  auto s = test::oneBlockerScene();
  PointArmMotion m(s);
  TampConfig cfg;
  cfg.target_id = 99;
  EXPECT_THROW(run(s, m, cfg), Error);
  s.target_id.reset();
  PointArmMotion m2(s);
  EXPECT_THROW(run(s, m2), Error);
  EXPECT_THROW(methodFromString("fast"), Error);
  EXPECT_THROW(graspSetFromString("under"), Error);
}

TEST(ClearanceLoop, LearnsFromTheBlockingReportAndKeepsTheVerifiedPrefix) {
  const auto s = test::chainScene();
  ScriptedMotion m(s);
  TampConfig cfg;
  cfg.method = Method::Ngr;
  cfg.compact_base_moves = false;  // keep the idle base move of round 0 to see the prefix
  const PlanResult r = run(s, m, cfg);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  // Round 0: PICKUP 1 blocked by 2 and 3; the NGR probe of 2's path finds 3 in its way.
  ASSERT_GE(r.rounds.size(), 2u);
  EXPECT_EQ(r.rounds[0].outcome, "PICKUP OBJECT1 blocked by OBJECT2 OBJECT3");
  const auto& learned = r.rounds[0].learned;
  auto has = [&](const std::string& f) { return std::find(learned.begin(), learned.end(), f) != learned.end(); };
  EXPECT_TRUE(has("(obstacle OBJECT2)"));
  EXPECT_TRUE(has("(obstructs OBJECT2 LARM_MP_OBJECT1 OBJECT1)"));
  EXPECT_TRUE(has("(isClearanceLocation TABLE1_LOC2 OBJECT2 OBJECT1)"));
  EXPECT_TRUE(has("(obstructs OBJECT3 LARM_MP_OBJECT2 OBJECT2)"));
  // The prefix verified in round 0 (the first base move) opens the final plan.
  EXPECT_EQ(r.actions.front().round, 0);
  EXPECT_EQ(r.actions.front().name, "MOVEBASE");
  for (std::size_t i = 1; i < r.actions.size(); ++i) EXPECT_GE(r.actions[i].round, r.actions[i - 1].round);
  // Queries: the target, then the probe of object 2, then picks.
  ASSERT_GE(m.reached.size(), 2u);
  EXPECT_EQ(m.reached[0], 1);
  EXPECT_EQ(m.reached[1], 2);
}

TEST(ClearanceLoop, SrivastavaLearnsObstructionsButNoObstacles) {
  const auto s = test::oneBlockerScene();
  PointArmMotion m(s);
  TampConfig cfg;
  cfg.method = Method::Srivastava;
  const PlanResult r = run(s, m, cfg);
  ASSERT_EQ(r.status, PlanStatus::Success);
  EXPECT_EQ(r.rounds[0].learned, (std::vector<std::string>{"(obstructs OBJECT36 LARM_MP_OBJECT1 OBJECT1)"}));
}

TEST(ClearanceLoop, SameSeedSameBytes) {
  const auto s = test::naivePutDownScene();
  for (Method meth : {Method::Ngr, Method::Srivastava}) {
    TampConfig cfg;
    cfg.method = meth;
    cfg.seed = 5;
    PointArmMotion m1(s), m2(s);
    const std::string a = planToJson(run(s, m1, cfg), false);
    const std::string b = planToJson(run(s, m2, cfg), false);
    EXPECT_EQ(a, b);
  }
}

TEST(ClearanceLoop, PlanJsonRoundTrips) {
  const auto s = test::chainScene();
  PointArmMotion m(s);
  const PlanResult r = run(s, m);
  // Poses pass through quaternions and rotation matrices, so a re-write may differ in the last
  // digit of a quaternion; everything else comes back exactly.
  const PlanResult back = planFromJson(planToJson(r));
  ASSERT_EQ(back.actions.size(), r.actions.size());
  for (std::size_t i = 0; i < r.actions.size(); ++i) {
    EXPECT_EQ(back.actions[i].args, r.actions[i].args);
    EXPECT_EQ(back.actions[i].arm_trajectory.waypoints, r.actions[i].arm_trajectory.waypoints);
    EXPECT_LT((back.actions[i].X_WO_put.translation() - r.actions[i].X_WO_put.translation()).norm(), 1e-12);
    EXPECT_LT((back.actions[i].X_OG.linear() - r.actions[i].X_OG.linear()).norm(), 1e-12);
    EXPECT_EQ(back.actions[i].after.held_id, r.actions[i].after.held_id);
  }
  EXPECT_EQ(back.stats.obstacles_moved, r.stats.obstacles_moved);
  EXPECT_THROW(planFromJson("{\"format\": \"other\"}"), Error);
  EXPECT_THROW(planFromJson("not json"), Error);
}

TEST(ClearanceLoop, GoalRegionPutsTheTargetThere) {
  const auto s = test::oneBlockerScene();
  PointArmMotion m(s);
  TampConfig cfg;
  cfg.goal_region = GoalRegion{Vec2(-0.5, -0.3), Vec2(-0.3, -0.1)};
  const PlanResult r = run(s, m, cfg);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_EQ(r.actions.back().name, "PUTDOWNGENERAL");
  EXPECT_EQ(r.actions.back().object_id, 1);
  // Where the robot really lets go may be up to the validator's position tolerance from the
  // spot (IK's residual): the spot lies inside the region by that much.
  const double tol = plan_rules::Tolerances{}.position_tolerance_m;
  const Vec3 p = r.actions.back().X_WO_put.translation();
  EXPECT_GE(p.x(), -0.5 + tol - 1e-12);
  EXPECT_LE(p.x(), -0.3 - tol + 1e-12);
  EXPECT_GE(p.y(), -0.3 + tol - 1e-12);
  EXPECT_LE(p.y(), -0.1 - tol + 1e-12);
  PointArmMotion g(s);
  ValidatorConfig vc;
  vc.goal_region = &*cfg.goal_region;
  const auto rep = validatePlan(s, planFromJson(planToJson(r)), g, vc);
  EXPECT_TRUE(rep.valid) << rep.summary();
}

}  // namespace
}  // namespace octoclear::tamp
