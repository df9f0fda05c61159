#include "planner/plan_history.h"

#include <nlohmann/json.hpp>

namespace mars::planner {

bool PlanHistory::record(PlanPhase phase, const std::optional<Plan>& plan) {
  const bool better =
      plan && (!best || plan->cost < best->cost ||
               (plan->cost == best->cost && plan->operators.size() < best->operators.size()));
  if (better) {
    best = plan;
    found_by = phase.phase;
  }
  if (plan) phase.cost = plan->cost;
  if (best) {
    phase.best_cost = best->cost;
    phase.length = best->operators.size();
  }
  phase.time_s = timer.seconds();
  phase.cpu_s = thread_cpu_seconds() - cpu_start_s;
  phases.push_back(std::move(phase));
  if (better && listener) listener(*best, *this);
  return better;
}

nlohmann::json phases_to_json(const std::vector<PlanPhase>& phases) {
  nlohmann::json out = nlohmann::json::array();
  const auto value = [](const auto& optional) {
    return optional ? nlohmann::json(*optional) : nlohmann::json(nullptr);
  };
  for (const PlanPhase& p : phases) {
    nlohmann::json entry = {
        {"phase", p.phase},          {"cost", value(p.cost)}, {"best_cost", value(p.best_cost)},
        {"length", value(p.length)}, {"time_s", p.time_s},    {"cpu_s", p.cpu_s}};
    if (p.search) entry["search"] = *p.search;
    if (p.expanded) entry["expanded"] = *p.expanded;
    if (p.weight) entry["weight"] = *p.weight;
    if (p.bound) entry["bound"] = *p.bound;
    if (p.stopped_by) entry["stopped_by"] = *p.stopped_by;
    if (p.in_budget) entry["in_budget"] = true;
    if (p.neighbourhood) entry["neighbourhood"] = *p.neighbourhood;
    if (p.graph_states) entry["graph_states"] = *p.graph_states;
    if (p.budget_s) entry["budget_s"] = *p.budget_s;
    out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace mars::planner
