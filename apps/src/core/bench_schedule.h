#pragma once
/// The order in which `octoclear bench` starts its work units (one scene's unfinished jobs
/// each). Pure and unit-tested on its own. Only the start order: runs.csv lists the rows in job
/// order (size, scene, repeat, method) whatever order they ran in.
#include <cstddef>
#include <vector>

namespace octoclear::apps {

/// What the bench knows of a work unit before running it.
struct BenchUnit {
  int objects = 0;  ///< objects in the unit's scene
  int jobs = 0;     ///< plannings of the unit (methods x repeats not yet in the journal)
};

/// The expected cost of a unit, in arbitrary units: jobs x objects^3 (a planning's CPU time
/// grows about with the cube of the object count on the bench's presets).
double benchUnitCost(const BenchUnit& unit);

/// The positions of `units` in the order the workers take them: the most expensive first
/// (benchUnitCost), equal costs in their given order. With workers that each take the next
/// unit when they finish one, the long units run early and the short ones fill the end, so no
/// worker waits idle long for the last long unit of another.
std::vector<std::size_t> benchStartOrder(const std::vector<BenchUnit>& units);

}  // namespace octoclear::apps
