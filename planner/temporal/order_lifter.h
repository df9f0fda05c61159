// The causal and threat orderings of a sequence of happenings (a partial-order lifting of
// the sequence, "deordering"): a happening comes after the last one that wrote a variable
// it reads or writes, and after every one that read a variable it writes since that
// variable was last written. Every happening then reads the same values in every schedule
// that keeps these orderings, so the total order can be dropped and independent actions
// run side by side. Happenings are appended one at a time and can be taken back.
#pragma once

#include <cstddef>
#include <vector>

#include "planner/temporal/snap_actions.h"

namespace mars::planner::temporal {

class OrderLifter {
 public:
  explicit OrderLifter(const SnapActions& snaps);

  // The steps (indices 0 .. size()-1) that operator `op` must follow if appended now,
  // sorted and unique.
  void predecessors(int op, std::vector<int>& out) const;
  // Appends `op` as step size().
  void append(int op);
  int size() const { return static_cast<int>(ops_.size()); }
  int op(int step) const { return ops_[step]; }
  // The step that last wrote `var`, or -1 (the initial state's value).
  int last_writer(int var) const;
  // Removes the steps from `steps` on.
  void truncate(int steps);

 private:
  struct Event {
    int step;
    bool write;
  };
  const SnapActions& snaps_;
  std::vector<int> ops_;
  std::vector<std::vector<Event>> events_;  // per variable, in step order
};

}  // namespace mars::planner::temporal
