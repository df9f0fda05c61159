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

// `joint_recovery` leads from `state` to the kernel of `resume_step`; `own_ops` are the
// operators of the agent asking.
std::vector<HelpNeeded> help_needed(const TransitionSystem& ts, const std::vector<int>& own_ops,
                                    const std::vector<int>& state,
                                    const std::vector<int>& joint_recovery, int resume_step);

}  // namespace mars::reactive
