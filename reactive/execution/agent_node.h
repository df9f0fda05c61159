// One party of the execution architecture (the paper's Fig. 2) as it takes part in the
// message protocol of docs/messages.md, composed of the parts its role gives it: an
// execution agent (executor, monitor and reactive planner) with its planning agent, a
// monitor (with the reactive and planning agent) for several executors, or an executor
// alone. It reads each message once, where it comes in (reactive/transport/protocol.h),
// and passes the fields to its parts. Each tick Control gives every party two turns, in the
// team's order: at the first its monitor checks the monitor parameters and a failure is
// handled (in the paper's order, made to progress by reactive/execution/escalation.h); at
// the second its agent acts when the next step is free. In process it is a handler on the
// bus; as `mars agent` it serves messages from a broker until Control stops the run.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "core/limits.h"
#include "reactive/execution/escalation.h"
#include "reactive/execution/executor.h"
#include "reactive/execution/monitor.h"
#include "reactive/execution/party_context.h"
#include "reactive/execution/planning_agent.h"
#include "reactive/execution/reactive_planner.h"

namespace mars::reactive {

class AgentNode {
 public:
  AgentNode(Party party, sas::PddlText pddl, AgentOptions options, Transport& transport,
            ResourceLimits& limits);
  const std::string& name() const { return party_.name(); }

  // Takes one message addressed to this party (or to all), and any that came in while it
  // waited for a help answer. A body it cannot read is logged and ignored.
  void handle(const Message& message);
  bool stopped() const { return stopped_; }
  bool control_lost() const { return control_lost_; }  // serve() ended: Control went away

  // `mars agent`: receives and handles until Control stops the run or `keep_going` says no
  // (checked at least every `poll`).
  void serve(const std::function<bool()>& keep_going, std::chrono::milliseconds poll);

 private:
  void handle_checked(const Message& message);
  void handle_one(const Message& message);
  bool executor_only() const { return party_.party.role == Role::Executor; }

  void on_tick(const TickBody& tick);
  void on_monitor_turn();
  void on_act_turn();
  // What the sensors read after `agent`'s action: its effect, told to everyone.
  void on_sensed(int agent);
  void on_observation(const ObservationBody& observation, const std::string& from);
  void on_new_plan();
  void on_stop();
  void reply(TickDoneBody body);
  // The paper's order for a failure the monitor found; the replanning baseline goes to its
  // planning agent at once.
  Failure handle_failure(const Discrepancy& d);
  // A step `agent` ran (`effect` as expected, or none): the plan's progress and the trust
  // in the action.
  void note_step(int agent, int step, const std::string& action, bool effect);
  // `agent`'s next step has waited for a few ticks in which the team made no progress.
  std::optional<Discrepancy> stalled(int agent) const;

  PartyContext party_;
  Executor executor_;
  Monitor monitor_;
  ReactivePlanner reactive_;
  PlanningAgent planning_;
  Escalation escalation_;
  std::map<int, Discrepancy> pending_;  // per agent: the failure to handle at its next turn
  std::optional<ActBody> order_;        // an executor's action from its monitor
  int last_done_ = -1;  // the steps done, the plan version and the tick they last changed
  int last_version_ = -1;
  int last_progress_tick_ = 0;
  bool stopped_ = false;
  bool control_lost_ = false;
};

}  // namespace mars::reactive
