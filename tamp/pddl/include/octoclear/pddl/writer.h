#pragma once
/// Writing PDDL: prints a Domain or Problem back as PDDL text that parseDomain/parseProblem
/// read back into an equal task (parse -> write -> parse is the identity on the task).
#include <string>

#include "octoclear/pddl/task.h"

namespace octoclear::pddl {

/// The domain as PDDL text (lower case, two-space indentation, deterministic).
std::string writeDomain(const Domain& domain);

/// The problem as PDDL text (lower case, deterministic).
std::string writeProblem(const Problem& problem);

/// One formula as PDDL text, e.g. "(and (on a b) (not (clear c)))".
std::string writeFormula(const Formula& formula);

}  // namespace octoclear::pddl
