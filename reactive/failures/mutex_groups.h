// The variable-level random model of `mars simulate` (--event-rate) changes one variable
// at a time; so that it never makes a world the domain cannot have, a change is drawn only
// among those that keep the task's mutex groups as the domain's own actions keep them.
#pragma once

#include <vector>

#include "sas/task.h"

namespace mars::reactive {

// Whether `state` with `var` := `value` keeps every mutex group of `task`: no group holds
// two facts, and a group of two or more facts that held one still holds one (the change
// moves a token within its groups, as an action does: a driver cannot leave a truck that
// stays occupied, nor a taxi a stand that stays taken).
bool keeps_mutex_groups(const sas::Task& task, const std::vector<int>& state, int var, int value);

}  // namespace mars::reactive
