#pragma once
/// Plans: a sequence of ground actions, read and written in the IPC plan format, one
/// `(action arg ...)` per line, `;` comments.
#include <string>
#include <vector>

namespace octoclear::pddl {

/// One ground action of a plan; names lower case.
struct PlanStep {
  std::string action;
  std::vector<std::string> args;
  bool operator==(const PlanStep& o) const { return action == o.action && args == o.args; }
};

/// A sequential plan.
using Plan = std::vector<PlanStep>;

/// The plan in IPC format: one "(action arg ...)" line per step, then "; cost = N (unit cost)".
std::string formatPlan(const Plan& plan);

/// One step as "(action arg ...)".
std::string formatStep(const PlanStep& step);

/// Parses an IPC plan: lines "(action arg ...)", optionally prefixed by a time stamp
/// "0.000: (a b) [1]" as temporal planners print; blank lines and ';' comments are skipped.
/// Names are lower-cased. Throws octoclear::Error naming `filename`, line and column.
Plan parsePlan(const std::string& text, const std::string& filename);

/// Parses FF's standard output: the lines "step 0: ACTION ARG ..." and "        1: ACTION ..."
/// after "found legal plan as follows". Returns an empty plan when there is none.
Plan parseFfOutput(const std::string& text);

}  // namespace octoclear::pddl
