// perceive(): the stages of pipeline.h chained, with their timings.
#include <chrono>
#include <ctime>

#include "pipeline.h"

namespace octoclear::perception {
namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the calling thread, milliseconds.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The table into the result: W, the plane, the table model with its walls.
void recordTable(const detail::TablePlane& tp, std::vector<WallReport> walls, const PerceptionConfig& cfg,
                 PerceptionResult& R) {
  auto& info = *R.scene.perception;
  info.X_WS = tp.X_WS;
  info.table_plane_S = Eigen::Vector4d(tp.table.n.x(), tp.table.n.y(), tp.table.n.z(), tp.table.d);
  R.scene.table = tp.model;
  if (!tp.floor_seen) {
    info.warnings.push_back("no floor seen below the table: table height set to the default " +
                            std::to_string(cfg.table_default_height_m) + " m");
  }
  R.walls = std::move(walls);
  for (const auto& w : R.walls) R.scene.table.walls.push_back(w.edge);
}

// The fitted objects into the result, and what may still be merged as warnings.
void recordShapes(detail::Shapes& sh, PerceptionResult& R) {
  auto& info = *R.scene.perception;
  R.scene.objects = std::move(sh.objects);
  R.labels = std::move(sh.labels);
  R.suspected_merges = std::move(sh.suspected_merges);
  for (auto& w : sh.warnings) info.warnings.push_back(std::move(w));
  for (const auto& m : R.suspected_merges)
    info.warnings.push_back("object " + std::to_string(m.object_id) + ": " + m.reason);
}

}  // namespace

const char* toString(PerceptionStatus s) {
  switch (s) {
    case PerceptionStatus::Ok: return "ok";
    case PerceptionStatus::NoObjects: return "no objects on the table";
    case PerceptionStatus::NoTable: return "no supporting plane found";
    case PerceptionStatus::NoPoints: return "no finite point in range";
  }
  return "?";
}

PerceptionResult perceive(const world_model::PointCloud& cloud, const PerceptionConfig& cfg) {
  validateConfig(cfg);
  const auto t_start = Clock::now();
  const double cpu_start = threadCpuMs();
  auto t0 = Clock::now();
  const detail::Preprocessed pre = detail::preprocess(cloud, cfg);
  PerceptionResult R;
  R.scene.perception = world_model::PerceptionInfo{};
  auto& info = *R.scene.perception;
  R.labels.assign(cloud.points.size(), 0);
  R.part_labels = R.labels;
  R.map = world_model::OccupancyMap(cfg.map_resolution_m);
  R.finite_points = pre.finite_points;
  R.organized_path = pre.organized;
  R.timings.preprocess_ms = msSince(t0);
  if (pre.valid.size() < 100) {
    R.status = PerceptionStatus::NoPoints;
    info.warnings.push_back(pre.valid.empty() ? "the cloud has no finite point within the range"
                                              : "the cloud has only " + std::to_string(pre.valid.size()) +
                                                    " finite points within the range");
    R.timings.total_ms = msSince(t_start);
    return R;
  }
  const detail::Intrinsics intr = detail::estimateIntrinsics(pre);
  t0 = Clock::now();
  const detail::TablePlane tp = detail::findTablePlane(pre, intr, cfg);
  if (tp.best < 0) {
    R.status = PerceptionStatus::NoTable;
    info.warnings.push_back("no supporting plane found (" + std::to_string(tp.cands.size()) +
                            " plane candidates, none facing up with enough points)");
    R.timings.table_ms = msSince(t0);
    R.timings.total_ms = msSince(t_start);
    return R;
  }
  recordTable(tp, detail::findWalls(pre, tp, cfg), cfg, R);
  R.timings.table_ms = msSince(t0);
  t0 = Clock::now();
  const detail::SupportPoints sp = detail::selectSupportPoints(pre, tp, R.walls, cfg);
  R.table_points = sp.table_points;
  R.timings.table_ms += msSince(t0);
  t0 = Clock::now();
  const detail::Normals normals = detail::estimateNormals(pre, sp, cfg);
  R.timings.normals_ms = msSince(t0);
  t0 = Clock::now();
  const detail::SegmentationInput in{cloud, pre, intr, tp, sp, normals, cfg};
  detail::Segmentation seg = detail::segment(in);
  R.part_labels = std::move(seg.part_labels);
  R.timings.segmentation_ms = msSince(t0);
  R.timings.segmentation_cpu_ms = threadCpuMs() - cpu_start;
  t0 = Clock::now();
  R.sensor_origin_W = tp.X_WS * pre.origin_S;
  detail::Shapes sh = detail::fitShapes(in, std::move(seg.objects), R.sensor_origin_W);
  detail::resolveStacks(in, sh);
  detail::makeSceneValid(sh, R.scene.table);
  R.timings.shapes_ms = msSince(t0);
  recordShapes(sh, R);
  R.scene.robot = detail::placeRobotBase(R.scene.table, R.sensor_origin_W, cfg);
  if (intr.camera_frame) {
    R.scene.camera = intr.camera;
    R.scene.camera->X_WC = tp.X_WS;
  }
  t0 = Clock::now();
  const double cpu_map = threadCpuMs();
  info.unknown_fraction = detail::buildMap({pre, sp, R.labels, R.scene, R.sensor_origin_W, sh.tallest_m, cfg}, R.map);
  R.timings.octomap_ms = msSince(t0);
  R.timings.octomap_cpu_ms = threadCpuMs() - cpu_map;
  R.status = R.scene.objects.empty() ? PerceptionStatus::NoObjects : PerceptionStatus::Ok;
  if (R.scene.objects.empty()) info.warnings.push_back("a table was found, but nothing stands on it");
  R.timings.total_ms = msSince(t_start);
  return R;
}

}  // namespace octoclear::perception
