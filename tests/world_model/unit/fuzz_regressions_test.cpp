// Inputs the fuzz targets found (tests/fuzz/regressions/<reader>/): each must load or end in
// octoclear::Error. Under the sanitizer build (scripts/test.sh) a crash, a leak or undefined
// behaviour fails the test.
#include <gtest/gtest.h>

#include <filesystem>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

namespace fs = std::filesystem;
namespace wm = octoclear::world_model;

namespace {
std::vector<fs::path> inputsOf(const std::string& reader) {
  std::vector<fs::path> out;
  const fs::path dir = fs::path(OCTOCLEAR_SOURCE_DIR) / "tests" / "fuzz" / "regressions" / reader;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST(FuzzRegressions, CloudReadersEndInDataOrAnError) {
  const fs::path dir = octoclear::test::scratchDir("fuzz_regressions_cloud");
  for (const char* reader : {"pcd", "ply"}) {
    for (const auto& in : inputsOf(reader)) {
      // The reader chooses the format by the extension.
      const fs::path copy = dir / ("input." + std::string(reader));
      octoclear::writeFileAtomic(copy, octoclear::readFile(in));
      try {
        (void)wm::loadCloud(copy);
      } catch (const octoclear::Error&) {
      }
      SUCCEED() << in;
    }
  }
}

TEST(FuzzRegressions, SceneReaderEndsInASceneOrAnError) {
  for (const auto& in : inputsOf("scene")) {
    try {
      (void)wm::sceneFromJson(octoclear::readFile(in), in.string());
    } catch (const octoclear::Error&) {
    }
  }
}

TEST(FuzzRegressions, OutOfRangeValuesInACloudAreClampedNotUndefined) {
  const fs::path dir = octoclear::test::scratchDir("fuzz_regressions_clamp");
  octoclear::writeFileAtomic(dir / "c.pcd",
                             "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                             "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                             "1e300 0 1 3e9\n0 -1e300 1 nan\n");
  const wm::PointCloud c = wm::loadCloud(dir / "c.pcd");
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_TRUE(std::isinf(c.points[0].x));
  EXPECT_EQ(c.points[0].label, std::numeric_limits<std::int32_t>::max());
  EXPECT_TRUE(std::isinf(c.points[1].y));
  EXPECT_EQ(c.points[1].label, 0);
}
