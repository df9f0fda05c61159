#include "reactive/repair.h"

#include <fmt/format.h>

#include <algorithm>
#include <queue>
#include <unordered_map>

#include "core/error.h"
#include "core/limits.h"
#include "planner/search.h"
#include "reactive/agents.h"

namespace mars::reactive {

const char* status_name(RepairStatus status) {
  switch (status) {
    case RepairStatus::OnPlan: return "on-plan";
    case RepairStatus::Repaired: return "repaired";
    case RepairStatus::RepairedOnline: return "repaired-online";
    case RepairStatus::Replanned: return "replanned";
    case RepairStatus::NeedsHelp: return "needs-help";
  }
  return "?";
}

RepairContext::RepairContext(const TransitionSystem& ts)
    : ts_(ts), agent_ops_(agent_operators(ts.task, ts.options.agent)) {
  const int count = ts.num_states();
  out_start_.assign(count + 1, 0);
  for (const Transition& t : ts.transitions) ++out_start_[t.from + 1];
  for (int s = 0; s < count; ++s) out_start_[s + 1] += out_start_[s];
  out_.resize(ts.transitions.size());
  std::vector<int> fill(out_start_.begin(), out_start_.end() - 1);
  for (int t = 0; t < static_cast<int>(ts.transitions.size()); ++t)
    out_[fill[ts.transitions[t].from]++] = t;
}

namespace {

// The steps a recovery may rejoin the plan at.
struct Window {
  int lo = 0;
  int hi = 0;
  int excluded_op = -1;  // not allowed as the first recovery action
};

// The highest step in the window the state is back on the plan at, or -1.
int step_in_window(const TransitionSystem& ts, std::span<const int> state, const Window& w) {
  const int id = ts.options.match == Match::Exact ? ts.states.find(state) : -1;
  for (int i = w.hi; i >= w.lo; --i) {
    if (ts.options.match == Match::Exact ? ts.plan_state_ids[i] == id && id >= 0
                                         : satisfies(state, ts.kernels[i]))
      return i;
  }
  return -1;
}

// The stored recovery from state `id` (in T'): actions and cost.
void walk_stored(const TransitionSystem& ts, int id, std::vector<int>& ops, long long& cost) {
  while (ts.next_op[id] >= 0) {
    ops.push_back(ts.next_op[id]);
    cost += ts.task.operators[ts.next_op[id]].cost;
    id = ts.next_state[id];
  }
}

// Dijkstra on the total cost to the goal (recovery + plan suffix from the step rejoined),
// either over T''s stored transitions only (`online` false) or generating successors with
// the agent's operators. A state of T' whose stored recovery rejoins inside the window
// finishes the search through that recovery.
struct SearchResult {
  bool found = false;
  std::vector<int> ops;
  long long cost = 0;
  int resume_step = -1;
  long long expanded = 0;
  bool budget_hit = false;
};

SearchResult best_first(const RepairContext& ctx, const std::vector<int>& start,
                        const Window& window, bool online, long long budget) {
  const TransitionSystem& ts = ctx.ts();
  StateStore local(ts.task.num_variables());
  struct Node {
    int parent;
    int op;
    long long g;
    int ts_id;  // id in T' or -1
  };
  std::vector<Node> nodes;
  // Entries: (key, node, finish): finish >= 0 marks a completion through the stored
  // recovery (1) or a kernel (2), keyed by the total cost.
  struct Entry {
    long long key;
    int node;
    int finish;
    int resume;
    bool operator>(const Entry& other) const { return key > other.key; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto add = [&](std::span<const int> state, int parent, int op, long long g) {
    auto [id, fresh] = local.insert(state);
    if (fresh) {
      nodes.push_back({parent, op, g, ts.states.find(local.get(id))});
    } else if (g < nodes[id].g) {
      nodes[id] = {parent, op, g, nodes[id].ts_id};
    } else {
      return;
    }
    open.push({g, id, 0, -1});
  };
  add(start, -1, -1, 0);
  SearchResult result;
  std::vector<bool> closed;
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    if (e.finish > 0) {
      result.found = true;
      result.resume_step = e.resume;
      std::vector<int> reversed;
      for (int n = e.node; nodes[n].parent >= 0; n = nodes[n].parent) reversed.push_back(nodes[n].op);
      result.ops.assign(reversed.rbegin(), reversed.rend());
      result.cost = nodes[e.node].g;
      if (e.finish == 1) walk_stored(ts, nodes[e.node].ts_id, result.ops, result.cost);
      return result;
    }
    if (e.key > nodes[e.node].g) continue;
    if (closed.size() <= static_cast<std::size_t>(e.node)) closed.resize(e.node + 1, false);
    if (closed[e.node]) continue;
    closed[e.node] = true;
    const Node node = nodes[e.node];
    const std::vector<int> state = local.copy(e.node);
    // Completions: on the plan here, or through T''s stored recovery.
    const bool at_start = node.parent < 0;
    const int here = step_in_window(ts, state, window);
    if (here >= 0 && !(at_start && window.excluded_op >= 0)) {
      open.push({node.g + ts.suffix_cost[here], e.node, 2, here});
    }
    if (node.ts_id >= 0 && !at_start && ts.cost_to_go[node.ts_id] != kNoPath &&
        ts.rejoin_step[node.ts_id] >= window.lo && ts.rejoin_step[node.ts_id] <= window.hi) {
      open.push({node.g + ts.cost_to_go[node.ts_id], e.node, 1, ts.rejoin_step[node.ts_id]});
    }
    if (result.expanded >= budget) {
      result.budget_hit = true;
      continue;  // completions already queued may still be popped
    }
    ++result.expanded;
    auto allowed = [&](int op) { return !(at_start && op == window.excluded_op); };
    if (online) {
      for (int op : ctx.agent_ops()) {
        if (!allowed(op) || !planner::is_applicable(ts.task, state, op)) continue;
        std::vector<int> next = planner::successor(ts.task, state, op);
        if (next == state) continue;
        add(next, e.node, op, node.g + ts.task.operators[op].cost);
      }
    } else if (node.ts_id >= 0) {
      for (int t : ctx.out_edges(node.ts_id)) {
        const Transition& tr = ts.transitions[t];
        if (!allowed(tr.op)) continue;
        add(ts.states.get(tr.to), e.node, tr.op, node.g + ts.task.operators[tr.op].cost);
      }
    }
  }
  return result;
}

}  // namespace

RepairAnswer repair(const RepairContext& ctx, const RepairQuery& query) {
  const TransitionSystem& ts = ctx.ts();
  const int n = ts.plan_length();
  if (static_cast<int>(query.state.size()) != ts.task.num_variables())
    throw InternalError("repair: the state does not have one value per variable");
  RepairAnswer answer;
  answer.state_id = ts.states.find(query.state);
  answer.on_plan_step = on_plan_step(ts, query.state);

  Window window{0, n, -1};
  if (query.failed_step) {
    const int failed = *query.failed_step;
    if (failed < 1 || failed > n)
      throw UsageError(fmt::format("--failed-step {} is not a step of the plan (1 .. {})", failed, n));
    window = {failed, query.rejoin == Rejoin::Next ? failed : n, ts.plan.operators[failed - 1]};
  } else if (query.rejoin == Rejoin::Next && answer.state_id >= 0 &&
             ts.kind[answer.state_id] != StateKind::Plan) {
    const int i = ts.step[answer.state_id];
    const int lo = ts.kind[answer.state_id] == StateKind::NoEffect ? i + 1 : i;
    window = {std::min(lo, n), std::min(i + 1, n), -1};
  }
  const bool unconstrained = window.lo == 0 && window.hi == n && window.excluded_op < 0;

  // On the plan already: nothing to repair.
  if (const int here = step_in_window(ts, query.state, window); here >= 0) {
    answer.status = RepairStatus::OnPlan;
    answer.resume_step = here;
    return answer;
  }
  // In T': the stored recovery, or a search over T''s transitions under the constraints.
  if (answer.state_id >= 0) {
    if (unconstrained && ts.cost_to_go[answer.state_id] != kNoPath) {
      walk_stored(ts, answer.state_id, answer.recovery, answer.recovery_cost);
      answer.status = RepairStatus::Repaired;
      answer.resume_step = ts.rejoin_step[answer.state_id];
      return answer;
    }
    if (!unconstrained) {
      SearchResult found = best_first(ctx, query.state, window, false, 1LL << 40);
      answer.expanded += found.expanded;
      if (found.found) {
        answer.status = RepairStatus::Repaired;
        answer.recovery = std::move(found.ops);
        answer.recovery_cost = found.cost;
        answer.resume_step = found.resume_step;
        return answer;
      }
    }
  }
  // Outside T' (or no recovery stored): a bounded search to the nearest kernel.
  SearchResult online = best_first(ctx, query.state, window, true, query.online_budget);
  answer.expanded += online.expanded;
  answer.budget_hit = online.budget_hit;
  if (online.found) {
    answer.status = RepairStatus::RepairedOnline;
    answer.recovery = std::move(online.ops);
    answer.recovery_cost = online.cost;
    answer.resume_step = online.resume_step;
    return answer;
  }
  answer.reason = online.budget_hit
                      ? fmt::format("no recovery in T' and none within the online budget of {} "
                                    "expansions",
                                    query.online_budget)
                      : "no recovery: no plan state can be reached from this state with the "
                        "agent's own actions";
  if (query.replan) {
    sas::Task task = ts.task;
    task.initial_state = query.state;
    ResourceLimits limits(query.replan_time_limit_s, std::nullopt);
    planner::SearchResult result = planner::solve(task, planner::SearchConfig{}, limits);
    answer.replan_search = result.to_json();
    if (result.plan) {
      answer.status = RepairStatus::Replanned;
      answer.recovery = result.plan->operators;
      answer.recovery_cost = result.plan->cost;
      answer.resume_step = n;
      return answer;
    }
    answer.reason += "; replanning found no plan either";
  }
  answer.status = RepairStatus::NeedsHelp;
  return answer;
}

nlohmann::json answer_to_json(const TransitionSystem& ts, const RepairQuery& query,
                              const RepairAnswer& answer) {
  using nlohmann::json;
  auto action = [&](int op) { return planner::pddl_action(ts.task.operators[op].name); };
  json located = {{"in_ts", answer.state_id >= 0},
                  {"on_plan_step", answer.on_plan_step >= 0 ? json(answer.on_plan_step) : json()}};
  if (answer.state_id >= 0) {
    const int id = answer.state_id;
    located["state"] = id;
    located["kind"] = kind_name(ts.kind[id]);
    located["step"] = ts.step[id];
    if (ts.changed_var[id] >= 0) {
      const int var = ts.changed_var[id];
      const auto& values = ts.task.variables[var].values;
      const int plan_value = ts.states.get(ts.plan_state_ids[ts.step[id]])[var];
      located["changed"] = {{"variable", ts.task.variables[var].name},
                            {"expected", sas::value_name_to_pddl(values[plan_value])},
                            {"observed", sas::value_name_to_pddl(values[query.state[var]])}};
    }
  }
  json out = {{"status", status_name(answer.status)}, {"located", located}};
  json recovery = json::array();
  for (int op : answer.recovery) recovery.push_back(action(op));
  out["recovery"] = recovery;
  out["recovery_cost"] = answer.recovery_cost;
  if (answer.resume_step >= 0) {
    json rest = json::array();
    for (int i = answer.resume_step; i < ts.plan_length(); ++i)
      rest.push_back(action(ts.plan.operators[i]));
    out["resume_step"] = answer.resume_step;
    out["rest_of_plan"] = rest;
    out["rest_cost"] = ts.suffix_cost[answer.resume_step];
    out["total_cost"] = answer.recovery_cost + ts.suffix_cost[answer.resume_step];
  } else {
    out["resume_step"] = nullptr;
    out["rest_of_plan"] = json::array();
  }
  out["search"] = {{"expanded", answer.expanded},
                   {"online_budget", query.online_budget},
                   {"budget_hit", answer.budget_hit}};
  if (!answer.reason.empty()) out["reason"] = answer.reason;
  if (!answer.replan_search.is_null()) out["replan"] = answer.replan_search;
  return out;
}

}  // namespace mars::reactive
