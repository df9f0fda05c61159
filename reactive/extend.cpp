// Building T': the plan states, then one bounded uniform-cost search per seed (first
// situation: s_i without a_{i+1} as first step; second situation: s_i[v := d']), all over
// one shared graph, then the backward pass.
#include <fmt/format.h>

#include <algorithm>
#include <queue>
#include <unordered_map>

#include "core/error.h"
#include "core/limits.h"
#include "core/progress.h"
#include "reactive/agents.h"
#include "reactive/kernel_distance.h"
#include "reactive/static_events.h"
#include "reactive/transition_system.h"

namespace mars::reactive {

const char* kind_name(StateKind kind) {
  switch (kind) {
    case StateKind::Plan: return "plan";
    case StateKind::NoEffect: return "no-effect";
    case StateKind::Exogenous: return "exogenous";
    case StateKind::Intermediate: return "intermediate";
  }
  return "?";
}

const char* static_events_name(StaticEvents mode) {
  switch (mode) {
    case StaticEvents::Off: return "off";
    case StaticEvents::Relations: return "relations";
    case StaticEvents::All: return "all";
  }
  return "?";
}

StaticEvents parse_static_events(const std::string& name) {
  if (name == "off") return StaticEvents::Off;
  if (name == "relations") return StaticEvents::Relations;
  if (name == "all") return StaticEvents::All;
  throw UsageError(fmt::format("static events '{}': expected off, relations or all", name));
}

int on_plan_step(const TransitionSystem& ts, std::span<const int> state) {
  const int n = static_cast<int>(ts.kernels.size()) - 1;
  if (ts.options.match == Match::Exact) {
    const int id = ts.states.find(state);
    if (id < 0) return -1;
    // While T' is being built the plan's ids may not all be known yet.
    for (int i = std::min(n, static_cast<int>(ts.plan_state_ids.size()) - 1); i >= 0; --i)
      if (ts.plan_state_ids[i] == id) return i;
    return -1;
  }
  for (int i = n; i >= 0; --i)
    if (satisfies(state, ts.kernels[i])) return i;
  return -1;
}

namespace {

// How one seed search ended.
enum class SeedOutcome { Connected, Unconnected, ExpansionBudget, StateAllowance, Stopped };

// One seed of the extension: s_i with a_{i+1} without effect, or s_i[var := value].
struct Seed {
  int step = 0;
  bool exogenous = false;
  int var = -1;
  int value = -1;
};

class Builder {
 public:
  Builder(TransitionSystem& ts, ResourceLimits& limits)
      : ts_(ts),
        limits_(limits),
        agent_ops_(agent_operators(ts.task, ts.options.agent)),
        distance_(ts.task, operator_mask(ts.task, agent_ops_), ts.kernels, ts.suffix_cost) {}

  static std::vector<char> operator_mask(const sas::Task& task, const std::vector<int>& ops) {
    std::vector<char> mask(task.num_operators(), 0);
    for (int op : ops) mask[op] = 1;
    return mask;
  }

  // Adds a state (or finds it); returns its id, or -1 when the state budget is spent.
  int add_state(const std::vector<int>& state, StateKind kind, int step, int changed_var) {
    const int existing = ts_.states.find(state);
    if (existing >= 0) return existing;
    if (ts_.states.size() >= ts_.options.max_states) {
      ts_.figures.state_budget_hit = true;
      return -1;
    }
    const int id = ts_.states.insert(state).first;
    ts_.kind.push_back(kind);
    ts_.step.push_back(step);
    ts_.changed_var.push_back(changed_var);
    ts_.on_plan_step.push_back(on_plan_step(ts_, ts_.states.get(id)));
    out_edges_.emplace_back();
    expanded_.push_back(false);
    return id;
  }

  void add_transition(int from, int to, int op) {
    out_edges_[from].push_back(static_cast<int>(ts_.transitions.size()));
    ts_.transitions.push_back({from, to, op});
  }

  bool stopped() const { return ts_.figures.state_budget_hit || ts_.figures.time_limit_hit; }

  // Generates the successors of `id` over the agent's operators once; later searches
  // reuse the stored edges. False when the state budget ran out on the way.
  bool expand(int id, StateKind new_kind, int step) {
    if (expanded_[id]) return true;
    const std::vector<int> state = ts_.states.copy(id);
    for (int op : agent_ops_) {
      if (!planner::is_applicable(ts_.task, state, op)) continue;
      if (std::any_of(out_edges_[id].begin(), out_edges_[id].end(),
                      [&](int t) { return ts_.transitions[t].op == op; }))
        continue;  // the plan transition, added up front
      std::vector<int> next = planner::successor(ts_.task, state, op);
      if (next == state) continue;
      const int to = add_state(next, new_kind, step, -1);
      if (to < 0) return false;  // leave `id` unexpanded
      add_transition(id, to, op);
    }
    expanded_[id] = true;
    return true;
  }

  bool is_target(int id, int lo, int hi) const {
    const int on_plan = ts_.on_plan_step[id];
    if (on_plan < 0) return false;
    if (on_plan >= lo && on_plan <= hi) return true;
    if (hi >= static_cast<int>(ts_.kernels.size()) - 1) return false;  // `Any`: max says it
    // `Next`: the highest step may lie past hi while a step in [lo, hi] still holds.
    auto state = ts_.states.get(id);
    for (int i = lo; i <= hi; ++i) {
      if (ts_.options.match == Match::Exact ? ts_.plan_state_ids[i] == id
                                            : satisfies(state, ts_.kernels[i]))
        return true;
    }
    return false;
  }

  // Best-first search from `seed` to a state back on the plan at a step in [lo, hi], by
  // g + the kernel distance (reactive/kernel_distance.h), never using `excluded_op` (the
  // paper's first situation: paths without a_{i+1}), adding at most `state_allowance` new
  // states. States from which no kernel is relaxed-reachable are pruned.
  SeedOutcome search(int seed, int lo, int hi, int excluded_op, StateKind new_kind, int step,
                     long long state_allowance) {
    struct Entry {
      long long f, h, g;
      int id;
      bool operator>(const Entry& o) const { return f != o.f ? f > o.f : h > o.h; }
    };
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    std::unordered_map<int, long long> g;
    std::unordered_map<int, long long> h_of;
    auto estimate = [&](int id) {
      auto it = h_of.find(id);
      if (it != h_of.end()) return it->second;
      const long long h = distance_.estimate(ts_.states.copy(id), lo, hi);
      h_of.emplace(id, h);
      return h;
    };
    const long long h0 = estimate(seed);
    if (h0 == KernelDistance::kDeadEnd) return SeedOutcome::Unconnected;
    open.push({h0, h0, 0, seed});
    g[seed] = 0;
    long long expansions = 0;
    const long long states_before = ts_.num_states();
    while (!open.empty()) {
      const Entry e = open.top();
      open.pop();
      if (g[e.id] < e.g) continue;
      const int id = e.id;
      if (is_target(id, lo, hi)) return SeedOutcome::Connected;
      if (expansions >= ts_.options.seed_budget) return SeedOutcome::ExpansionBudget;
      if (ts_.num_states() - states_before >= state_allowance) return SeedOutcome::StateAllowance;
      if (limits_.check() != LimitHit::None) {
        ts_.figures.time_limit_hit = true;
        return SeedOutcome::Stopped;
      }
      ++expansions;
      ++ts_.figures.expansions;
      if (!expand(id, new_kind, step)) return SeedOutcome::Stopped;
      for (int t : out_edges_[id]) {
        const Transition& tr = ts_.transitions[t];
        if (tr.op == excluded_op) continue;
        const long long next_g = e.g + ts_.task.operators[tr.op].cost;
        auto it = g.find(tr.to);
        if (it != g.end() && next_g >= it->second) continue;
        const long long h = estimate(tr.to);
        if (h == KernelDistance::kDeadEnd) continue;
        g[tr.to] = next_g;
        open.push({next_g + h, h, next_g, tr.to});
      }
    }
    return SeedOutcome::Unconnected;
  }

  // The seeds of every step, step by step: a_{i+1} without effect, then each other value
  // of each precondition variable of a_{i+1} (restricted to the chosen predicates).
  std::vector<Seed> seeds(const std::vector<std::vector<int>>& plan_states) const {
    const int n = ts_.plan_length();
    std::vector<Seed> out;
    for (int i = 0; i < n; ++i) {
      if (ts_.options.first_situation) out.push_back({i, false, -1, -1});
      if (!ts_.options.exogenous) continue;
      const sas::Operator& op = ts_.task.operators[ts_.plan.operators[i]];
      for (const sas::Fact& pre : op.preconditions) {
        if (!variable_selected(pre.var)) continue;
        for (int d = 0; d < ts_.task.variables[pre.var].domain_size(); ++d)
          if (d != plan_states[i][pre.var]) out.push_back({i, true, pre.var, d});
      }
    }
    return out;
  }

  bool variable_selected(int var) const {
    const auto& wanted = ts_.options.exogenous_predicates;
    if (wanted.empty()) return true;
    for (const std::string& value : ts_.task.variables[var].values) {
      const std::string atom = sas::value_name_to_pddl(value);
      if (atom.rfind("(not ", 0) == 0 || atom.front() != '(') continue;
      const std::string predicate = atom.substr(1, atom.find_first_of(" )") - 1);
      if (std::find(wanted.begin(), wanted.end(), predicate) != wanted.end()) return true;
    }
    return false;
  }

  SeedOutcome run_seed(const Seed& seed, const std::vector<std::vector<int>>& plan_states,
                       long long allowance) {
    const int n = ts_.plan_length();
    const int i = seed.step;
    const bool next_only = ts_.options.rejoin == Rejoin::Next;
    if (!seed.exogenous)
      return search(ts_.plan_state_ids[i], i + 1, next_only ? i + 1 : n, ts_.plan.operators[i],
                    StateKind::NoEffect, i, allowance);
    std::vector<int> seed_state = plan_states[i];
    seed_state[seed.var] = seed.value;
    const int id = add_state(seed_state, StateKind::Exogenous, i, seed.var);
    if (id < 0) return SeedOutcome::Stopped;
    // The changed state may rejoin at s_i itself (the variable restored).
    return search(id, i, next_only ? i + 1 : n, -1, StateKind::Intermediate, i, allowance);
  }

  void count(const Seed& seed, SeedOutcome outcome) {
    SeedCounts& c = seed.exogenous ? ts_.figures.steps[seed.step].exogenous
                                   : ts_.figures.steps[seed.step].no_effect;
    ++c.tried;
    switch (outcome) {
      case SeedOutcome::Connected: ++c.connected; break;
      case SeedOutcome::Unconnected: ++c.unconnected; break;
      default: ++c.cut; break;
    }
  }

  void run(const std::vector<std::vector<int>>& plan_states) {
    const int n = ts_.plan_length();
    for (int i = 0; i <= n; ++i) {
      int id = add_state(plan_states[i], StateKind::Plan, i, -1);
      if (id < 0) throw InternalError("the state budget cannot hold the plan's own states");
      ts_.plan_state_ids.push_back(id);
    }
    // on_plan_step of plan states was computed before all plan ids were known (exact mode).
    for (int i = 0; i <= n; ++i)
      ts_.on_plan_step[ts_.plan_state_ids[i]] =
          on_plan_step(ts_, ts_.states.get(ts_.plan_state_ids[i]));
    for (int i = 0; i < n; ++i)
      add_transition(ts_.plan_state_ids[i], ts_.plan_state_ids[i + 1], ts_.plan.operators[i]);

    const std::vector<Seed> all = seeds(plan_states);
    ts_.figures.steps.assign(n, StepFigures{});
    for (const Seed& seed : all) {
      ++(seed.exogenous ? ts_.figures.steps[seed.step].exogenous.seeds
                        : ts_.figures.steps[seed.step].no_effect.seeds);
      ++(seed.exogenous ? ts_.figures.seeds_exogenous : ts_.figures.seeds_no_effect);
    }
    // Fair shares: every seed gets its search, with an equal share of the states left,
    // before any seed gets more; the seeds cut by their share then share what is left.
    std::vector<std::size_t> pending(all.size());
    for (std::size_t k = 0; k < all.size(); ++k) pending[k] = k;
    std::vector<SeedOutcome> outcome(all.size(), SeedOutcome::Stopped);
    std::vector<char> attempted(all.size(), 0);
    for (int round = 0; round < 2 && !pending.empty() && !stopped(); ++round) {
      std::vector<std::size_t> cut;
      for (std::size_t k = 0; k < pending.size() && !stopped(); ++k) {
        const long long left = ts_.options.max_states - ts_.num_states();
        const long long share =
            std::max<long long>(1, left / static_cast<long long>(pending.size() - k));
        outcome[pending[k]] = run_seed(all[pending[k]], plan_states, share);
        attempted[pending[k]] = 1;
        if (outcome[pending[k]] == SeedOutcome::StateAllowance) cut.push_back(pending[k]);
      }
      pending = std::move(cut);
    }
    // Seeds never reached (the time or state budget ran out first) stay untried.
    for (std::size_t k = 0; k < all.size(); ++k)
      if (attempted[k]) count(all[k], outcome[k]);
    for (const StepFigures& step : ts_.figures.steps)
      for (const SeedCounts* c : {&step.no_effect, &step.exogenous}) {
        ts_.figures.seeds_connected += c->connected;
        ts_.figures.seeds_unconnected += c->unconnected;
        ts_.figures.seeds_budget_hit += c->cut;
        ts_.figures.seeds_untried += c->seeds - c->tried;
      }
  }

 private:
  TransitionSystem& ts_;
  ResourceLimits& limits_;
  std::vector<int> agent_ops_;
  KernelDistance distance_;
  std::vector<std::vector<int>> out_edges_;
  std::vector<bool> expanded_;
};

}  // namespace

void compute_costs_to_go(TransitionSystem& ts) {
  const int count = ts.num_states();
  ts.cost_to_go.assign(count, kNoPath);
  ts.next_op.assign(count, -1);
  ts.next_state.assign(count, -1);
  ts.rejoin_step.assign(count, -1);
  // Reverse adjacency in compressed form: incoming transitions per state.
  std::vector<int> start(count + 1, 0);
  for (const Transition& t : ts.transitions) ++start[t.to + 1];
  for (int s = 0; s < count; ++s) start[s + 1] += start[s];
  std::vector<int> incoming(ts.transitions.size());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int t = 0; t < static_cast<int>(ts.transitions.size()); ++t)
    incoming[fill[ts.transitions[t].to]++] = t;

  using Entry = std::pair<long long, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  for (int s = 0; s < count; ++s) {
    const int i = ts.on_plan_step[s];
    if (i < 0) continue;
    ts.cost_to_go[s] = ts.suffix_cost[i];
    ts.rejoin_step[s] = i;
    open.push({ts.cost_to_go[s], s});
  }
  while (!open.empty()) {
    const auto [cost, s] = open.top();
    open.pop();
    if (cost > ts.cost_to_go[s]) continue;
    for (int k = start[s]; k < start[s + 1]; ++k) {
      const Transition& t = ts.transitions[incoming[k]];
      const long long via = cost + ts.task.operators[t.op].cost;
      if (ts.cost_to_go[t.from] == kNoPath || via < ts.cost_to_go[t.from]) {
        ts.cost_to_go[t.from] = via;
        ts.next_op[t.from] = t.op;
        ts.next_state[t.from] = s;
        ts.rejoin_step[t.from] = ts.rejoin_step[s];
        open.push({via, t.from});
      }
    }
  }
}

namespace {

// What the budgets cut, said on stderr (a cut budget is a warning, not silence).
void report_budgets(const TransitionSystem& ts) {
  const ExtendFigures& f = ts.figures;
  int first_cut = -1, last_cut = -1;
  for (int i = 0; i < static_cast<int>(f.steps.size()); ++i) {
    const StepFigures& s = f.steps[i];
    if (s.no_effect.cut + s.exogenous.cut + (s.no_effect.seeds - s.no_effect.tried) +
            (s.exogenous.seeds - s.exogenous.tried) >
        0) {
      if (first_cut < 0) first_cut = i;
      last_cut = i;
    }
  }
  if (f.state_budget_hit)
    warning("extend: the state budget (--max-states {}) was hit; T' keeps what it had",
            ts.options.max_states);
  if (f.time_limit_hit) warning("extend: the time limit was hit; T' keeps what it had");
  if (first_cut >= 0)
    warning("extend: {} seeds cut by a budget and {} never tried (steps {}..{}); repairs from "
            "those states fall back to the online search. Raise --seed-budget or --max-states "
            "to cover them",
            f.seeds_budget_hit, f.seeds_untried, first_cut, last_cut);
}

void prune_unrecoverable(TransitionSystem& ts) {
  const int count = ts.num_states();
  std::vector<int> new_id(count, -1);
  std::vector<int> flat;
  int kept = 0;
  for (int id = 0; id < count; ++id) {
    if (ts.kind[id] == StateKind::Plan || ts.kind[id] == StateKind::Exogenous ||
        ts.cost_to_go[id] != kNoPath) {
      new_id[id] = kept++;
      auto state = ts.states.get(id);
      flat.insert(flat.end(), state.begin(), state.end());
    }
  }
  if (kept == count) return;
  auto filter = [&](auto& values) {
    std::size_t out = 0;
    for (int id = 0; id < count; ++id)
      if (new_id[id] >= 0) values[out++] = values[id];
    values.resize(out);
  };
  filter(ts.kind);
  filter(ts.step);
  filter(ts.changed_var);
  filter(ts.on_plan_step);
  filter(ts.cost_to_go);
  filter(ts.next_op);
  filter(ts.next_state);
  filter(ts.rejoin_step);
  for (int& s : ts.next_state)
    if (s >= 0) s = new_id[s];
  for (int& s : ts.plan_state_ids) s = new_id[s];
  std::vector<Transition> transitions;
  for (const Transition& t : ts.transitions)
    if (new_id[t.from] >= 0 && new_id[t.to] >= 0)
      transitions.push_back({new_id[t.from], new_id[t.to], t.op});
  ts.figures.states_pruned = count - kept;
  ts.figures.transitions_pruned =
      static_cast<long long>(ts.transitions.size() - transitions.size());
  ts.transitions = std::move(transitions);
  StateStore store(ts.task.num_variables());
  store.assign(ts.task.num_variables(), std::move(flat));
  ts.states = std::move(store);
}

}  // namespace

TransitionSystem extend(const sas::Task& plan_task, const planner::Plan& plan,
                        const ExtendOptions& options, sas::PddlText pddl) {
  Timer timer;
  TransitionSystem ts;
  ts.pddl = std::move(pddl);
  ts.task = plan_task;
  if (options.exogenous && options.static_events != StaticEvents::Off) {
    const std::vector<int> atoms =
        plan_static_atoms(plan_task, plan.operators, options.exogenous_predicates,
                          options.static_events == StaticEvents::All);
    ts.task = with_static_variables(plan_task, atoms);
    ts.figures.static_variables = static_cast<int>(atoms.size());
  }
  const sas::Task& task = ts.task;
  ts.plan = plan;
  ts.options = options;
  ts.states = StateStore(task.num_variables());
  const std::vector<std::vector<int>> plan_states =
      planner::execute(task, task.initial_state, plan.operators);
  ts.kernels = compute_kernels(task, plan.operators, plan_states);
  const int n = ts.plan_length();
  ts.suffix_cost.assign(n + 1, 0);
  for (int i = n - 1; i >= 0; --i)
    ts.suffix_cost[i] = ts.suffix_cost[i + 1] + task.operators[plan.operators[i]].cost;

  ResourceLimits limits(options.time_limit_s, std::nullopt);
  Builder builder(ts, limits);
  builder.run(plan_states);
  compute_costs_to_go(ts);
  if (options.prune_unrecoverable) prune_unrecoverable(ts);
  ts.figures.seconds = timer.seconds();
  report_budgets(ts);
  return ts;
}

}  // namespace mars::reactive
