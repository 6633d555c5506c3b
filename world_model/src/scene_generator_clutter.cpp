// The dense-clutter generator: objects touching, stacked and hiding each other, for scoring
// perception where real clutter is hard (see docs/scenes.md, "Why `clutter`").
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/footprint.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear/world_model/scene_io.h"
#include "random.h"
#include "scene_generator_draw.h"

namespace octoclear::world_model {
namespace {

using detail::roundTo;

// Touching neighbours stand this far apart (footprint to footprint), metres: below the Kinect
// noise at the table's range, so the sensor sees them in contact.
constexpr double kContactMinGap_m = 0.0005;
constexpr double kContactMaxGap_m = 0.002;
// A support carries one object at most, is at most this tall and at least this wide relative
// to what rests on it (footprint radii), so a stack stays in view and stands.
constexpr double kSupportMaxHeight_m = 0.15;
constexpr double kSupportMinWidthRatio = 0.8;

// Radius of the largest circle about the shape's axis inside its footprint.
double inscribedRadius(const Shape& s) {
  return s.type == ShapeType::Cylinder ? s.radius_m : 0.5 * std::min(s.size_x_m, s.size_y_m);
}

enum class Placement { Free, Touching, Stacked };

}  // namespace

GeneratorConfig clutterPreset() {
  // Household cylinders and boxes packed on the `paper` table as in a kitchen's clutter: about
  // half touch a neighbour, one in six rests on another (a box on a box, a can on a tin), and
  // the rest stand 1 cm apart, so many hide part of the ones behind them.
  GeneratorConfig c = generatorPreset("default");
  c.preset = "clutter";
  c.objects = 30;
  c.table.length_m = 1.2;
  c.table.width_m = 0.7;
  c.min_gap_m = 0.01;
  c.touching_fraction = 0.45;
  c.stacked_fraction = 0.15;
  return c;
}

namespace {

void checkClutterConfig(const GeneratorConfig& c) {
  const double kinds = c.touching_fraction + c.stacked_fraction;
  if (!(c.touching_fraction >= 0.0) || !(c.stacked_fraction >= 0.0) || !(kinds <= 1.0))
    throw Error("generator config: touching_fraction and stacked_fraction must be >= 0 with a sum <= 1, got " +
                std::to_string(c.touching_fraction) + " and " + std::to_string(c.stacked_fraction));
  if (c.target_id && (*c.target_id < 0 || *c.target_id >= c.objects))
    throw Error("generator config: target id " + std::to_string(*c.target_id) + " is not an object of this scene (ids 0.." +
                std::to_string(c.objects - 1) + ")");
}

/// Places the objects of a clutter scene one after the other, each as a stacked, touching or
/// free object, on the scene that holds the ones placed before it.
class ClutterPlacer {
 public:
  ClutterPlacer(const GeneratorConfig& c, Scene& scene)
      : c_(c), scene_(scene), rng_(c.seed), hx_(0.5 * c.table.length_m - c.edge_margin_m),
        hy_(0.5 * c.table.width_m - c.edge_margin_m) {}

  /// Draws object `id` and places it; throws when no attempt fits it.
  void place(int id) {
    MovableObject o;
    o.id = id;
    o.name = "object" + std::to_string(id);
    o.shape = detail::drawShape(c_, rng_);
    o.color = detail::kHouseholdPalette[rng_.below(detail::kHouseholdPalette.size())];
    const double u = rng_.uniform();
    const Placement wanted = u < c_.stacked_fraction ? Placement::Stacked
                             : u < c_.touching_fraction + c_.stacked_fraction ? Placement::Touching
                                                                              : Placement::Free;
    std::vector<int> on_table, supports;
    for (const auto& other : scene_.objects) {
      if (other.support_id) continue;
      on_table.push_back(other.id);
      if (!carries_[static_cast<std::size_t>(other.id)] && other.shape.height_m <= kSupportMaxHeight_m &&
          other.shape.footprintRadius() >= kSupportMinWidthRatio * o.shape.footprintRadius())
        supports.push_back(other.id);
    }
    bool placed = false;
    for (int attempt = 0; attempt < c_.max_attempts_per_object && !placed; ++attempt) {
      // The wanted kind for the first half of the attempts, then anywhere free.
      Placement kind = attempt < c_.max_attempts_per_object / 2 ? wanted : Placement::Free;
      if (kind == Placement::Stacked && supports.empty()) kind = Placement::Touching;
      if (kind == Placement::Touching && on_table.empty()) kind = Placement::Free;
      const double yaw = o.shape.type == ShapeType::Box ? roundTo(rng_.uniform(-M_PI, M_PI), 0.001) : 0.0;
      o.support_id.reset();
      if (kind == Placement::Stacked)
        placed = stack(o, supports, yaw);
      else if (kind == Placement::Touching)
        placed = touch(o, on_table, yaw);
      else
        placed = standFree(o, yaw);
    }
    if (!placed)
      throw Error("cannot fit " + std::to_string(c_.objects) + " clutter objects on the " +
                  std::to_string(c_.table.length_m) + " x " + std::to_string(c_.table.width_m) + " m table: only " +
                  std::to_string(id) + " fitted; ask for fewer objects or another seed");
    if (o.support_id) carries_[static_cast<std::size_t>(*o.support_id)] = true;
    carries_.push_back(false);
    scene_.objects.push_back(o);
  }

  /// Per object: something rests on it.
  const std::vector<bool>& carries() const { return carries_; }

 private:
  // Clear of every object but `except` (-1: none) by at least `gap_m`, and on the table.
  bool fits(const MovableObject& o, int except, double gap_m) const {
    if (supportMargin(c_.table, o) < c_.edge_margin_m - 1e-9) return false;
    return std::all_of(scene_.objects.begin(), scene_.objects.end(), [&](const MovableObject& other) {
      return other.id == except || footprintClearance(o, other) >= gap_m;
    });
  }

  // On top of one of `supports`.
  bool stack(MovableObject& o, const std::vector<int>& supports, double yaw) {
    const MovableObject& s = scene_.objects[static_cast<std::size_t>(supports[rng_.below(supports.size())])];
    // Its axis within half the support's inscribed radius of the support's: it stands.
    const double r = 0.5 * inscribedRadius(s.shape) * std::sqrt(rng_.uniform());
    const double phi = rng_.uniform(-M_PI, M_PI);
    const Vec3 c_s = s.X_WO.translation();
    const double top = c_s.z() + 0.5 * s.shape.height_m;
    o.X_WO = poseFromXYZYaw(roundTo(c_s.x() + r * std::cos(phi), 1e-4), roundTo(c_s.y() + r * std::sin(phi), 1e-4),
                            top + 0.5 * o.shape.height_m, yaw);
    o.support_id = s.id;
    return fits(o, s.id, 0.0);
  }

  // On the table, touching one of the objects `on_table`.
  bool touch(MovableObject& o, const std::vector<int>& on_table, double yaw) {
    const MovableObject& n = scene_.objects[static_cast<std::size_t>(on_table[rng_.below(on_table.size())])];
    const double phi = rng_.uniform(-M_PI, M_PI);
    const double gap = rng_.uniform(kContactMinGap_m, kContactMaxGap_m);
    const Vec3 c_n = n.X_WO.translation();
    auto at = [&](double d) {
      MovableObject t = o;
      t.X_WO = poseFromXYZYaw(roundTo(c_n.x() + d * std::cos(phi), 1e-4), roundTo(c_n.y() + d * std::sin(phi), 1e-4),
                              0.5 * o.shape.height_m, yaw);
      return t;
    };
    // The clearance grows with the distance along the ray once the footprints part, so
    // bisect for the first distance that leaves `gap`.
    double lo = 0.0, hi = n.shape.footprintRadius() + o.shape.footprintRadius() + kContactMaxGap_m;
    for (int k = 0; k < 40; ++k) {
      const double mid = 0.5 * (lo + hi);
      (footprintClearance(at(mid), n) >= gap ? hi : lo) = mid;
    }
    const MovableObject t = at(hi);
    const double cl = footprintClearance(t, n);
    o.X_WO = t.X_WO;
    return cl >= 0.0 && cl <= kContactMaxGap_m + 2e-4 && fits(o, -1, 0.0);
  }

  // Anywhere on the table, at least min_gap_m from every other object.
  bool standFree(MovableObject& o, double yaw) {
    double ex = o.shape.radius_m, ey = o.shape.radius_m;
    if (o.shape.type == ShapeType::Box) {
      ex = 0.5 * (std::abs(std::cos(yaw)) * o.shape.size_x_m + std::abs(std::sin(yaw)) * o.shape.size_y_m);
      ey = 0.5 * (std::abs(std::sin(yaw)) * o.shape.size_x_m + std::abs(std::cos(yaw)) * o.shape.size_y_m);
    }
    if (ex > hx_ || ey > hy_) return false;
    o.X_WO = poseFromXYZYaw(roundTo(rng_.uniform(-(hx_ - ex), hx_ - ex), 1e-4),
                            roundTo(rng_.uniform(-(hy_ - ey), hy_ - ey), 1e-4), 0.5 * o.shape.height_m, yaw);
    return fits(o, -1, c_.min_gap_m);
  }

  const GeneratorConfig& c_;
  Scene& scene_;
  detail::Rng rng_;
  const double hx_, hy_;
  std::vector<bool> carries_;
};

/// The target when none is given: from its own stream, among the objects in the far half that
/// nothing rests on.
int autoTarget(const GeneratorConfig& c, const Scene& scene, const std::vector<bool>& carries) {
  detail::Rng target_rng(c.seed ^ 0x7461726765742121ull);
  std::vector<int> free_top, far;
  for (const auto& o : scene.objects)
    if (!carries[static_cast<std::size_t>(o.id)]) {
      free_top.push_back(o.id);
      if (o.X_WO.translation().y() >= 0.0) far.push_back(o.id);
    }
  const std::vector<int>& pool = far.empty() ? free_top : far;
  return pool[target_rng.below(pool.size())];
}

}  // namespace

Scene generateClutterScene(const GeneratorConfig& c) {
  checkClutterConfig(c);
  // The empty scene: the table, the robot, the camera and the generator's record, with every
  // other field of the config checked.
  GeneratorConfig empty = c;
  empty.objects = 0;
  empty.target_id.reset();
  empty.touching_fraction = 0.0;
  empty.stacked_fraction = 0.0;
  Scene scene = generateScene(empty);
  scene.generator->requested_objects = c.objects;
  scene.generator->target_choice = c.target_id ? "given" : "auto";

  ClutterPlacer placer(c, scene);
  for (int id = 0; id < c.objects; ++id) placer.place(id);
  if (c.target_id)
    scene.target_id = *c.target_id;
  else if (!scene.objects.empty())
    scene.target_id = autoTarget(c, scene, placer.carries());
  validateScene(scene, "generated scene");  // a bug if it throws: the generator keeps these rules
  return scene;
}

}  // namespace octoclear::world_model
