#pragma once
/// A point cloud as sensors and files give it: organized (width x height, row-major, NaNs
/// kept) or unorganized (height == 1), with optional colour and label per point. Labels follow
/// the ground-truth scheme: 0 nothing, 1 table, 2 + k object k (the mOSD clouds use their own
/// scheme: 1-9 table parts, 10 * (k + 2) + part for object k; see the datasets README).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "octoclear/world_model/geometry.h"

namespace octoclear::world_model {

struct CloudPoint {
  float x = NAN, y = NAN, z = NAN;
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  std::int32_t label = 0;
  bool isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }
};

struct PointCloud {
  std::uint32_t width = 0;
  std::uint32_t height = 1;  ///< 1: unorganized
  std::vector<CloudPoint> points;  ///< row-major, size == width * height
  bool has_color = false;
  bool has_label = false;
  /// The sensor pose in the cloud's frame, as in the PCD VIEWPOINT (translation + rotation).
  Pose sensor_pose = Pose::Identity();

  bool isOrganized() const { return height > 1; }
  std::size_t size() const { return points.size(); }
  std::size_t finiteCount() const {
    std::size_t n = 0;
    for (const auto& p : points) n += p.isFinite() ? 1 : 0;
    return n;
  }
  CloudPoint& at(std::uint32_t col, std::uint32_t row) { return points[row * width + col]; }
  const CloudPoint& at(std::uint32_t col, std::uint32_t row) const { return points[row * width + col]; }
};

}  // namespace octoclear::world_model
