#include "reactive/control/simulate.h"

#include <fmt/format.h>

#include <deque>
#include <memory>
#include <optional>
#include <thread>

#include "core/error.h"
#include "core/progress.h"
#include "parser/atom_text.h"
#include "parser/parser.h"
#include "reactive/control/failure_injector.h"
#include "reactive/transport/protocol.h"
#include "sas/translate.h"
#include "validate/execution.h"

namespace mars::reactive {

nlohmann::json SimulateResult::summary() const {
  nlohmann::json fixed = nlohmann::json::object(), seconds = nlohmann::json::object();
  for (FixedBy by : {FixedBy::TPrime, FixedBy::Online, FixedBy::OtherAgent, FixedBy::Replan,
                     FixedBy::NotFixed}) {
    fixed[fixed_by_name(by)] = 0;
    seconds[fixed_by_name(by)] = 0.0;
  }
  double total = 0, total_cpu = 0;
  nlohmann::json list = nlohmann::json::array();
  for (const FailureRecord& f : failures) {
    list.push_back({{"tick", f.tick},
                    {"agent", f.agent},
                    {"what", f.what},
                    {"fixed_by", fixed_by_name(f.fixed_by)},
                    {"deliberation_s", f.deliberation_s},
                    {"deliberation_cpu_s", f.deliberation_cpu_s}});
    total_cpu += f.deliberation_cpu_s;
    fixed[fixed_by_name(f.fixed_by)] = fixed[fixed_by_name(f.fixed_by)].get<int>() + 1;
    seconds[fixed_by_name(f.fixed_by)] =
        seconds[fixed_by_name(f.fixed_by)].get<double>() + f.deliberation_s;
    total += f.deliberation_s;
  }
  double rebuild = 0;
  for (const auto& [name, report] : agents.items())
    rebuild += report.value("rebuild_s", 0.0) + report.value("translate_s", 0.0);
  nlohmann::json out = {{"status", goal_reached ? "goal-reached" : "failed"},
                        {"ticks", ticks},
                        {"failures", failures.size()},
                        {"failure_list", list},
                        {"fixed_by", fixed},
                        {"deliberation_s", seconds},
                        {"deliberation_total_s", total},
                        {"deliberation_cpu_total_s", total_cpu},
                        {"rebuild_total_s", rebuild},
                        {"executed_cost", executed_cost},
                        {"plan_cost", plan_cost},
                        {"plans_made", plans_made},
                        {"preparation_s", preparation_s},
                        {"agents", agents}};
  if (!reason.empty()) out["reason"] = reason;
  return out;
}

namespace {

class Control {
 public:
  Control(const sas::PddlText& pddl, const SimulateOptions& options, Transport& transport,
          ResourceLimits& limits)
      : pddl_(pddl),
        options_(options),
        transport_(transport),
        limits_(limits),
        parties_(parties_of(options.parties)),
        parsed_(
            pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file)),
        world_(parsed_.domain, parsed_.problem),
        failures_(pddl, options.parties.team, options.scenario, options.random, limits) {}

  SimulateResult run() {
    // The lead's planning agent makes the first plan; every agent builds its T' on it
    // before execution, as in the paper.
    send(MessageKind::ReplanRequest, parties_.front().name, ReplanRequestBody{"start", {}});
    const auto start = await_tick_done();
    if (!start) return stop();
    if (start->failure) {
      result_.reason = start->failure->reason.empty() ? "no first plan" : start->failure->reason;
      return stop();
    }
    transport_.settle();  // every agent's T' on the first plan
    result_.preparation_s = timer_.seconds();
    for (tick_ = 0; tick_ < options_.max_ticks; ++tick_) {
      result_.ticks = tick_;
      inject_events();
      if (world_.goal_holds()) {
        result_.goal_reached = true;
        return stop();
      }
      if (const LimitHit hit = limits_.check_now(); hit != LimitHit::None) {
        result_.memory_hit = hit == LimitHit::Memory;
        result_.reason = result_.memory_hit ? "the memory limit stopped the run"
                                            : "the time limit stopped the run";
        result_.limit_hit = true;
        return stop();
      }
      if (options_.tick_seconds > 0) pace();
      transport_.settle();  // the others take in the last tick's news before this one
      send(MessageKind::Tick, "all", TickBody{world_.true_atoms()});
      const auto done = await_tick_done();
      if (!done) return stop();
      if (done->failure && !record_failure(*done, done_from_)) return stop();
      if (timer_.seconds() >= next_progress_s_) {
        progress("simulate: tick {}, {} failures, {} actions to go", tick_, result_.failures.size(),
                 upcoming_.size());
        next_progress_s_ = timer_.seconds() + 2;
      }
    }
    result_.ticks = options_.max_ticks;
    result_.goal_reached = world_.goal_holds();
    if (!result_.goal_reached)
      result_.reason = fmt::format("the goal did not hold after {} ticks", options_.max_ticks);
    return stop();
  }

 private:
  template <typename Body>
  void send(MessageKind kind, const std::string& to, const Body& body,
            const std::string& from = kControlName) {
    Message m{kind, tick_, from, to, to_body(body), {}};
    stamp_sent(m);
    transport_.send(std::move(m));
  }

  // Waits for the end of the tick (or of the start): the party whose turn it is says so.
  // Meanwhile executes the action it sends and keeps Control's view of the plan.
  std::optional<TickDoneBody> await_tick_done() {
    for (;;) {
      auto m = transport_.receive(kControlName, options_.reply_timeout);
      if (!m) {
        result_.unavailable = true;
        result_.reason = fmt::format("no party answered within {} s at tick {}",
                                     options_.reply_timeout.count() / 1000.0, tick_);
        return std::nullopt;
      }
      try {
        if (auto done = take(*m)) {
          done_from_ = m->from;
          return done;
        }
      } catch (const InputError& e) {
        progress("control: ignored {} {} from {}: {}", message_kind_name(m->kind), m->id, m->from,
                 e.what());
      }
    }
  }

  // One message while Control waits for the end of a tick: its body when it is that end.
  std::optional<TickDoneBody> take(const Message& m) {
    switch (m.kind) {
      case MessageKind::TickDone: {
        TickDoneBody done = read_tick_done(m);
        if (done.report) return std::nullopt;  // a report comes late, after a stop
        return done;
      }
      case MessageKind::Act:
        execute(read_act(m), m.from);
        return std::nullopt;
      case MessageKind::NewPlan: {
        const NewPlanBody plan = read_new_plan(m);
        if (result_.plans_made++ == 0) result_.plan_cost = plan.cost;
        take_plan(plan);
        return std::nullopt;
      }
      case MessageKind::Recovery: {
        const RecoveryBody recovery = read_recovery(m);
        upcoming_.clear();
        for (const std::string& a : recovery.actions) upcoming_.push_back(a);
        for (int i = std::max(0, recovery.resume_step.value_or(0));
             i < static_cast<int>(plan_.size()); ++i)
          upcoming_.push_back(plan_[i]);
        return std::nullopt;
      }
      default:
        return std::nullopt;
    }
  }

  // Sleeps until this tick's start on the clock of --tick-seconds.
  void pace() {
    const double start = tick_ * options_.tick_seconds;
    const double wait = start - timer_.seconds() + result_.preparation_s;
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }

  bool record_failure(const TickDoneBody& done, const std::string& agent) {
    const FailureReport& f = *done.failure;
    FailureRecord record;
    record.tick = tick_;
    record.agent = agent;
    record.what = f.what;
    const auto timing = [&](const char* name) {
      const auto it = done.time.find(name);
      return it == done.time.end() ? 0.0 : it->second;
    };
    record.deliberation_s = timing("deliberation_s");
    record.deliberation_cpu_s = timing("deliberation_cpu_s");
    for (FixedBy b : {FixedBy::TPrime, FixedBy::Online, FixedBy::OtherAgent, FixedBy::Replan,
                      FixedBy::NotFixed})
      if (f.fixed_by == fixed_by_name(b)) record.fixed_by = b;
    result_.failures.push_back(record);
    if (record.fixed_by != FixedBy::NotFixed) return true;
    result_.reason = "not fixed: " + (f.reason.empty() ? record.what : f.reason);
    return false;
  }

  // Tells each party in turn that the run is over and takes its report: one at a time, so
  // the events come in the same order whatever carries them; one that is gone does not
  // hold the end up.
  SimulateResult stop() {
    transport_.settle();
    const std::string status = result_.goal_reached ? "goal-reached" : "failed";
    for (const Party& party : parties_) {
      if (!transport_.present(party.name)) continue;  // gone: nobody to tell
      send(MessageKind::Stop, party.name, StopBody{status});
      for (;;) {
        auto m = transport_.receive(kControlName, std::chrono::milliseconds(2000));
        if (!m) break;
        if (m->kind != MessageKind::TickDone || m->from != party.name) continue;
        try {
          TickDoneBody done = read_tick_done(*m);
          if (!done.report) continue;
          done.time.erase("sent_us");  // when it was sent, not what it reports
          nlohmann::json report = nlohmann::json::object();
          for (const auto& [name, seconds] : done.time) report[name] = seconds;
          result_.agents[m->from] = report;
          break;
        } catch (const InputError& e) {
          progress("control: ignored the report {} from {}: {}", m->id, m->from, e.what());
        }
      }
    }
    return result_;
  }

  void take_plan(const NewPlanBody& plan) {
    plan_ = plan.plan;
    upcoming_.assign(plan_.begin(), plan_.end());
    failures_.new_plan(plan);
  }

  void execute(const ActBody& act, const std::string& from) {
    const std::string& text = act.action;
    result_.executed_cost += act.cost;
    if (!upcoming_.empty() && upcoming_.front() == text) upcoming_.pop_front();
    if (!failures_.no_effect(tick_, text)) {
      std::size_t pos = 0;
      const pddl::AtomText atom = pddl::read_atom(text, pos, "action");
      if (const auto refused = world_.apply({atom.name, atom.args, 0, 0}, tick_ + 1)) {
        EventBody event;
        event.refused = text;
        event.why = refused->message;
        send(MessageKind::Event, from, event, "world");
      }
    }
    send(MessageKind::Sensed, from, SensedBody{text, world_.true_atoms()});
  }

  void set_world_atom(const std::string& atom, bool value, const std::string& cause) {
    world_.set_atom(atom, value);
    send(MessageKind::Event, "all", EventBody{atom, value, cause, {}, {}}, "world");
  }

  void inject_events() {
    failures_.at_tick(
        tick_, [&] { return world_.true_atoms(); }, upcoming_,
        [&](const std::string& atom, bool value, const std::string& cause) {
          set_world_atom(atom, value, cause);
        });
  }

  const sas::PddlText& pddl_;
  const SimulateOptions& options_;
  Transport& transport_;
  ResourceLimits& limits_;
  std::vector<Party> parties_;
  pddl::ParsedTask parsed_;
  validate::Execution world_;
  FailureInjector failures_;
  std::vector<std::string> plan_;     // the team's plan, as the last new plan said
  std::deque<std::string> upcoming_;  // the actions still to run, as Control sees them
  SimulateResult result_;
  std::string done_from_;  // the party whose tick-done ended the last wait
  Timer timer_;
  int tick_ = 0;
  double next_progress_s_ = 2;
};

}  // namespace

SimulateResult run_control(const sas::PddlText& pddl, const SimulateOptions& options,
                           Transport& transport, ResourceLimits& limits) {
  Control control(pddl, options, transport, limits);
  return control.run();
}

SimulateResult simulate(const sas::PddlText& pddl, const SimulateOptions& options,
                        InProcessBus& bus, ResourceLimits& limits) {
  bus.join(kControlName);
  std::vector<std::unique_ptr<AgentNode>> nodes;
  for (const Party& party : parties_of(options.parties)) {
    nodes.push_back(std::make_unique<AgentNode>(party, pddl, options.parties, bus, limits));
    AgentNode* node = nodes.back().get();
    bus.join(party.name, [node](const Message& m) { node->handle(m); });
  }
  return run_control(pddl, options, bus, limits);
}

}  // namespace mars::reactive
