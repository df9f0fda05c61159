#include "reactive/control/simulate.h"

#include <fmt/format.h>

#include <deque>
#include <memory>
#include <optional>
#include <thread>

#include "core/error.h"
#include "core/progress.h"
#include "parser/atom_text.h"
#include "reactive/control/simulation.h"
#include "reactive/observation/reground.h"
#include "reactive/transport/protocol.h"
#include "sas/translate.h"

namespace mars::reactive {

double SimulateResult::deliberation_total_s() const {
  double total = 0;
  for (const FailureRecord& f : failures) total += f.deliberation_s;
  return total;
}

double SimulateResult::deliberation_cpu_total_s() const {
  double total = 0;
  for (const FailureRecord& f : failures) total += f.deliberation_cpu_s;
  return total;
}

namespace {

// One part of a party's report (PlanningAgent::report), 0 when it reports none.
double part_of(const Timings& report, const char* part) {
  const auto it = report.find(part);
  return it == report.end() ? 0.0 : it->second;
}

}  // namespace

double SimulateResult::rebuild_total_s() const {
  double rebuild = 0;
  for (const auto& [name, report] : agents)
    rebuild += part_of(report, "rebuild_s") + part_of(report, "translate_s");
  return rebuild;
}

// What the parties spent beside deliberation (PlanningAgent::report), in CPU seconds of the
// threads that did it: their first T's (preparation), and the T's built again on later plans
// with the grounding of those plans' tasks (rebuild).
double SimulateResult::preparation_cpu_s() const {
  double total = 0;
  for (const auto& [name, report] : agents) total += part_of(report, "prepare_cpu_s");
  return total;
}

double SimulateResult::rebuild_cpu_s() const {
  double total = 0;
  for (const auto& [name, report] : agents)
    total += part_of(report, "rebuild_cpu_s") + part_of(report, "translate_cpu_s");
  return total;
}

double SimulateResult::cpu_total_s() const {
  return preparation_cpu_s() + rebuild_cpu_s() + deliberation_cpu_total_s();
}

int SimulateResult::busy_ticks(const std::string& line) {
  return static_cast<int>(std::count_if(line.begin(), line.end(),
                                        [](char c) { return c == 'a' || c == 'n' || c == 'f'; }));
}

nlohmann::json SimulateResult::summary() const {
  nlohmann::json fixed = nlohmann::json::object(), seconds = nlohmann::json::object();
  for (FixedBy by : kAllFixedBy) {
    fixed[fixed_by_name(by)] = 0;
    seconds[fixed_by_name(by)] = 0.0;
  }
  nlohmann::json list = nlohmann::json::array();
  for (const FailureRecord& f : failures) {
    list.push_back({{"tick", f.tick},
                    {"agent", f.agent},
                    {"what", f.what},
                    {"fixed_by", fixed_by_name(f.fixed_by)},
                    {"deliberation_s", f.deliberation_s},
                    {"deliberation_cpu_s", f.deliberation_cpu_s}});
    fixed[fixed_by_name(f.fixed_by)] = fixed[fixed_by_name(f.fixed_by)].get<int>() + 1;
    seconds[fixed_by_name(f.fixed_by)] =
        seconds[fixed_by_name(f.fixed_by)].get<double>() + f.deliberation_s;
  }
  nlohmann::json agents_json = nlohmann::json::object();
  for (const auto& [name, report] : agents) agents_json[name] = report;
  nlohmann::json out = {{"status", status()},
                        {"ticks", ticks},
                        {"failures", failures.size()},
                        {"failure_list", list},
                        {"fixed_by", fixed},
                        {"deliberation_s", seconds},
                        {"deliberation_total_s", deliberation_total_s()},
                        {"deliberation_cpu_total_s", deliberation_cpu_total_s()},
                        {"rebuild_total_s", rebuild_total_s()},
                        {"preparation_cpu_s", preparation_cpu_s()},
                        {"rebuild_cpu_s", rebuild_cpu_s()},
                        {"cpu_total_s", cpu_total_s()},
                        {"executed_cost", executed_cost},
                        {"plan_cost", plan_cost},
                        {"plans_made", plans_made},
                        {"preparation_s", preparation_s},
                        {"makespan", makespan},
                        {"agents", agents_json}};
  // Per agent its ticks busy (acting, or handling a failure) and idle, and the line of what
  // it did each tick: the executed schedule.
  nlohmann::json per_agent = nlohmann::json::object();
  for (const auto& [name, line] : timeline) {
    const int busy = busy_ticks(line);
    per_agent[name] = {{"busy_ticks", busy},
                       {"idle_ticks", static_cast<int>(line.size()) - busy},
                       {"timeline", line}};
  }
  out["per_agent"] = per_agent;
  if (!lost.empty()) out["lost"] = lost;
  if (!rejoined.empty()) out["rejoined"] = rejoined;
  if (!reason.empty()) out["reason"] = reason;
  return out;
}

namespace {

class Control {
 public:
  Control(const sas::PddlText& pddl, const SimulateOptions& options, Transport& transport,
          ResourceLimits& limits, World& world)
      : pddl_(pddl),
        options_(options),
        transport_(transport),
        limits_(limits),
        parties_(parties_of(options.parties)),
        world_(world) {
    for (const Party& p : parties_)
      if (p.role != Role::Monitor) result_.timeline[p.name] = "";
  }

  SimulateResult run() {
    // The lead's planning agent makes the first plan; every agent builds its T' on it
    // before execution, as in the paper.
    send(MessageKind::ReplanRequest, parties_.front().name,
         ReplanRequestBody{ReplanReason::Start, {}, {}});
    const auto start = await_tick_done(parties_.front().name);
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
      if (!take_lost()) return stop();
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
      if (!run_tick()) return stop();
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
  struct Acted {
    std::string party;
    ActBody act;
  };

  template <typename Body>
  void send(MessageKind kind, const std::string& to, const Body& body,
            const std::string& from = kControlName) {
    Message m{kind, tick_, from, to, to_body(body), {}};
    stamp_sent(m);
    transport_.send(std::move(m));
  }

  // One tick: every party in the team's order checks its monitor parameters (and handles
  // a failure), then every party acts when its next step is free; the world applies the
  // acts of the tick in the team's order, and each party that acted senses the outcome.
  bool run_tick() {
    send(MessageKind::Tick, "all", TickBody{world_.atoms()});
    if (!rejoin()) return false;
    std::map<std::string, char> did;
    for (const Party& party : active_parties()) {
      send(MessageKind::Turn, party.name, TurnBody{TurnPhase::Monitor});
      const auto done = await_tick_done(party.name);
      if (!done) return lose(party.name);
      if (done->failure) {
        did[party.name] = 'f';
        if (!record_failure(*done, party.name)) return false;
      }
    }
    std::vector<Acted> acts;
    std::vector<std::string> executors;  // one monitor: those it gave an action
    for (const Party& party : active_parties()) {
      if (party.role == Role::Executor) continue;
      if (!take_turn(party.name, acts, did, executors)) return lose(party.name);
    }
    for (const std::string& executor : executors)
      if (!take_turn(executor, acts, did, executors)) return lose(executor);
    apply(acts);
    const bool one_monitor = options_.parties.composition == Composition::OneMonitor;
    const std::vector<std::string> sensed = world_.atoms();
    for (const Acted& a : acts) {
      send(MessageKind::Sensed, a.party, SensedBody{a.act.action, sensed});
      // With one monitor, the executor's observation goes to the monitor, which answers.
      const auto done = await_tick_done(one_monitor ? kMonitorName : a.party);
      if (!done) return lose(a.party);
      if (done->state == TickState::Pending) {
        if (did[a.party] == 'a') did[a.party] = 'n';
      } else if (const auto it = std::find(upcoming_.begin(), upcoming_.end(), a.act.action);
                 it != upcoming_.end()) {
        upcoming_.erase(it);  // it ran as it should
      }
    }
    for (auto& [name, line] : result_.timeline) {
      const auto it = did.find(name);
      line += it == did.end() ? '.' : it->second;
    }
    return take_lost();
  }

  // The agents whose executors the world lost: lost parties, for whom the others plan again
  // (once for all of them). False when the run cannot go on.
  bool take_lost() {
    std::vector<World::Lost> gone;
    for (const World::Lost& g : world_.take_lost())
      if (std::find(result_.lost.begin(), result_.lost.end(), g.agent) == result_.lost.end())
        gone.push_back(g);
    if (gone.empty()) return true;
    std::vector<std::string> names;
    for (const World::Lost& g : gone) {
      progress("control: the executor of {} is gone at tick {}: {}", g.agent, tick_, g.why);
      names.push_back(g.agent);
    }
    result_.reason = fmt::format("the executor of {} is gone at tick {}: {}",
                                 fmt::join(names, ", "), tick_, gone.front().why);
    result_.unavailable = true;
    const auto left = std::count_if(parties_.begin(), parties_.end(), [&](const Party& p) {
      return p.role != Role::Monitor &&
             std::find(result_.lost.begin(), result_.lost.end(), p.name) == result_.lost.end() &&
             std::find(names.begin(), names.end(), p.name) == names.end();
    });
    if (left == 0) {  // nobody is left to act
      result_.lost.insert(result_.lost.end(), names.begin(), names.end());
      return false;
    }
    result_.lost.insert(result_.lost.end(), names.begin(), names.end() - 1);
    return lose(names.back());
  }

  // The act turn of `name`: its act, or what it says instead.
  bool take_turn(const std::string& name, std::vector<Acted>& acts,
                 std::map<std::string, char>& did, std::vector<std::string>& executors) {
    send(MessageKind::Turn, name, TurnBody{TurnPhase::Act});
    auto m = await_reply(name);
    if (!m) return false;
    if (m->kind == MessageKind::Act) {
      acts.push_back({m->from, read_act(*m)});
      if (!did.count(m->from)) did[m->from] = 'a';
      return true;
    }
    const TickDoneBody done = read_tick_done(*m);
    for (const std::string& e : done.orders) executors.push_back(e);
    if (done.state == TickState::Waits || done.state == TickState::Pending) did.emplace(name, 'w');
    return true;
  }

  std::vector<Party> active_parties() const {
    std::vector<Party> out;
    for (const Party& p : parties_)
      if (std::find(result_.lost.begin(), result_.lost.end(), p.name) == result_.lost.end())
        out.push_back(p);
    return out;
  }

  // A party that does not answer, or whose presence is gone: the others plan again without
  // it (the first agent still there plans). Without anyone left to plan, the run ends.
  bool lose(const std::string& name) {
    if (name == kMonitorName || options_.parties.team.empty()) return false;
    result_.lost.push_back(name);
    progress("control: {} is gone at tick {}; the others plan again without it", name, tick_);
    result_.unavailable = false;
    result_.reason.clear();
    for (const Party& p : active_parties()) {
      if (p.role == Role::Executor || !transport_.present(p.name)) continue;
      const std::string what = name + " is gone";
      send(MessageKind::ReplanRequest, p.name,
           ReplanRequestBody{ReplanReason::Lost, what, result_.lost});
      const auto done = await_tick_done(p.name, what);
      if (!done) return false;
      // No plan without it: a party that crashed may be started again (a supervisor, the
      // long-day bench); the run waits a while for one to come back before it gives up.
      if (done->failure && done->failure->fixed_by == FixedBy::NotFixed && await_return(name)) {
        progress("control: no plan without {}; it is back, the team plans with it", name);
        return rejoin();
      }
      if (done->failure) return record_failure(*done, p.name);
      return true;
    }
    result_.reason = "every party is gone";
    return false;
  }

  // Over a broker a party that was lost can come back (cut off for a while, or started
  // again), and a party can restart between two of its turns (a new life holds no plan):
  // then the team plans again from the world as it is (the tick's, just sent), with it.
  // Asked once a tick; in process, never (life_of() is "" there).
  bool rejoin() {
    std::vector<std::string> back;
    std::string what;
    for (const Party& p : parties_) {
      const std::string life = transport_.life_of(p.name);
      if (life.empty() || !transport_.present(p.name)) continue;
      const auto lost = std::find(result_.lost.begin(), result_.lost.end(), p.name);
      const auto known = lives_.find(p.name);
      if (lost != result_.lost.end()) {
        result_.lost.erase(lost);
        what = p.name + " is back";
      } else if (known == lives_.end() || known->second != life) {
        what = p.name + " restarted";
      } else {
        continue;
      }
      back.push_back(p.name);
      result_.rejoined.push_back(p.name);
    }
    if (back.empty()) return true;
    if (back.size() > 1) what = fmt::format("{} are back", fmt::join(back, ", "));
    progress("control: {} at tick {}; the team plans again with {}", what, tick_,
             back.size() > 1 ? "them" : "it");
    // A new life that joined after this tick's broadcast holds no world yet: the tick again,
    // to it (the long-day bench's restarted lead planned from nothing: "no relaxed solution").
    for (const std::string& name : back) send(MessageKind::Tick, name, TickBody{world_.atoms()});
    for (const Party& p : active_parties()) {
      if (p.role == Role::Executor || !transport_.present(p.name)) continue;
      send(MessageKind::ReplanRequest, p.name,
           ReplanRequestBody{ReplanReason::Rejoin, what, result_.lost});
      const auto done = await_tick_done(p.name, what);
      if (!done) return lose(p.name);
      if (done->failure) return record_failure(*done, p.name);
      return true;
    }
    return true;
  }

  // Whether the lost party `name` is present again within --return-wait. Over a broker only:
  // a transport that cannot tell lives apart cannot lose a party and get it back.
  bool await_return(const std::string& name) const {
    const auto known = lives_.find(name);
    if (known == lives_.end() || known->second.empty()) return false;
    const auto deadline = std::chrono::steady_clock::now() + options_.return_wait;
    while (std::chrono::steady_clock::now() < deadline) {
      if (transport_.present(name)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    return false;
  }

  // A message of an earlier tick than Control's that would act on the run (from a party
  // that was cut off, or the last words of an earlier life): the world and the plan have
  // moved on, it is not taken.
  bool is_late(const Message& m) const {
    const bool acts = m.kind == MessageKind::Act || m.kind == MessageKind::TickDone ||
                      m.kind == MessageKind::NewPlan || m.kind == MessageKind::Recovery;
    if (!acts || m.tick >= tick_) return false;
    progress("control: ignored a late {} {} from {} (tick {}, now {})", message_kind_name(m.kind),
             m.id, m.from, m.tick, tick_);
    return true;
  }

  // The next message for Control from `party` ("" for anyone) that answers a turn (an act
  // or a tick-done), meanwhile keeping Control's view of the plan. nullopt when none came
  // in time, or the party's presence is gone.
  std::optional<Message> await_reply(const std::string& party) {
    const auto deadline = std::chrono::steady_clock::now() + options_.reply_timeout;
    // The life asked: one that restarted meanwhile (present again, with another session)
    // will not answer what the earlier one was asked, and is gone as that one.
    const std::string life = party.empty() ? std::string() : transport_.life_of(party);
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      auto m = left.count() > 0 ? transport_.receive(
                                      kControlName, std::min(left, std::chrono::milliseconds(1000)))
                                : std::nullopt;
      if (!m) {
        const bool gone =
            !party.empty() && (!transport_.present(party) || transport_.life_of(party) != life);
        // In process every party has run and none answered (one that could not read its turn
        // logs "ignored" and says nothing): waiting out the reply timeout would only spin.
        const bool silent = !transport_.may_deliver_later();
        if (left.count() > 0 && !gone && !silent) continue;
        result_.unavailable = true;
        result_.reason =
            gone     ? fmt::format("{} is gone (its presence was lost) at tick {}", party, tick_)
            : silent ? fmt::format(
                           "{} did not answer its turn at tick {} (in process nothing "
                           "else can come: it ignored the turn, see its log)",
                           party.empty() ? "no party" : party, tick_)
                     : fmt::format("no party answered within {} s at tick {}",
                                   options_.reply_timeout.count() / 1000.0, tick_);
        return std::nullopt;
      }
      if (is_late(*m)) continue;
      try {
        if (take(*m)) {
          // Only the party whose turn it is answers it (a copy, or a peer out of turn,
          // would put another's act into the tick).
          if (party.empty() || m->from == party) return m;
          progress("control: ignored {} {} from {}: it is {}'s turn", message_kind_name(m->kind),
                   m->id, m->from, party);
        }
      } catch (const InputError& e) {
        progress("control: ignored {} {} from {}: {}", message_kind_name(m->kind), m->id, m->from,
                 e.what());
      } catch (const pddl::AtomSyntaxError& e) {  // an act whose action is no atom
        progress("control: ignored {} {} from {}: {}", message_kind_name(m->kind), m->id, m->from,
                 e.what());
      }
    }
  }

  // `answering`: the `what` of a replan-request, which its answer's failure repeats; any
  // other tick-done of the party is one it sent before (a party taken for gone while it was
  // only slow answers the turn it had) and is not this answer.
  std::optional<TickDoneBody> await_tick_done(const std::string& party,
                                              const std::string& answering = {}) {
    for (;;) {
      auto m = await_reply(party);
      if (!m) return std::nullopt;
      if (m->kind != MessageKind::TickDone) {
        progress("control: ignored an act of {} out of its turn", m->from);
        continue;
      }
      TickDoneBody done = read_tick_done(*m);
      if (answering.empty() || (done.failure && done.failure->what == answering)) return done;
      progress("control: ignored {} {} from {}: an earlier answer, not to \"{}\"",
               message_kind_name(m->kind), m->id, m->from, answering);
    }
  }

  // One message while Control waits: true when it answers a turn.
  bool take(const Message& m) {
    switch (m.kind) {
      case MessageKind::TickDone:
        return !read_tick_done(m).report;  // a report comes late, after a stop
      case MessageKind::Act: {
        std::size_t pos = 0;  // the world applies it as an atom: one that is none is ignored
        pddl::read_atom(read_act(m).action, pos, "action");
        return true;
      }
      case MessageKind::NewPlan: {
        const NewPlanBody plan = read_new_plan(m);
        take_plan(plan);
        if (result_.plans_made++ == 0) {
          result_.plan_cost = plan.cost;
          std::string why_not;
          if (view_ && view_->adopt_plan(plan.plan, plan.cost, why_not)) {
            result_.makespan = view_->progress().schedule().makespan;
            keep_planned(*view_);
          }
        }
        return false;
      }
      case MessageKind::Recovery: {
        const RecoveryBody recovery = read_recovery(m);
        upcoming_.assign(recovery.plan.begin(), recovery.plan.end());
        return false;
      }
      default:
        return false;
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
    record.fixed_by = f.fixed_by;
    result_.failures.push_back(record);
    if (record.fixed_by != FixedBy::NotFixed) return true;
    result_.reason = "not fixed: " + (f.reason.empty() ? record.what : f.reason);
    return false;
  }

  // The first plan's schedule, for the report.
  void keep_planned(const AgentPlan& plan) {
    const Schedule& schedule = plan.progress().schedule();
    for (int step = 0; step < plan.steps(); ++step) {
      const int agent = plan.progress().agent_of_step(step);
      const auto& agents = plan.team().agents;
      result_.planned.push_back(
          {agent >= 0 && agent < static_cast<int>(agents.size()) ? agents[agent] : "agent",
           plan.step_action(step), schedule.time[step]});
    }
  }

  // Tells each party in turn that the run is over and takes its report: one at a time, so
  // the events come in the same order whatever carries them; one that is gone does not
  // hold the end up.
  SimulateResult stop() {
    transport_.settle();
    const std::string status = result_.goal_reached ? "goal-reached" : "failed";
    world_.finish(status);
    for (const Party& party : active_parties()) {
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
          result_.agents[m->from] = std::move(done.time);
          break;
        } catch (const InputError& e) {
          progress("control: ignored the report {} from {}: {}", m->id, m->from, e.what());
        }
      }
    }
    return result_;
  }

  void take_plan(const NewPlanBody& plan) {
    for (const Party& p : parties_) lives_[p.name] = transport_.life_of(p.name);
    upcoming_.assign(plan.plan.begin(), plan.plan.end());
    world_.new_plan(plan);
    // Control grounds the plan's task too: to check that the acts of one tick do not
    // interfere.
    sas::PddlText now = pddl_;
    if (plan.state) {
      now.problem = problem_from_state(pddl_, *plan.state);
      now.problem_file = "the simulated world";
    }
    std::string why_not;
    view_ = AgentPlan::translate(now, options_.parties.team, limits_, why_not);
  }

  // Two acts of one tick must not touch a variable one of them writes: else the order
  // they are applied in would matter, and the schedule was wrong.
  void check_interference(const std::vector<Acted>& acts) const {
    if (!view_ || acts.size() < 2) return;
    const sas::Task& task = view_->task();
    std::vector<std::pair<std::vector<int>, std::vector<int>>> touched;  // reads, writes
    for (const Acted& a : acts) {
      const auto op = view_->operator_of(a.act.action);
      if (!op) return;
      std::vector<int> reads, writes;
      for (const sas::Fact& f : task.operators[*op].preconditions) reads.push_back(f.var);
      for (const sas::Effect& e : task.operators[*op].effects) {
        writes.push_back(e.var);
        for (const sas::Fact& c : e.conditions) reads.push_back(c.var);
      }
      touched.push_back({reads, writes});
    }
    const auto meets = [](const std::vector<int>& a, const std::vector<int>& b) {
      for (int x : a)
        if (std::find(b.begin(), b.end(), x) != b.end()) return true;
      return false;
    };
    for (std::size_t i = 0; i < acts.size(); ++i)
      for (std::size_t j = i + 1; j < acts.size(); ++j)
        if (meets(touched[i].second, touched[j].first) ||
            meets(touched[i].second, touched[j].second) ||
            meets(touched[j].second, touched[i].first))
          throw InternalError(
              fmt::format("tick {}: {} and {} interfere, yet the schedule has them "
                          "at one time",
                          tick_, acts[i].act.action, acts[j].act.action));
  }

  // What the world says, from "world".
  World::Emit emit() {
    return [this](const std::string& to, const EventBody& event) {
      send(MessageKind::Event, to, event, "world");
    };
  }

  // The world runs the acts of one tick, in the team's order.
  void apply(const std::vector<Acted>& acts) {
    check_interference(acts);
    std::vector<WorldAct> run;
    for (const Acted& a : acts) {
      result_.executed_cost += a.act.cost;
      run.push_back({a.party, a.act.action});
    }
    world_.apply(tick_, run, emit());
  }

  void inject_events() { world_.begin_tick(tick_, upcoming_, emit()); }

  const sas::PddlText& pddl_;
  const SimulateOptions& options_;
  Transport& transport_;
  ResourceLimits& limits_;
  std::vector<Party> parties_;
  World& world_;
  std::deque<std::string> upcoming_;  // the actions still to run, as Control sees them
  std::optional<AgentPlan> view_;     // the plan's task, to check the acts of a tick
  SimulateResult result_;
  Timer timer_;
  int tick_ = 0;
  double next_progress_s_ = 2;
  std::map<std::string, std::string> lives_;  // each party's life when the plan was made
};

}  // namespace

SimulateResult run_control(const sas::PddlText& pddl, const SimulateOptions& options,
                           Transport& transport, ResourceLimits& limits, World& world) {
  Control control(pddl, options, transport, limits, world);
  return control.run();
}

SimulateResult run_control(const sas::PddlText& pddl, const SimulateOptions& options,
                           Transport& transport, ResourceLimits& limits) {
  Simulation world(pddl, options.parties.team, options.scenario, options.random, limits);
  return run_control(pddl, options, transport, limits, world);
}

SimulateResult simulate(const sas::PddlText& pddl, const SimulateOptions& options,
                        InProcessBus& bus, ResourceLimits& limits) {
  Simulation world(pddl, options.parties.team, options.scenario, options.random, limits);
  return run_in_process(pddl, options, bus, limits, world);
}

SimulateResult run_in_process(const sas::PddlText& pddl, const SimulateOptions& options,
                              InProcessBus& bus, ResourceLimits& limits, World& world) {
  bus.join(kControlName);
  std::vector<std::unique_ptr<AgentNode>> nodes;
  for (const Party& party : parties_of(options.parties)) {
    nodes.push_back(std::make_unique<AgentNode>(party, pddl, options.parties, bus, limits));
    AgentNode* node = nodes.back().get();
    bus.join(party.name, [node](const Message& m) { node->handle(m); });
  }
  return run_control(pddl, options, bus, limits, world);
}

}  // namespace mars::reactive
