// perception.png: the camera view with outlines and ids, and a top view of the fitted shapes.
#include <algorithm>
#include <climits>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "octoclear/perception/perception.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/png_writer.h"

namespace octoclear::perception {
namespace {

cv::Scalar objectColor(int id) {
  // Well separated hues, deterministic.
  static const int hues[] = {0, 120, 60, 170, 30, 90, 150, 15, 105, 45, 135, 75, 160, 8, 112};
  const int h = hues[id % 15];
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, 220, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

// The camera view of an organized cloud, pixel by pixel (scaled to the image), and its labels.
void drawOrganized(const world_model::PointCloud& cloud, const PerceptionResult& result, cv::Mat& cam,
                   cv::Mat& label_img) {
  const int W = cam.cols, H = cam.rows;
  const double sx = static_cast<double>(W) / cloud.width, sy = static_cast<double>(H) / cloud.height;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::uint32_t cu = std::min<std::uint32_t>(cloud.width - 1, static_cast<std::uint32_t>(u / sx));
      const std::uint32_t cv_ = std::min<std::uint32_t>(cloud.height - 1, static_cast<std::uint32_t>(v / sy));
      const std::size_t i = static_cast<std::size_t>(cv_) * cloud.width + cu;
      const auto& p = cloud.points[i];
      if (!p.isFinite()) continue;
      if (cloud.has_color) {
        cam.at<cv::Vec3b>(v, u) = cv::Vec3b(p.b, p.g, p.r);
      } else {
        cam.at<cv::Vec3b>(v, u) = cv::Vec3b(150, 150, 150);
      }
      label_img.at<int>(v, u) = result.labels[i];
    }
  }
}

// The camera view of any cloud: a virtual pinhole at the sensor, looking at the table centre.
void drawProjected(const world_model::PointCloud& cloud, const PerceptionResult& result, cv::Mat& cam,
                   cv::Mat& label_img) {
  const int W = cam.cols, H = cam.rows;
  const auto& info = *result.scene.perception;
  Vec3 eye = info.X_WS * Vec3(cloud.sensor_pose.translation());
  Vec3 target = Vec3::Zero();
  if ((eye - target).norm() < 1e-6) eye = Vec3(0, -1.5, 1.0);
  const Vec3 f = (target - eye).normalized();
  Vec3 r = f.cross(Vec3::UnitZ());
  if (r.norm() < 1e-6) r = Vec3::UnitX();
  r.normalize();
  const Vec3 d = f.cross(r);
  std::vector<double> depth(W * H, 1e30);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& p = cloud.points[i];
    if (!p.isFinite()) continue;
    const Vec3 w = info.X_WS * Vec3(p.x, p.y, p.z) - eye;
    const double z = w.dot(f);
    if (z < 0.05) continue;
    const int u = static_cast<int>(std::lround(525.0 * w.dot(r) / z + 319.5));
    const int v = static_cast<int>(std::lround(525.0 * w.dot(d) / z + 239.5));
    for (int dv = 0; dv < 3; ++dv)
      for (int du = 0; du < 3; ++du) {
        const int uu = u + du - 1, vv = v + dv - 1;
        if (uu < 0 || vv < 0 || uu >= W || vv >= H || depth[vv * W + uu] <= z) continue;
        depth[vv * W + uu] = z;
        cam.at<cv::Vec3b>(vv, uu) = cloud.has_color ? cv::Vec3b(p.b, p.g, p.r) : cv::Vec3b(150, 150, 150);
        label_img.at<int>(vv, uu) = result.labels[i];
      }
  }
}

// Tints the table, outlines it, and outlines and numbers the objects.
void outlineLabels(const PerceptionResult& result, const cv::Mat& label_img, cv::Mat& cam) {
  const int W = cam.cols, H = cam.rows;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u)
      if (label_img.at<int>(v, u) == 1) {
        cv::Vec3b& c = cam.at<cv::Vec3b>(v, u);
        c = cv::Vec3b(c[0] / 2, static_cast<uchar>(std::min(255, c[1] / 2 + 100)), c[2] / 2);
      }
  cv::Mat table_mask = (label_img == 1);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(table_mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(cam, contours, -1, cv::Scalar(0, 255, 0), 1);
  // Each object is outlined inside its own pixel box (one pass finds every box), so the
  // cost follows the objects' area, not the image's times the number of objects.
  int max_label = 1;
  for (int v = 0; v < H; ++v) {
    const int* row = label_img.ptr<int>(v);
    for (int u = 0; u < W; ++u) max_label = std::max(max_label, row[u]);
  }
  struct Box { int u0 = INT_MAX, v0 = INT_MAX, u1 = -1, v1 = -1; };
  std::vector<Box> boxes(static_cast<std::size_t>(max_label) + 1);
  for (int v = 0; v < H; ++v) {
    const int* row = label_img.ptr<int>(v);
    for (int u = 0; u < W; ++u) {
      if (row[u] < 2) continue;
      Box& b = boxes[row[u]];
      b.u0 = std::min(b.u0, u), b.u1 = std::max(b.u1, u), b.v0 = std::min(b.v0, v), b.v1 = std::max(b.v1, v);
    }
  }
  for (const auto& o : result.scene.objects) {
    const int label = 2 + o.id;
    if (label > max_label || boxes[label].u1 < 0) continue;
    const Box& b = boxes[label];
    // One pixel of margin (clipped at the image edge) keeps the contours those of the whole image.
    const cv::Rect roi = cv::Rect(cv::Point(b.u0 - 1, b.v0 - 1), cv::Point(b.u1 + 2, b.v1 + 2)) & cv::Rect(0, 0, W, H);
    cv::Mat mask = (label_img(roi) == 2 + o.id);
    contours.clear();
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, roi.tl());
    if (contours.empty()) continue;
    cv::drawContours(cam, contours, -1, objectColor(o.id), 2);
    const cv::Moments m = cv::moments(mask, true);
    if (m.m00 <= 0) continue;
    // Moments about the image origin: exact, the sums are integers.
    const double m10 = m.m10 + roi.x * m.m00, m01 = m.m01 + roi.y * m.m00;
    const cv::Point c(static_cast<int>(m10 / m.m00), static_cast<int>(m01 / m.m00));
    cv::putText(cam, std::to_string(o.id), c, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3);
    cv::putText(cam, std::to_string(o.id), c, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1);
  }
}

// The table, its support polygon and its walls on the top view.
template <typename Px>
void drawTable(const PerceptionResult& result, const Px& px, cv::Mat& top) {
  const auto& t = result.scene.table;
  cv::rectangle(top, px(-t.length_m / 2, t.width_m / 2), px(t.length_m / 2, -t.width_m / 2),
                cv::Scalar(200, 200, 200), cv::FILLED);
  if (t.support_polygon_W.size() >= 3) {
    std::vector<cv::Point> poly;
    for (const auto& q : t.support_polygon_W) poly.push_back(px(q.x(), q.y()));
    cv::polylines(top, poly, true, cv::Scalar(0, 150, 0), 2);
  }
  // Walls found along the table's edges: a thick dark bar just outside the edge.
  for (const auto& w : result.walls) {
    const Vec2 out = world_model::tableEdgeOutward(w.edge), along(-out.y(), out.x());
    const double half = 0.5 * (out.x() != 0.0 ? t.length_m : t.width_m);
    const double half_along = 0.5 * (out.x() != 0.0 ? t.width_m : t.length_m), th = 0.02;
    const Vec2 a = half * out - half_along * along, b = (half + th) * out + half_along * along;
    cv::rectangle(top, px(a.x(), a.y()), px(b.x(), b.y()), cv::Scalar(70, 70, 70), cv::FILLED);
  }
}

// The object points (every third), the fitted shapes and the robot base on the top view.
template <typename Px>
void drawObjects(const world_model::PointCloud& cloud, const PerceptionResult& result, const Px& px, double scale,
                 cv::Mat& top) {
  const int W = top.cols, H = top.rows;
  const auto& info = *result.scene.perception;
  // Object points, then shapes.
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (result.labels[i] < 2 || i % 3 != 0) continue;
    const auto& p = cloud.points[i];
    const Vec3 w = info.X_WS * Vec3(p.x, p.y, p.z);
    const cv::Point q = px(w.x(), w.y());
    if (q.x >= 0 && q.y >= 0 && q.x < W && q.y < H) {
      const cv::Scalar c = objectColor(result.labels[i] - 2);
      top.at<cv::Vec3b>(q) = cv::Vec3b(static_cast<uchar>(c[0] * 0.6), static_cast<uchar>(c[1] * 0.6),
                                       static_cast<uchar>(c[2] * 0.6));
    }
  }
  for (const auto& o : result.scene.objects) {
    const Vec3 c = o.X_WO.translation();
    const cv::Scalar col = objectColor(o.id);
    if (o.shape.type == world_model::ShapeType::Cylinder) {
      cv::circle(top, px(c.x(), c.y()), std::max(1, static_cast<int>(o.shape.radius_m * scale)), col, 2);
    } else {
      const double yaw = yawOf(o.X_WO);
      const Vec2 ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
      std::vector<cv::Point> poly;
      for (const auto& s : {Vec2(1, 1), Vec2(-1, 1), Vec2(-1, -1), Vec2(1, -1)}) {
        const Vec2 q = Vec2(c.x(), c.y()) + 0.5 * s.x() * o.shape.size_x_m * ex + 0.5 * s.y() * o.shape.size_y_m * ey;
        poly.push_back(px(q.x(), q.y()));
      }
      cv::polylines(top, poly, true, col, 2);
    }
    cv::putText(top, std::to_string(o.id), px(c.x(), c.y()), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
  }
  // The sensor direction and the robot base.
  const auto& b = result.scene.robot.base;
  const cv::Point bp = px(b.x, b.y);
  cv::circle(top, bp, 6, cv::Scalar(200, 0, 0), 2);
  cv::line(top, bp, px(b.x + 0.15 * std::cos(b.yaw), b.y + 0.15 * std::sin(b.yaw)), cv::Scalar(200, 0, 0), 2);
}

}  // namespace

void writePerceptionImage(const std::filesystem::path& path, const world_model::PointCloud& cloud,
                          const PerceptionResult& result) {
  const int W = 640, H = 480;
  cv::Mat cam(H, W, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::Mat label_img(H, W, CV_32S, cv::Scalar(0));
  const auto& info = *result.scene.perception;
  const bool organized = cloud.isOrganized() && cloud.points.size() == static_cast<std::size_t>(cloud.width) * cloud.height;
  if (organized) {
    drawOrganized(cloud, result, cam, label_img);
  } else {
    drawProjected(cloud, result, cam, label_img);
  }
  outlineLabels(result, label_img, cam);
  cv::putText(cam, std::string("camera view: ") + toString(result.status) + ", " +
                       std::to_string(result.scene.objects.size()) + " objects",
              cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1);

  // Top view of the table (W, x right, y up).
  cv::Mat top(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto& t = result.scene.table;
  const double L = std::max(0.2, t.length_m), Wd = std::max(0.2, t.width_m);
  const double scale = std::min((W - 60) / L, (H - 80) / (Wd + 2 * 0.0));
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(W / 2 + x * scale)),
                     static_cast<int>(std::lround(H / 2 + 10 - y * scale)));
  };
  drawTable(result, px, top);
  drawObjects(cloud, result, px, scale, top);
  char caption[160];
  std::snprintf(caption, sizeof caption, "top view (W): table %.2f x %.2f m, height %.2f m, unknown %.0f%%%s",
                t.length_m, t.width_m, t.height_m, 100.0 * info.unknown_fraction,
                result.walls.empty() ? "" : result.walls.size() == 1 ? ", 1 wall (dark)" : ", walls (dark)");
  cv::putText(top, caption, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);

  cv::Mat out;
  cv::hconcat(cam, top, out);
  writeFileAtomic(path, encodePng(out.ptr(), out.cols, out.rows, out.step[0], PixelFormat::Bgr8));
}

}  // namespace octoclear::perception
