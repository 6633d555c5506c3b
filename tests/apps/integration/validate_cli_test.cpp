// `octoclear validate` end to end: a plan written by `plan` is valid (exit 0), the same plan
// edited to break rules is invalid with every reason listed (exit 1), unreadable or
// malformed files are bad input naming the file and the field (exit 2).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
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

struct Planned {
  fs::path dir, scene, plan;
};

Planned planned(const std::string& name, const std::string& motion) {
  Planned p;
  p.dir = scratchDir(name);
  auto c = octoclear::world_model::generatorPreset("paper");
  c.objects = 25;  // obstacles in the way: a plan of several steps
  c.seed = 3;
  p.scene = p.dir / "scene.json";
  octoclear::world_model::saveScene(p.scene, octoclear::world_model::generateScene(c));
  const int rc = runCli("plan --scene " + p.scene.string() + " --motion " + motion + " --no-timing --out " +
                            (p.dir / "out").string(),
                        p.dir / "plan.log");
  EXPECT_EQ(rc, 0) << octoclear::readFile(p.dir / "plan.log");
  p.plan = p.dir / "out" / "plan.json";
  return p;
}

std::string validate(const Planned& p, const fs::path& plan, int& rc, const std::string& extra = "") {
  rc = runCli("validate --scene " + p.scene.string() + " --plan " + plan.string() + " " + extra, p.dir / "v.log");
  return octoclear::readFile(p.dir / "v.log");
}

TEST(ValidateCli, APlannedPlanIsValidWithItsOwnMotionLevel) {
  for (const char* motion : {"point-arm", "robot"}) {
    const Planned p = planned(std::string("validate_cli_ok_") + motion, motion);
    int rc = -1;
    const std::string out = validate(p, p.plan, rc);
    EXPECT_EQ(rc, 0) << out;
    EXPECT_NE(out.find("valid"), std::string::npos) << out;
  }
}

TEST(ValidateCli, ABrokenPlanListsEveryReasonWithStepAndRule) {
  const Planned p = planned("validate_cli_broken", "point-arm");
  auto j = nlohmann::json::parse(octoclear::readFile(p.plan));
  // Two breaks at once: a joint past its limit in the first arm trajectory, a wrong claimed
  // state at the last step.
  int first_arm = -1;
  for (std::size_t i = 0; i < j["actions"].size(); ++i)
    if (j["actions"][i].contains("arm_trajectory") && j["actions"][i]["arm_trajectory"].size() >= 3) {
      first_arm = static_cast<int>(i);
      break;
    }
  ASSERT_GE(first_arm, 0);
  ASSERT_LT(first_arm + 1, static_cast<int>(j["actions"].size()));
  j["actions"][first_arm]["arm_trajectory"][1][4] = 2.0;  // pitch past +pi/2
  auto& last = j["actions"].back()["state_after"]["base"];
  last["x"] = last["x"].get<double>() + 0.2;
  const fs::path bad = p.dir / "bad.json";
  octoclear::writeFileAtomic(bad, j.dump(2));
  int rc = -1;
  const std::string out = validate(p, bad, rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("step " + std::to_string(first_arm + 1) + " [joint-limits]"), std::string::npos) << out;
  EXPECT_NE(out.find("joint pitch at 2"), std::string::npos) << out;
  EXPECT_NE(out.find("step " + std::to_string(j["actions"].size()) + " [state]"), std::string::npos) << out;
  // The point arm's plan checked with the robot's kinematics is not the robot's plan.
  const std::string robot = validate(p, p.plan, rc, "--motion robot");
  EXPECT_EQ(rc, 1) << robot;
}

TEST(ValidateCli, UnreadableOrMalformedFilesAreBadInput) {
  const Planned p = planned("validate_cli_bad_input", "point-arm");
  int rc = -1;
  const fs::path junk = p.dir / "junk.json";
  octoclear::writeFileAtomic(junk, "{ not json");
  std::string out = validate(p, junk, rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find(junk.string()), std::string::npos) << out;

  auto j = nlohmann::json::parse(octoclear::readFile(p.plan));
  j["actions"][0].erase("state_after");
  const fs::path missing = p.dir / "missing.json";
  octoclear::writeFileAtomic(missing, j.dump());
  out = validate(p, missing, rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("actions[0]"), std::string::npos) << out;
  EXPECT_NE(out.find("state_after"), std::string::npos) << out;

  j = nlohmann::json::parse(octoclear::readFile(p.plan));
  j["target"] = "one";
  const fs::path typed = p.dir / "typed.json";
  octoclear::writeFileAtomic(typed, j.dump());
  out = validate(p, typed, rc);
  EXPECT_EQ(rc, 2) << out;

  j = nlohmann::json::parse(octoclear::readFile(p.plan));
  j["motion"] = "teleport";
  const fs::path unknown = p.dir / "unknown.json";
  octoclear::writeFileAtomic(unknown, j.dump());
  out = validate(p, unknown, rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("motion"), std::string::npos) << out;
  // The same plan with the motion level given: valid.
  out = validate(p, unknown, rc, "--motion point-arm");
  EXPECT_EQ(rc, 0) << out;

  out = validate(p, p.dir / "absent.json", rc);
  EXPECT_EQ(rc, 2) << out;
}

}  // namespace
