#include "octoclear/world_model/scene_generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/footprint.h"
#include "octoclear/world_model/scene_io.h"
#include "random.h"
#include "scene_generator_draw.h"

namespace octoclear::world_model {
namespace {

using detail::roundTo;

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

void checkRange(const SizeRange& r, const char* name) {
  if (!(r.min_m > 0.0) || !(r.max_m >= r.min_m) || !std::isfinite(r.max_m))
    throw Error(std::string("generator config: ") + name + " must satisfy 0 < min <= max, got [" + num(r.min_m) +
                ", " + num(r.max_m) + "]");
}

void checkConfig(const GeneratorConfig& c) {
  if (c.objects < 0 || c.objects > 10000)
    throw Error("generator config: objects must be in [0, 10000], got " + std::to_string(c.objects));
  if (c.shapes.empty()) throw Error("generator config: shapes must name at least one shape (cylinder, box)");
  if (!(c.table.length_m > 0.0) || !(c.table.width_m > 0.0) || !(c.table.height_m > 0.0) || !(c.table.thickness_m > 0.0))
    throw Error("generator config: the table's length, width, height and thickness must be > 0");
  if (!c.table.support_polygon_W.empty())
    throw Error("generator config: the generator places on the table rectangle; leave support_polygon_W empty");
  if (!(c.min_gap_m >= 0.0) || !std::isfinite(c.min_gap_m))
    throw Error("generator config: min_gap_m must be >= 0 metres, got " + num(c.min_gap_m));
  if (!(c.edge_margin_m >= 0.0) || !std::isfinite(c.edge_margin_m))
    throw Error("generator config: edge_margin_m must be >= 0 metres, got " + num(c.edge_margin_m));
  checkRange(c.cylinder_radius_m, "cylinder_radius_m");
  checkRange(c.cylinder_height_m, "cylinder_height_m");
  checkRange(c.box_size_x_m, "box_size_x_m");
  checkRange(c.box_size_y_m, "box_size_y_m");
  checkRange(c.box_height_m, "box_height_m");
  if (c.max_attempts_per_object < 1)
    throw Error("generator config: max_attempts_per_object must be >= 1, got " + std::to_string(c.max_attempts_per_object));
  if (c.target_id && (*c.target_id < 0 || *c.target_id >= c.objects))
    throw Error("generator config: target id " + std::to_string(*c.target_id) + " is not an object of this scene (ids 0.." +
                std::to_string(c.objects - 1) + ")");
  if (!(c.robot_standoff_m > 0.0)) throw Error("generator config: robot_standoff_m must be > 0 metres");
  if (c.auto_target_min_corridor_objects < 0)
    throw Error("generator config: auto_target_min_corridor_objects must be >= 0, got " +
                std::to_string(c.auto_target_min_corridor_objects));
  if ((c.auto_target_min_corridor_objects > 0 || c.auto_target_most_blocked) && c.auto_target_approach_yaws_rad.empty())
    throw Error("generator config: auto_target_approach_yaws_rad must name at least one direction when "
                "auto_target_min_corridor_objects > 0 or auto_target_most_blocked is set");
  for (double yaw : c.auto_target_approach_yaws_rad)
    if (!std::isfinite(yaw)) throw Error("generator config: auto_target_approach_yaws_rad must be finite");
  if (!(c.auto_target_corridor_margin_m >= 0.0) || !std::isfinite(c.auto_target_corridor_margin_m))
    throw Error("generator config: auto_target_corridor_margin_m must be >= 0 metres, got " +
                num(c.auto_target_corridor_margin_m));
  if (!(c.auto_target_min_y_fraction <= c.auto_target_max_y_fraction))
    throw Error("generator config: auto_target_min_y_fraction (" + num(c.auto_target_min_y_fraction) +
                ") must not exceed auto_target_max_y_fraction (" + num(c.auto_target_max_y_fraction) + ")");
}

}  // namespace

Shape detail::drawShape(const GeneratorConfig& c, detail::Rng& rng) {
  const ShapeType type = c.shapes[rng.below(c.shapes.size())];
  auto draw = [&](const SizeRange& r) { return std::max(0.001, roundTo(rng.uniform(r.min_m, r.max_m), 0.001)); };
  if (type == ShapeType::Cylinder) {
    const double radius = draw(c.cylinder_radius_m);
    return Shape::cylinder(radius, draw(c.cylinder_height_m));
  }
  double sx = draw(c.box_size_x_m);
  double sy = draw(c.box_size_y_m);
  if (sy > sx) std::swap(sx, sy);
  return Shape::box(sx, sy, draw(c.box_height_m));
}

std::vector<std::string> generatorPresetNames() { return {"default", "paper", "paper-counter", "table1", "clutter"}; }

GeneratorConfig generatorPreset(const std::string& name) {
  GeneratorConfig c;
  c.preset = name;
  if (name == "default") {
    // A kitchen table with a mix of household items.
    c.objects = 25;
    c.shapes = {ShapeType::Cylinder, ShapeType::Box};
    c.table.length_m = 1.6;
    c.table.width_m = 0.9;
    c.table.height_m = 0.74;
    c.table.thickness_m = 0.04;
    c.min_gap_m = 0.02;
    return c;
  }
  if (name == "paper") {
    // The paper's experiment: a PR2-like robot at one long side of a table with 15 to 40
    // household cylinders (cans, cups, bottles: 6-8 cm across, within a PR2 gripper's 9 cm
    // opening). 1.2 x 0.7 m keeps the far half within a side reach after small base moves;
    // at 40 objects the footprints (with the 2 cm gap) cover about 40 % of the usable area,
    // so a straight approach from the robot's side to a far target is usually blocked (see
    // docs/scenes.md for the measured fraction).
    c.objects = 40;
    c.shapes = {ShapeType::Cylinder};
    c.table.length_m = 1.2;
    c.table.width_m = 0.7;
    c.table.height_m = 0.74;
    c.table.thickness_m = 0.04;
    c.min_gap_m = 0.02;
    c.cylinder_radius_m = {0.03, 0.04};
    c.cylinder_height_m = {0.10, 0.22};
    return c;
  }
  if (name == "paper-counter") {
    // The paper's cylinders on a kitchen counter: 1.6 x 0.5 m against the wall behind it, so
    // the robot reaches it from the front and the two ends only (its side reach covers about
    // 0.4 m of the depth from the front). The target stands 0.20-0.35 m behind the front
    // edge: within reach, with clutter in front of it. Most paths then cross the front strip,
    // which is also where the obstacles can go ("clearance locations become very limited",
    // as the paper says of its crowded tables). 1.6 x 0.5 m holds 40 objects at about the
    // `paper` table's density (see docs/scenes.md).
    c = generatorPreset("paper");
    c.preset = name;
    c.table.length_m = 1.6;
    c.table.width_m = 0.5;
    c.table.walls = {TableEdge::PlusY};
    c.auto_target_min_y_fraction = -0.2;  // 0.20 m behind the front edge
    c.auto_target_max_y_fraction = 0.4;   // 0.35 m behind the front edge
    return c;
  }
  if (name == "table1") {
    // The paper's Table 1 setup (its Fig. 12): the PR2-like robot works from one long side of
    // a free-standing table and moves its base along that side only (Table::base_edges), so
    // every path to the target crosses the clutter in front of it. The table is as deep as
    // that side's reach plus a strip behind; the target is the most blocked object 0.20-0.38 m
    // behind the front edge: drawn among those whose least blocked side-grasp approach from the
    // -y half-plane (-120 and -60 degrees, the grasps at 6 rotations) has the most objects in
    // its corridor (see docs/scenes.md for the numbers and the calibration).
    c = generatorPreset("paper");
    c.preset = name;
    c.table.base_edges = {TableEdge::MinusY};
    c.table.length_m = 1.2;
    c.table.width_m = 0.6;
    c.auto_target_min_y_fraction = -0.10 / 0.3;  // 0.20 m behind the front edge
    c.auto_target_max_y_fraction = 0.08 / 0.3;   // 0.38 m behind the front edge
    c.auto_target_most_blocked = true;
    c.auto_target_approach_yaws_rad = {-2.0 * M_PI / 3.0, -M_PI / 3.0};
    c.auto_target_corridor_margin_m = 0.06;
    return c;
  }
  if (name == "clutter") return clutterPreset();
  std::string known;
  for (const auto& n : generatorPresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown scene preset '" + name + "' (known presets: " + known + ")");
}

Scene generateScene(const GeneratorConfig& c) {
  if (!(c.touching_fraction == 0.0 && c.stacked_fraction == 0.0)) return generateClutterScene(c);
  checkConfig(c);
  Scene scene;
  scene.table = c.table;
  scene.robot = defaultRobotPlacement(c.table, c.robot_standoff_m);
  Camera cam = c.camera;
  cam.X_WC = headCameraPose(c.table, scene.robot);
  scene.camera = cam;

  detail::Rng rng(c.seed);
  const double hx = 0.5 * c.table.length_m - c.edge_margin_m;
  const double hy = 0.5 * c.table.width_m - c.edge_margin_m;
  for (int id = 0; id < c.objects; ++id) {
    MovableObject o;
    o.id = id;
    o.name = "object" + std::to_string(id);
    o.shape = detail::drawShape(c, rng);
    o.color = detail::kHouseholdPalette[rng.below(detail::kHouseholdPalette.size())];
    bool placed = false;
    for (int attempt = 0; attempt < c.max_attempts_per_object && !placed; ++attempt) {
      double yaw = 0.0, ex = o.shape.radius_m, ey = o.shape.radius_m;
      if (o.shape.type == ShapeType::Box) {
        yaw = roundTo(rng.uniform(-M_PI, M_PI), 0.001);
        ex = 0.5 * (std::abs(std::cos(yaw)) * o.shape.size_x_m + std::abs(std::sin(yaw)) * o.shape.size_y_m);
        ey = 0.5 * (std::abs(std::sin(yaw)) * o.shape.size_x_m + std::abs(std::cos(yaw)) * o.shape.size_y_m);
      }
      if (ex > hx || ey > hy) continue;  // this object does not fit the table at this yaw
      const double x = roundTo(rng.uniform(-(hx - ex), hx - ex), 1e-4);
      const double y = roundTo(rng.uniform(-(hy - ey), hy - ey), 1e-4);
      o.X_WO = poseFromXYZYaw(x, y, 0.5 * o.shape.height_m, yaw);
      if (supportMargin(c.table, o) < c.edge_margin_m - 1e-9) continue;  // rounding pushed it out
      placed = std::all_of(scene.objects.begin(), scene.objects.end(), [&](const MovableObject& other) {
        return footprintClearance(o, other) >= c.min_gap_m;
      });
    }
    if (!placed)
      throw Error("cannot fit " + std::to_string(c.objects) + " objects on the " + num(c.table.length_m) + " x " +
                  num(c.table.width_m) + " m table with a gap of " + num(c.min_gap_m) + " m: only " + std::to_string(id) +
                  " fitted (object " + std::to_string(id) + " found no free place in " +
                  std::to_string(c.max_attempts_per_object) +
                  " attempts); ask for fewer objects, a smaller gap, or another seed");
    scene.objects.push_back(o);
  }

  if (c.target_id) {
    scene.target_id = *c.target_id;
  } else if (!scene.objects.empty()) {
    // The target is drawn from its own stream, so it does not shift the placements.
    detail::Rng target_rng(c.seed ^ 0x7461726765742121ull);
    std::vector<int> far;
    for (const auto& o : scene.objects)
      if (o.X_WO.translation().y() >= c.auto_target_min_y_fraction * 0.5 * c.table.width_m &&
          o.X_WO.translation().y() <= c.auto_target_max_y_fraction * 0.5 * c.table.width_m)
        far.push_back(o.id);
    if (far.empty())
      for (const auto& o : scene.objects) far.push_back(o.id);
    if (c.auto_target_min_corridor_objects > 0 || c.auto_target_most_blocked) {
      // Objects in the straight corridor of each approach direction to a candidate (as wide as
      // the candidate plus the margin per side); a candidate counts by its least blocked one.
      auto corridor = [&](int id) {
        const MovableObject& t = scene.objects[static_cast<std::size_t>(id)];
        const double half_band = t.shape.footprintRadius() + c.auto_target_corridor_margin_m;
        int least = -1;
        for (double yaw : c.auto_target_approach_yaws_rad) {
          const double dx = std::cos(yaw), dy = std::sin(yaw);  // from the candidate towards the hand
          int n = 0;
          for (const auto& o : scene.objects) {
            if (o.id == id) continue;
            const Vec3 r = o.X_WO.translation() - t.X_WO.translation();
            const double along = r.x() * dx + r.y() * dy;
            const double across = std::abs(r.x() * dy - r.y() * dx);
            if (along > 0.0 && across < half_band + o.shape.footprintRadius()) ++n;
          }
          least = least < 0 ? n : std::min(least, n);
        }
        return std::max(least, 0);
      };
      std::vector<int> counts;
      for (int id : far) counts.push_back(corridor(id));
      const int best = *std::max_element(counts.begin(), counts.end());
      const int need = c.auto_target_most_blocked ? best : std::min(best, c.auto_target_min_corridor_objects);
      std::vector<int> kept;
      for (std::size_t i = 0; i < far.size(); ++i)
        if (counts[i] >= need) kept.push_back(far[i]);
      far = kept;
    }
    scene.target_id = far[target_rng.below(far.size())];
  }

  GeneratorInfo info;
  info.preset = c.preset;
  info.seed = c.seed;
  info.requested_objects = c.objects;
  info.min_gap_m = c.min_gap_m;
  for (ShapeType t : c.shapes) info.shapes.push_back(shapeTypeName(t));
  info.target_choice = c.target_id ? "given" : "auto";
  scene.generator = info;

  validateScene(scene, "generated scene");  // a bug if it throws: the generator keeps these rules
  return scene;
}

}  // namespace octoclear::world_model
