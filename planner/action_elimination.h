// Action elimination (Nakhost & Müller 2010, after Fink & Yang's justified plans): a step
// is redundant when the plan without it, and without the later steps that lose a
// precondition once it is gone, still reaches the goal. Greedy: each round removes the
// set of steps that saves the most cost, until no step can go.
#pragma once

#include "core/limits.h"
#include "planner/plan.h"
#include "sas/task.h"

namespace mars::planner {

// Returns `plan` with redundant steps removed: a plan of `task` from its initial state,
// costing at most `plan.cost`. A limit stops it between rounds, keeping what the finished
// rounds removed. Precondition: `plan` is a plan of `task`.
Plan eliminate_actions(const sas::Task& task, const Plan& plan, ResourceLimits& limits);

}  // namespace mars::planner
