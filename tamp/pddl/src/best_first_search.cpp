// Greedy / weighted best-first search on hFF.
#include "best_first_search.h"

#include <cstdint>
#include <queue>
#include <tuple>

namespace octoclear::pddl {

int bestFirstSearch(SearchSpace& space, FfHeuristic& heur, int root, int weight, SolveResult& r) {
  using Entry = std::tuple<long, int, std::uint64_t, int>;  // key, h, order, state
  SearchStats& stats = space.stats();
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  std::uint64_t order = 0;
  std::vector<char> closed(space.size(), 0);
  std::vector<char> queued(space.size() + 1024, 0);
  queued[root] = 1;
  const int h0 = heur.hff(space.state(root), nullptr);
  auto key = [&](int s, int h) { return weight > 0 ? static_cast<long>(space.g(s)) + static_cast<long>(weight) * h : h; };
  open.push({key(root, h0), h0, order++, root});
  std::vector<int> acts;
  while (!open.empty()) {
    const int s = std::get<3>(open.top());
    open.pop();
    if (static_cast<std::size_t>(s) >= closed.size()) closed.resize(space.size() + 1024, 0);
    if (closed[s]) continue;
    closed[s] = 1;
    if (space.isGoal(s)) return s;
    ++stats.expanded;
    space.setOpenListBytes(open.size() * sizeof(Entry));
    if (space.outOfBudget(r)) return -1;
    space.applicableActions(s, acts);
    for (int a : acts) {
      const int child = space.successor(s, a).first;
      if (static_cast<std::size_t>(child) >= queued.size()) queued.resize(space.size() + 1024, 0);
      if (queued[child]) continue;
      queued[child] = 1;
      const int hc = heur.hff(space.state(child), nullptr);
      ++stats.evaluated;
      if ((stats.evaluated & 15) == 0 && space.outOfBudget(r)) return -1;
      if (hc >= kInfinity) continue;
      open.push({key(child, hc), hc, order++, child});
    }
  }
  r.status = SolveStatus::Unsolvable;
  r.message = "the complete search exhausted the reachable state space";
  return -1;
}

}  // namespace octoclear::pddl
