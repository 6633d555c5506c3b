#pragma once
/// Pose generation of the TAMP interface (paper 3.3): the placement grid over the table's
/// support region, free-placement checks, and clearance candidates filtered by the Negative
/// Goal Region with the paper's region priority (Fig. 10). Grasp poses come from the motion
/// level (MotionInterface::grasps).
#include <random>
#include <vector>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/tamp/swept_region.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// The vertices of an r x c grid over the support region shrunk by margin_m on every edge:
/// (rows + 1) * (cols + 1) points (paper: r = c = 4, 25 points), row-major from min x, min y,
/// only those inside the support region (a polygon may cut some off). Throws
/// octoclear::Error for rows or cols < 1.
std::vector<Vec2> placementGrid(const world_model::Table& table, int rows, int cols,
                                double margin_m);

/// True when object `id` (its shape from `scene`) standing upright at X_WO is wholly on the
/// support region (with margin_m) and at least gap_m from every other object where `state`
/// puts them (the held object itself excluded).
bool placementFree(const world_model::Scene& scene, const WorldState& state, int id,
                   const Pose& X_WO, double margin_m, double gap_m);

/// One candidate put-down: where, with which base pose, in which region of Fig. 10.
struct PutDownCandidate {
  Pose X_WO = Pose::Identity();
  Pose2D base;                 ///< base pose to put it down from
  bool needs_base_move = false;  ///< in table \ workspace
  int grid_level = 0;          ///< 0: the r x c grid; k: refined k times (2^k r x 2^k c)
  bool roomy = true;           ///< no other object within CandidateQuery::roomy_gap_m
};

/// How candidates are chosen.
struct CandidateQuery {
  int rows = 4, cols = 4;
  double margin_m = 0.05;
  double gap_m = 0.01;
  /// Candidates with no object within this distance (room for the gripper around the object)
  /// come first; <= gap_m: off. Not with random_order, which draws from every free spot.
  double roomy_gap_m = 0.05;
  int max_refinements = 3;     ///< grid levels after the first, each halving the spacing
  const SweptRegion* ngr = nullptr;  ///< positions whose object would intersect it are excluded
  double ngr_inflate_m = 0.0;
  bool random_order = false;   ///< srivastava: shuffle (seeded) instead of the priority order
  std::mt19937_64* rng = nullptr;
  std::size_t max_candidates = 16;
};

/// Candidate put-downs for object `id` (held): region workspace ∩ table first (reachable
/// from `home_base`), farthest from the base first; then table \ workspace with a base move,
/// nearest first; each region on the r x c grid and, where it has too few free points, on
/// finer grids. Within a region, roomy candidates (CandidateQuery::roomy_gap_m) come before
/// cramped ones. A point outside the workspace gets the base pose basePosesFor gives first.
std::vector<PutDownCandidate> putDownCandidates(const world_model::Scene& scene,
                                                const WorldState& state, int id,
                                                const Pose2D& home_base,
                                                const MotionInterface& motion,
                                                const CandidateQuery& query,
                                                std::vector<Vec2>* considered = nullptr);

/// Base poses from which a point on the table can be reached: standing off the nearest table
/// edge at the home base's distance, facing the table; never at a walled edge (Table::walls)
/// and only off the edges the robot may work from (Table::base_edges, when it lists any).
/// Empty when none is in reach.
std::vector<Pose2D> basePosesFor(const world_model::Table& table, const Pose2D& home_base,
                                 const Vec2& p_W, const MotionInterface& motion);

/// The base poses to grasp an object at p_W from, in the order the loop tries them: the home
/// base when its workspace holds p_W, then basePosesFor's poses on the home side (a small move
/// along the edge), then those off the other edges. The home base alone when none is in reach.
std::vector<Pose2D> graspBaseCandidates(const world_model::Table& table, const Pose2D& home_base,
                                        const Vec3& p_W, const MotionInterface& motion);

}  // namespace octoclear::tamp
