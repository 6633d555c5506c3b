#pragma once
/// The plan validator: checks a plan against its domain and problem with its own evaluation
/// of formulas on explicit states (independent of grounding and search): each step's action
/// exists, its arguments are declared objects of the parameter types, its precondition holds
/// in order, and the goal holds at the end.
#include <string>

#include "octoclear/pddl/plan.h"
#include "octoclear/pddl/task.h"

namespace octoclear::pddl {

/// Result of validating a plan.
struct ValidationResult {
  bool valid = false;
  int failed_step = -1;  ///< 0-based index of the first failing step; -1 if none (or the goal fails)
  std::string reason;    ///< why it fails, e.g. "step 3 (pick a b): precondition (clear a) is false"
};

/// Validates `plan`. Never throws for a wrong plan (that is a result); throws
/// octoclear::Error only for an inconsistent domain/problem pair.
ValidationResult validatePlan(const Domain& domain, const Problem& problem, const Plan& plan);

}  // namespace octoclear::pddl
