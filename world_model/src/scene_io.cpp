#include "octoclear/world_model/scene_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/file_guard.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/footprint.h"
#include "json_field.h"

namespace octoclear::world_model {
namespace {

// ordered_json keeps the file's key order (for messages) and our own order when writing.
using Json = json_field::Json;

using json_field::Field;
using json_field::Object;

std::string num(double v) { return json_field::formatNumber(v); }

/// Where a message points: the file, and the object when inside one.
struct Context {
  std::string source;
  std::string object;  // "object 3", or "" outside objects
};

[[noreturn]] void fail(const Context& ctx, const std::string& field, const std::string& what) {
  json_field::fail(ctx.source, field, what, ctx.object);
}

Pose readPose(Object r) {
  Pose X = Pose::Identity();
  const std::vector<double> t = r.required("translation_m").numbers(3);
  X.translation() = Vec3(t[0], t[1], t[2]);
  const Field rot = r.required("rotation");
  if (rot.array() != 3) rot.expected("3 rows of 3 numbers (row-major rotation matrix)");
  for (int i = 0; i < 3; ++i) {
    const std::vector<double> row = rot.at(i).numbers(3);
    for (int k = 0; k < 3; ++k) X.matrix()(i, k) = row[k];
  }
  r.finish();
  return X;
}

Json writePose(const Pose& X) {
  Json j;
  j["translation_m"] = Json::array({X.translation().x(), X.translation().y(), X.translation().z()});
  Json rot = Json::array();
  for (int i = 0; i < 3; ++i) rot.push_back(Json::array({X.matrix()(i, 0), X.matrix()(i, 1), X.matrix()(i, 2)}));
  j["rotation"] = rot;
  return j;
}

Shape readShape(Object r) {
  const std::string type = r.string("type");
  Shape s;
  if (type == "cylinder") {
    s.type = ShapeType::Cylinder;
    s.radius_m = r.number("radius_m");
  } else if (type == "box") {
    s.type = ShapeType::Box;
    s.size_x_m = r.number("size_x_m");
    s.size_y_m = r.number("size_y_m");
  } else {
    r.required("type").fail("unknown shape type '" + type + "' (expected \"cylinder\" or \"box\")");
  }
  s.height_m = r.number("height_m");
  r.finish();
  return s;
}

Json writeShape(const Shape& s) {
  Json j;
  if (s.type == ShapeType::Cylinder) {
    j["type"] = "cylinder";
    j["radius_m"] = s.radius_m;
  } else {
    j["type"] = "box";
    j["size_x_m"] = s.size_x_m;
    j["size_y_m"] = s.size_y_m;
  }
  j["height_m"] = s.height_m;
  return j;
}

/// A list of table edges ("-x", "+x", "-y", "+y").
std::vector<TableEdge> readEdges(const Field& f) {
  std::vector<TableEdge> out;
  for (const Field& x : f.items("table edges")) {
    const auto e = x.json().is_string() ? tableEdgeFromName(x.json().get<std::string>()) : std::nullopt;
    if (!e) x.expected("one of \"-x\", \"+x\", \"-y\", \"+y\" (a table edge)");
    out.push_back(*e);
  }
  return out;
}

Table readTable(Object r) {
  Table t;
  t.length_m = r.number("length_m");
  t.width_m = r.number("width_m");
  t.height_m = r.number("height_m");
  t.thickness_m = r.number("thickness_m");
  for (const Field& v : r.required("support_polygon_W").items("[x, y] vertices")) {
    const std::vector<double> p = v.numbers(2);
    t.support_polygon_W.emplace_back(p[0], p[1]);
  }
  // optional: scenes written before walls existed have none
  if (const auto walls = r.optional("walls")) t.walls = readEdges(*walls);
  if (const auto edges = r.optional("base_edges")) {  // optional: left out, the base may stand off every open edge
    t.base_edges = readEdges(*edges);
    if (t.base_edges.empty()) edges->fail("must list at least one table edge (leave the field out to allow every edge)");
  }
  r.finish();
  return t;
}

Json writeTable(const Table& t) {
  Json j;
  j["length_m"] = t.length_m;
  j["width_m"] = t.width_m;
  j["height_m"] = t.height_m;
  j["thickness_m"] = t.thickness_m;
  Json poly = Json::array();
  for (const Vec2& p : t.support_polygon_W) poly.push_back(Json::array({p.x(), p.y()}));
  j["support_polygon_W"] = poly;
  if (!t.walls.empty()) {  // left out when empty, so wall-less scene files stay as they were
    Json walls = Json::array();
    for (TableEdge e : t.walls) walls.push_back(tableEdgeName(e));
    j["walls"] = walls;
  }
  if (!t.base_edges.empty()) {  // left out when empty, so older scene files stay as they were
    Json edges = Json::array();
    for (TableEdge e : t.base_edges) edges.push_back(tableEdgeName(e));
    j["base_edges"] = edges;
  }
  return j;
}

MovableObject readObject(const Field& f) {
  Object r(f);
  MovableObject o;
  o.id = static_cast<int>(r.integer("id", 0, std::numeric_limits<int>::max()));
  r.setNote("object " + std::to_string(o.id));
  o.name = r.string("name");
  o.shape = readShape(r.child("shape"));
  o.X_WO = readPose(r.child("X_WO"));
  {
    Object c = r.child("color");
    o.color.r = static_cast<std::uint8_t>(c.integer("r", 0, 255));
    o.color.g = static_cast<std::uint8_t>(c.integer("g", 0, 255));
    o.color.b = static_cast<std::uint8_t>(c.integer("b", 0, 255));
    c.finish();
  }
  o.point_count = static_cast<int>(r.integer("point_count", 0, std::numeric_limits<int>::max()));
  o.confidence = r.number("confidence");
  o.fit_residual_m = r.number("fit_residual_m");
  // Optional: the id of the object it rests on (absent: the table).
  if (const auto sup = r.optional("support")) o.support_id = static_cast<int>(sup->integer(0, std::numeric_limits<int>::max()));
  r.finish();
  return o;
}

Json writeObject(const MovableObject& o) {
  Json j;
  j["id"] = o.id;
  j["name"] = o.name;
  j["shape"] = writeShape(o.shape);
  j["X_WO"] = writePose(o.X_WO);
  j["color"] = Json{{"r", o.color.r}, {"g", o.color.g}, {"b", o.color.b}};
  j["point_count"] = o.point_count;
  j["confidence"] = o.confidence;
  j["fit_residual_m"] = o.fit_residual_m;
  if (o.support_id) j["support"] = *o.support_id;
  return j;
}

RobotPlacement readRobot(Object r) {
  RobotPlacement p;
  {
    Object b = r.child("base");
    p.base.x = b.number("x_m");
    p.base.y = b.number("y_m");
    p.base.yaw = b.number("yaw_rad");
    b.finish();
  }
  p.urdf = r.string("urdf");
  p.torso_lift_m = r.number("torso_lift_m");
  r.finish();
  return p;
}

Json writeRobot(const RobotPlacement& p) {
  Json j;
  j["base"] = Json{{"x_m", p.base.x}, {"y_m", p.base.y}, {"yaw_rad", p.base.yaw}};
  j["urdf"] = p.urdf;
  j["torso_lift_m"] = p.torso_lift_m;
  return j;
}

Camera readCamera(Object r) {
  Camera c;
  c.width_px = static_cast<int>(r.integer("width_px", 1, 1 << 16));
  c.height_px = static_cast<int>(r.integer("height_px", 1, 1 << 16));
  c.fx = r.number("fx");
  c.fy = r.number("fy");
  c.cx = r.number("cx");
  c.cy = r.number("cy");
  c.min_range_m = r.number("min_range_m");
  c.max_range_m = r.number("max_range_m");
  c.X_WC = readPose(r.child("X_WC"));
  r.finish();
  return c;
}

Json writeCamera(const Camera& c) {
  Json j;
  OCTOCLEAR_JSON_PUT_MEMBERS(j, c, width_px, height_px, fx, fy, cx, cy, min_range_m, max_range_m);
  j["X_WC"] = writePose(c.X_WC);
  return j;
}

GeneratorInfo readGenerator(Object r) {
  GeneratorInfo g;
  g.preset = r.string("preset");
  g.seed = r.required("seed").unsignedInteger();
  g.requested_objects = static_cast<int>(r.integer("requested_objects", 0, std::numeric_limits<int>::max()));
  g.min_gap_m = r.number("min_gap_m");
  g.shapes = r.required("shapes").strings();
  g.target_choice = r.string("target_choice");
  g.noise_model = r.string("noise_model");
  g.cloud_file = r.string("cloud_file");
  r.finish();
  return g;
}

Json writeGenerator(const GeneratorInfo& g) {
  Json j;
  OCTOCLEAR_JSON_PUT_MEMBERS(j, g, preset, seed, requested_objects, min_gap_m, shapes, target_choice,
                             noise_model, cloud_file);
  return j;
}

PerceptionInfo readPerception(Object r) {
  PerceptionInfo p;
  p.cloud_file = r.string("cloud_file");
  p.X_WS = readPose(r.child("X_WS"));
  const std::vector<double> plane = r.required("table_plane_S").numbers(4);
  p.table_plane_S = Eigen::Vector4d(plane[0], plane[1], plane[2], plane[3]);
  p.unknown_fraction = r.number("unknown_fraction");
  p.warnings = r.required("warnings").strings();
  r.finish();
  return p;
}

Json writePerception(const PerceptionInfo& p) {
  Json j;
  j["cloud_file"] = p.cloud_file;
  j["X_WS"] = writePose(p.X_WS);
  j["table_plane_S"] = Json::array({p.table_plane_S[0], p.table_plane_S[1], p.table_plane_S[2], p.table_plane_S[3]});
  j["unknown_fraction"] = p.unknown_fraction;
  j["warnings"] = p.warnings;
  return j;
}

bool isScalar(const Json& j) { return !j.is_object() && !j.is_array(); }

// Pretty printer: 2-space indent, arrays of scalars on one line. Scalars use nlohmann's
// shortest round-trip number form, so every double parses back bit-identical.
void emit(const Json& j, int indent, std::string& out) {
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    if (j.size() <= 4 && std::all_of(j.begin(), j.end(), isScalar)) {  // {"r": 1, "g": 2, "b": 3}
      out += "{";
      bool first = true;
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (!first) out += ", ";
        first = false;
        out += Json(it.key()).dump() + ": " + it.value().dump();
      }
      out += "}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out.append(static_cast<std::size_t>(indent + 2), ' ');
      out += Json(it.key()).dump();
      out += ": ";
      emit(it.value(), indent + 2, out);
    }
    out += "\n";
    out.append(static_cast<std::size_t>(indent), ' ');
    out += "}";
  } else if (j.is_array()) {
    if (j.empty()) {
      out += "[]";
      return;
    }
    if (std::all_of(j.begin(), j.end(), isScalar)) {
      out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) {
        if (i) out += ", ";
        out += j[i].dump();
      }
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) out += ",\n";
      out.append(static_cast<std::size_t>(indent + 2), ' ');
      emit(j[i], indent + 2, out);
    }
    out += "\n";
    out.append(static_cast<std::size_t>(indent), ' ');
    out += "]";
  } else {
    out += j.dump();
  }
}

// ---- validation -----------------------------------------------------------------------------

class Validator {
 public:
  Validator(const std::string& source, const SceneValidationOptions& opt) : opt_(opt) { ctx_.source = source; }

  void setObject(const std::string& object) { ctx_.object = object; }

  void finite(const std::string& field, double v) {
    if (!std::isfinite(v)) fail(ctx_, field, "must be a finite number, got " + num(v));
  }
  void positive(const std::string& field, double v) {
    finite(field, v);
    if (!(v > 0.0)) fail(ctx_, field, "must be > 0, got " + num(v));
  }
  void nonNegative(const std::string& field, double v) {
    finite(field, v);
    if (v < 0.0) fail(ctx_, field, "must be >= 0, got " + num(v));
  }
  void bounded(const std::string& field, double v, double limit) {
    if (std::abs(v) > limit) fail(ctx_, field, "must be within +-" + num(limit) + " m, got " + num(v));
  }
  void pose(const std::string& field, const Pose& X) {
    for (int i = 0; i < 3; ++i) finite(field + ".translation_m[" + std::to_string(i) + "]", X.translation()[i]);
    const Eigen::Matrix3d R = X.linear();
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) finite(field + ".rotation[" + std::to_string(i) + "][" + std::to_string(k) + "]", R(i, k));
    const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (ortho > 1e-6 || R.determinant() < 0.0)
      fail(ctx_, field + ".rotation",
           "must be a rotation matrix (orthonormal, determinant +1); |R^T R - I| = " + num(ortho) +
               ", det = " + num(R.determinant()));
  }

  const Context& context() const { return ctx_; }
  const SceneValidationOptions& options() const { return opt_; }

 private:
  Context ctx_;
  SceneValidationOptions opt_;
};

void validateTable(Validator& v, const Table& t) {
  v.positive("table.length_m", t.length_m);
  v.positive("table.width_m", t.width_m);
  v.bounded("table.length_m", t.length_m, kMaxSceneExtentM);
  v.bounded("table.width_m", t.width_m, kMaxSceneExtentM);
  v.positive("table.height_m", t.height_m);
  v.positive("table.thickness_m", t.thickness_m);
  for (std::size_t i = 0; i < t.walls.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (t.walls[k] == t.walls[i])
        fail(v.context(), "table.walls[" + std::to_string(i) + "]",
             "the edge " + tableEdgeName(t.walls[i]) + " is listed twice");
  for (std::size_t i = 0; i < t.base_edges.size(); ++i) {
    const std::string f = "table.base_edges[" + std::to_string(i) + "]";
    for (std::size_t k = 0; k < i; ++k)
      if (t.base_edges[k] == t.base_edges[i])
        fail(v.context(), f, "the edge " + tableEdgeName(t.base_edges[i]) + " is listed twice");
    if (std::find(t.walls.begin(), t.walls.end(), t.base_edges[i]) != t.walls.end())
      fail(v.context(), f,
           "the edge " + tableEdgeName(t.base_edges[i]) + " stands against a wall (table.walls); the base cannot stand there");
  }
  const auto& poly = t.support_polygon_W;
  if (poly.empty()) return;
  const std::string f = "table.support_polygon_W";
  if (poly.size() < 3)
    fail(v.context(), f, "needs at least 3 vertices (or none for the whole rectangle), got " + std::to_string(poly.size()));
  for (std::size_t i = 0; i < poly.size(); ++i) {
    v.finite(f + "[" + std::to_string(i) + "][0]", poly[i].x());
    v.finite(f + "[" + std::to_string(i) + "][1]", poly[i].y());
    const double tol = 1e-6;
    if (std::abs(poly[i].x()) > 0.5 * t.length_m + tol || std::abs(poly[i].y()) > 0.5 * t.width_m + tol)
      fail(v.context(), f + "[" + std::to_string(i) + "]",
           "vertex (" + num(poly[i].x()) + ", " + num(poly[i].y()) + ") lies outside the table rectangle ±" +
               num(0.5 * t.length_m) + " x ±" + num(0.5 * t.width_m));
  }
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const Vec2& c = poly[(i + 2) % poly.size()];
    const double cross = (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
    if (!(cross > 0.0))
      fail(v.context(), f + "[" + std::to_string((i + 1) % poly.size()) + "]",
           "the polygon must be convex and counter-clockwise (turn at this vertex is " +
               std::string(cross == 0.0 ? "straight" : "clockwise") + ")");
  }
}

void validateCamera(Validator& v, const Camera& c) {
  if (c.width_px <= 0 || c.width_px > kMaxCameraSidePx)
    fail(v.context(), "camera.width_px",
         "must be in [1, " + std::to_string(kMaxCameraSidePx) + "] pixels, got " + std::to_string(c.width_px));
  if (c.height_px <= 0 || c.height_px > kMaxCameraSidePx)
    fail(v.context(), "camera.height_px",
         "must be in [1, " + std::to_string(kMaxCameraSidePx) + "] pixels, got " + std::to_string(c.height_px));
  v.positive("camera.fx", c.fx);
  v.positive("camera.fy", c.fy);
  v.finite("camera.cx", c.cx);
  v.finite("camera.cy", c.cy);
  v.positive("camera.min_range_m", c.min_range_m);
  v.positive("camera.max_range_m", c.max_range_m);
  if (!(c.max_range_m > c.min_range_m))
    fail(v.context(), "camera.max_range_m",
         "must be greater than min_range_m = " + num(c.min_range_m) + ", got " + num(c.max_range_m));
  v.pose("camera.X_WC", c.X_WC);
}

void validateObjects(Validator& v, const Scene& s) {
  const SceneValidationOptions& opt = v.options();
  if (s.objects.size() > kMaxSceneObjects)
    fail(v.context(), "objects", "has " + std::to_string(s.objects.size()) + " entries; a scene holds at most " +
                                     std::to_string(kMaxSceneObjects));
  std::map<int, std::size_t> seen;  // id -> index
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const MovableObject& o = s.objects[i];
    const std::string at = "objects[" + std::to_string(i) + "]";
    v.setObject("object " + std::to_string(o.id));
    if (o.id < 0) fail(v.context(), at + ".id", "must be >= 0, got " + std::to_string(o.id));
    const auto [dup, fresh] = seen.emplace(o.id, i);
    if (!fresh)
      fail(v.context(), at + ".id",
           "duplicate id " + std::to_string(o.id) + " (also objects[" + std::to_string(dup->second) + "]); ids must be unique");
    if (o.name.empty()) fail(v.context(), at + ".name", "must not be empty");
    if (o.shape.type == ShapeType::Cylinder) {
      v.positive(at + ".shape.radius_m", o.shape.radius_m);
    } else {
      v.positive(at + ".shape.size_x_m", o.shape.size_x_m);
      v.positive(at + ".shape.size_y_m", o.shape.size_y_m);
    }
    v.positive(at + ".shape.height_m", o.shape.height_m);
    v.pose(at + ".X_WO", o.X_WO);
    if (!isUpright(o, opt.upright_tolerance_rad))
      fail(v.context(), at + ".X_WO.rotation",
           "the object must stand upright (its z axis along W's +z); its axis is " +
               num(std::acos(std::clamp(o.X_WO.linear()(2, 2), -1.0, 1.0))) + " rad from vertical");
    v.nonNegative(at + ".point_count", o.point_count);
    v.finite(at + ".confidence", o.confidence);
    if (o.confidence < 0.0 || o.confidence > 1.0)
      fail(v.context(), at + ".confidence", "must be in [0, 1], got " + num(o.confidence));
    v.nonNegative(at + ".fit_residual_m", o.fit_residual_m);
    const double bottom = o.X_WO.translation().z() - 0.5 * o.shape.height_m;
    if (o.support_id) {
      const MovableObject* below = nullptr;
      for (const auto& other : s.objects)
        if (other.id == *o.support_id) below = &other;
      if (*o.support_id == o.id || !below)
        fail(v.context(), at + ".support",
             *o.support_id == o.id ? "an object cannot rest on itself (support " + std::to_string(o.id) + ")"
                                   : "names object " + std::to_string(*o.support_id) + ", which is not in the scene");
      // A chain of supports ends on the table: no cycle.
      const MovableObject* walk = below;
      for (std::size_t steps = 0; walk && walk->support_id; ++steps) {
        if (steps >= s.objects.size())
          fail(v.context(), at + ".support", "the supports form a cycle (object " + std::to_string(o.id) +
                                                 " rests, through others, on itself); a stack ends on the table");
        const int next = *walk->support_id;
        walk = nullptr;
        for (const auto& other : s.objects)
          if (other.id == next) walk = &other;
      }
      const double support_top = below->X_WO.translation().z() + 0.5 * below->shape.height_m;
      if (std::abs(bottom - support_top) > opt.resting_tolerance_m)
        fail(v.context(), at + ".X_WO.translation_m",
             "z = " + num(o.X_WO.translation().z()) + " puts the object's bottom at z = " + num(bottom) +
                 ", not on the top of its support, object " + std::to_string(below->id) + " (z = " + num(support_top) +
                 ")");
      if (footprintClearance(o, *below) >= 0.0)
        fail(v.context(), at + ".support",
             "object " + std::to_string(below->id) + " is no support: their footprints do not overlap (clearance " +
                 num(footprintClearance(o, *below)) + " m)");
    } else if (std::abs(bottom) > opt.resting_tolerance_m)
      fail(v.context(), at + ".X_WO.translation_m",
           "z = " + num(o.X_WO.translation().z()) + " puts the object's bottom at z = " + num(bottom) +
               ", not on the table top (z = 0); an object on the table has z = height_m / 2 = " +
               num(0.5 * o.shape.height_m));
    const double margin = supportMargin(s.table, o);
    if (margin < -opt.support_tolerance_m)
      fail(v.context(), at + ".X_WO.translation_m",
           "the object at (" + num(o.X_WO.translation().x()) + ", " + num(o.X_WO.translation().y()) +
               ") stands off the table: its footprint sticks out of the support region by " + num(-margin) + " m");
  }
  // Overlaps: a uniform grid of cells as wide as the largest footprint diameter, so each
  // object is compared only with the objects in its own and the 8 neighbouring cells. The
  // report names the first object (in file order) that overlaps an earlier one, and the
  // earliest such one, as a plain double loop would.
  double r_max = 0.0;
  for (const auto& o : s.objects) r_max = std::max(r_max, o.shape.footprintRadius());
  const double cell = std::max(2.0 * r_max + std::max(opt.overlap_tolerance_m, 0.0), 1e-6);
  std::map<std::pair<long long, long long>, std::vector<std::size_t>> grid;
  auto cellOf = [&](const MovableObject& o) {
    return std::make_pair(static_cast<long long>(std::floor(o.X_WO.translation().x() / cell)),
                          static_cast<long long>(std::floor(o.X_WO.translation().y() / cell)));
  };
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const auto [cx, cy] = cellOf(s.objects[i]);
    std::size_t first = i;
    double first_c = 0.0;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find({cx + dx, cy + dy});
        if (it == grid.end()) continue;
        for (std::size_t k : it->second) {
          if (k >= first) continue;
          // An object and the one it rests on share a footprint by design: one is above the other.
          if (s.objects[i].support_id == s.objects[k].id || s.objects[k].support_id == s.objects[i].id) continue;
          const double c = footprintClearance(s.objects[i], s.objects[k]);
          if (c < -opt.overlap_tolerance_m) {
            first = k;
            first_c = c;
          }
        }
      }
    if (first != i) {
      v.setObject("object " + std::to_string(s.objects[i].id));
      fail(v.context(), "objects[" + std::to_string(i) + "].X_WO.translation_m",
           "overlaps object " + std::to_string(s.objects[first].id) + " (objects[" + std::to_string(first) + "]) by " +
               num(-first_c) + " m; objects must not intersect");
    }
    grid[{cx, cy}].push_back(i);
  }
  v.setObject("");
}

}  // namespace

void validateRobotPlacement(const Scene& s, const std::string& source) {
  if (std::abs(s.robot.base.x) < 0.5 * s.table.length_m && std::abs(s.robot.base.y) < 0.5 * s.table.width_m)
    fail(Context{source, ""}, "robot.base",
         "the base at (" + num(s.robot.base.x) + ", " + num(s.robot.base.y) + ") stands inside the table (" +
             num(s.table.length_m) + " x " + num(s.table.width_m) + " m, centred at the origin); the robot stands beside it");
}

void validateScene(const Scene& s, const std::string& source, const SceneValidationOptions& options) {
  Validator v(source, options);
  validateTable(v, s.table);
  v.finite("robot.base.x_m", s.robot.base.x);
  v.finite("robot.base.y_m", s.robot.base.y);
  v.bounded("robot.base.x_m", s.robot.base.x, kMaxSceneExtentM);
  v.bounded("robot.base.y_m", s.robot.base.y, kMaxSceneExtentM);
  v.finite("robot.base.yaw_rad", s.robot.base.yaw);
  v.nonNegative("robot.torso_lift_m", s.robot.torso_lift_m);
  for (std::size_t i = 0; i < s.table.walls.size(); ++i) {
    // The robot stands on the room's side of every wall (a wall behind it would shut it out).
    const TableEdge e = s.table.walls[i];
    const double hx = 0.5 * s.table.length_m, hy = 0.5 * s.table.width_m;
    const double bx = s.robot.base.x, by = s.robot.base.y;
    const bool beyond = (e == TableEdge::MinusX && bx < -hx) || (e == TableEdge::PlusX && bx > hx) ||
                        (e == TableEdge::MinusY && by < -hy) || (e == TableEdge::PlusY && by > hy);
    if (beyond)
      fail(v.context(), "table.walls[" + std::to_string(i) + "]",
           "a wall at the " + tableEdgeName(e) + " edge stands between the table and the robot (base at (" + num(bx) +
               ", " + num(by) + ")); the robot must be on the open side of every wall");
  }
  if (!s.table.base_edges.empty()) {
    // The home base stands off one of the edges the base may use (beyond it, seen from the table).
    const double hx = 0.5 * s.table.length_m, hy = 0.5 * s.table.width_m;
    const double bx = s.robot.base.x, by = s.robot.base.y;
    bool off_one = false;
    std::string names;
    for (TableEdge e : s.table.base_edges) {
      off_one |= (e == TableEdge::MinusX && bx < -hx) || (e == TableEdge::PlusX && bx > hx) ||
                 (e == TableEdge::MinusY && by < -hy) || (e == TableEdge::PlusY && by > hy);
      names += (names.empty() ? "" : ", ") + tableEdgeName(e);
    }
    if (!off_one)
      fail(v.context(), "table.base_edges",
           "the robot's base at (" + num(bx) + ", " + num(by) + ") stands off none of the edges it may use (" + names +
               "); put robot.base beyond one of them or list its edge");
  }
  if (s.camera) validateCamera(v, *s.camera);
  validateObjects(v, s);
  if (s.target_id && !s.findObject(*s.target_id))
    fail(v.context(), "target_id", "names object " + std::to_string(*s.target_id) + ", which is not in 'objects'");
  if (s.generator) {
    if (s.generator->requested_objects < 0)
      fail(v.context(), "generator.requested_objects", "must be >= 0");
    v.nonNegative("generator.min_gap_m", s.generator->min_gap_m);
  }
  if (s.perception) {
    v.pose("perception.X_WS", s.perception->X_WS);
    for (int i = 0; i < 4; ++i) v.finite("perception.table_plane_S[" + std::to_string(i) + "]", s.perception->table_plane_S[i]);
    v.finite("perception.unknown_fraction", s.perception->unknown_fraction);
    if (s.perception->unknown_fraction < 0.0 || s.perception->unknown_fraction > 1.0)
      fail(v.context(), "perception.unknown_fraction", "must be in [0, 1], got " + num(s.perception->unknown_fraction));
  }
}

Scene sceneFromJson(const std::string& text, const std::string& source, const SceneValidationOptions& options) {
  // Duplicate keys are silently merged by JSON parsers; a scene file with two "radius_m" is
  // almost surely a mistake, so they are rejected here while parsing.
  struct Frame {
    std::string key_of_object;
    std::set<std::string> keys;
  };
  std::vector<Frame> stack;
  std::string last_key;
  Json::parser_callback_t cb = [&](int /*depth*/, nlohmann::detail::parse_event_t event, Json& parsed) {
    using E = nlohmann::detail::parse_event_t;
    if (event == E::object_start) {
      stack.push_back({last_key, {}});
    } else if (event == E::object_end) {
      if (!stack.empty()) stack.pop_back();
    } else if (event == E::key) {
      last_key = parsed.get<std::string>();
      if (!stack.empty() && !stack.back().keys.insert(last_key).second)
        throw Error(source + ": duplicate key '" + last_key + "'" +
                    (stack.back().key_of_object.empty() ? std::string(" at the top level")
                                                        : " inside '" + stack.back().key_of_object + "'"));
    }
    return true;
  };
  const Json root = json_field::parse(text, source, cb);
  Object r(Field(root, source));
  // The format comes first: a file of another kind should say so, not list missing fields.
  const auto format = r.optional("format");
  if (!format)
    fail(Context{source, ""}, "format", std::string("missing; expected \"") + kSceneFormat + "\" (is this an octoclear scene file?)");
  if (!format->json().is_string() || format->json().get<std::string>() != kSceneFormat)
    format->fail("unsupported format " + json_field::show(format->json()) + "; this version of octoclear reads \"" +
                 kSceneFormat + "\"");
  Scene s;
  s.table = readTable(r.child("table"));
  s.robot = readRobot(r.child("robot"));
  if (!r.required("camera").isNull()) s.camera = readCamera(r.child("camera"));
  if (const Field t = r.required("target_id"); !t.isNull())
    s.target_id = static_cast<int>(t.integer(0, std::numeric_limits<int>::max()));
  for (const Field& o : r.required("objects").items("objects")) s.objects.push_back(readObject(o));
  if (!r.required("generator").isNull()) s.generator = readGenerator(r.child("generator"));
  if (!r.required("perception").isNull()) s.perception = readPerception(r.child("perception"));
  s.static_map_file = r.string("static_map_file");
  r.finish();
  validateScene(s, source, options);
  return s;
}

std::string sceneToJson(const Scene& s) {
  Json j;
  j["format"] = kSceneFormat;
  j["target_id"] = s.target_id ? Json(*s.target_id) : Json(nullptr);
  j["table"] = writeTable(s.table);
  j["robot"] = writeRobot(s.robot);
  j["camera"] = s.camera ? writeCamera(*s.camera) : Json(nullptr);
  Json objs = Json::array();
  for (const auto& o : s.objects) objs.push_back(writeObject(o));
  j["objects"] = objs;
  j["generator"] = s.generator ? writeGenerator(*s.generator) : Json(nullptr);
  j["perception"] = s.perception ? writePerception(*s.perception) : Json(nullptr);
  j["static_map_file"] = s.static_map_file;
  std::string out;
  try {
    emit(j, 0, out);
  } catch (const Json::exception& e) {
    throw Error(std::string("cannot write the scene as JSON (a name or string that is not valid UTF-8?): ") + e.what());
  }
  out += "\n";
  return out;
}

Scene loadScene(const std::filesystem::path& path, const SceneValidationOptions& options) {
  return sceneFromJson(readFile(path), path.string(), options);
}

void saveScene(const std::filesystem::path& path, const Scene& scene) {
  writeFileAtomic(path, sceneToJson(scene));
}

}  // namespace octoclear::world_model
