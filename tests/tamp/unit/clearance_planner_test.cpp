// The TAMP loop (Algorithm 1) on hand-built scenes with known answers, with the point-arm
// motion level and the embedded task planner; every plan goes through the validator.
#include <gtest/gtest.h>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

struct Outcome {
  PlanResult result;
  ValidationReport report;
};

Outcome plan(const world_model::Scene& scene, Method method, std::uint64_t seed = 0) {
  PointArmMotion motion(scene);
  auto tp = makeEmbeddedTaskPlanner();
  TampConfig cfg;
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
  EXPECT_EQ(names(r.result), (std::vector<std::string>{"MOVEBASE", "PICKUP 4"}));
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
    // appended after the verified prefix (Algorithm 1).
    EXPECT_EQ(names(r.result), (std::vector<std::string>{"MOVEBASE", "MOVEBASE", "PICKUP 36", "MOVEBASE", put,
                                                          "MOVEBASE", "PICKUP 1"}));
    EXPECT_EQ(r.result.stats.obstacles_moved, 1);
    EXPECT_EQ(r.result.stats.moved_twice_or_more, 0);
    EXPECT_EQ(r.result.stats.replanning_rounds, 1);
    // The paper's references.
    EXPECT_EQ(r.result.actions[2].args,
              (std::vector<std::string>{"OBJECT36", "LARM", "LGRIPPER", "ROBOT_GP_OBJECT36", "LARM_GP_OBJECT36",
                                        "LARM_MP_OBJECT36", "LOC_OBJECT36"}));
    EXPECT_EQ(r.result.actions[4].args.back(), "TABLE1_LOC36");
    if (m != Method::Srivastava) EXPECT_EQ(r.result.actions[4].args[1], "OBJECT1");
    // The first round learned the obstruction.
    ASSERT_GE(r.result.rounds.size(), 2u);
    EXPECT_EQ(r.result.rounds[0].outcome, "PICKUP OBJECT1 blocked by OBJECT36");
    EXPECT_TRUE(r.report.valid) << r.report.summary();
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

}  // namespace
}  // namespace octoclear::tamp
