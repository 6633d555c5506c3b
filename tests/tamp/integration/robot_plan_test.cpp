// The TAMP loop on the real motion level (URDF robot, IK, FCL, OMPL) on a generated paper
// scene: a validated plan, checked by a second, fresh motion level.
#include <gtest/gtest.h>

#include <algorithm>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/robot_conventions.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear_test_paths.h"

namespace octoclear::tamp {
namespace {

TEST(RobotPlan, PaperSceneWithBlockersGivesAValidatedPlan) {
  auto gc = world_model::generatorPreset("paper");
  gc.objects = 15;
  gc.seed = 1;
  const world_model::Scene scene = world_model::generateScene(gc);
  RobotMotionConfig mc;
  mc.robot_urdf = octoclear::test::datasetsDir() / "robots" / scene.robot.urdf;
  auto motion = makeRobotMotion(scene, mc);
  auto tp = makeEmbeddedTaskPlanner();
  TampConfig cfg;
  const PlanResult r = planClearance(scene, cfg, *motion, *tp);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_GE(r.stats.obstacles_moved, 1);
  EXPECT_EQ(r.stats.moved_twice_or_more, 0);
  auto geometry = makeRobotMotion(scene, mc);
  const auto report = validatePlan(scene, planFromJson(planToJson(r)), *geometry);
  EXPECT_TRUE(report.valid) << report.summary();
  // The held object sits where the arm really ends (as the validator derives it), not at the
  // nominal grasp: IK's residual would otherwise shift it between planner and validator.
  WorldState before = r.initial;
  for (const auto& a : r.actions) {
    if (a.kind == ActionKind::PickUp) {
      const Pose X_GO = geometry->tcpPose(a.base, a.after.arm_q).inverse() * before.X_WO.at(a.object_id);
      EXPECT_LT((X_GO.translation() - a.after.X_GO.translation()).norm(), 1e-9);
      EXPECT_LT((X_GO.linear() - a.after.X_GO.linear()).norm(), 1e-9);
    }
    before = a.after;
  }
}

// A generated paper scene planned with the robot and the given seed, and the validator's
// report on the plan read back from its JSON (a fresh motion level).
struct PlannedScene {
  world_model::Scene scene;
  PlanResult result;
  ValidationReport report;
};
PlannedScene planPaperScene(int objects, std::uint64_t seed, Method method = Method::Ngr,
                           const std::string& preset = "paper", bool drive_around = false,
                           std::uint64_t motion_seed = RobotMotionConfig{}.seed, bool first_grasp_base = false) {
  auto gc = world_model::generatorPreset(preset);
  gc.objects = objects;
  gc.seed = seed;
  PlannedScene p;
  p.scene = world_model::generateScene(gc);
  RobotMotionConfig mc;
  mc.robot_urdf = octoclear::test::datasetsDir() / "robots" / p.scene.robot.urdf;
  mc.seed = motion_seed;
  auto motion = makeRobotMotion(p.scene, mc);
  auto tp = makeEmbeddedTaskPlanner();
  TampConfig cfg;
  cfg.seed = seed;
  cfg.method = method;
  cfg.drive_around = drive_around;
  cfg.grasp_base_by_blockers = !first_grasp_base;
  p.result = planClearance(p.scene, cfg, *motion, *tp);
  auto geometry = makeRobotMotion(p.scene, mc);
  p.report = validatePlan(p.scene, planFromJson(planToJson(p.result)), *geometry);
  return p;
}

// A question asked with some objects taken away (the loop's re-check of an obstruction) is
// answered in that world: the robot motion level used to keep the objects the state left out
// where they stood, so a re-check never found a path that needed them gone.
TEST(RobotPlan, ObjectsLeftOutOfTheStateAreNotThere) {
  auto gc = world_model::generatorPreset("paper");
  gc.objects = 25;
  gc.seed = 3;
  const world_model::Scene scene = world_model::generateScene(gc);
  RobotMotionConfig mc;
  mc.robot_urdf = octoclear::test::datasetsDir() / "robots" / scene.robot.urdf;
  auto motion = makeRobotMotion(scene, mc);
  const WorldState w = initialWorldState(scene, *motion);
  MotionQuery q;
  int tested = 0;
  for (const auto& o : scene.objects) {
    const auto grasps = motion->grasps(o, GraspSet::Side);
    const MotionResult blocked = motion->reach(w, o.id, grasps, q);
    if (blocked.status != MotionStatus::Blocked) continue;
    WorldState without = w;
    for (int b : blocked.blockers) without.X_WO.erase(b);
    const MotionResult r = motion->reach(without, o.id, grasps, q);
    ASSERT_TRUE(r.status == MotionStatus::Ok || r.status == MotionStatus::Blocked) << r.message;
    for (int b : r.blockers) EXPECT_EQ(std::count(blocked.blockers.begin(), blocked.blockers.end(), b), 0) << b;
    // The full world again: the objects are back.
    EXPECT_EQ(motion->reach(w, o.id, grasps, q).status, MotionStatus::Blocked);
    if (++tested == 3) break;
  }
  EXPECT_GE(tested, 1);
}

// Picks of one object in a plan.
int picksOf(const PlanResult& r, int id) {
  int n = 0;
  for (const auto& a : r.actions) n += a.kind == ActionKind::PickUp && a.object_id == id;
  return n;
}

// After a base move to the far edge the arm stood in a carry posture, and the put-down IK
// from there gave configurations the gripper could not back off from (no retreat): every
// put-down spot of the obstacle failed, ending no_clearance_location. The put-down now
// demands a configuration that can back off, from the ready posture's IK branch if need be.
TEST(RobotPlan, PutDownsAfterABaseMoveLeaveRoomToBackOff) {
  const PlannedScene p = planPaperScene(40, 40007);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
  EXPECT_EQ(p.result.stats.moved_twice_or_more, 0);
}

// Seed 15098: the target is blocked by 4 and by 12, and 12 by 13. Either 4 or 12 alone clears
// the way. The re-check before moving 4 found a path around 4 needing only 12 (which is to be
// moved anyway) and dropped 4, so ngr cleared 13 and 12; the baseline, moving 4 first, needed
// one. The re-check now also asks the other way about (4 gone, 12 standing) and keeps the
// cheaper clearing.
TEST(RobotPlan, ReCheckKeepsTheCheaperOfTwoWaysAround) {
  const PlannedScene p = planPaperScene(15, 15098);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
  EXPECT_EQ(p.result.stats.obstacles_moved, 1);
  bool kept_cheaper = false;
  for (const auto& rr : p.result.rounds)
    for (const auto& f : rr.learned) kept_cheaper |= f.find("needs fewer objects moved than one around it") != std::string::npos;
  EXPECT_TRUE(kept_cheaper);
}

// Seed 40046: from the home side five objects stand in the target's way, from the far side
// none. The paper's robot clears from where it stands; with drive_around the first question
// about the target is asked from each grasp base and the robot stands where the fewest objects
// are in the way: it drives round and moves nothing. (The robot that clears asks only from each
// object's first grasp base, as in the paper's experiment.)
TEST(RobotPlan, DriveAroundStandsWhereTheFewestObjectsAreInTheWay) {
  const PlannedScene clears = planPaperScene(40, 40046, Method::Ngr, "paper", false, RobotMotionConfig{}.seed, true);
  ASSERT_EQ(clears.result.status, PlanStatus::Success) << clears.result.reason;
  EXPECT_GE(clears.result.stats.obstacles_moved, 3);
  EXPECT_EQ(clears.result.stats.grasp_base_queries, 0);
  const PlannedScene drives = planPaperScene(40, 40046, Method::Ngr, "paper", true);
  ASSERT_EQ(drives.result.status, PlanStatus::Success) << drives.result.reason;
  EXPECT_TRUE(drives.report.valid) << drives.report.summary();
  EXPECT_EQ(drives.result.stats.obstacles_moved, 0);
  EXPECT_EQ(drives.result.stats.grasp_bases_chosen, 1);
  ASSERT_FALSE(drives.result.actions.empty());
  const PlanAction& pick = drives.result.actions.back();
  EXPECT_EQ(pick.kind, ActionKind::PickUp);
  EXPECT_EQ(pick.object_id, drives.result.target_id);
  EXPECT_FALSE(pick.base == drives.scene.robot.base);  // not from where it started
  bool said = false;
  for (const auto& rr : drives.result.rounds) said |= rr.outcome.find("from another base pose") != std::string::npos;
  EXPECT_TRUE(said);
}

// On the counter (a wall behind it) the robot reaches from the front and the ends only: no
// base pose stands behind, and no path (the validator's robot checks them) enters the wall.
// Seed 15019 also grasps an obstacle at the edge of the arm's workspace: the grasp closed but
// could not lift the object, so every put-down failed ("none of the 32 put-down locations
// could be reached (0 blocked)"); a grasp must now leave room to lift (ReachRequest::lift_m).
TEST(RobotPlan, OnTheCounterNothingStandsBehindAndEveryPickCanLift) {
  const PlannedScene p = planPaperScene(15, 15019, Method::Ngr, "paper-counter");
  ASSERT_EQ(p.scene.table.walls, (std::vector<world_model::TableEdge>{world_model::TableEdge::PlusY}));
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
  EXPECT_GE(p.result.stats.obstacles_moved, 1);
  for (const auto& a : p.result.actions) {
    EXPECT_LT(a.base.y, 0.5 * p.scene.table.width_m);
    if (a.kind == ActionKind::MoveBase) {
      EXPECT_LT(a.base_to.y, 0.5 * p.scene.table.width_m);
    }
  }
}

// Counter seed 25100 (the bench's seeds): the first obstacle's grasp closed, but lifting it hit
// a fixed obstacle, so every put-down failed "StartInCollision" and the run ended
// no_clearance_location ("none of the 32 put-down locations ... (0 blocked)"). The reach now
// checks the lift against the table, walls and static map (and counts what it touches as
// blockers), so the pick uses a grasp it can lift.
TEST(RobotPlan, APickChoosesAGraspItCanLiftClearOfTheWall) {
  // The motion level seeded as `octoclear bench` seeds it (scene seed + 1).
  const PlannedScene p = planPaperScene(25, 25100, Method::Ngr, "paper-counter", false, 25101);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
  EXPECT_GE(p.result.stats.obstacles_moved, 1);
}

// Srivastava's random put-downs turn obstacles about their axis; the grasps of an object moved
// that way used to be matched against the ones of its first pose and none was found, so it
// could never be picked again ("no grasp candidate") and the run failed obstacle_unreachable.
// Now the baseline moves such an obstacle again, as the paper describes. (Seed 40014 showed it
// until the put-down budget grew to 48 candidates and the baseline's random draw changed.)
TEST(RobotPlan, AnObstacleClearedOnceCanBePickedAgain) {
  const PlannedScene p = planPaperScene(40, 40004, Method::Srivastava);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
  EXPECT_GE(p.result.stats.moved_twice_or_more, 1);
  bool twice = false;
  for (const auto& a : p.result.actions)
    if (a.kind == ActionKind::PickUp && a.object_id != p.scene.target_id) twice |= picksOf(p.result, a.object_id) >= 2;
  EXPECT_TRUE(twice);
}

// Two obstacles each on every path to the other while both wait for the target's path: the
// cycle is broken (the paths that waited avoid the obstacle) and the new paths are planned
// before anything is put down, so that no obstacle is cleared onto them and moved twice.
TEST(RobotPlan, ACycleOfObstaclesIsBrokenWithoutMovingAnyTwice) {
  const PlannedScene p = planPaperScene(40, 40070);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
  EXPECT_GE(p.result.stats.cycles_broken, 1);
  EXPECT_EQ(p.result.stats.moved_twice_or_more, 0);
}

// The base planner's segments are checked with the same stepping as the validator's base
// path check: OMPL's own coarser check let a path to the far side graze the table, which the
// loop rejected, ending motion_failed.
TEST(RobotPlan, BasePathToTheFarSideIsAccepted) {
  const PlannedScene p = planPaperScene(15, 15021);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
}

// Motion questions are seeded by what they ask (world, object, objects that must stay), not
// by how many came before. The methods ask different questions only once their put-downs
// differ (ngr also plans the paths to the obstacles it learns): up to the first put-down,
// both plans are the same, motion for motion.
TEST(RobotPlan, MethodsAskingTheSameQuestionsGetTheSameAnswers) {
  const PlannedScene a = planPaperScene(15, 15062, Method::Ngr);
  const PlannedScene b = planPaperScene(15, 15062, Method::Srivastava);
  ASSERT_EQ(a.result.status, PlanStatus::Success) << a.result.reason;
  ASSERT_EQ(b.result.status, PlanStatus::Success) << b.result.reason;
  ASSERT_FALSE(a.result.rounds.empty());
  ASSERT_FALSE(b.result.rounds.empty());
  EXPECT_EQ(a.result.rounds.front().outcome, b.result.rounds.front().outcome);
  std::size_t compared = 0;
  for (std::size_t i = 0; i < std::min(a.result.actions.size(), b.result.actions.size()); ++i) {
    const PlanAction& x = a.result.actions[i];
    const PlanAction& y = b.result.actions[i];
    if (x.kind == ActionKind::PutDownForClearance || x.kind == ActionKind::PutDownGeneral) break;
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.object_id, y.object_id);
    EXPECT_EQ(x.arm_trajectory.waypoints, y.arm_trajectory.waypoints);
    ++compared;
  }
  EXPECT_GE(compared, 1u);
}

// Before an obstacle C is moved for X, the loop first asks whether X itself still has to be
// moved (top down, from the target). Seed 25021: the target OBJECT15 is blocked by OBJECT11
// and OBJECT19, and OBJECT19 by OBJECT3 and OBJECT10. Before OBJECT3 is moved, the target's
// path turns out to need no more than OBJECT3 and OBJECT11: OBJECT19 and OBJECT10 stay, and 2
// obstacles or fewer are moved instead of 4 (`octoclear plan`'s motion seed moves OBJECT3 and
// OBJECT11, this test's only OBJECT11). Seed 25048 showed this until the pick's lift check
// found it a path with one obstacle. Each object's path from its first grasp base only (the
// grasp base chosen by the objects in the way finds the target a path needing fewer anyway).
TEST(RobotPlan, ReCheckGoesTopDownAndMovesNothingNeedlessly) {
  const PlannedScene p = planPaperScene(25, 25021, Method::Ngr, "paper", false, RobotMotionConfig{}.seed, true);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
  EXPECT_LE(p.result.stats.obstacles_moved, 2);
  for (const auto& a : p.result.actions) {
    EXPECT_FALSE(a.kind == ActionKind::PickUp && (a.object_id == 19 || a.object_id == 10));
  }
  bool top_down = false;
  for (const auto& rr : p.result.rounds)
    top_down |= rr.outcome.find("before moving OBJECT3: OBJECT15 needs OBJECT19 moved no more") != std::string::npos;
  EXPECT_TRUE(top_down);
}

// ngr's re-check asks for the waiting object's path around the obstacles already cleared as
// well: here, with OBJECT21 kept, the target's other path ran through the spot where OBJECT8
// had been cleared to, so OBJECT21 was moved too (5 obstacles; the baseline moved 4). Around
// OBJECT8 a path is found and OBJECT21 stays.
TEST(RobotPlan, ReCheckAsksAroundTheClearedObstacles) {
  const PlannedScene p = planPaperScene(25, 25045);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
  EXPECT_EQ(p.result.stats.obstacles_moved, 4);
  EXPECT_EQ(p.result.stats.moved_twice_or_more, 0);
  for (const auto& a : p.result.actions) EXPECT_FALSE(a.kind == ActionKind::PickUp && a.object_id == 21);
}

// A target at the far edge, right in front of the robot once it has driven there: the arm's
// path to the pre-grasp used to pass through the target itself (the motion level ignored it
// before the approach), which the loop's own checks rejected, ending target_unreachable.
TEST(RobotPlan, TargetRightInFrontOfTheBaseIsReachedWithoutTouchingItEarly) {
  const PlannedScene p = planPaperScene(15, 15008);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  EXPECT_TRUE(p.report.valid) << p.report.summary();
}


// One object near the robot on an otherwise empty table: picked, then carried on a base move.
world_model::Scene oneObjectScene() {
  world_model::Scene s;
  s.table = world_model::Table{};
  s.robot = world_model::defaultRobotPlacement(s.table);
  world_model::MovableObject o;
  o.id = 1;
  o.shape = world_model::Shape::cylinder(0.035, 0.16);
  o.X_WO = poseFromXYZYaw(0.0, -0.15, 0.08, 0.0);
  s.objects.push_back(o);
  s.target_id = 1;
  return s;
}

// The first base move of this scene passes the base planner's checks but grazed the table at
// one of the validator's differently spaced poses; both now check the same poses.
TEST(RobotPlan, BasePathsPassTheValidatorsCheckAtThePlannersPoses) {
  const PlannedScene p = planPaperScene(15, 15044);
  ASSERT_EQ(p.result.status, PlanStatus::Success) << p.result.reason;
  bool moved = false;
  for (const auto& a : p.result.actions) moved |= a.kind == ActionKind::MoveBase && !a.base_trajectory.empty();
  EXPECT_TRUE(moved) << "the scene needs a base move";
  EXPECT_TRUE(p.report.valid) << p.report.summary();
}

TEST(RobotPlan, BaseMoveWithAHeldObjectLiftsItAndStowsTheArmFirst) {
  const world_model::Scene scene = oneObjectScene();
  RobotMotionConfig mc;
  mc.robot_urdf = octoclear::test::datasetsDir() / "robots" / scene.robot.urdf;
  auto motion = makeRobotMotion(scene, mc);
  WorldState w = initialWorldState(scene, *motion);
  const MotionResult pick = motion->reach(w, 1, motion->grasps(scene.objects[0], GraspSet::Side), MotionQuery{});
  ASSERT_EQ(pick.status, MotionStatus::Ok) << pick.message;
  w.arm_q = pick.trajectory.waypoints.back();
  w.held_id = 1;
  w.X_GO = pick.X_OG.inverse();
  Pose2D goal = w.base;
  goal.x += 0.3;
  const BaseMoveResult mb = motion->moveBase(w, goal);
  ASSERT_EQ(mb.status, MotionStatus::Ok) << mb.message;
  ASSERT_GE(mb.arm_before.waypoints.size(), 2u);
  EXPECT_EQ(mb.arm_before.waypoints.front(), w.arm_q);
  // The held object leaves the table before the arm swings back, and nothing is touched.
  const double bottom_end = (motion->tcpPose(w.base, mb.arm_before.waypoints.back()) * w.X_GO).translation().z() - 0.08;
  EXPECT_GT(bottom_end, 0.05);
  EXPECT_TRUE(motion->checkArmPath(w, mb.arm_before).free());
  WorldState driven = w;
  driven.arm_q = mb.arm_before.waypoints.back();
  ASSERT_FALSE(mb.trajectory.empty());
  EXPECT_TRUE(motion->checkBasePath(driven, mb.trajectory).free());

  // The validator replays the arm motion before the drive and holds it to its rules.
  PlanResult plan;
  plan.status = PlanStatus::Success;
  plan.target_id = 1;
  plan.initial = initialWorldState(scene, *motion);
  PlanAction pa;
  pa.kind = ActionKind::PickUp;
  pa.name = "PICKUP";
  pa.object_id = 1;
  pa.base = w.base;
  pa.arm_trajectory = pick.trajectory;
  pa.grasp_index = pick.grasp_index;
  pa.grasp_kind = "side";
  pa.X_OG = pick.X_OG;
  pa.X_WG = scene.objects[0].X_WO * pick.X_OG;
  pa.after = w;
  PlanAction mv;
  mv.kind = ActionKind::MoveBase;
  mv.name = "MOVEBASE";
  mv.base_from = w.base;
  mv.base_to = goal;
  mv.base_trajectory = mb.trajectory;
  mv.arm_trajectory = mb.arm_before;
  mv.after = driven;
  mv.after.base = goal;
  plan.actions = {pa, mv};
  auto geometry = makeRobotMotion(scene, mc);
  const auto ok = validatePlan(scene, planFromJson(planToJson(plan)), *geometry);
  EXPECT_TRUE(ok.valid) << ok.summary();
  PlanResult broken = plan;
  broken.actions[1].arm_trajectory.waypoints.front()[0] += 0.2;
  const auto bad = validatePlan(scene, broken, *geometry);
  EXPECT_FALSE(bad.valid);
  EXPECT_NE(bad.summary().find("before the base move does not start where the arm is"), std::string::npos) << bad.summary();
}

TEST(RobotPlan, WorkingTorsoLiftPutsTheShouldersAboveTheTable) {
  world_model::Table t;
  t.height_m = 0.74;
  EXPECT_NEAR(world_model::workingTorsoLift(t), 0.74 + 0.25 - 0.688675, 1e-12);
  t.height_m = 1.20;  // higher than the torso can go: clamped
  EXPECT_DOUBLE_EQ(world_model::workingTorsoLift(t), 0.33);
  t.height_m = 0.30;  // a low table: torso down
  EXPECT_DOUBLE_EQ(world_model::workingTorsoLift(t), 0.0);
  EXPECT_DOUBLE_EQ(world_model::defaultRobotPlacement(t).torso_lift_m, 0.0);
}

}  // namespace
}  // namespace octoclear::tamp
