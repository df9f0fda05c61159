#include "reactive/execution/agent_plan.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "parser/parser.h"
#include "planner/search.h"
#include "sas/translate.h"

namespace mars::reactive {

struct AgentPlan::Reader {
  Reader(std::shared_ptr<sas::Task> t, const sas::PddlText& pddl)
      : task(std::move(t)), reader(*task, pddl) {}
  std::shared_ptr<sas::Task> task;
  ObservationReader reader;
};

ObservedAtoms atoms_as_observed(const std::vector<std::string>& true_atoms) {
  ObservedAtoms atoms;
  for (const std::string& a : true_atoms) atoms.true_atoms.push_back({a, "world", 0, 0, {}});
  return atoms;
}

std::optional<AgentPlan> AgentPlan::translate(const sas::PddlText& pddl,
                                              const std::vector<std::string>& agents,
                                              ResourceLimits& limits, std::string& why_not,
                                              const std::vector<std::string>& without) {
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  sas::TranslationResult translated = sas::translate(parsed.domain, parsed.problem, {}, limits);
  if (translated.proven_unsolvable) {
    why_not =
        "the goal is not reachable from the world's state (" + translated.unsolvable_reason + ")";
    return std::nullopt;
  }
  AgentPlan out;
  out.pddl_ = pddl;
  out.task_ = std::make_shared<sas::Task>(std::move(translated.task));
  if (!agents.empty()) {
    std::vector<sas::Operator> kept;
    for (sas::Operator& op : out.task_->operators) {
      const int owner = operator_owner(op.name, agents);
      if (owner >= 0 && std::find(without.begin(), without.end(), agents[owner]) == without.end())
        kept.push_back(std::move(op));
    }
    out.task_->operators = std::move(kept);
    out.team_ = make_team(*out.task_, agents);
  }
  auto by_action = std::make_shared<std::unordered_map<std::string, int>>();
  for (int op = 0; op < out.task_->num_operators(); ++op) by_action->emplace(out.action(op), op);
  out.op_by_action_ = std::move(by_action);
  out.reader_ = std::make_shared<std::shared_ptr<Reader>>();
  out.start_progress();
  return out;
}

void AgentPlan::start_progress() {
  std::vector<int> owner(task_->num_operators(), 0);
  for (int op = 0; op < task_->num_operators(); ++op) owner[op] = agent_of(op);
  progress_ = PlanProgress(*task_, plan_.operators, owner);
}

bool AgentPlan::make_plan(double time_limit_s, std::string& why_not,
                          const std::set<std::string>& excluded, PlanningCost* cost) {
  ResourceLimits plan_limits(time_limit_s, std::nullopt);
  const double cpu_start = thread_cpu_seconds();
  planner::SearchResult result;
  if (excluded.empty()) {
    result = planner::solve(*task_, planner::SearchConfig{}, plan_limits);
  } else {
    // The actions it no longer trusts stay out of the plan (and the plan's operator
    // numbers are the task's).
    sas::Task trusted = *task_;
    std::vector<int> original;
    trusted.operators.clear();
    for (int op = 0; op < task_->num_operators(); ++op) {
      if (excluded.count(action(op))) continue;
      original.push_back(op);
      trusted.operators.push_back(task_->operators[op]);
    }
    result = planner::solve(trusted, planner::SearchConfig{}, plan_limits);
    if (result.plan)
      for (int& op : result.plan->operators) op = original[op];
  }
  if (cost) *cost = {result.statistics.expanded, thread_cpu_seconds() - cpu_start};
  if (!result.plan) {
    why_not = "the planner found no plan from the world's state";
    if (result.status == planner::SearchStatus::OutOfTime)
      why_not += fmt::format(" within its time limit of {} s", time_limit_s);
    return false;
  }
  plan_ = *result.plan;
  start_progress();
  return true;
}

bool AgentPlan::adopt_plan(const std::vector<std::string>& actions, long long cost,
                           std::string& why_not, bool check) {
  planner::Plan plan;
  for (const std::string& a : actions) {
    const auto op = operator_of(a);
    if (!op) {
      why_not = "the new plan's action " + a + " is not an action of the task";
      return false;
    }
    plan.operators.push_back(*op);
  }
  if (check) {
    std::vector<int> state = task_->initial_state;
    for (std::size_t i = 0; i < plan.operators.size(); ++i) {
      if (!planner::is_applicable(*task_, state, plan.operators[i])) {
        why_not = fmt::format("step {} of the new plan, {}, cannot run there", i + 1, actions[i]);
        return false;
      }
      state = planner::successor(*task_, state, plan.operators[i]);
    }
  }
  plan.cost = cost;
  plan_ = std::move(plan);
  start_progress();
  return true;
}

std::optional<AgentPlan> AgentPlan::rebased(const std::vector<int>& initial_state,
                                            const std::vector<std::string>& actions,
                                            std::string& why_not) const {
  AgentPlan out;
  out.pddl_ = pddl_;
  out.task_ = std::make_shared<sas::Task>(*task_);
  out.task_->initial_state = initial_state;
  out.team_ = team_;
  out.op_by_action_ = op_by_action_;
  out.reader_ = reader_;
  long long cost = 0;
  for (const std::string& a : actions)
    if (const auto op = operator_of(a)) cost += task_->operators[*op].cost;
  if (!out.adopt_plan(actions, cost, why_not, true)) return std::nullopt;
  return out;
}

std::string AgentPlan::action(int op) const {
  return planner::pddl_action(task_->operators[op].name);
}

std::optional<int> AgentPlan::operator_of(const std::string& action) const {
  const auto it = op_by_action_->find(action);
  if (it == op_by_action_->end()) return std::nullopt;
  return it->second;
}

int AgentPlan::agent_of(int op) const {
  return team_.agents.empty() ? 0 : std::max(0, team_.owner[op]);
}

int AgentPlan::agent_index(const std::string& name) const {
  if (team_.agents.empty()) return 0;
  return team_.agent_index(name);
}

std::vector<int> AgentPlan::expected_state() const {
  std::vector<int> state = task_->initial_state;
  for (int i = 0; i < steps(); ++i)
    if (progress_.done(i)) state = planner::successor(*task_, state, plan_.operators[i]);
  return state;
}

std::vector<std::string> AgentPlan::atoms_of_state(const std::vector<int>& state,
                                                   const std::vector<std::string>& world) const {
  const auto is_atom = [](const std::string& text) {
    return !text.empty() && text.front() == '(' && text.rfind("(not ", 0) != 0;
  };
  std::set<std::string> held;  // atoms some variable holds
  for (const sas::Variable& v : task_->variables)
    for (const std::string& value : v.values) held.insert(sas::value_name_to_pddl(value));
  std::vector<std::string> out;
  for (const std::string& a : world)
    if (!held.count(a)) out.push_back(a);
  for (int var = 0; var < task_->num_variables(); ++var) {
    const std::string atom = sas::value_name_to_pddl(task_->variables[var].values[state[var]]);
    if (is_atom(atom)) out.push_back(atom);
  }
  return out;
}

std::vector<std::string> AgentPlan::remaining_actions() const {
  std::vector<std::string> out;
  for (int i : progress_.remaining()) out.push_back(step_action(i));
  return out;
}

Observation AgentPlan::sense(const std::vector<std::string>& true_atoms) {
  if (!*reader_) {
    auto made = std::make_shared<Reader>(task_, pddl_);
    made->reader.prepare();
    *reader_ = std::move(made);
  }
  try {
    return (*reader_)->reader.read(atoms_as_observed(true_atoms), "the simulated world");
  } catch (const InputError& e) {
    // Two values of one variable (an event set one atom and left the other): a world the
    // task cannot express, as an atom it never reached is (the monitor sets it aside when
    // the rest of the plan still reaches the goal in the PDDL world, else it is a failure).
    // Which of the two holds, the sensors cannot say: the state is the one the plan
    // expects, so that every reader of `state` has one of the task's states.
    Observation outside;
    outside.inexpressible.push_back(e.message());
    outside.state = expected_state();
    outside.true_atoms = true_atoms;
    return outside;
  }
}

RepairContext& AgentPlan::context(const std::string& agent, const ExtendOptions& options) {
  if (!context_) {
    ExtendOptions o = options;
    if (!agent.empty()) {
      o.agent = agent;
      o.team = team_.agents;
    }
    ts_ = std::make_unique<TransitionSystem>(extend(*task_, plan_, o, pddl_));
    context_ = std::make_unique<RepairContext>(*ts_);
    context_->observations().prepare();
  }
  return *context_;
}

}  // namespace mars::reactive
