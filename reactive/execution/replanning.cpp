#include "reactive/execution/replanning.h"

#include <fmt/format.h>

#include "planner/plan.h"
#include "planner/search.h"
#include "reactive/observation/reground.h"

namespace mars::reactive {

namespace {

// The planner on a task grounded again from an observed state.
struct NewPlan {
  std::optional<std::vector<std::string>> actions;  // "(navigate rover-a w2 w1)", ...
  long long cost = 0;
  std::string reason;  // when there is none
  std::optional<planner::SearchResult> search;
  bool proven_unsolvable = false;  // no plan, by translation or by a search exhausted
};

bool proved_no_plan(const planner::SearchResult& result) {
  return result.status == planner::SearchStatus::Unsolvable;
}

NewPlan plan_regrounded(const sas::PddlText& pddl, const std::vector<std::string>& true_atoms,
                        const std::string& agent, const std::vector<std::string>& team,
                        ResourceLimits& limits) {
  NewPlan out;
  RegroundTask regrounded = reground(pddl, true_atoms, agent, team, limits);
  if (!regrounded.task) {  // the translation proved the goal out of reach
    out.reason = std::move(regrounded.reason);
    out.proven_unsolvable = true;
    return out;
  }
  const sas::Task& task = *regrounded.task;
  planner::SearchResult result = planner::solve(task, planner::SearchConfig{}, limits);
  if (result.plan) {
    std::vector<std::string> actions;
    for (int op : result.plan->operators)
      actions.push_back(planner::pddl_action(task.operators[op].name));
    out.actions = std::move(actions);
    out.cost = result.plan->cost;
  } else {
    out.reason = !agent.empty()  ? fmt::format("the planner found no plan with {}'s actions", agent)
                 : !team.empty() ? "the planner found no plan with the team's actions"
                                 : "the planner found no plan";
    out.proven_unsolvable = proved_no_plan(result);
  }
  out.search = std::move(result);
  return out;
}

// The planner from the observed state in T''s task, with the allowed operators only.
bool replan_in_task(const TransitionSystem& ts, const std::vector<int>& state,
                    const std::vector<char>& allowed, ResourceLimits& limits,
                    RepairAnswer& answer) {
  sas::Task task = ts.task();
  task.initial_state = state;
  std::vector<int> original;
  task.operators.clear();
  for (int op = 0; op < ts.task().num_operators(); ++op) {
    if (!allowed[op]) continue;
    original.push_back(op);
    task.operators.push_back(ts.task().operators[op]);
  }
  planner::SearchResult result = planner::solve(task, planner::SearchConfig{}, limits);
  const bool solved = result.plan.has_value();
  if (solved) {
    answer.status = RepairStatus::Replanned;
    answer.recovery.clear();
    for (int op : result.plan->operators) answer.recovery.push_back(original[op]);
    answer.recovery_cost = result.plan->cost;
    answer.resume_step = ts.plan_length();
  }
  answer.replan_search = std::move(result);
  return solved;
}

}  // namespace

RepairAnswer repair_then_replan(const RepairContext& ctx, const RepairQuery& query) {
  ResourceLimits limits(query.time_limit_s, std::nullopt);  // from before the repair
  RepairAnswer answer = repair(ctx, query);
  if (answer.status != RepairStatus::NeedsHelp && answer.status != RepairStatus::NoHelper &&
      answer.status != RepairStatus::NeedsReplan)
    return answer;
  const TransitionSystem& ts = ctx.ts();
  const Observation& observation = query.observation;
  // Unsolvable, not needs-help: a T' of no single agent has nobody to ask, and the replan
  // kept every operator the state allows (none left out for having failed), so its proof
  // that no plan exists is the last word.
  const bool last_word =
      ts.options.agent.empty() && !query.failed_step && query.excluded_ops.empty();
  if (!observation.outside()) {
    if (!replan_in_task(ts, observation.state, allowed_operators(ctx, query), limits, answer)) {
      if (last_word && proved_no_plan(*answer.replan_search)) {
        answer.status = RepairStatus::Unsolvable;
        answer.reason += "; the planner proved that no plan reaches the goal from the state";
      } else {
        answer.reason += "; replanning with the allowed actions found no plan either";
      }
    }
    return answer;
  }
  if (!ts.pddl.present()) {
    answer.reason += "; the task came from a .sas file, so it cannot be grounded again";
    return answer;
  }
  NewPlan replanned =
      plan_regrounded(ts.pddl, observation.true_atoms, ts.options.agent, ts.options.team, limits);
  answer.replan_search = std::move(replanned.search);
  if (!replanned.actions) {
    if (last_word && replanned.proven_unsolvable) answer.status = RepairStatus::Unsolvable;
    answer.reason += "; grounded again from the observed state: " + replanned.reason;
    return answer;
  }
  answer.status = RepairStatus::Replanned;
  answer.replan_actions = std::move(*replanned.actions);
  answer.recovery_cost = replanned.cost;
  answer.resume_step = ts.plan_length();
  answer.reason.clear();
  return answer;
}

AssistAnswer assist_then_replan(const AssistRequest& request,
                                const std::vector<HelperInput>& helpers,
                                const AssistOptions& options, ResourceLimits& limits) {
  AssistAnswer out = assist(request, helpers, options, limits);
  if (out.status != AssistStatus::NeedsReplan) return out;
  const TransitionSystem& first = helpers[0].context->ts();
  if (!first.pddl.present()) {
    out.reason += "; replanning needs the PDDL, and these T's came from a .sas task";
    return out;
  }
  // The team replans from the joint observed state with every agent's actions.
  const NewPlan replanned = plan_regrounded(first.pddl, helpers[0].observation.true_atoms, "",
                                            helpers[0].context->team().agents, limits);
  if (replanned.actions) {
    out.status = AssistStatus::Replanned;
    out.replan_actions = *replanned.actions;
  } else {
    out.reason += "; " + replanned.reason;
  }
  return out;
}

}  // namespace mars::reactive
