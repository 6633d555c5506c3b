#pragma once
// The world states a plan passes through, for MotionInterface::assumptions (private to tamp/src:
// planClearance and planOptimal both fill PlanResult::assumptions from them).
#include <vector>

#include "octoclear/tamp/plan.h"

namespace octoclear::tamp {

/// The initial state, then the state after each action.
inline std::vector<WorldState> plannedStates(const PlanResult& plan) {
  std::vector<WorldState> states{plan.initial};
  for (const auto& a : plan.actions) states.push_back(a.after);
  return states;
}

}  // namespace octoclear::tamp
