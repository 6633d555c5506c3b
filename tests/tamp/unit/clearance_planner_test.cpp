// The TAMP loop (Algorithm 1) on hand-built scenes with known answers, with the point-arm
// motion level and the embedded task planner; every plan goes through the validator.
#include <gtest/gtest.h>

#include <map>

#include "octoclear/world_model/error.h"

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/scene_generator.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

struct Outcome {
  PlanResult result;
  ValidationReport report;
};

Outcome plan(const world_model::Scene& scene, Method method, std::uint64_t seed = 0, TampConfig cfg = {}) {
  PointArmMotion motion(scene);
  auto tp = makeEmbeddedTaskPlanner();
  cfg.method = method;
  cfg.seed = seed;
  Outcome r;
  r.result = planClearance(scene, cfg, motion, *tp);
  // Validate what the file says, read back.
  const PlanResult reread = planFromJson(planToJson(r.result));
  PointArmMotion geometry(scene);
  r.report = validatePlan(scene, reread, geometry);
  return r;
}

std::vector<std::string> names(const PlanResult& r) {
  std::vector<std::string> n;
  for (const auto& a : r.actions) n.push_back(a.name + (a.object_id >= 0 ? " " + std::to_string(a.object_id) : ""));
  return n;
}

TEST(ClearancePlanner, NothingInTheWayIsOnePick) {
  auto s = test::emptyScene();
  test::addCylinder(s, 4, 0.1, 0.0);
  s.target_id = 4;
  const Outcome r = plan(s, Method::Ngr);
  ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
  // The task plan's MOVEBASE to ROBOT_GP_OBJECT4 goes nowhere (the home base reaches it):
  // compaction drops it.
  EXPECT_EQ(names(r.result), (std::vector<std::string>{"PICKUP 4"}));
  EXPECT_EQ(r.result.stats.base_moves_merged, 1);
  EXPECT_EQ(r.result.stats.obstacles_moved, 0);
  EXPECT_EQ(r.result.stats.replanning_rounds, 0);
  EXPECT_TRUE(r.report.valid) << r.report.summary();
}

TEST(ClearancePlanner, OneBlockerIsMovedOnceAsInFig13) {
  const auto s = test::oneBlockerScene();
  for (Method m : {Method::Ngr, Method::Srivastava, Method::Dogar}) {
    SCOPED_TRACE(toString(m));
    const Outcome r = plan(s, m);
    ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
    const std::string put = m == Method::Srivastava ? "PUTDOWNGENERAL 36" : "PUTDOWNFORCLEARANCE 36";
    // Round 0 verifies its MOVEBASE, then PICKUP 1 is blocked; round 1 is Fig. 13's plan,
    // appended after the verified prefix (Algorithm 1). Every MOVEBASE stays at the home base
    // (the point arm reaches the whole corridor from it), so compaction drops all four.
    EXPECT_EQ(names(r.result), (std::vector<std::string>{"PICKUP 36", put, "PICKUP 1"}));
    EXPECT_EQ(r.result.stats.base_moves_merged, 4);
    EXPECT_EQ(r.result.stats.obstacles_moved, 1);
    EXPECT_EQ(r.result.stats.moved_twice_or_more, 0);
    EXPECT_EQ(r.result.stats.replanning_rounds, 1);
    // The paper's references.
    EXPECT_EQ(r.result.actions[0].args,
              (std::vector<std::string>{"OBJECT36", "LARM", "LGRIPPER", "ROBOT_GP_OBJECT36", "LARM_GP_OBJECT36",
                                        "LARM_MP_OBJECT36", "LOC_OBJECT36"}));
    EXPECT_EQ(r.result.actions[1].args.back(), "TABLE1_LOC36");
    if (m != Method::Srivastava) {
      EXPECT_EQ(r.result.actions[1].args[1], "OBJECT1");
    }
    // The first round learned the obstruction.
    ASSERT_GE(r.result.rounds.size(), 2u);
    EXPECT_EQ(r.result.rounds[0].outcome, "PICKUP OBJECT1 blocked by OBJECT36");
    EXPECT_TRUE(r.report.valid) << r.report.summary();
  }
}


// --drive-around: before the blocker is moved, the loop asks whether the target can be picked
// from another side of the table without it; in Fig. 13's scene it can, so the robot drives
// there and nothing is moved. Off (the default), the blocker is cleared as in the paper.
TEST(ClearancePlanner, DriveAroundPicksFromAnotherSideInsteadOfClearing) {
  const auto s = test::oneBlockerScene();
  TampConfig cfg;
  cfg.drive_around = true;
  for (Method m : {Method::Ngr, Method::Srivastava}) {
    SCOPED_TRACE(toString(m));
    const Outcome r = plan(s, m, 0, cfg);
    ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
    EXPECT_TRUE(r.report.valid) << r.report.summary();
    EXPECT_EQ(r.result.stats.obstacles_moved, 0);
    EXPECT_EQ(names(r.result), (std::vector<std::string>{"MOVEBASE", "PICKUP 1"}));
    EXPECT_FALSE(r.result.actions.front().base == r.result.initial.base);
  }
}
TEST(ClearancePlanner, ChainOfTwoBlockersIsClearedFrontFirst) {
  const auto s = test::chainScene();
  for (Method m : {Method::Ngr, Method::Srivastava, Method::Dogar}) {
    SCOPED_TRACE(toString(m));
    const Outcome r = plan(s, m);
    ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
    std::vector<int> picks;
    for (const auto& a : r.result.actions)
      if (a.kind == ActionKind::PickUp) picks.push_back(a.object_id);
    EXPECT_EQ(picks, (std::vector<int>{3, 2, 1}));
    EXPECT_EQ(r.result.stats.obstacles_moved, 2);
    EXPECT_TRUE(r.report.valid) << r.report.summary();
  }
}

TEST(ClearancePlanner, NgrNeverDropsTheBlockerOnTheCorridorWhereANaivePutDownDoes) {
  const auto s = test::naivePutDownScene();
  int ngr_moved = 0, sri_moved = 0, sri_twice = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const Outcome n = plan(s, Method::Ngr, seed);
    ASSERT_EQ(n.result.status, PlanStatus::Success) << n.result.reason;
    EXPECT_TRUE(n.report.valid) << n.report.summary();
    EXPECT_EQ(n.result.stats.moved_twice_or_more, 0);
    EXPECT_EQ(n.result.stats.obstacles_moved, 1);
    ngr_moved += n.result.stats.obstacles_moved;
    const Outcome r = plan(s, Method::Srivastava, seed);
    ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
    EXPECT_TRUE(r.report.valid) << r.report.summary();
    sri_twice += r.result.stats.moved_twice_or_more;
    // Put-downs count, not distinct objects: a second put-down of 36 is a second move.
    for (const auto& a : r.result.actions) sri_moved += a.kind == ActionKind::PutDownGeneral;
  }
  EXPECT_GT(sri_twice, 0);
  EXPECT_GT(sri_moved, ngr_moved);
}

world_model::Scene paperScene(int objects, std::uint64_t seed) {
  auto gc = world_model::generatorPreset("paper");
  gc.objects = objects;
  gc.seed = seed;
  return world_model::generateScene(gc);
}

int countLearned(const PlanResult& r, const std::string& prefix) {
  int n = 0;
  for (const auto& rr : r.rounds)
    for (const auto& f : rr.learned) n += f.rfind(prefix, 0) == 0;
  return n;
}

// Paper scene 25 at 20 objects (bench seed 20026) and scene 10 at 40 (seed 40011): the path
// to an obstacle, probed in the initial world, ran through objects that the robot need not
// move once other obstacles are gone. Without the re-check ngr moved them anyway (4 and 9
// obstacles); with it the stale facts are dropped before the pick and fewer are moved.
TEST(ClearancePlanner, StaleObstructionsAreDroppedBeforeAnObstacleIsMoved) {
  for (auto [objects, seed] : {std::pair<int, std::uint64_t>{20, 20026}, {40, 40011}}) {
    SCOPED_TRACE("objects " + std::to_string(objects) + " seed " + std::to_string(seed));
    const auto s = paperScene(objects, seed);
    TampConfig off;
    off.recheck_obstructions = false;
    const Outcome before = plan(s, Method::Ngr, 0, off);
    const Outcome after = plan(s, Method::Ngr);
    ASSERT_EQ(before.result.status, PlanStatus::Success) << before.result.reason;
    ASSERT_EQ(after.result.status, PlanStatus::Success) << after.result.reason;
    EXPECT_TRUE(after.report.valid) << after.report.summary();
    EXPECT_EQ(before.result.stats.obstructions_dropped, 0);
    EXPECT_EQ(countLearned(before.result, "dropped"), 0);
    EXPECT_LT(after.result.stats.obstacles_moved, before.result.stats.obstacles_moved);
    EXPECT_EQ(after.result.stats.moved_twice_or_more, 0);
    // Each drop is in the rounds' record, so the listing shows why an object stayed.
    EXPECT_GT(after.result.stats.obstructions_dropped, 0);
    EXPECT_EQ(countLearned(after.result, "dropped (obstructs "), after.result.stats.obstructions_dropped);
    EXPECT_NE(planListing(s, after.result).find("dropped (obstructs "), std::string::npos);
  }
}

// The same fact can be learned again and dropped again: at most max_obstruction_drops times
// per (blocker, object), so the loop cannot cycle on it; every method's runs end.
TEST(ClearancePlanner, ObstructionDropsAreBoundedPerFact) {
  for (std::uint64_t seed : {40011ull, 40032ull, 35002ull}) {
    const auto s = paperScene(seed / 1000, seed);
    for (Method m : {Method::Ngr, Method::Srivastava, Method::Dogar}) {
      SCOPED_TRACE(std::string(toString(m)) + " seed " + std::to_string(seed));
      const Outcome r = plan(s, m);
      std::map<std::string, int> per_fact;
      for (const auto& rr : r.result.rounds)
        for (const auto& f : rr.learned)
          if (f.rfind("dropped (obstructs ", 0) == 0) ++per_fact[f.substr(0, f.find(')'))];
      for (const auto& [f, n] : per_fact) EXPECT_LE(n, TampConfig{}.max_obstruction_drops) << f;
      if (r.result.success()) {
        EXPECT_TRUE(r.report.valid) << r.report.summary();
      }
    }
    TampConfig none;
    none.max_obstruction_drops = 0;
    EXPECT_EQ(plan(s, Method::Ngr, 0, none).result.stats.obstructions_dropped, 0);
  }
}

// The deterministic budget: a run that needs more motion calls than allowed ends with
// budget_exhausted, the reason names the budget, and the same inputs give the same file.
TEST(ClearancePlanner, MotionCallBudgetEndsTheRunDeterministically) {
  const auto s = test::chainScene();
  TampConfig cfg;
  cfg.max_motion_calls = 3;
  const Outcome a = plan(s, Method::Ngr, 0, cfg);
  const Outcome b = plan(s, Method::Ngr, 0, cfg);
  EXPECT_EQ(a.result.status, PlanStatus::BudgetExhausted);
  EXPECT_NE(a.result.reason.find("max_motion_calls"), std::string::npos) << a.result.reason;
  EXPECT_FALSE(a.result.time_capped);
  EXPECT_GE(a.result.stats.motion_planner_calls, 3);
  EXPECT_EQ(planToJson(a.result, false), planToJson(b.result, false));
  // Unlimited (0) and the default both solve it.
  cfg.max_motion_calls = 0;
  EXPECT_EQ(plan(s, Method::Ngr, 0, cfg).result.status, PlanStatus::Success);
  EXPECT_EQ(plan(s, Method::Ngr).result.status, PlanStatus::Success);
}

TEST(ClearancePlanner, WallClockCapIsRecordedAsTimeCapped) {
  const auto s = test::chainScene();
  TampConfig cfg;
  cfg.time_budget_s = 1e-9;  // spent before the first round
  const Outcome r = plan(s, Method::Ngr, 0, cfg);
  EXPECT_EQ(r.result.status, PlanStatus::Timeout);
  EXPECT_TRUE(r.result.time_capped);
  EXPECT_NE(r.result.reason.find("wall-clock"), std::string::npos) << r.result.reason;
  EXPECT_TRUE(planFromJson(planToJson(r.result)).time_capped);
  cfg.max_motion_calls = -1;
  EXPECT_THROW(plan(s, Method::Ngr, 0, cfg), Error);
}

// A target beyond the home base's reach (the far corner) needs a real base move: compaction
// keeps it, drops the moves that go nowhere, never leaves two MOVEBASE in a row, and the
// validator accepts the result.
TEST(ClearancePlanner, CompactedPlansHaveNoIdleOrConsecutiveBaseMoves) {
  auto s = test::emptyScene();
  test::addCylinder(s, 1, 0.55, 0.29);
  test::addCylinder(s, 2, 0.41, 0.29);   // beside it, on the home side
  test::addCylinder(s, 3, 0.55, 0.15);   // in front of it
  s.target_id = 1;
  for (Method m : {Method::Ngr, Method::Srivastava}) {
    SCOPED_TRACE(toString(m));
    const Outcome r = plan(s, m);
    ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
    EXPECT_TRUE(r.report.valid) << r.report.summary();
    int moves = 0;
    for (std::size_t i = 0; i < r.result.actions.size(); ++i) {
      const auto& a = r.result.actions[i];
      if (a.kind != ActionKind::MoveBase) continue;
      ++moves;
      EXPECT_FALSE(a.base_from == a.base_to) << "step " << i + 1;
      EXPECT_FALSE(a.base_trajectory.empty()) << "step " << i + 1;
      if (i + 1 < r.result.actions.size()) {
        EXPECT_NE(r.result.actions[i + 1].kind, ActionKind::MoveBase);
      }
    }
    EXPECT_GE(moves, 1);
    // Without compaction the same run has more MOVEBASE actions, and is valid too.
    TampConfig raw;
    raw.compact_base_moves = false;
    const Outcome u = plan(s, m, 0, raw);
    ASSERT_EQ(u.result.status, PlanStatus::Success);
    EXPECT_TRUE(u.report.valid) << u.report.summary();
    int raw_moves = 0;
    for (const auto& a : u.result.actions) raw_moves += a.kind == ActionKind::MoveBase;
    EXPECT_EQ(raw_moves, moves + r.result.stats.base_moves_merged);
  }
}

}  // namespace
}  // namespace octoclear::tamp
