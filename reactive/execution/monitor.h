// The monitor MO of a party: before the next action it checks the monitor parameters that
// end there (the paper's <v, d, t_s, t_e> at t_e: the causal links the action consumes, its
// preconditions, static ones included: a road the storm closed, a store that broke); after
// it, it compares what the sensors read with what the action should have done. It counts
// the plan steps that had no effect: the first time a step is tried again, from the second
// it is gone around.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "reactive/execution/party_context.h"

namespace mars::reactive {

class Monitor {
 public:
  explicit Monitor(PartyContext& party) : party_(party) {}

  // The failure the world shows before `item` runs, or nullopt when it may run; then
  // `cost` is its cost and the monitor waits for what the sensors read after it.
  std::optional<std::string> before(const QueuedAction& item, long long& cost);
  bool waiting() const { return running_.has_value(); }

  struct After {
    QueuedAction item;
    bool no_effect = false;
    std::optional<int> failed_step;  // no effect for the second time: go around the step
  };
  // The world after the action it waits for (party.world is already what was sensed).
  After after();
  // A new plan: its steps have not failed yet.
  void new_plan() { no_effect_count_.clear(); }

 private:
  PartyContext& party_;
  std::optional<QueuedAction> running_;  // sent to the executor, not yet sensed
  std::vector<int> before_;              // the state it ran from
  // Per plan step, how often it had no effect on this plan.
  std::map<int, int> no_effect_count_;
};

}  // namespace mars::reactive
