// The shared search space of one solve.
#include "search_space.h"

#include <algorithm>
#include <string>

namespace octoclear::pddl {

SearchSpace::SearchSpace(const GroundTaskData& task, const SearchConfig& config, Clock::time_point start)
    : task_(task),
      config_(config),
      deadline_(start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config.timeout_s))),
      registry_((task.fact_names.size() + 63) / 64 + (task.fact_names.empty() ? 1 : 0)),
      successors_(task) {
  scratch_.assign(registry_.words(), 0);
}

std::vector<Word> SearchSpace::makeState(const std::vector<int>& facts) const {
  std::vector<Word> s(registry_.words(), 0);
  for (int f : facts) set(s.data(), f);
  return s;
}

int SearchSpace::insertRoot(const std::vector<int>& init) {
  const std::vector<Word> s0 = makeState(init);
  const int root = registry_.insert(s0.data()).first;
  parent_.push_back(-1);
  via_.push_back(-1);
  g_.push_back(0);
  return root;
}

std::pair<int, bool> SearchSpace::successor(int sid, int a) {
  const Word* s = registry_.get(sid);
  std::copy(s, s + registry_.words(), scratch_.begin());
  successors_.apply(a, s, scratch_.data());
  auto res = registry_.insert(scratch_.data());
  ++stats_.generated;
  if (res.second) {
    parent_.push_back(sid);
    via_.push_back(a);
    g_.push_back(g_[sid] + 1);
  }
  return res;
}

void SearchSpace::reparent(int child, int parent, int action) {
  g_[child] = g_[parent] + 1;
  parent_[child] = parent;
  via_[child] = action;
}

std::vector<int> SearchSpace::pathTo(int id) const {
  std::vector<int> acts;
  for (int s = id; parent_[s] >= 0; s = parent_[s]) acts.push_back(via_[s]);
  std::reverse(acts.begin(), acts.end());
  return acts;
}

bool SearchSpace::outOfBudget(SolveResult& r) const {
  if (Clock::now() > deadline_) {
    r.status = SolveStatus::Timeout;
    r.message = "no plan within the time budget of " + std::to_string(config_.timeout_s) + " s";
    return true;
  }
  const std::size_t bytes = registry_.bytes() + parent_.capacity() * 12 + open_bytes_;
  if (bytes > config_.memory_limit_mb * 1024ull * 1024ull) {
    r.status = SolveStatus::OutOfMemory;
    r.message = "the search exceeded its memory budget of " + std::to_string(config_.memory_limit_mb) + " MiB";
    return true;
  }
  return false;
}

}  // namespace octoclear::pddl
