#include "reactive/execution/agent_node.h"

#include "core/error.h"
#include "core/progress.h"

namespace mars::reactive {

AgentNode::AgentNode(Party party, sas::PddlText pddl, AgentOptions options, Transport& transport,
                     ResourceLimits& limits)
    : party_(std::move(party), std::move(pddl), std::move(options), transport, limits),
      executor_(party_),
      monitor_(party_),
      reactive_(party_),
      planning_(party_) {}

void AgentNode::handle(const Message& message) {
  handle_checked(message);
  while (!party_.backlog.empty()) {
    const Message next = std::move(party_.backlog.front());
    party_.backlog.pop_front();
    handle_checked(next);
  }
}

void AgentNode::handle_checked(const Message& message) {
  // The transport checked the envelope; a body whose members do not fit (a peer with a
  // bug, another program on the team's topics) is logged and ignored, as a malformed
  // envelope is.
  try {
    handle_one(message);
  } catch (const InputError& e) {
    progress("{}: ignored {} {} from {}: {}", name(), message_kind_name(message.kind), message.id,
             message.from, e.what());
  }
}

void AgentNode::serve(const std::function<bool()>& keep_going, std::chrono::milliseconds poll) {
  // Control gone without a stop (its process died): nobody will end the run. Gone for a
  // while, not for a moment: when the broker restarts, its last will says "down" until
  // Control has reconnected.
  constexpr auto kControlGrace = std::chrono::seconds(10);
  bool control_seen = false;
  bool control_absent = false;
  auto control_absent_since = std::chrono::steady_clock::now();
  while (!stopped_ && keep_going()) {
    if (auto m = party_.transport.receive(name(), poll)) handle(*m);
    if (party_.transport.present(kControlName)) {
      control_seen = true;
      control_absent = false;
    } else if (control_seen) {
      const auto now = std::chrono::steady_clock::now();
      if (!control_absent) control_absent_since = now;
      control_absent = true;
      if (now - control_absent_since >= kControlGrace) {
        progress("{}: Control is gone; the run is over", name());
        control_lost_ = true;
        return;
      }
    }
  }
}

void AgentNode::handle_one(const Message& m) {
  if (m.from == name()) return;  // what it noted to itself (a discrepancy, a replan)
  party_.tick = std::max(party_.tick, m.tick);
  const Role role = party_.party.role;
  switch (m.kind) {
    case MessageKind::ReplanRequest:
      read_replan_request(m);
      if (m.from == kControlName && !executor_only() && planning_.first_plan()) monitor_.new_plan();
      return;
    case MessageKind::NewPlan:
      if (!executor_only()) {
        const NewPlanBody plan = read_new_plan(m);
        if (planning_.take_new_plan(plan, m.from)) monitor_.new_plan();
      }
      return;
    case MessageKind::Recovery:
      if (!executor_only() && party_.plan) {
        const RecoveryBody recovery = read_recovery(m);
        party_.load_queue(recovery.actions, recovery.resume_step.value_or(party_.plan->steps()));
      }
      return;
    case MessageKind::Tick:
      party_.world = read_tick(m).atoms;
      if (party_.heads_queue()) on_tick();
      return;
    case MessageKind::Sensed: {
      const SensedBody sensed = read_sensed(m);
      if (executor_only()) {
        executor_.on_sensed(sensed);
      } else if (role == Role::Agent && monitor_.waiting()) {
        party_.world = sensed.atoms;
        on_sensed();
      }
      return;
    }
    case MessageKind::Observation:
      on_observation(read_observation(m));
      return;
    case MessageKind::Execute:
      if (executor_only()) executor_.on_execute(read_act(m), m.from);
      return;
    case MessageKind::HelpRequest:
      if (!executor_only()) reactive_.answer_help(read_help_request(m), m.from);
      return;
    case MessageKind::Stop:
      on_stop();
      return;
    default:
      return;  // events, other agents' acts and answers to requests that timed out
  }
}

void AgentNode::on_observation(const ObservationBody& observation) {
  const Role role = party_.party.role;
  if (role == Role::Monitor && monitor_.waiting()) {
    party_.world = observation.atoms.value_or(std::vector<std::string>{});
    on_sensed();
  } else if (role == Role::Agent && !party_.queue.empty() &&
             party_.queue.front().action == observation.action) {
    party_.queue.pop_front();  // another agent's step ran
  }
}

void AgentNode::on_tick() {
  if (party_.queue.empty()) return finish_tick(handle_failure("plan ended without the goal", {}));
  const QueuedAction item = party_.queue.front();
  long long cost = 0;
  if (const auto failure = monitor_.before(item, cost))
    return finish_tick(handle_failure(*failure, {}));
  if (party_.party.role == Role::Monitor)
    party_.send(MessageKind::Execute, party_.owner_of(item.action), ActBody{item.action, cost});
  else
    executor_.act(item.action, cost);
}

void AgentNode::on_sensed() {
  const Monitor::After after = monitor_.after();
  if (party_.party.role == Role::Agent)
    party_.send(
        MessageKind::Observation, "all",
        ObservationBody{after.item.action, std::string(after.no_effect ? "none" : "as-expected"),
                        std::nullopt});
  if (!party_.queue.empty()) party_.queue.pop_front();
  if (!after.no_effect) return finish_tick(std::nullopt);
  finish_tick(handle_failure("no effect: " + after.item.action, after.failed_step));
}

void AgentNode::finish_tick(const std::optional<Failure>& failure) {
  TickDoneBody body;
  if (failure) {
    body.failure = FailureReport{failure->what, fixed_by_name(failure->fixed_by), failure->reason};
    body.time = {{"deliberation_s", failure->deliberation_s},
                 {"deliberation_cpu_s", failure->deliberation_cpu_s}};
  }
  party_.send(MessageKind::TickDone, kControlName, body);
  planning_.build_pending();
}

Failure AgentNode::handle_failure(const std::string& what, std::optional<int> failed_step) {
  Failure failure;
  failure.what = what;
  party_.send(MessageKind::Discrepancy, name(), DiscrepancyBody{what});
  Timer timer;
  const double cpu_start = thread_cpu_seconds();
  bool fixed = false;
  // The replanning baseline never asks its reactive planner (and builds no T').
  if (party_.options.strategy == Strategy::Paper && !party_.plan->sense(party_.world).outside())
    fixed = reactive_.repair(failure, failed_step);
  if (!fixed && planning_.replan(failure)) monitor_.new_plan();
  failure.deliberation_s = timer.seconds();
  failure.deliberation_cpu_s = thread_cpu_seconds() - cpu_start;
  return failure;
}

void AgentNode::on_stop() {
  party_.send(MessageKind::TickDone, kControlName,
              TickDoneBody{std::nullopt, true, planning_.report()});
  stopped_ = true;
}

}  // namespace mars::reactive
