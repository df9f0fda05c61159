// The world of `mars run`: no simulation, only what executors outside mars do and report
// (the protocol of reactive/transport/executor_protocol.h, docs/messages.md "Executors
// outside mars"). mars keeps a belief: the problem's initial state at first; at the start
// of each tick every executor is asked what it senses, and each act of a tick is
// dispatched to its agent's executor, all at once (robots act together), each answer
// taken in the team's order. An outcome "done" applies the action to the belief with the
// validator's semantics (as a knowledge base does when an action succeeds); then what the
// executor senses overrides the belief (an atom sensed true also makes false the others of
// its variable in the task). The parties monitor and repair on the belief as in
// a simulation.
//
// What can go wrong with an executor, and what mars does (never waiting past a deadline):
//   - it does not say ready at the start (missing, exited, another protocol version): the
//     run does not start (connect() throws; exit 35, or 34 for the version);
//   - it answers late (past the deadline) or malformed (not JSON, a key that does not fit,
//     an atom the task has not, a world the task cannot hold such as a rover in two
//     places): the action had no outcome, so the belief keeps what it
//     was and the monitor sees no effect; a late answer that comes afterwards is dropped;
//   - it misses answers in `max_missed` ticks in a row (an executor of several agents late
//     once is one miss, not one per agent), or is gone (exited, its last will came): its
//     agents are lost, and Control has the others plan again without them;
//   - an outcome it missed is no outcome: the world is sensed from it again before the
//     monitors judge what the action did (it may have run, late).
// Each of these is an `event` from "world" with the executor, the action and the outcome.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/limits.h"
#include "parser/parser.h"
#include "reactive/control/world.h"
#include "reactive/execution/agent_plan.h"
#include "reactive/transport/executor_link.h"
#include "reactive/transport/executor_protocol.h"
#include "sas/pddl_text.h"
#include "validate/execution.h"

namespace mars::reactive {

struct ExecutorOptions {
  std::chrono::milliseconds deadline{10000};    // for each dispatch and each sense request
  std::chrono::milliseconds wait_ready{30000};  // for every executor to be ready at the start
  int max_missed = 3;  // answers missed (late or malformed) in a row: then it is gone
};

// One executor: its link and the agents it runs actions for (none: a sensor, which only
// answers sense requests).
struct ExecutorEndpoint {
  std::unique_ptr<ExecutorLink> link;
  std::vector<std::string> agents;
};

class ExternalWorld : public World {
 public:
  // `team`: every agent of the run (in the team's order); each must have one executor.
  // Throws UsageError when an agent has none or two.
  ExternalWorld(const sas::PddlText& pddl, std::vector<std::string> team,
                std::vector<ExecutorEndpoint> executors, ExecutorOptions options,
                ResourceLimits& limits);
  ~ExternalWorld() override;

  // Says hello to every executor and waits until each is ready. Throws UnavailableError
  // naming the one that is not (exit 35), Error(Unsupported) for another protocol version.
  void connect();

  void begin_tick(int tick, const std::deque<std::string>& upcoming, const Emit& emit) override;
  std::vector<std::string> atoms() override { return belief_.true_atoms(); }
  bool goal_holds() override { return belief_.goal_holds(); }
  void apply(int tick, const std::vector<WorldAct>& acts, const Emit& emit) override;
  std::vector<Lost> take_lost() override;
  void finish(const std::string& status) override;

 private:
  struct Endpoint {
    std::unique_ptr<ExecutorLink> link;
    std::vector<std::string> agents;
    std::string name;  // for messages: "the executor of rover-a (`python3 robot.py`)"
    bool gone = false;
    int missed = 0;                          // ticks in a row with an answer missed
    int missed_tick = -1;                    // the last tick it missed one
    bool missed_now = false;                 // an outcome of this tick's acts was missed
    std::set<long long> outstanding;         // requests sent and not yet answered
    std::map<long long, std::string> early;  // answers to a later request than awaited
  };
  using Clock = std::chrono::steady_clock;

  Endpoint* endpoint_of(const std::string& agent);
  // The answer to request `id`, or nullopt (late, malformed, gone: each told through
  // `emit` as `action`'s outcome).
  std::optional<ExecutorAnswer> await(Endpoint& e, long long id, ExecutorAnswer::Kind kind,
                                      const std::string& action, Clock::time_point deadline,
                                      const Emit& emit);
  void missed(Endpoint& e, const std::string& action, const std::string& outcome,
              const std::string& why, const Emit& emit);
  void lose(Endpoint& e, const std::string& why);
  // Checks every atom of `senses` against the task, and the world they make with the
  // belief (after `done_action`'s effects, when it is not empty): InputError naming the key
  // or the atoms that exclude each other.
  void check_senses(const Senses& senses, const std::string& where, const std::string& done_action);
  std::vector<std::string> after_action(const std::string& action);
  // Takes `senses` into the belief; each change is an event "sensed by ...".
  void take_senses(const Senses& senses, const Endpoint& e, const Emit& emit);
  // The atoms a partial sense makes false without listing them: those the task holds in
  // the same variable as an atom sensed true (a rover sensed at w1 is not at w2).
  std::vector<std::string> excluded_by(const Senses& senses) const;
  // An outcome "done" whose whole world has none of what the action adds: a world seen
  // before the action ran.
  bool seen_before(const WorldAct& act, const Senses& senses);
  // An outcome "done": the action's effects on the belief.
  void take_done(const WorldAct& act, const Endpoint& e, const Emit& emit);

  sas::PddlText pddl_;
  std::vector<std::string> team_;
  ExecutorOptions options_;
  pddl::ParsedTask parsed_;
  validate::Execution belief_;
  // The problem's task: what a world can be (one value per variable: a rover in one place).
  std::optional<AgentPlan> task_;
  // Per atom of a variable with several atoms: the others of its variable.
  std::unordered_map<std::string, std::vector<std::string>> rivals_;
  std::vector<Endpoint> endpoints_;
  std::vector<Lost> lost_;
  long long next_id_ = 1;
  int tick_ = 0;  // the tick being run: misses count once per executor and tick
  bool finished_ = false;
};

}  // namespace mars::reactive
