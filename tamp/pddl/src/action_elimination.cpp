// Action elimination: a greedy pass over the plan, repeated while it shortens the plan.
#include "action_elimination.h"

namespace octoclear::pddl {

std::vector<int> eliminateRedundantActions(SearchSpace& space, const std::vector<int>& init, std::vector<int> plan) {
  SuccessorGenerator& gen = space.successors();
  const std::vector<Word> s0 = space.makeState(init);
  bool changed = true;
  while (changed && Clock::now() < space.deadline()) {
    changed = false;
    std::vector<Word> prefix = s0;  // state before step i
    for (std::size_t i = 0; i < plan.size(); ++i) {
      std::vector<Word> w = prefix;
      std::vector<char> keep(plan.size(), 1);
      keep[i] = 0;
      for (std::size_t j = i + 1; j < plan.size(); ++j) {
        if (gen.applicable(plan[j], w.data())) gen.apply(plan[j], w.data(), w.data());
        else keep[j] = 0;
      }
      if (gen.isGoal(w.data())) {
        std::vector<int> shorter;
        for (std::size_t j = 0; j < plan.size(); ++j)
          if (keep[j]) shorter.push_back(plan[j]);
        plan.swap(shorter);
        changed = true;
        --i;  // re-examine the step now at position i (prefix is unchanged)
        continue;
      }
      gen.apply(plan[i], prefix.data(), prefix.data());
    }
  }
  return plan;
}

}  // namespace octoclear::pddl
