// Replanning is the planning agent's (the paper's Fig. 1: the reactive planner repairs from
// T' and asks the others, the planning agent plans). Here for the commands that answer one
// observed state, `mars repair --replan` and `mars assist --replan`, when the reactive
// answers found no way back: the planner from the observed state, in the task with the
// operators the repair may use, or on the PDDL grounded again from it
// (reactive/observation/reground.h) when the task cannot hold it. A party's own planning
// agent is execution/planning_agent.h.
#pragma once

#include "core/limits.h"
#include "reactive/repair/repair.h"
#include "reactive/team/assist.h"

namespace mars::reactive {

// repair(), and when it finds no way back (needs-help, no-helper, needs-replan) the planner
// from the observed state: status Replanned with the plan, Unsolvable when it proved there
// is none and nobody is left to ask (a T' of no single agent, no operator left out for having
// failed), or the same answer with the reason saying why there is none. The query's time
// limit covers both.
RepairAnswer repair_then_replan(const RepairContext& context, const RepairQuery& query);

// assist(), and when no helper answers the team's plan from the joint observed state with
// every agent's actions (never those of no agent: a storm's): status Replanned, or the
// reason says why not.
AssistAnswer assist_then_replan(const AssistRequest& request,
                                const std::vector<HelperInput>& helpers,
                                const AssistOptions& options, ResourceLimits& limits);

}  // namespace mars::reactive
