// The rosbag2 back end: the sqlite3 storage (.db3), metadata.yaml, and a small CDR decoder and
// encoder for the two message types octoclear reads (sensor_msgs/msg/PointCloud2,
// tf2_msgs/msg/TFMessage).
#include <sqlite3.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "bag_internal.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"

namespace octoclear::world_model::bag_detail {
namespace fs = std::filesystem;

namespace {

/// "sensor_msgs/msg/PointCloud2" -> "sensor_msgs/PointCloud2".
std::string ros1Type(const std::string& t) {
  const auto p = t.find("/msg/");
  return p == std::string::npos ? t : t.substr(0, p) + "/" + t.substr(p + 5);
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  if (b == std::string::npos) return "";
  s = s.substr(b, e - b + 1);
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) s = s.substr(1, s.size() - 2);
  return s;
}

/// The .db3 file of a bag given as the file or its directory, after checking metadata.yaml
/// (when present) for a storage and compression octoclear reads.
fs::path databaseOf(const fs::path& path) {
  std::error_code ec;
  const bool dir = fs::is_directory(path, ec);
  const fs::path meta = (dir ? path : path.parent_path()) / "metadata.yaml";
  fs::path db = dir ? fs::path() : path;
  if (fs::exists(meta, ec)) {
    std::ifstream in(meta);
    std::string line;
    bool in_files = false;
    while (std::getline(in, line)) {
      const auto colon = line.find(':');
      const std::string key = trim(line.substr(0, colon));
      const std::string value = colon == std::string::npos ? "" : trim(line.substr(colon + 1));
      if (in_files) {
        if (key.rfind("- ", 0) == 0 && line.find(':') == std::string::npos) {
          if (db.empty()) db = meta.parent_path() / trim(key.substr(2));
          continue;
        }
        in_files = false;
      }
      if (key == "storage_identifier" && value != "sqlite3")
        throw Error(meta.string() + ": storage_identifier is '" + value + "', expected sqlite3 (a .db3 bag)");
      if ((key == "compression_format" || key == "compression_mode") && !value.empty())
        throw Error(meta.string() + ": " + key + " is '" + value +
                    "': compressed rosbag2 bags are not read; expected an uncompressed bag (decompress it "
                    "with `ros2 bag convert`)");
      if (key == "relative_file_paths") in_files = true;
    }
  }
  if (db.empty()) {
    for (const auto& e : fs::directory_iterator(path, ec))
      if (e.path().extension() == ".db3") db = e.path();
    if (db.empty()) throw Error(path.string() + ": no .db3 file in the bag directory");
  }
  if (!fs::exists(db, ec)) throw Error(db.string() + ": no such bag file (named by " + meta.string() + ")");
  return db;
}

class Database {
 public:
  Database(const fs::path& path, bool write) : path_(path) {
    const int flags = write ? (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) : SQLITE_OPEN_READONLY;
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) fail("cannot open");
  }
  ~Database() { sqlite3_close(db_); }
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path_.string() + ": " + what + ": " + (db_ ? sqlite3_errmsg(db_) : "out of memory") +
                " (expected a rosbag2 sqlite3 bag)");
  }
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "?";
      sqlite3_free(err);
      throw Error(path_.string() + ": " + msg + " (expected a rosbag2 sqlite3 bag)");
    }
  }
  sqlite3_stmt* prepare(const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) fail("cannot read the tables");
    return st;
  }
  /// Steps; true on a row, false when done, throws on an error.
  bool step(sqlite3_stmt* st) {
    const int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    sqlite3_finalize(st);
    fail("cannot read the messages");
  }

 private:
  fs::path path_;
  sqlite3* db_ = nullptr;
};

struct Statement {
  sqlite3_stmt* st;
  ~Statement() { sqlite3_finalize(st); }
};

std::string columnText(sqlite3_stmt* st, int i) {
  const unsigned char* t = sqlite3_column_text(st, i);
  return t ? reinterpret_cast<const char*>(t) : "";
}

/// A CDR reader (XCDR1 as rosbag2 writes it): a 4-byte encapsulation header, then the data
/// with each primitive aligned to its size from the header's end.
class CdrReader {
 public:
  CdrReader(const std::uint8_t* data, std::size_t size, std::string where)
      : where_(std::move(where)) {
    if (size < 4) fail("shorter than its 4-byte CDR header");
    if (data[0] != 0 || (data[1] != 0 && data[1] != 1))
      fail("CDR encapsulation " + std::to_string(data[0]) + "," + std::to_string(data[1]) +
           ", expected plain CDR (0,0 big endian or 0,1 little endian)");
    swap_ = data[1] == 0;
    p_ = data + 4;
    n_ = size - 4;
  }
  [[noreturn]] void fail(const std::string& what) const { throw Error(where_ + ": " + what); }
  void align(std::size_t k) { pos_ = (pos_ + k - 1) / k * k; }
  const std::uint8_t* take(std::size_t k, const char* what) {
    if (pos_ > n_ || n_ - pos_ < k) fail(std::string("truncated message (reading ") + what + ")");
    const std::uint8_t* q = p_ + pos_;
    pos_ += k;
    return q;
  }
  template <typename T>
  T prim(const char* what) {
    align(sizeof(T));
    const std::uint8_t* q = take(sizeof(T), what);
    std::uint8_t buf[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) buf[i] = swap_ ? q[sizeof(T) - 1 - i] : q[i];
    T v;
    std::memcpy(&v, buf, sizeof(T));
    return v;
  }
  std::string str(const char* what) {
    const std::uint32_t len = prim<std::uint32_t>(what);
    const std::uint8_t* q = take(len, what);
    std::string s(reinterpret_cast<const char*>(q), len);
    if (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  double stamp() {
    const std::int32_t sec = prim<std::int32_t>("header.stamp.sec");
    const std::uint32_t nsec = prim<std::uint32_t>("header.stamp.nanosec");
    return sec + nsec * 1e-9;
  }

 private:
  std::string where_;
  const std::uint8_t* p_ = nullptr;
  std::size_t n_ = 0, pos_ = 0;
  bool swap_ = false;
};

/// A little-endian CDR writer.
class CdrWriter {
 public:
  CdrWriter() { buf_ = {0, 1, 0, 0}; }
  void align(std::size_t k) {
    while ((buf_.size() - 4) % k) buf_.push_back(0);
  }
  template <typename T>
  void prim(T v) {
    align(sizeof(T));
    const auto* q = reinterpret_cast<const std::uint8_t*>(&v);
    buf_.insert(buf_.end(), q, q + sizeof(T));
  }
  void str(const std::string& s) {
    prim<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    buf_.insert(buf_.end(), s.begin(), s.end());
    buf_.push_back(0);
  }
  void bytes(const std::vector<std::uint8_t>& b) {
    prim<std::uint32_t>(static_cast<std::uint32_t>(b.size()));
    buf_.insert(buf_.end(), b.begin(), b.end());
  }
  void stamp(double s) {
    const auto ns = static_cast<std::int64_t>(std::llround(s * 1e9));
    prim<std::int32_t>(static_cast<std::int32_t>(ns / 1000000000));
    prim<std::uint32_t>(static_cast<std::uint32_t>(ns % 1000000000));
  }
  const std::vector<std::uint8_t>& data() const { return buf_; }

 private:
  std::vector<std::uint8_t> buf_;
};

struct TopicRow {
  long long id;
  std::string name, type, format;
};

std::vector<TopicRow> topicsOf(Database& db) {
  std::vector<TopicRow> rows;
  Statement s{db.prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id")};
  while (db.step(s.st))
    rows.push_back({sqlite3_column_int64(s.st, 0), columnText(s.st, 1), columnText(s.st, 2), columnText(s.st, 3)});
  return rows;
}

Pc2Message decodeCloud(CdrReader& r) {
  Pc2Message m;
  m.stamp_s = r.stamp();
  m.frame_id = r.str("header.frame_id");
  m.height = r.prim<std::uint32_t>("height");
  m.width = r.prim<std::uint32_t>("width");
  const std::uint32_t nf = r.prim<std::uint32_t>("fields");
  if (nf > 1000) r.fail(std::to_string(nf) + " fields, expected at most 1000 (corrupt message?)");
  for (std::uint32_t i = 0; i < nf; ++i) {
    Pc2Field f;
    f.name = r.str("fields.name");
    f.offset = r.prim<std::uint32_t>("fields.offset");
    f.datatype = r.prim<std::uint8_t>("fields.datatype");
    f.count = r.prim<std::uint32_t>("fields.count");
    m.fields.push_back(f);
  }
  m.is_bigendian = r.prim<std::uint8_t>("is_bigendian") != 0;
  m.point_step = r.prim<std::uint32_t>("point_step");
  m.row_step = r.prim<std::uint32_t>("row_step");
  const std::uint32_t len = r.prim<std::uint32_t>("data");
  m.data = r.take(len, "data");
  m.data_size = len;
  return m;
}

}  // namespace

BagInfo ros2Info(const fs::path& path) {
  const fs::path dbp = databaseOf(path);
  Database db(dbp, false);
  BagInfo info;
  info.path = path;
  info.format = "rosbag2 sqlite3";
  info.compression = "none";
  std::map<long long, BagTopic> by_id;
  for (const auto& t : topicsOf(db)) {
    BagTopic b;
    b.name = t.name;
    b.type = ros1Type(t.type);
    if (t.format != "cdr")
      throw Error(dbp.string() + ": topic " + t.name + " is serialised as '" + t.format + "', expected cdr");
    by_id[t.id] = b;
  }
  Statement s{db.prepare("SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id")};
  bool first = true;
  while (db.step(s.st)) {
    auto it = by_id.find(sqlite3_column_int64(s.st, 0));
    if (it == by_id.end()) continue;
    BagTopic& b = it->second;
    b.messages = static_cast<std::size_t>(sqlite3_column_int64(s.st, 1));
    b.first_stamp_s = sqlite3_column_int64(s.st, 2) * 1e-9;
    b.last_stamp_s = sqlite3_column_int64(s.st, 3) * 1e-9;
    info.messages += b.messages;
    info.start_s = first ? b.first_stamp_s : std::min(info.start_s, b.first_stamp_s);
    info.end_s = first ? b.last_stamp_s : std::max(info.end_s, b.last_stamp_s);
    first = false;
  }
  for (auto& [id, b] : by_id) info.topics.push_back(b);
  return info;
}

void ros2ForEachCloud(const fs::path& path, const std::string& topic,
                      const std::function<bool(std::size_t, const Pc2Message&)>& visit,
                      std::optional<std::size_t> only) {
  const fs::path dbp = databaseOf(path);
  Database db(dbp, false);
  long long id = -1;
  for (const auto& t : topicsOf(db))
    if (t.name == topic) {
      if (ros1Type(t.type) != kPointCloud2Type)
        throw Error(dbp.string() + ": topic " + topic + " has type " + t.type + ", expected sensor_msgs/msg/PointCloud2");
      id = t.id;
    }
  if (id < 0) throw Error(dbp.string() + ": no topic " + topic);
  Statement s{db.prepare("SELECT data FROM messages WHERE topic_id = ? ORDER BY timestamp, id LIMIT ? OFFSET ?")};
  sqlite3_bind_int64(s.st, 1, id);
  sqlite3_bind_int64(s.st, 2, only ? 1 : -1);
  sqlite3_bind_int64(s.st, 3, only ? static_cast<sqlite3_int64>(*only) : 0);
  std::size_t index = only.value_or(0);
  while (db.step(s.st)) {
    const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.st, 0));
    const std::size_t size = static_cast<std::size_t>(sqlite3_column_bytes(s.st, 0));
    CdrReader r(data, size, dbp.string() + ": topic " + topic + " message " + std::to_string(index));
    const Pc2Message m = decodeCloud(r);
    if (!visit(index, m)) return;
    ++index;
  }
}

std::vector<TfEdge> ros2Transforms(const fs::path& path) {
  const fs::path dbp = databaseOf(path);
  Database db(dbp, false);
  std::vector<TfEdge> edges;
  for (const auto& t : topicsOf(db)) {
    if (t.name != "/tf" && t.name != "/tf_static") continue;
    if (ros1Type(t.type) != "tf2_msgs/TFMessage")
      throw Error(dbp.string() + ": topic " + t.name + " has type " + t.type + ", expected tf2_msgs/msg/TFMessage");
    Statement s{db.prepare("SELECT data FROM messages WHERE topic_id = ? ORDER BY timestamp, id")};
    sqlite3_bind_int64(s.st, 1, t.id);
    std::size_t index = 0;
    while (db.step(s.st)) {
      const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.st, 0));
      CdrReader r(data, static_cast<std::size_t>(sqlite3_column_bytes(s.st, 0)),
                  dbp.string() + ": topic " + t.name + " message " + std::to_string(index++));
      const std::uint32_t n = r.prim<std::uint32_t>("transforms");
      if (n > 100000) r.fail(std::to_string(n) + " transforms, expected at most 100000 (corrupt message?)");
      for (std::uint32_t k = 0; k < n; ++k) {
        TfEdge e;
        e.stamp_s = r.stamp();
        e.parent = r.str("header.frame_id");
        e.child = r.str("child_frame_id");
        const double x = r.prim<double>("translation"), y = r.prim<double>("translation"),
                     z = r.prim<double>("translation");
        const double qx = r.prim<double>("rotation"), qy = r.prim<double>("rotation"),
                     qz = r.prim<double>("rotation"), qw = r.prim<double>("rotation");
        Eigen::Quaterniond q(qw, qx, qy, qz);
        if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();
        e.X_PC.translation() = Vec3(x, y, z);
        e.X_PC.linear() = q.normalized().toRotationMatrix();
        e.is_static = t.name == "/tf_static";
        edges.push_back(e);
      }
    }
  }
  return edges;
}

void ros2Write(const fs::path& path, const BagWriteInput& in) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove(tmp, ec);
  std::size_t count = 0;
  const auto ns = [](double s) { return static_cast<long long>(std::llround(s * 1e9)); };
  try {
    Database db(tmp, true);
    db.exec("PRAGMA journal_mode=OFF; BEGIN;"
            "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
            " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
            "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
            " timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
            "CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
    auto addTopic = [&](int id, const std::string& name, const std::string& type) {
      Statement s{db.prepare("INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')")};
      sqlite3_bind_int(s.st, 1, id);
      sqlite3_bind_text(s.st, 2, name.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(s.st, 3, type.c_str(), -1, SQLITE_TRANSIENT);
      db.step(s.st);
    };
    auto addMessage = [&](int topic, long long stamp, const std::vector<std::uint8_t>& data) {
      Statement s{db.prepare("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)")};
      sqlite3_bind_int(s.st, 1, topic);
      sqlite3_bind_int64(s.st, 2, stamp);
      sqlite3_bind_blob(s.st, 3, data.data(), static_cast<int>(data.size()), SQLITE_STATIC);
      db.step(s.st);
    };
    const double t0 = in.stamps_s.empty() ? 0.0 : in.stamps_s.front();
    addTopic(1, in.topic, "sensor_msgs/msg/PointCloud2");
    if (!in.static_transforms.empty()) {
      addTopic(2, "/tf_static", "tf2_msgs/msg/TFMessage");
      CdrWriter w;
      w.prim<std::uint32_t>(static_cast<std::uint32_t>(in.static_transforms.size()));
      for (const auto& t : in.static_transforms) {
        w.stamp(t0);
        w.str(t.parent);
        w.str(t.child);
        const Vec3 p = t.X_PC.translation();
        const Eigen::Quaterniond q(t.X_PC.linear());
        for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) w.prim<double>(v);
      }
      addMessage(2, ns(t0), w.data());
      ++count;
    }
    for (std::size_t k = 0; k < in.clouds.size(); ++k) {
      const PointCloud& c = in.clouds[k];
      std::vector<Pc2Field> fields;
      std::vector<std::uint8_t> data;
      const std::uint32_t step = encodePointCloud2(c, fields, data);
      CdrWriter w;
      w.stamp(in.stamps_s[k]);
      w.str(in.frame_id);
      w.prim<std::uint32_t>(c.height);
      w.prim<std::uint32_t>(c.width);
      w.prim<std::uint32_t>(static_cast<std::uint32_t>(fields.size()));
      for (const auto& f : fields) {
        w.str(f.name);
        w.prim<std::uint32_t>(f.offset);
        w.prim<std::uint8_t>(f.datatype);
        w.prim<std::uint32_t>(f.count);
      }
      w.prim<std::uint8_t>(0);
      w.prim<std::uint32_t>(step);
      w.prim<std::uint32_t>(step * c.width);
      w.bytes(data);
      w.prim<std::uint8_t>(c.finiteCount() == c.size() ? 1 : 0);
      addMessage(1, ns(in.stamps_s[k]), w.data());
      ++count;
    }
    db.exec("COMMIT;");
  } catch (const Error& e) {
    fs::remove(tmp, ec);
    throw Error(path.string() + ": cannot write the bag: " + e.what());
  }
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path.string() + ": cannot write the bag: " + ec.message());
  const double t_first = in.stamps_s.empty() ? 0.0 : in.stamps_s.front();
  const double t_last = in.stamps_s.empty() ? 0.0 : in.stamps_s.back();
  std::ostringstream y;
  y << "rosbag2_bagfile_information:\n"
    << "  version: 4\n"
    << "  storage_identifier: sqlite3\n"
    << "  duration:\n    nanoseconds: " << ns(t_last) - ns(t_first) << "\n"
    << "  starting_time:\n    nanoseconds_since_epoch: " << ns(t_first) << "\n"
    << "  message_count: " << count << "\n"
    << "  topics_with_message_count:\n"
    << "    - topic_metadata:\n        name: " << in.topic << "\n        type: sensor_msgs/msg/PointCloud2\n"
    << "        serialization_format: cdr\n        offered_qos_profiles: \"\"\n"
    << "      message_count: " << in.clouds.size() << "\n";
  if (!in.static_transforms.empty())
    y << "    - topic_metadata:\n        name: /tf_static\n        type: tf2_msgs/msg/TFMessage\n"
      << "        serialization_format: cdr\n        offered_qos_profiles: \"\"\n"
      << "      message_count: 1\n";
  y << "  compression_format: \"\"\n  compression_mode: \"\"\n"
    << "  relative_file_paths:\n    - " << path.filename().string() << "\n";
  writeFileAtomic(path.parent_path().empty() ? fs::path("metadata.yaml") : path.parent_path() / "metadata.yaml", y.str());
}

}  // namespace octoclear::world_model::bag_detail
