#include "planner/temporal/order_lifter.h"

#include <algorithm>

namespace mars::planner::temporal {

OrderLifter::OrderLifter(const SnapActions& snaps)
    : snaps_(snaps), events_(snaps.task().num_variables()) {}

void OrderLifter::predecessors(int op, std::vector<int>& out) const {
  out.clear();
  const auto reads = snaps_.reads(op);
  const auto writes = snaps_.writes(op);
  for (const int var : reads) {
    if (std::binary_search(writes.begin(), writes.end(), var)) continue;  // handled below
    const auto& events = events_[var];
    for (auto it = events.rbegin(); it != events.rend(); ++it)
      if (it->write) {
        out.push_back(it->step);
        break;
      }
  }
  for (const int var : writes) {
    const auto& events = events_[var];
    for (auto it = events.rbegin(); it != events.rend(); ++it) {
      out.push_back(it->step);
      if (it->write) break;
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

int OrderLifter::last_writer(int var) const {
  const auto& events = events_[var];
  for (auto it = events.rbegin(); it != events.rend(); ++it)
    if (it->write) return it->step;
  return -1;
}

void OrderLifter::append(int op) {
  const int step = size();
  ops_.push_back(op);
  const auto writes = snaps_.writes(op);
  for (const int var : snaps_.reads(op))
    if (!std::binary_search(writes.begin(), writes.end(), var))
      events_[var].push_back({step, false});
  for (const int var : writes) events_[var].push_back({step, true});
}

void OrderLifter::truncate(int steps) {
  while (size() > steps) {
    const int op = ops_.back();
    const int step = size() - 1;
    for (const int var : snaps_.reads(op))
      if (!events_[var].empty() && events_[var].back().step == step) events_[var].pop_back();
    for (const int var : snaps_.writes(op))
      if (!events_[var].empty() && events_[var].back().step == step) events_[var].pop_back();
    ops_.pop_back();
  }
}

}  // namespace mars::planner::temporal
