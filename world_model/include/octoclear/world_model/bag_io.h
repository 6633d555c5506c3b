#pragma once
/// Point clouds recorded in ROS bags: ROS 1 bags (.bag, read and written through Debian's
/// rosbag_storage) and rosbag2 bags (a .db3 SQLite file with its metadata.yaml beside it,
/// CDR-encoded messages). Only sensor_msgs/PointCloud2 clouds (fields x y z, optional rgb or
/// rgba, optional label; organised or not; either endianness; padded point_step / row_step)
/// and tf2_msgs/TFMessage transforms (/tf, /tf_static) are decoded. No ROS type appears here.
/// Every failure (truncated file, wrong message type, unknown topic, unsupported layout or
/// compression) is an octoclear::Error naming the bag, the topic and what was expected.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/point_cloud.h"

namespace octoclear::world_model {

/// The message type of the clouds octoclear reads.
inline constexpr const char* kPointCloud2Type = "sensor_msgs/PointCloud2";

/// One topic of a bag.
struct BagTopic {
  std::string name;
  std::string type;  ///< ROS 1 spelling, e.g. sensor_msgs/PointCloud2 (rosbag2's msg/ dropped)
  std::size_t messages = 0;
  double first_stamp_s = 0;  ///< receive time of the first message, seconds since the epoch
  double last_stamp_s = 0;
};

/// What `octoclear bag info` prints.
struct BagInfo {
  std::filesystem::path path;
  std::string format;       ///< "rosbag 2.0" or "rosbag2 sqlite3"
  std::string compression;  ///< "none", or the chunk compressions found (ROS 1), e.g. "lz4"
  std::size_t messages = 0;
  double start_s = 0, end_s = 0;
  std::vector<BagTopic> topics;  ///< sorted by name
};

/// Whether `path` names a bag by its form: a .bag or .db3 file, or a directory holding a
/// metadata.yaml (a rosbag2 bag).
bool isBagPath(const std::filesystem::path& path);

/// Reads the topics, types, counts and time ranges of a bag. Throws Error.
BagInfo readBagInfo(const std::filesystem::path& path);

/// Which cloud of a bag to read: the topic (empty: the bag's only PointCloud2 topic) and the
/// message, by index (0-based, in time order) or by stamp (the message whose header stamp is
/// nearest to stamp_s); neither: the first message.
struct BagCloudQuery {
  std::string topic;
  std::optional<std::size_t> index;
  std::optional<double> stamp_s;
};

/// One cloud read from a bag.
struct BagCloud {
  PointCloud cloud;  ///< in its own frame (frame_id); sensor_pose is the identity
  std::string topic;
  std::string frame_id;
  std::size_t index = 0;  ///< position in the topic, 0-based
  double stamp_s = 0;     ///< header stamp, seconds since the epoch
  /// The pose of frame_id in the root of its TF tree (from /tf_static and the /tf message
  /// nearest before the stamp), when the bag's transforms reach frame_id.
  std::optional<Pose> X_RF;
  std::string tf_root;  ///< the root frame of that chain, e.g. world
};

/// The cloud topic a query means: query.topic when it is a PointCloud2 topic of the bag, else
/// the only PointCloud2 topic. Throws Error listing the bag's cloud topics otherwise.
std::string chooseCloudTopic(const BagInfo& info, const std::string& requested);

/// Reads one cloud. Throws Error.
BagCloud readBagCloud(const std::filesystem::path& path, const BagCloudQuery& query);

/// Calls `visit` for every cloud of `topic` (empty: the only PointCloud2 topic), in time order,
/// decoding one message at a time. Throws Error.
void forEachBagCloud(const std::filesystem::path& path, const std::string& topic,
                     const std::function<void(BagCloud&&)>& visit);

/// One transform to record: the pose of child in parent.
struct BagTransform {
  std::string parent, child;
  Pose X_PC = Pose::Identity();
};

/// What writeBag records: clouds on one topic (stamps in seconds), static transforms on
/// /tf_static.
struct BagWriteInput {
  std::string topic = "/camera/depth/points";
  std::string frame_id = "camera_optical_frame";
  std::vector<PointCloud> clouds;
  std::vector<double> stamps_s;  ///< one per cloud
  std::vector<BagTransform> static_transforms;
  /// ROS 1 only: the chunk compression, "none", "lz4" or "bz2" (rosbag2 bags are written
  /// uncompressed).
  std::string ros1_compression = "none";
};

/// Writes a bag chosen by the extension of `path`: .bag (ROS 1) or .db3
/// (rosbag2; metadata.yaml is written beside it, so the .db3 should be alone in its
/// directory). Clouds are written with x y z (float32), rgb (packed float32) when they have
/// colour, label (int32) when they have labels. The file is replaced atomically (callers
/// decide whether an existing one may be). Throws Error.
void writeBag(const std::filesystem::path& path, const BagWriteInput& input);

/// The folders searched, in order, for the plugin that reads and writes ROS 1 bags
/// (liboctoclear_bag_ros1.so, loaded on the first .bag so that other processes never load the
/// ROS libraries): $OCTOCLEAR_PLUGIN_DIR alone when set; otherwise the installed layout beside
/// the running executable (<prefix>/bin -> <prefix>/lib/octoclear), the configured install
/// folder and the build tree's. Without the plugin, .bag input is an Error naming these
/// folders; rosbag2 bags need no plugin.
std::vector<std::filesystem::path> ros1BagPluginDirs();

}  // namespace octoclear::world_model
