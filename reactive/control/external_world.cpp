#include "reactive/control/external_world.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <unordered_set>

#include "core/error.h"
#include "core/progress.h"
#include "parser/atom_text.h"
#include "sas/task.h"

namespace mars::reactive {

namespace {

std::string executor_label(const std::vector<std::string>& agents) {
  return agents.empty() ? std::string("sensor") : fmt::format("{}", fmt::join(agents, ","));
}

std::string seconds_text(std::chrono::milliseconds ms) {
  return fmt::format("{:g} s", static_cast<double>(ms.count()) / 1000.0);
}

std::string absolute(const std::string& path) {
  std::error_code ec;
  const auto p = std::filesystem::absolute(path, ec);
  return ec ? path : p.string();
}

}  // namespace

ExternalWorld::ExternalWorld(const sas::PddlText& pddl, std::vector<std::string> team,
                             std::vector<ExecutorEndpoint> executors, ExecutorOptions options,
                             ResourceLimits& limits)
    : pddl_(pddl),
      team_(std::move(team)),
      options_(options),
      parsed_(pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file)),
      belief_(parsed_.domain, parsed_.problem) {
  std::string why_not;
  task_ = AgentPlan::translate(pddl_, {}, limits, why_not);
  if (task_)
    for (const sas::Variable& var : task_->task().variables) {
      std::vector<std::string> atoms;
      for (const std::string& value : var.values)
        if (value.rfind("Atom ", 0) == 0)
          atoms.push_back(pddl::normalize_atom(sas::value_name_to_pddl(value)));
      if (atoms.size() < 2) continue;
      for (const std::string& atom : atoms)
        for (const std::string& other : atoms)
          if (other != atom) rivals_[atom].push_back(other);
    }
  for (ExecutorEndpoint& x : executors) {
    Endpoint e;
    e.agents = std::move(x.agents);
    e.name = fmt::format("the {} of {} ({})", e.agents.empty() ? "sensor" : "executor",
                         e.agents.empty() ? std::string("the world") : executor_label(e.agents),
                         x.link->describe());
    e.link = std::move(x.link);
    endpoints_.push_back(std::move(e));
  }
  for (const std::string& agent : team_) {
    const auto count = std::count_if(endpoints_.begin(), endpoints_.end(), [&](const Endpoint& e) {
      return std::find(e.agents.begin(), e.agents.end(), agent) != e.agents.end();
    });
    if (count != 1)
      throw UsageError(fmt::format("agent {} has {} executors (it needs one)", agent, count));
  }
  for (const Endpoint& e : endpoints_)
    for (const std::string& agent : e.agents)
      if (std::find(team_.begin(), team_.end(), agent) == team_.end())
        throw UsageError(
            fmt::format("{} is given agent {}, which is not in the team", e.name, agent));
}

ExternalWorld::~ExternalWorld() {
  for (Endpoint& e : endpoints_)
    if (!e.gone) e.link->close(std::chrono::milliseconds(0));
}

ExternalWorld::Endpoint* ExternalWorld::endpoint_of(const std::string& agent) {
  for (Endpoint& e : endpoints_)
    if (std::find(e.agents.begin(), e.agents.end(), agent) != e.agents.end()) return &e;
  return nullptr;
}

void ExternalWorld::connect() {
  const auto deadline = Clock::now() + options_.wait_ready;
  const auto left = [&] {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
  };
  for (Endpoint& e : endpoints_)
    if (!e.link->wait_connected(left()))
      throw UnavailableError(fmt::format("{} is not there: no connection within {}", e.name,
                                         seconds_text(options_.wait_ready)));
  for (Endpoint& e : endpoints_)
    e.link->send(
        hello_line({e.agents, team_, absolute(pddl_.domain_file), absolute(pddl_.problem_file)}));
  for (Endpoint& e : endpoints_) {
    const ExecutorLink::Received r = e.link->receive(left());
    if (r.status == ExecutorLink::Received::Status::Gone)
      throw UnavailableError(fmt::format("{} is gone before it was ready: {}", e.name, r.why));
    if (r.status == ExecutorLink::Received::Status::Timeout)
      throw UnavailableError(
          fmt::format("{} did not say ready within {}", e.name, seconds_text(options_.wait_ready)));
    ExecutorAnswer ready;
    try {
      ready = read_executor_answer(r.line, e.name);
    } catch (const InputError& error) {
      throw UnavailableError(
          fmt::format("{} answered hello with no ready: {}", e.name, error.what()));
    }
    if (ready.kind != ExecutorAnswer::Kind::Ready)
      throw UnavailableError(fmt::format("{} answered hello with no ready", e.name));
    if (ready.version != kExecutorProtocolVersion)
      throw Error(ExitCode::Unsupported,
                  fmt::format("{} speaks version {} of the executor protocol; mars speaks {}",
                              e.name, ready.version, kExecutorProtocolVersion));
    for (const std::string& agent : e.agents)
      if (std::find(ready.agents.begin(), ready.agents.end(), agent) == ready.agents.end())
        throw UnavailableError(fmt::format(
            "{} is ready for {}, not for {}", e.name,
            ready.agents.empty() ? std::string("no agent") : executor_label(ready.agents), agent));
    progress("run: {} is ready", e.name);
  }
}

void ExternalWorld::lose(Endpoint& e, const std::string& why) {
  if (e.gone) return;
  e.gone = true;
  e.link->close(std::chrono::milliseconds(0));
  progress("run: {} is gone: {}", e.name, why);
  for (const std::string& agent : e.agents) lost_.push_back({agent, why});
}

std::vector<World::Lost> ExternalWorld::take_lost() {
  std::vector<Lost> out;
  out.swap(lost_);
  return out;
}

void ExternalWorld::missed(Endpoint& e, const std::string& action, const std::string& outcome,
                           const std::string& why, const Emit& emit) {
  EventBody event;
  event.executor = executor_label(e.agents);
  event.action = action;
  event.outcome = outcome;
  event.why = why;
  emit("all", event);
  if (!action.empty()) e.missed_now = true;
  if (e.missed_tick == tick_) return;  // one miss a tick, however many answers it owed
  e.missed_tick = tick_;
  if (++e.missed >= options_.max_missed)
    lose(e, fmt::format("answers missed in {} ticks in a row (the last: {})", e.missed, why));
}

std::optional<ExecutorAnswer> ExternalWorld::await(Endpoint& e, long long id,
                                                   ExecutorAnswer::Kind kind,
                                                   const std::string& action,
                                                   Clock::time_point deadline, const Emit& emit) {
  e.outstanding.erase(id);
  for (;;) {
    const auto left =
        std::max(std::chrono::milliseconds(0),
                 std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
    ExecutorLink::Received r;
    if (const auto it = e.early.find(id); it != e.early.end()) {
      r.status = ExecutorLink::Received::Status::Line;
      r.line = it->second;
      e.early.erase(it);
    } else {
      r = e.link->receive(left);
    }
    if (r.status == ExecutorLink::Received::Status::Gone) {
      EventBody event;
      event.executor = executor_label(e.agents);
      event.action = action;
      event.outcome = "gone";
      event.why = r.why;
      emit("all", event);
      lose(e, r.why);
      return std::nullopt;
    }
    if (r.status == ExecutorLink::Received::Status::Timeout) {
      missed(e, action, "late", fmt::format("no answer within {}", seconds_text(options_.deadline)),
             emit);
      return std::nullopt;
    }
    ExecutorAnswer answer;
    try {
      answer = read_executor_answer(r.line, e.name);
      if (answer.kind != ExecutorAnswer::Kind::Ready && e.outstanding.count(answer.id)) {
        e.early[answer.id] = r.line;  // an executor of several agents may answer in any order
        continue;
      }
      if (answer.kind != ExecutorAnswer::Kind::Ready && answer.id < id) {
        progress("run: dropped a late answer (id {}) of {}", answer.id, e.name);
        continue;
      }
      if (answer.kind == ExecutorAnswer::Kind::Ready || answer.id != id)
        throw InputError::in_file(
            e.name,
            answer.kind == ExecutorAnswer::Kind::Ready
                ? std::string("a second ready, in the run")
                : fmt::format("key 'id': {} was never asked (waiting for {})", answer.id, id));
      if (answer.kind != kind)
        throw InputError::in_file(
            e.name, fmt::format("key 'type': {} expected",
                                kind == ExecutorAnswer::Kind::Sensed ? "sensed" : "outcome"));
      if (kind == ExecutorAnswer::Kind::Outcome && !answer.action.empty() &&
          pddl::normalize_atom(answer.action) != pddl::normalize_atom(action))
        throw InputError::in_file(e.name, fmt::format("key 'action': {} answers a dispatch of {}",
                                                      answer.action, action));
      check_senses(answer.senses, e.name,
                   kind == ExecutorAnswer::Kind::Outcome && answer.outcome == ActionOutcome::Done
                       ? action
                       : std::string());
    } catch (const InputError& error) {
      // An answer that says which request it is for, and is for an earlier one, is a late
      // one that is bad as well: dropped like any late answer.
      const std::optional<long long> of = read_answer_id(r.line);
      if (of && e.outstanding.count(*of)) {
        e.early[*of] = r.line;  // bad, and for a later request: that one will say so
        continue;
      }
      if (of && *of < id) {
        progress("run: dropped a late, malformed answer (id {}) of {}", *of, e.name);
        continue;
      }
      missed(e, action, "malformed", error.what(), emit);
      return std::nullopt;
    }
    e.missed = 0;
    return answer;
  }
}

std::vector<std::string> ExternalWorld::after_action(const std::string& action) {
  std::vector<std::string> now = belief_.true_atoms();
  if (action.empty()) return now;
  validate::Execution scratch(parsed_.domain, parsed_.problem);
  for (const std::string& atom : scratch.true_atoms()) scratch.set_atom(atom, false);
  for (const std::string& atom : now) scratch.set_atom(atom, true);
  std::size_t pos = 0;
  const pddl::AtomText atom = pddl::read_atom(action, pos, "action");
  if (!scratch.apply({atom.name, atom.args, 0, 0}, 1)) now = scratch.true_atoms();
  return now;
}

void ExternalWorld::check_senses(const Senses& senses, const std::string& where,
                                 const std::string& done_action) {
  const std::vector<std::string> now = belief_.true_atoms();
  const std::unordered_set<std::string> truth(now.begin(), now.end());
  const auto check = [&](const std::vector<std::string>& atoms, const char* key) {
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      const std::string atom = pddl::normalize_atom(atoms[i]);
      if (atom.empty())
        throw InputError::in_file(
            where, fmt::format("key '{}[{}]': '{}' is not one atom", key, i, atoms[i]));
      try {
        belief_.set_atom(atom, truth.count(atom) != 0);  // changes nothing: checks it
      } catch (const InputError& error) {
        throw InputError::in_file(where, fmt::format("key '{}[{}]': {}", key, i, error.message()));
      }
    }
  };
  if (senses.world) check(*senses.world, "world");
  check(senses.true_atoms, "true");
  check(senses.false_atoms, "false");
  // The world it makes must be one the task can hold.
  if (!task_) return;
  std::set<std::string> after;
  if (senses.world) {
    for (const std::string& atom : *senses.world) after.insert(pddl::normalize_atom(atom));
  } else {
    const std::vector<std::string> before = after_action(done_action);
    after.insert(before.begin(), before.end());
    for (const std::string& atom : excluded_by(senses)) after.erase(atom);
    for (const std::string& atom : senses.true_atoms) after.insert(pddl::normalize_atom(atom));
    for (const std::string& atom : senses.false_atoms) after.erase(pddl::normalize_atom(atom));
  }
  try {
    task_->sense(std::vector<std::string>(after.begin(), after.end()));
  } catch (const InputError& error) {
    throw InputError::in_file(
        where, "what it senses makes a world the task cannot hold: " + error.message());
  }
}

void ExternalWorld::take_senses(const Senses& senses, const Endpoint& e, const Emit& emit) {
  const std::vector<std::string> before = belief_.true_atoms();
  if (senses.world) {
    std::vector<std::string> listed;
    for (const std::string& atom : *senses.world) listed.push_back(pddl::normalize_atom(atom));
    const std::unordered_set<std::string> seen(listed.begin(), listed.end());
    for (const std::string& atom : before)
      if (!seen.count(atom)) belief_.set_atom(atom, false);
    for (const std::string& atom : listed) belief_.set_atom(atom, true);
  } else {
    for (const std::string& atom : excluded_by(senses)) belief_.set_atom(atom, false);
    for (const std::string& atom : senses.true_atoms)
      belief_.set_atom(pddl::normalize_atom(atom), true);
    for (const std::string& atom : senses.false_atoms)
      belief_.set_atom(pddl::normalize_atom(atom), false);
  }
  const std::vector<std::string> after = belief_.true_atoms();
  const std::unordered_set<std::string> was(before.begin(), before.end());
  const std::unordered_set<std::string> is(after.begin(), after.end());
  const std::string cause = "sensed by " + (e.agents.empty() ? e.name : executor_label(e.agents));
  const auto change = [&](const std::string& atom, bool value) {
    EventBody event;
    event.atom = atom;
    event.value = value;
    event.cause = cause;
    emit("all", event);
  };
  for (const std::string& atom : before)
    if (!is.count(atom)) change(atom, false);
  for (const std::string& atom : after)
    if (!was.count(atom)) change(atom, true);
}

std::vector<std::string> ExternalWorld::excluded_by(const Senses& senses) const {
  if (senses.world) return {};
  std::unordered_set<std::string> sensed;
  for (const std::string& atom : senses.true_atoms) sensed.insert(pddl::normalize_atom(atom));
  std::vector<std::string> out;
  for (const std::string& atom : sensed)
    if (const auto it = rivals_.find(atom); it != rivals_.end())
      for (const std::string& other : it->second)
        if (!sensed.count(other)) out.push_back(other);  // two sensed true: check_senses says so
  return out;
}

bool ExternalWorld::seen_before(const WorldAct& act, const Senses& senses) {
  if (!senses.world) return false;
  std::unordered_set<std::string> world;
  for (const std::string& atom : *senses.world) world.insert(pddl::normalize_atom(atom));
  const std::vector<std::string> before = belief_.true_atoms();
  const std::unordered_set<std::string> now(before.begin(), before.end());
  bool adds = false;
  for (const std::string& atom : after_action(act.action)) {
    if (now.count(atom)) continue;
    adds = true;
    if (world.count(atom)) return false;  // it has something the action did
  }
  return adds;
}

void ExternalWorld::take_done(const WorldAct& act, const Endpoint& e, const Emit& emit) {
  std::size_t pos = 0;
  const pddl::AtomText atom = pddl::read_atom(act.action, pos, "action");
  if (const auto refused = belief_.apply({atom.name, atom.args, 0, 0}, 1)) {
    EventBody event;
    event.executor = executor_label(e.agents);
    event.action = act.action;
    event.outcome = "done";
    event.why = "done, where mars believed it could not run (" + refused->message +
                "): only what the executor senses is taken";
    emit("all", event);
  }
}

void ExternalWorld::begin_tick(int tick, const std::deque<std::string>& upcoming,
                               const Emit& emit) {
  (void)upcoming;
  tick_ = tick;
  const std::vector<std::string> believed = belief_.true_atoms();
  std::vector<std::pair<Endpoint*, long long>> asked;
  for (Endpoint& e : endpoints_) {
    if (e.gone) continue;
    const long long id = next_id_++;
    e.link->send(sense_line({id, tick, believed}));
    e.outstanding.insert(id);
    asked.emplace_back(&e, id);
  }
  const auto deadline = Clock::now() + options_.deadline;
  for (auto& [e, id] : asked)
    if (const auto answer = await(*e, id, ExecutorAnswer::Kind::Sensed, "", deadline, emit))
      take_senses(answer->senses, *e, emit);
}

void ExternalWorld::apply(int tick, const std::vector<WorldAct>& acts, const Emit& emit) {
  struct Sent {
    const WorldAct* act;
    Endpoint* endpoint;
    long long id;
  };
  tick_ = tick;
  std::vector<Sent> sent;
  for (Endpoint& e : endpoints_) e.missed_now = false;
  for (const WorldAct& act : acts) {
    Endpoint* e = endpoint_of(act.party);
    if (!e || e->gone) {
      EventBody event;
      event.executor = act.party;
      event.action = act.action;
      event.outcome = "gone";
      event.why = "its executor is gone";
      emit("all", event);
      continue;
    }
    const long long id = next_id_++;
    const double deadline_s = static_cast<double>(options_.deadline.count()) / 1000.0;
    e->link->send(dispatch_line({id, tick, act.party, act.action, deadline_s}));
    e->outstanding.insert(id);
    sent.push_back({&act, e, id});
  }
  // Every act is under way at once; their outcomes are taken in the team's order.
  const auto deadline = Clock::now() + options_.deadline;
  for (const Sent& s : sent) {
    if (s.endpoint->gone) continue;  // gone while an earlier answer was awaited
    const auto answer =
        await(*s.endpoint, s.id, ExecutorAnswer::Kind::Outcome, s.act->action, deadline, emit);
    if (!answer) continue;
    if (answer->outcome == ActionOutcome::Done && seen_before(*s.act, answer->senses)) {
      // A whole world without what the action did: seen when it began (a snapshot at
      // dispatch, which the protocol allows). The world at its time, then the action on it.
      take_senses(answer->senses, *s.endpoint, emit);
      take_done(*s.act, *s.endpoint, emit);
      continue;
    }
    if (answer->outcome == ActionOutcome::Done) {
      take_done(*s.act, *s.endpoint, emit);
    } else {
      EventBody event;
      event.executor = s.act->party;
      event.action = s.act->action;
      event.outcome = outcome_name(answer->outcome);
      event.why = answer->reason.empty() ? std::string("the executor says so") : answer->reason;
      emit("all", event);
    }
    take_senses(answer->senses, *s.endpoint, emit);
  }
  // An outcome missed is no outcome: what the executor senses now says what happened.
  std::vector<std::pair<Endpoint*, long long>> asked;
  for (Endpoint& e : endpoints_) {
    if (e.gone || !e.missed_now) continue;
    const long long id = next_id_++;
    e.link->send(sense_line({id, tick, belief_.true_atoms()}));
    e.outstanding.insert(id);
    asked.emplace_back(&e, id);
  }
  const auto again = Clock::now() + options_.deadline;
  for (auto& [e, id] : asked)
    if (const auto answer = await(*e, id, ExecutorAnswer::Kind::Sensed, "", again, emit))
      take_senses(answer->senses, *e, emit);
}

void ExternalWorld::finish(const std::string& status) {
  if (finished_) return;
  finished_ = true;
  for (Endpoint& e : endpoints_)
    if (!e.gone) e.link->send(stop_line(status));
  for (Endpoint& e : endpoints_)
    if (!e.gone) {
      e.link->close(std::chrono::milliseconds(3000));
      e.gone = true;
    }
}

}  // namespace mars::reactive
