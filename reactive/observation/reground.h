// Grounding again from a state the SAS+ task cannot express (an atom the translator never
// reached, a variable left with none of its values): the PDDL that plan.json and ts.json
// carry, with the observed atoms as its :init, translated anew. Here because this room
// reads the PDDL a task carries (its vocabulary, a problem's :init as an observed state,
// and the rule that puts a state outside the task): the problem made from an observed
// state is the same rule the other way round. Planning on the new task is the planning
// agent's (reactive/execution/replanning.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "sas/pddl_text.h"
#include "sas/task.h"

namespace mars::reactive {

struct RegroundTask {
  std::optional<sas::Task> task;  // nullopt: the goal is proven out of reach (`reason`)
  std::string reason;
};

// `true_atoms`: every atom that holds, "(pred a b)", fluent and static (Observation::
// true_atoms); the problem's numeric values are kept. With `agent` set, only its operators
// are kept (reactive/agents/agents.h, within `team` when that is given); with only `team`
// set, the operators of every agent of the team (not those of no agent: a storm's).
// Throws InputError for an atom that names no object of the problem.
RegroundTask reground(const sas::PddlText& pddl, const std::vector<std::string>& true_atoms,
                      const std::string& agent, const std::vector<std::string>& team,
                      ResourceLimits& limits);

// The problem text with its :init replaced by `true_atoms` (and its numeric values), for
// `mars validate` of an answer from the observed state, and for a plan made from the world
// as it is.
std::string problem_from_state(const sas::PddlText& pddl,
                               const std::vector<std::string>& true_atoms);

}  // namespace mars::reactive
