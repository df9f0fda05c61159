// Agents are PDDL objects: an operator belongs to the agent among its arguments
// ("navigate rover-a w2 w1" belongs to rover-a). T' is built over one agent's operators.
#pragma once

#include <string>
#include <vector>

#include "sas/task.h"

namespace mars::reactive {

// Indices of the operators whose name has `agent` among its arguments (case-insensitive);
// all operators when `agent` is empty. Within a team (`team` non-empty: the agents of
// `mars plan --agents`), the operators `agent` owns: it is the first agent among their
// arguments (reactive/agents/team.h). Throws UsageError when no operator has it.
std::vector<int> agent_operators(const sas::Task& task, const std::string& agent,
                                 const std::vector<std::string>& team = {});

}  // namespace mars::reactive
