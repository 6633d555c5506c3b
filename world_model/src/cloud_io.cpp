#include "octoclear/world_model/cloud_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "lzf.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/file_guard.h"
#include "octoclear/world_model/error.h"

namespace octoclear::world_model {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Small helpers

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::vector<std::string> splitWords(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> words;
  std::string w;
  while (ss >> w) words.push_back(w);
  return words;
}

/// The next line of `bytes` from `pos` (without its newline and a trailing CR); advances `pos`.
std::string nextLine(const std::string& bytes, std::size_t& pos) {
  const std::size_t eol = bytes.find('\n', pos);
  std::string line = bytes.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
  pos = eol == std::string::npos ? bytes.size() : eol + 1;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw Error(path.string() + ": " + what);
}

[[noreturn]] void failLine(const fs::path& path, int line, const std::string& what) {
  throw Error(path.string() + ":" + std::to_string(line) + ": " + what);
}

long long parseInteger(const fs::path& path, int line, const std::string& word,
                       const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(word.c_str(), &end, 10);
  if (end == word.c_str() || *end != '\0' || errno != 0)
    failLine(path, line, "expected an integer for " + what + ", found '" + word + "'");
  return v;
}

/// A point count of the header: an integer in [0, kMaxCloudPoints].
constexpr long long kMaxCloudPoints = 200'000'000;
long long parseCount(const fs::path& path, int line, const std::string& word, const std::string& what) {
  const long long v = parseInteger(path, line, word, what);
  if (v < 0 || v > kMaxCloudPoints)
    failLine(path, line, what + " must be in [0, " + std::to_string(kMaxCloudPoints) + "], found " + word);
  return v;
}

double parseReal(const fs::path& path, int line, const std::string& word, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (end == word.c_str() || *end != '\0')
    failLine(path, line, "expected a number for " + what + ", found '" + word + "'");
  return v;
}

/// `v` as an integer of type T, clamped to T's range (NaN gives 0): a value that does not fit
/// is corrupt data, and converting it unclamped would be undefined behaviour.
template <class T>
T saturate(double v) {
  if (std::isnan(v)) return T(0);
  if (v <= static_cast<double>(std::numeric_limits<T>::lowest())) return std::numeric_limits<T>::lowest();
  if (v >= static_cast<double>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
  return static_cast<T>(v);
}

/// `v` as a float; beyond float's range it becomes +-infinity (NaN stays NaN).
float toFloat(double v) {
  if (std::abs(v) > static_cast<double>(std::numeric_limits<float>::max()))
    return std::copysign(std::numeric_limits<float>::infinity(), static_cast<float>(v > 0 ? 1 : -1));
  return static_cast<float>(v);
}

enum class DataKind { Ascii, Binary, Compressed };

/// Refuses, before any memory is reserved, a point count the data after the header cannot
/// hold: binary needs `record` bytes a point, text at least 2 ("0\n"), and LZF expands at most
/// about 100-fold (1000 allowed).
void checkDataSize(const fs::path& path, DataKind kind, std::size_t n, std::size_t record, std::size_t body_size,
                   const char* what) {
  const std::size_t per = kind == DataKind::Binary ? std::max<std::size_t>(record, 1) : 2;
  const bool fits = kind == DataKind::Compressed ? n * record <= 1000 * body_size + 4096 : n <= body_size / per;
  if (!fits)
    fail(path, "truncated: the header announces " + std::to_string(n) + " " + what + ", the " +
                   std::to_string(body_size) + " bytes of data after it cannot hold them");
}

/// One field (PCD) or property (PLY) of a point record.
struct Field {
  std::string name;
  char type = 'F';       // 'F' float, 'I' signed, 'U' unsigned
  int size = 4;          // bytes per element
  int count = 1;         // elements
  std::size_t offset = 0;  // bytes from the start of the record (binary)
};

enum class Role { X, Y, Z, Rgb, Rgba, Red, Green, Blue, Alpha, Label, Ignore };

Role roleOf(const std::string& name) {
  if (name == "x") return Role::X;
  if (name == "y") return Role::Y;
  if (name == "z") return Role::Z;
  if (name == "rgb") return Role::Rgb;
  if (name == "rgba") return Role::Rgba;
  if (name == "red" || name == "r" || name == "diffuse_red") return Role::Red;
  if (name == "green" || name == "g" || name == "diffuse_green") return Role::Green;
  if (name == "blue" || name == "b" || name == "diffuse_blue") return Role::Blue;
  if (name == "alpha" || name == "a") return Role::Alpha;
  if (name == "label") return Role::Label;
  return Role::Ignore;
}

/// Reads one element of a field from raw bytes as a double (for geometry) and as raw bits.
double elementAsDouble(const std::uint8_t* p, const Field& f, bool big_endian) {
  std::uint8_t buf[8];
  std::memcpy(buf, p, f.size);
  if (big_endian) std::reverse(buf, buf + f.size);
  switch (f.type) {
    case 'F':
      if (f.size == 4) { float v; std::memcpy(&v, buf, 4); return v; }
      if (f.size == 8) { double v; std::memcpy(&v, buf, 8); return v; }
      break;
    case 'I':
      if (f.size == 1) { std::int8_t v; std::memcpy(&v, buf, 1); return v; }
      if (f.size == 2) { std::int16_t v; std::memcpy(&v, buf, 2); return v; }
      if (f.size == 4) { std::int32_t v; std::memcpy(&v, buf, 4); return v; }
      if (f.size == 8) { std::int64_t v; std::memcpy(&v, buf, 8); return static_cast<double>(v); }
      break;
    case 'U':
      if (f.size == 1) return buf[0];
      if (f.size == 2) { std::uint16_t v; std::memcpy(&v, buf, 2); return v; }
      if (f.size == 4) { std::uint32_t v; std::memcpy(&v, buf, 4); return v; }
      if (f.size == 8) { std::uint64_t v; std::memcpy(&v, buf, 8); return static_cast<double>(v); }
      break;
  }
  return NAN;
}

std::uint32_t elementBits32(const std::uint8_t* p, const Field& f, bool big_endian) {
  std::uint8_t buf[4] = {0, 0, 0, 0};
  std::memcpy(buf, p, 4);
  if (big_endian) std::reverse(buf, buf + 4);
  std::uint32_t v;
  std::memcpy(&v, buf, 4);
  (void)f;
  return v;
}

/// Applies one field's first element (given as raw bytes) to a point.
void applyBinary(CloudPoint& pt, Role role, const Field& f, const std::uint8_t* p, bool big_endian) {
  switch (role) {
    case Role::X: pt.x = toFloat(elementAsDouble(p, f, big_endian)); break;
    case Role::Y: pt.y = toFloat(elementAsDouble(p, f, big_endian)); break;
    case Role::Z: pt.z = toFloat(elementAsDouble(p, f, big_endian)); break;
    case Role::Rgb:
    case Role::Rgba: {
      const std::uint32_t v = elementBits32(p, f, big_endian);
      pt.r = (v >> 16) & 0xff;
      pt.g = (v >> 8) & 0xff;
      pt.b = v & 0xff;
      pt.a = role == Role::Rgba ? static_cast<std::uint8_t>((v >> 24) & 0xff) : 255;
      break;
    }
    case Role::Red: pt.r = saturate<std::uint8_t>(elementAsDouble(p, f, big_endian)); break;
    case Role::Green: pt.g = saturate<std::uint8_t>(elementAsDouble(p, f, big_endian)); break;
    case Role::Blue: pt.b = saturate<std::uint8_t>(elementAsDouble(p, f, big_endian)); break;
    case Role::Alpha: pt.a = saturate<std::uint8_t>(elementAsDouble(p, f, big_endian)); break;
    case Role::Label: pt.label = saturate<std::int32_t>(elementAsDouble(p, f, big_endian)); break;
    case Role::Ignore: break;
  }
}

/// Applies one field's first element given as ascii text.
bool applyAscii(CloudPoint& pt, Role role, const Field& f, const std::string& word) {
  char* end = nullptr;
  if (role == Role::Ignore) return true;
  if (role == Role::Rgb || role == Role::Rgba) {
    std::uint32_t bits = 0;
    if (f.type == 'F') {
      const float v = std::strtof(word.c_str(), &end);
      if (end == word.c_str()) return false;
      std::memcpy(&bits, &v, 4);
    } else {
      bits = static_cast<std::uint32_t>(std::strtoull(word.c_str(), &end, 10));
      if (end == word.c_str()) return false;
    }
    std::uint8_t raw[4];
    std::memcpy(raw, &bits, 4);
    applyBinary(pt, role, Field{"", 'U', 4, 1, 0}, raw, false);
    return true;
  }
  const double v = std::strtod(word.c_str(), &end);
  if (end == word.c_str()) return false;
  switch (role) {
    case Role::X: pt.x = toFloat(v); break;
    case Role::Y: pt.y = toFloat(v); break;
    case Role::Z: pt.z = toFloat(v); break;
    case Role::Red: pt.r = saturate<std::uint8_t>(v); break;
    case Role::Green: pt.g = saturate<std::uint8_t>(v); break;
    case Role::Blue: pt.b = saturate<std::uint8_t>(v); break;
    case Role::Alpha: pt.a = saturate<std::uint8_t>(v); break;
    case Role::Label: pt.label = saturate<std::int32_t>(v); break;
    default: break;
  }
  return true;
}

/// Checks that the fields give a usable cloud and records colour / label presence.
void checkFields(const fs::path& path, const std::vector<Field>& fields, PointCloud& cloud) {
  bool x = false, y = false, z = false;
  for (const auto& f : fields) {
    const Role r = roleOf(f.name);
    if (r == Role::X) x = true;
    if (r == Role::Y) y = true;
    if (r == Role::Z) z = true;
    if (r == Role::Rgb || r == Role::Rgba || r == Role::Red) cloud.has_color = true;
    if (r == Role::Label) cloud.has_label = true;
    if ((r == Role::X || r == Role::Y || r == Role::Z) && f.type != 'F')
      fail(path, "field '" + f.name + "' must be a floating-point field (TYPE F), found TYPE " +
                     std::string(1, f.type));
    if ((r == Role::Rgb || r == Role::Rgba) && f.size != 4)
      fail(path, "field '" + f.name + "' must be 4 bytes (packed colour), found SIZE " +
                     std::to_string(f.size));
  }
  if (!x || !y || !z) fail(path, "the cloud needs fields x, y and z");
}

Pose poseFromViewpoint(const std::vector<double>& v) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(v[0], v[1], v[2]);
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

std::vector<double> viewpointFromPose(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  const Vec3 t = X.translation();
  return {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()};
}

// Viewpoints are written with 15 significant digits: a quaternion that went through a rotation
// matrix and back differs in the last bits, and this keeps load -> save byte-stable.
std::string formatReal(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", v == 0.0 ? 0.0 : v);
  return buf;
}

std::string formatFloat(float v) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  return buf;
}

// ---------------------------------------------------------------------------------------------
// PCD

/// A PCD file's header: its fields with their layout (offset, record size), the cloud's shape,
/// the viewpoint and where the data starts.
struct PcdHeader {
  std::vector<Field> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  long long width = -1, height = 1, points = -1;
  std::vector<double> viewpoint{0, 0, 0, 1, 0, 0, 0};
  std::string data;        ///< ascii, binary or binary_compressed
  std::size_t pos = 0;     ///< offset of the data in the file
  int line_no = 0;         ///< the DATA line
  std::size_t record = 0;  ///< bytes of one point
};

/// Reads the header up to its DATA line and checks that its entries agree (every message names
/// the file, and the line where there is one).
PcdHeader readPcdHeader(const fs::path& path, const std::string& bytes) {
  PcdHeader h;
  while (h.pos < bytes.size()) {
    std::string line = nextLine(bytes, h.pos);
    ++h.line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    const auto words = splitWords(line);
    if (words.empty()) continue;
    const std::string key = lower(words[0]);
    if (key == "version") continue;
    if (key == "fields" || key == "columns") {
      h.fields.clear();
      for (std::size_t i = 1; i < words.size(); ++i) h.fields.push_back(Field{lower(words[i])});
    } else if (key == "size") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        const long long s = parseInteger(path, h.line_no, words[i], "SIZE");
        if (s != 1 && s != 2 && s != 4 && s != 8)
          failLine(path, h.line_no, "SIZE must be 1, 2, 4 or 8, found " + words[i]);
        h.sizes.push_back(static_cast<int>(s));
      }
    } else if (key == "type") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        const std::string t = words[i];
        if (t != "F" && t != "I" && t != "U")
          failLine(path, h.line_no, "TYPE must be F, I or U, found '" + t + "'");
        h.types.push_back(t[0]);
      }
    } else if (key == "count") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        const long long c = parseInteger(path, h.line_no, words[i], "COUNT");
        if (c < 1 || c > 1 << 20) failLine(path, h.line_no, "COUNT must be in [1, 1048576], found " + words[i]);
        h.counts.push_back(static_cast<int>(c));
      }
    } else if (key == "width") {
      if (words.size() != 2) failLine(path, h.line_no, "expected 'WIDTH <n>'");
      h.width = parseCount(path, h.line_no, words[1], "WIDTH");
    } else if (key == "height") {
      if (words.size() != 2) failLine(path, h.line_no, "expected 'HEIGHT <n>'");
      h.height = parseCount(path, h.line_no, words[1], "HEIGHT");
    } else if (key == "viewpoint") {
      if (words.size() != 8) failLine(path, h.line_no, "expected 'VIEWPOINT tx ty tz qw qx qy qz'");
      for (int i = 0; i < 7; ++i) {
        h.viewpoint[i] = parseReal(path, h.line_no, words[i + 1], "VIEWPOINT");
        if (!std::isfinite(h.viewpoint[i]))
          failLine(path, h.line_no, "VIEWPOINT: expected 7 finite numbers (tx ty tz qw qx qy qz), found '" + words[i + 1] + "'");
      }
    } else if (key == "points") {
      if (words.size() != 2) failLine(path, h.line_no, "expected 'POINTS <n>'");
      h.points = parseCount(path, h.line_no, words[1], "POINTS");
    } else if (key == "data") {
      if (words.size() != 2) failLine(path, h.line_no, "expected 'DATA ascii|binary|binary_compressed'");
      h.data = lower(words[1]);
      if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
        failLine(path, h.line_no, "DATA must be ascii, binary or binary_compressed, found '" + words[1] + "'");
      break;
    } else {
      failLine(path, h.line_no, "unknown PCD header entry '" + words[0] + "'");
    }
  }
  if (h.data.empty()) fail(path, "not a PCD file: no DATA line in the header");
  if (h.fields.empty()) fail(path, "the PCD header has no FIELDS line");
  if (h.sizes.empty()) h.sizes.assign(h.fields.size(), 4);
  if (h.types.empty()) h.types.assign(h.fields.size(), 'F');
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() || h.counts.size() != h.fields.size())
    fail(path, "FIELDS, SIZE, TYPE and COUNT list different numbers of fields (" +
                   std::to_string(h.fields.size()) + ", " + std::to_string(h.sizes.size()) + ", " +
                   std::to_string(h.types.size()) + ", " + std::to_string(h.counts.size()) + ")");
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    h.fields[i].size = h.sizes[i];
    h.fields[i].type = h.types[i];
    h.fields[i].count = h.counts[i];
    h.fields[i].offset = h.record;
    h.record += static_cast<std::size_t>(h.sizes[i]) * h.counts[i];
  }
  if (h.points < 0 && h.width < 0) fail(path, "the PCD header gives neither POINTS nor WIDTH");
  if (h.points < 0) h.points = h.width * h.height;
  if (h.width < 0) { h.width = h.points; h.height = 1; }
  if (h.width < 0 || h.height < 0 || h.points < 0) fail(path, "negative WIDTH, HEIGHT or POINTS");
  if (h.width * h.height != h.points)
    fail(path, "WIDTH x HEIGHT (" + std::to_string(h.width) + " x " + std::to_string(h.height) +
                   ") does not match POINTS " + std::to_string(h.points));
  if (h.points > 200'000'000) fail(path, "POINTS " + std::to_string(h.points) + " is implausibly large");
  return h;
}

/// The data of an ascii PCD, a point a line from the header's DATA line on.
void readPcdAscii(const fs::path& path, const std::string& bytes, const PcdHeader& h, const std::vector<Role>& roles,
                  PointCloud& cloud) {
  const std::vector<Field>& fields = h.fields;
  const std::size_t n = cloud.points.size();
  std::size_t pos = h.pos;
  int point_line = h.line_no;
  std::size_t i = 0;
  while (i < n) {
    if (pos >= bytes.size())
      fail(path, "truncated: the header announces " + std::to_string(n) + " points, the data has " +
                     std::to_string(i));
    const std::string line = nextLine(bytes, pos);
    ++point_line;
    const auto words = splitWords(line);
    if (words.empty()) continue;
    std::size_t w = 0;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (w + fields[k].count > words.size())
        failLine(path, point_line, "expected values for " + std::to_string(fields.size()) +
                                       " fields, the line ends early");
      if (!applyAscii(cloud.points[i], roles[k], fields[k], words[w]))
        failLine(path, point_line, "cannot read '" + words[w] + "' as field " + fields[k].name);
      w += fields[k].count;
    }
    ++i;
  }
}

/// The data of a binary PCD (one record a point) or a binary_compressed one (LZF).
void readPcdBinary(const fs::path& path, const std::string& bytes, const PcdHeader& h, const std::vector<Role>& roles,
                   PointCloud& cloud) {
  const std::vector<Field>& fields = h.fields;
  const std::size_t n = cloud.points.size(), record = h.record;
  const std::uint8_t* body = reinterpret_cast<const std::uint8_t*>(bytes.data()) + h.pos;
  const std::size_t body_size = bytes.size() - h.pos;
  if (h.data == "binary") {
    if (body_size < n * record)
      fail(path, "truncated: binary data needs " + std::to_string(n * record) + " bytes for " +
                     std::to_string(n) + " points, the file has " + std::to_string(body_size));
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* rec = body + i * record;
      for (std::size_t k = 0; k < fields.size(); ++k)
        applyBinary(cloud.points[i], roles[k], fields[k], rec + fields[k].offset, false);
    }
    return;
  }

  // binary_compressed: compressed size, uncompressed size, LZF stream of the data laid out
  // field by field (all points' values of field 0, then field 1, ...).
  if (body_size < 8) fail(path, "truncated: binary_compressed data has no size header");
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, body, 4);
  std::memcpy(&uncompressed, body + 4, 4);
  if (uncompressed != n * record)
    fail(path, "corrupt: binary_compressed data declares " + std::to_string(uncompressed) +
                   " bytes, " + std::to_string(n) + " points of " + std::to_string(record) +
                   " bytes need " + std::to_string(n * record));
  if (body_size - 8 < compressed)
    fail(path, "truncated: binary_compressed data declares " + std::to_string(compressed) +
                   " compressed bytes, the file has " + std::to_string(body_size - 8));
  std::vector<std::uint8_t> raw;
  if (n > 0 && !detail::lzfDecompress(body + 8, compressed, raw, uncompressed))
    fail(path, "corrupt: the binary_compressed data does not decompress");
  std::size_t field_start = 0;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const std::size_t stride = static_cast<std::size_t>(fields[k].size) * fields[k].count;
    if (roles[k] != Role::Ignore)
      for (std::size_t i = 0; i < n; ++i)
        applyBinary(cloud.points[i], roles[k], fields[k], raw.data() + field_start + i * stride, false);
    field_start += stride * n;
  }
}

PointCloud loadPcd(const fs::path& path, const std::string& bytes) {
  PointCloud cloud;
  const PcdHeader h = readPcdHeader(path, bytes);
  checkFields(path, h.fields, cloud);
  const long long points = h.points;
  cloud.width = static_cast<std::uint32_t>(h.width);
  cloud.height = static_cast<std::uint32_t>(h.height == 0 ? 1 : h.height);
  if (points == 0) { cloud.width = 0; cloud.height = 1; }
  cloud.sensor_pose = poseFromViewpoint(h.viewpoint);
  const std::size_t n = static_cast<std::size_t>(points);
  checkDataSize(path, h.data == "binary_compressed" ? DataKind::Compressed
                      : h.data == "ascii"           ? DataKind::Ascii
                                                  : DataKind::Binary,
                n, h.record, bytes.size() - h.pos, "points");
  cloud.points.assign(n, CloudPoint{});
  std::vector<Role> roles;
  for (const auto& f : h.fields) roles.push_back(roleOf(f.name));

  if (h.data == "ascii")
    readPcdAscii(path, bytes, h, roles, cloud);
  else
    readPcdBinary(path, bytes, h, roles, cloud);
  return cloud;
}

/// Binary record layout of a written PCD: x y z [rgb] [label], 4 bytes each.
std::vector<Field> outputFields(const PointCloud& cloud) {
  std::vector<Field> f{{"x", 'F', 4, 1, 0}, {"y", 'F', 4, 1, 4}, {"z", 'F', 4, 1, 8}};
  std::size_t off = 12;
  if (cloud.has_color) { f.push_back({"rgb", 'F', 4, 1, off}); off += 4; }
  if (cloud.has_label) { f.push_back({"label", 'U', 4, 1, off}); off += 4; }
  return f;
}

/// A written field, resolved from its name once per cloud rather than once per point.
enum class OutField { X, Y, Z, Rgb, Label };

std::vector<OutField> outputRoles(const std::vector<Field>& fields) {
  std::vector<OutField> roles;
  for (const auto& f : fields)
    roles.push_back(f.name == "x" ? OutField::X : f.name == "y" ? OutField::Y : f.name == "z" ? OutField::Z
                    : f.name == "rgb" ? OutField::Rgb : OutField::Label);
  return roles;
}

inline void putField(std::uint8_t* dst, const CloudPoint& p, OutField role) {
  switch (role) {
    case OutField::X: std::memcpy(dst, &p.x, 4); break;
    case OutField::Y: std::memcpy(dst, &p.y, 4); break;
    case OutField::Z: std::memcpy(dst, &p.z, 4); break;
    case OutField::Rgb: {
      const std::uint32_t v = (std::uint32_t(p.r) << 16) | (std::uint32_t(p.g) << 8) | p.b;
      std::memcpy(dst, &v, 4);
      break;
    }
    case OutField::Label: {
      const std::uint32_t v = static_cast<std::uint32_t>(p.label);
      std::memcpy(dst, &v, 4);
      break;
    }
  }
}

std::string savePcd(const PointCloud& cloud, CloudFormat format) {
  const auto fields = outputFields(cloud);
  const auto roles = outputRoles(fields);
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format (written by octoclear)\nVERSION 0.7\nFIELDS";
  for (const auto& f : fields) h << ' ' << f.name;
  h << "\nSIZE";
  for (std::size_t i = 0; i < fields.size(); ++i) h << " 4";
  h << "\nTYPE";
  for (const auto& f : fields) h << ' ' << f.type;
  h << "\nCOUNT";
  for (std::size_t i = 0; i < fields.size(); ++i) h << " 1";
  h << "\nWIDTH " << cloud.width << "\nHEIGHT " << cloud.height << "\nVIEWPOINT";
  for (double v : viewpointFromPose(cloud.sensor_pose)) h << ' ' << formatReal(v);
  h << "\nPOINTS " << cloud.points.size() << "\nDATA ";
  const std::size_t n = cloud.points.size();
  const std::size_t record = fields.size() * 4;
  std::string out;
  if (format == CloudFormat::PcdAscii) {
    h << "ascii\n";
    out = h.str();
    for (const auto& p : cloud.points) {
      out += formatFloat(p.x) + ' ' + formatFloat(p.y) + ' ' + formatFloat(p.z);
      if (cloud.has_color) {
        // PCL writes packed rgb as a float; its bits are the colour (alpha byte 0).
        const std::uint32_t v = (std::uint32_t(p.r) << 16) | (std::uint32_t(p.g) << 8) | p.b;
        float f;
        std::memcpy(&f, &v, 4);
        out += ' ' + formatFloat(f);
      }
      if (cloud.has_label) out += ' ' + std::to_string(static_cast<std::uint32_t>(p.label));
      out += '\n';
    }
    return out;
  }
  std::vector<std::uint8_t> raw(n * record);
  if (format == CloudFormat::PcdBinary) {
    h << "binary\n";
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < fields.size(); ++k)
        putField(raw.data() + i * record + fields[k].offset, cloud.points[i], roles[k]);
    out = h.str();
    out.append(reinterpret_cast<const char*>(raw.data()), raw.size());
    return out;
  }
  h << "binary_compressed\n";
  std::size_t field_start = 0;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    for (std::size_t i = 0; i < n; ++i) putField(raw.data() + field_start + i * 4, cloud.points[i], roles[k]);
    field_start += 4 * n;
  }
  const auto packed = detail::lzfCompress(raw.data(), raw.size());
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(packed.size()),
                                  static_cast<std::uint32_t>(raw.size())};
  out = h.str();
  out.append(reinterpret_cast<const char*>(sizes), 8);
  out.append(reinterpret_cast<const char*>(packed.data()), packed.size());
  return out;
}

// ---------------------------------------------------------------------------------------------
// PLY

Field plyField(const fs::path& path, int line, const std::string& type, const std::string& name) {
  const std::string t = lower(type);
  Field f;
  f.name = lower(name);
  if (t == "char" || t == "int8") { f.type = 'I'; f.size = 1; }
  else if (t == "uchar" || t == "uint8") { f.type = 'U'; f.size = 1; }
  else if (t == "short" || t == "int16") { f.type = 'I'; f.size = 2; }
  else if (t == "ushort" || t == "uint16") { f.type = 'U'; f.size = 2; }
  else if (t == "int" || t == "int32") { f.type = 'I'; f.size = 4; }
  else if (t == "uint" || t == "uint32") { f.type = 'U'; f.size = 4; }
  else if (t == "float" || t == "float32") { f.type = 'F'; f.size = 4; }
  else if (t == "double" || t == "float64") { f.type = 'F'; f.size = 8; }
  else failLine(path, line, "unknown PLY property type '" + type + "'");
  return f;
}

PointCloud loadPly(const fs::path& path, const std::string& bytes) {
  if (bytes.compare(0, 3, "ply") != 0) fail(path, "not a PLY file: it does not start with 'ply'");
  PointCloud cloud;
  std::vector<Field> fields;
  std::string format;
  long long vertices = -1, cols = -1, rows = -1;
  bool in_vertex = false, vertex_seen = false, vertex_first = true;
  std::size_t pos = 0;
  int line_no = 0;
  bool ended = false;
  std::vector<double> viewpoint{0, 0, 0, 1, 0, 0, 0};
  while (pos < bytes.size()) {
    std::string line = nextLine(bytes, pos);
    ++line_no;
    const auto words = splitWords(line);
    if (words.empty()) continue;
    const std::string key = lower(words[0]);
    if (key == "ply") continue;
    if (key == "end_header") { ended = true; break; }
    if (key == "format") {
      if (words.size() < 2) failLine(path, line_no, "expected 'format <kind> 1.0'");
      format = lower(words[1]);
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        failLine(path, line_no, "unknown PLY format '" + words[1] + "'");
    } else if (key == "comment" || key == "obj_info") {
      // PCL records the organization as obj_info num_cols / num_rows; octoclear writes the
      // same, plus its viewpoint.
      if (words.size() >= 3 && lower(words[1]) == "num_cols") cols = parseCount(path, line_no, words[2], "num_cols");
      if (words.size() >= 3 && lower(words[1]) == "num_rows") rows = parseCount(path, line_no, words[2], "num_rows");
      if (words.size() == 9 && lower(words[1]) == "octoclear_viewpoint")
        for (int i = 0; i < 7; ++i) {
          viewpoint[i] = parseReal(path, line_no, words[i + 2], "viewpoint");
          if (!std::isfinite(viewpoint[i]))
            failLine(path, line_no, "octoclear_viewpoint: expected 7 finite numbers, found '" + words[i + 2] + "'");
        }
    } else if (key == "element") {
      if (words.size() != 3) failLine(path, line_no, "expected 'element <name> <count>'");
      in_vertex = lower(words[1]) == "vertex";
      if (in_vertex) {
        vertex_seen = true;
        vertices = parseCount(path, line_no, words[2], "the vertex count");
      } else if (!vertex_seen) {
        vertex_first = false;
      }
    } else if (key == "property") {
      if (!in_vertex) continue;
      if (words.size() >= 2 && lower(words[1]) == "list")
        failLine(path, line_no, "list properties on vertices are not supported");
      if (words.size() != 3) failLine(path, line_no, "expected 'property <type> <name>'");
      fields.push_back(plyField(path, line_no, words[1], words[2]));
    } else {
      failLine(path, line_no, "unknown PLY header line '" + words[0] + "'");
    }
  }
  if (!ended) fail(path, "truncated: the PLY header has no end_header");
  if (format.empty()) fail(path, "the PLY header has no format line");
  if (!vertex_seen) fail(path, "the PLY file has no vertex element");
  if (!vertex_first) fail(path, "the vertex element must come first in the PLY file");
  if (vertices < 0 || vertices > 200'000'000) fail(path, "implausible vertex count " + std::to_string(vertices));
  std::size_t record = 0;
  for (auto& f : fields) { f.offset = record; record += f.size; }
  checkFields(path, fields, cloud);
  const std::size_t n = static_cast<std::size_t>(vertices);
  checkDataSize(path, format == "ascii" ? DataKind::Ascii : DataKind::Binary, n, record, bytes.size() - pos,
                "vertices");
  cloud.points.assign(n, CloudPoint{});
  if (cols > 0 && rows > 0 && static_cast<std::size_t>(cols * rows) == n) {
    cloud.width = static_cast<std::uint32_t>(cols);
    cloud.height = static_cast<std::uint32_t>(rows);
  } else {
    cloud.width = static_cast<std::uint32_t>(n);
    cloud.height = 1;
  }
  cloud.sensor_pose = poseFromViewpoint(viewpoint);
  std::vector<Role> roles;
  for (const auto& f : fields) roles.push_back(roleOf(f.name));
  if (format == "ascii") {
    std::size_t i = 0;
    while (i < n) {
      if (pos >= bytes.size())
        fail(path, "truncated: the header announces " + std::to_string(n) + " vertices, the data has " +
                       std::to_string(i));
      const std::string line = nextLine(bytes, pos);
      ++line_no;
      const auto words = splitWords(line);
      if (words.empty()) continue;
      if (words.size() < fields.size())
        failLine(path, line_no, "expected " + std::to_string(fields.size()) + " values, found " +
                                    std::to_string(words.size()));
      for (std::size_t k = 0; k < fields.size(); ++k) {
        Field f = fields[k];
        if (roles[k] == Role::Rgb || roles[k] == Role::Rgba) f.type = f.type == 'F' ? 'F' : 'U';
        if (!applyAscii(cloud.points[i], roles[k], f, words[k]))
          failLine(path, line_no, "cannot read '" + words[k] + "' as property " + f.name);
      }
      ++i;
    }
    return cloud;
  }
  const bool big = format == "binary_big_endian";
  const std::uint8_t* body = reinterpret_cast<const std::uint8_t*>(bytes.data()) + pos;
  const std::size_t body_size = bytes.size() - pos;
  if (body_size < n * record)
    fail(path, "truncated: " + std::to_string(n) + " vertices need " + std::to_string(n * record) +
                   " bytes, the file has " + std::to_string(body_size));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < fields.size(); ++k)
      applyBinary(cloud.points[i], roles[k], fields[k], body + i * record + fields[k].offset, big);
  return cloud;
}

std::string savePly(const PointCloud& cloud, CloudFormat format) {
  std::ostringstream h;
  h << "ply\nformat " << (format == CloudFormat::PlyAscii ? "ascii" : "binary_little_endian")
    << " 1.0\ncomment written by octoclear\n";
  h << "obj_info num_cols " << cloud.width << "\nobj_info num_rows " << cloud.height << "\n";
  h << "comment octoclear_viewpoint";
  for (double v : viewpointFromPose(cloud.sensor_pose)) h << ' ' << formatReal(v);
  h << "\nelement vertex " << cloud.points.size()
    << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (cloud.has_color) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (cloud.has_label) h << "property int label\n";
  h << "end_header\n";
  std::string out = h.str();
  if (format == CloudFormat::PlyAscii) {
    for (const auto& p : cloud.points) {
      out += formatFloat(p.x) + ' ' + formatFloat(p.y) + ' ' + formatFloat(p.z);
      if (cloud.has_color)
        out += ' ' + std::to_string(p.r) + ' ' + std::to_string(p.g) + ' ' + std::to_string(p.b);
      if (cloud.has_label) out += ' ' + std::to_string(p.label);
      out += '\n';
    }
    return out;
  }
  const std::size_t record = 12 + (cloud.has_color ? 3 : 0) + (cloud.has_label ? 4 : 0);
  std::string raw(cloud.points.size() * record, '\0');
  std::size_t off = 0;
  for (const auto& p : cloud.points) {
    std::memcpy(&raw[off], &p.x, 4);
    std::memcpy(&raw[off + 4], &p.y, 4);
    std::memcpy(&raw[off + 8], &p.z, 4);
    off += 12;
    if (cloud.has_color) { raw[off] = static_cast<char>(p.r); raw[off + 1] = static_cast<char>(p.g); raw[off + 2] = static_cast<char>(p.b); off += 3; }
    if (cloud.has_label) { std::memcpy(&raw[off], &p.label, 4); off += 4; }
  }
  return out + raw;
}

}  // namespace

CloudFormat cloudFormatForPath(const fs::path& path) {
  return lower(path.extension().string()) == ".ply" ? CloudFormat::PlyBinary : CloudFormat::PcdBinary;
}

PointCloud loadCloud(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext != ".pcd" && ext != ".ply")
    fail(path, "unknown point-cloud file type '" + path.extension().string() + "' (expected .pcd or .ply)");
  requireRegularFile(path, "point cloud");
  const std::string bytes = readFile(path);
  if (bytes.empty()) fail(path, "the file is empty");
  return ext == ".pcd" ? loadPcd(path, bytes) : loadPly(path, bytes);
}

void saveCloud(const fs::path& path, const PointCloud& cloud, CloudFormat format) {
  if (cloud.points.size() != static_cast<std::size_t>(cloud.width) * cloud.height)
    throw Error("saveCloud(" + path.string() + "): width x height (" + std::to_string(cloud.width) +
                " x " + std::to_string(cloud.height) + ") does not match the " +
                std::to_string(cloud.points.size()) + " points");
  const bool ply = format == CloudFormat::PlyAscii || format == CloudFormat::PlyBinary;
  writeFileAtomic(path, ply ? savePly(cloud, format) : savePcd(cloud, format));
}

}  // namespace octoclear::world_model
