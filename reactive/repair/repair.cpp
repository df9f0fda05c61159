#include "reactive/repair/repair.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "core/limits.h"
#include "planner/bounded_search.h"
#include "planner/plan.h"
#include "reactive/agents/agents.h"
#include "reactive/agents/team.h"
#include "reactive/repair/help.h"
#include "reactive/tprime/kernel_distance.h"

namespace mars::reactive {

const char* status_name(RepairStatus status) {
  switch (status) {
    case RepairStatus::OnPlan:
      return "on-plan";
    case RepairStatus::Repaired:
      return "repaired";
    case RepairStatus::RepairedOnline:
      return "repaired-online";
    case RepairStatus::Replanned:
      return "replanned";
    case RepairStatus::NeedsHelp:
      return "needs-help";
    case RepairStatus::NeedsReplan:
      return "needs-replan";
    case RepairStatus::NoHelper:
      return "no-helper";
    case RepairStatus::Unsolvable:
      return "unsolvable";
  }
  return "?";
}

RepairContext::~RepairContext() = default;

RepairContext::RepairContext(const TransitionSystem& ts)
    : ts_(ts),
      agent_ops_(ts.agent_ops ? *ts.agent_ops
                              : agent_operators(ts.task, ts.options.agent, ts.options.team)),
      observations_(ts.task, ts.pddl, ts.atom_index) {}

KernelDistance& RepairContext::distance() const {
  std::call_once(distance_made_, [&] {
    std::vector<char> own(ts_.task.num_operators(), 0);
    for (int op : agent_ops_) own[op] = 1;
    distance_ = std::make_unique<KernelDistance>(ts_.task, own, ts_.kernels, ts_.suffix_cost);
  });
  return *distance_;
}

const planner::SuccessorGenerator& RepairContext::successors() const {
  std::call_once(successors_made_, [&] {
    if (ts_.stored) successors_ = ts_.stored->successors(ts_.task);
    if (!successors_) successors_ = std::make_unique<planner::SuccessorGenerator>(ts_.task);
  });
  return *successors_;
}

const Team& RepairContext::team() const {
  std::call_once(team_made_,
                 [&] { team_ = std::make_unique<Team>(make_team(ts_.task, ts_.options.team)); });
  return *team_;
}

namespace {

// The search over T''s own transitions is bounded by T' itself.
constexpr long long kUnlimitedExpansions = std::numeric_limits<long long>::max();

// What a recovery may use and where it may rejoin the plan.
struct Constraints {
  std::vector<char> allowed;  // per operator
  int lo = 0;                 // rejoin at s_j for lo <= j <= hi
  int hi = 0;
  bool unconstrained = true;       // the T' lookup (cost_to_go) answers as it is
  std::vector<std::string> named;  // the constraints in force, for reasons

  bool may_rejoin(int j) const { return j >= lo && j <= hi; }
};

bool rejoins_at(const TransitionSystem& ts, std::span<const int> state, int j) {
  if (ts.options.match == Match::Exact) {
    const int id = ts.find(state);
    return id >= 0 && ts.plan_state_ids[j] == id;
  }
  return satisfies(state, ts.kernels[j]);
}

// The highest step the state may rejoin at, or -1 (the cheapest: costs are >= 0).
int best_rejoin(const TransitionSystem& ts, std::span<const int> state, const Constraints& c) {
  for (int j = c.hi; j >= c.lo; --j)
    if (rejoins_at(ts, state, j)) return j;
  return -1;
}

Constraints make_constraints(const RepairContext& ctx, const RepairQuery& query,
                             const std::vector<char>& disabled) {
  const TransitionSystem& ts = ctx.ts();
  const int n = ts.plan_length();
  Constraints c;
  c.allowed.assign(ts.task.num_operators(), 0);
  for (int op : ctx.agent_ops()) c.allowed[op] = !disabled[op];
  c.lo = 0;
  c.hi = n;
  for (int op : query.excluded_ops) c.allowed[op] = 0;
  if (query.min_rejoin > 0) {
    c.lo = std::min(n, query.min_rejoin);
    c.named.push_back(fmt::format("the plan's first {} steps are done: rejoin at step {} or later",
                                  query.min_rejoin, c.lo));
  }
  for (int step : {query.failed_step.value_or(1), query.at_step.value_or(0)})
    if (step < 0 || step > n)
      throw UsageError(fmt::format("step {} is not a step of the plan (0 .. {})", step, n));
  if (query.failed_step) {
    const int failed = *query.failed_step;
    if (failed < 1)
      throw UsageError(
          fmt::format("--failed-step {} is not a step of the plan (1 .. {})", failed, n));
    c.allowed[ts.plan.operators[failed - 1]] = 0;
    c.lo = std::max(c.lo, failed);
    c.named.push_back(fmt::format(
        "--failed-step {} (no {} in the recovery, rejoin at step {} "
        "or later)",
        failed, planner::pddl_action(ts.task.operators[ts.plan.operators[failed - 1]].name),
        failed));
  }
  if (query.rejoin == Rejoin::Next) {
    if (!query.failed_step && !query.at_step)
      throw UsageError(
          "--rejoin next needs the step the failure happened at: --failed-step N "
          "or --step N (the plan had executed N steps)");
    const int next = std::min(n, query.failed_step ? *query.failed_step : *query.at_step + 1);
    c.lo = c.hi = next;
    c.named.push_back(fmt::format("--rejoin next (back exactly at the kernel of step {})", next));
  }
  // The rest of the plan must not need an operator the observation rules out.
  for (int k = n; k >= 1; --k) {
    if (disabled[ts.plan.operators[k - 1]]) {
      if (k > c.lo) {
        c.lo = k;
        c.named.push_back(fmt::format(
            "step {} of the plan, {}, relies on a static atom observed false: the recovery "
            "must rejoin after it",
            k, planner::pddl_action(ts.task.operators[ts.plan.operators[k - 1]].name)));
      }
      break;
    }
  }
  const bool all_agent_ops_allowed = std::all_of(ctx.agent_ops().begin(), ctx.agent_ops().end(),
                                                 [&](int op) { return c.allowed[op]; });
  c.unconstrained = all_agent_ops_allowed && c.lo == 0 && c.hi == n;
  return c;
}

// The stored recovery from T' state `id` (its actions and cost), when it respects `c`.
bool stored_recovery(const TransitionSystem& ts, int id, const Constraints& c,
                     std::vector<int>* ops, long long* cost) {
  if (ts.cost_to_go[id] == kNoPath || !c.may_rejoin(ts.rejoin_step[id])) return false;
  for (int s = id; ts.next_op[s] >= 0; s = ts.next_state[s])
    if (!c.allowed[ts.next_op[s]]) return false;
  for (int s = id; ts.next_op[s] >= 0; s = ts.next_state[s]) {
    if (ops) ops->push_back(ts.next_op[s]);
    if (cost) *cost += ts.task.operators[ts.next_op[s]].cost;
  }
  return true;
}

struct Found {
  bool found = false;
  std::vector<int> ops;
  long long cost = 0;  // of the recovery
  int resume_step = -1;
  long long expanded = 0;
  bool budget_hit = false;
  bool time_hit = false;
};

// The T' states tried, nearest first, when the observed state is not in T'.
constexpr std::size_t kAdaptCandidates = 32;

// A state T' does not hold may differ from one it does only where the stored recovery does
// not look: in a team acting at once, the other agents are further on than in the plan's
// order, so s_i changed by an event is rarely met exactly. The stored recovery of a T'
// state near the observed one (fewest variables apart), run from the observed state, is an
// answer when every action applies and the end state has an allowed kernel; no search.
// Returns the T' state whose recovery it is, or -1.
int adapted_recovery(const TransitionSystem& ts, const std::vector<int>& state,
                     const Constraints& c, Found& out) {
  std::vector<std::pair<int, int>> nearest;  // (variables apart, id)
  std::vector<int> values;
  for (int id = 0; id < ts.num_states(); ++id) {
    if (static_cast<StateKind>(ts.kind[id]) == StateKind::Plan || ts.next_op[id] < 0 ||
        ts.cost_to_go[id] == kNoPath)
      continue;
    ts.state(id, values);
    int apart = 0;
    for (std::size_t v = 0; v < values.size(); ++v) apart += values[v] != state[v];
    nearest.emplace_back(apart, id);
  }
  const std::size_t keep = std::min(kAdaptCandidates, nearest.size());
  std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(keep),
                    nearest.end());
  for (std::size_t k = 0; k < keep; ++k) {
    const int id = nearest[k].second;
    std::vector<int> ops;
    long long cost = 0;
    if (!stored_recovery(ts, id, c, &ops, &cost)) continue;
    std::vector<int> now = state;
    bool applies = true;
    for (int op : ops) {
      if (!planner::is_applicable(ts.task, now, op)) {
        applies = false;
        break;
      }
      now = planner::successor(ts.task, now, op);
    }
    if (!applies) continue;
    const int rejoin = best_rejoin(ts, now, c);
    if (rejoin < 0) continue;
    out.found = true;
    out.ops = std::move(ops);
    out.cost = cost;
    out.resume_step = rejoin;
    return id;
  }
  return -1;
}

// The search's space: T''s stored transitions, or (online) the allowed operators; a
// completion is queued at each state popped that rejoins the plan (tag 2 * step) or has a
// stored recovery that respects the constraints (tag 2 * step + 1).
struct ToPlanSpace {
  const RepairContext& ctx;
  const Constraints& c;
  KernelDistance* distance;  // null: over T''s transitions, h = 0
  const planner::BoundedSearch<ToPlanSpace>* search = nullptr;  // its nodes' tags: T' ids
  std::vector<int> values, applicable;

  const TransitionSystem& ts() const { return ctx.ts(); }
  long long estimate(const std::vector<int>& state) {
    return distance ? distance->estimate(state, c.lo, c.hi) : 0;
  }
  bool is_goal(const std::vector<int>&, int) const { return false; }

  template <typename Push>
  void completions(const std::vector<int>& state, int node, Push&& push) {
    const auto& n = search->nodes()[node];
    if (const int here = best_rejoin(ts(), state, c); here >= 0)
      push(n.g + ts().suffix_cost[here], n.g, 2 * here);
    if (n.tag >= 0 && ts().next_op[n.tag] >= 0) {
      long long cost = 0;
      if (stored_recovery(ts(), n.tag, c, nullptr, &cost))
        push(n.g + cost + ts().suffix_cost[ts().rejoin_step[n.tag]], n.g + cost,
             2 * ts().rejoin_step[n.tag] + 1);
    }
  }
  template <typename Emit>
  void expand(const std::vector<int>& state, int node, Emit&& emit) {
    const sas::Task& task = ts().task;
    if (distance) {
      applicable.clear();
      ctx.successors().applicable_operators(state, applicable);
      for (int op : applicable) {
        if (!c.allowed[op]) continue;
        std::vector<int> next = planner::successor(task, state, op);
        if (next == state) continue;
        emit(next, op, task.operators[op].cost, -1);
      }
      return;
    }
    const int id = search->nodes()[node].tag;
    if (id < 0) return;
    for (long long k = ts().out_begin[id]; k < ts().out_begin[id + 1]; ++k) {
      const int op = ts().edge_op[k];
      if (!c.allowed[op]) continue;
      ts().state(ts().edge_to[k], values);
      emit(values, op, task.operators[op].cost, ts().edge_to[k]);
    }
  }
  // A state met online may be one of T''s: its stored recovery then serves.
  int tag_of_new(const planner::PackedWord* packed_state, int tag) const {
    return tag >= 0 ? tag : ts().find_packed(packed_state);
  }
};

// A search on the total cost to the goal (recovery + the plan from the step rejoined).
// Over T''s stored transitions (`distance` null) it is Dijkstra: a completion (rejoining
// here, or through a stored recovery that respects the constraints) is queued with its
// total and popped in order, so the first popped is the cheapest; on equal totals the
// shorter recovery wins, so continuing the plan wins ties. Online (`distance` given) it
// generates successors with the allowed operators and orders them by g + the kernel
// distance, pruning dead ends: far fewer states, at the price of optimality. At the
// budget or a limit it stops expanding but still takes a completion already queued.
Found search_to_plan(const RepairContext& ctx, const std::vector<int>& start, const Constraints& c,
                     KernelDistance* distance, long long budget, ResourceLimits* limits) {
  const TransitionSystem& ts = ctx.ts();
  ToPlanSpace space{ctx, c, distance, nullptr, {}, {}};
  planner::BoundedSearchOptions options;
  options.max_expansions = budget;
  options.limits = limits;
  options.tie = planner::BoundedSearchOptions::Tie::LowG;
  options.drain_at_stop = true;
  planner::BoundedSearch<ToPlanSpace> search(*ts.packer, space, options);
  space.search = &search;
  const planner::SearchEnd end = search.run(start, -1);
  Found result;
  result.expanded = search.expanded();
  result.budget_hit = search.stopped() == planner::SearchEnd::Budget;
  result.time_hit = search.stopped() == planner::SearchEnd::Limit;
  if (end != planner::SearchEnd::Found) return result;
  const int node = search.found_node();
  result.found = true;
  result.resume_step = search.found_tag() / 2;
  result.ops = search.path_to(node);
  result.cost = search.nodes()[node].g;
  if (search.found_tag() % 2 == 1)
    stored_recovery(ts, search.nodes()[node].tag, c, &result.ops, &result.cost);
  return result;
}

void take(RepairAnswer& answer, RepairStatus status, Found&& found) {
  answer.status = found.ops.empty() ? RepairStatus::OnPlan : status;
  answer.recovery = std::move(found.ops);
  answer.recovery_cost = found.cost;
  answer.resume_step = found.resume_step;
}

std::string action_list(const sas::Task& task, const std::vector<int>& ops) {
  std::string out;
  for (int op : ops)
    out += (out.empty() ? "" : " ") + planner::pddl_action(task.operators[op].name);
  return out;
}

}  // namespace

RepairAnswer repair(const RepairContext& ctx, const RepairQuery& query) {
  const TransitionSystem& ts = ctx.ts();
  const Observation& observation = query.observation;
  RepairAnswer answer;
  ResourceLimits limits(query.time_limit_s, std::nullopt);

  if (observation.outside()) {
    answer.reason = "the observed state is outside the task: " + observation.inexpressible[0];
    if (observation.inexpressible.size() > 1)
      answer.reason += fmt::format(" (and {} more)", observation.inexpressible.size() - 1);
    answer.status = RepairStatus::NeedsReplan;
    return answer;
  }

  const std::vector<int>& state = observation.state;
  if (static_cast<int>(state.size()) != ts.task.num_variables())
    throw InternalError("repair: the state does not have one value per variable");
  const std::vector<char> disabled = disabled_operators(ts.task, observation);
  for (int op = 0; op < ts.task.num_operators(); ++op)
    if (disabled[op])
      answer.disabled_actions.push_back(planner::pddl_action(ts.task.operators[op].name));
  const Constraints c = make_constraints(ctx, query, disabled);
  answer.state_id = ts.find(state);
  answer.event = explain_state(ts, answer.state_id, query.at_step);
  answer.on_plan_step = best_rejoin(ts, state, c);
  if (answer.on_plan_step >= 0) answer.continue_cost = ts.suffix_cost[answer.on_plan_step];

  // In T': the stored answer, or a Dijkstra over T''s transitions under the constraints.
  if (answer.state_id >= 0) {
    const int id = answer.state_id;
    // The stored answer holds when every action on it is allowed (it may pass through
    // other agents' plan steps, which are not this agent's to run); else the search below.
    Found stored;
    if (c.unconstrained && ts.cost_to_go[id] != kNoPath &&
        stored_recovery(ts, id, c, &stored.ops, &stored.cost)) {
      stored.found = true;
      stored.resume_step = ts.rejoin_step[id];
      take(answer, RepairStatus::Repaired, std::move(stored));
      return answer;
    }
    Found found = search_to_plan(ctx, state, c, nullptr, kUnlimitedExpansions, nullptr);
    answer.expanded += found.expanded;
    if (found.found) {
      take(answer, RepairStatus::Repaired, std::move(found));
      return answer;
    }
  }
  // On the plan but not in T': T' holds no path from here, so continuing is its answer.
  if (answer.state_id < 0 && answer.on_plan_step >= 0) {
    answer.status = RepairStatus::OnPlan;
    answer.resume_step = answer.on_plan_step;
    return answer;
  }
  // Outside T': a stored recovery of a state nearby may serve as it is.
  if (answer.state_id < 0) {
    Found adapted;
    const int from = adapted_recovery(ts, state, c, adapted);
    if (from >= 0) {
      answer.adapted_from = from;
      take(answer, RepairStatus::Repaired, std::move(adapted));
      return answer;
    }
  }
  // Outside T' (or nothing there under the constraints): the nearest kernel, online.
  std::unique_ptr<KernelDistance> own_distance;
  KernelDistance* distance = &ctx.distance();
  if (!answer.disabled_actions.empty()) {
    own_distance = std::make_unique<KernelDistance>(ts.task, c.allowed, ts.kernels, ts.suffix_cost);
    distance = own_distance.get();
  }
  // a_N had no effect in s_{N-1} itself: T''s own search of that seed (the paper's first
  // situation) has already proved that no path avoids a_N; searching again would only
  // prove it twice.
  const int failed = query.failed_step.value_or(0);
  const bool proven_none = failed >= 1 && failed <= static_cast<int>(ts.figures.steps.size()) &&
                           answer.state_id >= 0 &&
                           answer.state_id == ts.plan_state_ids[failed - 1] &&
                           ts.figures.steps[failed - 1].no_effect.unconnected == 1 &&
                           query.rejoin == Rejoin::Any && answer.disabled_actions.empty();
  Found online;
  if (!proven_none) online = search_to_plan(ctx, state, c, distance, query.online_budget, &limits);
  answer.expanded += online.expanded;
  answer.budget_hit = online.budget_hit || online.time_hit;
  if (online.found) {
    take(answer, RepairStatus::RepairedOnline, std::move(online));
    return answer;
  }
  answer.reason =
      proven_none ? fmt::format(
                        "no recovery: T''s search of the first situation at step {} proved "
                        "that no path avoids a_{}",
                        failed - 1, failed)
      : online.time_hit ? "no recovery in T', and the time limit stopped the online search"
      : online.budget_hit
          ? fmt::format("no recovery in T' and none within the online budget of {} expansions",
                        query.online_budget)
          : "no recovery: no allowed plan state can be reached from this state with the "
            "agent's own actions";
  if (!c.named.empty()) {
    std::string named;
    for (const std::string& n : c.named) named += (named.empty() ? "" : "; ") + n;
    answer.reason += " under the constraints: " + named;
    if (answer.state_id >= 0 && ts.cost_to_go[answer.state_id] != kNoPath) {
      std::vector<int> ops;
      for (int s = answer.state_id; ts.next_op[s] >= 0; s = ts.next_state[s])
        ops.push_back(ts.next_op[s]);
      answer.reason += fmt::format(
          ". Without them T' holds a recovery of total cost {} rejoining at step {}: {}",
          ts.cost_to_go[answer.state_id], ts.rejoin_step[answer.state_id],
          ops.empty() ? "continue the plan" : action_list(ts.task, ops));
    }
  }
  if (!answer.disabled_actions.empty())
    answer.reason += fmt::format("; {} actions are ruled out by static atoms observed false ({})",
                                 answer.disabled_actions.size(), observation.false_static[0]);

  // Under --agent: would other agents' actions fix it? Then say what they would change:
  // from a joint recovery when the team's actions reach the plan at all (relaxed, which
  // proves it cheaply when they do not) and a search within the budget finds one; else
  // what the agent's remaining steps were to give (the goals, the other agents' needs)
  // that some other agent's actions reach.
  bool nobody = false;
  if (!ts.options.agent.empty() && query.find_help) {
    Constraints everyone = c;
    // Within a team, "everyone" is the team's agents: an action of no agent (a storm's)
    // is nobody to ask.
    for (int op = 0; op < ts.task.num_operators(); ++op)
      everyone.allowed[op] =
          !disabled[op] &&
          !(query.failed_step && op == ts.plan.operators[*query.failed_step - 1]) &&
          (ts.options.team.empty() || ctx.team().owner[op] >= 0);
    KernelDistance joint_distance(ts.task, everyone.allowed, ts.kernels, ts.suffix_cost);
    if (joint_distance.estimate(state, everyone.lo, everyone.hi) != KernelDistance::kDeadEnd) {
      // A tenth of the agent's own online budget: asking is worth it only when it is cheap.
      Found joint = search_to_plan(ctx, state, everyone, &joint_distance,
                                   std::max<long long>(1, query.online_budget / 10), &limits);
      answer.expanded += joint.expanded;
      if (joint.found)
        answer.help = help_needed(ts, ctx.agent_ops(), state, joint.ops, joint.resume_step);
    }
    if (answer.help.empty()) {
      std::vector<char> others(ts.task.num_operators(), 0);
      std::vector<char> own(ts.task.num_operators(), 0);
      for (int op : ctx.agent_ops()) own[op] = 1;
      for (int op = 0; op < ts.task.num_operators(); ++op)
        others[op] = everyone.allowed[op] && !own[op];
      answer.help = obligations_for_help(ts, own, others, state, c.lo);
      nobody = answer.help.empty();
      if (nobody)
        answer.reason +=
            "; nobody can help: no other agent's actions reach what its remaining "
            "steps were to give (relaxed)";
    }
  }
  answer.status = nobody ? RepairStatus::NoHelper : RepairStatus::NeedsHelp;
  return answer;
}

std::vector<char> allowed_operators(const RepairContext& ctx, const RepairQuery& query) {
  return make_constraints(ctx, query, disabled_operators(ctx.ts().task, query.observation)).allowed;
}

bool back_on_plan(const RepairAnswer& answer) {
  return (answer.status == RepairStatus::OnPlan || answer.status == RepairStatus::Repaired ||
          answer.status == RepairStatus::RepairedOnline) &&
         rejoin_step(answer) >= 0;
}

int rejoin_step(const RepairAnswer& answer) {
  return answer.resume_step >= 0 ? answer.resume_step : answer.on_plan_step;
}

}  // namespace mars::reactive
