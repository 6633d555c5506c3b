// Runs the built `octoclear` binary: `scene generate` for the "done when" command,
// byte identity, and the errors for bad flags and bad files (exit code 2).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/depth_camera.h"
#include "octoclear/world_model/footprint.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

namespace fs = std::filesystem;
namespace wm = octoclear::world_model;

namespace {

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

RunResult runOctoclear(const std::string& args) {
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

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

double surfaceResidual(const wm::MovableObject& o, const octoclear::Vec3& p_W) {
  const octoclear::Vec3 q = o.X_WO.inverse() * p_W;
  const double dz = std::abs(q.z()) - 0.5 * o.shape.height_m;
  if (o.shape.type == wm::ShapeType::Cylinder) return std::max(std::hypot(q.x(), q.y()) - o.shape.radius_m, dz);
  return std::max({std::abs(q.x()) - 0.5 * o.shape.size_x_m, std::abs(q.y()) - 0.5 * o.shape.size_y_m, dz});
}

}  // namespace

TEST(SceneCli, DoneWhenCommandWritesAValidLabelledScene) {
  const fs::path out = octoclear::test::scratchDir("scene_cli_done") / "s";
  const RunResult r = runOctoclear("scene generate --preset paper --objects 40 --seed 7 --out " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const wm::Scene scene = wm::loadScene(out / "scene.json");  // validates: no overlaps, on the table
  ASSERT_EQ(scene.objects.size(), 40u);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    for (std::size_t k = 0; k < i; ++k) EXPECT_GT(wm::footprintClearance(scene.objects[i], scene.objects[k]), 0.0);
  ASSERT_TRUE(scene.target_id.has_value());
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_EQ(scene.generator->noise_model, "kinect");
  EXPECT_EQ(scene.generator->cloud_file, "cloud.pcd");

  const wm::PointCloud cloud = wm::loadCloud(out / "cloud.pcd");
  ASSERT_EQ(cloud.width, 640u);
  ASSERT_EQ(cloud.height, 480u);
  ASSERT_TRUE(cloud.has_label);
  ASSERT_TRUE(cloud.has_color);
  EXPECT_TRUE(cloud.sensor_pose.isApprox(octoclear::Pose::Identity()));
  // Each object point lies on the surface of the object its label names, within the noise
  // (5 sigma of the Kinect model along the ray).
  wm::DepthCameraConfig noise;
  std::vector<int> count(42, 0);
  for (const auto& p : cloud.points) {
    if (!p.isFinite() || p.label < 2) continue;
    ASSERT_LT(p.label, 42);
    ++count[static_cast<std::size_t>(p.label)];
    const octoclear::Vec3 p_W = scene.camera->X_WC * octoclear::Vec3(p.x, p.y, p.z);
    const double tol = 5.0 * wm::depthNoiseSigma(noise, p.z) * std::sqrt(1.0 + (p.x * p.x + p.y * p.y) / (p.z * p.z));
    EXPECT_LT(std::abs(surfaceResidual(*scene.findObject(p.label - 2), p_W)), tol) << "label " << p.label;
  }
  int visible = 0;
  for (int k = 0; k < 40; ++k) visible += count[static_cast<std::size_t>(2 + k)] > 0 ? 1 : 0;
  EXPECT_GE(visible, 35);
  EXPECT_GT(count[static_cast<std::size_t>(2 + *scene.target_id)], 0);
}

TEST(SceneCli, SameArgumentsGiveByteIdenticalFiles) {
  const fs::path dir = octoclear::test::scratchDir("scene_cli_bytes");
  for (const char* fmt : {"pcd", "ply"}) {
    const std::string args = std::string("scene generate --objects 12 --seed 3 --shapes cylinder,box --format ") + fmt;
    ASSERT_EQ(runOctoclear(args + " --out " + quoted(dir / (std::string("a_") + fmt))).exit_code, 0);
    ASSERT_EQ(runOctoclear(args + " --out " + quoted(dir / (std::string("b_") + fmt))).exit_code, 0);
    const std::string cloud = std::string("cloud.") + fmt;
    EXPECT_EQ(octoclear::readFile(dir / (std::string("a_") + fmt) / "scene.json"),
              octoclear::readFile(dir / (std::string("b_") + fmt) / "scene.json"));
    EXPECT_EQ(octoclear::readFile(dir / (std::string("a_") + fmt) / cloud),
              octoclear::readFile(dir / (std::string("b_") + fmt) / cloud));
  }
  // A different seed gives a different scene.
  ASSERT_EQ(runOctoclear("scene generate --objects 12 --seed 4 --shapes cylinder,box --out " + quoted(dir / "c")).exit_code, 0);
  EXPECT_NE(octoclear::readFile(dir / "a_pcd" / "scene.json"), octoclear::readFile(dir / "c" / "scene.json"));
}

TEST(SceneCli, PlyOutputLoads) {
  const fs::path out = octoclear::test::scratchDir("scene_cli_ply") / "s";
  const RunResult r = runOctoclear("scene generate --preset paper --objects 15 --noise none --format ply --out " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / "cloud.pcd"));
  const wm::PointCloud cloud = wm::loadCloud(out / "cloud.ply");
  EXPECT_EQ(cloud.size(), 640u * 480u);
  EXPECT_TRUE(cloud.has_label);
}

TEST(SceneCli, BadFlagsExitWithCode2) {
  const fs::path out = octoclear::test::scratchDir("scene_cli_flags") / "s";
  struct Case {
    std::string args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"scene generate --objects many --out " + quoted(out), "--objects"},
      {"scene generate --objects -3 --out " + quoted(out), "--objects"},
      {"scene generate --colour red --out " + quoted(out), "--colour"},
      {"scene generate --objects 5", "--out"},
      {"scene generate --noise loud --out " + quoted(out), "--noise"},
      {"scene generate --format xyz --out " + quoted(out), "--format"},
      {"scene generate --preset huge --out " + quoted(out), "huge"},
      {"scene generate --shapes cone --out " + quoted(out), "cone"},
      {"scene generate --objects 5 --target 7 --out " + quoted(out), "--target"},
      {"scene generate --target first --out " + quoted(out), "--target"},
      {"scene generate --min-gap -0.1 --out " + quoted(out), "--min-gap"},
      {"scene generate --fx 0 --out " + quoted(out), "--fx"},
      {"scene generate --seed -1 --out " + quoted(out), "--seed"},
      {"scene generate --camera-width 100000 --out " + quoted(out), "--camera-width"},
      {"scene generate --preset paper --objects 500 --out " + quoted(out), "fitted"},
  };
  for (const auto& c : cases) {
    const RunResult r = runOctoclear(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out)) << "a refused command must not create its output directory";
}

TEST(SceneCli, RefusesNonEmptyOutputWithoutOverwrite) {
  const fs::path out = octoclear::test::scratchDir("scene_cli_overwrite");
  octoclear::writeFileAtomic(out / "keep.txt", "mine");
  RunResult r = runOctoclear("scene generate --objects 3 --out " + quoted(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--overwrite"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "scene.json"));
  r = runOctoclear("scene generate --objects 3 --out " + quoted(out) + " --overwrite");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "scene.json"));
  EXPECT_EQ(octoclear::readFile(out / "keep.txt"), "mine");
}

TEST(SceneCli, OverwriteLeavesNoCloudOfTheOtherFormat) {
  // scene.json names one cloud file; an earlier run's cloud in the other format would not match it.
  const fs::path out = octoclear::test::scratchDir("scene_cli_overwrite_format");
  RunResult r = runOctoclear("scene generate --objects 3 --seed 4 --out " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "cloud.pcd"));
  octoclear::writeFileAtomic(out / "keep.txt", "mine");
  r = runOctoclear("scene generate --objects 3 --seed 5 --format ply --out " + quoted(out) + " --overwrite");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "cloud.ply"));
  EXPECT_FALSE(fs::exists(out / "cloud.pcd"));
  EXPECT_EQ(wm::loadScene(out / "scene.json").generator->cloud_file, "cloud.ply");
  EXPECT_EQ(octoclear::readFile(out / "keep.txt"), "mine");
}

TEST(SceneCli, BadSceneFilesGetClearErrors) {
  const fs::path dir = octoclear::test::scratchDir("scene_cli_files");
  ASSERT_EQ(runOctoclear("scene generate --objects 4 --seed 2 --noise none --out " + quoted(dir / "ok")).exit_code, 0);
  std::string text = octoclear::readFile(dir / "ok" / "scene.json");
  RunResult r = runOctoclear("scene validate " + quoted(dir / "ok" / "scene.json"));
  EXPECT_EQ(r.exit_code, 0) << r.output;

  // Object 1 moved onto object 0.
  wm::Scene s = wm::loadScene(dir / "ok" / "scene.json");
  s.objects[1].X_WO.translation().head<2>() = s.objects[0].X_WO.translation().head<2>();
  octoclear::writeFileAtomic(dir / "overlap.json", wm::sceneToJson(s));
  r = runOctoclear("scene validate " + quoted(dir / "overlap.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("overlap.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("object 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("objects[1].X_WO"), std::string::npos) << r.output;

  // A truncated file.
  octoclear::writeFileAtomic(dir / "cut.json", text.substr(0, text.size() / 3));
  r = runOctoclear("scene render --scene " + quoted(dir / "cut.json") + " --out " + quoted(dir / "r"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("cut.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not valid JSON"), std::string::npos) << r.output;

  // A missing file.
  r = runOctoclear("scene validate " + quoted(dir / "absent.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("absent.json"), std::string::npos) << r.output;

  // Rendering into the input's own directory is refused.
  r = runOctoclear("scene render --scene " + quoted(dir / "ok" / "scene.json") + " --out " + quoted(dir / "ok") + " --overwrite");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(octoclear::readFile(dir / "ok" / "scene.json"), text);
}

TEST(SceneCli, RenderReproducesGenerate) {
  // generate = generator + renderer; render of its scene.json with the same noise and seed
  // gives the same cloud bytes.
  const fs::path dir = octoclear::test::scratchDir("scene_cli_render");
  ASSERT_EQ(runOctoclear("scene generate --preset paper --objects 15 --seed 9 --out " + quoted(dir / "g")).exit_code, 0);
  const RunResult r = runOctoclear("scene render --scene " + quoted(dir / "g" / "scene.json") + " --out " + quoted(dir / "r"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(octoclear::readFile(dir / "g" / "cloud.pcd"), octoclear::readFile(dir / "r" / "cloud.pcd"));
  EXPECT_EQ(octoclear::readFile(dir / "g" / "scene.json"), octoclear::readFile(dir / "r" / "scene.json"));
}
