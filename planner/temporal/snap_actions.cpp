#include "planner/temporal/snap_actions.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"

namespace mars::planner::temporal {
namespace {

void sort_unique(std::vector<int>& list) {
  std::sort(list.begin(), list.end());
  list.erase(std::unique(list.begin(), list.end()), list.end());
}

bool share(std::span<const int> a, std::span<const int> b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] == b[j]) return true;
    if (a[i] < b[j])
      ++i;
    else
      ++j;
  }
  return false;
}

}  // namespace

SnapActions::SnapActions(const sas::TemporalTask& temporal) : temporal_(temporal) {
  const sas::Task& task = temporal.task;
  const int n = task.num_operators();
  kind_.assign(n, SnapKind::Instant);
  action_of_.assign(n, -1);
  for (int a = 0; a < num_actions(); ++a) {
    const sas::DurativeAction& action = temporal.actions[a];
    const std::string where = fmt::format("durative action '{}'", action.name);
    for (const int op : {action.start_operator, action.end_operator}) {
      if (op < 0 || op >= n) throw InternalError(where + ": snap operator out of range");
      if (action_of_[op] >= 0) throw InternalError(where + ": snap operator of two actions");
      action_of_[op] = a;
    }
    if (action.start_operator == action.end_operator)
      throw InternalError(where + ": start and end are one operator");
    kind_[action.start_operator] = SnapKind::Start;
    kind_[action.end_operator] = SnapKind::End;
    if (!(action.min_duration >= 0) || !(action.max_duration >= action.min_duration))
      throw InternalError(where + fmt::format(": duration [{}, {}] is not an interval",
                                              action.min_duration, action.max_duration));
    for (const sas::Fact& f : action.over_all)
      if (f.var < 0 || f.var >= task.num_variables() || f.value < 0 ||
          f.value >= task.variables[f.var].domain_size())
        throw InternalError(where + ": invariant fact out of range");
  }
  reads_.resize(n);
  writes_.resize(n);
  for (int op = 0; op < n; ++op) {
    const sas::Operator& o = task.operators[op];
    for (const sas::Fact& f : o.preconditions) reads_[op].push_back(f.var);
    for (const sas::Effect& e : o.effects) {
      writes_[op].push_back(e.var);
      for (const sas::Fact& c : e.conditions) reads_[op].push_back(c.var);
    }
    if (action_of_[op] >= 0)
      for (const sas::Fact& f : temporal.actions[action_of_[op]].over_all)
        reads_[op].push_back(f.var);
    sort_unique(reads_[op]);
    sort_unique(writes_[op]);
  }
}

bool SnapActions::interfere(int a, int b) const {
  return share(writes(a), writes(b)) || share(writes(a), reads(b)) || share(reads(a), writes(b));
}

bool SnapActions::end_breaks_invariant(int a, int b) const {
  const std::vector<sas::Fact>& invariant = temporal_.actions[b].over_all;
  if (invariant.empty()) return false;
  for (const sas::Effect& e : temporal_.task.operators[temporal_.actions[a].end_operator].effects) {
    if (!e.conditions.empty()) continue;
    const auto it =
        std::lower_bound(invariant.begin(), invariant.end(), sas::Fact{e.var, 0},
                         [](const sas::Fact& x, const sas::Fact& y) { return x.var < y.var; });
    if (it != invariant.end() && it->var == e.var && it->value != e.value) return true;
  }
  return false;
}

bool SnapActions::invariant_holds(int a, const std::vector<int>& state) const {
  for (const sas::Fact& f : temporal_.actions[a].over_all)
    if (state[f.var] != f.value) return false;
  return true;
}

}  // namespace mars::planner::temporal
