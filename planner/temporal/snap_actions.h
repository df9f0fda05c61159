// A temporal task seen operator by operator: which operators are the start or the end of
// which durative action and which are instantaneous, and which variables each one reads
// and writes (an end and a start also read their action's over-all invariant). The search,
// the scheduler and the plan check all order happenings by these reads and writes.
#pragma once

#include <span>
#include <vector>

#include "sas/temporal_task.h"

namespace mars::planner::temporal {

enum class SnapKind { Instant, Start, End };

class SnapActions {
 public:
  // Throws InternalError when the task does not fit sas/temporal_task.h (an operator index
  // out of range, an operator named by two actions, a negative or inverted duration).
  explicit SnapActions(const sas::TemporalTask& temporal);
  SnapActions(const SnapActions&) = delete;
  SnapActions& operator=(const SnapActions&) = delete;

  const sas::TemporalTask& temporal() const { return temporal_; }
  const sas::Task& task() const { return temporal_.task; }
  int num_operators() const { return temporal_.task.num_operators(); }
  int num_actions() const { return static_cast<int>(temporal_.actions.size()); }
  const sas::DurativeAction& action(int a) const { return temporal_.actions[a]; }

  SnapKind kind(int op) const { return kind_[op]; }
  int action_of(int op) const { return action_of_[op]; }  // -1 for an instantaneous operator

  // Variables `op` reads: its preconditions, its effects' conditions and, for a start or
  // an end, its action's invariant (sorted, unique). Variables it writes (sorted, unique).
  std::span<const int> reads(int op) const { return span(reads_, op); }
  std::span<const int> writes(int op) const { return span(writes_, op); }
  // Whether two operators touch a common variable that one of them writes: happenings
  // that must not share a time point (PDDL 2.1's mutex happenings).
  bool interfere(int a, int b) const;

  // Whether the end of action `a` sets a variable of action `b`'s invariant to another
  // value (unconditionally): then `b` must end before `a` does, when both run.
  bool end_breaks_invariant(int a, int b) const;
  // Whether `state` satisfies the invariant of action `a`.
  bool invariant_holds(int a, const std::vector<int>& state) const;

 private:
  static std::span<const int> span(const std::vector<std::vector<int>>& lists, int op) {
    return {lists[op].data(), lists[op].size()};
  }

  const sas::TemporalTask& temporal_;
  std::vector<SnapKind> kind_;
  std::vector<int> action_of_;
  std::vector<std::vector<int>> reads_;
  std::vector<std::vector<int>> writes_;
};

}  // namespace mars::planner::temporal
