// The executor EX of a party: it runs actions in the world (it asks Control, which holds the
// world, to apply them) and passes on what it senses. With one monitor for several
// executors, the party keeps the monitor's `execute` until its act turn
// (execution/agent_node.h), and the executor sends what it sensed back to the monitor.
#pragma once

#include <string>

#include "reactive/execution/party_context.h"

namespace mars::reactive {

class Executor {
 public:
  explicit Executor(PartyContext& party) : party_(party) {}
  // Runs `action` in the world.
  void act(const std::string& action, long long cost);
  // One monitor, several executors: what the world showed after the action, to the monitor.
  void on_sensed(const SensedBody& sensed);

 private:
  PartyContext& party_;
};

}  // namespace mars::reactive
