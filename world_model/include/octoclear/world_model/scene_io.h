#pragma once
/// The JSON form of a Scene ("format": "octoclear.scene/1"): load, save and validate.
/// Every error names the file, the object (by id) and the field, and says what was expected.
/// Saving then loading gives back exactly the same Scene (doubles are written round-trip).
#include <filesystem>
#include <string>

#include "octoclear/world_model/scene.h"

namespace octoclear::world_model {

/// Checks the geometric rules: positive dimensions, unique ids >= 0, every object upright and
/// wholly on the table's support region, no two objects overlapping. `source` names the file
/// (or "scene") in the messages. Throws octoclear::Error on the first violation.
void validateScene(const Scene& scene, const std::string& source = "scene");

/// Parses and validates the JSON text of a scene. Unknown or missing fields, wrong types and a
/// wrong "format" are errors. Throws octoclear::Error.
Scene sceneFromJson(const std::string& text, const std::string& source = "scene");

/// The JSON text of a scene (stable key order, 2-space indent, round-trip doubles).
std::string sceneToJson(const Scene& scene);

/// Reads and validates `path`. Throws octoclear::Error naming the file.
Scene loadScene(const std::filesystem::path& path);

/// Writes `path` atomically. Throws octoclear::Error.
void saveScene(const std::filesystem::path& path, const Scene& scene);

}  // namespace octoclear::world_model
