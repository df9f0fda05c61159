#include "reactive/simulate.h"

#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <thread>

#include "core/error.h"
#include "core/progress.h"
#include "parser/atom_text.h"
#include "parser/parser.h"
#include "reactive/reground.h"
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
        rng_(options.random.seed) {
    pending_no_effect_.assign(options.scenario.size(), 1);
  }

  SimulateResult run() {
    // The lead's planning agent makes the first plan; every agent builds its T' on it
    // before execution, as in the paper.
    send(MessageKind::ReplanRequest, parties_.front().name, {{"reason", "start"}});
    const auto start = await_tick_done();
    if (!start) return stop();
    if (start->body.contains("failure")) {
      const nlohmann::json& failure = start->body["failure"];
      result_.reason =
          failure.is_object() ? failure.value("reason", "no first plan") : "no first plan";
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
      // Over a broker a party can go, come back or restart (never in process): this tick
      // is a new plan from the world as it is, made by a party that is there.
      if (const auto why = team_change()) {
        const auto done = replan_for(*why);
        if (!done && !turn_lost_) return stop();
        if (done && !record_failure(*done)) return stop();
        turn_lost_ = false;
        continue;
      }
      send(MessageKind::Tick, "all", {{"atoms", world_.true_atoms()}});
      const auto done = await_tick_done();
      if (!done && turn_lost_) {  // this tick is given up; the next one replans
        turn_lost_ = false;
        continue;
      }
      if (!done) return stop();
      if (done->body.contains("failure") && !record_failure(*done)) return stop();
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
  void send(MessageKind kind, const std::string& to, nlohmann::json body,
            const std::string& from = kControlName) {
    Message m{kind, tick_, from, to, std::move(body), {}};
    stamp_sent(m);
    transport_.send(std::move(m));
  }

  // Waits for the end of the tick (or of the start): the party whose turn it is says so.
  // Meanwhile executes the action it sends and keeps Control's view of the plan.
  // `from`: only that party's tick-done ends it (a replan's). While waiting, the party whose
  // turn it is may go (over a broker): then the tick is given up (turn_lost_).
  std::optional<Message> await_tick_done(const std::string& from = {}) {
    const auto deadline = std::chrono::steady_clock::now() + options_.reply_timeout;
    const std::string turn = from.empty() ? party_at_turn() : from;
    const std::string life = transport_.life_of(turn);
    const bool watch = !life.empty();  // a transport that tells lives apart: a broker's
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      auto m = left.count() > 0
                   ? transport_.receive(kControlName, watch ? std::min(left, kGoneCheck) : left)
                   : std::nullopt;
      if (!m && watch && left > kGoneCheck) {
        if (!transport_.present(turn) || transport_.life_of(turn) != life) {
          progress("control: {} went while it was its turn (tick {}); the team replans", turn,
                   tick_);
          turn_lost_ = true;
          return std::nullopt;
        }
        continue;
      }
      if (!m) {
        result_.unavailable = true;
        result_.reason = fmt::format("no party answered within {} s at tick {}",
                                     options_.reply_timeout.count() / 1000.0, tick_);
        return std::nullopt;
      }
      if (is_late(*m)) continue;
      if (!from.empty() && m->kind == MessageKind::TickDone && m->from != from) continue;
      try {
        if (take(*m)) return m;
      } catch (const nlohmann::json::exception& e) {
        progress("control: ignored {} {} from {}: {}", message_kind_name(m->kind), m->id, m->from,
                 e.what());
      } catch (const pddl::AtomSyntaxError& e) {  // an act whose action is no atom
        progress("control: ignored {} {} from {}: {}", message_kind_name(m->kind), m->id, m->from,
                 e.what());
      }
    }
  }

  // One message while Control waits for the end of a tick: true when it is that end.
  bool take(const Message& m) {
    switch (m.kind) {
      case MessageKind::TickDone:
        return !m.body.contains("report");  // a report comes late, after a stop
      case MessageKind::Act:
        execute(m);
        return false;
      case MessageKind::NewPlan:
        if (result_.plans_made++ == 0) result_.plan_cost = m.body.value("cost", 0LL);
        take_plan(m);
        return false;
      case MessageKind::Recovery:
        upcoming_.clear();
        for (const std::string& a : string_list(m.body.value("actions", nlohmann::json())))
          upcoming_.push_back(a);
        for (int i = std::max(0, m.body.value("resume_step", 0));
             i < static_cast<int>(plan_.size()); ++i)
          upcoming_.push_back(plan_[i]);
        return false;
      default:
        return false;
    }
  }

  // A message of an earlier tick than Control's (from a party that was cut off, or gone and
  // back): the world and the plan have moved on, it is not acted upon.
  bool is_late(const Message& m) const {
    const bool acts = m.kind == MessageKind::Act || m.kind == MessageKind::TickDone ||
                      m.kind == MessageKind::NewPlan || m.kind == MessageKind::Recovery;
    if (!acts || m.tick >= tick_) return false;
    progress("control: ignored a late {} {} from {} (tick {}, now {})", message_kind_name(m.kind),
             m.id, m.from, m.tick, tick_);
    return true;
  }

  // The agent of `action`: the first of the team among its arguments ("" for none).
  std::string agent_of(const std::string& action) const {
    const std::vector<std::string>& team = options_.parties.team;
    std::size_t pos = 0;
    try {
      for (const std::string& arg : pddl::read_atom(action, pos, "action").args)
        if (std::find(team.begin(), team.end(), arg) != team.end()) return arg;
    } catch (const pddl::AtomSyntaxError&) {
    }
    return {};
  }
  // The party that deliberates for `action`: its agent, the lead for an action of nobody's,
  // the monitor with one monitor.
  std::string deliberates(const std::string& action) const {
    if (options_.parties.composition == Composition::OneMonitor) return kMonitorName;
    const std::string agent = agent_of(action);
    return agent.empty() ? parties_.front().name : agent;
  }
  std::string party_at_turn() const {
    return upcoming_.empty() ? parties_.front().name : deliberates(upcoming_.front());
  }

  // Why the plan cannot go on as it is: the party whose turn it is (the agent of the next
  // action, or the monitor, who holds the plan) is gone or has restarted since the plan was
  // made (a new life holds no plan). Asked at its turn only: a party cut off for a while,
  // or slow to be heard on a loaded machine, costs a replan only when it is needed. In
  // process, never.
  std::optional<std::string> team_change() const {
    const std::string p = party_at_turn();
    if (!transport_.present(p)) return p + " is gone";
    // With one monitor, also the executor of the next action (it holds no plan: only its
    // being there matters).
    if (options_.parties.composition == Composition::OneMonitor && !upcoming_.empty())
      if (const std::string executor = agent_of(upcoming_.front());
          !executor.empty() && !transport_.present(executor))
        return executor + " is gone";
    const auto life = lives_.find(p);
    if (life != lives_.end() && transport_.life_of(p) != life->second) return p + " restarted";
    return std::nullopt;
  }

  // Asks the first party there that can plan for a new plan from the world as it is;
  // its tick-done (with the failure `why`, fixed by replanning or not), or nullopt when
  // nobody can plan within the reply timeout (or the one asked went meanwhile: turn_lost_).
  std::optional<Message> replan_for(const std::string& why) {
    const auto deadline = std::chrono::steady_clock::now() + options_.reply_timeout;
    for (;;) {
      for (const Party& p : parties_)
        if (p.role != Role::Executor && transport_.present(p.name)) {
          progress("control: {}; {} replans from the world as it is", why, p.name);
          send(MessageKind::ReplanRequest, p.name,
               {{"reason", why}, {"atoms", world_.true_atoms()}});
          return await_tick_done(p.name);
        }
      if (std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(kGoneCheck);
    }
    result_.unavailable = true;
    result_.reason = fmt::format("{}, and no party that can plan is there", why);
    return std::nullopt;
  }

  // Sleeps until this tick's start on the clock of --tick-seconds.
  void pace() {
    const double start = tick_ * options_.tick_seconds;
    const double wait = start - timer_.seconds() + result_.preparation_s;
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }

  bool record_failure(const Message& done) {
    const nlohmann::json& f = done.body["failure"];
    if (!f.is_object()) return true;  // not a failure Control can read: nothing to record
    FailureRecord record;
    record.tick = tick_;
    record.agent = done.from;
    record.what = f.value("what", "");
    const nlohmann::json time = done.body.value("time", nlohmann::json::object());
    record.deliberation_s = time.value("deliberation_s", 0.0);
    record.deliberation_cpu_s = time.value("deliberation_cpu_s", 0.0);
    const std::string by = f.value("fixed_by", "not-fixed");
    for (FixedBy b : {FixedBy::TPrime, FixedBy::Online, FixedBy::OtherAgent, FixedBy::Replan,
                      FixedBy::NotFixed})
      if (by == fixed_by_name(b)) record.fixed_by = b;
    result_.failures.push_back(record);
    if (record.fixed_by != FixedBy::NotFixed) return true;
    result_.reason = "not fixed: " + f.value("reason", record.what);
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
      send(MessageKind::Stop, party.name, {{"status", status}});
      for (;;) {
        auto m = transport_.receive(kControlName, std::chrono::milliseconds(2000));
        if (!m) break;
        if (m->kind == MessageKind::TickDone && m->body.contains("report") &&
            m->from == party.name) {
          nlohmann::json report = m->body.value("time", nlohmann::json::object());
          report.erase("sent_us");  // when it was sent, not what it reports
          result_.agents[m->from] = report;
          break;
        }
      }
    }
    return result_;
  }

  void take_plan(const Message& m) {
    for (const Party& p : parties_) lives_[p.name] = transport_.life_of(p.name);
    plan_ = string_list(m.body.value("plan", nlohmann::json()));
    upcoming_.assign(plan_.begin(), plan_.end());
    view_.reset();
    if (options_.random.event_rate <= 0) return;
    // The random model changes variables the rest of the plan reads: Control grounds the
    // plan's task as well.
    sas::PddlText now = pddl_;
    if (m.body.contains("state")) {
      now.problem = problem_from_state(pddl_, string_list(m.body["state"]));
      now.problem_file = "the simulated world";
    }
    std::string why_not;
    view_ = AgentPlan::translate(now, options_.parties.team, limits_, why_not);
  }

  void execute(const Message& act) {
    const std::string text = act.body.value("action", "");
    result_.executed_cost += act.body.value("cost", 0LL);
    if (!upcoming_.empty() && upcoming_.front() == text) upcoming_.pop_front();
    if (!no_effect_injected(text)) {
      std::size_t pos = 0;
      const pddl::AtomText atom = pddl::read_atom(text, pos, "action");
      if (const auto refused = world_.apply({atom.name, atom.args, 0, 0}, tick_ + 1))
        send(MessageKind::Event, act.from, {{"refused", text}, {"why", refused->message}}, "world");
    }
    send(MessageKind::Sensed, act.from, {{"action", text}, {"atoms", world_.true_atoms()}});
  }

  void set_world_atom(const std::string& atom, bool value, const std::string& cause) {
    world_.set_atom(atom, value);
    send(MessageKind::Event, "all", {{"atom", atom}, {"value", value}, {"cause", cause}}, "world");
  }

  void inject_events() {
    for (const ScenarioEvent& e : options_.scenario)
      if (e.tick == tick_ && e.kind == ScenarioEvent::Kind::SetAtom)
        set_world_atom(e.atom, e.value, e.key);
    if (options_.random.event_rate > 0 && uniform() < options_.random.event_rate) random_event();
  }

  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

  // A variable the rest of the plan reads takes another value.
  void random_event() {
    if (!view_) return;
    const sas::Task& task = view_->task();
    std::vector<int> vars;
    for (const std::string& a : upcoming_)
      if (const auto op = view_->operator_of(a))
        for (const sas::Fact& f : task.operators[*op].preconditions) vars.push_back(f.var);
    if (vars.empty()) return;
    const int var = vars[rng_() % vars.size()];
    const auto& values = task.variables[var].values;
    if (values.size() < 2) return;
    const Observation now = view_->sense(world_.true_atoms());
    if (now.outside()) return;
    int value = static_cast<int>(rng_() % (values.size() - 1));
    if (value >= now.state[var]) ++value;
    const std::string old_atom = sas::value_name_to_pddl(values[now.state[var]]);
    const std::string new_atom = sas::value_name_to_pddl(values[value]);
    if (old_atom.front() == '(' && old_atom.rfind("(not ", 0) != 0)
      set_world_atom(old_atom, false, "random");
    if (new_atom.front() == '(' && new_atom.rfind("(not ", 0) != 0)
      set_world_atom(new_atom, true, "random");
  }

  bool no_effect_injected(const std::string& text) {
    for (std::size_t k = 0; k < options_.scenario.size(); ++k) {
      const ScenarioEvent& e = options_.scenario[k];
      if (e.kind == ScenarioEvent::Kind::NoEffect && pending_no_effect_[k] && e.tick <= tick_ &&
          e.action == text) {
        pending_no_effect_[k] = 0;
        return true;
      }
    }
    return options_.random.no_effect > 0 && uniform() < options_.random.no_effect;
  }

  const sas::PddlText& pddl_;
  const SimulateOptions& options_;
  Transport& transport_;
  ResourceLimits& limits_;
  std::vector<Party> parties_;
  pddl::ParsedTask parsed_;
  validate::Execution world_;
  std::mt19937_64 rng_;
  std::vector<char> pending_no_effect_;
  std::vector<std::string> plan_;     // the team's plan, as the last new plan said
  std::deque<std::string> upcoming_;  // the actions still to run, as Control sees them
  std::optional<AgentPlan> view_;     // the plan's task, for the random model
  SimulateResult result_;
  Timer timer_;
  int tick_ = 0;
  // How often a wait looks whether the party it waits for is still there (over a broker).
  static constexpr std::chrono::milliseconds kGoneCheck{250};
  std::map<std::string, std::string> lives_;  // each party's life when the plan was made
  bool turn_lost_ = false;                    // the party waited for went: the tick was given up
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
