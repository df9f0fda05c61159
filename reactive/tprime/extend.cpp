// Building T': the plan states, then one bounded best-first search per seed (first
// situation: s_i without a_{i+1}; second situation: s_i[v := d']), all over one shared
// graph of packed states, then the backward pass and the pruning of states without
// recovery.
#include <fmt/format.h>

#include <algorithm>
#include <queue>
#include <unordered_map>

#include "core/error.h"
#include "core/hash.h"
#include "core/limits.h"
#include "core/progress.h"
#include "planner/bounded_search.h"
#include "planner/successor_generator.h"
#include "reactive/agents/agents.h"
#include "reactive/tprime/kernel_distance.h"
#include "reactive/tprime/model_seeds.h"
#include "reactive/tprime/ordered_pool.h"
#include "reactive/tprime/static_events.h"
#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

const char* kind_name(StateKind kind) {
  switch (kind) {
    case StateKind::Plan:
      return "plan";
    case StateKind::NoEffect:
      return "no-effect";
    case StateKind::Exogenous:
      return "exogenous";
    case StateKind::Intermediate:
      return "intermediate";
  }
  return "?";
}

const char* static_events_name(StaticEvents mode) {
  switch (mode) {
    case StaticEvents::Off:
      return "off";
    case StaticEvents::Relations:
      return "relations";
    case StaticEvents::All:
      return "all";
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
enum class SeedOutcome { Connected, Unconnected, ExpansionBudget, Stopped };

// One seed of the extension: s_i with a_{i+1} without effect, or s_i[var := value].
struct Seed {
  int step = 0;
  bool exogenous = false;
  int var = -1;
  int value = -1;
  int model = -1;  // a failure model's seed: index into ModelSeeds::seeds
};

std::vector<char> operator_mask(const sas::Task& task, const std::vector<int>& ops) {
  std::vector<char> mask(task.num_operators(), 0);
  for (int op : ops) mask[op] = 1;
  return mask;
}

// What one seed search found, kept until the seed's turn to enter T' (seeds enter T' in
// seed order, whichever thread searched them).
struct SeedResult {
  planner::SearchEnd end = planner::SearchEnd::Exhausted;
  LimitHit limit = LimitHit::None;
  long long expansions = 0;
  std::vector<int> start;  // the seed's state
  // Found: the recovery's states after the seed, and the operators reaching them.
  std::vector<std::vector<int>> path_states;
  std::vector<int> path_ops;
  // With --keep-unrecoverable: every node the search met but its root, in node order.
  std::vector<std::vector<int>> met_states;
  std::vector<int> met_parent, met_op;
};

class Builder {
 public:
  Builder(TransitionSystem& ts, ResourceLimits& limits, const ModelSeeds* model)
      : ts_(ts),
        limits_(limits),
        model_(model),
        agent_mask_(operator_mask(ts.task(),
                                  agent_operators(ts.task(), ts.options.agent, ts.options.team))),
        successors_(ts.task()),
        packed_(ts.packer->num_words()) {
    // Exact matching looks states up in T' while it grows: one thread then.
    const int threads = ts.options.match == Match::Exact ? 1 : std::max(1, ts.options.threads);
    for (int w = 0; w < threads; ++w) searchers_.push_back(std::make_unique<Searcher>(*this));
  }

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
    ts_.seed_search.owned().push_back(static_cast<std::uint8_t>(SeedSearch::None));
    ts_.step.owned().push_back(step);
    ts_.changed_var.owned().push_back(changed_var);
    ts_.on_plan_step.owned().push_back(on_plan_step(ts_, state));
    out_edges_.emplace_back();
    return id;
  }

  void add_transition(int from, int to, int op) {
    for (int t : out_edges_[from])
      if (transitions_[t].to == to && transitions_[t].op == op) return;  // found before
    out_edges_[from].push_back(static_cast<int>(transitions_.size()));
    transitions_.push_back({from, to, op});
  }

  bool stopped() const {
    return ts_.figures.state_budget_hit || ts_.figures.time_limit_hit ||
           ts_.figures.memory_limit_hit;
  }

  // Back on the plan at a step in [lo, hi].
  bool is_target(const std::vector<int>& state, int lo, int hi) const {
    const int on_plan = on_plan_step(ts_, state);
    if (on_plan < 0) return false;
    if (on_plan >= lo && on_plan <= hi) return true;
    if (hi >= static_cast<int>(ts_.kernels.size()) - 1) return false;  // `Any`: max says it
    // `Next`: the highest step may lie past hi while a step in [lo, hi] still holds.
    for (int i = lo; i <= hi; ++i) {
      if (ts_.options.match == Match::Exact ? ts_.find(state) == ts_.plan_state_ids[i]
                                            : satisfies(state, ts_.kernels[i]))
        return true;
    }
    return false;
  }

  // The scratch of one thread searching seeds: its own kernel distance (the relaxation keeps
  // state between calls), buffers, estimates, and a copy of the limits (the same deadline).
  struct Searcher {
    explicit Searcher(const Builder& b)
        : distance(b.ts_.task(), b.agent_mask_, b.ts_.kernels, b.ts_.suffix_cost,
                   planner::CostType::One),
          limits(b.limits_),
          packed(b.ts_.packer->num_words()) {}
    KernelDistance distance;  // all of the agent's operators: the second situation's seeds
    ResourceLimits limits;
    std::vector<int> applicable;
    std::vector<int> next;  // a successor, reused across expansions
    std::vector<planner::PackedWord> packed;
    std::unordered_map<std::vector<planner::PackedWord>, long long, SpanHash> estimates;
    std::pair<int, bool> estimates_of{-1, false};  // the step and situation they are for

    // The kernel distance of `state`, computed once per run of seeds that share the
    // distance and the steps [lo, hi] (the second situation's seeds of one step): they
    // search around the same plan state and meet the same states, and a search reopens
    // states too.
    long long estimate(const planner::IntPacker& packer, KernelDistance& d,
                       const std::vector<int>& state, int lo, int hi) {
      packer.pack(state, packed.data());
      auto [it, fresh] = estimates.try_emplace(packed, 0);
      if (fresh) it->second = d.estimate(state, lo, hi);
      return it->second;
    }
  };

  // Best-first search from `start` (a seed) to a state back on the plan at a step in
  // [lo, hi], never using `excluded_op` (the paper's first situation: paths without
  // a_{i+1}). It wants a connection first: f = g + 2 h in unit costs, h the kernel distance
  // (reactive/tprime/kernel_distance.h) evaluated when a state is popped, not when generated (as
  // lama-first steers); on the benchmarks this connects several times the seeds that g + h
  // in real costs does within the same budget. T' then costs the recoveries found with the
  // real costs. The search keeps its states to itself (it reads the task and the kernels,
  // never T'); only the recovery enters T', when the seed's turn comes (the states it passes
  // by would be pruned as states without recovery anyway, and would crowd the state budget
  // out). States from which no kernel is relaxed-reachable are pruned.
  SeedResult search(const std::vector<int>& start, int lo, int hi, int excluded_op,
                    KernelDistance& distance, Searcher& searcher) const {
    SeedSpace space{*this, searcher, distance, lo, hi, excluded_op};
    planner::BoundedSearchOptions options;
    options.max_expansions = ts_.options.seed_budget;
    options.limits = &searcher.limits;
    options.weight = 2;
    options.lazy = true;
    options.close_expanded = false;
    options.tie = planner::BoundedSearchOptions::Tie::LowH;
    planner::BoundedSearch<SeedSpace> search(*ts_.packer, space, options);
    SeedResult out;
    out.start = start;
    out.end = search.run(start);
    out.expansions = search.expanded();
    out.limit = search.limit_hit();
    if (out.end == planner::SearchEnd::Limit) return out;
    if (!ts_.options.prune_unrecoverable) {
      const auto& nodes = search.nodes();
      for (std::size_t k = 1; k < nodes.size(); ++k) {
        out.met_states.emplace_back();
        search.state(static_cast<int>(k), out.met_states.back());
        out.met_parent.push_back(nodes[k].parent);
        out.met_op.push_back(nodes[k].op);
      }
    }
    if (out.end == planner::SearchEnd::Found)
      for (int k : search.nodes_to(search.found_node())) {
        out.path_states.emplace_back();
        search.state(k, out.path_states.back());
        out.path_ops.push_back(search.nodes()[k].op);
      }
    return out;
  }

  // A seed search's space: the agent's operators but `excluded_op`, unit costs, h the
  // kernel distance to a step in [lo, hi], done when back on the plan there.
  struct SeedSpace {
    const Builder& builder;
    Searcher& searcher;
    KernelDistance& distance;
    int lo, hi, excluded_op;

    long long estimate(const std::vector<int>& state) {
      return searcher.estimate(*builder.ts_.packer, distance, state, lo, hi);
    }
    bool is_goal(const std::vector<int>& state, int) const {
      return builder.is_target(state, lo, hi);
    }
    template <typename Push>
    void completions(const std::vector<int>&, int, Push&&) {}
    template <typename Emit>
    void expand(const std::vector<int>& state, int, Emit&& emit) {
      searcher.applicable.clear();
      builder.successors_.applicable_operators(state, searcher.applicable);
      for (int op : searcher.applicable) {
        if (!builder.agent_mask_[op] || op == excluded_op) continue;
        searcher.next = planner::successor(builder.ts_.task(), state, op);
        if (searcher.next == state) continue;
        emit(searcher.next, op, 1, -1);
      }
    }
    int tag_of_new(const planner::PackedWord*, int tag) const { return tag; }
  };

  // With --keep-unrecoverable, every state the search met enters T' too, with the edge
  // that reached it (the states without recovery are then kept by the pruning as well).
  void keep_searched(const SeedResult& found, int seed, StateKind new_kind, int step) {
    if (ts_.options.prune_unrecoverable || found.met_states.empty()) return;
    std::vector<int> id_of(found.met_states.size() + 1, -1);
    id_of[0] = seed;
    for (std::size_t k = 1; k <= found.met_states.size(); ++k) {  // a parent comes first
      id_of[k] = add_state(found.met_states[k - 1], new_kind, step, -1);
      if (id_of[k] < 0) return;  // the state budget is spent
      const int parent = found.met_parent[k - 1];
      if (id_of[parent] >= 0) add_transition(id_of[parent], id_of[k], found.met_op[k - 1]);
    }
  }

  // The recovery from the search's root (T' state `seed`) to its end, into T'.
  SeedOutcome store_path(const SeedResult& found, int seed, StateKind new_kind, int step) {
    int from = seed;
    for (std::size_t k = 0; k < found.path_states.size(); ++k) {
      const int to = add_state(found.path_states[k], new_kind, step, -1);
      if (to < 0) return SeedOutcome::Stopped;  // the state budget is spent
      add_transition(from, to, found.path_ops[k]);
      from = to;
    }
    return SeedOutcome::Connected;
  }

  // The seeds of every step, step by step: a_{i+1} without effect, then each other value
  // of each variable the second situation changes (restricted to the chosen predicates).
  std::vector<Seed> seeds(const std::vector<std::vector<int>>& plan_states) const {
    const int n = ts_.plan_length();
    std::vector<Seed> out;
    if (model_) {  // a failure model's seeds, most likely first (reactive/tprime/model_seeds.h)
      for (int i = 0; i < n; ++i)
        if (ts_.options.first_situation && model_->no_effect[i] > 0) out.push_back({i, false});
      for (std::size_t k = 0; k < model_->seeds.size() && ts_.options.exogenous; ++k) {
        const ModelSeed& s = model_->seeds[k];
        out.push_back({s.step, true, s.var, s.value, static_cast<int>(k)});
      }
      // Within a budget, by how likely each is to be looked up: an event's seed when it
      // happens, a no-effect seed when the action did nothing twice in a row (the first
      // time it is tried again).
      if (ts_.options.work_budget >= 0)
        std::stable_sort(out.begin(), out.end(), [&](const Seed& a, const Seed& b) {
          return lookup_probability(a) > lookup_probability(b);
        });
      return out;
    }
    for (int i = 0; i < n; ++i) {
      // In a team, an agent's T' covers the failures of its own steps.
      if (!ts_.options.team.empty() && !agent_mask_[ts_.plan.operators[i]]) continue;
      if (ts_.options.first_situation) out.push_back({i, false, -1, -1});
      if (!ts_.options.exogenous) continue;
      std::vector<int> vars;
      if (ts_.options.events == Events::Kernel) {
        for (const sas::Fact& f : ts_.kernels[i]) vars.push_back(f.var);
      } else {
        for (const sas::Fact& f : ts_.task().operators[ts_.plan.operators[i]].preconditions)
          vars.push_back(f.var);
      }
      for (int var : vars) {
        if (!variable_selected(var)) continue;
        for (int d = 0; d < ts_.task().variables[var].domain_size(); ++d)
          if (d != plan_states[i][var]) out.push_back({i, true, var, d});
      }
    }
    return out;
  }

  double lookup_probability(const Seed& seed) const {
    if (seed.model >= 0) return model_->seeds[seed.model].probability;
    const double p = model_->no_effect[seed.step];
    return p * p;
  }

  // The work left of ExtendOptions::work_budget (-1: no bound).
  void set_work_left(long long left) { work_left_ = left; }
  long long work_left() const { return work_left_; }
  bool out_of_work() const { return work_left_ == 0; }
  void spend(long long work) {
    ts_.figures.work += work;
    if (work_left_ >= 0) work_left_ = std::max(0LL, work_left_ - work);
  }

  bool variable_selected(int var) const {
    const auto& wanted = ts_.options.exogenous_predicates;
    if (wanted.empty()) return true;
    for (const std::string& value : ts_.task().variables[var].values) {
      const std::string atom = sas::value_name_to_pddl(value);
      if (atom.rfind("(not ", 0) == 0 || atom.front() != '(') continue;
      const std::string predicate = atom.substr(1, atom.find_first_of(" )") - 1);
      if (std::find(wanted.begin(), wanted.end(), predicate) != wanted.end()) return true;
    }
    return false;
  }

  // The search of one seed (on any thread: it reads only the task, the kernels and its
  // searcher).
  SeedResult search_seed(const Seed& seed, const std::vector<std::vector<int>>& plan_states,
                         Searcher& searcher) const {
    const int n = ts_.plan_length();
    const int i = seed.step;
    const bool next_only = ts_.options.rejoin == Rejoin::Next;
    // Seeds of one step and situation share their estimates (each no-effect seed has a
    // distance of its own: a_{i+1} left out).
    if (searcher.estimates_of != std::pair{i, seed.exogenous}) searcher.estimates.clear();
    searcher.estimates_of = {i, seed.exogenous};
    if (!seed.exogenous) {
      // Without a_{i+1} in the relaxation too, so that "only a_{i+1} does it" is proven at
      // once instead of searched for.
      std::vector<char> without = agent_mask_;
      without[ts_.plan.operators[i]] = 0;
      KernelDistance distance(ts_.task(), without, ts_.kernels, ts_.suffix_cost,
                              planner::CostType::One);
      return search(plan_states[i], i + 1, next_only ? i + 1 : n, ts_.plan.operators[i], distance,
                    searcher);
    }
    const ModelSeed* from_model = seed.model >= 0 ? &model_->seeds[seed.model] : nullptr;
    std::vector<int> seed_state = from_model ? from_model->state : plan_states[i];
    if (!from_model) seed_state[seed.var] = seed.value;
    // The changed state may rejoin at s_i itself (the variable restored).
    return search(seed_state, i, next_only ? i + 1 : n, -1, searcher.distance, searcher);
  }

  // A seed's turn: the seed state (the second situation's) and what its search found enter
  // T'.
  SeedOutcome commit_seed(const Seed& seed, const SeedResult& found) {
    const int i = seed.step;
    int id = ts_.plan_state_ids[i];
    bool fresh = false;  // the seed's state entered T' with this seed: its search is its own
    if (seed.exogenous) {
      const int changed = seed.model >= 0 ? model_->seeds[seed.model].changed_var : seed.var;
      const int before = ts_.num_states();
      id = add_state(found.start, StateKind::Exogenous, i, changed);
      if (id < 0) return SeedOutcome::Stopped;
      fresh = ts_.num_states() > before;
    }
    auto mark = [&](SeedSearch how) {
      if (fresh) ts_.seed_search.owned()[id] = static_cast<std::uint8_t>(how);
    };
    const StateKind new_kind = seed.exogenous ? StateKind::Intermediate : StateKind::NoEffect;
    ts_.figures.expansions += found.expansions;
    switch (found.end) {
      case planner::SearchEnd::Found:
        keep_searched(found, id, new_kind, i);
        return store_path(found, id, new_kind, i);
      case planner::SearchEnd::Budget:
        keep_searched(found, id, new_kind, i);
        mark(SeedSearch::Cut);
        return SeedOutcome::ExpansionBudget;
      case planner::SearchEnd::Limit:
        (found.limit == LimitHit::Time ? ts_.figures.time_limit_hit
                                       : ts_.figures.memory_limit_hit) = true;
        mark(SeedSearch::Cut);
        return SeedOutcome::Stopped;
      case planner::SearchEnd::Exhausted:
        break;
    }
    keep_searched(found, id, new_kind, i);
    mark(SeedSearch::Exhausted);
    return SeedOutcome::Unconnected;
  }

  void count(const Seed& seed, SeedOutcome outcome) {
    SeedCounts& c = seed.exogenous ? ts_.figures.steps[seed.step].exogenous
                                   : ts_.figures.steps[seed.step].no_effect;
    ++c.tried;
    switch (outcome) {
      case SeedOutcome::Connected:
        ++c.connected;
        break;
      case SeedOutcome::Unconnected:
        ++c.unconnected;
        break;
      default:
        ++c.cut;
        break;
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
    ts_.figures.steps.assign(n, StepFigures{});
    search_seeds(seeds(plan_states), plan_states);
  }

  // A failure model's seeds from `first` on (its second round, reactive/tprime/model_seeds.h).
  void run_more(const std::vector<std::vector<int>>& plan_states, std::size_t first) {
    std::vector<Seed> more;
    for (std::size_t k = first; k < model_->seeds.size(); ++k) {
      const ModelSeed& s = model_->seeds[k];
      more.push_back({s.step, true, s.var, s.value, static_cast<int>(k)});
    }
    search_seeds(more, plan_states);
  }

  void search_seeds(const std::vector<Seed>& all,
                    const std::vector<std::vector<int>>& plan_states) {
    const int n = ts_.plan_length();
    for (const Seed& seed : all) {
      ++(seed.exogenous ? ts_.figures.steps[seed.step].exogenous.seeds
                        : ts_.figures.steps[seed.step].no_effect.seeds);
      ++(seed.exogenous ? ts_.figures.seeds_exogenous : ts_.figures.seeds_no_effect);
    }
    // Step by step: every seed of every step gets its search, in plan order; each adds to
    // T' only its recovery, so the state budget is spent on recoveries, not on the states
    // a search passes by. The searches may run ahead on other threads; they enter T' here,
    // in this order.
    OrderedPool<SeedResult> searches(static_cast<int>(searchers_.size()), all.size(),
                                     [&](std::size_t k, int worker) {
                                       return search_seed(all[k], plan_states, *searchers_[worker]);
                                     });
    std::vector<SeedOutcome> outcome(all.size(), SeedOutcome::Stopped);
    std::vector<char> attempted(all.size(), 0);
    for (std::size_t k = 0; k < all.size() && !stopped(); ++k) {
      if (out_of_work()) {
        ts_.figures.work_budget_hit = true;  // the rest stay untried
        break;
      }
      SeedResult found = searches.take(k);
      spend(found.expansions + 1);  // + 1: a seed that is proven at once costs too
      outcome[k] = commit_seed(all[k], found);
      attempted[k] = 1;
      if (outcome[k] == SeedOutcome::ExpansionBudget && all[k].exogenous && all[k].var >= 0)
        verbose("extend: step {}: seed {} := {} cut by the seed budget", all[k].step,
                ts_.task().variables[all[k].var].name,
                sas::value_name_to_pddl(ts_.task().variables[all[k].var].values[all[k].value]));
      else if (outcome[k] == SeedOutcome::ExpansionBudget)
        verbose("extend: step {}: no-effect seed cut by the seed budget", all[k].step);
      if (clock_.seconds() >= next_progress_s_) {  // long extensions say where they are
        progress("extend: seed {} of {}, step {} of {}, {} states, {:.0f}s", k + 1, all.size(),
                 all[k].step, n, ts_.num_states(), clock_.seconds());
        next_progress_s_ = clock_.seconds() + 2;
      }
    }
    // Seeds never reached (the time or state budget ran out first) stay untried.
    for (std::size_t k = 0; k < all.size(); ++k)
      if (attempted[k]) count(all[k], outcome[k]);
    ts_.figures.seeds_connected = ts_.figures.seeds_unconnected = 0;  // summed again below
    ts_.figures.seeds_budget_hit = ts_.figures.seeds_untried = 0;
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
  const ModelSeeds* model_;
  std::vector<char> agent_mask_;
  planner::SuccessorGenerator successors_;
  std::vector<planner::PackedWord> packed_;
  std::vector<std::unique_ptr<Searcher>> searchers_;  // one per searching thread
  long long work_left_ = -1;
  std::vector<Transition> transitions_;
  std::vector<std::vector<int>> out_edges_;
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
      const long long via = c + ts.task().operators[op_of[k]].cost;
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
    warning(
        "extend: {} seeds cut by a budget and {} never tried (steps {}..{}); repairs from "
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
  ts.figures.transitions_pruned = ts.num_transitions() - static_cast<long long>(transitions.size());
  ts.states = std::move(registry);
  set_transitions(ts, transitions);
}

}  // namespace

TransitionSystem extend(const sas::Task& plan_task, const planner::Plan& plan,
                        const ExtendOptions& options, sas::PddlText pddl) {
  Timer timer;
  TransitionSystem ts;
  ts.pddl = std::move(pddl);
  ts.set_task(plan_task);
  std::unique_ptr<ModelSeeder> seeder;  // a failure model's seeding
  if (options.failures) {
    ResourceLimits grounding(options.time_limit_s, options.memory_limit_bytes);
    seeder = std::make_unique<ModelSeeder>(plan_task, plan, ts.pddl, options.failures, grounding,
                                           options.grounded_failures);
    ts.set_task(with_static_variables(plan_task, seeder->static_atoms()));
    ts.figures.static_variables = static_cast<int>(seeder->static_atoms().size());
  } else if (options.exogenous && options.static_events != StaticEvents::Off) {
    const std::vector<int> atoms =
        plan_static_atoms(plan_task, plan.operators, options.exogenous_predicates,
                          options.static_events == StaticEvents::All);
    ts.set_task(with_static_variables(plan_task, atoms));
    ts.figures.static_variables = static_cast<int>(atoms.size());
  }
  const sas::Task& task = ts.task();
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

  // Within a work budget the seeds of one event come first, searched most likely first;
  // seeds of two events are looked for only with the work they leave.
  const bool budgeted = options.work_budget >= 0;
  std::optional<ModelSeeds> model =
      seeder ? std::optional<ModelSeeds>(seeder->seeds(ts, plan_states, !budgeted)) : std::nullopt;
  ResourceLimits limits(options.time_limit_s, options.memory_limit_bytes);
  {
    Builder builder(ts, limits, model ? &*model : nullptr);
    if (budgeted) builder.set_work_left(options.work_budget);
    if (model) builder.spend(model->work / kEventsPerExpansion);
    builder.run(plan_states);
    if (model && budgeted && !builder.stopped() && !builder.out_of_work()) {
      const std::size_t first = model->seeds.size();
      const long long work =
          seeder->pair_seeds(ts, plan_states, *model, builder.work_left() * kEventsPerExpansion);
      builder.spend(work / kEventsPerExpansion);
      if (model->seeds.size() > first) builder.run_more(plan_states, first);
    }
    // A failure model's second round: events while the agent recovers, on T''s recoveries.
    if (model && !builder.stopped() && !builder.out_of_work()) {
      compute_costs_to_go(ts);
      const std::size_t first = model->seeds.size();
      const long long before = model->work;
      const long long cap = budgeted ? builder.work_left() * kEventsPerExpansion : -1;
      const int more = seeder->recovery_seeds(ts, plan_states, *model, cap);
      builder.spend((model->work - before) / kEventsPerExpansion);
      if (more > 0) builder.run_more(plan_states, first);
    }
    if (budgeted && builder.out_of_work()) ts.figures.work_budget_hit = true;
  }
  record_model_seeds(ts, model ? &*model : nullptr);
  compute_costs_to_go(ts);
  if (options.prune_unrecoverable) prune_unrecoverable(ts);
  if (model) finish_failure_figures(ts, *model);
  ts.figures.seconds = timer.seconds();
  report_budgets(ts);
  return ts;
}

}  // namespace mars::reactive
