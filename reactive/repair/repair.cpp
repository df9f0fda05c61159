#include "reactive/repair/repair.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <optional>

#include "core/error.h"
#include "core/limits.h"
#include "planner/bounded_search.h"
#include "planner/plan.h"
#include "reactive/agents/agents.h"
#include "reactive/agents/team.h"
#include "reactive/repair/help.h"
#include "reactive/tprime/kernel_distance.h"
#include "reactive/tprime/recovery_index.h"
#include "reactive/tprime/seed_proof.h"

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

namespace {

// The agent's operators, one flag each: as a binary T' stores them, or found from the names.
std::vector<char> agent_mask_of(const TransitionSystem& ts) {
  if (!ts.agent_mask.empty()) {
    const std::span<const std::uint8_t> mask = ts.agent_mask.span();
    return {mask.begin(), mask.end()};
  }
  std::vector<char> mask(static_cast<std::size_t>(ts.view().num_operators()), 0);
  for (int op : agent_operators(ts.task(), ts.options.agent, ts.options.team)) mask[op] = 1;
  return mask;
}

}  // namespace

RepairContext::RepairContext(const TransitionSystem& ts)
    : ts_(ts),
      agent_mask_(agent_mask_of(ts)),
      atoms_(ts.atom_index ? ts.atom_index : build_atom_index(ts.task())),
      observations_(ts.view(), ts.pddl, atoms_) {}

const std::vector<int>& RepairContext::agent_ops() const {
  std::call_once(agent_ops_made_, [&] {
    for (int op = 0; op < static_cast<int>(agent_mask_.size()); ++op)
      if (agent_mask_[op]) agent_ops_.push_back(op);
  });
  return agent_ops_;
}

KernelDistance& RepairContext::distance() const {
  std::call_once(distance_made_, [&] {
    distance_ =
        std::make_unique<KernelDistance>(ts_.view(), agent_mask_, ts_.kernels, ts_.suffix_cost);
  });
  return *distance_;
}

const MatchTree& RepairContext::successors() const {
  std::call_once(successors_made_, [&] {
    successors_ = ts_.successor_tree;
    if (!successors_)
      successors_ = std::make_shared<MatchTree>(planner::SuccessorGenerator(ts_.task()).arrays());
  });
  return *successors_;
}

const MatchTree& RepairContext::recoveries() const {
  std::call_once(recoveries_made_, [&] {
    recoveries_ = ts_.recovery_tree ? ts_.recovery_tree : build_recovery_index(ts_);
  });
  return *recoveries_;
}

const Column<long long>& RepairContext::seed_index() const {
  std::call_once(seed_index_made_, [&] {
    if (!ts_.seed_index.empty())
      seed_index_.view(ts_.seed_index.span_unchecked(), ts_.seed_index.check());
    else
      seed_index_.assign(seed_keys(ts_));
  });
  return seed_index_;
}

const Team& RepairContext::team() const {
  std::call_once(team_made_, [&] {
    team_ = std::make_unique<Team>(ts_.team_arrays
                                       ? team_from_arrays(*ts_.team_arrays, ts_.options.team)
                                       : make_team(ts_.task(), ts_.options.team));
  });
  return *team_;
}

namespace {

// The search over T''s own transitions is bounded by T' itself.
constexpr long long kUnlimitedExpansions = std::numeric_limits<long long>::max();

// What a recovery may use and where it may rejoin the plan.
struct Constraints {
  std::vector<char> allowed;  // per operator
  Rejoins rejoins;            // the kernels of the steps still to run, by position
  int lo = 0;                 // rejoin at position j for lo <= j <= hi
  int hi = 0;
  bool unconstrained = true;       // the T' lookup (cost_to_go) answers as it is
  std::vector<std::string> named;  // the constraints in force, for reasons

  bool may_rejoin(int j) const { return j >= lo && j <= hi; }
};

// Exact matching (the paper's mode) compares with the plan's states s_j, which exist only
// for the plan's own order; ahead of it, the kernels of the remaining steps decide.
bool rejoins_at(const TransitionSystem& ts, std::span<const int> state, const Constraints& c,
                int j) {
  if (ts.options.match == Match::Exact && c.rejoins.total_order()) {
    const int id = ts.find(state);
    return id >= 0 && ts.plan_state_ids[j] == id;
  }
  return satisfies(state, c.rejoins.kernel(j));
}

// The highest position the state may rejoin at, or -1 (the cheapest: costs are >= 0).
int best_rejoin(const TransitionSystem& ts, std::span<const int> state, const Constraints& c) {
  for (int j = c.hi; j >= c.lo; --j)
    if (rejoins_at(ts, state, c, j)) return j;
  return -1;
}

// The plan step the plan goes on with after rejoining at position j (n past the end).
int step_after(const Constraints& c, int j) {
  return j < c.rejoins.size() ? c.rejoins.step_at(j) : c.rejoins.size();
}

Constraints make_constraints(const RepairContext& ctx, const RepairQuery& query,
                             const std::vector<char>& disabled) {
  const TransitionSystem& ts = ctx.ts();
  const int n = ts.plan_length();
  Constraints c;
  c.allowed = ctx.agent_mask();
  int shut = 0;  // the agent's operators ruled out
  const auto shut_off = [&](int op) {
    shut += c.allowed[op];
    c.allowed[op] = 0;
  };
  if (std::find(disabled.begin(), disabled.end(), 1) != disabled.end())
    for (int op = 0; op < static_cast<int>(disabled.size()); ++op)
      if (disabled[op]) shut_off(op);
  c.lo = 0;
  c.hi = n;
  for (int op : query.excluded_ops) shut_off(op);
  if (!query.done.empty()) {
    if (static_cast<int>(query.done.size()) != n)
      throw UsageError(
          fmt::format("the done steps name {} steps; the plan has {}", query.done.size(), n));
    if (query.at_step)
      throw UsageError("--step and the set of done steps say the same thing: give one");
    // The step that had no effect runs first of the others: the recovery does its work.
    const int front = query.failed_step ? *query.failed_step - 1 : -1;
    if (front >= n || (front >= 0 && query.done[front]))
      throw UsageError(fmt::format("--failed-step {}: that step is done", front + 1));
    c.rejoins = Rejoins::of_done(ts, query.done, front);
    c.lo = c.rejoins.first();
    if (!c.rejoins.total_order())
      c.named.push_back(fmt::format(
          "{} steps are done, not the plan's first ones: rejoin at a kernel of the steps still "
          "to run",
          c.lo));
    else if (c.lo > 0)
      c.named.push_back(fmt::format(
          "the plan's first {} steps are done: rejoin at step {} or later", c.lo, c.lo));
  } else {
    c.rejoins = Rejoins::prefix(ts, 0);
    if (query.min_rejoin > 0) {
      c.lo = std::min(n, query.min_rejoin);
      c.rejoins = Rejoins::prefix(ts, c.lo);
      c.named.push_back(
          fmt::format("the plan's first {} steps are done: rejoin at step {} or later",
                      query.min_rejoin, c.lo));
    }
  }
  for (int step : {query.failed_step.value_or(1), query.at_step.value_or(0)})
    if (step < 0 || step > n)
      throw UsageError(fmt::format("step {} is not a step of the plan (0 .. {})", step, n));
  if (query.failed_step) {
    const int failed = *query.failed_step;
    if (failed < 1)
      throw UsageError(
          fmt::format("--failed-step {} is not a step of the plan (1 .. {})", failed, n));
    const int position = c.rejoins.total_order() ? failed - 1 : c.rejoins.position_of(failed - 1);
    if (position < 0) throw UsageError(fmt::format("--failed-step {}: that step is done", failed));
    shut_off(ts.plan.operators[failed - 1]);
    c.lo = std::max(c.lo, position + 1);
    c.named.push_back(
        fmt::format("--failed-step {} (no {} in the recovery, rejoin at step {} "
                    "or later)",
                    failed, pddl_action(ts.view(), ts.plan.operators[failed - 1]), failed));
  }
  if (query.rejoin == Rejoin::Next) {
    if (!query.failed_step && !query.at_step)
      throw UsageError(
          "--rejoin next needs the step the failure happened at: --failed-step N "
          "or --step N (the plan had executed N steps)");
    const int next = std::min(n, query.failed_step ? c.lo : *query.at_step + 1);
    c.lo = c.hi = next;
    c.named.push_back(fmt::format("--rejoin next (back exactly at the kernel of step {})", next));
  }
  // The rest of the plan must not need an operator the observation rules out.
  for (int k = n; k >= std::max(1, c.rejoins.first() + 1); --k) {
    const int step = c.rejoins.step_at(k - 1);
    if (disabled[ts.plan.operators[step]]) {
      if (k > c.lo) {
        c.lo = k;
        c.named.push_back(fmt::format(
            "step {} of the plan, {}, relies on a static atom observed false: the recovery "
            "must rejoin after it",
            step + 1, pddl_action(ts.view(), ts.plan.operators[step])));
      }
      break;
    }
  }
  c.unconstrained = shut == 0 && c.lo == 0 && c.hi == n && c.rejoins.total_order();
  return c;
}

// The actions of the stored recovery from T' state `id` and their cost.
void stored_path(const TransitionSystem& ts, int id, std::vector<int>* ops, long long* cost) {
  for (int s = id; ts.next_op[s] >= 0; s = ts.next_state[s]) {
    if (ops) ops->push_back(ts.next_op[s]);
    if (cost) *cost += ts.view().cost(ts.next_op[s]);
  }
}

// The stored recovery from T' state `id` (its actions and cost), when it respects `c`: the
// position it rejoins at, or -1. T' stores where it rejoins the plan's own order; ahead of
// that order, the state it ends in is checked against the kernels of the remaining steps.
int stored_recovery(const TransitionSystem& ts, int id, const Constraints& c, std::vector<int>* ops,
                    long long* cost) {
  if (ts.cost_to_go[id] == kNoPath) return -1;
  if (c.rejoins.total_order() && !c.may_rejoin(ts.rejoin_step[id])) return -1;
  int last = id;
  for (int s = id; ts.next_op[s] >= 0; s = ts.next_state[s]) {
    if (!c.allowed[ts.next_op[s]]) return -1;
    last = ts.next_state[s];
  }
  const int rejoin =
      c.rejoins.total_order() ? ts.rejoin_step[id] : best_rejoin(ts, ts.state(last), c);
  if (rejoin < 0) return -1;
  stored_path(ts, id, ops, cost);
  return rejoin;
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

// The T' states tried when the observed state is not in T'.
constexpr std::size_t kAdaptCandidates = 32;

// A state T' does not hold may differ from one it does only where the stored recovery does
// not look: in a team acting at once, the other agents are further on than in the plan's
// order, so s_i changed by an event is rarely met exactly. The stored recovery of a T'
// state t whose recovery's kernel R(t) the observed state has (reactive/tprime/
// recovery_index.h: found in a few probes, cheapest first), run from the observed state, is
// an answer when it respects the constraints, every action applies and the end state has
// an allowed kernel; no search. Returns the T' state whose recovery it is, or -1.
int adapted_recovery(const RepairContext& ctx, const std::vector<int>& state, const Constraints& c,
                     Found& out) {
  const TransitionSystem& ts = ctx.ts();
  // T' state `id`'s stored recovery as the answer from `state`, when it serves.
  const auto serves = [&](int id) {
    std::vector<int> ops;
    long long cost = 0;
    if (c.rejoins.total_order()) {
      if (stored_recovery(ts, id, c, &ops, &cost) < 0) return false;
    } else {
      // Ahead of the plan's order, where the stored path ends from its own state says
      // little: it is run from the observed state and checked there, below.
      stored_path(ts, id, &ops, &cost);
      if (std::any_of(ops.begin(), ops.end(), [&](int op) { return !c.allowed[op]; })) return false;
    }
    std::vector<int> now = state;
    for (int op : ops) {
      if (!is_applicable(ts.view(), now, op)) return false;
      now = successor(ts.view(), now, op);
    }
    const int rejoin = best_rejoin(ts, now, c);
    if (rejoin < 0) return false;
    out.found = true;
    out.ops = std::move(ops);
    out.cost = cost;
    out.resume_step = rejoin;
    return true;
  };
  const std::vector<int> indexed = recovery_candidates(ts, ctx.recoveries(), state);
  for (std::size_t k = 0; k < std::min(kAdaptCandidates, indexed.size()); ++k)
    if (serves(indexed[k])) return indexed[k];
  if (c.rejoins.total_order()) return -1;
  // Ahead of the plan's order the index's R(t), regressed from the plan's own kernels, ask
  // for facts the other agents' steps have changed: the stored recoveries nearest the state
  // (fewest variables apart) are tried instead, a scan of T''s states with a recovery.
  std::vector<std::pair<int, int>> nearest;  // (variables apart, id)
  std::vector<int> values;
  for (int id = 0; id < ts.num_states(); ++id) {
    if (ts.kind_of(id) == StateKind::Plan || ts.next_op[id] < 0 || ts.cost_to_go[id] == kNoPath)
      continue;
    ts.state(id, values);
    int apart = 0;
    for (std::size_t v = 0; v < values.size(); ++v) apart += values[v] != state[v];
    nearest.emplace_back(apart, id);
  }
  const std::size_t keep = std::min(kAdaptCandidates, nearest.size());
  std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(keep),
                    nearest.end());
  for (std::size_t k = 0; k < keep; ++k)
    if (serves(nearest[k].second)) return nearest[k].second;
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
  std::vector<int> values, applicable, next;

  const TransitionSystem& ts() const { return ctx.ts(); }
  long long estimate(const std::vector<int>& state) {
    return distance ? distance->estimate(state, c.lo, c.hi) : 0;
  }
  bool is_goal(const std::vector<int>&, int) const { return false; }

  template <typename Push>
  void completions(const std::vector<int>& state, int node, Push&& push) {
    const auto& n = search->nodes()[node];
    if (const int here = best_rejoin(ts(), state, c); here >= 0)
      push(n.g + c.rejoins.suffix_cost(here), n.g, 2 * here);
    if (n.tag >= 0 && ts().next_op[n.tag] >= 0) {
      long long cost = 0;
      if (const int there = stored_recovery(ts(), n.tag, c, nullptr, &cost); there >= 0)
        push(n.g + cost + c.rejoins.suffix_cost(there), n.g + cost, 2 * there + 1);
    }
  }
  template <typename Emit>
  void expand(const std::vector<int>& state, int node, Emit&& emit) {
    const TaskView& task = ts().view();
    if (distance) {
      applicable.clear();
      ctx.successors().applicable_operators(state, applicable);
      for (int op : applicable) {
        if (!c.allowed[op]) continue;
        apply(task, state, op, next);
        if (next == state) continue;
        emit(next, op, task.cost(op), -1);
      }
      return;
    }
    const int id = search->nodes()[node].tag;
    if (id < 0) return;
    for (long long k = ts().out_begin[id]; k < ts().out_begin[id + 1]; ++k) {
      const int op = ts().edge_op[k];
      if (!c.allowed[op]) continue;
      ts().state(ts().edge_to[k], values);
      emit(values, op, task.cost(op), ts().edge_to[k]);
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
  ToPlanSpace space{ctx, c, distance, nullptr, {}, {}, {}};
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

// The answer rejoins at `position`: the steps from there on run, those before it that are
// not done were made needless.
void set_rejoin(RepairAnswer& answer, const Constraints& c, int position) {
  answer.resume_step = step_after(c, position);
  answer.rest_steps = c.rejoins.steps_from(position);
  answer.rest_cost = c.rejoins.suffix_cost(position);
  answer.skipped_steps.clear();
  for (int p = c.rejoins.first(); p < position; ++p)
    answer.skipped_steps.push_back(c.rejoins.step_at(p));
}

void take(RepairAnswer& answer, const Constraints& c, RepairStatus status, Found&& found) {
  answer.status = found.ops.empty() ? RepairStatus::OnPlan : status;
  answer.recovery = std::move(found.ops);
  answer.recovery_cost = found.cost;
  set_rejoin(answer, c, found.resume_step);
}

std::string action_list(const TaskView& task, const std::vector<int>& ops) {
  std::string out;
  for (int op : ops) out += (out.empty() ? "" : " ") + pddl_action(task, op);
  return out;
}

// Where the agent stands on the plan (a position of c.rejoins), for the broken link of a
// help request: the step the query says the plan had reached (--step, the done steps, the
// steps done before), or the step of its T' state, else the kernel the state is nearest to
// (fewest facts broken; the later on a tie). Not the lowest rejoin allowed, which a step
// ruled out or without effect raises past where the agent is.
int standing_position(const TransitionSystem& ts, const Constraints& c, const RepairQuery& query,
                      const std::vector<int>& state, int state_id) {
  const int first = c.rejoins.first();
  const int last = c.rejoins.size();
  if (query.at_step) return std::clamp(*query.at_step, first, last);
  if (!query.done.empty()) return first;
  if (query.min_rejoin > 0) return std::clamp(query.min_rejoin, first, last);
  // A state of T' belongs to the step its seed was made at.
  if (state_id >= 0 && c.rejoins.total_order()) return std::clamp(ts.step[state_id], first, last);
  int best = first;
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (int j = first; j <= last; ++j) {
    std::size_t broken = 0;
    for (const sas::Fact& f : c.rejoins.kernel(j)) broken += state[f.var] != f.value;
    if (broken <= fewest) {
      fewest = broken;
      best = j;
    }
  }
  return best;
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
  const TaskView& task = ts.view();
  if (static_cast<int>(state.size()) != task.num_variables())
    throw InternalError("repair: the state does not have one value per variable");
  const std::vector<char> disabled = disabled_operators(task, observation);
  if (!observation.broken_static_true.empty() || !observation.broken_static_false.empty())
    for (int op = 0; op < task.num_operators(); ++op)
      if (disabled[op]) answer.disabled_actions.push_back(pddl_action(task, op));
  Constraints c = make_constraints(ctx, query, disabled);
  answer.state_id = ts.find(state);
  answer.event = explain_state(ts, answer.state_id, query.at_step);
  if (answer.state_id < 0)
    answer.near = near_plan_state(ts, state, query.at_step, ctx.seed_index());
  int on_plan = best_rejoin(ts, state, c);
  // Off the plan's order and outside T', without being told which steps are done: the
  // steps the state shows done (others ahead) make the kernels it is measured against.
  if (on_plan < 0 && answer.state_id < 0 && query.done.empty() && query.infer_done &&
      !query.failed_step && query.rejoin == Rejoin::Any && ts.plan_length() > 0) {
    // From the step the caller gives; else from the start and from where the state stands
    // (the first that puts it back on the plan wins, else the one with fewer facts broken).
    std::vector<int> bases;
    if (query.at_step || query.min_rejoin > 0)
      bases.push_back(query.at_step.value_or(query.min_rejoin));
    else
      bases = {0, standing_position(ts, c, query, state, answer.state_id)};
    std::optional<Constraints> best;
    std::vector<char> best_done;
    std::size_t best_broken = std::numeric_limits<std::size_t>::max();
    for (int base : bases) {
      RepairQuery inferred = query;
      inferred.done = Rejoins::done_by_state(ts, base, state);
      inferred.at_step.reset();
      if (std::count(inferred.done.begin(), inferred.done.end(), 1) <= base) continue;
      Constraints candidate = make_constraints(ctx, inferred, disabled);
      std::size_t broken = 0;
      for (const sas::Fact& f : candidate.rejoins.kernel(candidate.lo))
        broken += state[f.var] != f.value;
      if (best_rejoin(ts, state, candidate) >= 0) broken = 0;
      if (broken < best_broken) {
        best_broken = broken;
        best = std::move(candidate);
        best_done = std::move(inferred.done);
      }
    }
    if (best) {
      c = std::move(*best);
      for (int i = 0; i < ts.plan_length(); ++i)
        if (best_done[i]) answer.done_inferred.push_back(i);
      on_plan = best_rejoin(ts, state, c);
    }
  }
  answer.on_plan_step = on_plan >= 0 ? step_after(c, on_plan) : -1;
  if (on_plan >= 0) answer.continue_cost = c.rejoins.suffix_cost(on_plan);

  // In T': the stored answer, or a Dijkstra over T''s transitions under the constraints.
  if (answer.state_id >= 0) {
    const int id = answer.state_id;
    // The stored answer holds when every action on it is allowed (it may pass through
    // other agents' plan steps, which are not this agent's to run); else the search below.
    Found stored;
    if (c.unconstrained && ts.cost_to_go[id] != kNoPath &&
        stored_recovery(ts, id, c, &stored.ops, &stored.cost) >= 0) {
      stored.found = true;
      stored.resume_step = ts.rejoin_step[id];
      take(answer, c, RepairStatus::Repaired, std::move(stored));
      return answer;
    }
    Found found = search_to_plan(ctx, state, c, nullptr, kUnlimitedExpansions, nullptr);
    answer.expanded += found.expanded;
    if (found.found) {
      take(answer, c, RepairStatus::Repaired, std::move(found));
      return answer;
    }
  }
  // On the plan but not in T': T' holds no path from here, so continuing is its answer.
  if (answer.state_id < 0 && on_plan >= 0) {
    answer.status = RepairStatus::OnPlan;
    set_rejoin(answer, c, on_plan);
    return answer;
  }
  // Outside T': a stored recovery of a state nearby may serve as it is.
  if (answer.state_id < 0) {
    Found adapted;
    const int from = adapted_recovery(ctx, state, c, adapted);
    if (from >= 0) {
      answer.adapted_from = from;
      take(answer, c, RepairStatus::Repaired, std::move(adapted));
      return answer;
    }
  }
  // Outside T' (or nothing there under the constraints): the nearest kernel, online.
  // a_N had no effect in s_{N-1} itself: T''s own search of that seed (the paper's first
  // situation) has already proved that no path avoids a_N; searching again would only
  // prove it twice. The same for a seed of the second situation whose search met every
  // state the agent's actions reach (reactive/tprime/seed_proof.h).
  const int failed = query.failed_step.value_or(0);
  const bool proven_none = failed >= 1 && failed <= static_cast<int>(ts.figures.steps.size()) &&
                           answer.state_id >= 0 &&
                           answer.state_id == ts.plan_state_ids[failed - 1] &&
                           ts.figures.steps[failed - 1].no_effect.unconnected == 1 &&
                           query.rejoin == Rejoin::Any && answer.disabled_actions.empty();
  // The seed's proof is about the kernels of the plan's order.
  const bool seed_proven = !proven_none && c.rejoins.total_order() &&
                           proves_no_recovery(ts, answer.state_id, c.lo, c.hi, ctx.agent_mask());
  Found online;
  if (!proven_none && !seed_proven) {
    std::unique_ptr<KernelDistance> own_distance;
    KernelDistance* distance = &ctx.distance();
    if (!answer.disabled_actions.empty() || !c.rejoins.total_order()) {
      own_distance = std::make_unique<KernelDistance>(task, c.allowed, c.rejoins.kernels(),
                                                      c.rejoins.suffix_costs());
      distance = own_distance.get();
    }
    online = search_to_plan(ctx, state, c, distance, query.online_budget, &limits);
  }
  answer.expanded += online.expanded;
  answer.budget_hit = online.budget_hit || online.time_hit;
  if (online.found) {
    take(answer, c, RepairStatus::RepairedOnline, std::move(online));
    return answer;
  }
  answer.reason =
      proven_none ? fmt::format(
                        "no recovery: T''s search of the first situation at step {} proved "
                        "that no path avoids a_{}",
                        failed - 1, failed)
      : seed_proven
          ? fmt::format(
                "no recovery: T''s search of this state (a seed of step {}) met every state "
                "the agent's actions reach from it, and none is back on the plan",
                ts.step[answer.state_id])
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
          ops.empty() ? "continue the plan" : action_list(task, ops));
    }
  }
  if (!answer.disabled_actions.empty())
    answer.reason += fmt::format("; {} actions are ruled out by static atoms observed false ({})",
                                 answer.disabled_actions.size(), observation.false_static[0]);

  // Under --agent: would other agents' actions fix it? Then say what they would change:
  // from a joint recovery when the team's actions reach the plan at all (relaxed, which
  // proves it cheaply when they do not) and a search within the budget finds one (the
  // fluents and the actions that make them true); else the broken link (the paper's <v, d>:
  // what the rest of the plan needs where the agent stands and no longer holds) that some
  // other agent's actions reach; else what the agent's remaining steps were to give (the
  // goals, the other agents' needs) that some other agent's actions reach.
  bool nobody = false;
  if (!ts.options.agent.empty() && query.find_help) {
    Constraints everyone = c;
    // Within a team, "everyone" is the team's agents: an action of no agent (a storm's)
    // is nobody to ask.
    for (int op = 0; op < task.num_operators(); ++op)
      everyone.allowed[op] =
          !disabled[op] &&
          !(query.failed_step && op == ts.plan.operators[*query.failed_step - 1]) &&
          (ts.options.team.empty() || ctx.team().owner[op] >= 0);
    std::vector<char> others(task.num_operators(), 0);
    std::vector<char> own(task.num_operators(), 0);
    for (int op : ctx.agent_ops()) own[op] = 1;
    for (int op = 0; op < task.num_operators(); ++op) others[op] = everyone.allowed[op] && !own[op];
    {
      KernelDistance joint_distance(task, everyone.allowed, c.rejoins.kernels(),
                                    c.rejoins.suffix_costs());
      if (joint_distance.estimate(state, everyone.lo, everyone.hi) != KernelDistance::kDeadEnd) {
        // A tenth of the agent's own online budget: asking is worth it only when it is cheap.
        Found joint = search_to_plan(ctx, state, everyone, &joint_distance,
                                     std::max<long long>(1, query.online_budget / 10), &limits);
        answer.expanded += joint.expanded;
        if (joint.found)
          answer.help = help_needed(ts, ctx.agent_ops(), state, joint.ops,
                                    c.rejoins.kernel(joint.resume_step));
      }
    }
    if (answer.help.empty()) {
      const int standing = standing_position(ts, c, query, state, answer.state_id);
      answer.help = broken_for_help(ts, c.rejoins.kernel(standing), own, others, state,
                                    c.rejoins.steps_from(standing));
    }
    if (answer.help.empty()) {
      answer.help = obligations_for_help(ts, own, others, state, c.rejoins.steps_from(c.lo));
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
  return make_constraints(ctx, query, disabled_operators(ctx.ts().view(), query.observation))
      .allowed;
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
