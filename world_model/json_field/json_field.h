#pragma once
/// The one reader of fields in octoclear's JSON files (scene.json, plan.json, the robot config
/// and the perception config). Private to the modules that read JSON: no public header includes
/// it, so nlohmann types stay out of the public API.
///
/// Every value is checked for its type (and, for integers, its range) before it is converted,
/// and every error has one format:
///
///     SOURCE: field 'PATH': WHAT
///
/// SOURCE names the file, PATH the field as written in the file (`objects[3].X_WO.rotation[1]`,
/// `(top level)` for the whole document), WHAT what was expected and what was found
/// (`expected a number, got a string "x"`). A reader may put a note before the field
/// (`scene.json: object 7, field 'objects[2].shape.radius_m': ...`).
#include <cstdint>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/file_guard.h"

namespace octoclear::json_field {

/// ordered_json keeps the file's key order, so the first bad or unknown field in the file is
/// the one reported.
using Json = nlohmann::ordered_json;

/// The one writer of plain fields: writes members of `object` into the JSON object `json` under
/// the members' own names, in the order given, e.g.
/// OCTOCLEAR_JSON_PUT_MEMBERS(j, camera, fx, fy) does j["fx"] = camera.fx; j["fy"] = camera.fy;
/// (up to 63 members; nlohmann's own macro of the field list).
#define OCTOCLEAR_JSON_PUT_MEMBERS(json, object, ...)                         \
  do {                                                                        \
    auto& nlohmann_json_j = (json);                                           \
    const auto& nlohmann_json_t = (object);                                   \
    NLOHMANN_JSON_EXPAND(NLOHMANN_JSON_PASTE(NLOHMANN_JSON_TO, __VA_ARGS__)) \
  } while (false)

/// A number as messages show it: 6 significant digits.
inline std::string formatNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// A value as messages show it: compact JSON, at most 60 characters.
inline std::string show(const Json& j) {
  std::string s;
  try {
    s = j.dump(-1, ' ', false, Json::error_handler_t::replace);
  } catch (...) {
    s = "<unprintable>";
  }
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

inline std::string typeName(const Json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number_integer()) return "an integer";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}

/// What was found, for "got ...": its type and its value (`a string "x"`, `null`).
inline std::string describe(const Json& j) { return j.is_null() ? std::string("null") : typeName(j) + " " + show(j); }

/// Throws octoclear::Error "SOURCE: [NOTE, ]field 'PATH': WHAT".
[[noreturn]] inline void fail(const std::string& source, const std::string& path, const std::string& what,
                              const std::string& note = "") {
  std::string msg = source + ": ";
  if (!note.empty()) msg += note + ", ";
  msg += "field '" + (path.empty() ? std::string("(top level)") : path) + "': " + what;
  throw Error(msg);
}

/// Parses JSON `text` read from `source`. The text is checked first (checkJsonText: nesting,
/// numbers beyond a double); a syntax error is "SOURCE: not valid JSON: ...".
inline Json parse(const std::string& text, const std::string& source, Json::parser_callback_t callback = nullptr) {
  checkJsonText(text, source);
  try {
    return Json::parse(text, callback);
  } catch (const Json::exception& e) {
    std::string what = e.what();
    const auto pos = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] "
    if (pos != std::string::npos) what = what.substr(pos + 2);
    throw Error(source + ": not valid JSON: " + what);
  }
}

/// One value of a parsed document and where it is: the file, the field path, a note.
class Field {
 public:
  Field(const Json& value, std::string source, std::string path = "", std::string note = "")
      : v_(&value), source_(std::move(source)), path_(std::move(path)), note_(std::move(note)) {}

  const Json& json() const { return *v_; }
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }
  const std::string& note() const { return note_; }
  bool isNull() const { return v_->is_null(); }

  /// The path of member `key` of this field (`table.width_m`).
  std::string memberPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  /// Member `key` (`value` is that member), with its path and this field's note.
  Field member(const std::string& key, const Json& value) const { return Field(value, source_, memberPath(key), note_); }
  /// Member `key` of this object, or nothing when it is absent.
  std::optional<Field> find(const std::string& key) const {
    if (!v_->is_object()) expected("a JSON object");
    const auto it = v_->find(key);
    if (it == v_->end()) return std::nullopt;
    return member(key, *it);
  }
  /// Member `key` of this object, which must be there.
  Field get(const std::string& key) const {
    auto f = find(key);
    if (!f) json_field::fail(source_, memberPath(key), "missing (required)", note_);
    return *f;
  }
  /// Element `i` of this array (checked with array() or items() first).
  Field at(std::size_t i) const { return Field((*v_)[i], source_, path_ + "[" + std::to_string(i) + "]", note_); }
  /// The same value with another note (the object a field belongs to, say).
  Field withNote(std::string note) const { return Field(*v_, source_, path_, std::move(note)); }

  [[noreturn]] void fail(const std::string& what) const { json_field::fail(source_, path_, what, note_); }
  /// Fails with "expected WHAT, got <the value>".
  [[noreturn]] void expected(const std::string& what) const { fail("expected " + what + ", got " + describe(*v_)); }

  double number() const {
    if (!v_->is_number()) expected("a number");
    return v_->get<double>();
  }

  /// An integer in [lo, hi].
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const {
    if (!v_->is_number_integer()) expected("an integer");
    bool in_range;
    if (v_->is_number_unsigned()) {
      in_range = hi >= 0 && v_->get<std::uint64_t>() <= static_cast<std::uint64_t>(hi);
    } else {
      const std::int64_t x = v_->get<std::int64_t>();
      in_range = x >= lo && x <= hi;
    }
    if (!in_range)
      fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + show(*v_));
    return v_->get<std::int64_t>();
  }

  /// An integer that fits the signed type Int (of at most 64 bits).
  template <class Int>
  Int integer() const {
    return static_cast<Int>(integer(std::numeric_limits<Int>::min(), std::numeric_limits<Int>::max()));
  }

  std::uint64_t unsignedInteger() const {
    if (!v_->is_number_unsigned()) expected("an unsigned 64-bit integer");
    return v_->get<std::uint64_t>();
  }

  std::string string() const {
    if (!v_->is_string()) expected("a string");
    return v_->get<std::string>();
  }

  bool boolean() const {
    if (!v_->is_boolean()) expected("true or false");
    return v_->get<bool>();
  }

  /// Checks that this is an array (`what` says of what, for the message) and returns its size.
  std::size_t array(const std::string& what = "") const {
    if (!v_->is_array()) expected(what.empty() ? "an array" : "an array of " + what);
    return v_->size();
  }

  /// The elements of this array.
  std::vector<Field> items(const std::string& what = "") const {
    const std::size_t n = array(what);
    std::vector<Field> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) out.push_back(at(i));
    return out;
  }

  /// An array of exactly `n` numbers.
  std::vector<double> numbers(std::size_t n) const {
    if (!v_->is_array() || v_->size() != n) expected("an array of " + std::to_string(n) + " numbers");
    return anyNumbers();
  }

  /// An array of numbers of any length.
  std::vector<double> anyNumbers() const {
    std::vector<double> out;
    for (const Field& e : items("numbers")) out.push_back(e.number());
    return out;
  }

  std::vector<std::string> strings() const {
    std::vector<std::string> out;
    for (const Field& e : items("strings")) out.push_back(e.string());
    return out;
  }

 private:
  const Json* v_;
  std::string source_, path_, note_;
};

/// The members of one JSON object. required() and optional() take a member and remember it;
/// finish() then rejects every member that was not taken, and only() every member not listed.
class Object {
 public:
  explicit Object(Field f) : f_(std::move(f)) {
    if (!f_.json().is_object()) f_.expected("a JSON object");
  }

  const Field& field() const { return f_; }
  std::string memberPath(const std::string& key) const { return f_.memberPath(key); }
  /// A note for the messages about this object's members from now on ("object 7").
  void setNote(std::string note) { f_ = f_.withNote(std::move(note)); }
  bool has(const std::string& key) const { return f_.json().contains(key); }

  Field required(const std::string& key) {
    used_.insert(key);
    return f_.get(key);
  }

  std::optional<Field> optional(const std::string& key) {
    used_.insert(key);
    return f_.find(key);
  }

  double number(const std::string& key) { return required(key).number(); }
  std::string string(const std::string& key) { return required(key).string(); }
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
    return required(key).integer(lo, hi);
  }
  Object child(const std::string& key) { return Object(required(key)); }

  /// Rejects the first member (in file order) that no required() or optional() asked for.
  void finish() const { only(std::vector<std::string>(used_.begin(), used_.end())); }

  /// Rejects the first member (in file order) that is not in `allowed`.
  void only(const std::vector<std::string>& allowed) const {
    const std::set<std::string> ok(allowed.begin(), allowed.end());
    for (auto it = f_.json().begin(); it != f_.json().end(); ++it) {
      if (ok.count(it.key())) continue;
      std::string list;
      for (const auto& k : ok) list += (list.empty() ? "" : ", ") + k;
      json_field::fail(f_.source(), memberPath(it.key()), "unknown field (expected only: " + list + ")", f_.note());
    }
  }

 private:
  Field f_;
  std::set<std::string> used_;
};

}  // namespace octoclear::json_field
