// The ROS 1 bag plugin (liboctoclear_bag_ros1.so): the ROS 1 back end of the bag readers,
// through Debian's rosbag_storage, sensor_msgs and tf2_msgs. The only file of octoclear that
// includes ROS headers; world_model loads it on the first .bag (world_model/src/bag_ros1.cpp).
// It links no octoclear library: clouds arrive encoded and leave as raw PointCloud2 fields.
#include <unistd.h>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <set>

#include "bag_ros1_plugin_abi.h"
#include "octoclear/world_model/error.h"

namespace octoclear::world_model::bag_detail {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void rethrow(const fs::path& path, const std::exception& e) {
  throw Error(path.string() + ": " + e.what() + " (expected a readable ROS 1 bag, format 2.0)");
}

Pose poseOf(const geometry_msgs::Transform& t) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(t.translation.x, t.translation.y, t.translation.z);
  Eigen::Quaterniond q(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
  if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

geometry_msgs::Transform transformOf(const Pose& X) {
  geometry_msgs::Transform t;
  t.translation.x = X.translation().x();
  t.translation.y = X.translation().y();
  t.translation.z = X.translation().z();
  const Eigen::Quaterniond q(X.linear());
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  t.rotation.w = q.w();
  return t;
}

ros::Time rosTime(double s) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(std::llround(s * 1e9)));
  return t;
}

BagInfo readInfo(const fs::path& path) {
  BagInfo info;
  info.path = path;
  info.format = "rosbag 2.0";
  try {
    rosbag::Bag bag(path.string(), rosbag::bagmode::Read);
    rosbag::View all(bag);
    std::set<std::string> topics;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) topics.insert(c->topic);
    info.messages = all.size();
    if (info.messages) {
      info.start_s = all.getBeginTime().toSec();
      info.end_s = all.getEndTime().toSec();
    }
    for (const std::string& name : topics) {
      rosbag::View v(bag, rosbag::TopicQuery(name));
      BagTopic t;
      t.name = name;
      for (const rosbag::ConnectionInfo* c : v.getConnections()) t.type = c->datatype;
      t.messages = v.size();
      if (t.messages) {
        t.first_stamp_s = v.getBeginTime().toSec();
        t.last_stamp_s = v.getEndTime().toSec();
      }
      info.topics.push_back(t);
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    rethrow(path, e);
  }
  return info;
}

void forEachCloud(const fs::path& path, const std::string& topic, const Pc2Visitor& visit,
                      std::optional<std::size_t> only) {
  try {
    rosbag::Bag bag(path.string(), rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    std::size_t index = 0;
    for (const rosbag::MessageInstance& mi : view) {
      if (only && index < *only) {
        ++index;
        continue;
      }
      if (mi.getDataType() != kPointCloud2Type)
        throw Error(path.string() + ": topic " + topic + " message " + std::to_string(index) + " has type " +
                    mi.getDataType() + ", expected " + kPointCloud2Type);
      const sensor_msgs::PointCloud2::ConstPtr p = mi.instantiate<sensor_msgs::PointCloud2>();
      if (!p)
        throw Error(path.string() + ": topic " + topic + " message " + std::to_string(index) +
                    ": its definition (md5 " + mi.getMD5Sum() + ") is not " + kPointCloud2Type + "'s");
      Pc2Message m;
      m.stamp_s = p->header.stamp.toSec();
      m.frame_id = p->header.frame_id;
      m.height = p->height;
      m.width = p->width;
      for (const auto& f : p->fields) m.fields.push_back({f.name, f.offset, f.datatype, f.count});
      m.is_bigendian = p->is_bigendian;
      m.point_step = p->point_step;
      m.row_step = p->row_step;
      m.data = p->data.data();
      m.data_size = p->data.size();
      if (!visit(index, m)) return;
      ++index;
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    rethrow(path, e);
  }
}

std::vector<TfEdge> readTransforms(const fs::path& path) {
  std::vector<TfEdge> edges;
  try {
    rosbag::Bag bag(path.string(), rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
    for (const rosbag::MessageInstance& mi : view) {
      const tf2_msgs::TFMessage::ConstPtr p = mi.instantiate<tf2_msgs::TFMessage>();
      if (!p)
        throw Error(path.string() + ": topic " + mi.getTopic() + " has type " + mi.getDataType() +
                    ", expected tf2_msgs/TFMessage");
      for (const auto& t : p->transforms)
        edges.push_back({t.header.frame_id, t.child_frame_id, poseOf(t.transform), t.header.stamp.toSec(),
                         mi.getTopic() == "/tf_static"});
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    rethrow(path, e);
  }
  return edges;
}

void writeRos1Bag(const fs::path& path, const Ros1WriteRequest& in) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  try {
    {
      rosbag::Bag bag(tmp.string(), rosbag::bagmode::Write);
      if (in.compression == "lz4") bag.setCompression(rosbag::compression::LZ4);
      else if (in.compression == "bz2") bag.setCompression(rosbag::compression::BZ2);
      else if (in.compression != "none")
        throw Error("chunk compression '" + in.compression + "': expected none, lz4 or bz2");
      const double t0 = in.stamps_s.empty() ? 0.0 : in.stamps_s.front();
      if (!in.static_transforms.empty()) {
        tf2_msgs::TFMessage tf;
        for (const auto& s : in.static_transforms) {
          geometry_msgs::TransformStamped t;
          t.header.stamp = rosTime(t0);
          t.header.frame_id = s.parent;
          t.child_frame_id = s.child;
          t.transform = transformOf(s.X_PC);
          tf.transforms.push_back(t);
        }
        bag.write("/tf_static", rosTime(t0), tf);
      }
      Ros1CloudFrame frame;
      for (std::size_t k = 0; k < in.stamps_s.size(); ++k) {
        frame = Ros1CloudFrame{};
        if (!in.frame(k, frame)) throw Error("frame " + std::to_string(k) + " could not be encoded");
        sensor_msgs::PointCloud2 m;
        m.header.seq = static_cast<std::uint32_t>(k);
        m.header.stamp = rosTime(in.stamps_s[k]);
        m.header.frame_id = in.frame_id;
        m.height = frame.height;
        m.width = frame.width;
        m.point_step = frame.point_step;
        m.data = std::move(frame.data);
        for (const auto& f : frame.fields) {
          sensor_msgs::PointField pf;
          pf.name = f.name;
          pf.offset = f.offset;
          pf.datatype = f.datatype;
          pf.count = f.count;
          m.fields.push_back(pf);
        }
        m.is_bigendian = false;
        m.row_step = m.point_step * frame.width;
        m.is_dense = frame.is_dense;
        bag.write(in.topic, rosTime(in.stamps_s[k]), m);
      }
      bag.close();
    }
    fs::rename(tmp, path);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw Error(path.string() + ": cannot write the bag: " + e.what());
  }
}

/// Runs `f`, turning any exception into its message (nothing is thrown across the plugin's edge).
template <class F>
std::string guarded(F&& f) {
  try {
    f();
    return {};
  } catch (const std::exception& e) {
    std::string m = e.what();
    return m.empty() ? "unknown error in the ROS 1 bag plugin" : m;
  } catch (...) {
    return "unknown error in the ROS 1 bag plugin";
  }
}

Ros1BagPlugin makePlugin() {
  Ros1BagPlugin p;
  p.abi = kRos1BagPluginAbi;
  p.octoclear_version = OCTOCLEAR_VERSION;
  p.info = [](const fs::path& path, BagInfo& out) { return guarded([&] { out = readInfo(path); }); };
  p.for_each_cloud = [](const fs::path& path, const std::string& topic, const Pc2Visitor& visit,
                        std::optional<std::size_t> only) {
    return guarded([&] { forEachCloud(path, topic, visit, only); });
  };
  p.transforms = [](const fs::path& path, std::vector<TfEdge>& out) {
    return guarded([&] { out = readTransforms(path); });
  };
  p.write = [](const fs::path& path, const Ros1WriteRequest& request) {
    return guarded([&] { writeRos1Bag(path, request); });
  };
  return p;
}

}  // namespace
}  // namespace octoclear::world_model::bag_detail

extern "C" __attribute__((visibility("default"))) const octoclear::world_model::bag_detail::Ros1BagPlugin*
octoclear_ros1_bag_plugin() {
  static const octoclear::world_model::bag_detail::Ros1BagPlugin plugin =
      octoclear::world_model::bag_detail::makePlugin();
  return &plugin;
}
