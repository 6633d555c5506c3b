// Applicable actions by a precondition-fact index, and action application.
#include "successor_generator.h"

#include <algorithm>

namespace octoclear::pddl {

SuccessorGenerator::SuccessorGenerator(const GroundTaskData& task) : task_(task) {
  by_fact_.assign(task.fact_names.size(), {});
  for (std::size_t a = 0; a < task.actions.size(); ++a) {
    const auto& pre = task.actions[a].pre.pos;
    if (pre.empty()) always_.push_back(static_cast<int>(a));
    else by_fact_[pre[0]].push_back(static_cast<int>(a));
  }
}

bool SuccessorGenerator::holds(const GroundCondition& c, const Word* s) {
  for (int f : c.pos) if (!test(s, f)) return false;
  for (int f : c.neg) if (test(s, f)) return false;
  return true;
}

void SuccessorGenerator::applicableActions(const Word* s, std::size_t words, std::vector<int>& out) const {
  out.clear();
  for (int a : always_) if (applicable(a, s)) out.push_back(a);
  for (std::size_t i = 0; i < words; ++i) {
    Word bits = s[i];
    while (bits) {
      const int b = __builtin_ctzll(bits);
      bits &= bits - 1;
      const int f = static_cast<int>(i * 64 + b);
      if (f >= static_cast<int>(by_fact_.size())) break;
      for (int a : by_fact_[f]) if (applicable(a, s)) out.push_back(a);
    }
  }
  std::sort(out.begin(), out.end());
}

void SuccessorGenerator::apply(int a, const Word* before, Word* after) {
  const auto& ga = task_.actions[a];
  fire_.clear();
  for (std::size_t c = 0; c < ga.conditional.size(); ++c)
    if (holds(ga.conditional[c].condition, before)) fire_.push_back(static_cast<int>(c));
  for (int f : ga.del) clr(after, f);
  for (int c : fire_) for (int f : ga.conditional[c].del) clr(after, f);
  for (int f : ga.add) set(after, f);
  for (int c : fire_) for (int f : ga.conditional[c].add) set(after, f);
}

}  // namespace octoclear::pddl
