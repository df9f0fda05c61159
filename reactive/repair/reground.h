// Replanning from a state the SAS+ task cannot express (an atom the translator never
// reached, a variable left with none of its values): the PDDL that plan.json and ts.json
// carry is grounded again with the observed atoms as the initial state, and the planner
// runs on the new task. The answer is a plan of PDDL actions, not of the old task's
// operators.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "planner/search.h"
#include "sas/pddl_text.h"

namespace mars::reactive {

struct RegroundResult {
  std::optional<std::vector<std::string>> actions;  // "(navigate rover-a w2 w1)", ...
  long long cost = 0;
  std::string reason;  // when there is no plan
  std::optional<planner::SearchResult> search;
};

// `true_atoms`: every atom that holds, "(pred a b)", fluent and static (Observation::
// true_atoms); the problem's numeric values are kept. With `agent` set, only its operators
// are used (reactive/agents.h, within `team` when that is given); with only `team` set,
// the operators of every agent of the team (not those of no agent: a storm's).
RegroundResult replan_from_pddl(const sas::PddlText& pddl,
                                const std::vector<std::string>& true_atoms,
                                const std::string& agent, const std::vector<std::string>& team,
                                ResourceLimits& limits);

// The problem text with its :init replaced by `true_atoms` (and its numeric values), for
// `mars validate` of an answer from the observed state.
std::string problem_from_state(const sas::PddlText& pddl,
                               const std::vector<std::string>& true_atoms);

}  // namespace mars::reactive
