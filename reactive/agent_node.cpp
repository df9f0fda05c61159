#include "reactive/agent_node.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/progress.h"
#include "planner/plan.h"
#include "reactive/reground.h"

namespace mars::reactive {

Strategy parse_strategy(const std::string& name) {
  if (name == "paper") return Strategy::Paper;
  if (name == "replan") return Strategy::Replan;
  throw UsageError(fmt::format("unknown strategy '{}': expected paper or replan", name));
}

const char* strategy_name(Strategy strategy) {
  return strategy == Strategy::Paper ? "paper" : "replan";
}

const char* fixed_by_name(FixedBy by) {
  switch (by) {
    case FixedBy::TPrime:
      return "t-prime";
    case FixedBy::Online:
      return "online";
    case FixedBy::OtherAgent:
      return "other-agent";
    case FixedBy::Replan:
      return "replan";
    case FixedBy::NotFixed:
      return "not-fixed";
  }
  return "?";
}

Composition parse_composition(const std::string& name) {
  if (name == "parties") return Composition::Parties;
  if (name == "one-monitor") return Composition::OneMonitor;
  throw UsageError(fmt::format("unknown composition '{}': expected parties or one-monitor", name));
}

const char* composition_name(Composition composition) {
  return composition == Composition::Parties ? "parties" : "one-monitor";
}

const char* role_name(Role role) {
  switch (role) {
    case Role::Agent:
      return "agent";
    case Role::Monitor:
      return "monitor";
    case Role::Executor:
      return "executor";
  }
  return "?";
}

Role parse_role(const std::string& name) {
  for (Role r : {Role::Agent, Role::Monitor, Role::Executor})
    if (name == role_name(r)) return r;
  throw UsageError(fmt::format("unknown role '{}': expected agent, monitor or executor", name));
}

std::vector<Party> parties_of(const AgentOptions& options) {
  std::vector<Party> out;
  if (options.composition == Composition::OneMonitor) {
    if (options.team.empty())
      throw UsageError("one monitor for several executors needs the team (--agents)");
    for (const std::string& a : options.team)
      if (a == kMonitorName || a == kControlName)
        throw UsageError(fmt::format("an agent named '{}' would take the name of a party", a));
    out.push_back({kMonitorName, Role::Monitor});
    for (const std::string& a : options.team) out.push_back({a, Role::Executor});
    return out;
  }
  if (options.team.empty()) return {{"agent", Role::Agent}};
  for (const std::string& a : options.team) {
    if (a == kControlName)
      throw UsageError(fmt::format("an agent named '{}' would take the name of a party", a));
    out.push_back({a, Role::Agent});
  }
  return out;
}

namespace {

std::optional<int> operator_in(const sas::Task& task, const std::string& action) {
  for (int op = 0; op < task.num_operators(); ++op)
    if (planner::pddl_action(task.operators[op].name) == action) return op;
  return std::nullopt;
}

}  // namespace

AgentNode::AgentNode(Party party, sas::PddlText pddl, AgentOptions options, Transport& transport,
                     ResourceLimits& limits)
    : party_(std::move(party)),
      pddl_(std::move(pddl)),
      options_(std::move(options)),
      lead_(parties_of(options_).front().name),
      transport_(transport),
      limits_(limits) {}

void AgentNode::send(MessageKind kind, const std::string& to, nlohmann::json body) {
  Message m{kind, tick_, party_.name, to, std::move(body), {}};
  stamp_sent(m);
  transport_.send(std::move(m));
}

bool AgentNode::is_lead() const { return lead_ == party_.name; }

std::string AgentNode::own_agent() const {
  return party_.role == Role::Agent && !options_.team.empty() ? party_.name : std::string();
}

std::string AgentNode::owner_of(const std::string& action) const {
  if (options_.team.empty()) return party_.name;
  const auto op = plan_ ? plan_->operator_of(action) : std::nullopt;
  if (!op) return {};
  return plan_->team().agents[plan_->agent_of(*op)];
}

bool AgentNode::heads_queue() const {
  if (!plan_ || party_.role == Role::Executor) return false;
  if (party_.role == Role::Monitor) return true;
  if (queue_.empty()) return is_lead();
  const std::string owner = owner_of(queue_.front().action);
  return owner.empty() ? is_lead() : owner == party_.name;
}

void AgentNode::handle(const Message& message) {
  handle_checked(message);
  while (!backlog_.empty()) {
    const Message next = std::move(backlog_.front());
    backlog_.pop_front();
    handle_checked(next);
  }
}

void AgentNode::handle_checked(const Message& message) {
  // The transport checked the envelope; a body whose members have the wrong types (a peer
  // with a bug, another program on the team's topics) is logged and ignored, as a
  // malformed envelope is.
  try {
    handle_one(message);
  } catch (const nlohmann::json::exception& e) {
    progress("{}: ignored {} {} from {}: {}", party_.name, message_kind_name(message.kind),
             message.id, message.from, e.what());
  } catch (const Error& e) {
    // A body mars cannot read (a plan's state that is no problem, an atom that is an action:
    // the whole-command fuzzing sent such), as a malformed one; not a limit that was hit.
    if (e.code() != ExitCode::BadInput && e.code() != ExitCode::Unsupported) throw;
    progress("{}: ignored {} {} from {}: {}", party_.name, message_kind_name(message.kind),
             message.id, message.from, e.what());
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
    if (auto m = transport_.receive(party_.name, poll)) handle(*m);
    if (transport_.present(kControlName)) {
      control_seen = true;
      control_absent = false;
    } else if (control_seen) {
      const auto now = std::chrono::steady_clock::now();
      if (!control_absent) control_absent_since = now;
      control_absent = true;
      if (now - control_absent_since >= kControlGrace) {
        progress("{}: Control is gone; the run is over", party_.name);
        control_lost_ = true;
        return;
      }
    }
  }
}

void AgentNode::handle_one(const Message& m) {
  if (m.from == party_.name) return;  // what it noted to itself (a discrepancy, a replan)
  tick_ = std::max(tick_, m.tick);
  const bool executor = party_.role == Role::Executor;
  switch (m.kind) {
    case MessageKind::ReplanRequest:
      // The first plan, or (over a broker) a new one because the team changed.
      if (m.from == kControlName && !executor)
        m.body.contains("atoms") ? on_team_changed(m) : on_start(m);
      return;
    case MessageKind::NewPlan:
      if (!executor) on_new_plan(m);
      return;
    case MessageKind::Recovery:
      if (!executor) on_recovery(m);
      return;
    case MessageKind::Tick:
      world_ = string_list(m.body.value("atoms", nlohmann::json()));
      if (heads_queue()) on_tick(m);
      return;
    case MessageKind::Sensed:
      if (executor) {
        send(MessageKind::Observation, kMonitorName,
             {{"action", m.body.value("action", "")},
              {"atoms", m.body.value("atoms", nlohmann::json())}});
      } else if (party_.role == Role::Agent && running_) {
        on_sensed(string_list(m.body.value("atoms", nlohmann::json())));
      }
      return;
    case MessageKind::Observation:
      if (party_.role == Role::Monitor && running_) {
        on_sensed(string_list(m.body.value("atoms", nlohmann::json())));
      } else if (party_.role == Role::Agent && !queue_.empty() &&
                 queue_.front().action == m.body.value("action", "")) {
        queue_.pop_front();  // another agent's step ran
      }
      return;
    case MessageKind::Execute:
      if (executor && m.from == kMonitorName)
        send(MessageKind::Act, kControlName,
             {{"action", m.body.value("action", "")}, {"cost", m.body.value("cost", 0)}});
      return;
    case MessageKind::HelpRequest:
      if (!executor) on_help_request(m);
      return;
    case MessageKind::Stop:
      on_stop();
      return;
    default:
      return;  // events, other agents' acts and answers to requests that timed out
  }
}

void AgentNode::on_start(const Message& m) {
  (void)m;
  Timer timer;
  std::string why_not;
  auto plan = AgentPlan::translate(pddl_, options_.team, limits_, why_not);
  const bool planned =
      plan && (options_.first_plan.empty()
                   ? plan->make_plan(options_.plan_time_limit_s, why_not)
                   : plan->adopt_plan(options_.first_plan, options_.first_plan_cost, why_not));
  if (planned) {
    nlohmann::json actions = nlohmann::json::array();
    for (int op : plan->plan().operators) actions.push_back(plan->action(op));
    send(MessageKind::NewPlan, "all", {{"plan", actions}, {"cost", plan->plan().cost}});
    const double planned_s = timer.seconds();
    take_plan(std::move(*plan), true);
    send(MessageKind::TickDone, kControlName,
         {{"time", {{"planned_s", planned_s}, {"prepared_s", timer.seconds()}}}});
    return;
  }
  send(MessageKind::TickDone, kControlName,
       {{"failure", {{"what", "no first plan"}, {"fixed_by", "not-fixed"}, {"reason", why_not}}}});
}

void AgentNode::on_team_changed(const Message& m) {
  world_ = string_list(m.body.value("atoms", nlohmann::json()));
  Failure failure;
  failure.what = m.body.value("reason", "the team changed");
  Timer timer;
  const double cpu_start = thread_cpu_seconds();
  replan(failure);
  failure.deliberation_s = timer.seconds();
  failure.deliberation_cpu_s = thread_cpu_seconds() - cpu_start;
  finish_tick(failure);
}

bool AgentNode::take_plan(AgentPlan plan, bool build_now) {
  const bool first = !plan_;
  plan_ = std::move(plan);
  no_effect_count_.clear();
  load_queue({}, 0);
  if (build_now) build_context(first);
  return true;
}

void AgentNode::build_context(bool first) {
  if (options_.strategy != Strategy::Paper || !plan_) return;
  double seconds = 0;
  plan_->context(own_agent(), options_.extend, &seconds);
  (first ? prepare_s_ : rebuild_s_) += seconds;
}

void AgentNode::load_queue(const std::vector<std::string>& recovery, int resume_step) {
  queue_.clear();
  for (const std::string& a : recovery) queue_.push_back({a, -1});
  for (int i = std::max(0, resume_step); i < plan_->steps(); ++i)
    queue_.push_back({plan_->action(plan_->plan().operators[i]), i});
}

void AgentNode::on_new_plan(const Message& m) {
  Timer timer;
  sas::PddlText now = pddl_;
  if (m.body.contains("state")) {
    now.problem = problem_from_state(pddl_, string_list(m.body["state"]));
    now.problem_file = "the simulated world";
  }
  std::string why_not;
  auto plan = AgentPlan::translate(now, options_.team, limits_, why_not,
                                   string_list(m.body.value("without", nlohmann::json())));
  if (plan && !plan->adopt_plan(string_list(m.body.value("plan", nlohmann::json())),
                                m.body.value("cost", 0LL), why_not))
    plan.reset();
  translate_s_ += timer.seconds();
  if (!plan) {
    progress("{}: cannot take the new plan of {}: {}", party_.name, m.from, why_not);
    return;
  }
  take_plan(std::move(*plan), true);
}

void AgentNode::on_recovery(const Message& m) {
  if (!plan_) return;
  load_queue(string_list(m.body.value("actions", nlohmann::json())),
             m.body.value("resume_step", plan_->steps()));
}

void AgentNode::on_tick(const Message& m) {
  (void)m;
  const Observation before = plan_->sense(world_);
  if (queue_.empty()) return finish_tick(handle_failure("plan ended without the goal", {}));
  const Item item = queue_.front();
  const auto op = plan_->operator_of(item.action);
  // The monitor checks the monitor parameters that end here: the causal links the next
  // action consumes, i.e. its preconditions (the paper's <v, d, t_s, t_e> at t_e).
  // Static preconditions are monitor parameters too: a road the storm closed, a store
  // that broke.
  const bool holds = !before.outside() && op &&
                     planner::is_applicable(plan_->task(), before.state, *op) &&
                     !disabled_operators(plan_->task(), before)[*op];
  if (!holds)
    return finish_tick(
        handle_failure(before.outside() ? "the world left the task: " + before.inexpressible[0]
                                        : "a monitor parameter does not hold before " + item.action,
                       {}));
  running_ = item;
  before_ = before.state;
  const nlohmann::json body = {{"action", item.action},
                               {"cost", plan_->task().operators[*op].cost}};
  if (party_.role == Role::Monitor)
    send(MessageKind::Execute, owner_of(item.action), body);
  else
    send(MessageKind::Act, kControlName, body);
}

void AgentNode::on_sensed(const std::vector<std::string>& atoms) {
  world_ = atoms;
  const Item item = *running_;
  running_.reset();
  const Observation after = plan_->sense(world_);
  const int op = *plan_->operator_of(item.action);
  const bool no_effect = !after.outside() && after.state == before_ &&
                         planner::successor(plan_->task(), before_, op) != before_;
  if (party_.role == Role::Agent)
    send(MessageKind::Observation, "all",
         {{"action", item.action}, {"effect", no_effect ? "none" : "as-expected"}});
  if (!queue_.empty()) queue_.pop_front();
  if (!no_effect) return finish_tick(std::nullopt);
  // An executor tries an action that did nothing once more before it goes around it.
  std::optional<int> failed_step;
  if (item.plan_index >= 0 && ++no_effect_count_[item.plan_index] >= 2)
    failed_step = item.plan_index + 1;
  finish_tick(handle_failure("no effect: " + item.action, failed_step));
}

void AgentNode::finish_tick(const std::optional<Failure>& failure) {
  nlohmann::json body = nlohmann::json::object();
  if (failure) {
    body["failure"] = {{"what", failure->what},
                       {"fixed_by", fixed_by_name(failure->fixed_by)},
                       {"reason", failure->reason}};
    body["time"] = {{"deliberation_s", failure->deliberation_s},
                    {"deliberation_cpu_s", failure->deliberation_cpu_s}};
  }
  send(MessageKind::TickDone, kControlName, body);
  // After a replan its own T' is built while the new plan runs, not inside the failure's
  // deliberation (the other agents build theirs when the new plan reaches them).
  if (plan_ && !plan_->has_context()) build_context(false);
}

AgentNode::Failure AgentNode::handle_failure(const std::string& what,
                                             std::optional<int> failed_step) {
  Failure failure;
  failure.what = what;
  send(MessageKind::Discrepancy, party_.name, {{"what", what}});
  Timer timer;
  const double cpu_start = thread_cpu_seconds();
  bool fixed = false;
  // The replanning baseline never asks its reactive planner (and builds no T').
  if (options_.strategy == Strategy::Paper && !plan_->sense(world_).outside())
    fixed = try_reactive(failure, failed_step);
  if (!fixed) replan(failure);
  failure.deliberation_s = timer.seconds();
  failure.deliberation_cpu_s = thread_cpu_seconds() - cpu_start;
  return failure;
}

std::vector<std::string> AgentNode::actions_of(const sas::Task& task,
                                               const std::vector<int>& ops) const {
  std::vector<std::string> out;
  for (int op : ops) out.push_back(planner::pddl_action(task.operators[op].name));
  return out;
}

void AgentNode::announce_recovery(const std::string& by, const std::vector<std::string>& actions,
                                  int resume_step, const std::string& helper) {
  nlohmann::json body = {{"by", by}, {"actions", actions}, {"resume_step", resume_step}};
  if (!helper.empty()) body["helper"] = helper;
  send(MessageKind::Recovery, "all", body);
  load_queue(actions, resume_step);
}

bool AgentNode::try_reactive(Failure& failure, std::optional<int> failed_step) {
  RepairContext& ctx = plan_->context(own_agent(), options_.extend);
  RepairQuery query;
  query.observation = ctx.observations().read(atoms_as_observed(world_), "the simulated world");
  query.failed_step = failed_step;
  query.time_limit_s = options_.reactive_time_limit_s;
  if (failed_step) {
    // Going around an action that failed twice: T', or an online search no larger than
    // the one each of T''s seeds had; failing that it is tried again (below) rather than
    // asking anyone.
    query.online_budget = options_.extend.seed_budget;
    query.find_help = false;
  }
  RepairAnswer answer = repair(ctx, query);
  if (failed_step && !back_on_plan(answer)) {
    // No way around the action that did nothing: try it again (the plan from s_{N-1},
    // which T' holds), as an executor would before anyone replans.
    query.failed_step.reset();
    query.online_budget = RepairQuery{}.online_budget;
    query.find_help = true;
    answer = repair(ctx, query);
  }
  if (back_on_plan(answer)) {
    announce_recovery(status_name(answer.status), actions_of(ctx.ts().task, answer.recovery),
                      rejoin_step(answer));
    failure.fixed_by =
        answer.status == RepairStatus::RepairedOnline ? FixedBy::Online : FixedBy::TPrime;
    return true;
  }
  if (!answer.help.empty() && options_.team.size() > 1 && party_.role == Role::Agent)
    return ask_for_help(answer, failure);
  return false;
}

bool AgentNode::ask_for_help(const RepairAnswer& answer, Failure& failure) {
  nlohmann::json fluents = nlohmann::json::array();
  for (const HelpNeeded& h : answer.help) fluents.push_back(h.atom);
  std::vector<nlohmann::json> answers;
  std::vector<HelpOffer> offers;
  // One helper at a time, in the team's order: the same chain of messages whatever carries
  // them, so a run over a broker decides as one in process.
  for (const std::string& other : options_.team) {
    if (other == party_.name) continue;
    nlohmann::json got;
    if (!transport_.present(other)) {
      got = {
          {"agent", other}, {"answer", "cannot"}, {"reason", "not there (its presence is lost)"}};
    } else {
      const std::string request = fmt::format("{}/{}", party_.name, ++help_requests_);
      send(MessageKind::HelpRequest, other,
           {{"request", request}, {"fluents", fluents}, {"state", world_}});
      const auto deadline = std::chrono::steady_clock::now() + options_.help_timeout;
      for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        auto m = left.count() > 0 ? transport_.receive(party_.name, left) : std::nullopt;
        if (!m) {
          got = {{"agent", other},
                 {"answer", "cannot"},
                 {"reason", fmt::format("no answer within {} ms", options_.help_timeout.count())}};
          progress("{}: {} did not answer help request {}", party_.name, other, request);
          break;
        }
        if (m->kind == MessageKind::HelpAnswer) {
          if (m->body.value("request", "") == request) {
            got = m->body;
            got["agent"] = other;
            break;
          }
          continue;  // the answer to a request that timed out
        }
        backlog_.push_back(std::move(*m));
      }
    }
    offers.push_back({got.value("answer", "") == verdict_name(HelpVerdict::CanHelp),
                      got.value("rejoins", false), got.value("total_cost", -1LL)});
    answers.push_back(std::move(got));
  }
  const int k = choose_helper(offers);
  if (k < 0) return false;
  const nlohmann::json& chosen = answers[k];
  // After the helper's path the asker goes on with its own recovery (the fluents it
  // needed now hold); failing that, the helper's own way back onto the plan.
  std::vector<std::string> actions = string_list(chosen.value("path", nlohmann::json()));
  RepairContext& ctx = plan_->context(own_agent(), options_.extend);
  RepairQuery after;
  after.time_limit_s = options_.reactive_time_limit_s;
  after.observation = ctx.observations().read(atoms_as_observed(world_), "the simulated world");
  for (const std::string& a : actions) {
    const auto op = operator_in(ctx.ts().task, a);
    if (!op) return false;  // a path of actions its task does not have: not to be trusted
    after.observation.state = planner::successor(ctx.ts().task, after.observation.state, *op);
  }
  const RepairAnswer own = repair(ctx, after);
  int resume = plan_->steps();
  if (back_on_plan(own)) {
    for (const std::string& a : actions_of(ctx.ts().task, own.recovery)) actions.push_back(a);
    resume = rejoin_step(own);
  } else if (offers[k].rejoins) {
    for (const std::string& a : string_list(chosen.value("back", nlohmann::json())))
      actions.push_back(a);
    resume = chosen.value("resume_step", plan_->steps());
  }
  announce_recovery("other-agent", actions, resume, chosen.value("agent", ""));
  failure.fixed_by = FixedBy::OtherAgent;
  return true;
}

void AgentNode::on_help_request(const Message& m) {
  nlohmann::json body = {{"request", m.body.value("request", "")}};
  try {
    if (!plan_ || options_.strategy != Strategy::Paper)
      throw UsageError("it has no T' (the replanning baseline)");
    RepairContext& ctx = plan_->context(own_agent(), options_.extend);
    HelperInput input{&ctx,
                      ctx.observations().read(
                          atoms_as_observed(string_list(m.body.value("state", nlohmann::json()))),
                          "the help request of " + m.from),
                      party_.name};
    AssistRequest request{m.from, string_list(m.body.value("fluents", nlohmann::json())),
                          "the help request of " + m.from};
    AssistOptions assist_options;
    assist_options.policy = options_.policy;
    assist_options.time_limit_s = options_.reactive_time_limit_s;
    ResourceLimits search_limits(options_.reactive_time_limit_s, std::nullopt);
    const HelperAnswer h = answer_request(request, input, assist_options, search_limits);
    const bool rejoins = h.back && back_on_plan(*h.back);
    body["answer"] = verdict_name(h.verdict);
    body["path"] = actions_of(ctx.ts().task, h.path);
    body["path_cost"] = h.path_cost;
    body["total_cost"] = h.total_cost;
    body["rejoins"] = rejoins;
    if (rejoins) {
      body["back"] = actions_of(ctx.ts().task, h.back->recovery);
      body["resume_step"] = rejoin_step(*h.back);
    }
    if (!h.reason.empty()) body["reason"] = h.reason;
    body["time"] = {{"answer_s", h.seconds}};
  } catch (const Error& e) {
    body["answer"] = verdict_name(HelpVerdict::Cannot);
    body["reason"] = e.what();
  }
  send(MessageKind::HelpAnswer, m.from, body);
}

bool AgentNode::replan(Failure& failure) {
  send(MessageKind::ReplanRequest, party_.name, {{"what", failure.what}});
  sas::PddlText now = pddl_;
  now.problem = problem_from_state(pddl_, world_);
  now.problem_file = "the simulated world";
  // The agents that are gone (their presence lost) get no part in the new plan.
  std::vector<std::string> without;
  for (const std::string& a : options_.team)
    if (a != party_.name && !transport_.present(a)) without.push_back(a);
  std::string why_not;
  auto plan = AgentPlan::translate(now, options_.team, limits_, why_not, without);
  if (!plan || !plan->make_plan(options_.plan_time_limit_s, why_not)) {
    if (!without.empty()) why_not += fmt::format(" (without {})", fmt::join(without, ", "));
    failure.fixed_by = FixedBy::NotFixed;
    failure.reason = why_not;
    return false;
  }
  nlohmann::json actions = nlohmann::json::array();
  for (int op : plan->plan().operators) actions.push_back(plan->action(op));
  nlohmann::json body = {{"plan", actions}, {"cost", plan->plan().cost}, {"state", world_}};
  if (!without.empty()) body["without"] = without;
  send(MessageKind::NewPlan, "all", body);
  take_plan(std::move(*plan), false);  // its T' after the tick (finish_tick)
  failure.fixed_by = FixedBy::Replan;
  return true;
}

void AgentNode::on_stop() {
  send(MessageKind::TickDone, kControlName,
       {{"report", nlohmann::json::object()},
        {"time",
         {{"prepare_s", prepare_s_}, {"rebuild_s", rebuild_s_}, {"translate_s", translate_s_}}}});
  stopped_ = true;
}

}  // namespace mars::reactive
