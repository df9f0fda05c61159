// The monitor MO of a party. Each turn it watches the monitor parameters of its agents
// (the paper's <v, d, t_s, t_e>): every open causal link a step of theirs still consumes
// (produced by the initial state or by a step done; one whose producer has not run yet is a
// wait), the static facts their remaining steps rely on (a road the storm closed, a store
// that broke), and at the end the goal. A change that touches none of these is no failure.
// After an action it compares what the sensors read with what the action should have done.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "reactive/execution/party_context.h"

namespace mars::reactive {

// What the monitor found wrong.
struct Discrepancy {
  // Stall: the team made no progress for a while, and this agent's next step waits for a
  // step of another agent that nobody runs.
  enum class Kind { NoEffect, Link, Static, Ended, Outside, Stall } kind = Kind::Link;
  std::string what;  // for the log: "no effect: (navigate ...)"
  std::string key;   // the same failure again has the same key (the action, the atom)
  int agent = 0;     // whose step it stops
  int step = -1;     // the plan step: the one without effect, or the link's consumer
};

class Monitor {
 public:
  explicit Monitor(PartyContext& party) : party_(party) {}

  // The first monitor parameter of `agent` that does not hold in the world as last sensed.
  std::optional<Discrepancy> check(int agent);
  // `step` of `agent` runs now, from the world as last sensed.
  void started(int agent, int step);
  bool waiting(int agent) const { return running_.count(agent) != 0; }

  struct After {
    int agent = 0;
    int step = -1;
    std::string action;
    bool no_effect = false;
  };
  // `agent`'s action is over (party.world is what was sensed after it).
  After after(int agent);

  // A step that had no effect, seen again from the world as it is now: still to be tried,
  // done by the world in the meantime (an event set what it was to set), or no longer
  // applicable (then trying it again would be refused: the monitor's check finds why).
  enum class Stalled { Still, DoneByWorld, NotApplicable };
  Stalled recheck(int step);
  // The steps not done whose effects the world has, each once every step it follows is done
  // (in plan order, so a chain is found in one pass), none of them running: done, whoever
  // saw them and however late. Every party reads the same world each tick and finds the
  // same steps, so none has to be told.
  std::vector<int> done_by_world();
  void new_plan() { running_.clear(); }

 private:
  // Atoms outside the task that the rest of the plan does not need are set aside (true
  // when all of them are); else the world left the task.
  bool set_aside_outside(const Observation& observation);

  PartyContext& party_;
  struct Running {
    int step;
    std::vector<int> before;
  };
  std::map<int, Running> running_;  // per agent: its step sent to the executor, not yet sensed
};

}  // namespace mars::reactive
