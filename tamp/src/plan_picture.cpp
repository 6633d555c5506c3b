// The top-view picture of a plan (plan.png), drawn with OpenCV's imgproc and written with libpng.
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "octoclear/tamp/plan_io.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/png_writer.h"

namespace octoclear::tamp {

namespace {

/// The world-to-pixel map of the picture: the view's corner (vlo, vhi) in W and its scale.
struct View {
  Vec2 vlo, vhi;
  int ppm = 1;
  cv::Point px(const Vec2& w) const {
    return cv::Point(static_cast<int>(std::lround((w.x() - vlo.x()) * ppm)),
                     static_cast<int>(std::lround((vhi.y() - w.y()) * ppm)));
  }
};

/// The view in W: the table's support (lo, hi) with a margin, the walls beside it, the robot's
/// base poses and the arm paths within 1.5 m of the table.
void viewBounds(const PlanResult& p, const std::vector<world_model::WallBox>& walls, const Vec2& lo, const Vec2& hi,
                Vec2& vlo, Vec2& vhi) {
  vlo = lo - Vec2(0.15, 0.15);
  vhi = hi + Vec2(0.15, 0.15);
  for (const auto& w : walls) {  // the wall's band beside the table (the view clips the rest)
    const Vec2 c = w.center_W.head<2>(), h = 0.5 * w.size_m.head<2>();
    vlo = vlo.cwiseMin((c - h).cwiseMax(lo - Vec2(0.15, 0.15)) - Vec2(0.02, 0.02));
    vhi = vhi.cwiseMax((c + h).cwiseMin(hi + Vec2(0.15, 0.15)) + Vec2(0.02, 0.02));
  }
  auto includeBase = [&](const Pose2D& b) {
    vlo = vlo.cwiseMin(Vec2(b.x - 0.4, b.y - 0.4));
    vhi = vhi.cwiseMax(Vec2(b.x + 0.4, b.y + 0.4));
  };
  includeBase(p.initial.base);
  for (const auto& a : p.actions) {
    if (a.kind == ActionKind::MoveBase) includeBase(a.base_to);
    for (const auto& v : a.tcp_path_W) {  // arm paths, within 1.5 m of the table
      const Vec2 q = v.head<2>().cwiseMax(lo - Vec2(1.5, 1.5)).cwiseMin(hi + Vec2(1.5, 1.5));
      vlo = vlo.cwiseMin(q - Vec2(0.05, 0.05));
      vhi = vhi.cwiseMax(q + Vec2(0.05, 0.05));
    }
  }
}

/// The NGR's cells shaded blue, blended over the rectangle they cover only (elsewhere the
/// blend of the picture with itself leaves every pixel as it is). False when `late` says so.
template <class Late>
bool shadeRegion(cv::Mat& img, const View& view, const SweptRegion& ngr, const Late& late) {
  int cx0, cy0, cx1, cy1;
  ngr.storedCells(cx0, cy0, cx1, cy1);
  const double res = ngr.resolutionM();
  if (!(cx0 < cx1 && cy0 < cy1)) return true;
  const cv::Point a = view.px(ngr.cellCentre(cx0, cy1 - 1) + Vec2(-0.5 * res, 0.5 * res));
  const cv::Point b = view.px(ngr.cellCentre(cx1 - 1, cy0) + Vec2(0.5 * res, -0.5 * res));
  const cv::Rect roi = cv::Rect(cv::Point(std::min(a.x, b.x) - 2, std::min(a.y, b.y) - 2),
                                cv::Point(std::max(a.x, b.x) + 3, std::max(a.y, b.y) + 3)) &
                       cv::Rect(0, 0, img.cols, img.rows);
  if (roi.area() <= 0) return true;
  cv::Mat under = img(roi);
  cv::Mat overlay = under.clone();
  const cv::Point o = roi.tl();
  for (int iy = cy0; iy < cy1; ++iy) {
    if (late()) return false;
    for (int ix = cx0; ix < cx1; ++ix)
      if (std::isfinite(ngr.lowestZ(ix, iy))) {
        const Vec2 c = ngr.cellCentre(ix, iy);
        cv::rectangle(overlay, view.px(c + Vec2(-0.5 * res, 0.5 * res)) - o, view.px(c + Vec2(0.5 * res, -0.5 * res)) - o,
                      cv::Scalar(230, 160, 110), cv::FILLED);
      }
  }
  cv::addWeighted(overlay, 0.45, under, 0.55, 0.0, under);
  return true;
}

/// An object's footprint at X, filled or outlined.
void drawObject(cv::Mat& img, const View& view, const world_model::MovableObject& o, const Pose& X, cv::Scalar fill,
                bool outline_only) {
  const Footprint f = footprintOf(o.shape, X);
  const int thick = outline_only ? 2 : cv::FILLED;
  if (f.type == world_model::ShapeType::Cylinder) {
    cv::circle(img, view.px(f.centre_W), static_cast<int>(std::lround(f.radius_m * view.ppm)), fill, thick, cv::LINE_AA);
  } else {
    const double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
    std::vector<cv::Point> pts;
    for (auto [sx, sy] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}})
      pts.push_back(
          view.px(f.centre_W + Vec2(c * sx * f.half_x_m - s * sy * f.half_y_m, s * sx * f.half_x_m + c * sy * f.half_y_m)));
    if (outline_only) cv::polylines(img, pts, true, fill, 2, cv::LINE_AA);
    else cv::fillConvexPoly(img, pts, fill, cv::LINE_AA);
  }
}

/// The TCP paths, numbered by step (picks red at their end, put-downs green at the spot).
void drawPaths(cv::Mat& img, const View& view, const PlanResult& p) {
  int step = 0;
  for (const auto& a : p.actions) {
    ++step;
    if (a.tcp_path_W.size() < 2) continue;
    const cv::Scalar col = a.kind == ActionKind::PickUp ? cv::Scalar(160, 40, 40) : cv::Scalar(40, 120, 40);
    std::vector<cv::Point> pts;
    for (const auto& v : a.tcp_path_W) pts.push_back(view.px(v.head<2>()));
    cv::polylines(img, pts, false, col, 1, cv::LINE_AA);
    const cv::Point label = a.kind == ActionKind::PickUp ? pts.back() : view.px(a.X_WO_put.translation().head<2>());
    cv::putText(img, std::to_string(step), label + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.45, col, 1, cv::LINE_AA);
  }
}

/// The robot's base poses: the initial one grey, the goals of its base moves blue.
void drawBases(cv::Mat& img, const View& view, const PlanResult& p) {
  auto drawBase = [&](const Pose2D& b, cv::Scalar col) {
    cv::circle(img, view.px(Vec2(b.x, b.y)), static_cast<int>(0.3 * view.ppm), col, 1, cv::LINE_AA);
    cv::arrowedLine(img, view.px(Vec2(b.x, b.y)),
                    view.px(Vec2(b.x + 0.25 * std::cos(b.yaw), b.y + 0.25 * std::sin(b.yaw))), col, 1, cv::LINE_AA);
  };
  drawBase(p.initial.base, cv::Scalar(80, 80, 80));
  for (const auto& a : p.actions)
    if (a.kind == ActionKind::MoveBase && !a.base_trajectory.empty()) drawBase(a.base_to, cv::Scalar(0, 110, 200));
}

}  // namespace

bool writePlanPicture(const std::filesystem::path& png, const world_model::Scene& scene, const PlanResult& p,
                      const PictureConfig& config) {
  auto late = [&config] { return config.deadline && std::chrono::steady_clock::now() > *config.deadline; };
  if (late()) return false;
  View view;
  view.ppm = config.pixels_per_m;
  Vec2 lo, hi;
  supportBounds(scene.table, lo, hi);
  const std::vector<world_model::WallBox> walls = world_model::wallBoxes(scene.table);
  viewBounds(p, walls, lo, hi, view.vlo, view.vhi);
  const Vec2 &vlo = view.vlo, &vhi = view.vhi;
  // A picture at most about 8000 pixels on a side, however far the base stands from the table.
  const double extent_m = std::max(vhi.x() - vlo.x(), vhi.y() - vlo.y());
  while (view.ppm > 1 && extent_m * view.ppm > 8000.0) view.ppm /= 2;
  if (!(extent_m * view.ppm <= 8000.0))
    throw Error(png.string() + ": the view is " + std::to_string(extent_m) + " m wide; too large to draw");
  const int W = static_cast<int>(std::ceil((vhi.x() - vlo.x()) * view.ppm));
  const int H = static_cast<int>(std::ceil((vhi.y() - vlo.y()) * view.ppm)) + 40;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  // Table.
  cv::rectangle(img, view.px(Vec2(lo.x(), hi.y())), view.px(Vec2(hi.x(), lo.y())), cv::Scalar(200, 225, 235), cv::FILLED);
  cv::rectangle(img, view.px(Vec2(lo.x(), hi.y())), view.px(Vec2(hi.x(), lo.y())), cv::Scalar(120, 140, 150), 2);
  // Walls, dark grey.
  for (const auto& w : walls) {
    const Vec2 c = w.center_W.head<2>(), h = 0.5 * w.size_m.head<2>();
    cv::rectangle(img, view.px(Vec2(c.x() - h.x(), c.y() + h.y())), view.px(Vec2(c.x() + h.x(), c.y() - h.y())),
                  cv::Scalar(90, 90, 90), cv::FILLED);
  }
  // NGR of the last clearance put-down (or the target's path), shaded blue.
  const SweptRegion* ngr = nullptr;
  for (const auto& r : p.put_downs)
    if (!r.ngr.empty()) ngr = &r.ngr;
  if (!ngr && !p.target_path.empty()) ngr = &p.target_path;
  if (ngr && !shadeRegion(img, view, *ngr, late)) return false;
  // Candidates of the last put-down.
  if (!p.put_downs.empty())
    for (const auto& c : p.put_downs.back().candidates_W) cv::circle(img, view.px(c), 3, cv::Scalar(60, 160, 60), cv::FILLED);
  // Objects: the target red, the moved ones orange, the others grey.
  std::set<int> moved;
  for (const auto& a : p.actions)
    if (a.kind != ActionKind::MoveBase && a.kind != ActionKind::PickUp) moved.insert(a.object_id);
  for (const auto& o : scene.objects) {
    if (late()) return false;
    const bool is_target = o.id == p.target_id;
    const cv::Scalar col = is_target ? cv::Scalar(40, 40, 220) : moved.count(o.id) ? cv::Scalar(0, 150, 255) : cv::Scalar(150, 150, 150);
    drawObject(img, view, o, o.X_WO, col, false);
    cv::putText(img, std::to_string(o.id), view.px(o.X_WO.translation().head<2>()) + cv::Point(-6, 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  // Put-down spots.
  for (const auto& a : p.actions)
    if (a.kind == ActionKind::PutDownGeneral || a.kind == ActionKind::PutDownForClearance) {
      const auto* o = scene.findObject(a.object_id);
      if (o) drawObject(img, view, *o, a.X_WO_put, cv::Scalar(0, 110, 200), true);
    }
  drawPaths(img, view, p);
  drawBases(img, view, p);
  std::ostringstream title;
  title << toString(p.method) << ": " << toString(p.status) << ", target " << p.target_id << ", "
        << p.stats.obstacles_moved << " moved, " << p.stats.moved_twice_or_more << " twice, " << p.actions.size()
        << " actions";
  cv::putText(img, title.str(), cv::Point(8, H - 14), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (late()) return false;
  const std::string bytes = encodePng(img.ptr(), img.cols, img.rows, img.step[0], PixelFormat::Bgr8);
  if (late()) return false;
  writeFileAtomic(png, bytes);
  return true;
}

}  // namespace octoclear::tamp
