// `octoclear perceive` and `octoclear eval perception`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>

#include "command.h"
#include "run_common.h"
#include "octoclear/perception/evaluation.h"
#include "octoclear/perception/perception.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/bag_io.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/depth_camera.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/file_guard.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear/world_model/scene_io.h"

namespace octoclear::apps {
namespace {

namespace fs = std::filesystem;
using perception::GtScheme;
using perception::PerceptionConfig;
using perception::PerceptionResult;
using perception::PerceptionStatus;

Vec3 parseVec3(const std::string& text, const std::string& flag) {
  double x, y, z;
  char c1, c2;
  std::istringstream s(text);
  if (!(s >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',' || !std::isfinite(x) ||
      !std::isfinite(y) || !std::isfinite(z)) {
    throw Error(flag + " '" + text + "': expected X,Y,Z in metres, e.g. 0,0,1.5");
  }
  std::string rest;
  if (s >> rest) throw Error(flag + " '" + text + "': expected X,Y,Z in metres, e.g. 0,0,1.5");
  return Vec3(x, y, z);
}

struct PerceiveArgs {
  std::string cloud, sensor_origin, config, out;
  bool overwrite = false;
  bool pictures = true;  ///< false: no perception.png (--no-pictures)
  // Bags.
  std::string topic;
  std::optional<std::size_t> index;
  std::optional<double> stamp_s;
  bool all = false;
};

PerceptionConfig configFrom(const std::string& config_file, const std::string& sensor_origin) {
  PerceptionConfig cfg = config_file.empty() ? PerceptionConfig{} : perception::loadPerceptionConfig(config_file);
  if (!sensor_origin.empty()) cfg.sensor_origin_S = parseVec3(sensor_origin, "--sensor-origin");
  perception::validateConfig(cfg);
  return cfg;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The camera pose a bag's TF gives: the up direction of the TF root (z up, REP 103) in the
/// cloud's frame becomes the perception's up hint, unless the config sets one.
void applyBagPose(const world_model::BagCloud& b, PerceptionConfig& cfg) {
  if (b.X_RF && !cfg.up_hint_S) cfg.up_hint_S = Vec3(b.X_RF->linear().transpose() * Vec3::UnitZ());
}

std::string bagCloudName(const std::string& bag, const world_model::BagCloud& b) {
  return bag + "#" + b.topic + "[" + std::to_string(b.index) + "]";
}

struct PerceiveOutcome {
  PerceptionStatus status = PerceptionStatus::Ok;
  std::size_t objects = 0;
  double perceive_ms = 0, write_ms = 0;
  bool wrote = false;
};

/// The files perceive writes into its --out (or into each frame's folder of a bag).
const std::vector<std::string> kPerceiveOutputs{"scene.json", "labels.pcd", "map.bt", "map.bt.owners",
                                                "perception.png"};

/// Perceives one cloud and writes its outputs into `out` (never over one of `inputs`); prints the
/// summary unless quiet. Without pictures, an earlier perception.png goes with the other outputs
/// of the earlier run (--overwrite), so none is left that no longer matches them.
PerceiveOutcome perceiveOne(const world_model::PointCloud& cloud, const PerceptionConfig& cfg, const std::string& name,
                            const fs::path& out, const std::vector<fs::path>& inputs, bool overwrite, bool quiet,
                            bool pictures) {
  PerceiveOutcome o;
  auto t0 = std::chrono::steady_clock::now();
  const PerceptionResult r = perception::perceive(cloud, cfg);
  o.perceive_ms = msSince(t0);
  o.status = r.status;
  if (r.status == PerceptionStatus::NoPoints || r.status == PerceptionStatus::NoTable) {
    if (!quiet) {
      std::cerr << "octoclear perceive: " << name << ": " << perception::toString(r.status);
      for (const auto& w : r.scene.perception->warnings) std::cerr << "\n  " << w;
      std::cerr << "\nNothing written. Check the cloud's frame and range, or give --sensor-origin / "
                   "up_hint_S in --config.\n";
    }
    return o;
  }
  t0 = std::chrono::steady_clock::now();
  prepareOutputDirectory(out, overwrite ? ExistingOutput::Overwrite : ExistingOutput::Refuse, kPerceiveOutputs, inputs,
                         "--overwrite to replace its files");
  world_model::Scene scene = r.scene;
  scene.perception->cloud_file = name;
  scene.static_map_file = "map.bt";
  world_model::saveScene(out / "scene.json", scene);
  world_model::PointCloud labelled = cloud;
  labelled.has_label = true;
  for (std::size_t i = 0; i < labelled.points.size(); ++i) labelled.points[i].label = r.labels[i];
  world_model::saveCloud(out / "labels.pcd", labelled, world_model::CloudFormat::PcdBinaryCompressed);
  r.map.save(out / "map.bt");
  if (pictures) perception::writePerceptionImage(out / "perception.png", cloud, r);
  o.write_ms = msSince(t0);
  o.wrote = true;
  o.objects = scene.objects.size();
  if (quiet) return o;

  const auto& t = scene.table;
  std::printf("%s: %s\n", name.c_str(), perception::toString(r.status));
  std::printf("table: %.3f x %.3f m, height %.3f m, %zu points; unknown near the table %.1f %%\n",
              t.length_m, t.width_m, t.height_m, r.table_points, 100.0 * scene.perception->unknown_fraction);
  for (const auto& w : r.walls)
    std::printf("wall %s: a vertical plane %.2f m outside the edge, %.2f m along it, up to %.2f m above the top\n",
                world_model::tableEdgeName(w.edge).c_str(), w.offset_m, w.width_m, w.height_m);
  std::printf("%zu objects:\n", scene.objects.size());
  for (const auto& o : scene.objects) {
    const Vec3 c = o.X_WO.translation();
    if (o.shape.type == world_model::ShapeType::Cylinder) {
      std::printf("  %2d cylinder r=%.3f h=%.3f at (%.3f, %.3f)  %5d pts  residual %.4f m  conf %.2f\n", o.id,
                  o.shape.radius_m, o.shape.height_m, c.x(), c.y(), o.point_count, o.fit_residual_m, o.confidence);
    } else {
      std::printf("  %2d box %.3f x %.3f x %.3f at (%.3f, %.3f) yaw %.2f  %5d pts  residual %.4f m  conf %.2f\n",
                  o.id, o.shape.size_x_m, o.shape.size_y_m, o.shape.height_m, c.x(), c.y(), yawOf(o.X_WO),
                  o.point_count, o.fit_residual_m, o.confidence);
    }
  }
  for (const auto& w : scene.perception->warnings) std::printf("warning: %s\n", w.c_str());
  const auto& tm = r.timings;
  std::printf("timings (ms): preprocess %.1f, normals %.1f, table %.1f, segmentation %.1f, shapes %.1f, "
              "octomap %.1f, total %.1f; cpu: segmentation %.1f, octomap %.1f\n",
              tm.preprocess_ms, tm.normals_ms, tm.table_ms, tm.segmentation_ms, tm.shapes_ms, tm.octomap_ms,
              tm.total_ms, tm.segmentation_cpu_ms, tm.octomap_cpu_ms);
  std::printf("wrote %s/{scene.json, labels.pcd, map.bt, map.bt.owners%s}\n", out.string().c_str(),
              pictures ? ", perception.png" : "");
  return o;
}

int exitOf(PerceptionStatus s) { return s == PerceptionStatus::Ok ? kExitOk : kExitNoResult; }

/// perceive --all: every cloud of the topic, one folder per frame, summary.csv.
int runPerceiveAll(const PerceiveArgs& a, const PerceptionConfig& base) {
  const fs::path out(a.out);
  const std::vector<fs::path> inputs{a.cloud, a.config};
  prepareOutputDirectory(out, a.overwrite ? ExistingOutput::Overwrite : ExistingOutput::Refuse, {"summary.csv"}, inputs,
                         "--overwrite to replace its frames");
  const world_model::BagInfo info = world_model::readBagInfo(a.cloud);
  const std::string topic = world_model::chooseCloudTopic(info, a.topic);
  std::size_t total = 0;
  for (const auto& t : info.topics)
    if (t.name == topic) total = t.messages;
  const bool tty = stderrIsTerminal();
  std::string csv = "frame,stamp_s,status,objects,t_read_ms,t_perceive_ms,t_write_ms,t_total_ms\n";
  std::size_t done = 0, ok = 0;
  const auto start = std::chrono::steady_clock::now();
  auto t_read = std::chrono::steady_clock::now();
  world_model::forEachBagCloud(a.cloud, topic, [&](world_model::BagCloud&& b) {
    const double read_ms = msSince(t_read);
    PerceptionConfig cfg = base;
    applyBagPose(b, cfg);
    char dir[32];
    std::snprintf(dir, sizeof dir, "frame_%05zu", b.index);
    const PerceiveOutcome o = perceiveOne(b.cloud, cfg, bagCloudName(a.cloud, b), out / dir, inputs, a.overwrite, true,
                                          a.pictures);
    ++done;
    ok += o.status == PerceptionStatus::Ok ? 1 : 0;
    char line[256];
    std::snprintf(line, sizeof line, "%zu,%.9f,%s,%zu,%.3f,%.3f,%.3f,%.3f\n", b.index, b.stamp_s,
                  perception::toString(o.status), o.objects, read_ms, o.perceive_ms, o.write_ms,
                  read_ms + o.perceive_ms + o.write_ms);
    csv += line;
    const double elapsed_s = msSince(start) / 1000.0;
    const double eta_s = elapsed_s / done * static_cast<double>(total > done ? total - done : 0);
    std::fprintf(stderr, "%sperceive: frame %zu/%zu  %zu objects  %s  elapsed %.1f s  eta %.1f s%s", tty ? "\r" : "",
                 done, total, o.objects, perception::toString(o.status), elapsed_s, eta_s, tty ? "   " : "\n");
    t_read = std::chrono::steady_clock::now();
  });
  if (tty) std::fprintf(stderr, "\n");
  writeFileAtomic(out / "summary.csv", csv);
  std::printf("%s: topic %s, %zu frames, %zu with objects found (%s); wrote %s/frame_*/ and %s/summary.csv\n",
              a.cloud.c_str(), topic.c_str(), done, ok, readableDuration(msSince(start)).c_str(),
              out.string().c_str(), out.string().c_str());
  return ok == done && done > 0 ? kExitOk : kExitNoResult;
}

int runPerceive(const PerceiveArgs& a) {
  PerceptionConfig cfg = configFrom(a.config, a.sensor_origin);
  const fs::path out(a.out);
  // The cloud's directory may hold its ground truth (scene generate writes scene.json there).
  refuseInputDirectory(out, {a.cloud}, "--out");
  const bool bag = world_model::isBagPath(a.cloud);
  if (!bag) requireRegularFile(a.cloud, "--cloud");
  if (!bag && (!a.topic.empty() || a.index || a.stamp_s || a.all))
    throw Error("--topic/--index/--stamp/--all: " + a.cloud + " is not a bag (expected .bag, .db3 or a rosbag2 directory)");
  if (bag && a.all) {
    if (a.index || a.stamp_s) throw Error("--all runs every frame; it excludes --index and --stamp");
    return runPerceiveAll(a, cfg);
  }
  world_model::PointCloud cloud;
  std::string name = a.cloud;
  if (bag) {
    world_model::BagCloud b = world_model::readBagCloud(a.cloud, {a.topic, a.index, a.stamp_s});
    applyBagPose(b, cfg);
    name = bagCloudName(a.cloud, b);
    if (b.X_RF) std::printf("camera pose from TF: %s -> %s\n", b.tf_root.c_str(), b.frame_id.c_str());
    cloud = std::move(b.cloud);
  } else {
    cloud = world_model::loadCloud(a.cloud);
  }
  const PerceiveOutcome o = perceiveOne(cloud, cfg, name, out, {a.cloud, a.config}, a.overwrite, false, a.pictures);
  return o.wrote ? exitOf(o.status) : kExitNoResult;
}

// ---------------------------------------------------------------------------------------------
// eval perception

struct EvalArgs {
  std::vector<std::string> clouds;
  std::string dir, gt_scene, csv, files_csv, save_labels, config, scheme = "auto", synthetic;
  int min_points = 1;
  bool overwrite = false;
};

GtScheme detectScheme(const world_model::PointCloud& c) {
  bool teens = false, high = false;
  for (const auto& p : c.points) {
    teens = teens || (p.label >= 10 && p.label < 20);
    high = high || p.label >= 20;
  }
  return (!teens && high) ? GtScheme::MosdParts : GtScheme::Objects;
}

struct Row {
  std::string file, scheme;
  perception::ObjectMatch m;
  double centroid_err_m = NAN, radius_err_m = NAN, height_err_m = NAN;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct FileSummary {
  std::string file, scheme;
  int gt = 0, found = 0, over = 0, under = 0, segments = 0;
  double mean_iou = 0;
  int gt200 = 0, found200 = 0;
  double overlap_p = 0, overlap_r = 0, overlap_f = 0;  ///< OSD protocol, 0..1
  int osd_objects = 0, osd_f75 = 0;
};

struct Totals {
  std::vector<Row> rows;
  std::vector<FileSummary> files;
};

void scoreOne(const std::string& name, const world_model::PointCloud& cloud, const PerceptionResult& r,
              GtScheme scheme, const std::optional<world_model::Scene>& gt, int min_points, Totals& T) {
  std::vector<std::int32_t> gt_labels;
  gt_labels.reserve(cloud.points.size());
  for (const auto& p : cloud.points) gt_labels.push_back(p.label);
  std::vector<GtScheme> schemes{scheme};
  if (scheme == GtScheme::MosdParts) schemes.push_back(GtScheme::MosdObjects);
  for (GtScheme s : schemes) {
    // mOSD parts are scored against the segments before containers' insides joined them.
    const auto sc = perception::scoreSegmentation(gt_labels, s == GtScheme::MosdParts ? r.part_labels : r.labels, s,
                                                  min_points);
    FileSummary fsum;
    fsum.file = name;
    fsum.scheme = s == GtScheme::Objects ? "objects" : s == GtScheme::MosdParts ? "mosd-parts" : "mosd-objects";
    fsum.gt = static_cast<int>(sc.objects.size());
    fsum.over = sc.over_segmented;
    fsum.under = sc.under_segmented;
    fsum.segments = sc.predicted_segments;
    fsum.mean_iou = sc.mean_iou;
    fsum.overlap_p = sc.overlap_precision;
    fsum.overlap_r = sc.overlap_recall;
    fsum.overlap_f = sc.overlap_f;
    fsum.osd_objects = sc.osd_objects;
    fsum.osd_f75 = sc.osd_objects_f75;
    for (const auto& m : sc.objects) {
      Row row;
      row.file = name;
      row.scheme = fsum.scheme;
      row.m = m;
      fsum.found += m.found ? 1 : 0;
      if (m.gt_points >= 200) {
        ++fsum.gt200;
        fsum.found200 += m.found ? 1 : 0;
      }
      if (s == GtScheme::Objects && gt && gt->camera && m.best_segment >= 2) {
        const auto* go = gt->findObject(m.gt_label - 2);
        const auto* po = r.scene.findObject(m.best_segment - 2);
        if (go && po) {
          // Compare in the cloud's frame (the GT camera frame): independent of both W frames.
          const Vec3 g_S = gt->camera->X_WC.inverse() * go->X_WO.translation();
          const Vec3 p_S = r.scene.perception->X_WS.inverse() * po->X_WO.translation();
          row.centroid_err_m = (g_S - p_S).norm();
          const double gr = go->shape.footprintRadius(), pr = po->shape.footprintRadius();
          row.radius_err_m = std::abs(gr - pr);
          row.height_err_m = std::abs(go->shape.height_m - po->shape.height_m);
        }
      }
      T.rows.push_back(row);
    }
    T.files.push_back(fsum);
  }
}

/// Writes DIR/STEM.labels.pcd (the objects, as labels.pcd of perceive) and DIR/STEM.parts.pcd
/// (the parts the per-part scores use), so an independent scorer can score the same labels.
void saveLabelClouds(const fs::path& dir, const fs::path& input, const world_model::PointCloud& cloud,
                     const PerceptionResult& r) {
  const std::string stem = input.stem().string();
  world_model::PointCloud out = cloud;
  out.has_label = true;
  for (const auto& [suffix, labels] : {std::pair<const char*, const std::vector<std::int32_t>*>{".labels.pcd", &r.labels},
                                       {".parts.pcd", &r.part_labels}}) {
    const fs::path path = dir / (stem + suffix);
    if (samePath(path, input)) throw Error("--save-labels " + dir.string() + ": would overwrite the input " + input.string());
    for (std::size_t i = 0; i < out.points.size(); ++i) out.points[i].label = (*labels)[i];
    world_model::saveCloud(path, out, world_model::CloudFormat::PcdBinaryCompressed);
  }
}

/// --synthetic PRESET:N1-N2:S1-S2 (e.g. paper:15-40:1-20): generated scenes, objects drawn
/// evenly from N1..N2 by seed, rendered and perceived, scored into T; returns the scenes scored.
std::size_t scoreSynthetic(const EvalArgs& a, const PerceptionConfig& cfg, Totals& T) {
  std::size_t n_inputs = 0;
  char preset[64];
  int n1, n2, s1, s2;
  if (std::sscanf(a.synthetic.c_str(), "%63[^:]:%d-%d:%d-%d", preset, &n1, &n2, &s1, &s2) != 5 || n1 < 0 ||
      n2 < n1 || s2 < s1) {
    throw Error("--synthetic '" + a.synthetic + "': expected PRESET:N1-N2:S1-S2, e.g. paper:15-40:1-20");
  }
  for (int s = s1; s <= s2; ++s) {
    auto gcfg = world_model::generatorPreset(preset);
    gcfg.seed = static_cast<std::uint64_t>(s);
    gcfg.objects = s2 > s1 ? n1 + (n2 - n1) * (s - s1) / (s2 - s1) : n1;
    const world_model::Scene gt = world_model::generateScene(gcfg);
    world_model::DepthCameraConfig dc;
    dc.seed = static_cast<std::uint64_t>(s);
    const world_model::PointCloud cloud = world_model::renderDepthCloud(gt, dc);
    const PerceptionResult r = perception::perceive(cloud, cfg);
    scoreOne(std::string(preset) + "-n" + std::to_string(gcfg.objects) + "-s" + std::to_string(s), cloud, r,
             GtScheme::Objects, gt, a.min_points, T);
    ++n_inputs;
  }
  return n_inputs;
}

/// The clouds to score: --cloud, then those of --dir (not labels.pcd) in natural order.
std::vector<std::string> evalFiles(const EvalArgs& a) {
  std::vector<std::string> files = a.clouds;
  if (!a.dir.empty()) {
    if (!fs::is_directory(a.dir)) throw Error("--dir " + a.dir + ": not a directory");
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(a.dir)) {
      const auto ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".pcd" || ext == ".ply") && e.path().filename() != "labels.pcd") {
        found.push_back(e.path().string());
      }
    }
    // Natural order: learn2 before learn10.
    std::sort(found.begin(), found.end(), [](const std::string& x, const std::string& y) {
      return x.size() != y.size() ? x.size() < y.size() : x < y;
    });
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

/// --csv must not overwrite an input (the clouds, their scenes, the config), nor an existing
/// file without --overwrite.
void checkCsvOutput(const EvalArgs& a, const std::vector<std::string>& files) {
  if (!a.csv.empty()) {
    // Every file this run reads: the clouds, their ground-truth scenes, the config.
    std::vector<fs::path> inputs{a.config, a.gt_scene};
    for (const auto& f : files) {
      inputs.emplace_back(f);
      inputs.push_back(fs::path(f).parent_path() / "scene.json");
    }
    refuseOverwritingInputs({a.csv}, inputs, "--csv");
    std::error_code ec;
    if (fs::exists(a.csv, ec) && !a.overwrite)
      throw Error("--csv " + a.csv + ": the file exists; pass --overwrite to replace it");
  }
}

/// --csv (a row per object) and --files-csv (a row per file).
void writeEvalCsvs(const EvalArgs& a, const Totals& T) {
  if (!a.csv.empty()) {
    std::string csv = "file,scheme,gt_label,gt_points,best_segment,iou,found,centroid_err_m,footprint_radius_err_m,height_err_m\n";
    char line[512];
    for (const auto& r : T.rows) {
      std::snprintf(line, sizeof line, "%s,%s,%d,%d,%d,%.4f,%d,%.5f,%.5f,%.5f\n", r.file.c_str(), r.scheme.c_str(),
                    r.m.gt_label, r.m.gt_points, r.m.best_segment, r.m.iou, r.m.found ? 1 : 0, r.centroid_err_m,
                    r.radius_err_m, r.height_err_m);
      csv += line;
    }
    writeFileAtomic(a.csv, csv);
  }
  if (!a.files_csv.empty()) {
    std::string csv = "file,scheme,gt,found,mean_iou,over_segmented,under_segmented,segments,overlap_p,overlap_r,"
                      "overlap_f,osd_objects,obj75\n";
    char line[768];
    for (const auto& f : T.files) {
      std::snprintf(line, sizeof line, "%s,%s,%d,%d,%.4f,%d,%d,%d,%.4f,%.4f,%.4f,%d,%d\n", f.file.c_str(),
                    f.scheme.c_str(), f.gt, f.found, f.mean_iou, f.over, f.under, f.segments, f.overlap_p, f.overlap_r,
                    f.overlap_f, f.osd_objects, f.osd_f75);
      csv += line;
    }
    writeFileAtomic(a.files_csv, csv);
  }
}

/// The table per file and the totals per ground-truth scheme, on stdout.
void printEvalSummary(const Totals& T, std::size_t n_inputs) {
  std::printf("%-50s %-13s %5s %6s %8s %5s %6s %6s %6s %6s %6s\n", "file", "scheme", "gt", "found", "meanIoU", "over",
              "under", "P", "R", "F", "obj75");
  for (const auto& f : T.files) {
    std::string name = f.file.size() > 50 ? "..." + f.file.substr(f.file.size() - 47) : f.file;
    std::printf("%-50s %-13s %5d %6d %8.3f %5d %6d %6.1f %6.1f %6.1f %3d/%-3d\n", name.c_str(), f.scheme.c_str(), f.gt,
                f.found, f.mean_iou, f.over, f.under, 100 * f.overlap_p, 100 * f.overlap_r, 100 * f.overlap_f, f.osd_f75,
                f.osd_objects);
  }
  std::map<std::string, std::vector<const FileSummary*>> by_scheme;
  for (const auto& f : T.files) by_scheme[f.scheme].push_back(&f);
  std::printf("\nsummary over %zu inputs\n", n_inputs);
  for (const auto& [scheme, list] : by_scheme) {
    double iou_sum = 0, file_iou = 0;
    int n = 0, found = 0, over = 0, under = 0, gt200 = 0, found200 = 0;
    std::vector<double> cerr, rerr, herr;
    for (const auto& r : T.rows) {
      if (r.scheme != scheme) continue;
      iou_sum += r.m.iou;
      ++n;
      found += r.m.found ? 1 : 0;
      if (std::isfinite(r.centroid_err_m)) {
        cerr.push_back(r.centroid_err_m);
        rerr.push_back(r.radius_err_m);
        herr.push_back(r.height_err_m);
      }
    }
    double op = 0, orr = 0, of = 0;
    int osd = 0, f75 = 0;
    for (const auto* f : list) {
      file_iou += f->mean_iou;
      over += f->over;
      under += f->under;
      gt200 += f->gt200;
      found200 += f->found200;
      op += f->overlap_p;
      orr += f->overlap_r;
      of += f->overlap_f;
      osd += f->osd_objects;
      f75 += f->osd_f75;
    }
    std::printf("  %-13s objects %d, found %d (%.1f %%), mean IoU %.3f (mean of per-file means %.3f), "
                "over-segmented %d, under-segmented %d; with >= 200 points: %d of %d found\n",
                scheme.c_str(), n, found, n ? 100.0 * found / n : 0.0, n ? iou_sum / n : 0.0,
                list.empty() ? 0.0 : file_iou / list.size(), over, under, found200, gt200);
    if (!list.empty()) {
      const double k = 100.0 / static_cast<double>(list.size());
      std::printf("  %-13s OSD overlap (mean of per-cloud figures, all objects, Hungarian on F): P %.1f, R %.1f, "
                  "F %.1f; objects with F >= 0.75 (obj75): %d of %d (%.1f %%)\n",
                  "", k * op, k * orr, k * of, f75, osd, osd ? 100.0 * f75 / osd : 0.0);
    }
    if (!cerr.empty()) {
      std::printf("  %-13s centroid error median %.4f m (mean %.4f); footprint radius error median %.4f m; "
                  "height error median %.4f m (%zu matched objects)\n",
                  "", median(cerr), std::accumulate(cerr.begin(), cerr.end(), 0.0) / cerr.size(), median(rerr),
                  median(herr), cerr.size());
    }
  }
}

int runEval(const EvalArgs& a) {
  const PerceptionConfig cfg = configFrom(a.config, "");
  if (!a.save_labels.empty()) {
    std::error_code ec;
    fs::create_directories(a.save_labels, ec);
    if (ec || !fs::is_directory(a.save_labels)) {
      throw Error("--save-labels " + a.save_labels + ": cannot create the directory" + (ec ? ": " + ec.message() : ""));
    }
    if (!a.synthetic.empty()) throw Error("--save-labels: only for --cloud and --dir inputs (not --synthetic)");
  }
  Totals T;
  auto schemeFor = [&](const world_model::PointCloud& c) {
    if (a.scheme == "objects") return GtScheme::Objects;
    if (a.scheme == "mosd") return GtScheme::MosdParts;
    return detectScheme(c);
  };
  std::size_t n_inputs = a.synthetic.empty() ? 0 : scoreSynthetic(a, cfg, T);
  const std::vector<std::string> files = evalFiles(a);
  if (files.empty() && a.synthetic.empty()) throw Error("eval perception: give --cloud FILE..., --dir DIR or --synthetic");
  checkCsvOutput(a, files);
  for (const auto& f : files) requireRegularFile(f, "--cloud");
  for (const auto& f : files) {
    const world_model::PointCloud cloud = world_model::loadCloud(f);
    if (!cloud.has_label) throw Error(f + ": the cloud has no 'label' field, so there is no ground truth to score");
    std::optional<world_model::Scene> gt;
    fs::path gt_path = a.gt_scene.empty() ? fs::path(f).parent_path() / "scene.json" : fs::path(a.gt_scene);
    if (fs::exists(gt_path)) {
      world_model::SceneValidationOptions loose;
      loose.overlap_tolerance_m = loose.support_tolerance_m = 1.0;
      loose.resting_tolerance_m = 1.0;
      gt = world_model::loadScene(gt_path, loose);
    }
    const PerceptionResult r = perception::perceive(cloud, cfg);
    scoreOne(f, cloud, r, schemeFor(cloud), gt, a.min_points, T);
    if (!a.save_labels.empty()) saveLabelClouds(a.save_labels, f, cloud, r);
    ++n_inputs;
  }
  writeEvalCsvs(a, T);
  printEvalSummary(T, n_inputs);
  if (!a.csv.empty()) std::printf("wrote %s\n", a.csv.c_str());
  return kExitOk;
}

}  // namespace

void registerPerceptionCommands(CLI::App& app, Runner& run) {
  auto pa = std::make_shared<PerceiveArgs>();
  CLI::App* p = app.add_subcommand(
      "perceive", "Finds the table and the objects in a point cloud; writes scene.json, labels.pcd, map.bt "
                  "(+ map.bt.owners) and perception.png. Exit 0: objects found; 1: no table or nothing on "
                  "it (an empty scene is still written when a table was found); 2: bad input.");
  p->add_option("--cloud", pa->cloud, "input cloud (.pcd or .ply), in the sensor's frame or any frame whose "
                                      "VIEWPOINT gives the sensor origin, or a bag (.bag ROS 1, .db3 or a "
                                      "rosbag2 directory) with --topic, --index / --stamp or --all (required)")
      ->required();
  p->add_option("--sensor-origin", pa->sensor_origin,
                "sensor origin X,Y,Z in the cloud's frame, metres (default: the cloud's VIEWPOINT); needed for a "
                "z-up cloud whose VIEWPOINT is not the sensor");
  p->add_option("--config", pa->config, "perception settings, JSON (default: built-in; see docs/perception.md)");
  p->add_option("--out", pa->out, "output directory (required; refused when not empty unless --overwrite)")
      ->required()
      ->check(nonEmptyOutput());
  p->add_flag("--overwrite", pa->overwrite, "replace the files in a non-empty --out (default: off)");
  p->add_flag("--no-pictures{false}", pa->pictures,
              "do not draw perception.png (a removed earlier one included): for scripts and benchmarks "
              "that read only scene.json, labels.pcd and map.bt (default: drawn)");
  auto index = std::make_shared<std::size_t>(0);
  auto stamp = std::make_shared<double>(0.0);
  p->add_option("--topic", pa->topic,
                "bags: the sensor_msgs/PointCloud2 topic (default: the bag's only one; the error lists them)");
  CLI::Option* o_index =
      p->add_option("--index", *index, "bags: the message to read, 0-based in time order (default: 0)")
          ->check(CLI::NonNegativeNumber);
  CLI::Option* o_stamp =
      p->add_option("--stamp", *stamp, "bags: the message whose header stamp is nearest, seconds (default: none)")
          ->excludes(o_index);
  p->add_flag("--all", pa->all,
              "bags: perceive every message of the topic into --out/frame_NNNNN/ and write --out/summary.csv "
              "(default: off)")
      ->excludes(o_index)
      ->excludes(o_stamp);
  p->callback([pa, &run, index, stamp, o_index, o_stamp]() {
    if (o_index->count()) pa->index = *index;
    if (o_stamp->count()) pa->stamp_s = *stamp;
    run = [pa]() { return runPerceive(*pa); };
  });

  CLI::App* e = app.add_subcommand("eval", "Evaluates a module against ground truth.");
  e->require_subcommand(1);
  auto ea = std::make_shared<EvalArgs>();
  CLI::App* ep = e->add_subcommand(
      "perception", "Scores perceive() against ground-truth labels (synthetic clouds, mOSD) and a ground-truth "
                    "scene.json: per object the best segment's point IoU, found (IoU >= 0.5), over/under-"
                    "segmentation, centroid and dimension errors, and the OSD overlap precision/recall/F-measure "
                    "(Hungarian matching) with obj75. Prints a table; --csv writes one row per object.");
  ep->add_option("--cloud", ea->clouds, "labelled clouds to score (.pcd/.ply)");
  ep->add_option("--dir", ea->dir, "score every .pcd/.ply under this directory (labels.pcd outputs skipped)");
  ep->add_option("--gt-scene", ea->gt_scene,
                 "ground-truth scene.json for centroid and dimension errors (default: scene.json beside each cloud, "
                 "when present)");
  ep->add_option("--synthetic", ea->synthetic,
                 "also generate and score scenes PRESET:N1-N2:S1-S2 (objects from N1 to N2 spread over seeds S1..S2, "
                 "default noise), e.g. paper:15-40:1-20 (default: none)");
  ep->add_option("--csv", ea->csv, "write per-object rows to this CSV file; never an input (default: none)");
  ep->add_flag("--overwrite", ea->overwrite, "replace an existing --csv file (default: refuse)");
  ep->add_option("--files-csv", ea->files_csv,
                 "write one row per input and scheme (found, IoU, OSD overlap P/R/F, obj75) to this CSV file "
                 "(default: none)");
  ep->add_option("--save-labels", ea->save_labels,
                 "write each scored cloud's predicted labels as DIR/STEM.labels.pcd (objects) and DIR/STEM.parts.pcd "
                 "(the parts the per-part scores use), for an independent scorer (default: none)");
  ep->add_option("--config", ea->config, "perception settings, JSON (default: built-in)");
  ep->add_option("--scheme", ea->scheme,
                 "ground-truth label scheme: auto, objects (0 none, 1 table, 2+k), mosd (1-9 table, 10*(k+2)+part); "
                 "auto picks mosd when labels >= 20 occur and none in 10-19 (default: auto)")
      ->check(CLI::IsMember({"auto", "objects", "mosd"}));
  ep->add_option("--min-points", ea->min_points,
                 "ground-truth objects with fewer points are left out (default: 1)")
      ->check(CLI::PositiveNumber);
  ep->callback([ea, &run]() { run = [ea]() { return runEval(*ea); }; });
}

}  // namespace octoclear::apps
