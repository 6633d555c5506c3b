#pragma once
// The candidate query of a run's placement grid (TampConfig's grid fields), shared by the
// loop's put-down search and the optimum's searches (private to tamp/src).
#include <algorithm>
#include <cstddef>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/pose_generation.h"

namespace octoclear::tamp {

/// The grid of `cfg` with its NGR margin, at most `max_candidates` (>= 1) candidates per region.
inline CandidateQuery gridQueryOf(const TampConfig& cfg, int max_candidates) {
  CandidateQuery q;
  q.rows = cfg.grid_rows;
  q.cols = cfg.grid_cols;
  q.margin_m = cfg.grid_margin_m;
  q.gap_m = cfg.placement_gap_m;
  q.max_refinements = cfg.grid_refinements;
  q.ngr_inflate_m = cfg.ngr_inflate_m;
  q.max_candidates = static_cast<std::size_t>(std::max(1, max_candidates));
  return q;
}

}  // namespace octoclear::tamp
