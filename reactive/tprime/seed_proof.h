// When T' itself proves that the agent cannot get back onto the plan from one of its states,
// so that a repair answers at once instead of searching again: the state is a seed of the
// second situation whose own search in `mars extend` (every operator of the agent, from the
// seed's step s_i on) met every state it could reach without reaching a kernel
// (SeedSearch::Exhausted). A kernel of an earlier step leads on to K_i by the plan's own
// steps, so the proof covers those too when the steps in between are the agent's.
#pragma once

#include <vector>

#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

// Whether no path with the agent's operators (`agent_mask`, per operator; a recovery's
// operators are a subset) leads from T' state `id` to a kernel K_j, lo <= j <= hi.
bool proves_no_recovery(const TransitionSystem& ts, int id, int lo, int hi,
                        const std::vector<char>& agent_mask);

}  // namespace mars::reactive
