// Where an observed state that T' does not hold lies: the plan state it is fewest variables
// from (an event or two away), and whether T' seeds that change at that step, so that an
// answer can say when the failure model or the default seeding did not put the event in
// T' (and why), instead of leaving the user to guess why a lookup became a search.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

struct NearPlan {
  int step = -1;                 // s_step, the plan state nearest
  std::vector<int> changed;      // the variables apart from it (one or two)
  bool variable_seeded = false;  // T' seeds changes of changed[0] at that step (one apart)
  std::string why;               // one apart: why T' holds no seed equal to the state
};

// The second situation's seeds by step and changed variable: the keys step * V + var of the
// states of kind Exogenous, sorted, each once (stored in a binary T' as seed_index).
std::vector<long long> seed_keys(const TransitionSystem& ts);

// The plan state `state` is at most two variables from (the fewest; on a tie the one at
// `at_step`, then the latest), with the seeds at it; nullopt when none is that near.
// `keys`: the seed index (seed_keys), searched in place.
std::optional<NearPlan> near_plan_state(const TransitionSystem& ts, std::span<const int> state,
                                        std::optional<int> at_step, const Column<long long>& keys);

}  // namespace mars::reactive
