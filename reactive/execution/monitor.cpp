#include "reactive/execution/monitor.h"

#include <fmt/format.h>

#include "core/progress.h"
#include "planner/plan.h"
#include "reactive/execution/pddl_check.h"
#include "reactive/team/team_json.h"

namespace mars::reactive {

bool Monitor::set_aside_outside(const Observation& observation) {
  // Relevance: the remaining plan, run in the PDDL world as it is, still reaches the goal.
  // Only atoms can be set aside; a variable with no value is the world outside the task.
  if (observation.unknown_atoms.size() != observation.inexpressible.size()) return false;
  AgentPlan& plan = *party_.plan;
  std::string why_not;
  if (!plan_reaches_goal(party_.pddl, party_.world, plan.remaining_actions(), why_not))
    return false;
  for (const std::string& atom : observation.unknown_atoms) {
    party_.ignored_atoms.insert(atom);
    progress("{}: {} is outside the task, and the rest of the plan does not need it: ignored",
             party_.name(), atom);
  }
  return true;
}

std::optional<Discrepancy> Monitor::check(int agent) {
  AgentPlan& plan = *party_.plan;
  const PlanProgress& progress = plan.progress();
  Observation now = plan.sense(party_.relevant_world());
  if (now.outside()) {
    if (!set_aside_outside(now))
      return Discrepancy{Discrepancy::Kind::Outside,
                         "the world left the task: " + now.inexpressible[0],
                         "outside " + now.inexpressible[0], agent, -1};
    now = plan.sense(party_.relevant_world());
  }
  const sas::Task& task = plan.task();
  for (const CausalLink& link : progress.open_links(agent, true)) {
    if (now.state[link.fact.var] == link.fact.value) continue;
    const std::string atom = fact_atom(task, link.fact);
    const std::string from =
        link.producer == kInitialState ? "the start" : "step " + std::to_string(link.producer + 1);
    const std::string to = link.consumer == kGoal ? "the goal" : plan.step_action(link.consumer);
    return Discrepancy{
        Discrepancy::Kind::Link,
        fmt::format("a monitor parameter does not hold: {} (from {} to {})", atom, from, to),
        "link " + atom, agent, link.consumer};
  }
  const std::vector<char> disabled = disabled_operators(task, now);
  for (int step : progress.remaining()) {
    if (progress.agent_of_step(step) != agent || !disabled[plan.plan().operators[step]]) continue;
    return Discrepancy{
        Discrepancy::Kind::Static,
        fmt::format("a static monitor parameter does not hold before {} ({})",
                    plan.step_action(step), now.false_static.empty() ? "" : now.false_static[0]),
        "static " + plan.step_action(step), agent, step};
  }
  const int next = progress.next_step(agent);
  if (next >= 0 && progress.free(next) &&
      !planner::is_applicable(task, now.state, plan.plan().operators[next]))
    return Discrepancy{Discrepancy::Kind::Link,
                       "a monitor parameter does not hold before " + plan.step_action(next),
                       "before " + plan.step_action(next), agent, next};
  // The goal, once every step is done: watched by the first agent.
  if (agent == 0 && progress.all_done() && !planner::satisfies_goal(task, now.state))
    return Discrepancy{Discrepancy::Kind::Ended, "plan ended without the goal", "ended", agent, -1};
  return std::nullopt;
}

void Monitor::started(int agent, int step) {
  running_[agent] = {step, party_.plan->sense(party_.relevant_world()).state};
}

Monitor::After Monitor::after(int agent) {
  AgentPlan& plan = *party_.plan;
  const Running running = running_.at(agent);
  running_.erase(agent);
  After out{agent, running.step, plan.step_action(running.step), false};
  const Observation now = plan.sense(party_.relevant_world());
  const int op = plan.plan().operators[running.step];
  // Other agents acted in the same tick: only what this action was to change is its
  // effect. It had none when a value it was to set is not there.
  const std::vector<int> expected = planner::successor(plan.task(), running.before, op);
  if (now.outside()) return out;
  for (std::size_t var = 0; var < expected.size(); ++var)
    if (expected[var] != running.before[var] && now.state[var] != expected[var])
      out.no_effect = true;
  return out;
}

namespace {

// Every unconditional effect of `op` holds in `state` (and it has one).
bool effects_hold(const sas::Operator& op, const std::vector<int>& state) {
  bool any = false;
  for (const sas::Effect& e : op.effects) {
    if (!e.conditions.empty()) continue;
    if (state[e.var] != e.value) return false;
    any = true;
  }
  return any;
}

}  // namespace

std::vector<int> Monitor::done_by_world() {
  std::vector<int> out;
  AgentPlan& plan = *party_.plan;
  const Observation now = plan.sense(party_.relevant_world());
  if (now.outside()) return out;
  PlanProgress& progress = plan.progress();
  std::vector<char> running(plan.steps(), 0);
  for (const auto& [agent, r] : running_) running[r.step] = 1;
  for (int step : progress.remaining()) {
    if (running[step] || !progress.free(step)) continue;
    if (!effects_hold(plan.task().operators[plan.plan().operators[step]], now.state)) continue;
    progress.mark_done(step);
    out.push_back(step);
  }
  return out;
}

Monitor::Stalled Monitor::recheck(int step) {
  AgentPlan& plan = *party_.plan;
  const Observation now = plan.sense(party_.relevant_world());
  if (now.outside()) return Stalled::Still;  // the monitor's check says the world left the task
  if (effects_hold(plan.task().operators[plan.plan().operators[step]], now.state))
    return Stalled::DoneByWorld;
  if (!planner::is_applicable(plan.task(), now.state, plan.plan().operators[step]))
    return Stalled::NotApplicable;
  return Stalled::Still;
}

}  // namespace mars::reactive
