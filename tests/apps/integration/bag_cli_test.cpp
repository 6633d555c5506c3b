// Bags from the command line: `scene render --bag` writes them, `bag info` lists them,
// `perceive --cloud X.bag` gives the same labels.pcd as the same cloud in PCD, `--all` runs
// every frame, and bad bags get exit 2 with a message naming the bag and the topic. The ROS
// libraries are loaded (through the ROS 1 bag plugin) only by a process that touches a .bag.
#include <gtest/gtest.h>

#include <fstream>

#include "e2e_cli_support.h"

namespace octoclear::test {
namespace {
namespace fs = std::filesystem;

/// A generated scene rendered once into cloud.pcd and into the bag `bag_name` (in its own
/// directory), `frames` frames.
fs::path renderScene(const fs::path& dir, const std::string& bag_name, int frames = 1) {
  EXPECT_EQ(runOctoclear({"scene", "generate", "--preset", "paper", "--objects", "8", "--seed", "5", "--out",
                          (dir / "gen").string(), "--quiet"},
                         dir)
                .exit_code,
            0);
  const fs::path bag = dir / "bag" / bag_name;
  const auto r = runOctoclear({"scene", "render", "--scene", (dir / "gen" / "scene.json").string(), "--out",
                               (dir / "pcd").string(), "--bag", bag.string(), "--frames", std::to_string(frames)},
                              dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return bag;
}

class BagCli : public ::testing::TestWithParam<std::string> {};

TEST_P(BagCli, BagCloudGivesTheSameLabelsAsThePcd) {
  const fs::path dir = scratchDir("bag_cli_same_" + GetParam().substr(1));
  const fs::path bag = renderScene(dir, "scene" + GetParam());
  ASSERT_TRUE(fs::exists(bag));

  const auto info = runOctoclear({"bag", "info", bag.string()}, dir);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("/camera/depth/points"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("sensor_msgs/PointCloud2"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("/tf_static"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("messages:    2"), std::string::npos) << info.out;

  const auto a = runOctoclear({"perceive", "--cloud", (dir / "pcd" / "cloud.pcd").string(), "--out",
                               (dir / "from_pcd").string()},
                              dir);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = runOctoclear({"perceive", "--cloud", bag.string(), "--out", (dir / "from_bag").string()}, dir);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.out.find("camera pose from TF: world -> camera_optical_frame"), std::string::npos) << b.out;
  const std::string la = slurp(dir / "from_pcd" / "labels.pcd"), lb = slurp(dir / "from_bag" / "labels.pcd");
  ASSERT_FALSE(la.empty());
  EXPECT_TRUE(la == lb) << "labels.pcd differ between the PCD and the bag";
}

TEST_P(BagCli, AllFramesWriteOneFolderEachAndASummary) {
  const fs::path dir = scratchDir("bag_cli_all_" + GetParam().substr(1));
  const fs::path bag = renderScene(dir, "frames" + GetParam(), 2);
  const auto r = runOctoclear({"perceive", "--cloud", bag.string(), "--all", "--out", (dir / "all").string()}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("perceive: frame 2/2"), std::string::npos) << r.err;
  for (const char* f : {"frame_00000/labels.pcd", "frame_00001/labels.pcd", "frame_00001/scene.json", "summary.csv"})
    EXPECT_TRUE(fs::exists(dir / "all" / f)) << f;
  const auto lines = readLines(dir / "all" / "summary.csv");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "frame,stamp_s,status,objects,t_read_ms,t_perceive_ms,t_write_ms,t_total_ms");
  EXPECT_EQ(lines[2].rfind("1,1700000000.03333", 0), 0u) << lines[2];
  // Frame 1 by index equals frame 1 of --all.
  const auto one = runOctoclear({"perceive", "--cloud", bag.string(), "--index", "1", "--out",
                                 (dir / "one").string()},
                                dir);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_TRUE(slurp(dir / "one" / "labels.pcd") == slurp(dir / "all" / "frame_00001" / "labels.pcd"));
}

TEST_P(BagCli, BadBagsAndQueriesGetExitTwoNamingTheBagAndTopic) {
  const fs::path dir = scratchDir("bag_cli_bad_" + GetParam().substr(1));
  const fs::path bag = renderScene(dir, "scene" + GetParam());
  auto refused = [&](const std::vector<std::string>& args, const std::vector<std::string>& needles) {
    const auto r = runOctoclear(args, dir);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "' in: " << r.err;
  };
  const std::string out = (dir / "o").string();
  refused({"perceive", "--cloud", bag.string(), "--topic", "/points", "--out", out},
          {bag.string(), "no topic /points", "/camera/depth/points"});
  refused({"perceive", "--cloud", bag.string(), "--topic", "/tf_static", "--out", out},
          {bag.string(), "/tf_static", "expected sensor_msgs/PointCloud2"});
  refused({"perceive", "--cloud", bag.string(), "--index", "5", "--out", out},
          {bag.string(), "/camera/depth/points", "has 1 messages"});
  refused({"perceive", "--cloud", (dir / "pcd" / "cloud.pcd").string(), "--topic", "/x", "--out", out},
          {"is not a bag"});
  // Truncated: half of the file.
  const std::string bytes = slurp(bag);
  fs::create_directories(dir / "cut");
  const fs::path cut = dir / "cut" / bag.filename();
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  refused({"perceive", "--cloud", cut.string(), "--out", out}, {cut.string()});
  refused({"bag", "info", cut.string()}, {cut.string()});
  EXPECT_FALSE(fs::exists(dir / "o"));
}

INSTANTIATE_TEST_SUITE_P(Formats, BagCli, ::testing::Values(".bag", ".db3"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(BagCli, RunPlansOnABagCloud) {
  const fs::path dir = scratchDir("bag_cli_run");
  const fs::path bag = renderScene(dir, "scene.bag");
  const auto r = runOctoclear({"run", "--cloud", bag.string(), "--motion", "point-arm", "--out",
                               (dir / "run").string()},
                              dir);
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  EXPECT_TRUE(fs::exists(dir / "run" / "run.json")) << r.out << r.err;
  EXPECT_NE(slurp(dir / "run" / "run.json").find("scene.bag#/camera/depth/points[0]"), std::string::npos);
}

TEST(BagPlugin, OnlyAProcessReadingARos1BagLoadsTheRosLibraries) {
  const fs::path dir = scratchDir("bag_plugin_loads");
  const fs::path bag = renderScene(dir, "scene.bag");
  fs::create_directories(dir / "ros2");
  ASSERT_EQ(runOctoclear({"scene", "render", "--scene", (dir / "gen" / "scene.json").string(), "--bag",
                          (dir / "ros2" / "scene.db3").string()},
                         dir)
                .exit_code,
            0);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--version"}, {"bag", "info", (dir / "ros2" / "scene.db3").string()},
        {"perceive", "--cloud", (dir / "pcd" / "cloud.pcd").string(), "--out", (dir / "p").string(), "--no-pictures"}}) {
    const auto r = runOctoclearTraced(args, dir);
    EXPECT_EQ(r.exit_code, 0) << args[0];
    EXPECT_NE(r.err.find("file=libstdc++"), std::string::npos) << "no loader trace: " << r.err.substr(0, 500);
    for (const char* lib : {"liboctoclear_bag_ros1", "librosbag_storage", "libpython"})
      EXPECT_EQ(r.err.find(lib), std::string::npos) << args[0] << " loaded " << lib;
  }
  const auto r = runOctoclearTraced({"bag", "info", bag.string()}, dir);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("liboctoclear_bag_ros1.so"), std::string::npos);
  EXPECT_NE(r.err.find("librosbag_storage"), std::string::npos);
}

TEST(BagPlugin, WithoutItARos1BagIsExitTwoNamingThePluginAndItsFolder) {
  const fs::path dir = scratchDir("bag_plugin_missing");
  const fs::path bag = renderScene(dir, "scene.bag");
  fs::create_directories(dir / "empty");
  ::setenv("OCTOCLEAR_PLUGIN_DIR", (dir / "empty").c_str(), 1);
  const auto read = runOctoclear({"perceive", "--cloud", bag.string(), "--out", (dir / "p").string()}, dir);
  const auto info = runOctoclear({"bag", "info", bag.string()}, dir);
  const auto write = runOctoclear({"scene", "render", "--scene", (dir / "gen" / "scene.json").string(), "--bag",
                                   (dir / "new.bag").string()},
                                  dir);
  const auto pcd = runOctoclear({"perceive", "--cloud", (dir / "pcd" / "cloud.pcd").string(), "--out",
                                 (dir / "q").string(), "--no-pictures"},
                                dir);
  ::unsetenv("OCTOCLEAR_PLUGIN_DIR");
  for (const CommandResult* r : {&read, &info, &write}) {
    EXPECT_EQ(r->exit_code, 2) << r->out << r->err;
    for (const std::string& needle : {std::string("liboctoclear_bag_ros1.so"), (dir / "empty").string(),
                                      std::string("OCTOCLEAR_PLUGIN_DIR"), std::string(".bag")})
      EXPECT_NE(r->err.find(needle), std::string::npos) << "missing '" << needle << "' in: " << r->err;
  }
  EXPECT_NE(read.err.find(bag.string()), std::string::npos) << read.err;
  EXPECT_FALSE(fs::exists(dir / "p"));
  EXPECT_FALSE(fs::exists(dir / "new.bag"));
  EXPECT_EQ(pcd.exit_code, 0) << "a PCD needs no plugin: " << pcd.err;
}

}  // namespace
}  // namespace octoclear::test
