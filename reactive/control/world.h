// The world Control runs the team in, behind one interface, so that `mars simulate` and
// `mars run` are the same loop (control/simulate.h): the Simulation keeps a true world of
// its own and injects failures (control/simulation.h); external executors run each action
// on a robot and report what they sense (control/external_world.h). Control asks the world
// what the sensors read, hands it the acts of each tick in the team's order, and tells the
// parties what the world says through `event` messages from "world".
#pragma once

#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "reactive/transport/protocol.h"

namespace mars::reactive {

// One act of a tick: the party that acted (an agent's executor) and its action.
struct WorldAct {
  std::string party;
  std::string action;
};

class World {
 public:
  // Sends `event` from "world" to `to` (a party, or "all").
  using Emit = std::function<void(const std::string& to, const EventBody& event)>;

  virtual ~World() = default;
  // The start of `tick`: what changed by itself (`upcoming`: the actions still to run, which
  // a random model may aim at), each change told through `emit`.
  virtual void begin_tick(int tick, const std::deque<std::string>& upcoming, const Emit& emit) = 0;
  // The world as the sensors read it: its true atoms.
  virtual std::vector<std::string> atoms() = 0;
  virtual bool goal_holds() = 0;
  // Runs the acts of one tick and takes in their outcomes, in the order given (the team's).
  virtual void apply(int tick, const std::vector<WorldAct>& acts, const Emit& emit) = 0;
  // The team has a new plan (a random model aims at what its rest reads).
  virtual void new_plan(const NewPlanBody& plan) { (void)plan; }
  // The agents whose executors went away since the last call, with why; Control takes
  // each as a lost party.
  struct Lost {
    std::string agent;
    std::string why;
  };
  virtual std::vector<Lost> take_lost() { return {}; }
  // The run is over (`status`: goal-reached, failed).
  virtual void finish(const std::string& status) { (void)status; }
};

}  // namespace mars::reactive
