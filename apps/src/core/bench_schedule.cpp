#include "core/bench_schedule.h"

#include <algorithm>
#include <numeric>

namespace octoclear::apps {

double benchUnitCost(const BenchUnit& unit) {
  const double n = std::max(unit.objects, 0);
  return std::max(unit.jobs, 0) * n * n * n;
}

std::vector<std::size_t> benchStartOrder(const std::vector<BenchUnit>& units) {
  std::vector<double> cost(units.size());
  for (std::size_t i = 0; i < units.size(); ++i) cost[i] = benchUnitCost(units[i]);
  std::vector<std::size_t> order(units.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  return order;
}

}  // namespace octoclear::apps
