// Shapes stage: one fitted object per segment (colour, confidence, what may still be merged),
// then a valid scene: fitted footprints that interpenetrate are shrunk, footprints sticking out
// of the support region moved in.
#include <algorithm>
#include <cmath>

#include "pipeline.h"
#include "octoclear/world_model/footprint.h"
#include "octoclear/world_model/robot_conventions.h"

namespace octoclear::perception::detail {

Shapes fitShapes(const SegmentationInput& in, std::vector<std::vector<int>> objects, const Vec3& sensor_W) {
  const auto& cand = in.sp.cand;
  const auto& cloud = in.cloud;
  const Eigen::Matrix3d R_WS = in.tp.X_WS.linear();
  Shapes sh;
  sh.labels = in.sp.labels;
  for (std::size_t id = 0; id < objects.size(); ++id) {
    std::vector<Vec3> pts, nrm;
    Eigen::Vector3d col = Eigen::Vector3d::Zero();
    for (int k : objects[id]) {
      const int i = cand[k];
      pts.push_back(in.sp.PW[i]);
      nrm.push_back(R_WS * in.normals.n[k]);
      sh.labels[i] = 2 + static_cast<int>(id);
      col += Eigen::Vector3d(cloud.points[i].r, cloud.points[i].g, cloud.points[i].b);
    }
    col /= static_cast<double>(pts.size());
    const FittedShape f = fitShape(pts, nrm, sensor_W, in.cfg);
    world_model::MovableObject o;
    o.id = static_cast<int>(id);
    o.name = "object" + std::to_string(id);
    o.shape = f.shape;
    o.X_WO = f.X_WO;
    o.color = world_model::Color{static_cast<std::uint8_t>(col.x()), static_cast<std::uint8_t>(col.y()),
                                 static_cast<std::uint8_t>(col.z())};
    o.point_count = static_cast<int>(pts.size());
    o.fit_residual_m = f.residual_m;
    const double rs = f.residual_m / 0.006;
    o.confidence = std::min(1.0, pts.size() / 400.0) / (1.0 + rs * rs);
    sh.tallest_m = std::max(sh.tallest_m, f.shape.height_m);
    // What may still be merged: footprints larger than household objects, poor fits.
    const double foot = f.shape.type == world_model::ShapeType::Cylinder
                            ? 2 * f.shape.radius_m
                            : std::max(f.shape.size_x_m, f.shape.size_y_m);
    if (foot > 0.30) {
      sh.suspected_merges.push_back({o.id, "footprint " + std::to_string(foot) +
                                               " m wider than one household object: may be several touching objects"});
    } else if (f.residual_m > 0.012) {
      sh.suspected_merges.push_back({o.id, "fit residual " + std::to_string(f.residual_m) +
                                               " m: the cluster may hold more than one object"});
    }
    sh.objects.push_back(o);
  }
  sh.members = std::move(objects);
  return sh;
}

void makeSceneValid(Shapes& sh, const world_model::Table& table) {
  auto stacked = [](const world_model::MovableObject& a, const world_model::MovableObject& b) {
    return a.support_id == b.id || b.support_id == a.id;
  };
  auto shrink = [](world_model::MovableObject& o, double f) {
    if (o.shape.type == world_model::ShapeType::Cylinder) {
      o.shape.radius_m *= f;
    } else {
      o.shape.size_x_m *= f;
      o.shape.size_y_m *= f;
    }
  };
  auto& objs = sh.objects;
  for (int pass = 0; pass < 30; ++pass) {
    bool changed = false;
    for (std::size_t a = 0; a < objs.size(); ++a)
      for (std::size_t b = a + 1; b < objs.size(); ++b)
        if (!stacked(objs[a], objs[b]) && world_model::footprintClearance(objs[a], objs[b]) < 0.0005) {
          shrink(objs[a], 0.95);
          shrink(objs[b], 0.95);
          changed = true;
        }
    for (auto& o : objs) {
      const double m = world_model::supportMargin(table, o);
      if (m >= 0.0005) continue;
      const Vec3 c = o.X_WO.translation();
      const Vec2 in = -Vec2(c.x(), c.y()).normalized();
      o.X_WO.translation() += Vec3(in.x(), in.y(), 0) * std::min(0.01, 0.0005 - m);
      if (pass > 5) shrink(o, 0.95);
      changed = true;
    }
    if (!changed) break;
  }
}

// The robot's base: on the floor, robot_standoff_m outside the table edge nearest the camera,
// facing the table.
world_model::RobotPlacement placeRobotBase(const world_model::Table& table, const Vec3& sensor_W,
                                           const PerceptionConfig& cfg) {
  world_model::RobotPlacement robot;
  const double L = table.length_m / 2, Wd = table.width_m / 2;
  struct Edge { Vec2 a, b, out; };
  const Edge es[4] = {{{-L, -Wd}, {L, -Wd}, {0, -1}}, {{L, Wd}, {-L, Wd}, {0, 1}},
                      {{L, -Wd}, {L, Wd}, {1, 0}}, {{-L, Wd}, {-L, -Wd}, {-1, 0}}};
  const Vec2 s(sensor_W.x(), sensor_W.y());
  double best_d = 1e300;
  for (const auto& e : es) {
    const Vec2 ab = e.b - e.a;
    const double t = std::clamp((s - e.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Vec2 foot = e.a + t * ab;
    const double d = (s - foot).norm() - 1e-9 * (e.out.y() < 0 ? 1 : 0);
    if (d < best_d) {
      best_d = d;
      const Vec2 base = foot + cfg.robot_standoff_m * e.out;
      robot.base = Pose2D{base.x(), base.y(), std::atan2(-e.out.y(), -e.out.x())};
      robot.torso_lift_m = world_model::workingTorsoLift(table);
    }
  }
  return robot;
}

}  // namespace octoclear::perception::detail
