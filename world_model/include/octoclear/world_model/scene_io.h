#pragma once
/// The JSON form of a Scene ("format": "octoclear.scene/1"): load, save and validate.
/// Every error names the file, the object (by id) and the field, and says what was expected.
/// Saving then loading gives back exactly the same Scene (doubles are written round-trip).
#include <filesystem>
#include <string>

#include "octoclear/world_model/scene.h"

namespace octoclear::world_model {

/// Sizes a scene may have: they drive memory (rendered clouds, pictures), so they are bounded.
inline constexpr int kMaxCameraSidePx = 4096;         ///< camera width_px and height_px at most this
inline constexpr double kMaxSceneExtentM = 50.0;      ///< table sides, |robot base x, y| at most this, metres
inline constexpr std::size_t kMaxSceneObjects = 100000;  ///< objects in one scene at most this

/// Tolerances of validateScene. The defaults suit ground truth; perception's fitted scenes
/// may loosen them.
struct SceneValidationOptions {
  double overlap_tolerance_m = 1e-9;   ///< footprints may interpenetrate by at most this
  double support_tolerance_m = 1e-9;   ///< a footprint may stick out of the support region by this
  double resting_tolerance_m = 0.005;  ///< |bottom of the object - table top (z = 0)| at most this
  double upright_tolerance_rad = 1e-6; ///< angle between an object's axis and W's +z at most this
};

/// Checks the geometric rules: positive dimensions, unique ids >= 0, every object upright,
/// resting on the table top and wholly on the table's support region, no two objects
/// overlapping, a target id that names an object, a camera with positive intrinsics and
/// ranges, rotations that are rotations. `source` names the file (or "scene") in the
/// messages, which also name the object id and the JSON field. Throws octoclear::Error on the
/// first violation.
void validateScene(const Scene& scene, const std::string& source = "scene",
                   const SceneValidationOptions& options = {});

/// Checks what planning on the scene needs beyond validateScene: the robot's base stands
/// outside the table's rectangle. Throws octoclear::Error naming `source` and "robot.base".
void validateRobotPlacement(const Scene& scene, const std::string& source = "scene");

/// Parses and validates the JSON text of a scene. Unknown or missing fields, wrong types and a
/// wrong "format" are errors. Throws octoclear::Error.
Scene sceneFromJson(const std::string& text, const std::string& source = "scene",
                    const SceneValidationOptions& options = {});

/// The JSON text of a scene (stable key order, 2-space indent, round-trip doubles).
std::string sceneToJson(const Scene& scene);

/// Reads and validates `path`. Throws octoclear::Error naming the file.
Scene loadScene(const std::filesystem::path& path, const SceneValidationOptions& options = {});

/// Writes `path` atomically. Throws octoclear::Error.
void saveScene(const std::filesystem::path& path, const Scene& scene);

}  // namespace octoclear::world_model
