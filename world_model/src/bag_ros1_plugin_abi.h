#pragma once
// Internal to the bag readers: the interface between world_model and the ROS 1 bag plugin
// (liboctoclear_bag_ros1.so, built from world_model/bag_ros1_plugin/). The plugin holds all of
// octoclear's ROS 1 code, so rosbag_storage and the libraries it loads (libpython among them)
// enter a process only when it first reads or writes a .bag (bag_ros1.cpp loads it).
// Both sides come from the same build, so standard library types cross the interface;
// exceptions do not: each function returns an error message (empty on success) and the
// callbacks it is given never throw.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bag_internal.h"

namespace octoclear::world_model::bag_detail {

/// Changed whenever Ros1BagPlugin or a type it passes changes; a plugin of another ABI is refused.
inline constexpr int kRos1BagPluginAbi = 1;
/// The plugin's file name and the one symbol it exports (a function returning the table).
inline constexpr const char* kRos1BagPluginFile = "liboctoclear_bag_ros1.so";
inline constexpr const char* kRos1BagPluginSymbol = "octoclear_ros1_bag_plugin";

/// One cloud message to write, already encoded by world_model (encodePointCloud2).
struct Ros1CloudFrame {
  std::uint32_t height = 0, width = 0, point_step = 0;
  std::vector<Pc2Field> fields;
  std::vector<std::uint8_t> data;
  bool is_dense = false;
};

/// What the plugin writes: frames on `topic` stamped stamps_s, static transforms on /tf_static.
struct Ros1WriteRequest {
  std::string topic, frame_id;
  std::string compression;  ///< "none", "lz4" or "bz2"
  std::vector<BagTransform> static_transforms;
  std::vector<double> stamps_s;  ///< one per frame
  /// Fills frame k, 0 <= k < stamps_s.size(), one at a time while writing; never throws.
  /// Returns false when the frame could not be made: the plugin then stops and writes nothing.
  std::function<bool(std::size_t, Ros1CloudFrame&)> frame;
};

/// Visits one PointCloud2 message (its index in the topic); returns false to stop. Never throws.
using Pc2Visitor = std::function<bool(std::size_t, const Pc2Message&)>;

/// The plugin's functions; each returns "" on success, else a message naming the bag.
struct Ros1BagPlugin {
  int abi = 0;
  const char* octoclear_version = "";
  std::string (*info)(const std::filesystem::path& path, BagInfo& out) = nullptr;
  /// The PointCloud2 messages of `topic` in time order (only message `only` when set).
  std::string (*for_each_cloud)(const std::filesystem::path& path, const std::string& topic,
                                const Pc2Visitor& visit, std::optional<std::size_t> only) = nullptr;
  /// Every transform of /tf and /tf_static.
  std::string (*transforms)(const std::filesystem::path& path, std::vector<TfEdge>& out) = nullptr;
  /// Writes the bag atomically (a temporary file renamed over `path`).
  std::string (*write)(const std::filesystem::path& path, const Ros1WriteRequest& request) = nullptr;
};

}  // namespace octoclear::world_model::bag_detail

/// The symbol kRos1BagPluginSymbol names: the plugin's table, valid while the plugin is loaded.
extern "C" const octoclear::world_model::bag_detail::Ros1BagPlugin* octoclear_ros1_bag_plugin();
