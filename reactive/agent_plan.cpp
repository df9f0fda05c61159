#include "reactive/agent_plan.h"

#include <algorithm>

#include "core/error.h"
#include "parser/parser.h"
#include "planner/search.h"
#include "sas/translate.h"

namespace mars::reactive {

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
  out.task_ = std::make_unique<sas::Task>(std::move(translated.task));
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
  for (int op = 0; op < out.task_->num_operators(); ++op)
    out.op_by_action_.emplace(out.action(op), op);
  return out;
}

bool AgentPlan::make_plan(double time_limit_s, std::string& why_not) {
  ResourceLimits plan_limits(time_limit_s, std::nullopt);
  const planner::SearchResult result = planner::solve(*task_, planner::SearchConfig{}, plan_limits);
  if (!result.plan) {
    why_not = "the planner found no plan from the world's state";
    return false;
  }
  plan_ = *result.plan;
  return true;
}

bool AgentPlan::adopt_plan(const std::vector<std::string>& actions, long long cost,
                           std::string& why_not) {
  planner::Plan plan;
  for (const std::string& a : actions) {
    const auto op = operator_of(a);
    if (!op) {
      why_not = "the new plan's action " + a + " is not an action of the task";
      return false;
    }
    plan.operators.push_back(*op);
  }
  plan.cost = cost;
  plan_ = std::move(plan);
  return true;
}

std::string AgentPlan::action(int op) const {
  return planner::pddl_action(task_->operators[op].name);
}

std::optional<int> AgentPlan::operator_of(const std::string& action) const {
  const auto it = op_by_action_.find(action);
  if (it == op_by_action_.end()) return std::nullopt;
  return it->second;
}

int AgentPlan::agent_of(int op) const {
  return team_.agents.empty() ? 0 : std::max(0, team_.owner[op]);
}

Observation AgentPlan::sense(const std::vector<std::string>& true_atoms) {
  if (!reader_) {
    reader_ = std::make_unique<ObservationReader>(*task_, pddl_);
    reader_->prepare();
  }
  try {
    return reader_->read(atoms_as_observed(true_atoms), "the simulated world");
  } catch (const InputError& e) {
    // Two values of one variable (an event set one atom and left the other): a world the
    // task cannot express, as an atom it never reached is, answered by replanning.
    Observation outside;
    outside.inexpressible.push_back(e.message());
    return outside;
  }
}

RepairContext& AgentPlan::context(const std::string& agent, const ExtendOptions& options,
                                  double* built_s) {
  if (!context_) {
    Timer timer;
    ExtendOptions o = options;
    if (!agent.empty()) {
      o.agent = agent;
      o.team = team_.agents;
    }
    ts_ = std::make_unique<TransitionSystem>(extend(*task_, plan_, o, pddl_));
    context_ = std::make_unique<RepairContext>(*ts_);
    context_->observations().prepare();
    if (built_s) *built_s = timer.seconds();
  }
  return *context_;
}

}  // namespace mars::reactive
