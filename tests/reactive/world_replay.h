// A run of `mars simulate` checked apart from the simulator, from its events log alone: the
// run replayed on the PDDL (reactive/control/run_replay.h, the replay `mars validate
// --events` makes), and each world of it (at each tick, after each action) checked against
// the mutex groups of the problem's task: no group may hold two true atoms. Used by the
// tests and by tests/tools/replay_check (bench/failures.py).
#pragma once

#include <string>
#include <vector>

#include "reactive/transport/messages.h"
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

// `log`: the messages of a run, in the order sent.
ReplayReport replay_log(const sas::PddlText& pddl, const std::vector<reactive::Message>& log);

}  // namespace mars::test
