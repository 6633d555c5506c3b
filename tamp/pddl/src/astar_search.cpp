// A* with unit costs, on h^max or the blind heuristic; reopens states reached more cheaply.
#include "astar_search.h"

#include <cstdint>
#include <queue>
#include <tuple>

namespace octoclear::pddl {

int astarSearch(SearchSpace& space, FfHeuristic& heur, int root, bool blind, SolveResult& r) {
  SearchStats& stats = space.stats();
  auto H = [&](int s) {
    ++stats.evaluated;
    if (blind) return space.isGoal(s) ? 0 : 1;
    return heur.hmax(space.state(s));
  };
  using Entry = std::tuple<int, int, std::uint64_t, int>;  // f, h, order, state
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  std::uint64_t order = 0;
  std::vector<int> hval(1, H(root));
  std::vector<char> closed(1, 0);
  if (hval[0] >= kInfinity) {
    r.status = SolveStatus::Unsolvable;
    r.message = "the goal is not reachable even when delete effects are ignored";
    return -1;
  }
  open.push({hval[0], hval[0], order++, root});
  std::vector<int> acts;
  while (!open.empty()) {
    const auto [f, h, ord, s] = open.top();
    (void)ord;
    open.pop();
    if (closed[s] || f != space.g(s) + h) continue;
    closed[s] = 1;
    if (space.isGoal(s)) return s;
    ++stats.expanded;
    space.setOpenListBytes(open.size() * sizeof(Entry) + hval.size() * 5);
    if (space.outOfBudget(r)) return -1;
    space.applicableActions(s, acts);
    for (int a : acts) {
      const int gs = space.g(s);
      const auto [child, fresh] = space.successor(s, a);
      if (fresh) {
        hval.push_back(H(child));
        closed.push_back(0);
      } else if (gs + 1 < space.g(child)) {
        space.reparent(child, s, a);
        closed[child] = 0;
      } else {
        continue;
      }
      if (hval[child] >= kInfinity) continue;
      open.push({space.g(child) + hval[child], hval[child], order++, child});
    }
  }
  r.status = SolveStatus::Unsolvable;
  r.message = "A* exhausted the reachable state space";
  return -1;
}

}  // namespace octoclear::pddl
