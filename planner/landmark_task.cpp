#include "planner/landmark_task.h"

#include <algorithm>

namespace mars::planner {

LandmarkTask::LandmarkTask(const sas::Task& task) : task_(task) {
  for (const sas::Variable& v : task.variables) {
    offsets_.push_back(num_facts_);
    for (int value = 0; value < v.domain_size(); ++value)
      fact_of_.push_back({static_cast<int>(offsets_.size()) - 1, value});
    num_facts_ += v.domain_size();
  }
  achievers_.resize(num_facts_);
  std::vector<std::vector<int>> pre_of(num_facts_);
  std::vector<int> pre;
  for (int op = 0; op < task.num_operators(); ++op) {
    const sas::Operator& o = task.operators[op];
    for (const sas::Effect& e : o.effects) {
      const int effect = fact(e.var, e.value);
      if (achievers_[effect].empty() || achievers_[effect].back() != op)
        achievers_[effect].push_back(op);
      pre.clear();
      for (const sas::Fact& f : o.preconditions) pre.push_back(fact(f));
      for (const sas::Fact& f : e.conditions) pre.push_back(fact(f));
      std::sort(pre.begin(), pre.end());
      pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
      const int index = static_cast<int>(unary_.size());
      unary_.push_back({op, effect, static_cast<int>(pre.size()), !e.conditions.empty()});
      for (int p : pre) pre_of[p].push_back(index);
      if (pre.empty()) no_pre_.push_back(index);
    }
  }
  pre_of_begin_.push_back(0);
  for (const auto& list : pre_of) {
    pre_of_.insert(pre_of_.end(), list.begin(), list.end());
    pre_of_begin_.push_back(static_cast<int>(pre_of_.size()));
  }
  groups_of_.resize(num_facts_);
  for (int g = 0; g < static_cast<int>(task.mutex_groups.size()); ++g)
    for (const sas::Fact& f : task.mutex_groups[g].facts) groups_of_[fact(f)].push_back(g);
  unsatisfied_.resize(unary_.size());
  excluded_fact_.assign(num_facts_, 0);
  excluded_op_.assign(task.operators.size(), 0);
}

bool LandmarkTask::mutex(int a, int b) const {
  if (a == b) return false;
  if (fact_of_[a].var == fact_of_[b].var) return true;
  for (int g : groups_of_[a])
    if (std::find(groups_of_[b].begin(), groups_of_[b].end(), g) != groups_of_[b].end())
      return true;
  return false;
}

std::vector<char> LandmarkTask::reachable_without(const std::vector<int>& excluded) {
  std::vector<char> reached(num_facts_, 0);
  for (int p : excluded) excluded_fact_[p] = 1;
  std::vector<int> dropped_ops;
  for (int p : excluded)
    for (int op : achievers_[p]) {
      if (excluded_op_[op]) continue;
      for (const sas::Effect& e : task_.operators[op].effects)
        if (e.conditions.empty() && fact(e.var, e.value) == p) {
          excluded_op_[op] = 1;
          dropped_ops.push_back(op);
          break;
        }
    }
  auto usable = [&](const Unary& u) { return !excluded_fact_[u.effect] && !excluded_op_[u.op]; };
  queue_.clear();
  auto reach = [&](int p) {
    if (!reached[p] && !excluded_fact_[p]) {
      reached[p] = 1;
      queue_.push_back(p);
    }
  };
  for (std::size_t i = 0; i < unary_.size(); ++i) unsatisfied_[i] = unary_[i].unsatisfied_init;
  for (int var = 0; var < task_.num_variables(); ++var) reach(fact(var, task_.initial_state[var]));
  for (int u : no_pre_)
    if (usable(unary_[u])) reach(unary_[u].effect);
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int p = queue_[head];
    work_ += pre_of_begin_[p + 1] - pre_of_begin_[p];
    for (int i = pre_of_begin_[p]; i < pre_of_begin_[p + 1]; ++i) {
      const int u = pre_of_[i];
      if (--unsatisfied_[u] == 0 && usable(unary_[u])) reach(unary_[u].effect);
    }
  }
  work_ += static_cast<long long>(unary_.size());
  for (int p : excluded) excluded_fact_[p] = 0;
  for (int op : dropped_ops) excluded_op_[op] = 0;
  return reached;
}

bool LandmarkTask::possibly_reaches(int op, const std::vector<char>& reached,
                                    const std::vector<int>& facts) const {
  const sas::Operator& o = task_.operators[op];
  for (const sas::Fact& f : o.preconditions)
    if (!reached[fact(f)]) return false;
  for (const sas::Effect& e : o.effects) {
    if (std::find(facts.begin(), facts.end(), fact(e.var, e.value)) == facts.end()) continue;
    bool conditions_reached = true;
    for (const sas::Fact& c : e.conditions)
      if (!reached[fact(c)]) conditions_reached = false;
    if (conditions_reached) return true;
  }
  return false;
}

}  // namespace mars::planner
