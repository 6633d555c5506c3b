#pragma once
// Internal to the bag readers: the decoded fields of a sensor_msgs/PointCloud2 and a TF edge,
// shared by the ROS 1 (bag_ros1.cpp) and rosbag2 (bag_ros2.cpp) back ends.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/world_model/bag_io.h"

namespace octoclear::world_model::bag_detail {

struct Pc2Field {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;  // 1 INT8 2 UINT8 3 INT16 4 UINT16 5 INT32 6 UINT32 7 FLOAT32 8 FLOAT64
  std::uint32_t count = 1;
};

/// A PointCloud2 as it was serialised; `data` points into the message buffer.
struct Pc2Message {
  double stamp_s = 0;
  std::string frame_id;
  std::uint32_t height = 0, width = 0;
  std::vector<Pc2Field> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0, row_step = 0;
  const std::uint8_t* data = nullptr;
  std::size_t data_size = 0;
};

/// Decodes a PointCloud2 into a PointCloud; `where` names the bag, topic and message in errors.
PointCloud decodePointCloud2(const Pc2Message& msg, const std::string& where);

/// Serialises a cloud as PointCloud2 fields (little endian): x y z float32, rgb packed float32
/// when coloured, label int32 when labelled. Returns point_step; `data` gets the bytes.
std::uint32_t encodePointCloud2(const PointCloud& cloud, std::vector<Pc2Field>& fields,
                                std::vector<std::uint8_t>& data);

struct TfEdge {
  std::string parent, child;
  Pose X_PC = Pose::Identity();
  double stamp_s = 0;
  bool is_static = false;
};

/// The ROS 1 back end (bag_ros1.cpp).
BagInfo ros1Info(const std::filesystem::path& path);
/// Visits the PointCloud2 messages of `topic` in time order (only message `only` when set,
/// without decoding the others); `visit` returns false to stop.
void ros1ForEachCloud(const std::filesystem::path& path, const std::string& topic,
                      const std::function<bool(std::size_t, const Pc2Message&)>& visit,
                      std::optional<std::size_t> only = std::nullopt);
std::vector<TfEdge> ros1Transforms(const std::filesystem::path& path);
void ros1Write(const std::filesystem::path& path, const BagWriteInput& input);

/// The rosbag2 back end (bag_ros2.cpp); `path` is the .db3 file or the bag directory.
BagInfo ros2Info(const std::filesystem::path& path);
void ros2ForEachCloud(const std::filesystem::path& path, const std::string& topic,
                      const std::function<bool(std::size_t, const Pc2Message&)>& visit,
                      std::optional<std::size_t> only = std::nullopt);
std::vector<TfEdge> ros2Transforms(const std::filesystem::path& path);
void ros2Write(const std::filesystem::path& path, const BagWriteInput& input);

}  // namespace octoclear::world_model::bag_detail
