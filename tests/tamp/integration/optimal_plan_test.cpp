// --method optimal on constructed scenes with known minima (point arm: exact and fast): the
// optimum is proven, the certificate plan moves exactly that many objects and validates.
#include <gtest/gtest.h>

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
  std::vector<int> picks;
  for (const auto& a : o.result.actions)
    if (a.kind == ActionKind::PickUp) picks.push_back(a.object_id);
  EXPECT_EQ(picks, (std::vector<int>{3, 2, 1}));
}

TEST(OptimalPlan, PutDownsAvoidThePathsStillToBeUsed) {
  // The only free spots in the workspace are on the target's corridor; the optimum still moves
  // exactly one object and puts it elsewhere (with a base move if need be).
  expectProven(planOpt(test::naivePutDownScene()), 1);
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

}  // namespace
}  // namespace octoclear::tamp
