// What other agents would have to do when an agent cannot recover alone: from a recovery
// found with every agent's operators, the fluents that the other agents' actions make true
// and that the rest of the recovery (or the plan it rejoins) needs. The input of
// execution-execution coordination (`mars assist`).
#pragma once

#include <string>
#include <vector>

#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

// A fluent another agent would have to change: `atom` made true by `action`.
struct HelpNeeded {
  std::string atom;
  std::string action;
};

// `joint_recovery` leads from `state` to `kernel` (where it rejoins the plan); `own_ops`
// are the operators of the agent asking.
std::vector<HelpNeeded> help_needed(const TransitionSystem& ts, const std::vector<int>& own_ops,
                                    const std::vector<int>& state,
                                    const std::vector<int>& joint_recovery,
                                    const PartialState& kernel);

// The paper's <v, d> (section 3.2): the facts of `kernel` (what the rest of the plan needs
// where the agent stands) that do not hold in `state`, on a variable the goal or one of the
// asking agent's remaining steps reads (`own`: its operators; `remaining`: plan step indices;
// another agent's own variable is that agent's to mend), those that other agents' actions
// (`others`) reach, relaxed, each with the agents whose own actions reach it.
std::vector<HelpNeeded> broken_for_help(const TransitionSystem& ts, const PartialState& kernel,
                                        const std::vector<char>& own,
                                        const std::vector<char>& others,
                                        const std::vector<int>& state,
                                        const std::vector<int>& remaining);

// What the asking agent's remaining steps (`remaining`, plan step indices in the order they
// run) were to give that does not hold in `state`: the goals they achieve last, and what
// other agents' later steps consume from them; each with the other agents whose actions
// reach it (relaxed, with `others` allowed), those no one reaches left out.
std::vector<HelpNeeded> obligations_for_help(const TransitionSystem& ts,
                                             const std::vector<char>& own,
                                             const std::vector<char>& others,
                                             const std::vector<int>& state,
                                             const std::vector<int>& remaining);

}  // namespace mars::reactive
