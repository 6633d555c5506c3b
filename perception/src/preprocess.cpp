// Preprocess stage: the cloud's finite points within the range, in S.
#include <cmath>

#include "pipeline.h"
#include "octoclear/world_model/error.h"

namespace octoclear::perception::detail {

Preprocessed preprocess(const world_model::PointCloud& cloud, const PerceptionConfig& cfg) {
  if (cloud.points.size() != static_cast<std::size_t>(cloud.width) * cloud.height) {
    throw Error("cloud: " + std::to_string(cloud.points.size()) + " points but width x height = " +
                std::to_string(cloud.width) + " x " + std::to_string(cloud.height));
  }
  if (cloud.points.size() > cfg.max_points) {
    throw Error("cloud: " + std::to_string(cloud.points.size()) +
                " points exceed max_points = " + std::to_string(cfg.max_points) +
                " (raise it in the --config file, or downsample the cloud)");
  }
  Preprocessed out;
  const std::size_t npts = cloud.points.size();
  out.origin_S = cfg.sensor_origin_S ? *cfg.sensor_origin_S : Vec3(cloud.sensor_pose.translation());
  out.width = static_cast<int>(cloud.width);
  out.height = static_cast<int>(cloud.height);
  out.P.assign(npts, Vec3::Constant(NAN));
  out.valid.reserve(npts);
  for (std::size_t i = 0; i < npts; ++i) {
    const world_model::CloudPoint& c = cloud.points[i];
    if (!c.isFinite()) continue;
    ++out.finite_points;
    out.P[i] = Vec3(c.x, c.y, c.z);
    const double r = (out.P[i] - out.origin_S).norm();
    if (r < cfg.min_range_m || r > cfg.max_range_m) continue;
    out.valid.push_back(static_cast<int>(i));
  }
  out.organized = cloud.isOrganized() && cloud.width >= 8 && cloud.height >= 8;
  return out;
}

}  // namespace octoclear::perception::detail
