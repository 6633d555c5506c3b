#pragma once
/// `octoclear run`: one cloud (or the embedded default scene) from perception to a validated
/// plan and its report (apps only).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/world_model/bag_io.h"
#include "run_pipeline.h"

namespace octoclear::apps {

/// The embedded default scene of `octoclear run` (and of scripts/demo.sh).
inline constexpr int kDefaultRunObjects = 25;
inline constexpr std::uint64_t kDefaultRunSeed = 3;

struct RunOptions {
  std::optional<std::filesystem::path> cloud;  ///< a recorded or generated cloud, or a bag
  /// Bags: the cloud topic (empty: the only one) and the message (by index or nearest stamp).
  world_model::BagCloudQuery bag_query;
  std::optional<std::filesystem::path> scene;  ///< a ground-truth scene.json (no perception)
  // The embedded default, used when neither cloud nor scene is given: a `paper` scene whose
  // target is blocked, so that the demo shows obstacles being cleared.
  std::string preset = "paper";
  int objects = kDefaultRunObjects;
  std::uint64_t seed = kDefaultRunSeed;
  /// "auto", "farthest", an object id, or "nearest-to X,Y" (metres, W).
  std::vector<std::string> target{"auto"};
  std::string method = "ngr";
  std::optional<Vec3> sensor_origin_S;
  std::optional<std::filesystem::path> perception_config;
  /// Table edges standing against a wall (Table::walls) for a perceived cloud: the room is
  /// known, not seen. nullopt: a recorded cloud's table stands free, a generated scene keeps
  /// its own walls.
  std::optional<std::vector<world_model::TableEdge>> walls;
  PlanningOptions planning = [] {
    PlanningOptions p;
    p.use_static_map = true;  // perceived clouds plan against map.bt
    return p;
  }();
  std::filesystem::path out = "out/run";
  bool overwrite = false;
  /// false (--no-pictures): neither perception.png nor report.png is drawn (earlier ones are
  /// removed); report.md then shows no picture.
  bool pictures = true;
};

/// Runs it all and writes the outputs; returns an ExitCode (0 validated plan, 1 no plan or
/// nothing to plan, 2 bad input). Throws octoclear::Error for bad input.
int runSingle(const RunOptions& options);

}  // namespace octoclear::apps
