// `octoclear run` from the command line: the embedded default end to end, its files and exit
// codes, target choice, refusing to mix outputs, bad input, recorded clouds.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <nlohmann/json.hpp>

#include "e2e_cli_support.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear/world_model/scene_io.h"

namespace octoclear::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// A JSON document without its measured times (keys "time_s" and "times_ms").
json withoutTimes(json j) {
  if (j.is_object()) {
    j.erase("time_s");
    j.erase("times_ms");
    for (auto& [k, v] : j.items()) v = withoutTimes(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = withoutTimes(v);
  }
  return j;
}

/// The embedded default (no arguments but --out), run once for the suite.
class RunCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: ctest runs each test in its own process, in parallel.
    dir_ = new fs::path(scratchDir("run_cli_default_" + std::to_string(::getpid())));
    // Exactly what scripts/demo.sh runs: the defaults (unknown space free; the static map's
    // occupied voxels and the assumption are still planned against).
    result_ = new CommandResult(runOctoclear({"run", "--out", (*dir_ / "out").string()}, *dir_));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
    delete result_;
  }
  static fs::path out() { return *dir_ / "out"; }
  static fs::path* dir_;
  static CommandResult* result_;
};
fs::path* RunCli::dir_ = nullptr;
CommandResult* RunCli::result_ = nullptr;

TEST_F(RunCli, DefaultSceneGivesAValidatedPlanAndTheReport) {
  ASSERT_EQ(result_->exit_code, 0) << result_->out << result_->err;
  for (const char* f : {"input_scene.json", "input_cloud.pcd", "scene.json", "labels.pcd",
                        "perception.png", "map.bt", "map.bt.owners", "plan.json", "plan.txt",
                        "report.png", "report.md", "run.json"})
    EXPECT_TRUE(fs::exists(out() / f)) << f;
  const json run = json::parse(slurp(out() / "run.json"));
  EXPECT_EQ(run["format"], "octoclear.run/1");
  EXPECT_EQ(run["input"]["kind"], "generated");
  EXPECT_TRUE(run["plan"]["success"].get<bool>());
  EXPECT_TRUE(run["plan"]["validated"].get<bool>());
  EXPECT_GE(run["plan"]["plan_actions"].get<int>(), 1);
  EXPECT_GE(run["plan"]["obstacles_moved"].get<int>(), 1) << "the demo scene's target is blocked";
  // The scene that was planned on is the perceived one, and it names the target.
  const json scene = json::parse(slurp(out() / "scene.json"));
  ASSERT_TRUE(scene["target_id"].is_number_integer());
  EXPECT_EQ(run["target_id"], scene["target_id"]);
  EXPECT_FALSE(scene["perception"].is_null());
  // Perception found (nearly) every generated object.
  const int gt = run["ground_truth_objects"].get<int>();
  EXPECT_EQ(gt, 25) << "the embedded default: paper preset, 25 objects, seed 3";
  EXPECT_GE(run["objects_found"].get<int>(), gt - 3);
  // The report names the phases and the terminal summary is short.
  const std::string md = slurp(out() / "report.md");
  for (const char* s : {"## What was seen", "## What was planned", "## Time per phase", "perceive", "plan"})
    EXPECT_NE(md.find(s), std::string::npos) << s;
  EXPECT_NE(result_->out.find("outcome:"), std::string::npos) << result_->out;
  EXPECT_LT(std::count(result_->out.begin(), result_->out.end(), '\n'), 12);
  const std::string png = slurp(out() / "report.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST_F(RunCli, SameCommandGivesTheSameFiles) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  // Two runs of the same command. The point-arm motion level: the robot's OMPL calls are
  // time-limited, so their outcome depends on the machine's load (reported to motion/tamp).
  const fs::path dir = scratchDir("run_cli_again");
  const auto r = runOctoclear({"run", "--motion", "point-arm", "--out", (dir / "a").string()}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto r2 = runOctoclear({"run", "--motion", "point-arm", "--out", (dir / "out").string()}, dir);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  for (const char* f : {"input_cloud.pcd", "scene.json", "labels.pcd", "map.bt", "map.bt.owners"}) {
    EXPECT_EQ(slurp(dir / "out" / f), slurp(out() / f)) << f << " differs from the robot run's";
    EXPECT_EQ(slurp(dir / "out" / f), slurp(dir / "a" / f)) << f << " differs between two runs";
  }
  // The listing ends with the measured planning time; the rest must be identical.
  const std::regex time_s(", [0-9.]+ s\n$");
  EXPECT_EQ(std::regex_replace(slurp(dir / "out" / "plan.txt"), time_s, ""),
            std::regex_replace(slurp(dir / "a" / "plan.txt"), time_s, ""));
  // plan.json holds measured times ("time_s"); everything else must be identical.
  EXPECT_EQ(withoutTimes(json::parse(slurp(dir / "out" / "plan.json"))),
            withoutTimes(json::parse(slurp(dir / "a" / "plan.json"))));
}

TEST_F(RunCli, NoPicturesDrawsNothingAndChangesNoOtherOutput) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path dir = scratchDir("run_cli_no_pictures");
  // Point arm: fast, and the perception outputs do not depend on the motion level.
  const auto r = runOctoclear({"run", "--no-pictures", "--motion", "point-arm", "--out", (dir / "out").string()}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "perception.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "report.png"));
  EXPECT_EQ(slurp(dir / "out" / "report.md").find("report.png"), std::string::npos);
  for (const char* f : {"input_cloud.pcd", "scene.json", "labels.pcd", "map.bt", "map.bt.owners"})
    EXPECT_EQ(slurp(dir / "out" / f), slurp(out() / f)) << f;
}

TEST_F(RunCli, RefusesANonEmptyOutputUnlessOverwrite) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const fs::path dir = scratchDir("run_cli_refuse");
  fs::copy(out(), dir / "out");
  std::ofstream(dir / "out" / "notes.txt") << "mine\n";
  const auto before = slurp(dir / "out" / "plan.json");
  const auto refused = runOctoclear({"run", "--out", (dir / "out").string()}, dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--overwrite"), std::string::npos) << refused.err;
  EXPECT_EQ(slurp(dir / "out" / "plan.json"), before);
  // --overwrite replaces the old outputs and leaves other files alone; a plan.json is there
  // only when this run found a plan (no stale one from the earlier run).
  const auto over = runOctoclear({"run", "--seed", "2", "--objects", "15", "--motion", "point-arm", "--out",
                                  (dir / "out").string(), "--overwrite"}, dir);
  EXPECT_TRUE(over.exit_code == 0 || over.exit_code == 1) << over.err;
  EXPECT_EQ(slurp(dir / "out" / "notes.txt"), "mine\n");
  const json run = json::parse(slurp(dir / "out" / "run.json"));
  EXPECT_EQ(run["input"]["source"].get<std::string>().find("15 objects, seed 2") != std::string::npos, true);
  EXPECT_EQ(fs::exists(dir / "out" / "plan.json"), run["plan"]["success"].get<bool>());
}

TEST_F(RunCli, TargetByIdAndNearestTo) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const auto scene = json::parse(slurp(out() / "scene.json"));
  ASSERT_GE(scene["objects"].size(), 2u);
  const auto& obj = scene["objects"][1];
  const int id = obj["id"].get<int>();
  const fs::path dir = scratchDir("run_cli_target");
  // Plan from the generated ground truth (no perception) with an explicit target.
  const auto r = runOctoclear({"run", "--scene", (out() / "input_scene.json").string(), "--target",
                               "3", "--motion", "point-arm", "--out", (dir / "a").string()}, dir);
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  EXPECT_EQ(json::parse(slurp(dir / "a" / "run.json"))["target_id"], 3);
  EXPECT_EQ(json::parse(slurp(dir / "a" / "run.json"))["perception_status"], "not_run");
  // nearest-to the position of a perceived object picks that object (same generated scene).
  const auto& pos = obj["X_WO"]["translation_m"];
  const std::string xy = std::to_string(pos[0].get<double>()) + "," + std::to_string(pos[1].get<double>());
  const auto n = runOctoclear({"run", "--target", "nearest-to", xy, "--motion", "point-arm", "--out",
                               (dir / "b").string()}, dir);
  EXPECT_TRUE(n.exit_code == 0 || n.exit_code == 1) << n.err;
  EXPECT_EQ(json::parse(slurp(dir / "b" / "run.json"))["target_id"].get<int>(), id) << n.out;
}

// A generated counter's wall is in its cloud and perception finds it; the same cloud run as a
// recorded one gets it from perception too, and --walls states the walls exactly, checked like
// a scene file's.
TEST(RunCliInput, WallsArePerceivedOrComeFromTheCommandLine) {
  const fs::path dir = scratchDir("run_cli_walls");
  auto r = runOctoclear({"run", "--preset", "paper-counter", "--objects", "15", "--seed", "15019", "--motion",
                         "point-arm", "--out", (dir / "a").string()}, dir);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  EXPECT_EQ(json::parse(slurp(dir / "a" / "scene.json"))["table"]["walls"], json::array({"+y"}));
  const json seen = json::parse(slurp(dir / "a" / "run.json"));
  EXPECT_EQ(seen["walls"], json::array({"+y"}));
  ASSERT_EQ(seen["walls_source"].size(), 1u);
  EXPECT_EQ(seen["walls_source"][0].get<std::string>().rfind("+y: seen, a vertical plane", 0), 0u) << seen["walls_source"];
  const std::string cloud = (dir / "a" / "input_cloud.pcd").string();
  r = runOctoclear({"run", "--cloud", cloud, "--motion", "point-arm", "--out", (dir / "recorded").string()}, dir);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  EXPECT_EQ(json::parse(slurp(dir / "recorded" / "scene.json"))["table"]["walls"], json::array({"+y"}));
  EXPECT_NE(slurp(dir / "recorded" / "report.md").find("- wall: +y: seen"), std::string::npos);
  r = runOctoclear({"run", "--cloud", cloud, "--walls", "+y,-x", "--motion", "point-arm", "--out",
                    (dir / "b").string()}, dir);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  EXPECT_EQ(json::parse(slurp(dir / "b" / "scene.json"))["table"]["walls"], json::array({"+y", "-x"}));
  r = runOctoclear({"run", "--cloud", cloud, "--walls", "+y,-y", "--out", (dir / "c").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("between the table and the robot"), std::string::npos) << r.err;
  r = runOctoclear({"run", "--cloud", cloud, "--walls", "back", "--out", (dir / "d").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--walls"), std::string::npos) << r.err;
}

// A generated `paper` scene of n objects (seed 1) that names no target, as a recorded cloud.
world_model::Scene sceneWithoutTarget(int n) {
  auto gc = world_model::generatorPreset("paper");
  gc.objects = n;
  gc.seed = 1;
  world_model::Scene scene = world_model::generateScene(gc);
  scene.target_id.reset();
  return scene;
}

// A scene without a target (a recorded cloud names none): the auto rule takes the farthest
// object the robot could pick up. The farthest here is a bowl wider than the gripper opens,
// the next a can seen by only 100 points (hidden behind others, as a target often is); the
// rule skips the bowl only. `--target farthest` takes the bowl.
TEST(RunCliInput, AutoTargetIsTheFarthestObjectTheRobotCouldPickUp) {
  const fs::path dir = scratchDir("run_cli_auto_target");
  world_model::Scene scene = sceneWithoutTarget(3);
  ASSERT_EQ(scene.objects.size(), 3u);
  auto place = [&](world_model::MovableObject& o, double x, double y, double r, int points) {
    o.shape = world_model::Shape::cylinder(r, 0.15);
    o.X_WO = poseFromXYZYaw(x, y, 0.075, 0.0);  // the frame's z = 0 is the table top
    o.point_count = points;
  };
  place(scene.objects[0], 0.0, 0.25, 0.08, 5000);   // the bowl: 16 cm across
  place(scene.objects[1], 0.3, 0.15, 0.035, 100);   // next farthest, barely seen
  place(scene.objects[2], -0.3, 0.10, 0.035, 5000);  // a can
  world_model::saveScene(dir / "scene.json", scene);
  auto r = runOctoclear({"run", "--scene", (dir / "scene.json").string(), "--out", (dir / "a").string()}, dir);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  json run = json::parse(slurp(dir / "a" / "run.json"));
  EXPECT_EQ(run["target_id"], scene.objects[1].id);
  EXPECT_NE(run["target_rule"].get<std::string>().find("among the 2 of 3"), std::string::npos) << run["target_rule"];
  r = runOctoclear({"run", "--scene", (dir / "scene.json").string(), "--target", "farthest", "--out",
                    (dir / "b").string()}, dir);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  run = json::parse(slurp(dir / "b" / "run.json"));
  EXPECT_EQ(run["target_id"], scene.objects[0].id);
}

TEST(RunCliInput, AutoTargetSkipsAFartherObjectTheArmCannotReach) {
  // A tall box only 6 cm deep across y in the middle of the table: the fingers close along y,
  // so the hand must come along x, from a short end of the table 0.6 m away, or sideways from
  // a long side 0.3 m away. Its centre lies in the workspace from the long side, so the cheap
  // filter keeps it; IK does not reach it.
  const fs::path dir = scratchDir("run_cli_auto_target_reach");
  world_model::Scene scene = sceneWithoutTarget(2);
  ASSERT_EQ(scene.objects.size(), 2u);
  scene.objects[0].shape = world_model::Shape::box(0.15, 0.06, 0.24);
  scene.objects[0].X_WO = poseFromXYZYaw(0.0, 0.05, 0.12, 0.0);
  scene.objects[1].shape = world_model::Shape::cylinder(0.035, 0.15);
  scene.objects[1].X_WO = poseFromXYZYaw(0.25, -0.2, 0.075, 0.0);  // nearer the robot
  world_model::saveScene(dir / "scene.json", scene);
  auto r = runOctoclear({"run", "--scene", (dir / "scene.json").string(), "--target", "0", "--out",
                         (dir / "box").string()}, dir);
  ASSERT_EQ(r.exit_code, 1) << r.err;  // the box itself: no plan, out of reach
  EXPECT_EQ(json::parse(slurp(dir / "box" / "run.json"))["plan"]["status"], "target_unreachable");
  r = runOctoclear({"run", "--scene", (dir / "scene.json").string(), "--out", (dir / "auto").string()}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json run = json::parse(slurp(dir / "auto" / "run.json"));
  EXPECT_EQ(run["target_id"], scene.objects[1].id);
  EXPECT_NE(run["target_rule"].get<std::string>().find("among the 2 of 2"), std::string::npos) << run["target_rule"];
  EXPECT_NE(run["target_rule"].get<std::string>().find("after 1 farther one the arm cannot reach"), std::string::npos)
      << run["target_rule"];
}

TEST(RunCliInput, BadInputIsExitTwoWithAReason) {
  const fs::path dir = scratchDir("run_cli_bad");
  auto r = runOctoclear({"run", "--cloud", (dir / "missing.pcd").string(), "--out", (dir / "o").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
  r = runOctoclear({"run", "--method", "astar", "--out", (dir / "o2").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
  r = runOctoclear({"run", "--target", "999", "--out", (dir / "o3").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no object 999"), std::string::npos) << r.err;
  r = runOctoclear({"run", "--target", "nearest-to", "abc", "--out", (dir / "o4").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("X,Y"), std::string::npos) << r.err;
  std::ofstream(dir / "broken.pcd") << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y\n";
  r = runOctoclear({"run", "--cloud", (dir / "broken.pcd").string(), "--out", (dir / "o5").string()}, dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("broken.pcd"), std::string::npos) << r.err;
}

TEST(RunCliInput, AnEmptyTableIsNoResultNotACrash) {
  const fs::path dir = scratchDir("run_cli_empty");
  world_model::Scene scene;  // a table, no objects
  world_model::saveScene(dir / "empty.json", scene);
  const auto r = runOctoclear({"run", "--scene", (dir / "empty.json").string(), "--out", (dir / "o").string()}, dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("nothing to plan"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "o" / "report.md"));
  EXPECT_EQ(json::parse(slurp(dir / "o" / "run.json"))["exit_code"], 1);
}

TEST(RunCliInput, HelpListsEveryFlag) {
  const fs::path dir = scratchDir("run_cli_help");
  const auto r = runOctoclear({"run", "--help"}, dir);
  ASSERT_EQ(r.exit_code, 0);
  for (const char* flag : {"--cloud", "--scene", "--preset", "--objects", "--seed", "--target",
                           "--method", "--sensor-origin", "--perception-config", "--time-budget",
                           "--max-replans", "--out", "--overwrite"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  const auto top = runOctoclear({"--help"}, dir);
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("run"), std::string::npos);
  EXPECT_NE(top.out.find("bench"), std::string::npos);
  EXPECT_NE(top.out.find("Exit codes"), std::string::npos);
}

TEST(RunCliRecorded, RunsOnEveryRecordedCloudWithoutCrashing) {
  const fs::path real = realDatasetsDir();
  if (!fs::exists(real)) GTEST_SKIP() << "recorded clouds not found at " << real;
  struct Case {
    std::string file;
    std::vector<std::string> extra;
  };
  const std::vector<Case> cases{
      {"pcl-data/table_scene_mug_stereo_textured.pcd", {}},
      {"pcl-data/milk_cartoon_all_small_clorox.pcd", {}},
      {"industrial-training/table.pcd", {"--sensor-origin", "0,0,1.5"}},
      {"mosd/learn/learn0.pcd", {}},
      {"mosd/learn/learn40.pcd", {}},
  };
  for (const auto& c : cases) {
    if (!fs::exists(real / c.file)) continue;
    const fs::path dir = scratchDir("run_cli_real_" + fs::path(c.file).stem().string());
    std::vector<std::string> args{"run", "--cloud", (real / c.file).string(), "--motion", "point-arm",
                                  "--out", (dir / "o").string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto r = runOctoclear(args, dir);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << c.file << ": " << r.err;
    ASSERT_TRUE(fs::exists(dir / "o" / "run.json")) << c.file;
    const json run = json::parse(slurp(dir / "o" / "run.json"));
    EXPECT_EQ(run["exit_code"].get<int>(), r.exit_code) << c.file;
    if (r.exit_code == 1) {
      EXPECT_FALSE(r.err.empty()) << c.file << ": exit 1 must say why";
    }
    EXPECT_TRUE(fs::exists(dir / "o" / "report.png")) << c.file;
  }
}

TEST_F(RunCli, DefaultScenePlansAgainstTheStaticMapAndSaysWhatItAssumed) {
  ASSERT_EQ(result_->exit_code, 0) << result_->out << result_->err;
  const json run = json::parse(slurp(out() / "run.json"));
  ASSERT_TRUE(run.contains("static_map")) << "run passes the perceived static map to the motion level";
  const json& sm = run["static_map"];
  EXPECT_EQ(sm["unknown_space"], "free");
  EXPECT_GT(sm["unknown_voxels"].get<int>(), 0);
  EXPECT_EQ(sm["assumed_free_voxels"], sm["unknown_voxels"]);
  const json plan = json::parse(slurp(out() / "plan.json"));
  ASSERT_FALSE(plan["assumptions"].empty());
  EXPECT_NE(plan["assumptions"][0].get<std::string>().find("unknown space assumed free"), std::string::npos);
  EXPECT_TRUE(run["plan"]["validated"].get<bool>()) << "the validator checks the same static map";
  EXPECT_NE(slurp(out() / "report.md").find("## Static map"), std::string::npos);
}

// The conservative policy on the demo scene: every unknown voxel classified, never an internal
// error; when it blocks, the report names the blocking voxels.
TEST(RunCliStaticMap, ObstaclePolicyClassifiesTheUnknownSpaceAndExplainsABlock) {
  const fs::path dir = scratchDir("run_cli_obstacle_" + std::to_string(::getpid()));
  const auto r = runOctoclear({"run", "--unknown-space", "obstacle", "--out", (dir / "out").string()}, dir);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out << r.err;
  const json run = json::parse(slurp(dir / "out" / "run.json"));
  ASSERT_TRUE(run.contains("static_map"));
  const json& sm = run["static_map"];
  EXPECT_EQ(sm["unknown_space"], "obstacle");
  const long classified = sm["shadow_voxels"].get<long>() + sm["occluded_static_voxels"].get<long>() +
                          sm["seen_free_voxels"].get<long>() + sm["unobstructed_voxels"].get<long>() +
                          sm["out_of_view_voxels"].get<long>();
  EXPECT_EQ(classified, sm["unknown_voxels"].get<long>()) << "every unknown voxel has one class";
  EXPECT_GT(sm["shadow_voxels"].get<long>(), 1000) << "25 objects hide space behind them";
  EXPECT_GT(sm["out_of_view_voxels"].get<long>(), 1000) << "the near table edge lies below the head camera's view";
  EXPECT_EQ(sm["obstacle_voxels"].get<long>() + sm["assumed_free_voxels"].get<long>() + sm["seen_free_voxels"].get<long>(),
            sm["unknown_voxels"].get<long>());
  if (!run["plan"]["success"].get<bool>()) {
    EXPECT_FALSE(sm["blocking"].get<std::string>().empty());
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace octoclear::test
