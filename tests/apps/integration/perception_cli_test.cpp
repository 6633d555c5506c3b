#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "../../perception/synthetic_scenes.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

namespace octoclear {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = test::octoclearBinary().string() + " " + args + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(PerceptionCli, PerceiveWritesTheFourOutputsAndRefusesToOverwrite) {
  const auto dir = test::scratchDir("perception_cli");
  world_model::saveCloud(dir / "cloud.pcd", test::render(test::threeObjectScene(), true));
  const fs::path out = dir / "out";
  ASSERT_EQ(run("perceive --cloud " + (dir / "cloud.pcd").string() + " --out " + out.string(), dir / "log1"), 0)
      << slurp(dir / "log1");
  for (const char* f : {"scene.json", "labels.pcd", "map.bt", "map.bt.owners", "perception.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  world_model::SceneValidationOptions loose;
  loose.support_tolerance_m = 0.01;
  const auto scene = world_model::loadScene(out / "scene.json", loose);
  EXPECT_EQ(scene.objects.size(), 3u);
  const auto labels = world_model::loadCloud(out / "labels.pcd");
  EXPECT_TRUE(labels.has_label);
  EXPECT_EQ(labels.width, 640u);
  EXPECT_EQ(labels.height, 480u);
  // Existing, non-empty output directory: refused (2) unless --overwrite.
  EXPECT_EQ(run("perceive --cloud " + (dir / "cloud.pcd").string() + " --out " + out.string(), dir / "log2"), 2);
  EXPECT_NE(slurp(dir / "log2").find("--overwrite"), std::string::npos);
  EXPECT_EQ(run("perceive --cloud " + (dir / "cloud.pcd").string() + " --out " + out.string() + " --overwrite",
                dir / "log3"),
            0);
  // eval perception on the labelled input.
  EXPECT_EQ(run("eval perception --cloud " + (dir / "cloud.pcd").string() + " --csv " + (dir / "e.csv").string(),
                dir / "log4"),
            0)
      << slurp(dir / "log4");
  EXPECT_NE(slurp(dir / "e.csv").find("file,scheme,gt_label"), std::string::npos);
  EXPECT_NE(slurp(dir / "log4").find("mean IoU"), std::string::npos);
  // The OSD figures, the per-file CSV and the saved labels (the objects, as perceive writes them).
  EXPECT_EQ(run("eval perception --cloud " + (dir / "cloud.pcd").string() + " --files-csv " + (dir / "f.csv").string() +
                    " --save-labels " + (dir / "lab").string(),
                dir / "log5"),
            0)
      << slurp(dir / "log5");
  EXPECT_NE(slurp(dir / "log5").find("OSD overlap"), std::string::npos) << slurp(dir / "log5");
  EXPECT_NE(slurp(dir / "f.csv").find("overlap_f,osd_objects,obj75"), std::string::npos);
  const auto saved = world_model::loadCloud(dir / "lab" / "cloud.labels.pcd");
  const auto perceived = world_model::loadCloud(out / "labels.pcd");
  ASSERT_EQ(saved.points.size(), perceived.points.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < saved.points.size(); ++i) same += saved.points[i].label == perceived.points[i].label ? 1 : 0;
  EXPECT_EQ(same, saved.points.size());
  EXPECT_TRUE(fs::exists(dir / "lab" / "cloud.parts.pcd"));
}

TEST(PerceptionCli, NoPicturesWritesTheSameOtherOutputsAndRemovesAnOldPicture) {
  const auto dir = test::scratchDir("perception_cli_no_pictures");
  world_model::saveCloud(dir / "cloud.pcd", test::render(test::threeObjectScene(), true));
  const std::string cloud = " --cloud " + (dir / "cloud.pcd").string();
  ASSERT_EQ(run("perceive" + cloud + " --out " + (dir / "a").string(), dir / "log1"), 0) << slurp(dir / "log1");
  ASSERT_TRUE(fs::exists(dir / "a" / "perception.png"));
  // Into the same folder without pictures: the old picture goes, the rest is byte-identical.
  fs::create_directories(dir / "b");
  for (const char* f : {"scene.json", "labels.pcd", "map.bt", "map.bt.owners"}) fs::copy_file(dir / "a" / f, dir / "b" / f);
  ASSERT_EQ(run("perceive" + cloud + " --out " + (dir / "a").string() + " --overwrite --no-pictures", dir / "log2"), 0)
      << slurp(dir / "log2");
  EXPECT_FALSE(fs::exists(dir / "a" / "perception.png"));
  for (const char* f : {"scene.json", "labels.pcd", "map.bt", "map.bt.owners"})
    EXPECT_EQ(slurp(dir / "a" / f), slurp(dir / "b" / f)) << f;
}

TEST(PerceptionCli, PerceivePrintsNothingOnStderrWhenAllGoesWell) {
  // Library code must not print: OctoMap's writer reports its progress on stderr.
  const auto dir = test::scratchDir("perception_cli_quiet");
  world_model::saveCloud(dir / "cloud.pcd", test::render(test::threeObjectScene(), true));
  const std::string cmd = test::octoclearBinary().string() + " perceive --cloud " + (dir / "cloud.pcd").string() +
                          " --out " + (dir / "out").string() + " > " + (dir / "out.txt").string() + " 2> " +
                          (dir / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << slurp(dir / "err.txt");
  EXPECT_EQ(slurp(dir / "err.txt"), "");
}

TEST(PerceptionCli, BadInputsGetExitCodeTwoWithAMessage) {
  const auto dir = test::scratchDir("perception_cli_bad");
  EXPECT_EQ(run("perceive --cloud " + (dir / "missing.pcd").string() + " --out " + (dir / "o").string(), dir / "l1"), 2);
  EXPECT_NE(slurp(dir / "l1").find("missing.pcd"), std::string::npos);
  std::ofstream(dir / "bad.pcd") << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y\n";
  EXPECT_EQ(run("perceive --cloud " + (dir / "bad.pcd").string() + " --out " + (dir / "o").string(), dir / "l2"), 2);
  world_model::saveCloud(dir / "cloud.pcd", test::render(test::threeObjectScene(), false));
  EXPECT_EQ(run("perceive --cloud " + (dir / "cloud.pcd").string() + " --sensor-origin 1,2 --out " +
                    (dir / "o").string(),
                dir / "l3"),
            2);
  std::ofstream(dir / "cfg.json") << R"({"smooth_angle": 3})";
  EXPECT_EQ(run("perceive --cloud " + (dir / "cloud.pcd").string() + " --config " + (dir / "cfg.json").string() +
                    " --out " + (dir / "o").string(),
                dir / "l4"),
            2);
  EXPECT_NE(slurp(dir / "l4").find("smooth_angle"), std::string::npos);
  // An empty table: an expected outcome (1), the empty scene still written.
  world_model::saveCloud(dir / "empty.pcd", test::render(test::tableScene({}), true));
  EXPECT_EQ(run("perceive --cloud " + (dir / "empty.pcd").string() + " --out " + (dir / "e").string(), dir / "l5"), 1);
  EXPECT_TRUE(fs::exists(dir / "e" / "scene.json"));
}

}  // namespace
}  // namespace octoclear
