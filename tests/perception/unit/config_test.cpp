#include <gtest/gtest.h>

#include "octoclear/perception/perception.h"
#include "octoclear/world_model/error.h"

namespace octoclear::perception {
namespace {

std::string errorOf(const std::string& json) {
  try {
    perceptionConfigFromJson(json, "cfg.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PerceptionConfig, ReadsFieldsAndKeepsDefaultsForTheRest) {
  const auto c = perceptionConfigFromJson(
      R"({"map_resolution_m": 0.02, "sensor_origin_S": [0, 0, 1.5], "min_object_points": 100})");
  EXPECT_DOUBLE_EQ(c.map_resolution_m, 0.02);
  ASSERT_TRUE(c.sensor_origin_S.has_value());
  EXPECT_DOUBLE_EQ(c.sensor_origin_S->z(), 1.5);
  EXPECT_EQ(c.min_object_points, 100);
  EXPECT_DOUBLE_EQ(c.table_default_height_m, PerceptionConfig{}.table_default_height_m);
}

TEST(PerceptionConfig, ErrorsNameTheFileTheFieldAndTheValue) {
  EXPECT_NE(errorOf(R"({"map_resolution": 0.02})").find("field 'map_resolution': unknown field"), std::string::npos);
  EXPECT_NE(errorOf(R"({"map_resolution_m": "fine"})").find("field 'map_resolution_m': expected a number"),
            std::string::npos);
  const std::string range = errorOf(R"({"map_resolution_m": -1})");
  EXPECT_NE(range.find("cfg.json"), std::string::npos);
  EXPECT_NE(range.find("map_resolution_m"), std::string::npos);
  EXPECT_NE(errorOf(R"({"sensor_origin_S": [1, 2]})").find("expected [x, y, z]"), std::string::npos);
  EXPECT_NE(errorOf("{not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(errorOf(R"({"min_range_m": 3, "max_range_m": 2})").find("max_range_m"), std::string::npos);
}

TEST(PerceptionConfig, ObjectPartFieldsAreReadAndChecked) {
  const auto c = perceptionConfigFromJson(R"({"part_max_points": 0, "part_touch_distance_m": 0.05})");
  EXPECT_EQ(c.part_max_points, 0);
  EXPECT_DOUBLE_EQ(c.part_touch_distance_m, 0.05);
  EXPECT_DOUBLE_EQ(c.part_max_extent_m, PerceptionConfig{}.part_max_extent_m);
  EXPECT_NE(errorOf(R"({"part_touch_distance_m": 0})").find("part_touch_distance_m"), std::string::npos);
  EXPECT_NE(errorOf(R"({"part_max_points": -1})").find("part_max_points"), std::string::npos);
  EXPECT_NE(errorOf(R"({"part_footprint_margin_m": -0.1})").find("part_footprint_margin_m"), std::string::npos);
}

TEST(PerceptionConfig, DepthStepAndFrontNotchFieldsAreReadAndChecked) {
  const auto c = perceptionConfigFromJson(R"({"stack_depth_step_m": 0, "front_notch_min_depth_m": 0.02})");
  EXPECT_DOUBLE_EQ(c.stack_depth_step_m, 0.0);
  EXPECT_DOUBLE_EQ(c.front_notch_min_depth_m, 0.02);
  EXPECT_NE(errorOf(R"({"stack_depth_step_m": -0.001})").find("stack_depth_step_m"), std::string::npos);
  EXPECT_NE(errorOf(R"({"front_notch_min_depth_m": -1})").find("front_notch_min_depth_m"), std::string::npos);
}

}  // namespace
}  // namespace octoclear::perception
