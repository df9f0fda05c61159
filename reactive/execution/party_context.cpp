#include "reactive/execution/party_context.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "parser/atom_text.h"
#include "planner/plan.h"
#include "reactive/failures/ground_model.h"

namespace mars::reactive {

PartyContext::PartyContext(Party party_, sas::PddlText pddl_, AgentOptions options_,
                           Transport& transport_, ResourceLimits& limits_)
    : party(std::move(party_)),
      pddl(std::move(pddl_)),
      options(std::move(options_)),
      lead(parties_of(options).front().name),
      transport(transport_),
      limits(limits_) {}

void PartyContext::send_json(MessageKind kind, const std::string& to, nlohmann::json body) {
  Message m{kind, tick, party.name, to, std::move(body), {}};
  stamp_sent(m);
  transport.send(std::move(m));
}

std::string PartyContext::own_agent() const {
  return party.role == Role::Agent && !options.team.empty() ? party.name : std::string();
}

std::vector<int> PartyContext::monitored_agents() const {
  if (!plan) return {};
  if (party.role == Role::Monitor) {
    std::vector<int> all(plan->team().agents.size());
    for (std::size_t a = 0; a < all.size(); ++a) all[a] = static_cast<int>(a);
    return all;
  }
  if (options.team.empty()) return {0};
  const int own = plan->agent_index(party.name);
  return own >= 0 ? std::vector<int>{own} : std::vector<int>{};
}

std::vector<std::string> PartyContext::actions_of(const sas::Task& task,
                                                  const std::vector<int>& ops) {
  std::vector<std::string> out;
  for (int op : ops) out.push_back(planner::pddl_action(task.operators[op].name));
  return out;
}

RepairContext& PartyContext::repair_context() {
  if (plan->has_context()) return plan->context(own_agent(), options.extend);
  Timer timer;
  const double cpu_start = thread_cpu_seconds();
  ExtendOptions extend = options.extend;
  if (extend.failures) {
    const sas::PddlText& now = plan->pddl();
    if (!grounded_failures_ || grounded_model_ != extend.failures.get() ||
        grounded_on_.domain != now.domain || grounded_on_.problem != now.problem) {
      ResourceLimits grounding(extend.time_limit_s, extend.memory_limit_bytes);
      grounded_failures_ = std::make_shared<const GroundModel>(*extend.failures, now, grounding);
      grounded_model_ = extend.failures.get();
      grounded_on_ = now;
      ++tprime_cost.model_groundings;
    }
    extend.grounded_failures = grounded_failures_;
  }
  // Within a budget only with a failure model: its probabilities say which seeds go first.
  if (extend.failures) extend.work_budget = tprime_budget();
  RepairContext& ctx = plan->context(own_agent(), extend);
  const bool first = tprime_cost.built++ == 0;
  (first ? tprime_cost.first_s : tprime_cost.later_s) += timer.seconds();
  (first ? tprime_cost.first_cpu_s : tprime_cost.later_cpu_s) += thread_cpu_seconds() - cpu_start;
  return ctx;
}

void PartyContext::take_plan(AgentPlan next, bool by_schedule) {
  if (by_schedule) {
    // The plan in the schedule's order: by time, then as planned. Any order of the steps
    // of one time gives the same outcome, so this order runs as the plan did.
    const Schedule& schedule = next.progress().schedule();
    std::vector<int> order(next.steps());
    for (int i = 0; i < next.steps(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return schedule.time[a] < schedule.time[b]; });
    if (!std::is_sorted(order.begin(), order.end())) {
      std::vector<std::string> actions;
      for (int i : order) actions.push_back(next.step_action(i));
      std::string why_not;
      if (auto reordered = next.rebased(next.task().initial_state, actions, why_not))
        next = std::move(*reordered);
    }
  }
  plan = std::move(next);
  ++plan_version;
}

std::vector<std::string> PartyContext::relevant_world() const {
  if (ignored_atoms.empty()) return world;
  std::vector<std::string> out;
  for (const std::string& a : world)
    if (!ignored_atoms.count(pddl::normalize_atom(a))) out.push_back(a);
  return out;
}

long long PartyContext::search_budget() const {
  // A search that may not cost much more than the planner did: twice its expansions (the
  // reactive searches steer by a weaker estimate), with a floor so that a plan found at
  // once still leaves a helper's errand of a few steps. Expansions, not seconds: the same
  // seed gives the same run.
  constexpr long long kFloor = 500;
  const long long planned = last_planning.expanded > 0 ? 2 * last_planning.expanded : 20000;
  return std::max(kFloor, std::min<long long>(20000, planned));
}

long long PartyContext::tprime_budget() const {
  // A T' may cost a multiple of what the planner spent on the plan (measured: at 32 times
  // its expansions T' answers as many failures as unbounded on rovers, satellite and
  // logistics00 p05-p08, for less than half the CPU; bench/README.md), with a floor for a
  // plan found at once. Expansions, not seconds: the same seed gives the same run.
  if (options.tprime_budget <= 0) return -1;
  constexpr long long kFloor = 200;
  const double planned = static_cast<double>(std::max(kFloor, last_planning.expanded));
  return static_cast<long long>(options.tprime_budget * planned);
}

std::set<std::string> PartyContext::distrusted() const {
  std::set<std::string> out;
  for (const auto& [action, times] : no_effect_in_a_row)
    if (times >= 2) out.insert(action);
  return out;
}

}  // namespace mars::reactive
