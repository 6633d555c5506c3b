// `octoclear plan` end to end: a generated scene in, plan.json / plan.txt / plan.png out, the
// exit codes of the documented outcomes, refusing to mix outputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

namespace {

namespace fs = std::filesystem;
using octoclear::test::octoclearBinary;
using octoclear::test::scratchDir;

int runCli(const std::string& args, const fs::path& log) {
  const std::string cmd = octoclearBinary().string() + " " + args + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path paperScene(const fs::path& dir, int objects, std::uint64_t seed) {
  auto c = octoclear::world_model::generatorPreset("paper");
  c.objects = objects;
  c.seed = seed;
  const fs::path p = dir / "scene.json";
  octoclear::world_model::saveScene(p, octoclear::world_model::generateScene(c));
  return p;
}

TEST(PlanCli, PlansAValidatedPlanAndWritesItsFiles) {
  const fs::path dir = scratchDir("plan_cli_ok");
  const fs::path scene = paperScene(dir, 25, 3);
  const int rc = runCli("plan --scene " + scene.string() + " --motion point-arm --out " + (dir / "out").string() +
                            " --export-pddl " + (dir / "pddl").string(),
                        dir / "log.txt");
  ASSERT_EQ(rc, 0) << octoclear::readFile(dir / "log.txt");
  for (const char* f : {"plan.json", "plan.txt", "plan.png"}) EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  EXPECT_TRUE(fs::exists(dir / "pddl" / "domain.pddl"));
  EXPECT_TRUE(fs::exists(dir / "pddl" / "problem_round00.pddl"));
  const auto j = nlohmann::json::parse(octoclear::readFile(dir / "out" / "plan.json"));
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["actions"].back()["name"], "PICKUP");
  EXPECT_NE(octoclear::readFile(dir / "log.txt").find("validator: valid"), std::string::npos);
  EXPECT_EQ(octoclear::readFile(dir / "out" / "plan.txt").rfind("Goal: grasp the OBJECT", 0), 0u);
}

TEST(PlanCli, SameSeedGivesTheSameFilesWithoutTimes) {
  const fs::path dir = scratchDir("plan_cli_determinism");
  const fs::path scene = paperScene(dir, 30, 4);
  for (const char* motion : {"point-arm", "robot"}) {
    const std::string m = motion;
    for (const char* o : {"a", "b"})
      ASSERT_EQ(runCli("plan --scene " + scene.string() + " --motion " + m + " --method srivastava --seed 7 "
                       "--no-timing --out " + (dir / (m + o)).string(),
                       dir / "log.txt"),
                0)
          << octoclear::readFile(dir / "log.txt");
    for (const char* f : {"plan.json", "plan.txt", "plan.png"})
      EXPECT_EQ(octoclear::readFile(dir / (m + "a") / f), octoclear::readFile(dir / (m + "b") / f)) << m << " " << f;
  }
}

// Seed 25021 (robot): clearing moves 2 obstacles; driving to the other side reaches the target
// with none moved.
TEST(PlanCli, DriveAroundDrivesInsteadOfClearing) {
  const fs::path dir = scratchDir("plan_cli_drive_around");
  const fs::path scene = paperScene(dir, 25, 25021);
  int moved[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir / (k ? "drive" : "clear");
    ASSERT_EQ(runCli("plan --scene " + scene.string() + " --seed 25021 " + (k ? "--drive-around " : "") + "--out " +
                         out.string(),
                     dir / "log.txt"),
              0)
        << octoclear::readFile(dir / "log.txt");
    moved[k] = nlohmann::json::parse(octoclear::readFile(out / "plan.json"))["stats"]["obstacles_moved"];
  }
  EXPECT_EQ(moved[0], 2);
  EXPECT_EQ(moved[1], 0);
}

// A counter against a wall, from the generator's command line to a validated plan: the scene
// file carries the wall, and the plan's base poses all stay on the open side.
TEST(PlanCli, CounterAgainstAWallFromGenerateToPlan) {
  const fs::path dir = scratchDir("plan_cli_counter");
  ASSERT_EQ(runCli("scene generate --preset paper-counter --objects 25 --seed 25003 --quiet --out " +
                       (dir / "scene").string(),
                   dir / "log.txt"),
            0)
      << octoclear::readFile(dir / "log.txt");
  const auto scene = nlohmann::json::parse(octoclear::readFile(dir / "scene" / "scene.json"));
  EXPECT_EQ(scene["table"]["walls"], nlohmann::json::array({"+y"}));
  const fs::path out = dir / "plan";
  ASSERT_EQ(runCli("plan --scene " + (dir / "scene" / "scene.json").string() + " --motion point-arm --out " + out.string(),
                   dir / "log.txt"),
            0)
      << octoclear::readFile(dir / "log.txt");
  const auto plan = nlohmann::json::parse(octoclear::readFile(out / "plan.json"));
  EXPECT_EQ(plan["status"], "success");
  const double hy = 0.5 * scene["table"]["width_m"].get<double>();
  int checked = 0;
  for (const auto& a : plan["actions"])
    if (a.contains("state_after") && a["state_after"].contains("base")) {
      EXPECT_LT(a["state_after"]["base"]["y"].get<double>(), hy) << a.dump();
      ++checked;
    }
  EXPECT_EQ(checked, static_cast<int>(plan["actions"].size())) << "every action records the base pose after it";
  EXPECT_TRUE(fs::exists(out / "plan.png"));
}

TEST(PlanCli, RefusesANonEmptyOutputDirectoryUnlessOverwrite) {
  const fs::path dir = scratchDir("plan_cli_overwrite");
  const fs::path scene = paperScene(dir, 15, 1);
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "other.txt") << "keep";
  const std::string args = "plan --scene " + scene.string() + " --motion point-arm --out " + (dir / "out").string();
  EXPECT_EQ(runCli(args, dir / "log.txt"), 2);
  EXPECT_NE(octoclear::readFile(dir / "log.txt").find("--overwrite"), std::string::npos);
  EXPECT_EQ(runCli(args + " --overwrite", dir / "log.txt"), 0) << octoclear::readFile(dir / "log.txt");
  EXPECT_EQ(octoclear::readFile(dir / "out" / "other.txt"), "keep");
}

TEST(PlanCli, ExpectedFailureIsExitOneWithTheReason) {
  const fs::path dir = scratchDir("plan_cli_fail");
  const fs::path scene = paperScene(dir, 40, 2);
  const int rc = runCli("plan --scene " + scene.string() + " --motion point-arm --time-budget 0.000001 --out " +
                            (dir / "out").string(),
                        dir / "log.txt");
  EXPECT_EQ(rc, 1) << octoclear::readFile(dir / "log.txt");
  EXPECT_NE(octoclear::readFile(dir / "log.txt").find("budget"), std::string::npos);
  const auto j = nlohmann::json::parse(octoclear::readFile(dir / "out" / "plan.json"));
  EXPECT_EQ(j["status"], "timeout");
  EXPECT_EQ(j["time_capped"], true);
}

// The budget covers the whole command, drawing included: with it spent, plan.png is not drawn
// (and one of an earlier run in --out is removed), the self-check is not run, and plan.json
// and plan.txt still say what happened.
TEST(PlanCli, ABudgetSpentLeavesNoPictureAndATimeoutResult) {
  const fs::path dir = scratchDir("plan_cli_timeout");
  const fs::path scene = paperScene(dir, 15, 3);
  const std::string base = "plan --scene " + scene.string() + " --motion point-arm --out " + (dir / "out").string();
  ASSERT_EQ(runCli(base, dir / "log.txt"), 0) << octoclear::readFile(dir / "log.txt");
  ASSERT_TRUE(fs::exists(dir / "out" / "plan.png"));
  EXPECT_EQ(runCli(base + " --overwrite --time-budget 1e-9", dir / "log.txt"), 1) << octoclear::readFile(dir / "log.txt");
  const std::string log = octoclear::readFile(dir / "log.txt");
  EXPECT_NE(log.find("plan: timeout"), std::string::npos) << log;
  EXPECT_NE(log.find("plan.png is not drawn"), std::string::npos) << log;
  EXPECT_NE(log.find("validator: not run"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "out" / "plan.png")) << "a picture of the earlier run stays";
  const auto j = nlohmann::json::parse(octoclear::readFile(dir / "out" / "plan.json"));
  EXPECT_EQ(j["status"], "timeout");
  EXPECT_NE(octoclear::readFile(dir / "out" / "plan.txt").find("Outcome: timeout"), std::string::npos);
}

// The deterministic budget: the same scene and --max-motion-calls end at the same point on
// any machine, the reason names the budget, and plan.json says the wall clock played no part.
TEST(PlanCli, MotionCallBudgetIsExitOneAndDeterministic) {
  const fs::path dir = scratchDir("plan_cli_calls");
  const fs::path scene = paperScene(dir, 40, 2);
  std::string first;
  for (const char* out : {"a", "b"}) {
    const int rc = runCli("plan --scene " + scene.string() + " --motion point-arm --max-motion-calls 2 --no-timing --out " +
                              (dir / out).string(),
                          dir / "log.txt");
    EXPECT_EQ(rc, 1) << octoclear::readFile(dir / "log.txt");
    EXPECT_NE(octoclear::readFile(dir / "log.txt").find("max_motion_calls"), std::string::npos)
        << octoclear::readFile(dir / "log.txt");
    const std::string text = octoclear::readFile(dir / out / "plan.json");
    const auto j = nlohmann::json::parse(text);
    EXPECT_EQ(j["status"], "budget_exhausted");
    EXPECT_EQ(j["time_capped"], false);
    EXPECT_GE(j["stats"]["motion_planner_calls"].get<int>(), 2);
    if (first.empty()) first = text;
    else EXPECT_EQ(text, first) << "the same budget gives the same file";
  }
  // The help names the flag with its default.
  runCli("plan --help", dir / "help.txt");
  const std::string help = octoclear::readFile(dir / "help.txt");
  EXPECT_NE(help.find("--max-motion-calls"), std::string::npos) << help;
  EXPECT_NE(help.find("default: 4000"), std::string::npos) << help;
}

TEST(PlanCli, BadInputIsExitTwo) {
  const fs::path dir = scratchDir("plan_cli_bad");
  const fs::path scene = paperScene(dir, 15, 1);
  EXPECT_EQ(runCli("plan --scene " + scene.string() + " --method fastest --out " + (dir / "o1").string(),
                   dir / "log.txt"), 2);
  EXPECT_EQ(runCli("plan --scene " + (dir / "missing.json").string() + " --out " + (dir / "o2").string(),
                   dir / "log.txt"), 2);
  EXPECT_EQ(runCli("plan --scene " + scene.string() + " --motion point-arm --target 999 --out " +
                       (dir / "o3").string(), dir / "log.txt"), 2);
  EXPECT_NE(octoclear::readFile(dir / "log.txt").find("999"), std::string::npos);
}

}  // namespace
