// One party of the execution architecture (the paper's Fig. 2) as it takes part in the
// message protocol of docs/messages.md, composed of the parts its role gives it: an
// execution agent (executor, monitor and reactive planner) with its planning agent, a
// monitor (with the reactive and planning agent) for several executors, or an executor
// alone. It reads each message once, where it comes in (reactive/transport/protocol.h),
// and passes the fields to its parts. In process it is a handler on the bus; as `mars
// agent` it serves messages from a broker until Control stops the run.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "core/limits.h"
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

  void on_tick();
  void on_sensed();
  void on_observation(const ObservationBody& observation);
  void on_stop();
  void finish_tick(const std::optional<Failure>& failure);
  // The paper's order for a failure the monitor found: the reactive planner, then the
  // planning agent (the replanning baseline goes to the planning agent at once).
  Failure handle_failure(const std::string& what, std::optional<int> failed_step);

  PartyContext party_;
  Executor executor_;
  Monitor monitor_;
  ReactivePlanner reactive_;
  PlanningAgent planning_;
  bool stopped_ = false;
  bool control_lost_ = false;
};

}  // namespace mars::reactive
