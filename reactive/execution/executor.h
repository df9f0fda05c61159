// The executor EX of a party: it runs actions in the world (it asks Control, which holds the
// simulated world, to apply them) and passes on what it senses. With one monitor for
// several executors it takes the monitor's `execute` and sends its observation back.
#pragma once

#include <string>

#include "reactive/execution/party_context.h"

namespace mars::reactive {

class Executor {
 public:
  explicit Executor(PartyContext& party) : party_(party) {}
  // Runs `action` in the world.
  void act(const std::string& action, long long cost);
  // One monitor, several executors: the monitor's order, and what the world then showed.
  void on_execute(const ActBody& order, const std::string& from);
  void on_sensed(const SensedBody& sensed);

 private:
  PartyContext& party_;
};

}  // namespace mars::reactive
