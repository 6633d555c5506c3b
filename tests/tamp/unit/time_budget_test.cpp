// The wall-clock budget (TampConfig::time_budget_s) as a mechanism, without timing anything:
// what the caller used before the run counts against it, running out is the status timeout
// (not the deterministic budget_exhausted), and the plan picture is not drawn once its
// deadline has passed.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear_test_paths.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

PlanResult run(const world_model::Scene& scene, const TampConfig& cfg) {
  PointArmMotion motion(scene);
  auto tp = makeEmbeddedTaskPlanner();
  return planClearance(scene, cfg, motion, *tp);
}

TEST(TimeBudget, WhatTheCallerUsedCountsAgainstIt) {
  const auto s = test::chainScene();
  for (Method m : {Method::Ngr, Method::Optimal}) {
    TampConfig cfg;
    cfg.method = m;
    cfg.time_budget_s = 100.0;
    cfg.time_budget_used_s = 100.0;  // all of it spent loading
    const PlanResult r = run(s, cfg);
    EXPECT_EQ(r.status, PlanStatus::Timeout) << toString(m) << ": " << r.reason;
    EXPECT_TRUE(r.time_capped) << toString(m);
    EXPECT_NE(r.reason.find("time_budget_s"), std::string::npos) << r.reason;
    EXPECT_EQ(r.stats.motion_planner_calls, 0) << toString(m);
    // With the budget left the same scene is solved.
    cfg.time_budget_used_s = 0.0;
    EXPECT_EQ(run(s, cfg).status, PlanStatus::Success) << toString(m);
  }
}

TEST(TimeBudget, TimeoutIsReadBackFromPlanJson) {
  const auto s = test::chainScene();
  TampConfig cfg;
  cfg.time_budget_s = 0.0;
  const PlanResult r = run(s, cfg);
  ASSERT_EQ(r.status, PlanStatus::Timeout);
  EXPECT_EQ(planFromJson(planToJson(r)).status, PlanStatus::Timeout);
  EXPECT_NE(planToJson(r).find("\"status\": \"timeout\""), std::string::npos);
}

TEST(TimeBudget, APictureWhoseDeadlinePassedIsNotWritten) {
  const auto s = test::chainScene();
  const PlanResult r = run(s, TampConfig{});
  ASSERT_TRUE(r.success()) << r.reason;
  const auto dir = octoclear::test::scratchDir("time_budget_picture");
  PictureConfig late;
  late.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  EXPECT_FALSE(writePlanPicture(dir / "late.png", s, r, late));
  EXPECT_FALSE(std::filesystem::exists(dir / "late.png"));
  PictureConfig in_time;
  in_time.deadline = std::chrono::steady_clock::now() + std::chrono::hours(1);
  EXPECT_TRUE(writePlanPicture(dir / "in_time.png", s, r, in_time));
  EXPECT_TRUE(writePlanPicture(dir / "none.png", s, r));
  EXPECT_GT(std::filesystem::file_size(dir / "in_time.png"), 1000u);
  EXPECT_EQ(std::filesystem::file_size(dir / "in_time.png"), std::filesystem::file_size(dir / "none.png"));
}

}  // namespace
}  // namespace octoclear::tamp
