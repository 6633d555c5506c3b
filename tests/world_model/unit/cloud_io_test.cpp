#include "octoclear/world_model/cloud_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "../../../world_model/src/lzf.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear_test_paths.h"

using namespace octoclear::world_model;
namespace fs = std::filesystem;

namespace {

PointCloud makeCloud(bool organized, bool color, bool label) {
  PointCloud c;
  c.width = organized ? 7 : 35;
  c.height = organized ? 5 : 1;
  c.has_color = color;
  c.has_label = label;
  c.sensor_pose = octoclear::poseFromXYZYaw(0.1, -0.2, 1.5, 0.3);
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-2.f, 2.f);
  for (std::uint32_t i = 0; i < c.width * c.height; ++i) {
    CloudPoint p;
    if (i % 6 != 3) {  // every sixth point is invalid, as a sensor leaves them
      p.x = u(rng);
      p.y = u(rng);
      p.z = u(rng);
    }
    p.r = static_cast<std::uint8_t>(i * 7);
    p.g = static_cast<std::uint8_t>(255 - i);
    p.b = static_cast<std::uint8_t>(i * 13);
    p.label = static_cast<std::int32_t>(i % 5);
    c.points.push_back(p);
  }
  return c;
}

void expectSameCloud(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.has_color, b.has_color);
  EXPECT_EQ(a.has_label, b.has_label);
  EXPECT_TRUE(a.sensor_pose.isApprox(b.sensor_pose, 1e-12));
  // (viewpoints are written with 15 significant digits)
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto& p = a.points[i];
    const auto& q = b.points[i];
    EXPECT_EQ(p.isFinite(), q.isFinite()) << "point " << i;
    if (p.isFinite()) {
      EXPECT_EQ(p.x, q.x) << "point " << i;
      EXPECT_EQ(p.y, q.y);
      EXPECT_EQ(p.z, q.z);
    }
    if (a.has_color) {
      EXPECT_EQ(p.r, q.r) << "point " << i;
      EXPECT_EQ(p.g, q.g);
      EXPECT_EQ(p.b, q.b);
    }
    if (a.has_label) {
      EXPECT_EQ(p.label, q.label) << "point " << i;
    }
  }
}

}  // namespace

class CloudRoundTrip : public ::testing::TestWithParam<std::tuple<CloudFormat, bool, bool, bool>> {};

TEST_P(CloudRoundTrip, SaveThenLoadGivesTheSameCloudAndTheSameBytes) {
  const auto [format, organized, color, label] = GetParam();
  const bool ply = format == CloudFormat::PlyAscii || format == CloudFormat::PlyBinary;
  // One scratch folder per case: ctest runs the cases in parallel.
  const fs::path dir = octoclear::test::scratchDir(
      "cloud_round_trip_" + std::to_string(static_cast<int>(format)) + (organized ? "o" : "u") +
      (color ? "c" : "") + (label ? "l" : ""));
  const fs::path file = dir / (ply ? "c.ply" : "c.pcd");
  const PointCloud cloud = makeCloud(organized, color, label);
  saveCloud(file, cloud, format);
  const PointCloud back = loadCloud(file);
  expectSameCloud(cloud, back);
  // Deterministic: writing the loaded cloud again gives the same bytes.
  const fs::path again = dir / (ply ? "d.ply" : "d.pcd");
  saveCloud(again, back, format);
  EXPECT_EQ(octoclear::readFile(file), octoclear::readFile(again));
}

INSTANTIATE_TEST_SUITE_P(
    AllFormats, CloudRoundTrip,
    ::testing::Combine(::testing::Values(CloudFormat::PcdAscii, CloudFormat::PcdBinary,
                                         CloudFormat::PcdBinaryCompressed, CloudFormat::PlyAscii,
                                         CloudFormat::PlyBinary),
                       ::testing::Bool(), ::testing::Bool(), ::testing::Bool()));

TEST(Lzf, CompressDecompressRoundTripOnRepetitiveAndRandomData) {
  std::vector<std::uint8_t> data;
  std::mt19937 rng(3);
  for (int i = 0; i < 50000; ++i) data.push_back(static_cast<std::uint8_t>(i % 17 == 0 ? rng() : i / 100));
  for (int i = 0; i < 20000; ++i) data.push_back(static_cast<std::uint8_t>(rng()));
  const auto packed = detail::lzfCompress(data.data(), data.size());
  EXPECT_LT(packed.size(), data.size());
  std::vector<std::uint8_t> out;
  ASSERT_TRUE(detail::lzfDecompress(packed.data(), packed.size(), out, data.size()));
  EXPECT_EQ(out, data);
  // A stream cut short does not decompress to the announced size.
  std::vector<std::uint8_t> cut(packed.begin(), packed.begin() + packed.size() / 2);
  EXPECT_FALSE(detail::lzfDecompress(cut.data(), cut.size(), out, data.size()));
}

TEST(CloudIo, ReadsAHandWrittenAsciiPcd) {
  const fs::path dir = octoclear::test::scratchDir("cloud_ascii");
  octoclear::writeFileAtomic(dir / "a.pcd",
                             "# comment\nVERSION .7\nFIELDS x y z rgba label\nSIZE 4 4 4 4 4\n"
                             "TYPE F F F U U\nCOUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                             "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                             "1 2 3 4278255360 21\nnan nan nan 0 0\n");
  const PointCloud c = loadCloud(dir / "a.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_TRUE(c.has_color);
  EXPECT_TRUE(c.has_label);
  EXPECT_FLOAT_EQ(c.points[0].z, 3.f);
  EXPECT_EQ(c.points[0].a, 255);
  EXPECT_EQ(c.points[0].g, 255);
  EXPECT_EQ(c.points[0].r, 0);
  EXPECT_EQ(c.points[0].label, 21);
  EXPECT_FALSE(c.points[1].isFinite());
}

TEST(CloudIo, BadFilesGiveErrorsNamingTheFileAndTheProblem) {
  const fs::path dir = octoclear::test::scratchDir("cloud_bad");
  const PointCloud cloud = makeCloud(true, true, true);
  auto expectError = [](const fs::path& p, const std::string& needle) {
    try {
      loadCloud(p);
      ADD_FAILURE() << "no error for " << p;
    } catch (const octoclear::Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(p.filename().string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    }
  };
  for (auto format : {CloudFormat::PcdBinary, CloudFormat::PcdBinaryCompressed}) {
    saveCloud(dir / "full.pcd", cloud, format);
    std::string bytes = octoclear::readFile(dir / "full.pcd");
    octoclear::writeFileAtomic(dir / "truncated.pcd", bytes.substr(0, bytes.size() - 40));
    expectError(dir / "truncated.pcd", "truncated");
  }
  saveCloud(dir / "full.ply", cloud, CloudFormat::PlyBinary);
  std::string ply = octoclear::readFile(dir / "full.ply");
  octoclear::writeFileAtomic(dir / "truncated.ply", ply.substr(0, ply.size() - 10));
  expectError(dir / "truncated.ply", "truncated");
  octoclear::writeFileAtomic(dir / "header.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectError(dir / "header.pcd", "different numbers of fields");
  octoclear::writeFileAtomic(dir / "nodata.pcd", "VERSION 0.7\nFIELDS x y z\n");
  expectError(dir / "nodata.pcd", "no DATA");
  octoclear::writeFileAtomic(dir / "noxyz.pcd", "FIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n");
  expectError(dir / "noxyz.pcd", "x, y and z");
  octoclear::writeFileAtomic(dir / "garbage.pcd", std::string("\x01\x02garbage\n", 10));
  expectError(dir / "garbage.pcd", "unknown PCD header entry");
  octoclear::writeFileAtomic(dir / "empty.pcd", "");
  expectError(dir / "empty.pcd", "empty");
  octoclear::writeFileAtomic(dir / "cloud.xyz", "1 2 3\n");
  expectError(dir / "cloud.xyz", "expected .pcd or .ply");
  expectError(dir / "missing.pcd", "not found");
  octoclear::writeFileAtomic(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 x\n");
  expectError(dir / "bad.ply", "cannot read 'x'");
}

TEST(CloudIo, LoadsEveryRecordedCloudWithItsPointCountAndFields) {
  const fs::path real = octoclear::test::realDatasetsDir();
  if (!fs::exists(real)) GTEST_SKIP() << "recorded clouds not found at " << real;
  struct Expect {
    std::string file;
    std::uint32_t width, height;
    bool label;
    std::size_t min_finite, max_finite;
  };
  std::vector<Expect> expected{
      {"pcl-data/table_scene_mug_stereo_textured.pcd", 640, 480, false, 190000, 230000},
      {"pcl-data/milk_cartoon_all_small_clorox.pcd", 640, 480, false, 220000, 260000},
      {"industrial-training/table.pcd", 23239, 1, false, 20000, 23239},
  };
  for (int k = 0; k < 45; ++k)
    expected.push_back({"mosd/learn/learn" + std::to_string(k) + ".pcd", 640, 480, true, 160000, 215000});
  for (const auto& e : expected) {
    SCOPED_TRACE(e.file);
    const PointCloud c = loadCloud(real / e.file);
    EXPECT_EQ(c.width, e.width);
    EXPECT_EQ(c.height, e.height);
    EXPECT_TRUE(c.has_color);
    EXPECT_EQ(c.has_label, e.label);
    const std::size_t finite = c.finiteCount();
    EXPECT_GE(finite, e.min_finite);
    EXPECT_LE(finite, e.max_finite);
    if (e.label) {
      // mOSD: invalid points carry label 0, table parts 1-9, object parts >= 20.
      std::size_t table = 0, objects = 0;
      for (const auto& p : c.points) {
        if (p.label >= 1 && p.label <= 9) ++table;
        if (p.label >= 20) ++objects;
        if (!p.isFinite()) {
          EXPECT_EQ(p.label, 0);
        }
      }
      EXPECT_GT(table, 1000u);
      EXPECT_GT(objects, 1000u);
    }
  }
}
