// Bags as cloud input: the format dispatch, PointCloud2 decoding and the TF chain, shared by
// the ROS 1 and rosbag2 back ends.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "bag_internal.h"
#include "octoclear/world_model/error.h"

namespace octoclear::world_model {
namespace fs = std::filesystem;
using namespace bag_detail;

namespace {

std::string lowerExt(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

bool isRos2(const fs::path& path) {
  std::error_code ec;
  return lowerExt(path) == ".db3" || fs::is_directory(path, ec);
}

void checkExists(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path.string() + ": no such bag");
}

int fieldSize(std::uint8_t datatype) {
  switch (datatype) {
    case 1: case 2: return 1;
    case 3: case 4: return 2;
    case 5: case 6: case 7: return 4;
    case 8: return 8;
    default: return 0;
  }
}

const char* datatypeName(std::uint8_t d) {
  static const char* names[] = {"?", "INT8", "UINT8", "INT16", "UINT16", "INT32", "UINT32", "FLOAT32", "FLOAT64"};
  return d <= 8 ? names[d] : "?";
}

inline void load(const std::uint8_t* p, void* out, int size, bool swap) {
  if (!swap) {
    std::memcpy(out, p, size);
    return;
  }
  std::uint8_t buf[8];
  for (int i = 0; i < size; ++i) buf[i] = p[size - 1 - i];
  std::memcpy(out, buf, size);
}

inline double readReal(const std::uint8_t* p, std::uint8_t datatype, bool swap) {
  if (datatype == 7) {
    float v;
    load(p, &v, 4, swap);
    return v;
  }
  double v;
  load(p, &v, 8, swap);
  return v;
}

inline std::int64_t readInteger(const std::uint8_t* p, std::uint8_t datatype, bool swap) {
  switch (datatype) {
    case 1: return static_cast<std::int8_t>(p[0]);
    case 2: return p[0];
    case 3: { std::int16_t v; load(p, &v, 2, swap); return v; }
    case 4: { std::uint16_t v; load(p, &v, 2, swap); return v; }
    case 5: { std::int32_t v; load(p, &v, 4, swap); return v; }
    case 6: { std::uint32_t v; load(p, &v, 4, swap); return v; }
    case 7: { float v; load(p, &v, 4, swap); return static_cast<std::int64_t>(v); }
    default: { double v; load(p, &v, 8, swap); return static_cast<std::int64_t>(v); }
  }
}

/// A TF tree: static edges, and per child the dynamic edges sorted by stamp.
std::optional<Pose> chainToRoot(const std::vector<TfEdge>& edges, const std::string& frame, double stamp_s,
                                std::string& root) {
  std::map<std::string, const TfEdge*> statics;
  std::map<std::string, std::vector<const TfEdge*>> dynamics;
  for (const auto& e : edges) {
    if (e.is_static) statics[e.child] = &e;
    else dynamics[e.child].push_back(&e);
  }
  auto edgeOf = [&](const std::string& child) -> const TfEdge* {
    if (auto it = statics.find(child); it != statics.end()) return it->second;
    auto it = dynamics.find(child);
    if (it == dynamics.end() || it->second.empty()) return nullptr;
    const TfEdge* best = it->second.front();  // sorted by stamp: the earliest when none is before
    for (const TfEdge* e : it->second)
      if (e->stamp_s <= stamp_s) best = e;
    return best;
  };
  const TfEdge* e = edgeOf(frame);
  if (!e) return std::nullopt;
  Pose X = Pose::Identity();
  std::string f = frame;
  for (int depth = 0; e && depth < 64; ++depth) {
    X = e->X_PC * X;
    f = e->parent;
    e = edgeOf(f);
  }
  if (e) return std::nullopt;  // a cycle
  root = f;
  return X;
}

std::vector<TfEdge> sortedTransforms(std::vector<TfEdge> edges) {
  std::stable_sort(edges.begin(), edges.end(),
                   [](const TfEdge& a, const TfEdge& b) { return a.stamp_s < b.stamp_s; });
  return edges;
}

}  // namespace

namespace bag_detail {

PointCloud decodePointCloud2(const Pc2Message& m, const std::string& where) {
  auto fail = [&](const std::string& what) -> void {
    throw Error(where + ": " + what);
  };
  const Pc2Field* fx = nullptr;
  const Pc2Field* fy = nullptr;
  const Pc2Field* fz = nullptr;
  const Pc2Field* frgb = nullptr;
  const Pc2Field* flabel = nullptr;
  bool rgba = false;
  for (const auto& f : m.fields) {
    const int size = fieldSize(f.datatype);
    if (size == 0) fail("field '" + f.name + "' has datatype " + std::to_string(f.datatype) + ", expected 1 to 8");
    if (static_cast<std::uint64_t>(f.offset) + static_cast<std::uint64_t>(size) * std::max<std::uint32_t>(f.count, 1) >
        m.point_step)
      fail("field '" + f.name + "' at offset " + std::to_string(f.offset) + " does not fit in point_step " +
           std::to_string(m.point_step));
    if (f.name == "x") fx = &f;
    else if (f.name == "y") fy = &f;
    else if (f.name == "z") fz = &f;
    else if (f.name == "rgb" || f.name == "rgba") {
      frgb = &f;
      rgba = f.name == "rgba";
    } else if (f.name == "label") flabel = &f;
  }
  if (!fx || !fy || !fz) {
    std::string names;
    for (const auto& f : m.fields) names += (names.empty() ? "" : " ") + f.name;
    fail("expected fields x y z (with optional rgb or rgba and label), found '" + names + "'");
  }
  for (const Pc2Field* f : {fx, fy, fz})
    if ((f->datatype != 7 && f->datatype != 8) || f->count != 1)
      fail("field '" + f->name + "' is " + datatypeName(f->datatype) + " x " + std::to_string(f->count) +
           ", expected one FLOAT32 or FLOAT64");
  if (frgb && (fieldSize(frgb->datatype) != 4 || frgb->count != 1))
    fail("field '" + frgb->name + "' is " + datatypeName(frgb->datatype) + " x " + std::to_string(frgb->count) +
         ", expected one packed 4-byte value (FLOAT32 or UINT32)");
  if (flabel && (flabel->datatype == 7 || flabel->datatype == 8 || flabel->count != 1))
    fail(std::string("field 'label' is ") + datatypeName(flabel->datatype) + " x " + std::to_string(flabel->count) +
         ", expected one integer");
  const std::uint64_t n = static_cast<std::uint64_t>(m.width) * m.height;
  if (n > 50'000'000ull) fail(std::to_string(m.width) + " x " + std::to_string(m.height) + " points is too many (at most 50000000)");
  if (n > 0 && static_cast<std::uint64_t>(m.row_step) < static_cast<std::uint64_t>(m.width) * m.point_step)
    fail("row_step " + std::to_string(m.row_step) + " is less than width x point_step = " +
         std::to_string(static_cast<std::uint64_t>(m.width) * m.point_step));
  const std::uint64_t need = static_cast<std::uint64_t>(m.row_step) * m.height;
  if (m.data_size < need)
    fail("data has " + std::to_string(m.data_size) + " bytes, expected row_step x height = " + std::to_string(need) +
         " (truncated message?)");

  PointCloud c;
  c.width = m.width;
  c.height = m.height == 0 ? 1 : m.height;
  if (m.height == 0) c.width = 0;
  c.has_color = frgb != nullptr;
  c.has_label = flabel != nullptr;
  c.points.resize(n);
  const bool swap = m.is_bigendian;  // the hosts octoclear builds on are little endian
  std::size_t k = 0;
  for (std::uint32_t row = 0; row < m.height; ++row) {
    const std::uint8_t* rp = m.data + static_cast<std::size_t>(row) * m.row_step;
    for (std::uint32_t col = 0; col < m.width; ++col, ++k) {
      const std::uint8_t* p = rp + static_cast<std::size_t>(col) * m.point_step;
      CloudPoint& q = c.points[k];
      q.x = static_cast<float>(readReal(p + fx->offset, fx->datatype, swap));
      q.y = static_cast<float>(readReal(p + fy->offset, fy->datatype, swap));
      q.z = static_cast<float>(readReal(p + fz->offset, fz->datatype, swap));
      if (frgb) {
        std::uint32_t v;
        load(p + frgb->offset, &v, 4, swap);
        q.r = static_cast<std::uint8_t>(v >> 16);
        q.g = static_cast<std::uint8_t>(v >> 8);
        q.b = static_cast<std::uint8_t>(v);
        q.a = rgba ? static_cast<std::uint8_t>(v >> 24) : 255;
      }
      if (flabel) q.label = static_cast<std::int32_t>(readInteger(p + flabel->offset, flabel->datatype, swap));
    }
  }
  return c;
}

std::uint32_t encodePointCloud2(const PointCloud& cloud, std::vector<Pc2Field>& fields,
                                std::vector<std::uint8_t>& data) {
  fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}};
  std::uint32_t step = 12;
  std::uint32_t rgb_off = 0, label_off = 0;
  if (cloud.has_color) {
    rgb_off = step;
    fields.push_back({"rgb", step, 7, 1});
    step += 4;
  }
  if (cloud.has_label) {
    label_off = step;
    fields.push_back({"label", step, 5, 1});
    step += 4;
  }
  data.assign(cloud.points.size() * step, 0);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    std::uint8_t* p = data.data() + i * step;
    const CloudPoint& q = cloud.points[i];
    std::memcpy(p, &q.x, 4);
    std::memcpy(p + 4, &q.y, 4);
    std::memcpy(p + 8, &q.z, 4);
    if (cloud.has_color) {
      const std::uint32_t v = (std::uint32_t{q.r} << 16) | (std::uint32_t{q.g} << 8) | q.b;
      std::memcpy(p + rgb_off, &v, 4);
    }
    if (cloud.has_label) std::memcpy(p + label_off, &q.label, 4);
  }
  return step;
}

}  // namespace bag_detail

bool isBagPath(const fs::path& path) {
  const std::string e = lowerExt(path);
  std::error_code ec;
  return e == ".bag" || e == ".db3" || (fs::is_directory(path, ec) && fs::exists(path / "metadata.yaml", ec));
}

BagInfo readBagInfo(const fs::path& path) {
  checkExists(path);
  BagInfo info = isRos2(path) ? ros2Info(path) : ros1Info(path);
  std::sort(info.topics.begin(), info.topics.end(),
            [](const BagTopic& a, const BagTopic& b) { return a.name < b.name; });
  return info;
}

std::string chooseCloudTopic(const BagInfo& info, const std::string& requested) {
  std::vector<const BagTopic*> clouds;
  for (const auto& t : info.topics)
    if (t.type == kPointCloud2Type) clouds.push_back(&t);
  std::string list;
  for (const auto* t : clouds) list += (list.empty() ? "" : ", ") + t->name;
  if (list.empty()) list = "none";
  if (!requested.empty()) {
    for (const auto& t : info.topics) {
      if (t.name != requested) continue;
      if (t.type != kPointCloud2Type)
        throw Error(info.path.string() + ": topic " + requested + " has type " + t.type + ", expected " +
                    kPointCloud2Type + " (cloud topics: " + list + ")");
      return requested;
    }
    throw Error(info.path.string() + ": no topic " + requested + " (" + kPointCloud2Type + " topics: " + list + ")");
  }
  if (clouds.size() == 1) return clouds.front()->name;
  if (clouds.empty()) {
    std::string all;
    for (const auto& t : info.topics) all += (all.empty() ? "" : ", ") + t.name + " (" + t.type + ")";
    throw Error(info.path.string() + ": no " + kPointCloud2Type + " topic (topics: " + (all.empty() ? "none" : all) + ")");
  }
  throw Error(info.path.string() + ": " + std::to_string(clouds.size()) + " " + kPointCloud2Type +
              " topics, choose one with --topic: " + list);
}

namespace {

struct Session {
  fs::path path;
  bool ros2;
  std::string topic;
  std::size_t count = 0;
  std::vector<TfEdge> transforms;
};

Session openSession(const fs::path& path, const std::string& requested) {
  Session s;
  s.path = path;
  const BagInfo info = readBagInfo(path);
  s.ros2 = isRos2(path);
  s.topic = chooseCloudTopic(info, requested);
  for (const auto& t : info.topics)
    if (t.name == s.topic) s.count = t.messages;
  s.transforms = sortedTransforms(s.ros2 ? ros2Transforms(path) : ros1Transforms(path));
  return s;
}

BagCloud makeCloud(const Session& s, std::size_t index, const Pc2Message& m) {
  BagCloud b;
  b.cloud = decodePointCloud2(m, s.path.string() + ": topic " + s.topic + " message " + std::to_string(index));
  b.topic = s.topic;
  b.frame_id = m.frame_id;
  b.index = index;
  b.stamp_s = m.stamp_s;
  std::string root;
  b.X_RF = chainToRoot(s.transforms, m.frame_id, m.stamp_s, root);
  if (b.X_RF) b.tf_root = root;
  return b;
}

void visitMessages(const Session& s, const std::function<bool(std::size_t, const Pc2Message&)>& visit,
                   std::optional<std::size_t> only = std::nullopt) {
  if (s.ros2) ros2ForEachCloud(s.path, s.topic, visit, only);
  else ros1ForEachCloud(s.path, s.topic, visit, only);
}

}  // namespace

BagCloud readBagCloud(const fs::path& path, const BagCloudQuery& q) {
  const Session s = openSession(path, q.topic);
  if (q.index && *q.index >= s.count)
    throw Error(path.string() + ": topic " + s.topic + " has " + std::to_string(s.count) + " messages, expected --index from 0 to " +
                std::to_string(s.count == 0 ? 0 : s.count - 1) + ", got " + std::to_string(*q.index));
  if (s.count == 0) throw Error(path.string() + ": topic " + s.topic + " has no messages");
  std::optional<BagCloud> found;
  if (q.stamp_s) {
    // The message whose header stamp is nearest; the first of equals.
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    visitMessages(s, [&](std::size_t i, const Pc2Message& m) {
      const double d = std::abs(m.stamp_s - *q.stamp_s);
      if (d < best_d) {
        best_d = d;
        best = i;
      }
      return true;
    });
    visitMessages(
        s,
        [&](std::size_t i, const Pc2Message& m) {
          if (i != best) return true;
          found = makeCloud(s, i, m);
          return false;
        },
        best);
  } else {
    const std::size_t want = q.index.value_or(0);
    visitMessages(
        s,
        [&](std::size_t i, const Pc2Message& m) {
          if (i != want) return true;
          found = makeCloud(s, i, m);
          return false;
        },
        want);
  }
  if (!found) throw Error(path.string() + ": topic " + s.topic + ": the message was not found (truncated bag?)");
  return std::move(*found);
}

void forEachBagCloud(const fs::path& path, const std::string& topic, const std::function<void(BagCloud&&)>& visit) {
  const Session s = openSession(path, topic);
  visitMessages(s, [&](std::size_t i, const Pc2Message& m) {
    visit(makeCloud(s, i, m));
    return true;
  });
}

void writeBag(const fs::path& path, const BagWriteInput& input) {
  if (input.clouds.size() != input.stamps_s.size())
    throw Error(path.string() + ": " + std::to_string(input.clouds.size()) + " clouds but " +
                std::to_string(input.stamps_s.size()) + " stamps");
  const std::string e = lowerExt(path);
  if (e == ".bag") ros1Write(path, input);
  else if (e == ".db3") ros2Write(path, input);
  else throw Error(path.string() + ": expected a bag name ending in .bag (ROS 1) or .db3 (rosbag2)");
}

}  // namespace octoclear::world_model
