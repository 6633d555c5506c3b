#pragma once
/// octoclear's embedded task planner (namespace octoclear::pddl):
///   parser.h          parseDomain / parseProblem / loadDomain / loadProblem
///   writer.h          writeDomain / writeProblem
///   plan.h            PlanStep, Plan, formatPlan / parsePlan (IPC format)
///   planner.h         SearchConfig, SolveStatus, SolveResult, solve()
///   grounded_task.h   GroundedTask: ground once, solve many times from changed initial states
///   validator.h       validatePlan()
///   external_planner.h solveExternal(): FF / Fast Downward / any PDDL planner
#include "octoclear/pddl/external_planner.h"
#include "octoclear/pddl/grounded_task.h"
#include "octoclear/pddl/parser.h"
#include "octoclear/pddl/plan.h"
#include "octoclear/pddl/planner.h"
#include "octoclear/pddl/task.h"
#include "octoclear/pddl/validator.h"
#include "octoclear/pddl/writer.h"
