#include "planner/lmcut.h"

#include <algorithm>
#include <functional>
#include <limits>

#include "core/error.h"

namespace mars::planner {

LmCutHeuristic::LmCutHeuristic(const sas::Task& task, CostType cost_type) {
  int num_props = 0;
  for (const sas::Variable& v : task.variables) {
    offsets_.push_back(num_props);
    num_props += v.domain_size();
  }
  init_prop_ = num_props++;
  goal_prop_ = num_props++;
  auto add_op = [&](const std::vector<int>& pre, const std::vector<int>& eff, int cost) {
    RelaxedOperator op;
    op.pre_begin = static_cast<int>(preconditions_.size());
    preconditions_.insert(preconditions_.end(), pre.begin(), pre.end());
    if (pre.empty()) preconditions_.push_back(init_prop_);
    op.pre_end = static_cast<int>(preconditions_.size());
    op.eff_begin = static_cast<int>(effects_.size());
    effects_.insert(effects_.end(), eff.begin(), eff.end());
    op.eff_end = static_cast<int>(effects_.size());
    op.base_cost = cost;
    ops_.push_back(op);
  };
  std::vector<int> pre, eff;
  for (const sas::Operator& op : task.operators) {
    pre.clear();
    eff.clear();
    for (const sas::Fact& f : op.preconditions) pre.push_back(offsets_[f.var] + f.value);
    for (const sas::Effect& e : op.effects) {
      const int p = offsets_[e.var] + e.value;
      if (std::find(pre.begin(), pre.end(), p) == pre.end()) eff.push_back(p);
    }
    std::sort(eff.begin(), eff.end());
    eff.erase(std::unique(eff.begin(), eff.end()), eff.end());
    if (eff.empty()) continue;
    add_op(pre, eff, adapted_cost(op, cost_type));
  }
  pre.clear();
  for (const sas::Fact& g : task.goal) pre.push_back(offsets_[g.var] + g.value);
  add_op(pre, {goal_prop_}, 0);

  std::vector<std::vector<int>> pre_of(num_props), eff_of(num_props);
  for (int i = 0; i < static_cast<int>(ops_.size()); ++i) {
    for (int k = ops_[i].pre_begin; k < ops_[i].pre_end; ++k)
      pre_of[preconditions_[k]].push_back(i);
    for (int k = ops_[i].eff_begin; k < ops_[i].eff_end; ++k) eff_of[effects_[k]].push_back(i);
  }
  auto flatten = [](const std::vector<std::vector<int>>& lists, std::vector<int>& begin,
                    std::vector<int>& flat) {
    begin.push_back(0);
    for (const auto& l : lists) {
      flat.insert(flat.end(), l.begin(), l.end());
      begin.push_back(static_cast<int>(flat.size()));
    }
  };
  flatten(pre_of, pre_of_begin_, pre_of_);
  flatten(eff_of, eff_of_begin_, eff_of_);
  prop_cost_.resize(num_props);
  zone_.resize(num_props);
  supported_head_.resize(num_props);
  supported_next_.resize(ops_.size());
  supported_prev_.resize(ops_.size());
  into_goal_zone_.assign(ops_.size(), 0);
}

void LmCutHeuristic::enqueue(int prop, int cost) {
  if (prop_cost_[prop] >= 0 && prop_cost_[prop] <= cost) return;
  prop_cost_[prop] = cost;
  queue_.push(cost, prop);
}

void LmCutHeuristic::first_exploration(const std::vector<int>& state) {
  std::fill(prop_cost_.begin(), prop_cost_.end(), -1);
  std::fill(supported_head_.begin(), supported_head_.end(), -1);
  for (RelaxedOperator& op : ops_) {
    op.unsatisfied = op.pre_end - op.pre_begin;
    op.supporter = -1;
  }
  queue_.clear();
  enqueue(init_prop_, 0);
  for (std::size_t var = 0; var < state.size(); ++var) enqueue(offsets_[var] + state[var], 0);
  while (!queue_.empty()) {
    const auto [cost, p] = queue_.pop();
    if (cost > prop_cost_[p]) continue;
    for (int i = pre_of_begin_[p]; i < pre_of_begin_[p + 1]; ++i) {
      RelaxedOperator& op = ops_[pre_of_[i]];
      if (--op.unsatisfied == 0) {
        // Popped in cost order: the last precondition settled is an h^max supporter.
        op.supporter = p;
        op.supporter_cost = cost;
        link_supported(pre_of_[i], p);
        for (int k = op.eff_begin; k < op.eff_end; ++k) enqueue(effects_[k], cost + op.cost);
      }
    }
  }
}

void LmCutHeuristic::link_supported(int o, int p) {
  supported_prev_[o] = -1;
  supported_next_[o] = supported_head_[p];
  if (supported_head_[p] >= 0) supported_prev_[supported_head_[p]] = o;
  supported_head_[p] = o;
}

void LmCutHeuristic::unlink_supported(int o, int p) {
  if (supported_prev_[o] >= 0)
    supported_next_[supported_prev_[o]] = supported_next_[o];
  else
    supported_head_[p] = supported_next_[o];
  if (supported_next_[o] >= 0) supported_prev_[supported_next_[o]] = supported_prev_[o];
}

void LmCutHeuristic::update_supporter(int o) {
  RelaxedOperator& op = ops_[o];
  // Ties keep the current supporter, then the first precondition in order (as Fast
  // Downward's LM-cut): the supporter choice changes the cuts and so the values.
  int best = op.supporter;
  for (int k = op.pre_begin; k < op.pre_end; ++k)
    if (prop_cost_[preconditions_[k]] > prop_cost_[best]) best = preconditions_[k];
  if (best != op.supporter) {
    unlink_supported(o, op.supporter);
    link_supported(o, best);
    op.supporter = best;
  }
  op.supporter_cost = prop_cost_[best];
}

void LmCutHeuristic::second_exploration(const std::vector<int>& cut) {
  queue_.clear();
  for (int i : cut) {
    RelaxedOperator& op = ops_[i];
    for (int k = op.eff_begin; k < op.eff_end; ++k)
      enqueue(effects_[k], op.supporter_cost + op.cost);
  }
  while (!queue_.empty()) {
    const auto [cost, p] = queue_.pop();
    if (cost > prop_cost_[p]) continue;
    // Through the precondition-of list, not the supported list: its order decides which
    // of equally cheap facts is settled first, so the ties fall as in Fast Downward.
    for (int i = pre_of_begin_[p]; i < pre_of_begin_[p + 1]; ++i) {
      RelaxedOperator& op = ops_[pre_of_[i]];
      if (op.supporter != p) continue;
      const int old_cost = op.supporter_cost;
      if (old_cost <= cost) continue;
      update_supporter(pre_of_[i]);
      if (op.supporter_cost != old_cost)
        for (int k = op.eff_begin; k < op.eff_end; ++k)
          enqueue(effects_[k], op.supporter_cost + op.cost);
    }
  }
}

void LmCutHeuristic::mark_goal_zone() {
  // Facts from which the goal is reached through zero-cost operators' supporters.
  // On the way, every operator achieving a goal-zone fact is stamped with this round,
  // so the cut search tests "has an effect in the goal zone" in one look.
  if (++round_ == 0) {
    std::fill(into_goal_zone_.begin(), into_goal_zone_.end(), 0);
    round_ = 1;
  }
  stack_.clear();
  stack_.push_back(goal_prop_);
  zone_[goal_prop_] = Zone::Goal;
  while (!stack_.empty()) {
    const int p = stack_.back();
    stack_.pop_back();
    for (int i = eff_of_begin_[p]; i < eff_of_begin_[p + 1]; ++i) {
      into_goal_zone_[eff_of_[i]] = round_;
      const RelaxedOperator& op = ops_[eff_of_[i]];
      if (op.cost != 0 || op.supporter < 0) continue;
      if (zone_[op.supporter] != Zone::Goal) {
        zone_[op.supporter] = Zone::Goal;
        stack_.push_back(op.supporter);
      }
    }
  }
}

void LmCutHeuristic::find_cut(const std::vector<int>& state, std::vector<int>& cut) {
  stack_.clear();
  auto reach = [&](int p) {
    if (zone_[p] == Zone::None) {
      zone_[p] = Zone::BeforeGoal;
      stack_.push_back(p);
    }
  };
  reach(init_prop_);
  for (std::size_t var = 0; var < state.size(); ++var) reach(offsets_[var] + state[var]);
  while (!stack_.empty()) {
    const int p = stack_.back();
    stack_.pop_back();
    // The cut does not depend on the visiting order: only the operators p supports.
    for (int o = supported_head_[p]; o >= 0; o = supported_next_[o]) {
      if (into_goal_zone_[o] == round_) {
        cut.push_back(o);  // visited once: from its one supporter
        continue;          // FD: an operator into the goal zone is in the cut, not crossed
      }
      const RelaxedOperator& op = ops_[o];
      for (int k = op.eff_begin; k < op.eff_end; ++k) reach(effects_[k]);
    }
  }
}

int LmCutHeuristic::evaluate(const std::vector<int>& state) {
  for (RelaxedOperator& op : ops_) op.cost = op.base_cost;
  first_exploration(state);
  if (prop_cost_[goal_prop_] < 0) return kDeadEnd;
  long long total = 0;
  while (prop_cost_[goal_prop_] != 0) {
    std::fill(zone_.begin(), zone_.end(), Zone::None);
    mark_goal_zone();
    cut_.clear();
    find_cut(state, cut_);
    // Never empty while the goal costs more than 0 (the supporters form a path into the
    // goal zone, and its entry operator costs > 0); a guard instead of an endless loop.
    if (cut_.empty()) throw InternalError("LM-cut found an empty cut");
    int cut_cost = std::numeric_limits<int>::max();
    for (int o : cut_) cut_cost = std::min(cut_cost, ops_[o].cost);
    for (int o : cut_) ops_[o].cost -= cut_cost;
    total += cut_cost;
    second_exploration(cut_);
  }
  return static_cast<int>(std::min<long long>(total, std::numeric_limits<int>::max() - 1));
}

}  // namespace mars::planner
