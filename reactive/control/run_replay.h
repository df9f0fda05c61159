// A run read back from its messages (the events log of `mars simulate` and `mars run`, or
// the messages a run kept), once, through the typed bodies of transport/protocol.h: what
// the world did, in the order logged, and that world replayed on the PDDL problem apart
// from Control and its Simulation (the validator's execution). `mars validate --events`,
// the picture of a run (control/run_report.h) and the tests' checks of simulated worlds all
// read a run this way.
//
// Which acts had their effect: an act ran unless the party that answered Control's
// `sensed` of it (the acting party, or the monitor of a one-monitor team), in the tick it
// ran, said `pending` in its tick-done: its monitor saw no effect. That answer is what
// Control itself goes by (its timeline's `n`, the steps it keeps upcoming), and it is there
// in every composition; an observation's `effect` is not (a one-monitor team broadcasts
// none). An act with no `sensed` after it (Control ignored it, or the run ended) counts as
// run, as Control's world does with every act it took; Control's `ignored` lines say which
// it did not.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "parser/ast.h"
#include "reactive/transport/messages.h"

namespace mars::validate {
class Execution;
}

namespace mars::reactive {

// One thing the world did.
struct WorldChange {
  enum class Kind {
    Tick,   // a tick began (the world as the sensors read it)
    Event,  // an atom set by an event of the world
    Act,    // an act of a party
  };
  Kind kind = Kind::Tick;
  int tick = 0;
  std::size_t message = 0;  // its index in the log
  std::string party;        // Act: who acted
  std::string what;         // Event: the atom; Act: the action
  bool value = false;       // Event: the atom's value from now on
  std::string cause;        // Event: the scenario's, or "event (...)" of a failure model
  bool had_effect = true;   // Act
};

// The world's changes in the order logged. A message whose body does not fit its kind is
// skipped, as the parties skipped it (it changed nothing).
std::vector<WorldChange> world_changes(const std::vector<Message>& log);

// A run's events log, a message a line (blank lines skipped): each line's kind and body are
// required, the rest of the envelope takes its defaults. Throws InputError naming the file
// and line of a line that is no message, or of an act whose action is no action.
struct RunLog {
  std::vector<Message> messages;
  std::vector<int> lines;  // each message's line in the file
};
RunLog read_run_log(const std::string& path);

struct ReplayResult {
  int events = 0;   // atoms set
  int actions = 0;  // acts replayed with their effect
  struct Refused {  // an act the replayed world could not run
    int tick = 0;
    std::string action;
    std::string why;
    std::size_t message = 0;
  };
  std::vector<Refused> refused;
  bool goal_holds = false;  // in the last world (false when the replay stopped)
};
// The changes replayed from the problem's :init. `each_world` (optional) sees the world
// at the start, at the start of each tick and after each act replayed. With
// `stop_at_refused` the replay ends at the first act the world refuses.
ReplayResult replay_changes(
    const pddl::Domain& domain, const pddl::Problem& problem,
    const std::vector<WorldChange>& changes, bool stop_at_refused,
    const std::function<void(int tick, const validate::Execution& world)>& each_world = {});

}  // namespace mars::reactive
