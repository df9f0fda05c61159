#include "reactive/execution/planning_agent.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/progress.h"
#include "planner/plan.h"
#include "reactive/observation/reground.h"

namespace mars::reactive {

namespace {

std::vector<std::string> plan_actions(const AgentPlan& plan) {
  std::vector<std::string> out;
  for (int op : plan.plan().operators) out.push_back(plan.action(op));
  return out;
}

// Whether `actions` run in `plan`'s task from its initial state and reach the goal.
bool reaches_goal(const AgentPlan& plan, const std::vector<std::string>& actions) {
  std::vector<int> state = plan.task().initial_state;
  for (const std::string& a : actions) {
    const auto op = plan.operator_of(a);
    if (!op || !planner::is_applicable(plan.task(), state, *op)) return false;
    state = planner::successor(plan.task(), state, *op);
  }
  return planner::satisfies_goal(plan.task(), state);
}

}  // namespace

bool PlanningAgent::first_plan() {
  Timer timer;
  const AgentOptions& options = party_.options;
  std::string why_not;
  auto plan = AgentPlan::translate(party_.pddl, options.team, party_.limits, why_not);
  PlanningCost cost;
  const bool planned =
      plan && (options.first_plan.empty()
                   ? plan->make_plan(options.plan_time_limit_s, why_not, {}, &cost)
                   : plan->adopt_plan(options.first_plan, options.first_plan_cost, why_not));
  if (!planned) {
    party_.send(MessageKind::TickDone, kControlName,
                TickDoneBody{
                    FailureReport{"no first plan", FixedBy::NotFixed, why_not}, false, {}, {}, {}});
    return false;
  }
  party_.last_planning = cost;
  party_.send(MessageKind::NewPlan, "all",
              NewPlanBody{plan_actions(*plan), plan->plan().cost, std::nullopt, {}, cost.expanded});
  const double planned_s = timer.seconds();
  party_.take_plan(std::move(*plan));
  build_context(true);
  party_.send(MessageKind::TickDone, kControlName,
              TickDoneBody{std::nullopt,
                           false,
                           {{"planned_s", planned_s}, {"prepared_s", timer.seconds()}},
                           {},
                           {}});
  return true;
}

bool PlanningAgent::take_new_plan(const NewPlanBody& body, const std::string& from) {
  Timer timer;
  sas::PddlText now = party_.pddl;
  if (body.state) {
    now.problem = problem_from_state(party_.pddl, *body.state);
    now.problem_file = "the simulated world";
  }
  std::string why_not;
  auto plan = AgentPlan::translate(now, party_.options.team, party_.limits, why_not, body.without);
  if (plan && !plan->adopt_plan(body.plan, body.cost, why_not)) plan.reset();
  translate_s_ += timer.seconds();
  if (!plan) {
    progress("{}: cannot take the new plan of {}: {}", party_.name(), from, why_not);
    return false;
  }
  if (body.expanded >= 0) party_.last_planning.expanded = body.expanded;
  party_.take_plan(std::move(*plan));
  build_context(!first_built_);
  return true;
}

bool PlanningAgent::take_recovery(const RecoveryBody& recovery, const std::string& from) {
  if (!party_.plan || !recovery.state) return false;
  const Observation seen = party_.plan->sense(*recovery.state);
  std::string why_not = seen.outside() ? "its world is outside the task" : "";
  std::optional<AgentPlan> next;
  if (!seen.outside()) next = party_.plan->rebased(seen.state, recovery.plan, why_not);
  if (!next) {
    progress("{}: cannot take the recovery of {}: {}", party_.name(), from, why_not);
    return false;
  }
  party_.take_plan(std::move(*next));
  return true;
}

bool PlanningAgent::replan(Failure& failure, const std::vector<std::string>& without_given) {
  party_.send(MessageKind::ReplanRequest, party_.name(), ReplanRequestBody{{}, failure.what, {}});
  const std::vector<std::string> world = party_.relevant_world();
  sas::PddlText now = party_.pddl;
  now.problem = problem_from_state(party_.pddl, world);
  now.problem_file = "the simulated world";
  // The agents that are gone (their presence lost) get no part in the new plan.
  std::vector<std::string> without = without_given;
  for (const std::string& a : party_.options.team)
    if (a != party_.name() && !party_.transport.present(a) &&
        std::find(without.begin(), without.end(), a) == without.end())
      without.push_back(a);
  std::string why_not;
  auto plan = AgentPlan::translate(now, party_.options.team, party_.limits, why_not, without);
  bool planned = false;
  PlanningCost cost;
  // The old plan first: the steps still to run, when they still reach the goal from the
  // world as it is. When one of them is an action that keeps doing nothing, a plan without
  // it is looked for first, and the old steps taken only when there is none.
  const std::set<std::string> distrusted = party_.distrusted();
  std::vector<std::string> rest;
  if (plan && party_.plan && without.empty()) rest = party_.plan->remaining_actions();
  const bool rest_trusted = std::none_of(
      rest.begin(), rest.end(), [&](const std::string& a) { return distrusted.count(a) != 0; });
  const auto take_rest = [&] {
    if (rest.empty() || !reaches_goal(*plan, rest)) return false;
    long long c = 0;
    for (const std::string& a : rest) c += plan->task().operators[*plan->operator_of(a)].cost;
    return plan->adopt_plan(rest, c, why_not);
  };
  if (plan && rest_trusted) planned = take_rest();
  if (plan && !planned) {
    planned = plan->make_plan(party_.options.plan_time_limit_s, why_not, distrusted, &cost);
    if (planned) party_.last_planning = cost;
    if (!planned && !rest_trusted) planned = take_rest();
    if (!planned && !distrusted.empty()) {  // without them there is none: trust them again
      planned = plan->make_plan(party_.options.plan_time_limit_s, why_not, {}, &cost);
      if (planned) party_.last_planning = cost;
    }
  }
  if (!planned) {
    if (!without.empty()) why_not += fmt::format(" (without {})", fmt::join(without, ", "));
    failure.fixed_by = FixedBy::NotFixed;
    failure.reason = why_not;
    return false;
  }
  party_.send(MessageKind::NewPlan, "all",
              NewPlanBody{plan_actions(*plan), plan->plan().cost, world, without,
                          cost.expanded > 0 ? cost.expanded : -1});
  party_.take_plan(std::move(*plan));  // its T' after the tick (build_pending)
  failure.fixed_by = FixedBy::Replan;
  return true;
}

void PlanningAgent::build_pending() {
  // After a new plan a T' is built while the plan runs, not inside a failure's
  // deliberation.
  if (party_.plan && !party_.plan->has_context()) build_context(!first_built_);
}

void PlanningAgent::build_context(bool first) {
  if (party_.options.strategy != Strategy::Paper || !party_.plan) return;
  double seconds = 0;
  party_.plan->context(party_.own_agent(), party_.options.extend, &seconds);
  (first ? prepare_s_ : rebuild_s_) += seconds;
  first_built_ = true;
}

Timings PlanningAgent::report() const {
  return {{"prepare_s", prepare_s_}, {"rebuild_s", rebuild_s_}, {"translate_s", translate_s_}};
}

}  // namespace mars::reactive
