#include "planner/relaxation.h"

#include <algorithm>
#include <functional>
#include <span>
#include <tuple>

#include "core/hash.h"

namespace mars::planner {

namespace {
constexpr long long kCostCap = 100000000;  // h^add sums saturate here, as FD's

}  // namespace

RelaxationHeuristic::RelaxationHeuristic(const sas::Task& task, CostType cost_type,
                                         RelaxedCombine combine)
    : RelaxationHeuristic(unary_of(task, cost_type), combine) {}

RelaxationHeuristic::Arrays RelaxationHeuristic::unary_of(const sas::Task& task,
                                                          CostType cost_type) {
  Arrays out;
  out.num_operators = task.num_operators();
  int num_props = 0;
  for (const sas::Variable& v : task.variables) {
    out.offsets.push_back(num_props);
    num_props += v.domain_size();
  }
  out.offsets.push_back(num_props);
  const auto prop = [&](int var, int value) { return out.offsets[var] + value; };
  struct Candidate {
    std::vector<int> pre;
    int effect, base_cost, op;
  };
  std::vector<Candidate> candidates;
  for (int op_id = 0; op_id < task.num_operators(); ++op_id) {
    const sas::Operator& op = task.operators[op_id];
    for (const sas::Effect& effect : op.effects) {
      // Preconditions of the unary operator: the operator's plus the effect's conditions;
      // an effect whose condition contradicts a precondition never fires.
      std::vector<sas::Fact> facts = op.preconditions;
      facts.insert(facts.end(), effect.conditions.begin(), effect.conditions.end());
      std::sort(facts.begin(), facts.end());
      facts.erase(std::unique(facts.begin(), facts.end()), facts.end());
      bool contradictory = false;
      bool no_op = false;
      for (std::size_t i = 0; i < facts.size(); ++i) {
        if (i > 0 && facts[i].var == facts[i - 1].var) contradictory = true;
        if (facts[i].var == effect.var && facts[i].value == effect.value) no_op = true;
      }
      if (contradictory || no_op) continue;
      Candidate c{{}, prop(effect.var, effect.value), adapted_cost(op, cost_type), op_id};
      for (const sas::Fact& f : facts) c.pre.push_back(prop(f.var, f.value));
      candidates.push_back(std::move(c));
    }
  }
  // Drop unary operators dominated by another with the same effect, a subset of the
  // preconditions and no higher cost (as FD does, for operators with few preconditions):
  // fewer, cheaper explorations, same heuristic values. The (effect, preconditions) keys
  // live in a flat table of candidate indices: up to 31 subset lookups per candidate,
  // hundreds of thousands of candidates on large tasks, no allocation per lookup.
  auto key_hash = [](int effect, std::span<const int> pre) {
    Hasher h(pre.size());
    h.add(static_cast<std::uint64_t>(effect));
    h.add_all(pre);
    return h.finish();
  };
  std::size_t table_size = 16;
  while (table_size < 2 * candidates.size()) table_size *= 2;
  const std::size_t mask = table_size - 1;
  std::vector<int> table(table_size, -1);
  // The slot holding (effect, pre), or the empty slot where it would go.
  auto slot_of = [&](int effect, std::span<const int> pre) {
    std::size_t slot = key_hash(effect, pre) & mask;
    while (table[slot] >= 0) {
      const Candidate& c = candidates[table[slot]];
      if (c.effect == effect && std::equal(c.pre.begin(), c.pre.end(), pre.begin(), pre.end()))
        break;
      slot = (slot + 1) & mask;
    }
    return slot;
  };
  auto better = [&](int a, int b) {
    return std::tie(candidates[a].base_cost, candidates[a].op) <
           std::tie(candidates[b].base_cost, candidates[b].op);
  };
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    const std::size_t slot = slot_of(candidates[i].effect, candidates[i].pre);
    if (table[slot] < 0 || better(i, table[slot])) table[slot] = i;
  }
  int subset[5];
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    const Candidate& c = candidates[i];
    if (table[slot_of(c.effect, c.pre)] != i) continue;  // an exact duplicate
    bool dominated = false;
    const int n = static_cast<int>(c.pre.size());
    if (n <= 5)
      for (unsigned bits = 0; bits + 1 < (1u << n) && !dominated; ++bits) {
        int size = 0;
        for (int k = 0; k < n; ++k)
          if (bits & (1u << k)) subset[size++] = c.pre[k];
        const int other = table[slot_of(c.effect, std::span<const int>(subset, size))];
        if (other >= 0 && candidates[other].base_cost <= c.base_cost) dominated = true;
      }
    if (dominated) continue;
    UnaryOperator unary;
    unary.pre_begin = static_cast<int>(out.preconditions.size());
    out.preconditions.insert(out.preconditions.end(), c.pre.begin(), c.pre.end());
    unary.pre_end = static_cast<int>(out.preconditions.size());
    unary.effect = c.effect;
    unary.base_cost = c.base_cost;
    unary.op = c.op;
    out.unary.push_back(unary);
  }
  for (const sas::Fact& g : task.goal) out.goals.push_back(prop(g.var, g.value));
  return out;
}

RelaxationHeuristic::RelaxationHeuristic(Arrays arrays, RelaxedCombine combine)
    : num_variables_(static_cast<int>(arrays.offsets.size()) - 1),
      combine_(combine),
      unary_(std::move(arrays.unary)),
      preconditions_(std::move(arrays.preconditions)),
      goals_(std::move(arrays.goals)) {
  const int num_props = arrays.offsets.back();
  arrays.offsets.pop_back();
  offsets_ = std::move(arrays.offsets);
  // Proposition -> the unary operators it is a precondition of, in compressed rows.
  precondition_of_begin_.assign(num_props + 1, 0);
  for (const UnaryOperator& u : unary_)
    for (int p = u.pre_begin; p < u.pre_end; ++p) ++precondition_of_begin_[preconditions_[p] + 1];
  for (int p = 0; p < num_props; ++p) precondition_of_begin_[p + 1] += precondition_of_begin_[p];
  precondition_of_.resize(precondition_of_begin_.back());
  std::vector<int> fill(precondition_of_begin_.begin(), precondition_of_begin_.end() - 1);
  for (int index = 0; index < static_cast<int>(unary_.size()); ++index) {
    const UnaryOperator& u = unary_[index];
    for (int p = u.pre_begin; p < u.pre_end; ++p)
      precondition_of_[fill[preconditions_[p]]++] = index;
    if (u.pre_begin == u.pre_end) no_precondition_ops_.push_back(index);
    hot_init_.push_back(Hot{u.pre_end - u.pre_begin, u.base_cost, u.effect, u.base_cost});
  }
  props_.resize(num_props);
  hot_ = hot_init_;
  op_in_plan_.assign(arrays.num_operators, 0);
}

std::string RelaxationHeuristic::name() const {
  switch (combine_) {
    case RelaxedCombine::Max:
      return "hmax";
    case RelaxedCombine::Add:
      return "hadd";
    case RelaxedCombine::FF:
      return "ff";
  }
  return "?";
}

void RelaxationHeuristic::push(int cost, int p) { queue_.push(cost, p); }

int RelaxationHeuristic::facts_cost(const std::vector<sas::Fact>& facts) const {
  long long total = 0;
  for (const sas::Fact& f : facts) {
    const int c = fact_cost(f.var, f.value);
    if (c < 0) return -1;
    total = combine_ == RelaxedCombine::Max ? std::max<long long>(total, c) : total + c;
  }
  return static_cast<int>(std::min(total, kCostCap));
}

void RelaxationHeuristic::explore(const std::vector<int>& state, bool stop_at_goals) {
  for (Proposition& p : props_) p = Proposition{};
  std::copy(hot_init_.begin(), hot_init_.end(), hot_.begin());
  queue_.clear();
  for (int var = 0; var < num_variables_; ++var) {
    const int p = prop(var, state[var]);
    props_[p].cost = 0;
    push(0, p);
  }
  for (int u : no_precondition_ops_) {
    Proposition& effect = props_[unary_[u].effect];
    if (effect.cost < 0 || unary_[u].base_cost < effect.cost) {
      effect.cost = unary_[u].base_cost;
      effect.reached_by = u;
      push(effect.cost, unary_[u].effect);
    }
  }
  // Goals left to settle: once all are popped their costs are final and we can stop.
  int goals_left = 0;
  for (int g : goals_)
    if (props_[g].cost != 0) ++goals_left;
  std::vector<char>& is_goal = goal_flags_;
  if (is_goal.empty()) {
    is_goal.assign(props_.size(), 0);
    for (int g : goals_) is_goal[g] = 1;
  }
  while (!queue_.empty() && (goals_left > 0 || !stop_at_goals)) {
    const auto [cost, p] = queue_.pop();
    if (cost > props_[p].cost) continue;  // stale entry
    if (is_goal[p] && cost > 0) --goals_left;
    for (int i = precondition_of_begin_[p]; i < precondition_of_begin_[p + 1]; ++i) {
      const int u = precondition_of_[i];
      Hot& h = hot_[u];
      if (combine_ == RelaxedCombine::Max)
        h.cost = std::max(h.cost, h.base_cost + cost);
      else
        h.cost = static_cast<int>(std::min<long long>(kCostCap, 0LL + h.cost + cost));
      if (--h.unsatisfied == 0) {
        Proposition& effect = props_[h.effect];
        if (effect.cost < 0 || h.cost < effect.cost) {
          effect.cost = h.cost;
          effect.reached_by = u;
          push(h.cost, h.effect);
        }
      }
    }
  }
}

void RelaxationHeuristic::mark_relaxed_plan(int goal) {
  stack_.clear();
  stack_.push_back(goal);
  while (!stack_.empty()) {
    const int p = stack_.back();
    stack_.pop_back();
    if (props_[p].marked) continue;
    props_[p].marked = true;
    const int u = props_[p].reached_by;
    if (u < 0) continue;  // true in the state
    const UnaryOperator& unary = unary_[u];
    if (!op_in_plan_[unary.op]) {
      op_in_plan_[unary.op] = 1;
      plan_ops_.push_back(unary.op);
      ff_cost_ += unary.base_cost;
    }
    bool applicable = true;
    for (int i = unary.pre_begin; i < unary.pre_end; ++i) {
      const int q = preconditions_[i];
      stack_.push_back(q);
      // Facts of the state are the only ones with no achiever (zero-cost operators can
      // reach other facts at cost 0, so the cost alone does not tell).
      if (props_[q].reached_by >= 0) applicable = false;
    }
    if (applicable) preferred_.push_back(unary.op);
  }
}

int RelaxationHeuristic::evaluate(const std::vector<int>& state) {
  preferred_.clear();
  explore(state, true);
  long long total = 0;
  int max = 0;
  for (int g : goals_) {
    if (props_[g].cost < 0) return kDeadEnd;
    total += props_[g].cost;
    max = std::max(max, props_[g].cost);
  }
  if (combine_ == RelaxedCombine::Max) return max;
  if (combine_ == RelaxedCombine::Add) return static_cast<int>(std::min(total, kCostCap));
  ff_cost_ = 0;
  for (int op : plan_ops_) op_in_plan_[op] = 0;
  plan_ops_.clear();
  for (int g : goals_) mark_relaxed_plan(g);
  std::sort(preferred_.begin(), preferred_.end());
  preferred_.erase(std::unique(preferred_.begin(), preferred_.end()), preferred_.end());
  return ff_cost_;
}

}  // namespace mars::planner
