#include "reactive/simulate.h"

#include <fmt/format.h>

#include <deque>
#include <memory>
#include <random>
#include <unordered_map>

#include "core/error.h"
#include "core/progress.h"
#include "parser/atom_text.h"
#include "parser/parser.h"
#include "planner/plan.h"
#include "planner/search.h"
#include "reactive/observed_state.h"
#include "reactive/reground.h"
#include "reactive/team.h"
#include "sas/translate.h"
#include "validate/execution.h"

namespace mars::reactive {

Strategy parse_strategy(const std::string& name) {
  if (name == "paper") return Strategy::Paper;
  if (name == "replan") return Strategy::Replan;
  throw UsageError(fmt::format("unknown strategy '{}': expected paper or replan", name));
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

nlohmann::json SimulateResult::summary() const {
  nlohmann::json fixed = nlohmann::json::object(), seconds = nlohmann::json::object();
  for (FixedBy by : {FixedBy::TPrime, FixedBy::Online, FixedBy::OtherAgent, FixedBy::Replan,
                     FixedBy::NotFixed}) {
    fixed[fixed_by_name(by)] = 0;
    seconds[fixed_by_name(by)] = 0.0;
  }
  double total = 0;
  for (const FailureRecord& f : failures) {
    fixed[fixed_by_name(f.fixed_by)] = fixed[fixed_by_name(f.fixed_by)].get<int>() + 1;
    seconds[fixed_by_name(f.fixed_by)] =
        seconds[fixed_by_name(f.fixed_by)].get<double>() + f.deliberation_s;
    total += f.deliberation_s;
  }
  nlohmann::json out = {{"status", goal_reached ? "goal-reached" : "failed"},
                        {"ticks", ticks},
                        {"failures", failures.size()},
                        {"fixed_by", fixed},
                        {"deliberation_s", seconds},
                        {"deliberation_total_s", total},
                        {"executed_cost", executed_cost},
                        {"plan_cost", plan_cost},
                        {"plans_made", plans_made},
                        {"preparation_s", preparation_s}};
  if (!reason.empty()) out["reason"] = reason;
  return out;
}

namespace {

// What the planning agent hands out: a plan of the team's actions and each agent's T'.
struct TeamRuntime {
  sas::Task task;
  planner::Plan plan;
  sas::PddlText pddl;
  Team team;
  // What every agent senses, read by one reader; made where the runtime stays (it refers
  // to `task`, so not before the runtime is moved into place).
  std::unique_ptr<ObservationReader> reader;
  // Each agent's T', built when its reactive planner is first needed: an agent that never
  // fails costs no extension (and the replanning baseline builds none).
  std::vector<std::unique_ptr<TransitionSystem>> systems;  // one per agent (or one)
  std::vector<std::unique_ptr<RepairContext>> contexts;
  ExtendOptions extend_options;

  RepairContext& context(int agent) {
    if (!contexts[agent]) {
      ExtendOptions o = extend_options;
      if (!team.agents.empty()) {
        o.agent = team.agents[agent];
        o.team = team.agents;
      }
      systems[agent] = std::make_unique<TransitionSystem>(extend(task, plan, o, pddl));
      contexts[agent] = std::make_unique<RepairContext>(*systems[agent]);
    }
    return *contexts[agent];
  }

  int agent_of(int op) const { return team.agents.empty() ? 0 : std::max(0, team.owner[op]); }
  std::string agent_name(int agent) const {
    return team.agents.empty() ? std::string("agent") : team.agents[agent];
  }
};

std::optional<TeamRuntime> plan_team(const sas::PddlText& pddl,
                                     const std::vector<std::string>& agents,
                                     const SimulateOptions& options, ResourceLimits& limits,
                                     std::string& why_not) {
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  sas::TranslationResult translated = sas::translate(parsed.domain, parsed.problem, {}, limits);
  if (translated.proven_unsolvable) {
    why_not =
        "the goal is not reachable from the world's state (" + translated.unsolvable_reason + ")";
    return std::nullopt;
  }
  TeamRuntime rt;
  rt.task = std::move(translated.task);
  rt.pddl = pddl;
  if (!agents.empty()) {  // the team plans with its own actions only, never the storm's
    std::vector<sas::Operator> kept;
    for (sas::Operator& op : rt.task.operators)
      if (operator_owner(op.name, agents) >= 0) kept.push_back(std::move(op));
    rt.task.operators = std::move(kept);
    rt.team = make_team(rt.task, agents);
  }
  ResourceLimits plan_limits(options.plan_time_limit_s, std::nullopt);
  const planner::SearchResult result =
      planner::solve(rt.task, planner::SearchConfig{}, plan_limits);
  if (!result.plan) {
    why_not = "the planner found no plan from the world's state";
    return std::nullopt;
  }
  rt.plan = *result.plan;
  const int n_agents = agents.empty() ? 1 : static_cast<int>(agents.size());
  rt.systems.resize(n_agents);
  rt.contexts.resize(n_agents);
  rt.extend_options = options.extend;
  return rt;
}

struct Item {
  int op;
  int plan_index;  // the plan step it is (0-based), or -1 for a recovery action
};

class Run {
 public:
  Run(const sas::PddlText& pddl, const SimulateOptions& options, Transport& transport,
      ResourceLimits& limits)
      : pddl_(pddl),
        options_(options),
        transport_(transport),
        limits_(limits),
        parsed_(
            pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file)),
        world_(parsed_.domain, parsed_.problem),
        rng_(options.random.seed) {
    pending_no_effect_.assign(options.scenario.size(), 1);
  }

  SimulateResult run() {
    std::string why_not;
    Timer timer;
    auto first = plan_team(pddl_, options_.agents, options_, limits_, why_not);
    if (!first) {
      result_.reason = why_not;
      return result_;
    }
    rt_ = std::move(*first);
    // Before execution, as in the paper: every agent's T' is built offline. After a replan
    // they are rebuilt when first needed, inside that failure's deliberation.
    if (options_.strategy == Strategy::Paper)
      for (int a = 0; a < static_cast<int>(rt_.contexts.size()); ++a) rt_.context(a);
    result_.preparation_s = timer.seconds();
    result_.plan_cost = rt_.plan.cost;
    result_.plans_made = 1;
    send_new_plan("planner");
    load_plan();
    for (tick_ = 0; tick_ < options_.max_ticks; ++tick_) {
      result_.ticks = tick_;
      inject_events();
      if (world_.goal_holds()) {
        result_.goal_reached = true;
        return result_;
      }
      if (const LimitHit hit = limits_.check_now(); hit != LimitHit::None) {
        result_.memory_hit = hit == LimitHit::Memory;
        result_.reason = result_.memory_hit ? "the memory limit stopped the run"
                                            : "the time limit stopped the run";
        result_.limit_hit = true;
        return result_;
      }
      if (!step()) return result_;
      if (timer.seconds() >= next_progress_s_) {
        progress("simulate: tick {}, {} failures, {} actions to go", tick_, result_.failures.size(),
                 upcoming_.size());
        next_progress_s_ = timer.seconds() + 2;
      }
    }
    result_.ticks = options_.max_ticks;
    result_.goal_reached = world_.goal_holds();
    if (!result_.goal_reached)
      result_.reason = fmt::format("the goal did not hold after {} ticks", options_.max_ticks);
    return result_;
  }

 private:
  void send(MessageKind kind, const std::string& from, const std::string& to, nlohmann::json body) {
    transport_.send({kind, tick_, from, to, std::move(body), {}});
  }

  void send_new_plan(const std::string& from) {
    nlohmann::json actions = nlohmann::json::array();
    for (int op : rt_.plan.operators) actions.push_back(action(op));
    send(MessageKind::NewPlan, from, "all", {{"plan", actions}, {"cost", rt_.plan.cost}});
  }

  void load_plan() {
    upcoming_.clear();
    for (int i = 0; i < static_cast<int>(rt_.plan.operators.size()); ++i)
      upcoming_.push_back({rt_.plan.operators[i], i});
  }

  std::string action(int op) const { return planner::pddl_action(rt_.task.operators[op].name); }

  ObservedAtoms world_atoms() const {
    ObservedAtoms atoms;
    for (const std::string& a : world_.true_atoms())
      atoms.true_atoms.push_back({a, "world", 0, 0, {}});
    return atoms;
  }

  // What the monitors sense, over the plan's task (every agent sees the same world here).
  Observation sense() {
    if (!rt_.reader) rt_.reader = std::make_unique<ObservationReader>(rt_.task, rt_.pddl);
    return rt_.reader->read(world_atoms(), "the simulated world");
  }

  // The same world as an agent's reactive planner reads it: over its T''s task (which may
  // hold static atoms as variables).
  Observation sense_for(int agent) {
    return rt_.context(agent).observations().read(world_atoms(), "the simulated world");
  }

  void set_world_atom(const std::string& atom, bool value, const std::string& cause) {
    world_.set_atom(atom, value);
    send(MessageKind::Event, "world", "all", {{"atom", atom}, {"value", value}, {"cause", cause}});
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
    std::vector<int> vars;
    for (const Item& item : upcoming_)
      for (const sas::Fact& f : rt_.task.operators[item.op].preconditions) vars.push_back(f.var);
    if (vars.empty()) return;
    const int var = vars[rng_() % vars.size()];
    const auto& values = rt_.task.variables[var].values;
    if (values.size() < 2) return;
    const Observation now = sense();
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

  // One tick: the monitor checks the next action's parameters, the executor runs it.
  bool step() {
    if (upcoming_.empty()) {
      return handle_failure(0, "plan ended without the goal", std::nullopt,
                            static_cast<int>(rt_.plan.operators.size()));
    }
    const Item item = upcoming_.front();
    const int agent = rt_.agent_of(item.op);
    const std::string name = rt_.agent_name(agent);
    const Observation before = sense();
    // The monitor checks the monitor parameters that end here: the causal links the next
    // action consumes, i.e. its preconditions (the paper's <v, d, t_s, t_e> at t_e).
    const bool holds = !before.outside() && planner::is_applicable(rt_.task, before.state, item.op);
    if (!holds)
      return handle_failure(agent,
                            before.outside()
                                ? "the world left the task: " + before.inexpressible[0]
                                : "a monitor parameter does not hold before " + action(item.op),
                            std::nullopt, item.plan_index);
    const std::string text = action(item.op);
    send(MessageKind::Execute, "control", name, {{"action", text}});
    result_.executed_cost += rt_.task.operators[item.op].cost;
    bool changed = false;
    if (!no_effect_injected(text)) {
      std::size_t pos = 0;
      const pddl::AtomText atom = pddl::read_atom(text, pos, "action");
      const auto refused = world_.apply({atom.name, atom.args, 0, 0}, tick_ + 1);
      changed = !refused.has_value();
      if (refused)
        send(MessageKind::Event, "world", name, {{"refused", text}, {"why", refused->message}});
    }
    const Observation after = sense();
    const bool no_effect = !after.outside() && after.state == before.state &&
                           planner::successor(rt_.task, before.state, item.op) != before.state;
    send(MessageKind::Observation, name, name,
         {{"action", text},
          {"effect", no_effect ? "none"
                     : changed ? "applied"
                               : "refused"}});
    upcoming_.pop_front();
    if (no_effect)
      return handle_failure(
          agent, "no effect: " + text,
          item.plan_index >= 0 ? std::optional<int>(item.plan_index + 1) : std::nullopt,
          item.plan_index);
    return true;
  }

  // The paper's order: the agent's own reactive planner, the other agents, the planner.
  bool handle_failure(int agent, const std::string& what, std::optional<int> failed_step,
                      int at_index) {
    FailureRecord record;
    record.tick = tick_;
    record.agent = rt_.agent_name(agent);
    record.what = what;
    send(MessageKind::Discrepancy, record.agent, record.agent, {{"what", what}});
    Timer timer;
    bool fixed = false;
    // The replanning baseline never asks its reactive planner (and builds no T').
    const bool reactive = options_.strategy == Strategy::Paper && !sense().outside();
    if (reactive) {
      RepairQuery query;
      query.observation = sense_for(agent);
      query.failed_step = failed_step;
      (void)at_index;
      RepairAnswer answer = repair(rt_.context(agent), query);
      if (failed_step && !back_on_plan(answer)) {
        // No way around the action that did nothing: try it again (the plan from s_{N-1},
        // which T' holds), as an executor would before anyone replans.
        query.failed_step.reset();
        answer = repair(rt_.context(agent), query);
      }
      if (back_on_plan(answer)) {
        take_recovery(answer.recovery, rejoin_step(answer));
        record.fixed_by =
            answer.status == RepairStatus::RepairedOnline ? FixedBy::Online : FixedBy::TPrime;
        send(MessageKind::Recovery, record.agent, record.agent,
             {{"by", status_name(answer.status)},
              {"actions", actions_of(answer.recovery)},
              {"resume_step", answer.resume_step}});
        fixed = true;
      } else if (!answer.help.empty() && rt_.team.agents.size() > 1) {
        fixed = ask_for_help(agent, answer, record);
      }
    }
    if (!fixed) {
      send(MessageKind::ReplanRequest, record.agent, "planner", {{"what", what}});
      std::string why_not;
      sas::PddlText now = pddl_;
      now.problem = problem_from_state(pddl_, world_.true_atoms());
      now.problem_file = "the simulated world";
      auto replanned = plan_team(now, options_.agents, options_, limits_, why_not);
      if (replanned) {
        rt_ = std::move(*replanned);
        ++result_.plans_made;
        send_new_plan("planner");
        load_plan();
        record.fixed_by = FixedBy::Replan;
        fixed = true;
      } else {
        record.fixed_by = FixedBy::NotFixed;
        result_.reason = "not fixed: " + why_not;
      }
    }
    record.deliberation_s = timer.seconds();
    result_.failures.push_back(record);
    return fixed;
  }

  bool ask_for_help(int agent, const RepairAnswer& answer, FailureRecord& record) {
    AssistRequest request;
    request.from = rt_.team.agents[agent];
    nlohmann::json fluents = nlohmann::json::array();
    for (const HelpNeeded& h : answer.help) {
      request.fluents.push_back(h.atom);
      fluents.push_back(h.atom);
    }
    std::vector<HelperInput> helpers;
    for (int other = 0; other < static_cast<int>(rt_.team.agents.size()); ++other) {
      if (other == agent) continue;
      helpers.push_back({&rt_.context(other), sense_for(other), rt_.team.agents[other]});
    }
    send(MessageKind::HelpRequest, record.agent, "all", {{"fluents", fluents}});
    AssistOptions assist_options;
    assist_options.policy = options_.policy;
    const AssistAnswer help = assist(request, helpers, assist_options, limits_);
    for (const HelperAnswer& h : help.helpers)
      send(MessageKind::HelpAnswer, h.agent, record.agent,
           {{"answer", verdict_name(h.verdict)},
            {"path", actions_of(h.path)},
            {"total_cost", h.total_cost}});
    if (help.status != AssistStatus::Helped) return false;
    const HelperAnswer& chosen = help.helpers[help.chosen];
    // After the helper's path the asker goes on with its own recovery (the fluents it
    // needed now hold); failing that, the helper's own way back onto the plan.
    std::vector<int> ops = chosen.path;
    RepairQuery after;
    after.observation = sense_for(agent);
    const sas::Task& own_task = rt_.context(agent).ts().task;
    for (int op : chosen.path)
      after.observation.state = planner::successor(own_task, after.observation.state, op);
    const RepairAnswer own = repair(rt_.context(agent), after);
    int resume = static_cast<int>(rt_.plan.operators.size());
    if (back_on_plan(own)) {
      ops.insert(ops.end(), own.recovery.begin(), own.recovery.end());
      resume = rejoin_step(own);
    } else if (chosen.back && back_on_plan(*chosen.back)) {
      ops.insert(ops.end(), chosen.back->recovery.begin(), chosen.back->recovery.end());
      resume = rejoin_step(*chosen.back);
    }
    take_recovery(ops, resume);
    record.fixed_by = FixedBy::OtherAgent;
    return true;
  }

  nlohmann::json actions_of(const std::vector<int>& ops) const {
    nlohmann::json out = nlohmann::json::array();
    for (int op : ops) out.push_back(action(op));
    return out;
  }

  void take_recovery(const std::vector<int>& recovery, int resume_step) {
    upcoming_.clear();
    for (int op : recovery) upcoming_.push_back({op, -1});
    for (int i = std::max(0, resume_step); i < static_cast<int>(rt_.plan.operators.size()); ++i)
      upcoming_.push_back({rt_.plan.operators[i], i});
  }

  const sas::PddlText& pddl_;
  const SimulateOptions& options_;
  Transport& transport_;
  ResourceLimits& limits_;
  pddl::ParsedTask parsed_;
  validate::Execution world_;
  std::mt19937_64 rng_;
  std::vector<char> pending_no_effect_;
  TeamRuntime rt_;
  std::deque<Item> upcoming_;  // the actions still to run: recovery, then the plan
  SimulateResult result_;
  int tick_ = 0;
  double next_progress_s_ = 2;
};

}  // namespace

SimulateResult simulate(const sas::PddlText& pddl, const SimulateOptions& options,
                        Transport& transport, ResourceLimits& limits) {
  Run run(pddl, options, transport, limits);
  return run.run();
}

}  // namespace mars::reactive
