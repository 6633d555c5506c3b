#pragma once
/// Running an external planner (FF, Fast Downward, or any program that reads PDDL): the task
/// is written as PDDL into a work directory, a command template is run through /bin/sh with
/// a time limit, and the plan is read back from (in this order) the {plan} file if the
/// template names one, Fast Downward's `sas_plan` in the work directory, FF's "step N: ..."
/// lines on standard output, or IPC plan lines on standard output. The plan is validated
/// before it is returned.
#include <string>

#include "octoclear/pddl/planner.h"

namespace octoclear::pddl {

/// Runs `config.external_command` on the task. Placeholders: {domain}, {problem} (paths of
/// the PDDL files written), {plan} (where the planner should write its plan). A planner that
/// is not installed gives an octoclear::Error naming the program; a planner that fails, times
/// out or returns an invalid plan gives status Error / Timeout with the reason in `message`.
SolveResult solveExternal(const Domain& domain, const Problem& problem, const SearchConfig& config);

}  // namespace octoclear::pddl
