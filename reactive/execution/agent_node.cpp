#include "reactive/execution/agent_node.h"

#include <fmt/format.h>

#include <algorithm>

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
  } catch (const Error& e) {
    // A body mars cannot read further in (a plan's state that is no problem, an atom that is
    // an action: the whole-command fuzzing sent such), as a malformed one; not a limit hit.
    if (e.code() != ExitCode::BadInput && e.code() != ExitCode::Unsupported) throw;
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
  switch (m.kind) {
    case MessageKind::ReplanRequest: {
      const ReplanRequestBody request = read_replan_request(m);
      if (m.from != kControlName || executor_only()) return;
      if (request.reason == ReplanReason::Start) {
        if (planning_.first_plan()) on_new_plan();
        return;
      }
      // Control lost a party: the team plans again without it.
      Failure failure;
      failure.what = request.what;
      Timer timer;
      const double cpu_start = thread_cpu_seconds();
      if (planning_.replan(failure, request.without)) on_new_plan();
      failure.deliberation_s = timer.seconds();
      failure.deliberation_cpu_s = thread_cpu_seconds() - cpu_start;
      TickDoneBody body;
      body.failure = FailureReport{failure.what, failure.fixed_by, failure.reason};
      body.time = {{"deliberation_s", failure.deliberation_s},
                   {"deliberation_cpu_s", failure.deliberation_cpu_s}};
      reply(body);
      return;
    }
    case MessageKind::NewPlan:
      if (!executor_only() && planning_.take_new_plan(read_new_plan(m), m.from)) on_new_plan();
      return;
    case MessageKind::Recovery:
      if (!executor_only() && planning_.take_recovery(read_recovery(m), m.from)) on_new_plan();
      return;
    case MessageKind::Tick:
      on_tick(read_tick(m));
      return;
    case MessageKind::Turn: {
      const TurnBody turn = read_turn(m);
      if (m.from != kControlName) return;
      if (turn.phase == TurnPhase::Monitor) on_monitor_turn();
      if (turn.phase == TurnPhase::Act) on_act_turn();
      return;
    }
    case MessageKind::Sensed: {
      const SensedBody sensed = read_sensed(m);
      if (executor_only()) {
        executor_.on_sensed(sensed);
        return;
      }
      party_.world = sensed.atoms;
      if (party_.party.role == Role::Agent && party_.plan) {
        const int own = party_.plan->agent_index(name());
        if (monitor_.waiting(own)) on_sensed(own);
      }
      return;
    }
    case MessageKind::Observation:
      on_observation(read_observation(m), m.from);
      return;
    case MessageKind::Execute:
      if (executor_only() && m.from == kMonitorName) order_ = read_act(m);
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

void AgentNode::on_new_plan() {
  monitor_.new_plan();
  pending_.clear();
}

void AgentNode::reply(TickDoneBody body) {
  party_.send(MessageKind::TickDone, kControlName, body);
  // A new plan's T' is built while the plan runs, not inside a failure's deliberation.
  planning_.build_pending();
}

void AgentNode::on_tick(const TickBody& tick) {
  party_.world = tick.atoms;
  if (executor_only() || !party_.plan) return;
  // The plan stays in the order it was made: when some agents are ahead, the steps done are
  // not the first ones, and repairs rejoin at the kernels of the steps still to run.
  AgentPlan& plan = *party_.plan;
  const std::vector<int> own = party_.monitored_agents();
  for (int step : monitor_.done_by_world()) {
    const int agent = plan.progress().agent_of_step(step);
    if (std::find(own.begin(), own.end(), agent) != own.end())
      progress("{}: step {} ({}) is done: the world has its effects", name(), step + 1,
               plan.step_action(step));
    note_step(agent, step, plan.step_action(step), true);
  }
  // Progress: steps done, or a new plan.
  const int done = plan.progress().done_count();
  if (done != last_done_ || party_.plan_version != last_version_) {
    last_done_ = done;
    last_version_ = party_.plan_version;
    last_progress_tick_ = party_.tick;
  }
}

std::optional<Discrepancy> AgentNode::stalled(int agent) const {
  // A few ticks without progress while this agent's next step waits: the step it waits for
  // is free but nobody runs it (its agent is stuck, or sees the world otherwise).
  constexpr int kStallTicks = 6;  // past a failure's own ladder (escalation.h)
  const PlanProgress& progress = party_.plan->progress();
  const int step = progress.next_step(agent);
  if (step < 0 || progress.free(step) || party_.tick - last_progress_tick_ < kStallTicks)
    return std::nullopt;
  const int blocker = progress.blocker(step);
  const std::string what =
      blocker < 0
          ? "nothing"
          : fmt::format("step {} ({}) of {}", blocker + 1, party_.plan->step_action(blocker),
                        party_.plan->team().agents[progress.agent_of_step(blocker)]);
  return Discrepancy{
      Discrepancy::Kind::Stall,
      fmt::format("no progress for {} ticks: {} waits for {}", party_.tick - last_progress_tick_,
                  party_.plan->step_action(step), what),
      "stall " + party_.plan->step_action(step), agent, step};
}

void AgentNode::on_monitor_turn() {
  if (executor_only() || !party_.plan) return reply({});
  for (int agent : party_.monitored_agents()) {
    std::optional<Discrepancy> d;
    if (const auto it = pending_.find(agent); it != pending_.end()) {
      d = it->second;
      pending_.erase(it);
      // The step may have moved (the plan was put in the order it runs): find it again.
      d->step = -1;
      for (int step : party_.plan->progress().remaining())
        if (party_.plan->progress().agent_of_step(step) == agent &&
            party_.plan->step_action(step) == d->key.substr(d->key.find(' ') + 1)) {
          d->step = step;
          break;
        }
      if (d->step < 0) d.reset();  // a new plan left the step out
      if (d) switch (monitor_.recheck(d->step)) {
          case Monitor::Stalled::Still:
            break;
          case Monitor::Stalled::DoneByWorld: {
            const std::string action = party_.plan->step_action(d->step);
            progress("{}: {} had no effect, but the world now has what it was to do: done", name(),
                     action);
            note_step(agent, d->step, action, true);
            // Every party takes the step as done (each also finds it in the world).
            if (party_.party.role == Role::Agent)
              party_.send(MessageKind::Observation, "all",
                          ObservationBody{action, StepEffect::AsExpected, std::nullopt, d->step});
            d.reset();
            break;
          }
          case Monitor::Stalled::NotApplicable:
            d.reset();  // not to be tried again from here: the check below finds what broke
            break;
        }
    }
    if (!d) d = monitor_.check(agent);
    if (!d) d = stalled(agent);
    if (!d) continue;
    const Failure failure = handle_failure(*d);
    TickDoneBody body;
    body.failure = FailureReport{failure.what, failure.fixed_by, failure.reason};
    body.time = {{"deliberation_s", failure.deliberation_s},
                 {"deliberation_cpu_s", failure.deliberation_cpu_s}};
    return reply(body);
  }
  reply({});
}

void AgentNode::on_act_turn() {
  if (executor_only()) {
    if (!order_) return reply({});
    const ActBody order = *order_;
    order_.reset();
    executor_.act(order.action, order.cost);
    return;
  }
  if (!party_.plan) return reply({});
  const PlanProgress& progress = party_.plan->progress();
  TickDoneBody body;
  for (int agent : party_.monitored_agents()) {
    const int step = progress.next_step(agent);
    TickState state = TickState::None;
    if (pending_.count(agent))
      state = TickState::Pending;
    else if (step < 0)
      state = TickState::Idle;
    else if (!progress.free(step))
      state = TickState::Waits;
    if (state != TickState::None) {
      if (party_.party.role == Role::Agent) body.state = state;
      continue;
    }
    monitor_.started(agent, step);
    const int op = party_.plan->plan().operators[step];
    const ActBody act{party_.plan->step_action(step), party_.plan->task().operators[op].cost};
    if (party_.party.role == Role::Agent) {
      executor_.act(act.action, act.cost);
      return;
    }
    const std::string executor = party_.plan->team().agents[agent];
    party_.send(MessageKind::Execute, executor, act);
    body.orders.push_back(executor);
  }
  reply(body);
}

void AgentNode::note_step(int agent, int step, const std::string& action, bool effect) {
  PlanProgress& progress = party_.plan->progress();
  if (effect) {
    progress.mark_done(step);
    party_.no_effect_in_a_row[action] = 0;
    escalation_.progress(agent);
  } else {
    ++party_.no_effect_in_a_row[action];
  }
}

void AgentNode::on_sensed(int agent) {
  const Monitor::After after = monitor_.after(agent);
  note_step(agent, after.step, after.action, !after.no_effect);
  // The other agents keep the same progress (one monitor holds the only plan).
  if (party_.party.role == Role::Agent)
    party_.send(MessageKind::Observation, "all",
                ObservationBody{after.action,
                                after.no_effect ? StepEffect::NoEffect : StepEffect::AsExpected,
                                std::nullopt, after.step});
  TickDoneBody body;
  if (after.no_effect) {
    pending_[agent] = Discrepancy{Discrepancy::Kind::NoEffect, "no effect: " + after.action,
                                  "no-effect " + after.action, agent, after.step};
    body.state = TickState::Pending;
  }
  reply(body);
}

void AgentNode::on_observation(const ObservationBody& observation, const std::string& from) {
  if (executor_only() || !party_.plan) return;
  if (party_.party.role == Role::Monitor && observation.atoms) {
    // One monitor: an executor's report of what it sensed after its action.
    const int agent = party_.plan->agent_index(from);
    party_.world = *observation.atoms;
    if (agent >= 0 && monitor_.waiting(agent)) on_sensed(agent);
    return;
  }
  // Another party's step ran: the same progress on every party.
  if (!observation.effect || !observation.step) return;
  const int step = *observation.step;
  AgentPlan& plan = *party_.plan;
  if (step < 0 || step >= plan.steps() || plan.progress().done(step) ||
      plan.step_action(step) != observation.action)
    return;
  note_step(plan.progress().agent_of_step(step), step, observation.action,
            *observation.effect != StepEffect::NoEffect);
}

Failure AgentNode::handle_failure(const Discrepancy& d) {
  Failure failure;
  failure.what = d.what;
  party_.send(MessageKind::Discrepancy, name(), DiscrepancyBody{d.what});
  Timer timer;
  const double cpu_start = thread_cpu_seconds();
  const std::vector<Means> means = party_.options.strategy == Strategy::Replan
                                       ? std::vector<Means>{Means::Replan}
                                       : escalation_.next(d);
  const int version = party_.plan_version;
  bool fixed = false;
  for (Means m : means) {
    switch (m) {
      case Means::Retry:
        // The step did nothing, and the state is still the plan's: run it again.
        failure.fixed_by = FixedBy::Retry;
        failure.reason = "tried again";
        fixed = true;
        break;
      case Means::GoAround:
        fixed = reactive_.go_around(failure, d);
        break;
      case Means::AroundOrRetry:
        fixed = reactive_.go_around(failure, d);
        if (!fixed) {
          failure.fixed_by = FixedBy::Retry;
          failure.reason = "tried again: nothing goes around it";
          fixed = true;
        }
        break;
      case Means::AskOthers:
        fixed = reactive_.ask_for_help(failure, d);
        break;
      case Means::Replan:
        fixed = planning_.replan(failure);
        break;
    }
    if (fixed) break;
  }
  if (means.empty())
    failure.reason = "the same failure came back after every means, replanning included";
  if (!fixed) failure.fixed_by = FixedBy::NotFixed;
  if (party_.plan_version != version) on_new_plan();
  failure.deliberation_s = timer.seconds();
  failure.deliberation_cpu_s = thread_cpu_seconds() - cpu_start;
  return failure;
}

void AgentNode::on_stop() {
  Timings report = planning_.report();
  report["expanded"] = static_cast<double>(reactive_.expanded());
  party_.send(MessageKind::TickDone, kControlName,
              TickDoneBody{std::nullopt, true, report, {}, {}});
  stopped_ = true;
}

}  // namespace mars::reactive
