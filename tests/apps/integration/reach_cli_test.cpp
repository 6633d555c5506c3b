// Runs the built `octoclear reach` on hand-built scenes with known answers.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/robot_conventions.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

namespace fs = std::filesystem;
namespace wm = octoclear::world_model;

namespace {

struct RunResult {
  int exit_code = -1;
  std::string output;
};

RunResult run(const std::string& args) {
  const std::string cmd = "'" + octoclear::test::octoclearBinary().string() + "' " + args + " 2>&1";
  RunResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

wm::MovableObject cyl(int id, double x, double y, double r, double h) {
  wm::MovableObject o;
  o.id = id;
  o.name = "object" + std::to_string(id);
  o.shape = wm::Shape::cylinder(r, h);
  o.X_WO = octoclear::poseFromXYZYaw(x, y, h / 2, 0.0);
  return o;
}

// Target right in front of the robot's arm, a second object "wall" of cylinders on the robot side.
fs::path writeScene(const fs::path& dir, bool with_blockers) {
  wm::Scene s;
  s.robot = wm::defaultRobotPlacement(s.table);
  s.robot.torso_lift_m = 0.2;
  s.objects.push_back(cyl(1, 0.19, 0.0, 0.03, 0.16));
  s.objects.push_back(cyl(9, -0.6, 0.3, 0.03, 0.16));
  if (with_blockers) {
    // a ring of tall objects around the target: every side grasp passes one of them
    int id = 10;
    for (int k = 0; k < 8; ++k) {
      const double a = 2 * M_PI * k / 8;
      s.objects.push_back(cyl(id++, 0.19 + 0.13 * std::cos(a), 0.13 * std::sin(a), 0.035, 0.30));
    }
  }
  s.target_id = 1;
  const fs::path p = dir / "scene.json";
  wm::saveScene(p, s);
  return p;
}

}  // namespace

TEST(ReachCli, FreeTargetCanBeGrasped) {
  const fs::path dir = octoclear::test::scratchDir("reach_cli_free");
  const fs::path scene = writeScene(dir, false);
  const RunResult r = run("reach --scene " + q(scene) + " --object 1 --out " + q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("can be grasped"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(octoclear::readFile(dir / "out" / "reach.json"));
  EXPECT_EQ(j["status"], "Solved");
  EXPECT_TRUE(j["blocking_ids"].empty());
  EXPECT_GT(j["swept_voxels"].get<int>(), 1000);
  EXPECT_GT(fs::file_size(dir / "out" / "reach.png"), 1000u);
  // same seed: byte-identical outputs
  const RunResult r2 = run("reach --scene " + q(scene) + " --object 1 --out " + q(dir / "out2"));
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_EQ(octoclear::readFile(dir / "out" / "reach.json"), octoclear::readFile(dir / "out2" / "reach.json"));
  EXPECT_EQ(octoclear::readFile(dir / "out" / "reach.png"), octoclear::readFile(dir / "out2" / "reach.png"));
  // a non-empty output directory is refused without --overwrite
  EXPECT_EQ(run("reach --scene " + q(scene) + " --object 1 --out " + q(dir / "out")).exit_code, 2);
  EXPECT_EQ(run("reach --scene " + q(scene) + " --object 1 --out " + q(dir / "out") + " --overwrite").exit_code, 0);
}

TEST(ReachCli, BlockedTargetNamesTheBlockersPerGrasp) {
  const fs::path dir = octoclear::test::scratchDir("reach_cli_blocked");
  const fs::path scene = writeScene(dir, true);
  const RunResult r = run("reach --scene " + q(scene) + " --grasps side --time-limit 0.3 --out " + q(dir / "out"));
  ASSERT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("blocked"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(octoclear::readFile(dir / "out" / "reach.json"));
  EXPECT_EQ(j["status"], "Blocked");
  ASSERT_FALSE(j["blocking_ids"].empty());
  for (const auto& id : j["blocking_ids"]) {
    EXPECT_GE(id.get<int>(), 10);  // only ring objects block; never the far object 9 or the target
  }
  EXPECT_EQ(j["per_grasp"].size(), 6u);
}

TEST(ReachCli, BadInputIsExitCodeTwo) {
  const fs::path dir = octoclear::test::scratchDir("reach_cli_bad");
  const fs::path scene = writeScene(dir, false);
  RunResult r = run("reach --scene " + q(scene) + " --object 77");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("77"), std::string::npos);
  r = run("reach --scene " + q(scene) + " --object 1 --grasps sideways");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run("reach --scene " + q(dir / "missing.json"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run("reach --scene " + q(scene) + " --planner Nope");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}
