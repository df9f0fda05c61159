#include "reactive/execution/planning_agent.h"

#include <fmt/format.h>

#include "core/progress.h"
#include "reactive/repair/reground.h"

namespace mars::reactive {

namespace {

std::vector<std::string> plan_actions(const AgentPlan& plan) {
  std::vector<std::string> out;
  for (int op : plan.plan().operators) out.push_back(plan.action(op));
  return out;
}

}  // namespace

bool PlanningAgent::first_plan() {
  Timer timer;
  const AgentOptions& options = party_.options;
  std::string why_not;
  auto plan = AgentPlan::translate(party_.pddl, options.team, party_.limits, why_not);
  const bool planned =
      plan && (options.first_plan.empty()
                   ? plan->make_plan(options.plan_time_limit_s, why_not)
                   : plan->adopt_plan(options.first_plan, options.first_plan_cost, why_not));
  if (!planned) {
    party_.send(MessageKind::TickDone, kControlName,
                TickDoneBody{FailureReport{"no first plan", "not-fixed", why_not}, false, {}});
    return false;
  }
  party_.send(MessageKind::NewPlan, "all",
              NewPlanBody{plan_actions(*plan), plan->plan().cost, std::nullopt, {}});
  const double planned_s = timer.seconds();
  take_plan(std::move(*plan), true);
  party_.send(
      MessageKind::TickDone, kControlName,
      TickDoneBody{
          std::nullopt, false, {{"planned_s", planned_s}, {"prepared_s", timer.seconds()}}});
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
  take_plan(std::move(*plan), true);
  return true;
}

bool PlanningAgent::replan(Failure& failure) {
  party_.send(MessageKind::ReplanRequest, party_.name(), ReplanRequestBody{{}, failure.what});
  sas::PddlText now = party_.pddl;
  now.problem = problem_from_state(party_.pddl, party_.world);
  now.problem_file = "the simulated world";
  // The agents that are gone (their presence lost) get no part in the new plan.
  std::vector<std::string> without;
  for (const std::string& a : party_.options.team)
    if (a != party_.name() && !party_.transport.present(a)) without.push_back(a);
  std::string why_not;
  auto plan = AgentPlan::translate(now, party_.options.team, party_.limits, why_not, without);
  if (!plan || !plan->make_plan(party_.options.plan_time_limit_s, why_not)) {
    if (!without.empty()) why_not += fmt::format(" (without {})", fmt::join(without, ", "));
    failure.fixed_by = FixedBy::NotFixed;
    failure.reason = why_not;
    return false;
  }
  party_.send(MessageKind::NewPlan, "all",
              NewPlanBody{plan_actions(*plan), plan->plan().cost, party_.world, without});
  take_plan(std::move(*plan), false);  // its T' after the tick (build_pending)
  failure.fixed_by = FixedBy::Replan;
  return true;
}

void PlanningAgent::take_plan(AgentPlan plan, bool build_now) {
  const bool first = !party_.plan;
  party_.plan = std::move(plan);
  party_.load_queue({}, 0);
  if (build_now) build_context(first);
}

void PlanningAgent::build_pending() {
  // After a replan its own T' is built while the new plan runs, not inside the failure's
  // deliberation (the other agents build theirs when the new plan reaches them).
  if (party_.plan && !party_.plan->has_context()) build_context(false);
}

void PlanningAgent::build_context(bool first) {
  if (party_.options.strategy != Strategy::Paper || !party_.plan) return;
  double seconds = 0;
  party_.plan->context(party_.own_agent(), party_.options.extend, &seconds);
  (first ? prepare_s_ : rebuild_s_) += seconds;
}

Timings PlanningAgent::report() const {
  return {{"prepare_s", prepare_s_}, {"rebuild_s", rebuild_s_}, {"translate_s", translate_s_}};
}

}  // namespace mars::reactive
