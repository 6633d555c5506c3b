#include "report_run.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/png_writer.h"
#include "json_field.h"
#include "run_common.h"

namespace octoclear::apps {
namespace wm = octoclear::world_model;
using Json = nlohmann::ordered_json;

namespace {

std::string shapeText(const wm::Shape& s) {
  if (s.type == wm::ShapeType::Cylinder)
    return "cylinder r " + fixed(s.radius_m * 100, 1) + " cm, h " + fixed(s.height_m * 100, 1) + " cm";
  return "box " + fixed(s.size_x_m * 100, 1) + " x " + fixed(s.size_y_m * 100, 1) + " cm, h " +
         fixed(s.height_m * 100, 1) + " cm";
}

std::string xy(const Vec3& p) { return "(" + fixed(p.x(), 3) + ", " + fixed(p.y(), 3) + ")"; }

double phaseTotal(const RunRecord& r) {
  double t = 0;
  for (const auto& [name, ms] : r.phases) t += std::isnan(ms) ? 0 : ms;
  return t;
}

}  // namespace

std::string runReportMarkdown(const RunRecord& r) {
  std::ostringstream md;
  md << "# octoclear run\n\n";
  md << "**Outcome:** " << r.outcome << "\n\n";
  if (std::find(r.files.begin(), r.files.end(), "report.png") != r.files.end()) md << "![top view](report.png)\n\n";
  md << "## Input\n\n";
  md << "- " << r.input_kind << ": " << r.input << "\n";
  if (!r.cloud_summary.empty()) md << "- cloud: " << r.cloud_summary << "\n";
  if (r.ground_truth_objects >= 0)
    md << "- ground truth: " << r.ground_truth_objects << " objects\n";

  md << "\n## What was seen\n\n";
  md << "- perception: " << r.perception_status << "\n";
  const auto& t = r.scene.table;
  md << "- table: " << fixed(t.length_m, 2) << " x " << fixed(t.width_m, 2) << " m, top "
     << fixed(t.height_m, 2) << " m above the floor";
  if (!t.support_polygon_W.empty()) md << ", support polygon of " << t.support_polygon_W.size() << " vertices";
  md << "\n";
  md << "- robot base at (" << fixed(r.scene.robot.base.x, 2) << ", " << fixed(r.scene.robot.base.y, 2)
     << ") m, yaw " << fixed(r.scene.robot.base.yaw * 180 / M_PI, 0) << " deg\n";
  if (r.scene.perception)
    md << "- unknown space around the table: " << fixed(100 * r.scene.perception->unknown_fraction, 1)
       << " %\n";
  for (const auto& w : r.perception_warnings) md << "- warning: " << w << "\n";
  for (const auto& m : r.suspected_merges) md << "- suspected merge: " << m << "\n";
  for (const auto& w : r.walls) md << "- wall: " << w << "\n";
  md << "\n" << r.scene.objects.size() << " objects:\n\n";
  if (!r.scene.objects.empty()) {
    md << "| id | shape | centre x, y (m) | points | confidence |\n|---|---|---|---|---|\n";
    for (const auto& o : r.scene.objects) {
      md << "| " << o.id << (r.target_id && *r.target_id == o.id ? " (target)" : "") << " | "
         << shapeText(o.shape) << " | " << xy(o.X_WO.translation()) << " | "
         << (o.point_count > 0 ? std::to_string(o.point_count) : std::string("–")) << " | " << fixed(o.confidence, 2) << " |\n";
    }
  }

  md << "\n## What was planned\n\n";
  if (r.target_id) md << "- target: object " << *r.target_id << " (" << r.target_rule << ")\n";
  else md << "- target: none (" << r.target_rule << ")\n";
  md << "- method: " << r.method << "\n";
  if (r.planned) {
    const auto& p = r.plan;
    md << "- planner: " << p.status << (p.success ? "" : " (" + p.reason + ")") << "\n";
    md << "- validator: " << (p.validated ? "accepted" : (p.success ? "rejected: " + p.reason : "not run"))
       << "\n";
    md << "- " << p.plan_actions << " actions; " << p.obstacles_moved << " obstacles moved, "
       << p.moved_twice << " of them twice or more; " << p.replans << " replanning rounds; "
       << p.task_planner_calls << " task-planner and " << p.motion_planner_calls
       << " motion-planner calls\n";
    if (!p.listing.empty()) md << "\nThe plan (plan.txt):\n\n```\n" << p.listing << (p.listing.back() == '\n' ? "" : "\n") << "```\n";
  } else {
    md << "- not planned\n";
  }

  if (r.plan.static_map.used) {
    const auto& sm = r.plan.static_map;
    const auto& c = sm.counts;
    md << "\n## Static map (map.bt) and unknown space\n\n";
    md << "- unknown space: " << sm.unknown_space << "; " << sm.static_voxels
       << " occupied voxels not owned by an object kept as static obstacles (table voxels left to the table slab)\n";
    md << "- box over the table: x " << fixed(sm.box_W.min.x(), 2) << ".." << fixed(sm.box_W.max.x(), 2) << ", y "
       << fixed(sm.box_W.min.y(), 2) << ".." << fixed(sm.box_W.max.y(), 2) << ", z " << fixed(sm.box_W.min.z(), 2)
       << ".." << fixed(sm.box_W.max.z(), 2) << " m: " << c.box_voxels << " voxels, " << c.unknown << " unknown\n";
    if (sm.unknown_space == "obstacle") {
      md << "\n| unknown voxels | count | treated as |\n|---|---|---|\n";
      md << "| in an object's shadow | " << c.shadow << " | obstacle until the object is moved ("
         << c.near_shadow << " within 3 cm of their object: its unseen back, free) |\n";
      md << "| behind table or unassigned voxels | " << c.occluded_static << " | obstacle |\n";
      md << "| between observed rays (seen free) | " << c.seen_free << " | free |\n";
      md << "| nothing in front, in the camera's view (no return) | " << c.unobstructed << " | "
         << (c.obstacles >= c.shadow - c.near_shadow + c.occluded_static + c.unobstructed + c.out_of_view && c.unobstructed + c.out_of_view > 0 ? "obstacle" : "assumed free") << " |\n";
      md << "| outside the camera's view | " << c.out_of_view << " | "
         << (c.obstacles >= c.shadow - c.near_shadow + c.occluded_static + c.unobstructed + c.out_of_view && c.unobstructed + c.out_of_view > 0 ? "obstacle" : "assumed free") << " |\n";
      md << "| **obstacles before anything is moved** | " << c.obstacles << " | |\n";
      md << "| **assumed free** | " << c.assumed_free << " | |\n";
    }
    if (!sm.assumptions.empty()) {
      md << "\nAssumptions" << (r.plan.success ? " of the plan" : "") << ":\n\n";
      for (const auto& a : sm.assumptions) md << "- " << a << "\n";
    }
    if (!sm.blocking.empty()) md << "\nWhat blocks: " << sm.blocking << "\n";
    md << "\nStatic map built in " << readableDuration(sm.build_ms) << ".\n";
  }

  md << "\n## Time per phase\n\n| phase | wall time |\n|---|---|\n";
  for (const auto& [name, ms] : r.phases)
    md << "| " << name << " | " << (std::isnan(ms) ? "–" : readableDuration(ms)) << " |\n";
  md << "| **total** | " << readableDuration(phaseTotal(r)) << " |\n";

  md << "\n## Files\n\n";
  for (const auto& f : r.files) md << "- `" << f << "`\n";
  md << "\noctoclear " << versionString() << "\n";
  return md.str();
}

std::string runReportJson(const RunRecord& r) {
  Json j;
  j["format"] = "octoclear.run/1";
  j["version"] = versionString();
  j["input"] = {{"kind", r.input_kind}, {"source", r.input}};
  j["perception_status"] = r.perception_status;
  j["objects_found"] = r.scene.objects.size();
  Json ids = Json::array();
  for (const auto& o : r.scene.objects) ids.push_back(o.id);
  j["object_ids"] = ids;
  if (r.ground_truth_objects >= 0) j["ground_truth_objects"] = r.ground_truth_objects;
  j["target_id"] = r.target_id ? Json(*r.target_id) : Json(nullptr);
  const wm::MovableObject* target = r.target_id ? r.scene.findObject(*r.target_id) : nullptr;
  j["target_xy_m"] = target ? Json::array({target->X_WO.translation().x(), target->X_WO.translation().y()})
                            : Json(nullptr);
  j["target_rule"] = r.target_rule;
  Json walls = Json::array();
  for (const auto& e : r.scene.table.walls) walls.push_back(wm::tableEdgeName(e));
  j["walls"] = walls;
  j["walls_source"] = r.walls;
  j["method"] = r.method;
  Json p;
  p["ran"] = r.planned;
  OCTOCLEAR_JSON_PUT_MEMBERS(p, r.plan, status, success, validated, reason, plan_actions, obstacles_moved,
                             moved_twice, obstacle_moves, replans, task_planner_calls,
                             motion_planner_calls);
  j["plan"] = p;
  if (r.plan.static_map.used) {
    const auto& sm = r.plan.static_map;
    const auto& c = sm.counts;
    Json m;
    m["unknown_space"] = sm.unknown_space;
    m["static_voxels"] = sm.static_voxels;
    m["box_voxels"] = c.box_voxels;
    m["unknown_voxels"] = c.unknown;
    m["shadow_voxels"] = c.shadow;
    m["near_shadow_voxels"] = c.near_shadow;
    m["occluded_static_voxels"] = c.occluded_static;
    m["seen_free_voxels"] = c.seen_free;
    m["unobstructed_voxels"] = c.unobstructed;
    m["out_of_view_voxels"] = c.out_of_view;
    m["obstacle_voxels"] = c.obstacles;
    m["assumed_free_voxels"] = c.assumed_free;
    m["assumptions"] = sm.assumptions;
    m["blocking"] = sm.blocking;
    Json bv = Json::array();
    for (const auto& v : sm.blocking_voxels_W) bv.push_back(Json::array({v.x(), v.y(), v.z()}));
    m["blocking_voxels_W"] = bv;
    j["static_map"] = m;
  }
  Json times = Json::object();
  for (const auto& [name, ms] : r.phases) times[name] = std::isnan(ms) ? Json(nullptr) : Json(ms);
  j["times_ms"] = times;
  j["exit_code"] = r.exit_code;
  j["outcome"] = r.outcome;
  return j.dump(2) + "\n";
}

std::string runReportTerminal(const RunRecord& r, const std::filesystem::path& out) {
  std::ostringstream s;
  s << "octoclear run: " << r.input_kind << " " << r.input << "\n";
  if (!r.cloud_summary.empty()) s << "  cloud:      " << r.cloud_summary << "\n";
  auto phase = [&](const std::string& name) -> std::string {
    for (const auto& [n, ms] : r.phases)
      if (n == name) return " (" + readableDuration(ms) + ")";
    return "";
  };
  s << "  perception: " << r.perception_status;
  if (r.perception_status != "not_run")
    s << ", table " << fixed(r.scene.table.length_m, 2) << " x " << fixed(r.scene.table.width_m, 2)
      << " m, " << r.scene.objects.size() << " objects" << phase("perceive");
  else
    s << " (ground truth: " << r.scene.objects.size() << " objects)";
  s << "\n";
  if (r.target_id) {
    const auto* o = r.scene.findObject(*r.target_id);
    s << "  target:     object " << *r.target_id << " (" << r.target_rule << ")";
    if (o) s << " at " << xy(o->X_WO.translation()) << " m";
    s << "\n";
  }
  if (r.planned) {
    const auto& p = r.plan;
    s << "  plan:       " << r.method << ": " << p.status;
    if (p.success) s << (p.validated ? ", validated" : ", REJECTED by the validator");
    s << "; " << p.plan_actions << " actions, " << p.obstacles_moved << " obstacles moved ("
      << p.moved_twice << " twice), " << p.replans << " replans" << phase("plan") << "\n";
  }
  s << "  outcome:    " << r.outcome << "\n";
  s << "  wrote " << out.string() << "/: ";
  for (std::size_t i = 0; i < r.files.size(); ++i) s << (i ? " " : "") << r.files[i];
  s << "\n";
  return s.str();
}

namespace {

/// World xy (m) to image pixels: a fixed scale, y up.
struct View {
  double scale_px_per_m = 700;
  double x0_m = 0, y1_m = 0;  // world coordinates of the image's top-left
  int off_x = 0, off_y = 0;
  cv::Point operator()(double x, double y) const {
    return {off_x + static_cast<int>(std::lround((x - x0_m) * scale_px_per_m)),
            off_y + static_cast<int>(std::lround((y1_m - y) * scale_px_per_m))};
  }
  cv::Point operator()(const Vec2& p) const { return (*this)(p.x(), p.y()); }
  int len(double m) const { return std::max(1, static_cast<int>(std::lround(m * scale_px_per_m))); }
};

void label(cv::Mat& img, const std::string& s, cv::Point p, double scale, cv::Scalar color,
           int thickness = 1, bool halo = true) {
  if (halo)
    cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, {255, 255, 255}, thickness + 2, cv::LINE_AA);
  cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

std::vector<cv::Point> footprint(const wm::MovableObject& o, const View& v, const Vec2& at) {
  std::vector<cv::Point> pts;
  const double yaw = yawOf(o.X_WO);
  if (o.shape.type == wm::ShapeType::Cylinder) {
    for (int k = 0; k < 36; ++k) {
      const double a = 2 * M_PI * k / 36;
      pts.push_back(v(at.x() + o.shape.radius_m * std::cos(a), at.y() + o.shape.radius_m * std::sin(a)));
    }
  } else {
    const double hx = o.shape.size_x_m / 2, hy = o.shape.size_y_m / 2;
    for (auto [sx, sy] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
      const double lx = sx * hx, ly = sy * hy;
      pts.push_back(v(at.x() + lx * std::cos(yaw) - ly * std::sin(yaw),
                      at.y() + lx * std::sin(yaw) + ly * std::cos(yaw)));
    }
  }
  return pts;
}

cv::Scalar stepColor(int step) {
  static const cv::Scalar palette[] = {{180, 80, 20},  {20, 130, 220}, {150, 40, 150},
                                       {40, 150, 40},  {20, 60, 200},  {130, 130, 20},
                                       {200, 40, 110}, {60, 60, 60}};
  return palette[static_cast<std::size_t>(std::max(step, 0)) % 8];
}

void dashedLine(cv::Mat& img, cv::Point a, cv::Point b, cv::Scalar c, int thickness) {
  const double L = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(L / 8));
  for (int i = 0; i < n; i += 2) {
    const double t0 = double(i) / n, t1 = std::min(1.0, double(i + 1) / n);
    cv::line(img, {int(a.x + (b.x - a.x) * t0), int(a.y + (b.y - a.y) * t0)},
             {int(a.x + (b.x - a.x) * t1), int(a.y + (b.y - a.y) * t1)}, c, thickness, cv::LINE_AA);
  }
}

void arrow(cv::Mat& img, cv::Point a, cv::Point b, cv::Scalar c) {
  cv::arrowedLine(img, a, b, c, 2, cv::LINE_AA, 0, std::min(0.3, 12.0 / std::max(1.0, std::hypot(b.x - a.x, b.y - a.y))));
}

/// The world box the picture shows, in W: the table, its walls' band, the objects, the robot
/// base, the put-downs, the arm paths and the base moves, with a margin.
struct MapBounds {
  double xmin, xmax, ymin, ymax;
};

MapBounds mapBounds(const RunRecord& r) {
  const wm::Scene& sc = r.scene;
  double xmin = -sc.table.length_m / 2, xmax = sc.table.length_m / 2;
  double ymin = -sc.table.width_m / 2, ymax = sc.table.width_m / 2;
  auto grow = [&](double x, double y, double m) {
    xmin = std::min(xmin, x - m);
    xmax = std::max(xmax, x + m);
    ymin = std::min(ymin, y - m);
    ymax = std::max(ymax, y + m);
  };
  for (const auto& p : sc.table.support_polygon_W) grow(p.x(), p.y(), 0);
  for (const auto& w : wm::wallBoxes(sc.table)) {  // the wall's band beside the table
    const double hx = sc.table.length_m / 2, hy = sc.table.width_m / 2;
    grow(std::clamp(w.center_W.x() - 0.5 * w.size_m.x(), -hx - 0.1, hx + 0.1),
         std::clamp(w.center_W.y() - 0.5 * w.size_m.y(), -hy - 0.1, hy + 0.1), 0);
    grow(std::clamp(w.center_W.x() + 0.5 * w.size_m.x(), -hx - 0.1, hx + 0.1),
         std::clamp(w.center_W.y() + 0.5 * w.size_m.y(), -hy - 0.1, hy + 0.1), 0);
  }
  grow(sc.robot.base.x, sc.robot.base.y, 0.35);
  for (const auto& o : sc.objects) grow(o.X_WO.translation().x(), o.X_WO.translation().y(), 0.1);
  for (const auto& pd : r.plan.picture.put_downs) grow(pd.to_W.x(), pd.to_W.y(), 0.1);
  for (const auto& path : r.plan.picture.arm_paths)
    for (const auto& q : path.xy_W) grow(q.x(), q.y(), 0.03);
  for (const auto& m : r.plan.picture.base_moves) {
    grow(m.path.back().x, m.path.back().y, 0.35);
    // The drive itself too, so that a route round the table stays on the map.
    for (const auto& b : m.path) grow(b.x, b.y, 0.05);
  }
  xmin -= 0.05;
  xmax += 0.05;
  ymin -= 0.05;
  ymax += 0.05;
  return {xmin, xmax, ymin, ymax};
}

/// The table top (and its support polygon) and the walls it stands against, clipped to the map.
void drawTable(cv::Mat& img, const View& v, const wm::Scene& sc, const MapBounds& b) {
  std::vector<cv::Point> table;
  if (!sc.table.support_polygon_W.empty()) {
    for (const auto& p : sc.table.support_polygon_W) table.push_back(v(p));
  } else {
    const double hx = sc.table.length_m / 2, hy = sc.table.width_m / 2;
    table = {v(-hx, -hy), v(hx, -hy), v(hx, hy), v(-hx, hy)};
  }
  {
    const double hx = sc.table.length_m / 2, hy = sc.table.width_m / 2;
    std::vector<cv::Point> rect{v(-hx, -hy), v(hx, -hy), v(hx, hy), v(-hx, hy)};
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{rect}, cv::Scalar(205, 225, 240), cv::LINE_AA);
    cv::polylines(img, rect, true, cv::Scalar(90, 120, 150), 2, cv::LINE_AA);
  }
  if (!sc.table.support_polygon_W.empty())
    cv::polylines(img, table, true, cv::Scalar(60, 90, 120), 1, cv::LINE_AA);
  for (const auto& w : wm::wallBoxes(sc.table)) {  // the walls the table stands against
    // Clipped to the map (a wall runs on well past the table).
    const double x0 = std::max(b.xmin, w.center_W.x() - 0.5 * w.size_m.x());
    const double x1 = std::min(b.xmax, w.center_W.x() + 0.5 * w.size_m.x());
    const double y0 = std::max(b.ymin, w.center_W.y() - 0.5 * w.size_m.y());
    const double y1 = std::min(b.ymax, w.center_W.y() + 0.5 * w.size_m.y());
    std::vector<cv::Point> rect{v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)};
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{rect}, cv::Scalar(90, 90, 90), cv::LINE_AA);
  }
}

/// From above, translucent: the static map near the table (unknown obstacle columns light
/// grey, static occupied columns dark grey, the unknown voxels a plan with unknown space free
/// would sweep red), the NGR (red cells) and the clearance candidates.
void drawMapOverlays(cv::Mat& img, const View& v, const RunRecord& r) {
  const auto& smap = r.plan.static_map;
  if (smap.used) {
    cv::Mat overlay = img.clone();
    const int half = std::max(1, v.len(smap.cell_m) / 2);
    auto cells = [&](const std::vector<Vec2>& cs, cv::Scalar colour) {
      for (const auto& c : cs) {
        const cv::Point p = v(c);
        cv::rectangle(overlay, {p.x - half, p.y - half}, {p.x + half, p.y + half}, colour, cv::FILLED);
      }
    };
    cells(smap.unknown_cells_W, cv::Scalar(175, 175, 175));
    cells(smap.static_cells_W, cv::Scalar(70, 70, 70));
    cells(smap.blocking_cells_W, cv::Scalar(30, 30, 220));
    cv::addWeighted(overlay, 0.45, img, 0.55, 0, img);
  }

  // NGR (translucent red cells).
  const auto& pic = r.plan.picture;
  if (!pic.ngr_cells_W.empty()) {
    cv::Mat overlay = img.clone();
    const int half = std::max(1, v.len(pic.ngr_cell_m) / 2);
    for (const auto& c : pic.ngr_cells_W) {
      const cv::Point p = v(c);
      cv::rectangle(overlay, {p.x - half, p.y - half}, {p.x + half, p.y + half}, cv::Scalar(90, 90, 235), cv::FILLED);
    }
    cv::addWeighted(overlay, 0.35, img, 0.65, 0, img);
  }
  // Clearance candidates.
  for (const auto& c : pic.clearance_candidates_W) {
    const cv::Point p = v(c);
    cv::drawMarker(img, p, cv::Scalar(110, 110, 110), cv::MARKER_TILTED_CROSS, 9, 1, cv::LINE_AA);
  }
}

/// The robot base (a 0.65 m square, PR2-like) with its heading: where it starts (solid) and
/// where each base move takes it (dashed, with the step and the path driven).
void drawBases(cv::Mat& img, const View& v, const wm::Scene& sc, const PlanPicture& pic) {
  auto drawBase = [&](const Pose2D& b, cv::Scalar color, bool dashed, const std::string& text) {
    const double yaw = b.yaw, h = 0.325;
    std::vector<cv::Point> base;
    for (auto [sx, sy] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}})
      base.push_back(v(b.x + sx * h * std::cos(yaw) - sy * h * std::sin(yaw),
                       b.y + sx * h * std::sin(yaw) + sy * h * std::cos(yaw)));
    if (dashed)
      for (std::size_t i = 0; i < base.size(); ++i) dashedLine(img, base[i], base[(i + 1) % base.size()], color, 2);
    else
      cv::polylines(img, base, true, color, 2, cv::LINE_AA);
    const cv::Point c = v(b.x, b.y);
    arrow(img, c, v(b.x + 0.25 * std::cos(yaw), b.y + 0.25 * std::sin(yaw)), color);
    label(img, text, {c.x - 22, c.y + 18}, 0.5, color);
  };
  drawBase(sc.robot.base, cv::Scalar(80, 80, 80), false, "robot");
  // Each distinct base pose is drawn once, labelled with every step that drives there.
  std::vector<std::pair<Pose2D, std::string>> stops;
  for (const auto& m : pic.base_moves) {
    std::vector<cv::Point> pts;
    for (const auto& b : m.path) pts.push_back(v(b.x, b.y));
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) dashedLine(img, pts[i], pts[i + 1], stepColor(m.step), 1);
    const Pose2D& to = m.path.back();
    bool merged = false;
    for (auto& [pose, steps] : stops)
      if (std::hypot(pose.x - to.x, pose.y - to.y) < 0.05 && std::abs(wrapAngle(pose.yaw - to.yaw)) < 0.1) {
        steps += "," + std::to_string(m.step);
        merged = true;
        break;
      }
    if (!merged) stops.push_back({to, std::to_string(m.step)});
  }
  for (std::size_t i = 0; i < stops.size(); ++i) {
    drawBase(stops[i].first, stepColor(static_cast<int>(i) + 3), true, "");
    const cv::Point c = v(stops[i].first.x, stops[i].first.y);
    label(img, "base " + stops[i].second, {c.x + 30, c.y - 10 + 18 * static_cast<int>(i)}, 0.45,
          stepColor(static_cast<int>(i) + 3));
  }
}

/// The gripper's paths, each numbered where it reaches farthest from the robot.
void drawArmPaths(cv::Mat& img, const View& v, const wm::Scene& sc, const PlanPicture& pic) {
  for (const auto& path : pic.arm_paths) {
    if (path.xy_W.size() < 2) continue;
    std::vector<cv::Point> pts;
    for (const auto& q : path.xy_W) pts.push_back(v(q));
    cv::polylines(img, pts, false, stepColor(path.step), 2, cv::LINE_AA);
    // The number goes where the path reaches farthest from the robot (the grasp or the
    // put-down spot), not at its ends, which all meet at the arm's ready point.
    std::size_t far = 0;
    double far_d = -1;
    for (std::size_t k = 0; k < path.xy_W.size(); ++k) {
      const double d = std::hypot(path.xy_W[k].x() - sc.robot.base.x, path.xy_W[k].y() - sc.robot.base.y);
      if (d > far_d) {
        far_d = d;
        far = k;
      }
    }
    label(img, std::to_string(path.step), pts[far] + cv::Point(-18, -10), 0.5, stepColor(path.step), 1);
  }
}

/// The objects (the target outlined green, moved ones thicker) and where each moved obstacle went.
void drawObjects(cv::Mat& img, const View& v, const RunRecord& r) {
  const wm::Scene& sc = r.scene;
  const auto& pic = r.plan.picture;
  std::set<int> moved;
  for (const auto& pd : pic.put_downs) moved.insert(pd.object_id);
  for (const auto& o : sc.objects) {
    const Vec2 at(o.X_WO.translation().x(), o.X_WO.translation().y());
    const auto pts = footprint(o, v, at);
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(o.color.b, o.color.g, o.color.r), cv::LINE_AA);
    const bool target = r.target_id && *r.target_id == o.id;
    cv::polylines(img, pts, true, target ? cv::Scalar(0, 170, 0) : cv::Scalar(40, 40, 40),
                  target ? 4 : (moved.count(o.id) ? 2 : 1), cv::LINE_AA);
    const cv::Point c = v(at);
    label(img, std::to_string(o.id), {c.x - 7, c.y + 5}, 0.42, cv::Scalar(0, 0, 0));
    if (target) label(img, "TARGET", {c.x - 30, c.y - v.len(o.shape.footprintRadius()) - 6}, 0.5, cv::Scalar(0, 140, 0), 2);
  }
  // Put-downs: where each moved obstacle went, with the step.
  for (const auto& pd : pic.put_downs) {
    const wm::MovableObject* o = sc.findObject(pd.object_id);
    const cv::Scalar c = stepColor(pd.step);
    if (o) {
      const auto pts = footprint(*o, v, pd.to_W);
      for (std::size_t i = 0; i < pts.size(); ++i) dashedLine(img, pts[i], pts[(i + 1) % pts.size()], c, 2);
    }
    arrow(img, v(pd.from_W), v(pd.to_W), c);
    const cv::Point p = v(pd.to_W);
    label(img, std::to_string(pd.step) + ": " + std::to_string(pd.object_id), {p.x + 8, p.y + 16}, 0.45, c, 1);
  }
}

/// The title and the outcome above the map; the map's overflow cut at the legend and the title.
void drawTitle(cv::Mat& img, const View& v, const RunRecord& r, int W, int H, int legend_w) {
  const wm::Scene& sc = r.scene;
  // What overflows the map (long base routes) stops at its border.
  cv::rectangle(img, {W - legend_w, 0}, {W, H}, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, {0, 0}, {W, v.off_y - 2}, cv::Scalar(255, 255, 255), cv::FILLED);
  // Title.
  std::string title = "octoclear run: " + (r.method.empty() ? std::string("-") : r.method) + ", " +
                      std::to_string(sc.objects.size()) + " objects";
  if (r.target_id) title += ", target " + std::to_string(*r.target_id);
  label(img, title, {20, 26}, 0.65, cv::Scalar(20, 20, 20), 1, false);
  {
    // As much of the outcome as fits the width (about 8.5 px per character at this size).
    const std::size_t fit = static_cast<std::size_t>(std::max(20, (W - 40) / 9));
    std::string line = r.outcome.size() > fit ? r.outcome.substr(0, fit - 3) + "..." : r.outcome;
    label(img, line, {20, 48}, 0.48, r.plan.validated ? cv::Scalar(0, 120, 0) : cv::Scalar(0, 0, 170), 1, false);
  }
}

/// The legend at the right, below it the scale and, without a plan, what the picture shows.
void drawLegend(cv::Mat& img, const View& v, const RunRecord& r, int W, int legend_w) {
  const wm::Scene& sc = r.scene;
  const auto& smap = r.plan.static_map;
  const auto& pic = r.plan.picture;
  // Legend.
  const int lx = W - legend_w + 10;
  int ly = 90;
  auto row = [&](const std::string& s) {
    label(img, s, {lx + 40, ly + 5}, 0.45, cv::Scalar(30, 30, 30), 1, false);
    ly += 28;
  };
  label(img, "legend (top view, x right, y up)", {lx, 70}, 0.48, cv::Scalar(20, 20, 20), 1, false);
  cv::rectangle(img, {lx, ly - 8}, {lx + 30, ly + 8}, cv::Scalar(205, 225, 240), cv::FILLED);
  row("table top");
  if (!sc.table.walls.empty()) {
    cv::rectangle(img, {lx, ly - 8}, {lx + 30, ly + 8}, cv::Scalar(90, 90, 90), cv::FILLED);
    row("wall the table stands against");
  }
  cv::circle(img, {lx + 15, ly}, 9, cv::Scalar(0, 170, 0), 3, cv::LINE_AA);
  row("target object");
  cv::circle(img, {lx + 15, ly}, 9, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  row("object (id), colour as seen");
  {
    cv::Mat overlay = img.clone();
    cv::rectangle(overlay, {lx, ly - 8}, {lx + 30, ly + 8}, cv::Scalar(90, 90, 235), cv::FILLED);
    cv::addWeighted(overlay, 0.35, img, 0.65, 0, img);
  }
  row("negative goal region (NGR)");
  if (smap.used) {
    cv::Mat overlay = img.clone();
    cv::rectangle(overlay, {lx, ly - 8}, {lx + 14, ly + 8}, cv::Scalar(175, 175, 175), cv::FILLED);
    cv::rectangle(overlay, {lx + 16, ly - 8}, {lx + 30, ly + 8}, cv::Scalar(70, 70, 70), cv::FILLED);
    cv::addWeighted(overlay, 0.45, img, 0.55, 0, img);
    row("static map: unknown obstacle / occupied");
    if (!smap.blocking_cells_W.empty()) {
      cv::Mat o2 = img.clone();
      cv::rectangle(o2, {lx, ly - 8}, {lx + 30, ly + 8}, cv::Scalar(30, 30, 220), cv::FILLED);
      cv::addWeighted(o2, 0.45, img, 0.55, 0, img);
      row("unknown voxels that block (see report.md)");
    }
  }
  cv::drawMarker(img, {lx + 15, ly}, cv::Scalar(110, 110, 110), cv::MARKER_TILTED_CROSS, 9, 1);
  row("clearance location candidate");
  arrow(img, {lx, ly}, {lx + 30, ly}, stepColor(1));
  row("put-down \"step: object\"");
  cv::line(img, {lx, ly}, {lx + 30, ly}, stepColor(2), 2, cv::LINE_AA);
  row("gripper path, numbered by step");
  dashedLine(img, {lx, ly}, {lx + 30, ly}, stepColor(3), 2);
  row("base move: path and \"base step\"");
  label(img, std::to_string(static_cast<int>(std::lround(0.1 * v.scale_px_per_m))) + " px = 10 cm", {lx, ly + 10}, 0.45, cv::Scalar(60, 60, 60), 1, false);
  cv::line(img, {lx, ly + 24}, {lx + v.len(0.1), ly + 24}, cv::Scalar(60, 60, 60), 2);
  ly += 50;
  if (!r.planned || !r.plan.success) {
    const bool steps = r.planned && (!pic.arm_paths.empty() || !pic.put_downs.empty() || !pic.base_moves.empty());
    label(img, steps ? "no plan: drawn are the steps verified before" : "no plan: the picture shows the scene only",
          {lx, ly}, 0.45, cv::Scalar(0, 0, 170), 1, false);
    if (steps) label(img, "it failed (see report.md)", {lx, ly + 20}, 0.45, cv::Scalar(0, 0, 170), 1, false);
  }
}

}  // namespace

void writeRunReportImage(const std::filesystem::path& path, const RunRecord& r) {
  const MapBounds b = mapBounds(r);
  const double xmin = b.xmin, xmax = b.xmax, ymin = b.ymin, ymax = b.ymax;
  const int map_w = 1000;
  View v;
  v.scale_px_per_m = map_w / (xmax - xmin);
  v.scale_px_per_m = std::min(v.scale_px_per_m, 900.0 / (ymax - ymin));
  v.x0_m = xmin;
  v.y1_m = ymax;
  v.off_x = 20;
  v.off_y = 60;
  const int map_h = static_cast<int>(std::lround((ymax - ymin) * v.scale_px_per_m));
  const int legend_w = 420;
  const int W = v.off_x + static_cast<int>(std::lround((xmax - xmin) * v.scale_px_per_m)) + 20 + legend_w;
  const int H = std::max(v.off_y + map_h + 20, 560);
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));

  drawTable(img, v, r.scene, b);
  drawMapOverlays(img, v, r);
  drawBases(img, v, r.scene, r.plan.picture);
  drawArmPaths(img, v, r.scene, r.plan.picture);
  drawObjects(img, v, r);
  drawTitle(img, v, r, W, H, legend_w);
  drawLegend(img, v, r, W, legend_w);
  writeFileAtomic(path, encodePng(img.ptr(), img.cols, img.rows, img.step[0], PixelFormat::Bgr8));
}

}  // namespace octoclear::apps
