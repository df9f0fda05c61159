// Building T': the plan states, then one bounded best-first search per seed (first
// situation: s_i without a_{i+1}; second situation: s_i[v := d']), all over one shared
// graph of packed states, then the backward pass and the pruning of states without
// recovery.
#include <fmt/format.h>

#include <algorithm>
#include <queue>
#include <unordered_map>

#include "core/error.h"
#include "core/limits.h"
#include "core/progress.h"
#include "planner/successor_generator.h"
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
    const int id = ts.find(state);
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

std::vector<char> operator_mask(const sas::Task& task, const std::vector<int>& ops) {
  std::vector<char> mask(task.num_operators(), 0);
  for (int op : ops) mask[op] = 1;
  return mask;
}

class Builder {
 public:
  Builder(TransitionSystem& ts, ResourceLimits& limits)
      : ts_(ts),
        limits_(limits),
        agent_mask_(operator_mask(ts.task, agent_operators(ts.task, ts.options.agent))),
        successors_(ts.task),
        distance_(ts.task, agent_mask_, ts.kernels, ts.suffix_cost),
        packed_(ts.packer->num_words()) {}

  // Adds a state (or finds it); returns its id, or -1 when the state budget is spent.
  int add_state(const std::vector<int>& state, StateKind kind, int step, int changed_var) {
    ts_.packer->pack(state, packed_.data());
    const int existing = ts_.states->find(packed_.data());
    if (existing >= 0) return existing;
    if (ts_.num_states() >= ts_.options.max_states) {
      ts_.figures.state_budget_hit = true;
      return -1;
    }
    const int id = ts_.states->insert(packed_.data()).first;
    ts_.kind.owned().push_back(static_cast<std::uint8_t>(kind));
    ts_.step.owned().push_back(step);
    ts_.changed_var.owned().push_back(changed_var);
    ts_.on_plan_step.owned().push_back(on_plan_step(ts_, state));
    out_edges_.emplace_back();
    expanded_.push_back(false);
    return id;
  }

  void add_transition(int from, int to, int op) {
    out_edges_[from].push_back(static_cast<int>(transitions_.size()));
    transitions_.push_back({from, to, op});
  }

  bool stopped() const {
    return ts_.figures.state_budget_hit || ts_.figures.time_limit_hit ||
           ts_.figures.memory_limit_hit;
  }

  // Generates the successors of `id` over the agent's operators once; later searches
  // reuse the stored edges. False when the state budget ran out on the way.
  bool expand(int id, StateKind new_kind, int step) {
    if (expanded_[id]) return true;
    const std::vector<int> state = ts_.state(id);
    applicable_.clear();
    successors_.applicable_operators(state, applicable_);
    for (int op : applicable_) {
      if (!agent_mask_[op]) continue;
      if (std::any_of(out_edges_[id].begin(), out_edges_[id].end(),
                      [&](int t) { return transitions_[t].op == op; }))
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
    const std::vector<int> state = ts_.state(id);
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
      const long long h = distance_.estimate(ts_.state(id), lo, hi);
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
      if (const LimitHit hit = limits_.check(); hit != LimitHit::None) {
        (hit == LimitHit::Time ? ts_.figures.time_limit_hit : ts_.figures.memory_limit_hit) = true;
        return SeedOutcome::Stopped;
      }
      ++expansions;
      ++ts_.figures.expansions;
      if (!expand(id, new_kind, step)) return SeedOutcome::Stopped;
      for (int t : out_edges_[id]) {
        const Transition& tr = transitions_[t];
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
  // of each variable the second situation changes (restricted to the chosen predicates).
  std::vector<Seed> seeds(const std::vector<std::vector<int>>& plan_states) const {
    const int n = ts_.plan_length();
    std::vector<Seed> out;
    for (int i = 0; i < n; ++i) {
      if (ts_.options.first_situation) out.push_back({i, false, -1, -1});
      if (!ts_.options.exogenous) continue;
      std::vector<int> vars;
      if (ts_.options.events == Events::Kernel) {
        for (const sas::Fact& f : ts_.kernels[i]) vars.push_back(f.var);
      } else {
        for (const sas::Fact& f : ts_.task.operators[ts_.plan.operators[i]].preconditions)
          vars.push_back(f.var);
      }
      for (int var : vars) {
        if (!variable_selected(var)) continue;
        for (int d = 0; d < ts_.task.variables[var].domain_size(); ++d)
          if (d != plan_states[i][var]) out.push_back({i, true, var, d});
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
      ts_.on_plan_step.owned()[ts_.plan_state_ids[i]] = on_plan_step(ts_, plan_states[i]);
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
        if (clock_.seconds() >= next_progress_s_) {  // long extensions say where they are
          progress("extend: seed {} of {} (round {}), step {} of {}, {} states, {:.0f}s", k + 1,
                   pending.size(), round + 1, all[pending[k]].step, n, ts_.num_states(),
                   clock_.seconds());
          next_progress_s_ = clock_.seconds() + 2;
        }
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
    set_transitions(ts_, transitions_);
  }

 private:
  TransitionSystem& ts_;
  ResourceLimits& limits_;
  std::vector<char> agent_mask_;
  planner::SuccessorGenerator successors_;
  KernelDistance distance_;
  std::vector<planner::PackedWord> packed_;
  std::vector<int> applicable_;
  std::vector<Transition> transitions_;
  std::vector<std::vector<int>> out_edges_;
  std::vector<bool> expanded_;
  Timer clock_;
  double next_progress_s_ = 2;
};

}  // namespace

void compute_costs_to_go(TransitionSystem& ts) {
  const int count = ts.num_states();
  std::vector<long long> cost(count, kNoPath);
  std::vector<int> next_op(count, -1), next_state(count, -1), rejoin(count, -1);
  // Reverse adjacency in compressed form: incoming transitions per state.
  const long long edges = ts.num_transitions();
  std::vector<long long> start(count + 1, 0);
  for (long long k = 0; k < edges; ++k) ++start[ts.edge_to[k] + 1];
  for (int s = 0; s < count; ++s) start[s + 1] += start[s];
  std::vector<int> from_of(edges), op_of(edges);
  std::vector<long long> fill(start.begin(), start.end() - 1);
  for (int s = 0; s < count; ++s)
    for (long long k = ts.out_begin[s]; k < ts.out_begin[s + 1]; ++k) {
      const long long slot = fill[ts.edge_to[k]]++;
      from_of[slot] = s;
      op_of[slot] = ts.edge_op[k];
    }

  using Entry = std::pair<long long, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  for (int s = 0; s < count; ++s) {
    const int i = ts.on_plan_step[s];
    if (i < 0) continue;
    cost[s] = ts.suffix_cost[i];
    rejoin[s] = i;
    open.push({cost[s], s});
  }
  while (!open.empty()) {
    const auto [c, s] = open.top();
    open.pop();
    if (c > cost[s]) continue;
    for (long long k = start[s]; k < start[s + 1]; ++k) {
      const int from = from_of[k];
      const long long via = c + ts.task.operators[op_of[k]].cost;
      if (cost[from] == kNoPath || via < cost[from]) {
        cost[from] = via;
        next_op[from] = op_of[k];
        next_state[from] = s;
        rejoin[from] = rejoin[s];
        open.push({via, from});
      }
    }
  }
  ts.cost_to_go.assign(std::move(cost));
  ts.next_op.assign(std::move(next_op));
  ts.next_state.assign(std::move(next_state));
  ts.rejoin_step.assign(std::move(rejoin));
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
  if (f.memory_limit_hit) warning("extend: the memory limit was hit; T' keeps what it had");
  if (first_cut >= 0)
    warning("extend: {} seeds cut by a budget and {} never tried (steps {}..{}); repairs from "
            "those states fall back to the online search. Raise --seed-budget or --max-states "
            "to cover them",
            f.seeds_budget_hit, f.seeds_untried, first_cut, last_cut);
}

// Keeps the plan and exogenous states and those with a recovery; renumbers the rest.
void prune_unrecoverable(TransitionSystem& ts) {
  const int count = ts.num_states();
  std::vector<int> new_id(count, -1);
  int kept = 0;
  for (int id = 0; id < count; ++id) {
    const auto kind = static_cast<StateKind>(ts.kind[id]);
    if (kind == StateKind::Plan || kind == StateKind::Exogenous || ts.cost_to_go[id] != kNoPath)
      new_id[id] = kept++;
  }
  if (kept == count) return;
  auto registry = std::make_unique<planner::StateRegistry>(*ts.packer);
  for (int id = 0; id < count; ++id)
    if (new_id[id] >= 0) registry->insert(ts.states->get(id));
  for_each_state_field(ts, [&](const char*, auto& column, long long, long long) {
    auto& values = column.owned();
    std::size_t out = 0;
    for (int id = 0; id < count; ++id)
      if (new_id[id] >= 0) values[out++] = values[id];
    values.resize(out);
  });
  for (int& s : ts.next_state.owned())
    if (s >= 0) s = new_id[s];
  for (int& s : ts.plan_state_ids) s = new_id[s];
  std::vector<Transition> transitions;
  for (int s = 0; s < count; ++s)
    for (long long k = ts.out_begin[s]; k < ts.out_begin[s + 1]; ++k)
      if (new_id[s] >= 0 && new_id[ts.edge_to[k]] >= 0)
        transitions.push_back({new_id[s], new_id[ts.edge_to[k]], ts.edge_op[k]});
  ts.figures.states_pruned = count - kept;
  ts.figures.transitions_pruned =
      ts.num_transitions() - static_cast<long long>(transitions.size());
  ts.states = std::move(registry);
  set_transitions(ts, transitions);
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
  init_states(ts);
  const std::vector<std::vector<int>> plan_states =
      planner::execute(task, task.initial_state, plan.operators);
  ts.kernels = compute_kernels(task, plan.operators, plan_states);
  const int n = ts.plan_length();
  ts.suffix_cost.assign(n + 1, 0);
  for (int i = n - 1; i >= 0; --i)
    ts.suffix_cost[i] = ts.suffix_cost[i + 1] + task.operators[plan.operators[i]].cost;

  ResourceLimits limits(options.time_limit_s, options.memory_limit_bytes);
  {
    Builder builder(ts, limits);
    builder.run(plan_states);
  }
  compute_costs_to_go(ts);
  if (options.prune_unrecoverable) prune_unrecoverable(ts);
  ts.figures.seconds = timer.seconds();
  report_budgets(ts);
  return ts;
}

}  // namespace mars::reactive
