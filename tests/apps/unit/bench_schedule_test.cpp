// The start order of the bench's work units (apps/src/core/bench_schedule.h): the
// expected-longest first, ties in the given order, so that two workers finish close together.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/bench_schedule.h"

namespace octoclear::apps {
namespace {

/// The time the last of `workers` finishes when each takes the next unit of `order` as soon as
/// it is free, a unit lasting its benchUnitCost.
double makespan(const std::vector<BenchUnit>& units, const std::vector<std::size_t>& order, int workers) {
  std::vector<double> free_at(workers, 0.0);
  for (std::size_t k : order) {
    auto first = std::min_element(free_at.begin(), free_at.end());
    *first += benchUnitCost(units[k]);
  }
  return *std::max_element(free_at.begin(), free_at.end());
}

TEST(BenchSchedule, LargerScenesStartFirstAndTiesKeepTheirOrder) {
  const std::vector<BenchUnit> units{{15, 4}, {15, 4}, {20, 4}, {40, 4}, {30, 4}, {40, 4}};
  EXPECT_EQ(benchStartOrder(units), (std::vector<std::size_t>{3, 5, 4, 2, 0, 1}));
}

TEST(BenchSchedule, AUnitWithFewerJobsLeftCostsLess) {
  // After --resume a scene may have only some of its methods left.
  EXPECT_LT(benchUnitCost({40, 1}), benchUnitCost({40, 4}));
  EXPECT_EQ(benchUnitCost({40, 0}), 0.0);
  const std::vector<BenchUnit> units{{40, 1}, {40, 4}, {15, 4}};
  EXPECT_EQ(benchStartOrder(units), (std::vector<std::size_t>{1, 0, 2}));
}

TEST(BenchSchedule, EmptyListHasEmptyOrder) { EXPECT_TRUE(benchStartOrder({}).empty()); }

TEST(BenchSchedule, TwoWorkersFinishWithinTheShortestUnitOfEachOther) {
  // The job order of a bench: sizes ascending, the largest last (an odd number of scenes per
  // size: in that order one worker would run the last large scene alone).
  std::vector<BenchUnit> units;
  for (int n : {15, 20, 25, 30, 35, 40})
    for (int s = 0; s < 5; ++s) units.push_back({n, 4});
  double total = 0.0, shortest = benchUnitCost(units.front());
  for (const auto& u : units) total += benchUnitCost(u);
  const std::vector<std::size_t> order = benchStartOrder(units);
  ASSERT_EQ(order.size(), units.size());
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i) << "each unit exactly once";
  EXPECT_LE(makespan(units, order, 2), total / 2 + shortest);
}

}  // namespace
}  // namespace octoclear::apps
