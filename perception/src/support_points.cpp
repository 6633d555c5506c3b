// Support points stage: every valid point in W, sorted into the table's points and the object
// candidates standing above the support region (a wall's face excluded).
#include <algorithm>
#include <cmath>

#include "pipeline.h"
#include "octoclear/world_model/footprint.h"

namespace octoclear::perception::detail {

SupportPoints selectSupportPoints(const Preprocessed& pre, const TablePlane& tp,
                                  const std::vector<WallReport>& walls, const PerceptionConfig& cfg) {
  const std::size_t npts = pre.P.size();
  const auto& tbl = tp.model;
  SupportPoints out;
  out.PW.assign(npts, Vec3::Constant(NAN));
  out.cand_of.assign(npts, -1);
  out.labels.assign(npts, 0);
  const PolygonRaster hull_raster(tbl.support_polygon_W, std::max(0.03, cfg.hull_margin_m + 0.01), 0.01);
  // A wall's face (and 1.5 cm in front of it, its noise) is no object: along each walled
  // edge's outward normal, how far from W's origin the points stop counting.
  std::vector<std::pair<Vec2, double>> wall_faces;
  for (const auto& wr : walls) {
    const Vec2 o = world_model::tableEdgeOutward(wr.edge);
    wall_faces.emplace_back(o, 0.5 * (o.x() != 0.0 ? tbl.length_m : tbl.width_m) + wr.offset_m - 0.015);
  }
  for (int i : pre.valid) {
    out.PW[i] = tp.X_WS * pre.P[i];
    const Vec3& w = out.PW[i];
    bool on_wall = false;
    for (const auto& [o, face] : wall_faces) on_wall |= Vec2(w.x(), w.y()).dot(o) >= face;
    if (on_wall) continue;
    const double range = (pre.P[i] - pre.origin_S).norm();
    const double min_h = std::max(cfg.object_min_height_m, 2.5 * kinectSigma(range));
    const double sd = hull_raster.at(Vec2(w.x(), w.y()));
    if (std::abs(w.z()) < min_h && sd < 0.02) {
      out.labels[i] = 1;
      ++out.table_points;
    } else if (w.z() >= min_h && w.z() <= cfg.object_max_height_m && sd <= cfg.hull_margin_m) {
      out.cand_of[i] = static_cast<int>(out.cand.size());
      out.cand.push_back(i);
    }
  }
  return out;
}

}  // namespace octoclear::perception::detail
