// Bags: PointCloud2 decoding (layouts, endianness, padding, refusals), ROS 1 and rosbag2
// round trips with TF, bag info, bad bags, and the ROS 1 plugin loaded on the first .bag only.
#include "octoclear/world_model/bag_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "../../../world_model/src/bag_internal.h"
#include "../../../world_model/src/bag_ros1_plugin_abi.h"
#include "octoclear/world_model/error.h"
#include "octoclear_test_paths.h"

using namespace octoclear::world_model;
using namespace octoclear::world_model::bag_detail;
namespace fs = std::filesystem;
using octoclear::Pose;

namespace {

PointCloud smallCloud(std::uint32_t w, std::uint32_t h, bool color, bool label) {
  PointCloud c;
  c.width = w;
  c.height = h;
  c.has_color = color;
  c.has_label = label;
  for (std::uint32_t i = 0; i < w * h; ++i) {
    CloudPoint p;
    if (i % 5 != 2) {
      p.x = 0.1f * i;
      p.y = -0.05f * i + 1.0f;
      p.z = 1.5f + 0.01f * i;
    }
    if (color) {
      p.r = static_cast<std::uint8_t>(10 + i);
      p.g = static_cast<std::uint8_t>(200 - i);
      p.b = static_cast<std::uint8_t>(3 * i);
    }
    if (label) p.label = static_cast<std::int32_t>(i % 4);
    c.points.push_back(p);
  }
  return c;
}

void expectSameCloud(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.has_color, b.has_color);
  ASSERT_EQ(a.has_label, b.has_label);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto &p = a.points[i], &q = b.points[i];
    EXPECT_EQ(std::memcmp(&p.x, &q.x, 4), 0) << i;
    EXPECT_EQ(std::memcmp(&p.y, &q.y, 4), 0) << i;
    EXPECT_EQ(std::memcmp(&p.z, &q.z, 4), 0) << i;
    EXPECT_EQ(p.r, q.r);
    EXPECT_EQ(p.g, q.g);
    EXPECT_EQ(p.b, q.b);
    EXPECT_EQ(p.label, q.label);
  }
}

void put(std::vector<std::uint8_t>& d, std::size_t at, const void* v, int size, bool big) {
  const auto* b = static_cast<const std::uint8_t*>(v);
  for (int i = 0; i < size; ++i) d[at + i] = big ? b[size - 1 - i] : b[i];
}

/// A hand-made message: x y z float64, rgba uint32, label uint16, 3 bytes of padding per
/// point and 8 per row, in the given byte order.
Pc2Message handMade(bool big, std::vector<std::uint8_t>& data) {
  Pc2Message m;
  m.width = 3;
  m.height = 2;
  m.is_bigendian = big;
  m.fields = {{"x", 0, 8, 1}, {"y", 8, 8, 1}, {"z", 16, 8, 1}, {"rgba", 24, 6, 1}, {"label", 28, 4, 1},
              {"intensity", 30, 7, 1}};
  m.point_step = 37;
  m.row_step = 3 * 37 + 8;
  data.assign(m.row_step * 2, 0xEE);
  for (std::uint32_t r = 0; r < 2; ++r)
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::size_t at = r * m.row_step + c * m.point_step;
      const double x = c + 0.5, y = -1.0 * r, z = 2.25;
      put(data, at, &x, 8, big);
      put(data, at + 8, &y, 8, big);
      put(data, at + 16, &z, 8, big);
      const std::uint32_t rgba = (0x80u << 24) | (0x11u * (c + 1) << 16) | (0x22u << 8) | (0x30u + r);
      put(data, at + 24, &rgba, 4, big);
      const std::uint16_t label = static_cast<std::uint16_t>(1000 + 10 * r + c);
      put(data, at + 28, &label, 2, big);
    }
  m.data = data.data();
  m.data_size = data.size();
  return m;
}

TEST(BagDecode, BothEndiannessesWithPaddingFloat64RgbaAndLabel) {
  for (bool big : {false, true}) {
    std::vector<std::uint8_t> data;
    const PointCloud c = decodePointCloud2(handMade(big, data), "test");
    ASSERT_EQ(c.width, 3u);
    ASSERT_EQ(c.height, 2u);
    EXPECT_TRUE(c.isOrganized());
    EXPECT_TRUE(c.has_color);
    EXPECT_TRUE(c.has_label);
    const CloudPoint& p = c.at(2, 1);
    EXPECT_FLOAT_EQ(p.x, 2.5f);
    EXPECT_FLOAT_EQ(p.y, -1.0f);
    EXPECT_FLOAT_EQ(p.z, 2.25f);
    EXPECT_EQ(p.r, 0x33);
    EXPECT_EQ(p.g, 0x22);
    EXPECT_EQ(p.b, 0x31);
    EXPECT_EQ(p.a, 0x80);
    EXPECT_EQ(p.label, 1012);
  }
}

TEST(BagDecode, RoundTripOfTheEncoder) {
  for (bool organised : {false, true}) {
    const PointCloud in = organised ? smallCloud(4, 3, true, true) : smallCloud(12, 1, false, false);
    Pc2Message m;
    std::vector<std::uint8_t> data;
    m.point_step = encodePointCloud2(in, m.fields, data);
    m.width = in.width;
    m.height = in.height;
    m.row_step = m.point_step * in.width;
    m.data = data.data();
    m.data_size = data.size();
    expectSameCloud(in, decodePointCloud2(m, "test"));
  }
}

TEST(BagDecode, RefusesOtherLayoutsNamingTheField) {
  std::vector<std::uint8_t> data;
  Pc2Message m = handMade(false, data);
  auto refused = [&](const Pc2Message& bad, const std::string& needle) {
    try {
      decodePointCloud2(bad, "a.bag: topic /c message 0");
      ADD_FAILURE() << "accepted";
    } catch (const octoclear::Error& e) {
      EXPECT_NE(std::string(e.what()).find("a.bag: topic /c message 0"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  Pc2Message no_z = m;
  no_z.fields.erase(no_z.fields.begin() + 2);
  refused(no_z, "expected fields x y z");
  Pc2Message int_x = m;
  int_x.fields[0].datatype = 5;
  refused(int_x, "expected one FLOAT32 or FLOAT64");
  Pc2Message short_data = m;
  short_data.data_size -= 1;
  refused(short_data, "truncated");
  Pc2Message outside = m;
  outside.fields[4].offset = 36;
  refused(outside, "does not fit in point_step");
  Pc2Message row = m;
  row.row_step = 10;
  refused(row, "row_step");
  Pc2Message bad_type = m;
  bad_type.fields[5].datatype = 9;
  refused(bad_type, "datatype 9");
}

BagWriteInput twoFrames() {
  BagWriteInput in;
  in.clouds = {smallCloud(5, 4, true, true), smallCloud(5, 4, true, true)};
  in.clouds[1].points[0].x = 9.0f;
  in.stamps_s = {100.0, 100.5};
  Pose X_WL = Pose::Identity();
  X_WL.translation() = octoclear::Vec3(0.5, -1.0, 1.4);
  Pose X_LC = Pose::Identity();
  X_LC.linear() = Eigen::AngleAxisd(-2.0, octoclear::Vec3::UnitX()).toRotationMatrix();
  in.static_transforms = {{"world", "camera_link", X_WL}, {"camera_link", in.frame_id, X_LC}};
  return in;
}

class BagRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(BagRoundTrip, CloudsTfInfoAndQueries) {
  const fs::path dir = octoclear::test::scratchDir("bag_roundtrip_" + GetParam().substr(1));
  const fs::path bag = dir / ("x" + GetParam());
  const BagWriteInput in = twoFrames();
  writeBag(bag, in);
  ASSERT_TRUE(isBagPath(bag));

  const BagInfo info = readBagInfo(bag);
  ASSERT_EQ(info.topics.size(), 2u);
  EXPECT_EQ(info.topics[0].name, in.topic);
  EXPECT_EQ(info.topics[0].type, kPointCloud2Type);
  EXPECT_EQ(info.topics[0].messages, 2u);
  EXPECT_NEAR(info.topics[0].first_stamp_s, 100.0, 1e-6);
  EXPECT_NEAR(info.topics[0].last_stamp_s, 100.5, 1e-6);
  EXPECT_EQ(info.topics[1].name, "/tf_static");
  EXPECT_EQ(info.topics[1].type, "tf2_msgs/TFMessage");
  EXPECT_EQ(info.messages, 3u);

  const BagCloud first = readBagCloud(bag, {});
  expectSameCloud(in.clouds[0], first.cloud);
  EXPECT_EQ(first.frame_id, in.frame_id);
  EXPECT_EQ(first.index, 0u);
  ASSERT_TRUE(first.X_RF.has_value());
  EXPECT_EQ(first.tf_root, "world");
  const Pose X_WC = in.static_transforms[0].X_PC * in.static_transforms[1].X_PC;
  EXPECT_TRUE(first.X_RF->isApprox(X_WC, 1e-9));

  const BagCloud second = readBagCloud(bag, {"", 1, std::nullopt});
  expectSameCloud(in.clouds[1], second.cloud);
  EXPECT_NEAR(second.stamp_s, 100.5, 1e-6);
  const BagCloud by_stamp = readBagCloud(bag, {in.topic, std::nullopt, 100.4});
  EXPECT_EQ(by_stamp.index, 1u);

  std::vector<std::size_t> seen;
  forEachBagCloud(bag, "", [&](BagCloud&& b) { seen.push_back(b.index); });
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1}));

  auto refused = [&](const BagCloudQuery& q, const std::string& needle) {
    try {
      readBagCloud(bag, q);
      ADD_FAILURE() << "accepted";
    } catch (const octoclear::Error& e) {
      EXPECT_NE(std::string(e.what()).find(bag.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused({"/nope", std::nullopt, std::nullopt}, "no topic /nope (sensor_msgs/PointCloud2 topics: " + in.topic);
  refused({"/tf_static", std::nullopt, std::nullopt}, "has type tf2_msgs/TFMessage, expected sensor_msgs/PointCloud2");
  refused({"", 2, std::nullopt}, "expected --index from 0 to 1");
}

TEST_P(BagRoundTrip, TruncatedBagIsRefusedNamingIt) {
  const fs::path dir = octoclear::test::scratchDir("bag_truncated_" + GetParam().substr(1));
  const fs::path good = dir / ("good" + GetParam());
  writeBag(good, twoFrames());
  const std::string bytes = [&] {
    std::ifstream f(good, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }();
  for (double fraction : {0.3, 0.7}) {
    const fs::path cut_dir = dir / ("cut" + std::to_string(static_cast<int>(fraction * 10)));
    fs::create_directories(cut_dir);
    const fs::path cut = cut_dir / ("x" + GetParam());
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() * fraction));
    try {
      const BagInfo info = readBagInfo(cut);
      readBagCloud(cut, {"", 1, std::nullopt});
      ADD_FAILURE() << "a truncated bag was read: " << cut;
    } catch (const octoclear::Error& e) {
      EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos) << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, BagRoundTrip, ::testing::Values(".bag", ".db3"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(BagRos1, CompressedChunksAreRead) {
  const fs::path dir = octoclear::test::scratchDir("bag_ros1_compressed");
  for (const char* compression : {"lz4", "bz2"}) {
    BagWriteInput in = twoFrames();
    in.ros1_compression = compression;
    const fs::path bag = dir / (std::string(compression) + ".bag");
    writeBag(bag, in);
    const BagCloud b = readBagCloud(bag, {"", 1, std::nullopt});
    expectSameCloud(in.clouds[1], b.cloud);
    EXPECT_TRUE(b.X_RF.has_value()) << compression;
  }
  BagWriteInput bad = twoFrames();
  bad.ros1_compression = "zstd";
  EXPECT_THROW(writeBag(dir / "zstd.bag", bad), octoclear::Error);
  EXPECT_FALSE(fs::exists(dir / "zstd.bag"));
}

TEST(BagTopics, SeveralCloudTopicsAreListed) {
  BagInfo info;
  info.path = "x.bag";
  info.topics = {{"/a", kPointCloud2Type, 1, 0, 0}, {"/b", kPointCloud2Type, 1, 0, 0}, {"/tf", "tf2_msgs/TFMessage", 1, 0, 0}};
  try {
    chooseCloudTopic(info, "");
    FAIL() << "accepted";
  } catch (const octoclear::Error& e) {
    EXPECT_NE(std::string(e.what()).find("choose one with --topic: /a, /b"), std::string::npos) << e.what();
  }
  EXPECT_EQ(chooseCloudTopic(info, "/b"), "/b");
  info.topics = {{"/tf", "tf2_msgs/TFMessage", 1, 0, 0}};
  EXPECT_THROW(chooseCloudTopic(info, ""), octoclear::Error);
}

TEST(BagRosbag2, CompressedBagIsRefused) {
  const fs::path dir = octoclear::test::scratchDir("bag_ros2_compressed");
  const fs::path bag = dir / "x.db3";
  writeBag(bag, twoFrames());
  std::string meta;
  {
    std::ifstream f(dir / "metadata.yaml");
    meta.assign(std::istreambuf_iterator<char>(f), {});
  }
  const auto at = meta.find("compression_format: \"\"");
  ASSERT_NE(at, std::string::npos);
  meta.replace(at, std::string("compression_format: \"\"").size(), "compression_format: zstd");
  std::ofstream(dir / "metadata.yaml") << meta;
  try {
    readBagInfo(bag);
    FAIL() << "accepted";
  } catch (const octoclear::Error& e) {
    EXPECT_NE(std::string(e.what()).find("compressed rosbag2 bags are not read"), std::string::npos) << e.what();
  }
  // The directory form reads the same bag once the metadata is plain again.
  std::ofstream(dir / "metadata.yaml") << std::string(meta).replace(at, std::string("compression_format: zstd").size(),
                                                                    "compression_format: \"\"");
  EXPECT_EQ(readBagInfo(dir).topics.size(), 2u);
}

TEST(BagFiles, NotABagIsRefused) {
  const fs::path dir = octoclear::test::scratchDir("bag_not_a_bag");
  std::ofstream(dir / "x.bag") << "this is not a bag\n";
  std::ofstream(dir / "y.db3") << "nor this\n";
  EXPECT_THROW(readBagInfo(dir / "x.bag"), octoclear::Error);
  EXPECT_THROW(readBagInfo(dir / "y.db3"), octoclear::Error);
  EXPECT_THROW(readBagInfo(dir / "missing.bag"), octoclear::Error);
}

/// Whether this process has mapped a file whose name contains `name` (/proc/self/maps).
bool mapped(const std::string& name) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find(name) != std::string::npos) return true;
  return false;
}

TEST(BagPlugin, TheRosLibrariesAreLoadedByTheFirstRos1BagOnly) {
  if (mapped(kRos1BagPluginFile)) GTEST_SKIP() << "an earlier test of this process read a ROS 1 bag (ctest runs each alone)";
  EXPECT_FALSE(mapped("librosbag_storage"));
  EXPECT_FALSE(mapped("libpython"));
  const fs::path dir = octoclear::test::scratchDir("bag_plugin_lazy");
  fs::create_directories(dir / "ros2");
  writeBag(dir / "ros2" / "x.db3", twoFrames());
  EXPECT_EQ(readBagCloud(dir / "ros2" / "x.db3", {}).cloud.size(), twoFrames().clouds[0].size());
  EXPECT_FALSE(mapped("librosbag_storage")) << "a rosbag2 bag needs no ROS library";
  writeBag(dir / "x.bag", twoFrames());
  EXPECT_TRUE(mapped(kRos1BagPluginFile));
  EXPECT_TRUE(mapped("librosbag_storage"));
  EXPECT_EQ(readBagInfo(dir / "x.bag").topics.size(), 2u);
}

TEST(BagPlugin, ItsFolderIsOctoclearPluginDirAloneWhenSetElseTheBuildTreeHoldsIt) {
  ::setenv("OCTOCLEAR_PLUGIN_DIR", "/some/where", 1);
  const std::vector<fs::path> chosen = ros1BagPluginDirs();
  ::unsetenv("OCTOCLEAR_PLUGIN_DIR");
  ASSERT_EQ(chosen.size(), 1u);
  EXPECT_EQ(chosen[0], fs::path("/some/where"));
  bool found = false;
  for (const fs::path& d : ros1BagPluginDirs()) found = found || fs::exists(d / kRos1BagPluginFile);
  EXPECT_TRUE(found) << "no folder of ros1BagPluginDirs() holds " << kRos1BagPluginFile;
}

}  // namespace
