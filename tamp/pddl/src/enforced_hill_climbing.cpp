// Enforced hill-climbing: breadth-first steps to a strictly better state.
#include "enforced_hill_climbing.h"

#include <algorithm>

namespace octoclear::pddl {

bool EnforcedHillClimbing::seen(int st) {
  if (static_cast<std::size_t>(st) >= visit_.size()) visit_.resize(space_.size() + 1024, 0);
  return visit_[st] == visit_stamp_;
}

void EnforcedHillClimbing::mark(int st) {
  seen(st);
  visit_[st] = visit_stamp_;
}

int EnforcedHillClimbing::climb(int start, FfHeuristic& heur, const std::vector<int>& goal_facts, bool agd,
                                std::vector<int>& path, SolveResult& r) {
  SearchStats& stats = space_.stats();
  int cur = start;
  std::vector<int> helpful, acts;
  int hcur = heur.hff(space_.state(cur), &helpful);
  ++stats.evaluated;
  if (hcur >= kInfinity) return -1;
  bool full = false;  // this step searches every applicable action (helpful ones failed)
  std::vector<int> cur_helpful;
  while (hcur > 0) {
    // When the helpful actions lead nowhere, the step is repeated once over all actions.
    if (!full) cur_helpful = helpful;
    std::vector<int> root_actions;
    if (full) space_.applicableActions(cur, root_actions);
    else root_actions = std::move(helpful);
    int found = -1, hfound = 0;
    std::vector<int> found_helpful;
    const Step step = breadthFirstStep(cur, hcur, std::move(root_actions), full, heur, goal_facts, agd, found,
                                       hfound, found_helpful, r);
    if (step == Step::GaveUp) return -1;
    if (step == Step::Stuck) {
      if (full) return -1;
      full = true;
      helpful = cur_helpful;
      continue;
    }
    if (full) {  // back to helpful actions: the found state's helpful set
      full = false;
      heur.hff(space_.state(nodes_[found].state), &found_helpful);
      ++stats.evaluated;
    }
    acts.clear();
    for (int n = found; nodes_[n].parent >= 0; n = nodes_[n].parent) acts.push_back(nodes_[n].action);
    std::reverse(acts.begin(), acts.end());
    path.insert(path.end(), acts.begin(), acts.end());
    cur = nodes_[found].state;
    hcur = hfound;
    helpful = std::move(found_helpful);
  }
  return cur;
}

EnforcedHillClimbing::Step EnforcedHillClimbing::breadthFirstStep(
    int cur, int hcur, std::vector<int> root_actions, bool full, FfHeuristic& heur,
    const std::vector<int>& goal_facts, bool agd, int& found, int& hfound, std::vector<int>& found_helpful,
    SolveResult& r) {
  SearchStats& stats = space_.stats();
  const std::size_t plateau_limit = space_.config().ehc_plateau_limit;
  nodes_.assign(1, Node{cur, -1, -1});
  node_actions_.clear();
  node_actions_.push_back(std::move(root_actions));
  ++visit_stamp_;
  mark(cur);
  for (std::size_t qi = 0; qi < nodes_.size(); ++qi) {
    // A plateau this wide is searched better by the complete best-first search.
    if (plateau_limit > 0 && qi >= plateau_limit) return Step::GaveUp;
    ++stats.expanded;
    if (space_.outOfBudget(r)) return Step::GaveUp;
    const int s = nodes_[qi].state;
    std::vector<int> hs = std::move(node_actions_[qi]);
    for (int a : hs) {
      const int child = space_.successor(s, a).first;
      if (seen(child)) continue;
      mark(child);
      if (agd) {
        added_.clear();
        const Word* ps = space_.state(s);
        const Word* cs = space_.state(child);
        for (int g : goal_facts)
          if (test(cs, g) && !test(ps, g)) added_.push_back(g);
        heur.protectFacts(added_);
      }
      std::vector<int> ch;
      const int hc = heur.hff(space_.state(child), &ch);
      if (full && hc < kInfinity) space_.applicableActions(child, ch);
      ++stats.evaluated;
      if ((stats.evaluated & 15) == 0 && space_.outOfBudget(r)) return Step::GaveUp;
      if (hc >= kInfinity) continue;
      nodes_.push_back({child, static_cast<int>(qi), a});
      if (hc < hcur) {
        found = static_cast<int>(nodes_.size()) - 1;
        hfound = hc;
        found_helpful = std::move(ch);
        return Step::Improved;
      }
      node_actions_.push_back(std::move(ch));
    }
  }
  return Step::Stuck;
}

}  // namespace octoclear::pddl
