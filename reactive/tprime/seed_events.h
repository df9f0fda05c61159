// How a repair names the failure model's event(s) behind an observed state: a T' built
// with a model (reactive/tprime/model_seeds.h) records, for each seed, the events that make
// it from the plan's state s_step and their probability (seed_event, seed_ppt).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

struct EventExplanation {
  std::vector<std::string> events;  // ground events, in the order they happen
  std::vector<int> at_steps;        // each at the plan's state s_k it happened in
  int step = 0;            // the state is the plan's run on from there to s_step, where it shows
  double probability = 0;  // per tick, of the failures that make this state there
};

// The events that make T' state `id`: happened at s_k (at_steps) and the plan run on to
// step `step`, where its next action no longer applies. With `expected_step`, only when
// that is the step. nullopt when the state is no seed of a model.
std::optional<EventExplanation> explain_state(const TransitionSystem& ts, int id,
                                              std::optional<int> expected_step);

}  // namespace mars::reactive
