// The failures a simulation injects: a scenario file of scripted events, and a seeded
// random model. Scenario (JSON):
//   {"events": [{"tick": 0, "no_effect": "(navigate rover-a w2 w1)"},
//               {"tick": 3, "set": "(path w3 w1)", "value": false},
//               {"tick": 5, "remove": "(rock-at w1)"}]}
// no_effect: the first execution of that action at or after the tick does nothing (the
// first "times" executions, with {"times": N}: a broken actuator); set:
// the atom takes the value at the start of the tick (a static one too); remove: set false.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "parser/ast.h"
#include "reactive/failures/failure_model.h"

namespace mars::reactive {

struct ScenarioEvent {
  int tick = 0;
  enum class Kind { NoEffect, SetAtom } kind = Kind::SetAtom;
  std::string action;  // NoEffect: "(navigate rover-a w2 w1)"
  int times = 1;       // NoEffect: how many executions do nothing
  std::string atom;    // SetAtom
  bool value = false;
  std::string key;  // "events[2]", for messages
};

// Reads and checks a scenario against the task before any run: unknown actions, atoms,
// objects or agents, and ticks outside [0, max_ticks) are InputError naming the file and
// the key.
std::vector<ScenarioEvent> read_scenario(const std::string& path, const pddl::Domain& domain,
                                         const pddl::Problem& problem, int max_ticks);

struct RandomFailures {
  double no_effect = 0;   // probability that an executed action does nothing
  double event_rate = 0;  // probability per tick of an exogenous change of a variable the
                          // rest of the plan reads
  std::uint64_t seed = 1;
  // A failure model (docs/failure-models.md): the world's random failures are its events
  // and its no-effect draws instead (no_effect and event_rate are then not used).
  std::shared_ptr<const FailureModel> model = nullptr;
  bool any() const { return no_effect > 0 || event_rate > 0 || model; }
};

}  // namespace mars::reactive
