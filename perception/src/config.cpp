#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "octoclear/perception/perception.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/file_guard.h"
#include "octoclear/world_model/error.h"
#include "json_field.h"

namespace octoclear::perception {
namespace {

using json_field::Field;
using Setter = std::function<void(PerceptionConfig&, const Field&)>;

Setter num(double PerceptionConfig::*f) {
  return [f](PerceptionConfig& c, const Field& v) { c.*f = v.number(); };
}
Setter integer(int PerceptionConfig::*f) {
  return [f](PerceptionConfig& c, const Field& v) { c.*f = v.integer<int>(); };
}
Setter boolean(bool PerceptionConfig::*f) {
  return [f](PerceptionConfig& c, const Field& v) { c.*f = v.boolean(); };
}
Setter vec(std::optional<Vec3> PerceptionConfig::*f) {
  return [f](PerceptionConfig& c, const Field& v) {
    if (v.isNull()) {
      c.*f = std::nullopt;
      return;
    }
    const auto& j = v.json();
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
      v.expected("[x, y, z] (metres) or null");
    c.*f = Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  };
}

const std::map<std::string, Setter>& fields() {
  static const std::map<std::string, Setter> f = {
      {"min_range_m", num(&PerceptionConfig::min_range_m)},
      {"max_range_m", num(&PerceptionConfig::max_range_m)},
      {"sensor_origin_S", vec(&PerceptionConfig::sensor_origin_S)},
      {"max_points", [](PerceptionConfig& c, const Field& v) { c.max_points = v.unsignedInteger(); }},
      {"plane_sample_leaf_m", num(&PerceptionConfig::plane_sample_leaf_m)},
      {"plane_distance_m", num(&PerceptionConfig::plane_distance_m)},
      {"plane_max_candidates", integer(&PerceptionConfig::plane_max_candidates)},
      {"plane_min_fraction", num(&PerceptionConfig::plane_min_fraction)},
      {"ransac_iterations", integer(&PerceptionConfig::ransac_iterations)},
      {"ransac_seed", [](PerceptionConfig& c, const Field& v) {
         c.ransac_seed = static_cast<unsigned>(v.integer(0, std::numeric_limits<unsigned>::max()));
       }},
      {"up_hint_S", vec(&PerceptionConfig::up_hint_S)},
      {"up_hint_max_angle_deg", num(&PerceptionConfig::up_hint_max_angle_deg)},
      {"table_inlier_m", num(&PerceptionConfig::table_inlier_m)},
      {"table_default_height_m", num(&PerceptionConfig::table_default_height_m)},
      {"floor_min_drop_m", num(&PerceptionConfig::floor_min_drop_m)},
      {"floor_max_drop_m", num(&PerceptionConfig::floor_max_drop_m)},
      {"object_min_height_m", num(&PerceptionConfig::object_min_height_m)},
      {"object_max_height_m", num(&PerceptionConfig::object_max_height_m)},
      {"hull_margin_m", num(&PerceptionConfig::hull_margin_m)},
      {"neighbour_distance_m", num(&PerceptionConfig::neighbour_distance_m)},
      {"neighbour_distance_per_m2", num(&PerceptionConfig::neighbour_distance_per_m2)},
      {"smooth_angle_deg", num(&PerceptionConfig::smooth_angle_deg)},
      {"convex_tolerance_deg", num(&PerceptionConfig::convex_tolerance_deg)},
      {"min_patch_points", integer(&PerceptionConfig::min_patch_points)},
      {"min_junction_edges", integer(&PerceptionConfig::min_junction_edges)},
      {"max_curvature", num(&PerceptionConfig::max_curvature)},
      {"junction_depth", integer(&PerceptionConfig::junction_depth)},
      {"attach_max_points", integer(&PerceptionConfig::attach_max_points)},
      {"attach_distance_m", num(&PerceptionConfig::attach_distance_m)},
      {"attach_min_lift_m", num(&PerceptionConfig::attach_min_lift_m)},
      {"attach_lifted_max_points", integer(&PerceptionConfig::attach_lifted_max_points)},
      {"part_max_points", integer(&PerceptionConfig::part_max_points)},
      {"part_max_width_m", num(&PerceptionConfig::part_max_width_m)},
      {"part_max_extent_m", num(&PerceptionConfig::part_max_extent_m)},
      {"part_touch_distance_m", num(&PerceptionConfig::part_touch_distance_m)},
      {"part_footprint_margin_m", num(&PerceptionConfig::part_footprint_margin_m)},
      {"wall_max_tilt_deg", num(&PerceptionConfig::wall_max_tilt_deg)},
      {"wall_max_offset_m", num(&PerceptionConfig::wall_max_offset_m)},
      {"wall_min_coverage", num(&PerceptionConfig::wall_min_coverage)},
      {"wall_min_height_m", num(&PerceptionConfig::wall_min_height_m)},
      {"inside_wall_max_residual_m", num(&PerceptionConfig::inside_wall_max_residual_m)},
      {"inside_wall_top_tolerance_m", num(&PerceptionConfig::inside_wall_top_tolerance_m)},
      {"rim_max_residual_m", num(&PerceptionConfig::rim_max_residual_m)},
      {"rim_band_m", num(&PerceptionConfig::rim_band_m)},
      {"stack_min_lift_m", num(&PerceptionConfig::stack_min_lift_m)},
      {"stack_top_tolerance_m", num(&PerceptionConfig::stack_top_tolerance_m)},
      {"stack_contact_m", num(&PerceptionConfig::stack_contact_m)},
      {"stack_split_min_step_m", num(&PerceptionConfig::stack_split_min_step_m)},
      {"neighbour_split_min_extent_m", num(&PerceptionConfig::neighbour_split_min_extent_m)},
      {"front_notch_min_depth_m", num(&PerceptionConfig::front_notch_min_depth_m)},
      {"stack_depth_step_m", num(&PerceptionConfig::stack_depth_step_m)},
      {"min_object_points", integer(&PerceptionConfig::min_object_points)},
      {"normal_window_px", integer(&PerceptionConfig::normal_window_px)},
      {"normal_knn", integer(&PerceptionConfig::normal_knn)},
      {"color_max_distance", num(&PerceptionConfig::color_max_distance)},
      {"default_box_depth_m", num(&PerceptionConfig::default_box_depth_m)},
      {"max_cylinder_radius_m", num(&PerceptionConfig::max_cylinder_radius_m)},
      {"cylinder_preference", num(&PerceptionConfig::cylinder_preference)},
      {"map_resolution_m", num(&PerceptionConfig::map_resolution_m)},
      {"map_margin_m", num(&PerceptionConfig::map_margin_m)},
      {"fill_object_volumes", boolean(&PerceptionConfig::fill_object_volumes)},
      {"strict_convexity", boolean(&PerceptionConfig::strict_convexity)},
      {"handle_lift_evidence", boolean(&PerceptionConfig::handle_lift_evidence)},
      {"robot_standoff_m", num(&PerceptionConfig::robot_standoff_m)},
  };
  return f;
}

/// The checks of validateConfig, with messages naming `source`.
class Checks {
 public:
  explicit Checks(std::string source) : source_(std::move(source)) {}
  void operator()(bool ok, const std::string& field, double value, const std::string& expected) const {
    if (!ok) json_field::fail(source_, field, "expected " + expected + ", got " + json_field::formatNumber(value));
  }

 private:
  std::string source_;
};

void validateConfigOf(const PerceptionConfig& c, const std::string& source) {
  const Checks require(source);
  require(c.min_range_m >= 0, "min_range_m", c.min_range_m, ">= 0");
  require(c.max_range_m > c.min_range_m, "max_range_m", c.max_range_m, "> min_range_m");
  require(c.max_points > 0, "max_points", static_cast<double>(c.max_points), "> 0");
  require(c.plane_sample_leaf_m > 0.001 && c.plane_sample_leaf_m < 0.5, "plane_sample_leaf_m",
          c.plane_sample_leaf_m, "in (0.001, 0.5) m");
  require(c.plane_distance_m > 0, "plane_distance_m", c.plane_distance_m, "> 0 m");
  require(c.plane_max_candidates >= 1 && c.plane_max_candidates <= 50, "plane_max_candidates",
          c.plane_max_candidates, "in [1, 50]");
  require(c.plane_min_fraction > 0 && c.plane_min_fraction < 1, "plane_min_fraction",
          c.plane_min_fraction, "in (0, 1)");
  require(c.ransac_iterations >= 1, "ransac_iterations", c.ransac_iterations, ">= 1");
  require(c.up_hint_max_angle_deg > 0 && c.up_hint_max_angle_deg <= 90, "up_hint_max_angle_deg",
          c.up_hint_max_angle_deg, "in (0, 90] degrees");
  if (c.up_hint_S) require(c.up_hint_S->norm() > 1e-9, "up_hint_S", 0.0, "a non-zero vector");
  require(c.table_inlier_m > 0, "table_inlier_m", c.table_inlier_m, "> 0 m");
  require(c.table_default_height_m > 0, "table_default_height_m", c.table_default_height_m, "> 0 m");
  require(c.floor_max_drop_m > c.floor_min_drop_m, "floor_max_drop_m", c.floor_max_drop_m, "> floor_min_drop_m");
  require(c.object_min_height_m > 0, "object_min_height_m", c.object_min_height_m, "> 0 m");
  require(c.object_max_height_m > c.object_min_height_m, "object_max_height_m", c.object_max_height_m,
          "> object_min_height_m");
  require(c.neighbour_distance_m > 0, "neighbour_distance_m", c.neighbour_distance_m, "> 0 m");
  require(c.neighbour_distance_per_m2 >= 0, "neighbour_distance_per_m2", c.neighbour_distance_per_m2, ">= 0");
  require(c.smooth_angle_deg > 0 && c.smooth_angle_deg < 90, "smooth_angle_deg", c.smooth_angle_deg,
          "in (0, 90) degrees");
  require(c.convex_tolerance_deg >= 0 && c.convex_tolerance_deg < 90, "convex_tolerance_deg",
          c.convex_tolerance_deg, "in [0, 90) degrees");
  require(c.min_patch_points >= 1, "min_patch_points", c.min_patch_points, ">= 1");
  require(c.max_curvature > 0 && c.max_curvature <= 1.0 / 3.0, "max_curvature", c.max_curvature, "in (0, 1/3]");
  require(c.junction_depth >= 1 && c.junction_depth <= 20, "junction_depth", c.junction_depth, "in [1, 20]");
  require(c.min_junction_edges >= 1, "min_junction_edges", c.min_junction_edges, ">= 1");
  require(c.attach_max_points >= 0, "attach_max_points", c.attach_max_points, ">= 0 (0: off)");
  require(c.attach_lifted_max_points >= 0, "attach_lifted_max_points", c.attach_lifted_max_points, ">= 0");
  require(c.attach_min_lift_m >= 0, "attach_min_lift_m", c.attach_min_lift_m, ">= 0 m");
  require(c.attach_distance_m > 0, "attach_distance_m", c.attach_distance_m, "> 0 m");
  require(c.part_max_points >= 0, "part_max_points", c.part_max_points, ">= 0 (0: off)");
  require(c.part_max_width_m >= 0, "part_max_width_m", c.part_max_width_m, ">= 0 m");
  require(c.part_max_extent_m >= 0, "part_max_extent_m", c.part_max_extent_m, ">= 0 m");
  require(c.part_touch_distance_m > 0 && c.part_touch_distance_m <= 0.2, "part_touch_distance_m",
          c.part_touch_distance_m, "in (0, 0.2] m");
  require(c.part_footprint_margin_m >= 0, "part_footprint_margin_m", c.part_footprint_margin_m, ">= 0 m");
  require(c.wall_max_tilt_deg >= 0 && c.wall_max_tilt_deg < 45, "wall_max_tilt_deg", c.wall_max_tilt_deg, "in [0, 45) degrees");
  require(c.wall_max_offset_m >= 0, "wall_max_offset_m", c.wall_max_offset_m, ">= 0 m");
  require(c.wall_min_coverage >= 0 && c.wall_min_coverage <= 1, "wall_min_coverage", c.wall_min_coverage, "in [0, 1] (0: off)");
  require(c.wall_min_height_m >= 0, "wall_min_height_m", c.wall_min_height_m, ">= 0 m");
  require(c.inside_wall_max_residual_m >= 0, "inside_wall_max_residual_m", c.inside_wall_max_residual_m,
          ">= 0 m (0: off)");
  require(c.inside_wall_top_tolerance_m >= 0, "inside_wall_top_tolerance_m", c.inside_wall_top_tolerance_m, ">= 0 m");
  require(c.rim_max_residual_m >= 0, "rim_max_residual_m", c.rim_max_residual_m, ">= 0 m");
  require(c.rim_band_m > 0, "rim_band_m", c.rim_band_m, "> 0 m");
  require(c.stack_min_lift_m >= 0, "stack_min_lift_m", c.stack_min_lift_m, ">= 0 m");
  require(c.stack_top_tolerance_m > 0, "stack_top_tolerance_m", c.stack_top_tolerance_m, "> 0 m");
  require(c.stack_contact_m > 0, "stack_contact_m", c.stack_contact_m, "> 0 m");
  require(c.stack_split_min_step_m >= 0, "stack_split_min_step_m", c.stack_split_min_step_m, ">= 0 m (0: off)");
  require(c.neighbour_split_min_extent_m >= 0, "neighbour_split_min_extent_m", c.neighbour_split_min_extent_m,
          ">= 0 m (0: off)");
  require(c.stack_depth_step_m >= 0, "stack_depth_step_m", c.stack_depth_step_m, ">= 0 m (0: off)");
  require(c.front_notch_min_depth_m >= 0, "front_notch_min_depth_m", c.front_notch_min_depth_m, ">= 0 m (0: off)");
  require(c.min_object_points >= 1, "min_object_points", c.min_object_points, ">= 1");
  require(c.normal_window_px >= 1 && c.normal_window_px <= 10, "normal_window_px", c.normal_window_px, "in [1, 10]");
  require(c.normal_knn >= 4 && c.normal_knn <= 100, "normal_knn", c.normal_knn, "in [4, 100]");
  require(c.color_max_distance >= 0, "color_max_distance", c.color_max_distance, ">= 0 (0: off)");
  require(c.default_box_depth_m > 0, "default_box_depth_m", c.default_box_depth_m, "> 0 m");
  require(c.max_cylinder_radius_m > 0, "max_cylinder_radius_m", c.max_cylinder_radius_m, "> 0 m");
  require(c.cylinder_preference > 0, "cylinder_preference", c.cylinder_preference, "> 0");
  require(c.map_resolution_m >= 0.002 && c.map_resolution_m <= 0.5, "map_resolution_m", c.map_resolution_m,
          "in [0.002, 0.5] m");
  require(c.map_margin_m >= 0, "map_margin_m", c.map_margin_m, ">= 0 m");
  require(c.robot_standoff_m >= 0, "robot_standoff_m", c.robot_standoff_m, ">= 0 m");
}

}  // namespace

void validateConfig(const PerceptionConfig& c) { validateConfigOf(c, "perception config"); }

PerceptionConfig perceptionConfigFromJson(const std::string& text, const std::string& source) {
  const json_field::Json j = json_field::parse(text, source);
  json_field::Object o{Field(j, source)};
  PerceptionConfig c;
  const auto& f = fields();
  std::vector<std::string> known;
  for (const auto& [k, setter] : f) known.push_back(k);
  o.only(known);
  for (auto it = j.begin(); it != j.end(); ++it) f.at(it.key())(c, o.required(it.key()));
  validateConfigOf(c, source);
  return c;
}

PerceptionConfig loadPerceptionConfig(const std::filesystem::path& path) {
  return perceptionConfigFromJson(readFile(path), path.string());
}

}  // namespace octoclear::perception
