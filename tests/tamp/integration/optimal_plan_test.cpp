// --method optimal on constructed scenes with known minima (point arm: exact and fast): the
// optimum is proven, the certificate plan moves exactly that many objects and validates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../unit/tamp_test_scenes.h"
#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/optimal.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_generator.h"

namespace octoclear::tamp {
namespace {

struct Outcome {
  PlanResult result;
  ValidationReport report;
};

/// The objects the plan picks, in order.
std::vector<int> pickOrder(const PlanResult& r) {
  std::vector<int> picks;
  for (const auto& a : r.actions)
    if (a.kind == ActionKind::PickUp) picks.push_back(a.object_id);
  return picks;
}

Outcome planOpt(const world_model::Scene& scene, const OptimalConfig& oc = {}) {
  PointArmMotion motion(scene);
  TampConfig cfg;
  cfg.method = Method::Optimal;
  Outcome o;
  o.result = planOptimal(scene, cfg, motion, oc);
  const PlanResult reread = planFromJson(planToJson(o.result));
  PointArmMotion geometry(scene);
  o.report = validatePlan(scene, reread, geometry);
  EXPECT_TRUE(reread.optimum.has_value());
  if (reread.optimum && o.result.optimum) {
    EXPECT_EQ(reread.optimum->lower_bound, o.result.optimum->lower_bound);
    EXPECT_EQ(reread.optimum->proven, o.result.optimum->proven);
  }
  return o;
}

void expectProven(const Outcome& o, int minimum) {
  ASSERT_EQ(o.result.status, PlanStatus::Success) << o.result.reason;
  ASSERT_TRUE(o.result.optimum);
  EXPECT_TRUE(o.result.optimum->proven) << o.result.optimum->why_not_proven;
  EXPECT_EQ(o.result.optimum->lower_bound, minimum);
  EXPECT_EQ(o.result.optimum->upper_bound, minimum);
  EXPECT_EQ(o.result.stats.obstacles_moved, minimum);
  EXPECT_EQ(o.result.stats.moved_twice_or_more, 0);
  EXPECT_TRUE(o.report.valid) << o.report.summary();
  ASSERT_FALSE(o.result.actions.empty());
  EXPECT_EQ(o.result.actions.back().kind, ActionKind::PickUp);
  EXPECT_EQ(o.result.actions.back().object_id, o.result.target_id);
}

TEST(OptimalPlan, AFreeTargetMovesNothing) {
  auto s = test::emptyScene();
  test::addCylinder(s, 4, 0.1, 0.0);
  s.target_id = 4;
  expectProven(planOpt(s), 0);
}

TEST(OptimalPlan, OneBlockerIsTheMinimum) { expectProven(planOpt(test::oneBlockerScene()), 1); }

TEST(OptimalPlan, AChainOfTwoIsTheMinimum) {
  const Outcome o = planOpt(test::chainScene());
  expectProven(o, 2);
  // 3 first (it blocks 2), then 2, then the target.
  const std::vector<int> picks = pickOrder(o.result);
  EXPECT_EQ(picks, (std::vector<int>{3, 2, 1}));
}

TEST(OptimalPlan, PutDownsAvoidThePathsStillToBeUsed) {
  // The only free spots in the workspace are on the target's corridor; the optimum still moves
  // exactly one object and puts it elsewhere (with a base move if need be).
  expectProven(planOpt(test::naivePutDownScene()), 1);
}

/// The point arm, except that the target (object 1) has only its grasp from the robot's
/// side (approach along +y), and every put-down of object `held_id` is Blocked by object
/// `blocker_id` while the latter stands where it stood at first: a scripted table whose free
/// spots all lie behind that object. Answers are only made worse, so every plan it allows is
/// valid for the plain point arm.
class FrontGraspArm : public PointArmMotion {
 public:
  FrontGraspArm(const world_model::Scene& s, int held_id, int blocker_id)
      : PointArmMotion(s), held_id_(held_id), blocker_id_(blocker_id), X_WB0_(s.findObject(blocker_id)->X_WO) {}
  MotionResult reach(const WorldState& st, int id, const std::vector<GraspCandidate>& grasps,
                     const MotionQuery& q) override {
    if (id != 1) return PointArmMotion::reach(st, id, grasps, q);
    std::vector<GraspCandidate> front;
    for (const auto& g : grasps)
      if ((st.X_WO.at(id).linear() * g.X_OG.linear().col(0)).y() > 0.8) front.push_back(g);
    return PointArmMotion::reach(st, id, front, q);
  }
  MotionResult place(const WorldState& st, const Pose& X_WO_goal, const MotionQuery& q) override {
    MotionResult r = PointArmMotion::place(st, X_WO_goal, q);
    const auto b = st.X_WO.find(blocker_id_);
    if (st.held_id == held_id_ && b != st.X_WO.end() && b->second.isApprox(X_WB0_) && r.status == MotionStatus::Ok) {
      r.status = MotionStatus::Blocked;
      r.blockers = {blocker_id_};
    }
    return r;
  }

 private:
  int held_id_, blocker_id_;
  Pose X_WB0_;
};

/// The target (1) behind two objects side by side (2 and 3), each free to pick; its grasp from
/// the front passes both.
world_model::Scene twoBlockersScene() {
  auto s = test::emptyScene();
  test::addCylinder(s, 1, 0.0, 0.15);
  test::addCylinder(s, 2, -0.04, -0.28);
  test::addCylinder(s, 3, 0.04, -0.28);
  test::addCylinder(s, 9, -0.40, 0.05);
  s.target_id = 1;
  return s;
}

TEST(OptimalPlan, OnlyTheObjectsOfAnOptimalSetAreAsked) {
  // Some grasps of the target pass only one of its neighbours 2 and 3, others pass both: the
  // graph is asked lazily, so the object the optimal set does not use is never asked.
  auto s = twoBlockersScene();
  OptimalConfig certificate_only;
  certificate_only.loop_plan = false;
  const Outcome o = planOpt(s, certificate_only);
  expectProven(o, 1);
  ASSERT_TRUE(o.result.optimum);
  EXPECT_EQ(o.result.optimum->closure_objects, 2);  // the target and the object moved
  // With the loop's plan of one object, the first set of one object ends the search: its
  // object need not even be asked (the relaxation's minimum is 1 with it counted as free).
  const Outcome l = planOpt(s);
  expectProven(l, 1);
  EXPECT_EQ(l.result.optimum->closure_objects, 1);
}

TEST(OptimalPlan, AnObjectWhosePutDownsAreBlockedWaitsForTheOtherMember) {
  // The optimal set is {2, 3}; the order of the picks has 2 first, but every spot for 2 lies
  // behind 3, so the certificate moves 3 first and the optimum is proven.
  const auto s = twoBlockersScene();
  FrontGraspArm motion(s, 2, 3);
  TampConfig cfg;
  cfg.method = Method::Optimal;
  OptimalConfig certificate_only;  // the certificate's own order, not the loop's plan
  certificate_only.loop_plan = false;
  const PlanResult r = planOptimal(s, cfg, motion, certificate_only);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  ASSERT_TRUE(r.optimum);
  EXPECT_TRUE(r.optimum->proven) << r.optimum->why_not_proven;
  EXPECT_EQ(r.optimum->lower_bound, 2);
  EXPECT_EQ(r.optimum->upper_bound, 2);
  const std::vector<int> picks = pickOrder(r);
  EXPECT_EQ(picks, (std::vector<int>{3, 2, 1}));
  FrontGraspArm geometry(s, 2, 3);
  const ValidationReport v = validatePlan(s, planFromJson(planToJson(r)), geometry);
  EXPECT_TRUE(v.valid) << v.summary();
  // Without the scripted put-down, 2 goes first (the same set, the order of the picks).
  FrontGraspArm free_spots(s, 9, 3);  // 9 is never moved
  const PlanResult plain = planOptimal(s, cfg, free_spots, certificate_only);
  ASSERT_TRUE(plain.optimum);
  EXPECT_TRUE(plain.optimum->proven) << plain.optimum->why_not_proven;
  EXPECT_EQ(plain.optimum->upper_bound, 2);
  ASSERT_FALSE(plain.actions.empty());
  for (const auto& a : plain.actions)
    if (a.kind == ActionKind::PickUp) {
      EXPECT_EQ(a.object_id, 2);
      break;
    }
}

TEST(OptimalPlan, ASetWhoseObjectHasNoPutDownIsExcludedFromTheBound) {
  // One blocker (36) in front of the target; every put-down of 36 is blocked by 7, off the
  // corridor, while 7 stands: no plan that moves only 36 exists, so the bound is 2, and the
  // set grown by 7 proves it.
  const auto s = test::oneBlockerScene();
  FrontGraspArm motion(s, 36, 7);
  TampConfig cfg;
  cfg.method = Method::Optimal;
  cfg.grid_refinements = 0;  // the 4 x 4 grid: every spot is asked within the check's budget
  OptimalConfig oc;
  oc.loop_plan = false;  // the upper bound from the excluded set grown, not the loop's plan
  const PlanResult r = planOptimal(s, cfg, motion, oc);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  ASSERT_TRUE(r.optimum);
  EXPECT_TRUE(r.optimum->proven) << r.optimum->why_not_proven;
  EXPECT_EQ(r.optimum->lower_bound, 2);
  EXPECT_EQ(r.optimum->upper_bound, 2);
  const std::vector<int> picks = pickOrder(r);
  EXPECT_EQ(picks, (std::vector<int>{7, 36, 1}));
  FrontGraspArm geometry(s, 36, 7);
  const ValidationReport v = validatePlan(s, planFromJson(planToJson(r)), geometry);
  EXPECT_TRUE(v.valid) << v.summary();
  // Without the put-downs in the bound the same plan is found, but only bounded 1 .. 2.
  OptimalConfig plain = oc;
  plain.put_down_exclusion = false;
  FrontGraspArm again(s, 36, 7);
  const PlanResult b = planOptimal(s, cfg, again, plain);
  ASSERT_TRUE(b.optimum);
  EXPECT_FALSE(b.optimum->proven);
  EXPECT_EQ(b.optimum->lower_bound, 1);
  EXPECT_EQ(b.optimum->upper_bound, 2);
}

TEST(OptimalPlan, TheLoopsPlanStandsInWhenItMeetsTheBound) {
  // The loop's ngr plan moves the one blocker: it is the upper bound, no certificate plan is
  // made, and the optimum is proven with the loop's plan.
  const auto s = test::oneBlockerScene();
  PointArmMotion motion(s);
  auto tp = makeEmbeddedTaskPlanner();
  TampConfig ngr_cfg;
  ngr_cfg.method = Method::Ngr;
  const PlanResult ngr = planClearance(s, ngr_cfg, motion, *tp);
  PointArmMotion motion2(s);
  TampConfig cfg;
  cfg.method = Method::Optimal;
  const PlanResult r = planOptimal(s, cfg, motion2);
  ASSERT_TRUE(r.optimum);
  EXPECT_TRUE(r.optimum->proven) << r.optimum->why_not_proven;
  EXPECT_EQ(r.optimum->certificate_attempts, 0);
  EXPECT_EQ(r.optimum->upper_bound, ngr.stats.obstacles_moved);
  ASSERT_EQ(r.actions.size(), ngr.actions.size());
  for (std::size_t i = 0; i < r.actions.size(); ++i) EXPECT_EQ(r.actions[i].object_id, ngr.actions[i].object_id);
  // Without it the certificate plan is made.
  OptimalConfig oc;
  oc.loop_plan = false;
  PointArmMotion motion3(s);
  const PlanResult c = planOptimal(s, cfg, motion3, oc);
  ASSERT_TRUE(c.optimum);
  EXPECT_TRUE(c.optimum->proven);
  EXPECT_EQ(c.optimum->certificate_attempts, 1);
}

TEST(OptimalPlan, EveryBasePoseIsALowerBoundToo) {
  OptimalConfig oc;
  oc.all_grasp_bases = true;
  const Outcome o = planOpt(test::chainScene(), oc);
  ASSERT_TRUE(o.result.optimum);
  EXPECT_LE(o.result.optimum->lower_bound, 2);
  if (o.result.success()) {
    EXPECT_TRUE(o.report.valid) << o.report.summary();
  }
}

TEST(OptimalPlan, NoMethodOfTheLoopMovesFewerOnPaperScenes) {
  // Generated scenes (point arm: one deterministic path per grasp, so the loop asks the same
  // paths): the loop never beats a proven optimum.
  int proven = 0;
  for (std::uint64_t seed : {5001u, 5002u, 5003u}) {
    world_model::GeneratorConfig gc = world_model::generatorPreset("paper");
    gc.objects = 15;
    gc.seed = seed;
    const auto scene = world_model::generateScene(gc);
    const Outcome o = planOpt(scene);
    ASSERT_TRUE(o.result.optimum);
    if (!o.result.optimum->proven) continue;
    EXPECT_TRUE(o.report.valid) << o.report.summary();
    PointArmMotion motion(scene);
    auto tp = makeEmbeddedTaskPlanner();
    TampConfig cfg;
    cfg.method = Method::Ngr;
    const PlanResult ngr = planClearance(scene, cfg, motion, *tp);
    ++proven;
    if (ngr.success()) {
      EXPECT_GE(ngr.stats.obstacles_moved, o.result.optimum->lower_bound) << "seed " << seed;
    }
  }
  EXPECT_GE(proven, 2);
}

TEST(OptimalPlan, TheMethodDispatchesAndParses) {
  EXPECT_EQ(methodFromString("optimal"), Method::Optimal);
  EXPECT_STREQ(toString(Method::Optimal), "optimal");
  const auto s = test::oneBlockerScene();
  PointArmMotion motion(s);
  auto tp = makeEmbeddedTaskPlanner();
  TampConfig cfg;
  cfg.method = Method::Optimal;
  const PlanResult r = planClearance(s, cfg, motion, *tp);
  EXPECT_EQ(r.method, Method::Optimal);
  ASSERT_TRUE(r.optimum);
  EXPECT_EQ(r.optimum->upper_bound, 1);
  cfg.goal_region = GoalRegion{Vec2(0, 0), Vec2(0.1, 0.1)};
  EXPECT_THROW(planClearance(s, cfg, motion, *tp), Error);
}

TEST(OptimalPlan, ABudgetLeavesBoundsMarkedAsSuch) {
  const auto s = test::chainScene();
  PointArmMotion motion(s);
  TampConfig cfg;
  cfg.method = Method::Optimal;
  cfg.max_motion_calls = 3;
  const PlanResult r = planOptimal(s, cfg, motion);
  ASSERT_TRUE(r.optimum);
  EXPECT_FALSE(r.optimum->proven);
  EXPECT_FALSE(r.optimum->why_not_proven.empty());
  EXPECT_LE(r.optimum->lower_bound, 2);
}

/// The point arm, except that a reach of the target (1) asked with a single grasp while
/// `extra_id` stands where it stood at first also reports `extra_id` in the way (a sampled path
/// that swings wide): the model asks one grasp at a time, the loop all of them at once, so the
/// loop finds a path the model's own questions miss. Answers are only made worse.
class OneGraspSwingsWide : public PointArmMotion {
 public:
  OneGraspSwingsWide(const world_model::Scene& s, int extra_id)
      : PointArmMotion(s), extra_id_(extra_id), X_WE0_(s.findObject(extra_id)->X_WO) {}
  MotionResult reach(const WorldState& st, int id, const std::vector<GraspCandidate>& grasps,
                     const MotionQuery& q) override {
    MotionResult r = PointArmMotion::reach(st, id, grasps, q);
    const auto e = st.X_WO.find(extra_id_);
    if (id == 1 && grasps.size() == 1 && e != st.X_WO.end() && e->second.isApprox(X_WE0_) &&
        (r.status == MotionStatus::Ok || r.status == MotionStatus::Blocked)) {
      r.status = MotionStatus::Blocked;
      r.blockers.push_back(extra_id_);
      std::sort(r.blockers.begin(), r.blockers.end());
      r.blockers.erase(std::unique(r.blockers.begin(), r.blockers.end()), r.blockers.end());
    }
    return r;
  }

 private:
  int extra_id_;
  Pose X_WE0_;
};

TEST(OptimalPlan, TheLoopsPathsBelongToTheModel) {
  // The model's own questions see the target behind 36 and 7; the loop's plan moves only 36.
  // With the loop's paths in the model the bound is 1 and the loop's plan proves it; without
  // them the bound (2) lies above a validated plan, and nothing is proven.
  const auto s = test::oneBlockerScene();
  TampConfig cfg;
  cfg.method = Method::Optimal;
  OptimalConfig oc;
  oc.shrink_blocker_sets = false;  // only the one-grasp questions of the model
  OneGraspSwingsWide motion(s, 7);
  const PlanResult r = planOptimal(s, cfg, motion, oc);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  ASSERT_TRUE(r.optimum);
  EXPECT_TRUE(r.optimum->proven) << r.optimum->why_not_proven;
  EXPECT_EQ(r.optimum->lower_bound, 1);
  EXPECT_EQ(r.optimum->upper_bound, 1);
  OneGraspSwingsWide geometry(s, 7);
  EXPECT_TRUE(validatePlan(s, planFromJson(planToJson(r)), geometry).valid);
  OptimalConfig without = oc;
  without.loop_paths_in_model = false;
  OneGraspSwingsWide again(s, 7);
  const PlanResult b = planOptimal(s, cfg, again, without);
  ASSERT_TRUE(b.optimum);
  EXPECT_FALSE(b.optimum->proven);
  EXPECT_EQ(b.optimum->lower_bound, 2);
  EXPECT_EQ(b.optimum->upper_bound, 1);
}

/// The point arm, except that the target (1) has only its grasp from the robot's side, and
/// while object `standing_id` stands where it stood at first, every put-down of `held_id` off
/// the strip |x| <= 0.1 in front of the robot is Blocked by `blocker_id`: the free spots of the
/// held object lie on the target's corridor until `standing_id` has been moved. Answers are
/// only made worse.
class StripUntilMovedArm : public PointArmMotion {
 public:
  StripUntilMovedArm(const world_model::Scene& s, int held_id, int standing_id, int blocker_id)
      : PointArmMotion(s), held_id_(held_id), standing_id_(standing_id), blocker_id_(blocker_id),
        X_WS0_(s.findObject(standing_id)->X_WO) {}
  MotionResult reach(const WorldState& st, int id, const std::vector<GraspCandidate>& grasps,
                     const MotionQuery& q) override {
    if (id != 1) return PointArmMotion::reach(st, id, grasps, q);
    std::vector<GraspCandidate> front;
    for (const auto& g : grasps)
      if ((st.X_WO.at(id).linear() * g.X_OG.linear().col(0)).y() > 0.8) front.push_back(g);
    return PointArmMotion::reach(st, id, front, q);
  }
  MotionResult place(const WorldState& st, const Pose& X_WO_goal, const MotionQuery& q) override {
    MotionResult r = PointArmMotion::place(st, X_WO_goal, q);
    const auto b = st.X_WO.find(standing_id_);
    if (st.held_id == held_id_ && b != st.X_WO.end() && b->second.isApprox(X_WS0_) &&
        std::abs(X_WO_goal.translation().x()) > 0.1 && r.status == MotionStatus::Ok) {
      r.status = MotionStatus::Blocked;
      r.blockers = {blocker_id_};
    }
    return r;
  }

 private:
  int held_id_, standing_id_, blocker_id_;
  Pose X_WS0_;
};

TEST(OptimalPlan, AnObjectWithoutAPutDownYetIsPutDownForNowAndAgainLater) {
  // The target (1) far back behind 2 and 3 in a row (every path to 2 passes 3, so 3 goes
  // first). While 2 stands, 3 can be put down only on the strip in front of the robot, which
  // the target's corridor covers; so the certificate puts 3 there for now, moves 2, and puts 3
  // down again off the corridor: two objects, proven, 3 moved twice.
  auto s = test::emptyScene();
  test::addCylinder(s, 1, 0.0, 0.27);
  test::addCylinder(s, 2, 0.0, 0.0);
  test::addCylinder(s, 3, 0.0, -0.15);
  test::addCylinder(s, 9, -0.40, 0.05);
  s.target_id = 1;
  TampConfig cfg;
  cfg.method = Method::Optimal;
  OptimalConfig oc;
  oc.loop_plan = false;  // the certificate's own plan
  StripUntilMovedArm motion(s, 3, 2, 9);
  const PlanResult r = planOptimal(s, cfg, motion, oc);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  ASSERT_TRUE(r.optimum);
  EXPECT_TRUE(r.optimum->proven) << r.optimum->why_not_proven;
  EXPECT_EQ(r.optimum->lower_bound, 2);
  EXPECT_EQ(r.optimum->upper_bound, 2);
  EXPECT_EQ(pickOrder(r), (std::vector<int>{3, 2, 3, 1}));
  EXPECT_EQ(r.stats.obstacles_moved, 2);
  EXPECT_EQ(r.stats.moved_twice_or_more, 1);
  StripUntilMovedArm geometry(s, 3, 2, 9);
  const ValidationReport v = validatePlan(s, planFromJson(planToJson(r)), geometry);
  EXPECT_TRUE(v.valid) << v.summary();
  // Without it no certificate plan of two objects is found.
  OptimalConfig plain = oc;
  plain.relay_put_downs = false;
  StripUntilMovedArm again(s, 3, 2, 9);
  const PlanResult b = planOptimal(s, cfg, again, plain);
  ASSERT_TRUE(b.optimum);
  EXPECT_FALSE(b.optimum->proven);
  EXPECT_EQ(b.optimum->lower_bound, 2);
  EXPECT_NE(b.optimum->upper_bound, 2);
}

TEST(OptimalPlan, SpotsTakenOnlyByTheMarginAroundThePathsAreTriedLast) {
  // A margin around the paths still to be used so wide that it covers the whole table: no
  // put-down candidate is left outside it, but the spots outside the paths themselves keep
  // the target's path free, and the certificate plan uses one of them (the validator checks).
  const auto s = test::oneBlockerScene();
  TampConfig cfg;
  cfg.method = Method::Optimal;
  cfg.ngr_inflate_m = 1.5;
  OptimalConfig oc;
  oc.loop_plan = false;  // the certificate's own plan
  PointArmMotion motion(s);
  const PlanResult r = planOptimal(s, cfg, motion, oc);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  ASSERT_TRUE(r.optimum);
  EXPECT_TRUE(r.optimum->proven) << r.optimum->why_not_proven;
  EXPECT_EQ(r.optimum->upper_bound, 1);
  PointArmMotion geometry(s);
  const ValidationReport v = validatePlan(s, planFromJson(planToJson(r)), geometry);
  EXPECT_TRUE(v.valid) << v.summary();
}

}  // namespace
}  // namespace octoclear::tamp
