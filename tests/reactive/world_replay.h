// A run of `mars simulate` checked apart from the simulator, from its events log alone: a
// fresh world (the validator's execution of the PDDL problem) takes every event's atom and
// every action that had its effect, in order, and each world the agents were told of (at
// each tick, after each action) is checked against the mutex groups of the problem's task:
// no group may hold two true atoms. Used by the tests and by tests/tools/replay_check
// (bench/failures.py).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sas/pddl_text.h"

namespace mars::test {

struct ReplayReport {
  int worlds = 0;        // worlds checked
  int events = 0;        // atoms set by the world's events
  int model_events = 0;  // of them, set by an event of a failure model ("event (...)")
  int actions = 0;       // actions that had their effect
  std::vector<std::string> violations;  // "tick 7: (at p1 l1) and (in p1 t1) hold together"
  std::vector<std::string> refused;     // actions the replayed world could not apply
  bool goal = false;                    // the goal holds in the last world
};

// `log`: the messages of a run as the events file has them (Message::to_json()).
ReplayReport replay_log(const sas::PddlText& pddl, const std::vector<nlohmann::json>& log);

}  // namespace mars::test
