#pragma once
/// octoclear's embedded task planner (namespace octoclear::tamp::pddl):
///   parser.h          parseDomain / parseProblem / loadDomain / loadProblem
///   writer.h          writeDomain / writeProblem
///   plan.h            PlanStep, Plan, formatPlan / parsePlan (IPC format)
///   planner.h         SearchConfig, SolveStatus, SolveResult, solve()
///   grounded_task.h   GroundedTask: ground once, solve many times from changed initial states
///   validator.h       validatePlan()
///   external_planner.h solveExternal(): FF / Fast Downward / any PDDL planner
#include "octoclear/tamp/pddl/external_planner.h"
#include "octoclear/tamp/pddl/grounded_task.h"
#include "octoclear/tamp/pddl/parser.h"
#include "octoclear/tamp/pddl/plan.h"
#include "octoclear/tamp/pddl/planner.h"
#include "octoclear/tamp/pddl/task.h"
#include "octoclear/tamp/pddl/validator.h"
#include "octoclear/tamp/pddl/writer.h"
